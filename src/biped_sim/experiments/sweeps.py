"""Sweeps over scenarios and settings, run in parallel processes (or on a Dask cluster) with a
progress bar: a spec's grid and random samples into a results file, the paper's ablation (slope x
gravity term), Fig. 1's invariance of the CoP across grounds, and on the two-link model eq. (15)'s
posture over forces and the Routh-Hurwitz grid of gains.

Each sweep is built from jobs (scenario, overrides, controller) and rows made from their results,
so that a caller can run several sweeps' jobs in one pool (`biped_sim.experiments.report`)."""

from __future__ import annotations

import contextlib
import itertools
import math
import os
import re
import signal
import threading
import time
from collections import deque
from collections.abc import Callable, Generator, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from biped_sim.control.kinematics import HINGES
from biped_sim.control.pendulum.settings import PendulumController
from biped_sim.control.settings import Gains
from biped_sim.control.stability import analyse, equilibrium_angle, kf_window
from biped_sim.errors import ConfigError, Interrupted
from biped_sim.experiments.results import FIGURES, ResultsFile, read_rows
from biped_sim.experiments.sweep_spec import Run, SweepSpec
from biped_sim.robots.biped.metrics import LEFT
from biped_sim.robots.pendulum.judge import PendulumSummary
from biped_sim.settings import load_settings
from biped_sim.sim.model import PendulumParams, load_scene
from biped_sim.sim.run import RunResult, simulate

Job = tuple[str, dict[str, Any], str | None]
"""A run: scenario name or path, dotted-key overrides, controller (None: the scenario's)."""

SLOPES = (-5.0, 0.0, 5.0)
CONNECT_TIMEOUT = "10s"  # to reach a Dask scheduler
GRAVITY_VARIANTS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("model", {"gravity": "model"}),
    ("cop (paper's M g P_CoP)", {"gravity": "cop", "gravity_cop_cutoff_hz": 0.0}),
    ("cop, 0.5 Hz low-pass", {"gravity": "cop", "gravity_cop_cutoff_hz": 0.5}),
    ("none (eq. 1)", {"gravity": "none"}),
)
GRAVITY_KEYS = tuple(dict.fromkeys(key for _, overrides in GRAVITY_VARIANTS for key in overrides))
"""The controller settings the ablation varies: the paper's walk has them, a `python` one none."""
GROUNDS = (("downhill_5deg", -5.0), ("flat", 0.0), ("uphill_5deg", 5.0))
CYCLE_SAMPLES = 100  # points per normalised gait cycle
SENSING_VARIANTS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("no noise", {}),
    ("1 N noise", {"noise_n": 1.0}),
    ("1 N noise", {"noise_n": 1.0, "filter.cutoff_hz": 0.0}),
)
"""The walks' load-cell variants: the label's noise, and the overrides (the controller file's
filter unless they set one)."""
JOINTS = ("left_hip_roll", "left_hip_pitch", "left_ankle_pitch", "left_ankle_roll")
"""Joint angles compared across grounds (the right side mirrors them through the coupling)."""


def run_job(job: Job) -> RunResult:
    """Run one job in this process."""
    scenario_name, overrides, controller = job
    scenario, settings, spath, cpath = load_settings(scenario_name, overrides, controller)
    return simulate(scenario, settings, (spath.stem, cpath.stem))


def pool_size(jobs: list[Job], workers: int | None) -> int:
    """The jobs run at once: `workers`, or one per core; no more than the jobs, at least one."""
    return max(1, min(len(jobs), workers or os.cpu_count() or 1))


def run_figures(job: Job) -> dict[str, Any]:
    """Run a job and keep only its summary figures (what a sweep's results file holds)."""
    summary = run_job(job).summary
    figures = {k: summary.get(k) for k in FIGURES}
    figures["unmet"] = "; ".join(summary.unmet)
    if summary.warning:
        w = summary.warning
        figures["warning"] = f"{w['kind']} at {w['at_s']:.4f} s: {w['text']}"
    return figures


@dataclass(frozen=True)
class Failed:
    """A job that raised, or whose worker process died."""

    error: str


def _worker_died(error: BaseException | None) -> bool:
    """The job was lost with its worker process: a broken process pool, or Dask's KilledWorker
    (named, not imported: Dask is needed only with a scheduler)."""
    return isinstance(error, BrokenProcessPool) or type(error).__name__ == "KilledWorker"


PARENT_POLL_S = 1.0  # [s] how often a worker checks that the process that started it lives


def _watch_parent(parent: int) -> None:
    """End this worker once its parent has gone (killed with SIGKILL, its pool never shut)."""
    while os.getppid() == parent:
        time.sleep(PARENT_POLL_S)
    os._exit(1)


def _worker_start() -> None:
    """A pool worker's start: Ctrl-C is the parent's to handle (it stops the workers), and the
    worker ends itself should the parent die without stopping it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_watch_parent, args=(os.getppid(),), daemon=True).start()


@contextlib.contextmanager
def _sigint_held(replay: bool = True) -> Iterator[None]:
    """Ctrl-C held back until the block ends (in the main thread, where Python handles it), then
    raised, or with `replay` off dropped: a results row is written whole and counted, and the
    workers stopped for a Ctrl-C are not left half-stopped by the next."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[Any] = []
    previous = signal.signal(signal.SIGINT, lambda *sig: caught.append(sig))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if caught and replay and callable(previous):
            previous(*caught[0])


def _abandon(pool: Executor) -> None:
    """Stop a pool at once, deaf to another Ctrl-C: cancel the jobs not started and end the
    worker processes running the others (a process pool's workers, which its shutdown would
    wait for; a Dask cluster's own workers drop the jobs cancelled, a running one at its end)."""
    processes = list((getattr(pool, "_processes", None) or {}).values())  # ProcessPoolExecutor's
    with _sigint_held(replay=False):
        if isinstance(pool, ProcessPoolExecutor):
            pool.shutdown(wait=False, cancel_futures=True)
        else:
            pool.shutdown(wait=False)
        for process in processes:
            process.terminate()
        for process in processes:
            process.join(timeout=5.0)


def run_each(
    fn: Callable[[Any], Any],
    items: Sequence[Any],
    workers: int,
    executor: Callable[[], Executor] | None = None,
) -> Generator[tuple[int, Any], None, None]:
    """Yield (index, fn(item) or `Failed`) as each item finishes, at most `workers` at a time.

    `executor` makes the pool (default: a process pool of `workers`). A worker process that
    dies takes down the jobs running beside it (a process pool breaks, and is made anew; Dask
    may give up on a job that shared the dying worker): those jobs are rerun one at a time, so
    the one that dies alone is the one recorded as failed."""
    make = executor or (lambda: ProcessPoolExecutor(max_workers=workers, initializer=_worker_start))
    pool = make()
    queue, suspects = deque(range(len(items))), deque[int]()
    flight: dict[Future[Any], int] = {}
    alone = False
    try:
        while queue or suspects or flight:
            if suspects and not flight:
                i = suspects.popleft()
                flight[pool.submit(fn, items[i])] = i
                alone = True
            while not suspects and not alone and queue and len(flight) < workers:
                i = queue.popleft()
                flight[pool.submit(fn, items[i])] = i
            done, _ = wait(flight, return_when=FIRST_COMPLETED)
            broken = any(isinstance(f.exception(), BrokenProcessPool) for f in done)
            if broken:
                done = wait(flight).done  # every job in flight is lost with the pool
            for future in done:
                i = flight.pop(future)
                error = future.exception()
                if _worker_died(error) and not alone:
                    suspects.append(i)
                elif error is not None:
                    yield i, Failed(f"{type(error).__name__}: {error}".replace("\n", " "))
                else:
                    yield i, future.result()
            alone = False
            if broken:
                pool.shutdown(wait=False)
                pool = make()
    except BaseException:  # Ctrl-C, or the caller stopped reading (GeneratorExit)
        _abandon(pool)
        raise
    pool.shutdown(wait=True)


def run_many(jobs: list[Job], workers: int | None = None) -> list[RunResult]:
    """Run jobs in processes, in order, with a progress bar; any failed job is an error.

    Settings are validated here first, so bad input fails before any work starts."""
    for name, overrides, controller in jobs:
        load_settings(name, overrides, controller)
    results: list[Any] = [None] * len(jobs)
    for i, result in tqdm(
        run_each(run_job, jobs, pool_size(jobs, workers)), total=len(jobs), desc="runs", unit="run"
    ):
        results[i] = result
    failed = [(job, r.error) for job, r in zip(jobs, results, strict=True) if isinstance(r, Failed)]
    if failed:
        raise RuntimeError(f"run {failed[0][0]}: {failed[0][1]}")
    return results


def ablation_jobs(
    scenario: str,
    controller: str | None,
    seconds: float,
    sets: dict[str, Any] | None = None,
    variants: tuple[tuple[str, dict[str, Any]], ...] = GRAVITY_VARIANTS,
) -> list[tuple[str, Job]]:
    """The ablation's runs, each with its gravity variant's label: every slope x variant."""
    return [
        (
            label,
            (
                scenario,
                (sets or {}) | {"slope_deg": slope, "seconds": seconds} | overrides,
                controller,
            ),
        )
        for slope in SLOPES
        for label, overrides in variants
    ]


def ablation_row(label: str, job: Job, result: RunResult) -> dict[str, Any]:
    """One ablation run's slope, gravity variant, outcome, steps, distance and unmet criteria."""
    s = result.summary
    return {
        "slope_deg": job[1]["slope_deg"],
        "gravity": label,
        "outcome": s.outcome,
        "fell_at_s": s.fell_at_s,
        "steps": s.get("steps"),
        "distance_m": s.get("distance_m"),
        "unmet": s.unmet,
    }


def run_sweep(
    spec: SweepSpec,
    out: Path,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
) -> tuple[Path, int]:
    """Run the spec's parameter sets not yet in `out/<spec name>.csv`, appending each row as it
    finishes, then the replicas of its runs at an edge (`edge_replicas`); on a process pool of
    `workers` (default: the cores) or, given a `scheduler` address, on that Dask cluster
    (`workers` default: its threads). Returns (file, runs made)."""
    results = ResultsFile(out / f"{spec.path.stem}.csv", spec.axes)
    client, executor = None, None
    if scheduler is not None:
        from dask.distributed import Client

        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, ValueError) as e:
            message = str(e).replace("\n", " ")
            raise ConfigError(
                "--scheduler", scheduler, f"expected a Dask scheduler ({message})"
            ) from None
        workers = workers or sum(client.nthreads().values())
        executor = lambda: client.get_executor(pure=False)
    try:
        made, of, stopped = _run_rows(
            spec, results, spec.runs(), spec.path.stem, workers, executor, progress
        )
        while spec.edge_replicas and not stopped:  # until the replicas move no edge
            edges = spec.at_edges(read_rows(results.path))
            more, extra, stopped = _run_rows(
                spec, results, edges, "edges", workers, executor, progress
            )
            made, of = made + more, of + extra
            if not extra:
                break
    finally:
        if client is not None:
            client.close()
    if stopped:
        raise Interrupted(
            f"{made} of {of} runs written to {results.path} (the same command resumes)"
        )
    return results.path, made


def _run_rows(
    spec: SweepSpec,
    results: ResultsFile,
    runs: list[Run],
    desc: str,
    workers: int | None,
    executor: Callable[[], Executor] | None,
    progress: bool,
) -> tuple[int, int, bool]:
    """Run those of `runs` not yet in `results`, appending each row as it finishes: (runs
    made, runs to make, whether Ctrl-C stopped them)."""
    done = results.done()
    todo = [r for r in runs if r.key not in done]
    jobs = [spec.job(r.overrides) for r in todo]
    made = 0
    each = run_each(run_figures, jobs, pool_size(jobs, workers), executor)
    bar = tqdm(total=len(jobs), desc=desc, unit="run", disable=not progress)
    interrupted = False
    try:
        for i, figures in each:
            if isinstance(figures, Failed):
                figures = {"outcome": "failed", "success": False, "error": figures.error}
            row = {"scenario": spec.scenario, "controller": spec.controller} | todo[i].params
            with _sigint_held():
                results.append(row | figures | {"overrides": todo[i].overrides})
                made += 1
            bar.update()
    except KeyboardInterrupt:
        interrupted = True
    finally:
        with _sigint_held(replay=not interrupted):  # one Ctrl-C stops it all, the next is moot
            each.close()  # stops the pool and its workers, unless it ran to its end
            bar.close()
    return made, len(jobs), interrupted


GAINS = ("balance.kp", "balance.kf")
"""A pendulum sweep over these two gets the Routh-Hurwitz window drawn over its heat map."""


def stability_boundary(
    spec: SweepSpec, x: str, y: str, kp: Sequence[float]
) -> tuple[tuple[str, np.ndarray, np.ndarray], ...]:
    """For eq. (2) or (1) swept over kp x kf at a fixed kd: the Routh-Hurwitz window's bounds
    0 < kf < kf_max(kp) (`stability.kf_window`, under the scenario's constant force), as (label,
    x, y) curves; none for other sweeps."""
    if {x, y} != set(GAINS) or "balance.kd" in spec.axes:
        return ()
    scenario, controller, _, _ = load_settings(*spec.job(spec.fixed))
    if not isinstance(controller, PendulumController) or controller.feedback != "force":
        return ()
    params = PendulumParams.from_model(load_scene("pendulum", payload_kg=scenario.payload_kg))
    fx, _, fz = scenario.force_n
    kps = np.linspace(0.5 * min(kp), 1.5 * max(kp), 300)  # past the plot's edges, which clip it
    kd, gravity = controller.balance.kd, controller.gravity
    upper = np.array([kf_window(params, k, kd, fx, fz, gravity)[1] for k in kps])
    curves = (
        ("Routh-Hurwitz window 0 < kf < kf_max(kp)", kps, upper),
        ("_", kps, 0 * kps),  # matplotlib leaves "_" labels out of the legend
    )
    return curves if x == "balance.kp" else tuple((c[0], c[2], c[1]) for c in curves)


def ablation(
    scenario: str,
    controller: str | None,
    seconds: float,
    workers: int | None = None,
    sets: dict[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """Slope x gravity term -> outcome, steps, distance (the paper: "walks on the slope had not
    succeeded before the gravitational compensation was introduced")."""
    _, settings, _, path = load_settings(scenario, sets or {}, controller)
    missing = missing_gravity_keys(settings)
    if missing:
        raise ConfigError(
            str(path),
            missing[0],
            f"expected the paper's gravity keys ({', '.join(GRAVITY_KEYS)}), which the ablation "
            f"varies (a {settings.type!r} controller has no {missing[0]})",
        )
    labelled = ablation_jobs(scenario, controller, seconds, sets)
    results = run_many([job for _, job in labelled], workers)
    return [
        ablation_row(label, job, result)
        for (label, job), result in zip(labelled, results, strict=True)
    ]


def missing_gravity_keys(settings: Any) -> list[str]:
    """The GRAVITY_KEYS a controller's settings do not have (all of them for a `python` one)."""
    return [key for key in GRAVITY_KEYS if key not in type(settings).model_fields]


def ablation_table(rows: list[dict[str, Any]], seconds: float) -> str:
    """The ablation as a Markdown table."""
    lines = [
        f"| slope [deg] | gravity term | outcome ({seconds:g} s) | steps | distance [m] | success criterion |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        outcome = r["outcome"] + (f" at {r['fell_at_s']:.1f} s" if r["fell_at_s"] else "")
        steps = "" if r["steps"] is None else str(r["steps"])
        dist = "" if r["distance_m"] is None else f"{r['distance_m']:.2f}"
        verdict = "met" if not r["unmet"] else "not met: " + "; ".join(r["unmet"])
        lines.append(
            f"| {r['slope_deg']:+.0f} | {r['gravity']} | {outcome} | {steps} | {dist} | {verdict} |"
        )
    return "\n".join(lines)


def _markers(name: str) -> tuple[str, str, re.Pattern[str]]:
    """`<!-- name:start -->`, `<!-- name:end -->` and the pattern of both and what is between."""
    start, end = f"<!-- {name}:start -->", f"<!-- {name}:end -->"
    return start, end, re.compile(re.escape(start) + ".*?" + re.escape(end), re.DOTALL)


def write_between_markers(path: Path, name: str, text: str) -> None:
    """Replace what stands between `<!-- name:start -->` and `<!-- name:end -->` in `path`."""
    start, end, pattern = _markers(name)
    body = path.read_text()
    if not pattern.search(body):
        raise ValueError(f"no {start} ... {end} markers")
    path.write_text(pattern.sub(lambda _: f"{start}\n{text}\n{end}", body))


def check_markers(flag: str, path: Path, name: str) -> None:
    """Before the runs: `path` is a UTF-8 text file holding the `name` markers (a one-line
    ConfigError naming `flag` otherwise)."""
    start, end, pattern = _markers(name)
    try:
        body = path.read_text()
    except OSError as e:
        raise ConfigError(flag, None, f"cannot read {str(path)!r} ({e.strerror})") from None
    except UnicodeDecodeError:
        raise ConfigError(flag, None, f"expected a UTF-8 text file (got {str(path)!r})") from None
    if not pattern.search(body):
        raise ConfigError(flag, None, f"expected {start} ... {end} markers in {str(path)!r}")


def walks(
    controller: str | None,
    seconds: float,
    workers: int | None = None,
    sets: dict[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """The three grounds under each sensing variant: the walking outcomes of issue 3."""
    labelled = walk_jobs(controller, seconds, sets)
    results = run_many([job for _, job in labelled], workers)
    return [
        walk_row(slope, label, r) for ((slope, label), _), r in zip(labelled, results, strict=True)
    ]


def walk_jobs(
    controller: str | None, seconds: float, sets: dict[str, Any] | None = None
) -> list[tuple[tuple[float, str], Job]]:
    """The walks' runs, each with its (slope, sensing variant's label): grounds x variants."""
    cutoff = load_settings(GROUNDS[0][0], sets or {}, controller)[1].filter.cutoff_hz
    return [
        (
            (slope, sensing_label(label, overrides.get("filter.cutoff_hz", cutoff))),
            (name, (sets or {}) | {"seconds": seconds} | overrides, controller),
        )
        for name, slope in GROUNDS
        for label, overrides in SENSING_VARIANTS
    ]


def sensing_label(noise: str, cutoff_hz: float) -> str:
    """A walk's load cells as its table names them: `no noise, 25 Hz filter`."""
    return f"{noise}, " + (f"{cutoff_hz:g} Hz filter" if cutoff_hz else "filter off")


def walk_row(slope_deg: float, sensing: str, result: RunResult) -> dict[str, Any]:
    """One walk's ground, sensing variant and WALK_KEYS outcomes, a row of `walks_table`."""
    return {"slope_deg": slope_deg, "sensing": sensing} | {
        k: result.summary.get(k) for k in WALK_KEYS
    }


WALK_KEYS = (
    "outcome",
    "fell_at_s",
    "steps",
    "distance_m",
    "lateral_m",
    "speed_mps",
    "min_swing_clearance_mm",
    "saturation",
    "cop_ds_rms_mm",
    "cop_ds_lag_ms",
)


def walks_table(rows: list[dict[str, Any]], seconds: float) -> str:
    """The walking outcomes as a Markdown table."""

    def num(v: Any, fmt: str) -> str:
        return "" if v is None or not math.isfinite(v) else format(v, fmt)

    lines = [
        (
            f"| slope [deg] | load cells | outcome ({seconds:g} s) | steps | distance [m] | lateral [% of distance] "
            "| speed [mm/s] | min swing clearance [mm] | saturation [%] | DS CoP error RMS [mm] | DS CoP lag [ms] |"
        ),
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        outcome = r["outcome"] + (f" at {r['fell_at_s']:.1f} s" if r["fell_at_s"] else "")
        lateral = (
            100 * abs(r["lateral_m"]) / r["distance_m"]
            if r["distance_m"] and r["distance_m"] > 0
            else None
        )
        lines.append(
            f"| {r['slope_deg']:+.0f} | {r['sensing']} | {outcome} | {r['steps']} | {num(r['distance_m'], '.2f')} "
            f"| {num(lateral, '.1f')} | {num(1000 * r['speed_mps'], '.0f')} | {num(r['min_swing_clearance_mm'], '.1f')} "
            f"| {num(100 * r['saturation'], '.2f')} | {num(r['cop_ds_rms_mm'], '.1f')} | {num(r['cop_ds_lag_ms'], '+.0f')} |"
        )
    return "\n".join(lines)


def cycle_starts(result: RunResult, skip_s: float) -> np.ndarray:
    """The samples at which a gait cycle starts (the right sole's lift-off, the true left single
    support) after `skip_s`: a whole cycle between each two."""
    t, support = result.series["time"], result.series["support"]
    starts = np.nonzero((support[1:] == LEFT) & (support[:-1] != LEFT))[0] + 1
    return starts[t[starts] >= skip_s]


def cycle_profiles(
    result: RunResult, names: tuple[str, ...], skip_s: float = 10.0
) -> dict[str, np.ndarray]:
    """Each series averaged over gait cycles (from the right sole's lift-off, the true left single
    support, to the next), after `skip_s`, resampled on CYCLE_SAMPLES points of normalised cycle
    time."""
    s = result.series
    t, starts = s["time"], cycle_starts(result, skip_s)
    out: dict[str, np.ndarray] = {}
    u = np.linspace(0.0, 1.0, CYCLE_SAMPLES, endpoint=False)
    for name in names:
        values = np.asarray(s[name], dtype=float).reshape(len(t), -1)
        cycles = [
            np.stack(
                [
                    np.interp(u, np.linspace(0, 1, b - a, endpoint=False), values[a:b, k])
                    for k in range(values.shape[1])
                ],
                axis=1,
            )
            for a, b in itertools.pairwise(starts)
        ]
        out[name] = (
            np.nanmean(cycles, axis=0)
            if cycles
            else np.full((CYCLE_SAMPLES, values.shape[1]), np.nan)
        )
    return out


def ground_invariance(
    controller: str | None,
    seconds: float,
    workers: int | None = None,
    sets: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Fig. 1's claim on the three grounds' walks: see `invariance`."""
    jobs = [(name, (sets or {}) | {"seconds": seconds}, controller) for name, _ in GROUNDS]
    results = run_many(jobs, workers)
    return invariance(dict(zip((slope for _, slope in GROUNDS), results, strict=True)))


def invariance(walks_by_slope: dict[float, RunResult], skip_s: float = 10.0) -> dict[str, Any]:
    """Fig. 1's claim: the lateral CoP over a gait cycle is nearly the same on the three grounds
    while the joint angles differ. RMS differences of the cycle-averaged profiles (cycles after
    `skip_s`) from flat ground's, for the CoP [mm] and each compared joint [deg], with each
    profile's range. `walks_by_slope` holds a walk at -5, 0 and +5 degrees."""
    profiles = {}
    for slope, result in walks_by_slope.items():
        if result.outcome != "ok":
            raise RuntimeError(
                f"{result.scenario} at {slope:+g} deg: the walk ended '{result.outcome}', "
                "no gait cycle to compare"
            )
        p = cycle_profiles(result, ("true_cop", "qpos"), skip_s)
        adr = [7 + HINGES.index(j) for j in JOINTS]  # the scene's qpos: free joint, then HINGES
        profiles[slope] = {"lateral_CoP_mm": 1000.0 * p["true_cop"][:, 1]} | {
            j: np.degrees(p["qpos"][:, a]) for j, a in zip(JOINTS, adr, strict=True)
        }
    flat = profiles[0.0]
    out: dict[str, Any] = {
        "profiles": {k: {n: v.tolist() for n, v in d.items()} for k, d in profiles.items()}
    }
    for slope in (-5.0, 5.0):
        out[f"rms_vs_flat_{slope:+.0f}"] = {
            n: float(np.sqrt(np.mean((profiles[slope][n] - flat[n]) ** 2))) for n in flat
        }
    out["range_flat"] = {n: float(np.ptp(v)) for n, v in flat.items()}
    return out


def invariance_table(inv: dict[str, Any]) -> str:
    """`invariance`'s RMS differences from flat ground as a Markdown table, each in % of its
    range on flat ground."""
    names = list(inv["range_flat"])
    unit = {n: "mm" if n.endswith("_mm") else "deg" for n in names}
    head = " | ".join(n.removesuffix("_mm").replace("_", " ") for n in names)
    rows = [
        f"| {slope} deg | "
        + " | ".join(
            f"{inv[key][n]:.2f} {unit[n]} ({100 * inv[key][n] / inv['range_flat'][n]:.0f} %)"
            for n in names
        )
        + " |"
        for slope, key in (("-5", "rms_vs_flat_-5"), ("+5", "rms_vs_flat_+5"))
    ]
    return "\n".join(
        [f"| RMS difference from flat | {head} |", "|---" * (len(names) + 1) + "|", *rows]
    )


# --- the two-link model: eq. (15) over forces, Routh-Hurwitz over gains --------------------------

POSTURE_S = 20.0  # [s] long enough to settle after the force's step at 1 s
RH_S = 40.0  # [s] long enough for the slowest stable triple to settle within 0.02 deg
RH_LEAN_DEG = 2.0  # [deg] the initial lean the gains must recover from
RH_FRACTIONS = (-0.6, -0.2, 0.2, 0.4, 0.6, 0.8, 1.2, 1.6)
"""kf as fractions of the stable window's width: half inside, half outside, each >= 20 % of the
width away from its edges."""


def posture_job(fx: float, fz: float, seconds: float = POSTURE_S) -> Job:
    """The `pendulum` scenario (eq. 2) under a constant force (F_x, 0, F_z) [N] from 1 s."""
    return ("pendulum", {"seconds": seconds, "force_n": [fx, 0.0, fz]}, None)


def posture_row(p: PendulumParams, fx: float, fz: float, result: RunResult) -> dict[str, Any]:
    """Eq. (15)'s predicted angle beside the run's final angle, ankle torque and CoP."""
    summary = result.summary
    assert isinstance(summary, PendulumSummary), "eq. (15) is the two-link model's"
    final = summary.final
    return {
        "fx_n": fx,
        "fz_n": fz,
        "predicted_deg": math.degrees(equilibrium_angle(p, fx, fz)),
        "theta_deg": final.theta_deg,
        "ankle_torque_nm": final.ankle_torque_nm,
        "cop_mm": final.cop_mm,
        "outcome": result.outcome,
    }


def rh_point(p: PendulumParams, kp: float, kd: float, fraction: float) -> dict[str, Any]:
    """The gain triple with kf at `fraction` of the stable window's width for (kp, kd), with the
    Routh-Hurwitz verdict of eqs. (19)-(22) (no external force)."""
    lo, hi = kf_window(p, kp, kd, 0.0, 0.0)
    kf = lo + fraction * (hi - lo)
    return {
        "kp": kp,
        "kd": kd,
        "kf": kf,
        "fraction": fraction,
        "predicted": analyse(p, Gains(kp=kp, kd=kd, kf=kf)).stable,
    }


def rh_job(point: dict[str, Any], seconds: float = RH_S) -> Job:
    """The `pendulum` scenario with the point's gains, no force, from a RH_LEAN_DEG lean; its
    success criterion (at rest in the final 2 s) is the simulated verdict."""
    gains = {f"balance.{k}": point[k] for k in ("kp", "kd", "kf")}
    return (
        "pendulum",
        {"seconds": seconds, "force_n": [0.0, 0.0, 0.0], "initial_theta_deg": RH_LEAN_DEG} | gains,
        None,
    )


def rh_row(point: dict[str, Any], result: RunResult) -> dict[str, Any]:
    """The point with its simulated outcome: settled (`ok`), fell, or unsettled (still moving)."""
    return point | {
        "outcome": result.outcome,
        "fell_at_s": result.fell_at_s,
        "settled": result.outcome == "ok",
        "final_theta_deg": math.degrees(float(result.series["theta"][-1])),
    }
