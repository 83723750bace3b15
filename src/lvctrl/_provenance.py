"""What made a result: the design and the vehicle (each by name and content hash), lvctrl's
version, the seeds, the span and the engine options, and the defaults a user's payload took.

Every output lvctrl writes carries one: a text report its :meth:`Provenance.line`, a JSON
file its :meth:`Provenance.summary` under ``"provenance"``, a CSV file its columns
(:meth:`Provenance.columns`) or a first comment line, a figure its footer and the PNG's
``Description``.  The content hash (:func:`content_hash`) is the SHA-256 of the object's
fields in a canonical form, leaving out where it was read from and, for a design, its name
and description: two files of the same numbers hash the same, and a design changed in the
designer hashes differently whatever it is called.

>>> from dataclasses import dataclass
>>> @dataclass(frozen=True)
... class Spring:
...     name: str
...     k_n_m: float
>>> content_hash(Spring("a", 1.0)) == content_hash(Spring("b", 1.0))  # the name is left out
True
>>> content_hash(Spring("a", 1.0)) == content_hash(Spring("a", 2.0))
False
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
from dataclasses import dataclass

import numpy as np

from ._kept import KeptByIdentity
from .errors import InputError

__all__ = ["content_hash", "Provenance", "provenance", "reseeded", "SHORT_HASH", "DefaultsWarning",
           "vehicle_defaults"]

#: the hex digits of a content hash shown in text (the JSON keeps all 64)
SHORT_HASH = 12
#: fields a content hash leaves out: where an object was read from, and what it is called
_NOT_CONTENT = frozenset({"source", "name", "description"})


class DefaultsWarning(UserWarning):
    """A vehicle took defaults for what its file does not give (a payload of its own without
    lateral data flies the thesis payload's cylinder sideways)."""


def _fixed_array(a: np.ndarray) -> bool:
    """Whether nothing can change ``a``'s numbers: it and every array it views are read-only and
    the memory under them is its own or an immutable ``bytes``."""
    while isinstance(a, np.ndarray):
        if a.flags.writeable:
            return False
        a = a.base
    return a is None or isinstance(a, bytes)


def _feed(h, obj, depth: int = 0) -> bool:
    """Feed ``obj``'s content to ``h``; whether nothing in it can change later (False for a list,
    a dict, a writable array, a dataclass not frozen, any other object, or one holding them)."""
    if depth > 50:
        raise InputError("content_hash: got an object nested more than 50 deep; allowed: a design or a vehicle")
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        fixed = type(obj).__dataclass_params__.frozen
        h.update(f"<{type(obj).__name__}".encode())
        for f in dataclasses.fields(obj):
            if f.name not in _NOT_CONTENT:
                h.update(f"|{f.name}=".encode())
                fixed = _feed(h, getattr(obj, f.name), depth + 1) and fixed
        h.update(b">")
        return fixed
    if isinstance(obj, np.ndarray):
        a = np.ascontiguousarray(obj)
        h.update(f"<array {a.dtype.str} {a.shape}>".encode())
        h.update(a.tobytes() if a.dtype != object else repr(a.tolist()).encode())
        return _fixed_array(obj)
    if isinstance(obj, (bool, np.bool_)):
        h.update(b"T" if obj else b"F")
    elif isinstance(obj, (int, np.integer)):
        h.update(f"i{int(obj)}".encode())
    elif isinstance(obj, (float, np.floating)):
        h.update(f"f{float(obj).hex()}".encode())
    elif isinstance(obj, complex):
        h.update(f"c{obj.real.hex()},{obj.imag.hex()}".encode())
    elif isinstance(obj, str):
        h.update(f"s{len(obj)}:{obj}".encode())
    elif obj is None:
        h.update(b"N")
    elif isinstance(obj, (tuple, list)):
        fixed = isinstance(obj, tuple)
        h.update(f"[{len(obj)}".encode())
        for x in obj:
            fixed = _feed(h, x, depth + 1) and fixed
        h.update(b"]")
        return fixed
    elif isinstance(obj, dict):
        h.update(f"{{{len(obj)}".encode())
        for k in sorted(obj, key=str):
            _feed(h, str(k), depth + 1)
            _feed(h, obj[k], depth + 1)
        h.update(b"}")
        return False
    else:  # a python-control system, a callable: its matrices or its text
        mats = [getattr(obj, x, None) for x in ("A", "B", "C", "D")]
        if all(m is not None for m in mats):
            _feed(h, [np.asarray(m, dtype=float) for m in mats] + [float(getattr(obj, "dt", 0) or 0)], depth + 1)
        else:
            h.update(f"r{type(obj).__name__}".encode())
        return False
    return True


def content_hash(obj) -> str:
    """The SHA-256 (hex) of ``obj``'s content: a frozen dataclass's fields (recursively; not
    ``source``, ``name`` or ``description``), arrays by their bytes, floats exactly.

    Parameters
    ----------
    obj : object
        A design, a vehicle, a controller (its matrices) or any nesting of dataclasses,
        arrays, numbers, strings, tuples and dicts.

    Returns
    -------
    str
        64 hex digits.
    """
    kept = _HASHES.get(obj, "sha256")
    if kept is not None:
        return kept
    h = hashlib.sha256()
    fixed = _feed(h, obj)
    digest = h.hexdigest()
    if fixed and dataclasses.is_dataclass(obj):  # nothing in it can change: kept for the session
        _HASHES.put(obj, "sha256", digest)
    return digest


#: the hashes of the latest frozen objects hashed whose content cannot change (a loaded design or
#: vehicle: frozen dataclasses of numbers, strings, tuples and read-only arrays), by identity
_HASHES = KeptByIdentity(64)


def clear_module_caches() -> None:
    """Forget the kept hashes (what :func:`lvctrl._caches.clear_caches` calls here)."""
    _HASHES.clear()


@dataclass(frozen=True)
class Provenance:
    """What made a result (module notes).

    Attributes
    ----------
    lvctrl_version : str
        The installed lvctrl's version.
    design : str or None
        The design's name (None: a result of the vehicle alone, such as its modes).
    design_sha256 : str or None
        The design's :func:`content_hash`.
    vehicle : str
        The vehicle's name.
    vehicle_sha256 : str
        Its :func:`content_hash`.
    vehicle_source : str
        The file it was read from (``lvctrl/data/...`` for a shipped one).
    seeds : tuple or None
        The noise seeds flown (None: nothing flown).
    span_s : tuple or None
        The flight span, s.
    engine : dict or None
        The engine options that differ from their defaults (empty: the defaults).
    defaults : tuple of str
        What the vehicle took as defaults because its file does not give it.
    controller_sha256 : str or None
        The :func:`content_hash` of a controller flown in place of the design's own.
    """

    lvctrl_version: str
    design: str | None
    design_sha256: str | None
    vehicle: str
    vehicle_sha256: str
    vehicle_source: str = ""
    seeds: tuple | None = None
    span_s: tuple | None = None
    engine: dict | None = None
    defaults: tuple = ()
    controller_sha256: str | None = None

    def summary(self) -> dict:
        """The JSON form.

        Returns
        -------
        dict
            The fields as JSON values (hashes as hex strings).
        """
        out = {"lvctrl": self.lvctrl_version, "vehicle": {"name": self.vehicle, "sha256": self.vehicle_sha256,
                                                         "source": self.vehicle_source}}
        if self.design is not None:
            out["design"] = {"name": self.design, "sha256": self.design_sha256}
        if self.controller_sha256 is not None:
            out["controller_sha256"] = self.controller_sha256
        if self.seeds is not None:
            out["seeds"] = list(self.seeds)
        if self.span_s is not None:
            out["span_s"] = list(self.span_s)
        if self.engine is not None:
            out["engine"] = dict(self.engine)
        out["defaults"] = list(self.defaults)
        return out

    def line(self) -> str:
        """One comment line for a text output (``# lvctrl 0.1.0 | design ... | vehicle ...``).

        Returns
        -------
        str
            The line, starting with ``#``.
        """
        parts = [f"lvctrl {self.lvctrl_version}"]
        if self.design is not None:
            parts.append(f"design {self.design} sha256:{self.design_sha256[:SHORT_HASH]}"
                         + (f" (controller sha256:{self.controller_sha256[:SHORT_HASH]})"
                            if self.controller_sha256 else ""))
        parts.append(f"vehicle {self.vehicle!r} sha256:{self.vehicle_sha256[:SHORT_HASH]}")
        if self.seeds is not None:
            parts.append("seeds " + _seed_text(self.seeds))
        if self.span_s is not None:
            parts.append(f"span {self.span_s[0]:g}-{self.span_s[1]:g} s")
        if self.engine is not None:
            parts.append("engine " + (", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                                                for k, v in self.engine.items()) or "defaults"))
        return "# " + " | ".join(parts)

    def warnings(self) -> list[str]:
        """The lines a report prints about the defaults the vehicle took (none without).

        Returns
        -------
        list of str
            One line per default taken.
        """
        if not self.defaults:
            return []
        return [f"warning: vehicle {self.vehicle!r} took {len(self.defaults)} defaults its file does not give: "
                + "; ".join(self.defaults)]

    def columns(self) -> dict:
        """The CSV columns that name what made a row.

        Returns
        -------
        dict
            Column name -> value.
        """
        return {"design_sha256": self.design_sha256 or "", "vehicle": self.vehicle,
                "vehicle_sha256": self.vehicle_sha256, "lvctrl_version": self.lvctrl_version}


def _seed_text(seeds: tuple) -> str:
    """Seeds as text: a run of consecutive integers as ``0..7``."""
    s = list(seeds)
    if len(s) > 2 and all(isinstance(x, int) for x in s) and s == list(range(s[0], s[0] + len(s))):
        return f"{s[0]}..{s[-1]}"
    return ",".join(str(x) for x in s)


def _engine_fields(engine) -> dict | None:
    """An EngineOptions' fields that differ from their defaults (empty: the defaults)."""
    if engine is None:
        return None
    base = type(engine)()
    return {f.name: getattr(engine, f.name) for f in dataclasses.fields(engine)
            if getattr(engine, f.name) != getattr(base, f.name)}


def vehicle_defaults(vehicle) -> tuple:
    """What ``vehicle`` took as defaults because its file does not give it (an N-DoF chain's
    lateral properties; the shipped vehicles' documented choices are not listed)."""
    from importlib import resources

    source = str(getattr(vehicle, "source", ""))
    if getattr(vehicle, "chain", None) is None:
        return ()
    shipped = str(resources.files("lvctrl") / "data")
    if source.startswith(("lvctrl/data/", shipped)):
        return ()
    return tuple(getattr(vehicle, "own_defaults", ()))


def provenance(design=None, vehicle=None, *, seeds=None, span_s=None, engine=None, controller=None) -> Provenance:
    """The :class:`Provenance` of a result of ``design`` (None: of the vehicle alone) flown on
    ``vehicle`` (a loaded :class:`~lvctrl.model._vehicle.Vehicle`).

    Parameters
    ----------
    design : Design, optional
        The design (its name and content).
    vehicle : Vehicle
        The vehicle, loaded.
    seeds : int, iterable of int or str, optional
        The noise seeds flown (a string for given draws or a generator).
    span_s : (float, float), optional
        The span, s.
    engine : EngineOptions, optional
        The engine options.
    controller : python-control system, optional
        A controller flown instead of the design's (its matrices hashed).

    Returns
    -------
    Provenance
    """
    from . import __version__

    span = None if span_s is None else tuple(float(x) for x in span_s)
    if span is not None and not all(math.isfinite(x) for x in span):
        raise InputError(f"span_s: got {span_s!r}; allowed: finite times, s")
    return reseeded(Provenance(
        lvctrl_version=__version__,
        design=None if design is None else design.name,
        design_sha256=None if design is None else content_hash(design),
        vehicle=vehicle.name, vehicle_sha256=content_hash(vehicle), vehicle_source=str(vehicle.source),
        span_s=span, engine=_engine_fields(engine), defaults=vehicle_defaults(vehicle),
        controller_sha256=None if controller is None else content_hash(controller)), seeds)


def reseeded(prov: Provenance, seeds) -> Provenance:
    """``prov`` with the seeds ``seeds`` (as :func:`provenance` takes them): one provenance per
    seed of a batch without hashing the design and the vehicle again for each.

    Parameters
    ----------
    prov : Provenance
        The provenance of the batch.
    seeds : int, iterable of int or str, optional
        The noise seeds flown (a string for given draws or a generator; None: nothing flown).

    Returns
    -------
    Provenance
    """
    if isinstance(seeds, (str, int, np.integer)):
        seeds = (seeds,)
    seeds = None if seeds is None else tuple(int(s) if isinstance(s, (int, np.integer)) else str(s)
                                             for s in seeds)
    return dataclasses.replace(prov, seeds=seeds)
