"""Signal metrics of the thesis: rmsg, Welch PSD, spectrogram, transmission ratio.

Every function takes a signal sampled at ``fs`` Hz (the verifier's 400 Hz) and
follows scipy.signal's names and units: a PSD of a signal in g is in g^2/Hz.
"""

from __future__ import annotations

import numpy as np
import scipy.signal

__all__ = ["rmsg", "psd", "spectrogram", "transmission_ratio", "sliding_rms", "third_octave_bands",
           "band_average"]


def rmsg(x: np.ndarray) -> float:
    """``rmsg.m``: ``norm(x) / sqrt(N)``, the RMS over the whole record."""
    x = np.asarray(x, dtype=float)
    return float(np.linalg.norm(x) / np.sqrt(x.size))


def psd(x: np.ndarray, fs: float, nperseg: int = 1024) -> tuple[np.ndarray, np.ndarray]:
    """One-sided Welch PSD (Hann, 50 % overlap): (f Hz, Pxx in unit^2/Hz)."""
    x = np.asarray(x, dtype=float)
    return scipy.signal.welch(x, fs=fs, nperseg=min(nperseg, x.size), axis=-1)


def spectrogram(x: np.ndarray, fs: float, nperseg: int = 256,
                noverlap: int | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(f Hz, t s from the record start, Sxx unit^2/Hz), thesis Figs 13-18 and 22-25."""
    x = np.asarray(x, dtype=float)
    n = min(nperseg, x.size)
    return scipy.signal.spectrogram(x, fs=fs, nperseg=n,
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
