"""The public API: load a scenario and a controller, simulate, and write what came out.

    import biped_sim
    scenario = biped_sim.load_scenario("uphill_5deg", seconds=20.0)
    paper = biped_sim.load_controller("walk", {"double_support.balance.kf": -120.0})
    result = biped_sim.simulate(scenario, paper)

Overrides are checked as the CLI's `--set` and flags are, with the same one-line errors
(`ConfigError`). `simulate` takes a controller file's settings or any `Controller` object.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from biped_sim.paths import SCENARIO_DIR
from biped_sim.run_settings import check_scenario, controller_file
from biped_sim.scenario import RUN_FLAGS, Scenario
from biped_sim.settings_files import apply_overrides, read_toml, resolve, validate
from biped_sim.sim.run import RunResult
from biped_sim.sim.run import simulate as _simulate


def load_scenario(
    name_or_path: str | Path, overrides: dict[str, Any] | None = None, **flags: Any
) -> Scenario:
    """A scenario file (a name in `scenarios/` or a path) with dotted-key `overrides` and the
    `run` command's flags as keywords (`seconds=20.0`, `slope=5.0`, `noise=1.0`, or any
    scenario key).

    >>> scenario = biped_sim.load_scenario("flat", {"noise_n": 1.0}, seconds=2.0, slope=3.0)
    >>> scenario.slope_deg, scenario.seconds
    (3.0, 2.0)
    """
    path = resolve(str(name_or_path), SCENARIO_DIR, "scenario")
    changes = dict(overrides or {}) | {RUN_FLAGS.get(k, k): v for k, v in flags.items()}
    scenario: Scenario = validate(
        Scenario, apply_overrides(read_toml(path), changes, str(path)), str(path)
    )
    check_scenario(scenario, str(path))
    return scenario


def load_controller(name_or_path: str | Path, overrides: dict[str, Any] | None = None) -> Any:
    """A controller file (a name in `controllers/` or a path) with dotted-key `overrides`.

    >>> paper = biped_sim.load_controller("walk", {"double_support.balance.kf": -120.0})
    >>> paper.double_support.balance.kf
    -120.0
    """
    return controller_file(str(name_or_path), overrides or {})[0]


def simulate(scenario: Scenario, controller: Any = None, *, progress: bool = False) -> RunResult:
    """Run `scenario` under `controller` (settings from `load_controller`, or any object with
    `reset(robot)` and `step(obs)`; None: the scenario's own controller file).

    >>> result = biped_sim.simulate(biped_sim.load_scenario("flat", seconds=1.0))
    >>> result.outcome, result.series["true_cop"].shape, result.summary.steps
    ('ok', (1000, 2), 1)
    """
    if controller is None:
        controller = load_controller(scenario.controller)
    name = getattr(controller, "type", type(controller).__name__)
    return _simulate(scenario, controller, ("scenario", str(name)), progress=progress)


def write_json(result: RunResult, path: str | Path) -> None:
    """The run's summary as strict JSON (an undefined number is null); `-` for stdout.

    >>> biped_sim.write_json(result, tmp / "run.json")
    """
    from biped_sim.outputs import write_json as write

    write(path, result.summary.as_dict())


def write_rrd(result: RunResult, path: str | Path) -> None:
    """The run as a rerun recording (docs: guide, recordings); `biped-sim rerun FILE` opens it.

    >>> biped_sim.write_rrd(result, tmp / "run.rrd")
    """
    from biped_sim.show.record import write_rrd as write

    assert result.settings is not None
    write(result, path, result.settings)


def plot(result: RunResult, path: str | Path, window_s: tuple[float, float] | None = None) -> None:
    """A PNG of the run's traces (the last 5 s of a long run unless `window_s` says).

    >>> biped_sim.plot(result, tmp / "run.png", window_s=(1.0, 2.0))
    """
    from biped_sim.show.plots import plot_run

    plot_run(result, path, window_s)


def write_video(
    result: RunResult, path: str | Path, fps: float = 25.0, size: tuple[int, int] = (320, 240)
) -> int:
    """The run rendered to a .gif or .mp4 (needs OpenGL: docs: guide, recordings); the frame count.

    >>> biped_sim.write_video(result, tmp / "run.gif", fps=5.0)  # doctest: +SKIP
    10
    """
    from biped_sim.show.video import VideoSettings, check_video
    from biped_sim.show.video import write_video as write

    assert result.settings is not None
    video = VideoSettings(fps, *size)
    check_video(str(path), video, result.settings)
    return write(result, result.settings, path, video)
