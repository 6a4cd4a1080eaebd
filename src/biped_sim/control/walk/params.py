"""The walk's parameters as its compiled laws (`phases`) take them: named structures, passed as
plain tuples (`plain`), which numba dispatches on several times faster, and named again inside
(`named`)."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from biped_sim.jit import njit

Gains3 = tuple[float, float, float]  # (kp, kd, kf), `laws.gains_of`


class Sensed(NamedTuple):
    """What a law reads: the robot's pose from its encoders (`Kinematics.pose`, `.tree`), the
    motors' angles and rates, and the load cells."""

    pose: Any
    tree: Any
    q: np.ndarray
    qd: np.ndarray
    load: np.ndarray


class Gravity(NamedTuple):
    """The gravity term (`laws.GRAVITY`'s index) and `cop`'s two low-pass filters of P_CoP
    (lateral, sagittal), each `LowPass`'s (on, step, steady, state)."""

    mode: int
    filters: tuple[Any, Any]


class SagittalLaw(NamedTuple):
    """The ankle pitches (`settings.Sagittal`): eq. (24) on the sagittal CoP, or held square."""

    cop: bool
    gains: Gains3
    theta_d: float  # [rad]
    p_d_m: float  # [m]


class DoubleLaw(NamedTuple):
    """Double support (`settings.DoubleSupport`)."""

    gains: Gains3
    duration_s: float
    pitch_kp: float
    pitch_kd: float


class SingleLaw(NamedTuple):
    """Single support (`settings.SingleSupport`)."""

    gains: Gains3
    p_d_m: float
    slant_m: float
    slant_start_s: float
    pitch_kp: float
    pitch_kd: float


class HipsLaw(NamedTuple):
    """Single support's hip motors (`settings.Hips`)."""

    swing_rad: float
    swing_s: float
    swing_kp: float
    swing_kd: float
    sway_kp: float
    sway_kd: float
    lift_rad: float
    lift_s: float
    sway_feedforward: bool
    swing_grip_n: float


class SwingAnkleLaw(NamedTuple):
    """The swing sole held parallel (`settings.SwingAnkle`)."""

    kp: float
    kd: float
    soften_after_s: float
    soften: float


class WalkLaws(NamedTuple):
    """The walk's settings as the compiled laws take them; `dt` [s] the control period."""

    double: DoubleLaw
    single: SingleLaw
    hips: HipsLaw
    swing_ankle: SwingAnkleLaw
    sagittal: SagittalLaw
    gravity: Gravity
    dt: float


def plain(laws: WalkLaws) -> tuple[Any, ...]:
    """`laws` as plain tuples, which numba dispatches on several times faster than named ones;
    the compiled laws name them again (`named`)."""
    return tuple(tuple(part) if isinstance(part, tuple) else part for part in laws)


@njit
def named(laws: Any) -> WalkLaws:
    """`plain`'s tuples named again, inside compiled code (where it costs nothing)."""
    double, single, hips, swing_ankle, sagittal, gravity, dt = laws
    return WalkLaws(
        DoubleLaw(*double),
        SingleLaw(*single),
        HipsLaw(*hips),
        SwingAnkleLaw(*swing_ankle),
        SagittalLaw(*sagittal),
        Gravity(*gravity),
        dt,
    )


class Record(NamedTuple):
    """What a law reports, for the controller's probes: the sagittal CoP (NaN with the soles
    held square) and the lateral CoP [m], P_d [m] and its sole, the balance torque and its
    gravity term [N m]."""

    cop_x: float
    p_cop: float
    p_d: float
    side: int
    tau_phi: float
    g: float
