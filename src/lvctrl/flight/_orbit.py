r"""Where the ascent ends: orbital elements after the last burn, and what reaches orbit.

The Simulink mask help says the thesis numbers give a circular orbit.  lvctrl
checks that: at the end of the stage-4 burn it computes the two-body orbit of
the state (non-rotating spherical earth, :math:`\mu = g_0 R^2`, as the ascent
model's gravity).  With speed :math:`v`, radius :math:`r` and flight-path angle
:math:`\gamma`:

.. math::

    \varepsilon = \frac{v^2}{2} - \frac{\mu}{r}, \quad a = -\frac{\mu}{2\varepsilon},
    \quad h = r v \cos\gamma, \quad e = \sqrt{1 + \frac{2 \varepsilon h^2}{\mu^2}},

apoapsis and periapsis radii :math:`a(1 \pm e)`.  A periapsis below the surface
means the payload comes back down; the flight is then continued ballistically to
the impact.  :func:`search_orbit` looks for the pitch-program gain and the
stage-4 ignition time (the mask's "Vary final orbit altitude by adjusting ...
Pitch Program Gain and Fourth Stage Ignition Time") that make the orbit circular.

>>> from lvctrl.model._vehicle import resolve_vehicle
>>> veh = resolve_vehicle(None)
>>> r = veh.earth.radius_m + 200e3
>>> v = (veh.earth.g0_m_s2 * veh.earth.radius_m**2 / r) ** 0.5   # the circular speed at 200 km
>>> e = elements_from_state(veh, 0.0, 200e3, v, 0.0)
>>> round(e.eccentricity, 9), round(e.apoapsis_alt_m / 1e3, 3)
(0.0, 200.0)
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from ..model._vehicle import Vehicle, resolve_vehicle
from ._ascent import Flight
from ._integrate import fly

__all__ = ["OrbitElements", "orbit_elements", "elements_from_state", "final_orbit", "with_timing", "search_orbit"]


@dataclass(frozen=True)
class OrbitElements:
    """Two-body orbit of a flight state.

    Attributes
    ----------
    t_s : float
        The instant, s of flight.
    altitude_m, speed_m_s : float
        The altitude, m, and the inertial speed, m/s.
    flight_path_deg : float
        The flight-path angle above the local horizontal, deg.
    circular_speed_m_s : float
        The circular orbit's speed at that altitude, m/s.
    semi_major_axis_m, eccentricity : float
        The orbit's semi-major axis, m, and eccentricity.
    apoapsis_alt_m, periapsis_alt_m : float
        Its highest and lowest altitudes above the surface, m.
    """

    t_s: float
    altitude_m: float
    speed_m_s: float
    flight_path_deg: float
    circular_speed_m_s: float
    semi_major_axis_m: float
    eccentricity: float
    apoapsis_alt_m: float
    periapsis_alt_m: float

    @property
    def in_orbit(self) -> bool:
        """Bound and with its periapsis above the surface."""
        return self.eccentricity < 1.0 and self.periapsis_alt_m > 0.0

    def summary(self) -> str:
        """The orbit as one line of text (altitude, speed, apoapsis and periapsis).

        Returns
        -------
        str
            The line, saying whether the state is in orbit.
        """
        state = "orbit" if self.in_orbit else "no orbit (periapsis below the surface)"
        return (
            f"t = {self.t_s:.1f} s: altitude {self.altitude_m / 1e3:.1f} km, speed "
            f"{self.speed_m_s:.1f} m/s (circular {self.circular_speed_m_s:.1f}), flight path "
            f"{self.flight_path_deg:+.2f} deg -> apoapsis {self.apoapsis_alt_m / 1e3:.1f} km, "
            f"periapsis {self.periapsis_alt_m / 1e3:.1f} km, e = {self.eccentricity:.4f}: {state}"
        )


def orbit_elements(flight: Flight, t: float) -> OrbitElements:
    """Orbital elements of ``flight``'s state at ``t`` (s)."""
    _, h, v, alpha = flight.state(t)
    return elements_from_state(flight.vehicle, float(t), float(h), float(v), float(alpha))


def elements_from_state(
    vehicle: Vehicle, t: float, h: float, v: float, alpha: float
) -> OrbitElements:
    """Orbital elements of altitude ``h`` (m), speed ``v`` (m/s), flight path ``alpha`` (rad)."""
    r_e = vehicle.earth.radius_m
    mu = vehicle.earth.g0_m_s2 * r_e**2
    r = r_e + h
    eps = 0.5 * v**2 - mu / r
    a = -mu / (2 * eps)
    ang = r * v * np.cos(alpha)
    e = float(np.sqrt(max(0.0, 1.0 + 2.0 * eps * ang**2 / mu**2)))
    return OrbitElements(
        t_s=float(t), altitude_m=float(h), speed_m_s=float(v),
        flight_path_deg=float(np.degrees(alpha)), circular_speed_m_s=float(np.sqrt(mu / r)),
        semi_major_axis_m=float(a), eccentricity=e,
        apoapsis_alt_m=float(a * (1 + e) - r_e), periapsis_alt_m=float(a * (1 - e) - r_e),
    )


def final_orbit(vehicle: Vehicle | str | None = None) -> tuple[OrbitElements, Flight]:
    """Fly to the end of the last burn and return its orbit (and the flight).

    The flight stops early at ground impact if the vehicle falls back during a
    coast; the elements are then those at impact.

    Parameters
    ----------
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).

    Returns
    -------
    (OrbitElements, Flight)
        The orbit at the end of the last burn (or at impact), and the flight.
    """
    veh = resolve_vehicle(vehicle)
    flight = fly(veh, t_end=veh.stages[-1].burnout_s, rtol=1e-9, atol=1e-6)
    return orbit_elements(flight, flight.t_end_s), flight


def with_timing(vehicle: Vehicle, *, pitch_gain_rad: float, last_ignition_s: float) -> Vehicle:
    """A copy of ``vehicle`` with another pitch gain and last-stage ignition time.

    The last stage's separation keeps its delay after ignition; the stage below
    it separates at the new ignition, as in the thesis timeline.
    """
    stages = list(vehicle.stages)
    last, below = stages[-1], stages[-2]
    shift = last_ignition_s - last.ignition_s
    stages[-1] = dataclasses.replace(last, ignition_s=last_ignition_s,
                                     separation_s=last.separation_s + shift)
    if below.separation_s == last.ignition_s:
        stages[-2] = dataclasses.replace(below, separation_s=last_ignition_s)
    return dataclasses.replace(
        vehicle, stages=tuple(stages),
        ascent=dataclasses.replace(vehicle.ascent, pitch_gain_rad=pitch_gain_rad),
    )


def search_orbit(vehicle: Vehicle | str | None = None) -> tuple[Vehicle, OrbitElements]:
    """The pitch gain and last-stage ignition time that give the highest periapsis.

    A coarse grid (pitch gain 0.12-0.16 rad, ignition from the stage below's
    burn-out to its separation, 25 s apart) seeds a Nelder-Mead search that
    maximises the periapsis altitude at the end of the last burn; the best
    orbit it finds is circular.  The last stage may not ignite before the stage
    below burns out (the mask's "at least 80.7 s after 3rd").
    """
    veh = resolve_vehicle(vehicle)
    earliest = veh.stages[-2].burnout_s

    def periapsis(gain: float, ign: float) -> float:
        if ign < earliest or gain <= 0:
            return -1e12
        el, _ = final_orbit(with_timing(veh, pitch_gain_rad=gain, last_ignition_s=ign))
        return el.periapsis_alt_m

    grid = [(periapsis(g, i), g, i)
            for g in np.arange(0.12, 0.1601, 0.01)
            for i in np.arange(earliest, veh.stages[-2].separation_s + 1e-9, 25.0)]
    _, g0, i0 = max(grid)
    x0 = np.array([g0, i0])
    res = minimize(lambda p: -periapsis(*p), x0, method="Nelder-Mead",
                   options={"xatol": 1e-6, "fatol": 0.1, "maxiter": 400,
                            "initial_simplex": [x0, x0 + [0.005, 0.0], x0 + [0.0, 20.0]]})
    best = with_timing(veh, pitch_gain_rad=float(res.x[0]), last_ignition_s=float(res.x[1]))
    return best, final_orbit(best)[0]
