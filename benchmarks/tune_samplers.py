"""Benchmark: Optuna's samplers on a tune spec, the best value after a number of trials (no
thresholds; run it, read it).

    python benchmarks/tune_samplers.py [--spec quick] [--trials 30] [--seeds 3]

Each sampler (TPE, CMA-ES where the `cmaes` package is installed, random) searches the spec from
each seed, one trial at a time in this process, with the tuner's own ordering, pruning and
scoring (`biped_sim.tune.study`), the base controller's values its first trial; it prints the
best value after 5, 10, 20 and the last trial, the runs made and the wall time, per seed and as
the mean over the seeds.
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import time
from typing import Any

import optuna

from biped_sim.config import resolve
from biped_sim.paths import TUNE_DIR
from biped_sim.tune.spec import TuneSpec, load_tune_spec
from biped_sim.tune.study import (
    FINISHED,
    TrialJob,
    cell_order,
    distribution,
    evaluate,
    prune_set,
    tell,
)

SAMPLERS = {
    "tpe": optuna.samplers.TPESampler,
    "cmaes": optuna.samplers.CmaEsSampler,
    "random": optuna.samplers.RandomSampler,
}


def search(spec: TuneSpec, sampler: optuna.samplers.BaseSampler, trials: int) -> dict[str, Any]:
    """The best value after each trial, the runs made and the wall time of one search."""
    study = optuna.create_study(direction="maximize", sampler=sampler)
    study.enqueue_trial(spec.base, user_attrs={"base": True})
    space = {k: distribution(v) for k, v in spec.space.items()}
    best, runs, start = [], 0, time.perf_counter()
    for _ in range(trials):
        trial = study.ask(space)
        history = study.get_trials(deepcopy=False, states=FINISHED)
        job = TrialJob(
            trial.number,
            trial.params,
            cell_order(spec, history),
            prune_set(spec, history),
            spec.score,
        )
        outcome = evaluate(job)
        runs += sum(len(r.runs) for r in outcome.results)
        tell(study, spec, trial, outcome)
        best.append(study.best_value)
    return {"best": best, "runs": runs, "wall_s": time.perf_counter() - start}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spec", default="quick")
    ap.add_argument("--trials", type=int, default=30)
    ap.add_argument("--seeds", type=int, default=3)
    args = ap.parse_args()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    spec = load_tune_spec(resolve(args.spec, TUNE_DIR, "tune spec"))
    marks = sorted({k for k in (5, 10, 20, args.trials) if k <= args.trials})
    print(f"| sampler | seed | {' | '.join(f'best after {k}' for k in marks)} | runs | wall s |")
    print("|---|---|" + "---|" * (len(marks) + 2))
    for name, make in SAMPLERS.items():
        if name == "cmaes" and importlib.util.find_spec("cmaes") is None:
            print(f"| {name} | (the cmaes package is not installed) |")
            continue
        found = [search(spec, make(seed=seed), args.trials) for seed in range(args.seeds)]
        for seed, f in enumerate(found):
            values = " | ".join(f"{f['best'][k - 1]:.3f}" for k in marks)
            print(f"| {name} | {seed} | {values} | {f['runs']} | {f['wall_s']:.0f} |")
        means = " | ".join(f"{statistics.mean(f['best'][k - 1] for f in found):.3f}" for k in marks)
        print(f"| {name} | mean | {means} | | |")


if __name__ == "__main__":
    main()
