"""Double support as one degree of freedom: the sway coordinate phi of the frontal five-link chain
(two feet on the ground, two legs kept parallel, the torso), eqs. (25)-(26).

`sway_jacobian` is J = dTheta/dphi for Theta = (left hip roll, right hip roll, left ankle roll,
right ankle roll), computed from the model at the current encoder pose: the null space of the
frontal-plane closure of the loop (the right sole's roll and its y, z offset in the left sole's
frame stay fixed), scaled so that phi is the legs' mean lean on their soles (the mean ankle roll).
"""

from __future__ import annotations

import mujoco
import numpy as np

from biped_sim.kinematics import MOTORS, Kinematics

ROLLS = ("left_hip_roll", "right_hip_roll", "left_ankle_roll", "right_ankle_roll")
"""Theta of eq. (25), in this order."""


def frontal_closure(kin: Kinematics) -> np.ndarray:
    """(3, 4): how the right sole's roll, y and z in the left sole's frame change with Theta."""
    m, d = kin.model, kin.data
    mujoco.mj_comPos(m, d)  # the Jacobians need the pose's cdof
    cols = [m.joint(j).dofadr[0] for j in ROLLS]
    jac = {}
    for side in ("left", "right"):
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jp, jr, kin.sole_sites[side])
        jac[side] = (jp[:, cols], jr[:, cols])
    left, right = kin.sole("left"), kin.sole("right")
    offset = right.origin - left.origin
    # Relative twist of the right sole seen from the left sole, in the left sole's axes.
    w_rel = jac["right"][1] - jac["left"][1]
    v_rel = jac["right"][0] - jac["left"][0] - np.cross(jac["left"][1].T, offset).T
    w_rel, v_rel = left.rot.T @ w_rel, left.rot.T @ v_rel
    return np.vstack([w_rel[0], v_rel[1], v_rel[2]])


def sway_jacobian(kin: Kinematics) -> np.ndarray:
    """Eq. (25): J (4,) with dTheta = J dphi at the pose last set by `kin.update`."""
    _, _, vt = np.linalg.svd(frontal_closure(kin))
    j = vt[-1]
    return j / j[2:].mean()


def sway_torques(j: np.ndarray, tau_phi: float) -> np.ndarray:
    """Eq. (26) inverted: the least-norm joint torques tau (4,) with J^T tau = tau_phi."""
    return j * (tau_phi / float(j @ j))


def sway_actuators(tau: np.ndarray) -> dict[int, float]:
    """Joint torques on Theta to motor commands: the hip_sway motor drives both hip rolls through
    its tendon (coefficients 1/2), so its torque is their sum; ankle rolls are direct."""
    return {
        MOTORS.index("hip_sway"): float(tau[0] + tau[1]),
        MOTORS.index("left_ankle_roll"): float(tau[2]),
        MOTORS.index("right_ankle_roll"): float(tau[3]),
    }
