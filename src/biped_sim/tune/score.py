"""A cell's score from its runs' ground-truth figures (the same summary for every controller),
against its scenario's criterion: `Score`'s terms, weighted, summed; a cell's the mean of its
runs' (its replicas'), passed only when every run met the criterion."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from biped_sim.scenario import Success
from biped_sim.tune.spec import Cell, Score

MORE = ("speed_mps", "cop_ds_rms_mm")
"""The summary's figures a score reads beyond a sweep row's (`pool.figures`)."""

COP_SCALE_MM = 50.0
"""[mm] the double support's CoP RMS error that costs a whole `cop_error` weight."""


def _margin(value: float | None, bound: float) -> float:
    """(value / bound - 1) within -1..1; 0 without a value or a bound."""
    if value is None or bound <= 0.0:
        return 0.0
    return max(-1.0, min(1.0, value / bound - 1.0))


def run_score(figures: dict[str, Any], success: Success, seconds: float, score: Score) -> float:
    """One run's score: `met` if it met its criterion, `survived` x the share of the run
    before a fall (1 without one), and for a run that did not fall the margins over the
    criterion's speed and clearance and the CoP's error."""
    if figures["outcome"] == "fell":
        return score.survived * min(1.0, figures["fell_at_s"] / seconds)
    total = score.met * bool(figures["success"]) + score.survived
    total += score.speed * _margin(figures.get("speed_mps"), success.min_speed_mps)
    clearance = figures.get("min_swing_clearance_mm")
    total += score.clearance * _margin(clearance, success.min_clearance_mm)
    cop = figures.get("cop_ds_rms_mm")
    if cop is not None and not math.isnan(cop):  # NaN: no double support to judge
        total -= score.cop_error * min(1.0, cop / COP_SCALE_MM)
    return total


@dataclass(frozen=True)
class CellResult:
    """A cell's runs' figures, its score and whether it passed (every run met its criterion)."""

    name: str
    runs: tuple[dict[str, Any], ...]
    score: float
    passed: bool


def cell_result(cell: Cell, runs: list[dict[str, Any]], score: Score) -> CellResult:
    """A cell's result from its runs' figures (a run that failed to run scores 0)."""
    scores = [
        0.0 if r["outcome"] == "failed" else run_score(r, cell.success, cell.seconds, score)
        for r in runs
    ]
    passed = all(bool(r.get("success")) for r in runs)
    return CellResult(cell.name, tuple(runs), sum(scores) / len(scores), passed)


def trial_value(cells: tuple[Cell, ...], results: dict[str, CellResult]) -> float:
    """A trial's objective: its cells' scores, weighted, averaged (every cell run)."""
    total = sum(c.weight for c in cells)
    return sum(c.weight * results[c.name].score for c in cells) / total
