r"""Stability margins of a loop broken at the actuator, over the frequencies the model holds.

Every controller lvctrl flies drives one actuator (the isolator force, or laterally the
differential force), so the loop broken at the actuator is single-input single-output
whatever the controller reads: :math:`L = -K G_{yu}` (``K`` from the sensors ``y`` to the
force, ``G_{yu}`` from the force to those sensors; :func:`lvctrl.design.controllers.loop_transfer`),
with the closed loop's characteristic equation :math:`1 + L = 0`.  Its classical margins are
the gain and phase margins at the plant input; a multi-sensor controller (an LQG on several
outputs, a full-state LQR, a state-space design) gets them too, and its disk margins
(python-control's ``control.disk_margins``, the balanced ``skew = 0`` disk) say how much
simultaneous gain and phase change the loop takes.  A digital controller's loop is the plant
sampled by a zero-order hold at its period (:math:`L(z)`, to the Nyquist frequency).

**Where the margins are looked for.**  The crossovers are found on a dense logarithmic grid
of :data:`GRID_POINTS` frequencies and refined by Brent's method on the frequency response
itself, inside the *band* the model holds: from ``BAND_LOW_HZ`` up to
:func:`model_band_top_hz` (the larger of ``BAND_TOP_HZ`` and twice the plant's highest
mode) or a digital loop's Nyquist frequency.  python-control's ``stability_margins``
solves polynomial equations in :math:`\omega`, which for a loop of 20 or more states finds
"crossovers" at 100 MHz from rounding alone (a 424 dB gain margin); a crossover outside the
band is not a margin of the modelled system and is not counted, and the margins say so
when the loop's gain is still above one at the band's top.
"""

from __future__ import annotations

import numpy as np

__all__ = ["loop_margins", "margins_text", "model_band_top_hz", "BAND_LOW_HZ", "BAND_TOP_HZ", "GRID_POINTS",
           "loop_poles", "loop_matrices", "response", "ROUNDING_RATE", "growth_rates", "growth_rate"]

#: Below this a crossover is the DC end of a leaky integrator or a washout, not a loop (Hz).
BAND_LOW_HZ = 0.01
#: The model's frequency range at least reaches this (Hz): above the thesis's modes (209 Hz on the
#: hard mount) and its 400 Hz noise sampling; no launch-vehicle actuator has bandwidth beyond.
BAND_TOP_HZ = 1000.0
#: Points of the frequency grid the crossovers are bracketed on (then refined).
GRID_POINTS = 4000


#: A pole whose real part is within this much of zero, relative to the largest pole's modulus
#: (at least 1 rad/s), is on the stability boundary within rounding: an integrator the plant
#: cancels (a pole at the origin) computes at Re = +-1e-14 1/s, "unstable" on one machine and
#: stable on another; its growth rate is 0.
ROUNDING_RATE = 1e-9


def growth_rates(poles) -> np.ndarray:
    """The largest real part (1/s) of each row of ``poles`` (..., n) (continuous-time poles, or
    a digital loop's as ``ln z / T``), 0 where within rounding of zero (:data:`ROUNDING_RATE`);
    a loop is stable where its rate is negative, on the boundary where 0.

    >>> growth_rates(np.array([[-1.0, 1e-14 + 2j], [-1.0, -2.0]])).tolist()
    [0.0, -1.0]
    """
    p = np.asarray(poles, dtype=complex)
    if p.shape[-1] == 0:
        return np.full(p.shape[:-1], -np.inf)
    rate = np.max(p.real, axis=-1)
    tol = ROUNDING_RATE * np.maximum(np.max(np.abs(p), axis=-1), 1.0)
    return np.where(np.abs(rate) <= tol, 0.0, rate)


def growth_rate(poles) -> float:
    """:func:`growth_rates` of one set of poles (the non-finite ones left out)."""
    p = np.asarray(poles, dtype=complex).ravel()
    return float(growth_rates(p[np.isfinite(p)]))


def model_band_top_hz(plant) -> float:
    """The top of the frequencies a plant's model holds: ``BAND_TOP_HZ``, or twice its
    highest mode if that is higher (an N-DoF vehicle's stiff interstage)."""
    poles = np.linalg.eigvals(np.asarray(plant.A, dtype=float)) if np.size(plant.A) else np.zeros(1)
    return float(max(BAND_TOP_HZ, 2.0 * np.max(np.abs(poles)) / (2 * np.pi)))


def loop_matrices(loop) -> tuple:
    """``(A, B, C, D, dt)`` of a SISO loop (python-control system), floats; ``dt`` 0 if continuous."""
    import control

    sys = loop if hasattr(loop, "A") else control.ss(loop)
    dt = float(sys.dt or 0.0) if sys.dt is not True else 0.0
    return (np.asarray(sys.A, dtype=float), np.asarray(sys.B, dtype=float), np.asarray(sys.C, dtype=float),
            np.asarray(sys.D, dtype=float), dt)


def response(a, b, c, d, s: np.ndarray) -> np.ndarray:
    """``C (s I - A)^-1 B + D`` of a state space (p outputs, m inputs) at the complex points
    ``s``: (p, m, len(s)).  By the eigendecomposition of A when its eigenvectors are well
    conditioned (one vectorised sum over the modes), else one solve per point."""
    a, b, c, d = (np.asarray(x, dtype=float) for x in (a, b, c, d))
    s = np.asarray(s, dtype=complex)
    n = a.shape[0]
    if n == 0:
        return np.repeat(d[:, :, None].astype(complex), s.size, axis=2)
    lam, v = np.linalg.eig(a)
    cond = np.linalg.cond(v)
    if np.isfinite(cond) and cond < 1e8:
        cv, vb = c @ v, np.linalg.solve(v, b)  # (p, n), (n, m)
        return np.einsum("pk,km,kf->pmf", cv, vb, 1.0 / (s[None, :] - lam[:, None])) + d[:, :, None]
    out = np.empty(d.shape + (s.size,), dtype=complex)
    eye = np.eye(n)
    for i, si in enumerate(s):
        out[:, :, i] = c @ np.linalg.solve(si * eye - a, b) + d
    return out


def _frequency_response(mats, f_hz: np.ndarray) -> np.ndarray:
    a, b, c, d, dt = mats
    w = 2 * np.pi * np.asarray(f_hz, dtype=float)
    s = np.exp(1j * w * dt) if dt else 1j * w
    with np.errstate(all="ignore"):
        return response(a, b, c, d, s)[0, 0]


def _refine(fun, lo: float, hi: float) -> float:
    """The root of ``fun`` (of log10 f) between two bracketing grid points, by Brent's method."""
    from scipy.optimize import brentq

    try:
        return float(10 ** brentq(fun, np.log10(lo), np.log10(hi), xtol=1e-12))
    except ValueError:  # no sign change after all (rounding): the grid point
        return float(np.sqrt(lo * hi))


def loop_margins(loop, band_hz: tuple | None = None, *, disk: bool = False) -> dict:
    """Worst gain and phase margins of a SISO loop ``L`` (``1 + L = 0``) over every crossover
    in ``band_hz`` (default ``BAND_LOW_HZ`` to ``BAND_TOP_HZ``, or a digital loop's
    Nyquist frequency), and with ``disk`` its balanced disk margins.

    The phase margin at a gain crossover (``|L| = 1``) is the angle from the -1 point,
    ``180 - |angle L|``; the gain margin at a phase crossover (``L`` real and negative) is
    ``-20 log10 |L|``; the smallest of each is returned, with where it is.  A margin with no
    crossover in the band is infinite.

    Returns
    -------
    dict
        ``gain_margin_db``, ``phase_crossover_hz``, ``phase_margin_deg``, ``gain_crossover_hz``,
        ``band_hz`` (the band searched), ``above_band`` (the loop's gain is still above 1 at the
        band's top: a crossover lies outside the model's range) and, with ``disk``,
        ``disk_margin``, ``disk_gain_margin_db``, ``disk_phase_margin_deg``.

    Examples
    --------
    >>> import control
    >>> m = loop_margins(control.tf([4.0], [1.0, 2.0, 1.0]))  # 4 / (s + 1)^2
    >>> round(m["phase_margin_deg"], 3), m["gain_margin_db"]
    (60.0, inf)
    """
    mats = loop_matrices(loop)
    dt = mats[4]
    lo, hi = band_hz if band_hz is not None else (BAND_LOW_HZ, BAND_TOP_HZ)
    if dt:
        hi = min(hi, 0.5 / dt * (1 - 1e-9))
    f = np.logspace(np.log10(lo), np.log10(hi), GRID_POINTS)
    h = _frequency_response(mats, f)
    ok = np.isfinite(h)
    if not np.all(ok):
        raise ValueError("loop: its frequency response is not finite in the band; allowed: a loop "
                         "whose matrices are finite and well scaled")
    mag = np.abs(h)

    def log_mag(x):
        return float(np.log(np.abs(_frequency_response(mats, np.array([10 ** x]))[0])))

    def imag(x):
        return float(_frequency_response(mats, np.array([10 ** x]))[0].imag)

    pm, fg = np.inf, np.nan
    up = np.log(mag) > 0
    for i in np.nonzero(up[1:] != up[:-1])[0]:
        fc = _refine(log_mag, f[i], f[i + 1])
        hc = _frequency_response(mats, np.array([fc]))[0]
        margin = 180.0 - abs(np.degrees(np.angle(hc)))
        if margin < pm:
            pm, fg = float(margin), fc
    gm, fp = np.inf, np.nan
    pos = h.imag > 0
    for i in np.nonzero(pos[1:] != pos[:-1])[0]:
        if h.real[i] >= 0 and h.real[i + 1] >= 0:
            continue  # crosses the positive real axis: not a phase crossover
        fc = _refine(imag, f[i], f[i + 1])
        hc = _frequency_response(mats, np.array([fc]))[0]
        if hc.real >= 0:
            continue
        margin = -20.0 * np.log10(abs(hc))
        if margin < gm:
            gm, fp = float(margin), fc
    out = {"gain_margin_db": gm, "phase_crossover_hz": fp, "phase_margin_deg": pm, "gain_crossover_hz": fg,
           "band_hz": (float(lo), float(hi)), "above_band": bool(mag[-1] > 1.0)}
    if disk:
        import control

        sys = control.ss(*mats[:4], *([dt] if dt else []))
        with np.errstate(all="ignore"):
            dm, dgm, dpm = control.disk_margins(sys, 2 * np.pi * f[:: max(1, GRID_POINTS // 1000)])
        out.update(disk_margin=float(dm), disk_gain_margin_db=float(dgm), disk_phase_margin_deg=float(dpm))
    return out


def loop_poles(loop, gains=(1.0,)) -> np.ndarray:
    """Closed-loop poles of ``1 + k L = 0`` for each of ``gains`` (len(gains), n): the
    eigenvalues of ``A - k B (1 + k D)^-1 C``; for a digital loop in the z-plane."""
    a, b, c, d, _ = loop_matrices(loop)
    out = np.empty((len(gains), a.shape[0]), dtype=complex)
    for i, k in enumerate(gains):
        den = 1.0 + k * float(d[0, 0])
        if abs(den) < 1e-12:
            raise ValueError(f"loop: 1 + k D = 0 at k = {k:g}: the closed loop's direct path is singular")
        out[i] = np.linalg.eigvals(a - k * (b @ c) / den)
    return out


def margins_text(m: dict) -> str:
    """Gain and phase margins as text; a margin with no crossover is said so, not "inf at nan",
    and so is a crossover beyond the model's frequency band.

    >>> margins_text({"gain_margin_db": float("inf"), "phase_crossover_hz": float("nan"),
    ...               "phase_margin_deg": 76.23, "gain_crossover_hz": 32.03})
    'gain infinite (no phase crossover), phase 76.23 deg (at 32.03 Hz)'
    """
    gm, pm = m["gain_margin_db"], m["phase_margin_deg"]
    band = m.get("band_hz")
    within = "" if band is None else f" in {band[0]:g}-{band[1]:.4g} Hz"
    gain = (f"gain {gm:.2f} dB (at {m['phase_crossover_hz']:.2f} Hz)" if np.isfinite(gm)
            else f"gain infinite (no phase crossover{within})")
    phase = (f"phase {pm:.2f} deg (at {m['gain_crossover_hz']:.2f} Hz)" if np.isfinite(pm)
             else f"phase infinite (no gain crossover{within})")
    text = f"{gain}, {phase}"
    if m.get("above_band"):
        text += f"; the loop's gain is above 1 at {band[1]:.4g} Hz, the top of the model's range: " \
                "a crossover beyond it is not a margin of the modelled system"
    if "disk_margin" in m:
        text += (f"; disk margin {m['disk_margin']:.3f} (gain {m['disk_gain_margin_db']:.2f} dB, "
                 f"phase {m['disk_phase_margin_deg']:.2f} deg)")
    return text
