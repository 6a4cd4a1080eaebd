"""The walking controller: the paper's phase-switching gait ("Actual control", "Switching").

It reads an `Observation` only (six motor encoders, eight load cells, time) and knows the robot's
own geometry and masses (`Kinematics`); every lateral quantity is in a sole's frame, so nothing
depends on the floor's slope, which the robot never learns.

- Double support: eq. (24) on the sway coordinate phi (eqs. 25-26), P_d(t) a quintic from the CoP
  at the phase's start to the centre of the new support foot; the kp, kd terms follow a CoM
  quintic to the same point; the sagittal hip motor gives zero output.
- Single support: eq. (24) on the support ankle roll with a constant P_d (more inward late in the
  phase: the slant that promotes landing); the hip motors follow PD trajectories (the swing's,
  with `hips.swing_grip_n`, held back while the support sole bears on one cell).
- Ankle pitches (`sagittal.mode`): held square to the torso, or eq. (24) on the sagittal CoP in
  both phases, so the posture finds the slope.

Lateral axes (derived for this model): a leg's lean toward +y on its flat sole is its ankle roll,
and the ankle-roll torque is the paper's tau in that sense; a still sole gives P_y = -tau / W, so
eq. (24)'s kf is negative.

Each phase's law is one compiled function (`biped_sim.jit`) on the pose MuJoCo's kinematics
leaves (`Kinematics.pose`, `Kinematics.tree`) and the settings as tuples of floats; the class
keeps the gait's state and the phase machine, as Python, and hands each step to the phase's
function.
"""

from __future__ import annotations

import math
from dataclasses import astuple
from typing import Any

import numpy as np

from biped_sim.control.kinematics import (
    LEFT,
    RIGHT,
    SIDES,
    TOTAL_MASS,
    Kinematics,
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
    GRAVITY,
    MODEL_GRAVITY,
    balance_torque,
    gains_of,
    gravity_cop,
    gravity_model,
)
from biped_sim.control.references import blend, lift_bump, quintic_from
from biped_sim.control.walk.gait import Phase, PhaseMachine
from biped_sim.control.walk.settings import WalkController
from biped_sim.control.walk.stability import PHASES, WalkPhase, kept_kf, window_table
from biped_sim.control.walk.sway import (
    ROLL_HINGES,
    dot4,
    sway_actuators,
    sway_direction,
    sway_torques,
)
from biped_sim.jit import njit
from biped_sim.sim.controller import Robot
from biped_sim.sim.model import MOTORS, G
from biped_sim.sim.sensing import LowPass, Observation, cop, first_order, lowpass

# Indices into the eight hinge angles (see kinematics.joint_angles), by side.
HIP_ROLL = (0, 4)
HIP_PITCH = (1, 5)
ANKLE_PITCH = (2, 6)
ANKLE_ROLL = (3, 7)
# Indices into the six motors, by side.
U_ROLL = (MOTORS.index("left_ankle_roll"), MOTORS.index("right_ankle_roll"))
U_PITCH = (MOTORS.index("left_ankle_pitch"), MOTORS.index("right_ankle_pitch"))
U_SWING, U_SWAY = MOTORS.index("hip_swing"), MOTORS.index("hip_sway")
PROBES = (
    ("phase", 0, int),
    ("cop", 2, float),
    ("p_d", 0, float),
    ("p_d_sole", 0, int),
    ("p_d_x", 0, float),
    ("tau_balance", 0, float),
    ("gravity_term", 0, float),
)
"""What `probe` returns, in order: name, width (0: a scalar) and type of each recorded series.
`p_d` is lateral, in the frame of sole `p_d_sole` (0 left, 1 right): the judge compares the true
CoP with it there (`metrics.walk_metrics`)."""
NO_START = (math.nan, math.nan, math.nan)


class WalkBalance:
    """`step(obs) -> ctrl` for the six motors; `probe()` its internal state for recording."""

    def __init__(self, settings: WalkController) -> None:
        self.settings = settings

    def reset(self, robot: Robot) -> None:
        """A fresh gait, in double support shifting toward the left foot, for `robot`."""
        s = self.settings
        ds, ss, sg, hips, sw = s.double_support, s.single_support, s.sagittal, s.hips, s.swing_ankle
        self.kin = Kinematics(robot.model)
        self.weight = self.kin.total_mass * G
        self.machine = PhaseMachine(s, self.weight)
        self.dt = 1.0 / s.rate_hz
        filters = [LowPass(s.gravity_cop_cutoff_hz, s.rate_hz, 1) for _ in range(2)]
        # The phases' settings, as their compiled functions take them:
        self.gravity = (
            GRAVITY.index(s.gravity),
            tuple((f.on, f.step, f.steady, f.state) for f in filters),
        )
        self.sagittal = (sg.mode == "cop", gains_of(sg.balance), sg.balance.theta_d, sg.p_d_m)
        self.double_support = (gains_of(ds.balance), ds.duration_s, ds.pitch_kp, ds.pitch_kd)
        self.single_support = (
            gains_of(ss.balance),
            ss.p_d_m,
            ss.slant_m,
            ss.slant_start_s,
            ss.pitch_kp,
            ss.pitch_kd,
        )
        self.hips = (
            hips.swing_rad,
            hips.swing_s,
            hips.swing_kp,
            hips.swing_kd,
            hips.sway_kp,
            hips.sway_kd,
            hips.lift_rad,
            hips.lift_s,
            hips.sway_feedforward,
            hips.swing_grip_n,
        )
        self.swing_ankle = (sw.kp, sw.kd, sw.soften_after_s, sw.soften)
        # Online gain keeping: each phase's kf window by side, tabulated from the own model.
        self.windows = (
            {
                (phase, side): astuple(window_table(robot.model, s, phase, side))
                for phase in PHASES
                for side in (LEFT, RIGHT)
            }
            if s.tuning.enabled
            else None
        )
        self.load_sum: float | None = None  # [N] low-passed, for the tuning
        self.sag_integral = 0.0  # of P_CoP,x - P_d,x, eq. (24) on the ankle pitches
        # (reset at phase changes only with sagittal.reset_integral)
        self.integral = 0.0  # of P_CoP - P_d, eq. (24); reset at every phase change
        self.frame = "right"  # double support's frame: the sole the CoP leaves
        self.switch_cop: float | None = None  # low-passed lateral CoP for the switching rule
        self.support_cop = math.nan  # low-passed CoP of the support sole (NaN before one)
        self.ds_start: tuple[float, float, float] | None = None  # P_d's start, CoM and its rate
        self.swing_start = 0.0  # [rad] hip_swing at the start of single support
        # PROBES after the phase, but p_d_x:
        self.record: tuple[float, ...] = (math.nan, math.nan, math.nan, 1, 0.0, 0.0)
        self.p_d_x = sg.p_d_m if sg.mode == "cop" else math.nan

    probes = PROBES

    def probe(self) -> tuple[float, ...]:
        """What the controller believes, for recording (`PROBES`): the phase, the CoP (x, y),
        P_d [m] and its sole, the sagittal P_d (NaN with the soles held square) [m], the balance
        torque and its gravity term [N m]."""
        return (self.machine.phase, *self.record[:4], self.p_d_x, *self.record[4:])

    def step(self, obs: Observation) -> np.ndarray:
        kin, s, machine = self.kin, self.settings, self.machine
        q, qd, load = obs.q, obs.qd, obs.load  # the motors'
        kin.update(q)
        before = machine.phase
        target_y = 0.0
        if before is Phase.DOUBLE_SUPPORT:  # the switching CoP counts in double support only
            target_y, cop_y = switching(
                kin.pose, kin.tree, SIDES.index(self.frame), SIDES.index(machine.target), load
            )
            self.switch_cop = first_order(
                self.switch_cop, cop_y, s.double_support.switch_cutoff_hz, self.dt
            )
        loads = load.tolist()
        left, right = sum(loads[:4]), sum(loads[4:])
        if self.windows is not None:
            self.load_sum = first_order(self.load_sum, left + right, s.tuning.cutoff_hz, self.dt)
        cop_y = self.switch_cop or 0.0  # read in double support only
        if machine.update(obs.time, left, right, cop_y, target_y):
            self.integral = 0.0
            if s.sagittal.reset_integral:
                self.sag_integral = 0.0
            if machine.phase is Phase.DOUBLE_SUPPORT:
                self.frame = "left" if before is Phase.LEFT_SUPPORT else "right"
                self.switch_cop, self.ds_start = None, None
            else:
                self.swing_start = float(q[U_SWING])
        phase = machine.phase
        if phase is Phase.FALLEN:
            return np.zeros(len(MOTORS))
        if phase is Phase.DOUBLE_SUPPORT:
            if self.ds_start is None:
                if sum(loads) < 0.5 * self.weight:  # no valid CoP yet: the run's first instant
                    return np.zeros(len(MOTORS))
                machine.entered_s = obs.time
            u, self.ds_start, self.integral, self.sag_integral, self.record = double_support(
                kin.pose,
                kin.tree,
                SIDES.index(self.frame),
                SIDES.index(machine.target),
                q,
                qd,
                load,
                obs.time - machine.entered_s,
                self.ds_start or NO_START,
                self.support_cop,
                self.integral,
                self.sag_integral,
                self.kept(self.double_support, "double", SIDES.index(self.frame), q),
                self.sagittal,
                self.gravity,
                self.dt,
            )
            return u
        elapsed = obs.time - machine.entered_s
        u, self.integral, self.sag_integral, self.record = single_support(
            kin.pose,
            kin.tree,
            SIDES.index(machine.support),
            q,
            qd,
            load,
            elapsed,
            self.swing_start,
            self.integral,
            self.sag_integral,
            self.kept(self.single_support, "single", SIDES.index(machine.support), q),
            self.hips,
            self.swing_ankle,
            self.sagittal,
            self.gravity,
            self.dt,
        )
        p_cop = self.record[1]
        self.support_cop = (
            p_cop
            if elapsed < self.dt
            else first_order(self.support_cop, p_cop, s.double_support.start_cutoff_hz, self.dt)
        )
        return u

    def kept(self, law: Any, phase: WalkPhase, side: int, q: np.ndarray) -> Any:
        """The phase's law (its settings tuple), with tuning its kf kept inside its window at
        the extra mass the load sum gives and the posture: phi the mean ankle roll (double
        support), or the support's ankle roll."""
        if self.windows is None:
            return law
        (kp, kd, kf), rest = law[0], law[1:]
        rolls = q[U_ROLL[LEFT]], q[U_ROLL[RIGHT]]
        posture = (rolls[0] + rolls[1]) / 2 if phase == "double" else rolls[side]
        payload = (self.load_sum or self.weight) / G - self.kin.total_mass
        table = self.windows[(phase, side)]
        return ((kp, kd, kept_kf(kf, table, posture, payload, self.settings.tuning.margin)), *rest)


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
def gravity_term(gravity: Any, model_term: float, p_cop: float, mass: float, filter: int) -> float:
    """The selected gravity term: the model's, the paper's M g P_CoP (its CoP through low-pass
    `filter` of `gravity`), or none (eq. 1)."""
    mode = gravity[0]
    if mode == MODEL_GRAVITY:
        return model_term
    if mode == COP_GRAVITY:
        on, step, steady, state = gravity[1][filter]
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
    law: Any,
    integral: float,
    gravity: Any,
    dt: float,
) -> tuple[float, float, float]:
    """Eq. (24) on the sagittal CoP of the loaded `feet` (each cell in its own sole's frame, x),
    kp/kd on the torso's lean toward +x relative to the soles, -(hip pitch + ankle pitch), in the
    `side` sole's frame. Returns the body torque tau about +y (each ankle joint takes
    -tau / len(feet)), the CoP x and the integral."""
    _, gains, theta_d, p_d = law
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
    integral += (p_x - p_d) * dt
    g = gravity_term(gravity, gravity_model(mass, x_offset), p_x, mass, 1)
    return balance_torque(gains, theta_d - theta, theta_dot, integral, g), p_x, integral


@njit
def hold_square(kp: float, kd: float, q: np.ndarray, qd: np.ndarray, foot: int) -> float:
    """PD holding a sole square to the torso: hip pitch + ankle pitch = 0."""
    a, h = ANKLE_PITCH[foot], HIP_PITCH[foot]
    return kp * (-q[h] - q[a]) - kd * (qd[a] + qd[h])


@njit
def double_support(
    pose: Any,
    tree: Any,
    side: int,
    target: int,
    motor_q: np.ndarray,
    motor_qd: np.ndarray,
    load: np.ndarray,
    elapsed: float,
    start: tuple[float, float, float],
    support_cop: float,
    integral: float,
    sag_integral: float,
    law: Any,
    sagittal_law: Any,
    gravity: Any,
    dt: float,
) -> Any:
    """Double support in the `side` sole's frame, shifting toward the `target` foot, `elapsed`
    [s] into the phase, from the motors' encoders and the load cells: eq. (24) on phi (eqs.
    25-26), P_d(t) a quintic from `start`'s CoP (NaN: take the support sole's low-passed CoP,
    else this one) to the target's centre, kp, kd on a CoM quintic to the same point. Returns the
    torques, the start, the lateral and sagittal integrals and the record (`PROBES` after the
    phase, but p_d_x)."""
    gains, duration, pitch_kp, pitch_kd = law
    q, qd = joint_angles(motor_q), joint_angles(motor_qd)  # the eight hinges'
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
    # The CoM seen from the sole as phi moves (Theta = J phi): [m/rad]
    rate = vector_in(sole, com_rate(pose, tree, side, rolls, j, no_feet))
    dcom = rate[1]
    if math.isnan(start[0]):
        start = (p_cop if math.isnan(support_cop) else support_cop, com_y, dcom * phi_dot)
    p_d, _ = blend(start[0], target_y, duration, elapsed)
    com_d, com_rate_d = quintic_from(start[1], start[2], target_y, duration, elapsed)
    # The model's gravity term, -dV/dphi, V the potential with gravity normal to the sole:
    # V = M G (com - origin).z in the sole's frame.
    g = -tree[TOTAL_MASS] * G * rate[2]
    if gravity[0] != MODEL_GRAVITY:  # the paper's M g P_CoP (from the ankles' midpoint), or none
        ankles_y = (
            point_in(sole, ankle(pose, tree, LEFT))[1] + point_in(sole, ankle(pose, tree, RIGHT))[1]
        ) / 2
        g = gravity_term(gravity, g, p_cop - ankles_y, mass_without(tree, both_feet), 0)
    integral += (p_cop - p_d) * dt
    tau_phi = balance_torque(
        gains, (com_d - com_y) / dcom, phi_dot - com_rate_d / dcom, integral, g
    )
    u = np.zeros(len(MOTORS))
    sway_actuators(sway_torques(j, tau_phi), u)
    u[U_SWING] = 0.0  # the sagittal motor gives zero output in double support
    cop_x = math.nan
    if sagittal_law[0]:
        tau_x, cop_x, sag_integral = sagittal(
            pose, tree, q, qd, load, both_feet, side, sagittal_law, sag_integral, gravity, dt
        )
        for foot in (LEFT, RIGHT):
            u[U_PITCH[foot]] = -tau_x / 2.0  # the body gets minus the joint torque
    else:
        for foot in (LEFT, RIGHT):
            u[U_PITCH[foot]] = hold_square(pitch_kp, pitch_kd, q, qd, foot)
    return u, start, integral, sag_integral, (cop_x, p_cop, p_d, side, tau_phi, g)


@njit
def single_support(
    pose: Any,
    tree: Any,
    support: int,
    motor_q: np.ndarray,
    motor_qd: np.ndarray,
    load: np.ndarray,
    elapsed: float,
    swing_start: float,
    integral: float,
    sag_integral: float,
    law: Any,
    hips: Any,
    swing_ankle: Any,
    sagittal_law: Any,
    gravity: Any,
    dt: float,
) -> Any:
    """Single support on the `support` foot, `elapsed` [s] into the phase, from the motors'
    encoders and the load cells: eq. (24) on its ankle roll with a constant P_d (more inward late
    in the phase), the hip motors on PD trajectories (hip_swing from `swing_start`, its torque
    scaled by the sole's grip, its second-most-loaded cell over `grip_n`, if that is set), the swing
    sole parallel to the support sole. Returns the torques, the lateral and sagittal integrals
    and the record (as `double_support`)."""
    gains, p_d_m, slant_m, slant_start_s, pitch_kp, pitch_kd = law
    q, qd = joint_angles(motor_q), joint_angles(motor_qd)  # the eight hinges'
    (
        swing_rad,
        swing_s,
        swing_kp,
        swing_kd,
        sway_kp,
        sway_kd,
        lift_rad,
        lift_s,
        feedforward,
        grip_n,
    ) = hips
    sw_kp, sw_kd, soften_after_s, soften = swing_ankle
    total_mass = tree[TOTAL_MASS]
    swing = 1 - support
    toward_support = 1.0 if support == LEFT else -1.0  # the support foot's side, in y
    sole = sole_frame(pose, tree, support)
    at = 4 * support
    p_cop = cop_in(sole, load[at : at + 4], cells(pose, tree)[at : at + 4])[1]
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
    p_d = inward * (p_d_m + (slant_m if elapsed > slant_start_s else 0.0))
    integral += (p_cop - p_d) * dt
    # The posture target: statically the CoP sits under the whole CoM (the foot's CoM is
    # under its ankle), so aim the CoM above the ankle at P_d.
    com_y = mass_above * y_offset / total_mass
    theta_error = (p_d - com_y) / (d_offset * mass_above / total_mass)
    g = gravity_term(gravity, gravity_model(mass_above, y_offset), p_cop, mass_above, 0)
    u = np.zeros(len(MOTORS))
    u[U_ROLL[support]] = balance_torque(gains, theta_error, qd[ANKLE_ROLL[support]], integral, g)
    cop_x = math.nan
    if sagittal_law[0]:
        tau_x, cop_x, sag_integral = sagittal(
            pose, tree, q, qd, load, foot, support, sagittal_law, sag_integral, gravity, dt
        )
        u[U_PITCH[support]] = -tau_x  # the body gets minus the joint torque
    else:
        u[U_PITCH[support]] = hold_square(pitch_kp, pitch_kd, q, qd, support)
    # Hip swing: a quintic to +-swing_rad, PD without gravity compensation.
    h_d, h_rate = blend(swing_start, toward_support * swing_rad, swing_s, elapsed)
    h = HIP_PITCH[LEFT]
    u[U_SWING] = swing_kp * (h_d - q[h]) - swing_kd * (qd[h] - h_rate)
    if grip_n > 0.0:  # the sole's grip: its second-most-loaded cell
        sole_loads = np.sort(load[at : at + 4])
        u[U_SWING] *= min(1.0, sole_loads[2] / grip_n)
    # Hip sway: the torso's roll relative to the support sole, with a lift bump.
    hip_roll = 0.5 * (q[HIP_ROLL[LEFT]] + q[HIP_ROLL[RIGHT]])
    hip_roll_rate = 0.5 * (qd[HIP_ROLL[LEFT]] + qd[HIP_ROLL[RIGHT]])
    torso_roll = -(q[ANKLE_ROLL[support]] + hip_roll)
    torso_roll_rate = -(qd[ANKLE_ROLL[support]] + hip_roll_rate)
    lift = -toward_support * lift_bump(lift_rad, lift_s, elapsed)
    ff = 0.0
    if feedforward:
        # dV/d(hip rolls), V the potential with gravity normal to the support sole
        both = np.array([HIP_ROLL[LEFT], HIP_ROLL[RIGHT]])
        ff = (
            total_mass
            * G
            * vector_in(
                sole, com_rate(pose, tree, support, both, np.ones(2), np.empty(0, np.int64))
            )[2]
        )
    u[U_SWAY] = sway_kp * (torso_roll - lift) + sway_kd * torso_roll_rate + ff
    # Swing ankle: the swing sole parallel to the support sole.
    k = sw_kp * (soften if elapsed > soften_after_s else 1.0)
    a_sup, a_sw = ANKLE_ROLL[support], ANKLE_ROLL[swing]
    u[U_ROLL[swing]] = k * (q[a_sup] - q[a_sw]) - sw_kd * (qd[a_sw] - qd[a_sup])
    pitch_target = q[HIP_PITCH[support]] + q[ANKLE_PITCH[support]] - q[HIP_PITCH[swing]]
    pitch_rate = (
        qd[ANKLE_PITCH[swing]]
        + qd[HIP_PITCH[swing]]
        - qd[HIP_PITCH[support]]
        - qd[ANKLE_PITCH[support]]
    )
    u[U_PITCH[swing]] = k * (pitch_target - q[ANKLE_PITCH[swing]]) - sw_kd * pitch_rate
    return u, integral, sag_integral, (cop_x, p_cop, p_d, support, u[U_ROLL[support]], g)
