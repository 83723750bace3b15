"""The public names of a package, imported on first use (PEP 562).

``lvctrl`` and each wing (``lvctrl.model``, ``lvctrl.flight``, ``lvctrl.design``,
``lvctrl.sim``, ``lvctrl.studies``) offer their vocabulary from their ``__init__`` without
importing it: ``import lvctrl`` and the ``lvctrl`` command start quickly and load
python-control, scipy.signal and matplotlib only when a name that needs them is used.
A wing's name is never one of its modules' names (``lvctrl.studies._compare`` is the module;
the function is ``lvctrl.compare``), so a name and a module cannot shadow each other.

>>> import lvctrl.model
>>> lvctrl.load_vehicle().name
'thesis-1999 four-stage solid launcher'
"""

from __future__ import annotations

import sys
from importlib import import_module

__all__ = ["lazy_names"]


def lazy_names(package: str, table: dict) -> tuple:
    """``(__getattr__, __dir__, __all__)`` of ``package`` offering ``table``'s names.

    Parameters
    ----------
    package : str
        The package's dotted name (its ``__name__``).
    table : dict
        Public name -> ``(module, attribute)``: the module below ``package`` (dotted, without
        the package) and the attribute it takes there, or None for the module itself.

    Returns
    -------
    tuple
        The module-level ``__getattr__`` (a name imported on first use and kept in the
        package), ``__dir__`` and the sorted ``__all__``.
    """
    names = sorted(table)

    def __getattr__(name: str):
        try:
            module, attr = table[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        value = import_module(f".{module}", package)
        if attr is not None:
            value = getattr(value, attr)
        vars(sys.modules[package])[name] = value
        return value

    def __dir__():
        return names

    return __getattr__, __dir__, names
