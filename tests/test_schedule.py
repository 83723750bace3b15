"""Gain schedules (issue 13 item 3): a controller given at several flight instants, flown
held or interpolated, redesigned by lvctrl.schedule_design; checked against the fixed design
(exactly, where the schedule is constant) and against solve_ivp of the same time-varying
loop (lvctrl.sim._verification.reference, which evaluates the controller at every instant it needs)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import lvctrl
from lvctrl.design._files import design_to_toml, parse_design
from lvctrl.design._schedule import SchedulePoint
from lvctrl.errors import FileFormatError
from lvctrl.studies._runs import Execution

ROOT = Path(__file__).resolve().parents[1]
PPF = ROOT / "designs" / "ppf_thesis_32hz.toml"
SPAN = (20.0, 30.0)
FIELDS = ("payload_rms_g", "sub_rms_g", "peak_stroke_m", "actuator_rms_n", "actuator_peak_n",
          "baseline_payload_rms_g")


def _moved(design, lv1_hz):
    filters = list(design.controller.filters)
    filters[1] = dataclasses.replace(filters[1], freq_hz=lv1_hz)
    return dataclasses.replace(design.controller, filters=tuple(filters))


def test_a_constant_schedule_flies_as_the_fixed_design_exactly():
    # one point, and two identical points: the controller is the fixed one at every
    # instant, no block is added, the numbers are the fixed design's to the last bit
    d = lvctrl.load_design(PPF)
    fixed = lvctrl.verify(d, span_s=SPAN, lateral=False)
    for points in ((SchedulePoint(26.0, d.controller),),
                   (SchedulePoint(10.0, d.controller), SchedulePoint(60.0, d.controller))):
        for mode in ("interpolate", "hold"):
            r = lvctrl.verify(dataclasses.replace(d, schedule=points, schedule_mode=mode), span_s=SPAN,
                              lateral=False)
            for f in FIELDS:
                assert getattr(r, f) == getattr(fixed, f), (len(points), mode, f)


@pytest.mark.slow
@pytest.mark.parametrize("mode, points", [("interpolate", ((20.0, 13.1), (30.0, 22.0))),
                                          ("hold", ((0.0, 13.1), (25.0, 22.0)))])
def test_a_schedule_flies_as_solve_ivp_of_the_same_time_varying_loop(mode, points):
    # the thesis PPF's 13.1 Hz filter moved to 22 Hz: interpolated across 20-30 s (the
    # engine's blocks start at the points and interpolate the loop between their edges),
    # or switched at 25 s (an event: the transitions on each side).  Reference: DOP853
    # (rtol 1e-10) with the controller taken at every instant it asks for; the RMS within
    # 0.1 %
    from lvctrl.sim._engine.engine import simulate
    from lvctrl.sim._engine.samples import noise_draws, span_flight
    from lvctrl.sim._loops.axial import AxialModel
    from lvctrl.sim._verification.reference import reference_simulation

    d = lvctrl.load_design(PPF)
    sched = dataclasses.replace(d, schedule=tuple(SchedulePoint(t, _moved(d, f)) for t, f in points),
                                schedule_mode=mode)
    veh = lvctrl.load_vehicle()
    k0, k1 = 22 * 400, 28 * 400
    flight, samples = span_flight(veh, k0, k1)
    draws = noise_draws(k0, k1, 0, None)
    model = AxialModel(sched, veh)
    rec = simulate(model, flight, draws, 22.0, samples=samples)
    ref = reference_simulation(model, flight, draws, 22.0, rtol=1e-10, atol=1e-12)
    fixed = simulate(AxialModel(d, veh), flight, draws, 22.0, samples=samples)
    for c in ("a_payload_m_s2", "a_sub_m_s2", "actuator_n"):
        got, want = np.sqrt(np.mean(rec[c] ** 2)), np.sqrt(np.mean(ref[c] ** 2))
        assert got == pytest.approx(want, rel=1e-3), c
    # and the schedule did change the loop: the force differs from the fixed design's
    assert not np.allclose(rec["actuator_n"], fixed["actuator_n"], rtol=1e-3)


def test_a_scheduled_design_file_round_trips_and_flies_the_same(tmp_path):
    d = lvctrl.load_design(ROOT / "designs" / "ppf_thesis_32hz_scheduled.toml")
    assert len(d.schedule) == 10 and d.schedule_mode == "interpolate"
    again = parse_design(__import__("tomllib").loads(design_to_toml(d)), "again")
    assert again.schedule == d.schedule
    path = lvctrl.save_design(d, tmp_path / "s.toml")
    a = lvctrl.verify(d, span_s=SPAN, lateral=False)
    b = lvctrl.verify(path, span_s=SPAN, lateral=False)
    for f in FIELDS:
        assert getattr(a, f) == getattr(b, f), f


def test_schedule_redesigns_the_ppf_and_the_lqg():
    from lvctrl.design import _analysis as analysis
    from lvctrl.design._controllers import build_controller, controller_realization

    d = lvctrl.load_design(PPF)
    s = lvctrl.schedule_design(d, [0.0, 26.0, 60.0])
    # at the design instant the filters are the design's own (each follows its mode by
    # the ratio of the mode's frequency to the design instant's); lv1 rises by 60 s
    assert [f.freq_hz for f in s.schedule[1].controller.filters] == pytest.approx(
        [f.freq_hz for f in d.controller.filters], rel=1e-12)
    h = lvctrl.modes([26.0, 60.0], isolator_hz=32.0, damping_ratio=d.isolator.damping_ratio)
    assert s.schedule[2].controller.filters[1].freq_hz == pytest.approx(13.1 * h["lv1"][1] / h["lv1"][0],
                                                                        rel=1e-9)
    # LQG: the same weights solved on the plant at each instant; robustness over the flight
    # flies the scheduled controller: its poles at 60 s are the LQG designed at 60 s
    q = lvctrl.load_design(ROOT / "designs" / "lqg_32hz.toml")
    qs = lvctrl.schedule_design(q, [27.0, 60.0])
    at60 = build_controller(qs, t_s=60.0)
    redesigned = build_controller(dataclasses.replace(q, design_time_s=60.0))
    np.testing.assert_allclose(at60.A, redesigned.A, rtol=1e-12, atol=1e-9)
    fixed = controller_realization(q)
    assert not np.allclose(at60.A, fixed.A)
    rows = analysis.robustness(qs, times=[60.0])
    want = analysis.robustness(q, times=[60.0], controller=redesigned, feedback="positive")
    assert rows[0].max_real_rad_s == pytest.approx(want[0].max_real_rad_s, rel=1e-9)
    assert rows[0].phase_margin_deg == pytest.approx(want[0].phase_margin_deg, rel=1e-9)
    with pytest.raises(ValueError, match=r"got a 'statespace' controller; allowed: ppf, lqr, lqg, pid"):
        lvctrl.schedule_design(parse_design({**_table(d), "controller": {
            "type": "statespace", "A": [], "B": [], "C": [], "D": [[1.0]], "inputs": ["x_payload_m"]}}, "x"),
            [0.0, 10.0])


def _table(d):
    import tomllib

    return tomllib.loads(design_to_toml(d))


@pytest.mark.parametrize("change, message", [
    (lambda t: t["schedule"].reverse(), r"schedule\[1\] t_s: got 80.0 after 90; allowed: instants in increasing order"),
    (lambda t: t["schedule"][-1].update(t_s=900.0), r"schedule\[9\] t_s: got 900"),
    (lambda t: t["schedule"][2].update(t_s=20.0011), r"schedule\[2\] t_s: got 20.0011; allowed: an instant on the "
                                                     r"0.0025 s hold grid"),
    (lambda t: t["schedule"][0]["controller"].update(type="pid", kp=1.0, ki=0.0, kd=0.0, derivative_filter_hz=100.0),
     r"schedule\[0\]"),
    (lambda t: t["schedule"][3]["controller"]["filters"].pop(), r"schedule: got controllers of 6 and 4 states"),
    (lambda t: t.update(schedule_mode="smooth"), r"schedule_mode: got 'smooth'; allowed: interpolate, hold"),
    (lambda t: t["schedule"][0].update(when=1.0), r"schedule\[0\] when: unknown key"),
])
def test_bad_schedules_name_the_file_and_key(tmp_path, change, message):
    import tomli_w

    table = _table(lvctrl.load_design(ROOT / "designs" / "ppf_thesis_32hz_scheduled.toml"))
    change(table)
    path = tmp_path / "bad.toml"
    path.write_text(tomli_w.dumps(table))
    with pytest.raises(FileFormatError, match=message) as err:
        lvctrl.load_design(path)
    assert str(path) in str(err.value)


def test_compare_says_whether_scheduling_helps(capsys):
    # a scheduled design beside its fixed twin: the change against the twin seed by seed,
    # as the two designs' verify numbers on each seed give it
    from lvctrl._cli import main
    from lvctrl.studies._compare import compare

    span = (25.0, 30.0)
    files = [ROOT / "designs" / "lqg_32hz.toml", ROOT / "designs" / "lqg_32hz_scheduled.toml"]
    rows = compare(files, n_seeds=2, span_s=span, execution=Execution(workers=1), lateral=False)
    assert rows[0].vs_fixed is None and rows[1].fixed_twin == "lqg_32hz"
    fixed = [lvctrl.verify(files[0], span_s=span, seed=s, lateral=False) for s in range(2)]
    sched = [lvctrl.verify(files[1], span_s=span, seed=s, lateral=False) for s in range(2)]
    want = np.mean([100 * (b.sub_rms_g / a.sub_rms_g - 1) for a, b in zip(fixed, sched)])
    assert rows[1].vs_fixed["sub_rms_g"].mean == pytest.approx(want, rel=1e-9)
    assert main(["compare", *map(str, files), "--seeds", "2", "--span", "25:30", "--workers", "1", "--no-lateral",
                 "--quiet"]) == 0
    assert "# lqg_32hz_scheduled against its fixed twin lqg_32hz (seed by seed): payload" in capsys.readouterr().out


def test_an_interpolated_lqg_takes_the_observer_model_of_the_current_instant():
    # between two points an LQG flies its interpolated gains K, L on the plant frozen at the
    # current instant: A - B_u K - L C + L D_u K with that plant (design_plant there), not
    # an interpolation of the two points' controllers; at a point it is that point's LQG
    from lvctrl.design._controllers import build_controller, controller_realization, design_plant
    from lvctrl.design._registry import lqg_gains

    q = lvctrl.load_design(ROOT / "designs" / "lqg_32hz.toml")
    qs = lvctrl.schedule_design(q, [20.0, 60.0])
    sched = controller_realization(qs)
    k = [lqg_gains(design_plant(q, t), q.controller, q.sensor.output) for t in (20.0, 60.0)]
    w = 0.25
    kk = k[0][0] + w * (k[1][0] - k[0][0])
    ll = k[0][1] + w * (k[1][1] - k[0][1])
    p = design_plant(q, 30.0)
    row, u = p.output_labels.index(q.sensor.output), p.input_labels.index("actuator_n")
    want = p.A - p.B[:, [u]] @ kk - ll @ p.C[[row]] + ll @ p.D[[row]][:, [u]] @ kk
    got = sched.at(30.0)
    np.testing.assert_allclose(got.A, want, rtol=1e-12, atol=1e-9 * np.max(np.abs(want)))
    np.testing.assert_allclose(got.C, -kk, rtol=1e-12)
    # the engine's own plant at that instant gives the same controller (its reduced chain
    # is the design plant's, to rounding)
    from lvctrl.model._massprops import component_masses
    from lvctrl.sim._loops.axial import AxialModel

    model = AxialModel(qs, lvctrl.load_vehicle())
    a, b, c, d, _ = model.plant(component_masses(30.0, model.vehicle).as_array())
    np.testing.assert_allclose(sched.at(30.0, (a, b, c, d)).A, want, rtol=1e-9, atol=1e-9 * np.max(np.abs(want)))
    np.testing.assert_allclose(build_controller(qs, t_s=60.0).A, build_controller(
        dataclasses.replace(q, design_time_s=60.0)).A, rtol=1e-12, atol=1e-9)
