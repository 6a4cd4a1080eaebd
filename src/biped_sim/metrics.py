"""Walking outcomes from the simulated world, the same for every controller: steps as the soles'
touchdowns, distance and drift of the torso, swing clearance, saturation, and how the true CoP
tracked the controller's `P_d` in double support (Fig. 5).

Nothing here reads what a controller believes (its phase, its CoP); only its lateral reference
`p_d`, where it records one (in the frame of the sole it names in `p_d_sole`, 0 left, 1 right;
the right sole when it names none), is compared with the truth.
"""

from __future__ import annotations

from typing import Any

import numpy as np

LAG_MAX_S = 0.3  # [s] the longest CoP lag searched for
END_WINDOW_S = 2.0  # [s] the torso's final position: its mean over this window
CONTACT_N = 0.1  # [N] a sole is on the floor when its four cells (before noise) carry more
MIN_FLIGHT_S = 0.05  # [s] a sole off the floor for less (a bounce at landing) took no step
DOUBLE, LEFT, RIGHT, NONE = 0, 1, 2, 3
"""Values of the `support` series: both soles, the left only, the right only, neither."""


def flights(on_floor: np.ndarray, dt: float) -> list[tuple[int, int, int]]:
    """The soles' flights: (foot 0 left / 1 right, first row off the floor, touchdown row), in
    order of lift-off, for every interval of at least MIN_FLIGHT_S off the floor. A flight that
    has not landed by the end of the run has its touchdown at `len(on_floor)`."""
    n = len(on_floor)
    out = []
    for foot in (0, 1):
        off = np.concatenate([[False], ~on_floor[:, foot], [False]])
        edges = np.flatnonzero(np.diff(off.astype(np.int8)))
        for start, stop in zip(edges[::2], edges[1::2], strict=True):
            if (stop - start) * dt >= MIN_FLIGHT_S or stop == n:
                out.append((foot, int(start), int(stop)))
    return sorted(out, key=lambda f: f[1])


def on_floor(load_raw: np.ndarray, dt: float) -> np.ndarray:
    """(n, 2) bool: each sole (left, right) on the floor by its four true cells; flights shorter
    than MIN_FLIGHT_S count as on the floor."""
    touching = np.stack([load_raw[:, :4].sum(axis=1), load_raw[:, 4:].sum(axis=1)], axis=1)
    touching = touching > CONTACT_N
    out = np.ones_like(touching)
    for foot, start, stop in flights(touching, dt):
        out[start:stop, foot] = False
    return out


def support(floor: np.ndarray) -> np.ndarray:
    """The true support per row (DOUBLE, LEFT, RIGHT or NONE) from `on_floor`."""
    left, right = floor[:, 0], floor[:, 1]
    return np.where(left & right, DOUBLE, np.where(left, LEFT, np.where(right, RIGHT, NONE)))


def frame_sole(floor: np.ndarray, dt: float) -> np.ndarray:
    """(n,) the sole (0 left, 1 right) whose frame the lateral CoP is judged in: the next to lift
    off in double support (the sole the CoP leaves; the right one after the last lift-off) and
    the support sole in single support, as `P_d` is given by the walking controller."""
    n = len(floor)
    lifts = [(start, foot) for foot, start, _ in flights(floor, dt)]
    starts = np.array([s for s, _ in lifts], dtype=int)
    feet = np.array([f for _, f in lifts] + [1], dtype=int)
    nxt = np.searchsorted(starts, np.arange(n), side="right")
    out = feet[nxt]
    now = support(floor)
    out[now == LEFT] = 0
    out[now == RIGHT] = 1
    return out


def cop_at_reference(series: dict[str, np.ndarray]) -> np.ndarray:
    """[m] the true lateral CoP in the frame of the sole `p_d` is given in, row by row."""
    rows = np.arange(len(series["time"]))
    return series["cop_in_sole"][rows, series.get("p_d_sole", 1), 1]


def tracking(
    t: np.ndarray, double: np.ndarray, cop_y: np.ndarray, p_d: np.ndarray
) -> tuple[float, float]:
    """RMS of P_CoP - P_d over the rows of `double` [m], and the shift [s] of the CoP that
    minimises it (positive: the CoP lags P_d; negative: it leads), searched within +-LAG_MAX_S."""
    ds = double & np.isfinite(cop_y) & np.isfinite(p_d)
    if ds.sum() < 10:
        return float("nan"), float("nan")
    rms = float(np.sqrt(np.mean((cop_y[ds] - p_d[ds]) ** 2)))
    dt = float(np.median(np.diff(t)))
    n = len(ds)
    kmax = min(int(LAG_MAX_S / dt), n - 1)  # shorter runs: the shifts that still overlap
    best, lag = np.inf, 0
    for k in range(-kmax, kmax + 1):
        a, b = max(0, -k), min(n, n - k)  # compare cop[i + k] with p_d[i] for i in [a, b)
        both = ds[a:b] & np.isfinite(cop_y[a + k : b + k])  # the same rows of P_d at every k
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
    lateral sway of a step; the last sample after a fall), steps (touchdowns of either sole),
    each step's swing clearance, saturation, and the true CoP against `p_d` in double support."""
    t, torso = series["time"], series["torso"]
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    end = torso[-1] if fell else torso[t >= t[-1] - END_WINDOW_S].mean(axis=0)
    distance = float(end[0] - torso[0, 0])
    n = len(t)
    landed = [(f, a, b) for f, a, b in flights(series["on_floor"], dt) if b < n]
    clear = [float(series["clearance"][a:b, f].max()) for f, a, b in landed]
    saturated = (np.abs(series["ctrl"]) >= 0.999 * ctrl_limit).any(axis=1)
    rms = lag = float("nan")
    if "p_d" in series:
        rms, lag = tracking(t, series["support"] == DOUBLE, cop_at_reference(series), series["p_d"])
    return {
        "steps": len(landed),
        "distance_m": distance,
        "lateral_m": float(end[1] - torso[0, 1]),
        "speed_mps": distance / sim_s if sim_s > 0 else 0.0,
        "min_swing_clearance_mm": 1000.0 * min(clear) if clear else None,
        "saturation": float(saturated.mean()),
        "cop_ds_rms_mm": 1000.0 * rms,
        "cop_ds_lag_ms": 1000.0 * lag,
    }
