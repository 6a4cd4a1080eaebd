"""Where the shipped files are: robots, scenarios, controllers, sweep and tune specs, package data.

They are read where the package is: the same folders in a checkout (`scenarios/` and the rest at
the top of the repository link to them), an editable install and a wheel. MuJoCo reads a model by
its path and finds its `<include>`s beside it, so the package must be files on disk, as pip
installs it (not a zip).
"""

from importlib import resources
from pathlib import Path

_PACKAGE = resources.files("biped_sim")
if not isinstance(_PACKAGE, Path):  # how the package was imported, not a bad argument's type
    raise ImportError(f"biped_sim: expected files on disk (got {_PACKAGE})")  # noqa: TRY004
ROOT = _PACKAGE  # the package's folder: robots/, scenarios/, controllers/, sweeps/
SCENARIO_DIR = ROOT / "scenarios"
CONTROLLER_DIR = ROOT / "controllers"
ROBOT_DIR = ROOT / "robots"  # a folder per robot: its MJCF, scene, README, plant and judge
SWEEP_DIR = ROOT / "sweeps"
TUNE_DIR = ROOT / "tunes"  # tune specs (`biped-sim tune`)
