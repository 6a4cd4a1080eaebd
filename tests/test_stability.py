"""Eqs. (15)-(22): the corrected linearisation, Routh-Hurwitz, and its agreement with simulation."""

from __future__ import annotations

import math

import numpy as np
import pages
import pytest
from conftest import run_scenario

from biped_sim.control.settings import Gains
from biped_sim.control.stability import (
    analyse,
    characteristic,
    equilibrium_angle,
    external_force,
    kf_window,
    linearisation,
    routh_hurwitz,
)
from biped_sim.sim.model import G, PendulumParams, load_scene
from biped_sim.studies.two_link import RH_FRACTIONS, rh_job, rh_point, rh_row
from biped_sim.studies.two_link_studies import (
    FORMS,
    Load,
    form_line,
    form_row,
    load_keys,
    rh_line,
    tuning_line,
    tuning_row,
)
from biped_sim.sweeping.pool import run_job, run_many

pytestmark = (
    pytest.mark.slow
)  # the whole suite runs it; the quick tier (-m "not slow") leaves it out

FORCES = [(0.0, 0.0), (3.0, 0.0), (-4.0, -6.0), (2.0, 8.0)]


@pytest.mark.parametrize("gravity", ["model", "none", "cop"])
@pytest.mark.parametrize("fx, fy", FORCES)
def test_polynomial_is_the_characteristic_polynomial_of_the_matrix(
    pendulum_params: PendulumParams, gravity: str, fx: float, fy: float
) -> None:
    gains = Gains(kp=10.0, kd=1.0, kf=0.1)
    a = linearisation(pendulum_params, gains, fx, fy, gravity)
    p2, p1, p0 = characteristic(pendulum_params, gains, fx, fy, gravity)
    np.testing.assert_allclose(np.poly(a), [1.0, p2, p1, p0], rtol=1e-9, atol=1e-9)


def test_eq2_polynomial_matches_eqs_20_to_22(pendulum_params: PendulumParams) -> None:
    p, fx, fy = pendulum_params, 3.0, -2.0
    kp, kd, kf = 12.0, 1.5, 0.2
    th = math.atan(-fx / (p.M * 9.81 - fy))
    cf = fx * p.L * math.sin(th) + fy * p.L * math.cos(th)
    cg = p.M * 9.81 * p.L * math.cos(th)
    expected = ((kd * p.l - kf * p.I) / (p.I * p.l), (kp + cf) / p.I, kf * (cg - cf) / (p.I * p.l))
    assert characteristic(p, Gains(kp=kp, kd=kd, kf=kf), fx, fy) == pytest.approx(
        expected, rel=1e-12
    )


def test_stable_window_is_bounded_on_both_sides(pendulum_params: PendulumParams) -> None:
    """p0 > 0 needs kf > 0 and p2 > 0 bounds it: a window in gain space, not a half-line."""
    lo, hi = kf_window(pendulum_params, 10.0, 1.0, 0.0, 0.0)
    assert lo == 0.0 and 0.0 < hi < 1.0 * pendulum_params.l / pendulum_params.I
    for kf, stable in [
        (-0.01 * hi, False),
        (0.01 * hi, True),
        (0.99 * hi, True),
        (1.01 * hi, False),
    ]:
        report = analyse(pendulum_params, Gains(kp=10.0, kd=1.0, kf=kf))
        assert report.stable is stable
        assert routh_hurwitz(report.p2, report.p1, report.p0) is (
            max(r.real for r in report.roots) < 0
        )


GRID_PAIRS = [(5.0, 0.5), (10.0, 1.0), (20.0, 2.0), (10.0, 0.5)]
GRID = [(kp, kd, f) for kp, kd in GRID_PAIRS for f in RH_FRACTIONS]


@pytest.mark.parametrize("kp, kd, fraction", GRID)
def test_routh_hurwitz_agrees_with_simulation(
    pendulum_params: PendulumParams, kp: float, kd: float, fraction: float
) -> None:
    """32 gain triples, half inside the window and half outside, each >= 20 % of the window's
    width away from its edges: a stable verdict settles within 0.02 deg in 40 s from a 2 deg
    lean, an unstable one falls or fails to settle."""
    point = rh_point(pendulum_params, kp, kd, fraction)
    assert point["predicted"] is (0.0 < fraction < 1.0)
    row = rh_row(point, run_job(rh_job(point)))
    assert row["settled"] is point["predicted"], (row["outcome"], row["fell_at_s"])
    if row["settled"]:
        assert abs(row["final_theta_deg"]) < 0.02


def test_the_claims_pages_routh_hurwitz_tables_hold(pendulum_params: PendulumParams) -> None:
    """The routh_hurwitz table's line of the paper's kp, kd, and its three gravity forms' lines
    (sweeps/routh_hurwitz.toml), run again."""
    points = [rh_point(pendulum_params, 10.0, 1.0, f) for f in RH_FRACTIONS]
    forms = [("pendulum", {"seconds": 60.0, "gravity": g}, None) for g in FORMS.values()]
    results = run_many([rh_job(p) for p in points] + forms)
    block = pages.block("routh_hurwitz").splitlines()
    rows = [rh_row(p, r) for p, r in zip(points, results, strict=False)]
    assert rh_line(rows) in block
    for name, result in zip(FORMS, results[len(points) :], strict=True):
        assert form_line(form_row(pendulum_params, name, result)) in block


@pytest.mark.parametrize("fz", [-25.0, -80.0])
def test_the_claims_pages_tuning_table_holds(pendulum_params: PendulumParams, fz: float) -> None:
    """Two lines of the tuning table (sweeps/tuning.toml), run again."""
    case = Load(form="eq. (2)", fx=3.0, fz=fz)
    fixed, tuned = (
        run_job(("pendulum", load_keys(case, 30.0) | {"tuning.enabled": on}, None))
        for on in (False, True)
    )
    line = tuning_line(tuning_row(pendulum_params, case, fixed, tuned))
    assert line in pages.block("tuning").splitlines()


def test_eq15_read_backwards_recovers_the_force(pendulum_params: PendulumParams) -> None:
    """The tuner's estimate: from the settled posture and load sum, the applied force to 1 %."""
    result = run_scenario("pendulum", force_n=[3.0, 0.0, -10.0])
    s = result.series
    fx, fy = external_force(
        pendulum_params, float(s["theta"][-1]), float(s["F_H"][-1] + s["F_T"][-1])
    )
    assert fx == pytest.approx(3.0, rel=0.01) and fy == pytest.approx(-10.0, rel=0.01)


@pytest.mark.parametrize("fz", [-30.0, -60.0])
def test_online_tuning_keeps_eq2_stable_under_a_load_that_fixed_gains_fall_under(
    pendulum_params: PendulumParams, fz: float
) -> None:
    """Pressing down by 30 N shrinks eq. (2)'s kf window below the file's kf 0.14 (to 0.097 m/s;
    at 60 N p1 < 0 and no kf helps): fixed gains fall, tuned ones settle at eq. (15)'s angle,
    inside the window that the true force gives."""
    force = [3.0, 0.0, fz]
    fixed = run_scenario("pendulum", seconds=30.0, force_n=force)
    assert fixed.outcome == "fell"
    assert not analyse(pendulum_params, Gains(kp=10.0, kd=1.0, kf=0.14), 3.0, fz).stable
    tuned = run_scenario("pendulum", seconds=30.0, force_n=force, tuning__enabled=True)
    assert tuned.outcome == "ok", tuned.fell_at_s
    theta_f = equilibrium_angle(pendulum_params, 3.0, fz)
    assert math.degrees(abs(tuned.series["theta"][-1] - theta_f)) < 0.02
    kp, kf = float(tuned.series["kp"][-1]), float(tuned.series["kf"][-1])
    assert analyse(pendulum_params, Gains(kp=kp, kd=1.0, kf=kf), 3.0, fz).stable


def test_the_slope_forms_window_is_empty_when_the_load_sum_is_at_most_m_g() -> None:
    """The tuner's first estimate (nothing on the foot yet) once divided by zero here."""
    p = PendulumParams.from_model(load_scene("pendulum"))
    for load in (0.0, p.M * G, 0.5 * p.M * G):
        assert kf_window(p, 10.0, 1.0, 0.0, p.weight - load, "cop") == (0.0, 0.0)
    assert kf_window(p, 10.0, 1.0, 0.0, 0.0, "cop")[1] > 0.0
