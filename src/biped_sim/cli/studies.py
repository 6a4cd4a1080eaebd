"""The commands of many runs: sweeps, the studies that write the README's tables, the report
and the benchmark."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from biped_sim.cli.common import readme, saved_study, say, sets, sweep_command, tables
from biped_sim.errors import ConfigError
from biped_sim.outputs import check_output, write_json
from biped_sim.settings import load_settings


def cmd_bench(args: argparse.Namespace) -> int:
    from biped_sim.experiments.bench import bench, report

    rate_hz = load_settings(args.scenario, {"seconds": args.seconds})[1].rate_hz
    if args.seconds * rate_hz < 1.0:
        raise ConfigError(
            "--seconds",
            None,
            f"expected at least one control step, {1 / rate_hz:g} s at {rate_hz:g} Hz "
            f"(got {args.seconds:g})",
        )
    result = bench(args.scenario, args.seconds, args.repeats)
    if args.json:
        write_json(args.json, result)
    say(args, report(result))
    return 0


def cmd_ablation(args: argparse.Namespace) -> int:
    from biped_sim.experiments.ablation import ablation, ablation_table

    rows = ablation(args.scenario, args.controller, args.seconds, args.workers, sets(args.set))
    return tables(args, "ablation", rows, ablation_table(rows, args.seconds))


def cmd_walks(args: argparse.Namespace) -> int:
    from biped_sim.experiments.walks import walks, walks_table

    rows = walks(args.controller, args.seconds, args.workers, sets(args.set))
    return tables(args, "walks", rows, walks_table(rows, args.seconds))


def cmd_departures(args: argparse.Namespace) -> int:
    from biped_sim.experiments.departures import departures, departures_table

    rows = departures(args.controller, args.seconds, args.workers, sets(args.set))
    return tables(args, "departures", rows, departures_table(rows, args.seconds))


def cmd_frontier(args: argparse.Namespace) -> int:
    from biped_sim.experiments.frontier import tables

    for marker, table in tables(Path(args.out)).items():
        say(args, f"{marker}:")
        readme(args, marker, table)
    return 0


def cmd_convergence(args: argparse.Namespace) -> int:
    from biped_sim.experiments.convergence import Plan, rejudge, study
    from biped_sim.experiments.convergence_table import study_table

    if args.from_json:
        out = rejudge(saved_study(args.from_json))
    else:
        out = study(Plan(walk_s=args.seconds), args.workers)
    if args.json:
        write_json(args.json, out)
    readme(args, "convergence", study_table(out))
    return 0


def cmd_invariance(args: argparse.Namespace) -> int:
    from biped_sim.experiments.invariance import ground_invariance, invariance_table

    out = ground_invariance(args.controller, args.seconds, args.workers, sets(args.set))
    table = invariance_table(out)
    if args.json:
        write_json(args.json, out)
    if args.plot:
        from biped_sim.show.plots import plot_invariance

        plot_invariance(out, args.plot)
    readme(args, "invariance", table)
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from biped_sim.experiments.report import write_report

    n = write_report(Path(args.out), workers=args.workers, controller=args.controller)
    print(f"wrote {Path(args.out) / 'report.md'}: {n['runs']} runs in {n['wall_s']:.0f} s wall")
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    from biped_sim.config import resolve
    from biped_sim.experiments.results import as_drawn, read_rows
    from biped_sim.experiments.sweep_spec import load_spec
    from biped_sim.experiments.sweeps import run_sweep
    from biped_sim.paths import SWEEP_DIR
    from biped_sim.show.heatmap import MEASURES

    spec = load_spec(resolve(args.spec, SWEEP_DIR, "sweep spec"), args.samples)
    check_output("--out", Path(args.out) / f"{spec.path.stem}.csv")  # the results file
    axes = args.axes.split(",") if args.axes else spec.axes[:2]
    if args.plot and (len(set(axes)) != 2 or len(axes) != 2 or not set(axes) <= set(spec.axes)):
        raise ConfigError(
            "--axes", args.axes, f"expected two of the swept parameters {', '.join(spec.axes)}"
        )
    measure = args.measure or "ok"
    if measure not in MEASURES:
        raise ConfigError("--measure", measure, f"expected one of {', '.join(MEASURES)}")
    for flag in ("measure", "facet"):
        if getattr(args, flag) is not None and not args.plot:
            raise ConfigError(f"--{flag}", getattr(args, flag), "expected with --plot FILE")
    others = [a for a in spec.axes if a not in axes]
    if args.facet is not None and args.facet not in others:
        raise ConfigError(
            "--facet",
            args.facet,
            "expected a swept parameter other than the heat map's axes"
            f" ({', '.join(others) or 'the spec sweeps no other'})",
        )
    path, made = run_sweep(spec, Path(args.out), args.workers, args.scheduler, not args.quiet)
    rows = spec.own(read_rows(path))
    from biped_sim.sim.run import OUTCOMES

    outcomes = [r["outcome"] for r in rows]
    counts = ", ".join(f"{o} {outcomes.count(o)}" for o in (*OUTCOMES, "failed"))
    print(f"{path}: {made} runs made; the spec's {len(rows)}: {counts}")
    if args.plot:
        from biped_sim.experiments.sweeps import stability_boundary
        from biped_sim.show.heatmap import facet_grids, success_grid
        from biped_sim.show.plots import plot_success, plot_success_facets

        title = f"{spec.path.stem}: {spec.scenario}"
        rows = as_drawn(rows)
        if args.facet is not None:
            panels = facet_grids(rows, axes[0], axes[1], args.facet, measure)
            plot_success_facets(panels, args.plot, title)
            return 0
        grid = success_grid(rows, axes[0], axes[1], measure)
        kp = grid.x_values if axes[0] == "balance.kp" else grid.y_values
        curves = stability_boundary(spec, axes[0], axes[1], kp)
        plot_success(grid, args.plot, title, curves)
    return 0


def readme_flags(sp: argparse.ArgumentParser, name: str) -> None:
    """--readme and --marker for a table's subcommand."""
    sp.add_argument(
        "--readme", metavar="FILE", help=f"replace the table between the {name} markers"
    )
    sp.add_argument("--marker", help=f"the markers' name (default: {name})")


def add_sweep(sub: Any) -> None:
    """The `sweep` subcommand."""
    sw = sub.add_parser(
        "sweep", help="a grid and random samples over scenario parameters, into a results file"
    )
    sw.add_argument("spec", help="a sweep spec: a name in sweeps/ or a path to a TOML file")
    sw.add_argument(
        "--workers", type=int, help="processes (default: the cores; with --scheduler its threads)"
    )
    sw.add_argument(
        "--scheduler", metavar="ADDRESS", help="run on this Dask scheduler (tcp://host:8786)"
    )
    sw.add_argument(
        "--out", default="out", metavar="DIR", help="results go to DIR/<spec>.csv (default: out)"
    )
    sw.add_argument(
        "--samples", type=int, help="random draws (default: the spec's [random] samples)"
    )
    sw.add_argument(
        "--plot", metavar="FILE", help="write a PNG heat map of the runs ended ok (--measure)"
    )
    sw.add_argument(
        "--axes", metavar="X,Y", help="the heat map's parameters (default: the first two)"
    )
    sw.add_argument(
        "--measure",
        metavar="ok|success",
        help="what the map counts: runs ended ok (did not fall; the default) or runs that met "
        "the scenario's success criterion",
    )
    sw.add_argument(
        "--facet", metavar="KEY", help="one heat-map panel per value of this swept parameter"
    )
    sw.add_argument("--quiet", action="store_true", help="no progress bar")
    sw.set_defaults(func=cmd_sweep)


def add_bench(sub: Any) -> None:
    """The `bench` subcommand."""
    bn = sub.add_parser(
        "bench", help="steps per second of the raw physics, the walk and the recorded walk"
    )
    bn.add_argument("--scenario", default="flat", help="the scenario (default: flat)")
    bn.add_argument("--seconds", type=float, default=10.0, help="simulated time per run [s]")
    bn.add_argument("--repeats", type=int, default=5, help="interleaved repetitions (median)")
    bn.add_argument("--json", metavar="FILE", help="write the benchmark as JSON")
    bn.set_defaults(func=cmd_bench)


def add_tables(sub: Any) -> None:
    """The `ablation`, `walks` and `departures` subcommands."""
    ab = sweep_command(
        sub,
        "ablation",
        "slope (-5, 0, +5) x gravity term -> outcome, steps, distance",
        cmd_ablation,
    )
    ab.add_argument(
        "scenario", nargs="?", default="flat", help="the walking scenario (default: flat)"
    )
    wk = sweep_command(
        sub,
        "walks",
        "flat, +5 and -5 degrees without and with load-cell noise and filter",
        cmd_walks,
    )
    dp = sweep_command(
        sub,
        "departures",
        "where the simulation departs from the paper, each switched off on -5, 0 and +5 degrees",
        cmd_departures,
    )
    for sp, name in ((ab, "ablation"), (wk, "walks"), (dp, "departures")):
        readme_flags(sp, name)


def add_convergence(sub: Any) -> None:
    """The `convergence` subcommand."""
    cv = sub.add_parser(
        "convergence",
        help="the physics (timestep, cone, impratio, solver) against a 0.25 ms reference, "
        "over the scenario library",
    )
    cv.add_argument("--seconds", type=float, default=60.0, help="simulated time per walk [s]")
    cv.add_argument("--workers", type=int, help="processes (default: the cores)")
    cv.add_argument("--json", metavar="FILE", help="write every case's metrics as JSON")
    cv.add_argument(
        "--from",
        dest="from_json",
        metavar="FILE",
        help="judge and tabulate a study written by --json again, without running it",
    )
    cv.add_argument("--readme", metavar="FILE", help="replace the table between the markers")
    cv.add_argument("--marker", help="the markers' name (default: convergence)")
    cv.set_defaults(func=cmd_convergence)


def add_frontier(sub: Any) -> None:
    """The `frontier` subcommand."""
    fr = sub.add_parser(
        "frontier",
        help="the frontier's and robustness tables and the targets held, from the frontier_*, "
        "torsion_cross and robust_* sweeps' results",
    )
    fr.add_argument("--out", default="out", metavar="DIR", help="the sweeps' --out (default: out/)")
    fr.add_argument("--readme", metavar="FILE", help="replace each table between its markers")
    fr.set_defaults(func=cmd_frontier, marker=None)


def add_invariance(sub: Any) -> None:
    """The `invariance` subcommand."""
    iv = sweep_command(
        sub, "invariance", "Fig. 1: lateral CoP and joint angles over a gait cycle", cmd_invariance
    )
    iv.add_argument("--plot", metavar="FILE", help="write a PNG of the profiles")
    readme_flags(iv, "invariance")


def add_report(sub: Any) -> None:
    """The `report` subcommand."""
    rp = sub.add_parser(
        "report", help="the paper's figures from fresh runs, and DIR/report.md with the numbers"
    )
    rp.add_argument("--out", default="report", metavar="DIR", help="(default: report/)")
    rp.add_argument("--workers", type=int, help="processes (default: the cores)")
    rp.add_argument(
        "--controller",
        default="walk",
        help="the walks' controller: a name in controllers/ or a path (default: walk)",
    )
    rp.set_defaults(func=cmd_report)
