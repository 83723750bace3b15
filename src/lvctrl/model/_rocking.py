r"""The rocking bodies of any vehicle: the lateral model's topology and geometry.

The lateral model (:mod:`lvctrl.model._lateral`) treats the vehicle as rigid bodies hinged
at their joints, each pitching by :math:`\Theta_b`, joined by rotational springs.  For the
thesis's five components the bodies are Lower, Upper, Inert, Payload and the
sub-component, their geometry from :mod:`lvctrl.model._inertia`.  For an N-DoF ``[chain]``
the bodies are its launch-vehicle masses and its lumped payload masses (a payload given
by its own axial matrices is one rigid body, ``payload``), joined by the chain's springs,
which form a tree (:func:`lvctrl.model._structure.layout_from_spec` checks it): the body
joined to the first mass through spring ``s`` is hinged at ``s``'s station.

A point at height ``z`` on body ``b`` moves laterally by
:math:`y = y_0 + \sum_{j} \Theta_j (h_{c(j)} - h_j) + \Theta_b (z - h_b)`, the sum over the
bodies ``j`` on the path from the first body to ``b`` (``c(j)`` the next one on it, ``h_j``
the hinge of ``j``; the first body's reference is its own centre): with the bodies in one
chain it is the five-component formula of :mod:`lvctrl.model._lateral`.

Each entry may give its geometry (m from the base of stage 1; each key one number or one per
stage, as ``share``):

* ``[[chain.masses]]``: ``station_m`` (the centre), ``pitch_inertia_kg_m2`` (about the
  centre), or ``length_m`` and ``diameter_m`` (a solid cylinder of the mass's mass,
  Eq. 17: :math:`m (3 r^2 + l^2) / 12`);
* ``[[chain.springs]]``: ``station_m`` (the joint), ``radius_m`` (the ring whose axial
  springs give the rotational one, :math:`r^2 k / 2`), or ``rotational_stiffness_n_m_rad``
  with ``rotational_damping_n_m_s_rad``;
* ``[chain] fairing_at``: the mass the payload-top clearance is measured from (default the
  isolator's lower mass, the thesis's Inert).

What is not given is a split of the component the mass takes a share of: the component's
centre and its share of the component's inertia (so a component split into several masses
keeps its mass, centre and inertia); a joint between two components at their joint of
:class:`~lvctrl.model._inertia.LateralProperties`, within one component half-way between
the two centres, the isolator at the interface ring; structure rings of the operating
stage's radius; a payload mass called ``payload`` the ``[payload]`` cylinder, another one a
point mass at the payload's centre hinged ``[lateral] sub_arm_m`` below it, rocking at
its axial spring's frequency as the thesis's sub-component does.  :attr:`RockingLayout.defaults`
says which defaults were taken.

>>> from lvctrl.model._vehicle import load_vehicle
>>> r = load_vehicle("ndof").rocking
>>> r.bodies, r.parent  # the fairing hinged to inert_low beside inert_high
(('lower', 'upper', 'inert_low', 'inert_high', 'fairing', 'payload'), (-1, 0, 1, 2, 2, 3))
>>> r.planar.points
('interface', 'deck', 'top')
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import FileFormatError
from ._planar import LateralPayload, lateral_payload_table
from ._structure import LATERAL_MASS_KEYS, LATERAL_SPRING_KEYS, LV_COMPONENTS, AxialLayout, ChainSpec

__all__ = ["RockingLayout", "rocking_from_chain", "five_component_rocking"]


@dataclass(frozen=True, eq=False)
class RockingLayout:
    """The rocking model's bodies and springs (see the module notes).

    Attributes
    ----------
    layout : AxialLayout
        The bodies as coordinates (all physical, ``rigid = 1``): springs, kinds, incidence,
        the coordinate the angular-momentum constraint removes, the mode labels.
    parent, hinge : tuple of int
        Each body's parent and the spring joining them (-1 for the first body).
    payload, fairing : int
        The body on the isolator ring, and the body the payload-top clearance is measured from.
    geometry : tuple of dict
        Per body the lateral keys given (``station_m`` a tuple per stage).
    joints : tuple of dict
        Per spring the lateral keys given.
    freq_hz, damping_ratio : tuple of float
        Per spring: the rocking frequency and damping of a payload spring on a fixed parent
        (NaN for the others).
    defaults : tuple of str
        The defaults taken, one line each.
    five : bool
        The thesis's five components (geometry straight from
        :class:`~lvctrl.model._inertia.LateralProperties`).
    planar : LateralPayload or None
        The payload's own planar matrices (:mod:`lvctrl.model._planar`): its fixed-interface
        modal coordinates follow the bodies in ``layout`` (``rigid = 0`` there).
    """

    layout: AxialLayout
    parent: tuple
    hinge: tuple
    payload: int
    fairing: int
    geometry: tuple
    joints: tuple
    freq_hz: tuple
    damping_ratio: tuple
    defaults: tuple = ()
    five: bool = False
    planar: LateralPayload | None = None

    @property
    def n_bodies(self) -> int:
        return len(self.parent)

    @property
    def n_modal(self) -> int:
        """A planar payload's modal coordinates (and spring rows): the layout's last ones."""
        return 0 if self.planar is None else self.planar.n_modal

    @property
    def bodies(self) -> tuple:
        return self.layout.nodes[:self.n_bodies]

    @property
    def points(self) -> tuple:
        """Where the lateral displacement is an output: the bodies' centres, then a planar
        payload's recovered points."""
        return self.bodies + (self.planar.points if self.planar is not None else ())

    def _coordinates(self, kept: bool) -> tuple:
        idx = self.layout.kept if kept else range(self.layout.n_nodes)
        pos = [f"theta_{self.layout.nodes[i]}_rad" if i < self.n_bodies else f"q_{self.layout.nodes[i]}"
               for i in idx]
        vel = [f"omega_{self.layout.nodes[i]}_rad_s" if i < self.n_bodies else f"dq_{self.layout.nodes[i]}_s"
               for i in idx]
        return tuple(pos) + tuple(vel)

    @property
    def state_names(self) -> tuple:
        """The lateral plant's states: the kept rotations (and a planar payload's modal
        coordinates ``q_<name>``) and their rates."""
        return self._coordinates(kept=True)

    @property
    def output_names(self) -> tuple:
        """The lateral plant's outputs (:data:`lvctrl.model._lateral.LATERAL_OUTPUTS` on the
        thesis's five components)."""
        p = self.points
        return (self._coordinates(kept=False) + tuple(f"y_{c}_m" for c in p) + tuple(f"ay_{c}_m_s2" for c in p)
                + ("ay_payload_g", "rocking_rad", "rocking_rate_rad_s", "payload_top_m", "payload_top_abs_m"))

    def path(self, b: int) -> list:
        """The bodies from the first one to ``b``, in order."""
        out = [b]
        while self.parent[out[-1]] >= 0:
            out.append(self.parent[out[-1]])
        return out[::-1]


def _tree(layout: AxialLayout) -> tuple[tuple, tuple]:
    """(parent, hinge spring) of each coordinate of a tree layout, from coordinate 0."""
    n = layout.n_nodes
    parent, hinge = [-2] * n, [-1] * n
    parent[0] = -1
    todo = [0]
    g = layout.incidence
    while todo:
        a = todo.pop(0)
        for s in np.flatnonzero(g[:, a]):
            b = int(np.flatnonzero((g[s] != 0) & (np.arange(n) != a))[0])
            if parent[b] == -2:
                parent[b], hinge[b] = a, int(s)
                todo.append(b)
    return tuple(parent), tuple(hinge)


def five_component_rocking(layout: AxialLayout, sub_freq_hz: float, sub_damping_ratio: float) -> RockingLayout:
    """The thesis's five bodies (Lower, Upper, Inert, Payload, sub-component) in one chain."""
    parent, hinge = _tree(layout)
    n = layout.n_nodes
    return RockingLayout(layout=layout, parent=parent, hinge=hinge, payload=3, fairing=2,
                         geometry=({},) * n, joints=({},) * (n - 1),
                         freq_hz=(math.nan, math.nan, math.nan, sub_freq_hz),
                         damping_ratio=(math.nan, math.nan, math.nan, sub_damping_ratio), five=True)


def _value(v, where: str, source: str, n_stages: int, *, positive: bool) -> tuple:
    """One finite number (> 0 where asked, else >= 0) or one per stage: a tuple per stage."""
    vals = v if isinstance(v, list) else [v]
    if isinstance(v, list) and len(v) != n_stages:
        raise FileFormatError(source, where, f"got {len(v)} values; allowed: one number, or one per "
                              f"stage ({n_stages})")
    out = []
    for x in vals:
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(float(x)) \
                or (positive and x <= 0) or (not positive and x < 0):
            raise FileFormatError(source, where, f"got {x!r}; allowed: a finite number "
                                  + ("> 0" if positive else ">= 0") + " (or one per stage)")
        out.append(float(x))
    return tuple(out) * (n_stages if len(out) == 1 else 1)


def _entries(raw: list, keys: tuple, positive: set, what: str, source: str, n_stages: int) -> list:
    """Each entry's lateral keys, a tuple per stage each (:func:`_value`)."""
    return [{k: _value(t[k], f"[chain.{what}][{i}] {k}", source, n_stages, positive=k in positive)
             for k in keys if k in t} for i, t in enumerate(raw)]


def rocking_from_chain(spec: ChainSpec, raw: dict, *, n_stages: int, source: str, payload,
                       base_dir: Path | None = None) -> RockingLayout:
    """Check a ``[chain]`` section's lateral keys (``raw``, the parsed table; ``payload`` the
    vehicle's ``[payload]``, ``base_dir`` where a ``[chain.payload_lateral] file`` is) and build
    its :class:`RockingLayout` on the checked ``spec``.

    Raises
    ------
    FileFormatError
        Naming the file and the entry: a station that is not a number per stage, an inertia
        or a length <= 0, a cylinder given without its diameter, a rotation without inertia
        (a point mass hinged at its own centre), a rotational damping without its stiffness.
    """
    lay = spec.layout
    masses = _entries(raw.get("masses", []), LATERAL_MASS_KEYS, {"pitch_inertia_kg_m2", "length_m", "diameter_m"},
                      "masses", source, n_stages)
    springs = _entries(raw.get("springs", []), LATERAL_SPRING_KEYS, {"radius_m", "rotational_stiffness_n_m_rad"},
                       "springs", source, n_stages)
    _check_entries(masses, springs, source)
    planar = None
    if raw.get("payload_lateral") is not None:
        planar = lateral_payload_table(raw["payload_lateral"], source=source, base_dir=base_dir,
                                       payload_kg=payload.mass_kg, payload_length_m=payload.length_m)
    n_lv = int(np.sum(lay.component >= 0))
    if spec.payload is None and planar is None:
        body_lay, spring_of = lay, list(range(len(spec.springs)))
    else:  # the payload's own matrices: laterally one body called payload (and its planar modes)
        body_lay, spring_of = _one_payload_body(lay, len(spec.springs), n_lv)
    parent, hinge = _tree(body_lay)
    # each body's entry by name (a payload collapsed to one body takes the mass called payload's)
    by_name = {m.name: g for m, g in zip(spec.masses, masses)}
    geometry = [by_name.get(name, {}) for name in body_lay.nodes]
    joints = [springs[s] if s < len(springs) else {} for s in spring_of]
    freq, zeta = _payload_rocking(body_lay, spring_of, spec)
    fairing = _fairing_body(raw.get("fairing_at"), body_lay, source)
    _check_rotations(body_lay, geometry, joints, hinge, source)
    defaults = _defaults(body_lay, geometry, joints, parent, hinge, spec)
    if planar is not None:
        clash = sorted(set(planar.points + planar.modal) & set(body_lay.nodes))
        if clash:
            raise FileFormatError(source, "[chain.payload_lateral]", f"{clash[0]!r} is also a [[chain.masses]] "
                                  "name; allowed: unique names")
        body_lay, joints, freq, zeta = _with_planar(body_lay, planar, joints, freq, zeta)
    return RockingLayout(layout=body_lay, parent=parent, hinge=hinge,
                         payload=body_lay.isolator_nodes[1], fairing=fairing, geometry=tuple(geometry),
                         joints=tuple(joints), freq_hz=tuple(freq), damping_ratio=tuple(zeta),
                         defaults=tuple(defaults), planar=planar)



def _check_entries(masses: list, springs: list, source: str) -> None:
    """The lateral keys' combinations: a cylinder needs both its numbers, an inertia or a
    cylinder, a rotational damping its stiffness, a ring radius or a rotational stiffness."""
    for i, g in enumerate(masses):
        w = f"[chain.masses][{i}]"
        if ("length_m" in g) != ("diameter_m" in g):
            raise FileFormatError(source, w, "length_m and diameter_m go together (a solid cylinder); "
                                  "allowed: both, or pitch_inertia_kg_m2")
        if "pitch_inertia_kg_m2" in g and "length_m" in g:
            raise FileFormatError(source, w, "give pitch_inertia_kg_m2 or length_m and diameter_m, not both")
    for i, g in enumerate(springs):
        if "rotational_damping_n_m_s_rad" in g and "rotational_stiffness_n_m_rad" not in g:
            raise FileFormatError(source, f"[chain.springs][{i}]", "rotational_damping_n_m_s_rad needs "
                                  "rotational_stiffness_n_m_rad")
        if "rotational_stiffness_n_m_rad" in g and "radius_m" in g:
            raise FileFormatError(source, f"[chain.springs][{i}]", "give radius_m or "
                                  "rotational_stiffness_n_m_rad, not both")


def _one_payload_body(lay: AxialLayout, n_springs: int, n_lv: int) -> tuple[AxialLayout, list]:
    """The layout with the payload's coordinates one body called ``payload`` (a payload given by
    its own matrices), and the chain springs kept (those between two different bodies)."""
    n = n_lv + 1
    keep, ends = [], []
    for s in range(n_springs):
        row = lay.incidence[s]
        a, b = (min(int(np.flatnonzero(row < 0)[0]), n_lv), min(int(np.flatnonzero(row > 0)[0]), n_lv))
        if a != b:
            keep.append(s)
            ends.append((a, b))
    g = np.zeros((len(keep), n))
    for j, (a, b) in enumerate(ends):
        g[j, a], g[j, b] = -1.0, 1.0
    names = tuple(lay.nodes[:n_lv]) + ("payload",)
    body_lay = replace(
        lay, nodes=names, component=lay.component[:n], shares=lay.shares[:, :n], payload_mass=np.zeros((n, n)),
        rigid=np.ones(n), springs=tuple(lay.springs[s] for s in keep), kinds=tuple(lay.kinds[s] for s in keep),
        incidence=g, stiffness_n_m=lay.stiffness_n_m[keep], damping_n_s_m=lay.damping_n_s_m[keep],
        isolator_nodes=(lay.isolator_nodes[0], n_lv), points=names, recovery=np.eye(n))
    return body_lay, keep


def _payload_rocking(lay: AxialLayout, spring_of: list, spec: ChainSpec) -> tuple[list, list]:
    """Per kept spring the rocking frequency and damping ratio a payload spring gives its upper
    body (its ``freq_hz``, or its axial stiffness on that body's mass); NaN for the others."""
    freq, zeta = [], []
    for j, s in enumerate(spring_of):
        spec_s = spec.springs[s]
        if lay.kinds[j] != "payload":
            freq.append(math.nan)
            zeta.append(math.nan)
            continue
        child = int(np.flatnonzero(lay.incidence[j] > 0)[0])
        m_c = lay.payload_mass[child, child]
        if math.isfinite(spec_s.freq_hz):
            freq.append(spec_s.freq_hz)
            zeta.append(spec_s.damping_ratio)
        else:
            w = math.sqrt(spec_s.stiffness_n_m / m_c)
            freq.append(w / (2 * math.pi))
            zeta.append(spec_s.damping_n_s_m / (2 * m_c * w))
    return freq, zeta


def _check_rotations(lay: AxialLayout, geometry: list, joints: list, hinge: tuple, source: str) -> None:
    """Refuse a rotation without inertia: a payload point mass (no ``pitch_inertia_kg_m2``, no
    cylinder) whose file puts its centre and its hinge at the same station (in some stage).
    Every other body has an inertia of its own or sits away from its hinge."""
    for b, name in enumerate(lay.nodes):
        g, s = geometry[b], hinge[b]
        if lay.component[b] >= 0 or name == "payload" or s < 0 or "pitch_inertia_kg_m2" in g or "length_m" in g:
            continue
        if "station_m" in g and "station_m" in joints[s] and any(
                abs(a - h) <= 1e-12 * max(1.0, abs(a)) for a, h in zip(g["station_m"], joints[s]["station_m"])):
            raise FileFormatError(source, f"[chain.masses][{b}]", f"{name!r} is a point mass hinged at its own "
                                  "centre: its rotation has no inertia; allowed: pitch_inertia_kg_m2 > 0, length_m "
                                  "and diameter_m, or its spring's station_m away from its own")


def _fairing_body(fairing_at, lay: AxialLayout, source: str) -> int:
    """The body the payload-top clearance is measured from: ``[chain] fairing_at`` (a
    launch-vehicle mass), default the isolator's lower one."""
    if fairing_at is None:
        return lay.isolator_nodes[0]
    elif fairing_at in lay.nodes and lay.component[lay.nodes.index(fairing_at)] >= 0:
        return lay.nodes.index(fairing_at)
    else:
        lv = [c for c, k in zip(lay.nodes, lay.component) if k >= 0]
        raise FileFormatError(source, "[chain] fairing_at", f"got {fairing_at!r}; allowed: a launch-vehicle "
                              f"mass ({', '.join(lv)})")


def _with_planar(lay: AxialLayout, planar: LateralPayload, joints: list, freq: list, zeta: list):
    """The bodies' layout extended by a planar payload's modal coordinates (``rigid = 0``) and
    its fixed-interface modes as spring rows over them (their constant values in the layout's
    ``stiffness_n_m``, ``damping_n_s_m``; no lateral keys)."""
    nb, nq = lay.n_nodes, planar.n_modal
    n = nb + nq
    g = np.zeros((len(lay.springs) + nq, n))
    g[:len(lay.springs), :nb] = lay.incidence
    g[len(lay.springs):, nb:] = planar.rows
    out = replace(
        lay, nodes=lay.nodes + planar.modal, component=np.concatenate([lay.component, -np.ones(nq, dtype=int)]),
        shares=np.concatenate([lay.shares, np.zeros((lay.shares.shape[0], nq))], axis=1),
        payload_mass=np.zeros((n, n)), rigid=np.concatenate([np.ones(nb), np.zeros(nq)]),
        springs=lay.springs + planar.mode_names, kinds=lay.kinds + ("payload",) * nq, incidence=g,
        stiffness_n_m=np.concatenate([lay.stiffness_n_m, planar.stiffness]),
        damping_n_s_m=np.concatenate([lay.damping_n_s_m, planar.damping]),
        points=lay.nodes + planar.modal, recovery=np.eye(n))
    return out, list(joints) + [{}] * nq, list(freq) + [math.nan] * nq, list(zeta) + [math.nan] * nq


def _defaults(lay: AxialLayout, geometry, joints, parent, hinge, spec: ChainSpec) -> list:
    """One line per default taken (the module notes)."""
    out = []
    for b, name in enumerate(lay.nodes):
        g = geometry[b]
        comp = lay.component[b]
        where = LV_COMPONENTS[comp] if comp >= 0 else "the payload"
        if "station_m" not in g:
            out.append(f"{name}: centre at {where}'s" + ("" if comp >= 0 or name == "payload" else " centre"))
        if "pitch_inertia_kg_m2" not in g and "length_m" not in g:
            what = (f"its share of {where}'s inertia" if comp >= 0 else
                    "the [payload] cylinder" if name == "payload" else "none (a point mass)")
            out.append(f"{name}: pitch inertia {what}")
    for b in range(lay.n_nodes):
        s = hinge[b]
        if s < 0:
            continue
        j = joints[s]
        if "station_m" not in j:
            a = parent[b]
            if lay.kinds[s] == "isolator":
                where = "the interface ring"
            elif lay.component[a] >= 0 and lay.component[b] >= 0 and lay.component[a] != lay.component[b]:
                where = f"the {LV_COMPONENTS[lay.component[a]]}-{LV_COMPONENTS[lay.component[b]]} joint"
            elif lay.kinds[s] == "payload":
                where = "[lateral] sub_arm_m below its upper mass's centre"
            else:
                where = "half-way between the two centres"
            out.append(f"spring {lay.springs[s]}: joint at {where}")
        if lay.kinds[s] == "structure" and "radius_m" not in j and "rotational_stiffness_n_m_rad" not in j:
            out.append(f"spring {lay.springs[s]}: a ring of the operating stage's radius")
    return out
