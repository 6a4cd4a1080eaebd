"""The walk's online gain keeping: each phase's kf window tabulated over its coordinate and
the extra mass in `reset` (`window_table`), and kf kept inside it each control step (`kept_kf`)."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from biped_sim.control.stability import kept_in_window
from biped_sim.control.walk.operating_point import (
    WalkPhase,
    motion,
    operating_point,
    with_payload,
)
from biped_sim.control.walk.settings import WalkController
from biped_sim.control.walk.stability import kf_window, phase_gains, phase_law
from biped_sim.jit import njit
from biped_sim.robots.biped import RIGHT

TABLE_Q = {"double": np.linspace(-0.5, 0.5, 11), "single": np.linspace(0.0, 0.6, 7)}
"""[rad] each phase's coordinate on the left sole (the right's mirrors single support's)."""


TABLE_PAYLOAD = np.array([-0.5, 0.0, 0.5, 1.0, 1.5, 2.0, 3.0])  # [kg] extra mass on the torso


@dataclass(frozen=True)
class WindowTable:
    """kf windows of one phase on one side over its coordinate and the extra mass."""

    q: np.ndarray  # [rad]
    payload: np.ndarray  # [kg]
    lo: np.ndarray  # kf's units (`kf_window`) (len(q), len(payload))
    hi: np.ndarray


def window_table(
    model: mujoco.MjModel, s: WalkController, phase: WalkPhase, side: int
) -> WindowTable:
    """The window of the phase's kp, kd and gravity term at each tabulated posture (`motion`'s,
    its coordinate varied) and payload, from the robot's own model (`with_payload`)."""
    gains, (gravity, feedback) = phase_gains(s, phase), phase_law(s, phase)
    q = TABLE_Q[phase] * (-1.0 if phase == "single" and side == RIGHT else 1.0)
    lo, hi = np.empty((len(q), len(TABLE_PAYLOAD))), np.empty((len(q), len(TABLE_PAYLOAD)))
    for j, payload in enumerate(TABLE_PAYLOAD):
        robot = with_payload(model, float(payload))
        m = motion(robot, s, phase, side)
        for i, qi in enumerate(q):
            point = operating_point(robot, m, float(qi))
            lo[i, j], hi[i, j] = kf_window(point, gains.kp, gains.kd, gravity, feedback)
    order = np.argsort(q)
    return WindowTable(q[order], TABLE_PAYLOAD.copy(), lo[order], hi[order])


@njit
def cell(grid: np.ndarray, x: float) -> tuple[int, float]:
    """The interval of increasing `grid` that holds x (the end ones beyond it) and x's fraction
    of it, clamped to [0, 1]."""
    i = min(max(int(np.searchsorted(grid, x)) - 1, 0), len(grid) - 2)
    return i, min(max((x - grid[i]) / (grid[i + 1] - grid[i]), 0.0), 1.0)


@njit
def kept_kf(
    kf: float,
    table: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    q: float,
    payload: float,
    margin: float,
) -> float:
    """`kf` clamped into the middle of its window, [margin/2, 1 - margin/2] of its width, the
    window interpolated (bilinear, held at the table's ends) at posture q [rad] and extra mass
    `payload` [kg]; unchanged where the window is empty."""
    qs, ms, lo, hi = table
    i, u = cell(qs, q)
    j, v = cell(ms, payload)
    low = (1 - u) * ((1 - v) * lo[i, j] + v * lo[i, j + 1]) + u * (
        (1 - v) * lo[i + 1, j] + v * lo[i + 1, j + 1]
    )
    high = (1 - u) * ((1 - v) * hi[i, j] + v * hi[i, j + 1]) + u * (
        (1 - v) * hi[i + 1, j] + v * hi[i + 1, j + 1]
    )
    return kept_in_window(kf, low, high, margin) if high > low else kf
