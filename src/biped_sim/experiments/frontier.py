"""The frontier's tables (issue 12; README: Robustness, Frontier): each run of the `frontier_*`
specs as one cell, "walks 3.15" (the scenario's criterion met; the distance in m), "no fall
(speed) 1.68" (ran 60 s, missed the named parts of the criterion) or "fell 8.8 s", and a spec's
results file as a Markdown table over two of its swept keys.

    python -m biped_sim.experiments.frontier out/frontier_slopes.csv controller,variant slope [variant=ideal]
    python -m biped_sim.experiments.frontier --readme README.md out     # the README's tables

(the lines over the comma-separated keys, a column per value of the last; optionally only the
rows whose KEY has VALUE, as its label reads).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from biped_sim.experiments.results import read_rows
from biped_sim.experiments.sweep_spec import VARIANT

UNMET = (
    ("speed", "speed"),
    ("lateral", "drift"),
    ("swing", "clearance"),
    ("saturation", "saturation"),
    ("no steps", "no steps"),
)
"""The criterion's parts as a cell names them, by the start of `run.unmet`'s text."""


def missed(unmet: str | list[str] | None) -> list[str]:
    """The parts of the criterion a run missed, short: speed, drift, clearance, saturation."""
    parts = unmet if isinstance(unmet, list) else (unmet or "").split("; ")
    return [name for part in parts for start, name in UNMET if part.startswith(start)]


def verdict(figures: dict[str, Any]) -> str:
    """The verdict, "walks", "no fall (speed, drift)" or "fell", of a run's figures (a row or a summary)."""
    if figures["outcome"] == "fell":
        return "fell"
    if figures["success"]:
        return "walks"
    return f"no fall ({', '.join(missed(figures['unmet']))})"


def cell(figures: dict[str, Any]) -> str:
    """A run as a table cell: its verdict with the distance [m], or the moment of the fall."""
    if figures["outcome"] == "fell":
        return f"fell {figures['fell_at_s']:.1f} s"
    return f"{verdict(figures)} {figures['distance_m']:.2f}"


def label(value: Any) -> str:
    """A swept value as a table heading: numbers without a trailing .0, vectors as a push."""
    if isinstance(value, list):
        axis = next((i for i, v in enumerate(value) if v), 0)
        name = ("forward", "backward", "left", "right", "up", "down")[2 * axis + (value[axis] < 0)]
        return f"{abs(value[axis]):g} N s {name}"
    if isinstance(value, float):
        return f"{value:+g}" if value < 0 else f"{value:g}"
    return str(value)


def table(
    rows: list[dict[str, Any]],
    across: list[str],
    down: str,
    show: Callable[[dict[str, Any]], str] = cell,
) -> str:
    """A Markdown table: one line per combination of the `across` keys (sorted, the ideal robot
    first), a column per value of `down` (sorted), each cell `show(row)`."""
    ordered = sorted(rows, key=lambda r: tuple(_rank(k, r[k]) for k in across))
    lines = list(dict.fromkeys(tuple(label(r[k]) for k in across) for r in ordered))
    values = sorted({_key(r[down]) for r in rows})
    heads = [label(_value(v)) for v in values]
    out = [
        f"| {' | '.join(across)} \\ {down} | {' | '.join(heads)} |",
        "|" + "---|" * (len(across) + len(heads)),
    ]
    for line in lines:
        found = {_key(r[down]): show(r) for r in rows if tuple(label(r[k]) for k in across) == line}
        cells = [found.get(v, "") for v in values]
        out.append(f"| {' | '.join(line)} | {' | '.join(cells)} |")
    return "\n".join(out)


def _rank(key: str, value: Any) -> Any:
    if key == VARIANT:
        return (value != "ideal", value)
    return (False, _key(value))


def _key(value: Any) -> Any:
    return tuple(value) if isinstance(value, list) else value


def _value(key: Any) -> Any:
    return list(key) if isinstance(key, tuple) else key


TABLES: dict[str, tuple[str, list[str], str, str]] = {
    # marker: (the spec, the lines' keys, the columns' key, the variant)
    "frontier-slopes": ("frontier_slopes", ["controller"], "slope", "ideal"),
    "frontier-cross": ("frontier_cross", ["controller", "slope"], "cross_slope", "ideal"),
    "frontier-payload": ("frontier_payload", ["controller", "slope"], "payload", "ideal"),
    "frontier-push": ("frontier_push", ["controller", "push"], "push.start_s", "ideal"),
    "frontier-friction": ("frontier_friction", ["controller"], "friction", "ideal"),
    "frontier-noise": ("frontier_noise", ["controller", "noise"], "seed", "ideal"),
}
TABLES |= {
    f"{marker}-geared": (spec, across, down, "geared, 2 ms")
    for marker, (spec, across, down, _) in TABLES.items()
}
"""The README's frontier tables: the ideal robot's, and with `-geared` the geared drives' (2 ms)."""


def write_readme(readme: Path, results: Path) -> None:
    """Each frontier table in `readme` (between its markers) made anew from the results files
    in the folder `results` (`biped-sim sweep frontier_... --out results`)."""
    text = readme.read_text()
    for marker, (spec, across, down, variant) in TABLES.items():
        rows = [r for r in read_rows(results / f"{spec}.csv") if r[VARIANT] == variant]
        start, end = f"<!-- {marker}:start -->\n", f"<!-- {marker}:end -->"
        if start not in text:
            continue
        head, rest = text.split(start, 1)
        text = f"{head}{start}{table(rows, across, down)}\n{end}{rest.split(end, 1)[1]}"
    readme.write_text(text)


def main(argv: list[str]) -> None:
    if argv[0] == "--readme":
        write_readme(Path(argv[1]), Path(argv[2]))
        return
    path, across, down = Path(argv[0]), argv[1].split(","), argv[2]
    rows = read_rows(path)
    for where in argv[3:]:
        key, value = where.split("=", 1)
        rows = [r for r in rows if label(r[key]) == value]
    print(table(rows, across, down))


if __name__ == "__main__":
    main(sys.argv[1:])
