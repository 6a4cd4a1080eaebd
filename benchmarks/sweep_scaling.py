"""Benchmark: a sweep's parallel efficiency, the throughput of 2 workers over 1's (no
thresholds; run it, read it).

    python benchmarks/sweep_scaling.py [--runs 8] [--seconds 3] [--workers 2] [--repeats 3]

Runs the same walking jobs (flat ground, seeds 0..runs-1, 1 N of load-cell noise) through the
sweep's process pool with one worker and with `--workers`, interleaved `--repeats` times, and
prints the median runs per wall second of each and their ratio (the ideal is the number of
workers, on otherwise idle cores). It also prints each run's own mean wall time and the share
of the workers' time spent inside runs: a run that takes longer with more workers means the
cores were busy with other work, not that the pool cost anything.
"""

from __future__ import annotations

import argparse
import statistics
import time

from biped_sim.experiments.sweeps import Failed, run_each, run_figures


def measure(jobs: list, workers: int) -> tuple[float, float, float]:
    """(runs/s, mean wall s of a run, share of the workers' wall time inside runs) of `jobs`
    on a fresh pool of `workers` processes."""
    start = time.perf_counter()
    results = [r for _, r in run_each(run_figures, jobs, workers)]
    wall = time.perf_counter() - start
    if any(isinstance(r, Failed) for r in results):
        raise RuntimeError("a benchmark run failed")
    inside = sum(r["wall_s"] for r in results)
    return len(jobs) / wall, inside / len(jobs), inside / (workers * wall)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=8, help="walking runs per measurement")
    ap.add_argument("--seconds", type=float, default=3.0, help="simulated seconds per run")
    ap.add_argument("--workers", type=int, default=2, help="workers to compare with one")
    ap.add_argument("--repeats", type=int, default=3, help="interleaved measurements of each")
    args = ap.parse_args()
    jobs = [
        ("flat", {"seconds": args.seconds, "seed": k, "noise_n": 1.0}, None)
        for k in range(args.runs)
    ]
    counts = (1, args.workers)
    samples = [[measure(jobs, w) for w in counts] for _ in range(args.repeats)]
    medians = [[statistics.median(s[i][k] for s in samples) for k in range(3)] for i in (0, 1)]
    for w, (rate, run_s, busy) in zip(counts, medians, strict=True):
        print(
            f"{w} worker(s): {rate:.3f} runs/s, a run {run_s:.2f} s wall, "
            f"{100 * busy:.0f} % of the workers' time inside runs"
        )
    print(f"parallel efficiency: {medians[1][0] / medians[0][0]:.2f} x one worker's throughput")


if __name__ == "__main__":
    main()
