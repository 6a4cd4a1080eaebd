"""The walking controller's file (`type = "walk"`): a table per phase and per part of the gait."""

from __future__ import annotations

from typing import Literal, get_args

from pydantic import Field

from biped_sim.control.settings import Feedback, Filter, Gains, GainTuning, GravityTerm
from biped_sim.settings_files import _Settings

GravityTable = Literal["double_support", "single_support", "sagittal"]
"""The tables that take a gravity term of their own (`WalkController.gravity_of`)."""


class Sagittal(_Settings):
    """The ankle pitches of the support foot (feet, in double support).

    `square` holds each sole square to the torso (hip pitch + ankle pitch = 0, the phases'
    `pitch_kp`, `pitch_kd`): the robot tilts with the floor. `cop` is eq. (24) on the sagittal CoP
    (x in the sole frame) with the selected gravity term, in both phases: the posture finds the
    slope. Its integral is carried over phase changes, or with `reset_integral` reset at each,
    as the lateral one is.
    """

    mode: Literal["square", "cop"]  # the soles held square to the torso, or eq. (24) on P_x
    balance: (
        Gains  # kp, kd on the torso's lean on the soles, -(hip + ankle pitch); kf on P_x - p_d_m
    )
    p_d_m: float = Field(ge=-0.06, le=0.06)  # [m] desired CoP x from the sole's centre
    reset_integral: bool = False  # for "cop": the integral of P_x - p_d_m reset at phase changes
    gravity: GravityTerm | None = None  # for "cop": its gravity term; unset: the top-level one


ThetaD = Literal["com_quintic", "fixed", "static_cop"]
THETA_D: tuple[ThetaD, ...] = get_args(ThetaD)
"""Double support's posture references (`DoubleSupport.theta_d`), by their index here (as the
compiled law takes them)."""


class DoubleSupport(_Settings):
    """Eqs. (24)-(26) on the sway coordinate phi, with P_d(t) a quintic to the front foot's centre.

    The paper does not give theta_d, the reference of kp and kd (`theta_d`): `com_quintic`, a CoM
    quintic from the measured CoM (and its rate) to the front foot's centre over duration_s;
    `fixed`, phi held at its value at the phase's start (no reference rate); `static_cop`, the
    posture whose static CoP is P_d(t): the CoM reference is P_d(t) itself, laterally.
    """

    balance: Gains  # kp, kd on the posture reference `theta_d`; kf on P_CoP - P_d
    # kp, kd's reference: a CoM quintic from the CoM, phi held at the start, or the CoM at P_d(t)
    theta_d: ThetaD = "com_quintic"
    gravity: GravityTerm | None = None  # this phase's gravity term; unset: the top-level one
    duration_s: float = Field(gt=0.0, le=5.0)  # [s] of the P_d and CoM quintics
    switch_m: float = Field(
        gt=0.0, le=0.1
    )  # [m] CoP this close (laterally) to the new foot: single
    switch_cutoff_hz: float = Field(
        gt=0.0, le=200.0
    )  # [Hz] first-order low-pass on the switching CoP
    start_cutoff_hz: float = Field(gt=0.0, le=200.0)  # [Hz] the CoP P_d starts from, low-passed
    min_dwell_s: float = Field(ge=0.0, le=2.0)  # [s] before lift-off may fire
    pitch_kp: float = Field(ge=0.0)  # [N m/rad] each sole held square to the torso
    pitch_kd: float = Field(ge=0.0)  # [N m s/rad]


class SingleSupport(_Settings):
    """Eq. (24) or eq. (2) on the support ankle roll with a constant P_d, the slant late in the
    phase.

    `feedback` is the integrand: `cop`, eq. (24)'s P_CoP - P_d (kf in N/s, negative); `force`,
    eq. (2)'s F_H - F_T across the support sole (its cells toward -y minus those toward +y, in the
    sole's frame: the sign for which kf is positive, in N m per N s, K_f(2) = -K_f(24) l / W).
    Eq. (2) has no P_d: its integral drives the CoP to the sole's centre, while kp still aims the
    CoM at P_d (the slant acting through kp), the integral taking up kp's torque at rest.
    """

    feedback: Feedback = "cop"  # integrand P_CoP - P_d (eq. 24) or F_H - F_T (eq. 2)
    balance: Gains  # kp, kd on the CoM above P_d; kf on `feedback`'s integrand
    gravity: GravityTerm | None = None  # this phase's gravity term; unset: the top-level one
    p_d_m: float = Field(ge=0.0, le=0.065)  # [m] P_d from the support foot's centre, inward
    slant_m: float = Field(ge=0.0, le=0.065)  # [m] more inward P_d late in the phase
    slant_start_s: float = Field(ge=0.0, le=5.0)  # [s] into single support
    min_dwell_s: float = Field(ge=0.0, le=2.0)  # [s] before touchdown may fire
    pitch_kp: float = Field(ge=0.0)  # [N m/rad] support sole square to the torso
    pitch_kd: float = Field(ge=0.0)  # [N m s/rad]


class Hips(_Settings):
    """Single support's hip motors: PD trajectories, no gravity compensation of the swing."""

    swing_rad: float = Field(ge=0.0, le=0.5)  # [rad] hip_swing target, +- by support side
    swing_s: float = Field(gt=0.0, le=5.0)  # [s] quintic to it
    swing_kp: float = Field(ge=0.0)  # [N m/rad]
    swing_kd: float = Field(ge=0.0)  # [N m s/rad]
    sway_kp: float = Field(ge=0.0)  # [N m/rad] on the torso's roll relative to the support sole
    sway_kd: float = Field(ge=0.0)  # [N m s/rad]
    lift_rad: float = Field(
        ge=0.0, le=0.5
    )  # [rad] sin^2 bump of torso roll that lifts the swing foot
    lift_s: float = Field(gt=0.0, le=5.0)  # [s]
    sway_feedforward: bool  # hold the swing leg's weight (encoder kinematics)
    # [N] the swing's torque scaled by the support sole's second-most-loaded cell over this
    # (at most 1): a sole on one cell resists no turn, so the swing waits; 0: off
    swing_grip_n: float = Field(0.0, ge=0.0)
    # [s/rad] the swing's duration (swing_s) plus this times the torso's lean toward +x on the
    # support soles (-(hip pitch + ankle pitch), the encoders'), low-passed at slope_cutoff_hz:
    # with sagittal.mode "cop" the posture finds the slope, so the swing quickens uphill and
    # slows downhill (or the reverse); within SWING_S_RANGE of swing_s; 0: off (the paper's)
    swing_slope_s_per_rad: float = Field(0.0, ge=-2.0, le=2.0)
    slope_cutoff_hz: float = Field(0.2, gt=0.0, le=10.0)  # [Hz] the lean's low-pass


class SwingAnkle(_Settings):
    """The swing sole held parallel to the support sole, softened late in the swing."""

    kp: float = Field(ge=0.0)  # [N m/rad]
    kd: float = Field(ge=0.0)  # [N m s/rad]
    soften_after_s: float = Field(ge=0.0, le=5.0)  # [s]
    soften: float = Field(ge=0.0, le=1.0)  # kp factor after that


class Switching(_Settings):
    """Touchdown and fall thresholds, fractions of the robot's weight W (40.4 N)."""

    touchdown: float = Field(gt=0.0, lt=1.0)  # swing-foot load above this W: touchdown...
    unloaded: float = Field(gt=0.0, lt=1.0)  # ...once it first fell below this W (hysteresis)
    fallen: float = Field(gt=0.0, lt=1.0)  # total load below this W...
    fallen_s: float = Field(gt=0.0, le=5.0)  # ...for this long: FALLEN


class WalkController(_Settings):
    """The phase-switching gait of the paper's "Actual control" and "Switching" sections."""

    type: Literal["walk"]  # the walking controller
    gravity: GravityTerm = "model"  # eq. (2)'s term, M g P_CoP or none: where no table sets one
    gravity_cop_cutoff_hz: float = Field(
        0.0, ge=0.0, le=200.0
    )  # [Hz] low-pass on `cop`'s P_CoP; 0 off
    rate_hz: float = Field(1000.0, gt=0.0, le=2000.0)  # [Hz]
    double_support: DoubleSupport
    single_support: SingleSupport
    sagittal: Sagittal
    hips: Hips
    swing_ankle: SwingAnkle
    switching: Switching
    tuning: GainTuning = GainTuning()
    filter: Filter = Filter()

    def gravity_of(self, table: GravityTable) -> GravityTerm:
        """The gravity term of `table` (`double_support`, `single_support` or `sagittal`): its
        own, or unset the top-level `gravity`."""
        own: GravityTerm | None = getattr(self, table).gravity
        return self.gravity if own is None else own
