"""Double support as one degree of freedom: the sway coordinate phi of the frontal five-link chain
(two feet on the ground, two legs kept parallel, the torso), eqs. (25)-(26).

`sway_direction` is J = dTheta/dphi for Theta = (left hip roll, right hip roll, left ankle roll,
right ankle roll), computed from the model at the current encoder pose: the null space of the
frontal-plane closure of the loop (the right sole's roll and its y, z offset in the left sole's
frame stay fixed), scaled so that phi is the legs' mean lean on their soles (the mean ankle roll).
Compiled (numba), on `Kinematics.pose` and `Kinematics.tree` as the kinematics' functions are.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from biped_sim.control.kinematics import (
    HINGE_JOINTS,
    SIGNS,
    SOLE_BODIES,
    XANCHOR,
    XAXIS,
    Kinematics,
    sole_frame,
)
from biped_sim.jit import njit
from biped_sim.robots.biped import HINGES, MOTORS

ROLLS = ("left_hip_roll", "right_hip_roll", "left_ankle_roll", "right_ankle_roll")
"""Theta of eq. (25), in this order."""
ROLL_HINGES = tuple(HINGES.index(name) for name in ROLLS)
SWAY, LEFT_ROLL, RIGHT_ROLL = (
    MOTORS.index(m) for m in ("hip_sway", "left_ankle_roll", "right_ankle_roll")
)


@njit
def frontal_closure(pose: Any, tree: Any) -> np.ndarray:
    """The (3, 4) matrix, one column per Theta: how the right sole's roll, y and z in the left
    sole's frame change with Theta. Each column is a hinge's screw motion seen from the left sole
    (the right sole's point Jacobian relative to the left sole's, as `mj_jacSite` gives them):
    +-(axis, axis x (right sole - anchor)), in the left sole's axes."""
    axes, anchors = pose[XAXIS], pose[XANCHOR]
    (ex, ey, ez), (ox, oy, oz) = sole_frame(pose, tree, 0).axes, sole_frame(pose, tree, 1).origin
    signs, right_foot = tree[SIGNS][0], tree[SOLE_BODIES][1]
    columns = np.empty((3, 4))
    for k in range(4):
        j = tree[HINGE_JOINTS][ROLL_HINGES[k]]
        s = signs[j, right_foot]
        ax, ay, az = axes[j]
        px, py, pz = anchors[j]
        dx, dy, dz = ox - px, oy - py, oz - pz
        vx, vy, vz = ay * dz - az * dy, az * dx - ax * dz, ax * dy - ay * dx
        columns[0, k] = s * (ax * ex[0] + ay * ex[1] + az * ex[2])
        columns[1, k] = s * (vx * ey[0] + vy * ey[1] + vz * ey[2])
        columns[2, k] = s * (vx * ez[0] + vy * ez[1] + vz * ez[2])
    return columns


@njit
def det3(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    """The determinant of the 3 x 3 matrix with columns a, b, c."""
    return (
        a[0] * (b[1] * c[2] - b[2] * c[1])
        - a[1] * (b[0] * c[2] - b[2] * c[0])
        + a[2] * (b[0] * c[1] - b[1] * c[0])
    )


@njit
def sway_direction(pose: Any, tree: Any) -> np.ndarray:
    """Eq. (25): J = dTheta/dphi (4,) at the pose: the closure's null space, its generalised cross
    product (the signed 3 x 3 minors), scaled to a mean ankle-roll rate of 1."""
    c0, c1, c2, c3 = frontal_closure(pose, tree).T
    j = np.array([det3(c1, c2, c3), -det3(c0, c2, c3), det3(c0, c1, c3), -det3(c0, c1, c2)])
    return j / ((j[2] + j[3]) / 2.0)


def sway_jacobian(kin: Kinematics) -> np.ndarray:
    """`sway_direction` at the pose last set by `kin.update`."""
    return sway_direction(kin.pose, kin.tree)


@njit
def dot4(a: Any, b: Any) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]


@njit
def sway_torques(j: np.ndarray, tau_phi: float) -> np.ndarray:
    """Eq. (26) inverted: the least-norm joint torques tau (4,) with J^T tau = tau_phi."""
    return j * (tau_phi / dot4(j, j))  # J^T J


@njit
def sway_actuators(tau: np.ndarray, u: np.ndarray) -> None:
    """Joint torques on Theta to motor commands `u`: the hip_sway motor drives both hip rolls
    through its tendon (coefficients 1/2), so its torque is their sum; ankle rolls are direct."""
    u[SWAY], u[LEFT_ROLL], u[RIGHT_ROLL] = tau[0] + tau[1], tau[2], tau[3]
