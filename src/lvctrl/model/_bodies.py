r"""The rocking bodies' geometry and kinematics at stacked instants (:mod:`lvctrl.model._rocking`
gives their topology): masses, centres, pitch inertias and hinge heights from a vehicle's
mass properties, the lateral displacement of a point on a body per rotation, and the inertia
matrices of the hinged bodies (lumped, or with a payload's planar matrices).

A point at height ``z`` on body ``b`` moves laterally by
:math:`y = y_0 + \sum_j \Theta_j (h_{c(j)} - h_j) + \Theta_b (z - h_b)` along the path to ``b``
(:func:`point_rows`); with the CM fixed, :math:`\sum m_i y_i = 0` eliminates :math:`y_0`
(:func:`ring_matrices`; the derivation is :mod:`lvctrl.model._lateral`'s).

>>> from lvctrl.model._inertia import lateral_properties_many
>>> from lvctrl.model._vehicle import load_vehicle
>>> veh = load_vehicle("ndof")
>>> b = body_arrays(lateral_properties_many([0.0], veh), veh)
>>> [round(float(z), 3) for z in b["reference_m"][0]]  # the first body's centre, then the hinges
[2.346, 4.5, 9.0, 17.9, 17.9, 21.83]
"""

from __future__ import annotations

import numpy as np

from ._inertia import LateralProperties
from ._rocking import RockingLayout
from ._vehicle import Vehicle

__all__ = ["per_stage", "body_arrays", "point_rows", "ring_matrices", "planar_matrices", "mass_table"]


def per_stage(value, stage: np.ndarray) -> np.ndarray:
    """A lateral key's value per stage (a tuple) at each instant's operating stage."""
    return np.asarray(value, dtype=float)[stage]


def body_arrays(props: LateralProperties, vehicle: Vehicle) -> dict:
    """The rocking bodies at stacked instants: ``mass_kg``, ``centre_m``, ``own_kg_m2`` (pitch
    inertia about the centre) and ``reference_m`` (the first body's centre, the others'
    hinges), each (E, N); what the ``[chain]`` gives, or the defaults of
    :mod:`lvctrl.model._rocking` (the thesis's five: ``props`` as they are)."""
    rock = vehicle.rocking
    if rock.five:
        return {"mass_kg": props.mass_kg, "centre_m": props.cm_m, "own_kg_m2": props.inertia_kg_m2,
                "reference_m": np.concatenate([props.cm_m[:, :1], props.joint_m], axis=1)}
    lay = rock.layout
    e, n = props.mass_kg.shape[0], rock.n_bodies
    stage = np.asarray(props.stage_index, dtype=int).reshape(e)
    planar = rock.planar
    pay = vehicle.payload
    mass, centre, own = np.zeros((e, n)), np.zeros((e, n)), np.zeros((e, n))
    for b in range(n):
        g, c = rock.geometry[b], lay.component[b]
        if c >= 0:
            share = lay.shares[stage, b]
            mass[:, b] = share * props.mass_kg[:, c]
            own[:, b] = share * props.inertia_kg_m2[:, c]
            centre[:, b] = props.cm_m[:, c]
        elif planar is not None:  # the payload's matrices carry its inertia (planar_matrices)
            mass[:, b] = planar.mass_kg
            centre[:, b] = props.joint_m[:, 2] + planar.mass[0, 1] / planar.mass[0, 0]
        else:
            mass[:, b] = lay.isolator_mass_kg if vehicle.chain.payload is not None else lay.payload_mass[b, b]
            centre[:, b] = props.cm_m[:, 3]
            own[:, b] = (mass[:, b] * (3 * (pay.diameter_m / 2) ** 2 + pay.length_m ** 2) / 12
                         if lay.nodes[b] == "payload" else 0.0)
        if "station_m" in g:
            centre[:, b] = per_stage(g["station_m"], stage)
        if "pitch_inertia_kg_m2" in g:
            own[:, b] = per_stage(g["pitch_inertia_kg_m2"], stage)
        elif "length_m" in g:
            r, length = per_stage(g["diameter_m"], stage) / 2, per_stage(g["length_m"], stage)
            own[:, b] = mass[:, b] * (3 * r**2 + length**2) / 12
    ref = centre[:, :1].repeat(n, axis=1)
    for b in range(1, n):
        s, a = rock.hinge[b], rock.parent[b]
        j = rock.joints[s]
        ca, cb = lay.component[a], lay.component[b]
        if "station_m" in j:
            ref[:, b] = per_stage(j["station_m"], stage)
        elif lay.kinds[s] == "isolator":
            ref[:, b] = props.joint_m[:, 2]
        elif ca >= 0 and cb >= 0 and ca != cb:
            ref[:, b] = props.joint_m[:, 0] if {ca, cb} == {0, 1} else props.joint_m[:, 1]
        elif lay.kinds[s] == "payload":
            ref[:, b] = centre[:, b] - vehicle.lateral.sub_arm_m
        else:
            ref[:, b] = 0.5 * (centre[:, a] + centre[:, b])
    return {"mass_kg": mass, "centre_m": centre, "own_kg_m2": own, "reference_m": ref}


def point_rows(rock: RockingLayout, b: int, z: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Lateral displacement of height ``z`` on body ``b`` per rotation (y_0 aside), at each
    instant: ``h`` (E, N) the bodies' reference heights (the first body's centre, the others'
    hinges), summed along the path to ``b`` (:mod:`lvctrl.model._rocking`)."""
    rows = np.zeros(h.shape)
    path = rock.path(b)
    if path == list(range(b + 1)):  # a chain (the thesis's five components)
        rows[:, :b] = h[:, 1:b + 1] - h[:, :b]
    else:
        for j, c in zip(path[:-1], path[1:]):
            rows[:, j] = h[:, c] - h[:, j]
    rows[:, b] = z - h[:, b]
    return rows


def ring_matrices(rock: RockingLayout, m: np.ndarray, centre: np.ndarray, own: np.ndarray, h: np.ndarray):
    """Hinged-chain inertia matrices (E, N, N) and the map from rotations to CM-frame
    displacements, on stacked bodies (masses, centres, own inertias, reference heights)."""
    n = m.shape[1]
    a = np.stack([point_rows(rock, i, centre[:, i], h) for i in range(n)], axis=1)
    total = m.sum(axis=1)
    proj = np.eye(n) - np.ones(n)[None, :, None] * m[:, None, :] / total[:, None, None]
    pa = proj @ a
    inertia = np.swapaxes(pa, 1, 2) @ (m[:, :, None] * pa) + own[:, :, None] * np.eye(n)
    corr = np.einsum("ei,eij->ej", m, a) / total[:, None]  # y_0 = -corr . Theta

    def displacement(b: int, z: np.ndarray) -> np.ndarray:
        return point_rows(rock, b, z, h) - corr

    return 0.5 * (inertia + np.swapaxes(inertia, 1, 2)), displacement


def planar_matrices(rock: RockingLayout, m: np.ndarray, centre: np.ndarray, own: np.ndarray, h: np.ndarray):
    r""":func:`ring_matrices` with a payload given by its planar Craig-Bampton matrices
    (:mod:`lvctrl.model._planar`): the full coordinates ``Z = (y_0, Theta, q)``, the payload's
    ``[y_b, theta_b, q] = S Z`` (``y_b`` the ring's lateral motion, ``theta_b`` its rotation),

    .. math:: M_Z = \sum_b m_b a_b a_b^T + J_b e_b e_b^T + S^T M_{cb} S,

    the launch-vehicle bodies' centres ``a_b = (1, rows)``; ``y_0`` is solved from the zero
    linear momentum (``M_Z[0] Z = 0``) as for lumped bodies.  Returns the inertia matrices
    (E, N, N), the displacement of a point on a body, and of a recovered payload point from
    its row over ``[y_b, theta_b, q]``."""
    planar, p, nb = rock.planar, rock.payload, rock.n_bodies
    n = rock.layout.n_nodes
    e = m.shape[0]
    az = np.zeros((e, nb, 1 + n))
    az[:, :, 0] = 1.0
    for i in range(nb):
        az[:, i, 1:nb + 1] = point_rows(rock, i, centre[:, i], h)
    w = m.copy()
    w[:, p] = 0.0  # the payload's mass acts through its own matrices
    s = np.zeros((e, 2 + n - nb, 1 + n))
    s[:, 0, 0] = 1.0
    s[:, 0, 1:nb + 1] = point_rows(rock, p, h[:, p], h)
    s[:, 1, 1 + p] = 1.0
    s[:, 2:, 1 + nb:] = np.eye(n - nb)
    mz = np.einsum("ei,eia,eib->eab", w, az, az) + np.swapaxes(s, 1, 2) @ planar.mass @ s
    j = np.zeros((e, 1 + n))
    j[:, 1:nb + 1] = own
    j[:, 1 + p] = 0.0
    mz = mz + j[:, :, None] * np.eye(1 + n)
    corr = mz[:, 0, 1:] / mz[:, :1, 0]
    inertia = mz[:, 1:, 1:] - mz[:, 1:, 0, None] * corr[:, None, :]

    def displacement(b: int, z: np.ndarray) -> np.ndarray:
        rows = np.zeros((e, n))
        rows[:, :nb] = point_rows(rock, b, z, h)
        return rows - corr

    def recovered(row: np.ndarray) -> np.ndarray:
        rz = np.asarray(row, dtype=float) @ s
        return rz[:, 1:] - rz[:, :1] * corr

    return 0.5 * (inertia + np.swapaxes(inertia, 1, 2)), displacement, recovered


def mass_table(times, veh, *, lateral: bool = False) -> list[str]:
    """The lines ``lvctrl masses`` prints at ``times`` (s): each component's mass (Mass
    Properties block), or with ``lateral`` the pitch inertias about the vehicle's centre of
    mass (Eq. 17-18) or, for an N-DoF ``[chain]``, its rocking bodies; an N-DoF vehicle's
    launch-vehicle masses with its payload's checks.

    Parameters
    ----------
    times : array_like
        The instants, s.
    veh : Vehicle
    lateral : bool
        The lateral properties instead of the masses.

    Returns
    -------
    list of str
    """
    from ._massprops import COMPONENTS, component_masses

    out = []
    if lateral and veh.chain is not None:  # the rocking bodies of an N-DoF [chain]
        from ._inertia import lateral_properties_many

        b = body_arrays(lateral_properties_many(times, veh), veh)
        rock = veh.rocking
        out.append("# rocking bodies (lvctrl.model._rocking): mass, centre and hinge height from the base of stage 1, "
                   "pitch inertia about the centre"
                   + (" (the payload's in its planar matrices)" if rock.planar else ""))
        wb = max(8, *(len(n) for n in rock.bodies))
        out.append(f"{'t_s':>8} {'body':<{wb}} {'mass_kg':>12} {'centre_m':>9} {'hinge_m':>9} {'J_kg_m2':>12}")
        for k, t in enumerate(times):
            for i, name in enumerate(rock.bodies):
                out.append(f"{t:8.2f} {name:<{wb}} {b['mass_kg'][k, i]:12.2f} {b['centre_m'][k, i]:9.3f} "
                           f"{b['reference_m'][k, i]:9.3f} {b['own_kg_m2'][k, i]:12.5g}")
        return out
    if lateral:
        from ._inertia import lateral_properties

        out.append("# pitch inertias about the vehicle CM (Eq. 17-18, parallel axes), kg m^2; "
                   "heights from the base of stage 1, m")
        cols = [f"I_{c}" for c in COMPONENTS] + ["I_V", "z_cm_m", "z_inert_m", "z_payload_m"]
        out.append(f"{'t_s':>8} " + " ".join(f"{c:>12}" for c in cols))
        for t in times:
            lp = lateral_properties(float(t), veh)
            vals = list(lp.inertia_about_vehicle_cm_kg_m2) + [lp.vehicle_inertia_kg_m2]
            out.append(f"{t:8.2f} " + " ".join(f"{v:12.5g}" for v in vals)
                       + f" {lp.vehicle_cm_m:12.4f} {lp.cm_m[2]:12.4f} {lp.cm_m[3]:12.4f}")
        return out
    m = component_masses(times, veh)
    if veh.chain is not None:  # an N-DoF [chain]: its launch-vehicle masses, the payload as a whole
        lay = veh.axial_layout
        lv = [i for i, c in enumerate(lay.component) if c >= 0]
        mass = lay.mass_matrices(m.as_array(), m.stage_index)
        out.append(f"# {veh.name}: the [chain]'s launch-vehicle masses (shares of Lower, Upper, Inert), kg")
        cols = [f"{lay.nodes[i]}_kg" for i in lv] + ["payload_kg", "total_kg"]
        out.append(f"{'t_s':>8} " + " ".join(f"{c:>14}" for c in cols))
        for k, t in enumerate(m.t_s):
            vals = [mass[k, i, i] for i in lv] + [veh.payload.mass_kg, m.total_kg[k]]
            out.append(f"{t:8.2f} " + " ".join(f"{v:14.2f}" for v in vals))
        if veh.chain.payload is not None:
            from ._payload import payload_checks

            pm = veh.chain.payload
            out += payload_checks(pm).report(pm.source, len(pm.names))
        return out
    cols = [f"{c}_kg" for c in COMPONENTS] + ["total_kg"]
    out.append(f"{'t_s':>8} " + " ".join(f"{c:>12}" for c in cols))
    for k, t in enumerate(m.t_s):
        vals = list(m.as_array()[k]) + [m.total_kg[k]]
        out.append(f"{t:8.2f} " + " ".join(f"{v:12.2f}" for v in vals))
    return out
