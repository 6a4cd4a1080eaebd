"""The full biped standing in double support.

Sagittal: eq. (24) on the two ankle pitches together, with the whole-robot CoP along the soles'
x axis, so the posture adapts to an unknown slope or push until the CoP sits at `p_d`.
Lateral and hips: a joint-space PD holding the home posture (a simpler law than the sway
coordinate of eqs. 25-26, which the gait uses). The law is one compiled function, as the gait's.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from biped_sim.control.kinematics import (
    Kinematics,
    SoleFrame,
    ankle,
    cells,
    com,
    mass_without,
    point_in,
    sole_frame,
)
from biped_sim.control.laws import (
    COP_GRAVITY,
    GRAVITY,
    MODEL_GRAVITY,
    balance_torque,
    cop_error,
    gains_of,
    gravity_cop,
    gravity_model,
)
from biped_sim.control.stand.settings import StandController
from biped_sim.jit import njit
from biped_sim.robots.biped import MOTORS
from biped_sim.sim.controller import Probe, Robot
from biped_sim.sim.sensing import Observation, cop

PITCH = (MOTORS.index("left_ankle_pitch"), MOTORS.index("right_ankle_pitch"))
HELD = tuple(
    MOTORS.index(m) for m in ("left_ankle_roll", "right_ankle_roll", "hip_swing", "hip_sway")
)


class StandBalance:
    """`step(obs) -> ctrl` for the six motors, from the encoders and the eight load cells."""

    def __init__(self, settings: StandController) -> None:
        self.settings = settings

    def reset(self, robot: Robot) -> None:
        """At rest, the integral empty, for `robot`."""
        s = self.settings
        self.kin = Kinematics(robot.model)
        self.dt = 1.0 / s.rate_hz
        self.integral = 0.0  # of P_CoP - P_d, eq. (24)
        self.cop: tuple[float, ...] = (0.0, 0.0)  # [m] last measured CoP in the soles' frame
        self.law = (
            GRAVITY.index(s.gravity),
            gains_of(s.sagittal),
            s.sagittal.theta_d,
            s.p_d,
            s.hold_kp,
            s.hold_kd,
        )  # as `stand` takes it

    probes = (
        Probe("cop", 2, float, "[m] the CoP the controller computed from its cells, x and y"),
        Probe("p_d_x", 0, float, "[m] the sagittal CoP reference (the soles' x)"),
        Probe("integral", 0, float, "[m s] the integral of eq. (24) on the ankle pitches"),
    )
    """What `probe` returns, in order."""

    def probe(self) -> tuple[float, ...]:
        """The controller's internal state, for recording (`probes`)."""
        return (*self.cop, self.settings.p_d, self.integral)

    def step(self, obs: Observation) -> np.ndarray:
        kin = self.kin
        kin.update(obs.q)
        ctrl, self.cop, self.integral = stand(
            kin.pose, kin.tree, obs.q, obs.qd, obs.load, self.integral, self.law, self.dt
        )
        return ctrl


@njit
def stand(
    pose: Any,
    tree: Any,
    q: np.ndarray,
    qd: np.ndarray,
    load: np.ndarray,
    integral: float,
    law: Any,
    dt: float,
) -> Any:
    """Eq. (24) on the two ankle pitches, the CoP along the soles' x, and the PD holding the other
    motors, from the motors' encoders `q`, `qd` and the load cells. Returns the torques, the CoP
    (x, y) [m] in the soles' frame and the integral."""
    gravity, gains, theta_d, p_d, hold_kp, hold_kd = law
    left, right = sole_frame(pose, tree, 0), sole_frame(pose, tree, 1)
    (lx, ly, lz), (rx, ry, rz) = left.origin, right.origin
    # between the soles, the left one's axes
    soles = SoleFrame(((lx + rx) / 2.0, (ly + ry) / 2.0, (lz + rz) / 2.0), left.axes)
    total = 0.0
    for f in load:
        total += f
    cop_x = cop_y = 0.0
    if total > 0.0:
        cop_x, cop_y, _ = point_in(soles, cop(load, cells(pose, tree)))
    # The body's lean toward +x relative to the soles: ankle pitch > 0 tilts the leg back.
    theta = -((q[PITCH[0]] + q[PITCH[1]]) / 2.0)
    theta_dot = -((qd[PITCH[0]] + qd[PITCH[1]]) / 2.0)
    feet = np.array([0, 1])  # the mass above the ankles is the robot without its feet
    upper_mass = mass_without(tree, feet)
    integral += cop_error(cop_x, p_d) * dt
    g = 0.0
    if gravity == MODEL_GRAVITY:
        ankle_x = (
            point_in(soles, ankle(pose, tree, 0))[0] + point_in(soles, ankle(pose, tree, 1))[0]
        ) / 2
        g = gravity_model(upper_mass, point_in(soles, com(pose, tree, feet))[0] - ankle_x)
    elif gravity == COP_GRAVITY:
        g = gravity_cop(upper_mass, cop_x)
    tau = balance_torque(gains, theta_d - theta, theta_dot, integral, g)
    ctrl = np.empty(len(MOTORS))
    for m in PITCH:
        ctrl[m] = -tau / 2.0  # the joint torque acts on the foot; the body gets -tau_joint
    for m in HELD:
        ctrl[m] = -hold_kp * q[m] - hold_kd * qd[m]
    return ctrl, (cop_x, cop_y), integral
