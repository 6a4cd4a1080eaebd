"""The two-link model's judge: its final posture, its settling time and, where the scenario asks,
whether it settled."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from biped_sim.scenario import Scenario

SETTLE_WINDOW_S = 2.0  # [s] the final window in which a settled run must be still
SETTLING_BAND = 0.05  # settling time: within 5 % of the step's change in theta


def judge(scenario: Scenario, plant: Any, result: Any, summary: dict[str, Any]) -> dict[str, Any]:
    """The pendulum's part of a run's summary (`sim.run.summarise`): the final theta, ankle
    torque and CoP, the settling time; a run that ended "ok" but moved more than the scenario's
    tolerance over the last `SETTLE_WINDOW_S` is "unsettled"."""
    s = result.series
    t, theta = s["time"], s["theta"]
    out = {
        "final": {
            "theta_deg": math.degrees(theta[-1]),
            "ankle_torque_nm": float(s["ankle_torque"][-1]),
            "cop_mm": 1000.0 * float(s["cop"][-1]),
        },
        "settling_s": settling_time(t, theta, scenario.force_start_s),
    }
    if result.outcome == "ok" and scenario.success.settle:
        last = theta[t >= t[-1] - SETTLE_WINDOW_S]
        if math.degrees(float(np.ptp(last))) > scenario.success.settle_tol_deg:
            result.outcome = summary["outcome"] = "unsettled"
    return out


def unmet(summary: dict[str, Any], scenario: Scenario) -> list[str]:
    """Nothing more than the outcome: settling is judged by it ("unsettled")."""
    return []


def settling_time(t: np.ndarray, theta: np.ndarray, start_s: float) -> float | None:
    """[s] after `start_s`, when theta last left a band of 5 % of its change around its final value."""
    after = t >= start_s
    if not after.any():
        return None
    change = abs(theta[-1] - theta[after][0])
    if change == 0.0:
        return 0.0
    outside = np.nonzero(after & (np.abs(theta - theta[-1]) > SETTLING_BAND * change))[0]
    return float(t[outside[-1]] - start_s) if outside.size else 0.0
