"""One BLAS thread for lvctrl's small dense matrices (at most about 30 x 30).

numpy, scipy and slycot each load an OpenBLAS that starts a thread per core; on
matrices this small the threads only contend (a 30 x 30 ``expm`` takes 35-55 us on
one thread and milliseconds with several while other work shares the machine).
:func:`one_blas_thread` limits them for the duration of a call, and restores what
was set before on the way out, whatever happens.

>>> @one_blas_thread
... def work():
...     return 1
>>> work()
1
"""

from __future__ import annotations

import functools
import sys

__all__ = ["one_blas_thread", "one_thread"]

_CONTROLLER = None
#: libraries that bring an OpenBLAS of their own when first imported (after the limiter saw
#: the loaded ones): the limiter looks again once one of them has been loaded
_LATE_BLAS = ("slycot",)
_SEEN = None


def _controller():
    global _CONTROLLER, _SEEN
    seen = tuple(m in sys.modules for m in _LATE_BLAS)
    if _CONTROLLER is None or seen != _SEEN:  # inspecting the loaded libraries costs ~0.4 ms
        from threadpoolctl import ThreadpoolController

        _CONTROLLER, _SEEN = ThreadpoolController(), seen
    return _CONTROLLER


def one_thread():
    """A context in which every BLAS library loaded so far (slycot's own included, once it is
    imported) runs one thread; what was set before comes back on the way out."""
    return _controller().limit(limits=1, user_api="blas")


def one_blas_thread(fn):
    """Decorator: run ``fn`` with the BLAS libraries limited to one thread."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with one_thread():
            return fn(*args, **kwargs)

    return wrapper
