"""What every controller type's settings share: the gains of the paper's laws, the gravity term,
the load cells' filter and the online gain tuning."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from biped_sim.settings_files import _Settings

GravityTerm = Literal["model", "cop", "none"]
"""The gravity-compensation term: `model` is eq. (2)'s M g L sin(theta) from the encoders and the
model's mass geometry; `cop` is the paper's slope form M g P_CoP from the load cells; `none` is
eq. (1)."""
Feedback = Literal["force", "cop"]
"""The balance law's integrand: `force` is eqs. (1), (2)'s F_H - F_T, `cop` eq. (24)'s P_CoP - P_d."""


class Gains(_Settings):
    """Gains of eqs. (1), (2) and (24): tau = -kd thetadot + kp (theta_d - theta) + kf int(e) dt - G."""

    kp: float = Field(ge=0.0)  # [N m/rad]
    kd: float = Field(ge=0.0)  # [N m s/rad]
    kf: float  # [m/s] on F_H - F_T (eqs. 1, 2); [N/s] on P_CoP - P_d (eq. 24)
    theta_d: float = Field(0.0, ge=-0.5, le=0.5)  # [rad]


class Filter(_Settings):
    """Low-pass filter on the load-cell signals (second-order Butterworth)."""

    cutoff_hz: float = Field(0.0, ge=0.0, le=200.0)  # [Hz]; 0 turns the filter off


class GainTuning(_Settings):
    """Online gain tuning (the paper's future work). The two-link model: estimate the equilibrium
    theta_f and the external force from the encoder and the load sum (eq. 15 read backwards), and
    keep kp, kf inside the Routh-Hurwitz conditions there (stability.tuned_gains). The walk: the
    extra mass from the load sum, each phase's kf kept inside its window at that mass and the
    encoders' posture (control.walk.keeping.kept_kf)."""

    enabled: bool = False  # off: the file's gains as they are
    cutoff_hz: float = Field(0.5, gt=0.0, le=50.0)  # [Hz] first-order low-pass on the estimates
    margin: float = Field(0.5, gt=0.0, lt=1.0)  # kf within [margin/2, 1 - margin/2] of its window
