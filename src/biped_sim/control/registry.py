"""The controller types: a controller file's `type` names its settings schema and its factory
here, in `REGISTRY`; `register` adds a type of one's own. Factories named as `"module:Class"`
are imported when first made, as Gymnasium's entry points are, so that loading a file compiles
nothing."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel

from biped_sim.control.pendulum.settings import PendulumController
from biped_sim.control.python import PythonController, python_controller
from biped_sim.control.stand.settings import StandController
from biped_sim.control.walk.settings import WalkController
from biped_sim.errors import ConfigError
from biped_sim.plugins import load_class
from biped_sim.settings_files import validate

if TYPE_CHECKING:
    from biped_sim.sim.controller import Controller

Factory = Callable[[Any], "Controller"]


@dataclass
class ControllerType:
    """A controller file's `type`: its settings (a pydantic model with a `type` field), the
    factory that makes an unreset controller of them (or its `"module:Class"`), and the robots
    (`Scenario.model`) it runs (None: any)."""

    schema: type[BaseModel]
    factory: Factory | str
    robots: tuple[str, ...] | None = None


REGISTRY: dict[str, ControllerType] = {
    "pendulum": ControllerType(
        PendulumController, "biped_sim.control.pendulum.controller:PendulumBalance", ("pendulum",)
    ),
    "stand": ControllerType(
        StandController, "biped_sim.control.stand.controller:StandBalance", ("biped",)
    ),
    "walk": ControllerType(
        WalkController, "biped_sim.control.walk.controller:WalkBalance", ("biped",)
    ),
    "python": ControllerType(PythonController, python_controller),
}
"""The controller types by the controller file's `type`."""


def register(
    kind: str, schema: type[BaseModel], robots: tuple[str, ...] | None = None
) -> Callable[[Factory], Factory]:
    """Register a factory (a class taking its settings) for controller files of `type = kind`,
    validated against `schema`, on the `robots` named (default: any).

    >>> class Gains(pydantic.BaseModel):
    ...     type: str = "hold"
    ...     kp: float = 20.0
    >>> @biped_sim.register("hold", Gains, robots=("biped",))
    ... class Hold:
    ...     def __init__(self, settings): self.kp = settings.kp
    ...     def reset(self, robot): self.n = len(robot.motors)
    ...     def step(self, obs): return -self.kp * obs.q
    >>> del biped_sim.REGISTRY["hold"]
    """

    def add(factory: Factory) -> Factory:
        REGISTRY[kind] = ControllerType(schema, factory, robots)
        return factory

    return add


def controller_settings(data: dict[str, Any], source: str) -> Any:
    """A controller file's table validated against its `type`'s schema."""
    kind = data.get("type")
    entry = REGISTRY.get(kind) if isinstance(kind, str) else None
    if entry is None:
        expected = f"expected one of {', '.join(map(repr, REGISTRY))} (got {kind!r})"
        raise ConfigError(source, "type", expected)
    return validate(entry.schema, data, source)


def fitting(robot: str) -> list[str]:
    """The controller types that run on `robot`."""
    return [k for k, entry in REGISTRY.items() if entry.robots is None or robot in entry.robots]


def make(settings: Any) -> Controller:
    """The controller a controller file's settings describe."""
    entry = REGISTRY[settings.type]
    factory = entry.factory
    if isinstance(factory, str):
        factory = entry.factory = load_class(factory, f"registry entry {settings.type!r}")
    return factory(settings)
