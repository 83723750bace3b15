r"""The axial structure of any vehicle: N lumped masses, springs in series or in parallel, and
a payload from its own mass and stiffness matrices.

The thesis's model (Eq. 9-10) is one chain of five components; its first recommendation
for future work is more degrees of freedom ("the first stage Inert component of this model
is very large and should be broken up").  :class:`AxialLayout` describes any axial model of
the same kind:

* **coordinates** ``x`` (N): launch-vehicle masses, each a fixed ``share`` of one of the
  time-varying components Lower, Upper, Inert of :mod:`lvctrl.model._massprops` (a share per
  operating stage, so a split Inert can follow what it holds stage by stage; the masses of
  the burning stage lose its mass flow in proportion), then the payload's coordinates,
  whose mass matrix is constant (lumped masses, or a full matrix);
* **springs**: rows ``g_s`` of an incidence matrix ``G`` (S x N) with stiffness ``k_s`` and
  damping ``c_s``: ``K = G^T diag(k) G``, ``C = G^T diag(c) G``.  A spring between two
  masses has ``g = e_a - e_b``; a payload given by matrices contributes one row per
  fixed-interface mode (below), so every elastic mode's strain energy splits over named
  springs (:mod:`lvctrl.model._modes` labels the modes by it);
* the **rigid-body vector** ``r`` (``K r = C r = 0``): 1 on every physical translation, 0 on
  a Craig-Bampton modal coordinate;
* **points** (P) whose motion is recorded, ``y = O x`` (the coordinates themselves, and a
  Craig-Bampton payload's recovered physical points).

The CM frame of Eq. 10 generalises to ``(M r)^T x = 0`` (the momentum of the elastic
motion is zero): one coordinate (``eliminate``) is solved from it, ``x = T q``, and the
external forces act through ``\tilde F = (I - M r r^T / m_G) F`` with ``m_G = r^T M r``.
With the thesis's layout (five masses in a chain, ``r = 1``, ``M`` diagonal, Upper
eliminated) every formula reduces to :mod:`lvctrl.model._axial`'s operation for operation.

A payload from its own matrices is :mod:`lvctrl.model._payload`'s.

>>> k, c = isolator_stiffness_damping(30.0, 0.01, 1779.0)  # (2 pi 30)^2 m and 2 zeta (2 pi 30) m
>>> round(k), round(c, 2)
(63208894, 6706.67)
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._validation import FILE_NUMBER_MAX, check_damping_ratio, check_frequency, check_table
from ..errors import FileFormatError
from ._payload import PayloadMatrices, payload_table

__all__ = ["AxialLayout", "ChainSpec", "MassSpec", "SpringSpec", "chain_from_dict",
           "five_component_layout", "layout_from_spec", "reduction",
           "isolator_stiffness_damping", "LV_COMPONENTS", "LATERAL_MASS_KEYS", "LATERAL_SPRING_KEYS"]

#: The time-varying components a launch-vehicle mass takes a share of.
LV_COMPONENTS = ("lower", "upper", "inert")
#: The lateral keys of a ``[[chain.masses]]`` and a ``[[chain.springs]]`` entry (read by
#: :mod:`lvctrl.model._rocking`).
LATERAL_MASS_KEYS = ("station_m", "pitch_inertia_kg_m2", "length_m", "diameter_m")
LATERAL_SPRING_KEYS = ("station_m", "radius_m", "rotational_stiffness_n_m_rad", "rotational_damping_n_m_s_rad")


def isolator_stiffness_damping(
    isolator_hz: float, damping_ratio: float, payload_kg: float
) -> tuple[float, float]:
    """k_IP = (2 pi f)^2 m_P and c_IP = 2 zeta (2 pi f) m_P for the isolator (or any spring
    given by a frequency and damping ratio on the mass it carries)."""
    omega = 2.0 * np.pi * isolator_hz
    return omega**2 * payload_kg, 2.0 * damping_ratio * omega * payload_kg


def reduction(weights: np.ndarray, eliminate: int) -> np.ndarray:
    """T (..., N, N - 1) of the rigid-body reduction ``x = T q``: every coordinate but
    ``eliminate`` kept in order, that one solved from ``weights . x = 0``.  With five
    weights and ``eliminate = 1`` it is :func:`lvctrl.model._chain.reduction_for_weights`."""
    w = np.asarray(weights, dtype=float)
    n = w.shape[-1]
    kept = [i for i in range(n) if i != eliminate]
    t = np.zeros(w.shape[:-1] + (n, n - 1))
    for j, i in enumerate(kept):
        t[..., i, j] = 1.0
    t[..., eliminate, :] = -w[..., kept] / w[..., eliminate:eliminate + 1]
    return t


@dataclass(frozen=True, eq=False)
class AxialLayout:
    """The axial model's topology and constants (see the module docstring).

    Attributes
    ----------
    nodes : tuple of str
        The N coordinates, launch-vehicle masses first.
    component : ndarray (N,) of int
        Index into :data:`LV_COMPONENTS` of each launch-vehicle mass; -1 for a payload
        coordinate.
    shares : ndarray (n_stages, N)
        The share of its component's mass each launch-vehicle mass holds while each stage
        operates (0 for payload coordinates).
    payload_mass : ndarray (N, N)
        The payload's constant mass matrix (zero rows and columns for the launch vehicle).
    rigid : ndarray (N,)
        The rigid-body vector r.
    eliminate : int
        The coordinate the CM constraint removes.
    springs, kinds : tuple of str (S,)
        Spring names and kinds (``"structure"``, ``"isolator"``, ``"payload"``).
    incidence : ndarray (S, N)
    stiffness_n_m, damping_n_s_m : ndarray (S,)
        The constant springs (NaN in the isolator's row: the design sets it).
    isolator_mass_kg : float
        The mass the isolator frequency is defined on, ``k = (2 pi f)^2 m``.
    thrust_node, drag_node, isolator_nodes : int, int, (int, int)
        Where the thrust and motor noise act, where drag and aero noise act, and the
        isolator's lower and upper coordinates (the actuator pushes them apart).
    points : tuple of str
        Recorded points; ``recovery`` (P, N) gives their motion from the coordinates.
    """

    nodes: tuple
    component: np.ndarray
    shares: np.ndarray
    payload_mass: np.ndarray
    rigid: np.ndarray
    eliminate: int
    springs: tuple
    kinds: tuple
    incidence: np.ndarray
    stiffness_n_m: np.ndarray
    damping_n_s_m: np.ndarray
    isolator_mass_kg: float
    thrust_node: int
    drag_node: int
    isolator_nodes: tuple
    points: tuple
    recovery: np.ndarray
    source: str = "<memory>"

    # -- sizes and names ------------------------------------------------------------------
    @property
    def n_nodes(self) -> int:
        return len(self.nodes)

    @property
    def n_states(self) -> int:
        """States of the reduced first-order plant, 2 (N - 1)."""
        return 2 * (len(self.nodes) - 1)

    @property
    def kept(self) -> tuple:
        """The coordinates the reduction keeps (the plant's position states)."""
        return tuple(i for i in range(len(self.nodes)) if i != self.eliminate)

    @property
    def state_names(self) -> tuple:
        names = [self.nodes[i] for i in self.kept]
        return tuple(f"x_{c}_m" for c in names) + tuple(f"v_{c}_m_s" for c in names)

    @property
    def output_names(self) -> tuple:
        """Plant outputs: per point position, velocity, relative acceleration (m/s^2, g),
        then the isolator stroke and the payload accelerometer (m/s^2, g)."""
        p = self.points
        return (tuple(f"x_{c}_m" for c in p) + tuple(f"v_{c}_m_s" for c in p)
                + tuple(f"a_{c}_m_s2" for c in p) + tuple(f"a_{c}_g" for c in p)
                + ("stroke_m", "payload_accel_meas_m_s2", "payload_accel_meas_g"))

    @property
    def mode_labels(self) -> tuple:
        """The elastic modes' labels (:func:`lvctrl.model._modes.modes`): ``lv1 .. lvL`` (as
        many as structure springs), ``isolator``, then each payload spring's name."""
        n_lv = sum(k == "structure" for k in self.kinds)
        return (tuple(f"lv{i + 1}" for i in range(n_lv)) + ("isolator",)
                + tuple(s for s, k in zip(self.springs, self.kinds) if k == "payload"))

    @property
    def isolator_row(self) -> int:
        return self.kinds.index("isolator")

    @property
    def payload_point(self) -> int:
        return self.points.index("payload")

    # -- matrices -------------------------------------------------------------------------
    def mass_matrices(self, component_masses_kg: np.ndarray, stage_index) -> np.ndarray:
        """M (E, N, N) for component masses (E, 5) (:data:`lvctrl.model._massprops.COMPONENTS`
        order) and the operating stage (E,)."""
        cm = np.asarray(component_masses_kg, dtype=float)
        stage = np.asarray(stage_index, dtype=int).reshape(cm.shape[0])
        lv = self.component >= 0
        diag = np.zeros((cm.shape[0], len(self.nodes)))
        diag[:, lv] = cm[:, self.component[lv]] * self.shares[stage][:, lv]
        return diag[:, :, None] * np.eye(len(self.nodes)) + self.payload_mass

    def spring_values(self, isolator_hz: float, damping_ratio: float) -> tuple[np.ndarray, np.ndarray]:
        """(k, c) of every spring with the isolator at ``isolator_hz``, ``damping_ratio``:
        ``k = (2 pi f)^2 m``, ``c = 2 zeta (2 pi f) m`` on :attr:`isolator_mass_kg`."""
        k, c = self.stiffness_n_m.copy(), self.damping_n_s_m.copy()
        k[self.isolator_row], c[self.isolator_row] = isolator_stiffness_damping(
            isolator_hz, damping_ratio, self.isolator_mass_kg)
        return k, c

    def spring_matrix(self, values: np.ndarray) -> np.ndarray:
        """``G^T diag(values) G`` for spring values (S,) or a stack (E, S)."""
        v = np.asarray(values, dtype=float)
        g = self.incidence
        return np.einsum("sa,...s,sb->...ab", g, v, g) if v.ndim > 1 else (g.T * v) @ g

    def placement(self) -> np.ndarray:
        """F (N, 5): where each input of :data:`lvctrl.model._axial.INPUTS` acts (thrust and
        motor noise forward at the thrust node, drag aft and aero noise at the drag node, the
        actuator +1 on the isolator's upper coordinate and -1 on its lower one)."""
        f = np.zeros((len(self.nodes), 5))
        f[self.thrust_node, 0] += 1.0
        f[self.thrust_node, 1] += 1.0
        f[self.drag_node, 2] += -1.0
        f[self.drag_node, 3] += 1.0
        f[self.isolator_nodes[1], 4] += 1.0
        f[self.isolator_nodes[0], 4] += -1.0
        return f

    def weights(self, mass: np.ndarray) -> np.ndarray:
        """``M r``: the CM constraint's weights, (..., N) (row sums when r = 1)."""
        return mass.sum(axis=-1) if self.all_physical else mass @ self.rigid

    def total_mass(self, mass: np.ndarray) -> np.ndarray:
        """``m_G = r^T M r``, kg, (...)."""
        return self.weights_total(self.weights(mass))

    def weights_total(self, w: np.ndarray) -> np.ndarray:
        """``r . w`` of the weights ``w = M r``: the total mass (their sum when r = 1)."""
        return w.sum(axis=-1) if self.all_physical else w @ self.rigid

    @property
    def all_physical(self) -> bool:
        """Every coordinate a physical translation (r = 1; no Craig-Bampton modal ones)."""
        return bool(np.all(self.rigid == 1.0))

    def node_stage_map(self, old_stage: int, new_stage: int, x: np.ndarray) -> np.ndarray:
        """At a separation the new operating stage was the lowest part of Inert: its masses
        (Lower, Upper) start where the lowest Inert mass was.  ``x`` full coordinates."""
        if new_stage != old_stage:
            inert = np.flatnonzero(self.component == 2)
            x[self.component == 0] = x[inert[0]]
            x[self.component == 1] = x[inert[0]]
        return x


def five_component_layout(*, k_lower_upper_n_m: float = math.nan, k_upper_inert_n_m: float = math.nan,
                          c_lower_upper_n_s_m: float = math.nan, c_upper_inert_n_s_m: float = math.nan,
                          payload_kg: float = math.nan, sub_kg: float = math.nan,
                          k_sub_n_m: float = math.nan, c_sub_n_s_m: float = math.nan,
                          n_stages: int = 1, source: str = "<memory>") -> AxialLayout:
    """The thesis's layout (Eq. 9): Lower, Upper, Inert, Payload, Sub-component in a chain,
    Upper eliminated, thrust on Lower, drag on Inert, the isolator between Inert and
    Payload (with no numbers: the topology :class:`~lvctrl.model._axial.AxialChain` uses)."""
    nodes = ("lower", "upper", "inert", "payload", "sub")
    g = np.zeros((4, 5))
    for j in range(4):
        g[j, j], g[j, j + 1] = -1.0, 1.0
    shares = np.zeros((n_stages, 5))
    shares[:, :3] = 1.0
    return AxialLayout(
        nodes=nodes, component=np.array([0, 1, 2, -1, -1]), shares=shares,
        payload_mass=np.diag([0.0, 0.0, 0.0, payload_kg, sub_kg]), rigid=np.ones(5), eliminate=1,
        springs=("lower_upper", "upper_inert", "isolator", "sub"),
        kinds=("structure", "structure", "isolator", "payload"), incidence=g,
        stiffness_n_m=np.array([k_lower_upper_n_m, k_upper_inert_n_m, math.nan, k_sub_n_m]),
        damping_n_s_m=np.array([c_lower_upper_n_s_m, c_upper_inert_n_s_m, math.nan, c_sub_n_s_m]),
        isolator_mass_kg=payload_kg, thrust_node=0, drag_node=2, isolator_nodes=(2, 3),
        points=nodes, recovery=np.eye(5), source=source)


# -- the vehicle file's [chain] section --------------------------------------------------
@dataclass(frozen=True)
class MassSpec:
    """One ``[[chain.masses]]`` entry: a share of a launch-vehicle component (a number, or
    one per stage), or a payload mass ``mass_kg``."""

    name: str
    component: str = ""
    share: tuple = ()
    mass_kg: float = math.nan


@dataclass(frozen=True)
class SpringSpec:
    """One ``[[chain.springs]]`` entry: ``between`` two masses (lower first), with
    ``stiffness_n_m``/``damping_n_s_m``, or ``freq_hz``/``damping_ratio`` on the upper mass
    (``k = (2 pi f)^2 m``), or ``isolator = true``."""

    between: tuple
    name: str = ""
    stiffness_n_m: float = math.nan
    damping_n_s_m: float = 0.0
    freq_hz: float = math.nan
    damping_ratio: float = math.nan
    isolator: bool = False


@dataclass(frozen=True, eq=False)
class ChainSpec:
    """A vehicle file's ``[chain]`` section, checked against the vehicle."""

    masses: tuple
    springs: tuple
    thrust_at: str
    drag_at: str
    isolator_mass_kg: float
    payload: PayloadMatrices | None = None
    source: str = "<memory>"
    #: the :class:`AxialLayout` it describes (built, and so checked, when the section is read)
    layout: AxialLayout | None = None
    #: its rocking bodies (:class:`lvctrl.model._rocking.RockingLayout`), set by the vehicle reader
    rocking: object = None


def _number(v, where: str, source: str, *, positive: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)) \
            or abs(float(v)) > FILE_NUMBER_MAX or (positive and v <= 0):
        raise FileFormatError(source, where, f"got {v!r}; expected a finite number"
                              + (" > 0" if positive else ""))
    return float(v)


def _mass_entry(t, i: int, source: str, n_stages: int) -> MassSpec:
    """One ``[[chain.masses]]`` entry, checked."""
    w = f"[chain.masses][{i}]"
    check_table(t, w, source, {"name", "component", "share", "mass_kg", *LATERAL_MASS_KEYS})
    name = t.get("name")
    if not isinstance(name, str) or not name.isidentifier():
        raise FileFormatError(source, f"{w} name", f"got {name!r}; expected a name (letters, digits, _)")
    if "mass_kg" in t:
        if "component" in t or "share" in t:
            raise FileFormatError(source, w, "give mass_kg (a payload mass) or component and "
                                  "share (a launch-vehicle mass), not both")
        return MassSpec(name, mass_kg=_number(t["mass_kg"], f"{w} mass_kg", source, positive=True))
    comp = t.get("component")
    if comp not in LV_COMPONENTS:
        raise FileFormatError(source, f"{w} component", f"got {comp!r}; allowed: "
                              f"{', '.join(map(repr, LV_COMPONENTS))} (or mass_kg for a payload mass)")
    share = t.get("share", 1.0)
    share = [share] * n_stages if not isinstance(share, list) else share
    if len(share) != n_stages:
        raise FileFormatError(source, f"{w} share", f"got {len(share)} shares; allowed: one number, "
                              f"or one per stage ({n_stages})")
    share = tuple(_number(s, f"{w} share", source, positive=True) for s in share)
    return MassSpec(name, component=comp, share=share)


def _check_masses(masses: list, source: str) -> tuple[list, list]:
    """Unique names, every launch-vehicle component's shares summing to 1 per stage, the
    launch-vehicle masses first; returns (the names, the launch-vehicle masses)."""
    names = [m.name for m in masses]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise FileFormatError(source, "[chain] masses", f"mass {dup[0]!r} named twice; allowed: unique names")
    lv = [m for m in masses if m.component]
    for comp in LV_COMPONENTS:
        mine = [m for m in lv if m.component == comp]
        if not mine:
            raise FileFormatError(source, "[chain] masses", f"no mass of component {comp!r}; allowed: "
                                  "every launch-vehicle component (lower, upper, inert) has one or more")
        total = np.sum([m.share for m in mine], axis=0)
        if np.any(np.abs(total - 1.0) > 1e-9):
            raise FileFormatError(source, "[chain] masses", f"the shares of {comp!r} sum to "
                                  f"{', '.join(f'{s:.12g}' for s in total)} (per stage); allowed: 1")
    if masses.index(lv[-1]) != len(lv) - 1:
        raise FileFormatError(source, "[chain] masses", "launch-vehicle masses (component = ...) "
                              "must come before the payload masses (mass_kg = ...)")
    return names, lv


def _spring_entry(t, i: int, source: str, all_names: list) -> SpringSpec:
    """One ``[[chain.springs]]`` entry, checked (its two masses among ``all_names``)."""
    w = f"[chain.springs][{i}]"
    check_table(t, w, source, {"between", "name", "stiffness_n_m", "damping_n_s_m", "freq_hz",
                          "damping_ratio", "isolator", *LATERAL_SPRING_KEYS})
    bt = t.get("between")
    if not (isinstance(bt, list) and len(bt) == 2 and all(b in all_names for b in bt) and bt[0] != bt[1]):
        raise FileFormatError(source, f"{w} between", f"got {bt!r}; allowed: two different masses of "
                              f"{', '.join(all_names)}")
    iso = t.get("isolator", False)
    if not isinstance(iso, bool):
        raise FileFormatError(source, f"{w} isolator", f"got {iso!r}; expected true or false")
    has_k, has_f = "stiffness_n_m" in t, "freq_hz" in t
    if iso + has_k + has_f != 1:
        raise FileFormatError(source, w, "give exactly one of stiffness_n_m (+ damping_n_s_m), "
                              "freq_hz (+ damping_ratio) or isolator = true")
    name = t.get("name", bt[1] if not iso else "isolator")
    if not isinstance(name, str) or not name.isidentifier():
        raise FileFormatError(source, f"{w} name", f"got {name!r}; expected a name")
    kw = {}
    if has_k:
        kw["stiffness_n_m"] = _number(t["stiffness_n_m"], f"{w} stiffness_n_m", source, positive=True)
        kw["damping_n_s_m"] = _number(t.get("damping_n_s_m", 0.0), f"{w} damping_n_s_m", source)
        if kw["damping_n_s_m"] < 0:
            raise FileFormatError(source, f"{w} damping_n_s_m", f"got {kw['damping_n_s_m']!r}; allowed: >= 0")
    if has_f:
        try:
            kw["freq_hz"] = check_frequency("freq_hz", _number(t["freq_hz"], f"{w} freq_hz", source))
            kw["damping_ratio"] = check_damping_ratio("damping_ratio", t.get("damping_ratio", 0.0))
        except ValueError as err:
            raise FileFormatError(source, w, str(err)) from None
    return SpringSpec(tuple(bt), name=name, isolator=iso, **kw)


def chain_from_dict(data: dict, *, source: str, n_stages: int, payload_kg: float,
                    base_dir: Path | None = None) -> ChainSpec:
    """Parse and check a vehicle file's ``[chain]`` table.

    Raises
    ------
    FileFormatError
        Naming the file, the entry (``[chain.masses][2] share``) and what is allowed.
    """
    # fairing_at and payload_lateral are the rocking model's (lvctrl.model._rocking reads them)
    top = check_table(data, "[chain]", source, {"masses", "springs", "thrust_at", "drag_at", "fairing_at",
                                           "isolator_mass_kg", "payload_matrices", "payload_lateral"})
    masses_in = top.get("masses", [])
    if not isinstance(masses_in, list) or not masses_in:
        raise FileFormatError(source, "[chain] masses", f"got {masses_in!r}; expected [[chain.masses]] tables")
    masses = [_mass_entry(t, i, source, n_stages) for i, t in enumerate(masses_in)]
    names, lv = _check_masses(masses, source)
    pay_in = top.get("payload_matrices")
    payload = None
    if pay_in is not None:
        payload = payload_table(pay_in, source, base_dir)
        clash = sorted(set(payload.names) & set(names))
        if clash:
            raise FileFormatError(source, "[chain.payload_matrices]", f"coordinate {clash[0]!r} is also "
                                  "a [[chain.masses]] name; allowed: unique names")
    all_names = names + (list(payload.names) if payload else [])
    springs = [_spring_entry(t, i, source, all_names) for i, t in enumerate(top.get("springs", []))]
    n_iso = sum(s.isolator for s in springs)
    if n_iso != 1:
        raise FileFormatError(source, "[chain] springs", f"got {n_iso} isolator springs; allowed: exactly "
                              "one (isolator = true), between a launch-vehicle mass and the payload")
    iso = next(s for s in springs if s.isolator)
    lv_names = [m.name for m in lv]
    if iso.between[0] not in lv_names or iso.between[1] != "payload":
        raise FileFormatError(source, "[chain] springs", f"the isolator is between {iso.between!r}; allowed: "
                              "[a launch-vehicle mass, \"payload\"] (the payload's interface mass is called payload)")
    thrust_at = top.get("thrust_at", lv_names[0])
    drag_at = top.get("drag_at", lv_names[-1])
    for key, val in (("thrust_at", thrust_at), ("drag_at", drag_at)):
        if val not in lv_names:
            raise FileFormatError(source, f"[chain] {key}", f"got {val!r}; allowed: a launch-vehicle mass "
                                  f"({', '.join(lv_names)})")
    pay_lumped = sum(m.mass_kg for m in masses if not m.component)
    pay_total = pay_lumped + (float(payload.rigid @ payload.mass @ payload.rigid) if payload else 0.0)
    if abs(pay_total - payload_kg) > 1e-6 * payload_kg:
        raise FileFormatError(source, "[chain] masses", f"the payload's masses total {pay_total:.9g} kg; "
                              f"allowed: [payload] mass_kg = {payload_kg:g} kg (what the trajectory flies)")
    if "isolator_mass_kg" in top:
        iso_m = _number(top["isolator_mass_kg"], "[chain] isolator_mass_kg", source, positive=True)
    elif payload is not None and "payload" in payload.names:
        iso_m = pay_total
    else:
        iso_m = next(m.mass_kg for m in masses if m.name == "payload") if "payload" in names else math.nan
    if not math.isfinite(iso_m):
        raise FileFormatError(source, "[chain] masses", "no mass called 'payload'; allowed: the payload's "
                              "interface mass (or the matrices' interface coordinate) is called payload")
    spec = ChainSpec(masses=tuple(masses), springs=tuple(springs), thrust_at=thrust_at, drag_at=drag_at,
                     isolator_mass_kg=iso_m, payload=payload, source=source)
    return dataclasses.replace(spec, layout=layout_from_spec(spec, n_stages=n_stages))


def _spring_row(s: SpringSpec, idx: dict, comp: np.ndarray, pmass: np.ndarray, source: str) -> tuple:
    """(kind, incidence row, stiffness, damping) of one chain spring (the isolator's NaN)."""
    n = len(comp)
    a, b = idx[s.between[0]], idx[s.between[1]]
    g = np.zeros(n)
    g[a], g[b] = -1.0, 1.0
    if s.isolator:
        kind, k, c = "isolator", math.nan, math.nan
    else:
        kind = "structure" if comp[a] >= 0 and comp[b] >= 0 else "payload"
        if math.isfinite(s.freq_hz):
            m_top = pmass[b, b] if comp[b] < 0 else math.nan
            if not math.isfinite(m_top) or m_top <= 0:
                raise FileFormatError(source, f"[chain.springs] {s.name}", "freq_hz sets k on the "
                                      "upper mass, which must be a payload mass (mass_kg); give "
                                      "stiffness_n_m for a launch-vehicle spring")
            k, c = isolator_stiffness_damping(s.freq_hz, s.damping_ratio, m_top)
        else:
            k, c = s.stiffness_n_m, s.damping_n_s_m
    return kind, g, k, c


def layout_from_spec(spec: ChainSpec, *, n_stages: int) -> AxialLayout:
    """The :class:`AxialLayout` of a checked ``[chain]`` section."""
    lumped = list(spec.masses)
    pay = spec.payload
    nodes = [m.name for m in lumped] + (list(pay.names) if pay else [])
    n = len(nodes)
    idx = {name: i for i, name in enumerate(nodes)}
    comp = np.array([LV_COMPONENTS.index(m.component) if m.component else -1 for m in lumped]
                    + ([-1] * len(pay.names) if pay else []))
    shares = np.zeros((n_stages, n))
    pmass = np.zeros((n, n))
    for i, m in enumerate(lumped):
        if m.component:
            shares[:, i] = m.share
        else:
            pmass[i, i] = m.mass_kg
    rigid = np.ones(n)
    off = len(lumped)
    if pay:
        pmass[off:, off:] += pay.mass
        rigid[off:] = pay.rigid
    names, kinds, rows, ks, cs = [], [], [], [], []
    for s in spec.springs:
        kind, g, k, c = _spring_row(s, idx, comp, pmass, spec.source)
        names.append(s.name)
        kinds.append(kind)
        rows.append(g)
        ks.append(k)
        cs.append(c)
    if pay:
        for j in range(pay.rows.shape[0]):
            g = np.zeros(n)
            g[off:] = pay.rows[j]
            names.append(pay.mode_names[j])
            kinds.append("payload")
            rows.append(g)
            ks.append(pay.stiffness[j])
            cs.append(pay.damping[j])
    dup = sorted({s for s in names if names.count(s) > 1})
    if dup:
        raise FileFormatError(spec.source, "[chain] springs", f"spring {dup[0]!r} named twice; allowed: unique "
                              "names (a spring is named after its upper mass unless name = ... is given)")
    g = np.array(rows)
    if g.shape[0] != n - 1:
        raise FileFormatError(spec.source, "[chain] springs", f"got {g.shape[0]} springs and modes for {n} "
                              f"coordinates; allowed: {n - 1} (a tree: every mass joined to the rest once)")
    if np.linalg.matrix_rank(g.T @ g) != n - 1:
        raise FileFormatError(spec.source, "[chain] springs", "the springs do not join every mass to the "
                              "others; allowed: one connected structure")
    if pay:
        points = [m.name for m in lumped] + list(pay.points)
        rec = np.zeros((len(points), n))
        rec[:off, :off] = np.eye(off)
        rec[off:, off:] = pay.recovery
    else:
        points, rec = list(nodes), np.eye(n)
    if "sub" not in points:
        # the sub-component the tables report: the payload's last recorded point
        points.append("sub")
        rec = np.vstack([rec, rec[-1]])
    lv_n = int(np.sum(comp >= 0))
    upper = [i for i in range(lv_n) if comp[i] == 1]
    iso = next(s for s in spec.springs if s.isolator)
    return AxialLayout(
        nodes=tuple(nodes), component=comp, shares=shares, payload_mass=pmass, rigid=rigid,
        eliminate=upper[0], springs=tuple(names), kinds=tuple(kinds), incidence=g,
        stiffness_n_m=np.array(ks, dtype=float), damping_n_s_m=np.array(cs, dtype=float),
        isolator_mass_kg=spec.isolator_mass_kg, thrust_node=idx[spec.thrust_at], drag_node=idx[spec.drag_at],
        isolator_nodes=(idx[iso.between[0]], idx[iso.between[1]]), points=tuple(points), recovery=rec,
        source=spec.source)
