"""The lock: `requirements/lock.txt`, every dependency and extra of `pyproject.toml` pinned for
Python 3.11 on Linux x86-64, compiled by uv from the ranges there with the versions of
`documented.txt` kept and nothing uploaded after `CUTOFF` (so the command writes the same file on
any day); and the reproducibility page's table of the locked versions, written from it.

    python requirements/lock.py            # write both
    python requirements/lock.py --check    # exit 1 where either differs from what it would write

Moving the lock: a later `--cutoff`, or a version in `documented.txt`, with the tables and figures
regenerated under it (`benchmarks/drift.py` says which numbers move).
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from biped_sim.markers import write_between_markers

ROOT = Path(__file__).resolve().parents[1]
LOCK = ROOT / "requirements" / "lock.txt"
DOCUMENTED = ROOT / "requirements" / "documented.txt"
PAGE = ROOT / "docs" / "reproducibility.md"
MARKER = "locked-versions"
CUTOFF = "2026-12-25T00:00:00Z"
"""No release uploaded after this instant enters the lock (uv's `--exclude-newer`)."""
TARGET = ("--python-version", "3.11", "--python-platform", "x86_64-unknown-linux-gnu")
NUMERIC = ("mujoco", "mujoco-core", "numpy", "numba", "llvmlite", "scipy")
"""The packages whose arithmetic a run's numbers are made of, in the page's table."""
COMMAND = "python requirements/lock.py"


def compile_lock(output: Path, cutoff: str | None = CUTOFF, documented: bool = True) -> None:
    """`uv pip compile` of pyproject.toml's ranges, every extra, into `output`: with `documented`,
    keeping `documented.txt`'s versions; with `cutoff` None, the newest releases the ranges allow."""
    command = [sys.executable, "-m", "uv", "pip", "compile", "pyproject.toml", "--all-extras"]
    command += ["--constraint", str(DOCUMENTED.relative_to(ROOT))] if documented else []
    command += ["--exclude-newer", cutoff] if cutoff else []
    command += [*TARGET, "--custom-compile-command", COMMAND, "--quiet", "-o", str(output)]
    subprocess.run(command, cwd=ROOT, check=True)


def versions(lock: str) -> dict[str, str]:
    """A lock file's pins, `{name: version}`, names in PEP 503's normal form."""
    pins = re.findall(r"^([A-Za-z0-9_.-]+)==(\S+)", lock, re.MULTILINE)
    return {re.sub(r"[-_.]+", "-", name).lower(): version for name, version in pins}


def table(pins: dict[str, str]) -> str:
    """The reproducibility page's table of the locked versions of `NUMERIC`."""
    rows = [f"| {name} | {pins[name]} |" for name in NUMERIC]
    return "\n".join(["| package | locked |", "|---|---|", *rows])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="compare, write nothing")
    parser.add_argument(
        "--cutoff", default=CUTOFF, help="uv's --exclude-newer (default: %(default)s)"
    )
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        made = Path(scratch) / "lock.txt"
        compile_lock(made, args.cutoff)
        if not args.check:
            LOCK.write_text(made.read_text())
            write_between_markers(PAGE, MARKER, table(versions(LOCK.read_text())))
            return 0
        stale = [
            str(path.relative_to(ROOT))
            for path, same in [
                (LOCK, made.read_text() == LOCK.read_text()),
                (PAGE, table(versions(made.read_text())) in PAGE.read_text()),
            ]
            if not same
        ]
    if stale:
        print(f"stale: {', '.join(stale)} (regenerate: {COMMAND})", file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
