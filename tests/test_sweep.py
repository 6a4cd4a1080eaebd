"""Sweeps: specs and their errors, the results file (appended, resumed), local and Dask runs,
a worker that dies, and the success heat map."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from biped_sim.control.stability import kf_window
from biped_sim.errors import ConfigError
from biped_sim.paths import CONTROLLER_DIR, SWEEP_DIR
from biped_sim.run_settings import load_settings
from biped_sim.show.heatmap import axis, facet_grids, success_grid
from biped_sim.show.plots import plot_success, plot_success_facets
from biped_sim.studies.frontier import replicated
from biped_sim.sweeping.edge_replicas import at_edges, own, verdicts
from biped_sim.sweeping.pool import Failed, run_each
from biped_sim.sweeping.registry import STUDIES
from biped_sim.sweeping.results_file import ResultsFile, read_rows
from biped_sim.sweeping.runner import run_sweep, stability_boundary
from biped_sim.sweeping.spec_file import load_spec
from biped_sim.sweeping.study_spec import is_study, load_study

# kf -0.2 falls (outside the Routh-Hurwitz window, a slow lean), 0.14 stands; 2.5 s runs with
# the settling criterion off, so that standing is "ok".
PENDULUM = """
scenario = "pendulum"
seconds = 2.5
[set]
"success.settle" = false
[grid]
"balance.kp" = [5.0, 10.0]
"balance.kf" = [-0.2, 0.14]
"""


def write(tmp_path: Path, text: str, name: str = "spec.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_spec_expands_to_the_grid_times_the_random_draws(tmp_path: Path) -> None:
    spec = load_spec(
        write(
            tmp_path,
            PENDULUM
            + "[random]\nsamples = 3\ndraw_seed = 4\nnoise = [0.0, 2.0]\nseed = [0, 9]\n"
            + "force = [[0.0, 0.0, 0.0], [3.0, 0.0, 0.0]]\n",
        )
    )
    runs = spec.runs()
    assert spec.axes == ["balance.kp", "balance.kf", "noise", "seed", "force"]
    assert len(runs) == 4 * 3 and len({r.key for r in runs}) == 12
    draws = [r.params for r in runs[:3]]
    assert [r.params["noise"] for r in runs[3:6]] == [d["noise"] for d in draws]  # at every point
    assert all(0.0 <= d["noise"] <= 2.0 and isinstance(d["seed"], int) for d in draws)
    assert all(0.0 <= d["force"][0] <= 3.0 and d["force"][1:] == [0.0, 0.0] for d in draws)
    first = runs[0].overrides
    assert first["seconds"] == 2.5 and first["success.settle"] is False
    assert {"noise_n", "seed", "force_n", "balance.kp"} <= first.keys()  # flags -> settings keys
    assert [r.key for r in load_spec(spec.path).runs()] == [r.key for r in runs]  # seeded


VARIANTS = """
[variants]
raw = { gravity = "model", "filter.cutoff_hz" = 0.0 }
"low-passed" = { gravity = "model", "filter.cutoff_hz" = 25.0 }
none = { gravity = "none" }
"""


def test_variants_multiply_the_grid_with_keys_that_change_together(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, PENDULUM + VARIANTS))
    runs = spec.runs()
    assert spec.axes == ["balance.kp", "balance.kf", "variant"]
    assert len(runs) == 4 * 3 and len({r.key for r in runs}) == 12
    assert [r.params["variant"] for r in runs[:3]] == ["raw", "low-passed", "none"]
    low = runs[1].overrides
    assert low["gravity"] == "model" and low["filter.cutoff_hz"] == 25.0 and low["seconds"] == 2.5
    assert "filter.cutoff_hz" not in runs[2].overrides  # none: the file's value
    assert {r.params["balance.kf"] for r in runs if r.params["variant"] == "none"} == {-0.2, 0.14}


CELLS = """
scenario = "pendulum"
seconds = 2.5
edge_replicas = 2
[set]
"success.settle" = false
[cells]
calm = { noise = 0.0 }
"pushed" = { push = [0.05, 0.0, 0.0] }
[variants]
"as is" = {}
"no integral" = { "balance.kf" = 0.0 }
"no gravity" = { gravity = "none" }
"""


def test_cells_cross_the_variants_and_a_variant_is_replicated_where_it_moves_the_first(
    tmp_path: Path,
) -> None:
    spec = load_spec(write(tmp_path, CELLS))
    runs = spec.runs()
    assert spec.axes == ["cell", "variant", "replica"]
    assert [(r.params["cell"], r.params["variant"]) for r in runs[:4]] == [
        ("calm", "as is"),
        ("calm", "no integral"),
        ("calm", "no gravity"),
        ("pushed", "as is"),
    ]
    assert runs[3].overrides == {
        "seconds": 2.5,
        "success.settle": False,
        "push.impulse_ns": [0.05, 0.0, 0.0],
    }
    # calm: "no integral" fails where "as is" succeeds; pushed: every variant agrees
    rows = [
        {
            "overrides": r.overrides,
            "success": r.params["variant"] != "no integral" or r.params["cell"] == "pushed",
        }
        for r in runs
    ]
    edges = {(r.params["cell"], r.params["variant"]) for r in at_edges(spec, rows)}
    assert edges == {("calm", "as is"), ("calm", "no integral")}


def test_a_spec_on_a_base_merges_its_tables_key_by_key(tmp_path: Path) -> None:
    write(tmp_path, PENDULUM, "family.toml")
    spec = load_spec(
        write(tmp_path, 'base = "family.toml"\nseconds = 1.0\n[grid]\n"balance.kd" = [0.5]\n')
    )
    assert spec.axes == ["balance.kp", "balance.kf", "balance.kd"]
    assert len(spec.runs()) == 4 and spec.fixed["seconds"] == 1.0
    shipped = load_spec(SWEEP_DIR / "frontier_noise.toml")  # on sweeps/base/frontier.toml
    assert shipped.axes[0] == "controller" and "variant" in shipped.axes
    assert (
        shipped.edge_replicas == 0
        and load_spec(SWEEP_DIR / "frontier_cross.toml").edge_replicas == 7
    )
    write(tmp_path, 'base = "loop.toml"\n', "loop.toml")
    with pytest.raises(ConfigError, match="base: expected no cycle of base files"):
        load_spec(tmp_path / "loop.toml")


def test_replicas_run_every_run_as_its_replicas(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, PENDULUM.replace("[set]", "replicas = 3\n[set]")))
    runs = spec.runs()
    assert spec.axes == ["balance.kp", "balance.kf", "replica"]
    assert len(runs) == 4 * 3 and [r.params["replica"] for r in runs[:4]] == [1, 2, 3, 1]
    assert [r.overrides["replica"] for r in runs[:3]] == [1, 2, 3]
    assert runs[0].overrides | {"replica": 2} == runs[1].overrides


def test_edge_replicas_are_the_runs_whose_success_differs_from_a_grid_neighbours(
    tmp_path: Path,
) -> None:
    text = PENDULUM.replace("[set]", "edge_replicas = 2\n[set]").replace(
        "-0.2, 0.14", "-0.2, 0.1, 0.14"
    )
    spec = load_spec(write(tmp_path, text))
    assert spec.axes == ["balance.kp", "balance.kf", "replica"]
    runs = spec.runs()  # kp 5 and 10 x kf -0.2, 0.1, 0.14: the grid alone first
    assert len(runs) == 6 and all("replica" not in r.overrides for r in runs)
    rows = [{"overrides": r.overrides, "success": r.params["balance.kf"] > 0} for r in runs[:5]]
    edges = at_edges(spec, rows)  # kp 10, kf 0.14: not run
    assert [
        (r.params["balance.kp"], r.params["balance.kf"], r.params["replica"]) for r in edges
    ] == [
        (5.0, -0.2, 1),
        (5.0, -0.2, 2),
        (5.0, 0.1, 1),
        (5.0, 0.1, 2),
        (10.0, -0.2, 1),
        (10.0, -0.2, 2),
        (10.0, 0.1, 1),
        (10.0, 0.1, 2),
    ]  # kp's neighbours agree; 0.14 has no edge
    assert edges[0].overrides == runs[0].overrides | {"replica": 1}
    # The replicas of kf 0.1 fail in one of two: it is mixed, so kf 0.14 joins the edge; those
    # of -0.2 all fail, as its own run did.
    rows += [{"overrides": r.overrides, "success": r.params["balance.kf"] > 0} for r in edges]
    rows[-1]["success"] = rows[-5]["success"] = False  # kp 10 and 5, kf 0.1, replica 2
    verdict, replicated = verdicts(spec, rows)
    assert verdict[runs[1].key] is None and verdict[runs[0].key] is False
    assert len(replicated) == 4
    again = {(r.params["balance.kp"], r.params["balance.kf"]) for r in at_edges(spec, rows)}
    assert again == {(5.0, -0.2), (5.0, 0.1), (5.0, 0.14), (10.0, -0.2), (10.0, 0.1)}


def test_a_sweep_runs_its_edges_replicas_and_states_each_cell_by_them(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, PENDULUM.replace("[set]", "edge_replicas = 2\n[set]")))
    path, made = run_sweep(spec, tmp_path / "out", workers=2, progress=False)
    rows = read_rows(path)
    assert made == 4 + 4 * 2 and len(own(spec, rows)) == 12  # kf -0.2 falls, 0.14 stands: all edges
    assert run_sweep(spec, tmp_path / "out", workers=2, progress=False)[1] == 0
    cells: dict[tuple[float, float], list[dict[str, Any]]] = {}
    for r in own(spec, rows):  # a cell: its plain run, what the command gives, and its replicas
        cells.setdefault((r["balance.kp"], r["balance.kf"]), []).append(r)
    assert len(cells) == 4
    assert all(
        sorted(r["overrides"].get("replica", 0) for r in c) == [0, 1, 2] for c in cells.values()
    )
    assert {r["outcome"] for k, c in cells.items() if k[1] < 0 for r in c} == {"fell"}


def test_a_replicated_runs_verdict_counts_its_plain_run(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, PENDULUM.replace("[set]", "edge_replicas = 2\n[set]")))
    run = spec.runs()[0]
    rows = [{"overrides": run.overrides, "success": False}] + [
        {"overrides": run.overrides | {"replica": k}, "success": True} for k in (1, 2)
    ]
    verdict, replicated = verdicts(spec, rows)
    assert verdict[run.key] is None and replicated == {run.key}


def test_a_tables_replicated_cell_counts_and_spans() -> None:
    def row(outcome: str, fell_at_s: float | None, distance_m: float) -> dict[str, Any]:
        ok = outcome == "ok"
        return {"outcome": outcome, "fell_at_s": fell_at_s, "distance_m": distance_m} | {
            "success": ok,
            "unmet": "",
        }

    assert replicated([row("ok", None, 3.314), row("ok", None, 3.372)]) == "walks 2/2 3.31-3.37"
    three = [row("fell", 40.21, 1.0), row("ok", None, 2.104), row("fell", 55.13, 1.5)]
    assert replicated(three) == "fell 2/3 40.2-55.1 s; walks 1/3 2.10"


@pytest.mark.parametrize(
    "text, expected",
    [
        ('scenario = "pendulum"\ngrids = {}\n', "spec.toml: grids: unknown key"),
        (
            'scenario = "pendulum"\nreplicas = 2\n[set]\nreplica = 1\n',
            "spec.toml: replica: expected it swept by `replicas` alone, not set too",
        ),
        ('scenario = "pendulum"\nreplicas = -1\n', "spec.toml: replicas: expected greater"),
        (
            'scenario = "pendulum"\nreplicas = 2\nedge_replicas = 2\n',
            "spec.toml: edge_replicas: expected `replicas` or `edge_replicas`, not both",
        ),
        ('scenario = "nope"\n', "spec.toml: scenario: nope: no such scenario file"),
        (
            'scenario = "pendulum"\n[grid]\nslope = [0.0, 40.0]\n',
            "spec.toml: grid.slope: ",  # ...scenarios/pendulum.toml: slope_deg: expected <= 30
        ),
        ('scenario = "pendulum"\n[grid]\n"balance.kq" = [1.0]\n', "balance.kq: unknown key"),
        ('scenario = "pendulum"\n[grid]\nslope = []\n', "grid.slope: expected a non-empty list"),
        ('scenario = "pendulum"\n[grid]\nslope = 3.0\n', "grid.slope: expected a valid list"),
        (
            'scenario = "pendulum"\n[random]\nsamples = 2\nnoise = [2.0, 1.0]\n',
            "random.noise: expected a range [low, high] with low <= high",
        ),
        ('scenario = "pendulum"\n[random]\nnoise = [0.0, 1.0]\n', "random.samples: expected >= 1"),
        ('scenario = "pendulum"\n[set]\nnoise = -1.0\n', "set.noise: "),
        ('scenario = "pendulum"\n[variants]\na = {}\n', "variants.a: expected a table of one"),
        ('scenario = "pendulum"\n[variants]\na = 3\n', "variants.a: expected a valid dict"),
        (
            'scenario = "pendulum"\n[variants]\na = { gravity = "sideways" }\n',
            "spec.toml: variants.a: ",  # ...gravity: expected 'model', 'cop' or 'none'
        ),
        (
            'scenario = "pendulum"\n[grid]\nnoise = [0.0]\n[variants]\na = { noise = 1.0 }\n',
            "variants.a.noise_n: expected a key not in [set], [grid], [random], [variants] or",
        ),
        ('scenario = "pendulum"\n[cells]\na = {}\n', "cells.a: expected a table of one"),
        (
            'scenario = "pendulum"\n[cells]\na = { noise = 1.0 }\n[variants]\nv = { noise = 2.0 }\n',
            "variants.v.noise_n: expected a key not in [set], [grid], [random], [variants] or",
        ),
        (
            'scenario = "pendulum"\n[cells]\na = { noise = 1.0 }\nb = { noise_n = 1.0 }\n',
            "cells.b: expected settings unlike cell 'a''s",
        ),
        (
            'scenario = "pendulum"\n[variants]\na = { noise = 1.0 }\nb = { noise_n = 1.0 }\n',
            "variants.b: expected settings unlike variant 'a''s",
        ),
        (
            'scenario = "pendulum"\ncontroller = "pendulum"\n[grid]\ncontroller = ["stand"]\n',
            "grid.controller: expected the controller at the top level or here, not both",
        ),
        (
            'scenario = "pendulum"\ncontroller = "pendulum"\n[variants]\na = { controller = "stand" }\n',
            "variants.a.controller: expected the controller at the top level or here, not both",
        ),
    ],
)
def test_bad_specs_give_one_line_errors(tmp_path: Path, text: str, expected: str) -> None:
    with pytest.raises(ConfigError) as e:
        load_spec(write(tmp_path, text))
    message = str(e.value)
    assert message.startswith(str(tmp_path)) and expected in message and "\n" not in message


def test_the_cli_turns_a_bad_spec_into_one_line_and_exit_2(tmp_path: Path) -> None:
    spec = write(tmp_path, 'scenario = "pendulum"\n[grid]\nslope = [0.0, 40.0]\n')
    proc = subprocess.run(
        [sys.executable, "-m", "biped_sim.cli", "sweep", str(spec), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
        timeout=120,
    )
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert (
        "grid.slope" in proc.stderr
        and "slope_deg: expected less than or equal to 30" in proc.stderr
    )


def test_a_sweep_appends_each_run_and_resumes_where_it_stopped(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, PENDULUM))
    path, made = run_sweep(spec, tmp_path / "out", workers=2, progress=False)
    rows = read_rows(path)
    assert made == 4 and len(rows) == 4
    by_kf = {(r["balance.kp"], r["balance.kf"]): r for r in rows}
    for kp in (5.0, 10.0):
        assert by_kf[kp, -0.2]["outcome"] == "fell" and 1.0 < by_kf[kp, -0.2]["fell_at_s"] < 2.5
        assert by_kf[kp, 0.14]["outcome"] == "ok" and by_kf[kp, 0.14]["sim_s"] == pytest.approx(2.5)
    assert rows[0]["overrides"]["seconds"] == 2.5 and rows[0]["scenario"] == "pendulum"
    assert run_sweep(spec, tmp_path / "out", workers=2, progress=False)[1] == 0
    # A crash while writing the last row: the cut row is dropped and that run made again.
    text = path.read_text()
    path.write_text(text[: text.rstrip().rfind("\n") + 30])
    assert run_sweep(spec, tmp_path / "out", workers=1, progress=False)[1] == 1
    again = read_rows(path)
    assert len(again) == 4 and {r["overrides"]["balance.kf"] for r in again} == {-0.2, 0.14}


def test_a_results_file_of_another_sweep_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "r.csv"
    ResultsFile(path, ["slope"])
    with pytest.raises(ConfigError, match="expected the columns scenario, controller, noise"):
        ResultsFile(path, ["noise"])


@pytest.mark.slow
def test_the_same_sweep_runs_on_a_dask_cluster(tmp_path: Path) -> None:
    from dask.distributed import LocalCluster

    spec = load_spec(write(tmp_path, PENDULUM))
    local, _ = run_sweep(spec, tmp_path / "local", workers=2, progress=False)
    with LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
    ) as cluster:
        remote, made = run_sweep(
            spec, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False
        )
    assert made == 4

    def outcomes(path: Path) -> dict:
        return {
            (r["balance.kp"], r["balance.kf"]): (r["outcome"], r["fell_at_s"])
            for r in read_rows(path)
        }

    assert outcomes(remote) == outcomes(local)


def _exit_on_two(x: int) -> int:
    """Kill the worker process on item 2, as a segfault or the OOM killer would."""
    if x == 2:
        os._exit(3)
    return x * 10


def _raise_on_one(x: int) -> int:
    if x == 1:
        raise ValueError("bad item")
    return x


def test_a_worker_that_dies_is_recorded_as_failed_and_the_rest_go_on() -> None:
    out = dict(run_each(_exit_on_two, list(range(6)), workers=2))
    assert sorted(out) == list(range(6))
    assert isinstance(out[2], Failed) and "BrokenProcessPool" in out[2].error
    assert {i: v for i, v in out.items() if i != 2} == {0: 0, 1: 10, 3: 30, 4: 40, 5: 50}


@pytest.mark.slow
def test_a_dask_worker_that_dies_is_recorded_as_failed_and_the_rest_go_on() -> None:
    """On a cluster of worker processes, Dask gives up on the jobs of a worker that died (here at
    the first death); the one that dies again alone is failed, the one beside it reruns."""
    import dask
    from dask.distributed import Client, LocalCluster

    with (
        dask.config.set({"distributed.scheduler.allowed-failures": 0}),
        LocalCluster(n_workers=1, threads_per_worker=2, dashboard_address=None) as cluster,
        Client(cluster.scheduler_address) as client,
    ):
        out = dict(run_each(_exit_on_two, [0, 1, 2, 3], 2, lambda: client.get_executor(pure=False)))
    assert isinstance(out[2], Failed) and "KilledWorker" in out[2].error
    assert {i: v for i, v in out.items() if i != 2} == {0: 0, 1: 10, 3: 30}


def test_a_job_that_raises_is_recorded_as_failed() -> None:
    out = dict(run_each(_raise_on_one, [0, 1, 2], workers=2))
    assert out[1] == Failed("ValueError: bad item") and out[0] == 0 and out[2] == 2


def test_vector_and_category_axes() -> None:
    label, f, numeric = axis("push", [[0.0, 1.0, 0.0], [0.0, -2.0, 0.0]])
    assert (label, f([0.0, -2.0, 0.0]), numeric) == ("push y", -2.0, True)
    label, f, numeric = axis("faults", [[], [{"cell": 0, "kind": "dead"}]])
    assert not numeric and f([]) == "[]"


def test_the_success_grid_counts_runs_ok_per_cell_and_plots(tmp_path: Path) -> None:
    rows = [
        {"slope": s, "push": [0.0, p, 0.0], "outcome": o}
        for s, p, o in [
            (0, 1, "ok"),
            (0, 1, "fell"),
            (5, 1, "ok"),
            (0, 2, "diverged"),
            (5, 2, "ok"),
        ]
    ]
    grid = success_grid(rows, "slope", "push")
    assert grid.labels == ("slope", "push y") and grid.x_values == [0.0, 5.0]
    assert grid.hits.tolist() == [[1, 1], [0, 1]] and grid.runs.tolist() == [[2, 1], [1, 1]]
    plot_success(grid, tmp_path / "map.png", "test")
    assert (tmp_path / "map.png").stat().st_size > 10_000


def test_the_grid_counts_by_the_success_criterion_and_splits_into_facets(tmp_path: Path) -> None:
    """`success`: runs that met the criterion, not runs that merely did not fall; facets: one
    grid per value of a third parameter, all on the values of the whole sweep."""
    rows = [
        {"slope": s, "kf": k, "form": f, "outcome": o, "success": ok}
        for s, k, f, o, ok in [
            (0, 1, "model", "ok", True),
            (5, 1, "model", "ok", False),  # walked too slowly: ok, not a success
            (0, 2, "model", "fell", False),
            (0, 1, "none", "ok", True),
            (5, 2, "none", "ok", True),
        ]
    ]
    assert success_grid(rows, "slope", "kf").hits.tolist() == [[2, 1], [0, 1]]
    grid = success_grid(rows, "slope", "kf", "success")
    assert grid.hits.tolist() == [[2, 0], [0, 1]] and grid.measure == "success"
    assert grid.standing.tolist() == [[2, 1], [0, 1]]  # the cell at +5 holds a run that walked
    assert grid.shares()[:, 0, 1].tolist() == [0, 1, 0]  # ... which did not fall
    panels = facet_grids(rows, "slope", "kf", "form", "success")
    assert [label for label, _ in panels] == ["form = model", "form = none"]
    (_, model), (_, none) = panels
    assert model.x_values == none.x_values == [0.0, 5.0] and model.y_values == [1.0, 2.0]
    assert model.hits.tolist() == [[1, 0], [0, 0]] and model.runs.tolist() == [[1, 1], [1, 0]]
    assert none.hits.tolist() == [[1, 0], [0, 1]] and none.runs.tolist() == [[1, 0], [0, 1]]
    assert [label for label, _ in facet_grids(rows, "form", "kf", "slope")] == [
        "slope = 0",
        "slope = 5",
    ]
    plot_success_facets(panels, tmp_path / "facets.png", "test")
    assert (tmp_path / "facets.png").stat().st_size > 10_000


def test_a_pendulum_gains_sweep_gets_the_routh_hurwitz_window(tmp_path, pendulum_params) -> None:
    spec = load_spec(write(tmp_path, PENDULUM))
    (label, kp, upper), (_, _, lower) = stability_boundary(
        spec, "balance.kp", "balance.kf", [5, 10]
    )
    assert "Routh-Hurwitz" in label and kp[0] <= 5 and kp[-1] >= 10 and np.all(lower == 0)
    i = np.argmin(abs(kp - 10.0))
    assert upper[i] == pytest.approx(kf_window(pendulum_params, kp[i], 1.0, 3.0, 0.0)[1])
    (_, kf, kp_again), _ = stability_boundary(spec, "balance.kf", "balance.kp", [5, 10])
    assert np.array_equal(kp_again, kp) and np.array_equal(kf, upper)
    assert stability_boundary(spec, "balance.kp", "noise", [5, 10]) == ()


def test_the_sweep_command_writes_the_results_and_the_heat_map(tmp_path: Path) -> None:
    from biped_sim.cli import main

    spec, png = write(tmp_path, PENDULUM, "gains.toml"), tmp_path / "map.png"
    argv = ["sweep", str(spec), "--out", str(tmp_path / "out"), "--workers", "2", "--quiet"]
    assert main([*argv, "--plot", str(png)]) == 0
    assert len(read_rows(tmp_path / "out" / "gains.csv")) == 4 and png.stat().st_size > 10_000
    assert main([*argv, "--plot", str(png), "--axes", "balance.kp,noise"]) == 2


@pytest.mark.parametrize("path", sorted(SWEEP_DIR.glob("*.toml")), ids=lambda p: p.stem)
def test_the_shipped_specs_are_valid(path: Path) -> None:
    """Each shipped spec loads and sweeps; a spec with an analysis may be small, and a study's
    runs are its `[study]` table's (tests/test_study_spec.py)."""
    if is_study(path):
        assert load_study(path).analysis in STUDIES
        return
    spec = load_spec(path)
    assert len(spec.runs()) >= (3 if spec.analysis else 10) and spec.axes


def test_a_specs_controller_paths_are_from_its_folder_and_names_are_shipped_controllers(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "specs").mkdir()
    (tmp_path / "elsewhere").mkdir()
    mine = tmp_path / "specs" / "mine.toml"
    mine.write_text((CONTROLLER_DIR / "pendulum.toml").read_text())
    monkeypatch.chdir(tmp_path / "elsewhere")  # where neither spec is
    shipped = load_spec(SWEEP_DIR / "compare_controllers.toml")
    own = load_spec(
        write(tmp_path / "specs", PENDULUM + 'controller = ["pendulum", "mine.toml"]\n', "two.toml")
    )
    example = (SWEEP_DIR.parent / "examples" / "cop_stepper.toml").resolve()
    for spec, paths in (
        (shipped, {CONTROLLER_DIR / "walk.toml", example}),
        (own, {CONTROLLER_DIR / "pendulum.toml", mine}),
    ):
        assert {load_settings(*spec.job(r.overrides))[3] for r in spec.runs()} == paths
    assert {r.params["controller"] for r in own.runs()} == {"pendulum", "mine.toml"}  # as written
    nope = f"grid.controller: {tmp_path / 'specs' / 'nope.toml'}: no such controller file"
    with pytest.raises(ConfigError, match=re.escape(nope)):
        load_spec(write(tmp_path / "specs", PENDULUM + 'controller = ["nope.toml"]\n'))


def test_an_unreachable_scheduler_is_bad_input(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, PENDULUM))
    with pytest.raises(ConfigError, match="--scheduler: nowhere: expected a Dask scheduler"):
        run_sweep(spec, tmp_path / "out", scheduler="nowhere", progress=False)


@pytest.mark.parametrize(
    "flags, expected",
    [
        (["--measure", "walks"], "--measure: walks: expected one of ok, success"),
        (["--facet", "balance.kd"], "--facet: balance.kd: expected with --plot FILE"),
        (["--measure", "success"], "--measure: success: expected with --plot FILE"),
        (
            ["--plot", "m.png", "--facet", "balance.kp"],
            (
                "--facet: balance.kp: expected a swept parameter other than the heat map's axes "
                "(balance.kd)"
            ),
        ),
        (
            ["--plot", "m.png", "--facet", "noise"],
            "--facet: noise: expected a swept parameter other than the heat map's axes",
        ),
    ],
)
def test_bad_measure_or_facet_is_one_line_and_exit_2_before_any_run(
    tmp_path: Path, capsys, flags: list[str], expected: str
) -> None:
    from biped_sim.cli import main

    spec = write(tmp_path, PENDULUM + '"balance.kd" = [1.0, 1.5]\n', "gains.toml")
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--quiet", *flags]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"biped-sim: error: {expected}")
    assert len(err.strip().splitlines()) == 1 and not out.exists()  # before any run


def test_the_sweep_command_maps_success_in_facets(tmp_path: Path) -> None:
    from biped_sim.cli import main

    spec, png = write(tmp_path, PENDULUM + VARIANTS, "gains.toml"), tmp_path / "map.png"
    argv = ["sweep", str(spec), "--out", str(tmp_path / "out"), "--workers", "2", "--quiet"]
    assert main([*argv, "--plot", str(png), "--measure", "success", "--facet", "variant"]) == 0
    rows = read_rows(tmp_path / "out" / "gains.csv")
    assert [r["variant"] for r in rows].count("none") == 4 and len(rows) == 12
    assert png.stat().st_size > 10_000
