"""Any continuous LTI controller flies: by ``verify(controller=)`` and by a design file of
``type = "statespace"``; the sign convention is python-control's unless told otherwise."""

from __future__ import annotations

import tomllib
from pathlib import Path

import control
import numpy as np
import pytest

import lvctrl
from lvctrl.design._controllers import build_controller, closed_loop, design_plant
from lvctrl.design._files import design_to_toml, parse_design
from lvctrl.design._specs import StateSpaceSpec
from lvctrl.sim._engine.options import Controllers, EngineOptions

DESIGNS = Path(__file__).resolve().parents[1] / "designs"  # the tests run from any folder

ROOT = Path(__file__).resolve().parents[1]
PID = ROOT / "designs" / "pid_32hz.toml"
SPAN = (24.0, 28.0)


def _positive(k):
    """``k`` flown as lvctrl's controllers are designed: ``u = K y`` (positive feedback)."""
    return Controllers(axial=k, feedback="positive")


def _same(a, b, rtol=1e-9):
    for key in ("payload_rms_g", "sub_rms_g", "peak_stroke_m", "actuator_rms_n", "actuator_peak_n"):
        assert getattr(a, key) == pytest.approx(getattr(b, key), rel=rtol), key


def test_a_controller_flown_on_many_seeds_is_the_one_seed_flight():
    # verify(seeds=[s])[0] is verify(seed=s) with an overriding controller too: its numbers and
    # the run's name (<design>+<controller's python-control name>)
    d = lvctrl.load_design(PID)
    k = build_controller(d)
    one = lvctrl.verify(d, span_s=(20.0, 21.0), lateral=False, controller=_positive(k), seed=3)
    (many,) = lvctrl.verify(d, span_s=(20.0, 21.0), lateral=False, controller=_positive(k), seeds=[3])
    assert many.design == one.design == f"pid_32hz+{k.name}"
    assert many.payload_rms_g == one.payload_rms_g and many.actuator_rms_n == one.actuator_rms_n


def test_a_statespace_equal_to_the_pid_flies_as_the_pid():
    d = lvctrl.load_design(PID)
    ref = lvctrl.verify(d, span_s=SPAN, lateral=False)
    k = build_controller(d)  # lvctrl's convention: u = +K y
    _same(lvctrl.verify(d, span_s=SPAN, lateral=False, controller=_positive(k)), ref)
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
    ({"dt": -0.0025}, "dt: got -0.0025; allowed: 0 \\(continuous-time\\) or a sample period > 0 s"),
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

    from lvctrl.design import _analysis as analysis
    from lvctrl.design._controllers import build_controller, load_design

    d = load_design(str(DESIGNS / "pid_32hz.toml"))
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


def _discrete_pid(dt, method="tustin"):
    import control

    from lvctrl.design._controllers import build_controller, load_design

    k = build_controller(load_design(str(DESIGNS / "pid_32hz.toml")))  # lvctrl's u = +K y
    kd = control.c2d(k, dt, method=method)
    return control.ss(kd.A, kd.B, kd.C, kd.D, dt, inputs=k.input_labels, outputs=k.output_labels)


def _unlimited(name="pid_32hz"):
    import dataclasses

    from lvctrl.design._controllers import load_design
    from lvctrl.design._parts import ActuatorSpec

    return dataclasses.replace(load_design(str(DESIGNS / f"{name}.toml")), actuator=ActuatorSpec(), name=f"{name}_free")


def _hold_map_against_python_control(k: int, delay: bool):
    """The sampled loop's hold-map eigenvalues at the design instant (the plant, controller
    and force states) and python-control's discrete loop's poles to the power k: the plant
    c2d'd (zero-order hold) at the controller's period, closed with control.feedback on the
    sensor and actuator channels, the controller followed by a unit delay z^-1 with
    ``delay``; both without the held force's own zero eigenvalue."""
    import control
    import numpy as np

    import lvctrl
    from lvctrl.design._controllers import design_plant
    from lvctrl.design._specs import StateSpaceSpec
    from lvctrl.model._massprops import component_masses
    from lvctrl.sim._engine.loop import OPEN_LOOP, Coefficients
    from lvctrl.sim._engine.sampled import SampledModel
    from lvctrl.sim._loops.axial import AxialModel

    veh = lvctrl.load_vehicle()
    design = _unlimited()
    dt = 1 / 400 / k
    kd = _discrete_pid(dt)
    model = SampledModel(AxialModel(design, veh, OPEN_LOOP),
                         StateSpaceSpec.from_lti(kd, "positive", delay).realization())
    assert model.delay == delay
    m = component_masses(design.design_time_s, veh)
    coef = Coefficients(t_s=design.design_time_s, masses_kg=m.as_array(), stage_index=int(m.stage_index),
                        motor_scale=1.0, aero_scale=1.0, resonant_on=False)
    _, (phi, _, _, _) = model.hold_transitions([coef], 1 / 400)
    keep = np.r_[np.arange(8), np.arange(model.n0, model.n)]
    ours = np.linalg.eigvals(phi[0][np.ix_(keep, keep)])
    p = control.c2d(design_plant(design)[kd.input_labels[0], "actuator_n"], dt, method="zoh")
    ctrl = control.ss(kd.A, kd.B, kd.C, kd.D, dt)
    if delay:
        ctrl = control.series(ctrl, control.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]], dt))
    theirs = control.feedback(p, ctrl, sign=+1).poles() ** k
    return ours[np.abs(ours) > 1e-9], theirs[np.abs(theirs) > 1e-9]


@pytest.mark.parametrize("k, delay", [(1, False), (10, False), (1, True), (4, True)])
def test_digital_controller_hold_map_is_python_controls_discrete_loop(k, delay):
    # the hold's k controller periods make each of python-control's poles lambda^k
    import numpy as np

    ours, theirs = _hold_map_against_python_control(k, delay)
    assert ours.size == theirs.size
    for lam in theirs:
        assert np.min(np.abs(ours - lam)) < 1e-7 * max(1.0, abs(lam))


def test_digital_controllers_fly_and_approach_the_continuous_one():
    # pid_32hz's controller discretised (Tustin) at 400 Hz and 4 kHz and flown without the
    # force limit: the 4 kHz one within 0.5 % of the continuous payload RMS, the 400 Hz one
    # further off (measured: -0.1 % and -1.5 %)
    import lvctrl

    design = _unlimited()
    cont = lvctrl.verify(design, lateral=False, span_s=(20.0, 40.0))
    fast = lvctrl.verify(design, lateral=False, span_s=(20.0, 40.0), controller=_positive(_discrete_pid(1 / 4000)))
    slow = lvctrl.verify(design, lateral=False, span_s=(20.0, 40.0), controller=_positive(_discrete_pid(1 / 400)))
    assert fast.stable and slow.stable
    d_fast = abs(fast.payload_rms_g / cont.payload_rms_g - 1)
    d_slow = abs(slow.payload_rms_g / cont.payload_rms_g - 1)
    assert d_fast < 5e-3 and d_slow > 2 * d_fast


def test_digital_controller_bad_input():
    import lvctrl

    design = _unlimited()
    with pytest.raises(ValueError, match=r"dt: got 0.00333333 s; allowed: the 0.0025 s hold, an integer fraction "
                                         r"of it or an integer multiple of it"):
        lvctrl.verify(design, lateral=False, span_s=(20.0, 21.0), controller=_positive(_discrete_pid(1 / 300)))
    with pytest.raises(ValueError, match=r"dt: got 0.00025 s with a force limit; allowed: the 0.0025 s hold"):
        lvctrl.verify(str(DESIGNS / "pid_32hz.toml"), lateral=False, span_s=(20.0, 21.0),
                      controller=_positive(_discrete_pid(1 / 4000)))
    with pytest.raises(ValueError, match=r"points_per_hold: got 8 with a digital controller"):
        lvctrl.verify(design, lateral=False, span_s=(20.0, 21.0), controller=_positive(_discrete_pid(1 / 400)),
                      engine=EngineOptions(points_per_hold=8))


def test_digital_controller_design_file_flies_as_in_memory(tmp_path, capsys):
    # a discrete StateSpace saved as a design file (type = "statespace", dt) flies exactly as
    # the in-memory controller; the frozen-time tools take it on the sampled plant
    import dataclasses

    import lvctrl
    from lvctrl._cli import main
    from lvctrl.design._specs import StateSpaceSpec

    save_design = lvctrl.save_design

    design = _unlimited()
    kd = _discrete_pid(1 / 400)
    mem = lvctrl.verify(design, lateral=False, span_s=(20.0, 24.0), controller=_positive(kd))
    spec = StateSpaceSpec.from_lti(kd, "positive")
    assert spec.dt == 1 / 400
    path = save_design(dataclasses.replace(design, controller_type="statespace", controller=spec,
                                           name="pid_400hz"), tmp_path / "pid_400hz.toml")
    from_file = lvctrl.verify(path, lateral=False, span_s=(20.0, 24.0))
    assert from_file.payload_rms_g == mem.payload_rms_g and from_file.sub_rms_g == mem.sub_rms_g
    assert main(["design", str(path)]) == 0
    out = capsys.readouterr().out
    assert "controller statespace (digital, 400 Hz)" in out
    assert "margins (the loop broken at the actuator, on the plant sampled at the controller's period)" in out
    assert "frozen RMS under the environment: not computed for a digital controller" in out


def test_computation_delay_flies():
    import lvctrl

    # a one-sample computation delay at 400 Hz costs phase: the payload RMS rises
    design = _unlimited()
    span = (20.0, 30.0)
    late = lvctrl.verify(design, lateral=False, span_s=span,
                         controller=Controllers(_discrete_pid(1 / 400), computation_delay=True, feedback="positive"))
    now = lvctrl.verify(design, lateral=False, span_s=span, controller=_positive(_discrete_pid(1 / 400)))
    assert late.stable and late.payload_rms_g > now.payload_rms_g


def test_digital_lateral_controller_flies():
    # pid_32hz_rocking's lateral rate feedback (a static gain) as a 400 Hz digital controller
    # on the differential actuators, in the headroom the axial force leaves: the payload-top
    # peak within 2 % of the continuous loop's (measured +0.7 %); a faster one with the
    # shared force limit is refused (the limiter clamps a whole hold)
    import control

    import lvctrl
    from lvctrl.design._controllers import build_controller, load_design

    d = load_design(str(DESIGNS / "pid_32hz_rocking.toml"))
    kl = build_controller(d, axis="lateral")

    def digital(dt):
        kd = control.c2d(kl, dt, method="tustin")
        return control.ss(kd.A, kd.B, kd.C, kd.D, dt, inputs=kl.input_labels, outputs=kl.output_labels)

    span = (40.0, 60.0)
    cont = lvctrl.verify(d, span_s=span).lateral
    dig = lvctrl.verify(d, span_s=span, controller=Controllers(lateral=digital(1 / 400), feedback="positive")).lateral
    assert dig.diverged_at_s is None
    assert dig.peak_payload_top_m == pytest.approx(cont.peak_payload_top_m, rel=0.02)
    assert dig.peak_payload_top_m != cont.peak_payload_top_m
    with pytest.raises(ValueError, match=r"dt: got 0.00025 s with a force limit"):
        lvctrl.verify(d, span_s=span, controller=Controllers(lateral=digital(1 / 4000), feedback="positive"))


def test_frozen_tools_take_a_python_control_controller_designed_for_negative_feedback():
    # closed_loop, the loop transfer (margins), the pole table and the frozen RMS with
    # feedback="negative": the closed-loop poles are control.feedback(P, K)'s (P the frozen
    # plant's sensor-to-force channel), and the loop transfer is P K
    import control
    import numpy as np

    from lvctrl.design import _analysis as analysis
    from lvctrl.design._controllers import closed_loop, design_plant, load_design
    from lvctrl.design._frozen import loop_transfer

    d = load_design(str(DESIGNS / "pid_32hz.toml"))
    # a lead-lag compensator, negative-feedback convention, on the CM-relative accelerometer
    k = control.tf([2.0e-2 * 40.0, 2.0e-2 * 40.0 * 2 * np.pi * 10], [1.0, 2 * np.pi * 200])
    k = control.ss(k)
    k = control.ss(k.A, k.B, k.C, k.D, inputs=["a_payload_m_s2"], outputs=["actuator_n"])
    plant = design_plant(d)
    p = plant["a_payload_m_s2", "actuator_n"]
    want = np.sort_complex(control.feedback(p, k).poles())
    got = np.sort_complex(closed_loop(d, controller=k, feedback="negative").poles())
    np.testing.assert_allclose(got, want, rtol=1e-7)
    w = 2 * np.pi * np.array([5.0, 30.0, 120.0])
    lt = loop_transfer(d, controller=k, feedback="negative").frequency_response(w).complex.ravel()
    np.testing.assert_allclose(lt, (p * k).frequency_response(w).complex.ravel(), rtol=1e-9)
    # the pole table lists the closed loop's poles (one row per pole pair or real pole)
    rows = analysis.pole_table(d, controller=k, feedback="negative", steps=8)
    upper = got[got.imag >= -1e-9]
    assert sorted(r.real_rad_s for r in rows) == pytest.approx(sorted(upper.real), rel=1e-6, abs=1e-6)
    rms = analysis.frozen_rms(d, controller=k, feedback="negative")
    assert np.isfinite(rms["a_payload_g"]) and rms["a_payload_g"] > 0


def _as_nlsys(kd, clip=None):
    """A discrete linear controller written as a python-control nlsys (updfcn, outfcn), with
    its output clipped at +-clip if given (a saturating law: nonlinear)."""
    a, b, c, d = (np.asarray(m, dtype=float) for m in (kd.A, kd.B, kd.C, kd.D))

    def out(t, x, u, params):
        v = c @ x + d @ u
        return v if clip is None else np.clip(v, -clip, clip)

    return control.nlsys(lambda t, x, u, params: a @ x + b @ u, out, dt=kd.dt, inputs=kd.input_labels,
                         outputs=kd.output_labels, states=a.shape[0], name="law")


def test_a_nonlinear_law_that_is_linear_flies_as_the_digital_controller():
    # the engine's per-hold law (simulate_law) against the digital controller's hold map
    # (lvctrl.sim._engine.sampled): pid_32hz discretised at 400 Hz, flown as a StateSpace and as
    # the same equations in an nlsys; its sensor (the payload acceleration) feels the force
    # directly, so the law's scalar loop is solved (secant) where the hold map solves it
    # in closed form.  The records (mid-hold samples) agree to 1e-9
    kd = _discrete_pid(1 / 400)
    design = _unlimited()
    lin = lvctrl.verify(design, lateral=False, span_s=SPAN, controller=_positive(kd))
    law = lvctrl.verify(design, lateral=False, span_s=SPAN, controller=_positive(_as_nlsys(kd)))
    for c in ("payload", "sub"):
        np.testing.assert_allclose(law.records.accel_g[c], lin.records.accel_g[c], rtol=0,
                                   atol=1e-9 * np.max(np.abs(lin.records.accel_g[c])))
    np.testing.assert_allclose(law.records.actuator_n, lin.records.actuator_n, rtol=0,
                               atol=1e-9 * np.max(np.abs(lin.records.actuator_n)))
    # both RMS are the continuous signals' (the hold integrals): the law path's from the open
    # loop's factors with its force held, the hold map's from the sampled loop's own
    # (SampledModel.mean_square_factors): the same to 1e-9
    assert law.rms_continuous and lin.rms_continuous
    for key in ("payload_rms_g", "sub_rms_g", "actuator_rms_n"):
        assert getattr(law, key) == pytest.approx(getattr(lin, key), rel=1e-9), key
    assert law.frozen_stable and law.stable


def test_a_saturating_law_flies_as_the_force_limit():
    # a genuinely nonlinear law: the digital PID's force clipped at 800 N inside the law,
    # against the same digital PID with the design's sampled limiter at 800 N (the engine's
    # saturated holds, lvctrl.sim._engine.sampled): the same force in every hold, and the law's
    # sensors see the clipped force as the limiter's do
    import dataclasses

    from lvctrl.design._parts import ActuatorSpec

    kd = _discrete_pid(1 / 400)
    design = _unlimited()
    limited = dataclasses.replace(design, actuator=ActuatorSpec(force_limit_n=800.0))
    ref = lvctrl.verify(limited, lateral=False, span_s=SPAN, controller=_positive(kd))
    law = lvctrl.verify(design, lateral=False, span_s=SPAN, controller=_positive(_as_nlsys(kd, clip=800.0)))
    assert ref.saturated_fraction > 0.01
    assert np.max(np.abs(law.records.actuator_n)) == pytest.approx(800.0, rel=1e-12)
    np.testing.assert_allclose(law.records.actuator_n, ref.records.actuator_n, rtol=0, atol=1e-7 * 800.0)
    np.testing.assert_allclose(law.records.accel_g["payload"], ref.records.accel_g["payload"], rtol=0,
                               atol=1e-7 * np.max(np.abs(ref.records.accel_g["payload"])))
    # and the continuous-time RMS through the saturated holds (the limit held as an input)
    assert law.payload_rms_g == pytest.approx(ref.payload_rms_g, rel=1e-7)
    assert law.actuator_rms_n == pytest.approx(ref.actuator_rms_n, rel=1e-7)
    # a controller faster than the hold (4 kHz) keeps the RMS of its samples, and says so
    fast = lvctrl.verify(design, lateral=False, span_s=SPAN, controller=_positive(_discrete_pid(1 / 4000)))
    assert not fast.rms_continuous and "RMS over the 400 Hz mid-hold samples" in fast.report()


def test_nonlinear_law_bad_input():
    kd = _discrete_pid(1 / 400)
    with pytest.raises(ValueError, match=r"controller: got a nonlinear system with dt=0.00025; allowed: a "
                                         r"discrete-time nlsys stepped once per hold, dt=0.0025 s"):
        lvctrl.verify(PID, span_s=SPAN, lateral=False, controller=_as_nlsys(_discrete_pid(1 / 4000)))
    bad = control.nlsys(lambda t, x, u, p: x, lambda t, x, u, p: u, dt=1 / 400, inputs=["nope"],
                        outputs=["actuator_n"], states=1)
    with pytest.raises(ValueError, match=r"controller: got an input 'nope', which no plant output is"):
        lvctrl.verify(PID, span_s=SPAN, lateral=False, controller=bad)
    with pytest.raises(ValueError, match=r"flies one seed at a time"):
        lvctrl.verify(PID, span_s=SPAN, lateral=False, controller=_as_nlsys(kd), seeds=[0, 1])


def test_a_digital_period_of_several_holds_holds_its_force_and_approaches_the_continuous_loop():
    # dt = the hold (1/400 s) on the per-hold law path (sim.sampled.PeriodLaw) equals the
    # hold-map path (SampledModel) to 1e-9; at dt = 2 and 4 holds (200 and 100 Hz) the force
    # is held over each period (the records of one period equal) and the payload RMS moves
    # away from the continuous controller's, further at 100 Hz than at 200 Hz
    from lvctrl.design._specs import StateSpaceSpec
    from lvctrl.sim._engine.engine import simulate_law
    from lvctrl.sim._engine.loop import OPEN_LOOP
    from lvctrl.sim._engine.sampled import PeriodLaw
    from lvctrl.sim._engine.samples import noise_draws, span_flight
    from lvctrl.sim._loops.axial import AxialModel

    design = _unlimited()
    veh = lvctrl.load_vehicle()
    k0, k1 = int(SPAN[0] * 400), int(SPAN[1] * 400)
    flight, samples = span_flight(veh, k0, k1)
    draws = noise_draws(k0, k1, 0, None)
    open_loop = AxialModel(design, veh, OPEN_LOOP)
    kd = _discrete_pid(1 / 400)
    real = StateSpaceSpec.from_lti(kd, "positive").realization()
    one = simulate_law(open_loop, flight, draws, SPAN[0], PeriodLaw(real, open_loop.output_names, 1 / 400),
                       samples=samples)
    lin = lvctrl.verify(design, lateral=False, span_s=SPAN, controller=_positive(kd))
    np.testing.assert_allclose(one["actuator_n"], lin.records.actuator_n, rtol=0,
                               atol=1e-9 * np.max(np.abs(lin.records.actuator_n)))
    cont = lvctrl.verify(design, lateral=False, span_s=(20.0, 40.0))
    err = {}
    for m in (2, 4):
        r = lvctrl.verify(design, lateral=False, span_s=(20.0, 40.0), controller=_positive(_discrete_pid(m / 400)))
        f = r.records.actuator_n[: (r.records.actuator_n.size // m) * m].reshape(-1, m)
        assert np.allclose(f, f[:, :1], rtol=1e-12, atol=0) and not np.allclose(f[1:, 0], f[:-1, 0])
        assert r.stable and r.frozen_stable
        err[m] = abs(r.payload_rms_g / cont.payload_rms_g - 1)
    assert err[4] > err[2] > 0
