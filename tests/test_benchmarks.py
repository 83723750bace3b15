"""The benchmarks run: each quick one flown small, its own check read back.

Two benchmarks raised TypeError for several stops (issue 37's last stop found them): they call
the library's internals, whose signatures moved, and nothing ran them.  These run the ones
that take seconds at a small size; the timings are not looked at (benchmarks, not tests), the
numbers they check are.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import lvctrl

ROOT = Path(__file__).resolve().parents[1]


def _run(*args: str) -> str:
    proc = subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True, timeout=600,
                          env={**os.environ, "OMP_NUM_THREADS": "1"})
    assert proc.returncode == 0, proc.stderr[-2000:]
    return proc.stdout


@pytest.mark.slow
def test_bench_batch_runs_and_its_batched_flights_are_the_separate_ones():
    # 2 seeds on one worker: the batched design's payload RMS equals each separate verify's
    # exactly (the benchmark prints the largest difference)
    out = _run("benchmarks/bench_batch.py", "--seeds", "2", "--workers", "1")
    assert "largest payload RMS difference batched vs separate: 0.0e+00 g" in out, out


@pytest.mark.slow
def test_bench_schedule_runs_and_flies_pid_32hz_as_verify_does():
    # its last line: the 20-state controller's payload RMS, then pid_32hz's own, which must be
    # verify's of pid_32hz on seed 0, 0-90 s, lateral off (computed here, in this process)
    out = _run("benchmarks/bench_schedule.py")
    m = re.search(r"payload RMS (\d+\.\d{4}) g with the low-passes, (\d+\.\d{4}) g without", out)
    assert m, out
    own = lvctrl.verify(ROOT / "designs" / "pid_32hz.toml", lateral=False).payload_rms_g
    assert m.group(2) == f"{own:.4f}"
    assert m.group(1) != m.group(2)  # the low-passes change the payload (0.3879 against 0.3884 g)


@pytest.mark.slow
def test_bench_sweep_runs_and_its_parallel_sweep_is_the_serial_one():
    # the passive sweep on 2 workers against one: the benchmark compares every row
    out = _run("benchmarks/bench_sweep.py")
    assert "identical results: True" in out, out
