"""Sphinx configuration: the reference pages of the config keys and of the artifacts are
generated from the one config contract and the stage registry before the build, and the
tutorial page from the notebook, executed (rpr3alg.docs)."""
import importlib.util
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))

from rpr3alg import __version__  # noqa: E402
from rpr3alg.docs import write_reference_pages, write_tutorial_page  # noqa: E402

project = "rpr3alg"
author = "The rpr3alg developers"
copyright = "2026, The rpr3alg developers (MIT licence)"
version = release = __version__
extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon"]
# MathJax from the package, so that the formulas render offline; the CDN where it is missing
extensions.append("sphinx-mathjax-offline" if importlib.util.find_spec("sphinx-mathjax-offline")
                  else "sphinx.ext.mathjax")
napoleon_google_docstring = False
napoleon_numpy_docstring = True
autodoc_member_order = "bysource"
autodoc_typehints = "description"
# the generated pieces are included by the pages, not pages of their own
exclude_patterns = ["_build", "_generated"]
html_theme = "alabaster"
html_static_path = []
html_show_sphinx = False
write_reference_pages(DOCS / "_generated")
write_tutorial_page(DOCS / "tutorial.ipynb", DOCS / "_generated")
