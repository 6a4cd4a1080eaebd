"""The robots: a folder each, `robots/<name>/`, with the robot alone (`<name>.xml`: its motors
and load cells, no floor), its scene (`scene.xml`), a README, its plant (`plant.py`: sensor wiring,
fall test, ground truth) and its judge (`judge.py`: what its runs are measured by); `ROBOTS`
names each one's parts, imported when first used."""

from __future__ import annotations

import functools
import importlib
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING

from biped_sim.paths import ROBOT_DIR
from biped_sim.plugins import load_class

if TYPE_CHECKING:
    from collections.abc import Callable

    import mujoco

    from biped_sim.scenario import Scenario
    from biped_sim.sim.plant import Plant


@dataclass(frozen=True)
class RobotKind:
    """A robot's parts: the segment an external force and a payload act on, its plant as
    `"module:Class"`, its judge's module (`judge`: the run's summary) and the checks of a scenario of
    it beyond the settings' types (`"module:function"`, or None)."""

    body: str
    plant: str
    judge: str
    check: str | None = None


ROBOTS = {
    "pendulum": RobotKind(
        "body",
        "biped_sim.robots.pendulum.plant:PendulumPlant",
        "biped_sim.robots.pendulum.judge",
        "biped_sim.robots.pendulum:check",
    ),
    "biped": RobotKind(
        "torso", "biped_sim.robots.biped.plant:BipedPlant", "biped_sim.robots.biped.judge"
    ),
}
"""Every robot, by the scenario's `model` (which is checked against it): the shipped ones and
any `register_robot` adds."""


def register_robot(name: str, kind: RobotKind) -> None:
    """Add robot `name` (a scenario's `model = name`) with its parts."""
    ROBOTS[name] = kind
    plant_class.cache_clear()
    robot_judge.cache_clear()


@functools.cache
def plant_class(kind: str) -> type[Plant]:
    """The plant of robot `kind`."""
    return load_class(ROBOTS[kind].plant, f"robot {kind!r}")  # type: ignore[no-any-return]


@functools.cache
def robot_judge(kind: str) -> ModuleType:
    """The judge of robot `kind`: its `judge(scenario, plant, result, common)` returns the
    run's summary, its robot's `sim.summary.Summary`, which names what the criterion missed."""
    return importlib.import_module(ROBOTS[kind].judge)


def robot_check(kind: str) -> Callable[[Scenario, str], None]:
    """Robot `kind`'s own checks of a scenario (a one-line `ConfigError`), if it has any."""
    name = ROBOTS[kind].check
    return load_class(name, f"robot {kind!r}") if name else lambda scenario, source: None


def load_robot(kind: str = "biped") -> mujoco.MjModel:
    """The robot alone (`robots/<kind>/<kind>.xml`): no floor, no slope, no payload."""
    import mujoco  # not at import: a scenario's check of its robot's name loads no MuJoCo

    return mujoco.MjModel.from_xml_path(str(ROBOT_DIR / kind / f"{kind}.xml"))


def motor_names(model: mujoco.MjModel) -> tuple[str, ...]:
    """The actuators' names in actuator (command) order."""
    return tuple(model.actuator(i).name for i in range(model.nu))


def cell_names(model: mujoco.MjModel) -> tuple[str, ...]:
    """The load cells (the `touch` sensors) in sensor order."""
    import mujoco

    touch = mujoco.mjtSensor.mjSENS_TOUCH
    return tuple(
        model.sensor(i).name for i in range(model.nsensor) if model.sensor_type[i] == touch
    )
