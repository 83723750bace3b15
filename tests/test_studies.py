"""The comparison table: statistics, pairing on the same noise, serial = parallel."""

import csv
import glob
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from lvctrl.cli import main
from lvctrl.studies import CSV_COLUMNS, Statistic, compare
from lvctrl.verify import verify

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
    serial = compare(paths, seeds=2, span_s=span, workers=1)
    parallel = compare(paths, seeds=2, span_s=span, workers=2)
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
    assert {r.design: r for r in serial}["pid_32hz"].frozen_stable_instants == "91/91"


def test_compare_cli_csv_covers_every_design(tmp_path, capsys):
    out = tmp_path / "out.csv"
    assert main(["compare", str(ROOT / "designs" / "*.toml"), "--seeds", "2", "--span", "25:26",
                 "--csv", str(out), "--quiet"]) == 0
    with out.open() as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0].keys()) == CSV_COLUMNS
    assert {r["design"] for r in rows} == {Path(p).stem for p in DESIGNS}
    assert "mean ± 95 % interval" in capsys.readouterr().out
    assert main(["compare", str(ROOT / "designs" / "*.toml"), "--seeds", "1", "--span", "25:26",
                 "--markdown", "--quiet"]) == 0
    assert capsys.readouterr().out.count("| ") > 5


def test_compare_bad_input(tmp_path, capsys):
    assert main(["compare", str(tmp_path / "*.toml")]) == 2
    assert "no design files matched" in capsys.readouterr().err
    with pytest.raises(ValueError, match="--seeds must be >= 1, got 0"):
        compare(DESIGNS[:1], seeds=0)
    with pytest.raises(ValueError, match="no design files matched"):
        compare([])
