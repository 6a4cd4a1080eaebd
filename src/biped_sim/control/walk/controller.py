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

Each phase's law is one compiled function (`control.walk.phases`) on the pose MuJoCo's
kinematics leaves and the settings as tuples of floats; the class keeps the gait's state and the
phase machine, as Python, and hands each step to the phase's function.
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
    Kinematics,
)
from biped_sim.control.walk.gait import Phase, PhaseMachine
from biped_sim.control.walk.keeping import kept_kf, window_table
from biped_sim.control.walk.params import (
    Record,
    laws_of,
    plain,
)
from biped_sim.control.walk.phases import U_ROLL, U_SWING, double_support, single_support, switching
from biped_sim.control.walk.settings import WalkController
from biped_sim.control.walk.stability import PHASES, WalkPhase
from biped_sim.sim.controller import Robot
from biped_sim.sim.model import MOTORS, G
from biped_sim.sim.sensing import Observation, first_order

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
        sg = s.sagittal
        self.kin = Kinematics(robot.model)
        self.weight = self.kin.total_mass * G
        self.machine = PhaseMachine(s, self.weight)
        self.dt = 1.0 / s.rate_hz
        self.laws = laws_of(s)
        self.plain_laws = plain(self.laws)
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
        self.record = Record(math.nan, math.nan, math.nan, 1, 0.0, 0.0)
        self.p_d_x = sg.p_d_m if sg.mode == "cop" else math.nan

    probes = PROBES

    def probe(self) -> tuple[float, ...]:
        """What the controller believes, for recording (`PROBES`): the phase, the CoP (x, y),
        P_d [m] and its sole, the sagittal P_d (NaN with the soles held square) [m], the balance
        torque and its gravity term [N m]."""
        return (self.machine.phase, *self.record[:4], self.p_d_x, *self.record[4:])

    def step(self, obs: Observation) -> np.ndarray:
        kin, s, machine = self.kin, self.settings, self.machine
        q, load = obs.q, obs.load  # the motors'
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
            side, target = SIDES.index(self.frame), SIDES.index(machine.target)
            elapsed = obs.time - machine.entered_s
            return self.double(obs, side, target, elapsed, self.ds_start or NO_START)
        elapsed = obs.time - machine.entered_s
        u = self.single(obs, SIDES.index(machine.support), elapsed)
        p_cop = self.record.p_cop
        self.support_cop = (
            p_cop
            if elapsed < self.dt
            else first_order(self.support_cop, p_cop, s.double_support.start_cutoff_hz, self.dt)
        )
        return u

    def double(
        self, obs: Observation, side: int, target: int, elapsed: float, start: Any
    ) -> np.ndarray:
        """Double support's law (`phases.double_support`) in the `side` sole's frame toward
        `target`, `elapsed` [s] into the phase, from `start` (`NO_START`: the phase's own)."""
        u, self.ds_start, self.integral, self.sag_integral, self.record = double_support(
            (self.kin.pose, self.kin.tree, obs.q, obs.qd, obs.load),
            side,
            target,
            elapsed,
            start,
            self.support_cop,
            self.integral,
            self.sag_integral,
            self.kept("double", side, obs.q),
        )
        return u

    def single(self, obs: Observation, support: int, elapsed: float) -> np.ndarray:
        """Single support's law (`phases.single_support`) on the `support` foot, `elapsed` [s]
        into the phase."""
        u, self.integral, self.sag_integral, self.record = single_support(
            (self.kin.pose, self.kin.tree, obs.q, obs.qd, obs.load),
            support,
            elapsed,
            self.swing_start,
            self.integral,
            self.sag_integral,
            self.kept("single", support, obs.q),
        )
        return u

    def kept(self, phase: WalkPhase, side: int, q: np.ndarray) -> tuple[Any, ...]:
        """The laws (`phases.plain`), with tuning the phase's kf kept inside its window at the
        extra mass the load sum gives and the posture: phi the mean ankle roll (double support),
        or the support's ankle roll."""
        if self.windows is None:
            return self.plain_laws
        double = phase == "double"
        kp, kd, kf = (self.laws.double if double else self.laws.single).gains
        rolls = q[U_ROLL[LEFT]], q[U_ROLL[RIGHT]]
        posture = (rolls[0] + rolls[1]) / 2 if double else rolls[side]
        payload = (self.load_sum or self.weight) / G - self.kin.total_mass
        table = self.windows[(phase, side)]
        gains = (kp, kd, kept_kf(kf, table, posture, payload, self.settings.tuning.margin))
        if double:
            return plain(self.laws._replace(double=self.laws.double._replace(gains=gains)))
        return plain(self.laws._replace(single=self.laws.single._replace(gains=gains)))
