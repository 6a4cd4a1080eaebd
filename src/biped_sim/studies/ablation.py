"""The paper's ablation: slope x gravity term, the walk's outcomes ("walks on the slope had not
succeeded before the gravitational compensation was introduced"). Its runs are the spec
`sweeps/ablation.toml` (`analysis = "ablation"`); the report runs them with its own walks."""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING, Any

from biped_sim.paths import SWEEP_DIR
from biped_sim.sim.run import RunResult
from biped_sim.sweeping.pool import Job
from biped_sim.sweeping.registry import ANALYSES, Analysis, Tabulated
from biped_sim.sweeping.spec_file import load_spec

if TYPE_CHECKING:
    from biped_sim.sweeping.spec import SweepSpec

SPEC = SWEEP_DIR / "ablation.toml"


@functools.cache
def gravity_variants() -> tuple[tuple[str, dict[str, Any]], ...]:
    """The ablation's gravity terms, (label, settings), as its spec's `[variants]` give them."""
    return tuple(load_spec(SPEC).variants.items())


def gravity_keys() -> tuple[str, ...]:
    """The controller settings the ablation varies: the paper's walk has them, a `python` one none."""
    return tuple(dict.fromkeys(key for _, sets in gravity_variants() for key in sets))


def ablation_jobs(
    scenario: str,
    controller: str | None,
    seconds: float,
    slopes: tuple[float, ...],
    variants: tuple[tuple[str, dict[str, Any]], ...],
) -> list[tuple[str, Job]]:
    """The ablation's runs, each with its gravity variant's label: every slope x variant."""
    return [
        (label, (scenario, {"slope_deg": slope, "seconds": seconds} | overrides, controller))
        for slope in slopes
        for label, overrides in variants
    ]


def ablation_row(label: str, job: Job, result: RunResult) -> dict[str, Any]:
    """One ablation run's slope, gravity variant, outcome, steps, distance and unmet criteria."""
    s = result.summary
    return {
        "slope_deg": job[1]["slope_deg"],
        "gravity": label,
        "outcome": s.outcome,
        "fell_at_s": s.fell_at_s,
        "steps": s.get("steps"),
        "distance_m": s.get("distance_m"),
        "unmet": s.unmet,
    }


def missing_gravity_keys(settings: Any) -> list[str]:
    """The `gravity_keys` a controller's settings do not have (all of them for a `python` one)."""
    return [key for key in gravity_keys() if key not in type(settings).model_fields]


def unmet(cell: str | None) -> list[str]:
    """A results file's `unmet` cell as the criterion's parts."""
    return cell.split("; ") if cell else []


def tabulate(spec: SweepSpec, rows: list[dict[str, Any]]) -> Tabulated:
    """The ablation's table from the spec's runs: each run's slope, its variant as the gravity
    term, its outcome, steps, distance and the criterion's verdict."""
    table = []
    for r in rows:
        scenario = spec.settings(r["overrides"])[0]
        keys = ("outcome", "fell_at_s", "steps", "distance_m")
        table.append(
            {"slope_deg": scenario.slope_deg, "gravity": r["variant"]}
            | {k: r[k] for k in keys}
            | {"unmet": unmet(r["unmet"])}
        )
    return Tabulated(ablation_table(table, spec.fixed["seconds"]), {"rows": table})


def ablation_table(rows: list[dict[str, Any]], seconds: float) -> str:
    """The ablation as a Markdown table."""
    lines = [
        f"| slope [deg] | gravity term | outcome ({seconds:g} s) | steps | distance [m] | success criterion |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        outcome = r["outcome"] + (f" at {r['fell_at_s']:.1f} s" if r["fell_at_s"] else "")
        steps = "" if r["steps"] is None else str(r["steps"])
        dist = "" if r["distance_m"] is None else f"{r['distance_m']:.2f}"
        verdict = "met" if not r["unmet"] else "not met: " + "; ".join(r["unmet"])
        lines.append(
            f"| {r['slope_deg']:+.0f} | {r['gravity']} | {outcome} | {steps} | {dist} | {verdict} |"
        )
    return "\n".join(lines)


ANALYSES.add("ablation", Analysis(tabulate))
