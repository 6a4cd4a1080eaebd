"""How real it is (docs: results/realism): each `hardware` key alone, a line per key with the
values that walk and each that does not (the spec `sweeps/real.toml`, `analysis = "real"`), and
the keys together on the geared drives, a line per combination and a column per ground (the spec
`sweeps/real_geared.toml`, `analysis = "real_geared"`); a run is a frontier cell ("walks 3.15",
"no fall (saturation) 3.21", "fell 8.3 s")."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from biped_sim.studies.frontier import cell
from biped_sim.studies.walks import num
from biped_sim.sweeping.registry import ANALYSES, Analysis, Tabulated

if TYPE_CHECKING:
    from biped_sim.scenario import Hardware
    from biped_sim.sweeping.spec import SweepSpec

Rows = list[dict[str, Any]]

VALUES: dict[str, tuple[Callable[[Any], str], str]] = {
    "latency_s": (lambda v: f"{1000 * v:g}", " ms"),
    "encoder_counts": (lambda v: f"{v}", ""),
    "load_cell_rate_hz": (lambda v: f"{v:g}", " Hz"),
    "adc_bits": (lambda v: f"{v}", " bits"),
    "armature_scale": (lambda v: f"x{v:g}", ""),
}
"""Each `hardware` key the spec sets alone: its value as the table states it, and its unit."""


def swept(overrides: dict[str, Any]) -> str | None:
    """The `hardware` key a run sets alone (the geared drives' `armature_scale` with the drives
    themselves); None for the ideal robot."""
    keys = [k.removeprefix("hardware.") for k in overrides if k.startswith("hardware.")]
    return next((k for k in keys if k in VALUES), None)


def key_cell(key: str | None, hardware: Hardware) -> str:
    """A line's key as its first cell says it, with what its values count."""
    notes = {
        "encoder_counts": "counts per joint turn",
        "adc_bits": f"over +-{hardware.adc_full_scale_n:g} N",
        "armature_scale": "geared",
    }
    if key is None:
        return "none (the ideal robot)"
    return f"`{key}`" + (f", {notes[key]}" if key in notes else "")


def span(values: list[float], fmt: str) -> str:
    """The range of `values`, "2.99-3.06" (one number where both ends read the same)."""
    ends = dict.fromkeys(num(v, fmt) for v in (min(values), max(values))) if values else {}
    return "-".join(ends)


def lateral_pct(r: dict[str, Any]) -> float:
    """A run's lateral drift, % of its distance."""
    return 100 * abs(r["lateral_m"]) / r["distance_m"]


def missed(value: str, r: dict[str, Any]) -> str:
    """A run that does not walk: "12 ms: fell 4.2 s (4 steps, clearance 16.5 mm, saturation
    4.5 %)", with its drift [% of its distance] where it did not fall."""
    clearance = num(r["min_swing_clearance_mm"], ".1f")
    parts = [
        f"{r['steps']} step" + ("" if r["steps"] == 1 else "s"),
        *([f"drift {lateral_pct(r):.1f} %"] if r["outcome"] != "fell" else []),
        *([f"clearance {clearance} mm"] if clearance else []),
        f"saturation {num(100 * r['saturation'], '.1f')} %",
    ]
    return f"{value}: {cell(r)} ({', '.join(parts)})"


def key_line(key: str | None, hardware: Hardware, runs: list[tuple[str, dict[str, Any]]]) -> str:
    """One key's line: the values that walk, their steps, distance, drift, clearance and
    saturation as ranges, and each value that does not walk."""
    walked = [r for _, r in runs if r["success"]]
    ranges = [
        span([r["steps"] for r in walked], "d"),
        span([r["distance_m"] for r in walked], ".2f"),
        span([lateral_pct(r) for r in walked], ".1f"),
        span([r["min_swing_clearance_mm"] for r in walked], ".1f"),
        span([100 * r["saturation"] for r in walked], ".2f"),
    ]
    unit = "" if key is None else VALUES[key][1]
    values = ", ".join(v for v, r in runs if r["success"])
    others = "; ".join(missed(v + unit, r) for v, r in runs if not r["success"])
    values, others = (values + unit if values else "none"), (others or "none")
    return f"| {key_cell(key, hardware)} | {values} | {' | '.join(ranges)} | {others} |"


def tabulate_alone(spec: SweepSpec, rows: Rows) -> Tabulated:
    """The table of each key alone: a line per key in the spec's order, the ideal robot first."""
    by_key: dict[str | None, list[tuple[str, dict[str, Any]]]] = {}
    for r in rows:
        hardware = spec.settings(r["overrides"])[0].hardware
        key = swept(r["overrides"])
        value = "ideal" if key is None else VALUES[key][0](getattr(hardware, key))
        by_key.setdefault(key, []).append((value, r))
    hardware = spec.settings(spec.fixed)[0].hardware
    head = (
        f"| key, alone | walks ({spec.fixed['seconds']:g} s) | steps | distance [m] "
        "| lateral [% of distance] | min swing clearance [mm] | saturation [%] | does not walk |"
    )
    lines = [
        head,
        "|---|---|---|---|---|---|---|---|",
        *(key_line(key, hardware, runs) for key, runs in by_key.items()),
    ]
    data = {str(key): [r for _, r in runs] for key, runs in by_key.items()}
    return Tabulated("\n".join(lines), data)


def ground(slope_deg: float, noise_n: float) -> str:
    """A column's ground: "-5 deg", "+5 deg, 1 N noise"."""
    slope = f"{slope_deg:+g}" if slope_deg else "0"
    return f"{slope} deg" + (f", {noise_n:g} N noise" if noise_n else "")


def tabulate_geared(spec: SweepSpec, rows: Rows) -> Tabulated:
    """The table of the keys together on the spec's drives and latency: a line per variant in
    the spec's order, a column per ground in its run order, each cell one run."""
    found: dict[str, dict[str, str]] = {}
    for r in rows:
        scenario = spec.settings(r["overrides"])[0]
        column = found.setdefault(ground(scenario.slope_deg, scenario.noise_n), {})
        column[r["variant"]] = cell(r)
    hardware = spec.settings(spec.fixed)[0].hardware
    drives = f"{hardware.actuators}, {1000 * hardware.latency_s:g} ms, and"
    lines = [f"| {drives} | {' | '.join(found)} |", "|---" * (len(found) + 1) + "|"]
    for variant in spec.variants:
        texts = [column.get(variant, "") for column in found.values()]
        lines.append(f"| {variant} | {' | '.join(texts)} |")
    return Tabulated("\n".join(lines), {"rows": rows})


ANALYSES.add("real", Analysis(tabulate_alone))
ANALYSES.add("real_geared", Analysis(tabulate_geared))
