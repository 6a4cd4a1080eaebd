"""The typed run summary: each robot's judge extends `Summary`; what a results file, a table and
the JSON hold are its fields, named once."""

from __future__ import annotations

import dataclasses
import json

import pytest

from biped_sim.api import load_scenario, simulate
from biped_sim.robots import ROBOTS, robot_judge
from biped_sim.robots.biped.judge import BipedSummary
from biped_sim.robots.biped.metrics import TRANSIENTS
from biped_sim.robots.pendulum.judge import PendulumSummary
from biped_sim.sim.summary import Summary
from biped_sim.studies.walks import WALK_KEYS
from biped_sim.sweeping.registry import ANALYSES
from biped_sim.sweeping.results_file import SUMMARY_COLUMNS

KINDS = (BipedSummary, PendulumSummary)


def names(kind: type) -> set[str]:
    return {f.name for f in dataclasses.fields(kind)}


def test_every_robots_judge_extends_the_summary() -> None:
    for name in ROBOTS:
        summary = simulate(load_scenario(name if name == "pendulum" else "flat", seconds=0.05))
        assert isinstance(summary.summary, Summary), name
        assert type(summary.summary).__module__ == robot_judge(name).__name__


def test_every_list_of_summary_columns_names_summary_fields() -> None:
    """The dataclasses are the one source: a results file's columns, the walks table's, the
    analyses' own, and the transients' are each a selection of their fields."""
    fields = set().union(*(names(k) for k in KINDS))
    assert set(SUMMARY_COLUMNS) - fields == {"error"}  # a run that raised has no summary
    assert set(WALK_KEYS) <= names(BipedSummary)
    for analysis in ANALYSES.values():
        assert set(analysis.figures) <= fields, analysis
    assert set(TRANSIENTS) <= names(BipedSummary)


def test_the_summary_is_json_and_get_is_none_for_another_robots_field() -> None:
    s = simulate(load_scenario("pendulum", seconds=0.05)).summary
    data = s.as_dict()
    assert list(data) == [f.name for f in dataclasses.fields(s)]
    assert set(data["final"]) == {"theta_deg", "ankle_torque_nm", "cop_mm"}
    json.dumps(data)
    assert s.get("steps") is None and s.get("settling_s") == s.settling_s
    assert s.get("steps", 0) == 0 and s.get("settling_s", 0) == s.settling_s  # a mapping's get
    assert s.get("report") is None  # a method is not a field
    assert list(s) == list(data) and len(s) == len(data) and "settling_s" in s  # a mapping
    assert s["outcome"] == "ok" and "steps" not in s
    with pytest.raises(KeyError):
        s["steps"]
