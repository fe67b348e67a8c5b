"""Sphinx configuration of the swarmstab documentation (``python -m sphinx -W -b html docs
docs/_build/html``): MyST (myst-nb) for the prose and the tutorial notebook, which every build
executes; numpydoc and autosummary for the API reference; pydata-sphinx-theme. Nothing is
fetched at build time."""

from __future__ import annotations

import swarmstab

project = "swarmstab"
author = "the swarmstab developers"
copyright = "2026, the swarmstab developers"
release = swarmstab.__version__
version = release

extensions = [
    "myst_nb",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "**.ipynb_checkpoints"]
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3
# the tutorial is executed by every build (and by the test suite, tests/test_tutorial.py)
nb_execution_mode = "force"
nb_execution_timeout = 600
nb_execution_raise_on_error = True

autosummary_generate = True
autodoc_default_options = {"members": False}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks = {"PR01", "PR02", "RT01"}  # every parameter and return documented

html_theme = "pydata_sphinx_theme"
html_title = "swarmstab"
html_theme_options = {"navigation_with_keys": False, "show_toc_level": 2}
# MathJax renders the math in the reader's browser (the build itself fetches nothing)
