"""The examples in the public functions' docstrings run as written (doctest), so that the API
reference's examples cannot go stale."""

from __future__ import annotations

import doctest
from pathlib import Path

import pydantic
import pytest

import biped_sim
from biped_sim import api
from biped_sim.control import registry


@pytest.mark.parametrize("module", [api, registry], ids=lambda m: m.__name__)
def test_the_docstrings_examples_run(module: object, tmp_path: Path) -> None:
    names = {"biped_sim": biped_sim, "pydantic": pydantic, "tmp": tmp_path}
    names["result"] = biped_sim.simulate(biped_sim.load_scenario("pendulum", seconds=2.0))
    failed, tried = doctest.testmod(module, extraglobs=names, optionflags=doctest.ELLIPSIS)
    assert tried and not failed


def test_every_public_function_has_an_example() -> None:
    for name in (
        "load_scenario",
        "load_controller",
        "simulate",
        "write_json",
        "write_rrd",
        "plot",
        "write_video",
        "register",
    ):
        assert ">>> " in (getattr(biped_sim, name).__doc__ or ""), name
