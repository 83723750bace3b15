"""The LQG's Kalman filter with the sensor/process-noise cross-covariance solved exactly
(issue 13, item 7)."""

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from lvctrl.design._controllers import design_plant, load_design
from lvctrl.design._registry import kalman_gain

DESIGNS = Path(__file__).resolve().parents[1] / "designs"  # the tests run from any folder


def _filter_problem():
    design = load_design(str(DESIGNS / "lqg_32hz.toml"))
    plant = design_plant(design)
    spec = design.controller
    row = plant.output_labels.index("payload_accel_m_s2" if "payload_accel_m_s2" in plant.output_labels
                                    else "a_payload_m_s2")
    dist = [plant.input_labels.index(n) for n in ("motor_noise_n", "aero_noise_n")]
    qn = np.diag([spec.motor_noise_psd, spec.aero_noise_psd])
    rn = np.atleast_2d(spec.sensor_noise_psd)
    return plant.A, plant.C[[row]], plant.B[:, dist], plant.D[[row]][:, dist], qn, rn


def _error_covariance(a, c, g, d_w, qn, rn, ell):
    """The steady covariance of x - x_hat for a filter of gain ``ell`` (a Lyapunov equation of
    the error dynamics e' = (A - L C) e + (G - L D_w) w - L v): an independent measure."""
    f = a - ell @ c
    h = g - ell @ d_w
    return scipy.linalg.solve_continuous_lyapunov(f, -(h @ qn @ h.T + ell @ rn @ ell.T))


def test_exact_filter_solves_its_riccati_equation_and_is_the_best_one():
    a, c, g, d_w, qn, rn = _filter_problem()
    assert np.any(d_w != 0)  # the sensor feeds the disturbances through: a cross term exists
    ell, p = kalman_gain(a, c, g, d_w, qn, rn)
    r = rn + d_w @ qn @ d_w.T
    nn = g @ qn @ d_w.T
    resid = a @ p + p @ a.T - (p @ c.T + nn) @ np.linalg.solve(r, c @ p + nn.T) + g @ qn @ g.T
    assert np.max(np.abs(resid)) <= 1e-8 * np.max(np.abs(g @ qn @ g.T))
    # the error covariance the gain actually gives is P (optimality), and is smaller than the
    # one of the filter that folded the cross term into the sensor noise (what lvctrl did)
    sigma = _error_covariance(a, c, g, d_w, qn, rn, ell)
    np.testing.assert_allclose(np.trace(sigma), np.trace(p), rtol=1e-6)
    p_f = scipy.linalg.solve_continuous_are(a.T, c.T, 0.5 * (g @ qn @ g.T + (g @ qn @ g.T).T), r)
    ell_f = p_f @ c.T @ np.linalg.inv(r)
    sigma_f = _error_covariance(a, c, g, d_w, qn, rn, ell_f)
    assert np.trace(sigma) < np.trace(sigma_f)
    # the measurements on lqg_32hz: trace P 1.10e-3 folded against 2.55e-4 exact, the
    # gain L 84 % different (its largest entry's change against the folded gain's largest)
    assert np.trace(p_f) == pytest.approx(1.10e-3, rel=0.01) and np.trace(p) == pytest.approx(2.55e-4, rel=0.01)
    assert np.max(np.abs(ell - ell_f)) / np.max(np.abs(ell_f)) == pytest.approx(0.84, abs=0.01)


def test_lqg_controller_is_built_on_the_exact_gain():
    import lvctrl
    from lvctrl.design._controllers import build_controller

    design = load_design(str(DESIGNS / "lqg_32hz.toml"))
    k = build_controller(design)
    a, c, g, d_w, qn, rn = _filter_problem()
    ell, _ = kalman_gain(a, c, g, d_w, qn, rn)
    np.testing.assert_allclose(np.asarray(k.B), ell, rtol=1e-10)
    assert lvctrl.verify(design, span_s=(25.0, 27.0), lateral=False).stable


def test_an_lqg_design_solves_its_riccati_equations_once_per_session(monkeypatch):
    # issue 37: the LQG controller's Riccati and Kalman solves ran on every verify; now once
    # per design and vehicle, and the flights that reuse it give the same numbers
    import control

    import lvctrl

    lvctrl.clear_caches()
    calls = {"lqr": 0, "care": 0}
    lqr, care = control.lqr, scipy.linalg.solve_continuous_are

    def counting_lqr(*a, **k):
        calls["lqr"] += 1
        return lqr(*a, **k)

    def counting_care(*a, **k):
        calls["care"] += 1
        return care(*a, **k)

    monkeypatch.setattr(control, "lqr", counting_lqr)
    monkeypatch.setattr(scipy.linalg, "solve_continuous_are", counting_care)  # registry looks it up per call
    design = Path(__file__).resolve().parents[1] / "designs" / "lqg_32hz.toml"
    first = lvctrl.verify(design, span_s=(20.0, 21.0), lateral=False)
    after_one = dict(calls)
    assert after_one["lqr"] >= 1 and after_one["care"] >= 1  # the counter counts
    again = [lvctrl.verify(design, span_s=(20.0, 21.0), seed=s, lateral=False) for s in (0, 1, 2)]
    assert calls == after_one  # no further solve
    assert again[0].payload_rms_g == first.payload_rms_g


def test_slycots_own_blas_runs_one_thread_in_an_lqg_verify():
    # issue 37: slycot loads its own OpenBLAS after the one-thread limiter had looked at the
    # loaded libraries, so its Riccati solves ran a thread per core; in a fresh interpreter
    # (nothing loaded before), every BLAS library threadpoolctl sees while control.lqr runs
    # is at one thread, slycot's among them
    import subprocess
    import sys

    script = """
import json, sys
from threadpoolctl import threadpool_info
import lvctrl
seen = []
import lvctrl.design._controllers  # not control yet: the limiter sees numpy's OpenBLAS alone
assert "slycot" not in sys.modules
lvctrl.verify("designs/pid_32hz.toml", span_s=(20.0, 20.5), lateral=False)
import control
lqr = control.lqr
def spy(*a, **k):
    seen.append([(i["filepath"], i["num_threads"]) for i in threadpool_info() if i["user_api"] == "blas"])
    return lqr(*a, **k)
control.lqr = spy
lvctrl.verify("designs/lqg_32hz.toml", span_s=(20.0, 20.5), lateral=False)
print(json.dumps(seen))
"""
    root = Path(__file__).resolve().parents[1]
    out = subprocess.run([sys.executable, "-c", script], cwd=root, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    import json

    seen = json.loads(out.stdout.strip().splitlines()[-1])
    assert seen and all(len(libs) >= 2 for libs in seen)  # numpy's OpenBLAS and slycot's, both seen
    assert all(n == 1 for libs in seen for _, n in libs), seen


def test_an_lqg_tune_of_its_regulator_weights_keeps_its_kalman_filter(monkeypatch):
    # issue 37: the Kalman gain depends on the plant, the sensor and the noise intensities, not
    # on the regulator's weights; a design with another w_stroke (what a never-flown LQG
    # candidate changes) takes the kept gain (KALMAN_GAINS, keyed by those inputs' bytes), which
    # must be the fresh solve's to the last bit, and solves its LQR anew; another sensor noise
    # solves the filter again
    import dataclasses

    import lvctrl
    from lvctrl.design._registry import KALMAN_GAINS

    lvctrl.clear_caches()
    base = lvctrl.design.shipped_design("lqg_32hz")
    lvctrl.verify(base, span_s=(20.0, 20.5), lateral=False)
    care, calls = scipy.linalg.solve_continuous_are, []

    def counting_care(*a, **k):
        calls.append(a)
        return care(*a, **k)

    monkeypatch.setattr(scipy.linalg, "solve_continuous_are", counting_care)
    weights = dataclasses.replace(base, controller=dataclasses.replace(base.controller,
                                                                       w_stroke=base.controller.w_stroke * 1.3),
                                  name="lqg_w")
    lvctrl.verify(weights, span_s=(20.0, 20.5), lateral=False)
    assert calls == []  # the filter kept (control.lqr solves the regulator by its own routine)
    (key, (ell, p)), = [(k, v) for k, v in KALMAN_GAINS._kept.items()]
    a, c, g, d_w, qn, rn = (np.frombuffer(b).reshape(shape) for shape, b in key)
    r = rn + d_w @ qn @ d_w.T
    fresh = care(a.T, c.T, 0.5 * (g @ qn @ g.T + (g @ qn @ g.T).T), r, s=g @ qn @ d_w.T)
    assert np.array_equal(p, fresh)
    noisier = dataclasses.replace(base, controller=dataclasses.replace(
        base.controller, sensor_noise_psd=base.controller.sensor_noise_psd * 2.0), name="lqg_n")
    lvctrl.verify(noisier, span_s=(20.0, 20.5), lateral=False)
    assert len(calls) == 1 and len(KALMAN_GAINS) == 2
