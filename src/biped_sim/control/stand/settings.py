"""The standing biped's controller file (`type = "stand"`)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from biped_sim.control.settings import Filter, Gains, GravityTerm
from biped_sim.settings_files import _Settings


class StandController(_Settings):
    """Full biped standing in double support.

    Sagittal: eq. (24) on both ankle pitches with the whole-robot CoP along the soles' x axis.
    Elsewhere (ankle rolls, hip motors): a joint-space PD holding the home posture.
    """

    type: Literal["stand"]  # standing on both soles
    gravity: GravityTerm = "model"  # eq. (2)'s model term, the slope form M g P_CoP, or none
    rate_hz: float = Field(1000.0, gt=0.0, le=2000.0)  # [Hz]
    p_d: float = Field(0.0, ge=-0.08, le=0.08)  # [m] desired CoP, soles' x, from the soles' centre
    sagittal: Gains
    hold_kp: float = Field(ge=0.0)  # [N m/rad] joint PD on the other motors
    hold_kd: float = Field(ge=0.0)  # [N m s/rad]
    filter: Filter = Filter()
