"""The cost of one run against MuJoCo's own stepping (`biped-sim bench`), as ratios.

Three measurements on the same scene, interleaved in one process and repeated, each reduced to its
median:

- raw: `mj_step` on the scenario's scene with the home keyframe's constant controls, nothing else;
- walk: the whole scenario under its controller (`simulate`: sensing, control, the recorded series
  and the summary);
- recorded: the same and then its rerun recording written to a .rrd file.

Speeds are in physics steps (the model's timestep) per wall second; `walk_over_raw` is
raw / walk steps per second, so 1.0 means the controller and its bookkeeping cost nothing.
Interleaving keeps the ratios meaningful on a loaded machine; the absolute speeds are not.

The walk's own physics costs more than the raw scene's: walking contacts take the solver more
iterations than standing still. MuJoCo's step timer splits the walk's time into its physics
(`physics_over_raw`: the walk's mj_step time per step against the raw one's) and everything
around it (`walk_over_physics`); walk_over_raw is their product.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

import mujoco

from biped_sim.settings import load_settings
from biped_sim.sim.run import build, simulate, substeps


def raw_seconds(scenario: Any, controller: Any, seconds: float) -> tuple[float, int]:
    """[s] wall time of `seconds` of bare physics on the scenario's scene from its home state,
    `mj_step` called with the run loop's substeps; and the physics steps taken."""
    plant, _, robot = build(scenario, controller)
    plant.reset()
    model, data = plant.model, plant.data
    nsub = substeps(plant, robot.rate_hz)
    calls = round(seconds * robot.rate_hz)
    start = time.perf_counter()
    for _ in range(calls):
        mujoco.mj_step(model, data, nsub)
    return time.perf_counter() - start, calls * nsub


def run_seconds(
    scenario: Any, controller: Any, timestep: float, rrd: Path | None
) -> tuple[float, int, float]:
    """[s] wall time of one `simulate` call (and of writing its recording to `rrd`), the physics
    steps it took, and [s] the time inside mj_step."""
    start = time.perf_counter()
    result = simulate(scenario, controller)
    if rrd is not None:
        from biped_sim.show.record import write_rrd

        write_rrd(result, rrd, scenario)
    wall = time.perf_counter() - start
    return wall, round(result.summary["sim_s"] / timestep), result.summary["physics_s"]


def bench(scenario_name: str = "flat", seconds: float = 10.0, repeats: int = 5) -> dict[str, Any]:
    """Median steps per second of the raw physics, the walk and the recorded walk, and their
    ratios (see the module docstring)."""
    scenario, controller, spath, cpath = load_settings(scenario_name, {"seconds": seconds})
    timestep = build(scenario, controller)[0].model.opt.timestep
    raw, walk, recorded, physics = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        rrd = Path(tmp) / "bench.rrd"
        for _ in range(repeats):
            wall, steps = raw_seconds(scenario, controller, seconds)
            raw.append(steps / wall)
            wall, steps, inside = run_seconds(scenario, controller, timestep, None)
            walk.append(steps / wall)
            physics.append(steps / inside)
            wall, steps, _ = run_seconds(scenario, controller, timestep, rrd)
            recorded.append(steps / wall)
    samples = {"raw": raw, "walk": walk, "recorded": recorded, "walk_physics": physics}
    med = {name: statistics.median(v) for name, v in samples.items()}
    sim_per_wall = {name: v * timestep for name, v in med.items()}
    return {
        "scenario": spath.stem,
        "controller": cpath.stem,
        "seconds": seconds,
        "repeats": repeats,
        "timestep_s": timestep,
        "control_rate_hz": controller.rate_hz,
        "raw_steps_per_s": med["raw"],
        "walk_steps_per_s": med["walk"],
        "recorded_steps_per_s": med["recorded"],
        "walk_physics_steps_per_s": med["walk_physics"],
        "raw_realtime": sim_per_wall["raw"],
        "walk_realtime": sim_per_wall["walk"],
        "recorded_realtime": sim_per_wall["recorded"],
        "walk_over_raw": med["raw"] / med["walk"],
        "recorded_over_raw": med["raw"] / med["recorded"],
        "physics_over_raw": med["raw"] / med["walk_physics"],
        "walk_over_physics": med["walk_physics"] / med["walk"],
        "samples": samples,
    }


def report(b: dict[str, Any]) -> str:
    """The benchmark as a few lines for the terminal."""
    rows = [
        ("raw mj_step", b["raw_steps_per_s"], b["raw_realtime"], 1.0),
        ("walk", b["walk_steps_per_s"], b["walk_realtime"], b["walk_over_raw"]),
        ("walk + .rrd", b["recorded_steps_per_s"], b["recorded_realtime"], b["recorded_over_raw"]),
    ]
    head = (
        f"{b['scenario']} / {b['controller']}: {b['seconds']:g} s simulated, median of "
        f"{b['repeats']}, timestep {1000 * b['timestep_s']:g} ms, control {b['control_rate_hz']:g} Hz"
    )
    lines = [head, f"{'':<12} {'steps/s':>10} {'real time':>10} {'cost / raw':>11}"]
    lines += [f"{n:<12} {s:>10.0f} {rt:>9.1f}x {r:>10.2f}x" for n, s, rt, r in rows]
    lines.append(
        f"the walk's own mj_step: {b['walk_physics_steps_per_s']:.0f} steps/s, "
        f"{b['physics_over_raw']:.2f}x the raw; the rest of the walk {b['walk_over_physics']:.2f}x its physics"
    )
    return "\n".join(lines)
