"""Design files and the controllers built from them."""

import dataclasses
import glob
import re
from pathlib import Path

import control
import numpy as np
import pytest

import lvctrl
import lvctrl.errors
from lvctrl.design import _analysis as analysis
from lvctrl.design._controllers import (
    build_controller,
    closed_loop,
    design_from_dict,
    design_plant,
    load_design,
    lqr_gain,
    pid_controller,
    place_ppf,
    ppf_controller,
    ppf_normalised_gain,
)
from lvctrl.design._files import design_to_toml
from lvctrl.design._frozen import listing_closed_loop
from lvctrl.design._specs import PIDSpec, PPFFilter, PPFSpec
from lvctrl.model._listings import sscont3ppf

DESIGNS = sorted(glob.glob(str(Path(__file__).resolve().parents[1] / "designs" / "*.toml")))
SHIPPED = {"baseline", "passive_30hz", "ppf_thesis_32hz", "pid_32hz", "lqg_32hz", "pid_32hz_rocking"}
BASE = {"name": "t", "design_time_s": 27.0, "isolator": {"freq_hz": 32.0, "damping_ratio": 0.01}}


def test_every_required_design_ships():
    assert SHIPPED <= {Path(p).stem for p in DESIGNS}


@pytest.mark.parametrize("path", DESIGNS, ids=lambda p: Path(p).stem)
def test_packaged_copies_are_the_design_files(path):
    # the package carries designs/ for lvctrl.designs.shipped_design (sweep templates)
    from importlib import resources

    packaged = resources.files("lvctrl") / "data" / "designs" / Path(path).name
    assert packaged.read_text() == Path(path).read_text()
    from lvctrl.design._controllers import shipped_design

    assert shipped_design(Path(path).stem).controller == load_design(path).controller


@pytest.mark.parametrize("path", DESIGNS, ids=lambda p: Path(p).stem)
def test_shipped_designs_are_stable_at_their_design_instant(path):
    d = load_design(path)
    assert np.max(closed_loop(d).poles().real) < 0
    # and the file round-trips through the writer
    assert design_from_dict(__import__("tomllib").loads(design_to_toml(d)), "x") .controller \
        == d.controller


def test_ppf_thesis_in_listing_convention_has_sscont3ppf_eigenvalues():
    d = load_design([p for p in DESIGNS if p.endswith("ppf_thesis_32hz.toml")][0])
    mine = np.sort_complex(listing_closed_loop(d).poles())
    ref = np.sort_complex(sscont3ppf(32.0)[1].poles())
    np.testing.assert_allclose(mine, ref, rtol=1e-12)


def test_lqr_gain_equals_control_lqr_on_the_same_matrices():
    d = design_from_dict({**BASE, "sensor": {"kind": "state"},
                          "controller": {"type": "lqr", "w_payload_accel": 1.0, "w_sub_accel": 0.1,
                                         "w_stroke": 1e4, "w_force": 1e-6}})
    plant = design_plant(d)
    o, i = plant.output_labels.index, plant.input_labels.index
    rows = [o("a_payload_m_s2"), o("a_sub_m_s2"), o("stroke_m")]
    cz, dz = plant.C[rows], plant.D[rows][:, [i("actuator_n")]]
    w = np.diag([1.0, 0.1, 1e4])
    q = cz.T @ w @ cz
    k_ref, _, _ = control.lqr(plant.A, plant.B[:, [i("actuator_n")]], (q + q.T) / 2,
                              dz.T @ w @ dz + 1e-6, cz.T @ w @ dz)
    np.testing.assert_allclose(lqr_gain(plant, d.controller), k_ref, rtol=1e-10)
    assert np.max(closed_loop(d).poles().real) < 0


def test_pid_transfer_function_closed_form():
    spec = PIDSpec(kp=80.0, ki=4e4, kd=0.1, derivative_filter_hz=150.0, integrator_leak_hz=0.5)
    k = pid_controller(spec, "a_payload_m_s2")
    w = 2 * np.pi * np.array([0.3, 5.0, 32.0, 120.0])
    s = 1j * w
    wf, wl = 2 * np.pi * 150.0, 2 * np.pi * 0.5
    expected = -(80.0 + 4e4 / (s + wl) + 0.1 * s * wf / (s + wf))
    np.testing.assert_allclose(k.frequency_response(w).complex.ravel(), expected, rtol=1e-10)


def test_ppf_transfer_function_and_normalised_gain_closed_form():
    spec = PPFSpec(filters=(PPFFilter(30.0, 0.1, 0.3), PPFFilter(13.0, 0.05, 0.2)))
    k_ip = (2 * np.pi * 32.0) ** 2 * 1779.0
    k = ppf_controller(spec, k_ip, "stroke_m")
    w = 2 * np.pi * np.array([1.0, 13.0, 30.0, 80.0])
    s = 1j * w
    expected = k_ip * sum(f.gain * (2 * np.pi * f.freq_hz) ** 2 /
                          (s**2 + 2 * f.damping_ratio * 2 * np.pi * f.freq_hz * s +
                           (2 * np.pi * f.freq_hz) ** 2) for f in spec.filters)
    np.testing.assert_allclose(k.frequency_response(w).complex.ravel(), expected, rtol=1e-10)
    # on the stroke sensor G_yu(0) = 1 / k_IP, so gamma is the sum of the gains
    d = design_from_dict({**BASE, "sensor": {"kind": "stroke"},
                          "controller": {"type": "ppf", "filters": [
                              {"freq_hz": 30.0, "damping_ratio": 0.1, "gain": 0.3},
                              {"freq_hz": 13.0, "damping_ratio": 0.05, "gain": 0.2}]}})
    assert ppf_normalised_gain(d) == pytest.approx(0.5, rel=1e-9)


def test_ppf_static_stability_boundary():
    # gamma > 1: a real closed-loop pole crosses into the right half-plane (static divergence)
    def design(g):
        return design_from_dict({**BASE, "sensor": {"kind": "stroke"}, "controller": {
            "type": "ppf", "filters": [{"freq_hz": 30.0, "damping_ratio": 0.2, "gain": g}]}})

    ok = design(0.9)
    assert ppf_normalised_gain(ok) == pytest.approx(0.9)
    assert np.max(closed_loop(ok).poles().real) < 0
    bad_ctrl = ppf_controller(PPFSpec((PPFFilter(30.0, 0.2, 1.1),)), (2 * np.pi * 32) ** 2 * 1779,
                              "stroke_m")
    poles = closed_loop(ok, controller=bad_ctrl).poles()
    assert np.any((poles.real > 0) & (np.abs(poles.imag) < 1e-6))


def _write(tmp_path, text):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    return p


GOOD = """name = "x"
design_time_s = 27.0
[isolator]
freq_hz = 32.0
damping_ratio = 0.01
[sensor]
kind = "stroke"
[controller]
type = "ppf"
[[controller.filters]]
freq_hz = 30.0
damping_ratio = 0.1
gain = 0.3
"""


@pytest.mark.parametrize("old, new, message", [
    ('type = "ppf"', 'type = "fuzzy"',
     r"\[controller\] type: got 'fuzzy'; allowed: none, pid, ppf, lqr, lqg, statespace"),
    ("gain = 0.3", "gain = 1.2", r"\[controller\] filters: normalised PPF gain 1.2 >= 1; allowed: < 1"),
    ("freq_hz = 30.0", "freq_hz = -30.0",
     r"\[controller.filters\[0\]\]: freq_hz: got -30.0; allowed: 0.1 <= f <= 10000 Hz"),
    ("freq_hz = 32.0", "freq_hz = -32.0", r"\[isolator\]: freq_hz: got -32.0; allowed: 0.1 <= f <= 10000 Hz"),
    ('kind = "stroke"', 'kind = "payload_accel"',
     r"\[sensor\] kind: got 'payload_accel', which a ppf controller cannot use; allowed: stroke, payload_position"),
    ("damping_ratio = 0.01", "damping_ratio = 0.01\ncolour = 3",
     r"\[isolator\] colour: unknown key; allowed keys are damping_ratio, freq_hz"),
    ("design_time_s = 27.0", "design_time_s = 900.0", r"design_time_s: got 900 s, outside the flight"),
])
def test_bad_design_files(tmp_path, old, new, message):
    path = _write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(lvctrl.errors.FileFormatError, match=re.escape(str(path)) + ".*" + message):
        load_design(path)


def test_missing_design_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="design file '.*nope.toml' does not exist"):
        load_design(tmp_path / "nope.toml")


def test_place_ppf_on_named_modes():
    d = load_design([p for p in DESIGNS if p.endswith("passive_30hz.toml")][0])
    spec = place_ppf(d, ("lv1", "isolator"), gain=0.2)
    hist = lvctrl.modes([27.0], isolator_hz=30.0, damping_ratio=0.01)
    assert [f.freq_hz for f in spec.filters] == pytest.approx([hist["lv1"][0], hist["isolator"][0]])
    with pytest.raises(ValueError, match="modes: got 'lv9'"):
        place_ppf(d, ("lv9",))


def test_margins_match_a_dense_frequency_sweep():
    d = load_design([p for p in DESIGNS if p.endswith("lqg_32hz.toml")][0])
    m = analysis.stability_margins(d)
    from lvctrl.design._frozen import loop_transfer

    loop = loop_transfer(d)
    w = 2 * np.pi * np.geomspace(0.05, 400, 200001)
    ell = loop.frequency_response(w).complex.ravel()
    cross = np.nonzero(np.diff(np.sign(np.abs(ell) - 1)))[0]
    pm = min(180 - abs(np.angle(ell[k], deg=True)) for k in cross)
    assert m["phase_margin_deg"] == pytest.approx(pm, abs=0.2)
    ang = np.angle(ell)
    pcross = np.nonzero((np.diff(np.sign(ang)) != 0) & (np.abs(ang[:-1]) > 3))[0]
    gm = min((-20 * np.log10(abs(ell[k])) for k in pcross), default=np.inf)  # none: infinite
    assert m["gain_margin_db"] == pytest.approx(gm, abs=0.05)


def test_passive_transmissibility_closed_form():
    # payload (1780 kg incl. 1 kg sub) on the isolator over the Inert: SDOF base excitation
    # T = |1 + 2 j zeta r| / |1 - r^2 + 2 j zeta r|, r = f / f_n
    d = load_design([p for p in DESIGNS if p.endswith("passive_30hz.toml")][0])
    f = np.array([2.0, 20.0, 90.0])
    t_p, t_s = analysis.transmissibility(d, f)
    fn = 30.0 * np.sqrt(1779.0 / 1780.0)
    r = f / fn
    expected = np.abs(1 + 2j * 0.01 * r) / np.abs(1 - r**2 + 2j * 0.01 * r)
    np.testing.assert_allclose(t_p, expected, rtol=0.02)
    # the 1 kg sub-component on its 50 Hz spring rides the payload: times 1 / (1 - (f/50)^2)
    assert t_s[0] == pytest.approx(expected[0] / (1 - (2.0 / 50.0) ** 2), rel=1e-3)


def test_pole_table_labels_follow_the_root_locus():
    d = load_design([p for p in DESIGNS if p.endswith("pid_32hz.toml")][0])
    rows = analysis.pole_table(d)
    labels = [r.label for r in rows]
    for mode in ("lv1", "lv2", "isolator", "sub"):
        assert labels.count(mode) == 1
    assert labels.count("ctrl") == build_controller(d).nstates  # one real pole each here
    passive = analysis.pole_table(load_design([p for p in DESIGNS if p.endswith("passive_30hz.toml")][0]))
    hist = lvctrl.modes([27.0], isolator_hz=30.0, damping_ratio=0.01)
    for r in passive:
        assert r.freq_hz == pytest.approx(hist[r.label][0], rel=1e-9)


def test_robustness_table_flags_instability():
    d = load_design([p for p in DESIGNS if p.endswith("pid_32hz.toml")][0])
    rows = analysis.robustness(d, times=[0.0, 27.0, 60.0, 85.0])
    assert [r.t_s for r in rows] == [0.0, 27.0, 60.0, 85.0] and all(r.stable for r in rows)
    # the same PID with its sign flipped (positive acceleration feedback) goes unstable
    flipped = dataclasses.replace(d, controller=dataclasses.replace(d.controller, kp=0.0, kd=0.0))
    ctrl = build_controller(flipped)
    ctrl = control.ss(ctrl.A, ctrl.B, -ctrl.C, -ctrl.D, inputs=ctrl.input_labels,
                      outputs=ctrl.output_labels)
    assert np.max(closed_loop(d, controller=ctrl).poles().real) > 0


def test_shipped_pid_meets_its_documented_tuning():
    # designs/pid_32hz.toml: PM >= 45 deg and RMS force <= 2000 N (limit at 3 sigma),
    # payload RMS below the passive isolator at the same frequency
    d = load_design([p for p in DESIGNS if p.endswith("pid_32hz.toml")][0])
    assert analysis.stability_margins(d)["phase_margin_deg"] >= 45.0
    rms = analysis.frozen_rms(d, outputs=("a_payload_g", "actuator_n"))
    assert rms["actuator_n"] <= 2000.0 * 1.001
    passive = dataclasses.replace(d, controller_type="none", controller=None)
    assert rms["a_payload_g"] < analysis.frozen_rms(passive)["a_payload_g"]


# -- the [lateral] table: a controller on the differential actuators -----------------------

LATERAL_PID = {"sensor": "rocking_rate",
               "controller": {"type": "pid", "kp": 5.4e4, "ki": 0.0, "kd": 0.0,
                              "derivative_filter_hz": 200.0}}
PASSIVE = {**BASE, "sensor": {"kind": "payload_accel"}, "controller": {"type": "none"}}


def test_lateral_table_round_trips_and_damps_the_rocking_mode():
    from lvctrl.design._analysis import lateral_report

    d = design_from_dict({**PASSIVE, "lateral": LATERAL_PID})
    again = design_from_dict(__import__("tomllib").loads(design_to_toml(d)), "x")
    assert again.lateral == d.lateral
    rep = lateral_report(d)
    # rate feedback through the couple 2 r u adds the rotational damper c = 2 r kp:
    # zeta = c / (2 sqrt(K_rot J)) with J = K_rot / omega^2 -> c omega / (2 K_rot)
    from lvctrl.model._lateral import lateral_chain

    chain = lateral_chain(27.0, isolator_hz=32.0, damping_ratio=0.01)
    k_rot = chain.stiffness_n_m[2]
    w = 2 * np.pi * rep["rocking_open_hz"]
    zeta_added = 2 * 0.65 * 5.4e4 * w / (2 * k_rot)
    assert rep["stable"]
    assert rep["rocking_closed_zeta"] == pytest.approx(rep["rocking_open_zeta"] + zeta_added, rel=0.15)
    assert rep["phase_margin_deg"] > 60


def test_lateral_lqg_and_ppf_build_and_stabilise():
    from lvctrl.design._controllers import build_controller, closed_loop

    lqg = design_from_dict({**PASSIVE, "lateral": {
        "sensor": "rocking", "controller": {
            "type": "lqg", "w_payload_accel": 1.0, "w_sub_accel": 0.0, "w_stroke": 1e6,
            "w_force": 1e-8, "motor_noise_psd": 1e6, "aero_noise_psd": 1e8,
            "sensor_noise_psd": 1e-14}}})
    k = build_controller(lqg, axis="lateral")
    assert k.nstates == 8 and tuple(k.input_labels) == ("rocking_rad",)
    assert np.max(closed_loop(lqg, axis="lateral").poles().real) < 0
    ppf = design_from_dict({**PASSIVE, "lateral": {
        "sensor": "rocking", "controller": {
            "type": "ppf", "filters": [{"freq_hz": 14.0, "damping_ratio": 0.3, "gain": 0.3}]}}})
    assert np.max(closed_loop(ppf, axis="lateral").poles().real) < 0


@pytest.mark.parametrize("lateral, key, allowed", [
    ({"sensor": "yaw", "controller": LATERAL_PID["controller"]}, r"\[lateral\] sensor",
     "rocking, rocking_rate, payload_top, state"),
    ({"sensor": "rocking", "controller": {"type": "none"}}, r"\[lateral.controller\] type",
     "pid, ppf, lqr, lqg, statespace"),
    ({"sensor": "rocking", "gain": 1.0, "controller": LATERAL_PID["controller"]},
     r"\[lateral\] gain", "controller, sensor"),
    ({"sensor": "rocking", "controller": {"type": "pid", "kp": -1.0, "ki": 0.0, "kd": 0.0,
                                          "derivative_filter_hz": 200.0}},
     r"\[lateral.controller\]", ">= 0"),
    # PPF with a normalised gain of 3 on the ring: statically unstable at the design instant
    ({"sensor": "rocking", "controller": {"type": "ppf", "filters": [
        {"freq_hz": 20.0, "damping_ratio": 0.1, "gain": 3.0}]}}, r"\[lateral.controller\]",
     "stabilising"),
])
def test_bad_lateral_tables_name_the_key(lateral, key, allowed):
    with pytest.raises(lvctrl.errors.FileFormatError, match=key) as err:
        design_from_dict({**PASSIVE, "lateral": lateral}, "my_design.toml")
    assert "my_design.toml" in str(err.value) and allowed in str(err.value)


def test_lateral_lqr_is_control_lqr_on_the_lateral_plant():
    from lvctrl.design._controllers import build_controller, closed_loop, design_plant

    weights = {"w_payload_accel": 1.0, "w_sub_accel": 0.0, "w_stroke": 1e6, "w_force": 1e-7}
    d = design_from_dict({**PASSIVE, "lateral": {"sensor": "state",
                                                 "controller": {"type": "lqr", **weights}}})
    plant = design_plant(d, axis="lateral")
    o, i = plant.output_labels.index, plant.input_labels.index
    # independent: the performance rows taken by name, control.lqr called directly
    rows = [o("ay_payload_m_s2"), o("ay_sub_m_s2"), o("rocking_rad")]
    cz, dz = plant.C[rows], plant.D[rows][:, [i("actuator_n")]]
    w = np.diag([1.0, 0.0, 1e6])
    q = cz.T @ w @ cz
    k_ref, _, _ = control.lqr(plant.A, plant.B[:, [i("actuator_n")]], (q + q.T) / 2,
                              dz.T @ w @ dz + 1e-7, cz.T @ w @ dz)
    k = build_controller(d, axis="lateral")
    np.testing.assert_allclose(-k.D, k_ref, rtol=1e-8)
    assert np.max(closed_loop(d, axis="lateral").poles().real) < 0
    with pytest.raises(lvctrl.errors.FileFormatError,
                       match=r"\[lateral\] sensor: got 'rocking' for a lqr controller; allowed: state"):
        design_from_dict({**PASSIVE, "lateral": {"sensor": "rocking",
                                                 "controller": {"type": "lqr", **weights}}}, "x")


def test_a_design_file_is_kept_loaded_until_it_changes(tmp_path):
    # issue 37: verify("designs/x.toml") in a notebook parsed and checked the file on every call;
    # load_design keeps it by path, modification time and size, and reads it again once it changes
    import shutil

    from lvctrl.design._controllers import LOADED_DESIGNS, load_design

    path = tmp_path / "pid.toml"
    shutil.copy(Path(__file__).resolve().parents[1] / "designs" / "pid_32hz.toml", path)
    first = load_design(path)
    assert load_design(path) is first  # kept: the same object
    text = path.read_text()
    kp = first.controller.kp
    path.write_text(re.sub(r"^kp = [0-9.]+", f"kp = {2 * kp!r}", text, count=1, flags=re.M))
    again = load_design(path)
    assert again is not first and again.controller.kp == 2 * kp  # the file's new value, read again
    lvctrl.clear_caches()
    assert len(LOADED_DESIGNS) == 0 and load_design(path) is not again  # forgotten: read again
