"""The two-link model's controller file (`type = "pendulum"`)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from biped_sim.control.settings import Feedback, Filter, Gains, GainTuning, GravityTerm
from biped_sim.settings_files import _Settings


class PendulumController(_Settings):
    """The two-link model's ankle law, eq. (1), (2) or (24)."""

    type: Literal["pendulum"]  # the two-link model's balance, eq. (2)
    feedback: Feedback = "force"  # integrand F_H - F_T (eq. 2) or P_CoP - P_d (eq. 24)
    gravity: GravityTerm = "model"  # eq. (2)'s model term, the slope form M g P_CoP, or none
    rate_hz: float = Field(1000.0, gt=0.0, le=2000.0)  # [Hz] control rate
    p_d: float = Field(0.0, ge=-0.08, le=0.08)  # [m] desired CoP for eq. (24)
    balance: Gains
    tuning: GainTuning = GainTuning()
    filter: Filter = Filter()
