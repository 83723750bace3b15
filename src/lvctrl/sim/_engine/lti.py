r"""The exact held-input response of a time-invariant loop: what a launcher environment's time
histories (:mod:`lvctrl.studies._launch`) are flown through.

The same zero-order-hold maths as the flight's engine (:mod:`lvctrl.sim._engine.hold`), on one block: the
input held over each sample of ``1/fs``, the state advanced by the exact transition.  In the
loop's modal coordinates (:math:`A = V \Lambda V^{-1}`) each mode is a first-order recursion,

.. math:: q_{k+1} = e^{\lambda T} q_k + \frac{e^{\lambda T} - 1}{\lambda}\, \tilde b\, u_k,
          \qquad y_k = \mathrm{Re}(C V q_k) + D u_k,

run by ``scipy.signal.lfilter`` over every record at once (a C loop: no Python per sample);
a loop whose modes are not independent (an ill-conditioned ``V``) is advanced by the full
transition instead.

>>> import numpy as np
>>> y = held_response(np.array([[-1.0]]), np.array([[1.0]]), np.array([[1.0]]), np.array([[0.0]]),
...                   np.ones(2001), 100.0)
>>> bool(round(float(y[0, -1]), 6) == round(1 - np.exp(-20.0), 6))   # a unit step into 1/(s + 1), at t = 20 s
True
"""

from __future__ import annotations

import numpy as np

__all__ = ["held_response"]

#: above this condition number of the eigenvectors the modal recursion is not used
MAX_MODAL_COND = 1e8


def held_response(a, b, c, d, u, fs: float) -> np.ndarray:
    """The outputs (outputs, ..., N) of ``x' = A x + B u``, ``y = C x + D u`` from rest, the input
    ``u`` (..., N: one or many records of one input) held over each sample of ``1/fs``; ``y`` at
    the sample instants.

    Parameters
    ----------
    a, b, c, d : numpy.ndarray
        The state space, one input.
    u : numpy.ndarray
        The input's samples, shape (N,) or (records, N).
    fs : float
        The sample rate, Hz.

    Returns
    -------
    numpy.ndarray
        (outputs, N) or (outputs, records, N).
    """
    import scipy.signal

    a, b, c, d = (np.asarray(x, dtype=float) for x in (a, b, c, d))
    u = np.asarray(u, dtype=float)
    one = u.ndim == 1
    u2 = u[None] if one else u
    t = 1.0 / float(fs)
    n = a.shape[0]
    y = np.einsum("o,rn->orn", d[:, 0], u2)
    if n:
        lam, v = np.linalg.eig(a)
        if np.isfinite(np.linalg.cond(v)) and np.linalg.cond(v) < MAX_MODAL_COND and np.all(np.abs(lam) > 0):
            bt = np.linalg.solve(v, b[:, 0])  # the input on each mode
            cv = c @ v
            z = np.exp(lam * t)
            gain = (z - 1.0) / lam * bt
            uc = u2.astype(complex)
            scale = max(1.0, float(np.max(np.abs(lam))))
            for i in range(n):
                if lam[i].imag < -1e-12 * scale:
                    continue  # the conjugate of a mode already taken: twice its real part
                twice = 2.0 if lam[i].imag > 1e-12 * scale else 1.0
                # q[k+1] = z q[k] + gain u[k]; y needs q[k]: lfilter of [0, gain] / [1, -z]
                q = scipy.signal.lfilter([0.0, gain[i]], [1.0, -z[i]], uc, axis=-1)
                y += twice * np.real(cv[:, i][:, None, None] * q[None])
        else:
            from .hold import zoh

            phi, gam, _, _ = zoh(a, b, t)
            x = np.zeros((u2.shape[0], n))
            for k in range(u2.shape[1]):
                y[:, :, k] += c @ x.T
                x = x @ phi.T + np.outer(u2[:, k], gam[:, 0])
    return y[:, 0] if one else y
