"""Videos of a run and the interactive viewer: frames per period, the robot in every frame and
moving, and one-line errors where the machine cannot draw."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import mujoco
import numpy as np
import pytest
from OpenGL.error import NullFunctionError

from biped_sim.cli import main
from biped_sim.display import gl_backend
from biped_sim.errors import DisplayError
from biped_sim.show.video import VideoSettings, frame_rows, renderer
from biped_sim.sim.model import load_scene

pytestmark = (
    pytest.mark.slow
)  # the whole suite runs it; the quick tier (-m "not slow") leaves it out

LABEL_ROWS = 14  # [px] the time stamp's strip at the top of each frame


def _gl_problem() -> str | None:
    try:
        renderer(load_scene("pendulum"), VideoSettings()).close()
    except DisplayError as e:
        return str(e)
    return None


GL_PROBLEM = _gl_problem()
needs_gl = pytest.mark.skipif(
    GL_PROBLEM is not None and not os.environ.get("CI"),  # CI installs libosmesa6: never skip
    reason=f"cannot render here: {GL_PROBLEM}",
)


def _env(**changes: str | None) -> dict[str, str]:
    env = dict(os.environ)
    for key, value in changes.items():
        env.pop(key, None)
        if value is not None:
            env[key] = value
    return env


def robot_mask(frame: np.ndarray) -> np.ndarray:
    """Pixels of the robot's light grey body (the floor and the sky are blue)."""
    f = frame[LABEL_ROWS:].astype(int)
    return (f.min(axis=-1) > 120) & (np.ptp(f, axis=-1) < 30)


@needs_gl
def test_gif_has_a_frame_per_period_and_shows_the_robot_walking(tmp_path: Path) -> None:
    gif = tmp_path / "walk.gif"
    seconds, fps = 3, 10
    code = main(
        ["run", "flat", "--seconds", str(seconds), "--quiet"]
        + ["--video", str(gif), "--fps", str(fps), "--size", "160x120", "--overlay", "none"]
    )
    assert code in (0, 1)  # a bad input would be 2
    frames = iio.imread(gif, index=None)
    assert frames.shape[1:] == (120, 160, 3)
    assert abs(len(frames) - seconds * fps) <= 1
    masks = np.array([robot_mask(f) for f in frames])
    # The camera follows: the robot covers more than 1 % of every frame (about 5 % here).
    assert masks.mean(axis=(1, 2)).min() > 0.01
    # It moves: its silhouette changes by more than 0.5 % of the frame (the legs swing).
    assert max(float((m ^ masks[0]).mean()) for m in masks) > 0.005


def test_frames_are_taken_every_period_up_to_the_last_recorded_instant() -> None:
    time = np.arange(0, 1234) * 1e-3  # a run that ended (fell) at 1.234 s, recorded at 1 kHz
    rows = frame_rows(time, 25.0)
    assert len(rows) == 31  # 0, 0.04, ..., 1.20 s
    assert np.array_equal(rows, 40 * np.arange(31))
    assert VideoSettings(fps=15.0).frame_rate(".gif") == pytest.approx(100 / 7)  # 7 cs a frame
    assert VideoSettings(fps=15.0).frame_rate(".mp4") == 15.0


def test_gl_backend_respects_the_user_and_falls_back_to_the_cpu() -> None:
    assert gl_backend({"MUJOCO_GL": "glfw"}, gpu=False) == "glfw"
    assert gl_backend({"PYOPENGL_PLATFORM": "egl"}, gpu=False) == "egl"
    assert gl_backend({"DISPLAY": ":0"}, gpu=True) is None  # MuJoCo's own default, glfw
    assert gl_backend({}, gpu=True) == "egl"
    assert gl_backend({}, gpu=False) == "osmesa"


def test_a_missing_gl_backend_is_one_line_saying_what_to_install() -> None:
    # PyOpenGL bound to another platform makes MuJoCo's OSMesa backend fail to import, the same
    # ImportError path as a missing libOSMesa; it fails before the run.
    out = subprocess.run(
        [sys.executable, "-m", "biped_sim.cli", "run", "pendulum", "--video", "x.gif"],
        env=_env(MUJOCO_GL="osmesa", PYOPENGL_PLATFORM="glx"),
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1, out.stderr
    assert lines[0].startswith(
        "biped-sim: error: --video: cannot open an OpenGL context with MUJOCO_GL=osmesa ("
    )
    assert lines[0].endswith(
        "on a CPU install Mesa's OSMesa (Debian: apt-get install libosmesa6) and set "
        "MUJOCO_GL=osmesa; on a GPU set MUJOCO_GL=egl"
    )


def test_a_missing_gl_library_is_one_line_naming_the_function(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # Without libOSMesa, PyOpenGL binds nothing and MuJoCo's OSMesa context fails at its first call.
    def missing(*args: object) -> None:
        raise NullFunctionError(
            "Attempt to call an undefined function OSMesaCreateContextExt: the library it belongs "
            "to was not found on this machine. Check bool(OSMesaCreateContextExt) before calling."
        )

    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    monkeypatch.setattr(mujoco, "Renderer", missing)
    with pytest.raises(DisplayError) as caught:
        renderer(load_scene("pendulum"), VideoSettings())
    assert str(caught.value) == (
        "--video: cannot open an OpenGL context with MUJOCO_GL=osmesa (its library is missing: "
        "undefined function OSMesaCreateContextExt); on a CPU install Mesa's OSMesa (Debian: "
        "apt-get install libosmesa6) and set MUJOCO_GL=osmesa; on a GPU set MUJOCO_GL=egl"
    )


def test_an_unknown_gl_backend_is_one_line_before_any_command() -> None:
    # MuJoCo refuses an unknown MUJOCO_GL when it is imported, so no command could run.
    out = subprocess.run(
        [sys.executable, "-m", "biped_sim.cli", "run", "flat"]
        + ["--seconds", "1", "--video", "x.gif"],
        env=_env(MUJOCO_GL="banana"),
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert (out.returncode, out.stderr) == (
        2,
        "biped-sim: error: MUJOCO_GL: expected glfw, egl or osmesa, or unset (got 'banana')\n",
    )


def test_bad_video_flags_are_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "pendulum", "--video", "x.avi"]) == 2
    assert capsys.readouterr().err == (
        "biped-sim: error: --video: expected a .gif or .mp4 file (got 'x.avi')\n"
    )
    assert main(["run", "pendulum", "--video", "x.gif", "--size", "320by240"]) == 2
    assert capsys.readouterr().err == (
        "biped-sim: error: --size: expected WIDTHxHEIGHT in pixels, 16 to 4096 (got '320by240')\n"
    )
    assert main(["run", "pendulum", "--video", "x.gif", "--fps", "0"]) == 2
    assert capsys.readouterr().err == (
        "biped-sim: error: --fps: expected a frame rate in (0, 100] (got 0)\n"
    )


def test_view_without_a_display_says_so_in_one_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["view", "flat"]) == 2
    assert capsys.readouterr().err == (
        "biped-sim: error: view: no display (DISPLAY and WAYLAND_DISPLAY are unset): run it on a "
        "desktop or under xvfb-run, or render a video instead with biped-sim run SCENARIO "
        "--video FILE\n"
    )


needs_xvfb = pytest.mark.skipif(
    shutil.which("Xvfb") is None, reason="Xvfb is not installed (apt-get install xvfb)"
)


def view_under_xvfb(*args: str) -> subprocess.CompletedProcess[str]:
    """`biped-sim view ARGS` on a virtual display."""
    xvfb = subprocess.Popen(
        ["Xvfb", "-displayfd", "1", "-screen", "0", "640x480x24", "-nolisten", "tcp"],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    try:
        assert xvfb.stdout is not None
        display = f":{xvfb.stdout.readline().strip()}"
        return subprocess.run(
            [sys.executable, "-m", "biped_sim.cli", "view", *args],
            env=_env(DISPLAY=display, MUJOCO_GL="glfw", WAYLAND_DISPLAY=None),
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
    finally:
        xvfb.terminate()
        xvfb.wait(timeout=10)


@needs_xvfb
def test_view_runs_the_walking_controller_under_xvfb() -> None:
    out = view_under_xvfb("flat", "--seconds", "1")
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("flat / walk: 1.0 s simulated in the viewer in ")
    assert "fell" not in out.stdout


@needs_xvfb
def test_the_viewer_runs_the_scenarios_push_and_judges_the_fall() -> None:
    """The viewer steps as `simulate` does: a 6 N s push to the left at 0.5 s fells the robot."""
    sets = ["--set", "push.impulse_ns=[0.0, 6.0, 0.0]", "--set", "push.start_s=0.5"]
    out = view_under_xvfb("flat", "--seconds", "3", *sets)
    assert out.returncode == 0, out.stderr
    assert re.search(r", fell at [0-9.]+ s$", out.stdout.strip()), out.stdout


def test_a_command_that_draws_nothing_loads_no_opengl() -> None:
    """With `MUJOCO_GL` unset, `run` without `--video` imports MuJoCo with its OpenGL off."""
    code = (
        "import sys; from biped_sim.cli import main; "
        "main(['run', 'pendulum', '--seconds', '0.01', '--quiet']); "
        "print('OpenGL' in sys.modules, __import__('os').environ['MUJOCO_GL'])"
    )
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=False
    )
    assert done.stdout.split()[-2:] == ["False", "disable"], done.stderr
