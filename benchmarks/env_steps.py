"""Benchmark: the Gymnasium environment's steps per second against its own physics (no
thresholds; run it, read it).

    python benchmarks/env_steps.py [--seconds 5] [--scenario flat] [--repeats 3] [--page FILE]

`gymnasium.utils.performance.benchmark_step` on `biped_sim/Walk-v0` as `gymnasium.make` builds
it (its wrappers included): random actions, one 1 ms control period a step, a reset at every end.
MuJoCo's step timer, summed over the episodes, gives the physics' share of the wall time: it
prints steps per second, the physics' steps per second, and their ratio (`over_physics`, 1.0: the
environment costs what its `mj_step` costs), the median of `--repeats`. `benchmark_step` draws
each action with the action space's `sample()` inside its clock; `own_over_physics` is the same
ratio with the actions drawn ahead (the environment's own cost, its wrappers included).
`--page` writes each repetition and the median as a table between FILE's env-steps markers.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path
from typing import Any

import gymnasium
import mujoco
from gymnasium.utils.performance import benchmark_step

import biped_sim  # noqa: F401 (registers biped_sim/Walk-v0)
from biped_sim.markers import machine, write_between_markers


class PhysicsTimer(gymnasium.Wrapper):  # type: ignore[type-arg]
    """Sums MuJoCo's step timer over the episodes (each reset starts a fresh plant), and
    counts the steps."""

    def __init__(self, env: gymnasium.Env) -> None:  # type: ignore[type-arg]
        super().__init__(env)
        self.physics_s, self.steps = 0.0, 0

    def step(self, action: Any) -> Any:
        self.steps += 1
        return self.env.step(action)

    def episode_physics(self) -> float:
        plant = getattr(self.env.unwrapped, "plant", None)
        return 0.0 if plant is None else plant.data.timer[mujoco.mjtTimer.mjTIMER_STEP].duration

    def reset(self, **kwargs: Any) -> Any:
        self.physics_s += self.episode_physics()
        return self.env.reset(**kwargs)


def measure(seconds: float, scenario: str) -> dict[str, float]:
    env = PhysicsTimer(gymnasium.make("biped_sim/Walk-v0", scenario=scenario))
    benchmark_step(env, target_duration=1, seed=0)  # warm: compiled code loaded
    env.reset(seed=0)
    env.physics_s, env.steps = 0.0, 0
    rate = benchmark_step(env, target_duration=seconds, seed=0)
    physics = (env.physics_s + env.episode_physics()) / env.steps  # [s] a step
    actions = [env.action_space.sample() for _ in range(2000)]
    env.reset(seed=0)
    env.physics_s, env.steps = 0.0, 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        for action in actions:
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset()
    own = (time.perf_counter() - start) / env.steps  # [s] a step
    own_physics = (env.physics_s + env.episode_physics()) / env.steps
    return {
        "steps_per_s": rate,
        "physics_steps_per_s": 1.0 / physics,
        "over_physics": 1.0 / (rate * physics),
        "own_steps_per_s": 1.0 / own,
        "own_over_physics": own / own_physics,
    }


def table(title: str, rows: list[dict[str, float]], median: dict[str, float]) -> str:
    """The repetitions and their median as a Markdown table under `title`."""
    lines = [
        title,
        "",
        "| | steps/s | physics alone, steps/s | over_physics | own_over_physics |",
        "|---|---|---|---|---|",
    ]
    for name, r in [*((f"run {i + 1}", r) for i, r in enumerate(rows)), ("median", median)]:
        lines.append(
            f"| {name} | {r['steps_per_s']:,.0f} | {r['physics_steps_per_s']:,.0f} "
            f"| {r['over_physics']:.2f} | {r['own_over_physics']:.2f} |"
        )
    return "\n".join(lines)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seconds", type=float, default=5.0)
    p.add_argument("--scenario", default="flat")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--page", metavar="FILE", help="write the table between its env-steps markers")
    args = p.parse_args()
    where = machine()  # the load before the runs
    rows = [measure(args.seconds, args.scenario) for _ in range(args.repeats)]
    median = {k: statistics.median(r[k] for r in rows) for k in rows[0]}
    if args.page:
        title = f"biped_sim/Walk-v0 ({args.scenario}), {args.seconds:g} s a run; {where}"
        write_between_markers(Path(args.page), "env-steps", table(title, rows, median))
    print(
        f"biped_sim/Walk-v0 ({args.scenario}), random actions: {median['steps_per_s']:,.0f} "
        f"steps/s; its physics alone {median['physics_steps_per_s']:,.0f} steps/s; "
        f"over_physics {median['over_physics']:.2f}; the actions drawn ahead "
        f"{median['own_steps_per_s']:,.0f} steps/s, own_over_physics "
        f"{median['own_over_physics']:.2f} (median of {args.repeats})"
    )
    print(json.dumps({"median": median, "runs": rows}))


if __name__ == "__main__":
    main()
