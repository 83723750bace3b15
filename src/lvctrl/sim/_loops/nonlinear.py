r"""Nonlinear and adaptive control laws on the flight: a python-control ``nlsys`` stepped per hold.

The thesis's simulation is "fully modular, can accept new control designs", and it
recommends adaptive control for a plant whose modes move through the flight.  A law that
is not linear (a gain that adapts, a filter retuned from an online estimate, a
deadband, a rate limit) is written as a discrete-time python-control system

.. code-block:: python

    law = control.nlsys(updfcn, outfcn, dt=1 / 400, inputs=["payload_accel"],
                        outputs=["actuator_n"], states=2)

with ``x[k+1] = updfcn(t, x[k], y[k], params)`` and ``v[k] = outfcn(t, x[k], y[k], params)``
over the named plant outputs ``y`` (the names :data:`lvctrl.model._plant.OUTPUTS`), and
flown by ``lvctrl.verify(design, controller=law)``: once per 1/400 s hold it reads the
outputs at the hold's start and the force it returns is held over the hold
(:func:`lvctrl.sim._engine.engine.simulate_law`).  The sign convention is python-control's
``feedback(P, K)``: the force is ``-v`` (``feedback="positive"``: ``+v``), as for a linear
``controller=``.  ``t`` is the flight time, s.

>>> import control
>>> law = control.nlsys(lambda t, x, u, p: -x, lambda t, x, u, p: x, states=1, inputs=1, outputs=1,
...                     dt=1 / 400)
>>> is_nonlinear_law(law), is_nonlinear_law(control.tf(1, [1, 1]))
(True, False)
"""

from __future__ import annotations

import numpy as np

from ...errors import InputError
from .._engine.loop import sensor_rows

__all__ = ["NonlinearLaw", "is_nonlinear_law", "is_hold_law", "linearized_law"]


def is_nonlinear_law(sys) -> bool:
    """Is ``sys`` a python-control system with update and output functions and no matrices
    (a ``NonlinearIOSystem``, not a ``StateSpace`` or ``TransferFunction``)?"""
    return callable(getattr(sys, "updfcn", None)) and callable(getattr(sys, "outfcn", None)) \
        and not hasattr(sys, "A") and not hasattr(sys, "num")


class NonlinearLaw:
    """A discrete-time ``nlsys`` as the engine's per-hold law (:func:`~lvctrl.sim._engine.engine.simulate_law`).

    Parameters
    ----------
    sys : control.NonlinearIOSystem
        Discrete-time, ``dt`` the hold (1/400 s); inputs named plant outputs, one output
        (the force command).
    outputs : sequence of str
        The plant outputs there are (the loop's sensor names).
    hold_s : float
        The hold, s.
    feedback : {"negative", "positive"}
        The force is ``-v`` (python-control's ``feedback(P, K)``) or ``+v``.

    Attributes
    ----------
    frozen : Realization
        The law's linearisation at the origin (:func:`linearized_law`): what its frozen
        stability check closes the loop with.
    """

    def __init__(self, sys, outputs, hold_s: float, feedback: str = "negative"):
        dt = getattr(sys, "dt", None)
        if dt is True or not dt or abs(float(dt) - hold_s) > 1e-9 * hold_s:
            raise InputError(f"controller: got a nonlinear system with dt={dt!r}; allowed: a discrete-time "
                             f"nlsys stepped once per hold, dt={hold_s:g} s")
        if feedback not in ("negative", "positive"):
            raise InputError(f"feedback: got {feedback!r}; allowed: 'negative', 'positive'")
        rows = sensor_rows(list(getattr(sys, "input_labels", [])), outputs)
        if getattr(sys, "noutputs", 1) != 1:
            raise InputError(f"controller: got {sys.noutputs} outputs; allowed: one (the force command)")
        self.sys, self.sign = sys, -1.0 if feedback == "negative" else 1.0
        self.sensor_index = rows
        self.params = dict(getattr(sys, "params", {}) or {})
        self.name = getattr(sys, "name", "law")
        #: the linear controller whose frozen loop is checked: the law's linearisation
        self.frozen = linearized_law(sys, feedback)

    def initial_state(self) -> np.ndarray:
        return np.zeros(self.sys.nstates)

    def _out(self, t, x, y) -> float:
        v = np.ravel(self.sys.outfcn(t, x, y, self.params))
        if v.size != 1 or not np.isfinite(v[0]):
            raise InputError(f"controller {self.name!r}: its output at t = {t:.4f} s is {v!r}; allowed: one "
                             "finite force")
        return self.sign * float(v[0])

    def force(self, t: float, x: np.ndarray, y0: np.ndarray, ya: np.ndarray, guess: float) -> float:
        """The force ``f = law(t, x, y0 + ya f)``: with no feed-through of the force into the
        sensors (``ya = 0``) one evaluation; else the scalar loop solved by secant steps
        (exact in one for a law linear in ``y``)."""
        if not np.any(ya):
            return self._out(t, x, y0)
        f0, g0 = guess, self._out(t, x, y0 + ya * guess) - guess
        f1 = f0 + g0
        for _ in range(30):
            g1 = self._out(t, x, y0 + ya * f1) - f1
            if abs(g1) <= 1e-12 * max(1.0, abs(f1)):
                return f1
            if g1 == g0:
                break
            f0, g0, f1 = f1, g1, f1 - g1 * (f1 - f0) / (g1 - g0)
        raise InputError(f"controller {self.name!r}: the loop through the sensor's feed-through of the force "
                         f"has no solution at t = {t:.4f} s (the secant steps did not converge)")

    def update(self, t: float, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return np.asarray(self.sys.updfcn(t, x, y, self.params), dtype=float).reshape(self.sys.nstates)


def linearized_law(sys, feedback: str = "negative"):
    """The law's linearisation at the origin (``control.linearize``, state and inputs 0) as
    a digital controller's realization: what the frozen stability check of a nonlinear law
    looks at."""
    import control

    from ...design._specs import StateSpaceSpec

    lin = control.linearize(sys, np.zeros(sys.nstates), np.zeros(sys.ninputs))
    lin = control.ss(lin.A, lin.B, lin.C, lin.D, sys.dt, inputs=list(sys.input_labels),
                     outputs=list(sys.output_labels))
    return StateSpaceSpec.from_lti(lin, feedback).realization()


def is_hold_law(controller) -> bool:
    """Whether ``controller`` is a law the engine steps once per hold (:class:`NonlinearLaw`,
    :class:`~lvctrl.sim._engine.sampled.PeriodLaw`): ``initial_state``, ``force``, ``update`` and the
    realization ``frozen`` its frozen loop is checked with."""
    return all(callable(getattr(controller, n, None)) for n in ("initial_state", "force", "update")) \
        and hasattr(controller, "frozen")
