"""What a tune evaluates and finds: :class:`Candidate` (one evaluated candidate) and
:class:`TuneResult` (the tuned design, the search history, the held-out numbers; its report,
tuned file with provenance, CSV history and figures) of :func:`lvctrl.studies._tune.tune`.

>>> c = Candidate({"kp": 80.0}, {"payload_rms_g_p95": 0.35}, True, (), 0.35)
>>> candidate_verdict(c)
{'payload_rms_g_p95': 0.35, 'feasible': True, 'violations': []}
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from .._outputs import atomic_open, csv_rows, number
from ..design._files import Design, design_to_toml
from ._runs import format_rows
from ._space import CONSTRAINT_MARGINS, Objective, metric_name

__all__ = ["Candidate", "TuneResult", "candidate_verdict"]


@dataclass(frozen=True)
class Candidate:
    """One evaluated candidate: its parameter ``values``, the statistics over the seeds
    (``<metric>_mean``, ``<metric>_p95``, the margins), whether it is ``feasible``, why not
    (``violations``) and its ``score`` (the objective, or :data:`~lvctrl.studies._pruning.INFEASIBLE` and more).

    ``abandoned_at_s``: its flights were stopped there, its objective already certainly above
    the score it competed with (:class:`~lvctrl.studies._pruning.Bar`); its ``score`` is then that
    lower bound, it has no statistics and is not feasible (not shown to be; None: flown to the end).

    Attributes
    ----------
    values : dict
        Free parameter -> its value (in the parameter's unit: Hz, N/(m/s^2), ...).
    stats : dict
        ``<metric>_mean``, ``<metric>_p95`` (the metric's unit) and the margins (dB, deg).
    feasible : bool
        Whether every constraint held on every seed.
    violations : tuple of str
        What did not, one sentence each.
    score : float
        The objective (the metric's unit, or a weighted sum), lower is better.
    abandoned_at_s : float or None
        Where its flights were stopped (above).
    """

    values: dict
    stats: dict
    feasible: bool
    violations: tuple
    score: float
    abandoned_at_s: float | None = None

    def summary(self) -> dict:
        """The candidate as JSON values (a checkpoint's line).

        Returns
        -------
        dict
            ``values``, ``stats``, ``feasible``, ``violations``, ``score`` and ``abandoned_at_s``.
        """
        return {"values": self.values, "stats": self.stats, "feasible": self.feasible,
                "violations": list(self.violations), "score": self.score, "abandoned_at_s": self.abandoned_at_s}

    @classmethod
    def from_summary(cls, d: dict) -> "Candidate":
        t = d.get("abandoned_at_s")
        return cls(dict(d["values"]), dict(d["stats"]), bool(d["feasible"]), tuple(d["violations"]),
                   float(d["score"]), None if t is None else float(t))


def candidate_verdict(c: Candidate) -> dict:
    """A candidate's statistics with its verdict (``feasible``, ``violations``)."""
    return dict(c.stats, feasible=c.feasible, violations=list(c.violations))


def _verdict_text(feasible: bool, violations) -> str:
    return "feasible (stable on every seed, every constraint met)" if feasible else \
        "INFEASIBLE: " + "; ".join(violations)


@dataclass(frozen=True, eq=False)
class TuneResult:
    """What :func:`~lvctrl.studies._tune.tune` found.

    ``design``: the tuned design (the best feasible candidate; the start if none is better);
    ``start``: the design it started from; ``best``: its :class:`Candidate` on the seeds it was
    chosen on (the finalist seeds, after the finalists were re-flown and the choice polished;
    the search seeds without finalists); ``history``: every candidate in the order evaluated
    (the polish's last, on the finalist seeds); ``held_out`` and ``start_held_out``: the
    statistics of the tuned and the start design on the held-out seeds (empty with none);
    ``finalist_seeds`` and ``finalists``: the seeds and the ``(search, re-flown)`` candidate
    pairs of :func:`lvctrl.studies._refine.finalists`; ``search_best``: the search's own best.

    Attributes
    ----------
    design, start : Design
        The tuned design and the one it started from.
    parameters : tuple of FreeParameter
        The free parameters with their bounds.
    objective : Objective
        What was minimised.
    constraints : dict
        The limits (metric -> its bound, in the metric's unit).
    search_seeds, held_out_seeds : tuple of int
        The seeds the search flew every candidate on, and the held-out ones.
    best : Candidate
        The chosen candidate (above).
    history : tuple of Candidate
        Every candidate in the order evaluated.
    held_out, start_held_out : dict
        The tuned and the start design's statistics on the held-out seeds.
    start_candidate : Candidate or None
        The start as the search scored it.
    elapsed_s : float
        The tune's wall time, s.
    provenance : Provenance or None
        What made it.
    finalist_seeds, finalists : tuple
        The finalists' seeds and ``(search, re-flown)`` candidate pairs.
    search_best : Candidate or None
        The search's own best.
    """

    design: Design
    start: Design
    parameters: tuple
    objective: Objective
    constraints: dict
    search_seeds: tuple
    held_out_seeds: tuple
    best: Candidate
    history: tuple = field(repr=False)
    held_out: dict = field(default_factory=dict)
    start_held_out: dict = field(default_factory=dict)
    start_candidate: Candidate | None = None
    elapsed_s: float = 0.0
    #: what made it: the tuned design and the (first) vehicle by name and content hash, lvctrl's
    #: version, the search seeds, the span (:class:`lvctrl._provenance.Provenance`)
    provenance: object = None
    finalist_seeds: tuple = ()
    finalists: tuple = ()
    search_best: Candidate | None = None

    @property
    def chosen_on(self) -> str:
        """The seeds :attr:`best` was chosen on, as words."""
        return "finalist seeds" if self.finalist_seeds else "search seeds"

    def selection_lines(self) -> list[str]:
        """The finalists re-flown, the polish, and the selection bias of the choice (held out
        against the seeds it was chosen on, and against the search's score).

        Returns
        -------
        list of str
            The lines (empty without finalists).
        """
        from ._refine import selection_bias

        out = []
        if self.finalists:
            out.append(f"  finalists re-flown on {len(self.finalist_seeds)} more seeds: " + ", ".join(
                f"{s.score:.4g} -> {f.score:.4g}" if f.feasible else f"{s.score:.4g} -> infeasible"
                for s, f in self.finalists))
            first = min((f for _, f in self.finalists if f.feasible), key=lambda c: c.score, default=None)
            if first is not None and first.score > self.best.score:
                out.append(f"  the polish from the best of them: {first.score:.5g} -> {self.best.score:.5g}")
        if self.held_out and self.objective.covers(self.held_out) and self.best.feasible:
            held = self.objective.of(self.held_out)
            out.append(f"  selection bias: held out {held:.5g} against {self.best.score:.5g} on the {self.chosen_on} "
                       f"({100 * selection_bias(self.best.score, held):+.1f} %)" + (
                           f" and {self.search_best.score:.5g}, the search's best on its seeds "
                           f"({100 * selection_bias(self.search_best.score, held):+.1f} %)"
                           if self.search_best is not None and self.search_best.feasible else ""))
        return out

    @property
    def feasible(self) -> bool:
        return self.best.feasible

    @property
    def abandoned(self) -> int:
        """How many candidates' flights were stopped once they could no longer win
        (``SearchOptions(prune=True)``): they are not on :meth:`pareto_front`."""
        return sum(c.abandoned_at_s is not None for c in self.history)

    def file_header(self) -> list[str]:
        """The lines the tuned design file opens with (TOML comments): how it was found.

        Returns
        -------
        list of str
            The comment lines, each starting with ``#``.
        """
        free = ", ".join(f"{p.name} {p.lo:g}:{p.hi:g}" + (" log" if p.log else "") for p in self.parameters)
        lims = ", ".join(f"{k} {'>=' if k in CONSTRAINT_MARGINS else '<='} {v:g}" for k, v in self.constraints.items())
        return ([self.provenance.line()] if self.provenance is not None else []) + [
                f"# tuned on the flight by lvctrl.tune from design {self.start.name!r} ({self.start.source})",
                f"# objective {self.objective.text}; constraints: stable on every seed, fairing envelope, "
                f"GN&C floor" + (f", {lims}" if lims else ""),
                f"# free: {free}",
                f"# search: differential evolution, {len(self.history)} candidates on "
                f"{len(self.search_seeds)} seeds ({self.search_seeds[0]}..{self.search_seeds[-1]})"
                + (f", the best {len(self.finalists)} re-flown and polished on {len(self.finalist_seeds)} seeds "
                   f"({self.finalist_seeds[0]}..{self.finalist_seeds[-1]})" if self.finalist_seeds else ""),
                f"# objective on the {self.chosen_on} {self._objective(self.best.stats)} (start on the search "
                f"seeds {self._objective(self.start_candidate.stats if self.start_candidate else {})})"] + (
               [f"# held out ({len(self.held_out_seeds)} seeds): objective {self._objective(self.held_out)}, "
                f"start {self._objective(self.start_held_out)}"] if self.held_out_seeds else [])

    def _objective(self, stats: dict) -> str:
        """The objective of ``stats`` as text, or why there is none (a candidate not flown to
        the end: unstable, or infeasible before its flight)."""
        if self.objective.covers(stats):
            return f"{self.objective.of(stats):.6g}"
        return "none (not flown to the end: infeasible)"

    def save(self, path) -> Path:
        """Write the tuned design file (with :meth:`file_header` above it), atomically.

        Parameters
        ----------
        path : str or path
            The design file to write.

        Returns
        -------
        Path
            Where it was written.
        """
        import tomllib

        from ..design._files import parse_design

        text = "\n".join(self.file_header()) + "\n" + design_to_toml(self.design)
        parse_design(tomllib.loads(text), source=str(path))  # it loads back, or a ValueError
        with atomic_open(path, "w") as fh:
            fh.write(text)
        return Path(path)

    def report(self) -> str:
        """The tune as text: the parameters found and the numbers, search and held-out seeds.

        Returns
        -------
        str
            Several lines.
        """
        lines = [f"tuned {self.start.name} -> {self.design.name}: objective {self.objective.text}, "
                 f"{len(self.history)} candidates, {sum(c.feasible for c in self.history)} feasible, "
                 + (f"{self.abandoned} abandoned (certainly worse than the one each competed with), "
                    if self.abandoned else "") + f"{self.elapsed_s:.1f} s"]
        if self.provenance is not None:
            lines += [self.provenance.line()] + self.provenance.warnings()
        if not self.feasible:
            lines.append("NO FEASIBLE CANDIDATE (the start design is returned): the least violated one, "
                         "below, broke " + "; ".join(self.best.violations))
        for p in self.parameters:
            lines.append(f"  {p.name:<24} {p.start:>12.6g} -> {self.best.values.get(p.name, p.start):>12.6g}"
                         f"   ({p.lo:g}:{p.hi:g}{', log' if p.log else ''})")
        cols = (("payload g", "payload_rms_g", "mean", 1.0, ".4f"),
                ("P95/50", "payload_rms_g", "p95", 1.0, ".4f"),
                ("sub g P95/50", "sub_rms_g", "p95", 1.0, ".4f"),
                ("force N P95/50 total", "actuator_rms_n", "p95", 1.0, ".0f"),
                ("vibration", "actuator_vibration_rms_n", "p95", 1.0, ".0f"),
                ("stroke mm P95/50", "peak_stroke_m", "p95", 1e3, ".3f"))
        body = []
        for label, stats in (("start, search seeds", self.start_candidate.stats if self.start_candidate else {}),
                             (f"tuned, {self.chosen_on}", self.best.stats), ("start, held out", self.start_held_out),
                             ("tuned, held out", self.held_out)):
            if stats and "payload_rms_g_mean" in stats:  # flown to the end
                body.append([label] + [number(stats.get(f"{k}_{s}", float("nan")) * scale, fmt)
                                       for _, k, s, scale, fmt in cols]
                            + [number(self.objective.of(stats), ".5g") if self.objective.covers(stats) else "n/a"])
        lines += ["  " + x for x in format_rows(["", *(c[0] for c in cols), "objective"], body)]
        lines += self.selection_lines()
        start = self.start_candidate
        if start is not None and not start.feasible:
            lines.append("  start on the search seeds: " + _verdict_text(False, start.violations))
        for label, held in (("start", self.start_held_out), ("tuned", self.held_out)):
            if held:
                lines.append(f"  {label} on the {len(self.held_out_seeds)} held-out seeds: "
                             + _verdict_text(held.get("feasible"), held.get("violations", ())))
        return "\n".join(lines)

    def plot_convergence(self, path=None):
        """The best feasible objective against the candidates evaluated (a figure; written to
        ``path`` if given).

        Parameters
        ----------
        path : str or path, optional
            Where the figure is written (None: returned open).

        Returns
        -------
        matplotlib.figure.Figure
            The figure (written to ``path`` and closed when a path is given).
        """
        from ..plotting import plot_tune_convergence

        return plot_tune_convergence(self, path)

    def plot_pareto(self, path=None, *, against: str = "actuator_rms_n"):
        """Every feasible candidate's objective against ``against``'s P95/50 (a run metric or
        ``force``, ``stroke``, ``power``), the non-dominated front drawn through them (a
        figure; written to ``path`` if given).

        Parameters
        ----------
        path : str or path, optional
            Where the figure is written (None: returned open).
        against : str
            The metric on the horizontal axis (its P95/50).

        Returns
        -------
        matplotlib.figure.Figure
            The figure (written to ``path`` and closed when a path is given).
        """
        from ..plotting import plot_tune_pareto

        return plot_tune_pareto(self, path, against=metric_name(against, "against"))

    def pareto_front(self, against: str = "actuator_rms_n") -> list[Candidate]:
        """The feasible candidates no other beats on both the objective and ``against`` (of those
        flown to the end: a tune with ``SearchOptions(prune=False)`` flies every one, as
        ``lvctrl tune --pareto`` does).

        Parameters
        ----------
        against : str
            The second objective: a run metric (its P95/50).

        Returns
        -------
        list of Candidate
            The front, by ``against``.
        """
        against = metric_name(against, "against")
        if self.abandoned:
            import warnings

            warnings.warn(f"pareto_front: {self.abandoned} of the {len(self.history)} candidates were abandoned "
                          "(not flown to the end) and are not on it; tune with SearchOptions(prune=False) for "
                          "the front of every candidate", RuntimeWarning, stacklevel=2)
        feas = sorted((c for c in self.history if c.feasible and f"{against}_p95" in c.stats),
                      key=lambda c: (c.stats[f"{against}_p95"], c.score))
        front, best = [], math.inf
        for c in feas:
            if c.score < best:
                front.append(c)
                best = c.score
        return front

    def to_csv(self, path) -> Path:
        """Every candidate evaluated, in order: its values, feasibility, score, violations and
        the statistics over the search seeds (written atomically, after a first ``#`` line
        naming what made it).

        Parameters
        ----------
        path : str or path
            Where the CSV is written (through a temporary file renamed into place).

        Returns
        -------
        Path
            Where it was written.
        """

        stats = sorted({k for c in self.history for k in c.stats})
        names = [p.name for p in self.parameters]
        with csv_rows(path, self.provenance) as w:
            w.writerow(["candidate", *names, "feasible", "score", "abandoned_at_s", *stats, "violations"])
            for i, c in enumerate(self.history, 1):
                w.writerow([i, *(repr(float(c.values.get(n, math.nan))) for n in names), int(c.feasible),
                            repr(c.score), "" if c.abandoned_at_s is None else repr(c.abandoned_at_s),
                            *(repr(c.stats.get(k, math.nan)) for k in stats), "; ".join(c.violations)])
        return Path(path)
