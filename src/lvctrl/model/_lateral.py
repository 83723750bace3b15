r"""The lateral (rocking) five-degree-of-freedom model (thesis Eq. 11-16) and its plants.

Degrees of freedom
------------------
The pitch rotations :math:`\Theta_L, \Theta_U, \Theta_I, \Theta_P, \Theta_2` of the five
components of :mod:`~lvctrl.model._structure` (Lower, Upper, Inert, Payload and the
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
(``lvctrl.lateral_massprops``, parallel axes), a diagonal inertia matrix; an
external lateral force ``f`` at height ``z`` is the torque ``f (z - z_G)`` on its
component, less the share :math:`I_i / I_V` of the total (Eq. 14).  It treats
each component as swinging about the vehicle CM, so the payload's inertia on
its ring is :math:`m_P (z_P - z_G)^2 \approx 4 \times 10^5` kg m²: a 30 Hz axial
isolator gives a ~1 Hz rocking mode.

``"ring"`` (default) — the components are rigid bodies hinged at their joints
(the heights in :class:`~lvctrl.model._inertia.LateralProperties`; the isolator is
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

>>> ring_rotational_stiffness(2.0e8, 0.5)     # r^2 K / 2, N m/rad
25000000.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from ._axial import FIVE_COMPONENTS, resolve_isolator
from ._bodies import body_arrays, per_stage, planar_matrices, point_rows, ring_matrices
from ._chain import REDUCED_COMPONENTS
from ._inertia import LateralProperties, lateral_properties
from ._massprops import COMPONENTS
from ._rocking import RockingLayout, five_component_rocking
from ._structure import AxialLayout, reduction
from ._vehicle import LATERAL_READINGS, Vehicle, resolve_vehicle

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


#: The thesis's five bodies (the topology; :attr:`lvctrl.model._vehicle.Vehicle.rocking`
#: carries a vehicle's own sub-component frequency).
FIVE_ROCKING = five_component_rocking(FIVE_COMPONENTS, math.nan, math.nan)


def ring_rotational_stiffness(axial_n_m: float, radius_m: float, reading: str = "ring") -> float:
    """Rotational stiffness (N m/rad) of a ring of axial springs totalling ``axial_n_m``.

    ``"ring"``: Eq. 15 integrated, ``r^2 K / 2``; ``"thesis"``: Eq. 16 as printed, ``r K / 2``.
    """
    if reading not in LATERAL_READINGS:
        raise InputError(f"reading: got {reading!r}; allowed: {', '.join(map(repr, LATERAL_READINGS))}")
    return axial_n_m * radius_m**2 / 2 if reading == "ring" else axial_n_m * radius_m / 2


@dataclass(frozen=True, eq=False)
class LateralChain:
    """Inertia matrix, rotational springs, dampers and forcing of the lateral chain.

    Parameters
    ----------
    inertia_matrix : array_like, shape (N, N)
        Symmetric positive definite, kg m^2 (diagonal under the ``"thesis"`` reading); N
        bodies (5 on the thesis's components).
    stiffness_n_m : array_like, shape (N - 1,)
        Rotational springs (the thesis's K_MLU, K_MUI, K_rot of the isolator ring, K_P2),
        N m/rad, in the order of ``rocking.layout.springs``.
    damping_n_s_m : array_like, shape (N - 1,)
        Rotational dampers, N m s/rad.
    forcing : array_like, shape (N, 4)
        Generalized torque per unit input of :data:`LATERAL_INPUTS` (N m per N).
    outputs : dict
        Rows (N-vectors on the rotations) of the lateral displacements ``y_<body>_m``,
        ``payload_top_m`` and ``payload_top_abs_m``, m per rad.
    reading : {"ring", "thesis"}
    rocking : RockingLayout, optional
        The bodies and springs (:mod:`lvctrl.model._rocking`); default the thesis's five.
    """

    inertia_matrix: np.ndarray
    stiffness_n_m: np.ndarray
    damping_n_s_m: np.ndarray
    forcing: np.ndarray
    outputs: dict
    reading: str = "ring"
    rocking: RockingLayout | None = None

    def __post_init__(self):
        if self.rocking is None:
            object.__setattr__(self, "rocking", FIVE_ROCKING)
        n = self.rocking.layout.n_nodes
        for name, shape in (("inertia_matrix", (n, n)), ("stiffness_n_m", (n - 1,)),
                            ("damping_n_s_m", (n - 1,)), ("forcing", (n, len(LATERAL_INPUTS)))):
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.shape != shape or not np.all(np.isfinite(arr)):
                raise InputError(f"{name}: got shape {arr.shape}; allowed: finite with shape {shape}")
            object.__setattr__(self, name, arr)
        m = self.inertia_matrix
        if not np.allclose(m, m.T, rtol=1e-12, atol=0.0) or np.linalg.eigvalsh(m).min() <= 0:
            raise InputError("inertia_matrix: got a matrix that is not symmetric positive definite; "
                             "allowed: symmetric positive definite")
        if np.any(self.stiffness_n_m <= 0) or np.any(self.damping_n_s_m < 0):
            raise InputError(f"stiffness_n_m, damping_n_s_m: got {self.stiffness_n_m!r}, "
                             f"{self.damping_n_s_m!r}; allowed: stiffnesses > 0, dampings >= 0")

    @property
    def layout(self) -> AxialLayout:
        """The bodies as coordinates (what :mod:`lvctrl.model._modes` labels the modes by)."""
        return self.rocking.layout

    def mass_matrix(self) -> np.ndarray:
        """The bodies' inertia matrix (rotations; a planar payload's modal coordinates), kg m^2.

        Returns
        -------
        numpy.ndarray
            The N x N inertia matrix, kg m^2.
        """
        return self.inertia_matrix

    def stiffness_matrix(self) -> np.ndarray:
        """The rotational stiffness matrix of the bending springs and the isolator ring, N m/rad.

        Returns
        -------
        numpy.ndarray
            The N x N stiffness matrix, N m/rad.
        """
        return self.layout.spring_matrix(self.stiffness_n_m)

    def damping_matrix(self) -> np.ndarray:
        """The rotational damping matrix, N m s/rad.

        Returns
        -------
        numpy.ndarray
            The N x N damping matrix, N m s/rad.
        """
        return self.layout.spring_matrix(self.damping_n_s_m)

    def momentum_weights(self) -> np.ndarray:
        """w = M r: the angular momentum about the CM is w^T dTheta/dt (``r = 1`` on the
        rotations, 0 on a planar payload's modal coordinates).

        Returns
        -------
        numpy.ndarray
            The weights ``w``, kg m^2.
        """
        return self.layout.weights(self.inertia_matrix)

    def reduction_matrix(self) -> np.ndarray:
        """T (N x N-1): rotations from the kept ones, eliminating Upper's (the thesis's Theta_U).

        Returns
        -------
        numpy.ndarray
            N x (N-1), dimensionless.
        """
        return reduction(self.momentum_weights(), self.layout.eliminate)

    def reduced(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(Mr, Cr, Kr, Br) = T^T (M, C, K, Q) T of the reduced model.

        Returns
        -------
        tuple of numpy.ndarray
            ``(Mr, Cr, Kr, Br)``: kg m^2, N m s/rad, N m/rad and the reduced forcing.
        """
        t = self.reduction_matrix()
        return (t.T @ self.inertia_matrix @ t, t.T @ self.damping_matrix() @ t,
                t.T @ self.stiffness_matrix() @ t, t.T @ self.forcing)


def check_lateral(vehicle: Vehicle) -> None:
    """Raise unless the rocking model applies to ``vehicle`` (every vehicle has its rocking
    bodies, :attr:`~lvctrl.model._vehicle.Vehicle.rocking`; kept for callers that ask)."""
    if vehicle.rocking is None:  # pragma: no cover - every vehicle reader builds one
        raise InputError(f"axis='lateral': vehicle {vehicle.name!r} ({vehicle.source}) has no rocking bodies")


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
        The thesis's five components, or an N-DoF ``[chain]`` (:mod:`lvctrl.model._rocking`).
    reading : {"ring", "thesis"}, optional
        Default the vehicle's ``[lateral] reading``; see the module notes.

    Returns
    -------
    LateralChain
    """
    veh = resolve_vehicle(vehicle)
    check_lateral(veh)
    iso_hz, zeta = resolve_isolator(veh, isolator_hz, damping_ratio)
    if np.ndim(t) != 0:
        raise InputError(f"t: got an array of shape {np.shape(t)}; allowed: a single time in s")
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
                        outputs={k: v[0] for k, v in arr["outputs"].items()}, reading=arr["reading"],
                        rocking=arr["rocking"])


def _springs(rock: RockingLayout, bodies: dict, props: LateralProperties, i_hinge: np.ndarray, *,
             isolator_hz: float, damping_ratio: float, vehicle: Vehicle, reading: str):
    """Rotational springs and dampers (E, N - 1): structure and isolator springs as rings of
    their axial ones (Eq. 15-16), a payload spring rocking at its frequency on the inertia
    ``i_hinge`` (E, N) of its upper body about the hinge."""
    lay = rock.layout
    e = props.mass_kg.shape[0]
    stage = np.asarray(props.stage_index, dtype=int).reshape(e)
    ring = lambda k, r: ring_rotational_stiffness(k, r, reading)  # noqa: E731
    m_p = bodies["mass_kg"][:, rock.payload]
    omega_iso = 2 * np.pi * isolator_hz
    k_ip, c_ip = omega_iso**2 * m_p, 2 * damping_ratio * omega_iso * m_p
    if rock.five:
        st = vehicle.structure
        axial_k = (st.k_lower_upper_n_m, st.k_upper_inert_n_m)
        axial_c = (st.c_lower_upper_n_s_m, st.c_upper_inert_n_s_m)
    else:
        axial_k, axial_c = lay.stiffness_n_m, lay.damping_n_s_m
    n_springs = len(lay.springs)
    ks, cs = np.zeros((e, n_springs)), np.zeros((e, n_springs))
    for s, kind in enumerate(lay.kinds):
        j = rock.joints[s]
        if s >= n_springs - rock.n_modal:  # a planar payload's fixed-interface mode: its own values
            ks[:, s], cs[:, s] = lay.stiffness_n_m[s], lay.damping_n_s_m[s]
        elif "rotational_stiffness_n_m_rad" in j:
            ks[:, s] = per_stage(j["rotational_stiffness_n_m_rad"], stage)
            cs[:, s] = per_stage(j.get("rotational_damping_n_m_s_rad", (0.0,) * len(vehicle.stages)), stage)
        elif kind == "structure":
            r = per_stage(j["radius_m"], stage) if "radius_m" in j else props.stage_radius_m
            ks[:, s], cs[:, s] = ring(axial_k[s], r), ring(axial_c[s], r)
        elif kind == "isolator":
            r = per_stage(j["radius_m"], stage) if "radius_m" in j else props.interface_radius_m
            ks[:, s], cs[:, s] = ring(k_ip, r), ring(c_ip, r)
        else:  # a payload spring: its upper body rocking at its frequency about the hinge
            omega = 2 * np.pi * rock.freq_hz[s]
            i_h = i_hinge[:, int(np.flatnonzero(lay.incidence[s] > 0)[0])]
            ks[:, s] = i_h * omega**2
            cs[:, s] = 2 * rock.damping_ratio[s] * omega * i_h
    return ks, cs


def _planar_reading(rock: RockingLayout, bodies: dict, z_top: np.ndarray):
    """(inertia matrices, inertias about the hinges, output rows, the generalized force of a
    unit lateral force at a point) with a payload's planar matrices (:func:`planar_matrices`)."""
    planar, f = rock.planar, rock.fairing
    m, cm, h = bodies["mass_kg"], bodies["centre_m"], bodies["reference_m"]
    inertia, disp, recovered = planar_matrices(rock, m, cm, bodies["own_kg_m2"], h)
    rows = {f"y_{c}_m": disp(i, cm[:, i]) for i, c in enumerate(rock.bodies)}
    rows["y_payload_m"] = recovered(planar.mass[0] / planar.mass[0, 0])  # its centre of mass
    rows.update({f"y_{c}_m": recovered(r) for c, r in zip(planar.points, planar.recovery)})
    rows["payload_top_abs_m"] = recovered(planar.top)
    rows["payload_top_m"] = rows["payload_top_abs_m"] - disp(f, z_top)
    return inertia, bodies["own_kg_m2"] + m * (cm - h) ** 2, rows, disp


def _thesis_reading(rock: RockingLayout, bodies: dict, z_g: np.ndarray, z_top: np.ndarray):
    """:func:`_planar_reading`'s four under the ``"thesis"`` reading (Eq. 13-14 as printed:
    every inertia about the vehicle CM, a force's torque less the ``I_i / I_V`` share)."""
    m, cm = bodies["mass_kg"], bodies["centre_m"]
    e, n = m.shape
    p, f = rock.payload, rock.fairing
    i_cm = bodies["own_kg_m2"] + m * (cm - z_g[:, None]) ** 2

    def unit(b: int, z: np.ndarray) -> np.ndarray:
        out = np.zeros((e, n))
        out[:, b] = z - z_g
        return out

    rows = {f"y_{c}_m": unit(i, cm[:, i]) for i, c in enumerate(rock.bodies)}
    rows["payload_top_abs_m"] = unit(p, z_top)
    top = np.zeros((e, n))
    top[:, p], top[:, f] = z_top - z_g, -(z_top - z_g)
    rows["payload_top_m"] = top

    def force_at(b: int, z: np.ndarray) -> np.ndarray:
        u = unit(b, z)  # Eq. 14: less the I_i / I_V share
        return u - i_cm * (u.sum(axis=1) / i_cm.sum(axis=1))[:, None]

    return i_cm[:, :, None] * np.eye(n), i_cm, rows, force_at


def chain_arrays(props: LateralProperties, *, isolator_hz: float, damping_ratio: float,
                 vehicle: Vehicle, reading: str | None = None) -> dict:
    """The fields of :class:`LateralChain` at each instant of stacked properties
    (:func:`lvctrl.model._inertia.lateral_properties_many`): ``inertia_matrix`` (E, N, N),
    ``stiffness_n_m`` and ``damping_n_s_m`` (E, N - 1), ``forcing`` (E, N, 4), ``outputs`` (a
    dict of (E, N) rows), ``reading`` and ``rocking`` (the bodies, N of them); unvalidated
    (:class:`LateralChain` checks one)."""
    lat = vehicle.lateral
    reading = lat.reading if reading is None else reading
    if reading not in LATERAL_READINGS:
        raise InputError(f"reading: got {reading!r}; allowed: {', '.join(map(repr, LATERAL_READINGS))}")
    rock = vehicle.rocking
    planar = rock.planar
    if planar is not None and reading != "ring":
        raise InputError(f"reading: got {reading!r} on {vehicle.source}, whose payload has its own planar "
                         "matrices ([chain.payload_lateral]); allowed: 'ring' (the hinged bodies)")
    bodies = body_arrays(props, vehicle)
    m, cm, h = bodies["mass_kg"], bodies["centre_m"], bodies["reference_m"]
    e, n = m.shape[0], rock.layout.n_nodes
    p, f, lo = rock.payload, rock.fairing, rock.layout.isolator_nodes[0]
    tb = rock.layout.thrust_node
    r_i = props.interface_radius_m
    z_if = h[:, p]
    z_top = (z_if + planar.top_height_m if planar is not None else
             props.payload_top_m if "station_m" not in rock.joints[rock.hinge[p]] else z_if + vehicle.payload.length_m)
    z_n = props.nozzle_m
    if planar is not None:
        inertia, i_hinge, rows, force_at = _planar_reading(rock, bodies, z_top)
        couple = 2 * r_i
    elif reading == "ring":
        inertia, disp = ring_matrices(rock, m, cm, bodies["own_kg_m2"], h)
        if rock.five:
            i_hinge = np.zeros((e, n))
            i_hinge[:, 4] = m[:, 4] * vehicle.lateral.sub_arm_m**2  # on a fixed payload, about its hinge
        else:
            i_hinge = bodies["own_kg_m2"] + m * (cm - h) ** 2
        couple = 2 * r_i
        rows = {f"y_{c}_m": disp(i, cm[:, i]) for i, c in enumerate(rock.bodies)}
        rows["payload_top_abs_m"] = disp(p, z_top)
        if f == rock.parent[p]:
            top = np.zeros((e, n))
            top[:, p], top[:, f] = z_top - z_if, -(z_top - z_if)
        else:
            top = point_rows(rock, p, z_top, h) - point_rows(rock, f, z_top, h)
        rows["payload_top_m"] = top
        force_at = disp
    else:
        z_g = props.vehicle_cm_m if rock.five else (m * cm).sum(axis=1) / m.sum(axis=1)
        inertia, i_hinge, rows, force_at = _thesis_reading(rock, bodies, z_g, z_top)
        couple = r_i
    if np.any(np.linalg.eigvalsh(inertia)[:, 0] <= 0):
        raise InputError(_no_inertia(vehicle, inertia))
    ks, cs = _springs(rock, bodies, props, i_hinge, isolator_hz=isolator_hz, damping_ratio=damping_ratio,
                      vehicle=vehicle, reading=reading)
    forcing = np.zeros((e, n, len(LATERAL_INPUTS)))
    forcing[:, :, 0] = force_at(tb, z_n)
    forcing[:, :, 1] = lat.motor_transmission * force_at(tb, z_n)
    forcing[:, :, 2] = lat.aero_transmission * force_at(lo, z_if)
    forcing[:, p, 3], forcing[:, lo, 3] = couple, -couple
    return {"inertia_matrix": inertia, "stiffness_n_m": ks, "damping_n_s_m": cs,
            "forcing": forcing, "outputs": rows, "reading": reading, "rocking": rock}


def _no_inertia(vehicle: Vehicle, inertia: np.ndarray) -> str:
    """The error for a rotation without inertia: the body whose rotation the smallest
    eigenvector of the first singular inertia matrix holds."""
    k = int(np.flatnonzero(np.linalg.eigvalsh(inertia)[:, 0] <= 0)[0])
    vec = np.linalg.eigh(inertia[k])[1][:, 0]
    b = int(np.argmax(np.abs(vec)))
    name = vehicle.rocking.layout.nodes[b]
    return (f"{vehicle.source}: [chain.masses] {name!r}: its rotation has no inertia (a point mass hinged "
            "at its own centre); allowed: pitch_inertia_kg_m2 > 0, length_m and diameter_m, or a joint "
            "station away from its centre")


def lateral_plant_matrices(chain: LateralChain, g0_m_s2: float = 9.81) -> tuple[np.ndarray, ...]:
    """(A, B, C, D) of :func:`lateral_plant` as arrays; outputs ``chain.rocking.output_names``."""
    arr = {"inertia_matrix": chain.inertia_matrix[None], "stiffness_n_m": chain.stiffness_n_m[None],
           "damping_n_s_m": chain.damping_n_s_m[None], "forcing": chain.forcing[None],
           "outputs": {k: np.asarray(v)[None] for k, v in chain.outputs.items()}, "rocking": chain.rocking}
    return tuple(x[0] for x in lateral_plant_matrices_many(arr, g0_m_s2))


def lateral_plant_matrices_many(chains: dict, g0_m_s2: float = 9.81) -> tuple[np.ndarray, ...]:
    """:func:`lateral_plant_matrices` of stacked chains (:func:`chain_arrays`): (A, B, C, D)
    with a leading axis, the instants."""
    rock = chains.get("rocking") or FIVE_ROCKING
    lay = rock.layout
    inertia = chains["inertia_matrix"]
    e, n = inertia.shape[:2]
    h = n - 1
    t = reduction(lay.weights(inertia), lay.eliminate)  # the momentum weights M r
    tt = np.swapaxes(t, 1, 2)
    mr = tt @ inertia @ t
    kr = tt @ lay.spring_matrix(chains["stiffness_n_m"]) @ t
    cr = tt @ lay.spring_matrix(chains["damping_n_s_m"]) @ t
    br = tt @ chains["forcing"]
    m_in = br.shape[2]
    a = np.zeros((e, 2 * h, 2 * h))
    a[:, :h, h:] = np.eye(h)
    a[:, h:, :h] = -np.linalg.solve(mr, kr)
    a[:, h:, h:] = -np.linalg.solve(mr, cr)
    b = np.zeros((e, 2 * h, m_in))
    b[:, h:] = np.linalg.solve(mr, br)
    zero = np.zeros((e, n, h))
    pos = np.concatenate([t, zero], axis=2)
    vel = np.concatenate([zero, t], axis=2)
    acc_c, acc_d = t @ a[:, h:], t @ b[:, h:]
    disp = np.stack([chains["outputs"][f"y_{c}_m"] for c in rock.points], axis=1)
    p = rock.payload
    rock_row = np.zeros(n)
    rock_row[p], rock_row[rock.parent[p]] = 1.0, -1.0
    out = chains["outputs"]
    extra_c = [(disp[:, p, None, :] @ acc_c) / g0_m_s2, rock_row @ pos, rock_row @ vel,
               out["payload_top_m"][:, None, :] @ pos, out["payload_top_abs_m"][:, None, :] @ pos]
    extra_c = [x.reshape(e, 1, 2 * h) for x in extra_c]
    none, none_p = np.zeros((e, n, m_in)), np.zeros((e, len(rock.points), m_in))
    c = np.concatenate([pos, vel, disp @ pos, disp @ acc_c] + extra_c, axis=1)
    d = np.concatenate([none, none, none_p, disp @ acc_d, (disp[:, p, None, :] @ acc_d) / g0_m_s2,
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

    Parameters
    ----------
    chain : LateralChain
        The lateral chain at one instant (:func:`lateral_chain`).
    g0_m_s2 : float
        Standard gravity, m/s^2 (the accelerations in g are divided by it).
    name : str
        The system's name.

    Returns
    -------
    control.StateSpace
        The plant, its states, inputs and outputs named.
    """
    a, b, c, d = lateral_plant_matrices(chain, g0_m_s2)
    import control

    return control.ss(a, b, c, d, states=list(chain.rocking.state_names), inputs=list(LATERAL_INPUTS),
                      outputs=list(chain.rocking.output_names), name=name)
