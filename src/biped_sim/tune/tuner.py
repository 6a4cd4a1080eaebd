"""`tune`: a tune spec's search into its folder, resumed where the folder holds its study, then
the folder's outputs (`report.write_outputs`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from biped_sim.errors import Interrupted
from biped_sim.sweeping.pool import cluster
from biped_sim.tune.report import write_outputs
from biped_sim.tune.spec import TuneSpec
from biped_sim.tune.study import STORAGE, finished, open_study, search


def tune(
    spec: TuneSpec,
    out: Path,
    trials: int,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Add `trials` trials to the study in `out` (made for `spec` if there is none) on a process
    pool of `workers` (default: the cores) or on the Dask `scheduler`; then write the folder's
    outputs and return the summary. Ctrl-C keeps the finished trials, writes the outputs but the
    held-out runs, and raises `Interrupted`."""
    study = open_study(spec, out)
    with cluster(scheduler, workers) as (executor, at_once):
        searched = search(spec, study, trials, at_once, executor, progress)
        summary = write_outputs(spec, study, out, at_once, executor, not searched.interrupted)
    if searched.interrupted:
        raise Interrupted(
            f"{len(finished(study))} finished trials kept in {out / STORAGE} "
            "(the same command resumes)"
        )
    return summary
