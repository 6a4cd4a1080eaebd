"""`biped-sim report` on a reduced plan: every figure and a summary with finite numbers."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

from biped_sim.experiments.report import FIGURES, Plan, write_report

SMALL = Plan(
    walk_s=6.0,
    gravity=("model",),
    fig5_window_s=(2.0, 6.0),
    cycle_skip_s=0.0,
    posture_fx=(-4.0, 3.0),
    posture_fz=(0.0,),
    posture_s=8.0,
    rh_kp=(10.0,),
    rh_fractions=(0.4, 1.6),
    rh_s=8.0,
)
"""Short walks on the three grounds, two posture runs and two RH runs."""


def finite(numbers: Any) -> bool:
    """Whether every float in a nest of dicts, lists and tuples is finite."""
    if isinstance(numbers, dict):
        return all(finite(v) for v in numbers.values())
    if isinstance(numbers, list | tuple):
        return all(finite(v) for v in numbers)
    return not isinstance(numbers, float) or math.isfinite(numbers)


def test_report_writes_every_figure_and_a_summary_with_finite_numbers(tmp_path: Path) -> None:
    n = write_report(tmp_path, SMALL, workers=2)
    for name in FIGURES.values():
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    assert n["runs"] == 3 + 2 + 2
    assert [w["outcome"] for w in n["walks"]] == ["ok", "ok", "ok"]
    assert finite(n["walks"]) and finite(n["invariance"]) and finite(n["posture"])
    assert math.isfinite(n["walks"][1]["cop_ds_rms_mm"]) and n["walks"][1]["steps"] >= 3
    # the physics behind the numbers: eq. (15) within 0.3 deg, the RH verdicts reproduced
    assert all(abs(r["theta_deg"] - r["predicted_deg"]) < 0.3 for r in n["posture"])
    assert [(r["predicted"], r["settled"]) for r in n["rh"]] == [(True, True), (False, False)]
    md = (tmp_path / "report.md").read_text()
    for name in FIGURES.values():
        assert f"]({name})" in md
    assert "2 of 2 simulations agree" in md
    assert not re.search(r"\bnan\b|\binf\b", md, re.IGNORECASE)
