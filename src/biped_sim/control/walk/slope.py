"""The swing's time by the slope (`hips.swing_slope_s_per_rad`: off in walk.toml, a departure
where a file turns it on). With the sagittal CoP law (`sagittal.mode = "cop"`) the posture finds
the slope, so the torso's lean toward +x on the support soles, -(hip pitch + ankle pitch) from
the motors' encoders, tells it without the controller learning the floor; the swing's duration
moves by the key times that lean, low-passed, so that it can quicken uphill and slow downhill.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from biped_sim.control.walk.joints import U_PITCH, U_SWING
from biped_sim.jit import njit
from biped_sim.robots.biped import LEFT, RIGHT

SWING_S_RANGE = (0.5, 2.0)
"""The swing's duration a slope may give, as fractions of `hips.swing_s`."""


@njit
def lean_of(q: np.ndarray, both: bool, support: int) -> float:
    """[rad] the torso's lean toward +x on the `support` sole (both soles' mean with `both`):
    -(hip pitch + ankle pitch), from the six motor angles `q`."""
    hip_pitch = (q[U_SWING], -q[U_SWING])  # the coupling: left hip pitch +, right -
    total = 0.0
    for foot in (LEFT, RIGHT):
        if both or foot == support:
            total -= hip_pitch[foot] + q[U_PITCH[foot]]
    return total / 2.0 if both else total


@njit
def swung(laws: Any, lean: float, rate: float) -> Any:
    """The walk's laws (`params.plain`) with the swing's duration `hips.swing_s` plus `rate`
    [s/rad] times `lean` (NaN: none yet, the duration as it is), within SWING_S_RANGE of it."""
    double_law, single_law, hips, swing_ankle, sagittal, gravity, dt = laws
    nominal = hips[1]
    s = nominal + rate * (0.0 if math.isnan(lean) else lean)
    s = min(max(s, SWING_S_RANGE[0] * nominal), SWING_S_RANGE[1] * nominal)
    h = hips
    hips = (h[0], s, h[2], h[3], h[4], h[5], h[6], h[7], h[8], h[9])
    return (double_law, single_law, hips, swing_ankle, sagittal, gravity, dt)
