"""Claim 5's baseline (docs: Fig. 1): a walk replayed, not balanced. `Replay` plays back a
recorded walk of a controller file on flat ground, its motors' torques as they were plus a PD on
each encoder toward the angle it read then, so that on flat ground it walks that walk and on a
slope it moves the joints as on flat ground, whatever the load cells say. It reads the encoders
and the time only (`controllers/replay.toml`)."""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

import mujoco
import numpy as np

if TYPE_CHECKING:
    from biped_sim.sim.controller import Observation, Robot


@functools.cache
def recorded(scenario: str, controller: str, seconds: float) -> dict[str, np.ndarray]:
    """The walk to replay: its time [s], applied torques (n, motors) [N m] and joint positions
    (n, 15) [m, rad], as `simulate` recorded them."""
    from biped_sim.api import load_controller, load_scenario, simulate

    result = simulate(load_scenario(scenario, seconds=seconds), load_controller(controller))
    return {k: result.series[k] for k in ("time", "ctrl", "qpos")}


def encoder_angles(model: mujoco.MjModel, motors: tuple[str, ...], qpos: np.ndarray) -> np.ndarray:
    """(n, motors) [rad] what each motor's encoder (the model's `<motor>_pos` sensor) read at
    each recorded configuration."""
    data = mujoco.MjData(model)
    adr = [model.sensor_adr[model.sensor(f"{m}_pos").id] for m in motors]
    out = np.empty((len(qpos), len(motors)))
    for k, row in enumerate(qpos):
        data.qpos[:] = row
        mujoco.mj_forward(model, data)
        out[k] = data.sensordata[adr]
    return out


class Replay:
    """Replays `controller`'s walk on `scenario` (`seconds` of it): u = u_rec(t) + kp (q_rec(t)
    - q) + kd (qd_rec(t) - qd) on every motor, within its limit; the last row after the end."""

    def __init__(
        self,
        controller: str = "walk",
        scenario: str = "flat",
        seconds: float = 60.0,
        kp: float = 40.0,
        kd: float = 1.0,
    ) -> None:
        self.source = (scenario, controller, seconds)
        self.kp, self.kd = kp, kd

    def reset(self, robot: Robot) -> None:
        walk = recorded(*self.source)
        self.dt, self.limits = robot.dt, robot.torque_limits
        self.u = walk["ctrl"]
        self.q = encoder_angles(robot.model, robot.motors, walk["qpos"])
        self.qd = np.gradient(self.q, walk["time"], axis=0)

    def step(self, obs: Observation) -> np.ndarray:
        k = min(round(obs.time / self.dt), len(self.u) - 1)
        u = self.u[k] + self.kp * (self.q[k] - obs.q) + self.kd * (self.qd[k] - obs.qd)
        return np.clip(u, -self.limits, self.limits)
