"""Walking outcomes from a run's recorded series: distance, drift, steps, clearance, saturation,
and how the CoP tracked P_d in double support (Fig. 5)."""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np

from biped_sim.gait import Phase

LAG_MAX_S = 0.3  # [s] the longest CoP lag searched for
END_WINDOW_S = 2.0  # [s] the torso's final position: its mean over this window


def landings(phase: np.ndarray) -> np.ndarray:
    """Indices where single support ends in double support (the swing foot landed)."""
    single = (phase == Phase.LEFT_SUPPORT) | (phase == Phase.RIGHT_SUPPORT)
    return np.nonzero(single[:-1] & (phase[1:] == Phase.DOUBLE_SUPPORT))[0] + 1


def swing_clearances(phase: np.ndarray, clearance: np.ndarray) -> list[float]:
    """[m] for each completed single support, the swing sole's highest lowest point."""
    out = []
    edges = np.nonzero(np.diff(phase) != 0)[0] + 1
    bounds = np.concatenate([[0], edges, [len(phase)]])
    for start, stop in itertools.pairwise(bounds):
        p = phase[start]
        if p not in (Phase.LEFT_SUPPORT, Phase.RIGHT_SUPPORT) or stop == len(phase):
            continue
        swing = 1 if p == Phase.LEFT_SUPPORT else 0
        out.append(float(clearance[start:stop, swing].max()))
    return out


def tracking(
    t: np.ndarray, phase: np.ndarray, cop_y: np.ndarray, p_d: np.ndarray
) -> tuple[float, float]:
    """RMS of P_CoP - P_d in double support [m], and the shift [s] of the CoP that minimises it
    (positive: the CoP lags P_d; negative: it leads), searched within +-LAG_MAX_S."""
    ds = (phase == Phase.DOUBLE_SUPPORT) & np.isfinite(cop_y) & np.isfinite(p_d)
    if ds.sum() < 10:
        return float("nan"), float("nan")
    rms = float(np.sqrt(np.mean((cop_y[ds] - p_d[ds]) ** 2)))
    dt = float(np.median(np.diff(t)))
    n = len(ds)
    kmax = min(int(LAG_MAX_S / dt), n - 1)  # shorter runs: the shifts that still overlap
    best, lag = np.inf, 0
    for k in range(-kmax, kmax + 1):
        a, b = max(0, -k), min(n, n - k)  # compare cop[i + k] with p_d[i] for i in [a, b)
        both = ds[a:b] & ds[a + k : b + k]
        if both.sum() < 10:
            continue
        err = np.mean((cop_y[a + k : b + k][both] - p_d[a:b][both]) ** 2)
        if err < best:
            best, lag = err, k
    return rms, lag * dt


def walk_metrics(
    series: dict[str, np.ndarray], ctrl_limit: np.ndarray, sim_s: float, fell: bool
) -> dict[str, Any]:
    """Distance and drift of the torso (its mean over the last 2 s, which averages out the
    lateral sway of a step; the last sample after a fall), steps, clearance, saturation, CoP."""
    t, phase, torso = series["time"], series["phase"], series["torso"]
    end = torso[-1] if fell else torso[t >= t[-1] - END_WINDOW_S].mean(axis=0)
    distance = float(end[0] - torso[0, 0])
    clear = swing_clearances(phase, series["clearance"])
    saturated = (np.abs(series["ctrl"]) >= 0.999 * ctrl_limit).any(axis=1)
    rms, lag = tracking(t, phase, series["cop"][:, 1], series["p_d"])
    return {
        "steps": len(landings(phase)),
        "distance_m": distance,
        "lateral_m": float(end[1] - torso[0, 1]),
        "speed_mps": distance / sim_s if sim_s > 0 else 0.0,
        "min_swing_clearance_mm": 1000.0 * min(clear) if clear else None,
        "saturation": float(saturated.mean()),
        "cop_ds_rms_mm": 1000.0 * rms,
        "cop_ds_lag_ms": 1000.0 * lag,
    }
