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
#include <stdlib.h>
#include <string.h>

#if defined(_WIN32)
#define LV_EXPORT __declspec(dllexport)
#define restrict __restrict
#else
#define LV_EXPORT __attribute__((visibility("default")))
#endif

#define LV_ABI_VERSION 8

typedef struct {
    double *ph, *ga, *pr, *lz, *q, *y, *u;
} work_t;

static int work_alloc(work_t *wk, int n, int m, int r) {
    size_t size = (size_t)n * n + (size_t)m * n + (size_t)(n + m) * r + n + m + n + m;
    double *buf = (double *)malloc(size * sizeof(double));
    if (buf == NULL) return -1;
    wk->ph = buf;
    wk->ga = wk->ph + (size_t)n * n;
    wk->pr = wk->ga + (size_t)m * n;
    wk->lz = wk->pr + (size_t)(n + m) * r;
    wk->q = wk->lz + n;
    wk->y = wk->q + m;
    wk->u = wk->y + n;
    return 0;
}

/* the block's constants, packed by kernels.pack in this order: Phi0^T, dPhi^T (n, n),
 * Gamma0^T, dGamma^T (m, n), P0, P1, P2 (n + m, r: the record rows P0 + lam (P1 + lam P2)),
 * D0, dD (m, r), lz0, lz1 (n), q0, q1 (m); hold j of a block of L sits at lam = (j + 1/2) / L */
typedef struct {
    const double *phi0, *dphi, *gam0, *dgam, *p0, *p1, *p2, *d0, *dd, *lz0, *lz1, *q0, *q1;
} block_t;

static block_t unpack(const double *pack, int n, int m, int r) {
    block_t b;
    b.phi0 = pack;
    b.dphi = b.phi0 + (size_t)n * n;
    b.gam0 = b.dphi + (size_t)n * n;
    b.dgam = b.gam0 + (size_t)m * n;
    b.p0 = b.dgam + (size_t)m * n;
    b.p1 = b.p0 + (size_t)(n + m) * r;
    b.p2 = b.p1 + (size_t)(n + m) * r;
    b.d0 = b.p2 + (size_t)(n + m) * r;
    b.dd = b.d0 + (size_t)m * r;
    b.lz0 = b.dd + (size_t)m * r;
    b.lz1 = b.lz0 + n;
    b.q0 = b.lz1 + n;
    b.q1 = b.q0 + m;
    return b;
}

/* the transitions of one hold, shared by every seed (kernels._hold) */
static void hold(double w0, double w1, int n, int m, int r, const block_t *bk, work_t *wk) {
    const double *phi0 = bk->phi0, *dphi = bk->dphi, *gam0 = bk->gam0, *dgam = bk->dgam;
    const double *p0 = bk->p0, *p1 = bk->p1, *p2 = bk->p2, *d0 = bk->d0, *dd = bk->dd;
    const double *lz0 = bk->lz0, *lz1 = bk->lz1, *q0 = bk->q0, *q1 = bk->q1;
    int k, i;
    for (k = 0; k < n * n; k++) wk->ph[k] = phi0[k] + w1 * dphi[k];
    for (k = 0; k < m * n; k++) wk->ga[k] = gam0[k] + w1 * dgam[k];
    for (k = 0; k < (n + m) * r; k++) wk->pr[k] = p0[k] + w1 * (p1[k] + w1 * p2[k]);
    for (k = 0; k < m; k++)
        for (i = 0; i < r; i++) wk->pr[(n + k) * r + i] += d0[k * r + i] + w1 * dd[k * r + i];
    for (i = 0; i < n; i++) wk->lz[i] = lz0[i] + w1 * lz1[i];
    for (k = 0; k < m; k++) wk->q[k] = w0 * q0[k] + w1 * q1[k];
}

static void inputs(const double *w, const double *sg, const double *x, int p, int q, double *u) {
    for (int k = 0; k < p; k++) u[k] = w[k] * sg[k];
    for (int k = 0; k < q; k++) u[p + k] = x[k];
}

static void record(const double *restrict z, const double *restrict u, int n, int m, int r,
                   const double *restrict pr, double *restrict out) {
    int k, i;
    for (i = 0; i < r; i++) out[i] = 0.0;
    for (k = 0; k < n; k++) {
        double zk = z[k];
        for (i = 0; i < r; i++) out[i] += zk * pr[k * r + i];
    }
    for (k = 0; k < m; k++) {
        double uk = u[k];
        for (i = 0; i < r; i++) out[i] += uk * pr[(n + k) * r + i];
    }
}

static double force(const double *z, const double *u, int n, int m, const double *lz, const double *q) {
    double f = 0.0;
    for (int i = 0; i < n; i++) f += lz[i] * z[i];
    for (int k = 0; k < m; k++) f += q[k] * u[k];
    return f;
}

/* the hold's mean-square factors, shared by every seed (kernels._hold_factors):
 * cm = C_L + lam dC, (n + m, c) row-major */
static void hold_factors(int nm, int c, double lam, const double *restrict cl, const double *restrict dc,
                         double *restrict cm) {
    for (size_t k = 0; k < (size_t)nm * c; k++) cm[k] = cl[k] + lam * dc[k];
}

/* a hold's mean squares of one seed (kernels._mean_squares): [z, u] cm (record() on the
 * factors), squared and summed over the g columns of each record; aw (c) a work space */
static void mean_squares(const double *restrict z, const double *restrict u, int n, int m, int c, int g,
                         const double *restrict cm, double *restrict aw, double *restrict out) {
    record(z, u, n, m, c, cm, aw);
    for (int i = 0; i < c / g; i++) out[i] = 0.0;
    for (int i = 0; i < c; i++) out[i / g] += aw[i] * aw[i];
}

/* z <- [z, u] [ph; ga] for one seed: record() on the transition (ph and ga lie one after the
 * other in the work space, an (n + m, n) matrix), then copied back */
static void step(const double *restrict pg, double *restrict z, const double *restrict u, int n, int m,
                 double *restrict y) {
    record(z, u, n, m, n, pg, y);
    memcpy(z, y, (size_t)n * sizeof(double));
}

/* y_b += c * a_b for the four seeds b, over one row c of the transition */
static void axpy4(const double *restrict c, double a0, double a1, double a2, double a3, int n,
                  double *restrict y0, double *restrict y1, double *restrict y2, double *restrict y3) {
    for (int i = 0; i < n; i++) {
        double ci = c[i];
        y0[i] += ci * a0;
        y1[i] += ci * a1;
        y2[i] += ci * a2;
        y3[i] += ci * a3;
    }
}

/* step() of four seeds at once: each seed's sums are step()'s, in the same order (so a seed
 * is advanced to the same bits in a block of four as alone); the matrices are read once for
 * the four */
static void step4(const double *restrict ph, const double *restrict ga, double *restrict z0,
                  double *restrict z1, double *restrict z2, double *restrict z3, const double *restrict u,
                  int n, int m, double *restrict y) {
    double *restrict y0 = y, *restrict y1 = y + n, *restrict y2 = y + 2 * n, *restrict y3 = y + 3 * n;
    int k, i;
    for (i = 0; i < 4 * n; i++) y[i] = 0.0;
    for (k = 0; k < n; k++) axpy4(ph + (size_t)k * n, z0[k], z1[k], z2[k], z3[k], n, y0, y1, y2, y3);
    for (k = 0; k < m; k++) axpy4(ga + (size_t)k * n, u[k], u[m + k], u[2 * m + k], u[3 * m + k], n, y0, y1, y2, y3);
    memcpy(z0, y0, (size_t)n * sizeof(double));
    memcpy(z1, y1, (size_t)n * sizeof(double));
    memcpy(z2, y2, (size_t)n * sizeof(double));
    memcpy(z3, y3, (size_t)n * sizeof(double));
}

/* record() of four seeds at once (the rows read once for the four): each seed's sums are
 * record()'s, in the same order; out the first seed's row, the others ``stride`` apart */
static void record4(const double *restrict z0, const double *restrict z1, const double *restrict z2,
                    const double *restrict z3, const double *restrict u, int n, int m, int r,
                    const double *restrict pr, double *out, long stride) {
    double *restrict y0 = out, *restrict y1 = out + stride, *restrict y2 = out + 2 * stride,
                     *restrict y3 = out + 3 * stride;
    int k, i;
    for (i = 0; i < r; i++) y0[i] = y1[i] = y2[i] = y3[i] = 0.0;
    for (k = 0; k < n; k++) axpy4(pr + (size_t)k * r, z0[k], z1[k], z2[k], z3[k], r, y0, y1, y2, y3);
    for (k = 0; k < m; k++)
        axpy4(pr + (size_t)(n + k) * r, u[k], u[m + k], u[2 * m + k], u[3 * m + k], r, y0, y1, y2, y3);
}

/* mean_squares() of four seeds at once (the factors read once for the four): each seed's sums
 * are mean_squares()'s, in the same order; aw (4 c) a work space, out_b seed b's (c / g) */
static void mean_squares4(const double *restrict z0, const double *restrict z1, const double *restrict z2,
                          const double *restrict z3, const double *restrict u, int n, int m, int c, int g,
                          const double *restrict cm, double *restrict aw, double *const *out) {
    double *restrict a0 = aw, *restrict a1 = aw + c, *restrict a2 = aw + 2 * c, *restrict a3 = aw + 3 * c;
    int k, i, b;
    for (i = 0; i < 4 * c; i++) aw[i] = 0.0;
    for (k = 0; k < n; k++) axpy4(cm + (size_t)k * c, z0[k], z1[k], z2[k], z3[k], c, a0, a1, a2, a3);
    for (k = 0; k < m; k++)
        axpy4(cm + (size_t)(n + k) * c, u[k], u[m + k], u[2 * m + k], u[3 * m + k], c, a0, a1, a2, a3);
    for (b = 0; b < 4; b++) {
        const double *ab = aw + (size_t)b * c;
        double *ob = out[b];
        for (i = 0; i < c / g; i++) ob[i] = 0.0;
        for (i = 0; i < c; i++) ob[i / g] += ab[i] * ab[i];
    }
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

LV_EXPORT int lv_run_free_rec(int seeds, int n, int p, int q, int r, int length, const double *pack,
                              double *zt, const double *w, long w_stride, const double *sg, const double *x,
                              double *rec, long rec_stride, double *ua, double *head, double *zs,
                              long zs_stride, int c, int g, const double *msc, double *hms, long hms_stride,
                              int npos) {
    int m = p + q;
    block_t bk = unpack(pack, n, m, r);
    work_t wk;
    if (work_alloc(&wk, n, m, r)) return -1;
    double *u4 = (double *)malloc(((size_t)4 * (m + n) + (size_t)(n + m + 4) * c) * sizeof(double));
    if (u4 == NULL) {
        free(wk.ph);
        return -1;
    }
    double *y4 = u4 + 4 * m, *aw = y4 + 4 * n, *cm = aw + 4 * (size_t)c;
    const double *ce = msc + (size_t)(n + m) * c;
    int full = seeds - seeds % 4;
    for (int j = 0; j < length; j++) {
        double lam = (j + 0.5) / length;
        hold(1.0 - lam, lam, n, m, r, &bk, &wk);
        if (c > 0) hold_factors(n + m, c, lam, msc, ce, cm);
        for (int s = 0; s < seeds; s++) {
            double *z = zt + (size_t)s * n;
            double *u = s < full ? u4 + (size_t)(s % 4) * m : wk.u;
            if (zs != NULL) memcpy(zs + (size_t)s * zs_stride + (size_t)j * n, z, (size_t)n * sizeof(double));
            inputs(w + (size_t)s * w_stride + (size_t)j * p, sg + (size_t)j * p, x + (size_t)j * q, p, q, u);
            if (s >= full)
                record(z, u, n, m, r, wk.pr, rec + (size_t)s * rec_stride + (size_t)j * r);
            else if (s % 4 == 3)
                record4(z - 3 * n, z - 2 * n, z - n, z, u4, n, m, r, wk.pr,
                        rec + (size_t)(s - 3) * rec_stride + (size_t)j * r, rec_stride);
            if (c > 0 && s >= full)
                mean_squares(z, u, n, m, c, g, cm, aw, hms + (size_t)s * hms_stride + (size_t)j * (c / g));
            else if (c > 0 && s % 4 == 3) {
                double *out[4];
                for (int b = 0; b < 4; b++) out[b] = hms + (size_t)(s - 3 + b) * hms_stride + (size_t)j * (c / g);
                mean_squares4(z - 3 * n, z - 2 * n, z - n, z, u4, n, m, c, g, cm, aw, out);
            }
            ua[(size_t)s * length + j] = force(z, u, n, m, wk.lz, wk.q);
            head[(size_t)s * length + j] = head_of(z, npos);
            if (s >= full)
                step(wk.ph, z, u, n, m, wk.y);
            else if (s % 4 == 3)
                step4(wk.ph, wk.ga, z - 3 * n, z - 2 * n, z - n, z, u4, n, m, y4);
        }
    }
    free(u4);
    free(wk.ph);
    return 0;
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
    int m = p + q;
    block_t bk = unpack(pack, n, m, r);
    work_t wk;
    if (work_alloc(&wk, n, m, r)) return -1;
    double *u5 = (double *)malloc(((size_t)(m + 1) + (size_t)(n + m + 1) * c) * sizeof(double));
    double *aw = u5 + m + 1, *cm = aw + c;
    const double *ce = msc + (size_t)(n + m) * c;
    if (u5 == NULL) {
        free(wk.ph);
        return -1;
    }
    int o = c > 0 ? c / g : 0;
    for (int j = 0; j < length; j++) {
        double lam = (j + 0.5) / length;
        hold(1.0 - lam, lam, n, m, r, &bk, &wk);
        if (c > 0) hold_factors(n + m, c, lam, msc, ce, cm);
        for (int s = 0; s < seeds; s++) {
            double *zz = z + (size_t)s * n;
            size_t sj = (size_t)s * length + j;
            inputs(w + sj * p, sg + (size_t)j * p, x + (size_t)j * q, p, q, wk.u);
            memcpy(zs + sj * n, zz, (size_t)n * sizeof(double));
            record(zz, wk.u, n, m, r, wk.pr, rec + sj * r);
            if (c > 0) mean_squares(zz, wk.u, n, m, c, g, cm, aw, hms + sj * o);
            double f = force(zz, wk.u, n, m, wk.lz, wk.q);
            if (fabs(f) > limits[sj]) {
                sat[sj] = 1;
                memcpy(u5, wk.u, (size_t)m * sizeof(double));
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
                    wk.y[i] = w0 * a + w1 * b;
                }
                memcpy(zz, wk.y, (size_t)n * sizeof(double));
            } else {
                step(wk.ph, zz, wk.u, n, m, wk.y);
            }
        }
    }
    free(u5);
    free(wk.ph);
    return 0;
}

/* the interface's version: kernels.py loads the library only if it is the one it was written for
 * (a library left from an older build would otherwise be called with the wrong arguments) */
LV_EXPORT int lv_abi_version(void) { return LV_ABI_VERSION; }

static struct PyModuleDef holds_module = {PyModuleDef_HEAD_INIT, "_holds",
                                          "lvctrl's per-hold recursions (called through ctypes).", -1, NULL};

PyMODINIT_FUNC PyInit__holds(void) { return PyModule_Create(&holds_module); }
