"""The convergence study as a Markdown table: the reference's noise floor, each candidate's largest
deviations, the timings and the choice; and the study registered (`convergence` runs it)."""

from __future__ import annotations

from typing import Any

from biped_sim.studies.convergence import PUSH_S, SAVING, ConvergencePlan, rejudge, study
from biped_sim.studies.two_link import RH_FRACTIONS
from biped_sim.sweeping.registry import STUDIES, Study


def physics_label(p: dict[str, Any]) -> str:
    """A candidate's physics as a table names it: `1 ms, pyramidal, impratio 1`."""
    parts = [f"{1000 * p['timestep_s']:g} ms", p["cone"], f"impratio {p['impratio']:g}"]
    parts += [f"{k} {v:g}" for k, v in p.items() if k in ("iterations", "tolerance")]
    return ", ".join(parts)


COLUMNS = (
    ("steps", "steps", "g"),
    ("distance_pct", "distance [%]", ".2f"),
    ("clearance_mm", "clearance [mm]", ".2f"),
    ("cop_rms_mm", "CoP RMS [mm]", ".2f"),
    ("theta_deg", "eq. (15), stand tilt [deg]", ".4f"),
    ("lateral_mm", "drift [mm]", ".0f"),
    ("lag_ms", "lag [ms]", ".0f"),
    ("slip_mm", "slip [mm]", ".2f"),
    ("fall_s", "fall time [s]", ".2f"),
)
"""The table's deviation columns: key, header, format."""


def library(out: dict[str, Any]) -> str:
    """The study's cases and what judges them, as the sentences above its table."""
    plan, tol = out["plan"], out["tolerances"]

    def names(key: str) -> str:
        return ", ".join(c["name"] for c in plan[key])

    forces = "; ".join(f"({p['force_x_n']:g}, {p['force_z_n']:g}) N" for p in plan["postures"])
    grid = len(plan["rh_kp"]) * len(RH_FRACTIONS)
    return (
        f"The library, {len(out['rows'][0]['cases'])} cases: walks of {plan['walk_s']:g} s "
        f"({names('walks')}); pushes on flat ground at {PUSH_S[0]:g} s for {PUSH_S[1]:g} s, "
        f"runs of {plan['push_s']:g} s ({names('pushes')}); standing {plan['stand_s']:g} s "
        f"({names('stands')}); eq. (15)'s posture of the two-link model under (F_x, F_z) = "
        f"{forces}, {plan['posture_s']:g} s each; its Routh-Hurwitz grid, {grid} runs of "
        f"{plan['rh_s']:g} s ({len(plan['rh_kp'])} kp x {len(RH_FRACTIONS)} kf).\n\n"
        f"Within tolerance: every case ends as the reference's does, and its steps are within "
        f"{tol['steps']:g}, distance {tol['distance_pct']:g} %, clearance {tol['clearance_mm']:g} "
        f"mm, CoP RMS {tol['cop_rms_mm']:g} mm, the eq. (15) angle and the standing tilt "
        f"{tol['theta_deg']:g} deg of the reference's, or within its noise floor where that is "
        f"wider: the reference's own spread over its reruns ({'; '.join(out['perturbations'])})."
    )


def study_table(out: dict[str, Any]) -> str:
    """The study as a Markdown table: the reference's noise floor, then one row per candidate
    with its largest deviations, and the choice."""
    n = len(out["rows"][0]["cases"])

    def cells(dev: dict[str, float]) -> str:
        return " | ".join(format(dev.get(key, 0.0), fmt) for key, _, fmt in COLUMNS)

    lines = [
        library(out),
        "",
        "| physics | physics time [x ref] | outcomes as ref | "
        + " | ".join(h for _, h, _ in COLUMNS)
        + " | within |",
        "|---" * (len(COLUMNS) + 4) + "|",
        (
            f"| the reference, perturbed (its noise floor) | | "
            f"{n - len(out['varies'])}/{n} | {cells(out['floor_max'])} | |"
        ),
    ]
    for r in out["rows"]:
        same = f"{n - len(r['differ'])}/{n}" + (
            f" ({', '.join(r['differ'])})" if r["differ"] else ""
        )
        verdict = "yes"
        if not r["within"]:
            worst = [f"{c}: {k} {v:.3g}" for k, v, c in r["beyond"][:2]]
            verdict = "no" + (f" ({'; '.join(worst)})" if worst else "")
        lines.append(
            f"| {physics_label(r['physics'])} | {r['physics_cost']:.2f} | {same} "
            f"| {cells(r['deviation'])} | {verdict} |"
        )
    lines.append("")
    timings = "; ".join(
        f"{physics_label(t['physics'])}: {t['time_x_ref']:.2f}" for t in out["timed"]
    )
    lines.append(f"Within tolerance, timed again one after another [x the reference]: {timings}.")
    lines.append("")
    lines.append(
        f"Chosen (the cheapest, unless the MJCF's own saves no more than {SAVING:.0%}): "
        f"{physics_label(out['chosen'])}."
    )
    return "\n".join(lines)


STUDIES.add("convergence", Study(ConvergencePlan, study, study_table, rejudge))
