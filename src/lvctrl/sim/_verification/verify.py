"""Verify a design on the full nonlinear, time-varying flight: run, summarise, report.

:func:`verify` flies the design and the baseline hard mount on the same noise
through the ascent (``lvctrl.fly``), both axes by the one engine
(:func:`lvctrl.sim._engine.engine.simulate`, whose notes say what is exact and what is
approximated), and returns a :class:`~lvctrl.sim._verification.results.VerificationResult`.  The vibration forces'
effect on the trajectory (cm/s, see :mod:`lvctrl.flight._environment`) is left
out unless ``coupled=True``.  A span that starts after lift-off starts from the
quasi-static deflection under the thrust and drag at its start; a span from 0
starts at rest, as the thesis's Simulink integrators do (the ignition transient).

>>> from lvctrl.design._controllers import shipped_design
>>> r = verify(shipped_design("passive_30hz"), span_s=(20.0, 21.0), lateral=False)
>>> r.stable, round(r.payload_rms_g, 3)
(True, 0.756)
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..._blas import one_blas_thread
from ..._provenance import provenance
from ...design._controllers import controller_realization, resolve_design
from ...design._files import Design, passive_design
from ...design._specs import StateSpaceSpec
from ...errors import InputError
from ...flight._ascent import Flight
from ...flight._environment import couple
from ...flight._environment import environment as make_environment
from ...flight._integrate import fly
from ...model._massprops import component_masses
from ...model._vehicle import Vehicle, resolve_vehicle
from .._engine.loop import Coefficients
from .._engine.options import Controllers, EngineOptions, as_controllers, engine_options
from .._engine.records import SimulationRecord, frozen_rates
from .._engine.sampled import PeriodLaw, SampledModel, period_holds
from .._engine.samples import (
    flight_samples,
    noise_draws,
    seed_draws,
    seeds_draws,
    span_end_s,
    span_flight,
    span_indices,
)
from .._loops.lateral import isolator_floor, lateral_summary
from .._loops.nonlinear import NonlinearLaw, is_hold_law, is_nonlinear_law
from .flying import axial_model, fly_seeds, is_digital, shared_run
from .results import VerificationList, VerificationResult, check_window, verification_result

__all__ = ["verify", "baseline_design", "frozen_stability", "flown_name"]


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
    return passive_design(veh.isolator.baseline_freq_hz, zeta, name="baseline", description="hard mount",
                          source="<baseline>")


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


def _lateral_summary(design: Design, lrec: SimulationRecord, span: tuple, veh: Vehicle,
                     force: np.ndarray):
    """:func:`lateral_summary` of a design's lateral record beside its axial ``force``, N."""
    return lateral_summary(lrec, isolator_floor(design, span, veh), veh, axial_force_n=force,
                           axial_limit_n=design.actuator.limit_n)


def _span_flight(veh: Vehicle, k0: int, k1: int, draws: np.ndarray, coupled: bool):
    """(flight, its samples on the span).

    What does not depend on the design is computed once per session: the flight and its
    samples (:func:`lvctrl.sim._engine.samples.span_flight`, shared with the studies).  A coupled
    flight ("Vibes") depends on the noise and is flown each time.
    """
    ts = veh.environment.sample_time_s
    t0, n = k0 * ts, k1 - k0
    if coupled:
        flight = fly(veh, t_end=span_end_s(veh, k1))
        env = make_environment(flight, span_s=(t0, k1 * ts), white_noise=draws)
        flight = fly(veh, t_end=flight.t_end_s, vibes=couple(flight, env), rtol=1e-8, atol=1e-6)
        return flight, flight_samples(flight, t0, n)
    return span_flight(veh, k0, k1)


@one_blas_thread
def verify(
    design: Design | str | Path,
    *,
    span_s: tuple[float, float] = (0.0, 90.0),
    seed=0,
    seeds=None,
    white_noise: np.ndarray | None = None,
    coupled: bool = False,
    vehicle: Vehicle | str | None = None,
    lateral: bool = True,
    controller=None,
    srs_window: tuple | None = None,
    engine: EngineOptions | None = None,
) -> VerificationResult | VerificationList:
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
    vehicle : Vehicle or path, optional
        The vehicle flown (default the thesis's).
    controller : python-control system or Controllers, optional
        Fly this instead of the design's own axial controller, or with a
        :class:`~lvctrl.sim._engine.options.Controllers` the axial and the lateral ones (on the
        differential actuators), the feedback convention they were designed for and a
        computation delay: continuous or digital systems from the plant outputs their inputs
        are named after (one or several) to the actuator force.  A bare system is
        ``Controllers(axial=sys)``: designed for python-control's ``control.feedback(P, K)``
        (``Controllers(axial=sys, feedback="positive")`` for lvctrl's ``u = K y``).  The axial
        one may also be a discrete-time python-control ``nlsys`` with ``dt`` the hold: a
        nonlinear or adaptive law stepped once per hold (:mod:`lvctrl.sim._loops.nonlinear`;
        one seed; its frozen stability that of its linearisation at the origin).
    lateral : bool
        Also fly the lateral (rocking) model on the same noise with the gust
        (:mod:`lvctrl.sim._loops.lateral`): peak payload-top displacement against the
        fairing envelope, and the isolator modes against the GN&C floor (on an N-DoF
        ``[chain]`` vehicle its bodies' lateral properties, :mod:`lvctrl.model._rocking`).
    engine : EngineOptions, optional
        How the engine steps the flight (:class:`~lvctrl.sim._engine.options.EngineOptions`): when the
        frozen coefficients are refreshed, and the records' points per hold: 1 (default) at
        the middle of each 1/400 s hold; 2, 4 .. 32 at that many points of every hold (the
        arrays, PSDs, spectrograms and SRS at that many times 400 Hz, to 1600 Hz with 8).
        Either way the RMS of the accelerations and of the force are those of the continuous
        signals, each hold's mean square integrated exactly (:mod:`lvctrl.sim._engine.engine`); the
        actuator power's RMS (a product) is over the mid-hold samples with 1 and by Romberg's
        rule on the points with more.
    srs_window : (float, float), optional
        A shock-spectrum window (s, inside the span): the accelerations are also recorded at
        ``lvctrl.sim._metrics.metrics.SRS_POINTS_PER_HOLD`` points per hold over it and its lead-in,
        so that :meth:`~lvctrl.sim._verification.results.VerificationResult.srs` is the flight's
        (within 0.5 % of 32 points per hold), not the aliased mid-hold samples'.
    seeds : iterable of int, optional
        Many flights at once: the design, its baseline and the lateral run flown on all
        these seeds together through one set of transitions
        (:func:`lvctrl.sim._engine.engine.simulate_many`; ``SEED_CHUNK`` seeds at a time),
        a list of results in the seeds' order, each equal to ``verify(design,
        seed=s)``'s.  Not with ``seed``, ``white_noise`` or ``coupled``.

    Returns
    -------
    VerificationResult, or with ``seeds`` a VerificationList of them
        (:class:`~lvctrl.sim._verification.results.VerificationList`: ``.summary()``, ``.to_csv``,
        ``.to_pandas``, ``.plot``)
        With the baseline (hard mount) simulated on the same noise.  A design
        that diverges is reported with ``stable = False`` and ``diverged_at_s``;
        its records stop there (no NaN).
    """
    veh = resolve_vehicle(vehicle)
    design = resolve_design(design, veh)
    ts = veh.environment.sample_time_s
    k0, k1 = span_indices(span_s, veh, ts)
    t0 = k0 * ts
    engine = engine_options(engine)
    if srs_window is not None:
        srs_window = (float(srs_window[0]), float(srs_window[1]))
        check_window(*srs_window, (t0, k1 * ts), "srs_window")
    flown = as_controllers(controller)
    ctrl, law = _axial_controllers(design, veh, flown)
    if law and (seeds is not None or engine.points_per_hold != 1 or srs_window is not None):
        raise InputError("controller: a law stepped per hold (a nonlinear law, a digital period of several holds) "
                         "flies one seed at a time, its records at mid-hold; allowed: seeds=None, "
                         "engine.points_per_hold=1, srs_window=None")
    lat_ctrl = (None if flown.lateral is None
                else StateSpaceSpec.from_lti(flown.lateral, flown.feedback).realization())
    name = design.name if flown.axial is None else flown_name(design, flown.axial)
    plan = _Plan(design, veh, k0, k1, engine, ctrl, lat_ctrl, lateral, srs_window, name, flown.axial)
    if seeds is not None:
        if white_noise is not None or coupled or seed != 0:
            raise InputError("seeds: given with seed, white_noise or coupled; allowed: seeds alone "
                             "(an iterable of integers >= 0)")
        seeds = _check_seed_list(seeds, k1 - k0, engine.points_per_hold)
        flight, samples = span_flight(veh, k0, k1)
        out = VerificationList()
        for c in range(0, len(seeds), SEED_CHUNK):
            chunk = seeds[c:c + SEED_CHUNK]
            out += _fly_verified(plan, flight, samples, seeds_draws(k0, k1, chunk), chunk, tuple(chunk))
        return out
    integer = white_noise is None and isinstance(seed, (int, np.integer)) and not isinstance(seed, bool)
    # an integer seed's draws kept for the session (read-only), as a list of seeds' are
    draws = seed_draws(k0, k1, int(seed)) if integer and seed >= 0 else noise_draws(k0, k1, seed, white_noise)
    flight, samples = _span_flight(veh, k0, k1, draws, coupled)
    label = seed if white_noise is None else "white_noise"
    shared = (int(seed),) if integer and not coupled else None
    return _fly_verified(plan, flight, samples, draws[None], [label], shared)[0]


@dataclass(frozen=True)
class _Plan:
    """What :func:`verify` flies, its checks done: the design on its vehicle over the holds
    ``k0:k1``, the axial controller flown (a realization, a law stepped per hold, or None: the
    design's own) and the lateral one, and how the results are named."""

    design: Design
    vehicle: Vehicle
    k0: int
    k1: int
    engine: EngineOptions
    controller: object
    lateral_controller: object
    lateral: bool
    srs_window: tuple | None
    name: str
    flown_axial: object


def _fly_verified(plan: _Plan, flight: Flight, samples, draws: np.ndarray, labels: list,
                  shared: tuple | None) -> list[VerificationResult]:
    """The one driver of :func:`verify`: the design, its baseline and its lateral run flown on
    the draws (N, n, 2) of N seeds through :func:`~lvctrl.sim._verification.flying.fly_seeds`, one result per
    seed.  What does not depend on the design's controller is kept for the session under the
    seeds ``shared`` (None: not shared; the seeds' integers): the baseline on these seeds, and a
    lateral run without a lateral controller (the isolator's)."""
    design, veh, engine = plan.design, plan.vehicle, plan.engine
    ts = veh.environment.sample_time_s
    t0, t1 = plan.k0 * ts, plan.k1 * ts
    law = is_hold_law(plan.controller)
    dense = (plan.srs_window if plan.srs_window is not None and not law
             and not is_digital(design, veh, plan.controller) else None)
    key = None if shared is None else (veh, plan.k0, plan.k1, shared, engine)
    lat_key = (design.isolator,) + key if key and design.lateral is None and plan.lateral_controller is None else None
    recs, lrecs = fly_seeds(design, flight, draws, t0, samples=samples, controller=plan.controller,
                            lateral_controller=plan.lateral_controller, lateral=plan.lateral, srs_window=dense,
                            share_lateral=lat_key, engine=engine)
    bases = shared_run(None if key is None else ("baselines",) + key + (dense,), lambda: fly_seeds(
        baseline_design(veh), flight, draws, t0, samples=samples, records=baseline_records(veh), srs_window=dense,
        engine=engine)[0])
    out = []
    made_by = provenance(design, flight.vehicle, span_s=(t0, t1), engine=engine, controller=plan.flown_axial)
    for label, rec, base, lrec in zip(labels, recs, bases, lrecs):
        lat = None if lrec is None else _lateral_summary(design, lrec, (t0, t1), veh, rec["actuator_n"])
        out.append(verification_result(design, label, (t0, t1), rec, base, flight, lat, made_by, name=plan.name,
                                       srs_window=plan.srs_window))
    return out


def _axial_controllers(design: Design, veh: Vehicle, flown: Controllers):
    """``(controller, is_law)`` of a verification: the axial controller the engine flies instead
    of the design's own (a realization; a law it steps once per hold, a nonlinear law or a
    digital controller of a period of several holds, even the design's own; None: the design's
    own on the linear path)."""
    ts = veh.environment.sample_time_s
    controller = flown.axial
    if is_nonlinear_law(controller):
        if flown.computation_delay:
            raise InputError("computation_delay: got True with a nonlinear law; allowed: False")
        return NonlinearLaw(controller, veh.axial_layout.output_names, ts, flown.feedback), True
    ctrl = (None if controller is None
            else StateSpaceSpec.from_lti(controller, flown.feedback, flown.computation_delay).realization())
    own = ctrl if ctrl is not None or design.controller_type != "statespace" else \
        controller_realization(design, vehicle=veh)
    if own is not None and period_holds(own.dt, ts) > 1:  # a digital period of several holds
        return PeriodLaw(own, veh.axial_layout.output_names, ts), True
    return ctrl, False


def flown_name(design: Design, controller) -> str:
    """The name of a run of ``controller`` in ``design``'s loop: ``<design>+<controller>`` (the
    controller's python-control name, made fit for a file name)."""
    import re

    raw = str(getattr(controller, "name", "") or "controller")
    tag = re.sub(r"[^A-Za-z0-9_.@-]+", "_", raw).strip("_.") or "controller"
    return f"{design.name}+{tag}"[:100]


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
        raise InputError(f"seeds: got {n} seeds, whose results keep about {n * per_seed / 1e9:.3g} GB of records; "
                         f"allowed: at most {int(MAX_RESULT_BYTES // per_seed)} (lvctrl.compare flies many seeds "
                         "and keeps only their metrics)")
    try:
        out = list(seeds)
    except TypeError:
        out = None
    if not out or not all(isinstance(s, (int, np.integer)) and not isinstance(s, bool) and s >= 0
                          for s in out):
        raise InputError(f"seeds: got {seeds!r}; allowed: a non-empty iterable of integers >= 0")
    return [int(s) for s in out]
