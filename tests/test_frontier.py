"""The frontier and the default's reach (docs/results) (Robustness, Frontier; How real it is), held at
their endpoints.

Each case is one cell of a frontier table on its page: the run it names is made from its spec
in `sweeps/` (the same overrides a sweep runs), all in one process pool, and must read as the
cell does: the same verdict ("walks", "no fall (speed)", "fell"), a distance within 5 %, a fall
within 0.5 s; where the docs' text quotes a run's steps, those within 2, and its other
quoted figures within the bands beside them.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pages
import pytest

from biped_sim.api import load_controller, load_scenario, simulate
from biped_sim.robots.biped import DOUBLE, LEFT_SUPPORT, RIGHT_SUPPORT
from biped_sim.studies.frontier import cell, label, layouts
from biped_sim.sweeping.pool import figures, run_many
from biped_sim.sweeping.replicas import Spread, replicas
from biped_sim.sweeping.spec import VARIANT

pytestmark = (
    pytest.mark.slow
)  # the whole suite runs it; the quick tier (-m "not slow") leaves it out

NUMBER = r"[-+]?\d+\.\d+"
GEARED = "geared, 2 ms"  # the specs' variant of the geared drives with 2 ms latency

STEPS, CLEARANCE, SHARE = 2, 1.0, 5.0  # the bands of quoted steps, clearance [mm], CoP shares [%]
CASES: dict[str, tuple[str, tuple[str, ...], str, dict[str, Any]]] = {
    # name: (the table's marker, its line's labels, its column's label, {figure: (value, band)})
    "default, steepest up": (
        "frontier-slopes",
        ("walk",),
        "15",
        {"steps": (59, STEPS), "cop_heel_pct": (95, SHARE)},
    ),
    "default, next up": (
        "frontier-slopes",
        ("walk",),
        "16",
        {"cop_heel_pct": (91, SHARE)},
    ),
    "default, steepest down": ("frontier-slopes", ("walk",), "-7", {"steps": (67, STEPS)}),
    "default, next down": ("frontier-slopes", ("walk",), "-8", {}),
    "reach, steepest down": ("frontier-slopes", ("walk_reach",), "-12", {}),
    "reach, next down": ("frontier-slopes", ("walk_reach",), "-13", {}),
    "reach, steepest up": ("frontier-slopes", ("walk_reach",), "17", {}),
    "reach, next up": ("frontier-slopes", ("walk_reach",), "18", {}),
    "reach, cross-slope 6": ("frontier-cross", ("walk_reach", "0"), "6", {}),
    "reach, cross-slope 4 up": ("frontier-cross", ("walk_reach", "5"), "4", {}),
    "reach, 0.82 kg down": ("frontier-payload", ("walk_reach", "-5"), "0.82", {}),
    "reach, 0.82 kg flat": ("frontier-payload", ("walk_reach", "0"), "0.82", {}),
    "reach, 0.82 kg up": ("frontier-payload", ("walk_reach", "5"), "0.82", {}),
    "reach, cross-slope 7 flat": ("frontier-cross", ("walk_reach", "0"), "7", {}),
    "reach, 4 N noise": ("frontier-noise", ("walk_reach", "4"), "3", {}),
    "reach geared, 0.82 kg up": ("frontier-payload-geared", ("walk_reach", "5"), "0.82", {}),
    "cross file, next down": ("frontier-slopes", ("walk_cross",), "-12", {}),
    "cross file, steepest up": ("frontier-slopes", ("walk_cross",), "15", {}),
    "cross file, next up": (
        "frontier-slopes",
        ("walk_cross",),
        "16",
        {"cop_side_end_pct": (88, SHARE)},
    ),
    "cross file, 0.82 kg up": ("frontier-payload", ("walk_cross", "5"), "0.82", {}),
    "cross file, -6 up": ("frontier-cross", ("walk_cross", "5"), "-6", {}),
    "cross file, +6 up": ("frontier-cross", ("walk_cross", "5"), "6", {}),
    "cross file, -7 up": ("frontier-cross", ("walk_cross", "5"), "-7", {}),
    "cross file, +6 down": ("frontier-cross", ("walk_cross", "-5"), "6", {}),
    "cross file geared, +5 up": ("frontier-cross-geared", ("walk_cross", "5"), "5", {}),
    "grip, steepest down": ("frontier-slopes", ("walk_grip",), "-11", {}),
    "grip, next down": ("frontier-slopes", ("walk_grip",), "-12", {}),
    "grip, steepest up": ("frontier-slopes", ("walk_grip",), "16", {}),
    "grip, next up": ("frontier-slopes", ("walk_grip",), "17", {}),
    "grip, cross-slope -6 up": ("frontier-cross", ("walk_grip", "5"), "-6", {}),
    "grip, cross-slope +6 up": ("frontier-cross", ("walk_grip", "5"), "6", {}),
    "grip, cross-slope +7 flat": ("frontier-cross", ("walk_grip", "0"), "7", {}),
    "grip, 0.82 kg up": ("frontier-payload", ("walk_grip", "5"), "0.82", {}),
    "grip, forward push": ("frontier-push", ("walk_grip", "1.5 N s forward"), "5.5", {}),
    "grip, friction 0.3": ("frontier-friction", ("walk_grip",), "0.3", {}),
    "grip, 3 N noise": ("frontier-noise", ("walk_grip", "3"), "3", {}),
    "grip geared, cross-slope -6 up": ("frontier-cross-geared", ("walk_grip", "5"), "-6", {}),
    "reach, torsion, +5 up": ("torsion-cross", ("walk_reach", "5"), "5", {}),
    "reach, torsion, +6 up": ("torsion-cross", ("walk_reach", "5"), "6", {}),
    "cross file, torsion, -7 up": ("torsion-cross", ("walk_cross", "5"), "-7", {}),
    "reach, push left 5.5 s": ("frontier-push", ("walk_reach", "1.5 N s left"), "5.5", {}),
    "default, 0.82 kg down": ("frontier-payload", ("walk", "-5"), "0.82", {}),
    "default, friction 0.3": (
        "frontier-friction",
        ("walk",),
        "0.3",
        {"max_slip_mm": (121, 20), "cop_heel_pct": (62, SHARE)},
    ),
    "reach, friction 0.3": (
        "frontier-friction",
        ("walk_reach",),
        "0.3",
        {"max_slip_mm": (9.2, 3), "cop_heel_pct": (5, SHARE)},
    ),
    "reach, friction 0.2": (
        "frontier-friction",
        ("walk_reach",),
        "0.2",
        {"max_slip_mm": (134, 20)},
    ),
    "reach, 3 N noise": ("frontier-noise", ("walk_reach", "3"), "0", {}),
    "default geared, down": ("frontier-slopes-geared", ("walk",), "-6", {}),
    "reach geared, down": ("frontier-slopes-geared", ("walk_reach",), "-7", {}),
    "reach geared, next down": ("frontier-slopes-geared", ("walk_reach",), "-8", {}),
    "tuned, steepest down": ("frontier-slopes", ("walk_tuned",), "-12", {}),
    "tuned, steepest up": ("frontier-slopes", ("walk_tuned",), "16", {}),
    "tuned, cross-slope -6 up": ("frontier-cross", ("walk_tuned", "5"), "-6", {}),
    "tuned, 0.82 kg up": ("frontier-payload", ("walk_tuned", "5"), "0.82", {}),
    "tuned, push right at 5 s": ("frontier-push", ("walk_tuned", "1.5 N s right"), "5", {}),
    "tuned, friction 0.3": ("frontier-friction", ("walk_tuned",), "0.3", {}),
    "tuned, 3 N noise": ("frontier-noise", ("walk_tuned", "3"), "2", {}),
    "tuned geared, steepest up walked": ("frontier-slopes-geared", ("walk_tuned",), "10", {}),
    "default, 1.5 N s right at 5.5 s": ("robust-push", ("walk", "1.5 N s right"), "5.5", {}),
    "default, 2 N s forward at 5.25 s": ("robust-push", ("walk", "2 N s forward"), "5.25", {}),
    "default, 1 kg down": ("robust-payload", ("walk", "-5"), "1", {}),
    "tuned, cross-slope +6 up": (
        "frontier-cross",
        ("walk_tuned", "5"),
        "6",
        {"min_swing_clearance_mm": (0.3, CLEARANCE)},
    ),
}
"""The cells held, with the figures the docs' text quotes for them."""
LAYOUTS = layouts()


def readme_lines(marker: str) -> list[list[str]]:
    """The cells of the table between `marker`'s markers, its heading first."""
    rows = pages.block(marker).strip().splitlines()
    return [[c.strip() for c in row.strip().strip("|").split("|")] for row in rows[:1] + rows[2:]]


def readme_table(marker: str) -> tuple[list[str], dict[tuple[str, ...], dict[str, str]]]:
    """A frontier table (`frontier.table`): its swept keys (the lines', then the columns'), and
    {line labels: {column label: cell}}."""
    head, *body = readme_lines(marker)
    n = next(i for i, c in enumerate(head) if "\\" in c) + 1
    keys = [*head[: n - 1], *(k.strip() for k in head[n - 1].split("\\"))]
    return keys, {tuple(r[:n]): dict(zip(head[n:], r[n:], strict=True)) for r in body}


def job(marker: str, line: tuple[str, ...], column: str) -> tuple[str, dict[str, Any], Any]:
    """The spec's run of a table cell, its line's and column's labels matched against every run
    of the spec whose `[table]` names the marker, of the variant the marker is."""
    spec, variant = LAYOUTS[marker]
    keys, _ = readme_table(marker)
    for run in spec.runs():
        params = {"controller": spec.controller} | run.params  # a spec may name it at its top
        if params.get(VARIANT, "ideal") == variant and tuple(label(params[k]) for k in keys) == (
            *line,
            column,
        ):
            return spec.job(run.overrides)
    raise AssertionError(f"{marker}: no run for {line} at {column}")


@pytest.fixture(scope="module")
def results() -> dict[str, Any]:
    jobs = {name: job(marker, line, column) for name, (marker, line, column, _) in CASES.items()}
    return dict(zip(jobs, run_many(list(jobs.values())), strict=True))


REPLICATED = re.compile(rf"(?P<verdict>.+) \d+/\d+ (?P<low>{NUMBER})(?:-(?P<high>{NUMBER}))?( s)?")
"""A verdict of a cell stated by its replicas: "walks 5/8 3.05-3.09", "fell 3/8 3.2-3.9 s"."""


def spans(text: str) -> dict[str, tuple[float, float]]:
    """A replicated cell's verdicts, each with the range of its distances or fall moments."""
    out = {}
    for part in text.split("; "):
        m = REPLICATED.fullmatch(part)
        assert m, f"not a replicated cell: {text}"
        out[m["verdict"]] = (float(m["low"]), float(m["high"] or m["low"]))
    return out


@pytest.mark.parametrize("name", list(CASES))
def test_a_frontier_cell_holds(results: dict[str, Any], name: str) -> None:
    """A single run's cell reads as the table does; a cell stated by its replicas (at an edge)
    holds the run itself (replica 0) among them: one of their verdicts, within its range
    widened by the band or the range's own width, whichever is more (8 draws of a chaotic edge
    need not span a ninth)."""
    marker, line, column, quoted = CASES[name]
    readme = readme_table(marker)[1][line][column]
    s = results[name].summary
    now = cell(s.as_dict())
    got = float(re.findall(NUMBER, now)[0])
    band = 0.5 if now.startswith("fell") else 0.05 * abs(got)
    if "/" in readme:
        verdict = now.rsplit(" ", 2 if now.startswith("fell") else 1)[0]
        low, high = spans(readme).get(verdict, (math.inf, -math.inf))
        wide = max(band, high - low)
        assert low - wide <= got <= high + wide, (name, readme, now)
    else:
        words = [re.sub(NUMBER, "#", x) for x in (readme, now)]
        assert words[0] == words[1], (name, readme, now)
        was = float(re.findall(NUMBER, readme)[0])
        assert abs(got - was) <= band, (name, readme, now)
    for key, (value, tolerance) in quoted.items():
        assert s.get(key) is not None and abs(s.get(key) - value) <= tolerance, (
            name,
            key,
            s.get(key),
            value,
        )


EDGES = [  # docs, Frontier: (controller, slope, runs of 8 that walk, the first and last fall [s])
    ("walk", -8.0, 0, (4.6, 10.9)),
    ("walk", -7.0, 8, None),
    ("walk", 15.0, 8, None),
    ("walk", 16.0, 0, (3.2, 4.1)),
    ("walk_reach", -13.0, 0, (2.2, 2.2)),
    ("walk_reach", -12.0, 5, (3.2, 3.9)),
    ("walk_reach", 17.0, 8, None),
    ("walk_reach", 18.0, 0, (1.3, 1.3)),
    ("walk_tuned", 16.0, 8, None),
    ("walk_tuned", 18.0, 0, (1.9, 2.2)),
]


def test_the_slopes_limits_over_replicas() -> None:
    """docs, Frontier: each limit's cell and the next over its 8 runs (60 s), the plain run and
    7 replicas: the walks that meet the criterion (+-1) and the falls' first and last moments
    (+-0.5 s)."""
    cells = [("flat", {"slope_deg": s, "controller": c}, None) for c, s, _, _ in EDGES]
    jobs = [job for plain in cells for job in (plain, *replicas(plain, 7))]
    results = run_many(jobs)
    for i, (controller, slope, walks, falls) in enumerate(EDGES):
        s = Spread(results[8 * i : 8 * i + 8])
        assert abs(s.successes - walks) <= 1, (controller, slope, s.text())
        assert len(s.falls) + s.successes == 8, (controller, slope, s.text())
        if falls:
            assert s.falls[0] == pytest.approx(falls[0], abs=0.5), (controller, slope, s.falls)
            assert s.falls[-1] == pytest.approx(falls[1], abs=0.5), (controller, slope, s.falls)


def test_the_tables_command_checks_its_results_before_writing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from biped_sim.cli import main

    readme = tmp_path / "README.md"
    readme.write_text(pages.text())
    assert main(["frontier", "--out", str(tmp_path), "--page", str(readme)]) == 2
    err = capsys.readouterr().err.strip()
    assert "expected frontier_cross.csv" in err and len(err.splitlines()) == 1
    (tmp_path / "frontier_cross.csv").write_text("a,b\n1,2\n")
    assert main(["frontier", "--out", str(tmp_path)]) == 2
    assert "expected the results of sweeps/frontier_cross.toml" in capsys.readouterr().err
    assert readme.read_text() == pages.text()


def test_the_cross_slope_drift_is_the_uphill_sole_pivoting_on_one_cell() -> None:
    """docs, Why the cross-slopes drift: `walk_reach` on +5 degrees, cross-slope +5, 20 s."""
    scenario = load_scenario("flat", seconds=20.0, slope=5.0, cross_slope=5.0)
    d = simulate(scenario, load_controller("walk_reach")).series
    w, x, y, z = d["qpos"][:, 3:7].T
    yaw = np.degrees(np.unwrap(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))))
    turn = np.diff(yaw, prepend=yaw[0])
    support = d["support"]  # the true support, from the soles' true cells
    left, right = support == LEFT_SUPPORT, support == RIGHT_SUPPORT
    cells = d["load_raw"] > 0.5
    one_cell, right_one = cells[:, :4].sum(axis=1) == 1, cells[:, 4:].sum(axis=1) == 1
    assert yaw[np.searchsorted(d["time"], 18.0)] == pytest.approx(-12.2, abs=1.5)
    assert turn[left].sum() == pytest.approx(-9.9, abs=1.5)  # the uphill sole's single support
    assert turn[right].sum() == pytest.approx(0.8, abs=1.5)
    assert turn[support == DOUBLE].sum() == pytest.approx(-4.0, abs=1.5)
    assert (one_cell & left).sum() / left.sum() == pytest.approx(0.36, abs=0.05)
    assert not (right_one & right).any()
    assert np.abs(np.gradient(yaw, d["time"]))[left].max() == pytest.approx(26.4, abs=4.0)


def test_the_sagittal_law_finds_the_slope_over_tens_of_seconds() -> None:
    """docs, Frontier: `walk_reach` on +17 degrees, the torso's pitch (world, + forward) over
    5 s windows: tilted back with the floor at first, upright by the end of the 60 s."""
    d = simulate(load_scenario("flat", slope=17.0), load_controller("walk_reach")).series
    t, pitch = d["time"], d["pitch"]
    means = [float(np.mean(pitch[(t >= a) & (t < a + 5.0)])) for a in (0.0, 25.0, 50.0)]
    assert means == pytest.approx([-0.317, -0.102, -0.005], abs=0.02)


def test_a_target_is_held_when_every_run_of_every_cell_meets_the_criterion() -> None:
    from biped_sim.studies.frontier import held

    def row(slope: float, ok: bool, replica: int = 0) -> dict[str, Any]:
        overrides = {"slope_deg": slope} | ({"replica": replica} if replica else {})
        outcome, fell = ("ok", None) if ok else ("fell", 3.0)
        return {"slope": slope, "success": ok, "outcome": outcome, "fell_at_s": fell} | {
            "distance_m": 3.1,
            "unmet": "",
            "overrides": overrides,
        }

    assert held([row(-6.0, True), row(-7.0, True)], ["slope"]) == "**yes** 2/2"
    replicated = [row(-7.0, True, 1), row(-7.0, False, 2)]  # one replica of -7 falls
    assert held([row(-6.0, True), *replicated], ["slope"]) == "no 1/2"


@pytest.mark.parametrize(
    ("slope", "cross", "verdict"),
    [(16.0, 0.0, "no fall (speed)"), (5.0, -6.0, "no fall (clearance)")],
    ids=["+16", "-6 across +5"],
)
def test_the_tuned_walk_needs_its_swing_by_the_slope(
    slope: float, cross: float, verdict: str
) -> None:
    """walk_tuned with `hips.swing_slope_s_per_rad = 0` (the departures' switch) misses the
    steepest uphill cells that it walks (docs: the frontier)."""
    overrides = {"slope_deg": slope, "cross_slope_deg": cross, "hips.swing_slope_s_per_rad": 0.0}
    (result,) = run_many([("flat", overrides, "walk_tuned")])
    assert cell(figures(result)).startswith(verdict), cell(figures(result))
