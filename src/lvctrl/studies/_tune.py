r"""Design on the flight: tune a design's free numbers against the full time-varying flight.

:func:`tune` searches the free parameters (:mod:`lvctrl.studies._space`) of a design for the
least objective over the same search seeds for every candidate (common random numbers), each
candidate flown 0-90 s as ``compare`` flies a design (:func:`lvctrl.studies._runs.run`: the
exact time-varying loop, the verifier's verdict), under hard constraints: a candidate that
diverges, is unstable or held up by its force limit on any seed, breaks the fairing envelope
or the GN&C floor, exceeds a metric limit or falls below a margin is *infeasible*; it is never
the answer, and the search sees it as worse than every feasible candidate (a penalty growing
with the violation, so that the search is led back).  The result is re-flown on held-out
seeds that the search never saw, beside the start design on the same seeds, so over-fitting
to the search seeds shows.

**Search.** scipy's differential evolution, the start design in its first population
(:func:`lvctrl.studies._search.search`: checkpointed, parallel over a generation).

**Cheap candidates.** What does not depend on the free parameters is flown once: the flight,
its samples and noise and, when neither the isolator nor a lateral controller is free, the
lateral run (the fairing envelope and the GN&C floor are the start design's); the GN&C floor
and the margins are checked before a flight and a candidate that fails them is not flown; a
seed held up by its force limit stops once that is certain, and with it every seed, the
candidate's verdict then settled (:class:`lvctrl.sim._engine.options.EarlyStop`);
a trial whose flights show it certainly worse than the population member it competes with is
*abandoned* there (:class:`~lvctrl.studies._pruning.Bar`, ``SearchOptions(prune=True)``, the default: the search asks
for the same candidates and ends at the same best, :mod:`lvctrl.studies._search`); a
generation's candidates go to worker processes kept warm between generations
(:func:`lvctrl.studies._runs.worker_pool`).

The candidates and the result: :mod:`lvctrl.studies._tuned`.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import os
import time
from dataclasses import dataclass

import numpy as np

from .. import __version__
from .._provenance import provenance
from .._validation import check_count
from ..design._controllers import resolve_design
from ..design._files import Design, design_to_toml
from ..errors import InputError
from ..model._vehicle import resolve_vehicle
from ..sim._engine.options import EarlyStop, EngineOptions
from ..sim._loops.lateral import isolator_floor
from ..sim._verification.results import check_window
from ._compare import seed_verdict
from ._mpe import tolerance_limit
from ._pruning import INFEASIBLE, MAX_EXCESS, Bar
from ._refine import RefineOptions, finalists, polish
from ._runs import (
    MAX_SEEDS,
    Run,
    dask_client,
    flight_srs_frequencies,
    inside_envelope,
    run,
    saturation_stop,
    usable_workers,
)
from ._search import SearchOptions
from ._search import search as run_search
from ._space import (
    CONSTRAINT_MARGINS,
    SRS_METRICS,
    Objective,
    ShockBand,
    apply_values,
    free_parameters,
    parse_constraints,
    parse_objective,
    tunable_names,
)
from ._tuned import Candidate, TuneResult, candidate_verdict

__all__ = ["tune", "Grader", "evaluate", "candidate_design", "with_controller", "lateral_verdict", "VehicleCase",
           "tuned_design", "check_controller",
           "payload_variants", "SEARCH_SEED_BASE", "HELD_OUT_SEED_BASE", "MARGIN_TIMES_S"]

#: the search seeds are ``SEARCH_SEED_BASE + i``; the held-out ones ``HELD_OUT_SEED_BASE + i``
SEARCH_SEED_BASE = 0
HELD_OUT_SEED_BASE = 100_000
#: the finalists' (and the polish's) seeds are ``FINALIST_SEED_BASE + i``
FINALIST_SEED_BASE = 200_000
#: the flight instants the margin constraints are checked at (inside the span)
MARGIN_TIMES_S = tuple(float(t) for t in range(0, 91, 10))


def _statistics(flights: list[dict], metrics) -> dict:
    """``<metric>_mean`` and ``<metric>_p95`` (log-normal P95/50) over the seeds' flights
    (:func:`lvctrl.studies._runs.run` results)."""
    out = {}
    for m in metrics:
        v = np.array([float(f[m]) for f in flights])
        out[f"{m}_mean"] = float(np.mean(v))
        out[f"{m}_p95"] = (float(tolerance_limit(v)) if np.all(v > 0) and v.size >= 2
                           else float(np.max(v)) if v.size else float("nan"))
    return out


def _margins(design: Design, vehicle, span_s, disk: bool = False) -> dict:
    """The worst frozen gain (either way, :func:`lvctrl.design._margins.worst_gain_margin_db`) and
    phase margins (and with ``disk`` the symmetric disk margin's
    gain and phase) at :data:`MARGIN_TIMES_S` inside the span
    (:func:`lvctrl.design._frozen.stability_margins`)."""
    from ..design._analysis import stability_margins
    from ..design._margins import worst_gain_margin_db

    keys = {"min_phase_margin_deg": "phase_margin_deg"}
    if disk:
        keys.update(min_disk_gain_margin_db="disk_gain_margin_db", min_disk_phase_margin_deg="disk_phase_margin_deg")
    out = dict.fromkeys(["min_gain_margin_db", *keys], math.inf)
    for t in MARGIN_TIMES_S:
        if span_s[0] <= t <= span_s[1]:
            m = stability_margins(design, t, vehicle=vehicle, disk=disk)
            # the gain margin either way: up, and down for a conditionally stable loop
            out["min_gain_margin_db"] = min(out["min_gain_margin_db"], worst_gain_margin_db(m))
            out.update({k: min(out[k], float(m[v])) for k, v in keys.items()})
    return out


def with_controller(design: Design, controller) -> Design:
    """``design`` flying ``controller`` (a python-control system from plant outputs to the
    force, ``control.feedback(P, K)`` convention) as its own: a ``statespace`` design, so the
    tuned file holds the user's controller.  A one-input system whose input has python-control's
    default name (``u[0]``: ``control.tf([g], [1])``) reads the design's sensor."""
    import re

    from ..design._specs import StateSpaceSpec

    names = list(getattr(controller, "input_labels", []) or [])
    if len(names) == 1 and re.fullmatch(r"u\[0\]", names[0]) and design.sensor.output is not None:
        import control

        sys = control.ss(controller)
        controller = control.ss(sys.A, sys.B, sys.C, sys.D, *([sys.dt] if sys.dt else []),
                                inputs=[design.sensor.output], outputs=list(sys.output_labels))
    return dataclasses.replace(design, controller_type="statespace",
                               controller=StateSpaceSpec.from_lti(controller, "negative"))


def candidate_design(design: Design, values: dict, controller=None) -> Design:
    """``design`` with the free ``values`` set (:func:`~lvctrl.studies._space.apply_values`)
    and, with a user's ``controller`` function, flying ``controller(**its values)``
    (:func:`with_controller`; its values are those that are not the design's)."""
    cand = apply_values(design, values)
    if controller is None:
        return cand
    mine = set(tunable_names(design))
    return with_controller(cand, controller(**{k: v for k, v in values.items() if k not in mine}))


def lateral_verdict(design: Design, seeds, span_s, vehicle) -> tuple[bool, bool] | None:
    """(inside the fairing envelope on every seed, isolator above the GN&C floor) of
    ``design``'s lateral run."""
    veh = resolve_vehicle(vehicle)
    flights = run(Run(design, tuple(seeds), tuple(span_s), veh, lateral=True))
    return inside_envelope(flights, veh), bool(isolator_floor(design, span_s, veh).ok)


def evaluate(design: Design, values: dict, *, objective: Objective, constraints: dict, seeds: list,
             span_s=(0.0, 90.0), vehicles=(None,), lateral: bool = True, controller=None,
             lateral_ok: tuple | None = None, shock: ShockBand | None = None, beat: float | None = None) -> Candidate:
    """Fly ``design`` with the free ``values`` on ``seeds`` on each of ``vehicles`` and grade it
    (:class:`~lvctrl.studies._tuned.Candidate`; the worst vehicle counts).

    What needs no flight is checked first, and a candidate that fails it is not flown: the
    GN&C floor (the isolator's frozen modes, as ``compare`` checks them) and the frozen margin
    constraints.  The flights are :func:`lvctrl.studies._runs.run`'s (what ``compare`` and the
    sweeps fly: the records the metrics need, the verifier's verdict on each seed), the fairing
    envelope as ``compare`` checks it.  ``controller``: a user's function of the values
    returning a python-control system (:func:`with_controller`).  ``lateral_ok``: the
    (envelope, floor) verdict already known (the lateral run does not depend on the values),
    or None to check it.  ``shock``: what the shock metrics (``payload_srs_g``, ``sub_srs_g``)
    are (:class:`~lvctrl.studies._space.ShockBand`; default the staging window, 5-640 Hz).
    ``beat``: the score the candidate has to reach to count (the one it competes with), or
    None: once its flights show its score certainly above (:class:`~lvctrl.studies._pruning.Bar`), they stop and it is
    *abandoned*, its score that lower bound (``Candidate.abandoned_at_s``)."""
    try:
        cand = candidate_design(design, values, controller)
        cases = [(resolve_vehicle(c.vehicle), c.design(cand))
                 for c in (c if isinstance(c, VehicleCase) else VehicleCase(c) for c in vehicles)]
    except ValueError as err:
        return Candidate(dict(values), {}, False, (f"not a design: {err}",), INFEASIBLE * (3 + MAX_EXCESS))
    if lateral_ok is not None and not all(lateral_ok):
        return Candidate(dict(values), {}, False, tuple(
            f"{w} (the start's lateral run: it does not depend on the free parameters)"
            for w, ok in zip(("fairing envelope", "GN&C floor"), lateral_ok) if not ok), INFEASIBLE * 3)
    stats, violations, excess = _before_flight(cases, constraints, span_s, lateral and lateral_ok is None)
    if violations:  # not flown
        return Candidate(dict(values), stats, False, tuple(violations), INFEASIBLE * (1.0 + min(excess, MAX_EXCESS)))
    metrics = tuple(dict.fromkeys(objective.metrics + tuple(k for k in constraints if k not in CONSTRAINT_MARGINS)
                                  + ("payload_rms_g", "sub_rms_g", "actuator_rms_n", "actuator_vibration_rms_n",
                                     "peak_stroke_m")))
    band = (shock or ShockBand()) if any(m in SRS_METRICS.values() for m in metrics) else None
    unstable = False
    for veh, mine in cases:
        fly_lateral = bool(lateral and lateral_ok is None)
        bar = Bar.of(objective, beat, stats, veh.earth.g0_m_s2)
        try:
            flights = run(Run(mine, tuple(seeds), tuple(span_s), veh, lateral=fly_lateral,
                              srs_window=None if band is None else tuple(band.window_s),
                              srs_q=10.0 if band is None else band.q,
                              early=EarlyStop(saturation_stop(span_s, veh), bar)))
        except ValueError as err:  # a controller the loop cannot take (overflowing numbers, ...)
            return Candidate(dict(values), {}, False, (f"refused: {err}",), INFEASIBLE * (3 + MAX_EXCESS))
        dropped = [f["abandoned_at_s"] for f in flights if f.get("abandoned_at_s") is not None]
        if dropped and bar is not None and bar.floor > beat:  # certainly worse: the search would not keep it
            return Candidate(dict(values), {}, False, (
                f"abandoned at {dropped[0]:.2f} s: its objective is at least {bar.floor:.6g}, above the "
                f"{beat:.6g} it had to beat" + _vehicle_note(veh, cases),), bar.floor, dropped[0])
        verdict, _ = seed_verdict(flights)
        if verdict != "stable":
            violations.append(f"{verdict} (of {len(flights)} seeds" + (
                f"; the others stopped at {dropped[0]:.2f} s, the verdict settled" if dropped else "") + ")"
                + _vehicle_note(veh, cases))
            unstable = True
            break  # its score is settled: the other vehicles cannot change it
        if fly_lateral and not inside_envelope(flights, veh):
            violations.append("fairing envelope" + _vehicle_note(veh, cases))
            excess += 1.0
        if band is not None:  # each flight's peak shock response in the band
            freq_hz = flight_srs_frequencies(veh.environment.sample_time_s)
            for f in flights:
                f.update({m: band.peak_g(freq_hz, f[m]) for m in SRS_METRICS.values()})
        for k, v in _statistics(flights, metrics).items():
            stats[k] = max(stats.get(k, -math.inf), v)
    if unstable:
        return Candidate(dict(values), {}, False, tuple(violations), INFEASIBLE * (2.0 + MAX_EXCESS))
    for k, limit in constraints.items():
        if k not in CONSTRAINT_MARGINS and not stats[f"{k}_p95"] <= limit:
            violations.append(f"{k} P95/50 {stats[f'{k}_p95']:.4g} > {limit:g}")
            excess += stats[f"{k}_p95"] / limit - 1.0
    if violations:
        return Candidate(dict(values), stats, False, tuple(violations), INFEASIBLE * (1.0 + min(excess, MAX_EXCESS)))
    return Candidate(dict(values), stats, True, (), objective.of(stats))


def _before_flight(cases, constraints: dict, span_s, floor: bool) -> tuple[dict, list, float]:
    """(the frozen margins, the violations, their excess) of what is known before a flight:
    the GN&C floor (with ``floor``) and the margin constraints, on every vehicle."""
    stats, violations, excess = {}, [], 0.0
    margins = [k for k in constraints if k in CONSTRAINT_MARGINS]
    for veh, mine in cases:
        if floor:
            fl = isolator_floor(mine, span_s, veh)
            if not fl.ok:
                low = min(fl.axial_min_hz, fl.lateral_min_hz)
                violations.append(f"GN&C floor: isolator mode {low:.3g} Hz < {fl.floor_hz:g} Hz"
                                  + _vehicle_note(veh, cases))
                excess += 1.0 + (fl.floor_hz - low) / fl.floor_hz
        if margins and mine.controller_type != "none":
            for k, v in _margins(mine, veh, span_s, disk=any("disk" in k for k in margins)).items():
                stats[k] = min(stats.get(k, math.inf), v)
    for k in margins:
        if k in stats and not stats[k] >= constraints[k]:
            violations.append(f"{k} {stats[k]:.4g} < {constraints[k]:g}")
            excess += 1.0 + (constraints[k] - stats[k]) / max(abs(constraints[k]), 1.0)
    return stats, violations, excess


def _vehicle_note(veh, cases) -> str:
    return f" on vehicle {veh.name!r}" if len(cases) > 1 else ""


@dataclass(frozen=True)
class VehicleCase:
    """A vehicle a candidate is scored on: ``vehicle`` (a :class:`~lvctrl.model._vehicle.Vehicle`,
    a name or path, None the thesis's) and ``isolator_scale``, the factor on the design's
    isolator frequency and damping ratio there: 1 for a vehicle of its own (the design file's
    isolator is at its frequency on each vehicle's payload), ``sqrt(m0 / m)`` for a payload
    mass variant (:func:`payload_variants`: the same isolator, stiffness and damping
    coefficient, on a heavier or lighter payload).

    Attributes
    ----------
    vehicle : Vehicle, str or None
        The vehicle (above).
    isolator_scale : float
        The factor on the design's isolator frequency and damping ratio (above).
    """

    vehicle: object = None
    isolator_scale: float = 1.0

    def design(self, design: Design) -> Design:
        """``design`` as it flies on this vehicle (its isolator scaled; an isolator given as a
        spring is evaluated on this vehicle's payload instead).

        Parameters
        ----------
        design : Design
            The design as its file gives it.

        Returns
        -------
        Design
            The design flown on this vehicle.
        """
        if design.isolator.stiffness_n_m is not None:
            return resolve_design(design, resolve_vehicle(self.vehicle))
        if self.isolator_scale == 1.0:
            return design
        iso = design.isolator
        return dataclasses.replace(design, isolator=dataclasses.replace(
            iso, freq_hz=iso.freq_hz * self.isolator_scale, damping_ratio=iso.damping_ratio * self.isolator_scale))

    @property
    def label(self) -> str:
        return resolve_vehicle(self.vehicle).name


def payload_variants(vehicle, masses_kg) -> tuple[VehicleCase, ...]:
    """``vehicle`` with its payload at each of ``masses_kg`` (the sub-component kept), each with
    the design's isolator as the same spring and damper: its frequency and damping ratio on the
    variant scaled by ``sqrt(m0 / m)`` (``m0``, ``m``: the mass on the isolator, nominal and
    variant).  Five-component vehicles only (an N-DoF payload's mass is its matrices').

    Parameters
    ----------
    vehicle : Vehicle, str or path
        The vehicle (None: the thesis's).
    masses_kg : sequence of float
        The payload's masses, kg, each above the sub-component's.

    Returns
    -------
    tuple of VehicleCase
        One per mass, to pass as :func:`tune`'s ``vehicles``.

    Examples
    --------
    >>> # the thesis payload is 1780 kg with a 1 kg sub-component: sqrt(1779 / 1199), sqrt(1779 / 2399)
    >>> [round(c.isolator_scale, 3) for c in payload_variants(None, [1200.0, 2400.0])]
    [1.218, 0.861]
    """
    veh = resolve_vehicle(vehicle)
    if veh.chain is not None:
        raise InputError(f"masses_kg: vehicle {veh.name!r} has an N-DoF [chain] (its payload's mass is "
                         "its matrices'); allowed: a five-component vehicle, or vehicle files of their own")
    try:
        count = len(masses_kg)
    except TypeError:
        raise InputError(f"masses_kg: got {masses_kg!r}; allowed: a list of masses, kg") from None
    if count > MAX_VEHICLE_CASES:
        raise InputError(f"masses_kg: got {count} masses; allowed: at most {MAX_VEHICLE_CASES} (each candidate "
                         "flies on every one)")
    masses = list(masses_kg)
    if not masses:
        raise InputError("masses_kg: got none; allowed: one or more masses > the sub-component's, kg")
    m0 = veh.axial_layout.isolator_mass_kg
    out = []
    for m in masses:
        if not (isinstance(m, (int, float)) and math.isfinite(m) and m > veh.payload.sub_mass_kg):
            raise InputError(f"masses_kg: got {m!r}; allowed: masses > the sub-component's "
                             f"{veh.payload.sub_mass_kg:g} kg")
        v = dataclasses.replace(veh, name=f"{veh.name} payload {m:g} kg",
                                payload=dataclasses.replace(veh.payload, mass_kg=float(m)))
        out.append(VehicleCase(v, math.sqrt(m0 / v.axial_layout.isolator_mass_kg)))
    return tuple(out)


# -- the result ------------------------------------------------------------------------------
#: the most vehicles (and payload-mass variants) a candidate is scored on
MAX_VEHICLE_CASES = 1000


def _fingerprint(*parts) -> str:
    return hashlib.sha256(repr(parts).encode()).hexdigest()[:32]


def tune(design, free, *, objective="payload_p95", constraints: dict | None = None, n_seeds: int = 8,
         held_out: int = 32, vehicles=None, span_s=(0.0, 90.0), controller=None,
         shock: ShockBand | None = None, search: SearchOptions | None = None,
         refine: RefineOptions | None = None) -> TuneResult:
    """Tune ``design``'s ``free`` parameters on the flight (module notes).

    Parameters
    ----------
    design : Design or path
        The start: its values are the search's first candidate.
    free : str, list or dict
        The free parameters (:func:`lvctrl.studies._space.free_parameters`).
    objective : str or dict
        What is minimised (:func:`lvctrl.studies._space.parse_objective`), e.g. ``"payload_p95"``.
    constraints : dict, optional
        Upper limits on the P95/50 of run metrics and lower limits on the margins
        (:func:`lvctrl.studies._space.parse_constraints`); stability on every seed, the fairing
        envelope and the GN&C floor always hold.
    n_seeds, held_out : int
        The number of search seeds (the same for every candidate) and of held-out seeds the
        result and the start are flown on afterwards (0: none).
    vehicles : list, optional
        Vehicles (or names/paths, or :class:`VehicleCase` s) the candidate is scored on, the
        worst counting (each with the design's isolator at its frequency on that vehicle's
        payload); default the thesis vehicle.  ``payload_variants(vehicle, masses_kg)`` gives a
        vehicle with its payload at several masses, the design's isolator the same spring and
        damper on each (:func:`payload_variants`).
    span_s : (float, float)
        The flight span, s.
    controller : callable, optional
        ``controller(**values)`` -> a python-control system from the design's sensor to the
        force (``control.feedback(P, K)`` convention), for parameters that are not the design's.
    shock : ShockBand, optional
        What the shock metrics ``payload_srs`` and ``sub_srs`` (in the objective or the
        constraints) are: the peak SRS over a band (Hz) from a window (s, inside the span) at a
        quality factor (:class:`~lvctrl.studies._space.ShockBand`; default 5-640 Hz over
        80-83 s, Q = 10).
    search : SearchOptions, optional
        The search's budget (the most candidates), randomness (a seed), its workers or Dask
        cluster, its checkpoint and progress line (:class:`~lvctrl.studies._search.SearchOptions`;
        default 400 candidates, seed 0, this process, no checkpoint).
    refine : RefineOptions, optional
        How the search's choice is refined (:class:`~lvctrl.studies._refine.RefineOptions`):
        its best feasible candidates re-flown on finalist seeds (default 5 on twice
        ``n_seeds``, none of them a search or a held-out seed), the best of them polished there
        (:func:`lvctrl.studies._refine.polish`; default 12 candidates per free parameter).

    Returns
    -------
    TuneResult
        The tuned design (named ``<name>_tuned``), the search's history and the held-out
        flights of the tuned design and of the start.
    """
    t_start = time.perf_counter()
    design = resolve_design(design)
    params = free_parameters(design, free, own=controller is not None)
    objective = parse_objective(objective)
    limits = parse_constraints(constraints)
    n_seeds = check_count("n_seeds", n_seeds, 2, MAX_SEEDS)
    n_held = check_count("held_out", held_out, 0, MAX_SEEDS)
    if n_held == 1:
        raise InputError("held_out: got 1; allowed: 0 (none) or at least 2 seeds (a P95/50 needs two)")
    opts = _option("search", search, SearchOptions)
    budget = opts.budget
    ex = opts.execution
    workers = usable_workers(ex.workers if ex.workers is not None else (os.cpu_count() or 1))
    check_controller(controller, workers, design, params)
    rng = opts.generator()
    vehs = _vehicle_cases(vehicles)
    span_s = (float(span_s[0]), float(span_s[1]))
    shock = _option("shock", shock, ShockBand)
    if any(m in SRS_METRICS.values() for m in objective.metrics + tuple(limits)):
        check_window(*shock.window_s, span_s, "shock.window_s")
    search_seeds = [SEARCH_SEED_BASE + i for i in range(n_seeds)]
    ref = _option("refine", refine, RefineOptions)
    n_final = check_count("refine.seeds", 2 * n_seeds if ref.seeds is None else ref.seeds, 0, MAX_SEEDS)
    polish_budget = 12 * len(params) if ref.polish is None else ref.polish
    final_seeds = [FINALIST_SEED_BASE + i for i in range(n_final)] if ref.finalists else []
    lateral_ok = _shared_lateral_verdict(design, params, vehs, search_seeds, span_s)
    grade = Grader(design, objective, limits, search_seeds, span_s, vehs, controller, lateral_ok, shock)
    fingerprint = _fingerprint(__version__, design_to_toml(design), [(p.name, p.lo, p.hi, p.log) for p in params],
                               objective.text, sorted(limits.items()), search_seeds, span_s, budget,
                               rng.bit_generator.state, [(c.label, c.isolator_scale) for c in vehs], shock)
    client, own = dask_client(ex.scheduler) if ex.scheduler is not None else (None, False)
    try:
        history = run_search(params, grade, budget=budget, rng=rng, workers=workers,
                             checkpoint=opts.checkpoint, fingerprint=fingerprint, progress=ex.progress,
                             client=client, prune=opts.prune)
    finally:
        if own:
            client.close()
    start_c = history[0]
    feas = [c for c in history if c.feasible]
    best = min(feas or history, key=lambda c: c.score)
    refined = _refine(history, Grader(design, objective, limits, final_seeds, span_s, vehs, controller, lateral_ok,
                                      shock), params, ref.finalists, polish_budget) if feas and final_seeds else None
    search_best = best
    if refined is not None:
        best, history = refined["chosen"], history + refined["polished"]
    values = best.values if feas else {p.name: p.start for p in params}
    tuned = tuned_design(design, values, controller, objective)
    held_seeds = [HELD_OUT_SEED_BASE + i for i in range(n_held)]
    held, start_held = {}, {}
    if n_held:  # the tuned values and the start's, the lateral run flown on these seeds too
        again = Grader(design, objective, limits, held_seeds, span_s, vehs, controller, None, shock)
        held, start_held = candidate_verdict(again(values)), candidate_verdict(again({p.name: p.start for p in params}))
    prov = provenance(tuned, resolve_vehicle(vehs[0].vehicle), seeds=search_seeds, span_s=span_s,
                      engine=EngineOptions())
    return TuneResult(tuned, design, params, objective, limits, tuple(search_seeds), tuple(held_seeds), best,
                      tuple(history), held, start_held, start_c, time.perf_counter() - t_start, prov,
                      tuple(final_seeds) if refined else (), refined["finalists"] if refined else (), search_best)


def _refine(history: list, grade, params, k: int, budget: int) -> dict | None:
    """The finalists re-flown on ``grade``'s seeds and the polish from the best of them
    (:mod:`lvctrl.studies._refine`): ``chosen`` (the best on the finalist seeds, polished),
    ``finalists`` ((search, re-flown) pairs) and the ``polished`` candidates (on the finalist
    seeds); None if no finalist is feasible on those seeds."""
    pairs = finalists(history, grade, k)
    good = [(s, f) for s, f in pairs if f.feasible]
    if not good:
        return None
    chosen = good[0][1]
    more = polish(params, grade, chosen, budget=budget)
    chosen = min([chosen] + [c for c in more if c.feasible], key=lambda c: c.score)
    return {"chosen": chosen, "finalists": tuple(pairs), "polished": more}


def check_controller(controller, workers: int, design: Design = None, params=()) -> None:
    """A ``ValueError`` unless ``controller`` is None or a function (one that pickles, with
    worker processes) whose system at the start values closes ``design``'s loop: checked
    before the search, not found out after it."""
    if controller is None:
        return
    if not callable(controller):
        raise InputError(f"controller: got {controller!r}; allowed: a function of the free values "
                         "returning a python-control system")
    if workers > 1:
        import pickle

        try:
            pickle.dumps(controller)
        except (pickle.PicklingError, AttributeError, TypeError) as err:
            raise InputError(f"controller: {controller!r} cannot go to worker processes ({err}); allowed: a "
                             "function defined at a module's top level, or workers=1") from None
    if design is not None:
        from ..design._frozen import loop_transfer

        start = {p.name: p.start for p in params}
        try:
            loop_transfer(candidate_design(design, start, controller))
        except (ValueError, TypeError) as err:
            raise InputError(f"controller: at the start values {start}: {err}") from None


def _vehicle_cases(vehicles) -> tuple:
    """The :class:`VehicleCase` s a candidate is scored on (each vehicle as it is, a case as
    given; one vehicle, a name or a path alone is a list of one); None: the thesis vehicle."""
    from pathlib import Path

    from ..model._vehicle import Vehicle

    if vehicles is None:
        vehicles = (None,)
    elif isinstance(vehicles, (str, Path, Vehicle, VehicleCase)):
        vehicles = (vehicles,)
    try:
        vehicles = tuple(vehicles)
    except TypeError:
        raise InputError(f"vehicles: got {vehicles!r}; allowed: a list of vehicles (Vehicle, shipped names, files "
                         "or VehicleCase)") from None
    if not vehicles:
        raise InputError("vehicles: got none; allowed: one or more vehicles (None: the thesis vehicle)")
    if len(vehicles) > MAX_VEHICLE_CASES:
        raise InputError(f"vehicles: got {len(vehicles)}; allowed: at most {MAX_VEHICLE_CASES} (each candidate "
                         "flies on every one)")
    return tuple(c if isinstance(c, VehicleCase) else VehicleCase(resolve_vehicle(c)) for c in vehicles)


def _option(name: str, value, cls):
    """``tune``'s option ``name`` as a ``cls`` (None: its defaults), or a ``ValueError`` naming it."""
    if value is None:
        return cls()
    if not isinstance(value, cls):
        raise InputError(f"{name}: got {value!r}; allowed: a {cls.__name__} or None")
    return value


def _shared_lateral_verdict(design: Design, params, vehs, seeds: list, span_s) -> tuple | None:
    """(envelope, floor) of the start's lateral run on every vehicle, flown once, when no free
    parameter changes it (neither the isolator nor a lateral controller); else None (each
    candidate flies its own)."""
    if any(p.name.startswith("isolator_") for p in params) or design.lateral is not None:
        return None
    oks = [ok for ok in (lateral_verdict(c.design(design), seeds, span_s, c.vehicle) for c in vehs) if ok is not None]
    return all(o[0] for o in oks), all(o[1] for o in oks)


def tuned_design(design: Design, values: dict, controller, objective: Objective,
                 where: str = "on the flight") -> Design:
    """The design the tune found: ``values`` set, named and described for its file (``where``
    it was tuned)."""
    tuned = candidate_design(design, values, controller)
    found = ", ".join(f"{k} {v:.6g}" for k, v in values.items())
    return dataclasses.replace(tuned, name=f"{design.name}_tuned"[:100],
                               description=f"{design.name} tuned {where} ({objective.text}): {found}",
                               source="<tune>")


@dataclass(frozen=True)
class Grader:
    """:func:`evaluate` with the tune's fixed arguments (picklable: it goes to the workers)."""

    design: Design
    objective: Objective
    constraints: dict
    seeds: list
    span_s: tuple
    vehicles: tuple
    controller: object
    lateral_ok: tuple | None
    shock: ShockBand | None = None

    def __call__(self, values: dict, beat: float | None = None) -> Candidate:
        return evaluate(self.design, values, objective=self.objective, constraints=self.constraints,
                        seeds=self.seeds, span_s=self.span_s, vehicles=self.vehicles, controller=self.controller,
                        lateral_ok=self.lateral_ok, shock=self.shock, beat=beat)

