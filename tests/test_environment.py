"""The Noise Generator: filter, PSD, scaling, seeds, gusts."""

import numpy as np
import pytest
import scipy.signal
from scipy.integrate import solve_ivp

import lvctrl
from lvctrl.flight._environment import (
    couple,
    environment,
    fly_with_vibes,
    gust_for,
    noisefilt,
    shape_noise,
    white_noise,
)
from lvctrl.flight._integrate import fly

VEH = lvctrl.load_vehicle()
ENV = VEH.environment


@pytest.fixture(scope="module")
def flight90():
    return fly(t_end=90.0)


def test_noisefilt_is_the_10hz_butterworth_highpass():
    bp, ap = noisefilt(ENV)
    b, a = scipy.signal.butter(4, 20 * np.pi, btype="highpass", analog=True)
    np.testing.assert_allclose(bp / ap[0], b / a[0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(ap / ap[0], a / a[0], rtol=1e-12)


def test_shaping_is_the_continuous_filter_on_held_noise():
    # independent: integrate the continuous filter with solve_ivp, one hold at a time
    draws = white_noise(60, np.random.default_rng(3))
    shaped, mean = shape_noise(draws, ENV)
    a, b, c, d = scipy.signal.tf2ss(*noisefilt(ENV))
    u = draws[:, 1] * np.sqrt(ENV.aero_covariance / ENV.sample_time_s)
    ts = ENV.sample_time_s
    x = np.zeros(4)
    for k in range(60):
        sol = solve_ivp(lambda t, x, uk=u[k]: a @ x + b[:, 0] * uk, (0, ts), x, method="DOP853",
                        rtol=1e-12, atol=1e-12, dense_output=True)
        y_mid = c[0] @ sol.sol(ts / 2) + d[0, 0] * u[k]
        assert shaped[k, 1] == pytest.approx(y_mid, rel=1e-7, abs=1e-6 * abs(u).max())
        tq = np.linspace(0, ts, 401)
        y_mean = np.trapezoid(c[0] @ sol.sol(tq), tq) / ts + d[0, 0] * u[k]
        assert mean[k, 1] == pytest.approx(y_mean, rel=1e-5, abs=1e-6 * abs(u).max())
        x = sol.y[:, -1]


def test_psd_matches_analytic_in_third_octaves():
    # Acceptance: sample PSD vs analytic |H(f)|^2 within 10 % per 1/3-octave band,
    # 12.5-160 Hz centres (edges 11-180 Hz), averaged over 8 seeded 90 s realisations.
    # With Simulink's scaling sqrt(Cov/Ts) the two-sided PSD is Cov |H|^2, one-sided 2 Cov |H|^2.
    n = 36000
    runs = np.array([shape_noise(white_noise(n, np.random.default_rng(s)), ENV)[0] for s in range(8)])
    f, p = scipy.signal.welch(runs, fs=1 / ENV.sample_time_s, nperseg=1024, axis=1)
    p = p.mean(axis=0)
    _, h = scipy.signal.freqs(*noisefilt(ENV), 2 * np.pi * f)
    cov = np.array([ENV.motor_covariance, ENV.aero_covariance])
    analytic = 2 * np.abs(h[:, None]) ** 2 * cov
    for fc in 1000 * 2.0 ** (np.arange(-19, -7) / 3):  # 12.4 ... 157 Hz centres
        band = (f >= fc * 2 ** (-1 / 6)) & (f < fc * 2 ** (1 / 6))
        ratio = p[band].mean(axis=0) / analytic[band].mean(axis=0)
        assert np.all(np.abs(ratio - 1) < 0.10), (fc, ratio)


def test_same_seed_same_forces_and_raw_draws(flight90):
    a = environment(flight90, span_s=(25.0, 29.0), rng=np.random.default_rng(42))
    b = environment(flight90, span_s=(25.0, 29.0), rng=np.random.default_rng(42))
    c = environment(flight90, span_s=(25.0, 29.0), rng=np.random.default_rng(43))
    np.testing.assert_array_equal(a.aero_noise_n, b.aero_noise_n)
    assert not np.allclose(a.aero_noise_n, c.aero_noise_n)
    d = environment(flight90, span_s=(25.0, 29.0), white_noise=a.white_noise)
    np.testing.assert_array_equal(a.motor_total_n, d.motor_total_n)
    assert a.t_s.size == 1600 and a.white_noise.shape == (1600, 2)


def test_force_scales(flight90):
    e = environment(flight90, span_s=(0.0, 90.0), rng=np.random.default_rng(0))
    tm = e.t_mid_s
    # motor: 100 * shaped * T / 1.65e6; resonant 5e4 sin(2 pi 50 t) only while stage 1 burns
    np.testing.assert_allclose(e.thrust_scale, 100 * flight90.thrust_n(tm) / 1.65e6)
    np.testing.assert_allclose(e.resonant_n[tm < 81.5], 5e4 * np.sin(2 * np.pi * 50 * tm[tm < 81.5]))
    assert np.all(e.resonant_n[tm >= 81.5] == 0.0)
    # Eq. 19 at Mach 1: S = rho (1 / 0.5 + 12 q / 101325)
    t1 = flight90.mach1_s()
    rho = float(flight90.density_kg_m3(t1))
    q = float(flight90.dynamic_pressure_pa(t1))
    # |1 - M^2|^0.5 turns the 1e-16 error of the Mach-1 root into 1e-8
    assert float(flight90.aero_scale(t1)) == pytest.approx(rho * (2.0 + 12 * q / 101325), rel=1e-7)
    np.testing.assert_allclose(e.aero_noise_n, e.shaped[:, 1] * flight90.aero_scale(tm))


@pytest.mark.slow
def test_vibes_coupling_switch():
    f_off = fly(t_end=30.0)
    f_on, env = fly_with_vibes(t_end=30.0, rng=np.random.default_rng(1))
    f_on2, _ = fly_with_vibes(t_end=30.0, rng=np.random.default_rng(1))
    dv = f_on.speed_m_s(30.0) - f_off.speed_m_s(30.0)
    assert 1e-5 < abs(dv) < 0.5  # zero-mean > 10 Hz forces: centimetres per second
    assert f_on2.speed_m_s(30.0) == f_on.speed_m_s(30.0)
    # the speed offset is the exact integral of the forces over mass
    w = couple(f_off, env)
    impulse = np.sum((env.motor_total_n + env.aero_noise_n) / f_off.mass_kg(env.t_mid_s)) \
        * env.sample_time_s
    assert w.speed_offset(30.0) == pytest.approx(impulse, rel=0.05, abs=1e-3)


def test_bad_environment_input(flight90):
    with pytest.raises(ValueError, match=r"white_noise: got shape .*; allowed: \(n_samples >= 1600, 2\)"):
        environment(flight90, span_s=(25.0, 29.0), white_noise=np.zeros((10, 2)))
    with pytest.raises(ValueError, match=r"span_s: got \(80.0, 95.0\); allowed: 0 <= start < end <= 90 s"):
        environment(flight90, span_s=(80.0, 95.0))
    with pytest.raises(TypeError, match="rng: got a .*; allowed: a numpy.random.Generator"):
        white_noise(10, 123)


def test_gust_excites_its_frequency():
    # undamped oscillator, pulse F for d seconds: residual amplitude (2F/k)|sin(pi f d)|
    f, force, k = 6.0, 1e3, 1e5
    wn = 2 * np.pi * f
    m = k / wn**2

    def residual(duration):
        sol = solve_ivp(lambda t, y: [y[1], (force * (t < duration) - k * y[0]) / m],
                        (0, duration + 1.0), [0, 0], max_step=1e-3, rtol=1e-10, atol=1e-12)
        x, v = sol.y[:, -1]
        return np.hypot(x, v / wn)

    g = gust_for(f, force, t_start_s=10.0)
    assert g.duration_s == pytest.approx(1 / 12)
    assert residual(g.duration_s) == pytest.approx(2 * force / k, rel=1e-4)
    assert residual(g.duration_s) > residual(0.8 * g.duration_s)
    assert residual(g.duration_s) > residual(1.2 * g.duration_s)
    assert float(g.force(10.05)) == force and float(g.force(10.1)) == 0.0
