"""Validation helpers shared by every entry point.

One vocabulary for every message: ``<name>: got <value>; allowed: <what is allowed>``,
prefixed by ``<file>: [<section>]`` for a file (:class:`~lvctrl.errors.FileFormatError`).  Each
helper raises a ``ValueError`` (or subclass) in that form, for an argument
(``check_*``), a dataclass field (``require_fields``) or a file key.

>>> check_positive("isolator_hz", -1.0, "Hz")
Traceback (most recent call last):
...
lvctrl.errors.InputError: isolator_hz: got -1.0; allowed: a finite number > 0 Hz
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any, get_type_hints

import numpy as np

from .errors import FileFormatError, InputError

__all__ = [
    "read_npz",
    "check_table",
    "check_positive",
    "check_count",
    "check_flag",
    "check_damping_ratio",
    "check_finite",
    "check_frequency",
    "require",
    "require_fields",
    "table_to_dataclass",
    "read_toml",
    "as_time_array",
    "check_grid",
]

#: The largest magnitude a number in a vehicle or design file may have (SI units; the
#: largest in the thesis vehicle is the Earth's GM, 3.986e14 m^3/s^2).
FILE_NUMBER_MAX = 1e16
#: The frequencies lvctrl models (isolators, filters, sub-components), Hz: above the
#: 400 Hz noise sampling by 25x, below any isolator worth the name by 10x.
FREQUENCY_RANGE_HZ = (0.1, 1e4)

#: The field rules :func:`require_fields` knows: (test, what is allowed).
RULES = {
    "positive": (lambda v: v > 0, "> 0"),
    "nonnegative": (lambda v: v >= 0, ">= 0"),
    "damping": (lambda v: 0.0 <= v < 1.0, "[0, 1)"),
    "frequency": (lambda v: FREQUENCY_RANGE_HZ[0] <= v <= FREQUENCY_RANGE_HZ[1],
                  f"{FREQUENCY_RANGE_HZ[0]:g} <= f <= {FREQUENCY_RANGE_HZ[1]:g} Hz"),
}


def require(cond: bool, name: str, value: Any, allowed: str) -> None:
    """Raise ``ValueError("<name>: got <value>; allowed: <allowed>")`` unless ``cond``."""
    if not cond:
        raise InputError(f"{name}: got {value!r}; allowed: {allowed}")


def require_fields(obj: Any, rule: str, *names: str) -> None:
    """Check the fields ``names`` of a dataclass against one of ``RULES``.

    >>> from dataclasses import dataclass
    >>> @dataclass
    ... class Spring:
    ...     k_n_m: float
    >>> require_fields(Spring(-3.0), "positive", "k_n_m")
    Traceback (most recent call last):
    ...
    lvctrl.errors.InputError: k_n_m: got -3.0; allowed: > 0
    """
    test, allowed = RULES[rule]
    for name in names:
        value = getattr(obj, name)
        require(bool(test(value)), name, value, allowed)


def check_finite(name: str, value: Any) -> float:
    """Return ``value`` as a float, or raise if it is not a finite real number."""
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name}: got {value!r}; allowed: a real number") from None
    require(math.isfinite(out), name, value, "a finite number")
    return out


def check_positive(name: str, value: Any, unit: str = "") -> float:
    """Return ``value`` as a float, or raise unless it is finite and > 0."""
    suffix = f" {unit}" if unit else ""
    try:
        out = float(value)
    except (TypeError, ValueError):
        out = math.nan
    require(math.isfinite(out) and out > 0.0, name, value, f"a finite number > 0{suffix}")
    return out


def check_frequency(name: str, value: Any) -> float:
    """Return a frequency in Hz, or raise unless it lies in ``FREQUENCY_RANGE_HZ``.

    >>> check_frequency("isolator_hz", 1e300)
    Traceback (most recent call last):
    ...
    lvctrl.errors.InputError: isolator_hz: got 1e+300; allowed: a frequency 0.1 <= f <= 10000 Hz
    """
    lo, hi = FREQUENCY_RANGE_HZ
    try:
        out = float(value)
    except (TypeError, ValueError):
        out = math.nan
    require(lo <= out <= hi, name, value, f"a frequency {lo:g} <= f <= {hi:g} Hz")
    return out


def check_count(name: str, value: Any, least: int = 0, most: int | None = None) -> int:
    """Return ``value`` as an int, or raise unless it is an integer (not a bool) >= ``least``
    (and, given ``most``, at most that: a count is capped before any work starts).

    >>> check_count("budget", 0, 5)
    Traceback (most recent call last):
    ...
    lvctrl.errors.InputError: budget: got 0; allowed: an integer >= 5
    >>> check_count("n_seeds", 10**11, 2, 100_000)
    Traceback (most recent call last):
    ...
    lvctrl.errors.InputError: n_seeds: got 100000000000; allowed: an integer >= 2, at most 100000
    """
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value >= least
    require(ok and (most is None or value <= most), name, value,
            f"an integer >= {least}" + ("" if most is None else f", at most {most}"))
    return int(value)


def check_flag(name: str, value: Any) -> bool:
    """Return ``value`` if it is a bool (True, False), or raise naming ``name``.

    >>> check_flag("prune", "no")
    Traceback (most recent call last):
    ...
    lvctrl.errors.InputError: prune: got 'no'; allowed: True, False
    """
    require(isinstance(value, (bool, np.bool_)), name, value, "True, False")
    return bool(value)


def check_damping_ratio(name: str, value: Any) -> float:
    """Return a damping ratio, or raise unless it lies in [0, 1)."""
    try:
        out = float(value)
    except (TypeError, ValueError):
        out = math.nan
    require(0.0 <= out < 1.0, name, value, "[0, 1)")
    return out


def _convert(value: Any, hint: Any, where: str, source: str) -> Any:
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise FileFormatError(source, where, f"got {value!r}; expected a number")
        if not math.isfinite(float(value)):
            raise FileFormatError(source, where, f"got {value!r}; expected a finite number")
        if abs(float(value)) > FILE_NUMBER_MAX:
            raise FileFormatError(source, where, f"got {value!r}; allowed: a number of magnitude "
                                  f"<= {FILE_NUMBER_MAX:g} (SI units)")
        return float(value)
    if hint is str:
        if not isinstance(value, str):
            raise FileFormatError(source, where, f"got {value!r}; expected a string")
        return value
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise FileFormatError(source, where, f"got {value!r}; expected an integer")
        return value
    if hint == tuple[int, ...]:
        if not isinstance(value, list) or not all(
            isinstance(v, int) and not isinstance(v, bool) for v in value
        ):
            raise FileFormatError(source, where, f"got {value!r}; expected a list of integers")
        return tuple(value)
    if hint == tuple[float, ...]:
        if not isinstance(value, list) or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in value
        ):
            raise FileFormatError(source, where, f"got {value!r}; expected a list of numbers")
        return tuple(float(v) for v in value)
    raise TypeError(f"unsupported field type {hint!r} at {where}")  # programming error


def table_to_dataclass(cls: type, table: Any, *, source: str, section: str) -> Any:
    """Build the frozen dataclass ``cls`` from one TOML table, key by key.

    Missing and unknown keys are errors naming ``source``, ``[section]`` and the
    allowed keys; values are converted by the field's annotation.  Checks that
    need the whole object live in the dataclass's ``__post_init__`` and raise
    ``ValueError``; those are re-raised as :class:`~lvctrl.errors.FileFormatError`.
    """
    if not isinstance(table, dict):
        raise FileFormatError(source, f"[{section}]", f"got {table!r}; expected a table")
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    hints = get_type_hints(cls)
    unknown = sorted(set(table) - set(fields))
    if unknown:
        raise FileFormatError(
            source,
            f"[{section}] {unknown[0]}",
            f"unknown key; allowed keys are {', '.join(sorted(fields))}",
        )
    kwargs = {}
    for name, field in fields.items():
        if name not in table:
            has_default = (
                field.default is not dataclasses.MISSING
                or field.default_factory is not dataclasses.MISSING
            )
            if has_default:
                continue
            raise FileFormatError(source, f"[{section}] {name}", "missing required key")
        kwargs[name] = _convert(table[name], hints[name], f"[{section}] {name}", source)
    try:
        return cls(**kwargs)
    except FileFormatError:
        raise
    except ValueError as err:
        raise FileFormatError(source, f"[{section}]", str(err)) from None


def read_toml(path: str | Path, what: str) -> dict:
    """Parse a TOML file, with errors that name the file (``what``: "vehicle", "design")."""
    import tomllib

    path = Path(path)
    if not path.is_file():
        if path.is_dir():
            raise FileFormatError(path, "file", f"got a directory; allowed: a {what} file (TOML)")
        if path.exists():  # a device, a pipe, a socket
            raise FileFormatError(path, "file", f"got a special file (a device or a pipe); allowed: a {what} "
                                  "file (TOML)")
        raise FileNotFoundError(f"{what} file {str(path)!r} does not exist")
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except OSError as err:  # a read error, named as one (not "cannot write")
        raise FileFormatError(path, "file", f"cannot read it ({err.strerror or err})") from None
    except tomllib.TOMLDecodeError as err:
        raise FileFormatError(path, "toml", f"not valid TOML ({err})") from None
    except UnicodeDecodeError as err:
        raise FileFormatError(path, "toml", f"not UTF-8 text ({err.reason} at byte {err.start})") from None


def as_time_array(name: str, t: Any) -> np.ndarray:
    """Return ``t`` as a float array, or raise if any element is not finite."""
    try:
        arr = np.asarray(t, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name}: got {t!r}; allowed: real times in s") from None
    require(bool(np.all(np.isfinite(arr))), name, t, "finite times in s")
    return arr


def check_grid(start: float, stop: float, step: float, *, unit: str, what: str,
               max_points: int, names: tuple = ("--from", "--to", "--step")) -> np.ndarray:
    """``start, start + step, ...`` up to ``stop``: a command's first, last and step (their
    option ``names`` in the messages), with ``step`` checked, ``stop >= start`` and at most
    ``max_points`` ``what`` (instants, frequencies) in ``unit``.

    >>> check_grid(0.0, 1.0, 0.5, unit="s", what="instants", max_points=10)
    array([0. , 0.5, 1. ])
    >>> check_grid(0.0, 1.0, 0.01, unit="s", what="instants", max_points=10)
    Traceback (most recent call last):
    ...
    lvctrl.errors.InputError: --step: got 0.01 s, 101 instants from 0 to 1 s; allowed: at most 10 instants (a ...
    """
    first, last, by = names
    check_positive(by, step, unit)
    if stop < start:
        raise InputError(f"{last}: got {stop!r} {unit}; allowed: >= {first} ({start!r} {unit})")
    n = int(np.floor((stop - start) / step + 1e-9)) + 1
    if n > max_points:
        raise InputError(f"{by}: got {step!r} {unit}, {n} {what} from {start:g} to {stop:g} {unit}; "
                         f"allowed: at most {max_points} {what} (a larger {by})")
    return start + step * np.arange(n)


def read_npz(path: str | Path, source: str, where: str) -> dict:
    """The arrays of an ``.npz`` file a vehicle file names (``source``, at entry ``where``),
    or a :class:`~lvctrl.errors.FileFormatError` saying the file is missing or unreadable."""
    try:
        with np.load(path, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}
    except FileNotFoundError:
        raise FileFormatError(source, where, f"{str(path)!r} does not exist") from None
    except (OSError, ValueError) as err:
        raise FileFormatError(source, where, f"{str(path)!r} is not a readable .npz ({err})") from None


def check_table(t, where: str, source: str, allowed: set) -> dict:
    """``t`` if it is a table (dict) of the ``allowed`` keys only, else a
    :class:`~lvctrl.errors.FileFormatError` naming ``source``, the entry and the keys allowed."""
    if not isinstance(t, dict):
        raise FileFormatError(source, where, f"got {t!r}; expected a table")
    unknown = sorted(set(t) - set(allowed))
    if unknown:
        raise FileFormatError(source, f"{where} {unknown[0]}",
                              f"unknown key; allowed keys are {', '.join(sorted(allowed))}")
    return t
