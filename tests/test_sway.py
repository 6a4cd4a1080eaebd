"""Eqs. (25)-(26): the sway Jacobian against finite differences, and the torque distribution."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from biped_sim.control.kinematics import Kinematics, point_in, sole_frame
from biped_sim.control.walk.sway import ROLLS, sway_actuators, sway_jacobian, sway_torques
from biped_sim.robots import load_robot
from biped_sim.robots.biped import MOTORS

POSES = [
    np.zeros(6),
    np.array([0.03, -0.05, 0.03, 0.05, 0.1, -0.04]),  # legs spread, swayed, on a slope-like pitch
    np.array([-0.06, 0.08, -0.06, -0.02, -0.08, 0.06]),
]


def right_sole_in_left(kin: Kinematics) -> np.ndarray:
    """The frontal-plane closure: the right sole's roll and its y, z in the left sole's frame."""
    left, right = sole_frame(kin.pose, kin.tree, 0), sole_frame(kin.pose, kin.tree, 1)
    rel = np.array(left.axes) @ np.array(right.axes).T  # left's rotation^T @ right's
    pos = point_in(left, right.origin)
    return np.array([np.arctan2(rel[2, 1], rel[2, 2]), pos[1], pos[2]])


def set_rolls(kin: Kinematics, q: np.ndarray, theta: np.ndarray) -> None:
    """Pose with the four roll joints at `theta` (hip rolls set individually, off the coupling)."""
    kin.update(q)
    for name, value in zip(ROLLS, theta, strict=True):
        kin.data.qpos[kin.model.joint(name).qposadr[0]] = value
    mujoco.mj_kinematics(kin.model, kin.data)


@pytest.mark.parametrize("q", POSES)
def test_sway_jacobian_keeps_both_soles_on_the_ground(q: np.ndarray) -> None:
    """Moving Theta along J by eps leaves the frontal closure unchanged to O(eps^2), while any
    other direction breaks it at O(eps); phi (the mean ankle roll) moves by eps."""
    kin = Kinematics(load_robot())
    kin.update(q)
    j = sway_jacobian(kin)
    theta0 = kin.data.qpos[[kin.model.joint(n).qposadr[0] for n in ROLLS]].copy()
    base = right_sole_in_left(kin)
    eps = 1e-4
    set_rolls(kin, q, theta0 + eps * j)
    along = np.abs(right_sole_in_left(kin) - base).max()
    assert along < 1e-2 * eps
    for other in np.eye(4):
        off = other - (other @ j) / (j @ j) * j
        set_rolls(kin, q, theta0 + eps * off / np.linalg.norm(off))
        assert np.abs(right_sole_in_left(kin) - base).max() > 0.03 * eps
    assert (j[2] + j[3]) / 2 == pytest.approx(1.0)
    assert j[0] == pytest.approx(j[1], abs=0.02)  # the legs stay parallel: hip rolls equal


def test_torque_distribution_is_the_generalised_inverse_of_jt() -> None:
    kin = Kinematics(load_robot())
    kin.update(POSES[1])
    j = sway_jacobian(kin)
    tau = sway_torques(j, 1.7)
    assert j @ tau == pytest.approx(1.7)  # eq. (26)
    assert tau == pytest.approx(np.linalg.pinv(j[None, :]) @ [1.7])
    motors = np.zeros(len(MOTORS))
    sway_actuators(tau, motors)
    assert motors[MOTORS.index("hip_sway")] == pytest.approx(tau[0] + tau[1])
    assert motors[MOTORS.index("left_ankle_roll")] == pytest.approx(tau[2])
