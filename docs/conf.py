"""Sphinx configuration: Markdown pages (myst-parser), the furo theme, the CLI reference from the
argparse parser (sphinx-argparse), the API from docstrings (autodoc), the settings reference
from the typed settings (`_ext/settings_reference.py`), and the tutorial's scripts
(`tutorial_src/`) executed by sphinx-gallery, an error in one failing the build. Built with
warnings as errors:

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
    "series_reference",
    "figure_gallery",
    "env_card",
    "sphinx_gallery.gen_gallery",
]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "tutorial_src"]
sphinx_gallery_conf = {
    "examples_dirs": "tutorial_src",
    "gallery_dirs": "tutorial",  # generated: not in git
    "filename_pattern": "/plot_",  # every script is run
    "abort_on_example_error": True,
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "show_memory": False,
    "show_signature": False,
    "write_computation_times": False,
}
myst_heading_anchors = 4
myst_enable_extensions = ["dollarmath", "colon_fence"]

html_theme = "furo"
html_title = "biped_sim"
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_inherit_docstrings = False  # gymnasium's docstrings are not this site's
nitpicky = False
