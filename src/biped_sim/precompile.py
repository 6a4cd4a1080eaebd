"""Compiling ahead: short runs that compile every function the shipped scenarios' runs use into
a cache folder (`biped_sim.jit`), which a wheel ships (setup.py), so that its first run compiles
nothing.

    python -m biped_sim.precompile FOLDER
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np

from biped_sim import jit

WARM_UP = (
    ("flat", {"seconds": 0.05}),  # the walk's compiled period
    ("flat", {"seconds": 0.05, "tuning.enabled": True, "noise_n": 1.0}),  # its gain keeping
    ("flat", {"seconds": 0.05, "faults": [{"cell": 0, "kind": "dead"}]}),  # the Python loop
    ("stand", {"seconds": 0.05}),
    ("pendulum", {"seconds": 0.05}),
    ("pendulum", {"seconds": 0.05, "tuning.enabled": True}),
)
"""Short runs that compile what the shipped scenarios' runs use (`main`)."""


def main(argv: list[str] | None = None) -> int:
    """`python -m biped_sim.precompile FOLDER`: compile `WARM_UP`'s functions into
    FOLDER/`cache_key()` (a wheel's `_compiled/`, setup.py); a run then loads them instead of
    compiling."""
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m biped_sim.precompile FOLDER", file=sys.stderr)
        return 2
    os.environ[jit.CACHE_ENV] = str(Path(args[0]) / jit.cache_key())
    jit.cache_root.cache_clear()
    # Only now the compiled modules: numba fixes each function's cache folder when it is defined.
    from biped_sim.run_settings import load_settings
    from biped_sim.sim.run import simulate

    for scenario, overrides in WARM_UP:
        simulate(*load_settings(scenario, overrides)[:2])
    compile_driven()
    print(f"biped_sim.precompile: compiled into {jit.cache_root()}")
    return 0


def compile_driven() -> None:
    """A few periods driven by torques (the Gymnasium environment's step), float32 (its
    action space's) and float64."""
    from biped_sim.run_settings import load_settings
    from biped_sim.sim.periods import Boxed, Recording, observed
    from biped_sim.sim.stepper import Stepper, build

    plant, _, robot = build(*load_settings("flat", {"seconds": 0.01})[:2])
    stepper = Stepper(plant, robot.rate_hz)
    plant.start_recording(0)
    empty = np.empty((0, 0))
    periods = stepper.period_arrays(Recording(np.empty(4), empty, empty, plant.flat, empty))
    if periods is None:
        return
    boxed = Boxed(periods)
    time = observed(boxed, 0)
    for dtype in (np.float32, np.float64):
        time = stepper.step_with(boxed, np.zeros(plant.model.nu, dtype), robot.torque_limits, time)


if __name__ == "__main__":
    raise SystemExit(main())
