"""The reference of a run's result: every series a shipped run records, and every field of its
summary, has its meaning in the code (the reference page's tables are made from it)."""

from __future__ import annotations

import dataclasses
import inspect
import re

import pytest

import biped_sim
from biped_sim.robots.biped.judge import BipedSummary
from biped_sim.robots.biped.judge import Final as BipedFinal
from biped_sim.robots.pendulum.judge import Final as PendulumFinal
from biped_sim.robots.pendulum.judge import PendulumSummary
from biped_sim.series_reference import controller_series, robot_series, shipped_types
from biped_sim.sim.summary import Summary


@pytest.mark.parametrize(
    "scenario, controller", [("flat", "walk"), ("stand", "stand"), ("pendulum", "pendulum")]
)
def test_every_recorded_series_has_a_meaning(scenario: str, controller: str) -> None:
    result = biped_sim.simulate(
        biped_sim.load_scenario(scenario, seconds=0.05), biped_sim.load_controller(controller)
    )
    settings = result.settings
    assert settings is not None
    documented = robot_series(settings.model) | controller_series(controller)
    assert set(result.series) == set(documented)
    assert all(meaning.strip() for meaning in documented.values())
    assert set(shipped_types()) == {"walk", "stand", "pendulum"}


@pytest.mark.parametrize(
    "cls", [Summary, BipedSummary, BipedFinal, PendulumSummary, PendulumFinal], ids=repr
)
def test_every_summary_field_has_a_doc_comment(cls: type) -> None:
    """Each field its class declares is preceded by a `#:` comment, which autodoc shows."""
    source = inspect.getsource(cls)
    own = [
        f.name
        for f in dataclasses.fields(cls)
        if re.search(rf"^    {f.name}: ", source, re.MULTILINE)
    ]
    assert own
    for name in own:
        assert re.search(rf"^    #: \S.*\n    {name}: ", source, re.MULTILINE), name
