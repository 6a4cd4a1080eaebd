"""The control periods compiled (sim.periods): the same numbers as the Python loop, which a
controller without a compiled step, faulty cells and a live viewer still take."""

from __future__ import annotations

import subprocess
import sys
from typing import Any, NamedTuple

import numpy as np
import pytest

from biped_sim.control.walk.controller import WalkBalance
from biped_sim.control.walk.settings import WalkController
from biped_sim.jit import njit
from biped_sim.run_settings import load_settings
from biped_sim.sim.periods import Recording, compiled_step
from biped_sim.sim.run import simulate
from biped_sim.sim.sensing import Observation
from biped_sim.sim.stepper import Stepper, build


class PythonLoop(WalkBalance):
    """The walk with a `step` of its own (the same): it runs the Python loop."""

    def __init__(self, settings: WalkController) -> None:
        super().__init__(settings)
        self.rate_hz, self.filter_cutoff_hz = settings.rate_hz, settings.filter.cutoff_hz

    def step(self, obs: Observation) -> np.ndarray:
        return super().step(obs)


def runs(scenario: str, overrides: dict[str, Any]) -> tuple[Any, Any]:
    settings, controller = load_settings(scenario, overrides)[:2]
    return simulate(settings, controller), simulate(settings, PythonLoop(controller))


@pytest.mark.parametrize(
    "scenario, overrides",
    [
        (  # noise and its replica stream, a push, a constant force, gain keeping, the filters
            "flat",
            {
                "seconds": 3.0,
                "noise_n": 1.0,
                "replica": 1,
                "push.impulse_ns": [0.0, 0.3, 0.0],
                "push.start_s": 1.5,
                "force_n": [0.3, 0.0, 0.0],
                "force_start_s": 1.0,
                "tuning.enabled": True,
                "filter.cutoff_hz": 100.0,
            },
        ),
        (  # the [hardware] keys: geared drives, latency, encoders, sampled cells through an ADC
            "uphill_5deg",
            {
                "seconds": 2.0,
                "hardware.actuators": "geared",
                "hardware.latency_s": 0.002,
                "hardware.encoder_counts": 4096,
                "hardware.load_cell_rate_hz": 500.0,
                "hardware.adc_bits": 12,
                "sagittal.mode": "cop",
                "gravity": "cop",
                "gravity_cop_cutoff_hz": 20.0,
            },
        ),
        ("flat", {"seconds": 3.0, "slope_deg": 25.0}),  # a fall
        ("flat", {"seconds": 2.0, "force_n": [1e12, 0.0, 0.0], "force_start_s": 1.0}),  # diverged
    ],
)
def test_the_compiled_periods_give_the_python_loops_numbers(
    scenario: str, overrides: dict[str, Any]
) -> None:
    compiled, python = runs(scenario, overrides)
    assert compiled.series.keys() == python.series.keys()
    for name, values in compiled.series.items():
        assert np.array_equal(values, python.series[name], equal_nan=True), name
    assert (compiled.outcome, compiled.fell_at_s) == (python.outcome, python.fell_at_s)
    assert compiled.summary.warning == python.summary.warning


def test_only_the_walks_own_step_runs_compiled() -> None:
    """A controller that changes `step` (or `kept`) runs the Python loop; faulty cells too."""
    settings, controller = load_settings("flat", {"seconds": 0.1})[:2]
    faulty = load_settings("flat", {"seconds": 0.1, "faults": [{"cell": 0, "kind": "dead"}]})[0]

    def compiled(scenario: Any, ctrl: Any) -> bool:
        plant, ctrl, _ = build(scenario, ctrl)
        stepper = Stepper(plant, 1000.0)
        plant.start_recording(1)
        empty = (np.empty(1), np.empty((1, 6)), np.empty((1, 8)), plant.flat, np.empty((1, 8)))
        return stepper.compile(ctrl, Recording(*empty)) is not None

    assert compiled(settings, controller)
    assert not compiled(settings, PythonLoop(controller))
    assert not compiled(faulty, controller)


class Hold(NamedTuple):
    """A controller state of a type from outside the package: no torque, ever."""

    period: np.ndarray


@compiled_step(Hold)
@njit
def held(c: Hold, time: float, q: Any, qd: Any, load: Any, u: Any, probe: Any) -> None:
    for i in range(len(u)):
        u[i] = 0.0
    c.period[0] += 1


class Holding:
    def reset(self, robot: Any) -> None:
        self.state = Hold(np.zeros(1, dtype=np.int64))

    def step(self, obs: Observation) -> np.ndarray:
        raise NotImplementedError

    def compiled_state(self) -> Hold:
        return self.state


def test_a_compiled_step_of_ones_own_runs_and_leaves_the_packages_cache_readable() -> None:
    """A state type from outside the package runs compiled but uncached: the package's cache
    index never names it, so the next process reads the index without importing this module."""
    ctrl = Holding()
    result = simulate(load_settings("flat", {"seconds": 0.3})[0], ctrl)
    assert result.outcome in ("ok", "fell") and ctrl.state.period[0] == len(result.series["time"])
    code = (
        "import biped_sim; print(biped_sim.simulate(biped_sim.load_scenario('flat', "
        "seconds=0.01), biped_sim.load_controller('walk')).outcome)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stderr[-2000:]
