"""Recordings: a run that falls is still written whole, and reads back with rerun 0.41."""

from __future__ import annotations

from pathlib import Path

from conftest import run_scenario
from rerun.chunk import RrdReader

from biped_sim.plots import plot_run
from biped_sim.record import write_rrd


def rows_by_entity(path: Path) -> dict[str, int]:
    rows: dict[str, int] = {}
    for chunk in RrdReader(str(path)).stream():
        rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    return rows


def test_a_fallen_run_is_recorded_whole(tmp_path: Path) -> None:
    result = run_scenario("pendulum", balance__kf=-0.2)
    assert result.outcome == "fell"
    n = len(result.series["time"])
    path = tmp_path / "fell.rrd"
    write_rrd(result, path)
    rows = rows_by_entity(path)
    # Every recorded step of every series, plus the series' static style row.
    for name in ("theta", "ankle_torque", "cop", "load"):
        assert rows[f"/series/{name}"] == n + 1
    plot_run(result, tmp_path / "fell.png")
    assert (tmp_path / "fell.png").stat().st_size > 10_000


def test_a_walk_records_the_robot_and_its_phases(tmp_path: Path) -> None:
    result = run_scenario("flat", seconds=1.0)
    path = tmp_path / "walk.rrd"
    write_rrd(result, path)
    rows = rows_by_entity(path)
    n = len(result.series["time"])
    assert (
        rows["/world/robot"] == n
        and rows["/series/phase"] == n + 1
        and rows["/series/p_d"] == n + 1
    )
