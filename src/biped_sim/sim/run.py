"""A run: the stepper's control periods (`sim.stepper`) recorded, and the run summarised."""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from biped_sim.robots import robot_judge
from biped_sim.scenario import Scenario
from biped_sim.sim.controller import Probe
from biped_sim.sim.controller import probes as probes_of
from biped_sim.sim.model import physics_of
from biped_sim.sim.periods import Recording
from biped_sim.sim.plant import Plant
from biped_sim.sim.stepper import Stepper, build
from biped_sim.sim.summary import Summary

OUTCOMES = {
    "ok": "ran its whole time without falling (and, where the scenario asks, settled)",
    "fell": "the torso (biped) or body (pendulum) fell, or the pendulum's foot tipped",
    "diverged": "MuJoCo warned (a bad qpos, qvel, qacc or control, a full contact buffer)",
    "unsettled": "ran its whole time but was still moving where the scenario asks it to settle",
}
"""What each outcome word means; one meaning each, whatever controller ran."""
RECORDED = {
    "time": "[s] (n,) the robot's clock at each control period",
    "ctrl": "[N m] (n, motors) the torques applied, clipped to the limits, in `Robot.motors` order",
    "load": "[N] (n, cells) the load cells as the controller read them (noise, faults, filter)",
}
"""The series every run records, whatever the robot and the controller, with their meaning."""


@dataclass
class RunResult:
    """A finished (or fallen) run: its outcome, the recorded series and the summary."""

    scenario: str
    controller: str
    outcome: str  # see OUTCOMES
    fell_at_s: float | None
    series: dict[str, np.ndarray]
    summary: Summary = field(init=False)  # set by `summarise`
    settings: Scenario | None = None  # what was simulated

    @property
    def success(self) -> bool:
        """The run met its scenario's success criterion."""
        return self.summary.success


CHUNK = 100
"""Control periods per call of the compiled loop (`Stepper.run`), and per progress bar step."""

Monitor = Callable[[dict[str, np.ndarray]], None]
"""Receives the latest recorded row of every series (a live viewer)."""


def simulate(
    scenario: Scenario,
    controller: Any,
    names: tuple[str, str] = ("", ""),
    progress: bool = False,
    monitor: tuple[Monitor, float] | None = None,
) -> RunResult:
    """Run `scenario` under `controller` settings; a fall or divergence ends the run early.

    `monitor` (callback, rate [Hz]) is sent the latest row at that rate while the run goes."""
    plant, ctrl, robot = build(scenario, controller)
    rate_hz, spec = robot.rate_hz, probes_of(ctrl)
    stepper = Stepper(plant, rate_hz)
    nsteps = math.ceil(scenario.seconds * rate_hz)
    plant.start_recording(nsteps)
    recording = preallocated(plant, nsteps, spec)  # the plant's raw rows made just above
    buffers = dict(
        zip(RECORDED, (recording.times, recording.applied, recording.loads), strict=True)
    )
    watch, every = (None, 0) if monitor is None else (monitor[0], round(rate_hz / monitor[1]))
    wall0 = time.perf_counter()
    bar = progress_bar(nsteps, rate_hz, names) if progress else None
    notice = compiling_notice(bar)
    fast = stepper.compile(ctrl, recording) if watch is None else None
    if fast is None:
        first = wall0
        shown = None if watch is None else (watch, every, buffers, spec)
        k = python_loop(stepper, ctrl, recording, nsteps, shown, (bar, notice))
    else:
        k, first = run_compiled(stepper, fast, nsteps, bar, notice, wall0)
    close(bar, notice)
    n = k + 1
    series = run_series(buffers, recording.probes, spec, slice(0, n)) | plant.truth(n)
    result = RunResult(
        names[0], names[1], stepper.outcome, stepper.fell_at, series, settings=scenario
    )
    result.summary = summarise(scenario, plant, result, time.perf_counter() - wall0, first - wall0)
    result.summary.warning = stepper.warning
    return result


def preallocated(plant: Plant, nsteps: int, spec: tuple[Probe, ...]) -> Recording:
    """The run's rows, filled in place each control period: the time, the applied torques, the
    sensed loads, the plant's raw state and the controller's probes."""
    return Recording(
        np.empty(nsteps),
        np.empty((nsteps, plant.model.nu)),
        np.empty((nsteps, len(plant.cells))),
        plant.flat,
        np.empty((nsteps, sum(max(1, p.width) for p in spec))),
    )


def python_loop(
    stepper: Stepper,
    ctrl: Any,
    recording: Recording,
    nsteps: int,
    shown: tuple[Monitor, int, dict[str, np.ndarray], tuple[Probe, ...]] | None,
    progress: tuple[Any, Any],
) -> int:
    """The periods in Python (a controller with no compiled step, a faulty cell, or a live
    viewer sent every `shown`'s rows): returns the last period run."""
    plant, data, (bar, notice) = stepper.plant, stepper.plant.data, progress
    probe = getattr(ctrl, "probe", None) if recording.probes.shape[1] else None
    forces_out = data.actuator_force  # a view, read in place
    k = -1
    for k in range(nsteps):
        obs = stepper.observe()
        u = stepper.act(ctrl.step(obs))
        recording.times[k] = data.time
        recording.applied[k] = forces_out if k else u
        recording.loads[k] = obs.load
        plant.record(k)
        if probe is not None:
            recording.probes[k] = probe()
        if shown is not None and k % shown[1] == 0:
            watch, _, buffers, spec = shown
            row = slice(k, k + 1)
            watch(
                run_series(buffers, recording.probes, spec, row) | {"qpos": plant.rows["qpos"][row]}
            )
        if stepper.advance() != "ok":
            break
        if bar is not None and k % CHUNK == 0:
            if k == 0:
                compiled(bar, notice, 0.0)
            bar.update(min(CHUNK, nsteps - k))
    return k


def run_compiled(
    stepper: Stepper, fast: Any, nsteps: int, bar: Any, notice: Any, wall0: float
) -> tuple[int, float]:
    """`nsteps` periods in compiled code (`Stepper.run`), `CHUNK` a call (the first alone,
    which may compile); returns the last one run and the clock (`time.perf_counter`, as
    `wall0`, the run's start) when the first was done."""
    start = k = 0
    first = wall0
    while start < nsteps and stepper.outcome == "ok":
        stop = min(nsteps, start + (CHUNK if start else 1))
        k = stepper.run(fast, start, stop)
        if not start:
            first = time.perf_counter()
            if bar is not None:
                compiled(bar, notice, first - wall0)
        if bar is not None:
            bar.update(stop - start)
        start = stop
    return k, first


def progress_bar(periods: int, rate_hz: float, names: tuple[str, str]) -> Any:
    """A progress bar in simulated seconds, counting control periods (whole numbers: its count
    ends at its total exactly)."""
    from tqdm import tqdm

    return tqdm(
        total=periods,
        unit_scale=1.0 / rate_hz,
        desc=scenario_label(names),
        unit="sim s",
        bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}<{remaining}{postfix}]",
        leave=False,
    )


COMPILING = "compiling the controllers: once, then cached"
"""What the progress bar says while the first control step waits for numba (a fresh install, or
a changed source)."""


NOTICE_S = 1.0
"""[s] a first control step that takes longer waited for numba: the bar says so, and the run's
`compile_s` counts it."""


def compiling_notice(bar: Any) -> threading.Timer | None:
    """A timer that tells the progress bar `COMPILING` if the first control step takes over
    NOTICE_S (cancelled once it is done)."""
    if bar is None:
        return None
    timer = threading.Timer(NOTICE_S, bar.set_postfix_str, (COMPILING,))
    timer.daemon = True
    timer.start()
    return timer


def close(bar: Any, notice: threading.Timer | None) -> None:
    """The run is over (also where it ended in its first step): no notice, the bar closed."""
    if bar is not None:
        compiled(bar, notice, 0.0)
        bar.close()


def compiled(bar: Any, notice: threading.Timer | None, waited_s: float) -> None:
    """The first control step is done, after `waited_s`: no `COMPILING` notice (cancelled, or
    cleared); if it waited for numba, a line saying how long above the bar, and the bar's clock
    restarted, so that its rate and time left are the run's."""
    if notice is not None:
        notice.cancel()
    bar.set_postfix_str("")
    if waited_s > NOTICE_S:
        bar.write(f"compiled the controllers in {waited_s:.1f} s (once, then cached)")
        bar.reset(total=bar.total)


def split_columns(rows: np.ndarray, spec: tuple[Probe, ...]) -> dict[str, np.ndarray]:
    """Named series from the columns of `rows`, in `spec`'s order: (name, width, type), a width
    of 0 for a scalar series."""
    out: dict[str, np.ndarray] = {}
    col = 0
    for name, width, kind, _ in spec:
        block = rows[:, col : col + max(1, width)]
        out[name] = (block if width else block[:, 0]).astype(kind)
        col += max(1, width)
    return out


def run_series(
    buffers: dict[str, np.ndarray],
    probes: np.ndarray,
    spec: tuple[Probe, ...],
    rows: slice,
) -> dict[str, np.ndarray]:
    """The series of the run loop's buffers and the controller's probes (`spec`) over `rows`."""
    return {name: values[rows] for name, values in buffers.items()} | split_columns(
        probes[rows], spec
    )


def scenario_label(names: tuple[str, str]) -> str:
    return f"{names[0]} / {names[1]}" if any(names) else "run"


def summarise(
    scenario: Scenario, plant: Plant, result: RunResult, wall_s: float, first_s: float = 0.0
) -> Summary:
    """The run's summary: what was simulated, the outcome and timings (the first control step's
    `first_s` as `compile_s` where it waited for numba), extended by its robot's judge
    (`robots.robot_judge`), and the parts of the success criterion it missed."""
    common: dict[str, Any] = {
        "scenario": result.scenario,
        "controller": result.controller,
        "model_kind": scenario.model,
        "slope_deg": scenario.slope_deg,
        "cross_slope_deg": scenario.cross_slope_deg,
        "force_n": list(scenario.force_n),
        "noise_n": scenario.noise_n,
        "seed": scenario.seed,
        "replica": scenario.replica,
        "sim_s": (result.fell_at_s or 0.0) if result.outcome == "diverged" else plant.data.time,
        "wall_s": wall_s,
        "compile_s": first_s if first_s > NOTICE_S else 0.0,
        "physics_s": plant.data.timer[mujoco.mjtTimer.mjTIMER_STEP].duration,  # inside mj_step
        "outcome": result.outcome,
        "fell_at_s": result.fell_at_s,
        "model": plant.model_summary(),
        "physics": physics_of(plant.model),
        "hardware": scenario.hardware.model_dump(),
    }
    summary = robot_judge(scenario.model).judge(scenario, plant, result, common)
    ok = summary.outcome == "ok"
    summary.unmet = summary.missed(scenario.success) if ok else [summary.outcome]
    summary.success = not summary.unmet
    return summary
