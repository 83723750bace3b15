"""After a tune's search: the finalists re-scored on more seeds before the choice, a local polish
from the best on common random numbers, and the selection bias of the choice.

A differential evolution on a few seeds picks, among many candidates whose scores differ by
less than the seeds' noise, the one luckiest on those seeds: its search score is biased low,
and a second search with another ``--seed`` stops somewhere else on the same flat floor.  So:

- :func:`finalists`: the ``k`` best distinct feasible candidates of the search, re-scored by a
  grader on other, more seeds; the choice is the best there;
- :func:`polish`: Nelder-Mead (scipy) from the choice, in the unit cube of the free
  parameters, each point scored by the same grader (the same seeds: common random numbers, so
  that the differences it follows are the design's, not the noise's), restarted from its best
  on a fresh simplex (halved when a restart gains nothing) until its budget is spent;
- the *selection bias*: the choice's score on the held-out seeds against its score on the
  seeds it was chosen on (:func:`selection_bias`).

>>> round(selection_bias(0.184, 0.191), 4)
0.038
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["finalists", "polish", "selection_bias", "RefineOptions", "FINALISTS", "POLISH_STEP"]

#: how many of the search's best feasible candidates are re-scored
FINALISTS = 5
#: the polish's first simplex: each parameter moved by this share of its unit range
POLISH_STEP = 0.1
#: the polish stops restarting once its simplex would be smaller than this
MIN_STEP = 1e-3


@dataclass(frozen=True)
class RefineOptions:
    """How a tune refines its search's choice (module notes).

    Parameters
    ----------
    finalists : int
        How many of the search's best feasible candidates are re-scored on the finalist seeds
        (0: the search's best is the choice, no polish).
    seeds : int, optional
        The finalists' and the polish's seeds (default twice the search's).
    polish : int, optional
        The polish's most candidates (default 12 per free parameter on the flight, 40 to a launcher; 0: none).
    """

    finalists: int = FINALISTS
    seeds: int | None = None
    polish: int | None = None

    def __post_init__(self):
        from .._validation import check_count

        object.__setattr__(self, "finalists", check_count("finalists", self.finalists, 0, 1000))
        for name in ("seeds", "polish"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, check_count(name, getattr(self, name), 0, 1_000_000))


def finalists(history: list, grade, k: int = FINALISTS) -> list:
    """The ``k`` best distinct feasible candidates of ``history`` (by their search score), and
    the start (``history[0]``) if it is feasible and not among them (the choice never loses to
    it), each re-scored by ``grade`` (``grade(values) -> Candidate``), best first by the new
    score.

    Parameters
    ----------
    history : list of Candidate
    grade : callable
        The grader on the finalists' seeds.
    k : int
        How many.

    Returns
    -------
    list of (Candidate, Candidate)
        ``(search candidate, re-scored candidate)``, sorted by the re-scored score.
    """
    seen, picked = set(), []
    for c in sorted((c for c in history if c.feasible), key=lambda c: c.score):
        key = tuple(sorted((n, round(float(v), 12)) for n, v in c.values.items()))
        if key in seen:
            continue
        seen.add(key)
        picked.append(c)
        if len(picked) == k:
            break
    start = history[0] if history else None
    if picked and start is not None and start.feasible and all(c.values != start.values for c in picked):
        picked.append(start)
    again = [(c, grade(dict(c.values))) for c in picked]
    return sorted(again, key=lambda pair: pair[1].score)


def polish(params, grade, start, *, budget: int, step: float = POLISH_STEP) -> list:
    """Nelder-Mead from ``start`` (a :class:`~lvctrl.studies._tuned.Candidate`) in the unit cube
    of ``params``, restarted from its best (module notes), at most ``budget`` points, each
    scored by ``grade``: every candidate it scored, in order.

    Parameters
    ----------
    params : tuple of FreeParameter
    grade : callable
        ``grade(values) -> Candidate``.
    start : Candidate
    budget : int
        The most points scored.
    step : float
        The first simplex's step, a share of each parameter's unit range.

    Returns
    -------
    list of Candidate
    """
    from scipy.optimize import minimize

    if budget < 1 or not params:
        return []
    seen = []
    best = start

    def score(u):
        if len(seen) >= budget:
            return np.inf
        u = np.clip(u, 0.0, 1.0)
        c = grade({p.name: p.value(float(x)) for p, x in zip(params, u)})
        seen.append(c)
        return c.score

    while len(seen) < budget and step >= MIN_STEP:  # restarted from the best on a fresh simplex until spent
        x0 = np.array([p.unit(float(best.values[p.name])) for p in params])
        simplex = [x0]
        for i in range(x0.size):
            x = x0.copy()
            x[i] = x[i] + step if x[i] + step <= 1.0 else x[i] - step
            simplex.append(x)
        minimize(score, x0, method="Nelder-Mead", bounds=[(0.0, 1.0)] * x0.size,
                 options={"maxfev": budget - len(seen), "initial_simplex": np.array(simplex), "xatol": 1e-4,
                          "fatol": 0.0})
        better = min((c for c in seen if c.feasible), key=lambda c: c.score, default=best)
        if not better.score < best.score:
            step /= 2  # no gain from this start: a smaller simplex
        best = better if better.score < best.score else best
    return seen


def selection_bias(chosen_on: float, held_out: float) -> float:
    """The relative excess of the held-out score over the score a candidate was chosen on:
    ``held_out / chosen_on - 1`` (positive: the choice was lucky on its seeds)."""
    return float(held_out / chosen_on - 1.0)
