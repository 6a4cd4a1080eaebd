"""Standing (docs: the claims): the biped still on slopes under one controller file
(`scenarios/stand.toml`), a study spec's table (`sweeps/standing.toml`): the load cells' sum
against the weight, the torso's drift, the CoP, and the posture eq. (24) finds from the CoP."""

from __future__ import annotations

import math
from typing import Any

from pydantic import Field

from biped_sim.robots.biped.judge import BipedSummary
from biped_sim.settings_files import _Settings
from biped_sim.sim.run import RunResult
from biped_sim.sweeping.pool import Job, run_many
from biped_sim.sweeping.registry import STUDIES, Study


class StandingPlan(_Settings):
    """The slopes: the `[study]` table of sweeps/standing.toml."""

    seconds: float = Field(gt=5.0)  # [s] each run (the drift over all but the first 5 s)
    slopes: list[float] = Field(min_length=1)  # [deg]


def study(plan: StandingPlan, workers: int | None = None) -> dict[str, Any]:
    """Each slope's stand."""
    jobs: list[Job] = [
        ("stand", {"seconds": plan.seconds, "slope_deg": s}, None) for s in plan.slopes
    ]
    results = run_many(jobs, workers)
    rows = [row(s, r) for s, r in zip(plan.slopes, results, strict=True)]
    return {"plan": plan.model_dump(mode="json"), "rows": rows}


def row(slope_deg: float, result: RunResult) -> dict[str, Any]:
    """A stand's figures: the load sum against the weight W and against W cos(slope)."""
    s = result.summary
    assert isinstance(s, BipedSummary), "a stand is the biped's"
    weight = s.model["weight_n"]
    return {
        "slope_deg": slope_deg,
        "outcome": result.outcome,
        "load_sum_n": s.load_sum_n,
        "of_weight_pct": 100.0 * (s.load_sum_n / weight - 1.0),
        "of_normal_pct": 100.0
        * (s.load_sum_n / (weight * math.cos(math.radians(slope_deg))) - 1.0),
        "drift_mm": s.torso_drift_mm,
        "cop_mm": max(abs(c) for c in s.final.cop_mm),
        "tilt_deg": s.final.tilt_deg,
    }


def rounded(x: float, digits: int) -> str:
    """`x` to `digits` decimals, a zero without its sign."""
    return f"{round(x, digits) + 0.0:.{digits}f}"


def line(r: dict[str, Any]) -> str:
    """A standing table's line."""
    return (
        f"| {r['slope_deg']:+g} | {r['outcome']} {r['load_sum_n']:.3f} "
        f"| {rounded(r['of_weight_pct'], 2)} | {rounded(r['of_normal_pct'], 4)} "
        f"| {r['drift_mm']:.4f} | {rounded(r['cop_mm'], 4)} | {r['tilt_deg']:.2f} |"
    )


def table(out: dict[str, Any]) -> str:
    """The standing study's Markdown table."""
    head = (
        f"| slope [deg] | {out['plan']['seconds']:g} s: load sum [N] | vs W [%] | vs W cos(slope) [%] "
        "| drift after 5 s [mm] | CoP [mm] | torso tilt [deg] |\n|---|---|---|---|---|---|---|"
    )
    return "\n".join([head, *map(line, out["rows"])])


STUDIES.add("standing", Study(StandingPlan, study, table))
