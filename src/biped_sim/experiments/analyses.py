"""Named analyses: what a sweep spec's `analysis = "<name>"` makes of its runs, a table (and
where it has one, a figure and its data), written by `biped-sim sweep` beside the results file.

An analysis may ask each run for more than a results file's figures: summary fields
(`figures`), and what a function keeps of the whole run in the worker (`keep`, a JSON cell)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from biped_sim.errors import ConfigError
from biped_sim.experiments import ablation, departures, invariance, walks

if TYPE_CHECKING:
    from biped_sim.experiments.sweep_spec import SweepSpec
    from biped_sim.sim.run import RunResult

Rows = list[dict[str, Any]]


@dataclass(frozen=True)
class Analysed:
    """An analysis's outcome: its Markdown table and the data it was made from (`--json`)."""

    table: str
    data: Any


@dataclass(frozen=True)
class Analysis:
    """A table of a spec's rows (in the spec's run order), and what each run must keep for it."""

    analyse: Callable[[SweepSpec, Rows], Analysed]
    figures: tuple[str, ...] = ()  # summary fields each row holds beyond the results file's
    keep: Callable[[RunResult], Any] | None = None  # what a run keeps in the `kept` column
    figure: Callable[[Any, str], None] | None = None  # draws `Analysed.data` to a PNG path


ANALYSES = {
    "ablation": Analysis(ablation.analyse),
    "walks": Analysis(walks.analyse, figures=walks.MORE_FIGURES),
    "invariance": Analysis(invariance.analyse, keep=invariance.keep, figure=invariance.figure),
    "departures": Analysis(departures.analyse),
}
"""Every analysis by the name a spec gives."""


def analysis_of(spec: SweepSpec) -> Analysis | None:
    """The spec's analysis, if it names one."""
    return None if spec.analysis is None else ANALYSES[spec.analysis]


def check_name(source: str, name: str | None) -> None:
    """A spec's `analysis` is one of ANALYSES (a one-line `ConfigError` otherwise)."""
    if name is not None and name not in ANALYSES:
        raise ConfigError(
            source, "analysis", f"expected one of {', '.join(ANALYSES)} (got {name!r})"
        )


def in_order(spec: SweepSpec, rows: Rows) -> Rows:
    """The rows of the spec's own runs (no replicas), in the order the spec lists its runs."""
    from biped_sim.experiments.sweep_spec import run_key

    by_key = {run_key(r["overrides"]): r for r in rows}
    return [by_key[run.key] for run in spec.runs() if run.key in by_key]
