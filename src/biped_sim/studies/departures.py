"""Where the simulation departs from the paper, why, and what switching each departure off
measures: the spec `sweeps/departures.toml` (`analysis = "departures"`) runs every switch, a
variant named by its topic, on the three grounds, and its analysis writes the table."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from biped_sim.errors import AnalysisError
from biped_sim.studies.ablation import unmet
from biped_sim.sweeping.registry import ANALYSES, Analysis, Tabulated

if TYPE_CHECKING:
    from biped_sim.sweeping.spec import SweepSpec


@dataclass(frozen=True)
class Departure:
    """One place where the model or the controller is not the paper's."""

    topic: str
    paper: str
    here: str
    why: str
    paper_toml: str = "keeps it"  # what controllers/paper.toml does of it


DEPARTURES = (
    Departure(
        "gravity term on slopes",
        "`M g P_CoP` from the measured CoP (eq. 24's slope form)",
        '`gravity = "model"`: `-dV/dphi = -M g dz/dphi` (double support, z the CoM\'s height '
        "normal to the sole) and `M g L sin(theta)` (single) from the encoders and the model's "
        "masses, in the sole's frame",
        "the raw `M g P_CoP` feeds the ankle torque back through the CoP and falls (docs: the "
        "ablation); the model's term needs no slope, which the controller never learns. The "
        "switch runs the paper's configuration (controllers/paper.toml): eq. (2) and `M g P_CoP` "
        "in single support, low-passed at 0.5 Hz (`gravity_cop_cutoff_hz`, the paper's "
        '"integral operation as the low-pass filter" read as one on the term), the model\'s term '
        "in double support, which the paper does not say it replaced (docs: what carries the "
        "walk)",
        'the paper\'s in single support (`single_support.gravity = "cop"`, low-passed), the '
        "model's in double support",
    ),
    Departure(
        "single-support law",
        "eq. (2) (force feedback) on the support ankle, the CoP at the foot's centre",
        "eq. (24) on the support ankle roll with `P_d` 20 mm inward of the foot's centre, 20 mm "
        "more after 0.3 s (the paper's slant that promotes landing)",
        "eq. (24) is eq. (2) with the CoP as the feedback variable (the paper offers both); the "
        "inward `P_d` keeps the CoM over the support foot while the other swings. The switch "
        'runs eq. (2) (paper.toml\'s `single_support.feedback = "force"`, F_H - F_T across '
        "the support sole, its kf walk.toml's in eq. (2)'s units) with the model's gravity "
        "term: its integral drives the CoP to the foot's centre while kp still aims the CoM at "
        "the inward `P_d`",
        "the paper's: eq. (2), kp's target inward",
    ),
    Departure(
        "the slant late in single support",
        "the support ankle slants the body toward the swing side late in the phase",
        "the same, as a 20 mm step of `P_d` after 0.3 s (`single_support.slant_m`)",
        "the paper gives no size or timing",
    ),
    Departure(
        "kp, kd reference in double support",
        "eq. (24) on phi with `theta_d` (not given for double support)",
        "kp, kd act on a CoM quintic (the same 0.8 s and end point as `P_d(t)`) from the CoM's "
        "measured position and velocity at the phase's start, seen through `dCoM/dphi`",
        "a fixed `phi_d` holds the body back while `P_d` moves (the switch, "
        '`double_support.theta_d = "fixed"`: phi held at its value at the phase\'s start), '
        "and a quintic from rest would jerk it at the start",
    ),
    Departure(
        "kp, kd reference in single support",
        "eq. (24) on the support ankle with `theta_d` (not given)",
        "kp, kd act on the CoM above the support ankle, aimed at `P_d` (where, statically, the "
        "CoP sits under the CoM)",
        "the posture whose CoP is the law's target; built in",
    ),
    Departure(
        "lateral integral",
        "eq. (24)'s integral of `P_CoP - P_d` (its start not stated)",
        "reset to zero at every phase change",
        "each phase's `P_d` is in another sole's frame; built in (the sagittal one is carried "
        "over unless `sagittal.reset_integral`)",
    ),
    Departure(
        "ankle pitches",
        "not stated for walking (the sagittal hip motor gives zero output in double support)",
        '`sagittal.mode = "square"`: each support sole held square to the torso by a PD',
        "the gait controls the lateral plane only, as the paper's does; `cop` runs eq. (24) on "
        "the sagittal CoP instead (docs: the ablation, the option)",
    ),
    Departure(
        "swing ankle",
        "not stated",
        "a PD holds the swing sole parallel to the support sole, softened to 0.3 after 0.3 s",
        "without it the swing foot hangs at whatever angle its ankle's inertia leaves",
    ),
    Departure(
        "hip sway in single support",
        "PD trajectory tracking without gravity compensation",
        "a PD (`hips.sway_feedforward = false`) on the torso's roll relative to the support "
        "sole, so the support ankle roll is in it, not in joint space, with a 0.15 rad sin^2 "
        "lift bump over 0.4 s",
        "the lift bump is the trajectory that lifts the swing foot; with the swing leg's weight "
        "held by a feed-forward (`true`) the gait needed less bump",
    ),
    Departure(
        "hip swing in single support",
        "PD trajectory tracking in joint space (the trajectory not given)",
        "a quintic from the hip's angle at the phase's start to +-`hips.swing_rad` over "
        "`hips.swing_s`, PD gains `hips.swing_kp`, `hips.swing_kd` (controllers/walk.toml)",
        "the paper gives no trajectory; built in",
    ),
    Departure(
        "the swing's time by the slope",
        "a fixed trajectory",
        "off in the default (`hips.swing_slope_s_per_rad = 0`); on in controllers/walk_tuned.toml "
        "at -0.15 s/rad: the swing's duration `hips.swing_s` plus that times the torso's lean "
        "toward +x on the support soles (-(hip pitch + ankle pitch), the encoders'), low-passed at "
        "0.2 Hz, within 0.5-2 x `hips.swing_s`",
        "with the sagittal CoP law the posture finds the slope, and the steepest slopes ask "
        "opposite swings: a short one to keep the speed uphill, a long one to keep the step "
        "downhill (docs: the frontier). The switch turns it off in walk_tuned; where it matters, "
        "on walk_tuned's frontier cells, +16 degrees and a +5 degree cross-slope need it (docs: "
        "what carries the walk)",
    ),
    Departure(
        "the grip-gated swing",
        "PD trajectory tracking of the hip swing",
        "off in the default (`hips.swing_grip_n = 0`); on in controllers/walk_grip.toml and "
        "walk_tuned.toml: the swing's torque times the support sole's second-most-loaded cell "
        "over `hips.swing_grip_n` (at most 1)",
        "a sole bearing on one cell (a point contact) resists no turn, so the swing waits for a "
        "second cell to load (docs: the frontier). The switch turns it off in walk_tuned; on its "
        "frontier cells too, off, every cell keeps its verdict (docs: what carries the walk)",
    ),
    Departure(
        "the sagittal CoP target",
        "not stated (the gait controls the lateral plane)",
        "`sagittal.p_d_m`, the sagittal CoP target ahead of the soles' centre with `sagittal.mode "
        '= "cop"`: 0 in controllers/walk.toml, the search\'s in walk_tuned.toml',
        "found by `biped-sim tune` (docs: the frontier). The switch sets it to 0 in walk_tuned",
    ),
    Departure(
        "the lift bump",
        "a trajectory (its shape not given)",
        "0.15 rad of torso roll, sin^2 over 0.4 s",
        "without it the swing foot drags (below: no clearance)",
    ),
    Departure(
        "load-cell filter",
        '"the integral operation as the low-pass filter" against high-frequency noise',
        "a 25 Hz second-order Butterworth on each cell (`filter.cutoff_hz`)",
        "read here as: the paper filtered nothing but eq. (24)'s integral, so the Butterworth "
        "is a departure (the ablation reads the paper's low-pass as one of the gravity term "
        "instead, `gravity_cop_cutoff_hz`); without noise the filter changes little (below); "
        "with 1 N of noise it is what walks (docs: walking)",
    ),
    Departure(
        "switching CoP",
        "double -> single support when the monitored CoP reaches a threshold",
        "the CoP low-passed at 10 Hz (`double_support.switch_cutoff_hz`), within 20 mm of the new "
        "foot's centre",
        "right after landing the CoP chatters across the threshold; the switch sets a 200 Hz "
        "cut-off (the bound), not no filter",
    ),
    Departure(
        "dwell times",
        "none stated",
        "0.15 s in each phase before it may switch (`min_dwell_s`)",
        "landing transients would switch straight back",
    ),
    Departure(
        "touchdown",
        "single -> double support when the swing foot's force is non-zero",
        "above 0.075 W (3.0 N) after it first fell below 0.0125 W (0.5 N)",
        "a threshold above the cells' noise, with hysteresis; built in",
    ),
    Departure(
        "P_d's start",
        "the CoP at the start of double support",
        "the support sole's CoP low-passed at 10 Hz (`double_support.start_cutoff_hz`)",
        "the landing's impact throws the CoP across at touchdown; the switch sets a 200 Hz "
        "cut-off (the bound), not no filter",
    ),
    Departure(
        "FALLEN",
        "none",
        "total load below 0.25 W for 0.2 s: the controller's motors go to zero",
        "a safe stop; never reached while walking, and the judge takes falls from the simulated "
        "torso, never from this phase; built in",
    ),
    Departure(
        "soles and cells",
        '160 mm long, "square-shaped" soles, a load cell at each corner',
        "160 x 130 mm, the cells (and the contacts, 4 mm spheres) at (+-70, +-55) mm: 10 mm in "
        "from the corners",
        "the width is not given (models/biped/README.md); built in",
    ),
    Departure(
        "contacts",
        "a sole on the floor",
        "four 4 mm spheres a sole at the cells, MuJoCo's condim 3: no torsional friction",
        "a sole bearing on one cell pivots freely about it (docs: frontier, why the cross-slopes "
        "drift); the switch gives every floor contact 5 mm of torsional friction (condim 4)",
    ),
    Departure(
        "floor friction",
        "not given",
        "friction 1 on the floor and on the soles' contacts (robots/biped/scene.xml, biped.xml)",
        "assumed (docs: the frontier's friction target walks on less); the switch halves it",
    ),
    Departure(
        "contacts' impedance",
        "a rigid floor, load cells",
        "MuJoCo's solref 0.004 1 and solimp 0.95 0.99 0.001 on every floor contact: near-rigid "
        "cells",
        "assumed; the true CoP chatters in double support on near-rigid cells (docs: the "
        "contacts' chatter); the switch makes the cells softer",
    ),
    Departure(
        "timestep",
        "a real-time PC loop (its rate not given)",
        "0.5 ms physics steps (implicitfast, elliptic cones, impratio 100; biped.xml) under a "
        "1 kHz control loop",
        "assumed; the switch halves the step (docs: convergence)",
    ),
    Departure(
        "ankle height",
        "the two-link model's ankle at the ground (Fig. 2)",
        "the biped's ankle axes 40 mm above the sole bottom (models/biped/README.md)",
        "the robot's, assumed; so in single support `W P_y` is about `1.05 (-tau)`, not `-tau`; "
        "built in",
    ),
    Departure(
        "joints",
        "not given",
        "the MJCF's armature, damping and ranges on every joint (models/biped/biped.xml, its "
        "`hip` and `ankle` classes)",
        "a motor's reflected inertia and friction, assumed; built in (`[hardware]` adds a geared "
        "drive)",
    ),
    Departure(
        "actuators and sensing",
        "DC servo motors on current drivers, encoders, load cells on a PC loop (rate not given)",
        "ideal torque sources within +-8 N m (hips) and +-4 N m (ankles), 1 kHz control, exact "
        "encoders, no latency",
        "the paper gives no motor data; `[hardware]` puts an assumed geared DC motor on each "
        "joint, a command latency and coarser sensors (docs: how real it is)",
    ),
)


def tabulate(spec: SweepSpec, rows: list[dict[str, Any]]) -> Tabulated:
    """The departures table from the spec's runs: each DEPARTURES row with, where the spec has a
    variant of its topic (the switch), that variant's runs on the spec's grounds."""
    topics = {d.topic for d in DEPARTURES}
    unknown = sorted(set(spec.variants) - topics)
    if unknown:
        raise AnalysisError(f"{spec.path}: variants.{unknown[0]}: expected a departure's topic")
    out = []
    for d in DEPARTURES:
        runs = [r for r in rows if r["variant"] == d.topic]
        slopes = [spec.settings(r["overrides"])[0].slope_deg for r in runs]
        out.append(
            {
                "topic": d.topic,
                "switch": spec.variants.get(d.topic, {}),
                "runs": [
                    {"slope_deg": s} | outcome_row(r) for s, r in zip(slopes, runs, strict=True)
                ],
            }
        )
    return Tabulated(departures_table(out, spec.fixed["seconds"]), {"rows": out})


def outcome_row(row: dict[str, Any]) -> dict[str, Any]:
    """What the table shows of a results file's row."""
    keys = ("outcome", "fell_at_s", "success", "steps", "distance_m")
    return {k: row[k] for k in keys} | {
        "unmet": unmet(row["unmet"]),
        "clearance_mm": row["min_swing_clearance_mm"],
    }


def measured(run: dict[str, Any]) -> str:
    """One ground's run in a few words: walks (distance, clearance), fell (when), or no fall
    with the part of the criterion it first missed (no steps, speed, lateral, swing clearance,
    saturation)."""
    if run["outcome"] == "fell":
        return f"fell at {run['fell_at_s']:.1f} s"
    if run["outcome"] != "ok":
        return run["outcome"]
    clearance = run["clearance_mm"]
    what = f"{run['distance_m']:.2f} m" + ("" if clearance is None else f", {clearance:.1f} mm")
    if run["success"]:
        return f"walks {what}"
    missed = run["unmet"][0]
    return f"no fall ({missed if missed == 'no steps' else missed.split()[0]}) {what}"


def departures_table(rows: list[dict[str, Any]], seconds: float) -> str:
    """The departures as a Markdown table, the measured effect of each switch on -5, 0, +5 deg."""
    lines = [
        (
            "| | the paper | here (the default) | why | switch (`--set`) | "
            f"measured, {seconds:g} s: -5 / 0 / +5 deg | paper.toml |"
        ),
        "|---|---|---|---|---|---|---|",
    ]
    for d, row in zip(DEPARTURES, rows, strict=True):
        switch = " ".join(f"`{k}={typed(v)}`" for k, v in row["switch"].items()) or "built in"
        effect = " / ".join(measured(r) for r in row["runs"])
        lines.append(
            f"| {d.topic} | {d.paper} | {d.here} | {d.why} | {switch} | {effect} | {d.paper_toml} |"
        )
    return "\n".join(lines)


def typed(value: Any) -> str:
    """A `--set` value as typed at the command line."""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, list):
        return f"[{','.join(map(typed, value))}]"
    return value if isinstance(value, str) else f"{value:g}"


ANALYSES.add("departures", Analysis(tabulate))
