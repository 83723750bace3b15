"""Sphinx configuration of lvctrl's API reference (built in CI with warnings as errors).

    sphinx-build -W -b html docs/api build/api
"""

from importlib.metadata import version as _version

project = "lvctrl"
author = "the lvctrl developers"
release = _version("lvctrl")
extensions = ["sphinx.ext.autodoc", "sphinx.ext.mathjax", "numpydoc"]
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_xref_param_type = False
nitpicky = False
html_theme = "alabaster"
exclude_patterns = ["_build"]
