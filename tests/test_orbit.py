"""The end of the ascent: orbital elements and the mask's circular-orbit claim."""

import numpy as np
import pytest

import lvctrl
from lvctrl.flight._orbit import elements_from_state, final_orbit, with_timing

VEH = lvctrl.load_vehicle()
MU = 9.81 * 6378135.0**2


def test_circular_and_elliptic_closed_forms():
    h = 300e3
    r = 6378135.0 + h
    circ = elements_from_state(VEH, 0.0, h, np.sqrt(MU / r), 0.0)
    assert circ.eccentricity < 1e-9
    assert circ.apoapsis_alt_m == pytest.approx(h) and circ.periapsis_alt_m == pytest.approx(h)
    # at periapsis of an orbit of eccentricity e: v = sqrt(mu (1 + e) / r)
    ell = elements_from_state(VEH, 0.0, h, np.sqrt(MU * 1.2 / r), 0.0)
    assert ell.eccentricity == pytest.approx(0.2, rel=1e-9)
    assert ell.periapsis_alt_m == pytest.approx(h, rel=1e-9)
    assert ell.apoapsis_alt_m == pytest.approx(r * 1.2 / 0.8 - 6378135.0, rel=1e-9)


def test_thesis_numbers_do_not_reach_orbit():
    # The mask help claims a circular orbit; the plain model ends with a periapsis
    # hundreds of km below the surface (documented in README).
    el, flight = final_orbit(VEH)
    assert flight.t_end_s == pytest.approx(704.0)  # stage 4 burns 635-704 s
    assert not el.in_orbit and el.periapsis_alt_m < -100e3


def test_documented_timing_reaches_a_circular_orbit():
    # README: pitch gain 0.14865 rad and stage-4 ignition at 314.09 s (found by
    # lvctrl.flight._orbit.search_orbit) give a near-circular ~113 km orbit
    el, _ = final_orbit(with_timing(VEH, pitch_gain_rad=0.14865, last_ignition_s=314.09))
    assert el.in_orbit and el.eccentricity < 2e-3
    assert 100e3 < el.periapsis_alt_m < 120e3
