"""The lvctrl command, driven through main() as a user would."""

import csv
import json

import numpy as np
import pytest

import lvctrl
from lvctrl._cli import main


def test_modes_table(capsys):
    assert main(["modes", "--span", "0:90", "--step", "10", "--isolator-hz", "30"]) == 0
    out = capsys.readouterr().out
    assert "lv1_hz" in out and "isolator 30 Hz" in out
    assert len([ln for ln in out.splitlines() if ln.strip().startswith(("0.00", "90.00"))]) == 2


def test_modes_crossings(capsys):
    assert main(["modes", "--isolator-hz", "29", "--crossings"]) == 0
    out = capsys.readouterr().out
    rows = [ln.split() for ln in out.splitlines() if " lv2 " in f" {ln} " and "sub_component" in ln]
    assert len(rows) == 1 and 55 < float(rows[0][0]) < 65


def test_modes_csv_and_plot(tmp_path, capsys):
    path, png = tmp_path / "m.csv", tmp_path / "m.png"
    assert main(["modes", "--step", "5", "--csv", str(path), "--plot", str(png)]) == 0
    with path.open() as fh:
        made, *rows = list(csv.reader(fh))
    assert made[0].startswith("# lvctrl ") and "sha256:" in made[0]  # what made it, then the table
    assert rows[0][:5] == ["t_s", "lv1_hz", "lv2_hz", "isolator_hz", "sub_hz"]
    assert len(rows) == 1 + 19
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    "argv, message",
    [
        (["modes", "--isolator-hz", "-1"], "isolator_hz: got -1.0; allowed: a frequency 0.1 <= f <= 10000 Hz"),
        (["modes", "--damping", "1.5"], r"damping_ratio: got 1.5; allowed: [0, 1)"),
        (["modes", "--span", "0:800"], "--span: got END 800.0; allowed: 0 <= END < 764 s"),
        (["modes", "--step", "0"], "--step: got 0.0; allowed: a finite number > 0 s"),
        (["modes", "--vehicle", "/no/such.toml"], "vehicle file '/no/such.toml' does not exist"),
    ],
)
def test_errors_exit_2_with_a_message(argv, message, capsys):
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_masses(capsys):
    assert main(["masses", "--span", "0:0"]) == 0
    assert "73380.00" in capsys.readouterr().out


def test_flight_event_table_csv_and_plot(tmp_path, capsys):
    path, png = tmp_path / "f.csv", tmp_path / "f.png"
    assert main(["flight", "--end", "90", "--csv", str(path), "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    mach1 = [ln.split() for ln in out.splitlines() if ln.startswith("Mach 1")]
    assert len(mach1) == 1 and 26.0 < float(mach1[0][2]) < 28.0
    assert "max-q" in out and "stage1 burn-out + separation" in out
    with path.open() as fh:
        made, *rows = list(csv.reader(fh))
    assert made[0].startswith("# lvctrl ")
    for col in ("t_s", "altitude_m", "speed_m_s", "mach", "q_pa", "axial_g", "mass_kg", "thrust_n"):
        assert col in rows[0]
    assert len(rows) == 1 + 901 and float(rows[1][rows[0].index("mass_kg")]) == 73380.0
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_flight_bad_end(capsys):
    assert main(["flight", "--end", "900"]) == 2
    assert "t_end: got 900 s, outside the flight" in capsys.readouterr().err


@pytest.mark.slow
def test_design_command_prints_poles_margins_ppf_check_and_robustness(tmp_path, capsys):
    root = __import__("pathlib").Path(__file__).resolve().parents[1]
    bode, rl, nyq = tmp_path / "b.png", tmp_path / "r.png", tmp_path / "n.png"
    assert main(["design", str(root / "designs" / "ppf_thesis_32hz.toml"), "--bode", str(bode),
                 "--rlocus", str(rl), "--nyquist", str(nyq), "--robust"]) == 0
    out = capsys.readouterr().out
    assert "closed loop at the design instant: stable" in out
    assert "PPF normalised gain -0.005815 (the sscont3ppf sign): statically stable (< 1)" in out
    assert "margins (the loop broken at the actuator): gain" in out
    assert "# stable with margins at all 91 instants 0-90 s" in out
    rows = [ln for ln in out.splitlines() if ln[:6].strip().replace(".", "").isdigit()]
    assert len(rows) == 91
    for png in (bode, rl, nyq):
        assert png.read_bytes()[:4] == b"\x89PNG"


def test_design_command_errors(tmp_path, capsys):
    root = __import__("pathlib").Path(__file__).resolve().parents[1]
    assert main(["design", str(tmp_path / "none.toml")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["design", str(root / "designs" / "baseline.toml"), "--bode", "x.png"]) == 2
    assert "--bode/--rlocus/--nyquist: got the passive design 'baseline'" in capsys.readouterr().err


@pytest.mark.slow
def test_verify_command_writes_figures_and_json(tmp_path, capsys):
    import json

    root = __import__("pathlib").Path(__file__).resolve().parents[1]
    out = tmp_path / "out"
    assert main(["verify", str(root / "designs" / "ppf_thesis_32hz.toml"), "--span", "24:30",
                 "--plot", str(out), "--json", str(out / "r.json")]) == 0
    text = capsys.readouterr().out
    assert "payload RMS (g)" in text and "baseline" in text
    data = json.loads((out / "r.json").read_text())
    assert data["design"] == "ppf_thesis_32hz" and data["span_s"] == [24.0, 30.0]
    assert data["stable"] is True and data["seed"] == 0
    for kind in ("psd", "spectrogram", "transmission", "history", "lateral"):
        assert (out / f"ppf_thesis_32hz_{kind}.png").read_bytes()[:4] == b"\x89PNG"
    lat = data["lateral"]
    assert lat["envelope_m"] == 0.0254 and lat["gnc_floor_hz"] == 6.0
    assert 0 < lat["peak_payload_top_m"] < lat["envelope_m"] and lat["envelope_ok"] is True
    assert "outside the span" in text  # the max-q gust (51 s) is not in 24-30 s


def test_verify_command_bad_span(capsys):
    root = __import__("pathlib").Path(__file__).resolve().parents[1]
    assert main(["verify", str(root / "designs" / "baseline.toml"), "--span", "0-90"]) == 2
    assert "--span: got" in capsys.readouterr().err


def test_modes_lateral_table_and_floor_crossing(capsys):
    assert main(["modes", "--lateral", "--isolator-hz", "30", "--span", "0:10", "--step", "5"]) == 0
    out = capsys.readouterr().out
    assert "lateral (rocking) modes, 'ring' ring reading" in out
    rows = [line.split() for line in out.splitlines() if line.strip()[:1].isdigit()]
    # the table's rocking column is lvctrl.modes(axis="lateral")'s isolator mode
    ref = lvctrl.modes([0.0, 5.0, 10.0], isolator_hz=30.0, axis="lateral")["isolator"]
    np.testing.assert_allclose([float(r[3]) for r in rows], ref, atol=1e-4)
    # a 13.2 Hz axial isolator rocks below the 6 Hz floor at lift-off and rises through it
    assert main(["modes", "--lateral", "--isolator-hz", "13.2", "--span", "0:80", "--step", "1",
                 "--crossings"]) == 0
    out = capsys.readouterr().out
    assert any("isolator" in line and "gnc_floor" in line and " up " in line
               for line in out.splitlines())
    assert main(["modes", "--reading", "thesis", "--span", "0:1"]) == 2
    assert "applies to axis='lateral' only" in capsys.readouterr().err


def test_masses_lateral_prints_inertias_about_the_cm(capsys):
    assert main(["masses", "--lateral", "--span", "0:100", "--step", "50"]) == 0
    rows = [line.split() for line in capsys.readouterr().out.splitlines()
            if line.strip()[:1].isdigit()]
    assert [float(r[0]) for r in rows] == [0.0, 50.0, 100.0]
    from lvctrl.model._inertia import lateral_properties

    for r in rows:
        lp = lateral_properties(float(r[0]))
        # I_V is the sum of the component inertias about the vehicle CM (parallel axes)
        assert float(r[6]) == pytest.approx(lp.inertia_about_vehicle_cm_kg_m2.sum(), rel=1e-4)
        assert float(r[7]) == pytest.approx(lp.vehicle_cm_m, abs=1e-4)
    # lift-off: 2.503e6 kg m^2 about the CM at 7.536 m (tests/test_lateral_massprops.py)
    assert float(rows[0][6]) == pytest.approx(2.503e6, rel=1e-3)


def test_verify_exits_3_when_the_lateral_loop_diverges(tmp_path, monkeypatch, capsys):
    # a lateral PPF with a normalised gain of 3 is statically unstable; load_design refuses
    # it, so its design-instant check is switched off here to fly it anyway
    import lvctrl.design._controllers

    monkeypatch.setattr(lvctrl.design._controllers, "check_design", lambda design, vehicle=None: design)
    root = __import__("pathlib").Path(__file__).resolve().parents[1]
    text = (root / "designs" / "passive_30hz.toml").read_text() + (
        '\n[lateral]\nsensor = "rocking"\n\n[lateral.controller]\ntype = "ppf"\n\n'
        "[[lateral.controller.filters]]\nfreq_hz = 20.0\ndamping_ratio = 0.1\ngain = 3.0\n")
    path = tmp_path / "unstable_lateral.toml"
    path.write_text(text)
    assert main(["verify", str(path), "--span", "20:30"]) == 3
    out = capsys.readouterr().out
    assert "lateral DIVERGED at t = " in out and "envelope: VIOLATED" in out


def test_the_console_script_loads_openblas_without_threads_of_its_own():
    # `run` (the console script) sets OPENBLAS_NUM_THREADS=1 before numpy and scipy load their
    # OpenBLAS, so neither starts a thread (each spins ~0.1 s at load); a caller's own value is
    # kept.  Without it threadpoolctl reports one thread per core (2 on CI).
    import os
    import subprocess
    import sys

    script = ("import json, sys\n"
              "from lvctrl._cli import run\n"
              "sys.argv = ['lvctrl', '--version']\n"
              "try:\n    run()\nexcept SystemExit:\n    pass\n"
              "import numpy, scipy.linalg\n"
              "from threadpoolctl import threadpool_info\n"
              "print(json.dumps([i['num_threads'] for i in threadpool_info() if i['internal_api'] == 'openblas']))\n")
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True)
    threads = json.loads(out.stdout.splitlines()[-1])
    assert threads and all(t == 1 for t in threads), threads
    env["OPENBLAS_NUM_THREADS"] = "2"  # the caller's value, kept
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True)
    assert all(t == 2 for t in json.loads(out.stdout.splitlines()[-1]))


def test_the_console_script_defers_the_numpy_modules_lvctrl_does_not_use():
    # scipy 1.17's array_api_compat star-imports numpy, loading numpy.f2py (its Fortran parser,
    # charset_normalizer), numpy.testing and numpy.ma in every process that imports scipy.linalg;
    # after run() (lvctrl._startup.prepare_process) they are lazy: not executed by that import,
    # executed, and working, at their first use
    import subprocess
    import sys

    script = ("import json, sys\n"
              "{prepare}\n"
              "import scipy.linalg\n"
              "ran = ['numpy.f2py.crackfortran' in sys.modules, 'numpy.ma.core' in sys.modules]\n"
              "import numpy as np\n"
              "np.testing.assert_allclose(np.ma.masked_array([1.0, 2.0], [0, 1]).sum(), 1.0)\n"
              "print(json.dumps(ran + ['numpy.ma.core' in sys.modules]))\n")
    plain = subprocess.run([sys.executable, "-c", script.format(prepare="")], capture_output=True, text=True,
                           check=True)
    assert json.loads(plain.stdout) == [True, True, True]  # why the deferral is there
    lean = subprocess.run([sys.executable, "-c", script.format(
        prepare="from lvctrl._startup import prepare_process; prepare_process(); prepare_process()")],
        capture_output=True, text=True, check=True)
    assert json.loads(lean.stdout) == [False, False, True]


def test_a_ctrl_c_after_the_console_scripts_command_is_ignored_not_its_death():
    # after run()'s command is done, SIGINT stays ignored while the process exits (a finished
    # command's Ctrl-C would otherwise meet Python's handler and kill it by the signal, status
    # -2 and no line: what CI saw when a comparison ended as the signal arrived); main() called
    # in a process of its own caller's puts the caller's handler back
    import subprocess
    import sys

    script = ("import signal, sys\n"
              "from lvctrl._cli import {fn}\n"
              "code = {call}\n"
              "print(code, signal.getsignal(signal.SIGINT) is signal.SIG_IGN,"
              " signal.getsignal(signal.SIGINT) is signal.default_int_handler)\n")
    for fn, call, want in (("run", "(sys.argv.__setitem__(slice(1, None), ['masses']), run())[1]", "0 True False"),
                           ("main", "main(['masses'])", "0 False True")):
        out = subprocess.run([sys.executable, "-c", script.format(fn=fn, call=call)], capture_output=True,
                             text=True, check=True)
        assert out.stdout.splitlines()[-1] == want, (fn, out.stdout[-200:])
