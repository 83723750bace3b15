"""Values kept for the session under an object's identity (:class:`KeptByIdentity`): what the
engine keeps for a set of block-edge coefficients or a flight's samples, and what
:func:`lvctrl.design._controllers.load_design` keeps for a vehicle; or under their inputs
themselves (:class:`KeptByKey`): a saturated hold's transitions, kept by its matrices' bytes.
:func:`lvctrl._caches.clear_caches` forgets them through each module's ``clear_module_caches``.
"""

from __future__ import annotations

import collections

__all__ = ["KeptByIdentity", "KeptByKey"]


class KeptByKey:
    """A few values kept for the session under a hashable key that is itself what they were
    computed from (bytes of the input arrays, say), so a hit is the same computation's result;
    the ``size`` latest used are kept.

    >>> kept = KeptByKey(1)
    >>> kept.put(b"ab", 1); kept.put(b"cd", 2); kept.get(b"ab"), kept.get(b"cd"), len(kept)
    (None, 2, 1)
    """

    def __init__(self, size: int):
        self.size, self._kept = size, collections.OrderedDict()

    def get(self, key):
        """The value kept for ``key``, or None."""
        hit = self._kept.get(key)
        if hit is not None:
            self._kept.move_to_end(key)
        return hit

    def put(self, key, value) -> None:
        """Keep ``value`` for ``key`` (the ``size`` latest are kept)."""
        self._kept[key] = value
        while len(self._kept) > self.size:
            self._kept.popitem(last=False)

    def clear(self) -> None:
        """Forget every value."""
        self._kept.clear()

    def __len__(self) -> int:
        return len(self._kept)


class KeptByIdentity:
    """A few values kept for the session under an object's identity and a key: what is computed
    once on a set of coefficients (their plant at every block edge, :mod:`lvctrl.sim._loops.axial`)
    and shared by every design flown on them, or a design file loaded for a vehicle
    (:func:`lvctrl.design._controllers.load_design`).  The object is kept alive with its value,
    so its ``id`` is not reused; the ``size`` latest used are kept.

    >>> kept, obj = KeptByIdentity(2), [1.0]
    >>> kept.put(obj, "plant", 42); kept.get(obj, "plant"), kept.get([1.0], "plant")
    (42, None)
    """

    def __init__(self, size: int):
        self._by_key = KeptByKey(size)

    def get(self, obj, key):
        """The value kept for ``obj`` (the same object) and ``key``, or None."""
        hit = self._by_key.get((id(obj), key))
        return None if hit is None or hit[0] is not obj else hit[1]

    def put(self, obj, key, value) -> None:
        """Keep ``value`` for ``obj`` and ``key`` (the ``size`` latest are kept)."""
        self._by_key.put((id(obj), key), (obj, value))

    def clear(self) -> None:
        """Forget every value."""
        self._by_key.clear()

    def __len__(self) -> int:
        return len(self._by_key)
