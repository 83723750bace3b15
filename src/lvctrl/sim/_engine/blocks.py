"""The coefficient blocks of a span: where the slowly varying coefficients are refreshed, the
held noise's gains, what happens at a block's edge, and one block advanced for every seed
(:func:`advance_block`, over the compiled recursions of :mod:`lvctrl.sim._engine.kernels`).

**The varying coefficients.**  The force scales (``100 T / 1.65e6``, Eq. 19's S) are taken out
of the matrices by scaling the filter states (``f = s x``): they then enter through the held
input ``s w``, exact per sample, and through their slowly varying log-rate.  What remains
slowly varying (masses, inertias, log-rates) is evaluated at the ends of blocks of samples
(:func:`coefficient_blocks`) and the transition matrices are interpolated linearly across
each block (second order in the block length, continuous from block to block).  A block ends
at every event and kink of the ascent (separations, ignitions, tail-off starts, pitch corners,
the end of the resonant burn, coasts), where any mass has moved by ``refresh_tol`` (1 %), where
a log-scale leaves its tangent by ``scale_tol`` (1 %), or after ``max_block_s`` (1 s): about
300 blocks over 0-90 s.

**Mass steps.**  At a separation or jettison the model maps its states
(:meth:`lvctrl.sim._engine.loop.VibrationModel.remap`, with the coefficients just before and just
after the edge); the scaled filters keep their unscaled state across a jump of the scale
(:func:`carry_scaled_filters`).

>>> import numpy as np
>>> log_scale(np.array([1.0, 0.0])).tolist()
[0.0, -inf]
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from ..._kept import KeptByIdentity
from ...errors import InputError
from ...flight._ascent import Flight, breakpoints
from .kernels import run_free_rec, run_limited
from .loop import Coefficients
from .samples import FlightSamples

__all__ = ["Schedule", "schedule", "SCHEDULES", "coefficient_blocks", "kink_samples", "carry_scaled_filters",
           "edge_coefficients", "log_scale", "cross_edge", "advance_block", "clear_module_caches"]


def log_scale(s_edge: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore"):
        return np.where(s_edge > 0, np.log(np.maximum(s_edge, 1e-300)), -np.inf)


def coefficient_blocks(masses, stage, fairing_on, res_on, raw_m, raw_a, ln_m, ln_a, tol, scale_tol,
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


def kink_samples(flight: Flight, edges: np.ndarray, t0: float) -> np.ndarray:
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


def carry_scaled_filters(z: np.ndarray, e: int, channels) -> None:
    """Scaled filter states ``f = s x``: keep ``x`` across a jump of the scale at edge ``e``.

    ``channels``: (state slice, raw flags, scale just after each hold start, just
    before each hold end) per channel; a raw (zero-scale) hold counts as scale 1.
    """
    for sl, raw, lo, hi in channels:
        old = 1.0 if raw[e - 1] else hi[e - 1]
        new = 1.0 if raw[e] else lo[e]
        if old != new:
            z[..., sl] *= new / old


@dataclass(frozen=True, eq=False)
class Schedule:
    """The noise inputs' gains and the coefficient blocks of one span (axial and lateral)."""

    raw_m: np.ndarray        # (n,) bool: the motor scale is zero (a coast)
    raw_a: np.ndarray
    noise_gain: np.ndarray   # (n, 2): the held noise input per unit draw, sqrt(Cov/Ts) s (raw: s = 1)
    starts: list
    ends: list
    steps: list              # per block: it starts at a mass step
    events: tuple            # per block but the last: whether it ends at an event (see event_after)

    def event_after(self, bi: int) -> bool:
        """Does block ``bi`` (not the last) end at an event (mass step, burn or coast switch, a
        gain schedule's switch)?"""
        return self.events[bi]

    @functools.cached_property
    def block_edges(self) -> tuple[tuple, tuple]:
        """``(lefts, ends)``: each block's two ends ``(k, side)``, known before a run: a block
        ends inside its last hold and starts from the previous one's end unless an event
        lies on that edge (formed once: a schedule is kept for the session, :data:`SCHEDULES`)."""
        ends = tuple((e, -1) for e in self.ends)
        lefts = ((0, +1),) + tuple((self.starts[bi], +1) if self.events[bi - 1] else ends[bi - 1]
                                   for bi in range(1, len(self.starts)))
        return lefts, ends

    def carry_filters(self, z: np.ndarray, e: int, fs: FlightSamples, filters: tuple[slice, slice]) -> None:
        """:func:`carry_scaled_filters` of the motor and aero filters (state slices
        ``filters``) across edge ``e``."""
        carry_scaled_filters(z, e, ((filters[0], self.raw_m, fs.s_m_lo, fs.s_m_hi),
                                    (filters[1], self.raw_a, fs.s_a_lo, fs.s_a_hi)))

    def log_rates(self, fs: FlightSamples, k: int, side: int, ts: float) -> tuple[float, float]:
        """d ln s / dt of both scales at edge k, from inside hold k (side +1) or k - 1 (side -1)."""
        j = k if side > 0 else k - 1
        return tuple(0.0 if raw[j] else float(np.log(hi[j] / lo[j]) / ts)
                     for raw, lo, hi in ((self.raw_m, fs.s_m_lo, fs.s_m_hi),
                                         (self.raw_a, fs.s_a_lo, fs.s_a_hi)))


@functools.lru_cache(maxsize=16)
def _blocks_of(flight: Flight, fs: FlightSamples, t0: float, refresh_tol: float, scale_tol: float,
               max_block_s: float, starts_at: tuple = ()) -> tuple[list, list]:
    """:func:`coefficient_blocks` of a flight's samples: they depend on the flight alone (not
    on the noise or the design; ``starts_at``: samples where a gain schedule needs a block
    to start), so every run on the same samples shares them."""
    ts = flight.vehicle.environment.sample_time_s
    raw_m, raw_a = fs.s_m <= 0.0, fs.s_a <= 0.0
    ln_m = log_scale(np.append(fs.s_m_lo, fs.s_m_hi[-1]))
    ln_a = log_scale(np.append(fs.s_a_lo, fs.s_a_hi[-1]))
    kinks = kink_samples(flight, fs.edges, t0)
    kinks[list(starts_at)] = True
    starts, steps = coefficient_blocks(fs.masses, fs.stage, fs.fairing_on, fs.res_on, raw_m, raw_a,
                                       ln_m, ln_a, refresh_tol, scale_tol,
                                       max(1, int(round(max_block_s / ts))), kinks)
    return tuple(starts), tuple(steps)  # shared: not to be changed


#: the latest schedules (:func:`schedule`), kept for the samples they were made on: every run of
#: a verify (the design's, the baseline's) made its own (0.6-0.8 ms each)
SCHEDULES = KeptByIdentity(8)


#: what :func:`lvctrl._caches.clear_caches` calls in this module
clear_module_caches = SCHEDULES.clear


def schedule(flight: Flight, fs: FlightSamples, t0: float, *,
             refresh_tol: float, scale_tol: float, max_block_s: float,
             controller_changes: tuple = ((), ())) -> Schedule:
    """The held noise's gains (a draw ``w`` is held as ``sqrt(Cov/Ts) w`` times the
    channel's scale), and the blocks (see
    :func:`coefficient_blocks`); the ascent's breakpoints start blocks too, so that no block
    interpolates across a kink in thrust or flight path, and so do a gain schedule's
    ``controller_changes`` (kinks, switches; s, on the hold grid: a switch is an event).
    Kept (:data:`SCHEDULES`) for the same ``fs``, flight and arguments (read-only: shared)."""
    changes = tuple(tuple(float(t) for t in times) for times in controller_changes)
    key = (id(flight), float(t0), float(refresh_tol), float(scale_tol), float(max_block_s), changes)
    hit = SCHEDULES.get(fs, key)
    if hit is not None and hit[0] is flight:
        return hit[1]
    sched = _made_schedule(flight, fs, t0, refresh_tol, scale_tol, max_block_s, changes)
    SCHEDULES.put(fs, key, (flight, sched))  # the flight kept alive with it: its id is not reused
    return sched


def _made_schedule(flight, fs, t0, refresh_tol, scale_tol, max_block_s, controller_changes) -> Schedule:
    """:func:`schedule`, made."""
    env = flight.vehicle.environment
    ts = env.sample_time_s
    n = fs.mid.size
    idx = []
    for times in controller_changes:
        ks = set()
        for t in times:
            k = int(round((t - t0) / ts))
            if abs(t0 + k * ts - t) > 1e-9:
                raise InputError(f"schedule t_s: got {t:g} s; allowed: instants on the {ts:g} s hold grid")
            if 0 < k < n:
                ks.add(k)
        idx.append(ks)
    raw_m, raw_a = fs.s_m <= 0.0, fs.s_a <= 0.0
    scale = np.sqrt(np.array([env.motor_covariance, env.aero_covariance]) / ts)
    gain = np.column_stack([np.where(raw_m, 1.0, fs.s_m), np.where(raw_a, 1.0, fs.s_a)])
    starts, steps = _blocks_of(flight, fs, t0, float(refresh_tol), float(scale_tol), float(max_block_s),
                               tuple(sorted(idx[0] | idx[1])))
    # the events at every inner block end, once: a mass step, the resonant burn or a coast
    # switching, a held gain schedule's switch
    e = np.asarray(starts[1:], dtype=int)
    events = (np.asarray(steps[1:], dtype=bool) | (fs.res_on[e] != fs.res_on[e - 1]) | (raw_m[e] != raw_m[e - 1])
              | (raw_a[e] != raw_a[e - 1]) | np.isin(e, np.array(sorted(idx[1]), dtype=int)))
    return Schedule(raw_m=raw_m, raw_a=raw_a, noise_gain=scale * gain, starts=list(starts),
                    ends=list(starts[1:]) + [n], steps=list(steps),
                    events=tuple(bool(v) for v in events))


def edge_coefficients(fs: FlightSamples, sched: Schedule, k: int, side: int, masses, stage,
                      end_m: float, eps: float = 1e-9) -> Coefficients:
    """The coefficients at edge ``k`` from inside hold k (side +1) or hold k - 1 (side -1)."""
    ts = fs.edges[1] - fs.edges[0]
    j = k if side > 0 else k - 1
    rate_m, rate_a = sched.log_rates(fs, k, side, ts)
    return Coefficients(
        t_s=float(np.clip(fs.edges[k] + side * eps, 0.0, end_m)), masses_kg=masses,
        stage_index=int(stage), motor_scale=float(fs.s_m[j]), aero_scale=float(fs.s_a[j]),
        resonant_on=bool(fs.res_on[j]), motor_log_rate=rate_m, aero_log_rate=rate_a,
        motor_raw=bool(sched.raw_m[j]), aero_raw=bool(sched.raw_a[j]))


def cross_edge(sched: Schedule, fs: FlightSamples, coefs: dict, bi: int, lefts: list, ends: list, z: np.ndarray,
               remap, filters: tuple[slice, slice]) -> None:
    """Carry the states ``z`` (seeds, n) or (n,) across the end of block ``bi`` if an event
    lies there: at a mass step ``remap(z_one, coefficients_before, coefficients_after)`` maps
    each seed's structure states in place (``coefs``: the edges' coefficients by ``(k,
    side)``), and the scaled filters (state slices ``filters``) keep their unscaled state."""
    e = sched.ends[bi]
    if not sched.event_after(bi):
        return
    if sched.steps[bi + 1]:
        before, after = coefs[ends[bi]], coefs[lefts[bi + 1]]
        for zs in (z if z.ndim == 2 else z[None]):
            remap(zs, before, after)  # a view, mapped in place
    sched.carry_filters(z, e, fs, filters)


_NO_STATES = np.empty((0, 1, 1))  # the recursion's "no hold-start states wanted"
_NO_SQUARES = np.empty((2, 1, 0))  # ... and "no mean squares"


def advance_block(pk: np.ndarray, left, end, w: np.ndarray,
                  sg: np.ndarray, x: np.ndarray, z: np.ndarray, limits: np.ndarray | None,
                  actuator_col: int, rec: np.ndarray, sat: np.ndarray,
                  starts: np.ndarray | None = None, msc: np.ndarray = None,
                  mean_square: np.ndarray | None = None, *, npos: int,
                  flown: tuple | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Advance one coefficient block for every seed and record its mid-hold samples.

    The transitions are interpolated linearly between the block's ends
    (``left``, ``end``: :class:`lvctrl.sim._engine.edges.Transitions`; second order in the block
    length), whose constants ``pk``
    (:func:`lvctrl.sim._engine.kernels.pack`, made for every block at once by
    :meth:`~lvctrl.sim._engine.edges.Edges.packs`) the compiled recursion reads.  With ``limits`` (one per seed and
    hold) the sampled limiter acts on the force at the middle of each hold: it is
    predicted with the unsaturated half-step transition, and where it passes the limit
    the limit is held over that hold.

    The held inputs are ``u = [w sg, x]``: ``w`` (N, holds, p) each seed's noise draws,
    ``sg`` (holds, p) their gains, ``x`` (holds, q) the inputs all seeds share; ``z`` (N,
    n): N seeds advanced together through the same transitions (the compiled recursion
    forms each hold's transitions once and applies them to every seed).

    Fills ``rec`` (N, holds, rows), the record at mid-hold, ``sat`` (N, holds) bool,
    the holds the limiter held, ``starts`` (N, holds, n) if given, the states at the
    holds' starts, and with ``msc`` (2, n + m, o G), the block's mean-square factors at its
    start and its change to the end (:meth:`~lvctrl.sim._engine.edges.Edges.ms_packs`), ``mean_square``
    (N, holds, o) each hold's continuous-time mean squares.  Returns ``z`` (N, n), the states at
    the block's end, and ``head`` (N, holds), the largest of the first ``npos`` states (the
    reduced positions) at each hold's start, NaN when not finite.  ``flown``: the block's free
    pass already done (by the compiled block loop, :func:`lvctrl.sim._engine.kernels.block_runner`,
    which hands this block back): ``rec`` and ``mean_square`` hold its records, and ``flown``
    its ``(z, ua, head)``, the end states, the holds' unlimited forces and heads; without it
    the free recursion flies the block first.
    """
    seeds, length = w.shape[0], w.shape[1]
    n = z.shape[1]
    z0 = np.array(z, dtype=float)
    if msc is None:
        msc, mean_square = _NO_SQUARES, _NO_STATES
    if flown is None:
        ua, head = np.empty((seeds, length)), np.empty((seeds, length))
        z = run_free_rec(pk, z0.copy(), w, sg, x, rec, ua, head, _NO_STATES if starts is None else starts, msc,
                         mean_square, npos)
    else:
        z, ua, head = flown
    if limits is None:
        return z, head
    # the unlimited path's mid-hold forces: if none comes near its limit, the limited
    # recursion would take this very path (its arithmetic is the same), so keep it;
    # otherwise run the limiter over the block from its start
    near = np.nonzero(np.any(np.abs(ua) > limits * (1.0 - 1e-9), axis=1))[0]
    if near.size == 0:
        return z, head
    left.ensure_saturation()
    end.ensure_saturation()
    # the seeds that come near their limit, flown again from the block's start with the
    # limiter, all at once (each hold's transitions formed once for them)
    squares = msc.shape[2] > 0
    zs = np.empty((near.size, length, n))
    z_k, rec_k, sat_k = z0[near], rec[near], np.zeros((near.size, length), dtype=bool)
    ms_k = mean_square[near] if squares else _NO_STATES
    lim_k = np.ascontiguousarray(limits[near], dtype=float)
    head_k = np.empty((near.size, length))
    run_limited(pk, z_k, zs, np.ascontiguousarray(w[near]), sg, x, lim_k, left.phi_s, left.gam_s, end.phi_s,
                end.gam_s, rec_k, sat_k, msc, ms_k, head_k, npos)
    z[near] = z_k
    if starts is not None:
        starts[near] = zs
    head[near] = head_k
    lam = (np.arange(length) + 0.5) / length  # where each hold sits in the block
    ks, js = np.nonzero(sat_k)
    if js.size:  # the saturated holds: the limit held as an input
        ua_s = np.copysign(lim_k[ks, js], rec_k[ks, js, actuator_col])
        u5 = np.column_stack([w[near[ks], js] * sg[js], x[js], ua_s])
        a0, a1 = (1 - lam[js])[:, None], lam[js][:, None]
        zj = zs[ks, js]
        zms = a0 * (zj @ left.phi_hs.T + u5 @ left.gam_hs.T) + a1 * (zj @ end.phi_hs.T + u5 @ end.gam_hs.T)
        rec_k[ks, js] = a0 * (zms @ left.cr_s.T + u5 @ left.dr_s.T) + a1 * (zms @ end.cr_s.T + u5 @ end.dr_s.T)
        if squares:  # the mean squares of the loop with the limit held
            x5 = np.column_stack([zj, u5])
            v = a0 * (x5 @ left.ms_s) + a1 * (x5 @ end.ms_s)
            ms_k[ks, js] = np.sum(v.reshape(js.size, ms_k.shape[2], -1) ** 2, axis=2)
    rec[near], sat[near] = rec_k, sat_k
    if squares:
        mean_square[near] = ms_k
    return z, head
