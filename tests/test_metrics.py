"""Walking metrics on synthetic series, and the README table tools."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from biped_sim.gait import Phase
from biped_sim.metrics import landings, swing_clearances, tracking
from biped_sim.sweeps import ablation_table, write_between_markers

D, L, R = Phase.DOUBLE_SUPPORT, Phase.LEFT_SUPPORT, Phase.RIGHT_SUPPORT


def test_landings_and_clearance_per_step() -> None:
    phase = np.array([D, D, L, L, L, D, D, R, R, D, L])
    clearance = np.zeros((len(phase), 2))
    clearance[2:5, 1] = [0.001, 0.012, 0.004]  # right foot swings during left support
    clearance[7:9, 0] = [0.009, 0.002]
    assert landings(phase).tolist() == [5, 9]
    assert swing_clearances(phase, clearance) == pytest.approx(
        [0.012, 0.009]
    )  # the last is cut off


@pytest.mark.parametrize("shift_ms", [-40, 0, 60])
def test_tracking_finds_the_cops_shift(shift_ms: int) -> None:
    t = np.arange(0, 4.0, 0.001)
    phase = np.full(len(t), D)
    p_d = 0.05 * np.sin(2 * np.pi * 0.5 * t)
    cop_y = 0.05 * np.sin(2 * np.pi * 0.5 * (t - shift_ms / 1000))  # lags P_d by shift_ms
    rms, lag = tracking(t, phase, cop_y, p_d)
    assert lag == pytest.approx(shift_ms / 1000, abs=0.0015)
    assert rms == pytest.approx(np.sqrt(np.mean((cop_y - p_d) ** 2)))


def test_readme_tables_are_replaced_between_markers(tmp_path: Path) -> None:
    readme = tmp_path / "README.md"
    readme.write_text("intro\n<!-- ablation:start -->\nold\n<!-- ablation:end -->\nrest\n")
    rows = [
        {
            "slope_deg": 5.0,
            "gravity": "model",
            "outcome": "fell",
            "fell_at_s": 1.3,
            "steps": 1,
            "distance_m": 0.1,
            "unmet": ["fell"],
        }
    ]
    table = ablation_table(rows, 60.0)
    assert "| +5 | model | fell at 1.3 s | 1 | 0.10 | not met: fell |" in table
    write_between_markers(readme, "ablation", table)
    text = readme.read_text()
    assert (
        "old" not in text and table in text and text.startswith("intro") and text.endswith("rest\n")
    )
    with pytest.raises(ValueError, match="markers"):
        write_between_markers(readme, "walks", table)
