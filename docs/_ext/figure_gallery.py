r"""The `figure-gallery` directive: every figure the site's pages show, each with its page and the
command that makes it, found when the docs are built.

A figure's command stands in the italic caption right under the image (`*\`biped-sim ...\`:
what it shows.*`): the caption's first code span starting `biped-sim `, `python ` or `bash `.
`tests/test_docs.py` fails where a figure has none, or one that does not name its file (a
`--figures DIR` command writes every figure of its tables).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, NamedTuple

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective

IMAGE = re.compile(r"^!\[([^\]]*)\]\(([^)\s]+)\)$", re.MULTILINE)
COMMAND = re.compile(r"`((?:biped-sim|python|bash) [^`]+)`")
SKIP = ("_build", "tutorial", "tutorial_src", "notes")


class Figure(NamedTuple):
    page: Path  # relative to the docs folder
    image: Path  # relative to the docs folder
    alt: str
    command: str | None


def _command(text: str, end: int, image: Path) -> str | None:
    """The command of the caption after `image`'s line ending at `end`: the first that names
    the image's file (or writes a folder of figures), else the first (None: no caption, or no
    command in it)."""
    caption = text[end:].lstrip("\n").split("\n\n", 1)[0]
    found = [" ".join(c.split()) for c in COMMAND.findall(caption)] if caption[:1] == "*" else []
    named = [c for c in found if image.name in c or "--figures" in c]
    return (named or found or [None])[0]


def figures(docs: Path) -> list[Figure]:
    """Every image of the pages under `docs` (the tutorial's and the notes' aside), in page order."""
    found = []
    for page in sorted(docs.rglob("*.md")):
        if any(part in SKIP for part in page.relative_to(docs).parts):
            continue
        text = page.read_text()
        for m in IMAGE.finditer(text):
            image = (page.parent / m.group(2)).resolve().relative_to(docs.resolve())
            command = _command(text, m.end(), image)
            found.append(Figure(page.relative_to(docs), image, m.group(1), command))
    return found


class FigureGallery(SphinxDirective):
    """A section per figure: the image, what it shows and its page, and its command."""

    def run(self) -> list[nodes.Node]:
        docs = Path(self.env.srcdir)
        here = Path(self.env.docname).parent
        lines: list[str] = []
        for f in figures(docs):
            rel = Path("/".join([".."] * len(here.parts))) if here.parts else Path()
            lines += [
                f"### {f.alt}",
                "",
                f"![{f.alt}]({(rel / f.image).as_posix()})",
                "",
                f"On [{f.page.stem}]({(rel / f.page).as_posix()}); made by `{f.command}`."
                if f.command
                else f"On [{f.page.stem}]({(rel / f.page).as_posix()}).",
                "",
            ]
        container = nodes.container()
        self.state.nested_parse(StringList(lines, source="figure-gallery"), 0, container)
        return container.children


def setup(app: Any) -> dict[str, Any]:
    app.add_directive("figure-gallery", FigureGallery)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
