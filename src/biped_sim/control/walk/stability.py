"""Stability of the walking controller's lateral laws, eq. (24) in each phase, from the robot's own
model linearised at the phase's operating point (the two-link analysis of eqs. (16)-(22) for the
biped).

Each phase is one degree of freedom q with the support sole(s) still and flat on a level floor.
Double support: the sway coordinate phi of the frontal five-link chain (the mean ankle roll, eq.
25), driven by tau_phi through eq. (26) alone, so along it

    I q" = tau_q + Q_g(q) - c q',    Q_g = -dV/dq,

with I = J^T M J (J the generalised velocity of unit q', the floating base included, MuJoCo's
mass matrix with the joints' armature), c = J^T D J (the joints' damping) and V the potential with
gravity normal to the sole. Single support: the support ankle roll, the hips rigid at their PD
targets (the linear model's assumption; they are PD loops of their own, kp 80 and 40 N m/rad, the
hip sway's on the torso's roll relative to the support sole): the legs lean in parallel, the
torso keeps its roll, the swing sole stays parallel. The hips' torques work along that motion, so
the loop's equation is the ankle joint's own, the support foot the root: I is the angular
momentum about the ankle's axis of everything above it per unit q' (plus the ankle's armature), c
the ankle's damping, Q_g the gravity moment there (what the controller's M g L sin(theta) is).

The lateral CoP of the loaded cells, in the sole's frame, follows from the moment of the ground
reaction about the sole's origin, P W = W y_c + dH_x/dt; at rest

    P = P0 + a dq + b q",   a = dy_c/dq,   b = (H_c,x - z_c M v_c,y) / W,

with v_c and H_c the CoM's velocity and the angular momentum about the CoM per unit q' (MuJoCo's
subtree momenta) and z_c the CoM's height over the sole (a point mass: b = -z_c a / g).
Eq. (24), tau_q = -kd q' + kp (q_d - q) + kf z - G with z = int(P - P_d) dt, closes the loop. The
walk's kp acts on the CoM's error over the controller's own rate of it, k (q_d - q) to first order:
k = 1 in double support (its rate is along J), in single support k = a over the controller's rate,
which turns the ankle alone, the hips fixed. With state (dq, q', z):

    I' q"' + (kd + c - b kf) q" + K q' - a kf dq = 0,

I' = I and K = k kp for the model's gravity term (G = Q_g from the encoders: it cancels exactly),
K = k kp - K_g for none (eq. 1; K_g = dQ_g/dq), and for the paper's M g P_CoP the term feeds the
CoP back, an algebraic loop through b: I' = I + M g b, K = k kp + M g a - K_g. So
p2 = (kd + c - b kf)/I', p1 = K/I', p0 = -a kf/I': a > 0 makes kf < 0 necessary, and p2 > 0 and
p2 p1 > p0 bound it below.

Each phase takes its own gravity term (`WalkController.gravity_of`). Eq. (2) in single support
(`single_support.feedback = "force"`) integrates F_H - F_T = -W P / l instead (the sole carrying
W, l half the distance between its two rows of cells, from the model's sites): the same loop with
kf(24) = -kf(2) W / l, at rest with P at the sole's centre.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import mujoco

from biped_sim.control.settings import Feedback, Gains, GravityTerm
from biped_sim.control.stability import cubic_roots, kf_interval, routh_hurwitz
from biped_sim.control.walk.operating_point import (
    OperatingPoint,
    WalkPhase,
    equilibrium,
    motion,
    nominal_target,
    operating_point,
    with_payload,
)
from biped_sim.control.walk.settings import GravityTable, WalkController
from biped_sim.robots.biped import LEFT

TABLES: dict[WalkPhase, GravityTable] = {"double": "double_support", "single": "single_support"}


def characteristic(
    point: OperatingPoint, gains: Gains, gravity: GravityTerm = "model", feedback: Feedback = "cop"
) -> tuple[float, float, float]:
    """(p2, p1, p0) of lambda^3 + p2 lambda^2 + p1 lambda + p0, the loop of eq. (24) at `point`,
    or of eq. (2) (`feedback` "force": its kf as eq. (24)'s, -kf W / l)."""
    inertia, stiffness = point.effective(gravity)
    kf = gains.kf if feedback == "cop" else -gains.kf * point.weight / point.lever_arm
    return (
        (gains.kd + point.damping - point.cop_accel * kf) / inertia,
        (point.kp_scale * gains.kp + stiffness) / inertia,
        -point.cop_rate * kf / inertia,
    )


def kf_window(
    point: OperatingPoint,
    kp: float,
    kd: float,
    gravity: GravityTerm = "model",
    feedback: Feedback = "cop",
) -> tuple[float, float]:
    """The open interval of kf that Routh-Hurwitz admits at `point` for kp, kd: [N/s] on
    P_CoP - P_d (eq. 24), [m/s] on F_H - F_T (eq. 2, `feedback` "force")."""
    at = [characteristic(point, Gains(kp=kp, kd=kd, kf=kf), gravity, feedback) for kf in (0.0, 1.0)]
    return kf_interval(at[0], at[1])


@dataclass(frozen=True)
class WalkStabilityReport:
    """The verdict for one phase's gains at its operating point."""

    point: OperatingPoint
    gains: Gains
    gravity: GravityTerm
    feedback: Feedback  # "force": eq. (2), its kf and window in m/s
    p_d: float  # [m] the constant P_d the operating point holds, in the sole's frame
    p2: float
    p1: float
    p0: float
    roots: list[complex]
    stable: bool
    kf_window: tuple[float, float]  # stable kf for these kp, kd, in kf's units

    def as_dict(self) -> dict[str, object]:
        point = asdict(self.point)
        return {
            "phase": self.point.phase,
            "gravity": self.gravity,
            "feedback": self.feedback,
            "gains": self.gains.model_dump(),
            "p_d_m": self.p_d,
            "p2": self.p2,
            "p1": self.p1,
            "p0": self.p0,
            "roots": [[r.real, r.imag] for r in self.roots],
            "stable": self.stable,
            "kf_window": list(self.kf_window),
            "operating_point": point | {"q_deg": math.degrees(self.point.q)},
        }


def phase_gains(s: WalkController, phase: WalkPhase) -> Gains:
    """The phase's eq. (24) (or eq. 2) gains in the controller file."""
    return (s.double_support if phase == "double" else s.single_support).balance


def phase_law(s: WalkController, phase: WalkPhase) -> tuple[GravityTerm, Feedback]:
    """The phase's gravity term and integrand (eq. 2's "force" in single support only)."""
    return s.gravity_of(TABLES[phase]), s.single_support.feedback if phase == "single" else "cop"


def analyse(
    model: mujoco.MjModel,
    s: WalkController,
    phase: WalkPhase,
    side: int = LEFT,
    payload_kg: float = 0.0,
    gains: Gains | None = None,
    swing_rad: float | None = None,
) -> WalkStabilityReport:
    """The phase's operating point (at its nominal P_d, `payload_kg` on the torso, `swing_rad` as
    `motion` takes it), polynomial, roots, verdict and kf window for `gains` (None: the file's)
    and the phase's gravity term and integrand in `s`."""
    robot = with_payload(model, payload_kg) if payload_kg else model
    m = motion(robot, s, phase, side, swing_rad)
    p_d = nominal_target(robot, s, phase, side)
    point = operating_point(robot, m, equilibrium(robot, m, p_d))
    gains = gains or phase_gains(s, phase)
    gravity, feedback = phase_law(s, phase)
    p2, p1, p0 = characteristic(point, gains, gravity, feedback)
    return WalkStabilityReport(
        point,
        gains,
        gravity,
        feedback,
        p_d,
        p2,
        p1,
        p0,
        cubic_roots(p2, p1, p0),
        bool(routh_hurwitz(p2, p1, p0)),
        kf_window(point, gains.kp, gains.kd, gravity, feedback),
    )
