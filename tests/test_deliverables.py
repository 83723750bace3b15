"""What an engineer hands on: vehicle files that extend another, Nastran payloads, the
controller as C code, and the test specifications (issue 25).

The numbers are checked against independent computations: the full vehicle file a
shorter one replaces, the ``.npz`` payload an OP4 file carries, ``scipy.linalg.eigh`` of the
payload's interior, python-control's discrete-time response, the digital design flown by
lvctrl's own hold maps, and pyyeti's force limit and the standard's numbers.
"""

from __future__ import annotations

import ctypes
import dataclasses
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import lvctrl
from lvctrl._cli import main
from lvctrl._external import pyyeti  # pyyeti's modules, numpy's print options kept
from lvctrl.model._vehicle import vehicle_from_dict

ROOT = Path(__file__).resolve().parents[1]
DESIGNS = ROOT / "designs"
DATA = ROOT / "src" / "lvctrl" / "data"
CC = shutil.which("gcc") or shutil.which("cc")


def _same_plants(a, b, times=(0.0, 27.0, 81.5, 100.0)):
    for t in times:
        pa, pb = lvctrl.plant_at(t, vehicle=a), lvctrl.plant_at(t, vehicle=b)
        for m in "ABCD":
            np.testing.assert_array_equal(getattr(pa, m), getattr(pb, m), err_msg=f"{m} at {t} s")


# -- vehicle files that extend another ----------------------------------------------------
def test_the_shipped_ndof_vehicle_extends_the_thesis_as_its_full_file_did(tmp_path):
    # the full file it replaces: thesis.toml's every table with the ndof file's name and [chain]
    import tomllib

    short = (DATA / "ndof_vehicle.toml").read_text()
    assert 'extends = "thesis"' in short and "[[stages]]" not in short
    full = tomllib.loads((DATA / "thesis.toml").read_text())
    mine = tomllib.loads(short)
    full["name"], full["chain"] = mine["name"], mine["chain"]
    full["chain"]["payload_matrices"]["file"] = str(DATA / "ndof_payload.npz")
    full["chain"]["payload_lateral"]["file"] = str(DATA / "ndof_payload_lateral.npz")
    a = lvctrl.load_vehicle("ndof")
    b = vehicle_from_dict(full, source=str(tmp_path / "full.toml"))
    assert a.name == b.name and a.stages == b.stages and a.environment == b.environment
    _same_plants(a, b)
    # and it flies the same, to the last bit
    ra = lvctrl.verify(DESIGNS / "passive_30hz.toml", vehicle=a, span_s=(25.0, 26.0), lateral=False)
    rb = lvctrl.verify(DESIGNS / "passive_30hz.toml", vehicle=b, span_s=(25.0, 26.0), lateral=False)
    assert ra.payload_rms_g == rb.payload_rms_g and ra.sub_rms_g == rb.sub_rms_g


def test_extends_merges_table_by_table_and_keeps_the_parents_files(tmp_path):
    # one number changed in [structure], the rest the parent's; the parent's payload file is
    # found where the parent is, not beside the child
    child = tmp_path / "stiffer.toml"
    child.write_text('extends = "ndof"\nname = "stiffer"\n[structure]\nk_lower_upper_n_m = 5.0e8\n')
    v = lvctrl.load_vehicle(child)
    ndof = lvctrl.load_vehicle("ndof")
    assert v.name == "stiffer" and v.structure.k_lower_upper_n_m == 5.0e8
    assert v.structure.k_upper_inert_n_m == ndof.structure.k_upper_inert_n_m
    assert v.chain.payload.mode_names == ndof.chain.payload.mode_names
    grand = tmp_path / "grand.toml"
    grand.write_text(f'extends = "{child.name}"\n[payload]\nsub_freq_hz = 55.0\n')
    g = lvctrl.load_vehicle(grand)
    assert g.name == "stiffer" and g.structure.k_lower_upper_n_m == 5.0e8 and g.payload.sub_freq_hz == 55.0


@pytest.mark.parametrize("text, needle", [
    ('extends = "nowhere.toml"\n', "extends: got 'nowhere.toml'"),
    ("extends = 3\n", "extends: got 3; allowed: a shipped vehicle"),
    ('extends = "loop.toml"\n', "more than 8 files extending one another"),
])
def test_a_bad_extends_names_the_file_and_key(text, needle, tmp_path, capsys):
    path = tmp_path / "loop.toml"
    path.write_text(text)
    code = main(["modes", "--vehicle", str(path)])
    err = capsys.readouterr().err
    assert code == 2 and needle in err and str(path) in err and len(err.strip().splitlines()) == 1


# -- Nastran payloads ----------------------------------------------------------------------------
def _op4_vehicle(tmp_path) -> Path:
    """The shipped N-DoF vehicle with its Craig-Bampton payload read from an OP4 file that
    pyyeti's writer made from ``ndof_payload.npz``."""
    op4 = pyyeti("nastran.op4")
    with np.load(DATA / "ndof_payload.npz") as z:
        npz = {k: z[k] for k in z.files}
    op4.write(str(tmp_path / "payload.op4"), ["MAA", "KAA", "ATM"],
              [npz["mass"], npz["stiffness"], npz["recovery"]])
    names = ", ".join(f'"{n}"' for n in npz["mode_names"])
    rec = ", ".join(f'"{n}"' for n in npz["recovery_names"])
    zeta = ", ".join(repr(float(z)) for z in npz["damping_ratio"])
    path = tmp_path / "op4_vehicle.toml"
    path.write_text(f'extends = "ndof"\nname = "ndof, payload from OP4"\n[chain.payload_matrices]\n'
                    f'file = "payload.op4"\nform = "craig-bampton"\nmass = "MAA"\nstiffness = "KAA"\n'
                    f'recovery = "ATM"\nrecovery_names = [{rec}]\nmode_names = [{names}]\ndamping_ratio = [{zeta}]\n')
    return path


def test_an_op4_payload_flies_as_its_npz(tmp_path, capsys):
    path = _op4_vehicle(tmp_path)
    a, b = lvctrl.load_vehicle(path), lvctrl.load_vehicle("ndof")
    for t in (0.0, 50.0):
        pa, pb = lvctrl.plant_at(t, vehicle=a), lvctrl.plant_at(t, vehicle=b)
        for m in "ABCD":
            np.testing.assert_allclose(getattr(pa, m), getattr(pb, m), rtol=1e-12, atol=0)
    ra = lvctrl.verify(DESIGNS / "pid_32hz.toml", vehicle=a, span_s=(25.0, 27.0), lateral=False)
    rb = lvctrl.verify(DESIGNS / "pid_32hz.toml", vehicle=b, span_s=(25.0, 27.0), lateral=False)
    for key in ("payload_rms_g", "sub_rms_g", "actuator_rms_n"):
        assert getattr(ra, key) == pytest.approx(getattr(rb, key), rel=1e-12), key
    # its mass properties print
    assert main(["masses", "--vehicle", str(path), "--step", "90"]) == 0
    out = capsys.readouterr().out
    assert "rigid-body mass r^T M r 1780.0000 kg" in out and "deck" in out and "residual" in out


@pytest.mark.parametrize("table, needle", [
    ('mass = "MXX"', "[chain.payload_matrices] mass: got 'MXX', which"),
    ('stiffness = ""', "[chain.payload_matrices] stiffness: got ''"),
])
def test_an_op4_file_without_the_matrix_named_says_which_it_holds(table, needle, tmp_path, capsys):
    path = _op4_vehicle(tmp_path)
    text = path.read_text().replace('mass = "MAA"', table) if "mass" in table.split()[0] else \
        path.read_text().replace('stiffness = "KAA"', table)
    path.write_text(text)
    assert main(["modes", "--vehicle", str(path)]) == 2
    err = capsys.readouterr().err
    assert needle in err and str(path) in err


def test_a_damaged_op4_file_is_named(tmp_path, capsys):
    path = _op4_vehicle(tmp_path)
    (tmp_path / "payload.op4").write_bytes(b"\x00\x01garbage")
    assert main(["modes", "--vehicle", str(path)]) == 2
    assert "is not a readable OP4 file" in capsys.readouterr().err


def test_payload_checks_are_the_interiors_modes_and_effective_masses():
    from lvctrl.model._payload import payload_checks, payload_from_matrices

    # independent: the interior's modes by scipy with the interface held, and the effective
    # mass L_j^2 of each with L = phi^T M_yx r
    with np.load(DATA / "ndof_payload.npz") as z:
        m, k = z["mass"], z["stiffness"]
    pm = payload_from_matrices(m, k, form="craig-bampton")
    c = payload_checks(pm)
    lam, phi = scipy.linalg.eigh(k[1:, 1:], m[1:, 1:])
    r = np.array([1.0, 0.0, 0.0])
    want = (phi.T @ m[1:, :] @ r) ** 2
    np.testing.assert_allclose(c.mode_hz, np.sqrt(lam) / 2 / np.pi, rtol=1e-12)
    np.testing.assert_allclose(c.effective_mass_kg, want, rtol=1e-10)
    assert c.mass_kg == pytest.approx(1780.0, rel=1e-12)
    # the thesis's payload (1780 kg with its 1 kg sub-component on a 50 Hz spring) as two
    # physical masses: the sub-component's mode carries exactly its 1 kg
    ks = (2 * np.pi * 50.0) ** 2 * 1.0
    c2 = payload_checks(payload_from_matrices(np.diag([1779.0, 1.0]), [[ks, -ks], [-ks, ks]]))
    assert c2.effective_mass_kg == pytest.approx([1.0], rel=1e-12) and c2.mode_hz == pytest.approx([50.0])
    # its apparent mass at the mode is the closed form m_P + m_S (1 + 2 i z r)/(1 - r^2 + 2 i z r)
    c3 = payload_checks(payload_from_matrices(np.diag([1779.0, 1.0]), [[ks, -ks], [-ks, ks]], damping_ratio=0.02))
    r_, z_ = 0.7, 0.02
    closed = 1779.0 + (1 + 2j * z_ * r_) / (1 - r_ ** 2 + 2j * z_ * r_)
    assert c3.apparent_mass_kg(35.0) == pytest.approx(closed, rel=1e-12)
    assert c.fundamental_hz() == pytest.approx(c.mode_hz[0])  # the deck carries 15.6 % of the mass


# -- the controller as flight code --------------------------------------------------------------------
def _compiled(design, tmp_path, **kw):
    from lvctrl.design._export import export_c

    if CC is None:
        pytest.skip("no C compiler")
    h, c = export_c(design, tmp_path, **kw)
    lib = tmp_path / f"{c.stem}.so"
    # the acceptance's flags: any warning is an error
    subprocess.run([CC, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2", "-shared", "-fPIC",
                    "-o", str(lib), str(c)], check=True, capture_output=True, text=True)
    so = ctypes.CDLL(str(lib))
    name = c.stem
    d = ctypes.POINTER(ctypes.c_double)
    for fn, res in (("_output", ctypes.c_double), ("_step", ctypes.c_double), ("_update", None), ("_reset", None)):
        getattr(so, name + fn).restype = res
    so_state = (ctypes.c_double * max(1, int(h.read_text().split(f"{name.upper()}_N_STATES ")[1].split()[0])))
    return so, name, so_state, d


def _drive(so, name, state_type, u, t):
    s = state_type()
    getattr(so, name + "_reset")(ctypes.byref(s))
    out = np.empty(len(u))
    for i, (row, ti) in enumerate(zip(u, t)):
        buf = (ctypes.c_double * len(row))(*row)
        out[i] = getattr(so, name + "_step")(ctypes.byref(s), buf, ctypes.c_double(ti))
    return out


@pytest.mark.parametrize("name", ["pid_32hz", "lqg_32hz", "ppf_thesis_32hz", "pid_32hz_accelerometer"])
def test_exported_c_is_python_controls_discrete_controller(name, tmp_path):
    import control

    from lvctrl.design._export import discrete_controller

    design = lvctrl.load_design(DESIGNS / f"{name}.toml")
    free = dataclasses.replace(design, actuator=lvctrl.design._parts.ActuatorSpec())  # no limit: linear
    so, cname, st, _ = _compiled(free, tmp_path)
    kd = discrete_controller(free)
    rng = np.random.default_rng(7)
    u = rng.standard_normal((2000, kd.ninputs)) * 3.0
    t = 27.0 + np.arange(2000) * kd.dt
    got = _drive(so, cname, st, u, t)
    want = control.forced_response(kd, T=np.arange(2000) * kd.dt, U=u.T).outputs
    np.testing.assert_allclose(got, np.ravel(want), rtol=0, atol=1e-12 * max(1.0, np.max(np.abs(want))))


def test_exported_c_limits_the_force_and_resets(tmp_path):
    so, cname, st, _ = _compiled(DESIGNS / "pid_32hz.toml", tmp_path)
    u = np.full((50, 1), 1.0e4)  # a huge acceleration: the 6 kN limit
    f = _drive(so, cname, st, u, np.zeros(50))
    assert np.max(np.abs(f)) == 6000.0
    again = _drive(so, cname, st, u, np.zeros(50))  # reset: the same sequence again
    np.testing.assert_array_equal(f, again)


def test_an_exported_schedule_interpolates_its_points_in_flight_time(tmp_path):
    from lvctrl.design._export import discrete_controller

    design = lvctrl.load_design(DESIGNS / "lqg_32hz_scheduled.toml")
    so, cname, st, _ = _compiled(dataclasses.replace(design, actuator=lvctrl.design._parts.ActuatorSpec()), tmp_path)
    pts = [p.t_s for p in design.schedule]
    ks = [discrete_controller(design, t_s=t) for t in pts]
    rng = np.random.default_rng(3)
    for t in (pts[0] - 5.0, pts[0], 0.5 * (pts[2] + pts[3]), pts[4] + 0.3 * (pts[5] - pts[4]), pts[-1] + 1.0):
        i = int(np.clip(np.searchsorted(pts, t, side="right") - 1, 0, len(pts) - 1))
        j = min(i + 1, len(pts) - 1)
        w = 0.0 if t <= pts[0] or t >= pts[-1] else (t - pts[i]) / (pts[j] - pts[i])
        mats = {m: (1 - w) * np.asarray(getattr(ks[i], m)) + w * np.asarray(getattr(ks[j], m)) for m in "ABCD"}
        x = rng.standard_normal(ks[0].nstates)
        u = rng.standard_normal(ks[0].ninputs)
        s = st(*x)
        buf = (ctypes.c_double * len(u))(*u)
        y = getattr(so, cname + "_output")(ctypes.byref(s), buf, ctypes.c_double(t))
        assert y == pytest.approx((mats["C"] @ x + mats["D"] @ u).item(), rel=1e-12, abs=1e-9)
        getattr(so, cname + "_update")(ctypes.byref(s), buf, ctypes.c_double(t))
        np.testing.assert_allclose(np.array(s[:]), mats["A"] @ x + mats["B"] @ u, rtol=1e-12, atol=1e-12)


def test_the_compiled_controller_flies_as_the_digital_design(tmp_path):
    # the compiled C in the loop, stepped once per hold as a nonlinear law (python-control
    # nlsys through ctypes), against the same controller discretised at 400 Hz and flown by
    # lvctrl's hold maps as a digital statespace design: every RMS to 1e-9 relative
    import control

    from lvctrl.design._export import discrete_controller

    design = lvctrl.load_design(DESIGNS / "pid_32hz.toml")
    so, cname, st, _ = _compiled(design, tmp_path)
    kd = discrete_controller(design)
    n = kd.nstates

    def upd(t, x, u, params):
        s = st(*x)
        buf = (ctypes.c_double * len(u))(*u)
        getattr(so, cname + "_update")(ctypes.byref(s), buf, ctypes.c_double(t))
        return np.array(s[:n])

    def out(t, x, u, params):
        s = st(*x)
        buf = (ctypes.c_double * len(u))(*u)
        return np.array([getattr(so, cname + "_output")(ctypes.byref(s), buf, ctypes.c_double(t))])

    law = control.nlsys(upd, out, dt=kd.dt, inputs=list(kd.input_labels), outputs=["actuator_n"], states=n)
    span = (24.0, 28.0)
    flown = lvctrl.verify(design, lateral=False, span_s=span,
                          controller=lvctrl.sim.Controllers(axial=law, feedback="positive"))
    spec = lvctrl.design._specs.StateSpaceSpec.from_lti(kd, "positive")
    digital = dataclasses.replace(design, name="pid_32hz_d400", controller_type="statespace", controller=spec)
    ref = lvctrl.verify(digital, lateral=False, span_s=span)
    for key in ("payload_rms_g", "sub_rms_g", "actuator_rms_n", "peak_stroke_m"):
        assert getattr(flown, key) == pytest.approx(getattr(ref, key), rel=1e-9), key
    assert flown.stable and ref.stable


def test_export_command_writes_the_module_and_refuses_a_passive_design(tmp_path, capsys):
    assert main(["export", str(DESIGNS / "pid_32hz.toml"), "--c", str(tmp_path / "fc")]) == 0
    assert sorted(p.name for p in (tmp_path / "fc").iterdir()) == ["pid_32hz.c", "pid_32hz.h"]
    assert main(["export", str(DESIGNS / "passive_30hz.toml"), "--c", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert "got no axial controller" in err and len(err.strip().splitlines()) == 1


# -- test specifications --------------------------------------------------------------------------------
def test_the_workmanship_minimum_is_the_standards_68_grms():
    from lvctrl.studies._levels import WORKMANSHIP

    # NASA-STD-7001A: 0.01 g^2/Hz at 20 Hz, +3 dB/oct to 0.04 at 80 Hz, flat to 500 Hz, -3 dB/oct to
    # 0.01 at 2000 Hz. Closed form of the area: 0.01/20 (80^2 - 20^2)/2 + 0.04 (500 - 80) + 20 ln 4
    area = 0.01 / 20 * (80 ** 2 - 20 ** 2) / 2 + 0.04 * 420 + 0.04 * 500 * np.log(4)
    assert WORKMANSHIP.grms() == pytest.approx(np.sqrt(area), rel=1e-12)
    assert round(WORKMANSHIP.grms(), 1) == 6.8
    np.testing.assert_allclose(WORKMANSHIP.slopes_db_oct(), [10 * np.log10(4) / 2, 0.0, -10 * np.log10(4) / 2])


def test_an_envelope_never_lies_below_its_spectrum_and_touches_it_at_its_breakpoints():
    from lvctrl.studies._levels import envelope

    rng = np.random.default_rng(11)
    bands = 1000.0 * 2.0 ** (np.arange(-20, 1) / 3.0)
    for _ in range(300):
        level = 10 ** rng.normal(-3, 1, bands.size)
        e = envelope(bands, level)
        assert np.all(e.at(bands) >= level * (1 - 1e-12))
        assert set(e.freq_hz) <= set(bands) and np.all(np.isin(e.level, level))
        # within the tolerance of the data wherever it could still be broken (fewer than 8 breakpoints)
        if e.freq_hz.size < 8:
            assert np.max(10 * np.log10(e.at(bands) / level)) <= 3.0 + 1e-9


def test_acceptance_covers_envelope_and_workmanship_and_qualification_is_3_db_above():
    from lvctrl.studies._levels import WORKMANSHIP, random_spec

    rng = np.random.default_rng(5)
    bands = 2.0 ** (np.arange(13, 22) / 3.0) * 2.0  # 1/3-octave centres from ~40 to ~250 Hz
    mpe = 10 ** rng.normal(-1.3, 0.6, bands.size)  # a spectrum that crosses the workmanship level
    r = random_spec("x", bands, mpe, 10, resolved_to_hz=200.0)
    f = np.geomspace(20.0, 2000.0, 500)
    assert np.all(r.acceptance.at(f) >= WORKMANSHIP.at(f) * (1 - 1e-12))
    inside = (f >= r.envelope.freq_hz[0]) & (f <= r.envelope.freq_hz[-1])
    assert np.all(r.acceptance.at(f[inside]) >= r.envelope.at(f[inside]) * (1 - 1e-12))
    assert np.all(r.envelope.at(r.bands_hz) >= r.mpe_g2_hz * (1 - 1e-12))
    np.testing.assert_allclose(r.qualification.at(f) / r.acceptance.at(f), 10 ** 0.3, rtol=1e-12)
    # its Grms: 3 dB is 10^0.3 (1.995) times the power
    assert r.qualification.grms() == pytest.approx(10 ** 0.15 * r.acceptance.grms(), rel=1e-12)
    assert r.envelope.freq_hz[-1] <= 200.0 / 2 ** (1 / 6) * (1 + 1e-9)  # only bands the model resolves


def test_the_sine_equivalent_is_pyyetis_eqsine():
    ysrs = pyyeti("srs")
    from lvctrl.sim._metrics.metrics import srs
    from lvctrl.studies._levels import shock_spec

    rng = np.random.default_rng(2)
    fs, q = 6400.0, 10.0
    freq = 5.0 * 2 ** (np.arange(0, 60) / 12)
    x = rng.standard_normal((5, 6400))  # five "flights"
    mine = np.array([srs(row, fs, freq, q, from_rest=True)[1] for row in x])
    theirs = np.array([ysrs.srs(row, fs, freq, q, ic="zero", rolloff=None, eqsine=True) for row in x])
    np.testing.assert_allclose(mine / q, theirs, rtol=1e-12)
    s = shock_spec("x", (0.0, 1.0), q, freq, mine, margin_db=6.0)
    np.testing.assert_array_equal(s.sine_equivalent.level, s.spec.level / q)
    # the spec covers the P95/50 + 6 dB at every frequency
    assert np.all(s.spec.at(freq) >= s.p95_50_g * 10 ** (6 / 20) * (1 - 1e-12))


def test_the_force_limit_is_pyyetis_semi_empirical_limit():
    frclim = pyyeti("frclim")
    from lvctrl.model._payload import payload_checks
    from lvctrl.studies._levels import LogLogSpec
    from lvctrl.studies._specs import force_limit

    with np.load(DATA / "ndof_payload.npz") as z:
        from lvctrl.model._payload import payload_from_matrices

        model = payload_checks(payload_from_matrices(z["mass"], z["stiffness"], form="craig-bampton",
                                                     damping_ratio=z["damping_ratio"]))
    spec = LogLogSpec(np.array([20.0, 2000.0]), np.array([0.04, 0.04]))
    fl = force_limit(spec, model, c2=2.25, rolloff_n=1.0)
    g = 9.80665
    want = np.array([(model.mass_kg * frclim.sefl(1.5, f, model.fundamental_hz(), 1.0)) ** 2 * 0.04 * g ** 2
                     for f in fl.freq_hz])
    np.testing.assert_allclose(fl.limit_n2_hz, want, rtol=1e-12)
    # pyyeti's own example as an amplitude: m spec sefl(1.5, 75, 40) = 9745.4 N for 6961 kg at 1.75 g
    assert 6961 * 1.75 * frclim.sefl(1.5, 75, 40) == pytest.approx(9745.4, abs=0.05)
    # the notched input drives no more than the limit through the apparent mass, and is the input elsewhere
    through = np.abs(fl.apparent_mass_kg) ** 2 * fl.notched_g2_hz * g ** 2
    assert np.all(through <= fl.limit_n2_hz * (1 + 1e-12)) and np.all(fl.notched_g2_hz <= fl.input_g2_hz)
    assert fl.notch_depth_db() > 10.0  # at the 38 Hz deck, which carries 15.6 % of the mass


@pytest.mark.slow
def test_specs_of_a_design_and_the_hard_mount(tmp_path, capsys):
    from lvctrl.plotting import spec_figures
    from lvctrl.studies._levels import WORKMANSHIP
    from lvctrl.studies._specs import specs, write_specs

    s = specs(DESIGNS / "pid_32hz.toml", n_seeds=4)
    for r in (s.random, s.baseline_random):
        # the acceptance criterion: the MPE envelope is never below the MPE in any band of the test range
        test = r.bands_hz >= 20 * 2 ** (-1 / 6)
        assert np.all(r.envelope.at(r.bands_hz[test]) >= r.mpe_g2_hz[test] * (1 - 1e-12))
        assert r.acceptance.grms() >= WORKMANSHIP.grms() * (1 - 1e-12)
    # the isolator moves the shock: the PID's payload SRS over staging peaks near 22 Hz, above the
    # hard mount's (its force limit is reached there; see the user guide's loads chapter)
    assert s.shock.spec.level.max() > s.baseline_shock.spec.level.max()
    # the flight's interface force is Newton's on the payload side, m_P a_P + m_S a_S: with the 1 kg
    # sub-component 0.06 % of the mass, (m_P g)^2 times the payload's P95/50 PSD within 2 % in each band
    for fl, e in ((s.force, s.random), (s.baseline_force, s.baseline_random)):
        pay = lvctrl.load_vehicle().payload
        band = {float(b): m for b, m in zip(e.bands_hz, e.mpe_g2_hz)}
        for b, f in zip(fl.flight_bands_hz, fl.flight_interface_n2_hz):
            if float(b) in band:
                assert f == pytest.approx((pay.component_kg * 9.80665) ** 2 * band[float(b)], rel=0.02), b
    files = write_specs(s, tmp_path) + list(spec_figures(s, tmp_path).values())
    assert sorted(p.name for p in files) == sorted(p.name for p in tmp_path.iterdir())
    assert main(["specs", str(DESIGNS / "passive_30hz.toml"), "--seeds", "1", "--out", str(tmp_path)]) == 2
    assert "at least 2" in capsys.readouterr().err


def test_the_mpe_tolerance_factor_is_pyyetis_ksingle():
    # lvctrl's P95/50 factor (the noncentral t, lvctrl.studies._mpe) against pyyeti.stats.ksingle
    stats = pyyeti("stats")
    from lvctrl.studies._mpe import tolerance_factor

    for n in (2, 3, 4, 10, 20, 100):
        for p, c in ((0.95, 0.5), (0.95, 0.9), (0.977, 0.5)):
            assert tolerance_factor(n, p, c) == pytest.approx(float(stats.ksingle(p, c, n)), rel=1e-12)
