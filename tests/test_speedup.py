"""Claim 3 at each form's own gains (docs, the claims): each line of the gravity_speedup table
(the fastest settled run of each form, and the paper's gains) is what its run gives: its gains'
run settles, or does not, as the line says, within 0.05 s."""

from __future__ import annotations

import pages
import pytest

from biped_sim.paths import SWEEP_DIR
from biped_sim.sweeping.pool import run_many
from biped_sim.sweeping.spec_file import load_spec


@pytest.mark.slow
def test_each_line_is_its_run() -> None:
    spec = load_spec(SWEEP_DIR / "gravity_speedup.toml")
    lines = [
        [c.strip() for c in line.strip("|").split("|")]
        for line in pages.block("gravity_speedup").splitlines()[2:]
    ]
    assert [c[:2] for c in lines] == [
        ["eq. (2)", "fastest"],
        ["eq. (2)", "the paper's gains"],
        ["eq. (1)", "fastest"],
        ["eq. (1)", "the paper's gains"],
    ]
    runs = {
        (
            r.params["variant"],
            r.params["balance.kp"],
            r.params["balance.kd"],
            r.params["balance.kf"],
        ): r
        for r in spec.runs()
    }
    picked = [runs[c[0], float(c[2]), float(c[3]), float(c[4])] for c in lines]
    results = run_many([spec.job(r.overrides) for r in picked], None)
    for cells, result in zip(lines, results, strict=True):
        if cells[-1] == "did not settle":
            assert not result.success, cells
        else:
            assert result.success and result.summary.settling_s == pytest.approx(
                float(cells[-1]), abs=0.05
            ), (cells, result.summary.settling_s)


def test_the_prose_states_the_tables_times() -> None:
    """docs, the claims: the paragraph below the table gives its four settling times."""
    lines = [
        [c.strip() for c in line.strip("|").split("|")]
        for line in pages.block("gravity_speedup").splitlines()[2:]
    ]
    fast2, paper2, fast1, paper1 = (c[-1] for c in lines)
    text = " ".join((pages.DOCS / "results" / "claims.md").read_text().split())
    assert f"eq. (2) settles in {fast2} s and eq. (1) in {fast1} s" in text
    assert f"({paper2} against {paper1} s)" in text
