"""The two-link model's plant (Fig. 2): its ankle encoder, the heel and toe cells, the fall
test (the foot tipped, or the body past the limit) and the ground truth."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from biped_sim.robots.pendulum import CELLS, MOTORS
from biped_sim.scenario import Scenario
from biped_sim.sim.model import PendulumParams
from biped_sim.sim.plant import FALLEN_RAD, Plant
from biped_sim.sim.sensing import cop_1d

TIPPED_RAD = 0.05  # [rad] the pendulum's foot has tipped over its heel or toe


class PendulumPlant(Plant):
    """The two-link model of Fig. 2."""

    kind = "pendulum"
    joints = MOTORS
    cells = CELLS
    truth_series = (
        ("theta", "[rad] (n,) the body's angle from upright, eq. (3)"),
        ("ankle_torque", "[N m] (n,) the torque the ankle motor applied"),
        ("cop", "[m] (n,) the true CoP from the heel, eq. (23)"),
        ("F_H", "[N] (n,) the heel's load cell, before noise"),
        ("F_T", "[N] (n,) the toe's load cell, before noise"),
        ("qpos", "(n, nq) MuJoCo's qpos"),
    )
    panels = (
        ("body angle [deg]", (("theta", None, math.degrees(1.0), "theta"),)),
        ("ankle torque [N m]", (("ankle_torque", None, 1.0, "tau"),)),
        ("CoP [mm]", (("cop", None, 1000.0, "P_CoP (eq. 23)"),)),
        ("load cells [N]", (("load", 0, 1.0, "F_H"), ("load", 1, 1.0, "F_T"))),
    )

    def __init__(self, scenario: Scenario, cutoff_hz: float, rate_hz: float) -> None:
        super().__init__(scenario, cutoff_hz, rate_hz)
        self.params = PendulumParams.from_model(self.model)
        self.foot_pitch_adr = int(self.model.joint("foot_pitch").qposadr[0])
        self.ankle_adr = int(self.model.joint("ankle").qposadr[0])
        self.slope = math.radians(scenario.slope_deg)

    @staticmethod
    def home(model: mujoco.MjModel, data: mujoco.MjData, slope_deg: float, cross: float) -> None:
        """The `home` keyframe with the foot flat on the slope."""
        mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
        data.qpos[model.joint("foot_pitch").qposadr[0]] = -math.radians(slope_deg)
        mujoco.mj_forward(model, data)

    def reset(self) -> None:
        self.home(self.model, self.data, self.scenario.slope_deg, 0.0)
        self.data.qpos[self.ankle_adr] = self.slope + math.radians(self.scenario.initial_theta_deg)
        mujoco.mj_forward(self.model, self.data)

    def theta(self) -> float:
        """[rad] body angle from the world vertical, + leaning toward +x."""
        return float(self.data.qpos[self.foot_pitch_adr] + self.data.qpos[self.ankle_adr])

    def fallen(self) -> bool:
        tipped = abs(self.data.qpos[self.foot_pitch_adr] + self.slope) > TIPPED_RAD
        return tipped or abs(self.theta()) > FALLEN_RAD

    def truth(self, n: int) -> dict[str, np.ndarray]:
        qpos, sensors = self.rows["qpos"][:n], self.rows["sensordata"][:n]
        f_heel, f_toe = sensors[:, self.sensors.cell_adr].T
        return {
            "theta": qpos[:, self.foot_pitch_adr] + qpos[:, self.ankle_adr],
            "ankle_torque": self.rows["actuator_force"][:n, 0],
            "cop": np.array(
                [cop_1d(h, t, self.params.l) for h, t in zip(f_heel, f_toe, strict=True)]
            ),
            "F_H": f_heel,
            "F_T": f_toe,
            "qpos": qpos,
        }

    def model_summary(self) -> dict[str, float]:
        p = self.params
        return {"M_kg": p.M, "L_m": p.L, "I_kgm2": p.I, "l_m": p.l, "m_kg": p.m}
