"""The plants' recorded ground truth: derived after the run from the raw rows copied each step, it
equals what MuJoCo's own arrays give at each instant (the torso, the soles' clearance, the true
CoP in each sole's frame and each sole's centre in the other's)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from biped_sim.api import load_scenario, simulate
from biped_sim.robots.biped import CELLS
from biped_sim.robots.biped.plant import BipedPlant
from biped_sim.run_settings import load_settings
from biped_sim.sim.model import PendulumParams, load_scene
from biped_sim.sim.stepper import build


@pytest.mark.parametrize("slope_deg", [0.0, 5.0])
def test_biped_truth_from_the_rows_equals_mujocos_arrays(slope_deg: float) -> None:
    scenario, controller, _, _ = load_settings("flat", {"slope_deg": slope_deg})
    plant = BipedPlant(scenario, controller.filter.cutoff_hz, controller.rate_hz)
    plant.reset()
    model, data = plant.model, plant.data
    steps = 300
    plant.start_recording(steps)
    rng = np.random.default_rng(2)
    lo, hi = model.actuator_ctrlrange.T
    names = ("torso", "tilt", "pitch", "clearance", "cop_in_sole", "other_sole")
    expected: dict[str, list] = {k: [] for k in names}
    floor, body = plant.floor_axes, plant.body_id
    cells = [model.site(c).id for c in CELLS]
    soles = [model.site(f"{side}_sole").id for side in ("left", "right")]
    for k in range(steps):
        data.ctrl[:] = 0.3 * rng.uniform(lo, hi)
        plant.record(k)
        rot = data.xmat[body].reshape(3, 3)
        expected["torso"].append(data.xpos[body] @ floor)
        expected["tilt"].append(math.acos(min(1.0, rot[2, 2])))
        expected["pitch"].append(math.atan2(rot[0, 2], rot[2, 2]))
        heights = data.geom_xpos[plant.sole_geoms] @ floor[:, 2]
        expected["clearance"].append(heights.min(axis=1) - plant.sole_radius)
        force = data.sensordata[plant.sensors.cell_adr]
        cop = force @ data.site_xpos[cells] / force.sum() if force.sum() > 0 else np.full(3, np.nan)
        frames = [(data.site_xpos[i], data.site_xmat[i].reshape(3, 3)) for i in soles]
        expected["cop_in_sole"].append([((cop - o) @ r)[:2] for o, r in frames])
        expected["other_sole"].append(
            [((frames[1 - f][0] - o) @ r)[:2] for f, (o, r) in enumerate(frames)]
        )
        mujoco.mj_step(model, data, 2)
    truth = plant.truth(steps)
    for name, values in expected.items():
        assert truth[name] == pytest.approx(np.array(values), abs=1e-12, nan_ok=True), name
    assert truth["clearance"].min() < 0.01 < truth["torso"][:, 2].min()  # on the floor, standing


def test_the_two_link_controller_is_told_its_own_model_not_the_payload() -> None:
    scenario, controller, *_ = load_settings("pendulum", {"payload_kg": 0.5})
    plant, ctrl, _ = build(scenario, controller)
    own = PendulumParams.from_model(load_scene("pendulum"))
    assert plant.params.M == pytest.approx(own.M + 0.5)  # the world carries it
    assert ctrl.params == own


def test_a_physics_table_sets_the_scenes_solver_options() -> None:
    """Each `physics` key reaches the compiled scene; the rest keep the MJCF's, and the summary
    says which ran, and with which `hardware`."""
    scenario = load_scenario(
        "flat", {"physics.timestep_s": 0.00025, "physics.cone": "pyramidal"}, seconds=0.01
    )
    result = simulate(scenario)
    assert result.summary.hardware["actuators"] == "ideal"
    assert result.summary.physics == {
        "timestep_s": 0.00025,
        "cone": "pyramidal",
        "impratio": 100.0,
        "iterations": 100,
        "tolerance": 1e-8,
        "torsion_m": None,
    }


@pytest.mark.parametrize("torsion", [None, 0.005])
def test_torsion_gives_every_floor_contact_a_patchs_torsional_friction(
    torsion: float | None,
) -> None:
    """`physics.torsion_m`: the soles' contacts resist a moment about the normal (condim 4, that
    coefficient); unset they are the MJCF's point contacts, which resist none."""
    changes = {} if torsion is None else {"physics.torsion_m": torsion}
    scenario, controller, *_ = load_settings("flat", changes)
    plant, *_ = build(scenario, controller)
    plant.reset()
    mujoco.mj_step(plant.model, plant.data, 20)  # 10 ms: settled on the soles
    floor = plant.model.geom("floor").id
    contacts = [c for c in plant.data.contact if floor in (c.geom1, c.geom2)]
    assert len(contacts) == 8  # the eight cells, standing
    assert {int(c.dim) for c in contacts} == {3 if torsion is None else 4}
    if torsion is not None:
        assert all(c.friction[2] == pytest.approx(torsion) for c in contacts)
    summary = simulate(load_scenario("flat", changes, seconds=0.01)).summary
    assert summary.physics["torsion_m"] == torsion
