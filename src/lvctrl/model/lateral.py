r"""The lateral (rocking) five-degree-of-freedom model (thesis Eq. 11-16) and its plants.

Degrees of freedom
------------------
The pitch rotations :math:`\Theta_L, \Theta_U, \Theta_I, \Theta_P, \Theta_2` of the five
components of :mod:`lvctrl.structure` (Lower, Upper, Inert, Payload and the
sub-component), joined in a chain by rotational springs and dampers (Eq. 13):
``K_MLU`` (Lower-Upper), ``K_MUI`` (Upper-Inert), the isolator ring
``K_rot`` and the sub-component's ``K_P2``; so ``K = chain(K_MLU, K_MUI, K_rot, K_P2)``
exactly as Eq. 13's left-hand sides.

The interface ring (Eq. 15-16)
------------------------------
A ring of radius ``r`` of axial springs, ``K_IP`` in total, tilted by
:math:`\alpha`: the spring at angle :math:`\phi` stretches by
:math:`\alpha r\cos\phi` at an arm :math:`r\cos\phi`, so

.. math:: M = \int_0^{2\pi} \frac{K_{IP}}{2\pi} (r\cos\phi)^2 \alpha\, d\phi
          = \frac{r^2 K_{IP}}{2}\,\alpha .

The thesis prints Eq. 16 as :math:`M = r K_{IP} \alpha / 2` and uses ``(d/4) K_IP``
in Eq. 13 (a force, dimensionally: one ``r`` is lost).  lvctrl's default
reading ``"ring"`` uses ``r^2 K / 2``; ``"thesis"`` keeps ``(d/4) K`` as printed.
The same law gives the launch vehicle's joints, which the scan leaves without
numbers: a thin-walled case is a ring of its axial stiffness (``EI/L = (r^2/2) EA/L``),
so ``K_MLU = r_s^2 k_LU / 2`` and ``K_MUI = r_s^2 k_UI / 2`` with the operating
stage's radius ``r_s`` (``(d_s/4) k`` under ``"thesis"``); dampers likewise.
The sub-component's spring is set so that it rocks at ``sub_freq_hz`` (50 Hz, 1 %)
on a fixed payload, as its axial spring does.

Inertia and kinematics: the two readings
----------------------------------------
``"thesis"`` — Eq. 13-14 as printed: every :math:`I_i` about the vehicle CM
(:mod:`lvctrl.lateral_massprops`, parallel axes), a diagonal inertia matrix; an
external lateral force ``f`` at height ``z`` is the torque ``f (z - z_G)`` on its
component, less the share :math:`I_i / I_V` of the total (Eq. 14).  It treats
each component as swinging about the vehicle CM, so the payload's inertia on
its ring is :math:`m_P (z_P - z_G)^2 \approx 4 \times 10^5` kg m²: a 30 Hz axial
isolator gives a ~1 Hz rocking mode.

``"ring"`` (default) — the components are rigid bodies hinged at their joints
(the heights in :class:`~lvctrl.lateral_massprops.LateralProperties`; the isolator is
stiff laterally, as GFO's was, so the payload tilts about the interface ring).
A point at height ``z`` on component ``b`` moves laterally by
:math:`y = y_0 + \sum_{j<b} \Theta_j \ell_j + \Theta_b (z - h_b)` (``h_b`` the joint
below ``b``, :math:`\ell_j` the span of component ``j`` between its joints).  With
the CM fixed (:math:`\sum m_i y_i = 0`, which eliminates ``y_0``) the component
centres move by :math:`y = P A \Theta`, :math:`P = I - \mathbf 1 m^T / m_G`, and the
kinetic energy gives the full inertia matrix

.. math:: M = A^T P^T \mathrm{diag}(m) P A + \mathrm{diag}(J_i)

(``J_i`` about each component's own centre).  A lateral force at a point does
the virtual work :math:`f\,\delta y_{point}` (the CM's acceleration does none,
:math:`m^T P = 0`): generalized force :math:`(a_{point} - m^T A / m_G)^T f`, the
analogue of Eq. 10's :math:`m_i / m_G` correction.

Both readings: the rigid rotation :math:`\Theta = \mathbf 1` (the whole vehicle
pitching about its CM, a null vector of ``K`` and ``C``) is removed by the
angular-momentum constraint :math:`\mathbf 1^T M \Theta = 0`, eliminating
:math:`\Theta_U` exactly as the axial ``T`` eliminates ``x_U``; the reduction is
exact (``tests/test_lateral.py``).

Inputs (Eq. 12-14): ``gust_n``, a lateral force at the base of Lower (section 2.2.3);
``motor_noise_n`` and ``aero_noise_n``, the *axial* noise forces N_M and N_A, which
act laterally times the transmission factors T_N at the nozzle and T_I at the
interface; ``actuator_n``, the differential actuator force ``u`` (``I_R = +u``,
``I_L = -u`` on the ring, on top of any axial command): a couple ``2 r u`` on the
payload and ``-2 r u`` on Inert (``(d/4)(I_R - I_L) = r u`` under ``"thesis"``).
Eq. 14's gravity terms :math:`m_i g l_i \cos\alpha` are left out: a uniform field
exerts no torque about the CM and deforms nothing in free flight.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .axial import resolve_isolator
from .chain import REDUCED_COMPONENTS, chain_matrix, reduction_for_weights
from .inertia import LateralProperties, lateral_properties
from .massprops import COMPONENTS
from .vehicle import LATERAL_READINGS, Vehicle, resolve_vehicle

if TYPE_CHECKING:  # python-control is imported where a StateSpace is built
    import control

__all__ = [
    "check_lateral", "LateralChain", "lateral_chain", "chain_arrays", "lateral_plant", "lateral_plant_matrices",
    "lateral_plant_matrices_many",
    "ring_rotational_stiffness", "LATERAL_INPUTS", "LATERAL_STATES", "LATERAL_OUTPUTS",
]

#: Inputs of the lateral model, in the column order of its forcing matrix.
LATERAL_INPUTS = ("gust_n", "motor_noise_n", "aero_noise_n", "actuator_n")
#: Names of the lateral plant states (the reduced rotations and their rates).
LATERAL_STATES = (tuple(f"theta_{c}_rad" for c in REDUCED_COMPONENTS)
                  + tuple(f"omega_{c}_rad_s" for c in REDUCED_COMPONENTS))
#: Names of the lateral plant outputs, in order.
LATERAL_OUTPUTS = (
    tuple(f"theta_{c}_rad" for c in COMPONENTS)
    + tuple(f"omega_{c}_rad_s" for c in COMPONENTS)
    + tuple(f"y_{c}_m" for c in COMPONENTS)
    + tuple(f"ay_{c}_m_s2" for c in COMPONENTS)
    + ("ay_payload_g", "rocking_rad", "rocking_rate_rad_s", "payload_top_m", "payload_top_abs_m")
)


def ring_rotational_stiffness(axial_n_m: float, radius_m: float, reading: str = "ring") -> float:
    """Rotational stiffness (N m/rad) of a ring of axial springs totalling ``axial_n_m``.

    ``"ring"``: Eq. 15 integrated, ``r^2 K / 2``; ``"thesis"``: Eq. 16 as printed, ``r K / 2``.
    """
    if reading not in LATERAL_READINGS:
        raise ValueError(f"reading: got {reading!r}; allowed: {', '.join(map(repr, LATERAL_READINGS))}")
    return axial_n_m * radius_m**2 / 2 if reading == "ring" else axial_n_m * radius_m / 2


@dataclass(frozen=True, eq=False)
class LateralChain:
    """Inertia matrix, rotational springs, dampers and forcing of the lateral chain.

    Parameters
    ----------
    inertia_matrix : array_like, shape (5, 5)
        Symmetric positive definite, kg m^2 (diagonal under the ``"thesis"`` reading).
    stiffness_n_m : array_like, shape (4,)
        Rotational springs K_MLU, K_MUI, K_rot (isolator ring), K_P2, N m/rad.
    damping_n_s_m : array_like, shape (4,)
        Rotational dampers, N m s/rad.
    forcing : array_like, shape (5, 4)
        Generalized torque per unit input of :data:`LATERAL_INPUTS` (N m per N).
    outputs : dict
        Rows (5-vectors on the rotations) of the lateral displacements ``y_<c>``,
        ``payload_top`` and ``payload_top_abs``, m per rad.
    """

    inertia_matrix: np.ndarray
    stiffness_n_m: np.ndarray
    damping_n_s_m: np.ndarray
    forcing: np.ndarray
    outputs: dict
    reading: str = "ring"

    def __post_init__(self):
        for name, shape in (("inertia_matrix", (5, 5)), ("stiffness_n_m", (4,)),
                            ("damping_n_s_m", (4,)), ("forcing", (5, len(LATERAL_INPUTS)))):
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.shape != shape or not np.all(np.isfinite(arr)):
                raise ValueError(f"{name}: got shape {arr.shape}; allowed: finite with shape {shape}")
            object.__setattr__(self, name, arr)
        m = self.inertia_matrix
        if not np.allclose(m, m.T, rtol=1e-12, atol=0.0) or np.linalg.eigvalsh(m).min() <= 0:
            raise ValueError("inertia_matrix: got a matrix that is not symmetric positive definite; "
                             "allowed: symmetric positive definite")
        if np.any(self.stiffness_n_m <= 0) or np.any(self.damping_n_s_m < 0):
            raise ValueError(f"stiffness_n_m, damping_n_s_m: got {self.stiffness_n_m!r}, "
                             f"{self.damping_n_s_m!r}; allowed: stiffnesses > 0, dampings >= 0")

    def mass_matrix(self) -> np.ndarray:
        return self.inertia_matrix

    def stiffness_matrix(self) -> np.ndarray:
        return chain_matrix(self.stiffness_n_m)

    def damping_matrix(self) -> np.ndarray:
        return chain_matrix(self.damping_n_s_m)

    def momentum_weights(self) -> np.ndarray:
        """w = M 1: the angular momentum about the CM is w^T dTheta/dt."""
        return self.inertia_matrix.sum(axis=1)

    def reduction_matrix(self) -> np.ndarray:
        """T (5 x 4): rotations from (Theta_L, Theta_I, Theta_P, Theta_2), eliminating Theta_U."""
        return reduction_for_weights(self.momentum_weights())

    def reduced(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(Mr, Cr, Kr, Br) = T^T (M, C, K, Q) T of the reduced model."""
        t = self.reduction_matrix()
        return (t.T @ self.inertia_matrix @ t, t.T @ self.damping_matrix() @ t,
                t.T @ self.stiffness_matrix() @ t, t.T @ self.forcing)


def _point_rows(b: int, z: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Lateral displacement of height ``z`` on component ``b`` per rotation (y_0 aside), at
    each instant: ``h`` (E, 5) the reference heights (Lower's centre, then the joints)."""
    rows = np.zeros(h.shape)
    rows[:, :b] = h[:, 1:b + 1] - h[:, :b]
    rows[:, b] = z - h[:, b]
    return rows


def _ring_matrices(props: LateralProperties):
    """Hinged-chain inertia matrices (E, 5, 5) and the map from rotations to CM-frame
    displacements, on stacked properties."""
    m = props.mass_kg
    h = np.concatenate([props.cm_m[:, :1], props.joint_m], axis=1)  # Lower's reference: its centre
    a = np.stack([_point_rows(i, props.cm_m[:, i], h) for i in range(5)], axis=1)
    total = m.sum(axis=1)
    proj = np.eye(5) - np.ones(5)[None, :, None] * m[:, None, :] / total[:, None, None]
    pa = proj @ a
    inertia = np.swapaxes(pa, 1, 2) @ (m[:, :, None] * pa) + props.inertia_kg_m2[:, :, None] * np.eye(5)
    corr = np.einsum("ei,eij->ej", m, a) / total[:, None]  # y_0 = -corr . Theta

    def displacement(b: int, z: np.ndarray) -> np.ndarray:
        return _point_rows(b, z, h) - corr

    return 0.5 * (inertia + np.swapaxes(inertia, 1, 2)), displacement


def check_lateral(vehicle: Vehicle) -> None:
    """Raise unless the rocking model applies to ``vehicle`` (the five-component layout: an
    N-DoF ``[chain]`` gives no lengths and inertias per mass)."""
    if not vehicle.axial_layout.lateral:
        raise ValueError(f"axis='lateral': vehicle {vehicle.name!r} ({vehicle.source}) has an N-DoF [chain]; "
                         "allowed: the axial axis only (the rocking model needs the five components' "
                         "lengths and inertias)")


def lateral_chain(
    t: float,
    *,
    isolator_hz: float | None = None,
    damping_ratio: float | None = None,
    vehicle: Vehicle | str | None = None,
    reading: str | None = None,
) -> LateralChain:
    """The lateral chain of ``vehicle`` at flight time ``t`` (s).

    Parameters
    ----------
    t : float
        Flight time, s, in ``[0, vehicle.end_s)``.
    isolator_hz, damping_ratio : float, optional
        The axial isolator (``K_IP = (2 pi f)^2 m_P``, ``C_IP = 2 zeta (2 pi f) m_P``)
        whose ring gives the rocking stiffness; default the hard mount.
    vehicle : Vehicle or path, optional
    reading : {"ring", "thesis"}, optional
        Default the vehicle's ``[lateral] reading``; see the module notes.
    """
    veh = resolve_vehicle(vehicle)
    check_lateral(veh)
    iso_hz, zeta = resolve_isolator(veh, isolator_hz, damping_ratio)
    if np.ndim(t) != 0:
        raise ValueError(f"t: got an array of shape {np.shape(t)}; allowed: a single time in s")
    props = lateral_properties(float(t), veh)
    return chain_for_properties(props, isolator_hz=iso_hz, damping_ratio=zeta, vehicle=veh,
                                reading=reading)


def chain_for_properties(props: LateralProperties, *, isolator_hz: float, damping_ratio: float,
                         vehicle: Vehicle, reading: str | None = None) -> LateralChain:
    """The lateral chain for given mass properties (see :func:`lateral_chain`)."""
    one = LateralProperties(**{f: np.asarray(getattr(props, f), dtype=float)[None]
                               for f in props.__dataclass_fields__})
    arr = chain_arrays(one, isolator_hz=isolator_hz, damping_ratio=damping_ratio, vehicle=vehicle,
                       reading=reading)
    return LateralChain(inertia_matrix=arr["inertia_matrix"][0], stiffness_n_m=arr["stiffness_n_m"][0],
                        damping_n_s_m=arr["damping_n_s_m"][0], forcing=arr["forcing"][0],
                        outputs={k: v[0] for k, v in arr["outputs"].items()}, reading=arr["reading"])


def chain_arrays(props: LateralProperties, *, isolator_hz: float, damping_ratio: float,
                 vehicle: Vehicle, reading: str | None = None) -> dict:
    """The fields of :class:`LateralChain` at each instant of stacked properties
    (:func:`lvctrl.model.inertia.lateral_properties_many`): ``inertia_matrix`` (E, 5, 5),
    ``stiffness_n_m`` and ``damping_n_s_m`` (E, 4), ``forcing`` (E, 5, 4), ``outputs`` (a
    dict of (E, 5) rows) and ``reading``; unvalidated (:class:`LateralChain` checks one)."""
    lat = vehicle.lateral
    reading = lat.reading if reading is None else reading
    if reading not in LATERAL_READINGS:
        raise ValueError(f"reading: got {reading!r}; allowed: {', '.join(map(repr, LATERAL_READINGS))}")
    m = props.mass_kg
    e = m.shape[0]
    z_g = props.vehicle_cm_m
    m_p = m[:, 3]
    omega_iso = 2 * np.pi * isolator_hz
    k_ip, c_ip = omega_iso**2 * m_p, 2 * damping_ratio * omega_iso * m_p
    st = vehicle.structure
    r_s, r_i = props.stage_radius_m, props.interface_radius_m
    ring = lambda k, r: ring_rotational_stiffness(k, r, reading)  # noqa: E731
    z_top = props.payload_top_m
    z_n, z_if = props.nozzle_m, props.joint_m[:, 2]
    top = np.zeros((e, 5))
    if reading == "ring":
        inertia, disp = _ring_matrices(props)
        i_sub = m[:, 4] * vehicle.lateral.sub_arm_m**2  # on a fixed payload, about its hinge
        couple = 2 * r_i
        rows = {f"y_{c}_m": disp(i, props.cm_m[:, i]) for i, c in enumerate(COMPONENTS)}
        rows["payload_top_abs_m"] = disp(3, z_top)
        top[:, 3], top[:, 2] = z_top - z_if, -(z_top - z_if)
        rows["payload_top_m"] = top

        def force_at(b: int, z: np.ndarray) -> np.ndarray:
            return disp(b, z)
    else:
        i_cm = props.inertia_kg_m2 + m * (props.cm_m - z_g[:, None]) ** 2
        inertia = i_cm[:, :, None] * np.eye(5)
        i_sub = i_cm[:, 4]
        couple = r_i
        rows = {}

        def unit(b: int, z: np.ndarray) -> np.ndarray:
            out = np.zeros((e, 5))
            out[:, b] = z - z_g
            return out

        for i, c in enumerate(COMPONENTS):
            rows[f"y_{c}_m"] = unit(i, props.cm_m[:, i])
        rows["payload_top_abs_m"] = unit(3, z_top)
        top[:, 3], top[:, 2] = z_top - z_g, -(z_top - z_g)
        rows["payload_top_m"] = top

        def force_at(b: int, z: np.ndarray) -> np.ndarray:
            u = unit(b, z)  # Eq. 14: less the I_i / I_V share
            return u - i_cm * (u.sum(axis=1) / i_cm.sum(axis=1))[:, None]
    omega_sub = 2 * np.pi * vehicle.payload.sub_freq_hz
    k_sub = i_sub * omega_sub**2
    c_sub = 2 * vehicle.payload.sub_damping_ratio * omega_sub * i_sub
    forcing = np.zeros((e, 5, len(LATERAL_INPUTS)))
    forcing[:, :, 0] = force_at(0, z_n)
    forcing[:, :, 1] = lat.motor_transmission * force_at(0, z_n)
    forcing[:, :, 2] = lat.aero_transmission * force_at(2, z_if)
    forcing[:, 3, 3], forcing[:, 2, 3] = couple, -couple
    ones = np.ones(e)
    return {
        "inertia_matrix": inertia,
        "stiffness_n_m": np.column_stack([ring(st.k_lower_upper_n_m, r_s), ring(st.k_upper_inert_n_m, r_s),
                                          ring(k_ip, r_i), k_sub * ones]),
        "damping_n_s_m": np.column_stack([ring(st.c_lower_upper_n_s_m, r_s), ring(st.c_upper_inert_n_s_m, r_s),
                                          ring(c_ip, r_i), c_sub * ones]),
        "forcing": forcing, "outputs": rows, "reading": reading,
    }


def lateral_plant_matrices(chain: LateralChain, g0_m_s2: float = 9.81) -> tuple[np.ndarray, ...]:
    """(A, B, C, D) of :func:`lateral_plant` as arrays; outputs :data:`LATERAL_OUTPUTS`."""
    arr = {"inertia_matrix": chain.inertia_matrix[None], "stiffness_n_m": chain.stiffness_n_m[None],
           "damping_n_s_m": chain.damping_n_s_m[None], "forcing": chain.forcing[None],
           "outputs": {k: np.asarray(v)[None] for k, v in chain.outputs.items()}}
    return tuple(x[0] for x in lateral_plant_matrices_many(arr, g0_m_s2))


def lateral_plant_matrices_many(chains: dict, g0_m_s2: float = 9.81) -> tuple[np.ndarray, ...]:
    """:func:`lateral_plant_matrices` of stacked chains (:func:`chain_arrays`): (A, B, C, D)
    with a leading axis, the instants."""
    inertia = chains["inertia_matrix"]
    e = inertia.shape[0]
    t = reduction_for_weights(inertia.sum(axis=2))  # the momentum weights M 1
    tt = np.swapaxes(t, 1, 2)
    mr = tt @ inertia @ t
    kr = tt @ chain_matrix(chains["stiffness_n_m"]) @ t
    cr = tt @ chain_matrix(chains["damping_n_s_m"]) @ t
    br = tt @ chains["forcing"]
    m_in = br.shape[2]
    a = np.zeros((e, 8, 8))
    a[:, :4, 4:] = np.eye(4)
    a[:, 4:, :4] = -np.linalg.solve(mr, kr)
    a[:, 4:, 4:] = -np.linalg.solve(mr, cr)
    b = np.zeros((e, 8, m_in))
    b[:, 4:] = np.linalg.solve(mr, br)
    zero = np.zeros((e, 5, 4))
    pos = np.concatenate([t, zero], axis=2)
    vel = np.concatenate([zero, t], axis=2)
    acc_c, acc_d = t @ a[:, 4:], t @ b[:, 4:]
    disp = np.stack([chains["outputs"][f"y_{c}_m"] for c in COMPONENTS], axis=1)
    rock = np.zeros(5)
    rock[3], rock[2] = 1.0, -1.0
    out = chains["outputs"]
    extra_c = [(disp[:, 3, None, :] @ acc_c) / g0_m_s2, rock @ pos, rock @ vel,
               out["payload_top_m"][:, None, :] @ pos, out["payload_top_abs_m"][:, None, :] @ pos]
    extra_c = [x.reshape(e, 1, 8) for x in extra_c]
    none = np.zeros((e, 5, m_in))
    c = np.concatenate([pos, vel, disp @ pos, disp @ acc_c] + extra_c, axis=1)
    d = np.concatenate([none, none, none, disp @ acc_d, (disp[:, 3, None, :] @ acc_d) / g0_m_s2,
                        np.zeros((e, 4, m_in))], axis=1)
    return a, b, c, d


def lateral_plant(chain: LateralChain, *, g0_m_s2: float = 9.81,
                  name: str = "lateral") -> control.StateSpace:
    """The frozen-time lateral plant of one :class:`LateralChain` (python-control).

    States :data:`LATERAL_STATES`, inputs :data:`LATERAL_INPUTS` (N), outputs
    :data:`LATERAL_OUTPUTS`: rotations (rad, relative to the rigid pitch of the
    whole vehicle), their rates, lateral displacements and accelerations of the
    component centres in the CM frame, the payload rocking angle on its ring
    ``rocking_rad = Theta_P - Theta_I``, the payload top's displacement relative to
    the fairing (Inert) at the same height, ``payload_top_m``, and relative to
    the vehicle's rigid motion, ``payload_top_abs_m``.
    """
    a, b, c, d = lateral_plant_matrices(chain, g0_m_s2)
    import control

    return control.ss(a, b, c, d, states=list(LATERAL_STATES), inputs=list(LATERAL_INPUTS),
                      outputs=list(LATERAL_OUTPUTS), name=name)
