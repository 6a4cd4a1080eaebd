"""The named analyses and studies a spec's `analysis = "<name>"` picks, each added by its own
module in `biped_sim.studies` (`ANALYSES.add(name, ...)`, as dm_control's `@SUITE.add`): import
`biped_sim.studies` before loading a spec that names one.

An analysis turns a sweep's runs into a table (and where it has one, a figure and its data),
written by `biped-sim sweep` beside the results file. It may ask each run for more than a
results file's figures: summary fields (`figures`), and what a function keeps of the whole run
in the worker (`keep`, a JSON cell). A study runs its own stages from the spec's `[study]` table
instead of a grid."""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Generic, TypeVar

from biped_sim.errors import ConfigError

if TYPE_CHECKING:
    from biped_sim.sim.run import RunResult
    from biped_sim.sweeping.spec import SweepSpec

Rows = list[dict[str, Any]]
Entry = TypeVar("Entry")


@dataclass(frozen=True)
class Tabulated:
    """An analysis's outcome: its Markdown table and the data it was made from (`--json`)."""

    table: str
    data: Any
    parts: dict[str, str] | None = None  # several tables, by their markers (`--page`)


@dataclass(frozen=True)
class Analysis:
    """A table of a spec's rows (in the spec's run order), and what each run must keep for it."""

    tabulate: Callable[[SweepSpec, Rows], Tabulated]
    figures: tuple[str, ...] = ()  # summary fields each row holds beyond the results file's
    keep: Callable[[RunResult], Any] | None = None  # what a run keeps in the `kept` column
    figure: Callable[[Any, str], None] | None = None  # draws `Tabulated.data` to a PNG path
    laid_out: bool = False  # the spec's `[table]` lays out its runs


def as_saved(out: dict[str, Any]) -> dict[str, Any]:
    """A saved study as it is: each row judged when it ran."""
    return out


@dataclass(frozen=True)
class Study:
    """An analysis that runs its own stages from a spec's `[study]` table (`study_spec`), where
    what it runs next depends on what it has run."""

    plan: type  # the `[study]` table's schema
    run: Callable[[Any, int | None], dict[str, Any]]  # (plan, workers) -> the study, judged
    tabulate: Callable[[dict[str, Any]], str]  # the study's Markdown table
    rejudge: Callable[[dict[str, Any]], dict[str, Any]] = as_saved  # a saved study, judged again


class Registry(Mapping[str, Entry], Generic[Entry]):
    """Entries by the name a spec gives, each added once by the module that defines it."""

    def __init__(self) -> None:
        self._entries: dict[str, Entry] = {}

    def add(self, name: str, entry: Entry) -> Entry:
        """Register `entry` as `name` (a name taken already is a programming error)."""
        if name in self._entries:
            raise ValueError(f"{name!r} is registered already")
        self._entries[name] = entry
        return entry

    def __getitem__(self, name: str) -> Entry:
        return self._entries[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)


ANALYSES: Registry[Analysis] = Registry()
"""Every analysis by the name a spec gives."""
STUDIES: Registry[Study] = Registry()
"""Every study by the name a spec gives."""


def analysis_of(spec: SweepSpec) -> Analysis | None:
    """The spec's analysis, if it names one."""
    return None if spec.analysis is None else ANALYSES[spec.analysis]


def check_name(source: str, name: str | None, table: Any, swept: list[str]) -> None:
    """A spec's `analysis` is one of ANALYSES, and its `[table]` is there exactly when the
    analysis lays one out, over swept keys (a one-line `ConfigError` otherwise)."""
    if name is not None and name not in ANALYSES:
        raise ConfigError(
            source,
            "analysis",
            f"expected one of {', '.join(sorted([*ANALYSES, *STUDIES]))} (got {name!r})",
        )
    wants = name is not None and ANALYSES[name].laid_out
    if (table is not None) != wants:
        expected = f"expected {'a' if wants else 'no'} [table] with analysis {name!r}"
        raise ConfigError(source, "table", expected)
    for key in [*table.across, table.down] if table is not None else []:
        if key not in swept:
            raise ConfigError(source, "table", f"expected keys the spec sweeps (got {key!r})")
