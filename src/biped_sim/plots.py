"""PNG plots of a run's traces (matplotlib, no screen needed)."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from biped_sim.run import RunResult

PANELS = {
    "pendulum": [
        ("theta", "body angle [deg]", math.degrees(1.0)),
        ("ankle_torque", "ankle torque [N m]", 1.0),
        ("cop", "CoP [mm]", 1000.0),
        ("load", "load cells F_H, F_T [N]", 1.0),
    ],
    "biped": [
        ("cop", "CoP in the soles' frame [mm]", 1000.0),
        ("p_d", "P_d [mm]", 1000.0),
        ("load", "load cells [N]", 1.0),
        ("ctrl", "motor torques [N m]", 1.0),
        ("tilt", "torso tilt [deg]", math.degrees(1.0)),
    ],
}


def plot_run(result: RunResult, path: str | Path) -> None:
    """Stacked time traces of the run's main series, with the outcome in the title."""
    panels = [p for p in PANELS[result.summary["model_kind"]] if p[0] in result.series]
    t = result.series["time"]
    fig, axes = plt.subplots(
        len(panels), 1, sharex=True, figsize=(9, 2.0 * len(panels)), squeeze=False
    )
    for ax, (name, label, scale) in zip(axes[:, 0], panels, strict=True):
        ax.plot(t, np.asarray(result.series[name], dtype=float) * scale, lw=0.8)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("simulated time [s]")
    s = result.summary
    fig.suptitle(
        f"{s['scenario']} / {s['controller']}, slope {s['slope_deg']:+.1f} deg: {s['outcome']}"
    )
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
