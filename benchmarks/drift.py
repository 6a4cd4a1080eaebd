"""Drift: which documented numbers move under the newest releases pyproject.toml's ranges allow
(no thresholds, never in CI; run it, read it).

    python benchmarks/drift.py [--venv DIR] [--tables walks,departures,...] [--no-tests]

Compiles the newest versions the ranges allow (the lock's command without its cutoff and its
documented versions) and prints each package whose version differs from the lock's. If any
does, it installs them in a scratch venv (`--venv`, default `out/drift/venv`; kept, so a second
run installs nothing), with this checkout editable, and there:
- runs the quick tier (`pytest -m "not slow"`) and prints its failures;
- runs `tests/fingerprints.py` (the seven runs of the same-numbers test) under both installs and
  prints each summary figure that moves, lock -> newest;
- regenerates the documented tables of `--tables` (default: the ones held to the character by
  tests/test_readme.py, and the invariance table) into a copy of `docs/`, and prints each cell
  whose numbers move, the lock's page -> newest, with the change.
Reading it: docs/reproducibility.md, "Drift".
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import os
import re
import shutil
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("lock", ROOT / "requirements" / "lock.py")
assert _spec and _spec.loader
lock = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(lock)

TABLES = {
    "walks": ["sweep", "walks", "--page"],
    "walks-sagittal": ["sweep", "walks", "--set", "sagittal.mode=cop", "--page", "--marker", "walks-sagittal"],
    "ablation": ["sweep", "ablation", "--page"],
    "ablation-sagittal": [
        "sweep", "ablation", "--set", "sagittal.mode=cop", "--page", "--marker", "ablation-sagittal"
    ],
    "departures": ["sweep", "departures", "--page"],
    "invariance": ["sweep", "invariance", "--page"],
    "contacts": ["sweep", "contacts", "--page"],
    "walks-real": ["sweep", "real", "--page"],
}  # fmt: skip
"""A documented table and the `biped-sim` command that writes it (docs/development.md's list)."""
DEFAULT = ("walks", "walks-sagittal", "ablation", "ablation-sagittal", "departures", "invariance")
NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?")


def newer(scratch: Path) -> tuple[Path, dict[str, tuple[str, str]]]:
    """The newest versions' lock file, and `{package: (locked, newest)}` where they differ."""
    newest = scratch / "newest.txt"
    lock.compile_lock(newest, cutoff=None, documented=False)
    locked, made = lock.versions(lock.LOCK.read_text()), lock.versions(newest.read_text())
    names = sorted(set(locked) | set(made))
    moved = {
        n: (locked.get(n, "-"), made.get(n, "-")) for n in names if locked.get(n) != made.get(n)
    }
    return newest, moved


def install(venv: Path, constraints: Path) -> Path:
    """A venv at `venv` with this checkout editable at `constraints`' versions; its python."""
    python = venv / "bin" / "python"
    if not python.exists():
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    pip = [str(python), "-m", "pip", "install", "-q", "--disable-pip-version-check"]
    done = subprocess.run(
        [*pip, "-e", f"{ROOT}[dev,gym]", "-c", str(constraints)],
        check=False,
        capture_output=True,
        text=True,
    )
    if done.returncode:
        raise SystemExit(f"drift: the newest versions did not install:\n{done.stderr}")
    return python


def quick_tier(python: Path, env: dict[str, str]) -> None:
    """The quick tier under the newest versions: its last line and its failures."""
    skip = "tests/test_lock.py::test_this_environment_is_installed_from_the_lock"
    argv = [str(python), "-m", "pytest", "-m", "not slow", "-p", "no:cacheprovider"]
    done = subprocess.run(
        [*argv, "--deselect", skip, "-rf"],
        check=False,
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
    )
    lines = done.stdout.strip().splitlines()
    counts = [line for line in lines if re.search(r"\d+ (passed|failed|error)", line)]
    print("quick tier:", counts[-1].strip("= ") if counts else done.stderr.strip()[-300:])
    for line in lines:
        if line.startswith("FAILED"):
            print("  ", line[:200])


def fingerprints(python: Path, env: dict[str, str], out: Path) -> dict[str, object]:
    subprocess.run(
        [str(python), str(ROOT / "tests" / "fingerprints.py"), str(out)], env=env, check=True
    )
    return dict(json.loads(out.read_text()))


def compare_fingerprints(python: Path, env: dict[str, str], scratch: Path) -> None:
    """Each summary figure of the fingerprint runs that moves, the lock's -> the newest's."""
    before = fingerprints(Path(sys.executable), dict(os.environ), scratch / "lock.json")
    after = fingerprints(python, env, scratch / "newest.json")
    for run, was in before.items():
        now = after[run]
        assert isinstance(was, dict) and isinstance(now, dict)
        moved = {
            k: (v, now["summary"].get(k))
            for k, v in was["summary"].items()
            if not same(v, now["summary"].get(k))
        }
        series = sum(was["series"][k] != now["series"].get(k) for k in was["series"])
        print(f"run {run}: {len(moved)} summary figures and {series} series move")
        for key, (a, b) in moved.items():
            print(f"   {key}: {a} -> {b}{change(a, b)}")


def same(a: object, b: object) -> bool:
    """Equal, NaN equal to NaN (a figure a run has none of)."""
    both = isinstance(a, float) and isinstance(b, float)
    return a == b or (both and math.isnan(a) and math.isnan(b))  # type: ignore[arg-type]


def change(a: object, b: object) -> str:
    if isinstance(a, int | float) and isinstance(b, int | float) and not isinstance(a, bool):
        rel = f", {100 * (b - a) / abs(a):+.1f} %" if a else ""
        return f" ({b - a:+.4g}{rel})"
    return ""


def rows(block: str) -> list[list[str]]:
    return [[c.strip() for c in line.strip().strip("|").split("|")] for line in block.splitlines()]


def compare_table(marker: str, was: str, now: str) -> None:
    """Each cell of `marker`'s table whose numbers differ, by its row's first cells and its column."""
    old, new = rows(was), rows(now)
    if len(old) != len(new):
        print(f"table {marker}: {len(old)} rows on the page, {len(new)} now")
        return
    header = old[0] if old else []
    moved = 0
    for a, b in zip(old[2:], new[2:], strict=True):
        for col, (x, y) in enumerate(zip(a, b, strict=False)):
            if x == y:
                continue
            moved += 1
            name = header[col] if col < len(header) else str(col)
            xs, ys = NUMBER.findall(x), NUMBER.findall(y)
            deltas = [f"{float(q) - float(p):+.4g}" for p, q in zip(xs, ys, strict=False)]
            print(f"   {' / '.join(a[:2])} | {name}: {x} -> {y}  ({', '.join(deltas)})")
    print(f"table {marker}: {moved} cells move")


def block(page: Path, marker: str) -> str:
    pattern = rf"<!-- {re.escape(marker)}:start -->\n(.*?)\n<!-- {re.escape(marker)}:end -->"
    found = re.search(pattern, page.read_text(), re.DOTALL)
    return found.group(1) if found else ""


def tables(python: Path, env: dict[str, str], scratch: Path, names: list[str]) -> None:
    """Regenerate `names` into a copy of docs/ under the newest versions; print what moves."""
    work = scratch / "pages"
    shutil.rmtree(work, ignore_errors=True)
    shutil.copytree(ROOT / "docs", work / "docs", ignore=shutil.ignore_patterns("_build"))
    cli = python.parent / "biped-sim"
    for name in names:
        page = next(
            p for p in (ROOT / "docs").rglob("*.md") if f"<!-- {name}:start -->" in p.read_text()
        )
        copy = work / page.relative_to(ROOT)
        argv = [str(cli), *TABLES[name], "--out", str(scratch / "runs" / name), "--quiet"]
        done = subprocess.run(argv, check=False, cwd=work, env=env, capture_output=True, text=True)
        if done.returncode == 2:
            print(f"table {name}: {done.stderr.strip()}")
            continue
        compare_table(name, block(page, name), block(copy, name))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--venv", type=Path, default=ROOT / "out" / "drift" / "venv")
    parser.add_argument("--tables", default=",".join(DEFAULT), help=f"of {', '.join(TABLES)}")
    parser.add_argument("--no-tests", action="store_true", help="leave out the quick tier")
    args = parser.parse_args()
    installed = {name: version(name) for name in lock.NUMERIC}
    if installed != {name: lock.versions(lock.LOCK.read_text())[name] for name in lock.NUMERIC}:
        parser.error(f"run it in the lock's environment (this one has {installed})")
    names = [n for n in args.tables.split(",") if n]
    unknown = [n for n in names if n not in TABLES]
    if unknown:
        parser.error(f"--tables: expected names of {', '.join(TABLES)} (got {', '.join(unknown)})")
    scratch = args.venv.parent
    scratch.mkdir(parents=True, exist_ok=True)
    newest, moved = newer(scratch)
    if not moved:
        print("the lock holds the newest versions the ranges allow: nothing drifts")
        return 0
    for name, (a, b) in moved.items():
        print(f"{name}: {a} (lock) -> {b} (newest)")
    python = install(args.venv, newest)
    env = {**os.environ, "BIPED_SIM_NUMBA_CACHE": str(scratch / "numba")}
    if not args.no_tests:
        quick_tier(python, env)
    compare_fingerprints(python, env, scratch)
    tables(python, env, scratch, names)
    return 0


if __name__ == "__main__":
    sys.exit(main())
