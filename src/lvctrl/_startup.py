"""What the ``lvctrl`` command sets up before numpy and scipy load (the console script's
:func:`prepare_process`; importing lvctrl changes nothing of a user's session).

* ``OPENBLAS_NUM_THREADS=1``, unless the caller set it: every command runs its BLAS on one
  thread (the matrices are at most about 30 x 30), and numpy's and scipy's OpenBLAS would
  otherwise each start a thread per core when they load, which spins about 0.1 s on the cores
  the command needs.
* numpy's ``f2py``, ``testing`` and ``ma`` loaded only if used: scipy 1.17's bundled
  ``array_api_compat`` star-imports numpy, which loads every submodule numpy's ``__all__``
  names: ``numpy.f2py`` (and ``charset_normalizer``), ``numpy.testing`` (and ``unittest``) and
  ``numpy.ma``, about 60 ms of each process's ``import scipy.linalg`` (157 -> 96 ms here),
  none of which lvctrl uses.  A meta-path finder gives those three an
  ``importlib.util.LazyLoader``: the module exists at once, its code runs at its first
  attribute access.
* Once the command is done, a Ctrl-C is ignored while the process exits (:func:`own_process`,
  read by :func:`lvctrl._cli.main`), rather than left to Python's handler, whose
  ``KeyboardInterrupt`` then would kill the finished process by its signal, with no line.

>>> import numpy
>>> type(_Deferred.find_spec("numpy.ma", numpy.__path__).loader).__name__
'LazyLoader'
>>> _Deferred.find_spec("numpy.linalg", numpy.__path__) is None   # the others as they are
True
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import os
import sys

__all__ = ["prepare_process", "own_process", "DEFERRED"]

#: the modules loaded at their first use rather than when imported
DEFERRED = frozenset({"numpy.f2py", "numpy.testing", "numpy.ma"})


class _Deferred:
    """A meta-path finder: the modules of :data:`DEFERRED` found as the path finder finds them,
    their loader made lazy."""

    @staticmethod
    def find_spec(name, path, target=None):
        if name not in DEFERRED:
            return None
        spec = importlib.machinery.PathFinder.find_spec(name, path)
        if spec is None or spec.loader is None:
            return None
        spec.loader = importlib.util.LazyLoader(spec.loader)
        return spec


def prepare_process() -> None:
    """One BLAS thread (unless ``OPENBLAS_NUM_THREADS`` is set) and the numpy submodules lvctrl
    does not use deferred (:data:`DEFERRED`), for a process that is lvctrl's own: call it before
    numpy and scipy are imported.  Idempotent."""
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    if not own_process():
        sys.meta_path.insert(0, _Deferred())


def own_process() -> bool:
    """Whether :func:`prepare_process` ran (its finder is in ``sys.meta_path``): the process is
    the ``lvctrl`` command's, and ends with it (so once a command is done a Ctrl-C is ignored
    rather than left to kill the process by its signal, with no line, while it exits)."""
    return any(isinstance(f, _Deferred) for f in sys.meta_path)
