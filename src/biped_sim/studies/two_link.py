"""The two-link model: eq. (15)'s posture over forces, the Routh-Hurwitz verdicts of eqs.
(19)-(22) over gains, each against simulated runs."""

from __future__ import annotations

import math
from typing import Any

from biped_sim.control.settings import Gains
from biped_sim.control.stability import analyse, equilibrium_angle, kf_window
from biped_sim.robots.pendulum.judge import PendulumSummary
from biped_sim.sim.model import PendulumParams
from biped_sim.sim.run import RunResult
from biped_sim.sweeping.pool import Job

POSTURE_S = 20.0  # [s] long enough to settle after the force's step at 1 s


RH_S = 40.0  # [s] long enough for the slowest stable triple to settle within 0.02 deg


RH_LEAN_DEG = 2.0  # [deg] the initial lean the gains must recover from


RH_FRACTIONS = (-0.6, -0.2, 0.2, 0.4, 0.6, 0.8, 1.2, 1.6)
"""kf as fractions of the stable window's width: half inside, half outside, each >= 20 % of the
width away from its edges."""


def posture_job(fx: float, fz: float, seconds: float = POSTURE_S) -> Job:
    """The `pendulum` scenario (eq. 2) under a constant force (F_x, 0, F_z) [N] from 1 s."""
    return ("pendulum", {"seconds": seconds, "force_n": [fx, 0.0, fz]}, None)


def posture_row(p: PendulumParams, fx: float, fz: float, result: RunResult) -> dict[str, Any]:
    """Eq. (15)'s predicted angle beside the run's final angle, ankle torque and CoP."""
    summary = result.summary
    assert isinstance(summary, PendulumSummary), "eq. (15) is the two-link model's"
    final = summary.final
    return {
        "fx_n": fx,
        "fz_n": fz,
        "predicted_deg": math.degrees(equilibrium_angle(p, fx, fz)),
        "theta_deg": final.theta_deg,
        "ankle_torque_nm": final.ankle_torque_nm,
        "cop_mm": final.cop_mm,
        "outcome": result.outcome,
    }


def rh_point(p: PendulumParams, kp: float, kd: float, fraction: float) -> dict[str, Any]:
    """The gain triple with kf at `fraction` of the stable window's width for (kp, kd), with the
    Routh-Hurwitz verdict of eqs. (19)-(22) (no external force)."""
    lo, hi = kf_window(p, kp, kd, 0.0, 0.0)
    kf = lo + fraction * (hi - lo)
    return {
        "kp": kp,
        "kd": kd,
        "kf": kf,
        "fraction": fraction,
        "predicted": analyse(p, Gains(kp=kp, kd=kd, kf=kf)).stable,
    }


def rh_job(point: dict[str, Any], seconds: float = RH_S) -> Job:
    """The `pendulum` scenario with the point's gains, no force, from a RH_LEAN_DEG lean; its
    success criterion (at rest in the final 2 s) is the simulated verdict."""
    gains = {f"balance.{k}": point[k] for k in ("kp", "kd", "kf")}
    return (
        "pendulum",
        {"seconds": seconds, "force_n": [0.0, 0.0, 0.0], "initial_theta_deg": RH_LEAN_DEG} | gains,
        None,
    )


def rh_row(point: dict[str, Any], result: RunResult) -> dict[str, Any]:
    """The point with its simulated outcome: settled (`ok`), fell, or unsettled (still moving)."""
    return point | {
        "outcome": result.outcome,
        "fell_at_s": result.fell_at_s,
        "settled": result.outcome == "ok",
        "final_theta_deg": math.degrees(float(result.series["theta"][-1])),
    }
