"""The walking phases' Routh-Hurwitz windows (`control.walk.stability`) against simulation, as the
32-triple grid checks the two-link model: each phase held, its gains set, a small lateral push.

- Double support from the walk's first instant (the home posture: soles flat side by side, the
  CoM between them), the phase machine frozen, P_d and the CoM reference constant at the soles'
  midpoint (`walk.double_support` at elapsed 0).
- Single support: the walk as it is until `SINGLE_STEP`-th single support is `hold_s` into the
  phase (the middle of the lift bump); then its phase machine frozen and its clock held there
  (`walk.single_support` at that elapsed: the hips at their targets, the constant P_d).

The gains under test act from the hold on; a push of `PUSH_NS` at the torso `PUSH_AFTER_S` after
it perturbs the phase. The simulated verdict is the truth's (`judged`): settled or not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import Field

from biped_sim.control.laws import gains_of
from biped_sim.control.settings import Gains
from biped_sim.control.walk.controller import NO_START, WalkBalance
from biped_sim.control.walk.gait import Phase
from biped_sim.control.walk.operating_point import WalkPhase
from biped_sim.control.walk.params import plain
from biped_sim.control.walk.phases import switching
from biped_sim.control.walk.settings import WalkController
from biped_sim.control.walk.stability import WalkStabilityReport, analyse
from biped_sim.robots import load_robot
from biped_sim.robots.biped import HINGES, LEFT, MOTORS, RIGHT, SIDES
from biped_sim.robots.biped.metrics import CONTACT_N
from biped_sim.run_settings import controller_file, load_settings
from biped_sim.settings_files import _Settings
from biped_sim.sim.controller import Robot
from biped_sim.sim.run import RunResult, simulate
from biped_sim.sim.sensing import Observation
from biped_sim.studies.two_link import RH_FRACTIONS
from biped_sim.sweeping.registry import STUDIES, Study

SINGLE_STEP = 3  # the held single support: the walk's third (left support, about 2.3 s in)
PUSH_NS = 0.1  # [N s] lateral, over 0.1 s
PUSH_AFTER_S = 0.5  # [s] after the hold begins
HELD_S = 5.0  # [s] simulated after the hold begins
SETTLED_DEG = 0.1  # [deg] peak-to-peak of the held coordinate over the last second
NEAR_DEG = 3.0  # [deg] and its end this close to the operating point's
GRID_PAIRS: dict[WalkPhase, tuple[tuple[float, float], ...]] = {
    "double": ((15.0, 1.5), (7.5, 0.75), (30.0, 3.0), (15.0, 0.75)),
    "single": ((10.0, 1.0), (5.0, 0.5), (20.0, 2.0), (10.0, 0.5)),
}
"""(kp, kd) per phase: the controller file's, half and twice both, and half the damping."""


class HeldPhase(WalkBalance):
    """The walk controller held in one phase (module docstring), with `gains` from the hold on."""

    def __init__(self, settings: WalkController, phase: WalkPhase, gains: Gains) -> None:
        super().__init__(settings)
        self.phase, self.gains = phase, gains
        self.rate_hz, self.filter_cutoff_hz = settings.rate_hz, settings.filter.cutoff_hz

    def reset(self, robot: Robot) -> None:
        super().reset(robot)
        self.held_since: float | None = None
        self.steps = 0  # single supports entered
        self.start = NO_START
        gains = gains_of(self.gains)
        self.held_laws = plain(
            self.laws._replace(
                double=self.laws.double._replace(gains=gains),
                single=self.laws.single._replace(gains=gains),
            )
        )

    def kept(self, phase: WalkPhase, side: int, q: np.ndarray) -> tuple[Any, ...]:
        """The walk's laws until the hold, then the hold's gains (never tuned)."""
        return super().kept(phase, side, q) if self.held_since is None else self.held_laws

    def step(self, obs: Observation) -> np.ndarray:
        s = self.settings
        if self.phase == "double":
            self.kin.update(obs.q)
            if self.held_since is None:
                if float(obs.load.sum()) < 0.5 * self.weight:
                    return np.zeros(len(MOTORS))
                target_y, _ = switching(self.kin.pose, self.kin.tree, RIGHT, LEFT, obs.load)
                self.held_since, self.start = obs.time, (target_y / 2, target_y / 2, 0.0)
            return self.double(obs, RIGHT, LEFT, 0.0, self.start)
        machine, hold_s = self.machine, s.hips.lift_s / 2
        if self.held_since is None:
            before = machine.phase
            u = super().step(obs)
            if machine.phase is not before and machine.phase in SUPPORTS:
                self.steps += 1
            if self.steps < SINGLE_STEP or obs.time - machine.entered_s < hold_s:
                return u
            self.held_since = obs.time
        self.kin.update(obs.q)
        return self.single(obs, SIDES.index(machine.support), hold_s)


SUPPORTS = (Phase.LEFT_SUPPORT, Phase.RIGHT_SUPPORT)


def hold_start_s(settings: WalkController, phase: WalkPhase) -> float:
    """[s] when the hold begins in a walk from rest (double support: at once)."""
    if phase == "double":
        return 0.0
    controller = HeldPhase(settings, phase, settings.single_support.balance)
    simulate(load_settings("flat", {"seconds": 4.0})[0], controller)
    return float(controller.held_since or math.nan)


@dataclass(frozen=True)
class HeldRun:
    """One held phase's simulated outcome."""

    gains: Gains
    settled: bool
    fell_at_s: float | None
    ptp_deg: float  # the held coordinate's peak-to-peak over the last second [deg]
    final_deg: float  # the held coordinate at the end [deg]
    edge: float  # fraction of the held time a loaded sole stood on its inner or outer cells only
    both_feet: float  # fraction of the held time both soles were on the floor (the truth's)


def held_coordinate(phase: WalkPhase, qpos: np.ndarray) -> np.ndarray:
    """[rad] phi (the mean ankle roll) or the left ankle roll (the held single support's), from
    the truth's qpos rows."""
    rolls = [7 + HINGES.index(f"{side}_ankle_roll") for side in SIDES]
    return qpos[:, rolls].mean(axis=1) if phase == "double" else qpos[:, rolls[LEFT]]


def held_run(settings: WalkController, report: WalkStabilityReport, start_s: float) -> HeldRun:
    """Hold the report's phase with its gains (the hold beginning at `start_s`, `hold_start_s`),
    push it, judge it against the report's operating point."""
    phase = report.point.phase
    scenario = load_settings(
        "flat",
        {
            "seconds": start_s + HELD_S,
            "push.impulse_ns": [0.0, PUSH_NS, 0.0],
            "push.start_s": start_s + PUSH_AFTER_S,
        },
    )[0]
    result = simulate(scenario, HeldPhase(settings, phase, report.gains))
    return judged(result, phase, report, start_s)


def judged(
    result: RunResult, phase: WalkPhase, report: WalkStabilityReport, start_s: float
) -> HeldRun:
    """The run's verdict from its truth: settled when standing, still (SETTLED_DEG over the last
    second) and within NEAR_DEG of the operating point."""
    s = result.series
    t, q = s["time"], held_coordinate(phase, s["qpos"])
    last, held = t >= t[-1] - 1.0, t >= start_s
    load = s["load_raw"][held].reshape(-1, 2, 2, 2)  # row, foot, front/rear, outer/inner
    sides = load.sum(axis=2)
    loaded = sides.sum(axis=2) > CONTACT_N
    on_edge = loaded & (sides.min(axis=2) < 0.01 * sides.sum(axis=2))
    ptp, final = math.degrees(float(np.ptp(q[last]))), math.degrees(float(q[-1]))
    near = abs(final - math.degrees(report.point.q)) < NEAR_DEG
    return HeldRun(
        report.gains,
        result.outcome == "ok" and ptp < SETTLED_DEG and near,
        result.fell_at_s,
        ptp,
        final,
        float(on_edge.any(axis=1).mean()),
        float(loaded.all(axis=1).mean()),
    )


def grid(
    settings: WalkController, phase: WalkPhase
) -> list[tuple[float, WalkStabilityReport, HeldRun]]:
    """Each (kp, kd) of GRID_PAIRS with kf at RH_FRACTIONS of its window (from `lo` to 0): the
    fraction, the prediction at the held phase's operating point and the simulated run."""
    robot = load_robot()
    start_s = hold_start_s(settings, phase)
    out = []
    for kp, kd in GRID_PAIRS[phase]:
        window = held_report(robot, settings, phase, kp, kd, 0.0).kf_window
        for fraction in RH_FRACTIONS:
            kf = window[0] + fraction * (window[1] - window[0])
            report = held_report(robot, settings, phase, kp, kd, kf)
            out.append((fraction, report, held_run(settings, report, start_s)))
    return out


def held_report(
    robot: Any, settings: WalkController, phase: WalkPhase, kp: float, kd: float, kf: float
) -> WalkStabilityReport:
    """The analysis at the held phase's operating point: double support with the home posture's
    hip_swing (0), single support as `walk.stability.motion` has it."""
    swing = 0.0 if phase == "double" else None
    return analyse(robot, settings, phase, LEFT, gains=Gains(kp=kp, kd=kd, kf=kf), swing_rad=swing)


class HeldPlan(_Settings):
    """The controller file whose phases are held: the `[study]` table of sweeps/held_phases.toml."""

    controller: str = Field(min_length=1)


def study(plan: HeldPlan, workers: int | None = None) -> dict[str, Any]:
    """Both phases' grids (`grid`), each run as a row (run here, one after another)."""
    settings = controller_file(plan.controller, {})[0]
    rows = [
        held_row(phase, fraction, report, run)
        for phase in GRID_PAIRS
        for fraction, report, run in grid(settings, phase)
    ]
    return {"plan": plan.model_dump(mode="json"), "rows": rows}


def held_row(
    phase: WalkPhase, fraction: float, report: WalkStabilityReport, run: HeldRun
) -> dict[str, Any]:
    """A grid's triple: its prediction and its run."""
    g = run.gains
    return {"phase": phase, "kp": g.kp, "kd": g.kd, "kf": g.kf, "fraction": fraction} | {
        "predicted": report.stable,
        "settled": run.settled,
        "fell_at_s": run.fell_at_s,
        "ptp_deg": run.ptp_deg,
        "off_deg": run.final_deg - math.degrees(report.point.q),
        "edge_pct": 100.0 * run.edge,
    }


def held_cell(r: dict[str, Any]) -> str:
    """A run's cell: ok, or how it failed (when it fell, how far it leaned off the operating
    point, or its last second's peak-to-peak) and the share of the held time a sole stood on
    its edge; `*` where eq. (24) says otherwise."""
    if r["settled"]:
        word = "ok"
    elif r["fell_at_s"] is not None:
        word = f"fell {r['fell_at_s']:.1f} s, {r['edge_pct']:.0f} %"
    elif abs(r["off_deg"]) >= NEAR_DEG:
        word = f"off {abs(r['off_deg']):.2g} deg, {r['edge_pct']:.0f} %"
    else:
        word = f"{r['ptp_deg']:.2g} deg p-p, {r['edge_pct']:.0f} %"
    return word + ("" if r["settled"] is r["predicted"] else " *")


def held_line(rows: list[dict[str, Any]]) -> str:
    """A held-phase table's line: one phase's (kp, kd) runs in fraction order."""
    r = rows[0]
    agree = sum(x["settled"] is x["predicted"] for x in rows)
    cells = " | ".join(map(held_cell, rows))
    return f"| {r['phase']} | {r['kp']:g}, {r['kd']:g} | {cells} | {agree} of {len(rows)} |"


def held_table(out: dict[str, Any]) -> str:
    """A line per phase and (kp, kd), a column per kf (RH_FRACTIONS of the window from lo), and
    each phase's agreement."""
    rows, n = out["rows"], len(RH_FRACTIONS)
    head = " | ".join(f"{f:g}" for f in RH_FRACTIONS)
    lines = [f"| phase | kp, kd | {head} | agree |", "|---" * (n + 3) + "|"]
    lines += [held_line(rows[i : i + n]) for i in range(0, len(rows), n)]
    for phase in GRID_PAIRS:
        mine = [r for r in rows if r["phase"] == phase]
        agree = sum(r["settled"] is r["predicted"] for r in mine)
        lines.append(f"| {phase} | all |{' |' * n} {agree} of {len(mine)} |")
    return "\n".join(lines)


STUDIES.add("held_phases", Study(HeldPlan, study, held_table))
