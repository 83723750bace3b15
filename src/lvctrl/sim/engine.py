r"""One stepping engine for every vibration model: exact zero-order-hold blocks over a flight.

Method
------
Between two noise samples a vibration model (:class:`lvctrl.sim.loop.VibrationModel`:
the axial chain or the lateral rocking chain, each with its filters, resonant burn
and controller) is linear, so over each 1/400 s hold it is advanced by the exact
zero-order-hold transition

.. math::

    z_{k+1} = \Phi z_k + \Gamma u_k, \qquad
    \begin{bmatrix}\Phi & \Gamma\\ 0 & I\end{bmatrix}
    = \exp\!\left(\begin{bmatrix}A & B\\ 0 & 0\end{bmatrix} T_s\right),

one small matrix-vector product per sample; the records are taken at the middle
of each hold (exact half-step transition), like the shaped noise.

**Continuous-time mean squares.**  The RMS a verification prints is the RMS of the
continuous signal, not of the samples: for a record ``y = h [z; u]`` the mean square
over a hold from ``[z; u]`` at its start is

.. math::

    \frac{1}{T_s}\int_0^{T_s} y^2\,d\tau = [z; u]^T W [z; u], \qquad
    W = \frac{1}{T_s}\int_0^{T_s} \Psi(\tau)^T h^T h\, \Psi(\tau)\,d\tau,
    \quad \Psi(\tau) = \exp\!\left(\begin{bmatrix}A & B\\ 0 & 0\end{bmatrix}\tau\right),

(Van Loan's integral).  lvctrl factors it, ``W = C C^T`` with ``C`` the first
:data:`MEAN_SQUARE_TERMS` coefficients of ``h Psi(tau)`` in the Legendre polynomials
orthonormal on the hold (:func:`mean_square_rows`; the coefficients fitted to
``h Psi`` at :data:`MEAN_SQUARE_SAMPLES` + 1 points), so that the compiled recursion
forms ``[z; u] (C_L + lam (C_E - C_L))`` per hold (the block's two ends interpolated
as the transitions are) and the hold's mean square is its sum of squares: equal to Van
Loan's closed form to 2e-5 relative (``tests/test_loads.py``), at the cost of those few
products per hold.

**What is exact.** For frozen coefficients the result is the exact response to
the held noise, the held thrust, drag and gust and the 50 Hz resonant burn (an
oscillator state): no integration error at all, whatever the frequency.

**The varying coefficients.**  The force scales (``100 T / 1.65e6``, Eq. 19's S)
are taken out of the matrices by scaling the filter states (``f = s x``): they
then enter through the held input ``s w``, exact per sample, and through their
slowly varying log-rate.  What remains slowly varying (masses, inertias,
log-rates) is evaluated at the ends of blocks of samples
(:func:`coefficient_blocks`) and the transition matrices are interpolated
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
limiter: the model's definition, shared by the reference).  ``tests/test_verify.py``
and ``tests/test_lateral_sim.py`` measure (1)-(2) against ``solve_ivp`` of the same
equations with continuously varying coefficients (:mod:`lvctrl.sim.reference`).

**Mass steps.** At a separation or jettison the model maps its states
(:meth:`lvctrl.sim.loop.VibrationModel.remap`, with the coefficients just before
and just after the edge); the scaled filters keep their unscaled state across a
jump of the scale.
"""

from __future__ import annotations

import collections
import functools
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..flight.ascent import Flight, breakpoints, fly, loads_from_state
from ..model.massprops import check_flight_time, component_masses
from ..model.vehicle import Vehicle
from ..validation import check_positive
from .kernels import pack, run_free_rec, run_limited
from .loop import Coefficients, VibrationModel

__all__ = ["simulate", "simulate_many", "simulate_law", "clear_edge_cache", "SimulationRecord", "DivergenceError",
           "FlightSamples", "flight_samples", "span_flight", "span_end_s",
           "span_indices", "noise_draws", "schedule", "Schedule", "Transitions", "zoh"]


@dataclass(frozen=True, eq=False)
class SimulationRecord:
    """What one run of a model records: arrays over the samples that ran (mid-hold).

    ``record[:, i]`` is ``names[i]`` (a model's :attr:`record_names`); ``rec[name]``
    gives one column.  ``gust`` is the lateral model's gust pulse (None axially).
    """

    t_s: np.ndarray
    record: np.ndarray         # (n, len(names))
    saturated: np.ndarray      # (n,) bool
    diverged_at_s: float | None
    n_blocks: int
    names: tuple = ()
    gust: object = None
    fairing_s: float | None = None
    #: with several points per hold (``points_per_hold = K > 1``): the records at
    #: ``j T / K``, j = 0 .. K, of every hold (n, K + 1, len(names)); j = 0 just after the
    #: hold's start, j = K just before its end (the same held input)
    nodes: np.ndarray | None = None
    #: the hold the ``nodes`` start at: 0, every hold has them; more, only the holds of a window
    #: (``simulate_many(node_range=...)``, a shock spectrum's), read with :meth:`window`
    node_start: int = 0
    #: each hold's continuous-time mean square (n, len(mean_square_names)) of the records
    #: ``mean_square_names``: the engine's exact hold integrals (:func:`mean_square_rows`),
    #: Gauss-Legendre on the reference's dense output
    hold_mean_square: np.ndarray | None = None
    mean_square_names: tuple = ()
    #: what passed its bound where the run diverged (None: it did not)
    diverged_what: str | None = None
    #: the frozen closed loop's stability at every block edge of the span
    #: (:class:`FrozenCheck`; None for a loop without a controller: the passive structure)
    frozen: "FrozenCheck | None" = None

    def __getitem__(self, name: str) -> np.ndarray:
        return self.record[:, self.names.index(name)]

    @property
    def points_per_hold(self) -> int:
        """The records' points per hold over the whole run (1: the mid-hold samples; a run whose
        nodes cover only a window has 1 here, :meth:`window` for those)."""
        return 1 if self.nodes is None or self.node_start or self.nodes.shape[0] != self.t_s.size \
            else self.nodes.shape[1] - 1

    def fine(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """``(t_s, values)`` of ``name`` at K points per hold (``j T / K``, j = 0 .. K - 1:
        a uniform grid at K times the hold rate), or at mid-hold with one point."""
        col = self.names.index(name)
        if self.points_per_hold == 1:
            return self.t_s, self.record[:, col]
        return self._nodes_on_grid(self.nodes, 0, col)

    def _nodes_on_grid(self, nodes: np.ndarray, start: int, col: int) -> tuple[np.ndarray, np.ndarray]:
        k = nodes.shape[1] - 1
        ts = (self.t_s[1] - self.t_s[0]) if self.t_s.size > 1 else 0.0
        mid = self.t_s[start:start + nodes.shape[0]]
        t = (mid[:, None] - 0.5 * ts + ts * np.arange(k)[None, :] / k).ravel()
        return t, nodes[:, :k, col].ravel()

    def window(self, name: str) -> tuple[np.ndarray, np.ndarray] | None:
        """``(t_s, values)`` of ``name`` at the nodes' K points per hold over the holds that have
        them (the whole run, or a window's: ``node_start`` on), or None without nodes."""
        if self.nodes is None:
            return None
        n = min(self.nodes.shape[0], max(self.t_s.size - self.node_start, 0))
        return self._nodes_on_grid(self.nodes[:n], self.node_start, self.names.index(name))

    def continuous(self, name: str, other: str | None = None) -> bool:
        """Is :meth:`mean_square` of ``name`` (times ``other``) the continuous signal's?"""
        return (other is None and name in self.mean_square_names and self.hold_mean_square is not None) \
            or self.points_per_hold > 1

    def mean_square(self, name: str, other: str | None = None) -> float:
        """The mean over the run of ``name``'s square (of ``name`` times ``other`` squared
        with ``other``): the continuous signal's, from the exact hold integrals where they
        were taken (``mean_square_names``), else with several points per hold each hold
        integrated by Romberg's rule on its K + 1 points (:func:`romberg_weights`), else the
        mean over the mid-hold samples.  NaN for no samples."""
        col = self.names.index(name)
        if other is None and name in self.mean_square_names and self.hold_mean_square is not None:
            v = self.hold_mean_square[:, self.mean_square_names.index(name)]
            return float(np.mean(v)) if v.size else float("nan")
        if self.points_per_hold == 1:
            v = self.record[:, col] if other is None else self.record[:, col] * self[other]
            return float(np.mean(v * v)) if v.size else float("nan")
        v = self.nodes[:, :, col]
        if other is not None:
            v = v * self.nodes[:, :, self.names.index(other)]
        if not v.size:
            return float("nan")
        return float(np.mean((v * v) @ romberg_weights(self.points_per_hold)))


class DivergenceError(RuntimeError):
    """Raised by :func:`simulate_design` with ``on_divergence="raise"``."""

    def __init__(self, design: str, t_s: float, detail: str):
        self.t_s = t_s
        super().__init__(f"design {design!r} diverged at t = {t_s:.4f} s ({detail})")


@dataclass(frozen=True, eq=False)
class FrozenCheck:
    """The frozen closed loop (the structure and the controller, the shaping filters and the
    resonant burn left out: they drive the loop but are not driven by it) at every block edge
    of a flown span, both sides of every event: its largest growth rate there.

    ``rate_rad_s[i]`` is the largest real part of the loop's poles at ``t_s[i]`` (1/s), or for
    a digital controller ``ln |lambda| / T`` of its hold (or period) map's largest eigenvalue:
    the loop is frozen-stable at an instant where it is negative.
    """

    t_s: np.ndarray
    rate_rad_s: np.ndarray

    @property
    def stable(self) -> bool:
        """Frozen-stable at every edge."""
        return bool(np.all(self.rate_rad_s < 0.0))

    @property
    def first_unstable_s(self) -> float | None:
        """The first instant the frozen loop is unstable (None: never)."""
        bad = np.nonzero(~(self.rate_rad_s < 0.0))[0]
        return float(self.t_s[bad[0]]) if bad.size else None

    @property
    def worst_rate_rad_s(self) -> float:
        """The largest growth rate over the span, 1/s."""
        return float(np.max(self.rate_rad_s)) if self.rate_rad_s.size else float("-inf")

    @property
    def worst_t_s(self) -> float | None:
        return float(self.t_s[int(np.argmax(self.rate_rad_s))]) if self.rate_rad_s.size else None

    def unstable_span_s(self) -> tuple[float, float] | None:
        """(first, last) instant the frozen loop is unstable, or None."""
        bad = np.nonzero(~(self.rate_rad_s < 0.0))[0]
        return (float(self.t_s[bad[0]]), float(self.t_s[bad[-1]])) if bad.size else None


def frozen_rates(a: np.ndarray, keep: np.ndarray, hold_s: float | None = None) -> np.ndarray:
    """The largest growth rate (1/s) of each of the stacked loop matrices ``a`` (E, n, n) on the
    states ``keep``: the largest real part of the eigenvalues of a continuous ``A``, or with
    ``hold_s`` (a digital loop's map over that time) ``ln |lambda|_max / hold_s``."""
    if a.shape[0] == 0:
        return np.empty(0)
    sub = a[:, keep][:, :, keep]
    if not np.all(np.isfinite(sub)):
        raise ValueError("the closed loop's matrices are not finite: the controller's numbers overflow")
    lam = np.linalg.eigvals(sub)
    if hold_s is None:
        return np.max(lam.real, axis=1)
    with np.errstate(divide="ignore"):
        return np.log(np.maximum(np.max(np.abs(lam), axis=1), 1e-300)) / hold_s


def span_indices(span_s, veh: Vehicle, ts: float) -> tuple[int, int]:
    try:
        t0, t1 = (float(v) for v in span_s)
    except (TypeError, ValueError):
        raise ValueError(f"span_s: got {span_s!r}; allowed: (start, end) in s") from None
    check_flight_time("span_s start", t0, veh)
    check_flight_time("span_s end", t1, veh)
    if t1 <= t0:
        raise ValueError(f"span_s: got {span_s!r}; allowed: an end after the start")
    k0, k1 = int(round(t0 / ts)), int(round(t1 / ts))
    if abs(k0 * ts - t0) > 1e-9 or abs(k1 * ts - t1) > 1e-9:
        raise ValueError(f"span_s: got {span_s!r}; allowed: times on the {ts:g} s noise sample grid")
    return k0, k1


def noise_draws(k0: int, k1: int, seed, white_noise) -> np.ndarray:
    n = k1 - k0
    if white_noise is not None:
        if np.iscomplexobj(white_noise):
            raise ValueError("white_noise: got complex values; allowed: real draws")
        w = np.asarray(white_noise, dtype=float)
        if w.ndim != 2 or w.shape[1] != 2 or w.shape[0] < n or not np.all(np.isfinite(w)):
            raise ValueError(
                f"white_noise: got shape {w.shape}; allowed: finite with shape "
                f"(n_samples >= {n}, 2) for the span"
            )
        return w[:n]
    if isinstance(seed, np.random.Generator):
        rng = seed
        return rng.standard_normal((n, 2))
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed: got {seed!r}; allowed: an integer >= 0 or a numpy.random.Generator")
    rng = np.random.default_rng(seed)
    # the draw for sample k is the same whatever span it is simulated in
    return rng.standard_normal((k1, 2))[k0:]


def zoh(a: np.ndarray, b: np.ndarray, ts: float):
    """Exact held-input transitions over half a sample and a whole one (:func:`zoh_many` of
    one matrix)."""
    return tuple(x[0] for x in zoh_many(a[None], b[None], ts))


def zoh_many(a: np.ndarray, b: np.ndarray, ts: float, step: np.ndarray | None = None):
    """Exact held-input transitions of stacks ``a`` (E, n, n), ``b`` (E, n, m) over half a
    sample and a whole one: one stacked matrix exponential over ``ts / 2`` (or, given
    ``step``, the held-input exponential over ``ts / 2^k``, its k - 1 squares); the whole
    step is its square, ``Phi = Phi_h^2``, ``Gamma = Gamma_h + Phi_h Gamma_h``."""
    n = a.shape[1]
    if step is None:
        ex = _held_input_exp(a, b, 0.5 * ts)
    else:
        ex = step
        for _ in range(int(round(np.log2(MEAN_SQUARE_SAMPLES))) - 1):
            ex = ex @ ex
    phi_h, gam_h = ex[:, :n, :n], ex[:, :n, n:]
    return phi_h @ phi_h, gam_h + phi_h @ gam_h, phi_h, gam_h


def _held_input_exp(a: np.ndarray, b: np.ndarray, dt: float) -> np.ndarray:
    """``expm([[A, B], [0, 0]] dt)`` of stacks ``a`` (E, n, n), ``b`` (E, n, m): the state and
    the held input after ``dt`` from ``[z; u]`` (one stacked matrix exponential)."""
    e, n, m = b.shape
    big = np.zeros((e, n + m, n + m))
    big[:, :n, :n], big[:, :n, n:] = a, b
    return scipy.linalg.expm(big * dt)


_NO_STATES = np.empty((0, 1, 1))  # the recursion's "no hold-start states wanted"
_NO_SQUARES = np.empty((2, 1, 0))  # ... and "no mean squares"
_NO_ROWS = np.empty((0, 0))

#: how many models' edge transitions a session keeps (:func:`simulate_many`'s ``cache_key``;
#: about 10 MB each over 90 s)
EDGE_CACHE_SIZE = 4
_EDGE_CACHE: "collections.OrderedDict" = collections.OrderedDict()


def clear_edge_cache() -> None:
    """Forget the kept edge transitions (a later run computes them again)."""
    _EDGE_CACHE.clear()


#: what :func:`lvctrl.caches.clear_caches` calls in this module (besides its lru caches)
clear_module_caches = clear_edge_cache

#: the records' points per hold lvctrl takes (1: the middle; more: powers of two)
POINTS_PER_HOLD = (1, 2, 4, 8, 16, 32)


def check_points_per_hold(k, name: str = "points_per_hold") -> int:
    """``k`` as an int of :data:`POINTS_PER_HOLD`, or a ``ValueError`` naming ``name``."""
    if isinstance(k, bool) or k not in POINTS_PER_HOLD:
        raise ValueError(f"{name}: got {k!r}; allowed: {', '.join(map(str, POINTS_PER_HOLD))}")
    return int(k)


def node_transitions(a: np.ndarray, b: np.ndarray, ts: float, k: int) -> np.ndarray:
    """``Psi(j ts / k)``, j = 0 .. k, of the held-input system ``[[A, B], [0, 0]]`` of each of
    the stacks ``a`` (E, n, n), ``b`` (E, n, m): (E, k + 1, n + m, n + m), the state and the
    held input after ``j ts / k`` from ``[z; u]``.  One stacked matrix exponential over
    ``ts / k``, the rest its powers."""
    e, n, m = b.shape
    step = _held_input_exp(a, b, ts / k)
    out = np.empty((e, k + 1, n + m, n + m))
    out[:, 0] = np.eye(n + m)
    out[:, 1] = step
    for j in range(2, k + 1):
        out[:, j] = out[:, j - 1] @ step
    return out


#: the samples of ``h Psi(tau)`` over a hold (``j T / K``, j = 0 .. K) the Legendre
#: coefficients of :func:`mean_square_rows` are fitted to, and how many are kept
MEAN_SQUARE_SAMPLES = 16
MEAN_SQUARE_TERMS = 8


@functools.lru_cache(maxsize=4)
def legendre_fit(k: int = MEAN_SQUARE_SAMPLES, terms: int = MEAN_SQUARE_TERMS) -> np.ndarray:
    """(terms, k + 1): least-squares coefficients, in the Legendre polynomials orthonormal on
    [0, 1] (``sqrt(2 a + 1) P_a(2 s - 1)``, a = 0 .. terms - 1), of a function sampled at
    ``j / k``; the mean over [0, 1] of the fitted function's square is the sum of the
    coefficients' squares."""
    from numpy.polynomial import legendre

    s = np.arange(k + 1) / k
    basis = np.stack([np.sqrt(2 * a + 1) * legendre.legval(2 * s - 1, np.eye(terms)[a]) for a in range(terms)],
                     axis=1)
    return np.linalg.pinv(basis)


def mean_square_step(a: np.ndarray, b: np.ndarray, ts: float) -> np.ndarray:
    """``Psi(T / K)`` (E, n + m, n + m) of the stacks ``a``, ``b``, K = :data:`MEAN_SQUARE_SAMPLES`:
    the step of :func:`mean_square_rows` (and, squared, of :func:`zoh_many`)."""
    return _held_input_exp(a, b, ts / MEAN_SQUARE_SAMPLES)


def mean_square_rows(step: np.ndarray, h: np.ndarray) -> np.ndarray:
    """The factors ``C`` (E, n + m, o * G) of the hold mean squares of the records ``h`` (E, o,
    n + m) (rows on ``[z; u]``) of held-input systems whose :func:`mean_square_step` is
    ``step``: the mean square over a hold of record i from ``x = [z; u]`` at the hold's start
    is ``sum_g (x C[:, i G + g])^2``, G = :data:`MEAN_SQUARE_TERMS` (see the module notes).

    ``h Psi(j T / K)`` at K + 1 points (row-vector products with the step), fitted by
    :func:`legendre_fit`."""
    k = MEAN_SQUARE_SAMPLES
    samples = np.empty((k + 1,) + h.shape)
    samples[0] = h
    for j in range(1, k + 1):
        samples[j] = samples[j - 1] @ step
    coef = np.tensordot(legendre_fit(k, MEAN_SQUARE_TERMS), samples, axes=(1, 0))  # (G, E, o, N)
    return np.ascontiguousarray(coef.transpose(1, 3, 2, 0)).reshape(h.shape[0], h.shape[2], -1)


@functools.lru_cache(maxsize=8)
def romberg_weights(k: int) -> np.ndarray:
    """Weights (k + 1,) of Romberg's rule on k + 1 equally spaced points over [0, 1]
    (k a power of two): trapezoid sums on 1, 2, 4 .. k intervals, Richardson-extrapolated
    to order ``h^(2 log2 k + 2)``; they sum to 1.

    >>> romberg_weights(2).tolist()  # Simpson's rule
    [0.16666666666666666, 0.6666666666666666, 0.16666666666666666]
    """
    levels = int(round(np.log2(k)))
    table = []
    for lv in range(levels + 1):
        step = k >> lv  # every step-th point: 2**lv intervals
        w = np.zeros(k + 1)
        w[::step] = 1.0
        w[0] = w[-1] = 0.5
        table.append(w / (2 ** lv))
    for col in range(1, levels + 1):
        table = [(4 ** col * table[i + 1] - table[i]) / (4 ** col - 1) for i in range(len(table) - 1)]
    return table[0]


def log_scale(s_edge: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore"):
        return np.where(s_edge > 0, np.log(np.maximum(s_edge, 1e-300)), -np.inf)


def coefficient_blocks(masses, stage, fairing_on, res_on, raw_m, raw_a, ln_m, ln_a, ts, tol, scale_tol,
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


def span_end_s(vehicle: Vehicle, k1: int) -> float:
    """How far to fly for a span ending at hold ``k1``: one hold more, within the flight."""
    ts = vehicle.environment.sample_time_s
    return float(min(k1 * ts + ts, np.nextafter(vehicle.end_s, 0)))


@functools.lru_cache(maxsize=8)
def span_flight(vehicle: Vehicle, k0: int, k1: int) -> tuple[Flight, FlightSamples]:
    """The flight for the holds ``k0 .. k1`` and its samples there, computed once per
    session (they depend on the vehicle alone; every run on the span shares them)."""
    flight = _flight_to(vehicle, span_end_s(vehicle, k1))
    return flight, flight_samples(flight, k0 * vehicle.environment.sample_time_s, k1 - k0)


@functools.lru_cache(maxsize=8)
def _flight_to(vehicle: Vehicle, t_end: float) -> Flight:
    return fly(vehicle, t_end=t_end)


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


class Transitions:
    """Exact held-input transitions of the closed loop at one instant (one side of an event)."""

    def __init__(self, mats: dict, transition: tuple, ts: float, make_saturated=None, points: int = 1,
                 ms_rows: list | None = None):
        """``transition``: ``zoh(A, B, ts)`` of ``mats``; ``make_saturated``: a callable
        returning the matrices with the ``_sat`` entries, called only if a hold of a block
        that ends here reaches the force limit (None: no limit); ``points``: the records'
        points per hold (more than one: the saturated hold's :func:`node_transitions` too);
        ``ms_rows``: the record rows whose hold mean squares are integrated (the saturated
        hold's :func:`mean_square_rows` too)."""
        self.ts, self.points, self.ms_rows = ts, points, ms_rows
        self.phi, self.gam, self.phi_h, self.gam_h = transition
        self.cr, self.dr, self.lz, self.lu = mats["Cr"], mats["Dr"], mats["Lz"], mats["Lu"]
        self._make_saturated = make_saturated
        self.has_saturation = False

    def ensure_saturation(self) -> None:
        """Build the saturated-hold transitions (the force held as an input) if not yet."""
        if not self.has_saturation:
            mats = self._make_saturated()
            if "phi_s" in mats:  # a sampled loop gives its hold maps (lvctrl.sim.sampled)
                self.phi_s, self.gam_s, self.phi_hs, self.gam_hs = (mats[k] for k in ("phi_s", "gam_s", "phi_hs",
                                                                                      "gam_hs"))
            else:
                self.phi_s, self.gam_s, self.phi_hs, self.gam_hs = zoh(mats["A_sat"], mats["B_sat"], self.ts)
            self.cr_s, self.dr_s = mats["Cr_sat"], mats["Dr_sat"]
            #: the plant outputs' rows ``y = Yz z + Yu u + Ya f`` (what a law stepped per hold reads)
            self.y_rows = tuple(mats.get(k) for k in ("Yz", "Yu", "Ya"))
            if self.points > 1:
                self.psi_s = node_transitions(mats["A_sat"][None], mats["B_sat"][None], self.ts, self.points)[0]
                self.h_s = np.hstack([self.cr_s, self.dr_s])
            if "ms_s" in mats:  # a digital controller's loop gives its own
                self.ms_s = mats["ms_s"]
            elif self.ms_rows:
                h_s = np.hstack([self.cr_s, self.dr_s])[self.ms_rows]
                self.ms_s = mean_square_rows(mean_square_step(mats["A_sat"][None], mats["B_sat"][None], self.ts),
                                             h_s[None])[0]
            self.has_saturation = True


def advance_block(pk: np.ndarray, left: "Transitions", end: "Transitions", w: np.ndarray,
                  sg: np.ndarray, x: np.ndarray, z: np.ndarray, limits: np.ndarray | None,
                  actuator_col: int, rec: np.ndarray, sat: np.ndarray,
                  starts: np.ndarray | None = None, msc: np.ndarray = None,
                  mean_square: np.ndarray | None = None, *, npos: int) -> tuple[np.ndarray, np.ndarray]:
    """Advance one coefficient block for every seed and record its mid-hold samples.

    The transitions are interpolated linearly between the block's ends
    (``left``, ``end``; second order in the block length), whose constants ``pk``
    (:func:`lvctrl.sim.kernels.pack`, made for every block at once by
    :meth:`Edges.packs`) the compiled recursion reads.  With ``limits`` (one per seed and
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
    start and its change to the end (:meth:`Edges.ms_packs`), ``mean_square`` (N, holds, o) each hold's
    continuous-time mean squares.  Returns ``z`` (N, n), the states at the block's end, and
    ``head`` (N, holds), the largest of the first ``npos`` states (the reduced positions) at
    each hold's start, NaN when not finite.
    """
    seeds, length = w.shape[0], w.shape[1]
    n = z.shape[1]
    z0 = np.array(z, dtype=float)
    ua = np.empty((seeds, length))
    head = np.empty((seeds, length))
    if msc is None:
        msc, mean_square = _NO_SQUARES, _NO_STATES
    z = run_free_rec(pk, z0.copy(), w, sg, x, rec, ua, head, _NO_STATES if starts is None else starts, msc,
                     mean_square, npos)
    if limits is None:
        return z, head
    # the unlimited path's mid-hold forces: if none comes near its limit, the limited
    # recursion would take this very path (its arithmetic is the same), so keep it;
    # otherwise run the limiter over the block from its start
    near = np.any(np.abs(ua) > np.asarray(limits) * (1.0 - 1e-9), axis=1)
    if np.any(near):
        left.ensure_saturation()
        end.ensure_saturation()
    lam = (np.arange(length) + 0.5) / length  # where each hold sits in the block
    for s in np.nonzero(near)[0]:
        zs = np.empty((length, n))
        z[s] = run_limited(pk, z0[s].copy(), zs, w[s], sg, x, np.ascontiguousarray(limits[s], dtype=float),
                           left.phi_s, left.gam_s, end.phi_s, end.gam_s, rec[s], sat[s], msc,
                           mean_square[s] if msc.shape[2] else _NO_ROWS)
        if starts is not None:
            starts[s] = zs
        head[s] = np.max(np.abs(zs[:, :npos]), axis=1)
        js = np.nonzero(sat[s])[0]
        if js.size:  # the saturated holds: the limit held as an input
            ua_s = np.copysign(limits[s, js], rec[s, js, actuator_col])
            u5 = np.column_stack([w[s, js] * sg[js], x[js], ua_s])
            a0, a1 = (1 - lam[js])[:, None], lam[js][:, None]
            zms = a0 * (zs[js] @ left.phi_hs.T + u5 @ left.gam_hs.T) \
                + a1 * (zs[js] @ end.phi_hs.T + u5 @ end.gam_hs.T)
            rec[s, js] = a0 * (zms @ left.cr_s.T + u5 @ left.dr_s.T) \
                + a1 * (zms @ end.cr_s.T + u5 @ end.dr_s.T)
            if msc.shape[2]:  # the mean squares of the loop with the limit held
                x5 = np.column_stack([zs[js], u5])
                v = a0 * (x5 @ left.ms_s) + a1 * (x5 @ end.ms_s)
                mean_square[s, js] = np.sum(v.reshape(js.size, mean_square.shape[2], -1) ** 2, axis=2)
    return z, head


@dataclass(frozen=True, eq=False)
class Schedule:
    """The noise inputs' gains and the coefficient blocks of one span (axial and lateral)."""

    raw_m: np.ndarray        # (n,) bool: the motor scale is zero (a coast)
    raw_a: np.ndarray
    noise_gain: np.ndarray   # (n, 2): the held noise input per unit draw, sqrt(Cov/Ts) s (raw: s = 1)
    starts: list
    ends: list
    steps: list              # per block: it starts at a mass step
    switches: frozenset = frozenset()  # samples where a held gain schedule switches

    def event_after(self, bi: int, fs: FlightSamples) -> bool:
        """Does block ``bi`` end at an event (mass step, burn or coast switch, a gain
        schedule's switch)?"""
        e = self.ends[bi]
        return bool(self.steps[bi + 1] or fs.res_on[e] != fs.res_on[e - 1]
                    or self.raw_m[e] != self.raw_m[e - 1] or self.raw_a[e] != self.raw_a[e - 1]
                    or e in self.switches)

    def block_edges(self, fs: FlightSamples) -> tuple[list, list]:
        """``(lefts, ends)``: each block's two ends ``(k, side)``, known before a run: a block
        ends inside its last hold and starts from the previous one's end unless an event
        lies on that edge."""
        ends = [(e, -1) for e in self.ends]
        lefts = [(0, +1)] + [(self.starts[bi], +1) if self.event_after(bi - 1, fs) else ends[bi - 1]
                             for bi in range(1, len(self.starts))]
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
                                       ln_m, ln_a, ts, refresh_tol, scale_tol,
                                       max(1, int(round(max_block_s / ts))), kinks)
    return tuple(starts), tuple(steps)  # shared: not to be changed


def schedule(flight: Flight, fs: FlightSamples, t0: float, *,
              refresh_tol: float, scale_tol: float, max_block_s: float,
              controller_changes: tuple = ((), ())) -> Schedule:
    """The held noise's gains (a draw ``w`` is held as ``sqrt(Cov/Ts) w`` times the
    channel's scale), and the blocks (see
    :func:`coefficient_blocks`); the ascent's breakpoints start blocks too, so that no block
    interpolates across a kink in thrust or flight path, and so do a gain schedule's
    ``controller_changes`` (kinks, switches; s, on the hold grid: a switch is an event)."""
    env = flight.vehicle.environment
    ts = env.sample_time_s
    n = fs.mid.size
    idx = []
    for times in controller_changes:
        ks = set()
        for t in times:
            k = int(round((t - t0) / ts))
            if abs(t0 + k * ts - t) > 1e-9:
                raise ValueError(f"schedule t_s: got {t:g} s; allowed: instants on the {ts:g} s hold grid")
            if 0 < k < n:
                ks.add(k)
        idx.append(ks)
    raw_m, raw_a = fs.s_m <= 0.0, fs.s_a <= 0.0
    scale = np.sqrt(np.array([env.motor_covariance, env.aero_covariance]) / ts)
    gain = np.column_stack([np.where(raw_m, 1.0, fs.s_m), np.where(raw_a, 1.0, fs.s_a)])
    starts, steps = _blocks_of(flight, fs, t0, float(refresh_tol), float(scale_tol), float(max_block_s),
                               tuple(sorted(idx[0] | idx[1])))
    return Schedule(raw_m=raw_m, raw_a=raw_a, noise_gain=scale * gain, starts=list(starts),
                    ends=list(starts[1:]) + [n], steps=list(steps), switches=frozenset(idx[1]))


def run_blocks(sched: Schedule, fs: FlightSamples, edges: "Edges", draws: np.ndarray, extra: np.ndarray,
               z: np.ndarray, rec: np.ndarray, sat: np.ndarray, *, limits: np.ndarray | None, actuator_col: int,
               bound: float, filters: tuple[slice, slice], remap, nodes: np.ndarray | None = None,
               mean_square: np.ndarray | None = None, npos: int, node_start: int = 0) -> list:
    """Advance a span block by block, every seed through the same transitions.

    ``edges`` (:class:`Edges`) holds the transitions at edge k from inside hold k (side +1)
    or k - 1 (side -1) and their coefficients; a block starts from the previous one's
    end unless an event lies on that edge.  At a mass step ``remap(e, coefficients_before,
    coefficients_after, z)`` maps the structure's states of one seed in place; the scaled
    filters keep their unscaled state across a jump of the scale.  ``draws`` (N, holds,
    2) the noise draws (held as ``sched.noise_gain`` times them), ``extra`` (holds, q) the
    held inputs every seed shares, ``z`` (N, n), ``rec`` (N, holds, rows), ``sat`` (N, holds), ``limits`` (N,
    holds) or None; ``nodes`` (N, holds', K + 1, rows) with several points per hold
    (:meth:`Edges.node_rows`) of the holds from ``node_start`` on; ``mean_square`` (N, holds, o)
    the hold mean squares of the edges' ``ms_rows`` (if they have them).  Fills ``rec``, ``sat`` (and ``nodes``,
    ``mean_square``); returns, per seed, (samples done, the
    time the first of the state's first ``npos`` entries (the reduced positions) left
    ``bound`` or became non-finite, or None).  A seed that diverges stops there; the others go on.
    """
    seeds, n = draws.shape[0], draws.shape[1]
    out = [(n, None)] * seeds
    active = np.arange(seeds)
    lefts, ends = sched.block_edges(fs)
    with np.errstate(over="ignore", invalid="ignore"):
        packs, ms_packs = edges.block_constants(lefts, ends, limits is not None)
    for bi, (b, e) in enumerate(zip(sched.starts, sched.ends)):
        left, end = edges.transitions(*lefts[bi]), edges.transitions(*ends[bi])
        every = active.size == seeds  # then views, written in place; else copies, put back
        sel = slice(None) if every else active
        rec_b = rec[:, b:e] if every else np.empty((active.size, e - b, rec.shape[2]))
        sat_b = sat[:, b:e] if every else np.zeros((active.size, e - b), dtype=bool)
        ms_b = None if ms_packs is None else mean_square[:, b:e] if every else \
            np.empty((active.size, e - b, mean_square.shape[2]))
        lo, hi = (b, b) if nodes is None else (max(b, node_start), min(e, node_start + nodes.shape[1]))
        starts = np.empty((active.size, e - b, z.shape[1])) if hi > lo else None
        z_new, head = advance_block(packs[bi], left, end, draws[sel, b:e], sched.noise_gain[b:e],
                                    extra[b:e], z[sel], None if limits is None else limits[sel, b:e],
                                    actuator_col, rec_b, sat_b, starts,
                                    None if ms_packs is None else ms_packs[bi], ms_b, npos=npos)
        if not every:
            rec[active, b:e], sat[active, b:e] = rec_b, sat_b
            if ms_b is not None:
                mean_square[active, b:e] = ms_b
        if starts is not None:
            block = _block_nodes(edges, lefts[bi], ends[bi], left, end, starts,
                                 draws[sel, b:e] * sched.noise_gain[b:e], extra[b:e], sat_b,
                                 None if limits is None else limits[sel, b:e], rec_b[..., actuator_col])
            nodes[sel, lo - node_start:hi - node_start] = block[:, lo - b:hi - b]
        z[sel] = z_new
        bad = ~(head <= bound)  # also NaN
        stopped = np.any(bad, axis=1) | ~np.all(np.isfinite(z_new), axis=1)
        for i in np.nonzero(stopped)[0]:
            # the hold that left the bound (ended outside it) is not kept: the records stop
            # before it, at the last hold that ended inside the bound
            j = int(np.argmax(bad[i])) if np.any(bad[i]) else e - b
            out[active[i]] = (max(b + j - 1, 0), float(fs.edges[b + j]))
        active = active[~stopped]
        if e == n or active.size == 0:
            break
        if not sched.event_after(bi, fs):
            continue
        if sched.steps[bi + 1]:
            before, after = edges.coefs[ends[bi]], edges.coefs[lefts[bi + 1]]
            for s in active:
                remap(e, before, after, z[s])  # z[s]: a view, mapped in place
        sched.carry_filters(z, e, fs, filters)
    return out


def _block_nodes(edges: "Edges", left_key, end_key, left: Transitions, end: Transitions, starts: np.ndarray,
                 noise: np.ndarray, extra: np.ndarray, sat: np.ndarray, limits, force: np.ndarray) -> np.ndarray:
    """A block's records at K + 1 points of each hold (N, holds, K + 1, rows) from the states
    at the holds' starts: the free loop's rows (:meth:`Edges.node_rows`), and in a
    saturated hold the same with the limit held as the last input."""
    seeds, length = starts.shape[:2]
    lam = (np.arange(length) + 0.5) / length
    w0, w1 = (1 - lam)[None, :, None], lam[None, :, None]
    u = np.concatenate([noise, np.broadcast_to(extra, (seeds,) + extra.shape)], axis=2)
    x = np.concatenate([starts, u], axis=2)
    q_ll, q_x, q_ee = edges.node_rows(left_key, end_key)
    y = w0 * w0 * (x @ q_ll) + w0 * w1 * (x @ q_x) + w1 * w1 * (x @ q_ee)
    y = y.reshape(seeds, length, edges.points + 1, -1)
    held = np.nonzero(sat)
    qs = _quadratic_rows(left.h_s, end.h_s, left.psi_s, end.psi_s) if held[0].size else None
    for s, j in zip(*held):
        x5 = np.append(x[s, j], np.copysign(limits[s, j], force[s, j]))
        a, b = 1 - lam[j], lam[j]
        y[s, j] = (a * a * (x5 @ qs[0]) + a * b * (x5 @ qs[1]) + b * b * (x5 @ qs[2])).reshape(
            edges.points + 1, -1)
    return y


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


def simulate(model: VibrationModel, flight: Flight, draws: np.ndarray, t0: float, *,
             samples: FlightSamples | None = None, limits: np.ndarray | None = None,
             refresh_tol: float = 1e-2, max_block_s: float = 1.0, scale_tol: float = 1e-2,
             on_divergence: str = "stop") -> SimulationRecord:
    """Run ``model`` over ``len(draws)`` holds from ``t0`` (s); see the module notes.

    Parameters
    ----------
    model : VibrationModel
        The closed loop of one axis (axial or lateral).
    flight : Flight
    draws : ndarray, shape (n, 2)
        Standard-normal noise draws, one row per hold.
    t0 : float
        Start, s, on the hold grid.
    samples : FlightSamples, optional
        The flight on this span's grid (computed if not given; share it between runs).
    limits : ndarray, shape (n,), optional
        The sampled limiter's force limit in each hold, N; None: no limit.
    refresh_tol, max_block_s, scale_tol : float
        When the frozen coefficients are refreshed (:func:`coefficient_blocks`).
    on_divergence : {"stop", "raise"}
        A run whose first four states leave ``model.divergence_bound`` stops there
        (``diverged_at_s`` set) or raises :class:`DivergenceError`.
    """
    draws = np.asarray(draws, dtype=float)
    return simulate_many(model, flight, draws[None], t0, samples=samples,
                         limits=None if limits is None else np.asarray(limits, dtype=float)[None],
                         refresh_tol=refresh_tol, max_block_s=max_block_s, scale_tol=scale_tol,
                         on_divergence=on_divergence)[0]


def memory_budget_bytes() -> float:
    """What one run's transitions may take: half the machine's memory (8 GB where it is not
    known)."""
    import os

    try:
        return 0.5 * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return 8e9


def check_edge_memory(n: int, m: int, rows: int, edges: int, points: int = 1, name: str = "") -> None:
    """A ``ValueError`` (before anything is computed) if the transitions and block constants of a
    loop of ``n`` states, ``m`` held inputs and ``rows`` records at ``edges`` block edges would
    not fit in :func:`memory_budget_bytes` (an N-DoF chain of hundreds of masses): per edge its
    matrix, transitions and exponential's stack (about 6 (n + m)^2 numbers), its record rows'
    polynomials (3 (n + m) rows per point) and its mean-square factors (8 per record)."""
    per_edge = 8.0 * (6 * (n + m) ** 2 + 3 * (n + m) * rows * max(points, 1) + 8 * (n + m) * rows)
    need, have = per_edge * edges, memory_budget_bytes()
    if need > have:
        n_max = int(np.sqrt(have / (8.0 * 17 * edges)))
        raise ValueError(f"design {name!r}: got a loop of {n} states, whose transitions at {edges} block edges take "
                         f"about {need / 1e9:.3g} GB; allowed: about {have / 1e9:.3g} GB here (a loop of at most about "
                         f"{n_max} states: an N-DoF chain of at most about {max(n_max - 12, 2) // 2} masses)")


def _check_options(refresh_tol: float, max_block_s: float, scale_tol: float, on_divergence: str) -> None:
    """The engine's options checked, or a ``ValueError`` naming the one that is not allowed."""
    for name, value in (("refresh_tol", refresh_tol), ("max_block_s", max_block_s),
                        ("scale_tol", scale_tol)):
        check_positive(name, value)
    if on_divergence not in ("stop", "raise"):
        raise ValueError(f"on_divergence: got {on_divergence!r}; allowed: 'stop', 'raise'")


def _integrated(mean_squares, names: tuple, kept: str = "") -> tuple:
    """The records of ``names`` whose hold mean squares ``mean_squares`` asks for, in
    ``names``' order, or a ``ValueError`` naming the first that is not among them."""
    asked = set(mean_squares)
    unknown = sorted(asked - set(names))
    if unknown:
        raise ValueError(f"mean_squares: got {unknown[0]!r}; allowed: {kept}{', '.join(names)}")
    return tuple(r for r in names if r in asked)


def simulate_many(model: VibrationModel, flight: Flight, draws: np.ndarray, t0: float, *,
                  samples: FlightSamples | None = None, limits: np.ndarray | None = None,
                  refresh_tol: float = 1e-2, max_block_s: float = 1.0, scale_tol: float = 1e-2,
                  on_divergence: str = "stop", records: tuple | None = None,
                  points_per_hold: int = 1, mean_squares: tuple = (), cache_key=None,
                  node_range: tuple | None = None) -> list[SimulationRecord]:
    """:func:`simulate` of N noise realisations at once: ``draws`` (N, n, 2).

    ``points_per_hold`` (K, a power of two; default 1, the middle of each hold): each
    record also at K + 1 points of every hold, ``j T / K`` (``SimulationRecord.nodes``,
    ``.fine`` at K times the hold rate, ``.mean_square`` of a record not integrated the
    continuous-time mean square over each hold by Romberg's rule).

    ``cache_key``: a hashable naming the model (e.g. its design and axis): the edges'
    transitions and the blocks' constants, which do not depend on the noise, are kept for
    the session (:data:`EDGE_CACHE_SIZE` sets) and reused by a later run of the same key on
    the same ``samples`` (another seed).

    ``mean_squares``: the record names whose continuous-time mean square over every hold
    is integrated exactly (``SimulationRecord.hold_mean_square``; see the module notes),
    whatever K.  A digital controller faster than the hold (:mod:`lvctrl.sim.sampled`) has
    no such integral here: its records' mean squares are the samples'.

    ``node_range``: ``(k_a, k_b)``, the holds whose records at ``points_per_hold`` points are
    kept (``SimulationRecord.window``; a shock spectrum's window): only those holds' nodes are
    computed and the records' RMS stay the exact hold integrals' (None: every hold's).

    ``records``: the record names to keep (default all of ``model.record_names``;
    ``actuator_n`` is always kept, the limiter needs it): a study that only wants a few
    metrics of many flights records only what they are made of.

    The flight, the coefficient blocks and every transition are shared (computed once);
    the state is advanced seed by seed through them; each seed has its own limiter
    (``limits`` (N, n) or (n,)) and its own divergence.  Each record equals the one
    :func:`simulate` gives for that seed alone.
    """
    _check_options(refresh_tol, max_block_s, scale_tol, on_divergence)
    points = check_points_per_hold(points_per_hold)
    if points > 1 and hasattr(model, "hold_transitions"):
        raise ValueError(f"points_per_hold: got {points} with a digital controller; allowed: 1 (its records "
                         "at several points per hold are not built)")
    draws = np.asarray(draws, dtype=float)
    if draws.ndim != 3 or draws.shape[2] != 2:
        raise ValueError(f"draws: got shape {draws.shape}; allowed: (seeds, holds, 2)")
    veh = flight.vehicle
    ts = veh.environment.sample_time_s
    seeds, n = draws.shape[0], draws.shape[1]
    fs = samples if samples is not None else flight_samples(flight, t0, n)
    sched = schedule(flight, fs, t0, refresh_tol=refresh_tol, scale_tol=scale_tol,
                     max_block_s=max_block_s, controller_changes=model.controller_changes())
    extra = np.ascontiguousarray(model.extra_inputs(fs.mid, fs.thrust, fs.drag), dtype=float)
    saturation = limits is not None
    if saturation:
        limits = np.broadcast_to(np.asarray(limits, dtype=float), (seeds, n)) if np.ndim(limits) <= 2 \
            and np.shape(limits)[-1] == n else np.asarray(limits, dtype=float)
        if limits.shape != (seeds, n) or np.any(limits < 0) or not np.all(np.isfinite(limits)):
            raise ValueError(f"limits: got shape {np.shape(limits)}; allowed: {n} finite values >= 0 N "
                             "(one per hold)")
    names = tuple(model.record_names)
    if records is not None:
        unknown = sorted(set(records) - set(names))
        if unknown:
            raise ValueError(f"records: got {unknown[0]!r}; allowed: {', '.join(names)}")
        keep = set(records) | {"actuator_n"}
        names = tuple(r for r in names if r in keep)
    rows = [model.record_names.index(r) for r in names]
    ms_names = _integrated(mean_squares, names, "the records kept, ")
    key = None if cache_key is None or samples is None else (
        cache_key, float(t0), n, float(refresh_tol), float(scale_tol), float(max_block_s), saturation, names,
        ms_names, points)
    try:
        hit = _EDGE_CACHE.get(key) if key is not None else None
    except TypeError:  # an unhashable key (a controller given as arrays): not kept
        hit, key = None, None
    if hit is not None and hit[0] is fs:
        _EDGE_CACHE.move_to_end(key)
        edges = hit[1]
    else:
        check_edge_memory(model.n, 2 + extra.shape[1], len(names), len(sched.starts) + 16, points,
                          model.design.name)
        with np.errstate(over="ignore", invalid="ignore"):  # a loop that overflows diverges at once
            edges = _edge_transitions(model, fs, sched, veh, n, ts, saturation, rows, points,
                                      [names.index(r) for r in ms_names])
        if key is not None:
            _EDGE_CACHE[key] = (fs, edges)  # fs kept alive: its identity is part of the key
            while len(_EDGE_CACHE) > EDGE_CACHE_SIZE:
                _EDGE_CACHE.popitem(last=False)
    # the records integrated (not a digital controller's, not one zero all through)
    ms_names = () if edges.ms is None else tuple(names[i] for i in edges.ms_rows)
    hms = np.empty((seeds, n, len(ms_names))) if ms_names else None
    rec = np.empty((seeds, n, len(names)))
    sat = np.zeros((seeds, n), dtype=bool)
    k_a, k_b = (0, n) if node_range is None else (max(0, int(node_range[0])), min(n, int(node_range[1])))
    if points > 1 and k_b <= k_a:
        raise ValueError(f"node_range: got {node_range!r}; allowed: holds k_a < k_b within 0 .. {n}")
    nodes = np.empty((seeds, k_b - k_a, points + 1, len(names))) if points > 1 else None
    z = model.initial_state(flight, t0)
    if fs.res_on[0]:
        z[model.idx["res"]] = model.resonant_state(t0)
    z = np.tile(z, (seeds, 1))
    with np.errstate(over="ignore", invalid="ignore"):  # a diverging seed is cut where it diverged
        results = run_blocks(
            sched, fs, edges, draws, extra, z, rec, sat, limits=limits,
            actuator_col=names.index("actuator_n"), bound=model.divergence_bound,
            filters=(model.idx["fm"], model.idx["fa"]),
            remap=lambda e, before, after, zz: model.remap(zz, before, after), nodes=nodes, mean_square=hms,
            npos=model.n_plant // 2, node_start=k_a)
    frozen = edges.frozen()
    out = []
    for s, (done, diverged) in enumerate(results):
        what = None if diverged is None else f"{model.divergence_what} passed {model.divergence_bound:g}"
        done, diverged, what = first_unphysical_hold(
            rec[s, :done], None if hms is None else hms[s, :done], ms_names,
            None if limits is None else limits[s, :done], fs.edges, done, diverged, what)
        if diverged is not None and on_divergence == "raise":
            raise DivergenceError(model.design.name, diverged, what)
        out.append(SimulationRecord(t_s=fs.mid[:done], record=rec[s, :done], saturated=sat[s, :done],
                                    diverged_at_s=diverged, n_blocks=len(sched.starts), names=names,
                                    gust=model.gust, fairing_s=model.fairing_s,
                                    nodes=None if nodes is None else nodes[s, :max(done - k_a, 0)], node_start=k_a,
                                    hold_mean_square=None if hms is None else hms[s, :done],
                                    mean_square_names=ms_names, diverged_what=what, frozen=frozen))
    return out


#: A hold over which the actuator's RMS force is more than this many times its limit left the
#: sampled limiter's model: the force of a limited actuator cannot do that.
FORCE_BOUND_FACTOR = 2.0


def first_unphysical_hold(rec: np.ndarray, hms: np.ndarray | None, ms_names: tuple, limits: np.ndarray | None,
                          edges_s: np.ndarray, done: int, diverged: float | None, what: str | None):
    """``(done, diverged_at_s, what)`` of one seed's run with the holds it kept (``rec`` (done,
    rows), ``hms`` their mean squares of the records ``ms_names``) checked: the run is cut
    before the first hold whose record or mean square is not finite, or (with ``limits``, N per
    hold) over which the actuator's RMS force passes :data:`FORCE_BOUND_FACTOR` times its limit
    (the loop grows faster than the 400 Hz limiter holds it: what no limited actuator gives).
    ``done``, ``diverged``, ``what``: the engine's own verdict (the state bound), kept if earlier."""
    bad = ~np.all(np.isfinite(rec), axis=1)
    reason = np.where(bad, 1, 0)
    if hms is not None and hms.size:
        nonfinite = ~np.all(np.isfinite(hms), axis=1)
        reason = np.where(nonfinite & (reason == 0), 1, reason)
        bad |= nonfinite
        if limits is not None and "actuator_n" in ms_names:
            lim = np.asarray(limits, dtype=float)
            over = hms[:, ms_names.index("actuator_n")] > (FORCE_BOUND_FACTOR * lim) ** 2
            over &= lim > 0
            reason = np.where(over & (reason == 0), 2, reason)
            bad |= over
    if not np.any(bad):
        return done, diverged, what
    k = int(np.argmax(bad))
    what = ("a record became too large to represent (the loop grew without bound within a hold)"
            if reason[k] == 1 else
            f"the actuator's RMS force over a hold passed {FORCE_BOUND_FACTOR:g} times its limit: the loop "
            "grows faster than the 400 Hz limiter holds it (no limited actuator gives that force)")
    return k, float(edges_s[k]), what


def simulate_law(model: VibrationModel, flight: Flight, draws: np.ndarray, t0: float, law, *,
                 samples: FlightSamples | None = None, limits: np.ndarray | None = None,
                 refresh_tol: float = 1e-2, max_block_s: float = 1.0, scale_tol: float = 1e-2,
                 mean_squares: tuple = (), on_divergence: str = "stop", frozen_model=None) -> SimulationRecord:
    """Run ``model``'s open loop (built with ``controller=OPEN_LOOP``) closed by ``law``, a
    digital control law stepped once per hold in Python: any law, nonlinear or adaptive.

    At each hold's start the law reads the plant outputs ``y = Yz z + Yu u + Ya f`` (its
    ``sensor_index`` rows; the force ``f`` it is about to hold appears in ``y`` through an
    accelerometer's feed-through, a scalar loop ``law.force`` solves) and returns the
    force, held over the hold (clamped at ``limits``, N per hold, if given: a saturated
    hold), then advances its own state (``law.update``).  The plant moves over the hold
    exactly with the force held: the engine's transitions of the loop opened at the force
    (:meth:`Transitions.ensure_saturation`), interpolated across each block as the engine
    interpolates them, the records at mid-hold and the hold mean squares (``mean_squares``)
    the engine's own.  ``law`` has ``sensor_index``, ``initial_state()``,
    ``force(t, x, y0, ya, f_guess)`` (``y = y0 + ya f``) and ``update(t, x, y)``
    (:class:`lvctrl.sim.nonlinear.NonlinearLaw` adapts a python-control ``nlsys``).
    About 85 us of Python per hold (a 90 s flight in about 3 s; the law itself is called two or
    three times a hold when its sensor feels the force).
    """
    _check_options(refresh_tol, max_block_s, scale_tol, on_divergence)
    draws = np.asarray(draws, dtype=float)
    if draws.ndim != 2 or draws.shape[1] != 2:
        raise ValueError(f"draws: got shape {draws.shape}; allowed: (holds, 2)")
    veh = flight.vehicle
    ts = veh.environment.sample_time_s
    n = draws.shape[0]
    fs = samples if samples is not None else flight_samples(flight, t0, n)
    sched = schedule(flight, fs, t0, refresh_tol=refresh_tol, scale_tol=scale_tol, max_block_s=max_block_s)
    extra = np.ascontiguousarray(model.extra_inputs(fs.mid, fs.thrust, fs.drag), dtype=float)
    if limits is not None:
        limits = np.broadcast_to(np.asarray(limits, dtype=float), (n,))
    names = tuple(model.record_names)
    rows = list(range(len(names)))
    with np.errstate(over="ignore", invalid="ignore"):
        edges = _edge_transitions(model, fs, sched, veh, n, ts, True, rows, 1,
                                  [names.index(r) for r in _integrated(mean_squares, names)])
    ms_rows = edges.ms_rows or []
    sens = list(law.sensor_index)
    rec = np.empty((n, len(names)))
    sat = np.zeros(n, dtype=bool)
    hms = np.empty((n, len(ms_rows))) if ms_rows else None
    z = model.initial_state(flight, t0)
    if fs.res_on[0]:
        z[model.idx["res"]] = model.resonant_state(t0)
    n0 = z.size
    x = law.initial_state()
    with np.errstate(over="ignore", invalid="ignore"):  # a law that overflows diverges there
        f_prev, done, diverged = 0.0, n, None
        lefts, ends = sched.block_edges(fs)
        for bi, (b, e) in enumerate(zip(sched.starts, sched.ends)):
            ends_tr = [edges.transitions(*lefts[bi]), edges.transitions(*ends[bi])]
            for tr in ends_tr:
                tr.ensure_saturation()
            step = [np.hstack([tr.phi_s, tr.gam_s]) for tr in ends_tr]
            half = [np.hstack([tr.phi_hs, tr.gam_hs]) for tr in ends_tr]
            out = [(tr.cr_s, tr.dr_s) for tr in ends_tr]
            ys = [(tr.y_rows[0][sens][:, :n0], tr.y_rows[1][sens], tr.y_rows[2][sens]) for tr in ends_tr]
            facs = [tr.ms_s for tr in ends_tr] if ms_rows else None
            length = e - b
            for j in range(length):
                k = b + j
                a1 = (j + 0.5) / length
                a0 = 1.0 - a1
                u = np.concatenate([draws[k] * sched.noise_gain[k], extra[k]])
                y_z = a0 * ys[0][0] + a1 * ys[1][0]
                y0 = y_z @ z + (a0 * ys[0][1] + a1 * ys[1][1]) @ u
                ya = a0 * ys[0][2] + a1 * ys[1][2]
                t = float(fs.edges[k])
                f = float(law.force(t, x, y0, ya, f_prev))
                if limits is not None and abs(f) > limits[k]:
                    f, sat[k] = float(np.copysign(limits[k], f)), True
                x5 = np.concatenate([z, u, [f]])
                zms = a0 * (half[0] @ x5) + a1 * (half[1] @ x5)
                u5 = x5[n0:]
                rec[k] = a0 * (out[0][0] @ zms + out[0][1] @ u5) + a1 * (out[1][0] @ zms + out[1][1] @ u5)
                if facs is not None:
                    v = a0 * (x5 @ facs[0]) + a1 * (x5 @ facs[1])
                    hms[k] = np.sum(v.reshape(len(ms_rows), -1) ** 2, axis=1)
                z_new = a0 * (step[0] @ x5) + a1 * (step[1] @ x5)
                x = law.update(t, x, y0 + ya * f)
                f_prev = f
                if not (np.max(np.abs(z[:model.n_plant // 2])) <= model.divergence_bound):
                    # the hold before left the bound: the records stop before it
                    done, diverged = max(k - 1, 0), float(fs.edges[k])
                    break
                if not np.all(np.isfinite(z_new)):
                    done, diverged = k, float(fs.edges[k + 1])
                    break
                z = z_new
            if diverged is not None or e == n:
                break
            if not sched.event_after(bi, fs):
                continue
            if sched.steps[bi + 1]:
                model.remap(z, edges.coefs[ends[bi]], edges.coefs[lefts[bi + 1]])
            sched.carry_filters(z, e, fs, (model.idx["fm"], model.idx["fa"]))
    ms_names = tuple(names[i] for i in ms_rows)
    what = None if diverged is None else f"{model.divergence_what} passed {model.divergence_bound:g}"
    done, diverged, what = first_unphysical_hold(rec[:done], None if hms is None else hms[:done], ms_names,
                                                 None if limits is None else limits[:done], fs.edges, done,
                                                 diverged, what)
    if diverged is not None and on_divergence == "raise":
        raise DivergenceError(model.design.name, diverged, what)
    frozen = None
    if frozen_model is not None:  # the law's linearisation closing the same open loop, at every edge
        frozen = frozen_check(frozen_model, [edges.coefs[key] for key in edges.keys], ts)
    return SimulationRecord(t_s=fs.mid[:done], record=rec[:done], saturated=sat[:done], diverged_at_s=diverged,
                            n_blocks=len(sched.starts), names=names, gust=model.gust, fairing_s=model.fairing_s,
                            hold_mean_square=None if hms is None else hms[:done],
                            mean_square_names=ms_names, diverged_what=what, frozen=frozen)


def frozen_check(model, coefs: list, hold_s: float) -> FrozenCheck:
    """:class:`FrozenCheck` of ``model``'s loop at each of ``coefs``: a continuous loop's
    matrices, or a digital controller's (:class:`lvctrl.sim.sampled.SampledModel`) map over
    its period (several holds: ``period_holds``)."""
    t = np.round([c.t_s for c in coefs], 6)
    order = np.argsort(t, kind="stable")
    coefs = [coefs[i] for i in order]
    keep = model.loop_states()
    if hasattr(model, "period_map"):
        maps = np.array([model.period_map(c) for c in coefs])
        rates = frozen_rates(maps, keep, hold_s * model.period_holds)
    else:
        rates = frozen_rates(np.array([m["A"] for m in model.matrices_many(coefs, scaled=True)]), keep)
    return FrozenCheck(t[order], rates)


def _rows(mats: dict, rows: list) -> dict:
    """``mats`` with only the record rows ``rows`` kept."""
    out = dict(mats)
    for key in ("Cr", "Dr", "Cr_sat", "Dr_sat"):
        if key in out:
            out[key] = out[key][rows]
    return out


def _edge_transitions(model: VibrationModel, fs: FlightSamples, sched: Schedule, veh, n: int,
                      ts: float, saturation: bool, rows: list, points: int = 1, ms_rows: list | None = None):
    """The :class:`Edges` of :func:`run_blocks`: every edge's matrices and exact
    transitions computed at once (the block ends from inside, the starts after events);
    the saturated-hold ones only for blocks where a limit is reached."""
    eps = 1e-9
    end_m = float(np.nextafter(veh.end_s, 0))
    # masses at both sides of every block edge, in one vectorised call
    edge_idx = np.array(sorted(set(sched.starts) | {n}))
    t_sides = np.concatenate([fs.edges[edge_idx] + eps, fs.edges[edge_idx] - eps])
    m_sides = component_masses(np.clip(t_sides, 0.0, end_m), veh)
    m_arr, m_stage = m_sides.as_array(), m_sides.stage_index
    side_of = {}
    for i, k in enumerate(edge_idx):
        side_of[(int(k), +1)] = (m_arr[i], m_stage[i])
        side_of[(int(k), -1)] = (m_arr[i + len(edge_idx)], m_stage[i + len(edge_idx)])
    needed = [(0, +1)] + [(e, -1) for e in sched.ends]
    needed += [(e, +1) for bi, e in enumerate(sched.ends[:-1]) if sched.event_after(bi, fs)]
    coefs = {key: edge_coefficients(fs, sched, key[0], key[1], *side_of[(int(key[0]), key[1])],
                                    end_m, eps) for key in needed}
    sampled = hasattr(model, "hold_transitions")  # a digital controller (lvctrl.sim.sampled)
    keys = list(coefs)
    if sampled:
        listed, stacked = model.hold_transitions(list(coefs.values()), ts)
        mats = dict(zip(keys, (_rows(m, rows) for m in listed)))
    else:
        mats = dict(zip(keys, (_rows(m, rows) for m in model.matrices_many(list(coefs.values()),
                                                                              scaled=True))))
        a, b = np.array([mats[k]["A"] for k in keys]), np.array([mats[k]["B"] for k in keys])
        # the half-hold transitions are the squares of the mean squares' step: one exponential
        step = mean_square_step(a, b, ts)
        stacked = zoh_many(a, b, ts, step)

    def make_saturated(key, ms_kept=None):
        if sampled:
            out = _rows(model.saturated_transitions(coefs[key]), rows)
            if ms_kept:  # the sampled loop's own factors, on [xi; u; limit]
                out["ms_s"] = model.mean_square_factors(coefs[key], [rows[i] for i in ms_kept], held=True)
            return out
        return _rows(model.matrices(coefs[key], scaled=True, saturation=True), rows)

    def sampled_factors(ms_kept):
        """A digital controller's hold mean-square factors at every edge, or None where its
        loop does not give them (:meth:`lvctrl.sim.sampled.SampledModel.mean_square_factors`)."""
        got = [model.mean_square_factors(coefs[k], [rows[i] for i in ms_kept]) for k in keys]
        return None if any(g is None for g in got) else np.stack(got)

    edges = Edges(keys, coefs, mats, stacked, ts, make_saturated if saturation else None, points,
                  ms_rows, None if sampled else step, sampled_factors if sampled else None)
    if model.controller is not None:  # the frozen loop's stability at every edge (the passive structure is)
        edges.frozen_source = (stacked[0], model.loop_states(), ts) if sampled else (a, model.loop_states(), None)
    return edges


def _point_rows(h: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """(n + m, (K + 1) r): point j's rows ``(h psi_j)^T`` side by side, for rows ``h`` (r, n + m)
    and transitions ``psi`` (K + 1, n + m, n + m)."""
    return np.concatenate(list(np.swapaxes(h @ psi, 1, 2)), axis=1)


def _quadratic_rows(h_l, h_e, psi_l, psi_e, own_l=None, own_e=None):
    """``(Q_LL, Q_X, Q_EE)`` of a block's two ends (``own_*``: their :func:`_point_rows`, if
    known)."""
    own_l = _point_rows(h_l, psi_l) if own_l is None else own_l
    own_e = _point_rows(h_e, psi_e) if own_e is None else own_e
    return own_l, _point_rows(h_l, psi_e) + _point_rows(h_e, psi_l), own_e


class Edges:
    """The closed loop's exact transitions at every block edge of a span (each side of an
    event), stacked: ``phi``, ``gam``, ``phi_h``, ``gam_h`` (E, ...) in ``keys`` order, the
    record rows and force rows; ``coefs`` the coefficients of each key ``(k, side)``."""

    def __init__(self, keys: list, coefs: dict, mats: dict, stacked: tuple, ts: float, make_saturated,
                 points: int = 1, ms_rows: list | None = None, step: np.ndarray | None = None,
                 factors=None):
        """``ms_rows``: the record rows whose hold mean squares are integrated
        (:func:`mean_square_rows` of every edge from its ``step``, or ``factors(rows)`` (a
        digital controller's loop, stacked or None), ``ms``; None or empty: none)."""
        self.keys, self.coefs, self.ts, self.points = keys, coefs, ts, points
        self.index = {k: i for i, k in enumerate(keys)}
        self.phi, self.gam, self.phi_h, self.gam_h = stacked
        self.cr = np.stack([mats[k]["Cr"] for k in keys])
        self.dr = np.stack([mats[k]["Dr"] for k in keys])
        self.lz = np.stack([mats[k]["Lz"] for k in keys])
        self.lu = np.stack([mats[k]["Lu"] for k in keys])
        # a record that is zero at every edge (the baseline's force) needs no integral
        ms_rows = [i for i in (ms_rows or ()) if np.any(self.cr[:, i]) or np.any(self.dr[:, i])]
        self.ms_rows = ms_rows or None
        self._mats, self._make_saturated, self._trans = mats, make_saturated, {}
        if points > 1:  # the transitions to j T / K and the record rows on [z, u]
            self.psi = node_transitions(np.stack([mats[k]["A"] for k in keys]),
                                        np.stack([mats[k]["B"] for k in keys]), ts, points)
            self.h = np.concatenate([self.cr, self.dr], axis=2)
        if self.ms_rows is None:
            self.ms = None
        elif step is not None:
            self.ms = mean_square_rows(step, np.concatenate([self.cr, self.dr], axis=2)[:, self.ms_rows])
        else:
            self.ms = None if factors is None else factors(self.ms_rows)
            if self.ms is None:
                self.ms_rows = None
        self._own_rows: dict = {}
        self._constants: dict = {}
        #: (stacked loop matrices, the loop's own states, the hold for a digital loop's maps or
        #: None): what :meth:`frozen` checks; None for a loop without a controller
        self.frozen_source = None
        self._frozen = None

    def frozen(self) -> "FrozenCheck | None":
        """:class:`FrozenCheck` of the loop at every edge (computed once), or None without a
        controller."""
        if self._frozen is None and self.frozen_source is not None:
            mats, keep, hold_s = self.frozen_source
            t = np.round([self.coefs[k].t_s for k in self.keys], 6)  # the edge, not a side's epsilon
            order = np.argsort(t, kind="stable")
            self._frozen = FrozenCheck(t[order], frozen_rates(mats, keep, hold_s)[order])
        return self._frozen

    def transitions(self, k: int, side: int) -> Transitions:
        """The :class:`Transitions` at edge ``k`` from side ``side`` (for the limiter)."""
        key = (k, side)
        if key not in self._trans:
            i = self.index[key]
            make = (lambda: self._make_saturated(key, self.ms_rows)) if self._make_saturated else None
            self._trans[key] = Transitions(self._mats[key], (self.phi[i], self.gam[i], self.phi_h[i],
                                                              self.gam_h[i]), self.ts, make, self.points,
                                           self.ms_rows)
        return self._trans[key]

    def node_rows(self, left: tuple, end: tuple) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The three matrices (n + m, (K + 1) rows) of a block's records at its holds' K + 1
        points from ``[z, u]`` at each hold's start: ``w0^2 Q_LL + w0 w1 Q_X + w1^2 Q_EE``, the
        rows and the transitions to ``j T / K`` of the block's ends interpolated as the
        mid-hold record's are (:meth:`packs`)."""
        i, e = self.index[left], self.index[end]
        for j in (i, e):  # an end's own rows, shared by the blocks on either side of it
            if j not in self._own_rows:
                self._own_rows[j] = _point_rows(self.h[j], self.psi[j])
        return _quadratic_rows(self.h[i], self.h[e], self.psi[i], self.psi[e], self._own_rows[i],
                               self._own_rows[e])

    def block_constants(self, lefts: list, ends: list, limited: bool) -> tuple:
        """:meth:`packs` and :meth:`ms_packs` (None without mean squares) of the blocks,
        computed once per set of blocks (an Edges kept for another seed reuses them)."""
        key = (tuple(lefts), tuple(ends), bool(limited))
        if key not in self._constants:
            self._constants[key] = (self.packs(lefts, ends, limited),
                                    None if self.ms is None else self.ms_packs(lefts, ends))
        return self._constants[key]

    def packs(self, lefts: list, ends: list, limited: bool) -> np.ndarray:
        """The constants of every block (its ends ``lefts[b]``, ``ends[b]``), one
        :func:`lvctrl.sim.kernels.pack` row per block, computed for all blocks at once.

        The record rows at mid-hold interpolate the half-step transitions and the rows
        themselves: ``rec = w0^2 X P_LL + w0 w1 X P_X + w1^2 X P_EE + u (w0 D_L + w1 D_E)``,
        ``X = [z, u]``; the mid-hold force (with a limit) is ``lz Phi_h z + (Gamma_h^T lz +
        Lu) u``, interpolated the same way.
        """
        li = np.array([self.index[k] for k in lefts])
        ei = np.array([self.index[k] for k in ends])
        tr = lambda a: np.swapaxes(a, 1, 2)  # noqa: E731
        hl = np.concatenate([tr(self.phi_h[li]), tr(self.gam_h[li])], axis=1)  # [Phi_h; Gamma_h]^T
        he = np.concatenate([tr(self.phi_h[ei]), tr(self.gam_h[ei])], axis=1)
        cl, ce = tr(self.cr[li]), tr(self.cr[ei])
        b, n, m = li.size, self.phi.shape[1], self.gam.shape[2]
        if limited:
            lz0 = np.einsum("bi,bij->bj", self.lz[li], self.phi_h[li])
            lz1 = np.einsum("bi,bij->bj", self.lz[ei], self.phi_h[ei]) - lz0
            q0 = np.einsum("bij,bi->bj", self.gam_h[li], self.lz[li]) + self.lu[li]
            q1 = np.einsum("bij,bi->bj", self.gam_h[ei], self.lz[ei]) + self.lu[ei]
        else:
            lz0 = lz1 = np.zeros((b, n))
            q0 = q1 = np.zeros((b, m))
        # the record rows w0^2 P_LL + w0 w1 P_X + w1^2 P_EE (w0 = 1 - lam, w1 = lam) as
        # P0 + lam (P1 + lam P2), the inputs' w0 D_L + w1 D_E as D0 + lam dD: fewer products a hold
        p_ll, p_x, p_ee = hl @ cl, he @ cl + hl @ ce, he @ ce
        d_l, d_e = tr(self.dr[li]), tr(self.dr[ei])
        return pack(tr(self.phi[li]), tr(self.phi[ei] - self.phi[li]), tr(self.gam[li]),
                    tr(self.gam[ei] - self.gam[li]), p_ll, p_x - 2.0 * p_ll, p_ll - p_x + p_ee, d_l, d_e - d_l,
                    lz0, lz1, q0, q1)

    def ms_packs(self, lefts: list, ends: list) -> np.ndarray:
        """(blocks, 2, n + m, o G): each block's mean-square factors at its start and their
        change to its end (:func:`mean_square_rows`; the recursion interpolates them
        linearly, ``C_L + lam dC``)."""
        li = np.array([self.index[k] for k in lefts])
        ei = np.array([self.index[k] for k in ends])
        return np.ascontiguousarray(np.stack([self.ms[li], self.ms[ei] - self.ms[li]], axis=1))
