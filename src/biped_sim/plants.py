"""The simulated robots: MuJoCo ids resolved once, sensors, the fall test and the ground truth.

A plant owns the `MjData`; the controller never sees it. The ground truth (`truth`) is for
recording and summaries only.
"""

from __future__ import annotations

import math

import mujoco
from biped_sim.model import BODY, PendulumParams, home_state, load_scene
from biped_sim.sensing import LoadCellNoise, LowPass, Sensors, cop_1d
from biped_sim.settings import Scenario

TIPPED_RAD = 0.05  # [rad] the pendulum's foot has tipped over its heel or toe
FALLEN_RAD = 0.6  # [rad] body (pendulum) or torso (biped) tilt from the floor's normal: fallen


class PendulumPlant:
    """The two-link model of Fig. 2."""

    kind = "pendulum"
    joints = ("ankle",)
    cells = ("F_H", "F_T")

    def __init__(self, scenario: Scenario, cutoff_hz: float, rate_hz: float) -> None:
        self.scenario = scenario
        self.model = load_scene(self.kind, scenario.slope_deg, scenario.payload_kg)
        self.data = mujoco.MjData(self.model)
        self.params = PendulumParams.from_model(self.model)
        self.sensors = Sensors(
            self.model,
            self.joints,
            self.cells,
            LoadCellNoise(scenario.noise_n, len(self.cells), scenario.seed),
            LowPass(cutoff_hz, rate_hz, len(self.cells)),
        )
        self.body_id = self.model.body(BODY[self.kind]).id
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

    def truth(self) -> dict[str, float]:
        f_heel, f_toe = self.sensors.raw_load(self.data)
        return {
            "theta": self.theta(),
            "ankle_torque": float(self.data.actuator_force[0]),
            "cop": cop_1d(float(f_heel), float(f_toe), self.params.l),
            "F_H": float(f_heel),
            "F_T": float(f_toe),
        }

    def model_summary(self) -> dict[str, float]:
        p = self.params
        return {"M_kg": p.M, "L_m": p.L, "I_kgm2": p.I, "l_m": p.l, "m_kg": p.m}

