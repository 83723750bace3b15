"""The flight verifier against a tight solve_ivp of the same equations, and its reports."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

import lvctrl
from lvctrl.design._controllers import load_design
from lvctrl.flight._integrate import fly
from lvctrl.sim._engine.samples import noise_draws as _draws
from lvctrl.sim._loops.axial import AxialModel
from lvctrl.sim._metrics.metrics import band_average, psd, rmsg, third_octave_bands
from lvctrl.sim._verification.flying import simulate_design
from lvctrl.sim._verification.reference import reference_simulation
from lvctrl.sim._verification.verify import verify

ROOT = Path(__file__).resolve().parents[1]
DESIGN = {n: load_design(ROOT / "designs" / f"{n}.toml")
          for n in ("baseline", "passive_30hz", "ppf_thesis_32hz", "pid_32hz", "lqg_32hz", "pid_32hz_rocking")}


@pytest.fixture(scope="module")
def flight():
    return fly(t_end=90.0025)


@pytest.mark.slow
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
        m = lvctrl.model.component_masses(t).as_array()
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
    plant = lvctrl.design._controllers.design_plant(design, 31.0)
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
    from lvctrl.design._parts import SensorSpec
    from lvctrl.design._specs import PPFFilter, PPFSpec

    bad = dataclasses.replace(DESIGN["passive_30hz"], name="ppf_gain_1p5",
                              sensor=SensorSpec("stroke"), controller_type="ppf",
                              controller=PPFSpec((PPFFilter(30.0, 0.1, 1.5),)))
    r = verify(bad, span_s=(20.0, 40.0))
    assert not r.stable and 20.0 < r.diverged_at_s < 40.0
    assert np.all(np.isfinite(r.records.accel_g["payload"])) and r.records.t_s[-1] < r.diverged_at_s + 1e-9
    assert np.isfinite(r.payload_rms_g)
    assert json.loads(json.dumps(r.summary()))["diverged_at_s"] == r.diverged_at_s


def test_thesis_signature_baseline_vs_passive():
    # Acceptance: the 50 Hz resonant-burn line, the LV-mode trace and the staging shock in
    # the spectrogram; a passive 30 Hz isolator cuts payload RMS well below the baseline
    r = verify(DESIGN["passive_30hz"], span_s=(40.0, 84.0))
    assert r.payload_rms_g < 0.8 * r.baseline_payload_rms_g
    f, t, sxx = r.records.spectrogram("sub", baseline=True)
    burn = (t > 45) & (t < 80)
    line = sxx[np.argmin(abs(f - 50.0)), burn].mean()
    nearby = sxx[(abs(f - 42.0) < 2), :][:, burn].mean()
    assert line > 30 * nearby  # the resonant burn stands out of the broadband noise
    # and stops at burn-out: once the 1 %-damped sub-component (tau = 0.32 s) has rung down
    after = (t > 82.8) & (t < 83.5)
    assert sxx[np.argmin(abs(f - 50.0)), after].mean() < line / 30
    # staging at 81.5 s: a broadband jump at 80-120 Hz in the payload spectrogram
    fp, tp, sp = r.records.spectrogram("payload", baseline=True)
    hi = (fp > 80) & (fp < 120)
    shock = sp[hi][:, np.argmin(abs(tp - 81.6))].mean()
    quiet = sp[hi][:, (tp > 82.5) & (tp < 83.5)].mean()
    assert shock > 10 * quiet
    # the first LV mode: a peak in the baseline payload PSD near 15-16 Hz over 40-84 s
    fpsd, ppsd = r.records.psd("payload", baseline=True)
    low = (fpsd > 10) & (fpsd < 25)
    assert 13.5 < fpsd[low][np.argmax(ppsd[low])] < 24.0


def test_outputs_and_bad_input(tmp_path):
    r = verify(DESIGN["ppf_thesis_32hz"], span_s=(25.0, 26.0))
    r.to_json(tmp_path / "r.json")
    data = json.loads((tmp_path / "r.json").read_text())
    for key in ("design", "seed", "span_s", "payload_rms_g", "sub_rms_g", "baseline_payload_rms_g",
                "baseline_sub_rms_g", "peak_stroke_m", "actuator_rms_n", "stable"):
        assert key in data
    r.records.to_npz(tmp_path / "r.npz")
    assert np.load(tmp_path / "r.npz")["a_payload_g"].size == 400
    r.records.to_csv(tmp_path / "r.csv")
    made, head = (tmp_path / "r.csv").read_text().splitlines()[:2]
    assert made.startswith(f"# lvctrl {lvctrl.__version__} | design {r.design} sha256:")
    assert head.startswith("t_s,a_lower_g")
    # absolute acceleration = relative + the CM's specific force (the quasi-static ~2.5 g)
    assert 2.0 < np.mean(r.records.accel_abs_g["payload"]) < 3.0 and abs(np.mean(r.records.accel_g["payload"])) < 0.05
    with pytest.raises(ValueError, match=r"span_s end: got 800 s, outside the flight"):
        verify(DESIGN["baseline"], span_s=(0.0, 800.0))
    with pytest.raises(ValueError, match=r"allowed: times on the 0.0025 s noise sample grid"):
        verify(DESIGN["baseline"], span_s=(0.0, 1.0001))
    with pytest.raises(ValueError,
                       match=r"white_noise: got shape .*; allowed: finite with shape \(n_samples >= 400, 2\)"):
        verify(DESIGN["baseline"], span_s=(25.0, 26.0), white_noise=np.zeros((5, 2)))


def _kernel_case(seeds=6, n=12, length=40, p=2, q=2, r=5, seed=5):
    """Random arguments of the recursions (kernels.run_free_rec), untransposed copies too."""
    rng = np.random.default_rng(seed)
    m = p + q
    c = {"phi0": 0.2 * rng.standard_normal((n, n)), "dphi": 1e-3 * rng.standard_normal((n, n)),
         "gam0": rng.standard_normal((n, m)), "gam1": rng.standard_normal((n, m)),
         "lam": (np.arange(length) + 0.5) / length, "z0": rng.standard_normal((seeds, n)),
         "w": rng.standard_normal((seeds, length, p)), "sg": rng.uniform(0.5, 2.0, (length, p)),
         "x": rng.standard_normal((length, q)),
         "p_ll": rng.standard_normal((n + m, r)), "p_x": rng.standard_normal((n + m, r)),
         "p_ee": rng.standard_normal((n + m, r)), "d_l": rng.standard_normal((m, r)),
         "d_e": rng.standard_normal((m, r)), "lz0": rng.standard_normal(n),
         "lz1": 1e-3 * rng.standard_normal(n), "q0": rng.standard_normal(m), "q1": rng.standard_normal(m),
         # mean-square factors at the block's two ends: 2 records of 3 columns each
         "msc": rng.standard_normal((2, n + m, 6))}
    return c


def _pack(c):
    from lvctrl.sim._engine.kernels import pack

    return pack(c["phi0"].T, c["dphi"].T, c["gam0"].T, c["gam1"].T, c["p_ll"], c["p_x"], c["p_ee"], c["d_l"],
                c["d_e"], c["lz0"], c["lz1"], c["q0"], c["q1"])


def _free(kernel, c, sl=slice(None)):
    seeds, length = c["w"][sl].shape[:2]
    r = c["p_ll"].shape[1]
    rec, ua, head = np.empty((seeds, length, r)), np.empty((seeds, length)), np.empty((seeds, length))
    hms = np.empty((seeds, length, 2))
    z = kernel(_pack(c), c["z0"][sl].copy(), c["w"][sl], c["sg"], c["x"], rec, ua, head, np.empty((0, 1, 1)),
               c["msc"], hms)
    return z, rec, ua, head, hms


def test_compiled_kernels_equal_the_python_ones_and_the_matrix_recursion():
    from lvctrl.sim._engine import kernels as _kernels

    c = _kernel_case(seeds=15)  # 15 = 8 + 4 + 2 + 1: every tile width of the C recursion's seeds
    fast = _free(_kernels.run_free_rec, c)
    slow = _free(_kernels.python_run_free_rec, c)
    for a, b in zip(fast, slow):
        if _kernels.BACKEND == "c":  # the C recursion's fused products keep the reference's sums: every bit
            np.testing.assert_array_equal(a, b)
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)
    compiled = _kernels.numba_kernels()  # the fallback without the C extension: the same numbers
    if compiled is not None:
        for a, b in zip(_free(compiled[0], c), slow):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)
    # each seed of the batch is what it is alone, to the last bit (the hold's matrices are formed
    # once for each tile of seeds, the seeds' sums kept apart)
    for s in range(c["w"].shape[0]):
        alone = _free(_kernels.run_free_rec, c, slice(s, s + 1))
        assert all(np.array_equal(a[0], b[s]) for a, b in zip(alone, fast))
    # and the recursion is the interpolated matrix one, written out in numpy (the pack's
    # slots: Gam0, dGam, P0, P1, P2, D0, dD, C_L, dC):
    # z[j+1] = (Phi0 + lam Phi') z[j] + (Gam0 + lam dGam) u[j], u = [w sg, x]; the record at
    # mid-hold [z, u] (P0 + lam P1 + lam^2 P2) + u (D0 + lam dD); the force
    # (lz0 + lam lz1) z + (w0 q0 + w1 q1) u; head: max |z[:4]| at the hold's start; the mean
    # squares sum over each record's columns of ([z, u] (C_L + lam dC))^2
    z_end, rec, ua, head, hms = fast
    for s in range(c["w"].shape[0]):
        z = c["z0"][s].copy()
        for j, lam in enumerate(c["lam"]):
            w0, w1 = 1 - lam, lam
            u = np.concatenate([c["w"][s, j] * c["sg"][j], c["x"][j]])
            xz = np.concatenate([z, u])
            want = xz @ (c["p_ll"] + lam * c["p_x"] + lam * lam * c["p_ee"]) + u @ (c["d_l"] + lam * c["d_e"])
            np.testing.assert_allclose(rec[s, j], want, rtol=1e-10, atol=1e-10)
            f = (c["lz0"] + lam * c["lz1"]) @ z + (w0 * c["q0"] + w1 * c["q1"]) @ u
            assert ua[s, j] == pytest.approx(f, rel=1e-10, abs=1e-10)
            assert head[s, j] == pytest.approx(np.max(np.abs(z[:4])), rel=1e-12)
            v = xz @ (c["msc"][0] + lam * c["msc"][1])
            np.testing.assert_allclose(hms[s, j], [np.sum(v[:3] ** 2), np.sum(v[3:] ** 2)], rtol=1e-10)
            z = (c["phi0"] + lam * c["dphi"]) @ z + (c["gam0"] + lam * c["gam1"]) @ u
        np.testing.assert_allclose(z_end[s], z, rtol=1e-10, atol=1e-10)


def _limited(kernel, c, limits, sat_mats, seeds=(0,)):
    """The limiter over the block for ``seeds`` of the case: ``kernel`` takes the seeds first
    (``lvctrl.sim._engine.kernels.run_limited``), or one seed (``python_run_limited``), called per seed;
    a single seed's arrays returned without their seed axis."""
    length, n = c["w"].shape[1], c["z0"].shape[1]
    k, r = len(seeds), c["p_ll"].shape[1]
    z, zs, rec = c["z0"][list(seeds)].copy(), np.empty((k, length, n)), np.empty((k, length, r))
    sat, hms = np.zeros((k, length), dtype=bool), np.empty((k, length, 2))
    lim = np.ascontiguousarray(np.broadcast_to(limits, (k, length)))
    if kernel is _python_limited():
        for i, s in enumerate(seeds):
            z[i] = kernel(_pack(c), z[i], zs[i], c["w"][s], c["sg"], c["x"], lim[i], *sat_mats, rec[i], sat[i],
                          c["msc"], hms[i])
    else:
        kernel(_pack(c), z, zs, np.ascontiguousarray(c["w"][list(seeds)]), c["sg"], c["x"], lim, *sat_mats, rec,
               sat, c["msc"], hms)
    out = (z, zs, rec, sat, hms)
    return tuple(a[0] for a in out) if len(seeds) == 1 else out


def _limited_case(seeds: int, rng_seed: int):
    """A kernel case, random saturated-hold transitions and a limit about half the holds of
    the first seed pass (the median of its free mid-hold force)."""
    from lvctrl.sim._engine import kernels as _kernels

    c = _kernel_case(seeds=seeds)
    n, length, m = c["z0"].shape[1], c["w"].shape[1], c["gam0"].shape[1]
    rng = np.random.default_rng(rng_seed)
    sat_mats = (c["phi0"], rng.standard_normal((n, m + 1)), c["phi0"] + c["dphi"],
                rng.standard_normal((n, m + 1)))
    _, _, ua, _, _ = _free(_kernels.run_free_rec, c)
    return c, sat_mats, np.full(length, np.median(np.abs(ua[0])))


def _python_limited():
    from lvctrl.sim._engine import kernels as _kernels

    return _kernels.python_run_limited


def test_limited_kernel_holds_the_limit_and_otherwise_is_the_free_one():
    from lvctrl.sim._engine import kernels as _kernels

    c, sat_mats, limits = _limited_case(1, 9)
    length = c["w"].shape[1]
    fast = _limited(_kernels.run_limited, c, limits, sat_mats)
    slow = _limited(_kernels.python_run_limited, c, limits, sat_mats)
    for a, b in zip(fast[:3] + fast[4:], slow[:3] + slow[4:]):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)
    assert fast[3].any() and not fast[3].all() and np.array_equal(fast[3], slow[3])
    # the first saturated hold: before it, states and records are the free recursion's to
    # the last bit; over it, z <- (1 - lam) (Phi_s0 z + G_s0 u5) + lam (Phi_s1 z + G_s1 u5)
    # with the limit (signed as the force) held as the last input
    j = int(np.argmax(fast[3]))
    free_z, free_rec, free_ua, _, free_hms = _free(_kernels.run_free_rec, c)
    zs = fast[1]
    z_free = c["z0"][0].copy()
    for k in range(j):
        lam = c["lam"][k]
        u = np.concatenate([c["w"][0, k] * c["sg"][k], c["x"][k]])
        z_free = (c["phi0"] + lam * c["dphi"]) @ z_free + (c["gam0"] + lam * c["gam1"]) @ u
    np.testing.assert_allclose(zs[j], z_free, rtol=1e-10, atol=1e-10)
    assert np.array_equal(fast[2][:j], free_rec[0, :j])
    lam = c["lam"][j]
    u5 = np.concatenate([c["w"][0, j] * c["sg"][j], c["x"][j], [np.copysign(limits[j], free_ua[0, j])]])
    want = (1 - lam) * (sat_mats[0] @ zs[j] + sat_mats[1] @ u5) + lam * (sat_mats[2] @ zs[j] + sat_mats[3] @ u5)
    np.testing.assert_allclose(zs[j + 1], want, rtol=1e-10, atol=1e-10)
    # no limit reached: the free recursion exactly
    free = _limited(_kernels.run_limited, c, np.full(length, np.inf), sat_mats)
    assert not free[3].any() and np.array_equal(free[0], free_z[0]) and np.array_equal(free[2], free_rec[0])
    assert np.array_equal(free[4], free_hms[0])


def test_limited_kernel_flies_several_seeds_each_as_alone():
    """The limiter over a block for several seeds at once (what ``advance_block`` asks for
    the seeds that come near their limit): each seed's states, records, saturated holds and
    mean squares are what it gives alone, to the last bit, and the plain-Python reference's."""
    from lvctrl.sim._engine import kernels as _kernels

    c, sat_mats, limits = _limited_case(6, 11)
    seeds = (4, 0, 5, 2)  # not in order: the kernel takes the rows it is given
    many = _limited(_kernels.run_limited, c, limits, sat_mats, seeds)
    assert many[3].any() and not many[3].all()
    for i, s in enumerate(seeds):
        alone = _limited(_kernels.run_limited, c, limits, sat_mats, (s,))
        ref = _limited(_kernels.python_run_limited, c, limits, sat_mats, (s,))
        assert all(np.array_equal(a[i], b) for a, b in zip(many, alone))
        for a, b in zip(alone, ref):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)
    compiled = _kernels.numba_kernels()  # the fallback without the C extension: the same numbers
    if compiled is not None:
        for a, b in zip(_limited(compiled[1], c, limits, sat_mats, seeds), many):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)


def test_limited_kernel_gives_each_holds_head_as_numpy_does():
    # the limiter's heads (each hold's largest |z| of the first npos states at its start, what
    # advance_block checks against the divergence bound): the kernel's own (C: _holds.c's
    # head_of) equal np.max(np.abs(zs[..., :npos])) of the states it returns, exactly (a maximum
    # rounds nothing), NaN where a state is NaN, inf where one is infinite; the plain-Python
    # kernel's wrapper computes it that way
    from lvctrl.sim._engine import kernels as _kernels

    c, sat_mats, limits = _limited_case(5, 13)
    length, n = c["w"].shape[1], c["z0"].shape[1]
    z0 = c["z0"].copy()
    z0[3, 1], z0[4, 2] = np.nan, np.inf  # two seeds whose states are not finite from the start
    for kernel in (_kernels.run_limited, _kernels.seeds_first(_kernels.python_run_limited)):
        z, zs, rec = z0.copy(), np.empty((5, length, n)), np.empty((5, length, c["p_ll"].shape[1]))
        sat, hms, head = np.zeros((5, length), dtype=bool), np.empty((5, length, 2)), np.empty((5, length))
        lim = np.ascontiguousarray(np.broadcast_to(limits, (5, length)))
        with np.errstate(invalid="ignore", over="ignore"):
            kernel(_pack(c), z, zs, np.ascontiguousarray(c["w"]), c["sg"], c["x"], lim, *sat_mats, rec, sat,
                   c["msc"], hms, head, 4)
            want = np.max(np.abs(zs[:, :, :4]), axis=2)
        np.testing.assert_array_equal(head, want)
        assert np.isnan(head[3, 0]) and np.isinf(head[4, 0]) and np.all(np.isfinite(head[:3]))


@pytest.mark.slow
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


def _same(a, b) -> bool:
    """Equal to the last bit: arrays, mappings of arrays, floats (NaN equal to NaN), dataclasses."""
    from collections.abc import Mapping

    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        return all(_same(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))
    if isinstance(a, Mapping):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (np.ndarray, float, np.floating)):
        return np.array_equal(a, b, equal_nan=True)
    return a == b


def test_many_seeds_at_once_equal_one_verify_per_seed():
    # verify(seeds=...) flies the design, its baseline and the lateral run of all the seeds
    # together through one set of transitions; each result must be the one-seed verify's to
    # the last bit (a lateral controller with the shared force limit: pid_32hz_rocking)
    design = DESIGN["pid_32hz_rocking"]
    many = verify(design, seeds=[5, 0, 2], span_s=(79.0, 84.0))
    assert [r.seed for r in many] == [5, 0, 2]
    for r in many:
        assert _same(r, verify(design, seed=r.seed, span_s=(79.0, 84.0)))
    assert many[0].payload_rms_g != many[1].payload_rms_g  # the seeds differ
    for bad in ([], [1.5], [-1], "abc", 3):
        with pytest.raises(ValueError, match=r"seeds: got .*; allowed: a non-empty iterable of integers >= 0"):
            verify(design, seeds=bad, span_s=(79.0, 84.0))
    with pytest.raises(ValueError, match=r"seeds: given with seed, white_noise or coupled"):
        verify(design, seeds=[1], seed=3, span_s=(79.0, 84.0))


def test_the_time_histories_are_a_part_of_their_own():
    # issue 23: the result's parts: the metrics and grade on the result, the time histories
    # (and their spectra and files) on result.records (issue 36: plain attributes, no
    # __getattr__ answering for names the class does not have)
    from lvctrl.sim._metrics.histories import FlightRecords

    r = verify(ROOT / "designs" / "passive_30hz.toml", span_s=(20.0, 20.5), lateral=False)
    assert isinstance(r.records, FlightRecords) and r.records.t_s.size == 200  # 0.5 s of 1/400 s holds
    assert r.records.sample_rate_hz == 400.0 and set(r.records.accel_g) >= {"payload", "sub"}
    with pytest.raises(AttributeError, match=r"has no attribute 'accel_g'"):
        r.accel_g  # noqa: B018 - the attribute's error is what is tested
    with pytest.raises(AttributeError, match=r"has no attribute 'nonsense'$"):
        r.nonsense  # noqa: B018


def test_many_seeds_come_back_as_a_list_with_its_table_csv_frame_and_figure(tmp_path):
    # verify(seeds=...): a list (each item verify(seed=s)'s), whose summary, CSV and DataFrame
    # are those results' own numbers and whose figure is written whole
    import csv

    pytest.importorskip("pandas")
    design = ROOT / "designs" / "pid_32hz.toml"
    rs = verify(design, span_s=(20.0, 21.0), seeds=[3, 4], lateral=False)
    assert isinstance(rs, list) and [r.seed for r in rs] == [3, 4]
    alone = verify(design, span_s=(20.0, 21.0), seed=4, lateral=False)
    assert rs[1].payload_rms_g == alone.payload_rms_g
    text = rs.summary()
    assert f"{rs[0].payload_rms_g:10.4f}" in text and f"{np.mean([r.payload_rms_g for r in rs]):10.4f}" in text
    rs.to_csv(tmp_path / "s.csv")
    lines = (tmp_path / "s.csv").read_text().splitlines()
    assert lines[0].startswith("# lvctrl ")
    rows = list(csv.DictReader(lines[1:]))
    assert [float(r["payload_rms_g"]) for r in rows] == [r.payload_rms_g for r in rs]
    frame = rs.to_pandas()
    assert list(frame.index) == [3, 4] and frame.loc[4, "sub_rms_g"] == alone.sub_rms_g
    # a shipped metric is a documented property, no __getattr__ behind it
    assert rs[0].actuator_peak_n == rs[0].metrics["actuator_peak_n"]
    assert "__getattr__" not in type(rs[0]).__dict__
    assert rs.plot(tmp_path / "s.png") == tmp_path / "s.png" and (tmp_path / "s.png").stat().st_size > 1000


def test_content_hash_kept_only_for_what_cannot_change():
    # issue 37: every verify hashes its design and vehicle for the provenance; a frozen object of
    # numbers, strings, tuples and read-only arrays cannot change, so its hash is kept by identity
    # (the same digest a fresh hash of an equal object gives); an object with a writable array
    # can change under the same identity, so it is hashed every time
    from lvctrl._caches import clear_caches
    from lvctrl._provenance import _HASHES, content_hash

    @dataclasses.dataclass(frozen=True)
    class Part:
        k: float
        table: np.ndarray

    clear_caches()
    design = DESIGN["pid_32hz"]
    first = content_hash(design)
    assert _HASHES.get(design, "sha256") == first and content_hash(design) == first
    assert content_hash(dataclasses.replace(design)) == first  # an equal copy: its own hash, the same
    fixed = np.arange(3.0)
    fixed.flags.writeable = False
    assert content_hash(Part(1.0, fixed)) and len(_HASHES) == 3  # the design, its copy, this one
    view = np.arange(3.0)[:]  # read-only itself, but a view of a writable array
    view.flags.writeable = False
    loose = Part(1.0, np.arange(3.0))
    before = content_hash(loose)
    loose.table[0] = 7.0  # the same object, other content: another hash
    assert content_hash(loose) != before and content_hash(Part(1.0, view)) and len(_HASHES) == 3


def test_one_seed_verify_takes_the_kept_draws_and_refuses_a_bool():
    # issue 37: verify(seed=s) drew its 0-90 s noise anew every call (1-1.7 ms); an integer seed's
    # draws are now the session's kept ones (seed_draws), the same numbers as a fresh
    # default_rng(s) draw (the independent computation here); True (== 1 as a dict key) is
    # still refused, not given seed 1's draws
    from lvctrl.sim._engine.samples import seed_draws

    span = (10.0, 10.5)  # holds 4000 .. 4200
    r = verify(DESIGN["passive_30hz"], span_s=span, seed=5, lateral=False)
    hits = seed_draws.cache_info().hits
    again = verify(DESIGN["passive_30hz"], span_s=span, seed=np.int64(5), lateral=False)
    assert seed_draws.cache_info().hits > hits and again.payload_rms_g == r.payload_rms_g
    fresh = np.random.default_rng(5).standard_normal((4200, 2))[4000:]
    assert np.array_equal(seed_draws(4000, 4200, 5), fresh)
    given = verify(DESIGN["passive_30hz"], span_s=span, white_noise=fresh, lateral=False)
    assert given.payload_rms_g == r.payload_rms_g
    with pytest.raises(ValueError, match=r"seed: got True; allowed: an integer >= 0"):
        verify(DESIGN["passive_30hz"], span_s=span, seed=True, lateral=False)


def test_flight_records_form_each_series_when_read():
    # issue 37: a verification's accelerations in g are formed from the engine's records when
    # first read (SeriesByPoint), each kept; they must be what the engine's records give
    # (simulate_design on the same draws, the independent path: its record / g0, the baseline
    # design's likewise), and a pickled copy is a plain dict of every series
    import pickle

    from lvctrl.sim._metrics.histories import SeriesByPoint

    span, design = (20.0, 21.0), DESIGN["pid_32hz"]
    r = verify(design, span_s=span, seed=3, lateral=False)
    acc = r.records.accel_g
    assert isinstance(acc, SeriesByPoint) and set(acc) >= {"payload", "sub"}
    assert acc["payload"] is acc["payload"]  # formed once
    from lvctrl.sim._engine.samples import span_flight

    veh, draws = lvctrl.load_vehicle(), _draws(8000, 8400, 3, None)
    f, fs = span_flight(veh, 8000, 8400)  # the flight and samples verify flies: the same arithmetic
    g0 = veh.earth.g0_m_s2
    rec = simulate_design(design, f, draws, 20.0, samples=fs)
    base = simulate_design(DESIGN["baseline"], f, draws, 20.0, samples=fs)
    assert np.array_equal(acc["payload"], rec["a_payload_m_s2"] / g0)
    assert np.array_equal(r.records.accel_abs_g["sub"], rec["a_sub_abs_m_s2"] / g0)
    assert np.array_equal(r.records.baseline_accel_g["payload"], base["a_payload_m_s2"] / g0)
    with pytest.raises(KeyError):
        acc["nowhere"]
    copy = pickle.loads(pickle.dumps(r.records))
    assert type(copy.accel_g) is dict and set(copy.accel_g) == set(acc)
    assert all(np.array_equal(copy.baseline_accel_g[c], r.records.baseline_accel_g[c]) for c in acc)
