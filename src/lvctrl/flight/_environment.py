r"""The vibration environment: the thesis's *Noise Generator* block (2.2, Appendix A).

Signal chain
------------
1. **Band-limited white noise**, two channels, Simulink's convention: each
   sample is :math:`\sqrt{\mathrm{Cov}/T_s}\,n_k` with :math:`n_k \sim N(0, 1)`,
   held for :math:`T_s = 1/400` s (Cov = 1 motor, 5e5 aero).  The two-sided PSD
   of the held noise is :math:`\mathrm{Cov}\,\mathrm{sinc}^2(f T_s)`, so
   ``Cov`` is the PSD height in unit^2/Hz (two-sided) at low frequency.
2. **Shaping**, ``noisefilt.m``: a 4th-order Butterworth high-pass with corner
   :math:`20\pi` rad/s (10 Hz), :math:`H(s)`, a continuous filter driven by the held
   noise (Simulink's Transfer Fcn blocks).  lvctrl discretises it exactly for a
   held input (zero-order hold), so the filter state at every sample instant is
   the continuous one.  The continuous output's (time-averaged) two-sided PSD is
   :math:`\mathrm{Cov}\,|H(f)|^2\,\mathrm{sinc}^2(f T_s)` (the hold takes 5 % off at
   50 Hz, 19 % at 100 Hz).  lvctrl reports the shaped channels *at the middle
   of each hold*, ``(k + 1/2) Ts``: that sequence's PSD is
   :math:`\mathrm{Cov}\,|H(f)|^2` to a few per cent from 12 to 180 Hz (samples
   taken just after each new value is held would be 1.44 times that, because
   they catch the jump of the filter's direct feed-through).
3. **Motor noise** on Lower: :math:`N_M = g_M\,y_1\,T/T_{ref}` (gain 100,
   :math:`T_{ref}` = 1.65e6 N), plus the **resonant burn** :math:`5\times10^4
   \sin(2\pi 50 t)` N while stage 1 burns (t < 81.5 s).
4. **Aero noise** on Inert: :math:`N_A = y_2\,S` with Eq. 19,
   :math:`S = \rho\,[1/(0.5 + |1 - M^2|^{1/2}) + 12 q / 101325]`.

Every number comes from the vehicle file's ``[environment]`` table.
Randomness enters only through a ``numpy.random.Generator`` (or raw draws
passed in), so the same seed gives the same forces.

Coupling into the ascent ("Vibes")
----------------------------------
Eq. 5c adds the vibration forces to :math:`m\dot V`.  They are zero-mean and
above 10 Hz, so they move the speed by centimetres per second; lvctrl adds
their exact integral :math:`W(t) = \int_0^t (N_M + N_A)/m\,d\tau` to V
(:func:`couple`), evaluated per sample from the exact ZOH integral of the
filter output.  The environment is computed on the uncoupled flight (the
forces depend on thrust, density and Mach, which the centimetre-per-second
change does not move measurably).  Eq. 5c prints :math:`-N_A`; Eq. 10c
applies :math:`+N_A` to Inert; lvctrl uses the component equations' sign in
both places, so the ascent and the structure see the same force.

>>> import numpy as np
>>> white_noise(3, np.random.default_rng(0)).shape      # three holds, two channels
(3, 2)
>>> num, den = noisefilt()
>>> len(den) - 1                                          # the shaping filter's order
4
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .._validation import check_positive
from ..errors import InputError
from ..model._vehicle import Environment, Vehicle, resolve_vehicle
from ._ascent import Flight
from ._integrate import fly

__all__ = [
    "noisefilt",
    "HeldFilter",
    "shaping_filter_zoh",
    "white_noise",
    "shape_noise",
    "VibrationEnvironment",
    "environment",
    "VibesCoupling",
    "couple",
    "fly_with_vibes",
    "Gust",
    "gust_for",
    "force_psd",
]


def noisefilt(env: Environment | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``noisefilt.m``: ``buttap(order)`` -> ``zp2tf`` -> ``lp2hp(b, a, 2 pi f_c)``.

    Returns
    -------
    bp, ap : ndarray
        Numerator and denominator of the analog high-pass :math:`H(s)`.
    """
    env = resolve_vehicle(None).environment if env is None else env
    order, wo = env.highpass_order, 2 * np.pi * env.highpass_hz
    # buttap: no zeros, the poles on the left half of the unit circle, gain 1
    poles = -np.exp(1j * np.pi * np.arange(-order + 1, order, 2) / (2 * order))
    a = np.poly(poles).real
    # lp2hp of b = [1]: s -> wo / s reverses the coefficients and scales them by wo^k
    pwo = wo ** np.arange(order + 1)
    outa = a[::-1] * pwo
    outb = np.zeros(order + 1)
    outb[0] = 1.0
    return outb / outa[0], outa / outa[0]


def filter_state_space(env: Environment | None = None):
    """(A, B, C, D) of :func:`noisefilt`'s :math:`H(s)` in controller canonical form
    (the form ``scipy.signal.tf2ss`` gives, without importing scipy.signal)."""
    num, den = noisefilt(env)
    k = den.size
    a = np.vstack([-den[1:][None, :], np.eye(k - 2, k - 1)])
    b = np.eye(k - 1, 1)
    c = (num[1:] - num[0] * den[1:])[None, :]
    return a, b, c, np.array([[num[0]]])


def _filter_ss(env: Environment):
    return filter_state_space(env)


@dataclass(frozen=True, eq=False)
class HeldFilter:
    """The shaping filter discretised exactly for a held input (zero-order hold).

    ``x[k+1] = ad x[k] + bd u[k]`` at the sample instants ``t_k = k Ts``; the
    continuous output at the middle of each hold, ``y(t_k + Ts/2) = c_mid x[k] +
    d_mid u[k]``; its mean over the hold ``c_mean x[k] + d_mean u[k]``.
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: float
    ad: np.ndarray
    bd: np.ndarray
    c_mid: np.ndarray
    d_mid: float
    c_mean: np.ndarray
    d_mean: float


def _van_loan(a, b, c, d, tau):
    """exp of [[a, 0, b], [c, 0, d], [0, 0, 0]] tau: (Phi, Gamma, int C x, int y per u)."""
    n = a.shape[0]
    big = np.zeros((n + 2, n + 2))
    big[:n, :n], big[:n, n + 1:] = a, b
    big[n, :n], big[n, n + 1] = c[0], d
    e = scipy.linalg.expm(big * tau)
    return e[:n, :n], e[:n, n + 1:], e[n, :n], e[n, n + 1]


def shaping_filter_zoh(env: Environment) -> HeldFilter:
    """Exact held-input discretisation of ``noisefilt``'s :math:`H(s)` (Van Loan).

    Parameters
    ----------
    env : Environment
        The vehicle's vibration environment (its shaping filter's constants).

    Returns
    -------
    HeldFilter
        The filter's transitions over one hold.
    """
    a, b, c, d = _filter_ss(env)
    d = float(d[0, 0])
    ts = env.sample_time_s
    ad, bd, ci, di = _van_loan(a, b, c, d, ts)
    ah, bh, _, _ = _van_loan(a, b, c, d, 0.5 * ts)
    return HeldFilter(a=a, b=b, c=c[0], d=d, ad=ad, bd=bd,
                      c_mid=c[0] @ ah, d_mid=float(c[0] @ bh[:, 0]) + d,
                      c_mean=ci / ts, d_mean=di / ts)


def zoh_states(ad: np.ndarray, bd: np.ndarray, u: np.ndarray) -> np.ndarray:
    """States of ``x[k+1] = ad x[k] + bd u[k]`` from rest, for every column of ``u``.

    Vectorised through the eigen-decomposition of ``ad`` (the Butterworth poles
    are distinct): each modal coordinate is a first-order recursion run by
    ``scipy.signal.lfilter`` in C.  Returns shape ``(n, n_states, n_columns)``,
    ``x[0] = 0``.
    """
    import scipy.signal

    lam, vec = np.linalg.eig(ad)
    w = np.linalg.solve(vec, bd[:, 0])  # modal input gains
    z = np.empty((u.shape[0], lam.size, u.shape[1]), dtype=complex)
    for i, li in enumerate(lam):
        z[:, i, :] = scipy.signal.lfilter([0.0, w[i]], [1.0, -li], u, axis=0)
    return np.einsum("si,kij->ksj", vec, z).real


def white_noise(n_samples: int, rng: np.random.Generator) -> np.ndarray:
    """Unit-variance standard-normal draws, shape ``(n_samples, 2)`` (motor, aero)."""
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng: got a {type(rng).__name__}; allowed: a numpy.random.Generator")
    return rng.standard_normal((int(n_samples), 2))


def shape_noise(draws: np.ndarray, env: Environment) -> tuple[np.ndarray, np.ndarray]:
    """Scale raw draws by sqrt(Cov/Ts) and shape them with the held-input high-pass.

    Parameters
    ----------
    draws : ndarray, shape (n, 2)
        Unit-variance standard-normal values, one row per 1/400 s sample.
    env : Environment

    Returns
    -------
    shaped : ndarray, shape (n, 2)
        The continuous filter output at the middle of each hold, ``(k + 1/2) Ts``.
    mean : ndarray, shape (n, 2)
        Exact mean of the continuous filter output over each sample interval.
    """
    draws = np.asarray(draws, dtype=float)
    if draws.ndim != 2 or draws.shape[1] != 2:
        raise InputError(f"white_noise: got shape {draws.shape}; allowed: (n_samples, 2)")
    if not np.all(np.isfinite(draws)):
        raise InputError("white_noise: got non-finite values; allowed: finite draws")
    ts = env.sample_time_s
    u = draws * np.sqrt(np.array([env.motor_covariance, env.aero_covariance]) / ts)
    hf = shaping_filter_zoh(env)
    x = zoh_states(hf.ad, hf.bd, u)  # (n, n_states, 2)
    shaped = np.einsum("s,ksj->kj", hf.c_mid, x) + hf.d_mid * u
    mean = np.einsum("s,ksj->kj", hf.c_mean, x) + hf.d_mean * u
    return shaped, mean


@dataclass(frozen=True, eq=False)
class VibrationEnvironment:
    """Vibration forces over a span, one row per 1/400 s hold.

    The white noise is held over ``[t_s[k], t_s[k] + Ts)``; the shaped channels
    and forces are the continuous ones at the middle of each hold,
    :attr:`t_mid_s`.

    Attributes
    ----------
    t_s : ndarray, shape (n,)
        Start of each hold, s.
    white_noise : ndarray, shape (n, 2)
        The raw unit-variance draws used.
    shaped : ndarray, shape (n, 2)
        Shaped channels (motor in unit noise, aero in N per unit scale).
    motor_noise_n, aero_noise_n, resonant_n : ndarray, shape (n,)
        N_M without the resonant burn, N_A, and the resonant burn, N.
    thrust_scale, aero_scale : ndarray, shape (n,)
        ``g_M T / T_ref`` and Eq. 19's S at each sample.
    sample_time_s : float
        The hold, s (1/400).
    shaped_mean : ndarray, shape (n, 2)
        Each shaped channel's mean over its hold (what the exact hold integral reads).
    """

    t_s: np.ndarray
    sample_time_s: float
    white_noise: np.ndarray
    shaped: np.ndarray
    shaped_mean: np.ndarray
    thrust_scale: np.ndarray
    aero_scale: np.ndarray
    resonant_n: np.ndarray

    @property
    def t_mid_s(self) -> np.ndarray:
        """Middle of each hold, s: where the shaped channels and forces are sampled."""
        return self.t_s + 0.5 * self.sample_time_s

    @property
    def motor_noise_n(self) -> np.ndarray:
        """Random motor noise at the samples, N (without the resonant burn)."""
        return self.shaped[:, 0] * self.thrust_scale

    @property
    def aero_noise_n(self) -> np.ndarray:
        """Aero noise at the samples, N."""
        return self.shaped[:, 1] * self.aero_scale

    @property
    def motor_total_n(self) -> np.ndarray:
        """N_M: random motor noise plus the resonant burn, N."""
        return self.motor_noise_n + self.resonant_n


def environment(
    flight: Flight,
    *,
    span_s: tuple[float, float] = (0.0, 90.0),
    rng: np.random.Generator | None = None,
    white_noise: np.ndarray | None = None,
) -> VibrationEnvironment:
    """Vibration forces along ``flight`` over ``span_s``.

    Parameters
    ----------
    flight : Flight
    span_s : (float, float)
        Start and end, s; samples at ``k Ts`` from the start (the noise starts
        with the span: the filter is at rest at ``span_s[0]``).
    rng : numpy.random.Generator, optional
        Source of the draws; ``numpy.random.default_rng(0)`` if neither it nor
        ``white_noise`` is given.
    white_noise : ndarray, shape (n_samples, 2), optional
        Raw unit-variance draws to use instead (at least as many samples as the span).
    """
    veh = flight.vehicle
    env = veh.environment
    t0, t1 = float(span_s[0]), float(span_s[1])
    if not 0.0 <= t0 < t1 <= flight.t_end_s:
        raise InputError(
            f"span_s: got {span_s!r}; allowed: 0 <= start < end <= {flight.t_end_s:g} s "
            "(the integrated flight)"
        )
    ts = env.sample_time_s
    n = int(np.floor((t1 - t0) / ts + 1e-9))
    if white_noise is None:
        draws = (rng if rng is not None else np.random.default_rng(0)).standard_normal((n, 2))
    else:
        draws = np.asarray(white_noise, dtype=float)
        if draws.ndim != 2 or draws.shape[1] != 2 or draws.shape[0] < n:
            raise InputError(
                f"white_noise: got shape {draws.shape}; allowed: (n_samples >= {n}, 2) for span "
                f"{span_s!r}"
            )
        draws = draws[:n]
    shaped, mean = shape_noise(draws, env)
    t = t0 + ts * np.arange(n)
    mid = t + 0.5 * ts
    thrust_scale = env.motor_gain * flight.thrust_n(mid) / env.motor_thrust_ref_n
    aero = flight.aero_scale(mid)
    resonant = np.where(mid < env.resonant_burn_end_s,
                        env.resonant_burn_n * np.sin(2 * np.pi * env.resonant_burn_hz * mid), 0.0)
    return VibrationEnvironment(t_s=t, sample_time_s=ts, white_noise=draws, shaped=shaped,
                                shaped_mean=mean, thrust_scale=thrust_scale, aero_scale=aero,
                                resonant_n=resonant)


@dataclass(frozen=True, eq=False)
class VibesCoupling:
    """W(t) = int_0^t (N_M + N_A) / m dt, the vibration forces' effect on the speed."""

    t_nodes_s: np.ndarray
    w_nodes_m_s: np.ndarray

    def speed_offset(self, t):
        """W(t), m/s (0 before the environment starts, held after it ends)."""
        return np.interp(t, self.t_nodes_s, self.w_nodes_m_s, left=0.0)


def couple(flight: Flight, env: VibrationEnvironment) -> VibesCoupling:
    """The "Vibes" input of the ascent from an environment computed along ``flight``."""
    veh = flight.vehicle
    e = veh.environment
    ts = env.sample_time_s
    mid = env.t_s + 0.5 * ts
    scale_m = e.motor_gain * flight.thrust_n(mid) / e.motor_thrust_ref_n
    scale_a = flight.aero_scale(np.minimum(mid, flight.t_end_s))
    mass = flight.mass_kg(mid)
    omega = 2 * np.pi * e.resonant_burn_hz
    t_a, t_b = env.t_s, np.minimum(env.t_s + ts, e.resonant_burn_end_s)
    res_int = np.where(t_a < e.resonant_burn_end_s,
                       e.resonant_burn_n * (np.cos(omega * t_a) - np.cos(omega * t_b)) / omega, 0.0)
    impulse = (env.shaped_mean[:, 0] * scale_m + env.shaped_mean[:, 1] * scale_a) * ts + res_int
    w = np.concatenate([[0.0], np.cumsum(impulse / mass)])
    nodes = np.concatenate([env.t_s, [env.t_s[-1] + ts]])
    return VibesCoupling(t_nodes_s=nodes, w_nodes_m_s=w)


def fly_with_vibes(
    vehicle: Vehicle | str | None = None,
    *,
    t_end: float = 90.0,
    rng: np.random.Generator | None = None,
    white_noise: np.ndarray | None = None,
) -> tuple[Flight, VibrationEnvironment]:
    """The ascent with the vibration forces in its speed equation, and those forces."""
    veh = resolve_vehicle(vehicle)
    base = fly(veh, t_end=t_end)
    env = environment(base, span_s=(0.0, t_end), rng=rng, white_noise=white_noise)
    return fly(veh, t_end=t_end, vibes=couple(base, env)), env


@dataclass(frozen=True)
class Gust:
    """A lateral gust: a rectangular force pulse at the base of Lower."""

    t_start_s: float
    duration_s: float
    force_n: float

    def force(self, t) -> np.ndarray:
        """Gust force (N) at ``t``."""
        t = np.asarray(t, dtype=float)
        on = (t >= self.t_start_s) & (t < self.t_start_s + self.duration_s)
        return np.where(on, self.force_n, 0.0)


def gust_for(excite_hz: float, force_n: float, t_start_s: float) -> Gust:
    r"""The gust that excites ``excite_hz`` most: a pulse lasting half its period.

    An undamped oscillator of frequency f hit by a pulse F of duration d is left
    ringing with amplitude :math:`(2F/k)|\sin(\pi f d)|`, largest at d = 1/(2f).
    """
    f = check_positive("excite_hz", excite_hz, "Hz")
    return Gust(t_start_s=float(t_start_s), duration_s=0.5 / f, force_n=float(force_n))


def force_psd(flight: Flight, t: float, freq_hz: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    r"""One-sided PSDs (N^2/Hz) of the random motor and aero forces at instant ``t``.

    :math:`2\,\mathrm{Cov}\,|H(f)|^2\,\mathrm{sinc}^2(f T_s)` times the squared scale
    (``g_M T/T_ref`` for motor, Eq. 19's S for aero) at ``t``, and the amplitude
    (N) of the 50 Hz resonant-burn line (0 after stage-1 burn-out).
    """
    env = flight.vehicle.environment
    f = np.asarray(freq_hz, dtype=float)
    import scipy.signal

    _, h = scipy.signal.freqs(*noisefilt(env), 2 * np.pi * f)
    shape = 2.0 * np.abs(h) ** 2 * np.sinc(f * env.sample_time_s) ** 2
    motor = (env.motor_gain * float(flight.thrust_n(t)) / env.motor_thrust_ref_n) ** 2
    aero = float(flight.aero_scale(t)) ** 2
    line = env.resonant_burn_n if t < env.resonant_burn_end_s else 0.0
    return shape * motor * env.motor_covariance, shape * aero * env.aero_covariance, line
