r"""Launcher files: the payload environments a launcher's user's guide publishes at the payload
interface, each number with its source.

A launcher file (``lvctrl/data/launchers/*.toml``, or a user's, which may ``extends`` a shipped
one) holds tables, each with ``source`` (document, edition, table or figure) and
``confidence`` (``"guide"``: read in a copy of the launcher's own guide; ``"secondary"``: a
transcription, a textbook table, or a value the guide's text leaves unclear):

- ``[random.axial]``, ``[random.lateral]``: the random-vibration MPE, breakpoints ``freq_hz`` and
  ``psd_g2_hz`` (log-log straight lines between them) and the ``grms`` the guide states, which
  is checked on load against the exact integral of the breakpoints (:func:`loglog_grms`): more
  than 2 % apart refuses the file, naming both numbers;
- ``[sine.axial]``, ``[sine.lateral]``: the sine MPE (``freq_hz``, ``accel_g``, the payload ``q``
  it assumes, the sweep rate ``sweep_oct_per_min``);
- ``[shock]``: the shock SRS (``freq_hz``, ``srs_g``, ``q``);
- ``[quasi_static]``: load cases (``[[quasi_static.cases]]`` with ``name``, ``axial_g``,
  ``lateral_g``, optionally ``axial_dynamic_g``) by flight event or as the corners of the
  design-load-factor envelope, with the ``sign_convention`` stated and ``compression`` the sign
  (``"positive"`` or ``"negative"``) of an axial load factor that presses the payload onto its
  adapter;
- ``[frequency]``: the fundamental-frequency requirement (``axial_min_hz``, ``lateral_min_hz``);
- ``[rules]``: the test rules: margins over the MPE (dB) and durations (s) of acceptance,
  protoflight and qualification random tests, the sine test factors and sweep rates, the shock
  margins, whether the NASA-STD-7001 workmanship minimum applies, the force-limit ``C^2`` and
  the deepest notch allowed.

Shipped: ``falcon9-rideshare`` (random, sine, shock, rules), ``falcon9`` (the design-load-factor
envelope, the lateral equivalent sine), ``ariane5`` and ``atlas-v`` (quasi-static tables by flight
event, a textbook's).  :func:`load_launcher` reads one by name or path.

>>> rs = load_launcher("falcon9-rideshare")
>>> round(rs.random["axial"].grms(), 3), rs.random["axial"].grms_stated
(5.568, 5.57)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from .._validation import check_table, read_toml
from ..errors import FileFormatError, InputError

__all__ = ["Launcher", "RandomTable", "SineTable", "ShockTable", "LoadCase", "QuasiStatic", "Frequency",
           "TestRules", "Sourced", "load_launcher", "shipped_launchers", "loglog_grms", "loglog_at", "CONFIDENCE",
           "GRMS_TOLERANCE", "AXES"]

#: how a number was read: in a copy of the launcher's guide, or second-hand (or unclear in the text)
CONFIDENCE = ("guide", "secondary")
#: a stated Grms further than this (relative) from its breakpoints' integral refuses the file
GRMS_TOLERANCE = 0.02
#: the axes a random or sine table is given for
AXES = ("axial", "lateral")
#: the deepest ``extends`` chain of launcher files
MAX_EXTENDS = 8


def loglog_at(freq_hz, level, f) -> np.ndarray:
    """The level of straight lines in log-log through ``(freq_hz, level)`` at ``f`` (0 outside)."""
    x, y = np.log(np.asarray(freq_hz, dtype=float)), np.log(np.asarray(level, dtype=float))
    f = np.asarray(f, dtype=float)
    with np.errstate(divide="ignore"):
        out = np.exp(np.interp(np.log(f), x, y))
    return np.where((f >= freq_hz[0]) & (f <= freq_hz[-1]), out, 0.0)


def loglog_grms(freq_hz, psd_g2_hz) -> float:
    r"""The RMS (g) of a PSD of straight lines in log-log: the exact integral of each power-law
    segment, :math:`\int_{f_1}^{f_2} a_1 (f/f_1)^b\,df`, ``b = log(a2/a1) / log(f2/f1)``.

    >>> round(loglog_grms([20, 50, 700, 800, 925, 2000], [0.01, 0.015, 0.015, 0.03, 0.03, 0.00644]), 4)
    5.5678
    """
    total = 0.0
    for f1, f2, a1, a2 in zip(freq_hz[:-1], freq_hz[1:], psd_g2_hz[:-1], psd_g2_hz[1:]):
        b = math.log(a2 / a1) / math.log(f2 / f1)
        total += a1 * f1 * (math.log(f2 / f1) if abs(b + 1) < 1e-12 else ((f2 / f1) ** (b + 1) - 1) / (b + 1))
    return math.sqrt(total)


@dataclass(frozen=True)
class Sourced:
    """Where a table's numbers come from: every launcher table is one.

    Attributes
    ----------
    source : str
        The document, edition and table or figure the numbers were read in.
    confidence : str
        One of :data:`CONFIDENCE`.
    """

    source: str
    confidence: str

    def __post_init__(self):
        if not isinstance(self.source, str) or not self.source.strip():
            raise InputError(f"source: got {self.source!r}; allowed: the document, edition and table the numbers "
                             "come from")
        if self.confidence not in CONFIDENCE:
            raise InputError(f"confidence: got {self.confidence!r}; allowed: {', '.join(CONFIDENCE)}")


def _breakpoints(name: str, freq, level, unit: str) -> tuple[tuple, tuple]:
    f, v = np.asarray(freq, dtype=float), np.asarray(level, dtype=float)
    if f.ndim != 1 or f.size < 2 or f.shape != v.shape:
        raise InputError(f"{name}: got {f.size} frequencies and {v.size} levels; allowed: two or more of each, as "
                         "many levels as frequencies")
    if not np.all(np.isfinite(f)) or np.any(f <= 0) or np.any(np.diff(f) <= 0):
        raise InputError(f"{name}: got freq_hz {f.tolist()}; allowed: frequencies > 0 Hz, increasing")
    if not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise InputError(f"{name}: got levels {v.tolist()}; allowed: levels > 0 {unit}")
    return tuple(float(x) for x in f), tuple(float(x) for x in v)


@dataclass(frozen=True)
class RandomTable(Sourced):
    """A random-vibration MPE of one axis: ``psd_g2_hz`` (g^2/Hz) at ``freq_hz``, log-log between.

    Attributes
    ----------
    axis : str
        ``axial`` or ``lateral``.
    freq_hz, psd_g2_hz : tuple of float
        The breakpoints, Hz and g^2/Hz.
    grms_stated : float or None
        The Grms the guide states (checked against :meth:`grms` on load).
    source, confidence : str
        Where the numbers come from, and how sure (:data:`CONFIDENCE`).
    """

    axis: str = "axial"
    freq_hz: tuple = ()
    psd_g2_hz: tuple = ()
    grms_stated: float | None = None

    def __post_init__(self):
        super().__post_init__()
        f, v = _breakpoints(f"random.{self.axis}", self.freq_hz, self.psd_g2_hz, "g^2/Hz")
        object.__setattr__(self, "freq_hz", f)
        object.__setattr__(self, "psd_g2_hz", v)
        if self.grms_stated is not None:
            mine = self.grms()
            if abs(mine / float(self.grms_stated) - 1.0) > GRMS_TOLERANCE:
                raise InputError(f"random.{self.axis} grms: got {self.grms_stated:g} stated, while its breakpoints "
                                 f"integrate to {mine:.4g} Grms ({100 * (mine / self.grms_stated - 1):+.1f} %); "
                                 f"allowed: within {100 * GRMS_TOLERANCE:g} % (a mistyped breakpoint or Grms?)")

    def grms(self) -> float:
        """The exact Grms of the breakpoints (:func:`loglog_grms`)."""
        return loglog_grms(self.freq_hz, self.psd_g2_hz)

    def at(self, f) -> np.ndarray:
        """The PSD (g^2/Hz) at ``f`` (0 outside the breakpoints)."""
        return loglog_at(self.freq_hz, self.psd_g2_hz, f)


@dataclass(frozen=True)
class SineTable(Sourced):
    """A sine MPE of one axis: ``accel_g`` (g, peak) at ``freq_hz`` (log-log between), for a
    payload of quality factor ``q``; swept at ``sweep_oct_per_min``."""

    axis: str = "axial"
    freq_hz: tuple = ()
    accel_g: tuple = ()
    q: float = 10.0
    sweep_oct_per_min: float = 2.0

    def __post_init__(self):
        super().__post_init__()
        f, v = _breakpoints(f"sine.{self.axis}", self.freq_hz, self.accel_g, "g")
        object.__setattr__(self, "freq_hz", f)
        object.__setattr__(self, "accel_g", v)
        for name in ("q", "sweep_oct_per_min"):
            x = getattr(self, name)
            if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x) or x <= 0:
                raise InputError(f"sine.{self.axis} {name}: got {x!r}; allowed: a number > 0")

    def at(self, f) -> np.ndarray:
        """The sine amplitude (g) at ``f`` (0 outside the breakpoints)."""
        return loglog_at(self.freq_hz, self.accel_g, f)


@dataclass(frozen=True)
class ShockTable(Sourced):
    """A shock SRS (absolute acceleration, g, at quality factor ``q``) at ``freq_hz``."""

    freq_hz: tuple = ()
    srs_g: tuple = ()
    q: float = 10.0

    def __post_init__(self):
        super().__post_init__()
        f, v = _breakpoints("shock", self.freq_hz, self.srs_g, "g")
        object.__setattr__(self, "freq_hz", f)
        object.__setattr__(self, "srs_g", v)
        if isinstance(self.q, bool) or not isinstance(self.q, (int, float)) or not self.q > 0.5:
            raise InputError(f"shock q: got {self.q!r}; allowed: a quality factor > 0.5")

    def at(self, f) -> np.ndarray:
        """The SRS (g) at ``f`` (0 outside the breakpoints)."""
        return loglog_at(self.freq_hz, self.srs_g, f)


@dataclass(frozen=True)
class LoadCase:
    """A quasi-static load case: the payload CG's axial and lateral load factors (g), and the
    dynamic part a table gives beside the axial static one (its magnitude added to it)."""

    name: str
    axial_g: float
    lateral_g: float
    axial_dynamic_g: float = 0.0

    @property
    def axial_limit_g(self) -> float:
        """The axial load factor's largest magnitude in the case, g: static plus dynamic."""
        return abs(self.axial_g) + abs(self.axial_dynamic_g)

    @property
    def axial_worst_g(self) -> float:
        """The static axial load factor with the dynamic part added in its direction, g (the
        worst sag: a transient slower than the isolator loads it as a static one)."""
        return math.copysign(self.axial_limit_g, self.axial_g) if self.axial_g else abs(self.axial_dynamic_g)


@dataclass(frozen=True)
class QuasiStatic(Sourced):
    """Quasi-static load cases (by flight event, or the corners of a design-load-factor
    envelope), with their sign convention."""

    cases: tuple = ()
    sign_convention: str = ""
    kind: str = "events"
    compression: str = "positive"

    def __post_init__(self):
        super().__post_init__()
        if self.compression not in ("positive", "negative"):
            raise InputError(f"quasi_static compression: got {self.compression!r}; allowed: 'positive' or 'negative' "
                             "(the sign of an axial load factor that presses the payload onto its adapter)")
        if not self.cases:
            raise InputError("quasi_static cases: got none; allowed: one or more [[quasi_static.cases]]")
        if not self.sign_convention:
            raise InputError("quasi_static sign_convention: missing; allowed: what a positive axial g means")
        if self.kind not in ("events", "envelope"):
            raise InputError(f"quasi_static kind: got {self.kind!r}; allowed: 'events', 'envelope'")

    def compression_positive(self) -> tuple:
        """The cases with the axial load factors signed positive in compression (the payload
        pressed onto its adapter, the isolator squeezed), whatever the file's convention."""
        if self.compression == "positive":
            return self.cases
        return tuple(LoadCase(c.name, -c.axial_g, c.lateral_g, c.axial_dynamic_g) for c in self.cases)

    def limits(self) -> tuple[float, float]:
        """The largest axial and lateral load factors (g, magnitudes) over the cases: the design
        load factors a sine test is notched to."""
        return (max(c.axial_limit_g for c in self.cases), max(abs(c.lateral_g) for c in self.cases))


@dataclass(frozen=True)
class Frequency(Sourced):
    """The fundamental-frequency requirement (Hz) of the payload on the launcher."""

    axial_min_hz: float = 0.0
    lateral_min_hz: float = 0.0


@dataclass(frozen=True)
class TestRules(Sourced):
    """The test rules: each random test's margin over the MPE (dB) and duration (s, per axis),
    the sine test's factor on the MPE and sweep rate, the shock test's margin, whether the
    NASA-STD-7001 workmanship minimum applies, the force-limit ``C^2`` and the deepest notch."""

    random_db: dict = field(default_factory=dict)
    random_duration_s: dict = field(default_factory=dict)
    sine_factor: dict = field(default_factory=dict)
    sine_oct_per_min: dict = field(default_factory=dict)
    shock_db: dict = field(default_factory=dict)
    workmanship: bool = True
    force_limit_c2: float = 2.0
    max_notch_db: float = math.inf

    LEVELS = ("acceptance", "protoflight", "qualification")


@dataclass(frozen=True)
class Launcher:
    """A launcher's payload environments (module notes).

    Attributes
    ----------
    name, title : str
        Its name (the file's stem for a shipped one) and what it is.
    random, sine : dict of str to RandomTable, SineTable
        By axis (both axes, or none).
    shock : ShockTable or None
    quasi_static : QuasiStatic or None
    frequency : Frequency or None
    rules : TestRules or None
    documents : dict
        The documents the sources cite, by key: what each is, its edition and where it was read.
    source : str
        The file.
    """

    name: str
    title: str
    random: dict
    sine: dict
    shock: ShockTable | None
    quasi_static: QuasiStatic | None
    frequency: Frequency | None
    rules: TestRules | None
    documents: dict
    source: str = "<memory>"

    def holds(self) -> list[str]:
        """What the file gives, for ``lvctrl launchers``.

        Returns
        -------
        list of str
            One line per environment table the file gives.
        """
        out = []
        if self.random:
            out.append("random " + "/".join(f"{a} {t.grms():.2f} Grms" for a, t in self.random.items()))
        if self.sine:
            out.append("sine " + "/".join(f"{a} {min(t.freq_hz):g}-{max(t.freq_hz):g} Hz"
                                          for a, t in self.sine.items()))
        if self.shock is not None:
            out.append(f"shock SRS {self.shock.freq_hz[0]:g}-{self.shock.freq_hz[-1]:g} Hz")
        if self.quasi_static is not None:
            out.append(f"quasi-static {len(self.quasi_static.cases)} {self.quasi_static.kind}")
        if self.frequency is not None:
            out.append("frequency requirement")
        if self.rules is not None:
            out.append("test rules")
        return out


    def tables(self) -> list[tuple[str, object]]:
        """``(name, table)`` of every table the file gives (``random.axial``, ``shock`` ...).

        Returns
        -------
        list of (str, object)
            Each table's name and its data.
        """
        out = [(f"random.{a}", t) for a, t in self.random.items()] + [(f"sine.{a}", t) for a, t in self.sine.items()]
        for name in ("shock", "quasi_static", "frequency", "rules"):
            if getattr(self, name) is not None:
                out.append((name, getattr(self, name)))
        return out

    def sources(self) -> list[str]:
        """Each table's source and confidence, then the documents cited: ``lvctrl launchers NAME``.

        Returns
        -------
        list of str
            The lines, one per table, then one per document.
        """
        out = [f"{name}: {t.source} [{t.confidence}]" for name, t in self.tables()]
        for key, doc in self.documents.items():
            out.append(f"document {key}: " + "; ".join(f"{k} {v}" for k, v in doc.items()))
        return out + [f"file: {self.source}"]


def shipped_launchers() -> list[str]:
    """The names of the shipped launcher files.

    Returns
    -------
    list of str
        Sorted: ``ariane5``, ``atlas-v``, ``falcon9``, ``falcon9-rideshare``.
    """
    folder = resources.files("lvctrl") / "data" / "launchers"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def _raw(name_or_path, here: Path | None) -> tuple[dict, str]:
    if isinstance(name_or_path, str) and name_or_path in shipped_launchers() and not Path(name_or_path).exists():
        ref = resources.files("lvctrl") / "data" / "launchers" / f"{name_or_path}.toml"
        with resources.as_file(ref) as real:
            return read_toml(real, "launcher"), f"lvctrl/data/launchers/{name_or_path}.toml"
    path = Path(name_or_path)
    if not path.is_absolute() and here is not None and not path.exists():
        path = here / path
    if not path.exists() and path.suffix != ".toml":
        raise InputError(f"launcher: got {str(name_or_path)!r}; allowed: a launcher file or a shipped launcher "
                         f"({', '.join(shipped_launchers())})")
    return read_toml(path, "launcher"), str(path)


def _merged(data: dict, source: str, depth: int = 0) -> dict:
    """``data`` over the launcher it ``extends`` (table by table)."""
    from ..model._documents import merge_tables

    if "extends" not in data:
        return data
    if depth >= MAX_EXTENDS:
        raise FileFormatError(source, "extends", f"got a chain of more than {MAX_EXTENDS} files; allowed: fewer")
    here = Path(source).parent if Path(source).is_file() else None
    try:
        parent, parent_source = _raw(str(data["extends"]), here)
    except (FileNotFoundError, ValueError) as err:
        raise FileFormatError(source, "extends", str(err)) from None
    return merge_tables(_merged(parent, parent_source, depth + 1), {k: v for k, v in data.items() if k != "extends"})


def _table(cls, t, where: str, source: str, **extra):
    """``cls`` from the TOML table ``t`` (its keys checked), a :class:`FileFormatError` naming
    ``where`` for a bad value."""
    names = [f.name for f in cls.__dataclass_fields__.values() if f.init]
    keys = {n if n != "grms_stated" else "grms" for n in names} - set(extra)
    t = check_table(t, where, source, keys)
    kwargs = {("grms_stated" if k == "grms" else k): v for k, v in t.items()}
    try:
        return cls(**kwargs, **extra)
    except (TypeError, ValueError) as err:
        raise FileFormatError(source, where, str(err)) from None


def launcher_from_dict(data: dict, source: str = "<dict>") -> Launcher:
    """A :class:`Launcher` from a parsed launcher file (its ``extends`` resolved), every table
    checked; a :class:`~lvctrl.errors.FileFormatError` names the file, the table and the value."""
    data = _merged(data, source)
    allowed = {"name", "title", "documents", "random", "sine", "shock", "quasi_static", "frequency", "rules"}
    check_table(data, "launcher", source, allowed)
    for key in ("name", "title"):
        if not isinstance(data.get(key), str) or not data[key]:
            raise FileFormatError(source, key, f"got {data.get(key)!r}; allowed: a non-empty string")
    by_axis = {}
    for section, cls in (("random", RandomTable), ("sine", SineTable)):
        tables = data.get(section, {})
        check_table(tables, f"[{section}]", source, set(AXES))
        if section == "random" and tables and set(tables) != set(AXES):
            missing = sorted(set(AXES) - set(tables))[0]
            raise FileFormatError(source, f"[{section}.{missing}]", "missing; allowed: both axes (axial and lateral; "
                                  "the same table for all axes is given twice)")
        by_axis[section] = {axis: _table(cls, tables[axis], f"[{section}.{axis}]", source, axis=axis)
                            for axis in AXES if axis in tables}
    shock = _table(ShockTable, data["shock"], "[shock]", source) if "shock" in data else None
    qs = None
    if "quasi_static" in data:
        t = dict(check_table(data["quasi_static"], "[quasi_static]", source,
                             {"cases", "sign_convention", "kind", "source", "confidence", "compression"}))
        cases = []
        for i, c in enumerate(t.pop("cases", [])):
            c = check_table(c, f"[[quasi_static.cases]][{i}]", source, {"name", "axial_g", "lateral_g",
                                                                           "axial_dynamic_g"})
            try:
                keys = ("axial_g", "lateral_g", "axial_dynamic_g")
                if not all(isinstance(c.get(k, 0.0), (int, float)) and not isinstance(c.get(k, 0.0), bool)
                           and math.isfinite(c.get(k, 0.0)) for k in keys) or not {"axial_g", "lateral_g"} <= set(c):
                    raise InputError(f"got axial_g {c.get('axial_g')!r}, lateral_g {c.get('lateral_g')!r}; allowed: "
                                     "finite load factors, g")
                cases.append(LoadCase(str(c.get("name", f"case {i}")), float(c["axial_g"]), float(c["lateral_g"]),
                                      float(c.get("axial_dynamic_g", 0.0))))
            except ValueError as err:
                raise FileFormatError(source, f"[[quasi_static.cases]][{i}]", str(err)) from None
        try:
            qs = QuasiStatic(cases=tuple(cases), **t)
        except (TypeError, ValueError) as err:
            raise FileFormatError(source, "[quasi_static]", str(err)) from None
    freq = _table(Frequency, data["frequency"], "[frequency]", source) if "frequency" in data else None
    rules = _table(TestRules, data["rules"], "[rules]", source) if "rules" in data else None
    documents = data.get("documents", {})
    return Launcher(name=data["name"], title=data["title"], random=by_axis["random"], sine=by_axis["sine"],
                    shock=shock, quasi_static=qs, frequency=freq, rules=rules, documents=dict(documents),
                    source=source)


def load_launcher(name_or_path) -> Launcher:
    """A launcher file by path, or a shipped one by name (:func:`shipped_launchers`).

    Parameters
    ----------
    name_or_path : str or path
        ``"falcon9-rideshare"``, ``"falcon9"``, ``"ariane5"``, ``"atlas-v"``, or a file.

    Returns
    -------
    Launcher

    Raises
    ------
    ValueError
        An unknown name (the shipped ones listed); a :class:`~lvctrl.errors.FileFormatError`
        for a file that is not a valid launcher.
    """
    if isinstance(name_or_path, Launcher):
        return name_or_path
    if not isinstance(name_or_path, (str, Path)):
        raise InputError(f"launcher: got {type(name_or_path).__name__}; allowed: a launcher's name or file")
    data, source = _raw(name_or_path, None)
    return launcher_from_dict(data, source)
