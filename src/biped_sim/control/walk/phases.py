"""The walk's compiled laws, one function a phase (`biped_sim.jit`), on the pose MuJoCo's
kinematics leaves (`Kinematics.pose`, `Kinematics.tree`), the motors' encoders and the load
cells: double support, eq. (24) on the sway coordinate phi (eqs. 25-26); single support, eq.
(24) or (2) on the support ankle roll; the ankle pitches held square or on the sagittal CoP; the
switching rule's inputs and each table's gravity term.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from biped_sim.control.kinematics import (
    TOTAL_MASS,
    ankle,
    cells,
    com,
    com_rate,
    joint_angles,
    mass_without,
    point_in,
    sole_frame,
    vector_in,
)
from biped_sim.control.laws import (
    COP_GRAVITY,
    MODEL_GRAVITY,
    balance_torque,
    cop_error,
    force_error,
    gravity_cop,
    gravity_model,
)
from biped_sim.control.references import blend, quintic_from
from biped_sim.control.walk.joints import (
    ANKLE_PITCH,
    ANKLE_ROLL,
    HIP_PITCH,
    U_PITCH,
    U_ROLL,
    U_SWAY,
    U_SWING,
)
from biped_sim.control.walk.params import (
    DOUBLE_G,
    SAGITTAL_G,
    SINGLE_G,
    Gravity,
    Record,
    SagittalLaw,
    Sensed,
    WalkLaws,
    named,
)
from biped_sim.control.walk.settings import THETA_D
from biped_sim.control.walk.stepping import hip_sway, hip_swing, swing_sole
from biped_sim.control.walk.sway import (
    ROLL_HINGES,
    dot4,
    sway_actuators,
    sway_direction,
    sway_torques,
)
from biped_sim.jit import njit
from biped_sim.robots.biped import LEFT, MOTORS, RIGHT
from biped_sim.sim.model import G
from biped_sim.sim.sensing import cop, lowpass

FIXED, STATIC_COP = THETA_D.index("fixed"), THETA_D.index("static_cop")


@njit
def cop_in(frame: Any, forces: np.ndarray, points: np.ndarray) -> tuple[float, float, float]:
    """The CoP of `forces` at `points` (torso frame) in `frame` (eq. 23 on each axis); zeros
    when they are unloaded."""
    total = 0.0
    for f in forces:
        total += f
    return point_in(frame, cop(forces, points)) if total > 0.0 else (0.0, 0.0, 0.0)


@njit
def switching(
    pose: Any, tree: Any, side: int, target: int, load: np.ndarray
) -> tuple[float, float]:
    """Double support's switching inputs, lateral (y) in the `side` sole's frame: the new support
    foot's centre and the CoP of all eight cells [m]."""
    sole = sole_frame(pose, tree, side)
    target_y = point_in(sole, sole_frame(pose, tree, target).origin)[1]
    return target_y, cop_in(sole, load, cells(pose, tree))[1]


@njit
def force_across(frame: Any, forces: np.ndarray, points: np.ndarray) -> float:
    """Eq. (2)'s integrand F_H - F_T across a sole (`laws.force_error`): the load of `forces`' cells
    at `points` (torso frame) toward -y in the sole's `frame` less that of those toward +y. With
    the roll's lean toward +y as eq. (8)'s theta toward the toe, a still sole has it tau / l. [N]"""
    heel = toe = 0.0
    for k in range(len(forces)):
        if point_in(frame, points[k])[1] < 0.0:
            heel += forces[k]
        else:
            toe += forces[k]
    return force_error(heel, toe)


@njit
def gravity_term(gravity: Any, table: int, model_term: float, p_cop: float, mass: float) -> float:
    """The gravity term of `table` (`params.GRAVITY_TABLES`' index): the model's, the paper's
    M g P_CoP (its CoP through `gravity`'s low-pass of the sagittal law or of the two phases'
    lateral CoP), or none (eq. 1)."""
    mode = gravity.modes[table]
    if mode == MODEL_GRAVITY:
        return model_term
    if mode == COP_GRAVITY:
        on, step, steady, state = gravity.filters[1 if table == SAGITTAL_G else 0]
        p = lowpass(step, steady, state, np.array([p_cop]))[0] if on else p_cop
        return gravity_cop(mass, p)
    return 0.0


@njit
def sagittal(
    pose: Any,
    tree: Any,
    q: np.ndarray,
    qd: np.ndarray,
    load: np.ndarray,
    feet: np.ndarray,
    side: int,
    law: SagittalLaw,
    integral: float,
    gravity: Gravity,
    dt: float,
) -> tuple[float, float, float]:
    """Eq. (24) on the sagittal CoP of the loaded `feet` (each cell in its own sole's frame, x),
    kp/kd on the torso's lean toward +x relative to the soles, -(hip pitch + ankle pitch), in the
    `side` sole's frame. Returns the body torque tau about +y (each ankle joint takes
    -tau / len(feet)), the CoP x and the integral."""
    n = len(feet)
    forces, points, at = np.empty(4 * n), np.empty((4 * n, 1)), cells(pose, tree)
    theta = theta_dot = ankle_x = 0.0
    sole = sole_frame(pose, tree, side)
    for i in range(n):
        foot = feet[i]
        own = sole_frame(pose, tree, foot)
        for c in range(4):
            forces[4 * i + c] = load[4 * foot + c]
            points[4 * i + c, 0] = point_in(own, at[4 * foot + c])[0]
        theta += q[HIP_PITCH[foot]] + q[ANKLE_PITCH[foot]]
        theta_dot += qd[HIP_PITCH[foot]] + qd[ANKLE_PITCH[foot]]
        ankle_x += point_in(sole, ankle(pose, tree, foot))[0]
    p_x = cop(forces, points)[0]
    theta, theta_dot, ankle_x = -theta / n, -theta_dot / n, ankle_x / n
    mass = mass_without(tree, feet)
    x_offset = point_in(sole, com(pose, tree, feet))[0] - ankle_x
    integral += (p_x - law.p_d_m) * dt
    g = gravity_term(gravity, SAGITTAL_G, gravity_model(mass, x_offset), p_x, mass)
    return balance_torque(law.gains, law.theta_d - theta, theta_dot, integral, g), p_x, integral


@njit
def hold_square(kp: float, kd: float, q: np.ndarray, qd: np.ndarray, foot: int) -> float:
    """PD holding a sole square to the torso: hip pitch + ankle pitch = 0."""
    a, h = ANKLE_PITCH[foot], HIP_PITCH[foot]
    return kp * (-q[h] - q[a]) - kd * (qd[a] + qd[h])


@njit
def posture_error(
    law: Any,
    start: tuple[float, float, float],
    sway: tuple[float, float],
    com_y: tuple[float, float],
    p_d: tuple[float, float],
    target_y: float,
    elapsed: float,
) -> tuple[float, float]:
    """Double support's kp, kd error and rate on its posture reference (`law.theta_d`): phi
    (`sway`, phi and its rate) against its value at the phase's start (`fixed`, `start[1]`), or
    the CoM (`com_y`, its y and dCoM/dphi [m/rad]) against P_d(t) (`static_cop`, `p_d` and its
    rate) or against its quintic from `start`'s CoM and rate to the target."""
    phi, phi_dot = sway
    if law.theta_d == FIXED:  # phi_d, phi at the phase's start
        return start[1] - phi, phi_dot
    com_d, com_rate_d = (
        p_d
        if law.theta_d == STATIC_COP
        else quintic_from(start[1], start[2], target_y, law.duration_s, elapsed)
    )
    y, dcom = com_y
    return (com_d - y) / dcom, phi_dot - com_rate_d / dcom


@njit
def double_gravity(
    gravity: Any, pose: Any, tree: Any, sole: Any, rate_z: float, p_cop: float
) -> float:
    """Double support's gravity term: the model's, -dV/dphi, V the potential with gravity normal
    to the sole, V = M G (com - origin).z in the sole's frame (`rate_z` the CoM's rate along phi
    there [m/rad]); or M g P_CoP from the ankles' midpoint; or none."""
    g = -tree[TOTAL_MASS] * G * rate_z
    if gravity.modes[DOUBLE_G] != MODEL_GRAVITY:
        ankles_y = (
            point_in(sole, ankle(pose, tree, LEFT))[1] + point_in(sole, ankle(pose, tree, RIGHT))[1]
        ) / 2
        both_feet = np.array([LEFT, RIGHT])
        g = gravity_term(gravity, DOUBLE_G, g, p_cop - ankles_y, mass_without(tree, both_feet))
    return g


@njit
def double_support(
    sensed: Any,
    side: int,
    target: int,
    elapsed: float,
    start: tuple[float, float, float],
    support_cop: float,
    integral: float,
    sag_integral: float,
    plain_laws: Any,
) -> Any:
    """Double support in the `side` sole's frame, shifting toward the `target` foot, `elapsed`
    [s] into the phase, from the motors' encoders and the load cells: eq. (24) on phi (eqs.
    25-26), P_d(t) a quintic from `start`'s CoP (NaN: take the support sole's low-passed CoP,
    else this one) to the target's centre, kp, kd on the posture reference `theta_d` (its start
    in `start`: the CoM and its rate, or phi "fixed"). Returns the torques, the start, the
    lateral and sagittal integrals and the `Record`. `sensed` and `plain_laws` are a `Sensed` and
    `WalkLaws` as plain tuples (`plain`)."""
    sensed, laws = Sensed(*sensed), named(plain_laws)
    pose, tree, load = sensed.pose, sensed.tree, sensed.load
    law, gravity, dt = laws.double, laws.gravity, laws.dt
    q, qd = joint_angles(sensed.q), joint_angles(sensed.qd)  # the eight hinges'
    sole = sole_frame(pose, tree, side)
    target_y = point_in(sole, sole_frame(pose, tree, target).origin)[1]
    p_cop = cop_in(sole, load, cells(pose, tree))[1]
    no_feet, both_feet, rolls = (
        np.empty(0, np.int64),
        np.array([LEFT, RIGHT]),
        np.array(ROLL_HINGES),
    )
    com_y = point_in(sole, com(pose, tree, no_feet))[1]
    j = sway_direction(pose, tree)
    phi_dot = dot4(j, qd[rolls]) / dot4(j, j)
    phi = (q[ANKLE_ROLL[LEFT]] + q[ANKLE_ROLL[RIGHT]]) / 2  # the mean ankle roll (`sway`)
    # The CoM seen from the sole as phi moves (Theta = J phi): [m/rad]
    rate = vector_in(sole, com_rate(pose, tree, side, rolls, j, no_feet))
    dcom = rate[1]
    held = law.theta_d == FIXED
    if math.isnan(start[0]):
        reference = (phi, 0.0) if held else (com_y, dcom * phi_dot)
        start = (p_cop if math.isnan(support_cop) else support_cop, reference[0], reference[1])
    p_d, p_d_rate = blend(start[0], target_y, law.duration_s, elapsed)
    theta_error, theta_dot = posture_error(
        law, start, (phi, phi_dot), (com_y, dcom), (p_d, p_d_rate), target_y, elapsed
    )
    g = double_gravity(gravity, pose, tree, sole, rate[2], p_cop)
    integral += (p_cop - p_d) * dt
    tau_phi = balance_torque(law.gains, theta_error, theta_dot, integral, g)
    u = np.zeros(len(MOTORS))
    sway_actuators(sway_torques(j, tau_phi), u)
    u[U_SWING] = 0.0  # the sagittal motor gives zero output in double support
    pitches = (law.pitch_kp, law.pitch_kd)
    cop_x, sag_integral = ankle_pitches(
        sensed, q, qd, both_feet, side, laws, pitches, sag_integral, u
    )
    return u, start, integral, sag_integral, Record(cop_x, p_cop, p_d, side, tau_phi, g)


@njit
def ankle_pitches(
    sensed: Sensed,
    q: np.ndarray,
    qd: np.ndarray,
    feet: np.ndarray,
    side: int,
    laws: WalkLaws,
    square: tuple[float, float],
    sag_integral: float,
    u: np.ndarray,
) -> tuple[float, float]:
    """The support `feet`'s ankle pitches into `u`: eq. (24) on their sagittal CoP, each taking
    its share, or each sole held square to the torso (PD `square`, kp and kd). Returns the
    sagittal CoP (NaN when held square) and the sagittal integral."""
    if not laws.sagittal.cop:
        for foot in feet:
            u[U_PITCH[foot]] = hold_square(square[0], square[1], q, qd, foot)
        return math.nan, sag_integral
    tau_x, cop_x, sag_integral = sagittal(
        sensed.pose,
        sensed.tree,
        q,
        qd,
        sensed.load,
        feet,
        side,
        laws.sagittal,
        sag_integral,
        laws.gravity,
        laws.dt,
    )
    for foot in feet:
        u[U_PITCH[foot]] = -tau_x / len(feet)  # the body gets minus the joint torque
    return cop_x, sag_integral


@njit
def single_support(
    sensed: Any,
    support: int,
    elapsed: float,
    swing_start: float,
    integral: float,
    sag_integral: float,
    plain_laws: Any,
) -> Any:
    """Single support on the `support` foot, `elapsed` [s] into the phase, from the motors'
    encoders and the load cells: eq. (24) on its ankle roll with a constant P_d (more inward late
    in the phase), or eq. (2) (`force_across`: its integral drives the CoP to the sole's centre,
    kp still aiming the CoM at P_d); the hip motors on PD trajectories (hip_swing from
    `swing_start`, its torque scaled by the sole's grip, its second-most-loaded cell over
    `hips.swing_grip_n`, if that is set); the swing sole parallel to the support sole. Returns
    the torques, the lateral and sagittal integrals and the `Record` (`sensed` and `plain_laws`
    as `double_support`'s)."""
    sensed, laws = Sensed(*sensed), named(plain_laws)
    pose, tree, load = sensed.pose, sensed.tree, sensed.load
    law, gravity, dt = laws.single, laws.gravity, laws.dt
    q, qd = joint_angles(sensed.q), joint_angles(sensed.qd)  # the eight hinges'
    total_mass = tree[TOTAL_MASS]
    toward_support = 1.0 if support == LEFT else -1.0  # the support foot's side, in y
    sole = sole_frame(pose, tree, support)
    at = 4 * support
    forces, points = load[at : at + 4], cells(pose, tree)[at : at + 4]
    p_cop = cop_in(sole, forces, points)[1]
    foot = np.array([support])
    mass_above = mass_without(tree, foot)
    # [m] the CoM above the support ankle, laterally from it, in the support sole's frame,
    # and its rate with the support ankle roll [m/rad] (the ankle, on the support foot, does
    # not move seen from its sole).
    y_offset = (
        point_in(sole, com(pose, tree, foot))[1] - point_in(sole, ankle(pose, tree, support))[1]
    )
    roll = np.array([ANKLE_ROLL[support]])
    d_offset = vector_in(sole, com_rate(pose, tree, support, roll, np.ones(1), foot))[1]
    inward = -toward_support
    p_d = inward * (law.p_d_m + (law.slant_m if elapsed > law.slant_start_s else 0.0))
    integral += (force_across(sole, forces, points) if law.force else cop_error(p_cop, p_d)) * dt
    # The posture target: statically the CoP sits under the whole CoM (the foot's CoM is
    # under its ankle), so aim the CoM above the ankle at P_d.
    com_y = mass_above * y_offset / total_mass
    theta_error = (p_d - com_y) / (d_offset * mass_above / total_mass)
    g = gravity_term(gravity, SINGLE_G, gravity_model(mass_above, y_offset), p_cop, mass_above)
    u = np.zeros(len(MOTORS))
    u[U_ROLL[support]] = balance_torque(
        law.gains, theta_error, qd[ANKLE_ROLL[support]], integral, g
    )
    pitches = (law.pitch_kp, law.pitch_kd)
    cop_x, sag_integral = ankle_pitches(
        sensed, q, qd, foot, support, laws, pitches, sag_integral, u
    )
    u[U_SWING] = hip_swing(laws.hips, q, qd, forces, support, elapsed, swing_start)
    u[U_SWAY] = hip_sway(laws.hips, sensed, q, qd, sole, support, elapsed)
    swing_sole(laws.swing_ankle, q, qd, support, elapsed, u)
    return u, integral, sag_integral, Record(cop_x, p_cop, p_d, support, u[U_ROLL[support]], g)
