"""The physics convergence study: its judge, a shrunken run of it, and the default physics against
the fine reference on a short walk."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pages
import pytest

from biped_sim.api import load_scenario, simulate
from biped_sim.cli import main
from biped_sim.sim.model import load_scene, physics_of
from biped_sim.studies.convergence import (
    REFERENCE,
    TOLERANCES,
    compare,
    judge_candidates,
    noise_floor,
)
from biped_sim.studies.convergence_table import study_table

pytestmark = (
    pytest.mark.slow
)  # the whole suite runs it; the quick tier (-m "not slow") leaves it out


def _walk(**changes: Any) -> dict[str, Any]:
    case = {
        "case": "flat",
        "outcome": "ok",
        "success": True,
        "fell_at_s": None,
        "physics_s": 1.0,
        "steps": 20,
        "distance_m": 1.0,
        "lateral_m": 0.0,
        "clearance_mm": 16.0,
        "cop_rms_mm": 38.0,
        "lag_ms": 20.0,
        "slip_mm": 1.0,
    }
    return case | changes


@pytest.mark.parametrize(
    ("changes", "within"),
    [
        ({"distance_m": 1.019, "steps": 21, "clearance_mm": 16.9, "cop_rms_mm": 37.1}, True),
        ({"distance_m": 1.021}, False),
        ({"steps": 22}, False),
        ({"clearance_mm": 14.9}, False),
        ({"cop_rms_mm": 39.1}, False),
        ({"outcome": "fell", "fell_at_s": 30.0}, False),
        ({"success": False}, False),
        ({"lag_ms": 60.0, "slip_mm": 5.0, "lateral_m": 0.05}, True),  # reported, not judged
    ],
)
def test_a_candidate_is_within_tolerance_only_with_every_outcome_and_metric(
    changes: dict[str, Any], within: bool
) -> None:
    got = compare([_walk()], [_walk(physics_s=0.4, **changes)], [dict.fromkeys(TOLERANCES, 0.0)])
    assert got["within"] is within
    assert got["physics_cost"] == pytest.approx(0.4)


def test_the_references_own_noise_floor_widens_a_tolerance_where_it_is_wider() -> None:
    """Perturbed replicas of the reference moved the steps by 3 and one of them fell: a
    candidate 3 steps off is within, and its outcome in a case whose replicas ended differently
    is not judged."""
    ref = [_walk(), _walk(case="steep")]
    replicas = [
        [_walk(steps=23), _walk(case="steep")],
        [_walk(steps=18), _walk(case="steep", outcome="fell", fell_at_s=40.0)],
    ]
    floor = noise_floor(ref, replicas)
    assert floor[0]["steps"] == 3 and floor[1] is None
    candidate = [_walk(steps=23), _walk(case="steep", outcome="fell", fell_at_s=10.0)]
    assert compare(ref, candidate, floor)["within"]
    assert not compare(ref, [_walk(steps=24), candidate[1]], floor)["within"]


SHRUNKEN = """
base = "convergence"
[study]
walk_s = 3.0
posture_s = 3.0
rh_s = 2.0
timed_s = 1.0
rh_kp = [10.0]
walks = [{ name = "flat", scenario = "flat" }]
pushes = []
stands = []
postures = [{ force_x_n = 3.0, force_z_n = 0.0 }]
grid = [
  { timestep_s = 0.00025, cone = "elliptic", impratio = 100.0 },  # the reference, run once
  { timestep_s = 0.0005, cone = "elliptic", impratio = 100.0 },
  { timestep_s = 0.001, cone = "elliptic", impratio = 100.0 },
]
solver = [{ iterations = 10 }]
"""


def test_the_study_chooses_the_cheapest_candidate_within_tolerance(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A shrunken library (a 3 s walk, one eq. (15) posture, one Routh-Hurwitz row) under the
    reference and two candidates, then the solver stage on the cheaper: `biped-sim sweep` on a
    spec laid on the shipped one, then again on its saved study, judged without running."""
    spec = tmp_path / "small.toml"
    spec.write_text(SHRUNKEN)
    argv = ["sweep", str(spec), "--out", str(tmp_path), "--workers", "2", "--quiet"]
    assert main([*argv, "--json", str(tmp_path / "judged.json")]) == 0
    out = json.loads((tmp_path / "judged.json").read_text())
    assert json.loads((tmp_path / "small.json").read_text())["rows"] == out["rows"]
    assert "the study's runs, judged" in capsys.readouterr().out
    assert main(argv) == 0
    assert "the saved study judged again" in capsys.readouterr().out
    assert len(out["replicas"]) == 3 and len(out["floor"]) == 10
    assert [r["physics"] for r in out["rows"]] == [
        REFERENCE,
        REFERENCE | {"timestep_s": 0.0005},
        REFERENCE | {"timestep_s": 0.001},
        out["rows"][-1]["physics"],
    ]
    assert len(out["rows"][0]["cases"]) == 1 + 1 + 8
    within = [r["physics"] for r in out["rows"] if r["within"]]
    timed = {str(t["physics"]): t["time_x_ref"] for t in out["timed"]}
    assert list(timed) == [str(p) for p in within] and timed[str(REFERENCE)] == 1.0
    # the cheapest timed, unless the MJCF's own physics (0.5 ms here) saves no more than 10 %
    own = REFERENCE | {"timestep_s": 0.0005}
    cheapest = min(within, key=lambda p: timed[str(p)])
    mjcf_wins = own in within and timed[str(cheapest)] > 0.9 * timed[str(own)]
    assert out["chosen"] == (own if mjcf_wins else cheapest)
    assert out["rows"][0]["physics_cost"] == 1.0


def test_the_default_physics_walks_as_the_reference_within_the_studys_tolerances() -> None:
    """10 s on flat ground under the MJCF's physics and under the fine reference."""
    default = simulate(load_scenario("flat", seconds=10.0)).summary
    overrides = {f"physics.{k}": v for k, v in REFERENCE.items()}
    reference = simulate(load_scenario("flat", overrides, seconds=10.0)).summary
    assert default.physics == physics_of(load_scene("biped"))
    assert default.outcome == reference.outcome == "ok"
    assert abs(default.steps - reference.steps) <= TOLERANCES["steps"]
    distance = 100 * abs(default.distance_m / reference.distance_m - 1)
    assert distance <= TOLERANCES["distance_pct"]
    for key, tol in (("min_swing_clearance_mm", "clearance_mm"), ("cop_ds_rms_mm", "cop_rms_mm")):
        assert abs(default.get(key) - reference.get(key)) <= TOLERANCES[tol]


def test_the_readmes_table_is_the_saved_studys_judged_today() -> None:
    """The docs' convergence table (all but the timings) and the numbers its text quotes, from
    docs/convergence.json: the MJCF's 0.5 ms elliptic physics is the only candidate cheaper
    than the reference within tolerance."""
    root = Path(__file__).resolve().parents[1]
    out = judge_candidates(json.loads((root / "docs" / "convergence.json").read_text()))
    table = study_table(out | {"timed": [], "chosen": REFERENCE})
    readme = pages.text()
    shown = readme.split("<!-- convergence:start -->")[1].split("<!-- convergence:end -->")[0]
    assert [line for line in table.splitlines() if line.startswith("|")] == [
        line for line in shown.splitlines() if line.startswith("|")
    ]
    rows = {str(r["physics"]): r for r in out["rows"]}

    def row(**changes: Any) -> dict[str, Any]:
        return rows[str(REFERENCE | changes)]

    def case(r: dict[str, Any], name: str) -> dict[str, Any]:
        return next(c for c in r["cases"] if c["case"] == name)

    within = [r["physics"] for r in out["rows"] if r["within"]]
    assert within[:2] == [REFERENCE, REFERENCE | {"timestep_s": 0.0005}]
    assert all(p["timestep_s"] == 0.0005 and p["cone"] == "elliptic" for p in within[1:])
    # the noise floor: 2 steps, 3.1 % distance, 0.8 mm clearance, 1.8 mm CoP RMS, 56 mm drift
    floor = out["floor_max"]
    assert floor["steps"] == 2 and floor["distance_pct"] == pytest.approx(3.06, abs=0.05)
    assert floor["clearance_mm"] == pytest.approx(0.8, abs=0.05)
    assert floor["cop_rms_mm"] == pytest.approx(1.83, abs=0.05)
    assert floor["lateral_mm"] == pytest.approx(56, abs=1) and floor["fall_s"] <= 2.55
    default = row(timestep_s=0.0005)["deviation"]
    assert default["steps"] == 2 and default["distance_pct"] == pytest.approx(1.61, abs=0.05)
    assert default["cop_rms_mm"] == pytest.approx(0.87, abs=0.05)
    # 1 ms elliptic: the -5 deg CoP RMS 37.4 -> 39.1 mm, the 3 N s push's distance 3.7 %
    one_ms = row(timestep_s=0.001)
    ref_down, down = case(out["rows"][0], "-5 deg"), case(one_ms, "-5 deg")
    assert (ref_down["cop_rms_mm"], down["cop_rms_mm"]) == pytest.approx((37.4, 39.1), abs=0.05)
    assert ("distance_pct", pytest.approx(3.67, abs=0.05), "push 3 N s left") in one_ms["beyond"]
    # pyramidal cones: CoP RMS 1.1-7.0 mm, distance up to 8 %
    pyramidal = [r["deviation"] for r in out["rows"] if r["physics"]["cone"] == "pyramidal"]
    assert max(d["cop_rms_mm"] for d in pyramidal) == pytest.approx(6.97, abs=0.05)
    assert max(d["distance_pct"] for d in pyramidal) == pytest.approx(8.4, abs=0.05)
    # impratio 1 at 0.5 ms: the 3 N s push falls
    assert row(timestep_s=0.0005, impratio=1.0)["differ"] == ["push 3 N s left"]
    # the solver: 20 iterations change the friction walk only; 10 the -5 deg CoP by 1.25 mm; 5
    # eight outcomes; a looser tolerance the pushed walk's CoP RMS by 2.3-2.8 mm
    base = out["rows"][0]["cases"]
    twenty = row(timestep_s=0.0005, iterations=20)["cases"]
    default_cases = row(timestep_s=0.0005)["cases"]
    changed = [
        a["case"]
        for a, b in zip(default_cases, twenty, strict=True)
        if a != b | {"physics_s": a["physics_s"]}
    ]
    assert changed == ["friction 0.5"] and len(base) == 53
    ten = row(timestep_s=0.0005, iterations=10)["beyond"]
    assert [(k, c) for k, _, c in ten] == [("cop_rms_mm", "-5 deg")] and ten[0][1] == pytest.approx(
        1.25, abs=0.01
    )
    assert len(row(timestep_s=0.0005, iterations=5)["differ"]) == 8
    for tol, value in ((1e-6, 2.84), (1e-4, 2.28)):
        assert row(timestep_s=0.0005, tolerance=tol)["deviation"]["cop_rms_mm"] == pytest.approx(
            value, abs=0.01
        )
    # 1 ms pyramidal, impratio 1: within on flat ground, not on +5 or +15 degrees
    fast = row(timestep_s=0.001, cone="pyramidal", impratio=1.0)
    flat, ref_flat = case(fast, "flat"), case(out["rows"][0], "flat")
    assert abs(flat["distance_m"] / ref_flat["distance_m"] - 1) < 0.006
    assert abs(flat["cop_rms_mm"] - ref_flat["cop_rms_mm"]) < 0.45
    beyond = {(k, c): v for k, v, c in fast["beyond"]}
    assert beyond[("cop_rms_mm", "+5 deg")] == pytest.approx(1.96, abs=0.01)
    assert beyond[("distance_pct", "+15 deg")] == pytest.approx(3.03, abs=0.01)
