"""The flights' times beside their arithmetic floor, in one run (issue 37).

Each figure the issue's acceptance names, measured here, beside the floor its arithmetic sets on
this machine: the multiply-adds the per-hold recursion does (counted from the kernel's loops and
the model's sizes below), divided by the rate a plain C loop of the same ``y[i] += c[i] * a``
products reaches here (the peer, compiled and timed in this run with the extension's flags,
``-O3 -ffp-contract=off -fno-wrapv -march=native``).  The floor is what the recursion alone would
cost if it ran at that rate; the ratio measured / floor is how far each figure is from it.

The recursion's register tiles beat that plain loop (each coefficient is read once for 8 seeds
and the sums never leave the registers), so a figure can come out below that floor.  A second
peer, compiled with it, has the recursion's own shape: a tile of 8 seeds' sums over 16 columns
held in registers, each row ``A + lam B`` formed there and used by every seed, a multiply then an
add (the bits forbid contracting them).  The "tiled" floor, the counted arithmetic at that rate,
is the nearest this machine comes to doing it at all; "x tiled" is how far each figure is from it.

Counted per 1/400 s hold, with ``n`` states, ``m`` held inputs, ``r`` records and ``c`` mean-square
factor columns (``MEAN_SQUARE_TERMS`` Legendre terms per integrated record) of the design's axial loop:

* per seed: the state update ``n (n + m)``, the records ``r (n + m)``, the unlimited force
  ``n + m``, the continuous-RMS products ``c (n + m)`` (their hold factors applied to the state
  and input) and ``c`` squares;
* per hold, shared by a batch: the block's interpolation of the transition, the record rows
  (two multiply-adds per element, a quadratic in the hold's place), the force row and the
  mean-square factors: ``n (n + m) + 2 r (n + m) + (n + m) + c (n + m)``.

The figures (medians, one BLAS thread, which it prints; the recursion's backend printed):

1. a warm verify of ``pid_32hz``, one new seed, 0-90 s, lateral off (target 20 ms): the design and its
   baseline flown, the flight, blocks and transitions kept from an earlier call;
2. the same on 8 new seeds batched, per seed-flight (target 8 ms): a seed-flight is one seed flown
   through the flight once, the unit the issue's floor counts ("3-3.5 ms per seed-flight batched",
   one flight's 1,400 multiply-adds per seed per hold), so 8 new seeds are 16 seed-flights, their
   designs' 8 and their baselines' 8 (the smaller loop: the figure is their mean); the time per
   seed, its two flights, is printed above it.  Both again on seeds seen before (their baselines
   kept for the session, as a designer's repeated verify finds them: the design's flight alone);
3. a design never flown: ``pid_32hz`` with ``kp`` changed, one seed, lateral off (target 40 ms),
   and ``lqg_32hz`` with ``w_stroke`` changed (target 60 ms);
4. ``lvctrl compare designs/pid_32hz.toml --seeds 100 --no-lateral`` as a whole process (target 2 s;
   its floor: 100 seed-flights and the baseline's 100), twice: in this environment as it is (which
   says whether it writes bytecode: one that sets ``PYTHONDONTWRITEBYTECODE`` compiles lvctrl's
   modules in every process), and with the bytecode kept, as Python's default does.

``python benchmarks/bench_tune.py`` times the fifth figure (400 candidates x 8 seeds, target 20 s).

    python benchmarks/bench_floor.py [--repeat 7]
"""

from __future__ import annotations

import argparse
import ctypes
import dataclasses
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from threadpoolctl import threadpool_info, threadpool_limits

import lvctrl
from lvctrl.design import shipped_design
from lvctrl.sim._engine.engine import Stepper
from lvctrl.sim._engine.hold import MEAN_SQUARE_TERMS
from lvctrl.sim._engine.kernels import BACKEND
from lvctrl.sim._engine.samples import span_flight
from lvctrl.sim._metrics.metrics import integrated_records
from lvctrl.sim._verification.flying import axial_model

ROOT = Path(__file__).resolve().parents[1]
SPAN = (0.0, 90.0)
HOLDS = 36_000  # 0-90 s at 1/400 s

C_LOOP = r"""
void madd(int reps, int len, double *y, const double *c, double a) {
    for (int k = 0; k < reps; ++k)
        for (int i = 0; i < len; ++i)
            y[i] += c[i] * a;
}

/* the second peer: the recursion's own shape, a tile of 8 seeds' sums over 16 columns held in
 * registers, each row of W = A + lam B formed there (8 columns a vector) and used by every seed */
typedef double v8d __attribute__((vector_size(64), aligned(8)));
void tiled(int reps, int nk, const double *a, const double *b, const double *v, double *acc, double lam) {
    for (int r = 0; r < reps; ++r) {
        v8d s[8][2];
        for (int i = 0; i < 8; ++i) s[i][0] = s[i][1] = (v8d){0, 0, 0, 0, 0, 0, 0, 0};
        for (int k = 0; k < nk; ++k) {
            const v8d *A = (const v8d *)(a + 16 * k), *B = (const v8d *)(b + 16 * k);
            v8d w0 = A[0] + lam * B[0], w1 = A[1] + lam * B[1];
            for (int i = 0; i < 8; ++i) {
                double x = v[i * nk + k];
                s[i][0] += x * w0;
                s[i][1] += x * w1;
            }
        }
        for (int i = 0; i < 8; ++i) ((v8d *)(acc + 16 * i))[0] = s[i][0], ((v8d *)(acc + 16 * i))[1] = s[i][1];
        __asm__ volatile("" ::: "memory");  /* read again: no rep is skipped */
    }
}
"""


def c_rates() -> tuple[float, float] | None:
    """Multiply-adds per second of the plain C loop (vectors of 32, the recursion's row
    lengths) and of the register-tiled one (8 seeds x 16 columns over 24 rows, W's formation
    counted too: one multiply-add an element), or None without a C compiler."""
    cc = shutil.which(os.environ.get("CC", "cc")) or shutil.which("gcc")
    if cc is None:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        src, lib = Path(tmp) / "madd.c", Path(tmp) / "madd.so"
        src.write_text(C_LOOP)
        flags = ["-O3", "-ffp-contract=off", "-fno-wrapv", "-march=native", "-shared", "-fPIC"]
        if subprocess.run([cc, *flags, str(src), "-o", str(lib)], capture_output=True).returncode:
            flags.remove("-march=native")
            subprocess.run([cc, *flags, str(src), "-o", str(lib)], check=True, capture_output=True)
        so = ctypes.CDLL(str(lib))
        so.madd.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_double]
        import numpy as np

        length, reps = 32, 2_000_000
        y, c = np.zeros(length), np.full(length, 1e-9)
        best = min(_timed(lambda: so.madd(reps, length, y.ctypes.data, c.ctypes.data, 0.5)) for _ in range(5))
        so.tiled.argtypes = [ctypes.c_int, ctypes.c_int] + [ctypes.c_void_p] * 4 + [ctypes.c_double]
        nk, reps_t = 24, 400_000
        a, b, v, acc = np.full((nk, 16), 1e-3), np.full((nk, 16), 1e-4), np.full((8, nk), 0.5), np.zeros((8, 16))
        best_t = min(_timed(lambda: so.tiled(reps_t, nk, a.ctypes.data, b.ctypes.data, v.ctypes.data,
                                             acc.ctypes.data, 0.3)) for _ in range(5))
        return reps * length / best, reps_t * nk * (8 * 16 + 16) / best_t


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def counted_madds(design_name: str) -> tuple[int, int, dict]:
    """(per seed per hold, shared per hold, the sizes) of the design's axial loop."""
    design = shipped_design(design_name)
    veh = lvctrl.load_vehicle()
    model = axial_model(design, veh)
    flight, samples = span_flight(veh, 0, 400)
    stepper = Stepper(model, flight, 0.0, 400, samples=samples, saturation=design.actuator.limit_n is not None,
                      mean_squares=integrated_records("axial", model.record_names))
    # c: the mean-square factors' columns, G Legendre terms for each integrated record
    n, m, r, c = model.n, stepper.extra.shape[1] + 2, len(stepper.names), len(stepper.ms_names) * MEAN_SQUARE_TERMS
    per_seed = n * (n + m) + r * (n + m) + (n + m) + c * (n + m) + c
    shared = n * (n + m) + 2 * r * (n + m) + (n + m) + c * (n + m)
    return per_seed, shared, {"n": n, "m": m, "r": r, "c": c}


def median_of(fn, repeat: int) -> float:
    return statistics.median(_timed(fn) for _ in range(repeat))


def never_flown(name: str, field: str, repeat: int) -> float:
    """The median time of a verify of ``name`` with ``field`` of its controller changed anew
    each time (nothing of its loop cached; the flight and the baseline on seed 0 are, as in a
    tune, so its floor is one flight's)."""
    base = shipped_design(name)
    lvctrl.verify(base, span_s=SPAN, lateral=False)  # the flight, the blocks and the baseline
    times = []
    for i in range(repeat):
        spec = dataclasses.replace(base.controller, **{field: getattr(base.controller, field) * (1.0 + 1e-3 * (i + 1))})
        d = dataclasses.replace(base, controller=spec, name=f"{name}_nf{i}")
        times.append(_timed(lambda d=d: lvctrl.verify(d, span_s=SPAN, lateral=False)))
    return statistics.median(times)


#: how this environment's own processes treat bytecode (the first whole-process figure's)
BYTECODE_HERE = ("no bytecode written" if os.environ.get("PYTHONDONTWRITEBYTECODE") else "bytecode as Python does")


def whole_process(cmd: list) -> tuple[float, float]:
    """Median times of ``cmd`` as a whole process (3 runs after one that fills the flight cache):
    in this environment as it is, and with its bytecode kept as Python's default does (a
    ``PYTHONPYCACHEPREFIX`` of its own, filled by a first run).  An environment that sets
    ``PYTHONDONTWRITEBYTECODE`` compiles every module of lvctrl from source in each process
    (about 0.25 s); a user's installed package has its bytecode cached."""
    run = lambda env=None: subprocess.run(cmd, cwd=ROOT, capture_output=True, check=True, env=env)  # noqa: E731
    run()  # the flight cache filled
    here = median_of(run, 3)
    with tempfile.TemporaryDirectory() as prefix:
        env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        env["PYTHONPYCACHEPREFIX"] = prefix
        run(env)  # every module's bytecode written under the prefix
        kept = median_of(lambda: run(env), 3)
    return here, kept


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    rates = c_rates()
    rate, tiled = (None, None) if rates is None else rates
    with threadpool_limits(limits=1):
        blas = sorted({i["num_threads"] for i in threadpool_info()})
        per_seed, shared, sizes = counted_madds("pid_32hz")
        pid = ROOT / "designs" / "pid_32hz.toml"
        lvctrl.verify(pid, span_s=SPAN, lateral=False)  # warm: the flight, the blocks, the transitions
        # each call on new seeds: the design and its baseline flown (a seed seen before would find
        # its baseline kept for the session)
        seeds = iter(range(1, 10_000))
        one = median_of(lambda: lvctrl.verify(pid, span_s=SPAN, lateral=False, seed=next(seeds)), args.repeat)
        eight = median_of(lambda: lvctrl.verify(pid, span_s=SPAN, lateral=False,
                                                seeds=[next(seeds) for _ in range(8)]), max(3, args.repeat // 2))
        # the same on seeds seen before: their baselines kept for the session, the design flown
        seen = median_of(lambda: lvctrl.verify(pid, span_s=SPAN, lateral=False, seed=0), args.repeat)
        seen8 = median_of(lambda: lvctrl.verify(pid, span_s=SPAN, lateral=False, seeds=list(range(8))),
                          max(3, args.repeat // 2)) / 8
        pid_nf = never_flown("pid_32hz", "kp", args.repeat)
        lqg_nf = never_flown("lqg_32hz", "w_stroke", args.repeat)
    cmd = [str(Path(sys.executable).with_name("lvctrl")), "compare", "designs/pid_32hz.toml", "--seeds", "100",
           "--no-lateral"]
    if not Path(cmd[0]).exists():
        cmd[0] = "lvctrl"
    whole, whole_cached = whole_process(cmd)

    print(f"recursion: {BACKEND}; BLAS threads: {blas}; the axial loop of pid_32hz: {sizes}")
    print(f"counted: {per_seed} multiply-adds per seed per hold, {shared} per hold shared by a batch")
    if rate is None:
        print("no C compiler here: the floor is not measured")
    else:
        print(f"the peer, a plain C loop of y[i] += c[i] * a: {rate / 1e9:.2f} G multiply-adds/s; "
              f"the recursion's own shape, 8 seeds x 16 columns in registers: {tiled / 1e9:.2f} G/s")

    def floor(seeds: int, at=None) -> float:
        at = rate if at is None else at
        return float("nan") if at is None else HOLDS * (seeds * per_seed + shared) / at

    rows = [("warm verify, 1 new seed (design + baseline)", one, 2, 1, 0.020),
            ("warm verify, 8 new seeds, per seed (2 flights)", eight / 8, 2 / 8, 8, None),
            ("warm verify, 8 new seeds, per seed-flight (of 16)", eight / 16, 1 / 8, 8, 0.008),
            ("warm verify, 1 seed seen (baseline kept)", seen, 1, 1, 0.020),
            ("warm verify, 8 seeds seen, per seed-flight", seen8, 1 / 8, 8, 0.008),
            ("never flown, pid_32hz kp changed", pid_nf, 1, 1, 0.040),
            ("never flown, lqg_32hz w_stroke changed", lqg_nf, 1, 1, 0.060),
            (f"lvctrl compare --seeds 100 (whole, {BYTECODE_HERE})", whole, 2, 100, 2.0),
            ("lvctrl compare --seeds 100 (whole, bytecode kept)", whole_cached, 2, 100, 2.0)]
    print(f"{'figure':52s} {'measured':>10s} {'floor':>10s} {'x floor':>8s} {'tiled':>10s} {'x tiled':>8s} "
          f"{'target':>8s}")
    for name, t, flights, seeds, target in rows:
        f, ft = flights * floor(seeds), flights * floor(seeds, tiled)
        goal = "       -" if target is None else f"{1e3 * target:6.0f}ms{'  met' if t <= target else ''}"
        print(f"{name:52s} {1e3 * t:8.1f}ms {1e3 * f:8.2f}ms {t / f:8.1f} {1e3 * ft:8.2f}ms {t / ft:8.1f} {goal}")
    print("# floor: the counted multiply-adds at the plain loop's rate (the issue's); tiled: at the register-"
          "tiled loop's, the most these products (multiply then add, no contraction) reach here")


if __name__ == "__main__":
    main()
