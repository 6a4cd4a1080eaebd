"""What carries the walk (docs: what carries the walk): each element of the gait switched off
alone (a spec's `[variants]`, the first the controller as it is) in each case of its `[cells]`,
and where switching it off changes the verdict, the run again as replicas (`edge_replicas`).

A line per element, a column per cell, each cell short (`terse`; the figure draws each run's
verdict and distance or moment of the fall, `frontier.cells`); and in how many cells the element
is needed (the file as it is meets the criterion in every run of the cell, without the element
some run does not) or in the way (the reverse).
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

from biped_sim.errors import AnalysisError
from biped_sim.studies.departures import typed
from biped_sim.studies.frontier import cells as stated
from biped_sim.studies.frontier import missed, replicated, verdict
from biped_sim.sweeping.registry import ANALYSES, Analysis, Tabulated
from biped_sim.sweeping.spec import CELL, VARIANT

if TYPE_CHECKING:
    from biped_sim.sweeping.spec import SweepSpec


def tabulate(spec: SweepSpec, rows: list[dict[str, Any]]) -> Tabulated:
    """The attribution table of the spec's runs and their replicas, in the spec's order."""
    if not spec.cells or len(spec.variants) < 2 or next(iter(spec.variants.values())):
        raise AnalysisError(
            f"{spec.path}: expected [cells] and [variants], the first variant empty (as it is)"
        )
    runs: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for r in rows:
        runs.setdefault((r[VARIANT], r[CELL]), []).append(r)
    first = next(iter(spec.variants))
    data: list[dict[str, Any]] = []
    for variant, switch in spec.variants.items():
        found = {cell: runs.get((variant, cell), []) for cell in spec.cells}
        data.append(
            {
                "element": variant,
                "switch": switch,
                "cells": {cell: stated(rs) if rs else "" for cell, rs in found.items()},
                "terse": {cell: terse(rs) if rs else "" for cell, rs in found.items()},
                "detail": {cell: detail(rs) if rs else "" for cell, rs in found.items()},
                "walks": {cell: [r["success"] is True for r in rs] for cell, rs in found.items()},
            }
        )
    base = data[0]["walks"]
    for row in data[1:]:
        row["needed"] = [c for c in spec.cells if all(base[c]) and not all(row["walks"][c])]
        row["in_the_way"] = [c for c in spec.cells if not all(base[c]) and all(row["walks"][c])]
    return Tabulated(attribution_table(spec, data, first), {"rows": data})


def terse(rows: list[dict[str, Any]]) -> str:
    """A cell in a word or two: its plain run (`rows[0]`) as the distance [m] of a walk that meets
    the criterion, the parts it missed ("drift", "speed+clearance") or "fell"; after the count of
    the runs that meet it where the cell has replicas ("7/8 3.19", "0/8 fell")."""
    plain = rows[0]
    if plain["outcome"] == "fell":
        text = "fell"
    elif plain["success"]:
        text = f"{plain['distance_m']:.2f}"
    else:
        text = "+".join(missed(plain["unmet"]))
    if len(rows) == 1:
        return text
    return f"{sum(r['success'] is True for r in rows)}/{len(rows)} {text}"


def detail(rows: list[dict[str, Any]]) -> str:
    """What `terse` leaves to the figure: the range of the distances [m] or fall moments of the
    runs with the plain run's verdict ("2.80-2.81", "0.5-3.0 s", as `frontier.replicated` states
    it), a lone walk's distance being its cell."""
    if len(rows) == 1 and rows[0]["success"]:
        return ""
    same = [r for r in rows if verdict(r) == verdict(rows[0])]
    return re.split(r" \d+/\d+ ", replicated(same), maxsplit=1)[1]


def figure(data: dict[str, Any], path: str) -> None:
    """The table as a grid (`show.plots.plot_attribution`)."""
    from biped_sim.show.plots import plot_attribution

    plot_attribution(data, path)


def attribution_table(spec: SweepSpec, data: list[dict[str, Any]], first: str) -> str:
    """The table: a line per element, its switch, a column per cell, in how many it is needed."""
    seconds = spec.fixed["seconds"]
    lines = [
        f"| switched off ({seconds:g} s) | `--set` | {' | '.join(spec.cells)} | needed in |",
        "|---|---|" + "---|" * len(spec.cells) + "---|",
    ]
    for row in data:
        switch = " ".join(f"`{k}={typed(v)}`" for k, v in row["switch"].items()) or "none"
        texts = " | ".join(row["terse"].values())
        if row["element"] == first:
            where = ""
        else:
            where = str(len(row["needed"]))
            if row["in_the_way"]:
                where += f"; in the way in {len(row['in_the_way'])}"
        lines.append(f"| {row['element']} | {switch} | {texts} | {where} |")
    return "\n".join(lines)


ANALYSES.add("attribution", Analysis(tabulate, figure=figure))
