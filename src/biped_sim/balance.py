"""The two-link model's balance controller: eq. (1), (2) or (24) on its one ankle."""

from __future__ import annotations

import numpy as np

from biped_sim.laws import balance_torque, cop_error, force_error, gravity_cop, gravity_pendulum
from biped_sim.model import PendulumParams
from biped_sim.sensing import Observation, cop_1d
from biped_sim.settings import PendulumController


class PendulumBalance:
    """`step(obs) -> ctrl`: the ankle torque of eqs. (1), (2) or (24) from the encoder and F_H, F_T.

    Knows the robot's own model (M, L, l), never the floor or the external force.
    """

    def __init__(self, settings: PendulumController, params: PendulumParams) -> None:
        self.settings, self.params = settings, params
        self.dt = 1.0 / settings.rate_hz
        self.integral = 0.0  # tau_f of eq. (9), or the integral of eq. (24)

    probes = (("integral", 0, float),)
    """What `probe` returns, in order: name, width (0: a scalar) and type of each series."""

    def probe(self) -> tuple[float, ...]:
        """The controller's internal state, for recording (`probes`)."""
        return (self.integral,)

    def step(self, obs: Observation) -> np.ndarray:
        s, p = self.settings, self.params
        f_heel, f_toe = float(obs.load[0]), float(obs.load[1])
        theta, theta_dot = float(obs.q[0]), float(obs.qd[0])
        p_cop = cop_1d(f_heel, f_toe, p.l)
        if s.feedback == "force":
            self.integral += force_error(f_heel, f_toe) * self.dt
        else:
            self.integral += cop_error(p_cop, s.p_d) * self.dt
        if s.gravity == "model":
            gravity = gravity_pendulum(p.M, p.L, theta)
        elif s.gravity == "cop":
            gravity = gravity_cop(p.M, p_cop)
        else:
            gravity = 0.0
        return np.array(
            [
                balance_torque(
                    s.balance, s.balance.theta_d - theta, theta_dot, self.integral, gravity
                )
            ]
        )
