"""The two-link model's balance controller: eq. (1), (2) or (24) on its one ankle."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from biped_sim.control.laws import (
    COP_GRAVITY,
    GRAVITY,
    MODEL_GRAVITY,
    balance_torque,
    cop_error,
    force_error,
    gains_of,
    gravity_cop,
    gravity_pendulum,
)
from biped_sim.control.pendulum.settings import PendulumController
from biped_sim.control.settings import Gains
from biped_sim.control.stability import external_force, tuned_gains
from biped_sim.jit import njit
from biped_sim.sim.controller import Probe, Robot
from biped_sim.sim.model import PendulumParams
from biped_sim.sim.sensing import Observation, cop_1d, first_order


class PendulumBalance:
    """`step(obs) -> ctrl`: the ankle torque of eqs. (1), (2) or (24) from the encoder and F_H, F_T.

    Knows the robot's own model (M, L, I, l), never the floor or the external force; with
    `tuning` on it estimates the force from its own sensing and keeps its gains stable there.
    """

    def __init__(self, settings: PendulumController) -> None:
        self.settings = settings

    def reset(self, robot: Robot) -> None:
        """At rest, the integral empty; the parameters of `robot`'s own model (never the
        scene's payload)."""
        s = self.settings
        self.params = p = PendulumParams.from_model(robot.model)
        self.dt = 1.0 / s.rate_hz
        self.tau_f = 0.0  # eq. (9): the integral term, kf times the integrand, accumulated
        self.gains: Gains = s.balance
        self.theta_f = math.nan  # [rad] the estimated equilibrium (tuning); NaN before one
        self.load_sum = math.nan  # [N]
        self.law = (s.feedback == "force", GRAVITY.index(s.gravity), s.p_d, p.M, p.L, p.l)

    probes = (
        Probe("tau_f", 0, float, "[N m] the integral term of eq. (9), accumulated"),
        Probe("kp", 0, float, "the gain kp in use (online tuning moves it)"),
        Probe("kf", 0, float, "the gain kf in use"),
    )
    """What `probe` returns, in order."""

    def probe(self) -> tuple[float, ...]:
        """The controller's internal state, for recording (`probes`)."""
        return (self.tau_f, self.gains.kp, self.gains.kf)

    def step(self, obs: Observation) -> np.ndarray:
        s, p = self.settings, self.params
        f_heel, f_toe = float(obs.load[0]), float(obs.load[1])
        theta, theta_dot = float(obs.q[0]), float(obs.qd[0])
        if s.tuning.enabled:
            cut = s.tuning.cutoff_hz
            self.theta_f = first_order(self.theta_f, theta, cut, self.dt)
            self.load_sum = first_order(self.load_sum, f_heel + f_toe, cut, self.dt)
            fx, fy = external_force(p, self.theta_f, self.load_sum)
            self.gains = tuned_gains(p, s.balance, fx, fy, s.gravity, s.tuning.margin)
        g = self.gains
        torque, self.tau_f = pendulum(
            theta, theta_dot, f_heel, f_toe, self.tau_f, gains_of(g), g.theta_d, self.law, self.dt
        )
        return np.array([torque])


@njit
def pendulum(
    theta: float,
    theta_dot: float,
    f_heel: float,
    f_toe: float,
    tau_f: float,
    gains: tuple[float, float, float],
    theta_d: float,
    law: Any,
    dt: float,
) -> tuple[float, float]:
    """The ankle torque [N m] of eq. (1), (2) or (24) (`law`: force feedback or the CoP's, the
    gravity term, P_d [m], M [kg], L, l [m]) and the integral term tau_f, accumulated."""
    force_feedback, gravity, p_d, mass, length, half_foot = law
    p_cop = cop_1d(f_heel, f_toe, half_foot)
    error = force_error(f_heel, f_toe) if force_feedback else cop_error(p_cop, p_d)
    tau_f += gains[2] * error * dt
    g = 0.0
    if gravity == MODEL_GRAVITY:
        g = gravity_pendulum(mass, length, theta)
    elif gravity == COP_GRAVITY:
        g = gravity_cop(mass, p_cop)
    return balance_torque(gains, theta_d - theta, theta_dot, 0.0, g) + tau_f, tau_f
