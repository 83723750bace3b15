"""Any continuous LTI controller flies: by ``verify(controller=)`` and by a design file of
``type = "statespace"``; the sign convention is python-control's unless told otherwise."""

from __future__ import annotations

import tomllib
from pathlib import Path

import control
import numpy as np
import pytest

import lvctrl
from lvctrl.design.controllers import build_controller, closed_loop, design_plant
from lvctrl.design.files import design_to_toml, parse_design
from lvctrl.design.registry import StateSpaceSpec

ROOT = Path(__file__).resolve().parents[1]
PID = ROOT / "designs" / "pid_32hz.toml"
SPAN = (24.0, 28.0)


def _same(a, b, rtol=1e-9):
    for key in ("payload_rms_g", "sub_rms_g", "peak_stroke_m", "actuator_rms_n", "actuator_peak_n"):
        assert getattr(a, key) == pytest.approx(getattr(b, key), rel=rtol), key


def test_a_statespace_equal_to_the_pid_flies_as_the_pid():
    d = lvctrl.load_design(PID)
    ref = lvctrl.verify(d, span_s=SPAN, lateral=False)
    k = build_controller(d)  # lvctrl's convention: u = +K y
    _same(lvctrl.verify(d, span_s=SPAN, lateral=False, controller=k, feedback="positive"), ref)
    # the same controller designed for control.feedback(P, K) is -K
    kneg = control.ss(k.A, k.B, -k.C, -k.D, inputs=list(k.input_labels), outputs=["actuator_n"])
    _same(lvctrl.verify(d, span_s=SPAN, lateral=False, controller=kneg), ref)
    # and as a transfer function (its input named after the plant output it reads)
    tf = control.ss2tf(kneg)
    tf = control.tf(tf.num, tf.den, inputs=["a_payload_m_s2"], outputs=["actuator_n"])
    _same(lvctrl.verify(d, span_s=SPAN, lateral=False, controller=tf), ref, rtol=1e-7)
    with pytest.raises(ValueError, match="controller: got an input 'u\\[0\\]'"):
        lvctrl.verify(d, span_s=SPAN, lateral=False, controller=control.tf([1.0], [1.0, 10.0]))


def test_a_statespace_design_file_round_trips_and_flies_the_same(tmp_path):
    d = lvctrl.load_design(PID)
    spec = StateSpaceSpec.from_lti(build_controller(d), "positive")
    ss_design = parse_design({**tomllib.loads(design_to_toml(d)), "name": "pid_as_matrices",
                              "controller": {"type": "statespace", **{
                                  "A": [list(r) for r in spec.a], "B": [list(r) for r in spec.b],
                                  "C": [list(r) for r in spec.c], "D": [list(r) for r in spec.d],
                                  "inputs": list(spec.inputs), "feedback": "positive"}}}, "mem")
    path = lvctrl.save_design(ss_design, tmp_path / "pid_as_matrices.toml")
    again = lvctrl.load_design(path)
    assert again.controller == spec
    _same(lvctrl.verify(again, span_s=SPAN, lateral=False), lvctrl.verify(d, span_s=SPAN, lateral=False))


def test_negative_feedback_controllers_keep_the_poles_control_feedback_gives():
    # random stable controllers on the payload accelerometer, designed for control.feedback
    d = lvctrl.load_design(PID)
    plant = design_plant(d)
    g = plant[plant.output_labels.index("a_payload_m_s2"), plant.input_labels.index("actuator_n")]
    rng = np.random.default_rng(3)
    for _ in range(3):
        k = control.rss(3, 1, 1, strictly_proper=False)
        k = control.ss(k.A - 5 * np.eye(3), 1e-3 * rng.standard_normal((3, 1)),
                       rng.standard_normal((1, 3)), 1e-3 * rng.standard_normal((1, 1)))
        k = control.ss(k.A, k.B, k.C, k.D, inputs=["a_payload_m_s2"], outputs=["actuator_n"])
        expected = np.sort_complex(control.feedback(g, k).poles())
        ours = StateSpaceSpec.from_lti(k).realization().to_statespace()
        got = np.sort_complex(closed_loop(d, controller=ours).poles())
        np.testing.assert_allclose(got, expected, rtol=1e-7, atol=1e-7)


@pytest.mark.parametrize("bad, message", [
    ({"inputs": ["nope_m"]}, "controller: got an input 'nope_m', which no plant output is"),
    ({"D": [[1.0, 2.0]]}, r"D: got 'a 1 x 2 matrix'; allowed: 1 x 1"),
    ({"dt": 0.0025}, "dt: got 0.0025; allowed: 0 \\(continuous-time"),
    ({"feedback": "up"}, "feedback: got 'up'; allowed: negative, positive"),
])
def test_bad_statespace_files_name_the_key(tmp_path, bad, message):
    table = {"type": "statespace", "A": [[-10.0]], "B": [[1.0]], "C": [[2.0]], "D": [[0.0]],
             "inputs": ["a_payload_m_s2"], **bad}
    base = tomllib.loads(design_to_toml(lvctrl.load_design(PID)))
    path = tmp_path / "bad.toml"
    import tomli_w

    path.write_text(tomli_w.dumps({**base, "controller": table}))
    with pytest.raises(ValueError, match=message):
        lvctrl.verify(lvctrl.load_design(path), span_s=(24.0, 24.5), lateral=False)


def test_robustness_takes_a_python_control_controller():
    # robustness(controller=K) with K designed for control.feedback(P, K) (negative
    # feedback): a StateSpace equal to pid_32hz's own controller (lvctrl's u = +K y, so
    # K = -that) gives the design's own rows; the opposite sign destabilises it
    import numpy as np

    from lvctrl.design import analysis
    from lvctrl.design.controllers import build_controller, load_design

    d = load_design("designs/pid_32hz.toml")
    times = [0.0, 27.0, 80.0]
    own = analysis.robustness(d, times)
    import control

    own_k = build_controller(d)
    k = control.ss(own_k.A, own_k.B, -own_k.C, -own_k.D, inputs=own_k.input_labels,
                   outputs=own_k.output_labels)
    given = analysis.robustness(d, times, controller=k)
    for a, b in zip(own, given):
        assert a.stable == b.stable and a.flag == b.flag
        assert a.max_real_rad_s == b.max_real_rad_s
        assert np.isclose(a.phase_margin_deg, b.phase_margin_deg, rtol=1e-12)
    flipped = analysis.robustness(d, times, controller=k, feedback="positive")
    assert not all(r.stable for r in flipped)
