"""Verify a design on the full nonlinear, time-varying flight: run, summarise, report.

:func:`verify` flies the design and the baseline hard mount on the same noise
through the ascent (:func:`lvctrl.fly`), both axes by the one engine
(:func:`lvctrl.sim.engine.simulate`, whose notes say what is exact and what is
approximated), and returns a :class:`VerificationResult`.  The vibration forces'
effect on the trajectory (cm/s, see :mod:`lvctrl.flight.environment`) is left
out unless ``coupled=True``.  A span that starts after lift-off starts from the
quasi-static deflection under the thrust and drag at its start; a span from 0
starts at rest, as the thesis's Simulink integrators do (the ignition transient).
"""

from __future__ import annotations

import collections
import csv
import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..blas import one_blas_thread
from ..design.controllers import controller_realization, resolve_design
from ..design.files import ActuatorSpec, Design, IsolatorSpec, SensorSpec
from ..design.registry import StateSpaceSpec
from ..flight.ascent import Flight, fly
from ..flight.environment import couple
from ..flight.environment import environment as make_environment
from ..model.massprops import component_masses
from ..model.vehicle import Vehicle, resolve_vehicle
from ..outputs import atomic_open, finite_or_none
from ..validation import check_positive
from .axial import AxialModel
from .engine import simulate_law, simulate_many
from .hold import check_points_per_hold
from .lateral import fly_lateral, fly_lateral_many, isolator_floor, lateral_model, lateral_summary
from .loop import OPEN_LOOP, Coefficients
from .metrics import (
    RUN_METRICS,
    SRS_POINTS_PER_HOLD,
    SRS_TOP_HZ,
    integrated_records,
    psd,
    run_metrics,
    sliding_rms,
    spectrogram,
    srs,
    srs_frequencies,
    srs_lead_s,
    srs_node_range,
    transmission_ratio,
)
from .nonlinear import NonlinearLaw, is_nonlinear_law
from .records import DivergenceError, FrozenCheck, SimulationRecord
from .sampled import PeriodLaw, SampledModel, period_holds
from .samples import FlightSamples, flight_samples, noise_draws, span_end_s, span_flight, span_indices
from .verdict import MAX_SATURATED_FRACTION, Verdict, loop_findings

__all__ = ["verify", "VerificationResult", "DivergenceError", "simulate_design", "simulate_designs",
           "baseline_design", "SimulationRecord"]


def baseline_design(vehicle: Vehicle | None = None, damping_ratio: float | None = None) -> Design:
    """The thesis baseline: the vehicle's hard mount, passive (its damping unless given)."""
    veh = resolve_vehicle(vehicle)
    zeta = veh.isolator.damping_ratio if damping_ratio is None else float(damping_ratio)
    return Design(name="baseline", description="hard mount", design_time_s=27.0,
                  isolator=IsolatorSpec(veh.isolator.baseline_freq_hz, zeta),
                  sensor=SensorSpec("payload_accel"), actuator=ActuatorSpec(),
                  controller_type="none", controller=None, source="<baseline>")


#: A baseline RMS below this (g) is numerically zero (a coast): no change is reported.
BASELINE_FLOOR_G = 1e-9


def axial_model(design: Design, vehicle: Vehicle, controller=None) -> AxialModel:
    """The axial loop of ``design`` (``controller`` instead of its own): an
    :class:`~lvctrl.sim.axial.AxialModel`, or with a digital controller (``dt > 0``) its open
    loop sampled by it (:class:`~lvctrl.sim.sampled.SampledModel`)."""
    ctrl = controller_realization(design, vehicle=vehicle) if controller is None else controller
    if ctrl is not None and getattr(ctrl, "dt", 0.0) > 0:
        return SampledModel(AxialModel(design, vehicle, OPEN_LOOP), ctrl)
    return AxialModel(design, vehicle, ctrl if ctrl is not None else OPEN_LOOP)


def frozen_stability(design: Design, vehicle: Vehicle, controller=None) -> tuple[bool, float]:
    """(stable, largest real part 1/s) of the frozen axial closed loop (plant + controller)
    at the design instant.

    The augmented model's filters and resonant-burn oscillator drive the plant but are
    not driven by it, so the closed loop's own poles are the eigenvalues of the plant +
    controller block of its matrix (the oscillator's are on the imaginary axis by design).
    """
    model = axial_model(design, vehicle, controller)
    m = component_masses(design.design_time_s, vehicle)
    coef = Coefficients(t_s=design.design_time_s, masses_kg=m.as_array(),
                        stage_index=int(m.stage_index), motor_scale=1.0, aero_scale=1.0,
                        resonant_on=False)
    if isinstance(model, SampledModel):  # the period map's eigenvalues inside the unit circle
        phi = model.period_map(coef)
        keep = np.r_[np.arange(model.n_plant), np.arange(model.n0, model.n)]
        lam = np.max(np.abs(np.linalg.eigvals(phi[np.ix_(keep, keep)])))
        rate = float(np.log(max(lam, 1e-300)) / (model.period_holds * vehicle.environment.sample_time_s))
        return rate < 0.0, rate
    a = model.matrices(coef, scaled=False).a
    keep = np.r_[np.arange(model.n_plant), np.arange(model.idx["ctrl"].start, model.n)]
    worst = float(np.max(np.linalg.eigvals(a[np.ix_(keep, keep)]).real))
    return worst < 0.0, worst


def simulate_design(
    design: Design, flight: Flight, draws: np.ndarray, t0: float, *, axis: str = "axial",
    controller=None, gust=None, limits: np.ndarray | None = None,
    samples: FlightSamples | None = None, refresh_tol: float = 1e-2, max_block_s: float = 1.0,
    scale_tol: float = 1e-2, on_divergence: str = "stop", points_per_hold: int = 1,
    node_range: tuple | None = None,
) -> SimulationRecord:
    """Run one axis of one design over ``len(draws)`` holds from ``t0`` (s):
    :func:`simulate_designs` of one seed (``limits`` one per hold, N)."""
    draws = np.asarray(draws, dtype=float)
    return simulate_designs(design, flight, draws[None], t0, axis=axis, controller=controller,
                            gust=gust, limits=None if limits is None else np.asarray(limits)[None],
                            samples=samples, refresh_tol=refresh_tol, max_block_s=max_block_s,
                            scale_tol=scale_tol, on_divergence=on_divergence,
                            points_per_hold=points_per_hold, node_range=node_range)[0]


@one_blas_thread
def simulate_designs(
    design: Design, flight: Flight, draws: np.ndarray, t0: float, *, axis: str = "axial",
    controller=None, gust=None, limits: np.ndarray | None = None, **engine_options,
) -> list[SimulationRecord]:
    """Run one axis of one design on the draws (N, n, 2) of N seeds from ``t0`` (s).

    Builds the axis's model (:class:`~lvctrl.sim.axial.AxialModel` or
    :class:`~lvctrl.sim.lateral.LateralModel`, on ``flight.vehicle``; ``controller``
    overrides the design's, ``gust`` the lateral gust) and runs it through
    :func:`lvctrl.sim.engine.simulate_many` (``engine_options`` go there; its
    ``mean_squares`` default to the records whose RMS :data:`~lvctrl.sim.metrics.RUN_METRICS`
    report, so that they are the continuous signals').  Axially the design's force limit
    applies unless ``limits`` ((N, n) or (n,)) is given; laterally only ``limits`` does.
    """
    veh = flight.vehicle
    if axis == "axial":
        model = axial_model(design, veh, controller)
        if limits is None and model.limit is not None:
            limits = np.full(np.shape(draws)[1], float(model.limit))
    elif axis == "lateral":
        model = lateral_model(design, veh, controller, gust)
        if model.controller is None:
            limits = None
    else:
        raise ValueError(f"axis: got {axis!r}; allowed: 'axial', 'lateral'")
    engine_options.setdefault("mean_squares", integrated_records(axis, engine_options.get("records")))
    if controller is None and gust is None:  # the design's own loop: its transitions kept for other seeds
        engine_options.setdefault("cache_key", ("design", axis, design))
    return simulate_many(model, flight, draws, t0, limits=limits, **engine_options)


@dataclass(frozen=True, eq=False)
class ShockSpectrum:
    """Shock response spectra (absolute acceleration, maximax, :func:`lvctrl.sim.metrics.srs`)
    of a verification's accelerations over a window, the design's and the baseline's.

    ``srs_g`` maps ``<component>`` and ``baseline_<component>`` to the SRS in g at
    ``freq_hz``; the input is each component's acceleration relative to the vehicle's
    centre of mass (the vibration, without the quasi-static thrust acceleration), recorded at
    :data:`~lvctrl.sim.metrics.SRS_POINTS_PER_HOLD` points per hold over the window and a
    lead-in before it (``verify(srs_window=...)``); each oscillator starts at rest at the
    lead-in's start (:func:`~lvctrl.sim.metrics.srs_lead_s`: its memory of earlier input below
    e^-8) and its peak is taken over the window.  ``resolved`` is False for a spectrum of records
    not dense enough for it (the 400 Hz mid-hold samples alias the content above 200 Hz into
    every natural frequency): ``note`` says so.
    """

    design: str
    window_s: tuple
    q: float
    freq_hz: np.ndarray
    srs_g: dict
    resolved: bool = True
    note: str = ""
    records_hz: float = 0.0

    def summary(self) -> dict:
        """The JSON fields."""
        return {"window_s": list(self.window_s), "q": self.q, "freq_hz": self.freq_hz.tolist(),
                "records_hz": self.records_hz, "resolved": self.resolved, "note": self.note,
                **{f"{k}_g": v.tolist() for k, v in self.srs_g.items()}}

    def report(self) -> str:
        """Each spectrum's peak and where it is, design against baseline."""
        lines = [f"SRS {self.window_s[0]:g}-{self.window_s[1]:g} s (Q = {self.q:g}, absolute "
                 f"acceleration, {self.freq_hz[0]:.3g}-{self.freq_hz[-1]:.3g} Hz, from records at "
                 f"{self.records_hz:g} Hz): peak g at Hz"]
        if self.note:
            lines.append(f"  note: {self.note}")
        for name, v in self.srs_g.items():
            i = int(np.argmax(v))
            lines.append(f"  {name:24} {v[i]:8.3f} g at {self.freq_hz[i]:7.2f} Hz")
        return "\n".join(lines)

    def to_csv(self, path: str | Path) -> None:
        """One row per natural frequency: ``freq_hz`` and each spectrum in g."""
        with atomic_open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["freq_hz"] + [f"{k}_g" for k in self.srs_g])
            for i, f in enumerate(self.freq_hz):
                w.writerow([f"{f:.9g}"] + [f"{v[i]:.9g}" for v in self.srs_g.values()])

    def plot(self, path: str | Path | None = None):
        """The spectra as a figure (:func:`lvctrl.plotting.plot_srs`): returned open without a
        ``path`` (a notebook shows it), else written there and the path returned."""
        from ..plotting import plot_srs

        fig = plot_srs(self, path)
        return fig if path is None else Path(path)


@dataclass(frozen=True, eq=False)
class VerificationResult:
    """A design verified on the flight, with the baseline on the same noise.

    The scalar fields are those of the JSON report; arrays are over the
    samples (mid-hold instants ``t_s``, 400 Hz).
    """

    design: str
    seed: object
    span_s: tuple
    payload_rms_g: float
    sub_rms_g: float
    baseline_payload_rms_g: float
    baseline_sub_rms_g: float
    peak_stroke_m: float
    actuator_rms_n: float
    actuator_peak_n: float
    actuator_power_rms_w: float
    saturated_fraction: float
    #: what failed on the flight, axial and lateral (:class:`~lvctrl.sim.verdict.Verdict`;
    #: ``str(verdict)`` is ``stable`` or the codes)
    verdict: Verdict
    diverged_at_s: float | None
    t_s: np.ndarray = field(repr=False)
    accel_g: dict = field(repr=False)        # relative, by component
    accel_abs_g: dict = field(repr=False)    # absolute specific force, by component
    stroke_m: np.ndarray = field(repr=False)
    actuator_n: np.ndarray = field(repr=False)
    power_w: np.ndarray = field(repr=False)
    baseline_accel_g: dict = field(repr=False)
    sample_rate_hz: float = 400.0
    events: tuple = ()
    #: the lateral axis (:class:`lvctrl.sim.lateral.LateralSummary`), unless verify(lateral=False)
    lateral: object = field(default=None, repr=False)
    #: the frozen closed loop (plant + controller) at every block edge of the span
    #: (:class:`~lvctrl.sim.records.FrozenCheck`; None: passive)
    frozen: FrozenCheck | None = None
    #: the share of holds at the force limit above which the loop is not called stable
    max_saturated_fraction: float = MAX_SATURATED_FRACTION
    #: the records' points per hold: 1, the mid-hold samples; more, the arrays at that many
    #: times 400 Hz (and the power's RMS the continuous-time one too)
    points_per_hold: int = 1
    #: the RMS of the accelerations and forces are the continuous signals' (the engine's
    #: exact hold integrals); False for a digital controller's loop: its samples'
    rms_continuous: bool = True
    #: why the lateral axis was not flown though asked (an N-DoF vehicle), or None
    lateral_note: str | None = None
    #: the shock-spectrum window asked for (``verify(srs_window=...)``) and the accelerations
    #: recorded densely over it and its lead-in: ``<component>`` and ``baseline_<component>``
    #: -> (t_s, g) at :data:`~lvctrl.sim.metrics.SRS_POINTS_PER_HOLD` points per hold
    srs_window_s: tuple | None = None
    shock_records: dict | None = field(default=None, repr=False)
    shock_records_hz: float = 0.0

    @property
    def stable(self) -> bool:
        """No divergence, frozen-stable at every instant of the span, not held up by a force
        limit, on both loops (:mod:`lvctrl.sim.verdict`)."""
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

    def psd(self, component: str = "payload", *, baseline: bool = False, nperseg: int = 1024):
        """Welch PSD (g^2/Hz) of a component's relative acceleration."""
        src = self.baseline_accel_g if baseline else self.accel_g
        return psd(src[component], self.sample_rate_hz, nperseg)

    def spectrogram(self, component: str = "payload", *, baseline: bool = False, nperseg: int = 256):
        """(f Hz, t s, Sxx g^2/Hz); t is flight time."""
        src = self.baseline_accel_g if baseline else self.accel_g
        f, tt, sxx = spectrogram(src[component], self.sample_rate_hz, nperseg)
        return f, tt + self.t_s[0] - 0.5 / self.sample_rate_hz, sxx

    def transmission_ratio(self, component: str = "payload", nperseg: int = 1024):
        """PSD ratio to the baseline on the same noise (thesis Figs 29, 31)."""
        return transmission_ratio(self.accel_g[component], self.baseline_accel_g[component],
                                  self.sample_rate_hz, nperseg)

    def srs(self, window_s: tuple | None = None, *, components=("payload", "sub"), q: float = 10.0,
            freq_hz=None) -> ShockSpectrum:
        """:class:`ShockSpectrum` of ``components`` (and the baseline's) over ``window_s``
        (flight time, s; default the one the result was verified for, ``verify(srs_window=...)``,
        else the whole span), quality factor ``q``, natural frequencies ``freq_hz`` (default 12
        per octave from 5 Hz to :data:`~lvctrl.sim.metrics.SRS_TOP_HZ`).

        From the dense records ``verify(srs_window=...)`` kept over the window and its lead-in
        when they cover them; else from the result's own records (the mid-hold samples unless
        ``points_per_hold``), which is said (``resolved`` False) unless they have at least
        :data:`~lvctrl.sim.metrics.SRS_POINTS_PER_HOLD` points per hold.
        """
        if window_s is None:
            window_s = self.srs_window_s if self.srs_window_s is not None else self.span_s
        t0, t1 = float(window_s[0]), float(window_s[1])
        check_window(t0, t1, self.span_s)
        q = check_positive("q", q)
        lead = srs_lead_s(q, 5.0 if freq_hz is None else float(np.min(freq_hz)))
        dense = self.shock_records
        if dense and all(c in dense for c in components):
            t = dense[components[0]][0]
            covered = t.size > 1 and t[0] <= max(t0 - lead, self.span_s[0]) + 1e-9 and t[-1] >= t1 - 1e-3
        else:
            covered = False
        if covered:
            fs = self.shock_records_hz
            series = {key: dense[key][1] for c in components for key in (c, f"baseline_{c}")}
            resolved, note = True, ""
        else:
            for c in components:
                if c not in self.accel_g:
                    raise ValueError(f"components: got {c!r}; allowed: {', '.join(self.accel_g)}")
            t, fs = self.t_s, self.sample_rate_hz
            series = {key: src[c] for c in components for key, src in
                      ((c, self.accel_g), (f"baseline_{c}", self.baseline_accel_g))}
            resolved = self.points_per_hold >= SRS_POINTS_PER_HOLD
            note = "" if resolved else (
                f"from records at {fs:g} Hz: their aliasing and sampled peaks put this SRS off the flight's by up "
                "to 30 % (verify(srs_window=...) records a continuous loop densely over the window; a digital "
                "controller's loop is recorded at its hold's samples only)")
        # from rest at the lead-in's start (the span's if later), whatever records: one answer
        begin = int(np.searchsorted(t, t0 - lead - 1e-9)) if covered else 0
        first = int(np.searchsorted(t, t0)) - begin
        end = int(np.searchsorted(t, t1, side="right"))
        if end - begin - first < 2:
            raise ValueError(f"srs window: got {t0:g}:{t1:g} s; allowed: a window of at least two samples")
        f = srs_frequencies(fs, f_hi_hz=SRS_TOP_HZ) if freq_hz is None else freq_hz
        out = {}
        for key, x in series.items():
            f, out[key] = srs(x[begin:end], fs, f, q, from_rest=True, peak_from=first)
        return ShockSpectrum(self.design, (t0, t1), float(q), f, out, resolved, note, float(fs))

    def sliding_rms(self, component: str = "payload", window_s: float = 1.0):
        """(flight time s, RMS g) over consecutive windows."""
        tt, r = sliding_rms(self.accel_g[component], self.sample_rate_hz, window_s)
        return tt + self.t_s[0] - 0.5 / self.sample_rate_hz, r

    def summary(self) -> dict:
        """The JSON fields."""
        return {
            "design": self.design, "seed": self.seed if not isinstance(self.seed, np.random.Generator)
            else "generator", "span_s": list(self.span_s),
            "payload_rms_g": self.payload_rms_g, "sub_rms_g": self.sub_rms_g,
            "baseline_payload_rms_g": self.baseline_payload_rms_g,
            "baseline_sub_rms_g": self.baseline_sub_rms_g,
            "payload_change_vs_baseline_pct": self.payload_change_vs_baseline_pct,
            "sub_change_vs_baseline_pct": self.sub_change_vs_baseline_pct,
            "peak_stroke_m": self.peak_stroke_m, "actuator_rms_n": self.actuator_rms_n,
            "actuator_peak_n": self.actuator_peak_n,
            "actuator_power_rms_w": self.actuator_power_rms_w,
            "saturated_fraction": self.saturated_fraction,
            "stable": self.stable, "verdict": self.verdict.text, "verdict_first_s": self.verdict.first_s,
            "findings": self.verdict.summary(), "diverged_at_s": self.diverged_at_s,
            "frozen_stable": self.frozen_stable, "frozen_max_real_rad_s": self.frozen_max_real_rad_s,
            "frozen_unstable_from_s": None if self.frozen is None else self.frozen.first_unstable_s,
            "max_saturated_fraction": self.max_saturated_fraction,
            "points_per_hold": self.points_per_hold,
            "rms": "continuous" if self.rms_continuous else "mid-hold samples",
            **({} if self.lateral is None else {"lateral": self.lateral.summary()}),
            **({} if self.lateral_note is None else {"lateral_note": self.lateral_note}),
        }

    def report(self) -> str:
        """The text ``lvctrl verify`` prints: axial RMS against the baseline, stroke and
        force, and the lateral summary (:meth:`lvctrl.sim.lateral.LateralSummary.report`)."""
        seed = self.seed if not isinstance(self.seed, np.random.Generator) else "generator"
        lines = [f"# {self.design}: verified on the flight {self.span_s[0]:g}-{self.span_s[1]:g} s, "
                 f"seed {seed}"]
        lines += self.verdict.lines() or [f"stable: frozen-stable at every instant {self.span_s[0]:g}-"
                                          f"{self.span_s[1]:g} s, no divergence, not held up by a force limit"]
        if self.t_s.size == 0:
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
            f"peak stroke {1e3 * self.peak_stroke_m:.3f} mm, actuator RMS {self.actuator_rms_n:.1f} N "
            f"(peak {self.actuator_peak_n:.1f} N, saturated {100 * self.saturated_fraction:.2f} % of "
            f"samples), actuator power RMS {self.actuator_power_rms_w:.2f} W")
        if self.lateral is not None:
            lines.append(self.lateral.report(self.span_s))
        if self.lateral_note:
            lines.append(f"lateral: {self.lateral_note}")
        return "\n".join(lines)

    @property
    def ok(self) -> bool:
        """The verdict is ``stable`` on both loops (``lvctrl verify`` exits 3 otherwise)."""
        return self.stable

    def _change(self, value: float, base: float) -> float:
        """% change vs the baseline; NaN where the baseline is numerically zero (a coast)."""
        if not base > BASELINE_FLOOR_G:
            return float("nan")
        return 100.0 * (value / base - 1.0)

    def to_json(self, path: str | Path, *, shock: ShockSpectrum | None = None) -> None:
        """Write :meth:`summary` (and a :class:`ShockSpectrum` as ``"srs"``) as JSON, whole or
        not at all."""
        data = self.summary() if shock is None else {**self.summary(), "srs": shock.summary()}
        with atomic_open(path, "w") as fh:  # NaN (no baseline to compare with) as null
            fh.write(json.dumps(finite_or_none(data), indent=2, allow_nan=False) + "\n")

    def to_npz(self, path: str | Path) -> None:
        arrays = {"t_s": self.t_s, "stroke_m": self.stroke_m, "actuator_n": self.actuator_n,
                  "power_w": self.power_w}
        for c in self.accel_g:
            arrays[f"a_{c}_g"] = self.accel_g[c]
            arrays[f"a_{c}_abs_g"] = self.accel_abs_g[c]
            arrays[f"baseline_a_{c}_g"] = self.baseline_accel_g[c]
        with atomic_open(path, "wb") as fh:  # exactly ``path``: no ".npz" appended
            np.savez_compressed(fh, **arrays)

    def to_csv(self, path: str | Path) -> None:
        points = list(self.accel_g)
        cols = ["t_s"] + [f"a_{c}_g" for c in points] + [f"a_{c}_abs_g" for c in points] \
            + ["stroke_m", "actuator_n", "power_w"]
        data = np.column_stack([self.t_s] + [self.accel_g[c] for c in points]
                               + [self.accel_abs_g[c] for c in points]
                               + [self.stroke_m, self.actuator_n, self.power_w])
        with atomic_open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(cols)
            w.writerows([[f"{v:.9g}" for v in row] for row in data])

    def plot(self, directory: str | Path | None = None) -> dict:
        """The PSD, spectrogram, transmission-ratio, time-history (and lateral) figures, by name
        (:func:`lvctrl.plotting.verification_figures`): open matplotlib figures (a notebook shows
        them), or with ``directory`` written there and their paths."""
        from ..plotting import verification_figures

        return verification_figures(self, directory)


def _lateral(design: Design, flight: Flight, draws: np.ndarray, t0: float, t1: float, samples,
             force: np.ndarray, shared, controller=None, kw: dict | None = None):
    """The lateral run beside the axial one and its summary (fairing envelope, GN&C floor).
    Without a lateral controller the run depends on the isolator alone and is shared."""
    veh = flight.vehicle
    key = ("lateral", design.isolator) + shared if shared and design.lateral is None else None
    lrec = _shared_run(key, lambda: fly_lateral(design, flight, draws, t0, samples=samples,
                                                axial_force_n=force, controller=controller, **(kw or {})))
    return _lateral_summary(design, lrec, (t0, t1), veh, force)


def _lateral_summary(design: Design, lrec: SimulationRecord, span: tuple, veh: Vehicle,
                     force: np.ndarray):
    """:func:`lateral_summary` of a design's lateral record beside its axial ``force``, N."""
    return lateral_summary(lrec, isolator_floor(design, span, veh), veh, axial_force_n=force,
                           axial_limit_n=design.actuator.limit_n)


def _span_flight(veh: Vehicle, k0: int, k1: int, draws: np.ndarray, coupled: bool, seed, kw: dict):
    """(flight, its samples on the span, the key of the runs shared on this seed or None).

    What does not depend on the design is computed once per session: the flight and its
    samples (:func:`lvctrl.sim.samples.span_flight`, shared with the studies) and, for an
    integer seed, the baseline and a passive lateral run.  A coupled flight ("Vibes")
    depends on the noise and is flown each time.
    """
    ts = veh.environment.sample_time_s
    t0, n = k0 * ts, k1 - k0
    if coupled:
        flight = fly(veh, t_end=span_end_s(veh, k1))
        env = make_environment(flight, span_s=(t0, k1 * ts), white_noise=draws)
        flight = fly(veh, t_end=flight.t_end_s, vibes=couple(flight, env), rtol=1e-8, atol=1e-6)
        return flight, flight_samples(flight, t0, n), None
    shared = None
    if isinstance(seed, (int, np.integer)):
        shared = (veh, k0, k1, int(seed), tuple(sorted(kw.items())))
    return (*span_flight(veh, k0, k1), shared)


_SHARED: collections.OrderedDict = collections.OrderedDict()
_SHARED_MAX = 32


def clear_module_caches() -> None:
    """Forget the runs shared across verifications (the baselines, the lateral runs);
    :func:`lvctrl.caches.clear_caches` calls it."""
    _SHARED.clear()


def _shared_run(key, run):
    """``run()``, remembered under ``key`` (None: not shared) for the rest of the session:
    the baseline on a seed and vehicle, a lateral run that depends on the isolator only."""
    if key is None:
        return run()
    if key in _SHARED:
        _SHARED.move_to_end(key)
        return _SHARED[key]
    out = _SHARED[key] = run()
    for arr in (out.t_s, out.record, out.saturated):  # shared: nobody may change it
        arr.flags.writeable = False
    while len(_SHARED) > _SHARED_MAX:
        _SHARED.popitem(last=False)
    return out


def _head(rec: SimulationRecord, n: int) -> SimulationRecord:
    """The first ``n`` holds of a record."""
    return dataclasses.replace(rec, t_s=rec.t_s[:n], record=rec.record[:n], saturated=rec.saturated[:n],
                               nodes=None if rec.nodes is None else rec.nodes[:n],
                               hold_mean_square=None if rec.hold_mean_square is None
                               else rec.hold_mean_square[:n])


def _g(rec: SimulationRecord, g0: float, kind: str, points) -> dict:
    """Each recorded point's acceleration (relative to the CM, or absolute), g."""
    suffix = "_m_s2" if kind == "rel" else "_abs_m_s2"
    return {c: rec.fine(f"a_{c}{suffix}")[1] / g0 for c in points}


@one_blas_thread
def verify(
    design: Design | str | Path,
    *,
    span_s: tuple[float, float] = (0.0, 90.0),
    seed=0,
    white_noise: np.ndarray | None = None,
    coupled: bool = False,
    refresh_tol: float = 1e-2,
    max_block_s: float = 1.0,
    scale_tol: float = 1e-2,
    vehicle: Vehicle | str | None = None,
    lateral: bool = True,
    controller=None,
    lateral_controller=None,
    feedback: str = "negative",
    seeds=None,
    points_per_hold: int = 1,
    computation_delay: bool = False,
    srs_window: tuple | None = None,
) -> VerificationResult | list[VerificationResult]:
    """Fly ``design`` through the flight and measure what the payload sees.

    Parameters
    ----------
    design : Design or path
        A design file or a loaded design.
    span_s : (float, float)
        Start and end of the simulated window, s, on the 1/400 s grid.
    seed : int or numpy.random.Generator
        Noise seed (default 0).  With an int the draw of sample k is the same
        for any span; the same seed gives the same numbers.
    white_noise : ndarray, shape (n_samples, 2), optional
        Raw unit-variance draws for the span's samples, overriding ``seed``.
    coupled : bool
        Put the vibration forces into the ascent's speed equation ("Vibes").
    refresh_tol, max_block_s : float
        When the frozen coefficients are refreshed (see the module notes).
    vehicle : Vehicle or path, optional
    controller, lateral_controller : control.StateSpace or TransferFunction, optional
        Fly these instead of the design's own controllers (axial; lateral, on the
        differential actuators): continuous-time systems from the plant outputs their
        inputs are named after (one or several) to the actuator force, designed for
        ``feedback``: ``"negative"`` (python-control's ``control.feedback(P, K)``, the
        default) or ``"positive"`` (lvctrl's ``u = K y``, what
        :func:`lvctrl.controllers.build_controller` gives).  The axial ``controller`` may
        also be a discrete-time python-control ``nlsys`` with ``dt`` the hold: a nonlinear
        or adaptive law stepped once per hold (:mod:`lvctrl.sim.nonlinear`; one seed; its
        frozen stability that of its linearisation at the origin).
    lateral : bool
        Also fly the lateral (rocking) model on the same noise with the gust
        (:mod:`lvctrl.lateral_sim`): peak payload-top displacement against the
        fairing envelope, and the isolator modes against the GN&C floor.  Not flown for
        a vehicle with an N-DoF ``[chain]`` (the rocking model needs the five components'
        lengths and inertias): the result then has no lateral summary.
    computation_delay : bool
        With a digital ``controller``: its force computed from a sample is applied at the
        next one (a flight computer's one-sample computation delay).
    points_per_hold : int
        1 (default): the records at the middle of each 1/400 s hold.  2, 4 .. 32: the
        records at that many points of every hold (the arrays, PSDs, spectrograms and SRS
        at that many times 400 Hz, to 1600 Hz with 8).  Either way the RMS of the
        accelerations and of the force are those of the continuous signals, each hold's
        mean square integrated exactly (:mod:`lvctrl.sim.engine`); the actuator power's
        RMS (a product) is over the mid-hold samples with 1 and by Romberg's rule on the
        points with more.
    srs_window : (float, float), optional
        A shock-spectrum window (s, inside the span): the accelerations are also recorded at
        :data:`~lvctrl.sim.metrics.SRS_POINTS_PER_HOLD` points per hold over it and its lead-in,
        so that :meth:`VerificationResult.srs` is the flight's (within 0.5 % of 32 points per
        hold), not the aliased mid-hold samples'.
    seeds : iterable of int, optional
        Many flights at once: the design, its baseline and the lateral run flown on all
        these seeds together through one set of transitions
        (:func:`lvctrl.sim.engine.simulate_many`; :data:`SEED_CHUNK` seeds at a time),
        a list of results in the seeds' order, each equal to ``verify(design,
        seed=s)``'s.  Not with ``seed``, ``white_noise`` or ``coupled``.

    Returns
    -------
    VerificationResult, or a list of them with ``seeds``
        With the baseline (hard mount) simulated on the same noise.  A design
        that diverges is reported with ``stable = False`` and ``diverged_at_s``;
        its records stop there (no NaN).
    """
    veh = resolve_vehicle(vehicle)
    design = resolve_design(design, veh)
    note = (NDOF_LATERAL_NOTE if lateral and not veh.axial_layout.lateral else None)
    lateral = lateral and veh.axial_layout.lateral
    ts = veh.environment.sample_time_s
    k0, k1 = span_indices(span_s, veh, ts)
    t0 = k0 * ts
    kw = {"refresh_tol": refresh_tol, "max_block_s": max_block_s, "scale_tol": scale_tol,
          "points_per_hold": check_points_per_hold(points_per_hold)}
    if srs_window is not None:
        srs_window = (float(srs_window[0]), float(srs_window[1]))
        check_window(*srs_window, (t0, k1 * ts), "srs_window")
    # a law stepped once per hold (a nonlinear law, a digital period of several holds) flies
    # on the engine's law path; frozen_ctrl is the linear controller whose frozen loop is checked
    law = None
    if is_nonlinear_law(controller):
        if computation_delay:
            raise ValueError("computation_delay: got True with a nonlinear law; allowed: False")
        ctrl = own = None
        law = NonlinearLaw(controller, veh.axial_layout.output_names, ts, feedback)
        frozen_ctrl = linearized_law(controller, feedback)
    else:
        ctrl = (None if controller is None
                else StateSpaceSpec.from_lti(controller, feedback, computation_delay).realization())
        frozen_ctrl = ctrl
        own = ctrl if ctrl is not None or design.controller_type != "statespace" else \
            controller_realization(design, vehicle=veh)
        if own is not None and period_holds(own.dt, ts) > 1:  # a digital period of several holds
            law, frozen_ctrl = PeriodLaw(own, veh.axial_layout.output_names, ts), own
    if law is not None and (seeds is not None or kw["points_per_hold"] != 1 or srs_window is not None):
        raise ValueError("controller: a law stepped per hold (a nonlinear law, a digital period of several holds) "
                         "flies one seed at a time, its records at mid-hold; allowed: seeds=None, "
                         "points_per_hold=1, srs_window=None")
    lat_ctrl = (None if lateral_controller is None
                else StateSpaceSpec.from_lti(lateral_controller, feedback).realization())
    if seeds is not None:
        if white_noise is not None or coupled or seed != 0:
            raise ValueError("seeds: given with seed, white_noise or coupled; allowed: seeds alone "
                             "(an iterable of integers >= 0)")
        return [dataclasses.replace(r, lateral_note=note) for r in
                _verify_seeds(design, veh, _check_seed_list(seeds, k1 - k0, kw["points_per_hold"]), k0, k1, kw,
                              ctrl, lat_ctrl, lateral,
                              srs_window)]
    draws = noise_draws(k0, k1, seed, white_noise)
    digital = own is not None and getattr(own, "dt", 0.0) > 0  # its records are the hold's samples only
    kw_axial = _with_srs_nodes(kw, None if digital else srs_window, t0, ts, k1 - k0)
    flight, samples, shared = _span_flight(veh, k0, k1, draws, coupled,
                                           seed if white_noise is None else None, kw_axial)
    rec = (simulate_design(design, flight, draws, t0, samples=samples, controller=ctrl, **kw_axial)
           if law is None else _fly_law(design, flight, draws, t0, samples, law, kw, frozen_ctrl))
    base = _shared_run(("baseline",) + shared if shared else None, lambda: simulate_designs(
        baseline_design(veh), flight, draws[None], t0, samples=samples, records=baseline_records(veh),
        **kw_axial)[0])
    lat = (_lateral(design, flight, draws, t0, k1 * ts, samples, rec["actuator_n"],
                    shared[:-1] + (tuple(sorted(kw.items())),) if shared and lat_ctrl is None else None,
                    lat_ctrl, kw) if lateral else None)
    name = design.name if controller is None else flown_name(design, controller)
    return dataclasses.replace(_result(design, seed if white_noise is None else "white_noise", (t0, k1 * ts),
                                       rec, base, flight, lat, name=name, srs_window=srs_window),
                               lateral_note=note)


def _with_srs_nodes(kw: dict, srs_window, t0: float, ts: float, n: int) -> dict:
    """The engine options of the axial runs: ``kw``, and with a shock-spectrum window the
    records at :data:`~lvctrl.sim.metrics.SRS_POINTS_PER_HOLD` points per hold over it and its
    lead-in (the whole span if the records have several points per hold already)."""
    if srs_window is None or kw["points_per_hold"] >= SRS_POINTS_PER_HOLD:
        return kw
    if kw["points_per_hold"] > 1:
        return dict(kw, points_per_hold=SRS_POINTS_PER_HOLD)
    return dict(kw, points_per_hold=SRS_POINTS_PER_HOLD, node_range=srs_node_range(srs_window, t0, ts, n))


def flown_name(design: Design, controller) -> str:
    """The name of a run of ``controller`` in ``design``'s loop: ``<design>+<controller>`` (the
    controller's python-control name, made fit for a file name)."""
    import re

    raw = str(getattr(controller, "name", "") or "controller")
    tag = re.sub(r"[^A-Za-z0-9_.@-]+", "_", raw).strip("_.") or "controller"
    return f"{design.name}+{tag}"[:100]


def _fly_law(design: Design, flight: Flight, draws: np.ndarray, t0: float, samples, law,
             kw: dict, frozen_ctrl) -> SimulationRecord:
    """The axial open loop of ``design`` closed by ``law`` stepped once per hold (a nonlinear
    law, :mod:`lvctrl.sim.nonlinear`, or a digital controller of a period of several holds,
    :class:`~lvctrl.sim.sampled.PeriodLaw`; :func:`~lvctrl.sim.engine.simulate_law`), the
    design's force limit applied; its frozen check that of ``frozen_ctrl`` (the law's
    linearisation, a digital realization) closing the same open loop."""
    limit = design.actuator.limit_n
    open_loop = AxialModel(design, flight.vehicle, OPEN_LOOP)
    return simulate_law(open_loop, flight, draws, t0, law, samples=samples,
                        limits=None if limit is None else np.full(draws.shape[0], float(limit)),
                        mean_squares=integrated_records("axial"), frozen_model=SampledModel(open_loop, frozen_ctrl),
                        **{k: v for k, v in kw.items() if k != "points_per_hold"})


def linearized_law(sys, feedback: str = "negative"):
    """The law's linearisation at the origin (``control.linearize``, state and inputs 0) as
    a digital controller's realization: what the frozen stability check of a nonlinear law
    looks at."""
    import control

    lin = control.linearize(sys, np.zeros(sys.nstates), np.zeros(sys.ninputs))
    lin = control.ss(lin.A, lin.B, lin.C, lin.D, sys.dt, inputs=list(sys.input_labels),
                     outputs=list(sys.output_labels))
    return StateSpaceSpec.from_lti(lin, feedback).realization()


def check_window(t0: float, t1: float, span_s: tuple, option: str = "--srs") -> None:
    """A ``ValueError`` naming ``option`` unless ``span_s[0] <= t0 < t1 <= span_s[1]``."""
    if not (span_s[0] <= t0 < t1 <= span_s[1]):
        raise ValueError(f"{option}: got {t0:g}:{t1:g} s; allowed: START < END inside the verified span "
                         f"{span_s[0]:g}:{span_s[1]:g} s")


#: how many seeds :func:`verify` flies together with ``seeds=`` (the records of a chunk are
#: in memory at once: about 6 MB per seed and run over 90 s)
SEED_CHUNK = 32


#: what :func:`verify` reports instead of the lateral axis on an N-DoF vehicle
NDOF_LATERAL_NOTE = ("not flown: the vehicle's N-DoF [chain] gives no lengths and inertias per mass "
                     "(the rocking model is the five components')")


def baseline_records(vehicle: Vehicle) -> tuple:
    """What a verification reads of its baseline: every point's relative acceleration (their
    RMS and spectra beside the design's; the thesis's five components); the force is always
    recorded."""
    return tuple(f"a_{c}_m_s2" for c in vehicle.axial_layout.points)


#: The most memory (bytes) ``verify(seeds=...)``'s results may take: they keep every seed's
#: records (``lvctrl.compare`` keeps only the metrics of many flights).
MAX_RESULT_BYTES = 8e9


def _check_seed_list(seeds, holds: int = 36000, points: int = 1) -> list[int]:
    """``seeds`` as a non-empty list of integers >= 0 whose results fit in
    :data:`MAX_RESULT_BYTES`, or a ``ValueError`` naming it (with the estimate)."""
    try:
        n = len(seeds)
    except TypeError:
        n = None
    per_seed = holds * points * 30 * 8.0  # the design's and the baseline's records and arrays, float64
    if n is not None and n * per_seed > MAX_RESULT_BYTES:
        raise ValueError(f"seeds: got {n} seeds, whose results keep about {n * per_seed / 1e9:.3g} GB of records; "
                         f"allowed: at most {int(MAX_RESULT_BYTES // per_seed)} (lvctrl.compare flies many seeds "
                         "and keeps only their metrics)")
    try:
        out = list(seeds)
    except TypeError:
        out = None
    if not out or not all(isinstance(s, (int, np.integer)) and not isinstance(s, bool) and s >= 0
                          for s in out):
        raise ValueError(f"seeds: got {seeds!r}; allowed: a non-empty iterable of integers >= 0")
    return [int(s) for s in out]


def _verify_seeds(design: Design, veh: Vehicle, seeds: list[int], k0: int, k1: int, kw: dict, ctrl,
                  lat_ctrl, lateral: bool, srs_window=None) -> list[VerificationResult]:
    """:func:`verify` on many seeds: each chunk of seeds flown together, design, baseline and
    lateral run; per seed the result ``verify(design, seed=s)`` gives."""
    ts = veh.environment.sample_time_s
    t0, t1 = k0 * ts, k1 * ts
    flight, samples = span_flight(veh, k0, k1)
    own = ctrl if ctrl is not None else controller_realization(design, vehicle=veh)
    digital = own is not None and getattr(own, "dt", 0.0) > 0
    out = []
    for c in range(0, len(seeds), SEED_CHUNK):
        chunk = seeds[c:c + SEED_CHUNK]
        draws = np.stack([noise_draws(k0, k1, s, None) for s in chunk])
        kw_axial = _with_srs_nodes(kw, None if digital else srs_window, t0, ts, k1 - k0)
        recs = simulate_designs(design, flight, draws, t0, samples=samples, controller=ctrl, **kw_axial)
        bases = simulate_designs(baseline_design(veh), flight, draws, t0, samples=samples,
                                 records=baseline_records(veh), **kw_axial)
        lrecs = (fly_lateral_many(design, flight, draws, t0, samples=samples,
                                  axial_forces_n=[r["actuator_n"] for r in recs], controller=lat_ctrl, **kw)
                 if lateral else [None] * len(chunk))
        for s, rec, base, lrec in zip(chunk, recs, bases, lrecs):
            lat = None if lrec is None else _lateral_summary(design, lrec, (t0, t1), veh,
                                                             rec["actuator_n"])
            out.append(_result(design, s, (t0, t1), rec, base, flight, lat,
                               name=design.name if ctrl is None else flown_name(design, ctrl), srs_window=srs_window))
    return out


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


def _result(design: Design, seed, span: tuple, rec: SimulationRecord, base: SimulationRecord,
            flight: Flight, lat, *, name: str | None = None, srs_window=None) -> VerificationResult:
    """The :class:`VerificationResult` of a design's record and its baseline's (``name``: the
    result's, default the design's)."""
    veh = flight.vehicle
    g0, ts = veh.earth.g0_m_s2, veh.environment.sample_time_s
    k = rec.points_per_hold
    n = rec.t_s.size
    points = flight.vehicle.axial_layout.points
    acc = _g(rec, g0, "rel", points)
    bacc = {c: v[:n * k] for c, v in _g(base, g0, "rel", points).items()}
    t_fine, force = rec.fine("actuator_n")
    events = tuple((e.name, e.t_s) for e in flight.events() if span[0] <= e.t_s <= span[1])
    metrics = run_metrics(rec, g0, "axial")
    base_head = _head(base, n)
    findings = loop_findings(rec, limited=design.actuator.limit_n is not None)
    if lat is not None:
        findings += loop_findings(lat.record, lateral=True, limited=design.actuator.limit_n is not None)
    findings.sort(key=lambda f: np.inf if f.t_s is None else f.t_s)
    return VerificationResult(
        design=name or design.name, seed=seed, span_s=span, **metrics,
        # the baseline on the design's samples, by the same formula as the design's metrics
        **{f"baseline_{m.name}": m.of(base_head, g0) for m in RUN_METRICS
           if m.name in ("payload_rms_g", "sub_rms_g")},
        verdict=Verdict(tuple(findings)), diverged_at_s=rec.diverged_at_s, frozen=rec.frozen,
        t_s=t_fine, accel_g=acc, accel_abs_g=_g(rec, g0, "abs", points), stroke_m=rec.fine("stroke_m")[1],
        actuator_n=force, power_w=force * rec.fine("stroke_rate_m_s")[1], baseline_accel_g=bacc,
        sample_rate_hz=k / ts, events=events, lateral=lat, points_per_hold=k,
        rms_continuous=rec.continuous("a_payload_m_s2"), srs_window_s=srs_window,
        shock_records=_shock_records(rec, base, g0, points) if srs_window is not None else None,
        shock_records_hz=0.0 if rec.nodes is None else (rec.nodes.shape[1] - 1) / ts,
    )
