"""Speed and accuracy of the lateral (rocking) flight simulation against solve_ivp.

Peers, measured in the same run on the same noise (seed 0) and gust:
  (a) scipy.integrate.solve_ivp RK45 at the thesis's ode45 tolerances (rtol 1e-3, atol 1e-6),
  (b) solve_ivp DOP853 at rtol 1e-9 (the tight reference),
both through lvctrl.sim._verification.reference.reference_simulation of the same LateralModel
(one solve_ivp per 1/400 s hold, the
direct form with the coefficients varying within each hold).  lvctrl's time is the best of
three; each peer runs once.

    python benchmarks/bench_lateral.py [--design designs/pid_32hz_rocking.toml] [--span 0:90]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import lvctrl
from lvctrl.flight._integrate import fly
from lvctrl.sim._engine.samples import flight_samples
from lvctrl.sim._engine.samples import noise_draws as _draws
from lvctrl.sim._loops.lateral import LateralModel, design_gust
from lvctrl.sim._verification.flying import simulate_design
from lvctrl.sim._verification.reference import reference_simulation

ROOT = Path(__file__).resolve().parents[1]
KEYS = ("payload_top_m", "rocking_rad", "ay_payload_m_s2")


def rms(x):
    return float(np.sqrt(np.mean(x**2)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--design", default=str(ROOT / "designs" / "pid_32hz_rocking.toml"))
    ap.add_argument("--span", default="0:90")
    args = ap.parse_args()
    t0, t1 = (float(v) for v in args.span.split(":"))
    design = lvctrl.load_design(args.design)
    veh = lvctrl.load_vehicle()
    k0, k1 = int(round(t0 * 400)), int(round(t1 * 400))
    draws = _draws(k0, k1, 0, None)
    flight = fly(t_end=t1 + 0.0025)
    samples = flight_samples(flight, t0, draws.shape[0])
    gust = design_gust(design, veh)
    times = []
    for _ in range(3):
        t = time.perf_counter()
        rec = simulate_design(design, flight, draws, t0, samples=samples, gust=gust, axis="lateral")
        times.append(time.perf_counter() - t)
    t_lv = min(times)
    print(f"design {design.name}, span {t0:g}-{t1:g} s ({draws.shape[0]} holds), seed 0, gust "
          f"{gust.force_n:g} N at {gust.t_start_s:g} s for {1e3 * gust.duration_s:.1f} ms")
    print(f"lvctrl lateral simulation:              {t_lv:8.3f} s ({rec.n_blocks} blocks)")
    t = time.perf_counter()
    model = LateralModel(design, veh, gust=gust)
    ref_a = reference_simulation(model, flight, draws, t0, method="RK45", rtol=1e-3, atol=1e-6)
    t_a = time.perf_counter() - t
    print(f"(a) solve_ivp RK45 rtol 1e-3 atol 1e-6:  {t_a:8.1f} s")
    t = time.perf_counter()
    ref_b = reference_simulation(model, flight, draws, t0, rtol=1e-9)
    t_b = time.perf_counter() - t
    print(f"(b) solve_ivp DOP853 rtol 1e-9:          {t_b:8.1f} s")
    print(f"\nratios (peer time / lvctrl time): (a) {t_a / t_lv:6.0f}x   (b) {t_b / t_lv:6.0f}x")
    print("\naccuracy against (b): RMS difference, worst sample / peak")
    for name, r in (("lvctrl", rec), ("(a) RK45 thesis tolerances", ref_a)):
        for key in KEYS:
            a, b = r[key], ref_b[key]
            print(f"  {name:28s} {key:16s} RMS {100 * (rms(a) / rms(b) - 1):+9.5f} %   worst "
                  f"{100 * np.max(np.abs(a - b)) / np.max(np.abs(b)):9.5f} %")
    top = rec["payload_top_m"]
    print(f"\npeak payload-top displacement {1e3 * np.max(np.abs(top)):.3f} mm "
          f"(envelope {1e3 * veh.lateral.envelope_m:.1f} mm)")


if __name__ == "__main__":
    main()
