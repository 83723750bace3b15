"""What a gain schedule and a large controller cost on the flight.

Warm ``lvctrl.verify`` 0-90 s (lateral off; design + baseline + flight, best of 5 on new
seeds, the kept edge transitions forgotten before each call, so that every design computes
its own as a controller given as ``controller=`` always does), in the same run:

  (a) the shipped scheduled designs (10 points 0-90 s, interpolated) against their fixed
      twins (``ppf_thesis_32hz``, ``lqg_32hz``): target at most 1.5x;
  (b) a 20-state controller against ``pid_32hz``'s (2 states): target at most 2x.  The
      20-state controller is pid_32hz's in series with a unit-gain 18-state low-pass
      (nine second-order sections at 300-700 Hz), as a python-control ``StateSpace``;

and the 20-state controller's payload RMS beside the PID's (it should be close: the
low-pass is far above the loop's band).  One BLAS thread (printed).

    python benchmarks/bench_schedule.py
"""

from __future__ import annotations

import time
from pathlib import Path

import control
import numpy as np
from threadpoolctl import threadpool_info, threadpool_limits

import lvctrl
from lvctrl.design._controllers import build_controller
from lvctrl.sim._engine.edges import clear_edge_cache
from lvctrl.sim._engine.kernels import BACKEND

ROOT = Path(__file__).resolve().parents[1]


def best(fn, seeds) -> float:
    out = np.inf
    for s in seeds:
        t = time.perf_counter()
        fn(s)
        out = min(out, time.perf_counter() - t)
    return out


def twenty_state():
    """pid_32hz's controller (lvctrl's u = +K y) in series with nine unit-gain low-passes."""
    k = build_controller(lvctrl.load_design(ROOT / "designs" / "pid_32hz.toml"))
    s = control.tf("s")
    lp = 1
    for f in np.linspace(300.0, 700.0, 9):
        w = 2 * np.pi * f
        lp = lp * w * w / (s * s + 2 * 0.7 * w * s + w * w)
    big = control.ss(control.series(k, control.ss(lp)))
    return control.ss(big.A, big.B, big.C, big.D, inputs=k.input_labels, outputs=k.output_labels)


def main():
    blas = ", ".join(f"{i['internal_api']} {i['num_threads']}" for i in threadpool_info()
                     if i["user_api"] == "blas")
    print(f"verify 0-90 s, lateral off, best of 5 on new seeds, transitions computed each call; BLAS threads: "
          f"{blas}; recursion: {BACKEND}")
    seeds = iter(range(100, 1000))

    def timed(design, **kw):
        lvctrl.verify(design, lateral=False, seed=next(seeds), **kw)  # warm: kernels loaded, flight cached

        def cold(s):
            clear_edge_cache()
            return lvctrl.verify(design, lateral=False, seed=s, **kw)

        return best(cold, [next(seeds) for _ in range(5)])

    for fixed_name in ("ppf_thesis_32hz", "lqg_32hz"):
        fixed = lvctrl.load_design(ROOT / "designs" / f"{fixed_name}.toml")
        sched = lvctrl.load_design(ROOT / "designs" / f"{fixed_name}_scheduled.toml")
        t_f, t_s = timed(fixed), timed(sched)
        print(f"(a) {sched.name:28s} {t_s:.3f} s   fixed twin {t_f:.3f} s   ratio {t_s / t_f:.2f}x  (target <= 1.5x)")
    pid = lvctrl.load_design(ROOT / "designs" / "pid_32hz.toml")
    k20 = twenty_state()
    t_pid = timed(pid)
    t_20 = timed(pid, controller=lvctrl.sim.Controllers(axial=k20, feedback="positive"))
    print(f"(b) {k20.nstates}-state controller {t_20:.3f} s   pid_32hz (2 states) {t_pid:.3f} s   "
          f"ratio {t_20 / t_pid:.2f}x  (target <= 2x)")
    a = lvctrl.verify(pid, lateral=False)
    b = lvctrl.verify(pid, lateral=False, controller=lvctrl.sim.Controllers(axial=k20, feedback="positive"))
    print(f"    payload RMS {b.payload_rms_g:.4f} g with the low-passes, {a.payload_rms_g:.4f} g without")


if __name__ == "__main__":
    with threadpool_limits(limits=1):
        main()
