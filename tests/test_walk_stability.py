"""The walking phases' linear models (control.walk.stability) against MuJoCo's dynamics, their
polynomials, windows and the simulated held phases, and the walk's online gain keeping."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pages
import pytest

from biped_sim.control.kinematics import Kinematics, ankle, com, point_in, sole_frame
from biped_sim.control.settings import Gains
from biped_sim.control.stability import kf_interval
from biped_sim.control.walk.keeping import kept_kf, window_table
from biped_sim.control.walk.operating_point import (
    PHASES,
    equilibrium,
    motion,
    nominal_target,
    operating_point,
)
from biped_sim.control.walk.stability import analyse, characteristic
from biped_sim.control.walk.sway import sway_direction
from biped_sim.robots import load_robot
from biped_sim.robots.biped import LEFT
from biped_sim.run_settings import controller_file
from biped_sim.sim.model import G
from biped_sim.studies.held_phases import GRID_PAIRS, grid, held_line, held_row
from biped_sim.studies.phase_tables import tables
from biped_sim.sweeping.pool import run_job, run_many
from biped_sim.sweeping.replicas import Spread, replicas, spread

pytestmark = (
    pytest.mark.slow
)  # the whole suite runs it; the quick tier (-m "not slow") leaves it out

ROBOT = load_robot()
WALK = controller_file("walk", {})[0]


def held(phase: str) -> tuple[object, float]:
    m = motion(ROBOT, WALK, phase, LEFT)
    return m, equilibrium(ROBOT, m, nominal_target(ROBOT, WALK, phase, LEFT))


def ground_wrench(hinges: np.ndarray, qacc_hinges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """MuJoCo's inverse dynamics with the left sole still and level: the ground's force and its
    moment about the sole's origin, in the sole's frame."""
    m, d = ROBOT, mujoco.MjData(ROBOT)
    sole = m.site("left_sole").id
    d.qpos[:7] = [0, 0, 0, 1, 0, 0, 0]
    d.qpos[7:] = hinges
    mujoco.mj_kinematics(m, d)
    level, quat = np.empty(4), np.empty(4)
    mujoco.mju_mat2Quat(quat, d.site_xmat[sole])
    mujoco.mju_negQuat(level, quat)
    d.qpos[3:7] = level
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jacp, jacr, sole)
    jac = np.vstack([jacp, jacr])
    qacc = np.zeros(m.nv)
    qacc[6:] = qacc_hinges
    qacc[:6] = np.linalg.solve(jac[:, :6], -jac[:, 6:] @ qacc_hinges)
    d.qacc[:] = qacc
    mujoco.mj_inverse(m, d)
    force, torque = d.qfrc_inverse[:3], d.xmat[1].reshape(3, 3) @ d.qfrc_inverse[3:6]
    origin, rot = d.site_xpos[sole], d.site_xmat[sole].reshape(3, 3)
    return rot.T @ force, rot.T @ (torque + np.cross(d.xpos[1] - origin, force))


@pytest.mark.parametrize("phase", PHASES)
def test_the_cops_sensitivities_are_mujocos_inverse_dynamics(phase: str) -> None:
    """P0 and b from the ground reaction's moment that MuJoCo's inverse dynamics asks for (the
    sole still, gravity normal to it), q'' = 0 and 1e-3 rad/s^2."""
    m, q = held(phase)
    point = operating_point(ROBOT, m, q)
    hinges = m.posture(q)
    direction = (m.posture(q + 1e-4) - m.posture(q - 1e-4)) / 2e-4
    cops = []
    for acc in (0.0, 1e-3):
        force, moment = ground_wrench(hinges, direction * acc)
        cops.append(moment[0] / force[2])  # the moment about x of a force F_z at y is y F_z
        if acc == 0.0:
            assert force[2] == pytest.approx(point.weight, rel=1e-9)
    assert cops[0] == pytest.approx(point.cop, abs=1e-9)
    assert (cops[1] - cops[0]) / 1e-3 == pytest.approx(point.cop_accel, rel=1e-3)


def test_single_supports_inertia_is_the_ankle_torque_inverse_dynamics_needs() -> None:
    """I of the support ankle's own equation: the torque on the still foot's joint (ground and
    foot weight about the ankle, plus the armature's) per rad/s^2 of ankle roll."""
    m, q = held("single")
    point = operating_point(ROBOT, m, q)
    direction = (m.posture(q + 1e-4) - m.posture(q - 1e-4)) / 2e-4
    d = mujoco.MjData(ROBOT)
    joint = ROBOT.joint("left_ankle_roll")
    torques = []
    for acc in (0.0, 1e-3):
        force, moment = ground_wrench(m.posture(q), direction * acc)
        d.qpos[:7] = [0, 0, 0, 1, 0, 0, 0]
        d.qpos[7:] = m.posture(q)
        mujoco.mj_kinematics(ROBOT, d)
        rot = d.site_xmat[ROBOT.site("left_sole").id].reshape(3, 3)
        anchor = rot.T @ (d.xanchor[joint.id] - d.site_xpos[ROBOT.site("left_sole").id])
        foot = joint.bodyid[0]
        foot_com = rot.T @ (d.xipos[foot] - d.site_xpos[ROBOT.site("left_sole").id])
        about = moment - np.cross(anchor, force)
        about += np.cross(foot_com - anchor, [0, 0, -ROBOT.body_mass[foot] * G])
        axis = rot.T @ d.xaxis[joint.id]
        torques.append(-about @ axis + ROBOT.dof_armature[joint.dofadr[0]] * acc)
    assert (torques[1] - torques[0]) / 1e-3 == pytest.approx(point.inertia, rel=1e-3)


def test_double_supports_direction_is_the_controllers_sway_jacobian() -> None:
    m, q = held("double")
    kin = Kinematics(ROBOT)
    kin.set_joints(m.posture(q))
    direction = (m.posture(q + 1e-4) - m.posture(q - 1e-4)) / 2e-4
    np.testing.assert_allclose(
        sway_direction(kin.pose, kin.tree), direction[[0, 4, 3, 7]], atol=1e-6
    )


def test_single_supports_gravity_moment_is_the_controllers_model_term() -> None:
    """The ankle's gravity moment, whose slope is K_g, is eq. (2)'s M g L sin(theta) that the
    walk computes from its encoders (so the model form cancels it exactly)."""
    m, q = held("single")
    kin = Kinematics(ROBOT)
    foot = np.array([LEFT])
    for dq in (-1e-4, 1e-4):
        kin.set_joints(m.posture(q + dq))
        sole = sole_frame(kin.pose, kin.tree, LEFT)
        y_offset = point_in(sole, com(kin.pose, kin.tree, foot))[1]
        y_offset -= point_in(sole, ankle(kin.pose, kin.tree, LEFT))[1]
        if dq < 0:
            low = m.cop_mass * G * y_offset
        else:
            high = m.cop_mass * G * y_offset
    assert (high - low) / 2e-4 == pytest.approx(
        operating_point(ROBOT, m, q).gravity_stiffness, rel=1e-4
    )


@pytest.mark.parametrize("gravity", ["model", "none", "cop"])
@pytest.mark.parametrize("phase", PHASES)
def test_polynomial_is_the_state_matrixs(phase: str, gravity: str) -> None:
    """(p2, p1, p0) against the characteristic polynomial of the loop's matrix on (dq, q', z):
    I' q'' = -K dq - D q' + kf z, z' = a dq + b q''."""
    m, q = held(phase)
    pt = operating_point(ROBOT, m, q)
    gains = Gains(kp=12.0, kd=1.2, kf=-120.0)
    inertia, stiffness = pt.effective(gravity)
    k, d = pt.kp_scale * gains.kp + stiffness, gains.kd + pt.damping
    a, b, kf = pt.cop_rate, pt.cop_accel, gains.kf
    row = np.array([-k, -d, kf]) / inertia
    matrix = np.array([[0.0, 1.0, 0.0], row, [a, 0.0, 0.0] + b * row])
    np.testing.assert_allclose(np.poly(matrix)[1:], characteristic(pt, gains, gravity), rtol=1e-9)


def test_kf_interval_edges() -> None:
    """p2 = 1 - 0.01 kf, p1 = 2, p0 = -kf: kf < 0, kf > -100 and 2 - 0.02 kf + kf > 0."""
    assert kf_interval((1.0, 2.0, 0.0), (0.99, 2.0, -1.0)) == pytest.approx((-2.0 / 0.98, 0.0))
    assert kf_interval((1.0, -2.0, 0.0), (0.99, -2.0, -1.0)) == (0.0, 0.0)


@pytest.mark.parametrize(
    "phase, q_deg, inertia, a, b, lo",
    [
        ("double", 0.0, 0.1097, 0.1221, -0.002923, -445.5),
        ("single", 22.84, 0.09501, 0.1131, -0.002785, -260.2),
    ],
)
def test_the_default_gains_operating_points_and_windows(
    phase: str, q_deg: float, inertia: float, a: float, b: float, lo: float
) -> None:
    """The the docs' numbers: the model at the nominal P_d, the window of the file's kp, kd and
    where kf -150 N/s sits in it (within 0.1 % of each)."""
    r = analyse(ROBOT, WALK, phase)
    assert r.stable
    pt = r.point
    assert math.degrees(pt.q) == pytest.approx(q_deg, abs=0.01)
    assert (pt.inertia, pt.cop_rate, pt.cop_accel) == pytest.approx((inertia, a, b), rel=1e-3)
    assert r.kf_window[1] == 0.0 and r.kf_window[0] == pytest.approx(lo, rel=1e-3)


@pytest.mark.parametrize("phase, agree", [("double", 30), ("single", 26)])
def test_the_windows_against_held_phases(phase: str, agree: int) -> None:
    """32 triples per phase (studies.held_phases): every one outside the window fails to
    settle; inside, the disagreements lie in the lowest 40 % of the window (the weakly damped
    pair near kf = lo, where the soles reach their edges), and their number is as the docs
    says."""
    rows = grid(WALK, phase)
    outside = [run for f, report, run in rows if not report.stable]
    assert len(outside) == 16 and not any(run.settled for run in outside)
    wrong = [f for f, report, run in rows if report.stable and not run.settled]
    assert all(f <= 0.4 for f in wrong)
    assert sum(report.stable == run.settled for _, report, run in rows) == agree
    table = [held_row(phase, f, report, run) for f, report, run in rows]  # the phases page's
    n = len(table) // len(GRID_PAIRS[phase])
    block = pages.block("held_phases").splitlines()
    assert all(held_line(table[i : i + n]) in block for i in range(0, len(table), n))


def test_the_phases_pages_tables_are_the_models() -> None:
    """`biped-sim stability --page` writes what the page holds."""
    for marker, table in tables(ROBOT, WALK).items():
        assert pages.block(marker) == table, marker


def test_tuning_keeps_kf_inside_the_window() -> None:
    table = window_table(ROBOT, WALK, "single", LEFT)
    arrays = (table.q, table.payload, table.lo, table.hi)
    # the file's -150 sits in the middle half at no payload: unchanged
    assert kept_kf(-150.0, arrays, 0.4, 0.0, 0.5) == -150.0
    # 3 kg more: the window shrinks past -150, kf is clamped to the middle half's low end (the
    # table's interpolation within 2 %)
    heavy = analyse(ROBOT, WALK, "single", payload_kg=3.0)
    assert -150.0 < 0.75 * heavy.kf_window[0]
    kept = kept_kf(-150.0, arrays, heavy.point.q, 3.0, 0.5)
    assert kept == pytest.approx(0.75 * heavy.kf_window[0], rel=0.02)


def test_tuning_leaves_a_walk_bit_identical_where_kf_is_inside() -> None:
    """On flat ground the file's kf sits inside both windows' middle half: the tuned walk is the
    untuned one, bit for bit (and the untuned walk is the code's path before the tuner)."""
    off = run_job(("flat", {"seconds": 3.0}, None))
    on = run_job(("flat", {"seconds": 3.0, "tuning.enabled": True}, None))
    np.testing.assert_array_equal(off.series["qpos"], on.series["qpos"])


FALLS = [  # docs, Frontier: (cell, (the first and last fall of its 8 replicas within 12 s [s]))
    ({"slope_deg": -8.0}, (4.6, 10.9)),
    ({"slope_deg": 16.0}, (3.2, 4.1)),
    ({"payload_kg": 0.82, "slope_deg": -5.0}, (4.8, 5.5)),
    (
        {"push.impulse_ns": [0.0, -1.5, 0.0], "push.start_s": 5.5, "push.duration_s": 0.1},
        (6.2, 6.2),
    ),
]
HEAVY_FALLS = ((False, (3.4, 9.7)), (True, (3.4, 5.7)))
"""1.0 kg on -5 degrees: (tuned, (the first and last fall of its 8 replicas within 12 s [s]))."""
REPLICA_ROWS = [  # docs, the same numbers: its table's rows, FALLS's and HEAVY_FALLS's
    "-8 degrees",
    "+16 degrees",
    "0.82 kg on -5 degrees",
    "1.5 N s to the right at 5.5 s",
    "1.0 kg on -5 degrees",
    "the same, the walk's gain keeping on",
]


def test_the_reproducibility_page_states_the_falls_held_here() -> None:
    """Its replicas' table (`replica-falls`) is FALLS and HEAVY_FALLS, which the tests below run."""
    rows = [line.strip("|").split("|") for line in pages.block("replica-falls").splitlines()[2:]]
    spans = [span for _, span in FALLS] + [span for _, span in HEAVY_FALLS]
    assert [[c.strip() for c in row] for row in rows] == [
        [label, f"fall at {a}-{b} s" if a != b else f"fall at {a} s"]
        for label, (a, b) in zip(REPLICA_ROWS, spans, strict=True)
    ]


def test_tuning_changes_none_of_the_frontiers_falls() -> None:
    """docs, Frontier: the tuned default ends as the untuned one at the frontier's cells that
    fall early (slopes -8 and +16, 0.82 kg on -5 degrees, 1.5 N s to the right at 5.5 s): each
    of 8 replicas falls within 12 s, the first and last fall within 0.5 s of the docs', and
    tuned bit for bit as untuned."""
    jobs = [
        job
        for cell, _ in FALLS
        for on in (False, True)
        for job in replicas(("flat", cell | {"seconds": 12.0, "tuning.enabled": on}, None))
    ]
    results = run_many(jobs, None)
    for i, (cell, (first, last)) in enumerate(FALLS):
        off, on = results[16 * i : 16 * i + 8], results[16 * i + 8 : 16 * i + 16]
        falls = Spread(off).falls
        assert len(falls) == 8 and falls[0] == pytest.approx(first, abs=0.5), (cell, falls)
        assert falls[-1] == pytest.approx(last, abs=0.5), (cell, falls)
        for a, b in zip(off, on, strict=True):
            np.testing.assert_array_equal(a.series["qpos"], b.series["qpos"], err_msg=str(cell))


@pytest.mark.parametrize(
    "payload, double, single",
    [(0.0, -445.5, -260.2), (1.0, -369.6, -203.6), (1.5, -343.6, -184.9), (3.0, -288.8, -146.8)],
)
def test_the_windows_shrink_with_a_payload(payload: float, double: float, single: float) -> None:
    """The the docs' lo at each payload, within 0.1 %."""
    for phase, lo in (("double", double), ("single", single)):
        assert analyse(ROBOT, WALK, phase, payload_kg=payload).kf_window[0] == pytest.approx(
            lo, rel=1e-3
        )


def test_tuning_on_a_payload_as_the_readme_measures() -> None:
    """1.0 kg on -5 degrees falls in 8 of 8 replicas within 12 s, untuned at 3.4-9.7 s, tuned
    at 3.4-5.7 s (each end +-0.5 s); 1.5 kg on +5 degrees, 60 s, meets its criterion in 0 of 8
    untuned (5 fall, at 5.0-12.5 s) and in 2 of 8 tuned (3 fall, at 14.2-51.6 s); counts +-1,
    the falls' ends +-0.5 s untuned, +-5 s tuned."""
    heavy = {"payload_kg": 1.0, "slope_deg": -5.0, "seconds": 12.0}
    for tuned, (first, last) in HEAVY_FALLS:
        falls = spread(("flat", heavy | {"tuning.enabled": tuned}, None)).falls
        assert len(falls) == 8, (tuned, falls)
        assert falls[0] == pytest.approx(first, abs=0.5), (tuned, falls)
        assert falls[-1] == pytest.approx(last, abs=0.5), (tuned, falls)
    up = {"payload_kg": 1.5, "slope_deg": 5.0}
    # tuned, (replicas that meet the criterion, that fall), (the first fall, the last), band [s]
    for tuned, (meets, fall), (first, last), band in (
        (False, (0, 5), (5.0, 12.5), 0.5),
        (True, (2, 3), (14.2, 51.6), 5.0),
    ):
        s = spread(("flat", up | {"tuning.enabled": tuned}, None))
        assert abs(s.successes - meets) <= 1 and abs(len(s.falls) - fall) <= 1, (tuned, s.falls)
        assert s.falls[0] == pytest.approx(first, abs=band), (tuned, s.falls)
        assert s.falls[-1] == pytest.approx(last, abs=band), (tuned, s.falls)
