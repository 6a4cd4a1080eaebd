"""Every robot's folder (`robots/<name>/`, as mujoco_menagerie keeps its robots): its MJCF alone
and its scene compile, its README is there, and the registry finds its plant, its judge and its
checks."""

from __future__ import annotations

import typing

import mujoco
import pytest

from biped_sim.api import load_scenario
from biped_sim.errors import ConfigError
from biped_sim.paths import ROBOT_DIR
from biped_sim.robots import (
    ROBOTS,
    cell_names,
    load_robot,
    plant_class,
    register_robot,
    robot_check,
    robot_judge,
)
from biped_sim.scenario import Scenario
from biped_sim.sim.model import load_scene
from biped_sim.sim.plant import Plant
from biped_sim.sim.summary import Summary


def test_every_folder_is_a_registered_robot() -> None:
    folders = {p.name for p in ROBOT_DIR.iterdir() if p.is_dir() and p.name != "__pycache__"}
    assert folders == set(ROBOTS)


@pytest.mark.parametrize("name", list(ROBOTS))
def test_a_robots_folder_holds_its_parts(name: str) -> None:
    folder = ROBOT_DIR / name
    for part in (f"{name}.xml", "scene.xml", "README.md", "plant.py", "judge.py"):
        assert (folder / part).is_file(), f"{name}: no {part}"
    robot = load_robot(name)
    scene = load_scene(name)
    assert robot.nu == scene.nu and cell_names(robot) == cell_names(scene)
    assert scene.body(ROBOTS[name].body).id > 0  # the body a force and a payload act on
    assert scene.key("home").id == 0
    plant = plant_class(name)
    assert issubclass(plant, Plant) and plant.kind == name and plant.cells == cell_names(robot)
    judge = robot_judge(name)
    assert issubclass(typing.get_type_hints(judge.judge)["return"], Summary)
    data = mujoco.MjData(scene)
    plant.home(scene, data, 0.0, 0.0)
    assert data.time == 0.0


def test_a_robots_checks_run_on_its_scenarios_only() -> None:
    flat = Scenario(model="biped", controller="walk", seconds=1.0, cross_slope_deg=5.0)
    robot_check("biped")(flat, "flat.toml")  # the biped takes a cross-slope
    planar = Scenario(model="pendulum", controller="pendulum", seconds=1.0, cross_slope_deg=5.0)
    with pytest.raises(ConfigError, match="cross_slope_deg: expected 0 for the planar pendulum"):
        robot_check("pendulum")(planar, "pendulum.toml")


def test_a_registered_robot_is_a_scenarios_model(monkeypatch: pytest.MonkeyPatch) -> None:
    """A scenario's `model` is checked against `ROBOTS`, which `register_robot` extends."""
    with pytest.raises(ConfigError, match="model: expected 'pendulum' or 'biped'"):
        load_scenario("pendulum", {"model": "twin"})
    monkeypatch.setitem(ROBOTS, "twin", ROBOTS["pendulum"])
    register_robot("twin", ROBOTS["pendulum"])
    assert Scenario(model="twin", controller="pendulum", seconds=1.0).model == "twin"
