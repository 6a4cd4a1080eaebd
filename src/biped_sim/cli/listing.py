"""The `list` command: the scenarios, controller files, sweep specs and tune specs biped_sim
ships, one line each, its name and the first sentence of the file's leading comment."""

from __future__ import annotations

import argparse
import re
from pathlib import Path
from typing import Any

from biped_sim.paths import CONTROLLER_DIR, SCENARIO_DIR, SWEEP_DIR, TUNE_DIR

KINDS = {
    "scenarios": SCENARIO_DIR,
    "controllers": CONTROLLER_DIR,
    "sweeps": SWEEP_DIR,
    "tunes": TUNE_DIR,
}
"""What `list` lists: the folder of each kind of shipped file (a name there runs as it is)."""
WIDTH = 100  # a description's characters at most


def description(path: Path) -> str:
    """The first sentence of a TOML file's leading comment, its "(docs: ...)" pointers left out,
    cut to WIDTH characters; "" without a comment."""
    lines = []
    for line in path.read_text().splitlines():
        if not line.startswith("#") or line.startswith("#  "):
            break  # the comment's end, or its command lines ("#   biped-sim ...")
        lines.append(line.lstrip("# ").strip())
    text = re.sub(r"\s*\(docs: [^)]*\)", "", " ".join(lines))
    sentence = re.split(r"\.\s+(?=[A-Z])", text, maxsplit=1)[0].rstrip(".")
    return sentence if len(sentence) <= WIDTH else sentence[: WIDTH - 3].rstrip() + "..."


def cmd_list(args: argparse.Namespace) -> int:
    kinds = [args.kind] if args.kind else list(KINDS)
    for kind in kinds:
        files = sorted(KINDS[kind].glob("*.toml"))
        if len(kinds) > 1:
            print(f"{kind}:")
        width = max(len(p.stem) for p in files)
        for path in files:
            print(f"{'  ' if len(kinds) > 1 else ''}{path.stem:<{width}}  {description(path)}")
    return 0


def add_list(sub: Any) -> None:
    """The `list` subcommand."""
    ls = sub.add_parser(
        "list", help="the scenarios, controller files, sweep specs and tune specs shipped"
    )
    ls.add_argument("kind", nargs="?", choices=list(KINDS), help="one kind only (default: all)")
    ls.set_defaults(func=cmd_list)
