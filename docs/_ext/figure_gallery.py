r"""The `figure-gallery` directive: a section per figure of the site's pages (`figures.py`),
its image, its page and the command that makes it, made when the docs are built."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from docutils import nodes
from figures import figures
from markdown_nodes import parsed
from sphinx.util.docutils import SphinxDirective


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
        return parsed(self, lines, "figure-gallery")


def setup(app: Any) -> dict[str, Any]:
    app.add_directive("figure-gallery", FigureGallery)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
