"""The phase machine switches on ground reaction forces only, with hysteresis and dwell; the
walking controller reads observations only and its sagittal motor is off in double support."""

from __future__ import annotations

import numpy as np
import pytest

from biped_sim.control.registry import controller_settings
from biped_sim.control.walk.controller import WalkBalance
from biped_sim.control.walk.gait import Phase, PhaseMachine
from biped_sim.paths import CONTROLLER_DIR
from biped_sim.robots.biped import CELLS, MOTORS
from biped_sim.settings_files import read_toml
from biped_sim.sim.plant import describe
from biped_sim.sim.sensing import Observation

W = 40.0  # [N]


@pytest.fixture
def settings():
    path = CONTROLLER_DIR / "walk.toml"
    return controller_settings(read_toml(path), str(path))


def test_double_to_single_when_the_cop_reaches_the_new_foot(settings) -> None:
    m = PhaseMachine(settings, W)
    target = 0.14
    near = target - 0.5 * settings.double_support.switch_m
    assert not m.update(0.05, 20, 20, near, target)  # too early: minimum dwell
    assert not m.update(
        0.5, 20, 20, target - 2 * settings.double_support.switch_m, target
    )  # too far
    assert m.update(0.5, 30, 10, near, target)
    assert m.phase is Phase.LEFT_SUPPORT


def test_touchdown_needs_the_swing_foot_unloaded_first(settings) -> None:
    m = PhaseMachine(settings, W)
    m.update(0.5, 30, 10, 0.14, 0.14)
    assert m.phase is Phase.LEFT_SUPPORT
    touchdown = settings.switching.touchdown * W
    # Still loaded from double support: no touchdown, however long.
    assert not m.update(1.0, W - 1.2 * touchdown, 1.2 * touchdown, 0.0, 0.0)
    # Unloaded (below `unloaded` W), then loaded above `touchdown` W: double support.
    assert not m.update(1.1, W, 0.5 * settings.switching.unloaded * W, 0.0, 0.0)
    assert not m.update(1.2, W - 0.9 * touchdown, 0.9 * touchdown, 0.0, 0.0)  # below threshold
    assert m.update(1.3, W - 1.1 * touchdown, 1.1 * touchdown, 0.0, 0.0)
    assert m.phase is Phase.DOUBLE_SUPPORT and m.target == "right"


def test_thresholds_scale_with_the_weight(settings) -> None:
    """A 3 N touchdown on a 40 N robot is 30 N on a 400 N one: fractions, not newtons."""
    heavy = PhaseMachine(settings, 10 * W)
    heavy.update(0.5, 300, 100, 0.14, 0.14)
    heavy.update(1.0, 10 * W, 0.0, 0.0, 0.0)
    assert not heavy.update(1.3, 10 * W - 4.0, 4.0, 0.0, 0.0)  # 4 N: touchdown on 40 N, not here
    assert heavy.update(1.4, 10 * W - 40.0, 40.0, 0.0, 0.0)


def test_fallen_when_the_load_vanishes(settings) -> None:
    m = PhaseMachine(settings, W)
    light = 0.5 * settings.switching.fallen * W
    assert not m.update(1.0, light, 0.0, 0.0, 0.14)
    assert m.update(1.0 + 1.1 * settings.switching.fallen_s, light, 0.0, 0.0, 0.14)
    assert m.phase is Phase.FALLEN


def test_controller_needs_only_an_observation(settings) -> None:
    """Hand-built observation of the home pose, weight on both feet: double support, the
    sagittal hip motor at zero output, torques finite and within the motors' ranges."""
    robot = describe("biped", settings.rate_hz)
    assert not any(robot.model.geom(i).name == "floor" for i in range(robot.model.ngeom))
    ctrl = WalkBalance(settings)
    ctrl.reset(robot)
    weight = ctrl.weight
    obs = Observation(0.0, np.zeros(6), np.zeros(6), np.full(8, weight / 8))
    u = ctrl.step(obs)
    assert ctrl.machine.phase is Phase.DOUBLE_SUPPORT
    assert u[MOTORS.index("hip_swing")] == 0.0
    assert np.isfinite(u).all()
    assert (np.abs(u) <= robot.torque_limits).all()


@pytest.mark.parametrize("reset", [False, True])
def test_sagittal_integral_resets_at_phase_changes_only_when_asked(settings, reset: bool) -> None:
    """`sagittal.mode = "cop"`: the integral of P_x - p_d_m runs on over the switch to single
    support by default, and with `sagittal.reset_integral` restarts there, as the lateral one
    does (hand-built loads, front cells carrying 3/4: P_x = +35 mm on the home pose)."""
    sg = settings.sagittal.model_copy(update={"mode": "cop", "reset_integral": reset})
    ctrl = WalkBalance(settings.model_copy(update={"sagittal": sg}))
    ctrl.reset(describe("biped", settings.rate_hz))
    w, dt = ctrl.weight, ctrl.dt
    front = np.array([1.5 if "front" in c else 0.5 for c in CELLS])
    both, left = w / 8 * front, w / 4 * front * np.array([c.startswith("left") for c in CELLS])
    t, steps = 0.0, 0
    for loads in [both] * 200 + [left] * 100:
        before = ctrl.sag_integral
        ctrl.step(Observation(t, np.zeros(6), np.zeros(6), loads))
        t, steps = t + dt, steps + 1
        if ctrl.machine.phase is not Phase.DOUBLE_SUPPORT:
            break
    assert ctrl.machine.phase is Phase.LEFT_SUPPORT and steps < 300
    p_x = 0.035  # [m] each step adds (P_x - p_d_m) dt
    assert before == pytest.approx(p_x * (steps - 1) * dt, rel=1e-6)
    expected = p_x * dt if reset else p_x * steps * dt  # the switching step itself counts
    assert ctrl.sag_integral == pytest.approx(expected, rel=1e-6)


def test_the_swing_waits_while_the_support_sole_bears_on_one_cell(settings) -> None:
    """`hips.swing_grip_n`: in single support the hip swing's torque is scaled by the support
    sole's second-most-loaded cell over swing_grip_n (at most 1): nothing while one cell carries
    the sole, the ungripped torque while two or more carry swing_grip_n (hand-built loads)."""
    hips = settings.hips.model_copy(update={"swing_grip_n": 5.0})
    plain, gripped = WalkBalance(settings), WalkBalance(settings.model_copy(update={"hips": hips}))
    robot = describe("biped", settings.rate_hz)
    for ctrl in (plain, gripped):
        ctrl.reset(robot)
    w, dt = plain.weight, plain.dt
    left = np.array([c.startswith("left") for c in CELLS], dtype=float)
    spread, one = w / 4 * left, w * np.array([c == "left_sole_rear_inner" for c in CELLS], float)
    t = 0.0
    for loads in [np.full(8, w / 8)] * 10 + [spread] * 400:  # double, then the left alone
        u = [c.step(Observation(t, np.zeros(6), np.zeros(6), loads)) for c in (plain, gripped)]
        t += dt
    assert gripped.machine.phase is Phase.LEFT_SUPPORT
    swing = MOTORS.index("hip_swing")
    assert u[1][swing] == u[0][swing] != 0.0  # 10 N on each cell: gripped
    u = [c.step(Observation(t, np.zeros(6), np.zeros(6), one)) for c in (plain, gripped)]
    assert u[0][swing] != 0.0 and u[1][swing] == 0.0
