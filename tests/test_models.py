"""The MJCF models: they compile, step under random controls without warnings, and have the
paper's dimensions (read from the compiled model)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from biped_sim.robots.biped import CELLS, MOTORS
from biped_sim.sim.model import home_state, load_scene


def step_random(model: mujoco.MjModel, data: mujoco.MjData, seconds: float, seed: int) -> None:
    """Step under uniformly random controls within each ctrlrange, resampled every 10 ms."""
    rng = np.random.default_rng(seed)
    lo, hi = model.actuator_ctrlrange.T
    for i in range(round(seconds / model.opt.timestep)):
        if i % 20 == 0:
            data.ctrl[:] = rng.uniform(lo, hi)
        mujoco.mj_step(model, data)


@pytest.mark.parametrize("kind", ["pendulum", "biped"])
@pytest.mark.parametrize("slope_deg", [0.0, 5.0, -5.0])
def test_scene_steps_one_second_of_random_controls_without_warnings(
    kind: str, slope_deg: float
) -> None:
    model = load_scene(kind, slope_deg)
    data = mujoco.MjData(model)
    home_state(model, data, kind, slope_deg)
    step_random(model, data, 1.0, seed=1)
    assert [w.number for w in data.warning] == [0] * len(data.warning)
    assert np.isfinite(data.qpos).all()


def test_biped_mass_and_size_match_the_paper() -> None:
    model = load_scene("biped")
    data = mujoco.MjData(model)
    home_state(model, data, "biped", 0.0)
    assert model.body_subtreemass[model.body("torso").id] == pytest.approx(4.12, rel=0.01)
    # Extents of the visual geometry in the home pose (boxes: centre +- rotated half sizes).
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for g in range(model.ngeom):
        if model.geom_group[g] != 2 or model.geom_type[g] != mujoco.mjtGeom.mjGEOM_BOX:
            continue
        half = np.abs(data.geom_xmat[g].reshape(3, 3)) @ model.geom_size[g]
        lo, hi = np.minimum(lo, data.geom_xpos[g] - half), np.maximum(hi, data.geom_xpos[g] + half)
    height, width, foot = hi[2] - lo[2], hi[1] - lo[1], hi[0] - lo[0]
    assert height == pytest.approx(0.290, abs=0.003)
    assert width == pytest.approx(0.270, abs=0.003)
    assert foot == pytest.approx(0.160, abs=0.002)


def test_biped_has_six_named_motors_and_eight_load_cells() -> None:
    model = load_scene("biped")
    assert [model.actuator(i).name for i in range(model.nu)] == list(MOTORS)
    for cell in CELLS:
        assert model.sensor(cell).type[0] == mujoco.mjtSensor.mjSENS_TOUCH
    # The hip motors drive two joints each through a tendon, kept together by an equality.
    assert {model.equality(i).name for i in range(model.neq)} == {
        "hip_sway_coupling",
        "hip_swing_coupling",
    }


def test_one_hip_motor_drives_both_legs() -> None:
    """hip_sway moves both hip rolls equally, hip_swing both pitches oppositely (feet in the air)."""
    model = load_scene("biped")
    model.opt.gravity[:] = 0.0
    data = mujoco.MjData(model)
    home_state(model, data, "biped", 0.0)
    data.qpos[2] += 0.1  # lift the robot off the floor
    data.ctrl[MOTORS.index("hip_swing")] = 1.0
    data.ctrl[MOTORS.index("hip_sway")] = 0.5
    for _ in range(200):
        mujoco.mj_step(model, data)
    q = {
        n: data.qpos[model.joint(n).qposadr[0]]
        for n in ("left_hip_roll", "right_hip_roll", "left_hip_pitch", "right_hip_pitch")
    }
    assert abs(q["left_hip_pitch"]) > 0.01 and abs(q["left_hip_roll"]) > 0.01
    assert q["left_hip_roll"] == pytest.approx(q["right_hip_roll"], abs=1e-3)
    assert q["left_hip_pitch"] == pytest.approx(-q["right_hip_pitch"], abs=1e-3)


def test_pendulum_ankle_is_at_the_soles_level() -> None:
    model = load_scene("pendulum")
    data = mujoco.MjData(model)
    home_state(model, data, "pendulum", 0.0)
    ankle_z = data.xanchor[model.joint("ankle").id][2]
    contact_z = data.site_xpos[model.site("heel").id][2] - model.geom("heel").size[0]
    assert ankle_z == pytest.approx(contact_z, abs=1e-6)
