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

>>> import numpy as np
>>> c = axial_chain(0.0, isolator_hz=30.0)
>>> np.round(c.masses_kg).tolist(), round(c.total_mass_kg)  # Lower, Upper, Inert, Payload, Sub
([26908.0, 26112.0, 18580.0, 1779.0, 1.0], 73380)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import check_damping_ratio, check_frequency
from ..errors import InputError
from ._massprops import component_masses
from ._structure import AxialLayout, five_component_layout, isolator_stiffness_damping, reduction
from ._vehicle import Vehicle, resolve_vehicle

__all__ = ["AxialChain", "axial_chain", "chain_for_masses", "INPUTS", "SPRINGS", "EXTERNAL_SIGN",
           "isolator_stiffness_damping", "resolve_isolator", "FIVE_COMPONENTS"]

#: Inputs of the axial model, in the column order of the forcing matrix
#: (the order of the listing's five B columns).
INPUTS = ("thrust_n", "motor_noise_n", "drag_n", "aero_noise_n", "actuator_n")
#: Springs of the chain, bottom to top.
SPRINGS = ("lower_upper", "upper_inert", "isolator", "sub")
#: The thesis's five-component topology (no numbers), the default of :class:`AxialChain`.
FIVE_COMPONENTS = five_component_layout()
#: Net external force per unit input (what accelerates the CM): the columns of the forcing
#: placement (:meth:`~lvctrl.model._structure.AxialLayout.placement`, the same on every layout)
#: summed; the actuator's two forces cancel.
EXTERNAL_SIGN = FIVE_COMPONENTS.placement().sum(axis=0)


@dataclass(frozen=True, eq=False)
class AxialChain:
    """Masses, springs and dampers of the axial structure at one instant.

    Parameters
    ----------
    masses_kg : array_like, shape (N,) or (N, N)
        The masses of the layout's coordinates (the thesis's Lower, Upper, Inert, Payload,
        Sub-component), or the full mass matrix (a payload given by its own matrices).
    stiffness_n_m, damping_n_s_m : array_like, shape (S,)
        The springs and dampers in the layout's order (thesis: :data:`SPRINGS`).
    layout : AxialLayout, optional
        The topology (:mod:`lvctrl.model._structure`); default the thesis's five components.
    """

    masses_kg: np.ndarray
    stiffness_n_m: np.ndarray
    damping_n_s_m: np.ndarray
    layout: AxialLayout = FIVE_COMPONENTS

    def __post_init__(self):
        n, s = self.layout.n_nodes, len(self.layout.springs)
        m = np.asarray(self.masses_kg, dtype=float)
        if m.shape not in ((n,), (n, n)) or not np.all(np.isfinite(m)):
            raise InputError(f"masses_kg: got {m!r}; allowed: {n} finite numbers (or an {n} x {n} matrix)")
        object.__setattr__(self, "masses_kg", m)
        for name in ("stiffness_n_m", "damping_n_s_m"):
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.shape != (s,) or not np.all(np.isfinite(arr)):
                raise InputError(f"{name}: got {arr!r}; allowed: {s} finite numbers")
            object.__setattr__(self, name, arr)
        if np.any((np.diag(m) if m.ndim == 2 else m) <= 0):
            raise InputError(f"masses_kg: got {self.masses_kg!r}; allowed: all > 0 kg")
        if np.any(self.stiffness_n_m <= 0):
            raise InputError(f"stiffness_n_m: got {self.stiffness_n_m!r}; allowed: all > 0 N/m")
        if np.any(self.damping_n_s_m < 0):
            raise InputError(f"damping_n_s_m: got {self.damping_n_s_m!r}; allowed: all >= 0 N s/m")

    @property
    def total_mass_kg(self) -> float:
        """m_G = r^T M r (the sum of the masses), kg."""
        return float(self.layout.total_mass(self.mass_matrix()))

    def mass_matrix(self) -> np.ndarray:
        """M (thesis: diag(m_L, m_U, m_I, m_P, m_1)), kg.

        Returns
        -------
        numpy.ndarray
            The N x N mass matrix, kg.
        """
        return np.diag(self.masses_kg) if self.masses_kg.ndim == 1 else self.masses_kg

    def stiffness_matrix(self) -> np.ndarray:
        """K = G^T diag(k) G (Eq. 9's tridiagonal K for the thesis chain), N/m.

        Returns
        -------
        numpy.ndarray
            The N x N stiffness matrix, N/m.
        """
        return self.layout.spring_matrix(self.stiffness_n_m)

    def damping_matrix(self) -> np.ndarray:
        """C = G^T diag(c) G, N s/m.

        Returns
        -------
        numpy.ndarray
            The N x N damping matrix, N s/m.
        """
        return self.layout.spring_matrix(self.damping_n_s_m)

    def placement_matrix(self) -> np.ndarray:
        """F: where each input of :data:`INPUTS` acts, before the CM correction.

        Returns
        -------
        numpy.ndarray
            N x len(INPUTS): the unit force of each input on each mass.
        """
        return self.layout.placement()

    def forcing_matrix(self) -> np.ndarray:
        r"""\tilde F = (I - M r r^T / m_G) F of Eq. 10; no input moves the CM.

        Returns
        -------
        numpy.ndarray
            N x len(INPUTS), dimensionless (forces in N enter through it).
        """
        lay, mass = self.layout, self.mass_matrix()
        proj = np.eye(lay.n_nodes) - np.outer(lay.weights(mass), lay.rigid) / lay.total_mass(mass)
        return proj @ self.placement_matrix()

    def reduction_matrix(self) -> np.ndarray:
        """T (N x N-1): full coordinates from the kept ones (thesis: x_U eliminated).

        Returns
        -------
        numpy.ndarray
            N x (N-1), dimensionless.
        """
        return reduction(self.layout.weights(self.mass_matrix()), self.layout.eliminate)

    def reduced(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(Mr, Cr, Kr, Br) = T^T (M, C, K, F~) T of the reduced model.

        Returns
        -------
        tuple of numpy.ndarray
            ``(Mr, Cr, Kr, Br)``: kg, N s/m, N/m and the reduced forcing.
        """
        t = self.reduction_matrix()
        return (
            t.T @ self.mass_matrix() @ t,
            t.T @ self.damping_matrix() @ t,
            t.T @ self.stiffness_matrix() @ t,
            t.T @ self.forcing_matrix(),
        )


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

    Returns
    -------
    AxialChain
        The masses, springs and dampers of the chain at ``t``.
    """
    veh = resolve_vehicle(vehicle)
    iso_hz, zeta = resolve_isolator(veh, isolator_hz, damping_ratio)
    if np.ndim(t) != 0:
        raise InputError(f"t: got an array of shape {np.shape(t)}; allowed: a single time in s")
    m = component_masses(t, veh)
    return chain_for_masses(m.as_array(), isolator_hz=iso_hz, damping_ratio=zeta, vehicle=veh,
                            stage_index=int(m.stage_index))


def chain_for_masses(masses_kg: np.ndarray, *, isolator_hz: float, damping_ratio: float,
                     vehicle: Vehicle, stage_index: int = 0) -> AxialChain:
    """The chain for given component masses (5,) while stage ``stage_index`` operates, with
    ``vehicle``'s structure (:attr:`~lvctrl.model._vehicle.Vehicle.axial_layout`): the
    isolator ``k_IP = (2 pi f)^2 m_P``, ``c_IP = 2 zeta (2 pi f) m_P`` on the layout's
    isolator mass (thesis: the payload without its sub-component)."""
    lay = vehicle.axial_layout
    mass = lay.mass_matrices(np.asarray(masses_kg, dtype=float)[None], [stage_index])[0]
    k, c = lay.spring_values(isolator_hz, damping_ratio)
    diagonal = not np.any(mass - np.diag(np.diag(mass)))
    return AxialChain(masses_kg=np.diag(mass).copy() if diagonal else mass, stiffness_n_m=k,
                      damping_n_s_m=c, layout=lay)
