"""What the vibration models read from the flight on a span's hold grid: thrust, drag, masses
and force scales at the mid-holds and (one-sided) hold edges, the span's holds and its noise
draws.

>>> import lvctrl
>>> span_indices((20.0, 21.0), lvctrl.load_vehicle(), 1 / 400)
(8000, 8400)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from ...flight._ascent import Flight, loads_from_state
from ...flight._integrate import fly
from ...model._massprops import check_flight_time, component_masses
from ...model._vehicle import Vehicle
from .pages import ordinary_pages

__all__ = ["FlightSamples", "flight_samples", "span_flight", "span_end_s", "span_indices", "noise_draws", "seed_draws",
           "seeds_draws", "SEED_DRAWS_KEPT"]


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


def span_indices(span_s, veh: Vehicle, ts: float) -> tuple[int, int]:
    try:
        t0, t1 = (float(v) for v in span_s)
    except (TypeError, ValueError):
        raise InputError(f"span_s: got {span_s!r}; allowed: (start, end) in s") from None
    check_flight_time("span_s start", t0, veh)
    check_flight_time("span_s end", t1, veh)
    if t1 <= t0:
        raise InputError(f"span_s: got {span_s!r}; allowed: an end after the start")
    k0, k1 = int(round(t0 / ts)), int(round(t1 / ts))
    if abs(k0 * ts - t0) > 1e-9 or abs(k1 * ts - t1) > 1e-9:
        raise InputError(f"span_s: got {span_s!r}; allowed: times on the {ts:g} s noise sample grid")
    return k0, k1


#: the largest draw ``white_noise`` may hold: a standard normal passes 10 once in 10^23 draws,
#: so 1e6 is room for a deliberately scaled noise, not for a unit mistake (1e200 overflows the loop)
MAX_DRAW = 1e6


def noise_draws(k0: int, k1: int, seed, white_noise) -> np.ndarray:
    """The span's noise draws: from ``seed``, or ``white_noise`` checked.

    Parameters
    ----------
    k0, k1 : int
        The span's first and end holds.
    seed : int or numpy.random.Generator
        The seed (the draw of hold k the same whatever the span) or a generator drawn from.
    white_noise : array_like, shape (n_samples, 2), optional
        Draws given instead (at least the span's holds).

    Returns
    -------
    numpy.ndarray, shape (k1 - k0, 2)
        Standard-normal draws, motor and aero, one row per hold.
    """
    n = k1 - k0
    if white_noise is not None:
        if np.iscomplexobj(white_noise):
            raise InputError("white_noise: got complex values; allowed: real draws")
        w = np.asarray(white_noise, dtype=float)
        if w.ndim != 2 or w.shape[1] != 2 or w.shape[0] < n or not np.all(np.isfinite(w)):
            raise InputError(
                f"white_noise: got shape {w.shape}; allowed: finite with shape "
                f"(n_samples >= {n}, 2) for the span"
            )
        big = float(np.max(np.abs(w[:n]))) if n else 0.0
        if big > MAX_DRAW:
            raise InputError(f"white_noise: got a draw of {big:.3g}; allowed: unit-variance draws, |x| <= {MAX_DRAW:g} "
                             "(the environment's level is the vehicle file's [environment])")
        return w[:n]
    if isinstance(seed, np.random.Generator):
        rng = seed
        return rng.standard_normal((n, 2))
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"seed: got {seed!r}; allowed: an integer >= 0 or a numpy.random.Generator")
    rng = np.random.default_rng(seed)
    # the draw for sample k is the same whatever span it is simulated in
    return rng.standard_normal((k1, 2))[k0:]


#: how many seeds' draws :func:`seed_draws` keeps: a 100-seed comparison's (0.58 MB each over
#: 0-90 s, 74 MB for all), whose baseline, passive twin and design each fly the same seeds
SEED_DRAWS_KEPT = 128


@functools.lru_cache(maxsize=SEED_DRAWS_KEPT)
def seed_draws(k0: int, k1: int, seed: int) -> np.ndarray:
    """:func:`noise_draws` of the integer ``seed`` on samples ``k0 .. k1``, kept for the session
    (read-only, the :data:`SEED_DRAWS_KEPT` latest): a study or a search flies many designs on
    the same seeds (48 kept were fewer than a 2-worker comparison's 50-seed batches, so each
    batch drew its seeds anew for every design, 0.8-1.5 ms a seed)."""
    w = noise_draws(k0, k1, seed, None)  # checks the seed (a bool is refused there)
    w.setflags(write=False)
    return w


def seeds_draws(k0: int, k1: int, seeds) -> np.ndarray:
    """(N, k1 - k0, 2): the draws of each of ``seeds`` on samples ``k0 .. k1``, stacked (an
    integer seed's kept for the session, :func:`seed_draws`; a generator drawn from)."""
    draws = [seed_draws(k0, k1, s) if isinstance(s, (int, np.integer)) else noise_draws(k0, k1, s, None)
             for s in seeds]
    with ordinary_pages():  # a fresh array the recursion reads: no wait for a huge page
        return np.stack(draws)
