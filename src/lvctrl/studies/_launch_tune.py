r"""Design to a launcher's envelope: tune a design's free numbers on the isolated payload's
response to a launcher's published environments (``lvctrl tune ... --launcher NAME``).

Each candidate is the design with its free values (:mod:`lvctrl.studies._space`), flown through
:func:`lvctrl.studies._launch.launch` without random histories: the numbers are exact (the
random response from ``|T|^2 x MPE``, the sine's steady state, the shock from the one
synthesised history every candidate shares), so the objective has no noise and two searches
meet at the same optimum.  The objective is a weighted sum of :data:`LAUNCH_METRICS`
(``random``, ``random_lateral``, ``sine``, ``sine_lateral``, ``shock``, ``stroke``, ``force``),
e.g. ``0.5*random+sine``; the hard constraints (:data:`LAUNCH_LIMITS`):

- the interface loops stable, axial and lateral, and the stroke inside the stops (the rattle
  space left under the worst load case, :class:`~lvctrl.studies._launch_results.StaticCase`);
- ``max_stroke_mm``: the static sag under the worst load case plus the largest dynamic stroke
  (random 3 sigma, sine, shock), within the limit;
- ``min_fundamental_hz``: the isolated system's axial fundamental at least the limit (and the
  lateral one at least the GN&C floor, always);
- ``cg_within_loads``: the payload CG's sine response (the MPE unnotched) over the design load
  factors, on both axes, at most the limit (``cg_load_ratio``; 1: no notch needed, ``10^(N/20)``:
  the sine test notched at most N dB, ``lvctrl tune --max-notch-db N``);
- ``max_force_rms_n``: the actuator's vibration RMS under the random MPE.

The search is :func:`lvctrl.studies._search.search`'s differential evolution; its best
``POLISH_STARTS`` distinct feasible candidates are then each polished locally
(:func:`lvctrl.studies._refine.polish`), the best of all the answer.

>>> parse_launch_objective("0.5*random+sine").text
'0.5*random_grms_exact+sine_peak_g_exact'
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from .._outputs import number
from .._provenance import provenance
from ..design._controllers import resolve_design
from ..errors import InputError
from ..flight._launchers import Launcher, load_launcher
from ..model._vehicle import resolve_vehicle
from ._launch import launch
from ._pruning import INFEASIBLE, MAX_EXCESS
from ._refine import RefineOptions, finalists, polish
from ._runs import format_rows
from ._search import SearchOptions
from ._search import search as run_search
from ._space import Objective, free_parameters, weighted_terms
from ._tune import candidate_design, check_controller, tuned_design
from ._tuned import Candidate, TuneResult

__all__ = ["tune_launch", "LaunchGrader", "launch_stats", "parse_launch_objective", "LAUNCH_METRICS",
           "LAUNCH_LIMITS", "LaunchTuneResult"]

#: the launch metrics an objective sums: short name -> the statistic's name (``<name>_exact``)
LAUNCH_METRICS = {"random": "random_grms", "random_lateral": "random_lateral_grms", "sine": "sine_peak_g",
                  "sine_lateral": "sine_lateral_peak_g", "shock": "shock_srs_g", "stroke": "stroke_mm",
                  "force": "force_rms_n"}
#: the hard constraints a launch tune takes: name -> the statistic limited and how
LAUNCH_LIMITS = {"max_stroke_mm": ("stroke_mm", "max"), "min_fundamental_hz": ("fundamental_hz", "min"),
                 "cg_within_loads": ("cg_load_ratio", "max"), "max_force_rms_n": ("force_rms_n", "max")}
STAT = "exact"
#: the local polish starts from this many of the search's best distinct feasible candidates
POLISH_STARTS = 3
#: the shock objective's band, Hz: the payload's peak SRS over it
SHOCK_BAND_HZ = (100.0, 1000.0)


def parse_launch_objective(objective) -> Objective:
    """An :class:`~lvctrl.studies._space.Objective` of launch metrics: ``"random"``,
    ``"0.5*random+sine"`` or ``{"random": 0.5, "sine": 1.0}`` (names of :data:`LAUNCH_METRICS`
    or their statistics' names)."""
    known = {**LAUNCH_METRICS, **{v: v for v in LAUNCH_METRICS.values()}}

    def term(name):
        if name not in known:
            raise InputError(f"objective: {name!r} is not a launch metric; allowed: " + ", ".join(LAUNCH_METRICS))
        return known[name], STAT

    return weighted_terms(objective, term, "[weight*]<launch metric>", "random")


def launch_stats(res, band_hz=SHOCK_BAND_HZ) -> dict:
    """The numbers a launch tune grades, ``<metric>_exact`` (module notes), of a
    :class:`~lvctrl.studies._launch_results.LaunchResult` flown without random histories.

    Parameters
    ----------
    res : LaunchResult
    band_hz : (float, float)
        The shock metric's band, Hz.

    Returns
    -------
    dict
    """
    import numpy as np

    out = {}
    for ax, key in (("axial", "random_grms"), ("lateral", "random_lateral_grms")):
        if ax in res.random:
            out[f"{key}_{STAT}"] = res.random[ax].exact_grms["payload"]
    for ax, key in (("axial", "sine_peak_g"), ("lateral", "sine_lateral_peak_g")):
        if ax in res.sine:
            out[f"{key}_{STAT}"] = res.sine[ax].peak_g
    if "axial" in res.shock:
        sh = res.shock["axial"]
        sel = (sh.freq_hz >= band_hz[0]) & (sh.freq_hz <= band_hz[1]) & np.isfinite(sh.response_srs_g)
        out[f"shock_srs_g_{STAT}"] = float(np.max(sh.response_srs_g[sel])) if np.any(sel) else math.nan
    sag = max((abs(c.sag_m) for c in res.static), default=0.0)
    out[f"stroke_mm_{STAT}"] = 1e3 * (sag + res.dynamic_stroke_m)
    out[f"fundamental_hz_{STAT}"] = res.fundamentals_hz["axial"]
    out[f"lateral_fundamental_hz_{STAT}"] = res.fundamentals_hz["lateral"]
    ratios = [float(np.max(s.cg_g)) / s.limit_g for s in res.sine.values() if s.limit_g]
    out[f"cg_load_ratio_{STAT}"] = max(ratios) if ratios else math.nan
    out[f"force_rms_n_{STAT}"] = res.random["axial"].exact_force_rms_n if "axial" in res.random else math.nan
    return out


@dataclass(frozen=True)
class LaunchGrader:
    """One candidate through the launcher's environments, graded (module notes; picklable: it
    goes to the workers)."""

    design: object
    objective: Objective
    constraints: dict
    launcher: Launcher
    loads: Launcher | None
    vehicle: object
    controller: object = None
    stop_mm: float | None = None

    def __call__(self, values: dict, beat: float | None = None) -> Candidate:
        try:
            cand = candidate_design(self.design, values, self.controller)
            res = launch(cand, self.launcher, vehicle=self.vehicle, n_seeds=0, loads=self.loads,
                         stop_mm=self.stop_mm, sweep=False)
        except ValueError as err:  # not a design, or a loop unstable at the interface
            return Candidate(dict(values), {}, False, (f"refused: {err}",), INFEASIBLE * (2 + MAX_EXCESS))
        stats = launch_stats(res)
        violations, excess = [], 0.0
        left = min((c.rattle_left_m for c in res.static), default=res.stop_m - res.dynamic_stroke_m)
        if left < 0:  # bottoms out on its stops, whatever the limits asked
            violations.append(f"rattle space: the stroke passes the {1e3 * res.stop_m:g} mm stop by "
                              f"{-1e3 * left:.3g} mm")
            excess += -left / res.stop_m
        floor = res.fundamentals_hz["gnc_floor"]
        if not stats[f"lateral_fundamental_hz_{STAT}"] >= floor:
            violations.append(f"lateral fundamental {stats[f'lateral_fundamental_hz_{STAT}']:.3g} Hz below the "
                              f"GN&C floor {floor:g} Hz")
            excess += floor / max(stats[f"lateral_fundamental_hz_{STAT}"], 1e-9) - 1.0
        for name, limit in self.constraints.items():
            key, how = LAUNCH_LIMITS[name]
            got = stats[f"{key}_{STAT}"]
            if not math.isfinite(got):
                continue  # what the launcher file does not give is not limited
            bad = got > limit if how == "max" else got < limit
            if bad:
                violations.append(f"{key} {got:.4g} {'>' if how == 'max' else '<'} {limit:g}")
                excess += (got / limit if how == "max" else limit / max(got, 1e-9)) - 1.0
        if violations:
            return Candidate(dict(values), stats, False, tuple(violations),
                             INFEASIBLE * (1.0 + min(excess, MAX_EXCESS)))
        if not self.objective.covers(stats) or not math.isfinite(self.objective.of(stats)):
            return Candidate(dict(values), stats, False, ("the launcher file does not give the objective's "
                                                          "environment",), INFEASIBLE * (2 + MAX_EXCESS))
        return Candidate(dict(values), stats, True, (), self.objective.of(stats))


@dataclass(frozen=True, eq=False)
class LaunchTuneResult(TuneResult):
    """A launch tune's result: a :class:`~lvctrl.studies._tuned.TuneResult` whose numbers are the
    exact launch metrics (no seeds), with the launcher it was tuned to and the polish's gain.

    Attributes
    ----------
    launcher : str
        The launcher tuned to.
    polished_from : float
        The search's best score before the polish (NaN: no polish).
    """

    launcher: str = ""
    polished_from: float = math.nan

    def file_header(self) -> list[str]:
        """The lines the tuned design file opens with (TOML comments): how it was found against the launcher.

        Returns
        -------
        list of str
            The comment lines, each starting with ``#``.
        """
        free = ", ".join(f"{p.name} {p.lo:g}:{p.hi:g}" + (" log" if p.log else "") for p in self.parameters)
        lims = ", ".join(f"{k} {v:g}" for k, v in self.constraints.items())
        return ([self.provenance.line()] if self.provenance is not None else []) + [
            f"# tuned to launcher {self.launcher} by lvctrl.tune from design {self.start.name!r} ({self.start.source})",
            f"# objective {self.objective.text}; constraints: interface loops stable, GN&C floor"
            + (f", {lims}" if lims else ""),
            f"# free: {free}",
            f"# search: differential evolution, {len(self.history)} candidates, exact (no seeds); "
            f"objective {self.best.score:.6g} (start "
            + (f"{self.start_candidate.score:.6g}" if self.start_candidate.feasible else "infeasible")
            + f", before the polish {self.polished_from:.6g})"]

    def report(self) -> str:
        """The launch tune as text: the parameters found and the exact launch metrics.

        Returns
        -------
        str
            Several lines.
        """
        cols = (("random Grms", "random_grms", ".3f"), ("lateral Grms", "random_lateral_grms", ".3f"),
                ("sine peak g", "sine_peak_g", ".3f"), ("shock SRS g", "shock_srs_g", ".1f"),
                ("stroke mm", "stroke_mm", ".2f"), ("fundamental Hz", "fundamental_hz", ".2f"),
                ("CG / loads", "cg_load_ratio", ".2f"), ("force N RMS", "force_rms_n", ".0f"))
        lines = [f"tuned {self.start.name} -> {self.design.name} to {self.launcher}: objective {self.objective.text}, "
                 f"{len(self.history)} candidates, {sum(c.feasible for c in self.history)} feasible, "
                 f"{self.elapsed_s:.1f} s"]
        if self.provenance is not None:
            lines.append(self.provenance.line())
        if not self.feasible:
            lines.append("NO FEASIBLE CANDIDATE (the start design is returned): the least violated one broke "
                         + "; ".join(self.best.violations))
        for p in self.parameters:
            lines.append(f"  {p.name:<24} {p.start:>12.6g} -> {self.best.values.get(p.name, p.start):>12.6g}"
                         f"   ({p.lo:g}:{p.hi:g}{', log' if p.log else ''})")
        body = [[label] + [number(c.stats.get(f"{k}_{STAT}"), fmt) for _, k, fmt in cols]
                + [number(c.score, ".5g") if c.feasible else "infeasible"]
                for label, c in (("start", self.start_candidate), ("tuned", self.best)) if c is not None and c.stats]
        lines += ["  " + x for x in format_rows(["", *(c[0] for c in cols), "objective"], body)]
        lines.append(f"  the local polish took the objective from {self.polished_from:.6g} to {self.best.score:.6g}")
        return "\n".join(lines)


def tune_launch(design, free, launcher, *, objective="random", constraints: dict | None = None,
                loads=None, vehicle=None, controller=None, stop_mm: float | None = None,
                search: SearchOptions | None = None, refine: RefineOptions | None = None) -> LaunchTuneResult:
    """Tune ``design``'s ``free`` parameters to ``launcher``'s environments (module notes).

    Parameters
    ----------
    design : Design or path
        The start.
    free : str, list or dict
        The free parameters (:func:`lvctrl.studies._space.free_parameters`).
    launcher : Launcher, str or path
        The launcher file (``lvctrl launchers``).
    objective : str or dict
        A weighted sum of :data:`LAUNCH_METRICS` (:func:`parse_launch_objective`).
    constraints : dict, optional
        :data:`LAUNCH_LIMITS` names to limits (``cg_within_loads``: 1.0).
    loads : Launcher, str or path, optional
        The design load factors' file (default the launcher's).
    vehicle : Vehicle, str or path, optional
        Whose payload (default the thesis vehicle's).
    controller : callable, optional
        A user's controller of the free values (:func:`lvctrl.studies._tune.with_controller`).
    stop_mm : float, optional
        The isolator's travel to its stops, mm.
    search : SearchOptions, optional
        The search's budget (the most candidates; default 400), seed, workers and progress line.
    refine : RefineOptions, optional
        Its ``polish``: the local polish's most candidates from each start (default 40 per free
        parameter; 0: none); the objective being exact, there are no finalists to re-score.

    Returns
    -------
    LaunchTuneResult
    """
    t0 = time.perf_counter()
    veh = resolve_vehicle(vehicle)
    design = resolve_design(design, veh)
    params = free_parameters(design, free, own=controller is not None)
    obj = parse_launch_objective(objective)
    limits = dict(constraints or {})
    for name, value in limits.items():
        if name not in LAUNCH_LIMITS:
            raise InputError(f"constraints: got {name!r}; allowed: " + ", ".join(LAUNCH_LIMITS))
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
            raise InputError(f"constraints {name}: got {value!r}; allowed: a number > 0")
    ref = refine if refine is not None else RefineOptions()
    if not isinstance(ref, RefineOptions):
        raise InputError(f"refine: got {refine!r}; allowed: a RefineOptions or None")
    polish_budget = 40 * len(params) if ref.polish is None else ref.polish
    opts = search if search is not None else SearchOptions()
    workers = int(opts.execution.workers or 1)
    if opts.execution.scheduler is not None:
        raise InputError("search.execution.scheduler: got a Dask scheduler; allowed: None (a launch tune runs "
                         "on local processes: each candidate is a few exact evaluations)")
    check_controller(controller, workers, design, params)
    lau, qs = load_launcher(launcher), (None if loads is None else load_launcher(loads))
    grade = LaunchGrader(design, obj, limits, lau, qs, veh, controller, stop_mm)
    history = run_search(params, grade, budget=opts.budget, rng=opts.generator(), workers=workers,
                         progress=opts.execution.progress)
    feas = [c for c in history if c.feasible]
    best = min(feas or history, key=lambda c: c.score)
    before = best.score
    if feas and polish_budget:  # polished from each of the best few (the search's basins), the best kept
        for _, start in finalists(history, grade, POLISH_STARTS):
            more = polish(params, grade, start, budget=polish_budget)
            history = history + more
            best = min([best] + [c for c in more if c.feasible], key=lambda c: c.score)
    values = best.values if feas else {p.name: p.start for p in params}
    tuned = tuned_design(design, values, controller, obj, where=f"to launcher {lau.name}")
    return LaunchTuneResult(tuned, design, params, obj, limits, (), (), best, tuple(history), {}, {}, history[0],
                            time.perf_counter() - t0, provenance(tuned, veh), launcher=lau.name,
                            polished_from=before)
