"""Walking outcomes from the simulated world, the same for every controller: steps as the soles'
touchdowns, distance and drift of the torso, swing clearance, saturation, the soles' slip on the
floor, and how the true CoP
tracked the controller's `P_d` in double support (Fig. 5).

Nothing here reads what a controller believes (its phase, its CoP); only its lateral reference
`p_d`, where it records one (in the frame of the sole it names in `p_d_sole`, 0 left, 1 right;
the right sole when it names none), is compared with the truth.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.ndimage import uniform_filter1d

from biped_sim.robots.biped import (
    DOUBLE,
    LEFT,
    LEFT_SUPPORT,
    NO_SUPPORT,
    RIGHT,
    RIGHT_SUPPORT,
)

END_WINDOW_S = 2.0  # [s] the torso's final position: its mean over this window
CONTACT_N = 0.1  # [N] a sole is on the floor when its four cells (before noise) carry more
MIN_FLIGHT_S = 0.05  # [s] a sole off the floor for less (a bounce at landing) took no step
EDGE_MM = 2.0  # [mm] a CoP this close to a row of cells is on it: the sole's margin used up
ROW_X_MM, ROW_Y_MM = 70.0, 55.0  # [mm] the cells' rows in a sole's frame (toe/heel, sides)
END_EDGE_S = 0.5  # [s] the run's last window for the CoP's edge shares


def stretches(mask: np.ndarray) -> list[tuple[int, int]]:
    """Each run of True rows in `mask` as (first row, the row after its last)."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(np.int8), [0]])))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def flights(on_floor: np.ndarray, dt: float) -> list[tuple[int, int, int]]:
    """The soles' flights: (foot 0 left / 1 right, first row off the floor, touchdown row), in
    order of lift-off, for every interval of at least MIN_FLIGHT_S off the floor. A flight that
    has not landed by the end of the run has its touchdown at `len(on_floor)`."""
    n = len(on_floor)
    out = []
    for foot in (0, 1):
        for start, stop in stretches(~on_floor[:, foot]):
            if (stop - start) * dt >= MIN_FLIGHT_S or stop == n:
                out.append((foot, start, stop))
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
    """The true support per row (a code of `robots.biped.SUPPORTS`) from `on_floor`."""
    left, right = floor[:, 0], floor[:, 1]
    return np.where(
        left & right,
        DOUBLE,
        np.where(left, LEFT_SUPPORT, np.where(right, RIGHT_SUPPORT, NO_SUPPORT)),
    )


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
    out[now == LEFT_SUPPORT] = LEFT
    out[now == RIGHT_SUPPORT] = RIGHT
    return out


def at_reference(series: dict[str, np.ndarray], name: str) -> np.ndarray:
    """The lateral (y) component of truth series `name` (n, 2, 2) in the frame of the sole `p_d`
    is given in, row by row: `cop_in_sole` the true CoP, `other_sole` the other sole's centre."""
    rows = np.arange(len(series["time"]))
    return series[name][rows, series.get("p_d_sole", 1), 1]


def tracking(
    t: np.ndarray,
    double: np.ndarray,
    cop_y: np.ndarray,
    p_d: np.ndarray,
    new_sole: np.ndarray,
    sole: np.ndarray,
) -> tuple[float, float]:
    """RMS of P_CoP - P_d over the rows of `double` [m], and the lag [s] of the CoP behind P_d
    (negative: it leads), the median over the double supports of: the time the CoP last crosses
    halfway to the new sole's centre `new_sole` [m] (from the side of the sole the CoP leaves,
    the frame's origin) minus the time P_d does, while the reference stays in that sole's frame
    (`sole`). The last crossing, because the landing's impact throws the CoP across briefly."""
    ds = double & np.isfinite(cop_y) & np.isfinite(p_d)
    if ds.sum() < 10:
        return float("nan"), float("nan")
    rms = float(np.sqrt(np.mean((cop_y[ds] - p_d[ds]) ** 2)))
    lags = []
    for a, b in stretches(ds):
        other = np.flatnonzero(sole[a:b] != sole[a])
        b = a + (other[0] if other.size else b - a)
        half = 0.5 * new_sole[a]
        times = []
        for y in (cop_y[a:b], p_d[a:b]):
            behind = np.flatnonzero(np.sign(y - half) != np.sign(half))  # still on the start side
            if behind.size and behind[-1] < len(y) - 1:
                times.append(t[a + behind[-1] + 1])
        if len(times) == 2:
            lags.append(times[0] - times[1])
    return rms, float(np.median(lags)) if lags else float("nan")


START_S = 0.1
"""[s] a phase's first stretch, its transient (claim 3: the gravity term speeds the response)."""
TRANSIENTS = ("cop_ss_start_mm", "cop_ss_rest_mm", "cop_ds_start_mm", "cop_ds_rest_mm")
"""`transients`' figures [mm], in order."""


def transients(series: dict[str, np.ndarray]) -> dict[str, float]:
    """[mm] the true lateral CoP against `p_d` at each walking phase's start: the RMS of their
    difference over a true single or double support's first START_S and over the rest of it,
    the mean over the phases (not the first, nor one the run's ends cut); NaN without any."""
    t, support_now = series["time"], series["support"]
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    error = 1000.0 * (at_reference(series, "cop_in_sole") - series["p_d"])
    n = max(1, round(START_S / dt))
    out = {}
    single = (support_now == LEFT_SUPPORT) | (support_now == RIGHT_SUPPORT)
    for name, mask in (("ss", single), ("ds", support_now == DOUBLE)):
        starts, rests = [], []
        for a, b in stretches(mask):
            part = error[a:b]
            if a > 0 and b < len(t) and b - a > 2 * n and np.isfinite(part).all():
                starts.append(np.sqrt(np.mean(part[:n] ** 2)))
                rests.append(np.sqrt(np.mean(part[n:] ** 2)))
        out[f"cop_{name}_start_mm"] = float(np.mean(starts)) if starts else float("nan")
        out[f"cop_{name}_rest_mm"] = float(np.mean(rests)) if rests else float("nan")
    return out


CHATTER_MEAN_S = 0.02
"""[s] the moving mean the CoP's chatter is measured about (50 Hz and above is chatter)."""


def chatter(series: dict[str, np.ndarray]) -> dict[str, float]:
    """The true lateral CoP's chatter in double support, in the frame `p_d` is judged in: the
    95th percentile of its change from one row to the next [mm] and its RMS about its
    CHATTER_MEAN_S moving mean [mm], over each stretch of double support in one frame."""
    t, cop_y = series["time"], 1000.0 * at_reference(series, "cop_in_sole")
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    keep = (series["support"] == DOUBLE) & np.isfinite(cop_y)
    keep &= np.concatenate([[False], np.diff(series.get("p_d_sole", np.ones(len(t)))) == 0])
    n = max(1, round(CHATTER_MEAN_S / dt))
    jumps, rests = [], []
    for a, b in stretches(keep):
        y = cop_y[a:b]
        if len(y) > n:
            jumps.append(np.abs(np.diff(y)))
            rests.append(y - uniform_filter1d(y, n, mode="nearest"))
    if not jumps:
        return {"cop_jump_p95_mm": float("nan"), "cop_chatter_rms_mm": float("nan")}
    rest = np.concatenate(rests)
    return {
        "cop_jump_p95_mm": float(np.percentile(np.concatenate(jumps), 95)),
        "cop_chatter_rms_mm": float(np.sqrt(np.mean(rest**2))),
    }


def slip(floor: np.ndarray, soles: np.ndarray) -> float:
    """[m] the furthest a sole slid along the floor while on it: over each sole's stances (the
    rows of `on_floor` between flights), the largest distance in the floor's plane of its centre
    (`soles`, (n, 2, 3) in the floor frame) from where it was at the stance's first row."""
    out = 0.0
    for foot in (0, 1):
        for a, b in stretches(floor[:, foot]):
            moved = soles[a:b, foot, :2] - soles[a, foot, :2]
            out = max(out, float(np.sqrt((moved**2).sum(axis=1)).max()))
    return out


def cop_edges(series: dict[str, np.ndarray], window: np.ndarray | None = None) -> dict[str, float]:
    """[%] of the true single support (in `window`'s rows, default all) in which the support
    sole's true CoP was on its heel row, its toe row (within EDGE_MM of x = -+70 mm) or on a side
    row (|y| within EDGE_MM of 55 mm): the sole's margin used up. NaN without single support."""
    now = series["support"]
    single = (now == LEFT_SUPPORT) | (now == RIGHT_SUPPORT)
    if window is not None:
        single &= window
    rows = np.flatnonzero(single)
    if not rows.size:
        return {"heel": float("nan"), "toe": float("nan"), "side": float("nan")}
    cop = 1000.0 * series["cop_in_sole"][rows, np.where(now[rows] == LEFT_SUPPORT, LEFT, RIGHT)]
    x, y = cop[:, 0], cop[:, 1]
    return {
        "heel": 100.0 * float(np.mean(x <= -ROW_X_MM + EDGE_MM)),
        "toe": 100.0 * float(np.mean(x >= ROW_X_MM - EDGE_MM)),
        "side": 100.0 * float(np.mean(np.abs(y) >= ROW_Y_MM - EDGE_MM)),
    }


def walk_metrics(
    series: dict[str, np.ndarray], ctrl_limit: np.ndarray, sim_s: float, fell: bool
) -> dict[str, Any]:
    """Distance and drift of the torso (its mean over the last 2 s, which averages out the
    lateral sway of a step; the last sample after a fall), steps (touchdowns of either sole),
    each step's swing clearance, saturation, the soles' slip, the support sole's CoP on its edges
    (`cop_edges`, over the run and its last END_EDGE_S), and the true CoP against `p_d` in double
    support, over the whole of it and at each phase's start (`transients`)."""
    t, torso = series["time"], series["torso"]
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    end = torso[-1] if fell else torso[t >= t[-1] - END_WINDOW_S].mean(axis=0)
    distance = float(end[0] - torso[0, 0])
    n = len(t)
    landed = [(f, a, b) for f, a, b in flights(series["on_floor"], dt) if b < n]
    clear = [float(series["clearance"][a:b, f].max()) for f, a, b in landed]
    saturated = (np.abs(series["ctrl"]) >= 0.999 * ctrl_limit).any(axis=1)
    rms = lag = float("nan")
    starts = dict.fromkeys(TRANSIENTS, float("nan"))
    if "p_d" in series:
        starts = transients(series)
        double = series["support"] == DOUBLE
        cop_y, new_sole = at_reference(series, "cop_in_sole"), at_reference(series, "other_sole")
        sole = series.get("p_d_sole", np.ones(n, dtype=int))
        rms, lag = tracking(t, double, cop_y, series["p_d"], new_sole, sole)
    edges, end_edges = cop_edges(series), cop_edges(series, t >= t[-1] - END_EDGE_S)
    return {
        "steps": len(landed),
        "distance_m": distance,
        "lateral_m": float(end[1] - torso[0, 1]),
        "speed_mps": distance / sim_s if sim_s > 0 else 0.0,
        "min_swing_clearance_mm": 1000.0 * min(clear) if clear else None,
        "saturation": float(saturated.mean()),
        "max_slip_mm": 1000.0 * slip(series["on_floor"], series["soles"]),
        **{f"cop_{k}_pct": v for k, v in edges.items()},
        **{f"cop_{k}_end_pct": v for k, v in end_edges.items()},
        "cop_ds_rms_mm": 1000.0 * rms,
        "cop_ds_lag_ms": 1000.0 * lag,
        **starts,
    }
