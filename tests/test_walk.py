"""Walking behaviour beyond the docs' tables (tests/test_readme.py holds those): noise without
the filter, determinism."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import run_scenario


@pytest.mark.slow
def test_noise_without_the_filter_makes_it_fall() -> None:
    """The paper: "the robot still sometimes fell over because of high-frequency noise in the
    load cell signals"; the same 1 N noise with the 25 Hz filter off. docs: on flat ground
    seeds 1-8 all fall within 30 s, at 2.1-13.6 s (band: 1.6-14.1 s)."""
    runs = [
        run_scenario("flat", noise_n=1.0, seed=seed, filter__cutoff_hz=0.0, seconds=30.0)
        for seed in range(1, 9)
    ]
    assert all(r.outcome == "fell" for r in runs), [r.outcome for r in runs]
    times = [r.fell_at_s for r in runs]
    assert 1.6 <= min(times) and max(times) <= 14.1, times


def test_same_scenario_and_seed_give_the_same_walk() -> None:
    a = run_scenario("uphill_5deg", seconds=4.0, noise_n=1.0, seed=3)
    b = run_scenario("uphill_5deg", seconds=4.0, noise_n=1.0, seed=3)
    assert np.array_equal(a.series["qpos"], b.series["qpos"])
    assert np.array_equal(a.series["phase"], b.series["phase"])
