"""Reference trajectories: fifth-order polynomials, continuous to the second derivative, and the
single-support lift bump."""

from __future__ import annotations

import math

from biped_sim.jit import njit, power


@njit
def quintic(s: float) -> tuple[float, float]:
    """The rest-to-rest quintic blend 0 -> 1 on s in [0, 1], and its derivative d/ds."""
    s = min(max(s, 0.0), 1.0)
    return power(s, 3.0) * (10.0 - 15.0 * s + 6.0 * s * s), 30.0 * s * s * power(1.0 - s, 2.0)


@njit
def quintic_from(p0: float, v0: float, p1: float, duration: float, t: float) -> tuple[float, float]:
    """The quintic from (p0, v0, zero acceleration) to (p1, at rest) over `duration`: value and
    rate at time t (held at the ends)."""
    t = min(max(t, 0.0), duration)
    d, T = p1 - p0, duration
    c3 = (10.0 * d - 6.0 * v0 * T) / power(T, 3.0)
    c4 = (-15.0 * d + 8.0 * v0 * T) / power(T, 4.0)
    c5 = (6.0 * d - 3.0 * v0 * T) / power(T, 5.0)
    return (
        p0 + v0 * t + c3 * power(t, 3.0) + c4 * power(t, 4.0) + c5 * power(t, 5.0),
        v0 + 3.0 * c3 * power(t, 2.0) + 4.0 * c4 * power(t, 3.0) + 5.0 * c5 * power(t, 4.0),
    )


@njit
def blend(p0: float, p1: float, duration: float, t: float) -> tuple[float, float]:
    """The rest-to-rest quintic from p0 to p1 over `duration`: value and rate at time t."""
    s, ds = quintic(t / duration)
    return p0 + (p1 - p0) * s, (p1 - p0) * ds / duration


@njit
def lift_bump(lift_rad: float, lift_s: float, t: float) -> float:
    """The sin^2 bump 0 -> lift_rad -> 0 over `lift_s` [s], at time t (0 after it). [rad]"""
    return lift_rad * power(math.sin(math.pi * min(t / lift_s, 1.0)), 2.0)
