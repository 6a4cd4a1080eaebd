"""Installable: a wheel built from the project carries the models, scenarios, controllers and sweep
specs, and runs them from any folder once installed (not editable); user files by path still work.

`.ci/run` also installs the wheel, with its dependencies, in a fresh venv and runs it there.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from biped_sim import paths

pytestmark = (
    pytest.mark.slow
)  # the whole suite runs it; the quick tier (-m "not slow") leaves it out

PROJECT = Path(__file__).resolve().parents[1]
PACKAGE = PROJECT / "src" / "biped_sim"
DATA = ("robots", "scenarios", "controllers", "sweeps", "examples")
WHEEL_ENV = "BIPED_SIM_WHEEL"


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The wheel, built from a copy of the project's sources (so no stale `build/` leaks in);
    `BIPED_SIM_WHEEL`, where `.ci/run` has built it so already, is that wheel."""
    if os.environ.get(WHEEL_ENV):
        return Path(os.environ[WHEEL_ENV])
    tree = tmp_path_factory.mktemp("project")
    for name in ("pyproject.toml", "setup.py", "README.md"):
        shutil.copy(PROJECT / name, tree)
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", "_compiled")
    shutil.copytree(PROJECT / "src", tree / "src", ignore=ignore)
    out = tmp_path_factory.mktemp("dist")
    pip = [sys.executable, "-m", "pip", "-q", "--disable-pip-version-check"]
    subprocess.run([*pip, "wheel", str(tree), "--no-deps", "-w", str(out)], check=True)
    (built,) = out.glob("*.whl")
    return built


@pytest.fixture(scope="module")
def installed(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The wheel unpacked by pip into a folder of its own (its dependencies: this environment's)."""
    target = tmp_path_factory.mktemp("site")
    pip = [sys.executable, "-m", "pip", "-q", "--disable-pip-version-check"]
    subprocess.run([*pip, "install", "--no-deps", "--target", str(target), str(wheel)], check=True)
    return target


def shipped() -> set[str]:
    """The data files in the source tree, as paths inside the package."""
    return {
        p.relative_to(PACKAGE).as_posix()
        for folder in DATA
        for p in (PACKAGE / folder).rglob("*")
        if p.is_file() and "__pycache__" not in p.parts
    }


def test_the_wheel_holds_every_shipped_file(wheel: Path) -> None:
    with zipfile.ZipFile(wheel) as z:
        inside = {n.removeprefix("biped_sim/") for n in z.namelist()}
    data = {n for n in inside if n.split("/")[0] in DATA}
    assert data == shipped()
    for name in ("scenarios/flat.toml", "robots/biped/biped.xml", "robots/biped/scene.xml"):
        assert name in data
    assert {"controllers/walk.toml", "sweeps/faults.toml", "py.typed"} <= inside


def test_the_top_level_folders_are_the_packages() -> None:
    """The README's `scenarios/` and the rest are the files the package (editable here) reads;
    `models/` holds the robots' folders (`robots/` in the package)."""
    tops = ("models", "scenarios", "controllers", "sweeps", "examples")
    for top, folder, directory in zip(
        tops,
        DATA,
        (
            paths.ROBOT_DIR,
            paths.SCENARIO_DIR,
            paths.CONTROLLER_DIR,
            paths.SWEEP_DIR,
            paths.ROOT / "examples",
        ),
        strict=True,
    ):
        assert (PROJECT / top).resolve() == directory.resolve() == PACKAGE / folder


def run_installed(site: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    """`biped-sim ARGS` from `cwd`, with the package imported from `site` alone."""
    code = "import sys, biped_sim.cli as c; print(c.__file__); sys.exit(c.main(sys.argv[1:]))"
    env = {**os.environ, "PYTHONPATH": str(site)}
    return subprocess.run(
        [sys.executable, "-c", code, *args],
        cwd=cwd,
        env=env,
        check=False,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_the_installed_wheel_runs_shipped_and_user_scenarios(
    installed: Path, tmp_path: Path
) -> None:
    proc = run_installed(installed, tmp_path, "run", "pendulum", "--seconds", "1", "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert Path(proc.stdout.splitlines()[0]).is_relative_to(installed)
    # The biped's scene includes the robot file beside it; a 1 s walk misses the walking criterion.
    proc = run_installed(installed, tmp_path, "run", "flat", "--seconds", "1", "--quiet")
    assert proc.returncode in (0, 1) and "Traceback" not in proc.stderr, proc.stderr
    assert "flat / walk:" in proc.stdout
    # A user's files, by paths relative to the current folder, beside the shipped ones.
    (tmp_path / "mine").mkdir()
    shutil.copy(PACKAGE / "controllers" / "pendulum.toml", tmp_path / "mine" / "soft.toml")
    (tmp_path / "mine" / "lean.toml").write_text(
        'model = "pendulum"\ncontroller = "mine/soft.toml"\nseconds = 0.5\nslope_deg = 2.0\n'
    )
    proc = run_installed(installed, tmp_path, "run", "mine/lean.toml", "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[1].startswith("lean / soft: slope +2.0 deg, ok")
    # The example controller, shipped; the shipped spec finds it from here (a path from its
    # folder): the spec's every run is checked, then the --axes asked for are refused.
    example = installed / "biped_sim" / "examples" / "cop_stepper.toml"
    flags = ["--controller", str(example), "--seconds", "1", "--quiet"]
    proc = run_installed(installed, tmp_path, "run", "flat", *flags)
    assert proc.returncode == 1 and "flat / cop_stepper: slope +0.0 deg, ok" in proc.stdout
    flags = ["--plot", "m.png", "--axes", "slope,seed"]
    proc = run_installed(installed, tmp_path, "sweep", "compare_controllers", *flags)
    assert proc.returncode == 2 and proc.stderr == (
        "biped-sim: error: --axes: slope,seed: expected two of the swept parameters controller, "
        "slope, noise\n"
    )
