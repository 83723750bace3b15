"""The design file's parts below its controller: the passive isolator (``[isolator]``), the
sensor (``[sensor]``), the actuator (``[actuator]``) and the lateral controller
(``[lateral]``), each frozen and checked where it is made, every field with its unit.

>>> IsolatorSpec(30.0, 0.05).freq_hz, ActuatorSpec(6000.0).limit_n
(30.0, 6000.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .._validation import require, require_fields
from ._registry import LATERAL_SENSORS, SENSORS
from ._specs import ControllerSpec

__all__ = ["IsolatorSpec", "SensorSpec", "ActuatorSpec", "LateralControl"]


@dataclass(frozen=True)
class IsolatorSpec:
    """Passive isolator: its frequency on the payload mass and its damping ratio, or a spring
    and a damper whose frequency and damping ratio are those on a payload's mass.

    A design file gives ``[isolator] freq_hz`` and ``damping_ratio`` (the spring then scales
    with the payload: ``k = m (2 pi f)^2``), or ``stiffness_n_m`` and ``damping_n_s_m`` (the
    same hardware on any payload: a heavier one sits lower).

    Attributes
    ----------
    freq_hz : float
        The isolator's frequency on the payload, Hz (for a spring, on ``on_mass_kg``).
    damping_ratio : float
        Its damping ratio, in [0, 1).
    stiffness_n_m, damping_n_s_m : float or None
        The spring and the damper when the isolator is given as hardware (None: as a frequency).
    on_mass_kg : float or None
        The payload mass ``freq_hz`` and ``damping_ratio`` of a spring are for, kg.
    """

    freq_hz: float
    damping_ratio: float
    stiffness_n_m: float | None = None
    damping_n_s_m: float | None = None
    on_mass_kg: float | None = None

    def __post_init__(self):
        require_fields(self, "frequency", "freq_hz")
        require_fields(self, "damping", "damping_ratio")
        given = [self.stiffness_n_m is not None, self.damping_n_s_m is not None, self.on_mass_kg is not None]
        require(all(given) or not any(given), "stiffness_n_m", self.stiffness_n_m,
                "with damping_n_s_m and on_mass_kg (a spring), or none of them (a frequency)")

    @classmethod
    def spring(cls, stiffness_n_m: float, damping_n_s_m: float, mass_kg: float) -> "IsolatorSpec":
        """The isolator of a spring ``stiffness_n_m`` (N/m, > 0) and a damper ``damping_n_s_m``
        (N s/m, >= 0) under a payload of ``mass_kg``: ``f = sqrt(k / m) / 2 pi``,
        ``zeta = c / (2 sqrt(k m))``.

        >>> iso = IsolatorSpec.spring(4.0e7, 1.0e3, 1000.0)
        >>> round(iso.freq_hz, 4), round(iso.damping_ratio, 6)
        (31.831, 0.0025)
        """
        from .._validation import check_positive

        k = check_positive("stiffness_n_m", stiffness_n_m, "N/m")
        m = check_positive("mass_kg", mass_kg, "kg")
        c = float(damping_n_s_m)
        require(math.isfinite(c) and c >= 0, "damping_n_s_m", damping_n_s_m, "a damper >= 0 N s/m")
        return cls(math.sqrt(k / m) / (2 * math.pi), c / (2 * math.sqrt(k * m)), k, c, m)

    def on(self, mass_kg: float) -> "IsolatorSpec":
        """The isolator under a payload of ``mass_kg``: a spring's frequency and damping ratio
        there; a frequency's unchanged (its spring is what scales).

        Parameters
        ----------
        mass_kg : float
            The payload's mass, kg (> 0).

        Returns
        -------
        IsolatorSpec
            The isolator as a frequency, Hz, and a damping ratio on that mass.
        """
        if self.stiffness_n_m is None or mass_kg == self.on_mass_kg:
            return self
        return IsolatorSpec.spring(self.stiffness_n_m, self.damping_n_s_m, mass_kg)

    def describe(self, mass_kg: float) -> str:
        """How the isolator is given, for a report: ``32 Hz, damping ratio 0.01 (given as a
        frequency: k = 7.19e+07 N/m on this vehicle's 1779 kg)``.

        Parameters
        ----------
        mass_kg : float
            The payload's mass, kg.

        Returns
        -------
        str
            One line for a report.
        """
        k = mass_kg * (2 * math.pi * self.freq_hz) ** 2
        how = (f"given as a spring, k = {self.stiffness_n_m:.4g} N/m and c = {self.damping_n_s_m:.4g} N s/m, "
               f"on this vehicle's {mass_kg:g} kg" if self.stiffness_n_m is not None
               else f"given as a frequency: k = {k:.4g} N/m on this vehicle's {mass_kg:g} kg")
        return f"{self.freq_hz:g} Hz, damping ratio {self.damping_ratio:g} ({how})"


@dataclass(frozen=True)
class SensorSpec:
    """The sensor the axial controller reads: ``kind`` (:data:`~lvctrl.design._registry.SENSORS`)
    and an optional first-order washout ``s / (s + 2 pi washout_hz)`` before the controller
    (0: none), for the physical accelerometer ``payload_accel_meas`` whose quasi-static part
    a controller must not act on.

    Attributes
    ----------
    kind : str
        ``payload_accel`` (the payload's acceleration relative to the vehicle, m/s^2),
        ``payload_accel_meas`` (a physical accelerometer's, gravity and thrust included),
        ``stroke`` (the isolator's, m), ``payload_position`` (m), ``state`` (full state) or
        ``output`` (a plant output by name).
    washout_hz : float
        The washout's corner frequency, Hz (0: none).
    output_name : str
        With ``kind = "output"``: the plant output read.
    """

    kind: str
    washout_hz: float = 0.0
    #: with ``kind = "output"``: the plant output read, by name (any of the vehicle's
    #: ``axial_layout.output_names``, e.g. an N-DoF payload's ``a_deck_m_s2``)
    output_name: str = ""

    def __post_init__(self):
        require(self.kind in SENSORS, "kind", self.kind, ", ".join(SENSORS))
        require_fields(self, "nonnegative", "washout_hz")
        require(self.washout_hz == 0 or self.kind != "state", "washout_hz", self.washout_hz,
                "0 with the full-state sensor")
        require((self.kind == "output") == bool(self.output_name), "output_name", self.output_name,
                'a plant output\'s name with kind = "output" (and only then)')
        require(not self.output_name or self.output_name.isidentifier(), "output_name", self.output_name,
                "a plant output's name (letters, digits, _)")

    @property
    def output(self) -> str | None:
        """The plant output this sensor reads (None for full state)."""
        return self.output_name if self.kind == "output" else SENSORS[self.kind]


@dataclass(frozen=True)
class ActuatorSpec:
    """Force actuator between Inert and Payload; ``force_limit_n = 0`` means no limit.

    Attributes
    ----------
    force_limit_n : float
        The largest force it gives, N (0: no limit; the sampled limiter acts at each hold).
    """

    force_limit_n: float = 0.0

    def __post_init__(self):
        require_fields(self, "nonnegative", "force_limit_n")

    @property
    def limit_n(self) -> float | None:
        return self.force_limit_n if self.force_limit_n > 0 else None


@dataclass(frozen=True)
class LateralControl:
    """The ``[lateral]`` table: a controller on the differential actuators.

    Attributes
    ----------
    sensor : str
        What it reads: ``rocking`` (the payload's rocking angle, rad), ``rocking_rate`` (rad/s),
        ``payload_top`` (the payload top's lateral displacement, m) or ``state``.
    controller_type : str
        Its type (``pid``, ``ppf``, ``lqr``, ``lqg``, ``statespace``).
    controller : PIDSpec, PPFSpec, LQGSpec or StateSpaceSpec
        Its parameters, in the lateral loop's units (rad, rad/s; the force pair in N).
    """

    sensor: str
    controller_type: str
    controller: ControllerSpec

    @property
    def output(self) -> str | None:
        """The lateral plant output the sensor reads (None for full state)."""
        return LATERAL_SENSORS[self.sensor]
