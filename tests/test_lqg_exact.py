"""The LQG's Kalman filter with the sensor/process-noise cross-covariance solved exactly
(issue 13, item 7)."""

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from lvctrl.design.controllers import design_plant, load_design
from lvctrl.design.registry import kalman_gain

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
    from lvctrl.design.controllers import build_controller

    design = load_design(str(DESIGNS / "lqg_32hz.toml"))
    k = build_controller(design)
    a, c, g, d_w, qn, rn = _filter_problem()
    ell, _ = kalman_gain(a, c, g, d_w, qn, rn)
    np.testing.assert_allclose(np.asarray(k.B), ell, rtol=1e-10)
    assert lvctrl.verify(design, span_s=(25.0, 27.0), lateral=False).stable
