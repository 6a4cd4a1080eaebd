"""Benchmark: a sweep's parallel efficiency, the throughput of 2 workers over 1's (no
thresholds; run it, read it).

    python benchmarks/sweep_scaling.py [--runs 8] [--seconds 3] [--workers 2]

Runs the same walking jobs (flat ground, seeds 0..runs-1, 1 N of load-cell noise) through the
sweep's process pool with one worker, then with `--workers`, and prints runs per wall second of
each and their ratio (the ideal is the number of workers, on otherwise idle cores).
"""

from __future__ import annotations

import argparse
import time

from biped_sim.sweeps import Failed, run_each, run_figures


def throughput(jobs: list, workers: int) -> float:
    """[runs/s] wall-clock throughput of `jobs` on a fresh pool of `workers` processes."""
    start = time.perf_counter()
    results = list(run_each(run_figures, jobs, workers))
    wall = time.perf_counter() - start
    if any(isinstance(r, Failed) for _, r in results):
        raise RuntimeError("a benchmark run failed")
    return len(jobs) / wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=8, help="walking runs per measurement")
    ap.add_argument("--seconds", type=float, default=3.0, help="simulated seconds per run")
    ap.add_argument("--workers", type=int, default=2, help="workers to compare with one")
    args = ap.parse_args()
    jobs = [
        ("flat", {"seconds": args.seconds, "seed": k, "noise_n": 1.0}, None)
        for k in range(args.runs)
    ]
    one = throughput(jobs, 1)
    many = throughput(jobs, args.workers)
    print(f"1 worker: {one:.3f} runs/s; {args.workers} workers: {many:.3f} runs/s")
    print(f"parallel efficiency: {many / one:.2f} x one worker's throughput")


if __name__ == "__main__":
    main()
