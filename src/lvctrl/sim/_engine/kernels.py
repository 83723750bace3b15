"""The verifier's per-hold recursions: C (``_holds.c``, built at install), numba, or Python.

``z[j+1] = Phi_j z[j] + Gamma_j u[j]`` over a block of holds, with ``Phi_j = Phi0 + lam_j
(Phi1 - Phi0)`` and ``Gamma_j`` likewise (the block's end transitions interpolated, see
:func:`lvctrl.sim._engine.blocks.advance_block`), for many noise realisations (seeds) in one call,
and the same with the sampled force limiter (a limit per hold) for the seeds that reach it.  Each hold's
interpolated matrices are formed once and shared by every seed (``_hold``), so a
seed costs one state product and one record product per hold.  They are the one
Python-level loop of a verification (36 000 holds per design over 90 s).  They run as C
(``_holds.c``, an optional extension ``setup.py`` builds at install and this module loads
with ctypes: nothing to compile or load at run time), else compiled by numba (about 0.45 s
of import and first call per process, the compiled code cached on disk), else as the
plain-Python functions below, which are the reference the other two are tested against
(``tests/test_verify.py``); ``lvctrl.sim._engine.kernels.BACKEND`` says which runs.  Both
recursions take the same products in the same order, so a hold the limiter leaves alone
is advanced and recorded exactly as the free recursion does it, and a seed of a batch is
what it is alone, to the last bit.  The C recursion treats each hold's matrices as one (its
columns the transition, the force row, the mean-square factors and the record rows), formed row by
row in vector registers and used there at once by tiles of up to 8 seeds, every sum in the
reference's order (the same bits as the Python functions below); with C, :func:`block_runner`
gives a flight's runner of whole runs of blocks up to the next event, one call each (None
without C: the engine's block loop then runs in Python).

>>> BACKEND in ("c", "numba", "python")      # the compiled extension, numba, or numpy
True
"""

from __future__ import annotations

import functools

import numpy as np

from ...errors import InputError

__all__ = ["run_free_rec", "run_limited", "block_runner", "pack", "COMPILED", "BACKEND", "numba_kernels",
           "python_run_free_rec", "python_run_limited", "seeds_first"]


def _hold(w0, w1, phi0, dphi, gam0, dgam, p0, p1, p2, d0, dd, lz0, lz1, q0, q1,
          ph, ga, pr, lz, q):
    """The transitions of one hold at its place in the block (``w1`` = lam, ``w0`` = 1 - lam),
    shared by every seed: ``ph = phi0 + lam dphi`` and ``ga = gam0 + lam dgam`` (both
    transposed, ``[k, i]``), the mid-hold record rows ``pr`` ((n + m, r):
    ``p0 + lam (p1 + lam p2)``, the inputs' rows plus ``d0 + lam dd``), the limiter's mid-hold force rows
    ``lz = lz0 + lam lz1`` (state) and ``q = w0 q0 + w1 q1`` (inputs)."""
    n = ph.shape[0]
    m = ga.shape[0]
    r = pr.shape[1]
    for k in range(n):
        for i in range(n):
            ph[k, i] = phi0[k, i] + w1 * dphi[k, i]
    for k in range(m):
        for i in range(n):
            ga[k, i] = gam0[k, i] + w1 * dgam[k, i]
    for k in range(n + m):
        for i in range(r):
            pr[k, i] = p0[k, i] + w1 * (p1[k, i] + w1 * p2[k, i])
    for k in range(m):
        for i in range(r):
            pr[n + k, i] += d0[k, i] + w1 * dd[k, i]
    for i in range(n):
        lz[i] = lz0[i] + w1 * lz1[i]
    for k in range(m):
        q[k] = w0 * q0[k] + w1 * q1[k]


def _record(z, u, pr, out):
    """``out = [z, u] pr``: one seed's mid-hold record; sums in k order, rows innermost."""
    n = z.shape[0]
    r = out.shape[0]
    for i in range(r):
        out[i] = 0.0
    for k in range(n):
        zk = z[k]
        for i in range(r):
            out[i] += zk * pr[k, i]
    for k in range(u.shape[0]):
        uk = u[k]
        for i in range(r):
            out[i] += uk * pr[n + k, i]


def _force(z, u, lz, q):
    """The unlimited loop's mid-hold force ``lz z + q u``."""
    f = 0.0
    for i in range(z.shape[0]):
        f += lz[i] * z[i]
    for k in range(u.shape[0]):
        f += q[k] * u[k]
    return f


def _hold_factors(lam, cl, dc, cm):
    """The hold's mean-square factors, shared by every seed: ``cm = cl + lam dc`` from the
    block's left factors ``cl`` and their change to its end ``dc`` ((n + m, c), c = o G;
    :func:`lvctrl.sim._engine.hold.mean_square_rows`)."""
    for k in range(cm.shape[0]):
        for i in range(cm.shape[1]):
            cm[k, i] = cl[k, i] + lam * dc[k, i]


def _mean_squares(z, u, cm, aw, out):
    """One seed's continuous-time mean squares over a hold, ``out`` (o,): ``[z, u] cm``
    (:func:`_record` on the factors, into ``aw`` (c,)), squared and summed over each
    record's G columns."""
    _record_c(z, u, cm, aw)
    g = cm.shape[1] // out.shape[0]
    for i in range(out.shape[0]):
        out[i] = 0.0
    for i in range(cm.shape[1]):
        out[i // g] += aw[i] * aw[i]


def _inputs(w, sg, x, u):
    """``u = [w sg, x]``: one seed's held inputs in a hold, its noise draws ``w`` times the
    channels' gains ``sg`` and the inputs every seed shares ``x`` (thrust, drag, ...)."""
    p = w.shape[0]
    for k in range(p):
        u[k] = w[k] * sg[k]
    for k in range(x.shape[0]):
        u[p + k] = x[k]


def _head(z, npos):
    """The largest magnitude of the first ``npos`` states (the reduced positions), NaN if one
    of them is NaN."""
    top = 0.0
    for k in range(npos):
        a = abs(z[k])
        if not a <= top:  # a larger one, or NaN (which then stays)
            top = a
            if a != a:
                break
    return top


def _step(pg, z, u, y):
    """``z <- [z, u] pg`` for one seed, ``pg`` (n + m, n) the hold's transposed transitions
    ``[ph; ga]`` (:func:`_record` on them, ``y`` a work vector of the state's size)."""
    _record_c(z, u, pg, y)
    for i in range(z.shape[0]):
        z[i] = y[i]


def pack(phi0, dphi, gam0, dgam, p0, p1, p2, d0, dd, lz0, lz1, q0, q1) -> np.ndarray:
    """A block's constants in one C-ordered float64 buffer, the layout ``_unpack`` (and
    ``_holds.c``) read: ``phi0``, ``dphi`` (n, n) and ``gam0``, ``dgam`` (m, n) transposed
    (``[k, i]``), the record rows' coefficients in lam ``p0``, ``p1``, ``p2`` (n + m, r) and
    ``d0``, ``dd`` (m, r), the limiter's force rows ``lz0``, ``lz1`` (n) and ``q0``, ``q1`` (m),
    as ``_hold`` takes them.  Each may carry one leading axis, the blocks: then one row per
    block."""
    arrays = (phi0, dphi, gam0, dgam, p0, p1, p2, d0, dd, lz0, lz1, q0, q1)
    lead = np.shape(lz0)[:-1]
    sizes = [int(np.prod(np.shape(a)[len(lead):])) for a in arrays]
    out = np.empty(lead + (sum(sizes),))
    start = 0
    for a, size in zip(arrays, sizes):  # each (strided, transposed) array copied once, into place
        out[..., start:start + size].reshape(np.shape(a))[...] = a
        start += size
    return out


def _unpack(pk, n, m, r):
    """Views of the block constants in a :func:`pack` buffer."""
    o1 = n * n
    o2 = o1 + n * n
    o3 = o2 + m * n
    o4 = o3 + m * n
    o5 = o4 + (n + m) * r
    o6 = o5 + (n + m) * r
    o7 = o6 + (n + m) * r
    o8 = o7 + m * r
    o9 = o8 + m * r
    return (pk[:o1].reshape((n, n)), pk[o1:o2].reshape((n, n)), pk[o2:o3].reshape((m, n)),
            pk[o3:o4].reshape((m, n)), pk[o4:o5].reshape((n + m, r)), pk[o5:o6].reshape((n + m, r)),
            pk[o6:o7].reshape((n + m, r)), pk[o7:o8].reshape((m, r)), pk[o8:o9].reshape((m, r)),
            pk[o9:o9 + n], pk[o9 + n:o9 + 2 * n], pk[o9 + 2 * n:o9 + 2 * n + m],
            pk[o9 + 2 * n + m:o9 + 2 * n + 2 * m])


def _workspace(n, m, r):
    """One hold's work arrays: the transposed transitions ``pg = [ph; ga]`` (one (n + m, n)
    array, ``_hold`` fills its two parts), the record rows, the force rows, the step's
    and the inputs' vectors."""
    pg = np.empty((n + m, n))
    return pg, pg[:n], pg[n:], np.empty((n + m, r)), np.empty(n), np.empty(m), np.empty(n), np.empty(m)


def _block_setup(pk, n, m, r, msc):
    """A block's constants (``_unpack``) and one hold's work arrays (:func:`_workspace`,
    and the mean squares' ``aw``, ``cm``), as both recursions start."""
    phi0, dphi, gam0, dgam, p0, p1, p2, d0, dd, lz0, lz1, q0, q1 = _unpack_c(pk, n, m, r)
    pg, ph, ga, pr, lz, q, y, uj = _workspace_c(n, m, r)
    return (phi0, dphi, gam0, dgam, p0, p1, p2, d0, dd, lz0, lz1, q0, q1,
            pg, ph, ga, pr, lz, q, y, uj, np.empty(msc.shape[2]), np.empty((msc.shape[1], msc.shape[2])))


def _run_free_rec(pk, zt, w, sg, x, rec, ua, head, zs, msc, hms, npos=4):
    """Advance every seed over a block and record it.

    ``pk`` the block's constants (:func:`pack`); ``zt`` (N, n) the states (updated in
    place, returned); the held inputs ``u = [w sg, x]`` (:func:`_inputs`): ``w`` (N, L, p)
    each seed's noise draws, ``sg`` (L, p) their gains, ``x`` (L, m - p) the shared inputs;
    hold ``j`` sits at ``lam = (j + 1/2) / L`` in the block.  Fills, per seed and hold,
    ``rec`` (N, L, r) the record at mid-hold, ``ua`` (N, L) the unlimited loop's mid-hold
    force (the limiter compares it with its limit) and ``head`` (N, L) the largest
    magnitude of the first ``npos`` states (the reduced positions: 4 for the thesis's chain)
    at the hold's start (NaN if one is not finite);
    and, unless it is empty (shape (0, ...)), ``zs`` (N, L, n) the states at the holds'
    starts (for the records at several points per hold); unless ``msc`` (2, n + m, c), the
    block's mean-square factors at its two ends, has no columns, ``hms`` (N, L, o) each
    hold's mean squares (:func:`_mean_squares`).
    """
    seeds, n = zt.shape
    length = w.shape[1]
    m = w.shape[2] + x.shape[1]
    (phi0, dphi, gam0, dgam, p0, p1, p2, d0, dd, lz0, lz1, q0, q1,
     pg, ph, ga, pr, lz, q, y, uj, aw, cm) = _block_setup_c(pk, n, m, rec.shape[2], msc)
    keep = zs.shape[0] > 0
    squares = msc.shape[2] > 0
    for j in range(length):
        lam = (j + 0.5) / length
        _hold_c(1.0 - lam, lam, phi0, dphi, gam0, dgam, p0, p1, p2, d0, dd, lz0, lz1,
                q0, q1, ph, ga, pr, lz, q)
        if squares:
            _hold_factors_c(lam, msc[0], msc[1], cm)
        for s in range(seeds):
            z = zt[s]
            if keep:
                zs[s, j] = z
            _inputs_c(w[s, j], sg[j], x[j], uj)
            _record_c(z, uj, pr, rec[s, j])
            if squares:
                _mean_squares_c(z, uj, cm, aw, hms[s, j])
            ua[s, j] = _force_c(z, uj, lz, q)
            head[s, j] = _head_c(z, npos)
            _step_c(pg, z, uj, y)
    return zt


def _run_limited(pk, z, zs, w, sg, x, limits, phi_s0, gam_s0, phi_s1, gam_s1, rec, sat, msc, hms):
    """One seed over a block with the sampled limiter (see
    :func:`lvctrl.sim._engine.blocks.advance_block`): the arguments as :func:`_run_free_rec`
    takes them for one seed (``z`` (n,), ``w`` (L, p), ``rec`` (L, r)), and ``zs`` (L, n) the
    states at the holds' starts, ``limits`` (L,) and the saturated-hold transitions
    ``phi_s*`` (n, n), ``gam_s*`` (n, m + 1) (not transposed: the force held as the last
    input), ``msc`` and ``hms`` (L, o) as there.  A hold whose mid-hold force passes its
    limit is flagged in ``sat`` and advanced with the limit held; its record and mean
    squares (written here as if unlimited) are the caller's to redo."""
    n = z.shape[0]
    length = w.shape[0]
    m = w.shape[1] + x.shape[1]
    (phi0, dphi, gam0, dgam, p0, p1, p2, d0, dd, lz0, lz1, q0, q1,
     pg, ph, ga, pr, lz, q, y, uj, aw, cm) = _block_setup_c(pk, n, m, rec.shape[1], msc)
    u5 = np.empty(m + 1)
    squares = msc.shape[2] > 0
    for j in range(length):
        lam = (j + 0.5) / length
        _hold_c(1.0 - lam, lam, phi0, dphi, gam0, dgam, p0, p1, p2, d0, dd, lz0, lz1,
                q0, q1, ph, ga, pr, lz, q)
        _inputs_c(w[j], sg[j], x[j], uj)
        zs[j] = z
        _record_c(z, uj, pr, rec[j])
        if squares:
            _hold_factors_c(lam, msc[0], msc[1], cm)
            _mean_squares_c(z, uj, cm, aw, hms[j])
        f = _force_c(z, uj, lz, q)
        if abs(f) > limits[j]:
            sat[j] = True
            u5[:m] = uj
            u5[m] = limits[j] if f > 0 else -limits[j]
            a = phi_s0 @ z + gam_s0 @ u5
            b = phi_s1 @ z + gam_s1 @ u5
            for i in range(n):
                z[i] = (1.0 - lam) * a[i] + lam * b[i]
        else:
            _step_c(pg, z, uj, y)
    return z


def seeds_first(one_seed):
    """``_run_limited`` (or its compiled twin ``one_seed``) for several seeds: the arrays
    with the seeds first (``z`` (S, n), ``zs`` (S, L, n), ``w`` (S, L, p), ``limits`` and
    ``sat`` (S, L), ``rec`` (S, L, r), ``hms`` (S, L, o)), each seed as alone."""

    def run_limited(pk, z, zs, w, sg, x, limits, phi_s0, gam_s0, phi_s1, gam_s1, rec, sat, msc, hms,
                    head=None, npos=0):
        for s in range(z.shape[0]):
            z[s] = one_seed(pk, z[s], zs[s], w[s], sg, x, limits[s], phi_s0, gam_s0, phi_s1, gam_s1, rec[s],
                            sat[s], msc, hms[s] if msc.shape[2] else hms)
        if head is not None:  # each hold's largest |z| of the first npos states at its start
            head[...] = np.max(np.abs(zs[:, :, :npos]), axis=2)
        return z

    return run_limited


#: the plain-Python recursions (what runs without a compiler; the tests compare them):
#: ``python_run_limited`` one seed, :func:`run_limited` with the seeds first
python_run_limited, python_run_free_rec = _run_limited, _run_free_rec
_hold_c, _record_c, _force_c, _inputs_c, _head_c, _step_c = _hold, _record, _force, _inputs, _head, _step
_unpack_c, _workspace_c, _mean_squares_c, _hold_factors_c = _unpack, _workspace, _mean_squares, _hold_factors
_block_setup_c = _block_setup


def numba_kernels():
    """``(run_free_rec, run_limited)`` compiled by numba (cached on disk), or None without
    numba.  The fallback when the C extension was not built: numba's first call in a
    process costs about 0.3 s (its compiler and the cached code loaded), the C one nothing."""
    global _hold_c, _record_c, _force_c, _inputs_c, _head_c, _step_c, _unpack_c, _workspace_c
    global _mean_squares_c, _hold_factors_c, _block_setup_c
    try:
        from numba import njit
    except ImportError:  # pragma: no cover
        return None
    helper = njit(cache=True, inline="always")
    _hold_c, _record_c, _force_c = helper(_hold), helper(_record), helper(_force)
    _inputs_c, _head_c, _step_c = helper(_inputs), helper(_head), helper(_step)
    _unpack_c, _workspace_c = helper(_unpack), helper(_workspace)
    _mean_squares_c, _hold_factors_c = helper(_mean_squares), helper(_hold_factors)
    _block_setup_c = helper(_block_setup)
    return njit(cache=True)(_run_free_rec), seeds_first(njit(cache=True)(_run_limited))


#: the version of ``_holds.c``'s interface this module calls (its ``LV_ABI_VERSION``)
_ABI_VERSION = 12


def _c_library():
    """The built ``_holds`` extension (``setup.py``) loaded with ctypes, or None."""
    import ctypes
    import importlib.machinery
    from pathlib import Path

    here = Path(__file__).resolve().parent
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = here / f"_holds{suffix}"
        if path.is_file():
            try:
                lib = ctypes.CDLL(str(path))
                lib.lv_abi_version.restype = ctypes.c_int
                if lib.lv_abi_version() != _ABI_VERSION:
                    return None  # an older build: its arguments are not these
            except (OSError, AttributeError):  # pragma: no cover - a broken build: fall back
                return None
            i, l_, p = ctypes.c_int, ctypes.c_long, ctypes.c_void_p
            lib.lv_run_free_rec.argtypes = [i] * 6 + [p, p, p, l_, p, p, p, l_, p, p, p, l_, i, i, p, p, l_, i]
            lib.lv_run_free_rec.restype = i
            lib.lv_run_limited.argtypes = [i] * 6 + [p] * 13 + [i, i, p, p, p, i]
            lib.lv_run_limited.restype = i
            lib.lv_run_blocks.argtypes = [i] * 5 + [l_, i, i, p, p, l_, p, p, l_, p, p, p, i, i, p, p, p,
                                                    ctypes.c_double, i, p, p, p]
            lib.lv_run_blocks.restype = i
            return lib
    return None


def _ptr(a: np.ndarray, name: str) -> int:
    if a.dtype != np.float64 or not a.flags.c_contiguous:
        raise InputError(f"{name}: the C recursion needs a C-contiguous float64 array")
    return a.ctypes.data


def _seed_rows(a: np.ndarray, name: str) -> tuple[int, int]:
    """Pointer and seed stride (in elements) of a (N, L, k) float64 array whose rows are
    contiguous (a view of whole flights, ``draws[:, b:e]``)."""
    k = a.shape[2]
    if a.dtype != np.float64 or a.strides[2] != 8 or (a.shape[1] > 1 and a.strides[1] != 8 * k) \
            or a.strides[0] % 8:
        raise InputError(f"{name}: the C recursion needs float64 rows, contiguous within a seed")
    return a.ctypes.data, a.strides[0] // 8


def _c_block_runner(lib, starts, packs, z, w, sg, x, rec, msc, hms, limits, bound, npos, free=None):
    """``block_runner`` (this with the C library ``lib``): ``run(b0, b1)``, which flies blocks
    ``b0 .. b1 - 1`` by the free recursion in one call for every seed (``_holds.c``'s
    ``lv_run_blocks``) until one needs more (a force near its limit, a head past ``bound``, a
    state not finite): that one is undone and its index returned (``b1`` when every block is
    done).  The arrays are checked and their addresses taken once, for every run
    of the flight (the runner keeps them alive).  Whole-flight arrays: ``starts`` (blocks + 1,)
    int64 hold indices, ``packs`` (blocks, size), ``z`` (N, n) updated in place, ``w`` (N, holds,
    p), ``sg`` (holds, p), ``x`` (holds, q), ``rec`` (N, holds, r), ``msc`` (blocks, 2, n + m, c)
    or None, ``hms`` (N, holds, o) or None, ``limits`` (N, holds) or None.  The undone block is
    left flown freely: its records in ``rec`` and ``hms``, and with ``free`` ``(z_end (N, n), ua,
    head)`` (``ua``, ``head`` C-contiguous, at least N times the longest block's holds), its end
    states and, in their first N L entries as (N, L), its holds' unlimited forces and heads (what
    :func:`run_free_rec` gives)."""
    seeds, n = z.shape
    holds, pw = w.shape[1], w.shape[2]
    w_ptr, w_stride = _seed_rows(w, "w")
    if starts.dtype != np.int64 or not starts.flags.c_contiguous:
        raise InputError("starts: the C recursion needs C-contiguous int64 hold indices")
    if rec.shape[:2] != (seeds, holds) or not rec.flags.c_contiguous:
        raise InputError("rec: the C recursion needs a C-contiguous (seeds, holds, r) array")
    cols = 0 if msc is None else msc.shape[3]
    if cols and (hms.shape[:2] != (seeds, holds) or not hms.flags.c_contiguous):
        raise InputError("hms: the C recursion needs a C-contiguous (seeds, holds, o) array")
    if limits is not None and (limits.shape != (seeds, holds) or not limits.flags.c_contiguous):
        raise InputError("limits: the C recursion needs a C-contiguous (seeds, holds) array")
    head = (seeds, n, pw, x.shape[1], rec.shape[2], holds)
    tail = (starts.ctypes.data, _ptr(packs, "packs"), packs.shape[1], _ptr(z, "z"), w_ptr, w_stride,
            _ptr(sg, "sg"), _ptr(x, "x"), rec.ctypes.data, cols, cols // hms.shape[2] if cols else 0,
            _ptr(msc, "msc") if cols else None, hms.ctypes.data if cols else None,
            None if limits is None else _ptr(limits, "limits"), float(bound), npos,
            *((None,) * 3 if free is None else (_ptr(free[0], "z_end"), _ptr(free[1], "ua"),
                                                _ptr(free[2], "head"))))
    kept = (starts, packs, z, w, sg, x, rec, msc, hms, limits, free)  # what the addresses point into
    call = lib.lv_run_blocks

    def run(b0: int, b1: int) -> int:
        done = call(*head, b0, b1, *tail)
        if done < 0:  # pragma: no cover
            raise MemoryError("the C recursion could not allocate its work space")
        return done

    run.kept = kept
    return run


def _c_kernels(lib):
    """``(run_free_rec, run_limited)`` calling the C library: the signatures of
    :func:`_run_free_rec` and :func:`_run_limited`, the same arithmetic."""

    def run_free_rec(pk, zt, w, sg, x, rec, ua, head, zs, msc, hms, npos=4):
        seeds, n = zt.shape
        length, pw = w.shape[1], w.shape[2]
        if seeds == 0 or length == 0:
            return zt
        w_ptr, w_stride = _seed_rows(w, "w")
        rec_ptr, rec_stride = _seed_rows(rec, "rec")
        zs_ptr, zs_stride = _seed_rows(zs, "zs") if zs.shape[0] else (None, 0)
        cols = msc.shape[2]
        hms_ptr, hms_stride = _seed_rows(hms, "hms") if cols else (None, 0)
        c = np.ascontiguousarray
        status = lib.lv_run_free_rec(
            seeds, n, pw, x.shape[1], rec.shape[2], length, _ptr(pk, "pack"), _ptr(zt, "zt"), w_ptr,
            w_stride, _ptr(c(sg), "sg"), _ptr(c(x), "x"), rec_ptr, rec_stride, _ptr(ua, "ua"),
            _ptr(head, "head"), zs_ptr, zs_stride, cols, cols // hms.shape[2] if cols else 0,
            _ptr(msc, "msc") if cols else None, hms_ptr, hms_stride, npos)
        if status:  # pragma: no cover
            raise MemoryError("the C recursion could not allocate its work space")
        return zt

    def run_limited(pk, z, zs, w, sg, x, limits, phi_s0, gam_s0, phi_s1, gam_s1, rec, sat, msc, hms,
                    head=None, npos=0):
        seeds, length = w.shape[0], w.shape[1]
        if seeds == 0 or length == 0:
            return z
        if sat.dtype != np.bool_ or not sat.flags.c_contiguous:
            raise InputError("sat: the C recursion needs a C-contiguous bool array")
        if head is not None and head.shape != (seeds, length):
            raise InputError(f"head: got shape {head.shape}; allowed: ({seeds}, {length})")
        c = np.ascontiguousarray
        arrays = [pk, z, zs, w, c(sg), c(x), limits, c(phi_s0), c(gam_s0), c(phi_s1), c(gam_s1), rec]
        cols = msc.shape[2]
        status = lib.lv_run_limited(seeds, z.shape[1], w.shape[2], x.shape[1], rec.shape[2], length,
                                    *(_ptr(a, "arrays") for a in arrays), sat.ctypes.data, cols,
                                    cols // hms.shape[2] if cols else 0, _ptr(msc, "msc") if cols else None,
                                    _ptr(hms, "hms") if cols else None,
                                    None if head is None else _ptr(head, "head"), npos)
        if status:  # pragma: no cover
            raise MemoryError("the C recursion could not allocate its work space")
        return z

    return run_free_rec, run_limited, functools.partial(_c_block_runner, lib)


_LIB = _c_library()
if _LIB is not None:
    run_free_rec, run_limited, block_runner = _c_kernels(_LIB)
    BACKEND = "c"
else:  # pragma: no cover - exercised whichever way the machine has it
    block_runner = None  # the block loop runs in Python (engine.Stepper._run_blocks)
    _compiled = numba_kernels()
    if _compiled is not None:
        run_free_rec, run_limited = _compiled
        BACKEND = "numba"
    else:
        run_free_rec, run_limited = _run_free_rec, seeds_first(_run_limited)
        BACKEND = "python"
#: whether the recursions run compiled (C, or numba), not as plain Python
COMPILED = BACKEND != "python"
