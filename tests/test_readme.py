"""The walking numbers of the docs' result pages, each held within a stated band.

The tables are read from their pages between their markers and the same runs are made once per
module, in one process pool: a number that moves out of its band fails here. The ablation table
must be exactly what `biped-sim sweep ablation` writes.

Bands, for runs that walked: steps +-2, distance and speed within 5 %, lateral drift within 1
percentage point of the distance, swing clearance +-1 mm, saturation +-0.05 points, the
double-support CoP RMS error +-1.5 mm and its lag +-10 ms; for runs that fell, the outcome word
(the moment of a fall with noise and the filter off is chance: docs, Walking), elsewhere the
moment within 0.5 s; Fig. 1's RMS differences: the CoP's +-1 mm, the joints' +-0.2 degree.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np
import pages
import pytest

from biped_sim.paths import SWEEP_DIR
from biped_sim.robots.biped import HINGES, LEFT_SUPPORT, MOTORS, RIGHT_SUPPORT
from biped_sim.robots.biped.metrics import flights
from biped_sim.studies.departures import DEPARTURES, measured
from biped_sim.studies.invariance import invariance
from biped_sim.studies.transients import COLUMNS as TRANSIENTS
from biped_sim.studies.walks import WALK_KEYS
from biped_sim.sweeping.pool import figures, run_job, run_many
from biped_sim.sweeping.registry import ANALYSES
from biped_sim.sweeping.replicas import spread
from biped_sim.sweeping.runner import analyse, kept_for, spec_row
from biped_sim.sweeping.spec import SweepSpec
from biped_sim.sweeping.spec_file import load_spec

pytestmark = (
    pytest.mark.slow
)  # the whole suite runs it; the quick tier (-m "not slow") leaves it out

SECONDS = 60.0
NUMBER = r"[-+]?\d+\.\d+"


def table(marker: str) -> list[list[str]]:
    """The body rows of the table between `marker`'s markers, as cells."""
    lines = pages.block(marker).strip().splitlines()[2:]
    return [[c.strip() for c in line.strip("|").split("|")] for line in lines]


STUDIES = {
    "walks-square": ("walks", {}),
    "walks-cop": ("walks", {"sagittal.mode": "cop"}),
    "ablation-square": ("ablation", {}),
    "ablation-cop": ("ablation", {"sagittal.mode": "cop"}),
    "ablation-cop-reset": ("ablation", {"sagittal.mode": "cop", "sagittal.reset_integral": True}),
    "departures": ("departures", {}),
}
"""The the docs' tables that specs with an analysis write: (spec, `--set` values)."""


def study(name: str) -> SweepSpec:
    spec, sets = STUDIES[name]
    return load_spec(SWEEP_DIR / f"{spec}.toml", None, sets)


def tabulated_rows(name: str, results: list[Any]) -> Any:
    """The study's analysis of its runs' `results` as `biped-sim sweep` makes it."""
    spec = study(name)
    keep = kept_for(ANALYSES[spec.analysis])  # type: ignore[index]
    rows = [
        spec_row(spec, run, figures(r, **keep)) for run, r in zip(spec.runs(), results, strict=True)
    ]
    return analyse(spec, rows)


def plain_walks(runs: dict[str, Any], mode: str) -> dict[float, Any]:
    """The walks table's runs without noise, by slope."""
    spec = study(f"walks-{mode}")
    return {
        run.params["slope"]: result
        for run, result in zip(spec.runs(), runs[f"walks-{mode}"], strict=True)
        if run.params["variant"] == "no noise"
    }


@pytest.fixture(scope="module")
def runs() -> dict[str, Any]:
    """Every run of the walks, ablation and invariance tables (the default and `sagittal.mode =
    cop`) and of the departures table, once."""
    jobs: dict[str, list[Any]] = {}
    for name in STUDIES:
        spec = study(name)
        jobs[name] = [spec.job(r.overrides) for r in spec.runs()]
    faults = load_spec(SWEEP_DIR / "faults.toml")
    jobs["faults"] = [(faults.scenario, r.overrides, faults.controller) for r in faults.runs()]
    for name in ("gravity_steep", "gravity_kf_single", "gravity_kf_double"):
        spec = load_spec(SWEEP_DIR / f"{name}.toml")
        picked = [r for r in spec.runs() if name == "gravity_steep" or kf_map_cell(r.params)]
        jobs[name] = [(spec.scenario, r.overrides, spec.controller) for r in picked]
        jobs[f"{name}-params"] = [r.params for r in picked]
    params = {name: jobs.pop(name) for name in list(jobs) if name.endswith("-params")}
    flat = [job for group in jobs.values() for job in group]
    results = iter(run_many(flat, None))
    return {name: [next(results) for _ in group] for name, group in jobs.items()} | params


def states(marker: str, *texts: str) -> None:
    """The hand-written table between `marker`'s markers states each of `texts`, the values a
    test holds: a number the test moves must move on the page too."""
    block = pages.block(marker)
    assert all(t in block for t in texts), (marker, [t for t in texts if t not in block])


def within(readme: str, value: float | None, band: float, rel: bool = False) -> bool:
    if readme == "":
        return value is None
    expected = float(readme)
    return value is not None and abs(value - expected) <= (band * abs(expected) if rel else band)


@pytest.mark.parametrize("mode, marker", [("square", "walks"), ("cop", "walks-sagittal")])
def test_the_walks_table_holds(runs: dict[str, Any], mode: str, marker: str) -> None:
    rows = table(marker)
    made = tabulated_rows(f"walks-{mode}", runs[f"walks-{mode}"]).data["rows"]
    assert len(rows) == len(made)
    for cells, r in zip(rows, made, strict=True):
        assert (float(cells[0]), cells[1]) == (r["slope_deg"], r["sensing"]), cells
        walk_row_holds(f"{marker}: {cells[:2]}", cells, r)


@pytest.mark.parametrize(
    "marker, sets",
    [
        ("walks-no-ds-integral", {"double_support.balance.kf": 0.0}),
        ("walks-paper", {"controller": "paper"}),
    ],
)
def test_claim_4s_walks_tables_hold_without_noise(marker: str, sets: dict[str, Any]) -> None:
    """docs, walking (claim 4): the rows without noise of the walks tables of double support's
    CoP integral off and of paper.toml, run again, in the walks table's bands."""
    spec = load_spec(SWEEP_DIR / "walks.toml", None, sets)
    picked = [r for r in spec.runs() if r.params["variant"] == "no noise"]
    results = run_many([spec.job(r.overrides) for r in picked], None)
    rows = [cells for cells in table(marker) if cells[1].startswith("no noise")]
    assert len(rows) == len(results) == 3
    for cells, run, result in zip(rows, picked, results, strict=True):
        assert float(cells[0]) == run.params["slope"], cells
        made = {k: result.summary.get(k) for k in WALK_KEYS}
        walk_row_holds(f"{marker}: {cells[:2]}", cells, made)


def walk_row_holds(where: str, cells: list[str], r: dict[str, Any]) -> None:
    """A walks table's row `cells` against a run's WALK_KEYS `r`, in the module's bands."""
    assert cells[2].split()[0] == r["outcome"], (where, r)
    if r["outcome"] == "ok":
        lateral = 100 * abs(r["lateral_m"]) / r["distance_m"]
        checks = {
            "steps": within(cells[3], r["steps"], 2),
            "distance": within(cells[4], r["distance_m"], 0.05, rel=True),
            "lateral": within(cells[5], lateral, 1.0),
            "speed": within(cells[6], 1000 * r["speed_mps"], 0.05, rel=True),
            "clearance": within(cells[7], r["min_swing_clearance_mm"], 1.0),
            "saturation": within(cells[8], 100 * r["saturation"], 0.05),
            "CoP RMS": within(cells[9], r["cop_ds_rms_mm"], 1.5),
            "CoP lag": within(cells[10], r["cop_ds_lag_ms"], 10.0),
        }
        assert all(checks.values()), (where, [k for k, ok in checks.items() if not ok], r)


@pytest.mark.parametrize(
    "name, marker",
    [
        ("ablation-square", "ablation"),
        ("ablation-cop", "ablation-sagittal"),
        ("ablation-cop-reset", "ablation-sagittal-reset"),
        ("walks-square", "walks"),
        ("walks-cop", "walks-sagittal"),
        ("departures", "departures"),
    ],
)
def test_the_pages_table_is_what_the_command_writes(
    runs: dict[str, Any], name: str, marker: str
) -> None:
    """The table on its page, to the character, is what `biped-sim sweep` writes of the runs."""
    spec, sets = STUDIES[name]
    command = " ".join(
        ["biped-sim sweep", spec, *(f"--set {k}={v}" for k, v in sets.items()), "--page"]
        + ([] if marker == spec else ["--marker", marker])
    )
    assert pages.block(marker) == tabulated_rows(name, runs[name]).table, (
        f"the {marker} table differs from its runs: regenerate it with `{command}`"
    )


@pytest.mark.parametrize("mode, marker", [("square", "invariance"), ("cop", "invariance-sagittal")])
def test_the_invariance_table_holds(runs: dict[str, Any], mode: str, marker: str) -> None:
    """Fig. 1's figures from the walks table's three runs without noise."""
    out = invariance(plain_walks(runs, mode))
    rows = table(marker)[:2]  # the RMS differences; the grounds' walks follow
    names = list(out["range_flat"])
    for cells, key in zip(rows, ("rms_vs_flat_-5", "rms_vs_flat_+5"), strict=True):
        for cell, name in zip(cells[1:], names, strict=True):
            value = float(cell.split()[0])
            band = 1.0 if name.endswith("_mm") else 0.2
            assert abs(out[key][name] - value) <= band, (marker, cells[0], name, out[key][name])


def transient_cells(cell: str) -> list[str]:
    """A transients cell as its verdict and its four figures."""
    verdict, single, double = cell.split("; ")
    return [verdict, *single.split(", "), *double.split(", ")]


def test_claim_3s_transients_hold(runs: dict[str, Any]) -> None:
    """docs, claims (claim 3 in the walk): the transients table's lines of walk.toml, of
    walk.toml with eq. (1) in every law and of paper.toml, from the same runs of the walks,
    ablation and departures tables, and every variant's on flat ground, run again: whether it
    walks, its distance within 5 %, the four figures +-1.5 mm."""
    picked = {("walk.toml", s): r for s, r in plain_walks(runs, "square").items()}
    for name, variant, label in (
        ("ablation-square", "none (eq. 1)", "walk.toml, eq. (1) in every law"),
        ("departures", "gravity term on slopes", "paper.toml"),
    ):
        for run, result in zip(study(name).runs(), runs[name], strict=True):
            if run.params["variant"] == variant:
                picked[(label, run.params["slope"])] = result
    spec = load_spec(SWEEP_DIR / "transients.toml")
    more = [r for r in spec.runs() if (r.params["variant"], r.params["slope"]) not in picked]
    flat = [r for r in more if r.params["slope"] == 0.0]
    picked |= {
        (r.params["variant"], 0.0): result
        for r, result in zip(
            flat, run_many([spec.job(r.overrides) for r in flat], None), strict=True
        )
    }
    slopes = [
        float(c.split()[0]) for c in pages.block("transients").splitlines()[0].split("|")[2:-1]
    ]
    rows = {
        (cells[0], slope): transient_cells(cell)
        for cells in table("transients")
        for slope, cell in zip(slopes, cells[1:], strict=True)
    }
    assert len(picked) == 14 and picked.keys() <= rows.keys()
    for key, result in picked.items():
        cells, s = rows[key], result.summary
        assert cells[0].startswith("walks") == s.success, (key, cells[0])
        assert abs(float(cells[0].split()[-1]) - s.distance_m) <= 0.05 * s.distance_m, key
        for cell, name in zip(cells[1:], TRANSIENTS, strict=True):
            assert abs(float(cell) - s.get(name)) <= 1.5, (key, name, s.get(name))


def test_the_soles_slip_a_millimetre_or_two_and_far_on_ice(runs: dict[str, Any]) -> None:
    """How a run is judged: max_slip_mm 1.1-2.1 mm on the paper's three grounds (60 s), more than
    100 mm in 20 s with floor friction 0.3."""
    slips = [r.summary.max_slip_mm for r in plain_walks(runs, "square").values()]
    assert all(1.0 <= s <= 2.2 for s in slips), slips
    icy = run_job(("flat", {"seconds": 20.0, "friction": 0.3}, None)).summary.max_slip_mm
    assert icy > 100.0


def test_the_departures_table_holds(runs: dict[str, Any]) -> None:
    """Each switch's outcome on each ground: its words exactly, and for a walk its distance
    within 5 % and its clearance +-1 mm, for a fall its moment within 0.5 s."""
    rows = table("departures")
    assert [cells[0] for cells in rows] == [d.topic for d in DEPARTURES]
    made = tabulated_rows("departures", runs["departures"]).data["rows"]
    for row, cells in zip(made, rows, strict=True):
        if not row["switch"]:
            assert cells[-2] == "", row["topic"]
            continue
        assert len(row["runs"]) == 3, row["topic"]
        for text, run in zip(cells[-2].split(" / "), row["runs"], strict=True):
            now = measured(run)
            words = [re.sub(NUMBER, "#", x) for x in (text, now)]
            assert words[0] == words[1], (row["topic"], text, now)
            was, got = ([float(n) for n in re.findall(NUMBER, x)] for x in (text, now))
            bands = [0.5] if text.startswith("fell") else [0.05 * abs(was[0]), 1.0]
            assert all(abs(a - b) <= band for a, b, band in zip(was, got, bands)), (text, now)


def test_the_papers_slope_form_feeds_the_ankle_torque_back() -> None:
    """docs, the ablation: in single support `W P_y = 1.05 (-tau) + c` on the true cells
    (r^2 0.95-0.97), 1.03 through the filter (r^2 0.86-0.88); the correlation of `M g P_CoP`
    with the model's term 0.47 and 0.40 on the left and right feet (true cells), 0.57 and 0.50
    (filtered); a 20 s flat walk, as the page's slope-form table states them. Bands: the slope
    +-0.03, r^2 +-0.03, the correlation +-0.05."""
    states(
        "slope-form",
        "| 1.05 | 1.03 |",
        "| 0.95-0.97 | 0.86-0.88 |",
        "| 0.47 / 0.40 | 0.57 / 0.50 |",
    )
    result = run_job(("flat", {"seconds": 20.0}, None))
    s = result.series
    weight = result.summary.model["weight_n"]
    correlation = {
        (0, "true"): 0.47,
        (1, "true"): 0.40,
        (0, "filtered"): 0.57,
        (1, "filtered"): 0.50,
    }
    for foot, support in ((0, LEFT_SUPPORT), (1, RIGHT_SUPPORT)):
        single = (s["support"] == support) & (s["phase"] == support)
        tau = -s["ctrl"][single, MOTORS.index(f"{('left', 'right')[foot]}_ankle_roll")]
        for cells, p_y, (slope, r2) in (
            ("true", s["cop_in_sole"][single, foot, 1], (1.05, 0.96)),
            ("filtered", s["cop"][single, 1], (1.03, 0.87)),
        ):
            fit = np.polyfit(tau, weight * p_y, 1)[0]
            assert fit == pytest.approx(slope, abs=0.03)
            assert np.corrcoef(tau, weight * p_y)[0, 1] ** 2 == pytest.approx(r2, abs=0.03)
            model_term = s["gravity_term"][single]
            got = np.corrcoef(weight * p_y, model_term)[0, 1]
            assert got == pytest.approx(correlation[foot, cells], abs=0.05), (foot, cells)


def test_the_controller_enters_single_support_before_the_old_sole_lifts() -> None:
    """docs, the plot at the top: the controller's single support starts a median 75 ms
    (56-82 ms) before the true lift-off of the old support sole; a 20 s flat walk. Band: the
    median +-10 ms."""
    s = run_job(("flat", {"seconds": 20.0}, None)).series
    t, phase = s["time"], s["phase"]
    switches = np.flatnonzero((phase[:-1] == 0) & (phase[1:] != 0)) + 1
    lifts = np.array(sorted(a for _, a, _ in flights(s["on_floor"], 0.001)))
    leads = [t[lifts[lifts >= i][0]] - t[i] for i in switches if (lifts >= i).any()]
    assert len(leads) > 15 and 1000 * np.median(leads) == pytest.approx(75.0, abs=10.0)


@pytest.mark.parametrize(
    "cutoff_hz, first, last", [(2.0, 5.6, 12.2), (5.0, 1.5, 1.5), (20.0, 1.2, 2.3)]
)
def test_the_papers_slope_form_falls_low_passed_above_the_step_rate(
    cutoff_hz: float, first: float, last: float
) -> None:
    """docs, the ablation: `M g P_CoP` low-passed at 2, 5 and 20 Hz falls on flat ground in
    8 of 8 replicas, at 5.6-12.2, 1.5 and 1.2-2.3 s (each end +-0.5 s), as the page's
    slope-form table states them."""
    states("slope-form", "| 5.6-12.2 / 1.5 / 1.2-2.3 |")
    falls = spread(("flat", {"gravity": "cop", "gravity_cop_cutoff_hz": cutoff_hz}, None)).falls
    assert len(falls) == 8, falls
    assert falls[0] == pytest.approx(first, abs=0.5) and falls[-1] == pytest.approx(last, abs=0.5)


def test_the_faults_table_holds(runs: dict[str, Any]) -> None:
    """docs, Faults: each fault's outcome word, its steps +-2 and distance within 5 %; the
    first run of the spec is the walk without a fault."""
    rows = table("faults")
    results = runs["faults"][1:]
    assert len(rows) == len(results)
    for cells, result in zip(rows, results, strict=True):
        s = result.summary
        assert cells[1] == s.outcome, (cells[0], s.outcome)
        assert abs(s.steps - int(cells[2])) <= 2, (cells[0], s.steps)
        assert within(cells[3], s.distance_m, 0.05, rel=True), (cells[0], s.distance_m)


@pytest.mark.parametrize("cell, stop", [("left_sole_front_outer", 6), ("right_sole_rear_inner", 7)])
def test_a_stuck_cell_stops_the_walk_in_most_replicas(cell: str, stop: int) -> None:
    """docs, Faults: of 8 replicas of the stuck cell's 20 s walk, 6 (left front outer) and 7
    (right rear inner) stop stepping (fewer than 10 steps), the others walk (+-1)."""
    stuck = {"seconds": 20.0, "faults": [{"cell": cell, "kind": "stuck", "start_s": 5.0}]}
    runs = spread(("flat", stuck, None)).results
    stopped = sum(r.summary.steps < 10 for r in runs)
    assert abs(stopped - stop) <= 1 and stopped + sum(r.success for r in runs) == 8


def test_the_steep_slopes_table_holds(runs: dict[str, Any]) -> None:
    """docs, claim 6: every row of the steep-slope table (`sweeps/gravity_steep.toml`, 30 s
    walks): 'walks' with its distance within 5 %, or 'fell' within 0.5 s."""
    rows = table("gravity-steep")
    header = pages.block("gravity-steep").strip().splitlines()[0]
    slopes = [float(c) for c in header.split("|")[2:-1]]
    cells = {
        (row[0], slope): text for row in rows for slope, text in zip(slopes, row[1:], strict=True)
    }
    assert len(cells) == len(runs["gravity_steep"])
    for params, result in zip(runs["gravity_steep-params"], runs["gravity_steep"], strict=True):
        text = cells[params["variant"], params["slope"]]
        s, value = result.summary, float(re.findall(NUMBER, text)[0])
        if text.startswith("fell"):
            assert s.outcome == "fell" and abs(s.fell_at_s - value) <= 0.5, (text, s)
        else:
            assert s.success and within(str(value), s.distance_m, 0.05, rel=True), (text, s)


RAW, LOW_PASS, NONE = "cop (paper's M g P_CoP)", "cop, 0.5 Hz low-pass", "none (eq. 1)"


def kf_map_cell(params: dict[str, Any]) -> bool:
    """The kf maps' cells the docs state apart (every cell that falls, and +10 degrees without
    single support's integral); the cells that walk are the maps' and the steep table's
    remainder."""
    kf = params.get("single_support.balance.kf", params.get("double_support.balance.kf"))
    single = "single_support.balance.kf" in params
    parting = (
        single and kf == 0.0 and params["slope"] == 10.0 and params["variant"] in ("model", NONE)
    )
    low_pass_without = single and params["variant"] == LOW_PASS and kf in (0.0, -37.5)
    return (
        params["variant"] == RAW
        or kf == -600.0
        or params["slope"] == -10.0
        or parting
        or low_pass_without
    )


@pytest.mark.parametrize("phase", ["single", "double"])
def test_the_kf_maps_falls_hold(runs: dict[str, Any], phase: str) -> None:
    """docs, claim 6's kf maps (30 s walks): the raw M g P_CoP falls in every cell within
    2.1 s; four times the default kf falls with every form (single support 1.0-1.2 s, double
    1.2-2.3 s); -10 degrees falls everywhere (1.0-5.2 s); the low-passed form without single
    support's integral (kf 0, 0.25 x) falls on every slope (3.4-6.9 s); at +10 degrees without
    single support's integral `model` and `none` walk 1.33 m (5 %). Fall moments are the
    the docs', to its one decimal, as the page's gravity-kf table states them."""
    states("gravity-kf", "within 2.1 s", "x 4 falls at 1.0-1.2 s", "x 4 falls at 1.2-2.3 s")
    states("gravity-kf", "-10 deg falls at 1.0-5.2 s", "(3.4-6.9 s)", "+10 at x 0: 1.33 m")
    name = f"gravity_kf_{phase}"
    key = f"{phase}_support.balance.kf"
    for params, result in zip(runs[f"{name}-params"], runs[name], strict=True):
        s, kf, where = result.summary, params[key], (phase, params)
        at = round(s.fell_at_s, 1) if s.outcome == "fell" else None
        if (
            phase == "single"
            and kf == 0.0
            and params["slope"] == 10.0
            and params["variant"] in ("model", NONE)
        ):
            assert s.success and within("1.33", s.distance_m, 0.05, rel=True), where
            continue
        assert at is not None, (where, s.outcome)
        if params["variant"] == RAW:
            assert at <= 2.1, (where, at)
        if kf == -600.0:
            assert (1.0 <= at <= 1.2) if phase == "single" else (1.2 <= at <= 2.3), (where, at)
        if params["slope"] == -10.0:
            assert 1.0 <= at <= 5.2, (where, at)
        if params["variant"] == LOW_PASS and kf in (0.0, -37.5) and params["slope"] != -10.0:
            assert 3.4 <= at <= 6.9, (where, at)


@pytest.mark.parametrize("slope, walk", [(-5.0, 6), (0.0, 7)])
def test_without_gravity_compensation_a_weak_integral_scuffs_in_some_replicas(
    slope: float, walk: int
) -> None:
    """docs, claim 6's kf maps: `none` at 0.25 times single support's kf, 30 s on -5 and 0
    degrees, meets the criterion in 6 and 7 of 8 replicas (+-1); the others scuff (the page's
    gravity-kf table)."""
    states("gravity-kf", "on -5 and 0 deg: scuffs (walks in 6 and 7 of 8 replicas)")
    sets = {"gravity": "none", "single_support.balance.kf": -37.5, "seconds": 30.0}
    runs = spread(("flat", sets | {"slope_deg": slope}, None)).results
    assert abs(sum(r.success for r in runs) - walk) <= 1
    assert all(r.success or "swing clearance" in r.summary.unmet[0] for r in runs)


def test_the_sagittal_option_finds_the_slope(runs: dict[str, Any]) -> None:
    """docs, the option: from 10 s on, with `square` soles the torso leans 5.7-6.4 degrees
    downhill on +-5 degrees; with `cop` it is within 0.9-1.1 degree of the vertical on all three
    grounds and the mean left ankle pitch is +3.95, -1.11 and -6.35 degrees on -5, 0 and +5
    (bands: +-0.5 degree), as the page's sagittal-posture table states them."""
    states(
        "sagittal-posture",
        "| 5.7-6.4 downhill",
        "| 0.9-1.1 from the vertical",
        "+3.95 / -1.11 / -6.35",
    )
    ankle = 7 + HINGES.index("left_ankle_pitch")  # the scene's qpos: free joint, then HINGES
    for mode in ("square", "cop"):
        walks = plain_walks(runs, mode)
        for (slope, result), pitch_deg in zip(walks.items(), (3.95, -1.11, -6.35), strict=True):
            s = result.series
            late = s["time"] >= 10.0
            downhill = -np.sign(slope) * np.degrees(s["pitch"][late].mean())
            if mode == "square" and slope:
                assert 5.2 <= downhill <= 6.9, (slope, downhill)
            if mode == "cop":
                assert abs(np.degrees(s["pitch"][late].mean())) <= 1.6, slope
                got = np.degrees(s["qpos"][late, ankle].mean())
                assert got == pytest.approx(pitch_deg, abs=0.5), slope
