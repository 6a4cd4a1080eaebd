"""Load cells to CoP, noise and filter; the observation holds only what the robot sensed."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from biped_sim.sim.sensing import LoadCellNoise, LowPass, Observation, butterworth2, cop, cop_1d


def test_cop_1d_is_eq23() -> None:
    assert cop_1d(10.0, 10.0, 0.08) == 0.0
    assert cop_1d(0.0, 20.0, 0.08) == pytest.approx(0.08)  # all on the toe
    assert cop_1d(15.0, 5.0, 0.08) == pytest.approx(-0.04)
    assert cop_1d(0.0, 0.0, 0.08) == 0.0


def test_cop_of_corner_cells_is_the_weighted_mean() -> None:
    points = np.array([[0.07, 0.055], [0.07, -0.055], [-0.07, 0.055], [-0.07, -0.055]])
    assert cop(np.full(4, 10.0), points) == pytest.approx([0.0, 0.0])
    assert cop(np.array([10.0, 10.0, 0.0, 0.0]), points) == pytest.approx([0.07, 0.0])
    assert cop(np.array([3.0, 1.0, 3.0, 1.0]), points) == pytest.approx([0.0, 0.0275])


def test_noise_is_seeded_and_has_the_stated_std() -> None:
    a, b = LoadCellNoise(1.0, 8, seed=3), LoadCellNoise(1.0, 8, seed=3)
    xs = np.array([a(np.zeros(8)) for _ in range(4000)])
    assert np.array_equal(xs[0], b(np.zeros(8)))
    assert xs.std() == pytest.approx(1.0, rel=0.05)
    assert abs(xs.mean()) < 0.05


def test_lowpass_passes_dc_and_attenuates_above_cutoff() -> None:
    rate = 1000.0
    t = np.arange(4000) / rate
    lp_slow, lp_fast = LowPass(10.0, rate, 1), LowPass(10.0, rate, 1)
    slow = np.array([lp_slow(np.array([5.0 + np.sin(2 * np.pi * 1.0 * ti)]))[0] for ti in t])
    fast = np.array([lp_fast(np.array([5.0 + np.sin(2 * np.pi * 100.0 * ti)]))[0] for ti in t])
    assert slow[0] == pytest.approx(5.0)  # starts in steady state
    assert np.ptp(slow[2000:]) == pytest.approx(2.0, rel=0.05)  # 1 Hz: passed
    assert np.ptp(fast[2000:]) < 0.03  # 100 Hz: -40 dB/decade from 10 Hz
    assert fast[2000:].mean() == pytest.approx(5.0, abs=0.01)
    assert LowPass(0.0, rate, 3)(np.array([1.0, 2.0, 3.0])) == pytest.approx([1.0, 2.0, 3.0])


def test_observation_holds_only_encoders_load_cells_and_time() -> None:
    assert [f.name for f in dataclasses.fields(Observation)] == ["time", "q", "qd", "load"]


@pytest.mark.parametrize("cutoff_hz", [0.5, 10.0, 25.0, 200.0])
def test_lowpass_is_scipys_butterworth_run_by_sosfilt(cutoff_hz: float) -> None:
    """The closed-form design equals `scipy.signal.butter`, and the streaming filter equals
    `sosfilt` started in `sosfilt_zi`'s steady state, to rounding."""
    signal = pytest.importorskip("scipy.signal")
    sos = signal.butter(2, cutoff_hz, fs=1000.0, output="sos")[0]
    b, a = butterworth2(cutoff_hz, 1000.0)
    assert b + a == pytest.approx(tuple(sos), rel=1e-13, abs=1e-16)
    x = 20.0 + np.random.default_rng(0).normal(0.0, 5.0, (4000, 8))
    lp = LowPass(cutoff_hz, 1000.0, 8)
    ours = np.array([lp(row) for row in x])
    zi = signal.sosfilt_zi(sos[None, :])[:, :, None] * x[0]
    theirs, _ = signal.sosfilt(sos[None, :], x, axis=0, zi=zi)
    assert np.abs(ours - theirs).max() < 1e-9 * np.abs(theirs).max()
