r"""The thesis listings ``freqflux2.m`` and ``sscont3ppf.m`` as printed (Appendix B).

These reproduce the listings' numbers, including where they depart from the
physically consistent model of :mod:`~lvctrl.model._structure` / :mod:`~lvctrl.model._plant`.
The departures, each checked in ``tests/test_reference.py``:

``sscont3ppf``
  1. *Its "27 s" masses.*  ``M = diag(19120, 18330, 18580, 1779, 1)``: Lower +
     Upper = 37450 kg, which :func:`~lvctrl.model._massprops.component_masses` reaches at 26.0 s
     (15570 kg of stage-1 propellant burned), not 27 s.
  2. *Isolator damping.*  ``c_IP = 9838.7 N s/m`` whatever ``f`` is; at 32 Hz on
     1779 kg that is a damping ratio of 1.375 %.  The diagonal entries are
     rounded (54839 for 45000 + 9838.7, 9844.9 for 9838.7 + 6.2832), so the
     rows of its C do not sum to zero: +0.3 N s/m of damping to ground on Inert
     and -0.0832 N s/m on Payload, which moves the eigenvalues by parts in 1e7.
  3. *B without Mr^-1.*  ``B(5:8,:) = T'F``: the inputs are added to the
     reduced accelerations without dividing by the reduced mass matrix.  The
     builder uses ``Mr^-1 T'F``.
  4. *Input 3 (drag)* acts forward on Inert in the listing; the builder's
     ``drag_n`` is the drag magnitude and acts aft.
  5. *Input 5 (actuator)* carries the gain ``G (2 pi f)^2``: +1 on Payload and
     -1 on Inert per unit controller output.  The builder's ``actuator_n`` is a
     force in N.
  6. *The PPF* is three second-order filters driven by reduced coordinate 3
     (payload position, m) with ``Bc = -[0 0 0 wc1^2 wc2^2 wc3^2]'`` (the sign as
     printed) and closed with MATLAB ``feedback(sys, cntrl, [5], [3], +1)``:
     positive feedback from output 3 into input 5.  The garbled scan drops the
     minus sign of ``-2 zc2 wc2`` in ``Ac``; the filters are read as
     stable second-order sections.

``freqflux2``
  7. It uses the undamped chain (no C) and sorts the frequencies per row.
  8. Its stage-2 start masses come from Table 1's parts (14019.3 kg, not the
     14020 kg total) and its stage-4 Inert (985 kg) counts stage 4 twice; see
     :mod:`~lvctrl.model._massprops`.

>>> import numpy as np
>>> t, f = freqflux2(29.0)
>>> np.round(f[0][:4], 2).tolist()  # Hz at lift-off, the listing's 29 Hz isolator
[12.53, 28.62, 30.71, 50.02]
>>> closed, opened = sscont3ppf(32.0)
>>> closed.nstates, opened.nstates
(8, 14)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .._validation import check_positive
from ..errors import InputError

if TYPE_CHECKING:  # python-control is imported by sscont3ppf
    import control

__all__ = ["freqflux2", "sscont3ppf", "sscont3ppf_matrices", "ListingMatrices"]

# freqflux2.m declarations
_FF2_COUNTS = (816, 733, 808, 691)
_FF2_MDOT = (-598.8834, -166.0109, -37.48451, -11.3333)
_FF2_ML = (26907.7, 7127.35, 1744.35, 518.9)
_FF2_MU = (26112.35, 6891.95, 1625.65, 466.1)
_FF2_MI = (18580.0, 4560.0, 1190.0, 985.0)
_FF2_MP = 1779.0
_FF2_M1 = 1.0


def _listing_t(mass: np.ndarray) -> np.ndarray:
    """The listings' reduction matrix T for masses (L, U, I, P, 1)."""
    ml, mu, mi, mp, m1 = mass
    return np.array(
        [[1, 0, 0, 0], [-ml / mu, -mi / mu, -mp / mu, -m1 / mu], [0, 1, 0, 0], [0, 0, 1, 0],
         [0, 0, 0, 1]], dtype=float,
    )


def freqflux2(f_iso_hz: float = 29.0, *, stage: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Time-varying modes as ``freqflux2.m`` computes them.

    Parameters
    ----------
    f_iso_hz : float
        Isolator frequency, Hz (the listing hard-codes 29).
    stage : int
        Stage 1-4 (the listing's loop ``for x=1:1`` runs stage 1 only).

    Returns
    -------
    t : ndarray, shape (n,)
        ``0:0.1:(l/10 - 0.1)`` s from the stage's ignition (816 points for stage 1).
    freqs_hz : ndarray, shape (n, 4)
        ``sqrt(eig(inv(T'mT) T'KT)) / 2 pi``, sorted per row.
    """
    f_iso_hz = check_positive("f_iso_hz", f_iso_hz, "Hz")
    if stage not in (1, 2, 3, 4):
        raise InputError(f"stage: got {stage!r}; allowed: 1, 2, 3 or 4")
    x = stage - 1
    t = np.arange(_FF2_COUNTS[x]) / 10.0
    k1, k2 = 4e8, 1e8
    k3 = (f_iso_hz * 2 * np.pi) ** 2 * _FF2_MP
    k4 = (50 * 2 * np.pi) ** 2 * _FF2_M1
    kmat = np.array(
        [[k1, -k1, 0, 0, 0], [-k1, k1 + k2, -k2, 0, 0], [0, -k2, k2 + k3, -k3, 0],
         [0, 0, -k3, k3 + k4, -k4], [0, 0, 0, -k4, k4]]
    )
    freqs = np.empty((t.size, 4))
    for n, tn in enumerate(t):
        mass = np.array([_FF2_ML[x] + tn * _FF2_MDOT[x] / 2, _FF2_MU[x] + tn * _FF2_MDOT[x] / 2,
                         _FF2_MI[x], _FF2_MP, _FF2_M1])
        tt = _listing_t(mass)
        lam = np.linalg.eigvals(np.linalg.solve(tt.T @ np.diag(mass) @ tt, tt.T @ kmat @ tt))
        freqs[n] = np.sort(np.sqrt(lam.real)) / (2 * np.pi)
    return t, freqs


@dataclass(frozen=True, eq=False)
class ListingMatrices:
    """Every matrix ``sscont3ppf.m`` builds, as printed (see the module notes)."""

    f_iso_hz: float
    gain: float
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    F: np.ndarray
    T: np.ndarray
    A: np.ndarray
    B: np.ndarray
    Ac: np.ndarray
    Bc: np.ndarray
    Cc: np.ndarray
    filters: tuple  # ((fc_hz, zc), ...)


def sscont3ppf_matrices(f_iso_hz: float = 32.0) -> ListingMatrices:
    """The matrices of ``sscont3ppf.m`` for isolator frequency ``f_iso_hz`` (Hz)."""
    f = check_positive("f_iso_hz", f_iso_hz, "Hz")
    filters = ((49.5, 0.05), (13.1, 0.08), (29.0, 0.05))
    gain = 0.002
    mass = np.array([19120.0, 18330.0, 18580.0, 1779.0, 1.0])
    mt = 57810.0
    k = 1e8
    ki = (2 * np.pi * f) ** 2 * 1779
    kmat = np.array(
        [[4 * k, -4 * k, 0, 0, 0], [-4 * k, 5 * k, -k, 0, 0], [0, -k, k + ki, -ki, 0],
         [0, 0, -ki, ki + 98696, -98696], [0, 0, 0, -98696, 98696]]
    )
    cmat = np.array(
        [[9e4, -9e4, 0, 0, 0], [-9e4, 9e4 * 1.5, -45e3, 0, 0], [0, -45e3, 54839, -9838.7, 0],
         [0, 0, -9838.7, 9844.9, -6.2832], [0, 0, 0, -6.2832, 6.2832]]
    )
    act = gain * (2 * np.pi * f) ** 2
    share = mass / mt
    fmat = np.column_stack([-share, -share, -share, -share, np.zeros(5)])
    fmat[0, 0:2] += 1.0
    fmat[2, 2:4] += 1.0
    fmat[2, 4], fmat[3, 4] = -act, act
    tt = _listing_t(mass)
    mr, kr, cr, br = tt.T @ np.diag(mass) @ tt, tt.T @ kmat @ tt, tt.T @ cmat @ tt, tt.T @ fmat
    a = np.zeros((8, 8))
    a[0:4, 4:8] = np.eye(4)
    a[4:8, 0:4] = -np.linalg.solve(mr, kr)
    a[4:8, 4:8] = -np.linalg.solve(mr, cr)
    b = np.zeros((8, 5))
    b[4:8, :] = br  # as printed: no inv(Mr)
    wc = np.array([2 * np.pi * fc for fc, _ in filters])
    zc = np.array([z for _, z in filters])
    ac = np.block([[np.zeros((3, 3)), np.eye(3)], [-np.diag(wc**2), -np.diag(2 * zc * wc)]])
    bc = -np.concatenate([np.zeros(3), wc**2])[:, None]
    cc = np.array([[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]])
    return ListingMatrices(f, gain, np.diag(mass), kmat, cmat, fmat, tt, a, b, ac, bc, cc, filters)


def sscont3ppf(f_iso_hz: float = 32.0) -> tuple[control.StateSpace, control.StateSpace]:
    """Open- and closed-loop systems of ``sscont3ppf.m``, built as the listing builds them.

    Parameters
    ----------
    f_iso_hz : float
        Isolator frequency ``f``, Hz (a workspace variable in the listing).

    Returns
    -------
    open_loop : control.StateSpace
        ``sys = ss(A, B, eye(8), 0)``: inputs ``u[0]..u[4]``, outputs ``y[0]..y[7]``.
    closed_loop : control.StateSpace
        ``feedback(sys, cntrl, [5], [3], +1)``: the PPF ``cntrl`` reads output 3
        (``y[2]``, payload position) and its output is added to input 5
        (``u[4]``); same inputs and outputs as ``sys``, 14 states.
    """
    lm = sscont3ppf_matrices(f_iso_hz)
    import control

    sys = control.ss(lm.A, lm.B, np.eye(8), np.zeros((8, 5)), inputs=5,
                     outputs=8, name="sys")
    cntrl = control.ss(lm.Ac, lm.Bc, lm.Cc, 0.0, inputs=["y_ppf"], outputs=["u_ppf"],
                       name="cntrl")
    closed = control.interconnect(
        [sys, cntrl],
        connections=[["cntrl.y_ppf", "sys.y[2]"], ["sys.u[4]", "cntrl.u_ppf"]],
        inplist=[f"sys.u[{i}]" for i in range(5)],
        inputs=[f"u[{i}]" for i in range(5)],
        outlist=[f"sys.y[{i}]" for i in range(8)],
        outputs=[f"y[{i}]" for i in range(8)],
        name="sysfeed",
    )
    return sys, control.ss(closed)
