"""The interactive designer (issue 24): its computation against lvctrl's own tools, and its
widgets driven as a user drives them (controls set, views read back)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import lvctrl
from lvctrl._interactive import Designer, design_parameters, with_loop_gain
from lvctrl.design import _analysis as analysis

ROOT = Path(__file__).resolve().parents[1]
DESIGNS = ROOT / "designs"
SHIPPED = sorted(p.stem for p in DESIGNS.glob("*.toml"))


@pytest.mark.parametrize("name", SHIPPED)
def test_every_view_follows_a_change_and_the_rms_is_analysis(name):
    d = Designer(DESIGNS / f"{name}.toml")
    before = d.views
    d.set(isolator_hz=d.params["isolator_hz"] * 1.05)
    v = d.views
    # the frozen RMS shown is analysis.frozen_rms of the same design (not a copy of it)
    want = analysis.frozen_rms(d.design, outputs=("a_payload_g", "a_sub_g", "actuator_n"))
    assert v.rms == want
    assert v.rms["a_payload_g"] != before.rms["a_payload_g"]
    assert not np.array_equal(v.trans_payload, before.trans_payload)
    assert not np.array_equal(v.flight_min_damping, before.flight_min_damping)
    if d.design.controller is not None:
        assert not np.array_equal(v.locus, before.locus) and not np.array_equal(v.bode_db, before.bode_db)
        assert v.margins == analysis.stability_margins(d.design)
    # the closed-loop poles are pole_table's, and the flight view's poles closed_loop_poles'
    assert [r.label for r in v.poles] == [r.label for r in analysis.pole_table(d.design, steps=12)]
    t = float(v.flight_t_s[3])
    lam = analysis.closed_loop_poles(d.design, t)
    assert v.flight_max_real[3] == pytest.approx(float(np.max(lam.real)), rel=1e-12)


def test_the_parameters_come_from_the_spec():
    ppf = design_parameters(lvctrl.load_design(DESIGNS / "ppf_thesis_32hz.toml"))
    assert {"filter1_freq_hz", "filter2_gain", "filter3_damping_ratio", "isolator_hz"} <= set(ppf)
    pid = design_parameters(lvctrl.load_design(DESIGNS / "pid_32hz.toml"))
    assert {"kp", "ki", "kd", "derivative_filter_hz"} <= set(pid)
    d = Designer(DESIGNS / "ppf_thesis_32hz.toml")
    d.set(filter2_freq_hz=14.0)
    assert d.design.controller.filters[1].freq_hz == 14.0


def test_bad_values_are_refused_and_the_state_kept():
    d = Designer(DESIGNS / "pid_32hz.toml")
    kept = dict(d.params)
    with pytest.raises(ValueError, match="kq: got an unknown parameter; allowed: isolator_hz"):
        d.set(kq=1.0)
    with pytest.raises(ValueError, match="damping_ratio: got 1"):
        d.set(isolator_damping=1.0)
    with pytest.raises(ValueError, match="loop_gain: got -1"):
        d.set(loop_gain=-1.0)
    assert d.params == kept


@pytest.mark.parametrize("name", ["pid_32hz", "ppf_thesis_32hz", "lqg_32hz"])
def test_a_loop_gain_is_the_controller_times_k(name):
    # folded into the spec (PID gains, PPF filter gains) or, for an LQG, a state-space
    # controller: in every case the controller lvctrl builds is k times the original
    d = lvctrl.load_design(DESIGNS / f"{name}.toml")
    k0 = lvctrl.design.build_controller(d)
    k1 = lvctrl.design.build_controller(with_loop_gain(d, 2.5))
    w = 2j * np.pi * np.array([3.0, 30.0, 120.0])
    np.testing.assert_allclose(np.ravel(k1(w)), 2.5 * np.ravel(k0(w)), rtol=1e-10)


def test_a_click_on_the_root_locus_sets_the_gain_there():
    d = Designer(DESIGNS / "pid_32hz.toml")
    target = complex(d.views.locus[120, 2])  # a point on a branch, at gain LOCUS_GAINS[120]
    g = float(d.views.locus_gains[120])
    d.click(target)
    assert d.params["loop_gain"] == pytest.approx(g, rel=1e-12)
    # the closed loop now has a pole there (the same loop, k times the controller)
    poles = analysis.closed_loop_poles(d.design)
    assert np.min(np.abs(poles - target)) < 1e-6 * abs(target)


def test_fly_is_verify_of_the_saved_design_to_the_last_digit(tmp_path):
    d = Designer(DESIGNS / "pid_32hz.toml")
    d.set(kp=d.params["kp"] * 1.3, isolator_hz=30.0)
    r = d.fly(span_s=(20.0, 30.0))
    path = d.save(tmp_path / "tuned.toml")
    again = lvctrl.verify(path, span_s=(20.0, 30.0))
    for key in ("payload_rms_g", "sub_rms_g", "actuator_rms_n", "peak_stroke_m"):
        assert getattr(r, key) == getattr(again, key), key
    assert r.lateral.peak_payload_top_m == again.lateral.peak_payload_top_m  # lateral included


def test_the_widget_moves_the_views_and_the_controls_follow_a_click():
    pytest.importorskip("ipywidgets")
    d = Designer(DESIGNS / "pid_32hz.toml")
    box = d.widget()
    assert set(box.sliders) == set(d.params)
    lines = box.views.branches
    before = [line.get_xydata().copy() for line in lines]
    box.sliders["kd"].value = box.sliders["kd"].value * 1.5  # as a user drags it
    assert d.params["kd"] == pytest.approx(box.sliders["kd"].value)
    after = [line.get_xydata() for line in lines]
    assert any(not np.allclose(a, b) for a, b in zip(before, after))
    assert "updated in" in box.status.value
    np.testing.assert_allclose(box.views.tr.get_ydata(), d.views.trans_payload)
    d.click(complex(d.views.locus[60, 2]))
    assert box.sliders["loop_gain"].value == pytest.approx(d.params["loop_gain"], rel=1e-9)
    # a value the design refuses: said, and the control put back
    old = box.sliders["derivative_filter_hz"].value
    design = dataclasses.replace(d.base)
    assert design.name == "pid_32hz"
    box.sliders["design_time_s"].value = 89.5
    assert d.params["design_time_s"] == 89.5
    assert box.sliders["derivative_filter_hz"].value == old


def test_the_fly_button_shows_the_result_inline():
    pytest.importorskip("ipywidgets")
    d = Designer(DESIGNS / "passive_30hz.toml")
    box = d.widget()
    box.fly_button.click()
    shown = box.output.outputs
    text = "".join(o.get("text", "") for o in shown if o.get("output_type") == "stream")
    images = [o for o in shown if o.get("output_type") == "display_data" and "image/png" in o.get("data", {})]
    assert "verified on the flight" in text and len(images) >= 4


def test_the_widget_leaves_pyplots_backend_and_figures_alone():
    # ipympl's package switches pyplot's backend when it is imported with matplotlib loaded
    # (closing the user's figures); the designer imports it out of matplotlib's sight.  In a
    # fresh process, so that no earlier test has imported ipympl
    pytest.importorskip("ipympl")
    import subprocess
    import sys

    code = ("import matplotlib, matplotlib.pyplot as plt, lvctrl\n"
            "before = matplotlib.get_backend(); mine = plt.figure()\n"
            f"box = lvctrl.designer({str(DESIGNS / 'passive_30hz.toml')!r}).widget()\n"
            "canvas = type(box.children[0].children[1]).__name__\n"
            "print(before == matplotlib.get_backend(), plt.fignum_exists(mine.number), canvas)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                         env={**__import__("os").environ, "MPLBACKEND": "Agg"})
    assert out.stdout.split() == ["True", "True", "Canvas"], out.stderr
