"""The gait's phases and their switching by ground reaction forces (the paper's "Switching").

    DOUBLE_SUPPORT --(CoP within switch_m of the new foot, after min_dwell)--> LEFT/RIGHT_SUPPORT
    LEFT/RIGHT_SUPPORT --(swing load < unloaded W, then > touchdown W, after min_dwell)--> DOUBLE
    any --(total load < fallen W for fallen_s)--> FALLEN

Never by joint angles; the dwell times only keep landing transients from switching straight back.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

from biped_sim.control.walk.settings import WalkController


class Phase(IntEnum):
    """The gait's phases; recorded as their integer values."""

    DOUBLE_SUPPORT = 0
    LEFT_SUPPORT = 1  # single support on the left foot, the right foot swinging
    RIGHT_SUPPORT = 2
    FALLEN = 3


SUPPORT = {"left": Phase.LEFT_SUPPORT, "right": Phase.RIGHT_SUPPORT}
OTHER = {"left": "right", "right": "left"}


@dataclass
class PhaseMachine:
    """The phase, the side double support is shifting toward, and when the phase began."""

    settings: WalkController
    weight: float  # [N]
    phase: Phase = Phase.DOUBLE_SUPPORT
    target: str = "left"  # double support: the new support foot
    entered_s: float = 0.0
    armed: bool = False  # single support: the swing foot has been seen unloaded
    light_since: float | None = None

    def update(
        self, t: float, load_left: float, load_right: float, cop_y: float, target_y: float
    ) -> bool:
        """One transition step from the measured loads [N] and the lateral CoP and new foot's
        centre [m] in double support's frame; returns True when the phase changed."""
        s, w = self.settings, self.weight
        if self.phase is not Phase.FALLEN:
            if load_left + load_right < s.switching.fallen * w:
                self.light_since = t if self.light_since is None else self.light_since
                if t - self.light_since > s.switching.fallen_s:
                    return self._enter(Phase.FALLEN, t)
            else:
                self.light_since = None
        dwell = t - self.entered_s
        if self.phase is Phase.DOUBLE_SUPPORT:
            if (
                abs(cop_y - target_y) < s.double_support.switch_m
                and dwell >= s.double_support.min_dwell_s
            ):
                self.armed = False
                return self._enter(SUPPORT[self.target], t)
        elif self.phase in (Phase.LEFT_SUPPORT, Phase.RIGHT_SUPPORT):
            swing = load_right if self.phase is Phase.LEFT_SUPPORT else load_left
            self.armed |= swing < s.switching.unloaded * w
            if (
                self.armed
                and swing > s.switching.touchdown * w
                and dwell >= s.single_support.min_dwell_s
            ):
                self.target = OTHER[self.support]
                return self._enter(Phase.DOUBLE_SUPPORT, t)
        return False

    @property
    def support(self) -> str:
        """The support foot in single support ('left' or 'right')."""
        return "left" if self.phase is Phase.LEFT_SUPPORT else "right"

    def _enter(self, phase: Phase, t: float) -> bool:
        self.phase, self.entered_s = phase, t
        return True
