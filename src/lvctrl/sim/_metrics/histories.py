"""The time histories of a verification (:class:`FlightRecords`, ``VerificationResult.records``):
each point's relative and absolute acceleration, the stroke, the force and the power of the
design, the baseline's accelerations on the same noise, and what is read from them (PSDs,
spectrograms, transmission ratios, sliding RMS, the CSV and npz files).

The records are at the middle of each 1/400 s hold, or with ``EngineOptions(points_per_hold=K)``
at K points of every hold (``sample_rate_hz`` = K x 400 Hz); a shock-spectrum window asked for
(``verify(srs_window=...)``) is also kept densely (``shock``).

>>> import numpy as np
>>> t = np.arange(4000) / 400.0 + 0.5 / 400.0
>>> x = np.sin(2 * np.pi * 50.0 * t)                       # 1 g amplitude at 50 Hz
>>> recs = FlightRecords(t, {"payload": x}, {"payload": x}, 0 * t, 0 * t, 0 * t, {"payload": 2 * x})
>>> f, p = recs.psd("payload")
>>> round(float(f[np.argmax(p)]), 1)                      # the PSD peaks at the tone
50.0
>>> f, ratio = recs.transmission_ratio("payload")         # against the baseline's 2 g
>>> round(float(ratio[np.argmax(p)]), 3)
0.25
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..._outputs import atomic_open, csv_rows
from ...errors import InputError
from .._engine.records import SimulationRecord
from .metrics import psd, sliding_rms, spectrogram, transmission_ratio

__all__ = ["FlightRecords", "flight_records", "SeriesByPoint"]


class SeriesByPoint(Mapping):
    """Each point's series (a read-only mapping of point name to array), each computed the
    first time it is read and kept: most verifications are read by their statistics alone,
    and forming every point's accelerations in g from the engine's records took about a
    sixth of a warm verify (each a pass over a seed's whole record).  It pickles as the dict
    of every series.

    >>> s = SeriesByPoint(lambda c: np.full(2, len(c)), ["sub", "payload"])
    >>> list(s), s["payload"].tolist(), len(s), "deck" in s
    (['sub', 'payload'], [7, 7], 2, False)
    """

    def __init__(self, make, points):
        self._make, self._points, self._made = make, tuple(points), {}

    def __getitem__(self, point):
        if point not in self._made:
            if point not in self._points:
                raise KeyError(point)
            self._made[point] = self._make(point)
        return self._made[point]

    def __iter__(self):
        return iter(self._points)

    def __len__(self) -> int:
        return len(self._points)

    def __reduce__(self):
        return dict, (dict(self),)

    def __repr__(self) -> str:
        return f"SeriesByPoint({list(self._points)!r})"


@dataclass(frozen=True, eq=False)
class FlightRecords:
    """The time histories of one verification, the design's and the baseline's on the same noise.

    Parameters
    ----------
    t_s : numpy.ndarray
        The record instants, flight time, s.
    accel_g : mapping of str to numpy.ndarray
        Each point's acceleration relative to the vehicle's CM, g (a dict, or from a
        verification a :class:`SeriesByPoint`: each computed when first read).
    accel_abs_g : mapping of str to numpy.ndarray
        Each point's absolute specific force, g.
    stroke_m : numpy.ndarray
        The isolator's stroke, m.
    actuator_n : numpy.ndarray
        The actuator force, N.
    power_w : numpy.ndarray
        The actuator's power (force times stroke rate), W.
    baseline_accel_g : mapping of str to numpy.ndarray
        The baseline's (hard mount's) relative accelerations on the same noise, g.
    sample_rate_hz : float
        The records' rate: 400 Hz, or K x 400 Hz with K points per hold.
    points_per_hold : int
        K.
    shock : dict, optional
        ``<point>`` and ``baseline_<point>`` -> (t_s, g) recorded densely over a shock-spectrum
        window and its lead-in (``verify(srs_window=...)``).
    shock_hz : float
        Their rate.
    provenance : lvctrl._provenance.Provenance, optional
        What made them (the verification's): written into the CSV's first line and the npz.
    """

    t_s: np.ndarray
    accel_g: Mapping
    accel_abs_g: Mapping
    stroke_m: np.ndarray
    actuator_n: np.ndarray
    power_w: np.ndarray
    baseline_accel_g: Mapping
    sample_rate_hz: float = 400.0
    points_per_hold: int = 1
    shock: dict | None = None
    shock_hz: float = 0.0
    provenance: object = None

    def _series(self, component: str, baseline: bool) -> np.ndarray:
        src = self.baseline_accel_g if baseline else self.accel_g
        if component not in src:
            raise InputError(f"component: got {component!r}; allowed: {', '.join(src)}")
        return src[component]

    def psd(self, component: str = "payload", *, baseline: bool = False, nperseg: int = 1024):
        """Welch PSD (f Hz, g^2/Hz) of a component's relative acceleration.

        Parameters
        ----------
        component : str
            The point: ``payload``, ``sub``, ``inert``, ... (the vehicle's points).
        baseline : bool
            The baseline's record instead of the design's.
        nperseg : int
            Welch's segment length, samples.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The frequencies, Hz, and the PSD, g^2/Hz.
        """
        return psd(self._series(component, baseline), self.sample_rate_hz, nperseg)

    def spectrogram(self, component: str = "payload", *, baseline: bool = False, nperseg: int = 256):
        """(f Hz, t s, Sxx g^2/Hz); t is flight time.

        Parameters
        ----------
        component : str
            The point: ``payload``, ``sub``, ``inert``, ... (the vehicle's points).
        baseline : bool
            The baseline's record instead of the design's.
        nperseg : int
            The segment length, samples.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray, numpy.ndarray)
            The frequencies, Hz, the segments' flight times, s, and the PSDs, g^2/Hz.
        """
        f, tt, sxx = spectrogram(self._series(component, baseline), self.sample_rate_hz, nperseg)
        return f, tt + self.t_s[0] - 0.5 / self.sample_rate_hz, sxx

    def transmission_ratio(self, component: str = "payload", nperseg: int = 1024):
        """(f Hz, PSD ratio) of a component to the baseline's on the same noise (thesis Figs 29, 31).

        Parameters
        ----------
        component : str
            The point: ``payload``, ``sub``, ``inert``, ... (the vehicle's points).
        nperseg : int
            Welch's segment length, samples.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The frequencies, Hz, and the design's PSD over the baseline's (dimensionless).
        """
        return transmission_ratio(self._series(component, False), self._series(component, True),
                                  self.sample_rate_hz, nperseg)

    def sliding_rms(self, component: str = "payload", window_s: float = 1.0):
        """(flight time s, RMS g) over consecutive windows.

        Parameters
        ----------
        component : str
            The point: ``payload``, ``sub``, ``inert``, ... (the vehicle's points).
        window_s : float
            The windows' length, s.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The windows' centres, s of flight, and each window's RMS, g.
        """
        tt, r = sliding_rms(self._series(component, False), self.sample_rate_hz, window_s)
        return tt + self.t_s[0] - 0.5 / self.sample_rate_hz, r

    def to_npz(self, path: str | Path) -> None:
        """Write the arrays (``t_s``, ``a_<point>_g``, ``a_<point>_abs_g``, ``baseline_a_<point>_g``,
        ``stroke_m``, ``actuator_n``, ``power_w``, and ``provenance``: the JSON of what made them)
        to ``path``, whole or not at all.

        Parameters
        ----------
        path : str or path
            Where the arrays are written (through a temporary file renamed into place).
        """
        arrays = {"t_s": self.t_s, "stroke_m": self.stroke_m, "actuator_n": self.actuator_n,
                  "power_w": self.power_w}
        for c in self.accel_g:
            arrays[f"a_{c}_g"] = self.accel_g[c]
            arrays[f"a_{c}_abs_g"] = self.accel_abs_g[c]
            arrays[f"baseline_a_{c}_g"] = self.baseline_accel_g[c]
        if self.provenance is not None:  # what made them, as the JSON text of its summary
            import json

            arrays["provenance"] = np.array(json.dumps(self.provenance.summary()))
        with atomic_open(path, "wb") as fh:  # exactly ``path``: no ".npz" appended
            np.savez_compressed(fh, **arrays)

    def to_csv(self, path: str | Path) -> None:
        """Write the design's time histories as CSV columns, whole or not at all, after a first
        ``#`` line naming what made them (:class:`lvctrl._provenance.Provenance`).

        Parameters
        ----------
        path : str or path
            Where the CSV is written (through a temporary file renamed into place).
        """
        points = list(self.accel_g)
        cols = ["t_s"] + [f"a_{c}_g" for c in points] + [f"a_{c}_abs_g" for c in points] \
            + ["stroke_m", "actuator_n", "power_w"]
        data = np.column_stack([self.t_s] + [self.accel_g[c] for c in points]
                               + [self.accel_abs_g[c] for c in points]
                               + [self.stroke_m, self.actuator_n, self.power_w])
        with csv_rows(path, self.provenance) as w:
            w.writerow(cols)
            w.writerows([[f"{v:.9g}" for v in row] for row in data])


def _g(rec: SimulationRecord, g0: float, kind: str, points, size: int | None = None) -> SeriesByPoint:
    """Each recorded point's acceleration (relative to the CM, or absolute), g, each formed
    when first read (its first ``size`` samples; None: all)."""
    suffix = "_m_s2" if kind == "rel" else "_abs_m_s2"
    return SeriesByPoint(lambda c: rec.fine(f"a_{c}{suffix}")[1][:size] / g0, points)


def _shock_records(rec: SimulationRecord, base: SimulationRecord, g0: float, points) -> dict | None:
    """Each point's relative acceleration (g) at the records' dense nodes, the design's and the
    baseline's over the same holds (None without nodes)."""
    if rec.nodes is None or base.nodes is None:
        return None
    out = {}
    for c in points:
        t, x = rec.window(f"a_{c}_m_s2")
        tb, xb = base.window(f"a_{c}_m_s2")
        n = min(x.size, xb.size)
        out[c], out[f"baseline_{c}"] = (t[:n], x[:n] / g0), (tb[:n], xb[:n] / g0)
    return out


def flight_records(rec: SimulationRecord, base: SimulationRecord, g0_m_s2: float, hold_s: float, points,
                   dense: bool = False, provenance=None) -> FlightRecords:
    """The :class:`FlightRecords` of a design's engine record and its baseline's (their
    accelerations at ``points``; with ``dense`` the shock window's dense records too;
    ``provenance`` what made them)."""
    k = rec.points_per_hold
    n = rec.t_s.size
    t_fine, force = rec.fine("actuator_n")
    return FlightRecords(
        t_s=t_fine, accel_g=_g(rec, g0_m_s2, "rel", points), accel_abs_g=_g(rec, g0_m_s2, "abs", points),
        stroke_m=rec.fine("stroke_m")[1], actuator_n=force, power_w=force * rec.fine("stroke_rate_m_s")[1],
        baseline_accel_g=_g(base, g0_m_s2, "rel", points, n * k),
        sample_rate_hz=k / hold_s, points_per_hold=k,
        shock=_shock_records(rec, base, g0_m_s2, points) if dense else None,
        shock_hz=0.0 if rec.nodes is None else (rec.nodes.shape[1] - 1) / hold_s, provenance=provenance)
