"""Named analyses: what a sweep spec's `analysis = "<name>"` makes of its runs, a table (and
where it has one, a figure and its data), written by `biped-sim sweep` beside the results file.

An analysis may ask each run for more than a results file's figures: summary fields
(`figures`), and what a function keeps of the whole run in the worker (`keep`, a JSON cell).
A study (`STUDIES`) runs its own stages from the spec's `[study]` table instead of a grid."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from biped_sim.errors import ConfigError
from biped_sim.experiments import (
    ablation,
    attribution,
    contacts,
    convergence,
    convergence_table,
    departures,
    frontier,
    held_phases,
    invariance,
    real,
    speedup,
    standing,
    transients,
    two_link_studies,
    walks,
)

if TYPE_CHECKING:
    from biped_sim.experiments.sweep_spec import SweepSpec
    from biped_sim.sim.run import RunResult

Rows = list[dict[str, Any]]


@dataclass(frozen=True)
class Analysed:
    """An analysis's outcome: its Markdown table and the data it was made from (`--json`)."""

    table: str
    data: Any
    parts: dict[str, str] | None = None  # several tables, by their markers (`--page`)


@dataclass(frozen=True)
class Analysis:
    """A table of a spec's rows (in the spec's run order), and what each run must keep for it."""

    tabulate: Callable[[SweepSpec, Rows], Analysed]
    figures: tuple[str, ...] = ()  # summary fields each row holds beyond the results file's
    keep: Callable[[RunResult], Any] | None = None  # what a run keeps in the `kept` column
    figure: Callable[[Any, str], None] | None = None  # draws `Analysed.data` to a PNG path
    laid_out: bool = False  # the spec's `[table]` lays out its runs


ANALYSES = {
    "ablation": Analysis(ablation.tabulate),
    "attribution": Analysis(attribution.tabulate, figure=attribution.figure),
    "contacts": Analysis(contacts.tabulate, figures=contacts.FIGURES, keep=contacts.keep),
    "walks": Analysis(walks.tabulate, figures=walks.MORE_FIGURES),
    "invariance": Analysis(invariance.tabulate, keep=invariance.keep, figure=invariance.figure),
    "departures": Analysis(departures.tabulate),
    "speedup": Analysis(speedup.tabulate),
    "transients": Analysis(transients.tabulate, figures=transients.FIGURES),
    "frontier": Analysis(frontier.tabulate, laid_out=True),
    "real": Analysis(real.tabulate_alone),
    "real_geared": Analysis(real.tabulate_geared),
}
"""Every analysis by the name a spec gives."""


@dataclass(frozen=True)
class Study:
    """An analysis that runs its own stages from a spec's `[study]` table (`study_spec`), where
    what it runs next depends on what it has run."""

    plan: type  # the `[study]` table's schema
    run: Callable[[Any, int | None], dict[str, Any]]  # (plan, workers) -> the study, judged
    rejudge: Callable[[dict[str, Any]], dict[str, Any]]  # a saved study, judged again
    tabulate: Callable[[dict[str, Any]], str]  # the study's Markdown table


STUDIES = {
    "convergence": Study(
        convergence.Library, convergence.study, convergence.rejudge, convergence_table.study_table
    ),
    "posture": Study(
        two_link_studies.PosturePlan,
        two_link_studies.posture_study,
        two_link_studies.saved,
        two_link_studies.posture_table,
    ),
    "routh_hurwitz": Study(
        two_link_studies.RouthHurwitzPlan,
        two_link_studies.rh_study,
        two_link_studies.saved,
        two_link_studies.rh_table,
    ),
    "tuning": Study(
        two_link_studies.TuningPlan,
        two_link_studies.tuning_study,
        two_link_studies.saved,
        two_link_studies.tuning_table,
    ),
    "standing": Study(
        standing.StandingPlan, standing.study, two_link_studies.saved, standing.table
    ),
    "held_phases": Study(
        held_phases.HeldPlan, held_phases.study, two_link_studies.saved, held_phases.held_table
    ),
}
"""Every study by the name a spec gives."""


def analysis_of(spec: SweepSpec) -> Analysis | None:
    """The spec's analysis, if it names one."""
    return None if spec.analysis is None else ANALYSES[spec.analysis]


def check_name(source: str, name: str | None, table: Any, swept: list[str]) -> None:
    """A spec's `analysis` is one of ANALYSES, and its `[table]` is there exactly when the
    analysis lays one out, over swept keys (a one-line `ConfigError` otherwise)."""
    if name is not None and name not in ANALYSES:
        raise ConfigError(
            source, "analysis", f"expected one of {', '.join([*ANALYSES, *STUDIES])} (got {name!r})"
        )
    wants = name is not None and ANALYSES[name].laid_out
    if (table is not None) != wants:
        expected = f"expected {'a' if wants else 'no'} [table] with analysis {name!r}"
        raise ConfigError(source, "table", expected)
    for key in [*table.across, table.down] if table is not None else []:
        if key not in swept:
            raise ConfigError(source, "table", f"expected keys the spec sweeps (got {key!r})")


def in_order(spec: SweepSpec, rows: Rows) -> Rows:
    """The rows of the spec's own runs in the order the spec lists them, each followed by its
    edge replicas (`edge_replicas`) in their order."""
    from biped_sim.experiments.sweep_spec import REPLICA, run_key

    by_run: dict[str, list[tuple[int, dict[str, Any]]]] = {}
    for r in rows:
        overrides = dict(r["overrides"])
        k = overrides.pop(REPLICA, 0) if spec.edge_replicas else 0
        by_run.setdefault(run_key(overrides), []).append((k, r))
    return [
        r for run in spec.runs() for _, r in sorted(by_run.get(run.key, []), key=lambda x: x[0])
    ]
