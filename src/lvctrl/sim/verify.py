"""Verify a design on the full nonlinear, time-varying flight: run, summarise, report.

:func:`verify` flies the design and the baseline hard mount on the same noise
through the ascent (``lvctrl.fly``), both axes by the one engine
(:func:`lvctrl.sim.engine.simulate`, whose notes say what is exact and what is
approximated), and returns a :class:`~lvctrl.sim.results.VerificationResult`.  The vibration forces'
effect on the trajectory (cm/s, see :mod:`lvctrl.flight.environment`) is left
out unless ``coupled=True``.  A span that starts after lift-off starts from the
quasi-static deflection under the thrust and drag at its start; a span from 0
starts at rest, as the thesis's Simulink integrators do (the ignition transient).

>>> from lvctrl.design.controllers import shipped_design
>>> r = verify(shipped_design("passive_30hz"), span_s=(20.0, 21.0), lateral=False)
>>> r.stable, round(r.payload_rms_g, 3)
(True, 0.756)
"""

from __future__ import annotations

import collections
from pathlib import Path

import numpy as np

from ..blas import one_blas_thread
from ..design.controllers import controller_realization, resolve_design
from ..design.files import ActuatorSpec, Design, IsolatorSpec, SensorSpec
from ..design.registry import StateSpaceSpec
from ..flight.ascent import Flight, fly
from ..flight.environment import couple
from ..flight.environment import environment as make_environment
from ..model.massprops import component_masses
from ..model.vehicle import Vehicle, resolve_vehicle
from .axial import AxialModel
from .engine import simulate_law, simulate_many
from .hold import check_points_per_hold
from .lateral import fly_lateral, fly_lateral_many, isolator_floor, lateral_model, lateral_summary
from .loop import OPEN_LOOP, Coefficients
from .metrics import (
    SRS_POINTS_PER_HOLD,
    integrated_records,
    srs_node_range,
)
from .nonlinear import NonlinearLaw, is_nonlinear_law
from .records import SimulationRecord, frozen_rates
from .results import VerificationResult, check_window, verification_result
from .sampled import PeriodLaw, SampledModel, period_holds
from .samples import FlightSamples, flight_samples, noise_draws, seeds_draws, span_end_s, span_flight, span_indices

__all__ = ["verify", "simulate_design", "simulate_designs", "baseline_design", "frozen_stability", "flown_name"]


def baseline_design(vehicle: Vehicle | None = None, damping_ratio: float | None = None) -> Design:
    """The thesis baseline: the vehicle's hard mount, passive (its damping unless given).

    Parameters
    ----------
    vehicle : Vehicle, optional
        The vehicle whose hard mount it is (default the thesis vehicle).
    damping_ratio : float, optional
        The hard mount's damping ratio (default the vehicle's).

    Returns
    -------
    Design
        A passive design named ``baseline``.
    """
    veh = resolve_vehicle(vehicle)
    zeta = veh.isolator.damping_ratio if damping_ratio is None else float(damping_ratio)
    return Design(name="baseline", description="hard mount", design_time_s=27.0,
                  isolator=IsolatorSpec(veh.isolator.baseline_freq_hz, zeta),
                  sensor=SensorSpec("payload_accel"), actuator=ActuatorSpec(),
                  controller_type="none", controller=None, source="<baseline>")


def axial_model(design: Design, vehicle: Vehicle, controller=None) -> AxialModel:
    """The axial loop of ``design`` (``controller`` instead of its own): an
    :class:`~lvctrl.sim.axial.AxialModel`, or with a digital controller (``dt > 0``) its open
    loop sampled by it (:class:`~lvctrl.sim.sampled.SampledModel`)."""
    ctrl = controller_realization(design, vehicle=vehicle) if controller is None else controller
    if ctrl is not None and getattr(ctrl, "dt", 0.0) > 0:
        return SampledModel(AxialModel(design, vehicle, OPEN_LOOP), ctrl)
    return AxialModel(design, vehicle, ctrl if ctrl is not None else OPEN_LOOP)


def frozen_stability(design: Design, vehicle: Vehicle, controller=None) -> tuple[bool, float]:
    """(stable, largest real part 1/s) of the frozen axial closed loop (plant + controller)
    at the design instant.

    The augmented model's filters and resonant-burn oscillator drive the plant but are
    not driven by it, so the closed loop's own poles are the eigenvalues of the plant +
    controller block of its matrix (the oscillator's are on the imaginary axis by design).
    """
    model = axial_model(design, vehicle, controller)
    m = component_masses(design.design_time_s, vehicle)
    coef = Coefficients(t_s=design.design_time_s, masses_kg=m.as_array(),
                        stage_index=int(m.stage_index), motor_scale=1.0, aero_scale=1.0,
                        resonant_on=False)
    if isinstance(model, SampledModel):  # the period map's eigenvalues inside the unit circle
        phi = model.period_map(coef)
        keep = np.r_[np.arange(model.n_plant), np.arange(model.n0, model.n)]
        rate = float(frozen_rates(phi[None], keep, model.period_holds * vehicle.environment.sample_time_s)[0])
        return rate <= 0.0, rate
    a = model.matrices(coef, scaled=False).a
    keep = np.r_[np.arange(model.n_plant), np.arange(model.idx["ctrl"].start, model.n)]
    worst = float(frozen_rates(a[None], keep)[0])
    return worst <= 0.0, worst


def simulate_design(
    design: Design, flight: Flight, draws: np.ndarray, t0: float, *, axis: str = "axial",
    controller=None, gust=None, limits: np.ndarray | None = None,
    samples: FlightSamples | None = None, refresh_tol: float = 1e-2, max_block_s: float = 1.0,
    scale_tol: float = 1e-2, on_divergence: str = "stop", points_per_hold: int = 1,
    node_range: tuple | None = None,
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
    refresh_tol, max_block_s, scale_tol : float
        When the frozen coefficients are refreshed.
    on_divergence : {"stop", "raise"}
        As :func:`lvctrl.sim.engine.simulate`.
    points_per_hold : int
        The records' points per hold.
    node_range : (int, int), optional
        The holds whose records at ``points_per_hold`` points are kept.

    Returns
    -------
    SimulationRecord
        The run's records.
    """
    draws = np.asarray(draws, dtype=float)
    return simulate_designs(design, flight, draws[None], t0, axis=axis, controller=controller,
                            gust=gust, limits=None if limits is None else np.asarray(limits)[None],
                            samples=samples, refresh_tol=refresh_tol, max_block_s=max_block_s,
                            scale_tol=scale_tol, on_divergence=on_divergence,
                            points_per_hold=points_per_hold, node_range=node_range)[0]


@one_blas_thread
def simulate_designs(
    design: Design, flight: Flight, draws: np.ndarray, t0: float, *, axis: str = "axial",
    controller=None, gust=None, limits: np.ndarray | None = None, **engine_options,
) -> list[SimulationRecord]:
    """Run one axis of one design on the draws (N, n, 2) of N seeds from ``t0`` (s).

    Builds the axis's model (:class:`~lvctrl.sim.axial.AxialModel` or
    :class:`~lvctrl.sim.lateral.LateralModel`, on ``flight.vehicle``; ``controller``
    overrides the design's, ``gust`` the lateral gust) and runs it through
    :func:`lvctrl.sim.engine.simulate_many` (``engine_options`` go there; its
    ``mean_squares`` default to the records whose RMS :data:`~lvctrl.sim.metrics.RUN_METRICS`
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
        Passed to :func:`lvctrl.sim.engine.simulate_many`.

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
        raise ValueError(f"axis: got {axis!r}; allowed: 'axial', 'lateral'")
    engine_options.setdefault("mean_squares", integrated_records(axis, engine_options.get("records")))
    if controller is None and gust is None:  # the design's own loop: its transitions kept for other seeds
        engine_options.setdefault("cache_key", ("design", axis, design))
    return simulate_many(model, flight, draws, t0, limits=limits, **engine_options)


def _lateral(design: Design, flight: Flight, draws: np.ndarray, t0: float, t1: float, samples,
             force: np.ndarray, shared, controller=None, kw: dict | None = None):
    """The lateral run beside the axial one and its summary (fairing envelope, GN&C floor).
    Without a lateral controller the run depends on the isolator alone and is shared."""
    veh = flight.vehicle
    key = ("lateral", design.isolator) + shared if shared and design.lateral is None else None
    lrec = _shared_run(key, lambda: fly_lateral(design, flight, draws, t0, samples=samples,
                                                axial_force_n=force, controller=controller, **(kw or {})))
    return _lateral_summary(design, lrec, (t0, t1), veh, force)


def _lateral_summary(design: Design, lrec: SimulationRecord, span: tuple, veh: Vehicle,
                     force: np.ndarray):
    """:func:`lateral_summary` of a design's lateral record beside its axial ``force``, N."""
    return lateral_summary(lrec, isolator_floor(design, span, veh), veh, axial_force_n=force,
                           axial_limit_n=design.actuator.limit_n)


def _span_flight(veh: Vehicle, k0: int, k1: int, draws: np.ndarray, coupled: bool, seed, kw: dict):
    """(flight, its samples on the span, the key of the runs shared on this seed or None).

    What does not depend on the design is computed once per session: the flight and its
    samples (:func:`lvctrl.sim.samples.span_flight`, shared with the studies) and, for an
    integer seed, the baseline and a passive lateral run.  A coupled flight ("Vibes")
    depends on the noise and is flown each time.
    """
    ts = veh.environment.sample_time_s
    t0, n = k0 * ts, k1 - k0
    if coupled:
        flight = fly(veh, t_end=span_end_s(veh, k1))
        env = make_environment(flight, span_s=(t0, k1 * ts), white_noise=draws)
        flight = fly(veh, t_end=flight.t_end_s, vibes=couple(flight, env), rtol=1e-8, atol=1e-6)
        return flight, flight_samples(flight, t0, n), None
    shared = None
    if isinstance(seed, (int, np.integer)):
        shared = (veh, k0, k1, int(seed), tuple(sorted(kw.items())))
    return (*span_flight(veh, k0, k1), shared)


_SHARED: collections.OrderedDict = collections.OrderedDict()
_SHARED_MAX = 32
#: the shared runs kept at most take this many bytes (the oldest are forgotten first)
_SHARED_MAX_BYTES = 768 * 2**20


def clear_module_caches() -> None:
    """Forget the runs shared across verifications (the baselines, the lateral runs);
    :func:`lvctrl.caches.clear_caches` calls it."""
    _SHARED.clear()


def _record_bytes(rec) -> int:
    return sum(a.nbytes for a in vars(rec).values() if isinstance(a, np.ndarray))


def _shared_run(key, run):
    """``run()`` (a record, or a list of records), remembered under ``key`` (None: not shared)
    for the rest of the session: the baselines on a seed or a chunk of seeds and a vehicle,
    a lateral run that depends on the isolator only.  At most :data:`_SHARED_MAX` runs and
    :data:`_SHARED_MAX_BYTES` are kept, the least recently used forgotten first."""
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


@one_blas_thread
def verify(
    design: Design | str | Path,
    *,
    span_s: tuple[float, float] = (0.0, 90.0),
    seed=0,
    white_noise: np.ndarray | None = None,
    coupled: bool = False,
    refresh_tol: float = 1e-2,
    max_block_s: float = 1.0,
    scale_tol: float = 1e-2,
    vehicle: Vehicle | str | None = None,
    lateral: bool = True,
    controller=None,
    lateral_controller=None,
    feedback: str = "negative",
    seeds=None,
    points_per_hold: int = 1,
    computation_delay: bool = False,
    srs_window: tuple | None = None,
) -> VerificationResult | list[VerificationResult]:
    """Fly ``design`` through the flight and measure what the payload sees.

    Parameters
    ----------
    design : Design or path
        A design file or a loaded design.
    span_s : (float, float)
        Start and end of the simulated window, s, on the 1/400 s grid.
    seed : int or numpy.random.Generator
        Noise seed (default 0).  With an int the draw of sample k is the same
        for any span; the same seed gives the same numbers.
    white_noise : ndarray, shape (n_samples, 2), optional
        Raw unit-variance draws for the span's samples, overriding ``seed``.
    coupled : bool
        Put the vibration forces into the ascent's speed equation ("Vibes").
    refresh_tol, max_block_s, scale_tol : float
        When the frozen coefficients are refreshed (:func:`lvctrl.sim.blocks.coefficient_blocks`).
    vehicle : Vehicle or path, optional
    controller, lateral_controller : control.StateSpace or TransferFunction, optional
        Fly these instead of the design's own controllers (axial; lateral, on the
        differential actuators): continuous-time systems from the plant outputs their
        inputs are named after (one or several) to the actuator force, designed for
        ``feedback``: ``"negative"`` (python-control's ``control.feedback(P, K)``, the
        default) or ``"positive"`` (lvctrl's ``u = K y``, what
        :func:`~lvctrl.design.controllers.build_controller` gives).  The axial ``controller`` may
        also be a discrete-time python-control ``nlsys`` with ``dt`` the hold: a nonlinear
        or adaptive law stepped once per hold (:mod:`lvctrl.sim.nonlinear`; one seed; its
        frozen stability that of its linearisation at the origin).
    feedback : {"negative", "positive"}
        How ``controller`` and ``lateral_controller`` were designed.
    lateral : bool
        Also fly the lateral (rocking) model on the same noise with the gust
        (:mod:`lvctrl.sim.lateral`): peak payload-top displacement against the
        fairing envelope, and the isolator modes against the GN&C floor (on an N-DoF
        ``[chain]`` vehicle its bodies' lateral properties, :mod:`lvctrl.model.rocking`).
    computation_delay : bool
        With a digital ``controller``: its force computed from a sample is applied at the
        next one (a flight computer's one-sample computation delay).
    points_per_hold : int
        1 (default): the records at the middle of each 1/400 s hold.  2, 4 .. 32: the
        records at that many points of every hold (the arrays, PSDs, spectrograms and SRS
        at that many times 400 Hz, to 1600 Hz with 8).  Either way the RMS of the
        accelerations and of the force are those of the continuous signals, each hold's
        mean square integrated exactly (:mod:`lvctrl.sim.engine`); the actuator power's
        RMS (a product) is over the mid-hold samples with 1 and by Romberg's rule on the
        points with more.
    srs_window : (float, float), optional
        A shock-spectrum window (s, inside the span): the accelerations are also recorded at
        ``lvctrl.sim.metrics.SRS_POINTS_PER_HOLD`` points per hold over it and its lead-in,
        so that :meth:`~lvctrl.sim.results.VerificationResult.srs` is the flight's (within 0.5 % of 32 points per
        hold), not the aliased mid-hold samples'.
    seeds : iterable of int, optional
        Many flights at once: the design, its baseline and the lateral run flown on all
        these seeds together through one set of transitions
        (:func:`lvctrl.sim.engine.simulate_many`; ``SEED_CHUNK`` seeds at a time),
        a list of results in the seeds' order, each equal to ``verify(design,
        seed=s)``'s.  Not with ``seed``, ``white_noise`` or ``coupled``.

    Returns
    -------
    VerificationResult, or a list of them with ``seeds``
        With the baseline (hard mount) simulated on the same noise.  A design
        that diverges is reported with ``stable = False`` and ``diverged_at_s``;
        its records stop there (no NaN).
    """
    veh = resolve_vehicle(vehicle)
    design = resolve_design(design, veh)
    ts = veh.environment.sample_time_s
    k0, k1 = span_indices(span_s, veh, ts)
    t0 = k0 * ts
    kw = {"refresh_tol": refresh_tol, "max_block_s": max_block_s, "scale_tol": scale_tol,
          "points_per_hold": check_points_per_hold(points_per_hold)}
    if srs_window is not None:
        srs_window = (float(srs_window[0]), float(srs_window[1]))
        check_window(*srs_window, (t0, k1 * ts), "srs_window")
    ctrl, own, law, frozen_ctrl = _axial_controllers(design, veh, controller, feedback, computation_delay)
    if law is not None and (seeds is not None or kw["points_per_hold"] != 1 or srs_window is not None):
        raise ValueError("controller: a law stepped per hold (a nonlinear law, a digital period of several holds) "
                         "flies one seed at a time, its records at mid-hold; allowed: seeds=None, "
                         "points_per_hold=1, srs_window=None")
    lat_ctrl = (None if lateral_controller is None
                else StateSpaceSpec.from_lti(lateral_controller, feedback).realization())
    if seeds is not None:
        if white_noise is not None or coupled or seed != 0:
            raise ValueError("seeds: given with seed, white_noise or coupled; allowed: seeds alone "
                             "(an iterable of integers >= 0)")
        return _verify_seeds(design, veh, _check_seed_list(seeds, k1 - k0, kw["points_per_hold"]), k0, k1, kw,
                             ctrl, lat_ctrl, lateral, srs_window)
    name = design.name if controller is None else flown_name(design, controller)
    return _verify_one(design, veh, seed, white_noise, coupled, (k0, k1), kw, (ctrl, own, law, frozen_ctrl),
                       lat_ctrl, lateral, srs_window, name)


def _verify_one(design, veh, seed, white_noise, coupled, span_k, kw, controllers, lat_ctrl, lateral, srs_window,
                name) -> VerificationResult:
    """:func:`verify` of one seed (or given draws), the checks done: the design, its baseline and
    its lateral run on the span's holds ``span_k``; ``controllers`` what
    ``_axial_controllers`` gave."""
    ctrl, own, law, frozen_ctrl = controllers
    k0, k1 = span_k
    ts = veh.environment.sample_time_s
    t0 = k0 * ts
    draws = noise_draws(k0, k1, seed, white_noise)
    digital = own is not None and getattr(own, "dt", 0.0) > 0  # its records are the hold's samples only
    kw_axial = _with_srs_nodes(kw, None if digital else srs_window, t0, ts, k1 - k0)
    flight, samples, shared = _span_flight(veh, k0, k1, draws, coupled,
                                           seed if white_noise is None else None, kw_axial)
    rec = (simulate_design(design, flight, draws, t0, samples=samples, controller=ctrl, **kw_axial)
           if law is None else _fly_law(design, flight, draws, t0, samples, law, kw, frozen_ctrl))
    base = _shared_run(("baseline",) + shared if shared else None, lambda: simulate_designs(
        baseline_design(veh), flight, draws[None], t0, samples=samples, records=baseline_records(veh),
        **kw_axial)[0])
    lat = (_lateral(design, flight, draws, t0, k1 * ts, samples, rec["actuator_n"],
                    shared[:-1] + (tuple(sorted(kw.items())),) if shared and lat_ctrl is None else None,
                    lat_ctrl, kw) if lateral else None)
    return verification_result(design, seed if white_noise is None else "white_noise", (t0, k1 * ts), rec, base,
                               flight, lat, name=name, srs_window=srs_window)


def _axial_controllers(design: Design, veh: Vehicle, controller, feedback: str, computation_delay: bool):
    """``(ctrl, own, law, frozen_ctrl)`` of a verification: the controller flown instead of the
    design's (a realization, or None), the one the loop has (``ctrl`` or the design's), the law
    stepped once per hold that flies it on the engine's law path (a nonlinear law, a digital
    period of several holds; None: the linear path) and the linear controller whose frozen
    loop is checked."""
    ts = veh.environment.sample_time_s
    if is_nonlinear_law(controller):
        if computation_delay:
            raise ValueError("computation_delay: got True with a nonlinear law; allowed: False")
        law = NonlinearLaw(controller, veh.axial_layout.output_names, ts, feedback)
        return None, None, law, linearized_law(controller, feedback)
    ctrl = (None if controller is None
            else StateSpaceSpec.from_lti(controller, feedback, computation_delay).realization())
    own = ctrl if ctrl is not None or design.controller_type != "statespace" else \
        controller_realization(design, vehicle=veh)
    if own is not None and period_holds(own.dt, ts) > 1:  # a digital period of several holds
        return ctrl, own, PeriodLaw(own, veh.axial_layout.output_names, ts), own
    return ctrl, own, None, ctrl


def _with_srs_nodes(kw: dict, srs_window, t0: float, ts: float, n: int) -> dict:
    """The engine options of the axial runs: ``kw``, and with a shock-spectrum window the
    records at ``lvctrl.sim.metrics.SRS_POINTS_PER_HOLD`` points per hold over it and its
    lead-in (the whole span if the records have several points per hold already)."""
    if srs_window is None or kw["points_per_hold"] >= SRS_POINTS_PER_HOLD:
        return kw
    if kw["points_per_hold"] > 1:
        return dict(kw, points_per_hold=SRS_POINTS_PER_HOLD)
    return dict(kw, points_per_hold=SRS_POINTS_PER_HOLD, node_range=srs_node_range(srs_window, t0, ts, n))


def flown_name(design: Design, controller) -> str:
    """The name of a run of ``controller`` in ``design``'s loop: ``<design>+<controller>`` (the
    controller's python-control name, made fit for a file name)."""
    import re

    raw = str(getattr(controller, "name", "") or "controller")
    tag = re.sub(r"[^A-Za-z0-9_.@-]+", "_", raw).strip("_.") or "controller"
    return f"{design.name}+{tag}"[:100]


def _fly_law(design: Design, flight: Flight, draws: np.ndarray, t0: float, samples, law,
             kw: dict, frozen_ctrl) -> SimulationRecord:
    """The axial open loop of ``design`` closed by ``law`` stepped once per hold (a nonlinear
    law, :mod:`lvctrl.sim.nonlinear`, or a digital controller of a period of several holds,
    :class:`~lvctrl.sim.sampled.PeriodLaw`; :func:`~lvctrl.sim.engine.simulate_law`), the
    design's force limit applied; its frozen check that of ``frozen_ctrl`` (the law's
    linearisation, a digital realization) closing the same open loop."""
    limit = design.actuator.limit_n
    open_loop = AxialModel(design, flight.vehicle, OPEN_LOOP)
    return simulate_law(open_loop, flight, draws, t0, law, samples=samples,
                        limits=None if limit is None else np.full(draws.shape[0], float(limit)),
                        mean_squares=integrated_records("axial"), frozen_model=SampledModel(open_loop, frozen_ctrl),
                        **{k: v for k, v in kw.items() if k != "points_per_hold"})


def linearized_law(sys, feedback: str = "negative"):
    """The law's linearisation at the origin (``control.linearize``, state and inputs 0) as
    a digital controller's realization: what the frozen stability check of a nonlinear law
    looks at."""
    import control

    lin = control.linearize(sys, np.zeros(sys.nstates), np.zeros(sys.ninputs))
    lin = control.ss(lin.A, lin.B, lin.C, lin.D, sys.dt, inputs=list(sys.input_labels),
                     outputs=list(sys.output_labels))
    return StateSpaceSpec.from_lti(lin, feedback).realization()


#: how many seeds :func:`verify` flies together with ``seeds=`` (the records of a chunk are
#: in memory at once: about 6 MB per seed and run over 90 s)
SEED_CHUNK = 32


def baseline_records(vehicle: Vehicle) -> tuple:
    """What a verification reads of its baseline: every point's relative acceleration (their
    RMS and spectra beside the design's; the thesis's five components); the force is always
    recorded."""
    return tuple(f"a_{c}_m_s2" for c in vehicle.axial_layout.points)


#: The most memory (bytes) ``verify(seeds=...)``'s results may take: they keep every seed's
#: records (``lvctrl.compare`` keeps only the metrics of many flights).
MAX_RESULT_BYTES = 8e9


def _check_seed_list(seeds, holds: int = 36000, points: int = 1) -> list[int]:
    """``seeds`` as a non-empty list of integers >= 0 whose results fit in
    :data:`MAX_RESULT_BYTES`, or a ``ValueError`` naming it (with the estimate)."""
    try:
        n = len(seeds)
    except TypeError:
        n = None
    per_seed = holds * points * 30 * 8.0  # the design's and the baseline's records and arrays, float64
    if n is not None and n * per_seed > MAX_RESULT_BYTES:
        raise ValueError(f"seeds: got {n} seeds, whose results keep about {n * per_seed / 1e9:.3g} GB of records; "
                         f"allowed: at most {int(MAX_RESULT_BYTES // per_seed)} (lvctrl.compare flies many seeds "
                         "and keeps only their metrics)")
    try:
        out = list(seeds)
    except TypeError:
        out = None
    if not out or not all(isinstance(s, (int, np.integer)) and not isinstance(s, bool) and s >= 0
                          for s in out):
        raise ValueError(f"seeds: got {seeds!r}; allowed: a non-empty iterable of integers >= 0")
    return [int(s) for s in out]


def _verify_seeds(design: Design, veh: Vehicle, seeds: list[int], k0: int, k1: int, kw: dict, ctrl,
                  lat_ctrl, lateral: bool, srs_window=None) -> list[VerificationResult]:
    """:func:`verify` on many seeds: each chunk of seeds flown together, design, baseline and
    lateral run; per seed the result ``verify(design, seed=s)`` gives."""
    ts = veh.environment.sample_time_s
    t0, t1 = k0 * ts, k1 * ts
    flight, samples = span_flight(veh, k0, k1)
    own = ctrl if ctrl is not None else controller_realization(design, vehicle=veh)
    digital = own is not None and getattr(own, "dt", 0.0) > 0
    out = []
    for c in range(0, len(seeds), SEED_CHUNK):
        chunk = seeds[c:c + SEED_CHUNK]
        draws = seeds_draws(k0, k1, chunk)
        kw_axial = _with_srs_nodes(kw, None if digital else srs_window, t0, ts, k1 - k0)
        recs = simulate_designs(design, flight, draws, t0, samples=samples, controller=ctrl, **kw_axial)
        # what does not depend on the design's controller is flown once per session: the
        # baseline on these seeds, and a lateral run without a lateral controller (the isolator's)
        shared = (veh, k0, k1, tuple(chunk), tuple(sorted(kw.items())),
                  None if digital else srs_window)
        bases = _shared_run(("baselines",) + shared, lambda draws=draws, kw_axial=kw_axial: simulate_designs(
            baseline_design(veh), flight, draws, t0, samples=samples, records=baseline_records(veh),
            **kw_axial))

        def fly_lat(draws=draws, recs=recs):
            return fly_lateral_many(design, flight, draws, t0, samples=samples,
                                    axial_forces_n=[r["actuator_n"] for r in recs], controller=lat_ctrl, **kw)

        lat_key = (("laterals", design.isolator) + shared[:-1]
                   if design.lateral is None and lat_ctrl is None else None)
        lrecs = _shared_run(lat_key, fly_lat) if lateral else [None] * len(chunk)
        for s, rec, base, lrec in zip(chunk, recs, bases, lrecs):
            lat = None if lrec is None else _lateral_summary(design, lrec, (t0, t1), veh,
                                                             rec["actuator_n"])
            out.append(verification_result(design, s, (t0, t1), rec, base, flight, lat,
                               name=design.name if ctrl is None else flown_name(design, ctrl), srs_window=srs_window))
    return out


