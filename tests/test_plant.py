"""plant_at: names, the thesis's frequencies, and argument errors."""

import numpy as np
import pytest

import lvctrl
from lvctrl import plant_at


def test_named_signals():
    sys = plant_at(27.0, isolator_hz=29.0)
    assert sys.nstates == 8 and sys.ninputs == 5 and sys.noutputs == len(lvctrl.model.OUTPUTS)
    assert sys.input_labels == ["thrust_n", "motor_noise_n", "drag_n", "aero_noise_n", "actuator_n"]
    assert sys.state_labels[:4] == ["x_lower_m", "x_inert_m", "x_payload_m", "x_sub_m"]
    for name in ("x_upper_m", "a_payload_g", "a_sub_g", "stroke_m", "payload_accel_meas_g"):
        assert name in sys.output_labels


def test_first_lv_mode_at_27s():
    # Acceptance (thesis ch. 3): first LV mode 13.2-13.4 Hz at 27 s with a 29 Hz isolator
    hist = lvctrl.modes([27.0], isolator_hz=29.0)
    assert 13.2 <= hist["lv1"][0] <= 13.4
    wn = np.sort(np.abs(plant_at(27.0, isolator_hz=29.0).poles())) / (2 * np.pi)
    assert 13.2 <= wn[0] <= 13.4


def test_plant_after_staging_uses_stage_two():
    before = plant_at(81.4, isolator_hz=30.0)
    after = plant_at(81.5, isolator_hz=30.0)
    m_after = lvctrl.model.component_masses(81.5)
    assert float(m_after.inert_kg) == 4560.0  # stages 3 + 4 + fairing
    # the lighter inert stack raises the isolator mode: poles change at the drop
    assert not np.allclose(np.sort(np.abs(before.poles())), np.sort(np.abs(after.poles())))


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"isolator_hz": 0.0}, r"isolator_hz: got 0.0; allowed: a frequency 0.1 <= f <= 10000 Hz"),
        ({"isolator_hz": -30.0}, r"isolator_hz: got -30.0; allowed: a frequency 0.1 <= f <= 10000 Hz"),
        ({"damping_ratio": 1.0}, r"damping_ratio: got 1.0; allowed: \[0, 1\)"),
        ({"damping_ratio": -0.01}, r"damping_ratio: got -0.01; allowed: \[0, 1\)"),
    ],
)
def test_bad_arguments(kwargs, message):
    with pytest.raises(ValueError, match=message):
        plant_at(10.0, **kwargs)


@pytest.mark.parametrize("t", [-1.0, 764.0, 900.0])
def test_time_outside_flight(t):
    with pytest.raises(ValueError, match=rf"t: got {t:g} s, outside the flight; allowed: 0 <= t < 764 s"):
        plant_at(t)


def test_array_time_rejected():
    with pytest.raises(ValueError, match="t: got an array of shape .*; allowed: a single time"):
        plant_at(np.array([1.0, 2.0]))
