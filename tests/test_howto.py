"""The how-to pages (docs/guide/add_*.md, faq.md) as they are written: their Python and TOML run,
their commands parse, the errors and names they show are the code's."""

from __future__ import annotations

import dataclasses
import re
import runpy
import shlex
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pages
import pytest
import test_series_reference

import biped_sim
from biped_sim import display, jit
from biped_sim.cli import main, parser
from biped_sim.robots import ROBOTS, RobotKind, robot_judge
from biped_sim.show import rerun_viewer
from biped_sim.sim import run
from biped_sim.sim.plant import Plant

GUIDE = pages.DOCS / "guide"
HOWTO = [GUIDE / f"{name}.md" for name in ("add_robot", "add_scenario", "add_controller", "faq")]


def blocks(page: Path, language: str) -> list[str]:
    """The page's fenced blocks of `language`, in order, as written there."""
    return re.findall(rf"^```{language}\n(.*?)^```", page.read_text(), re.MULTILINE | re.DOTALL)


def commands(block: str) -> list[tuple[list[str], str]]:
    """Each `biped-sim` line of a bash block: its arguments and its comment."""
    lines = [line.partition("#") for line in block.splitlines() if line.startswith("biped-sim ")]
    return [(shlex.split(cmd)[1:], comment) for cmd, _, comment in lines]


def table_column(page: Path, heading: str) -> list[str]:
    """The first column's code of the table under `heading` on `page`."""
    section = page.read_text().split(f"## {heading}\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"^\| `([^`]+)` \|", section, re.MULTILINE)


@pytest.mark.parametrize("page", HOWTO, ids=lambda p: p.name)
def test_every_command_on_the_page_parses(page: Path) -> None:
    """Every `biped-sim` command a page writes, in its blocks and its code spans, is one the
    parser takes (a bare `biped-sim SUBCOMMAND` names one it has)."""
    text = page.read_text()
    spans = re.findall(r"`(?:[^`]*? )?(biped-sim [^`]+)`", text)
    written = [shlex.split(s)[1:] for s in spans] + [
        argv for block in blocks(page, "bash") for argv, _ in commands(block)
    ]
    assert written
    subcommands = next(a.choices for a in parser()._actions if isinstance(a.choices, dict))
    for argv in written:
        assert argv[0] in subcommands, argv
        if len(argv) > 1:
            parser().parse_args(argv)  # exits 2 on a flag the parser lacks


def test_the_robot_pages_judge_is_a_judge(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The page's judge, put in the two-link model's place, judges its run and prints its line;
    its registration builds; its tables name the plant's attributes and the folders' files."""
    page = GUIDE / "add_robot.md"
    judge, registration = blocks(page, "python")
    (tmp_path / "howto_judge.py").write_text(judge)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setitem(
        ROBOTS, "pendulum", dataclasses.replace(ROBOTS["pendulum"], judge="howto_judge")
    )
    robot_judge.cache_clear()
    try:
        summary = biped_sim.simulate(biped_sim.load_scenario("pendulum", seconds=0.05)).summary
        assert main(["run", "pendulum", "--seconds", "0.05", "--quiet"]) == 0
        test_series_reference.test_every_summary_field_has_a_doc_comment(type(summary))
    finally:
        robot_judge.cache_clear()
        sys.modules.pop("howto_judge", None)
    assert type(summary).__name__ == "MySummary" and summary.peak_torque_nm >= 0.0
    assert "peak torque" in capsys.readouterr().out
    names: dict[str, Any] = {}
    exec(registration, names)  # noqa: S102 (the page's own code)
    assert isinstance(names["hopper"], RobotKind)
    defined = set(Plant.__annotations__) | set(dir(Plant))
    assert set(table_column(page, "The plant")) <= defined
    for name in ROBOTS:
        files = [f.replace("<name>", name) for f in table_column(page, "The folder")]
        assert all((pages.ROOT / "src/biped_sim/robots" / name / f).is_file() for f in files)
    reference = (pages.DOCS / "reference" / "results.md").read_text()
    assert all(f"{{series-reference}} robot {name}\n" in reference for name in ROBOTS)


def test_the_scenario_pages_file_runs_as_its_commands_say(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Its file meets its criterion; its commands run it (exit 0 or 1, never bad input)."""
    page = GUIDE / "add_scenario.md"
    (scenario,) = blocks(page, "toml")
    (tmp_path / "pushed.toml").write_text(scenario)
    monkeypatch.chdir(tmp_path)
    assert main(["run", "pushed.toml", "--quiet"]) == 0
    for argv, _ in commands(blocks(page, "bash")[0]):
        assert main([*argv, "--quiet"]) in (0, 1), argv


def test_the_scenario_pages_bad_keys_give_its_errors(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Each row of its table: the key set so (in the file, or by the command), its line, exit 2."""
    page = GUIDE / "add_scenario.md"
    (scenario,) = blocks(page, "toml")
    section = page.read_text().split("## Bad keys\n", 1)[1].split("\n## ", 1)[0]
    rows = re.findall(r"^\| `([^`]+)` \| `([^`]+)` \|$", section, re.MULTILINE)
    assert len(rows) == 5
    monkeypatch.chdir(tmp_path)
    for said, error in rows:
        argv = ["run", "pushed.toml", "--quiet"]
        text = scenario
        if said.startswith("--"):
            argv += shlex.split(said.replace("--set ", "--set="))
        else:
            key = said.split(" = ")[0]
            found = re.search(rf"^{key} = .*$", text, re.MULTILINE)
            text = text.replace(found.group(0), said) if found else f"{said}\n{text}"
        (tmp_path / "pushed.toml").write_text(text)
        assert main(argv) == 2, said
        assert capsys.readouterr().err.strip() == f"biped-sim: error: {error}"


@pytest.fixture
def controller_files(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """The controller page's class (`posture.py`) and file (`posture.toml`), in the current
    folder as the page has them."""
    page = GUIDE / "add_controller.md"
    (tmp_path / "posture.py").write_text(blocks(page, "python")[0])
    (tmp_path / "posture.toml").write_text(blocks(page, "toml")[0])
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    yield tmp_path
    sys.modules.pop("posture", None)


def test_the_controller_pages_python_runs_as_it_says(
    controller_files: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The object runs and prints what its comment says; the type of its own registers, loads
    its file (the one the comment describes) and runs."""
    page = GUIDE / "add_controller.md"
    _, use, typed = blocks(page, "python")
    exec(use, {})  # noqa: S102 (the page's own code)
    said = use.rsplit("# ", 1)[1].strip()
    assert capsys.readouterr().out.strip() == said
    stiff = typed.split('load_controller("stiff.toml")  # ', 1)[1].split("\n", 1)[0]
    (controller_files / "stiff.toml").write_text(stiff.replace(", ", "\n") + "\n")
    (controller_files / "typed.py").write_text(typed)
    try:
        names = runpy.run_path(str(controller_files / "typed.py"))
    finally:
        biped_sim.REGISTRY.pop("posture", None)
    assert names["settings"].kp == 30.0 and names["result"].outcome == "ok"


def test_the_controller_pages_commands_exit_as_they_say(controller_files: Path) -> None:
    """Its runs exit as their comments say; its sweep runs both controllers and draws them."""
    page = GUIDE / "add_controller.md"
    runs, sweep = blocks(page, "bash")
    for argv, comment in commands(runs):
        said = re.search(r"exit (\d)", comment)
        assert said and main([*argv, "--quiet"]) == int(said.group(1)), argv
    (controller_files / "mine_vs_paper.toml").write_text(blocks(page, "toml")[1])
    ((argv, _),) = commands(sweep)
    assert main([*argv, "--workers", "1", "--quiet"]) == 0
    rows = (controller_files / "out" / "mine_vs_paper.csv").read_text().splitlines()
    assert len(rows) == 5 and sum(",posture.toml," in r for r in rows) == 2
    assert (controller_files / "compare.png").stat().st_size > 0


def test_the_faq_names_what_the_code_does() -> None:
    """Its outcomes, exit codes, cache, messages and addresses are the code's."""
    text = (GUIDE / "faq.md").read_text()
    outcomes = text.split('## What "fell"', 1)[1].split("\n## ", 1)[0]
    assert set(re.findall(r"^- `(\w+)`:", outcomes, re.MULTILINE)) == set(run.OUTCOMES)
    codes = re.findall(r"^\| `(\d+)` \|", text, re.MULTILINE)
    assert codes == ["0", "1", "2", "130"]
    assert all(re.search(rf"\b{c} ", biped_sim.cli.__doc__ or "") for c in codes)
    assert f"`{run.COMPILING}`" in " ".join(text.split())
    assert jit.SHIPPED == pages.ROOT / "src" / "biped_sim" / "_compiled"
    assert "`src/biped_sim/_compiled/`" in text and f"`{jit.CACHE_ENV}`" in text
    assert "apt-get install libosmesa6" in display.INSTALL_HINT and "libosmesa6" in text
    assert rerun_viewer.HOST == "127.0.0.1" and f"`{rerun_viewer.HOST}`" in text
    assert (
        f"`{rerun_viewer.WEB_PORT}` by default" in text and f"on `{rerun_viewer.GRPC_PORT}`" in text
    )
