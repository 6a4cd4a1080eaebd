"""Bad input of every kind is one line on stderr naming the flag or file, exit 2, before any long
work: unwritable outputs, non-UTF-8 files, numbers out of range (issue 10, point 6)."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from conftest import Started, error

from biped_sim.cli import main
from biped_sim.outputs import plot_suffixes
from biped_sim.sweeping.pool import PARENT_POLL_S

PLOT_TYPES = ", ".join(plot_suffixes()[:-1]) + f" or {plot_suffixes()[-1]}"


@pytest.fixture
def no_run(monkeypatch: pytest.MonkeyPatch) -> None:
    """Any long work fails the test: the error must come before it."""

    def started(*args: object, **kwargs: object) -> None:
        raise Started

    from biped_sim.sim import run
    from biped_sim.studies import bench, report
    from biped_sim.sweeping import runner

    monkeypatch.setattr(run, "simulate", started)
    monkeypatch.setattr(runner, "run_each", started)
    monkeypatch.setattr(bench, "bench", started)
    monkeypatch.setattr(report, "write_report", started)


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """Work in `tmp_path`, with a file `afile`, a folder `adir` and a README with markers."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "afile").write_text("x")
    (tmp_path / "adir").mkdir()
    (tmp_path / "R.md").write_text("<!-- walks:start -->\n<!-- walks:end -->\n")
    (tmp_path / "latin1.md").write_bytes("caf\xe9\n".encode("latin-1"))
    yield tmp_path


RUN = ["run", "pendulum", "--seconds", "0.05", "--quiet"]

OUTPUTS = [
    (["--json", "adir"], "--json: expected a file, not a directory (got 'adir')"),
    (
        ["--json", "afile/x.json"],
        "--json: expected a path in a directory (got 'afile/x.json': 'afile' is a file)",
    ),
    (
        ["--json", "afile/sub/x.json"],
        "--json: expected a path in a directory (got 'afile/sub/x.json': 'afile' is a file)",
    ),
    (
        ["--json", "/proc/biped.json"],
        "--json: expected a writable path (got '/proc/biped.json': No such file or directory)",
    ),
    (["--rrd", "adir"], "--rrd: expected a file, not a directory (got 'adir')"),
    (["--plot", "x.txt"], f"--plot: expected a {PLOT_TYPES} file (got 'x.txt')"),
    (["--plot", "adir"], f"--plot: expected a {PLOT_TYPES} file (got 'adir')"),
    (
        ["--plot", "afile/p.png"],
        "--plot: expected a path in a directory (got 'afile/p.png': 'afile' is a file)",
    ),
    (["--video", "x.avi"], "--video: expected a .gif or .mp4 file (got 'x.avi')"),
    (
        ["--video", "afile/x.gif"],
        "--video: expected a path in a directory (got 'afile/x.gif': 'afile' is a file)",
    ),
]


@pytest.mark.parametrize("flags, expected", OUTPUTS, ids=lambda v: " ".join(v)[:40])
def test_run_checks_its_outputs_before_the_run(
    here: Path, no_run: None, capsys: pytest.CaptureFixture[str], flags: list[str], expected: str
) -> None:
    assert error(capsys, [*RUN, *flags]) == expected


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["stability", "--json", "adir"], "--json: expected a file, not a directory (got 'adir')"),
        (
            ["bench", "--seconds", "0.1", "--json", "afile/b.json"],
            "--json: expected a path in a directory (got 'afile/b.json': 'afile' is a file)",
        ),
        (["report", "--out", "afile"], "--out: expected a directory, not a file (got 'afile')"),
        (
            ["report", "--out", "afile/r"],
            "--out: expected a path in a directory (got 'afile/r': 'afile' is a file)",
        ),
        (
            ["sweep", "gains_pendulum", "--out", "afile"],
            "--out: expected a directory, not a file (got 'afile')",
        ),
        (
            ["sweep", "gains_pendulum", "--out", "adir", "--plot", "m.txt"],
            f"--plot: expected a {PLOT_TYPES} file (got 'm.txt')",
        ),
        (
            ["sweep", "gains_pendulum", "--out", "/proc/out"],
            "--out: expected a writable path (got '/proc/out': No such file or directory)",
        ),
        (
            ["sweep", "walks", "--json", "adir", "--page", "R.md"],
            "--json: expected a file, not a directory (got 'adir')",
        ),
        (
            ["sweep", "walks", "--page", "afile"],
            "--page: expected <!-- walks:start --> ... <!-- walks:end --> markers in 'afile'",
        ),
        (
            ["sweep", "walks", "--page", "R.md", "--marker", "ablation"],
            (
                "--page: expected <!-- ablation:start --> ... <!-- ablation:end --> markers in "
                "'R.md'"
            ),
        ),
        (
            ["sweep", "ablation", "--page", "adir"],
            "--page: expected a file, not a directory (got 'adir')",
        ),
        (
            ["sweep", "departures", "--page", "latin1.md"],
            "--page: expected a UTF-8 text file (got 'latin1.md')",
        ),
        (
            ["sweep", "departures", "--page", "none.md"],
            "--page: cannot read 'none.md' (No such file or directory)",
        ),
        (
            ["sweep", "invariance", "--plot", "afile/p.png"],
            "--plot: expected a path in a directory (got 'afile/p.png': 'afile' is a file)",
        ),
        (
            ["sweep", "invariance", "--plot", "p.jpeg2"],
            f"--plot: expected a {PLOT_TYPES} file (got 'p.jpeg2')",
        ),
    ],
    ids=lambda v: " ".join(v)[:50] if isinstance(v, list) else None,
)
def test_every_command_checks_its_outputs_before_any_work(
    here: Path, no_run: None, capsys: pytest.CaptureFixture[str], argv: list[str], expected: str
) -> None:
    assert error(capsys, argv) == expected
    assert sorted(p.name for p in here.iterdir()) == ["R.md", "adir", "afile", "latin1.md"]
    assert list((here / "adir").iterdir()) == []


def test_a_sweep_whose_results_file_is_a_directory_is_bad_input(
    here: Path, no_run: None, capsys: pytest.CaptureFixture[str]
) -> None:
    (here / "adir" / "gains_pendulum.csv").mkdir()
    assert error(capsys, ["sweep", "gains_pendulum", "--out", "adir"]) == (
        "--out: expected a file, not a directory (got 'adir/gains_pendulum.csv')"
    )


def test_an_existing_output_is_checked_but_not_touched(
    here: Path, no_run: None, capsys: pytest.CaptureFixture[str]
) -> None:
    """The check opens an existing file for appending only: its content stays until the run
    writes it."""
    with pytest.raises(Started):
        main([*RUN, "--json", "afile", "--plot", "adir/new/p.png"])
    assert (here / "afile").read_text() == "x" and not (here / "adir" / "new").exists()


def _as_unprivileged(argv: list[str]) -> tuple[int, str]:
    """`main(argv)` in a forked child that runs as `nobody` when the tests run as root (root
    writes anywhere); its exit code and stderr."""
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: never back into pytest
        code = 99
        try:
            os.close(read)
            signal.alarm(30)  # should the check fail, the run it lets start is cut short
            if os.geteuid() == 0:
                os.setgid(65534)
                os.setuid(65534)
            sys.stderr = open(write, "w", closefd=False)  # noqa: SIM115
            code = main(argv)
            sys.stderr.flush()
        finally:
            os._exit(code)
    os.close(write)
    with open(read) as f:
        err = f.read()
    return os.waitstatus_to_exitcode(os.waitpid(pid, 0)[1]), err


def test_a_read_only_folder_is_bad_input_before_the_run() -> None:
    root = Path(tempfile.mkdtemp())  # not under pytest's tmp_path, which only its owner enters
    try:
        (root / "ro").mkdir()
        root.chmod(0o755)
        (root / "ro").chmod(0o555)
        target = root / "ro" / "s.json"
        assert _as_unprivileged([*RUN, "--json", str(target)]) == (
            2,
            (
                f"biped-sim: error: --json: expected a writable path (got '{target}': "
                "Permission denied)\n"
            ),
        )
        assert _as_unprivileged(["report", "--out", str(root / "ro" / "r")]) == (
            2,
            (
                f"biped-sim: error: --out: expected a writable path (got '{root}/ro/r': "
                "Permission denied)\n"
            ),
        )
        assert list((root / "ro").iterdir()) == []
    finally:
        (root / "ro").chmod(0o755)
        (root / "ro").rmdir()
        root.rmdir()


def test_json_to_stdout_is_the_json_alone(here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`--json -`: standard output holds the JSON and nothing else; the summary line goes to
    standard error, and no file named `-` is made."""
    assert main(["stability", "--kf", "0.1", "--json", "-"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["stable"] is True and err.startswith("pendulum (model): p2 ")
    assert main([*RUN, "--set", "success.settle=false", "--json", "-"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["sim_s"] == pytest.approx(0.05) and json.loads(out)["set"] == {
        "success.settle": False
    }
    assert err.startswith("pendulum / pendulum [success.settle=false]: slope +0.0 deg, ok")
    assert not (here / "-").exists()


@pytest.mark.parametrize("command", ["run", "sweep"])
def test_a_toml_file_not_in_utf8_is_one_line(
    here: Path, no_run: None, capsys: pytest.CaptureFixture[str], command: str
) -> None:
    bad = here / "latin1.toml"
    bad.write_bytes('model = "pendulum"\n# caf\xe9\n'.encode("latin-1"))
    assert error(capsys, [command, str(bad)]) == (
        f"{bad}: expected a UTF-8 text file (byte 0xe9 at offset 24)"
    )


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["report", "--workers", "0"], "--workers: expected at least 1 (got 0)"),
        (["report", "--workers", "-1"], "--workers: expected at least 1 (got -1)"),
        (["sweep", "walks", "--workers", "0"], "--workers: expected at least 1 (got 0)"),
        (["sweep", "gains_pendulum", "--samples", "-1"], "--samples: expected at least 0 (got -1)"),
        (
            ["view", "pendulum", "--seconds", "-1"],
            "--seconds: expected a positive duration (got -1)",
        ),
        (
            ["view", "pendulum", "--seconds", "nan"],
            "--seconds: expected a positive duration (got nan)",
        ),
        (["view", "pendulum", "--seconds", "0"], "--seconds: expected a positive duration (got 0)"),
        (
            ["run", "pendulum", "--seconds", "inf"],
            "--seconds: expected a positive duration (got inf)",
        ),
        (
            ["sweep", "departures", "--set", "seconds=0"],
            "--set: seconds: expected greater than 0 (got 0)",
        ),
        (
            ["sweep", "gains_pendulum", "--page", "R.md", "--marker", "walks"],
            "--page: R.md: expected with a spec that names an analysis",
        ),
        (
            ["sweep", "walks", "--set", "slope=3"],
            "walks.toml does not sweep",
        ),
        (
            ["bench", "--seconds", "1e-9"],
            "--seconds: expected at least one control step, 0.001 s at 1000 Hz (got 1e-09)",
        ),
        (["bench", "--seconds", "inf"], "--seconds: expected a positive duration (got inf)"),
        (["bench", "--repeats", "-2"], "--repeats: expected at least 1 (got -2)"),
        (
            ["run", "pendulum", "--plot", "p.png", "--plot-window", "25,30"],
            (
                "--plot-window: expected START,END in seconds with 0 <= START < END <= 20, the run's "
                "length (got '25,30')"
            ),
        ),
        (
            ["run", "pendulum", "--plot", "p.png", "--plot-window", "2,1"],
            (
                "--plot-window: expected START,END in seconds with 0 <= START < END <= 20, the run's "
                "length (got '2,1')"
            ),
        ),
        (
            ["run", "pendulum", "--seconds", "3", "--plot", "p.png", "--plot-window=-1,nan"],
            (
                "--plot-window: expected START,END in seconds with 0 <= START < END <= 3, the run's "
                "length (got '-1,nan')"
            ),
        ),
        (
            ["run", "flat", "--set", "physics.timestep_s=0.0003"],
            (
                "scenarios/flat.toml: physics.timestep_s: expected the control period (1 ms) "
                "divided by a whole number (got 0.3 ms)"
            ),
        ),
        (
            ["run", "flat", "--set", "physics.cone=banana"],
            "scenarios/flat.toml: physics.cone: expected 'pyramidal' or 'elliptic' (got 'banana')",
        ),
        (
            ["run", "flat", "--set", "hardware.latency_s=0.0007"],
            (
                "scenarios/flat.toml: hardware.latency_s: expected a whole number of physics "
                "steps (0.5 ms) (got 0.7 ms)"
            ),
        ),
        (
            [
                "run",
                "flat",
                "--set",
                "physics.timestep_s=0.001",
                "--set",
                "hardware.latency_s=5e-4",
            ],
            (
                "scenarios/flat.toml: hardware.latency_s: expected a whole number of physics "
                "steps (1 ms) (got 0.5 ms)"
            ),
        ),
        (
            ["run", "pendulum", "--set", "hardware.actuators=geared"],
            (
                "scenarios/pendulum.toml: hardware.actuators: expected 'ideal' for the two-link "
                "model of Fig. 2 (got 'geared')"
            ),
        ),
        (
            ["run", "flat", "--set", "hardware.armature_scale=2.0"],
            (
                "scenarios/flat.toml: hardware.armature_scale: expected only with actuators "
                "'geared' (got 2.0)"
            ),
        ),
        (
            ["run", "flat", "--set", "hardware.load_cell_rate_hz=300"],
            (
                "scenarios/flat.toml: hardware.load_cell_rate_hz: expected the control rate "
                "(1000 Hz) divided by a whole number (got 300 Hz)"
            ),
        ),
        (
            ["run", "flat", "--set", "hardware.actuators=gears"],
            "scenarios/flat.toml: hardware.actuators: expected 'ideal' or 'geared' (got 'gears')",
        ),
        (
            ["run", "pendulum", "--plot-window", "1,2"],
            "--plot-window: 1,2: expected with --plot FILE",
        ),
        (
            ["stability", "--kp", "1e308", "--kd", "1e308", "--kf", "1e308"],
            (
                "controllers/pendulum.toml: balance: expected gains and a force small enough for a "
                "finite polynomial, eqs. (19)-(22) (got kp 1e+308, kd 1e+308, kf 1e+308, force 0,0,0: "
                "p2 -inf, p1 inf, p0 inf)"
            ),
        ),
        (
            ["stability", "--force", "1e308,0,1e308"],
            (
                "controllers/pendulum.toml: balance: expected gains and a force small enough for a "
                "finite polynomial, eqs. (19)-(22) (got kp 10, kd 1, kf 0.14, force 1e+308,0,1e+308: "
                "p2 4.23774, p1 -inf, p0 inf)"
            ),
        ),
    ],
    ids=lambda v: " ".join(v)[:50] if isinstance(v, list) else None,
)
def test_numbers_out_of_range_are_one_line_before_any_work(
    here: Path, no_run: None, capsys: pytest.CaptureFixture[str], argv: list[str], expected: str
) -> None:
    assert error(capsys, argv).endswith(expected)
    assert sorted(p.name for p in here.iterdir()) == ["R.md", "adir", "afile", "latin1.md"]


def test_huge_but_finite_gains_get_a_finite_answer(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["stability", "--kp", "1e300", "--kd", "1e300", "--kf", "1e300"]) == 0
    assert "UNSTABLE" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, expected",
    [
        (
            ["run", "pendulum", "--seconds", "x"],
            (
                "biped-sim run: error: argument --seconds: invalid float value: 'x' "
                "(see biped-sim run --help)"
            ),
        ),
        (
            ["bench", "--repeats", "1.5"],
            (
                "biped-sim bench: error: argument --repeats: invalid int value: '1.5' "
                "(see biped-sim bench --help)"
            ),
        ),
        (
            ["run", "pendulum", "--wat"],
            "biped-sim: error: unrecognized arguments: --wat (see biped-sim --help)",
        ),
    ],
)
def test_argparse_errors_are_one_line_too(
    capsys: pytest.CaptureFixture[str], argv: list[str], expected: str
) -> None:
    with pytest.raises(SystemExit) as caught:
        main(argv)
    assert caught.value.code == 2 and capsys.readouterr() == ("", expected + "\n")


LONG_SWEEP = """
scenario = "pendulum"
seconds = 60.0
[set]
"success.settle" = false
[grid]
"balance.kp" = [5.0, 10.0, 15.0]
"balance.kf" = [0.1, 0.14]
"""


def _children(pid: int) -> list[int]:
    """The processes whose parent is `pid` (from /proc: Linux)."""
    out = []
    for entry in Path("/proc").iterdir():
        try:
            if entry.name.isdigit() and _stat(int(entry.name))[1] == str(pid):
                out.append(int(entry.name))
        except OSError:
            pass
    return out


def _stat(pid: int) -> list[str]:
    """State and parent of `pid` and the rest of /proc/PID/stat after the command's name."""
    return (Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()


def _alive(pid: int) -> bool:
    try:
        return _stat(pid)[0] != "Z"
    except OSError:
        return False


def _start_sweep(tmp_path: Path, *flags: str) -> tuple[subprocess.Popen[str], list[int]]:
    """A sweep of six 60 s runs on two workers (`flags`), once its first row is written; and its
    child processes."""
    (tmp_path / "long.toml").write_text(LONG_SWEEP)
    proc = subprocess.Popen(
        [sys.executable, "-m", "biped_sim.cli", "sweep", "long.toml", *flags, "--quiet"],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, as a terminal's foreground job
    )
    results, start = tmp_path / "out" / "long.csv", time.monotonic()
    while not (results.exists() and results.read_text().count("\n") >= 2):
        assert proc.poll() is None and time.monotonic() - start < 120, proc.stderr
        time.sleep(0.05)
    return proc, _children(proc.pid)


def _interrupt(proc: subprocess.Popen[str], tmp_path: Path) -> None:
    """Ctrl-C to the whole foreground group, pressed five times as the impatient do: one line,
    exit 130, and the rows it counts are in the results file."""
    for _ in range(5):
        os.killpg(proc.pid, signal.SIGINT)  # a zombie still in its group: no error
        time.sleep(0.01)
    out, err = proc.communicate(timeout=60)
    match = re.fullmatch(
        r"biped-sim: interrupted: (\d) of 6 runs written to out/long.csv "
        r"\(the same command resumes\)\n",
        err,
    )
    assert proc.returncode == 130 and out == "" and match, err
    rows = (tmp_path / "out" / "long.csv").read_text().count("\n") - 1
    assert rows == int(match[1]) and 1 <= rows < 6


@pytest.mark.slow
def test_ctrl_c_on_a_sweep_is_one_line_exit_130_and_ends_the_workers(tmp_path: Path) -> None:
    proc, workers = _start_sweep(tmp_path, "--workers", "2")
    try:
        assert len(workers) == 2
        _interrupt(proc, tmp_path)
        assert not any(_alive(pid) for pid in workers)
    finally:
        for pid in [proc.pid, *workers]:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)


@pytest.mark.slow
def test_ctrl_c_on_a_dask_sweep_is_one_line_exit_130_and_cancels_its_jobs(tmp_path: Path) -> None:
    """On a cluster the workers are the cluster's: the sweep starts no process, and Ctrl-C
    leaves the scheduler none of its jobs."""
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=2, dashboard_address=None) as cluster:
        proc, children = _start_sweep(tmp_path, "--scheduler", cluster.scheduler_address)
        try:
            assert children == []
            _interrupt(proc, tmp_path)
            start = time.monotonic()
            while cluster.scheduler.tasks and time.monotonic() - start < 10:
                time.sleep(0.1)
            assert not cluster.scheduler.tasks
        finally:
            if _alive(proc.pid):
                os.kill(proc.pid, signal.SIGKILL)


@pytest.mark.slow
def test_a_killed_sweep_leaves_no_worker_running(tmp_path: Path) -> None:
    """SIGKILL gives the parent no chance to stop its pool: each worker sees its parent gone
    within PARENT_POLL_S and ends itself."""
    proc, workers = _start_sweep(tmp_path, "--workers", "2")
    try:
        assert len(workers) == 2
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
        start = time.monotonic()
        while any(_alive(pid) for pid in workers) and time.monotonic() - start < 10 * PARENT_POLL_S:
            time.sleep(0.1)
        assert not any(_alive(pid) for pid in workers)
    finally:
        for pid in workers:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)
        proc.communicate(timeout=10)
