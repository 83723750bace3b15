"""Studies over many designs and noise seeds: the comparison table.

Every design is flown through the same flight on the same noise realisations
(seeds 0 .. N-1), together with the baseline hard mount and, for each isolator
an active design uses, the passive isolator alone — so every "change vs" is a
paired comparison on identical noise.  Each statistic is reported as the mean
over the seeds with a 95 % confidence interval from Student's t
(``t_{0.975, N-1} s / sqrt(N)``; no interval for one seed).

Runs are independent (design, seed) tasks, executed on all local cores by
default (``concurrent.futures.ProcessPoolExecutor``) or serially with
``workers=1``; the results do not depend on which.
"""

from __future__ import annotations

import csv
import dataclasses
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from scipy import stats

from .controllers import closed_loop
from .designs import ActuatorSpec, Design, resolve_design
from .metrics import rmsg
from .verify import _draws, _span, baseline_design, flight_samples, simulate_design
from .vehicle import load_vehicle

__all__ = ["compare", "ComparisonRow", "Statistic", "frozen_stability", "write_csv",
           "format_table", "CSV_COLUMNS"]

#: Columns of ``lvctrl compare --csv``.
CSV_COLUMNS = (
    "design", "controller", "isolator_hz", "seeds",
    "payload_rms_g", "payload_rms_g_ci95", "payload_change_vs_baseline_pct",
    "payload_change_vs_baseline_pct_ci95", "payload_change_vs_passive_pct",
    "payload_change_vs_passive_pct_ci95", "sub_rms_g", "sub_rms_g_ci95",
    "sub_change_vs_baseline_pct", "sub_change_vs_baseline_pct_ci95",
    "sub_change_vs_passive_pct", "sub_change_vs_passive_pct_ci95",
    "peak_stroke_m", "peak_stroke_m_ci95", "actuator_rms_n", "actuator_rms_n_ci95",
    "actuator_power_rms_w", "actuator_power_rms_w_ci95", "frozen_stable_instants",
    "diverged_runs",
)


@dataclass(frozen=True)
class Statistic:
    """Mean over seeds with the half-width of its 95 % confidence interval."""

    mean: float
    ci95: float

    @classmethod
    def of(cls, values) -> "Statistic":
        v = np.asarray(values, dtype=float)
        if v.size == 0:
            return cls(float("nan"), float("nan"))
        if v.size == 1:
            return cls(float(v[0]), float("nan"))
        half = stats.t.ppf(0.975, v.size - 1) * v.std(ddof=1) / np.sqrt(v.size)
        return cls(float(v.mean()), float(half))

    def text(self, fmt: str = ".4f") -> str:
        if np.isnan(self.ci95):
            return f"{self.mean:{fmt}}"
        return f"{self.mean:{fmt}} ± {self.ci95:{fmt}}"


@dataclass(frozen=True)
class ComparisonRow:
    design: str
    controller: str
    isolator_hz: float
    seeds: int
    payload_rms_g: Statistic
    payload_change_vs_baseline_pct: Statistic
    payload_change_vs_passive_pct: Statistic
    sub_rms_g: Statistic
    sub_change_vs_baseline_pct: Statistic
    sub_change_vs_passive_pct: Statistic
    peak_stroke_m: Statistic
    actuator_rms_n: Statistic
    actuator_power_rms_w: Statistic
    frozen_stable_instants: str
    diverged_runs: int


def _passive_twin(design: Design) -> Design:
    """The same isolator with no controller."""
    return dataclasses.replace(design, name=f"passive@{design.isolator.freq_hz:g}Hz",
                               controller_type="none", controller=None,
                               actuator=ActuatorSpec(), source="<passive twin>")


@lru_cache(maxsize=8)
def _flight_for(t_end: float):
    from .ascent import fly

    return fly(t_end=t_end)


def _run(task) -> dict:
    """One (design, seed) run: the summary numbers of its records."""
    design, seed, span = task
    veh = load_vehicle()
    ts = veh.environment.sample_time_s
    k0, k1 = _span(span, veh, ts)
    t0 = k0 * ts
    flight = _flight_for(min(k1 * ts + ts, float(np.nextafter(veh.end_s, 0))))
    draws = _draws(k0, k1, seed, None)
    rec = simulate_design(design, flight, draws, t0, samples=_samples_for(flight, t0, k1 - k0))
    g0 = veh.earth.g0_m_s2
    return {
        "payload_rms_g": rmsg(rec["a_payload_m_s2"]) / g0,
        "sub_rms_g": rmsg(rec["a_sub_m_s2"]) / g0,
        "peak_stroke_m": float(np.max(np.abs(rec["stroke_m"]))) if rec.t_s.size else np.nan,
        "actuator_rms_n": rmsg(rec["actuator_n"]) if rec.t_s.size else np.nan,
        "actuator_power_rms_w": rmsg(rec["actuator_n"] * rec["stroke_rate_m_s"])
        if rec.t_s.size else np.nan,
        "diverged": rec.diverged_at_s is not None,
    }


_SAMPLES: dict = {}


def _samples_for(flight, t0: float, n: int):
    key = (id(flight), t0, n)
    if key not in _SAMPLES:
        _SAMPLES.clear()
        _SAMPLES[key] = flight_samples(flight, t0, n)
    return _SAMPLES[key]


def frozen_stability(design: Design, times=None) -> str:
    """``"k/n"``: at how many frozen instants 0-90 s (1 s) the closed loop is stable."""
    times = np.arange(0.0, 91.0, 1.0) if times is None else np.asarray(times)
    ok = sum(bool(np.max(closed_loop(design, float(t)).poles().real) < 0) for t in times)
    return f"{ok}/{len(times)}"


def _one_blas_thread():
    """Worker initializer: the matrices are 30 x 30, so BLAS threads only contend."""
    from threadpoolctl import threadpool_limits

    global _LIMITS
    _LIMITS = threadpool_limits(limits=1)


def _execute(tasks, workers: int | None, progress: bool):
    workers = (os.cpu_count() or 1) if workers is None else int(workers)
    if workers < 1:
        raise ValueError(f"--workers must be >= 1, got {workers!r}")
    if workers == 1 or len(tasks) == 1:
        from threadpoolctl import threadpool_limits

        with threadpool_limits(limits=1):
            return _collect(map(_run, tasks), len(tasks), progress)
    pool = ProcessPoolExecutor(max_workers=workers, initializer=_one_blas_thread)
    try:
        return _collect(pool.map(_run, tasks), len(tasks), progress)
    finally:
        pool.shutdown()


def _collect(iterator, total: int, progress: bool) -> list:
    out = []
    try:
        for i, result in enumerate(iterator, 1):
            out.append(result)
            if progress:
                bar = "#" * int(30 * i / total)
                print(f"\r[{bar:<30}] {i}/{total} runs", end="", file=sys.stderr, flush=True)
    finally:
        if progress:
            print(file=sys.stderr)
    return out


def compare(designs, *, seeds: int = 4, span_s=(0.0, 90.0), workers: int | None = None,
            progress: bool = False) -> list[ComparisonRow]:
    """The comparison table of ``designs`` over ``seeds`` noise realisations.

    Parameters
    ----------
    designs : sequence of Design or paths
    seeds : int
        Number of noise seeds (0 .. seeds-1), the same for every design.
    span_s : (float, float)
    workers : int, optional
        Processes; default every local core, 1 for serial.
    progress : bool
        Print a progress bar on stderr.
    """
    designs = [resolve_design(d) for d in designs]
    if not designs:
        raise ValueError("no design files matched; give one or more designs/*.toml")
    if int(seeds) < 1:
        raise ValueError(f"--seeds must be >= 1, got {seeds!r}")
    seeds = int(seeds)
    veh = load_vehicle()
    _span(span_s, veh, veh.environment.sample_time_s)
    base = baseline_design(veh)
    twins = {}
    for d in designs:
        key = (d.isolator.freq_hz, d.isolator.damping_ratio)
        if key not in twins:
            twins[key] = _passive_twin(d)
    runs = [base] + list(twins.values()) + designs
    tasks = [(d, s, tuple(span_s)) for d in runs for s in range(seeds)]
    results = _execute(tasks, workers, progress)
    by = {}
    for (d, s, _), r in zip(tasks, results):
        by.setdefault(id(d), []).append(r)

    def col(runs_, key):
        return np.array([r[key] for r in runs_])

    rows = []
    b = by[id(base)]
    for d in designs:
        mine = by[id(d)]
        twin = by[id(twins[(d.isolator.freq_hz, d.isolator.damping_ratio)])]
        pct = lambda a, r: 100.0 * (a / r - 1.0)  # noqa: E731
        rows.append(ComparisonRow(
            design=d.name, controller=d.controller_type, isolator_hz=d.isolator.freq_hz,
            seeds=seeds,
            payload_rms_g=Statistic.of(col(mine, "payload_rms_g")),
            payload_change_vs_baseline_pct=Statistic.of(
                pct(col(mine, "payload_rms_g"), col(b, "payload_rms_g"))),
            payload_change_vs_passive_pct=Statistic.of(
                pct(col(mine, "payload_rms_g"), col(twin, "payload_rms_g"))),
            sub_rms_g=Statistic.of(col(mine, "sub_rms_g")),
            sub_change_vs_baseline_pct=Statistic.of(pct(col(mine, "sub_rms_g"), col(b, "sub_rms_g"))),
            sub_change_vs_passive_pct=Statistic.of(pct(col(mine, "sub_rms_g"), col(twin, "sub_rms_g"))),
            peak_stroke_m=Statistic.of(col(mine, "peak_stroke_m")),
            actuator_rms_n=Statistic.of(col(mine, "actuator_rms_n")),
            actuator_power_rms_w=Statistic.of(col(mine, "actuator_power_rms_w")),
            frozen_stable_instants=frozen_stability(d),
            diverged_runs=int(sum(r["diverged"] for r in mine)),
        ))
    return rows


def _stat_fields():
    return [f.name for f in dataclasses.fields(ComparisonRow) if f.type in ("Statistic", Statistic)]


def write_csv(rows: list[ComparisonRow], path: str | Path) -> None:
    """Write the table with :data:`CSV_COLUMNS` (means and 95 % half-widths)."""
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(CSV_COLUMNS)
        for r in rows:
            vals = {"design": r.design, "controller": r.controller, "isolator_hz": r.isolator_hz,
                    "seeds": r.seeds, "frozen_stable_instants": r.frozen_stable_instants,
                    "diverged_runs": r.diverged_runs}
            for name in _stat_fields():
                st = getattr(r, name)
                vals[name], vals[f"{name}_ci95"] = st.mean, st.ci95
            w.writerow([vals[c] if not isinstance(vals[c], float) else f"{vals[c]:.6g}"
                        for c in CSV_COLUMNS])


def format_table(rows: list[ComparisonRow], *, markdown: bool = False) -> str:
    """The table as fixed-width text or GitHub Markdown (mean ± 95 % half-width)."""
    head = ["design", "ctrl", "iso Hz", "payload g", "vs base %", "vs passive %", "sub g",
            "vs base %", "vs passive %", "stroke mm", "force N", "power W", "frozen stable"]
    body = []
    for r in rows:
        body.append([
            r.design, r.controller, f"{r.isolator_hz:g}", r.payload_rms_g.text(),
            r.payload_change_vs_baseline_pct.text(".1f"), r.payload_change_vs_passive_pct.text(".1f"),
            r.sub_rms_g.text(), r.sub_change_vs_baseline_pct.text(".1f"),
            r.sub_change_vs_passive_pct.text(".1f"),
            Statistic(1e3 * r.peak_stroke_m.mean, 1e3 * r.peak_stroke_m.ci95).text(".2f"),
            r.actuator_rms_n.text(".0f"), r.actuator_power_rms_w.text(".1f"),
            r.frozen_stable_instants + (f" ({r.diverged_runs} diverged)" if r.diverged_runs else ""),
        ])
    if markdown:
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        lines += ["| " + " | ".join(row) + " |" for row in body]
        return "\n".join(lines)
    widths = [max(len(h), *(len(row[i]) for row in body)) for i, h in enumerate(head)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    return "\n".join([fmt.format(*head), fmt.format(*("-" * w for w in widths))]
                     + [fmt.format(*row) for row in body])
