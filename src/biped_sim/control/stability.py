"""Stationary posture and stability of the two-link model, eqs. (10)-(22).

The paper's matrix (16) is misprinted; `linearisation` is the corrected one (see
../shared/paper-notes.md), whose characteristic polynomial is exactly eqs. (19)-(22) for eq. (2).
The same derivation covers eq. (1) (no gravity term: C_g moves from the tau_f row to the
thetaddot row) and the paper's slope form M g P_CoP. External forces follow the paper's names:
`fx` horizontal (+x), `fy` vertical (+ up).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped_sim.control.settings import Gains, GravityTerm
from biped_sim.jit import njit
from biped_sim.sim.model import G, PendulumParams


def equilibrium_angle(p: PendulumParams, fx: float, fy: float) -> float:
    """Eq. (15): tan(theta_f) = -F_x / (M g - F_y). [rad]"""
    return math.atan2(-fx, p.M * G - fy)


def c_terms(p: PendulumParams, fx: float, fy: float) -> tuple[float, float]:
    """Eqs. (17)-(18): C_f = F_x L sin(theta_f) + F_y L cos(theta_f), C_g = M g L cos(theta_f)."""
    th = equilibrium_angle(p, fx, fy)
    return fx * p.L * math.sin(th) + fy * p.L * math.cos(th), p.M * G * p.L * math.cos(th)


def cop_gain_scale(p: PendulumParams, fy: float) -> float:
    """The slope form's effect: with the foot still, P_CoP (F_H + F_T) = -tau, so the term
    -M g P_CoP feeds tau back with gain M g / (W - F_y): tau = (eq. 1's torque) / (1 - that gain).
    The form is eq. (1) with every gain multiplied by this factor (quasi-static load sum)."""
    return 1.0 / (1.0 - p.M * G / (p.weight - fy))


def effective_gains(p: PendulumParams, gains: Gains, gravity: GravityTerm, fy: float) -> Gains:
    """Gains of the equivalent eq. (1) (`cop`) or the gains themselves (`model`, `none`)."""
    if gravity != "cop":
        return gains
    s = cop_gain_scale(p, fy)
    return Gains(kp=gains.kp * s, kd=gains.kd * s, kf=gains.kf * s, theta_d=gains.theta_d)


def linearisation(
    p: PendulumParams, gains: Gains, fx: float, fy: float, gravity: GravityTerm = "model"
) -> np.ndarray:
    """Corrected eq. (16): d/dt (theta, thetadot, tau_f) = A (theta, thetadot, tau_f) near theta_f."""
    cf, cg = c_terms(p, fx, fy)
    g = effective_gains(p, gains, gravity, fy)
    compensated = gravity == "model"
    return np.array(
        [
            [0.0, 1.0, 0.0],
            [-(cf + g.kp - (0.0 if compensated else cg)) / p.I, -g.kd / p.I, g.kf / p.I],
            [-(g.kp + (cg if compensated else 0.0)) / p.l, -g.kd / p.l, g.kf / p.l],
        ]
    )


def characteristic(
    p: PendulumParams, gains: Gains, fx: float, fy: float, gravity: GravityTerm = "model"
) -> tuple[float, float, float]:
    """Eqs. (19)-(22): (p2, p1, p0) of lambda^3 + p2 lambda^2 + p1 lambda + p0.

    For eq. (2): p2 = (K_d l - K_f I)/(I l), p1 = (K_p + C_f)/I, p0 = K_f (C_g - C_f)/(I l);
    eq. (1) has p1 = (K_p + C_f - C_g)/I, the rest alike.
    """
    cf, cg = c_terms(p, fx, fy)
    g = effective_gains(p, gains, gravity, fy)
    c0 = 0.0 if gravity == "model" else cg
    return (
        (g.kd * p.l - g.kf * p.I) / (p.I * p.l),
        (g.kp + cf - c0) / p.I,
        g.kf * (cg - cf) / (p.I * p.l),
    )


def routh_hurwitz(p2: float, p1: float, p0: float) -> bool:
    """The Routh-Hurwitz criterion for a monic cubic: p2, p1, p0 > 0 and p2 p1 > p0."""
    return p2 > 0 and p1 > 0 and p0 > 0 and p2 * p1 > p0


def cubic_roots(p2: float, p1: float, p0: float) -> list[complex]:
    """The roots of lambda^3 + p2 lambda^2 + p1 lambda + p0, the least stable first."""
    return sorted(np.roots([1.0, p2, p1, p0]).tolist(), key=lambda r: (-r.real, r.imag))


def kf_interval(
    at_zero: tuple[float, float, float], at_one: tuple[float, float, float]
) -> tuple[float, float]:
    """The open interval of `kf` that Routh-Hurwitz admits for a monic cubic whose p2 and p0 are
    affine in kf and whose p1 does not depend on it, from (p2, p1, p0) at kf = 0 and kf = 1
    (empty: lo >= hi; `lo` may be -inf and `hi` +inf).

    With p2 = u + v kf and p0 = e kf: p1 > 0, e kf > 0, u + v kf > 0 and u p1 + (v p1 - e) kf > 0,
    each a half-line in kf.
    """
    (u, p1, _), (u1, _, e) = at_zero, at_one
    if not p1 > 0:
        return 0.0, 0.0
    lo, hi = -math.inf, math.inf
    for alpha, beta in ((0.0, e), (u, u1 - u), (u * p1, (u1 - u) * p1 - e)):
        edge = -alpha / beta + 0.0 if beta else 0.0  # + 0.0: no signed zero
        if beta > 0:
            lo = max(lo, edge)
        elif beta < 0:
            hi = min(hi, edge)
        elif not alpha > 0:
            return 0.0, 0.0
    return (lo, hi) if lo < hi else (0.0, 0.0)


def kf_window(
    p: PendulumParams, kp: float, kd: float, fx: float, fy: float, gravity: GravityTerm = "model"
) -> tuple[float, float]:
    """The open interval of `kf` that Routh-Hurwitz admits for given `kp`, `kd` (empty: lo >= hi).

    p0 > 0 gives kf > 0 (when C_g > C_f); p2 > 0 gives kf < kd l / I; p2 p1 > p0 gives
    kf < kd l (kp + C_f - c0) / (I (kp + C_g - c0)), with c0 = 0 for eq. (2) and C_g otherwise.
    """
    if gravity == "cop" and not p.weight - fy > p.M * G:
        return 0.0, 0.0  # load sum <= M g: the slope form's gain factor is infinite or negative
    cf, cg = c_terms(p, fx, fy)
    if cg <= cf:
        return 0.0, 0.0
    at = [characteristic(p, Gains(kp=kp, kd=kd, kf=kf), fx, fy, gravity) for kf in (0.0, 1.0)]
    return kf_interval(at[0], at[1])


def external_force(p: PendulumParams, theta_f: float, load_sum: float) -> tuple[float, float]:
    """Eq. (15) read backwards: the constant force (F_x, F_y) [N] that holds the measured still
    posture theta_f [rad] with the measured load sum F_H + F_T = W - F_y [N]."""
    fy = p.weight - load_sum
    return -(p.M * G - fy) * math.tan(theta_f), fy


@njit
def kept_in_window(kf: float, lo: float, hi: float, margin: float) -> float:
    """`kf` clamped into the middle of the window (lo, hi): [margin/2, 1 - margin/2] of its
    width."""
    width = hi - lo
    return min(max(kf, lo + margin / 2 * width), hi - margin / 2 * width)


def tuned_gains(
    p: PendulumParams,
    gains: Gains,
    fx: float,
    fy: float,
    gravity: GravityTerm = "model",
    margin: float = 0.5,
) -> Gains:
    """Gains kept inside the Routh-Hurwitz conditions at the equilibrium of (fx, fy): kp raised
    so that p1's numerator kp + C_f - c0 is at least `margin` kp, then kf clamped into the
    middle of its window, [margin/2, 1 - margin/2] of its width. Unchanged when already there."""
    cf, cg = c_terms(p, fx, fy)
    c0 = 0.0 if gravity == "model" else cg
    kp = max(gains.kp, (c0 - cf) / (1.0 - margin))
    lo, hi = kf_window(p, kp, gains.kd, fx, fy, gravity)
    if hi <= lo:  # C_g <= C_f: no gain holds this equilibrium
        return gains
    return gains.model_copy(update={"kp": kp, "kf": kept_in_window(gains.kf, lo, hi, margin)})


@dataclass(frozen=True)
class StabilityReport:
    """The verdict of the stability analysis for one gain triple and external force."""

    p2: float
    p1: float
    p0: float
    roots: list[complex]
    stable: bool
    theta_f: float  # [rad]
    kf_window: tuple[float, float]  # [m/s] stable kf for these kp, kd

    def as_dict(self, p: PendulumParams) -> dict[str, object]:
        return {
            "p2": self.p2,
            "p1": self.p1,
            "p0": self.p0,
            "roots": [[r.real, r.imag] for r in self.roots],
            "stable": self.stable,
            "theta_f_deg": math.degrees(self.theta_f),
            "kf_window": list(self.kf_window),
            "model": {"M_kg": p.M, "L_m": p.L, "I_kgm2": p.I, "l_m": p.l, "m_kg": p.m},
        }


def analyse(
    p: PendulumParams,
    gains: Gains,
    fx: float = 0.0,
    fy: float = 0.0,
    gravity: GravityTerm = "model",
) -> StabilityReport:
    """Equilibrium, characteristic polynomial, its roots and the Routh-Hurwitz verdict."""
    p2, p1, p0 = characteristic(p, gains, fx, fy, gravity)
    return StabilityReport(
        p2,
        p1,
        p0,
        cubic_roots(p2, p1, p0),
        routh_hurwitz(p2, p1, p0),
        equilibrium_angle(p, fx, fy),
        kf_window(p, gains.kp, gains.kd, fx, fy, gravity),
    )
