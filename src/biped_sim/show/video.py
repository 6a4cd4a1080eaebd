"""Videos of a run: MuJoCo's offscreen renderer replays the recorded `qpos` series after the run,
from a camera that tracks the robot's centre of mass, with the overlay's marks (`show.overlay`);
imageio writes the frames (GIF through Pillow, MP4 through ffmpeg). The physics loop pays nothing
for a video.
"""

from __future__ import annotations

import math
import os
import re
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import imageio.v2 as imageio
import mujoco
import numpy as np
from OpenGL.error import NullFunctionError  # after mujoco, which picks PyOpenGL's platform
from PIL import Image, ImageDraw, ImageFont
from tqdm import tqdm

from biped_sim.display import INSTALL_HINT, glfw_reason
from biped_sim.errors import ConfigError, DisplayError
from biped_sim.outputs import check_output
from biped_sim.robots import ROBOTS, plant_class
from biped_sim.scenario import Scenario
from biped_sim.show.overlay import (
    COLOURS,
    EVERY_MARK,
    LABELS,
    Overlay,
    Painter,
    caption,
    marks_at,
    true_loads,
)
from biped_sim.sim.plant import scene_model
from biped_sim.sim.run import RunResult

SUFFIXES = (".gif", ".mp4")
MAX_FPS = 100.0  # [1/s] a GIF's shortest delay is one centisecond
MAX_SIDE = 4096  # [px]
CAMERA_ELEVATION_DEG = -25.0  # [deg] looking down enough to see the marks on the floor
CAMERA_EXTENTS = 1.2  # the camera's distance in the scene's extents (the biped's: 0.72 m)
WHITE = (255, 255, 255)
GIF_BITS = 6  # a 64-colour palette per GIF frame: 30 % smaller than 256 colours, alike to the eye


@dataclass(frozen=True)
class VideoSettings:
    """The video's frame rate and frame size."""

    fps: float = 25.0  # [1/s] frames per simulated second
    width: int = 320  # [px]
    height: int = 240  # [px]

    @classmethod
    def from_flags(cls, fps: float, size: str) -> VideoSettings:
        """From `--fps N` and `--size WxH`; a one-line ConfigError naming the flag otherwise."""
        if not 0.0 < fps <= MAX_FPS:
            raise ConfigError(
                "--fps", None, f"expected a frame rate in (0, {MAX_FPS:g}] (got {fps:g})"
            )
        match = re.fullmatch(r"(\d+)x(\d+)", size)
        if match is None or not all(16 <= int(v) <= MAX_SIDE for v in match.groups()):
            raise ConfigError(
                "--size", None, f"expected WIDTHxHEIGHT in pixels, 16 to {MAX_SIDE} (got {size!r})"
            )
        return cls(fps, int(match[1]), int(match[2]))

    def frame_rate(self, suffix: str) -> float:
        """[1/s] the rate frames are taken at: a GIF's delays are whole centiseconds, so for a GIF
        the nearest rate that plays back in real time."""
        return 100.0 / max(1, round(100.0 / self.fps)) if suffix == ".gif" else self.fps


def frame_rows(time: np.ndarray, fps: float) -> np.ndarray:
    """The recorded row shown at each frame time k / fps, from 0 to the last recorded instant."""
    count = math.floor(time[-1] * fps + 1e-9) + 1
    return np.searchsorted(time, np.arange(count) / fps + 1e-9, side="right") - 1


def tracking_camera(model: mujoco.MjModel, body_id: int) -> mujoco.MjvCamera:
    """The scene's default free camera (its `visual/global` azimuth), `CAMERA_ELEVATION_DEG`
    above the floor and `CAMERA_EXTENTS` of the scene away, tracking the centre of mass of
    `body_id`'s subtree; its view stays upright in the world, so the floor's slope shows."""
    camera = mujoco.MjvCamera()
    mujoco.mjv_defaultFreeCamera(model, camera)
    camera.elevation, camera.distance = CAMERA_ELEVATION_DEG, CAMERA_EXTENTS * model.stat.extent
    camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    camera.trackbodyid = body_id
    return camera


def renderer(model: mujoco.MjModel, settings: VideoSettings) -> mujoco.Renderer:
    """MuJoCo's offscreen renderer, or a one-line DisplayError saying what to install."""
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, settings.width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, settings.height)
    with warnings.catch_warnings(record=True) as caught:  # GLFW warns, then MuJoCo fails
        warnings.simplefilter("always")
        try:
            return mujoco.Renderer(model, settings.height, settings.width)
        except NullFunctionError as e:  # PyOpenGL found no library to bind, as without libOSMesa
            function = str(e).split(":")[0].removeprefix("Attempt to call an ")
            cause = f"its library is missing: {function}"
        except (ImportError, RuntimeError, mujoco.FatalError) as e:
            cause = " ".join((glfw_reason(caught) or str(e)).split())[:200]
    backend = os.environ.get("MUJOCO_GL", "glfw (MUJOCO_GL unset)")
    raise DisplayError(
        f"--video: cannot open an OpenGL context with MUJOCO_GL={backend} ({cause}); {INSTALL_HINT}"
    )


def check_video(path: str | Path, settings: VideoSettings, scenario: Scenario) -> None:
    """Before the run: the file's type and an OpenGL context to render with."""
    check_output("--video", path, SUFFIXES)
    renderer(scene_model(scenario), settings).close()


def _writer(path: Path, fps: float) -> Any:
    if path.suffix == ".gif":
        return imageio.get_writer(path, duration=1000.0 / fps, loop=0, bits=GIF_BITS)
    return imageio.get_writer(path, fps=fps, macro_block_size=2, ffmpeg_log_level="error")


def _stamp(frame: np.ndarray, text: str, legend: tuple[str, ...] = ()) -> np.ndarray:
    """The frame with `text` in its top-left corner and the marks of `legend` named in their
    colours along its bottom."""
    image = Image.fromarray(frame)
    draw = ImageDraw.Draw(image)
    size = max(10, image.height // 24)  # [px]
    font = ImageFont.load_default(size=size)
    draw.text((4, 2), text, fill=WHITE, font=font)
    x = 4.0
    for mark in legend:
        draw.text((x, image.height - 4 - size), LABELS[mark], fill=COLOURS[mark], font=font)
        x += draw.textlength(LABELS[mark] + "   ", font=font)
    return np.asarray(image)


def _gif_colours(frame: np.ndarray, colours: list[tuple[int, int, int]]) -> np.ndarray:
    """The frame in at most 2**GIF_BITS colours that include `colours`: each pixel its colour in
    Pillow's palette of the rest, or the nearest of `colours` where that is nearer, so that the
    GIF's quantiser keeps small marks of those colours (its own palette would drop them)."""
    own = Image.fromarray(frame).quantize(2**GIF_BITS - len(colours), Image.Quantize.FASTOCTREE)
    own = own.convert("RGB")
    rgb, own_rgb, marks = frame.astype(int), np.asarray(own).astype(int), np.array(colours)
    to_marks = ((rgb[..., None, :] - marks) ** 2).sum(axis=-1)
    nearer = to_marks.min(axis=-1) < ((rgb - own_rgb) ** 2).sum(axis=-1)
    return np.where(nearer[..., None], marks[to_marks.argmin(axis=-1)], own_rgb).astype(np.uint8)


def write_video(
    result: RunResult,
    scenario: Scenario,
    path: str | Path,
    settings: VideoSettings,
    progress: bool = False,
    overlay: Overlay = EVERY_MARK,
) -> int:
    """Render `result`'s recorded poses to `path` (.gif or .mp4), whole whatever the run's
    outcome, with `overlay`'s marks; returns the number of frames."""
    path = Path(path)
    model = scene_model(scenario)
    data = mujoco.MjData(model)
    time, qpos = result.series["time"], result.series["qpos"]
    fps = settings.frame_rate(path.suffix)
    rows = frame_rows(time, fps)
    camera = tracking_camera(model, model.body(ROBOTS[scenario.model].body).id)
    cells = plant_class(scenario.model).cells
    painter, loads = Painter(model, cells, overlay), true_loads(result.series, cells)
    legend = painter.legend("p_d" in result.series)
    colours = [WHITE, *(COLOURS[m] for m in legend)] if legend and path.suffix == ".gif" else []
    path.parent.mkdir(parents=True, exist_ok=True)
    with renderer(model, settings) as render, _writer(path, fps) as out:
        for k in tqdm(
            rows, desc=f"video {path.name}", unit="frame", disable=not progress, leave=False
        ):
            data.qpos[:] = qpos[k]
            mujoco.mj_forward(model, data)
            render.update_scene(data, camera, painter.options)
            marks = marks_at(result.series, loads, k)
            painter.draw(render.scene, data, marks)
            text = f"{result.scenario}  t {time[k]:.2f} s"
            if overlay.phase and caption(marks):
                text += f"  {caption(marks)}"
            frame = _stamp(render.render(), text, legend)
            out.append_data(_gif_colours(frame, colours) if colours else frame)
    return len(rows)
