"""The gait's phases and their switching by ground reaction forces (the paper's "Switching").

    DOUBLE_SUPPORT --(CoP within switch_m of the new foot, after min_dwell)--> LEFT/RIGHT_SUPPORT
    LEFT/RIGHT_SUPPORT --(swing load < unloaded W, then > touchdown W, after min_dwell)--> DOUBLE
    any --(total load < fallen W for fallen_s)--> FALLEN

Never by joint angles; the dwell times only keep landing transients from switching straight back.
The transitions are one compiled function (`update`) on the machine's state arrays, which the
walk's compiled step calls each period; `PhaseMachine` names them in Python.
"""

from __future__ import annotations

import math
from enum import IntEnum
from typing import NamedTuple

import numpy as np

from biped_sim.control.walk.settings import WalkController
from biped_sim.jit import njit
from biped_sim.robots import biped
from biped_sim.robots.biped import SIDES


class Phase(IntEnum):
    """The gait's phases, recorded as their integer values: the biped's support codes
    (`robots.biped.SUPPORTS`), fallen in the place of no support."""

    DOUBLE_SUPPORT = biped.DOUBLE
    LEFT_SUPPORT = biped.LEFT_SUPPORT  # single support on the left foot, the right foot swinging
    RIGHT_SUPPORT = biped.RIGHT_SUPPORT
    FALLEN = biped.NO_SUPPORT


DOUBLE, LEFT_SUPPORT, RIGHT_SUPPORT, FALLEN = (int(p) for p in Phase)
# The machine's state, `Machine.f` [s] and `Machine.i`, by these indices:
ENTERED_S, LIGHT_SINCE = range(2)  # when the phase began; since when the load is light (NaN: not)
PHASE, TARGET, ARMED = range(
    3
)  # a `Phase`; double support's new foot (0 left); the swing seen unloaded


class Thresholds(NamedTuple):
    """The switching settings the transitions read (`settings.Switching` and the phases')."""

    weight: float  # [N] W
    touchdown: float  # fractions of W
    unloaded: float
    fallen: float
    fallen_s: float  # [s]
    switch_m: float  # [m]
    double_dwell_s: float  # [s]
    single_dwell_s: float  # [s]


class Machine(NamedTuple):
    """The phase machine as compiled code takes it: its thresholds and its state arrays."""

    limits: Thresholds
    f: np.ndarray  # (2,) float: ENTERED_S, LIGHT_SINCE
    i: np.ndarray  # (3,) int: PHASE, TARGET, ARMED


def machine(settings: WalkController, weight: float) -> Machine:
    """A fresh machine: double support toward the left foot, entered at 0 s."""
    sw, ds, ss = settings.switching, settings.double_support, settings.single_support
    limits = Thresholds(
        weight,
        sw.touchdown,
        sw.unloaded,
        sw.fallen,
        sw.fallen_s,
        ds.switch_m,
        ds.min_dwell_s,
        ss.min_dwell_s,
    )
    return Machine(limits, np.array([0.0, math.nan]), np.array([DOUBLE, 0, 0], dtype=np.int64))


@njit
def update(
    m: Machine, t: float, load_left: float, load_right: float, cop_y: float, target_y: float
) -> bool:
    """One transition step from the measured loads [N] and the lateral CoP and new foot's
    centre [m] in double support's frame; returns True when the phase changed."""
    s, f, i, w = m.limits, m.f, m.i, m.limits.weight
    if i[PHASE] != FALLEN:
        if load_left + load_right < s.fallen * w:
            if math.isnan(f[LIGHT_SINCE]):
                f[LIGHT_SINCE] = t
            if t - f[LIGHT_SINCE] > s.fallen_s:
                return enter(m, FALLEN, t)
        else:
            f[LIGHT_SINCE] = math.nan
    dwell = t - f[ENTERED_S]
    if i[PHASE] == DOUBLE:
        if abs(cop_y - target_y) < s.switch_m and dwell >= s.double_dwell_s:
            i[ARMED] = 0
            return enter(m, LEFT_SUPPORT if i[TARGET] == 0 else RIGHT_SUPPORT, t)
    elif i[PHASE] == LEFT_SUPPORT or i[PHASE] == RIGHT_SUPPORT:
        swing = load_right if i[PHASE] == LEFT_SUPPORT else load_left
        if swing < s.unloaded * w:
            i[ARMED] = 1
        if i[ARMED] and swing > s.touchdown * w and dwell >= s.single_dwell_s:
            i[TARGET] = 1 if i[PHASE] == LEFT_SUPPORT else 0  # the other foot
            return enter(m, DOUBLE, t)
    return False


@njit
def enter(m: Machine, phase: int, t: float) -> bool:
    m.i[PHASE], m.f[ENTERED_S] = phase, t
    return True


@njit
def support(m: Machine) -> int:
    """The support foot in single support (0 left, 1 right)."""
    return 0 if m.i[PHASE] == LEFT_SUPPORT else 1


class PhaseMachine:
    """The phase, the side double support is shifting toward, and when the phase began: a
    `Machine`'s arrays by name."""

    def __init__(self, settings: WalkController, weight: float) -> None:
        self.state = machine(settings, weight)

    def update(
        self, t: float, load_left: float, load_right: float, cop_y: float, target_y: float
    ) -> bool:
        """`update` on this machine."""
        return bool(update(self.state, t, load_left, load_right, cop_y, target_y))

    @property
    def phase(self) -> Phase:
        return Phase(int(self.state.i[PHASE]))

    @property
    def target(self) -> str:
        """Double support's new support foot ('left' or 'right')."""
        return SIDES[int(self.state.i[TARGET])]

    @property
    def support(self) -> str:
        """The support foot in single support ('left' or 'right')."""
        return "left" if self.phase is Phase.LEFT_SUPPORT else "right"

    @property
    def entered_s(self) -> float:
        return float(self.state.f[ENTERED_S])

    @entered_s.setter
    def entered_s(self, t: float) -> None:
        self.state.f[ENTERED_S] = t
