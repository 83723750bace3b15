"""Continuous-time RMS over the whole flight against a tight solve_ivp reference.

For the hard mount (baseline) and the passive 30 Hz isolator, 0-90 s, seed 0: lvctrl's RMS
as verify reports it (each hold's mean square integrated exactly, the default), by
Romberg's rule on 8 points per hold (``EngineOptions(points_per_hold=8)``) and over the mid-hold samples
alone (no integral: the thesis's ``rmsg``), against ``lvctrl.sim._verification.reference`` (one
``solve_ivp`` DOP853 per hold, rtol 1e-10) whose every hold's mean square is taken by
10-point Gauss-Legendre on its dense output; the times, one BLAS thread.

    python benchmarks/bench_continuous.py [--span 0:90]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

import lvctrl
from lvctrl.sim._engine.engine import simulate_many
from lvctrl.sim._engine.options import EngineOptions
from lvctrl.sim._engine.samples import noise_draws, span_flight
from lvctrl.sim._loops.axial import AxialModel
from lvctrl.sim._verification.reference import reference_simulation

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--span", default="0:90")
    t0, t1 = (float(v) for v in ap.parse_args().span.split(":"))
    veh = lvctrl.load_vehicle()
    k0, k1 = int(round(t0 * 400)), int(round(t1 * 400))
    flight, samples = span_flight(veh, k0, k1)
    draws = noise_draws(k0, k1, 0, None)
    print(f"span {t0:g}-{t1:g} s, seed 0; one BLAS thread")
    for name in ("baseline", "passive_30hz"):
        model = AxialModel(lvctrl.load_design(ROOT / "designs" / f"{name}.toml"), veh)
        names = ("a_payload_m_s2", "a_sub_m_s2")

        def run(model=model, **kw):
            t = time.perf_counter()
            rec = simulate_many(model, flight, draws[None], t0, samples=samples, **kw)[0]
            return rec, time.perf_counter() - t

        run(mean_squares=names)  # warm
        exact, t_exact = run(mean_squares=names)
        fine, t_fine = run(engine=EngineOptions(points_per_hold=8))
        mid, t_mid = run()
        t = time.perf_counter()
        ref = reference_simulation(model, flight, draws, t0, gauss_points=10)
        t_ref = time.perf_counter() - t
        print(f"{name}: lvctrl exact hold integrals {t_exact:.3f} s, 8 points per hold {t_fine:.3f} s, "
              f"mid-hold samples only {t_mid:.3f} s; reference {t_ref:.0f} s")
        for c in names:
            r_ref = np.sqrt(ref.mean_square(c)) / veh.earth.g0_m_s2
            d = [100 * (np.sqrt(r.mean_square(c) / ref.mean_square(c)) - 1) for r in (exact, fine, mid)]
            print(f"  {c:16s} continuous {r_ref:.5f} g; lvctrl exact {d[0]:+.4f} %, Romberg 8 points "
                  f"{d[1]:+.4f} %, mid-hold samples {d[2]:+.4f} %")


if __name__ == "__main__":
    with threadpool_limits(limits=1):
        main()
