"""The plants' recorded ground truth: derived after the run from the raw rows copied each step, it
equals what MuJoCo's own arrays give at each instant."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from biped_sim.plants import BipedPlant
from biped_sim.settings import load_settings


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
    expected: dict[str, list] = {k: [] for k in ("torso", "tilt", "pitch", "clearance")}
    floor, body = plant.floor_axes, plant.body_id
    for k in range(steps):
        data.ctrl[:] = 0.3 * rng.uniform(lo, hi)
        plant.record(k)
        rot = data.xmat[body].reshape(3, 3)
        expected["torso"].append(data.xpos[body] @ floor)
        expected["tilt"].append(math.acos(min(1.0, rot[2, 2])))
        expected["pitch"].append(math.atan2(rot[0, 2], rot[2, 2]))
        heights = data.geom_xpos[plant.sole_geoms] @ floor[:, 2]
        expected["clearance"].append(heights.min(axis=1) - plant.sole_radius)
        mujoco.mj_step(model, data, 2)
    truth = plant.truth(steps)
    for name, values in expected.items():
        assert truth[name] == pytest.approx(np.array(values), abs=1e-12), name
    assert truth["clearance"].min() < 0.01 < truth["torso"][:, 2].min()  # on the floor, standing
