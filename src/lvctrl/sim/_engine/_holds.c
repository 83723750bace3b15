/* The verifier's per-hold recursions in C (lvctrl.sim._engine.kernels loads them with ctypes).
 *
 * The same arithmetic, in the same order, as the Python/numba recursions in
 * kernels.py (_hold, _inputs, _record, _force, _step, _run_free_rec, _run_limited):
 * each hold's interpolated transitions are formed once and applied to every seed,
 *
 *   z[j+1] = Phi_j z[j] + Gamma_j u[j],   Phi_j = Phi0 + lam_j dPhi,
 *   Gamma_j = Gamma0 + lam_j dGamma,   u[j] = [w[j] sg[j], x[j]],
 *
 * with the mid-hold record [z, u] P_j and the unlimited loop's mid-hold force, and each
 * hold's continuous-time mean squares sum_g' ([z, u] (C_L + lam_j dC))_(o g + g')^2
 * (engine.mean_square_rows: C_L, C_E the factors at the block's ends, G columns per record).
 * Phi0, dPhi, Gamma0, Gamma1 come transposed ([k][i]); every array is C-contiguous
 * except over seeds, where w and rec take a stride (they are views of whole flights).
 * Built by setup.py as an optional extension; the module init below only lets the
 * platform's extension machinery build and name it. */

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#if defined(_WIN32)
#define LV_EXPORT __declspec(dllexport)
#define restrict __restrict
#else
#define LV_EXPORT __attribute__((visibility("default")))
#endif

#define LV_ABI_VERSION 9

/* one hold's products, fused: every seed's state and inputs v = [z, u] (n + m) times one matrix
 * W (n + m, ldw) of the hold, each column's sum 0 + v_0 W_0 + v_1 W_1 + ... in the order of the
 * reference (the products commute, the sums keep their order, so the bits are those of the
 * separate products of kernels.py).  W's columns are three sections, each padded with zeros to a
 * multiple of 8: [0, wt) the transition [Phi_j; Gamma_j]^T (n) and the force row in column n,
 * [wt, wt + wr) the record rows (r), [wt + wr, ldw) the mean-square factors (c).  The row v W is
 * every product of the hold, over groups of 8 columns, up to 8 groups held in registers.
 *
 * A hold forms W by one flat loop, W = A + lam (B + lam Q) (the record rows' quadratic in lam,
 * Q zero in the other sections), the input rows plus D + lam dD, then the force column.  Where Q
 * is zero this is A + lam B exactly but for the sign of a zero entry (B + lam 0 turns a -0 into
 * +0), which no product sees: a column's sum starts from +0 and x + (+-0) is x, +0 + (+-0) is +0. */
#if defined(__GNUC__) || defined(__clang__)
typedef double v8d __attribute__((vector_size(64)));
#define LV_VECTOR 1
#endif

typedef struct {
    int n, m, r, c, g, wt, wr, ldw;
    double *w;                 /* the hold's W (n + m, ldw) */
    double *a, *b, *q;         /* the block's, (n + m, ldw): W = a + lam (b + lam q) */
    double *d0, *dd;           /* (m, ldw): the input rows' d0 + lam dd */
    const double *lz0, *lz1, *q0, *q1;
    double *v, *acc;           /* v (n + m), acc (ldw) */
} hold_t;

static int round8(int k) { return (k + 7) / 8 * 8; }

/* 64-byte aligned memory (W's rows are read as whole vectors), and its release */
static void *aligned64(size_t bytes) {
#if defined(_WIN32)
    return _aligned_malloc(bytes, 64);
#else
    void *buf = NULL;
    return posix_memalign(&buf, 64, bytes) ? NULL : buf;
#endif
}

static void aligned_free(void *buf) {
#if defined(_WIN32)
    _aligned_free(buf);
#else
    free(buf);
#endif
}

static void pad(const double *src, int rows, int cols, int ldw, double *dst) {
    for (int k = 0; k < rows; k++)
        memcpy(dst + (size_t)k * ldw, src + (size_t)k * cols, (size_t)cols * sizeof(double));
}

/* the block's constants, packed by kernels.pack in this order: Phi0^T, dPhi^T (n, n),
 * Gamma0^T, dGamma^T (m, n), P0, P1, P2 (n + m, r: the record rows P0 + lam (P1 + lam P2)),
 * D0, dD (m, r), lz0, lz1 (n), q0, q1 (m); hold j of a block of L sits at lam = (j + 1/2) / L;
 * msc the mean-square factors at the block's start and their change to its end, (n + m, c)
 * each (unread when c is 0); laid out as W's sections */
static int hold_alloc(hold_t *h, int n, int m, int r, int c, int g) {
    int nm = n + m;
    h->n = n, h->m = m, h->r = r, h->c = c, h->g = g;
    h->wt = round8(n + 1), h->wr = round8(r);
    h->ldw = h->wt + h->wr + round8(c);
    size_t cell = (size_t)nm * h->ldw, size = 4 * cell + (size_t)2 * m * h->ldw + round8(nm) + h->ldw;
    void *buf = aligned64(size * sizeof(double));
    if (buf == NULL) return -1;
    memset(buf, 0, size * sizeof(double));
    h->w = (double *)buf;
    h->a = h->w + cell, h->b = h->a + cell, h->q = h->b + cell;
    h->d0 = h->q + cell, h->dd = h->d0 + (size_t)m * h->ldw;
    h->acc = h->dd + (size_t)m * h->ldw, h->v = h->acc + h->ldw;
    return 0;
}

/* a block's constants into h (the padding left zero by hold_alloc stays zero) */
static void hold_load(hold_t *h, const double *pack, const double *msc) {
    int n = h->n, m = h->m, r = h->r, c = h->c, nm = n + m;
    const double *phi0 = pack, *dphi = phi0 + (size_t)n * n, *gam0 = dphi + (size_t)n * n;
    const double *dgam = gam0 + (size_t)m * n, *p0 = dgam + (size_t)m * n, *p1 = p0 + (size_t)nm * r;
    const double *p2 = p1 + (size_t)nm * r, *d0 = p2 + (size_t)nm * r, *dd = d0 + (size_t)m * r;
    h->lz0 = dd + (size_t)m * r, h->lz1 = h->lz0 + n, h->q0 = h->lz1 + n, h->q1 = h->q0 + m;
    size_t rn = (size_t)n * h->ldw;
    pad(phi0, n, n, h->ldw, h->a), pad(gam0, m, n, h->ldw, h->a + rn);
    pad(dphi, n, n, h->ldw, h->b), pad(dgam, m, n, h->ldw, h->b + rn);
    pad(p0, nm, r, h->ldw, h->a + h->wt), pad(p1, nm, r, h->ldw, h->b + h->wt), pad(p2, nm, r, h->ldw, h->q + h->wt);
    pad(d0, m, r, h->ldw, h->d0 + h->wt), pad(dd, m, r, h->ldw, h->dd + h->wt);
    if (c > 0) {
        int o = h->wt + h->wr;
        pad(msc, nm, c, h->ldw, h->a + o), pad(msc + (size_t)nm * c, nm, c, h->ldw, h->b + o);
    }
}

/* the products of one hold, shared by every seed (kernels._hold and kernels._hold_factors):
 * ph = phi0 + lam dphi, ga = gam0 + lam dgam, the record rows p0 + lam (p1 + lam p2) (the
 * inputs' rows plus d0 + lam dd), the mean-square factors cl + lam dc, the force row
 * lz0 + lam lz1 (state), w0 q0 + w1 q1 (inputs) */
static void hold(double w0, double w1, hold_t *h) {
    int n = h->n, m = h->m, ldw = h->ldw;
    size_t k, cell = (size_t)(n + m) * ldw, rn = (size_t)n * ldw;
    double *restrict w = h->w;
    const double *restrict a = h->a, *restrict b = h->b, *restrict q = h->q, *restrict d0 = h->d0,
                           *restrict dd = h->dd;
    for (k = 0; k < cell; k++) w[k] = a[k] + w1 * (b[k] + w1 * q[k]);
    for (k = 0; k < (size_t)m * ldw; k++) w[rn + k] += d0[k] + w1 * dd[k];
    for (k = 0; k < (size_t)n; k++) w[k * ldw + n] = h->lz0[k] + w1 * h->lz1[k];
    for (k = 0; k < (size_t)m; k++) w[(n + k) * ldw + n] = w0 * h->q0[k] + w1 * h->q1[k];
}

#ifdef LV_VECTOR
/* acc[j0 .. j0 + 8 NB) = v W over those columns, NB groups of 8 held in registers */
#define LV_COLUMNS(NB)                                                                          \
    static void columns##NB(const double *restrict v, int nm, const double *restrict w, int ldw, \
                            int j0, double *restrict acc) {                                     \
        v8d a[NB];                                                                              \
        for (int b = 0; b < NB; b++) a[b] = (v8d){0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};       \
        for (int k = 0; k < nm; k++) {                                                          \
            const v8d *row = (const v8d *)(w + (size_t)k * ldw + j0);                           \
            double vk = v[k];                                                                   \
            for (int b = 0; b < NB; b++) a[b] += vk * row[b];                                   \
        }                                                                                       \
        for (int b = 0; b < NB; b++) ((v8d *)(acc + j0))[b] = a[b];                             \
    }
LV_COLUMNS(8)
LV_COLUMNS(4)
LV_COLUMNS(2)
LV_COLUMNS(1)
#endif

/* acc = v W (every column's sum in k order, from +0) */
static void products(const hold_t *h, const double *restrict v, double *restrict acc) {
    int nm = h->n + h->m, ldw = h->ldw;
#ifdef LV_VECTOR
    int j = 0;
    for (; j + 64 <= ldw; j += 64) columns8(v, nm, h->w, ldw, j, acc);
    if (j + 32 <= ldw) columns4(v, nm, h->w, ldw, j, acc), j += 32;
    if (j + 16 <= ldw) columns2(v, nm, h->w, ldw, j, acc), j += 16;
    if (j + 8 <= ldw) columns1(v, nm, h->w, ldw, j, acc);
#else
    for (int i = 0; i < ldw; i++) acc[i] = 0.0;
    for (int k = 0; k < nm; k++) {
        const double *row = h->w + (size_t)k * ldw;
        double vk = v[k];
        for (int i = 0; i < ldw; i++) acc[i] += vk * row[i];
    }
#endif
}

static void inputs(const double *w, const double *sg, const double *x, int p, int q, double *u) {
    for (int k = 0; k < p; k++) u[k] = w[k] * sg[k];
    for (int k = 0; k < q; k++) u[p + k] = x[k];
}

/* the hold's mean squares of one seed (kernels._mean_squares) from its factor products a (c):
 * squared and summed over the g columns of each record */
static void squares(const double *restrict a, int c, int g, double *restrict out) {
    for (int i = 0; i < c / g; i++) out[i] = 0.0;
    for (int i = 0; i < c; i++) out[i / g] += a[i] * a[i];
}

/* the largest |z[k]| of the first npos (the reduced positions), NaN if one is NaN (kernels: the head) */
static double head_of(const double *z, int npos) {
    double top = 0.0;
    for (int k = 0; k < npos; k++) {
        double a = fabs(z[k]);
        if (!(a <= top)) {
            top = a;
            if (a != a) break;
        }
    }
    return top;
}

/* one seed's hold: v = [z, u] from its draws, acc = v W, its record, mean squares and force
 * written; returns the force (the caller steps z: acc[0 .. n) is the unlimited step) */
static double seed_hold(hold_t *h, const double *z, const double *w, const double *sg, const double *x, int p,
                        double *rec, double *hms) {
    int n = h->n, m = h->m;
    memcpy(h->v, z, (size_t)n * sizeof(double));
    inputs(w, sg, x, p, m - p, h->v + n);
    products(h, h->v, h->acc);
    memcpy(rec, h->acc + h->wt, (size_t)h->r * sizeof(double));
    if (h->c > 0) squares(h->acc + h->wt + h->wr, h->c, h->g, hms);
    return h->acc[n];
}

/* the free recursion over one block of ``length`` holds whose constants h holds (kernels._run_free_rec) */
static void free_block(hold_t *h, int seeds, int p, int q, int length, double *zt, const double *w, long w_stride,
                       const double *sg, const double *x, double *rec, long rec_stride, double *ua, double *head,
                       double *zs, long zs_stride, double *hms, long hms_stride, int npos) {
    int n = h->n, r = h->r, o = h->c > 0 ? h->c / h->g : 0;
    for (int j = 0; j < length; j++) {
        double lam = (j + 0.5) / length;
        hold(1.0 - lam, lam, h);
        for (int s = 0; s < seeds; s++) {
            double *z = zt + (size_t)s * n;
            if (zs != NULL) memcpy(zs + (size_t)s * zs_stride + (size_t)j * n, z, (size_t)n * sizeof(double));
            ua[(size_t)s * length + j] = seed_hold(h, z, w + (size_t)s * w_stride + (size_t)j * p,
                                                   sg + (size_t)j * p, x + (size_t)j * q, p,
                                                   rec + (size_t)s * rec_stride + (size_t)j * r,
                                                   hms + (size_t)s * hms_stride + (size_t)j * o);
            head[(size_t)s * length + j] = head_of(z, npos);
            memcpy(z, h->acc, (size_t)n * sizeof(double));
        }
    }
}

LV_EXPORT int lv_run_free_rec(int seeds, int n, int p, int q, int r, int length, const double *pack,
                              double *zt, const double *w, long w_stride, const double *sg, const double *x,
                              double *rec, long rec_stride, double *ua, double *head, double *zs,
                              long zs_stride, int c, int g, const double *msc, double *hms, long hms_stride,
                              int npos) {
    hold_t h;
    if (hold_alloc(&h, n, p + q, r, c, g)) return -1;
    hold_load(&h, pack, msc);
    free_block(&h, seeds, p, q, length, zt, w, w_stride, sg, x, rec, rec_stride, ua, head, zs, zs_stride, hms,
               hms_stride, npos);
    aligned_free(h.w);
    return 0;
}

/* a run of blocks (engine.Stepper._run_blocks): blocks b0 .. b1 - 1, block b the holds starts[b] ..
 * starts[b + 1] - 1, each advanced by the free recursion for every seed as long as none needs more:
 * a block in which a seed's unlimited mid-hold force passes (1 - 1e-9) times its limit (limits
 * (seeds, holds), NULL for none), or a seed's head (its largest reduced position at a hold's start)
 * is not <= bound, or whose end state is not finite, is undone (the states put back as they were
 * at its start) and the run ends before it, for the caller to fly.  Whole-flight arrays over
 * ``holds``: z (seeds, n), w (seeds, holds, p) with the seed stride w_stride, sg (holds, p),
 * x (holds, q), rec (seeds, holds, r) and hms (seeds, holds, c / g), C-contiguous; the blocks'
 * constants packs (blocks, pack_size) and msc (blocks, 2, n + m, c).  Returns the first block not
 * done (b1 when all are), or -1 if out of memory. */
LV_EXPORT int lv_run_blocks(int seeds, int n, int p, int q, int r, long holds, int b0, int b1,
                            const int64_t *starts, const double *packs, long pack_size, double *z,
                            const double *w, long w_stride, const double *sg, const double *x, double *rec, int c,
                            int g, const double *msc, double *hms, const double *limits, double bound, int npos) {
    int m = p + q, o = c > 0 ? c / g : 0, b;
    int64_t longest = 1;
    for (b = b0; b < b1; b++)
        if (starts[b + 1] - starts[b] > longest) longest = starts[b + 1] - starts[b];
    double *work = (double *)malloc(((size_t)2 * seeds * longest + (size_t)seeds * n) * sizeof(double));
    hold_t h;
    if (work == NULL) return -1;
    if (hold_alloc(&h, n, m, r, c, g)) {
        free(work);
        return -1;
    }
    double *ua = work, *head = ua + (size_t)seeds * longest, *z0 = head + (size_t)seeds * longest;
    for (b = b0; b < b1; b++) {
        int64_t k0 = starts[b], length = starts[b + 1] - k0;
        hold_load(&h, packs + (size_t)b * pack_size, c > 0 ? msc + (size_t)b * 2 * (n + m) * c : NULL);
        memcpy(z0, z, (size_t)seeds * n * sizeof(double));
        free_block(&h, seeds, p, q, (int)length, z, w + (size_t)k0 * p, w_stride, sg + (size_t)k0 * p,
                   x + (size_t)k0 * q, rec + (size_t)k0 * r, holds * r, ua, head, NULL, 0,
                   hms == NULL ? NULL : hms + (size_t)k0 * o, holds * o, npos);
        int clean = 1;
        for (int s = 0; s < seeds && clean; s++) {
            const double *zs = z + (size_t)s * n, *us = ua + (size_t)s * length, *hs = head + (size_t)s * length;
            for (int64_t j = 0; j < length && clean; j++) {
                if (!(hs[j] <= bound)) clean = 0;
                if (limits != NULL && fabs(us[j]) > limits[(size_t)s * holds + k0 + j] * (1.0 - 1e-9)) clean = 0;
            }
            for (int i = 0; i < n && clean; i++)
                if (!isfinite(zs[i])) clean = 0;
        }
        if (!clean) {
            memcpy(z, z0, (size_t)seeds * n * sizeof(double));
            break;
        }
    }
    aligned_free(h.w);
    free(work);
    return b;
}

/* the sampled limiter over a block for the seeds that reach their limit (kernels._run_limited of
 * each): every array has the seeds first and is C-contiguous, z (seeds, n), zs (seeds, L, n),
 * w (seeds, L, p), limits and sat (seeds, L), rec (seeds, L, r), hms (seeds, L, c / g); each
 * hold's transitions are formed once for all of them, each seed's sums in _run_limited's order */
LV_EXPORT int lv_run_limited(int seeds, int n, int p, int q, int r, int length, const double *pack, double *z,
                             double *zs, const double *w, const double *sg, const double *x, const double *limits,
                             const double *phi_s0, const double *gam_s0, const double *phi_s1,
                             const double *gam_s1, double *rec, unsigned char *sat, int c, int g,
                             const double *msc, double *hms) {
    int m = p + q, o = c > 0 ? c / g : 0;
    hold_t h;
    if (hold_alloc(&h, n, m, r, c, g)) return -1;
    hold_load(&h, pack, msc);
    double *u5 = (double *)malloc((size_t)(m + 1 + n) * sizeof(double));
    if (u5 == NULL) {
        aligned_free(h.w);
        return -1;
    }
    double *y = u5 + m + 1;
    for (int j = 0; j < length; j++) {
        double lam = (j + 0.5) / length;
        hold(1.0 - lam, lam, &h);
        for (int s = 0; s < seeds; s++) {
            double *zz = z + (size_t)s * n;
            size_t sj = (size_t)s * length + j;
            memcpy(zs + sj * n, zz, (size_t)n * sizeof(double));
            double f = seed_hold(&h, zz, w + sj * p, sg + (size_t)j * p, x + (size_t)j * q, p, rec + sj * r,
                                 hms + sj * o);
            if (fabs(f) > limits[sj]) {
                sat[sj] = 1;
                memcpy(u5, h.v + n, (size_t)m * sizeof(double));
                u5[m] = f > 0 ? limits[sj] : -limits[sj];
                double w0 = 1.0 - lam, w1 = lam;
                for (int i = 0; i < n; i++) {  /* (1 - lam)(Phi_s0 z + G_s0 u5) + lam (Phi_s1 z + G_s1 u5) */
                    double a = 0.0, b = 0.0;
                    for (int k = 0; k < n; k++) {
                        a += phi_s0[(size_t)i * n + k] * zz[k];
                        b += phi_s1[(size_t)i * n + k] * zz[k];
                    }
                    for (int k = 0; k <= m; k++) {
                        a += gam_s0[(size_t)i * (m + 1) + k] * u5[k];
                        b += gam_s1[(size_t)i * (m + 1) + k] * u5[k];
                    }
                    y[i] = w0 * a + w1 * b;
                }
                memcpy(zz, y, (size_t)n * sizeof(double));
            } else {
                memcpy(zz, h.acc, (size_t)n * sizeof(double));
            }
        }
    }
    free(u5);
    aligned_free(h.w);
    return 0;
}

/* the interface's version: kernels.py loads the library only if it is the one it was written for
 * (a library left from an older build would otherwise be called with the wrong arguments) */
LV_EXPORT int lv_abi_version(void) { return LV_ABI_VERSION; }

static struct PyModuleDef holds_module = {PyModuleDef_HEAD_INIT, "_holds",
                                          "lvctrl's per-hold recursions (called through ctypes).", -1, NULL};

PyMODINIT_FUNC PyInit__holds(void) { return PyModule_Create(&holds_module); }
