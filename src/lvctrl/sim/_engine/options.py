"""The grouped options of a flight: how the engine steps it (:class:`EngineOptions`) and which
controllers fly in place of a design's own (:class:`Controllers`).

Every entry point that flies a design (:func:`lvctrl.verify <lvctrl.sim._verification.verify.verify>`,
:func:`lvctrl.compare <lvctrl.studies._compare.compare>`, the sweeps,
:func:`lvctrl.sim._engine.engine.simulate_many` ...) takes ``engine=EngineOptions(...)`` instead of
four loose keywords; the defaults are what every shipped number was computed with.

>>> EngineOptions(points_per_hold=8).points_per_hold
8
>>> EngineOptions(refresh_tol=0.0)
Traceback (most recent call last):
    ...
lvctrl.errors.InputError: refresh_tol: got 0.0; allowed: a finite number > 0
>>> Controllers(computation_delay="yes")
Traceback (most recent call last):
    ...
lvctrl.errors.InputError: computation_delay: got 'yes'; allowed: True, False
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..._validation import check_positive
from ...design._specs import FEEDBACK
from ...errors import InputError
from .hold import check_points_per_hold

__all__ = ["EngineOptions", "EarlyStop", "Controllers", "engine_options", "as_controllers"]


@dataclass(frozen=True)
class EngineOptions:
    """How the engine steps a flight (:mod:`lvctrl.sim._engine.engine`).

    Parameters
    ----------
    refresh_tol : float
        A new coefficient block where any mass has moved by this fraction (default 1 %;
        :func:`lvctrl.sim._engine.blocks.coefficient_blocks`).
    max_block_s : float
        The longest coefficient block, s (default 1 s).
    scale_tol : float
        A new block where a log force scale leaves its tangent by this much (default 1 %).
    points_per_hold : int
        The records' points per hold: 1 (the middle of each 1/400 s hold), or 2, 4 .. 32 (each
        record also at that many points of every hold: its PSD and peaks to that many times
        400 Hz).  The RMS are the continuous signals' either way.
    """

    refresh_tol: float = 1e-2
    max_block_s: float = 1.0
    scale_tol: float = 1e-2
    points_per_hold: int = 1

    def __post_init__(self):
        for name in ("refresh_tol", "max_block_s", "scale_tol"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        object.__setattr__(self, "points_per_hold", check_points_per_hold(self.points_per_hold))

    def replace(self, **changes) -> EngineOptions:
        """A copy with ``changes`` (checked as the constructor checks them).

        Parameters
        ----------
        **changes : object
            Field names and their new values.

        Returns
        -------
        EngineOptions
            The copy.
        """
        return dataclasses.replace(self, **changes)


def engine_options(engine=None, name: str = "engine") -> EngineOptions:
    """``engine`` as :class:`EngineOptions`: None gives the defaults; an option object, never a
    dict in its place; else a ``ValueError`` naming ``name``."""
    if engine is None:
        return EngineOptions()
    if isinstance(engine, EngineOptions):
        return engine
    raise InputError(f"{name}: got {engine!r}; allowed: an EngineOptions or None")


@dataclass(frozen=True)
class EarlyStop:
    """When flights stop before the span's end: the one spelling of an early stop, from
    :class:`~lvctrl.studies._runs.Run` through :func:`~lvctrl.sim._verification.flying.fly_seeds` to
    :func:`lvctrl.sim._engine.engine.simulate_many` (a search's trials).

    Parameters
    ----------
    saturated_holds : int, optional
        With force limits: a seed stops after more than this many holds at its limit (its
        verdict SATURATED settled; ``SimulationRecord.settled_at_s``), and once one seed stopped
        so or diverged, so does every other (``abandoned_at_s``): the design is then not stable
        whatever they do.
    abandon : callable, optional
        ``abandon(sums, holds) -> bool``, asked after each block while every seed flies:
        ``sums`` (record name -> (N,)) each seed's hold mean squares of the mean-square records
        summed so far, ``holds`` the span's.  True stops every seed there
        (``SimulationRecord.abandoned_at_s``; a search's trial that can no longer win).
    """

    saturated_holds: int | None = None
    abandon: object = None

    def __post_init__(self):
        s = self.saturated_holds
        if s is not None and (isinstance(s, bool) or not isinstance(s, (int, np.integer)) or s < 0):
            raise InputError(f"saturated_holds: got {s!r}; allowed: None or a count of holds >= 0")
        if self.abandon is not None and not callable(self.abandon):
            raise InputError(f"abandon: got {self.abandon!r}; allowed: None or a callable (sums, holds) -> bool")


@dataclass(frozen=True)
class Controllers:
    """Controllers flown in a design's loops instead of its own (``lvctrl.verify(design,
    controller=...)``); a bare python-control system there is ``Controllers(axial=sys)``.

    Parameters
    ----------
    axial : control.StateSpace, TransferFunction or NonlinearIOSystem, optional
        From the design's axial sensor outputs to the force: continuous, digital (``dt`` a
        multiple of the 1/400 s hold, or its divisor) or a nonlinear law stepped per hold.
    lateral : control.StateSpace or TransferFunction, optional
        On the differential actuators, from the lateral outputs.
    computation_delay : bool
        A digital axial controller's force one period late (the computation's delay).
    feedback : {"negative", "positive"}
        How both were designed: ``"negative"`` (python-control's ``control.feedback(P, K)``,
        the default) or ``"positive"`` (lvctrl's ``u = K y``, what
        :func:`~lvctrl.design._controllers.build_controller` gives), as the frozen-time tools
        take it (:func:`lvctrl.design._controllers.closed_loop`).
    """

    axial: object = None
    lateral: object = None
    computation_delay: bool = False
    feedback: str = "negative"

    def __post_init__(self):
        if not isinstance(self.computation_delay, bool):
            raise InputError(f"computation_delay: got {self.computation_delay!r}; allowed: True, False")
        if self.feedback not in FEEDBACK:
            raise InputError(f"feedback: got {self.feedback!r}; allowed: {', '.join(map(repr, FEEDBACK))}")
        for name in ("axial", "lateral"):
            sys = getattr(self, name)
            if sys is not None and not (hasattr(sys, "ninputs") and hasattr(sys, "noutputs")):
                raise InputError(f"{name}: got {type(sys).__name__} {sys!r:.40}; allowed: a python-control system "
                                 "(StateSpace, TransferFunction, or for the axial loop a NonlinearIOSystem) or None")


def as_controllers(controller, name: str = "controller") -> Controllers:
    """``controller`` as :class:`Controllers`: None (the design's own), a :class:`Controllers`, or
    one python-control system (the axial one); else a ``ValueError`` naming ``name``."""
    if controller is None:
        return Controllers()
    if isinstance(controller, Controllers):
        return controller
    if hasattr(controller, "ninputs") and hasattr(controller, "noutputs"):
        return Controllers(axial=controller)
    raise InputError(f"{name}: got {controller!r}; allowed: a python-control system, a Controllers or None")
