"""Fig. 1's claim: the lateral CoP over a gait cycle is nearly the same on the three grounds
while the joint angles differ."""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np

from biped_sim.control.kinematics import HINGES
from biped_sim.experiments.pool import run_many
from biped_sim.robots.biped.metrics import LEFT
from biped_sim.sim.run import RunResult

GROUNDS = (("downhill_5deg", -5.0), ("flat", 0.0), ("uphill_5deg", 5.0))


CYCLE_SAMPLES = 100  # points per normalised gait cycle


JOINTS = ("left_hip_roll", "left_hip_pitch", "left_ankle_pitch", "left_ankle_roll")
"""Joint angles compared across grounds (the right side mirrors them through the coupling)."""


def cycle_starts(result: RunResult, skip_s: float) -> np.ndarray:
    """The samples at which a gait cycle starts (the right sole's lift-off, the true left single
    support) after `skip_s`: a whole cycle between each two."""
    t, support = result.series["time"], result.series["support"]
    starts = np.nonzero((support[1:] == LEFT) & (support[:-1] != LEFT))[0] + 1
    return starts[t[starts] >= skip_s]


def cycle_profiles(
    result: RunResult, names: tuple[str, ...], skip_s: float = 10.0
) -> dict[str, np.ndarray]:
    """Each series averaged over gait cycles (from the right sole's lift-off, the true left single
    support, to the next), after `skip_s`, resampled on CYCLE_SAMPLES points of normalised cycle
    time."""
    s = result.series
    t, starts = s["time"], cycle_starts(result, skip_s)
    out: dict[str, np.ndarray] = {}
    u = np.linspace(0.0, 1.0, CYCLE_SAMPLES, endpoint=False)
    for name in names:
        values = np.asarray(s[name], dtype=float).reshape(len(t), -1)
        cycles = [
            np.stack(
                [
                    np.interp(u, np.linspace(0, 1, b - a, endpoint=False), values[a:b, k])
                    for k in range(values.shape[1])
                ],
                axis=1,
            )
            for a, b in itertools.pairwise(starts)
        ]
        out[name] = (
            np.nanmean(cycles, axis=0)
            if cycles
            else np.full((CYCLE_SAMPLES, values.shape[1]), np.nan)
        )
    return out


def ground_invariance(
    controller: str | None,
    seconds: float,
    workers: int | None = None,
    sets: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Fig. 1's claim on the three grounds' walks: see `invariance`."""
    jobs = [(name, (sets or {}) | {"seconds": seconds}, controller) for name, _ in GROUNDS]
    results = run_many(jobs, workers)
    return invariance(dict(zip((slope for _, slope in GROUNDS), results, strict=True)))


def invariance(walks_by_slope: dict[float, RunResult], skip_s: float = 10.0) -> dict[str, Any]:
    """Fig. 1's claim: the lateral CoP over a gait cycle is nearly the same on the three grounds
    while the joint angles differ. RMS differences of the cycle-averaged profiles (cycles after
    `skip_s`) from flat ground's, for the CoP [mm] and each compared joint [deg], with each
    profile's range. `walks_by_slope` holds a walk at -5, 0 and +5 degrees."""
    profiles = {}
    for slope, result in walks_by_slope.items():
        if result.outcome != "ok":
            raise RuntimeError(
                f"{result.scenario} at {slope:+g} deg: the walk ended '{result.outcome}', "
                "no gait cycle to compare"
            )
        p = cycle_profiles(result, ("true_cop", "qpos"), skip_s)
        adr = [7 + HINGES.index(j) for j in JOINTS]  # the scene's qpos: free joint, then HINGES
        profiles[slope] = {"lateral_CoP_mm": 1000.0 * p["true_cop"][:, 1]} | {
            j: np.degrees(p["qpos"][:, a]) for j, a in zip(JOINTS, adr, strict=True)
        }
    flat = profiles[0.0]
    out: dict[str, Any] = {
        "profiles": {k: {n: v.tolist() for n, v in d.items()} for k, d in profiles.items()}
    }
    for slope in (-5.0, 5.0):
        out[f"rms_vs_flat_{slope:+.0f}"] = {
            n: float(np.sqrt(np.mean((profiles[slope][n] - flat[n]) ** 2))) for n in flat
        }
    out["range_flat"] = {n: float(np.ptp(v)) for n, v in flat.items()}
    return out


def invariance_table(inv: dict[str, Any]) -> str:
    """`invariance`'s RMS differences from flat ground as a Markdown table, each in % of its
    range on flat ground."""
    names = list(inv["range_flat"])
    unit = {n: "mm" if n.endswith("_mm") else "deg" for n in names}
    head = " | ".join(n.removesuffix("_mm").replace("_", " ") for n in names)
    rows = [
        f"| {slope} deg | "
        + " | ".join(
            f"{inv[key][n]:.2f} {unit[n]} ({100 * inv[key][n] / inv['range_flat'][n]:.0f} %)"
            for n in names
        )
        + " |"
        for slope, key in (("-5", "rms_vs_flat_-5"), ("+5", "rms_vs_flat_+5"))
    ]
    return "\n".join(
        [f"| RMS difference from flat | {head} |", "|---" * (len(names) + 1) + "|", *rows]
    )
