r"""Frozen-time axial plants as python-control ``StateSpace`` systems.

The state is the reduced coordinate vector of :mod:`lvctrl.model._axial`,
``(x_L, x_I, x_P, x_1)`` and its rate; the model is

.. math::

    \dot{\mathbf x} = \begin{bmatrix} 0 & I \\ -M_r^{-1} K_r & -M_r^{-1} C_r
    \end{bmatrix} \mathbf x + \begin{bmatrix} 0 \\ M_r^{-1} T^T F \end{bmatrix} u .

Outputs (all relative to the vehicle CM frame unless said otherwise), in order:
the five component positions ``x_<c>_m``, velocities ``v_<c>_m_s``,
accelerations ``a_<c>_m_s2`` and the same in g ``a_<c>_g`` (relative
accelerations: what the thesis's ``rmsg`` takes the RMS of); the isolator stroke
``stroke_m = x_P - x_I``; and the payload accelerometer
``payload_accel_meas_m_s2`` / ``_g``: the payload's specific force along the
axis, i.e. the relative acceleration plus the CM acceleration due to the
external inputs ``(T + N_M - D + N_A) / m_G`` (gravity is not sensed).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ._axial import EXTERNAL_SIGN, FIVE_COMPONENTS, INPUTS, AxialChain, axial_chain
from ._chain import AXES, REDUCED_COMPONENTS, check_axis, state_matrices
from ._lateral import lateral_chain, lateral_plant
from ._massprops import COMPONENTS
from ._structure import AxialLayout
from ._vehicle import Vehicle, resolve_vehicle

if TYPE_CHECKING:  # python-control is imported where a StateSpace is built
    import control

__all__ = ["axial_plant", "plant_at", "plant_matrices", "output_matrices", "STATES", "OUTPUTS",
           "AXES", "check_axis"]

#: Names of the plant states.
STATES = tuple(f"x_{c}_m" for c in REDUCED_COMPONENTS) + tuple(f"v_{c}_m_s" for c in REDUCED_COMPONENTS)
#: Names of the plant outputs, in order.
OUTPUTS = (
    tuple(f"x_{c}_m" for c in COMPONENTS)
    + tuple(f"v_{c}_m_s" for c in COMPONENTS)
    + tuple(f"a_{c}_m_s2" for c in COMPONENTS)
    + tuple(f"a_{c}_g" for c in COMPONENTS)
    + ("stroke_m", "payload_accel_meas_m_s2", "payload_accel_meas_g")
)


def plant_matrices(chain: AxialChain, g0_m_s2: float = 9.81) -> tuple[np.ndarray, ...]:
    """(A, B, C, D) of :func:`axial_plant` as plain arrays (no python-control object)."""
    a, b = state_matrices(chain)
    c, d = output_matrices(chain.reduction_matrix()[None], a[None], b[None],
                           np.array([chain.total_mass_kg]), g0_m_s2, chain.layout)
    return a, b, c[0], d[0]


def output_matrices(t: np.ndarray, a: np.ndarray, b: np.ndarray, total_mass_kg: np.ndarray,
                    g0_m_s2: float, layout: AxialLayout = FIVE_COMPONENTS) -> tuple[np.ndarray, np.ndarray]:
    """(C, D) of the outputs (``layout.output_names``; thesis :data:`OUTPUTS`) from the
    reductions T (E, N, N-1), the state matrices (E, ...) and the total masses (E,).

    Each point ``y = O x`` (``layout.recovery``) gives its position, velocity and relative
    acceleration ``O T q''``; the stroke is the isolator's extension; the payload
    accelerometer adds the CM's acceleration under the external inputs ``(O r)_P F_e / m_G``.
    """
    e, _, h = t.shape
    ot = layout.recovery @ t
    n_p = ot.shape[1]
    zero = np.zeros((e, n_p, h))
    pos = np.concatenate([ot, zero], axis=2)
    vel = np.concatenate([zero, ot], axis=2)
    acc_c = ot @ a[:, h:, :]
    acc_d = ot @ b[:, h:, :]
    p = layout.payload_point
    ext_d = (EXTERNAL_SIGN[None, :] / total_mass_kg[:, None]) * (layout.recovery @ layout.rigid)[p]
    iso_lo, iso_hi = layout.isolator_nodes
    stroke = t[:, iso_hi] - t[:, iso_lo]
    c = np.concatenate([pos, vel, acc_c, acc_c / g0_m_s2,
                        np.concatenate([stroke, np.zeros((e, h))], axis=1)[:, None],
                        acc_c[:, p:p + 1], acc_c[:, p:p + 1] / g0_m_s2], axis=1)
    meas = (acc_d[:, p] + ext_d)[:, None]
    d = np.concatenate([np.zeros((e, 2 * n_p, 5)), acc_d, acc_d / g0_m_s2, np.zeros((e, 1, 5)), meas,
                        meas / g0_m_s2], axis=1)
    return c, d


def axial_plant(chain: AxialChain, *, g0_m_s2: float = 9.81, name: str = "axial") -> control.StateSpace:
    """The frozen-time plant of one :class:`~lvctrl.model._axial.AxialChain`.

    Parameters
    ----------
    chain : AxialChain
        Masses, stiffnesses and dampings at the instant.
    g0_m_s2 : float
        Standard gravity used for the outputs in g (the thesis's 9.81).
    name : str
        System name for python-control.

    Returns
    -------
    control.StateSpace
        Named states :data:`STATES`, inputs :data:`~lvctrl.model._axial.INPUTS`,
        outputs :data:`OUTPUTS`.
    """
    a, b, c, d = plant_matrices(chain, g0_m_s2)
    import control

    return control.ss(a, b, c, d, states=list(chain.layout.state_names), inputs=list(INPUTS),
                      outputs=list(chain.layout.output_names), name=name)


def plant_at(
    t: float,
    *,
    isolator_hz: float | None = None,
    damping_ratio: float | None = None,
    vehicle: Vehicle | str | None = None,
    axis: str = "axial",
    reading: str | None = None,
) -> control.StateSpace:
    """Frozen-time linear plant of the LV + satellite at flight time ``t``.

    Parameters
    ----------
    t : float
        Flight time, s, anywhere in ``[0, vehicle.end_s)`` (after staging too).
    isolator_hz : float, optional
        Isolator critical frequency, Hz (> 0); default the baseline hard mount.
    damping_ratio : float, optional
        Isolator damping ratio in [0, 1); default the vehicle's (0.01).
    vehicle : Vehicle or path, optional
        Defaults to the thesis vehicle.
    axis : {"axial", "lateral"}
        ``"lateral"``: the rocking model of ``lvctrl.lateral``
        (:func:`~lvctrl.model._lateral.lateral_plant`; inputs ``gust_n, motor_noise_n,
        aero_noise_n, actuator_n``, the last the differential actuator force).
    reading : {"ring", "thesis"}, optional
        Lateral only: the interface ring law (default the vehicle's).

    Returns
    -------
    control.StateSpace
        Axial: inputs ``thrust_n, motor_noise_n, drag_n, aero_noise_n, actuator_n`` (N);
        the outputs listed in :data:`OUTPUTS`.  Lateral: see
        :data:`~lvctrl.model._lateral.LATERAL_OUTPUTS`.

    Examples
    --------
    >>> import lvctrl
    >>> sys = lvctrl.plant_at(27.0, isolator_hz=29.0)
    >>> sys.nstates, sys.ninputs
    (8, 5)
    """
    check_axis(axis, reading)
    veh = resolve_vehicle(vehicle)
    if axis == "lateral":
        chain = lateral_chain(t, isolator_hz=isolator_hz, damping_ratio=damping_ratio,
                              vehicle=veh, reading=reading)
        return lateral_plant(chain, g0_m_s2=veh.earth.g0_m_s2,
                             name=f"lateral_t{float(t):g}s".replace(".", "p"))
    chain = axial_chain(t, isolator_hz=isolator_hz, damping_ratio=damping_ratio, vehicle=veh)
    return axial_plant(chain, g0_m_s2=veh.earth.g0_m_s2, name=f"axial_t{float(t):g}s".replace(".", "p"))
