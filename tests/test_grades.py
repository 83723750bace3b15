"""Every grade honest: what lvctrl calls stable, robust, saturated or a shock spectrum is what
happened on the flight (issue "Every grade honest").

Each case here was a defect of lvctrl before that issue (a fault probe found it); each test
fails on that code.  The fault-and-signal cases of the command line are beside them in
``tests/test_faults.py``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

import lvctrl
import lvctrl.design._frozen
from lvctrl._cli import main
from lvctrl.sim._engine.options import EngineOptions
from lvctrl.studies._runs import Execution

#: the flights in this process (the tests' numbers do not depend on where they run)
SERIAL = Execution(workers=1)

ROOT = Path(__file__).resolve().parents[1]
DESIGNS = ROOT / "designs"


def _run(argv, capsys) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _no_nan_or_inf(text: str) -> None:
    assert not re.search(r"\b(nan|inf|-inf|infinity)\b", text, flags=re.I), text


# A PPF of one 49.5 Hz filter in the sscont3ppf sign (the listing's Bc < 0), gain 0.075, on the
# thesis's 32 Hz isolator, no force limit: frozen-stable at its 26 s design instant and at every
# second up to 81 s, unstable from the stage-1 separation at 81.5 s (lv2 drops below the filter:
# python-control's closed-loop poles at 82-90 s have Re > 0, checked below).
PPF_LATE = """
name = "ppf_late_unstable"
description = "stable at its design instant, unstable after staging"
design_time_s = 26.0
[isolator]
freq_hz = 32.0
damping_ratio = 0.013752
[sensor]
kind = "payload_position"
[controller]
type = "ppf"
convention = "sscont3ppf"
[[controller.filters]]
freq_hz = 49.5
damping_ratio = 0.05
gain = 0.075
"""


def test_a_loop_unstable_after_its_design_instant_is_not_stable(tmp_path, capsys):
    path = tmp_path / "ppf.toml"
    path.write_text(PPF_LATE)
    design = lvctrl.load_design(path)
    # python-control's own closed loop: stable at 26 s, unstable at 85 s
    assert lvctrl.design.closed_loop(design, 26.0).poles().real.max() < 0
    assert lvctrl.design.closed_loop(design, 85.0).poles().real.max() > 0
    r = lvctrl.verify(design, lateral=False)
    assert not r.stable and r.verdict.text.startswith("UNSTABLE")
    assert r.verdict.first_s == pytest.approx(81.5)
    assert r.frozen.first_unstable_s == pytest.approx(81.5) and r.frozen.worst_rate_rad_s > 0
    code, out, _ = _run(["verify", path, "--no-lateral", "--json", tmp_path / "r.json"], capsys)
    assert code == 3 and "UNSTABLE at t = 81.5000 s" in out
    summary = json.loads((tmp_path / "r.json").read_text())
    assert summary["stable"] is False and summary["frozen_unstable_from_s"] == pytest.approx(81.5)


def test_a_limited_loop_outrunning_its_limiter_is_diverged_not_saturated(tmp_path):
    # pid_32hz with its integral gain scheduled up to 9e15 N/(m/s) from 60 s (what the re-tune
    # at late instants used to write): through the 6 kN limiter it used to print a payload RMS of
    # millions of g and an actuator RMS of 1e11 N, SATURATED; no limited actuator gives that
    base = lvctrl.load_design(DESIGNS / "pid_32hz.toml")
    from lvctrl.design._schedule import SchedulePoint

    hot = dataclasses.replace(base.controller, ki=9.0e15)
    d = dataclasses.replace(base, name="pid_hot", schedule=(SchedulePoint(0.0, base.controller),
                                                            SchedulePoint(60.0, base.controller),
                                                            SchedulePoint(70.0, hot)))
    r = lvctrl.verify(d, lateral=False)
    assert "DIVERGED" in r.verdict.text and not r.stable
    assert 60.0 <= r.diverged_at_s <= 70.0
    # what is reported is what a 6 kN actuator can give: the RMS over the holds kept is below it
    assert r.actuator_rms_n <= 6000.0 and r.payload_rms_g < 10.0


STRONG = """
name = "ss_strong"
description = "strongly unstable"
design_time_s = 27.0
[isolator]
freq_hz = 32.0
damping_ratio = 0.01
[sensor]
kind = "stroke"
[controller]
type = "statespace"
A = [[1.0e6]]
B = [[1.0]]
C = [[-1.0e18]]
D = [[-1.0e8]]
inputs = ["stroke_m"]
"""


def test_a_strongly_unstable_controller_prints_no_nan_no_inf_and_no_warning(tmp_path, capsys):
    # a pole at +1e6 1/s: the first hold overflows (it used to print nan for every statistic
    # and leak eight numpy overflow warnings; pytest turns a RuntimeWarning into an error)
    path = tmp_path / "strong.toml"
    path.write_text(STRONG)
    code, out, err = _run(["verify", path, "--json", tmp_path / "r.json"], capsys)
    assert code == 3 and err == ""
    assert "DIVERGED at t = 0.0025 s" in out and "no statistics" in out
    text = (tmp_path / "r.json").read_text()
    _no_nan_or_inf(out)
    assert "NaN" not in text and "Infinity" not in text
    assert json.loads(text)["verdict"] == "UNSTABLE DIVERGED"
    code, out, err = _run(["design", path, "--robust", "--quiet"], capsys)
    assert code == 0 and err == ""
    _no_nan_or_inf(out)
    # without --quiet a progress line on stderr (not a terminal here: a line every 10 instants and
    # at the 91st), the report unchanged on stdout
    code, out_p, err = _run(["design", path, "--robust"], capsys)
    lines = err.strip().splitlines()
    assert code == 0 and out_p == out and lines[-1].startswith("robustness: 91/91 instants")
    assert len(lines) == 10 and lines[0].startswith("robustness: 10/91 instants")


def _statespace_twin(name: str, path: Path, digital_hz: float | None = None) -> Path:
    import control

    d = lvctrl.load_design(DESIGNS / f"{name}.toml")
    k = lvctrl.design.build_controller(d)
    if digital_hz:
        k = control.c2d(k, 1.0 / digital_hz, "tustin")
    spec = lvctrl.design._specs.StateSpaceSpec.from_lti(k, "positive")
    return lvctrl.save_design(dataclasses.replace(d, name=f"{name}_ss", controller_type="statespace",
                                                  controller=spec), path)


def test_a_statespace_twin_has_the_pids_margins_at_every_instant(tmp_path, capsys):
    # the route a notebook's controller takes to the CLI: pid_32hz's controller as matrices
    twin = _statespace_twin("pid_32hz", tmp_path / "twin.toml")
    code, out, _ = _run(["design", twin], capsys)
    assert code == 0 and "margins (the loop broken at the actuator): gain infinite" in out
    assert "phase 76.23 deg (at 32.03 Hz)" in out  # pid_32hz's own, README
    times = np.arange(0.0, 91.0, 5.0)
    ours = lvctrl.design.robustness(lvctrl.load_design(twin), times)
    pid = lvctrl.design.robustness(lvctrl.load_design(DESIGNS / "pid_32hz.toml"), times)
    for a, b in zip(ours, pid):
        assert a.gain_margin_db == b.gain_margin_db
        assert a.phase_margin_deg == pytest.approx(b.phase_margin_deg, abs=1e-6)
        assert math.isfinite(a.phase_margin_deg)


def _hinf_controller(output: str):
    """An H-infinity mixed-sensitivity controller (python-control's mixsyn) on the passive 30 Hz
    isolator's plant from the actuator to ``output`` (scaled by 1e8 for the solver): S weight
    to 10 Hz, a constant 0.1 on K S, T weight from 300 Hz."""
    import control

    d = lvctrl.load_design(DESIGNS / "passive_30hz.toml")
    p = lvctrl.design.design_plant(d)
    u, y, scale = p.input_labels.index("actuator_n"), p.output_labels.index(output), 1e8
    g = control.minreal(control.ss(p.A, p.B[:, [u]], p.C[[y]] * scale, p.D[[y]][:, [u]] * scale), verbose=False)
    wb, wbt = 2 * np.pi * 10.0, 2 * np.pi * 300.0
    import warnings

    with warnings.catch_warnings():  # python-control 0.10's mixsyn calls its own deprecated connect()
        warnings.simplefilter("ignore", FutureWarning)
        k, _, _ = control.mixsyn(g, control.tf([0.5, wb], [1, wb * 1e-2]), control.tf([0.1], [1]),
                                 control.tf([1, wbt / 2], [1e-2, wbt]))
    k = control.ss(k.A, k.B, k.C * scale, k.D * scale, inputs=[output], outputs=["actuator_n"])
    gp = control.ss(p.A, p.B[:, [u]], p.C[[y]], p.D[[y]][:, [u]])
    return d, k, gp


@pytest.mark.slow
def test_an_h_infinity_controllers_margins_are_the_loops(tmp_path, capsys):
    import control

    from lvctrl.design._margins import loop_margins

    # on payload position: lvctrl's margins (the design's and the loop's) are the definitions',
    # by brute force on 400 000 frequencies
    d, k, gp = _hinf_controller("x_payload_m")
    f = np.logspace(-2, 3, 400_000)
    brute = _brute_margins(f, (gp * k).frequency_response(2 * np.pi * f).complex.ravel())
    m = lvctrl.design.stability_margins(d, controller=k, feedback="negative")  # feedback(G, K)
    assert m["phase_margin_deg"] == pytest.approx(brute["phase_margin_deg"], abs=0.02)
    assert m["gain_margin_db"] == pytest.approx(brute["gain_margin_db"], abs=0.02)
    assert m["gain_reduction_margin_db"] == pytest.approx(brute["gain_reduction_margin_db"], abs=0.02)
    # on the stroke: the loop's true worst phase margin is the worst at its |L| = 1
    # crossings, found here by brute force on 400 000 frequencies, and lvctrl's is that one
    # (the design report used to print "inf inf" for it, being a state-space design).
    # python-control's root-finding margin can report a crossover where |L| is not 1 (on one
    # machine's mixsyn solution: 14.4 deg at 34.48 Hz where |L| = 1.88, the true worst 24.8 deg);
    # mixsyn's controller differs between LAPACK builds, so python-control is checked here
    # only against |L| at its own crossover, and lvctrl against the brute force always
    d, k, gp = _hinf_controller("stroke_m")
    _, pm_pc, _, wgc_pc = control.margin(gp * k)
    f = np.logspace(-2, 3, 400_000)
    h = (gp * k).frequency_response(2 * np.pi * f).complex.ravel()
    brute = _brute_margins(f, h)
    m = loop_margins(gp * k)
    assert m["phase_margin_deg"] == pytest.approx(brute["phase_margin_deg"], abs=0.02)
    assert m["gain_margin_db"] == pytest.approx(brute["gain_margin_db"], abs=0.02)
    assert m["gain_reduction_margin_db"] == pytest.approx(brute["gain_reduction_margin_db"], abs=0.02)
    if abs(abs(gp(1j * wgc_pc) * k(1j * wgc_pc)) - 1.0) > 1e-3:  # python-control's crossover is spurious
        assert abs(abs(pm_pc) - m["phase_margin_deg"]) > 0.05
    rows = lvctrl.design.robustness(d, [27.0], controller=k)
    assert rows[0].phase_margin_deg == pytest.approx(brute["phase_margin_deg"], abs=0.02)
    # and crossovers only in the band the model holds: none beyond 1 kHz is reported
    assert m["band_hz"][1] == 1000.0
    assert not m["phase_crossover_hz"] >= 1000.0 and not m["gain_crossover_hz"] >= 1000.0


def _brute_margins(f, h):
    """Worst phase margin over the |L| = 1 crossings and the gain margins up and down over the
    crossings of the negative real axis of a frequency response ``h`` sampled densely at ``f``: the
    definitions, by brute force (between two samples, linearly)."""
    def at(i, g):  # h where g (sampled) crosses zero between samples i and i + 1, linearly
        return h[i] + (h[i + 1] - h[i]) * g[i] / (g[i] - g[i + 1])

    g = np.abs(h) - 1.0
    cross = np.nonzero(np.diff(np.sign(g)))[0]
    pm = min((180.0 - abs(np.degrees(np.angle(at(i, g)))) for i in cross), default=np.inf)
    pc = [i for i in np.nonzero(np.diff(np.sign(h.imag)))[0] if h.real[i] < 0 and h.real[i + 1] < 0]
    gms = [-20.0 * np.log10(abs(at(i, h.imag))) for i in pc]
    # upward: the least positive; downward (a conditionally stable loop): the greatest negative
    return {"phase_margin_deg": pm, "gain_margin_db": min((g for g in gms if g > 0), default=np.inf),
            "gain_reduction_margin_db": max((g for g in gms if g < 0), default=-np.inf)}


def test_margins_are_looked_for_where_the_model_holds():
    # a 20-state loop (the H-infinity controller on the stroke, twice in series with an
    # all-pass pair to raise its order): python-control's stability_margins finds crossovers
    # far above any frequency the model represents; lvctrl's margins stay in 0.01-1000 Hz
    import control

    from lvctrl.design._margins import loop_margins

    d, k, gp = _hinf_controller("stroke_m")
    ap = control.tf([1, -2 * np.pi * 2e4], [1, 2 * np.pi * 2e4])
    loop = gp * k * ap * ap * ap
    with np.errstate(all="ignore"):  # python-control's polynomial root-finding overflows here
        _, _, _, wpc, _, _ = control.stability_margins(loop, returnall=True)
    assert np.max(wpc) / (2 * np.pi) > 5e3  # "phase crossovers" at 5.6 and 75 kHz
    m = loop_margins(loop)
    assert not m["phase_crossover_hz"] > m["band_hz"][1] and not m["gain_crossover_hz"] > m["band_hz"][1]
    # lvctrl's are the definitions' margins over the band, by brute force on 400 000 points
    f = np.logspace(-2, 3, 400_000)
    brute = _brute_margins(f, loop.frequency_response(2 * np.pi * f).complex.ravel())
    assert m["phase_margin_deg"] == pytest.approx(brute["phase_margin_deg"], abs=0.02)
    assert m["gain_margin_db"] == pytest.approx(brute["gain_margin_db"], abs=0.02)
    assert m["gain_reduction_margin_db"] == pytest.approx(brute["gain_reduction_margin_db"], abs=0.02)


@pytest.mark.slow
def test_the_loop_figures_and_robustness_take_statespace_and_digital_designs(tmp_path, capsys):
    for twin in (_statespace_twin("pid_32hz", tmp_path / "ss.toml"),
                 _statespace_twin("pid_32hz", tmp_path / "d400.toml", digital_hz=400.0)):
        figs = [tmp_path / f"{twin.stem}_{k}.png" for k in ("bode", "rlocus", "nyquist")]
        code, out, err = _run(["design", twin, "--bode", figs[0], "--rlocus", figs[1], "--nyquist", figs[2]],
                              capsys)
        assert code == 0, err
        assert all(f.read_bytes()[:4] == b"\x89PNG" for f in figs)
    code, out, _ = _run(["design", tmp_path / "d400.toml", "--robust"], capsys)
    assert code == 0 and "# stable with margins at all 91 instants 0-90 s" in out
    # the digital loop on the sampled plant: python-control's own discrete loop agrees
    import control

    d = lvctrl.load_design(tmp_path / "d400.toml")
    k = lvctrl.design.build_controller(d)
    p = lvctrl.design.design_plant(d)
    u, y = p.input_labels.index("actuator_n"), p.output_labels.index("a_payload_m_s2")
    gd = control.c2d(control.ss(p.A, p.B[:, [u]], p.C[[y]], p.D[[y]][:, [u]]), 1 / 400, "zoh")
    poles = control.feedback(gd, -control.ss(k.A, k.B, k.C, k.D, 1 / 400)).poles()
    ours = lvctrl.design._frozen.closed_loop_poles(d)
    got = np.sort_complex(np.exp(ours[np.isfinite(ours)] / 400))
    np.testing.assert_allclose(got, np.sort_complex(poles), rtol=1e-7, atol=1e-9)
    code, out, _ = _run(["compare", tmp_path / "d400.toml", "--seeds", "2", "--span", "20:24", "--quiet",
                         "--no-lateral", "--workers", "1"], capsys)
    assert code == 0 and "pid_32hz_ss" in out and "stable" in out


ROCKING_HOT = """
name = "pid_rocking_hot"
description = "a lateral loop at its headroom"
design_time_s = 27.0
[isolator]
freq_hz = 32.0
damping_ratio = 0.01
[sensor]
kind = "payload_accel"
[actuator]
force_limit_n = 600.0
[controller]
type = "none"
[lateral]
sensor = "rocking_rate"
[lateral.controller]
type = "pid"
kp = 5.0e7
ki = 0.0
kd = 0.0
derivative_filter_hz = 200.0
"""


def test_the_lateral_loops_saturation_is_in_the_verdict(tmp_path):
    # a rocking-rate damper a thousand times pid_32hz_rocking's on a 600 N actuator pair: the
    # differential force sits at its 300 N headroom most of the flight
    path = tmp_path / "rock.toml"
    path.write_text(ROCKING_HOT)
    r = lvctrl.verify(path, span_s=(40.0, 50.0))
    assert r.lateral.saturated_fraction > 0.5
    assert not r.stable and "LATERAL SATURATED" in r.verdict.text


def test_default_shock_spectra_are_the_flights(capsys, tmp_path):
    # the command's SRS against the same flight recorded at 16 points per hold over the whole
    # span: within 3 % at every frequency printed (it was the 400 Hz mid-hold samples': 4 % low
    # at 50 Hz, 11 % at 100 Hz, 31 % at 180 Hz on the baseline)
    code, out, _ = _run(["verify", DESIGNS / "pid_32hz.toml", "--span", "70:84", "--no-lateral", "--srs", "80:83",
                         "--json", tmp_path / "r.json"], capsys)
    assert code == 0
    got = json.loads((tmp_path / "r.json").read_text())["srs"]
    ref = lvctrl.verify(DESIGNS / "pid_32hz.toml", span_s=(70.0, 84.0), lateral=False,
                        engine=EngineOptions(points_per_hold=16)).srs((80.0, 83.0), freq_hz=np.array(got["freq_hz"]))
    for key in ("payload", "baseline_payload", "sub", "baseline_sub"):
        np.testing.assert_allclose(got[f"{key}_g"], ref.srs_g[key], rtol=0.03)
    assert got["freq_hz"][-1] > 600.0 and got["records_hz"] == 6400.0


def test_figures_say_what_the_report_says():
    # the PSD legends carry the report's (continuous-time) RMS, not the samples'; the spectra and
    # spectrograms reach the records' Nyquist frequency (400 Hz at the figures' 800 Hz records),
    # where the hard mount's 209 Hz mode that carries most of the baseline's RMS shows
    r = lvctrl.verify(DESIGNS / "baseline.toml", lateral=False, engine=EngineOptions(points_per_hold=2))
    figs = r.plot()
    labels = [t.get_text() for t in figs["psd"].axes[0].get_legend().get_texts()]
    assert any(f"RMS {r.payload_rms_g:.4f} g" in t for t in labels), labels
    assert figs["psd"].axes[0].get_xlim()[1] == 400.0
    assert figs["spectrogram"].axes[0].get_ylim()[1] == 400.0
    f, p = r.records.psd("payload")
    assert 205.0 < f[np.argmax(p)] < 213.0  # the hard mount's mode, at its own frequency
    import matplotlib.pyplot as plt

    plt.close("all")


def test_the_mpe_reaches_the_hard_mount_mode():
    # compare --mpe records at 800 Hz: the 1/3-octave bands to 315 Hz, the 198 Hz band (177-223 Hz)
    # holding the baseline's hard-mount mode and its largest level above 100 Hz
    rows = lvctrl.compare([DESIGNS / "pid_32hz.toml"], n_seeds=2, span_s=(20.0, 30.0), execution=SERIAL, lateral=False,
                          mpe=True, engine=EngineOptions(points_per_hold=2))
    base = rows[0].baseline_mpe
    bands = base.bands_hz
    assert bands[-1] == pytest.approx(315.0, abs=0.5)
    above = bands > 100
    assert bands[above][np.argmax(base.band_g2_hz["payload"][above])] == pytest.approx(198.4, abs=0.1)


@pytest.mark.slow  # over 3 s: a re-tune on the flight
def test_a_re_tune_that_fails_is_reported_not_written(tmp_path, capsys):
    # the PID re-tuned at 70 s used to come back with ki = 1.2e16 (and a file that would not
    # load); the search is bounded and a result outside the model's band or the budget is refused
    from lvctrl.design._analysis import TUNE_SPAN, tune_pid
    from lvctrl.errors import TuneError

    d = lvctrl.load_design(DESIGNS / "pid_32hz.toml")
    late = dataclasses.replace(d, design_time_s=70.0)
    try:
        spec, rms = tune_pid(late)
    except TuneError as err:
        assert "tune_pid at t = 70 s" in str(err)
    else:
        for got, start in ((spec.kp, d.controller.kp), (spec.ki, d.controller.ki), (spec.kd, d.controller.kd)):
            assert start / TUNE_SPAN * 0.999 <= got <= start * TUNE_SPAN * 1.001
        poles = lvctrl.design._frozen.closed_loop_poles(dataclasses.replace(late, controller=spec))
        assert np.max(poles.real) < 0 and np.max(np.abs(poles)) <= 2 * np.pi * 1000.0
        assert rms["actuator_n"] <= 1.01 * 2000.0


@pytest.mark.parametrize("schedule, needle", [
    ("0:1e300:1", "1e+300 instants; allowed: at most 2000"),
    ("0:1000:100", "outside the flight"),
    ("0:90:10.001", "on the 0.0025 s hold grid"),
])
def test_a_schedule_that_cannot_be_is_refused_before_anything(schedule, needle, tmp_path, capsys):
    out_file = tmp_path / "s.toml"
    code, _, err = _run(["design", DESIGNS / "pid_32hz.toml", "--schedule", schedule, "--out", out_file], capsys)
    assert code == 2 and needle in err and len(err.strip().splitlines()) == 1
    assert not out_file.exists()


def test_a_controller_runs_result_is_named_after_it():
    import control

    k = control.ss([[-50.0]], [[1.0]], [[-100.0]], [[0.0]], inputs=["a_payload_m_s2"], outputs=["actuator_n"],
                   name="mylead")
    r = lvctrl.verify(DESIGNS / "passive_30hz.toml", controller=k, span_s=(20.0, 22.0), lateral=False)
    assert r.design == "passive_30hz+mylead"


def test_a_design_cannot_be_built_inconsistent_nor_saved_unloadable(tmp_path):
    d = lvctrl.load_design(DESIGNS / "pid_32hz.toml")
    with pytest.raises(ValueError, match=r"controller: got 'PIDSpec'; allowed: a PPFSpec"):
        dataclasses.replace(d, controller_type="ppf")
    with pytest.raises(ValueError, match=r"sensor: got 'state'"):
        dataclasses.replace(d, sensor=lvctrl.design._parts.SensorSpec("state"))
    # a design whose file would not load (its PPF statically unstable on the plant) is not written
    ppf = lvctrl.load_design(DESIGNS / "ppf_thesis_32hz.toml")
    bad = dataclasses.replace(ppf, controller=dataclasses.replace(ppf.controller, convention="physical", filters=tuple(
        dataclasses.replace(f, gain=100.0) for f in ppf.controller.filters)))  # normalised gain 290 >= 1
    with pytest.raises(ValueError, match="not written to .* it would not load"):
        lvctrl.save_design(bad, tmp_path / "bad.toml")
    assert not (tmp_path / "bad.toml").exists()


@pytest.mark.parametrize("names", ["5", '"deck"', "[1, 2]"])
def test_payload_name_lists_of_the_wrong_type_are_one_line(names, tmp_path, capsys):
    import shutil

    shutil.copy(ROOT / "src" / "lvctrl" / "data" / "ndof_payload.npz", tmp_path / "ndof_payload.npz")
    text = (ROOT / "src" / "lvctrl" / "data" / "ndof_vehicle.toml").read_text()
    text = text.replace('form = "craig-bampton"', f'form = "craig-bampton"\nmode_names = {names}')
    (tmp_path / "v.toml").write_text(text)
    code, _, err = _run(["modes", "--vehicle", tmp_path / "v.toml", "--step", "30"], capsys)
    assert code == 2 and "mode_names: got" in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_an_overdamped_isolator_flies_and_its_modes_say_so(capsys):
    # a damping ratio of 0.999 on the payload mass over-damps the 30 Hz isolator in the chain (a
    # pair of real roots): modes and verify used to stop with an eigenvalue dump
    h = lvctrl.modes([27.0], isolator_hz=30.0, damping_ratio=0.999)
    z_iso = h.damping_ratio[0, h.labels.index("isolator")]
    assert z_iso >= 1.0
    # the overdamped mode's frequency is the geometric mean of its two real roots (scipy's eig of
    # the unreduced first-order system, independently)
    chain = lvctrl.model.axial_chain(27.0, isolator_hz=30.0, damping_ratio=0.999)
    import scipy.linalg

    m, k, c = chain.mass_matrix(), chain.stiffness_matrix(), chain.damping_matrix()
    n = m.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    lam = scipy.linalg.eigvals(a)
    real = np.sort(lam[(np.abs(lam.imag) < 1e-6) & (np.abs(lam) > 1e-3)].real)
    assert real.size == 2
    assert h.freq_hz[0, h.labels.index("isolator")] == pytest.approx(np.sqrt(real[0] * real[1]) / (2 * np.pi),
                                                                     rel=1e-6)
    code, out, _ = _run(["modes", "--damping", "0.999", "--isolator-hz", "30", "--step", "45"], capsys)
    assert code == 0 and "Traceback" not in out


def test_shipped_designs_fly_stable_over_the_whole_flight():
    # the verdict over every instant: every shipped design stays stable on 0-90 s (lateral on)
    for path in sorted(DESIGNS.glob("*.toml")):
        r = lvctrl.verify(path)
        assert r.stable, (path.name, r.verdict.lines())


def test_a_pole_at_the_origin_within_rounding_is_not_growth():
    # an integral on the payload acceleration (the notebook's lead + integral + notch
    # controller): the plant's zero at s = 0 cancels the integrator, so the closed loop has a
    # pole at the origin whose computed real part is +-1e-14 1/s depending on the machine's
    # LAPACK (it was reported UNSTABLE from 17 s to 81 s on x86_64 OpenBLAS, stable elsewhere)
    import control

    from lvctrl.design._margins import growth_rates
    from lvctrl.design._parts import ActuatorSpec, SensorSpec

    s = control.tf("s")
    w = 2 * np.pi * 50.0
    notch = control.tf([1, 0.04 * w, w * w], [1, w, w * w])
    k = control.ss(200.0 * (1 + 2 * np.pi * 8 / s) * (s / (2 * np.pi * 60) + 1) / (s / (2 * np.pi * 300) + 1)
                   * notch)
    k = control.ss(k.A, k.B, k.C, k.D, inputs=["a_payload_m_s2"], outputs=["actuator_n"])
    passive = lvctrl.load_design(DESIGNS / "passive_30hz.toml")
    host = dataclasses.replace(passive, name="lead_integral", sensor=SensorSpec("payload_accel"),
                               actuator=ActuatorSpec(6000.0))
    r = lvctrl.verify(host, controller=k, lateral=False, span_s=(10.0, 30.0))
    assert r.frozen.worst_rate_rad_s == 0.0 and r.stable  # the origin pole, snapped to 0
    # and the rule leaves growth that is not rounding alone: 1e-6 1/s on poles of modulus 1
    assert growth_rates(np.array([[-1.0, 1e-6 + 1j]]))[0] == 1e-6
    assert growth_rates(np.array([[-1.0, 1e-6 + 2000j]]))[0] == 0.0  # below 1e-9 x 2000 rad/s
