"""Sweeps: passive isolators over frequency and damping, hybrid designs retuned per
isolator, the sub-component's frequency, the lateral axis, and the PSD crossover
(thesis chapter 3, Figs 19-21, 26-28).

Each sweep is a list of :class:`~lvctrl.studies._runs.Run` flights with their
baselines on the same noise; the statistics are over the seeds.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._outputs import csv_rows, number
from .._provenance import Provenance, content_hash, provenance
from .._validation import check_frequency, check_grid
from ..design._controllers import shipped_design
from ..design._files import Design
from ..design._files import passive_design as make_passive
from ..design._parts import IsolatorSpec
from ..design._specs import PPFSpec
from ..errors import InputError
from ..model._lateral import check_lateral
from ..model._vehicle import resolve_vehicle
from ..sim._engine.options import EngineOptions, engine_options
from ..sim._loops.lateral import isolator_floor
from ..sim._metrics.metrics import RUN_METRICS, change_key
from ..sim._verification.verify import baseline_design, verify
from ._runs import Statistic, check_seeds, check_span, fly_designs, seed_statistics

__all__ = ["SweepResult", "sweep_passive", "sweep_hybrid", "sweep_sub", "sweep_lateral",
           "sweep_crossover", "retuned", "passive_sweep_design", "psd_crossover", "frequency_grid",
           "sweep_metrics"]


@dataclass(frozen=True, eq=False)
class SweepResult:
    """A sweep's table: one row per point, statistics over the seeds.

    ``rows`` are dicts with the swept parameters and, for each metric,
    ``<metric>`` (mean) and ``<metric>_ci95``.

    Attributes
    ----------
    kind : str
        The sweep (``passive``, ``hybrid``, ``sub``, ``lateral``, ``crossover``).
    parameter : str
        What was swept (``isolator_hz``, ...).
    rows : tuple of dict
        One per point (above), each metric in the unit its name ends with.
    n_seeds : int
        The seeds each point was flown on.
    span_s : (float, float)
        The span, s.
    provenance : Provenance or None
        What made it.
    """

    kind: str
    parameter: str
    rows: tuple
    n_seeds: int
    span_s: tuple
    #: what made it: the vehicle, lvctrl's version, the seeds, the span and the engine options
    #: (:class:`lvctrl._provenance.Provenance`; each row's design by its ``design_sha256``)
    provenance: Provenance | None = None

    def column(self, name: str) -> np.ndarray:
        """One column of the table over the points (a parameter or a metric).

        Parameters
        ----------
        name : str
            The column's name (``isolator_hz``, ``payload_rms_g``, ``payload_rms_g_ci95``, ...).

        Returns
        -------
        numpy.ndarray
            One value per point, in the column's unit.
        """
        return np.array([r[name] for r in self.rows], dtype=float)

    def to_csv(self, path: str | Path) -> None:
        """One line per point, every column, after a first ``#`` line naming what made it.

        Parameters
        ----------
        path : str or path
            Where the CSV is written (through a temporary file renamed into place).
        """
        keys = list(self.rows[0].keys())
        with csv_rows(path, self.provenance) as w:
            w.writerow(keys)
            for r in self.rows:
                w.writerow([number(r[k], ".6g", "") if isinstance(r[k], float) else r[k] for k in keys])

    def table(self) -> str:
        """The points as text (the design hashes are in the CSV), after the provenance line.

        Returns
        -------
        str
            Several lines.
        """
        keys = [k for k in self.rows[0] if not k.endswith(("_ci95", "_sha256"))]
        head = "  ".join(f"{k:>14}" for k in keys)
        lines = ([self.provenance.line()] if self.provenance is not None else []) + [head, "-" * len(head)]
        for r in self.rows:
            cells = []
            for k in keys:
                v = r[k]
                ci = r.get(f"{k}_ci95")
                text = number(v, ".4g") if isinstance(v, float) else str(v)
                if isinstance(ci, float) and np.isfinite(ci) and np.isfinite(v):
                    text += f"±{ci:.2g}"
                cells.append(f"{text:>14}")
            lines.append("  ".join(cells))
        return "\n".join(lines)

    def plot(self, path: str | Path | None = None):
        """The sweep as a figure (:func:`~lvctrl.plotting._studies.plot_sweep`).

        Parameters
        ----------
        path : str or path, optional
            Where the figure is written (None: returned open).

        Returns
        -------
        matplotlib.figure.Figure
            The figure (written to ``path`` and closed when a path is given).
        """
        from ..plotting import plot_sweep

        return plot_sweep(self, path)


def sweep_metrics() -> tuple:
    """The :data:`~lvctrl.sim._metrics.metrics.RUN_METRICS` a passive/hybrid/sub sweep tabulates: the
    axial ones marked ``sweep`` (payload and sub-component RMS, stroke, actuator RMS)."""
    return tuple(m.name for m in RUN_METRICS if m.axis == "axial" and m.sweep)


def _grid(points, n_seeds, span_s, execution, baseline_damping_ratio=None,
          vehicle=None, engine=None):
    """Run (label, design, vehicle) points with their baselines; return stats per point.

    A point's vehicle None means ``vehicle`` (default: the thesis vehicle).
    """
    veh0 = resolve_vehicle(vehicle)
    span = check_span(span_s, veh0)
    n_seeds = check_seeds(n_seeds)
    points = [(label, d, veh0 if v is None else v) for label, d, v in points]
    vehicles = []
    for _, _, v in points:
        if v not in vehicles:
            vehicles.append(v)
    bases = {i: baseline_design(v, baseline_damping_ratio) for i, v in enumerate(vehicles)}
    runs = [(bases[i], v) for i, v in enumerate(vehicles)] + [(d, v) for _, d, v in points]
    engine = engine_options(engine)
    chunks = fly_designs(runs, n_seeds, span, execution=execution, engine=engine)
    metrics = [m for m in RUN_METRICS if m.name in sweep_metrics()]
    base_stats = [seed_statistics(b, metrics) for b in chunks[:len(vehicles)]]  # each vehicle's baseline, once
    out = []
    for (label, _, v), mine in zip(points, chunks[len(vehicles):]):
        i = vehicles.index(v)
        row = dict(label)
        st, base = seed_statistics(mine, metrics, {"baseline": chunks[i]}), base_stats[i]
        for m in metrics:
            row[m.name], row[f"{m.name}_ci95"] = st[m.name].mean, st[m.name].ci95
        for m in (m for m in metrics if m.paired):
            key = change_key(m, "baseline")
            row[key], row[f"{key}_ci95"] = st[key].mean, st[key].ci95
            row[f"baseline_{m.name}"] = base[m.name].mean
        row["diverged_runs"] = int(sum(r["diverged"] for r in mine))
        row["design_sha256"] = content_hash(points[len(out)][1])
        out.append(row)
    return out


def _provenance(vehicle, n_seeds: int, span_s, engine) -> Provenance:
    """A sweep's :class:`~lvctrl._provenance.Provenance`: the vehicle, seeds 0 .. n_seeds - 1,
    the span and the engine options (its designs are its rows')."""
    return provenance(None, resolve_vehicle(vehicle), seeds=range(int(n_seeds)), span_s=span_s,
                      engine=engine_options(engine))


#: The most frequencies a sweep's ``--from-hz --to-hz --step-hz`` may give.
MAX_FREQUENCIES = 10_000


def frequency_grid(start: float, stop: float, step: float) -> np.ndarray:
    """``start, start + step, ...`` up to ``stop`` (Hz), for the sweeps' ``--from-hz --to-hz
    --step-hz``.

    >>> frequency_grid(25, 40, 5)
    array([25., 30., 35., 40.])
    """
    start, stop, step = float(start), float(stop), float(step)
    check_frequency("--from-hz", start)
    check_frequency("--to-hz", stop)
    return check_grid(start, stop, step, unit="Hz", what="frequencies", max_points=MAX_FREQUENCIES,
                      names=("--from-hz", "--to-hz", "--step-hz"))


def passive_sweep_design(freq_hz: float, damping_ratio: float) -> Design:
    """A passive isolator design at ``freq_hz`` with ``damping_ratio``, as the sweeps fly it
    (:func:`lvctrl.design._files.passive_design`).

    Parameters
    ----------
    freq_hz : float
        The isolator's frequency, Hz (> 0).
    damping_ratio : float
        Its damping ratio, in [0, 1).

    Returns
    -------
    Design
        A passive design named after them.
    """
    return make_passive(freq_hz, damping_ratio, description="passive sweep", source="<sweep>")


def sweep_passive(freqs_hz, dampings=(0.01,), *, n_seeds: int = 1, span_s=(0.0, 90.0),
                  execution=None,
                  baseline_damping_ratio: float | None = None, vehicle=None,
                  engine: EngineOptions | None = None) -> SweepResult:
    """Passive isolators over frequencies (thesis Figs 19-20) and damping ratios (Fig 26).

    ``baseline_damping_ratio`` sets the hard mount's damping (default: the
    vehicle's), e.g. to the mask's reading so that both sides of the comparison
    use it.

    Parameters
    ----------
    freqs_hz : sequence of float
        The isolator frequencies, Hz.
    dampings : sequence of float
        The isolator damping ratios, each in [0, 1).
    n_seeds : int
        Noise seeds 0 .. n_seeds-1, the same for every design.
    span_s : (float, float)
        The span flown, s.
    execution : Execution, optional
        Where and how the flights run (:class:`~lvctrl.studies._runs.Execution`: local
        processes, default every core; a Dask cluster; a progress bar).
    baseline_damping_ratio : float, optional
        The hard mount's damping ratio (default the vehicle's).
    vehicle : Vehicle, str or path, optional
        The vehicle flown (default the thesis vehicle).
    engine : EngineOptions, optional
        How the engine steps the flights (:class:`~lvctrl.sim._engine.options.EngineOptions`; its
        ``points_per_hold`` the records').

    Returns
    -------
    SweepResult
        A row per frequency and damping ratio: the design's, the baseline's and the change.
    """
    pts = [({"isolator_hz": float(f), "damping_ratio": float(z)}, passive_sweep_design(f, z), None)
           for z in dampings for f in freqs_hz]
    return SweepResult("passive", "isolator_hz", tuple(_grid(pts, n_seeds, span_s, execution,
                                                             baseline_damping_ratio, vehicle,
                                                             engine)),
                       check_seeds(n_seeds), tuple(span_s), _provenance(vehicle, n_seeds, span_s, engine))


def sweep_lateral(freqs_hz, *, damping_ratio: float = 0.01, n_seeds: int = 1, span_s=(0.0, 90.0),
                  execution=None, vehicle=None,
                  engine: EngineOptions | None = None) -> SweepResult:
    """Passive isolators on the lateral axis: what softening the ring does to the rocking.

    Per isolator frequency: the lowest frozen rocking mode over the span against
    the GN&C floor (:func:`lvctrl.sim._loops.lateral.isolator_floor`), and, flown on the
    seeds' noise with the vehicle's gust, the peak payload-top displacement
    (fairing on) and the payload's lateral RMS acceleration (the GFO trend: a
    softer axial isolator, more lateral motion), beside the axial payload RMS.

    Parameters
    ----------
    freqs_hz : sequence of float
        The isolator frequencies, Hz.
    damping_ratio : float
        The isolator damping ratio, in [0, 1).
    n_seeds : int
        Noise seeds 0 .. n_seeds-1, the same for every design.
    span_s : (float, float)
        The span flown, s.
    execution : Execution, optional
        Where and how the flights run (:class:`~lvctrl.studies._runs.Execution`: local
        processes, default every core; a Dask cluster; a progress bar).
    vehicle : Vehicle, str or path, optional
        The vehicle flown (default the thesis vehicle).
    engine : EngineOptions, optional
        How the engine steps the flights (:class:`~lvctrl.sim._engine.options.EngineOptions`; its
        ``points_per_hold`` the records').

    Returns
    -------
    SweepResult
        A row per frequency: the rocking floor check, the payload top's peak, the lateral and axial RMS.
    """
    veh = resolve_vehicle(vehicle)
    check_lateral(veh)
    span = check_span(span_s, veh)
    n = check_seeds(n_seeds)
    designs = [passive_sweep_design(f, damping_ratio) for f in freqs_hz]
    engine = engine_options(engine)
    flights = fly_designs([(d, veh) for d in designs], n, span, execution=execution, lateral=True, engine=engine)
    rows = []
    for d, mine in zip(designs, flights):
        fl = isolator_floor(d, span, veh)
        row = {"isolator_hz": float(d.isolator.freq_hz), "damping_ratio": float(damping_ratio),
               "rocking_min_hz": fl.lateral_min_hz, "axial_isolator_min_hz": fl.axial_min_hz,
               "floor_ok": fl.ok}
        for m in ("peak_payload_top_m", "payload_lateral_rms_g", "payload_rms_g"):
            st = Statistic.of([r[m] for r in mine])
            row[m], row[f"{m}_ci95"] = st.mean, st.ci95
        row["diverged_runs"] = int(sum(r["diverged"] or r["lateral_diverged"] for r in mine))
        rows.append(row)
    return SweepResult("lateral", "isolator_hz", tuple(rows), n, tuple(span_s), _provenance(veh, n, span, engine))


def retuned(controller: str, freq_hz: float, vehicle=None) -> Design:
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

    Parameters
    ----------
    controller : {"pid", "ppf", "lqg"}
        The shipped hybrid.
    freq_hz : float
        The new isolator frequency, Hz.
    vehicle : Vehicle, str or path, optional
        The vehicle an LQG is redesigned on (default the thesis vehicle).

    Returns
    -------
    Design
        The retuned design.
    """
    names = {"pid": "pid_32hz", "ppf": "ppf_thesis_32hz", "lqg": "lqg_32hz"}
    if controller not in names:
        raise InputError(f"controller: got {controller!r}; allowed: pid, ppf, lqg")
    template = shipped_design(names[controller], vehicle)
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


def sweep_hybrid(controller: str, freqs_hz, *, n_seeds: int = 1, span_s=(0.0, 90.0),
                 execution=None, vehicle=None,
                 engine: EngineOptions | None = None) -> SweepResult:
    """Hybrid isolators retuned at each isolator frequency (thesis Figs 27-28).

    Each row also carries the passive isolator at the same frequency and damping
    on the same noise (``passive_*`` columns, ``change_vs_passive_pct``).

    Parameters
    ----------
    controller : {"pid", "ppf", "lqg"}
        The shipped hybrid retuned at each frequency (:func:`retuned`).
    freqs_hz : sequence of float
        The isolator frequencies, Hz.
    n_seeds : int
        Noise seeds 0 .. n_seeds-1, the same for every design.
    span_s : (float, float)
        The span flown, s.
    execution : Execution, optional
        Where and how the flights run (:class:`~lvctrl.studies._runs.Execution`: local
        processes, default every core; a Dask cluster; a progress bar).
    vehicle : Vehicle, str or path, optional
        The vehicle flown (default the thesis vehicle).
    engine : EngineOptions, optional
        How the engine steps the flights (:class:`~lvctrl.sim._engine.options.EngineOptions`; its
        ``points_per_hold`` the records').

    Returns
    -------
    SweepResult
        A row per frequency, with the passive isolator's beside it.
    """
    pts = []
    for f in freqs_hz:
        d = retuned(controller, float(f), vehicle)
        pts.append(({"isolator_hz": float(f), "controller": controller}, d, None))
        pts.append(({"isolator_hz": float(f), "controller": "passive"},
                    passive_sweep_design(float(f), d.isolator.damping_ratio), None))
    rows = _grid(pts, n_seeds, span_s, execution, vehicle=vehicle, engine=engine)
    out = []
    for hyb, pas in zip(rows[0::2], rows[1::2]):
        row = dict(hyb)
        for m in ("payload_rms_g", "sub_rms_g"):
            row[f"passive_{m}"] = pas[m]
            row[m.replace("_rms_g", "_change_vs_passive_pct")] = 100 * (hyb[m] / pas[m] - 1)
        out.append(row)
    return SweepResult("hybrid", "isolator_hz", tuple(out), check_seeds(n_seeds), tuple(span_s),
                       _provenance(vehicle, n_seeds, span_s, engine))


def sweep_sub(freqs_hz, *, isolator_hz: float = 30.0, damping_ratio: float = 0.01, n_seeds: int = 1,
              span_s=(0.0, 90.0), execution=None,
              vehicle=None, engine: EngineOptions | None = None) -> SweepResult:
    """The sub-component's own frequency swept (to 70 Hz): passive isolator vs hard mount
    (the ``[payload] sub_freq_hz`` of a five-component vehicle).

    Parameters
    ----------
    freqs_hz : sequence of float
        The sub-component's frequencies, Hz.
    isolator_hz : float
        The passive isolator's frequency, Hz.
    damping_ratio : float
        Its damping ratio, in [0, 1).
    n_seeds : int
        Noise seeds 0 .. n_seeds-1, the same for every design.
    span_s : (float, float)
        The span flown, s.
    execution : Execution, optional
        Where and how the flights run (:class:`~lvctrl.studies._runs.Execution`: local
        processes, default every core; a Dask cluster; a progress bar).
    vehicle : Vehicle, str or path, optional
        The vehicle flown (default the thesis vehicle).
    engine : EngineOptions, optional
        How the engine steps the flights (:class:`~lvctrl.sim._engine.options.EngineOptions`; its
        ``points_per_hold`` the records').

    Returns
    -------
    SweepResult
        A row per sub-component frequency: isolated against hard-mounted.
    """
    veh = resolve_vehicle(vehicle)
    if veh.chain is not None:
        raise InputError(f"vehicle {veh.name!r} ({veh.source}) has an N-DoF [chain], whose payload springs are "
                         "its own; allowed: a five-component vehicle (sweep a [chain] spring by editing the file)")
    pts = []
    for f in freqs_hz:
        v = dataclasses.replace(veh, payload=dataclasses.replace(veh.payload, sub_freq_hz=float(f)))
        pts.append(({"sub_hz": float(f)}, passive_sweep_design(isolator_hz, damping_ratio), v))
    return SweepResult("sub", "sub_hz", tuple(_grid(pts, n_seeds, span_s, execution, engine=engine)),
                       check_seeds(n_seeds), tuple(span_s), _provenance(veh, n_seeds, span_s, engine))


def psd_crossover(result, lo_hz: float = 35.0, hi_hz: float = 120.0) -> float:
    """Where the passive payload PSD falls below the baseline's (thesis Fig 21), Hz.

    The ratio of Welch PSDs (averaged in 1/3-octave-wide moving windows) is
    searched, above the isolator, for its last downward crossing of 1.

    Parameters
    ----------
    result : VerificationResult
        A passive design's verification (its payload PSD against its baseline's).
    lo_hz, hi_hz : float
        The band searched, Hz.

    Returns
    -------
    float
        The crossover, Hz (NaN if none in the band).
    """
    f, ratio = result.records.transmission_ratio("payload", nperseg=1024)
    sel = (f >= lo_hz) & (f <= hi_hz)
    f, r = f[sel], np.log(ratio[sel])
    width = max(1, int(round(len(f) * 0.04)))
    smooth = np.convolve(r, np.ones(width) / width, mode="same")
    down = np.nonzero((smooth[:-1] > 0) & (smooth[1:] <= 0))[0]
    if down.size == 0:
        return float("nan")
    k = down[-1]
    return float(f[k] + (f[k + 1] - f[k]) * smooth[k] / (smooth[k] - smooth[k + 1]))


def sweep_crossover(freqs_hz, *, damping_ratio: float = 0.01, n_seeds: int = 1,
                    span_s=(0.0, 90.0), vehicle=None) -> SweepResult:
    """Where each passive isolator's payload PSD drops below the baseline's (Fig 21), Hz.

    Each flight is verified in this process (its PSD needs the whole record, which the
    studies' workers do not send back).

    Parameters
    ----------
    freqs_hz : sequence of float
        The isolator frequencies, Hz.
    damping_ratio : float
        Their damping ratio, in [0, 1).
    n_seeds : int
        Noise seeds 0 .. n_seeds-1, the same for every design.
    span_s : (float, float)
        The span flown, s.
    vehicle : Vehicle, str or path, optional
        The vehicle flown (default the thesis vehicle).

    Returns
    -------
    SweepResult
        A row per frequency with its crossover, Hz.
    """
    n_seeds = check_seeds(n_seeds)
    rows = []
    for f in freqs_hz:
        values = [psd_crossover(verify(passive_sweep_design(float(f), damping_ratio), seed=s,
                                       span_s=span_s, vehicle=vehicle, lateral=False))
                  for s in range(n_seeds)]
        st = Statistic.of(values)
        rows.append({"isolator_hz": float(f), "damping_ratio": float(damping_ratio),
                     "crossover_hz": st.mean, "crossover_hz_ci95": st.ci95,
                     "crossover_over_isolator": st.mean / float(f)})
    return SweepResult("crossover", "isolator_hz", tuple(rows), check_seeds(n_seeds), tuple(span_s),
                       _provenance(vehicle, n_seeds, span_s, None))
