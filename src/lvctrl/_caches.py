"""One place that knows what lvctrl keeps between calls, and one call that forgets it.

In a session lvctrl keeps what does not change from call to call: the flights, plants and
coefficient blocks of a vehicle (``functools.lru_cache`` in the modules that build them), each
loop's edge transitions (:mod:`lvctrl.sim._engine.engine`), the runs verifications share (the
baseline on a seed, a lateral run of an isolator, :mod:`lvctrl.sim._verification.flying`), and on disk the
ascents in the user's cache (``lvctrl.flight._integrate.clear_flight_cache``).  Nothing kept
changes a number (the tests compare warm and cold calls); :func:`clear_caches` frees the
memory, or makes a benchmark cold.
"""

from __future__ import annotations

import sys

__all__ = ["clear_caches"]


def clear_caches(*, disk: bool = False) -> int:
    """Forget every in-process cache of the loaded lvctrl modules (their ``lru_cache`` s and
    each module's ``clear_module_caches``), and with ``disk`` the cached flights too; the
    number of caches cleared (and files deleted).

    Parameters
    ----------
    disk : bool
        Also delete the flights cached on disk.

    Returns
    -------
    int
        The number of caches cleared and files deleted.

    Examples
    --------
    >>> import lvctrl
    >>> passive = lvctrl.design.shipped_design("passive_30hz")
    >>> _ = lvctrl.verify(passive, span_s=(20.0, 20.5), lateral=False)
    >>> clear_caches() > 5
    True
    """
    n = 0
    for name, module in list(sys.modules.items()):
        if module is None or not (name == "lvctrl" or name.startswith("lvctrl.")):
            continue
        for value in list(vars(module).values()):
            clear = getattr(value, "cache_clear", None)
            if callable(clear) and getattr(value, "__module__", None) == name:
                clear()
                n += 1
        hook = vars(module).get("clear_module_caches")
        if callable(hook):
            hook()
            n += 1
    if disk:
        from .flight._integrate import clear_flight_cache

        n += clear_flight_cache()
    return n
