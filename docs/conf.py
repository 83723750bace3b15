"""Sphinx configuration of lvctrl's user guide and API reference (built in CI with
warnings as errors).

    sphinx-build -W -b html docs build/docs

The guide's pages are Markdown (MyST), the API reference reStructuredText from the
numpydoc docstrings.
"""

from importlib.metadata import version as _version

project = "lvctrl"
author = "the lvctrl developers"
release = _version("lvctrl")
extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.mathjax", "numpydoc"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_xref_param_type = False
nitpicky = True
# types of the libraries lvctrl uses, named in signatures and docstrings (no intersphinx: the
# build runs offline); every reference to lvctrl's own objects must resolve
nitpick_ignore = [("py:class", name) for name in (
    "numpy.ndarray", "pathlib.Path", "control.StateSpace", "control.TransferFunction",
    "numpy.random._generator.Generator", "numpy.random.Generator", "argparse.ArgumentParser",
    "argparse.Namespace", "matplotlib.figure.Figure", "collections.abc.Mapping")]
html_theme = "alabaster"
exclude_patterns = ["_build", "figures/*.md"]
# the guide names files of the repository (designs/, benchmarks/, src/) as code, and links
# between its own pages; a link to a page that does not exist stays an error
myst_heading_anchors = 3
