"""Benchmark: a sweep's throughput per core against the fixed reference, and its parallel
efficiency (no thresholds; run it, read it).

    python benchmarks/sweep_scaling.py [--runs 8] [--seconds 10] [--workers 2] [--repeats 3]
                                       [--before SRC] [--page FILE]

Runs the same walking jobs (flat ground, seeds 0..runs-1, 1 N of load-cell noise) through the
sweep's process pool with one worker and with `--workers`, each measurement a fresh process, and
between them the fixed reference of `biped-sim bench` (raw `mj_step` on the standing biped,
0.5 ms, elliptic cones, impratio 100). With `--before SRC` (another checkout's `src/`) the same
measurements of that code are interleaved with this one's, in the same benchmark run. It prints,
the median of `--repeats`: runs per minute, per minute and core, the sweep's simulated seconds per
wall second and core against the reference's (`over_raw`: 1.0 would be a sweep as cheap as raw
physics) and against the runs' own physics (`over_physics`: the workers' wall time over the
time inside their runs' `mj_step`), the share of the workers' wall time inside runs, and the parallel efficiency (the
throughput of `--workers` over one's; the ideal is the number of workers on idle cores).
`--page` writes this checkout's measurements as a table between FILE's sweep-scaling markers.
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path


def measure(runs: int, seconds: float, workers: int) -> dict[str, float]:
    """One measurement in this process, with whichever biped_sim is importable."""
    from biped_sim.sweeping.pool import Failed, run_each, run_figures

    jobs = [("flat", {"seconds": seconds, "seed": k, "noise_n": 1.0}, None) for k in range(runs)]
    start = time.perf_counter()
    run = functools.partial(run_figures, more=("physics_s",))
    results = [r for _, r in run_each(run, jobs, workers)]
    wall = time.perf_counter() - start
    if any(isinstance(r, Failed) for r in results):
        raise RuntimeError("a benchmark run failed")
    inside = sum(r["wall_s"] for r in results)
    physics = sum(r["physics_s"] for r in results)
    return {
        "runs_per_min": 60.0 * runs / wall,
        "busy": inside / (workers * wall),
        "over_physics": workers * wall / physics,
    }


def measure_in(src: str | None, args: argparse.Namespace, workers: int) -> dict[str, float]:
    """`measure` in a fresh process importing biped_sim from `src` (None: this checkout's)."""
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = src
    argv = [sys.executable, __file__, "--measure", str(workers)]
    argv += ["--runs", str(args.runs), "--seconds", str(args.seconds)]
    out = subprocess.run(argv, env=env, check=True, capture_output=True, text=True).stdout
    return dict(json.loads(out.splitlines()[-1]))


def reference_realtime(seconds: float = 5.0) -> float:
    """The reference's simulated seconds per wall second (`biped-sim bench`'s raw)."""
    from biped_sim.studies.bench import raw_seconds, reference_model

    wall, simulated = raw_seconds(reference_model(), seconds)
    return simulated / wall


def main() -> None:
    from biped_sim.markers import machine, write_between_markers

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=8, help="walking runs per measurement")
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per run")
    ap.add_argument("--workers", type=int, default=2, help="workers to compare with one")
    ap.add_argument("--repeats", type=int, default=3, help="interleaved measurements of each")
    ap.add_argument("--before", metavar="SRC", help="another checkout's src/ to measure beside")
    ap.add_argument("--page", metavar="FILE", help="write the table between its markers")
    ap.add_argument("--measure", type=int, metavar="WORKERS", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.measure:
        print(json.dumps(measure(args.runs, args.seconds, args.measure)))
        return
    trees = {"before": args.before, "this": None} if args.before else {"this": None}
    counts = (1, args.workers)
    samples: dict[tuple[str, int], list[dict[str, float]]] = {}
    reference = []
    where = machine()  # the load before the runs
    for _ in range(args.repeats):
        reference.append(reference_realtime())
        for name, src in trees.items():
            for w in counts:
                samples.setdefault((name, w), []).append(measure_in(src, args, w))
    raw = statistics.median(reference)
    print(f"reference (raw mj_step, standing, 0.5 ms elliptic): {raw:.1f} x real time on one core")
    for name in trees:
        rows = [summary(samples[name, w], w, args.seconds) for w in counts]
        for r in rows:
            print(
                f"{name}, {r['workers']} worker(s): {r['rate']:.1f} runs/min "
                f"({r['rate'] / r['workers']:.1f} per core) of {args.seconds:g} s, "
                f"{r['per_core']:.2f} x real time per core, over_raw {raw / r['per_core']:.2f}, "
                f"over_physics {r['over']:.2f} (the runs' own mj_step), "
                f"{100 * r['busy']:.0f} % of the workers' time inside runs"
            )
        print(f"{name}: parallel efficiency {rows[1]['rate'] / rows[0]['rate']:.2f} x one worker's")
    if args.page:
        text = table(rows, raw, f"{args.runs} runs of {args.seconds:g} s; {where}")
        write_between_markers(Path(args.page), "sweep-scaling", text)


def summary(measured: list[dict[str, float]], workers: int, seconds: float) -> dict[str, float]:
    """The medians of one worker count's measurements."""
    rate = statistics.median(s["runs_per_min"] for s in measured)
    return {
        "workers": workers,
        "rate": rate,
        "per_core": rate / workers * seconds / 60.0,  # simulated s per wall s and core
        "busy": statistics.median(s["busy"] for s in measured),
        "over": statistics.median(s.get("over_physics", math.nan) for s in measured),
    }


def table(rows: list[dict[str, float]], raw: float, title: str) -> str:
    """The measurements as a Markdown table under `title`, the reference and the efficiency."""
    lines = [
        title,
        "",
        (
            "| workers | runs/min | per core | real time per core | over the reference "
            "| over the runs' physics | workers' time in runs |"
        ),
        "|---|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['workers']:g} | {r['rate']:.1f} | {r['rate'] / r['workers']:.1f} "
        f"| {r['per_core']:.2f} x | {raw / r['per_core']:.2f} | {r['over']:.2f} "
        f"| {100 * r['busy']:.0f} % |"
        for r in rows
    ]
    lines += [
        "",
        (
            f"The reference: {raw:.1f} x real time on one core. Parallel efficiency: "
            f"{rows[1]['rate'] / rows[0]['rate']:.2f} x one worker's throughput."
        ),
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    main()
