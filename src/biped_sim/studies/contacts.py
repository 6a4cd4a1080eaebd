"""The contacts' chatter (docs: the contacts' chatter): walks on the paper's three grounds under
each contact model of a spec's variants (`sweeps/contacts.toml`), the true CoP's chatter in
double support (`metrics.chatter`) beside the walk's outcome, its CoP error and its soles' slip,
as a table."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from biped_sim.robots.biped.metrics import chatter
from biped_sim.sim.run import RunResult
from biped_sim.studies.walks import num
from biped_sim.sweeping.registry import ANALYSES, Analysis, Tabulated

if TYPE_CHECKING:
    from biped_sim.sweeping.spec import SweepSpec

COLUMNS = ("cop_ds_rms_mm",)
"""The summary's fields the table shows beyond a results file's."""


def keep(result: RunResult) -> dict[str, float]:
    """What a run keeps for the table: its CoP's chatter in double support."""
    return chatter(result.series)


def tabulate(spec: SweepSpec, rows: list[dict[str, Any]]) -> Tabulated:
    """The table: a line per contact model (variant) and slope."""
    lines = [
        (
            f"| contacts | slope [deg] | outcome ({spec.fixed['seconds']:g} s) | steps "
            "| distance [m] | DS CoP error RMS [mm] | DS CoP jump p95 [mm/ms] "
            "| DS CoP chatter RMS [mm] | max slip [mm] |"
        ),
        "|---|---|---|---|---|---|---|---|---|",
    ]
    data = []
    for r in rows:
        row = {
            "contacts": r["variant"],
            "slope_deg": r["slope"],
            **{k: r[k] for k in ("outcome", "steps", "distance_m", "cop_ds_rms_mm", "max_slip_mm")},
            **r["kept"],
        }
        data.append(row)
        lines.append(
            f"| {row['contacts']} | {row['slope_deg']:+g} | {row['outcome']} | {row['steps']} "
            f"| {num(row['distance_m'], '.2f')} | {num(row['cop_ds_rms_mm'], '.1f')} "
            f"| {num(row['cop_jump_p95_mm'], '.1f')} | {num(row['cop_chatter_rms_mm'], '.1f')} "
            f"| {num(row['max_slip_mm'], '.2f')} |"
        )
    return Tabulated("\n".join(lines), {"rows": data})


ANALYSES.add("contacts", Analysis(tabulate, figures=COLUMNS, keep=keep))
