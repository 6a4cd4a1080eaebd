"""A sweep's results file: one CSV row per run, appended (and flushed to disk) as each run
finishes, so an interrupted sweep loses no finished run and resumes where it stopped.

Cells hold strings as they are, nothing as an empty cell, and anything else (numbers, booleans,
lists, tables) as JSON.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path
from typing import Any

from biped_sim.errors import ConfigError
from biped_sim.sweeping.spec import run_key

SUMMARY_COLUMNS = (
    "outcome",  # run.OUTCOMES, or failed (the run raised, or its worker died)
    "success",
    "sim_s",
    "fell_at_s",
    "steps",
    "distance_m",
    "lateral_m",
    "min_swing_clearance_mm",
    "saturation",
    "max_slip_mm",
    "cop_heel_pct",  # the support sole's CoP on its heel row, % of the single support
    "cop_toe_pct",
    "cop_side_pct",
    "cop_heel_end_pct",  # the same over the run's last 0.5 s
    "cop_toe_end_pct",
    "cop_side_end_pct",
    "settling_s",
    "wall_s",
    "unmet",
    "warning",
    "error",
)
"""The summary figures each row holds after the run's parameters."""


KEPT = "kept"
"""The column of what a spec's analysis keeps of each whole run (`registry.Analysis.keep`)."""


def columns(axes: list[str], more: tuple[str, ...] = (), kept: bool = False) -> list[str]:
    """A results file's header: the run's identity, its swept parameters, the figures (a swept
    controller is the identity's column), then those its analysis asks for (`more`, `kept`)."""
    identity = ["scenario", "controller"]
    extra = [*more, *([KEPT] if kept else [])]
    return [
        *identity,
        *(a for a in axes if a not in identity),
        *SUMMARY_COLUMNS,
        *extra,
        "overrides",
    ]


def _encode(value: Any) -> str:
    if value is None:
        return ""
    return value if isinstance(value, str) else json.dumps(value)


def _decode(cell: str) -> Any:
    if cell == "":
        return None
    try:
        return json.loads(cell)
    except json.JSONDecodeError:
        return cell


def read_rows(path: Path) -> list[dict[str, Any]]:
    """Every complete row of a results file, decoded (a row cut short by a crash is left out)."""
    text = path.read_text()
    complete = text[: text.rfind("\n") + 1]
    reader = csv.reader(io.StringIO(complete))
    header = next(reader, None)
    if header is None:
        return []
    return [
        {k: _decode(v) for k, v in zip(header, row, strict=True)}
        for row in reader
        if len(row) == len(header)
    ]


class ResultsFile:
    """Appends rows to `path` under a fixed header; knows the runs it already holds."""

    def __init__(
        self, path: Path, axes: list[str], more: tuple[str, ...] = (), kept: bool = False
    ) -> None:
        self.path, self.header = path, columns(axes, more, kept)
        path.parent.mkdir(parents=True, exist_ok=True)
        if path.exists() and path.stat().st_size:
            with path.open(newline="") as f:
                found = next(csv.reader(f), [])
            if found != self.header:
                raise ConfigError(
                    str(path),
                    None,
                    f"expected the columns {', '.join(self.header)} (a results file of another "
                    "sweep: choose another --out)",
                )
            self._drop_partial_row()
        else:
            self._write(self.header, "w")

    def _drop_partial_row(self) -> None:
        """Cut a last line left unfinished by a crash, so the next row starts on its own."""
        text = self.path.read_bytes()
        if not text.endswith(b"\n"):
            with self.path.open("r+b") as f:
                f.truncate(text.rfind(b"\n") + 1)

    def done(self) -> set[str]:
        """The `overrides` keys of the runs already in the file."""
        return {run_key(r["overrides"]) for r in read_rows(self.path)}

    def append(self, row: dict[str, Any]) -> None:
        """Write one run's row and force it to disk."""
        self._write([_encode(row.get(k)) for k in self.header], "a")

    def _write(self, cells: list[str], mode: str) -> None:
        with self.path.open(mode, newline="") as f:
            csv.writer(f).writerow(cells)
            f.flush()
            os.fsync(f.fileno())
