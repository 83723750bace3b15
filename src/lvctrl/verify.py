r"""Verify a design on the full nonlinear, time-varying flight.

Method
------
The ascent (:func:`lvctrl.fly`) gives thrust, drag, density and Mach at every
instant; the masses come from :func:`lvctrl.component_masses`.  The vibration
model (:mod:`lvctrl.simulate`) is linear between noise samples, so over each
1/400 s hold it is advanced by the exact zero-order-hold transition

.. math::

    z_{k+1} = \Phi z_k + \Gamma u_k, \qquad
    \begin{bmatrix}\Phi & \Gamma\\ 0 & I\end{bmatrix}
    = \exp\!\left(\begin{bmatrix}A & B\\ 0 & 0\end{bmatrix} T_s\right),

one small matrix-vector product per sample.  The records are taken at the
middle of each hold (exact half-step transition), like the shaped noise.

**What is exact.** For frozen coefficients the result is the exact response to
the held noise, the held thrust and drag and the 50 Hz resonant burn (an
oscillator state): no integration error at all, whatever the frequency.

**The varying coefficients.**  The force scales (``100 T / 1.65e6``, Eq. 19's S)
are taken out of the matrices by scaling the filter states (``f = s x``, see
:meth:`lvctrl.simulate.AugmentedModel.matrices`): they then enter through the
held input ``s w``, exact per sample, and through their slowly varying
log-rate.  What remains slowly varying — masses and log-rates — is evaluated
at the ends of blocks of samples and the transition matrices are interpolated
linearly across each block (second order in the block length, continuous from
block to block).  A block ends at every event and kink of the ascent
(separations, ignitions, tail-off starts, pitch corners, the end of the
resonant burn, coasts), where any mass has moved by ``refresh_tol`` (1 %),
where a log-scale leaves its tangent by ``scale_tol`` (1 %), or after
``max_block_s`` (1 s): about 300 blocks over 0-90 s.

**Where it approximates.** (1) The interpolation of the slowly varying
coefficients within blocks; (2) thrust and drag held at their mid-sample values
(they vary by < 0.3 % over a hold); (3) with a force limit, saturation is
decided on the force the unsaturated loop would have at the middle of each
hold, and the limited force is then held over that hold (a 400 Hz sampled
limiter: the model's definition, shared by the reference; within a hold the
force of an unsaturated sample can pass the limit by its change over half a
hold);
(4) the vibration forces' effect on the trajectory (cm/s, see
:mod:`lvctrl.environment`) is left out unless ``coupled=True``.
``tests/test_verify.py`` measures (1)-(2) against ``solve_ivp`` (DOP853,
rtol 1e-10) of the same equations in the direct form with continuously
varying coefficients (:mod:`lvctrl.reference_sim`): RMS within 0.02 %, 1/3-octave
bands within 0.2 % on the transonic and staging windows.

**Mass steps.** At a separation the new Lower and Upper (the next stage) start
where the Inert was and all positions are re-expressed relative to the new
centre of mass (:func:`lvctrl.simulate.stage_change_map`); a jettison only
re-centres.  A span that starts after lift-off starts from the quasi-static
deflection under the thrust and drag at its start; a span from 0 starts at
rest, as the thesis's Simulink integrators do (the ignition transient).
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.linalg

from .ascent import Flight, breakpoints, fly, loads_from_state
from .designs import Design, IsolatorSpec, SensorSpec, ActuatorSpec, resolve_design
from .environment import couple, environment as make_environment
from .massprops import COMPONENTS, check_flight_time, component_masses
from .metrics import psd, rmsg, sliding_rms, spectrogram, transmission_ratio
from ._kernels import run_free, run_limited
from .simulate import RECORD, AugmentedModel, Coefficients, stage_change_map, static_state
from .vehicle import Vehicle, load_vehicle

__all__ = ["verify", "VerificationResult", "DivergenceError", "simulate_design", "baseline_design",
           "SimulationRecord"]


class DivergenceError(RuntimeError):
    """Raised by :func:`simulate_design` with ``on_divergence="raise"``."""

    def __init__(self, design: str, t_s: float, detail: str):
        self.t_s = t_s
        super().__init__(f"design {design!r} diverged at t = {t_s:.4f} s ({detail})")


def baseline_design(vehicle: Vehicle | None = None, damping_ratio: float | None = None) -> Design:
    """The thesis baseline: the vehicle's hard mount, passive (its damping unless given)."""
    veh = load_vehicle() if vehicle is None else vehicle
    zeta = veh.isolator.damping_ratio if damping_ratio is None else float(damping_ratio)
    return Design(name="baseline", description="hard mount", design_time_s=27.0,
                  isolator=IsolatorSpec(veh.isolator.baseline_freq_hz, zeta),
                  sensor=SensorSpec("payload_accel"), actuator=ActuatorSpec(),
                  controller_type="none", controller=None, source="<baseline>")


@dataclass(frozen=True, eq=False)
class SimulationRecord:
    """What one time-domain run records (arrays over the samples that ran)."""

    t_s: np.ndarray
    record: np.ndarray         # (n, len(RECORD))
    saturated: np.ndarray      # (n,) bool
    diverged_at_s: float | None
    n_blocks: int

    def __getitem__(self, name: str) -> np.ndarray:
        return self.record[:, RECORD.index(name)]


def _span(span_s, veh: Vehicle, ts: float) -> tuple[int, int]:
    try:
        t0, t1 = (float(v) for v in span_s)
    except (TypeError, ValueError):
        raise ValueError(f"span_s must be (start, end) in s, got {span_s!r}") from None
    check_flight_time("span_s start", t0, veh)
    check_flight_time("span_s end", t1, veh)
    if t1 <= t0:
        raise ValueError(f"span_s = {span_s!r}: the end must come after the start")
    k0, k1 = int(round(t0 / ts)), int(round(t1 / ts))
    if abs(k0 * ts - t0) > 1e-9 or abs(k1 * ts - t1) > 1e-9:
        raise ValueError(f"span_s = {span_s!r} must lie on the {ts:g} s noise sample grid")
    return k0, k1


def _draws(k0: int, k1: int, seed, white_noise) -> np.ndarray:
    n = k1 - k0
    if white_noise is not None:
        w = np.asarray(white_noise, dtype=float)
        if w.ndim != 2 or w.shape[1] != 2 or w.shape[0] < n or not np.all(np.isfinite(w)):
            raise ValueError(
                f"white_noise must be finite with shape (n_samples >= {n}, 2) for the span, "
                f"got {w.shape}"
            )
        return w[:n]
    if isinstance(seed, np.random.Generator):
        rng = seed
        return rng.standard_normal((n, 2))
    rng = np.random.default_rng(seed)
    # the draw for sample k is the same whatever span it is simulated in
    return rng.standard_normal((k1, 2))[k0:]


def _zoh(a: np.ndarray, b: np.ndarray, ts: float):
    """Exact held-input transitions over half a sample and a whole one.

    One matrix exponential over ``ts / 2``; the whole step is its square:
    ``Phi = Phi_h^2``, ``Gamma = Gamma_h + Phi_h Gamma_h``.
    """
    n, m = b.shape
    big = np.zeros((n + m, n + m))
    big[:n, :n], big[:n, n:] = a, b
    e = scipy.linalg.expm(big * (0.5 * ts))
    phi_h, gam_h = e[:n, :n], e[:n, n:]
    return phi_h @ phi_h, gam_h + phi_h @ gam_h, phi_h, gam_h


def _log_scale(s_edge: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore"):
        return np.where(s_edge > 0, np.log(np.maximum(s_edge, 1e-300)), -np.inf)


def _blocks(masses, stage, fairing_on, res_on, raw_m, raw_a, ln_m, ln_a, ts, tol, scale_tol,
            max_len, kinks=None):
    """Start indices of coefficient blocks on the sample grid, and which starts are mass steps.

    A block ends before the first sample where a mass step, a resonant-burn
    switch or a coast boundary (a force scale becoming zero or non-zero)
    happens; where any mass has moved by ``tol`` (relative); where the log of a
    force scale has left its tangent at the block start by ``scale_tol`` (the
    scaled-state form takes the log-scale linear over a block); or after
    ``max_len`` samples.  ``ln_m``, ``ln_a`` are the log-scales at the sample
    edges (length n + 1).
    """
    n = masses.shape[0]
    change = np.zeros(n, dtype=bool)
    change[1:] = (stage[1:] != stage[:-1]) | (fairing_on[1:] != fairing_on[:-1])
    switch = change.copy()
    switch[1:] |= (res_on[1:] != res_on[:-1]) | (raw_m[1:] != raw_m[:-1]) | (raw_a[1:] != raw_a[:-1])
    if kinks is not None:
        switch |= kinks
    starts, steps = [], []
    b = 0
    while b < n:
        starts.append(b)
        steps.append(bool(change[b]))
        e = min(n, b + max_len)
        w = slice(b + 1, e)
        bad = switch[w].copy()
        bad |= np.max(np.abs(masses[w] - masses[b]) / masses[b], axis=1) > tol
        k = np.arange(1, e - b)
        for ln, raw in ((ln_m, raw_m), (ln_a, raw_a)):
            if not raw[b]:
                slope = ln[b + 1] - ln[b]
                dev = np.abs(ln[b + 1:e] - ln[b] - slope * k)
                bad |= ~np.isfinite(dev) | (dev > scale_tol)
        j = int(np.argmax(bad)) if np.any(bad) else None
        b = b + 1 + j if j is not None else e
    return starts, steps


def _kinks(flight: Flight, edges: np.ndarray, t0: float) -> np.ndarray:
    """Samples at which one of the ascent's breakpoints (tail-off starts, pitch corners,
    ...) falls on a hold edge: blocks start there, so none interpolates across a kink."""
    n = edges.size - 1
    ts = edges[1] - edges[0] if n else 1.0
    kinks = np.zeros(n, dtype=bool)
    for tb in breakpoints(flight.vehicle, flight.t_end_s):
        k = int(round((tb - t0) / ts))
        if 0 < k < n and abs(edges[k] - tb) < 1e-9:
            kinks[k] = True
    return kinks


def _carry_scaled_filters(z: np.ndarray, e: int, channels) -> None:
    """Scaled filter states ``f = s x``: keep ``x`` across a jump of the scale at edge ``e``.

    ``channels``: (state slice, raw flags, scale just after each hold start, just
    before each hold end) per channel; a raw (zero-scale) hold counts as scale 1.
    """
    for sl, raw, lo, hi in channels:
        old = 1.0 if raw[e - 1] else hi[e - 1]
        new = 1.0 if raw[e] else lo[e]
        if old != new:
            z[sl] *= new / old


def _initial_static(model: AugmentedModel, flight: Flight, t0: float) -> np.ndarray:
    """Quasi-static start at exactly ``t0``: masses, thrust and drag there."""
    m = component_masses(t0, flight.vehicle)
    coef = Coefficients(t_s=t0, masses_kg=m.as_array(), stage_index=int(m.stage_index),
                        motor_scale=0.0, aero_scale=0.0, resonant_on=False)
    return static_state(model, coef, float(flight.thrust_n(t0)), float(flight.drag_n(t0)))


@dataclass(frozen=True, eq=False)
class FlightSamples:
    """What the vibration model reads from the flight on one span's sample grid."""

    edges: np.ndarray
    mid: np.ndarray
    thrust: np.ndarray
    drag: np.ndarray
    masses: np.ndarray
    stage: np.ndarray
    fairing_on: np.ndarray
    res_on: np.ndarray
    s_m: np.ndarray
    s_a: np.ndarray
    s_m_lo: np.ndarray
    s_m_hi: np.ndarray
    s_a_lo: np.ndarray
    s_a_hi: np.ndarray


def flight_samples(flight: Flight, t0: float, n: int) -> FlightSamples:
    """Thrust, drag, masses and force scales at the mid-holds and (one-sided) hold edges.

    The edge values are taken just inside each hold (just after its start, just
    before its end), so a hold that ends at a discontinuity sees its own side.
    """
    veh = flight.vehicle
    env = veh.environment
    ts = env.sample_time_s
    edges = t0 + ts * np.arange(n + 1)
    mid = edges[:-1] + 0.5 * ts
    t_of = lambda t: np.clip(t, 0.0, flight.t_end_s)  # noqa: E731
    eps = 1e-9
    k_m = env.motor_gain / env.motor_thrust_ref_n
    x_mid = flight.state(t_of(mid))
    x_lo = flight.state(t_of(edges[:-1] + eps))
    x_hi = flight.state(t_of(edges[1:] - eps))

    thrust, drag, s_a = loads_from_state(mid, x_mid, veh)
    thr_lo, _, s_a_lo = loads_from_state(edges[:-1] + eps, x_lo, veh)
    thr_hi, _, s_a_hi = loads_from_state(edges[1:] - eps, x_hi, veh)
    cm = component_masses(mid, veh)
    return FlightSamples(
        edges=edges, mid=mid, thrust=thrust, drag=drag, masses=cm.as_array(),
        stage=cm.stage_index, fairing_on=mid < veh.fairing.jettison_s,
        res_on=mid < env.resonant_burn_end_s, s_m=k_m * thrust, s_a=s_a,
        s_m_lo=k_m * thr_lo, s_m_hi=k_m * thr_hi, s_a_lo=s_a_lo, s_a_hi=s_a_hi)


class _Transitions:
    """Exact held-input transitions of the closed loop at one instant (one side of an event)."""

    def __init__(self, mats: dict, ts: float, limit):
        self.phi, self.gam, self.phi_h, self.gam_h = _zoh(mats["A"], mats["B"], ts)
        self.cr, self.dr, self.lz, self.lu = mats["Cr"], mats["Dr"], mats["Lz"], mats["Lu"]
        if limit is not None:
            (self.phi_s, self.gam_s, self.phi_hs, self.gam_hs) = _zoh(mats["A_sat"], mats["B_sat"], ts)
            self.cr_s, self.dr_s = mats["Cr_sat"], mats["Dr_sat"]


def _advance_block(left: "_Transitions", end: "_Transitions", u: np.ndarray, z: np.ndarray,
                   limits: np.ndarray | None, actuator_col: int):
    """Advance one coefficient block and record its mid-hold samples.

    The transitions are interpolated linearly between the block's ends
    (``left``, ``end``; second order in the block length).  With ``limits`` (one
    per hold) the sampled limiter acts on the force at the middle of each hold:
    it is predicted with the unsaturated half-step transition, and where it
    passes the limit the limit is held over that hold.

    Returns
    -------
    z : the state at the block's end; zs : (holds, n) the states at the hold starts;
    rec : (holds, rows) the record at mid-hold; sat : (holds,) bool.
    """
    length = u.shape[0]
    lam = (np.arange(length) + 0.5) / length  # where each hold sits in the block
    w0, w1 = (1 - lam)[:, None], lam[:, None]
    gu = w0 * (u @ left.gam.T) + w1 * (u @ end.gam.T)
    zs = np.empty((length, z.size))
    z = np.ascontiguousarray(z, dtype=float).copy()
    flags = np.zeros(length, dtype=np.bool_)
    if limits is None:
        z = run_free(left.phi, end.phi - left.phi, gu, lam, z, zs)
    else:
        lu = (1 - lam) * (u @ left.lu) + lam * (u @ end.lu)
        lz_h0 = left.lz @ left.phi_h
        lz_h1 = end.lz @ end.phi_h - lz_h0
        gh = (1 - lam) * (u @ (left.gam_h.T @ left.lz)) + lam * (u @ (end.gam_h.T @ end.lz))
        z = run_limited(left.phi, end.phi - left.phi, gu, lam, z, zs, lz_h0, lz_h1, gh, lu,
                        np.ascontiguousarray(limits, dtype=float), left.phi_s, left.gam_s,
                        end.phi_s, end.gam_s, np.ascontiguousarray(u), flags)
    zm = w0 * (zs @ left.phi_h.T + u @ left.gam_h.T) + w1 * (zs @ end.phi_h.T + u @ end.gam_h.T)
    rec = w0 * (zm @ left.cr.T + u @ left.dr.T) + w1 * (zm @ end.cr.T + u @ end.dr.T)
    if limits is not None and np.any(flags):
        js = np.nonzero(flags)[0]
        ua = np.copysign(limits[js], rec[js, actuator_col])
        u5 = np.column_stack([u[js], ua])
        a0, a1 = (1 - lam[js])[:, None], lam[js][:, None]
        zms = a0 * (zs[js] @ left.phi_hs.T + u5 @ left.gam_hs.T) \
            + a1 * (zs[js] @ end.phi_hs.T + u5 @ end.gam_hs.T)
        rec[js] = a0 * (zms @ left.cr_s.T + u5 @ left.dr_s.T) + a1 * (zms @ end.cr_s.T + u5 @ end.dr_s.T)
    return z, zs, rec, flags


@dataclass(frozen=True, eq=False)
class _Schedule:
    """The held noise inputs and the coefficient blocks of one span (axial and lateral)."""

    raw_m: np.ndarray        # (n,) bool: the motor scale is zero (a coast)
    raw_a: np.ndarray
    noise: np.ndarray        # (n, 2) held noise inputs s w (raw channels: w)
    starts: list
    ends: list
    steps: list              # per block: it starts at a mass step

    def event_after(self, bi: int, fs: FlightSamples) -> bool:
        """Does block ``bi`` end at an event (mass step, burn or coast switch)?"""
        e = self.ends[bi]
        return bool(self.steps[bi + 1] or fs.res_on[e] != fs.res_on[e - 1]
                    or self.raw_m[e] != self.raw_m[e - 1] or self.raw_a[e] != self.raw_a[e - 1])

    def log_rates(self, fs: FlightSamples, k: int, side: int, ts: float) -> tuple[float, float]:
        """d ln s / dt of both scales at edge k, from inside hold k (side +1) or k - 1 (side -1)."""
        j = k if side > 0 else k - 1
        return tuple(0.0 if raw[j] else float(np.log(hi[j] / lo[j]) / ts)
                     for raw, lo, hi in ((self.raw_m, fs.s_m_lo, fs.s_m_hi),
                                         (self.raw_a, fs.s_a_lo, fs.s_a_hi)))


def _schedule(flight: Flight, fs: FlightSamples, draws: np.ndarray, t0: float, *,
              refresh_tol: float, scale_tol: float, max_block_s: float) -> _Schedule:
    """Held noise ``sqrt(Cov/Ts) w`` times each channel's scale, and the blocks (see
    :func:`_blocks`); the ascent's breakpoints start blocks too, so that no block
    interpolates across a kink in thrust or flight path."""
    env = flight.vehicle.environment
    ts = env.sample_time_s
    n = draws.shape[0]
    raw_m, raw_a = fs.s_m <= 0.0, fs.s_a <= 0.0
    ln_m = _log_scale(np.append(fs.s_m_lo, fs.s_m_hi[-1]))
    ln_a = _log_scale(np.append(fs.s_a_lo, fs.s_a_hi[-1]))
    scale = np.sqrt(np.array([env.motor_covariance, env.aero_covariance]) / ts)
    gain = np.column_stack([np.where(raw_m, 1.0, fs.s_m), np.where(raw_a, 1.0, fs.s_a)])
    starts, steps = _blocks(fs.masses, fs.stage, fs.fairing_on, fs.res_on, raw_m, raw_a, ln_m, ln_a,
                            ts, refresh_tol, scale_tol, max(1, int(round(max_block_s / ts))),
                            _kinks(flight, fs.edges, t0))
    return _Schedule(raw_m=raw_m, raw_a=raw_a, noise=draws * scale * gain, starts=starts,
                     ends=starts[1:] + [n], steps=steps)


def _run_blocks(sched: _Schedule, fs: FlightSamples, transitions, u_all: np.ndarray, z: np.ndarray,
                rec: np.ndarray, sat: np.ndarray, *, limits: np.ndarray | None, actuator_col: int,
                bound: float, filters: tuple[slice, slice], remap) -> tuple[int, float | None]:
    """Advance a span block by block; shared by the axial and the lateral verifier.

    ``transitions(k, side)`` gives ``(_Transitions, aux)`` at edge k from inside
    hold k (side +1) or k - 1 (side -1); a block starts from the previous one's
    end unless an event lies on that edge.  At a mass step ``remap(e, aux_before,
    aux_after, z)`` maps the structure's states in place; the scaled filters keep
    their unscaled state across a jump of the scale.  Fills ``rec`` and ``sat``;
    returns (samples done, the time the first of the state's first four entries
    left ``bound`` or became non-finite, or None).
    """
    n = u_all.shape[0]
    right = transitions(0, +1)
    for bi, (b, e) in enumerate(zip(sched.starts, sched.ends)):
        left, end = right, transitions(e, -1)
        z, zs, rec[b:e], sat[b:e] = _advance_block(left[0], end[0], u_all[b:e], z,
                                                   None if limits is None else limits[b:e],
                                                   actuator_col)
        bad = ~np.all(np.isfinite(zs[:, :4]), axis=1) | (np.max(np.abs(zs[:, :4]), axis=1) > bound)
        if np.any(bad) or not np.all(np.isfinite(z)):
            j = int(np.argmax(bad)) if np.any(bad) else e - b - 1
            return b + j, float(fs.edges[b + j])
        if e == n:
            break
        if not sched.event_after(bi, fs):
            right = end
            continue
        right = transitions(e, +1)
        z = z.copy()
        if sched.steps[bi + 1]:
            remap(e, end[1], right[1], z)
        _carry_scaled_filters(z, e, ((filters[0], sched.raw_m, fs.s_m_lo, fs.s_m_hi),
                                     (filters[1], sched.raw_a, fs.s_a_lo, fs.s_a_hi)))
    return n, None


def simulate_design(
    design: Design, flight: Flight, draws: np.ndarray, t0: float, *,
    refresh_tol: float = 1e-2, max_block_s: float = 1.0, scale_tol: float = 1e-2,
    divergence_m: float = 10.0, on_divergence: str = "stop", samples=None,
) -> SimulationRecord:
    """Run one design over ``len(draws)`` samples from ``t0`` (s); see the module notes."""
    veh = flight.vehicle
    ts = veh.environment.sample_time_s
    n = draws.shape[0]
    model = AugmentedModel(design, veh)
    fs = samples if samples is not None else flight_samples(flight, t0, n)
    eps = 1e-9
    end_m = np.nextafter(veh.end_s, 0)
    sched = _schedule(flight, fs, draws, t0, refresh_tol=refresh_tol, scale_tol=scale_tol,
                      max_block_s=max_block_s)
    u_all = np.column_stack([sched.noise, fs.thrust, fs.drag])
    limit = model.limit

    # masses at both sides of every block edge, in one vectorised call
    edge_idx = np.array(sorted(set(sched.starts) | {n}))
    t_sides = np.concatenate([fs.edges[edge_idx] + eps, fs.edges[edge_idx] - eps])
    m_sides = component_masses(np.clip(t_sides, 0.0, end_m), veh)
    side_of = {}
    for i, k in enumerate(edge_idx):
        side_of[(int(k), +1)] = (m_sides.as_array()[i], int(m_sides.stage_index[i]))
        side_of[(int(k), -1)] = (m_sides.as_array()[i + len(edge_idx)],
                                 int(m_sides.stage_index[i + len(edge_idx)]))

    def transitions(k: int, side: int):
        """Matrices at edge k, from the hold after it (side +1) or before it (side -1)."""
        j = k if side > 0 else k - 1
        m_arr, m_stage = side_of[(int(k), side)]
        rate_m, rate_a = sched.log_rates(fs, k, side, ts)
        coef = Coefficients(
            t_s=float(fs.edges[k] + side * eps), masses_kg=m_arr, stage_index=m_stage,
            motor_scale=float(fs.s_m[j]), aero_scale=float(fs.s_a[j]),
            resonant_on=bool(fs.res_on[j]), motor_log_rate=rate_m, aero_log_rate=rate_a,
            motor_raw=bool(sched.raw_m[j]), aero_raw=bool(sched.raw_a[j]))
        return _Transitions(model.matrices(coef, scaled=True), ts, limit), None

    def remap(e, _before, _after, z):
        z[:4], z[4:8] = stage_change_map(fs.masses[e - 1], fs.masses[e], int(fs.stage[e - 1]),
                                         int(fs.stage[e]), z[:4], z[4:8])

    rec = np.empty((n, len(RECORD)))
    sat = np.zeros(n, dtype=bool)
    z = _initial_static(model, flight, t0) if t0 > 0.0 else np.zeros(model.n)
    if fs.res_on[0]:
        z[model.idx["res"]] = model.resonant_state(t0)
    done, diverged = _run_blocks(
        sched, fs, transitions, u_all, z, rec, sat,
        limits=None if limit is None else np.full(n, float(limit)),
        actuator_col=RECORD.index("actuator_n"), bound=divergence_m,
        filters=(model.idx["fm"], model.idx["fa"]), remap=remap)
    if diverged is not None and on_divergence == "raise":
        raise DivergenceError(design.name, diverged,
                              f"a component's relative position passed {divergence_m:g} m")
    return SimulationRecord(t_s=fs.mid[:done], record=rec[:done], saturated=sat[:done],
                            diverged_at_s=diverged, n_blocks=len(sched.starts))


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
    stable: bool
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
    #: the lateral axis (:class:`lvctrl.lateral_sim.LateralSummary`), unless verify(lateral=False)
    lateral: object = field(default=None, repr=False)

    @property
    def payload_change_vs_baseline_pct(self) -> float:
        return 100.0 * (self.payload_rms_g / self.baseline_payload_rms_g - 1.0)

    @property
    def sub_change_vs_baseline_pct(self) -> float:
        return 100.0 * (self.sub_rms_g / self.baseline_sub_rms_g - 1.0)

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
            "stable": self.stable, "diverged_at_s": self.diverged_at_s,
            **({} if self.lateral is None else {"lateral": self.lateral.summary()}),
        }

    def to_json(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.summary(), indent=2) + "\n")

    def to_npz(self, path: str | Path) -> None:
        arrays = {"t_s": self.t_s, "stroke_m": self.stroke_m, "actuator_n": self.actuator_n,
                  "power_w": self.power_w}
        for c in COMPONENTS:
            arrays[f"a_{c}_g"] = self.accel_g[c]
            arrays[f"a_{c}_abs_g"] = self.accel_abs_g[c]
            arrays[f"baseline_a_{c}_g"] = self.baseline_accel_g[c]
        np.savez_compressed(path, **arrays)

    def to_csv(self, path: str | Path) -> None:
        cols = ["t_s"] + [f"a_{c}_g" for c in COMPONENTS] + [f"a_{c}_abs_g" for c in COMPONENTS] \
            + ["stroke_m", "actuator_n", "power_w"]
        data = np.column_stack([self.t_s] + [self.accel_g[c] for c in COMPONENTS]
                               + [self.accel_abs_g[c] for c in COMPONENTS]
                               + [self.stroke_m, self.actuator_n, self.power_w])
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(cols)
            w.writerows([[f"{v:.9g}" for v in row] for row in data])

    def plot(self, directory: str | Path) -> list[Path]:
        """PSD, spectrogram, transmission-ratio and time-history figures; returns the paths."""
        from .plotting import plot_verification

        return plot_verification(self, directory)


def _g(rec: SimulationRecord, g0: float, kind: str) -> dict:
    suffix = "_m_s2" if kind == "rel" else "_abs_m_s2"
    return {c: rec[f"a_{c}{suffix}"] / g0 for c in COMPONENTS}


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
) -> VerificationResult:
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
    lateral : bool
        Also fly the lateral (rocking) model on the same noise with the gust
        (:mod:`lvctrl.lateral_sim`): peak payload-top displacement against the
        fairing envelope, and the isolator modes against the GN&C floor.

    Returns
    -------
    VerificationResult
        With the baseline (hard mount) simulated on the same noise.  A design
        that diverges is reported with ``stable = False`` and ``diverged_at_s``;
        its records stop there (no NaN).
    """
    design = resolve_design(design)
    veh = load_vehicle(vehicle) if not isinstance(vehicle, Vehicle) else vehicle
    ts = veh.environment.sample_time_s
    k0, k1 = _span(span_s, veh, ts)
    t0 = k0 * ts
    draws = _draws(k0, k1, seed, white_noise)
    flight = fly(veh, t_end=min(k1 * ts + ts, np.nextafter(veh.end_s, 0)))
    if coupled:
        env = make_environment(flight, span_s=(t0, k1 * ts), white_noise=draws)
        flight = fly(veh, t_end=flight.t_end_s, vibes=couple(flight, env), rtol=1e-8, atol=1e-6)
    kw = {"refresh_tol": refresh_tol, "max_block_s": max_block_s, "scale_tol": scale_tol}
    samples = flight_samples(flight, t0, draws.shape[0])
    rec = simulate_design(design, flight, draws, t0, samples=samples, **kw)
    base = simulate_design(baseline_design(veh), flight, draws, t0, samples=samples, **kw)
    g0 = veh.earth.g0_m_s2
    n = rec.t_s.size
    acc = _g(rec, g0, "rel")
    acc_abs = _g(rec, g0, "abs")
    bacc = {c: v[:n] for c, v in _g(base, g0, "rel").items()}
    stroke = rec["stroke_m"]
    force = rec["actuator_n"]
    power = force * rec["stroke_rate_m_s"]
    if n == 0:
        raise ValueError(f"design {design.name!r} diverged at the first sample")
    events = tuple((e.name, e.t_s) for e in flight.events() if t0 <= e.t_s <= k1 * ts)
    lat = None
    if lateral:
        from .lateral_sim import fly_lateral, isolator_floor, lateral_summary

        lrec = fly_lateral(design, flight, draws, t0, samples=samples, axial_force_n=force)
        lat = lateral_summary(lrec, isolator_floor(design, (t0, k1 * ts), veh), veh,
                              axial_force_n=rec["actuator_n"], axial_limit_n=design.actuator.limit_n)
    return VerificationResult(
        design=design.name, seed=seed if white_noise is None else "white_noise",
        span_s=(t0, k1 * ts),
        payload_rms_g=rmsg(acc["payload"]), sub_rms_g=rmsg(acc["sub"]),
        baseline_payload_rms_g=rmsg(bacc["payload"]), baseline_sub_rms_g=rmsg(bacc["sub"]),
        peak_stroke_m=float(np.max(np.abs(stroke))), actuator_rms_n=rmsg(force),
        actuator_peak_n=float(np.max(np.abs(force))), actuator_power_rms_w=rmsg(power),
        saturated_fraction=float(np.mean(rec.saturated)),
        stable=rec.diverged_at_s is None, diverged_at_s=rec.diverged_at_s,
        t_s=rec.t_s, accel_g=acc, accel_abs_g=acc_abs, stroke_m=stroke, actuator_n=force,
        power_w=power, baseline_accel_g=bacc, sample_rate_hz=1.0 / ts, events=events,
        lateral=lat,
    )
