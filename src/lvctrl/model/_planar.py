r"""A payload's own planar matrices: the lateral translation and pitch rotation of its nodes.

A spacecraft team delivers its payload laterally as it does axially (:mod:`lvctrl.model._structure`),
with the interface's lateral translation ``y_b`` (m) and pitch rotation ``theta_b`` (rad) as
its first two degrees of freedom, in one of two forms (``[chain.payload_lateral] form``):

* ``"craig-bampton"``: ``[y_b, theta_b, q_1 .. q_n]``, the fixed-interface modal coordinates
  ``q`` relative to the interface, ``M = [[M_bb, L^T], [L, M_qq]]`` and ``K = diag(0, K_qq)``;
  the rigid-body motions are the boundary's (translation ``e_1``, rotation about the interface
  ``e_2``); an optional recovery matrix gives recovered points' lateral displacement
  ``y = R [y_b, theta_b, q]``.  A model with a 6-DoF interface (``interface_dofs = 6``, the
  form a coupled-loads analysis takes) gives its lateral translation and pitch rotation by
  ``plane_dofs`` (default ``[0, 4]``: T1 and R2, the rotation about the second axis that moves
  points above the interface along the first); the other four boundary motions are held, which
  is the Craig-Bampton model of the payload moving in that plane, exactly.  A pitch whose
  coupling to the translation is negative (the first moment ``M[y, theta]``: its axis the other
  way round) is turned over;
* ``"physical"``: nodes at heights ``heights_m`` above the interface (the first one the
  interface, height 0), each with ``(y_i, theta_i)``: ``[y_0, theta_0, y_1, theta_1, ...]``.
  Its rigid-body motions are the translation (``y_i = 1``) and the rotation about the
  interface (``y_i = h_i``, ``theta_i = 1``), ``K R = 0`` is checked, and it is turned into the
  Craig-Bampton form exactly (every interior mode kept): constraint modes
  :math:`\Psi = -K_{II}^{-1} K_{IB}`, fixed-interface modes :math:`K_{II}\Phi = M_{II}\Phi\Omega^2`,
  :math:`T = [[I, 0], [\Psi, \Phi]]`, ``M_cb = T^T M T``; every node is a recovered point
  (its row of ``T``) named after the node, and each mode after the degree of freedom that
  holds most of its kinetic energy (``deck_lateral``, ``top_pitch``).

As axially, ``K_qq = \sum_j \omega_j^2 g_j g_j^T`` with ``g_j = M_qq \phi_j`` over ``K_qq``'s own
modes (the rows the mode labels read the strain energy from) and modal damping
``2 \zeta_j \omega_j`` on the same rows.  The rocking model (:mod:`lvctrl.model._rocking`) hinges
the interface at the isolator ring: ``theta_b`` is the payload's rotation, ``y_b`` the ring's
lateral motion.  The payload top (the fairing clearance) is the recovered point ``top_point``
at ``top_height_m`` above the interface (default: the rigid ``[payload]`` length).

A cantilevered tip mass on a 1 m beam element (EI = 1e6 N m^2), given physically:

>>> import numpy as np
>>> k = 1e6 * np.array([[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]])
>>> m = np.diag([100.0, 10.0, 50.0, 5.0])
>>> p = lateral_payload_from_matrices(m, k, form="physical", heights_m=[0.0, 1.0], names=["interface", "tip"])
>>> p.mode_names, np.round(p.mode_hz, 2).tolist(), p.mass_kg
(('tip_lateral', 'tip_pitch'), [35.02, 158.48], 150.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._validation import check_table, read_npz
from ..errors import FileFormatError, InputError
from ._payload import generalized_eigh, modal_damping_ratios, symmetric_matrix

__all__ = ["LateralPayload", "lateral_payload_from_matrices", "lateral_payload_table", "PLANAR_FORMS"]

#: The forms a payload's planar matrices may come in.
PLANAR_FORMS = ("craig-bampton", "physical")
#: Relative tolerance of the rigid-body checks (the symmetry's is :data:`lvctrl.model._payload.MATRIX_RTOL`).
RTOL = 1e-8


@dataclass(frozen=True, eq=False)
class LateralPayload:
    """A payload's planar matrices in Craig-Bampton form, checked.

    Attributes
    ----------
    mass : ndarray (2 + n, 2 + n)
        ``[y_b, theta_b, q]``, kg, kg m, kg m^2.
    modal : tuple of str
        The ``n`` modal coordinates' names.
    rows, stiffness, damping : ndarray
        The fixed-interface modes as spring rows over ``q`` (n, n), ``omega_j^2`` and
        ``2 zeta_j omega_j``.
    mode_names : tuple of str
    mode_hz : ndarray
    points : tuple of str
        Recovered points; ``recovery`` (P, 2 + n) their lateral displacement.
    top : ndarray (2 + n,)
        The payload top's lateral displacement; ``top_height_m`` its height above the interface.
    """

    mass: np.ndarray
    modal: tuple
    rows: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    mode_names: tuple
    mode_hz: np.ndarray
    points: tuple
    recovery: np.ndarray
    top: np.ndarray
    top_height_m: float
    source: str = "<memory>"

    @property
    def mass_kg(self) -> float:
        return float(self.mass[0, 0])

    @property
    def n_modal(self) -> int:
        return len(self.modal)


def _positive_definite(name: str, a: np.ndarray, what: str) -> None:
    low = float(np.linalg.eigvalsh(a).min())
    if low <= 0:
        raise InputError(f"{name}: {what} is not positive definite (smallest eigenvalue {low:.3g}); "
                         "allowed: positive definite")


def _names(given, n: int, default: list, what: str) -> list:
    names = default if given is None else list(given)
    if len(names) != n or len(set(names)) != n or not all(isinstance(s, str) and s.isidentifier() for s in names):
        raise InputError(f"{what}: got {names!r}; allowed: {n} different names")
    return names


def lateral_payload_from_matrices(mass, stiffness, *, form: str = "craig-bampton", heights_m=None,
                                  damping_ratio=0.0, names=None, recovery=None, recovery_names=None,
                                  mode_names=None, top_point: str | None = None,
                                  top_height_m: float | None = None, payload_length_m: float = math.nan,
                                  interface_dofs: int = 2, plane_dofs=(0, 4),
                                  source: str = "<memory>") -> LateralPayload:
    """Check a payload's planar matrices and give them in Craig-Bampton form (module notes).

    Parameters
    ----------
    mass, stiffness : array_like
        Square, symmetric, the interface's ``y_b`` and ``theta_b`` first.
    form : {"craig-bampton", "physical"}
    heights_m : array_like, optional
        Physical form: each node's height above the interface, m (the first 0).
    damping_ratio : float or array_like
        One, or one per fixed-interface mode, in [0, 1).
    names : list of str, optional
        Physical: the nodes' names (the first the interface); Craig-Bampton: the modal
        coordinates' (default ``lq1, lq2, ...``).
    recovery, recovery_names : optional
        Craig-Bampton: recovered points' rows (P, 2 + n) and names.
    mode_names : list of str, optional
        The fixed-interface modes' names, ascending frequency (default: physical, the node
        moving most; Craig-Bampton ``payload_lateral_mode1, ...``).
    top_point : str, optional
        The recovered point that is the payload top; ``top_height_m`` its height above the
        interface (default ``payload_length_m``, the rigid payload's top).
    payload_length_m : float
        The ``[payload]`` length: the default top.
    interface_dofs : {2, 6}
        Craig-Bampton: the boundary's size; with 6, ``plane_dofs`` (two of 0..5) are the lateral
        translation and the pitch rotation.
    plane_dofs : pair of int
    source : str

    Returns
    -------
    LateralPayload

    Raises
    ------
    ValueError
        Naming the matrix and what is wrong: a shape, symmetry, a mass matrix (or its
        rotational block) that is not positive definite, ``K R != 0``, an interior not
        positive definite with the interface held.
    """
    if form not in PLANAR_FORMS:
        raise InputError(f"form: got {form!r}; allowed: {', '.join(map(repr, PLANAR_FORMS))}")
    what = "the interface's y and theta, then the interior"
    m, k = symmetric_matrix("mass", mass, 3, what), symmetric_matrix("stiffness", stiffness, 3, what)
    if k.shape != m.shape:
        raise InputError(f"stiffness: got shape {k.shape}; allowed: the mass matrix's {m.shape}")
    if interface_dofs not in (2, 6) or (interface_dofs == 6 and form != "craig-bampton"):
        raise InputError(f"interface_dofs: got {interface_dofs!r}; allowed: 2, or 6 with form 'craig-bampton'")
    if interface_dofs == 6:
        m, k, recovery = _plane(m, k, recovery, plane_dofs)
    n = m.shape[0]
    if form == "physical":
        m_cb, lam_qq, phi_qq, modal, default_modes, points, rec, heights = _physical(m, k, heights_m, names)
    else:
        m_cb, lam_qq, phi_qq, modal, default_modes, points, rec, heights = _craig_bampton(
            m, k, names, recovery, recovery_names)
    omega = np.sqrt(lam_qq)
    z = modal_damping_ratios(damping_ratio, omega.size)
    modes = _names(mode_names, omega.size, default_modes, "mode_names")
    rows = (m_cb[2:, 2:] @ phi_qq).T
    top, top_h = _top(top_point, top_height_m, payload_length_m, points, rec, heights, n)
    return LateralPayload(mass=m_cb, modal=tuple(modal), rows=rows, stiffness=lam_qq, damping=2.0 * z * omega,
                          mode_names=tuple(modes), mode_hz=omega / (2 * np.pi), points=tuple(points),
                          recovery=rec, top=np.asarray(top, dtype=float), top_height_m=float(top_h), source=source)


def _physical(m: np.ndarray, k: np.ndarray, heights_m, names) -> tuple:
    """A physical ``(y, theta)`` payload checked and turned into Craig-Bampton form (module
    notes): ``(M_cb, omega^2, the modes over q, modal names, default mode names, points,
    recovery, the points' heights)``."""
    n = m.shape[0]
    kscale = np.max(np.abs(k)) or 1.0
    if n % 2:
        raise InputError(f"mass: got size {n}; allowed: an even size, (y, theta) of each node")
    h = np.asarray(heights_m if heights_m is not None else [], dtype=float).ravel()
    if h.size != n // 2 or not np.all(np.isfinite(h)) or h[0] != 0.0:
        raise InputError(f"heights_m: got {h.tolist()!r}; allowed: {n // 2} heights above the interface, m, "
                         "the first 0")
    _positive_definite("mass", m[1::2, 1::2], "the rotational block (every theta)")
    _positive_definite("mass", m, "the matrix")
    rigid = np.zeros((n, 2))
    rigid[0::2, 0] = 1.0
    rigid[0::2, 1], rigid[1::2, 1] = h, 1.0
    if np.max(np.abs(k @ rigid)) > RTOL * kscale * n * max(1.0, np.max(np.abs(h))):
        raise InputError(f"stiffness: K R = {np.max(np.abs(k @ rigid)):.3g} (largest entry) for the rigid "
                         "translation and rotation about the interface; allowed: 0 (a free payload)")
    k_ii, k_ib, m_ii = k[2:, 2:], k[2:, :2], m[2:, 2:]
    _positive_definite("stiffness", k_ii, "the interior with the interface held")
    lam, phi = generalized_eigh(k_ii, m_ii)
    t = np.zeros((n, n))
    t[:2, :2] = np.eye(2)
    t[2:, :2] = -np.linalg.solve(k_ii, k_ib)
    t[2:, 2:] = phi
    m_cb = t.T @ m @ t
    m_cb = 0.5 * (m_cb + m_cb.T)
    node_names = _names(names, n // 2, ["interface"] + [f"lp{i}" for i in range(1, n // 2)], "names")
    node_names[0] = "interface"  # the body "payload" is the payload as a whole (its centre of mass)
    points, rec = tuple(node_names), t[0::2]
    heights = dict(zip(node_names, h.tolist()))
    # each mode after the interior degree of freedom holding most of its kinetic energy,
    # phi * (M phi) (a suffix when two share one)
    energy = phi * (m_ii @ phi)
    dofs = [f"{node}_{kind}" for node in node_names[1:] for kind in ("lateral", "pitch")]
    dominant = [dofs[int(np.argmax(energy[:, j]))] for j in range(n - 2)]
    default_modes = [d if dominant.count(d) == 1 else f"{d}_{dominant[:j + 1].count(d)}"
                     for j, d in enumerate(dominant)]
    modal = [f"lq{j + 1}" for j in range(n - 2)]
    lam_qq, phi_qq = lam, np.eye(n - 2)
    return m_cb, lam_qq, phi_qq, modal, default_modes, points, rec, heights


def _craig_bampton(m: np.ndarray, k: np.ndarray, names, recovery, recovery_names) -> tuple:
    """A Craig-Bampton payload checked: the same tuple as :func:`_physical`."""
    n = m.shape[0]
    kscale = np.max(np.abs(k)) or 1.0
    _positive_definite("mass", m[:2, :2], "the interface block (y_b, theta_b)")
    _positive_definite("mass", m, "the matrix")
    if np.max(np.abs(k[:2])) > RTOL * kscale * n:
        raise InputError(f"stiffness: the interface rows hold {np.max(np.abs(k[:2])):.3g}; allowed: 0 (a "
                         "Craig-Bampton K is diag(0, K_qq): the interface's motions are rigid)")
    _positive_definite("stiffness", k[2:, 2:], "K_qq (the interior with the interface held)")
    m_cb = m
    lam_qq, phi_qq = generalized_eigh(k[2:, 2:], m[2:, 2:])
    modal = _names(names, n - 2, [f"lq{j + 1}" for j in range(n - 2)], "names")
    default_modes = [f"payload_lateral_mode{j + 1}" for j in range(n - 2)]
    heights = {}
    if recovery is None:
        points, rec = (), np.zeros((0, n))
    else:
        rec = np.asarray(recovery, dtype=float)
        if rec.ndim != 2 or rec.shape[1] != n or not np.all(np.isfinite(rec)):
            raise InputError(f"recovery: got shape {rec.shape}; allowed: (points, {n})")
        points = tuple(_names(recovery_names, rec.shape[0], [f"r{i + 1}" for i in range(rec.shape[0])],
                              "recovery_names"))
    return m_cb, lam_qq, phi_qq, modal, default_modes, points, rec, heights


def _top(top_point, top_height_m, payload_length_m: float, points: tuple, rec: np.ndarray, heights: dict,
         n: int) -> tuple[np.ndarray, float]:
    """The payload top's row over ``[y_b, theta_b, q]`` and its height above the interface: a
    recovered point, or the rigid ``[payload]`` top."""
    if top_point is None:
        top = np.zeros(n)
        top[0], top[1] = 1.0, payload_length_m
        top_h = payload_length_m if top_height_m is None else float(top_height_m)
    else:
        if top_point not in points:
            raise InputError(f"top_point: got {top_point!r}; allowed: a recovered point "
                             f"({', '.join(points) or 'none given'})")
        top = rec[points.index(top_point)]
        top_h = heights.get(top_point, top_height_m)
        if top_h is None or not math.isfinite(float(top_h)) or float(top_h) <= 0:
            raise InputError(f"top_height_m: got {top_height_m!r}; allowed: the top point's height above the "
                             "interface, m (> 0)")
    return top, top_h


def _plane(m: np.ndarray, k: np.ndarray, recovery, plane_dofs):
    """The planar Craig-Bampton model of a 6-DoF-interface one: the boundary's ``plane_dofs``
    (translation, rotation) and every modal coordinate, the other boundary motions held; the
    rotation turned over when its first moment with the translation is negative."""
    pd = [int(v) for v in np.ravel(plane_dofs)] if np.size(plane_dofs) == 2 else None
    if pd is None or not all(0 <= v < 6 for v in pd) or pd[0] == pd[1] or m.shape[0] < 7:
        raise InputError(f"plane_dofs: got {plane_dofs!r} for a {m.shape[0]}-coordinate model; allowed: two "
                         "different boundary indices 0..5 (translation, rotation) and a model of 6 + n coordinates")
    keep = pd + list(range(6, m.shape[0]))
    sign = np.ones(len(keep))
    if m[pd[0], pd[1]] < 0:
        sign[1] = -1.0
    m2, k2 = m[np.ix_(keep, keep)] * np.outer(sign, sign), k[np.ix_(keep, keep)] * np.outer(sign, sign)
    rec = None if recovery is None else np.asarray(recovery, dtype=float)[:, keep] * sign
    return m2, k2, rec


#: the keys of ``[chain.payload_lateral]``
TABLE_KEYS = ("file", "form", "mass", "stiffness", "heights_m", "damping_ratio", "names", "recovery",
              "recovery_names", "mode_names", "top_point", "top_height_m", "interface_dofs", "plane_dofs")


def lateral_payload_table(t, *, source: str, base_dir: Path | None, payload_kg: float,
                          payload_length_m: float) -> LateralPayload:
    """Read and check a vehicle file's ``[chain.payload_lateral]`` table (matrices inline or in
    an ``.npz`` ``file``; every key of the table or the file as
    :func:`lateral_payload_from_matrices` takes it); its translational mass must be the
    ``[payload] mass_kg`` the trajectory flies.

    Raises
    ------
    FileFormatError
        Naming the file, ``[chain.payload_lateral]`` and what is wrong.
    """
    w = "[chain.payload_lateral]"
    check_table(t, w, source, set(TABLE_KEYS))
    arrays = {}
    if "file" in t:
        arrays = read_npz((base_dir or Path(".")) / str(t["file"]), source, f"{w} file")
    get = {k: t.get(k, arrays.get(k)) for k in TABLE_KEYS if k != "file"}
    for k in ("names", "recovery_names", "mode_names"):
        if isinstance(get[k], np.ndarray):
            get[k] = get[k].tolist()
    for k in ("form", "top_point"):
        if isinstance(get[k], np.ndarray):
            get[k] = str(get[k])
    try:
        pay = lateral_payload_from_matrices(
            get["mass"], get["stiffness"], form=get["form"] or "craig-bampton", heights_m=get["heights_m"],
            damping_ratio=0.0 if get["damping_ratio"] is None else get["damping_ratio"], names=get["names"],
            recovery=get["recovery"], recovery_names=get["recovery_names"], mode_names=get["mode_names"],
            top_point=get["top_point"], top_height_m=get["top_height_m"], payload_length_m=payload_length_m,
            interface_dofs=2 if get["interface_dofs"] is None else int(get["interface_dofs"]),
            plane_dofs=(0, 4) if get["plane_dofs"] is None else get["plane_dofs"], source=source)
    except (ValueError, TypeError) as err:
        raise FileFormatError(source, w, str(err)) from None
    if abs(pay.mass_kg - payload_kg) > 1e-6 * payload_kg:
        raise FileFormatError(source, f"{w} mass", f"the translational mass M[0, 0] is {pay.mass_kg:.9g} kg; "
                              f"allowed: [payload] mass_kg = {payload_kg:g} kg (what the trajectory flies)")
    return pay
