"""`biped-sim stability`: the Routh-Hurwitz analysis of the two-link model or a walking phase."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from biped_sim.cli.common import say, vector, write_table
from biped_sim.control.pendulum.settings import PendulumController
from biped_sim.errors import ConfigError
from biped_sim.outputs import write_json
from biped_sim.run_settings import controller_file


def stability_controller(
    args: argparse.Namespace,
    gains_key: str,
    default: str,
    kind: type,
    expected: str,
    gravity_key: str = "gravity",
) -> tuple[Any, Path]:
    """The controller file `biped-sim stability` analyses (`default` unless --controller), with
    --kp, --kd, --kf (under `gains_key`) and --gravity (as `gravity_key`) applied; one line
    unless a `kind`."""
    gains = {k: getattr(args, k) for k in ("kp", "kd", "kf") if getattr(args, k) is not None}
    overrides: dict[str, Any] = {f"{gains_key}.{k}": v for k, v in gains.items()}
    if args.gravity:
        overrides[gravity_key] = args.gravity
    controller, path = controller_file(args.controller or default, overrides)
    if not isinstance(controller, kind):
        raise ConfigError(str(path), "type", f"expected {expected} (got {controller.type!r})")
    return controller, path


def cmd_stability(args: argparse.Namespace) -> int:
    from biped_sim.control.stability import analyse, characteristic
    from biped_sim.sim.model import PendulumParams, load_scene

    if args.page is not None:
        return phase_tables(args)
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
    fx, _, fz = vector(args.force) if args.force else (0.0, 0.0, 0.0)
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
    say(
        args,
        f"{path.stem} ({controller.gravity}): p2 {report.p2:.4g}, p1 {report.p1:.4g}, p0 {report.p0:.4g}: "
        f"{'stable' if report.stable else 'UNSTABLE'} (stable kf window {lo:.4g} .. {hi:.4g} m/s), "
        f"theta_f {math.degrees(report.theta_f):+.3f} deg",
    )
    return 0


def phase_tables(args: argparse.Namespace) -> int:
    """`biped-sim stability --page`: both walking phases' tables between their markers."""
    from biped_sim.control.walk.settings import WalkController
    from biped_sim.robots import load_robot
    from biped_sim.studies.phase_tables import tables

    for flag in ("phase", "kp", "kd", "kf", "gravity", "force", "payload", "json"):
        if getattr(args, flag) is not None:
            raise ConfigError(f"--{flag}", None, "expected none with --page (the file's gains)")
    controller, _ = stability_controller(
        args, "double_support.balance", "walk", WalkController, "a 'walk' controller for --page"
    )
    made = tables(load_robot(), controller)
    for marker, table in made.items():
        say(args, f"{marker}:")
        write_table(args, marker, table)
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
        args,
        f"{key}.balance",
        "walk",
        WalkController,
        "a 'walk' controller for --phase",
        f"{key}.gravity",
    )
    report = analyse(load_robot(), controller, args.phase, payload_kg=payload)
    if args.json:
        write_json(args.json, report.as_dict() | {"controller": path.stem, "payload_kg": payload})
    pt, g, (lo, hi) = report.point, report.gains, report.kf_window
    phase, coordinate = PHASE_NAMES[args.phase]
    unit = "m/s" if report.feedback == "force" else "N/s"  # eq. (2)'s kf, or eq. (24)'s
    roots = ", ".join(
        f"{r.real:.4g}{r.imag:+.4g}j" if r.imag else f"{r.real:.4g}" for r in report.roots
    )
    say(
        args,
        f"{path.stem}, {phase} ({report.gravity}, payload {payload:g} kg): {coordinate} "
        f"{math.degrees(pt.q):+.2f} deg at P_d {1000 * report.p_d:+.1f} mm; I {pt.inertia:.4g} "
        f"kg m^2, c {pt.damping:.3g} N m s/rad, a {pt.cop_rate:.4g} m/rad, b {pt.cop_accel:.4g} "
        f"m s^2/rad, K_g {pt.gravity_stiffness:.4g} N m/rad, k {pt.kp_scale:.4g}, W {pt.weight:.4g} N",
    )
    say(
        args,
        f"kp {g.kp:g}, kd {g.kd:g}, kf {g.kf:g}: p2 {report.p2:.4g}, p1 {report.p1:.4g}, "
        f"p0 {report.p0:.4g}, roots {roots}: {'stable' if report.stable else 'UNSTABLE'} "
        f"(stable kf window {lo:.4g} .. {hi:.4g} {unit})",
    )
    return 0


def add_stability(sub: Any) -> None:
    """The `stability` subcommand."""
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
    st.add_argument(
        "--kf", type=float, help="[m/s]; with --phase [N/s] (eq. 2's single support: m/s)"
    )
    st.add_argument(
        "--gravity",
        choices=["model", "cop", "none"],
        help="the gravity term (default: the file's; with --phase the phase's)",
    )
    st.add_argument("--force", help="external force FX,FY,FZ [N]")
    st.add_argument("--payload", type=float, help="[kg] on the torso, with --phase")
    st.add_argument("--json", metavar="FILE", help="write the analysis as JSON")
    st.add_argument(
        "--page",
        nargs="?",
        const="",
        metavar="FILE",
        help="write both walking phases' tables (the walk file's gains, its windows over an extra "
        "mass) between their markers in FILE, or without FILE in the page under ./docs that "
        "holds them",
    )
    st.set_defaults(func=cmd_stability, marker=None)
