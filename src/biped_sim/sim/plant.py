"""What every simulated robot's plant holds (each robot's own is `robots/<name>/plant.py`): the
compiled scene and its data, the sensors, the pushed body, the recorded raw state.

A plant owns the `MjData`; the controller never sees it. The ground truth is for recording and
summaries only: each control step `record` copies the simulator's raw state (positions, frames,
sensors) into preallocated rows, and `truth` derives the series from them after the run.
"""

from __future__ import annotations

import copy
from functools import lru_cache
from typing import Any

import mujoco
import numpy as np

from biped_sim.robots import ROBOTS, load_robot, plant_class
from biped_sim.scenario import Hardware, Physics, Scenario, load_cell_hold
from biped_sim.sim import periods
from biped_sim.sim.controller import Robot
from biped_sim.sim.model import load_scene, set_physics
from biped_sim.sim.sensing import (
    Encoders,
    LoadCellADC,
    LoadCellFaults,
    LoadCellNoise,
    LowPass,
    Sensors,
)

FALLEN_RAD = 0.6  # [rad] body (pendulum) or torso (biped) tilt from the floor's normal: fallen


def push_window(scenario: Scenario, rate_hz: float) -> tuple[int, int, np.ndarray]:
    """The push as control steps [start, stop) and the force [N] that delivers its impulse
    exactly over them: impulse / ((stop - start) / rate)."""
    push = scenario.push
    start = round(push.start_s * rate_hz)
    steps = max(1, round(push.duration_s * rate_hz))
    return start, start + steps, np.array(push.impulse_ns) * rate_hz / steps


def scene_model(scenario: Scenario) -> mujoco.MjModel:
    """The compiled scene of a scenario: its model on its floor, with its payload and physics
    (a copy of the one compiled first for the same scene in this process: `compiled_scene`)."""
    scene = (
        scenario.model,
        scenario.slope_deg,
        scenario.payload_kg,
        scenario.cross_slope_deg,
        scenario.friction,
        scenario.hardware.model_dump_json(),
        scenario.physics.model_dump_json(),
    )
    return copy.copy(compiled_scene(scene))


@lru_cache(maxsize=32)
def compiled_scene(scene: tuple[Any, ...]) -> mujoco.MjModel:
    """`scene_model`'s model compiled (never handed out: a run takes a copy)."""
    kind, slope_deg, payload_kg, cross_slope_deg, friction, hardware, physics = scene
    settings = Physics.model_validate_json(physics)
    model = load_scene(
        kind,
        slope_deg,
        payload_kg,
        cross_slope_deg,
        friction,
        Hardware.model_validate_json(hardware),
        settings.timestep_s,
    )
    set_physics(model, settings)
    return model


Curve = tuple[str, int | None, float, str]
"""A plotted curve: its series, column (None: a scalar series), scale and legend."""
Panel = tuple[str, tuple[Curve, ...]]
"""A plot's panel: its axis label and curves."""


class Plant:
    """What every plant holds: the compiled scene, its data, the sensors and the pushed body."""

    kind: str
    joints: tuple[str, ...]
    cells: tuple[str, ...]
    raw: tuple[str, ...] = ("qpos", "sensordata", "actuator_force")
    """The `MjData` arrays `record` copies each step, for `truth`."""
    panels: tuple[Panel, ...] = ()
    """What `biped-sim run --plot` draws of a run's series, panel by panel."""
    truth_series: tuple[tuple[str, str], ...] = ()
    """The series `truth` returns, in order: (name, "[unit] (shape) meaning"), for the series
    reference; the judge reads these, never the controller."""

    def __init__(
        self,
        scenario: Scenario,
        cutoff_hz: float,
        rate_hz: float,
        scene: tuple[mujoco.MjModel, mujoco.MjData] | None = None,
    ) -> None:
        """The plant of `scenario`; `scene`, an earlier plant's model and data of the same
        scene (floor, payload, hardware, physics), reused: its stepper resets the data."""
        self.scenario = scenario
        self.model, self.data = scene or (model := scene_model(scenario), mujoco.MjData(model))
        hardware = scenario.hardware
        self.sensors = Sensors(
            self.model,
            self.joints,
            self.cells,
            LoadCellNoise(scenario.noise_n, len(self.cells), scenario.seed, scenario.replica),
            LowPass(cutoff_hz, rate_hz, len(self.cells)),
            LoadCellFaults(scenario.faults, self.cells, rate_hz, scenario.seed),
            Encoders(hardware.encoder_counts, rate_hz, len(self.joints)),
            LoadCellADC(
                load_cell_hold(hardware, rate_hz, "scenario"),
                hardware.adc_bits,
                hardware.adc_full_scale_n,
                len(self.cells),
            ),
        )
        self.body_id = self.model.body(ROBOTS[self.kind].body).id
        self.force = np.array(scenario.force_n, dtype=float)
        self.push = push_window(scenario, rate_hz)
        self.forces = periods.Forces(
            self.data.xfrc_applied[self.body_id],
            self.force,
            float(scenario.force_start_s),
            *self.push,
        )
        self.dt = 1.0 / rate_hz  # [s] between recorded rows

    def apply_forces(self, k: int) -> None:
        """Set the external force at the body's CoM for control step `k`: the constant force
        from its start time, plus the push's force in its window (`periods.apply_forces`)."""
        periods.apply_forces(self.forces, k, self.data.time)

    def robot(self, rate_hz: float) -> Robot:
        """What the robot's programmer knows (`describe`)."""
        return describe(self.kind, rate_hz)

    @staticmethod
    def home(model: mujoco.MjModel, data: mujoco.MjData, slope_deg: float, cross: float) -> None:
        """Set `data` to the robot's home pose square to the floor (`model.home_state`)."""
        raise NotImplementedError

    def reset(self) -> None:
        raise NotImplementedError

    def fallen(self) -> bool:
        raise NotImplementedError

    def fall_test(self) -> Any:
        """The fall test's arrays for compiled code (`sim.periods.compiled_fall`); None: the
        plant has no compiled fall test."""
        return None

    def start_recording(self, steps: int) -> None:
        """Preallocate `steps` rows of the raw state: `rows` by name, and `flat`, each array's
        rows (steps, size) beside its `MjData` source, flat (views of the same memory)."""
        sources = [getattr(self.data, name) for name in self.raw]
        self.flat = tuple((np.empty((steps, a.size)), a.reshape(-1)) for a in sources)
        self.rows = {
            name: rows.reshape(steps, *a.shape)
            for name, a, (rows, _) in zip(self.raw, sources, self.flat, strict=True)
        }
        self._sources = [(self.rows[name], a) for name, a in zip(self.raw, sources, strict=True)]

    def record(self, k: int) -> None:
        """Copy this instant's raw state into row `k`."""
        for rows, source in self._sources:
            rows[k] = source

    def truth(self, n: int) -> dict[str, np.ndarray]:
        """The ground-truth series of the first `n` recorded rows."""
        raise NotImplementedError

    def model_summary(self) -> dict[str, float]:
        raise NotImplementedError


def describe(kind: str, rate_hz: float) -> Robot:
    """What the programmer of robot `kind` knows, from its robot-only model (no floor, no
    payload): the motors and their limits, the cells and their positions on the feet, the rate."""
    plant, model = plant_class(kind), load_robot(kind)
    sites = [model.site(model.sensor(c).objid[0]) for c in plant.cells]
    return Robot(
        motors=plant.joints,
        torque_limits=model.actuator_ctrlrange[:, 1].copy(),
        cells=plant.cells,
        cell_positions=np.array([site.pos for site in sites]),
        rate_hz=rate_hz,
        model=model,
    )
