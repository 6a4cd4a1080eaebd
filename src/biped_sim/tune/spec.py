"""Tune specs: a base controller file, a search space over its dotted keys, and the cells (runs
as a sweep's: a scenario with flags and `--set` keys) whose ground-truth summaries score a
trial. At its simplest (`tunes/quick.toml`):

    controller = "walk"                 # the base: a name in controllers/ or a path
    scenario = "flat"                   # the cells' scenario unless a cell names its own
    seconds = 5.0                       # the cells' simulated time unless a cell sets its own
    [space]                             # each key one of float, log, int or choice
    "hips.swing_rad" = { float = [0.08, 0.12] }
    "filter.cutoff_hz" = { log = [10.0, 40.0] }
    [[cells]]                           # the objective's cells, run in the order that prunes most
    name = "uphill 8"
    set = { slope = 8.0 }               # run flags' names or the dotted names --set takes
    replicas = 2                        # runs it as replicas 1 and 2: one lucky draw wins nothing
    [[held_out]]                        # judged on the best file after the search, never searched
    name = "uphill 9"
    set = { slope = 9.0 }

Optional: `sampler` ("tpe", the default, or "random"), `seed` (0), a `[score]` table (`Score`),
a `[pruning]` table (`Pruning`), and per cell `seconds`, `scenario`, `weight` (1) and `target`
(the target it is a cell of, default its name: the report counts the targets each trial holds,
all their cells passed, and their Pareto front).
`start`, a list of tables of the space's keys, is trials the study runs first, after the base's
(the keys left out at the base's values): a known good file to search from. `base = "quick"`
lays the spec on another, as sweep specs do.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import Field

from biped_sim.errors import ConfigError
from biped_sim.paths import TUNE_DIR
from biped_sim.run_settings import load_settings
from biped_sim.scenario import Scenario, Success
from biped_sim.settings_files import _Settings, is_number, read_layered, validate
from biped_sim.sweeping.pool import Job
from biped_sim.sweeping.spec import REPLICA, controller_from, override_key
from biped_sim.sweeping.spec_file import checked

KINDS = ("float", "log", "int", "choice")
"""How a key of the search space is drawn: uniform, log-uniform, an integer, one of a list."""


class Key(_Settings):
    """One key of the search space: exactly one of its kinds, `[low, high]` or the choices."""

    uniform: list[float] | None = Field(None, alias="float", min_length=2, max_length=2)
    log: list[float] | None = Field(None, min_length=2, max_length=2)
    integer: list[int] | None = Field(None, alias="int", min_length=2, max_length=2)
    choice: list[Any] | None = Field(None, min_length=1)

    def problem(self) -> str | None:
        """What is wrong with the key, if anything: not one kind, or bounds out of order."""
        given = [k for k in KINDS if self._bounds(k) is not None]
        if len(given) != 1:
            return f"expected exactly one of {', '.join(KINDS)} (got {len(given)})"
        bounds = self._bounds(given[0]) or []
        if given[0] != "choice" and not bounds[0] < bounds[1]:
            return f"expected low < high (got {bounds})"
        if given[0] == "log" and bounds[0] <= 0.0:
            return f"expected log bounds above 0 (got {bounds})"
        return None

    def _bounds(self, kind: str) -> list[Any] | None:
        return getattr(self, {"float": "uniform", "int": "integer"}.get(kind, kind))

    @property
    def kind(self) -> str:
        return next(k for k in KINDS if self._bounds(k) is not None)

    def contains(self, value: Any) -> bool:
        """Whether `value` lies in the key's range (or among its choices)."""
        if self.kind == "choice":
            return value in self.values
        return is_number(value) and self.values[0] <= value <= self.values[1]

    @property
    def values(self) -> list[Any]:
        """The values that bound the key: its ends, or every choice."""
        return list(self._bounds(self.kind) or [])


class Score(_Settings):
    """How a run scores (`score.run_score`): the weights of its terms, each from the run's
    ground-truth figures against its scenario's criterion."""

    met: float = Field(1.0, ge=0.0)  # the criterion met (not fallen, every part)
    survived: float = Field(0.5, ge=0.0)  # x the share of the run before a fall (1 without)
    speed: float = Field(0.25, ge=0.0)  # x (speed / the criterion's - 1) within -1..1
    clearance: float = Field(0.0, ge=0.0)  # x (swing clearance / the criterion's - 1) within -1..1
    cop_error: float = Field(
        0.0, ge=0.0
    )  # - x the double support's CoP RMS error / 50 mm, at most 1


class Pruning(_Settings):
    """A trial stops at a cell it fails that each of the `top` best finished trials passed (0:
    never), once `top` trials have finished every cell."""

    top: int = Field(3, ge=0, le=100)


class CellFile(_Settings):
    name: str = Field(min_length=1)
    target: str | None = None  # the target it is a cell of (default: its own name)
    scenario: str | None = None  # default: the spec's
    seconds: float | None = Field(None, gt=0.0, le=600.0)  # default: the spec's
    set: dict[str, Any] = Field(default_factory=dict)
    replicas: int = Field(0, ge=0, le=100)  # 0: the run as it is; n: its replicas 1 to n
    weight: float = Field(1.0, gt=0.0)


class SpecFile(_Settings):
    controller: str = Field(min_length=1)
    scenario: str = Field("flat", min_length=1)
    seconds: float | None = Field(None, gt=0.0, le=600.0)
    sampler: Literal["tpe", "random"] = "tpe"
    seed: int = Field(0, ge=0)
    space: dict[str, Key] = Field(min_length=1)
    score: Score = Field(default_factory=Score)
    pruning: Pruning = Field(default_factory=Pruning)
    cells: list[CellFile] = Field(min_length=1)
    held_out: list[CellFile] = Field(default_factory=list)
    start: list[dict[str, Any]] = Field(default_factory=list)  # trials after the base's


@dataclass(frozen=True)
class Cell:
    """A cell as it runs: its jobs (one, or its replicas) and its scenario's criterion."""

    name: str
    target: str  # the target it is a cell of: a target is held when all its cells pass
    keys: str  # its flags and keys as the spec sets them
    jobs: tuple[Job, ...]
    seconds: float  # [s] simulated per run
    success: Success
    weight: float
    draws: frozenset[tuple[int, int]]  # its runs' load-cell noise streams: (seed, replica)
    push_s: float | None  # [s] its push's instant; None: no push

    @property
    def cost_s(self) -> float:
        """[s] simulated by the cell's runs."""
        return self.seconds * len(self.jobs)


@dataclass(frozen=True)
class TuneSpec:
    """A validated tune spec."""

    path: Path
    controller: str  # the base, a shipped name or an absolute path
    sampler: str
    seed: int
    space: dict[str, Key]
    base: dict[str, Any]  # the base controller's value of each key
    start: tuple[dict[str, Any], ...]  # the trials the study runs after the base's, in order
    score: Score
    pruning: Pruning
    cells: tuple[Cell, ...]
    held_out: tuple[Cell, ...]

    @property
    def digest(self) -> str:
        """What the study's trials mean: the base, the space, the cells' jobs and the score; a
        study made under another digest is another spec's."""
        what = {
            "controller": self.controller,
            "space": {k: [v.kind, v.values] for k, v in self.space.items()},
            "cells": [[c.name, c.weight, c.jobs] for c in self.cells],
            "score": self.score.model_dump(),
        }
        text = json.dumps(what, sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def load_tune_spec(path: Path, sets: dict[str, Any] | None = None) -> TuneSpec:
    """Read and check a tune spec: its structure, each cell's runs, and each key's ends (or
    choices) in the base controller; each error one line naming the spec, its key and what was
    expected. `sets` (`--set`, scenario keys) join every cell's, under the cell's own."""
    source = str(path)
    data: SpecFile = validate(SpecFile, read_layered(path, TUNE_DIR, "tune spec"), source)
    sets = sets or {}
    for key in sets:
        if override_key(key).split(".")[0] not in Scenario.model_fields:
            raise ConfigError("--set", key, "expected a scenario key (the cells' runs)")
    for key, spec_key in data.space.items():
        if (problem := spec_key.problem()) is not None:
            raise ConfigError(source, f"space.{key}", problem)
    controller = controller_from(path.parent, data.controller)
    names = [c.name for c in (*data.cells, *data.held_out)]
    if len(set(names)) < len(names):
        twice = next(n for n in names if names.count(n) > 1)
        raise ConfigError(source, "cells", f"expected each cell's name once (got {twice!r} twice)")
    cells = tuple(_cell(source, path, data, controller, c, "cells", sets) for c in data.cells)
    held = tuple(_cell(source, path, data, controller, c, "held_out", sets) for c in data.held_out)
    _check_held_out(source, cells, held)
    first = cells[0].jobs[0]
    for key, spec_key in data.space.items():
        if key.split(".")[0] in Scenario.model_fields:
            raise ConfigError(source, f"space.{key}", "expected a controller key, not a scenario's")
        for value in spec_key.values:
            checked(source, f"space.{key}", (first[0], first[1] | {key: value}, first[2]))
    _, settings, _, _ = load_settings(*first)
    base = {key: _value_of(settings, key) for key in data.space}
    start = tuple(_start(source, data, base, i, point) for i, point in enumerate(data.start))
    return TuneSpec(
        path,
        controller,
        data.sampler,
        data.seed,
        dict(data.space),
        base,
        start,
        data.score,
        data.pruning,
        cells,
        held,
    )


def _cell(
    source: str,
    path: Path,
    data: SpecFile,
    controller: str,
    cell: CellFile,
    table: str,
    sets: dict[str, Any],
) -> Cell:
    """A cell's jobs (`sets` under its own keys), each checked against its scenario's settings."""
    seconds = cell.seconds or data.seconds
    scenario = cell.scenario or data.scenario
    if scenario.endswith(".toml") and not Path(scenario).is_absolute():
        scenario = str((path.parent / scenario).resolve())  # a path from the spec's folder
    overrides = {override_key(k): v for k, v in (sets | cell.set).items()}
    if "controller" in overrides:
        raise ConfigError(
            source, f"{table}.{cell.name}.set.controller", "expected the spec's controller only"
        )
    if seconds is not None:
        overrides["seconds"] = seconds
    copies = [{REPLICA: k} for k in range(1, cell.replicas + 1)] or [{}]
    jobs = tuple((scenario, overrides | copy, controller) for copy in copies)
    scenario_settings = checked(source, f"{table}.{cell.name}", jobs[0])[0]
    keys = ", ".join(f"{k} {v}" for k, v in cell.set.items())
    if cell.scenario is not None:
        keys = f"{cell.scenario}; {keys}" if keys else cell.scenario
    success = scenario_settings.success
    target = cell.target or cell.name
    seed, replica = scenario_settings.seed, scenario_settings.replica
    draws = frozenset((seed, job[1].get(REPLICA, replica)) for job in jobs)
    push = scenario_settings.push
    push_s = push.start_s if any(push.impulse_ns) else None
    return Cell(
        cell.name,
        target,
        keys,
        jobs,
        scenario_settings.seconds,
        success,
        cell.weight,
        draws,
        push_s,
    )


def _check_held_out(source: str, cells: tuple[Cell, ...], held: tuple[Cell, ...]) -> None:
    """Held-out cells are held out in their draws too: no run of one shares a load-cell noise
    stream (seed and replica) with a searched cell's, nor a push instant with a searched push."""
    draws: dict[tuple[int, int], str] = {}
    instants: dict[float | None, str] = {}
    for c in cells:
        for d in c.draws:
            draws.setdefault(d, c.name)
        if c.push_s is not None:
            instants.setdefault(c.push_s, c.name)
    for cell in held:
        if shared := sorted(cell.draws & draws.keys()):
            seed, replica = shared[0]
            raise ConfigError(
                source,
                f"held_out.{cell.name}",
                f"expected a seed or replica no cell uses (got seed {seed}, replica {replica}, "
                f"as cell {draws[shared[0]]!r} has)",
            )
        if cell.push_s in instants:
            raise ConfigError(
                source,
                f"held_out.{cell.name}",
                f"expected a push instant no cell uses (got {cell.push_s:g} s, "
                f"as cell {instants[cell.push_s]!r} has)",
            )


def _start(
    source: str, data: SpecFile, base: dict[str, Any], i: int, point: dict[str, Any]
) -> dict[str, Any]:
    """A `start` trial: its keys of the space, each in its range (or among its choices); the
    base's values for the keys it leaves out."""
    for key, value in point.items():
        where = f"start.{i}.{key}"
        if key not in data.space:
            raise ConfigError(source, where, "expected a key of the space")
        bounds = data.space[key]
        if not bounds.contains(value):
            raise ConfigError(source, where, f"expected a value in {bounds.values} (got {value!r})")
    return base | point


def _value_of(settings: Any, key: str) -> Any:
    """A controller setting's value by its dotted key."""
    value = settings
    for part in key.split("."):
        value = value[part] if isinstance(value, dict) else getattr(value, part)
    return value
