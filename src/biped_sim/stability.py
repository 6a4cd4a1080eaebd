"""Stationary posture and stability of the two-link model under eq. (2), eqs. (10)-(22).

The paper's matrix (16) is misprinted; `linearisation` is the corrected one (see
../shared/paper-notes.md), whose characteristic polynomial is exactly eqs. (19)-(22).
External forces follow the paper's names: `fx` horizontal (+x), `fy` vertical (+ up).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped_sim.model import G, PendulumParams
from biped_sim.settings import Gains


def equilibrium_angle(p: PendulumParams, fx: float, fy: float) -> float:
    """Eq. (15): tan(theta_f) = -F_x / (M g - F_y). [rad]"""
    return math.atan2(-fx, p.M * G - fy)


def c_terms(p: PendulumParams, fx: float, fy: float) -> tuple[float, float]:
    """Eqs. (17)-(18): C_f = F_x L sin(theta_f) + F_y L cos(theta_f), C_g = M g L cos(theta_f)."""
    th = equilibrium_angle(p, fx, fy)
    return fx * p.L * math.sin(th) + fy * p.L * math.cos(th), p.M * G * p.L * math.cos(th)


def linearisation(p: PendulumParams, gains: Gains, fx: float, fy: float) -> np.ndarray:
    """Corrected eq. (16): d/dt (theta, thetadot, tau_f) = A (theta, thetadot, tau_f) near theta_f."""
    cf, cg = c_terms(p, fx, fy)
    kp, kd, kf = gains.kp, gains.kd, gains.kf
    return np.array(
        [
            [0.0, 1.0, 0.0],
            [-(cf + kp) / p.I, -kd / p.I, kf / p.I],
            [-(cg + kp) / p.l, -kd / p.l, kf / p.l],
        ]
    )


def characteristic(p: PendulumParams, gains: Gains, fx: float, fy: float) -> tuple[float, float, float]:
    """Eqs. (19)-(22): (p2, p1, p0) of lambda^3 + p2 lambda^2 + p1 lambda + p0."""
    cf, cg = c_terms(p, fx, fy)
    kp, kd, kf = gains.kp, gains.kd, gains.kf
    return (kd * p.l - kf * p.I) / (p.I * p.l), (kp + cf) / p.I, kf * (cg - cf) / (p.I * p.l)


def routh_hurwitz(p2: float, p1: float, p0: float) -> bool:
    """The Routh-Hurwitz criterion for a monic cubic: p2, p1, p0 > 0 and p2 p1 > p0."""
    return p2 > 0 and p1 > 0 and p0 > 0 and p2 * p1 > p0


def kf_window(p: PendulumParams, kp: float, kd: float, fx: float, fy: float) -> tuple[float, float]:
    """The open interval of `kf` that Routh-Hurwitz admits for given `kp`, `kd` (empty: lo >= hi).

    From eqs. (20)-(22): p0 > 0 gives kf > 0 (when C_g > C_f); p2 > 0 gives kf < kd l / I;
    p2 p1 > p0 gives kf < kd l (kp + C_f) / (I (kp + C_g)).
    """
    cf, cg = c_terms(p, fx, fy)
    if kp + cf <= 0 or cg <= cf:
        return 0.0, 0.0
    hi = min(kd * p.l / p.I, kd * p.l * (kp + cf) / (p.I * (kp + cg)))
    return 0.0, hi


@dataclass(frozen=True)
class StabilityReport:
    """The verdict of the stability analysis for one gain triple and external force."""

    p2: float
    p1: float
    p0: float
    roots: list[complex]
    stable: bool
    theta_f: float  # [rad]

    def as_dict(self, p: PendulumParams) -> dict[str, object]:
        return {
            "p2": self.p2,
            "p1": self.p1,
            "p0": self.p0,
            "roots": [{"re": r.real, "im": r.imag} for r in self.roots],
            "stable": self.stable,
            "theta_f_deg": math.degrees(self.theta_f),
            "model": {"M_kg": p.M, "L_m": p.L, "I_kgm2": p.I, "l_m": p.l, "m_kg": p.m},
        }


def analyse(p: PendulumParams, gains: Gains, fx: float = 0.0, fy: float = 0.0) -> StabilityReport:
    """Equilibrium, characteristic polynomial, its roots and the Routh-Hurwitz verdict."""
    p2, p1, p0 = characteristic(p, gains, fx, fy)
    roots = sorted(np.roots([1.0, p2, p1, p0]).tolist(), key=lambda r: (-r.real, r.imag))
    return StabilityReport(p2, p1, p0, roots, routh_hurwitz(p2, p1, p0), equilibrium_angle(p, fx, fy))
