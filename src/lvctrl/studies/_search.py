r"""The search of a tune: scipy's differential evolution over :class:`~lvctrl.studies._space.FreeParameter` s,
checkpointed and parallel over a generation.

``scipy.optimize.differential_evolution``: global, derivative-free, bounded, indifferent
to the objective's steps where a verdict flips, parallel over a generation's candidates
(``workers=``, ``updating="deferred"``) and reproducible from a seeded
``numpy.random.Generator``; it ships with scipy, a core dependency.  The first population is
the start and a Latin hypercube around it (:func:`latin_hypercube`, the draws of
``scipy.stats.qmc.LatinHypercube``), so the result is never worse than a feasible start; its
size is ``min(10 d, budget / 5)`` (at least 5) for ``d`` free parameters, and whole
generations fill the budget.  The search runs on the
unit cube (a parameter's :meth:`~lvctrl.studies._space.FreeParameter.value` maps it, on the
logarithm where its bounds span a decade).

**Abandoned candidates.** Differential evolution keeps a trial only if it scores at most the
population member it competes with (``updating="deferred"``: trial ``i`` of a generation
against member ``i``, the members as the solver's callback shows them after each generation).
With ``prune`` each trial is flown against that member's score (``grade(values, beat)``): one
whose flights show it certainly above is stopped there and scores its lower bound, above the
member's, so the solver drops it as it would have dropped the finished flight: the search asks
for the same candidates and ends at the same best.  After each generation the members kept are
checked against the solver's own; a difference (another scipy) stops the search with an error
rather than let a bound stand for a score.

**Checkpoint.** With ``checkpoint=PATH`` every evaluated candidate is written there (atomically,
after each generation); a search started again with the same arguments replays itself from
it (the same seeded search asks for the same candidates) and goes on where it stopped.

>>> population_size(3, 400), population_size(5, 400), population_size(12, 720)
(30, 50, 120)
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._outputs import Progress, atomic_open
from .._validation import check_count, check_flag
from ..errors import InputError
from ._runs import Execution, execution_options, parallel_map
from ._space import FreeParameter
from ._tuned import Candidate

__all__ = ["search", "population_size", "latin_hypercube", "SearchOptions"]


#: the most candidates a search's budget may ask for
MAX_BUDGET = 1_000_000


@dataclass(frozen=True)
class SearchOptions:
    """How :func:`lvctrl.tune <lvctrl.studies._tune.tune>` and
    :func:`lvctrl.tune_launch <lvctrl.studies._launch_tune.tune_launch>` search: how many
    candidates, their randomness and where they run.

    Parameters
    ----------
    budget : int
        The most candidates evaluated (at least 5; default 400): whole generations of the
        population, so ``population * (budget // population)`` of them (:func:`population_size`).
    rng : numpy.random.Generator or int
        The search's randomness (an int seeds a new Generator; default 0): the same seed gives
        the same candidates.
    execution : Execution
        Where a generation's candidates fly (:class:`~lvctrl.studies._runs.Execution`; default
        this process alone, ``Execution(workers=1)``: a search's generations are small, and
        spreading them is the caller's choice), and a progress line on stderr after each.
    checkpoint : path, optional
        Where evaluated candidates are kept, and a tune resumed from.
    prune : bool
        Stop a candidate's flights once it certainly scores worse than the one it competes with
        (module notes: the same search, the same best; those candidates are then not flown to
        the end, so a Pareto front of every candidate wants False).
    """

    budget: int = 400
    rng: object = 0
    execution: Execution = Execution(workers=1)
    checkpoint: object = None
    prune: bool = True

    def __post_init__(self):
        object.__setattr__(self, "budget", check_count("budget", self.budget, 5, MAX_BUDGET))
        execution_options(self.execution)
        check_flag("prune", self.prune)
        if not (isinstance(self.rng, np.random.Generator)
                or isinstance(self.rng, (int, np.integer)) and not isinstance(self.rng, bool) and self.rng >= 0):
            raise InputError(f"rng: got {self.rng!r}; allowed: a numpy.random.Generator or an integer >= 0")

    def generator(self) -> np.random.Generator:
        """The search's Generator (a new one seeded by an int).

        Returns
        -------
        numpy.random.Generator
            The Generator given, or a new one seeded by the int.
        """
        return self.rng if isinstance(self.rng, np.random.Generator) else np.random.default_rng(self.rng)


@dataclass(frozen=True)
class _Against:
    """``grade(values, beat)`` of one ``(values, beat)`` (what goes to a worker)."""

    grade: object

    def __call__(self, item):
        values, beat = item
        return self.grade(values) if beat is None else self.grade(values, beat)


class _Evaluations:
    """The candidates asked for, by their unit-cube point: evaluated once (a checkpoint's are
    read back; an abandoned one again unless it is above the new bar too), a generation at a
    time on the workers; with ``prune`` each against the member it competes with."""

    def __init__(self, params, grade, workers, checkpoint, fingerprint, progress, budget, client=None,
                 prune=False):
        self.params, self.grade, self.workers, self.client = params, grade, workers, client
        self.checkpoint, self.fingerprint, self.progress, self.budget = checkpoint, fingerprint, progress, budget
        self.prune = prune
        self.members: list | None = None  # the population as (point, score), the solver's order
        self.done: dict = {}
        self.order: list = []   # the candidates in the order the search asked for them
        self.line = Progress("tune", budget, "candidates", on=progress)
        if checkpoint is not None and Path(checkpoint).exists():
            self._read()

    def _read(self):
        where = f"checkpoint {str(self.checkpoint)!r}"
        try:
            data = json.loads(Path(self.checkpoint).read_text())
            if not isinstance(data, dict) or not isinstance(data.get("evaluations"), list):
                raise InputError("no {\"fingerprint\": ..., \"evaluations\": [...]} object")
            ok = data.get("fingerprint") == self.fingerprint
        except (OSError, ValueError) as err:
            raise InputError(f"{where}: not a tune checkpoint ({err}); allowed: a file an earlier tune wrote, or a "
                             "new path") from None
        if not ok:
            raise InputError(f"{where}: written by a different tune (design, free parameters, objective, "
                             "constraints, seeds, budget or seed differ); allowed: the same arguments to resume, "
                             "or a new path")
        for i, e in enumerate(data["evaluations"]):
            try:
                u = tuple(float(x) for x in e["u"])
                if len(u) != len(self.params):
                    raise InputError(f"a point of {len(u)} values for {len(self.params)} parameters")
                self.done[u] = Candidate.from_summary(e["candidate"])
            except (KeyError, TypeError, ValueError, AttributeError) as err:
                raise InputError(f"{where}: evaluation {i} is damaged ({type(err).__name__}: {err}); allowed: a "
                                 "file an earlier tune wrote (delete it to start afresh)") from None

    def _write(self):
        if self.checkpoint is None:
            return
        entries = [{"u": list(k), "candidate": c.summary()} for k, c in self.done.items()]
        with atomic_open(self.checkpoint, "w") as fh:
            json.dump({"fingerprint": self.fingerprint, "evaluations": entries}, fh, allow_nan=True)

    def values(self, u) -> dict:
        return {p.name: p.value(x) for p, x in zip(self.params, u)}

    def map(self, _func, points):
        """What ``differential_evolution(workers=...)`` calls: the scores of a generation."""
        keys = [tuple(float(x) for x in u) for u in points]
        trials = self.members is not None and len(keys) == len(self.members)
        beats = [m[1] if self.prune and trials else None for m in (self.members if trials else keys)]
        todo = {}
        for k, beat in zip(keys, beats):
            if k in todo:  # twice in a generation: flown against the higher bar
                todo[k] = None if todo[k] is None or beat is None else max(todo[k], beat)
                continue
            c = self.done.get(k)
            if c is None or c.abandoned_at_s is not None and not (beat is not None and c.score > beat):
                todo[k] = beat
        if todo:
            # one candidate at a time: their costs differ (one that fails before its flight costs
            # nothing), so that a generation does not wait on a worker's last long chunk
            got = parallel_map(_Against(self.grade), [(self.values(k), b) for k, b in todo.items()],
                               workers=self.workers, client=self.client, chunksize=1)
            self.done.update(zip(todo, got))
            self._write()
        self.order += [self.done[k] for k in keys]
        if self.progress:
            self._report()
        scores = [self.done[k].score for k in keys]
        self._select(keys, scores, trials)
        return scores

    def _select(self, keys, scores, trials):
        """The population after this generation, as the solver makes it: trial ``i`` replaces
        member ``i`` if it scores at most the same, then the best is swapped to the front."""
        if trials:
            self.members = [(k, s) if s <= m[1] else m for k, s, m in zip(keys, scores, self.members)]
        else:
            self.members = list(zip(keys, scores))
        best = int(np.argmin([m[1] for m in self.members]))
        self.members[0], self.members[best] = self.members[best], self.members[0]

    def check(self, intermediate_result):
        """The solver's callback: its population must be the one :meth:`_select` made, or the
        bars the trials were flown against were not the members they competed with."""
        pop = [tuple(float(x) for x in u) for u in intermediate_result.population]
        if pop != [m[0] for m in self.members] or list(intermediate_result.population_energies) != [
                m[1] for m in self.members]:
            raise RuntimeError("the search's population is not the one its candidates were flown against "
                               "(scipy's differential evolution pairs trials differently); run with "
                               "SearchOptions(prune=False)")
        for k, _ in self.members:
            if self.done[k].abandoned_at_s is not None:
                raise RuntimeError("an abandoned candidate was kept by the search; run with "
                                   "SearchOptions(prune=False)")

    def _report(self):
        feas = [c for c in self.order if c.feasible]
        best = min((c.score for c in feas), default=None)
        self.line.update(len(self.order), f"{len(feas)} feasible, best "
                         + (f"{best:.5g}" if best is not None else "none yet"))


def population_size(n_free: int, budget: int) -> int:
    """The search's population: ``min(10 d, budget // 5)``, at least 5 and at most the budget."""
    return int(min(budget, max(5, min(10 * n_free, budget // 5))))


def latin_hypercube(n: int, d: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` points of a Latin hypercube on the unit cube of ``d`` dimensions (McKay, Beckman
    and Conover 1979): each dimension cut into ``n`` equal strata, one point in each, at a
    uniform place within it, the strata paired at random between dimensions.

    The draws of ``scipy.stats.qmc.LatinHypercube(d, rng=rng).random(n)`` with its defaults (a
    generator spawned from ``rng``; its ``n x d`` uniform places, then one shuffle of the
    strata per dimension), so a seeded search is the one it was (``tests/test_tune.py``),
    without importing ``scipy.stats`` (0.74 s a process).

    >>> pts = latin_hypercube(4, 2, np.random.default_rng(0))
    >>> sorted((pts[:, 0] * 4).astype(int).tolist()), bool(((pts >= 0) & (pts < 1)).all())
    ([0, 1, 2, 3], True)
    """
    own = rng.spawn(1)[0]
    places = own.uniform(size=(n, d))
    strata = np.tile(np.arange(1, n + 1), (d, 1))
    for row in strata:
        own.shuffle(row)
    return (strata.T - places) / n


def search(params: tuple[FreeParameter, ...], grade, *, budget: int, rng: np.random.Generator,
           workers: int = 1, checkpoint=None, fingerprint: str = "", progress: bool = False,
           client=None, prune: bool = False) -> list[Candidate]:
    """Differential evolution of ``grade(values) -> Candidate`` over ``params`` (module notes):
    the candidates in the order evaluated, the start first.  A generation's candidates go to
    ``workers`` local processes, or to the Dask cluster of ``client`` (a
    ``dask.distributed.Client``).  With ``prune`` a trial is graded ``grade(values, beat)``
    against the score of the member it competes with (module notes)."""
    from scipy.optimize import differential_evolution

    d = len(params)
    n = population_size(d, budget)
    generations = max(0, budget // n - 1)
    start = np.array([p.unit(p.start) for p in params])
    init = np.vstack([start, latin_hypercube(n - 1, d, rng)]) if n > 1 else start[None]
    evals = _Evaluations(params, grade, workers, checkpoint, fingerprint, progress, n * (generations + 1),
                         client, prune)
    if generations == 0:  # the budget is one population: no evolution
        evals.map(None, init)
    else:
        differential_evolution(lambda u: 0.0, [(0.0, 1.0)] * d, init=init, maxiter=generations, polish=False,
                               tol=0.0, atol=0.0, rng=rng, workers=evals.map, updating="deferred",
                               mutation=(0.5, 1.0), recombination=0.7, callback=evals.check)
    evals.line.close()
    return evals.order
