"""Continuous-time RMS over the whole flight against a tight solve_ivp reference.

For the hard mount (baseline) and the passive 30 Hz isolator, 0-90 s, seed 0: lvctrl's RMS
with 8 points per hold (each hold's mean square by Romberg's rule, ``points_per_hold=8``)
and over its mid-hold samples (the default), against ``lvctrl.sim.reference`` (one
``solve_ivp`` DOP853 per hold, rtol 1e-10) whose every hold's mean square is taken by
10-point Gauss-Legendre on its dense output; the times of both, one BLAS thread.

    python benchmarks/bench_continuous.py [--span 0:90]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

import lvctrl
from lvctrl.sim.axial import AxialModel
from lvctrl.sim.engine import noise_draws, simulate_many, span_flight
from lvctrl.sim.reference import reference_simulation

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
        t = time.perf_counter()
        fine = simulate_many(model, flight, draws[None], t0, samples=samples, points_per_hold=8)[0]
        t_fine = time.perf_counter() - t
        mid = simulate_many(model, flight, draws[None], t0, samples=samples)[0]
        t = time.perf_counter()
        ref = reference_simulation(model, flight, draws, t0, gauss_points=10)
        t_ref = time.perf_counter() - t
        print(f"{name}: lvctrl 8 points per hold {t_fine:.2f} s, reference {t_ref:.0f} s")
        for c in ("a_payload_m_s2", "a_sub_m_s2"):
            r_ref = np.sqrt(ref.mean_square(c)) / veh.earth.g0_m_s2
            d_fine = np.sqrt(fine.mean_square(c) / ref.mean_square(c)) - 1
            d_mid = np.sqrt(mid.mean_square(c) / ref.mean_square(c)) - 1
            print(f"  {c:16s} continuous {r_ref:.5f} g; lvctrl continuous {100 * d_fine:+.4f} %, "
                  f"mid-hold samples {100 * d_mid:+.4f} %")


if __name__ == "__main__":
    with threadpool_limits(limits=1):
        main()
