"""Recordings: read back with rerun 0.41's own reader; a run that falls is still written whole."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import rerun as rr
from conftest import run_scenario
from rerun.chunk import RrdReader

from biped_sim.cli import main
from biped_sim.run_settings import load_settings
from biped_sim.show.plots import plot_run
from biped_sim.show.record import LIVE_HZ, Recorder, support_polygon, write_rrd
from biped_sim.sim.run import simulate


def read(path: Path) -> tuple[dict[str, int], dict[str, np.ndarray]]:
    """Rows per entity (static rows included), and the non-static scalar columns."""
    rows: dict[str, int] = {}
    scalars: dict[str, list[np.ndarray]] = {}
    for chunk in RrdReader(str(path)).stream():
        rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
        batch = chunk.to_record_batch()
        if not chunk.is_static and "Scalars:scalars" in batch.schema.names:
            scalars.setdefault(chunk.entity_path, []).append(
                np.array(batch.column("Scalars:scalars").to_pylist(), dtype=float)
            )
    return rows, {k: np.concatenate(v) for k, v in scalars.items()}


def series_names(path: Path) -> dict[str, list[str]]:
    """The component names each series declares in its static style."""
    return {
        chunk.entity_path: chunk.to_record_batch().column("SeriesLines:names").to_pylist()[0]
        for chunk in RrdReader(str(path)).stream()
        if chunk.is_static and "SeriesLines:names" in chunk.to_record_batch().schema.names
    }


def test_a_fallen_run_is_recorded_whole(tmp_path: Path) -> None:
    scenario = load_settings("pendulum", {"balance.kf": -0.2})[0]
    result = run_scenario("pendulum", balance__kf=-0.2)
    assert result.outcome == "fell"
    n = len(result.series["time"])
    path = tmp_path / "fell.rrd"
    write_rrd(result, path, scenario)
    rows, scalars = read(path)
    # Every recorded step of every series, plus the series' static style row.
    for name in ("theta", "ankle_torque", "cop", "load"):
        assert rows[f"/series/{name}"] == n + 1
    assert rows["/world/robot/body"] == n  # the 3-D scene up to the fall
    np.testing.assert_allclose(scalars["/series/theta"][-1, 0], result.series["theta"][-1])
    plot_run(result, tmp_path / "fell.png")
    assert (tmp_path / "fell.png").stat().st_size > 10_000


def test_a_walk_recording_matches_the_run(tmp_path: Path) -> None:
    scenario = load_settings("flat", {"seconds": 2.0})[0]
    result = run_scenario("flat", seconds=2.0)
    path = tmp_path / "walk.rrd"
    write_rrd(result, path, scenario)
    rows, scalars = read(path)
    n = len(result.series["time"])
    cop = scalars["/series/cop"]  # the controller's lateral CoP (square mode: no sagittal one)
    np.testing.assert_array_equal(cop, result.series["cop"][:, 1:])  # NaN where it computes none
    robot = scalars["/cop/robot"]  # the whole robot's, from the load cells: on the ground once
    assert robot.shape == (n, 2) and np.isfinite(robot[10:]).all()  # the cells read after 10 ms
    for entity in ("/series/p_d", "/series/phase", "/series/load", "/joints", "/cop/robot"):
        assert rows[entity] == n + 1, entity
    for entity in ("/world/robot/torso", "/world/robot/left_foot", "/world/load_cells"):
        assert rows[entity] >= n, entity
    # The whole robot's CoP (floor frame) lies between the soles: within the 270 mm width.
    assert np.abs(robot[10:, 1]).max() < 0.135
    assert rows["/phase"] >= 2  # phase changes as text
    assert rows["/torques/hip_sway"] == n + 1 and rows["/torques/hip_sway/limit"] == 3


def test_a_recording_holds_no_component_undefined_for_the_whole_run(tmp_path: Path) -> None:
    # The default `square` sagittal mode computes no sagittal CoP and no p_d_x: NaN all the walk.
    scenario = load_settings("flat", {"seconds": 1.0})[0]
    result = run_scenario("flat", seconds=1.0)
    assert np.isnan(result.series["cop"][:, 0]).all() and np.isnan(result.series["p_d_x"]).all()
    path = tmp_path / "walk.rrd"
    write_rrd(result, path, scenario)
    rows, scalars = read(path)
    names = series_names(path)
    for entity, values in scalars.items():
        assert not np.isnan(values).all(axis=0).any(), entity
        assert values.shape[1] == len(names[entity]), entity
    assert "/series/p_d_x" not in rows
    assert names["/series/cop"] == ["y"]  # the lateral CoP is still there
    np.testing.assert_array_equal(scalars["/series/cop"][:, 0], result.series["cop"][:, 1])


def test_the_live_viewer_gets_rows_at_its_rate(tmp_path: Path) -> None:
    scenario, settings, _, _ = load_settings("stand", {"seconds": 1.0})
    rec = rr.RecordingStream(application_id="biped_sim")
    rec.save(str(tmp_path / "live.rrd"))
    viewer = Recorder(rec, scenario)
    result = simulate(scenario, settings, monitor=(viewer.send, LIVE_HZ))
    viewer.finish(result.summary)
    rows, _ = read(tmp_path / "live.rrd")
    assert abs(rows["/series/load"] - 1 - LIVE_HZ) <= 1  # 1 s at 30 Hz, plus the style row
    assert rows["/world/robot/torso"] == rows["/series/load"] - 1


def test_the_support_polygon_is_the_convex_hull() -> None:
    axes = np.eye(3)
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 0]], dtype=float)
    hull = support_polygon(square, axes)
    assert len(hull) == 5 and (hull[0] == hull[-1]).all()  # four corners, closed
    assert not any((p == [0.5, 0.5, 0]).all() for p in hull)


def test_spawn_without_a_display_is_one_line_and_exit_2(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["run", "stand", "--seconds", "0.1", "--spawn", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--spawn: no display" in err
