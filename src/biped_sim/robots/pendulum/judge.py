"""The two-link model's judge: its final posture, its settling time and, where the scenario asks,
whether it settled."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from biped_sim.scenario import Scenario
from biped_sim.sim.summary import Summary

SETTLE_WINDOW_S = 2.0  # [s] the final window in which a settled run must be still
SETTLING_BAND = 0.05  # settling time: within 5 % of the step's change in theta


@dataclass
class Final:
    """The two-link model at the run's end."""

    #: [deg] the body's angle from upright
    theta_deg: float
    #: [N m] the ankle motor's torque
    ankle_torque_nm: float
    #: [mm] the true CoP from the sole's centre, eq. (23)
    cop_mm: float


@dataclass(kw_only=True)
class PendulumSummary(Summary):
    """A two-link run's summary: its final posture and its settling time. Settling is judged
    by the outcome ("unsettled"), so nothing more of the criterion can be missed."""

    #: theta, the ankle torque and the true CoP at the run's end
    final: Final
    #: [s] the settling time after the force's start (`settling_time`; None: never)
    settling_s: float | None

    def report(self) -> list[str]:
        f = self.final
        return [
            f"theta {f.theta_deg:+.3f} deg, ankle torque {f.ankle_torque_nm:+.4f} N m, CoP {f.cop_mm:+.2f} mm"
        ]


def judge(scenario: Scenario, plant: Any, result: Any, common: dict[str, Any]) -> PendulumSummary:
    """A pendulum run's summary from `common` (`sim.run.summarise`): the final theta, ankle
    torque and CoP, the settling time; a run that ended "ok" but moved more than the scenario's
    tolerance over the last `SETTLE_WINDOW_S` is "unsettled"."""
    s = result.series
    t, theta = s["time"], s["theta"]
    if result.outcome == "ok" and scenario.success.settle:
        last = theta[t >= t[-1] - SETTLE_WINDOW_S]
        if math.degrees(float(np.ptp(last))) > scenario.success.settle_tol_deg:
            result.outcome = common["outcome"] = "unsettled"
    return PendulumSummary(
        **common,
        final=Final(
            math.degrees(theta[-1]), float(s["ankle_torque"][-1]), 1000.0 * float(s["cop"][-1])
        ),
        settling_s=settling_time(t, theta, scenario.force_start_s),
    )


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
