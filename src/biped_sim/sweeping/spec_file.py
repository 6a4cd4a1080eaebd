"""A sweep spec's file: a grid and random samples over scenario parameters, read from TOML and
checked into a `spec.SweepSpec`. At its simplest:

    scenario = "flat"             # a name in scenarios/ or a path
    seconds = 20.0
    [grid]                        # every combination of these values
    slope = [-6.0, 0.0, 6.0]      # the run flags' names (slope, cross_slope, force, push, ...)
    "double_support.balance.kf" = [-20.0, -10.0]   # or the dotted names --set takes

Optional: `controller` (default: the scenario's; a shipped controller's name, or a path from the
spec's folder; or in `[grid]`, `[set]` or `[variants]`, not both), a `[set]` table of values fixed in every run,
a `[random]` table of `[low, high]` ranges drawn uniformly (integers when both ends are;
componentwise for three-number keys) `samples` times from `draw_seed` (default 0): the same
draws at every grid point, and a `[variants]` table of named override sets, for keys that change
together; every grid point runs under each, its name swept as `variant`:

    [variants]
    model = { gravity = "model" }
    "cop 0.5 Hz" = { gravity = "cop", gravity_cop_cutoff_hz = 0.5 }

A `[cells]` table names cases the same way (`"3 N left" = { force = [0.0, 3.0, 0.0] }`),
crossed with the grid and the variants and swept as `cell`.

`replicas = 8` runs every run as its replicas 1 to 8 (the scenario's `replica` key, swept as
`replica`: 1e-6 N more load-cell noise, seeded apart), so that an outcome near an edge reads as
counts and ranges (docs/reproducibility.md). `edge_replicas = 7` runs the grid as it is, then
replicas 1 to 7 of each run at an edge of success: one that met the scenario's criterion where a
neighbour along a numeric axis of `[grid]` (the other values equal) did not, or the reverse; and
again, with a replicated run's verdict that of its plain run and its replicas together (all met
it, none did, or mixed), until the replicas move the edge no further; such a cell is stated by
its plain run and its replicas. With `[cells]` a variant may be empty (the controller as
it is), and a run's neighbours are also the first variant's run in its cell (and of that, every
other variant's): a variant is replicated where it changes the first's verdict.

`analysis = "ablation"` names what `biped-sim sweep` makes of the runs (`registry.ANALYSES`):
a table, written beside the results file and with `--page` into a Markdown file.

`base = "base/frontier"` lays the spec on another (a name in sweeps/ or a `.toml` path from the
spec's folder), tables merged key by key as a controller file's are: a family of specs shares its
scenario, controllers and variants (`sweeps/base/`).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from pydantic import Field

from biped_sim.errors import ConfigError
from biped_sim.paths import SWEEP_DIR
from biped_sim.run_settings import load_settings
from biped_sim.settings_files import _Settings, is_number, read_layered, validate
from biped_sim.sweeping.spec import REPLICA, SweepSpec, job_of, override_key


class TableLayout(_Settings):
    """How the frontier analysis lays out a spec's runs: a line per combination of the `across`
    keys, a column per value of `down`, and the Markdown markers of each variant's table."""

    across: list[str] = Field(min_length=1)
    down: str
    markers: dict[str, str] = Field(min_length=1)  # variant (`ideal` without variants) -> marker


class SpecFile(_Settings):
    """The spec's top level, before its keys are checked against the scenario's settings."""

    scenario: str = Field(min_length=1)
    controller: str | None = None
    seconds: float | None = Field(None, gt=0.0, le=600.0)  # [s] simulated per run
    set: dict[str, Any] = Field(default_factory=dict)
    grid: dict[str, list[Any]] = Field(default_factory=dict)
    random: dict[str, Any] = Field(default_factory=dict)
    variants: dict[str, dict[str, Any]] = Field(default_factory=dict)
    cells: dict[str, dict[str, Any]] = Field(default_factory=dict)
    replicas: int = Field(0, ge=0, le=100)  # 0: each run as it is; n: its replicas 1 to n
    edge_replicas: int = Field(0, ge=0, le=100)  # n: the runs at an edge also as replicas 1 to n
    analysis: str | None = None  # a name in `registry.ANALYSES`: the table made of the runs
    table: TableLayout | None = None  # the frontier analysis's layout


def _range(source: str, key: str, value: Any) -> tuple[Any, Any]:
    """A `[low, high]` range of numbers, or of two equal-length lists of numbers."""
    ok = isinstance(value, list) and len(value) == 2
    if ok and all(isinstance(v, list) for v in value):
        lo, hi = value
        ok = len(lo) == len(hi) and all(
            is_number(a) and is_number(b) and a <= b for a, b in zip(lo, hi, strict=True)
        )
    elif ok:
        ok = all(is_number(v) for v in value) and value[0] <= value[1]
    if not ok:
        raise ConfigError(
            source, key, f"expected a range [low, high] with low <= high (got {value!r})"
        )
    return value[0], value[1]


def checked(
    source: str, key: str, job: tuple[str, dict[str, Any], str | None]
) -> tuple[Any, Any, Path, Path]:
    """`load_settings` of a spec's run (scenario, overrides, controller); a bad one is a
    one-line `ConfigError` on the spec `source`'s `key`."""
    try:
        return load_settings(*job)
    except ConfigError as e:
        raise ConfigError(source, key, str(e)) from None


def load_spec(
    path: Path, samples: int | None = None, sets: dict[str, Any] | None = None
) -> SweepSpec:
    """Read and check a spec: its structure, then each swept key and value against the
    scenario's settings (each error one line naming the spec, its key and what was expected).
    `samples` overrides the `[random]` table's count; `sets` (`--set`) join its `[set]` table."""
    from biped_sim.sweeping.registry import check_name  # which imports the studies

    source = str(path)
    data: SpecFile = validate(SpecFile, read_layered(path, SWEEP_DIR, "sweep spec"), source)
    check_name(source, data.analysis, data.table, [*data.grid, *data.random, "controller"])
    random = dict(data.random)
    count, seed = random.pop("samples", 0), random.pop("draw_seed", 0)
    count, ranges = _draws(source, data, random, count, seed, samples)
    _check_controller(source, data, random)

    def check(key: str, overrides: dict[str, Any]) -> None:
        checked(source, key, job_of(path.parent, data.scenario, overrides, data.controller))

    check("scenario", {})
    fixed = {}
    for name, value in data.set.items():
        check(f"set.{name}", {override_key(name): value})
        fixed[override_key(name)] = value
    if data.seconds is not None:
        fixed["seconds"] = data.seconds
    check("seconds", fixed)
    fixed |= _sets(source, path.parent, data, sets or {}, fixed)
    for name, values in data.grid.items():
        for value in values:
            check(f"grid.{name}", fixed | {override_key(name): value})
    for name, (lo, hi) in ranges.items():
        for value in (lo, hi):
            check(f"random.{name}", fixed | {override_key(name): value})
    if sets and "controller" in sets:
        data = data.model_copy(update={"controller": None})  # `--set controller=` stands for it
    variants = _named("variants", source, data, ranges, check, fixed)
    cells = _named("cells", source, data, ranges, check, fixed)
    _check_replicas(source, data, random)
    return SweepSpec(
        path,
        data.scenario,
        data.controller,
        fixed,
        dict(data.grid),
        ranges,
        count,
        seed,
        variants,
        cells,
        data.replicas,
        data.edge_replicas,
        data.analysis,
        data.table,
    )


def _sets(
    source: str, folder: Path, data: SpecFile, sets: dict[str, Any], fixed: dict[str, Any]
) -> dict[str, Any]:
    """`--set` values as settings keys, over the spec's own: each a key the spec does not
    sweep, valid with the fixed values (a controller there stands for the spec's)."""
    variants = (k for table in (data.variants, data.cells) for v in table.values() for k in v)
    swept = {override_key(k) for k in (*data.grid, *data.random, *variants)}
    out: dict[str, Any] = {}
    for name, value in sets.items():
        key = override_key(name)
        if key in swept:
            raise ConfigError("--set", name, f"expected a key that {source} does not sweep")
        controller = None if "controller" in sets else data.controller
        try:
            load_settings(*job_of(folder, data.scenario, fixed | out | {key: value}, controller))
        except ConfigError as e:
            raise ConfigError("--set", name, e.expected) from None
        out[key] = value
    return out


def _draws(
    source: str,
    data: SpecFile,
    random: dict[str, Any],
    count: Any,
    seed: Any,
    samples: int | None,
) -> tuple[int, dict[str, tuple[Any, Any]]]:
    """The `[random]` table's count of draws (or `samples`) and its ranges, each checked, and
    the grid's lists: none empty, none also drawn."""
    for key, value in (("random.samples", count), ("random.draw_seed", seed)):
        if not isinstance(value, int) or isinstance(value, bool) or value < 0:
            raise ConfigError(source, key, f"expected a whole number >= 0 (got {value!r})")
    count = count if samples is None else samples
    ranges = {name: _range(source, f"random.{name}", v) for name, v in random.items()}
    if ranges and not count:
        raise ConfigError(source, "random.samples", "expected >= 1 with ranges to draw from")
    for name, values in data.grid.items():
        if not values:
            raise ConfigError(source, f"grid.{name}", "expected a non-empty list of values")
        if name in ranges:
            raise ConfigError(source, f"random.{name}", "expected a key not also in [grid]")
    return count, ranges


def _check_controller(source: str, data: SpecFile, random: dict[str, Any]) -> None:
    """A controller named at the top level is named in no table."""
    if data.controller is None:
        return
    tables = {"set": data.set, "grid": data.grid, "random": random}
    tables |= {f"variants.{name}": sets for name, sets in data.variants.items()}
    tables |= {f"cells.{name}": sets for name, sets in data.cells.items()}
    for table, keys in tables.items():
        if "controller" in keys:
            raise ConfigError(
                source,
                f"{table}.controller",
                "expected the controller at the top level or here, not both",
            )


def _check_replicas(source: str, data: SpecFile, random: dict[str, Any]) -> None:
    """`replicas` or `edge_replicas`, not both, and `replica` swept by them alone."""
    if data.replicas and data.edge_replicas:
        raise ConfigError(
            source, "edge_replicas", "expected `replicas` or `edge_replicas`, not both"
        )
    if data.replicas or data.edge_replicas:
        named = (k for table in (data.variants, data.cells) for v in table.values() for k in v)
        swept = [*data.set, *data.grid, *random, *named]
        if REPLICA in swept:
            raise ConfigError(source, REPLICA, "expected it swept by `replicas` alone, not set too")


def _named(
    table: str,
    source: str,
    data: SpecFile,
    ranges: dict[str, tuple[Any, Any]],
    check: Callable[[str, dict[str, Any]], None],
    fixed: dict[str, Any],
) -> dict[str, dict[str, Any]]:
    """The `[variants]` or `[cells]` table as settings keys: each a non-empty set of keys (a
    variant with cells may be empty) swept nowhere else, valid with the fixed values, no two alike."""
    empty, others = (False, data.variants) if table == "cells" else (bool(data.cells), data.cells)
    named = (k for v in others.values() for k in v)
    swept = {override_key(k) for k in (*data.grid, *ranges, *data.set, *named)}
    out: dict[str, dict[str, Any]] = {}
    for name, sets in getattr(data, table).items():
        where = f"{table}.{name}"
        if not sets and not empty:
            raise ConfigError(source, where, "expected a table of one or more settings")
        overrides = {override_key(k): v for k, v in sets.items()}
        clash = sorted(overrides.keys() & swept)
        if clash:
            tables = "[set], [grid], [random], [variants] or [cells]"
            raise ConfigError(source, f"{where}.{clash[0]}", f"expected a key not in {tables}")
        check(where, fixed | overrides)
        same = [other for other, o in out.items() if o == overrides]
        if same:
            raise ConfigError(source, where, f"expected settings unlike {table[:-1]} {same[0]!r}'s")
        out[name] = overrides
    return out
