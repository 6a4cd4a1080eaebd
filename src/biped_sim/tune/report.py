"""What a search leaves in its folder: `best.toml` (the best trial as a controller file: the
base and the keys it changed), `summary.json`, `report.md` (the best file and the base side by
side on the training cells and on the held-out ones, which the search never saw) and its plots
(`history.png`, `slices.png`, `importances.png`)."""

from __future__ import annotations

import json
import os
import warnings
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import optuna
import optuna.visualization.matplotlib as views
import tomli_w
from optuna.trial import FrozenTrial, TrialState

from biped_sim.outputs import write_json
from biped_sim.paths import CONTROLLER_DIR
from biped_sim.settings_files import apply_overrides
from biped_sim.studies.frontier import cells as cell_text
from biped_sim.sweeping.pool import Failed, pool_size, run_each, run_figures
from biped_sim.tune.score import MORE, CellResult, cell_result, trial_value
from biped_sim.tune.spec import Cell, TuneSpec
from biped_sim.tune.study import STORAGE, finished, with_params

HELD_OUT = "held_out.json"
"""The held-out cells' runs, by the controller keys they ran with (a resumed search's report
runs only what is new)."""


def best_toml(spec: TuneSpec, trial: FrozenTrial, out: Path) -> str:
    """The best trial as a controller file: `base` (the spec's controller, a shipped name or a
    path from `out`) and the keys it set, as tables."""
    base = spec.controller
    if Path(base).suffix == ".toml" or not (CONTROLLER_DIR / f"{base}.toml").is_file():
        base = os.path.relpath(base, out.resolve())
    tables = {"base": base} | apply_overrides({}, dict(sorted(trial.params.items())), "best.toml")
    head = (
        f"# The best trial (number {trial.number}, value {trial.value:.4f}) of the tune spec "
        f"{spec.path.name}: its base and the keys the search set.\n"
    )
    return head + tomli_w.dumps(tables)


def run_cells(
    cells: tuple[Cell, ...],
    params: dict[str, Any],
    spec: TuneSpec,
    workers: int | None,
    executor: Any,
) -> dict[str, CellResult]:
    """Every run of `cells` with the controller keys `params`, on the pool."""
    jobs = [(c, with_params(j, params)) for c in cells for j in c.jobs]
    figures: dict[str, list[dict[str, Any]]] = {c.name: [] for c in cells}
    runs = run_each(
        partial(run_figures, more=MORE), [j for _, j in jobs], pool_size(jobs, workers), executor
    )
    for i, result in sorted(runs, key=lambda r: r[0]):
        figures[jobs[i][0].name].append(result.figures if isinstance(result, Failed) else result)
    return {c.name: cell_result(c, figures[c.name], spec.score) for c in cells}


def held_out(
    spec: TuneSpec, who: dict[str, dict[str, Any]], out: Path, workers: int | None, executor: Any
) -> dict[str, dict[str, CellResult]]:
    """The held-out cells' results of each of `who` (a name -> its controller keys), run where
    `out/held_out.json` does not hold them yet."""
    path = out / HELD_OUT
    saved = json.loads(path.read_text()) if path.is_file() else {}
    results = {}
    for name, params in who.items():
        key = json.dumps(params, sort_keys=True)
        if key not in saved:
            done = run_cells(spec.held_out, params, spec, workers, executor)
            saved[key] = {c: list(r.runs) for c, r in done.items()}
            write_json(path, saved)
        results[name] = {
            c.name: cell_result(c, saved[key][c.name], spec.score) for c in spec.held_out
        }
    return results


def trained(trial: FrozenTrial, spec: TuneSpec) -> dict[str, CellResult]:
    """A complete trial's training cells, from what the study recorded."""
    runs = trial.user_attrs["runs"]
    return {c.name: cell_result(c, runs[c.name], spec.score) for c in spec.cells}


def totals(results: dict[str, CellResult], cells: tuple[Cell, ...]) -> dict[str, Any]:
    """Cells passed, of how many, and the weighted mean score (`score.trial_value`)."""
    passed = sum(results[c.name].passed for c in cells)
    return {"passed": passed, "of": len(cells), "score": trial_value(cells, results)}


def cell_table(cells: tuple[Cell, ...], columns: dict[str, dict[str, CellResult]]) -> list[str]:
    """A Markdown table: a line per cell (its keys), a column per controller (its runs' verdicts
    and score), and the totals."""
    names = list(columns)
    lines = [
        f"| cell | keys | {' | '.join(names)} |",
        "|---|---|" + "---|" * len(names),
    ]
    for c in cells:
        shown = [
            f"{cell_text(list(col[c.name].runs))} ({col[c.name].score:.2f})"
            for col in columns.values()
        ]
        lines.append(f"| {c.name} | {c.keys} | {' | '.join(shown)} |")
    sums = [totals(col, cells) for col in columns.values()]
    shown = [f"**{t['passed']}/{t['of']} passed, score {t['score']:.3f}**" for t in sums]
    lines.append(f"| all | | {' | '.join(shown)} |")
    return lines


def targets(cells: tuple[Cell, ...]) -> list[str]:
    """The cells' targets, in the cells' order."""
    return list(dict.fromkeys(c.target for c in cells))


def targets_held(cells: tuple[Cell, ...], results: dict[str, CellResult]) -> list[str]:
    """The targets whose every cell passed, in the cells' order."""
    return [
        t for t in targets(cells) if all(results[c.name].passed for c in cells if c.target == t)
    ]


def pareto(spec: TuneSpec, study: optuna.Study) -> list[dict[str, Any]]:
    """The complete trials' Pareto front of targets held: for each set of targets held that no
    other trial's holds with more, the best trial holding it (most targets first)."""
    held: dict[tuple[str, ...], FrozenTrial] = {}
    for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)):
        key = tuple(targets_held(spec.cells, trained(t, spec)))
        if key not in held or t.value > held[key].value:  # type: ignore[operator]
            held[key] = t
    front = [k for k in held if not any(set(k) < set(other) for other in held)]
    front.sort(key=lambda k: (-len(k), -float(held[k].value)))  # type: ignore[arg-type]
    return [{"held": list(k), "trial": held[k].number, "value": held[k].value} for k in front]


def verdict(training: dict[str, dict[str, Any]], held: dict[str, dict[str, Any]]) -> str:
    """What the held-out cells say of the best file against the base."""
    if not held:
        return (
            "The spec names no held-out cells: the best file is judged on its training cells only."
        )
    best, base = held["best"], held.get("base")
    if base is None:
        return f"Held out: the best file passes {best['passed']}/{best['of']} (score {best['score']:.3f})."
    gain = training["best"]["score"] - training["base"]["score"]
    if best["score"] <= base["score"] and gain > 0.0:
        return (
            f"The best file wins only on its training cells: held out it scores "
            f"{best['score']:.3f} against the base's {base['score']:.3f} "
            f"({best['passed']}/{best['of']} passed against {base['passed']}/{base['of']})."
        )
    return (
        f"Held out, the best file scores {best['score']:.3f} against the base's {base['score']:.3f} "
        f"({best['passed']}/{best['of']} passed against {base['passed']}/{base['of']})."
    )


def base_trial(study: optuna.Study) -> FrozenTrial | None:
    """The study's trial of the base controller's own values, when it completed."""
    return next(
        (
            t
            for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
            if t.user_attrs.get("base")
        ),
        None,
    )


def plots(study: optuna.Study, out: Path) -> list[str]:
    """The optimisation history, the slices and (given enough complete trials) the keys'
    importances as PNGs in `out`; the names of those written."""
    made = []
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
        drawers: dict[str, Callable[[optuna.Study], Any]] = {
            "history.png": views.plot_optimization_history,
            "slices.png": views.plot_slice,
            "importances.png": partial(
                views.plot_param_importances,
                evaluator=optuna.importance.PedAnovaImportanceEvaluator(),
            ),
        }
        for name, draw in drawers.items():
            try:
                axes = draw(study)
            except (ValueError, RuntimeError, ZeroDivisionError):
                continue  # too few complete trials for it
            figure = np.atleast_1d(axes).flat[0].figure
            figure.set_size_inches(max(6.4, 3.2 * np.atleast_1d(axes).size), 4.8)
            figure.savefig(out / name, dpi=100, bbox_inches="tight")
            plt.close(figure)
            made.append(name)
    return made


def write_outputs(
    spec: TuneSpec,
    study: optuna.Study,
    out: Path,
    workers: int | None,
    executor: Any,
    judge_held_out: bool = True,
) -> dict[str, Any]:
    """The folder's `best.toml`, `summary.json`, `report.md` and plots from the study; with
    `judge_held_out` the best file and the base run on the held-out cells. The summary."""
    done = finished(study)
    states = [t.state for t in study.trials]
    summary: dict[str, Any] = {
        "spec": spec.path.name,
        "digest": spec.digest,
        "sampler": spec.sampler,
        "seed": spec.seed,
        "trials": len(done),
        "complete": states.count(TrialState.COMPLETE),
        "pruned": states.count(TrialState.PRUNED),
        "failed": states.count(TrialState.FAIL),
        "trial_wall_s": float(np.mean([t.user_attrs["wall_s"] for t in done])) if done else None,
    }
    best = next(iter(study.best_trials), None)
    if best is None:
        write_json(out / "summary.json", summary | {"best_value": None})
        return summary | {"best_value": None}
    base = base_trial(study)
    (out / "best.toml").write_text(best_toml(spec, best, out))
    columns = {"best": trained(best, spec)} | (
        {} if base is None else {"base": trained(base, spec)}
    )
    training = {k: totals(v, spec.cells) for k, v in columns.items()}
    held: dict[str, dict[str, CellResult]] = {}
    if judge_held_out and spec.held_out:
        who = {"best": best.params} | ({} if base is None else {"base": base.params})
        held = held_out(spec, who, out, workers, executor)
    held_totals = {k: totals(v, spec.held_out) for k, v in held.items()}
    summary |= {
        "targets": targets(spec.cells),
        "targets_held": {k: targets_held(spec.cells, v) for k, v in columns.items()},
        "pareto": pareto(spec, study),
        "best_value": best.value,
        "best_trial": best.number,
        "best_params": best.params,
        "base_value": None if base is None else base.value,
        "base_params": spec.base,
        "training": training,
        "held_out": held_totals,
        "verdict": verdict(training, held_totals) if held else None,
    }
    write_json(out / "summary.json", summary)
    made = plots(study, out)
    (out / "report.md").write_text(report_text(spec, summary, columns, held, made) + "\n")
    return summary


def _shown(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def report_text(
    spec: TuneSpec,
    summary: dict[str, Any],
    training: dict[str, dict[str, CellResult]],
    held: dict[str, dict[str, CellResult]],
    made: list[str],
) -> str:
    """`report.md`: the search, the best file's keys beside the base's, the cells of both."""
    lines = [
        f"# Tune: {spec.path.stem}",
        "",
        (
            f"Base controller `{spec.controller}`; sampler {spec.sampler}, seed {spec.seed}; "
            f"{summary['trials']} finished trials ({summary['complete']} complete, "
            f"{summary['pruned']} pruned; {summary['failed']} failed or stopped); a trial took "
            f"{summary['trial_wall_s']:.1f} s of one core on average. Study: `{STORAGE}`."
        ),
        "",
        f"Best: trial {summary['best_trial']}, value {summary['best_value']:.4f}"
        + ("" if summary["base_value"] is None else f" (the base: {summary['base_value']:.4f})")
        + "; written as `best.toml`.",
        "",
        "| key | base | best |",
        "|---|---|---|",
        *(
            f"| {k} | {_shown(spec.base[k])} | {_shown(v)} |"
            for k, v in summary["best_params"].items()
        ),
        "",
        f"Targets held (every cell passed), of {len(summary['targets'])}: "
        + "; ".join(
            f"{k} {len(v)} ({', '.join(v) or 'none'})" for k, v in summary["targets_held"].items()
        )
        + ".",
        "",
        "Pareto front of targets held (complete trials):",
        "",
        *(
            f"- trial {p['trial']} (value {p['value']:.4f}): {len(p['held'])}, "
            f"{', '.join(p['held']) or 'none'}"
            for p in summary["pareto"]
        ),
        "",
        "## Training cells (the objective)",
        "",
        *cell_table(spec.cells, training),
    ]
    if held:
        lines += ["", "## Held-out cells (never searched)", "", *cell_table(spec.held_out, held)]
    if summary["verdict"]:
        lines += ["", summary["verdict"]]
    lines += ["", *(f"![{name[:-4]}]({name})" for name in made)]
    return "\n".join(lines)
