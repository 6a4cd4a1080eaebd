"""The `series-reference` directive: a table of a robot's recorded series, or of a shipped
controller type's probes, with their meanings (`biped_sim.series_reference`), made when the docs
are built.

    ```{series-reference} robot biped
    ```
    ```{series-reference} controller walk
    ```
"""

from __future__ import annotations

from typing import Any

from docutils import nodes
from markdown_nodes import cell, parsed
from sphinx.util.docutils import SphinxDirective


class SeriesReference(SphinxDirective):
    """A Markdown table of series: a robot's (every run's and its truth), or a controller's."""

    required_arguments = 2

    def run(self) -> list[nodes.Node]:
        from biped_sim.robots import ROBOTS
        from biped_sim.series_reference import controller_series, robot_series, shipped_types

        kind, name = self.arguments
        if kind == "robot" and name in ROBOTS:
            rows = robot_series(name)
        elif kind == "controller" and name in shipped_types():
            rows = controller_series(name)
        else:
            raise self.error(
                f"series-reference: expected robot {'|'.join(ROBOTS)} or controller "
                f"{'|'.join(shipped_types())} (got {kind} {name})"
            )
        lines = ["| series | meaning |", "|---|---|"]
        lines += [f"| `{key}` | {cell(meaning)} |" for key, meaning in rows.items()]
        return parsed(self, lines, f"series-reference {name}")


def setup(app: Any) -> dict[str, Any]:
    app.add_directive("series-reference", SeriesReference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
