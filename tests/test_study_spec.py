"""Study specs: the shipped convergence spec, one-line errors for a bad `[study]` or `--set`, and
a saved study that is not the spec's."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from biped_sim.cli import main
from biped_sim.errors import ConfigError
from biped_sim.paths import SWEEP_DIR
from biped_sim.studies.convergence import ConvergencePlan
from biped_sim.sweeping.study_spec import is_study, load_study, saved_study

ROOT = Path(__file__).resolve().parents[1]
SPEC = SWEEP_DIR / "convergence.toml"


def test_the_shipped_spec_is_the_saved_studys() -> None:
    """docs/convergence.json holds the runs of sweeps/convergence.toml as it is: `sweep
    convergence --out docs` judges it again rather than running it."""
    spec = load_study(SPEC)
    assert is_study(SPEC) and not is_study(SWEEP_DIR / "ablation.toml")
    assert isinstance(spec.plan, ConvergencePlan) and len(spec.plan.walks) == 13
    saved = saved_study(ROOT / "docs" / "convergence.json", spec)
    assert len(saved["rows"]) == 1 + 11 + 5  # the reference, the grid's others, stage two


@pytest.mark.parametrize(
    ("study", "sets", "message"),
    [
        ("walk_s = -1.0", {}, "study.walk_s: expected greater than 0 (got -1.0)"),
        ("walks = [{ name = 'x' }]", {}, "study.walks.0.scenario: missing (required)"),
        ("speed = 1.0", {}, "study.speed: unknown key"),
        ("", {"walk_s": "long"}, "--set: walk_s: expected a valid number"),
        ("", {"nope": 1.0}, "--set: nope: unknown key"),
    ],
)
def test_a_bad_study_is_one_line(tmp_path: Path, study: str, sets: dict, message: str) -> None:
    spec = tmp_path / "bad.toml"
    spec.write_text(f'base = "convergence"\n[study]\n{study}\n')
    with pytest.raises(ConfigError) as e:
        load_study(spec, sets)
    assert message in str(e.value) and "\n" not in str(e.value)


def test_a_saved_study_of_another_plan_is_refused(tmp_path: Path) -> None:
    spec = load_study(SPEC, {"walk_s": 10.0})
    saved = tmp_path / "convergence.json"
    saved.write_text((ROOT / "docs" / "convergence.json").read_text())
    with pytest.raises(ConfigError, match=r"convergence.json: plan: expected the runs of"):
        saved_study(saved, spec)
    saved.write_text(json.dumps({"rows": []}))
    with pytest.raises(ConfigError, match="expected a study written by"):
        saved_study(saved, spec)


@pytest.mark.parametrize("flag", ["--plot=x.png", "--samples=3", "--axes=a,b"])
def test_a_grid_flag_on_a_study_is_exit_2_before_any_run(
    tmp_path: Path, flag: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["sweep", "convergence", "--out", str(tmp_path), flag]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "expected none with convergence, a study spec" in err[0]
    assert not list(tmp_path.iterdir())
