r"""Gravity-turn ascent of the launch vehicle's centre of mass (thesis 2.1.1, Eq. 1-8).

Equations
---------
States: range :math:`X`, altitude :math:`H`, speed :math:`V`, flight-path angle
:math:`\alpha` (from the local horizontal; :math:`\pi/2` on the pad).  With the
velocity-frame acceleration :math:`\dot V \hat v_1 + V\dot\alpha \hat v_2`, Eq. 4
resolved along and across the velocity gives Eq. 5:

.. math::

    \dot X = V\cos\alpha, \quad \dot H = V\sin\alpha,

    m\dot V = T - D + N - m\frac{\dot X\dot H}{R+H}\cos\alpha
              - m\Big(g - \frac{\dot X^2}{R+H}\Big)\sin\alpha,

    mV\dot\alpha = m\frac{\dot X\dot H}{R+H}\sin\alpha
              - m\Big(g - \frac{\dot X^2}{R+H}\Big)\cos\alpha .

Substituting 5a-5b, the centripetal terms of 5c cancel
(:math:`-V^2\cos^2\alpha\sin\alpha + V^2\cos^2\alpha\sin\alpha = 0`) and those of 5d
add to :math:`V^2\cos\alpha/(R+H)`:

.. math::

    \dot V = \frac{T - D + N}{m} - g\sin\alpha, \qquad
    \dot\alpha = -\Big(\frac{g}{V} - \frac{V}{R+H}\Big)\cos\alpha .

(The Simulink *Alpha Dot* block is garbled and differs; lvctrl uses the algebra.)
:math:`g = g_0 (R/(R+H))^2`; drag :math:`D = c_D \rho V^2` (``0.08 rho V^2``);
:math:`N = N_M + N_A` are the vibration forces (the "Vibes" input, optional).

Pitch program: :math:`\dot\alpha` is held at 0 until the tower is cleared (2 s);
a triangle 0 -> 1 -> 0 over 2-5-8 s, times the pitch gain, is *subtracted* from
:math:`\alpha` wherever its sine and cosine are taken (the "+-" Sum block).

Thrust of the burning stage: ``T_sl + (1 - P/P0) T_bp``, times
``exp(-(t - t_to))`` over the last ``tailoff_s`` (``t_to = burn-out - tailoff_s``);
zero in coasts.  Mass: the Simulink "Tot Mass" of :mod:`~lvctrl.model._massprops`.

Integration
-----------
Every instant where the right-hand side is not smooth is known in advance:
the end of the hold, the pitch-program corners, each ignition, tail-off start,
burn-out and separation, and the fairing jettison.  The ascent is integrated
segment by segment between them (DOP853), never across one; ground impact in a
coast ends the flight (a terminal event).

Each segment's dense output is kept as arrays (``DenseSolution``: DOP853's
interpolating polynomial per step, evaluated exactly as ``scipy``'s ``OdeSolution``
does, for all instants at once) and, for a flight without the "Vibes" input, saved in
the user's cache (``$LVCTRL_CACHE_DIR``, else ``$XDG_CACHE_HOME/lvctrl`` or
``~/.cache/lvctrl``; ``LVCTRL_CACHE_DIR=""`` turns it off), keyed by the vehicle, the
tolerances, the flight and mass-property code and the numpy and scipy versions: the
next process reads the same arrays instead of integrating (and importing
``scipy.integrate``), so a cached flight is the computed one to the last bit.

>>> f = fly(t_end=90.0)
>>> [(e.name, round(e.t_s, 1)) for e in f.events()][3]
('stage1 burn-out + separation', 81.5)
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import os
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._outputs import atomic_path
from .._validation import check_positive
from ..errors import InputError
from ..model._massprops import check_flight_time, component_masses
from ..model._vehicle import Vehicle, resolve_vehicle

__all__ = ["Flight", "FlightEvent", "fly", "loads_from_state", "atmosphere", "thrust_n",
           "pitch_rad", "breakpoints"]


def atmosphere(h_m, vehicle: Vehicle) -> tuple[np.ndarray, np.ndarray, float]:
    """Isothermal atmosphere: (density kg/m^3, pressure Pa, speed of sound m/s) at altitude.

    Parameters
    ----------
    h_m : float or array_like
        Altitude, m.
    vehicle : Vehicle
        The vehicle whose atmosphere (sea-level density and pressure, decay rate, temperature) is used.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, float)
        Density, kg/m^3, and pressure, Pa, at ``h_m``; the speed of sound, m/s.
    """
    atm = vehicle.atmosphere
    decay = np.exp(-atm.scale_per_m * np.asarray(h_m, dtype=float))
    c = float(np.sqrt(atm.gamma * atm.gas_constant_j_kg_k * atm.temperature_k))
    return atm.rho0_kg_m3 * decay, atm.p0_pa * decay, c


def pitch_rad(t, vehicle: Vehicle) -> np.ndarray:
    """Pitch-program angle (rad): the gain times a 0 -> 1 -> 0 triangle."""
    a = vehicle.ascent
    t = np.asarray(t, dtype=float)
    up = (t - a.pitch_start_s) / max(a.pitch_peak_s - a.pitch_start_s, 1e-300)
    down = (a.pitch_end_s - t) / max(a.pitch_end_s - a.pitch_peak_s, 1e-300)
    tri = np.where(t < a.pitch_peak_s, up, down)
    tri = np.where((t <= a.pitch_start_s) | (t >= a.pitch_end_s), 0.0, tri)
    return a.pitch_gain_rad * tri


def thrust_n(t, pressure_pa, vehicle: Vehicle) -> np.ndarray:
    """Thrust (N) at time ``t`` and ambient pressure (Pa): burning stage, tail-off, coasts."""
    t = np.asarray(t, dtype=float)
    p = np.asarray(pressure_pa, dtype=float)
    out = np.zeros(np.broadcast(t, p).shape)
    for st in vehicle.stages:
        t_to = st.burnout_s - st.tailoff_s
        burning = (t >= st.ignition_s) & (t < st.burnout_s)
        nominal = st.thrust_sl_n + (1.0 - p / vehicle.atmosphere.p0_pa) * st.thrust_backpressure_n
        tail = np.where(t >= t_to, np.exp(-np.clip(t - t_to, 0.0, None)), 1.0)
        out = np.where(burning, nominal * tail, out)
    return out


def loads_from_state(t, x: np.ndarray, vehicle: Vehicle) -> tuple[np.ndarray, ...]:
    r"""(thrust N, drag N, Eq. 19 aero scale) at times ``t`` with states ``x`` = (X, H, V, alpha).

    :math:`D = c_D \rho V^2`, :math:`S = \rho [1/(0.5 + |1 - M^2|^{1/2}) + 12 q / 101325]`.
    """
    rho, p, c = atmosphere(x[1], vehicle)
    v = x[2]
    mach = v / c
    q = 0.5 * rho * v**2
    scale = rho * (1.0 / (0.5 + np.sqrt(np.abs(1.0 - mach**2))) + 12.0 * q / 101325.0)
    return thrust_n(t, p, vehicle), vehicle.ascent.drag_coefficient_kg_m * rho * v**2, scale


def breakpoints(vehicle: Vehicle, t_end: float) -> np.ndarray:
    """Every instant in [0, t_end] where the ascent's right-hand side is not smooth."""
    a = vehicle.ascent
    pts = [0.0, a.hold_until_s, a.pitch_start_s, a.pitch_peak_s, a.pitch_end_s,
           vehicle.fairing.jettison_s]
    for st in vehicle.stages:
        pts += [st.ignition_s, st.burnout_s - st.tailoff_s, st.burnout_s, st.separation_s]
    pts = np.unique(np.array(pts + [t_end]))
    return pts[(pts >= 0.0) & (pts <= t_end)]


class DenseSolution:
    """DOP853's dense output over one segment, as arrays: ``scipy``'s ``OdeSolution`` of
    ``Dop853DenseOutput`` steps, evaluated with the same arithmetic (the step chosen with
    ``searchsorted(ts, t, side="left")``, then ``y = 0; y += F_k; y *= x or (1 - x)``, the
    ``F`` in reverse, alternately, and ``+ y_old``), for every instant at once.

    ``ts`` (S + 1,) the step boundaries; ``t_old``, ``h`` (S,); ``coeffs`` (S, K, n) each
    step's ``F``; ``y_old`` (S, n).
    """

    def __init__(self, ts, t_old, h, coeffs, y_old):
        self.ts, self.t_old, self.h = np.asarray(ts), np.asarray(t_old), np.asarray(h)
        self.coeffs, self.y_old = np.asarray(coeffs), np.asarray(y_old)

    @classmethod
    def from_ode_solution(cls, sol) -> "DenseSolution | None":
        """The arrays of a DOP853 ``OdeSolution``, or None if it is not made of steps with
        ``t_old``, ``h``, ``F`` and ``y_old`` (another method, another scipy)."""
        steps = getattr(sol, "interpolants", None)
        if not steps or getattr(sol, "side", "left") != "left" or not getattr(sol, "ascending", True):
            return None
        try:
            return cls(sol.ts, [st.t_old for st in steps], [st.h for st in steps],
                       [np.array(st.F) for st in steps], [st.y_old for st in steps])
        except (AttributeError, ValueError):
            return None

    def __call__(self, t) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        flat = t.ravel()
        seg = np.clip(np.searchsorted(self.ts, flat, side="left") - 1, 0, self.t_old.size - 1)
        x = ((flat - self.t_old[seg]) / self.h[seg])[:, None]
        y = np.zeros((flat.size, self.y_old.shape[1]))
        for i, k in enumerate(range(self.coeffs.shape[1] - 1, -1, -1)):
            y += self.coeffs[seg, k]
            if i % 2 == 0:
                y *= x
            else:
                y *= 1 - x
        y += self.y_old[seg]
        return y.T.reshape((-1,) + t.shape)


@dataclass(frozen=True)
class FlightEvent:
    """A named instant of the flight and the state there."""

    name: str
    t_s: float
    altitude_m: float
    speed_m_s: float
    mach: float
    q_pa: float
    axial_g: float


@dataclass(frozen=True, eq=False)
class Flight:
    """An integrated ascent; every quantity is interpolable at any t in ``[0, t_end_s]``.

    Use :meth:`state` for (X, H, V, alpha) and the named methods for derived
    quantities; all accept scalars or arrays of t (s).
    """

    vehicle: Vehicle
    t_end_s: float
    segments: tuple  # ((t0, t1, DenseSolution or OdeSolution), ...)
    vibes: object = None
    impact_s: float | None = None
    nfev: int = 0
    #: the root searches' results once found ("mach1_s": None if never reached, "max_q_s"),
    #: also read from the flight cache
    _cache: dict = field(default_factory=dict, repr=False)

    @property
    def provenance(self):
        """What made it: the vehicle by name and content hash, lvctrl's version, the span
        (:class:`lvctrl._provenance.Provenance`)."""
        from .._provenance import provenance

        return provenance(None, self.vehicle, span_s=(0.0, self.t_end_s))

    # -- raw state ---------------------------------------------------------
    def state(self, t) -> np.ndarray:
        """(X m, H m, V m/s, alpha rad) at ``t``; shape ``(4,) + t.shape``."""
        t = np.asarray(t, dtype=float)
        if np.any((t < 0.0) | (t > self.t_end_s)) or not np.all(np.isfinite(t)):
            bad = t[(t < 0) | (t > self.t_end_s) | ~np.isfinite(t)].flat[0]
            raise InputError(
                f"t: got {bad:g} s, outside the flight; allowed: 0 <= t <= {self.t_end_s:g} s"
            )
        flat = t.ravel()
        out = np.empty((4, flat.size))
        edges = np.array([s[0] for s in self.segments[1:]])
        idx = np.searchsorted(edges, flat, side="right")
        for k in np.unique(idx):
            sel = idx == k
            out[:, sel] = self.segments[k][2](flat[sel])
        if self.vibes is not None:
            out[2] += self.vibes.speed_offset(flat)
        return out.reshape((4,) + t.shape)

    def range_m(self, t):
        return self.state(t)[0]

    def altitude_m(self, t):
        return self.state(t)[1]

    def speed_m_s(self, t):
        return self.state(t)[2]

    def flight_path_rad(self, t):
        """Flight-path angle alpha (rad, from the local horizontal)."""
        return self.state(t)[3]

    def mass_kg(self, t):
        return component_masses(np.minimum(t, np.nextafter(self.vehicle.end_s, 0)),
                                self.vehicle).total_kg

    def density_kg_m3(self, t):
        return atmosphere(self.altitude_m(t), self.vehicle)[0]

    def pressure_pa(self, t):
        return atmosphere(self.altitude_m(t), self.vehicle)[1]

    def mach(self, t):
        return self.speed_m_s(t) / atmosphere(0.0, self.vehicle)[2]

    def dynamic_pressure_pa(self, t):
        x = self.state(t)
        rho = atmosphere(x[1], self.vehicle)[0]
        return 0.5 * rho * x[2] ** 2

    def thrust_n(self, t):
        return loads_from_state(t, self.state(t), self.vehicle)[0]

    def drag_n(self, t):
        return loads_from_state(t, self.state(t), self.vehicle)[1]

    def axial_g(self, t):
        """Quasi-static axial acceleration a sensor reads, (T - D) / m, in g."""
        return (self.thrust_n(t) - self.drag_n(t)) / self.mass_kg(t) / self.vehicle.earth.g0_m_s2

    def aero_scale(self, t):
        r"""Eq. 19: :math:`S = \rho [1/(0.5 + |1 - M^2|^{1/2}) + 12 q / 101325]`."""
        return loads_from_state(t, self.state(t), self.vehicle)[2]

    # -- events ---------------------------------------------------------------
    def mach1_s(self) -> float:
        """First time the vehicle reaches Mach 1, s."""
        if "mach1_s" not in self._cache:
            try:
                self._cache["mach1_s"] = self._find_mach1_s()
            except ValueError:
                self._cache["mach1_s"] = None
        if self._cache["mach1_s"] is None:
            raise InputError("the flight never reaches Mach 1")
        return self._cache["mach1_s"]

    def _find_mach1_s(self) -> float:
        c = atmosphere(0.0, self.vehicle)[2]
        grid = np.linspace(0.0, min(self.t_end_s, self.vehicle.stages[0].burnout_s), 2001)
        v = self.speed_m_s(grid) - c
        k = int(np.argmax(v > 0))
        if v[k] <= 0:
            raise InputError("the flight never reaches Mach 1")
        from scipy.optimize import brentq

        return float(brentq(lambda s: float(self.speed_m_s(s)) - c, grid[k - 1], grid[k], xtol=1e-9))

    def max_q_s(self) -> float:
        """Time of maximum dynamic pressure, s (within the first stage burn and beyond)."""
        if "max_q_s" not in self._cache:
            self._cache["max_q_s"] = self._find_max_q_s()
        return self._cache["max_q_s"]

    def _find_max_q_s(self) -> float:
        grid = np.linspace(0.0, self.t_end_s, 4001)
        k = int(np.argmax(self.dynamic_pressure_pa(grid)))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
        from scipy.optimize import minimize_scalar

        res = minimize_scalar(lambda s: -float(self.dynamic_pressure_pa(s)), bounds=(lo, hi),
                              method="bounded", options={"xatol": 1e-6})
        return float(res.x)

    def events(self) -> list[FlightEvent]:
        """Lift-off, Mach 1, max-q, burn-outs, separations, ignitions, fairing jettison
        (found once per flight: a root search for Mach 1 and max-q)."""
        return list(self._events)

    @functools.cached_property
    def _events(self) -> tuple:
        veh = self.vehicle
        named = [("lift-off", 0.0)]
        try:
            named.append(("Mach 1", self.mach1_s()))
        except ValueError:
            pass
        named.append(("max-q", self.max_q_s()))
        for i, st in enumerate(veh.stages):
            if i:
                named.append((f"{st.name} ignition", st.ignition_s))
            if st.separation_s == st.burnout_s:
                named.append((f"{st.name} burn-out + separation", st.burnout_s))
            else:
                named.append((f"{st.name} burn-out", st.burnout_s))
                named.append((f"{st.name} separation", st.separation_s))
        named.append(("fairing jettison", veh.fairing.jettison_s))
        if self.impact_s is not None:
            named.append(("impact", self.impact_s))
        out = []
        for name, t in sorted(named, key=lambda e: e[1]):
            if t > self.t_end_s:
                continue
            # report the state just after a mass step (right-continuous, as the masses)
            out.append(FlightEvent(
                name, float(t), float(self.altitude_m(t)), float(self.speed_m_s(t)),
                float(self.mach(t)), float(self.dynamic_pressure_pa(t)),
                float(self.axial_g(min(t, self.t_end_s))),
            ))
        return tuple(out)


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
_FLIGHT_CODE = ("flight/_ascent.py", "model/_massprops.py", "model/_vehicle.py")


def _cache_dir() -> Path | None:
    """Where flights are cached: ``$LVCTRL_CACHE_DIR`` (empty: nowhere), else
    ``$XDG_CACHE_HOME/lvctrl`` or ``~/.cache/lvctrl``."""
    env = os.environ.get("LVCTRL_CACHE_DIR")
    if env is not None:
        return Path(env) if env else None
    base = os.environ.get("XDG_CACHE_HOME")
    return (Path(base) if base else Path.home() / ".cache") / "lvctrl"


def clear_flight_cache() -> int:
    """Delete the flights kept in the user's cache (:func:`_cache_dir`'s ``flight-*.npz``);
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
