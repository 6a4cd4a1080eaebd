"""The results pages as claims: each at most 1,500 words, and every number its prose states
stands in a generated table of the same page (between `<!-- name:start -->` and
`<!-- name:end -->`, which its command writes and the tests hold), so the prose cannot keep a
number the table has moved from.

Not prose: code (fenced or inline, where settings and commands are written), math, HTML
comments, link targets and image paths, and a reference by number (eq. (1), claim 3, Fig. 5)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pages
import pytest

RESULTS = pages.DOCS / "results"
HELD = sorted(RESULTS.glob("*.md"))
"""Every results page (a data page of tables, the frontier's cells, is a reference page)."""
STATED = sorted(
    [*pages.DOCS.glob("guide/*.md"), *pages.DOCS.glob("reference/*.md")]
    + [*pages.DOCS.glob("model/*.md")]
    + [pages.DOCS / n for n in ("index.md", "gallery.md", "install.md", "reproducibility.md")]
)
"""The other user pages held to the numbers rule, without the word limit: every guide,
reference and model page, the landing page, the gallery, install and reproducibility."""
WORDS = 1500
GENERATED = re.compile(r"<!-- ([\w-]+):start -->\n(.*?)\n<!-- \1:end -->", re.DOTALL)
NOT_PROSE = [
    re.compile(r"^(`{3,}|:{3,}).*?^\1\s*$", re.DOTALL | re.MULTILINE),  # fenced blocks
    re.compile(r"`[^`\n]+`"),
    re.compile(r"\$\$.*?\$\$|\$[^$\n]+\$", re.DOTALL),
    re.compile(r"<!--.*?-->", re.DOTALL),
    re.compile(r"\]\([^)]*\)"),  # link targets
    re.compile(r"^\(.*\)=$", re.MULTILINE),  # MyST targets
]
NUMBER = re.compile(r"(?<![\w.])\d+(?:[.,]\d+)*")
REFERENCE = re.compile(
    r"\b(?:eqs?\.|equations?|claims?|figs?\.|figures?|tables?|sections?)\s*\(?(\d+)\)?"
    r"(?:\s*(?:,|and|to|-)\s*\(?\d+\)?)*",
    re.IGNORECASE,
)


def prose(text: str) -> str:
    """`text` without its generated blocks, code, math, comments, link targets and references."""
    text = GENERATED.sub("", text)
    for pattern in NOT_PROSE:
        text = pattern.sub(" ", text)
    return REFERENCE.sub(" ", text)


def stated(text: str) -> set[str]:
    """The numbers `text` states (a thousands comma dropped, a trailing `.0` kept)."""
    return {
        n.replace(",", "") if re.fullmatch(r"\d{1,3}(,\d{3})+", n) else n
        for n in NUMBER.findall(text)
    }


def unheld(page: Path) -> list[str]:
    """The numbers of `page`'s prose that none of its generated tables states."""
    text = page.read_text()
    held = set().union(*(stated(m.group(2)) for m in GENERATED.finditer(text)))
    return sorted(stated(prose(text)) - held, key=lambda n: (len(n), n))


def test_the_rule_reads_prose_only() -> None:
    page = (
        "Walks 3.15 m (eq. (1), claims 3 and 5, `kp = 40`, [a](b2.md)) in 1,041 s.\n"
        "```bash\nbiped-sim run flat --seconds 60\n```\n"
        "<!-- t:start -->\n| 3.15 | 1041 |\n<!-- t:end -->\n"
    )
    assert stated(prose(page)) == {"3.15", "1041"}
    assert stated(prose(page.replace("3.15 m", "3.18 m"))) - stated("| 3.15 | 1041 |") == {"3.18"}


@pytest.mark.parametrize("page", HELD, ids=lambda p: p.name)
def test_a_results_page_is_concise(page: Path) -> None:
    assert len(page.read_text().split()) <= WORDS


@pytest.mark.parametrize("page", HELD + STATED, ids=lambda p: p.name)
def test_every_number_of_the_prose_is_in_a_table(page: Path) -> None:
    assert unheld(page) == []


def constants() -> dict[str, list[object]]:
    """The package's module-level constants (`NAME = literal`), each name's values."""
    found: dict[str, list[object]] = {}
    for path in (pages.ROOT / "src" / "biped_sim").rglob("*.py"):
        for node in ast.parse(path.read_text()).body:
            targets = node.targets if isinstance(node, ast.Assign) else []
            for target in targets:
                if isinstance(target, ast.Name) and target.id.isupper():
                    try:
                        found.setdefault(target.id, []).append(ast.literal_eval(node.value))
                    except ValueError:
                        pass
    return found


CONSTANT = re.compile(r"`(?:[\w.]+\.)?([A-Z][A-Z0-9_]+) = ([^`]+)`")


def test_a_constant_a_page_quotes_is_the_codes() -> None:
    """`FALLEN_RAD = 0.6` on a page is the value in the code, so a quoted threshold cannot drift."""
    known, quoted = constants(), 0
    for page in pages.pages():
        for name, value in CONSTANT.findall(page.read_text()):
            if name in known:
                quoted += 1
                assert ast.literal_eval(value) in known[name], (page.name, name, value)
    assert quoted >= 5
