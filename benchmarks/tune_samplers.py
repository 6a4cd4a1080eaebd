"""Benchmark: Optuna's samplers on a tune spec, the best value after a number of trials (no
thresholds; run it, read it).

    python benchmarks/tune_samplers.py [--spec quick] [--trials 30] [--seeds 3]

Each sampler (TPE, CMA-ES where the `cmaes` package is installed, random) searches the spec from
each seed, one trial at a time (the tuner's own search, `biped_sim.tune.study.search`, one
worker), the base controller's values its first trial; it prints the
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
from optuna.trial import TrialState

from biped_sim.paths import TUNE_DIR
from biped_sim.settings_files import resolve
from biped_sim.tune.spec import TuneSpec, load_tune_spec
from biped_sim.tune.study import search

SAMPLERS = {
    "tpe": optuna.samplers.TPESampler,
    "cmaes": optuna.samplers.CmaEsSampler,
    "random": optuna.samplers.RandomSampler,
}


def searched(spec: TuneSpec, sampler: optuna.samplers.BaseSampler, trials: int) -> dict[str, Any]:
    """The best value after each trial, the runs made and the wall time of one search (the
    tuner's own, `study.search`, one worker)."""
    study = optuna.create_study(direction="maximize", sampler=sampler)
    study.enqueue_trial(spec.base, user_attrs={"base": True})
    start = time.perf_counter()
    search(spec, study, trials, 1, None, progress=False)
    wall = time.perf_counter() - start
    best: list[float | None] = []
    top: float | None = None
    for t in study.trials:  # in the order they were asked
        if t.state == TrialState.COMPLETE and (top is None or float(t.value) > top):  # type: ignore[arg-type]
            top = float(t.value)  # type: ignore[arg-type]
        best.append(top)
    runs = sum(len(r) for t in study.trials for r in t.user_attrs.get("runs", {}).values())
    return {"best": best, "runs": runs, "wall_s": wall}


def _shown(value: float | None) -> str:
    return "" if value is None else f"{value:.3f}"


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
        found = [searched(spec, make(seed=seed), args.trials) for seed in range(args.seeds)]
        for seed, f in enumerate(found):
            values = " | ".join(_shown(f["best"][k - 1]) for k in marks)
            print(f"| {name} | {seed} | {values} | {f['runs']} | {f['wall_s']:.0f} |")
        means = " | ".join(
            _shown(statistics.mean(f["best"][k - 1] or 0.0 for f in found)) for k in marks
        )
        print(f"| {name} | mean | {means} | | |")


if __name__ == "__main__":
    main()
