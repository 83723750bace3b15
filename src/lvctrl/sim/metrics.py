"""Signal metrics of the thesis (rmsg, Welch PSD, spectrogram, transmission ratio) and the
one list of run metrics (:data:`RUN_METRICS`) every report is made from.

Every function takes a signal sampled at ``fs`` Hz (the verifier's 400 Hz) and
follows scipy.signal's names and units: a PSD of a signal in g is in g^2/Hz.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

__all__ = ["rmsg", "psd", "spectrogram", "transmission_ratio", "sliding_rms", "third_octave_bands",
           "band_average", "RunMetric", "RUN_METRICS", "run_metrics", "metric_records", "change_key",
           "percent_change"]


def rmsg(x: np.ndarray) -> float:
    """``rmsg.m``: ``norm(x) / sqrt(N)``, the RMS over the whole record."""
    x = np.asarray(x, dtype=float)
    return float(np.linalg.norm(x) / np.sqrt(x.size))


def psd(x: np.ndarray, fs: float, nperseg: int = 1024) -> tuple[np.ndarray, np.ndarray]:
    """One-sided Welch PSD (Hann, 50 % overlap): (f Hz, Pxx in unit^2/Hz)."""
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


def third_octave_bands(f_lo: float = 12.0, f_hi: float = 180.0) -> np.ndarray:
    """Centres (Hz) of the base-10 1/3-octave bands whose centres lie in [f_lo, f_hi]."""
    n = np.arange(-40, 40)
    centres = 1000.0 * 2.0 ** (n / 3.0)
    return centres[(centres >= f_lo * 0.999) & (centres <= f_hi * 1.001)]


def band_average(f: np.ndarray, p: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """Mean of ``p`` over each 1/3-octave band around ``centres``."""
    out = []
    for fc in centres:
        sel = (f >= fc * 2 ** (-1 / 6)) & (f < fc * 2 ** (1 / 6))
        out.append(np.mean(p[..., sel], axis=-1) if np.any(sel) else np.nan)
    return np.array(out)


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
        ``of(rec, g0)`` -> float from that axis's :class:`~lvctrl.sim.engine.SimulationRecord`.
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


def _peak(x: np.ndarray, empty: float = float("nan")) -> float:
    """The largest magnitude in ``x``; ``empty`` for no samples."""
    return float(np.max(np.abs(x))) if x.size else empty


def _rms_or_nan(x: np.ndarray) -> float:
    return rmsg(x) if x.size else float("nan")


def _fairing_on(rec) -> np.ndarray:
    """The payload-top displacement while the fairing is on (``rec.fairing_s``)."""
    return rec["payload_top_m"][rec.t_s < rec.fairing_s] if rec.fairing_s is not None \
        else rec["payload_top_m"]


#: The run metrics, in table and CSV order; add a metric here and it appears in
#: ``verify``'s JSON (axial), ``compare``'s rows, CSV and table, and the sweeps.
RUN_METRICS = (
    RunMetric("payload_rms_g", "axial", lambda r, g0: _rms_or_nan(r["a_payload_m_s2"]) / g0,
              "payload g", paired=True, uses=("a_payload_m_s2",)),
    RunMetric("sub_rms_g", "axial", lambda r, g0: _rms_or_nan(r["a_sub_m_s2"]) / g0,
              "sub g", paired=True, uses=("a_sub_m_s2",)),
    RunMetric("peak_stroke_m", "axial", lambda r, g0: _peak(r["stroke_m"]), "stroke mm", 1e3, ".2f",
              uses=("stroke_m",)),
    RunMetric("actuator_rms_n", "axial", lambda r, g0: _rms_or_nan(r["actuator_n"]), "force N",
              fmt=".0f", uses=("actuator_n",)),
    RunMetric("actuator_power_rms_w", "axial",
              lambda r, g0: _rms_or_nan(r["actuator_n"] * r["stroke_rate_m_s"]), "power W",
              fmt=".1f", uses=("actuator_n", "stroke_rate_m_s")),
    RunMetric("actuator_peak_n", "axial", lambda r, g0: _peak(r["actuator_n"]), uses=("actuator_n",)),
    RunMetric("saturated_fraction", "axial",
              lambda r, g0: float(np.mean(r.saturated)) if r.saturated.size else 0.0),
    RunMetric("peak_payload_top_m", "lateral",
              lambda r, g0: _peak(_fairing_on(r), empty=0.0),
              "top mm", 1e3, ".2f", uses=("payload_top_m",)),
    RunMetric("payload_lateral_rms_g", "lateral",
              lambda r, g0: _rms_or_nan(r["ay_payload_m_s2"]) / g0, uses=("ay_payload_m_s2",)),
    RunMetric("lateral_actuator_rms_n", "lateral", lambda r, g0: _rms_or_nan(r["actuator_n"]),
              "lat force N", fmt=".0f", uses=("actuator_n",)),
)


def metric_records(axis: str = "axial") -> tuple:
    """The record names :data:`RUN_METRICS` of ``axis`` are computed from."""
    return tuple(sorted({u for m in RUN_METRICS if m.axis == axis for u in m.uses}))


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
