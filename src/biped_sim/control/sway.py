"""Double support as one degree of freedom: the sway coordinate phi of the frontal five-link chain
(two feet on the ground, two legs kept parallel, the torso), eqs. (25)-(26).

`sway_jacobian` is J = dTheta/dphi for Theta = (left hip roll, right hip roll, left ankle roll,
right ankle roll), computed from the model at the current encoder pose: the null space of the
frontal-plane closure of the loop (the right sole's roll and its y, z offset in the left sole's
frame stay fixed), scaled so that phi is the legs' mean lean on their soles (the mean ankle roll).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from biped_sim.control.kinematics import Kinematics
from biped_sim.sim.model import MOTORS

ROLLS = ("left_hip_roll", "right_hip_roll", "left_ankle_roll", "right_ankle_roll")
"""Theta of eq. (25), in this order."""


def frontal_closure(kin: Kinematics) -> list[tuple[float, float, float]]:
    """The 4 columns (one per Theta) of the (3, 4) matrix: how the right sole's roll, y and z in
    the left sole's frame change with Theta. Each column is a hinge's screw motion seen from the
    left sole (the right sole's point Jacobian relative to the left sole's, as `mj_jacSite`
    gives them): +-(axis, axis x (right sole - anchor)), in the left sole's axes."""
    axes, anchors = kin.rows("xaxis"), kin.rows("xanchor")
    (ex, ey, ez), (ox, oy, oz) = kin.sole("left").axes, kin.sole("right").origin
    signs, right_foot = kin.signs["left"], kin.sole_bodies["right"]
    columns = []
    for name in ROLLS:
        j = kin.joint[name]
        s = signs[j][right_foot]
        ax, ay, az = axes[j]
        px, py, pz = anchors[j]
        dx, dy, dz = ox - px, oy - py, oz - pz
        vx, vy, vz = ay * dz - az * dy, az * dx - ax * dz, ax * dy - ay * dx
        columns.append(
            (
                s * (ax * ex[0] + ay * ex[1] + az * ex[2]),
                s * (vx * ey[0] + vy * ey[1] + vz * ey[2]),
                s * (vx * ez[0] + vy * ez[1] + vz * ez[2]),
            )
        )
    return columns


def det3(a: Sequence[float], b: Sequence[float], c: Sequence[float]) -> float:
    """The determinant of the 3 x 3 matrix with columns a, b, c."""
    return (
        a[0] * (b[1] * c[2] - b[2] * c[1])
        - a[1] * (b[0] * c[2] - b[2] * c[0])
        + a[2] * (b[0] * c[1] - b[1] * c[0])
    )


def sway_direction(kin: Kinematics) -> list[float]:
    """Eq. (25): J = dTheta/dphi at the pose last set by `kin.update`: the closure's null space,
    its generalised cross product (the signed 3 x 3 minors), scaled to a mean ankle-roll rate
    of 1."""
    c0, c1, c2, c3 = frontal_closure(kin)
    j = (det3(c1, c2, c3), -det3(c0, c2, c3), det3(c0, c1, c3), -det3(c0, c1, c2))
    scale = (j[2] + j[3]) / 2.0
    return [x / scale for x in j]


def sway_jacobian(kin: Kinematics) -> np.ndarray:
    """`sway_direction` as an array (4,)."""
    return np.array(sway_direction(kin))


def dot4(a: Sequence[float], b: Sequence[float]) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]


def sway_torques(j: Sequence[float], tau_phi: float) -> list[float]:
    """Eq. (26) inverted: the least-norm joint torques tau (4,) with J^T tau = tau_phi."""
    k = tau_phi / dot4(j, j)  # J^T J
    return [x * k for x in j]


SWAY, LEFT_ROLL, RIGHT_ROLL = (
    MOTORS.index(m) for m in ("hip_sway", "left_ankle_roll", "right_ankle_roll")
)


def sway_actuators(tau: Sequence[float]) -> dict[int, float]:
    """Joint torques on Theta to motor commands: the hip_sway motor drives both hip rolls through
    its tendon (coefficients 1/2), so its torque is their sum; ankle rolls are direct."""
    return {SWAY: float(tau[0] + tau[1]), LEFT_ROLL: float(tau[2]), RIGHT_ROLL: float(tau[3])}
