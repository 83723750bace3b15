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

>>> round(lateral_properties(0.0).vehicle_cm_m, 2)  # the vehicle CM above the base at lift-off, m
7.54
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._kept import KeptByIdentity
from ._massprops import COMPONENTS, check_flight_time, component_masses
from ._vehicle import Stage, Vehicle, resolve_vehicle

__all__ = ["cylinder_inertia", "hollow_cylinder_inertia", "LateralProperties", "lateral_properties",
           "kept_lateral_properties",
           "lateral_properties_many"]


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


def _stage_pieces(st: Stage, z0: float, burned_kg: np.ndarray, half: str | None) -> list[tuple]:
    """Case, propellant and nozzle of a stage (or its aft/forward half) at ``z0``:
    ``(mass, centre z, inertia about its centre)`` each, arrays over the instants of
    ``burned_kg`` (the burned propellant).  A burned-out grain is a piece of zero mass and
    inertia, which adds exactly nothing to :func:`_combine`."""
    r_o = st.diameter_m / 2
    r_i = r_o - st.case_wall_m
    length = st.length_m
    l_p = _grain_length(st)
    m_p = np.maximum(st.propellant_kg - burned_kg, 0.0)
    r_b2 = np.maximum(r_i**2 - m_p / (st.propellant_density_kg_m3 * np.pi * l_p), 0.0)
    zero = np.zeros_like(m_p)
    pieces = []
    # the slab of each cylinder inside [a, b] of the stage's own axis
    spans = {"aft": (0.0, length / 2), "fwd": (length / 2, length), None: (0.0, length)}
    a, b = spans[half]
    seg = b - a
    # case shell over [a, b] (the case density reproduces Table 1's case mass to 0.3 %)
    m_c, i_c = hollow_cylinder_inertia(st.case_density_kg_m3, r_o, r_i, seg)
    pieces.append((zero + m_c, z0 + (a + b) / 2, zero + i_c))
    # grain over its own span [g0, g1] intersected with [a, b]
    g0 = (length - l_p) / 2
    lo, hi = max(a, g0), min(b, g0 + l_p)
    if hi > lo:
        m_g, i_g = hollow_cylinder_inertia(st.propellant_density_kg_m3, r_i, np.sqrt(r_b2), hi - lo)
        left = m_p > 0
        pieces.append((np.where(left, m_g, 0.0), z0 + (lo + hi) / 2, np.where(left, i_g, 0.0)))
    if half in (None, "aft"):
        pieces.append((zero + st.nozzle_kg, z0, zero))
    return pieces


def _combine(pieces: list[tuple], shape: tuple) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(mass, centre z, inertia about that centre) of several pieces (parallel axes);
    zeros where there is no mass."""
    m = sum((p[0] for p in pieces), np.zeros(shape))
    has = m > 0
    safe = np.where(has, m, 1.0)
    z = sum((p[0] * p[1] for p in pieces), np.zeros(shape)) / safe
    inertia = sum((p[2] + p[0] * (p[1] - z) ** 2 for p in pieces), np.zeros(shape))
    return m, np.where(has, z, 0.0), np.where(has, inertia, 0.0)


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
    #: the operating stage (index into the vehicle's stages)
    stage_index: int = 0

    @property
    def inertia_about_vehicle_cm_kg_m2(self) -> np.ndarray:
        return self.inertia_kg_m2 + self.mass_kg * (self.cm_m - np.asarray(self.vehicle_cm_m)[..., None]) ** 2

    @property
    def vehicle_inertia_kg_m2(self) -> float | np.ndarray:
        """I_V: the whole vehicle about its CM (per instant for a stack)."""
        total = self.inertia_about_vehicle_cm_kg_m2.sum(axis=-1)
        return float(total) if np.ndim(total) == 0 else total

    def at(self, i: int) -> "LateralProperties":
        """Instant ``i`` of a stack (:func:`lateral_properties_many`), with float fields."""
        return LateralProperties(
            t_s=float(self.t_s[i]), mass_kg=self.mass_kg[i], cm_m=self.cm_m[i],
            inertia_kg_m2=self.inertia_kg_m2[i], vehicle_cm_m=float(self.vehicle_cm_m[i]),
            joint_m=self.joint_m[i], nozzle_m=float(self.nozzle_m[i]),
            payload_top_m=float(self.payload_top_m[i]), stage_radius_m=float(self.stage_radius_m[i]),
            interface_radius_m=float(self.interface_radius_m[i]), stage_index=int(self.stage_index[i]))


def lateral_properties(t: float, vehicle: Vehicle | str | None = None) -> LateralProperties:
    """Component pitch inertias at flight time ``t`` (s); see the module notes.

    Parameters
    ----------
    t : float
        Flight time, s, inside the flight.
    vehicle : Vehicle, str or path, optional
        The vehicle (default the thesis vehicle).

    Returns
    -------
    LateralProperties
        The components' masses, centres and pitch inertias at ``t``.
    """
    veh = resolve_vehicle(vehicle)
    t = float(check_flight_time("t", t, veh))
    return lateral_properties_many([t], veh).at(0)


def lateral_properties_many(times, vehicle: Vehicle | str | None = None) -> LateralProperties:
    """:func:`lateral_properties` at each of ``times`` (s) at once: a
    :class:`LateralProperties` whose fields carry a leading axis, the instants (``t_s``,
    ``vehicle_cm_m``, ``nozzle_m``, ... shape (E,); ``mass_kg``, ... (E, 5); ``joint_m``
    (E, 4)).  Instants of the same operating stage and fairing state are computed together;
    :meth:`LateralProperties.at` takes one instant out.
    """
    veh = resolve_vehicle(vehicle)
    t = np.atleast_1d(check_flight_time("times", times, veh)).astype(float).ravel()
    e = t.size
    s_all = np.asarray(component_masses(t, veh).stage_index, dtype=int).reshape(e)
    fair_all = t < veh.fairing.jettison_s
    z = np.concatenate([[0.0], np.cumsum([st.length_m for st in veh.stages])])
    top_stage = z[-1]
    pay = veh.payload
    p_len = pay.length_m
    m_pay = pay.component_kg
    r_p = pay.diameter_m / 2
    mass, centre, inertia = np.zeros((e, 5)), np.zeros((e, 5)), np.zeros((e, 5))
    for s_op, fair in sorted(set(zip(s_all.tolist(), fair_all.tolist()))):
        sel = (s_all == s_op) & (fair_all == fair)
        ts = t[sel]
        zero = np.zeros(ts.size)
        parts = {c: [] for c in COMPONENTS}
        for i, st in enumerate(veh.stages):
            if i < s_op:
                continue  # already dropped
            burned = st.mass_flow_kg_s * np.clip(ts - st.ignition_s, 0.0, st.burn_time_s)
            if i == s_op:
                parts["lower"] += _stage_pieces(st, z[i], burned, "aft")
                parts["upper"] += _stage_pieces(st, z[i], burned, "fwd")
            else:
                parts["inert"] += _stage_pieces(st, z[i], burned, None)
        parts["payload"].append((zero + m_pay, top_stage + p_len / 2,
                                 zero + m_pay * (3 * r_p**2 + p_len**2) / 12))
        parts["sub"].append((zero + pay.sub_mass_kg, top_stage + p_len / 2, zero))
        if fair:
            f = veh.fairing
            r = f.diameter_m / 2
            # thin shell: I = m (r^2/2 + l^2/12) about its centre
            parts["inert"].append((zero + f.mass_kg, top_stage + p_len - f.length_m / 2,
                                   zero + f.mass_kg * (r**2 / 2 + f.length_m**2 / 12)))
        if s_op == len(veh.stages) - 1:
            # a thin disc of the stage's diameter: m r^2 / 4 = 10.6 kg m^2 for 100 kg,
            # which is Table 3's "constant inert inertia" of the fourth configuration
            m_f = veh.structure.final_stage_inert_kg
            r_f = veh.stages[-1].diameter_m / 2
            parts["inert"].append((zero + m_f, top_stage, zero + m_f * r_f**2 / 4))
        for j, c in enumerate(COMPONENTS):
            mass[sel, j], centre[sel, j], inertia[sel, j] = _combine(parts[c], ts.shape)
    z_cm = (mass * centre).sum(axis=1) / mass.sum(axis=1)
    op_len = np.array([st.length_m for st in veh.stages])[s_all]
    op_radius = np.array([st.diameter_m / 2 for st in veh.stages])[s_all]
    joints = np.column_stack([z[s_all] + op_len / 2, z[s_all] + op_len, np.full(e, top_stage),
                              centre[:, 4] - veh.lateral.sub_arm_m])
    return LateralProperties(t_s=t, mass_kg=mass, cm_m=centre, inertia_kg_m2=inertia,
                             vehicle_cm_m=z_cm, joint_m=joints, nozzle_m=z[s_all],
                             payload_top_m=np.full(e, top_stage + p_len),
                             stage_radius_m=op_radius, interface_radius_m=np.full(e, r_p), stage_index=s_all)


#: :func:`kept_lateral_properties`' stacks: by vehicle (its identity) and the instants' bytes
LATERAL_STACKS = KeptByIdentity(16)


def kept_lateral_properties(times, vehicle: Vehicle) -> LateralProperties:
    """:func:`lateral_properties_many` of ``vehicle`` at ``times``, kept for the session (its
    arrays read-only; the 16 latest): they do not depend on the isolator, and a search asks
    them at the same instants for every candidate (the isolator floor's modes, the lateral
    loop's block edges: 2.4 ms a candidate of a tune with the isolator free)."""
    t = np.ascontiguousarray(times, dtype=float)
    key = t.tobytes()  # lateral_properties_many ravels the instants: their values are the key
    kept = LATERAL_STACKS.get(vehicle, key)
    if kept is None:
        kept = lateral_properties_many(t, vehicle)
        for value in vars(kept).values():
            if isinstance(value, np.ndarray):
                value.setflags(write=False)
        LATERAL_STACKS.put(vehicle, key, kept)
    return kept


def clear_module_caches() -> None:
    """Forget the kept stacks (what :func:`lvctrl._caches.clear_caches` calls here)."""
    LATERAL_STACKS.clear()
