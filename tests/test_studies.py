"""The comparison table: statistics, pairing on the same noise, serial = parallel."""

import csv
import glob
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

import lvctrl
from lvctrl._cli import main
from lvctrl.sim._verification.verify import verify
from lvctrl.studies._compare import compare
from lvctrl.studies._comparison import ComparisonRow, csv_columns
from lvctrl.studies._runs import Execution, Statistic

ROOT = Path(__file__).resolve().parents[1]
DESIGNS = sorted(glob.glob(str(ROOT / "designs" / "*.toml")))


def test_statistic_is_the_student_t_interval():
    v = np.array([1.0, 2.0, 4.0, 7.0])
    st = Statistic.of(v)
    # closed form: t_{0.975, 3} s / sqrt(4), t = 3.182446...
    assert st.mean == pytest.approx(3.5)
    assert st.ci95 == pytest.approx(3.182446305284263 * np.std(v, ddof=1) / 2.0, rel=1e-9)
    assert np.isnan(Statistic.of([2.0]).ci95)


def test_compare_pairs_runs_on_the_same_noise_and_parallel_equals_serial():
    span = (24.0, 27.0)
    paths = [p for p in DESIGNS if Path(p).stem in ("passive_30hz", "pid_32hz")]
    serial = compare(paths, n_seeds=2, span_s=span, execution=Execution(workers=1))
    parallel = compare(paths, n_seeds=2, span_s=span, execution=Execution(workers=2))
    assert serial == parallel
    # the seed-0 payload RMS and its change against the baseline are those of verify()
    r0 = verify(paths[0], span_s=span, seed=0)
    r1 = verify(paths[0], span_s=span, seed=1)
    row = {r.design: r for r in serial}["passive_30hz"]
    assert row.payload_rms_g.mean == pytest.approx((r0.payload_rms_g + r1.payload_rms_g) / 2, rel=1e-12)
    change = [r.payload_change_vs_baseline_pct for r in (r0, r1)]
    assert row.payload_change_vs_baseline_pct.mean == pytest.approx(np.mean(change), rel=1e-12)
    assert row.payload_change_vs_baseline_pct.ci95 == pytest.approx(
        stats.t.ppf(0.975, 1) * np.std(change, ddof=1) / np.sqrt(2), rel=1e-9)
    # a passive design is its own passive twin
    assert row.payload_change_vs_passive_pct.mean == 0.0
    assert {r.design: r for r in serial}["pid_32hz"].verdict == "stable"


def test_a_comparisons_seeds_fly_in_batches_of_bounded_size_and_the_same_numbers(monkeypatch):
    from lvctrl.studies import _runs

    veh = lvctrl.load_vehicle()
    pid = [p for p in DESIGNS if Path(p).stem == "pid_32hz"]
    # 100 seeds of 0-90 s (36,000 holds each) on 2 workers: ceil(100 x 36,000 / (16 x 36,000)) = 7
    # batches of 14-15 consecutive seeds; a 10 s span fits 144 seeds a batch, so the 2 workers' 2
    whole = _runs.batches(pid[0], 100, (0.0, 90.0), veh, lateral=False, workers=2)
    assert [len(r.seeds) for r in whole] == [15, 15, 14, 14, 14, 14, 14]
    assert [s for r in whole for s in r.seeds] == list(range(100))
    assert len(_runs.batches(pid[0], 100, (0.0, 10.0), veh, lateral=False, workers=2)) == 2
    # each seed's numbers are the same whatever batch flies it: 5 seeds of 2 s (800 holds) in one
    # batch, then 2 seeds a batch (3 batches)
    kw = dict(n_seeds=5, span_s=(20.0, 22.0), lateral=False, execution=Execution(workers=1))
    one = compare(pid, **kw)
    monkeypatch.setattr(_runs, "BATCH_SEED_HOLDS", 2 * 800)
    assert [len(r.seeds) for r in _runs.batches(pid[0], 5, (20.0, 22.0), veh, lateral=False, workers=1)] == [2, 2, 1]
    assert compare(pid, **kw) == one


def test_a_sweeps_designs_fly_in_bounded_batches_each_design_its_own_seeds(monkeypatch):
    from lvctrl.studies import _runs

    veh = lvctrl.load_vehicle()
    path = {Path(p).stem: p for p in DESIGNS}
    passive, pid = lvctrl.load_design(path["passive_30hz"]), lvctrl.load_design(path["pid_32hz"])
    runs, span = [(pid, veh), (passive, veh), (pid, veh)], (20.0, 21.0)  # a design twice: two groups
    whole = _runs.fly_designs(runs, 3, span, execution=Execution(workers=1))
    # 3 seeds of 400 holds at 400 seed-holds a batch: 3 batches a design, the same flights in order
    monkeypatch.setattr(_runs, "BATCH_SEED_HOLDS", 400)
    split = _runs.fly_designs(runs, 3, span, execution=Execution(workers=2))
    assert [len(g) for g in whole] == [3, 3, 3] and split == whole
    assert whole[0] == whole[2] and whole[0] != whole[1]
    # and each is the seed's own flight: its payload RMS that of verify on that seed alone
    alone = verify(path["passive_30hz"], span_s=span, seed=2, lateral=False)
    assert whole[1][2]["payload_rms_g"] == pytest.approx(alone.payload_rms_g, rel=1e-12)


def test_compare_cli_csv_covers_every_design(tmp_path, capsys):
    out = tmp_path / "out.csv"
    assert main(["compare", str(ROOT / "designs" / "*.toml"), "--seeds", "2", "--span", "25:26",
                 "--csv", str(out), "--quiet"]) == 0
    with out.open() as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0].keys()) == csv_columns()
    assert {r["design"] for r in rows} == {Path(p).stem for p in DESIGNS}
    assert "mean ± 95 % interval" in capsys.readouterr().out
    assert main(["compare", str(ROOT / "designs" / "*.toml"), "--seeds", "1", "--span", "25:26",
                 "--markdown", "--quiet"]) == 0
    assert capsys.readouterr().out.count("| ") > 5


def test_a_comparison_carries_its_table_csv_frame_and_figure(tmp_path, capsys):
    # the list compare returns: its summary is the table the command prints, its CSV the
    # command's, its DataFrame the CSV's numbers, its figure written whole
    pytest.importorskip("pandas")
    designs = [str(ROOT / "designs" / "pid_32hz.toml"), str(ROOT / "designs" / "passive_30hz.toml")]
    rows = compare(designs, n_seeds=2, span_s=(25.0, 26.0), execution=Execution(workers=1))
    assert isinstance(rows, list) and [r.design for r in rows] == ["pid_32hz", "passive_30hz"]
    assert main(["compare", *designs, "--seeds", "2", "--span", "25:26", "--workers", "1", "--quiet",
                 "--csv", str(tmp_path / "cli.csv")]) == 0
    assert rows.summary() in capsys.readouterr().out
    rows.to_csv(tmp_path / "api.csv")
    assert (tmp_path / "api.csv").read_text() == (tmp_path / "cli.csv").read_text()
    frame = rows.to_pandas()
    assert list(frame.index) == ["pid_32hz", "passive_30hz"] and tuple(frame.columns) == csv_columns()[1:]
    assert frame.loc["pid_32hz", "payload_rms_g"] == rows[0].stats["payload_rms_g"].mean
    # a metric is an attribute (documented, no __getattr__): the row's Statistic
    assert rows[0].payload_rms_g is rows[0].stats["payload_rms_g"] and ComparisonRow.payload_rms_g.__doc__
    assert rows.plot(tmp_path / "c.png") == tmp_path / "c.png" and (tmp_path / "c.png").stat().st_size > 1000


def test_compare_bad_input(tmp_path, capsys):
    assert main(["compare", str(tmp_path / "*.toml")]) == 2
    assert "which matches no design file" in capsys.readouterr().err
    with pytest.raises(ValueError, match="n_seeds: got 0; allowed: an integer >= 1"):
        compare(DESIGNS[:1], n_seeds=0)
    with pytest.raises(ValueError, match="designs: got none; allowed: one or more design files"):
        compare([])


@pytest.mark.slow
def test_dask_local_cluster_gives_the_serial_results():
    distributed = pytest.importorskip("dask.distributed")
    span = (24.0, 26.0)
    paths = [p for p in DESIGNS if Path(p).stem == "passive_30hz"]
    serial = compare(paths, n_seeds=2, span_s=span, execution=Execution(workers=1))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        on_cluster = compare(paths, n_seeds=2, span_s=span, execution=Execution(scheduler=client))
    assert on_cluster == serial


@pytest.mark.slow
def test_unreachable_scheduler():
    pytest.importorskip("dask.distributed")
    with pytest.raises(ValueError, match=r"scheduler: got 'tcp://127.0.0.1:9', which does not answer"):
        compare(DESIGNS[:1], n_seeds=1, span_s=(25.0, 25.5), execution=Execution(scheduler="tcp://127.0.0.1:9"))


def test_sweeps_tables_and_figures(tmp_path):
    from lvctrl.studies._sweeps import frequency_grid as _freqs
    from lvctrl.studies._sweeps import sweep_hybrid, sweep_passive, sweep_sub

    span = (24.0, 26.0)
    p = sweep_passive(_freqs(28, 32, 2), (0.01, 0.02), span_s=span, execution=Execution(workers=1))
    assert [r["isolator_hz"] for r in p.rows] == [28.0, 30.0, 32.0] * 2
    # every point shares the baseline: its change is measured on the same noise
    base = {r["baseline_payload_rms_g"] for r in p.rows}
    assert len(base) == 1
    r0 = p.rows[1]
    assert r0["payload_change_vs_baseline_pct"] == pytest.approx(
        100 * (r0["payload_rms_g"] / r0["baseline_payload_rms_g"] - 1), rel=1e-12)
    h = sweep_hybrid("pid", [32.0], span_s=span, execution=Execution(workers=1))
    assert h.rows[0]["payload_change_vs_passive_pct"] < 0
    s = sweep_sub([40.0, 60.0], span_s=span, execution=Execution(workers=1))
    assert [r["sub_hz"] for r in s.rows] == [40.0, 60.0]
    for res, name in ((p, "p"), (h, "h"), (s, "s")):
        res.to_csv(tmp_path / f"{name}.csv")
        res.plot(tmp_path / f"{name}.png")
        assert (tmp_path / f"{name}.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow
def test_sweep_cli_and_bad_ranges(tmp_path, capsys):
    out = tmp_path / "sw"
    assert main(["sweep", "passive", "--from-hz", "29", "--to-hz", "31", "--step-hz", "1", "--span", "24:25",
                 "--out", str(out), "--quiet", "--workers", "1"]) == 0
    assert (out / "sweep_passive.csv").is_file() and (out / "sweep_passive.png").is_file()
    bad = tmp_path / "bad"
    assert main(["sweep", "passive", "--step-hz", "0", "--out", str(bad)]) == 2
    assert "--step-hz: got 0.0; allowed: a finite number > 0 Hz" in capsys.readouterr().err
    assert not bad.exists()  # no partial output
    assert main(["sweep", "passive", "--damping", "0.01,1.5", "--out", str(bad)]) == 2
    assert "--damping: got 1.5; allowed: [0, 1)" in capsys.readouterr().err
    assert main(["sweep", "hybrid", "--controller", "pid", "--scheduler", "tcp://127.0.0.1:9",
                 "--span", "24:25", "--from-hz", "30", "--to-hz", "30", "--out", str(bad)]) == 2
    assert "--scheduler: got 'tcp://127.0.0.1:9', which does not answer" in capsys.readouterr().err  # the flag's name
    assert not bad.exists()


@pytest.mark.slow
def test_reproduce_writes_every_claim(tmp_path):
    from lvctrl.studies._reproduce import reproduce

    path = reproduce(tmp_path, n_seeds=1, n_hybrid_seeds=1, execution=Execution(workers=2), span_s=(24.0, 27.0),
                     freqs_hz=[28.0, 32.0], ode45_window_s=(24.0, 25.0))
    text = path.read_text()
    for claim in ("best passive isolator frequency", "-87.5 %", "-83.7 %", "-9.8 %",
                  "PID about equal to PPF", "loaded more under hybrid", "near 60 Hz", "7 Hz line",
                  "damping 0.25-4 %", "70 Hz sub-component", "GN&C", "GFO"):
        assert claim in text, claim
    assert text.count("**agrees**") + text.count("**disagrees**") >= 12
    assert (tmp_path / "figures" / "passive_sweep_1pct.png").is_file()
    # the N-DoF section: the four vehicles' rows, the example's extra modes named
    assert "## More degrees of freedom" in text
    for v in ("| thesis (5 masses) |", "| Inert in three |", "| Craig-Bampton payload |",
              "| both (ndof_vehicle.toml) |"):
        assert v in text, v
    assert "deck" in text and "lv4" in text


def test_crossover_sweep_lies_above_the_isolator():
    from lvctrl.studies._sweeps import sweep_crossover

    r = sweep_crossover([30.0], span_s=(40.0, 60.0))
    # a passive isolator only attenuates above sqrt(2) f_n (SDOF transmissibility < 1)
    assert r.rows[0]["crossover_hz"] > np.sqrt(2) * 30.0


def test_lateral_sweep_softer_isolators_rock_lower_and_further(tmp_path, capsys):
    from lvctrl.sim._loops.lateral import isolator_floor
    from lvctrl.studies._sweeps import passive_sweep_design, sweep_lateral

    # the span holds the max-q gust (51 s), which a soft ring answers with a large rocking
    res = sweep_lateral([12.0, 30.0], n_seeds=1, span_s=(49.0, 53.0), execution=Execution(workers=1))
    rock = res.column("rocking_min_hz")
    # the floor check is the frozen modes' own, independently recomputed here
    for f, r in zip((12.0, 30.0), rock):
        assert r == pytest.approx(isolator_floor(passive_sweep_design(f, 0.01), (49.0, 53.0),
                                                 lvctrl.load_vehicle()).lateral_min_hz)
    assert rock[0] < 6.0 < rock[1]
    assert [row["floor_ok"] for row in res.rows] == [False, True]
    top = res.column("peak_payload_top_m")
    assert top[0] > top[1] > 0
    assert main(["sweep", "lateral", "--from-hz", "30", "--to-hz", "30", "--span", "24:25",
                 "--out", str(tmp_path), "--quiet", "--workers", "1"]) == 0
    assert (tmp_path / "sweep_lateral.png").is_file() and (tmp_path / "sweep_lateral.csv").is_file()


def _sweep(kind, rows):
    from lvctrl.studies._sweeps import SweepResult

    return SweepResult(kind, "isolator_hz", tuple(rows), 1, (0.0, 90.0))


def _studies(best_change_pct, mask_best_pct):
    """A synthetic chapter-3 result: passive sweeps whose best reduction is given."""
    from lvctrl.studies._reproduce import Studies

    def passive(best):
        return _sweep("passive", [
            {"isolator_hz": f, "payload_change_vs_baseline_pct": best + abs(f - 30.0),
             "sub_change_vs_baseline_pct": f - 30.0, "baseline_payload_rms_g": 1.0}
            for f in (25.0, 30.0, 35.0, 40.0)])

    hyb = {c: _sweep("hybrid", [{"payload_change_vs_passive_pct": v, "sub_change_vs_passive_pct": 1.0}
                                for v in (-10.0, -9.0)]) for c in ("pid", "ppf", "lqg")}
    lat = _sweep("lateral", [{"isolator_hz": f, "rocking_min_hz": 0.44 * f,
                              "peak_payload_top_m": 0.02 / f, "payload_lateral_rms_g": 0.1}
                             for f in (10.0, 20.0, 40.0)])
    return Studies(
        passive=passive(best_change_pct), passive_mask=passive(mask_best_pct),
        passive_mixed=passive(mask_best_pct),
        damping=_sweep("passive", [{"damping_ratio": z, "payload_change_vs_baseline_pct": -30.0 + z}
                                   for z in (0.01, 0.02)]),
        hybrid=hyb, sub=_sweep("sub", [{"sub_hz": 70.0, "sub_change_vs_baseline_pct": -5.0}]),
        lateral=lat, lateral_points={(r, f): (0.44 if r == "ring" else 0.04) * f
                                     for r in ("ring", "thesis") for f in (13.2, 25.0, 40.0, 200.0)},
        crossover=np.array([62.0, 64.0]), line7=0.8, line13=200.0, line7_ode45=0.7,
        ode45_window_s=(30.0, 50.0), n_seeds=1, n_hybrid_seeds=1, span_s=(0.0, 90.0), elapsed_s=1.0,
        gnc_floor_hz=6.0)


def test_reproduction_verdicts_follow_the_tolerances():
    # the verdicts are computed from the numbers and the tolerances (data), not written in
    from lvctrl.studies._reproduce import TOLERANCES, claims, render

    s = _studies(best_change_pct=-80.0, mask_best_pct=-60.0)
    rows = {c.claim: c for c in claims(s)}
    best = rows["payload RMS change at the best frequency"]
    # -80 % is within 10 points of the thesis's -87.5 %; -60 % is not
    assert best.agrees is True and best.agrees_mask is False
    assert rows["best passive isolator frequency"].agrees  # 30 Hz is the minimum built in
    assert rows["baseline/passive payload PSDs cross"].agrees  # 63 Hz, thesis near 60
    # hybrid -9.5 % on average: within the 5 points of -9.8 %
    assert rows["hybrid (PID) further change vs passive, average 25-40 Hz"].agrees
    assert rows["hybrid (LQG) further change vs passive, average 25-40 Hz"].agrees is None
    assert rows["an unexplained 7 Hz line in the baseline sub-component spectrogram"].agrees is False
    # a tighter tolerance flips the verdict: |-80 + 87.5| = 7.5 > 5
    tight = {c.claim: c for c in claims(s, {"reduction_points": 5.0})}
    assert tight["payload RMS change at the best frequency"].agrees is False
    assert TOLERANCES["reduction_points"] == 10.0
    text = render(s, claims(s))
    assert text.count("\n| ") == len(claims(s)) + 1  # one table row per claim, after the header


def test_a_run_metric_added_in_one_place_appears_everywhere(tmp_path):
    # one RUN_METRICS entry (register_metric) and nothing else: verify's result, JSON and
    # report, compare's rows, CSV and table, and the sweeps all carry it
    from lvctrl.sim._metrics.metrics import RUN_METRICS, RunMetric, register_metric
    from lvctrl.studies._sweeps import sweep_passive

    def sub_peak(rec, g0):  # the sub-component's peak relative acceleration over the samples, g
        return float(np.max(np.abs(rec["a_sub_m_s2"]))) / g0

    m = register_metric(RunMetric("sub_peak_g", "axial", sub_peak, "sub peak g", fmt=".3f", uses=("a_sub_m_s2",)))
    try:
        design = str(ROOT / "designs" / "pid_32hz.toml")
        runs = [verify(design, span_s=(20.0, 22.0), seed=s) for s in (0, 1)]
        r = runs[0]
        # the value is the flight's own: the peak of the recorded sub-component acceleration
        peak = r.metrics["sub_peak_g"]
        assert peak == pytest.approx(np.max(np.abs(r.records.accel_g["sub"])), rel=1e-12)
        assert r.summary()["sub_peak_g"] == peak
        assert f"sub peak g {peak:.3f}" in r.report()
        rows = compare([design], n_seeds=2, span_s=(20.0, 22.0), execution=Execution(workers=1), lateral=False)
        want = np.mean([x.metrics["sub_peak_g"] for x in runs])
        assert rows[0].stats["sub_peak_g"].mean == pytest.approx(want, rel=1e-12)
        rows.to_csv(tmp_path / "c.csv")
        with open(tmp_path / "c.csv") as fh:
            head = next(csv.reader(fh))
        assert "sub_peak_g" in head and "sub_peak_g_ci95" in head
        assert "sub peak g" in rows.summary()
        sweep = sweep_passive([30.0], (0.01,), n_seeds=1, span_s=(20.0, 22.0), execution=Execution(workers=1))
        assert sweep.rows[0]["sub_peak_g"] > 0 and "sub_peak_g" in sweep.table()
    finally:
        RUN_METRICS.remove(m)
    with pytest.raises(ValueError, match="metric.name: got 'payload_rms_g', which RUN_METRICS has"):
        register_metric(RunMetric("payload_rms_g", "axial", sub_peak))
