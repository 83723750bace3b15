"""The verifier's per-hold recursions, compiled with numba when it is available.

``z[j+1] = (Phi0 + lam_j (Phi1 - Phi0)) z[j] + g_j`` over a block of holds, and
the same with the sampled force limiter (a limit per hold).  They are the one Python-level loop of
a verification (36 000 holds per design over 90 s); numba runs them at C speed,
the plain-Python versions (identical arithmetic) are the fallback.
"""

from __future__ import annotations

import numpy as np

__all__ = ["run_free", "run_limited", "COMPILED"]


def _run_free(phi0, dphi, gu, lam, z, zs):
    n = z.shape[0]
    for j in range(gu.shape[0]):
        zs[j] = z
        y0 = phi0 @ z
        y1 = dphi @ z
        for i in range(n):
            z[i] = y0[i] + lam[j] * y1[i] + gu[j, i]
    return z


def _run_limited(phi0, dphi, gu, lam, z, zs, lz_h0, lz_h1, gh, lu, limits, phi_s0, gam_s0,
                 phi_s1, gam_s1, u, sat):
    n = z.shape[0]
    m = u.shape[1]
    u5 = np.empty(m + 1)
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
            y0 = phi0 @ z
            y1 = dphi @ z
            for i in range(n):
                z[i] = y0[i] + lam[j] * y1[i] + gu[j, i]
    return z


try:  # pragma: no cover - exercised whichever way the machine has it
    from numba import njit

    run_free = njit(cache=True)(_run_free)
    run_limited = njit(cache=True)(_run_limited)
    COMPILED = True
except ImportError:  # pragma: no cover
    run_free, run_limited = _run_free, _run_limited
    COMPILED = False

#: The plain-Python versions, for tests that check the compiled ones against them.
python_run_free, python_run_limited = _run_free, _run_limited
