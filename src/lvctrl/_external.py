"""Well-kept libraries lvctrl leans on, imported without their side effects.

pyyeti's modules call ``numpy.set_printoptions(legacy="1.13")`` when they are imported,
which would change how every array prints in the user's session; :func:`pyyeti` imports one
and puts numpy's print options back as they were.  :func:`data_frame` makes the
``to_pandas`` of lvctrl's result lists (pandas is not one of lvctrl's dependencies).
"""

from __future__ import annotations

import importlib

import numpy as np

__all__ = ["pyyeti", "data_frame"]


def pyyeti(module: str):
    """``pyyeti.<module>`` (e.g. ``"frclim"``, ``"nastran.op4"``), imported with numpy's print
    options left as they were.

    >>> import numpy as np
    >>> before = np.get_printoptions()
    >>> pyyeti("frclim").sefl(1.5, 75, 40) < 1.5
    True
    >>> np.get_printoptions() == before
    True
    """
    saved = np.get_printoptions()
    try:
        return importlib.import_module(f"pyyeti.{module}")
    finally:
        np.set_printoptions(**saved)


def data_frame(records: list[dict], columns, index: str):
    """``pandas.DataFrame(records, columns=columns)`` indexed by ``index``, or an ImportError
    saying how to install pandas."""
    try:
        import pandas
    except ImportError:
        raise ImportError("to_pandas needs pandas (pip install pandas)") from None
    return pandas.DataFrame(records, columns=list(columns)).set_index(index)
