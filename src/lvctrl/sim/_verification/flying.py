"""The one way a design is flown: its axial loop on N seeds, then its lateral loop in the
headroom the axial force leaves.

:func:`fly_seeds` is what :func:`lvctrl.sim._verification.verify.verify` (one seed or many), the studies'
runs (:func:`lvctrl.studies._runs.run`) and so the tuner fly; it records the shock spectra's
window densely (:func:`dense_srs_options`) and keeps the runs that do not depend on the
design's controller for the session (:func:`shared_run`: the baselines, a lateral run that
depends on the isolator alone).  :func:`simulate_designs` is one axis of it.

>>> from lvctrl.design._controllers import shipped_design
>>> from lvctrl.model._vehicle import resolve_vehicle
>>> from lvctrl.sim._engine.samples import seeds_draws, span_flight
>>> veh = resolve_vehicle(None)
>>> flight, samples = span_flight(veh, 8000, 8400)            # 20-21 s on the 1/400 s grid
>>> recs, lrecs = fly_seeds(shipped_design("passive_30hz"), flight, seeds_draws(8000, 8400, [0, 1]),
...                         20.0, samples=samples, lateral=True)
>>> len(recs), len(lrecs), recs[0]["actuator_n"].shape
(2, 2, (400,))
"""

from __future__ import annotations

import collections

import numpy as np

from ..._blas import one_blas_thread
from ...design._controllers import controller_realization
from ...design._files import Design
from ...errors import InputError
from ...flight._ascent import Flight
from ...model._vehicle import Vehicle
from .._engine.engine import simulate_law, simulate_many
from .._engine.loop import OPEN_LOOP
from .._engine.options import EarlyStop, EngineOptions, engine_options
from .._engine.records import SimulationRecord
from .._engine.sampled import SampledModel
from .._engine.samples import FlightSamples
from .._loops.axial import AxialModel
from .._loops.lateral import fly_lateral_many, lateral_model
from .._loops.nonlinear import is_hold_law
from .._metrics.metrics import SRS_POINTS_PER_HOLD, integrated_records, metric_records, srs_node_range

__all__ = ["fly_seeds", "fly_laterals", "simulate_design", "simulate_designs", "axial_model", "is_digital",
           "dense_srs_options", "shared_run", "clear_module_caches"]


def axial_model(design: Design, vehicle: Vehicle, controller=None) -> AxialModel:
    """The axial loop of ``design`` (``controller`` instead of its own): an
    :class:`~lvctrl.sim._loops.axial.AxialModel`, or with a digital controller (``dt > 0``) its open
    loop sampled by it (:class:`~lvctrl.sim._engine.sampled.SampledModel`)."""
    ctrl = controller_realization(design, vehicle=vehicle) if controller is None else controller
    if ctrl is not None and getattr(ctrl, "dt", 0.0) > 0:
        return SampledModel(AxialModel(design, vehicle, OPEN_LOOP), ctrl)
    return AxialModel(design, vehicle, ctrl if ctrl is not None else OPEN_LOOP)



def simulate_design(
    design: Design, flight: Flight, draws: np.ndarray, t0: float, *, axis: str = "axial",
    controller=None, gust=None, limits: np.ndarray | None = None,
    samples: FlightSamples | None = None, engine: EngineOptions | None = None,
    on_divergence: str = "stop", node_range: tuple | None = None,
) -> SimulationRecord:
    """Run one axis of one design over ``len(draws)`` holds from ``t0`` (s):
    :func:`simulate_designs` of one seed (``limits`` one per hold, N).

    Parameters
    ----------
    design : Design
        The design flown.
    flight : Flight
        The ascent.
    draws : numpy.ndarray, shape (n, 2)
        The standard-normal draws, one row per hold.
    t0 : float
        Start, s, on the hold grid.
    axis : {"axial", "lateral"}
        Which loop.
    controller : control.StateSpace, optional
        Flown instead of the design's (lvctrl's ``u = K y``).
    gust : Gust, optional
        The lateral gust (default the design's on the vehicle).
    limits : numpy.ndarray, shape (n,), optional
        The force limit in each hold, N (default axially the design's limit).
    samples : FlightSamples, optional
        The flight on this span's grid (computed if not given).
    engine : EngineOptions, optional
        How the engine steps the flight (:class:`~lvctrl.sim._engine.options.EngineOptions`).
    on_divergence : {"stop", "raise"}
        As :func:`lvctrl.sim._engine.engine.simulate`.
    node_range : (int, int), optional
        The holds whose records at ``engine.points_per_hold`` points are kept.

    Returns
    -------
    SimulationRecord
        The run's records.
    """
    draws = np.asarray(draws, dtype=float)
    return simulate_designs(design, flight, draws[None], t0, axis=axis, controller=controller,
                            gust=gust, limits=None if limits is None else np.asarray(limits)[None],
                            samples=samples, engine=engine, on_divergence=on_divergence,
                            node_range=node_range)[0]



@one_blas_thread
def simulate_designs(
    design: Design, flight: Flight, draws: np.ndarray, t0: float, *, axis: str = "axial",
    controller=None, gust=None, limits: np.ndarray | None = None, **engine_options,
) -> list[SimulationRecord]:
    """Run one axis of one design on the draws (N, n, 2) of N seeds from ``t0`` (s).

    Builds the axis's model (:class:`~lvctrl.sim._loops.axial.AxialModel` or
    :class:`~lvctrl.sim._loops.lateral.LateralModel`, on ``flight.vehicle``; ``controller``
    overrides the design's, ``gust`` the lateral gust) and runs it through
    :func:`lvctrl.sim._engine.engine.simulate_many` (``engine_options`` go there; its
    ``mean_squares`` default to the records whose RMS :data:`~lvctrl.sim._metrics.metrics.RUN_METRICS`
    report, so that they are the continuous signals').  Axially the design's force limit
    applies unless ``limits`` ((N, n) or (n,)) is given; laterally only ``limits`` does.

    Parameters
    ----------
    design : Design
        The design flown.
    flight : Flight
        The ascent.
    draws : numpy.ndarray, shape (N, n, 2)
        Each seed's standard-normal draws, one row per hold.
    t0 : float
        Start, s, on the hold grid.
    axis : {"axial", "lateral"}
        Which loop.
    controller : control.StateSpace, optional
        Flown instead of the design's (lvctrl's ``u = K y``).
    gust : Gust, optional
        The lateral gust (default the design's on the vehicle).
    limits : numpy.ndarray, shape (N, n) or (n,), optional
        The force limits, N per hold.
    **engine_options
        Passed to :func:`lvctrl.sim._engine.engine.simulate_many`.

    Returns
    -------
    list of SimulationRecord
        One per seed.
    """
    veh = flight.vehicle
    if axis == "axial":
        model = axial_model(design, veh, controller)
        if limits is None and model.limit is not None:
            limits = np.full(np.shape(draws)[1], float(model.limit))
    elif axis == "lateral":
        model = lateral_model(design, veh, controller, gust)
        if model.controller is None:
            limits = None
    else:
        raise InputError(f"axis: got {axis!r}; allowed: 'axial', 'lateral'")
    engine_options.setdefault("mean_squares", integrated_records(axis, engine_options.get("records")))
    if controller is None and gust is None:  # the design's own loop: its transitions kept for other seeds
        engine_options.setdefault("cache_key", ("design", axis, design))
    return simulate_many(model, flight, draws, t0, limits=limits, **engine_options)


_SHARED: collections.OrderedDict = collections.OrderedDict()
_SHARED_MAX = 32
#: the shared runs kept at most take this many bytes (the oldest are forgotten first)
_SHARED_MAX_BYTES = 768 * 2**20


def clear_module_caches() -> None:
    """Forget the runs shared across flights (the baselines, the lateral runs);
    :func:`lvctrl._caches.clear_caches` calls it."""
    _SHARED.clear()


def _record_bytes(rec) -> int:
    return sum(a.nbytes for a in vars(rec).values() if isinstance(a, np.ndarray))


def shared_run(key, run):
    """``run()`` (a record, or a list of records), remembered under ``key`` (None: not shared)
    for the rest of the session: the baselines on a seed or a chunk of seeds and a vehicle,
    a lateral run that depends on the isolator only.  At most ``_SHARED_MAX`` runs and
    ``_SHARED_MAX_BYTES`` are kept, the least recently used forgotten first."""
    if key is None:
        return run()
    if key in _SHARED:
        _SHARED.move_to_end(key)
        return _SHARED[key][0]
    out = run()
    recs = out if isinstance(out, list) else [out]
    for rec in recs:
        for arr in vars(rec).values():  # shared: nobody may change it
            if isinstance(arr, np.ndarray):
                arr.flags.writeable = False
    _SHARED[key] = (out, sum(_record_bytes(r) for r in recs))
    while len(_SHARED) > _SHARED_MAX or (len(_SHARED) > 1
                                          and sum(b for _, b in _SHARED.values()) > _SHARED_MAX_BYTES):
        _SHARED.popitem(last=False)
    return out


def is_digital(design: Design, vehicle: Vehicle, controller=None) -> bool:
    """Whether the axial loop flown (``controller`` instead of the design's) is closed by a
    digital controller (``dt > 0``): its records are the holds' samples only.  The design's own
    controller is the one :func:`~lvctrl.design._controllers.controller_realization` keeps for
    the session (built once: it can mean a Riccati solve)."""
    ctrl = controller_realization(design, vehicle=vehicle) if controller is None else controller
    return ctrl is not None and getattr(ctrl, "dt", 0.0) > 0


def dense_srs_options(engine: EngineOptions, srs_window, t0: float, hold_s: float, n: int,
                      q: float = 10.0) -> dict:
    """The engine keywords of a run whose shock spectra over ``srs_window`` (s; None: none) are
    wanted: ``{"engine": engine}``, and the records at ``lvctrl.sim._metrics.metrics.SRS_POINTS_PER_HOLD``
    points per hold over the window and its lead-in at quality factor ``q`` (``node_range``; the
    whole span if the records have several points per hold already): the flight's SRS, not the
    aliased mid-hold samples' (within 0.5 % of 32 points per hold)."""
    points = engine.points_per_hold
    if srs_window is None or points >= SRS_POINTS_PER_HOLD:
        return {"engine": engine}
    dense = engine.replace(points_per_hold=SRS_POINTS_PER_HOLD)
    if points > 1:
        return {"engine": dense}
    return {"engine": dense, "node_range": srs_node_range(srs_window, t0, hold_s, n, q)}


def fly_laterals(design: Design, flight: Flight, draws: np.ndarray, t0: float, *,
                 samples: FlightSamples | None = None, axial_forces_n: list | None = None,
                 controller=None, share_key=None, engine: EngineOptions | None = None,
                 records: tuple | None = None) -> list[SimulationRecord]:
    """The lateral runs of ``design`` beside N axial ones (:func:`lvctrl.sim._loops.lateral.fly_lateral_many`),
    kept for the session under ``share_key`` (None: not kept; a run without a lateral
    controller depends on the isolator alone).

    Parameters
    ----------
    design : Design
        The design flown.
    flight : Flight
        The ascent.
    draws : numpy.ndarray, shape (N, n, 2)
        The seeds' draws (those of the axial runs).
    t0 : float
        Start, s, on the hold grid.
    samples : FlightSamples, optional
        The flight on the span's grid.
    axial_forces_n : list of numpy.ndarray, optional
        Each seed's axial force, N: a lateral controller flies in the headroom it leaves.
    controller : StateSpaceRealization, optional
        Flown instead of the design's lateral controller.
    share_key : hashable, optional
        The key the runs are kept under (with the engine options and the records).
    engine : EngineOptions, optional
        How the engine steps the flight (:class:`~lvctrl.sim._engine.options.EngineOptions`).
    records : tuple of str, optional
        The records kept (default all).

    Returns
    -------
    list of SimulationRecord
        One per seed.
    """
    engine = engine_options(engine)
    key = None if share_key is None else ("laterals", share_key, engine, records)
    return shared_run(key, lambda: fly_lateral_many(design, flight, draws, t0, samples=samples,
                                                    axial_forces_n=axial_forces_n, controller=controller,
                                                    engine=engine, records=records))


def fly_seeds(design: Design, flight: Flight, draws: np.ndarray, t0: float, *,
              samples: FlightSamples | None = None, controller=None, lateral_controller=None,
              lateral: bool = False, records: tuple | None = None,
              srs_window: tuple | None = None, srs_q: float = 10.0, early: EarlyStop | None = None,
              share_lateral=None, engine: EngineOptions | None = None) -> tuple[list, list]:
    """Fly ``design`` on the draws of N seeds: the axial loop, then (with ``lateral``) the
    lateral one in the headroom each seed's axial force leaves; what every verification and
    study flies.

    Parameters
    ----------
    design : Design
        The design flown.
    flight : Flight
        The ascent.
    draws : numpy.ndarray, shape (N, n, 2)
        Each seed's standard-normal draws, one row per hold.
    t0 : float
        Start, s, on the hold grid.
    samples : FlightSamples, optional
        The flight on the span's grid (computed if not given).
    controller, lateral_controller : StateSpaceRealization, optional
        Flown instead of the design's (axial; lateral).  The axial one may be a law the
        engine steps once per hold (:func:`lvctrl.sim._loops.nonlinear.is_hold_law`: a nonlinear law,
        a digital controller of a period of several holds; one seed, records at mid-hold).
    lateral : bool
        Also the lateral loop.  Not when a seed's flight was stopped at its force limit
        or abandoned (``early``): its metrics are no results then.
    records : tuple of str, optional
        The axial records kept (default all); given, the lateral run keeps what the lateral
        run metrics read (:func:`lvctrl.sim._metrics.metrics.metric_records`), else all of its.
    srs_window : (float, float), optional
        The axial records dense over this window, s (:func:`dense_srs_options`; not with a
        digital controller, whose records are the holds' samples).
    srs_q : float
        The quality factor whose lead-in the dense records cover.
    early : EarlyStop, optional
        When a search's axial flights stop before the span's end.
    share_lateral : hashable, optional
        Keep the lateral runs for the session under this key (:func:`fly_laterals`).
    engine : EngineOptions, optional
        How the engine steps the flight (:class:`~lvctrl.sim._engine.options.EngineOptions`).

    Returns
    -------
    (list of SimulationRecord, list of SimulationRecord or None)
        The axial records, one per seed, and the lateral ones (None without ``lateral``).
    """
    n_seeds, n = np.shape(draws)[:2]
    engine = engine_options(engine)
    if is_hold_law(controller):
        if n_seeds != 1 or srs_window is not None or early is not None or engine.points_per_hold != 1:
            raise InputError("controller: a law stepped per hold (a nonlinear law, a digital period of several "
                             "holds) flies one seed at a time, its records at mid-hold; allowed: one seed, "
                             "srs_window=None, early=None, points_per_hold=1")
        recs = [_fly_law(design, flight, np.asarray(draws)[0], t0, samples, controller, engine, records)]
    else:
        hold_s = flight.vehicle.environment.sample_time_s
        dense = srs_window if srs_window is not None and not is_digital(design, flight.vehicle, controller) else None
        axial = dense_srs_options(engine, dense, t0, hold_s, n, srs_q)
        extra = {} if records is None else {"records": records}
        if early is not None:
            extra["early"] = early
        recs = simulate_designs(design, flight, draws, t0, samples=samples, controller=controller, **axial, **extra)
    if not lateral or any(r.settled_at_s is not None or r.abandoned_at_s is not None for r in recs):
        return recs, [None] * n_seeds
    lrecs = fly_laterals(design, flight, draws, t0, samples=samples,
                         axial_forces_n=[r["actuator_n"] for r in recs], controller=lateral_controller,
                         share_key=share_lateral, engine=engine,
                         records=None if records is None else metric_records("lateral"))
    return recs, lrecs


def _fly_law(design: Design, flight: Flight, draws: np.ndarray, t0: float, samples, law,
             engine: EngineOptions, records) -> SimulationRecord:
    """The axial open loop of ``design`` closed by ``law`` stepped once per hold (a nonlinear
    law, :mod:`lvctrl.sim._loops.nonlinear`, or a digital controller of a period of several holds,
    :class:`~lvctrl.sim._engine.sampled.PeriodLaw`; :func:`~lvctrl.sim._engine.engine.simulate_law`), the
    design's force limit applied; its frozen check that of ``law.frozen`` (the law's
    linearisation, a digital realization) closing the same open loop."""
    limit = design.actuator.limit_n
    open_loop = AxialModel(design, flight.vehicle, OPEN_LOOP)
    return simulate_law(open_loop, flight, draws, t0, law, samples=samples,
                        limits=None if limit is None else np.full(draws.shape[0], float(limit)),
                        mean_squares=integrated_records("axial", records),
                        frozen_model=SampledModel(open_loop, law.frozen), engine=engine)
