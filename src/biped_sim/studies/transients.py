"""Claim 3 in the walk (docs: the claims): how the true CoP meets `P_d` at the start of each
walking phase, the transient the paper's gravity term is meant to shorten, with the term as the
file has it and switched off phase by phase (`sweeps/transients.toml`): the RMS of the true
lateral CoP against `P_d` over each true single and double support's first 0.1 s and over its
rest (`robots.biped.metrics.transients`), beside the run's verdict."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from biped_sim.robots.biped.metrics import TRANSIENTS
from biped_sim.studies.frontier import cell
from biped_sim.studies.walks import num
from biped_sim.sweeping.registry import ANALYSES, Analysis, Tabulated
from biped_sim.sweeping.spec import VARIANT

if TYPE_CHECKING:
    from biped_sim.sweeping.spec import SweepSpec

COLUMNS = TRANSIENTS
"""The summary's transient figures [mm] each run keeps."""


def tabulate(spec: SweepSpec, rows: list[dict[str, Any]]) -> Tabulated:
    """A line per variant in the spec's order, a column per slope: each run's verdict and its
    four figures."""
    data = [
        {"variant": r[VARIANT], "slope_deg": r["slope"], "verdict": cell(r)}
        | {k: r[k] for k in COLUMNS}
        for r in rows
    ]
    slopes = sorted({d["slope_deg"] for d in data})
    by = {(d["variant"], d["slope_deg"]): d for d in data}
    head = " | ".join(f"{s:+g} deg" for s in slopes)
    walk = f"{spec.fixed['seconds']:g} s walk [m]; SS first 0.1 s, rest; DS first 0.1 s, rest [mm]"
    lines = [f"| variant ({walk}) | {head} |", "|---" * (1 + len(slopes)) + "|"]
    for variant in spec.variants:
        cells = [cell_text(by[(variant, s)]) for s in slopes]
        lines.append(f"| {variant} | {' | '.join(cells)} |")
    return Tabulated("\n".join(lines), {"rows": data})


def cell_text(d: dict[str, Any]) -> str:
    """A run's cell: its verdict; single support's first 0.1 s and rest, double support's [mm]."""
    ss, ss_rest, ds, ds_rest = (num(d[k], ".1f") for k in COLUMNS)
    return f"{d['verdict']}; {ss}, {ss_rest}; {ds}, {ds_rest}"


ANALYSES.add("transients", Analysis(tabulate, figures=COLUMNS))
