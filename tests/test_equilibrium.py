"""Eq. (15) and the gravity term's speed-up, simulated on the two-link model."""

from __future__ import annotations

import math

import pytest
from conftest import run_scenario

from biped_sim.model import G, PendulumParams
from biped_sim.sweeps import posture_job, posture_row, run_job

# (F_x, F_z) [N]: horizontal and vertical parts both varied.
FORCES = [(3.0, 0.0), (-4.0, 0.0), (2.0, -10.0), (-3.0, 8.0), (5.0, 5.0), (-1.5, -15.0)]


@pytest.mark.parametrize("fx, fz", FORCES)
def test_stationary_posture_of_eq15(pendulum_params: PendulumParams, fx: float, fz: float) -> None:
    """theta_f = atan(-F_x / (M g - F_z)) within 0.3 deg, ankle torque within 2 % of M g L of
    zero, the CoP within 2 mm of the foot's centre (20 s runs, the force from 1 s)."""
    p = pendulum_params
    row = posture_row(p, fx, fz, run_job(posture_job(fx, fz)))
    assert row["outcome"] == "ok"
    assert row["theta_deg"] == pytest.approx(math.degrees(math.atan(-fx / (p.M * G - fz))), abs=0.3)
    assert row["predicted_deg"] == pytest.approx(row["theta_deg"], abs=0.3)
    assert abs(row["ankle_torque_nm"]) < 0.02 * p.M * G * p.L
    assert abs(row["cop_mm"]) < 2.0


def test_eq2_settles_faster_than_eq1_after_a_force_step() -> None:
    """The same gains and force step (3 N at 1 s); settling to 5 % of the change in theta."""
    eq2 = run_scenario("pendulum")
    eq1 = run_scenario("pendulum_no_gravity")
    assert eq2.outcome == eq1.outcome == "ok"
    assert eq2.summary["final"]["theta_deg"] == pytest.approx(
        eq1.summary["final"]["theta_deg"], abs=0.05
    )
    assert eq2.summary["settling_s"] < 0.5 * eq1.summary["settling_s"]
