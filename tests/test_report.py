"""`biped-sim report` on a reduced plan: every figure and a summary with finite numbers; with a
controller of one's own, its walks without the ablation; a bad controller before any run."""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path
from typing import Any

import pytest

from biped_sim.cli import main
from biped_sim.studies import report
from biped_sim.studies.report import FIGURE_FILES, ReportPlan, write_report

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "cop_stepper.toml"

SMALL = ReportPlan(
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


@pytest.mark.slow
def test_report_writes_every_figure_and_a_summary_with_finite_numbers(tmp_path: Path) -> None:
    n = write_report(tmp_path, SMALL, workers=2)
    for name in FIGURE_FILES.values():
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    assert n["runs"] == 3 + 2 + 2
    assert [w["outcome"] for w in n["walks"]] == ["ok", "ok", "ok"]
    assert finite(n["walks"]) and finite(n["invariance"]) and finite(n["posture"])
    assert math.isfinite(n["walks"][1]["cop_ds_rms_mm"]) and n["walks"][1]["steps"] >= 3
    # the physics behind the numbers: eq. (15) within 0.3 deg, the RH verdicts reproduced
    assert all(abs(r["theta_deg"] - r["predicted_deg"]) < 0.3 for r in n["posture"])
    assert [(r["predicted"], r["settled"]) for r in n["rh"]] == [(True, True), (False, False)]
    md = (tmp_path / "report.md").read_text()
    for name in FIGURE_FILES.values():
        assert f"]({name})" in md
    assert "2 of 2 simulations agree" in md
    assert not re.search(r"\bnan\b|\binf\b", md, re.IGNORECASE)


@pytest.mark.slow
def test_a_controller_without_the_gravity_keys_walks_and_the_report_says_why_no_ablation(
    tmp_path: Path,
) -> None:
    plan = dataclasses.replace(
        SMALL, walk_s=3.0, posture_fx=(3.0,), posture_s=3.0, rh_fractions=(0.4,), rh_s=3.0
    )
    n = write_report(tmp_path, plan, workers=2, controller=str(EXAMPLE))
    assert n["runs"] == 3 + 1 + 1 and n["ablation"] == []  # the walks, one posture, one RH run
    assert [w["outcome"] for w in n["walks"]] == ["ok", "ok", "ok"]
    assert {w["sensing"] for w in n["walks"]} == {"no noise, filter off"}  # the file's filter
    md = (tmp_path / "report.md").read_text()
    assert f"| walks | `flat` at -5, +0, +5 deg, 3 s each, `{EXAMPLE}` |" in md
    assert (
        "The gravity ablation was not run: it sets the paper's gravity keys (gravity, "
        f"gravity_cop_cutoff_hz), and `{EXAMPLE}`, a `python` controller, has no gravity and no "
        "gravity_cop_cutoff_hz.\n" in md
    )
    # no P_d, no steps: Fig. 5 and Fig. 1 say why they are not drawn; the two-link ones are
    assert "Not drawn: the flat walk has no P_d" in md and "has no whole gait cycle" in md
    assert sorted(p.name for p in tmp_path.glob("*.png")) == [
        FIGURE_FILES["posture"],
        FIGURE_FILES["rh"],
    ]
    assert not re.search(r"\bnan\b|\binf\b", md, re.IGNORECASE)


@pytest.mark.parametrize(
    "argv, expected",
    [
        (
            ["report", "--controller", "nope.toml"],
            "nope.toml: no such controller file (expected a name in controllers/",
        ),
        (
            ["report", "--controller", "pendulum"],
            "controllers/pendulum.toml: type: expected 'stand' or 'walk' or 'python' for a biped",
        ),
        (
            ["sweep", "ablation", "--set", f"controller={EXAMPLE}", "--set", "seconds=1"],
            f"ablation.toml: variants.model: {EXAMPLE}: gravity: unknown key",
        ),
    ],
)
def test_a_bad_report_or_ablation_controller_is_one_line_and_exit_2_before_any_run(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    argv: list[str],
    expected: str,
) -> None:
    def started(*args: object) -> None:
        raise AssertionError("a run started")

    monkeypatch.setattr(report, "run_many", started)
    monkeypatch.setattr("biped_sim.sweeping.runner.run_each", started)
    assert main([*argv, "--out" if argv[0] == "report" else "--json", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("biped-sim: error: ") and expected in err, err
    assert len(err.splitlines()) == 1
    assert not (tmp_path / "r").exists()
