r"""The exact maths of one hold: zero-order-hold transitions, records inside a hold and the
hold's continuous-time mean squares.

Between two noise samples a vibration model is linear, ``z' = A z + B u`` with ``u`` held, so
over each 1/400 s hold it is advanced by the exact zero-order-hold transition

.. math::

    z_{k+1} = \Phi z_k + \Gamma u_k, \qquad
    \begin{bmatrix}\Phi & \Gamma\\ 0 & I\end{bmatrix}
    = \exp\!\left(\begin{bmatrix}A & B\\ 0 & 0\end{bmatrix} T_s\right)

(:func:`zoh_many`, one stacked matrix exponential for every block edge of a flight); the
records are taken at the middle of each hold (the exact half-step transition), or at K
points of it (:func:`node_transitions`).

**Continuous-time mean squares.**  The RMS a verification prints is the RMS of the
continuous signal, not of the samples: for a record ``y = h [z; u]`` the mean square over a
hold from ``[z; u]`` at its start is

.. math::

    \frac{1}{T_s}\int_0^{T_s} y^2\,d\tau = [z; u]^T W [z; u], \qquad
    W = \frac{1}{T_s}\int_0^{T_s} \Psi(\tau)^T h^T h\, \Psi(\tau)\,d\tau,
    \quad \Psi(\tau) = \exp\!\left(\begin{bmatrix}A & B\\ 0 & 0\end{bmatrix}\tau\right),

(Van Loan's integral).  lvctrl factors it, ``W = C C^T`` with ``C`` the first
``lvctrl.sim._engine.hold.MEAN_SQUARE_TERMS`` coefficients of ``h Psi(tau)`` in the Legendre polynomials
orthonormal on the hold (:func:`mean_square_rows`; the coefficients fitted to ``h Psi`` at
:data:`MEAN_SQUARE_SAMPLES` + 1 points), so that the compiled recursion forms ``[z; u] (C_L +
lam (C_E - C_L))`` per hold (the block's two ends interpolated as the transitions are) and the
hold's mean square is its sum of squares: equal to Van Loan's closed form to 2e-5 relative
(``tests/test_loads.py``), at the cost of those few products per hold.

>>> import numpy as np
>>> phi, gam, phi_h, gam_h = zoh(np.array([[-1.0]]), np.array([[1.0]]), 0.5)
>>> round(float(phi[0, 0]), 12) == round(float(np.exp(-0.5)), 12)
True
"""

from __future__ import annotations

import functools

import numpy as np
import scipy.linalg

from ...errors import InputError

__all__ = ["zoh", "zoh_many", "held_input_exp", "node_transitions", "mean_square_step", "mean_square_rows",
           "legendre_fit", "romberg_weights", "point_rows", "quadratic_rows", "check_points_per_hold",
           "POINTS_PER_HOLD", "MEAN_SQUARE_SAMPLES", "MEAN_SQUARE_TERMS"]


#: the records' points per hold lvctrl takes (1: the middle; more: powers of two)
POINTS_PER_HOLD = (1, 2, 4, 8, 16, 32)


def check_points_per_hold(k, name: str = "points_per_hold") -> int:
    """``k`` as an int of :data:`POINTS_PER_HOLD`, or a ``ValueError`` naming ``name``."""
    if isinstance(k, bool) or k not in POINTS_PER_HOLD:
        raise InputError(f"{name}: got {k!r}; allowed: {', '.join(map(str, POINTS_PER_HOLD))}")
    return int(k)


#: the samples of ``h Psi(tau)`` over a hold (``j T / K``, j = 0 .. K) the Legendre
#: coefficients of :func:`mean_square_rows` are fitted to, and how many are kept
MEAN_SQUARE_SAMPLES = 16


MEAN_SQUARE_TERMS = 8


def zoh(a: np.ndarray, b: np.ndarray, ts: float):
    """Exact held-input transitions over half a sample and a whole one (:func:`zoh_many` of
    one matrix)."""
    return tuple(x[0] for x in zoh_many(a[None], b[None], ts))


def zoh_many(a: np.ndarray, b: np.ndarray, ts: float, step: np.ndarray | None = None):
    """Exact held-input transitions of stacks ``a`` (E, n, n), ``b`` (E, n, m) over half a
    sample and a whole one: one stacked matrix exponential over ``ts / 2`` (or, given
    ``step``, the held-input exponential over ``ts / 2^k``, its k - 1 squares); the whole
    step is its square, ``Phi = Phi_h^2``, ``Gamma = Gamma_h + Phi_h Gamma_h``."""
    n = a.shape[1]
    if step is None:
        ex = held_input_exp(a, b, 0.5 * ts)
    else:
        ex = step
        for _ in range(int(round(np.log2(MEAN_SQUARE_SAMPLES))) - 1):
            ex = ex @ ex
    phi_h, gam_h = ex[:, :n, :n], ex[:, :n, n:]
    return phi_h @ phi_h, gam_h + phi_h @ gam_h, phi_h, gam_h


def held_input_exp(a: np.ndarray, b: np.ndarray, dt: float) -> np.ndarray:
    """``expm([[A, B], [0, 0]] dt)`` of stacks ``a`` (E, n, n), ``b`` (E, n, m): the state and
    the held input after ``dt`` from ``[z; u]`` (one stacked matrix exponential)."""
    e, n, m = b.shape
    big = np.zeros((e, n + m, n + m))
    big[:, :n, :n], big[:, :n, n:] = a, b
    return scipy.linalg.expm(big * dt)


def node_transitions(a: np.ndarray, b: np.ndarray, ts: float, k: int) -> np.ndarray:
    """``Psi(j ts / k)``, j = 0 .. k, of the held-input system ``[[A, B], [0, 0]]`` of each of
    the stacks ``a`` (E, n, n), ``b`` (E, n, m): (E, k + 1, n + m, n + m), the state and the
    held input after ``j ts / k`` from ``[z; u]``.  One stacked matrix exponential over
    ``ts / k``, the rest its powers."""
    e, n, m = b.shape
    step = held_input_exp(a, b, ts / k)
    out = np.empty((e, k + 1, n + m, n + m))
    out[:, 0] = np.eye(n + m)
    out[:, 1] = step
    for j in range(2, k + 1):
        out[:, j] = out[:, j - 1] @ step
    return out


@functools.lru_cache(maxsize=4)
def legendre_fit(k: int = MEAN_SQUARE_SAMPLES, terms: int = MEAN_SQUARE_TERMS) -> np.ndarray:
    """(terms, k + 1): least-squares coefficients, in the Legendre polynomials orthonormal on
    [0, 1] (``sqrt(2 a + 1) P_a(2 s - 1)``, a = 0 .. terms - 1), of a function sampled at
    ``j / k``; the mean over [0, 1] of the fitted function's square is the sum of the
    coefficients' squares."""
    from numpy.polynomial import legendre

    s = np.arange(k + 1) / k
    basis = np.stack([np.sqrt(2 * a + 1) * legendre.legval(2 * s - 1, np.eye(terms)[a]) for a in range(terms)],
                     axis=1)
    return np.linalg.pinv(basis)


def mean_square_step(a: np.ndarray, b: np.ndarray, ts: float) -> np.ndarray:
    """``Psi(T / K)`` (E, n + m, n + m) of the stacks ``a``, ``b``, K = :data:`MEAN_SQUARE_SAMPLES`:
    the step of :func:`mean_square_rows` (and, squared, of :func:`zoh_many`)."""
    return held_input_exp(a, b, ts / MEAN_SQUARE_SAMPLES)


def mean_square_rows(step: np.ndarray, h: np.ndarray) -> np.ndarray:
    """The factors ``C`` (E, n + m, o * G) of the hold mean squares of the records ``h`` (E, o,
    n + m) (rows on ``[z; u]``) of held-input systems whose :func:`mean_square_step` is
    ``step``: the mean square over a hold of record i from ``x = [z; u]`` at the hold's start
    is ``sum_g (x C[:, i G + g])^2``, G = ``lvctrl.sim._engine.hold.MEAN_SQUARE_TERMS`` (see the module notes).

    ``h Psi(j T / K)`` at K + 1 points (row-vector products with the step), fitted by
    :func:`legendre_fit`."""
    k = MEAN_SQUARE_SAMPLES
    samples = np.empty((k + 1,) + h.shape)
    samples[0] = h
    for j in range(1, k + 1):
        samples[j] = samples[j - 1] @ step
    coef = np.tensordot(legendre_fit(k, MEAN_SQUARE_TERMS), samples, axes=(1, 0))  # (G, E, o, N)
    return np.ascontiguousarray(coef.transpose(1, 3, 2, 0)).reshape(h.shape[0], h.shape[2], -1)


@functools.lru_cache(maxsize=8)
def romberg_weights(k: int) -> np.ndarray:
    """Weights (k + 1,) of Romberg's rule on k + 1 equally spaced points over [0, 1]
    (k a power of two): trapezoid sums on 1, 2, 4 .. k intervals, Richardson-extrapolated
    to order ``h^(2 log2 k + 2)``; they sum to 1.

    >>> romberg_weights(2).tolist()  # Simpson's rule
    [0.16666666666666666, 0.6666666666666666, 0.16666666666666666]
    """
    levels = int(round(np.log2(k)))
    table = []
    for lv in range(levels + 1):
        step = k >> lv  # every step-th point: 2**lv intervals
        w = np.zeros(k + 1)
        w[::step] = 1.0
        w[0] = w[-1] = 0.5
        table.append(w / (2 ** lv))
    for col in range(1, levels + 1):
        table = [(4 ** col * table[i + 1] - table[i]) / (4 ** col - 1) for i in range(len(table) - 1)]
    return table[0]


def point_rows(h: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """(n + m, (K + 1) r): point j's rows ``(h psi_j)^T`` side by side, for rows ``h`` (r, n + m)
    and transitions ``psi`` (K + 1, n + m, n + m)."""
    return np.concatenate(list(np.swapaxes(h @ psi, 1, 2)), axis=1)


def quadratic_rows(h_l, h_e, psi_l, psi_e, own_l=None, own_e=None):
    """``(Q_LL, Q_X, Q_EE)`` of a block's two ends (``own_*``: their :func:`point_rows`, if
    known)."""
    own_l = point_rows(h_l, psi_l) if own_l is None else own_l
    own_e = point_rows(h_e, psi_e) if own_e is None else own_e
    return own_l, point_rows(h_l, psi_e) + point_rows(h_e, psi_l), own_e
