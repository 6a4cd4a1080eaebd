"""The `settings-reference` directive: a table of every key of the scenario's settings or of a
controller type's (`biped_sim.settings_reference.keys`), made when the docs are built.

    ```{settings-reference} scenario
    ```
    ```{settings-reference} walk
    ```
"""

from __future__ import annotations

from typing import Any

from docutils import nodes
from markdown_nodes import cell, parsed
from sphinx.util.docutils import SphinxDirective


class SettingsReference(SphinxDirective):
    """A Markdown table of a schema's keys: the scenario's, or a registered controller type's."""

    required_arguments = 1

    def run(self) -> list[nodes.Node]:
        from biped_sim.control.registry import REGISTRY
        from biped_sim.scenario import Scenario
        from biped_sim.settings_reference import keys

        name = self.arguments[0]
        schemas: dict[str, Any] = {"scenario": Scenario} | {
            k: e.schema for k, e in REGISTRY.items()
        }
        if name not in schemas:
            raise self.error(f"settings-reference: expected one of {', '.join(schemas)}")
        lines = ["| key | type | default | bounds | meaning |", "|---|---|---|---|---|"]
        for key in keys(schemas[name]):
            cells = [f"`{key.name}`", key.type, key.default, key.bounds, key.meaning]
            lines.append("| " + " | ".join(cell(c) for c in cells) + " |")
        return parsed(self, lines, f"settings-reference {name}")


def setup(app: Any) -> dict[str, Any]:
    app.add_directive("settings-reference", SettingsReference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
