"""The one stepper: a run's control periods as the real robot lives them, used by `simulate`,
the viewer and the Gymnasium environment alike. Each period: `observe` (the scenario's force and
push applied, the sensors read), `act` (the motors' command), `advance` (the physics, then the
judge's outcome: the fall test and MuJoCo's divergence check). `compile` and `run` do the same
periods in compiled code (`sim.periods`), where the controller and the plant provide it."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from biped_sim.control.registry import make
from biped_sim.robots import plant_class
from biped_sim.scenario import Scenario
from biped_sim.scenario import substeps as physics_substeps
from biped_sim.sim import native
from biped_sim.sim.controller import Controller, Robot
from biped_sim.sim.periods import (
    DIVERGED,
    FALLS,
    FELL,
    STEPS,
    Boxed,
    PeriodArrays,
    Recording,
    driven,
    periods_function,
    sensing_of,
)
from biped_sim.sim.plant import Plant
from biped_sim.sim.sensing import Observation

DEFAULT_RATE_HZ = 1000.0  # [Hz] a controller object's control rate when it states none


class Stepper:
    """A plant reset to its home pose, stepped a control period at a time; `outcome` is "ok"
    until the plant falls or MuJoCo diverges (`fell_at`, the moment; `warning`, MuJoCo's)."""

    def __init__(self, plant: Plant, rate_hz: float) -> None:
        self.plant, self.data, self.rate_hz = plant, plant.data, rate_hz
        plant.reset()
        self.nsub = substeps(plant, rate_hz)
        self.k = 0  # the control period
        self.outcome = "ok"
        self.fell_at: float | None = None
        self.warning: dict[str, Any] | None = None

    def observe(self) -> Observation:
        """The sensors now, after this period's external force and push are set."""
        self.plant.apply_forces(self.k)
        return self.plant.sensors.observe(self.data)

    def act(self, u: np.ndarray) -> np.ndarray:
        """Command the motors' torques [N m] for this period."""
        self.data.ctrl[:] = u
        return u

    def advance(self) -> str:
        """One control period of physics and the outcome it leaves the run in: "ok", "diverged"
        (MuJoCo warned; it has reset the state) or "fell" (the plant's fall test)."""
        start = self.data.time
        mujoco.mj_step(self.plant.model, self.data, self.nsub)
        self.k += 1
        if any(self.data.warning.number.tolist()):  # a list: numpy's any() costs 1 us more
            self.outcome, self.fell_at = "diverged", start
            self.warning = mujoco_warning(self.data, start)
        elif self.plant.fallen():
            self.outcome, self.fell_at = "fell", self.data.time
        return self.outcome

    def compile(
        self, controller: Controller, recording: Recording
    ) -> tuple[PeriodArrays, Any] | None:
        """The compiled periods' arrays (`period_arrays`) and the controller's state for `run`; None
        where the controller's state has no compiled step (`sim.periods`): the Python loop."""
        state_of = getattr(controller, "compiled_state", None)
        state = state_of() if state_of else None
        if type(state) not in STEPS:
            return None
        p = self.period_arrays(recording)
        return None if p is None else (p, state)

    def period_arrays(self, recording: Recording) -> PeriodArrays | None:
        """The arrays of compiled periods, filling `recording` (one row a period, for as many
        periods as it has rows); None where the plant's fall test has no compiled form
        (`sim.periods.compiled_fall`) or a cell is faulty."""
        plant, data = self.plant, self.data
        test = plant.fall_test()
        if type(test) not in FALLS:
            return None
        sensing = sensing_of(plant.sensors, data, len(recording.times))
        if sensing is None:
            return None
        at = native.address(data)
        return PeriodArrays(
            native.functions(),
            native.address(plant.model),
            at,
            at + native.time_offset(),
            self.nsub,
            plant.forces,
            sensing,
            data.ctrl,
            data.actuator_force,
            data.warning.number,
            test,
            recording,
            np.empty(len(sensing.q_adr)),
            np.empty(len(sensing.q_adr)),
            np.empty(len(sensing.cell_adr)),
            np.empty(plant.model.nu),
        )

    def run(self, compiled: tuple[PeriodArrays, Any], start: int, stop: int) -> int:
        """Control periods `start` to `stop` (exclusive) in compiled code (`compile`), each as
        `observe`, `act`, `advance` and the recorded row; returns the last one run (where the
        outcome left "ok", the run ends)."""
        p, state = compiled
        k, status = periods_function(state)(p, state, start, stop)
        self.k = k + 1
        self.judged(status, float(p.recording.times[k]))
        return int(k)

    def step_with(
        self, boxed: Boxed, torques: np.ndarray, limits: np.ndarray, start: float
    ) -> float:
        """`act` (`torques` clipped to +-`limits`), `advance` and the next `observe`, compiled
        (`sim.periods.driven`, on the `period_arrays` `boxed` holds), the period having begun at
        `start` [s]; returns the next observation's time."""
        status, time = driven(boxed, self.k, torques, limits)
        self.k += 1
        self.judged(status, start)
        return float(time)

    def judged(self, status: int, start: float) -> None:
        """The outcome of a compiled period (`sim.periods`' status) begun at `start` [s]."""
        if status == DIVERGED:
            self.outcome, self.fell_at = "diverged", start
            self.warning = mujoco_warning(self.data, start)
        elif status == FELL:
            self.outcome, self.fell_at = "fell", self.data.time


def build(scenario: Scenario, controller: Any) -> tuple[Plant, Controller, Robot]:
    """The plant of the scenario's model, the controller (from a controller file's settings,
    through the registry, or a `Controller` object as it is) reset for the robot it runs."""
    ctrl = controller if isinstance(controller, Controller) else make(controller)
    settings = None if ctrl is controller else controller
    rate_hz = float(getattr(settings or ctrl, "rate_hz", DEFAULT_RATE_HZ))
    if settings is None:
        cutoff_hz = getattr(ctrl, "filter_cutoff_hz", 0.0)
    else:  # a registered type's settings may leave the filter out: off
        cutoff_hz = getattr(getattr(settings, "filter", None), "cutoff_hz", 0.0)
    plant = plant_class(scenario.model)(scenario, cutoff_hz, rate_hz)
    robot = plant.robot(rate_hz)
    ctrl.reset(robot)
    return plant, ctrl, robot


def substeps(plant: Plant, rate_hz: float) -> int:
    """Physics steps per control period (`settings.substeps`)."""
    return physics_substeps(float(plant.model.opt.timestep), rate_hz, "scenario")


def mujoco_warning(data: mujoco.MjData, start_s: float) -> dict[str, Any]:
    """The first MuJoCo warning that fired: its `mjtWarning` name, MuJoCo's text, and the start
    of the control step [s] in which it fired."""
    kind = int(np.flatnonzero(data.warning.number)[0])
    return {
        "kind": mujoco.mjtWarning(kind).name,
        "text": mujoco.mju_warningText(kind, int(data.warning.lastinfo[kind])),
        "at_s": start_s,
    }
