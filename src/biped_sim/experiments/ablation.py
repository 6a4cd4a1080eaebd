"""The paper's ablation: slope x gravity term, the walk's outcomes ("walks on the slope had not
succeeded before the gravitational compensation was introduced")."""

from __future__ import annotations

from typing import Any

from biped_sim.errors import ConfigError
from biped_sim.experiments.pool import Job, run_many
from biped_sim.settings import load_settings
from biped_sim.sim.run import RunResult

SLOPES = (-5.0, 0.0, 5.0)


GRAVITY_VARIANTS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("model", {"gravity": "model"}),
    ("cop (paper's M g P_CoP)", {"gravity": "cop", "gravity_cop_cutoff_hz": 0.0}),
    ("cop, 0.5 Hz low-pass", {"gravity": "cop", "gravity_cop_cutoff_hz": 0.5}),
    ("none (eq. 1)", {"gravity": "none"}),
)


GRAVITY_KEYS = tuple(dict.fromkeys(key for _, overrides in GRAVITY_VARIANTS for key in overrides))
"""The controller settings the ablation varies: the paper's walk has them, a `python` one none."""


def ablation_jobs(
    scenario: str,
    controller: str | None,
    seconds: float,
    sets: dict[str, Any] | None = None,
    variants: tuple[tuple[str, dict[str, Any]], ...] = GRAVITY_VARIANTS,
) -> list[tuple[str, Job]]:
    """The ablation's runs, each with its gravity variant's label: every slope x variant."""
    return [
        (
            label,
            (
                scenario,
                (sets or {}) | {"slope_deg": slope, "seconds": seconds} | overrides,
                controller,
            ),
        )
        for slope in SLOPES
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


def ablation(
    scenario: str,
    controller: str | None,
    seconds: float,
    workers: int | None = None,
    sets: dict[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """Slope x gravity term -> outcome, steps, distance (the paper: "walks on the slope had not
    succeeded before the gravitational compensation was introduced")."""
    _, settings, _, path = load_settings(scenario, sets or {}, controller)
    missing = missing_gravity_keys(settings)
    if missing:
        raise ConfigError(
            str(path),
            missing[0],
            f"expected the paper's gravity keys ({', '.join(GRAVITY_KEYS)}), which the ablation "
            f"varies (a {settings.type!r} controller has no {missing[0]})",
        )
    labelled = ablation_jobs(scenario, controller, seconds, sets)
    results = run_many([job for _, job in labelled], workers)
    return [
        ablation_row(label, job, result)
        for (label, job), result in zip(labelled, results, strict=True)
    ]


def missing_gravity_keys(settings: Any) -> list[str]:
    """The GRAVITY_KEYS a controller's settings do not have (all of them for a `python` one)."""
    return [key for key in GRAVITY_KEYS if key not in type(settings).model_fields]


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
