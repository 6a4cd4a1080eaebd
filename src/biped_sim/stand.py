"""The full biped standing in double support.

Sagittal: eq. (24) on the two ankle pitches together, with the whole-robot CoP along the soles'
x axis, so the posture adapts to an unknown slope or push until the CoP sits at `p_d`.
Lateral and hips: a joint-space PD holding the home posture (a simpler law than the sway
coordinate of eqs. 25-26, which the gait uses).
"""

from __future__ import annotations

import mujoco
import numpy as np

from biped_sim.kinematics import MOTORS, Kinematics, SoleFrame
from biped_sim.laws import balance_torque, cop_error, gravity_cop, gravity_model
from biped_sim.sensing import Observation, cop
from biped_sim.settings import StandController

PITCH = [MOTORS.index("left_ankle_pitch"), MOTORS.index("right_ankle_pitch")]
FEET = ("left", "right")  # the mass above the ankles is the robot without its feet
HELD = [MOTORS.index(m) for m in ("left_ankle_roll", "right_ankle_roll", "hip_swing", "hip_sway")]


class StandBalance:
    """`step(obs) -> ctrl` for the six motors, from the encoders and the eight load cells."""

    def __init__(self, settings: StandController, robot: mujoco.MjModel) -> None:
        self.settings = settings
        self.kin = Kinematics(robot)
        self.dt = 1.0 / settings.rate_hz
        self.integral = 0.0  # of P_CoP - P_d, eq. (24)
        self.cop = np.zeros(2)  # [m] last measured CoP in the soles' frame

    def probe(self) -> dict[str, object]:
        """The controller's internal state, for recording."""
        return {"cop": self.cop.copy(), "p_d": self.settings.p_d, "integral": self.integral}

    def step(self, obs: Observation) -> np.ndarray:
        s, kin = self.settings, self.kin
        kin.update(obs.q)
        left, right = kin.sole("left"), kin.sole("right")
        soles = SoleFrame((left.origin + right.origin) / 2.0, left.rot)
        self.cop = cop(obs.load, soles.point(kin.cells())[:, :2])
        # The body's lean toward +x relative to the soles: ankle pitch > 0 tilts the leg back.
        theta = -float(obs.q[PITCH].mean())
        theta_dot = -float(obs.qd[PITCH].mean())
        upper_mass = kin.mass_without(*FEET)
        self.integral += cop_error(float(self.cop[0]), s.p_d) * self.dt
        if s.gravity == "model":
            ankle = soles.point((kin.ankle("left") + kin.ankle("right")) / 2.0)
            gravity = gravity_model(
                upper_mass, float(soles.point(kin.com(without=FEET))[0] - ankle[0])
            )
        elif s.gravity == "cop":
            gravity = gravity_cop(upper_mass, float(self.cop[0]))
        else:
            gravity = 0.0
        tau = balance_torque(
            s.sagittal, s.sagittal.theta_d - theta, theta_dot, self.integral, gravity
        )
        ctrl = np.empty(len(MOTORS))
        ctrl[PITCH] = -tau / 2.0  # the joint torque acts on the foot; the body gets -tau_joint
        ctrl[HELD] = -s.hold_kp * obs.q[HELD] - s.hold_kd * obs.qd[HELD]
        return ctrl
