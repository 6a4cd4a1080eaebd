"""The gait's phases and their switching by ground reaction forces (the paper's "Switching")."""

from __future__ import annotations

from enum import IntEnum


class Phase(IntEnum):
    """The gait's phases; recorded as their integer values."""

    DOUBLE_SUPPORT = 0
    LEFT_SUPPORT = 1  # single support on the left foot, the right foot swinging
    RIGHT_SUPPORT = 2
    FALLEN = 3
