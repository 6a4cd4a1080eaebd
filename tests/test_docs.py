"""The front door and the docs site: the README's size and citation, the links between pages,
one home page per generated table, no issue numbers outside the history page, a meaning for every
setting, and the licence and citation files."""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pages
import pytest

from biped_sim.cli import main, parser
from biped_sim.control.registry import REGISTRY
from biped_sim.errors import ConfigError
from biped_sim.markers import home
from biped_sim.scenario import Scenario
from biped_sim.settings_reference import keys

ROOT = pages.ROOT
TITLE = "Biped balance control based on the feedback of ground reaction forces with gravity compensation"
HISTORY = [pages.DOCS / "development.md", *(pages.DOCS / "notes").glob("*.md")]
ISSUE = re.compile(r"\bissues? \d+", re.IGNORECASE)  # this project's; an upstream one is "#N"


def test_the_readme_is_read_in_five_minutes() -> None:
    text = pages.README.read_text()
    assert len(text.splitlines()) <= 150 and len(text.split()) <= 1200
    assert TITLE in " ".join(text.split()) and "Ito et al." in text
    assert len(re.findall(r"^```bash\n", text, re.MULTILINE)) >= 4  # set-up and three tasks


@pytest.mark.parametrize("page", pages.pages(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_and_image_is_there(page: Path) -> None:
    """The README's links (which Sphinx does not check) and every page's, to files."""
    for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text()):
        generated = target.startswith("tutorial/")  # the tutorial's pages, made by the build
        if "://" not in target and not generated:
            assert (page.parent / target).exists(), f"{page.name}: {target}"


def test_every_generated_table_has_one_home_page() -> None:
    found: dict[str, list[str]] = {}
    for page in pages.pages():
        text = page.read_text()
        for name in re.findall(r"<!-- ([\w-]+):start -->", text):
            assert text.count(f"<!-- {name}:end -->") == 1, (page, name)
            found.setdefault(name, []).append(str(page.relative_to(ROOT)))
    assert len(found) >= 28
    assert {n: p for n, p in found.items() if len(p) != 1 or not p[0].startswith("docs/")} == {}


def _help_texts() -> list[str]:
    top = parser()
    subs = next(a for a in top._actions if a.choices and isinstance(a.choices, dict))
    return [top.format_help(), *(p.format_help() for p in subs.choices.values())]


def test_no_issue_numbers_outside_the_history_page() -> None:
    files = [
        *[p for p in pages.pages() if p not in HISTORY],
        *(ROOT / "src" / "biped_sim").rglob("*.py"),
        *(ROOT / "src" / "biped_sim").rglob("*.toml"),
    ]
    for path in files:
        assert not ISSUE.search(path.read_text()), path
    for text in _help_texts():
        assert not ISSUE.search(text)


def test_every_setting_has_a_meaning_and_every_controller_type_a_section() -> None:
    schemas = {"scenario": Scenario} | {k: e.schema for k, e in REGISTRY.items()}
    for name, schema in schemas.items():
        rows = keys(schema)
        assert rows and all(r.meaning for r in rows), [
            (name, r.name) for r in rows if not r.meaning
        ]
    reference = (pages.DOCS / "reference" / "settings.md").read_text()
    for name in schemas:
        assert f"{{settings-reference}} {name}\n" in reference, name


def test_every_figure_has_the_command_that_makes_it() -> None:
    """The gallery's rule (`docs/_ext/figure_gallery.py`): under each figure a caption whose
    command names its file, writes a folder of figures, or is the script that makes it."""
    sys.path.insert(0, str(pages.DOCS / "_ext"))
    from figures import figures

    found = figures(pages.DOCS)
    assert len(found) >= 25
    for f in found:
        c = f.command or ""
        assert f.image.name in c or "--figures" in c or c.startswith("bash docs/"), f


@pytest.mark.slow
def test_the_landing_pages_first_run_prints_its_line(capsys: pytest.CaptureFixture[str]) -> None:
    """The quickstart's line, as `biped-sim run uphill_5deg` prints it, its timings aside."""
    assert main(["run", "uphill_5deg", "--quiet"]) == 0
    untimed = re.compile(r" simulated in [\d.]+ s( \(after [\d.]+ s compiling\))?")
    printed = untimed.sub("", capsys.readouterr().out.strip())
    assert untimed.sub("", pages.block("quickstart-line").split("\n")[1]) == printed


def test_the_licence_and_the_citation() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "MIT" and (ROOT / "LICENSE").read_text().startswith("MIT License")
    assert project["readme"] == "README.md"
    citation = (ROOT / "CITATION.cff").read_text()
    assert "cff-version:" in citation and TITLE in citation


def test_the_help_of_every_subcommand_prints() -> None:
    for command in ("run", "sweep", "frontier", "bench", "report", "view", "stability", "rerun"):
        done = subprocess.run(
            [sys.executable, "-m", "biped_sim.cli", command, "--help"],
            capture_output=True,
            text=True,
            check=False,
        )
        assert done.returncode == 0 and command in done.stdout


def test_page_alone_writes_a_table_to_its_home_page(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--page` without FILE finds the page under ./docs that holds the markers, and says so in
    one line (exit 2, before any run) where there is none."""
    assert home("walks", pages.DOCS) == pages.DOCS / "results" / "walking.md"
    monkeypatch.chdir(tmp_path)
    assert main(["sweep", "walks", "--page", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert (
        len(err) == 1
        and "--page: expected one page under 'docs' holding <!-- walks:start" in err[0]
    )
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "a.md").write_text("<!-- walks:start -->\n<!-- walks:end -->\n")
    (tmp_path / "docs" / "b.md").write_text("<!-- walks:start -->\n<!-- walks:end -->\n")
    with pytest.raises(ConfigError, match="found docs/a.md, docs/b.md"):
        home("walks", Path("docs"))


def test_each_headline_result_is_its_pages() -> None:
    """Every number of a headline result in the README stands on the page it links to, where
    the tests hold it."""
    text = pages.README.read_text()
    shown = text.split("## What it shows", 1)[1].split("\n\n", 2)[1]
    bullets = [b for b in shown.splitlines() if b.startswith("- ")]
    assert len(bullets) == 7
    for bullet in bullets:
        link = re.findall(r"\]\((docs/[^)#]+)\)", bullet)[0]
        page = " ".join((ROOT / link).read_text().split())
        claim = bullet.split("([", 1)[0]
        for number in re.findall(r"\d+(?:\.\d+)?", claim):
            assert re.search(rf"(?<![\d.]){re.escape(number)}(?![\d])", page), (number, link)
