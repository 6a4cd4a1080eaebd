"""The two-link claims' tables (docs: the claims), each a study spec's (`STUDIES`):
eq. (15)'s posture under forces (`sweeps/posture.toml`), the Routh-Hurwitz grid of eqs.
(19)-(22) and the three gravity forms at the paper's gains (`sweeps/routh_hurwitz.toml`), and
online gain tuning under loads that fixed gains fall under (`sweeps/tuning.toml`)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field

from biped_sim.control.settings import GravityTerm
from biped_sim.control.stability import cop_gain_scale, kf_window
from biped_sim.settings_files import _Settings
from biped_sim.sim.model import PendulumParams, load_scene
from biped_sim.sim.run import RunResult
from biped_sim.studies.two_link import (
    RH_LEAN_DEG,
    posture_job,
    posture_row,
    rh_job,
    rh_point,
    rh_row,
)
from biped_sim.sweeping.pool import Job, run_many
from biped_sim.sweeping.registry import STUDIES, Study

PAPER = (10.0, 1.0, 0.14)
"""The paper's gains (kp, kd, kf), controllers/pendulum.toml's."""
FORMS: dict[str, GravityTerm] = {"eq. (2)": "model", "eq. (1)": "none", "M g P_CoP": "cop"}
"""The gravity term's forms, by the name the tables give them."""
POSTURE_DEG = 0.001  # [deg] the posture table's tolerance on eq. (15)'s angle


Pair = Annotated[list[float], Field(min_length=2, max_length=2)]
"""Two numbers: a force's (F_x, F_z) or a pair of gains (kp, kd)."""


def params() -> PendulumParams:
    """The two-link model's parameters."""
    return PendulumParams.from_model(load_scene("pendulum"))


class PosturePlan(_Settings):
    """Eq. (15)'s forces: the `[study]` table of sweeps/posture.toml."""

    seconds: float = Field(gt=1.0)  # [s] each run, the force from 1 s
    forces: list[Pair] = Field(min_length=1)  # (F_x, F_z) [N]


def posture_study(plan: PosturePlan, workers: int | None = None) -> dict[str, Any]:
    """Each force's run beside eq. (15)'s angle."""
    p = params()
    results = run_many([posture_job(fx, fz, plan.seconds) for fx, fz in plan.forces], workers)
    rows = [posture_row(p, fx, fz, r) for (fx, fz), r in zip(plan.forces, results, strict=True)]
    return {"plan": plan.model_dump(mode="json"), "rows": rows}


def posture_line(r: dict[str, Any]) -> str:
    """A posture table's line."""
    within = abs(r["theta_deg"] - r["predicted_deg"]) < POSTURE_DEG and r["outcome"] == "ok"
    return (
        f"| {r['fx_n']:+.1f}, {r['fz_n']:+.1f} | {r['predicted_deg']:+.3f} | {r['theta_deg']:+.3f} "
        f"| {'yes' if within else 'no'} | {r['ankle_torque_nm']:+.1e} | {r['cop_mm']:+.3f} |"
    )


def posture_table(out: dict[str, Any]) -> str:
    """The posture study's Markdown table."""
    head = (
        f"| F_x, F_z [N] | eq. (15) [deg] | simulated theta [deg] | within {POSTURE_DEG:g} deg "
        f"| ankle torque [N m] | CoP [mm] |\n|---|---|---|---|---|---|"
    )
    return "\n".join([head, *map(posture_line, out["rows"])])


class RouthHurwitzPlan(_Settings):
    """The gain grid and the forms' step: the `[study]` table of sweeps/routh_hurwitz.toml."""

    seconds: float = Field(gt=2.0)  # [s] each grid run, from a RH_LEAN_DEG lean
    pairs: list[Pair] = Field(min_length=1)  # (kp, kd)
    fractions: list[float] = Field(min_length=1)  # kf as fractions of the window's width
    step_s: float = Field(gt=1.0)  # [s] each form's run of the scenario's 3 N step


def rh_study(plan: RouthHurwitzPlan, workers: int | None = None) -> dict[str, Any]:
    """The grid's triples, predicted and simulated, and each form at the paper's gains."""
    p = params()
    points = [rh_point(p, kp, kd, f) for kp, kd in plan.pairs for f in plan.fractions]
    forms: list[Job] = [
        ("pendulum", {"seconds": plan.step_s, "gravity": g}, None) for g in FORMS.values()
    ]
    results = run_many([rh_job(pt, plan.seconds) for pt in points] + forms, workers)
    rows = [rh_row(pt, r) for pt, r in zip(points, results, strict=False)]
    steps = [form_row(p, name, r) for name, r in zip(FORMS, results[len(points) :], strict=True)]
    return {"plan": plan.model_dump(mode="json"), "rows": rows, "forms": steps}


def form_row(p: PendulumParams, name: str, result: RunResult) -> dict[str, Any]:
    """A gravity form at the paper's gains: its window without a force, its gains' factor (the
    slope form's `W / (W - M g)`), its run's settling."""
    kp, kd, _ = PAPER
    gravity = FORMS[name]
    return {
        "form": name,
        "window": kf_window(p, kp, kd, 0.0, 0.0, gravity),
        "factor": cop_gain_scale(p, 0.0) if gravity == "cop" else 1.0,
        "outcome": result.outcome,
        "settling_s": result.summary.get("settling_s"),
    }


def verdict(r: dict[str, Any]) -> str:
    """A run's cell: settled, fell or unsettled, and `*` where it is not what eqs. (19)-(22) say."""
    word = "settled" if r["settled"] else "fell" if r["outcome"] == "fell" else "unsettled"
    return word + ("" if r["settled"] is r["predicted"] else " *")


def rh_line(rows: list[dict[str, Any]]) -> str:
    """A grid table's line: one (kp, kd)'s runs in fraction order."""
    p = params()
    kp, kd = rows[0]["kp"], rows[0]["kd"]
    hi = kf_window(p, kp, kd, 0.0, 0.0)[1]
    agree = sum(r["settled"] is r["predicted"] for r in rows)
    cells = " | ".join(map(verdict, rows))
    return f"| {kp:g}, {kd:g} | 0 to {hi:.3g} | {cells} | {agree} of {len(rows)} |"


def rh_table(out: dict[str, Any]) -> str:
    """The grid (a line per kp, kd; a column per kf) and the forms' table."""
    plan, rows = out["plan"], out["rows"]
    n = len(plan["fractions"])
    fractions = " | ".join(f"{f:g}" for f in plan["fractions"])
    agree = sum(r["settled"] is r["predicted"] for r in rows)
    lines = [
        (
            f"| kp, kd | window [m/s] | {fractions} | agree ({plan['seconds']:g} s from a "
            f"{RH_LEAN_DEG:g} deg lean) |"
        ),
        "|---" * (n + 3) + "|",
        *(rh_line(rows[i : i + n]) for i in range(0, len(rows), n)),
        f"| all |{' |' * (n + 1)} {agree} of {len(rows)} |",
        "",
        (
            f"| form (kp {PAPER[0]:g}, kd {PAPER[1]:g}, kf {PAPER[2]:g}) | window [m/s] "
            f"| gains' factor | 3 N step, {plan['step_s']:g} s: settling [s] |"
        ),
        "|---|---|---|---|",
        *map(form_line, out["forms"]),
    ]
    return "\n".join(lines)


def form_line(r: dict[str, Any]) -> str:
    """A forms table's line."""
    lo, hi = r["window"]
    settled = "did not settle" if r["outcome"] != "ok" else f"{r['settling_s']:.1f}"
    return f"| {r['form']} | {lo:g} to {hi:.3g} | {r['factor']:.2g} | {settled} |"


class Load(_Settings):
    """A tuning case: a gravity form under a constant force (F_x, 0, F_z) [N] from 1 s."""

    form: Literal["eq. (2)", "eq. (1)"]
    fx: float
    fz: float


class TuningPlan(_Settings):
    """The loads: the `[study]` table of sweeps/tuning.toml."""

    seconds: float = Field(gt=1.0)  # [s] each run, the force from 1 s
    cases: list[Load] = Field(min_length=1)


def tuning_study(plan: TuningPlan, workers: int | None = None) -> dict[str, Any]:
    """Each case with the file's gains fixed and tuned (`tuning.enabled`)."""
    jobs: list[Job] = [
        ("pendulum", load_keys(c, plan.seconds) | {"tuning.enabled": tuned}, None)
        for c in plan.cases
        for tuned in (False, True)
    ]
    results = run_many(jobs, workers)
    rows = [
        tuning_row(params(), case, results[2 * i], results[2 * i + 1])
        for i, case in enumerate(plan.cases)
    ]
    return {"plan": plan.model_dump(mode="json"), "rows": rows}


def load_keys(case: Load, seconds: float) -> dict[str, Any]:
    """The `pendulum` scenario's keys for a case."""
    return {"seconds": seconds, "force_n": [case.fx, 0.0, case.fz], "gravity": FORMS[case.form]}


def tuning_row(p: PendulumParams, case: Load, fixed: RunResult, tuned: RunResult) -> dict[str, Any]:
    """A case's window at the file's gains and its two runs."""
    form, fx, fz = case.form, case.fx, case.fz
    kp, kd, _ = PAPER
    return {
        "form": form,
        "fx_n": fx,
        "fz_n": fz,
        "window": kf_window(p, kp, kd, fx, fz, FORMS[form]),
        "fixed": [fixed.outcome, fixed.fell_at_s],
        "tuned": [tuned.outcome, tuned.fell_at_s],
    }


def outcome(run: list[Any]) -> str:
    """A run's cell: ok, unsettled, or when it fell."""
    kind, fell_at = run
    return f"fell {fell_at:.2f} s" if kind == "fell" else kind


def tuning_line(r: dict[str, Any]) -> str:
    """A tuning table's line."""
    lo, hi = r["window"]
    window = "none" if hi <= lo else f"{hi:.3g}"
    return (
        f"| {r['form']}: {r['fx_n']:+g}, {r['fz_n']:+g} | {window} | {outcome(r['fixed'])} "
        f"| {outcome(r['tuned'])} |"
    )


def tuning_table(out: dict[str, Any]) -> str:
    """The tuning study's Markdown table."""
    kp, kd, kf = PAPER
    head = (
        f"| form: F_x, F_z [N] | window's top at kp {kp:g}, kd {kd:g} [m/s] | kf {kf:g} fixed "
        f"({out['plan']['seconds']:g} s) | tuned |\n|---|---|---|---|"
    )
    return "\n".join([head, *map(tuning_line, out["rows"])])


STUDIES.add("posture", Study(PosturePlan, posture_study, posture_table))
STUDIES.add("routh_hurwitz", Study(RouthHurwitzPlan, rh_study, rh_table))
STUDIES.add("tuning", Study(TuningPlan, tuning_study, tuning_table))
