"""The overlay of videos and the viewer: the true CoP and `P_d` drawn where the judge and the
controller put them, an arrow per loaded cell, the phase in words, and a frame that shows them."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import mujoco
import numpy as np
import pytest
from PIL import Image, ImageSequence
from test_video import needs_gl

from biped_sim.cli import main
from biped_sim.errors import ConfigError
from biped_sim.robots.biped import CELLS, DOUBLE, LEFT_SUPPORT
from biped_sim.run_settings import load_settings
from biped_sim.show.overlay import (
    ARROW_M_PER_N,
    COLOURS,
    LINE_M,
    Marks,
    Overlay,
    Painter,
    caption,
    marks_at,
    true_loads,
)
from biped_sim.show.video import VideoSettings, renderer, tracking_camera
from biped_sim.show.view import _mark
from biped_sim.sim.plant import scene_model
from biped_sim.sim.run import RunResult, simulate
from biped_sim.sim.stepper import Stepper, build

MM = 1e-3  # [m]


@pytest.fixture(scope="module")
def walk() -> RunResult:
    scenario, controller, _, _ = load_settings("uphill_5deg", {"seconds": 3.0}, None)
    return simulate(scenario, controller, ("uphill_5deg", "walk"))


def test_the_flag_names_the_marks() -> None:
    assert Overlay.from_flag("all") == Overlay()
    assert Overlay.from_flag("none").marks == ()
    assert Overlay.from_flag("loads,cop") == Overlay(cop=True, p_d=False, loads=True, phase=False)
    with pytest.raises(ConfigError) as caught:
        Overlay.from_flag("cop,pd")
    assert str(caught.value) == (
        "--overlay: expected some of cop,p_d,loads,phase, all or none (got 'cop,pd')"
    )


def test_a_bad_overlay_is_one_line_before_any_run(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "pendulum", "--overlay", "none"]) == 2
    assert capsys.readouterr().err == (
        "biped-sim: error: --overlay: none: expected with --video FILE\n"
    )
    for argv in (["run", "pendulum", "--video", "x.gif"], ["view", "flat"]):
        assert main([*argv, "--overlay", "phases"]) == 2
        assert capsys.readouterr().err == (
            "biped-sim: error: --overlay: expected some of cop,p_d,loads,phase, all or none "
            "(got 'phases')\n"
        )


def test_the_caption_names_the_phase_and_the_true_support_where_it_differs() -> None:
    loads = np.zeros(8)
    assert caption(Marks(loads, phase=DOUBLE, support=DOUBLE)) == "double support"
    assert caption(Marks(loads, phase=LEFT_SUPPORT, support=DOUBLE)) == (
        "single support on the left foot (both feet down)"
    )
    assert caption(Marks(loads, phase=2)) == "single support on the right foot"
    assert caption(Marks(loads)) == ""  # a controller without phases


def _scene(walk: RunResult, row: int, overlay: Overlay) -> tuple[mujoco.MjvScene, Painter, Any]:
    assert walk.settings is not None
    model = scene_model(walk.settings)
    data = mujoco.MjData(model)
    data.qpos[:] = walk.series["qpos"][row]
    mujoco.mj_forward(model, data)
    scene = mujoco.MjvScene(model, 100)
    painter = Painter(model, CELLS, overlay)
    painter.draw(scene, data, marks_at(walk.series, true_loads(walk.series, CELLS), row))
    return scene, painter, data


def _in_sole(data: mujoco.MjData, sole: int, point: np.ndarray) -> np.ndarray:
    return (point - data.site_xpos[sole]) @ data.site_xmat[sole].reshape(3, 3)


@pytest.mark.parametrize("support", [DOUBLE, LEFT_SUPPORT])
def test_the_marks_stand_where_the_judge_and_the_controller_put_them(
    walk: RunResult, support: int
) -> None:
    s = walk.series
    row = int(np.flatnonzero((s["support"] == support) & (s["phase"] == support))[50])
    scene, painter, data = _scene(walk, row, Overlay(phase=False))
    geoms = [scene.geoms[i] for i in range(scene.ngeom)]
    disc, line, *arrows = geoms
    assert disc.type == mujoco.mjtGeom.mjGEOM_CYLINDER
    # The disc is the true CoP of the judge (`cop_in_sole`), in each sole's frame, within 1 mm
    # (the drawn point is on the floor, the cells' centres 4 mm above it).
    for sole in (0, 1):
        drawn = _in_sole(data, painter.soles[sole], np.array(disc.pos))[:2]
        assert np.allclose(drawn, s["cop_in_sole"][row, sole], atol=MM)
    # The line is P_d across its sole (`p_d_sole`), along the sole's length.
    sole = painter.soles[int(s["p_d_sole"][row])]
    assert np.allclose(_in_sole(data, sole, np.array(line.pos))[:2], [0, s["p_d"][row]], atol=MM)
    # An arrow per cell loaded enough to draw one (1 N), up the floor's normal.
    drawn_n = 2.0 * LINE_M / ARROW_M_PER_N
    assert len(arrows) == int((s["load_raw"][row] > drawn_n).sum()) > 0
    assert all(a.type == mujoco.mjtGeom.mjGEOM_ARROW for a in arrows)


def test_the_viewer_marks_its_present_state() -> None:
    scenario, controller, _, _ = load_settings("flat", {}, None)
    plant, ctrl, robot = build(scenario, controller)
    stepper = Stepper(plant, robot.rate_hz)
    for _ in range(600):  # into the first single support
        stepper.act(ctrl.step(stepper.observe()))
        stepper.advance()
    texts: list[tuple[object, ...]] = []
    viewer = SimpleNamespace(user_scn=mujoco.MjvScene(plant.model, 100), set_texts=texts.append)
    painter = Painter(plant.model, plant.cells, Overlay())
    _mark(viewer, painter, plant.data, plant.sensors.raw_load(plant.data), ctrl)
    assert viewer.user_scn.geoms[0].type == mujoco.mjtGeom.mjGEOM_CYLINDER  # the true CoP
    ((_, _, names, values),) = texts
    assert names.split("\n") == ["phase", "true CoP", "P_d (controller)", "cell loads"]
    assert values.split("\n")[0] == "single support on the left foot"


def _pixel(scene: mujoco.MjvScene, point: np.ndarray, size: tuple[int, int]) -> tuple[int, int]:
    """The (row, column) where `point` shows in a frame of `size` (width, height) of `scene`."""
    cam = mujoco.mjv_averageCamera(scene.camera[0], scene.camera[1])  # the eyes' middle
    forward, up = np.array(cam.forward), np.array(cam.up)
    v = point - np.array(cam.pos)
    depth = v @ forward
    x = cam.frustum_near * (v @ np.cross(forward, up)) / depth
    y = cam.frustum_near * (v @ up) / depth
    half_width = 0.5 * (cam.frustum_top - cam.frustum_bottom) * size[0] / size[1]  # the aspect's
    u = (x - cam.frustum_center + half_width) / (2.0 * half_width) * size[0]
    w = (y - cam.frustum_bottom) / (cam.frustum_top - cam.frustum_bottom) * size[1]
    return size[1] - 1 - math.floor(w), math.floor(u)


@needs_gl
@pytest.mark.slow
def test_a_frame_with_the_overlay_differs_from_one_without_where_the_cop_is(
    walk: RunResult,
) -> None:
    assert walk.settings is not None
    model = scene_model(walk.settings)
    data = mujoco.MjData(model)
    row = int(np.flatnonzero(walk.series["support"] == DOUBLE)[800])
    data.qpos[:] = walk.series["qpos"][row]
    mujoco.mj_forward(model, data)
    camera = tracking_camera(model, model.body("torso").id)
    settings = VideoSettings(width=320, height=240)
    marks = marks_at(walk.series, true_loads(walk.series, CELLS), row)
    painter = Painter(model, CELLS, Overlay.from_flag("cop"))
    frames = []
    with renderer(model, settings) as render:
        for loads in (np.zeros(len(CELLS)), marks.loads):  # no CoP, then the run's
            render.update_scene(data, camera, painter.options)
            painter.draw(render.scene, data, marks._replace(loads=loads))
            frames.append(render.render().astype(int))
        disc = np.array(render.scene.geoms[render.scene.ngeom - 1].pos)
        r, c = _pixel(render.scene, disc, (settings.width, settings.height))
    near = (slice(r - 2, r + 3), slice(c - 2, c + 3))
    assert np.abs(frames[1][near] - frames[0][near]).sum(axis=-1).min() > 30
    orange = frames[1][near].reshape(-1, 3)
    assert ((orange[:, 0] > orange[:, 1] + 40) & (orange[:, 1] > orange[:, 2])).any()


@needs_gl
@pytest.mark.slow
def test_the_gif_holds_the_marks_colours_and_none_without_them(tmp_path: Path) -> None:
    def colours(overlay: str) -> set[tuple[int, int, int]]:
        gif = tmp_path / f"{overlay}.gif"
        args = ["run", "flat", "--seconds", "1", "--quiet", "--video", str(gif), "--fps", "4"]
        assert main([*args, "--overlay", overlay]) in (0, 1)
        frames = [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(Image.open(gif))]
        return {tuple(int(v) for v in c) for f in frames for c in f.reshape(-1, 3)}

    marks = {COLOURS["cop"], COLOURS["p_d"], COLOURS["loads"]}
    assert marks <= colours("all")
    assert not marks & colours("none")
