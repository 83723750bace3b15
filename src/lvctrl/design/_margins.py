r"""Stability margins of a loop broken at the actuator, over the frequencies the model holds.

Every controller lvctrl flies drives one actuator (the isolator force, or laterally the
differential force), so the loop broken at the actuator is single-input single-output
whatever the controller reads: :math:`L = -K G_{yu}` (``K`` from the sensors ``y`` to the
force, ``G_{yu}`` from the force to those sensors; :func:`lvctrl.design._frozen.loop_transfer`),
with the closed loop's characteristic equation :math:`1 + L = 0`.  Its classical margins are
the gain and phase margins at the plant input; a multi-sensor controller (an LQG on several
outputs, a full-state LQR, a state-space design) gets them too, and its disk margins
(python-control's ``control.disk_margins``, the balanced ``skew = 0`` disk) say how much
simultaneous gain and phase change the loop takes.  A digital controller's loop is the plant
sampled by a zero-order hold at its period (:math:`L(z)`, to the Nyquist frequency).

**Where the margins are looked for.**  The crossovers are found on a dense logarithmic grid
of :data:`GRID_POINTS` frequencies and refined by Brent's method on the frequency response
itself, inside the *band* the model holds: from DC up to :func:`model_band_top_hz` (the
larger of ``BAND_TOP_HZ`` and twice the plant's highest mode) or a digital loop's Nyquist
frequency.  The ends of the frequency axis count as phase crossovers where the loop is
real and negative there: DC (a positive position feedback sits on 180 deg from DC), a
digital loop's Nyquist frequency, a continuous loop's direct feedthrough at infinite
frequency.  Both gain margins are given, the upward one and, for a conditionally stable
loop, the downward one (the least and the greatest factor ``k`` on ``L`` that destabilise
the closed loop: ``tests/test_margins.py`` checks them against the poles of ``1 + k L``).
python-control's ``stability_margins`` solves polynomial equations in :math:`\omega`, which
for a loop of 20 or more states finds "crossovers" at 100 MHz from rounding alone (a 424 dB
gain margin); a crossover outside the band is not a margin of the modelled system and is
not counted, and the margins say so when the loop's gain is still above one at the band's
top.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError

__all__ = ["loop_margins", "margins_text", "model_band_top_hz", "GRID_LOW_HZ", "BAND_TOP_HZ", "GRID_POINTS",
           "loop_poles", "loop_matrices", "response", "ROUNDING_RATE", "ROUNDING_GAIN", "growth_rates", "growth_rate",
           "worst_gain_margin_db"]

#: The crossover grid's lowest frequency (Hz): below it a crossover's period is more than a day;
#: DC itself is looked at exactly (:func:`loop_margins`).
GRID_LOW_HZ = 1e-5
#: The model's frequency range at least reaches this (Hz): above the thesis's modes (209 Hz on the
#: hard mount) and its 400 Hz noise sampling; no launch-vehicle actuator has bandwidth beyond.
BAND_TOP_HZ = 1000.0
#: A loop's response below this fraction of its largest on the grid is zero within rounding: a
#: "phase crossover" there (the sign of ``Im L`` of an accelerometer loop near DC, where
#: ``L -> 0``) is not one.
ROUNDING_GAIN = 1e-9
#: Points of the frequency grid the crossovers are bracketed on (then refined): 8 decades at
#: 0.3 % spacing, finer than the half-power band of a 1 % damped mode.
GRID_POINTS = 6000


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


def _endpoints(mats, band_hz: tuple) -> list:
    """The ends of a loop's frequency axis inside ``band_hz`` where ``L`` is real by symmetry:
    DC (``s = 0``, or ``z = 1``) when the band starts there and, at its top, a digital loop's
    Nyquist frequency (``z = -1``) or a continuous loop's infinite frequency (``L = D``), as
    ``[(freq_hz, L)]``; an end where ``L`` is infinite (a pole there: an integrator at DC) is
    left out."""
    a, b, c, d, dt = mats
    lam = np.linalg.eigvals(a) if a.size else np.zeros(0)
    scale = max(1.0, float(np.max(np.abs(lam)))) if lam.size else 1.0
    ends = [(0.0, 1.0 if dt else 0.0)] if band_hz[0] <= GRID_LOW_HZ else []
    if dt and band_hz[1] >= 0.5 / dt * (1 - 1e-6):
        ends.append((0.5 / dt, -1.0))
    out = [] if dt else [(np.inf, complex(d[0, 0]))]
    for f, point in ends:
        if lam.size and np.min(np.abs(lam - point)) <= 1e-9 * scale:
            continue  # a pole there: L is infinite at this end
        with np.errstate(all="ignore"):
            h = complex(response(a, b, c, d, np.array([point], dtype=complex))[0, 0, 0])
        if np.isfinite(h):
            out.append((f, complex(h.real, 0.0)))
    return out


def loop_margins(loop, band_hz: tuple | None = None, *, disk: bool = False) -> dict:
    """Gain and phase margins of a SISO loop ``L`` (``1 + L = 0``) by their definitions, over
    every crossover in ``band_hz`` (default DC to ``BAND_TOP_HZ``, or a digital loop's Nyquist
    frequency) and at the ends of its frequency axis, and with ``disk`` its balanced disk margins.

    The gain margins are the factors ``k`` on the loop at which the closed loop of ``k L``
    first loses stability: ``L`` real and negative at a phase crossover puts ``1 + k L`` on
    zero at ``k = 1 / |L|``.  The phase crossovers are the sign changes of ``Im L`` on the grid
    and the ends of the frequency axis where ``L`` is real by symmetry: DC (a PPF's phase sits
    on 180 deg from DC, and its margin is there), a digital loop's Nyquist frequency and, for a
    continuous loop, infinite frequency (``L = D``, where ``1 + k D = 0`` sends a pole through
    infinity).  The upward margin ``gain_margin_db`` is the least such ``20 log10 k > 0``; the
    downward ``gain_reduction_margin_db`` the greatest ``20 log10 k < 0`` (a conditionally
    stable loop, unstable when its gain falls).  The phase margin at a gain crossover
    (``|L| = 1``) is the angle from the -1 point, ``180 - |angle L|``; the smallest is returned.
    A margin with no crossover is infinite (``-inf`` for the reduction).

    Parameters
    ----------
    loop : control.StateSpace or control.TransferFunction
        The SISO loop, continuous or digital, in the negative-feedback convention
        (positive feedback enters as a negative ``L``).
    band_hz : (float, float), optional
        The frequencies (Hz) searched for crossovers (default ``(0, BAND_TOP_HZ)``); a
        digital loop's top is at most its Nyquist frequency.
    disk : bool
        Also the balanced (``skew = 0``) disk margins, python-control's ``disk_margins``.

    Returns
    -------
    dict
        ``gain_margin_db`` (dB, >= 0) at ``phase_crossover_hz`` (0 at DC, ``inf`` at infinite
        frequency), ``gain_reduction_margin_db`` (dB, <= 0) at ``reduction_crossover_hz``,
        ``phase_margin_deg`` at ``gain_crossover_hz``, ``band_hz`` (the band searched),
        ``above_band`` (the loop's gain is still above 1 at the band's top: a crossover lies
        outside the model's range) and, with ``disk``, ``disk_margin``,
        ``disk_gain_margin_db``, ``disk_phase_margin_deg``.

    Examples
    --------
    >>> import control
    >>> m = loop_margins(control.tf([4.0], [1.0, 2.0, 1.0]))  # 4 / (s + 1)^2
    >>> round(m["phase_margin_deg"], 3), m["gain_margin_db"]
    (60.0, inf)
    >>> m = loop_margins(control.tf([-0.4], [1.0 / 50.0, 1.0]))  # positive feedback, L(0) = -0.4
    >>> round(m["gain_margin_db"], 2), m["phase_crossover_hz"]  # 20 log10(1 / 0.4), at DC
    (7.96, 0.0)
    """
    mats = loop_matrices(loop)
    dt = mats[4]
    lo, hi = band_hz if band_hz is not None else (0.0, BAND_TOP_HZ)
    if dt:
        hi = min(hi, 0.5 / dt * (1 - 1e-9))
    f = np.logspace(np.log10(max(lo, GRID_LOW_HZ)), np.log10(hi), GRID_POINTS)
    h = _frequency_response(mats, f)
    if not np.all(np.isfinite(h)):
        raise InputError("loop: its frequency response is not finite in the band; allowed: a loop "
                         "whose matrices are finite and well scaled")
    pm, fg = _phase_margin(mats, f, h)
    crossings = _phase_crossings(mats, f, h) + _endpoints(mats, (lo, hi))
    up, down = (np.inf, np.nan), (-np.inf, np.nan)
    floor = ROUNDING_GAIN * float(np.max(np.abs(h)))
    for fc, hc in sorted(crossings, key=lambda x: x[0]):
        if not hc.real < -floor or hc.real == -1.0:
            continue  # not on the negative real axis, or only by rounding (an accelerometer's L(0) = 0)
        margin = -20.0 * np.log10(abs(hc.real))
        if 0 < margin < up[0] - 1e-9:
            up = (float(margin), fc)
        elif margin < 0 and margin > down[0] + 1e-9:
            down = (float(margin), fc)
    out = {"gain_margin_db": up[0], "phase_crossover_hz": up[1], "gain_reduction_margin_db": down[0],
           "reduction_crossover_hz": down[1], "phase_margin_deg": pm, "gain_crossover_hz": fg,
           "band_hz": (float(lo), float(hi)), "above_band": bool(np.abs(h[-1]) > 1.0)}
    if disk:
        import control

        sys = control.ss(*mats[:4], *([dt] if dt else []))
        with np.errstate(all="ignore"):
            dm, dgm, dpm = control.disk_margins(sys, 2 * np.pi * f[:: max(1, GRID_POINTS // 1000)])
        out.update(disk_margin=float(dm), disk_gain_margin_db=float(dgm), disk_phase_margin_deg=float(dpm))
    return out


def _phase_margin(mats, f: np.ndarray, h: np.ndarray) -> tuple:
    """The least ``180 - |angle L|`` over the gain crossovers (``|L| = 1``) on the grid, each
    refined by Brent's method, and where it is (Hz); ``(inf, nan)`` without a crossover."""
    def log_mag(x):
        with np.errstate(divide="ignore"):
            return float(np.log(np.abs(_frequency_response(mats, np.array([10 ** x]))[0])))

    pm, fg = np.inf, np.nan
    up = np.abs(h) > 1.0
    for i in np.nonzero(up[1:] != up[:-1])[0]:
        fc = _refine(log_mag, f[i], f[i + 1])
        margin = 180.0 - abs(np.degrees(np.angle(_frequency_response(mats, np.array([fc]))[0])))
        if margin < pm:
            pm, fg = float(margin), fc
    return pm, fg


def _phase_crossings(mats, f: np.ndarray, h: np.ndarray) -> list:
    """``[(freq_hz, L)]`` where ``L`` crosses the negative real axis between grid points
    (``Im L`` changes sign with ``Re L < 0``), each refined by Brent's method."""
    def imag(x):
        return float(_frequency_response(mats, np.array([10 ** x]))[0].imag)

    out = []
    pos = h.imag > 0
    for i in np.nonzero(pos[1:] != pos[:-1])[0]:
        if h.real[i] >= 0 and h.real[i + 1] >= 0:
            continue  # crosses the positive real axis: not a phase crossover
        fc = _refine(imag, f[i], f[i + 1])
        out.append((fc, complex(_frequency_response(mats, np.array([fc]))[0])))
    return out


def loop_poles(loop, gains=(1.0,)) -> np.ndarray:
    """Closed-loop poles of ``1 + k L = 0`` for each of ``gains`` (len(gains), n): the
    eigenvalues of ``A - k B (1 + k D)^-1 C``; for a digital loop in the z-plane."""
    a, b, c, d, _ = loop_matrices(loop)
    out = np.empty((len(gains), a.shape[0]), dtype=complex)
    for i, k in enumerate(gains):
        den = 1.0 + k * float(d[0, 0])
        if abs(den) < 1e-12:
            raise InputError(f"loop: 1 + k D = 0 at k = {k:g}: the closed loop's direct path is singular")
        out[i] = np.linalg.eigvals(a - k * (b @ c) / den)
    return out


def _where(freq_hz: float, nyquist_hz: float | None = None) -> str:
    """Where a crossover is, as text: ``at DC``, ``at infinite frequency``, ``at 12.34 Hz``."""
    if freq_hz == 0.0:
        return "at DC"
    if freq_hz == np.inf:
        return "at infinite frequency, the direct feedthrough"
    text = f"at {freq_hz:.2f} Hz"
    return text + ", the Nyquist frequency" if nyquist_hz and abs(freq_hz - nyquist_hz) < 1e-9 * nyquist_hz else text


def margins_text(m: dict) -> str:
    """Gain and phase margins as text; a margin with no crossover is said so, not "inf at nan",
    and so is a crossover beyond the model's frequency band; a downward gain margin (a
    conditionally stable loop) is given when there is one.

    Parameters
    ----------
    m : dict
        Margins as :func:`~lvctrl.design._frozen.stability_margins` gives them.

    Returns
    -------
    str
        One line: the gain margin, dB, and the phase margin, deg, each with its crossover, Hz.

    >>> margins_text({"gain_margin_db": float("inf"), "phase_crossover_hz": float("nan"),
    ...               "phase_margin_deg": 76.23, "gain_crossover_hz": 32.03})
    'gain infinite (no phase crossover), phase 76.23 deg (at 32.03 Hz)'
    >>> margins_text({"gain_margin_db": 7.9588, "phase_crossover_hz": 0.0,
    ...               "phase_margin_deg": 40.76, "gain_crossover_hz": 26.26})
    'gain 7.96 dB (at DC), phase 40.76 deg (at 26.26 Hz)'
    """
    gm, pm = m["gain_margin_db"], m["phase_margin_deg"]
    band = m.get("band_hz")
    within = "" if band is None else f" in {band[0]:g}-{band[1]:.4g} Hz"
    nyq = band[1] if band is not None else None
    gain = (f"gain {gm:.2f} dB ({_where(m['phase_crossover_hz'], nyq)})" if np.isfinite(gm)
            else f"gain infinite (no phase crossover{within})")
    down = m.get("gain_reduction_margin_db", -np.inf)
    if np.isfinite(down):
        gain += f", gain reduction {down:.2f} dB ({_where(m['reduction_crossover_hz'], nyq)})"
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


def worst_gain_margin_db(m: dict) -> float:
    """The smaller of a loop's upward gain margin and its downward one's size, dB: how far the
    loop's gain may move either way (:func:`loop_margins`'s dictionary).

    >>> worst_gain_margin_db({"gain_margin_db": 12.0, "gain_reduction_margin_db": -4.0})
    4.0
    """
    return float(min(m["gain_margin_db"], -m.get("gain_reduction_margin_db", -np.inf)))
