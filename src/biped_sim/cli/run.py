"""`biped-sim run` and `biped-sim view`: one scenario, judged, recorded or watched."""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from biped_sim.cli.common import plot_window, say, scenario_command, sets, vector
from biped_sim.errors import ConfigError
from biped_sim.outputs import write_json
from biped_sim.run_settings import load_settings
from biped_sim.scenario import RUN_FLAGS, VECTOR_FLAGS, Scenario

OVERLAY_HELP = (
    "marks: some of cop,p_d,loads,phase (the true CoP, the controller's P_d, the cells' true "
    "loads, the phase as a caption), all or none (default: all)"
)

if TYPE_CHECKING:
    from biped_sim.sim.summary import Summary


def cmd_run(args: argparse.Namespace) -> int:
    from biped_sim.sim.run import simulate

    scenario, controller, spath, cpath = load_settings(
        args.scenario, run_overrides(args), args.controller
    )
    outputs = RunOutputs.checked(args, scenario)  # before the run: bad flags are one line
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
    outputs.write(args, result, scenario)
    say(args, one_line(result.summary, " ".join(args.set)))
    return 0 if result.summary.success else 1


def run_overrides(args: argparse.Namespace) -> dict[str, Any]:
    """The scenario's and controller's keys the command line sets: `--set`, then the flags."""
    overrides = sets(args.set)
    for flag, key in RUN_FLAGS.items():
        if getattr(args, flag) is not None:
            overrides[key] = getattr(args, flag)
    for flag, key in VECTOR_FLAGS.items():
        if getattr(args, flag) is not None:
            overrides[key] = vector(getattr(args, flag), flag)
    return overrides


@dataclass(frozen=True)
class RunOutputs:
    """What `run` writes beside its line, its flags checked before the run: the plot's window,
    the video's settings and overlay (None without `--video`)."""

    window: tuple[float, float] | None
    video: Any = None
    overlay: Any = None

    @classmethod
    def checked(cls, args: argparse.Namespace, scenario: Scenario) -> RunOutputs:
        if args.plot_window is not None and not args.plot:
            raise ConfigError("--plot-window", args.plot_window, "expected with --plot FILE")
        window = plot_window(args.plot_window, scenario.seconds)
        if args.overlay is not None and not args.video:
            raise ConfigError("--overlay", args.overlay, "expected with --video FILE")
        if not args.video:
            return cls(window)
        from biped_sim.show.overlay import Overlay
        from biped_sim.show.video import VideoSettings, check_video

        video = VideoSettings.from_flags(args.fps, args.size)
        overlay = Overlay.from_flag(args.overlay or "all")  # a bad flag before the GL check
        check_video(args.video, video, scenario)
        return cls(window, video, overlay)

    def write(self, args: argparse.Namespace, result: Any, scenario: Scenario) -> None:
        """The JSON (with what `--set` changed), the recording, the plot and the video."""
        if args.json:
            write_json(args.json, result.summary.as_dict() | {"set": sets(args.set)})
        if args.rrd:
            from biped_sim.show.record import write_rrd

            write_rrd(result, args.rrd, scenario)
        if args.plot:
            from biped_sim.show.plots import plot_run

            plot_run(result, args.plot, self.window, " ".join(args.set))
        if args.video:
            from biped_sim.show.video import write_video

            wall0 = time.perf_counter()
            frames = write_video(
                result, scenario, args.video, self.video, not args.quiet, self.overlay
            )
            wall_s = time.perf_counter() - wall0
            rate = f"{1e3 * wall_s / frames:.0f} ms a frame"
            say(args, f"{args.video}: {frames} frames in {wall_s:.1f} s, {rate}")


def cmd_view(args: argparse.Namespace) -> int:
    from biped_sim.show.overlay import Overlay
    from biped_sim.show.view import view

    scenario, controller, spath, cpath = load_settings(
        args.scenario, sets(args.set), args.controller
    )
    v = view(scenario, controller, args.seconds, Overlay.from_flag(args.overlay))
    fell = f", {v.outcome} at {v.fell_at_s:.2f} s" if v.fell_at_s is not None else ""
    print(
        f"{spath.stem} / {cpath.stem}: {v.sim_s:.1f} s simulated in the viewer in {v.wall_s:.1f} s{fell}"
    )
    return 0


def one_line(s: Summary, changed: str = "") -> str:
    """A run's outcome in one line for the terminal: what ran (with the `--set` overrides
    `changed`, as given) and how it ended, the time it took, then its robot's figures
    (`Summary.report`)."""
    head = f"{s.scenario} / {s.controller}" + (f" [{changed}]" if changed else "")
    head += f": slope {s.slope_deg:+.1f} deg, {s.outcome}"
    head += f" at {s.fell_at_s:.2f} s" if s.fell_at_s is not None else ""
    parts = [f"{s.sim_s:.1f} s simulated in {s.wall_s - s.compile_s:.1f} s"]
    if s.compile_s:
        parts[0] += f" (after {s.compile_s:.1f} s compiling)"
    if s.warning:
        parts.insert(0, f"MuJoCo {s.warning['kind']}: {s.warning['text']}")
    if s.outcome == "ok" and not s.success:
        parts.append("criterion not met: " + "; ".join(s.unmet))
    return head + ": " + ", ".join(parts + s.report())


def add_run(sub: Any) -> None:
    """The `run` subcommand."""
    run = scenario_command(sub, "run", "run a scenario", cmd_run)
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
    run.add_argument("--overlay", metavar="MARKS", help=f"the video's {OVERLAY_HELP}")
    run.add_argument("--quiet", action="store_true", help="no progress bar")


def add_view(sub: Any) -> None:
    """The `view` subcommand."""
    vw = scenario_command(
        sub, "view", "MuJoCo's interactive viewer, the controller running in real time", cmd_view
    )
    vw.add_argument(
        "--seconds",
        type=float,
        help="close after this simulated time [s] (default: run until closed)",
    )
    vw.add_argument(
        "--overlay", metavar="MARKS", default="all", help=f"the viewer's {OVERLAY_HELP}"
    )
