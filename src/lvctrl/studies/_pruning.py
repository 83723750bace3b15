"""What a tune's candidate must stay under to count: :class:`Bar`, the bound that stops a
candidate's flights once its objective is certainly above the score it competes with
(``SearchOptions(prune=True)``, :mod:`lvctrl.studies._search`), and the scores of the
infeasible (:data:`INFEASIBLE`).

>>> INFEASIBLE > 1e5
True
"""

from __future__ import annotations

import math

import numpy as np

from ..sim._metrics.metrics import RUN_METRICS
from ._mpe import tolerance_floor, tolerance_limit
from ._space import Objective

__all__ = ["Bar", "INFEASIBLE", "MAX_EXCESS"]

#: an infeasible candidate's score starts here (every feasible objective is far below): one
#: that broke a limit scores ``INFEASIBLE * (1 + relative excess)`` (the excess capped at
#: ``MAX_EXCESS``), one not stable on a seed ``INFEASIBLE * (2 + MAX_EXCESS)``, one the loop
#: cannot take ``INFEASIBLE * (3 + MAX_EXCESS)``: the search is led back to the feasible ones
INFEASIBLE = 1e6
#: the largest relative excess over a limit an infeasible score tells apart
MAX_EXCESS = 1e3


class Bar:
    """What a candidate's flights must stay under to count: ``bar(sums, holds)`` (the
    engine's ``abandon``, :func:`lvctrl.sim._engine.engine.simulate_many`) is True once the
    objective is certainly above ``beat``.

    Each term's metric is bounded below by its :attr:`~lvctrl.sim._metrics.metrics.RunMetric.floor`
    of each seed's flight so far (an RMS only grows with the holds still to come), its
    statistic by the mean of those or :func:`~lvctrl.studies._mpe.tolerance_floor` (the least
    P95/50 they allow), and by what the vehicles flown before gave (the worst counts); the
    objective, a sum with positive weights, by the weighted sum.  ``floor`` holds the last
    bound.  The test leaves a relative 1e-9 for rounding.
    """

    #: the relative margin the bound must clear ``beat`` by (rounding in the sums)
    MARGIN = 1e-9

    def __init__(self, terms: list, beat: float, known: dict, g0: float):
        self.terms, self.beat, self.known, self.g0 = terms, float(beat), known, g0
        self.floor = 0.0

    @classmethod
    def of(cls, objective: Objective, beat: float | None, known: dict, g0: float) -> "Bar | None":
        """The bar of ``objective`` against ``beat``, or None where there is none: no
        ``beat``, one no feasible candidate has (an infeasible one's), or a term without a
        floor (a peak, a shock spectrum)."""
        if beat is None or not 0.0 < beat < INFEASIBLE:
            return None
        metrics = {m.name: m for m in RUN_METRICS}
        terms = [(w, metrics.get(name), stat, f"{name}_{stat}") for w, name, stat in objective.terms]
        if any(m is None or m.floor is None for _, m, _, _ in terms):
            return None
        return cls(terms, beat, known, g0)

    def _bound(self, sums: dict, holds: int, exact: bool) -> float:
        """The objective's lower bound; with ``exact`` False an upper estimate of it (each
        P95/50 of the floors themselves), cheap, to see whether the bound is worth taking."""
        total = 0.0
        for w, metric, stat, key in self.terms:
            per_seed = metric.floor(sums[metric.integrated[0]], holds, self.g0)
            if stat == "mean":
                v = float(np.mean(per_seed))
            elif per_seed.size < 2:  # as _statistics: the largest
                v = float(np.max(per_seed))
            elif not np.all(per_seed > 0):
                v = 0.0
            else:
                v = tolerance_floor(per_seed) if exact else float(tolerance_limit(per_seed))
            total += w * max(self.known.get(key, -math.inf), v)
        return total

    def __call__(self, sums: dict, holds: int) -> bool:
        if any(m.integrated[0] not in sums for _, m, _, _ in self.terms):  # not integrated: no bound
            return False
        top = self.beat * (1.0 + self.MARGIN)
        if self._bound(sums, holds, exact=False) <= top:  # the bound is at most this: not yet
            return False
        self.floor = self._bound(sums, holds, exact=True)
        return self.floor > top
