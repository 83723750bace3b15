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

__all__ = ["one_blas_thread"]

_CONTROLLER = None


def _controller():
    global _CONTROLLER
    if _CONTROLLER is None:  # inspecting the loaded libraries once costs ~0.4 ms
        from threadpoolctl import ThreadpoolController

        _CONTROLLER = ThreadpoolController()
    return _CONTROLLER


def one_blas_thread(fn):
    """Decorator: run ``fn`` with the BLAS libraries limited to one thread."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with _controller().limit(limits=1, user_api="blas"):
            return fn(*args, **kwargs)

    return wrapper
