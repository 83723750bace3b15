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
    "diverged_runs", "peak_payload_top_m", "peak_payload_top_m_ci95", "lateral_actuator_rms_n",
    "lateral_actuator_rms_n_ci95", "envelope_m",
    "envelope_ok", "axial_isolator_min_hz", "lateral_isolator_min_hz", "gnc_floor_hz", "floor_ok",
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
    #: lateral: worst payload-top displacement (fairing on) per seed, and the floor check
    peak_payload_top_m: Statistic | None = None
    lateral_actuator_rms_n: Statistic | None = None
    envelope_m: float | None = None
    envelope_ok: bool | None = None
    floor: object = None


def _passive_twin(design: Design) -> Design:
    """The same isolator with no controller."""
    return dataclasses.replace(design, name=f"passive@{design.isolator.freq_hz:g}Hz",
                               controller_type="none", controller=None,
                               actuator=ActuatorSpec(), source="<passive twin>")


@lru_cache(maxsize=8)
def _flight_for(vehicle, t_end: float):
    from .ascent import fly

    return fly(vehicle, t_end=t_end)


def _run(task) -> dict:
    """One (design, seed, span[, vehicle]) run: the summary numbers of its records."""
    design, seed, span = task[:3]
    veh = task[3] if len(task) > 3 and task[3] is not None else load_vehicle()
    ts = veh.environment.sample_time_s
    k0, k1 = _span(span, veh, ts)
    t0 = k0 * ts
    flight = _flight_for(veh, min(k1 * ts + ts, float(np.nextafter(veh.end_s, 0))))
    draws = _draws(k0, k1, seed, None)
    samples = _samples_for(flight, t0, k1 - k0)
    rec = simulate_design(design, flight, draws, t0, samples=samples)
    g0 = veh.earth.g0_m_s2
    lateral = {}
    if len(task) > 4 and task[4]:
        from .lateral_sim import fairing_on_top, fly_lateral

        lrec = fly_lateral(design, flight, draws, t0, samples=samples, axial_force_n=rec["actuator_n"])
        top = fairing_on_top(lrec, veh)
        lateral = {"peak_payload_top_m": float(np.max(np.abs(top))) if top.size else 0.0,
                   "payload_lateral_rms_g": rmsg(lrec["ay_payload_m_s2"]) / g0,
                   "lateral_actuator_rms_n": rmsg(lrec["actuator_n"]),
                   "lateral_diverged": lrec.diverged_at_s is not None}
    return {
        **lateral,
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
    """``"k/n"``: at how many frozen instants 0-90 s (1 s) the closed loop is stable.

    With a ``[lateral]`` controller, an instant counts only if the lateral loop is
    stable there too.
    """
    from .controllers import build_lateral_controller, lateral_closed_loop

    times = np.arange(0.0, 91.0, 1.0) if times is None else np.asarray(times)
    lat = build_lateral_controller(design) if design.lateral is not None else None

    def stable(t: float) -> bool:
        if np.max(closed_loop(design, t).poles().real) >= 0:
            return False
        return lat is None or bool(np.max(lateral_closed_loop(design, t, controller=lat)
                                          .poles().real) < 0)

    ok = sum(stable(float(t)) for t in times)
    return f"{ok}/{len(times)}"


_LIMITS = None  # the worker's threadpool limit, kept alive for the worker's lifetime


def _one_blas_thread():
    """Worker initializer: the matrices are 30 x 30, so BLAS threads only contend."""
    from threadpoolctl import threadpool_limits

    global _LIMITS
    _LIMITS = threadpool_limits(limits=1)


def _dask_client(scheduler):
    """A ``dask.distributed.Client``: given one, or connected to an address."""
    try:
        from dask.distributed import Client
    except ImportError:  # pragma: no cover - the cluster extra is not installed
        raise ValueError("--scheduler needs dask.distributed: pip install 'lvctrl[cluster]'") from None
    if isinstance(scheduler, Client):
        return scheduler, False
    try:
        return Client(str(scheduler), timeout="5s"), True
    except (OSError, TimeoutError) as err:
        raise ValueError(f"--scheduler {scheduler!r}: cannot reach the Dask scheduler ({err})") from None


def _execute(tasks, workers: int | None, progress: bool, scheduler=None):
    if scheduler is not None:
        client, own = _dask_client(scheduler)
        try:
            futures = client.map(_run, tasks, pure=False)
            return client.gather(futures)
        finally:
            if own:
                client.close()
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
            progress: bool = False, scheduler=None, lateral: bool = True) -> list[ComparisonRow]:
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
    scheduler : str or dask.distributed.Client, optional
        Run on a Dask cluster instead of local processes.
    lateral : bool
        Also fly each design's lateral model (:mod:`lvctrl.lateral_sim`) on the
        same noise: peak payload-top displacement against the fairing envelope,
        and its isolator modes against the GN&C floor.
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
    mine_ids = {id(d) for d in designs}
    tasks = [(d, s, tuple(span_s), None, lateral and id(d) in mine_ids)
             for d in runs for s in range(seeds)]
    results = _execute(tasks, workers, progress, scheduler)
    by = {}
    for (d, *_), r in zip(tasks, results):
        by.setdefault(id(d), []).append(r)

    rows = []
    b = by[id(base)]
    t0, t1 = (float(v) for v in span_s)
    for d in designs:
        mine = by[id(d)]
        twin = by[id(twins[(d.isolator.freq_hz, d.isolator.damping_ratio)])]
        pct = lambda a, r: 100.0 * (a / r - 1.0)  # noqa: E731
        ctrl = d.controller_type + (f" + lateral {d.lateral.controller_type}" if d.lateral else "")
        rows.append(ComparisonRow(
            design=d.name, controller=ctrl, isolator_hz=d.isolator.freq_hz,
            seeds=seeds,
            payload_rms_g=Statistic.of(_column(mine, "payload_rms_g")),
            payload_change_vs_baseline_pct=Statistic.of(
                pct(_column(mine, "payload_rms_g"), _column(b, "payload_rms_g"))),
            payload_change_vs_passive_pct=Statistic.of(
                pct(_column(mine, "payload_rms_g"), _column(twin, "payload_rms_g"))),
            sub_rms_g=Statistic.of(_column(mine, "sub_rms_g")),
            sub_change_vs_baseline_pct=Statistic.of(pct(_column(mine, "sub_rms_g"), _column(b, "sub_rms_g"))),
            sub_change_vs_passive_pct=Statistic.of(pct(_column(mine, "sub_rms_g"), _column(twin, "sub_rms_g"))),
            peak_stroke_m=Statistic.of(_column(mine, "peak_stroke_m")),
            actuator_rms_n=Statistic.of(_column(mine, "actuator_rms_n")),
            actuator_power_rms_w=Statistic.of(_column(mine, "actuator_power_rms_w")),
            frozen_stable_instants=frozen_stability(d),
            diverged_runs=int(sum(r["diverged"] or r.get("lateral_diverged", False) for r in mine)),
            **({} if not lateral else _lateral_columns(d, mine, veh, (t0, t1))),
        ))
    return rows


def _lateral_columns(design: Design, runs: list, veh, span) -> dict:
    from .lateral_sim import isolator_floor

    peaks = _column(runs, "peak_payload_top_m")
    ok = bool(np.all(peaks <= veh.lateral.envelope_m)) and not any(
        r.get("lateral_diverged", False) for r in runs)
    return {"peak_payload_top_m": Statistic.of(peaks), "envelope_m": veh.lateral.envelope_m,
            "envelope_ok": ok, "floor": isolator_floor(design, span, veh),
            "lateral_actuator_rms_n": Statistic.of(_column(runs, "lateral_actuator_rms_n"))}


def _column(runs: list, key: str) -> np.ndarray:
    """One metric of every run, as an array."""
    return np.array([r[key] for r in runs])


def _stat_fields():
    return [f.name for f in dataclasses.fields(ComparisonRow) if f.type in ("Statistic", Statistic, "Statistic | None")]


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
                if st is None:
                    vals[name] = vals[f"{name}_ci95"] = ""
                else:
                    vals[name], vals[f"{name}_ci95"] = st.mean, st.ci95
            fl = r.floor
            vals.update(envelope_m=r.envelope_m if r.envelope_m is not None else "",
                        envelope_ok="" if r.envelope_ok is None else r.envelope_ok,
                        axial_isolator_min_hz=fl.axial_min_hz if fl else "",
                        lateral_isolator_min_hz=fl.lateral_min_hz if fl else "",
                        gnc_floor_hz=fl.floor_hz if fl else "", floor_ok=fl.ok if fl else "")
            w.writerow([vals[c] if not isinstance(vals[c], float) else f"{vals[c]:.6g}"
                        for c in CSV_COLUMNS])


def format_table(rows: list[ComparisonRow], *, markdown: bool = False) -> str:
    """The table as fixed-width text or GitHub Markdown (mean ± 95 % half-width)."""
    head = ["design", "ctrl", "iso Hz", "payload g", "vs base %", "vs passive %", "sub g",
            "vs base %", "vs passive %", "stroke mm", "force N", "power W", "frozen stable"]
    lateral = any(r.floor is not None for r in rows)
    if lateral:
        head += ["top mm", "lat force N", "envelope", "iso min Hz ax/lat", "GN&C floor"]
    body = []
    for r in rows:
        extra = []
        if lateral:
            fl = r.floor
            extra = [Statistic(1e3 * r.peak_payload_top_m.mean, 1e3 * r.peak_payload_top_m.ci95).text(".2f"),
                     r.lateral_actuator_rms_n.text(".0f"),
                     f"{'ok' if r.envelope_ok else 'VIOLATED'} ({1e3 * r.envelope_m:.1f})",
                     f"{fl.axial_min_hz:.1f}/{fl.lateral_min_hz:.1f}",
                     f"{'ok' if fl.ok else 'VIOLATED'} ({fl.floor_hz:g})"]
        body.append([
            r.design, r.controller, f"{r.isolator_hz:g}", r.payload_rms_g.text(),
            r.payload_change_vs_baseline_pct.text(".1f"), r.payload_change_vs_passive_pct.text(".1f"),
            r.sub_rms_g.text(), r.sub_change_vs_baseline_pct.text(".1f"),
            r.sub_change_vs_passive_pct.text(".1f"),
            Statistic(1e3 * r.peak_stroke_m.mean, 1e3 * r.peak_stroke_m.ci95).text(".2f"),
            r.actuator_rms_n.text(".0f"), r.actuator_power_rms_w.text(".1f"),
            r.frozen_stable_instants + (f" ({r.diverged_runs} diverged)" if r.diverged_runs else ""),
        ] + extra)
    if markdown:
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        lines += ["| " + " | ".join(row) + " |" for row in body]
        return "\n".join(lines)
    widths = [max(len(h), *(len(row[i]) for row in body)) for i, h in enumerate(head)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    return "\n".join([fmt.format(*head), fmt.format(*("-" * w for w in widths))]
                     + [fmt.format(*row) for row in body])


# -- sweeps -----------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class SweepResult:
    """A sweep's table: one row per point, statistics over the seeds.

    ``rows`` are dicts with the swept parameters and, for each metric,
    ``<metric>`` (mean) and ``<metric>_ci95``.
    """

    kind: str
    parameter: str
    rows: tuple
    seeds: int
    span_s: tuple

    def column(self, name: str) -> np.ndarray:
        return np.array([r[name] for r in self.rows], dtype=float)

    def to_csv(self, path: str | Path) -> None:
        keys = list(self.rows[0].keys())
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(keys)
            for r in self.rows:
                w.writerow([f"{r[k]:.6g}" if isinstance(r[k], float) else r[k] for k in keys])

    def table(self) -> str:
        keys = [k for k in self.rows[0] if not k.endswith("_ci95")]
        head = "  ".join(f"{k:>14}" for k in keys)
        lines = [head, "-" * len(head)]
        for r in self.rows:
            cells = []
            for k in keys:
                v = r[k]
                ci = r.get(f"{k}_ci95")
                text = f"{v:.4g}" if isinstance(v, float) else str(v)
                if isinstance(ci, float) and np.isfinite(ci):
                    text += f"±{ci:.2g}"
                cells.append(f"{text:>14}")
            lines.append("  ".join(cells))
        return "\n".join(lines)

    def plot(self, path: str | Path | None = None):
        from .plotting import plot_sweep

        return plot_sweep(self, path)


_METRICS = ("payload_rms_g", "sub_rms_g", "peak_stroke_m", "actuator_rms_n")


def _grid(points, seeds, span_s, workers, scheduler, progress, baseline_damping_ratio=None):
    """Run (label, design, vehicle) points with their baselines; return stats per point."""
    veh0 = load_vehicle()
    _span(span_s, veh0, veh0.environment.sample_time_s)
    if int(seeds) < 1:
        raise ValueError(f"--seeds must be >= 1, got {seeds!r}")
    vehicles = []
    for _, _, v in points:
        if v not in vehicles:
            vehicles.append(v)
    bases = {i: baseline_design(v if v is not None else veh0, baseline_damping_ratio)
             for i, v in enumerate(vehicles)}
    runs = [(bases[i], v) for i, v in enumerate(vehicles)] + [(d, v) for _, d, v in points]
    tasks = [(d, s, tuple(span_s), v) for d, v in runs for s in range(int(seeds))]
    results = _execute(tasks, workers, progress, scheduler)
    n = int(seeds)
    chunks = [results[i * n:(i + 1) * n] for i in range(len(runs))]
    base_of = {id(v): chunks[i] for i, v in enumerate(vehicles)}
    out = []
    for (label, d, v), mine in zip(points, chunks[len(vehicles):]):
        b = base_of[id(v)]
        row = dict(label)
        for m in _METRICS:
            st = Statistic.of([r[m] for r in mine])
            row[m], row[f"{m}_ci95"] = st.mean, st.ci95
        for m in ("payload_rms_g", "sub_rms_g"):
            st = Statistic.of([100 * (r[m] / rb[m] - 1) for r, rb in zip(mine, b)])
            key = m.replace("_rms_g", "_change_vs_baseline_pct")
            row[key], row[f"{key}_ci95"] = st.mean, st.ci95
            st = Statistic.of([rb[m] for rb in b])
            row[f"baseline_{m}"] = st.mean
        row["diverged_runs"] = int(sum(r["diverged"] for r in mine))
        out.append(row)
    return out


def _freqs(start: float, stop: float, step: float) -> np.ndarray:
    if not step > 0:
        raise ValueError(f"--step must be > 0 Hz, got {step!r}")
    if not (start > 0 and stop >= start):
        raise ValueError(f"--from/--to must satisfy 0 < from <= to (Hz), got {start!r}, {stop!r}")
    return start + step * np.arange(int(np.floor((stop - start) / step + 1e-9)) + 1)


def passive_design(freq_hz: float, damping_ratio: float) -> Design:
    """A passive isolator design at ``freq_hz`` with ``damping_ratio``."""
    from .designs import IsolatorSpec, SensorSpec

    return Design(name=f"passive_{freq_hz:g}hz_z{damping_ratio:g}", description="passive sweep",
                  design_time_s=27.0, isolator=IsolatorSpec(float(freq_hz), float(damping_ratio)),
                  sensor=SensorSpec("payload_accel"), actuator=ActuatorSpec(),
                  controller_type="none", controller=None, source="<sweep>")


def sweep_passive(freqs_hz, dampings=(0.01,), *, seeds: int = 1, span_s=(0.0, 90.0),
                  workers=None, scheduler=None, progress=False,
                  baseline_damping_ratio: float | None = None) -> SweepResult:
    """Passive isolators over frequencies (thesis Figs 19-20) and damping ratios (Fig 26).

    ``baseline_damping_ratio`` sets the hard mount's damping (default: the
    vehicle's), e.g. to the mask's reading so that both sides of the comparison
    use it.
    """
    pts = [({"isolator_hz": float(f), "damping_ratio": float(z)}, passive_design(f, z), None)
           for z in dampings for f in freqs_hz]
    return SweepResult("passive", "isolator_hz", tuple(_grid(pts, seeds, span_s, workers,
                                                             scheduler, progress,
                                                             baseline_damping_ratio)),
                       int(seeds), tuple(span_s))


def sweep_lateral(freqs_hz, *, damping_ratio: float = 0.01, seeds: int = 1, span_s=(0.0, 90.0),
                  workers=None, scheduler=None, progress=False) -> SweepResult:
    """Passive isolators on the lateral axis: what softening the ring does to the rocking.

    Per isolator frequency: the lowest frozen rocking mode over the span against
    the GN&C floor (:func:`lvctrl.lateral_sim.isolator_floor`), and, flown on the
    seeds' noise with the vehicle's gust, the peak payload-top displacement
    (fairing on) and the payload's lateral RMS acceleration (the GFO trend: a
    softer axial isolator, more lateral motion), beside the axial payload RMS.
    """
    from .lateral_sim import isolator_floor

    veh = load_vehicle()
    _span(span_s, veh, veh.environment.sample_time_s)
    if int(seeds) < 1:
        raise ValueError(f"--seeds must be >= 1, got {seeds!r}")
    designs = [passive_design(f, damping_ratio) for f in freqs_hz]
    tasks = [(d, s, tuple(span_s), None, True) for d in designs for s in range(int(seeds))]
    results = _execute(tasks, workers, progress, scheduler)
    n = int(seeds)
    rows = []
    for i, d in enumerate(designs):
        mine = results[i * n:(i + 1) * n]
        fl = isolator_floor(d, tuple(float(v) for v in span_s), veh)
        row = {"isolator_hz": float(d.isolator.freq_hz), "damping_ratio": float(damping_ratio),
               "rocking_min_hz": fl.lateral_min_hz, "axial_isolator_min_hz": fl.axial_min_hz,
               "floor_ok": fl.ok}
        for m in ("peak_payload_top_m", "payload_lateral_rms_g", "payload_rms_g"):
            st = Statistic.of([r[m] for r in mine])
            row[m], row[f"{m}_ci95"] = st.mean, st.ci95
        row["diverged_runs"] = int(sum(r["diverged"] or r["lateral_diverged"] for r in mine))
        rows.append(row)
    return SweepResult("lateral", "isolator_hz", tuple(rows), n, tuple(span_s))


def retuned(controller: str, freq_hz: float) -> Design:
    """The shipped hybrid design of ``controller`` retuned for an isolator at ``freq_hz``.

    * ``pid``: ``pid_32hz``'s gains with the sky-hook gain ``ki`` scaled by
      ``freq_hz / 32`` (the same sky-hook damping ratio ``ki / (2 w m_P)``),
      ``kp`` (added inertia ratio) and ``kd`` kept;
    * ``ppf``: ``ppf_thesis_32hz``'s filters (49.5, 13.1, 29.0 Hz) with the one
      near the isolator scaled with it (``29 f / 32``), same gains, damping and
      sign.  (Re-placing the filters exactly on the plant's modes with the
      listing's sign makes things worse than passive: that sign feeds energy in
      at the filter frequency.)
    * ``lqg``: ``lqg_32hz``'s weights, redesigned (``control.lqr``/``lqe``) on
      the plant with the new isolator.
    """
    from .designs import IsolatorSpec, PPFSpec, shipped_design

    names = {"pid": "pid_32hz", "ppf": "ppf_thesis_32hz", "lqg": "lqg_32hz"}
    if controller not in names:
        raise ValueError(f"--controller: got {controller!r}; allowed: pid, ppf, lqg")
    template = shipped_design(names[controller])
    d = dataclasses.replace(template, name=f"{controller}_{freq_hz:g}hz",
                            isolator=IsolatorSpec(float(freq_hz), template.isolator.damping_ratio))
    if controller == "pid":
        spec = dataclasses.replace(template.controller, ki=template.controller.ki * freq_hz / 32.0)
        return dataclasses.replace(d, controller=spec)
    if controller == "ppf":
        old = template.controller.filters
        scaled = tuple(dataclasses.replace(f, freq_hz=f.freq_hz * freq_hz / 32.0)
                       if abs(f.freq_hz - 29.0) < 1e-9 else f for f in old)
        spec = PPFSpec(scaled, convention=template.controller.convention)
        return dataclasses.replace(d, controller=spec)
    return d


def sweep_hybrid(controller: str, freqs_hz, *, seeds: int = 1, span_s=(0.0, 90.0),
                 workers=None, scheduler=None, progress=False) -> SweepResult:
    """Hybrid isolators retuned at each isolator frequency (thesis Figs 27-28).

    Each row also carries the passive isolator at the same frequency and damping
    on the same noise (``passive_*`` columns, ``change_vs_passive_pct``).
    """
    pts = []
    for f in freqs_hz:
        d = retuned(controller, float(f))
        pts.append(({"isolator_hz": float(f), "controller": controller}, d, None))
        pts.append(({"isolator_hz": float(f), "controller": "passive"},
                    passive_design(float(f), d.isolator.damping_ratio), None))
    rows = _grid(pts, seeds, span_s, workers, scheduler, progress)
    out = []
    for hyb, pas in zip(rows[0::2], rows[1::2]):
        row = dict(hyb)
        for m in ("payload_rms_g", "sub_rms_g"):
            row[f"passive_{m}"] = pas[m]
            row[m.replace("_rms_g", "_change_vs_passive_pct")] = 100 * (hyb[m] / pas[m] - 1)
        out.append(row)
    return SweepResult("hybrid", "isolator_hz", tuple(out), int(seeds), tuple(span_s))


def sweep_sub(freqs_hz, *, isolator_hz: float = 30.0, damping_ratio: float = 0.01, seeds: int = 1,
              span_s=(0.0, 90.0), workers=None, scheduler=None, progress=False) -> SweepResult:
    """The sub-component's own frequency swept (to 70 Hz): passive isolator vs hard mount."""
    veh = load_vehicle()
    pts = []
    for f in freqs_hz:
        v = dataclasses.replace(veh, payload=dataclasses.replace(veh.payload, sub_freq_hz=float(f)))
        pts.append(({"sub_hz": float(f)}, passive_design(isolator_hz, damping_ratio), v))
    return SweepResult("sub", "sub_hz", tuple(_grid(pts, seeds, span_s, workers, scheduler,
                                                    progress)), int(seeds), tuple(span_s))


def psd_crossover(result, lo_hz: float = 35.0, hi_hz: float = 120.0) -> float:
    """Where the passive payload PSD falls below the baseline's (thesis Fig 21), Hz.

    The ratio of Welch PSDs (averaged in 1/3-octave-wide moving windows) is
    searched, above the isolator, for its last downward crossing of 1.
    """
    f, ratio = result.transmission_ratio("payload", nperseg=1024)
    sel = (f >= lo_hz) & (f <= hi_hz)
    f, r = f[sel], np.log(ratio[sel])
    width = max(1, int(round(len(f) * 0.04)))
    smooth = np.convolve(r, np.ones(width) / width, mode="same")
    down = np.nonzero((smooth[:-1] > 0) & (smooth[1:] <= 0))[0]
    if down.size == 0:
        return float("nan")
    k = down[-1]
    return float(f[k] + (f[k + 1] - f[k]) * smooth[k] / (smooth[k] - smooth[k + 1]))


def sweep_crossover(freqs_hz, *, damping_ratio: float = 0.01, seeds: int = 1,
                    span_s=(0.0, 90.0), workers=None, scheduler=None,
                    progress=False) -> SweepResult:
    """Where each passive isolator's payload PSD drops below the baseline's (Fig 21), Hz."""
    from .verify import verify

    if int(seeds) < 1:
        raise ValueError(f"--seeds must be >= 1, got {seeds!r}")
    rows = []
    for f in freqs_hz:
        values = [psd_crossover(verify(passive_design(float(f), damping_ratio), seed=s,
                                       span_s=span_s))
                  for s in range(int(seeds))]
        st = Statistic.of(values)
        rows.append({"isolator_hz": float(f), "damping_ratio": float(damping_ratio),
                     "crossover_hz": st.mean, "crossover_hz_ci95": st.ci95,
                     "crossover_over_isolator": st.mean / float(f)})
    return SweepResult("crossover", "isolator_hz", tuple(rows), int(seeds), tuple(span_s))
