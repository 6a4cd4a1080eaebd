"""The full biped standing: 30 s still on flat ground and 5 degree slopes, one controller file."""

from __future__ import annotations

import math

import numpy as np
import pages
import pytest
from conftest import run_scenario

from biped_sim.studies.standing import line, row

pytestmark = (
    pytest.mark.slow
)  # the whole suite runs it; the quick tier (-m "not slow") leaves it out


@pytest.mark.parametrize("slope_deg", [0.0, 5.0, -5.0, 15.0, -15.0])
def test_biped_stands_still_for_30_s(slope_deg: float) -> None:
    """docs: one controller file stands still 30 s on flat ground, +-5 and +-15 degrees."""
    result = run_scenario("stand", slope_deg=slope_deg)
    s = result.summary
    assert result.outcome == "ok" and s.sim_s == pytest.approx(30.0, abs=0.01)
    assert s.controller == "stand"
    # The eight cells add up to the normal load W cos(slope) within 0.5 %.
    assert s.load_sum_n == pytest.approx(
        s.model["weight_n"] * math.cos(math.radians(slope_deg)), rel=0.005
    )
    # Still: the torso moved under 0.05 mm over the last 25 s (docs: 0.007 mm on +-5 degrees,
    # 0.024 on +-15), and the true CoP sits at P_d = 0 between the soles (docs: 1e-5 mm).
    assert s.torso_drift_mm < 0.05
    assert np.abs(s.final.cop_mm).max() < 1e-4
    # The torso ends 1.32 degree from the vertical on +-5 degrees, 3.91 on +-15 (+-0.05).
    tilt = {0.0: 0.0, 5.0: 1.32, 15.0: 3.91}[abs(slope_deg)]
    assert s.final.tilt_deg == pytest.approx(tilt, abs=0.05)
    if slope_deg >= 0.0:  # the claims page's standing table (sweeps/standing.toml)
        assert line(row(slope_deg, result)) in pages.block("standing").splitlines()


def test_the_posture_adapts_to_the_slope() -> None:
    """Eq. (24) finds the slope through the CoP: on +5 deg the body leans uphill relative to the
    soles, by about the slope, so the torso ends near the vertical (not square to the floor)."""
    flat = run_scenario("stand", seconds=10.0)
    up = run_scenario("stand", seconds=10.0, slope_deg=5.0)
    assert flat.summary.final.tilt_deg < 0.1
    assert up.summary.final.tilt_deg < 2.0  # square to the slope would be 5 deg


def test_same_scenario_and_seed_give_the_same_trajectory() -> None:
    a = run_scenario("stand", seconds=2.0, noise_n=1.0, seed=7)
    b = run_scenario("stand", seconds=2.0, noise_n=1.0, seed=7)
    c = run_scenario("stand", seconds=2.0, noise_n=1.0, seed=8)
    assert np.array_equal(a.series["qpos"], b.series["qpos"])
    assert np.array_equal(a.series["load"], b.series["load"])
    assert not np.array_equal(a.series["load"], c.series["load"])
