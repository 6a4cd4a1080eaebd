"""The two-link model of Fig. 2: its names, read once from its MJCF (`pendulum.xml`), and what
a scenario of it must say beyond the settings' types."""

from __future__ import annotations

import mujoco

from biped_sim.errors import ConfigError
from biped_sim.paths import ROBOT_DIR
from biped_sim.scenario import Scenario

_SPEC = mujoco.MjSpec.from_file(str(ROBOT_DIR / "pendulum" / "pendulum.xml"))  # parsed only
MOTORS = tuple(a.name for a in _SPEC.actuators)
"""Its one motor, the ankle."""
CELLS = tuple(s.name for s in _SPEC.sensors if s.type == mujoco.mjtSensor.mjSENS_TOUCH)
"""Its two load cells, heel and toe."""


def check(scenario: Scenario, source: str) -> None:
    """The model is planar, and its ankle an ideal torque source."""
    if scenario.cross_slope_deg:
        raise ConfigError(
            source,
            "cross_slope_deg",
            f"expected 0 for the planar pendulum model (got {scenario.cross_slope_deg!r})",
        )
    if scenario.hardware.actuators != "ideal":
        raise ConfigError(
            source,
            "hardware.actuators",
            "expected 'ideal' for the two-link model of Fig. 2 "
            f"(got {scenario.hardware.actuators!r})",
        )
