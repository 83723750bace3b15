"""Speed and accuracy of one 90 s verification against solve_ivp of the same equations.

Peers, measured in the same run on the same noise (seed 0):
  (a) scipy.integrate.solve_ivp RK45 at the thesis's ode45 tolerances (rtol 1e-3, atol 1e-6),
  (b) solve_ivp DOP853 at rtol 1e-10 (the tight reference),
both through lvctrl.sim._verification.reference (one solve_ivp per 1/400 s hold, the held noise being a step
at every sample; coefficients interpolated within each hold). lvctrl's in-process timings
are the best of three warm calls (the first call made); each peer runs once.  It also
times the command a user types, `lvctrl verify designs/pid_32hz.toml` (lateral on, as by
default), as a whole process: median of five, on a quiet machine and with a CPU-bound
process running beside it (the ratio of the two printed), the console script next to this
Python (what a virtualenv's `lvctrl` is; a pyenv shim on PATH adds its own ~0.1 s), after
one run that fills the flight cache; beside it, a bare `python -c pass` for scale.
Everything runs with one BLAS thread (threadpoolctl; the matrices are at most 30 x 30),
which it prints, and it prints which recursion runs (C, numba or Python).

    python benchmarks/bench_verify.py [--design designs/pid_32hz.toml] [--span 0:90]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_info, threadpool_limits

import lvctrl
from lvctrl.flight._integrate import fly
from lvctrl.sim._engine.edges import clear_edge_cache
from lvctrl.sim._engine.kernels import BACKEND
from lvctrl.sim._engine.samples import flight_samples
from lvctrl.sim._engine.samples import noise_draws as _draws
from lvctrl.sim._metrics.metrics import band_average, psd, rmsg, third_octave_bands
from lvctrl.sim._verification.flying import simulate_design
from lvctrl.sim._verification.reference import reference_simulation
from lvctrl.sim._verification.verify import verify

ROOT = Path(__file__).resolve().parents[1]


def best_of(fn, repeat=3):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def compare(rec, ref):
    bands = third_octave_bands(12.0, 180.0)
    out = {}
    for c in ("a_payload_m_s2", "a_sub_m_s2"):
        f, p = psd(rec[c], 400.0, 1024)
        _, p_ref = psd(ref[c], 400.0, 1024)
        out[c] = (rmsg(rec[c]) / rmsg(ref[c]) - 1.0,
                  float(np.nanmax(np.abs(band_average(f, p, bands) / band_average(f, p_ref, bands) - 1))))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--design", default=str(ROOT / "designs" / "pid_32hz.toml"))
    ap.add_argument("--span", default="0:90")
    args = ap.parse_args()
    t0, t1 = (float(v) for v in args.span.split(":"))
    design = lvctrl.load_design(args.design)
    k0, k1 = int(round(t0 * 400)), int(round(t1 * 400))
    draws = _draws(k0, k1, 0, None)
    flight = fly(t_end=t1 + 0.0025)

    # the axial verification the peers integrate; the lateral model has its own benchmark
    # (bench_lateral.py), and verify with it (the default) is timed too
    verify(design, span_s=(t0, t1))  # the first call: kernels loaded, caches filled
    t_verify, result = best_of(lambda: verify(design, span_s=(t0, t1), lateral=False))
    t_verify_lat, _ = best_of(lambda: verify(design, span_s=(t0, t1)))
    # on a seed not flown before the baseline and the lateral run are flown too (their and the
    # design's transitions kept from the first call); and a design not flown before in the
    # session: every transition computed as well (the kept ones forgotten first)
    t_new_seed = min(best_of(lambda s=s: verify(design, span_s=(t0, t1), seed=s), repeat=1)[0]
                     for s in (101, 102, 103))
    t_new_seed_ax = min(best_of(lambda s=s: verify(design, span_s=(t0, t1), seed=s, lateral=False),
                                repeat=1)[0] for s in (111, 112, 113))

    def cold(s):
        clear_edge_cache()
        return verify(design, span_s=(t0, t1), seed=s)

    t_cold = min(best_of(lambda s=s: cold(s), repeat=1)[0] for s in (201, 202, 203))
    t_cold_ax = min(best_of(lambda s=s: (clear_edge_cache(), verify(design, span_s=(t0, t1), seed=s,
                                                                    lateral=False)), repeat=1)[0]
                    for s in (301, 302, 303))
    samples = flight_samples(flight, t0, draws.shape[0])
    t_sim, rec = best_of(lambda: simulate_design(design, flight, draws, t0, samples=samples))
    clear_edge_cache()
    t_sim_cold = min(best_of(lambda: (clear_edge_cache(), simulate_design(design, flight, draws, t0,
                                                                         samples=samples)), repeat=1)[0]
                     for _ in range(3))
    blas = ", ".join(f"{i['internal_api']} {i['num_threads']} thread(s)" for i in threadpool_info()
                     if i["user_api"] == "blas")
    print(f"design {design.name}, span {t0:g}-{t1:g} s ({draws.shape[0]} holds), seed 0; BLAS: {blas}; "
          f"recursion: {BACKEND}")
    if args.span == "0:90":
        exe = Path(sys.executable).with_name("lvctrl")
        quiet, busy = _command_time([str(exe), "verify", args.design]), None
        with _cpu_hog():
            busy = _command_time([str(exe), "verify", args.design])
        bare = _command_time([sys.executable, "-c", "pass"])
        print(f"`lvctrl verify {Path(args.design).relative_to(ROOT)}` (whole process, median of 5): "
              f"{quiet:6.2f} s quiet, {busy:6.2f} s beside a CPU-bound process ({busy / quiet:.2f}x); "
              f"`python -c pass` {bare:.2f} s")
    print(f"lvctrl.verify, warm, lateral on (the default):      {t_verify_lat:8.3f} s")
    print(f"lvctrl.verify, warm, lateral off (design + baseline + flight): {t_verify:5.3f} s")
    print("  (the flight, the baseline and the passive lateral run shared from the first call;")
    print(f"   on a new seed, design, baseline and lateral run flown: {t_new_seed_ax:.3f} s axial, "
          f"{t_new_seed:.3f} s lateral on;")
    print(f"   a design not flown before, new seed: {t_cold_ax:.3f} s axial, {t_cold:.3f} s lateral on)")
    print(f"lvctrl simulate_design (this design only):          {t_sim:8.3f} s "
          f"({rec.n_blocks} coefficient blocks; {t_sim_cold:.3f} s with its transitions computed)")

    t = time.perf_counter()
    ref_a = reference_simulation(design, flight, draws, t0, method="RK45", rtol=1e-3, atol=1e-6)
    t_a = time.perf_counter() - t
    print(f"(a) solve_ivp RK45 rtol 1e-3 atol 1e-6:             {t_a:8.1f} s")
    t = time.perf_counter()
    ref_b = reference_simulation(design, flight, draws, t0, method="DOP853", rtol=1e-10, atol=1e-12)
    t_b = time.perf_counter() - t
    print(f"(b) solve_ivp DOP853 rtol 1e-10:                    {t_b:8.1f} s")

    print("\nratios (peer time / lvctrl time)")
    print(f"  (a) / simulate_design = {t_a / t_sim:7.0f}x    (a) / verify = {t_a / t_verify:7.0f}x")
    print(f"  (b) / simulate_design = {t_b / t_sim:7.0f}x    (b) / verify = {t_b / t_verify:7.0f}x")
    print(f"  (a) / verify of a design not flown before, new seed = {t_a / t_cold_ax:7.0f}x")
    print("\naccuracy against (b): RMS difference, worst 1/3-octave band 12-180 Hz")
    for name, r in (("lvctrl", rec), ("(a) RK45 thesis tolerances", ref_a)):
        for c, (d_rms, d_band) in compare(r, ref_b).items():
            print(f"  {name:28s} {c:16s} RMS {100 * d_rms:+8.4f} %   band {100 * d_band:7.4f} %")
    print(f"\npayload RMS {result.payload_rms_g:.4f} g (baseline {result.baseline_payload_rms_g:.4f} g), "
          f"sub-component {result.sub_rms_g:.4f} g")


def _command_time(cmd: list, repeat: int = 5) -> float:
    """Median wall time of ``cmd`` as a whole process, after one run (caches filled)."""
    subprocess.run(cmd, capture_output=True, check=True)
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=True)
        times.append(time.perf_counter() - t)
    return float(np.median(times))


class _cpu_hog:
    """A busy-looping process for the duration of a ``with`` block."""

    def __enter__(self):
        self.proc = subprocess.Popen([sys.executable, "-c", "while True: pass"])
        time.sleep(0.2)
        return self

    def __exit__(self, *exc):
        self.proc.kill()
        self.proc.wait()


if __name__ == "__main__":
    with threadpool_limits(limits=1):
        main()
