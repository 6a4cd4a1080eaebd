"""`biped-sim rerun`: a recording in rerun's viewer, on this machine only, stopped as one process."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from biped_sim.cli import main
from biped_sim.show.rerun_viewer import GRPC_PORT, HOST, viewer_binary, viewer_command

NO_DISPLAY = {"DISPLAY": "", "WAYLAND_DISPLAY": ""}


def listening(port: int) -> bool:
    with socket.socket() as s:
        return s.connect_ex((HOST, port)) == 0


def test_the_web_viewer_listens_on_this_machine_only(tmp_path: Path) -> None:
    command = viewer_command(tmp_path / "a.rrd", web=True, port=9191)
    assert command[1:5] == ["--web-viewer", "--bind", HOST, "--web-viewer-port"]
    assert viewer_command(tmp_path / "a.rrd", web=False, port=9191)[1:] == [str(tmp_path / "a.rrd")]


@pytest.mark.parametrize(
    "argv, said",
    [
        (["rerun", "missing.rrd"], "FILE: missing.rrd: expected an existing .rrd file"),
        (["rerun", "{rrd}", "--port", str(GRPC_PORT)], "--port: 9876: expected a port from 1024"),
    ],
)
def test_bad_input_is_one_line(
    argv: list[str], said: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "a.rrd").write_bytes(b"")
    assert main([a.format(rrd=tmp_path / "a.rrd") for a in argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and said in err[0]


def test_killing_the_command_stops_the_viewer_and_frees_its_ports(tmp_path: Path) -> None:
    """SIGINT ends it with exit 0; SIGKILL, which it cannot catch, takes the viewer with it."""
    if not viewer_binary().is_file():
        pytest.skip("rerun-sdk's viewer binary (rerun_cli) is not installed")
    port = 9193
    if listening(port) or listening(GRPC_PORT):
        pytest.skip(f"port {port} or {GRPC_PORT} is taken on this machine")
    rrd = tmp_path / "empty.rrd"
    rrd.write_bytes(b"")
    command = [sys.executable, "-m", "biped_sim.cli", "rerun", str(rrd), "--port", str(port)]
    for stop, code in ((signal.SIGINT, 0), (signal.SIGKILL, -signal.SIGKILL)):
        env = {**os.environ, **NO_DISPLAY}
        process = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, text=True)
        assert process.stdout is not None
        assert "open http://127.0.0.1:9193" in process.stdout.readline()
        deadline = time.monotonic() + 30
        while not (listening(port) and listening(GRPC_PORT)) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert listening(port) and listening(GRPC_PORT)
        process.send_signal(stop)
        assert process.wait(timeout=30) == code
        deadline = time.monotonic() + 10
        while (listening(port) or listening(GRPC_PORT)) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not listening(port) and not listening(GRPC_PORT)
