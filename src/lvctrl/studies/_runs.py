"""Independent (design, seed, span, vehicle) flights, run locally or on a Dask cluster.

Every study (comparison table, sweeps, the reproduction) is a list of such runs;
each returns the :data:`lvctrl.sim._metrics.metrics.RUN_METRICS` of its flight (axial, and
lateral when asked), so the studies only aggregate.  Runs go to every local core
by default (a ``multiprocessing.Pool``, kept between calls in a session and terminated at
once on Ctrl-C, one BLAS thread each via
``threadpoolctl``: the matrices are 30 x 30, so threads only contend), serially
with ``workers=1``, or to a Dask cluster; the results do not depend on which.
"""

from __future__ import annotations

import atexit
import os
import warnings
from dataclasses import dataclass

import numpy as np
from scipy import special

from .._outputs import Progress, number
from .._validation import check_count
from ..errors import InputError
from ..model._vehicle import resolve_vehicle
from ..sim._engine.options import EarlyStop, EngineOptions, engine_options
from ..sim._engine.samples import seeds_draws, span_flight, span_indices
from ..sim._metrics.metrics import (
    LATERAL_SPECTRA,
    SPECTRA_COMPONENTS,
    SRS_POINTS_PER_HOLD,
    SRS_TOP_HZ,
    band_spectra,
    change_key,
    interface_masses,
    metric_records,
    percent_change,
    run_metrics,
    srs,
    srs_frequencies,
    srs_lead_s,
)
from ..sim._verification.flying import fly_seeds
from ..sim._verification.verdict import MAX_SATURATED_FRACTION, loop_findings

__all__ = ["Statistic", "seed_statistics", "Run", "run", "Execution", "execution_options", "execute", "check_seeds",
           "check_span", "batches", "fly_designs", "BATCH_SEED_HOLDS", "MAX_WORKERS",
           "flight_srs", "format_rows", "usable_workers", "shutdown_workers", "terminate_workers", "worker_pool",
           "dask_client", "parallel_map", "inside_envelope", "flight_srs_frequencies", "saturation_stop"]


@dataclass(frozen=True)
class Statistic:
    """Mean over seeds with the half-width of its 95 % confidence interval.

    Student's t: ``t_{0.975, N-1} s / sqrt(N)``; no interval (NaN) for one seed.

    Attributes
    ----------
    mean : float
        The mean over the seeds, in the metric's unit.
    ci95 : float
        The half-width of its 95 % confidence interval, the same unit.

    >>> Statistic.of([1.0, 2.0, 3.0]).text(".2f")
    '2.00 ± 2.48'
    """

    mean: float
    ci95: float

    @classmethod
    def of(cls, values) -> "Statistic":
        v = np.asarray(values, dtype=float)
        if v.size == 0:
            return cls(float("nan"), float("nan"))
        if v.size == 1:
            return cls(float(v[0]), float("nan"))
        half = special.stdtrit(v.size - 1, 0.975) * v.std(ddof=1) / np.sqrt(v.size)
        return cls(float(v.mean()), float(half))

    def scaled(self, k: float) -> "Statistic":
        """The same statistic of ``k`` times the values.

        Parameters
        ----------
        k : float
            The factor (a unit change).

        Returns
        -------
        Statistic
            ``k`` times the mean and the half-width.
        """
        return Statistic(k * self.mean, k * self.ci95)

    def text(self, fmt: str = ".4f") -> str:
        """``mean ± ci95`` (the mean alone for one seed; ``n/a`` for no finite value).

        Parameters
        ----------
        fmt : str
            The numbers' format (``.4f``).

        Returns
        -------
        str
            The text.
        """
        if not np.isfinite(self.ci95):
            return number(self.mean, fmt)
        return f"{number(self.mean, fmt)} ± {number(self.ci95, fmt)}"


@dataclass(frozen=True)
class Run:
    """Flights to fly: a design on its seeds (flown together through one set of transitions)
    over a span, on a vehicle (None: the thesis's).

    ``seeds`` is a tuple of seed numbers, the one type the seeds have from the command line's
    count (``--seeds N``: ``range(N)``) to the engine's draws.

    Attributes
    ----------
    design : Design
        The design flown.
    seeds : tuple of int
        The seed numbers.
    span_s : (float, float)
        The span, s of flight.
    vehicle : Vehicle or None
        The vehicle (None: the thesis's).
    lateral : bool
        Also the lateral loop.
    spectra, engine, srs_window, early
        As below.
    srs_q : float
        The shock spectra's quality factor.
    """

    design: object
    #: the seed numbers (:func:`lvctrl.sim._engine.samples.seeds_draws`), flown together
    seeds: tuple
    span_s: tuple
    vehicle: object = None
    lateral: bool = False
    #: also each flight's band spectra (:func:`lvctrl.sim._metrics.metrics.band_spectra`, for the MPE)
    spectra: bool = False
    #: how the engine steps the flight (:class:`~lvctrl.sim._engine.options.EngineOptions`: the records'
    #: points per hold, the coefficient refresh)
    engine: EngineOptions = EngineOptions()
    #: also each flight's shock response spectra over this window (s) at quality factor
    #: ``srs_q``: ``<component>_srs_g`` (:func:`flight_srs`)
    srs_window: tuple | None = None
    srs_q: float = 10.0
    #: when the axial flights stop before the span's end (:class:`~lvctrl.sim._engine.options.EarlyStop`;
    #: a search's: :func:`saturation_stop` holds at the force limit, and its bar): a stopped
    #: flight's metrics are then not results, and no seed's lateral run is flown
    early: EarlyStop | None = None

    def __post_init__(self):
        if not (isinstance(self.seeds, tuple) and self.seeds
                and all(isinstance(s, (int, np.integer)) and not isinstance(s, bool) and s >= 0 for s in self.seeds)):
            raise InputError(f"seeds: got {self.seeds!r}; allowed: a non-empty tuple of seed numbers >= 0")


def seed_statistics(flights: list[dict], metrics, against: dict | None = None) -> dict:
    """The studies' one aggregator: each run metric's :class:`Statistic` over the seeds'
    ``flights`` (:func:`run` results), and for each paired one
    (:attr:`lvctrl.sim._metrics.metrics.RunMetric.paired`) its per-seed change, %, against each of
    ``against`` (label -> the reference's flights on the same seeds), named
    :func:`~lvctrl.sim._metrics.metrics.change_key`.

    >>> from lvctrl.sim._metrics.metrics import RUN_METRICS
    >>> payload = [m for m in RUN_METRICS if m.name == "payload_rms_g"]
    >>> st = seed_statistics([{"payload_rms_g": 0.5}, {"payload_rms_g": 0.3}], payload,
    ...                      {"baseline": [{"payload_rms_g": 1.0}, {"payload_rms_g": 1.0}]})
    >>> round(st["payload_rms_g"].mean, 3), round(st["payload_change_vs_baseline_pct"].mean, 3)
    (0.4, -60.0)
    """
    out = {}
    for m in metrics:
        v = np.array([f[m.name] for f in flights])
        out[m.name] = Statistic.of(v)
        if m.paired:
            for label, ref in (against or {}).items():
                out[change_key(m, label)] = Statistic.of(percent_change(v, np.array([r[m.name] for r in ref])))
    return out


#: The most noise seeds a study flies (each design, its baseline and passive twin on every one).
MAX_SEEDS = 100_000
#: What one 90 s flight (axial and lateral) costs a core on the batched path, s: measured by
#: ``lvctrl compare designs/pid_32hz.toml --seeds 200 --mpe`` (600 flights in 11.1 s on 2 cores).
FLIGHT_CORE_S = 0.037


def check_seeds(n_seeds, flights_per_seed: int = 1, span_s=(0.0, 90.0)) -> int:
    """The number of seeds as an int from 1 to ``MAX_SEEDS``, or a ``ValueError`` naming
    ``n_seeds`` (with more, what the study would cost: ``flights_per_seed`` flights of ``span_s``
    per seed at ``FLIGHT_CORE_S`` a core)."""
    try:
        n = int(n_seeds)
    except (TypeError, ValueError, OverflowError):
        n = 0
    if n < 1 or n != n_seeds:
        raise InputError(f"n_seeds: got {n_seeds!r}; allowed: an integer >= 1")
    if n > MAX_SEEDS:
        span = float(span_s[1]) - float(span_s[0])
        cost = n * flights_per_seed * FLIGHT_CORE_S * span / 90.0 / (os.cpu_count() or 1)
        raise InputError(f"n_seeds: got {n}: {n * flights_per_seed:.3g} flights, about {cost / 86400:.3g} days on "
                         f"this machine's {os.cpu_count() or 1} cores; allowed: at most {MAX_SEEDS}")
    return n


def check_span(span_s, vehicle) -> tuple:
    """``span_s`` as two floats on the vehicle's sample grid (a ``ValueError`` otherwise)."""
    veh = resolve_vehicle(vehicle)
    span_indices(span_s, veh, veh.environment.sample_time_s)
    return tuple(float(v) for v in span_s)


def saturation_stop(span_s, vehicle=None) -> int:
    """The holds at the force limit after which a flight over ``span_s`` is SATURATED for
    good: more than :data:`~lvctrl.sim._verification.verdict.MAX_SATURATED_FRACTION` of the
    span's holds (the verdict's rule), what a search's
    :class:`~lvctrl.sim._engine.options.EarlyStop` stops at.

    Parameters
    ----------
    span_s : (float, float)
        The span, s, on the hold grid.
    vehicle : Vehicle, str or path, optional
        Whose hold (default the thesis's).

    Returns
    -------
    int
        The count of holds (``EarlyStop.saturated_holds``).

    >>> saturation_stop((0.0, 90.0))    # 5 % of 36 000 holds of 1/400 s
    1800
    """
    veh = resolve_vehicle(vehicle)
    k0, k1 = span_indices(span_s, veh, veh.environment.sample_time_s)
    return int(MAX_SATURATED_FRACTION * (k1 - k0))


def run(task: Run):
    """Fly one :class:`Run`: per seed, the axial metrics (and the lateral ones with
    ``task.lateral``) and whether each axis diverged, the seeds flown together by
    :func:`lvctrl.sim._engine.engine.simulate_many`.

    Parameters
    ----------
    task : Run
        The design, seeds, span, vehicle and what to record.

    Returns
    -------
    list of dict
        The run metrics, ``diverged`` and ``findings`` of each seed, in the order of ``task.seeds``.
    """
    veh = resolve_vehicle(task.vehicle)
    ts = veh.environment.sample_time_s
    k0, k1 = span_indices(task.span_s, veh, ts)
    t0 = k0 * ts
    flight, samples = span_flight(veh, k0, k1)
    draws = seeds_draws(k0, k1, task.seeds)
    recs, lrecs = fly_seeds(task.design, flight, draws, t0, samples=samples, lateral=task.lateral,
                            records=metric_records("axial"),
                            srs_window=task.srs_window, srs_q=task.srs_q,
                            early=task.early, engine=task.engine)
    g0 = veh.earth.g0_m_s2
    limited = task.design.actuator.limit_n is not None
    out = [{**run_metrics(r, g0, "axial"), "diverged": r.diverged_at_s is not None,
            "findings": [] if r.abandoned_at_s is not None else [(f.code, f.t_s) for f in
                                                                 loop_findings(r, limited=limited)],
            **({"settled_at_s": r.settled_at_s} if task.early and task.early.saturated_holds is not None else {}),
            **({"abandoned_at_s": r.abandoned_at_s} if task.early is not None else {})}
           for r in recs]
    if task.spectra:
        for o, r in zip(out, recs):
            o.update(band_spectra(r, g0, interface_kg=interface_masses(veh)) if r.diverged_at_s is None else {})
    if task.srs_window is not None:
        for o, r in zip(out, recs):
            o.update(flight_srs(r, g0, task.srs_window, task.srs_q)
                     if r.diverged_at_s is None and r.settled_at_s is None and r.abandoned_at_s is None else {})
    if lrecs[0] is not None:
        for o, lrec in zip(out, lrecs):
            o.update(run_metrics(lrec, g0, "lateral"), lateral_diverged=lrec.diverged_at_s is not None,
                     lateral_findings=[(f.code, f.t_s) for f in loop_findings(lrec, lateral=True, limited=limited)])
            if task.spectra and lrec.diverged_at_s is None and "bands_hz" in o:  # the lateral MPE's
                o.update({k: v for k, v in band_spectra(lrec, g0, np.asarray(o["bands_hz"]),
                                                        components=LATERAL_SPECTRA).items() if k != "bands_hz"})
    return out


def inside_envelope(flights: list[dict], vehicle) -> bool:
    """Whether every one of the flights (:func:`run` results with their lateral run) kept the
    payload top inside the vehicle's fairing envelope and did not diverge laterally."""
    env = vehicle.lateral.envelope_m
    return all(f["peak_payload_top_m"] <= env and not f["lateral_diverged"] for f in flights)


def flight_srs_frequencies(sample_time_s: float, points_per_hold: int = 1):
    """The natural frequencies (Hz) of :func:`flight_srs`'s spectra of a :class:`Run` at
    ``points_per_hold``: its shock records are at least ``SRS_POINTS_PER_HOLD`` points a
    hold."""
    return srs_frequencies(max(points_per_hold, SRS_POINTS_PER_HOLD) / sample_time_s, f_hi_hz=SRS_TOP_HZ)


def flight_srs(rec, g0_m_s2: float, window_s: tuple, q: float = 10.0) -> dict:
    """One flight's absolute-acceleration SRS (g) of :data:`~lvctrl.sim._metrics.metrics.SPECTRA_COMPONENTS`'
    relative accelerations over ``window_s``, as :meth:`lvctrl.sim._verification.results.VerificationResult.srs`
    takes them (the dense records over the window and its lead-in, from rest at their start,
    the peak over the window): ``<component>_srs_g`` lists over
    :func:`~lvctrl.sim._metrics.metrics.srs_frequencies` to ``lvctrl.sim._metrics.metrics.SRS_TOP_HZ``."""
    out = {}
    for c in SPECTRA_COMPONENTS:
        t, x = rec.window(f"a_{c}_m_s2")
        fs = (rec.nodes.shape[1] - 1) / float(rec.t_s[1] - rec.t_s[0])
        begin = int(np.searchsorted(t, window_s[0] - srs_lead_s(q) - 1e-9))
        first, end = int(np.searchsorted(t, window_s[0])) - begin, int(np.searchsorted(t, window_s[1], side="right"))
        f = srs_frequencies(fs, f_hi_hz=SRS_TOP_HZ)
        out[f"{c}_srs_g"] = (srs(x[begin:end] / g0_m_s2, fs, f, q, from_rest=True, peak_from=first)[1]).tolist()
    return out


def format_rows(head: list[str], body: list[list[str]], *, markdown: bool = False) -> list[str]:
    """The lines of a table of text cells: GitHub Markdown, or fixed-width columns
    (left-aligned, as wide as their widest cell) under a dashed rule.

    >>> format_rows(["a", "bb"], [["1", "2"]], markdown=True)
    ['| a | bb |', '|---|---|', '| 1 | 2 |']
    >>> format_rows(["a", "bb"], [])  # no rows: the header alone
    ['a  bb', '-  --']
    """
    if markdown:
        return (["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
                + ["| " + " | ".join(row) + " |" for row in body])
    widths = [max([len(h)] + [len(row[i]) for row in body]) for i, h in enumerate(head)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    return [fmt.format(*head), fmt.format(*("-" * w for w in widths))] + [fmt.format(*row) for row in body]


_LIMITS = None  # the worker's threadpool limit, kept alive for the worker's lifetime


def _one_blas_thread():
    """Worker initializer: one BLAS thread (the matrices are 30 x 30, so threads only
    contend), and Ctrl-C left to the parent, which cancels the runs (a worker would
    otherwise print its own traceback)."""
    import signal

    from threadpoolctl import threadpool_limits

    global _LIMITS
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, [signal.SIGINT])  # blocked from birth (worker_pool): now ignored
    _LIMITS = threadpool_limits(limits=1)


def dask_client(scheduler):
    """``(client, own)``: a ``dask.distributed.Client`` given (``own`` False), or one connected
    to the address ``scheduler`` (``own`` True: the caller closes it)."""
    try:
        from dask.distributed import Client
    except ImportError:  # pragma: no cover - the cluster extra is not installed
        raise InputError(f"scheduler: got {scheduler!r}; allowed: with dask.distributed installed "
                         "(pip install 'lvctrl[cluster]')") from None
    if isinstance(scheduler, Client):
        return scheduler, False
    try:
        return Client(str(scheduler), timeout="5s"), True
    except (OSError, TimeoutError) as err:
        raise InputError(f"scheduler: got {scheduler!r}, which does not answer ({err}); allowed: a reachable "
                         "Dask scheduler's address or a dask.distributed.Client") from None


#: the most worker processes a study or a search asks for (each holds its own flights in memory)
MAX_WORKERS = 1024


@dataclass(frozen=True)
class Execution:
    """Where and how a study's work runs: the one option object of every entry point that
    spreads its flights (``execution=`` of :func:`lvctrl.compare
    <lvctrl.studies._compare.compare>`, :func:`lvctrl.specs <lvctrl.studies._specs.specs>`, the
    sweeps and the studies; :class:`~lvctrl.studies._search.SearchOptions` holds one for the
    tuners).  The work's results do not depend on it.

    Parameters
    ----------
    workers : int, optional
        Local processes (None: every core, at most one per batch of runs; 1: this process).
    scheduler : str or dask.distributed.Client, optional
        A Dask cluster (its address or a client) the runs go to instead of local processes.
    progress : bool
        A progress bar on stderr.
    """

    workers: int | None = None
    scheduler: object = None
    progress: bool = False

    def __post_init__(self):
        if self.workers is not None:
            check_count("workers", self.workers, 1, MAX_WORKERS)
        if not isinstance(self.progress, bool):
            raise InputError(f"progress: got {self.progress!r}; allowed: True, False")


def execution_options(execution) -> Execution:
    """``execution`` checked: an :class:`Execution` (None: the default one), or an InputError
    naming what was given."""
    if execution is None:
        return Execution()
    if not isinstance(execution, Execution):
        raise InputError(f"execution: got {type(execution).__name__}; allowed: an Execution(workers=..., "
                         "scheduler=..., progress=...) or None")
    return execution


def execute(tasks: list[Run], execution: Execution | None = None) -> list[dict]:
    """:func:`run` every task, in order: on the Dask cluster, serially (``workers=1``), or on
    local processes (default: every core the tasks can use), as ``execution`` says.

    Parameters
    ----------
    tasks : list of Run
        The runs.
    execution : Execution, optional
        Where and how they run.

    Returns
    -------
    list
        Each task's :func:`run` result, in order.
    """
    ex = execution_options(execution)
    workers, progress, scheduler = ex.workers, ex.progress, ex.scheduler
    if scheduler is not None:
        client, own = dask_client(scheduler)
        try:
            return parallel_map(run, tasks, client=client)
        finally:
            if own:
                client.close()
    workers = _worker_count(workers, len(tasks))
    if workers == 1 or len(tasks) == 1:
        from threadpoolctl import threadpool_limits

        with threadpool_limits(limits=1):
            return _collect(map(run, tasks), len(tasks), progress)
    pool = worker_pool(workers)
    try:
        return _collect(pool.imap(run, tasks), len(tasks), progress)
    except BaseException:  # Ctrl-C or a failed run: stop the workers, do not wait for their runs
        terminate_workers()
        raise


def parallel_map(func, items: list, *, workers: int = 1, client=None, chunksize: int | None = None) -> list:
    """``[func(x) for x in items]``, in order: on the Dask cluster of ``client``, on ``workers``
    of the session's processes (:func:`worker_pool`; a failure or Ctrl-C stops them without
    waiting for their runs; ``chunksize`` items sent at a time, default a quarter of a worker's
    share: 1 balances items of unequal cost), or here (one worker or one item)."""
    if client is not None:
        return client.gather(client.map(func, items, pure=False))
    if workers <= 1 or len(items) <= 1:
        return [func(x) for x in items]
    pool = worker_pool(workers)
    try:
        return pool.map(func, items, chunksize=chunksize or max(1, len(items) // (4 * workers)))
    except BaseException:
        terminate_workers()
        raise


#: the session's worker processes, by (count, environment): kept between calls (a notebook's
#: second ``compare`` does not start and import them again); stopped at exit, or terminated
#: when a call fails or is interrupted
_POOLS: dict = {}


def worker_pool(workers: int):
    """The session's pool of ``workers`` processes (``multiprocessing.Pool``, one BLAS thread
    each), started once; a new one if the environment changed since (the workers inherit it
    when they start: ``LVCTRL_CACHE_DIR``, thread settings)."""
    import multiprocessing
    import signal

    key = (workers, tuple(sorted(os.environ.items())))
    pool = _POOLS.get(key)
    if pool is None:
        shutdown_workers()
        # the workers are born with Ctrl-C blocked, so a terminal's Ctrl-C to the process group
        # before their initializer ignores it cannot interrupt them half-started (a traceback
        # each); the parent's own Ctrl-C waits, pending, until the pool is up
        old = signal.pthread_sigmask(signal.SIG_BLOCK, [signal.SIGINT])
        try:
            pool = _POOLS[key] = multiprocessing.Pool(workers, initializer=_one_blas_thread)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)
    return pool


def shutdown_workers() -> None:
    """Stop the worker processes :func:`execute` keeps between calls, after their runs (they
    stop at exit too)."""
    while _POOLS:
        pool = _POOLS.popitem()[1]
        pool.close()
        pool.join()


def terminate_workers() -> None:
    """Stop the worker processes at once, their runs abandoned (Ctrl-C, a failed run)."""
    while _POOLS:
        pool = _POOLS.popitem()[1]
        pool.terminate()
        pool.join()


# the pools are stopped before the interpreter tears its modules down (a pool collected during
# the teardown raises from its finaliser)
atexit.register(terminate_workers)


#: the most seed-holds a batch flies at once: 16 seeds of a 90 s span at 400 Hz.  A batch's largest
#: array, its axial records (5 a hold for a comparison's metrics), is then 23 MB, under glibc's 32 MiB
#: mmap threshold: the memory one batch frees is reused by the next, not mapped and faulted in anew
#: (issue 37: ``lvctrl compare designs/pid_32hz.toml --seeds 1000 --no-lateral`` 14.2 s and 1.77 GB a
#: process in two batches a design, 8.3 s and 225 MB in batches of 16; 12, 24 or 32 were slower)
BATCH_SEED_HOLDS = 16 * 36_000


def batches(design, n_seeds: int, span_s, vehicle, *, lateral: bool, workers: int | None,
            spectra: bool = False, engine: EngineOptions | None = None, srs_window: tuple | None = None,
            srs_q: float = 10.0) -> list[Run]:
    """The runs of one design over seeds 0 .. n_seeds-1, in as many batches as there are
    workers to share them (a batch is flown through one set of transitions), and more where a
    batch would fly over :data:`BATCH_SEED_HOLDS` seed-holds (its memory grows with its seeds;
    each seed's numbers are the same whatever batch it flies in)."""
    veh = resolve_vehicle(vehicle)
    k0, k1 = span_indices(span_s, veh, veh.environment.sample_time_s)
    parts = max(1, min(n_seeds, workers or (os.cpu_count() or 1)), -(-n_seeds * (k1 - k0) // BATCH_SEED_HOLDS))
    groups = np.array_split(np.arange(n_seeds), parts)
    return [Run(design, tuple(int(s) for s in g), span_s, vehicle, lateral, spectra, engine_options(engine),
                srs_window, srs_q) for g in groups if g.size]


def fly_designs(runs: list, n_seeds: int, span_s, *, execution=None, lateral: bool = False,
                engine: EngineOptions | None = None) -> list[list[dict]]:
    """Each ``(design, vehicle)`` of ``runs`` flown on seeds 0 .. n_seeds-1: its seeds' :func:`run`
    results, in order.  Each design's seeds fly in :func:`batches` of bounded memory (split for
    memory only: the designs share the workers), every batch through :func:`execute`."""
    groups = [batches(d, n_seeds, span_s, v, lateral=lateral, workers=1, engine=engine) for d, v in runs]
    results = execute([t for g in groups for t in g], execution)
    out, i = [], 0
    for g in groups:
        out.append([r for res in results[i:i + len(g)] for r in res])
        i += len(g)
    return out


def flatten(tasks: list[Run], results: list) -> list[tuple]:
    """(task, seed, metrics) for every seed of every run."""
    out = []
    for task, res in zip(tasks, results):
        out += [(task, s, r) for s, r in zip(task.seeds, res)]
    return out


def _worker_count(workers, tasks: int) -> int:
    """``workers`` checked and capped at the number of tasks and of cores (a warning when
    capped); None: every core the tasks can use."""
    cores = os.cpu_count() or 1
    if workers is None:
        return max(1, min(cores, tasks))
    workers = check_count("workers", workers, 1)
    cap = max(1, min(cores, tasks))
    if workers > cap:
        warnings.warn(f"workers: {workers} capped at {cap} ({tasks} runs, {cores} cores)", stacklevel=3)
    return min(workers, cap)


def usable_workers(workers) -> int:
    """``workers`` (an integer >= 1) capped at this machine's cores, with a warning when capped:
    more processes than cores only contend (and each holds its flights in memory)."""
    workers = check_count("workers", workers, 1)
    cores = os.cpu_count() or 1
    if workers > cores:
        warnings.warn(f"workers: {workers} capped at this machine's {cores} cores", stacklevel=3)
    return min(workers, cores)


def _collect(iterator, total: int, progress: bool) -> list:
    out = []
    line = Progress("runs", total, "runs", on=progress)
    try:
        for result in iterator:
            out.append(result)
            line.step()
    finally:
        line.close()
    return out
