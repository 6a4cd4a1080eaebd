"""The frontier tables' figure (`biped-sim frontier --figures DIR`): each cell's runs counted by
verdict, a grid per controller file, drawn to a PNG; from a small synthetic result set."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from biped_sim.show.verdicts import plot_verdicts
from biped_sim.studies.frontier import VERDICTS, verdict_grids


def run(controller: str, slope: float, cross: float, verdict: str, replica: int = 0) -> dict:
    """One results row of the verdict named: "walked", "missed" (ran 60 s, too slow) or "fell"."""
    outcome = "fell" if verdict == "fell" else "ok"
    row: dict[str, Any] = {"controller": controller, "slope": slope, "cross_slope": cross}
    return row | {
        "outcome": outcome,
        "success": verdict == "walked",
        "fell_at_s": 3.0 if outcome == "fell" else None,
        "distance_m": 2.5,
        "unmet": "speed 30 mm/s" if verdict == "missed" else "",
        "replica": replica,
    }


ROWS = [
    run("walk", 0.0, 4.0, "walked"),
    *(
        run("walk", 0.0, 6.0, v, k)
        for k, v in enumerate(["walked"] * 5 + ["missed"] * 2 + ["fell"])
    ),
    run("walk", 5.0, 4.0, "fell"),
    run("walk_reach", 0.0, 4.0, "missed"),
]


def test_a_cell_counts_its_runs_by_verdict() -> None:
    walk, reach = verdict_grids(ROWS, ["controller", "slope"], "cross_slope")
    assert (walk.title, walk.rows, walk.columns, walk.names) == (
        "walk",
        ["0", "5"],
        ["4", "6"],
        ("slope", "cross_slope"),
    )
    assert walk.runs[0, 0].tolist() == [1, 0, 0]
    assert walk.runs[0, 1].tolist() == [5, 2, 1]  # the replicas: 5 walked, 2 missed, 1 fell
    assert walk.runs[1].tolist() == [[0, 0, 1], [0, 0, 0]]  # +6 on +5 degrees was not run
    assert (reach.rows, reach.runs[:, 0].tolist()) == (["0"], [[0, 1, 0]])
    assert len(VERDICTS) == walk.runs.shape[2] == 3


def test_a_table_of_files_alone_is_one_grid_a_row_each() -> None:
    (grid,) = verdict_grids(ROWS, ["controller"], "slope")
    assert (grid.title, grid.rows, grid.columns) == ("", ["walk", "walk_reach"], ["0", "5"])
    assert grid.runs.sum(axis=2).tolist() == [[9, 1], [1, 0]]


def test_the_figure_is_drawn(tmp_path: Path) -> None:
    path = tmp_path / "figures" / "cross.png"
    plot_verdicts(verdict_grids(ROWS, ["controller", "slope"], "cross_slope"), path, "cross")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
