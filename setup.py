"""setuptools' build with one step more: a wheel ships the compiled functions a run needs
(`biped_sim.jit`, `python -m biped_sim.precompile`), compiled while it builds where the build can
import the package's dependencies (`pip wheel --no-build-isolation`); elsewhere it says so and
ships none, and the first run compiles them."""

import os
import subprocess
import sys
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildPy(build_py):
    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return
        lib = Path(self.build_lib)
        # no __pycache__ of the compile's own imports in the wheel
        env = {**os.environ, "PYTHONPATH": str(lib), "PYTHONDONTWRITEBYTECODE": "1"}
        probe = [sys.executable, "-c", "import mujoco, numba, pydantic, scipy"]
        if subprocess.run(probe, check=False, env=env, capture_output=True).returncode:
            print("biped_sim: no compiled functions shipped (the build lacks the dependencies)")
            return
        compile_ = [sys.executable, "-m", "biped_sim.precompile", str(lib / "biped_sim" / "_compiled")]
        subprocess.run(compile_, check=True, env=env)


setup(cmdclass={"build_py": BuildPy})
