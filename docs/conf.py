"""Sphinx configuration of the posekit site: ``sphinx-build -W docs docs/_build/html``."""

from __future__ import annotations

import sys
from pathlib import Path

import posekit

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "posekit"
author = "the posekit authors"
copyright = "2026, the posekit authors"
release = posekit.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax 3 served from the site itself: works offline
    "numpydoc",
    "myst_nb",
    "sphinx_gallery.gen_gallery",
    "posekit_apigen",
]

# Every cross-reference must resolve, and (with -W) every warning fails the build.
nitpicky = True
exclude_patterns = [
    "_build",
    "jupyter_execute",
    "auto_examples/*.ipynb",
    "auto_examples/*.py",
    "auto_examples/*.zip",
    "auto_examples/*.md5",
    "auto_examples/*.json",
    "examples/*",
    "gallery/*",
]
# API reference: posekit_apigen writes docs/api/ from posekit.__all__ at each build.
autosummary_generate = False
autodoc_typehints = "none"
autodoc_member_order = "alphabetical"
autodoc_default_options = {"exclude-members": "__init__, __new__"}
numpydoc_show_class_members = False
numpydoc_xref_param_type = False
numpydoc_validation_checks = {"GL08"}  # a documented object without a docstring fails

# MyST and executed pages: every code cell runs at build time; an error fails the build.
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_timeout = 120
nb_merge_streams = True

# Gallery: docs/examples/*.py, run at build time, figures scraped from matplotlib.
sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/(plot|show)_",
    "matplotlib_animations": True,
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
    "within_subsection_order": "FileNameSortKey",
    "line_numbers": False,
    "min_reported_time": 3600,
    "show_memory": False,
    "show_signature": False,
}

html_theme = "furo"
html_title = f"posekit {release}"
html_static_path: list[str] = []
html_show_sourcelink = False
