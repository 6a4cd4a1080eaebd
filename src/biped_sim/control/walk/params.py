"""The walk's parameters as its compiled laws (`phases`) take them: named structures, passed as
plain tuples (`plain`), which numba dispatches on several times faster, and named again inside
(`named`)."""

from __future__ import annotations

from typing import Any, NamedTuple, get_args

import numpy as np

from biped_sim.control.laws import GRAVITY, gains_of
from biped_sim.control.walk.settings import THETA_D, GravityTable, WalkController
from biped_sim.jit import njit
from biped_sim.sim.sensing import LowPass

Gains3 = tuple[float, float, float]  # (kp, kd, kf), `laws.gains_of`


class Sensed(NamedTuple):
    """What a law reads: the robot's pose from its encoders (`Kinematics.pose`, `.tree`), the
    motors' angles and rates, and the load cells."""

    pose: Any
    tree: Any
    q: np.ndarray
    qd: np.ndarray
    load: np.ndarray


GRAVITY_TABLES: tuple[GravityTable, ...] = get_args(GravityTable)
"""`Gravity.modes`'s order: double support, single support, the sagittal law."""
DOUBLE_G, SINGLE_G, SAGITTAL_G = range(len(GRAVITY_TABLES))


class Gravity(NamedTuple):
    """Each table's gravity term (`laws.GRAVITY`'s index, in `GRAVITY_TABLES`' order) and `cop`'s
    two low-pass filters of P_CoP (lateral, the two phases', and sagittal), each `LowPass`'s
    (on, step, steady, state)."""

    modes: tuple[int, ...]  # (3,)
    filters: tuple[Any, Any]


class SagittalLaw(NamedTuple):
    """The ankle pitches (`settings.Sagittal`): eq. (24) on the sagittal CoP, or held square."""

    cop: bool
    gains: Gains3
    theta_d: float  # [rad]
    p_d_m: float  # [m]


class DoubleLaw(NamedTuple):
    """Double support (`settings.DoubleSupport`; `theta_d` its index in `settings.THETA_D`)."""

    gains: Gains3
    duration_s: float
    pitch_kp: float
    pitch_kd: float
    theta_d: int


class SingleLaw(NamedTuple):
    """Single support (`settings.SingleSupport`; `force`: eq. (2)'s integrand, not eq. (24)'s)."""

    gains: Gains3
    force: bool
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


def laws_of(s: WalkController) -> WalkLaws:
    """A walk controller file's settings as the compiled laws take them, each filter of `cop`'s
    P_CoP fresh."""
    ds, ss, sg, hips, sw = s.double_support, s.single_support, s.sagittal, s.hips, s.swing_ankle
    filters = [LowPass(s.gravity_cop_cutoff_hz, s.rate_hz, 1) for _ in range(2)]
    lowpassed = tuple((f.on, f.step, f.steady, f.state) for f in filters)
    modes = tuple(GRAVITY.index(s.gravity_of(t)) for t in GRAVITY_TABLES)
    return WalkLaws(
        double=DoubleLaw(
            gains_of(ds.balance),
            ds.duration_s,
            ds.pitch_kp,
            ds.pitch_kd,
            THETA_D.index(ds.theta_d),
        ),
        single=SingleLaw(
            gains_of(ss.balance),
            ss.feedback == "force",
            ss.p_d_m,
            ss.slant_m,
            ss.slant_start_s,
            ss.pitch_kp,
            ss.pitch_kd,
        ),
        hips=HipsLaw(
            hips.swing_rad,
            hips.swing_s,
            hips.swing_kp,
            hips.swing_kd,
            hips.sway_kp,
            hips.sway_kd,
            hips.lift_rad,
            hips.lift_s,
            hips.sway_feedforward,
            hips.swing_grip_n,
        ),
        swing_ankle=SwingAnkleLaw(sw.kp, sw.kd, sw.soften_after_s, sw.soften),
        sagittal=SagittalLaw(sg.mode == "cop", gains_of(sg.balance), sg.balance.theta_d, sg.p_d_m),
        gravity=Gravity(modes, (lowpassed[0], lowpassed[1])),
        dt=1.0 / s.rate_hz,
    )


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
