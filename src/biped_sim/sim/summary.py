"""A run's summary: what was simulated, its outcome and timings (`Summary`), extended by its
robot's judge with what that robot's runs are measured by (`robots/<name>/judge.py`)."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any


@dataclass(kw_only=True)
class Summary(Mapping[str, Any]):
    """What every run reports, whatever the robot and the controller; a read-only mapping of its
    fields too (`summary["steps"]`, `summary.get("steps", 0)`, `"steps" in summary`)."""

    #: the scenario file's name
    scenario: str
    #: the controller file's name
    controller: str
    #: the robot (`robots.ROBOTS`)
    model_kind: str
    #: [deg] the floor's slope, + rising in the walking direction
    slope_deg: float
    #: [deg] the floor's roll about the walking direction, + rising to the left
    cross_slope_deg: float
    #: [N] the constant external force, world frame
    force_n: list[float]
    #: [N] the load cells' noise (standard deviation)
    noise_n: float
    #: the load cells' noise seed
    seed: int
    #: the replica of a sweep cell (0: the plain run; others draw other noise streams)
    replica: int
    #: `sim.run.OUTCOMES`
    outcome: str
    #: [s] when it fell or diverged (None: it did not)
    fell_at_s: float | None
    #: [s] simulated time
    sim_s: float
    #: [s] wall-clock time of the run loop
    wall_s: float
    #: [s] of it, the first control step's wait for numba (0: under a second)
    compile_s: float
    #: [s] inside `mj_step`
    physics_s: float
    #: the plant's `model_summary`
    model: dict[str, float]
    #: the scene's solver settings (`sim.model.physics_of`)
    physics: dict[str, Any]
    #: the scenario's `[hardware]` keys
    hardware: dict[str, Any]
    #: the criterion's parts missed
    unmet: list[str] = field(default_factory=list)
    #: the scenario's success criterion met
    success: bool = False
    #: MuJoCo's warning that ended the run
    warning: dict[str, str] | None = None

    def as_dict(self) -> dict[str, Any]:
        """The summary as JSON-ready values, fields in order."""
        return dataclasses.asdict(self)

    def __getitem__(self, name: str) -> Any:
        """Field `name` (a KeyError where this robot's summary has no such field)."""
        if name not in {f.name for f in dataclasses.fields(self)}:
            raise KeyError(name)
        return getattr(self, name)

    def __iter__(self) -> Iterator[str]:
        return (f.name for f in dataclasses.fields(self))

    def __len__(self) -> int:
        return len(dataclasses.fields(self))

    def missed(self, criterion: Any) -> list[str]:
        """The parts of the scenario's success criterion a run that did not fall missed."""
        return []

    def report(self) -> list[str]:
        """The robot's figures for the one-line report (`cli.run.one_line`)."""
        return []
