"""Every docstring example of the installed package runs and prints what it says.

The doctests run on the modules as imported (installed or editable), one test per
module, so a failing example names its module.
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import lvctrl

MODULES = sorted(m.name for m in pkgutil.walk_packages(lvctrl.__path__, "lvctrl."))


def test_every_wing_is_walked():
    # the walk finds the package's modules (not an empty list that would pass vacuously)
    assert {"lvctrl._validation", "lvctrl.model._plant", "lvctrl.sim._engine.engine",
            "lvctrl.studies._sweeps", "lvctrl._cli"} <= set(MODULES)
    finder = doctest.DocTestFinder()
    examples = sum(len(t.examples) for name in MODULES
                   for t in finder.find(importlib.import_module(name)))
    assert examples >= 10


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
                             verbose=False, report=True)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
    # issue 23: every Python module shows how it is used (none passes vacuously; the compiled
    # recursion, lvctrl.sim._engine._holds, is shown through lvctrl.sim._engine.kernels)
    if str(getattr(module, "__file__", "")).endswith(".py"):
        assert result.attempted > 0, f"{name} has no docstring example"


def test_the_documented_face_shows_an_example():
    # issue 23: lvctrl and each wing open with an example of their vocabulary (run by
    # test_docstring_examples above, and for lvctrl itself here)
    finder = doctest.DocTestFinder()
    for name in ("lvctrl", "lvctrl.model", "lvctrl.flight", "lvctrl.design", "lvctrl.sim", "lvctrl.studies"):
        module = importlib.import_module(name)
        own = [t for t in finder.find(module) if t.name == name]
        assert own and own[0].examples, f"{name}'s docstring has no example"
    result = doctest.testmod(lvctrl, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 3 and result.failed == 0
