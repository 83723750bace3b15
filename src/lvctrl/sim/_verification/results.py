"""What a verification reports: :class:`VerificationResult` (the numbers, arrays and verdict of
a design flown beside the baseline on the same noise, and its writers: JSON, CSV, npz, figures)
and its shock spectra (:class:`~lvctrl.sim._verification.shock.ShockSpectrum`), built from the
engine's records by :func:`verification_result`.

>>> check_window(80.0, 83.0, (0.0, 90.0)) is None
True
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy
import numpy as np

from ..._outputs import atomic_open, csv_rows, finite_or_none
from ..._provenance import Provenance, reseeded
from ..._validation import check_positive
from ...design._files import Design
from ...errors import InputError
from ...flight._ascent import Flight
from .._engine.records import FrozenCheck, SimulationRecord
from .._metrics.histories import FlightRecords, flight_records
from .._metrics.metrics import (
    RUN_METRICS,
    SRS_POINTS_PER_HOLD,
    SRS_TOP_HZ,
    run_metrics,
    srs,
    srs_frequencies,
    srs_lead_s,
)

if TYPE_CHECKING:  # for the annotation only: lateral imports this module's neighbours
    from .._loops.lateral import LateralSummary
from .shock import ShockSpectrum
from .verdict import MAX_SATURATED_FRACTION, Verdict, held_by_limit, loop_findings

__all__ = ["VerificationResult", "VerificationList", "verification_result", "check_window",
           "head_of", "BASELINE_FLOOR_G", "LIST_COLUMNS"]


#: A baseline RMS below this (g) is numerically zero (a coast): no change is reported.
BASELINE_FLOOR_G = 1e-9


_REPORTED = frozenset({"payload_rms_g", "sub_rms_g", "peak_stroke_m", "actuator_static_n",
                       "actuator_vibration_rms_n", "actuator_rms_n", "actuator_peak_n", "actuator_power_rms_w",
                       "actuator_vibration_power_rms_w", "saturated_fraction"})


@dataclass(frozen=True, eq=False)
class VerificationResult:
    """A design verified on the flight, with the baseline on the same noise: its parts are the
    run metrics (fields and :attr:`metrics`), the grade (:attr:`verdict`, :attr:`frozen`), the
    time histories (:attr:`records`, :class:`~lvctrl.sim._metrics.histories.FlightRecords`: PSDs,
    spectrograms, CSV and npz) and the lateral axis (:attr:`lateral`).

    The scalar fields are those of the JSON report.

    Attributes
    ----------
    design : str
        The design's name (``<design>+<controller>`` for a controller flown in its place).
    seed : int, str or numpy.random.Generator
        The noise seed (``"white_noise"`` for draws given).
    span_s : (float, float)
        The span flown, s of flight.
    payload_rms_g, sub_rms_g : float
        The payload's and the sub-component's acceleration RMS relative to the vehicle's
        centre of mass, g (the continuous signals' unless :attr:`rms_continuous` is False).
    baseline_payload_rms_g, baseline_sub_rms_g : float
        The same of the hard-mount baseline on the same noise, g.
    peak_stroke_m : float
        The isolator's largest stroke, m.
    actuator_static_n, actuator_vibration_rms_n, actuator_rms_n : float
        The actuator force's mean, its RMS about the mean and its total RMS, N.
    actuator_peak_n : float
        Its largest magnitude, N.
    actuator_power_rms_w, actuator_vibration_power_rms_w : float
        The RMS of its mechanical power and of the vibration force's, W.
    saturated_fraction : float
        The share of holds at the force limit.
    verdict : Verdict
        What failed on the flight, axial and lateral.
    diverged_at_s : float or None
        When the loop diverged, s (None: it did not).
    records : FlightRecords
        The time histories, the design's and the baseline's.
    events : tuple
        ``(name, t_s)`` of the flight's events inside the span.
    lateral : LateralSummary or None
        The lateral axis (:class:`lvctrl.sim._loops.lateral.LateralSummary`), unless ``lateral=False``.
    frozen : FrozenCheck or None
        The frozen closed loop at every block edge (None: passive).
    max_saturated_fraction : float
        The share of holds at the limit above which the loop is not called stable.
    rms_continuous : bool
        The RMS are the continuous signals' (False: a digital loop's samples').
    srs_window_s : (float, float) or None
        The shock-spectrum window asked for, s.
    metrics : dict
        Every axial run metric by name, in the unit its name ends with.
    provenance : Provenance or None
        What made it.
    """

    design: str
    seed: int | str | numpy.random.Generator
    span_s: tuple
    payload_rms_g: float
    sub_rms_g: float
    baseline_payload_rms_g: float
    baseline_sub_rms_g: float
    peak_stroke_m: float
    #: the actuator force's mean over the span, N: its static push (a PPF on position pushes
    #: against the isolator's quasi-static deflection under thrust; an accelerometer loop does not)
    actuator_static_n: float
    #: the actuator force's RMS about its mean, N: the vibration force
    actuator_vibration_rms_n: float
    #: the actuator force's total RMS, N, static included: ``vibration^2 + static^2 = total^2``
    actuator_rms_n: float
    actuator_peak_n: float
    #: the RMS of the actuator's mechanical power ``F v`` (v the stroke rate), W
    actuator_power_rms_w: float
    #: the RMS of the vibration force's power ``(F - static) v``, W
    actuator_vibration_power_rms_w: float
    saturated_fraction: float
    #: what failed on the flight, axial and lateral (:class:`~lvctrl.sim._verification.verdict.Verdict`;
    #: ``str(verdict)`` is ``stable`` or the codes)
    verdict: Verdict
    diverged_at_s: float | None
    #: the time histories, the design's and the baseline's (:class:`~lvctrl.sim._metrics.histories.FlightRecords`)
    records: FlightRecords = field(repr=False)
    events: tuple = ()
    #: the lateral axis (:class:`lvctrl.sim._loops.lateral.LateralSummary`), unless verify(lateral=False)
    lateral: LateralSummary | None = field(default=None, repr=False)
    #: the frozen closed loop (plant + controller) at every block edge of the span
    #: (:class:`~lvctrl.sim._engine.records.FrozenCheck`; None: passive)
    frozen: FrozenCheck | None = None
    #: the share of holds at the force limit above which the loop is not called stable
    max_saturated_fraction: float = MAX_SATURATED_FRACTION
    #: the RMS of the accelerations and forces are the continuous signals' (the engine's
    #: exact hold integrals); False for a digital controller's loop: its samples'
    rms_continuous: bool = True
    #: the shock-spectrum window asked for (``verify(srs_window=...)``; the accelerations are
    #: recorded densely over it and its lead-in: ``records.shock``)
    srs_window_s: tuple | None = None
    #: every axial run metric of :data:`~lvctrl.sim._metrics.metrics.RUN_METRICS` by name (the shipped
    #: ones without a field of their own are properties too, ``result.<name>``; one registered
    #: later, :func:`~lvctrl.sim._metrics.metrics.register_metric`, is here only)
    metrics: dict = field(default_factory=dict, repr=False)
    #: what made it: the design and the vehicle by name and content hash, lvctrl's version,
    #: the seed, the span and the engine options (:class:`lvctrl._provenance.Provenance`)
    provenance: Provenance | None = field(default=None, repr=False)

    @property
    def stable(self) -> bool:
        """No divergence, frozen-stable at every instant of the span, not held up by a force
        limit, on both loops (:mod:`lvctrl.sim._verification.verdict`)."""
        return self.verdict.stable

    @property
    def frozen_stable(self) -> bool:
        """The axial frozen closed loop is stable at every block edge of the span."""
        return self.frozen is None or self.frozen.stable

    @property
    def frozen_max_real_rad_s(self) -> float:
        """The largest growth rate of the axial frozen loop over the span, 1/s."""
        return float("-inf") if self.frozen is None else self.frozen.worst_rate_rad_s

    @property
    def payload_change_vs_baseline_pct(self) -> float:
        return self._change(self.payload_rms_g, self.baseline_payload_rms_g)

    @property
    def sub_change_vs_baseline_pct(self) -> float:
        return self._change(self.sub_rms_g, self.baseline_sub_rms_g)

    def srs(self, window_s: tuple | None = None, *, components=("payload", "sub"), q: float = 10.0,
            freq_hz=None) -> ShockSpectrum:
        """:class:`~lvctrl.sim._verification.shock.ShockSpectrum` of ``components`` (and the
        baseline's) over ``window_s`` (flight time, s; default the one the result was verified
        for, ``verify(srs_window=...)``,
        else the whole span), quality factor ``q``, natural frequencies ``freq_hz`` (default 12
        per octave from 5 Hz to ``lvctrl.sim._metrics.metrics.SRS_TOP_HZ``).

        From the dense records ``verify(srs_window=...)`` kept over the window and its lead-in
        when they cover them; else from the result's own records (the mid-hold samples unless
        ``EngineOptions(points_per_hold=...)``), which is said (``resolved`` False) unless they have at least
        ``lvctrl.sim._metrics.metrics.SRS_POINTS_PER_HOLD`` points per hold.

        Parameters
        ----------
        window_s : (float, float), optional
            The window, s of flight (above).
        components : tuple of str
            The points whose spectra are computed.
        q : float
            The oscillators' quality factor.
        freq_hz : array_like, optional
            The natural frequencies, Hz (above).

        Returns
        -------
        ShockSpectrum
            The design's and the baseline's spectra, g.
        """
        if window_s is None:
            window_s = self.srs_window_s if self.srs_window_s is not None else self.span_s
        t0, t1 = float(window_s[0]), float(window_s[1])
        check_window(t0, t1, self.span_s)
        q = check_positive("q", q)
        lead = srs_lead_s(q, 5.0 if freq_hz is None else float(np.min(freq_hz)))
        recs = self.records
        dense = recs.shock
        if dense and all(c in dense for c in components):
            t = dense[components[0]][0]
            covered = t.size > 1 and t[0] <= max(t0 - lead, self.span_s[0]) + 1e-9 and t[-1] >= t1 - 1e-3
        else:
            covered = False
        if covered:
            fs = recs.shock_hz
            series = {key: dense[key][1] for c in components for key in (c, f"baseline_{c}")}
            resolved, note = True, ""
        else:
            for c in components:
                if c not in recs.accel_g:
                    raise InputError(f"components: got {c!r}; allowed: {', '.join(recs.accel_g)}")
            t, fs = recs.t_s, recs.sample_rate_hz
            series = {key: src[c] for c in components for key, src in
                      ((c, recs.accel_g), (f"baseline_{c}", recs.baseline_accel_g))}
            resolved = recs.points_per_hold >= SRS_POINTS_PER_HOLD
            note = "" if resolved else (
                f"from records at {fs:g} Hz: their aliasing and sampled peaks put this SRS off the flight's by up "
                "to 30 % (verify(srs_window=...) records a continuous loop densely over the window; a digital "
                "controller's loop is recorded at its hold's samples only)")
        # from rest at the lead-in's start (the span's if later), whatever records: one answer
        begin = int(np.searchsorted(t, t0 - lead - 1e-9)) if covered else 0
        first = int(np.searchsorted(t, t0)) - begin
        end = int(np.searchsorted(t, t1, side="right"))
        if end - begin - first < 2:
            raise InputError(f"srs window: got {t0:g}:{t1:g} s; allowed: a window of at least two samples")
        f = srs_frequencies(fs, f_hi_hz=SRS_TOP_HZ) if freq_hz is None else freq_hz
        out = {}
        for key, x in series.items():
            f, out[key] = srs(x[begin:end], fs, f, q, from_rest=True, peak_from=first)
        return ShockSpectrum(self.design, (t0, t1), float(q), f, out, resolved, note, float(fs), self.provenance)

    def summary(self) -> dict:
        """The JSON fields.

        Returns
        -------
        dict
            The scalar fields and the verdict, as the JSON report holds them (units in the names).
        """
        return {
            "design": self.design, "seed": self.seed if not isinstance(self.seed, np.random.Generator)
            else "generator", "span_s": list(self.span_s),
            "payload_rms_g": self.payload_rms_g, "sub_rms_g": self.sub_rms_g,
            "baseline_payload_rms_g": self.baseline_payload_rms_g,
            "baseline_sub_rms_g": self.baseline_sub_rms_g,
            "payload_change_vs_baseline_pct": self.payload_change_vs_baseline_pct,
            "sub_change_vs_baseline_pct": self.sub_change_vs_baseline_pct,
            "peak_stroke_m": self.peak_stroke_m, "actuator_static_n": self.actuator_static_n,
            "actuator_vibration_rms_n": self.actuator_vibration_rms_n, "actuator_rms_n": self.actuator_rms_n,
            "actuator_peak_n": self.actuator_peak_n,
            "actuator_power_rms_w": self.actuator_power_rms_w,
            "actuator_vibration_power_rms_w": self.actuator_vibration_power_rms_w,
            "saturated_fraction": self.saturated_fraction,
            "stable": self.stable, "verdict": self.verdict.text, "verdict_first_s": self.verdict.first_s,
            "findings": self.verdict.summary(), "diverged_at_s": self.diverged_at_s,
            "frozen_stable": self.frozen_stable, "frozen_max_real_rad_s": self.frozen_max_real_rad_s,
            "frozen_unstable_from_s": None if self.frozen is None else self.frozen.first_unstable_s,
            "max_saturated_fraction": self.max_saturated_fraction,
            "points_per_hold": self.records.points_per_hold,
            "rms": "continuous" if self.rms_continuous else "mid-hold samples",
            # a run metric registered beyond the fields above (RUN_METRICS)
            **{k: v for k, v in self.metrics.items() if k not in _REPORTED},
            **({} if self.lateral is None else {"lateral": self.lateral.summary()}),
            **({} if self.provenance is None else {"provenance": self.provenance.summary()}),
        }

    def report(self) -> str:
        """The text :func:`~lvctrl.sim._verification.verify.verify` prints: axial RMS against the baseline, stroke and
        force, and the lateral summary (:meth:`lvctrl.sim._loops.lateral.LateralSummary.report`).

        Returns
        -------
        str
            Several lines.
        """
        seed = self.seed if not isinstance(self.seed, np.random.Generator) else "generator"
        lines = [f"# {self.design}: verified on the flight {self.span_s[0]:g}-{self.span_s[1]:g} s, "
                 f"seed {seed}"]
        if self.provenance is not None:
            lines += [self.provenance.line()] + self.provenance.warnings()
        lines += self.verdict.lines() or [f"stable: frozen-stable at every instant {self.span_s[0]:g}-"
                                          f"{self.span_s[1]:g} s, no divergence, not held up by a force limit"]
        if self.records.t_s.size == 0:
            lines.append("no statistics: the design diverged in its first hold")
            return "\n".join(lines)
        lines.append(f"{'':24} {'design':>10} {'baseline':>10} {'change %':>9}   RMS "
                     + ("of the continuous signals" if self.rms_continuous
                        else "over the 400 Hz mid-hold samples"))
        for label, v, b, c in (
                ("payload RMS (g)", self.payload_rms_g, self.baseline_payload_rms_g,
                 self.payload_change_vs_baseline_pct),
                ("sub-component RMS (g)", self.sub_rms_g, self.baseline_sub_rms_g,
                 self.sub_change_vs_baseline_pct)):
            change = f"{c:9.1f}" if np.isfinite(c) else f"{'n/a':>9}"
            lines.append(f"{label:24} {v:10.4f} {b:10.4f} {change}")
        lines.append(
            f"actuator force: static {self.actuator_static_n:.1f} N, vibration RMS "
            f"{self.actuator_vibration_rms_n:.1f} N, total RMS {self.actuator_rms_n:.1f} N (peak "
            f"{self.actuator_peak_n:.1f} N, saturated {100 * self.saturated_fraction:.2f} % of samples)")
        lines.append(
            f"peak stroke {1e3 * self.peak_stroke_m:.3f} mm, actuator power RMS {self.actuator_power_rms_w:.2f} W "
            f"(the vibration force's {self.actuator_vibration_power_rms_w:.2f} W)")
        more = [m for m in RUN_METRICS if m.axis == "axial" and m.name not in _REPORTED and m.name in self.metrics]
        if more:  # a run metric registered beyond these (RUN_METRICS)
            lines.append(", ".join(f"{m.header or m.name} {m.scale * self.metrics[m.name]:{m.fmt}}" for m in more))
        if self.lateral is not None:
            lines.append(self.lateral.report(self.span_s))
        return "\n".join(lines)

    @property
    def ok(self) -> bool:
        """The verdict is ``stable`` on both loops (:func:`~lvctrl.sim._verification.verify.verify`
        exits 3 otherwise)."""
        return self.stable

    def _change(self, value: float, base: float) -> float:
        """% change vs the baseline; NaN where the baseline is numerically zero (a coast)."""
        if not base > BASELINE_FLOOR_G:
            return float("nan")
        return 100.0 * (value / base - 1.0)

    def to_json(self, path: str | Path, *, shock: ShockSpectrum | None = None) -> None:
        """Write :meth:`summary` (and a :class:`~lvctrl.sim._verification.shock.ShockSpectrum` as
        ``"srs"``) as JSON, whole or not at all.

        Parameters
        ----------
        path : str or path
            Where the JSON is written (through a temporary file renamed into place).
        shock : ShockSpectrum, optional
            A shock spectrum written with it as ``"srs"``.
        """
        data = self.summary() if shock is None else {**self.summary(), "srs": shock.summary()}
        with atomic_open(path, "w") as fh:  # NaN (no baseline to compare with) as null
            fh.write(json.dumps(finite_or_none(data), indent=2, allow_nan=False) + "\n")

    def plot(self, directory: str | Path | None = None) -> dict:
        """The PSD, spectrogram, transmission-ratio, time-history (and lateral) figures, by name
        (:func:`~lvctrl.plotting._flight.verification_figures`): open matplotlib figures (a notebook shows
        them), or with ``directory`` written there and their paths.

        Parameters
        ----------
        directory : str or path, optional
            Where the figures are written as PNG files (None: returned open).

        Returns
        -------
        dict
            Figure name -> matplotlib figure (or the path written).
        """
        from ...plotting import verification_figures

        return verification_figures(self, directory)


def _metric_property(name: str) -> property:
    return property(lambda self: self.metrics[name],
                    doc=f"``metrics[{name!r}]``: the run metric over the span (RUN_METRICS), in the unit its "
                        "name ends with")


_FIELDS = {f.name for f in dataclasses.fields(VerificationResult)}
for _m in RUN_METRICS:  # the shipped axial metrics as documented attributes (no __getattr__)
    if _m.axis == "axial" and _m.name not in _FIELDS and not hasattr(VerificationResult, _m.name):
        setattr(VerificationResult, _m.name, _metric_property(_m.name))


#: the columns of :meth:`VerificationList.records` beside the seed: each result's scalar fields
LIST_COLUMNS = ("design", "seed", "payload_rms_g", "baseline_payload_rms_g", "payload_change_vs_baseline_pct",
                "sub_rms_g", "baseline_sub_rms_g", "sub_change_vs_baseline_pct", "peak_stroke_m",
                "actuator_static_n", "actuator_vibration_rms_n", "actuator_rms_n", "actuator_peak_n",
                "actuator_power_rms_w", "saturated_fraction", "stable", "verdict", "diverged_at_s")


class VerificationList(list):
    """The results of one design flown on many seeds (``verify(seeds=...)``, in the seeds'
    order), with the tools that show them together, as python-control's ``TimeResponseList``
    carries its ``plot``."""

    def records(self) -> list[dict]:
        """One dict per seed of :data:`LIST_COLUMNS` (each result's :meth:`~VerificationResult.summary`).

        Returns
        -------
        list of dict
            One per seed, in the seeds' order.
        """
        return [{c: r.summary()[c] for c in LIST_COLUMNS} for r in self]

    def summary(self) -> str:
        """A line per seed (payload and sub-component RMS against the baseline, stroke, force,
        verdict), then the mean and the largest over the seeds.

        Returns
        -------
        str
        """
        head = f"{'seed':>6} {'payload g':>10} {'base g':>8} {'sub g':>8} {'stroke mm':>10} {'force N':>9}  verdict"

        def line(label, rows, fn):
            v = {k: fn([r[k] for r in rows]) for k in ("payload_rms_g", "baseline_payload_rms_g", "sub_rms_g",
                                                        "peak_stroke_m", "actuator_rms_n")}
            return (f"{label:>6} {v['payload_rms_g']:10.4f} {v['baseline_payload_rms_g']:8.4f} {v['sub_rms_g']:8.4f} "
                    f"{1e3 * v['peak_stroke_m']:10.3f} {v['actuator_rms_n']:9.1f}")
        recs = self.records()
        lines = [f"# {recs[0]['design']} on {len(recs)} seeds" if recs else "# no results", head]
        lines += [line(str(r["seed"]), [r], np.mean) + f"  {r['verdict']}" for r in recs]
        if len(recs) > 1:
            stable = sum(r["stable"] for r in recs)
            lines += [line("mean", recs, np.mean) + f"  {stable}/{len(recs)} stable", line("max", recs, np.max)]
        return "\n".join(lines)

    def to_csv(self, path: str | Path) -> None:
        """Write :meth:`records` (a first ``#`` line naming what made them), whole or not at all.

        Parameters
        ----------
        path : str or path
            The CSV file.
        """
        with csv_rows(path, self[0].provenance if self else None,
                      f" | seeds {', '.join(str(r.seed) for r in self)}") as w:
            w.writerow(LIST_COLUMNS)
            for rec in self.records():
                w.writerow(["" if rec[c] is None else rec[c] for c in LIST_COLUMNS])

    def to_pandas(self):
        """:meth:`records` as a ``pandas.DataFrame`` indexed by seed (pandas must be installed:
        it is not one of lvctrl's dependencies).

        Returns
        -------
        pandas.DataFrame
        """
        from ..._external import data_frame

        return data_frame(self.records(), LIST_COLUMNS, "seed")

    def plot(self, path: str | Path | None = None):
        """Each seed's payload and sub-component RMS beside the baseline's
        (:func:`lvctrl.plotting._flight.plot_seeds`).

        Parameters
        ----------
        path : str or path, optional
            The image file to write (else the figure is returned open: a notebook shows it).

        Returns
        -------
        matplotlib.figure.Figure or pathlib.Path
        """
        from ...plotting import plot_seeds

        fig = plot_seeds(list(self), path)
        return fig if path is None else Path(path)


def check_window(t0: float, t1: float, span_s: tuple, option: str = "--srs") -> None:
    """A ``ValueError`` naming ``option`` unless ``span_s[0] <= t0 < t1 <= span_s[1]``."""
    if not (span_s[0] <= t0 < t1 <= span_s[1]):
        raise InputError(f"{option}: got {t0:g}:{t1:g} s; allowed: START < END inside the verified span "
                         f"{span_s[0]:g}:{span_s[1]:g} s")


def head_of(rec: SimulationRecord, n: int) -> SimulationRecord:
    """The first ``n`` holds of a record."""
    return dataclasses.replace(rec, t_s=rec.t_s[:n], record=rec.record[:n], saturated=rec.saturated[:n],
                               nodes=None if rec.nodes is None else rec.nodes[:n],
                               hold_mean_square=None if rec.hold_mean_square is None
                               else rec.hold_mean_square[:n])


def verification_result(design: Design, seed, span: tuple, rec: SimulationRecord, base: SimulationRecord,
                        flight: Flight, lat, made_by: Provenance, *, name: str | None = None,
                        srs_window=None) -> VerificationResult:
    """The :class:`VerificationResult` of a design's record and its baseline's (``name``: the
    result's, default the design's; ``made_by``: the provenance of the batch the seed was flown
    in, given the seed here)."""
    veh = flight.vehicle
    prov = reseeded(made_by, "generator" if isinstance(seed, np.random.Generator) else seed)
    g0, ts = veh.earth.g0_m_s2, veh.environment.sample_time_s
    n = rec.t_s.size
    events = tuple((e.name, e.t_s) for e in flight.events() if span[0] <= e.t_s <= span[1])
    metrics = run_metrics(rec, g0, "axial")
    base_head = head_of(base, n)
    findings = loop_findings(rec, limited=design.actuator.limit_n is not None)
    if lat is not None:
        findings += loop_findings(lat.record, lateral=True, limited=design.actuator.limit_n is not None)
    findings.sort(key=lambda f: np.inf if f.t_s is None else f.t_s)
    own = {f.name for f in dataclasses.fields(VerificationResult)}
    return VerificationResult(
        design=name or design.name, seed=seed, span_s=span, metrics=metrics,
        **{k: v for k, v in metrics.items() if k in own},
        # the baseline on the design's samples, by the same formula as the design's metrics
        **{f"baseline_{m.name}": m.of(base_head, g0) for m in RUN_METRICS
           if m.name in ("payload_rms_g", "sub_rms_g")},
        verdict=Verdict(tuple(findings)), diverged_at_s=None if held_by_limit(rec) else rec.diverged_at_s,
        frozen=rec.frozen,
        records=flight_records(rec, base, g0, ts, veh.axial_layout.points, dense=srs_window is not None,
                               provenance=prov),
        events=events, lateral=lat, rms_continuous=rec.continuous("a_payload_m_s2"), srs_window_s=srs_window,
        provenance=prov,
    )
