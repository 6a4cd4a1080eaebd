"""The search (`biped-sim tune`): trials asked of an Optuna study, each run as one job (its cells
in turn, stopping at a cell it fails that the best trials pass) on a process pool or a Dask
cluster, and told back into the study's journal in `DIR/study.log` as each finishes, so that
Ctrl-C loses only the trials in flight and the same command resumes.

The sampler is Optuna's TPE (`spec.sampler`; "random" for a baseline): it takes the search
space's floats, logs, integers and choices alike, learns from pruned trials (by how far they
got), and with its constant liar keeps parallel trials apart. The base controller's own values
are the study's first trial, so the best is never worse than the base on the cells. The
sampler's seed is the spec's plus the trials already in the study: a resumed search draws anew.
With one worker, a spec and a seed give the same trials on every machine; with more, which
trial finishes first (and so what the sampler has seen) depends on timing.
"""

from __future__ import annotations

import contextlib
import logging
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import optuna
from optuna.distributions import (
    BaseDistribution,
    CategoricalDistribution,
    FloatDistribution,
    IntDistribution,
)
from optuna.storages.journal import JournalFileBackend, JournalStorage
from optuna.trial import FrozenTrial, TrialState
from tqdm import tqdm

from biped_sim.errors import ConfigError
from biped_sim.sweeping.pool import Job, abandon, pool_size, run_figures, worker_start
from biped_sim.tune.score import MORE, CellResult, cell_result, trial_value
from biped_sim.tune.spec import Cell, Key, Score, TuneSpec

STUDY = "tune"
"""The study's name in its storage."""
STORAGE = "study.log"
"""The study's journal file in the output folder."""
FINISHED = (TrialState.COMPLETE, TrialState.PRUNED)


@dataclass(frozen=True)
class TrialJob:
    """A trial as a worker runs it: the controller keys it sets, its cells in order, and the
    cells whose failure stops it."""

    number: int
    params: dict[str, Any]
    cells: tuple[Cell, ...]
    prune: frozenset[str]
    score: Score


@dataclass(frozen=True)
class TrialOutcome:
    """A trial's cells as run (all, or up to the one it was pruned at)."""

    number: int
    results: tuple[CellResult, ...]
    pruned_at: str | None
    wall_s: float  # [s] the worker's time on it


def with_params(job: Job, params: dict[str, Any]) -> Job:
    """A cell's job with a trial's controller keys set."""
    scenario, overrides, controller = job
    return scenario, overrides | params, controller


def evaluate(job: TrialJob) -> TrialOutcome:
    """Run a trial's cells in order, stopping after a failed cell in `job.prune`."""
    start = time.perf_counter()
    results = []
    for cell in job.cells:
        runs = [run_figures(with_params(j, job.params), MORE) for j in cell.jobs]
        results.append(cell_result(cell, runs, job.score))
        if not results[-1].passed and cell.name in job.prune:
            return TrialOutcome(job.number, tuple(results), cell.name, time.perf_counter() - start)
    return TrialOutcome(job.number, tuple(results), None, time.perf_counter() - start)


def distribution(key: Key) -> BaseDistribution:
    """The Optuna distribution of a key of the search space."""
    if key.kind == "choice":
        return CategoricalDistribution(key.values)
    low, high = key.values
    if key.kind == "int":
        return IntDistribution(low, high)
    return FloatDistribution(low, high, log=key.kind == "log")


def in_space(space: dict[str, Key], values: dict[str, Any]) -> bool:
    """Whether each value lies in its key's range (or among its choices)."""
    return all(space[name].contains(value) for name, value in values.items())


def storage(out: Path) -> JournalStorage:
    """The study's storage: the journal file in `out`."""
    out.mkdir(parents=True, exist_ok=True)
    return JournalStorage(JournalFileBackend(str(out / STORAGE)))


def open_study(spec: TuneSpec, out: Path) -> optuna.Study:
    """The study in `out`, made for `spec` or resumed (another spec's is a `ConfigError`);
    trials a stopped process left running are failed, and a new study's first trial is the
    base controller's values where they lie in the space."""
    optuna.logging.set_verbosity(logging.WARNING)
    store = storage(out)
    names = [s.study_name for s in store.get_all_studies()]
    study = optuna.create_study(
        study_name=STUDY, storage=store, direction="maximize", load_if_exists=True
    )
    made_for = study.user_attrs.get("spec")
    if STUDY in names and made_for != spec.digest:
        raise ConfigError(
            "--out",
            None,
            f"expected a study of {spec.path.name} (it holds another spec's) (got '{out}')",
        )
    if STUDY not in names:
        study.set_user_attr("spec", spec.digest)
        if in_space(spec.space, spec.base):
            study.enqueue_trial(spec.base, user_attrs={"base": True})
        for point in spec.start:
            study.enqueue_trial(point)
    for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        study.tell(t.number, state=TrialState.FAIL)
    seed = spec.seed + len(study.trials)
    sampler: optuna.samplers.BaseSampler = (
        optuna.samplers.TPESampler(seed=seed)
        if spec.sampler == "tpe"
        else optuna.samplers.RandomSampler(seed=seed)
    )
    return optuna.load_study(study_name=STUDY, storage=store, sampler=sampler)


def cell_order(spec: TuneSpec, trials: list[FrozenTrial]) -> tuple[Cell, ...]:
    """The cells cheapest and most often failed first: by simulated seconds over the share of
    the finished trials that failed each (Laplace's rule), then in the spec's order."""

    def key(item: tuple[int, Cell]) -> tuple[float, int]:
        i, cell = item
        passed = [t.user_attrs["passed"].get(cell.name) for t in trials]
        passed = [p for p in passed if p is not None]
        failing = (passed.count(False) + 1) / (len(passed) + 2)
        return cell.cost_s / failing, i

    return tuple(c for _, c in sorted(enumerate(spec.cells), key=key))


def prune_set(spec: TuneSpec, trials: list[FrozenTrial]) -> frozenset[str]:
    """The cells each of the `pruning.top` best complete trials passed (none before there are
    that many)."""
    top = spec.pruning.top
    complete = [t for t in trials if t.state == TrialState.COMPLETE]
    best = sorted(complete, key=lambda t: -float(t.value))[:top]  # type: ignore[arg-type]
    if top == 0 or len(best) < top:
        return frozenset()
    return frozenset(
        c.name for c in spec.cells if all(t.user_attrs["passed"][c.name] for t in best)
    )


def tell(study: optuna.Study, spec: TuneSpec, trial: optuna.Trial, outcome: TrialOutcome) -> None:
    """Record a trial's cells (each's runs, score and pass) and tell its value, or that it was
    pruned (its running score after each cell reported, as far as it got)."""
    trial.set_user_attr("passed", {r.name: r.passed for r in outcome.results})
    trial.set_user_attr("scores", {r.name: r.score for r in outcome.results})
    trial.set_user_attr("runs", {r.name: list(r.runs) for r in outcome.results})
    trial.set_user_attr("wall_s", outcome.wall_s)
    if outcome.pruned_at is None:
        results = {r.name: r for r in outcome.results}
        study.tell(trial, trial_value(spec.cells, results))
        return
    for step, _ in enumerate(outcome.results):
        done = outcome.results[: step + 1]
        trial.report(sum(r.score for r in done) / len(spec.cells), step)
    trial.set_user_attr("pruned_at", outcome.pruned_at)
    study.tell(trial, state=TrialState.PRUNED)


@dataclass(frozen=True)
class Searched:
    """What a search added: trials told (finished or failed), and whether Ctrl-C stopped it."""

    told: int
    interrupted: bool


def ask(
    study: optuna.Study, spec: TuneSpec, space: dict[str, Any]
) -> tuple[optuna.Trial, TrialJob]:
    """The next trial and its job: its cells in the order the finished trials prune best."""
    trial = study.ask(space)
    history = study.get_trials(deepcopy=False, states=FINISHED)
    order, pruned = cell_order(spec, history), prune_set(spec, history)
    return trial, TrialJob(trial.number, trial.params, order, pruned, spec.score)


def told_outcome(
    study: optuna.Study, spec: TuneSpec, trial: optuna.Trial, future: Future[TrialOutcome]
) -> None:
    """Tell the study a finished trial's outcome, or that it failed (its error kept)."""
    error = future.exception()
    if error is None:
        tell(study, spec, trial, future.result())
    else:
        trial.set_user_attr("error", f"{type(error).__name__}: {error}")
        study.tell(trial, state=TrialState.FAIL)


def search(
    spec: TuneSpec,
    study: optuna.Study,
    trials: int,
    workers: int | None,
    executor: Callable[[], Executor] | None,
    progress: bool,
) -> Searched:
    """Ask and run `trials` more trials, `workers` at a time (default: the cores), telling each
    as it finishes; Ctrl-C fails every trial it asked that is still running, and stops."""
    space = {k: distribution(v) for k, v in spec.space.items()}
    n = pool_size(range(trials), workers)
    make = executor or (lambda: ProcessPoolExecutor(max_workers=n, initializer=worker_start))
    pool, flight = make(), dict[Future[TrialOutcome], optuna.Trial]()
    asked = told = 0
    first = len(study.get_trials(deepcopy=False))  # the number of this search's first trial
    bar = tqdm(total=trials, desc="trials", unit="trial", disable=not progress)
    try:
        while told < trials:
            while asked < trials and len(flight) < n:
                trial, job = ask(study, spec, space)
                flight[pool.submit(evaluate, job)] = trial
                asked += 1
            done, _ = wait(flight, return_when=FIRST_COMPLETED)
            for future in done:
                told_outcome(study, spec, flight.pop(future), future)
                told += 1
                bar.update()
                with contextlib.suppress(ValueError):  # no complete trial yet
                    bar.set_postfix(best=f"{study.best_value:.3f}")
            if any(isinstance(f.exception(), BrokenProcessPool) for f in done):
                for trial in flight.values():  # lost with the pool
                    study.tell(trial, state=TrialState.FAIL)
                    told += 1
                    bar.update()
                flight.clear()
                pool.shutdown(wait=False)
                pool = make()
    except KeyboardInterrupt:
        abandon(pool)
        for running in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
            if running.number >= first:  # asked by this search: in flight, asked or being told
                study.tell(running.number, state=TrialState.FAIL)
        bar.close()
        return Searched(told, True)
    pool.shutdown(wait=True)
    bar.close()
    return Searched(told, False)


def finished(study: optuna.Study) -> list[FrozenTrial]:
    """The study's finished trials (complete or pruned)."""
    return study.get_trials(deepcopy=False, states=FINISHED)
