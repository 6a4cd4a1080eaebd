"""Output paths checked before any long work: a file the command will write, or a directory it
will write into, must be writable now, so that a bad path is one line (exit 2) before the run
rather than a traceback after it, with the run's outputs lost."""

from __future__ import annotations

import json
import math
import sys
import tempfile
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from biped_sim.errors import ConfigError

STDOUT = "-"
"""`--json -` writes the JSON to standard output."""


def plot_suffixes() -> tuple[str, ...]:
    """The file types matplotlib writes (`.png`, `.pdf`, `.svg`, ...), PNG first."""
    from matplotlib.backend_bases import FigureCanvasBase

    found = sorted(f".{s}" for s in FigureCanvasBase.get_supported_filetypes())
    return (".png", *(s for s in found if s != ".png"))


def check_output(
    flag: str,
    path: str | Path | None,
    suffixes: Iterable[str] | None = None,
    directory: bool = False,
) -> None:
    """Raise a one-line ConfigError naming `flag` unless `path` can be written: a file (or with
    `directory`, a directory to write into) that is not in the way of another kind, whose
    nearest existing folder is a writable directory, with one of `suffixes` if given. Nothing
    is left behind: missing folders are made only when the command writes."""
    if path is None:
        return
    text, p = str(path), Path(path)
    wanted = tuple(suffixes or ())
    if wanted and p.suffix not in wanted:
        kinds = wanted[0] if len(wanted) == 1 else f"{', '.join(wanted[:-1])} or {wanted[-1]}"
        raise ConfigError(flag, None, f"expected a {kinds} file (got {text!r})")
    if not directory and p.is_dir():
        raise ConfigError(flag, None, f"expected a file, not a directory (got {text!r})")
    if directory and p.exists() and not p.is_dir():
        raise ConfigError(flag, None, f"expected a directory, not a file (got {text!r})")
    parent = p if directory else p.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise ConfigError(
            flag, None, f"expected a path in a directory (got {text!r}: {str(parent)!r} is a file)"
        )
    try:
        if not directory and p.exists():
            with p.open("ab"):  # opened for writing, not truncated
                pass
        else:
            with tempfile.TemporaryFile(dir=parent):
                pass
    except OSError as e:
        raise ConfigError(
            flag, None, f"expected a writable path (got {text!r}: {e.strerror})"
        ) from None


def nan_as_null(value: Any) -> Any:
    """`value` with every NaN and infinity in it, at any depth, as None (JSON's null)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: nan_as_null(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [nan_as_null(v) for v in value]
    return value


def write_json(path: str | Path, payload: dict[str, Any]) -> None:
    """Strict JSON (RFC 8259): an undefined number is null, never NaN or Infinity. To standard
    output for `-`."""
    text = json.dumps(nan_as_null(payload), indent=2, allow_nan=False) + "\n"
    if str(path) == STDOUT:
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(text)
