"""A recording opened in rerun's viewer: the native viewer where a display exists, else its web
viewer served on this machine only (127.0.0.1), as one process the user can stop.

The `rerun` script of rerun-sdk runs the viewer as a child and leaves it (and its two ports)
behind when the script is killed; here the viewer is that binary itself, started with the
parent's death as its own (Linux), and Ctrl-C or SIGTERM stops it.
"""

from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import sys
from pathlib import Path

from biped_sim.display import has_display
from biped_sim.errors import ConfigError

HOST = "127.0.0.1"
"""The web viewer's address: this machine only (rerun's default is every interface)."""
WEB_PORT, GRPC_PORT = 9090, 9876
"""rerun's default ports: the web viewer's page, and the gRPC server it reads the recording from."""


def viewer_binary() -> Path:
    """The rerun viewer that rerun-sdk ships (`rerun_cli`), or `RERUN_CLI_PATH` where set."""
    if "RERUN_CLI_PATH" in os.environ:
        return Path(os.environ["RERUN_CLI_PATH"])
    import rerun_cli  # the package beside rerun-sdk that holds the binary

    return Path(rerun_cli.__file__).parent / ("rerun.exe" if sys.platform == "win32" else "rerun")


def viewer_command(path: Path, web: bool, port: int) -> list[str]:
    """The viewer's command line: native, or the web viewer on `HOST`:`port`."""
    binary = str(viewer_binary())
    if not web:
        return [binary, str(path)]
    ports = ["--web-viewer-port", str(port), "--port", str(GRPC_PORT)]
    return [binary, "--web-viewer", "--bind", HOST, *ports, str(path)]


def web_address(port: int) -> str:
    """The web viewer's page, pointed at its own gRPC server."""
    return f"http://{HOST}:{port}?url=rerun%2Bhttp%3A%2F%2F{HOST}%3A{GRPC_PORT}%2Fproxy"


def check_request(path: Path, port: int) -> None:
    """An existing .rrd file and a free-to-ask port (one-line ConfigErrors otherwise)."""
    if path.suffix != ".rrd" or not path.is_file():
        raise ConfigError("FILE", str(path), "expected an existing .rrd file (biped-sim run --rrd)")
    if not 1024 <= port <= 65535 or port == GRPC_PORT:
        raise ConfigError(
            "--port", str(port), f"expected a port from 1024 to 65535 but {GRPC_PORT}"
        )


def _die_with_parent() -> None:
    """In the child, before the viewer starts: SIGTERM when the parent dies (Linux's prctl)."""
    if sys.platform.startswith("linux"):
        ctypes.CDLL(None).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def open_recording(path: Path, web: bool | None = None, port: int = WEB_PORT) -> int:
    """Show `path` in rerun's viewer until it is closed or stopped: natively where a display is,
    on the web viewer otherwise (or where `web`); the viewer's exit code (0 when stopped)."""
    check_request(path, port)
    web = not has_display(os.environ) if web is None else web
    if web:
        print(f"{path}: open {web_address(port)} (Ctrl-C stops the viewer)", flush=True)
    command = viewer_command(path, web, port)
    child = subprocess.Popen(command, preexec_fn=_die_with_parent)  # noqa: PLW1509 (no threads yet)
    stop = {signal.SIGINT: signal.getsignal(signal.SIGINT)}
    stop[signal.SIGTERM] = signal.getsignal(signal.SIGTERM)
    for sig in stop:
        signal.signal(sig, lambda *_: child.terminate())
    try:
        code = child.wait()
    finally:
        for sig, handler in stop.items():
            signal.signal(sig, handler)
    return 0 if code in (-signal.SIGTERM, 0) else code
