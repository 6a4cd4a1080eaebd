"""The studies: one module per analysis or study a sweep spec names, each adding itself to
`sweeping.registry`'s `ANALYSES` or `STUDIES` when imported; importing this package adds them
all. Beside them, what they share (`two_link`, `phase_tables`), the replayed walk of claim 5
(`replay`), and the studies of the paper's figures and of speed that a command runs without a
spec (`report`, `bench`), which add nothing and are imported where they are used."""

from biped_sim.studies import (  # noqa: F401  (each adds itself to the registry)
    ablation,
    attribution,
    contacts,
    convergence_table,
    departures,
    frontier,
    held_phases,
    invariance,
    real,
    speedup,
    standing,
    transients,
    two_link_studies,
    walks,
)
