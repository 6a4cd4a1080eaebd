"""The biped's judge: its walking metrics from the simulated world (`metrics.walk_metrics`), the
same for every controller, and the scenario's success criterion."""

from __future__ import annotations

import math
from typing import Any

from biped_sim.arith import dot
from biped_sim.robots.biped.metrics import walk_metrics
from biped_sim.scenario import Scenario

END_LOAD_S = 2.0  # [s] the final window of the load sum


def judge(scenario: Scenario, plant: Any, result: Any, summary: dict[str, Any]) -> dict[str, Any]:
    """The biped's part of a run's summary (`sim.run.summarise`): the load sum against the
    weight over the last `END_LOAD_S`, the torso's drift, the final tilt and CoP, and the walk's
    metrics."""
    s = result.series
    t = s["time"]
    last = t >= t[-1] - END_LOAD_S
    load_sum = float(s["load_raw"][last].sum(axis=1).mean())
    weight = summary["model"]["weight_n"]
    torso = s["torso"]
    settled = t >= min(5.0, t[-1] / 2)
    drift = torso[-1] - torso[settled][0]
    out = {
        "load_sum_n": load_sum,
        "load_error_pct": 100.0 * (load_sum / weight - 1.0),
        "torso_drift_mm": 1000.0 * math.sqrt(dot(drift, drift)),
        "final": {
            "tilt_deg": math.degrees(float(s["tilt"][-1])),
            # from the soles' midpoint: the mean of its coordinates in the two soles' frames
            "cop_mm": (1000.0 * s["cop_in_sole"][-1].mean(axis=0)).tolist(),
        },
    }
    return out | walk_metrics(
        s, plant.model.actuator_ctrlrange[:, 1], summary["sim_s"], result.outcome != "ok"
    )


def unmet(summary: dict[str, Any], scenario: Scenario) -> list[str]:
    """The parts of the scenario's success criterion a run that did not fall missed."""
    c, out = scenario.success, list[str]()
    if "distance_m" not in summary or not c.walk:
        return out
    distance, clearance = summary["distance_m"], summary["min_swing_clearance_mm"]
    if not summary["steps"]:
        out.append("no steps")
    if summary["speed_mps"] < c.min_speed_mps:
        out.append(
            f"speed {round(1000 * summary['speed_mps'], 1) + 0.0:.1f} mm/s < "
            f"{1000 * c.min_speed_mps:.1f} mm/s ({round(distance, 2) + 0.0:.2f} m in "
            f"{summary['sim_s']:g} s)"
        )
    if summary["steps"] and abs(summary["lateral_m"]) > c.max_lateral_fraction * max(distance, 0):
        out.append(
            f"lateral drift {summary['lateral_m']:.3f} m > {c.max_lateral_fraction:.0%} of the distance"
        )
    if clearance is not None and clearance < c.min_clearance_mm:
        out.append(f"swing clearance {clearance:.1f} mm < {c.min_clearance_mm} mm")
    if summary["saturation"] > c.max_saturation:
        out.append(f"saturation {summary['saturation']:.3f} > {c.max_saturation}")
    return out
