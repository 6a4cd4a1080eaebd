"""The benchmarks run: the control period's profile on a short walk, the environment's steps, the
samplers' search of a tune spec (their numbers are read by a person, not held)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def _load(name: str) -> object:
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def test_the_period_profile_times_every_part() -> None:
    bench = _load("period_profile")
    bench.use_c_clock()  # type: ignore[attr-defined]
    p = bench.profile("flat", 0.2, {})  # type: ignore[attr-defined]
    assert p["periods"] == 200 and p["substeps"] == 2
    assert set(p["per_period_us"]) == {"observe", "control", "act", "record", "mj_step", "judge"}
    assert 0.0 < p["mujoco_per_period_us"]["step"] < p["per_period_us"]["mj_step"]
    assert p["iterations"]["double"]["steps"] == 400  # 0.2 s: double support only
    assert "us a period" in bench.report(p, markdown=True)  # type: ignore[attr-defined]


def test_the_environment_benchmark_measures_its_physics() -> None:
    pytest.importorskip("gymnasium", reason="the gym extra: pip install -e '.[gym]'")
    bench = _load("env_steps")
    m = bench.measure(0.3, "flat")  # type: ignore[attr-defined]
    assert m.keys() == {
        "steps_per_s",
        "physics_steps_per_s",
        "over_physics",
        "own_steps_per_s",
        "own_over_physics",
    }
    assert 1.0 < m["own_over_physics"] and 1.0 < m["over_physics"]


def test_the_compiled_periods_profile_splits_the_run() -> None:
    bench = _load("period_profile")
    p = bench.compiled_profile("flat", 0.2, {})  # type: ignore[attr-defined]
    per, mj = p["per_period_us"], p["mujoco_per_period_us"]
    assert p["periods"] == 200 and set(per) == {"set-up", "compiled periods", "the truth's series"}
    assert 0.0 < mj["step"] < per["compiled periods"]
    assert p["replayed"]["same_physics"]  # the walk's torques replayed: the same physics
    assert "the controller's step" in bench.compiled_report(p, markdown=True)  # type: ignore[attr-defined]


def test_the_sampler_benchmark_searches_the_quick_spec() -> None:
    bench = _load("tune_samplers")
    from biped_sim.paths import TUNE_DIR
    from biped_sim.tune.spec import load_tune_spec

    spec = load_tune_spec(TUNE_DIR / "quick.toml")
    found = bench.searched(spec, bench.SAMPLERS["random"](seed=0), 2)  # type: ignore[attr-defined]
    assert len(found["best"]) == 2 and found["best"][1] >= found["best"][0]
    assert found["runs"] >= 4  # the base's four runs at least
