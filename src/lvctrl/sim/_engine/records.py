"""What a run records, and how it is judged: the records over the samples, the frozen loop's
growth rate at every block edge, and the cut where a run left what the model can represent.

>>> import numpy as np
>>> check = FrozenCheck(np.array([0.0, 1.0]), np.array([-2.0, 0.5]))
>>> check.stable, check.first_unstable_s
(False, 1.0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...design._margins import growth_rates
from ...errors import InputError
from .hold import romberg_weights

__all__ = ["SimulationRecord", "FrozenCheck", "frozen_rates", "first_unphysical_hold",
           "FORCE_BOUND_FACTOR"]


@dataclass(frozen=True, eq=False)
class SimulationRecord:
    """What one run of a model records: arrays over the samples that ran (mid-hold).

    ``record[:, i]`` is ``names[i]`` (a model's ``record_names``); ``rec[name]``
    gives one column.  ``gust`` is the lateral model's gust pulse (None axially).

    Attributes
    ----------
    t_s : numpy.ndarray, shape (n,)
        The samples' instants (mid-hold), s of flight.
    record : numpy.ndarray, shape (n, len(names))
        The records, each in the unit its name ends with (``_m_s2``, ``_m``, ``_n``, ...).
    saturated : numpy.ndarray of bool, shape (n,)
        Whether the force limiter acted in each hold.
    diverged_at_s : float or None
        Where the run diverged and was cut, s (None: it did not).
    n_blocks : int
        The coefficient blocks the span was flown in.
    names : tuple of str
        The records' names.
    gust : object or None
        The lateral model's gust pulse (None axially).
    fairing_s : float or None
        The fairing's jettison inside the span, s (None: not inside).
    mean_square_names : tuple of str
        The records whose hold mean squares ``hold_mean_square`` holds.
    """

    t_s: np.ndarray
    record: np.ndarray         # (n, len(names))
    saturated: np.ndarray      # (n,) bool
    diverged_at_s: float | None
    n_blocks: int
    names: tuple = ()
    gust: object = None
    fairing_s: float | None = None
    #: with several points per hold (``points_per_hold = K > 1``): the records at
    #: ``j T / K``, j = 0 .. K, of every hold (n, K + 1, len(names)); j = 0 just after the
    #: hold's start, j = K just before its end (the same held input)
    nodes: np.ndarray | None = None
    #: the hold the ``nodes`` start at: 0, every hold has them; more, only the holds of a window
    #: (``simulate_many(node_range=...)``, a shock spectrum's), read with :meth:`window`
    node_start: int = 0
    #: each hold's continuous-time mean square (n, len(mean_square_names)) of the records
    #: ``mean_square_names``: the engine's exact hold integrals (:func:`~lvctrl.sim._engine.hold.mean_square_rows`),
    #: Gauss-Legendre on the reference's dense output
    hold_mean_square: np.ndarray | None = None
    mean_square_names: tuple = ()
    #: what passed its bound where the run diverged (None: it did not)
    diverged_what: str | None = None
    #: the run was cut (at ``diverged_at_s``) not because it grew without bound but because its
    #: force within a hold passed :data:`FORCE_BOUND_FACTOR` times a force limit far below the
    #: loop's own force, beyond the 400 Hz limiter's model: the loop is held up by its limit
    #: (``SATURATED``), not ``DIVERGED`` (:func:`first_unphysical_hold`)
    limiter_cut: bool = False
    #: the frozen closed loop's stability at every block edge of the span
    #: (:class:`FrozenCheck`; None for a loop without a controller: the passive structure)
    frozen: "FrozenCheck | None" = None
    #: the run was stopped here, its verdict settled: more of the span's holds at the force limit
    #: than the verdict allows (``EarlyStop.saturated_holds``, what a search asks for);
    #: its statistics cover the holds before and are not a result of the design (None: not stopped)
    settled_at_s: float | None = None
    #: the run was stopped here on every seed because the caller's ``abandon`` asked for it
    #: (``EarlyStop.abandon``: a search's candidate that can no longer win); its
    #: statistics cover the holds before and are not a result of the design (None: not stopped)
    abandoned_at_s: float | None = None

    def __getitem__(self, name: str) -> np.ndarray:
        return self.record[:, self.names.index(name)]

    @property
    def points_per_hold(self) -> int:
        """The records' points per hold over the whole run (1: the mid-hold samples; a run whose
        nodes cover only a window has 1 here, :meth:`window` for those)."""
        return 1 if self.nodes is None or self.node_start or self.nodes.shape[0] != self.t_s.size \
            else self.nodes.shape[1] - 1

    def fine(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """``(t_s, values)`` of ``name`` at K points per hold (``j T / K``, j = 0 .. K - 1:
        a uniform grid at K times the hold rate), or at mid-hold with one point.

        Parameters
        ----------
        name : str
            A record's name.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The instants, s, and the values, in the record's unit.
        """
        col = self.names.index(name)
        if self.points_per_hold == 1:
            return self.t_s, self.record[:, col]
        return self._nodes_on_grid(self.nodes, 0, col)

    def _nodes_on_grid(self, nodes: np.ndarray, start: int, col: int) -> tuple[np.ndarray, np.ndarray]:
        k = nodes.shape[1] - 1
        ts = (self.t_s[1] - self.t_s[0]) if self.t_s.size > 1 else 0.0
        mid = self.t_s[start:start + nodes.shape[0]]
        t = (mid[:, None] - 0.5 * ts + ts * np.arange(k)[None, :] / k).ravel()
        return t, nodes[:, :k, col].ravel()

    def window(self, name: str) -> tuple[np.ndarray, np.ndarray] | None:
        """``(t_s, values)`` of ``name`` at the nodes' K points per hold over the holds that have
        them (the whole run, or a window's: ``node_start`` on), or None without nodes.

        Parameters
        ----------
        name : str
            A record's name.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray) or None
            The instants, s, and the values (None: the run has no nodes).
        """
        if self.nodes is None:
            return None
        n = min(self.nodes.shape[0], max(self.t_s.size - self.node_start, 0))
        return self._nodes_on_grid(self.nodes[:n], self.node_start, self.names.index(name))

    def continuous(self, name: str, other: str | None = None) -> bool:
        """Is :meth:`mean_square` of ``name`` (times ``other``) the continuous signal's?

        Parameters
        ----------
        name : str
            A record's name.
        other : str, optional
            A second record (the product's mean square).

        Returns
        -------
        bool
            Whether the run integrated it over each hold (else: the samples').
        """
        return (other is None and name in self.mean_square_names and self.hold_mean_square is not None) \
            or self.points_per_hold > 1

    def mean_square(self, name: str, other: str | None = None) -> float:
        """The mean over the run of ``name``'s square (of ``name`` times ``other`` squared
        with ``other``): the continuous signal's, from the exact hold integrals where they
        were taken (``mean_square_names``), else with several points per hold each hold
        integrated by Romberg's rule on its K + 1 points (:func:`~lvctrl.sim._engine.hold.romberg_weights`), else the
        mean over the mid-hold samples.  NaN for no samples.

        Parameters
        ----------
        name : str
            A record's name.
        other : str, optional
            A second record: the mean of ``(name * other)^2``.

        Returns
        -------
        float
            In the record's unit squared.
        """
        col = self.names.index(name)
        if other is None and name in self.mean_square_names and self.hold_mean_square is not None:
            v = self.hold_mean_square[:, self.mean_square_names.index(name)]
            return float(np.mean(v)) if v.size else float("nan")
        if self.points_per_hold == 1:
            v = self.record[:, col] if other is None else self.record[:, col] * self[other]
            return float(np.mean(v * v)) if v.size else float("nan")
        v = self.nodes[:, :, col]
        if other is not None:
            v = v * self.nodes[:, :, self.names.index(other)]
        if not v.size:
            return float("nan")
        return float(np.mean((v * v) @ romberg_weights(self.points_per_hold)))


@dataclass(frozen=True, eq=False)
class FrozenCheck:
    """The frozen closed loop (the structure and the controller, the shaping filters and the
    resonant burn left out: they drive the loop but are not driven by it) at every block edge
    of a flown span, both sides of every event: its largest growth rate there.

    ``rate_rad_s[i]`` is the largest real part of the loop's poles at ``t_s[i]`` (1/s), or for
    a digital controller ``ln |lambda| / T`` of its hold (or period) map's largest eigenvalue:
    the loop is frozen-stable at an instant where it is not positive (0: a pole on the stability
    boundary within rounding, :data:`lvctrl.design._margins.ROUNDING_RATE`, such as an integrator
    the plant cancels).
    """

    t_s: np.ndarray
    rate_rad_s: np.ndarray

    @property
    def stable(self) -> bool:
        """Frozen-stable at every edge."""
        return bool(np.all(self.rate_rad_s <= 0.0))

    @property
    def first_unstable_s(self) -> float | None:
        """The first instant the frozen loop is unstable (None: never)."""
        bad = np.nonzero(~(self.rate_rad_s <= 0.0))[0]
        return float(self.t_s[bad[0]]) if bad.size else None

    @property
    def worst_rate_rad_s(self) -> float:
        """The largest growth rate over the span, 1/s."""
        return float(np.max(self.rate_rad_s)) if self.rate_rad_s.size else float("-inf")

    @property
    def worst_t_s(self) -> float | None:
        return float(self.t_s[int(np.argmax(self.rate_rad_s))]) if self.rate_rad_s.size else None

    def unstable_span_s(self) -> tuple[float, float] | None:
        """(first, last) instant the frozen loop is unstable, or None."""
        bad = np.nonzero(~(self.rate_rad_s <= 0.0))[0]
        return (float(self.t_s[bad[0]]), float(self.t_s[bad[-1]])) if bad.size else None


def frozen_rates(a: np.ndarray, keep: np.ndarray, hold_s: float | None = None) -> np.ndarray:
    """The largest growth rate (1/s) of each of the stacked loop matrices ``a`` (E, n, n) on the
    states ``keep``: the largest real part of the eigenvalues of a continuous ``A``, or with
    ``hold_s`` (a digital loop's map over that time) ``ln |lambda|_max / hold_s``; a rate within
    rounding of zero is 0 (:func:`lvctrl.design._margins.growth_rates`)."""
    if a.shape[0] == 0:
        return np.empty(0)
    sub = a[:, keep][:, :, keep]
    if not np.all(np.isfinite(sub)):
        raise InputError("the closed loop's matrices are not finite: the controller's numbers overflow")
    lam = np.linalg.eigvals(sub)
    if hold_s is not None:  # the map's eigenvalues as continuous-time poles, ln z / T
        with np.errstate(divide="ignore"):
            lam = np.log(np.where(lam == 0, 1e-300, lam)) / hold_s
    return growth_rates(lam)


#: A hold over which the actuator's RMS force is more than this many times its limit left the
#: sampled limiter's model: the force of a limited actuator cannot do that.
FORCE_BOUND_FACTOR = 2.0


def first_unphysical_hold(rec: np.ndarray, hms: np.ndarray | None, ms_names: tuple, limits: np.ndarray | None,
                          edges_s: np.ndarray, done: int, diverged: float | None, what: str | None,
                          saturated: np.ndarray | None = None):
    """``(done, diverged_at_s, what)`` of one seed's run with the holds it kept (``rec`` (done,
    rows), ``hms`` their mean squares of the records ``ms_names``) checked: the run is cut
    before the first hold whose record or mean square is not finite, or (with ``limits``, N per
    hold) over which the actuator's RMS force passes :data:`FORCE_BOUND_FACTOR` times its limit
    (the loop grows faster than the 400 Hz limiter holds it: what no limited actuator gives).
    ``done``, ``diverged``, ``what``: the engine's own verdict (the state bound), kept if earlier.

    Returns ``(done, diverged_at_s, what, limiter)``: ``limiter`` True where the cut is the force
    bound, the loop was at its limit in most of the holds before it (``saturated``, more than
    ``LIMITED_SHARE``) and was not growing there (the peak of its records over the last
    ``GROWTH_HOLDS`` holds within ``GROWTH_FACTOR`` of the peak over those before): a
    limit far below the loop's own force from the start (a typo's 6 N), which holds the loop up
    rather than lets it diverge.  A loop that ran within its limit and then outran it diverged."""
    squares = hms is not None and hms.size > 0
    over = None  # the holds over which the limited actuator's RMS force passes its bound
    if squares and limits is not None and "actuator_n" in ms_names:
        lim = np.asarray(limits, dtype=float)
        over = (hms[:, ms_names.index("actuator_n")] > (FORCE_BOUND_FACTOR * lim) ** 2) & (lim > 0)
    finite = np.isfinite(np.sum(rec)) and (not squares or np.isfinite(np.sum(hms)))
    if finite and (over is None or not np.any(over)):  # the common case: nothing to find
        return done, diverged, what, False
    bad = ~np.all(np.isfinite(rec), axis=1)
    reason = np.where(bad, 1, 0)
    if squares:
        nonfinite = ~np.all(np.isfinite(hms), axis=1)
        reason = np.where(nonfinite & (reason == 0), 1, reason)
        bad |= nonfinite
    if over is not None:
        reason = np.where(over & (reason == 0), 2, reason)
        bad |= over
    if not np.any(bad):
        return done, diverged, what, False
    k = int(np.argmax(bad))
    what = ("a record became too large to represent (the loop grew without bound within a hold)"
            if reason[k] == 1 else
            f"the actuator's RMS force over a hold passed {FORCE_BOUND_FACTOR:g} times its limit: the loop "
            "grows faster than the 400 Hz limiter holds it (no limited actuator gives that force)")
    held = saturated is not None and k > 0 and float(np.mean(saturated[:k])) > LIMITED_SHARE
    limiter = bool(reason[k] == 2 and held and not _growing(rec, k))
    if limiter:
        what = (f"its force within a hold passed {FORCE_BOUND_FACTOR:g} times its limit of {float(limits[k]):g} N "
                "while the loop was not growing: a limit this far below the loop's own force is beyond the 400 Hz "
                "limiter's model (a mistyped limit?)")
    return k, float(edges_s[k]), what, limiter


#: a run at its force limit in more than this share of the holds before the force bound was
#: passed was held by its limit all along (:func:`first_unphysical_hold`)
LIMITED_SHARE = 0.5
#: the holds :func:`first_unphysical_hold` compares a run's records over to tell growth
GROWTH_HOLDS = 200
#: a peak this many times the one before is growth (a loop diverging, not one held at its limit)
GROWTH_FACTOR = 4.0


def _growing(rec: np.ndarray, k: int) -> bool:
    """Whether the records grew into hold ``k``: their peak over the last ``GROWTH_HOLDS``
    holds more than ``GROWTH_FACTOR`` times the peak over the ``GROWTH_HOLDS`` before (too few
    holds before: growth)."""
    w = min(GROWTH_HOLDS, k // 2)
    if w < 10:
        return True
    with np.errstate(invalid="ignore"):
        late, early = np.max(np.abs(rec[k - w:k])), np.max(np.abs(rec[k - 2 * w:k - w]))
    return not (np.isfinite(late) and late <= GROWTH_FACTOR * early)
