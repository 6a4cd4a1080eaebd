"""Sphinx configuration: Markdown pages (myst-parser), the furo theme, the CLI reference from the
argparse parser (sphinx-argparse), the API from docstrings (autodoc) and the settings reference
from the typed settings (`_ext/settings_reference.py`). Built with warnings as errors:

    python -m sphinx -W --keep-going -b html docs docs/_build/html
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent / "_ext"))

project = "biped_sim"
author = "The biped_sim developers"
copyright = "2026, The biped_sim developers"  # noqa: A001 (Sphinx's name)

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinxarg.ext",
    "settings_reference",
]
source_suffix = {".md": "markdown"}
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store"]
myst_heading_anchors = 4
myst_enable_extensions = ["dollarmath", "colon_fence"]

html_theme = "furo"
html_title = "biped_sim"
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_inherit_docstrings = False  # gymnasium's docstrings are not this site's
nitpicky = False
