"""Runs in parallel: a job (scenario, overrides, controller) run in this process or on a process
pool (or a Dask cluster's executor) with a progress bar; a worker that dies is found and its
job recorded as failed; Ctrl-C stops the pool and its workers."""

from __future__ import annotations

import contextlib
import os
import signal
import threading
import time
from collections import deque
from collections.abc import Callable, Generator, Iterator, Sequence, Sized
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

from tqdm import tqdm

from biped_sim.errors import ConfigError
from biped_sim.run_settings import load_settings
from biped_sim.sim.run import RunResult, simulate
from biped_sim.sweeping.results_file import KEPT, SUMMARY_COLUMNS

Job = tuple[str, dict[str, Any], str | None]
"""A run: scenario name or path, dotted-key overrides, controller (None: the scenario's)."""


def run_job(job: Job) -> RunResult:
    """Run one job in this process."""
    scenario_name, overrides, controller = job
    scenario, settings, spath, cpath = load_settings(scenario_name, overrides, controller)
    return simulate(scenario, settings, (spath.stem, cpath.stem))


def pool_size(jobs: Sized, workers: int | None) -> int:
    """The jobs run at once: `workers`, or one per core; no more than the jobs, at least one."""
    return max(1, min(len(jobs), workers or os.cpu_count() or 1))


def figures(
    result: RunResult, more: tuple[str, ...] = (), keep: Callable[[RunResult], Any] | None = None
) -> dict[str, Any]:
    """What a sweep's results file holds of a run: its summary's SUMMARY_COLUMNS and the `more` an
    analysis asks for, and with `keep` what that keeps of the whole run (`kept`)."""
    summary = result.summary
    out = {k: summary.get(k) for k in (*SUMMARY_COLUMNS, *more)}
    out["unmet"] = "; ".join(summary.unmet)
    if summary.warning:
        w = summary.warning
        out["warning"] = f"{w['kind']} at {w['at_s']:.4f} s: {w['text']}"
    if keep is not None:
        out[KEPT] = keep(result)
    return out


def run_figures(
    job: Job, more: tuple[str, ...] = (), keep: Callable[[RunResult], Any] | None = None
) -> dict[str, Any]:
    """Run a job and keep only its `figures`."""
    return figures(run_job(job), more, keep)


@dataclass(frozen=True)
class Failed:
    """A job that raised, or whose worker process died."""

    error: str

    @property
    def figures(self) -> dict[str, Any]:
        """What a results row holds of it in place of a run's figures."""
        return {"outcome": "failed", "success": False, "error": self.error}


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


def worker_start() -> None:
    """A pool worker's start: Ctrl-C is the parent's to handle (it stops the workers), and the
    worker ends itself should the parent die without stopping it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_watch_parent, args=(os.getppid(),), daemon=True).start()


@contextlib.contextmanager
def sigint_held(replay: bool = True) -> Iterator[None]:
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


def abandon(pool: Executor) -> None:
    """Stop a pool at once, deaf to another Ctrl-C: cancel the jobs not started and end the
    worker processes running the others (a process pool's workers, which its shutdown would
    wait for; a Dask cluster's own workers drop the jobs cancelled, a running one at its end)."""
    processes = list((getattr(pool, "_processes", None) or {}).values())  # ProcessPoolExecutor's
    with sigint_held(replay=False):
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
    make = executor or (lambda: ProcessPoolExecutor(max_workers=workers, initializer=worker_start))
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
        abandon(pool)
        raise
    pool.shutdown(wait=True)


CONNECT_TIMEOUT = "10s"  # to reach a Dask scheduler


@contextlib.contextmanager
def cluster(
    scheduler: str | None, workers: int | None
) -> Iterator[tuple[Callable[[], Executor] | None, int | None]]:
    """(the executor maker `run_each` takes, the workers) on the Dask scheduler at `scheduler`
    (`workers` default: its threads), or (None: a process pool, `workers`) without one; a
    scheduler that cannot be reached is a `ConfigError` on --scheduler."""
    if scheduler is None:
        yield None, workers
        return
    from dask.distributed import Client

    try:
        client = Client(scheduler, timeout=CONNECT_TIMEOUT)
    except (OSError, ValueError) as e:
        message = str(e).replace("\n", " ")
        raise ConfigError(
            "--scheduler", scheduler, f"expected a Dask scheduler ({message})"
        ) from None
    try:
        yield (lambda: client.get_executor(pure=False)), workers or sum(client.nthreads().values())
    finally:
        client.close()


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
