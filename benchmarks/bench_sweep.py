"""The 16-frequency passive sweep (25-40 Hz) plus its baseline, 0-90 s, seed 0: parallel vs serial.

Target: under 30 s on a 2-core machine.  Prints both times and the speed-up.

    python benchmarks/bench_sweep.py
"""

import os
import time

import numpy as np

from lvctrl.studies._runs import Execution
from lvctrl.studies._sweeps import sweep_passive


def main():
    freqs = np.arange(25.0, 40.5, 1.0)
    t0 = time.perf_counter()
    serial = sweep_passive(freqs, execution=Execution(workers=1))
    t_serial = time.perf_counter() - t0
    t0 = time.perf_counter()
    parallel = sweep_passive(freqs)
    t_parallel = time.perf_counter() - t0
    same = repr(serial.rows) == repr(parallel.rows)  # NaN-safe: one seed has no interval
    print(f"passive sweep, {len(freqs)} frequencies + baseline, 0-90 s, seed 0")
    print(f"serial:                 {t_serial:6.2f} s")
    print(f"parallel ({os.cpu_count()} cores):    {t_parallel:6.2f} s   speed-up {t_serial / t_parallel:.2f}x")
    print(f"identical results: {same}")


if __name__ == "__main__":
    main()
