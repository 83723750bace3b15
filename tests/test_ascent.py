"""The gravity-turn ascent against the thesis, closed forms and a tight solve_ivp."""

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import lvctrl
from lvctrl.flight._ascent import breakpoints, thrust_n
from lvctrl.flight._integrate import fly

VEH = lvctrl.load_vehicle()


@pytest.fixture(scope="module")
def flight90():
    return fly(t_end=90.0)


def test_mach1_where_eq19_peaks(flight90):
    # thesis: transonic peak "at approximately 27 seconds"; acceptance: Mach 1 in 26-28 s
    t_m1 = flight90.mach1_s()
    assert 26.0 < t_m1 < 28.0
    t = np.arange(0.0, 90.0, 0.01)
    t_peak = t[np.argmax(flight90.aero_scale(t))]
    assert abs(t_peak - t_m1) < 0.02  # Eq. 19's 1/(0.5 + |1 - M^2|^0.5) is largest at M = 1


def test_stage1_burnout_and_drop(flight90):
    # stage-1 burn-out and the 4211 kg drop at 81.5 s (Table 1: case 3415.7 + nozzle 795.3)
    m = flight90.mass_kg(np.array([81.5 - 1e-9, 81.5]))
    assert m[0] - m[1] == pytest.approx(4211.0, abs=0.01)
    assert float(flight90.thrust_n(81.5 - 1e-9)) < 1e-3 * 1.65e6  # tailed off to e^-7
    names = [e.name for e in flight90.events()]
    assert "stage1 burn-out + separation" in names and "stage2 ignition" in names


def _model_sheet_mass(t):
    """Tot Mass from the model sheet's numbers, written out for stages 1-2."""
    if t < 81.5:
        return 73380.0 - 598.8834 * t
    return 73380.0 - 48809.0 - 4211.0 - 166.0109 * (t - 81.5)


def _model_sheet_rhs(t, y):
    """Eq. 5 as the model sheet states it, independently of lvctrl's code."""
    _, h, v, a = y
    tri = 0.0
    if 2.0 < t < 5.0:
        tri = (t - 2.0) / 3.0
    elif 5.0 <= t < 8.0:
        tri = (8.0 - t) / 3.0
    ae = a - 0.133127 * tri
    rho = 1.2250 * np.exp(-1.3728e-4 * h)
    p = 101325 * np.exp(-1.3728e-4 * h)
    if t < 81.5:
        thr = 1313900 + (1 - p / 101325) * 336100
        if t >= 74.5:
            thr *= np.exp(-(t - 74.5))
    else:
        thr = 298032 + (1 - p / 101325) * 186854
    r = 6378135.0 + h
    g = 9.81 * (6378135.0 / r) ** 2
    m = _model_sheet_mass(t)
    vdot = (thr - 0.08 * rho * v * v) / m - g * np.sin(ae)
    adot = 0.0 if t < 2.0 else -(g / v - v / r) * np.cos(ae)
    return [v * np.cos(ae), v * np.sin(ae), vdot, adot]


def test_event_split_agrees_with_tight_solve_ivp(flight90):
    # Acceptance: DOP853 at rtol 1e-11 straight through (no splitting) vs lvctrl at 90 s
    ref = solve_ivp(_model_sheet_rhs, (0.0, 90.0), [0.0, 0.0, 0.0, np.pi / 2], method="DOP853",
                    rtol=1e-11, atol=1e-9)
    _, h, v, _ = flight90.state(90.0)
    assert v == pytest.approx(ref.y[2, -1], rel=1e-6)
    assert h == pytest.approx(ref.y[1, -1], rel=1e-6)


def test_vertical_rise_closed_form():
    # No drag, no back-pressure term, during the 2 s hold: the rocket equation with gravity,
    # V(t) = -(T/mdot) ln(1 - mdot t / m0) - g0 t; g = g0 (R/(R+H))^2 falls by 2H/R = 5e-6
    # over the 16 m climbed, which is the residue allowed here
    st = dataclasses.replace(VEH.stages[0], thrust_backpressure_n=0.0)
    veh = dataclasses.replace(VEH, stages=(st, *VEH.stages[1:]),
                              ascent=dataclasses.replace(VEH.ascent, drag_coefficient_kg_m=0.0))
    f = fly(veh, t_end=2.0)
    t = np.array([0.5, 1.0, 2.0])
    t_s, mdot, m0 = 1313900.0, 598.8834, 73380.0
    v = -(t_s / mdot) * np.log(1 - mdot * t / m0) - 9.81 * t
    np.testing.assert_allclose(f.speed_m_s(t), v, rtol=4e-6)
    np.testing.assert_allclose(f.flight_path_rad(t), np.pi / 2)


def test_segments_never_straddle_a_discontinuity(flight90):
    pts = breakpoints(VEH, 90.0)
    for t in (2.0, 5.0, 8.0, 74.5, 81.5):  # hold, pitch corners, tail-off, burn-out/staging
        assert t in pts
    for t0, t1, _ in flight90.segments:
        assert not np.any((pts > t0 + 1e-12) & (pts < t1 - 1e-12))


def test_thrust_backpressure_and_coasts():
    # sea level: 1313900 N; vacuum: 1313900 + 336100 = 1.65e6 N (the motor-noise reference)
    assert float(thrust_n(10.0, 101325.0, VEH)) == pytest.approx(1313900.0)
    assert float(thrust_n(10.0, 0.0, VEH)) == pytest.approx(1.65e6)
    assert float(thrust_n(160.0, 0.0, VEH)) == 0.0  # coast before stage-3 ignition
    assert float(thrust_n(200.0, 0.0, VEH)) == pytest.approx(180000.0)


def test_quantities_and_bad_times(flight90):
    t = np.array([0.0, 27.0, 60.0])
    q = flight90.dynamic_pressure_pa(t)
    rho = flight90.density_kg_m3(t)
    np.testing.assert_allclose(q, 0.5 * rho * flight90.speed_m_s(t) ** 2)
    assert flight90.axial_g(0.0) == pytest.approx(1313900 / 73380 / 9.81)
    with pytest.raises(ValueError, match=r"t: got 95 s, outside the flight; allowed: 0 <= t <= 90 s"):
        flight90.altitude_m(95.0)
    with pytest.raises(ValueError, match=r"t_end: got 800 s, outside the flight"):
        fly(t_end=800.0)
    with pytest.raises(ValueError, match=r"t_end: got 0.0; allowed: a finite number > 0 s"):
        fly(t_end=0.0)


def test_max_q_and_event_table(flight90):
    t_q = flight90.max_q_s()
    t = np.linspace(t_q - 2, t_q + 2, 401)
    assert np.all(flight90.dynamic_pressure_pa(t) <= flight90.dynamic_pressure_pa(t_q) + 1e-6)
    assert 40.0 < t_q < 60.0


def test_cached_flight_is_the_integrated_one_to_the_last_bit(tmp_path, monkeypatch):
    # the flight cache: a flight read back from it must equal the one integrated now
    # (solve_ivp run with the cache off), its states at any instant and its events; a
    # damaged file or an unwritable cache directory only means integrating again
    from lvctrl.flight import _integrate as ascent

    veh = lvctrl.load_vehicle()
    t = np.linspace(0.0, 120.0, 20001)
    monkeypatch.setenv("LVCTRL_CACHE_DIR", "")
    fresh = ascent.fly(veh, t_end=120.0)
    monkeypatch.setenv("LVCTRL_CACHE_DIR", str(tmp_path))
    first = ascent.fly(veh, t_end=120.0)  # integrated, and written
    files = list(tmp_path.glob("flight-*.npz"))
    assert len(files) == 1
    again = ascent.fly(veh, t_end=120.0)  # read
    assert again.nfev == fresh.nfev and again.segments[0][2] is not first.segments[0][2]
    for f in (first, again):
        assert np.array_equal(f.state(t), fresh.state(t))
        assert f.events() == fresh.events()
    # another vehicle (a heavier payload) is another entry
    heavy = dataclasses.replace(veh, payload=dataclasses.replace(veh.payload, mass_kg=veh.payload.mass_kg + 100))
    ascent.fly(heavy, t_end=120.0)
    assert len(list(tmp_path.glob("flight-*.npz"))) == 2
    files[0].write_bytes(b"not a zip archive")
    assert np.array_equal(ascent.fly(veh, t_end=120.0).state(t), fresh.state(t))
    blocked = tmp_path / "file"
    blocked.write_text("")
    monkeypatch.setenv("LVCTRL_CACHE_DIR", str(blocked / "sub"))  # a directory under a file
    assert np.array_equal(ascent.fly(veh, t_end=120.0).state(t), fresh.state(t))
