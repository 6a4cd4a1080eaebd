"""`biped_sim/Walk-v0`: the biped on a scenario's floor as a Gymnasium environment.

Observation: the six motor encoders [rad], their velocities [rad/s] and the eight load cells [N],
as a controller reads them (after noise, faults and the scenario's controller file's filter);
`info["time"]` [s] is the robot's clock. Action: the six motor torques [N m] (a `Box` of their
limits; clipped to it). Reward: the torso's forward progress along the floor this control step
[m], and FALL_PENALTY once when it falls. `terminated` on a fall or a MuJoCo warning (the judge's
`fell` or `diverged`), `truncated` at the scenario's `seconds`; `info["outcome"]` is the judge's
outcome after each step (`sim.run.OUTCOMES`). `render_mode="rgb_array"` renders MuJoCo's
offscreen view, the video's tracking camera.
"""

from __future__ import annotations

import math
import weakref
from typing import Any

import gymnasium
import mujoco
import numpy as np

from biped_sim.api import load_controller, load_scenario
from biped_sim.arith import dot
from biped_sim.robots import ROBOTS
from biped_sim.robots.biped.plant import BipedPlant
from biped_sim.sim.controller import Robot
from biped_sim.sim.periods import Boxed, Recording, observed
from biped_sim.sim.plant import describe
from biped_sim.sim.stepper import Stepper

FALL_PENALTY = -1.0  # [m-equivalent] added to the reward of the step that falls


class TorqueBox(gymnasium.spaces.Box):
    """The motors' torques as a `Box` whose every coordinate is bounded: `sample` draws what
    `Box.sample` draws (its uniform draw, `low + (high - low) x` a double of the same stream, as
    numpy's `uniform` computes it), without its masks per interval kind and `uniform`'s
    broadcasting, which cost more than a control period of physics."""

    def __init__(self, low: np.ndarray, high: np.ndarray, dtype: Any = np.float32) -> None:
        super().__init__(low, high, dtype=dtype)
        self._low = self.low.astype(np.float64)
        self._range = self.high.astype(np.float64) - self._low

    def sample(self, mask: None = None, probability: None = None) -> np.ndarray:
        if mask is not None or probability is not None:
            return super().sample(mask, probability)
        x = self.np_random.random(self.shape)
        x *= self._range
        x += self._low
        return x.astype(self.dtype)


class WalkEnv(gymnasium.Env[np.ndarray, np.ndarray]):
    """The biped walking scenario `scenario` (a name or path; `overrides` as `--set`)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}  # noqa: RUF012 (Gymnasium's)

    def __init__(
        self,
        scenario: str = "flat",
        overrides: dict[str, Any] | None = None,
        render_mode: str | None = None,
        size: tuple[int, int] = (320, 240),
    ) -> None:
        self.scenario = load_scenario(scenario, overrides)
        if self.scenario.model != "biped":
            raise ValueError(f"biped_sim/Walk-v0 needs a biped scenario (got {scenario!r})")
        settings = load_controller(self.scenario.controller)
        self.rate_hz, self.cutoff_hz = settings.rate_hz, settings.filter.cutoff_hz
        self.render_mode, self.size = render_mode, size
        self.robot: Robot = describe(self.scenario.model, self.rate_hz)
        n = len(self.robot.motors)
        limits = self.robot.torque_limits.astype(np.float32)
        self.action_space = TorqueBox(-limits, limits, dtype=np.float32)
        self.observation_space = gymnasium.spaces.Box(
            -np.inf, np.inf, (2 * n + len(self.robot.cells),), dtype=np.float64
        )
        self.nsteps = math.ceil(self.scenario.seconds * self.rate_hz)
        self._renderer: mujoco.Renderer | None = None

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """A fresh plant (the scenario's noise seed, or `seed`) at the home pose, on the last
        episode's model and data (reset: the same numbers as a new plant's)."""
        super().reset(seed=seed)
        scenario = (
            self.scenario if seed is None else self.scenario.model_copy(update={"seed": seed})
        )
        last = getattr(self, "plant", None)
        scene = None if last is None else (last.model, last.data)
        self.plant = BipedPlant(scenario, self.cutoff_hz, self.rate_hz, scene)
        self.stepper = Stepper(self.plant, self.rate_hz)
        self._torso = self.plant.data.xpos[self.plant.body_id]  # a view: the torso's CoM now
        self._along = self.plant.floor_axes[:, 0].copy()
        self.x = self._forward()
        self.boxed = self.compiled()
        if self.boxed is None:
            return self._observe()
        self.time = observed(self.boxed, 0)
        return self._observation(), {"time": self.time}

    def compiled(self) -> Boxed | None:
        """The compiled periods (`Stepper.periods`, a period a step; None with faulty cells),
        their noise drawn for the episode's observations: one a step and the reset's."""
        plant, rows = self.plant, self.nsteps + 1
        plant.start_recording(0)
        recording = Recording(
            np.empty(rows),
            np.empty((0, plant.model.nu)),
            np.empty((0, len(plant.cells))),
            plant.flat,
            np.empty((0, 0)),
        )
        periods = self.stepper.period_arrays(recording)
        if periods is None:
            return None
        self.sensed = (periods.q, periods.qd, periods.load)  # rewritten by each period
        return Boxed(periods)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        limits, stepper = self.robot.torque_limits, self.stepper
        if self.boxed is None:
            stepper.act(np.clip(np.asarray(action, dtype=float), -limits, limits))
            outcome = stepper.advance()  # the judge's, as in `simulate`
            obs, info = self._observe()
        else:
            if stepper.k >= self.nsteps:
                raise RuntimeError("biped_sim/Walk-v0: the episode was truncated; reset() it")
            self.time = stepper.step_with(self.boxed, np.asarray(action), limits, self.time)
            outcome = stepper.outcome
            obs, info = self._observation(), {"time": self.time}
        x, self.x = self.x, self._forward()
        reward = self.x - x + (FALL_PENALTY if outcome == "fell" else 0.0)
        info["outcome"] = outcome
        return obs, reward, outcome != "ok", stepper.k >= self.nsteps, info

    def _observe(self) -> tuple[np.ndarray, dict[str, Any]]:
        """The sensors now, after the external force of this control step is set."""
        obs = self.stepper.observe()
        return np.concatenate([obs.q, obs.qd, obs.load]), {"time": obs.time}

    def _observation(self) -> np.ndarray:
        """The compiled period's observation (`Stepper.drive`)."""
        return np.concatenate(self.sensed)

    def _forward(self) -> float:
        """[m] the torso along the floor."""
        return dot(self._torso, self._along)

    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        from biped_sim.show.video import VideoSettings, renderer, tracking_camera

        if self._renderer is None:
            model = self.plant.model
            self._renderer = renderer(model, VideoSettings(25.0, *self.size))
            # Closed at the interpreter's exit if not before, while the GL library is still
            # loaded: MuJoCo's own `__del__` runs too late and prints an ignored traceback.
            self._release = weakref.finalize(self, self._renderer.close)
            self._camera = tracking_camera(model, model.body(ROBOTS[self.scenario.model].body).id)
        self._renderer.update_scene(self.plant.data, self._camera)
        return self._renderer.render()

    def close(self) -> None:
        if self._renderer is not None:
            self._release()
            self._renderer = None
