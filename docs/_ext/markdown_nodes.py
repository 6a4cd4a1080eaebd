"""What the site's directives share: Markdown lines parsed into the page where the directive
stands, and a table cell's text escaped."""

from __future__ import annotations

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective


def cell(text: str) -> str:
    """`text` as a Markdown table cell: its pipes escaped, an empty one a space."""
    return text.replace("|", "\\|") or " "


def parsed(directive: SphinxDirective, lines: list[str], source: str) -> list[nodes.Node]:
    """`lines` of Markdown parsed as the directive's own content."""
    container = nodes.container()
    directive.state.nested_parse(StringList(lines, source=source), 0, container)
    return container.children
