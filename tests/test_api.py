"""The public API and the one controller interface: the README's snippet, a controller object of
one's own, controller files that name code, the registry."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pages
import pytest

import biped_sim
from biped_sim.cli import main
from biped_sim.run_settings import load_settings

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "cop_stepper.toml"


def python_block(page: Path, after: str) -> str:
    """The first ```python block after `after` on `page`, as it is written there."""
    text = page.read_text()
    return text[text.index(after) :].split("```python\n", 1)[1].split("```", 1)[0]


@pytest.mark.slow
def test_the_guides_snippet_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The guide's Python example (docs/guide/controllers.md), as it is written there."""
    snippet = python_block(pages.DOCS / "guide" / "controllers.md", "# Python")
    monkeypatch.chdir(tmp_path)
    names: dict[str, Any] = {}
    exec(snippet, names)  # noqa: S102 (the page's own code)
    scenario, paper, result = names["scenario"], names["paper"], names["result"]
    assert scenario.slope_deg == 5.0 and paper.double_support.balance.kf == -120.0
    assert result.outcome == "ok" and result.success is result.summary.success
    assert result.summary.steps > 15 and len(result.series["time"]) == 20000
    assert (tmp_path / "walk.json").is_file() and (tmp_path / "walk.png").is_file()


def test_the_readmes_controller_runs_as_it_says(capsys: pytest.CaptureFixture[str]) -> None:
    """The README's controller of one's own, whole and at most ~15 lines of class: it stands the
    5 s and does not walk, as its comment says."""
    snippet = python_block(pages.README, "**Plug in a controller of your own**")
    body = snippet.split("class ", 1)[1].split("\n\n\n", 1)[0]
    assert len(body.splitlines()) <= 15
    exec(snippet, {})  # noqa: S102 (the README's own code)
    printed = capsys.readouterr().out.split()
    said = snippet.split("# ", 1)[1].split(":")[0].split()  # after the print: "ok False 0"
    assert printed == said == ["ok", "False", "0"]


def test_a_result_is_written_from_python(tmp_path: Path) -> None:
    result = biped_sim.simulate(biped_sim.load_scenario("flat", seconds=1.0))
    biped_sim.write_json(result, tmp_path / "run.json")
    biped_sim.write_rrd(result, tmp_path / "run.rrd")
    biped_sim.plot(result, tmp_path / "run.png")
    text = (tmp_path / "run.json").read_text()
    assert json.loads(text)["outcome"] == "ok" and "NaN" not in text
    assert (tmp_path / "run.rrd").stat().st_size > 0 and (tmp_path / "run.png").stat().st_size > 0


def test_overrides_are_checked_as_the_clis_set_is(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(biped_sim.ConfigError) as api:
        biped_sim.load_controller("walk", {"double_support.balance.kf": "stiff"})
    assert main(["run", "flat", "--set", "double_support.balance.kf=stiff"]) == 2
    assert str(api.value) in capsys.readouterr().err
    with pytest.raises(biped_sim.ConfigError, match="slope_deg"):
        biped_sim.load_scenario("flat", slope=90.0)


class Still:
    """A controller of one's own: every motor at zero torque; it records the load sum."""

    probes = (("load_sum", 0, float),)

    def reset(self, robot: biped_sim.Robot) -> None:
        self.robot, self.total = robot, 0.0

    def step(self, obs: biped_sim.Observation) -> np.ndarray:
        assert len(obs.q) == len(obs.qd) == len(self.robot.motors)
        self.total = float(obs.load.sum())
        return np.zeros(len(self.robot.motors))

    def probe(self) -> tuple[float, ...]:
        return (self.total,)


def test_any_object_with_the_interface_runs_and_is_judged_as_the_papers() -> None:
    still = Still()
    result = biped_sim.simulate(biped_sim.load_scenario("flat", seconds=2.0), still)
    robot = still.robot
    assert robot.motors == biped_sim.robots.biped.MOTORS and robot.rate_hz == 1000.0
    assert robot.torque_limits.tolist() == [4.0, 4.0, 4.0, 4.0, 8.0, 8.0]
    assert robot.cell_positions.shape == (8, 3)
    assert mujoco.mjtGeom.mjGEOM_PLANE not in robot.model.geom_type  # the robot alone, no floor
    assert "load_sum" in result.series and result.summary.unmet[0] in ("fell", "no steps")
    assert not result.success


def test_a_controller_file_that_names_code_runs_from_the_cli_and_the_api(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["run", "flat", "--controller", str(EXAMPLE), "--seconds", "2", "--quiet"]) == 1
    assert "cop_stepper" in capsys.readouterr().out
    settings = biped_sim.load_controller(EXAMPLE, {"params.k_cop": 10.0})
    assert settings.type == "python" and settings.params["k_cop"] == 10.0
    result = biped_sim.simulate(biped_sim.load_scenario("flat", seconds=1.0), settings)
    assert "cop_y" in result.series and result.outcome == "ok"


@pytest.mark.parametrize(
    "spec, expected",
    [
        ("nosuch.py:Thing", "class: no such file"),
        ("cop_stepper.py:Nothing", "has no class Nothing"),
        ("json:nothing", "json has no class nothing"),
        ("no_such_module_here:X", "cannot import no_such_module_here (ModuleNotFoundError"),
        ("Thing", "expected 'module:Class' or 'file.py:Class'"),
    ],
)
def test_code_that_cannot_be_found_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], spec: str, expected: str
) -> None:
    (tmp_path / "cop_stepper.py").write_text(EXAMPLE.with_suffix(".py").read_text())
    toml = tmp_path / "mine.toml"
    toml.write_text(f'type = "python"\nclass = "{spec}"\n')
    assert main(["run", "flat", "--controller", str(toml), "--seconds", "1", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert expected in err and str(toml) in err and len(err.splitlines()) == 1


def test_a_controller_file_on_a_base_is_the_base_with_its_keys_set(tmp_path: Path) -> None:
    (tmp_path / "sub").mkdir()
    mine, theirs = tmp_path / "mine.toml", tmp_path / "sub" / "theirs.toml"
    mine.write_text('base = "walk"\n[sagittal]\nmode = "cop"\n[double_support]\nswitch_m = 0.03\n')
    theirs.write_text('base = "../mine.toml"\nrate_hz = 500.0\n')  # a path from its folder
    expected = biped_sim.load_controller(
        "walk", {"sagittal.mode": "cop", "double_support.switch_m": 0.03, "rate_hz": 500.0}
    )
    assert biped_sim.load_controller(theirs) == expected
    assert biped_sim.load_controller(mine, {"rate_hz": 500.0}) == expected


@pytest.mark.parametrize(
    "text, expected",
    [
        ('base = "nope"\n', "mine.toml: base: nope: no such controller file"),
        ("base = 3\n", "mine.toml: base: expected a controller's name or path (got 3)"),
        ('base = "mine.toml"\n', "mine.toml: base: expected no cycle of base files"),
        ('base = "walk"\n[sagittal]\nmode = "up"\n', "mine.toml: sagittal.mode: "),
    ],
)
def test_a_bad_base_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, expected: str
) -> None:
    (tmp_path / "mine.toml").write_text(text)
    argv = ["run", "flat", "--controller", str(tmp_path / "mine.toml"), "--seconds", "1"]
    assert main([*argv, "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert expected in err and len(err.splitlines()) == 1, err


def test_the_papers_controllers_are_found_by_their_type() -> None:
    assert {"pendulum", "stand", "walk", "python"} <= set(biped_sim.REGISTRY)


class Limp:
    """A controller type of one's own: zero torque on every motor."""

    def __init__(self, settings: Any) -> None:
        self.settings = settings

    def reset(self, robot: biped_sim.Robot) -> None:
        self.n = len(robot.motors)

    def step(self, obs: biped_sim.Observation) -> np.ndarray:
        return np.zeros(self.n)


def test_a_type_of_ones_own_registers_its_schema_and_factory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from typing import Literal

    from pydantic import BaseModel, ConfigDict

    class LimpSettings(BaseModel):
        model_config = ConfigDict(extra="forbid")
        type: Literal["limp"]
        rate_hz: float = 500.0

    monkeypatch.setitem(biped_sim.REGISTRY, "walk", biped_sim.REGISTRY["walk"])  # restored after
    biped_sim.register("limp", LimpSettings, robots=("biped",))(Limp)
    try:
        path = tmp_path / "limp.toml"
        path.write_text('type = "limp"\nrate_hz = 250.0\n')
        result = biped_sim.simulate(
            biped_sim.load_scenario("flat", seconds=0.5), biped_sim.load_controller(str(path))
        )
        assert result.summary.outcome in ("ok", "fell")
        path.write_text('type = "limp"\ngain = 1.0\n')
        with pytest.raises(biped_sim.ConfigError, match="limp.toml: gain: unknown key"):
            biped_sim.load_controller(str(path))
        path.write_text('type = "limp"\n')
        with pytest.raises(biped_sim.ConfigError, match="type: expected 'pendulum' or 'python'"):
            load_settings("pendulum", {}, str(path))
    finally:
        del biped_sim.REGISTRY["limp"]


def test_a_sweep_ranges_over_controllers_side_by_side(tmp_path: Path) -> None:
    spec = tmp_path / "two.toml"
    spec.write_text(
        f'scenario = "flat"\nseconds = 1.0\n[grid]\ncontroller = ["walk", "{EXAMPLE}"]\n'
        "slope = [0.0, 5.0]\n"
    )
    out, png = tmp_path / "out", tmp_path / "two.png"
    args = ["sweep", str(spec), "--out", str(out), "--workers", "1", "--quiet", "--plot", str(png)]
    assert main([*args, "--axes", "slope,controller"]) == 0
    assert main([*args, "--axes", "slope,slope"]) == 2  # two different parameters
    rows = (out / "two.csv").read_text().splitlines()
    assert len(rows) == 5 and sum("cop_stepper" in r for r in rows) == 2 and png.stat().st_size
    assert rows[0].split(",")[:3] == ["scenario", "controller", "slope"]  # the controller once


class SlowFirstStep:
    """A controller whose first step waits, as the first run's compiling does."""

    def reset(self, robot: biped_sim.Robot) -> None:
        self.n, self.first = len(robot.motors), True

    def step(self, obs: biped_sim.Observation) -> np.ndarray:
        if self.first:
            time.sleep(1.5)
            self.first = False
        return np.zeros(self.n)


def test_a_first_step_that_waits_is_said_to_be_compiling(
    capsys: pytest.CaptureFixture[str],
) -> None:
    scenario = biped_sim.load_scenario("pendulum", seconds=0.05)
    biped_sim.simulate(scenario, SlowFirstStep(), progress=True)
    assert "compiling the controllers" in capsys.readouterr().err
