"""Shared helpers: load a scenario with overrides and run it; a command's one-line error."""

from __future__ import annotations

from typing import Any

import pytest

import biped_sim.studies  # noqa: F401  (every analysis and study registered, as in the CLI)
from biped_sim.cli import main
from biped_sim.sim.model import PendulumParams, load_scene
from biped_sim.sim.run import RunResult
from biped_sim.sweeping.pool import run_job


def run_scenario(name: str, controller: str | None = None, **overrides: Any) -> RunResult:
    """Run a scenario file with dotted-key overrides (`balance__kf` for `balance.kf`)."""
    return run_job((name, {k.replace("__", "."): v for k, v in overrides.items()}, controller))


@pytest.fixture(scope="session")
def pendulum_params() -> PendulumParams:
    return PendulumParams.from_model(load_scene("pendulum"))


class Started(Exception):
    """Long work began (a test's stand-in for it raised this)."""


def error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    """The one line `biped-sim argv` prints on stderr, asserting exit 2 and nothing on stdout."""
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1, err
    return err.removeprefix("biped-sim: error: ").removesuffix("\n")
