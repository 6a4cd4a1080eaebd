"""The cost of one run against a fixed reference, MuJoCo's own stepping (`biped-sim bench`).

Three measurements, interleaved in one process and repeated, each reduced to its median:

- raw, the reference: `mj_step` on the standing biped (the flat scenario's scene from the home
  keyframe, its constant controls) with `REFERENCE_PHYSICS`, whatever the scene's own options,
  two steps a call as a 1 kHz control loop would;
- walk: the chosen scenario under its controller (`simulate`: sensing, control, the recorded
  series and the summary), with the scene's own physics;
- recorded: the same and then its rerun recording written to a .rrd file.

Speeds are simulated seconds per wall second ("real time"), so that the ratios stay meaningful
when the walk's timestep differs from the reference's: `walk_over_raw` is the reference's real
time over the walk's (1.0: the walk costs what standing still under the reference physics
costs). Interleaving keeps the ratios meaningful on a loaded machine; the absolute speeds are not.

MuJoCo's step timer splits the walk's time into its physics (`physics_over_raw`: the reference's
real time over that of the walk's time inside mj_step; walking contacts take the solver more
iterations than standing still) and everything around it (`walk_over_physics`); walk_over_raw is
their product.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

import mujoco

from biped_sim.markers import machine
from biped_sim.run_settings import load_settings
from biped_sim.sim.model import home_state, load_scene
from biped_sim.sim.run import simulate
from biped_sim.sim.stepper import build

REFERENCE_PHYSICS = {
    "timestep": 0.0005,  # [s]
    "integrator": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "cone": mujoco.mjtCone.mjCONE_ELLIPTIC,
    "impratio": 100.0,
}
"""The reference's `MjModel.opt` fields: the scenes' physics when the reference was fixed (issue
11), set on the compiled model so that a change of the scenes' defaults leaves it alone."""
REFERENCE_CALL_S = 0.001  # [s] simulated per `mj_step` call: a 1 kHz control loop's period


def reference_model() -> mujoco.MjModel:
    """The standing biped's scene (level floor, no payload) with `REFERENCE_PHYSICS`."""
    model = load_scene("biped")
    for name, value in REFERENCE_PHYSICS.items():
        setattr(model.opt, name, value)
    return model


def raw_seconds(model: mujoco.MjModel, seconds: float) -> tuple[float, float]:
    """[s] wall time of `seconds` of bare physics of `model` from its home state, `mj_step`
    advancing `REFERENCE_CALL_S` a call; and [s] the time simulated."""
    data = mujoco.MjData(model)
    home_state(model, data, "biped", 0.0)
    nstep = round(REFERENCE_CALL_S / model.opt.timestep)
    calls = round(seconds / REFERENCE_CALL_S)
    start = time.perf_counter()
    for _ in range(calls):
        mujoco.mj_step(model, data, nstep)
    return time.perf_counter() - start, data.time


def run_seconds(scenario: Any, controller: Any, rrd: Path | None) -> tuple[float, float, float]:
    """[s] wall time of one `simulate` call (and of writing its recording to `rrd`), [s] the time
    simulated, and [s] the wall time inside mj_step."""
    start = time.perf_counter()
    result = simulate(scenario, controller)
    if rrd is not None:
        from biped_sim.show.record import write_rrd

        write_rrd(result, rrd, scenario)
    wall = time.perf_counter() - start
    return wall, result.summary.sim_s, result.summary.physics_s


def bench(scenario_name: str = "flat", seconds: float = 10.0, repeats: int = 5) -> dict[str, Any]:
    """Median real time (simulated over wall seconds) of the reference, the walk and the recorded
    walk, and their ratios (see the module docstring)."""
    scenario, controller, spath, cpath = load_settings(scenario_name, {"seconds": seconds})
    timestep = build(scenario, controller)[0].model.opt.timestep
    reference = reference_model()
    raw, walk, recorded, physics = [], [], [], []
    where = machine()  # the load before the runs
    with tempfile.TemporaryDirectory() as tmp:
        rrd = Path(tmp) / "bench.rrd"
        for _ in range(repeats):
            wall, sim = raw_seconds(reference, seconds)
            raw.append(sim / wall)
            wall, sim, inside = run_seconds(scenario, controller, None)
            walk.append(sim / wall)
            physics.append(sim / inside)
            wall, sim, _ = run_seconds(scenario, controller, rrd)
            recorded.append(sim / wall)
    samples = {"raw": raw, "walk": walk, "recorded": recorded, "walk_physics": physics}
    med = {name: statistics.median(v) for name, v in samples.items()}
    return {
        "scenario": spath.stem,
        "controller": cpath.stem,
        "seconds": seconds,
        "repeats": repeats,
        "timestep_s": timestep,
        "control_rate_hz": controller.rate_hz,
        "reference": {
            "scene": "biped, level floor, home keyframe, constant controls",
            "call_s": REFERENCE_CALL_S,
            **{k: v if isinstance(v, float) else v.name for k, v in REFERENCE_PHYSICS.items()},
        },
        "raw_realtime": med["raw"],
        "walk_realtime": med["walk"],
        "recorded_realtime": med["recorded"],
        "walk_physics_realtime": med["walk_physics"],
        "walk_over_raw": med["raw"] / med["walk"],
        "recorded_over_raw": med["raw"] / med["recorded"],
        "physics_over_raw": med["raw"] / med["walk_physics"],
        "walk_over_physics": med["walk_physics"] / med["walk"],
        "recorded_over_physics": med["walk_physics"] / med["recorded"],
        "machine": where,
        "samples": samples,
    }


def physics(ref: dict[str, Any]) -> str:
    """The reference's physics as the reports name it: `0.5 ms, elliptic cones, impratio 100`."""
    cone = getattr(ref["cone"], "name", ref["cone"]).removeprefix("mjCONE_").lower()
    return f"{1000 * ref['timestep']:g} ms, {cone} cones, impratio {ref['impratio']:g}"


def report(b: dict[str, Any]) -> str:
    """The benchmark as a few lines for the terminal."""
    rows = [
        ("reference", b["raw_realtime"], 1.0),
        ("walk", b["walk_realtime"], b["walk_over_raw"]),
        ("walk + .rrd", b["recorded_realtime"], b["recorded_over_raw"]),
    ]
    head = (
        f"{b['scenario']} / {b['controller']}: {b['seconds']:g} s simulated, median of "
        f"{b['repeats']}, timestep {1000 * b['timestep_s']:g} ms, control {b['control_rate_hz']:g} Hz"
    )
    lines = [
        head,
        b["machine"],
        f"reference: mj_step on the standing biped, {physics(b['reference'])}",
        f"{'':<12} {'real time':>10} {'cost / ref':>11}",
    ]
    lines += [f"{n:<12} {rt:>9.1f}x {r:>10.2f}x" for n, rt, r in rows]
    lines.append(
        f"the walk's own mj_step: {b['walk_physics_realtime']:.1f}x real time, "
        f"{b['physics_over_raw']:.2f}x the reference's cost; the rest of the walk "
        f"{b['walk_over_physics']:.2f}x its physics"
    )
    return "\n".join(lines)


TABLE_HEAD = [
    f"The reference: mj_step on the standing biped, {physics(REFERENCE_PHYSICS)}.",
    "",
    (
        "| scenario | run | walk, real time | walk_over_raw | recorded_over_raw | physics_over_raw "
        "| walk_over_physics | recorded_over_physics | machine |"
    ),
    "|---|---|---|---|---|---|---|---|---|",
]
"""The page's table (`biped-sim bench --page`): one row a scenario, each from its own run."""


def page_row(b: dict[str, Any]) -> str:
    """The benchmark as a row of `TABLE_HEAD`'s table."""
    ratios = [
        "walk_over_raw",
        "recorded_over_raw",
        "physics_over_raw",
        "walk_over_physics",
        "recorded_over_physics",
    ]
    return (
        f"| {b['scenario']} | {b['seconds']:g} s, median of {b['repeats']} "
        f"| {b['walk_realtime']:.1f} x | "
        + " | ".join(f"{b[k]:.2f}" for k in ratios)
        + f" | {b['machine']} |"
    )
