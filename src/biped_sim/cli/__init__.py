"""The `biped-sim` command line: run a scenario, analyse stability, sweep parameters, tune.

Exit codes: 0 the run met its scenario's success criterion, 1 it did not (fell, diverged,
unsettled, or a walking criterion missed),
2 bad input (one line on stderr naming the file, the key and what was expected), 130 interrupted
(Ctrl-C: one line; a sweep's finished rows kept; another Ctrl-C while it stops is ignored).
"""

from __future__ import annotations

import argparse
import signal
import sys
from typing import Any, NoReturn

from biped_sim.cli.common import check_numbers, check_outputs
from biped_sim.cli.listing import add_list
from biped_sim.cli.recording import add_rerun
from biped_sim.cli.run import add_run, add_view
from biped_sim.cli.stability import add_stability
from biped_sim.cli.studies import (
    add_bench,
    add_frontier,
    add_report,
    add_sweep,
)
from biped_sim.cli.tune import add_tune
from biped_sim.display import check_gl, skip_gl
from biped_sim.errors import AnalysisError, BipedSimError, Interrupted


class _Parser(argparse.ArgumentParser):
    """argparse's parser with its errors on one line, as every other bad input (exit 2)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def parser() -> argparse.ArgumentParser:
    """The `biped-sim` parser: each subcommand's from its module."""
    ap = _Parser(prog="biped-sim", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)
    for add in (
        add_run,
        add_view,
        add_stability,
        add_sweep,
        add_bench,
        add_frontier,
        add_report,
        add_tune,
        add_list,
        add_rerun,
    ):
        add(sub)
    return ap


def one_line_text(text: str) -> str:
    """`text` with each unprintable character (a newline in a name echoed back) escaped."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def _interrupt(signum: int, frame: Any) -> None:
    """Ctrl-C: stop the work, deaf to the next Ctrl-C while it stops and Python exits."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    previous = signal.signal(signal.SIGINT, _interrupt)
    try:
        if not (args.command == "view" or getattr(args, "video", None)):
            skip_gl()  # it draws nothing
        check_gl()
        check_numbers(args)
        check_outputs(args)
        code = args.func(args)
    except (Interrupted, KeyboardInterrupt) as e:
        said = f": {e}" if isinstance(e, Interrupted) else ""
        print(f"biped-sim: interrupted{said}", file=sys.stderr)
        return 130  # Ctrl-C left ignored: Python exits next
    except BipedSimError as e:
        print(f"biped-sim: error: {one_line_text(str(e))}", file=sys.stderr)
        code = 1 if isinstance(e, AnalysisError) else 2
    signal.signal(signal.SIGINT, previous)
    return code
