r"""Gain schedules: a controller given at several flight instants, flown switched or interpolated.

The plant is time-varying (lv1 12.6 -> 24 Hz, lv2 28 -> 94 Hz over stage 1) and a fixed
controller is tuned at one instant.  A design may give its controller at several instants
(``[[schedule]]`` points in the design file, each a full controller of the design's type
with its ``t_s``), flown

- ``mode = "hold"``: each point's controller from its instant to the next (switched at
  the instants, the controller's states carried across the switch), or
- ``mode = "interpolate"``: between two points the controller of the interpolated
  parameters: for PID and PPF their gains and filter frequencies and damping ratios
  (the spec's numbers, then the controller built from them); for an LQG its gain
  matrices (the LQR gain K and the Kalman gain L of each point, solved on the plant at
  its instant) with the observer's model the plant at the current instant,
  ``A - B_u K - L C + L D_u K``; for LQR (a state-feedback gain) and state-space
  controllers their realization's matrices.

Before the first point its controller, after the last the last's.
:class:`ControllerSchedule` is what the flight simulation flies
(:class:`lvctrl.sim._engine.loop.VibrationModel` asks it for the controller at each block edge);
:func:`~lvctrl.design._analysis.schedule_design` redesigns a shipped design at a list of instants.

>>> from lvctrl.design._controllers import shipped_design
>>> SCHEDULE_MODES, spec_interpolable(shipped_design("pid_32hz").controller)
(('interpolate', 'hold'), True)
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..errors import InputError
from ._realization import Realization
from ._registry import lqg_observer

__all__ = ["ControllerSchedule", "SchedulePoint", "SCHEDULE_MODES", "interpolate_spec", "spec_interpolable"]

#: how a schedule is flown between its points
SCHEDULE_MODES = ("interpolate", "hold")


@dataclass(frozen=True)
class SchedulePoint:
    """One ``[[schedule]]`` point: the controller (of the design's type) from ``t_s`` on.

    Attributes
    ----------
    t_s : float
        The flight instant, s.
    controller : PIDSpec, PPFSpec, LQGSpec or StateSpaceSpec
        The controller there.
    """

    t_s: float
    controller: object


def _numbers(spec) -> list:
    """The spec's numeric fields in order (into tuples of dataclasses, e.g. PPF filters)."""
    out = []
    for f in dataclasses.fields(spec):
        v = getattr(spec, f.name)
        if dataclasses.is_dataclass(v):
            out += _numbers(v)
        elif isinstance(v, tuple) and v and dataclasses.is_dataclass(v[0]):
            for item in v:
                out += _numbers(item)
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            out.append(float(v))
    return out


def _rebuild(spec, values: list):
    """``spec`` with its numeric fields (:func:`_numbers` order) taken from ``values``."""
    changes = {}
    for f in dataclasses.fields(spec):
        v = getattr(spec, f.name)
        if dataclasses.is_dataclass(v):
            changes[f.name] = _rebuild(v, values)
        elif isinstance(v, tuple) and v and dataclasses.is_dataclass(v[0]):
            changes[f.name] = tuple(_rebuild(item, values) for item in v)
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            changes[f.name] = values.pop(0)
    return dataclasses.replace(spec, **changes)


def spec_interpolable(spec) -> bool:
    """Is ``spec`` made of numbers, names and tuples of such dataclasses only (a PID, a PPF),
    so that interpolating its numbers makes a controller of the same kind?  Matrices (a
    state-space spec) are not: their realization is interpolated instead."""
    if not dataclasses.is_dataclass(spec):
        return False
    for f in dataclasses.fields(spec):
        v = getattr(spec, f.name)
        if isinstance(v, tuple) and v and not all(dataclasses.is_dataclass(x) and spec_interpolable(x) for x in v):
            return False
        if dataclasses.is_dataclass(v) and not spec_interpolable(v):
            return False
    return True


def interpolate_spec(lo, hi, w: float):
    """The spec whose every number is ``lo + w (hi - lo)`` (``lo``, ``hi`` of one type and
    shape: the same number of PPF filters); equal to ``lo`` where the two agree."""
    a, b = _numbers(lo), _numbers(hi)
    if type(lo) is not type(hi) or len(a) != len(b):
        raise InputError(f"schedule: got points of different shape ({type(lo).__name__} with {len(a)} "
                         f"numbers, {type(hi).__name__} with {len(b)}); allowed: one controller type and "
                         "shape at every point")
    return _rebuild(lo, [x + w * (y - x) for x, y in zip(a, b)])


def _same(r: Realization, s: Realization) -> bool:
    return all(np.array_equal(getattr(r, k), getattr(s, k)) for k in ("A", "B", "C", "D"))


class ControllerSchedule:
    """A controller over the flight from its values at ``times_s`` (see the module notes).

    Parameters
    ----------
    times_s : sequence of float
        Strictly increasing instants, s.
    realizations : sequence of Realization
        The controller at each instant: the same states, inputs and output.
    mode : {"interpolate", "hold"}
    specs, build : optional
        The points' specs and ``build(spec) -> Realization``: with ``mode="interpolate"``
        the controller between two points is built from their interpolated spec
        (:func:`interpolate_spec`) instead of interpolating the matrices.
    observer : dict, optional
        An LQG's: ``k`` (points, 1, n) and ``ell`` (points, n, 1) the gains at the points,
        ``row`` the sensor's plant output, ``u`` the actuator's plant input and
        ``plant_at(t) -> (A, B, C, D)`` the plant's model: with ``mode="interpolate"`` the
        gains are interpolated and the observer built on the plant at the current instant
        (:meth:`at` takes the plant's matrices there, or asks ``plant_at``).
    """

    def __init__(self, times_s, realizations, mode: str = "interpolate", specs=None,
                 build: Callable | None = None, observer: dict | None = None):
        if mode not in SCHEDULE_MODES:
            raise InputError(f"schedule mode: got {mode!r}; allowed: {', '.join(SCHEDULE_MODES)}")
        times = np.asarray(times_s, dtype=float)
        reals = tuple(realizations)
        if times.ndim != 1 or times.size == 0 or times.size != len(reals):
            raise InputError(f"schedule: got {times.size} instants for {len(reals)} controllers; allowed: "
                             "one or more points, a controller at each")
        if np.any(np.diff(times) <= 0) or not np.all(np.isfinite(times)):
            raise InputError(f"schedule t_s: got {times.tolist()}; allowed: strictly increasing instants")
        first = reals[0]
        for r in reals[1:]:
            if r.A.shape != first.A.shape or r.B.shape != first.B.shape or r.input_labels != first.input_labels:
                raise InputError(f"schedule: got controllers of {first.A.shape[0]} and {r.A.shape[0]} states "
                                 f"(inputs {first.input_labels} and {r.input_labels}); allowed: the same "
                                 "states and inputs at every point")
            if r.dt or first.dt:
                raise InputError("schedule: got a digital controller; allowed: continuous-time points")
        self.times_s, self.realizations, self.mode = times, reals, mode
        self.specs, self.build, self.observer = specs, build, observer
        self.constant = all(_same(first, r) for r in reals[1:])

    # what the loop reads of any controller
    @property
    def nstates(self) -> int:
        return self.realizations[0].nstates

    @property
    def input_labels(self) -> tuple:
        return self.realizations[0].input_labels

    @property
    def name(self) -> str:
        return f"scheduled_{self.realizations[0].name}"

    dt = 0.0

    def changes_s(self) -> tuple[tuple, tuple]:
        """(kinks, switches): the instants where the interpolated controller's slope changes
        (a coefficient block must start there) and where a held one jumps (an event: the
        transitions on either side differ); none where neighbouring points are equal.

        Returns
        -------
        (tuple of float, tuple of float)
            The kinks and the switches, s of flight.
        """
        r, t = self.realizations, self.times_s
        if self.mode == "hold":
            return (), tuple(float(t[i]) for i in range(1, t.size) if not _same(r[i - 1], r[i]))
        kinks = []
        for i in range(t.size):
            before = i > 0 and not _same(r[i - 1], r[i])
            after = i + 1 < t.size and not _same(r[i], r[i + 1])
            if before or after:
                kinks.append(float(t[i]))
        return tuple(kinks), ()

    def at(self, t_s, plant=None) -> Realization:
        """The controller at ``t_s`` (a number, or an array: then the matrices stacked along
        a leading axis, unless they are the same at every instant asked for: then one).
        ``plant``: the plant's ``(A, B, C, D)`` at those instants (stacked like ``t_s``), for
        an LQG's observer (else it asks its ``plant_at``).

        Parameters
        ----------
        t_s : float or array_like
            Flight time(s), s.
        plant : control.StateSpace, optional
            The frozen plant a point's controller is built on (its type needs one).

        Returns
        -------
        Realization
            The controller's matrices there (stacked along a first axis for an array of instants).
        """
        t = np.atleast_1d(np.asarray(t_s, dtype=float))
        if self.times_s.size == 1 or self.constant:
            return self.realizations[0]
        reals = [self._one(float(x), None if plant is None else tuple(np.asarray(p)[i] if np.ndim(p) == 3 else p
                                                                       for p in plant))
                 for i, x in enumerate(t)]
        if all(r is reals[0] or _same(r, reals[0]) for r in reals[1:]):
            return reals[0]
        first = reals[0]
        return Realization(*(np.stack([getattr(r, k) for r in reals]) for k in ("A", "B", "C", "D")),
                           first.input_labels, first.state_labels, first.name, first.output_labels)

    def _one(self, t: float, plant=None) -> Realization:
        times, reals = self.times_s, self.realizations
        i = int(np.searchsorted(times, t, side="right")) - 1
        if i < 0:
            return reals[0]
        if i >= times.size - 1 or self.mode == "hold":
            return reals[i]
        lo, hi = reals[i], reals[i + 1]
        if _same(lo, hi):
            return lo
        w = (t - times[i]) / (times[i + 1] - times[i])
        if self.observer is not None:  # an LQG: gains interpolated, the model of now
            obs = self.observer
            k = obs["k"][i] + w * (obs["k"][i + 1] - obs["k"][i])
            ell = obs["ell"][i] + w * (obs["ell"][i + 1] - obs["ell"][i])
            a, b, c, d = obs["plant_at"](t) if plant is None else plant
            row, u = obs["row"], obs["u"]
            a_c = lqg_observer(a, b[:, [u]], c[[row]], d[[row]][:, [u]], k, ell)
            return Realization(a_c, ell, -k, np.zeros((1, 1)), lo.input_labels, lo.state_labels, lo.name,
                               lo.output_labels)
        if self.build is not None and self.specs is not None:
            return self.build(interpolate_spec(self.specs[i], self.specs[i + 1], w))
        return Realization(*(getattr(lo, k) + w * (getattr(hi, k) - getattr(lo, k)) for k in ("A", "B", "C", "D")),
                           lo.input_labels, lo.state_labels, lo.name, lo.output_labels)
