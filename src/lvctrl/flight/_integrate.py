"""The ascent integrated: :func:`fly` solves the gravity-turn equations of
:mod:`lvctrl.flight._ascent` stage by stage (``solve_ivp`` between the mass steps, dense output)
into a :class:`~lvctrl.flight._ascent.Flight`, and keeps each flight on disk
(``$LVCTRL_CACHE_DIR``), keyed by the vehicle and the code that decides it.

>>> f = fly(t_end=30.0)
>>> round(float(f.altitude_m(30.0)))    # m, the thesis's vehicle 30 s after lift-off
4133
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
import zipfile
from pathlib import Path

import numpy as np

from .._outputs import atomic_path
from .._validation import check_positive
from ..errors import InputError
from ..model._massprops import check_flight_time, component_masses
from ..model._vehicle import Vehicle, resolve_vehicle
from ._ascent import DenseSolution, Flight, breakpoints, pitch_rad

__all__ = ["fly", "check_liftoff", "clear_flight_cache"]


def check_liftoff(veh: Vehicle) -> None:
    """A vehicle whose thrust at lift-off does not exceed its weight never leaves the pad:
    a ``ValueError`` says so (the equations would fly it underground)."""
    m0 = float(component_masses(0.0, veh).total_kg)
    st = veh.stages[0]
    thrust = st.thrust_sl_n if st.ignition_s <= 0.0 < st.burnout_s else 0.0
    weight = m0 * veh.earth.g0_m_s2
    if not thrust > weight:
        raise InputError(
            f"{veh.source}: [stages[0]] thrust_sl_n: got a lift-off thrust of {thrust:.6g} N, not "
            f"more than the weight {weight:.6g} N ({m0:.6g} kg): the vehicle never leaves the "
            f"ground; allowed: {st.name} igniting at 0 s with thrust_sl_n > {weight:.6g} N")


def _rhs_factory(veh: Vehicle, vibes):
    earth, asc = veh.earth, veh.ascent
    r0, g0 = earth.radius_m, earth.g0_m_s2
    atm = veh.atmosphere
    c_d = asc.drag_coefficient_kg_m

    def rhs(t, y, stage, m0, t0, mdot):
        _, h, v, alpha = y
        ae = alpha - float(pitch_rad(t, veh))
        decay = np.exp(-atm.scale_per_m * h)
        rho, p = atm.rho0_kg_m3 * decay, atm.p0_pa * decay
        thrust = 0.0
        if stage is not None:
            thrust = stage.thrust_sl_n + (1.0 - p / atm.p0_pa) * stage.thrust_backpressure_n
            t_to = stage.burnout_s - stage.tailoff_s
            if t >= t_to:
                thrust *= np.exp(-(t - t_to))
        m = m0 - mdot * (t - t0)
        if vibes is not None:
            v = v + vibes.speed_offset(t)
        g = g0 * (r0 / (r0 + h)) ** 2
        sa, ca = np.sin(ae), np.cos(ae)
        vdot = (thrust - c_d * rho * v * v) / m - g * sa
        adot = 0.0 if t < asc.hold_until_s else -(g / v - v / (r0 + h)) * ca
        return [v * ca, v * sa, vdot, adot]

    return rhs


def fly(
    vehicle: Vehicle | str | None = None,
    *,
    t_end: float = 90.0,
    vibes=None,
    rtol: float = 1e-10,
    atol: float = 1e-8,
) -> "Flight":
    """Integrate the gravity-turn ascent from lift-off to ``t_end``.

    Parameters
    ----------
    vehicle : Vehicle or path, optional
        Defaults to the thesis vehicle.
    t_end : float
        End time, s, in (0, vehicle.end_s).  The default 90 s covers stage 1,
        staging at 81.5 s and the start of stage 2; the end of stage 4 burn is
        ``vehicle.stages[-1].burnout_s`` (704 s).
    vibes : optional
        An object with ``speed_offset(t)`` (m/s): the integral of the vibration
        forces over mass (see :func:`~lvctrl.flight._environment.couple`), added to V.
        None (default) flies without the "Vibes" input.
    rtol, atol : float
        DOP853 tolerances within each smooth segment.

    Returns
    -------
    Flight
    """
    veh = resolve_vehicle(vehicle)
    t_end = check_positive("t_end", t_end, "s")
    check_flight_time("t_end", t_end, veh)
    check_liftoff(veh)
    key = _cache_key(veh, t_end, rtol, atol) if vibes is None else None
    cached = _read_cached(key, veh)
    if cached is not None:
        return cached
    from scipy.integrate import solve_ivp

    asc = veh.ascent
    rhs = _rhs_factory(veh, vibes)
    pts = breakpoints(veh, t_end)
    y = np.array([0.0, 0.0, 0.0, asc.alpha0_rad])

    def impact(t, y, *args):
        return y[1] + 1.0  # 1 m below the pad: not the lift-off instant

    impact.terminal = True
    impact.direction = -1
    segments, nfev, impact_s = [], 0, None
    for t0, t1 in zip(pts[:-1], pts[1:]):
        m = component_masses(t0, veh)
        idx = int(m.stage_index)
        st = veh.stages[idx]
        burning = st.ignition_s <= t0 < st.burnout_s
        mdot = st.mass_flow_kg_s if burning else 0.0
        sol = solve_ivp(rhs, (t0, t1), y, method="DOP853", rtol=rtol, atol=atol,
                        dense_output=True, events=impact if t0 > asc.hold_until_s else None,
                        args=(st if burning else None, float(m.total_kg), t0, mdot))
        if not sol.success:
            raise RuntimeError(f"ascent integration failed in [{t0:g}, {t1:g}] s: {sol.message}")
        nfev += sol.nfev
        dense = DenseSolution.from_ode_solution(sol.sol)
        segments.append((t0, float(sol.t[-1]), sol.sol if dense is None else dense))
        y = sol.y[:, -1]
        if sol.status == 1:
            impact_s = float(sol.t[-1])
            break
    t_stop = segments[-1][1]
    flight = Flight(vehicle=veh, t_end_s=t_stop, segments=tuple(segments), vibes=vibes,
                    impact_s=impact_s, nfev=nfev)
    _write_cached(key, flight)
    return flight


#: the modules whose code decides a flight (their source is part of the cache key)
_FLIGHT_CODE = ("flight/_ascent.py", "flight/_integrate.py", "model/_massprops.py", "model/_vehicle.py")


def _cache_dir() -> Path | None:
    """Where flights are cached: ``$LVCTRL_CACHE_DIR`` (empty: nowhere), else
    ``$XDG_CACHE_HOME/lvctrl`` or ``~/.cache/lvctrl``."""
    env = os.environ.get("LVCTRL_CACHE_DIR")
    if env is not None:
        return Path(env) if env else None
    base = os.environ.get("XDG_CACHE_HOME")
    return (Path(base) if base else Path.home() / ".cache") / "lvctrl"


def clear_flight_cache() -> int:
    """Delete the flights kept in the user's cache (``_cache_dir``'s ``flight-*.npz``);
    the number of files deleted."""
    folder = _cache_dir()
    if folder is None or not folder.is_dir():
        return 0
    n = 0
    for path in folder.glob("flight-*.npz"):
        try:
            path.unlink()
            n += 1
        except FileNotFoundError:  # another process removed it first
            pass
    return n


def _cache_key(veh: Vehicle, t_end: float, rtol: float, atol: float) -> str:
    """A digest of everything a flight depends on: the vehicle (not where it was read
    from), ``t_end`` and the tolerances, the code of :data:`_FLIGHT_CODE`, numpy's and
    scipy's versions."""
    import scipy

    h = hashlib.sha256()
    h.update(repr((dataclasses.replace(veh, source=""), float(t_end), float(rtol), float(atol),
                   np.__version__, scipy.__version__)).encode())
    root = Path(__file__).resolve().parents[1]
    for name in _FLIGHT_CODE:
        h.update((root / name).read_bytes())
    return h.hexdigest()


def _read_cached(key: str | None, veh: Vehicle) -> Flight | None:
    """The cached flight of ``key``, or None (no cache, no file, or a file that is not a
    whole flight of this key: then it is computed again)."""
    folder = _cache_dir()
    if key is None or folder is None:
        return None
    path = folder / f"flight-{key[:32]}.npz"
    try:
        with np.load(path, allow_pickle=False) as data:
            if str(data["key"]) != key:
                return None
            bounds = data["bounds"]
            segments = tuple(
                (float(t0), float(t1), DenseSolution(*(data[f"{name}_{k}"] for name in
                                                       ("ts", "t_old", "h", "coeffs", "y_old"))))
                for k, (t0, t1) in enumerate(bounds))
            impact, mach1 = float(data["impact_s"]), float(data["mach1_s"])
            roots = {"mach1_s": None if np.isnan(mach1) else mach1, "max_q_s": float(data["max_q_s"])}
            return Flight(vehicle=veh, t_end_s=float(bounds[-1, 1]), segments=segments,
                          impact_s=None if np.isnan(impact) else impact, nfev=int(data["nfev"]),
                          _cache=roots)
    except (OSError, KeyError, ValueError, EOFError, IndexError, zipfile.BadZipFile):
        return None


def _write_cached(key: str | None, flight: Flight) -> None:
    """Save ``flight`` under ``key`` (atomically); a cache that cannot be written is
    skipped, the flight is returned all the same."""
    folder = _cache_dir()
    if key is None or folder is None or not all(isinstance(s[2], DenseSolution) for s in flight.segments):
        return
    try:  # the events' root searches, so that a cached flight needs no scipy.optimize either
        mach1 = flight.mach1_s()
    except ValueError:
        mach1 = np.nan
    arrays = {"key": np.array(key), "bounds": np.array([(s[0], s[1]) for s in flight.segments]),
              "impact_s": np.array(np.nan if flight.impact_s is None else flight.impact_s),
              "nfev": np.array(flight.nfev), "mach1_s": np.array(mach1),
              "max_q_s": np.array(flight.max_q_s())}
    for k, (_, _, d) in enumerate(flight.segments):
        arrays.update({f"ts_{k}": d.ts, f"t_old_{k}": d.t_old, f"h_{k}": d.h, f"coeffs_{k}": d.coeffs,
                       f"y_old_{k}": d.y_old})
    try:
        with atomic_path(folder / f"flight-{key[:32]}.npz") as tmp:
            np.savez(tmp, **arrays)
    except OSError:
        pass
