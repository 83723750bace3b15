"""The physical payload accelerometer as a sensor, and the washout before a controller
(issue 13, item 5)."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import lvctrl
from lvctrl.design._controllers import build_controller, controller_realization, load_design
from lvctrl.design._files import read_design, write_design
from lvctrl.design._parts import SensorSpec
from lvctrl.design._registry import with_washout

DESIGNS = Path(__file__).resolve().parents[1] / "designs"  # the tests run from any folder


def test_washout_is_the_controller_times_s_over_s_plus_w():
    # with_washout(K, f): at every frequency K(jw) * jw / (jw + 2 pi f), the product taken
    # apart from the composed matrices
    d = load_design(str(DESIGNS / "pid_32hz.toml"))
    k = controller_realization(d)
    kw = with_washout(k, 5.0)
    w = 2 * np.pi * np.array([0.1, 1.0, 5.0, 32.0, 150.0])
    a = 2 * np.pi * 5.0

    def freq(r, s):
        return (r.C @ np.linalg.solve(s * np.eye(r.A.shape[0]) - r.A, r.B) + r.D)[0, 0]

    for wi in w:
        s = 1j * wi
        assert freq(kw, s) == pytest.approx(freq(k, s) * s / (s + a), rel=1e-10)
    assert kw.input_labels == k.input_labels and kw.state_labels[0] == "washout"


def test_the_physical_accelerometer_needs_a_washout_on_the_flight():
    # pid_32hz's gains on the physical accelerometer: without a washout the quasi-static
    # thrust acceleration holds the force at its limit (the issue: 97.6 % of the holds);
    # the shipped design with its 5 Hz washout flies within the 5 % a stable loop may spend
    # there, its payload RMS within 10 % of the CM-relative sensor's
    d = load_design(str(DESIGNS / "pid_32hz.toml"))
    raw = dataclasses.replace(d, sensor=SensorSpec("payload_accel_meas"), name="raw")
    r_raw = lvctrl.verify(raw, lateral=False)
    assert r_raw.saturated_fraction == pytest.approx(0.976, abs=0.005) and not r_raw.stable
    shipped = load_design(str(DESIGNS / "pid_32hz_accelerometer.toml"))
    assert shipped.sensor == SensorSpec("payload_accel_meas", 5.0)
    r = lvctrl.verify(shipped, lateral=False)
    assert r.stable and r.saturated_fraction < 0.05
    assert r.payload_rms_g == pytest.approx(lvctrl.verify(d, lateral=False).payload_rms_g, rel=0.10)
    assert build_controller(shipped).input_labels == ["payload_accel_meas_m_s2"]


def test_sensor_table_validation_and_round_trip(tmp_path):
    for table, msg in (({"kind": "payload_accel_meas", "washout_hz": -1.0}, r"washout_hz: got -1"),
                       ({"kind": "state", "washout_hz": 2.0}, r"washout_hz: got 2.*allowed: 0 with the full-state"),
                       ({"kind": "accelerometer"}, r"kind: got 'accelerometer'")):
        with pytest.raises(ValueError, match=msg):
            SensorSpec(**table)
    d = load_design(str(DESIGNS / "pid_32hz_accelerometer.toml"))
    write_design(d, tmp_path / "d.toml")
    again = read_design(tmp_path / "d.toml")
    assert again.sensor == d.sensor and again.controller == d.controller
