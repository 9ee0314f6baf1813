"""Sphinx configuration: the reference pages of the config keys and of the artifacts are
generated from the one config contract and the stage registry before the build."""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from rpr3alg import __version__  # noqa: E402
from rpr3alg.docs import write_reference_pages  # noqa: E402

project = "rpr3alg"
author = "The rpr3alg developers"
version = release = __version__
extensions = ["sphinx.ext.autodoc"]
autodoc_member_order = "bysource"
exclude_patterns = ["_build"]
html_theme = "alabaster"
html_static_path = []
write_reference_pages(Path(__file__).resolve().parent / "_generated")
