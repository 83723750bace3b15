"""Signal metrics of the thesis (rmsg, Welch PSD, spectrogram, transmission ratio) and the
one list of run metrics (:data:`RUN_METRICS`) every report is made from.

Every function takes a signal sampled at ``fs`` Hz (the verifier's 400 Hz) and
follows scipy.signal's names and units: a PSD of a signal in g is in g^2/Hz.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ...errors import InputError

__all__ = ["rmsg", "psd", "spectrogram", "transmission_ratio", "sliding_rms", "third_octave_bands",
           "band_average", "srs", "srs_filter", "srs_frequencies", "maximax_psd", "band_spectra",
           "SPECTRA_COMPONENTS", "LATERAL_SPECTRA",
           "RunMetric", "RUN_METRICS", "register_metric", "run_metrics", "metric_records", "change_key",
           "interface_masses", "percent_change", "rms_floor"]


def rmsg(x: np.ndarray) -> float:
    """``rmsg.m``: ``norm(x) / sqrt(N)``, the RMS over the whole record.

    Parameters
    ----------
    x : numpy.ndarray
        The record.

    Returns
    -------
    float
        Its RMS.
    """
    x = np.asarray(x, dtype=float)
    return float(np.linalg.norm(x) / np.sqrt(x.size))


def psd(x: np.ndarray, fs: float, nperseg: int = 1024) -> tuple[np.ndarray, np.ndarray]:
    """One-sided Welch PSD (Hann, 50 % overlap): (f Hz, Pxx in unit^2/Hz).

    Parameters
    ----------
    x : numpy.ndarray
        The signal.
    fs : float
        Its sample rate, Hz.
    nperseg : int
        The Welch segments' length (shortened to the signal's).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The frequencies, Hz, and the PSD, unit^2/Hz.
    """
    import scipy.signal

    x = np.asarray(x, dtype=float)
    return scipy.signal.welch(x, fs=fs, nperseg=min(nperseg, x.size), axis=-1)


def spectrogram(x: np.ndarray, fs: float, nperseg: int = 256,
                noverlap: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(f Hz, t s from the record start, Sxx unit^2/Hz), thesis Figs 13-18 and 22-25.

    A Hann window (side lobes falling 18 dB per octave): the 50 Hz resonant-burn line
    is strong while the second LV mode passes it (57-81 s), and scipy's default Tukey
    window (flat-topped, slowly falling side lobes) leaked it over +-10 Hz at the 70 dB
    the figures show: a sharp-edged block around the line that is not in the signal.
    """
    import scipy.signal

    x = np.asarray(x, dtype=float)
    n = min(nperseg, x.size)
    return scipy.signal.spectrogram(x, fs=fs, window="hann", nperseg=n,
                                    noverlap=n * 3 // 4 if noverlap is None else noverlap)


def transmission_ratio(x: np.ndarray, reference: np.ndarray, fs: float,
                       nperseg: int = 1024) -> tuple[np.ndarray, np.ndarray]:
    """PSD of ``x`` over PSD of ``reference`` (same noise): thesis Figs 29 and 31."""
    f, p = psd(x, fs, nperseg)
    _, p0 = psd(reference, fs, nperseg)
    return f, p / np.maximum(p0, np.finfo(float).tiny)


def sliding_rms(x: np.ndarray, fs: float, window_s: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """RMS over consecutive windows of ``window_s``: (window centre s from start, RMS)."""
    x = np.asarray(x, dtype=float)
    n = max(1, int(round(window_s * fs)))
    k = x.size // n
    if k == 0:
        return np.array([x.size / (2 * fs)]), np.array([rmsg(x)])
    blocks = x[: k * n].reshape(k, n)
    return (np.arange(k) + 0.5) * n / fs, np.sqrt(np.mean(blocks**2, axis=1))


def srs_frequencies(fs: float, f_lo_hz: float = 5.0, per_octave: int = 12, f_hi_hz: float | None = None) -> np.ndarray:
    """Log-spaced SRS natural frequencies, Hz: ``per_octave`` per octave from ``f_lo_hz`` up
    to ``f_hi_hz`` (default: the record's Nyquist frequency ``fs / 2``, excluded).

    Parameters
    ----------
    fs : float
        The record's sample rate, Hz.
    f_lo_hz : float
        The lowest frequency, Hz.
    per_octave : int
        Frequencies per octave.
    f_hi_hz : float, optional
        The top, Hz (default the Nyquist frequency, excluded).

    Returns
    -------
    numpy.ndarray
        The frequencies, Hz.
    """
    from ..._validation import check_positive

    check_positive("f_lo_hz", f_lo_hz, "Hz")
    check_positive("fs", fs, "Hz")
    top = fs / 2 if f_hi_hz is None else min(float(f_hi_hz) * (1 + 1e-9), fs / 2)
    if f_lo_hz >= top:
        raise InputError(f"f_lo_hz: got {f_lo_hz:g} Hz; allowed: below {top:g} Hz")
    k = np.arange(int(np.ceil(per_octave * np.log2(top / f_lo_hz) - 1e-9)))
    return f_lo_hz * 2.0 ** (k / per_octave)


#: The records' points per hold a shock spectrum is computed from (over its window and lead-in):
#: 6400 Hz; against 32 points per hold its SRS agrees to 0.5 % at every default frequency
#: (``tests/test_loads.py``), the 400 Hz mid-hold samples do not (aliasing: 30 % low at 180 Hz).
SRS_POINTS_PER_HOLD = 16
#: The default SRS natural frequencies: 12 per octave from 5 Hz to this (Hz), a tenth of the
#: records' 6400 Hz (the peak between samples is then within 0.5 %).
SRS_TOP_HZ = 640.0
#: How many of the slowest oscillator's time constants (``Q / (pi f_lo)``) of input each
#: oscillator is given before its window: its memory of what came before is below e^-8.
SRS_LEAD_TIME_CONSTANTS = 8.0


def srs_lead_s(q: float = 10.0, f_lo_hz: float = 5.0) -> float:
    """The lead-in (s) a shock spectrum's oscillators run before its window, from rest:
    :data:`SRS_LEAD_TIME_CONSTANTS` of the slowest one's decay time ``Q / (pi f_lo)``."""
    return SRS_LEAD_TIME_CONSTANTS * float(q) / (np.pi * float(f_lo_hz))


def srs_node_range(window_s: tuple, t0_s: float, hold_s: float, n: int, q: float = 10.0,
                   f_lo_hz: float = 5.0) -> tuple[int, int]:
    """The holds (of a run of ``n`` holds from ``t0_s``) whose dense records a shock spectrum of
    ``window_s`` needs: from :func:`srs_lead_s` before the window (or the run's start) to its end."""
    a = int(np.floor((float(window_s[0]) - srs_lead_s(q, f_lo_hz) - t0_s) / hold_s))
    b = int(np.ceil((float(window_s[1]) - t0_s) / hold_s)) + 1
    return max(a, 0), min(b, n)


def srs(x: np.ndarray, fs: float, freq_hz: np.ndarray | None = None, q: float = 10.0, *,
        from_rest: bool = False, peak_from: int = 0) -> tuple[np.ndarray, np.ndarray]:
    r"""Absolute-acceleration shock response spectrum (maximax) of the base acceleration ``x``.

    For each natural frequency ``f_n`` (Hz; default :func:`srs_frequencies`) the largest
    ``|absolute acceleration|`` of a single-degree-of-freedom oscillator of quality factor
    ``q`` (damping ratio ``1 / 2q``; 10, the aerospace default) on the base moving with
    ``x``.  Smallwood's ramp-invariant recursion (D. O. Smallwood, "An improved recursive
    formula for calculating shock response spectra", Shock and Vibration Bulletin 51,
    1981): with :math:`A = \zeta\omega_n T`, :math:`B = \omega_d T`, :math:`E = e^{-A}`,
    :math:`S = E \sin B / B`, the oscillator is the filter
    ``b = [1 - S, 2 (S - E cos B), E^2 - S]``, ``a = [1, -2 E cos B, E^2]`` of
    ``scipy.signal.lfilter``: exact for an input linear between samples (``tests/
    test_loads.py`` checks it against ``scipy.signal.lsim``, a half-sine pulse's closed form
    and the resonant response ``q sqrt(1 + 1/q^2)``).  Unless ``from_rest``, each oscillator
    starts in equilibrium with the first sample (a record cut out of a flight, or one with a
    quasi-static part, is then not a step from rest); ``peak_from`` (a sample index) takes
    the peak from there on only, the samples before it a lead-in that brings each
    oscillator to its response at the window's start.  The peak between samples is not
    sought: keep ``f_n`` below about ``fs / 10`` where that matters (the sampled peak of a
    ``f_n = fs / 4`` response is low by up to 30 %).

    Returns
    -------
    freq_hz : ndarray
    srs : ndarray
        In the unit of ``x``.

    Parameters
    ----------
    x : numpy.ndarray
        The base acceleration, any unit.
    fs : float
        Its sample rate, Hz.
    freq_hz : numpy.ndarray, optional
        The oscillators' natural frequencies, Hz (default :func:`srs_frequencies`).
    q : float
        The quality factor.
    from_rest : bool
        Each oscillator starts at rest (else in equilibrium with the first sample).
    peak_from : int
        The sample the peak is taken from (those before it a lead-in).
    """
    import scipy.signal

    from ..._validation import check_positive

    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 2 or not np.all(np.isfinite(x)):
        raise InputError(f"x: got shape {x.shape}; allowed: a finite 1-D record of at least 2 samples")
    if not 0 <= peak_from < x.size:
        raise InputError(f"peak_from: got {peak_from!r}; allowed: a sample index 0 .. {x.size - 1}")
    check_positive("q", q)
    check_positive("fs", fs, "Hz")
    f = srs_frequencies(fs) if freq_hz is None else np.atleast_1d(np.asarray(freq_hz, dtype=float))
    if np.any(~(f > 0)) or np.any(f >= fs / 2):
        raise InputError(f"freq_hz: got {f.min():g}..{f.max():g} Hz; allowed: 0 < f < the Nyquist "
                         f"frequency {fs / 2:g} Hz")
    out = np.empty(f.size)
    for i, fn in enumerate(f):
        num, den = srs_filter(fn, fs, q)
        zi = None if from_rest else scipy.signal.lfilter_zi(num, den) * x[0]
        y = scipy.signal.lfilter(num, den, x) if zi is None else scipy.signal.lfilter(num, den, x, zi=zi)[0]
        out[i] = np.max(np.abs(y[peak_from:]))
    return f, out


def srs_filter(fn_hz: float, fs: float, q: float = 10.0) -> tuple[list, list]:
    """``(b, a)`` of Smallwood's ramp-invariant oscillator for :func:`srs` (absolute
    acceleration of a base-driven oscillator of natural frequency ``fn_hz`` and quality
    factor ``q``, sampled at ``fs``)."""
    zeta, t = 0.5 / q, 1.0 / fs
    w = 2 * np.pi * fn_hz
    a_, b_ = zeta * w * t, w * np.sqrt(1 - zeta**2) * t
    e = np.exp(-a_)
    c, sb = e * np.cos(b_), e * np.sin(b_) / b_
    return [1 - sb, 2 * (sb - c), e * e - sb], [1.0, -2 * c, e * e]


def maximax_psd(x: np.ndarray, fs: float, window_s: float = 1.0, overlap: float = 0.5,
                nperseg: int = 256) -> tuple[np.ndarray, np.ndarray]:
    """The maximax PSD: the largest PSD at each frequency over sliding windows of
    ``window_s`` (``overlap`` of them shared), each window's PSD by :func:`psd` (Welch,
    ``nperseg`` samples at most).  (f Hz, unit^2/Hz)."""
    x = np.asarray(x, dtype=float)
    n = max(2, int(round(window_s * fs)))
    if not 0.0 <= overlap < 1.0:
        raise InputError(f"overlap: got {overlap!r}; allowed: 0 <= overlap < 1")
    step = max(1, int(round(n * (1 - overlap))))
    starts = range(0, max(x.size - n, 0) + 1, step)
    f, p = psd(np.stack([x[s:s + n] for s in starts]), fs, min(nperseg, n))
    return f, p.max(axis=0)


def third_octave_bands(f_lo: float = 12.0, f_hi: float = 180.0) -> np.ndarray:
    """Centres (Hz) of the 1/3-octave bands ``1000 * 2^(n/3)`` (base 2: 12.40, 15.63, 19.69 .. Hz)
    whose centres lie in [f_lo, f_hi]."""
    n = np.arange(-40, 40)
    centres = 1000.0 * 2.0 ** (n / 3.0)
    return centres[(centres >= f_lo * 0.999) & (centres <= f_hi * 1.001)]


def resolved_bands(fs: float, f_lo: float = 12.0) -> np.ndarray:
    """The 1/3-octave band centres (:func:`third_octave_bands`) from ``f_lo`` whose bands lie
    wholly below the Nyquist frequency of records at ``fs`` (Hz): 12.5-160 Hz at 400 Hz,
    to 315 Hz at 800 Hz."""
    centres = third_octave_bands(f_lo, fs / 2)
    return centres[centres * 2 ** (1 / 6) < fs / 2]


def band_average(f: np.ndarray, p: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """Mean of ``p`` over each 1/3-octave band around ``centres``."""
    out = []
    for fc in centres:
        sel = (f >= fc * 2 ** (-1 / 6)) & (f < fc * 2 ** (1 / 6))
        out.append(np.mean(p[..., sel], axis=-1) if np.any(sel) else np.nan)
    return np.array(out)


#: the components whose spectra a study keeps per flight (:func:`band_spectra`)
SPECTRA_COMPONENTS = ("payload", "sub")
#: The lateral run's component the MPE takes (with the lateral axis flown): its record.
LATERAL_SPECTRA = {"payload_lateral": "ay_payload_m_s2"}


def interface_masses(vehicle) -> dict | None:
    """The payload's masses by the record of their acceleration, for the isolator's interface
    force ``F = sum m a`` (Newton on the payload side; the accelerations relative to the
    vehicle's centre of mass, so the force of the vibration): the payload component and its
    sub-component on the thesis's layout; None on an N-DoF ``[chain]`` (its payload's
    accelerations are not all recorded as physical ones)."""
    if vehicle.chain is not None:
        return None
    pay = vehicle.payload
    return {"a_payload_m_s2": pay.component_kg, "a_sub_m_s2": pay.sub_mass_kg}


def band_spectra(rec, g0_m_s2: float, bands_hz: np.ndarray | None = None, *,
                 window_s: float = 1.0, interface_kg: dict | None = None, components: dict | None = None) -> dict:
    """Per flight, for the MPE (:mod:`lvctrl.studies._mpe`): the 1/3-octave band levels
    (g^2/Hz, :func:`band_average` of the Welch :func:`psd`) of each of
    :data:`SPECTRA_COMPONENTS`' relative acceleration over the record, and of its
    :func:`maximax_psd` over sliding ``window_s`` windows (50 % overlap); keys
    ``<component>_band_g2_hz`` and ``<component>_maximax_g2_hz``, lists over ``bands_hz``
    (default ``resolved_bands`` of the records' rate: 12.5-160 Hz at 400 Hz, to 315 Hz at
    800 Hz); at the record's points per hold.  ``components``: ``{name: record}`` instead
    (a lateral run's :data:`LATERAL_SPECTRA`)."""
    ts = float(rec.t_s[1] - rec.t_s[0]) if rec.t_s.size > 1 else 1 / 400.0
    k = rec.points_per_hold
    fs = k / ts
    bands = resolved_bands(fs) if bands_hz is None else np.asarray(bands_hz, dtype=float)
    out = {"bands_hz": bands.tolist()}
    for c, name in (components or {c: f"a_{c}_m_s2" for c in SPECTRA_COMPONENTS}).items():
        x = rec.fine(name)[1] / g0_m_s2
        f, p = psd(x, fs, 1024 * k)  # the same resolution (0.39 Hz) at any points per hold
        out[f"{c}_band_g2_hz"] = band_average(f, p, bands).tolist()
        f, p = maximax_psd(x, fs, window_s, nperseg=256 * k)
        out[f"{c}_maximax_g2_hz"] = band_average(f, p, bands).tolist()
    if interface_kg:  # the isolator's interface force, N^2/Hz (interface_masses)
        force = sum(m * rec.fine(name)[1] for name, m in interface_kg.items())
        f, p = psd(force, fs, 1024 * k)
        out["interface_band_n2_hz"] = band_average(f, p, bands).tolist()
    return out


# -- the run metrics ---------------------------------------------------------------------
@dataclass(frozen=True)
class RunMetric:
    """One number a flight gives: how it is computed and how it is shown.

    Attributes
    ----------
    name : str
        The key (JSON, CSV, ``VerificationResult`` field), unit in the name.
    axis : {"axial", "lateral"}
        Which run it is computed from.
    of : callable
        ``of(rec, g0)`` -> float from that axis's :class:`~lvctrl.sim._engine.records.SimulationRecord`.
    header : str or None
        Column header in ``lvctrl compare``'s table (None: not in the table).
    scale, fmt : float, str
        The table shows ``scale * value`` with ``fmt``.
    paired : bool
        Also report the change (%) vs the baseline and vs the passive twin on the same noise.
    """

    name: str
    axis: str
    of: Callable
    header: str | None = None
    scale: float = 1.0
    fmt: str = ".4f"
    paired: bool = False
    #: the record names it is computed from (a study records only these)
    uses: tuple = ()
    #: those of them whose continuous-time mean square over each hold it reads (the engine
    #: integrates these exactly: ``simulate_many(mean_squares=...)``)
    integrated: tuple = ()
    #: an axial metric the passive, hybrid and sub-component sweeps tabulate
    sweep: bool = True
    #: ``floor(ms_sum, holds, g0)``: a lower bound of the metric over the whole run from the
    #: sum so far of its ``integrated`` record's hold mean squares (each >= 0) and the run's
    #: holds, for a metric that can only grow as the run goes on (an RMS:
    #: :func:`rms_floor`); what a search abandons a candidate on (None: no such bound)
    floor: Callable | None = None


def _peak(x: np.ndarray, empty: float = float("nan")) -> float:
    """The largest magnitude in ``x``; ``empty`` for no samples."""
    return float(np.max(np.abs(x))) if x.size else empty


def _rms_or_nan(x: np.ndarray) -> float:
    return rmsg(x) if x.size else float("nan")


def rms_floor(ms_sum, holds: int):
    """The least RMS over ``holds`` holds of a run whose first holds' mean squares sum to
    ``ms_sum`` (the holds still to come add squares >= 0): ``sqrt(ms_sum / holds)``.

    >>> float(rms_floor(4.0, 4)), float(rms_floor(4.0, 16))   # all of it; a quarter flown
    (1.0, 0.5)
    """
    return np.sqrt(np.asarray(ms_sum, dtype=float) / holds)


def _rms(rec, name: str, other: str | None = None) -> float:
    """The RMS of record ``name`` (times ``other``) over a run: continuous-time where the run
    integrated it or has several points per hold
    (:meth:`~lvctrl.sim._engine.records.SimulationRecord.mean_square`), else ``rmsg`` of the
    mid-hold samples; NaN for no samples."""
    if not rec.continuous(name, other):
        return _rms_or_nan(rec[name] if other is None else rec[name] * rec[other])
    return float(np.sqrt(rec.mean_square(name, other)))


def _mean(rec, name: str) -> float:
    """The mean over a run of record ``name``: with several points per hold each hold by
    Romberg's rule on its K + 1 points, else the mean of the mid-hold samples (the midpoint
    rule: on ``ppf_thesis_32hz``'s force, 1877.0684 N against 1877.0677 N at 16 points per
    hold, 4e-7 apart); NaN for no samples."""
    if rec.points_per_hold == 1:
        x = rec[name]
        return float(np.mean(x)) if x.size else float("nan")
    from .._engine.hold import romberg_weights

    v = rec.nodes[:, :, rec.names.index(name)]
    return float(np.mean(v @ romberg_weights(rec.points_per_hold))) if v.size else float("nan")


def _about_mean(total_rms: float, mean: float) -> float:
    """The RMS about the mean of a signal of RMS ``total_rms`` and mean ``mean``:
    ``sqrt(total^2 - mean^2)`` (0 where rounding puts it below), so that
    ``vibration^2 + static^2 = total^2``."""
    return float(np.sqrt(max(total_rms * total_rms - mean * mean, 0.0))) if np.isfinite(total_rms) else total_rms


def _vibration_power_rms(rec) -> float:
    """The RMS of the vibration force's power ``(F - mean F) v`` (F the actuator force, v the
    stroke rate), at the records' points (as :func:`_rms` of a product)."""
    f, v = rec["actuator_n"], rec["stroke_rate_m_s"]
    mean = _mean(rec, "actuator_n")
    if not f.size:
        return float("nan")
    if rec.points_per_hold == 1:
        return float(np.sqrt(np.mean(((f - mean) * v) ** 2)))
    from .._engine.hold import romberg_weights

    nf = rec.nodes[:, :, rec.names.index("actuator_n")]
    nv = rec.nodes[:, :, rec.names.index("stroke_rate_m_s")]
    return float(np.sqrt(np.mean((((nf - mean) * nv) ** 2) @ romberg_weights(rec.points_per_hold))))


def _peak_of(rec, name: str) -> float:
    """The largest magnitude of record ``name`` over a run, at all its points per hold."""
    return _peak(rec[name] if rec.points_per_hold == 1 else rec.nodes[:, :, rec.names.index(name)])


def _fairing_on(rec) -> np.ndarray:
    """The payload-top displacement while the fairing is on (``rec.fairing_s``)."""
    return rec["payload_top_m"][rec.t_s < rec.fairing_s] if rec.fairing_s is not None \
        else rec["payload_top_m"]


#: The run metrics, in table and CSV order (a list: :func:`register_metric` adds one, and it
#: appears in ``verify``'s result, JSON and report (axial), ``compare``'s rows, CSV and table
#: (with a ``header``) and the sweeps (axial, ``sweep``); every reader iterates this list).
RUN_METRICS = [
    RunMetric("payload_rms_g", "axial", lambda r, g0: _rms(r, "a_payload_m_s2") / g0,
              "payload g", paired=True, uses=("a_payload_m_s2",), integrated=("a_payload_m_s2",),
              floor=lambda ms, holds, g0: rms_floor(ms, holds) / g0),
    RunMetric("sub_rms_g", "axial", lambda r, g0: _rms(r, "a_sub_m_s2") / g0,
              "sub g", paired=True, uses=("a_sub_m_s2",), integrated=("a_sub_m_s2",),
              floor=lambda ms, holds, g0: rms_floor(ms, holds) / g0),
    RunMetric("peak_stroke_m", "axial", lambda r, g0: _peak_of(r, "stroke_m"), "stroke mm", 1e3, ".2f",
              uses=("stroke_m",)),
    # the actuator force as it is booked: its mean (the static push against the quasi-static
    # deflection), the vibration RMS about that mean and the total RMS (static included):
    # vibration^2 + static^2 = total^2
    RunMetric("actuator_static_n", "axial", lambda r, g0: _mean(r, "actuator_n"), "static N",
              fmt=".0f", uses=("actuator_n",)),
    RunMetric("actuator_vibration_rms_n", "axial",
              lambda r, g0: _about_mean(_rms(r, "actuator_n"), _mean(r, "actuator_n")), "vib N",
              fmt=".0f", uses=("actuator_n",), integrated=("actuator_n",)),
    RunMetric("actuator_rms_n", "axial", lambda r, g0: _rms(r, "actuator_n"), "total N",
              fmt=".0f", uses=("actuator_n",), integrated=("actuator_n",),
              floor=lambda ms, holds, g0: rms_floor(ms, holds)),
    RunMetric("actuator_power_rms_w", "axial",
              lambda r, g0: _rms(r, "actuator_n", "stroke_rate_m_s"), "power W",
              fmt=".1f", uses=("actuator_n", "stroke_rate_m_s"), sweep=False),
    RunMetric("actuator_vibration_power_rms_w", "axial", lambda r, g0: _vibration_power_rms(r),
              uses=("actuator_n", "stroke_rate_m_s"), sweep=False),
    RunMetric("actuator_peak_n", "axial", lambda r, g0: _peak_of(r, "actuator_n"), uses=("actuator_n",),
              sweep=False),
    RunMetric("saturated_fraction", "axial",
              lambda r, g0: float(np.mean(r.saturated)) if r.saturated.size else 0.0, sweep=False),
    RunMetric("peak_payload_top_m", "lateral",
              lambda r, g0: _peak(_fairing_on(r), empty=0.0),
              "top mm", 1e3, ".2f", uses=("payload_top_m",)),
    RunMetric("payload_lateral_rms_g", "lateral",
              lambda r, g0: _rms(r, "ay_payload_m_s2") / g0, uses=("ay_payload_m_s2",),
              integrated=("ay_payload_m_s2",)),
    RunMetric("lateral_actuator_rms_n", "lateral", lambda r, g0: _rms(r, "actuator_n"),
              "lat force N", fmt=".0f", uses=("actuator_n",), integrated=("actuator_n",)),
]


def register_metric(metric: RunMetric) -> RunMetric:
    """Add ``metric`` to :data:`RUN_METRICS` (and so to every table, file and report that
    lists the run metrics); returned for ``RUN_METRICS.remove``.

    Parameters
    ----------
    metric : RunMetric
        Its name, axis, unit, the records it uses and how it is computed from a run.

    Returns
    -------
    RunMetric
        ``metric``.

    Raises
    ------
    ValueError
        A name already taken, or an axis other than ``"axial"`` or ``"lateral"``.
    """
    if not isinstance(metric, RunMetric):
        raise InputError(f"metric: got {type(metric).__name__}; allowed: a RunMetric")
    if metric.axis not in ("axial", "lateral"):
        raise InputError(f"metric.axis: got {metric.axis!r}; allowed: 'axial', 'lateral'")
    if any(m.name == metric.name for m in RUN_METRICS):
        raise InputError(f"metric.name: got {metric.name!r}, which RUN_METRICS has; allowed: a new name")
    RUN_METRICS.append(metric)
    return metric


def metric_records(axis: str = "axial") -> tuple:
    """The record names :data:`RUN_METRICS` of ``axis`` are computed from."""
    return tuple(sorted({u for m in RUN_METRICS if m.axis == axis for u in m.uses}))


def integrated_records(axis: str = "axial", records: tuple | None = None) -> tuple:
    """The record names of ``axis`` whose hold mean squares :data:`RUN_METRICS` read (of
    ``records`` only, if given: the force the engine always keeps is integrated only if
    asked for)."""
    keep = None if records is None else set(records)
    return tuple(sorted({u for m in RUN_METRICS if m.axis == axis for u in m.integrated
                         if keep is None or u in keep}))


def run_metrics(rec, g0_m_s2: float, axis: str = "axial") -> dict:
    """Every :data:`RUN_METRICS` entry of ``axis`` computed from one run's record."""
    return {m.name: m.of(rec, g0_m_s2) for m in RUN_METRICS if m.axis == axis}


def change_key(metric: RunMetric | str, against: str) -> str:
    """The name of a paired metric's change (%) ``against`` "baseline" or "passive".

    >>> change_key("payload_rms_g", "baseline")
    'payload_change_vs_baseline_pct'
    """
    name = metric if isinstance(metric, str) else metric.name
    return f"{name.rsplit('_rms', 1)[0]}_change_vs_{against}_pct"


def percent_change(values, reference) -> np.ndarray:
    """A paired metric's change (%) against the reference runs on the same noise:
    ``100 (v / r - 1)``, seed by seed."""
    return 100.0 * (np.asarray(values, dtype=float) / np.asarray(reference, dtype=float) - 1.0)
