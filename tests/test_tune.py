"""biped-sim tune: bad specs before any trial, the scores, the pruning and ordering rules, and
the quick spec's study end to end (resumed, its best file the trial's settings, held-out cells
judged)."""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import optuna
import pages
import pytest
from conftest import Started, error
from optuna.trial import TrialState, create_trial

from biped_sim.cli import main
from biped_sim.paths import TUNE_DIR
from biped_sim.run_settings import load_settings
from biped_sim.scenario import Success
from biped_sim.sweeping.pool import run_many
from biped_sim.tune import study as tune_study
from biped_sim.tune import tuner
from biped_sim.tune.report import verdict
from biped_sim.tune.score import run_score
from biped_sim.tune.spec import Score, load_tune_spec
from biped_sim.tune.study import STORAGE, cell_order, prune_set

QUICK = (TUNE_DIR / "quick.toml").read_text()
GEARED = {"hardware.actuators": "geared", "hardware.latency_s": 0.002}


@pytest.fixture
def no_search(monkeypatch: pytest.MonkeyPatch) -> None:
    """Any trial fails the test: the error must come before the study opens."""

    def started(*args: object, **kwargs: object) -> None:
        raise Started

    monkeypatch.setattr(tuner, "open_study", started)


BAD = [
    (
        '"hips.swing_rad" = { float = [0.08, 0.14] }',
        '"hips.swing_rad" = { float = [0.14, 0.08] }',
        "space.hips.swing_rad: expected low < high (got [0.14, 0.08])",
    ),
    (
        '"hips.swing_rad" = { float = [0.08, 0.14] }',
        '"hips.swing_rad" = { float = [0.08, 0.14], int = [1, 2] }',
        "space.hips.swing_rad: expected exactly one of float, log, int, choice (got 2)",
    ),
    (
        '"hips.swing_rad" = { float = [0.08, 0.14] }',
        '"hips.swing_radius" = { float = [0.08, 0.14] }',
        "space.hips.swing_radius: ",
    ),
    (
        '"hips.swing_rad" = { float = [0.08, 0.14] }',
        '"hips.swing_rad" = { float = [0.08, 5.0] }',
        "space.hips.swing_rad: ",
    ),
    (
        '"hips.swing_rad" = { float = [0.08, 0.14] }',
        '"slope_deg" = { float = [0.0, 5.0] }',
        "space.slope_deg: expected a controller key, not a scenario's",
    ),
    ("set = { slope = 10.0 }", "set = { slope = 100.0 }", "cells.uphill 10: "),
    ("set = { slope = 10.0 }", "set = { slopes = 10.0 }", "cells.uphill 10: "),
    (
        'name = "downhill 10"',
        'name = "flat"',
        "cells: expected each cell's name once (got 'flat' twice)",
    ),
    ('sampler = "tpe"', 'sampler = "grid"', "sampler: "),
    ('controller = "walk"', 'controller = "nowhere"', ""),
    (
        "seed = 0",
        'seed = 0\nstart = [{ "hips.swing_rad" = 0.5 }]',
        "start.0.hips.swing_rad: expected a value in [0.08, 0.14] (got 0.5)",
    ),
    (
        "seed = 0",
        'seed = 0\nstart = [{ "hips.lift_rad" = 0.1 }]',
        "start.0.hips.lift_rad: expected a key of the space",
    ),
    (
        "set = { slope = 12.0, replica = 3 }",
        "set = { slope = 12.0 }",
        (
            "held_out.uphill 12: expected a seed or replica no cell uses (got seed 0, replica 0, "
            "as cell 'flat' has)"
        ),
    ),
]


def test_a_held_out_push_at_a_searched_instant_is_one_line(
    tmp_path: Path, no_search: None, capsys: pytest.CaptureFixture[str]
) -> None:
    push = ", push = [0.0, 1.0, 0.0] }"
    text = QUICK.replace("set = { slope = 10.0 }", "set = { slope = 10.0" + push)
    spec = tmp_path / "pushed.toml"
    spec.write_text(
        text.replace(
            "set = { slope = 12.0, replica = 3 }", "set = { slope = 12.0, replica = 3" + push
        )
    )
    assert error(capsys, ["tune", str(spec), "--trials", "1", "--out", str(tmp_path / "t")]) == (
        f"{spec}: held_out.uphill 12: expected a push instant no cell uses (got 1 s, as cell "
        "'uphill 10' has)"
    )


@pytest.mark.parametrize(("old", "new", "expected"), BAD)
def test_a_bad_spec_is_one_line_before_any_trial(
    tmp_path: Path,
    no_search: None,
    capsys: pytest.CaptureFixture[str],
    old: str,
    new: str,
    expected: str,
) -> None:
    assert old in QUICK
    spec = tmp_path / "bad.toml"
    spec.write_text(QUICK.replace(old, new, 1))
    said = error(capsys, ["tune", str(spec), "--trials", "2", "--out", str(tmp_path / "t")])
    assert said.startswith(f"{spec}") and expected in said, said
    assert not (tmp_path / "t").exists()


def test_bad_flags_are_one_line(
    tmp_path: Path, no_search: None, capsys: pytest.CaptureFixture[str]
) -> None:
    out = str(tmp_path / "t")
    assert error(capsys, ["tune", "quick", "--trials", "0", "--out", out]) == (
        "--trials: expected at least 1 (got 0)"
    )
    assert error(capsys, ["tune", "nospec", "--trials", "1", "--out", out]).startswith(
        "nospec: no such tune spec file (expected a name in tunes/: frontier, frontier_held, frontier_slope, quick; or a path)"
    )
    (tmp_path / "f").write_text("")
    said = error(capsys, ["tune", "quick", "--trials", "1", "--out", str(tmp_path / "f")])
    assert said.startswith("--out: expected a directory"), said


FIGURES = {
    "outcome": "ok",
    "success": True,
    "fell_at_s": None,
    "speed_mps": 0.05,
    "min_swing_clearance_mm": 10.0,
    "cop_ds_rms_mm": 25.0,
}


def test_a_run_scores_its_terms() -> None:
    success = Success(walk=True, min_speed_mps=0.04, min_clearance_mm=5.0)
    score = Score(met=1.0, survived=0.5, speed=0.25, clearance=0.1, cop_error=0.2)
    assert run_score(FIGURES, success, 10.0, score) == pytest.approx(
        1.0 + 0.5 + 0.25 * 0.25 + 0.1 * 1.0 - 0.2 * 0.5
    )
    missed = FIGURES | {"success": False, "speed_mps": 0.01}
    assert run_score(missed, success, 10.0, score) == pytest.approx(0.5 + 0.25 * -0.75 + 0.1 - 0.1)
    fell = FIGURES | {"outcome": "fell", "success": False, "fell_at_s": 2.5}
    assert run_score(fell, success, 10.0, score) == pytest.approx(0.5 * 0.25)


def trial(number: int, value: float | None, passed: dict[str, bool]) -> optuna.trial.FrozenTrial:
    state = TrialState.COMPLETE if value is not None else TrialState.PRUNED
    return create_trial(
        value=value,
        state=state,
        params={},
        distributions={},
        user_attrs={"passed": passed},
        intermediate_values={0: 0.0} if value is None else None,
    )


def test_cells_run_cheapest_and_most_often_failed_first_and_prune_on_what_the_best_pass() -> None:
    spec = load_tune_spec(TUNE_DIR / "quick.toml")
    names = [c.name for c in spec.cells]
    assert names == ["flat", "uphill 10", "downhill 10"]
    assert [c.name for c in cell_order(spec, [])] == names  # downhill: two runs, costs twice
    history = [
        trial(0, 1.0, {"flat": True, "uphill 10": False, "downhill 10": True}),
        trial(1, 2.0, {"flat": True, "uphill 10": True, "downhill 10": True}),
        trial(2, 0.5, {"flat": True, "uphill 10": False, "downhill 10": False}),
        trial(3, None, {"flat": False}),
    ]
    assert cell_order(spec, history)[0].name == "uphill 10"
    assert prune_set(spec, history[:2]) == frozenset()  # fewer than 3 complete trials
    assert prune_set(spec, history) == {"flat"}
    top1 = spec.__class__(
        **{**spec.__dict__, "pruning": spec.pruning.model_copy(update={"top": 1})}
    )
    assert prune_set(top1, history) == {"flat", "uphill 10", "downhill 10"}


def test_the_verdict_says_when_the_best_wins_only_on_its_training_cells() -> None:
    training = {
        "best": {"passed": 3, "of": 3, "score": 1.5},
        "base": {"passed": 1, "of": 3, "score": 0.8},
    }
    held = {
        "best": {"passed": 1, "of": 3, "score": 0.7},
        "base": {"passed": 2, "of": 3, "score": 0.9},
    }
    assert verdict(training, held).startswith("The best file wins only on its training cells")
    held["best"] |= {"score": 1.2, "passed": 3}
    assert verdict(training, held).startswith("Held out, the best file scores 1.200")


def summary(out: Path) -> dict[str, Any]:
    return json.loads((out / "summary.json").read_text())


@pytest.mark.slow
def test_the_quick_study_runs_resumes_and_writes_its_best_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "study"
    assert (
        main(["tune", "quick", "--trials", "4", "--out", str(out), "--workers", "2", "--quiet"])
        == 0
    )
    first = summary(out)
    assert first["trials"] == 4 and first["failed"] == 0
    assert first["base_params"] == {"hips.swing_rad": 0.1, "double_support.duration_s": 0.8}
    assert first["best_value"] >= first["base_value"]  # the base is trial 0
    assert set(first["held_out"]) == {"best", "base"}
    assert first["targets"] == ["flat", "uphill 10", "downhill 10"]  # a cell its own target
    front = [set(p["held"]) for p in first["pareto"]]
    assert front and not any(a < b for a in front for b in front)
    assert set(first["targets_held"]["best"]) in front or any(
        set(first["targets_held"]["best"]) < f for f in front
    )
    for name in ("best.toml", "report.md", "history.png", "slices.png", STORAGE):
        assert (out / name).is_file(), name
    report = (out / "report.md").read_text()
    assert "## Training cells" in report and "## Held-out cells" in report
    # the best file is the base with the best trial's keys
    _, best, _, _ = load_settings("flat", {}, str(out / "best.toml"))
    _, expected, _, _ = load_settings("flat", first["best_params"], "walk")
    assert best == expected
    assert (
        main(["tune", "quick", "--trials", "2", "--out", str(out), "--workers", "2", "--quiet"])
        == 0
    )
    again = summary(out)
    assert again["trials"] == 6
    study = optuna.load_study(study_name="tune", storage=tune_study.storage(out))
    params = [tuple(t.params.values()) for t in study.trials]
    assert len(set(params)) == len(params)  # the resumed sampler drew anew
    other = tmp_path / "other.toml"
    other.write_text(QUICK.replace("[0.5, 1.0]", "[0.6, 1.0]"))
    capsys.readouterr()
    assert error(capsys, ["tune", str(other), "--trials", "1", "--out", str(out)]) == (
        f"--out: expected a study of other.toml (it holds another spec's) (got '{out}')"
    )


@pytest.mark.slow
def test_one_worker_gives_the_same_trials(tmp_path: Path) -> None:
    values = []
    for name in ("a", "b"):
        main(
            [
                "tune",
                "quick",
                "--trials",
                "3",
                "--out",
                str(tmp_path / name),
                "--workers",
                "1",
                "--quiet",
            ]
        )
        study = optuna.load_study(study_name="tune", storage=tune_study.storage(tmp_path / name))
        values.append([(t.params, t.value, t.state) for t in study.trials])
    assert values[0] == values[1]


@pytest.mark.slow
def test_ctrl_c_keeps_the_finished_trials(tmp_path: Path) -> None:
    out = tmp_path / "study"
    argv = [
        sys.executable,
        "-m",
        "biped_sim.cli",
        "tune",
        "quick",
        "--trials",
        "50",
        "--out",
        str(out),
        "--workers",
        "1",
        "--quiet",
    ]
    proc = subprocess.Popen(argv, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        log = out / STORAGE
        if log.is_file() and len(re.findall(r'"state":[12][,}]', log.read_text())) >= 2:
            break
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "finished trials kept in" in err and "(the same command resumes)" in err
    kept = summary(out)
    assert kept["trials"] >= 2 and kept["held_out"] == {}
    study = optuna.load_study(study_name="tune", storage=tune_study.storage(out))
    assert all(t.state != TrialState.RUNNING for t in study.trials)


@pytest.mark.slow
def test_a_dask_cluster_runs_the_same_trials(tmp_path: Path) -> None:
    """One trial at a time on a Dask cluster (here threads in this process) draws and scores
    what one local worker does."""
    from dask.distributed import LocalCluster

    spec = load_tune_spec(TUNE_DIR / "quick.toml")
    local = tuner.tune(spec, tmp_path / "local", 2, workers=1, progress=False)
    with LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        remote = tuner.tune(
            spec, tmp_path / "dask", 2, scheduler=cluster.scheduler_address, progress=False
        )
    keys = ("trials", "best_value", "best_params", "training", "held_out")
    assert {k: remote[k] for k in keys} == {k: local[k] for k in keys}


def test_the_best_file_is_the_base_with_the_trials_keys_nested_tables_too(tmp_path: Path) -> None:
    from optuna.distributions import FloatDistribution

    from biped_sim.tune.report import best_toml

    spec = load_tune_spec(TUNE_DIR / "frontier.toml")
    params = {"sagittal.balance.kf": -20.5, "hips.swing_rad": 0.125, "filter.cutoff_hz": 12.0}
    frozen = create_trial(
        value=1.0,
        params=params,
        distributions={k: FloatDistribution(-100.0, 100.0) for k in params},
    )
    (tmp_path / "best.toml").write_text(best_toml(spec, frozen, tmp_path))
    _, best, _, _ = load_settings("flat", {}, str(tmp_path / "best.toml"))
    _, expected, _, _ = load_settings("flat", params, "walk_grip")
    assert best == expected and best.sagittal.balance.kp == 50.0  # the base's, kept


def test_start_trials_run_after_the_base(tmp_path: Path) -> None:
    spec_path = tmp_path / "started.toml"
    spec_path.write_text(
        QUICK.replace("seed = 0", 'seed = 0\nstart = [{ "hips.swing_rad" = 0.12 }]')
    )
    spec = load_tune_spec(spec_path)
    assert spec.start == ({"hips.swing_rad": 0.12, "double_support.duration_s": 0.8},)
    study = tune_study.open_study(spec, tmp_path / "study")
    waiting = study.get_trials(states=(TrialState.WAITING,))
    assert [t.system_attrs["fixed_params"] for t in waiting] == [spec.base, spec.start[0]]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("sets", "printed"),
    [({}, 0), (GEARED, 1)],  # the page's first tune command, and its second
)
def test_walk_tuned_on_the_frontiers_held_out_cells(sets: dict[str, Any], printed: int) -> None:
    """docs, frontier (walk_tuned on held-out cells): walk_tuned's held-out cells that pass, on
    the ideal robot and on the geared drives, as the page's tune commands print them."""
    spec = load_tune_spec(TUNE_DIR / "frontier_held.toml", sets)
    text = pages.page_of("frontier-summary").read_text()
    counted = int(re.findall(r"\((\d+)/20 passed against", text)[printed])
    jobs = [job for cell in spec.held_out for job in cell.jobs]
    results = iter(run_many(jobs, None))
    passed = [all(next(results).success for _ in cell.jobs) for cell in spec.held_out]
    assert sum(passed) == counted, [c.name for c, p in zip(spec.held_out, passed) if not p]
