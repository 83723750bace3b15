"""Axial mass properties of the five components versus flight time.

Follows the Simulink *Mass Properties* block (thesis Appendix A, Fig. 39):

* the **operating stage** is the lowest stage still attached; it is the
  operating component pair from the previous stage's separation until its own
  (so during a coast it is the spent stage, or the next stage before ignition);
* its current mass is ``m_s = total - mdot * clip(t - t_ign, 0, t_burn)``; the
  component masses are ``Upper = (m_s - nozzle) / 2`` and ``Lower = Upper +
  nozzle`` (the nozzle sits in Lower), so each of Lower and Upper loses
  ``mdot / 2``;
* **Inert** is every stage above the operating one, plus the fairing until it is
  jettisoned (``st2ig + 3``), plus ``structure.final_stage_inert_kg`` while the
  last stage operates (the Simulink "St3" step: 985 -> 100 kg at ``st3ig``);
* **Payload** is the satellite without its sub-component, **Sub-component** 1 kg.

Events are right-continuous: at a separation instant the spent stage is gone.

Three departures from the printed numbers, all kept visible:

* ``freqflux2`` starts stage 2 at MU = 6891.95 kg, i.e. from Table 1's parts
  (12152 + 1631.9 + 235.4 = 14019.3 kg); the Simulink block and this module use
  the Table 1 total 14020 kg, so MU and ML are 0.35 kg higher (0.005 %).
* ``freqflux2`` gives MI = 985 kg for stage 4, which counts stage 4 twice (it is
  also Lower + Upper); this module follows Simulink's 100 kg.
* ``total_kg`` is the Simulink "Tot Mass" (what the trajectory flies); while the
  last stage operates the components sum to it plus ``final_stage_inert_kg``,
  which Simulink leaves out of "Tot Mass".
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import as_time_array
from ..errors import InputError
from ._vehicle import Vehicle, resolve_vehicle

__all__ = ["ComponentMasses", "component_masses", "check_flight_time", "COMPONENTS"]

#: Component names, bottom to top, in the order of every axial matrix.
COMPONENTS = ("lower", "upper", "inert", "payload", "sub")


def check_flight_time(name: str, t, vehicle: Vehicle) -> np.ndarray:
    """Return ``t`` as an array, or raise unless every value is in [0, end of flight)."""
    arr = as_time_array(name, t)
    bad = (arr < 0.0) | (arr >= vehicle.end_s)
    if np.any(bad):
        first = arr[bad].flat[0]
        raise InputError(
            f"{name}: got {first:g} s, outside the flight; allowed: 0 <= {name} < "
            f"{vehicle.end_s:g} s (separation of {vehicle.stages[-1].name})"
        )
    return arr


@dataclass(frozen=True)
class ComponentMasses:
    """Component masses at one or more instants; every field has the shape of ``t_s``.

    Attributes
    ----------
    t_s : numpy.ndarray
        The instants, s of flight.
    lower_kg, upper_kg, inert_kg, payload_kg, sub_kg : numpy.ndarray
        The thesis's five components' masses, kg (lower and upper launch-vehicle masses,
        the inert structure, the payload and its sub-component).
    total_kg : numpy.ndarray
        Their sum, kg.
    stage_index : numpy.ndarray
        The operating stage at each instant (0: the first).
    """

    t_s: np.ndarray
    lower_kg: np.ndarray
    upper_kg: np.ndarray
    inert_kg: np.ndarray
    payload_kg: np.ndarray
    sub_kg: np.ndarray
    total_kg: np.ndarray
    stage_index: np.ndarray

    def as_array(self) -> np.ndarray:
        """Masses stacked on the last axis in :data:`COMPONENTS` order, kg.

        Returns
        -------
        numpy.ndarray
            Shape ``t_s.shape + (5,)``, kg.
        """
        return np.stack(
            [self.lower_kg, self.upper_kg, self.inert_kg, self.payload_kg, self.sub_kg], axis=-1
        )

    @property
    def component_sum_kg(self) -> np.ndarray:
        """Sum of the five component masses, kg."""
        return self.as_array().sum(axis=-1)


def component_masses(t, vehicle: Vehicle | str | None = None) -> ComponentMasses:
    """Masses of Lower, Upper, Inert, Payload and Sub-component at flight time ``t``.

    Parameters
    ----------
    t : float or array_like
        Flight time, s, in ``[0, vehicle.end_s)``.  Arrays are evaluated
        element-wise (vectorised).
    vehicle : Vehicle or path, optional
        Defaults to the thesis vehicle.

    Returns
    -------
    ComponentMasses

    Examples
    --------
    >>> from lvctrl.model import component_masses
    >>> round(float(component_masses(0.0).total_kg), 1)
    73380.0
    """
    veh = resolve_vehicle(vehicle)
    t = check_flight_time("t", t, veh)
    stages = veh.stages
    sep = np.array([s.separation_s for s in stages])
    ign = np.array([s.ignition_s for s in stages])
    burn = np.array([s.burn_time_s for s in stages])
    mdot = np.array([s.mass_flow_kg_s for s in stages])
    total = np.array([s.total_mass_kg for s in stages])
    nozzle = np.array([s.nozzle_kg for s in stages])
    # above[i] = mass of every stage above stage i
    above = np.concatenate([np.cumsum(total[::-1])[::-1][1:], [0.0]])

    idx = np.searchsorted(sep, t, side="right")
    m_stage = total[idx] - mdot[idx] * np.clip(t - ign[idx], 0.0, burn[idx])
    upper = 0.5 * (m_stage - nozzle[idx])
    lower = upper + nozzle[idx]
    fairing = np.where(t < veh.fairing.jettison_s, veh.fairing.mass_kg, 0.0)
    final = np.where(idx == len(stages) - 1, veh.structure.final_stage_inert_kg, 0.0)
    inert = above[idx] + fairing + final
    payload = np.full_like(t, veh.payload.component_kg)
    sub = np.full_like(t, veh.payload.sub_mass_kg)
    total_kg = m_stage + above[idx] + fairing + veh.payload.mass_kg
    return ComponentMasses(
        t_s=t, lower_kg=lower, upper_kg=upper, inert_kg=inert, payload_kg=payload,
        sub_kg=sub, total_kg=total_kg, stage_index=idx,
    )
