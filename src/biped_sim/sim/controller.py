"""The one controller interface: `reset(robot)`, then `step(obs) -> torques` each control step.

`Robot` is what the real robot's programmer knows: the motors in command order with their torque
limits, the load cells and where they sit on the soles, the control rate, and the robot-only
MuJoCo model for kinematics (no floor, no slope, no payload). `Observation` (sim.sensing) is what
it senses. The paper's controllers and a user's alike implement `Controller`; a controller file's
`type` names its settings and factory in `control.registry`, so the run loop dispatches on
nothing else.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple, Protocol, runtime_checkable

import mujoco
import numpy as np

from biped_sim.sim.sensing import Observation


class Probe(NamedTuple):
    """A recorded series of a controller's own state (a plain `(name, width, kind)` tuple also
    serves)."""

    name: str
    width: int  # 0: a scalar per period
    kind: type
    meaning: str = ""  # [unit] what it is, for the series reference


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


def probes(controller: object) -> tuple[Probe, ...]:
    """The recorded series a controller (or its class) declares, if any."""
    return tuple(Probe(*p) for p in getattr(controller, "probes", ()))
