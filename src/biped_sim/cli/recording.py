"""`biped-sim rerun`: a recording in rerun's viewer, with or without a display."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from biped_sim.show.rerun_viewer import WEB_PORT, open_recording


def cmd_rerun(args: argparse.Namespace) -> int:
    return open_recording(Path(args.file), True if args.web else None, args.port)


def add_rerun(sub: Any) -> None:
    """The `rerun` subcommand."""
    rr = sub.add_parser(
        "rerun",
        help="open a recording (run --rrd) in rerun's viewer: native with a display, else on "
        "the web viewer at 127.0.0.1",
    )
    rr.add_argument("file", help="a .rrd file written by biped-sim run --rrd")
    rr.add_argument(
        "--web",
        action="store_true",
        help="serve the web viewer on 127.0.0.1 even with a display (the default without one)",
    )
    rr.add_argument(
        "--port", type=int, default=WEB_PORT, help=f"the web viewer's port (default {WEB_PORT})"
    )
    rr.set_defaults(func=cmd_rerun)
