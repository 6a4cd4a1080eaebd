"""biped_sim: Ito et al.'s biped and its ground-reaction-force balance control, in MuJoCo.

The public API (docs: reference, the Python API): `load_scenario`, `load_controller`, `simulate` -> `RunResult`,
and `write_rrd`, `plot`, `write_video` of a result; a controller of one's own implements
`Controller` (`reset(robot: Robot)`, `step(obs: Observation)`). Its names load on first use, so
that `biped-sim` can check MUJOCO_GL before anything imports MuJoCo.
"""

from __future__ import annotations

import os

# numba compiles for any x86-64 CPU, so that the compiled functions a wheel ships load on every
# machine (`biped_sim.jit`); before anything imports numba, which reads it then.
os.environ.setdefault("NUMBA_CPU_NAME", "generic")

import importlib
import importlib.util
from typing import TYPE_CHECKING, Any

from biped_sim.display import choose_gl

choose_gl()  # before anything imports mujoco, which fixes its OpenGL backend then

_PUBLIC = {
    "load_scenario": "biped_sim.api",
    "load_controller": "biped_sim.api",
    "simulate": "biped_sim.api",
    "write_json": "biped_sim.api",
    "write_rrd": "biped_sim.api",
    "plot": "biped_sim.api",
    "write_video": "biped_sim.api",
    "BipedSimError": "biped_sim.errors",
    "ConfigError": "biped_sim.errors",
    "Controller": "biped_sim.sim.controller",
    "Robot": "biped_sim.sim.controller",
    "REGISTRY": "biped_sim.control.registry",
    "register": "biped_sim.control.registry",
    "RunResult": "biped_sim.sim.run",
    "OUTCOMES": "biped_sim.sim.run",
    "Observation": "biped_sim.sim.sensing",
}
__all__ = [
    "OUTCOMES",
    "REGISTRY",
    "BipedSimError",
    "ConfigError",
    "Controller",
    "Observation",
    "Robot",
    "RunResult",
    "load_controller",
    "load_scenario",
    "plot",
    "register",
    "simulate",
    "write_json",
    "write_rrd",
    "write_video",
]

if TYPE_CHECKING:  # what type checkers see of the names loaded on first use
    from biped_sim.api import (
        load_controller,
        load_scenario,
        plot,
        simulate,
        write_json,
        write_rrd,
        write_video,
    )
    from biped_sim.control.registry import REGISTRY, register
    from biped_sim.errors import BipedSimError, ConfigError
    from biped_sim.sim.controller import Controller, Robot
    from biped_sim.sim.run import OUTCOMES, RunResult
    from biped_sim.sim.sensing import Observation


def __getattr__(name: str) -> Any:
    """The public names, and the subpackages (`biped_sim.control`, ...), on first use."""
    if name in _PUBLIC:
        return getattr(importlib.import_module(_PUBLIC[name]), name)
    try:
        return importlib.import_module(f"biped_sim.{name}")
    except ModuleNotFoundError:
        raise AttributeError(f"module 'biped_sim' has no attribute {name!r}") from None


if importlib.util.find_spec("gymnasium") is not None:  # the `gym` extra
    import gymnasium

    if "biped_sim/Walk-v0" not in gymnasium.registry:  # gymnasium.make("biped_sim/Walk-v0")
        gymnasium.register(id="biped_sim/Walk-v0", entry_point="biped_sim.envs.walk:WalkEnv")
