"""Many flights of one design: the batched path against one verify per seed.

Peers, in the same run on the same seeds 0..N-1 (0-90 s, pid_32hz, lateral off):
  (a) N separate ``lvctrl.verify`` calls (each flies the design and its baseline on its
      seed, a seed not flown before; the flight and its samples are shared, as in a
      session; the better of two passes),
  (b) the batched path ``lvctrl.studies._runs``: each design's seeds flown together
      through one set of transitions (``lvctrl.sim._engine.engine.simulate_many``), the design
      and its baseline, split over the workers (best of 3, and the first call);
  (c) ``lvctrl.verify(design, seeds=range(N))`` in this one process (full results);
and a floor: a bare compiled loop of the same number of 20-state matrix-vector products
(one per hold, numba, no allocation).  One BLAS thread throughout (printed).

    python benchmarks/bench_batch.py [--seeds 100] [--workers 2]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_info, threadpool_limits

import lvctrl
from lvctrl.sim._engine.kernels import BACKEND
from lvctrl.sim._verification.verify import baseline_design
from lvctrl.studies._runs import Execution, batches, execute, flatten

ROOT = Path(__file__).resolve().parents[1]


def bare_loop_s(holds: int, n: int = 20, repeat: int = 5) -> float:
    """Best time of ``holds`` products ``z <- Phi z + g`` (n states), compiled."""
    from numba import njit

    @njit(cache=False)
    def loop(phi, g, z, holds):
        for _ in range(holds):
            y = np.zeros_like(z)
            for i in range(z.size):
                acc = g[i]
                for k in range(z.size):
                    acc += phi[i, k] * z[k]
                y[i] = acc
            z[:] = y
        return z

    rng = np.random.default_rng(0)
    phi, g, z = 0.1 * rng.standard_normal((n, n)), rng.standard_normal(n), np.zeros(n)
    loop(phi, g, z, 10)
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        loop(phi, g, z, holds)
        best = min(best, time.perf_counter() - t)
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    design = lvctrl.load_design(ROOT / "designs" / "pid_32hz.toml")
    veh = lvctrl.load_vehicle()
    span = (0.0, 90.0)
    blas = ", ".join(f"{i['internal_api']} {i['num_threads']}" for i in threadpool_info()
                     if i["user_api"] == "blas")
    print(f"{args.seeds} flights of {design.name}, 0-90 s, lateral off; BLAS threads: {blas}; "
          f"recursion: {BACKEND}")
    lvctrl.verify(design, span_s=span, seed=0, lateral=False)  # kernels loaded, flight cached
    t_sep = np.inf
    for rep in range(2):  # the better of two passes over new seeds (this machine is shared)
        t = time.perf_counter()
        separate = [lvctrl.verify(design, span_s=span, seed=s + 1000 * rep, lateral=False)
                    for s in range(args.seeds)]
        t_sep = min(t_sep, time.perf_counter() - t)
    separate = [lvctrl.verify(design, span_s=span, seed=s, lateral=False) for s in range(args.seeds)]
    print(f"(a) {args.seeds} separate verifies (design + baseline):       {t_sep:7.2f} s   (best of 2 passes)")
    for label, designs in (("design only", [design]), ("design + baseline", [design, baseline_design(veh)])):
        tasks = [r for d in designs for r in batches(d, args.seeds, span, veh, lateral=False, workers=args.workers)]
        times = []
        for _ in range(3):  # fresh worker processes each time; the first call in a session is slower
            t = time.perf_counter()
            rows = flatten(tasks, execute(tasks, Execution(workers=args.workers)))
            times.append(time.perf_counter() - t)
        t_b = min(times)
        print(f"(b) batched, {label:18s} on {args.workers} workers:        {t_b:7.2f} s   "
              f"(a)/(b) = {t_sep / t_b:5.1f}x   (first call {times[0]:.2f} s, {t_sep / times[0]:.1f}x)")
    t = time.perf_counter()
    together = lvctrl.verify(design, span_s=span, seeds=range(args.seeds), lateral=False)
    t_c = time.perf_counter() - t
    print(f"(c) verify(seeds=range({args.seeds})), one process:          {t_c:7.2f} s   "
          f"(a)/(c) = {t_sep / t_c:5.1f}x")
    assert all(a.payload_rms_g == b.payload_rms_g for a, b in zip(together, separate))
    mine = {s: r for task, s, r in rows if task.design is design}
    same = max(abs(mine[s]["payload_rms_g"] - separate[s].payload_rms_g) for s in range(args.seeds))
    print(f"largest payload RMS difference batched vs separate: {same:.1e} g")
    floor = bare_loop_s(36000)
    one = min(_time(lambda: lvctrl.verify(design, span_s=span, seed=0, lateral=False)) for _ in range(3))
    print(f"floor: 36000 compiled 20-state products {1e3 * floor:.2f} ms; a warm verify "
          f"{1e3 * one:.1f} ms = {one / floor:.0f}x the floor")


def _time(fn) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


if __name__ == "__main__":
    with threadpool_limits(limits=1):
        main()
