"""Benchmark: where a control period's time goes (no thresholds; run it, read it).

    python benchmarks/period_profile.py [--scenario flat] [--seconds 10] [--set KEY=VALUE ...]
                                        [--markdown] [--json FILE] [--page FILE]

Runs the scenario through the one stepper as `simulate` does, timing each part of every control
period with `time.perf_counter`: the scenario's forces and the sensors (`observe`), the
controller (`step`), the command (`act`), the recorded row, MuJoCo's `mj_step` and the judge's
checks after it (divergence, the fall test). Inside `mj_step`, MuJoCo's own timers (through
`mjcb_time`, libgomp's `omp_get_wtime`, a C function, so timing costs no Python call; see
`use_c_clock`): position
(kinematics, inertia, collision, constraint making and projection), velocity, actuation, the
constraint solver and its iterations per physics step, in double and single support apart. It
prints microseconds per control period and each part's share: of that Python loop (what a
controller without a compiled step runs), then of the compiled periods `simulate` runs for the
walk (`compiled_profile`: the set-up, the periods with MuJoCo's timers inside them, the truth's
series after them; the physics is the same, so are its iterations).
"""

from __future__ import annotations

import argparse
import ctypes
import json
import statistics
import time
from typing import Any, NamedTuple

import mujoco
import numpy as np

TIMERS = (
    ("step", "mjTIMER_STEP"),
    ("  position", "mjTIMER_POSITION"),
    ("    collision", "mjTIMER_POS_COLLISION"),
    ("    constraint making", "mjTIMER_POS_MAKE"),
    ("    constraint projection", "mjTIMER_POS_PROJECT"),
    ("  velocity", "mjTIMER_VELOCITY"),
    ("  actuation", "mjTIMER_ACTUATION"),
    ("  constraint solver", "mjTIMER_CONSTRAINT"),
    ("  advance (integrator)", "mjTIMER_ADVANCE"),
)
"""MuJoCo's timers shown, by the part of `mj_step` each times."""


def use_c_clock() -> None:
    """MuJoCo's timers from a C clock (seconds): libgomp's `omp_get_wtime`, or where the machine
    has no libgomp, Python's `time.perf_counter` (a Python call per timer: the timers then
    include it)."""
    try:
        mujoco.set_mjcb_time(ctypes.CDLL("libgomp.so.1").omp_get_wtime)
    except OSError:
        mujoco.set_mjcb_time(time.perf_counter)


def phase_of(ctrl: Any) -> str:
    """The walking controller's phase as a support: double (or any other controller), single."""
    machine = getattr(ctrl, "machine", None)
    if machine is None or machine.phase.name == "DOUBLE_SUPPORT":
        return "double"
    return "single"


def profile(scenario_name: str, seconds: float, overrides: dict[str, Any]) -> dict[str, Any]:
    """One run of the scenario, each part of each control period timed."""
    from biped_sim.run_settings import load_settings
    from biped_sim.sim.stepper import Stepper, build

    scenario, controller, _, _ = load_settings(scenario_name, {"seconds": seconds} | overrides)
    plant, ctrl, robot = build(scenario, controller)
    stepper = Stepper(plant, robot.rate_hz)
    model, data = plant.model, plant.data
    nsteps = round(seconds * robot.rate_hz)
    plant.start_recording(nsteps)
    parts = {
        p: np.zeros(nsteps) for p in ("observe", "control", "act", "record", "mj_step", "judge")
    }
    iterations: dict[str, list[int]] = {"double": [], "single": []}
    clock = time.perf_counter
    n = 0
    for k in range(nsteps):
        t0 = clock()
        obs = stepper.observe()
        t1 = clock()
        u = ctrl.step(obs)
        t2 = clock()
        stepper.act(u)
        t3 = clock()
        plant.record(k)
        t4 = clock()
        for _ in range(stepper.nsub):
            mujoco.mj_step(model, data)
            iterations[phase_of(ctrl)].append(int(data.solver_niter[0]))
        t5 = clock()
        stepper.k += 1
        fell = any(data.warning.number.tolist()) or plant.fallen()
        t6 = clock()
        for name, p in zip(
            parts, (t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t6 - t5), strict=True
        ):
            parts[name][k] = p
        n = k + 1
        if fell:
            break
    timers = {name: float(data.timer[getattr(mujoco.mjtTimer, t)].duration) for name, t in TIMERS}
    per = {name: 1e6 * float(v[:n].sum()) / n for name, v in parts.items()}
    return {
        "scenario": scenario_name + "".join(f" {k}={v}" for k, v in overrides.items()),
        "periods": n,
        "substeps": stepper.nsub,
        "per_period_us": per,
        "mujoco_per_period_us": {name: 1e6 * v / n for name, v in timers.items()},
        "iterations": {
            phase: {
                "steps": len(its),
                "mean": statistics.fmean(its) if its else float("nan"),
                "p95": float(np.percentile(its, 95)) if its else float("nan"),
            }
            for phase, its in iterations.items()
        },
    }


class Replay(NamedTuple):
    """A controller state that replays torques, one row a period (`replay_step`)."""

    torques: np.ndarray
    period: np.ndarray  # (1,) the next row


def replay_step() -> None:
    """Register `Replay`'s compiled step (numba compiles it into the periods on first use)."""
    from biped_sim.jit import njit
    from biped_sim.sim.periods import STEPS, compiled_step

    if Replay in STEPS:
        return

    @compiled_step(Replay)
    @njit
    def replayed(c: Replay, time: float, q: Any, qd: Any, load: Any, u: Any, probe: Any) -> None:
        k = c.period[0]
        for i in range(len(u)):
            u[i] = c.torques[k, i]
        c.period[0] = k + 1


class Replayer:
    """The walk's own torques replayed: its run without its controller (the same physics)."""

    rate_hz = 1000.0

    def __init__(self, torques: np.ndarray) -> None:
        self.torques = torques

    def reset(self, robot: Any) -> None:
        self.state = Replay(self.torques, np.zeros(1, dtype=np.int64))

    def step(self, obs: Any) -> np.ndarray:
        raise NotImplementedError("compiled only")

    def compiled_state(self) -> Replay:
        return self.state


def compiled_profile(
    scenario_name: str, seconds: float, overrides: dict[str, Any]
) -> dict[str, Any]:
    """One run of the scenario as `simulate` runs it in compiled periods (`sim.periods`): the
    set-up, the periods (MuJoCo's timers inside them) and the truth's series, timed; then the
    same periods with the run's torques replayed (`Replayer`), whose rest is the period's but
    the controller's (where the replay ends in the same state: the same physics)."""
    first = compiled_run(scenario_name, seconds, overrides, None)
    applied = first.pop("applied")
    torques = np.vstack([applied[1:], applied[-1:]])  # row k: period k's command (the last's
    # is not recorded: the replay's last period differs, its recorded rows do not)
    replay_step()
    second = compiled_run(scenario_name, seconds, overrides, Replayer(torques))
    same = bool(np.array_equal(first.pop("qpos"), second.pop("qpos")))
    second.pop("applied")
    rest = second["per_period_us"]["compiled periods"] - second["mujoco_per_period_us"]["step"]
    first["replayed"] = {"same_physics": same, "rest_us": rest}
    return first


def compiled_run(
    scenario_name: str, seconds: float, overrides: dict[str, Any], controller: Any
) -> dict[str, Any]:
    """`compiled_profile`'s run, of the scenario's controller or `controller`."""
    from biped_sim.run_settings import load_settings
    from biped_sim.sim.controller import probes
    from biped_sim.sim.periods import Recording
    from biped_sim.sim.run import run_compiled
    from biped_sim.sim.stepper import Stepper, build

    scenario, settings, _, _ = load_settings(scenario_name, {"seconds": seconds} | overrides)
    clock = time.perf_counter
    t0 = clock()
    plant, ctrl, robot = build(scenario, settings if controller is None else controller)
    stepper = Stepper(plant, robot.rate_hz)
    nsteps = round(seconds * robot.rate_hz)
    plant.start_recording(nsteps)
    width = sum(max(1, p.width) for p in probes(ctrl))
    shape = (nsteps, plant.model.nu), (nsteps, len(plant.cells)), (nsteps, width)
    rows = (np.empty(nsteps), *(np.empty(s) for s in shape))
    fast = stepper.compile(ctrl, Recording(*rows[:3], plant.flat, rows[3]))
    if fast is None:
        raise SystemExit(f"{scenario_name}: its controller has no compiled step")
    t1 = clock()
    n = run_compiled(stepper, fast, nsteps, None, None, t1)[0] + 1
    t2 = clock()
    plant.truth(n)
    t3 = clock()
    data = plant.data
    timers = {name: float(data.timer[getattr(mujoco.mjtTimer, t)].duration) for name, t in TIMERS}
    per = {"set-up": t1 - t0, "compiled periods": t2 - t1, "the truth's series": t3 - t2}
    return {
        "scenario": scenario_name + "".join(f" {k}={v}" for k, v in overrides.items()),
        "periods": n,
        "substeps": stepper.nsub,
        "per_period_us": {name: 1e6 * v / n for name, v in per.items()},
        "mujoco_per_period_us": {name: 1e6 * v / n for name, v in timers.items()},
        "applied": rows[1][:n].copy(),
        "qpos": plant.rows["qpos"][:n].copy(),  # at each period's start
    }


def compiled_report(p: dict[str, Any], markdown: bool) -> str:
    per, mj = p["per_period_us"], p["mujoco_per_period_us"]
    total = sum(per.values())
    rest = per["compiled periods"] - mj["step"]
    rows = [("set-up", per["set-up"]), ("compiled periods", per["compiled periods"])]
    rows += [(f"  mj_step: {name.strip()}", us) for name, us in mj.items()]
    replayed = p.get("replayed")
    if replayed and replayed["same_physics"]:
        control = rest - replayed["rest_us"]
        rows += [("  the controller's step (the rest less a replay's)", control)]
        rows += [("  sensing, recorded row, checks (a replay's rest)", replayed["rest_us"])]
    else:
        rows += [("  the rest (sensing, control, recorded row, checks)", rest)]
    rows += [("the truth's series", per["the truth's series"])]
    head = (
        f"{p['scenario']}, compiled periods: {p['periods']} control periods of "
        f"{p['substeps']} physics steps; {total:.1f} us a period"
    )
    return table(head, rows, total, markdown, 52)


def report(p: dict[str, Any], markdown: bool) -> str:
    total = sum(p["per_period_us"].values())
    rows = [(name, us) for name, us in p["per_period_us"].items()]
    rows += [(f"mj_step: {name.strip()}", us) for name, us in p["mujoco_per_period_us"].items()]
    its = p["iterations"]
    head = (
        f"{p['scenario']}: {p['periods']} control periods of {p['substeps']} physics steps; "
        f"{total:.1f} us a period; solver iterations a physics step: double support "
        f"{its['double']['mean']:.2f} (p95 {its['double']['p95']:g}), single support "
        f"{its['single']['mean']:.2f} (p95 {its['single']['p95']:g})"
    )
    return table(head, rows, total, markdown, 40)


def table(
    head: str, rows: list[tuple[str, float]], total: float, markdown: bool, width: int
) -> str:
    """`head`, then each part's microseconds a period and share of `total`: a Markdown table,
    or aligned text with the names `width` wide (their indent kept)."""
    lines = [head]
    if markdown:
        lines += ["", "| part | us a period | share |", "|---|---|---|"]
        lines += [f"| {name.strip()} | {us:.1f} | {100 * us / total:.0f} % |" for name, us in rows]
    else:
        lines += [f"  {name:<{width}} {us:8.1f} us  {100 * us / total:5.1f} %" for name, us in rows]
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", default="flat")
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--markdown", action="store_true", help="the table in Markdown")
    ap.add_argument("--json", metavar="FILE")
    ap.add_argument(
        "--page", metavar="FILE", help="write the Markdown table between its period-profile markers"
    )
    args = ap.parse_args()
    overrides = {}
    for item in args.set:
        key, _, value = item.partition("=")
        overrides[key] = json.loads(value)
    use_c_clock()
    profile(args.scenario, 0.1, overrides)  # compiled code loaded (or compiled) first
    compiled_profile(args.scenario, 0.1, overrides)
    result = profile(args.scenario, args.seconds, overrides)
    compiled = compiled_profile(args.scenario, args.seconds, overrides)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"python_loop": result, "compiled": compiled}, f, indent=2)
    markdown = args.markdown or args.page is not None
    text = report(result, markdown) + "\n\n" + compiled_report(compiled, markdown)
    if args.page:
        from pathlib import Path

        from biped_sim.markers import write_between_markers

        write_between_markers(Path(args.page), "period-profile", text)
    print(text)


if __name__ == "__main__":
    main()
