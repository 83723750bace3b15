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

#define LV_ABI_VERSION 12

/* one hold's products, fused: every seed's state and inputs v = [z, u] (n + m) times one matrix
 * W (n + m, ldw) of the hold, each column's sum 0 + v_0 W_0 + v_1 W_1 + ... in the order of the
 * reference (the products commute, the sums keep their order, so the bits are those of the
 * separate products of kernels.py).  W's columns are three sections, each padded with zeros to a
 * multiple of 8: [0, wt) the transition [Phi_j; Gamma_j]^T (n) and the force row in column n,
 * [wt, wl) the mean-square factors (c), both linear in lam, W = A + lam B, and [wl, ldw) the
 * record rows (r), W = A + lam (B + lam Q), their input rows plus D + lam dD.  Q and D are kept
 * for the record columns alone, so a block's constants for the thesis's loops (A, B, Q, D: 29 KiB)
 * stay in a level-1 cache with the seeds' data.
 *
 * W is never stored: each row's W is formed in vector registers, 8 columns at a time, and used
 * there at once by a tile of up to LV_SEEDS seeds (their sums held in registers), so a hold reads
 * the block's constants once for every LV_SEEDS seeds and writes nothing but the seeds' sums (a W
 * stored and read back took half a one-seed flight's time; one formed once for 32 or 50 seeds and
 * read by each was no faster than the tiles).  A formed element is the reference's expression,
 * so the same bits.  The linear sections' A + lam B is the reference's A + lam (B + lam 0) (and
 * its input rows plus 0 + lam 0) exactly but for the sign of a zero entry (B + lam 0 turns a -0
 * into +0), which no product sees: a column's sum starts from +0 and x + (+-0) is x, +0 + (+-0)
 * is +0.  The register tiles are built for AVX-512 (32 registers of 8 doubles: a tile's sums and
 * its W rows fit); elsewhere (AVX2, NEON, SSE2: the tiles would spill, 3-4x slower) each row of W
 * is formed into a buffer and used there by the tile's seeds, loops the compiler vectorises for
 * its own width.  The force row F (lz0 + lam lz1 for the state, w0 q0 + w1 q1 for the inputs) is
 * written into A's column n (zero in B) each hold, so column n's sum is the force, F's dot
 * product with v in k order. */
#if (defined(__GNUC__) || defined(__clang__)) && defined(__AVX512F__) && !defined(LV_PLAIN_C)
typedef double v8d __attribute__((vector_size(64)));
#define LV_VECTOR 1
#endif


/* the most seeds a tile carries */
#define LV_SEEDS 8

typedef struct {
    int n, m, r, c, g, wt, wl, wr, ldw, ldv;
    double w1;                 /* the hold's place lam in its block */
    double *buf;               /* what hold_alloc took */
    double *a, *b;             /* the block's linear parts (n + m, ldw), a's column n the hold's force row */
    double *q;                 /* (n + m, wr): the record columns' lam^2 part */
    double *d0, *dd;           /* (m, wr): the record columns' input rows' d0 + lam dd */
    const double *lz0, *lz1, *q0, *q1;
    double *v, *acc;           /* up to LV_SEEDS seeds' v (ldv each) and sums (ldw each) */
    double *row;               /* one row of W (ldw), where there are no vector extensions */
} hold_t;

static int round8(int k) { return (k + 7) / 8 * 8; }

/* 64-byte aligned memory (the rows are read as whole vectors), and its release */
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

static void pad(const double *src, int rows, int cols, int ld, double *dst) {
    for (int k = 0; k < rows; k++)
        memcpy(dst + (size_t)k * ld, src + (size_t)k * cols, (size_t)cols * sizeof(double));
}

/* the block's constants, packed by kernels.pack in this order: Phi0^T, dPhi^T (n, n),
 * Gamma0^T, dGamma^T (m, n), P0, P1, P2 (n + m, r: the record rows P0 + lam (P1 + lam P2)),
 * D0, dD (m, r), lz0, lz1 (n), q0, q1 (m); hold j of a block of L sits at lam = (j + 1/2) / L;
 * msc the mean-square factors at the block's start and their change to its end, (n + m, c)
 * each (unread when c is 0); laid out as W's sections */
static int hold_alloc(hold_t *h, int n, int m, int r, int c, int g) {
    int nm = n + m;
    h->n = n, h->m = m, h->r = r, h->c = c, h->g = g;
    h->wt = round8(n + 1), h->wl = h->wt + round8(c), h->wr = round8(r);
    h->ldw = h->wl + h->wr, h->ldv = round8(nm);
    size_t cell = (size_t)nm * h->ldw, rcell = (size_t)nm * h->wr;
    size_t size = 2 * cell + rcell + (size_t)2 * m * h->wr + (size_t)LV_SEEDS * (h->ldv + h->ldw) + h->ldw;
    void *buf = aligned64(size * sizeof(double));
    if (buf == NULL) return -1;
    memset(buf, 0, size * sizeof(double));
    h->buf = (double *)buf;
    h->a = h->buf, h->b = h->a + cell, h->q = h->b + cell;
    h->d0 = h->q + rcell, h->dd = h->d0 + (size_t)m * h->wr;
    h->acc = h->dd + (size_t)m * h->wr, h->v = h->acc + (size_t)LV_SEEDS * h->ldw;
    h->row = h->v + (size_t)LV_SEEDS * h->ldv;
    return 0;
}

/* a block's constants into h (the padding left zero by hold_alloc stays zero) */
static void hold_load(hold_t *h, const double *pack, const double *msc) {
    int n = h->n, m = h->m, r = h->r, c = h->c, nm = n + m, ldw = h->ldw, wr = h->wr;
    const double *phi0 = pack, *dphi = phi0 + (size_t)n * n, *gam0 = dphi + (size_t)n * n;
    const double *dgam = gam0 + (size_t)m * n, *p0 = dgam + (size_t)m * n, *p1 = p0 + (size_t)nm * r;
    const double *p2 = p1 + (size_t)nm * r, *d0 = p2 + (size_t)nm * r, *dd = d0 + (size_t)m * r;
    h->lz0 = dd + (size_t)m * r, h->lz1 = h->lz0 + n, h->q0 = h->lz1 + n, h->q1 = h->q0 + m;
    size_t rn = (size_t)n * ldw;
    pad(phi0, n, n, ldw, h->a), pad(gam0, m, n, ldw, h->a + rn);
    pad(dphi, n, n, ldw, h->b), pad(dgam, m, n, ldw, h->b + rn);
    pad(p0, nm, r, ldw, h->a + h->wl), pad(p1, nm, r, ldw, h->b + h->wl), pad(p2, nm, r, wr, h->q);
    pad(d0, m, r, wr, h->d0), pad(dd, m, r, wr, h->dd);
    if (c > 0) pad(msc, nm, c, ldw, h->a + h->wt), pad(msc + (size_t)nm * c, nm, c, ldw, h->b + h->wt);
}

/* what a hold shares by every seed (kernels._hold, kernels._hold_factors): its place lam, and
 * its force row into A's column n; the transition phi0 + lam dphi, gam0 + lam dgam, the
 * mean-square factors cl + lam dc and the record rows p0 + lam (p1 + lam p2) (the inputs' rows
 * plus d0 + lam dd) are formed in the products */
static void hold(double w0, double w1, hold_t *h) {
    int n = h->n, m = h->m, ldw = h->ldw;
    h->w1 = w1;
    for (int k = 0; k < n; k++) h->a[(size_t)k * ldw + n] = h->lz0[k] + w1 * h->lz1[k];
    for (int k = 0; k < m; k++) h->a[(size_t)(n + k) * ldw + n] = w0 * h->q0[k] + w1 * h->q1[k];
}

#ifdef LV_VECTOR
/* sums acc[i][j0 .. j0 + 8 NB) = v_i W of seeds i < SB over NB groups of 8 columns from j, W's
 * rows formed in registers, the SB x NB sums held there: with REC 0 linear columns (j0 = j),
 * A + lam B; with REC 1 record columns (j0 = wl + j), A + lam (B + lam Q), the input rows plus
 * D + lam dD (REC a constant: each tile compiles only its own formation) */
#define LV_TILE_OF(NAME, REC, SB, NB)                                                            \
    static void NAME##_##SB##_##NB(const hold_t *restrict h, const double *restrict v, int j,      \
                                   double *restrict acc) {                                       \
        int n = h->n, nm = n + h->m, ldw = h->ldw, ldv = h->ldv, wr = h->wr;                      \
        int j0 = REC ? h->wl + j : j;                                                            \
        double w1 = h->w1;                                                                       \
        v8d s[SB][NB];                                                                           \
        for (int i = 0; i < SB; i++)                                                             \
            for (int b = 0; b < NB; b++) s[i][b] = (v8d){0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};  \
        for (int k = 0; k < nm; k++) {                                                           \
            const v8d *A = (const v8d *)(h->a + (size_t)k * ldw + j0);                           \
            const v8d *B = (const v8d *)(h->b + (size_t)k * ldw + j0);                           \
            v8d w[NB];                                                                           \
            if (REC) {                                                                           \
                const v8d *Q = (const v8d *)(h->q + (size_t)k * wr + j);                         \
                for (int b = 0; b < NB; b++) w[b] = A[b] + w1 * (B[b] + w1 * Q[b]);              \
                if (k >= n) {                                                                    \
                    const v8d *D = (const v8d *)(h->d0 + (size_t)(k - n) * wr + j);              \
                    const v8d *E = (const v8d *)(h->dd + (size_t)(k - n) * wr + j);              \
                    for (int b = 0; b < NB; b++) w[b] += D[b] + w1 * E[b];                       \
                }                                                                                \
            } else {                                                                             \
                for (int b = 0; b < NB; b++) w[b] = A[b] + w1 * B[b];                            \
            }                                                                                    \
            for (int i = 0; i < SB; i++) {                                                       \
                double vk = v[(size_t)i * ldv + k];                                              \
                for (int b = 0; b < NB; b++) s[i][b] += vk * w[b];                               \
            }                                                                                    \
        }                                                                                        \
        for (int i = 0; i < SB; i++)                                                             \
            for (int b = 0; b < NB; b++) ((v8d *)(acc + (size_t)i * ldw + j0))[b] = s[i][b];    \
    }
#define LV_TILE(SB, NB) LV_TILE_OF(tile, 0, SB, NB)
#define LV_RECORD_TILE(SB, NB) LV_TILE_OF(record, 1, SB, NB)
#define LV_TILES(SB, X, Y, Z) LV_TILE(SB, X) LV_TILE(SB, Y) LV_TILE(SB, Z) \
    LV_RECORD_TILE(SB, X) LV_RECORD_TILE(SB, Y) LV_RECORD_TILE(SB, Z)
LV_TILES(1, 4, 2, 1)
LV_TILE(1, 8)
LV_TILES(2, 4, 2, 1)
LV_TILES(4, 4, 2, 1)
LV_TILE(8, 2)
LV_TILE(8, 1)
LV_RECORD_TILE(8, 2)
LV_RECORD_TILE(8, 1)

/* the widest tile of SB seeds that fits the groups left: the columns it took */
#define LV_STEP(KIND, SB, NB) if (left >= NB) { KIND##_##SB##_##NB(h, v, j, acc); return 8 * NB; }
static int linear_tile(const hold_t *h, const double *v, int sb, int j, double *acc) {
    int left = (h->wl - j) / 8;
    switch (sb) {
    case 8: LV_STEP(tile, 8, 2) LV_STEP(tile, 8, 1) break;
    case 4: LV_STEP(tile, 4, 4) LV_STEP(tile, 4, 2) LV_STEP(tile, 4, 1) break;
    case 2: LV_STEP(tile, 2, 4) LV_STEP(tile, 2, 2) LV_STEP(tile, 2, 1) break;
    default: LV_STEP(tile, 1, 8) LV_STEP(tile, 1, 4) LV_STEP(tile, 1, 2) LV_STEP(tile, 1, 1) break;
    }
    return 8;
}

static int record_tile(const hold_t *h, const double *v, int sb, int j, double *acc) {
    int left = (h->wr - j) / 8;
    switch (sb) {
    case 8: LV_STEP(record, 8, 2) LV_STEP(record, 8, 1) break;
    case 4: LV_STEP(record, 4, 4) LV_STEP(record, 4, 2) LV_STEP(record, 4, 1) break;
    case 2: LV_STEP(record, 2, 4) LV_STEP(record, 2, 2) LV_STEP(record, 2, 1) break;
    default: LV_STEP(record, 1, 4) LV_STEP(record, 1, 2) LV_STEP(record, 1, 1) break;
    }
    return 8;
}

#endif

/* acc_i = v_i W for the sb (1, 2, 4 or 8) seeds' v, W formed as it is used (every column's sum
 * in k order, from +0) */
static void products(const hold_t *h, const double *restrict v, int sb, double *restrict acc) {
#ifdef LV_VECTOR
    for (int j = 0; j < h->wl;) j += linear_tile(h, v, sb, j, acc);
    for (int j = 0; j < h->wr;) j += record_tile(h, v, sb, j, acc);
#else
    /* without vector extensions: each row of W formed into h->row, then used by every seed */
    int n = h->n, nm = n + h->m, ldw = h->ldw, wl = h->wl, wr = h->wr;
    double w1 = h->w1, *restrict row = h->row;
    for (int i = 0; i < sb; i++)
        for (int j = 0; j < ldw; j++) acc[(size_t)i * ldw + j] = 0.0;
    for (int k = 0; k < nm; k++) {
        const double *restrict a = h->a + (size_t)k * ldw, *restrict b = h->b + (size_t)k * ldw;
        const double *restrict q = h->q + (size_t)k * wr;
        for (int j = 0; j < wl; j++) row[j] = a[j] + w1 * b[j];
        for (int j = 0; j < wr; j++) row[wl + j] = a[wl + j] + w1 * (b[wl + j] + w1 * q[j]);
        if (k >= n) {
            const double *restrict d0 = h->d0 + (size_t)(k - n) * wr, *restrict dd = h->dd + (size_t)(k - n) * wr;
            for (int j = 0; j < wr; j++) row[wl + j] += d0[j] + w1 * dd[j];
        }
        for (int i = 0; i < sb; i++) {
            double vk = v[(size_t)i * h->ldv + k], *restrict out = acc + (size_t)i * ldw;
            for (int j = 0; j < ldw; j++) out[j] += vk * row[j];
        }
    }
#endif
}

static void inputs(const double *w, const double *sg, const double *x, int p, int q, double *u) {
    for (int k = 0; k < p; k++) u[k] = w[k] * sg[k];
    for (int k = 0; k < q; k++) u[p + k] = x[k];
}

/* the hold's mean squares of one seed (kernels._mean_squares) from its factor products a (c):
 * squared and summed over the g columns of each record, in column order */
static void squares(const double *restrict a, int c, int g, double *restrict out) {
    for (int i = 0; i < c / g; i++) {
        double s = 0.0;
        for (int k = 0; k < g; k++) s += a[i * g + k] * a[i * g + k];
        out[i] = s;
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

/* seeds s0 .. s0 + sb - 1's v = [z, u] of hold j from their draws into h->v */
static void seed_inputs(hold_t *h, int s0, int sb, const double *zt, const double *w, long w_stride, int j,
                        const double *sg, const double *x, int p) {
    int n = h->n, m = h->m;
    for (int i = 0; i < sb; i++) {
        double *v = h->v + (size_t)i * h->ldv;
        memcpy(v, zt + (size_t)(s0 + i) * n, (size_t)n * sizeof(double));
        inputs(w + (size_t)(s0 + i) * w_stride + (size_t)j * p, sg, x, p, m - p, v + n);
    }
}

/* one seed's record and mean squares written from its sums acc; returns its force (column n; the
 * caller steps z: acc[0 .. n) is the unlimited step) */
static double seed_outputs(const hold_t *h, const double *acc, double *rec, double *hms) {
    memcpy(rec, acc + h->wl, (size_t)h->r * sizeof(double));
    if (h->c > 0) squares(acc + h->wt, h->c, h->g, hms);
    return acc[h->n];
}

/* the seeds a tile takes next of ``left``: 8, 4, 2 or 1 */
static int tile_seeds(int left) { return left >= 8 ? 8 : left >= 4 ? 4 : left >= 2 ? 2 : 1; }

/* the free recursion over one block of ``length`` holds whose constants h holds (kernels._run_free_rec) */
static void free_block(hold_t *h, int seeds, int p, int q, int length, double *zt, const double *w, long w_stride,
                       const double *sg, const double *x, double *rec, long rec_stride, double *ua, double *head,
                       double *zs, long zs_stride, double *hms, long hms_stride, int npos) {
    int n = h->n, r = h->r, o = h->c > 0 ? h->c / h->g : 0;
    for (int j = 0; j < length; j++) {
        double lam = (j + 0.5) / length;
        hold(1.0 - lam, lam, h);
        for (int s0 = 0, sb; s0 < seeds; s0 += sb) {
            sb = tile_seeds(seeds - s0);
            seed_inputs(h, s0, sb, zt, w, w_stride, j, sg + (size_t)j * p, x + (size_t)j * q, p);
            products(h, h->v, sb, h->acc);
            for (int i = 0; i < sb; i++) {
                int s = s0 + i;
                double *z = zt + (size_t)s * n;
                const double *acc = h->acc + (size_t)i * h->ldw;
                if (zs != NULL) memcpy(zs + (size_t)s * zs_stride + (size_t)j * n, z, (size_t)n * sizeof(double));
                ua[(size_t)s * length + j] = seed_outputs(h, acc, rec + (size_t)s * rec_stride + (size_t)j * r,
                                                          hms + (size_t)s * hms_stride + (size_t)j * o);
                head[(size_t)s * length + j] = head_of(z, npos);
                memcpy(z, acc, (size_t)n * sizeof(double));
            }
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
    aligned_free(h.buf);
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
 * constants packs (blocks, pack_size) and msc (blocks, 2, n + m, c).  The block undone is left
 * flown freely for the caller: its records and mean squares in rec and hms, and, unless NULL,
 * its end states in z_free (seeds, n) and its holds' unlimited forces and heads in ua_free and
 * head_free ((seeds, L) of its L holds, from the start of each), which the caller's limiter
 * would otherwise fly again.  Returns the first block not done (b1 when all are), or -1 if out
 * of memory. */
LV_EXPORT int lv_run_blocks(int seeds, int n, int p, int q, int r, long holds, int b0, int b1,
                            const int64_t *starts, const double *packs, long pack_size, double *z,
                            const double *w, long w_stride, const double *sg, const double *x, double *rec, int c,
                            int g, const double *msc, double *hms, const double *limits, double bound, int npos,
                            double *z_free, double *ua_free, double *head_free) {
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
            if (z_free != NULL) {
                memcpy(z_free, z, (size_t)seeds * n * sizeof(double));
                memcpy(ua_free, ua, (size_t)seeds * length * sizeof(double));
                memcpy(head_free, head, (size_t)seeds * length * sizeof(double));
            }
            memcpy(z, z0, (size_t)seeds * n * sizeof(double));
            break;
        }
    }
    aligned_free(h.buf);
    free(work);
    return b;
}

/* the sampled limiter over a block for the seeds that reach their limit (kernels._run_limited of
 * each): every array has the seeds first and is C-contiguous, z (seeds, n), zs (seeds, L, n),
 * w (seeds, L, p), limits and sat (seeds, L), rec (seeds, L, r), hms (seeds, L, c / g); each
 * hold's free products are taken for tiles of seeds (free_block's), each seed's sums in
 * _run_limited's order; head (seeds, L), unless NULL, each hold's largest |z| of the first npos
 * states at its start (head_of: NaN if one is NaN), what the caller checks against its bound */
LV_EXPORT int lv_run_limited(int seeds, int n, int p, int q, int r, int length, const double *pack, double *z,
                             double *zs, const double *w, const double *sg, const double *x, const double *limits,
                             const double *phi_s0, const double *gam_s0, const double *phi_s1,
                             const double *gam_s1, double *rec, unsigned char *sat, int c, int g,
                             const double *msc, double *hms, double *head, int npos) {
    int m = p + q, o = c > 0 ? c / g : 0;
    hold_t h;
    if (hold_alloc(&h, n, m, r, c, g)) return -1;
    hold_load(&h, pack, msc);
    double *u5 = (double *)malloc((size_t)(m + 1 + n) * sizeof(double));
    if (u5 == NULL) {
        aligned_free(h.buf);
        return -1;
    }
    double *y = u5 + m + 1;
    for (int j = 0; j < length; j++) {
        double lam = (j + 0.5) / length;
        hold(1.0 - lam, lam, &h);
        for (int s0 = 0, sb; s0 < seeds; s0 += sb) {  /* a tile of seeds' free products at once */
            sb = tile_seeds(seeds - s0);
            seed_inputs(&h, s0, sb, z, w, (long)length * p, j, sg + (size_t)j * p, x + (size_t)j * q, p);
            products(&h, h.v, sb, h.acc);
            for (int t = 0; t < sb; t++) {
                int s = s0 + t;
                double *zz = z + (size_t)s * n;
                const double *acc = h.acc + (size_t)t * h.ldw, *v = h.v + (size_t)t * h.ldv;
                size_t sj = (size_t)s * length + j;
                memcpy(zs + sj * n, zz, (size_t)n * sizeof(double));
                if (head != NULL) head[sj] = head_of(zz, npos);
                double f = seed_outputs(&h, acc, rec + sj * r, hms + sj * o);
                if (fabs(f) > limits[sj]) {
                    sat[sj] = 1;
                    memcpy(u5, v + n, (size_t)m * sizeof(double));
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
                    memcpy(zz, acc, (size_t)n * sizeof(double));
                }
            }
        }
    }
    free(u5);
    aligned_free(h.buf);
    return 0;
}

/* the interface's version: kernels.py loads the library only if it is the one it was written for
 * (a library left from an older build would otherwise be called with the wrong arguments) */
LV_EXPORT int lv_abi_version(void) { return LV_ABI_VERSION; }

static struct PyModuleDef holds_module = {PyModuleDef_HEAD_INIT, "_holds",
                                          "lvctrl's per-hold recursions (called through ctypes).", -1, NULL};

PyMODINIT_FUNC PyInit__holds(void) { return PyModule_Create(&holds_module); }
