"""What a sweep's heat map counts: runs that ended "ok" or met the success criterion, over two
of its swept parameters, the others pooled, in panels by a third."""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from biped_sim.settings_files import is_number


def axis(name: str, values: list[Any]) -> tuple[str, Callable[[Any], Any], bool]:
    """How a swept parameter is plotted: (label, value -> coordinate, numeric). Numbers as they
    are; vectors of which one component varies (a push along y) as that component; anything
    else (fault lists, vectors in several directions) as its JSON text, a category."""
    if all(is_number(v) for v in values):
        return name, float, True
    vectors = [v for v in values if isinstance(v, list) and all(is_number(c) for c in v)]
    if len(vectors) == len(values) and len({len(v) for v in vectors}) == 1:
        varying = {i for v in vectors for i, c in enumerate(v) if c != 0}
        if len(varying) == 1:
            i = varying.pop()
            part = "xyz"[i] if len(vectors[0]) == 3 else str(i)
            return f"{name} {part}", lambda v: float(v[i]), True
    return name, lambda v: v if isinstance(v, str) else json.dumps(v), False


MEASURES = {
    "ok": "ended ok (did not fall)",
    "success": "met the success criterion",
}
"""What a heat map counts: runs that ended "ok" (the whole run, no fall or divergence), or runs
that met the scenario's success criterion (the results' `success` column)."""


CATEGORIES = {
    "ok": ("ended ok", "unsettled (did not fall)", "fell or diverged"),
    "success": ("met the criterion", "did not fall, missed the criterion", "fell or diverged"),
}
"""A heat map's three kinds of run under each measure, best first: those that count, those
that neither counted nor fell (`STANDING` outcomes), and the rest."""
COLOURS = ("#1a9850", "#fdae61", "#d73027")
"""The three kinds' colours, in order: green, amber, red; a frontier grid's verdicts take them
too (`verdicts.py`), so a kind of run looks the same in every figure."""
STANDING = ("ok", "unsettled")
"""The outcomes of a run that ran its whole time without falling or diverging."""


def counts(row: dict[str, Any], measure: str) -> bool:
    """Whether a results row counts under `measure` (a key of MEASURES)."""
    return row["outcome"] == "ok" if measure == "ok" else row.get("success") is True


@dataclass(frozen=True)
class SuccessGrid:
    """Runs that count under `measure` (MEASURES) over two swept parameters, the other
    parameters pooled: `hits[j, i]` of `runs[j, i]` at (x_values[i], y_values[j]), of which
    `standing[j, i]` did not fall or diverge (`STANDING`)."""

    labels: tuple[str, str]
    x_values: list[Any]
    y_values: list[Any]
    numeric: tuple[bool, bool]
    hits: np.ndarray
    runs: np.ndarray
    measure: str = "ok"
    standing: np.ndarray | None = None

    def shares(self) -> np.ndarray:
        """(3, ny, nx) each cell's runs in each of the measure's `CATEGORIES`, in order."""
        standing = self.hits if self.standing is None else self.standing
        return np.stack([self.hits, standing - self.hits, self.runs - standing])


def _values(coords: list[Any], numeric: bool) -> list[Any]:
    return sorted(set(coords)) if numeric else list(dict.fromkeys(coords))


def success_grid(
    rows: list[dict[str, Any]],
    x: str,
    y: str,
    measure: str = "ok",
    like: list[dict[str, Any]] | None = None,
) -> SuccessGrid:
    """Count the results' rows by their (x, y) values (numeric axes sorted, others in order),
    on the values found in `like` (default: `rows`), so that panels of a subset share axes."""
    every = rows if like is None else like
    (xl, fx, xn), (yl, fy, yn) = (axis(n, [r[n] for r in every]) for n in (x, y))
    xv = _values([fx(r[x]) for r in every], xn)
    yv = _values([fy(r[y]) for r in every], yn)
    hits, runs, standing = (np.zeros((len(yv), len(xv)), int) for _ in range(3))
    for row in rows:
        j, i = yv.index(fy(row[y])), xv.index(fx(row[x]))
        runs[j, i] += 1
        hits[j, i] += counts(row, measure)
        standing[j, i] += row["outcome"] in STANDING
    return SuccessGrid((xl, yl), xv, yv, (xn, yn), hits, runs, measure, standing)


def facet_grids(
    rows: list[dict[str, Any]], x: str, y: str, facet: str, measure: str = "ok"
) -> list[tuple[str, SuccessGrid]]:
    """One grid per value of the swept parameter `facet` (numbers sorted, others in the order
    first met), each titled `facet = value` and on the same axes as the others."""
    label, f, numeric = axis(facet, [r[facet] for r in rows])
    coords = [f(r[facet]) for r in rows]
    return [
        (
            f"{label} = {value:g}" if numeric else f"{label} = {value}",
            success_grid(
                [r for r, c in zip(rows, coords, strict=True) if c == value], x, y, measure, rows
            ),
        )
        for value in _values(coords, numeric)
    ]
