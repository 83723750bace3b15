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

>>> from lvctrl import fly
>>> f = fly(t_end=90.0)
>>> [(e.name, round(e.t_s, 1)) for e in f.events()][3]
('stage1 burn-out + separation', 81.5)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..model._massprops import component_masses
from ..model._vehicle import Vehicle

__all__ = ["Flight", "FlightEvent", "loads_from_state", "atmosphere", "thrust_n", "pitch_rad", "breakpoints"]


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
    """A named instant of the flight and the state there.

    Attributes
    ----------
    name : str
        What happens (``lift-off``, ``Mach 1``, ``max-q``, a stage's burn-out, ...).
    t_s : float
        When, s of flight.
    altitude_m, speed_m_s : float
        The altitude, m, and the speed, m/s, there.
    mach : float
        The Mach number.
    q_pa : float
        The dynamic pressure, Pa.
    axial_g : float
        The axial (thrust minus drag over mass) acceleration, g.
    """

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

    Attributes
    ----------
    vehicle : Vehicle
        The vehicle flown.
    t_end_s : float
        The flight's end, s.
    segments : tuple
        ``(t0, t1, solution)`` for each integrated segment between mass steps (the ODE
        solvers' dense outputs).
    vibes : object or None
        The vibration forces fed into the speed equation ("Vibes", a coupled flight), or None.
    impact_s : float or None
        When the flight hit the ground, s (None: it did not).
    nfev : int
        The right-hand side's evaluations the integration took.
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
        """(X m, H m, V m/s, alpha rad) at ``t``; shape ``(4,) + t.shape``.

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            ``(X, H, V, alpha)`` stacked on the first axis (m, m, m/s, rad).
        """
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
        """The downrange distance along the surface at ``t``, m.

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, m.
        """
        return self.state(t)[0]

    def altitude_m(self, t):
        """The altitude at ``t``, m.

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, m.
        """
        return self.state(t)[1]

    def speed_m_s(self, t):
        """The speed at ``t``, m/s (with the coupled vibration's offset in a Vibes flight).

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, m/s.
        """
        return self.state(t)[2]

    def flight_path_rad(self, t):
        """Flight-path angle alpha (rad, from the local horizontal).

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, rad.
        """
        return self.state(t)[3]

    def mass_kg(self, t):
        """The vehicle's mass at ``t`` (payload and fairing included while carried), kg.

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, kg.
        """
        return component_masses(np.minimum(t, np.nextafter(self.vehicle.end_s, 0)),
                                self.vehicle).total_kg

    def density_kg_m3(self, t):
        """The air density at the altitude at ``t``, kg/m^3.

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, kg/m^3.
        """
        return atmosphere(self.altitude_m(t), self.vehicle)[0]

    def pressure_pa(self, t):
        """The static air pressure at the altitude at ``t``, Pa.

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, Pa.
        """
        return atmosphere(self.altitude_m(t), self.vehicle)[1]

    def mach(self, t):
        """The Mach number at ``t``.

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, dimensionless.
        """
        return self.speed_m_s(t) / atmosphere(0.0, self.vehicle)[2]

    def dynamic_pressure_pa(self, t):
        """The dynamic pressure ``rho V^2 / 2`` at ``t``, Pa.

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, Pa.
        """
        x = self.state(t)
        rho = atmosphere(x[1], self.vehicle)[0]
        return 0.5 * rho * x[2] ** 2

    def thrust_n(self, t):
        """The thrust of the burning stage at ``t``, N (0 in a coast).

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, N.
        """
        return loads_from_state(t, self.state(t), self.vehicle)[0]

    def drag_n(self, t):
        """The aerodynamic drag at ``t``, N.

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, N.
        """
        return loads_from_state(t, self.state(t), self.vehicle)[1]

    def axial_g(self, t):
        """Quasi-static axial acceleration a sensor reads, (T - D) / m, in g.

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, g.
        """
        return (self.thrust_n(t) - self.drag_n(t)) / self.mass_kg(t) / self.vehicle.earth.g0_m_s2

    def aero_scale(self, t):
        r"""Eq. 19: :math:`S = \rho [1/(0.5 + |1 - M^2|^{1/2}) + 12 q / 101325]`.

        Parameters
        ----------
        t : float or array_like
            Flight time, s, inside ``[0, t_end_s]``.

        Returns
        -------
        numpy.ndarray
            The same shape as ``t``, the thesis's unit of S.
        """
        return loads_from_state(t, self.state(t), self.vehicle)[2]

    # -- events ---------------------------------------------------------------
    def mach1_s(self) -> float:
        """First time the vehicle reaches Mach 1, s.

        Returns
        -------
        float
            The instant, s (an InputError if the flight never reaches Mach 1).
        """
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
        """Time of maximum dynamic pressure, s (within the first stage burn and beyond).

        Returns
        -------
        float
            The instant, s.
        """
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
        (found once per flight: a root search for Mach 1 and max-q).

        Returns
        -------
        list of FlightEvent
            In time order, each with the state there.
        """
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
