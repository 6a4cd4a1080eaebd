"""Videos of a run: MuJoCo's offscreen renderer replays the recorded `qpos` series after the run,
from a camera that tracks the robot's centre of mass; imageio writes the frames (GIF through
Pillow, MP4 through ffmpeg). The physics loop pays nothing for a video.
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
from PIL import Image, ImageDraw
from tqdm import tqdm

from biped_sim.errors import ConfigError, DisplayError
from biped_sim.outputs import check_output
from biped_sim.robots import ROBOTS
from biped_sim.scenario import Scenario
from biped_sim.show.display import INSTALL_HINT, glfw_reason
from biped_sim.sim.plant import scene_model
from biped_sim.sim.run import RunResult

SUFFIXES = (".gif", ".mp4")
MAX_FPS = 100.0  # [1/s] a GIF's shortest delay is one centisecond
MAX_SIDE = 4096  # [px]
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
    """The scene's default free camera (its `visual/global` azimuth and elevation, 1.5 extents
    away), tracking the centre of mass of `body_id`'s subtree; its view stays upright in the world,
    so the floor's slope shows."""
    camera = mujoco.MjvCamera()
    mujoco.mjv_defaultFreeCamera(model, camera)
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


def _stamp(frame: np.ndarray, text: str) -> np.ndarray:
    """The frame with `text` in its top-left corner."""
    image = Image.fromarray(frame)
    ImageDraw.Draw(image).text((4, 2), text, fill=(255, 255, 255))
    return np.asarray(image)


def write_video(
    result: RunResult,
    scenario: Scenario,
    path: str | Path,
    settings: VideoSettings,
    progress: bool = False,
) -> int:
    """Render `result`'s recorded poses to `path` (.gif or .mp4), whole whatever the run's
    outcome; returns the number of frames."""
    path = Path(path)
    model = scene_model(scenario)
    data = mujoco.MjData(model)
    time, qpos = result.series["time"], result.series["qpos"]
    fps = settings.frame_rate(path.suffix)
    rows = frame_rows(time, fps)
    camera = tracking_camera(model, model.body(ROBOTS[scenario.model].body).id)
    path.parent.mkdir(parents=True, exist_ok=True)
    with renderer(model, settings) as render, _writer(path, fps) as out:
        for k in tqdm(
            rows, desc=f"video {path.name}", unit="frame", disable=not progress, leave=False
        ):
            data.qpos[:] = qpos[k]
            mujoco.mj_forward(model, data)
            render.update_scene(data, camera)
            out.append_data(_stamp(render.render(), f"{result.scenario}  t {time[k]:.2f} s"))
    return len(rows)
