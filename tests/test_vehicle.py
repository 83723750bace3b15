"""The vehicle file: defaults from Table 1, and clear errors for bad files."""

import re

import pytest

import lvctrl
from lvctrl import load_vehicle
from lvctrl.errors import FileFormatError


def test_default_vehicle_matches_table1():
    veh = load_vehicle()
    assert [s.name for s in veh.stages] == ["stage1", "stage2", "stage3", "stage4"]
    # Table 1: stage totals 53020 / 14020 / 3370 / 985 kg, fairing 205 kg
    assert veh.stack_mass_kg == pytest.approx(71600.0)  # Simulink Mass Flow IC "71600"
    assert veh.liftoff_mass_kg == pytest.approx(73380.0)
    # mdot * burn time equals the propellant load (598.8834 * 81.5 = 48809.0)
    for st in veh.stages:
        assert st.burned_kg == pytest.approx(st.propellant_kg, rel=1e-4)
    assert veh.end_s == 764.0  # st3ig + 129, the last Simulink mass step


def _write(tmp_path, text, name="bad.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_missing_key_names_file_and_key(tmp_path, thesis_text):
    path = _write(tmp_path, thesis_text.replace("case_wall_m = 0.0063\n", "", 1))
    with pytest.raises(FileFormatError, match=re.escape(f"{path}: [stages[0]] case_wall_m: missing")):
        load_vehicle(path)


def test_unknown_key_lists_allowed_keys(tmp_path, thesis_text):
    text = thesis_text.replace("[payload]\n", "[payload]\ncolour_kg = 1.0\n", 1)
    path = _write(tmp_path, text)
    with pytest.raises(FileFormatError, match=r"\[payload\] colour_kg: unknown key; allowed keys are "
                       r"diameter_m, length_m, mass_kg"):
        load_vehicle(path)


def test_negative_mass(tmp_path, thesis_text):
    text = thesis_text.replace("total_mass_kg = 53020.0", "total_mass_kg = -53020.0", 1)
    path = _write(tmp_path, text)
    with pytest.raises(FileFormatError, match=r"\[stages\[0\]\]: total_mass_kg: got -53020.0; allowed: > 0"):
        load_vehicle(path)


def test_overlapping_burns(tmp_path, thesis_text):
    # stage 2 ignites at 70 s while stage 1 burns until 81.5 s
    text = thesis_text.replace("ignition_s = 81.5", "ignition_s = 70.0", 1)
    path = _write(tmp_path, text)
    with pytest.raises(FileFormatError, match=r"stages\[1\]\.ignition_s: got 70.0; allowed: >= burn-out "
                       r"of stage1 at 81.5 s \(burns may not overlap\)"):
        load_vehicle(path)


def test_burnout_after_next_ignition(tmp_path, thesis_text):
    # stage 2 burns out at 154.7 s; a stage-3 ignition at 150 s comes before it
    text = thesis_text.replace("ignition_s = 166.8", "ignition_s = 150.0", 1)
    path = _write(tmp_path, text)
    with pytest.raises(FileFormatError, match=r"stages\[2\]\.ignition_s: got 150.0; allowed: >= burn-out "
                       r"of stage2 at 154.7 s"):
        load_vehicle(path)


def test_wrong_type_and_bad_toml(tmp_path, thesis_text):
    path = _write(tmp_path, thesis_text.replace("mass_kg = 1780.0", 'mass_kg = "heavy"', 1))
    with pytest.raises(FileFormatError, match=r"\[payload\] mass_kg: got 'heavy'; expected a number"):
        load_vehicle(path)
    path = _write(tmp_path, "this is [not toml", "broken.toml")
    with pytest.raises(FileFormatError, match="broken.toml: toml: not valid TOML"):
        load_vehicle(path)


def test_missing_vehicle_file(tmp_path):
    missing = tmp_path / "nope.toml"
    with pytest.raises(FileNotFoundError, match=re.escape(f"vehicle file '{missing}' does not exist")):
        load_vehicle(missing)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        lvctrl.plant_at(10.0, vehicle=missing)


def test_negative_covariance(tmp_path, thesis_text):
    text = thesis_text.replace("aero_covariance = 5.0e5", "aero_covariance = -5.0e5", 1)
    with pytest.raises(FileFormatError, match=r"\[environment\]: aero_covariance: got -500000.0; allowed: >= 0"):
        load_vehicle(_write(tmp_path, text))


def test_user_vehicle_file_round_trip(tmp_path, thesis_text):
    # a user's heavier payload flows through to the plant
    text = thesis_text.replace("mass_kg = 1780.0", "mass_kg = 2780.0", 1)
    veh = load_vehicle(_write(tmp_path, text, "heavy.toml"))
    assert veh.payload.component_kg == 2779.0
    assert lvctrl.model.component_masses(0.0, veh).total_kg == pytest.approx(74380.0)


def test_negative_thrust(tmp_path, thesis_text):
    text = thesis_text.replace("thrust_sl_n = 1313900.0", "thrust_sl_n = -1313900.0", 1)
    with pytest.raises(FileFormatError, match=r"\[stages\[0\]\]: thrust_sl_n: got -1313900.0; allowed: >= 0"):
        load_vehicle(_write(tmp_path, text))
