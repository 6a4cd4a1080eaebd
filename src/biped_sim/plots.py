"""PNG plots of a run's traces and of a sweep's success (matplotlib, no screen needed)."""

from __future__ import annotations

import itertools
import math
import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from biped_sim.results import SuccessGrid
from biped_sim.run import RunResult

DEG, MM = math.degrees(1.0), 1000.0
DEFAULT_WINDOW_S = 5.0  # [s] runs longer than twice this are plotted over their last 5 s

# Per model: panels of (label, [(series, column or None, scale, legend)]).
Curve = tuple[str, int | None, float, str]
PANELS: dict[str, list[tuple[str, list[Curve]]]] = {
    "pendulum": [
        ("body angle [deg]", [("theta", None, DEG, "theta")]),
        ("ankle torque [N m]", [("ankle_torque", None, 1.0, "tau")]),
        ("CoP [mm]", [("cop", None, MM, "P_CoP (eq. 23)")]),
        ("load cells [N]", [("load", 0, 1.0, "F_H"), ("load", 1, 1.0, "F_T")]),
    ],
    "biped": [
        ("lateral CoP [mm]", [("cop", 1, MM, "P_CoP"), ("p_d", None, MM, "P_d")]),
        ("phase", [("phase", None, 1.0, "0 double, 1 left, 2 right")]),
        ("foot loads [N]", [("load_left", None, 1.0, "left"), ("load_right", None, 1.0, "right")]),
        (
            "motor torques [N m]",
            [
                ("ctrl", k, 1.0, n)
                for k, n in enumerate(("l roll", "l pitch", "r roll", "r pitch", "swing", "sway"))
            ],
        ),
        ("torso tilt [deg]", [("tilt", None, DEG, "tilt")]),
    ],
}


def _series(result: RunResult) -> dict[str, np.ndarray]:
    s = dict(result.series)
    if "load" in s and s["load"].shape[1] == 8:
        s["load_left"], s["load_right"] = s["load"][:, :4].sum(axis=1), s["load"][:, 4:].sum(axis=1)
    return s


def plot_run(
    result: RunResult, path: str | Path, window_s: tuple[float, float] | None = None
) -> None:
    """Stacked time traces of the run's main series, with the outcome in the title; double
    support shaded white and single support grey, as in the paper's Fig. 5."""
    series = _series(result)
    t = series["time"]
    if window_s is None:
        window_s = (
            (t[-1] - DEFAULT_WINDOW_S, t[-1]) if t[-1] > 2 * DEFAULT_WINDOW_S else (t[0], t[-1])
        )
    keep = (t >= window_s[0]) & (t <= window_s[1])
    panels = [
        (label, [c for c in curves if c[0] in series])
        for label, curves in PANELS[result.summary["model_kind"]]
    ]
    panels = [p for p in panels if p[1]]
    fig, axes = plt.subplots(
        len(panels), 1, sharex=True, figsize=(10, 1.9 * len(panels)), squeeze=False
    )
    single = series["phase"][keep] != 0 if "phase" in series else None
    for ax, (label, curves) in zip(axes[:, 0], panels, strict=True):
        for name, col, scale, legend in curves:
            y = np.asarray(series[name], dtype=float)
            y = y[:, col] if col is not None else y
            ax.plot(t[keep], y[keep] * scale, lw=0.8, label=legend)
        if single is not None:
            ax.fill_between(
                t[keep], 0, 1, where=single, transform=ax.get_xaxis_transform(), color="0.85", lw=0
            )
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
        if len(curves) > 1:
            ax.legend(fontsize=7, loc="upper right", ncol=len(curves))
    axes[-1, 0].set_xlabel("simulated time [s]")
    s = result.summary
    fig.suptitle(
        f"{s['scenario']} / {s['controller']}, slope {s['slope_deg']:+.1f} deg: {s['outcome']}"
    )
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_invariance(out: dict, path: str | Path) -> None:
    """Fig. 1: cycle-averaged lateral CoP and joint angles on the three grounds."""
    profiles = out["profiles"]
    names = list(next(iter(profiles.values())).keys())
    fig, axes = plt.subplots(
        len(names), 1, sharex=True, figsize=(7, 1.8 * len(names)), squeeze=False
    )
    for ax, name in zip(axes[:, 0], names, strict=True):
        for slope, series in profiles.items():
            ax.plot(
                np.linspace(0, 100, len(series[name]), endpoint=False),
                series[name],
                label=f"{float(slope):+.0f} deg",
            )
        ax.set_ylabel(name.replace("_", " "), fontsize=8)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, ncol=3)
    axes[-1, 0].set_xlabel("gait cycle [%] (from left single support)")
    fig.suptitle("Fig. 1: the lateral CoP stays, the joint angles change with the slope")
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _cells(v: np.ndarray, values: list[float]) -> np.ndarray:
    """Parameter values -> coordinates on a heat map of equal cells centred on 0, 1, ...:
    piecewise linear between the swept values, linear past the ends."""
    if len(values) == 1:
        return v - values[0]
    x, i = np.asarray(values, float), np.arange(len(values), dtype=float)
    inside = np.interp(v, x, i)
    below = (v - x[0]) / (x[1] - x[0])
    above = i[-1] + (v - x[-1]) / (x[-1] - x[-2])
    return np.where(v < x[0], below, np.where(v > x[-1], above, inside))


Curve2D = tuple[str, np.ndarray, np.ndarray]


def plot_success(
    grid: SuccessGrid, path: str | Path, title: str, curves: tuple[Curve2D, ...] = ()
) -> None:
    """Heat map of the fraction of runs that ended ok at each pair of parameter values (equal
    cells, the values on the ticks), the counts when cells pool several runs, and `curves`
    (label, x, y) in parameter values over it (numeric axes only)."""
    fig, ax = plt.subplots(figsize=(7.5, 5))
    ny, nx = grid.runs.shape
    fraction = np.where(grid.runs > 0, grid.ok / np.maximum(grid.runs, 1), np.nan)
    mesh = ax.pcolormesh(
        np.arange(nx + 1) - 0.5,
        np.arange(ny + 1) - 0.5,
        fraction,
        cmap="RdYlGn",
        vmin=0.0,
        vmax=1.0,
        edgecolors="w",
    )
    fig.colorbar(mesh, ax=ax, label="fraction of runs ended ok")
    if grid.runs.max() > 1:
        for j, i in itertools.product(range(ny), range(nx)):
            if grid.runs[j, i]:
                text = f"{grid.ok[j, i]}/{grid.runs[j, i]}"
                ax.text(i, j, text, ha="center", va="center", fontsize=7)
    for axis, values, numeric in (
        (ax.xaxis, grid.x_values, grid.numeric[0]),
        (ax.yaxis, grid.y_values, grid.numeric[1]),
    ):
        labels = [f"{v:g}" if numeric else textwrap.fill(str(v), 24) for v in values]
        axis.set_ticks(np.arange(len(values)), labels, fontsize=7 if numeric else 6)
    for label, x, y in curves:
        ax.plot(_cells(x, grid.x_values), _cells(y, grid.y_values), "k--", lw=1.5, label=label)
    if curves:
        ax.set_xlim(-0.5, nx - 0.5)
        ax.set_ylim(-0.5, ny - 0.5)
        ax.legend(fontsize=8, loc="upper right")
    ax.set_xlabel(grid.labels[0])
    ax.set_ylabel(grid.labels[1])
    ax.set_title(title)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
