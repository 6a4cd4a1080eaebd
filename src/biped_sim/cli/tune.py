"""The `tune` command: a search of a controller file's keys for robustness (`biped_sim.tune`)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def cmd_tune(args: argparse.Namespace) -> int:
    from biped_sim.cli.common import sets
    from biped_sim.paths import TUNE_DIR
    from biped_sim.settings_files import resolve
    from biped_sim.tune.spec import load_tune_spec
    from biped_sim.tune.tuner import tune

    spec = load_tune_spec(resolve(args.spec, TUNE_DIR, "tune spec"), sets(args.set))
    summary = tune(spec, Path(args.out), args.trials, args.workers, args.scheduler, not args.quiet)
    best = summary["best_value"]
    shown = (
        "no complete trial" if best is None else f"best {best:.4f} (trial {summary['best_trial']})"
    )
    print(f"{args.out}: {summary['trials']} finished trials, {shown}; report.md, best.toml")
    if summary.get("verdict"):
        print(summary["verdict"])
    return 0


def add_tune(sub: Any) -> None:
    """The `tune` subcommand."""
    tu = sub.add_parser(
        "tune",
        help="search a controller file's keys for robustness over a spec's cells (Optuna), "
        "into DIR: the study, best.toml, summary.json, report.md",
    )
    tu.add_argument("spec", help="a tune spec: a name in tunes/ or a path to a TOML file")
    tu.add_argument("--trials", type=int, required=True, help="trials to add to the study")
    tu.add_argument(
        "--out", required=True, metavar="DIR", help="the study's folder (the same DIR resumes)"
    )
    tu.add_argument(
        "--workers",
        type=int,
        help="trials at once (default: the cores; with --scheduler its threads)",
    )
    tu.add_argument(
        "--scheduler", metavar="ADDRESS", help="run on this Dask scheduler (tcp://host:8786)"
    )
    tu.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="set a scenario key in every cell, held-out ones too (the search on geared drives: "
        "--set hardware.actuators=geared)",
    )
    tu.add_argument("--quiet", action="store_true", help="no progress bar")
    tu.set_defaults(func=cmd_tune)
