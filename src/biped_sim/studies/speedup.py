"""Claim 3 at each form's own gains (docs: the claims): eq. (2) against eq. (1) on the two-link
model's force step, over a spec's grid of gains (`sweeps/gravity_speedup.toml`): each form's
fastest settling among the runs that settle, beside the paper's gains, with the Routh-Hurwitz
window of kf at those kp, kd (`control.stability.kf_window`)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from biped_sim.control.stability import kf_window
from biped_sim.errors import AnalysisError
from biped_sim.sim.model import PendulumParams, load_scene
from biped_sim.sweeping.registry import ANALYSES, Analysis, Tabulated
from biped_sim.sweeping.spec import VARIANT

if TYPE_CHECKING:
    from biped_sim.sweeping.spec import SweepSpec

PAPER = (10.0, 1.0, 0.14)
"""The paper's gains (kp, kd, kf) of controllers/pendulum.toml, the claim's first comparison."""
GAINS = ("balance.kp", "balance.kd", "balance.kf")


def tabulate(spec: SweepSpec, rows: list[dict[str, Any]]) -> Tabulated:
    """A line per form (variant) and case: its fastest settled run and the paper's gains' run."""
    scenario, _ = spec.settings(spec.fixed)
    params = PendulumParams.from_model(load_scene("pendulum", payload_kg=scenario.payload_kg))
    fx, _, fz = scenario.force_n
    data = []
    for variant, sets in spec.variants.items():
        runs = [r for r in rows if r[VARIANT] == variant]
        settled = [r for r in runs if r["success"] is True and r["settling_s"] is not None]
        paper = [r for r in runs if tuple(r[k] for k in GAINS) == PAPER]
        if not settled or not paper:
            raise AnalysisError(f"{spec.path}: {variant}: no settled run, or no run at {PAPER}")
        fastest = min(settled, key=lambda r: (r["settling_s"], *(r[k] for k in GAINS)))
        for case, r in (("fastest", fastest), ("the paper's gains", paper[0])):
            kp, kd, kf = (r[k] for k in GAINS)
            window = kf_window(params, kp, kd, fx, fz, sets["gravity"])
            data.append(
                {"form": variant, "case": case, "kp": kp, "kd": kd, "kf": kf}
                | {"settling_s": r["settling_s"] if r["success"] else None, "window": window}
            )
    return Tabulated(speedup_table(data, len(rows), spec.fixed["seconds"]), {"rows": data})


def speedup_table(data: list[dict[str, Any]], runs: int, seconds: float) -> str:
    """The Markdown table of `tabulate`'s lines."""
    head = (
        f"| form | gains ({runs} runs of {seconds:g} s) | kp [N m/rad] | kd [N m s/rad] "
        "| kf [m/s] | its window [m/s] | settling [s] |"
    )
    lines = [head, "|---|---|---|---|---|---|---|"]
    for d in data:
        lo, hi = d["window"]
        settled = "did not settle" if d["settling_s"] is None else f"{d['settling_s']:.1f}"
        lines.append(
            f"| {d['form']} | {d['case']} | {d['kp']:g} | {d['kd']:g} | {d['kf']:g} "
            f"| {lo:.3g} to {hi:.3g} | {settled} |"
        )
    return "\n".join(lines)


ANALYSES.add("speedup", Analysis(tabulate))
