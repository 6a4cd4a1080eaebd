"""Named analyses: every one serves a shipped spec, a spec names only those, a name is added
once, and an analysis that the runs cannot give is one line and exit 1, the runs kept."""

from __future__ import annotations

from pathlib import Path

import pytest

from biped_sim.cli import main
from biped_sim.errors import ConfigError
from biped_sim.paths import SWEEP_DIR
from biped_sim.sweeping.registry import ANALYSES, STUDIES, Analysis, Registry
from biped_sim.sweeping.spec_file import load_spec
from biped_sim.sweeping.study_spec import is_study, load_study


def test_every_analysis_serves_a_shipped_spec() -> None:
    specs = SWEEP_DIR.glob("*.toml")
    named = {(load_study(p) if is_study(p) else load_spec(p)).analysis for p in specs}
    assert {*ANALYSES, *STUDIES} <= named


def test_a_spec_names_a_known_analysis(tmp_path: Path) -> None:
    spec = tmp_path / "s.toml"
    spec.write_text('scenario = "pendulum"\nanalysis = "nope"\n[grid]\n"balance.kp" = [5.0]\n')
    with pytest.raises(
        ConfigError,
        match="analysis: expected one of ablation, attribution, contacts, convergence, ",
    ):
        load_spec(spec)


def test_a_name_is_added_once() -> None:
    registry: Registry[Analysis] = Registry()
    analysis = registry.add("mine", ANALYSES["walks"])
    assert dict(registry) == {"mine": analysis}
    with pytest.raises(ValueError, match="'mine' is registered already"):
        registry.add("mine", analysis)


def test_an_analysis_the_runs_cannot_give_is_one_line_and_keeps_the_runs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """0.5 s walks have no whole gait cycle for Fig. 1's profiles."""
    argv = ["sweep", "invariance", "--set", "seconds=0.5", "--out", str(tmp_path), "--quiet"]
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no whole gait cycle to compare" in err, err
    assert len((tmp_path / "invariance.csv").read_text().splitlines()) == 1 + 3
