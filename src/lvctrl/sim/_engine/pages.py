"""A flight's large arrays allocated in ordinary pages, not with numpy's huge-page advice.

numpy (on Linux) advises the kernel to back every allocation of 4 MiB or more with transparent
huge pages (``madvise(MADV_HUGEPAGE)``).  Where the kernel's huge pages are "madvise" only and
their defragmentation is "madvise" too (``/sys/kernel/mm/transparent_hugepage/``, the default
of several distributions), each first touch of such an array waits for the kernel to find,
compact and zero a 2 MiB page.  A verify on seeds never flown allocates its records fresh (the
kept baselines and draws take new memory, so nothing freed is there to reuse): on the 2-core
machine of issue 37, 8 new seeds of ``pid_32hz`` took 115-145 ms a call with the advice and
92-98 ms without it, three interleaved pairs; on seeds seen before (memory reused, no first
touch) both took 45-57 ms.  :func:`ordinary_pages` turns the advice off for the allocations
made inside it and puts numpy's setting back on the way out; nothing else changes (the arrays'
values and the arithmetic on them are the same).

>>> import numpy as np
>>> with ordinary_pages():
...     rec = np.empty((8, 36_000, 13))
>>> rec.shape
(8, 36000, 13)
"""

from __future__ import annotations

import contextlib

__all__ = ["ordinary_pages"]

try:  # numpy >= 2
    from numpy._core.multiarray import _set_madvise_hugepage as _advise
except ImportError:  # pragma: no cover - numpy 1.26 keeps it here
    try:
        from numpy.core.multiarray import _set_madvise_hugepage as _advise
    except ImportError:  # a numpy without the switch: nothing to turn off
        _advise = None


@contextlib.contextmanager
def ordinary_pages():
    """A context in which numpy allocates without the transparent-huge-page advice; numpy's
    setting before it comes back on the way out, whatever happens.  The setting is the
    process's: a thread allocating meanwhile gets ordinary pages too (the same values)."""
    if _advise is None:  # pragma: no cover
        yield
        return
    before = _advise(False)
    try:
        yield
    finally:
        _advise(before)
