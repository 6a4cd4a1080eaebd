"""A run's summary: what was simulated, its outcome and timings (`Summary`), extended by its
robot's judge with what that robot's runs are measured by (`robots/<name>/judge.py`)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any


@dataclass(kw_only=True)
class Summary:
    """What every run reports, whatever the robot and the controller."""

    scenario: str  # the scenario file's name
    controller: str  # the controller file's name
    model_kind: str  # the robot (`robots.ROBOTS`)
    slope_deg: float
    cross_slope_deg: float
    force_n: list[float]  # the constant external force, world frame
    noise_n: float  # the load cells' noise (standard deviation)
    seed: int
    replica: int
    outcome: str  # `sim.run.OUTCOMES`
    fell_at_s: float | None
    sim_s: float  # simulated time
    wall_s: float  # wall-clock time of the run loop
    compile_s: float  # of it, the first control step's wait for numba (0: under a second)
    physics_s: float  # inside `mj_step`
    model: dict[str, float]  # the plant's `model_summary`
    physics: dict[str, Any]  # the scene's solver settings (`sim.model.physics_of`)
    hardware: dict[str, Any]  # the scenario's `[hardware]` keys
    unmet: list[str] = field(default_factory=list)  # the criterion's parts missed
    success: bool = False  # the scenario's success criterion met
    warning: dict[str, str] | None = None  # MuJoCo's warning that ended the run

    def as_dict(self) -> dict[str, Any]:
        """The summary as JSON-ready values, fields in order."""
        return dataclasses.asdict(self)

    def get(self, name: str) -> Any:
        """Field `name`, None where this robot's summary has no such field (a results file's
        column of another robot's figure)."""
        return getattr(self, name) if name in {f.name for f in dataclasses.fields(self)} else None

    def missed(self, criterion: Any) -> list[str]:
        """The parts of the scenario's success criterion a run that did not fall missed."""
        return []

    def report(self) -> list[str]:
        """The robot's figures for the one-line report (`cli.run.one_line`)."""
        return []
