"""What carries the walk (docs/results/attribution.md): the analysis's table of a spec's cells
and variants, and the page's cells held by their runs (the slow tier reruns them: a cell whose
run moves fails here)."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pages
import pytest

from biped_sim.errors import AnalysisError
from biped_sim.paths import SWEEP_DIR
from biped_sim.studies.attribution import figure, tabulate, terse
from biped_sim.sweeping.pool import figures, run_many
from biped_sim.sweeping.replicas import replicas
from biped_sim.sweeping.spec_file import load_spec

SPEC = """
scenario = "pendulum"
seconds = 2.5
edge_replicas = 1
analysis = "attribution"
[cells]
calm = { noise = 0.0 }
pushed = { push = [0.05, 0.0, 0.0] }
[variants]
"as is" = {}
"no integral" = { "balance.kf" = 0.0 }
"""


def row(variant: str, cell_: str, ok: bool, distance: float, replica: int = 0) -> dict[str, Any]:
    return {
        "variant": variant,
        "cell": cell_,
        "replica": replica,
        "outcome": "ok" if ok else "fell",
        "fell_at_s": None if ok else 1.25,
        "success": ok,
        "distance_m": distance,
        "unmet": "" if ok else "fell",
    }


def test_the_table_says_where_an_element_is_needed(tmp_path: Path) -> None:
    path = tmp_path / "spec.toml"
    path.write_text(SPEC)
    spec = load_spec(path)
    rows = [
        row("as is", "calm", True, 0.0),
        row("as is", "calm", True, 0.0, replica=1),
        row("no integral", "calm", False, 0.0),
        row("no integral", "calm", True, 0.0, replica=1),
        row("as is", "pushed", False, 0.0),
        row("no integral", "pushed", True, 0.0),
    ]
    made = tabulate(spec, rows)
    lines = made.table.splitlines()
    assert lines[0] == "| switched off (2.5 s) | `--set` | calm | pushed | needed in |"
    assert lines[2] == "| as is | none | 2/2 0.00 | fell |  |"
    assert lines[3] == "| no integral | `balance.kf=0` | 1/2 fell | 0.00 | 1; in the way in 1 |"
    assert made.data["rows"][1]["detail"] == {"calm": "1.2 s", "pushed": ""}
    figure(made.data, str(tmp_path / "grid.png"))
    assert (tmp_path / "grid.png").stat().st_size > 5_000
    path.write_text(SPEC.replace('"as is" = {}', '"as is" = { "balance.kp" = 1.0 }'))
    with pytest.raises(AnalysisError, match="the first variant empty"):
        tabulate(load_spec(path), rows)


def table(marker: str) -> dict[tuple[str, str], str]:
    """The page's table between `marker`'s markers: each (element, cell)'s text."""
    lines = pages.block(marker).strip().splitlines()
    heads = [c.strip() for c in lines[0].strip("|").split("|")][2:-1]
    out = {}
    for line in lines[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        out |= {(cells[0], h): text for h, text in zip(heads, cells[2:-1], strict=True)}
    return out


CELL = re.compile(r"(?:(?P<met>\d+)/(?P<of>\d+) )?(?P<plain>.+)")
"""A cell: its plain run ("3.19", "drift+clearance", "fell"), after the count of its runs that
meet the criterion where it was replicated ("7/8 fell")."""
HELD = {
    "attribution": [
        ("as is", "0 deg"),
        ("as is", "3 N left"),
        ("double support's CoP integral", "0 deg"),
        ("double support's CoP integral", "3 N left"),
        ("double support's kp, kd (the CoM quintic)", "0 deg"),
        ("double support's reference held (phi at its start)", "0 deg"),
        ("single support's integral", "0 deg"),
        ("single support's integral", "0.5 kg"),
        ("the gravity term (eq. 1, every law)", "cross -4 deg"),
        ("double support's gravity term", "3 N right"),
        ("single support's gravity term", "0 deg"),
    ],
    "attribution_paper": [
        ("as is", "0 deg"),
        ("as is", "+5 deg"),
        ("as is", "-5 deg"),
        ("as is", "0.5 kg"),
        ("single support's integral", "3 N right"),
        ("single support's gravity term", "0.5 kg"),
        ("the low-pass on M g P_CoP", "0 deg"),
        ("the gravity term (eq. 1, every law)", "0 deg"),
        ("the gravity term (eq. 1, every law)", "+5 deg"),
        ("the gravity term (eq. 1, every law)", "-5 deg"),
    ],
    "attribution_tuned": [
        ("as is", "cross +6 on +5"),
        ("the grip-gated swing", "0 deg"),
        ("the sagittal CoP law", "-12 deg"),
    ],
}
"""The cells of each attribution table the slow tier runs again: the file as it is on the
paper's grounds and under the lateral force, and the elements the page's prose names."""


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(HELD))
def test_the_pages_cells_are_what_their_runs_give(name: str) -> None:
    """Each held cell's plain run (replica 0, what the command gives) states its cell's plain
    text to the character; a replicated cell's count of runs meeting the criterion leaves room
    for the plain run's verdict."""
    spec = load_spec(SWEEP_DIR / f"{name}.toml")
    page = table(name)
    by = {(r.params["variant"], r.params["cell"]): r for r in spec.runs()}
    held = HELD[name]
    results = run_many([spec.job(by[k].overrides) for k in held], None)
    for key, result in zip(held, results, strict=True):
        text, made = page[key], figures(result)
        found = CELL.fullmatch(text)
        assert found and found["plain"] == terse([made]), (key, terse([made]), text)
        if found["met"] is not None:
            met, of = int(found["met"]), int(found["of"])
            assert (met >= 1) if made["success"] else (met < of), (key, text)


def test_the_claims_page_states_the_paper_tables_cells() -> None:
    """docs, the claims: paper.toml with no gravity term walks 0, +5 and -5 degrees (the
    distances its table's cells give), and the raw `M g P_CoP` falls on each in every run."""
    page = table("attribution_paper")
    grounds = ("0 deg", "+5 deg", "-5 deg")
    walks = [page["the gravity term (eq. 1, every law)", g] for g in grounds]
    assert all(re.fullmatch(r"\d+\.\d\d", w) for w in walks), walks
    claims = (pages.DOCS / "results" / "claims.md").read_text()
    assert f"({walks[0]}, {walks[1]} and {walks[2]} m)" in " ".join(claims.split())
    assert all(page["the low-pass on M g P_CoP", g] == "0/8 fell" for g in grounds)
    assert "the raw `M g P_CoP` falls on every ground" in " ".join(claims.split())


@pytest.mark.slow
def test_the_papers_raw_slope_form_falls_within_1_5_s() -> None:
    """docs, the claims: paper.toml's raw `M g P_CoP` (its low-pass off) falls on 0, +5 and -5
    degrees within 1.5 s in each of the table's eight runs (the plain run and its replicas)."""
    spec = load_spec(SWEEP_DIR / "attribution_paper.toml")
    raw = [r for r in spec.runs() if r.params["variant"] == "the low-pass on M g P_CoP"]
    jobs = [spec.job(r.overrides) for r in raw if r.params["cell"] in ("0 deg", "+5 deg", "-5 deg")]
    assert len(jobs) == 3
    results = run_many([j for job in jobs for j in (job, *replicas(job, 7))], None)
    assert all(r.outcome == "fell" and round(r.fell_at_s, 1) <= 1.5 for r in results)
