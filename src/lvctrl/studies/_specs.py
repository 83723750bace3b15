r"""Test specifications from the flights: random vibration, shock, force limits (issue 25).

What a loads engineer hands on is the levels the spacecraft is tested to.  From a design's
flights and the hard mount's on the same noise (:func:`lvctrl.studies._compare.compare` with
the P95/50 environments and the staging window's shock spectra), :func:`specs` derives:

**Random vibration** (NASA-STD-7001A).  The maximum predicted environment (MPE, P95/50 over the
flights, :mod:`lvctrl.studies._mpe`) of the payload's acceleration in each 1/3-octave band, over
bands that hold every mode of the model (the records are taken densely enough,
:func:`points_for_modes`, for bands to 1.25 times the highest mode of the design's and the hard
mount's model over the span: the thesis's hard mount sits at 209-236 Hz, above the 200 Hz
Nyquist frequency of its held noise), is enveloped by straight lines in log-log
(:func:`~lvctrl.studies._levels.envelope`: breakpoints and dB/octave slopes, the form a specification is written in,
never below the MPE in any band).  The **acceptance** level is that envelope but nowhere below
the standard's workmanship minimum (:data:`~lvctrl.studies._levels.WORKMANSHIP`: 0.01 g^2/Hz at 20 Hz, +3 dB/oct to
0.04 g^2/Hz at 80-500 Hz, -3 dB/oct to 0.01 g^2/Hz at 2000 Hz; 6.8 Grms); the **qualification**
level is the acceptance +3 dB for 2 minutes per axis, **protoflight** the acceptance +3 dB for
1 minute (acceptance: 1 minute).  The bands from 20 Hz (the standard's range) are enveloped;
below 20 Hz the launcher's low modes are the sine and transient environment's, and their Grms
is given beside the spec's; above the bands the workmanship floor governs.  Above 200 Hz the
thesis's environment is its 400 Hz held noise's images, part of the model's definition, and the
specification says so. Each level says where the MPE and where the workmanship minimum sets it,
with both Grms, and the MPE's Grms over every band stands beside the flights' continuous RMS
(P95/50), which it matches when the bands hold the whole spectrum.

**Shock.**  The P95/50 over the flights of the staging window's absolute-acceleration SRS
(Q = 10, Smallwood's recursion, which equals ``pyyeti.srs.srs`` to 1e-14 on the same
signal), plus the margin (+3 or +6 dB), enveloped; its **sine equivalent** ``SRS / Q``
(``pyyeti.srs.srs(..., eqsine=True)``) for the low-frequency sine test.

**Force limit** (NASA-HDBK-7004, Scharton's RP-1403 semi-empirical method).  The shaker
test's interface force limit ``S_FF = (M_0 C_n(f))^2 S_AA`` with ``C_n`` pyyeti's
``frclim.sefl`` (``C`` up to the payload's fundamental ``f_0``, ``C (f_0/f)^n`` above),
``M_0`` the payload's mass and ``S_AA`` the qualification input; the payload's fundamental
is the lowest fixed-interface mode that carries at least 5 % of its mass as modal effective
mass (:func:`lvctrl.model._payload.payload_checks`; a payload without one is rigid in the
sense of the method and its limit never rolls off).  The notched input is the specification
where the force it drives through the payload's apparent mass stays below the limit,
``min(S_AA, S_FF / |M(f)|^2)``, and the flight's own interface force (P95/50, the isolator's
force on the payload, ``sum m a``) is given beside the limit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..model._vehicle import resolve_vehicle
from ..sim._engine.options import EngineOptions
from ._levels import (
    DURATIONS_S,
    WORKMANSHIP,
    LogLogSpec,
    RandomSpec,
    ShockSpec,
    band_widths,
    random_spec,
    shock_spec,
)

__all__ = ["ForceLimit", "Specs", "specs", "force_limit", "payload_model", "write_specs", "highest_mode_hz",
           "points_for_modes"]

@dataclass(frozen=True)
class ForceLimit:
    """The semi-empirical force limit of the payload's shaker test (module notes).

    Attributes
    ----------
    c2 : float
        The method's ``C^2`` (dimensionless).
    rolloff_n : float
        The roll-off exponent ``n`` above the fundamental.
    mass_kg : float
        The payload's mass ``M_0``, kg.
    f0_hz : float or None
        The payload's fundamental, Hz (None: rigid in the method's sense, no roll-off).
    freq_hz : numpy.ndarray
        The frequencies the spectra are at, Hz.
    input_g2_hz : numpy.ndarray
        The qualification input ``S_AA``, g^2/Hz.
    limit_n2_hz : numpy.ndarray
        The force limit ``S_FF``, N^2/Hz.
    apparent_mass_kg : numpy.ndarray
        The payload's apparent mass ``|M(f)|`` at the interface, kg.
    notched_g2_hz : numpy.ndarray
        The notched input ``min(S_AA, S_FF / |M|^2)``, g^2/Hz.
    flight_bands_hz : numpy.ndarray or None
        The 1/3-octave bands of the flight's own interface force, Hz.
    flight_interface_n2_hz : numpy.ndarray or None
        That force's P95/50 in each band, N^2/Hz.
    """

    c2: float
    rolloff_n: float
    mass_kg: float
    f0_hz: float | None
    freq_hz: np.ndarray = field(repr=False)
    input_g2_hz: np.ndarray = field(repr=False)
    limit_n2_hz: np.ndarray = field(repr=False)
    apparent_mass_kg: np.ndarray = field(repr=False)
    notched_g2_hz: np.ndarray = field(repr=False)
    flight_bands_hz: np.ndarray | None = field(default=None, repr=False)
    flight_interface_n2_hz: np.ndarray | None = field(default=None, repr=False)

    def notch_depth_db(self) -> float:
        """The deepest notch of the input, dB.

        Returns
        -------
        float
            dB (0: no notch).
        """
        return float(np.max(10 * np.log10(self.input_g2_hz / self.notched_g2_hz)))


def payload_model(vehicle=None):
    """The payload as a model on the shaker (:class:`lvctrl.model._payload.PayloadChecks`):
    its own matrices on an N-DoF vehicle, else the thesis's payload component with its
    sub-component on its spring."""
    from ..model._payload import payload_checks, payload_from_matrices

    veh = resolve_vehicle(vehicle)
    if veh.chain is not None and veh.chain.payload is not None:
        return payload_checks(veh.chain.payload)
    pay = veh.payload
    ks = (2 * math.pi * pay.sub_freq_hz) ** 2 * pay.sub_mass_kg
    return payload_checks(payload_from_matrices(np.diag([pay.component_kg, pay.sub_mass_kg]),
                                                [[ks, -ks], [-ks, ks]], damping_ratio=pay.sub_damping_ratio,
                                                mode_names=["sub"]))


def force_limit(input_spec: LogLogSpec, model, *, c2: float = 2.0, rolloff_n: float = 1.0,
                min_share: float = 0.05, points: int = 400, flight_bands_hz=None,
                flight_interface_n2_hz=None) -> ForceLimit:
    """:class:`ForceLimit` of a payload ``model`` (:func:`payload_model`) under ``input_spec``
    (g^2/Hz), by pyyeti's ``frclim.sefl`` with ``C = sqrt(c2)``.  The input is converted to
    (m/s^2)^2/Hz with the standard gravity for the force."""
    from .._external import pyyeti
    from .._validation import check_positive

    frclim = pyyeti("frclim")

    c2 = check_positive("c2", c2)
    rolloff_n = check_positive("rolloff_n", rolloff_n)
    f = np.geomspace(input_spec.freq_hz[0], input_spec.freq_hz[-1], points)
    s_aa = input_spec.at(f)
    f0 = model.fundamental_hz(min_share)
    c = math.sqrt(c2)
    nfl = np.array([frclim.sefl(c, fi, math.inf if f0 is None else f0, rolloff_n) for fi in f])
    g = 9.80665
    limit = (model.mass_kg * nfl) ** 2 * s_aa * g ** 2
    app = model.apparent_mass_kg(f)
    notched = np.minimum(s_aa, limit / (np.abs(app) ** 2 * g ** 2))
    return ForceLimit(c2, rolloff_n, model.mass_kg, f0, f, s_aa, limit, app, notched,
                      None if flight_bands_hz is None else np.asarray(flight_bands_hz, dtype=float),
                      None if flight_interface_n2_hz is None else np.asarray(flight_interface_n2_hz, dtype=float))


@dataclass(frozen=True)
class Specs:
    """The specifications of a design and of the hard mount on the same flights.

    Attributes
    ----------
    design : str
        The design's name.
    n_seeds : int
        The flights (seeds 0 .. n_seeds-1).
    span_s : (float, float)
        The span flown, s.
    random, baseline_random : RandomSpec
        The random-vibration specifications, the design's and the hard mount's.
    shock, baseline_shock : ShockSpec
        The shock specifications.
    force, baseline_force : ForceLimit
        The force limits.
    highest_mode_hz : float
        The highest modal frequency of the two models over the span, Hz.
    provenance : Provenance or None
        What made them.
    """

    design: str
    n_seeds: int
    span_s: tuple
    random: RandomSpec
    baseline_random: RandomSpec
    shock: ShockSpec
    baseline_shock: ShockSpec
    force: ForceLimit
    baseline_force: ForceLimit
    #: the highest modal frequency of the design's and of the hard mount's model over the span, Hz
    highest_mode_hz: float = math.nan
    #: what made them (:class:`lvctrl._provenance.Provenance`: the design, the vehicle, the seeds ...)
    provenance: object = None

    def report(self) -> list[str]:
        """The specifications as text (what ``lvctrl specs`` prints).

        Returns
        -------
        list of str
            The lines.
        """
        r0 = self.random
        top = r0.bands_hz[-1] * 2 ** (1 / 6)
        lines = [f"# {self.design}: test specifications from {self.n_seeds} flights {self.span_s[0]:g}-"
                 f"{self.span_s[1]:g} s (P95/50)" + ("" if self.design == "baseline" else
                                                    ", beside the hard mount (baseline) on the same noise"),
                 *([self.provenance.line()] + self.provenance.warnings() if self.provenance is not None else []),
                 f"random vibration (NASA-STD-7001A, 20-2000 Hz), payload interface: the flights' 1/3-octave "
                 f"bands {r0.bands_hz[0] * 2 ** (-1 / 6):.1f}-{top:.0f} Hz hold every mode of the model (the "
                 f"highest {self.highest_mode_hz:.1f} Hz)" + (
                     f"; above {r0.held_noise_hz:g} Hz the environment is its noise's hold images (the model's "
                     "400 Hz held noise)" if r0.held_noise_hz and r0.held_noise_hz < top else "")
                 + f"; above {top:.0f} Hz the workmanship minimum governs"]
        alone = self.design == "baseline"  # the hard mount's own: one configuration
        for r in (self.random,) + (() if alone else (self.baseline_random,)):
            low = r.mpe_grms(0.0, WORKMANSHIP.freq_hz[0])
            lines.append(f"  {r.design:<24} MPE {r.mpe_grms():.3f} Grms over every band (the flights' continuous "
                         f"RMS P95/50 {r.flight_rms_g:.3f} g); {r.mpe_grms(WORKMANSHIP.freq_hz[0]):.3f} Grms from "
                         f"20 Hz" + (f", {low:.3f} Grms below 20 Hz (the launcher's low modes: the sine and "
                                     "transient environment's, outside the random test)" if low > 0 else ""))
            for level, minutes in (("acceptance", 1), ("qualification", 2), ("protoflight", 1)):
                g = r.level_grms(level)
                plus = "" if level == "acceptance" else f" + {r.margin_db:g} dB"
                lines.append(f"  {'':<24} {level} {g['level']:.3f} Grms ({minutes} min/axis): "
                             f"{r.governs_text()} (MPE envelope{plus} {g['mpe']:.3f} Grms, workmanship "
                             f"minimum{plus} {g['workmanship']:.3f} Grms)")
        lines.append(f"  {self.design} acceptance breakpoints (Hz, g^2/Hz, dB/oct to the next):")
        lines += [f"    {a:>8} {b:>10} {c:>8}" for a, b, c in self.random.acceptance.rows()]
        lines.append(f"shock, {self.shock.window_s[0]:g}-{self.shock.window_s[1]:g} s (Q = {self.shock.q:g}, "
                     f"P95/50 + {self.shock.margin_db:g} dB, enveloped): peak g at Hz, and the sine equivalent SRS/Q")
        for s in (self.shock,) + (() if alone else (self.baseline_shock,)):
            i = int(np.argmax(s.spec.level))
            lines.append(f"  {s.design:<24} {s.spec.level[i]:9.3f} g at {s.spec.freq_hz[i]:8.2f} Hz; sine equivalent "
                         f"{s.spec.level[i] / s.q:.3f} g; {s.spec.freq_hz.size} breakpoints")
        fl = self.force
        f0 = "none carrying 5 % of the mass (rigid: no roll-off)" if fl.f0_hz is None else f"{fl.f0_hz:.2f} Hz"
        lines.append(f"force limit (semi-empirical, C^2 = {fl.c2:g}, n = {fl.rolloff_n:g}): payload "
                     f"{fl.mass_kg:.1f} kg, fundamental {f0}")
        for name, x in ((self.design, self.force),) + (() if alone else (("baseline", self.baseline_force),)):
            fmax = float(np.sqrt(np.trapezoid(x.limit_n2_hz, x.freq_hz)))
            if x.flight_interface_n2_hz is None:
                flight = "; the flight's interface force is not recorded on an N-DoF payload"
            else:
                rms = np.sqrt(np.sum(band_widths(x.flight_bands_hz) * x.flight_interface_n2_hz))
                flight = f"; the flight's interface force P95/50 {rms:.0f} N RMS (vibration, to {top:.0f} Hz)"
            lines.append(f"  {name:<24} limit {fmax:.0f} N RMS under the qualification input, deepest notch "
                         f"{x.notch_depth_db():.1f} dB{flight}")
        return lines


def specs(design, *, n_seeds: int = 20, span_s=(0.0, 90.0), srs_window=(80.0, 83.0), srs_q: float = 10.0,
          shock_margin_db: float = 3.0, c2: float = 2.0, rolloff_n: float = 1.0, execution=None,
          vehicle=None) -> Specs:
    """:class:`Specs` of ``design`` from ``n_seeds`` flights (and the hard mount's on the same noise).

    Parameters
    ----------
    design : Design or path
    n_seeds : int
        Flights (noise seeds 0 .. n_seeds-1), at least 2.
    span_s : (float, float)
        The span flown, s; the random environment is taken over it.
    srs_window : (float, float)
        The shock window, s (staging at 81.5 s by default).
    srs_q : float
        The shock spectrum's quality factor.
    shock_margin_db : float
        The margin added to the P95/50 SRS (3 or 6 dB).
    c2, rolloff_n : float
        The semi-empirical force limit's ``C^2`` and roll-off exponent ``n``.
    execution : Execution, optional
        Where and how the flights run (:class:`~lvctrl.studies._runs.Execution`).
    vehicle : Vehicle or path, optional
        The vehicle (default the thesis vehicle).

    Returns
    -------
    Specs
        The random, shock and force-limit specifications of the design and of the hard mount.
    """
    from .._validation import check_finite, check_positive
    from ..design._controllers import resolve_design
    from ..sim._verification.flying import is_digital
    from ..sim._verification.results import check_window
    from ._compare import compare
    from ._runs import check_seeds, check_span

    veh = resolve_vehicle(vehicle)
    design = resolve_design(design, veh)
    # every option checked before anything flies
    span = check_span(span_s, veh)
    n_seeds = check_seeds(n_seeds, 2, span)
    check_window(float(srs_window[0]), float(srs_window[1]), span, "srs_window")
    check_positive("srs_q", srs_q)
    check_finite("shock_margin_db", shock_margin_db)
    check_positive("c2", c2)
    check_positive("rolloff_n", rolloff_n)
    if is_digital(design, veh):
        raise InputError(f"design {design.name!r}: a digital controller, whose loop is recorded at its holds' "
                         "samples only (400 Hz: bands to 160 Hz), while the random specification's bands must reach "
                         "the hard mount's mode above 200 Hz; allowed: a continuous controller (fly a digital one "
                         "with lvctrl verify or compare)")
    highest = highest_mode_hz(design, span_s, veh)
    k = points_for_modes(highest, veh.environment.sample_time_s)
    (row,) = compare([design], n_seeds=n_seeds, span_s=span_s, execution=execution, lateral=False, vehicle=veh,
                     mpe=True, engine=EngineOptions(points_per_hold=k), srs_window=srs_window, srs_q=srs_q)
    mine, base = row.mpe, row.baseline_mpe
    top = 0.5 * k / veh.environment.sample_time_s  # the records' Nyquist frequency
    held = 0.5 / veh.environment.sample_time_s  # the held noise's
    rnd, brnd = (random_spec(name, e.bands_hz, e.band_g2_hz["payload"], e.flights, resolved_to_hz=top,
                             flight_rms_g=e.rms_g["payload"], held_noise_hz=held)
                 for name, e in ((mine.design, mine), ("baseline", base)))
    sh = shock_spec(row.design, srs_window, srs_q, row.srs.freq_hz, row.srs.seeds_g["payload"],
                    margin_db=shock_margin_db)
    bsh = shock_spec("baseline", srs_window, srs_q, row.baseline_srs.freq_hz, row.baseline_srs.seeds_g["payload"],
                     margin_db=shock_margin_db)
    model = payload_model(veh)
    resolved = mine.bands_hz * 2 ** (1 / 6) <= top * (1 + 1e-9)  # the flight's force where it is defined

    def flight_force(e):
        return None if e.interface_n2_hz is None else e.interface_n2_hz[resolved]

    fl = force_limit(rnd.qualification, model, c2=c2, rolloff_n=rolloff_n, flight_bands_hz=mine.bands_hz[resolved],
                     flight_interface_n2_hz=flight_force(mine))
    bfl = force_limit(brnd.qualification, model, c2=c2, rolloff_n=rolloff_n, flight_bands_hz=base.bands_hz[resolved],
                      flight_interface_n2_hz=flight_force(base))
    return Specs(row.design, mine.flights, tuple(span_s), rnd, brnd, sh, bsh, fl, bfl, highest, row.provenance)


def highest_mode_hz(design, span_s, vehicle=None) -> float:
    """The highest axial modal frequency (Hz) of ``design``'s isolator and of the hard mount
    on ``vehicle`` over ``span_s`` (the frozen plants at 1 s steps and at the span's ends):
    what the random specification's bands must reach."""
    from ..design._controllers import resolve_design
    from ..model._modes import modes
    from ..sim._verification.verify import baseline_design

    veh = resolve_vehicle(vehicle)
    d = resolve_design(design, veh)
    end = min(float(span_s[1]), np.nextafter(veh.end_s, 0.0))
    times = np.unique(np.concatenate([np.arange(float(span_s[0]), end, 1.0), [end]]))
    top = 0.0
    for iso in (d.isolator, baseline_design(veh).isolator):
        hist = modes(times, isolator_hz=iso.freq_hz, damping_ratio=iso.damping_ratio, vehicle=veh)
        top = max(top, float(np.nanmax(hist.freq_hz)))
    return top


def points_for_modes(top_hz: float, sample_time_s: float) -> int:
    """The records' points per hold whose 1/3-octave bands (``lvctrl.sim._metrics.metrics.resolved_bands``)
    reach 1.25 times ``top_hz`` (a mode's resonance and its half-power band inside them): 2 for the
    thesis (bands to 354 Hz for its 236 Hz hard mount after staging).

    >>> points_for_modes(236.1, 1 / 400), points_for_modes(400.0, 1 / 400)
    (2, 4)
    """
    from ..sim._engine.hold import POINTS_PER_HOLD
    from ..sim._metrics.metrics import resolved_bands

    for k in POINTS_PER_HOLD[1:]:
        fs = k / sample_time_s
        if resolved_bands(fs)[-1] * 2 ** (1 / 6) >= 1.25 * top_hz:
            return k
    raise InputError(f"the model's highest mode: got {top_hz:g} Hz; allowed: below "
                     f"{resolved_bands(POINTS_PER_HOLD[-1] / sample_time_s)[-1] / 1.25:.0f} Hz (the densest "
                     "records' bands)")


def _write_csv(path, header: list[str], rows, prov=None) -> None:
    from .._outputs import csv_rows

    with csv_rows(path, prov) as w:
        w.writerow(header)
        for row in rows:
            w.writerow([f"{v:.9g}" if isinstance(v, float) else v for v in row])


def write_specs(s: Specs, directory) -> list:
    """The specifications' tables as CSV files in ``directory`` (created if missing), each
    written whole or not at all, each after a first ``#`` line naming what made it
    (:class:`lvctrl._provenance.Provenance`); their paths:

    - ``<design>_random_bands.csv``: per 1/3-octave band the design's and the baseline's
      MPE and the design's envelope, acceptance and qualification levels (g^2/Hz);
    - ``<design>_random_spec.csv``: the breakpoints (Hz, g^2/Hz, dB/oct to the next) of each
      level of the design and of the baseline;
    - ``<design>_shock_spec.csv``: per natural frequency the P95/50 SRS and the enveloped
      specification with its sine equivalent (g), design and baseline;
    - ``<design>_force_limit.csv``: per frequency the qualification input, the force limit,
      the payload's apparent mass and the notched input, design and baseline.

    Parameters
    ----------
    s : Specs
        What :func:`specs` gave.
    directory : str or path
        The folder (created if missing).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    from pathlib import Path

    folder = Path(directory)
    folder.mkdir(parents=True, exist_ok=True)
    name = s.design
    out = []
    r, b = s.random, s.baseline_random
    path = folder / f"{name}_random_bands.csv"
    def governs(f):  # which sets the acceptance level at a band's centre (none below 20 Hz)
        if not WORKMANSHIP.freq_hz[0] <= f <= WORKMANSHIP.freq_hz[-1]:
            return "outside the test range"
        env = float(r.envelope.at(f))
        return "MPE" if np.isfinite(env) and env > float(WORKMANSHIP.at(f)) * (1 + 1e-12) else "workmanship"

    _write_csv(path, ["band_hz", "mpe_g2_hz", "baseline_mpe_g2_hz", "envelope_g2_hz", "workmanship_g2_hz",
                      "acceptance_g2_hz", "qualification_g2_hz", "acceptance_governed_by"],
               [[float(f), float(m), float(bm), float(r.envelope.at(f)), float(WORKMANSHIP.at(f)),
                 float(r.acceptance.at(f)), float(r.qualification.at(f)), governs(float(f))]
                for f, m, bm in zip(r.bands_hz, r.mpe_g2_hz, b.mpe_g2_hz)], s.provenance)
    out.append(path)
    path = folder / f"{name}_random_spec.csv"
    rows = []
    for spec in (r, b):
        for level in ("envelope", "acceptance", "qualification", "protoflight"):
            ll = getattr(spec, level)
            slopes = list(ll.slopes_db_oct()) + [float("nan")]
            rows += [[spec.design, level, float(f), float(v), float(sl), DURATIONS_S.get(level, "")]
                     for f, v, sl in zip(ll.freq_hz, ll.level, slopes)]
    _write_csv(path, ["configuration", "level", "freq_hz", "g2_hz", "slope_db_oct_to_next", "duration_s_per_axis"],
               rows, s.provenance)
    out.append(path)
    path = folder / f"{name}_shock_spec.csv"
    sh, bsh = s.shock, s.baseline_shock
    _write_csv(path, ["freq_hz", "p95_50_g", "spec_g", "sine_equivalent_g", "baseline_p95_50_g", "baseline_spec_g"],
               [[float(f), float(p), float(sh.spec.at(f)), float(sh.spec.at(f) / sh.q), float(bp),
                 float(bsh.spec.at(f))] for f, p, bp in zip(sh.freq_hz, sh.p95_50_g, bsh.p95_50_g)], s.provenance)
    out.append(path)
    path = folder / f"{name}_force_limit.csv"
    fl, bfl = s.force, s.baseline_force
    _write_csv(path, ["freq_hz", "input_g2_hz", "limit_n2_hz", "apparent_mass_kg", "notched_g2_hz",
                      "baseline_input_g2_hz", "baseline_limit_n2_hz", "baseline_notched_g2_hz"],
               [[float(f), float(a), float(lim), float(abs(m)), float(n), float(ba), float(bl), float(bn)]
                for f, a, lim, m, n, ba, bl, bn in zip(fl.freq_hz, fl.input_g2_hz, fl.limit_n2_hz,
                                                       fl.apparent_mass_kg, fl.notched_g2_hz, bfl.input_g2_hz,
                                                       bfl.limit_n2_hz, bfl.notched_g2_hz)], s.provenance)
    out.append(path)
    return out
