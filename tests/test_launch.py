"""A real launcher in (issue 35): launcher files checked on load, the payload on its isolator
driven at the launcher interface, each environment's response against closed forms."""

import csv
import json
import math

import numpy as np
import pytest
import scipy.integrate
import scipy.signal

from lvctrl._cli import main
from lvctrl.design._interface import InterfaceLoop, interface_loop
from lvctrl.flight._launchers import LoadCase, SineTable, load_launcher, loglog_at, shipped_launchers
from lvctrl.studies._launch import (
    RANDOM_FS_HZ,
    launch,
    random_response,
    sine_response,
    static_case,
)
from lvctrl.studies._synthesis import random_history, shock_history, sixth_octave

G0 = 9.80665
RIDESHARE_AXIAL = {"freq_hz": [20.0, 50.0, 700.0, 800.0, 925.0, 2000.0],
                   "psd_g2_hz": [0.01, 0.015, 0.015, 0.03, 0.03, 0.00644]}


def _sdof(fn_hz=40.0, zeta=0.2, mass=100.0):
    """A single-degree-of-freedom isolator, base-driven: z'' + 2 zeta wn z' + wn^2 z = -a_b, the
    payload's absolute acceleration -wn^2 z - 2 zeta wn z'."""
    wn = 2 * np.pi * fn_hz
    a = np.array([[0.0, 1.0], [-wn * wn, -2 * zeta * wn]])
    b = np.array([[0.0], [-1.0]])
    acc = np.array([-wn * wn, -2 * zeta * wn])
    c = np.array([acc, acc, [1.0, 0.0], [0.0, 0.0]])
    return InterfaceLoop("axial", a, b, c, np.zeros((4, 1)), ("a_payload_abs_m_s2", "cg_abs_m_s2", "stroke_m",
                                                              "actuator_n"), mass, (fn_hz,), "sdof", fn_hz)


def _t_abs(f, fn_hz=40.0, zeta=0.2):
    """The SDOF's absolute transmissibility (closed form), complex."""
    w, wn = 2 * np.pi * np.asarray(f, dtype=float), 2 * np.pi * fn_hz
    return (wn * wn + 2j * zeta * wn * w) / (wn * wn - w * w + 2j * zeta * wn * w)


def test_rideshare_mpe_grms_is_recomputed_and_a_wrong_one_refused(tmp_path):
    # the guide's Table 3-7 states 5.57 Grms; the exact log-log integral of its breakpoints is
    # 5.568 (launchers.md), here beside an independent adaptive quadrature of the same lines
    rs = load_launcher("falcon9-rideshare")
    t = rs.random["axial"]
    assert round(t.grms(), 3) == 5.568 and t.grms_stated == 5.57
    f = RIDESHARE_AXIAL["freq_hz"]
    quad = sum(scipy.integrate.quad(lambda x: float(loglog_at(f, RIDESHARE_AXIAL["psd_g2_hz"], x)), a, b,
                                    epsrel=1e-12)[0] for a, b in zip(f[:-1], f[1:]))
    assert t.grms() == pytest.approx(math.sqrt(quad), rel=1e-9)
    bad = tmp_path / "bad.toml"
    bad.write_text('extends = "falcon9-rideshare"\nname = "bad"\n[random.axial]\ngrms = 5.737\n')  # 3 % high
    with pytest.raises(ValueError, match=r"random\.axial.*5\.737 stated.*5\.568 Grms") as err:
        load_launcher(bad)
    assert "\n" not in str(err.value) and str(bad) in str(err.value)


@pytest.mark.parametrize("table, needle", [
    ('[random.axial]\nfreq_hz = [20.0, 700.0, 50.0, 800.0, 925.0, 2000.0]\n', r"random\.axial.*freq_hz.*increasing"),
    ('[random.lateral]\npsd_g2_hz = [0.01, -0.015, 0.015, 0.03, 0.03, 0.00644]\n', r"random\.lateral.*-0\.015"),
    ('[shock]\nsrs_g = [30.0, 1000.0]\n', r"shock.*3 frequencies and 2 levels"),
    ('[sine.axial]\nq = 0\n', r"sine\.axial q: got 0"),
])
def test_a_bad_table_is_refused_naming_the_table_and_the_value(tmp_path, table, needle):
    path = tmp_path / "mine.toml"
    path.write_text(f'extends = "falcon9-rideshare"\nname = "mine"\n{table}')
    with pytest.raises(ValueError, match=needle) as err:
        load_launcher(path)
    assert "\n" not in str(err.value)


def test_a_missing_axis_and_an_unknown_launcher_are_refused(tmp_path, capsys):
    path = tmp_path / "one_axis.toml"
    path.write_text('name = "one"\ntitle = "one axis"\n[random.axial]\nfreq_hz = [20.0, 2000.0]\n'
                    'psd_g2_hz = [0.01, 0.01]\nsource = "mine"\nconfidence = "secondary"\n')
    with pytest.raises(ValueError, match=r"\[random\.lateral\].*missing"):
        load_launcher(path)
    assert main(["launch", "designs/pid_32hz.toml", "--launcher", "falcon9-ridesahre"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "falcon9-ridesahre" in err and "falcon9-rideshare" in err


def test_a_users_file_extends_a_shipped_one_and_lists_what_it_holds(tmp_path, capsys):
    path = tmp_path / "mission.toml"
    path.write_text('extends = "falcon9-rideshare"\nname = "mission"\n[frequency]\naxial_min_hz = 25.0\n'
                    'lateral_min_hz = 10.0\nsource = "a textbook example (launchers.md)"\nconfidence = "secondary"\n')
    lau = load_launcher(path)
    assert lau.random["axial"].grms() == load_launcher("falcon9-rideshare").random["axial"].grms()
    assert lau.frequency.axial_min_hz == 25.0 and "frequency requirement" in lau.holds()
    assert set(shipped_launchers()) >= {"falcon9-rideshare", "falcon9", "ariane5", "atlas-v"}
    assert main(["launchers"]) == 0
    out = capsys.readouterr().out
    assert "falcon9-rideshare" in out and "5.57 Grms" in out and "ariane5" in out


def test_an_sdof_isolators_exact_random_response_equals_an_independent_quadrature():
    # |T|^2 x MPE integrated by scipy's adaptive quadrature on each breakpoint segment (the
    # resonance a break point), the SDOF's transmissibility in closed form
    table = load_launcher("falcon9-rideshare").random["axial"]
    r = random_response(_sdof(), table, [], 1.0)
    f = table.freq_hz
    total = 0.0
    for a, b in zip(f[:-1], f[1:]):
        total += scipy.integrate.quad(lambda x: abs(_t_abs(x)) ** 2 * float(table.at(x)), a, b,
                                      points=[40.0] if a < 40.0 < b else None, limit=400, epsrel=1e-10)[0]
    assert r.exact_grms["payload"] == pytest.approx(math.sqrt(total), rel=1e-3)
    # the stroke: |T_z|^2 = |1 / (wn^2 - w^2 + 2 i zeta wn w)|^2 per (m/s^2)^2
    wn = 2 * np.pi * 40.0
    z2 = sum(scipy.integrate.quad(lambda x: float(table.at(x)) * G0 ** 2 / abs(
        wn * wn - (2 * np.pi * x) ** 2 + 2j * 0.2 * wn * 2 * np.pi * x) ** 2, a, b, limit=400, epsrel=1e-10)[0]
        for a, b in zip(f[:-1], f[1:]))
    assert r.exact_stroke_rms_m == pytest.approx(math.sqrt(z2), rel=1e-3)


def test_the_flown_random_mean_square_meets_the_exact_one_over_32_seeds():
    # the synthesised Gaussian histories flown through the SDOF by the exact held-input
    # response: their mean square, averaged over 32 seeds of 8 s, within 3 % of the exact
    table = load_launcher("falcon9-rideshare").random["axial"]
    r = random_response(_sdof(), table, list(range(32)), 8.0)
    ms = float(np.mean(r.per_seed["payload_grms"] ** 2))
    assert ms == pytest.approx(r.exact_grms["payload"] ** 2, rel=0.03)
    assert r.flown["payload_grms"] > np.median(r.per_seed["payload_grms"])  # P95/50 above the median


def test_the_sine_steady_state_is_the_transmissibility_times_the_input_and_the_sweep_meets_it():
    table = SineTable(source="test", confidence="secondary", axis="axial", freq_hz=(5.0, 100.0),
                      accel_g=(1.0, 1.0), q=10.0, sweep_oct_per_min=1.0)
    s = sine_response(_sdof(), table, None, True)
    assert np.allclose(s.response_g, np.abs(_t_abs(s.freq_hz)), rtol=1e-6, atol=0)
    assert s.notch_depth_db == 0.0
    # a slow sweep (1 oct/min) through a broad resonance reaches the steady-state peak
    assert s.sweep_max_g == pytest.approx(s.peak_g, rel=0.02)
    # notched to a CG limit of 1.5 g: the depth the closed form's peak asks for
    n = sine_response(_sdof(), table, 1.5, False)
    peak = np.max(np.abs(_t_abs(np.linspace(5, 100, 200001))))
    assert n.notch_depth_db == pytest.approx(20 * math.log10(peak / 1.5), abs=1e-4)
    assert np.max(n.notched_input_g * np.abs(_t_abs(n.freq_hz))) == pytest.approx(1.5, rel=1e-9)
    assert np.allclose(n.response_g, s.response_g) and np.max(n.notched_response_g) == pytest.approx(1.5, rel=1e-9)


def test_the_random_and_the_sine_give_one_transmissibility_the_closed_forms():
    # the random's sqrt(PSD ratio) and the sine's amplitude ratio: both the SDOF's closed-form
    # |T|, and on a shipped design the same curve wherever the two grids share a frequency
    launcher = load_launcher("falcon9-rideshare")
    r = random_response(_sdof(), launcher.random["axial"], [], 1.0)
    assert np.allclose(r.transmissibility, np.abs(_t_abs(r.freq_hz)), rtol=1e-6, atol=0)
    res = launch("designs/pid_32hz.toml", "falcon9-rideshare", n_seeds=0, sweep=False)
    s, x = res.sine["axial"], res.random["axial"]
    common, i, j = np.intersect1d(s.freq_hz, x.freq_hz, return_indices=True)
    assert common.size > 100
    assert np.allclose(s.transmissibility[i], x.transmissibility[j], rtol=1e-9, atol=0)


def test_the_static_sag_under_n_g_is_n_g_over_omega_squared():
    from lvctrl.design._controllers import shipped_design
    from lvctrl.model._axial import isolator_stiffness_damping
    from lvctrl.model._vehicle import resolve_vehicle

    lateral = interface_loop("passive_30hz", None, "lateral", quasi_static=True)
    case = LoadCase("test", 6.0, 0.5)
    c = static_case({"axial": _sdof(), "lateral": lateral}, case, 0.0159, 0.001)
    wn = 2 * np.pi * 40.0
    assert c.sag_m == pytest.approx(-6.0 * G0 / wn ** 2, rel=1e-9)
    assert c.rattle_left_m == pytest.approx(0.0159 - 6.0 * G0 / wn ** 2 - 0.001, rel=1e-9)
    # the thesis payload (1780 kg with its sub-component) on the 30 Hz isolator's spring
    d = shipped_design("passive_30hz")
    k, _ = isolator_stiffness_damping(30.0, 0.01, resolve_vehicle(None).axial_layout.isolator_mass_kg)
    loops = {ax: interface_loop(d, None, ax, quasi_static=True) for ax in ("axial", "lateral")}
    c = static_case(loops, case, 0.0159, 0.0)
    assert c.sag_m == pytest.approx(-6.0 * G0 * 1780.0 / k, rel=1e-9)
    assert c.spring_n == pytest.approx(1780.0 * 6.0 * G0, rel=1e-9) and c.actuator_n == 0.0


def test_the_synthesised_random_input_meets_the_mpe_in_every_sixth_octave_band():
    # Welch PSD (4 s Hann segments) of 16 seeds' 8 s records, each 1/6-octave band of 20-2000 Hz
    # against the MPE's mean over the same bins: within +-1 dB
    table = load_launcher("falcon9-rideshare").random["axial"]
    n = int(8 * RANDOM_FS_HZ)
    psd = np.zeros(65536 // 2 + 1)
    for seed in range(16):
        x = random_history(table.at, RANDOM_FS_HZ, n, np.random.default_rng(seed))[0]
        f, p = scipy.signal.welch(x, RANDOM_FS_HZ, nperseg=65536)
        psd += p / 16
    edges = np.append(20.0 * 2.0 ** (np.arange(40) / 6.0), 2000.0)
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (f >= lo) & (f < hi)
        db = 10 * math.log10(np.mean(psd[sel]) / np.mean(table.at(f[sel])))
        assert abs(db) <= 1.0, (lo, hi, db)


def test_the_synthesised_shock_meets_the_table_within_plus_3_minus_1_5_db():
    # the SRS of the damped-sine history recomputed by pyyeti (Smallwood, absolute acceleration,
    # from rest), an independent implementation, at every 1/6-octave point of the table
    from pyyeti import srs as pyyeti_srs

    table = load_launcher("falcon9-rideshare").shock
    f = sixth_octave(table.freq_hz[0], table.freq_hz[-1])
    fs = 10 * f[-1]
    _, a_g, _ = shock_history(f, table.at(f), table.q, fs)
    got = pyyeti_srs.srs(np.concatenate([a_g, np.zeros(int(0.2 * fs))]), fs, f, table.q)
    db = 20 * np.log10(got / table.at(f))
    assert np.all(db <= 3.0) and np.all(db >= -1.5), db


def test_a_rigid_payload_on_a_hard_mount_reproduces_the_input():
    # the thesis payload hard-mounted: its interface mass is the base (random Grms, sine, SRS)
    r = launch(None, "falcon9-rideshare", n_seeds=2, duration_s=1.0)
    for ax in ("axial", "lateral"):
        x = r.random[ax]
        assert x.exact_grms["payload"] == pytest.approx(x.input_grms, rel=0.005)
        assert np.allclose(x.per_seed["payload_grms"], x.per_seed["input_grms"], rtol=0.005)
        s = r.sine[ax]
        assert np.allclose(s.response_g, s.input_g, rtol=0.005)
        sh = r.shock[ax]
        inside = np.isfinite(sh.response_srs_g)
        assert np.allclose(sh.response_srs_g[inside], sh.input_srs_g[inside], rtol=0.005)
    assert r.static == () and r.dynamic_stroke_m == 0.0


def test_launch_runs_from_the_command_line_with_its_outputs(tmp_path, capsys):
    out = tmp_path / "l.json"
    rc = main(["launch", "designs/pid_32hz.toml", "--launcher", "falcon9-rideshare", "--loads", "falcon9",
               "--seeds", "2", "--duration", "1", "--no-sweep", "--json", str(out), "--csv", str(tmp_path / "l.csv"),
               "--plot", str(tmp_path / "figs")])
    assert rc == 0
    text = capsys.readouterr().out
    assert "rattle space: stop 15.9 mm" in text and "random" in text and "fundamental" in text
    data = json.loads(out.read_text())
    assert data["launcher"]["name"] == "falcon9-rideshare" and len(data["launcher"]["sha256"]) == 64
    assert data["provenance"]["design"]["name"] == "pid_32hz"
    assert data["random"]["axial"]["exact_grms"]["payload"] < data["random"]["axial"]["input_grms"]
    lines = (tmp_path / "l.csv").read_text().splitlines()
    assert lines[0].startswith("# lvctrl ")
    rows = list(csv.DictReader(lines[1:]))
    sine = [r for r in rows if r["environment"] == "sine" and float(r["input"]) > 0]
    # the column is the response over the input, as written
    assert all(float(r["transmissibility"]) == pytest.approx(float(r["response"]) / float(r["input"]), rel=1e-5)
               for r in sine)
    assert all(r["transmissibility"] == "" for r in rows if r["environment"] == "shock")
    # one figure per environment the launcher gives, and the transmissibility
    assert sorted(p.name for p in (tmp_path / "figs").iterdir()) == [
        f"pid_32hz_launch_{k}.png" for k in ("random", "shock", "sine", "transmissibility")]


def test_the_isolated_test_levels_cover_the_response_and_the_workmanship_floor(tmp_path, capsys):
    from lvctrl.studies._launch_specs import launch_levels
    from lvctrl.studies._levels import WORKMANSHIP

    res = launch("passive_30hz", "falcon9-rideshare", n_seeds=0, sweep=False, loads="falcon9")
    lv = launch_levels(res)
    rules = res.rules
    f = np.geomspace(20.0, 2000.0, 3001)
    for level, db in rules.random_db.items():  # Table 3-15: 0 / +3 / +6 dB
        k = 10 ** (db / 10)
        hard = lv.random["axial"].hard[level].at(f)
        # hard-mounted: the MPE or the workmanship minimum, the higher, raised by the margin
        want = k * np.maximum(load_launcher("falcon9-rideshare").random["axial"].at(f), WORKMANSHIP.at(f))
        assert np.allclose(hard, want, rtol=1e-9)
        iso = lv.random["axial"].isolated[level].at(f)
        resp = np.interp(f, res.random["axial"].freq_hz, res.random["axial"].response_psd_g2_hz)
        assert np.all(iso >= k * WORKMANSHIP.at(f) * (1 - 1e-9))
        assert np.all(iso >= k * resp * (1 - 0.02))  # the envelope of 1/12-octave band maxima
        assert lv.random["axial"].durations_s[level] == rules.random_duration_s[level]
    s = lv.sine["axial"]
    sine = res.sine["axial"]
    assert np.allclose(s.isolated["qualification"], 1.25 * sine.notched_response_g, rtol=1e-12)
    assert np.allclose(s.hard["acceptance"], sine.input_g, rtol=1e-12)
    sh = lv.shock["axial"]
    assert np.allclose(sh.hard["qualification"], 10 ** (6 / 20) * res.shock["axial"].target_g, rtol=1e-12)
    assert main(["specs", "passive_30hz", "--launcher", "falcon9-rideshare", "--loads", "falcon9",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "random axial" in out and "workmanship" in out
    for kind in ("random", "sine", "shock"):
        text = (tmp_path / f"passive_30hz_falcon9-rideshare_{kind}_levels.csv").read_text()
        assert text.startswith("# lvctrl ") and "isolated" in text


def test_each_load_table_is_read_in_its_own_sign_convention():
    # Ariane 5's textbook table: negative = compression, the dynamic +- part beside the static
    # (launchers.md): SRB end of flight -4.55 static, 1.45 dynamic = 6.0 g of compression
    a5 = {c.name: c for c in load_launcher("ariane5").quasi_static.compression_positive()}
    assert a5["SRB end of flight"].axial_worst_g == pytest.approx(6.0)
    assert a5["SRB jettison (max tension)"].axial_worst_g == pytest.approx(-2.5)
    av = {c.name: c for c in load_launcher("atlas-v").quasi_static.compression_positive()}
    assert av["BECO, max axial"].axial_worst_g == pytest.approx(6.5)  # 5.5 + 1.0, positive = compression
    f9 = load_launcher("falcon9").quasi_static
    assert f9.limits() == (6.0, 2.0)  # Figure 4-1's corners: 6 g axial, 2 g lateral


@pytest.mark.slow
def test_a_launch_tune_meets_its_constraints_and_its_file_flies_to_its_numbers(tmp_path, capsys):
    from lvctrl.design._controllers import load_design
    from lvctrl.studies._launch_tune import launch_stats, tune_launch
    from lvctrl.studies._refine import RefineOptions
    from lvctrl.studies._search import SearchOptions

    FREE = {"isolator_hz": (8.0, 60.0), "isolator_damping": (0.01, 0.9)}
    kw = dict(objective="random", constraints={"max_stroke_mm": 12.0}, loads="falcon9",
              refine=RefineOptions(polish=30))
    a = tune_launch("passive_30hz", FREE, "falcon9-rideshare", search=SearchOptions(budget=60), **kw)
    b = tune_launch("passive_30hz", FREE, "falcon9-rideshare",
                    search=SearchOptions(budget=60, rng=7), **kw)
    # the objective is exact (no seeds): two searches from other random starts, each polished,
    # meet within 1 %
    assert a.feasible and b.feasible and a.best.score == pytest.approx(b.best.score, rel=0.01)
    assert a.best.score < a.start_candidate.score or not a.start_candidate.feasible
    assert a.best.stats["stroke_mm_exact"] <= 12.0
    assert any("stroke_mm" in v for c in a.history for v in c.violations)  # the limit binds somewhere
    path = a.save(tmp_path / "t.toml")
    again = launch(load_design(path), "falcon9-rideshare", n_seeds=0, loads="falcon9", sweep=False)
    assert launch_stats(again)["random_grms_exact"] == pytest.approx(a.best.score, rel=1e-12)
    assert "tuned to launcher falcon9-rideshare" in path.read_text()


@pytest.mark.parametrize("argv, needle", [
    (["--objective", "randum"], "objective: 'randum' is not a launch metric"),
    (["--max-power-w", "10"], "--max-power-w: given with --launcher"),
])
def test_a_bad_launch_tune_is_refused_in_one_line(argv, needle, capsys):
    rc = main(["tune", "designs/passive_30hz.toml", "--free", "isolator_hz", "--launcher", "falcon9-rideshare",
               "--budget", "5", "--out", "/dev/null", *argv])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and needle in err and "\n" not in err


def test_launch_options_without_a_launcher_are_refused(capsys):
    rc = main(["tune", "designs/passive_30hz.toml", "--free", "isolator_hz", "--min-fundamental-hz", "10",
               "--budget", "5"])
    assert rc == 2 and "--min-fundamental-hz: given without --launcher" in capsys.readouterr().err
