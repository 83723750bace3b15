"""Numbers as an engineer books them: the actuator force's static push apart from its
vibration, and the quasi-static deflection the push is held against."""

import json

import numpy as np
import pytest

import lvctrl
from lvctrl._cli import main
from lvctrl.design._controllers import shipped_design
from lvctrl.design._frozen import static_force


def test_a_ppf_on_position_books_its_static_push_apart_from_its_vibration(tmp_path, capsys):
    # ppf_thesis_32hz reads the payload's position, which the thrust deflects: its force is a
    # constant push plus vibration; the three numbers obey vibration^2 + static^2 = total^2
    out = tmp_path / "r.json"
    assert main(["verify", "designs/ppf_thesis_32hz.toml", "--no-lateral", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    d = json.loads(out.read_text())
    static, vib, total = d["actuator_static_n"], d["actuator_vibration_rms_n"], d["actuator_rms_n"]
    assert static > 1500.0 and 0 < vib < static  # a push of ~1.9 kN, vibration of ~0.7 kN
    assert vib ** 2 + static ** 2 == pytest.approx(total ** 2, rel=1e-9)
    assert (f"actuator force: static {static:.1f} N, vibration RMS {vib:.1f} N, total RMS {total:.1f} N"
            in text)
    # the static force is the mean of the force history (the records' own mean)
    r = lvctrl.verify(shipped_design("ppf_thesis_32hz"), lateral=False)
    assert r.actuator_static_n == pytest.approx(np.mean(r.records.actuator_n), rel=1e-12)
    # an accelerometer loop (pid_32hz) holds no static force: its mean is ~0 against ~1 kN RMS
    p = lvctrl.verify(shipped_design("pid_32hz"), lateral=False)
    assert abs(p.actuator_static_n) < 0.01 * p.actuator_rms_n
    assert p.actuator_vibration_rms_n == pytest.approx(p.actuator_rms_n, rel=1e-4)


def test_the_static_force_is_the_closed_loops_steady_state_under_the_thrust():
    # static_force: the frozen closed loop's steady state under thrust and drag; flown on a span
    # of 4 s about the design instant the force's mean is that push (the thrust changes by
    # < 1 % over the span)
    d = shipped_design("ppf_thesis_32hz")
    st = static_force(d)
    assert st.pushes and st.actuator_n > 0 > st.stroke_m
    r = lvctrl.verify(d, lateral=False, span_s=(24.0, 28.0))
    assert r.actuator_static_n == pytest.approx(st.actuator_n, rel=0.02)
    # the stroke is the isolator spring's load: k_IP * stroke = m_P * (T - D) / m (Newton on the
    # payload in the accelerating frame; the controller's push relieves part of it)
    veh = lvctrl.load_vehicle()
    flight = lvctrl.fly(veh)
    m_p = veh.axial_layout.isolator_mass_kg
    accel = (st.thrust_n - st.drag_n) / float(flight.mass_kg(st.t_s))
    assert -st.spring_n + st.actuator_n == pytest.approx(m_p * accel, rel=0.01)
    assert not static_force(shipped_design("pid_32hz")).pushes


def test_design_says_when_a_controller_pushes_statically(capsys):
    assert main(["design", "designs/ppf_thesis_32hz.toml"]) == 0
    assert "the controller PUSHES 2003 N statically against it" in capsys.readouterr().out
    assert main(["design", "designs/pid_32hz.toml"]) == 0
    assert "the controller holds no static force against it" in capsys.readouterr().out


def test_compare_and_the_tuner_take_the_static_and_the_vibration_force_apart(tmp_path, capsys):
    assert main(["compare", "designs/ppf_thesis_32hz.toml", "--seeds", "2", "--no-lateral", "--span", "20:30",
                 "--quiet"]) == 0
    head = [line for line in capsys.readouterr().out.splitlines() if line.startswith("design")][0]
    assert "static N" in head and "vib N" in head and "total N" in head
    from lvctrl._commands import TUNE_LIMITS

    assert TUNE_LIMITS["max_force_rms_n"][0] == "actuator_rms_n"
    assert TUNE_LIMITS["max_force_vibration_rms_n"][0] == "actuator_vibration_rms_n"


@pytest.mark.slow
def test_the_random_spec_holds_every_mode_and_ranks_the_hard_mount_above_the_isolator(tmp_path, capsys):
    # the hard mount's 209-236 Hz mode is above the thesis noise's 200 Hz Nyquist frequency: the
    # MPE's bands reach it, so the hard mount's MPE is above the isolated payload's, as on the
    # flight (its continuous RMS P95/50 ~1.0 g against ~0.4 g), and on each the MPE over every
    # band is the flights' continuous RMS (P95/50) within 5 %: the bands hold the whole spectrum
    from lvctrl.studies._specs import specs

    got = {}
    for name in ("baseline", "pid_32hz"):
        s = specs(f"designs/{name}.toml", n_seeds=4)
        assert s.highest_mode_hz > 209.0 and s.random.bands_hz[-1] * 2 ** (1 / 6) > 1.25 * s.highest_mode_hz
        r = s.random
        assert r.mpe_grms() == pytest.approx(r.flight_rms_g, rel=0.05), name
        got[name] = r.mpe_grms()
        # both the MPE's and the workmanship's Grms are given for each level, and which governs
        g = r.level_grms("qualification")
        assert g["level"] >= max(g["mpe"], g["workmanship"]) * (1 - 1e-9)
        assert r.governs_text().startswith("the workmanship minimum governs")
        text = "\n".join(s.report())
        assert "(MPE envelope + 3 dB" in text and "hold every mode of the model" in text
    assert got["baseline"] > 2 * got["pid_32hz"]
    assert main(["specs", "designs/pid_32hz.toml", "--seeds", "2", "--out", str(tmp_path), "--quiet"]) == 0
    head = (tmp_path / "pid_32hz_random_bands.csv").read_text().splitlines()[1]  # after the provenance
    assert head.endswith("acceptance_governed_by")
