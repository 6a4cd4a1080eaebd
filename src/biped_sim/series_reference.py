"""What a run's series are: the three every run records (`sim.run.RECORDED`), the robot's truth
(`Plant.truth_series`) and the controller's own probes (`Controller.probes`), each with its
meaning, for the reference page and the test that every recorded key has one."""

from __future__ import annotations

from biped_sim.control.python import PythonController
from biped_sim.control.registry import REGISTRY
from biped_sim.plugins import load_class
from biped_sim.robots import plant_class
from biped_sim.sim.controller import probes
from biped_sim.sim.run import RECORDED


def robot_series(robot: str) -> dict[str, str]:
    """Every run's recorded series and `robot`'s truth, name -> meaning."""
    return dict(RECORDED) | dict(plant_class(robot).truth_series)


def controller_series(kind: str) -> dict[str, str]:
    """The probes of the shipped controller type `kind`, name -> "(width) meaning"."""
    factory = REGISTRY[kind].factory
    cls = load_class(factory, kind) if isinstance(factory, str) else factory
    return {
        p.name: f"(n, {p.width}) {p.meaning}" if p.width else f"(n,) {p.meaning}"
        for p in probes(cls)
    }


def shipped_types() -> list[str]:
    """The controller types whose classes ship with their probes (not `python`'s plugins)."""
    return [k for k, e in REGISTRY.items() if e.schema is not PythonController]
