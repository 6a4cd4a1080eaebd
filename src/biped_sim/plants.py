"""The simulated robots: MuJoCo ids resolved once, sensors, the fall test and the ground truth.

A plant owns the `MjData`; the controller never sees it. The ground truth (`truth`) is for
recording and summaries only.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from biped_sim.kinematics import CELLS, MOTORS
from biped_sim.model import BODY, G, PendulumParams, home_state, load_scene, slope_quat
from biped_sim.sensing import LoadCellFaults, LoadCellNoise, LowPass, Sensors, cop_1d
from biped_sim.settings import Scenario

TIPPED_RAD = 0.05  # [rad] the pendulum's foot has tipped over its heel or toe
FALLEN_RAD = 0.6  # [rad] body (pendulum) or torso (biped) tilt from the floor's normal: fallen
NO_FORCE = np.zeros(3)


def push_window(scenario: Scenario, rate_hz: float) -> tuple[int, int, np.ndarray]:
    """The push as control steps [start, stop) and the force [N] that delivers its impulse
    exactly over them: impulse / ((stop - start) / rate)."""
    push = scenario.push
    start = round(push.start_s * rate_hz)
    steps = max(1, round(push.duration_s * rate_hz))
    return start, start + steps, np.array(push.impulse_ns) * rate_hz / steps


def scene_model(scenario: Scenario) -> mujoco.MjModel:
    """The compiled scene of a scenario: its model on its floor, with its payload."""
    return load_scene(
        scenario.model,
        scenario.slope_deg,
        scenario.payload_kg,
        scenario.cross_slope_deg,
        scenario.friction,
    )


class Plant:
    """What every plant holds: the compiled scene, its data, the sensors and the pushed body."""

    kind: str
    joints: tuple[str, ...]
    cells: tuple[str, ...]

    def __init__(self, scenario: Scenario, cutoff_hz: float, rate_hz: float) -> None:
        self.scenario = scenario
        self.model = scene_model(scenario)
        self.data = mujoco.MjData(self.model)
        self.sensors = Sensors(
            self.model,
            self.joints,
            self.cells,
            LoadCellNoise(scenario.noise_n, len(self.cells), scenario.seed),
            LowPass(cutoff_hz, rate_hz, len(self.cells)),
            LoadCellFaults(scenario.faults, self.cells, rate_hz, scenario.seed),
        )
        self.body_id = self.model.body(BODY[self.kind]).id
        self.force = np.array(scenario.force_n, dtype=float)
        self.push = push_window(scenario, rate_hz)

    def apply_forces(self, k: int) -> None:
        """Set the external force at the body's CoM for control step `k`: the constant force
        from its start time, plus the push's force in its window."""
        start, stop, push = self.push
        force = self.force if self.data.time >= self.scenario.force_start_s else NO_FORCE
        self.data.xfrc_applied[self.body_id, :3] = force + push if start <= k < stop else force

    def reset(self) -> None:
        raise NotImplementedError

    def fallen(self) -> bool:
        raise NotImplementedError

    def truth(self) -> dict[str, Any]:
        """The ground truth of this instant, for recording and summaries only."""
        raise NotImplementedError

    def model_summary(self) -> dict[str, float]:
        raise NotImplementedError


class PendulumPlant(Plant):
    """The two-link model of Fig. 2."""

    kind = "pendulum"
    joints = ("ankle",)
    cells = ("F_H", "F_T")

    def __init__(self, scenario: Scenario, cutoff_hz: float, rate_hz: float) -> None:
        super().__init__(scenario, cutoff_hz, rate_hz)
        self.params = PendulumParams.from_model(self.model)
        self.foot_pitch_adr = int(self.model.joint("foot_pitch").qposadr[0])
        self.ankle_adr = int(self.model.joint("ankle").qposadr[0])
        self.slope = math.radians(scenario.slope_deg)

    def reset(self) -> None:
        home_state(self.model, self.data, self.kind, self.scenario.slope_deg)
        self.data.qpos[self.ankle_adr] = self.slope + math.radians(self.scenario.initial_theta_deg)
        mujoco.mj_forward(self.model, self.data)

    def theta(self) -> float:
        """[rad] body angle from the world vertical, + leaning toward +x."""
        return float(self.data.qpos[self.foot_pitch_adr] + self.data.qpos[self.ankle_adr])

    def fallen(self) -> bool:
        tipped = abs(self.data.qpos[self.foot_pitch_adr] + self.slope) > TIPPED_RAD
        return tipped or abs(self.theta()) > FALLEN_RAD

    def truth(self) -> dict[str, Any]:
        f_heel, f_toe = self.sensors.raw_load(self.data)
        return {
            "theta": self.theta(),
            "ankle_torque": float(self.data.actuator_force[0]),
            "cop": cop_1d(float(f_heel), float(f_toe), self.params.l),
            "F_H": float(f_heel),
            "F_T": float(f_toe),
            "qpos": self.data.qpos.copy(),
        }

    def model_summary(self) -> dict[str, float]:
        p = self.params
        return {"M_kg": p.M, "L_m": p.L, "I_kgm2": p.I, "l_m": p.l, "m_kg": p.m}


class BipedPlant(Plant):
    """The six-motor biped on its (possibly tilted) floor."""

    kind = "biped"
    joints = MOTORS
    cells = CELLS

    def __init__(self, scenario: Scenario, cutoff_hz: float, rate_hz: float) -> None:
        super().__init__(scenario, cutoff_hz, rate_hz)
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, slope_quat(scenario.slope_deg, scenario.cross_slope_deg))
        self.floor_axes = rot.reshape(3, 3)  # columns: along the slope, lateral, floor normal
        self.weight = float(self.model.body_subtreemass[self.body_id]) * G
        self.sole_geoms = np.array(
            [[self.model.geom(c).id for c in CELLS[:4]], [self.model.geom(c).id for c in CELLS[4:]]]
        )
        self.sole_radius = float(self.model.geom_size[self.sole_geoms[0, 0], 0])

    def reset(self) -> None:
        sc = self.scenario
        home_state(self.model, self.data, self.kind, sc.slope_deg, sc.cross_slope_deg)

    def torso_in_floor(self) -> np.ndarray:
        """[m] the torso origin along the slope, across it and above it."""
        return self.data.xpos[self.body_id] @ self.floor_axes

    def tilt(self) -> float:
        """[rad] the torso's z axis from the world vertical."""
        return float(math.acos(min(1.0, self.data.xmat[self.body_id][8])))

    def pitch(self) -> float:
        """[rad] the torso's lean toward +x from the world vertical (sagittal plane)."""
        z_axis = self.data.xmat[self.body_id].reshape(3, 3)[:, 2]
        return float(math.atan2(z_axis[0], z_axis[2]))

    def fallen(self) -> bool:
        return self.tilt() > FALLEN_RAD or self.torso_in_floor()[2] < 0.12

    def clearance(self) -> np.ndarray:
        """[m] (left, right): each sole's lowest point above the floor plane."""
        heights = self.data.geom_xpos[self.sole_geoms] @ self.floor_axes[:, 2]
        return heights.min(axis=1) - self.sole_radius

    def truth(self) -> dict[str, Any]:
        return {
            "torso": self.torso_in_floor(),
            "tilt": self.tilt(),
            "pitch": self.pitch(),
            "load_raw": self.sensors.raw_load(self.data).copy(),
            "clearance": self.clearance(),
            "qpos": self.data.qpos.copy(),
        }

    def model_summary(self) -> dict[str, float]:
        return {"M_kg": self.weight / G, "weight_n": self.weight}


PLANTS: dict[str, type[Plant]] = {"pendulum": PendulumPlant, "biped": BipedPlant}
