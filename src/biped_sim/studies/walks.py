"""The walking outcomes on the three grounds under each load-cell variant, as a table. Its runs
are the spec `sweeps/walks.toml` (`analysis = "walks"`); the report tabulates its own walks."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from biped_sim.sim.run import RunResult
from biped_sim.sweeping.registry import ANALYSES, Analysis, Tabulated
from biped_sim.sweeping.results_file import SUMMARY_COLUMNS

if TYPE_CHECKING:
    from biped_sim.sweeping.spec import SweepSpec


def sensing_label(noise: str, cutoff_hz: float) -> str:
    """A walk's load cells as its table names them: `no noise, 25 Hz filter`."""
    return f"{noise}, " + (f"{cutoff_hz:g} Hz filter" if cutoff_hz else "filter off")


def walk_row(slope_deg: float, sensing: str, result: RunResult) -> dict[str, Any]:
    """One walk's ground, sensing variant and WALK_KEYS outcomes, a row of `walks_table`."""
    return {"slope_deg": slope_deg, "sensing": sensing} | {
        k: result.summary.get(k) for k in WALK_KEYS
    }


def tabulate(spec: SweepSpec, rows: list[dict[str, Any]]) -> Tabulated:
    """The walks table from the spec's runs: each run's slope and load cells (its noise and
    its controller's filter, from its settings) and its WALK_KEYS."""
    table = []
    for r in rows:
        scenario, controller = spec.settings(r["overrides"])
        noise = f"{scenario.noise_n:g} N noise" if scenario.noise_n else "no noise"
        sensing = sensing_label(noise, controller.filter.cutoff_hz)
        table.append(
            {"slope_deg": scenario.slope_deg, "sensing": sensing} | {k: r[k] for k in WALK_KEYS}
        )
    return Tabulated(walks_table(table, spec.fixed["seconds"]), {"rows": table})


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
"""The summary fields a walks table shows."""
MORE_COLUMNS = tuple(k for k in WALK_KEYS if k not in SUMMARY_COLUMNS)
"""Those a results file does not hold already (`results_file.SUMMARY_COLUMNS`)."""


def num(v: Any, fmt: str) -> str:
    """A table cell's number, `fmt` formatted; empty for none or a non-finite one."""
    return "" if v is None or not math.isfinite(v) else format(v, fmt)


def walks_table(rows: list[dict[str, Any]], seconds: float) -> str:
    """The walking outcomes as a Markdown table."""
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


ANALYSES.add("walks", Analysis(tabulate, figures=MORE_COLUMNS))
