"""Launch-loads statistics: the shock response spectrum and the maximax PSD (issue 14)."""

from pathlib import Path

import numpy as np
import pytest
import scipy.signal

from lvctrl.sim._engine.options import EngineOptions
from lvctrl.sim._metrics.metrics import maximax_psd, psd, srs, srs_filter, srs_frequencies
from lvctrl.studies._runs import Execution

#: the flights in this process (the tests' numbers do not depend on where they run)
SERIAL = Execution(workers=1)

DESIGNS = Path(__file__).resolve().parents[1] / "designs"  # the tests run from any folder


def test_srs_filter_is_the_oscillator_for_an_input_linear_between_samples():
    # the ramp-invariant recursion is exact for a piecewise-linear input: it must equal
    # scipy.signal.lsim (which holds the input linear between samples) of the base-driven
    # oscillator's absolute acceleration, H(s) = (2 zeta w s + w^2) / (s^2 + 2 zeta w s + w^2),
    # started at rest one sample before the record (the filter's zero past)
    fs, q = 400.0, 10.0
    rng = np.random.default_rng(3)
    x = rng.standard_normal(2000)
    t = np.arange(x.size + 1) / fs
    for fn in (7.0, 31.0, 95.0):
        w, zeta = 2 * np.pi * fn, 0.5 / q
        _, y_ref, _ = scipy.signal.lsim(([2 * zeta * w, w * w], [1.0, 2 * zeta * w, w * w]),
                                        np.concatenate([[0.0], x]), t)
        y = scipy.signal.lfilter(*srs_filter(fn, fs, q), x)
        np.testing.assert_allclose(y, y_ref[1:], rtol=1e-7, atol=1e-7 * np.max(np.abs(y_ref)))


@pytest.mark.parametrize("fn", [15.0, 30.0, 80.0, 150.0, 400.0])
def test_srs_of_a_half_sine_pulse_is_the_closed_form(fn):
    # undamped oscillator under a half-sine base pulse A sin(pi t / tau), 0 <= t <= tau:
    # during the pulse  a(t) = A w^2 / (w^2 - W^2) (sin W t - (W / w) sin w t),  W = pi / tau;
    # after it, free vibration of amplitude  A w W / |w^2 - W^2| 2 |cos(w tau / 2)|
    amp, tau, fs = 3.0, 0.011, 20000.0
    t = np.arange(int(0.6 * fs)) / fs
    x = np.where(t <= tau, amp * np.sin(np.pi * t / tau), 0.0)
    w, big_w = 2 * np.pi * fn, np.pi / tau
    tp = np.linspace(0.0, tau, 200001)
    primary = np.max(np.abs(amp * w * w / (w * w - big_w**2) * (np.sin(big_w * tp) - big_w / w * np.sin(w * tp))))
    residual = amp * w * big_w / abs(w * w - big_w**2) * 2 * abs(np.cos(w * tau / 2))
    _, s = srs(x, fs, [fn], q=1e4, from_rest=True)
    assert s[0] == pytest.approx(max(primary, residual), rel=1e-2)


def test_srs_at_resonance_is_q_times_the_input():
    # a long sine at the natural frequency: the steady response amplitude is the absolute
    # acceleration transmissibility at resonance, sqrt(1 + 4 zeta^2) / (2 zeta) = q sqrt(1 + 1/q^2)
    fs, fn = 2000.0, 20.0
    t = np.arange(int(4.0 * fs)) / fs
    for q in (10.0, 25.0):
        _, s = srs(0.5 * np.sin(2 * np.pi * fn * t), fs, [fn], q=q, from_rest=True)
        assert s[0] == pytest.approx(0.5 * q * np.sqrt(1 + 1 / q**2), rel=1e-2)


def test_srs_starts_in_equilibrium_with_the_first_sample():
    # a constant record (a quasi-static 2.5 g): from rest it is a step (twice the level at
    # light damping); in equilibrium with the first sample the response is the constant
    x = np.full(4000, 2.5)
    _, rest = srs(x, 400.0, [10.0, 50.0], q=50.0, from_rest=True)
    _, eq = srs(x, 400.0, [10.0, 50.0], q=50.0)
    assert np.all(rest > 4.5) and np.allclose(eq, 2.5, rtol=1e-9)


def test_srs_frequencies_and_bad_input():
    f = srs_frequencies(400.0, 5.0, 12)
    assert f[0] == 5.0 and f[-1] < 200.0 and f[-1] * 2 ** (1 / 12) >= 200.0 * 0.999
    np.testing.assert_allclose(np.diff(np.log2(f)), 1 / 12)
    with pytest.raises(ValueError, match=r"freq_hz: got .*; allowed: 0 < f < the Nyquist frequency 200 Hz"):
        srs(np.zeros(10), 400.0, [250.0])
    with pytest.raises(ValueError, match=r"q: got -1"):
        srs(np.zeros(10), 400.0, [20.0], q=-1)


def test_maximax_psd_is_the_largest_window():
    # silence with one 1 s burst filling one window: the maximax PSD is the burst's PSD;
    # over stationary noise it lies above the whole record's PSD
    fs = 400.0
    x = np.zeros(int(10 * fs))
    burst = np.sin(2 * np.pi * 40 * np.arange(int(fs)) / fs) * np.hanning(int(fs))
    x[2000:2400] = burst
    f, p = maximax_psd(x, fs, window_s=1.0, overlap=0.0)
    f_b, p_b = psd(burst, fs, 256)
    np.testing.assert_allclose(p, p_b, rtol=1e-12)
    noise = np.random.default_rng(1).standard_normal(int(30 * fs))
    _, p_max = maximax_psd(noise, fs)
    _, p_all = psd(noise, fs, 256)
    assert np.all(p_max >= p_all)


@pytest.mark.slow
def test_verify_srs_over_a_window_and_the_command(tmp_path):
    # the spectra of a verification: the accelerations recorded at 16 points per hold over the
    # window and a lead-in of 8 time constants of the slowest oscillator before it, each
    # oscillator from rest at the lead-in's start and its peak taken over the window; the same
    # number from srs() applied to those records by hand; the command writes them to the JSON, a
    # CSV and a figure
    import json

    import lvctrl
    from lvctrl._cli import main
    from lvctrl.sim._metrics.metrics import SRS_TOP_HZ, srs_lead_s

    r = lvctrl.verify(str(DESIGNS / "pid_32hz.toml"), span_s=(70.0, 84.0), lateral=False, srs_window=(80.0, 83.0))
    shock = r.srs(q=10.0)
    assert shock.resolved and shock.records_hz == 6400.0 and shock.window_s == (80.0, 83.0)
    t, _ = r.records.shock["payload"]
    assert t[0] <= 80.0 - srs_lead_s(10.0, 5.0) and t[-1] >= 83.0 - 1e-3  # 5.09 s of lead-in
    a = np.searchsorted(t, 80.0 - srs_lead_s(10.0, 5.0) - 1e-9)
    i0, i1 = np.searchsorted(t, 80.0), np.searchsorted(t, 83.0, side="right")
    for key in ("payload", "baseline_sub"):
        f, want = srs(r.records.shock[key][1][a:i1], 6400.0, shock.freq_hz, 10.0, from_rest=True,
                      peak_from=int(i0 - a))
        np.testing.assert_array_equal(shock.srs_g[key], want)
    # a lead-in matters: the window alone, started at rest, is another (lower-bound) answer
    _, alone = srs(r.records.shock["payload"][1][i0:i1], 6400.0, shock.freq_hz, 10.0, from_rest=True)
    assert not np.allclose(alone, shock.srs_g["payload"])
    assert shock.freq_hz[0] == 5.0 and SRS_TOP_HZ / 2 ** (1 / 12) < shock.freq_hz[-1] <= SRS_TOP_HZ
    # without dense records the spectrum of the mid-hold samples says it is not the flight's
    plain = lvctrl.verify(str(DESIGNS / "pid_32hz.toml"), span_s=(70.0, 84.0), lateral=False).srs((80.0, 83.0))
    assert not plain.resolved and "off the flight's by up to 30 %" in plain.note
    rc = main(["verify", str(DESIGNS / "pid_32hz.toml"), "--span", "70:84", "--no-lateral", "--srs", "80:83",
               "--json", str(tmp_path / "r.json"), "--srs-csv", str(tmp_path / "s.csv"),
               "--plot", str(tmp_path / "fig")])
    assert rc == 0
    data = json.loads((tmp_path / "r.json").read_text())["srs"]
    assert data["window_s"] == [80.0, 83.0] and data["q"] == 10.0 and data["resolved"] is True
    np.testing.assert_allclose(data["payload_g"], shock.srs_g["payload"], rtol=1e-12)
    made, *rows = (tmp_path / "s.csv").read_text().splitlines()
    assert made.startswith("# lvctrl ") and "design pid_32hz sha256:" in made  # what made it, then the table
    assert rows[0] == "freq_hz,payload_g,baseline_payload_g,sub_g,baseline_sub_g"
    assert len(rows) == shock.freq_hz.size + 1
    assert (tmp_path / "fig" / "pid_32hz_srs.png").stat().st_size > 0
    with pytest.raises(ValueError, match=r"srs: got 83:85 s; allowed: START < END inside the verified span"):
        r.srs((83.0, 85.0))


def test_p95_50_covers_the_95th_percentile_in_half_of_the_sets():
    # the tolerance limit's defining property, on 2000 synthetic sets of 10 log-normal
    # "flights": the P95/50 level lies above the true 95th percentile in about half of
    # them, the P95/90 in about 90 % (binomial 3-sigma bands: 0.034, 0.020)
    from scipy import stats

    from lvctrl.studies._mpe import tolerance_limit

    rng = np.random.default_rng(2024)
    mu, sigma = -2.0, 0.3  # log10 of the level
    true_p95 = 10 ** (mu + stats.norm.ppf(0.95) * sigma)
    sets = 10 ** rng.normal(mu, sigma, size=(10, 2000))
    for confidence, tol in ((0.5, 0.034), (0.9, 0.020)):
        covered = np.mean(tolerance_limit(sets, 0.95, confidence, axis=0) > true_p95)
        assert covered == pytest.approx(confidence, abs=tol)


def test_tolerance_factor_closed_forms():
    from scipy import stats

    from lvctrl.studies._mpe import tolerance_factor

    # many flights: k -> z_0.95; the tabulated one-sided factor for n = 10, 95 %/95 %: 2.911
    assert tolerance_factor(100000) == pytest.approx(stats.norm.ppf(0.95), abs=2e-3)
    assert tolerance_factor(10, 0.95, 0.95) == pytest.approx(2.911, abs=1e-3)
    for bad in (1, 2.5):
        with pytest.raises(ValueError, match=r"n: got .*; allowed: an integer >= 2"):
            tolerance_factor(bad)
    # computed with scipy.special (not importing scipy.stats): the very numbers of scipy.stats'
    # noncentral t and normal quantiles, k = nct.ppf(c, n - 1, z_p sqrt(n)) / sqrt(n), every bit
    for n in (2, 3, 8, 10, 16, 50, 100, 1000):
        for p, c in ((0.95, 0.5), (0.99, 0.5), (0.95, 0.9), (0.9987, 0.95)):
            want = float(stats.nct.ppf(c, n - 1, stats.norm.ppf(p) * np.sqrt(n)) / np.sqrt(n))
            assert tolerance_factor(n, p, c) == want, (n, p, c)


def test_compare_mpe_is_the_limit_of_the_flights_verified_one_by_one(tmp_path, capsys):
    # compare(mpe=True) flies the seeds on the batched path; its band limits must be the
    # tolerance limits of the band levels of each seed verified on its own
    import lvctrl
    from lvctrl._cli import main
    from lvctrl.sim._metrics.metrics import band_average, third_octave_bands
    from lvctrl.studies._compare import compare
    from lvctrl.studies._mpe import tolerance_limit

    span = (25.0, 40.0)
    rows = compare([str(DESIGNS / "pid_32hz.toml")], n_seeds=3, span_s=span, execution=SERIAL, lateral=False, mpe=True)
    lim = rows[0].mpe
    assert lim.flights == 3 and lim.label == "P95/50" and rows[0].baseline_mpe.design == "baseline"
    levels, rms = [], []
    for s in range(3):
        r = lvctrl.verify(str(DESIGNS / "pid_32hz.toml"), span_s=span, seed=s, lateral=False)
        f, p = r.records.psd("payload")
        levels.append(band_average(f, p, third_octave_bands()))
        rms.append(r.payload_rms_g)
    np.testing.assert_allclose(lim.band_g2_hz["payload"], tolerance_limit(levels), rtol=1e-9)
    assert lim.rms_g["payload"] == pytest.approx(float(tolerance_limit(rms)), rel=1e-9)
    assert np.all(lim.maximax_g2_hz["payload"] > lim.band_g2_hz["payload"])
    out = tmp_path / "mpe.csv"
    assert main(["compare", str(DESIGNS / "pid_32hz.toml"), "--seeds", "2", "--span", "25:30", "--workers", "1",
                 "--no-lateral", "--quiet", "--mpe", "--mpe-csv", str(out)]) == 0
    assert out.read_text().splitlines()[0].startswith("design,component,band_hz,limit,flights")
    capsys.readouterr()
    assert main(["compare", str(DESIGNS / "pid_32hz.toml"), "--mpe-csv", str(out)]) == 2
    assert "--mpe-csv, --mpe-plot: given without --mpe" in capsys.readouterr().err
    with pytest.raises(ValueError, match=r"n_seeds: got 1; allowed: at least 2 with mpe"):
        compare([str(DESIGNS / "pid_32hz.toml")], n_seeds=1, span_s=span, execution=SERIAL, lateral=False, mpe=True)


@pytest.mark.slow
@pytest.mark.parametrize("name, window", [("baseline", (25.0, 27.0)), ("passive_30hz", (25.0, 27.0)),
                                          ("baseline", (80.0, 82.0)), ("passive_30hz", (80.5, 82.5))],
                         ids=["baseline-transonic", "passive-transonic", "baseline-staging", "passive-staging"])
def test_continuous_rms_is_the_continuous_signals(name, window):
    # the RMS verify reports (each hold's mean square integrated exactly: the engine's
    # default through simulate_designs) and the one by Romberg's rule on 8 + 1 points per
    # hold, against the mean square of a tight solve_ivp reference (DOP853, rtol 1e-10) by
    # 10-point Gauss-Legendre on its dense output over every hold: within 0.05 % (issue 14;
    # measured <= 0.003 %).  The mid-hold samples miss the hard mount's 209 Hz mode, above
    # their 200 Hz Nyquist frequency: over the transonic window the baseline's sampled
    # payload RMS is 2 % high
    import lvctrl
    from lvctrl.sim._engine.engine import simulate_many
    from lvctrl.sim._engine.samples import noise_draws, span_flight
    from lvctrl.sim._loops.axial import AxialModel
    from lvctrl.sim._verification.flying import simulate_designs
    from lvctrl.sim._verification.reference import reference_simulation

    veh = lvctrl.load_vehicle()
    design = lvctrl.load_design(str(DESIGNS / f"{name}.toml"))
    k0, k1 = int(round(window[0] * 400)), int(round(window[1] * 400))
    flight, samples = span_flight(veh, k0, k1)
    draws = noise_draws(k0, k1, 0, None)
    model = AxialModel(design, veh)
    fine = simulate_many(model, flight, draws[None], window[0], samples=samples,
                         engine=EngineOptions(points_per_hold=8))[0]
    mid = simulate_many(model, flight, draws[None], window[0], samples=samples)[0]
    exact = simulate_designs(design, flight, draws[None], window[0], samples=samples)[0]
    # the force of these passive mounts is zero all through: only the accelerations integrated
    assert exact.mean_square_names == ("a_payload_m_s2", "a_sub_m_s2")
    ref = reference_simulation(model, flight, draws, window[0], gauss_points=10)
    # the point at T/2 is the mid-hold record
    np.testing.assert_allclose(fine.nodes[:, 4], mid.record, rtol=0, atol=1e-12 * np.max(np.abs(mid.record)))
    for c in ("a_payload_m_s2", "a_sub_m_s2"):
        assert np.sqrt(fine.mean_square(c) / ref.mean_square(c)) == pytest.approx(1.0, abs=5e-4), c
        assert np.sqrt(exact.mean_square(c) / ref.mean_square(c)) == pytest.approx(1.0, abs=5e-4), c
        # the exact integral and Romberg's 8 points agree far inside that
        assert exact.mean_square(c) == pytest.approx(fine.mean_square(c), rel=2e-4), c
    # the records themselves do not depend on whether the mean squares are integrated
    np.testing.assert_allclose(exact.record[:, [exact.names.index(c) for c in mid.names]], mid.record,
                               rtol=0, atol=1e-9 * np.max(np.abs(mid.record)))
    if name == "baseline" and window[0] == 25.0:
        assert np.sqrt(mid.mean_square("a_payload_m_s2") / ref.mean_square("a_payload_m_s2")) > 1.01


def test_romberg_weights_and_the_fine_records():
    from lvctrl.sim._engine.hold import romberg_weights

    # exact for polynomials to degree 2 log2(K) + 1 on [0, 1]
    for k in (2, 4, 8, 16):
        x = np.linspace(0.0, 1.0, k + 1)
        for deg in range(2 * int(np.log2(k)) + 2):
            assert romberg_weights(k) @ x**deg == pytest.approx(1.0 / (deg + 1), rel=1e-12)
    # records at 8 points per hold: a 3200 Hz grid whose PSD shows the hard mount's mode
    # above the 200 Hz the mid-hold samples reach
    import lvctrl

    r = lvctrl.verify(str(DESIGNS / "baseline.toml"), span_s=(10.0, 20.0), lateral=False,
                      engine=EngineOptions(points_per_hold=8))
    assert r.records.sample_rate_hz == 3200.0 and r.records.accel_g["payload"].size == 8 * 4000
    np.testing.assert_allclose(np.diff(r.records.t_s), 1 / 3200.0, rtol=1e-9)
    f, p = r.records.psd("payload", nperseg=4096)
    band = (f > 150) & (f < 400)
    assert 195.0 < f[band][np.argmax(p[band])] < 230.0
    with pytest.raises(ValueError, match=r"points_per_hold: got 3; allowed: 1, 2, 4, 8, 16, 32"):
        lvctrl.verify(str(DESIGNS / "baseline.toml"), span_s=(10.0, 11.0), engine=EngineOptions(points_per_hold=3))


def test_studies_take_the_continuous_rms_too():
    # compare(engine=EngineOptions(points_per_hold=8)) flies the seeds on the batched path with only the records
    # its metrics need; its payload RMS must be verify's of each seed
    import lvctrl
    from lvctrl.studies._compare import compare

    span = (25.0, 30.0)
    rows = compare([str(DESIGNS / "passive_30hz.toml")], n_seeds=2, span_s=span, execution=SERIAL, lateral=False,
                   engine=EngineOptions(points_per_hold=8))
    each = [lvctrl.verify(str(DESIGNS / "passive_30hz.toml"), span_s=span, seed=s, lateral=False,
                          engine=EngineOptions(points_per_hold=8)) for s in range(2)]
    assert rows[0].payload_rms_g.mean == pytest.approx(np.mean([r.payload_rms_g for r in each]), rel=1e-12)
    base = np.array([r.baseline_payload_rms_g for r in each])
    want = np.mean(100 * (np.array([r.payload_rms_g for r in each]) / base - 1))
    assert rows[0].stats["payload_change_vs_baseline_pct"].mean == pytest.approx(want, rel=1e-9)


def test_compare_srs_is_each_seeds_verify_srs(capsys):
    # compare(srs_window=...) on the batched path: the mean over the seeds of each seed's
    # spectrum and peak, each seed's as verify(...).srs(...) gives it (to 1e-9: the batched
    # path keeps fewer record rows, whose products round differently, ~1e-16, and the
    # oscillators' recursions carry that over thousands of samples)
    import lvctrl
    from lvctrl._cli import main
    from lvctrl.studies._compare import compare

    span, window = (78.0, 84.0), (80.0, 83.0)
    rows = compare([str(DESIGNS / "pid_32hz.toml")], n_seeds=2, span_s=span, execution=SERIAL, lateral=False,
                   srs_window=window)
    each = [lvctrl.verify(str(DESIGNS / "pid_32hz.toml"), span_s=span, seed=s, lateral=False, srs_window=window).srs()
            for s in range(2)]
    got = rows[0].srs
    np.testing.assert_allclose(got.freq_hz, each[0].freq_hz)
    np.testing.assert_allclose(got.mean_g["payload"], np.mean([e.srs_g["payload"] for e in each], axis=0),
                               rtol=1e-9)
    assert got.peak_g["sub"].mean == pytest.approx(np.mean([e.srs_g["sub"].max() for e in each]), rel=1e-9)
    base = rows[0].baseline_srs
    np.testing.assert_allclose(base.mean_g["payload"],
                               np.mean([e.srs_g["baseline_payload"] for e in each], axis=0), rtol=1e-9)
    assert main(["compare", str(DESIGNS / "pid_32hz.toml"), "--seeds", "2", "--span", "78:84", "--workers", "1",
                 "--no-lateral", "--quiet", "--srs", "80:83"]) == 0
    assert "payload SRS peak g" in capsys.readouterr().out
    assert main(["compare", str(DESIGNS / "pid_32hz.toml"), "--span", "78:84", "--srs", "70:83"]) == 2
    assert "--srs: got 70:83 s; allowed: START < END inside the verified span 78:84 s" in capsys.readouterr().err


def test_mpe_at_several_points_per_hold_keeps_the_band_resolution():
    # the band levels from records at 8 points per hold (a 3200 Hz grid) use 8 times the
    # Welch segment, so every 1/3-octave band from 12.4 Hz keeps its bins; below 100 Hz the
    # levels agree with the mid-hold samples' to 10 %, and towards their 200 Hz Nyquist
    # frequency the samples' are higher: what lies above 200 Hz folds back onto them
    from lvctrl.studies._compare import compare

    kw = dict(n_seeds=2, span_s=(20.0, 30.0), execution=SERIAL, lateral=False, mpe=True)
    fine = compare([str(DESIGNS / "passive_30hz.toml")], engine=EngineOptions(points_per_hold=8), **kw)[0].mpe
    mid = compare([str(DESIGNS / "passive_30hz.toml")], **kw)[0].mpe
    # the mid-hold samples' bands stop at the 160 Hz band (its upper edge below 200 Hz); the
    # 3200 Hz records' reach the 1250 Hz band
    assert mid.bands_hz[-1] == pytest.approx(157.5, abs=0.1) and fine.bands_hz[-1] == pytest.approx(1260, abs=1)
    f = mid.bands_hz
    lo = f < 100
    common = fine.band_g2_hz["payload"][:f.size]
    np.testing.assert_array_equal(fine.bands_hz[:f.size], f)
    assert np.all(np.isfinite(fine.band_g2_hz["payload"]))
    np.testing.assert_allclose(common[lo], mid.band_g2_hz["payload"][lo], rtol=0.1)
    assert np.all(mid.band_g2_hz["payload"][f > 120] > 1.2 * common[f > 120])


def test_points_in_a_saturated_hold_are_the_saturated_loops():
    # pid_32hz reaches its 6 kN limit around staging: in those holds the records at the
    # hold's points come from the loop with the limit held (the saturated transitions at
    # j T / K); the point at T/2 must be the engine's saturated mid-hold record
    import lvctrl
    from lvctrl.sim._engine.engine import simulate_many
    from lvctrl.sim._engine.samples import noise_draws, span_flight
    from lvctrl.sim._loops.axial import AxialModel

    veh = lvctrl.load_vehicle()
    design = lvctrl.load_design(str(DESIGNS / "pid_32hz.toml"))
    k0, k1 = int(80.0 * 400), int(84.0 * 400)
    flight, samples = span_flight(veh, k0, k1)
    model = AxialModel(design, veh)
    limits = np.full((1, k1 - k0), float(model.limit))
    rec = simulate_many(model, flight, noise_draws(k0, k1, 0, None)[None], 80.0, samples=samples,
                        limits=limits, engine=EngineOptions(points_per_hold=4))[0]
    assert rec.saturated.sum() > 5
    col = rec.names.index("actuator_n")
    scale = np.max(np.abs(rec.record), axis=0)
    assert np.all(np.abs(rec.nodes[:, 2] - rec.record) <= 1e-10 * scale)
    # the force held at the limit at every point of a saturated hold
    np.testing.assert_allclose(np.abs(rec.nodes[rec.saturated][:, :, col]), model.limit, rtol=1e-12)


def test_hold_mean_square_rows_are_van_loans_integral():
    # the factor C of the hold mean square (engine.mean_square_rows) against Van Loan's
    # closed form of W = 1/T int_0^T Psi^T h^T h Psi dtau: the (2, 2)^T (1, 2) blocks of
    # expm([[-M^T, h^T h], [0, M]] T), M = [[A, B], [0, 0]] (Van Loan 1978), for random
    # stable systems with modes to 250 Hz (above the hard mount's 209 Hz) and a feedthrough
    import scipy.linalg

    from lvctrl.sim._engine.hold import mean_square_rows, mean_square_step

    rng = np.random.default_rng(3)
    ts, n, m = 1 / 400, 8, 3
    for _ in range(5):
        w = 2 * np.pi * rng.uniform(5, 250, n // 2)
        blocks = [np.array([[0, 1], [-wi ** 2, -2 * 0.05 * wi]]) for wi in w]
        t = np.linalg.qr(rng.standard_normal((n, n)))[0] @ np.diag(rng.uniform(0.5, 2.0, n))
        a = t @ scipy.linalg.block_diag(*blocks) @ np.linalg.inv(t)
        b, h = rng.standard_normal((n, m)), rng.standard_normal((2, n + m))
        c = mean_square_rows(mean_square_step(a[None], b[None], ts), h[None])[0]
        big = np.zeros((n + m, n + m))
        big[:n, :n], big[:n, n:] = a, b
        for i in range(2):
            van = np.zeros((2 * (n + m), 2 * (n + m)))
            van[:n + m, :n + m], van[:n + m, n + m:], van[n + m:, n + m:] = -big.T, np.outer(h[i], h[i]), big
            e = scipy.linalg.expm(van * ts)
            wmat = e[n + m:, n + m:].T @ e[:n + m, n + m:] / ts
            x = rng.standard_normal((50, n + m))
            exact = np.einsum("si,ij,sj->s", x, wmat, x)
            ci = c[:, i * (c.shape[1] // 2):(i + 1) * (c.shape[1] // 2)]
            np.testing.assert_allclose(np.sum((x @ ci) ** 2, axis=1), exact, rtol=2e-5)


def test_the_least_p95_levels_above_their_bounds_allow_is_the_box_minimum():
    # tolerance_floor(lower): the least log-normal P95/50 of levels each at least its bound,
    # against an independent minimisation of 10^(mean + k std) of the logs over the same box
    # (scipy's L-BFGS-B from several starts, and a scan of the common raised level): never
    # above it (it is a lower bound a search abandons candidates on), and not below it either
    from scipy.optimize import minimize

    from lvctrl.studies._mpe import tolerance_factor, tolerance_floor, tolerance_limit

    rng = np.random.default_rng(11)
    for _ in range(60):
        n = int(rng.integers(2, 12))
        lower = 10.0 ** rng.normal(-0.7, rng.uniform(0.01, 0.5), n)
        a, k = np.log10(lower), tolerance_factor(n)

        def f(y, k=k):
            return float(np.mean(y) + k * np.std(y, ddof=1))

        best = min(minimize(f, a + np.abs(rng.normal(0.0, 0.1, n)) * (s > 0), method="L-BFGS-B",
                            bounds=[(x, None) for x in a], options={"ftol": 1e-15, "gtol": 1e-12}).fun
                   for s in range(4))
        best = min([best] + [f(np.maximum(a, c)) for c in np.linspace(a.min(), a.max(), 400)])
        floor = float(np.log10(tolerance_floor(lower)))
        assert floor <= best + 1e-12
        assert floor == pytest.approx(best, abs=1e-7)
        assert tolerance_floor(lower) <= float(tolerance_limit(lower)) * (1 + 1e-12)
    # one level far below the others: raising it narrows the spread, so the floor lies below
    # the limit of the bounds themselves
    assert tolerance_floor([0.05, 0.3, 0.31, 0.32]) < 0.9 * float(tolerance_limit([0.05, 0.3, 0.31, 0.32]))
    with pytest.raises(ValueError, match="lower: got a level <= 0"):
        tolerance_floor([0.2, 0.0])
