"""PNG plots of a run's traces and of a sweep's success (matplotlib, no screen needed)."""

from __future__ import annotations

import itertools
import math
import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches
import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np

from biped_sim.robots import plant_class
from biped_sim.robots.biped import DOUBLE
from biped_sim.robots.biped.judge import BipedSummary
from biped_sim.robots.biped.metrics import at_reference
from biped_sim.show.heatmap import CATEGORIES, COLOURS, SuccessGrid
from biped_sim.sim.run import RunResult

DEG, MM = math.degrees(1.0), 1000.0
DEFAULT_WINDOW_S = 5.0  # [s] runs longer than twice this are plotted over their last 5 s


def _series(result: RunResult) -> dict[str, np.ndarray]:
    s = dict(result.series)
    if "load" in s and s["load"].shape[1] == 8:
        s["load_left"], s["load_right"] = s["load"][:, :4].sum(axis=1), s["load"][:, 4:].sum(axis=1)
    if "p_d" in s and "cop_in_sole" in s:
        s["judged_cop"] = at_reference(s, "cop_in_sole")
    return s


def plot_run(
    result: RunResult,
    path: str | Path,
    window_s: tuple[float, float] | None = None,
    changed: str = "",
) -> None:
    """Stacked time traces of the run's main series, with the outcome (and the settings
    `changed` from the files, where given) in the title; double support shaded white and single
    support grey, as in the paper's Fig. 5."""
    series = _series(result)
    t = series["time"]
    if window_s is None:
        window_s = (
            (t[-1] - DEFAULT_WINDOW_S, t[-1]) if t[-1] > 2 * DEFAULT_WINDOW_S else (t[0], t[-1])
        )
    keep = (t >= window_s[0]) & (t <= window_s[1])
    panels = [
        (label, [c for c in curves if c[0] in series])
        for label, curves in plant_class(result.summary.model_kind).panels
    ]
    panels = [p for p in panels if p[1]]
    fig, axes = plt.subplots(
        len(panels), 1, sharex=True, figsize=(10, 1.9 * len(panels)), squeeze=False
    )
    single = series["support"][keep] != DOUBLE if "support" in series else None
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
    title = f"{s.scenario} / {s.controller}, slope {s.slope_deg:+.1f} deg: {s.outcome}"
    fig.suptitle(title + (f"\nset: {changed}" if changed else ""))
    _save(fig, path)


def plot_invariance(out: dict, path: str | Path) -> None:
    """Fig. 1: cycle-averaged CoP and joint angles on the three grounds, plane by plane."""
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
    fig.suptitle("Fig. 1 plane by plane: the CoP and the joint angles on each ground")
    _save(fig, path)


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
    """Heat map of each pair of parameter values' runs by kind (`heatmap.CATEGORIES`: counted,
    did not fall, fell), a cell split in bands by their shares (equal cells, the values on the
    ticks), the counts when cells pool several runs, and `curves` (label, x, y) in parameter
    values over it (numeric axes only)."""
    fig, ax = plt.subplots(figsize=(7.5, 5), layout="constrained")
    _success_panel(ax, grid, curves)
    _legend(fig, grid.measure)
    ax.set_title(title)
    _save_constrained(fig, path)


def plot_success_facets(
    panels: list[tuple[str, SuccessGrid]], path: str | Path, title: str, columns: int = 4
) -> None:
    """`plot_success` for several grids on the same axes (a sweep's runs split by one swept
    parameter), one panel each with its title, `columns` to a row, one legend."""
    n = len(panels)
    cols = min(n, columns)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(
        rows,
        cols,
        figsize=(3.4 * cols + 1.2, 3.2 * rows + 0.9),
        squeeze=False,
        layout="constrained",
    )
    for k, (ax, (label, grid)) in enumerate(zip(axes.flat, panels, strict=False)):
        _success_panel(ax, grid)
        ax.set_title(label, fontsize=9)
        if k % cols:
            ax.set_ylabel("")
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    if panels:
        _legend(fig, panels[0][1].measure)
    fig.suptitle(title, fontsize=10)
    _save_constrained(fig, path)


def _save_constrained(fig: plt.Figure, path: str | Path) -> None:
    """`_save` for a figure laid out by matplotlib's constrained layout (a legend outside)."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _legend(fig: plt.Figure, measure: str) -> None:
    """The three kinds of run under `measure`, with their colours, below the panels."""
    handles = [
        matplotlib.patches.Patch(color=c, label=label)
        for c, label in zip(COLOURS, CATEGORIES[measure], strict=True)
    ]
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize=8, frameon=False)


def _success_panel(ax: plt.Axes, grid: SuccessGrid, curves: tuple[Curve2D, ...] = ()) -> None:
    """Draw one heat map into `ax`: each cell in bands of its runs' kinds, bottom to top."""
    ny, nx = grid.runs.shape
    shares = grid.shares()
    pooled = grid.runs.max() > 1
    for j, i in itertools.product(range(ny), range(nx)):
        if not grid.runs[j, i]:
            continue
        bottom = j - 0.5
        for count, colour in zip(shares[:, j, i], COLOURS, strict=True):
            height = count / grid.runs[j, i]
            ax.add_patch(
                matplotlib.patches.Rectangle(
                    (i - 0.5, bottom), 1.0, height, facecolor=colour, edgecolor="none"
                )
            )
            bottom += height
        ax.add_patch(
            matplotlib.patches.Rectangle((i - 0.5, j - 0.5), 1.0, 1.0, fill=False, edgecolor="w")
        )
        if pooled:  # upright in narrow cells, so that neighbours' texts do not overlap
            rotation = 90 if nx > 8 else 0
            text = f"{grid.hits[j, i]}/{grid.runs[j, i]}"
            ax.text(i, j, text, ha="center", va="center", fontsize=7, rotation=rotation)
    for axis, values, numeric in (
        (ax.xaxis, grid.x_values, grid.numeric[0]),
        (ax.yaxis, grid.y_values, grid.numeric[1]),
    ):
        labels = [f"{v:g}" if numeric else textwrap.fill(str(v), 24) for v in values]
        axis.set_ticks(np.arange(len(values)), labels, fontsize=7 if numeric else 6)
    for label, x, y in curves:
        ax.plot(_cells(x, grid.x_values), _cells(y, grid.y_values), "k--", lw=1.5, label=label)
    ax.set_xlim(-0.5, nx - 0.5)
    ax.set_ylim(-0.5, ny - 0.5)
    if curves:
        ax.legend(fontsize=8, loc="upper right")
    ax.set_xlabel(grid.labels[0])
    ax.set_ylabel(grid.labels[1])


def _save(fig: plt.Figure, path: str | Path) -> None:
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_cop_tracking(result: RunResult, path: str | Path, window_s: tuple[float, float]) -> None:
    """Fig. 5: the lateral CoP against P_d over `window_s`, single support shaded grey and double
    support white, the run's double-support RMS error and lag (metrics.tracking) in the title."""
    s = result.series
    t = s["time"]
    keep = (t >= window_s[0]) & (t <= window_s[1])
    fig, ax = plt.subplots(figsize=(10, 3.4))
    ax.plot(
        t[keep],
        MM * at_reference(s, "cop_in_sole")[keep],
        lw=1.0,
        label="P_CoP (true cells, eq. 23)",
    )
    ax.plot(t[keep], MM * s["p_d"][keep], lw=1.0, label="P_d (quintic reference)")
    ax.fill_between(
        t[keep],
        0,
        1,
        where=s["support"][keep] != DOUBLE,
        transform=ax.get_xaxis_transform(),
        color="0.85",
        lw=0,
        label="single support",
    )
    ax.set_xlabel("simulated time [s]")
    ax.set_ylabel("lateral CoP, sole frame [mm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right", ncol=3)
    m = result.summary
    assert isinstance(m, BipedSummary), "Fig. 5 is a walk of the biped"
    ax.set_title(
        f"Fig. 5, {m.scenario} at {m.slope_deg:+.0f} deg: in double support (white) the CoP "
        f"follows P_d with RMS error {m.cop_ds_rms_mm:.1f} mm, lag {m.cop_ds_lag_ms:+.0f} ms "
        f"(over {m.sim_s:.0f} s; negative: the CoP leads)",
        fontsize=9,
    )
    _save(fig, path)


def plot_posture(rows: list[dict], path: str | Path) -> None:
    """Eq. (15): the simulated stationary angle against the predicted one over a sweep of
    forces (line y = x), and the difference."""
    pred = np.array([r["predicted_deg"] for r in rows])
    sim = np.array([r["theta_deg"] for r in rows])
    fz = np.array([r["fz_n"] for r in rows])
    fig, (ax, res) = plt.subplots(1, 2, figsize=(10, 4.2), gridspec_kw={"width_ratios": [3, 2]})
    span = np.array([pred.min(), pred.max()]) + np.array([-1.0, 1.0])
    ax.plot(span, span, color="0.5", lw=0.8, label="y = x")
    for value in np.unique(fz):
        on = fz == value
        ax.plot(pred[on], sim[on], "o", ms=5, label=f"F_z {value:+.0f} N")
        res.plot(pred[on], 1000.0 * (sim[on] - pred[on]), "o", ms=5)
    ax.set_xlabel("predicted theta_f = atan(-F_x / (M g - F_z)) [deg]")
    ax.set_ylabel("simulated theta at the end [deg]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    res.axhline(0.0, color="0.5", lw=0.8)
    res.set_xlabel("predicted [deg]")
    res.set_ylabel("simulated - predicted [mdeg]")
    res.grid(alpha=0.3)
    fig.suptitle(
        f"Eq. (15): stationary posture under constant forces, eq. (2), {len(rows)} runs; "
        f"largest difference {np.abs(sim - pred).max():.2g} deg",
        fontsize=10,
    )
    _save(fig, path)


def plot_rh_window(
    kp: np.ndarray,
    kf_lo: np.ndarray,
    kf_hi: np.ndarray,
    rows: list[dict],
    path: str | Path,
    kd: float,
    gains: tuple[float, float] | None = None,
) -> None:
    """The Routh-Hurwitz window kf_lo(kp) < kf < kf_hi(kp) at fixed kd, shaded, with the
    simulated outcomes of `rows` (kp, kf, settled, predicted) marked; `gains` (kp, kf) starred."""
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.fill_between(kp, kf_lo, kf_hi, color="tab:green", alpha=0.18, lw=0, label="stable (RH)")
    ax.plot(kp, kf_lo, kp, kf_hi, color="tab:green", lw=1.0)
    for settled, marker, color, label in (
        (True, "o", "tab:green", "simulated: settled"),
        (False, "x", "tab:red", "simulated: fell / did not settle"),
    ):
        pts = [r for r in rows if r["settled"] is settled]
        ax.plot(
            [r["kp"] for r in pts],
            [r["kf"] for r in pts],
            ls="none",
            marker=marker,
            color=color,
            ms=7,
            label=label,
        )
    wrong = [r for r in rows if r["settled"] is not r["predicted"]]
    if wrong:
        ax.plot(
            [r["kp"] for r in wrong],
            [r["kf"] for r in wrong],
            ls="none",
            marker="o",
            ms=13,
            mfc="none",
            color="k",
            label="disagrees with RH",
        )
    if gains is not None:
        ax.plot(*gains, marker="*", ms=14, color="tab:blue", ls="none", label="controller file")
    ax.set_xscale("log")
    ax.set_xticks(sorted({r["kp"] for r in rows}), minor=False)
    ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    ax.set_xlabel("K_p [N m/rad]")
    ax.set_ylabel("K_f [m/s]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="upper left")
    agree = len(rows) - len(wrong)
    ax.set_title(
        f"Routh-Hurwitz window of eq. (2), eqs. (19)-(22), K_d = {kd:g} N m s/rad: "
        f"{agree} of {len(rows)} simulations agree",
        fontsize=10,
    )
    _save(fig, path)


def plot_attribution(data: dict, path: str | Path) -> None:
    """What carries the walk (`studies.attribution`): a row per element switched off, a
    column per cell, coloured by the share of its runs that meet the criterion; each cell its
    table text (a part of the criterion missed a line) and the range of its plain run's verdict
    over its runs, the distances [m] or fall moments."""
    rows = data["rows"]
    cells = list(rows[0]["walks"])
    share = np.array(
        [[np.mean(r["walks"][c]) if r["walks"][c] else np.nan for c in cells] for r in rows]
    )
    fig, ax = plt.subplots(figsize=(1.0 + 1.0 * len(cells), 1.2 + 0.42 * len(rows)))
    ax.pcolormesh(share, cmap="RdYlGn", vmin=0.0, vmax=1.0, edgecolors="w", alpha=0.7)
    for j, r in enumerate(rows):
        for i, c in enumerate(cells):
            label = "\n".join([*r["terse"][c].split("+"), r["detail"][c]])
            ax.text(i + 0.5, j + 0.5, label, ha="center", va="center", fontsize=5.5)
    ax.set_xticks(np.arange(len(cells)) + 0.5, cells, rotation=45, ha="right", fontsize=7)
    ax.set_yticks(np.arange(len(rows)) + 0.5, [r["element"] for r in rows], fontsize=7)
    ax.invert_yaxis()
    ax.set_title(
        "switched off alone: runs meeting the criterion (green: all), the plain run's"
        " distance [m] or fall, its verdict's range",
        fontsize=8,
    )
    _save(fig, path)
