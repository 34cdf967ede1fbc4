"""Sphinx configuration of the granflow documentation site (docs/pipeline.md §9).

Build: ``python -m sphinx -W --keep-going -b html docs docs/_build/html`` from the repository root.
The tutorials (docs/tutorials/*.md, MyST-NB notebooks) are executed at every build; a failing cell,
a broken cross-reference or a missing API entry fails it (``-W``).
"""

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# the checkout's package, not an installed copy of another checkout
sys.path.insert(0, str(ROOT / "src"))
os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT / "src"), os.environ.get("PYTHONPATH")]))

import granflow  # noqa: E402

project = "granflow"
author = "granflow developers"
release = version = granflow.__version__
copyright = "granflow developers, MIT licence"

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
]
exclude_patterns = ["_build", "_templates", "**/.ipynb_checkpoints", "jupyter_execute"]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb"}
root_doc = "index"

# MyST: GitHub-style heading anchors, so that the links of docs/*.md (physics.md#43-...) resolve here too
myst_heading_anchors = 4
myst_enable_extensions = ["dollarmath", "colon_fence"]

# MyST-NB: execute every tutorial at every build; an error in a cell fails the build
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_timeout = 600
nb_merge_streams = True
nb_render_markdown_format = "myst"

# API reference: autosummary pages generated from the numpy docstrings
autosummary_generate = True
autodoc_default_options = {"members": False}
numpydoc_show_class_members = False
numpydoc_xref_param_type = False

html_theme = "furo"
html_title = f"granflow {release}"
