"""The interactive viewer: MuJoCo's passive viewer with the controller running in real time, so that
the robot can be pushed with the mouse and seen to recover.

Push: double-click a body to select it, then Ctrl + right-drag to pull it (Ctrl + left-drag to
twist it). The viewer applies the push through `xfrc_applied` at each sync, which clears it first;
the run is the stepper's (`sim.stepper`), as `simulate`'s: the scenario's force, push and faults,
the fall test and the divergence check, with the mouse's pull added on the torso.
"""

from __future__ import annotations

import os
import threading
import time
import warnings
from dataclasses import dataclass
from typing import Any

import glfw
import mujoco
import mujoco.viewer
import numpy as np

from biped_sim.display import glfw_reason, has_display
from biped_sim.errors import DisplayError
from biped_sim.scenario import Scenario
from biped_sim.show.overlay import EVERY_MARK, Overlay, Painter, marks_at, viewer_texts
from biped_sim.show.video import tracking_camera
from biped_sim.sim.controller import probes as probes_of
from biped_sim.sim.run import split_columns
from biped_sim.sim.stepper import Stepper, build

SYNC_HZ = 60.0  # [1/s] how often the viewer takes the state and the mouse's push


@dataclass(frozen=True)
class Viewed:
    """What a viewer session ran."""

    sim_s: float  # [s] simulated
    wall_s: float  # [s] on the clock, from the window's opening (more than sim_s if it lagged)
    fell_at_s: float | None  # [s] when the robot first fell or MuJoCo diverged, None if neither
    outcome: str = "ok"  # the stepper's: "ok", "fell" or "diverged" (it ran on after either)


def view(
    scenario: Scenario, controller: Any, seconds: float | None = None, overlay: Overlay = EVERY_MARK
) -> Viewed:
    """Run `scenario` under `controller` settings in the viewer, in real time (or as fast as the
    machine allows), with `overlay`'s marks, until the window closes or `seconds` of simulated
    time have passed."""
    if not has_display(os.environ):
        raise DisplayError(
            "view: no display (DISPLAY and WAYLAND_DISPLAY are unset): run it on a desktop or "
            "under xvfb-run, or render a video instead with biped-sim run SCENARIO --video FILE"
        )
    plant, ctrl, robot = build(scenario, controller)
    model, data = plant.model, plant.data
    stepper = Stepper(plant, robot.rate_hz)
    steps_per_sync = max(1, round(robot.rate_hz / SYNC_HZ))
    painter = Painter(model, plant.cells, overlay)
    with warnings.catch_warnings(record=True) as caught:  # GLFW warns why it cannot start
        warnings.simplefilter("always")
        if not glfw.init():
            raise DisplayError(
                f"view: cannot open a window ({glfw_reason(caught) or 'GLFW failed'})"
            )
    before = set(threading.enumerate())
    handle = mujoco.viewer.launch_passive(model, data)
    ui_threads = set(threading.enumerate()) - before
    with handle as viewer:
        with viewer.lock():
            _look(viewer, tracking_camera(model, plant.body_id), painter.options)
        wall0, sim0 = time.perf_counter(), data.time
        while viewer.is_running() and (seconds is None or data.time - sim0 < seconds):
            _mark(viewer, painter, data, plant.sensors.raw_load(data), ctrl)
            viewer.sync()
            pull = data.xfrc_applied[plant.body_id, :3].copy()  # the mouse's, on the torso
            for _ in range(steps_per_sync):
                obs = stepper.observe()
                data.xfrc_applied[plant.body_id, :3] += pull
                stepper.act(ctrl.step(obs))
                stepper.advance()
            time.sleep(max(0.0, data.time - sim0 - (time.perf_counter() - wall0)))
    for thread in ui_threads:  # let the window close before the interpreter exits
        thread.join(timeout=10.0)
    wall_s = time.perf_counter() - wall0
    return Viewed(data.time - sim0, wall_s, stepper.fell_at, stepper.outcome)


def _look(viewer: Any, camera: mujoco.MjvCamera, options: mujoco.MjvOption) -> None:
    """The video's camera and its transparency for the viewer."""
    viewer.cam.type, viewer.cam.trackbodyid = camera.type, camera.trackbodyid
    viewer.cam.azimuth, viewer.cam.elevation = camera.azimuth, camera.elevation
    viewer.cam.distance = camera.distance
    viewer.opt.flags[:] = options.flags


def _mark(viewer: Any, painter: Painter, data: mujoco.MjData, loads: np.ndarray, ctrl: Any) -> None:
    """The overlay of the viewer's present state: the true `loads` and the controller's last
    probes (`P_d`, the phase), as its user scene (copied at its next sync) and its text."""
    spec, probe = probes_of(ctrl), getattr(ctrl, "probe", None)
    series = split_columns(np.array([probe()]), spec) if spec and probe else {}
    marks = marks_at(series, loads[None], 0)
    viewer.user_scn.ngeom = 0
    painter.draw(viewer.user_scn, data, marks)
    names, values = viewer_texts(painter, marks, "p_d" in series)
    viewer.set_texts((None, mujoco.mjtGridPos.mjGRID_BOTTOMLEFT, names, values))
