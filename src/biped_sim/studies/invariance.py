"""Fig. 1's claim: the lateral CoP over a gait cycle is nearly the same on the three grounds
while the joint angles differ, shown plane by plane (the sagittal CoP and joints too). Its runs
are the spec `sweeps/invariance.toml` (`analysis = "invariance"`), and its baseline's
`sweeps/invariance_replay.toml` (`studies.replay`); the report compares its own walks."""

from __future__ import annotations

import itertools
from typing import TYPE_CHECKING, Any

import numpy as np

from biped_sim.errors import AnalysisError
from biped_sim.robots.biped import HINGES, LEFT_SUPPORT
from biped_sim.sim.run import RunResult
from biped_sim.sweeping.registry import ANALYSES, Analysis, Tabulated
from biped_sim.sweeping.results_file import KEPT

if TYPE_CHECKING:
    from biped_sim.sweeping.spec import SweepSpec

SKIP_S = 10.0  # [s] the gait cycles averaged start after this


CYCLE_SAMPLES = 100  # points per normalised gait cycle


PLANES = (
    ("lateral_CoP_mm", "left_hip_roll", "left_ankle_roll"),
    ("sagittal_CoP_mm", "left_hip_pitch", "left_ankle_pitch"),
)
"""What is compared across grounds, plane by plane: the true CoP's component in the plane and its
joint angles (the right side mirrors them through the coupling)."""


def cycle_starts(result: RunResult, skip_s: float) -> np.ndarray:
    """The samples at which a gait cycle starts (the right sole's lift-off, the true left single
    support) after `skip_s`: a whole cycle between each two."""
    t, support = result.series["time"], result.series["support"]
    starts = np.nonzero((support[1:] == LEFT_SUPPORT) & (support[:-1] != LEFT_SUPPORT))[0] + 1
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


def profile(result: RunResult, skip_s: float = SKIP_S) -> dict[str, list[float]] | None:
    """One walk's cycle-averaged profiles (cycles after `skip_s`): the lateral CoP [mm] and each
    compared joint [deg], plane by plane (PLANES); None for a walk that did not end "ok" or has
    no whole gait cycle."""
    if result.outcome != "ok" or len(cycle_starts(result, skip_s)) < 2:
        return None
    p = cycle_profiles(result, ("true_cop", "qpos"), skip_s)
    out = {}
    for axis, (cop, *joints) in zip((1, 0), PLANES, strict=True):
        out[cop] = 1000.0 * p["true_cop"][:, axis]
        for j in joints:  # the scene's qpos: the free joint's 7, then HINGES
            out[j] = np.degrees(p["qpos"][:, 7 + HINGES.index(j)])
    return {name: values.tolist() for name, values in out.items()}


keep = profile
"""What the invariance analysis keeps of each walk of its spec."""


def compare(profiles: dict[float, dict[str, list[float]]]) -> dict[str, Any]:
    """Fig. 1's claim: the lateral CoP over a gait cycle is nearly the same on the three grounds
    while the joint angles differ. RMS differences of the walks' `profile`s at -5 and +5 degrees
    from flat ground's, for the CoP [mm] and each compared joint [deg], with each profile's range
    on flat ground."""
    arrays = {slope: {n: np.array(v) for n, v in p.items()} for slope, p in profiles.items()}
    flat = arrays[0.0]
    out: dict[str, Any] = {"profiles": profiles}
    for slope in (-5.0, 5.0):
        out[f"rms_vs_flat_{slope:+.0f}"] = {
            n: float(np.sqrt(np.mean((arrays[slope][n] - flat[n]) ** 2))) for n in flat
        }
    out["range_flat"] = {n: float(np.ptp(v)) for n, v in flat.items()}
    return out


def invariance(walks_by_slope: dict[float, RunResult], skip_s: float = SKIP_S) -> dict[str, Any]:
    """`compare` of the walks at -5, 0 and +5 degrees (`walks_by_slope`), each `profile`d."""
    profiles = {slope: profile(result, skip_s) for slope, result in walks_by_slope.items()}
    return compare(_whole(profiles, {s: r.scenario for s, r in walks_by_slope.items()}))


def _whole(
    profiles: dict[float, dict[str, list[float]] | None], names: dict[float, str]
) -> dict[float, dict[str, list[float]]]:
    """The profiles, every walk's there (an `AnalysisError` naming a walk that did not end ok)."""
    for slope, p in profiles.items():
        if p is None:
            raise AnalysisError(
                f"{names[slope]} at {slope:+g} deg: no whole gait cycle to compare (the walk "
                "did not end ok, or ended too soon)"
            )
    return {slope: p for slope, p in profiles.items() if p is not None}


def tabulate(spec: SweepSpec, rows: list[dict[str, Any]]) -> Tabulated:
    """The invariance table (and its data, the figure's) from the spec's walks at -5, 0 and +5
    degrees, their profiles kept by each run."""
    slopes = [spec.settings(r["overrides"])[0].slope_deg for r in rows]
    if sorted(slopes) != [-5.0, 0.0, 5.0]:
        raise AnalysisError(f"{spec.path}: expected walks at -5, 0 and +5 deg (got {slopes})")
    profiles = {slope: r[KEPT] for slope, r in zip(slopes, rows, strict=True)}
    out = compare(_whole(profiles, {s: f"{spec.path.stem} run" for s in slopes}))
    walked = dict(zip(slopes, rows, strict=True))
    grounds = grounds_table(walked, out["profiles"], spec.fixed["seconds"])
    return Tabulated(f"{invariance_table(out)}\n\n{grounds}", out)


def grounds_table(
    walked: dict[float, dict[str, Any]],
    profiles: dict[float, dict[str, list[float]]],
    seconds: float,
) -> str:
    """Each ground's walk (its results row): outcome, steps, distance and the mean over its
    cycle-averaged profile of the left ankle pitch, as a Markdown table."""
    lines = [
        f"| ground | outcome ({seconds:g} s) | steps | distance [m] | mean left ankle pitch [deg] |",
        "|---|---|---|---|---|",
    ]
    for slope in sorted(walked):
        r, pitch = walked[slope], float(np.mean(profiles[slope]["left_ankle_pitch"]))
        lines.append(
            f"| {slope:+g} deg | {r['outcome']} | {r['steps']} | {r['distance_m']:.2f} | {pitch:+.2f} |"
        )
    return "\n".join(lines)


def figure(data: dict[str, Any], path: str) -> None:
    """Fig. 1's profiles (`show.plots.plot_invariance`)."""
    from biped_sim.show.plots import plot_invariance

    plot_invariance(data, path)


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


ANALYSES.add("invariance", Analysis(tabulate, keep=keep, figure=figure))
