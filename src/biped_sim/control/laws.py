"""The paper's balance laws as pure functions: eqs. (1), (2) and (24) and their gravity terms.

All three share one form,

    tau = -K_d thetadot + K_p (theta_d - theta) + K_f int(e) dt - G,

with the integrand `e` either F_H - F_T (eqs. 1, 2) or P_CoP - P_d (eq. 24), and the gravity term
`G` either the model's M g L sin(theta) (eq. 2), the paper's slope form M g P_CoP, or zero (eq. 1).
Axes are the model's own: theta about +y, positive leaning toward +x (the toe), tau on the body
about the same axis. Then eq. (8) reads F_H - F_T = tau / l, so eq. (2)'s K_f is positive in its
stable window, while eq. (23)'s CoP has the opposite sign to F_H - F_T and eq. (24)'s K_f, which
absorbs the weight and that sign, is negative: K_f(24) = -K_f(2) W / l.

Compiled (`biped_sim.jit`), for the controllers' compiled laws.
"""

from __future__ import annotations

import math

from biped_sim.control.settings import Gains
from biped_sim.jit import njit
from biped_sim.sim.model import G

GRAVITY = ("model", "cop", "none")
"""The settings' gravity terms, by their index here (as the compiled controllers take them)."""
MODEL_GRAVITY, COP_GRAVITY = GRAVITY.index("model"), GRAVITY.index("cop")


def gains_of(g: Gains) -> tuple[float, float, float]:
    """(kp, kd, kf) of eq. (1), (2) or (24), as `balance_torque` takes them."""
    return (g.kp, g.kd, g.kf)


@njit
def balance_torque(
    gains: tuple[float, float, float],
    theta_error: float,
    theta_dot: float,
    integral: float,
    gravity: float,
) -> float:
    """Eqs. (1), (2), (24): the ankle torque [N m] of gains (kp, kd, kf), with theta_error =
    theta_d - theta [rad] and theta_dot the velocity (or its error from a reference's) [rad/s]."""
    kp, kd, kf = gains
    return -kd * theta_dot + kp * theta_error + kf * integral - gravity


@njit
def force_error(f_heel: float, f_toe: float) -> float:
    """The integrand of eqs. (1) and (2): F_H - F_T. [N]"""
    return f_heel - f_toe


@njit
def cop_error(p_cop: float, p_d: float) -> float:
    """The integrand of eq. (24): P_CoP - P_d. [m]"""
    return p_cop - p_d


@njit
def gravity_model(mass: float, com_offset: float) -> float:
    """Eq. (2)'s term M g L sin(theta), with `com_offset` = L sin(theta), the CoM's horizontal
    offset from the ankle toward +x computed from the encoders and the model. [N m]"""
    return mass * G * com_offset


@njit
def gravity_cop(mass: float, p_cop: float) -> float:
    """The paper's slope form M g P_CoP from the measured CoP (eq. 23's sign). [N m]

    In a still posture P_CoP W = -tau = M g L sin(theta), so this term is the measured ankle torque
    fed back, scaled by M g / W (M is the mass above the ankle, W the whole weight).
    """
    return mass * G * p_cop


@njit
def gravity_pendulum(mass: float, length: float, theta: float) -> float:
    """Eq. (2)'s M g L sin(theta) for the two-link model. [N m]"""
    return gravity_model(mass, length * math.sin(theta))
