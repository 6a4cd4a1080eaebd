"""The documented text the tests hold numbers from: the README and the docs pages, and each
generated table's home page (`markers.home`)."""

from __future__ import annotations

import re
from pathlib import Path

from biped_sim.markers import home

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
DOCS = ROOT / "docs"


def pages() -> list[Path]:
    """The README and every page of the docs site."""
    return [README, *sorted(p for p in DOCS.rglob("*.md") if "_build" not in p.parts)]


def text() -> str:
    """Every page's text, one after another (a heading or a phrase is found in whichever holds it)."""
    return "\n".join(p.read_text() for p in pages())


def page_of(marker: str) -> Path:
    """The page that holds `marker`'s table."""
    return home(marker, DOCS)


def block(marker: str) -> str:
    """The text between `marker`'s markers, on its page (as its command writes it)."""
    pattern = rf"<!-- {re.escape(marker)}:start -->\n(.*?)\n<!-- {re.escape(marker)}:end -->"
    found = re.search(pattern, page_of(marker).read_text(), re.DOTALL)
    assert found, f"no {marker} markers"
    return found.group(1)
