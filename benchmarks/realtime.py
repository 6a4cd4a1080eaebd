"""Benchmark: how fast each scenario runs, as ratios (no thresholds; run it, read it).

    python benchmarks/realtime.py [--seconds 10]

Prints, per scenario, the real-time factor (simulated s per wall s) and the cost of one control
step relative to the bare physics it drives (mj_step with the same substeps, no controller,
sensing or recording): the overhead ratio of the package's Python around MuJoCo.
"""

from __future__ import annotations

import argparse
import time

import mujoco

from biped_sim.run import build, simulate
from biped_sim.settings import load_settings

SCENARIOS = ("pendulum", "stand", "flat")


def bare_physics_s(scenario_name: str, seconds: float) -> float:
    """[s] wall time of the scenario's physics alone, zero controls."""
    scenario, settings, _, _ = load_settings(scenario_name, {"seconds": seconds})
    plant, _ = build(scenario, settings)
    plant.reset()
    nsub = max(1, round(1.0 / (settings.rate_hz * plant.model.opt.timestep)))
    steps = round(seconds * settings.rate_hz)
    start = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(plant.model, plant.data, nsub)
    return time.perf_counter() - start


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per scenario")
    args = ap.parse_args()
    print(f"{'scenario':<12} {'real-time factor':>17} {'control step / bare physics':>28}")
    for name in SCENARIOS:
        scenario, settings, spath, cpath = load_settings(name, {"seconds": args.seconds})
        result = simulate(scenario, settings, (spath.stem, cpath.stem))
        wall = result.summary["wall_s"]
        bare = bare_physics_s(name, result.summary["sim_s"])
        print(f"{name:<12} {result.summary['sim_s'] / wall:>16.1f}x {wall / bare:>27.1f}x")


if __name__ == "__main__":
    main()
