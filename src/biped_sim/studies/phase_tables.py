"""The walking phases' tables (docs: the walking phases' stability), written by
`biped-sim stability --page`: each phase's linear model of eq. (24) at its operating point with
the controller file's gains, and each phase's kf window over an extra mass on the torso."""

from __future__ import annotations

import math
from typing import Any

from biped_sim.control.walk.operating_point import PHASES, WalkPhase
from biped_sim.control.walk.settings import WalkController
from biped_sim.control.walk.stability import WalkStabilityReport, analyse
from biped_sim.sim.model import G

PHASE_NAMES = {"double": "double support", "single": "single support"}
MARKERS = ("phases", "phase-windows")
"""The tables' markers, in `tables`' order."""
PAYLOADS_KG = (0.0, 1.0, 1.5, 3.0)
"""The extra masses of the windows' table."""


def roots_text(report: WalkStabilityReport) -> str:
    """The closed loop's roots, a complex pair as `re +- im j`."""
    real = [f"{r.real:.3g}" for r in report.roots if r.imag == 0]
    pairs = [f"{r.real:.3g} +- {r.imag:.3g}j" for r in report.roots if r.imag > 0]
    return ", ".join(real + pairs)


def model_line(robot: Any, settings: WalkController, phase: WalkPhase) -> str:
    """A phase's line: its operating point, the file's gains, its window and where kf sits."""
    r = analyse(robot, settings, phase)
    pt, g, (lo, _) = r.point, r.gains, r.kf_window
    mgb = pt.cop_mass * G * pt.cop_accel
    share = f"{100 * g.kf / lo:.0f} % of the way to lo" if lo else "no window"
    return (
        f"| {PHASE_NAMES[phase]} | {math.degrees(pt.q):.2f} | {pt.inertia:.4g} | {pt.damping:.2g} "
        f"| {pt.cop_rate:.4g} | {pt.cop_accel:.4g} | {pt.gravity_stiffness:.3g} | {pt.kp_scale:.3g} "
        f"| {g.kp:g}, {g.kd:g} | {lo:.1f} .. 0 | {g.kf:g}: {share}; roots {roots_text(r)} "
        f"| {mgb:.3g} |"
    )


def model_table(robot: Any, settings: WalkController) -> str:
    """Both phases' linear models."""
    head = (
        "| phase | q [deg] | I [kg m^2] | c [N m s/rad] | a [m/rad] | b [m s^2/rad] "
        "| K_g [N m/rad] | k | kp, kd | kf window [N/s] | the file's kf [N/s] | M g b [kg m^2] |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|"
    )
    return "\n".join([head, *(model_line(robot, settings, p) for p in PHASES)])


def windows_table(robot: Any, settings: WalkController) -> str:
    """Each phase's lo over PAYLOADS_KG, and whether the file's kf sits where gain keeping
    leaves it, [margin/2, 1 - margin/2] of the window from lo (`keeping.kept_kf`)."""
    m = settings.tuning.margin
    heads = " | ".join(f"{PHASE_NAMES[p]}: lo [N/s] | kf kept as it is" for p in PHASES)
    lines = [f"| extra mass [kg] | {heads} |", "|---" * (1 + 2 * len(PHASES)) + "|"]
    for kg in PAYLOADS_KG:
        cells = []
        for phase in PHASES:
            r = analyse(robot, settings, phase, payload_kg=kg)
            lo, kf = r.kf_window[0], r.gains.kf
            inside = (1 - m / 2) * lo <= kf <= m / 2 * lo
            cells += [f"{lo:.1f}", "yes" if inside else "no"]
        lines.append(f"| {kg:g} | {' | '.join(cells)} |")
    return "\n".join(lines)


def tables(robot: Any, settings: WalkController) -> dict[str, str]:
    """The page's tables by their markers."""
    return dict(
        zip(MARKERS, (model_table(robot, settings), windows_table(robot, settings)), strict=True)
    )
