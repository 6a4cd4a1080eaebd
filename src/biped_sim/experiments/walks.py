"""The walking outcomes on the three grounds under each load-cell variant, as a table."""

from __future__ import annotations

import math
from typing import Any

from biped_sim.experiments.invariance import GROUNDS
from biped_sim.experiments.pool import Job, run_many
from biped_sim.settings import load_settings
from biped_sim.sim.run import RunResult

SENSING_VARIANTS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("no noise", {}),
    ("1 N noise", {"noise_n": 1.0}),
    ("1 N noise", {"noise_n": 1.0, "filter.cutoff_hz": 0.0}),
)
"""The walks' load-cell variants: the label's noise, and the overrides (the controller file's
filter unless they set one)."""


def walks(
    controller: str | None,
    seconds: float,
    workers: int | None = None,
    sets: dict[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """The three grounds under each sensing variant: the walking outcomes of issue 3."""
    labelled = walk_jobs(controller, seconds, sets)
    results = run_many([job for _, job in labelled], workers)
    return [
        walk_row(slope, label, r) for ((slope, label), _), r in zip(labelled, results, strict=True)
    ]


def walk_jobs(
    controller: str | None, seconds: float, sets: dict[str, Any] | None = None
) -> list[tuple[tuple[float, str], Job]]:
    """The walks' runs, each with its (slope, sensing variant's label): grounds x variants."""
    cutoff = load_settings(GROUNDS[0][0], sets or {}, controller)[1].filter.cutoff_hz
    return [
        (
            (slope, sensing_label(label, overrides.get("filter.cutoff_hz", cutoff))),
            (name, (sets or {}) | {"seconds": seconds} | overrides, controller),
        )
        for name, slope in GROUNDS
        for label, overrides in SENSING_VARIANTS
    ]


def sensing_label(noise: str, cutoff_hz: float) -> str:
    """A walk's load cells as its table names them: `no noise, 25 Hz filter`."""
    return f"{noise}, " + (f"{cutoff_hz:g} Hz filter" if cutoff_hz else "filter off")


def walk_row(slope_deg: float, sensing: str, result: RunResult) -> dict[str, Any]:
    """One walk's ground, sensing variant and WALK_KEYS outcomes, a row of `walks_table`."""
    return {"slope_deg": slope_deg, "sensing": sensing} | {
        k: result.summary.get(k) for k in WALK_KEYS
    }


WALK_KEYS = (
    "outcome",
    "fell_at_s",
    "steps",
    "distance_m",
    "lateral_m",
    "speed_mps",
    "min_swing_clearance_mm",
    "saturation",
    "cop_ds_rms_mm",
    "cop_ds_lag_ms",
)


def walks_table(rows: list[dict[str, Any]], seconds: float) -> str:
    """The walking outcomes as a Markdown table."""

    def num(v: Any, fmt: str) -> str:
        return "" if v is None or not math.isfinite(v) else format(v, fmt)

    lines = [
        (
            f"| slope [deg] | load cells | outcome ({seconds:g} s) | steps | distance [m] | lateral [% of distance] "
            "| speed [mm/s] | min swing clearance [mm] | saturation [%] | DS CoP error RMS [mm] | DS CoP lag [ms] |"
        ),
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        outcome = r["outcome"] + (f" at {r['fell_at_s']:.1f} s" if r["fell_at_s"] else "")
        lateral = (
            100 * abs(r["lateral_m"]) / r["distance_m"]
            if r["distance_m"] and r["distance_m"] > 0
            else None
        )
        lines.append(
            f"| {r['slope_deg']:+.0f} | {r['sensing']} | {outcome} | {r['steps']} | {num(r['distance_m'], '.2f')} "
            f"| {num(lateral, '.1f')} | {num(1000 * r['speed_mps'], '.0f')} | {num(r['min_swing_clearance_mm'], '.1f')} "
            f"| {num(100 * r['saturation'], '.2f')} | {num(r['cop_ds_rms_mm'], '.1f')} | {num(r['cop_ds_lag_ms'], '+.0f')} |"
        )
    return "\n".join(lines)
