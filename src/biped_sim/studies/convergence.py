"""The convergence study (`biped-sim sweep convergence`): the physics (MuJoCo's timestep,
friction cone, impratio, solver iterations and tolerance) chosen by how little it changes what
the simulation shows.

Every case of a scenario library (walks on the paper's grounds and at the robustness limits and
just past them, cross-slopes, pushes, low friction, a payload, standing, the two-link eq. (15)
posture and Routh-Hurwitz grid) runs under each candidate `physics` table and under a fine
reference (0.25 ms, elliptic cones, impratio 100), and the reference under `PERTURBATIONS`
too, its own noise floor. A candidate is within tolerance when every case ends with the
reference's outcome and its metrics stay within `TOLERANCES` of the reference's, or within the
floor where that is wider. Two stages: the timestep x cone x impratio grid, then the solver's
iterations and tolerance around the cheapest candidate of the first (by the library's physics
time). The candidates within tolerance are then timed again one after another (`choose`): the
cheapest is chosen, unless the MJCF's own physics saves no more than `SAVING`.
"""

from __future__ import annotations

import math
import statistics
from functools import cache
from typing import Any

from pydantic import Field

from biped_sim.robots.biped.judge import BipedSummary
from biped_sim.run_settings import load_settings
from biped_sim.settings_files import _Settings
from biped_sim.sim.model import PendulumParams, load_scene, physics_of
from biped_sim.sim.run import RunResult
from biped_sim.studies.two_link import (
    RH_FRACTIONS,
    posture_job,
    posture_row,
    rh_job,
    rh_point,
    rh_row,
)
from biped_sim.sweeping.pool import Job, run_many

REFERENCE = {"timestep_s": 0.00025, "cone": "elliptic", "impratio": 100.0}
"""The fine physics every candidate is judged against."""

TOLERANCES = {
    "steps": 1,  # per case
    "distance_pct": 2.0,  # [%]
    "clearance_mm": 1.0,
    "cop_rms_mm": 1.0,
    "theta_deg": 0.01,  # eq. (15)'s posture and the standing tilt
}
"""How far a candidate's metric may be from the reference's, in every case that did not fall,
unless the reference strays further from itself there (`noise_floor`); every case must also end
with the reference's outcome (and meet or miss its criterion alike). Drift, lag, slip and fall
times are reported beside."""
PERTURBATIONS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("1e-6 N of load-cell noise, seed 0", {"noise_n": 1e-6, "seed": 0}),
    ("1e-6 N of load-cell noise, seed 1", {"noise_n": 1e-6, "seed": 1}),
    ("solver tolerance 1e-10", {"physics.tolerance": 1e-10}),
)
"""Negligible changes to the reference run: a 60 s walk is sensitive to them (its phase
switches on thresholds), and how far they move each metric is the floor no physics can beat."""


PUSH_S = (5.0, 0.1)
"""[s] each push's start and duration (on flat ground)."""


class Walk(_Settings):
    """A walk of the library: a scenario and its keys."""

    name: str = Field(min_length=1)
    scenario: str = Field(min_length=1)
    set: dict[str, Any] = Field(default_factory=dict)


class Push(_Settings):
    """A push on flat ground (`PUSH_S`)."""

    name: str = Field(min_length=1)
    impulse_ns: list[float] = Field(min_length=3, max_length=3)  # [N s] world frame


class Stand(_Settings):
    """Standing on a slope."""

    name: str = Field(min_length=1)
    slope_deg: float


class Posture(_Settings):
    """Eq. (15): the two-link model under a constant force (F_x, 0, F_z)."""

    force_x_n: float
    force_z_n: float


class ConvergencePlan(_Settings):
    """The cases and the candidates the study runs: the spec's `[study]` table (sweeps/convergence.toml)."""

    walk_s: float = Field(gt=0.0)  # [s] each walk
    push_s: float = Field(gt=5.1)  # [s] each push run (the push from 5 s)
    stand_s: float = Field(gt=0.0)  # [s]
    posture_s: float = Field(gt=1.0)  # [s] each eq. (15) run, the force from 1 s
    rh_s: float = Field(gt=0.0)  # [s] each Routh-Hurwitz run
    timed_s: float = Field(gt=0.0)  # [s] each walk timed again to choose (`timed`)
    rh_kp: list[float]  # [N m/rad] the Routh-Hurwitz rows, kd from the controller file
    walks: list[Walk]
    pushes: list[Push]
    stands: list[Stand]
    postures: list[Posture]
    grid: list[dict[str, Any]] = Field(min_length=1)  # stage one's candidates (physics keys)
    solver: list[dict[str, Any]]  # stage two's, each over stage one's choice


def cases(plan: ConvergencePlan) -> list[tuple[str, str, Job]]:
    """(name, kind, job) of every case: kind `walk`, `stand`, `posture` or `rh`."""
    out: list[tuple[str, str, Job]] = [
        (w.name, "walk", (w.scenario, {"seconds": plan.walk_s} | w.set, None)) for w in plan.walks
    ]
    for p in plan.pushes:
        push = {
            "push.impulse_ns": p.impulse_ns,
            "push.start_s": PUSH_S[0],
            "push.duration_s": PUSH_S[1],
        }
        out.append((p.name, "walk", ("flat", {"seconds": plan.push_s} | push, None)))
    for s in plan.stands:
        job = ("stand", {"seconds": plan.stand_s, "slope_deg": s.slope_deg}, None)
        out.append((s.name, "stand", job))
    for f in plan.postures:
        fx, fz = f.force_x_n, f.force_z_n
        out.append((f"eq. (15) {fx:+g},{fz:+g} N", "posture", posture_job(fx, fz, plan.posture_s)))
    params, kd = _pendulum()
    for kp in plan.rh_kp:
        for fraction in RH_FRACTIONS:
            point = rh_point(params, kp, kd, fraction)
            out.append((f"RH {kp:g},{fraction:+g}", "rh", rh_job(point, plan.rh_s)))
    return out


@cache
def _pendulum() -> tuple[PendulumParams, float]:
    """The two-link model's parameters and the pendulum controller's kd."""
    return PendulumParams.from_model(load_scene("pendulum")), load_settings("pendulum", {})[
        1
    ].balance.kd


def metrics(kind: str, job: Job, result: RunResult) -> dict[str, Any]:
    """What is compared of one case: its outcome and the metrics of its kind."""
    s = result.summary
    out: dict[str, Any] = {
        "outcome": result.outcome,
        "success": s.success,
        "fell_at_s": result.fell_at_s,
        "physics_s": s.physics_s,
    }
    if kind == "walk":
        assert isinstance(s, BipedSummary), "a walk is the biped's"
        out |= {
            "steps": s.steps,
            "distance_m": s.distance_m,
            "lateral_m": s.lateral_m,
            "clearance_mm": s.min_swing_clearance_mm,
            "cop_rms_mm": s.cop_ds_rms_mm,
            "lag_ms": s.cop_ds_lag_ms,
            "slip_mm": s.max_slip_mm,
        }
    elif kind == "stand":
        assert isinstance(s, BipedSummary), "a stand is the biped's"
        out |= {"theta_deg": s.final.tilt_deg, "drift_mm": s.torso_drift_mm}
    elif kind == "posture":
        fx, _, fz = job[1]["force_n"]
        out |= {"theta_deg": posture_row(_pendulum()[0], fx, fz, result)["theta_deg"]}
    else:
        out |= {"settled": rh_row({}, result)["settled"]}
    return out


def _dev(a: Any, b: Any) -> float:
    if a is None or b is None or not (math.isfinite(a) and math.isfinite(b)):
        return 0.0 if a is None and b is None else math.inf
    return abs(a - b)


def _ending(case: dict[str, Any]) -> tuple[Any, ...]:
    return case["outcome"], case["success"], case.get("settled")


def deviations(r: dict[str, Any], g: dict[str, Any]) -> dict[str, float] | None:
    """Each metric of case `g` against the same case `r` under the reference; None when they
    end differently. A fall compares only its time."""
    if _ending(r) != _ending(g):
        return None
    if r["fell_at_s"] is not None:
        return {"fall_s": _dev(r["fell_at_s"], g["fell_at_s"])}
    out = {}
    if "steps" in r:
        out = {
            "steps": _dev(r["steps"], g["steps"]),
            "distance_pct": 100.0 * _dev(r["distance_m"], g["distance_m"]) / abs(r["distance_m"]),
            "lateral_mm": 1000.0 * _dev(r["lateral_m"], g["lateral_m"]),
        } | {
            key: _dev(r[key], g[key]) for key in ("clearance_mm", "cop_rms_mm", "lag_ms", "slip_mm")
        }
    if "theta_deg" in r:
        out["theta_deg"] = _dev(r["theta_deg"], g["theta_deg"])
    return out


def noise_floor(ref: list[dict[str, Any]], replicas: list[list[dict[str, Any]]]) -> list[Any]:
    """Per case, how far the reference strays from itself under `PERTURBATIONS`: the largest
    deviation of each metric over the replicas, or None where a replica ended differently."""
    out: list[Any] = []
    for i, r in enumerate(ref):
        devs = [deviations(r, rep[i]) for rep in replicas]
        if any(d is None for d in devs):
            out.append(None)
        else:
            out.append({k: max(d[k] for d in devs if d) for k in devs[0] or {}})
    return out


def compare(
    ref: list[dict[str, Any]], got: list[dict[str, Any]], floor: list[Any]
) -> dict[str, Any]:
    """The largest deviation of each metric over the cases; the cases that end differently
    from the reference (where no perturbed replica of it did); each metric of a case beyond
    both its `TOLERANCES` and the reference's own noise floor there; within: none of either."""
    dev: dict[str, float] = {}
    differ, beyond = [], []
    for r, g, f in zip(ref, got, floor, strict=True):
        d = deviations(r, g)
        if d is None:
            if f is not None:
                differ.append(r["case"])
            continue
        for key, value in d.items():
            dev[key] = max(dev.get(key, 0.0), value)
            if f is not None and key in TOLERANCES and value > max(TOLERANCES[key], f[key]):
                beyond.append((key, value, r["case"]))
    cost = sum(g["physics_s"] for g in got) / sum(r["physics_s"] for r in ref)
    within = not differ and not beyond
    return {
        "deviation": dev,
        "differ": differ,
        "beyond": beyond,
        "within": within,
        "physics_cost": cost,
    }


def study(plan: ConvergencePlan, workers: int | None = None) -> dict[str, Any]:
    """Run the library under the reference, its perturbed replicas and every candidate of both
    stages (the second around the first's cheapest within tolerance); return the runs judged and
    the physics chosen (`rejudge`)."""
    library = cases(plan)

    def run(variants: list[dict[str, Any]]) -> list[list[dict[str, Any]]]:
        jobs = [(job[0], job[1] | v, job[2]) for v in variants for _, _, job in library]
        results = iter(run_many(jobs, workers))
        return [
            [{"case": name} | metrics(kind, job, next(results)) for name, kind, job in library]
            for _ in variants
        ]

    def physics(p: dict[str, Any]) -> dict[str, Any]:
        return {f"physics.{k}": v for k, v in p.items()}

    grid = [REFERENCE] + [p for p in plan.grid if p != REFERENCE]
    runs = run([physics(p) for p in grid] + [physics(REFERENCE) | v for _, v in PERTURBATIONS])
    out: dict[str, Any] = {
        "plan": plan.model_dump(),
        "perturbations": [label for label, _ in PERTURBATIONS],
        "replicas": runs[len(grid) :],
        "rows": [{"physics": p, "cases": c} for p, c in zip(grid, runs[: len(grid)], strict=True)],
    }
    best = min(
        (r for r in judge_candidates(out)["rows"] if r["within"]), key=lambda r: r["physics_cost"]
    )
    stage2 = [best["physics"] | s for s in plan.solver]
    out["rows"] += [
        {"physics": p, "cases": c}
        for p, c in zip(stage2, run([physics(p) for p in stage2]), strict=True)
    ]
    return rejudge(out)


def judge_candidates(out: dict[str, Any]) -> dict[str, Any]:
    """A study's runs (`rows` of physics and cases, the first the reference's, and its
    `replicas`) judged by `TOLERANCES` against the reference's noise floor."""
    ref = out["rows"][0]["cases"]
    floor = noise_floor(ref, out["replicas"])
    rows = [
        {"physics": r["physics"], "cases": r["cases"]} | compare(ref, r["cases"], floor)
        for r in out["rows"]
    ]
    spread = {
        k: max((f[k] for f in floor if f is not None and k in f), default=0.0)
        for k in rows[0]["deviation"]
    }
    return out | {
        "tolerances": TOLERANCES,
        "floor": floor,
        "floor_max": spread,
        "varies": [r["case"] for r, f in zip(ref, floor, strict=True) if f is None],
        "rows": rows,
    }


TIMED: tuple[tuple[str, dict[str, Any]], ...] = (("flat", {}), ("flat", {"friction": 0.5}))
"""The walks (`ConvergencePlan.timed_s` each) timed again, one after another in this process, to compare the candidates within
tolerance: the library's physics times come from runs side by side under the machine's load."""
TIMED_REPEATS = 3
SAVING = 0.10
"""A candidate replaces the MJCF's physics only when it saves more than this of its physics
time: repeated timings of one run spread by up to 10 % here."""


def timed(candidates: list[dict[str, Any]], seconds: float) -> list[float]:
    """[s] each candidate's physics time in the `TIMED` walks, the median of `TIMED_REPEATS`
    rounds, the candidates interleaved in each."""
    from biped_sim.api import load_scenario, simulate

    times: list[list[float]] = [[] for _ in candidates]
    for _ in range(TIMED_REPEATS):
        for i, p in enumerate(candidates):
            runs = [
                simulate(
                    load_scenario(
                        name, o | {f"physics.{k}": v for k, v in p.items()}, seconds=seconds
                    )
                )
                for name, o in TIMED
            ]
            times[i].append(sum(r.summary.physics_s for r in runs))
    return [statistics.median(t) for t in times]


def choose(
    rows: list[dict[str, Any]], seconds: float
) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """The physics to use: of the candidates within tolerance, timed again (`timed`), the
    cheapest, unless the MJCF's own physics is within tolerance and it saves no more than
    `SAVING`. Also the timings, relative to the first row's (the reference)."""
    within = [r["physics"] for r in rows if r["within"]]
    times = timed(within, seconds)
    mjcf = physics_of(load_scene("biped"))
    cheapest = min(range(len(within)), key=times.__getitem__)
    own = [i for i, p in enumerate(within) if mjcf | p == mjcf]
    chosen = cheapest
    if own and times[cheapest] > (1.0 - SAVING) * times[own[0]]:
        chosen = own[0]
    timings = [
        {"physics": p, "time_x_ref": t / times[0]} for p, t in zip(within, times, strict=True)
    ]
    return dict(within[chosen]), timings


def rejudge(out: dict[str, Any]) -> dict[str, Any]:
    """A study's runs (from `study`, or saved by `--json`) judged (`judge_candidates`) and the physics
    chosen (`choose`)."""
    out = judge_candidates(out)
    chosen, timings = choose(out["rows"], out["plan"]["timed_s"])
    return out | {"timed": timings, "chosen": chosen}
