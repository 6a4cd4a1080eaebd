"""A sweep spec's runs into its results file: its grid and random samples, then the replicas of
its runs at an edge, on a process pool or a Dask cluster; the Routh-Hurwitz window drawn over a
two-link sweep of the gains."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from biped_sim.control.pendulum.settings import PendulumController
from biped_sim.control.stability import kf_window
from biped_sim.errors import Interrupted
from biped_sim.sim.model import PendulumParams, load_scene
from biped_sim.sweeping.edge_replicas import at_edges, in_order
from biped_sim.sweeping.pool import (
    Failed,
    cluster,
    pool_size,
    run_each,
    run_figures,
    sigint_held,
)
from biped_sim.sweeping.registry import Analysis, Tabulated, analysis_of
from biped_sim.sweeping.results_file import ResultsFile, read_rows
from biped_sim.sweeping.spec import Run, SweepSpec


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
    analysis = analysis_of(spec)
    asks, kept = (analysis.figures, analysis.keep is not None) if analysis else ((), False)
    results = ResultsFile(out / f"{spec.path.stem}.csv", spec.axes, asks, kept)
    with cluster(scheduler, workers) as (executor, at_once):
        made, of, stopped = _run_rows(
            spec, results, spec.runs(), spec.path.stem, at_once, executor, progress
        )
        while spec.edge_replicas and not stopped:  # until the replicas move no edge
            edges = at_edges(spec, read_rows(results.path))
            more, extra, stopped = _run_rows(
                spec, results, edges, "edges", at_once, executor, progress
            )
            made, of = made + more, of + extra
            if not extra:
                break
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
    analysis = analysis_of(spec)
    run = run_figures if analysis is None else partial(run_figures, **kept_for(analysis))
    each = run_each(run, jobs, pool_size(jobs, workers), executor)
    bar = tqdm(total=len(jobs), desc=desc, unit="run", disable=not progress)
    interrupted = False
    try:
        for i, figures in each:
            if isinstance(figures, Failed):
                figures = figures.figures
            with sigint_held():
                results.append(spec_row(spec, todo[i], figures))
                made += 1
            bar.update()
    except KeyboardInterrupt:
        interrupted = True
    finally:
        with sigint_held(replay=not interrupted):  # one Ctrl-C stops it all, the next is moot
            each.close()  # stops the pool and its workers, unless it ran to its end
            bar.close()
    return made, len(jobs), interrupted


def kept_for(analysis: Analysis) -> dict[str, Any]:
    """What `pool.figures` keeps of each run for `analysis`."""
    return {"more": analysis.figures, "keep": analysis.keep}


def spec_row(spec: SweepSpec, run: Run, figures: dict[str, Any]) -> dict[str, Any]:
    """A results file's row: the spec's scenario and controller, the run's swept values, its
    figures (`pool.figures`) and its overrides."""
    identity = {"scenario": spec.scenario, "controller": spec.controller}
    return identity | run.params | figures | {"overrides": run.overrides}


def analyse(spec: SweepSpec, rows: list[dict[str, Any]]) -> Tabulated:
    """The spec's analysis of a results file's `rows` (those of its own runs, in its order)."""
    analysis = analysis_of(spec)
    assert analysis is not None, f"{spec.path}: no analysis"
    return analysis.tabulate(spec, in_order(spec, rows))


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
    scenario, controller = spec.settings(spec.fixed)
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
