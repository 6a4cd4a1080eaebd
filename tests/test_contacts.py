"""The contacts' chatter (docs: the contacts' chatter): its table is what `biped-sim sweep
contacts` writes, and the page's claims hold: the chatter is the same at a quarter of the
timestep and mostly gone under softer cells, which walk the same; the solver's iterations; the
standing creep under each contact."""

from __future__ import annotations

import importlib.util
import sys
from typing import Any

import pages
import pytest

from biped_sim.paths import SWEEP_DIR
from biped_sim.sweeping.pool import figures, run_many
from biped_sim.sweeping.registry import ANALYSES
from biped_sim.sweeping.runner import analyse, kept_for, spec_row
from biped_sim.sweeping.spec_file import load_spec

pytestmark = pytest.mark.slow

MJCF, FINE = "MJCF: solimp 0.95 0.99, 0.5 ms", "MJCF, 0.25 ms"
SOFT, SOFT_1000 = "solimp 0.5 0.9", "solimp 0.5 0.9, impratio 1000"
SOFTER = {"physics.contact_solimp": [0.5, 0.9, 0.001]}


@pytest.fixture(scope="module")
def table() -> Any:
    spec = load_spec(SWEEP_DIR / "contacts.toml")
    runs = spec.runs()
    results = run_many([spec.job(r.overrides) for r in runs])
    keep = kept_for(ANALYSES["contacts"])
    return analyse(
        spec, [spec_row(spec, r, figures(x, **keep)) for r, x in zip(runs, results, strict=True)]
    )


def test_the_pages_table_is_what_the_command_writes(table: Any) -> None:
    assert pages.block("contacts") == table.table, (
        "the contacts table differs from its runs: regenerate it with "
        "`biped-sim sweep contacts --page`"
    )


def test_the_chatter_is_the_contacts_and_softer_cells_remove_it(table: Any) -> None:
    rows = {(r["contacts"], r["slope_deg"]): r for r in table.data["rows"]}
    for slope in (-5.0, 0.0, 5.0):
        mjcf, fine = rows[(MJCF, slope)], rows[(FINE, slope)]
        assert 35.0 <= mjcf["cop_jump_p95_mm"] <= 62.0, mjcf  # "from 38.0-58.4"
        assert abs(fine["cop_jump_p95_mm"] / mjcf["cop_jump_p95_mm"] - 1) <= 0.09  # "same"
        for soft in (rows[(SOFT, slope)], rows[(SOFT_1000, slope)]):
            assert soft["cop_jump_p95_mm"] <= 7.5, soft  # "to 2.8-7.1 mm/ms"
            assert soft["cop_chatter_rms_mm"] <= 0.6 * mjcf["cop_chatter_rms_mm"]
            assert abs(soft["steps"] - mjcf["steps"]) <= 1  # "the same within a step"
            assert 1.0 <= mjcf["cop_ds_rms_mm"] - soft["cop_ds_rms_mm"] <= 3.5
            assert 36.5 <= mjcf["cop_ds_rms_mm"] <= 39.5  # "36.7-39.1 mm"


def _profile() -> Any:
    path = pages.ROOT / "benchmarks" / "period_profile.py"
    spec = importlib.util.spec_from_file_location("period_profile", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["period_profile"] = module
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(
    ("sets", "double", "single"), [({}, 4.4, 2.2), (SOFTER, 1.2, 1.2)], ids=["MJCF", "softer"]
)
def test_the_chatter_costs_solver_iterations(
    sets: dict[str, Any], double: float, single: float
) -> None:
    iterations = _profile().profile("flat", 5.0, sets)["iterations"]
    assert iterations["double"]["mean"] == pytest.approx(double, abs=0.05)
    assert iterations["single"]["mean"] == pytest.approx(single, abs=0.05)


@pytest.mark.parametrize(
    ("sets", "slip_um"),
    [({}, 9.0), (SOFTER, 159.0), (SOFTER | {"physics.impratio": 1000.0}, 16.0)],
    ids=["MJCF", "softer", "softer, impratio 1000"],
)
def test_softer_cells_let_a_standing_robot_creep(sets: dict[str, Any], slip_um: float) -> None:
    (result,) = run_many([("stand", {"slope_deg": 5.0, "seconds": 20.0} | sets, None)])
    assert 1000.0 * result.summary.max_slip_mm == pytest.approx(slip_um, rel=0.1, abs=0.5)
