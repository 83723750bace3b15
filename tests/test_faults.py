"""Nothing lost, nothing misreported: bad input, file-system faults, signals and pipes.

Each case runs the command as a user would (in-process through ``lvctrl._cli.main``, or
as a child process where a signal or a pipe is involved) and checks the exit status,
that the error is one line naming the culprit (no traceback), and that an existing
output file is intact or the new one complete.
"""

from __future__ import annotations

import csv
import errno
import json
import os
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

import lvctrl
from lvctrl._cli import build_parser, main
from lvctrl._outputs import atomic_open
from lvctrl.sim._engine.options import EngineOptions
from lvctrl.studies._runs import Execution

ROOT = Path(__file__).resolve().parents[1]
DESIGNS = ROOT / "designs"
THESIS = ROOT / "src" / "lvctrl" / "data" / "thesis.toml"
#: the command as its console script runs it (pyproject.toml's [project.scripts] entry)
ENTRY = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]["lvctrl"]
LVCTRL = [sys.executable, "-c", "import sys; from {} import {} as run; sys.exit(run())".format(*ENTRY.split(":"))]


def _one_line_error(err: str, *needles: str) -> None:
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])


def _run(argv, capsys) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


# -- output locations, checked before the computation ---------------------------------
def test_a_file_as_the_output_folder(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    code, out, err = _run(["flight", "--csv", blocker / "f.csv"], capsys)
    assert code == 2 and out == ""  # nothing computed, nothing printed
    _one_line_error(err, "--csv: got", f"where {str(blocker)!r} is a file")


def test_an_output_folder_that_cannot_be_created(capsys):
    # /proc does not take new entries, whoever asks (root included)
    code, out, err = _run(["verify", DESIGNS / "pid_32hz.toml", "--json", "/proc/lvctrl/r.json"], capsys)
    assert code == 2 and out == ""
    _one_line_error(err, "--json", "/proc/lvctrl")


def test_a_directory_as_the_output_file(tmp_path, capsys):
    code, out, err = _run(["modes", "--csv", tmp_path], capsys)
    assert code == 2 and out == ""
    _one_line_error(err, "--csv", "which is a directory")


def test_plot_into_a_missing_folder_creates_it(tmp_path, capsys):
    target = tmp_path / "nodir" / "m.png"
    code, _, _ = _run(["modes", "--step", "30", "--plot", target], capsys)
    assert code == 0 and target.stat().st_size > 1000


def test_reproduce_does_not_write_into_docs_by_default():
    args = build_parser().parse_args(["reproduce"])
    assert args.out == "out"


# -- disk full, Ctrl-C, closed pipes, concurrent writers --------------------------------
def test_disk_full_on_a_device_is_one_line_and_status_1(capsys):
    if not Path("/dev/full").exists():
        pytest.skip("no /dev/full")
    code, _, err = _run(["modes", "--step", "30", "--csv", "/dev/full"], capsys)
    assert code == 1
    _one_line_error(err, "/dev/full", "No space left on device")
    assert Path("/dev/full").is_char_device()  # written in place, never renamed over


def test_disk_full_mid_write_leaves_the_old_file(tmp_path, monkeypatch, capsys):
    target = tmp_path / "flight.csv"
    target.write_text("the previous, complete file\n")

    class Full:
        """A writer that fills the disk after the header."""

        def __init__(self, fh):
            self.fh, self.rows = fh, 0

        def writerow(self, row):
            self.rows += 1
            if self.rows > 1:
                raise OSError(errno.ENOSPC, "No space left on device")
            self.fh.write(",".join(map(str, row)) + "\n")

        def writerows(self, rows):
            for row in rows:
                self.writerow(row)

    import csv as csv_module

    monkeypatch.setattr(csv_module, "writer", Full)
    code, _, err = _run(["flight", "--csv", target], capsys)
    assert code == 1
    _one_line_error(err, str(target), "No space left on device")
    assert target.read_text() == "the previous, complete file\n"
    assert _leftovers(tmp_path) == []


@pytest.mark.slow
def test_ctrl_c_exits_130_and_keeps_the_previous_file(tmp_path):
    good = tmp_path / "good.csv"
    good.write_text("t_s,a\n0,1\n")
    # a comparison of 80 seeds on one worker runs for several seconds
    proc = subprocess.Popen(LVCTRL + ["compare", str(DESIGNS / "pid_32hz_rocking.toml"), "--seeds", "80",
                                      "--workers", "1", "--quiet", "--csv", str(good)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(2.0)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    if proc.returncode == 0:
        pytest.skip("the command finished before the signal arrived")
    assert proc.returncode == 130
    _one_line_error(err, "interrupted")
    assert good.read_text() == "t_s,a\n0,1\n"
    assert _leftovers(tmp_path) == []


@pytest.mark.slow
@pytest.mark.parametrize("workers", ["1", "2"])
def test_ctrl_c_to_the_process_group_of_a_comparison(workers):
    # a terminal's Ctrl-C reaches the whole process group: the parent and its workers
    proc = subprocess.Popen(LVCTRL + ["compare", str(DESIGNS / "pid_32hz_rocking.toml"), "--seeds", "120",
                                      "--workers", workers, "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    time.sleep(2.0)
    os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    if proc.returncode == 0:
        pytest.skip("the comparison finished before the signal arrived")
    assert proc.returncode == 130, err
    _one_line_error(err, "interrupted")


#: a child whose Ctrl-C arrives while the command's modules load: a meta-path finder sends SIGINT
#: when ``argv[2]`` is looked up (once; "datetime" while numpy is importing: from its C code)
_CTRL_C_WHILE_LOADING = """
import os, signal, sys
if sys.argv[1] == "ignored":
    signal.signal(signal.SIGINT, signal.SIG_IGN)
wanted, fired = sys.argv[2], []
class CtrlC:
    @staticmethod
    def find_spec(name, path, target=None):
        if name == wanted and not fired and (name != "datetime" or "numpy" in sys.modules):
            fired.append(name)
            os.kill(os.getpid(), signal.SIGINT)
        return None
sys.meta_path.insert(0, CtrlC)
sys.argv = ["lvctrl", "modes", "--span", "0:1"]
from {} import {} as run
sys.exit(run())
"""


@pytest.mark.parametrize("sigint,module", [("default", "lvctrl._commands"), ("ignored", "lvctrl._commands"),
                                           ("default", "datetime")])
def test_ctrl_c_while_the_command_loads_is_one_line(sigint, module):
    # Python's own handler would raise KeyboardInterrupt inside the imports: a traceback, status 1
    # (what the console script gave when it named lvctrl._cli:run); the entry's handler ends it with
    # one line and 130.  One inside numpy's C initialisation (its import of datetime) comes out as
    # numpy's ImportError, which was a traceback too.  A SIGINT the caller ignores (a background
    # job) stays ignored: the command runs on.
    code = _CTRL_C_WHILE_LOADING.format(*ENTRY.split(":"))
    proc = subprocess.run([sys.executable, "-c", code, sigint, module], capture_output=True, text=True,
                          timeout=120)
    if sigint == "ignored":
        assert (proc.returncode, proc.stderr) == (0, ""), proc.stderr
        assert proc.stdout.startswith("#")  # the modes' table
    else:
        assert proc.returncode == 130, proc.stderr
        assert proc.stderr == "lvctrl: interrupted\n"


def test_a_pipe_closed_early_is_not_a_traceback():
    proc = subprocess.Popen(LVCTRL + ["modes", "--step", "0.01", "--span", "0:90"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    first = proc.stdout.readline()
    proc.stdout.close()  # as `| head -1` does
    err = proc.stderr.read().decode()
    proc.wait(timeout=60)
    assert first.startswith(b"#")
    assert proc.returncode == 0
    _one_line_error(err, "output pipe closed")


@pytest.mark.slow
def test_concurrent_writers_leave_one_complete_file(tmp_path):
    target = tmp_path / "same.csv"
    argv = LVCTRL + ["verify", str(DESIGNS / "passive_30hz.toml"), "--span", "20:22", "--no-lateral",
                     "--csv", str(target)]
    for _ in range(2):
        procs = [subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE) for _ in range(3)]
        assert all(p.wait(timeout=120) == 0 for p in procs)
        made, *rows = list(csv.reader(target.open()))
        # what made it, then 2 s at 400 Hz: a header and 800 rows, every row as long as the header
        assert made[0].startswith("# lvctrl ")
        assert len(rows) == 801 and {len(r) for r in rows} == {len(rows[0])}
    assert _leftovers(tmp_path) == []


def test_atomic_open_removes_its_temporary_on_failure(tmp_path):
    target = tmp_path / "x.txt"
    target.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_open(target) as fh:
            fh.write("half")
            raise RuntimeError("the computation failed")
    assert target.read_text() == "old" and _leftovers(tmp_path) == []


# -- a loop held up by its force limit is not stable ------------------------------------
UNSTABLE_PID = """name = "pid_kd1000"
design_time_s = 27.0
[isolator]
freq_hz = 32.0
damping_ratio = 0.01
[sensor]
kind = "payload_accel"
[actuator]
force_limit_n = {limit}
[controller]
type = "pid"
kp = 0.0
ki = 0.0
kd = 1000.0
derivative_filter_hz = 200.0
"""


def test_a_saturated_unstable_loop_is_reported_unstable(tmp_path, capsys):
    path = tmp_path / "pid_kd1000.toml"
    path.write_text(UNSTABLE_PID.format(limit=6000.0))
    out_json = tmp_path / "r.json"
    code, out, _ = _run(["verify", path, "--no-lateral", "--json", out_json], capsys)
    assert code == 3
    assert "UNSTABLE at t = 0.0000 s: the frozen closed loop is unstable" in out and "SATURATED" in out
    summary = json.loads(out_json.read_text())
    # unstable from the start, at its limit in most holds, and at 0.5 s its force over a hold
    # passes twice the limit: the loop outruns the 400 Hz limiter (DIVERGED, the flight cut there)
    assert summary["stable"] is False and summary["verdict"] == "UNSTABLE SATURATED DIVERGED"
    # its frozen closed loop has a pole in the right half plane (python-control's own poles)
    assert lvctrl.design.closed_loop(lvctrl.load_design(path)).poles().real.max() > 0
    assert summary["frozen_max_real_rad_s"] > 0 and summary["saturated_fraction"] > 0.5


def test_design_report_of_an_unstable_loop_gives_no_frozen_rms(tmp_path, capsys):
    path = tmp_path / "pid_kd1000.toml"
    path.write_text(UNSTABLE_PID.format(limit=0.0))
    code, out, _ = _run(["design", path], capsys)
    assert code == 0
    assert "UNSTABLE (a pole at Re =" in out
    assert "frozen RMS under the environment at 27 s: none" in out


def test_shipped_designs_stay_stable_under_the_rule():
    for name in ("pid_32hz", "lqg_32hz", "ppf_thesis_32hz"):
        r = lvctrl.verify(DESIGNS / f"{name}.toml", span_s=(25.0, 27.0), lateral=False)
        assert r.stable and r.verdict.text == "stable" and r.frozen_stable, name


# -- a vehicle that cannot fly, names that escape, numbers out of range ------------------
def test_a_vehicle_without_lift_off_thrust_never_leaves_the_ground(tmp_path, capsys):
    text = THESIS.read_text().replace("thrust_sl_n = 1313900.0", "thrust_sl_n = 0.0", 1)
    path = tmp_path / "nothrust.toml"
    path.write_text(text)
    code, out, err = _run(["flight", "--vehicle", path], capsys)
    assert code == 2 and out == ""
    _one_line_error(err, str(path), "never leaves the ground")


def test_a_design_name_cannot_escape_the_output_folder(tmp_path, capsys):
    text = (DESIGNS / "pid_32hz.toml").read_text().replace('name = "pid_32hz"', 'name = "../../ESCAPED"')
    path = tmp_path / "esc.toml"
    path.write_text(text)
    code, _, err = _run(["verify", path, "--plot", tmp_path / "a" / "b"], capsys)
    assert code == 2
    _one_line_error(err, str(path), "name: got '../../ESCAPED'")
    assert not list(tmp_path.parent.glob("ESCAPED*"))


@pytest.mark.parametrize("argv, needle", [
    (["modes", "--isolator-hz", "1e300"], "isolator_hz: got 1e+300; allowed: a frequency"),
    (["modes", "--isolator-hz", "1e-300"], "isolator_hz: got 1e-300; allowed: a frequency"),
    (["modes", "--step", "1e-9"], "--step: got 1e-09 s"),
    (["modes", "--step", "inf"], "--step: got inf"),
    (["sweep", "passive", "--to-hz", "inf"], "--to-hz: got inf"),
    (["verify", str(DESIGNS / "pid_32hz.toml"), "--seed", "-1"], "seed: got -1"),
    (["compare", "nope/*.toml"], "designs: got 'nope/*.toml'"),
    (["verify", str(DESIGNS)], "got a directory; allowed: a design file"),
])
def test_bad_arguments_are_one_line_naming_the_value(argv, needle, capsys):
    code, _, err = _run(argv, capsys)
    assert code == 2
    _one_line_error(err, needle)


def test_extreme_numbers_in_files_name_file_and_key(tmp_path, capsys):
    for old, new, key in (("k_lower_upper_n_m = 4.0e8", "k_lower_upper_n_m = 1e300",
                           "[structure] k_lower_upper_n_m"),
                          ("mass_kg = 1780.0", "mass_kg = 1e300", "[payload] mass_kg")):
        path = tmp_path / "extreme.toml"
        path.write_text(THESIS.read_text().replace(old, new))
        code, _, err = _run(["modes", "--vehicle", path], capsys)
        assert code == 2
        _one_line_error(err, str(path), f"{key}: got 1e+300")
    design = tmp_path / "huge.toml"
    design.write_text((DESIGNS / "passive_30hz.toml").read_text().replace("freq_hz = 30.0", "freq_hz = 1e300"))
    code, _, err = _run(["verify", design], capsys)
    assert code == 2
    _one_line_error(err, str(design), "freq_hz: got 1e+300")
    raw = tmp_path / "latin1.toml"
    raw.write_bytes(b'name = "caf\xe9"\n')
    code, _, err = _run(["design", raw], capsys)
    assert code == 2
    _one_line_error(err, str(raw), "not UTF-8")


def test_workers_are_capped_at_the_runs_and_cores(capsys):
    from lvctrl.studies._runs import Run, execute

    design = lvctrl.load_design(DESIGNS / "passive_30hz.toml")
    with pytest.warns(UserWarning, match="workers: 1000 capped at"):
        out = execute([Run(design, (s,), (20.0, 20.5)) for s in range(2)], execution=Execution(workers=1000))
    assert len(out) == 2


# -- silent acceptances ------------------------------------------------------------------
def test_engine_options_and_noise_are_checked():
    from lvctrl.flight._integrate import fly
    from lvctrl.sim._verification.flying import simulate_design

    d = lvctrl.load_design(DESIGNS / "passive_30hz.toml")
    flight = fly(t_end=21.0)
    draws = np.zeros((40, 2))
    for bad in ({"max_block_s": 0.0}, {"max_block_s": -1.0}, {"refresh_tol": float("nan")}):
        name = next(iter(bad))
        with pytest.raises(ValueError, match=f"{name}: got"):
            simulate_design(d, flight, draws, 20.0, engine=EngineOptions(**bad))
    with pytest.raises(ValueError, match="white_noise: got complex values"):
        lvctrl.verify(d, span_s=(20.0, 20.1), white_noise=np.ones((40, 2)) * (1 + 1j))


def test_npz_is_written_under_the_name_given(tmp_path, capsys):
    target = tmp_path / "noext"
    code, out, _ = _run(["verify", DESIGNS / "passive_30hz.toml", "--span", "20:21", "--no-lateral",
                         "--npz", target], capsys)
    assert code == 0 and f"# wrote {target}" in out
    assert target.is_file() and not (tmp_path / "noext.npz").exists()
    assert np.load(target)["t_s"].size == 400


def test_a_coast_reports_no_change_against_a_zero_baseline(capsys):
    # 760-763 s: every motor has burnt out, the fairing is gone: nothing excites the chain
    code, out, _ = _run(["verify", DESIGNS / "pid_32hz.toml", "--span", "760:763", "--no-lateral"], capsys)
    assert code == 0
    assert "n/a" in out and "%" not in out.split("change %")[1].split("peak")[0].replace("n/a", "")


def test_an_existing_file_as_an_output_folder(tmp_path, capsys):
    # --plot and --out name folders: an existing file there is refused before any work
    existing = tmp_path / "f"
    existing.write_text("keep me")
    code, out, err = _run(["verify", DESIGNS / "passive_30hz.toml", "--plot", existing], capsys)
    assert code == 2 and out == ""
    _one_line_error(err, "--plot", "is a file")
    code, out, err = _run(["reproduce", "--out", existing], capsys)
    assert code == 2 and out == ""
    _one_line_error(err, "--out", "is a file")
    assert existing.read_text() == "keep me"


def test_a_ppf_statically_stable_but_dynamically_unstable_is_said_so(tmp_path, capsys):
    # the thesis PPF with 500 times its gain: normalised gain -2.9 in the sscont3ppf sign
    # (statically fine, 1 - gamma > 0), but its frozen closed loop has a right-half-plane pole
    text = (DESIGNS / "ppf_thesis_32hz.toml").read_text().replace("gain = 0.002", "gain = 1.0")
    path = tmp_path / "ppf_big.toml"
    path.write_text(text)
    code, out, _ = _run(["design", path], capsys)
    assert code == 0
    assert "(the sscont3ppf sign): statically stable (< 1); the closed loop is dynamically UNSTABLE" in out
    assert lvctrl.design.closed_loop(lvctrl.load_design(path)).poles().real.max() > 0


def test_lateral_crossings_are_against_the_rocking_mode(capsys):
    # a 32 Hz axial isolator rocks at ~14 Hz: nothing crosses "isolator" at 32 Hz laterally
    code, out, _ = _run(["modes", "--lateral", "--crossings", "--isolator-hz", "32"], capsys)
    assert code == 0
    rows = [line.split() for line in out.splitlines()[2:] if "isolator" in line]
    hist = lvctrl.modes(np.arange(0.0, 91.0, 1.0), isolator_hz=32.0, axis="lateral")
    rocking = hist.freq_hz[:, lvctrl.model.MODE_LABELS.index("isolator")]
    for row in rows:
        assert abs(float(row[4]) - 32.0) > 5.0  # not the axial isolator frequency
        assert rocking.min() - 1.0 <= float(row[4]) <= rocking.max() + 1.0


def test_every_dotted_name_the_readme_and_guide_name_imports_as_written():
    # `lvctrl.a.b.c` in the README or a guide page: the longest prefix that is a module imports
    # (``from lvctrl.a import b`` works for a module named so), and the rest are its attributes
    import importlib
    import re
    import types

    root = Path(__file__).resolve().parents[1]
    pages = [root / "README.md", *sorted((root / "docs" / "guide").glob("*.md"))]
    names = {m for p in pages for m in re.findall(r"`(lvctrl(?:\.[A-Za-z_]\w*)+)", p.read_text())}
    assert len(names) > 20
    for name in sorted(names):
        parts = name.split(".")
        for cut in range(len(parts), 0, -1):
            try:
                obj = importlib.import_module(".".join(parts[:cut]))
                break
            except ModuleNotFoundError:
                continue
        for attr in parts[cut:]:
            assert hasattr(obj, attr), f"{name}: {'.'.join(parts[:cut])} has no {attr!r}"
            obj = getattr(obj, attr)
            # a module reached as an attribute only (an alias) is not importable by that name
            assert not isinstance(obj, types.ModuleType), f"{name}: a module alias, `from {name} import` fails"


# -- the command line itself ---------------------------------------------------------------
def test_every_help_prints_and_exits_0(capsys):
    # argparse formats each help string with %-interpolation: an unescaped % crashes --help
    parser = build_parser()
    commands = next(a for a in parser._actions if a.dest == "command").choices
    for argv in [["--help"]] + [[name, "--help"] for name in commands]:
        with pytest.raises(SystemExit) as stop:
            parser.parse_args(argv)
        out, err = capsys.readouterr()
        assert stop.value.code == 0 and "usage: lvctrl" in out and err == "", argv


@pytest.mark.parametrize("argv, needle", [
    (["compare", str(DESIGNS / "pid_32hz.toml"), "--seed", "3"], "unrecognized arguments: --seed 3"),
    (["verify"], "the following arguments are required: design"),
    (["nope"], "invalid choice: 'nope'"),
])
def test_argument_errors_are_one_line_and_no_prefix_matching(argv, needle, capsys):
    # `--seed` is not `--seeds`: a prefix is refused, not silently taken for another option
    code, out, err = _run(argv, capsys)
    assert code == 2 and out == ""
    _one_line_error(err, needle)


def test_files_are_written_with_the_umask_mode(tmp_path, capsys):
    # a temporary file renamed into place keeps mkstemp's 0600 unless the mode is set: a
    # report another user in the group cannot read is a loss too
    old = os.umask(0o022)
    try:
        code, _, _ = _run(["flight", "--csv", tmp_path / "f.csv"], capsys)
    finally:
        os.umask(old)
    assert code == 0
    assert (tmp_path / "f.csv").stat().st_mode & 0o777 == 0o644


def test_a_closed_pipe_keeps_the_files_and_the_status(tmp_path):
    # `lvctrl verify unstable.toml --json r.json | head -1`: the JSON is written and the
    # status is the verdict's (3, not stable), not 0 and not a traceback
    design = tmp_path / "unstable.toml"
    design.write_text(UNSTABLE_PID.format(limit=6000.0))
    report = tmp_path / "r.json"
    proc = subprocess.Popen(LVCTRL + ["verify", str(design), "--span", "20:21", "--no-lateral",
                                      "--json", str(report)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    first = proc.stdout.readline()
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 3
    assert first and json.loads(report.read_text())["stable"] is False
    _one_line_error(err, "output pipe closed", "written")


def test_a_file_that_cannot_be_read_is_named(tmp_path, monkeypatch, capsys):
    # permission denied on a design file is a file error naming it, not a traceback
    path = tmp_path / "locked.toml"
    path.write_text((DESIGNS / "passive_30hz.toml").read_text())
    real_open = Path.open

    def refuse(self, *args, **kwargs):
        if self == path:
            raise PermissionError(errno.EACCES, "Permission denied", str(self))
        return real_open(self, *args, **kwargs)

    monkeypatch.setattr(Path, "open", refuse)
    code, _, err = _run(["design", path], capsys)
    assert code == 2
    _one_line_error(err, str(path), "cannot read it", "Permission denied")


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full")
def test_a_figure_onto_a_full_disk_is_one_line_and_status_1(capsys):
    # a figure is rendered to memory and written through atomic_open like every file: on a
    # full device it is exit 1 (it was "# wrote /dev/full", status 0)
    code, out, err = _run(["flight", "--plot", "/dev/full"], capsys)
    assert code == 1 and "# wrote" not in out
    _one_line_error(err, "cannot write '/dev/full'", "No space left on device")


@pytest.mark.slow
def test_a_second_ctrl_c_while_workers_stop_is_still_one_line():
    # an impatient user presses Ctrl-C twice: the second must not interrupt the clean-up
    proc = subprocess.Popen(LVCTRL + ["compare", str(DESIGNS / "pid_32hz_rocking.toml"), "--seeds", "120",
                                      "--workers", "2", "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    time.sleep(2.5)
    os.killpg(proc.pid, signal.SIGINT)
    time.sleep(0.05)
    try:
        os.killpg(proc.pid, signal.SIGINT)
    except ProcessLookupError:
        pass
    out, err = proc.communicate(timeout=120)
    if proc.returncode == 0:
        pytest.skip("the comparison finished before the signal arrived")
    assert proc.returncode == 130, err
    _one_line_error(err, "interrupted")


# -- work that cannot be done is refused before it starts ---------------------------------
def test_a_hundred_million_seeds_are_refused_at_once(capsys):
    start = time.perf_counter()
    code, out, err = _run(["compare", DESIGNS / "pid_32hz.toml", "--seeds", "100000000"], capsys)
    assert code == 2 and out == ""
    _one_line_error(err, "--seeds: got 100000000", "days", "allowed: at most 100000")
    assert time.perf_counter() - start < 10.0  # refused, not started


def test_a_controller_sampled_far_faster_than_the_holds_is_refused(tmp_path, capsys):
    import control

    d = lvctrl.load_design(DESIGNS / "pid_32hz.toml")
    k = control.c2d(lvctrl.design.build_controller(d), 1e-9, "tustin")
    spec = lvctrl.design._specs.StateSpaceSpec.from_lti(k, "positive")
    import dataclasses

    path = lvctrl.save_design(dataclasses.replace(d, name="pid_1ghz", controller_type="statespace",
                                                  controller=spec), tmp_path / "fast.toml")
    start = time.perf_counter()
    code, out, err = _run(["verify", path, "--no-lateral"], capsys)
    # 2.5e-3 s holds / 1e-9 s = 2.5 million periods a hold, against 256 allowed
    assert code == 2
    _one_line_error(err, "dt: got 1e-09 s", "allowed: at least")
    assert time.perf_counter() - start < 20.0


def test_a_chain_too_large_for_memory_is_refused_before_the_flight():
    from lvctrl.model._variants import split_inert

    vehicle = split_inert(n=480)  # 484 masses: 978 loop states with the PID
    design = lvctrl.load_design(DESIGNS / "pid_32hz.toml")
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"design 'pid_32hz': got a loop of 978 states.*GB; allowed: about"):
        lvctrl.verify(design, vehicle=vehicle, lateral=False)
    assert time.perf_counter() - start < 30.0


def test_one_progress_line_for_runs_designs_and_tunes(capsys):
    # every long job (the studies' runs, the design command's instants, the tune's candidates)
    # reports through lvctrl._outputs.Progress: in a log (not a terminal) a line at each tenth of
    # the job and at its end, however the steps come
    from lvctrl._outputs import Progress

    line = Progress("runs", 20, "runs")
    for _ in range(20):
        line.step()
    line.close()
    lines = capsys.readouterr().err.splitlines()
    assert [ln.split(",")[0] for ln in lines] == [f"runs: {i}/20 runs" for i in range(2, 21, 2)]
    tune = Progress("tune", 400, "candidates")
    for done in (50, 100, 150, 350):  # a generation at a time, stopping short of the budget
        tune.update(done, "3 feasible")
    tune.close()
    got = capsys.readouterr().err.splitlines()
    assert [ln.split(", ")[0] for ln in got] == ["tune: 50/400 candidates", "tune: 100/400 candidates",
                                                 "tune: 150/400 candidates", "tune: 350/400 candidates"]
    assert all(", 3 feasible, " in ln for ln in got)
    Progress("quiet", 3, on=False).step()
    assert capsys.readouterr().err == ""


def test_library_errors_are_typed_and_name_the_parameter_the_command_line_the_flag(capsys):
    # lvctrl.errors: InputError is a ValueError; a library caller reads the parameter's name,
    # the command line's user the option's
    import lvctrl.errors as errors

    assert issubclass(errors.InputError, ValueError) and issubclass(errors.FileFormatError, errors.InputError)
    assert issubclass(errors.DivergenceError, RuntimeError) and issubclass(errors.OutputError, OSError)
    with pytest.raises(errors.InputError, match=r"^span_s: got \(50.0, 40.0\); allowed: an end after the start"):
        lvctrl.verify(ROOT / "designs" / "pid_32hz.toml", span_s=(50.0, 40.0))
    with pytest.raises(errors.InputError, match=r"^n_seeds: got 0; allowed"):
        lvctrl.compare([ROOT / "designs" / "pid_32hz.toml"], n_seeds=0)
    assert main(["compare", str(ROOT / "designs" / "pid_32hz.toml"), "--seeds", "0"]) == 2
    assert "--seeds: got 0; allowed" in capsys.readouterr().err
