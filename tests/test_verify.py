"""The flight verifier against a tight solve_ivp of the same equations, and its reports."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

import lvctrl
from lvctrl.design.controllers import load_design
from lvctrl.flight.ascent import fly
from lvctrl.sim.axial import AxialModel
from lvctrl.sim.engine import noise_draws as _draws
from lvctrl.sim.metrics import band_average, psd, rmsg, third_octave_bands
from lvctrl.sim.reference import reference_simulation
from lvctrl.sim.verify import simulate_design, verify

ROOT = Path(__file__).resolve().parents[1]
DESIGN = {n: load_design(ROOT / "designs" / f"{n}.toml")
          for n in ("baseline", "passive_30hz", "ppf_thesis_32hz", "pid_32hz", "lqg_32hz")}


@pytest.fixture(scope="module")
def flight():
    return fly(t_end=90.0025)


@pytest.mark.parametrize("window", [(25.0, 29.0), (80.0, 83.0)], ids=["transonic", "staging"])
@pytest.mark.parametrize("name", ["baseline", "passive_30hz", "ppf_thesis_32hz", "pid_32hz"])
def test_agrees_with_tight_solve_ivp(flight, name, window):
    # Acceptance: within 0.5 % on payload and sub-component RMS and 2 % per 1/3-octave
    # band (12-180 Hz) of a DOP853 (rtol 1e-10) integration of the same equations with
    # continuously varying coefficients, on the same held noise
    k0, k1 = int(round(window[0] * 400)), int(round(window[1] * 400))
    draws = _draws(k0, k1, 0, None)
    design = DESIGN[name]
    fast = simulate_design(design, flight, draws, window[0])
    ref = reference_simulation(design, flight, draws, window[0], rtol=1e-10, atol=1e-12)
    bands = third_octave_bands(12.0, 180.0)
    for c in ("a_payload_m_s2", "a_sub_m_s2"):
        assert rmsg(fast[c]) == pytest.approx(rmsg(ref[c]), rel=5e-3)
        f, p = psd(fast[c], 400.0, 256)
        _, p_ref = psd(ref[c], 400.0, 256)
        ratio = band_average(f, p, bands) / band_average(f, p_ref, bands)
        assert np.all(np.abs(ratio - 1) < 0.02), (c, ratio)


def test_fast_plant_is_the_plant(flight):
    model = AxialModel(DESIGN["pid_32hz"], lvctrl.load_vehicle())
    for t in (0.0, 50.0, 100.0):
        m = lvctrl.component_masses(t).as_array()
        slow = model.plant(m)
        fast = model._fast_plant(m)
        for x, y in zip(slow[:4], fast[:4]):
            np.testing.assert_allclose(y, x, rtol=1e-12, atol=1e-12 * np.abs(x).max())


def test_resonant_burn_is_exact():
    # the baseline's payload response to the 50 Hz line alone (no noise) equals the
    # steady-state harmonic response of the frozen plant, |G(j 2 pi 50)| * 5e4 / sqrt(2) RMS
    design = DESIGN["baseline"]
    t0, t1 = 30.0, 32.0
    f = fly(t_end=t1 + 0.01)
    draws = np.zeros((int(round((t1 - t0) * 400)), 2))
    rec = simulate_design(design, f, draws, t0)
    late = rec.t_s > 31.0  # the start transient of the sub-component (zeta 1 %) has decayed
    plant = lvctrl.design.controllers.design_plant(design, 31.0)
    g = plant.frequency_response([2 * np.pi * 50.0]).complex[..., 0]
    amp = abs(g[plant.output_labels.index("a_payload_m_s2"), plant.input_labels.index("motor_noise_n")])
    assert rmsg(rec["a_payload_m_s2"][late]) == pytest.approx(amp * 5e4 / np.sqrt(2), rel=0.03)


def test_same_seed_same_numbers_and_span_independent_noise():
    a = verify(DESIGN["passive_30hz"], span_s=(20.0, 22.0), seed=3)
    b = verify(DESIGN["passive_30hz"], span_s=(20.0, 22.0), seed=3)
    c = verify(DESIGN["passive_30hz"], span_s=(20.0, 22.0), seed=4)
    assert a.payload_rms_g == b.payload_rms_g and a.sub_rms_g == b.sub_rms_g
    assert a.payload_rms_g != c.payload_rms_g
    # the raw draws for the span, passed in, give the same result as the seed
    draws = np.random.default_rng(3).standard_normal((int(22.0 * 400), 2))[int(20.0 * 400):]
    d = verify(DESIGN["passive_30hz"], span_s=(20.0, 22.0), white_noise=draws)
    assert d.payload_rms_g == a.payload_rms_g


def test_divergence_reported_with_its_time():
    # a PPF on the stroke with normalised gain 1.5 is statically unstable (gamma > 1):
    # the run stops when it diverges, with no NaN
    from lvctrl.design.files import PPFFilter, PPFSpec, SensorSpec

    bad = dataclasses.replace(DESIGN["passive_30hz"], name="ppf_gain_1p5",
                              sensor=SensorSpec("stroke"), controller_type="ppf",
                              controller=PPFSpec((PPFFilter(30.0, 0.1, 1.5),)))
    r = verify(bad, span_s=(20.0, 40.0))
    assert not r.stable and 20.0 < r.diverged_at_s < 40.0
    assert np.all(np.isfinite(r.accel_g["payload"])) and r.t_s[-1] < r.diverged_at_s + 1e-9
    assert np.isfinite(r.payload_rms_g)
    assert json.loads(json.dumps(r.summary()))["diverged_at_s"] == r.diverged_at_s


def test_thesis_signature_baseline_vs_passive():
    # Acceptance: the 50 Hz resonant-burn line, the LV-mode trace and the staging shock in
    # the spectrogram; a passive 30 Hz isolator cuts payload RMS well below the baseline
    r = verify(DESIGN["passive_30hz"], span_s=(40.0, 84.0))
    assert r.payload_rms_g < 0.8 * r.baseline_payload_rms_g
    f, t, sxx = r.spectrogram("sub", baseline=True)
    burn = (t > 45) & (t < 80)
    line = sxx[np.argmin(abs(f - 50.0)), burn].mean()
    nearby = sxx[(abs(f - 42.0) < 2), :][:, burn].mean()
    assert line > 30 * nearby  # the resonant burn stands out of the broadband noise
    # and stops at burn-out: once the 1 %-damped sub-component (tau = 0.32 s) has rung down
    after = (t > 82.8) & (t < 83.5)
    assert sxx[np.argmin(abs(f - 50.0)), after].mean() < line / 30
    # staging at 81.5 s: a broadband jump at 80-120 Hz in the payload spectrogram
    fp, tp, sp = r.spectrogram("payload", baseline=True)
    hi = (fp > 80) & (fp < 120)
    shock = sp[hi][:, np.argmin(abs(tp - 81.6))].mean()
    quiet = sp[hi][:, (tp > 82.5) & (tp < 83.5)].mean()
    assert shock > 10 * quiet
    # the first LV mode: a peak in the baseline payload PSD near 15-16 Hz over 40-84 s
    fpsd, ppsd = r.psd("payload", baseline=True)
    low = (fpsd > 10) & (fpsd < 25)
    assert 13.5 < fpsd[low][np.argmax(ppsd[low])] < 24.0


def test_outputs_and_bad_input(tmp_path):
    r = verify(DESIGN["ppf_thesis_32hz"], span_s=(25.0, 26.0))
    r.to_json(tmp_path / "r.json")
    data = json.loads((tmp_path / "r.json").read_text())
    for key in ("design", "seed", "span_s", "payload_rms_g", "sub_rms_g", "baseline_payload_rms_g",
                "baseline_sub_rms_g", "peak_stroke_m", "actuator_rms_n", "stable"):
        assert key in data
    r.to_npz(tmp_path / "r.npz")
    assert np.load(tmp_path / "r.npz")["a_payload_g"].size == 400
    r.to_csv(tmp_path / "r.csv")
    assert (tmp_path / "r.csv").read_text().splitlines()[0].startswith("t_s,a_lower_g")
    # absolute acceleration = relative + the CM's specific force (the quasi-static ~2.5 g)
    assert 2.0 < np.mean(r.accel_abs_g["payload"]) < 3.0 and abs(np.mean(r.accel_g["payload"])) < 0.05
    with pytest.raises(ValueError, match=r"span_s end: got 800 s, outside the flight"):
        verify(DESIGN["baseline"], span_s=(0.0, 800.0))
    with pytest.raises(ValueError, match=r"allowed: times on the 0.0025 s noise sample grid"):
        verify(DESIGN["baseline"], span_s=(0.0, 1.0001))
    with pytest.raises(ValueError,
                       match=r"white_noise: got shape .*; allowed: finite with shape \(n_samples >= 400, 2\)"):
        verify(DESIGN["baseline"], span_s=(25.0, 26.0), white_noise=np.zeros((5, 2)))


def _recorded_states(kernel, pt, dt, gus, lam, z0s, u):
    """Run a recording kernel with record rows that are the state itself (rec = z)."""
    seeds, length, n = gus.shape
    m = u.shape[2]
    p_ll = np.vstack([np.eye(n), np.zeros((m, n))])
    zero = np.zeros_like(p_ll)
    rec, ua, head = np.empty((seeds, length, n)), np.empty((seeds, length)), np.empty((seeds, length))
    z = kernel(pt, dt, gus, lam, z0s.copy(), u, p_ll, zero, zero, np.zeros((m, n)), np.zeros((m, n)),
               np.zeros(n), np.zeros(n), np.zeros((seeds, length)), np.zeros((seeds, length)), rec, ua,
               head)
    w0 = (1 - lam)[None, :, None]
    return z, rec / (w0 * w0), head


def test_compiled_kernels_equal_the_python_ones():
    from lvctrl.sim import kernels as _kernels

    rng = np.random.default_rng(5)
    n, length, m = 12, 40, 4
    phi0 = rng.standard_normal((n, n)) * 0.2
    dphi = rng.standard_normal((n, n)) * 1e-3
    seeds = 3
    gus = rng.standard_normal((seeds, length, n))
    u = rng.standard_normal((seeds, length, m))
    lam = (np.arange(length) + 0.5) / length
    z0s = rng.standard_normal((seeds, n))
    pt, dt = phi0.T.copy(), dphi.T.copy()  # the kernels take the matrices transposed
    za, zs_a, head = _recorded_states(_kernels.run_free_rec, pt, dt, gus, lam, z0s, u)
    zb, zs_b, _ = _recorded_states(_kernels.python_run_free_rec, pt, dt, gus, lam, z0s, u)
    np.testing.assert_allclose(za, zb, rtol=1e-12)
    np.testing.assert_allclose(zs_a, zs_b, rtol=1e-12)
    np.testing.assert_allclose(head, np.max(np.abs(zs_a[:, :, :4]), axis=2), rtol=1e-12)
    # each seed of the batch is what it would be alone, to the last bit, and the
    # recursion is the matrix one: z[j+1] = (phi0 + lam dphi) z[j] + g[j]
    for s in range(seeds):
        z1, alone, _ = _recorded_states(_kernels.run_free_rec, pt, dt, gus[s:s + 1], lam,
                                        z0s[s:s + 1], u[s:s + 1])
        assert np.array_equal(z1[0], za[s]) and np.array_equal(alone[0], zs_a[s])
        z = z0s[s].copy()
        for j in range(length):
            assert np.allclose(zs_a[s, j], z, rtol=1e-12, atol=1e-12)
            z = (phi0 + lam[j] * dphi) @ z + gus[s, j]
    gu = gus[0]
    z0 = z0s[0].copy()
    zs_a, zs_b = np.empty((length, n)), np.empty((length, n))
    args = (rng.standard_normal(n), rng.standard_normal(n) * 1e-3, rng.standard_normal(length),
            rng.standard_normal(length), np.full(length, 0.8), phi0, rng.standard_normal((n, 5)), phi0 + dphi,
            rng.standard_normal((n, 5)), rng.standard_normal((length, 4)))
    sa, sb = np.zeros(length, dtype=bool), np.zeros(length, dtype=bool)
    za = _kernels.run_limited(pt, dt, gu, lam, z0.copy(), zs_a, *args, sa)
    zb = _kernels.python_run_limited(pt, dt, gu, lam, z0.copy(), zs_b, *args, sb)
    np.testing.assert_allclose(za, zb, rtol=1e-12)
    assert sa.any() and (sa == sb).all()


@pytest.mark.parametrize("window", [(153.5, 156.0), (166.0, 170.5)],
                         ids=["stage2-burnout-coast", "stage3-ignition-jettison"])
def test_coast_ignition_and_jettison_agree_with_solve_ivp(window):
    # after stage 2: the motor noise switches off in the coast (scale 0), comes back at
    # stage-3 ignition, and the fairing leaves the Inert at 169.8 s
    flight = fly(t_end=window[1] + 0.01)
    k0, k1 = int(round(window[0] * 400)), int(round(window[1] * 400))
    draws = _draws(k0, k1, 0, None)
    design = DESIGN["pid_32hz"]
    fast = simulate_design(design, flight, draws, window[0])
    ref = reference_simulation(design, flight, draws, window[0])
    for c in ("a_payload_m_s2", "a_sub_m_s2", "stroke_m"):
        assert rmsg(fast[c]) == pytest.approx(rmsg(ref[c]), rel=5e-3)
