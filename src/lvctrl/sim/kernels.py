"""The verifier's per-hold recursions, compiled with numba when it is available.

``z[j+1] = (Phi0 + lam_j (Phi1 - Phi0)) z[j] + g_j`` over a block of holds, for many
noise realisations (seeds) in one call, and the same with the sampled force limiter (a
limit per hold) for one seed.  They are the one Python-level loop of a verification
(36 000 holds per design over 90 s); numba runs them at C speed, the plain-Python
versions (identical arithmetic) are the fallback.  Both recursions take the same
products in the same order (:func:`_step`), so a hold the limiter leaves alone is
advanced exactly as the free recursion advances it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["run_free_rec", "run_limited", "COMPILED", "python_run_free_rec", "python_run_limited"]


def _step(phi0, dphi, lam, z, g, out, a0, a1):
    """``out = phi0 z + lam (dphi z) + g`` for one state vector; each entry's sums taken in
    k order (the loop over i innermost, so it vectorises).  ``phi0`` and ``dphi`` are
    passed transposed: ``phi0[k, i]``; ``a0``, ``a1`` are work vectors of the state's size."""
    n = z.shape[0]
    for i in range(n):
        a0[i] = 0.0
        a1[i] = 0.0
    for k in range(n):
        zk = z[k]
        for i in range(n):
            a0[i] += phi0[k, i] * zk
            a1[i] += dphi[k, i] * zk
    for i in range(n):
        out[i] = a0[i] + lam * a1[i] + g[i]


def _run_free_rec(phi0, dphi, gu, lam, zt, u, p_ll, p_x, p_ee, d_l, d_e, lz0, lz1, gh, lu, rec, ua,
                  head):
    """Advance every seed over a block and record it: ``phi0``, ``dphi`` transposed
    (``[k, i]``), ``gu`` (N, L, n), ``zt`` (N, n) the states (updated in place, returned),
    ``u`` (N, L, m) the held inputs; for each seed and hold
    the record rows ``rec`` (N, L, r) at mid-hold from ``x = [z, u]`` (the interpolated
    half-step transitions and record rows folded into ``p_ll``, ``p_x``, ``p_ee`` (n + m, r)
    and ``d_l``, ``d_e`` (m, r), see :func:`lvctrl.sim.engine.advance_block`), and the
    unlimited loop's mid-hold force ``ua`` (N, L) the limiter compares with its limit, and
    ``head`` (N, L): the largest magnitude of the first four states (NaN if one is not
    finite) for the divergence check."""
    seeds, n = zt.shape
    m = u.shape[2]
    r = rec.shape[2]
    y = np.empty(n)
    s0 = np.empty(n)
    s1 = np.empty(n)
    a_ll = np.empty(r)
    a_x = np.empty(r)
    a_ee = np.empty(r)
    b_l = np.empty(r)
    b_e = np.empty(r)
    for s in range(seeds):
        z = zt[s]
        for j in range(gu.shape[1]):
            w0 = 1.0 - lam[j]
            w1 = lam[j]
            # each row's sums in k order, the rows innermost (they vectorise)
            for c in range(r):
                a_ll[c] = 0.0
                a_x[c] = 0.0
                a_ee[c] = 0.0
                b_l[c] = 0.0
                b_e[c] = 0.0
            for k in range(n):
                zk = z[k]
                for c in range(r):
                    a_ll[c] += zk * p_ll[k, c]
                    a_x[c] += zk * p_x[k, c]
                    a_ee[c] += zk * p_ee[k, c]
            for k in range(m):
                uk = u[s, j, k]
                for c in range(r):
                    a_ll[c] += uk * p_ll[n + k, c]
                    a_x[c] += uk * p_x[n + k, c]
                    a_ee[c] += uk * p_ee[n + k, c]
                    b_l[c] += uk * d_l[k, c]
                    b_e[c] += uk * d_e[k, c]
            for c in range(r):
                rec[s, j, c] = w0 * w0 * a_ll[c] + w0 * w1 * a_x[c] + w1 * w1 * a_ee[c] \
                    + w0 * b_l[c] + w1 * b_e[c]
            ua[s, j] = lz0 @ z + lam[j] * (lz1 @ z) + gh[s, j] + lu[s, j]
            top = 0.0
            for k in range(4):
                a = abs(z[k])
                if not a <= top:  # a larger one, or NaN (which then stays)
                    top = a
            head[s, j] = top
            _step_c(phi0, dphi, lam[j], z, gu[s, j], y, s0, s1)
            for i in range(n):
                z[i] = y[i]
    return zt


def _run_limited(phi0, dphi, gu, lam, z, zs, lz_h0, lz_h1, gh, lu, limits, phi_s0, gam_s0,
                 phi_s1, gam_s1, u, sat):
    """One seed over a block with the sampled limiter (see :func:`lvctrl.sim.engine.advance_block`);
    ``phi0``, ``dphi`` transposed as for :func:`_run_free_rec`."""
    n = z.shape[0]
    m = u.shape[1]
    u5 = np.empty(m + 1)
    y = np.empty(n)
    s0 = np.empty(n)
    s1 = np.empty(n)
    for j in range(gu.shape[0]):
        zs[j] = z
        ua = lz_h0 @ z + lam[j] * (lz_h1 @ z) + gh[j] + lu[j]
        if abs(ua) > limits[j]:
            sat[j] = True
            u5[:m] = u[j]
            u5[m] = limits[j] if ua > 0 else -limits[j]
            a = phi_s0 @ z + gam_s0 @ u5
            b = phi_s1 @ z + gam_s1 @ u5
            for i in range(n):
                z[i] = (1.0 - lam[j]) * a[i] + lam[j] * b[i]
        else:
            _step_c(phi0, dphi, lam[j], z, gu[j], y, s0, s1)
            for i in range(n):
                z[i] = y[i]
    return z


#: the plain-Python recursions (what runs without numba; the tests compare the two)
python_run_limited, python_run_free_rec = _run_limited, _run_free_rec

try:  # pragma: no cover - exercised whichever way the machine has it
    from numba import njit

    _step_c = njit(cache=True, inline="always")(_step)
    run_free_rec = njit(cache=True)(_run_free_rec)
    run_limited = njit(cache=True)(_run_limited)
    COMPILED = True
except ImportError:  # pragma: no cover
    _step_c = _step
    run_limited, run_free_rec = _run_limited, _run_free_rec
    COMPILED = False
