"""The frontier's and the default's reach's tables (docs: robustness, frontier): each run of
the `frontier_*` and `robust_*` specs as one cell, "walks 3.15" (the scenario's criterion met;
the distance in m), "no fall (speed) 1.68" (ran 60 s, missed the named parts of the criterion)
or "fell 8.8 s", or where an edge has replicas their counts and ranges; a spec's results file
as a Markdown table over two of its swept keys, and as a figure of its cells by verdict.

    biped-sim frontier --out out --page --figures docs     # the docs' tables and figures, from out/
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from biped_sim.errors import ConfigError
from biped_sim.paths import SWEEP_DIR
from biped_sim.sweeping.edge_replicas import in_order, own
from biped_sim.sweeping.registry import ANALYSES, Analysis, Tabulated
from biped_sim.sweeping.results_file import read_rows
from biped_sim.sweeping.spec import VARIANT
from biped_sim.sweeping.spec_file import load_spec
from biped_sim.sweeping.study_spec import is_study

if TYPE_CHECKING:
    from biped_sim.sweeping.spec import SweepSpec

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


def replicated(rows: list[dict[str, Any]]) -> str:
    """Replicas of one cell (`replica` swept): each verdict with its count of the replicas and
    the range of its distances [m] or fall moments, the commonest first (ties by name, so that
    the rows' order does not matter), as "walks 8/8
    3.31-3.37" or "fell 5/8 40.2-55.1 s; walks 3/8 2.10-2.21"."""
    groups: dict[str, list[float]] = {}
    for r in rows:
        fell = r["outcome"] == "fell"
        groups.setdefault(verdict(r), []).append(r["fell_at_s"] if fell else r["distance_m"])
    parts = []
    for name, values in sorted(groups.items(), key=lambda g: (-len(g[1]), g[0])):
        fmt, unit = ("{:.1f}", " s") if name == "fell" else ("{:.2f}", "")
        ends = dict.fromkeys(fmt.format(v) for v in (min(values), max(values)))
        parts.append(f"{name} {len(values)}/{len(rows)} {'-'.join(ends)}{unit}")
    return "; ".join(parts)


def cells(rows: list[dict[str, Any]]) -> str:
    """One cell's runs: a single run's `cell`, or its replicas `replicated`."""
    return cell(rows[0]) if len(rows) == 1 else replicated(rows)


def label(value: Any) -> str:
    """A swept value as a table heading: numbers without a trailing .0, vectors as a push."""
    if isinstance(value, list):
        axis = next((i for i, v in enumerate(value) if v), 0)
        name = ("forward", "backward", "left", "right", "up", "down")[2 * axis + (value[axis] < 0)]
        return f"{abs(value[axis]):g} N s {name}"
    if isinstance(value, float):
        return f"{value:+g}" if value < 0 else f"{value:g}"
    return str(value)


def grouped(
    rows: list[dict[str, Any]], across: list[str], down: str
) -> tuple[
    list[tuple[str, ...]], list[Any], dict[tuple[tuple[str, ...], Any], list[dict[str, Any]]]
]:
    """The runs laid out as a frontier table: its lines (the `across` keys' labels, sorted, the
    ideal robot first), its columns (the values of `down`, sorted) and each cell's runs (one, or
    its replicas) by (line, column)."""
    ordered = sorted(rows, key=lambda r: tuple(_rank(k, r[k]) for k in across))
    lines = list(dict.fromkeys(tuple(label(r[k]) for k in across) for r in ordered))
    values = sorted({_key(r[down]) for r in rows})
    found: dict[tuple[tuple[str, ...], Any], list[dict[str, Any]]] = {}
    for r in rows:
        found.setdefault((tuple(label(r[k]) for k in across), _key(r[down])), []).append(r)
    return lines, values, found


def table(
    rows: list[dict[str, Any]],
    across: list[str],
    down: str,
    show: Callable[[list[dict[str, Any]]], str] = cells,
) -> str:
    """A Markdown table of the runs `grouped`: one line per combination of the `across` keys, a
    column per value of `down`, each cell `show(rows)` of its runs."""
    lines, values, found = grouped(rows, across, down)
    heads = [label(_value(v)) for v in values]
    out = [
        f"| {' | '.join(across)} \\ {down} | {' | '.join(heads)} |",
        "|" + "---|" * (len(across) + len(heads)),
    ]
    for line in lines:
        texts = [show(found[line, v]) if (line, v) in found else "" for v in values]
        out.append(f"| {' | '.join(line)} | {' | '.join(texts)} |")
    return "\n".join(out)


def _rank(key: str, value: Any) -> Any:
    if key == VARIANT:
        return (value != "ideal", value)
    return (False, _key(value))


def _key(value: Any) -> Any:
    return tuple(value) if isinstance(value, list) else value


def _value(key: Any) -> Any:
    return list(key) if isinstance(key, tuple) else key


def layouts() -> dict[str, tuple[SweepSpec, str]]:
    """Every shipped spec laid out by the frontier analysis: each table's marker, with its spec
    and its variant (the ideal robot's where the spec has no variants)."""
    out: dict[str, tuple[SweepSpec, str]] = {}
    for path in sorted(p for p in SWEEP_DIR.glob("*.toml") if not is_study(p)):
        spec = load_spec(path)
        if spec.table is not None:
            out |= {marker: (spec, variant) for variant, marker in spec.table.markers.items()}
    return out


def tabulate(spec: SweepSpec, rows: list[dict[str, Any]]) -> Tabulated:
    """A spec's runs as a frontier `table` per variant, laid out by its `[table]` (lines by
    `across`, columns by `down`), each cell its run or its replicas."""
    layout = spec.table
    assert layout is not None, f"{spec.path}: no [table]"
    parts = {
        marker: table(_variant(rows, variant), layout.across, layout.down)
        for variant, marker in layout.markers.items()
    }
    text = "\n\n".join(f"{marker}:\n\n{t}" for marker, t in parts.items())
    return Tabulated(text, {"tables": parts}, parts)


def _variant(rows: list[dict[str, Any]], variant: str) -> list[dict[str, Any]]:
    """The rows of one variant (a spec without variants is the ideal robot's)."""
    return [r for r in rows if r.get(VARIANT, "ideal") == variant]


TARGETS: dict[str, tuple[str, Callable[[dict[str, Any]], bool]]] = {
    "slopes -12 to +16 deg": ("frontier_slopes", lambda r: -12.0 <= r["slope"] <= 16.0),
    "cross-slopes +-6 on 0 and +-5 deg": ("frontier_cross", lambda r: abs(r["cross_slope"]) <= 6),
    "0.82 kg on 0 and +-5 deg": ("frontier_payload", lambda r: r["payload"] == 0.82),
    "1.5 N s, 4 directions x 4 instants": ("frontier_push", lambda r: True),
    "friction 0.3": ("frontier_friction", lambda r: r["friction"] == 0.3),
    "noise 3 N, 4 seeds": ("frontier_noise", lambda r: r["noise"] == 3.0),
}
"""The frontier's six targets (60 s, the scenario's criterion): each one's spec and its cells."""
SUMMARIES = {"frontier-summary": "ideal", "frontier-summary-geared": "geared, 2 ms"}
"""The tables of the targets held, by variant."""


def held(rows: list[dict[str, Any]], keys: list[str]) -> str:
    """A target's runs (as drawn: a cell's run or its replicas) as a summary cell: "**yes**"
    when every run of every cell met the criterion, else "no", with the cells held of the
    target's cells (by their `keys`' values), "**yes** 13/13" or "no 7/13"."""
    by_cell: dict[tuple[str, ...], list[dict[str, Any]]] = {}
    for r in rows:
        by_cell.setdefault(tuple(label(r[k]) for k in keys), []).append(r)
    kept = sum(all(r["success"] is True for r in c) for c in by_cell.values())
    return f"{'**yes**' if kept == len(by_cell) else 'no'} {kept}/{len(by_cell)}"


def summary(results: Path, variant: str, specs: dict[str, SweepSpec]) -> str:
    """The targets x controller files: which targets each holds (`held`) on `variant`."""
    by_target = {}
    for target, (name, inside) in TARGETS.items():
        spec = specs[name]
        assert spec.table is not None, f"{spec.path}: no [table]"
        keys = [k for k in (*spec.table.across, spec.table.down) if k != "controller"]
        rows = [r for r in _variant(_rows(results, spec), variant) if inside(r)]
        by_target[target] = (rows, keys)
    controllers = sorted({r["controller"] for rows, _ in by_target.values() for r in rows})
    out = [
        f"| target | {' | '.join(f'`{c}`' for c in controllers)} |",
        "|---" * (len(controllers) + 1) + "|",
    ]
    for target, (rows, keys) in by_target.items():
        texts = [held([r for r in rows if r["controller"] == c], keys) for c in controllers]
        out.append(f"| {target} | {' | '.join(texts)} |")
    return "\n".join(out)


def _rows(results: Path, spec: SweepSpec) -> list[dict[str, Any]]:
    """A spec's own rows in the folder `results`, in its order; a missing file or one of
    another spec is a one-line `ConfigError`."""
    name = spec.path.stem
    path = results / f"{name}.csv"
    if not path.is_file():
        raise ConfigError(
            "--out", str(results), f"expected {path.name} (biped-sim sweep {name} --out {results})"
        )
    rows = read_rows(path)
    assert spec.table is not None, f"{spec.path}: no [table]"
    need = {*spec.table.across, spec.table.down, "outcome", "success", "fell_at_s", "distance_m"}
    if not rows or not need | {"unmet", "overrides"} <= rows[0].keys():
        raise ConfigError(str(path), None, f"expected the results of sweeps/{name}.toml")
    return in_order(spec, own(spec, rows))


def laid_out(results: Path) -> dict[str, tuple[SweepSpec, list[dict[str, Any]]]]:
    """Each frontier table's spec and the runs it lays out (its variant's), by its marker, from
    the results files in the folder `results` (a missing file or one of another spec is a
    one-line `ConfigError`)."""
    found = layouts()
    rows = {spec.path.stem: _rows(results, spec) for spec, _ in found.values()}
    return {m: (spec, _variant(rows[spec.path.stem], v)) for m, (spec, v) in found.items()}


def tables(results: Path) -> dict[str, str]:
    """Each frontier table (every spec laid out by the frontier analysis, `layouts`) and each
    summary of the targets held, by its marker, made from the results files in the folder
    `results` (`biped-sim sweep <spec> --out results`)."""
    specs = {spec.path.stem: spec for spec, _ in layouts().values()}
    out: dict[str, str] = {}
    for spec in specs.values():
        parts = tabulate(spec, _rows(results, spec)).parts
        out |= parts or {}
    out |= {marker: summary(results, variant, specs) for marker, variant in SUMMARIES.items()}
    reached = [specs[name] for name in REACHED]
    return out | {marker: reach(results, reached, variant) for marker, variant in REACHES.items()}


REACHES = {"frontier-reach": "ideal", "frontier-reach-geared": "geared, 2 ms"}
"""The tables of each file's reach, by variant."""
REACHED = ("frontier_slopes", "frontier_friction")
"""The specs of one swept key (besides the file) whose reach the tables state."""


def spans(values: list[str], walked: list[bool]) -> str:
    """The runs of consecutive `values` that `walked`, as "-7 to 15" (one alone as itself)."""
    out, start = [], None
    for i, ok in enumerate([*walked, False]):
        if ok and start is None:
            start = i
        elif not ok and start is not None:
            ends = values[start], values[i - 1]
            out.append(ends[0] if start == i - 1 else " to ".join(ends))
            start = None
    return ", ".join(out) or "none"


def reach(results: Path, specs: list[SweepSpec], variant: str) -> str:
    """The values of each spec's swept key at which every run of a file walks, a column per
    spec (its key), a line per file, on `variant`."""
    columns = []
    for spec in specs:
        assert spec.table is not None, f"{spec.path}: no [table]"
        rows = _variant(_rows(results, spec), variant)
        lines, values, found = grouped(rows, ["controller"], spec.table.down)
        heads = [label(_value(v)) for v in values]
        ok = {
            line[0]: spans(
                heads, [all(r["success"] is True for r in found[line, v]) for v in values]
            )
            for line in lines
        }
        columns.append((spec.table.down, ok))
    files = list(columns[0][1])
    out = [f"| file | {' | '.join(k for k, _ in columns)} |", "|---" * (len(columns) + 1) + "|"]
    out += [f"| `{f}` | {' | '.join(c[f] for _, c in columns)} |" for f in files]
    return "\n".join(out)


VERDICTS = ("walked", "unsettled or missed the criterion", "fell")
"""A run's verdict as a figure colours it: it met the criterion; it ran its time without falling
but missed a part of the criterion (or did not settle); it fell."""


def verdict_of(figures: dict[str, Any]) -> int:
    """The index in VERDICTS of a run's verdict (a row or a summary)."""
    return 2 if figures["outcome"] == "fell" else 0 if figures["success"] is True else 1


@dataclass(frozen=True)
class VerdictGrid:
    """One panel of a table's figure: `runs[j, i, v]` of a cell's runs (one, or its replicas)
    have the verdict VERDICTS[v], at (rows[j], columns[i])."""

    title: str
    rows: list[str]
    columns: list[str]
    names: tuple[str, str]  # what the rows and the columns are
    runs: np.ndarray


def verdict_grids(rows: list[dict[str, Any]], across: list[str], down: str) -> list[VerdictGrid]:
    """A frontier table's runs as its figure's panels: one grid for a table whose lines are
    only the controller files (a row each), else a grid per file, its rows the lines' other
    keys; a column per value of `down`, each cell its runs counted by verdict."""
    lines, values, found = grouped(rows, across, down)
    columns = [label(_value(v)) for v in values]
    split = len(across) > 1
    panels = list(dict.fromkeys(line[0] for line in lines)) if split else [""]
    out = []
    for panel in panels:
        mine = [line for line in lines if not split or line[0] == panel]
        runs = np.zeros((len(mine), len(values), len(VERDICTS)), int)
        for j, line in enumerate(mine):
            for i, v in enumerate(values):
                for r in found.get((line, v), []):
                    runs[j, i, verdict_of(r)] += 1
        names = (", ".join(across[1:] if split else across), down)
        texts = [", ".join(line[1:] if split else line) for line in mine]
        out.append(VerdictGrid(panel, texts, columns, names, runs))
    return out


def verdict_figures(results: Path) -> dict[str, tuple[str, list[VerdictGrid]]]:
    """Each frontier table's figure, by its marker: its title and its panels (`verdict_grids`),
    from the results files in the folder `results`."""
    out = {}
    for marker, (spec, rows) in laid_out(results).items():
        assert spec.table is not None, f"{spec.path}: no [table]"
        title = f"{marker}: the runs of each cell by verdict (sweeps/{spec.path.stem}.toml)"
        out[marker] = (title, verdict_grids(rows, spec.table.across, spec.table.down))
    return out


ANALYSES.add("frontier", Analysis(tabulate, laid_out=True))
