"""The controller types' parameter sets, as a design file's ``[controller]`` table gives them:
PID, PPF, LQR/LQG weights and a controller by its matrices, each frozen and checked where it
is made, every field with its unit.  The registry (:mod:`lvctrl.design._registry`) builds
controllers from them.

>>> PIDSpec(kp=120.0, ki=4000.0, kd=0.5, derivative_filter_hz=200.0).integrator_leak_hz
0.0
>>> PPFFilter(32.0, 0.6, 0.9).freq_hz
32.0
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Union

import numpy as np

from .._validation import require, require_fields
from ._realization import Realization, sample_period

__all__ = ["PIDSpec", "PPFFilter", "PPFSpec", "LQGSpec", "StateSpaceSpec", "ControllerSpec", "PPF_CONVENTIONS",
           "FEEDBACK"]


# -- the specs ---------------------------------------------------------------------------
@dataclass(frozen=True)
class PIDSpec:
    """PID with a filtered derivative and an optional leaky integral (see
    :func:`~lvctrl.design._registry.pid_controller`): ``u = -(kp + ki/(s + w_l) + kd s w_f/(s +
    w_f)) y``, from the sensor's output ``y`` to the actuator force ``u``, N.

    The gains' units follow the sensor's output: N/(m/s^2) (that is, kg) on an accelerometer,
    N/m on a stroke or position sensor.

    Attributes
    ----------
    kp : float
        The proportional gain, N per unit of ``y`` (>= 0).
    ki : float
        The integral gain, N per unit of ``y`` per s (>= 0; 0: no integral state).
    kd : float
        The derivative gain, N s per unit of ``y`` (>= 0; 0: no derivative state).
    derivative_filter_hz : float
        The derivative's first-order filter ``w_f / 2 pi``, Hz (> 0).
    integrator_leak_hz : float
        The integral's leak ``w_l / 2 pi``, Hz (0: a pure integral).
    """

    kp: float
    ki: float
    kd: float
    derivative_filter_hz: float
    integrator_leak_hz: float = 0.0

    def __post_init__(self):
        require_fields(self, "nonnegative", "kp", "ki", "kd", "integrator_leak_hz")
        require_fields(self, "positive", "derivative_filter_hz")


@dataclass(frozen=True)
class PPFFilter:
    """One second-order PPF filter ``g w^2 / (s^2 + 2 zeta w s + w^2)`` on the payload's position.

    Attributes
    ----------
    freq_hz : float
        The filter's natural frequency ``w / 2 pi``, Hz (> 0).
    damping_ratio : float
        Its damping ratio ``zeta``, in [0, 1).
    gain : float
        Its gain ``g``, dimensionless: normalised to the isolator stiffness (the force per
        metre is ``g`` times it).
    """

    freq_hz: float
    damping_ratio: float
    gain: float

    def __post_init__(self):
        require_fields(self, "frequency", "freq_hz")
        require_fields(self, "damping", "damping_ratio")


PPF_CONVENTIONS = ("physical", "sscont3ppf")


@dataclass(frozen=True)
class PPFSpec:
    """A sum of PPF filters in one of ``PPF_CONVENTIONS`` (see :func:`~lvctrl.design._registry.ppf_controller`).

    Attributes
    ----------
    filters : tuple of PPFFilter
        The filters, summed (one or more ``[[controller.filters]]``).
    convention : {"physical", "sscont3ppf"}
        ``"physical"``: the filters' sum on the payload's position times the isolator
        stiffness; ``"sscont3ppf"``: the thesis listing's own scaling, kept to reproduce it.
    """

    filters: tuple
    convention: str = "physical"

    def __post_init__(self):
        require(self.convention in PPF_CONVENTIONS, "convention", self.convention,
                ", ".join(PPF_CONVENTIONS))
        require(bool(self.filters), "filters", self.filters, "one or more [[controller.filters]]")


@dataclass(frozen=True)
class LQGSpec:
    """LQR weights (and, for LQG, the Kalman filter's noise intensities): the gain minimises
    the integral of ``w_payload_accel a_p^2 + w_sub_accel a_s^2 + w_stroke x^2 + w_force u^2``
    (:func:`~lvctrl.design._registry.lqr_gain`; ``a`` in m/s^2, ``x`` in m, ``u`` in N).

    Attributes
    ----------
    w_payload_accel, w_sub_accel : float
        The weights on the payload's and the sub-component's acceleration, per (m/s^2)^2 (>= 0).
    w_stroke : float
        The weight on the isolator's stroke, per m^2 (>= 0).
    w_force : float
        The weight on the actuator force, per N^2 (> 0).
    motor_noise_psd, aero_noise_psd : float
        The Kalman filter's process-noise intensities of the motor and the aerodynamic force
        inputs, N^2/Hz (>= 0).
    sensor_noise_psd : float
        The sensor noise's intensity, the sensor output's unit squared per Hz (> 0 for an LQG).
    """

    w_payload_accel: float
    w_sub_accel: float
    w_stroke: float
    w_force: float
    motor_noise_psd: float = 0.0
    aero_noise_psd: float = 0.0
    sensor_noise_psd: float = 0.0

    def __post_init__(self):
        require_fields(self, "nonnegative", "w_payload_accel", "w_sub_accel", "w_stroke",
                       "motor_noise_psd", "aero_noise_psd", "sensor_noise_psd")
        require_fields(self, "positive", "w_force")


FEEDBACK = ("negative", "positive")


@dataclass(frozen=True)
class StateSpaceSpec:
    """A controller given by its matrices, from named plant outputs to the actuator force.

    ``x' = A x + B y``, ``v = C x + D y`` with ``y`` the plant outputs named in ``inputs``
    (one or several).  ``feedback`` says how it was designed: ``"negative"`` (the default,
    python-control's ``control.feedback(P, K)``: the force is ``u = -v``) or
    ``"positive"`` (lvctrl's loop convention ``u = +v``).  ``dt``: 0, continuous-time, or
    the sample period of a digital controller, s (the 1/400 s hold or an integer fraction
    of it; :mod:`lvctrl.sim._engine.sampled`), ``x[i+1] = A x[i] + B y[i]``.

    Attributes
    ----------
    a, b, c, d : tuple of tuple of float
        The matrices, row by row (SI units: ``y`` as the plant outputs give it, ``v`` in N).
    inputs : tuple of str
        The plant outputs ``y`` read, by name (``a_payload_m_s2``, ``stroke_m``, ...).
    feedback : {"negative", "positive"}
        How the controller was designed (above).
    dt : float
        0 (continuous) or the sample period, s.
    delay : bool
        With ``dt > 0``: the force computed from a sample is applied at the next one.
    """

    a: tuple
    b: tuple
    c: tuple
    d: tuple
    inputs: tuple
    feedback: str = "negative"
    dt: float = 0.0
    #: with ``dt > 0``: the force computed from a sample is applied at the next one
    delay: bool = False

    def __post_init__(self):
        require(self.feedback in FEEDBACK, "feedback", self.feedback, ", ".join(FEEDBACK))
        require(isinstance(self.delay, bool) and (not self.delay or self.dt > 0), "delay", self.delay,
                "false, or true for a digital controller (dt > 0)")
        require(isinstance(self.dt, (int, float)) and not isinstance(self.dt, bool) and np.isfinite(self.dt)
                and self.dt >= 0, "dt", self.dt, "0 (continuous-time) or a sample period > 0 s")
        object.__setattr__(self, "dt", float(self.dt))
        p = len(self.inputs)
        require(p >= 1 and all(isinstance(s, str) for s in self.inputs), "inputs", self.inputs,
                "one or more plant output names")
        a, b, c, d = self._matrices()
        n = a.shape[0]
        for name, m, shape in (("A", a, (n, n)), ("B", b, (n, p)), ("C", c, (1, n)), ("D", d, (1, p))):
            require(m.shape == shape, name, f"a {m.shape[0]} x {m.shape[1] if m.ndim > 1 else 0} matrix",
                    f"{shape[0]} x {shape[1]} ({n} states, {p} inputs, one force)")
            require(bool(np.all(np.isfinite(m))), name, "non-finite values", "finite numbers")

    def _matrices(self):
        def as2d(m, cols):
            arr = np.asarray(m, dtype=float)
            return arr if arr.ndim == 2 else arr.reshape(0, cols)
        a = as2d(self.a, 0)
        n = a.shape[0]
        c = as2d(self.c, n)
        if n == 0 and c.size == 0:  # a static gain: one force row over no states
            c = np.zeros((1, 0))
        return a, as2d(self.b, len(self.inputs)), c, as2d(self.d, len(self.inputs))

    def realization(self) -> "Realization":
        """The controller in lvctrl's loop convention (``u = +K y``).

        Returns
        -------
        Realization
            The matrices with the design's sign: ``u = +K y``.
        """
        a, b, c, d = self._matrices()
        if a.shape[0] == 0:
            b, c = np.zeros((0, len(self.inputs))), np.zeros((1, 0))
        sign = -1.0 if self.feedback == "negative" else 1.0
        return Realization(a, b, sign * c, sign * d, tuple(self.inputs), (), "statespace", dt=float(self.dt),
                           delay=self.delay)

    @classmethod
    def from_lti(cls, sys, feedback: str = "negative", delay: bool = False) -> "StateSpaceSpec":
        """The spec of a python-control system (``StateSpace``, ``TransferFunction``)."""
        if not hasattr(sys, "A"):
            import control

            sys = control.ss(sys)
        def rows(m):
            return tuple(tuple(float(v) for v in row) for row in np.atleast_2d(np.asarray(m, dtype=float)))
        return cls(rows(sys.A) if np.size(sys.A) else (), rows(sys.B) if np.size(sys.B) else (),
                   rows(sys.C) if np.size(sys.C) else (), rows(sys.D), tuple(sys.input_labels),
                   feedback, sample_period(getattr(sys, "dt", 0)), delay)


#: What ``Design.controller`` holds: one of the registered specs, or None (passive).
ControllerSpec = Union[PIDSpec, PPFSpec, LQGSpec, StateSpaceSpec, None]
