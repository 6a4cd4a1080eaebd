"""The walk's paper readings (controllers/paper.toml): eq. (2) on the support ankle, each table's
own gravity term, double support's posture references, and the file's gains in eq. (2)'s units."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import run_scenario

import biped_sim
from biped_sim.cli import main
from biped_sim.control.kinematics import cells, sole_frame
from biped_sim.control.walk.controller import WalkBalance
from biped_sim.control.walk.gait import Phase
from biped_sim.control.walk.joints import U_ROLL, U_SWAY
from biped_sim.control.walk.params import GRAVITY_TABLES, laws_of
from biped_sim.control.walk.phases import cop_in, force_across
from biped_sim.control.walk.settings import THETA_D
from biped_sim.control.walk.stability import analyse, kf_window
from biped_sim.robots import load_robot
from biped_sim.robots.biped import CELLS, LEFT, RIGHT
from biped_sim.sim.plant import describe
from biped_sim.sim.sensing import Observation


@pytest.fixture(scope="module")
def lever_arm() -> float:
    """l [m], read from the model's cells by the analysis."""
    return analyse(load_robot(), biped_sim.load_controller("walk"), "single").point.lever_arm


def test_eq2s_integrand_is_minus_the_cop_times_the_load_over_l(lever_arm: float) -> None:
    """On either sole F_H - F_T is the load toward -y less that toward +y (eq. 23 along the
    sole's y: -P W / l), so the inner cells count as F_H on the left sole, F_T on the right."""
    ctrl = WalkBalance(biped_sim.load_controller("paper"))
    ctrl.reset(describe("biped", 1000.0))
    kin = ctrl.kin
    kin.update(np.array([0.05, -0.02, 0.05, 0.02, 0.1, -0.05]))
    forces = np.array([3.0, 7.0, 1.0, 9.0])  # front outer, front inner, rear outer, rear inner
    for side, inner_sign in ((LEFT, 1.0), (RIGHT, -1.0)):
        sole = sole_frame(kin.pose, kin.tree, side)
        points = cells(kin.pose, kin.tree)[4 * side : 4 * side + 4]
        e = force_across(sole, forces, points)
        assert e == pytest.approx(inner_sign * (7.0 + 9.0 - 3.0 - 1.0))
        assert e == pytest.approx(-cop_in(sole, forces, points)[1] * forces.sum() / lever_arm)


@pytest.mark.parametrize("feedback", ["cop", "force"])
def test_single_supports_integral_takes_the_feedbacks_integrand(feedback: str) -> None:
    """Hand-built loads, the left sole alone, then its inner cells carrying 3/4: each period of
    single support adds (F_H - F_T) dt with eq. (2), (P_CoP - P_d) dt with eq. (24), P_d
    inward of the left sole (before the slant)."""
    settings = biped_sim.load_controller("walk", {"single_support.feedback": feedback})
    ctrl = WalkBalance(settings)
    ctrl.reset(describe("biped", settings.rate_hz))
    w, dt = ctrl.weight, ctrl.dt
    left = np.array([c.startswith("left") for c in CELLS], dtype=float)
    inner = np.array([1.5 if "inner" in c else 0.5 for c in CELLS])
    t = 0.0
    for loads in [w / 4 * left] * 300 + [w / 4 * left * inner] * 100:
        before = ctrl.integral
        ctrl.step(Observation(t, np.zeros(6), np.zeros(6), loads))
        t += dt
    assert ctrl.machine.phase is Phase.LEFT_SUPPORT
    assert t - ctrl.machine.entered_s < settings.single_support.slant_start_s
    kin = ctrl.kin
    sole, points = sole_frame(kin.pose, kin.tree, LEFT), cells(kin.pose, kin.tree)[:4]
    p_d = -settings.single_support.p_d_m
    error = (
        force_across(sole, loads[:4], points)
        if feedback == "force"
        else cop_in(sole, loads[:4], points)[1] - p_d
    )
    assert ctrl.integral - before == pytest.approx(error * dt, rel=1e-9)
    assert (error > 0.0) == (feedback == "force")  # the inner cells are the left sole's -y


def test_each_table_takes_the_top_level_gravity_unless_it_sets_its_own() -> None:
    paper = biped_sim.load_controller("paper")
    assert [paper.gravity_of(t) for t in GRAVITY_TABLES] == ["model", "cop", "model"]
    walk = biped_sim.load_controller("walk", {"gravity": "none", "sagittal.gravity": "cop"})
    assert laws_of(walk).gravity.modes == (2, 2, 1)  # laws.GRAVITY's indices
    top = run_scenario("flat", "walk", seconds=1.5, gravity="cop")
    each = run_scenario(
        "flat",
        "walk",
        seconds=1.5,
        **{f"{t}__gravity": "cop" for t in ("double_support", "single_support", "sagittal")},
    )
    assert np.array_equal(top.series["qpos"], each.series["qpos"])


def test_double_supports_posture_references() -> None:
    """Hand-built double support, the left sole carrying 3/5, the legs leaning 0.05 rad (phi)
    at the second sample, still: `fixed` holds phi at its start (kp's error -0.05 rad);
    `static_cop` aims the CoM at P_d(t), which starts at the CoP (not at the CoM, as
    `com_quintic` does) and ends, as the CoM quintic does, at the new foot's centre."""
    settings = biped_sim.load_controller("walk")
    kp, kf = settings.double_support.balance.kp, settings.double_support.balance.kf
    end = settings.double_support.duration_s + 0.1
    loads = np.array([0.6 if c.startswith("left") else 0.4 for c in CELLS])
    leaned = np.zeros(6)
    leaned[U_ROLL[LEFT]] = leaned[U_ROLL[RIGHT]] = 0.05
    leaned[U_SWAY] = -0.05
    kp_terms = {}
    for theta_d in THETA_D:
        s = biped_sim.load_controller("walk", {"double_support.theta_d": theta_d})
        ctrl = WalkBalance(s)
        ctrl.reset(describe("biped", s.rate_hz))
        terms = []
        for t, q in ((0.0, np.zeros(6)), (end, leaned)):
            ctrl.step(Observation(t, q, np.zeros(6), loads * ctrl.weight / 4))
            assert ctrl.machine.phase is Phase.DOUBLE_SUPPORT
            tau, g = ctrl.probe()[6:8]
            terms.append(tau + g - kf * ctrl.integral)  # kp (theta_d - theta), still
        kp_terms[theta_d] = terms
    assert kp_terms["com_quintic"][0] == pytest.approx(0.0, abs=1e-12)
    assert kp_terms["fixed"] == pytest.approx([0.0, -0.05 * kp])
    assert abs(kp_terms["static_cop"][0]) > 0.1  # the CoP starts off the CoM
    assert kp_terms["static_cop"][1] == pytest.approx(kp_terms["com_quintic"][1])


def test_papers_kf_is_walks_in_eq2s_units_and_inside_its_window(lever_arm: float) -> None:
    """K_f(2) = -K_f(24) l / W, l and W the model's; the analysis of eq. (2) at the sole's
    centre admits it, and its window is eq. (24)'s there mapped by the same factor."""
    robot = load_robot()
    walk, paper = biped_sim.load_controller("walk"), biped_sim.load_controller("paper")
    report = analyse(robot, paper, "single")
    weight = report.point.weight
    kf = paper.single_support.balance.kf
    assert kf == pytest.approx(-walk.single_support.balance.kf * lever_arm / weight, abs=1e-4)
    assert report.feedback == "force" and report.gravity == "cop" and report.p_d == 0.0
    assert report.stable and report.kf_window[0] < kf < report.kf_window[1]
    point, g = report.point, paper.single_support.balance
    lo, hi = kf_window(point, g.kp, g.kd, "cop", "cop")
    assert report.kf_window == pytest.approx((-hi * lever_arm / weight, -lo * lever_arm / weight))


def test_the_cli_analyses_eq2_in_its_units_with_the_phases_gravity(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """`--gravity` with --phase sets that phase's term: paper.toml's own tables win over the
    top-level key, so the flag must reach the table the analysis reads."""
    assert main(["stability", "--phase", "single", "--controller", "paper"]) == 0
    assert (
        main(["stability", "--phase", "single", "--controller", "paper", "--gravity", "model"]) == 0
    )
    lines = capsys.readouterr().out.splitlines()
    assert "paper, single support (cop," in lines[0] and "P_d +0.0 mm" in lines[0]
    assert "kf 0.2041:" in lines[1] and lines[1].endswith("window 0 .. 0.5755 m/s)")
    assert "paper, single support (model," in lines[2] and lines[3].endswith("0.4028 m/s)")
