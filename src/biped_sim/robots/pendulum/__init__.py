"""The two-link model of Fig. 2: what a scenario of it must say beyond the settings' types."""

from __future__ import annotations

from biped_sim.errors import ConfigError
from biped_sim.scenario import Scenario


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
