"""Sphinx configuration of the minimax_track documentation.

Build (from the repository root; the output goes to build/docs, which git ignores)::

    python -m sphinx -W --keep-going -b html docs build/docs/html

The package must be importable: installed (``pip install .``), or a development build with
``MINIMAX_TRACK_CORE_DIR=<cmake build dir> PYTHONPATH=python``.
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# A development checkout: the sources in python/ (the compiled core is found through
# MINIMAX_TRACK_CORE_DIR, see minimax_track/__init__.py). An installed package wins when
# PYTHONPATH is not set, so that CI documents what it installed.
if os.environ.get("MINIMAX_TRACK_CORE_DIR"):
    sys.path.insert(0, os.path.join(ROOT, "python"))

import minimax_track  # noqa: E402  (fail here, early and clearly, when it does not import)

project = "minimax_track"
author = "the minimax_track developers"
copyright = "the minimax_track developers"
release = version = minimax_track.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.intersphinx",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
]

exclude_patterns = ["_build", "auto_examples/*.ipynb", "auto_examples/*.py",
                    "auto_examples/*.zip", "auto_examples/*.json", "auto_examples/*.md5",
                    "sg_execution_times.rst"]
templates_path = []
html_static_path = []
html_theme = "furo"
html_title = f"minimax_track {release}"

# The API pages document what each module exports; numpydoc's class member tables would
# repeat autodoc's :members: (and warn on every attribute without a docstring).
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "none"  # the numpydoc "Parameters" sections give types and shapes
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# No network in a docs build: intersphinx inventories are not fetched (mapping empty).
intersphinx_mapping = {}

# The gallery: only examples/plot_*.py run in a docs build (each a few seconds); the long
# scripts beside them (quadrotor_spiral.py: the whole comparison; quadrotor_study.py: a
# parameter study on Dask) are left out of the gallery and shown as source on the
# getting-started page. examples/cpp is C++, not a gallery.
sphinx_gallery_conf = {
    "examples_dirs": [os.path.join(ROOT, "examples")],
    "gallery_dirs": ["auto_examples"],
    "filename_pattern": r"/plot_",
    "ignore_pattern": r"^(?!plot_).*\.py$",  # only the plot_ scripts; matched on file names
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
    "matplotlib_animations": False,
    "image_scrapers": ("matplotlib",),
    "write_computation_times": False,
}

# Figures are drawn without a display.
os.environ.setdefault("MPLBACKEND", "Agg")

nitpicky = False
