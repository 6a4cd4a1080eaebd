"""Claim 5's baseline (docs/results/figures.md, Fig. 1): walk.toml's flat-ground walk replayed
blind (controllers/replay.toml), its invariance table and its walks held by their runs."""

from __future__ import annotations

import re

import numpy as np
import pages
import pytest

import biped_sim
from biped_sim.sim.plant import describe
from biped_sim.sim.sensing import Observation
from biped_sim.studies.invariance import invariance
from biped_sim.studies.replay import Replay
from biped_sim.sweeping.pool import run_many

SLOPES = (-5.0, 0.0, 5.0)


def test_the_replay_reads_no_load_cell_and_plays_the_walk_back() -> None:
    """Its torque is the recorded one where the encoders read the recorded angles, whatever the
    cells carry; off them, the PD pulls toward them."""
    replay = Replay(seconds=1.0)
    replay.reset(describe("biped", 1000.0))
    k = 500
    at = Observation(k * replay.dt, replay.q[k], replay.qd[k], np.zeros(8))
    loaded = Observation(k * replay.dt, replay.q[k], replay.qd[k], np.full(8, 9.0))
    assert np.array_equal(replay.step(at), replay.step(loaded))
    assert np.allclose(replay.step(at), np.clip(replay.u[k], -replay.limits, replay.limits))
    off = Observation(k * replay.dt, replay.q[k] - 0.01, replay.qd[k], np.zeros(8))
    assert np.all(replay.step(off) - replay.step(at) >= 0.0)


@pytest.fixture(scope="module")
def replays() -> dict[float, biped_sim.RunResult]:
    jobs = [("flat", {"slope_deg": s, "seconds": 60.0}, "replay") for s in SLOPES]
    return dict(zip(SLOPES, run_many(jobs, None), strict=True))


@pytest.mark.slow
def test_the_replay_table_holds(replays: dict[float, biped_sim.RunResult]) -> None:
    """The invariance_replay table from its three runs: the CoP's +-1 mm, the joints' +-0.2
    degree (the invariance table's bands)."""
    out = invariance(replays)
    lines = pages.block("invariance_replay").strip().splitlines()[2:4]  # the grounds' follow
    names = list(out["range_flat"])
    for line, key in zip(lines, ("rms_vs_flat_-5", "rms_vs_flat_+5"), strict=True):
        cells = [c.strip() for c in line.strip("|").split("|")]
        for cell, name in zip(cells[1:], names, strict=True):
            band = 1.0 if name.endswith("_mm") else 0.2
            assert abs(out[key][name] - float(cell.split()[0])) <= band, (cells[0], name)


@pytest.mark.slow
def test_the_replay_walks_every_ground(replays: dict[float, biped_sim.RunResult]) -> None:
    """The page's steps (+-2) and distances (within 5 %): the replay meets the criterion on -5, 0
    and +5 degrees."""
    said = re.search(
        r"\((\d+) steps; ([\d.]+), ([\d.]+) and ([\d.]+) m on -5, 0 and \+5",
        " ".join(pages.text().split()),
    )
    assert said, "the page's sentence on the replay's walks"
    steps, *distances = (float(x) for x in said.groups())
    for slope, distance in zip(SLOPES, distances, strict=True):
        s = replays[slope].summary
        assert s.success and abs(s.steps - steps) <= 2, (slope, s.steps)
        assert abs(s.distance_m - distance) <= 0.05 * distance, (slope, s.distance_m)
