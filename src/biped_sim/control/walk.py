"""The walking controller: the paper's phase-switching gait ("Actual control", "Switching").

It reads an `Observation` only (six motor encoders, eight load cells, time) and knows the robot's
own geometry and masses (`Kinematics`); every lateral quantity is in a sole's frame, so nothing
depends on the floor's slope, which the robot never learns.

- Double support: eq. (24) on the sway coordinate phi (eqs. 25-26), P_d(t) a quintic from the CoP
  at the phase's start to the centre of the new support foot; the kp, kd terms follow a CoM
  quintic to the same point; the sagittal hip motor gives zero output.
- Single support: eq. (24) on the support ankle roll with a constant P_d (more inward late in the
  phase: the slant that promotes landing); the hip motors follow PD trajectories.
- Ankle pitches (`sagittal.mode`): held square to the torso, or eq. (24) on the sagittal CoP in
  both phases, so the posture finds the slope.

Lateral axes (derived for this model): a leg's lean toward +y on its flat sole is its ankle roll,
and the ankle-roll torque is the paper's tau in that sense; a still sole gives P_y = -tau / W, so
eq. (24)'s kf is negative.
"""

from __future__ import annotations

import math

import numpy as np

from biped_sim.control.gait import OTHER, Phase, PhaseMachine
from biped_sim.control.kinematics import HINGES, Kinematics, SoleFrame, Vec, joint_angles
from biped_sim.control.laws import balance_torque, gravity_cop
from biped_sim.control.references import blend, quintic_from
from biped_sim.control.sway import ROLLS, dot4, sway_actuators, sway_direction, sway_torques
from biped_sim.settings import WalkController
from biped_sim.sim.controller import Robot
from biped_sim.sim.model import MOTORS, G
from biped_sim.sim.sensing import LowPass, Observation, cop, first_order

# Indices into the eight hinge angles (see kinematics.joint_angles).
HIP_ROLL = {"left": 0, "right": 4}
HIP_PITCH = {"left": 1, "right": 5}
ANKLE_PITCH = {"left": 2, "right": 6}
ANKLE_ROLL = {"left": 3, "right": 7}
ROLL_IDX = [HINGES.index(name) for name in ROLLS]
# Indices into the six motors.
U_ROLL = {side: MOTORS.index(f"{side}_ankle_roll") for side in ("left", "right")}
U_PITCH = {side: MOTORS.index(f"{side}_ankle_pitch") for side in ("left", "right")}
U_SWING, U_SWAY = MOTORS.index("hip_swing"), MOTORS.index("hip_sway")
CELL_SLICE = {"left": slice(0, 4), "right": slice(4, 8), "all": slice(0, 8)}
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
SOLE_INDEX = {"left": 0, "right": 1}


class WalkBalance:
    """`step(obs) -> ctrl` for the six motors; `probe()` its internal state for recording."""

    def __init__(self, settings: WalkController) -> None:
        self.settings = settings

    def reset(self, robot: Robot) -> None:
        """A fresh gait, in double support shifting toward the left foot, for `robot`."""
        settings = self.settings
        self.kin = Kinematics(robot.model)
        self.weight = self.kin.total_mass * G
        self.machine = PhaseMachine(settings, self.weight)
        self.dt = 1.0 / settings.rate_hz
        self.cop_filter = LowPass(settings.gravity_cop_cutoff_hz, settings.rate_hz, 1)
        self.cop_x_filter = LowPass(settings.gravity_cop_cutoff_hz, settings.rate_hz, 1)
        self.sag_integral = 0.0  # of P_CoP,x - P_d,x, eq. (24) on the ankle pitches
        # (reset at phase changes only with sagittal.reset_integral)
        self.integral = 0.0  # of P_CoP - P_d, eq. (24); reset at every phase change
        self.frame = "right"  # double support's frame: the sole the CoP leaves
        self.switch_cop: float | None = None  # low-passed lateral CoP for the switching rule
        self.support_cop: float | None = None  # low-passed CoP of the support sole
        self.ds_start: tuple[float, float, float] | None = None  # P_d's start, CoM and its rate
        self.swing_start = 0.0  # [rad] hip_swing at the start of single support
        self._cops: dict[str, tuple[float, ...]] = {}  # this step's CoPs, torso frame
        self.record = (
            math.nan,
            math.nan,
            math.nan,
            1,
            0.0,
            0.0,
        )  # PROBES after the phase, but p_d_x
        sg = settings.sagittal
        self.p_d_x = sg.p_d_m if sg.mode == "cop" else math.nan

    probes = PROBES

    def probe(self) -> tuple[float, ...]:
        """What the controller believes, for recording (`PROBES`): the phase, the CoP (x, y),
        P_d [m] and its sole, the sagittal P_d (NaN with the soles held square) [m], the balance
        torque and its gravity term [N m]."""
        return (self.machine.phase, *self.record[:4], self.p_d_x, *self.record[4:])

    def _cop(self, frame: SoleFrame, load: list[float], cells: str = "all") -> Vec:
        """The CoP of the cells of `cells` ("all", or a foot) in `frame` (eq. 23 on each axis);
        zeros when they are unloaded. Each is computed once a step, in the torso frame."""
        p = self._cops.get(cells)
        if p is None:
            forces = load[CELL_SLICE[cells]]
            loaded = sum(forces) > 0.0
            p = self._cops[cells] = (
                cop(forces, self.kin.cells()[CELL_SLICE[cells]]) if loaded else ()
            )
        return frame.point(p) if p else (0.0, 0.0, 0.0)

    def step(self, obs: Observation) -> np.ndarray:
        kin, s, machine = self.kin, self.settings, self.machine
        q, qd = joint_angles(obs.q.tolist()), joint_angles(obs.qd.tolist())
        load = obs.load.tolist()
        kin.set_joints(q)
        self._cops = {}
        before = machine.phase
        target_y = 0.0
        if before is Phase.DOUBLE_SUPPORT:  # the switching CoP counts in double support only
            frame = kin.sole(self.frame)
            target_y = frame.point(kin.sole(machine.target).origin)[1]
            self.switch_cop = first_order(
                self.switch_cop,
                self._cop(frame, load)[1],
                s.double_support.switch_cutoff_hz,
                self.dt,
            )
        left, right = sum(load[:4]), sum(load[4:])
        cop_y = self.switch_cop or 0.0  # read in double support only
        if machine.update(obs.time, left, right, cop_y, target_y):
            self.integral = 0.0
            if s.sagittal.reset_integral:
                self.sag_integral = 0.0
            if machine.phase is Phase.DOUBLE_SUPPORT:
                self.frame = "left" if before is Phase.LEFT_SUPPORT else "right"
                self.switch_cop, self.ds_start = None, None
            else:
                self.swing_start = q[HIP_PITCH["left"]]
        phase = machine.phase
        if phase is Phase.FALLEN:
            return np.zeros(len(MOTORS))
        if phase is Phase.DOUBLE_SUPPORT:
            if machine.phase is not before:  # a new frame and target
                target_y = kin.sole(self.frame).point(kin.sole(machine.target).origin)[1]
            return self._double_support(obs.time, q, qd, load, target_y)
        return self._single_support(obs.time, q, qd, load, machine.support)

    def _gravity(
        self, model_term: float, p_cop: float, mass: float, lowpass: LowPass | None = None
    ) -> float:
        """The selected gravity term: the model's, the paper's M g P_CoP, or none (eq. 1)."""
        s = self.settings
        if s.gravity == "model":
            return model_term
        if s.gravity == "cop":
            lowpass = self.cop_filter if lowpass is None else lowpass
            return gravity_cop(mass, float(lowpass(np.array([p_cop]))[0]))
        return 0.0

    def _sagittal(
        self,
        q: list[float],
        qd: list[float],
        load: list[float],
        feet: tuple[str, ...],
        frame: str,
    ) -> tuple[float, float]:
        """Eq. (24) on the sagittal CoP of the loaded feet (each cell in its own sole's frame, x),
        kp/kd on the torso's lean toward +x relative to the soles, -(hip pitch + ankle pitch).
        Returns (the body torque tau about +y, CoP x); each ankle joint takes -tau / len(feet)."""
        kin, sg = self.kin, self.settings.sagittal
        cells = kin.cells()
        forces = [f for foot in feet for f in load[CELL_SLICE[foot]]]
        points = [kin.sole(foot).point(p)[:1] for foot in feet for p in cells[CELL_SLICE[foot]]]
        p_x = cop(forces, points)[0]
        theta = -sum(q[HIP_PITCH[f]] + q[ANKLE_PITCH[f]] for f in feet) / len(feet)
        theta_dot = -sum(qd[HIP_PITCH[f]] + qd[ANKLE_PITCH[f]] for f in feet) / len(feet)
        sole = kin.sole(frame)
        ankle_x = sum(sole.point(kin.ankle(f))[0] for f in feet) / len(feet)
        mass = kin.mass_without(*feet)
        x_offset = sole.point(kin.com(without=feet))[0] - ankle_x
        self.sag_integral += (p_x - sg.p_d_m) * self.dt
        gravity = self._gravity(mass * G * x_offset, p_x, mass, self.cop_x_filter)
        tau = balance_torque(
            sg.balance, sg.balance.theta_d - theta, theta_dot, self.sag_integral, gravity
        )
        return tau, p_x

    def _double_support(
        self, t: float, q: list[float], qd: list[float], load: list[float], target_y: float
    ) -> np.ndarray:
        """`target_y`: the new support foot's centre in the frame sole."""
        s, kin, side = self.settings, self.kin, self.frame
        ds = s.double_support
        sole = kin.sole(side)
        p_cop = self._cop(sole, load)[1]
        com = sole.point(kin.com())[1]
        j = sway_direction(kin)
        phi_dot = dot4(j, [qd[i] for i in ROLL_IDX]) / dot4(j, j)
        # The CoM seen from the sole as phi moves (Theta = J phi): [m/rad]
        rate = sole.vector(kin.com_rate(side, dict(zip(ROLLS, j, strict=True))))
        dcom = rate[1]
        if self.ds_start is None:
            if sum(load) < 0.5 * self.weight:  # no valid CoP yet: the run's first instant
                return np.zeros(len(MOTORS))
            start = p_cop if self.support_cop is None else self.support_cop
            self.machine.entered_s = t
            self.ds_start = (start, com, dcom * phi_dot)
        elapsed = t - self.machine.entered_s
        p_d, _ = blend(self.ds_start[0], target_y, ds.duration_s, elapsed)
        com_d, com_rate_d = quintic_from(
            self.ds_start[1], self.ds_start[2], target_y, ds.duration_s, elapsed
        )
        # The model's gravity term, -dV/dphi, V the potential with gravity normal to the sole:
        # V = M G (com - origin).z in the sole's frame.
        gravity = -kin.total_mass * G * rate[2]
        if s.gravity != "model":  # the paper's M g P_CoP (from the ankles' midpoint), or none
            ankles_y = (sole.point(kin.ankle("left"))[1] + sole.point(kin.ankle("right"))[1]) / 2
            gravity = self._gravity(gravity, p_cop - ankles_y, kin.mass_without("left", "right"))
        self.integral += (p_cop - p_d) * self.dt
        tau_phi = balance_torque(
            ds.balance, (com_d - com) / dcom, phi_dot - com_rate_d / dcom, self.integral, gravity
        )
        u = [0.0] * len(MOTORS)
        for motor, torque in sway_actuators(sway_torques(j, tau_phi)).items():
            u[motor] = torque
        u[U_SWING] = 0.0  # the sagittal motor gives zero output in double support
        cop_x = math.nan
        if s.sagittal.mode == "cop":
            tau_x, cop_x = self._sagittal(q, qd, load, ("left", "right"), side)
            for foot in ("left", "right"):
                u[U_PITCH[foot]] = -tau_x / 2.0  # the body gets minus the joint torque
        else:
            for foot in ("left", "right"):
                u[U_PITCH[foot]] = self._square(ds.pitch_kp, ds.pitch_kd, q, qd, foot)
        self.record = (cop_x, p_cop, p_d, SOLE_INDEX[side], tau_phi, gravity)
        return np.array(u)

    @staticmethod
    def _square(kp: float, kd: float, q: list[float], qd: list[float], foot: str) -> float:
        """PD holding a sole square to the torso: hip pitch + ankle pitch = 0."""
        a, h = ANKLE_PITCH[foot], HIP_PITCH[foot]
        return kp * (-q[h] - q[a]) - kd * (qd[a] + qd[h])

    def _single_support(
        self, t: float, q: list[float], qd: list[float], load: list[float], support: str
    ) -> np.ndarray:
        s, kin = self.settings, self.kin
        ss, hips, sw = s.single_support, s.hips, s.swing_ankle
        swing = OTHER[support]
        toward_support = 1.0 if support == "left" else -1.0  # the support foot's side, in y
        elapsed = t - self.machine.entered_s
        sole = kin.sole(support)
        p_cop = self._cop(sole, load, support)[1]
        mass_above = kin.mass_without(support)
        # [m] the CoM above the support ankle, laterally from it, in the support sole's frame,
        # and its rate with the support ankle roll [m/rad] (the ankle, on the support foot, does
        # not move seen from its sole).
        y_offset = sole.point(kin.com(without=(support,)))[1] - sole.point(kin.ankle(support))[1]
        roll = {HINGES[ANKLE_ROLL[support]]: 1.0}
        d_offset = sole.vector(kin.com_rate(support, roll, without=(support,)))[1]
        inward = -toward_support
        p_d = inward * (ss.p_d_m + (ss.slant_m if elapsed > ss.slant_start_s else 0.0))
        self.integral += (p_cop - p_d) * self.dt
        # The posture target: statically the CoP sits under the whole CoM (the foot's CoM is
        # under its ankle), so aim the CoM above the ankle at P_d.
        com_y = mass_above * y_offset / kin.total_mass
        theta_error = (p_d - com_y) / (d_offset * mass_above / kin.total_mass)
        self.support_cop = (
            p_cop
            if elapsed < self.dt
            else first_order(self.support_cop, p_cop, s.double_support.start_cutoff_hz, self.dt)
        )
        gravity = mass_above * G * y_offset  # the model's
        if s.gravity != "model":
            gravity = self._gravity(gravity, p_cop, mass_above)
        u = [0.0] * len(MOTORS)
        u[U_ROLL[support]] = balance_torque(
            ss.balance, theta_error, qd[ANKLE_ROLL[support]], self.integral, gravity
        )
        cop_x = math.nan
        if s.sagittal.mode == "cop":
            tau_x, cop_x = self._sagittal(q, qd, load, (support,), support)
            u[U_PITCH[support]] = -tau_x  # the body gets minus the joint torque
        else:
            u[U_PITCH[support]] = self._square(ss.pitch_kp, ss.pitch_kd, q, qd, support)
        # Hip swing: a quintic to +-swing_rad, PD without gravity compensation.
        h_d, h_rate = blend(
            self.swing_start, toward_support * hips.swing_rad, hips.swing_s, elapsed
        )
        h = HIP_PITCH["left"]
        u[U_SWING] = hips.swing_kp * (h_d - q[h]) - hips.swing_kd * (qd[h] - h_rate)
        # Hip sway: the torso's roll relative to the support sole, with a lift bump.
        hip_roll = 0.5 * (q[HIP_ROLL["left"]] + q[HIP_ROLL["right"]])
        hip_roll_rate = 0.5 * (qd[HIP_ROLL["left"]] + qd[HIP_ROLL["right"]])
        torso_roll = -(q[ANKLE_ROLL[support]] + hip_roll)
        torso_roll_rate = -(qd[ANKLE_ROLL[support]] + hip_roll_rate)
        lift = (
            -toward_support
            * hips.lift_rad
            * math.sin(math.pi * min(elapsed / hips.lift_s, 1.0)) ** 2
        )
        feedforward = 0.0
        if hips.sway_feedforward:
            # dV/d(hip rolls), V the potential with gravity normal to the support sole
            both = {HINGES[HIP_ROLL["left"]]: 1.0, HINGES[HIP_ROLL["right"]]: 1.0}
            feedforward = kin.total_mass * G * sole.vector(kin.com_rate(support, both))[2]
        u[U_SWAY] = (
            hips.sway_kp * (torso_roll - lift) + hips.sway_kd * torso_roll_rate + feedforward
        )
        # Swing ankle: the swing sole parallel to the support sole.
        k = sw.kp * (sw.soften if elapsed > sw.soften_after_s else 1.0)
        a_sup, a_sw = ANKLE_ROLL[support], ANKLE_ROLL[swing]
        u[U_ROLL[swing]] = k * (q[a_sup] - q[a_sw]) - sw.kd * (qd[a_sw] - qd[a_sup])
        pitch_target = q[HIP_PITCH[support]] + q[ANKLE_PITCH[support]] - q[HIP_PITCH[swing]]
        pitch_rate = (
            qd[ANKLE_PITCH[swing]]
            + qd[HIP_PITCH[swing]]
            - qd[HIP_PITCH[support]]
            - qd[ANKLE_PITCH[support]]
        )
        u[U_PITCH[swing]] = k * (pitch_target - q[ANKLE_PITCH[swing]]) - sw.kd * pitch_rate
        self.record = (cop_x, p_cop, p_d, SOLE_INDEX[support], u[U_ROLL[support]], gravity)
        return np.array(u)
