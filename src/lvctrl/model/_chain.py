r"""Chain algebra shared by the axial and the lateral model (and any chain of masses).

A chain of N lumped masses (or inertias) joined by springs and dampers has the
tridiagonal stiffness :func:`chain_matrix`; its rigid-body motion (translation of
the CM axially, pitch about it laterally) is removed by the reduction
``x = T q`` of :func:`reduction_for_weights`, and :func:`state_matrices` gives the
first-order model of the reduced chain,

.. math::

    \dot{\mathbf x} = \begin{bmatrix} 0 & I \\ -M_r^{-1} K_r & -M_r^{-1} C_r
    \end{bmatrix} \mathbf x + \begin{bmatrix} 0 \\ M_r^{-1} T^T F \end{bmatrix} u .

>>> import numpy as np
>>> chain_matrix(np.array([1.0, 2.0])).tolist()     # two springs, three masses
[[1.0, -1.0, 0.0], [-1.0, 3.0, -2.0], [0.0, -2.0, 2.0]]
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ._structure import reduction

__all__ = ["AXES", "KEPT", "REDUCED_COMPONENTS", "check_axis", "chain_matrix", "reduction_for_weights",
           "state_matrices"]

#: The two models: the axial chain (Eq. 9-10) and the lateral rocking chain (Eq. 13-14).
AXES = ("axial", "lateral")
#: The chain coordinates kept by the reduction (Lower, Inert, Payload, Sub; Upper's is
#: eliminated) and the components they belong to.
KEPT = (0, 2, 3, 4)
REDUCED_COMPONENTS = ("lower", "inert", "payload", "sub")


def check_axis(axis: str, reading: str | None = None) -> None:
    """``axis`` is one of ``AXES``; a ring ``reading`` is given for the lateral one only."""
    if axis not in AXES:
        raise InputError(f"axis: got {axis!r}; allowed: {', '.join(map(repr, AXES))}")
    if reading is not None and axis != "lateral":
        raise InputError(f"reading = {reading!r} applies to axis='lateral' only")


def reduction_for_weights(weights: np.ndarray) -> np.ndarray:
    """T (5 x 4) of the rigid-body reduction: the coordinates :data:`KEPT` kept, the
    second eliminated by ``weights . x = 0`` (the masses: the CM fixed; for the lateral
    chain the row sums of the inertia matrix: no angular momentum).  Weights (5,) or a
    stack (E, 5) of them, giving (E, 5, 4): :func:`lvctrl.model._structure.reduction` with
    Upper eliminated."""
    return reduction(weights, eliminate=1)


def chain_matrix(values: np.ndarray) -> np.ndarray:
    """Tridiagonal stiffness-like matrix of a chain of ``len(values)`` springs; ``values``
    (k,) or a stack (..., k), giving (..., k + 1, k + 1)."""
    values = np.asarray(values, dtype=float)
    k = values.shape[-1]
    out = np.zeros(values.shape[:-1] + (k + 1, k + 1))
    for j in range(k):
        out[..., j : j + 2, j : j + 2] += values[..., j, None, None] * np.array([[1.0, -1.0], [-1.0, 1.0]])
    return out


def state_matrices(chain) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of the reduced first-order model of a chain (2 (N - 1) states: 8 for the
    thesis's five components).

    ``chain``: an :class:`~lvctrl.model._axial.AxialChain` (5 inputs) or a
    :class:`~lvctrl.model._lateral.LateralChain` (4 inputs); anything with ``reduced()``.
    """
    mr, cr, kr, br = chain.reduced()
    h = mr.shape[0]
    a21 = -np.linalg.solve(mr, kr)
    a22 = -np.linalg.solve(mr, cr)
    a = np.block([[np.zeros((h, h)), np.eye(h)], [a21, a22]])
    b = np.vstack([np.zeros((h, br.shape[1])), np.linalg.solve(mr, br)])
    return a, b
