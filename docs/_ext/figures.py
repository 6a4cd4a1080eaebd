"""Every figure the site's pages show, with the command that makes it: what the gallery lists
(`figure_gallery.py`) and `tests/test_docs.py` holds. Plain Python (no Sphinx), so that the test
runs without the docs extra.

A figure's command stands in the italic caption right under the image: the caption's first code
span starting `biped-sim `, `python ` or `bash ` that names the image's file (or writes a folder
of figures), else its first.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import NamedTuple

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
