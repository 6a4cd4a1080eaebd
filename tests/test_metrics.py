"""Walking metrics on synthetic series, and the README table tools."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from biped_sim.markers import write_between_markers, write_row
from biped_sim.robots.biped import DOUBLE, LEFT_SUPPORT, RIGHT_SUPPORT
from biped_sim.robots.biped.metrics import (
    flights,
    frame_sole,
    on_floor,
    slip,
    support,
    tracking,
)
from biped_sim.studies.ablation import ablation_table

DT = 0.001


def _loads(left: list[int], right: list[int]) -> np.ndarray:
    """(n, 8) true cells: 10 N on each cell of a sole where its flag is 1, 0 N where 0."""
    n = len(left)
    loads = np.zeros((n, 8))
    loads[:, :4] = 10.0 * np.array(left)[:, None]
    loads[:, 4:] = 10.0 * np.array(right)[:, None]
    return loads


def test_steps_are_touchdowns_of_the_true_soles_and_bounces_are_not() -> None:
    """A flight of 0.2 s of the right sole, then of the left; a 10 ms bounce of the right sole
    after landing; a flight cut off by the end of the run."""
    on = [1] * 100
    left = on * 4 + [0] * 200 + on + [0] * 30
    right = on + [0] * 200 + [1] * 20 + [0] * 10 + [1] * 400
    floor = on_floor(_loads(left, right), DT)
    got = flights(floor, DT)
    assert got == [(1, 100, 300), (0, 400, 600), (0, 700, 730)]
    assert floor[320:330, 1].all()  # the bounce is not a flight
    assert support(floor)[[50, 150, 450]].tolist() == [DOUBLE, LEFT_SUPPORT, RIGHT_SUPPORT]
    # The judged frame: the support sole in single support, the next sole to lift (the one the
    # CoP leaves) in double support.
    frame = frame_sole(floor, DT)
    assert frame[[50, 150, 350, 450, 650, 720]].tolist() == [1, 0, 0, 1, 0, 1]


def test_a_sole_that_never_leaves_the_floor_takes_no_step() -> None:
    floor = on_floor(_loads([1] * 500, [1] * 250 + [0] * 20 + [1] * 230), DT)  # a 20 ms lift
    assert flights(floor, DT) == [] and (support(floor) == DOUBLE).all()


def test_slip_is_the_furthest_a_sole_slides_while_on_the_floor() -> None:
    """The left sole slides 3 mm along x in its first stance, flies 0.2 s and lands 100 mm
    further (a step, not a slip), then slides 4 mm sideways; the right sole stays put."""
    floor = on_floor(_loads([1] * 100 + [0] * 200 + [1] * 100, [1] * 400), DT)
    soles = np.zeros((400, 2, 3))
    soles[:100, 0, 0] = np.linspace(0.0, 0.003, 100)
    soles[100:, 0, 0] = 0.1
    soles[300:, 0, 1] = np.linspace(0.0, 0.004, 100)
    assert slip(floor, soles) == pytest.approx(0.004)


@pytest.mark.parametrize("shift_ms", [-40, 0, 60])
def test_tracking_times_the_cops_halfway_crossing(shift_ms: int) -> None:
    """Two double supports, P_d a ramp to the new sole's centre (+-140 mm); the CoP the same ramp
    shifted by `shift_ms`, with an impact spike across halfway at touchdown that must not count;
    P_d's sole changes in the second's last rows (the controller's single support)."""
    t = np.arange(0, 2.0, DT)
    double = (t < 0.8) | ((t >= 1.0) & (t < 1.8))
    new_sole = np.where(t < 0.9, 0.14, -0.14)
    ramp = np.clip((t % 1.0 - 0.1) / 0.6, 0.0, 1.0)
    p_d = new_sole * ramp
    cop_y = new_sole * np.clip((t % 1.0 - 0.1 - shift_ms / 1000) / 0.6, 0.0, 1.0)
    cop_y[[0, 1000]] = new_sole[[0, 1000]]  # the landing's impact
    sole = np.where((t >= 1.75) & (t < 1.8), 1, 0)
    rms, lag = tracking(t, double, cop_y, p_d, new_sole, sole)
    assert lag == pytest.approx(shift_ms / 1000, abs=1.5 * DT)
    assert rms == pytest.approx(np.sqrt(np.mean((cop_y - p_d)[double] ** 2)))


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


def test_a_row_replaces_its_own_and_joins_the_others(tmp_path: Path) -> None:
    page = tmp_path / "page.md"
    page.write_text("intro\n<!-- bench:start -->\n<!-- bench:end -->\n")
    head = ["Caption.", "", "| scenario | x |", "|---|---|"]
    for row in ("| flat | 1 |", "| uphill | 2 |", "| flat | 3 |"):
        write_row(page, "bench", head, row)
    body = "\n".join([*head, "| flat | 3 |", "| uphill | 2 |"])
    assert page.read_text() == f"intro\n<!-- bench:start -->\n{body}\n<!-- bench:end -->\n"
