"""Walking regression: flat, +5 and -5 degrees, one controller file, 60 s each (issue 3).

Each must walk without falling, at least 2.0 m forward along the slope, drift laterally under
10 % of the distance, lift the swing foot at least 5 mm on every step, and keep every motor off its
limit in at least 99 % of the control steps; also with 1 N of noise per load cell.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import run_scenario

from biped_sim.kinematics import HINGES

WALKS = ["flat", "uphill_5deg", "downhill_5deg"]
SUMMARY_KEYS = (
    "steps",
    "distance_m",
    "lateral_m",
    "speed_mps",
    "fell_at_s",
    "cop_ds_rms_mm",
    "cop_ds_lag_ms",
    "saturation",
    "min_swing_clearance_mm",
)


def assert_walks(summary: dict) -> None:
    assert summary["outcome"] == "ok", summary
    assert summary["fell_at_s"] is None
    assert summary["sim_s"] == pytest.approx(60.0, abs=0.01)
    assert summary["distance_m"] >= 2.0
    assert abs(summary["lateral_m"]) < 0.10 * summary["distance_m"]
    assert summary["min_swing_clearance_mm"] >= 5.0
    assert summary["saturation"] <= 0.01
    assert summary["steps"] >= 40


@pytest.mark.parametrize("scenario", WALKS)
def test_walks_60_s(scenario: str) -> None:
    result = run_scenario(scenario)
    assert result.summary["controller"] == "walk"
    for key in SUMMARY_KEYS:
        assert key in result.summary
    assert_walks(result.summary)


@pytest.mark.parametrize("scenario", WALKS)
def test_walks_60_s_with_load_cell_noise_and_the_filter(scenario: str) -> None:
    result = run_scenario(scenario, noise_n=1.0, seed=1)
    assert_walks(result.summary)


@pytest.mark.parametrize("mode, lean_deg", [("square", (3.0, 8.0)), ("cop", (-2.0, 2.0))])
def test_sagittal_cop_feedback_finds_the_slope(mode: str, lean_deg: tuple[float, float]) -> None:
    """`square` soles tilt the robot with the floor (the torso leans 3-8 deg downhill); with
    eq. (24) on the ankle pitches the torso stays within 2 deg of the vertical and the ankle pitch
    takes the slope (the joint angles differ across grounds, Fig. 1). 30 s runs, mean from 10 s."""
    pitch = {}
    for scenario, slope in (("uphill_5deg", 5.0), ("downhill_5deg", -5.0)):
        result = run_scenario(scenario, seconds=30.0, sagittal__mode=mode)
        assert result.outcome == "ok"
        late = result.series["time"] >= 10.0
        lean = np.degrees(result.series["pitch"][late].mean())
        assert lean_deg[0] <= -np.sign(slope) * lean <= lean_deg[1], (scenario, lean)
        ankle = 7 + HINGES.index("left_ankle_pitch")  # the scene's qpos: free joint, then HINGES
        pitch[slope] = np.degrees(result.series["qpos"][late, ankle].mean())
    if mode == "cop":
        assert pitch[-5.0] - pitch[5.0] > 8.0


def test_noise_without_the_filter_makes_it_fall() -> None:
    """The paper: "the robot still sometimes fell over because of high-frequency noise in the
    load cell signals"; the same 1 N noise with the 25 Hz filter off. Whether one noisy run falls
    within 30 s is chance (a 1e-9 N push flips some seeds), so: at least half of eight seeds fall
    (about 85 % of runs do)."""
    outcomes = [
        run_scenario("flat", noise_n=1.0, seed=seed, filter__cutoff_hz=0.0, seconds=30.0).outcome
        for seed in range(1, 9)
    ]
    assert outcomes.count("fell") >= 4, outcomes


def test_same_scenario_and_seed_give_the_same_walk() -> None:
    a = run_scenario("uphill_5deg", seconds=4.0, noise_n=1.0, seed=3)
    b = run_scenario("uphill_5deg", seconds=4.0, noise_n=1.0, seed=3)
    assert np.array_equal(a.series["qpos"], b.series["qpos"])
    assert np.array_equal(a.series["phase"], b.series["phase"])
