"""
A sweep and its heat map
========================

A sweep spec is a TOML file: a scenario, and a ``[grid]`` of settings to run it over (and
``[random]`` draws, replicas at the edges, an analysis). ``biped-sim sweep`` runs the cells
on every core into a results file, one row per run, and draws a heat map over two of the swept
settings. Here: the two-link model of the paper's Fig. 2 under eq. (2), pushed by 3 N, over
its gains ``kp`` and ``kf``, with the Routh-Hurwitz window of eqs. (19)-(22) drawn over it.
"""

# %%
# Write a small spec: 3 x 4 gain pairs, 20 s each (the shipped ``gains_pendulum`` spec is the
# same over 10 x 12 pairs).
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from biped_sim.cli import main

folder = Path(tempfile.mkdtemp())
spec = folder / "gains.toml"
spec.write_text(
    """
scenario = "pendulum"
seconds = 20.0

[grid]
"balance.kp" = [2.0, 10.0, 40.0]
"balance.kf" = [-0.05, 0.1, 0.3, 0.5]
"""
)

# %%
# Run it (the same as ``biped-sim sweep gains.toml --out DIR --plot gains.png`` in a shell).
# The exit code is 0; the results file has one row per run, the heat map one cell per pair.
code = main(["sweep", str(spec), "--out", str(folder), "--plot", str(folder / "gains.png"), "--quiet"])
print("exit", code)
rows = (folder / "gains.csv").read_text().splitlines()
print(len(rows) - 1, "runs; columns:", rows[0][:100], "...")

# %%
# The heat map: each cell coloured by its runs' outcome, the window that eqs. (19)-(22) predict
# dashed over it.
fig, ax = plt.subplots(figsize=(7.5, 5))
ax.imshow(plt.imread(folder / "gains.png"))
ax.set_axis_off()
fig.tight_layout()
