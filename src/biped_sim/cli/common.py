"""What the commands share: their flags' parsing, the checks made before any work, and writing
tables and messages."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from biped_sim.errors import ConfigError
from biped_sim.outputs import STDOUT, check_output, plot_suffixes
from biped_sim.settings_files import parse_set_value

VECTORS = {"force": "FX,FY,FZ in newtons", "push": "IX,IY,IZ in newton seconds"}


def vector(text: str, flag: str = "force") -> list[float]:
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise ConfigError(
            f"--{flag}", None, f"expected three numbers {VECTORS[flag]} (got {text!r})"
        )
    return values


def plot_window(text: str | None, seconds: float) -> tuple[float, float] | None:
    """`--plot-window START,END`: a window inside the run's `seconds`."""
    if text is None:
        return None
    try:
        start, end = (float(v) for v in text.split(","))
    except ValueError:
        start = end = math.nan
    if not 0.0 <= start < end <= seconds:
        raise ConfigError(
            "--plot-window",
            None,
            f"expected START,END in seconds with 0 <= START < END <= {seconds:g}, the run's "
            f"length (got {text!r})",
        )
    return start, end


def sets(pairs: list[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise ConfigError(
                "--set", pair, "expected KEY=VALUE with a dotted KEY (balance.kf=0.4)"
            )
        out[key.strip()] = parse_set_value(value.strip())
    return out


def say(args: argparse.Namespace, text: str) -> None:
    """Print `text` for the user: on standard error when `--json -` has standard output."""
    print(text, file=sys.stderr if getattr(args, "json", None) == STDOUT else sys.stdout)


LEAST = {"workers": 1, "repeats": 1, "samples": 0, "trials": 1}
"""The least value of each whole-number flag, whichever command takes it."""


def check_numbers(args: argparse.Namespace) -> None:
    """Before any work: every count at least its LEAST, every --seconds a positive duration."""
    for flag, least in LEAST.items():
        value = getattr(args, flag, None)
        if value is not None and value < least:
            raise ConfigError(f"--{flag}", None, f"expected at least {least} (got {value})")
    seconds = getattr(args, "seconds", None)
    if seconds is not None and not (math.isfinite(seconds) and seconds > 0):
        raise ConfigError("--seconds", None, f"expected a positive duration (got {seconds:g})")


def check_outputs(args: argparse.Namespace) -> None:
    """Before any work: every file or folder the command will write can be written (the
    command's own flags among --json, --rrd, --plot, --out, --figures, --page); --video is checked with
    its renderer (`video.check_video`)."""
    if getattr(args, "json", None) != STDOUT:
        check_output("--json", getattr(args, "json", None))
    check_output("--rrd", getattr(args, "rrd", None))
    if getattr(args, "plot", None) is not None:
        check_output("--plot", args.plot, plot_suffixes())
    for flag in ("out", "figures"):
        if getattr(args, flag, None) is not None:
            check_output(f"--{flag}", getattr(args, flag), directory=True)
    if getattr(args, "page", None) is not None:
        if args.page:
            check_output("--page", args.page)
        names = [args.marker or args.command]
        if args.command == "sweep":
            names = []  # its spec's markers, checked once the spec is loaded (`spec_markers`)
        if args.command == "stability":
            from biped_sim.studies.phase_tables import MARKERS

            names = list(MARKERS)
        if args.command == "frontier":
            from biped_sim.studies.frontier import REACHES, SUMMARIES, layouts

            names = [*layouts(), *SUMMARIES, *REACHES]
        check_pages(args, names)


def add_page(sp: argparse.ArgumentParser, what: str) -> None:
    """`--page [FILE]`: `what` in FILE, or without FILE in the page under ./docs holding the
    markers (`page_for`)."""
    sp.add_argument(
        "--page",
        nargs="?",
        const="",
        metavar="FILE",
        help=f"{what} in FILE, or without FILE in the page under ./docs that holds them",
    )


def page_for(args: argparse.Namespace, name: str) -> Path:
    """The page a table's markers are written in: --page FILE, or with --page alone the
    marker's own page under ./docs (`markers.home`)."""
    from biped_sim.markers import home

    return Path(args.page) if args.page else home(name, Path("docs"))


def spec_markers(args: argparse.Namespace, spec: Any) -> list[str]:
    """The markers `sweep --page` writes: --marker, or its spec's own (one per table its
    `[table]` lays out), or the spec's name."""
    if spec.table is not None:
        if args.marker is not None:
            raise ConfigError(
                "--marker",
                args.marker,
                f"expected none: {spec.path.stem}'s [table] names its markers",
            )
        return list(spec.table.markers.values())
    return [args.marker or spec.path.stem]


def check_pages(args: argparse.Namespace, names: list[str]) -> None:
    """Before the runs: with --page, each marker of `names` stands on its page (`page_for`)."""
    from biped_sim.markers import check_markers

    if args.page is not None:
        for name in names:
            check_markers("--page", page_for(args, name), name)


def write_table(args: argparse.Namespace, name: str, table: str) -> None:
    """Print `table`; with `--page`, write it between the `name` (or `--marker`) markers."""
    from biped_sim.markers import write_between_markers

    if args.page is not None:
        page = page_for(args, args.marker or name)
        try:
            write_between_markers(page, args.marker or name, table)
        except (OSError, ValueError) as e:
            raise ConfigError(str(page), None, f"cannot update the {name} table ({e})") from None
    say(args, table)


def scenario_command(sub: Any, name: str, help_: str, func: Any) -> argparse.ArgumentParser:
    """A subcommand on one scenario: SCENARIO, --controller and --set."""
    sp = sub.add_parser(name, help=help_)
    sp.add_argument("scenario", help="a name in scenarios/ or a path to a TOML file")
    sp.add_argument(
        "--controller", help="a name in controllers/ or a path (default: the scenario's)"
    )
    sp.add_argument(
        "--set", action="append", default=[], metavar="KEY=VALUE", help="override a setting"
    )
    sp.set_defaults(func=func)
    return sp
