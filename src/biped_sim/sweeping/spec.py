"""A sweep spec as runs (`SweepSpec`, read from its TOML by `spec_file.load_spec`): what is fixed,
the grid, the random ranges, the variants, cells and replicas, expanded into every run with its
overrides and its identity in a results file."""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from biped_sim.paths import CONTROLLER_DIR
from biped_sim.run_settings import load_settings
from biped_sim.scenario import RUN_FLAGS, VECTOR_FLAGS

if TYPE_CHECKING:
    from biped_sim.sweeping.spec_file import TableLayout

VARIANT = "variant"
"""The swept parameter that names a run's `[variants]` entry."""
CELL = "cell"
"""The swept parameter that names a run's `[cells]` entry."""
REPLICA = "replica"
"""The swept parameter (and scenario key) of a run's replica (`replicas`)."""


def override_key(name: str) -> str:
    """The settings key a spec key sets: a run flag's (`slope` -> `slope_deg`) or itself."""
    return RUN_FLAGS.get(name) or VECTOR_FLAGS.get(name) or name


def controller_from(folder: Path, name_or_path: Any) -> Any:
    """A controller as a spec names it: a shipped controller's name as it is, a relative path
    made absolute from the spec's `folder` (as a `python` controller's `file.py` from its TOML)."""
    if not isinstance(name_or_path, str) or Path(name_or_path).is_absolute():
        return name_or_path
    if Path(name_or_path).suffix != ".toml" and (CONTROLLER_DIR / f"{name_or_path}.toml").is_file():
        return name_or_path
    return str((folder / name_or_path).resolve())


def job_of(
    folder: Path, scenario: str, overrides: dict[str, Any], controller: str | None
) -> tuple[str, dict[str, Any], str | None]:
    """What `load_settings` takes for a spec's run: its controllers from the spec's `folder`."""
    if "controller" in overrides:
        overrides = overrides | {"controller": controller_from(folder, overrides["controller"])}
    return scenario, overrides, controller and controller_from(folder, controller)


@dataclass(frozen=True)
class Run:
    """One parameter set: the swept values under the spec's names, and every override."""

    params: dict[str, Any]
    overrides: dict[str, Any]

    @property
    def key(self) -> str:
        return run_key(self.overrides)


def run_key(overrides: dict[str, Any]) -> str:
    """A run's identity in a results file: its overrides as canonical JSON."""
    return json.dumps(overrides, sort_keys=True)


@dataclass(frozen=True)
class SweepSpec:
    """A validated spec: what is fixed, the grid, and the random ranges."""

    path: Path
    scenario: str
    controller: str | None
    fixed: dict[str, Any]  # settings key -> value, in every run
    grid: dict[str, list[Any]]  # spec name -> values
    ranges: dict[str, tuple[Any, Any]]  # spec name -> (low, high)
    samples: int
    seed: int
    variants: dict[str, dict[str, Any]] = field(default_factory=dict)  # name -> settings keys
    cells: dict[str, dict[str, Any]] = field(default_factory=dict)  # name -> settings keys
    replicas: int = 0  # each run's replicas 1 to this; 0: the runs as they are
    edge_replicas: int = 0  # the replicas 1 to this of each run at an edge of success
    analysis: str | None = None  # the table made of the runs (`registry.ANALYSES`)
    table: TableLayout | None = None  # the frontier analysis's layout of the runs

    def job(self, overrides: dict[str, Any]) -> tuple[str, dict[str, Any], str | None]:
        """The run of `overrides` as `load_settings` takes it: (scenario, overrides,
        controller), each controller path from the spec's folder."""
        return job_of(self.path.parent, self.scenario, overrides, self.controller)

    def settings(self, overrides: dict[str, Any]) -> tuple[Any, Any]:
        """The run of `overrides`'s (scenario, controller) settings (`run_settings.load_settings`)."""
        scenario, controller, _, _ = load_settings(*self.job(overrides))
        return scenario, controller

    @property
    def axes(self) -> list[str]:
        """The swept parameters' names, grid first, then the ranges, `cell`, `variant` and
        `replica`."""
        return [
            *self.grid,
            *self.ranges,
            *([CELL] if self.cells else []),
            *([VARIANT] if self.variants else []),
            *([REPLICA] if self.replicas or self.edge_replicas else []),
        ]

    def runs(self) -> list[Run]:
        """Every grid point in every cell under every variant with every random draw (the grid
        alone without draws, cells or variants)."""
        rng = np.random.default_rng(self.seed)
        draws = [
            {name: _draw(rng, lo, hi) for name, (lo, hi) in self.ranges.items()}
            for _ in range(self.samples)
        ] or [{}]
        points = [
            dict(zip(self.grid, combo, strict=True))
            for combo in itertools.product(*self.grid.values())
        ]
        variants = [({VARIANT: n}, sets) for n, sets in self.variants.items()] or [({}, {})]
        cells = [({CELL: n}, sets) for n, sets in self.cells.items()] or [({}, {})]
        copies = [{REPLICA: k} for k in range(1, self.replicas + 1)] or [{}]
        runs = []
        for point, (cell, ground), (variant, sets), draw, copy in itertools.product(
            points, cells, variants, draws, copies
        ):
            params = point | cell | variant | draw | copy
            swept = {override_key(k): v for k, v in (point | draw).items()}
            runs.append(Run(params, self.fixed | ground | sets | swept | copy))
        return runs


def _draw(rng: np.random.Generator, lo: Any, hi: Any) -> Any:
    if isinstance(lo, list):
        return [_draw(rng, a, b) for a, b in zip(lo, hi, strict=True)]
    if isinstance(lo, int) and isinstance(hi, int):
        return int(rng.integers(lo, hi, endpoint=True))
    return float(rng.uniform(lo, hi))
