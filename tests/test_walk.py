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


def test_the_swing_takes_its_time_from_the_lean_the_posture_finds() -> None:
    """`hips.swing_slope_s_per_rad`: the torso's lean on the support soles, from the motor
    encoders, low-passed; the swing's duration moves by the key times it, within its range; off,
    the laws are the file's."""
    import biped_sim
    from biped_sim.control.walk import controller as walk
    from biped_sim.control.walk.joints import U_PITCH, U_SWING
    from biped_sim.control.walk.slope import SWING_S_RANGE, lean_of, swung
    from biped_sim.sim.plant import describe

    settings = biped_sim.load_controller("walk_grip", {"hips.swing_slope_s_per_rad": -0.2})
    balance = walk.WalkBalance(settings)
    balance.reset(describe("biped", settings.rate_hz))
    state = balance.state
    assert state.gait.swing_slope_s_per_rad == -0.2
    q = np.zeros(6)
    q[U_SWING], q[U_PITCH[0]], q[U_PITCH[1]] = 0.1, -0.3, -0.1
    assert lean_of(q, True, 0) == pytest.approx(0.2)  # -(0.1 - 0.3 + -0.1 - 0.1) / 2
    assert lean_of(q, False, 1) == pytest.approx(0.2)  # -(-0.1 - 0.1): the right sole's
    nominal = settings.hips.swing_s
    assert swung(state.laws, 0.2, -0.2)[2][1] == pytest.approx(nominal - 0.2 * 0.2)
    assert swung(state.laws, np.nan, -0.2)[2][1] == nominal  # no lean yet
    assert swung(state.laws, 10.0, -0.2)[2][1] == pytest.approx(SWING_S_RANGE[0] * nominal)
    off = walk.WalkBalance(biped_sim.load_controller("walk_grip"))
    off.reset(describe("biped", settings.rate_hz))
    assert off.state.gait.swing_slope_s_per_rad == 0.0
