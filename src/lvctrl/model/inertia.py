r"""Lateral mass properties: component pitch inertias about the vehicle CM (Eq. 17-18).

Groundwork for the lateral (rocking) model.  Each stage is a case shell
(outer radius ``d/2``, wall ``case_wall_m``) around a propellant grain with a
central bore, plus its nozzle as a point mass at the aft end; Eq. 17 gives a
solid cylinder's transverse inertia about its own centre,

.. math:: I = \frac{\rho V}{12}\,(3 r^2 + l^2),

and Eq. 18 builds a component from solids and voids:
``I = I_case volume - I_case void + I_propellant volume - I_propellant void + I_nozzle``.

Geometry (an lvctrl reading; the scan gives dimensions, not the stacking):
stages stacked from the base in order, the payload on top of the last stage,
the fairing a thin 6 m shell ending at the payload's top (its mass spread
uniformly over its length).  The propellant grain fills the case's inner radius
with Table 1's initial bore (``grain_diameter_m``) over the length that holds
Table 1's propellant mass (8.29 m of stage 1's 9 m), centred in the stage; as it
burns the bore grows, ``r_b^2 = r_i^2 - m_p / (rho_p pi l_p)``.  Lower and Upper
are the aft and forward halves of the operating stage (the nozzle in Lower).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .massprops import COMPONENTS, check_flight_time, component_masses
from .vehicle import Stage, Vehicle, resolve_vehicle

__all__ = ["cylinder_inertia", "hollow_cylinder_inertia", "LateralProperties", "lateral_properties"]


def cylinder_inertia(density_kg_m3: float, radius_m: float, length_m: float) -> tuple[float, float]:
    """Eq. 17: (mass, transverse inertia about its own centre) of a solid cylinder."""
    volume = np.pi * radius_m**2 * length_m
    return density_kg_m3 * volume, density_kg_m3 * volume / 12.0 * (3 * radius_m**2 + length_m**2)


def hollow_cylinder_inertia(density_kg_m3: float, r_out_m: float, r_in_m: float,
                            length_m: float) -> tuple[float, float]:
    """Eq. 18's solid minus void: (mass, transverse inertia about its centre)."""
    m_o, i_o = cylinder_inertia(density_kg_m3, r_out_m, length_m)
    m_i, i_i = cylinder_inertia(density_kg_m3, r_in_m, length_m)
    return m_o - m_i, i_o - i_i


def _grain_length(st: Stage) -> float:
    r_i = st.diameter_m / 2 - st.case_wall_m
    r_b = st.grain_diameter_m / 2
    return st.propellant_kg / (st.propellant_density_kg_m3 * np.pi * (r_i**2 - r_b**2))


@dataclass(frozen=True)
class _Piece:
    mass: float
    z: float       # centre, m from the base of stage 1
    inertia: float  # about its own centre


def _stage_pieces(st: Stage, z0: float, burned_kg: float, half: str | None) -> list[_Piece]:
    """Case, propellant and nozzle of a stage (or its aft/forward half) at ``z0``."""
    r_o = st.diameter_m / 2
    r_i = r_o - st.case_wall_m
    length = st.length_m
    l_p = _grain_length(st)
    m_p = max(st.propellant_kg - burned_kg, 0.0)
    r_b2 = max(r_i**2 - m_p / (st.propellant_density_kg_m3 * np.pi * l_p), 0.0)
    pieces = []
    # the slab of each cylinder inside [a, b] of the stage's own axis
    spans = {"aft": (0.0, length / 2), "fwd": (length / 2, length), None: (0.0, length)}
    a, b = spans[half]
    seg = b - a
    # case shell over [a, b] (the case density reproduces Table 1's case mass to 0.3 %)
    m_c, i_c = hollow_cylinder_inertia(st.case_density_kg_m3, r_o, r_i, seg)
    pieces.append(_Piece(m_c, z0 + (a + b) / 2, i_c))
    # grain over its own span [g0, g1] intersected with [a, b]
    g0 = (length - l_p) / 2
    lo, hi = max(a, g0), min(b, g0 + l_p)
    if hi > lo and m_p > 0:
        m_g, i_g = hollow_cylinder_inertia(st.propellant_density_kg_m3, r_i, np.sqrt(r_b2), hi - lo)
        pieces.append(_Piece(m_g, z0 + (lo + hi) / 2, i_g))
    if half in (None, "aft"):
        pieces.append(_Piece(st.nozzle_kg, z0, 0.0))
    return pieces


def _combine(pieces: list[_Piece]) -> tuple[float, float, float]:
    """(mass, centre z, inertia about that centre) of several pieces (parallel axes)."""
    m = sum(p.mass for p in pieces)
    if m <= 0:
        return 0.0, 0.0, 0.0
    z = sum(p.mass * p.z for p in pieces) / m
    inertia = sum(p.inertia + p.mass * (p.z - z) ** 2 for p in pieces)
    return m, z, inertia


@dataclass(frozen=True)
class LateralProperties:
    """Geometric masses, centres and pitch inertias of the five components at one instant.

    ``cm_m`` are measured from the base of stage 1; ``inertia_kg_m2`` about each
    component's own centre; ``inertia_about_vehicle_cm_kg_m2`` about the
    vehicle CM (parallel axes), the ``I_i`` of Eq. 13.
    """

    t_s: float
    mass_kg: np.ndarray
    cm_m: np.ndarray
    inertia_kg_m2: np.ndarray
    vehicle_cm_m: float
    #: heights (m from the base of stage 1) of the joints Lower-Upper (middle of the
    #: operating stage), Upper-Inert (its top), Inert-Payload (the interface ring)
    #: and the sub-component's bracket hinge
    joint_m: np.ndarray = None
    #: nozzle exit of the operating stage (its base): where motor noise and gusts act
    nozzle_m: float = 0.0
    #: top of the payload
    payload_top_m: float = 0.0
    #: radius of the operating stage and of the payload interface ring
    stage_radius_m: float = 0.0
    interface_radius_m: float = 0.0

    @property
    def inertia_about_vehicle_cm_kg_m2(self) -> np.ndarray:
        return self.inertia_kg_m2 + self.mass_kg * (self.cm_m - self.vehicle_cm_m) ** 2

    @property
    def vehicle_inertia_kg_m2(self) -> float:
        """I_V: the whole vehicle about its CM."""
        return float(self.inertia_about_vehicle_cm_kg_m2.sum())


def lateral_properties(t: float, vehicle: Vehicle | str | None = None) -> LateralProperties:
    """Component pitch inertias at flight time ``t`` (s); see the module notes."""
    veh = resolve_vehicle(vehicle)
    t = float(check_flight_time("t", t, veh))
    cm = component_masses(t, veh)
    s_op = int(cm.stage_index)
    z = np.concatenate([[0.0], np.cumsum([st.length_m for st in veh.stages])])
    parts = {c: [] for c in COMPONENTS}
    for i, st in enumerate(veh.stages):
        if i < s_op:
            continue  # already dropped
        burned = st.mass_flow_kg_s * np.clip(t - st.ignition_s, 0.0, st.burn_time_s)
        if i == s_op:
            parts["lower"] += _stage_pieces(st, z[i], burned, "aft")
            parts["upper"] += _stage_pieces(st, z[i], burned, "fwd")
        else:
            parts["inert"] += _stage_pieces(st, z[i], burned, None)
    top_stage = z[-1]
    pay = veh.payload
    p_len = pay.length_m
    m_pay = pay.component_kg
    r_p = pay.diameter_m / 2
    parts["payload"].append(_Piece(m_pay, top_stage + p_len / 2, m_pay * (3 * r_p**2 + p_len**2) / 12))
    parts["sub"].append(_Piece(pay.sub_mass_kg, top_stage + p_len / 2, 0.0))
    if t < veh.fairing.jettison_s:
        f = veh.fairing
        top = top_stage + p_len
        r = f.diameter_m / 2
        # thin shell: I = m (r^2/2 + l^2/12) about its centre
        parts["inert"].append(_Piece(f.mass_kg, top - f.length_m / 2,
                                     f.mass_kg * (r**2 / 2 + f.length_m**2 / 12)))
    if s_op == len(veh.stages) - 1:
        # a thin disc of the stage's diameter: m r^2 / 4 = 10.6 kg m^2 for 100 kg,
        # which is Table 3's "constant inert inertia" of the fourth configuration
        m_f = veh.structure.final_stage_inert_kg
        r_f = veh.stages[-1].diameter_m / 2
        parts["inert"].append(_Piece(m_f, top_stage, m_f * r_f**2 / 4))
    combined = [_combine(parts[c]) for c in COMPONENTS]
    mass = np.array([c[0] for c in combined])
    centre = np.array([c[1] for c in combined])
    inertia = np.array([c[2] for c in combined])
    z_cm = float((mass * centre).sum() / mass.sum())
    op = veh.stages[s_op]
    joints = np.array([z[s_op] + op.length_m / 2, z[s_op] + op.length_m, top_stage,
                       centre[4] - veh.lateral.sub_arm_m])
    return LateralProperties(t_s=t, mass_kg=mass, cm_m=centre, inertia_kg_m2=inertia,
                             vehicle_cm_m=z_cm, joint_m=joints, nozzle_m=float(z[s_op]),
                             payload_top_m=top_stage + p_len,
                             stage_radius_m=op.diameter_m / 2, interface_radius_m=r_p)
