"""The fault campaign's causes, each as a class: every argument checked where it enters and
named, every count capped before work starts, one line and one exit code on closed streams."""

import math

import pytest

import lvctrl
import lvctrl.errors
from lvctrl._cli import main
from lvctrl.studies._runs import Execution

#: the flights in this process (the tests' numbers do not depend on where they run)
SERIAL = Execution(workers=1)


def test_a_changed_design_in_the_designer_is_named_and_described_anew(tmp_path):
    d = lvctrl.designer("designs/pid_32hz.toml")
    assert d.design.name == "pid_32hz"  # unchanged: the start's own name
    d.set(isolator_hz=24.0)
    new = d.design
    assert new.name.startswith("pid_32hz-") and new.name != "pid_32hz"
    assert new.name == f"pid_32hz-{lvctrl.content_hash(new)[:8]}"
    assert "isolator_hz 32 -> 24" in new.description and "changed in the designer" in new.description
    path = d.save(tmp_path / "mine.toml")
    back = lvctrl.load_design(path)
    assert back.name == new.name and back.isolator.freq_hz == 24.0
    # the same design in one table with its start: two names, two rows
    rows = lvctrl.compare(["designs/pid_32hz.toml", path], n_seeds=2, span_s=(20.0, 21.0), execution=SERIAL,
                          lateral=False)
    assert [r.design for r in rows] == ["pid_32hz", new.name]


@pytest.mark.parametrize("call, message", [
    (lambda d: d.set(kp="abc"), "kp: got 'abc'; allowed: a finite number"),
    (lambda d: d.set(kd=math.nan), "kd: got nan; allowed: a finite number"),
    (lambda d: d.click(complex(math.nan, 0.0)), r"s_point: got \(nan\+0j\); allowed: a finite point"),
    (lambda d: d.click("here"), "s_point: got 'here'; allowed: a finite point"),
])
def test_the_designer_names_a_bad_value(call, message):
    d = lvctrl.designer("designs/pid_32hz.toml")
    before = dict(d.params)
    with pytest.raises(ValueError, match=message):
        call(d)
    assert d.params == before


def test_a_design_argument_that_is_not_a_design_is_named():
    with pytest.raises(ValueError, match="design: got int 5; allowed: a Design, a design file's path or a "
                                         "shipped design's name"):
        lvctrl.designer(5)


def test_a_special_file_is_not_called_missing(capsys):
    assert main(["verify", "/dev/null"]) == 2
    assert "/dev/null: file: got a special file (a device or a pipe); allowed: a design file" in \
        capsys.readouterr().err


def test_export_writes_the_lateral_controller_beside_the_axial_one(tmp_path):
    import ctypes
    import shutil
    import subprocess

    import control
    import numpy as np

    from lvctrl.design._export import discrete_controller, export_c

    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler")
    d = lvctrl.load_design("designs/pid_32hz_rocking.toml")
    paths = export_c(d, tmp_path)
    assert [p.name for p in paths] == ["pid_32hz_rocking.h", "pid_32hz_rocking.c", "pid_32hz_rocking_lateral.h",
                                       "pid_32hz_rocking_lateral.c"]
    assert main(["export", "designs/pid_32hz_rocking.toml", "--c", str(tmp_path / "cli")]) == 0
    assert len(list((tmp_path / "cli").iterdir())) == 4  # the command writes both, not the axial one alone
    lib = tmp_path / "lat.so"
    subprocess.run([cc, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2", "-shared", "-fPIC",
                    "-o", str(lib), str(paths[3])], check=True, capture_output=True, text=True)
    so = ctypes.CDLL(str(lib))
    so.pid_32hz_rocking_lateral_step.restype = ctypes.c_double
    kd = discrete_controller(d, axis="lateral")
    n = max(1, kd.nstates)
    state = (ctypes.c_double * n)()
    so.pid_32hz_rocking_lateral_reset(ctypes.byref(state))
    u = np.random.default_rng(3).standard_normal((400, kd.ninputs)) * 0.01  # rad/s
    got = [so.pid_32hz_rocking_lateral_step(ctypes.byref(state), (ctypes.c_double * kd.ninputs)(*row),
                                            ctypes.c_double(27.0)) for row in u]
    want = np.ravel(control.forced_response(kd, T=np.arange(400) * kd.dt, U=u.T).outputs)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * max(1.0, np.max(np.abs(want))))


# -- every count and size capped, every option checked, before any work starts -------------------
@pytest.mark.parametrize("argv, message", [
    (["--seeds", "100000000000"], "--seeds: got 100000000000; allowed: an integer >= 2, at most 100000"),
    (["--held-out", "100000000000"], "--held-out: got 100000000000; allowed: an integer >= 0, at most 100000"),
    (["--payload-mass", "1200:2400:1000000000"], "--payload-mass: got '1200:2400:1000000000'; allowed: LO:HI:N"),
    (["--workers", "0"], "--workers: got 0; allowed: an integer >= 1"),
    (["--name", 'x"y'], "--name: got 'x\"y'; allowed: letters, digits"),
    (["--objective=payload_p95+"], "objective: got 'payload_p95+', an empty term"),
    (["--budget", "10000000"], "--budget: got 10000000; allowed: an integer >= 5, at most 1000000"),
])
def test_a_tune_refuses_what_it_cannot_do_before_it_searches(argv, message, capsys):
    import time

    start = time.perf_counter()
    assert main(["tune", "pid_32hz", "--free", "kp", "--span", "26:28", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err
    assert time.perf_counter() - start < 5.0  # refused, not searched


def test_a_parameter_freed_twice_is_refused(capsys):
    assert main(["tune", "pid_32hz", "--free", "kp=10:100,kp=50:90"]) == 2
    assert "--free: got 'kp' twice" in capsys.readouterr().err


def test_tune_refuses_an_empty_list_of_vehicles():
    with pytest.raises(ValueError, match="vehicles: got none"):
        lvctrl.tune("designs/pid_32hz.toml", "kp", n_seeds=2, held_out=0, span_s=(26.0, 28.0), vehicles=[],
                    search=lvctrl.studies.SearchOptions(budget=5))


def test_search_options_name_a_bad_flag():
    with pytest.raises(ValueError, match="prune: got 'no'; allowed: True, False"):
        lvctrl.studies.SearchOptions(prune="no")
    with pytest.raises(ValueError, match="progress: got 1; allowed: True, False"):
        lvctrl.studies.Execution(progress=1)


def test_one_vehicle_given_alone_is_a_list_of_one_not_its_letters():
    from lvctrl.studies._tune import _vehicle_cases  # noqa: PLC2701 - the argument's reading, directly

    cases = _vehicle_cases("thesis")
    assert len(cases) == 1 and cases[0].vehicle.name == lvctrl.load_vehicle().name


@pytest.mark.parametrize("text", ["[]", "null", '{"fingerprint": "x"}', '{"evaluations": [{"u": [0.5]}]}'])
def test_a_damaged_checkpoint_is_one_error_naming_it(tmp_path, capsys, text):
    cp = tmp_path / "c.json"
    cp.write_text(text)
    code = main(["tune", "pid_32hz", "--free", "kp", "--seeds", "2", "--held-out", "0", "--budget", "5",
                 "--span", "26:27", "--checkpoint", str(cp), "--quiet", "--out", str(tmp_path / "t.toml")])
    err = capsys.readouterr().err
    assert code == 2 and f"checkpoint {str(cp)!r}" in err and len(err.strip().splitlines()) == 1, err


def test_the_documented_user_controller_path_tunes():
    import control

    d = lvctrl.load_design("designs/pid_32hz.toml")
    r = lvctrl.tune(d, {"g": (10.0, 200.0)}, controller=lambda g: control.tf([g], [1]), n_seeds=2, held_out=0,
                    span_s=(26.0, 28.0), search=lvctrl.studies.SearchOptions(budget=5))
    assert r.feasible and r.design.controller_type == "statespace"
    assert r.design.controller.inputs == ("a_payload_m_s2",)  # python-control's u[0] read as the design's sensor


def test_a_user_controller_that_cannot_close_the_loop_is_refused_before_the_search():
    import control

    sys = control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]], inputs=["no_such_output"], outputs=["actuator_n"])
    with pytest.raises(ValueError, match=r"controller: at the start values .*'no_such_output'"):
        lvctrl.tune("designs/pid_32hz.toml", {"g": (1.0, 2.0)}, controller=lambda g: sys, n_seeds=2, held_out=0,
                    span_s=(26.0, 27.0), search=lvctrl.studies.SearchOptions(budget=5))


# -- closed streams and interrupts: one line, one exit code --------------------------------------
def _cli(*args, **kw):
    import subprocess
    import sys

    return subprocess.run([sys.executable, "-c", "import sys; from lvctrl._cli import run; sys.exit(run())", *args],
                          capture_output=True, text=True, **kw)


def test_a_closed_standard_output_is_one_line_and_the_files_are_written(tmp_path):
    import subprocess
    import sys

    csv_path = tmp_path / "m.csv"
    proc = subprocess.run(f"{sys.executable} -c 'import sys; from lvctrl._cli import run; sys.argv[0] = \"lvctrl\"; "
                          f"sys.exit(run())' modes --step 30 --csv {csv_path} >&-", shell=True, capture_output=False,
                          stderr=subprocess.PIPE, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.strip() == "lvctrl: standard output closed; the files asked for were written"
    assert csv_path.read_text().splitlines()[1].startswith("t_s,")


def test_an_error_that_a_ctrl_c_caused_ends_as_the_interrupt(monkeypatch, capsys):
    # a Ctrl-C that lands in a pybind11 module's initialisation (scipy.optimize._highspy._core, met
    # while python-control imports scipy.signal) comes out as ImportError("initialization failed")
    # with no KeyboardInterrupt chained; after the first Ctrl-C the command still ends with the
    # interrupt's one line and 130, while the same error without a Ctrl-C is raised as it is
    import argparse
    import signal

    from lvctrl import _cli

    def boom(args):
        if args.ctrl_c:
            _cli._CTRL_C.append(signal.SIGINT)
        raise ImportError("initialization failed")

    monkeypatch.setattr(_cli, "_CTRL_C", [])
    monkeypatch.setattr(signal, "signal", lambda *a: None)  # this test process keeps its Ctrl-C
    for ctrl_c in (True, False):
        parser = argparse.ArgumentParser()
        parser.set_defaults(command="modes", func=boom, ctrl_c=ctrl_c)
        monkeypatch.setattr(_cli, "build_parser", lambda parser=parser: parser)
        if ctrl_c:
            assert _cli._main([]) == 130
            assert capsys.readouterr().err.strip() == "lvctrl modes: interrupted"
        else:
            monkeypatch.setattr(_cli, "_CTRL_C", [])
            with pytest.raises(ImportError, match="initialization failed"):
                _cli._main([])


@pytest.mark.parametrize("window_s", [0.0, 60.0])
def test_a_ctrl_c_python_dropped_still_ends_the_command_as_interrupted(monkeypatch, capsys, window_s):
    # Python drops a KeyboardInterrupt raised inside a weakref callback or a __del__ ("Exception
    # ignored in ..."): here the command itself swallows the first one.  A second Ctrl-C
    # LOST_AFTER_S after it (0 here) stops the command then; one within the window is ignored (the
    # first's clean-up may be running) and the command runs to its end: status 130 either way
    import argparse
    import os
    import signal

    from lvctrl import _cli

    seen = []

    def swallowing(args):
        try:
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(1000):  # the handler runs between bytecodes
                pass
        except KeyboardInterrupt:
            seen.append("first")
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(1000):
            pass
        seen.append("ran to its end")
        return 0

    parser = argparse.ArgumentParser()
    parser.set_defaults(command="modes", func=swallowing)
    monkeypatch.setattr(_cli, "build_parser", lambda: parser)
    monkeypatch.setattr(_cli, "_CTRL_C", [])
    monkeypatch.setattr(_cli, "LOST_AFTER_S", window_s)
    before = signal.getsignal(signal.SIGINT)
    try:
        assert _cli.main([]) == 130
    finally:
        signal.signal(signal.SIGINT, before)  # this test process keeps its Ctrl-C
    assert seen == (["first"] if window_s == 0.0 else ["first", "ran to its end"])
    assert capsys.readouterr().err.strip() == "lvctrl modes: interrupted"


@pytest.mark.slow
def test_ctrl_c_twice_at_any_moment_is_one_line_and_130():
    # the first Ctrl-C makes every later one ignored at once: a second one during the clean-up's
    # imports (scipy's, ~0.3 s on a loaded machine) cannot give a traceback
    import os
    import signal
    import subprocess
    import sys
    import time

    for delay in (0.25, 0.4, 0.6, 0.9, 1.3, 2.0):
        proc = subprocess.Popen([sys.executable, "-c", "import sys; from lvctrl._cli import run; sys.exit(run())",
                                 "compare", "designs/pid_32hz_rocking.toml", "--seeds", "120", "--workers", "2",
                                 "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                start_new_session=True)
        time.sleep(delay)
        for _ in range(3):
            try:
                os.killpg(proc.pid, signal.SIGINT)
            except ProcessLookupError:
                break
            time.sleep(0.02)
        _, err = proc.communicate(timeout=120)
        if proc.returncode == 0:
            continue  # finished first
        assert proc.returncode == 130, (delay, err)
        assert len(err.strip().splitlines()) == 1 and err.strip().endswith("interrupted"), (delay, err)


# -- inputs checked where they enter, each error naming its file or argument ---------------------
def test_noise_draws_far_beyond_unit_variance_are_refused():
    import numpy as np

    with pytest.raises(ValueError, match="white_noise: got a draw of 1e.200; allowed: unit-variance draws"):
        lvctrl.verify("designs/pid_32hz.toml", white_noise=np.full((800, 2), 1e200), span_s=(20.0, 22.0),
                      lateral=False)


def test_a_noise_filter_beyond_its_polynomial_form_is_refused_in_the_vehicle_file(tmp_path):
    path = tmp_path / "v.toml"
    path.write_text('extends = "thesis"\nname = "v"\n[environment]\nhighpass_order = 40\n')
    with pytest.raises(lvctrl.errors.FileFormatError,
                       match=r"v.toml: \[environment\]: highpass_order: got 40; allowed: an integer from 1 to 12"):
        lvctrl.load_vehicle(path)


def test_an_error_in_the_file_a_vehicle_extends_is_named_there(tmp_path):
    from importlib import resources

    thesis = (resources.files("lvctrl") / "data" / "thesis.toml").read_text()
    (tmp_path / "parent.toml").write_text(thesis.replace("highpass_order = 4", "highpass_order = 40"))
    (tmp_path / "child.toml").write_text('extends = "parent.toml"\nname = "child"\n')
    with pytest.raises(lvctrl.errors.FileFormatError, match=r"parent.toml: \[environment\]: highpass_order: got 40.*"
                                                     r"\(in the vehicle .*child.toml extends\)"):
        lvctrl.load_vehicle(tmp_path / "child.toml")


@pytest.mark.parametrize("change, message", [
    (("design_time_s = 27.0", "design_time_s = nan"), r"bad.toml: design_time_s: got nan; allowed: a time >= 0 s"),
    (('description = "', 'description = "two\\nlines '), r"bad.toml: description: got .*allowed: one line of text"),
    (('description = "', 'description = "\\u001b[31m '), r"bad.toml: description: got .*allowed: one line of text"),
])
def test_a_design_file_is_named_in_every_error(tmp_path, change, message):
    text = open("designs/pid_32hz.toml").read()
    assert change[0] in text
    (tmp_path / "bad.toml").write_text(text.replace(change[0], change[1], 1))
    with pytest.raises(lvctrl.errors.FileFormatError, match=message):
        lvctrl.load_design(tmp_path / "bad.toml")


def test_a_boolean_sample_period_is_refused_not_flown_as_one_second(tmp_path):
    (tmp_path / "d.toml").write_text(
        'name = "d"\ndesign_time_s = 27.0\n[isolator]\nfreq_hz = 32.0\ndamping_ratio = 0.01\n[sensor]\n'
        'kind = "payload_accel"\n[controller]\ntype = "statespace"\nA = [[0.0]]\nB = [[1.0]]\nC = [[1.0]]\n'
        'D = [[0.0]]\ninputs = ["a_payload_m_s2"]\ndt = true\n')
    with pytest.raises(lvctrl.errors.FileFormatError,
                       match="dt: got True; allowed: 0 .continuous-time. or a sample period"):
        lvctrl.load_design(tmp_path / "d.toml")


def test_a_file_that_cannot_be_written_is_named_not_its_temporary_twin():
    from lvctrl.errors import WriteError

    d = lvctrl.design.shipped_design("pid_32hz")
    with pytest.raises(WriteError) as err:
        lvctrl.save_design(d, "/proc/x.toml")
    assert err.value.filename == "/proc/x.toml"


def test_a_controller_that_is_not_a_system_is_named():
    with pytest.raises(ValueError, match="axial: got str 'pid'; allowed: a python-control system"):
        lvctrl.sim.Controllers(axial="pid")


def test_a_symlinked_output_stays_a_link_and_a_dangling_folder_link_is_refused_first(tmp_path, capsys):
    import os

    real = tmp_path / "real.json"
    real.write_text("{}")
    os.symlink(real, tmp_path / "link.json")
    assert main(["verify", "pid_32hz", "--no-lateral", "--span", "20:21", "--json", str(tmp_path / "link.json")]) == 0
    assert (tmp_path / "link.json").is_symlink() and '"design": "pid_32hz"' in real.read_text()
    os.symlink(tmp_path / "nowhere", tmp_path / "figs")
    assert main(["verify", "pid_32hz", "--no-lateral", "--plot", str(tmp_path / "figs")]) == 2
    err = capsys.readouterr().err
    assert "--plot: got" in err and "which does not exist" in err and "# wrote" not in capsys.readouterr().out


def test_specs_check_their_options_before_flying(capsys):
    import time

    start = time.perf_counter()
    assert main(["specs", "pid_32hz", "--shock-margin-db", "nan"]) == 2
    assert "--shock-margin-db: got nan; allowed: a finite number" in capsys.readouterr().err
    assert time.perf_counter() - start < 5.0


def test_a_mistyped_force_limit_is_held_up_by_it_not_diverged():
    import dataclasses

    d = lvctrl.design.shipped_design("pid_32hz")
    typo = dataclasses.replace(d, actuator=dataclasses.replace(d.actuator, force_limit_n=6.0))
    r = lvctrl.verify(typo, lateral=False, span_s=(20.0, 30.0))
    assert r.verdict.text == "SATURATED" and r.diverged_at_s is None
    assert "a limit this far below the loop's own force" in r.report()


def test_workers_beyond_the_cores_are_capped_with_a_warning():
    import os
    import warnings

    from lvctrl.studies._runs import usable_workers

    cores = os.cpu_count() or 1
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        assert usable_workers(cores + 14) == cores
    assert any(f"capped at this machine's {cores} cores" in str(w.message) for w in seen)
    with pytest.raises(ValueError, match="workers: got 0; allowed: an integer >= 1"):
        usable_workers(0)


def test_a_stable_isolator_rocked_past_its_model_by_a_gust_is_not_called_unstable():
    import dataclasses

    v = lvctrl.load_vehicle()
    huge = dataclasses.replace(v, lateral=dataclasses.replace(v.lateral, gust_force_n=5e8))  # 25 000 times the gust
    r = lvctrl.verify(lvctrl.design._files.passive_design(10.0, 0.2), vehicle=huge, span_s=(50.0, 53.0))
    line = next(x for x in r.report().splitlines() if x.startswith("lateral DIVERGED"))
    assert "a rotation (rad) passed 1" in line and "did not grow from instability" in line
    assert "is unstable" not in line
