"""Single support's stepping, compiled (`biped_sim.jit`): the hip motors on PD trajectories
without gravity compensation (the paper's "trajectory tracking control ... in the joint space")
and the swing sole held parallel to the support sole."""

from __future__ import annotations

from typing import Any

import numpy as np

from biped_sim.control.kinematics import TOTAL_MASS, com_rate, vector_in
from biped_sim.control.references import blend, lift_bump
from biped_sim.control.walk.joints import (
    ANKLE_PITCH,
    ANKLE_ROLL,
    HIP_PITCH,
    HIP_ROLL,
    U_PITCH,
    U_ROLL,
)
from biped_sim.control.walk.params import HipsLaw, Sensed, SwingAnkleLaw
from biped_sim.jit import njit
from biped_sim.robots.biped import LEFT, RIGHT
from biped_sim.sim.model import G


@njit
def hip_swing(
    hips: HipsLaw,
    q: np.ndarray,
    qd: np.ndarray,
    sole_load: np.ndarray,
    support: int,
    elapsed: float,
    swing_start: float,
) -> float:
    """The hip swing's torque: a quintic from `swing_start` to +-swing_rad, PD without gravity
    compensation, scaled by the support sole's grip (its second-most-loaded cell over
    `swing_grip_n`) if that is set."""
    toward_support = 1.0 if support == LEFT else -1.0
    h_d, h_rate = blend(swing_start, toward_support * hips.swing_rad, hips.swing_s, elapsed)
    h = HIP_PITCH[LEFT]
    torque = hips.swing_kp * (h_d - q[h]) - hips.swing_kd * (qd[h] - h_rate)
    if hips.swing_grip_n > 0.0:  # the sole's grip: its second-most-loaded cell
        sole_loads = np.sort(sole_load)
        torque *= min(1.0, sole_loads[2] / hips.swing_grip_n)
    return torque


@njit
def hip_sway(
    hips: HipsLaw,
    sensed: Sensed,
    q: np.ndarray,
    qd: np.ndarray,
    sole: Any,
    support: int,
    elapsed: float,
) -> float:
    """The hip sway's torque: PD on the torso's roll relative to the support sole, with the lift
    bump, and with `sway_feedforward` the swing leg's weight held."""
    pose, tree = sensed.pose, sensed.tree
    total_mass = tree[TOTAL_MASS]
    toward_support = 1.0 if support == LEFT else -1.0
    hip_roll = 0.5 * (q[HIP_ROLL[LEFT]] + q[HIP_ROLL[RIGHT]])
    hip_roll_rate = 0.5 * (qd[HIP_ROLL[LEFT]] + qd[HIP_ROLL[RIGHT]])
    torso_roll = -(q[ANKLE_ROLL[support]] + hip_roll)
    torso_roll_rate = -(qd[ANKLE_ROLL[support]] + hip_roll_rate)
    lift = -toward_support * lift_bump(hips.lift_rad, hips.lift_s, elapsed)
    ff = 0.0
    if hips.sway_feedforward:
        # dV/d(hip rolls), V the potential with gravity normal to the support sole
        both = np.array([HIP_ROLL[LEFT], HIP_ROLL[RIGHT]])
        ff = (
            total_mass
            * G
            * vector_in(
                sole, com_rate(pose, tree, support, both, np.ones(2), np.empty(0, np.int64))
            )[2]
        )
    return hips.sway_kp * (torso_roll - lift) + hips.sway_kd * torso_roll_rate + ff


@njit
def swing_sole(
    swing_ankle: SwingAnkleLaw,
    q: np.ndarray,
    qd: np.ndarray,
    support: int,
    elapsed: float,
    u: np.ndarray,
) -> None:
    """The swing ankle's roll and pitch into `u`: the swing sole parallel to the support sole,
    softened late in the swing."""
    swing = 1 - support
    k = swing_ankle.kp * (swing_ankle.soften if elapsed > swing_ankle.soften_after_s else 1.0)
    a_sup, a_sw = ANKLE_ROLL[support], ANKLE_ROLL[swing]
    u[U_ROLL[swing]] = k * (q[a_sup] - q[a_sw]) - swing_ankle.kd * (qd[a_sw] - qd[a_sup])
    pitch_target = q[HIP_PITCH[support]] + q[ANKLE_PITCH[support]] - q[HIP_PITCH[swing]]
    pitch_rate = (
        qd[ANKLE_PITCH[swing]]
        + qd[HIP_PITCH[swing]]
        - qd[HIP_PITCH[support]]
        - qd[ANKLE_PITCH[support]]
    )
    u[U_PITCH[swing]] = k * (pitch_target - q[ANKLE_PITCH[swing]]) - swing_ankle.kd * pitch_rate
