"""What more degrees of freedom cost the verifier.

``lvctrl.verify`` of ``pid_32hz`` 0-90 s (design + baseline + flight) on the thesis vehicle
(N = 5, the peer) and on the thesis vehicle with its Inert broken into more masses
(:func:`lvctrl.model._variants.split_inert`: N = 10, 20, 50 coordinates, 2 (N - 1) plant states
on each axis), axial only and with the lateral (rocking) model on, as ``verify`` defaults to,
best of 5 on new seeds, each in two ways:

* **cold**: the kept edge transitions forgotten before each call (every flight computes its
  own matrix exponentials, as a new design or vehicle does);
* **warm**: a second seed of the same design and vehicle (the transitions kept).

Printed: the times, their ratio to N = 5 (target: the 20-DoF verify under 4x the 5-DoF one,
warm, lateral on) and the growth exponent p of ``time ~ N^p`` (least squares over N = 5 .. 50),
with the BLAS thread count (one: the matrices are small and dense); then the whole command,
``lvctrl verify designs/pid_32hz.toml`` on the thesis vehicle and ``--vehicle ndof`` (the
shipped 6-body example with its planar payload: 10 lateral coordinates), as a process.

    python benchmarks/bench_ndof.py
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_info, threadpool_limits

import lvctrl
from lvctrl.model._variants import split_inert
from lvctrl.sim._engine.edges import clear_edge_cache
from lvctrl.sim._engine.kernels import BACKEND

ROOT = Path(__file__).resolve().parents[1]
SIZES = (5, 10, 20, 50)


def timed(fn, seeds, cold: bool) -> float:
    out = np.inf
    for s in seeds:
        if cold:
            clear_edge_cache()
        t = time.perf_counter()
        fn(s)
        out = min(out, time.perf_counter() - t)
    return out


def table(design, lateral: bool) -> list:
    rows = []
    for n in SIZES:
        veh = lvctrl.load_vehicle() if n == 5 else split_inert(n=n - 4)
        lvctrl.verify(design, seed=999, vehicle=veh, lateral=lateral)  # the flight and plants built once

        def run(s, veh=veh):
            return lvctrl.verify(design, seed=s, vehicle=veh, lateral=lateral)

        cold = timed(run, range(100 + 10 * n, 105 + 10 * n), cold=True)
        run(5000 + n)  # keep this seed's transitions
        warm = timed(run, range(200 + 10 * n, 205 + 10 * n), cold=False)
        r = run(7)
        rows.append((n, veh.axial_layout.n_states, cold, warm, r.payload_rms_g))
    return rows


def report(rows: list, what: str) -> None:
    base_cold, base_warm = rows[0][2], rows[0][3]
    print(f"{what}:")
    print(f"{'N':>4} {'states':>6} {'cold s':>8} {'x N=5':>7} {'warm s':>8} {'x N=5':>7} {'payload g':>10}")
    for n, ns, c, w, p in rows:
        print(f"{n:4d} {ns:6d} {c:8.3f} {c / base_cold:7.2f} {w:8.3f} {w / base_warm:7.2f} {p:10.4f}")
    logn = np.log([r[0] for r in rows])
    for label, col in (("cold", 2), ("warm", 3)):
        p = np.polyfit(logn, np.log([r[col] for r in rows]), 1)[0]
        r20 = rows[SIZES.index(20)][col] / rows[0][col]
        print(f"{label}: time ~ N^{p:.2f} over N = 5 .. 50; 20-DoF / 5-DoF = {r20:.2f}x (target < 4x: "
              f"{'met' if r20 < 4 else 'NOT met'})")


def whole_process(*args: str) -> float:
    best = np.inf
    for _ in range(3):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", "from lvctrl._cli import main; raise SystemExit(main())", "verify",
                        str(ROOT / "designs" / "pid_32hz.toml"), *args], check=True, capture_output=True)
        best = min(best, time.perf_counter() - t)
    return best


def main():
    blas = ", ".join(f"{i['internal_api']} {i['num_threads']}" for i in threadpool_info()
                     if i["user_api"] == "blas")
    print(f"verify pid_32hz 0-90 s (design + baseline + flight), best of 5 new seeds; "
          f"BLAS threads: {blas}; recursion: {BACKEND}")
    design = lvctrl.load_design(ROOT / "designs" / "pid_32hz.toml")
    report(table(design, lateral=True), "lateral on (the default)")
    report(table(design, lateral=False), "axial only")
    thesis, ndof = whole_process(), whole_process("--vehicle", "ndof")
    print(f"whole process, lvctrl verify designs/pid_32hz.toml: thesis {thesis:.2f} s, --vehicle ndof "
          f"{ndof:.2f} s ({ndof / thesis:.2f}x)")


if __name__ == "__main__":
    with threadpool_limits(limits=1, user_api="blas"):
        main()
