"""The commands of many runs: sweeps, the studies that write the docs' tables, the report
and the benchmark."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from biped_sim.cli.common import (
    add_page,
    check_pages,
    page_for,
    say,
    sets,
    spec_markers,
    write_table,
)
from biped_sim.errors import ConfigError
from biped_sim.outputs import check_output, write_json
from biped_sim.run_settings import load_settings


def cmd_bench(args: argparse.Namespace) -> int:
    from biped_sim.markers import write_row
    from biped_sim.studies.bench import TABLE_HEAD, bench, page_row, report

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
    if args.page is not None:
        write_row(page_for(args, "bench"), "bench", TABLE_HEAD, page_row(result))
    say(args, report(result))
    return 0


def cmd_frontier(args: argparse.Namespace) -> int:
    from biped_sim.studies.frontier import tables, verdict_figures

    for marker, table in tables(Path(args.out)).items():
        say(args, f"{marker}:")
        write_table(args, marker, table)
    if args.figures is not None:
        from biped_sim.show.verdicts import plot_verdicts

        for marker, (title, grids) in verdict_figures(Path(args.out)).items():
            path = Path(args.figures) / f"{marker}.png"
            plot_verdicts(grids, path, title)
            say(args, f"wrote {path}")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from biped_sim.studies.report import write_report

    n = write_report(Path(args.out), workers=args.workers, controller=args.controller)
    print(f"wrote {Path(args.out) / 'report.md'}: {n['runs']} runs in {n['wall_s']:.0f} s wall")
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    import biped_sim.studies  # noqa: F401  (every analysis and study a spec may name)
    from biped_sim.paths import SWEEP_DIR
    from biped_sim.settings_files import resolve
    from biped_sim.sim.run import OUTCOMES
    from biped_sim.sweeping.edge_replicas import own
    from biped_sim.sweeping.registry import analysis_of
    from biped_sim.sweeping.results_file import read_rows
    from biped_sim.sweeping.runner import run_sweep
    from biped_sim.sweeping.spec_file import load_spec
    from biped_sim.sweeping.study_spec import is_study

    found = resolve(args.spec, SWEEP_DIR, "sweep spec")
    if is_study(found):
        return _study(args, found)
    spec = load_spec(found, args.samples, sets(args.set))
    check_output("--out", Path(args.out) / f"{spec.path.stem}.csv")  # the results file
    analysis = analysis_of(spec)
    for flag in ("page", "json"):
        if getattr(args, flag) is not None and analysis is None:
            raise ConfigError(
                f"--{flag}", getattr(args, flag), "expected with a spec that names an analysis"
            )
    check_pages(args, spec_markers(args, spec))
    drawn = analysis is not None and analysis.figure is not None  # --plot: the analysis's figure
    axes, measure = _heat_map_flags(args, spec, drawn)
    path, made = run_sweep(spec, Path(args.out), args.workers, args.scheduler, not args.quiet)
    rows = own(spec, read_rows(path))
    outcomes = [r["outcome"] for r in rows]
    counts = ", ".join(f"{o} {outcomes.count(o)}" for o in (*OUTCOMES, "failed"))
    print(f"{path}: {made} runs made; the spec's {len(rows)}: {counts}")
    done = None if analysis is None else _write_analysis(args, spec, rows, path)
    if args.plot and analysis is not None and analysis.figure is not None and done is not None:
        analysis.figure(done.data, args.plot)
    elif args.plot:
        _heat_map(args, spec, rows, axes, measure)
    return 0


def _study(args: argparse.Namespace, path: Path) -> int:
    """A study spec: its stages run (or its saved study at `--out` judged again), its table
    printed and with --page written between its markers."""
    from biped_sim.sweeping.registry import STUDIES
    from biped_sim.sweeping.study_spec import load_study, saved_study

    spec = load_study(path, sets(args.set))
    for flag in ("samples", "scheduler", "plot", "axes", "measure", "facet"):
        if getattr(args, flag) is not None:
            raise ConfigError(
                f"--{flag}", getattr(args, flag), f"expected none with {path.stem}, a study spec"
            )
    saved = Path(args.out) / f"{path.stem}.json"
    check_output("--out", saved)
    check_pages(args, [args.marker or path.stem])
    study = STUDIES[spec.analysis]
    if saved.is_file():
        out = study.rejudge(saved_study(saved, spec))
        print(f"{saved}: the saved study judged again")
    else:
        out = study.run(spec.plan, args.workers)
        write_json(saved, out)
        print(f"{saved}: the study's runs, judged")
    if args.json:
        write_json(args.json, out)
    write_table(args, path.stem, study.tabulate(out))
    return 0


def _heat_map_flags(args: argparse.Namespace, spec: Any, drawn: bool) -> tuple[list[str], str]:
    """The heat map's axes and measure from --axes, --measure and --facet, checked (none of
    them where --plot is the spec's analysis's figure)."""
    from biped_sim.show.heatmap import MEASURES

    if drawn:
        for flag in ("axes", "measure", "facet"):
            if getattr(args, flag) is not None:
                raise ConfigError(
                    f"--{flag}",
                    getattr(args, flag),
                    f"expected no heat-map flag ({spec.path.stem}'s --plot is its analysis's figure)",
                )
        return [], ""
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
    return axes, measure


def _heat_map(
    args: argparse.Namespace, spec: Any, rows: list[dict[str, Any]], axes: list[str], measure: str
) -> None:
    """The runs' heat map at --plot (one panel per --facet value)."""
    from biped_sim.show.heatmap import facet_grids, success_grid
    from biped_sim.show.plots import plot_success, plot_success_facets
    from biped_sim.sweeping.runner import stability_boundary

    title = f"{spec.path.stem}: {spec.scenario}"
    if args.facet is not None:
        panels = facet_grids(rows, axes[0], axes[1], args.facet, measure)
        plot_success_facets(panels, args.plot, title)
        return
    grid = success_grid(rows, axes[0], axes[1], measure)
    kp = grid.x_values if axes[0] == "balance.kp" else grid.y_values
    curves = stability_boundary(spec, axes[0], axes[1], kp)
    plot_success(grid, args.plot, title, curves)


def _write_analysis(
    args: argparse.Namespace, spec: Any, rows: list[dict[str, Any]], path: Path
) -> Any:
    """The spec's analysis of its rows: its table beside the results file (`<spec>.md`), printed,
    and with --page between its markers; its data with --json."""
    from biped_sim.sweeping.runner import analyse

    done = analyse(spec, rows)
    path.with_suffix(".md").write_text(done.table + "\n")
    if args.json:
        write_json(args.json, done.data)
    if done.parts is None:
        write_table(args, spec.path.stem, done.table)
        return done
    for marker, table in done.parts.items():  # each between its own markers (the spec's [table])
        say(args, f"{marker}:")
        write_table(args, marker, table)
    return done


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
        "--plot",
        metavar="FILE",
        help="write a PNG heat map of the runs ended ok (--measure), or the spec's analysis's "
        "figure where it draws one",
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
    sw.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a setting in every run (joins the spec's [set] table)",
    )
    sw.add_argument("--json", metavar="FILE", help="write the spec's analysis's data as JSON")
    add_page(sw, "write the spec's analysis's table between its markers (named as the spec)")
    sw.add_argument("--marker", help="the markers' name (default: the spec's name)")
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
    add_page(bn, "write the scenario's row of the table between the bench markers")
    bn.set_defaults(func=cmd_bench, marker=None)


def add_frontier(sub: Any) -> None:
    """The `frontier` subcommand."""
    fr = sub.add_parser(
        "frontier",
        help="the frontier's and robustness tables and the targets held, from the frontier_*, "
        "torsion_cross and robust_* sweeps' results",
    )
    fr.add_argument("--out", default="out", metavar="DIR", help="the sweeps' --out (default: out/)")
    add_page(fr, "replace each table between its markers")
    fr.add_argument(
        "--figures",
        metavar="DIR",
        help="write each table's figure, its cells coloured by verdict, as DIR/<marker>.png",
    )
    fr.set_defaults(func=cmd_frontier, marker=None)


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
