"""A controller's state-space matrices and signal names without python-control
(:class:`Realization`): what the flight simulation builds for every run, and what the registry's
controller types (:mod:`lvctrl.design._registry`) return.

>>> import numpy as np
>>> k = Realization(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.array([[-2.0]]), ("a_payload_g",))
>>> k.nstates, k.to_statespace().D.tolist()
(0, [[-2.0]])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError

__all__ = ["Realization", "sample_period"]


def sample_period(dt) -> float:
    """python-control's ``dt`` as lvctrl's: 0 continuous, else the period in s.  A discrete
    system of unspecified period (``dt=True``) is refused: lvctrl must know it; python-control's
    unspecified timebase (``dt=None``, a static gain's: ``control.tf([g], [1])``) is taken as
    continuous, what a gain is either way.

    >>> sample_period(None), sample_period(0.0025)
    (0.0, 0.0025)
    """
    if dt is None:
        return 0.0
    if dt is True or isinstance(dt, bool) or not isinstance(dt, (int, float, np.integer, np.floating)) \
            or not np.isfinite(dt) or dt < 0:
        raise InputError(f"dt: got {dt!r}; allowed: 0 (continuous-time) or a sample period in s")
    return float(dt)


@dataclass(frozen=True, eq=False)
class Realization:
    """A controller's state-space matrices and signal names, without python-control.

    What the flight simulation needs of a controller (it is built for every run, and
    importing python-control costs a command most of a second); :meth:`to_statespace`
    gives the python-control system the design tools use, and :meth:`from_lti` takes
    any python-control ``StateSpace`` (or anything with ``A, B, C, D`` and labels).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    input_labels: tuple
    state_labels: tuple = ()
    name: str = "controller"
    output_labels: tuple = ("actuator_n",)
    #: the sample period, s, of a discrete-time controller (0: continuous-time)
    dt: float = 0.0
    #: a digital controller's one-sample computation delay (its force applied a sample late)
    delay: bool = False

    @property
    def nstates(self) -> int:
        return self.A.shape[0]

    def to_statespace(self):
        """The same system as a ``control.StateSpace``."""
        import control

        return control.ss(self.A, self.B, self.C, self.D, *([self.dt] if self.dt else []),
                          inputs=list(self.input_labels), outputs=list(self.output_labels),
                          states=list(self.state_labels) or None, name=self.name)

    @classmethod
    def from_lti(cls, sys, name: str | None = None) -> "Realization":
        """The matrices and labels of a python-control system (or a Realization)."""
        if isinstance(sys, cls):
            return sys
        return cls(np.asarray(sys.A, dtype=float), np.asarray(sys.B, dtype=float),
                   np.asarray(sys.C, dtype=float), np.asarray(sys.D, dtype=float),
                   tuple(sys.input_labels), tuple(getattr(sys, "state_labels", ()) or ()),
                   name or getattr(sys, "name", "controller"), tuple(sys.output_labels),
                   sample_period(getattr(sys, "dt", 0)))
