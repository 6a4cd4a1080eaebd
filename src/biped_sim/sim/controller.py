"""The one controller interface: `reset(robot)`, then `step(obs) -> torques` each control step.

`Robot` is what the real robot's programmer knows: the motors in command order with their torque
limits, the load cells and where they sit on the soles, the control rate, and the robot-only
MuJoCo model for kinematics (no floor, no slope, no payload). `Observation` (sim.sensing) is what
it senses. The paper's controllers and a user's alike implement `Controller`; a controller file's
`type` names its factory in `REGISTRY` (`register`), so the run loop dispatches on nothing else.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import mujoco
import numpy as np

from biped_sim.plugins import load_class
from biped_sim.sim.sensing import Observation

Probe = tuple[str, int, type]
"""A recorded series of a controller's own state: name, width (0: a scalar) and type."""


@dataclass(frozen=True)
class Robot:
    """What the robot's programmer knows; the same for every controller."""

    motors: tuple[str, ...]  # the commands' order, and the encoders' (Observation.q, qd)
    torque_limits: np.ndarray  # [N m] (len(motors),) each motor's limit, +-
    cells: tuple[str, ...]  # the load cells' order (Observation.load)
    cell_positions: np.ndarray  # [m] (len(cells), 3) each cell in its foot's frame
    rate_hz: float  # [Hz] control rate: step() is called every 1 / rate_hz seconds
    model: mujoco.MjModel  # the robot alone, for kinematics

    @property
    def dt(self) -> float:
        """[s] the control period."""
        return 1.0 / self.rate_hz


@runtime_checkable
class Controller(Protocol):
    """`reset(robot)` once before a run, then `step(obs)` -> the motors' torques [N m] in
    `robot.motors` order. Optional: `probes` (a tuple of `Probe`) and `probe()` returning that
    many values each step, recorded beside the truth (never used to judge); `rate_hz` [Hz] and
    `filter_cutoff_hz` [Hz] (the load cells' low-pass, 0 off) when not 1 kHz and unfiltered."""

    def reset(self, robot: Robot) -> None: ...

    def step(self, obs: Observation) -> np.ndarray: ...


Factory = Callable[[Any], Controller]
REGISTRY: dict[str, Factory | str] = {
    "pendulum": "biped_sim.control.pendulum.controller:PendulumBalance",
    "stand": "biped_sim.control.stand.controller:StandBalance",
    "walk": "biped_sim.control.walk.controller:WalkBalance",
}
"""Controller factories (settings -> an unreset controller) by the controller file's `type`; a
`"module:Class"` string is imported when first made, as Gymnasium's entry points are."""


def register(kind: str) -> Callable[[Factory], Factory]:
    """Register a factory (a class taking its settings) for controller files of `type = kind`."""

    def add(factory: Factory) -> Factory:
        REGISTRY[kind] = factory
        return factory

    return add


def make(settings: Any) -> Controller:
    """The controller a controller file's settings describe, from the registry."""
    factory = REGISTRY[settings.type]
    if isinstance(factory, str):
        factory = REGISTRY[settings.type] = load_class(factory, f"registry entry {settings.type!r}")
    return factory(settings)


def probes(controller: Controller) -> tuple[Probe, ...]:
    """The controller's recorded series, if it declares any."""
    return tuple(getattr(controller, "probes", ()))


@register("python")
def python_controller(settings: Any) -> Controller:
    """A `type = "python"` controller file: its `class`, built with its `params`."""
    return load_class(settings.class_, f"controller class {settings.class_}")(**settings.params)
