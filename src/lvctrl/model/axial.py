r"""The axial five-degree-of-freedom chain (thesis Eq. 9-10) and its reduction.

Derivation
----------
Five lumped masses sit in a chain, bottom to top: Lower (aft half of the
operating stage, with its nozzle), Upper, Inert (every stage above plus the
fairing), Payload, Sub-component 1.  Springs :math:`k_j` and dampers :math:`c_j`
join neighbours ``j`` and ``j + 1`` (LU, UI, IP = isolator, P1 = sub-component).

Write each absolute position as :math:`z_i = z_G + x_i` with :math:`z_G` the
centre of mass (CM) of the whole stack, so that :math:`\sum_i m_i x_i = 0`.  With
external forces :math:`F_i` and internal (spring, damper, actuator) forces that
cancel in pairs, Newton's law for each component and for the stack gives

.. math::

    m_i \ddot z_i = F_i - (K x + C \dot x)_i, \qquad
    m_G \ddot z_G = \textstyle\sum_i F_i,

and subtracting :math:`m_i \ddot z_G` gives Eq. 10,

.. math::

    M \ddot x + C \dot x + K x = \tilde F u, \qquad
    \tilde F = \left(I - \frac{m\,\mathbf 1^T}{m_G}\right) F ,

where :math:`F` places each input on its component: thrust and motor noise on
Lower, drag (acting aft) and aero noise on Inert, the isolator actuator
:math:`+1` on Payload and :math:`-1` on Inert.  Every column of :math:`\tilde F`
sums to zero, so no input moves the CM in the component frame
(:math:`\sum_i m_i \ddot x_i = 0`).  This is the frozen-time form: the
:math:`\dot m` terms of a burning stage are left out, as in the thesis.

Rigid-body reduction
--------------------
Both listings (``sscont3ppf``, ``freqflux2``) remove the rigid-body mode by the
constraint :math:`\sum m_i x_i = 0`, eliminating :math:`x_U`:

.. math::

    x = T q, \quad q = (x_L, x_I, x_P, x_1), \quad
    T = \begin{bmatrix} 1&0&0&0\\ -m_L/m_U&-m_I/m_U&-m_P/m_U&-m_1/m_U\\
    0&1&0&0\\0&0&1&0\\0&0&0&1 \end{bmatrix},

and :math:`T^T M T \ddot q + T^T C T \dot q + T^T K T q = T^T \tilde F u`.
Because :math:`m^T T = 0`, :math:`T^T \tilde F = T^T F`, and the reduction is
exact: the zero-sum subspace is invariant (``1^T K = 1^T C = 0``), so the
reduced model has the elastic frequencies of the unreduced one and no
rigid-body mode.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..validation import check_damping_ratio, check_frequency
from .chain import chain_matrix, reduction_for_weights
from .massprops import component_masses
from .vehicle import Vehicle, resolve_vehicle

__all__ = ["AxialChain", "axial_chain", "chain_for_masses", "INPUTS", "SPRINGS", "EXTERNAL_SIGN",
           "isolator_stiffness_damping", "resolve_isolator"]

#: Inputs of the axial model, in the column order of the forcing matrix
#: (the order of the listing's five B columns).
INPUTS = ("thrust_n", "motor_noise_n", "drag_n", "aero_noise_n", "actuator_n")
#: Springs of the chain, bottom to top.
SPRINGS = ("lower_upper", "upper_inert", "isolator", "sub")
#: Where each input acts (component index) and with which sign (+ = forward).
_INPUT_AT = {
    "thrust_n": ((0, 1.0),),
    "motor_noise_n": ((0, 1.0),),
    "drag_n": ((2, -1.0),),
    "aero_noise_n": ((2, 1.0),),
    "actuator_n": ((3, 1.0), (2, -1.0)),
}
#: Net external force per unit input (what accelerates the CM).
EXTERNAL_SIGN = np.array([sum(s for _, s in _INPUT_AT[name]) for name in INPUTS])


@dataclass(frozen=True, eq=False)
class AxialChain:
    """Masses, springs and dampers of the five-component axial chain at one instant.

    Parameters
    ----------
    masses_kg : array_like, shape (5,)
        Lower, Upper, Inert, Payload, Sub-component.
    stiffness_n_m, damping_n_s_m : array_like, shape (4,)
        The springs and dampers in :data:`SPRINGS` order.
    """

    masses_kg: np.ndarray
    stiffness_n_m: np.ndarray
    damping_n_s_m: np.ndarray

    def __post_init__(self):
        for name, size in (("masses_kg", 5), ("stiffness_n_m", 4), ("damping_n_s_m", 4)):
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.shape != (size,) or not np.all(np.isfinite(arr)):
                raise ValueError(f"{name}: got {arr!r}; allowed: {size} finite numbers")
            object.__setattr__(self, name, arr)
        if np.any(self.masses_kg <= 0):
            raise ValueError(f"masses_kg: got {self.masses_kg!r}; allowed: all > 0 kg")
        if np.any(self.stiffness_n_m <= 0):
            raise ValueError(f"stiffness_n_m: got {self.stiffness_n_m!r}; allowed: all > 0 N/m")
        if np.any(self.damping_n_s_m < 0):
            raise ValueError(f"damping_n_s_m: got {self.damping_n_s_m!r}; allowed: all >= 0 N s/m")

    @property
    def total_mass_kg(self) -> float:
        return float(self.masses_kg.sum())

    def mass_matrix(self) -> np.ndarray:
        """M = diag(m_L, m_U, m_I, m_P, m_1), kg."""
        return np.diag(self.masses_kg)

    def stiffness_matrix(self) -> np.ndarray:
        """K of Eq. 9, N/m."""
        return chain_matrix(self.stiffness_n_m)

    def damping_matrix(self) -> np.ndarray:
        """C of Eq. 9, N s/m."""
        return chain_matrix(self.damping_n_s_m)

    def placement_matrix(self) -> np.ndarray:
        """F: where each input of :data:`INPUTS` acts, before the CM correction."""
        out = np.zeros((5, len(INPUTS)))
        for col, name in enumerate(INPUTS):
            for row, sign in _INPUT_AT[name]:
                out[row, col] += sign
        return out

    def forcing_matrix(self) -> np.ndarray:
        r"""\tilde F = (I - m 1^T / m_G) F of Eq. 10; every column sums to zero."""
        m = self.masses_kg
        proj = np.eye(5) - np.outer(m, np.ones(5)) / m.sum()
        return proj @ self.placement_matrix()

    def reduction_matrix(self) -> np.ndarray:
        """T (5 x 4): full coordinates from (x_L, x_I, x_P, x_1), eliminating x_U."""
        return reduction_for_weights(self.masses_kg)

    def reduced(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(Mr, Cr, Kr, Br) = T^T (M, C, K, F~) T of the reduced model."""
        t = self.reduction_matrix()
        return (
            t.T @ self.mass_matrix() @ t,
            t.T @ self.damping_matrix() @ t,
            t.T @ self.stiffness_matrix() @ t,
            t.T @ self.forcing_matrix(),
        )


def isolator_stiffness_damping(
    isolator_hz: float, damping_ratio: float, payload_kg: float
) -> tuple[float, float]:
    """k_IP = (2 pi f)^2 m_P and c_IP = 2 zeta (2 pi f) m_P for the isolator."""
    omega = 2.0 * np.pi * isolator_hz
    return omega**2 * payload_kg, 2.0 * damping_ratio * omega * payload_kg


def resolve_isolator(vehicle: Vehicle, isolator_hz: float | None,
                     damping_ratio: float | None) -> tuple[float, float]:
    """Checked (isolator_hz, damping_ratio), defaulting to the vehicle's hard mount."""
    iso_hz = vehicle.isolator.baseline_freq_hz if isolator_hz is None else isolator_hz
    zeta = vehicle.isolator.damping_ratio if damping_ratio is None else damping_ratio
    return check_frequency("isolator_hz", iso_hz), check_damping_ratio("damping_ratio", zeta)


def axial_chain(
    t: float,
    *,
    isolator_hz: float | None = None,
    damping_ratio: float | None = None,
    vehicle: Vehicle | str | None = None,
) -> AxialChain:
    """The axial chain of ``vehicle`` at flight time ``t`` (s).

    Parameters
    ----------
    t : float
        Flight time, s, in ``[0, vehicle.end_s)``.
    isolator_hz : float, optional
        Isolator critical frequency, Hz (> 0): ``k_IP = (2 pi f)^2 m_P``.
        Defaults to the vehicle's baseline hard mount (200 Hz).
    damping_ratio : float, optional
        Isolator damping ratio in [0, 1) on the payload mass:
        ``c_IP = 2 zeta (2 pi f) m_P``.  Defaults to the vehicle's.
    vehicle : Vehicle or path, optional
    """
    veh = resolve_vehicle(vehicle)
    iso_hz, zeta = resolve_isolator(veh, isolator_hz, damping_ratio)
    if np.ndim(t) != 0:
        raise ValueError(f"t: got an array of shape {np.shape(t)}; allowed: a single time in s")
    return chain_for_masses(component_masses(t, veh).as_array(), isolator_hz=iso_hz,
                            damping_ratio=zeta, vehicle=veh)


def chain_for_masses(masses_kg: np.ndarray, *, isolator_hz: float, damping_ratio: float,
                     vehicle: Vehicle) -> AxialChain:
    """The chain for given component masses, with ``vehicle``'s springs and dampers.

    The isolator (``k_IP = (2 pi f)^2 m_P``, ``c_IP = 2 zeta (2 pi f) m_P``) and the
    sub-component spring are set on the payload-side masses in ``masses_kg``.
    """
    masses = np.asarray(masses_kg, dtype=float)
    k, c = springs_for_masses(masses[None], isolator_hz=isolator_hz, damping_ratio=damping_ratio,
                              vehicle=vehicle)
    return AxialChain(masses_kg=masses, stiffness_n_m=k[0], damping_n_s_m=c[0])


def springs_for_masses(masses_kg: np.ndarray, *, isolator_hz: float, damping_ratio: float,
                       vehicle: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    """The springs and dampers (E, 4) of :func:`chain_for_masses` for each row of
    ``masses_kg`` (E, 5): the vehicle's structure, the isolator and the sub-component
    spring on each row's payload-side masses."""
    pay = vehicle.payload
    k_ip, c_ip = isolator_stiffness_damping(isolator_hz, damping_ratio, masses_kg[:, 3])
    k_p1, c_p1 = isolator_stiffness_damping(pay.sub_freq_hz, pay.sub_damping_ratio, masses_kg[:, 4])
    st = vehicle.structure
    ones = np.ones(masses_kg.shape[0])
    return (np.column_stack([st.k_lower_upper_n_m * ones, st.k_upper_inert_n_m * ones, k_ip, k_p1]),
            np.column_stack([st.c_lower_upper_n_s_m * ones, st.c_upper_inert_n_s_m * ones, c_ip, c_p1]))
