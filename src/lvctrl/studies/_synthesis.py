r"""Time histories synthesised to a launcher's published environments: Gaussian random vibration
to an MPE's PSD, a swept sine at the guide's rate, a shock to an SRS (damped sines).

- :func:`random_history`: white Gaussian noise from a seeded ``numpy.random.Generator``, shaped in
  the frequency domain by :math:`\sqrt{S(f) f_s / 2}` (the one-sided PSD of unit white noise at
  ``fs`` is ``2 / fs``): a stationary Gaussian record whose PSD is ``S`` on average, periodic over
  its length (a circular convolution: no start-up transient).
- :func:`sweep_history`: the logarithmic sweep :math:`f(t) = f_0 2^{R t / 60}` (``R`` octaves per
  minute), phase :math:`2\pi f_0 \frac{60}{R \ln 2} (2^{R t/60} - 1)`, amplitude the MPE at
  :math:`f(t)`.
- :func:`shock_history`: a sum of damped sines, one per natural frequency of the SRS table at
  1/6-octave spacing, :math:`\sum_i A_i e^{-\zeta\omega_i (t - \tau_i)} \sin \omega_i (t - \tau_i)`,
  each delayed a little (``tau_i``) and of alternating sign; the amplitudes iterated
  (:math:`A_i \leftarrow A_i (\mathrm{SRS}_i^{target} / \mathrm{SRS}_i)`) until the record's own
  SRS (Smallwood's recursion, :func:`lvctrl.sim._metrics.metrics.srs`, from rest) is within the tolerance
  of the table at every frequency.

>>> f = sixth_octave(100.0, 10000.0)
>>> f.size, round(float(f[0]), 1), round(float(f[-1]), 1)
(41, 100.0, 10000.0)
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError

__all__ = ["random_history", "sweep_history", "shock_history", "sixth_octave", "SHOCK_ZETA"]

#: the damping ratio of each damped sine of a synthesised shock
SHOCK_ZETA = 0.05


def sixth_octave(f_lo: float, f_hi: float) -> np.ndarray:
    """Frequencies at 1/6-octave steps from ``f_lo`` up to ``f_hi`` (Hz), ``f_hi`` itself last."""
    n = int(math.floor(6 * math.log2(f_hi / f_lo) + 1e-9))
    f = f_lo * 2.0 ** (np.arange(n + 1) / 6.0)
    return f if f[-1] >= f_hi * (1 - 1e-9) else np.append(f, f_hi)


def random_history(psd_at, fs: float, n: int, rng: np.random.Generator, *, records: int = 1) -> np.ndarray:
    """``records`` Gaussian records (records, n) at ``fs`` whose one-sided PSD is ``psd_at(f)``
    (a function of Hz, in unit^2/Hz) on average (module notes).

    Parameters
    ----------
    psd_at : callable
        The PSD at an array of frequencies (0 outside its band).
    fs : float
        The sample rate, Hz.
    n : int
        Samples per record.
    rng : numpy.random.Generator
        The randomness (seeded: the same seed gives the same records).
    records : int
        How many records.

    Returns
    -------
    numpy.ndarray
        (records, n).
    """
    if not isinstance(rng, np.random.Generator):
        raise InputError(f"rng: got {type(rng).__name__}; allowed: a numpy.random.Generator (seeded)")
    w = rng.standard_normal((records, n))
    spec = np.fft.rfft(w, axis=-1)
    f = np.fft.rfftfreq(n, 1.0 / fs)
    shape = np.sqrt(np.maximum(psd_at(f), 0.0) * fs / 2.0)
    return np.fft.irfft(spec * shape, n=n, axis=-1)


def sweep_history(amp_at, f_lo: float, f_hi: float, oct_per_min: float, fs: float) -> tuple:
    """``(t_s, f_hz, a)``: a logarithmic sine sweep from ``f_lo`` to ``f_hi`` at ``oct_per_min``
    octaves per minute sampled at ``fs``, amplitude ``amp_at(f)`` at its instantaneous frequency."""
    r = oct_per_min / 60.0  # octaves per second
    dur = math.log2(f_hi / f_lo) / r
    t = np.arange(int(dur * fs)) / fs
    f = f_lo * 2.0 ** (r * t)
    phase = 2 * np.pi * f_lo / (r * math.log(2)) * (2.0 ** (r * t) - 1.0)
    return t, f, amp_at(f) * np.sin(phase)


def _damped_sines(freq_hz, amp, fs: float, n: int, delays_s) -> np.ndarray:
    t = np.arange(n) / fs
    out = np.zeros(n)
    for f, a, tau in zip(freq_hz, amp, delays_s):
        w = 2 * np.pi * f
        s = t - tau
        on = s >= 0
        out[on] += a * np.exp(-SHOCK_ZETA * w * s[on]) * np.sin(w * s[on])
    return out


def shock_history(freq_hz, target_g, q: float, fs: float, *, duration_s: float | None = None,
                  iterations: int = 60, tolerance_db: float = 0.5) -> tuple:
    """``(t_s, a_g, srs_g)``: a damped-sine acceleration history (g) at ``fs`` whose SRS (quality
    factor ``q``, from rest) matches ``target_g`` at ``freq_hz`` (module notes), and that SRS.

    Parameters
    ----------
    freq_hz, target_g : array_like
        The SRS's natural frequencies (Hz) and levels (g) to reach.
    q : float
        The SRS's quality factor.
    fs : float
        The sample rate, Hz (at least 10 times the highest frequency, for the sampled peaks).
    duration_s : float, optional
        The record's length (default: eight decay times of the lowest damped sine, and the
        oscillators' ring-down).
    iterations : int
        The most amplitude updates.
    tolerance_db : float
        Stop once every frequency is within this of the target.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, numpy.ndarray)
    """
    from ..sim._metrics.metrics import srs

    f = np.asarray(freq_hz, dtype=float)
    target = np.asarray(target_g, dtype=float)
    if fs < 8 * f.max():
        raise InputError(f"fs: got {fs:g} Hz; allowed: at least 8 times the highest SRS frequency ({8 * f.max():g} Hz)")
    w_lo = 2 * np.pi * f.min()
    dur = duration_s if duration_s is not None else 8.0 / (SHOCK_ZETA * w_lo) + 4.0 * q / w_lo
    n = int(dur * fs)
    delays = 0.5 / f  # half a period of each: the highest first, the lowest last
    amp = target / q * np.where(np.arange(f.size) % 2, -1.0, 1.0)
    got = None
    for _ in range(iterations):
        x = _damped_sines(f, amp, fs, n, delays)
        _, got = srs(x, fs, f, q, from_rest=True)
        ratio = target / got
        if np.max(np.abs(20 * np.log10(ratio))) <= tolerance_db:
            break
        amp = amp * ratio
    return np.arange(n) / fs, x, got
