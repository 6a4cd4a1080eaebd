"""Generated text in a Markdown file: what stands between `<!-- name:start -->` and
`<!-- name:end -->`, checked before the runs and replaced after them."""

from __future__ import annotations

import re
from pathlib import Path

from biped_sim.errors import ConfigError


def _markers(name: str) -> tuple[str, str, re.Pattern[str]]:
    """`<!-- name:start -->`, `<!-- name:end -->` and the pattern of both and what is between."""
    start, end = f"<!-- {name}:start -->", f"<!-- {name}:end -->"
    return start, end, re.compile(re.escape(start) + ".*?" + re.escape(end), re.DOTALL)


def write_between_markers(path: Path, name: str, text: str) -> None:
    """Replace what stands between `<!-- name:start -->` and `<!-- name:end -->` in `path`."""
    start, end, pattern = _markers(name)
    body = path.read_text()
    if not pattern.search(body):
        raise ValueError(f"no {start} ... {end} markers")
    path.write_text(pattern.sub(lambda _: f"{start}\n{text}\n{end}", body))


def check_markers(flag: str, path: Path, name: str) -> None:
    """Before the runs: `path` is a UTF-8 text file holding the `name` markers (a one-line
    ConfigError naming `flag` otherwise)."""
    start, end, pattern = _markers(name)
    try:
        body = path.read_text()
    except OSError as e:
        raise ConfigError(flag, None, f"cannot read {str(path)!r} ({e.strerror})") from None
    except UnicodeDecodeError:
        raise ConfigError(flag, None, f"expected a UTF-8 text file (got {str(path)!r})") from None
    if not pattern.search(body):
        raise ConfigError(flag, None, f"expected {start} ... {end} markers in {str(path)!r}")


def home(name: str, docs: Path) -> Path:
    """The page under `docs` that holds the `name` markers: every generated table has one (a
    one-line ConfigError naming `--page` where none or several do)."""
    start = _markers(name)[0]
    found = sorted(
        p for p in docs.rglob("*.md") if "_build" not in p.parts and start in p.read_text()
    )
    if len(found) != 1:
        where = "none" if not found else ", ".join(map(str, found))
        raise ConfigError(
            "--page",
            None,
            f"expected one page under {str(docs)!r} holding {start} (found {where}; run from the "
            "repository's folder, or name the page: --page FILE)",
        )
    return found[0]


def write_row(path: Path, name: str, head: list[str], row: str) -> None:
    """Put `row` in the Markdown table between `path`'s `name` markers: in place of the row with
    the same first cell, else after the others; `head` (the lines above the rows) replaces the
    table's own."""
    start, end, pattern = _markers(name)
    found = pattern.search(path.read_text())
    if found is None:
        raise ValueError(f"no {start} ... {end} markers")
    key = row.split(" | ")[0]
    rows = [line for line in found.group(0).splitlines()[1:-1] if line.startswith("| ")]
    rows = [row if line.split(" | ")[0] == key else line for line in rows if line not in head]
    write_between_markers(path, name, "\n".join([*head, *rows, *([] if row in rows else [row])]))


def machine() -> str:
    """Where a timing was taken: the CPUs, the 1-minute load average, MuJoCo's and numba's
    versions (a table of speeds holds one machine's)."""
    import os

    import mujoco
    import numba

    return (
        f"{os.cpu_count()} CPUs, load {os.getloadavg()[0]:.1f}; "
        f"mujoco {mujoco.__version__}, numba {numba.__version__}"
    )
