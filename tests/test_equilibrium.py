"""Eq. (15) and the gravity term's speed-up, simulated on the two-link model."""

from __future__ import annotations

import math

import pages
import pytest
from conftest import run_scenario

from biped_sim.sim.model import G, PendulumParams
from biped_sim.studies.two_link import posture_job, posture_row
from biped_sim.studies.two_link_studies import posture_line
from biped_sim.sweeping.pool import run_job

pytestmark = (
    pytest.mark.slow
)  # the whole suite runs it; the quick tier (-m "not slow") leaves it out

# (F_x, F_z) [N]: horizontal and vertical parts both varied.
FORCES = [(3.0, 0.0), (-4.0, 0.0), (2.0, -10.0), (-3.0, 8.0), (5.0, 5.0), (-1.5, -15.0)]


@pytest.mark.parametrize("fx, fz", FORCES)
def test_stationary_posture_of_eq15(pendulum_params: PendulumParams, fx: float, fz: float) -> None:
    """theta_f = atan(-F_x / (M g - F_z)) to the claims page's 0.001 deg (simulated within 0.00013 deg
    of it), the ankle torque within 5e-5 N m of zero (the page: <= 1.3e-5), the CoP within 0.001 mm
    of the foot's centre (20 s runs, the force from 1 s)."""
    p = pendulum_params
    row = posture_row(p, fx, fz, run_job(posture_job(fx, fz)))
    assert row["outcome"] == "ok"
    assert row["predicted_deg"] == pytest.approx(math.degrees(math.atan(-fx / (p.M * G - fz))))
    assert row["theta_deg"] == pytest.approx(row["predicted_deg"], abs=5e-4)
    assert abs(row["ankle_torque_nm"]) < 5e-5
    assert abs(row["cop_mm"]) < 1e-3
    assert posture_line(row) in pages.block("posture").splitlines()  # the claims page's line


def test_eq2_settles_faster_than_eq1_after_a_force_step() -> None:
    """The same gains and force step (3 N at 1 s); settling to 5 % of the change in theta, to the
    claims page's 0.1 s."""
    eq2 = run_scenario("pendulum")
    eq1 = run_scenario("pendulum_no_gravity")
    assert eq2.outcome == eq1.outcome == "ok"
    assert eq2.summary.final.theta_deg == pytest.approx(eq1.summary.final.theta_deg, abs=0.05)
    # the claims page: 3.0 s and 23.3 s (7.8 x slower)
    assert eq2.summary.settling_s == pytest.approx(3.0, abs=0.05)
    assert eq1.summary.settling_s == pytest.approx(23.3, abs=0.1)
