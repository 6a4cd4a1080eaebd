"""The walking controller: the paper's phase-switching gait ("Actual control", "Switching").

It reads an `Observation` only (six motor encoders, eight load cells, time) and knows the robot's
own geometry and masses (`Kinematics`); every lateral quantity is in a sole's frame, so nothing
depends on the floor's slope, which the robot never learns.

- Double support: eq. (24) on the sway coordinate phi (eqs. 25-26), P_d(t) a quintic from the CoP
  at the phase's start to the centre of the new support foot; the kp, kd terms follow a CoM
  quintic to the same point (or `double_support.theta_d`'s other reference); the sagittal hip
  motor gives zero output.
- Single support: eq. (24) on the support ankle roll with a constant P_d (more inward late in the
  phase: the slant that promotes landing), or eq. (2) (`single_support.feedback`); the hip motors follow PD trajectories (the swing's,
  with `hips.swing_grip_n`, held back while the support sole bears on one cell).
- Ankle pitches (`sagittal.mode`): held square to the torso, or eq. (24) on the sagittal CoP in
  both phases, so the posture finds the slope.

Lateral axes (derived for this model): a leg's lean toward +y on its flat sole is its ankle roll,
and the ankle-roll torque is the paper's tau in that sense; a still sole gives P_y = -tau / W, so
eq. (24)'s kf is negative, and eq. (8)'s F_H - F_T = tau / l is the load of the sole's cells
toward -y less those toward +y, so eq. (2)'s kf is positive.

Each phase's law is one compiled function (`control.walk.phases`) on the pose MuJoCo's
kinematics leaves and the settings as tuples of floats; the gait's state, the phase machine
(`gait`) and the glue between them are compiled too (`step`, on a `WalkState`), so that a run's
control period never returns to Python (`sim.periods`). `WalkBalance` names the state.
"""

from __future__ import annotations

import math
from dataclasses import astuple
from typing import Any, NamedTuple

import numpy as np

from biped_sim.control.kinematics import Kinematics, Native, forward
from biped_sim.control.walk import gait
from biped_sim.control.walk.gait import DOUBLE, FALLEN, LEFT_SUPPORT, Machine, PhaseMachine
from biped_sim.control.walk.joints import U_ROLL, U_SWING
from biped_sim.control.walk.keeping import kept_kf, window_table
from biped_sim.control.walk.operating_point import PHASES, WalkPhase
from biped_sim.control.walk.params import Record, laws_of, plain
from biped_sim.control.walk.phases import double_support, single_support, switching
from biped_sim.control.walk.settings import WalkController
from biped_sim.control.walk.slope import lean_of, swung
from biped_sim.jit import njit
from biped_sim.robots.biped import LEFT, MOTORS, RIGHT
from biped_sim.sim.controller import Probe, Robot
from biped_sim.sim.model import G
from biped_sim.sim.periods import compiled_step
from biped_sim.sim.sensing import Observation, first_order

PROBES = (
    Probe("phase", 0, int, "the controller's phase (gait.Phase: 0 double, 1 left, 2 right)"),
    Probe("cop", 2, float, "[m] its CoP from its cells: x (NaN held square), y by p_d_sole"),
    Probe("p_d", 0, float, "[m] the lateral CoP reference P_d, in the frame of sole p_d_sole"),
    Probe("p_d_sole", 0, int, "the sole P_d is given in: 0 left, 1 right"),
    Probe("p_d_x", 0, float, "[m] the sagittal reference P_d,x (NaN with the soles held square)"),
    Probe("tau_balance", 0, float, "[N m] the balance torque of the phase's CoP law"),
    Probe("gravity_term", 0, float, "[N m] its gravity-compensation term"),
)
"""What `probe` returns, in order. The judge compares the true CoP with `p_d` in the frame of
sole `p_d_sole` (`metrics.walk_metrics`)."""
NO_START = (math.nan, math.nan, math.nan)
# The gait's state, `WalkState.f` and `.i`, by these indices (NaN: no sample yet):
(
    INTEGRAL,  # of P_CoP - P_d, eq. (24); reset at every phase change
    SAG_INTEGRAL,  # of P_CoP,x - P_d,x, eq. (24) on the ankle pitches (reset at phase changes
    # only with sagittal.reset_integral)
    SWITCH_COP,  # [m] low-passed lateral CoP for the switching rule
    SUPPORT_COP,  # [m] low-passed CoP of the support sole (NaN before one)
    SWING_START,  # [rad] hip_swing at the start of single support
    LOAD_SUM,  # [N] low-passed, for the tuning
    P_D_X,  # [m] the sagittal P_d (NaN with the soles held square)
) = range(7)
START = slice(7, 10)  # P_d's start, the posture reference's and its rate (`double_support`'s)
RECORD = slice(10, 16)  # the last law's `Record`
LEAN = 16  # [rad] the torso's lean toward +x on the support soles, low-passed (`slope`)
SIZE = 17
FRAME, STARTED = range(2)  # double support's frame (the sole the CoP leaves); START is taken


class Gait(NamedTuple):
    """The glue's settings: the period [s], the weight [N] and mass [kg] of the robot, the
    switching and start CoPs' cut-offs [Hz], the gain keeping's, the sagittal reset, and the
    swing's time by the lean (`hips.swing_slope_s_per_rad`, its cut-off)."""

    dt: float
    weight: float
    total_mass: float
    switch_cutoff_hz: float
    start_cutoff_hz: float
    tuning: bool
    tuning_cutoff_hz: float
    margin: float
    reset_integral: bool
    swing_slope_s_per_rad: float
    slope_cutoff_hz: float


class WalkState(NamedTuple):
    """The walk as compiled code takes it: the kinematics (`Native`, `pose`, `tree`), the laws
    (`plain`), each phase's kf windows by side (`keeping`; double left, right, single left,
    right), the glue's settings, the phase machine, and the gait's state arrays."""

    kinematics: Native
    pose: tuple[Any, ...]
    tree: tuple[Any, ...]
    laws: tuple[Any, ...]
    windows: tuple[Any, ...]
    gait: Gait
    machine: Machine
    f: np.ndarray  # (16,) float, by the indices above
    i: np.ndarray  # (2,) int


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
        f = np.full(SIZE, math.nan)
        f[[INTEGRAL, SAG_INTEGRAL, SWING_START]] = 0.0
        f[P_D_X] = sg.p_d_m if sg.mode == "cop" else math.nan
        f[RECORD] = Record(math.nan, math.nan, math.nan, 1, 0.0, 0.0)
        self.state = WalkState(
            self.kin.native,
            self.kin.pose,
            self.kin.tree,
            plain(self.laws),
            windows(robot, s),
            Gait(
                self.dt,
                self.weight,
                self.kin.total_mass,
                s.double_support.switch_cutoff_hz,
                s.double_support.start_cutoff_hz,
                s.tuning.enabled,
                s.tuning.cutoff_hz,
                s.tuning.margin,
                sg.reset_integral,
                s.hips.swing_slope_s_per_rad,
                s.hips.slope_cutoff_hz,
            ),
            self.machine.state,
            f,
            np.array([RIGHT, 0], dtype=np.int64),
        )
        self.row = np.zeros(len(PROBES) + 1)  # the probes' last row (`cop` is two wide)

    probes = PROBES

    def probe(self) -> tuple[float, ...]:
        """What the controller believes, for recording (`PROBES`): the phase, the CoP (x, y),
        P_d [m] and its sole, the sagittal P_d (NaN with the soles held square) [m], the balance
        torque and its gravity term [N m]."""
        return tuple(self.row.tolist())

    def compiled_state(self) -> WalkState | None:
        """The state the compiled `step` takes: `sim.periods` runs whole periods on it. None
        for a subclass that changes `step` or `kept` (it runs the Python loop)."""
        own = type(self).step is WalkBalance.step and type(self).kept is WalkBalance.kept
        return self.state if own else None

    def step(self, obs: Observation) -> np.ndarray:
        u = np.empty(len(MOTORS))
        step(self.state, obs.time, obs.q, obs.qd, obs.load, u, self.row)
        return u

    @property
    def integral(self) -> float:
        return float(self.state.f[INTEGRAL])

    @property
    def sag_integral(self) -> float:
        return float(self.state.f[SAG_INTEGRAL])

    def double(
        self, obs: Observation, side: int, target: int, elapsed: float, start: Any
    ) -> np.ndarray:
        """Double support's law (`phases.double_support`) in the `side` sole's frame toward
        `target`, `elapsed` [s] into the phase, from `start` (`NO_START`: the phase's own)."""
        laws = self.kept("double", side, obs.q)
        return double(self.state, obs.q, obs.qd, obs.load, side, target, elapsed, start, laws)

    def single(self, obs: Observation, support: int, elapsed: float) -> np.ndarray:
        """Single support's law (`phases.single_support`) on the `support` foot, `elapsed` [s]
        into the phase."""
        laws = self.kept("single", support, obs.q)
        return single(self.state, obs.q, obs.qd, obs.load, support, elapsed, laws)

    def kept(self, phase: WalkPhase, side: int, q: np.ndarray) -> tuple[Any, ...]:
        """The laws (`phases.plain`), with tuning the phase's kf kept inside its window
        (`kept`)."""
        return kept(self.state, phase == "double", side, q)


def windows(robot: Robot, s: WalkController) -> tuple[Any, ...]:
    """Each phase's kf window by side (`keeping.window_table`) with tuning; without, an empty
    table in each place (never read)."""
    if not s.tuning.enabled:
        empty = (np.zeros(2), np.zeros(2), np.zeros((2, 2)), np.zeros((2, 2)))
        return (empty,) * (len(PHASES) * 2)
    return tuple(
        astuple(window_table(robot.model, s, phase, side))
        for phase in PHASES
        for side in (LEFT, RIGHT)
    )


@compiled_step(WalkState)
@njit
def step(
    c: WalkState,
    time: float,
    q: np.ndarray,
    qd: np.ndarray,
    load: np.ndarray,
    u: np.ndarray,
    probe: np.ndarray,
) -> None:
    """One control period of the walk from an observation: the pose from the encoders, the
    switching CoP, the phase machine, then the phase's law; the torques into `u` and the
    probes' row (`PROBES`) into `probe`."""
    f, i, m, g = c.f, c.i, c.machine, c.gait
    forward(c.kinematics, q)
    switch(c, time, q, load)
    phase = m.i[gait.PHASE]
    if g.swing_slope_s_per_rad != 0.0 and phase != FALLEN:  # the swing's time by the slope
        lean = lean_of(q, phase == DOUBLE, gait.support(m))
        f[LEAN] = first_order(f[LEAN], lean, g.slope_cutoff_hz, g.dt)
    out = np.zeros(len(MOTORS))  # fallen, or no valid CoP yet
    if phase == DOUBLE:
        total = 0.0
        for k in range(len(load)):
            total += load[k]
        if i[STARTED] or not total < 0.5 * g.weight:
            if not i[STARTED]:
                m.f[gait.ENTERED_S] = time
            side, target = i[FRAME], m.i[gait.TARGET]
            elapsed = time - m.f[gait.ENTERED_S]
            start = (f[7], f[8], f[9]) if i[STARTED] else NO_START
            laws = kept(c, True, side, q)
            out = double(c, q, qd, load, side, target, elapsed, start, laws)
    elif phase != FALLEN:
        elapsed = time - m.f[gait.ENTERED_S]
        foot = gait.support(m)
        out = single(c, q, qd, load, foot, elapsed, kept(c, False, foot, q))
        p_cop = f[RECORD.start + 1]
        f[SUPPORT_COP] = (
            p_cop if elapsed < g.dt else first_order(f[SUPPORT_COP], p_cop, g.start_cutoff_hz, g.dt)
        )
    for k in range(len(out)):
        u[k] = out[k]
    r = RECORD.start  # the probes: the record around p_d_x
    probe[0] = m.i[gait.PHASE]
    probe[1], probe[2], probe[3], probe[4] = f[r], f[r + 1], f[r + 2], f[r + 3]
    probe[5], probe[6], probe[7] = f[P_D_X], f[r + 4], f[r + 5]


@njit
def switch(c: WalkState, time: float, q: np.ndarray, load: np.ndarray) -> None:
    """The switching CoP (double support), the load sum (tuning) and the phase machine's
    transition, and what a new phase resets."""
    f, i, m, g = c.f, c.i, c.machine, c.gait
    before = m.i[gait.PHASE]
    target_y = 0.0
    if before == DOUBLE:  # the switching CoP counts in double support only
        target_y, cop_y = switching(c.pose, c.tree, i[FRAME], m.i[gait.TARGET], load)
        f[SWITCH_COP] = first_order(f[SWITCH_COP], cop_y, g.switch_cutoff_hz, g.dt)
    left = right = 0.0
    for k in range(4):
        left += load[k]
        right += load[4 + k]
    if g.tuning:
        f[LOAD_SUM] = first_order(f[LOAD_SUM], left + right, g.tuning_cutoff_hz, g.dt)
    cop_y = 0.0 if math.isnan(f[SWITCH_COP]) else f[SWITCH_COP]  # read in double support only
    if gait.update(m, time, left, right, cop_y, target_y):
        f[INTEGRAL] = 0.0
        if g.reset_integral:
            f[SAG_INTEGRAL] = 0.0
        if m.i[gait.PHASE] == DOUBLE:
            i[FRAME] = LEFT if before == LEFT_SUPPORT else RIGHT
            f[SWITCH_COP], i[STARTED] = math.nan, 0
        else:
            f[SWING_START] = q[U_SWING]


@njit
def double(
    c: WalkState,
    q: np.ndarray,
    qd: np.ndarray,
    load: np.ndarray,
    side: int,
    target: int,
    elapsed: float,
    start: tuple[float, float, float],
    laws: Any,
) -> np.ndarray:
    """Double support's law (`phases.double_support`) on `laws` (`kept`), its state kept."""
    f = c.f
    u, start, f[INTEGRAL], f[SAG_INTEGRAL], record = double_support(
        (c.pose, c.tree, q, qd, load),
        side,
        target,
        elapsed,
        start,
        f[SUPPORT_COP],
        f[INTEGRAL],
        f[SAG_INTEGRAL],
        laws,
    )
    f[7], f[8], f[9] = start
    c.i[STARTED] = 1
    keep_record(f, record)
    return u


@njit
def single(
    c: WalkState,
    q: np.ndarray,
    qd: np.ndarray,
    load: np.ndarray,
    support: int,
    elapsed: float,
    laws: Any,
) -> np.ndarray:
    """Single support's law (`phases.single_support`) on `laws` (`kept`, with the swing's time
    by the slope: `slope.swung`), its state kept."""
    f = c.f
    if c.gait.swing_slope_s_per_rad != 0.0:
        laws = swung(laws, f[LEAN], c.gait.swing_slope_s_per_rad)
    u, f[INTEGRAL], f[SAG_INTEGRAL], record = single_support(
        (c.pose, c.tree, q, qd, load),
        support,
        elapsed,
        f[SWING_START],
        f[INTEGRAL],
        f[SAG_INTEGRAL],
        laws,
    )
    keep_record(f, record)
    return u


@njit
def keep_record(f: np.ndarray, record: Record) -> None:
    r = RECORD.start
    f[r], f[r + 1], f[r + 2] = record.cop_x, record.p_cop, record.p_d
    f[r + 3], f[r + 4], f[r + 5] = record.side, record.tau_phi, record.g


@njit
def kept(c: WalkState, is_double: bool, side: int, q: np.ndarray) -> Any:
    """The laws, with tuning the phase's kf kept inside its window at the extra mass the load
    sum gives and the posture: phi the mean ankle roll (double support), or the support's ankle
    roll."""
    laws, g = c.laws, c.gait
    if not g.tuning:
        return laws
    double_law, single_law, hips, swing_ankle, sagittal, gravity, dt = laws
    kp, kd, kf = double_law[0] if is_double else single_law[0]
    rolls = q[U_ROLL[LEFT]], q[U_ROLL[RIGHT]]
    posture = (rolls[0] + rolls[1]) / 2 if is_double else rolls[side]
    load_sum = c.f[LOAD_SUM]
    payload = (g.weight if math.isnan(load_sum) or load_sum == 0.0 else load_sum) / G
    payload -= g.total_mass
    table = c.windows[(0 if is_double else 2) + side]
    gains = (kp, kd, kept_kf(kf, table, posture, payload, g.margin))
    if is_double:
        d = double_law
        double_law = (gains, d[1], d[2], d[3], d[4])
    else:
        s = single_law
        single_law = (gains, s[1], s[2], s[3], s[4], s[5], s[6])
    return (double_law, single_law, hips, swing_ankle, sagittal, gravity, dt)
