"""Your own payload on the thesis launcher: three lines of a vehicle file over a Nastran OP4
file, the isolator given as a frequency or as a spring."""

import copy
import math
import tomllib
import warnings
from importlib import resources

import numpy as np
import pytest

import lvctrl
import lvctrl.errors
from lvctrl._cli import main
from lvctrl._provenance import DefaultsWarning
from lvctrl.design._controllers import resolve_design, shipped_design
from lvctrl.model._vehicle import vehicle_from_dict

THESIS = tomllib.loads((resources.files("lvctrl") / "data" / "thesis.toml").read_text())


def _payload(mass_deck_kg=279.0, mass_base_kg=1500.0):
    """A three-DoF payload: a primary structure at the interface, a deck at 38 Hz on it and
    the thesis's 1 kg sub-component at 50 Hz on the deck (physical coordinates)."""
    kd, ks = (2 * np.pi * 38.0) ** 2 * mass_deck_kg, (2 * np.pi * 50.0) ** 2 * 1.0
    m = np.diag([mass_base_kg, mass_deck_kg, 1.0])
    k = np.array([[kd, -kd, 0.0], [-kd, kd + ks, -ks], [0.0, -ks, ks]])
    return m, k


def _write(tmp_path, name, m, k):
    from lvctrl._external import pyyeti

    pyyeti("nastran.op4").write(str(tmp_path / f"{name}.op4"), {"MAA": m, "KAA": k})
    path = tmp_path / f"{name}.toml"
    path.write_text(f'extends = "thesis"\n[chain.payload_matrices]\nfile = "{name}.op4"\n')  # the three lines
    return path


def test_three_lines_put_an_op4_payload_on_the_thesis_launcher(tmp_path):
    m, k = _payload()
    path = _write(tmp_path, "sat", m, k)
    with pytest.warns(DefaultsWarning, match="takes 3 defaults"):  # its lateral properties: said, not silent
        veh = lvctrl.load_vehicle(path)
    # the OP4 round trip: the matrices read are the ones written (the stiffness as lvctrl keeps
    # it, split over the payload's fixed-interface modes: K = R^T diag(k) R)
    p = veh.chain.payload
    np.testing.assert_array_equal(p.mass, m)
    np.testing.assert_allclose(p.rows.T @ np.diag(p.stiffness) @ p.rows, k, rtol=0, atol=1e-9 * np.abs(k).max())
    # the same vehicle written out in full as a [chain] (the thesis's five components' launch
    # vehicle, the matrices inline): the same plant to the last bit
    data = copy.deepcopy(THESIS)
    st = data["structure"]
    data["chain"] = {
        "masses": [{"name": "lower", "component": "lower"}, {"name": "upper", "component": "upper"},
                   {"name": "inert", "component": "inert"}],
        "springs": [{"between": ["lower", "upper"], "name": "lower_upper", "stiffness_n_m": st["k_lower_upper_n_m"],
                     "damping_n_s_m": st["c_lower_upper_n_s_m"]},
                    {"between": ["upper", "inert"], "name": "upper_inert", "stiffness_n_m": st["k_upper_inert_n_m"],
                     "damping_n_s_m": st["c_upper_inert_n_s_m"]},
                    {"between": ["inert", "payload"], "isolator": True}],
        "drag_at": "inert", "thrust_at": "lower"}
    np.savez(tmp_path / "inline.npz", mass=m, stiffness=k)
    data["chain"]["payload_matrices"] = {"file": str(tmp_path / "inline.npz")}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DefaultsWarning)
        full = vehicle_from_dict(data, str(tmp_path / "full.toml"))
    for t in (0.0, 27.0, 90.0):
        a, b = lvctrl.plant_at(t, isolator_hz=30.0, vehicle=veh), lvctrl.plant_at(t, isolator_hz=30.0, vehicle=full)
        for x, y in ((a.A, b.A), (a.B, b.B), (a.C, b.C)):
            np.testing.assert_array_equal(x, y)
    # the payload's fixed-interface modes: the deck at 38 Hz with the sub-component on it (the
    # 2-DoF eigenproblem of the interior, by scipy) are modes of the isolated system's payload
    import scipy.linalg

    w2 = scipy.linalg.eigh(k[1:, 1:], m[1:, 1:], eigvals_only=True)
    np.testing.assert_allclose(veh.chain.payload.mode_hz, np.sqrt(w2) / (2 * np.pi), rtol=1e-12)


def test_a_heavier_payload_flies_heavier_and_sits_lower_on_a_spring(tmp_path):
    m, k = _payload(mass_base_kg=2300.0)
    with pytest.warns(DefaultsWarning):
        veh = lvctrl.load_vehicle(_write(tmp_path, "heavy", m, k))
    # the trajectory's payload is the matrices' rigid-body mass, not the thesis's 1780 kg
    assert veh.payload.mass_kg == pytest.approx(2580.0, rel=1e-12)
    thesis = lvctrl.load_vehicle()
    assert veh.liftoff_mass_kg - thesis.liftoff_mass_kg == pytest.approx(800.0, rel=1e-12)
    # an isolator given as a frequency keeps its frequency (its spring scales with the mass); one
    # given as a spring and a damper keeps them: f = sqrt(k / m) / 2 pi on the heavier payload
    spring = tmp_path / "spring.toml"
    kk, cc = 6.32e7, 7000.0
    spring.write_text(f'name = "spring"\ndesign_time_s = 27.0\n[isolator]\nstiffness_n_m = {kk}\n'
                      f'damping_n_s_m = {cc}\n[sensor]\nkind = "payload_position"\n[controller]\ntype = "none"\n')
    on_thesis = resolve_design(str(spring))
    on_heavy = resolve_design(str(spring), veh)
    assert on_thesis.isolator.freq_hz == pytest.approx(math.sqrt(kk / 1779.0) / (2 * math.pi), rel=1e-12)
    assert on_heavy.isolator.freq_hz == pytest.approx(math.sqrt(kk / 2580.0) / (2 * math.pi), rel=1e-12)
    assert on_heavy.isolator.damping_ratio == pytest.approx(cc / (2 * math.sqrt(kk * 2580.0)), rel=1e-12)
    # a loaded design moved to the other vehicle is evaluated there too
    assert resolve_design(on_thesis, veh).isolator.freq_hz == on_heavy.isolator.freq_hz
    pid = shipped_design("pid_32hz")
    assert resolve_design(pid, veh).isolator.freq_hz == 32.0


def test_design_says_how_the_isolator_is_given_and_names_shipped_designs(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no design file of that name here: the shipped one
    assert main(["design", "pid_32hz"]) == 0
    out = capsys.readouterr().out
    assert "# isolator 32 Hz, damping ratio 0.01 (given as a frequency: k = 7.192e+07 N/m on this " \
           "vehicle's 1779 kg)" in out
    (tmp_path / "s.toml").write_text('name = "s"\ndesign_time_s = 27.0\n[isolator]\nstiffness_n_m = 6.32e7\n'
                                     'damping_n_s_m = 7000.0\n[sensor]\nkind = "payload_position"\n'
                                     '[controller]\ntype = "none"\n')
    assert main(["design", "s.toml"]) == 0
    assert "(given as a spring, k = 6.32e+07 N/m and c = 7000 N s/m" in capsys.readouterr().out
    assert main(["verify", "no_such_design"]) == 2
    assert "design file 'no_such_design' does not exist" in capsys.readouterr().err


def test_a_complex_op4_stiffness_is_refused_not_made_real(tmp_path):
    m, k = _payload()
    path = _write(tmp_path, "cplx", m, k * (1 + 0.02j))  # a hysteretic stiffness k (1 + i g)
    with pytest.raises(lvctrl.errors.FileFormatError, match=r"'KAA' in .*cplx.op4' is complex"):
        lvctrl.load_vehicle(path)
