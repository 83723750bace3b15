"""Studies over many designs and noise seeds: the comparison table.

Every design is flown through the same flight on the same noise realisations
(seeds 0 .. N-1), together with the baseline hard mount and, for each isolator
an active design uses, the passive isolator alone, so every "change vs" is a
paired comparison on identical noise.  Each statistic is reported as the mean
over the seeds with a 95 % confidence interval from Student's t
(:class:`~lvctrl.studies._runs.Statistic`).  The columns are made from the one list
of run metrics, :data:`lvctrl.sim._metrics.metrics.RUN_METRICS`.

>>> from lvctrl.design._controllers import shipped_design
>>> rows = compare([shipped_design("passive_30hz")], n_seeds=2, span_s=(20.0, 21.0), lateral=False,
...                execution=Execution(workers=1))
>>> rows[0].design, rows[0].verdict
('passive_30hz', 'stable')
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._provenance import provenance
from ..design._controllers import resolve_design
from ..design._files import Design, passive_design
from ..errors import InputError
from ..model._vehicle import resolve_vehicle
from ..sim._engine.options import EngineOptions, engine_options
from ..sim._loops.lateral import isolator_floor
from ..sim._metrics.metrics import LATERAL_SPECTRA, RUN_METRICS, SRS_POINTS_PER_HOLD, percent_change
from ..sim._verification.verify import baseline_design
from ._comparison import SCHEDULE_METRICS, Comparison, ComparisonRow
from ._mpe import environment_limit
from ._runs import (
    Execution,
    Statistic,
    batches,
    check_seeds,
    check_span,
    execute,
    execution_options,
    flatten,
    format_rows,
    inside_envelope,
    seed_statistics,
)

__all__ = ["compare", "seed_verdict", "passive_twin", "check_distinct_names", "SeedSpectra", "format_srs"]


#: The metrics a lateral run gives (what a design without a lateral controller shares).
def _lateral_keys() -> frozenset:
    return frozenset(m.name for m in RUN_METRICS if m.axis == "lateral")


@dataclass(frozen=True)
class SeedSpectra:
    """Shock response spectra of one design over the seeds: ``freq_hz``; per component the
    mean spectrum over the seeds (g) and the :class:`~lvctrl.studies._runs.Statistic` of each seed's peak."""

    design: str
    window_s: tuple
    q: float
    freq_hz: np.ndarray = field(repr=False)
    mean_g: dict = field(repr=False)
    peak_g: dict = field(repr=False)
    #: per component every seed's spectrum (seeds x frequencies, g): for limits over flights
    seeds_g: dict = field(default=None, repr=False)

    @classmethod
    def of(cls, design: str, flights: list[dict], window_s, q: float, fs: float) -> "SeedSpectra":
        from ..sim._metrics.metrics import SPECTRA_COMPONENTS, SRS_TOP_HZ, srs_frequencies

        ok = [f for f in flights if f"{SPECTRA_COMPONENTS[0]}_srs_g" in f]
        mean, peak, every = {}, {}, {}
        for c in SPECTRA_COMPONENTS:
            v = np.array([f[f"{c}_srs_g"] for f in ok])
            mean[c], peak[c], every[c] = v.mean(axis=0), Statistic.of(v.max(axis=1)), v
        return cls(design, tuple(window_s), q, srs_frequencies(fs, f_hi_hz=SRS_TOP_HZ), mean, peak, every)


def format_srs(spectra: list, markdown: bool = False) -> str:
    """Per design (the first the baseline): each component's SRS peak over the seeds (mean ±
    95 % interval) and the natural frequency where the mean spectrum peaks."""
    from ..sim._metrics.metrics import SPECTRA_COMPONENTS

    s0 = spectra[0]
    head = ["design"] + [h for c in SPECTRA_COMPONENTS for h in (f"{c} SRS peak g", "at Hz")]
    body = [[s.design] + [x for c in SPECTRA_COMPONENTS
                          for x in (s.peak_g[c].text(".2f"), f"{s.freq_hz[int(np.argmax(s.mean_g[c]))]:.1f}")]
            for s in spectra]
    title = (f"# SRS {s0.window_s[0]:g}-{s0.window_s[1]:g} s (absolute acceleration, Q = {s0.q:g}, "
             f"{s0.freq_hz[0]:.3g}-{s0.freq_hz[-1]:.3g} Hz): each seed's peak, mean ± 95 % interval")
    return "\n".join([title] + format_rows(head, body, markdown=markdown))


def passive_twin(design: Design) -> Design:
    """The same isolator with no controller (:func:`lvctrl.design._files.passive_design`)."""
    iso = design.isolator
    return passive_design(iso.freq_hz, iso.damping_ratio, name=f"passive@{iso.freq_hz:g}Hz",
                          description=f"{design.name}'s isolator, passive", design_time_s=design.design_time_s,
                          source="<passive twin>")


def seed_verdict(flights: list[dict]) -> tuple[str, float | None]:
    """(verdict, first frozen-unstable instant) of a design over its flights (each a
    :func:`~lvctrl.studies._runs.run` result): ``stable`` when every flight is, else each
    finding's code with the number of flights that have it (the frozen loop's from its first
    unstable instant, the same for every flight).

    Parameters
    ----------
    flights : list of dict
        The :func:`~lvctrl.studies._runs.run` results of one design's seeds.

    Returns
    -------
    (str, float or None)
        ``stable``, or each finding with its count; the first frozen-unstable instant, s.
    """
    counts, first = {}, {}
    for f in flights:
        for code, t in list(f.get("findings", ())) + list(f.get("lateral_findings", ())):
            counts[code] = counts.get(code, 0) + 1
            if t is not None:
                first[code] = min(first.get(code, t), t)
    if not counts:
        return "stable", None
    n = len(flights)
    parts = [f"{code} {k}/{n}" + (f" from {first[code]:.2f} s" if code.endswith("UNSTABLE") else "")
             for code, k in counts.items()]
    unstable = [first[c] for c in counts if c.endswith("UNSTABLE") and c in first]
    return ", ".join(parts), (min(unstable) if unstable else None)


def _lateral_plan(designs: list, base, lateral: bool, mpe: bool) -> tuple[dict, set]:
    """``(lateral_of, flies_lateral)``: a design without a lateral controller flies the same
    lateral run as any other on its isolator, so one of them (``lateral_of[key]``) flies it and
    the others take its numbers; ``flies_lateral`` the ids of the designs that fly one (the
    baseline too with ``mpe``: the lateral MPE, payload_lateral, beside its own)."""
    lateral_of = {}
    for d in designs:
        lateral_of.setdefault(_lateral_key(d), d)
    flies = {id(d) for d in lateral_of.values()} if lateral else set()
    if lateral and mpe:
        flies.add(id(base))
    return lateral_of, flies


def _copy_shared_lateral(designs: list, by: dict, lateral_of: dict) -> None:
    """Give each design that did not fly its lateral run the numbers of the one that did
    (:func:`_lateral_plan`), seed by seed."""
    lateral_keys = _lateral_keys()
    for d in designs:
        source = lateral_of[_lateral_key(d)]
        if source is not d:
            for mine, theirs in zip(by[id(d)], by[id(source)]):
                mine.update({k: v for k, v in theirs.items()
                             if k in lateral_keys or k in ("lateral_diverged", "lateral_findings")
                             or k.startswith(tuple(LATERAL_SPECTRA))})


def _row_stats(mine: list, base: list, twin: list, lateral: bool) -> dict:
    return seed_statistics(mine, [m for m in RUN_METRICS if lateral or m.axis != "lateral"],
                           {"baseline": base, "passive": twin})


def _lateral_key(design: Design):
    """What a design's lateral run depends on: its isolator, unless it has a lateral controller."""
    return id(design) if design.lateral is not None else design.isolator


def _check_mpe(mpe) -> tuple | None:
    """``compare``'s ``mpe`` as (probability, confidence), or None (False)."""
    if mpe is False or mpe is None:
        return None
    if mpe is True:
        return MPE_LEVEL
    try:
        p, c = (float(v) for v in mpe)
    except (TypeError, ValueError):
        raise InputError(f"mpe: got {mpe!r}; allowed: False, True (P95/50) or (probability, confidence), "
                         "each in (0, 1)") from None
    return p, c


#: the maximum predicted environment ``compare(mpe=True)`` gives: P95/50 (NASA-HDBK-7005)
MPE_LEVEL = (0.95, 0.5)


def _check_extras(n_seeds: int, span: tuple, mpe: tuple | None, srs_window, srs_q: float):
    """Check the MPE and SRS options before anything flies; the SRS window as floats (or None)."""
    if mpe is not None:
        from ._mpe import tolerance_factor

        tolerance_factor(max(n_seeds, 2), *mpe)
        if n_seeds < 2:
            raise InputError(f"n_seeds: got {n_seeds}; allowed: at least 2 with mpe (a limit over flights)")
    if srs_window is None:
        return None
    from .._validation import check_positive
    from ..sim._verification.results import check_window

    window = (float(srs_window[0]), float(srs_window[1]))
    check_window(*window, span, "srs_window")
    check_positive("srs_q", srs_q)
    return window


def compare(designs, *, n_seeds: int = 4, span_s=(0.0, 90.0), execution: Execution | None = None,
            lateral: bool = True,
            vehicle=None, mpe: bool | tuple = False, srs_window=None, srs_q: float = 10.0,
            engine: EngineOptions | None = None) -> Comparison:
    """The comparison table of ``designs`` over ``n_seeds`` noise realisations.

    Parameters
    ----------
    designs : sequence of Design or paths
    n_seeds : int
        Number of noise seeds (0 .. n_seeds-1), the same for every design.
    span_s : (float, float)
    execution : Execution, optional
        Where and how the flights run (:class:`~lvctrl.studies._runs.Execution`: local
        processes, default every core; a Dask cluster; a progress bar).
    lateral : bool
        Also fly each design's lateral model (:mod:`lvctrl.sim._loops.lateral`) on the
        same noise: peak payload-top displacement against the fairing envelope,
        and its isolator modes against the GN&C floor.
    vehicle : Vehicle or path, optional
        The vehicle every design, its controller and the baseline are built and
        flown on (default: the thesis vehicle).
    mpe : bool or (float, float)
        Also the maximum predicted environments: each design's and the baseline's
        flights keep their band spectra and every row gets the P95/50 limits (True), or those
        of ``(probability, confidence)``, each in (0, 1)
        (:func:`lvctrl.studies._mpe.environment_limit`), as ``row.mpe`` and ``row.baseline_mpe``.
    srs_window : (float, float), optional
        Also each design's and the baseline's shock response spectra over this window
        (s), at quality factor ``srs_q``, over the seeds (``row.srs``, ``row.baseline_srs``:
        ``SeedSpectra``).
    srs_q : float
        The shock spectra's quality factor.
    engine : EngineOptions, optional
        How the engine steps the flights (:class:`~lvctrl.sim._engine.options.EngineOptions`): with
        ``points_per_hold`` 8 (or 2 .. 32) the band spectra come from records at that many times
        400 Hz (the RMS is the continuous signals' whatever it is).

    Returns
    -------
    Comparison
        A list of :class:`~lvctrl.studies._comparison.ComparisonRow`, one per design, in order
        (``.summary()`` the table, ``.to_csv``, ``.to_pandas``, ``.plot``): each run metric's
        mean and 95 % half-width over the seeds, its change against the baseline and the
        passive twin, the verdict, and with ``lateral`` the envelope and GN&C floor checks.
    """
    veh = resolve_vehicle(vehicle)
    if isinstance(designs, (str, Path, Design)):
        raise InputError(f"designs: got one design ({designs!s:.60}); allowed: a list of designs or design files")
    designs = [resolve_design(d, veh) for d in designs]
    if not designs:
        raise InputError("designs: got none; allowed: one or more design files (designs/*.toml)")
    check_distinct_names(designs)
    span = check_span(span_s, veh)
    n_seeds = check_seeds(n_seeds, 1 + len({d.isolator for d in designs}) + len(designs), span)
    base = baseline_design(veh)
    twins = {}
    for d in designs:
        twins.setdefault(d.isolator, passive_twin(d))
    runs = [base] + list(twins.values()) + designs
    level = _check_mpe(mpe)
    mpe = level is not None
    srs_window = _check_extras(n_seeds, span, level, srs_window, srs_q)
    engine = engine_options(engine)
    lateral_of, flies_lateral = _lateral_plan(designs, base, lateral, mpe)
    # the design and the baseline keep their spectra (MPE, SRS); the passive twins do not
    kept = {id(base)} | {id(d) for d in designs}
    # each design's seeds fly together (one set of transitions), split over the workers
    execution = execution_options(execution)
    tasks = [run for d in runs for run in batches(
        d, n_seeds, span, veh, lateral=id(d) in flies_lateral, workers=execution.workers,
        spectra=mpe and id(d) in kept, engine=engine, srs_window=srs_window if id(d) in kept else None,
        srs_q=srs_q)]
    by = {}
    for task, _, r in flatten(tasks, execute(tasks, execution)):
        by.setdefault(id(task.design), []).append(r)
    if lateral:
        _copy_shared_lateral(designs, by, lateral_of)
    rows = []
    def made(d):
        return provenance(d, veh, seeds=range(n_seeds), span_s=span, engine=engine)

    base_mpe = (dataclasses.replace(environment_limit(base.name, by[id(base)], span, *level), provenance=made(base))
                if mpe else None)
    fs = max(engine.points_per_hold, SRS_POINTS_PER_HOLD) / veh.environment.sample_time_s  # the shock spectra's records

    def shock(d):
        return None if srs_window is None else SeedSpectra.of(d.name, by[id(d)], srs_window, srs_q, fs)
    for d in designs:
        mine = by[id(d)]
        twin = by[id(twins[d.isolator])]
        ctrl = d.controller_type + (f" + lateral {d.lateral.controller_type}" if d.lateral else "")
        extra = {}
        if lateral:
            extra = {"envelope_m": veh.lateral.envelope_m, "envelope_ok": inside_envelope(mine, veh),
                     "floor": isolator_floor(d, span, veh)}
        verdict, unstable_from = seed_verdict(mine)
        rows.append(ComparisonRow(
            design=d.name, controller=ctrl, isolator_hz=d.isolator.freq_hz, n_seeds=n_seeds,
            stats=_row_stats(mine, by[id(base)], twin, lateral),
            verdict=verdict, frozen_unstable_from_s=unstable_from,
            diverged_runs=int(sum(r["diverged"] or r.get("lateral_diverged", False) for r in mine)),
            mpe=dataclasses.replace(environment_limit(d.name, mine, span, *level), provenance=made(d)) if mpe else None,
            baseline_mpe=base_mpe, srs=shock(d), baseline_srs=shock(base), **extra,
            **_against_fixed(d, designs, by),
            provenance=made(d)))
    return Comparison(rows)


def check_distinct_names(designs: list) -> None:
    """A ``ValueError`` naming the files when two of ``designs`` share a name: a table row, a
    CSV line and an output file are named after the design."""
    seen = {}
    for d in designs:
        if d.name in seen:
            raise InputError(f"designs: got two designs named {d.name!r} ({seen[d.name]} and {d.source}); allowed: "
                             "designs of distinct names (each names its row and its files: rename one)")
        seen[d.name] = d.source


def _fixed_twin(design: Design, designs: list):
    """The design of ``designs`` that is ``design`` without its gain schedule, or None."""
    if not design.schedule:
        return None

    def body(d: Design) -> tuple:  # what makes the design, but for its name, words and schedule
        return (d.design_time_s, d.isolator, d.sensor, d.actuator, d.controller_type, d.controller, d.lateral)

    for other in designs:
        if not other.schedule and body(other) == body(design):
            return other
    return None


def _against_fixed(design: Design, designs: list, by: dict) -> dict:
    """``fixed_twin`` and ``vs_fixed`` of a scheduled design's row (empty if it has no twin here)."""
    twin = _fixed_twin(design, designs)
    if twin is None:
        return {}
    mine, theirs = by[id(design)], by[id(twin)]
    return {"fixed_twin": twin.name,
            "vs_fixed": {m: Statistic.of(percent_change([r[m] for r in mine], [r[m] for r in theirs]))
                         for m in SCHEDULE_METRICS}}


