"""Lateral response over the flight: against solve_ivp, and what verify/compare report."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

import lvctrl
from lvctrl._cli import main as cli_main
from lvctrl.design._parts import LateralControl
from lvctrl.design._specs import PPFFilter, PPFSpec
from lvctrl.flight._environment import gust_for
from lvctrl.model._lateral import lateral_chain
from lvctrl.model._modes import MODE_LABELS
from lvctrl.sim._engine.samples import noise_draws as _draws
from lvctrl.sim._loops.lateral import LateralModel, design_gust, isolator_floor, remap_rotations
from lvctrl.sim._verification.flying import simulate_design
from lvctrl.sim._verification.reference import reference_simulation
from lvctrl.sim._verification.verify import verify

DESIGNS = Path(__file__).resolve().parents[1] / "designs"  # the tests run from any folder

VEH = lvctrl.load_vehicle()
TS = VEH.environment.sample_time_s


@pytest.fixture(scope="module")
def flight():
    return lvctrl.fly(t_end=90.01)


def _rms(x):
    return float(np.sqrt(np.mean(x**2)))


@pytest.mark.slow
@pytest.mark.parametrize("name, t0, t1, gust_at", [
    ("passive_30hz", 25.0, 26.0, 25.4),       # transonic, with a gust inside the window
    ("pid_32hz_rocking", 81.0, 82.0, 81.2),   # separation at 81.5 s, lateral control on
])
def test_lateral_response_matches_solve_ivp(flight, name, t0, t1, gust_at):
    design = lvctrl.load_design(str(DESIGNS / f"{name}.toml"))
    k0, k1 = int(round(t0 / TS)), int(round(t1 / TS))
    draws = _draws(k0, k1, 0, None)
    gust = gust_for(13.0, 2.0e4, gust_at)
    fast = simulate_design(design, flight, draws, t0, axis='lateral', gust=gust)
    # reference: DOP853 hold by hold, coefficients and scales varying within each hold,
    # the scales multiplying the filter outputs directly (no scaled states, no blocks)
    ref = reference_simulation(LateralModel(design, flight.vehicle, gust=gust), flight, draws, t0, rtol=1e-9)
    for key in ("rocking_rad", "payload_top_m", "ay_payload_m_s2", "actuator_n"):
        a, b = fast[key], ref[key]
        if _rms(b) == 0.0:
            assert _rms(a) == 0.0
            continue
        # measured: RMS within 2e-5, every sample within 1e-4 of the peak
        assert _rms(a) == pytest.approx(_rms(b), rel=1e-3), key
        assert np.max(np.abs(a - b)) < 1e-3 * np.max(np.abs(b)), key


def test_separation_remap_keeps_zero_angular_momentum():
    old = lateral_chain(np.nextafter(81.5, 0), isolator_hz=30.0)
    new = lateral_chain(81.5, isolator_hz=30.0)
    rng = np.random.default_rng(1)
    q, v = rng.standard_normal(4), rng.standard_normal(4)
    q2, v2 = remap_rotations(old, new, True, q, v)
    th_old = old.reduction_matrix() @ q
    th_new = new.reduction_matrix() @ q2
    w = new.momentum_weights()
    assert abs(w @ (new.reduction_matrix() @ v2)) < 1e-9 * np.abs(w).sum()
    # the relative rotations above the old Inert (the ring, the sub-component) are kept
    assert th_new[3] - th_new[2] == pytest.approx(th_old[3] - th_old[2], rel=1e-12)
    assert th_new[4] - th_new[3] == pytest.approx(th_old[4] - th_old[3], rel=1e-12)


@pytest.fixture(scope="module")
def passive_result():
    return verify(str(DESIGNS / "passive_30hz.toml"), span_s=(0.0, 90.0), seed=0)


def test_verify_passive_30hz_reports_envelope_and_floor(passive_result):
    lat = passive_result.lateral
    rec = lat.record
    top = rec["payload_top_m"][rec.t_s < VEH.fairing.jettison_s]
    assert lat.peak_payload_top_m == pytest.approx(np.max(np.abs(top)))
    assert lat.payload_top_peak_to_peak_m == pytest.approx(top.max() - top.min())
    assert lat.envelope_m == pytest.approx(0.0254)  # GFO: one inch
    assert lat.envelope_ok == (lat.peak_payload_top_m <= 0.0254)
    assert 1e-4 < lat.peak_payload_top_m < 0.0254
    assert rec.t_s.size == 36000 and np.all(np.isfinite(rec.record))
    # the floor: independent frozen modes at the reported instants
    fl = lat.floor
    k = MODE_LABELS.index("isolator")
    lat_modes = lvctrl.modes([fl.lateral_min_at_s], isolator_hz=30.0, axis="lateral")
    assert lat_modes.freq_hz[0, k] == pytest.approx(fl.lateral_min_hz)
    every = lvctrl.modes(np.arange(0.0, 90.0, 1.0), isolator_hz=30.0, axis="lateral")
    assert fl.lateral_min_hz <= every["isolator"].min() + 1e-9
    assert fl.ok and fl.floor_hz == 6.0
    summary = passive_result.summary()["lateral"]
    assert summary["envelope_ok"] is True and summary["floor_ok"] is True
    json.dumps(passive_result.summary())


def test_cli_verify_prints_the_lateral_checks(capsys):
    assert cli_main(["verify", str(DESIGNS / "passive_30hz.toml"), "--span", "40:55"]) == 0
    out = capsys.readouterr().out
    assert "peak payload-top displacement" in out and "25.4 mm fairing envelope: HOLDS" in out
    assert "6 Hz GN&C floor: HOLDS" in out


def test_soft_isolator_violates_the_gnc_floor(tmp_path, capsys):
    # the thesis's reason for starting at 25 Hz: a 13.2 Hz axial isolator (the first LV mode)
    # puts the payload's rocking on its ring below 6 Hz
    text = open(str(DESIGNS / "passive_30hz.toml")).read().replace("freq_hz = 30.0", "freq_hz = 13.2")
    path = tmp_path / "soft.toml"
    path.write_text(text)
    fl = isolator_floor(lvctrl.load_design(path), (0.0, 30.0), VEH)
    assert fl.lateral_min_hz < 6.0 < fl.axial_min_hz and not fl.ok
    cli_main(["verify", str(path), "--span", "10:12"])
    assert "GN&C floor: VIOLATED" in capsys.readouterr().out


def test_envelope_violation_is_reported():
    tight = VEH.replace(lateral=dataclasses.replace(VEH.lateral, envelope_m=1e-6))
    res = verify(str(DESIGNS / "passive_30hz.toml"), span_s=(26.0, 28.0), vehicle=tight)
    assert res.lateral.peak_payload_top_m > 1e-6 and not res.lateral.envelope_ok


def test_rocking_control_reduces_the_payload_top_motion(flight):
    k0, k1 = int(round(20.0 / TS)), int(round(30.0 / TS))
    draws = _draws(k0, k1, 5, None)
    gust = gust_for(14.0, 2.0e4, 27.0)
    plain = simulate_design(lvctrl.load_design(str(DESIGNS / "pid_32hz.toml")), flight, draws, 20.0,
                            axis='lateral', gust=gust)
    damped = simulate_design(lvctrl.load_design(str(DESIGNS / "pid_32hz_rocking.toml")), flight, draws, 20.0,
                             axis='lateral', gust=gust)
    assert _rms(damped["payload_top_m"]) < 0.6 * _rms(plain["payload_top_m"])
    assert np.max(np.abs(damped["payload_top_m"])) < np.max(np.abs(plain["payload_top_m"]))
    assert _rms(plain["actuator_n"]) == 0.0 < _rms(damped["actuator_n"])


def test_same_seed_same_numbers(flight):
    d = lvctrl.load_design(str(DESIGNS / "passive_30hz.toml"))
    draws = _draws(0, 800, 7, None)
    a = simulate_design(d, flight, draws, 0.0, axis='lateral')
    b = simulate_design(d, flight, _draws(0, 800, 7, None), 0.0, axis='lateral')
    np.testing.assert_array_equal(a.record, b.record)


def test_gust_lasts_half_a_period_of_the_rocking_mode():
    d = lvctrl.load_design(str(DESIGNS / "passive_30hz.toml"))
    g = design_gust(d, VEH)
    f = lvctrl.modes([VEH.lateral.gust_start_s], isolator_hz=30.0, axis="lateral")["isolator"][0]
    assert g.duration_s == pytest.approx(0.5 / f)
    assert g.force_n == VEH.lateral.gust_force_n and g.t_start_s == VEH.lateral.gust_start_s


def test_unstable_lateral_loop_reports_when_it_diverged():
    d = lvctrl.load_design(str(DESIGNS / "passive_30hz.toml"))
    # a PPF on the rocking angle with a normalised gain of 3: statically unstable
    bad = dataclasses.replace(d, lateral=LateralControl(
        sensor="rocking", controller_type="ppf",
        controller=PPFSpec(filters=(PPFFilter(freq_hz=20.0, damping_ratio=0.1, gain=3.0),))))
    res = verify(bad, span_s=(20.0, 30.0))
    lat = res.lateral
    assert lat.diverged_at_s is not None and 20.0 <= lat.diverged_at_s < 30.0
    assert not lat.envelope_ok
    assert np.all(np.isfinite(lat.record.record))


def test_lateral_limiter_holds_the_headroom(flight):
    # a 60 N headroom (far below the loop's demand): the sampled limiter holds |u| at it
    d = lvctrl.load_design(str(DESIGNS / "pid_32hz_rocking.toml"))
    k0, k1 = int(round(26.0 / TS)), int(round(27.0 / TS))
    draws = _draws(k0, k1, 2, None)
    gust = gust_for(14.0, 2.0e4, 26.5)
    free = simulate_design(d, flight, draws, 26.0, axis='lateral', gust=gust)
    room = np.full(k1 - k0, 60.0)
    held = simulate_design(d, flight, draws, 26.0, axis='lateral', gust=gust, limits=room)
    u = held["actuator_n"]
    assert held.saturated.any() and not held.saturated.all()
    np.testing.assert_allclose(np.abs(u[held.saturated]), 60.0, rtol=1e-12)
    first = int(np.argmax(held.saturated))
    # before the first saturated hold the two runs are the same system
    np.testing.assert_allclose(held.record[:first], free.record[:first], rtol=1e-12, atol=1e-15)
    assert np.max(np.abs(free["actuator_n"])) > 60.0
    with pytest.raises(ValueError, match="limits"):
        simulate_design(d, flight, draws, 26.0, axis='lateral', gust=gust, limits=np.full(3, 1.0))


def test_verify_keeps_each_actuator_within_half_the_limit():
    from lvctrl.sim._loops.lateral import actuator_headroom

    # each ring actuator carries F/2 +- u: the closed form of the headroom
    np.testing.assert_allclose(actuator_headroom(np.array([0.0, 2000.0, -6000.0, 7000.0]), 6000.0),
                               [3000.0, 2000.0, 0.0, 0.0])
    assert actuator_headroom(np.zeros(3), None) is None
    res = verify(str(DESIGNS / "pid_32hz_rocking.toml"), span_s=(25.0, 35.0))
    lat = res.lateral
    half = 0.5 * np.asarray(res.records.actuator_n)
    u = lat.record["actuator_n"]
    per = np.max(np.maximum(np.abs(half + u), np.abs(half - u)))
    assert per == pytest.approx(lat.per_actuator_peak_n)
    assert lat.per_actuator_limit_n == 3000.0 and per <= 3000.0 * (1 + 1e-9) and lat.actuators_ok
