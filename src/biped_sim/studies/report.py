"""`biped-sim report`: the paper's figures redrawn from fresh runs, with a Markdown summary.

Every run of the report goes to one process pool, the longest first: the walks, with the paper's
controller or one's own, and their gravity ablation; eq. (15)'s posture over forces; the
Routh-Hurwitz grid. The figures and `report.md` are drawn from the results. A `ReportPlan` says
what runs: 60 s walks by default, shrunk by a test.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from biped_sim.control.settings import Gains
from biped_sim.control.stability import kf_window
from biped_sim.paths import ROOT
from biped_sim.run_settings import load_settings
from biped_sim.show import plots
from biped_sim.sim.model import PendulumParams, load_scene
from biped_sim.sim.run import RunResult
from biped_sim.studies.ablation import (
    ablation_jobs,
    ablation_row,
    ablation_table,
    gravity_keys,
    gravity_variants,
    missing_gravity_keys,
)
from biped_sim.studies.invariance import cycle_starts, invariance, invariance_table
from biped_sim.studies.two_link import (
    POSTURE_S,
    RH_FRACTIONS,
    RH_LEAN_DEG,
    posture_job,
    posture_row,
    rh_job,
    rh_point,
    rh_row,
)
from biped_sim.studies.walks import sensing_label, walk_row, walks_table
from biped_sim.sweeping.pool import pool_size, run_many

FIGURE_FILES = {
    "fig5": "fig5.png",
    "fig1": "fig1_invariance.png",
    "posture": "eq15_posture.png",
    "rh": "rh_window.png",
}
WALKING = "flat"  # the walking scenario; the ablation sets its slope
PENDULUM = "pendulum"  # the two-link scenario (eq. 2) of the posture sweep and the RH grid


@dataclass(frozen=True)
class ReportPlan:
    """What the report runs."""

    walk_s: float = 60.0  # [s] each walk: every slope x gravity variant of the ablation
    slopes: tuple[float, ...] = (-5.0, 0.0, 5.0)  # [deg] the walks, and the ablation's grounds
    gravity: tuple[str, ...] | None = None  # the ablation's gravity terms by label (None: all)
    fig5_window_s: tuple[float, float] = (8.0, 12.0)  # [s] of the flat walk drawn in Fig. 5
    cycle_skip_s: float = 5.0  # [s] Fig. 1 averages the gait cycles after this
    posture_fx: tuple[float, ...] = (-6.0, -3.0, 0.0, 3.0, 6.0)  # [N]
    posture_fz: tuple[float, ...] = (-10.0, 0.0, 10.0)  # [N], every F_x with every F_z
    posture_s: float = POSTURE_S  # [s] each posture run, the force from 1 s
    rh_kp: tuple[float, ...] = (5.0, 10.0, 20.0, 40.0)  # [N m/rad], kd from the controller file
    rh_fractions: tuple[float, ...] = RH_FRACTIONS  # kf as fractions of the window's width
    rh_s: float = 15.0  # [s] each RH run (kp >= 5: the slowest stable triple settles by then)


def _unablated(path: Path, settings: Any, missing: list[str]) -> str | None:
    """Why the gravity ablation was not run for a controller file without the paper's gravity
    keys (None where it has them)."""
    if not missing:
        return None
    return (
        f"The gravity ablation was not run: it sets the paper's gravity keys "
        f"({', '.join(gravity_keys())}), and `{_shown(path)}`, a `{settings.type}` controller, "
        f"has no {' and no '.join(missing)}."
    )


def write_report(
    out: Path, plan: ReportPlan = ReportPlan(), workers: int | None = None, controller: str = "walk"
) -> dict[str, Any]:
    """Run the plan, the walks with `controller` (a name in controllers/ or a path), write the
    figures and `out/report.md`; return the numbers reported. A bad controller is a one-line
    `ConfigError` before any run; one without the paper's gravity keys walks, unablated."""
    start = time.perf_counter()
    _, settings, _, path = load_settings(WALKING, {}, controller)
    missing = missing_gravity_keys(settings)
    variants = () if missing else _gravity(plan.gravity)
    # an ablation run whose gravity term the controller file already has is that slope's walk
    own = {
        label for label, sets in variants if all(getattr(settings, k) == v for k, v in sets.items())
    }
    walk_jobs = [
        (WALKING, {"slope_deg": s, "seconds": plan.walk_s}, controller) for s in plan.slopes
    ]
    ablated = ablation_jobs(WALKING, controller, plan.walk_s, plan.slopes, variants)
    params = PendulumParams.from_model(load_scene("pendulum"))
    gains = load_settings(PENDULUM, {})[1].balance
    forces = [(fx, fz) for fz in plan.posture_fz for fx in plan.posture_fx]
    points = [rh_point(params, kp, gains.kd, f) for kp in plan.rh_kp for f in plan.rh_fractions]
    jobs = (
        walk_jobs
        + [job for label, job in ablated if label not in own]
        + [posture_job(fx, fz, plan.posture_s) for fx, fz in forces]
        + [rh_job(point, plan.rh_s) for point in points]
    )
    results = iter(run_many(jobs, workers))
    walked = {job[1]["slope_deg"]: next(results) for job in walk_jobs}
    ablation = [
        (label, job, walked[job[1]["slope_deg"]] if label in own else next(results))
        for label, job in ablated
    ]
    posture = [posture_row(params, fx, fz, next(results)) for fx, fz in forces]
    rh = [rh_row(point, next(results)) for point in points]

    profiles, unfit = _figures(out, plan, walked, posture, rh, params, gains)
    sensing = sensing_label("no noise", settings.filter.cutoff_hz)
    numbers: dict[str, Any] = {
        "controller": _shown(path),
        "walks": [walk_row(slope, sensing, r) for slope, r in walked.items()],
        "ablation": [ablation_row(label, job, r) for label, job, r in ablation],
        "unablated": _unablated(path, settings, missing),
        "invariance": profiles and {k: v for k, v in profiles.items() if k != "profiles"},
        "posture": posture,
        "rh": rh,
        "rh_window_at_gains": kf_window(params, gains.kp, gains.kd, 0.0, 0.0),
        "workers": pool_size(jobs, workers),
        "runs": len(jobs),
    }
    numbers["wall_s"] = time.perf_counter() - start
    (out / "report.md").write_text(markdown(plan, numbers, gains.model_dump(), unfit))
    return numbers


def _gravity(labels: tuple[str, ...] | None) -> tuple[tuple[str, dict[str, Any]], ...]:
    """The ablation's gravity variants of these labels (None: all of them)."""
    return tuple(v for v in gravity_variants() if labels is None or v[0] in labels)


def _figures(
    out: Path,
    plan: ReportPlan,
    walked: dict[float, RunResult],
    posture: list[dict[str, Any]],
    rh: list[dict[str, Any]],
    params: PendulumParams,
    gains: Gains,
) -> tuple[dict[str, Any] | None, dict[float, RunResult]]:
    """Draw the report's figures into `out`: Fig. 5 from the flat walk, Fig. 1 from the three
    (unless one cannot show two gait cycles), eq. (15) and the Routh-Hurwitz window. Returns
    Fig. 1's profiles (None without it) and the walks unfit for it."""
    out.mkdir(parents=True, exist_ok=True)
    flat = walked[0.0]
    if math.isfinite(flat.summary.get("cop_ds_rms_mm", math.nan)):
        plots.plot_cop_tracking(flat, out / FIGURE_FILES["fig5"], plan.fig5_window_s)
    unfit = {
        slope: r
        for slope, r in walked.items()
        if r.outcome != "ok" or len(cycle_starts(r, plan.cycle_skip_s)) < 2
    }
    profiles = None if unfit else invariance(walked, plan.cycle_skip_s)
    if profiles is not None:
        plots.plot_invariance(profiles, out / FIGURE_FILES["fig1"])
    plots.plot_posture(posture, out / FIGURE_FILES["posture"])
    kp = np.geomspace(min(plan.rh_kp) / 2, max(plan.rh_kp) * 2, 200)
    window = np.array([kf_window(params, k, gains.kd, 0.0, 0.0) for k in kp])
    plots.plot_rh_window(
        kp, window[:, 0], window[:, 1], rh, out / FIGURE_FILES["rh"], gains.kd, (gains.kp, gains.kf)
    )
    return profiles, unfit


def _shown(path: Path) -> str:
    """A controller file as the report names it: `controllers/walk.toml`, or the path given."""
    return path.relative_to(ROOT).as_posix() if path.is_relative_to(ROOT) else str(path)


def markdown(
    plan: ReportPlan, n: dict[str, Any], gains: dict[str, float], unfit: dict[float, RunResult]
) -> str:
    """The summary: what ran, then each figure with its numbers."""
    walks = {r["slope_deg"]: r for r in n["walks"]}
    lines = [
        "# biped_sim report",
        "",
        (
            f"Written by `biped-sim report`: {n['runs']} runs from scratch in {n['wall_s']:.0f} s wall "
            f"on {n['workers']} worker processes ({os.cpu_count()} cores; the time depends on what "
            "else the machine runs)."
        ),
        "",
        *_what_ran(plan, n, gains, walks),
        "",
        f"## Walking: flat, +5 and -5 degrees ({plan.walk_s:g} s)",
        "",
        walks_table(n["walks"], plan.walk_s),
        "",
        "## Fig. 5: the CoP follows P_d in double support",
        "",
        *_fig5(walks),
        "",
        "## Fig. 1: the lateral CoP over a gait cycle on three grounds",
        "",
        *_invariance(n["invariance"], unfit, plan.cycle_skip_s),
        "",
        f"## The ablation: which gravity term walks ({plan.walk_s:g} s)",
        "",
        n["unablated"] or ablation_table(n["ablation"], plan.walk_s),
        "",
        *_posture(n["posture"]),
        "",
        *_routh_hurwitz(n["rh"], gains, n["rh_window_at_gains"]),
        "",
    ]
    return "\n".join(lines)


def _what_ran(
    plan: ReportPlan, n: dict[str, Any], gains: dict[str, float], walks: dict[float, Any]
) -> list[str]:
    """The report's table of what ran for each figure."""
    terms = len({r["gravity"] for r in n["ablation"]})
    return [
        "## What ran",
        "",
        "| figure / table | runs |",
        "|---|---|",
        (
            f"| walks | `{WALKING}` at {_list(sorted(walks), '+.0f')} deg, {plan.walk_s:g} s each, "
            f"`{n['controller']}` |"
        ),
        (
            "| ablation | not run (below) |"
            if n["unablated"]
            else f"| ablation | the walks x {terms} gravity term(s); a term the controller file "
            "already has is its walk |"
        ),
        (
            f"| Fig. 5 | the flat walk, drawn over {plan.fig5_window_s[0]:g}-{plan.fig5_window_s[1]:g} s; "
            f"RMS and lag over the whole {plan.walk_s:g} s |"
        ),
        f"| Fig. 1 | the three walks, gait cycles after {plan.cycle_skip_s:g} s averaged |",
        (
            f"| eq. (15) | `{PENDULUM}` (eq. 2), {plan.posture_s:g} s each, a force from 1 s: "
            f"F_x in {_list(plan.posture_fx, '+g')} N x F_z in {_list(plan.posture_fz, '+g')} N |"
        ),
        (
            f"| Routh-Hurwitz | `{PENDULUM}`, {plan.rh_s:g} s each, no force, from a {RH_LEAN_DEG:g} deg "
            f"lean: K_d {gains['kd']:g} (the controller file's), K_p in {_list(plan.rh_kp, 'g')}, "
            f"K_f at {_list(plan.rh_fractions, 'g')} of the stable window's width; settled: at rest "
            "within 0.02 deg over the last 2 s |"
        ),
    ]


def _posture(posture: list[dict[str, Any]]) -> list[str]:
    """Eq. (15)'s section: the figure, the largest error and the runs' table."""
    err = max(abs(r["theta_deg"] - r["predicted_deg"]) for r in posture)
    return [
        "## Eq. (15): the stationary posture",
        "",
        f"![Eq. (15)]({FIGURE_FILES['posture']})",
        "",
        f"{len(posture)} runs; the largest |simulated - predicted| is {err:.2g} deg.",
        "",
        (
            "| F_x [N] | F_z [N] | predicted [deg] | simulated [deg] | ankle torque [N m] | CoP [mm] "
            "| outcome |"
        ),
        "|---|---|---|---|---|---|---|",
        *(
            f"| {r['fx_n']:+.1f} | {r['fz_n']:+.1f} | {r['predicted_deg']:+.3f} "
            f"| {r['theta_deg']:+.3f} | {r['ankle_torque_nm']:+.1e} | {r['cop_mm']:+.3f} "
            f"| {r['outcome']} |"
            for r in posture
        ),
    ]


def _routh_hurwitz(
    rh: list[dict[str, Any]], gains: dict[str, float], window: tuple[float, float]
) -> list[str]:
    """The Routh-Hurwitz section: the figure, the agreement, the gains' window and the table."""
    agree = sum(r["settled"] is r["predicted"] for r in rh)
    lo, hi = window
    return [
        "## The Routh-Hurwitz window",
        "",
        f"![Routh-Hurwitz window]({FIGURE_FILES['rh']})",
        "",
        (
            f"{agree} of {len(rh)} simulations agree with the Routh-Hurwitz verdict. The controller "
            f"file's gains (K_p {gains['kp']:g}, K_d {gains['kd']:g}, K_f {gains['kf']:g}) sit in the "
            f"window {lo:.3f} < K_f < {hi:.3f} m/s. Diverged: not fallen, but not at rest at the "
            "end (a slow lean or a growing oscillation)."
        ),
        "",
        *_rh_table(rh),
    ]


def _list(values: Any, fmt: str) -> str:
    return ", ".join(format(v, fmt) for v in values)


def _fig5(walks: dict[float, dict[str, Any]]) -> list[str]:
    flat = walks[0.0]
    if not math.isfinite(flat["cop_ds_rms_mm"]):
        return ["Not drawn: the flat walk has no P_d in double support to follow."]
    return [
        f"![Fig. 5]({FIGURE_FILES['fig5']})",
        "",
        f"Flat ground: double-support CoP error {flat['cop_ds_rms_mm']:.1f} mm RMS, lag "
        f"{flat['cop_ds_lag_ms']:+.0f} ms (negative: the CoP leads P_d); on the slopes "
        + ", ".join(
            f"{s:+.0f} deg {w['cop_ds_rms_mm']:.1f} mm, {w['cop_ds_lag_ms']:+.0f} ms"
            for s, w in walks.items()
            if s != 0.0
        )
        + ".",
    ]


def _invariance(
    inv: dict[str, Any] | None, unfit: dict[float, RunResult], skip_s: float
) -> list[str]:
    if inv is None:
        return [
            "Not drawn: "
            + ", ".join(
                f"the {s:+.0f} deg walk {r.outcome} at {r.fell_at_s:.1f} s"
                if r.outcome != "ok"
                else f"the {s:+.0f} deg walk has no whole gait cycle after {skip_s:g} s"
                for s, r in unfit.items()
            )
            + "."
        ]
    return [
        f"![Fig. 1]({FIGURE_FILES['fig1']})",
        "",
        "RMS difference of the cycle-averaged profiles from flat ground's (in % of its range):",
        "",
        invariance_table(inv),
    ]


def _rh_table(rh: list[dict[str, Any]]) -> list[str]:
    """Outcomes by K_p (rows) and K_f's fraction of the window (columns)."""
    fractions = sorted({r["fraction"] for r in rh})
    kps = sorted({r["kp"] for r in rh})
    cell = {(r["kp"], r["fraction"]): r for r in rh}

    def text(r: dict[str, Any]) -> str:
        said = "settled" if r["settled"] else r["outcome"]
        said += f" {r['fell_at_s']:.1f} s" if r["fell_at_s"] else ""
        return said if r["settled"] is r["predicted"] else f"**{said}** (RH: the opposite)"

    return [
        "| K_p \\ K_f / window | " + " | ".join(f"{f:g}" for f in fractions) + " |",
        "|---" * (len(fractions) + 1) + "|",
        *(f"| {kp:g} | " + " | ".join(text(cell[kp, f]) for f in fractions) + " |" for kp in kps),
    ]
