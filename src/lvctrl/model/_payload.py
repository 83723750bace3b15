r"""A payload from its own mass and stiffness matrices, checked and split over its fixed-interface
modes (the axial structure of :mod:`lvctrl.model._structure` takes it as springs).

**A payload from its own matrices** (the form spacecraft teams deliver), axial only, with
its first degree of freedom the interface to the isolator:

* ``form = "physical"``: ``M`` and ``K`` over physical translations (``K 1 = 0``); the
  interior ``i`` relative to the interface, ``y = x_i - x_b``, has the fixed-interface modes
  ``K_ii \Phi = M_ii \Phi \Omega^2`` (mass-normalised), and ``K = \sum_j \omega_j^2 g_j g_j^T``
  with ``g_j = R^T M_ii \phi_j`` (``R`` the map to ``y``): exact, and modal damping
  ``c_j = 2 \zeta_j \omega_j`` on the same rows;
* ``form = "craig-bampton"``: the fixed-interface (Craig-Bampton) matrices, boundary
  first, ``M = [[m_bb, L^T], [L, M_qq]]``, ``K = diag(0, K_qq)``, the modal coordinates
  relative to the interface (``r = e_b``), with an optional recovery matrix (physical
  points ``y = O [x_b; q]``); the same rows ``g_j`` from ``K_qq``'s modes.

>>> import numpy as np
>>> w, v = generalized_eigh(np.array([[2.0, -1.0], [-1.0, 2.0]]), np.eye(2))
>>> np.round(w, 12).tolist()                  # the closed form: 2 - 1 and 2 + 1
[1.0, 3.0]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._validation import check_table, read_npz
from ..errors import FileFormatError, InputError

__all__ = ["PayloadMatrices", "payload_from_matrices", "symmetric_matrix", "modal_damping_ratios",
           "generalized_eigh", "payload_table", "PayloadChecks", "payload_checks", "PAYLOAD_FORMS", "MATRIX_RTOL",
           "OP4_DEFAULT_NAMES"]

#: The forms a payload's own matrices may come in.
PAYLOAD_FORMS = ("physical", "craig-bampton")
#: Relative tolerance of the checks on a payload's matrices (symmetry, K r = 0).
MATRIX_RTOL = 1e-8


@dataclass(frozen=True, eq=False)
class PayloadMatrices:
    """A payload's own matrices, checked (:func:`payload_from_matrices`): the coordinates'
    names (interface first), mass matrix, rigid-body vector, spring rows with their
    stiffness and damping (one per fixed-interface mode), and the recorded points.

    Attributes
    ----------
    names : tuple of str
        The coordinates' names, the interface first.
    mass : numpy.ndarray, shape (n, n)
        The mass matrix, kg.
    rigid : numpy.ndarray, shape (n,)
        The rigid-body vector (the interface's unit translation).
    rows : numpy.ndarray, shape (m, n)
        One spring row ``g_j`` per fixed-interface mode (module notes).
    stiffness : numpy.ndarray, shape (m,)
        Each row's stiffness ``omega_j^2``, N/m per unit of the row.
    damping : numpy.ndarray, shape (m,)
        Each row's damping ``2 zeta_j omega_j``, N s/m per unit of the row.
    mode_hz : numpy.ndarray, shape (m,)
        The fixed-interface modes' frequencies, Hz.
    mode_names : tuple of str
        Their names.
    points : tuple of str
        The recorded points' names.
    recovery : numpy.ndarray
        The points' displacements from the coordinates (``y = O x``).
    source : str
        The file (or ``<dict>``) the matrices came from.
    """

    names: tuple
    mass: np.ndarray
    rigid: np.ndarray
    rows: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    mode_hz: np.ndarray
    mode_names: tuple
    points: tuple
    recovery: np.ndarray
    source: str
    #: the largest entry of the given stiffness matrix times the rigid-body vector, N/m
    #: (checked against :data:`MATRIX_RTOL` of the largest stiffness when read)
    rigid_residual_n_m: float = 0.0




def payload_table(t, source: str, base_dir: Path | None) -> PayloadMatrices:
    w = "[chain.payload_matrices]"
    check_table(t, w, source, {"file", "mass_file", "stiffness_file", "form", "damping_ratio", "names",
                          "mode_names", "mass", "stiffness", "recovery", "recovery_names"})
    form = t.get("form", "physical")
    if form not in PAYLOAD_FORMS:
        raise FileFormatError(source, f"{w} form", f"got {form!r}; allowed: {', '.join(map(repr, PAYLOAD_FORMS))}")
    base = base_dir or Path(".")
    arrays = {}
    if "file" in t and str(t["file"]).lower().endswith(".op4"):
        arrays = _op4_arrays(base / str(t["file"]), t, source, w)
    elif "file" in t:
        arrays = read_npz(base / str(t["file"]), source, f"{w} file")
    elif "mass_file" in t and "stiffness_file" in t:
        for key, name in (("mass", "mass_file"), ("stiffness", "stiffness_file")):
            path = base / str(t[name])
            try:
                arrays[key] = np.loadtxt(path, delimiter=",", ndmin=2)
            except FileNotFoundError:
                raise FileFormatError(source, f"{w} {name}", f"{str(path)!r} does not exist") from None
            except OSError as err:
                raise FileFormatError(source, f"{w} {name}", f"cannot read {str(path)!r} ({err.strerror or err})") \
                    from None
            except ValueError as err:
                raise FileFormatError(source, f"{w} {name}", f"{str(path)!r} is not a CSV of numbers ({err})") from None
    else:
        raise FileFormatError(source, w, "give file = \"x.npz\" (keys mass, stiffness, optional damping_ratio, "
                              "names, recovery, recovery_names) or mass_file and stiffness_file (CSV)")
    zeta = t.get("damping_ratio", arrays.get("damping_ratio", 0.0))
    names = _name_list(t.get("names", arrays.get("names")), f"{w} names", source)
    mode_names = _name_list(t.get("mode_names", arrays.get("mode_names")), f"{w} mode_names", source)
    rec_names = _name_list(t.get("recovery_names", arrays.get("recovery_names")), f"{w} recovery_names", source)
    try:
        return payload_from_matrices(arrays.get("mass"), arrays.get("stiffness"), form=form,
                                     damping_ratio=zeta, names=names, recovery=arrays.get("recovery"),
                                     mode_names=mode_names, recovery_names=rec_names, source=source)
    except (ValueError, TypeError) as err:
        raise FileFormatError(source, w, str(err)) from None


#: the matrix names a Nastran OP4 payload is read under by default (``[chain.payload_matrices]``
#: ``mass``, ``stiffness``, ``recovery`` name others)
OP4_DEFAULT_NAMES = {"mass": "MAA", "stiffness": "KAA"}


def _op4_arrays(path: Path, t: dict, source: str, w: str) -> dict:
    """The mass, stiffness (and recovery) matrices of a Nastran OP4 file, by the names the
    table gives (default :data:`OP4_DEFAULT_NAMES`), read by pyyeti's OP4 reader
    (``pyyeti.nastran.op4``: text or binary, either endianness, dense or sparse)."""
    from .._external import pyyeti

    op4 = pyyeti("nastran.op4")
    if not path.is_file():
        raise FileFormatError(source, f"{w} file", f"{str(path)!r} does not exist")
    wanted = {key: t.get(key, OP4_DEFAULT_NAMES.get(key)) for key in ("mass", "stiffness", "recovery")}
    for key, name in wanted.items():
        if name is not None and not (isinstance(name, str) and name):
            raise FileFormatError(source, f"{w} {key}", f"got {name!r}; allowed: the name of a matrix in the OP4 file")
    try:
        found = op4.load(str(path), justmatrix=True, sparse=False)
    except Exception as err:  # pyyeti raises plain errors (struct, ValueError) on a damaged file
        raise FileFormatError(source, f"{w} file", f"{str(path)!r} is not a readable OP4 file ({err})") from None
    found = {k.lower(): v for k, v in found.items()}
    arrays = {}
    for key, name in wanted.items():
        if name is None:
            continue
        if name.lower() not in found:
            raise FileFormatError(source, f"{w} {key}", f"got {name!r}, which {str(path)!r} does not hold; allowed: "
                                  + ", ".join(sorted(n.upper() for n in found)))
        value = np.asarray(found[name.lower()])
        if np.iscomplexobj(value) and np.any(value.imag != 0):
            raise FileFormatError(source, f"{w} {key}", f"{name!r} in {str(path)!r} is complex (largest imaginary "
                                  f"part {np.abs(value.imag).max():.3g}); allowed: a real matrix (structural "
                                  "damping is given as damping_ratio)")
        arrays[key] = np.asarray(value.real if np.iscomplexobj(value) else value, dtype=float)
    return arrays


def _name_list(value, where: str, source: str) -> list | None:
    """A list of names from a file (a TOML list, or an array of strings in the .npz), or a
    :class:`FileFormatError` naming ``where`` for anything else (a number, one string)."""
    if value is None:
        return None
    items = value.tolist() if isinstance(value, np.ndarray) else value
    if isinstance(items, (str, bytes)) or not isinstance(items, (list, tuple)) \
            or not all(isinstance(v, str) for v in items):
        raise FileFormatError(source, where, f"got {value!r}; allowed: a list of names (strings)")
    return list(items)


def symmetric_matrix(name: str, a, min_size: int = 2, what: str = "") -> np.ndarray:
    """``a`` as a finite, square, symmetric (to :data:`MATRIX_RTOL` of its largest entry) float
    matrix of at least ``min_size`` rows, symmetrised; else a ``ValueError`` naming ``name``
    (``what``: what its coordinates are, for the message)."""
    allowed = f"a finite n x n matrix, n >= {min_size}" + (f" ({what})" if what else "")
    if a is None:
        raise InputError(f"{name}: missing; allowed: {allowed}, SI units")
    a = np.asarray(a, dtype=float)
    if a.ndim != 2 or a.shape[0] != a.shape[1] or a.shape[0] < min_size or not np.all(np.isfinite(a)):
        raise InputError(f"{name}: got shape {a.shape}; allowed: {allowed}")
    scale = np.max(np.abs(a)) or 1.0
    if np.max(np.abs(a - a.T)) > MATRIX_RTOL * scale:
        raise InputError(f"{name}: not symmetric (largest |A - A^T| = {np.max(np.abs(a - a.T)):.3g}); "
                         f"allowed: symmetric to {MATRIX_RTOL:g} of its largest entry")
    return 0.5 * (a + a.T)


def payload_from_matrices(mass, stiffness, *, form: str = "physical", damping_ratio=0.0, names=None,
                          recovery=None, recovery_names=None, mode_names=None,
                          source: str = "<memory>") -> PayloadMatrices:
    """Check a payload's mass and stiffness matrices and split its stiffness over its
    fixed-interface modes (module docstring).  Coordinate 0 is the interface; it is called
    ``payload``, the others ``names[1:]`` (default ``p1, p2, ...``; Craig-Bampton modal
    coordinates ``q1, q2, ...``).  The fixed-interface modes, in ascending frequency, are
    the springs ``mode_names`` (default: physically, each after the interior coordinate holding
    most of its kinetic energy, ``phi_j * (M_yy phi_j)``, a suffix ``_2`` when two share one;
    Craig-Bampton ``payload_mode1, ...``, its modal coordinates having no masses of their own to
    share the energy by): the labels
    :func:`lvctrl.model._modes.modes` gives the modes whose strain energy sits there.

    Parameters
    ----------
    mass, stiffness : array_like
        The payload's mass and stiffness matrices (N x N, symmetric; coordinate 0 the
        interface).
    form : {"physical", "craig-bampton"}
        How the matrices are written (module notes).
    damping_ratio : float or array_like
        Modal damping ratio in [0, 1) of every fixed-interface mode, or one per mode.
    names : sequence of str, optional
        The coordinates' names (the first is always ``payload``).
    recovery : array_like, optional
        Craig-Bampton only: the recovery matrix to physical points ``y = O [x_b; q]``.
    recovery_names : sequence of str, optional
        The recovered points' names.
    mode_names : sequence of str, optional
        The fixed-interface modes' spring names.
    source : str
        Where the matrices come from (named in errors).

    Returns
    -------
    PayloadMatrices
        The checked matrices, the modes' springs and damping, the recovered points.

    Raises
    ------
    ValueError
        Naming the matrix, what is wrong (shape, symmetry, definiteness, ``K r != 0``) and
        what is allowed.
    """
    if form not in PAYLOAD_FORMS:
        raise InputError(f"form: got {form!r}; allowed: {', '.join(map(repr, PAYLOAD_FORMS))}")
    m, k = symmetric_matrix("mass", mass), symmetric_matrix("stiffness", stiffness)
    n = m.shape[0]
    if k.shape != m.shape:
        raise InputError(f"stiffness: got shape {k.shape}; allowed: the mass matrix's {m.shape}")
    if np.min(np.linalg.eigvalsh(m)) <= 0:
        raise InputError(f"mass: smallest eigenvalue {np.min(np.linalg.eigvalsh(m)):.3g} kg; allowed: "
                         "positive definite")
    if form == "physical":
        rigid = np.ones(n)
        rel = np.hstack([-np.ones((n - 1, 1)), np.eye(n - 1)])  # y = x_i - x_b
        default = ["payload"] + [f"p{i}" for i in range(1, n)]
    else:
        rigid = np.zeros(n)
        rigid[0] = 1.0
        rel = np.hstack([np.zeros((n - 1, 1)), np.eye(n - 1)])  # y = q
        default = ["payload"] + [f"q{i}" for i in range(1, n)]
    kscale = np.max(np.abs(k)) or 1.0
    if np.max(np.abs(k @ rigid)) > MATRIX_RTOL * kscale * n:
        raise InputError(f"stiffness: K r = {np.max(np.abs(k @ rigid)):.3g} (largest entry) for the rigid-body "
                         f"motion r = {rigid.astype(int).tolist()}; allowed: 0 (a free payload: "
                         + ("every row of K sums to zero)" if form == "physical"
                            else "the boundary row and column of a Craig-Bampton K are zero)"))
    # the interior with the interface held (x_b = 0): y = x_i (physical) or q (modal), whose
    # modes are the fixed-interface ones; K = R^T K_yy R exactly because K r = 0
    m_yy, k_yy = m[1:, 1:], k[1:, 1:]
    lam, phi = generalized_eigh(k_yy, m_yy)
    if np.min(lam) <= 0:
        raise InputError(f"stiffness: a fixed-interface mode at {np.sqrt(max(np.min(lam), 0)) / 2 / np.pi:.3g} Hz; "
                         "allowed: positive definite with the interface fixed (every interior DoF held)")
    omega = np.sqrt(lam)
    z = modal_damping_ratios(damping_ratio, omega.size)
    rows = (m_yy @ phi).T @ rel  # g_j = phi_j^T M_yy y(x)
    names = default if names is None else list(names)
    if len(names) != n or len(set(names)) != n or not all(isinstance(s, str) and s.isidentifier() for s in names):
        raise InputError(f"names: got {names!r}; allowed: {n} different names, the first the interface")
    names[0] = "payload"
    if recovery is None:
        points, rec = tuple(names), np.eye(n)
    else:
        rec = np.asarray(recovery, dtype=float)
        if rec.ndim != 2 or rec.shape[1] != n or not np.all(np.isfinite(rec)):
            raise InputError(f"recovery: got shape {rec.shape}; allowed: (points, {n})")
        pn = [f"r{i + 1}" for i in range(rec.shape[0])] if recovery_names is None else list(recovery_names)
        if len(pn) != rec.shape[0] or "payload" in pn or len(set(pn)) != len(pn):
            raise InputError(f"recovery_names: got {pn!r}; allowed: {rec.shape[0]} different names, not 'payload'")
        points = ("payload", *pn)
        rec = np.vstack([np.eye(n)[0], rec])
    modes = _default_mode_names(form, names, phi, m_yy) if mode_names is None else list(mode_names)
    if len(modes) != omega.size or len(set(modes)) != omega.size or not all(
            isinstance(s, str) and s.isidentifier() for s in modes):
        raise InputError(f"mode_names: got {modes!r}; allowed: {omega.size} different names (one per "
                         "fixed-interface mode, ascending frequency)")
    return PayloadMatrices(names=tuple(names), mass=m, rigid=rigid, rows=rows, stiffness=lam,
                           mode_names=tuple(modes),
                           damping=2.0 * z * omega, mode_hz=omega / (2 * np.pi), points=points,
                           recovery=rec, source=source)


def _default_mode_names(form: str, names: list, phi: np.ndarray, m_yy: np.ndarray) -> list:
    """Each fixed-interface mode of a physical payload named after the user's coordinate that
    holds most of its kinetic energy; a Craig-Bampton one's ``payload_mode1, ...``."""
    n_modes = phi.shape[1]
    if form != "physical":
        return [f"payload_mode{j + 1}" for j in range(n_modes)]
    energy = phi * (m_yy @ phi)
    dominant = [names[1 + int(np.argmax(energy[:, j]))] for j in range(n_modes)]
    return [d if dominant.count(d) == 1 else f"{d}_{dominant[:j + 1].count(d)}" for j, d in enumerate(dominant)]


@dataclass(frozen=True)
class PayloadChecks:
    """What a loads engineer checks on a delivered payload model (:func:`payload_checks`).

    Attributes
    ----------
    mass_kg : float
        The rigid-body mass ``r^T M r``.
    rigid_residual_n_m : float
        The largest entry of ``K r`` (zero for a free payload: no grounding spring).
    mode_hz : ndarray
        The fixed-interface (interface held) frequencies, ascending.
    effective_mass_kg : ndarray
        Each fixed-interface mode's modal effective mass ``L_j^2``, ``L_j = phi_j^T M_yx r``
        (``phi`` mass-normalised): the share of the interface force it carries.
    residual_mass_kg : float
        ``mass_kg`` less the modes' effective masses: the mass that moves rigidly with the
        interface at every frequency (the interface DoF's own, for a Craig-Bampton model).
    """

    mass_kg: float
    rigid_residual_n_m: float
    mode_hz: np.ndarray
    effective_mass_kg: np.ndarray
    residual_mass_kg: float
    names: tuple = ()
    #: each mode's ``2 zeta_j w_j``, rad/s
    modal_damping_rad_s: np.ndarray = field(default=None, repr=False)

    def report(self, source: str = "", dof: int | None = None) -> list[str]:
        """The checks as ``lvctrl masses`` prints them (of a model from ``source`` with ``dof``
        coordinates): mass, rigid body, each mode's effective mass, its share and the
        cumulative share."""
        dof = len(self.names) + 1 if dof is None else dof
        out = [f"# the payload's matrices ({source}): {dof} DoF, interface first; mass properties, "
               "and the modes with the interface held",
               f"rigid-body mass r^T M r {self.mass_kg:.4f} kg; rigid-body check max |K r| "
               f"{self.rigid_residual_n_m:.3g} N/m",
               f"{'mode':>14} {'freq_hz':>10} {'eff_mass_kg':>12} {'share_%':>8} {'cum_%':>7}"]
        cum = 0.0
        for name, f, m in zip(self.names, self.mode_hz, self.effective_mass_kg):
            cum += m
            out.append(f"{name:>14} {f:10.4f} {m:12.4f} {100 * m / self.mass_kg:8.2f} {100 * cum / self.mass_kg:7.2f}")
        out.append(f"{'residual':>14} {'':>10} {self.residual_mass_kg:12.4f} "
                   f"{100 * self.residual_mass_kg / self.mass_kg:8.2f} {'100.00':>7}")
        return out

    def fundamental_hz(self, min_share: float = 0.05) -> float | None:
        """The lowest fixed-interface mode carrying at least ``min_share`` of the mass as
        effective mass (the payload's fundamental in the axis, for a force limit), or None."""
        big = np.flatnonzero(self.effective_mass_kg >= min_share * self.mass_kg)
        return float(self.mode_hz[big[0]]) if big.size else None

    def apparent_mass_kg(self, freq_hz) -> np.ndarray:
        """The interface's apparent mass ``F / a`` (complex, kg) with the interface driven:
        ``m + sum_j m_j w^2 / (w_j^2 - w^2 + 2 i zeta_j w_j w)``."""
        w = 2 * np.pi * np.asarray(freq_hz, dtype=float)[..., None]
        wj = 2 * np.pi * self.mode_hz
        return self.mass_kg + np.sum(self.effective_mass_kg * w ** 2
                                     / (wj ** 2 - w ** 2 + 1j * self.modal_damping_rad_s * w), axis=-1)


def payload_checks(pm: PayloadMatrices) -> PayloadChecks:
    """Mass properties, rigid-body check and modal effective masses of a payload's
    matrices (:class:`PayloadMatrices`).

    The effective masses sum to at most the rigid mass; for the thesis's payload written
    as matrices the sub-component's mode carries its 1 kg (``tests/test_deliverables.py``).

    Parameters
    ----------
    pm : PayloadMatrices
        A payload from its own matrices (:func:`payload_from_matrices`).

    Returns
    -------
    PayloadChecks
        Its rigid mass, centre, the rigid-body residual and each mode's effective mass.
    """
    m = pm.mass
    r = pm.rigid
    mass = float(r @ m @ r)
    # L = phi^T M[1:, :] r; rows[:, 1:] = phi^T M_yy (rel[:, 1:] = I in both forms)
    m_yy = m[1:, 1:]
    gam = pm.rows[:, 1:] @ np.linalg.solve(m_yy, m[1:, :] @ r)
    eff = gam ** 2
    return PayloadChecks(mass, pm.rigid_residual_n_m, pm.mode_hz.copy(), eff, mass - float(eff.sum()),
                         tuple(pm.mode_names), modal_damping_rad_s=np.asarray(pm.damping, dtype=float))


def modal_damping_ratios(damping_ratio, n_modes: int) -> np.ndarray:
    """``damping_ratio`` as one ratio per fixed-interface mode (one number, or ``n_modes``),
    each in [0, 1), or a ``ValueError`` saying so."""
    z = np.broadcast_to(np.asarray(damping_ratio, dtype=float), (n_modes,))
    if z.shape != (n_modes,) or np.any(~((z >= 0) & (z < 1))):
        raise InputError(f"damping_ratio: got {np.asarray(damping_ratio).tolist()!r}; allowed: one number or "
                         f"one per fixed-interface mode ({n_modes}), each in [0, 1)")
    return z


def generalized_eigh(k: np.ndarray, m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``K phi = M phi lam`` with ``phi^T M phi = I`` (Cholesky of M; numpy only)."""
    ell = np.linalg.cholesky(m)
    li = np.linalg.inv(ell)
    lam, v = np.linalg.eigh(li @ k @ li.T)
    return lam, li.T @ v
