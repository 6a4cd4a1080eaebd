"""The `biped-sim` command line: run a scenario, analyse stability, sweep parameters.

Exit codes: 0 the run met its scenario's success criterion, 1 it did not (fell, diverged,
unsettled, or a walking criterion missed),
2 bad input (one line on stderr naming the file, the key and what was expected), 130 interrupted
(Ctrl-C: one line; a sweep's finished rows kept; another Ctrl-C while it stops is ignored).
"""

from __future__ import annotations

import argparse
import math
import signal
import sys
import time
from pathlib import Path
from typing import Any, NoReturn

from biped_sim.config import parse_set_value
from biped_sim.control.pendulum.settings import PendulumController
from biped_sim.errors import BipedSimError, ConfigError, Interrupted
from biped_sim.outputs import STDOUT, check_output, plot_suffixes, write_json
from biped_sim.scenario import RUN_FLAGS, VECTOR_FLAGS
from biped_sim.settings import load_controller, load_settings
from biped_sim.show.display import check_gl

VECTORS = {"force": "FX,FY,FZ in newtons", "push": "IX,IY,IZ in newton seconds"}


def _force(text: str, flag: str = "force") -> list[float]:
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise ConfigError(
            f"--{flag}", None, f"expected three numbers {VECTORS[flag]} (got {text!r})"
        )
    return values


def _window(text: str | None, seconds: float) -> tuple[float, float] | None:
    """`--plot-window START,END`: a window inside the run's `seconds`."""
    if text is None:
        return None
    try:
        start, end = (float(v) for v in text.split(","))
    except ValueError:
        start = end = math.nan
    if not 0.0 <= start < end <= seconds:
        raise ConfigError(
            "--plot-window",
            None,
            f"expected START,END in seconds with 0 <= START < END <= {seconds:g}, the run's "
            f"length (got {text!r})",
        )
    return start, end


def _sets(pairs: list[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise ConfigError(
                "--set", pair, "expected KEY=VALUE with a dotted KEY (balance.kf=0.4)"
            )
        out[key.strip()] = parse_set_value(value.strip())
    return out


def _say(args: argparse.Namespace, text: str) -> None:
    """Print `text` for the user: on standard error when `--json -` has standard output."""
    print(text, file=sys.stderr if getattr(args, "json", None) == STDOUT else sys.stdout)


LEAST = {"workers": 1, "repeats": 1, "samples": 0}
"""The least value of each whole-number flag, whichever command takes it."""


def check_numbers(args: argparse.Namespace) -> None:
    """Before any work: every count at least its LEAST, every --seconds a positive duration."""
    for flag, least in LEAST.items():
        value = getattr(args, flag, None)
        if value is not None and value < least:
            raise ConfigError(f"--{flag}", None, f"expected at least {least} (got {value})")
    seconds = getattr(args, "seconds", None)
    if seconds is not None and not (math.isfinite(seconds) and seconds > 0):
        raise ConfigError("--seconds", None, f"expected a positive duration (got {seconds:g})")


def check_outputs(args: argparse.Namespace) -> None:
    """Before any work: every file or folder the command will write can be written (the
    command's own flags among --json, --rrd, --plot, --out, --readme); --video is checked with
    its renderer (`video.check_video`)."""
    if getattr(args, "json", None) != STDOUT:
        check_output("--json", getattr(args, "json", None))
    check_output("--rrd", getattr(args, "rrd", None))
    if getattr(args, "plot", None) is not None:
        check_output("--plot", args.plot, plot_suffixes())
    if getattr(args, "out", None) is not None:
        check_output("--out", args.out, directory=True)
    if getattr(args, "readme", None) is not None:
        from biped_sim.experiments.sweeps import check_markers

        check_output("--readme", args.readme)
        names = [args.marker or args.command]
        if args.command == "frontier":
            from biped_sim.experiments.frontier import SUMMARIES, TABLES

            names = [*TABLES, *SUMMARIES]
        for name in names:
            check_markers("--readme", Path(args.readme), name)


def cmd_run(args: argparse.Namespace) -> int:
    from biped_sim.sim.run import simulate

    overrides = _sets(args.set)
    for flag, key in RUN_FLAGS.items():
        if getattr(args, flag) is not None:
            overrides[key] = getattr(args, flag)
    for flag, key in VECTOR_FLAGS.items():
        if getattr(args, flag) is not None:
            overrides[key] = _force(getattr(args, flag), flag)
    scenario, controller, spath, cpath = load_settings(args.scenario, overrides, args.controller)
    if args.plot_window is not None and not args.plot:
        raise ConfigError("--plot-window", args.plot_window, "expected with --plot FILE")
    window = _window(args.plot_window, scenario.seconds)
    if args.video:
        from biped_sim.show.video import VideoSettings, check_video

        video = VideoSettings.from_flags(args.fps, args.size)
        check_video(args.video, video, scenario)
    viewer = None
    if args.spawn:
        from biped_sim.show.record import LIVE_HZ, live

        viewer = live(scenario)
    result = simulate(
        scenario,
        controller,
        (spath.stem, cpath.stem),
        progress=not args.quiet,
        monitor=None if viewer is None else (viewer.send, LIVE_HZ),
    )
    if viewer is not None:
        viewer.finish(result.summary)
    if args.json:
        write_json(args.json, result.summary)
    if args.rrd:
        from biped_sim.show.record import write_rrd

        write_rrd(result, args.rrd, scenario)
    if args.plot:
        from biped_sim.show.plots import plot_run

        plot_run(result, args.plot, window)
    if args.video:
        from biped_sim.show.video import write_video

        wall0 = time.perf_counter()
        frames = write_video(result, scenario, args.video, video, progress=not args.quiet)
        wall_s = time.perf_counter() - wall0
        _say(
            args,
            f"{args.video}: {frames} frames in {wall_s:.1f} s, {1e3 * wall_s / frames:.0f} ms a frame",
        )
    _say(args, one_line(result.summary))
    return 0 if result.summary["success"] else 1


def cmd_view(args: argparse.Namespace) -> int:
    from biped_sim.show.view import view

    scenario, controller, spath, cpath = load_settings(
        args.scenario, _sets(args.set), args.controller
    )
    v = view(scenario, controller, args.seconds)
    fell = f", {v.outcome} at {v.fell_at_s:.2f} s" if v.fell_at_s is not None else ""
    print(
        f"{spath.stem} / {cpath.stem}: {v.sim_s:.1f} s simulated in the viewer in {v.wall_s:.1f} s{fell}"
    )
    return 0


def one_line(summary: dict[str, Any]) -> str:
    """A run's outcome in one line for the terminal."""
    s, f = summary, summary.get("final", {})
    head = f"{s['scenario']} / {s['controller']}: slope {s['slope_deg']:+.1f} deg, {s['outcome']}"
    head += f" at {s['fell_at_s']:.2f} s" if s["fell_at_s"] is not None else ""
    parts = [f"{s['sim_s']:.1f} s simulated in {s['wall_s']:.1f} s"]
    if s.get("warning"):
        parts.insert(0, f"MuJoCo {s['warning']['kind']}: {s['warning']['text']}")
    if s["outcome"] == "ok" and not s["success"]:
        parts.append("criterion not met: " + "; ".join(s["unmet"]))
    if s.get("steps") or "no steps" in s["unmet"]:  # a walk, or a run that should have been
        clearance = s["min_swing_clearance_mm"]
        parts += [
            f"{s['steps']} steps, {s['distance_m']:.2f} m, lateral {s['lateral_m']:+.3f} m",
            f"clearance >= {clearance:.1f} mm" if clearance is not None else "no complete step",
            f"saturation {100 * s['saturation']:.2f} %",
        ]
        if math.isfinite(s["cop_ds_rms_mm"]):
            parts.append(
                f"double-support CoP error {s['cop_ds_rms_mm']:.1f} mm RMS, "
                f"lag {s['cop_ds_lag_ms']:+.0f} ms"
            )
    elif "theta_deg" in f:
        parts.append(
            f"theta {f['theta_deg']:+.3f} deg, ankle torque {f['ankle_torque_nm']:+.4f} N m, CoP {f['cop_mm']:+.2f} mm"
        )
    elif "tilt_deg" in f:
        parts.append(
            f"torso tilt {f['tilt_deg']:.2f} deg, CoP ({f['cop_mm'][0]:+.2f}, {f['cop_mm'][1]:+.2f}) mm"
        )
        parts.append(f"load sum error {s['load_error_pct']:+.2f} %")
    return head + ": " + ", ".join(parts)


def stability_controller(
    args: argparse.Namespace, gains_key: str, default: str, kind: type, expected: str
) -> tuple[Any, Path]:
    """The controller file `biped-sim stability` analyses (`default` unless --controller), with
    --kp, --kd, --kf (under `gains_key`) and --gravity applied; one line unless a `kind`."""
    gains = {k: getattr(args, k) for k in ("kp", "kd", "kf") if getattr(args, k) is not None}
    overrides: dict[str, Any] = {f"{gains_key}.{k}": v for k, v in gains.items()}
    if args.gravity:
        overrides["gravity"] = args.gravity
    controller, path = load_controller(args.controller or default, overrides)
    if not isinstance(controller, kind):
        raise ConfigError(str(path), "type", f"expected {expected} (got {controller.type!r})")
    return controller, path


def cmd_stability(args: argparse.Namespace) -> int:
    from biped_sim.control.stability import analyse, characteristic
    from biped_sim.sim.model import PendulumParams, load_scene

    if args.phase:
        return walk_stability(args)
    if args.payload is not None:
        raise ConfigError(
            "--payload",
            None,
            "expected --phase double|single with it (the two-link model takes --force)",
        )
    controller, path = stability_controller(
        args, "balance", "pendulum", PendulumController, "a 'pendulum' controller"
    )
    fx, _, fz = _force(args.force) if args.force else (0.0, 0.0, 0.0)
    params = PendulumParams.from_model(load_scene("pendulum"))
    coefficients = characteristic(params, controller.balance, fx, fz, controller.gravity)
    if not all(math.isfinite(c) for c in coefficients):
        g = controller.balance
        raise ConfigError(
            str(path),
            "balance",
            "expected gains and a force small enough for a finite polynomial, eqs. (19)-(22) "
            f"(got kp {g.kp:g}, kd {g.kd:g}, kf {g.kf:g}, force {fx:g},0,{fz:g}: "
            f"p2 {coefficients[0]:g}, p1 {coefficients[1]:g}, p0 {coefficients[2]:g})",
        )
    report = analyse(params, controller.balance, fx, fz, controller.gravity)
    payload = report.as_dict(params) | {
        "controller": path.stem,
        "gravity": controller.gravity,
        "gains": controller.balance.model_dump(),
        "force_n": [fx, 0.0, fz],
    }
    if args.json:
        write_json(args.json, payload)
    lo, hi = report.kf_window
    _say(
        args,
        f"{path.stem} ({controller.gravity}): p2 {report.p2:.4g}, p1 {report.p1:.4g}, p0 {report.p0:.4g}: "
        f"{'stable' if report.stable else 'UNSTABLE'} (stable kf window {lo:.4g} .. {hi:.4g} m/s), "
        f"theta_f {math.degrees(report.theta_f):+.3f} deg",
    )
    return 0


PHASE_NAMES = {"double": ("double support", "phi"), "single": ("single support", "ankle roll")}


def walk_stability(args: argparse.Namespace) -> int:
    """`biped-sim stability --phase double|single`: eq. (24) in a walking phase."""
    from biped_sim.control.walk.settings import WalkController
    from biped_sim.control.walk.stability import analyse
    from biped_sim.robots import load_robot

    if args.force:
        raise ConfigError(
            "--force", None, "expected no force with --phase (the walking analysis takes --payload)"
        )
    payload = 0.0 if args.payload is None else args.payload
    if not (math.isfinite(payload) and 0.0 <= payload <= 5.0):
        raise ConfigError("--payload", None, f"expected a mass from 0 to 5 kg (got {payload:g})")
    key = "double_support" if args.phase == "double" else "single_support"
    controller, path = stability_controller(
        args, f"{key}.balance", "walk", WalkController, "a 'walk' controller for --phase"
    )
    report = analyse(load_robot(), controller, args.phase, payload_kg=payload)
    if args.json:
        write_json(args.json, report.as_dict() | {"controller": path.stem, "payload_kg": payload})
    pt, g, (lo, hi) = report.point, report.gains, report.kf_window
    phase, coordinate = PHASE_NAMES[args.phase]
    roots = ", ".join(
        f"{r.real:.4g}{r.imag:+.4g}j" if r.imag else f"{r.real:.4g}" for r in report.roots
    )
    _say(
        args,
        f"{path.stem}, {phase} ({controller.gravity}, payload {payload:g} kg): {coordinate} "
        f"{math.degrees(pt.q):+.2f} deg at P_d {1000 * report.p_d:+.1f} mm; I {pt.inertia:.4g} "
        f"kg m^2, c {pt.damping:.3g} N m s/rad, a {pt.cop_rate:.4g} m/rad, b {pt.cop_accel:.4g} "
        f"m s^2/rad, K_g {pt.gravity_stiffness:.4g} N m/rad, k {pt.kp_scale:.4g}, W {pt.weight:.4g} N",
    )
    _say(
        args,
        f"kp {g.kp:g}, kd {g.kd:g}, kf {g.kf:g}: p2 {report.p2:.4g}, p1 {report.p1:.4g}, "
        f"p0 {report.p0:.4g}, roots {roots}: {'stable' if report.stable else 'UNSTABLE'} "
        f"(stable kf window {lo:.4g} .. {hi:.4g} N/s)",
    )
    return 0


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
    _say(args, report(result))
    return 0


def _tables(args: argparse.Namespace, name: str, rows: list[dict[str, Any]], table: str) -> int:
    if args.json:
        write_json(args.json, {"rows": rows})
    _readme(args, name, table)
    return 0


def _readme(args: argparse.Namespace, name: str, table: str) -> None:
    """Print `table`; with `--readme`, write it between the `name` (or `--marker`) markers."""
    from biped_sim.experiments.sweeps import write_between_markers

    if args.readme:
        try:
            write_between_markers(Path(args.readme), args.marker or name, table)
        except (OSError, ValueError) as e:
            raise ConfigError(args.readme, None, f"cannot update the {name} table ({e})") from None
    _say(args, table)


def cmd_ablation(args: argparse.Namespace) -> int:
    from biped_sim.experiments.sweeps import ablation, ablation_table

    rows = ablation(args.scenario, args.controller, args.seconds, args.workers, _sets(args.set))
    return _tables(args, "ablation", rows, ablation_table(rows, args.seconds))


def cmd_walks(args: argparse.Namespace) -> int:
    from biped_sim.experiments.sweeps import walks, walks_table

    rows = walks(args.controller, args.seconds, args.workers, _sets(args.set))
    return _tables(args, "walks", rows, walks_table(rows, args.seconds))


def cmd_departures(args: argparse.Namespace) -> int:
    from biped_sim.experiments.departures import departures, departures_table

    rows = departures(args.controller, args.seconds, args.workers, _sets(args.set))
    return _tables(args, "departures", rows, departures_table(rows, args.seconds))


def cmd_frontier(args: argparse.Namespace) -> int:
    from biped_sim.experiments.frontier import tables

    for marker, table in tables(Path(args.out)).items():
        _say(args, f"{marker}:")
        _readme(args, marker, table)
    return 0


def _saved_study(path: str) -> dict[str, Any]:
    """A study written by `convergence --json`, or a one-line `ConfigError`."""
    import json

    try:
        out = json.loads(Path(path).read_text())
    except OSError as e:
        raise ConfigError("--from", None, f"cannot read {path!r} ({e.strerror})") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ConfigError("--from", None, f"expected a JSON file (got {path!r}: {e})") from None
    if not isinstance(out, dict) or not {"rows", "replicas"} <= out.keys():
        raise ConfigError("--from", None, f"expected a study written by --json (got {path!r})")
    return out


def cmd_convergence(args: argparse.Namespace) -> int:
    from biped_sim.experiments.convergence import Plan, rejudge, study, study_table

    if args.from_json:
        out = rejudge(_saved_study(args.from_json))
    else:
        out = study(Plan(walk_s=args.seconds), args.workers)
    if args.json:
        write_json(args.json, out)
    _readme(args, "convergence", study_table(out))
    return 0


def cmd_invariance(args: argparse.Namespace) -> int:
    from biped_sim.experiments.sweeps import ground_invariance, invariance_table

    out = ground_invariance(args.controller, args.seconds, args.workers, _sets(args.set))
    table = invariance_table(out)
    if args.json:
        write_json(args.json, out)
    if args.plot:
        from biped_sim.show.plots import plot_invariance

        plot_invariance(out, args.plot)
    _readme(args, "invariance", table)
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


def _scenario_command(sub: Any, name: str, help_: str, func: Any) -> argparse.ArgumentParser:
    """A subcommand on one scenario: SCENARIO, --controller and --set."""
    sp = sub.add_parser(name, help=help_)
    sp.add_argument("scenario", help="a name in scenarios/ or a path to a TOML file")
    sp.add_argument(
        "--controller", help="a name in controllers/ or a path (default: the scenario's)"
    )
    sp.add_argument(
        "--set", action="append", default=[], metavar="KEY=VALUE", help="override a setting"
    )
    sp.set_defaults(func=func)
    return sp


def _sweep(sub: Any, name: str, help_: str, func: Any) -> argparse.ArgumentParser:
    """A sweep subcommand with the options every sweep takes."""
    sp = sub.add_parser(name, help=help_)
    sp.add_argument(
        "--controller", help="a name in controllers/ or a path (default: the scenarios')"
    )
    sp.add_argument("--seconds", type=float, default=60.0, help="simulated time per run [s]")
    sp.add_argument("--workers", type=int, help="processes (default: the cores)")
    sp.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a setting in every run",
    )
    sp.add_argument("--json", metavar="FILE", help="write the results as JSON")
    sp.set_defaults(func=func)
    return sp


class _Parser(argparse.ArgumentParser):
    """argparse's parser with its errors on one line, as every other bad input (exit 2)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="biped-sim", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)

    run = _scenario_command(sub, "run", "run a scenario", cmd_run)
    run.add_argument("--seconds", type=float, help="simulated time [s]")
    run.add_argument(
        "--slope", type=float, help="floor slope [deg], + rises in the walking direction"
    )
    run.add_argument(
        "--force", help="constant external force FX,FY,FZ [N], world frame, at the body's CoM"
    )
    run.add_argument(
        "--cross-slope",
        type=float,
        help="floor roll about the walking direction [deg], + rises to the left",
    )
    run.add_argument(
        "--push",
        help="impulse IX,IY,IZ [N s], world frame, at the body's CoM, over push.duration_s "
        "(0.1 s) from push.start_s (1 s)",
    )
    run.add_argument("--payload", type=float, help="mass added to the body/torso [kg]")
    run.add_argument("--friction", type=float, help="floor sliding friction coefficient")
    run.add_argument("--noise", type=float, help="load-cell noise std [N]")
    run.add_argument("--seed", type=int, help="noise (and spike fault) seed")
    run.add_argument(
        "--replica", type=int, help="replica K: 1e-6 N more load-cell noise, seeded K (0: none)"
    )
    run.add_argument("--json", metavar="FILE", help="write the run's summary as JSON")
    run.add_argument("--rrd", metavar="FILE", help="write a rerun recording")
    run.add_argument(
        "--spawn", action="store_true", help="stream the run to a rerun viewer, live (30 Hz)"
    )
    run.add_argument("--plot", metavar="FILE", help="write a PNG of the run's traces")
    run.add_argument(
        "--plot-window",
        metavar="START,END",
        help="the plot's time window [s] (default: the last 5 s of long runs)",
    )
    run.add_argument(
        "--video", metavar="FILE", help="render the run to a .gif or .mp4 (MuJoCo's renderer)"
    )
    run.add_argument("--fps", type=float, default=25.0, help="the video's frames per second")
    run.add_argument("--size", default="320x240", metavar="WxH", help="the video's frame size [px]")
    run.add_argument("--quiet", action="store_true", help="no progress bar")

    vw = _scenario_command(
        sub, "view", "MuJoCo's interactive viewer, the controller running in real time", cmd_view
    )
    vw.add_argument(
        "--seconds",
        type=float,
        help="close after this simulated time [s] (default: run until closed)",
    )

    st = sub.add_parser(
        "stability",
        help="Routh-Hurwitz analysis of the two-link model, eqs. (16)-(22), or of a walking phase",
    )
    st.add_argument(
        "--phase",
        choices=["double", "single"],
        help="a walking phase, eq. (24) on phi or the support ankle roll (default: the two-link model)",
    )
    st.add_argument(
        "--controller",
        help="a pendulum controller (default: pendulum), with --phase a walk one (default: walk)",
    )
    st.add_argument("--kp", type=float, help="[N m/rad] (with --phase: that phase's)")
    st.add_argument("--kd", type=float, help="[N m s/rad]")
    st.add_argument("--kf", type=float, help="[m/s]; with --phase [N/s]")
    st.add_argument(
        "--gravity", choices=["model", "cop", "none"], help="the gravity term (default: the file's)"
    )
    st.add_argument("--force", help="external force FX,FY,FZ [N]")
    st.add_argument("--payload", type=float, help="[kg] on the torso, with --phase")
    st.add_argument("--json", metavar="FILE", help="write the analysis as JSON")
    st.set_defaults(func=cmd_stability)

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

    bn = sub.add_parser(
        "bench", help="steps per second of the raw physics, the walk and the recorded walk"
    )
    bn.add_argument("--scenario", default="flat", help="the scenario (default: flat)")
    bn.add_argument("--seconds", type=float, default=10.0, help="simulated time per run [s]")
    bn.add_argument("--repeats", type=int, default=5, help="interleaved repetitions (median)")
    bn.add_argument("--json", metavar="FILE", help="write the benchmark as JSON")
    bn.set_defaults(func=cmd_bench)

    ab = _sweep(
        sub,
        "ablation",
        "slope (-5, 0, +5) x gravity term -> outcome, steps, distance",
        cmd_ablation,
    )
    ab.add_argument(
        "scenario", nargs="?", default="flat", help="the walking scenario (default: flat)"
    )
    wk = _sweep(
        sub,
        "walks",
        "flat, +5 and -5 degrees without and with load-cell noise and filter",
        cmd_walks,
    )
    dp = _sweep(
        sub,
        "departures",
        "where the simulation departs from the paper, each switched off on -5, 0 and +5 degrees",
        cmd_departures,
    )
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
    fr = sub.add_parser(
        "frontier",
        help="the frontier's tables (issue 12) from the frontier_* and torsion_cross sweeps' results",
    )
    fr.add_argument("--out", default="out", metavar="DIR", help="the sweeps' --out (default: out/)")
    fr.add_argument("--readme", metavar="FILE", help="replace each table between its markers")
    fr.set_defaults(func=cmd_frontier, marker=None)
    iv = _sweep(
        sub, "invariance", "Fig. 1: lateral CoP and joint angles over a gait cycle", cmd_invariance
    )
    iv.add_argument("--plot", metavar="FILE", help="write a PNG of the profiles")
    for sp, name in ((ab, "ablation"), (wk, "walks"), (dp, "departures"), (iv, "invariance")):
        sp.add_argument(
            "--readme", metavar="FILE", help=f"replace the table between the {name} markers"
        )
        sp.add_argument("--marker", help=f"the markers' name (default: {name})")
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
    return ap


def one_line_text(text: str) -> str:
    """`text` with each unprintable character (a newline in a name echoed back) escaped."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def _interrupt(signum: int, frame: Any) -> None:
    """Ctrl-C: stop the work, deaf to the next Ctrl-C while it stops and Python exits."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    previous = signal.signal(signal.SIGINT, _interrupt)
    try:
        check_gl()
        check_numbers(args)
        check_outputs(args)
        code = args.func(args)
    except (Interrupted, KeyboardInterrupt) as e:
        said = f": {e}" if isinstance(e, Interrupted) else ""
        print(f"biped-sim: interrupted{said}", file=sys.stderr)
        return 130  # Ctrl-C left ignored: Python exits next
    except BipedSimError as e:
        print(f"biped-sim: error: {one_line_text(str(e))}", file=sys.stderr)
        code = 2
    signal.signal(signal.SIGINT, previous)
    return code


if __name__ == "__main__":
    sys.exit(main())
