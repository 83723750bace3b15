r"""What a tune may change and what it is scored on: free parameters, objectives, constraints.

**Free parameters** (:func:`free_parameters`) are named numbers of a design:

- any numeric field of its controller's spec, through the controller registry (a PID's ``kp``,
  ``ki``, ``kd``, ``derivative_filter_hz``, ``integrator_leak_hz``; an LQR/LQG's weights and
  noise intensities; a PPF's filters as ``filter1_freq_hz``, ``filter1_damping_ratio``,
  ``filter1_gain``, ... numbered from 1), so a new controller type is tunable without new code;
- a gain schedule's points as ``<field>@<t_s>`` (``kp@60`` is the point at 60 s's ``kp``);
- the isolator's ``isolator_hz`` and ``isolator_damping``, and the sensor's ``washout_hz``;
- the parameters of a user's own controller: any other name, with ``controller=f`` where
  ``f(**values)`` returns a python-control system (:func:`~lvctrl.studies._tune.tune`).

Each has bounds; where they span a decade or more and are positive the search runs on the
logarithm.  Default bounds around a positive start: a decade either way for gains and
weights, a factor 3 for frequencies, 0.005-0.7 for the isolator's damping ratio; a start of 0
needs bounds given.

**Objectives** (:func:`parse_objective`) are run metrics (:data:`lvctrl.sim._metrics.metrics.RUN_METRICS`,
the axial ones, or the short names ``payload``, ``sub``, ``force`` (the total RMS, static push
included), ``vibration_force`` (the RMS about the mean), ``stroke``, ``power``) as
``<metric>_mean`` or ``<metric>_p95`` (the log-normal P95/50 over the seeds,
:func:`lvctrl.studies._mpe.tolerance_limit`), or a weighted sum ``0.7*payload_p95+0.3*sub_p95``;
``payload_srs`` and ``sub_srs`` are the peak shock response over a band of a window
(:class:`ShockBand`, the staging window 80-83 s by default).

**Constraints** (:func:`parse_constraints`) are upper limits on the P95/50 of run metrics
(``actuator_rms_n`` the total force, ``actuator_vibration_rms_n`` the vibration force about its
mean, ``peak_stroke_m``, ``actuator_peak_n``, ``actuator_power_rms_w``,
``sub_rms_g``, ...) and lower limits on the frozen margins over the flight
(``min_phase_margin_deg``, ``min_gain_margin_db`` and the symmetric disk margin's
``min_disk_gain_margin_db``, ``min_disk_phase_margin_deg``); a design must also be stable on every
seed (the flight's verdict), inside the fairing envelope and above the GN&C floor.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass

import numpy as np

from ..design._files import Design
from ..design._schedule import SchedulePoint
from ..design._specs import PPFSpec
from ..errors import InputError
from ..sim._metrics.metrics import RUN_METRICS

__all__ = ["FreeParameter", "free_parameters", "apply_values", "Objective", "parse_objective", "weighted_terms",
           "parse_constraints", "metric_name", "METRIC_ALIASES", "SRS_METRICS", "ShockBand", "STATISTICS",
           "CONSTRAINT_MARGINS", "tunable_names"]

#: short names of the run metrics an objective may use
METRIC_ALIASES = {"payload": "payload_rms_g", "sub": "sub_rms_g", "force": "actuator_rms_n",
                  "vibration_force": "actuator_vibration_rms_n", "stroke": "peak_stroke_m",
                  "power": "actuator_power_rms_w"}
#: the shock metrics: a component's peak SRS over a band of natural frequencies (:class:`ShockBand`)
SRS_METRICS = {"payload_srs": "payload_srs_g", "sub_srs": "sub_srs_g"}
#: how an objective term reduces a metric over the seeds
STATISTICS = ("mean", "p95")
#: the constraints on the frozen loop's margins over the flight (lower limits)
CONSTRAINT_MARGINS = ("min_phase_margin_deg", "min_gain_margin_db", "min_disk_gain_margin_db",
                      "min_disk_phase_margin_deg")

_DESIGN_FIELDS = ("isolator_hz", "isolator_damping", "washout_hz")
_FILTER = re.compile(r"filter([1-9][0-9]*)_(freq_hz|damping_ratio|gain)$")


def _axial_metrics() -> tuple:
    return tuple(m.name for m in RUN_METRICS if m.axis == "axial")


@dataclass(frozen=True)
class FreeParameter:
    """One free number: its ``name``, bounds ``lo``-``hi``, ``start`` value and whether the
    search runs on its logarithm (``log``)."""

    name: str
    lo: float
    hi: float
    start: float
    log: bool

    def __post_init__(self):
        if not (math.isfinite(self.lo) and math.isfinite(self.hi) and self.lo < self.hi):
            raise InputError(f"free {self.name!r}: bounds {self.lo:g}:{self.hi:g}; allowed: finite lo < hi")
        if not self.lo <= self.start <= self.hi:
            raise InputError(f"free {self.name!r}: bounds {self.lo:g}:{self.hi:g} exclude the start "
                             f"{self.start:g}; allowed: bounds around the design's value")
        if self.log and self.lo <= 0:
            raise InputError(f"free {self.name!r}: log scaling with lo = {self.lo:g}; allowed: lo > 0")

    def value(self, u: float) -> float:
        """The value at ``u`` in [0, 1] of the search's unit interval (the start's point gives
        the start exactly, not its round trip through the logarithm)."""
        u = min(max(float(u), 0.0), 1.0)
        if u == self.unit(self.start):
            return float(self.start)
        if self.log:
            return float(math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo))))
        return float(self.lo + u * (self.hi - self.lo))

    def unit(self, value: float) -> float:
        """The inverse of :meth:`value`."""
        if self.log:
            return (math.log(value) - math.log(self.lo)) / (math.log(self.hi) - math.log(self.lo))
        return (value - self.lo) / (self.hi - self.lo)


def _spec_fields(spec) -> list[str]:
    """The numeric fields of a controller spec a tune may free (PPF filters by number)."""
    if spec is None:
        return []
    if isinstance(spec, PPFSpec):
        return [f"filter{i + 1}_{f}" for i in range(len(spec.filters))
                for f in ("freq_hz", "damping_ratio", "gain")]
    return [f.name for f in dataclasses.fields(spec)
            if isinstance(getattr(spec, f.name), (int, float)) and not isinstance(getattr(spec, f.name), bool)]


def tunable_names(design: Design) -> list[str]:
    """Every free parameter name ``design`` has (not counting a user controller's); a gain
    schedule's points, not its base ``[controller]`` (which does not fly)."""
    names = list(_DESIGN_FIELDS) + ([] if design.schedule else _spec_fields(design.controller))
    for p in design.schedule:
        names += [f"{n}@{p.t_s:g}" for n in _spec_fields(p.controller)]
    return names


def _spec_get(spec, field: str) -> float:
    m = _FILTER.match(field)
    if m and isinstance(spec, PPFSpec):
        return float(getattr(spec.filters[int(m.group(1)) - 1], m.group(2)))
    return float(getattr(spec, field))


def _spec_set(spec, field: str, value: float):
    m = _FILTER.match(field)
    if m and isinstance(spec, PPFSpec):
        i = int(m.group(1)) - 1
        filters = list(spec.filters)
        filters[i] = dataclasses.replace(filters[i], **{m.group(2): value})
        return dataclasses.replace(spec, filters=tuple(filters))
    return dataclasses.replace(spec, **{field: value})


def _point(design: Design, name: str) -> tuple[int | None, str]:
    """(schedule point index or None, spec field) of a controller parameter name."""
    if "@" not in name:
        return None, name
    field, at = name.split("@", 1)
    for i, p in enumerate(design.schedule):
        if f"{p.t_s:g}" == at or (_is_number(at) and float(at) == p.t_s):
            return i, field
    raise InputError(f"free {name!r}: the design has no schedule point at {at} s; allowed: "
                     + (", ".join(f"@{p.t_s:g}" for p in design.schedule) or "no @ (the design has no schedule)"))


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def design_value(design: Design, name: str) -> float:
    """The design's value of a free parameter ``name``."""
    if name == "isolator_hz":
        return float(design.isolator.freq_hz)
    if name == "isolator_damping":
        return float(design.isolator.damping_ratio)
    if name == "washout_hz":
        return float(design.sensor.washout_hz)
    i, field = _point(design, name)
    spec = design.controller if i is None else design.schedule[i].controller
    return _spec_get(spec, field)


def apply_values(design: Design, values: dict) -> Design:
    """``design`` with the free parameters ``values`` (name -> value) set; the names of a
    user's controller's parameters are left to it (not design fields: ignored here)."""
    known = set(tunable_names(design))
    iso, sensor, ctrl, schedule = design.isolator, design.sensor, design.controller, list(design.schedule)
    for name, v in values.items():
        if name not in known:
            continue
        if name == "isolator_hz":
            iso = dataclasses.replace(iso, freq_hz=v)
        elif name == "isolator_damping":
            iso = dataclasses.replace(iso, damping_ratio=v)
        elif name == "washout_hz":
            sensor = dataclasses.replace(sensor, washout_hz=v)
        else:
            i, field = _point(design, name)
            if i is None:
                ctrl = _spec_set(ctrl, field, v)
            else:
                schedule[i] = SchedulePoint(schedule[i].t_s, _spec_set(schedule[i].controller, field, v))
    return dataclasses.replace(design, isolator=iso, sensor=sensor, controller=ctrl, schedule=tuple(schedule))


def _default_bounds(name: str, v: float) -> tuple[float, float]:
    if name == "isolator_damping":
        return min(0.005, v), max(0.7, v)
    if v <= 0:
        raise InputError(f"free {name!r}: its start is {v:g}, so there are no default bounds; allowed: "
                         f"bounds given, e.g. {{'{name}': (0.0, 1.0)}} (or {name}=0:1 on the command line)")
    field = name.split("@")[0]
    if field.endswith("damping_ratio"):
        return v / 10.0, min(0.95, 10.0 * v)
    if field.endswith("_hz"):
        return v / 3.0, 3.0 * v
    return v / 10.0, 10.0 * v


def free_parameters(design: Design, free, *, own: bool = False) -> tuple[FreeParameter, ...]:
    """The :class:`FreeParameter` s of ``free`` on ``design``.

    ``free``: names (a list, or a comma-separated string) with default bounds, or a dict
    ``name -> None | (lo, hi) | (lo, hi, start)``.  ``own``: a user's controller takes the
    names that are not the design's (they need bounds; their start is the bounds' geometric or
    arithmetic middle unless given).  A bound pair whose ratio is 10 or more (both positive) is
    searched on the logarithm.

    >>> from lvctrl.design._controllers import shipped_design
    >>> [(p.name, round(p.lo, 3), round(p.hi, 3), p.log) for p in
    ...  free_parameters(shipped_design("pid_32hz"), "kp,isolator_damping")]
    [('kp', 7.779, 777.9, True), ('isolator_damping', 0.005, 0.7, True)]
    """
    if isinstance(free, str):
        free = [n.strip() for n in free.split(",") if n.strip()]
    if isinstance(free, (list, tuple)):
        free = {n: None for n in free}
    if not isinstance(free, dict) or not free:
        raise InputError(f"free: got {free!r}; allowed: one or more parameter names (or a dict of bounds)")
    names = tunable_names(design)
    out = []
    for name, bounds in free.items():
        if not isinstance(name, str):
            raise InputError(f"free: got the name {name!r}; allowed: strings")
        mine = name in names or (("@" in name) and name.split("@")[0] in _spec_fields(design.controller))
        if not mine and not own:
            raise InputError(f"free {name!r}: not a parameter of design {design.name!r}; allowed: "
                             + ", ".join(names) + " (or a user controller's parameters with controller=)")
        if bounds is not None and (not isinstance(bounds, (tuple, list)) or len(bounds) not in (2, 3)
                                   or not all(isinstance(b, (int, float)) and not isinstance(b, bool)
                                              for b in bounds)):
            raise InputError(f"free {name!r}: bounds {bounds!r}; allowed: (lo, hi) or (lo, hi, start), numbers")
        if mine:
            start = design_value(design, name)
            lo, hi = (float(bounds[0]), float(bounds[1])) if bounds is not None else _default_bounds(name, start)
            if bounds is not None and len(bounds) == 3:
                raise InputError(f"free {name!r}: a design parameter starts at the design's value "
                                 f"({start:g}); allowed: (lo, hi)")
        else:
            if bounds is None:
                raise InputError(f"free {name!r}: a user controller's parameter needs bounds; allowed: (lo, hi)")
            lo, hi = float(bounds[0]), float(bounds[1])
            start = (float(bounds[2]) if len(bounds) == 3
                     else math.sqrt(lo * hi) if lo > 0 and hi / lo >= 10 else 0.5 * (lo + hi))
        p = FreeParameter(name, lo, hi, start, log=bool(lo > 0 and hi / lo >= 10.0))
        if mine:
            for v in (p.lo, p.hi):  # the spec's own checks (a damping ratio below 1, ...)
                try:
                    apply_values(design, {name: v})
                except ValueError as err:
                    raise InputError(f"free {name!r}: bounds {lo:g}:{hi:g} leave what the design allows "
                                     f"({err})") from None
        out.append(p)
    return tuple(out)


@dataclass(frozen=True)
class Objective:
    """A weighted sum of run-metric statistics over the seeds: ``terms`` of
    ``(weight, metric, statistic)``, ``statistic`` one of :data:`STATISTICS`."""

    terms: tuple

    @property
    def text(self) -> str:
        return "+".join((f"{w:g}*" if w != 1 else "") + f"{m}_{s}" for w, m, s in self.terms)

    @property
    def metrics(self) -> tuple:
        return tuple(dict.fromkeys(m for _, m, _ in self.terms))

    def covers(self, stats: dict) -> bool:
        """Whether ``stats`` hold every term (a candidate not flown to the end has none)."""
        return all(f"{m}_{s}" in stats for _, m, s in self.terms)

    def of(self, stats: dict) -> float:
        """The objective's value from ``stats`` (``<metric>_<statistic>`` -> value)."""
        return float(sum(w * stats[f"{m}_{s}"] for w, m, s in self.terms))


def metric_name(name: str, what: str) -> str:
    """The run metric ``name`` stands for (a short name of :data:`METRIC_ALIASES`, a run
    metric's own, or a shock band's :data:`SRS_METRICS`), or a ValueError naming ``what``."""
    metric = METRIC_ALIASES.get(name, SRS_METRICS.get(name, name))
    if metric not in _axial_metrics() and metric not in SRS_METRICS.values():
        raise InputError(f"{what}: {name!r} is not a run metric; allowed: "
                         + ", ".join(list(METRIC_ALIASES) + list(SRS_METRICS) + list(_axial_metrics())))
    return metric


@dataclass(frozen=True)
class ShockBand:
    """What the shock metrics (:data:`SRS_METRICS`) of a flight are: the peak of the
    component's absolute-acceleration SRS (g, quality factor ``q``) over the natural
    frequencies in ``band_hz`` (Hz), from the flight's dense records over ``window_s`` (s,
    :func:`lvctrl.studies._runs.flight_srs`); default the staging window 80-83 s, 5-640 Hz.

    Parameters
    ----------
    window_s : (float, float)
        The window the spectra are taken over, s (inside the span flown).
    band_hz : (float, float)
        The natural frequencies whose peak counts, Hz.
    q : float
        The quality factor (> 0.5; 10 by custom).
    """

    window_s: tuple = (80.0, 83.0)
    band_hz: tuple = (5.0, 640.0)
    q: float = 10.0

    def __post_init__(self):
        from ..sim._metrics.metrics import SRS_TOP_HZ

        for name in ("window_s", "band_hz"):
            try:
                object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
            except (TypeError, ValueError):
                raise InputError(f"{name}: got {getattr(self, name)!r}; allowed: two numbers") from None
        w, b = self.window_s, self.band_hz
        if not (len(w) == 2 and all(np.isfinite(w)) and w[0] < w[1]):
            raise InputError(f"window_s: got {w!r}; allowed: (start, end) s, start < end")
        if not (len(b) == 2 and all(np.isfinite(b)) and 0 < b[0] < b[1] and b[0] < SRS_TOP_HZ):
            raise InputError(f"band_hz: got {b!r}; allowed: (lo, hi) Hz, 0 < lo < hi, lo < {SRS_TOP_HZ:g}")
        if not (np.isfinite(self.q) and self.q > 0.5):
            raise InputError(f"q: got {self.q!r}; allowed: a quality factor > 0.5")

    def peak_g(self, freq_hz, srs_g) -> float:
        """The largest of ``srs_g`` at the ``freq_hz`` inside the band.

        Parameters
        ----------
        freq_hz : array_like
            The spectrum's natural frequencies, Hz.
        srs_g : array_like
            The spectrum, g.

        Returns
        -------
        float
            The peak inside the band, g.
        """
        f, v = np.asarray(freq_hz), np.asarray(srs_g)
        inside = (f >= self.band_hz[0]) & (f <= self.band_hz[1])
        return float(np.max(v[inside])) if np.any(inside) else float("nan")


def weighted_terms(objective, term, syntax: str, example: str) -> Objective:
    """An :class:`Objective` from a weighted sum ``"0.7*a+0.3*b"`` or a dict ``{"a": 0.7, ...}``:
    each term's name read by ``term(name) -> (metric, statistic)`` (it raises for a name it does
    not know), each weight checked > 0; ``syntax`` and ``example`` say what is allowed."""
    if isinstance(objective, Objective):
        return objective
    if isinstance(objective, str):
        parts = [p.strip() for p in objective.replace(" ", "").split("+")]
        if any(not p for p in parts):
            raise InputError(f"objective: got {objective!r}, an empty term; allowed: {syntax} terms joined by +")
        pairs = []
        for p in parts:
            w, _, name = p.rpartition("*")
            try:
                pairs.append((name, float(w) if w else 1.0))
            except ValueError:
                raise InputError(f"objective: {p!r}; allowed: {syntax} terms joined by +") from None
    elif isinstance(objective, dict):
        pairs = list(objective.items())
    else:
        raise InputError(f"objective: got {objective!r}; allowed: a string such as {example!r} or a dict")
    if not pairs:
        raise InputError(f"objective: empty; allowed: e.g. {example!r}")
    terms = []
    for name, w in pairs:
        metric, stat = term(name)
        if not (isinstance(w, (int, float)) and math.isfinite(w) and w > 0):
            raise InputError(f"objective: the weight of {name!r} is {w!r}; allowed: a number > 0")
        terms.append((float(w), metric, stat))
    return Objective(tuple(terms))


def parse_objective(objective) -> Objective:
    """An :class:`Objective` from ``payload_p95``, ``sub_rms_g_mean``, a weighted sum
    ``0.7*payload_p95+0.3*sub_p95``, or a dict ``{"payload_p95": 0.7, ...}``.

    >>> parse_objective("0.7*payload_p95+0.3*sub_mean").terms
    ((0.7, 'payload_rms_g', 'p95'), (0.3, 'sub_rms_g', 'mean'))
    """
    def term(text):
        name, _, stat = str(text).rpartition("_")
        if stat not in STATISTICS or not name:
            raise InputError(f"objective: {text!r}; allowed: <metric>_mean or <metric>_p95 (e.g. payload_p95)")
        return metric_name(name, "objective"), stat

    return weighted_terms(objective, term, "[weight*]<metric>_<mean|p95>", "payload_p95")


def parse_constraints(constraints) -> dict:
    """``{metric: upper limit}`` and ``{min_phase_margin_deg | min_gain_margin_db: lower
    limit}`` checked: names known, limits finite numbers (metric limits > 0)."""
    if constraints is None:
        return {}
    if not isinstance(constraints, dict):
        raise InputError(f"constraints: got {constraints!r}; allowed: a dict of limits")
    out = {}
    for name, limit in constraints.items():
        if not (isinstance(limit, (int, float)) and not isinstance(limit, bool) and np.isfinite(limit)):
            raise InputError(f"constraints[{name!r}]: got {limit!r}; allowed: a finite number")
        if name in CONSTRAINT_MARGINS:
            out[name] = float(limit)
            continue
        metric = metric_name(name, "constraints")
        if not limit > 0:
            raise InputError(f"constraints[{name!r}]: got {limit!r}; allowed: an upper limit > 0")
        out[metric] = float(limit)
    return out
