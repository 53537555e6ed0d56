/* coll — cyclic reduction of the condensed block system.
 *
 * Relations are merged pairwise, level by level (log2 N levels): the shared unknown of two
 * neighbouring relations is eliminated from its 2n x n block column (the stacked pair) by
 * Gaussian elimination with partial pivoting, as AUTO-07p reduces it, half the arithmetic of
 * the Householder QR of Wright (1992) (doc/methods.md §3 on the choice and its accuracy). The
 * border rows are eliminated alongside with the triangular factor, and the last relation,
 * closed by x_N = S x_0 and bordered, is solved densely with partial pivoting. S is diagonal
 * with entries +-1 (one per component): +1 periodic, -1 antiperiodic components; a mixed S
 * closes the extended systems of period-doubling loci (orbit periodic, Floquet vector
 * antiperiodic). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../la/la.h"
#include "../la/la_impl.h"
#include "coll_impl.h"

enum { MG_A, MG_B, MG_L, MG_MID, MG_R, MG_LEN };

/* Up to this block order the merges, the forward pass and the back substitution are fused
 * kernels with n a literal: the library's inline loops (la_impl.h) that rc_la_lu_panel,
 * rc_la_lu_apply_linv, rc_la_trsm_upper, rc_la_gemm and rc_la_gemv run on their small paths,
 * in the same order, so the same values bit for bit, without a call and the loops' set-up for
 * unknown lengths per product (Duffing: 130 instructions per 2 x 2 rc_la_gemv, three of them
 * per merge and solve). Orders 1 and 2 (RC_CYCLIC_FUSED_ORDERS) are built with this file's
 * -O2 for the baseline processor; orders 3 to 16 (RC_CYCLIC_WIDE_ORDERS) at -O3 in processor
 * clones (RC_CYCLIC_WIDE), as la.c's kernels are: -O2 leaves their element-wise loops scalar
 * (the merges of n = 8 built so: 159 -> 169 million instructions of bus-half's factorizations,
 * of n = 14: 485 -> 634 million of bus-full's), while at n = 2 -O3 costs more than it saves
 * (Duffing's factorizations 37.7 instead of 33.9 million instructions). */
#define RC_CYCLIC_FUSED_MAX 16
#define RC_CYCLIC_FUSED_ORDERS(X) X(1) X(2)
#define RC_CYCLIC_WIDE_ORDERS(X)                                                                   \
    X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10) X(11) X(12) X(13) X(14) X(15) X(16)
#if defined(__GNUC__) && !defined(__clang__)
#define RC_CYCLIC_WIDE RC_LA_KERNEL __attribute__((optimize("O3")))
#else
#define RC_CYCLIC_WIDE RC_LA_KERNEL
#endif

/* Whether the library's small paths serve every product of the reduction for these sizes (the
 * thresholds of la.c: m n <= 1024 for rc_la_gemv, m n k <= 8192 for rc_la_gemm,
 * rc_la_trsm_upper and rc_la_lu_apply_linv), so that the fused kernels are those paths. */
static int fused_sizes(int n, int nq, int nb)
{
    long n2 = (long)n * n;
    return n <= RC_CYCLIC_FUSED_MAX && n2 * (2 * n + nq) <= 8192 && n2 * nb <= 8192 &&
           (long)n * nq * nb <= 8192 && (long)n * nq <= 1024 && (long)n * nb <= 1024;
}

rc_cyclic *rc_cyclic_create(int N, int n, int nq, int nb)
{
    if (N < 1 || n < 1 || nq < 0 || nb < 0)
        return NULL;
    rc_cyclic *cy = rc_calloc(1, sizeof *cy);
    if (!cy)
        return NULL;
    cy->N = N;
    cy->n = n;
    cy->nq = nq;
    cy->nb = nb;
    cy->ldT = 2 * n;
    cy->fused = fused_sizes(n, nq, nb);
    size_t nn = (size_t)n * n, M = (size_t)(N > 1 ? N - 1 : 1);
    int ncolT = 2 * n + nq;
    cy->A = rc_calloc((size_t)N * nn, sizeof(double));
    cy->B = rc_calloc((size_t)N * nn, sizeof(double));
    cy->P = rc_calloc((size_t)N * n * (nq ? nq : 1), sizeof(double));
    cy->Cb = rc_calloc((size_t)(N + 1) * (nb ? nb : 1) * n, sizeof(double));
    cy->Dq = rc_calloc((size_t)(nb ? nb : 1) * (nq ? nq : 1), sizeof(double));
    cy->mg = rc_calloc(M * MG_LEN, sizeof(int));
    cy->lu = rc_calloc(M * 2 * nn, sizeof(double));
    cy->ipiv = rc_calloc(M * n, sizeof(int));
    cy->T = rc_calloc(M * 2 * n * ncolT, sizeof(double));
    cy->w = rc_calloc(M * n * (nb ? nb : 1), sizeof(double));
    cy->Fm = rc_calloc((size_t)(n + nb) * (n + nq), sizeof(double));
    cy->fpiv = rc_calloc((size_t)(n + nb), sizeof(int));
    cy->slot_left = rc_calloc((size_t)N, sizeof(int));
    cy->slot_right = rc_calloc((size_t)N, sizeof(int));
    cy->v = rc_calloc((size_t)2 * n, sizeof(double));
    cy->rho = rc_calloc((size_t)(nb ? nb : 1), sizeof(double));
    cy->fr = rc_calloc((size_t)(n + nb), sizeof(double));
    cy->list = rc_calloc((size_t)N, sizeof(int));
    cy->rr = rc_calloc((size_t)N * n, sizeof(double));
    cy->tr = rc_calloc(M * n, sizeof(double));
    cy->x = rc_calloc((size_t)(N + 1) * n, sizeof(double));
    cy->closure = rc_calloc((size_t)n, sizeof(int));
    if (!cy->closure || !cy->A || !cy->B || !cy->P || !cy->Cb || !cy->Dq || !cy->mg || !cy->lu ||
        !cy->ipiv || !cy->T || !cy->w || !cy->Fm || !cy->fpiv || !cy->slot_left || !cy->slot_right ||
        !cy->v || !cy->rho || !cy->fr || !cy->list || !cy->rr || !cy->tr || !cy->x) {
        rc_cyclic_free(cy);
        return NULL;
    }
    return cy;
}

void rc_cyclic_free(rc_cyclic *cy)
{
    if (!cy)
        return;
    free(cy->A);
    free(cy->B);
    free(cy->P);
    free(cy->Cb);
    free(cy->Dq);
    free(cy->mg);
    free(cy->lu);
    free(cy->ipiv);
    free(cy->T);
    free(cy->w);
    free(cy->Fm);
    free(cy->fpiv);
    free(cy->slot_left);
    free(cy->slot_right);
    free(cy->v);
    free(cy->rho);
    free(cy->fr);
    free(cy->list);
    free(cy->rr);
    free(cy->tr);
    free(cy->x);
    free(cy->closure);
    free(cy);
}

/* One merge: eliminate the unknown shared by the relations in slots a and b. fused: by the
 * library's inline loops (n a literal at the calls from merge), else by its calls. */
RC_LA_INLINE int merge_n(int n, int fused, rc_cyclic *cy, int g, int a, int b)
{
    int nq = cy->nq, nb = cy->nb, ld = 2 * n, ncolT = 2 * n + nq;
    size_t nn = (size_t)n * n;
    int *mg = cy->mg + (size_t)g * MG_LEN;
    int L = cy->slot_left[a], mid = cy->slot_right[a], R = cy->slot_right[b];
    mg[MG_A] = a;
    mg[MG_B] = b;
    mg[MG_L] = L;
    mg[MG_MID] = mid;
    mg[MG_R] = R;
    double *lu = cy->lu + (size_t)g * 2 * nn;
    int *ipiv = cy->ipiv + (size_t)g * n;
    double *T = cy->T + (size_t)g * ld * ncolT;
    double *Aa = cy->A + a * nn, *Ba = cy->B + a * nn, *Pa = cy->P + (size_t)a * n * nq;
    double *Ab = cy->A + b * nn, *Bb = cy->B + b * nn, *Pb = cy->P + (size_t)b * n * nq;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            lu[i + ld * j] = Ba[i + n * j];
            lu[n + i + ld * j] = Ab[i + n * j];
            T[i + ld * j] = Aa[i + n * j];
            T[n + i + ld * j] = 0;
            T[i + ld * (n + j)] = 0;
            T[n + i + ld * (n + j)] = Bb[i + n * j];
        }
    for (int k = 0; k < nq; k++)
        for (int i = 0; i < n; i++) {
            T[i + ld * (2 * n + k)] = Pa[i + n * k];
            T[n + i + ld * (2 * n + k)] = Pb[i + n * k];
        }
    int info = 0;
    if (fused)
        info = rc_la_k_lu_fixed(ld, n, lu, (size_t)ld, ipiv);
    else
        info = rc_la_lu_panel(ld, n, lu, ld, ipiv);
    if (info)
        return 1; /* rank-deficient block column: the system is singular */
    /* the border's w = R^{-T} Cb_mid^T first: it needs only R, and its chain of divisions
     * overlaps with the elimination of T below, which does not need it */
    if (nb > 0) {
        double *w = cy->w + (size_t)g * n * nb, *Cm = cy->Cb + (size_t)mid * nb * n;
        for (int i = 0; i < nb; i++)
            for (int j = 0; j < n; j++)
                w[j + n * i] = Cm[i + nb * j];
        if (fused)
            rc_la_k_trsm_upper(1, n, nb, lu, ld, w, n);
        else
            rc_la_trsm_upper('T', n, nb, lu, ld, w, n);
    }
    if (fused)
        rc_la_k_apply_linv(ld, ncolT, n, lu, ld, ipiv, T, ld);
    else
        rc_la_lu_apply_linv(ld, ncolT, n, lu, ld, ipiv, T, ld);
    /* the new relation (bottom rows) goes to slot a */
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            Aa[i + n * j] = T[n + i + ld * j];
            Ba[i + n * j] = T[n + i + ld * (n + j)];
        }
    for (int k = 0; k < nq; k++)
        for (int i = 0; i < n; i++)
            Pa[i + n * k] = T[n + i + ld * (2 * n + k)];
    cy->slot_right[a] = R;
    /* border rows: Cb_L -= w^T T_L, Cb_R -= w^T T_R, Dq -= w^T T_P (w from above) */
    if (nb > 0) {
        double *w = cy->w + (size_t)g * n * nb;
        double *Cm = cy->Cb + (size_t)mid * nb * n;
        double *CL = cy->Cb + (size_t)L * nb * n, *CR = cy->Cb + (size_t)R * nb * n;
        if (fused) {
            rc_la_k_gemm_t(0, nb, n, n, -1.0, w, n, T, ld, 1.0, CL, nb);
            rc_la_k_gemm_t(0, nb, n, n, -1.0, w, n, T + (size_t)ld * n, ld, 1.0, CR, nb);
            if (nq > 0)
                rc_la_k_gemm_t(0, nb, nq, n, -1.0, w, n, T + (size_t)ld * 2 * n, ld, 1.0, cy->Dq,
                               nb);
        } else {
            rc_la_gemm('T', 'N', nb, n, n, -1.0, w, n, T, ld, 1.0, CL, nb);
            rc_la_gemm('T', 'N', nb, n, n, -1.0, w, n, T + (size_t)ld * n, ld, 1.0, CR, nb);
            if (nq > 0)
                rc_la_gemm('T', 'N', nb, nq, n, -1.0, w, n, T + (size_t)ld * 2 * n, ld, 1.0,
                           cy->Dq, nb);
        }
        memset(Cm, 0, sizeof(double) * (size_t)nb * n);
    }
    return 0;
}

/* merge_n with n a literal from 3 to 16 (cy->fused), compiled for the processor. */
RC_CYCLIC_WIDE static int merge_wide(rc_cyclic *cy, int g, int a, int b)
{
#define RC_CYCLIC_MERGE_CASE(K)                                                                    \
    case K:                                                                                        \
        return merge_n(K, 1, cy, g, a, b);
    switch (cy->n) {
        RC_CYCLIC_WIDE_ORDERS(RC_CYCLIC_MERGE_CASE)
    default:
        return merge_n(cy->n, 0, cy, g, a, b);
    }
}

/* merge_n with n a literal up to 16 when cy->fused, else by the calls. */
static int merge(rc_cyclic *cy, int g, int a, int b)
{
    switch (cy->fused ? cy->n : 0) {
        RC_CYCLIC_FUSED_ORDERS(RC_CYCLIC_MERGE_CASE)
    case 0:
        return merge_n(cy->n, 0, cy, g, a, b);
    default:
        return merge_wide(cy, g, a, b);
    }
#undef RC_CYCLIC_MERGE_CASE
}

int rc_cyclic_reduce(rc_cyclic *cy, const int *sigma)
{
    int N = cy->N, n = cy->n, nq = cy->nq, nb = cy->nb;
    size_t nn = (size_t)n * n;
    for (int i = 0; i < n; i++)
        cy->closure[i] = sigma ? sigma[i] : 1;
    cy->factored = 0;
    cy->det_ready = 0;
    if (nb > 0)
        memset(cy->Cb + (size_t)N * nb * n, 0, sizeof(double) * (size_t)nb * n);
    int *list = cy->list; /* slots of the live relations, in order */
    for (int j = 0; j < N; j++) {
        list[j] = j;
        cy->slot_left[j] = j;
        cy->slot_right[j] = j + 1;
    }
    int m = N, g = 0, st = 0;
    while (m > 1 && st == 0) {
        int newm = 0;
        for (int i = 0; i < m; i += 2) {
            if (i + 1 < m) {
                st = merge(cy, g++, list[i], list[i + 1]);
                if (st)
                    break;
            }
            list[newm++] = list[i];
        }
        m = newm;
    }
    cy->nmerge = g;
    cy->root = list[0];
    if (st)
        return st < 0 ? st : 1;
    /* final bordered system [A + B S, P; Cb_0 + Cb_N S, Dq] */
    int nf = n + nb, ldf = nf;
    double *Ar = cy->A + (size_t)cy->root * nn, *Br = cy->B + (size_t)cy->root * nn;
    double *Pr = cy->P + (size_t)cy->root * n * nq;
    double *C0 = cy->Cb, *CN = cy->Cb + (size_t)N * nb * n;
    for (int j = 0; j < n; j++) {
        int sj = cy->closure[j];
        for (int i = 0; i < n; i++)
            cy->Fm[i + ldf * j] = Ar[i + n * j] + sj * Br[i + n * j];
        for (int i = 0; i < nb; i++)
            cy->Fm[n + i + ldf * j] = C0[i + nb * j] + sj * CN[i + nb * j];
    }
    for (int k = 0; k < nq; k++) {
        for (int i = 0; i < n; i++)
            cy->Fm[i + ldf * (n + k)] = Pr[i + n * k];
        for (int i = 0; i < nb; i++)
            cy->Fm[n + i + ldf * (n + k)] = cy->Dq[i + nb * k];
    }
    return nb != nq ? -1 : 0;
}

int rc_cyclic_factor(rc_cyclic *cy, const int *sigma)
{
    int st = rc_cyclic_reduce(cy, sigma), nf = cy->n + cy->nb, ldf = nf;
    if (st)
        return st;
    int info = rc_la_lu(nf, nf, cy->Fm, ldf, cy->fpiv);
    if (info < 0)
        return -1;
    int zero = info > 0; /* a zero on U's diagonal: the determinant's sign 0 */
    for (int i = 0; i < nf; i++)
        zero |= cy->Fm[i + (size_t)ldf * i] == 0;
    cy->factored = !zero;
    return zero;
}

int rc_cyclic_det(rc_cyclic *cy, double *logabs)
{
    if (!cy->det_ready) {
        int n = cy->n, nf = n + cy->nb;
        size_t nn = (size_t)n * n;
        cy->sign = cy->factored;
        cy->logabs = cy->factored ? 0 : -INFINITY;
        /* det(P L) = +-1: each merge multiplies the determinant by det(U) and its swaps' sign */
        for (int g = 0; g < cy->nmerge && cy->factored; g++) {
            double lg = 0;
            cy->sign *= rc_la_lu_det_sign(n, cy->lu + (size_t)g * 2 * nn, 2 * n,
                                          cy->ipiv + (size_t)g * n, &lg);
            cy->logabs += lg;
        }
        if (cy->factored) {
            double lf = 0;
            cy->sign *= rc_la_lu_det_sign(nf, cy->Fm, nf, cy->fpiv, &lf);
            cy->logabs += lf;
        }
        cy->det_ready = 1;
    }
    if (logabs)
        *logabs = cy->logabs;
    return cy->sign;
}

/* Forward pass over the merges for a right-hand side in cy->rr and rho (both updated); fused
 * as in merge_n. */
RC_LA_INLINE void forward_n(int n, int fused, rc_cyclic *cy, double *rho)
{
    int nb = cy->nb, ld = 2 * n;
    size_t nn = (size_t)n * n;
    double *v = cy->v;
    for (int g = 0; g < cy->nmerge; g++) {
        const int *mg = cy->mg + (size_t)g * MG_LEN;
        double *ra = cy->rr + (size_t)mg[MG_A] * n, *rb = cy->rr + (size_t)mg[MG_B] * n;
        const double *lu = cy->lu + (size_t)g * 2 * nn, *w = cy->w + (size_t)g * n * nb;
        const int *ipiv = cy->ipiv + (size_t)g * n;
        memcpy(v, ra, sizeof(double) * n);
        memcpy(v + n, rb, sizeof(double) * n);
        if (fused)
            rc_la_k_apply_linv(ld, 1, n, lu, ld, ipiv, v, ld);
        else
            rc_la_lu_apply_linv(ld, 1, n, lu, ld, ipiv, v, ld);
        double *tr = cy->tr + (size_t)g * n;
        memcpy(tr, v, sizeof(double) * n);
        memcpy(ra, v + n, sizeof(double) * n);
        if (nb > 0 && fused)
            rc_la_k_gemv_t(n, nb, -1.0, w, n, tr, 1.0, rho);
        else if (nb > 0)
            rc_la_gemv('T', n, nb, -1.0, w, n, tr, 1.0, rho);
    }
}

/* Back substitution: x (N+1 blocks) with x_0 and x_N set; q known (NULL when nq = 0); fused as
 * in merge_n. */
RC_LA_INLINE void backward_n(int n, int fused, rc_cyclic *cy, const double *q)
{
    int nq = cy->nq, ld = 2 * n, ncolT = 2 * n + nq;
    size_t nn = (size_t)n * n;
    for (int g = cy->nmerge - 1; g >= 0; g--) {
        const int *mg = cy->mg + (size_t)g * MG_LEN;
        const double *T = cy->T + (size_t)g * ld * ncolT, *lu = cy->lu + (size_t)g * 2 * nn;
        double *xm = cy->x + (size_t)mg[MG_MID] * n;
        const double *xl = cy->x + (size_t)mg[MG_L] * n, *xr = cy->x + (size_t)mg[MG_R] * n;
        memcpy(xm, cy->tr + (size_t)g * n, sizeof(double) * n);
        if (fused) {
            rc_la_k_gemv_n(n, n, -1.0, T, ld, xl, 1.0, xm);
            rc_la_k_gemv_n(n, n, -1.0, T + (size_t)ld * n, ld, xr, 1.0, xm);
            if (nq > 0)
                rc_la_k_gemv_n(n, nq, -1.0, T + (size_t)ld * 2 * n, ld, q, 1.0, xm);
            rc_la_k_trsm_upper(0, n, 1, lu, ld, xm, n);
        } else {
            rc_la_gemv('N', n, n, -1.0, T, ld, xl, 1.0, xm);
            rc_la_gemv('N', n, n, -1.0, T + (size_t)ld * n, ld, xr, 1.0, xm);
            if (nq > 0)
                rc_la_gemv('N', n, nq, -1.0, T + (size_t)ld * 2 * n, ld, q, 1.0, xm);
            rc_la_trsm_upper('N', n, 1, lu, ld, xm, n);
        }
    }
}

/* forward_n and backward_n with n a literal from 3 to 16 (cy->fused), compiled for the
 * processor. */
#define RC_CYCLIC_FORWARD_CASE(K)                                                                  \
    case K:                                                                                        \
        forward_n(K, 1, cy, rho);                                                                  \
        return;
#define RC_CYCLIC_BACKWARD_CASE(K)                                                                 \
    case K:                                                                                        \
        backward_n(K, 1, cy, q);                                                                   \
        return;
RC_CYCLIC_WIDE static void forward_wide(rc_cyclic *cy, double *rho)
{
    switch (cy->n) {
        RC_CYCLIC_WIDE_ORDERS(RC_CYCLIC_FORWARD_CASE)
    default:
        forward_n(cy->n, 0, cy, rho);
    }
}

RC_CYCLIC_WIDE static void backward_wide(rc_cyclic *cy, const double *q)
{
    switch (cy->n) {
        RC_CYCLIC_WIDE_ORDERS(RC_CYCLIC_BACKWARD_CASE)
    default:
        backward_n(cy->n, 0, cy, q);
    }
}

/* forward_n and backward_n with n a literal when cy->fused. */
static void forward(rc_cyclic *cy, double *rho)
{
    switch (cy->fused ? cy->n : 0) {
        RC_CYCLIC_FUSED_ORDERS(RC_CYCLIC_FORWARD_CASE)
    case 0:
        forward_n(cy->n, 0, cy, rho);
        return;
    default:
        forward_wide(cy, rho);
    }
}

static void backward(rc_cyclic *cy, const double *q)
{
    switch (cy->fused ? cy->n : 0) {
        RC_CYCLIC_FUSED_ORDERS(RC_CYCLIC_BACKWARD_CASE)
    case 0:
        backward_n(cy->n, 0, cy, q);
        return;
    default:
        backward_wide(cy, q);
    }
}
#undef RC_CYCLIC_FORWARD_CASE
#undef RC_CYCLIC_BACKWARD_CASE

int rc_cyclic_solve(rc_cyclic *cy, const double *r, const double *rho_in, double *x, double *q)
{
    int N = cy->N, n = cy->n, nq = cy->nq, nb = cy->nb, nf = n + nb;
    memcpy(cy->rr, r, sizeof(double) * (size_t)N * n);
    double *rho = cy->rho, *fr = cy->fr;
    for (int i = 0; i < nb; i++)
        rho[i] = rho_in[i];
    forward(cy, rho);
    memcpy(fr, cy->rr + (size_t)cy->root * n, sizeof(double) * n);
    for (int i = 0; i < nb; i++)
        fr[n + i] = rho[i];
    if (rc_la_lu_solve('N', nf, 1, cy->Fm, nf, cy->fpiv, fr, nf))
        return -1;
    for (int i = 0; i < n; i++) {
        cy->x[i] = fr[i];
        cy->x[(size_t)N * n + i] = cy->closure[i] * fr[i];
    }
    for (int k = 0; k < nq; k++)
        q[k] = fr[n + k];
    backward(cy, q);
    memcpy(x, cy->x, sizeof(double) * (size_t)N * n);
    return 0;
}

int rc_cyclic_nullvec(rc_cyclic *cy, double *x, double *rel_sigma)
{
    int N = cy->N, n = cy->n;
    if (cy->nq || cy->nb)
        return -1;
    double *s = malloc(sizeof(double) * (size_t)n), *VT = malloc(sizeof(double) * (size_t)n * n);
    int lw = rc_la_svd_lwork(n, n);
    double *work = malloc(sizeof(double) * (size_t)lw);
    if (!s || !VT || !work) {
        free(s);
        free(VT);
        free(work);
        return -2;
    }
    int info = rc_la_svd(n, n, cy->Fm, n, s, VT, n, work, lw);
    if (!info) {
        /* right singular vector of the smallest singular value: last row of VT */
        for (int i = 0; i < n; i++) {
            cy->x[i] = VT[(n - 1) + (size_t)n * i];
            cy->x[(size_t)N * n + i] = cy->closure[i] * cy->x[i];
        }
        if (rel_sigma)
            *rel_sigma = s[0] > 0 ? s[n - 1] / s[0] : 0;
        memset(cy->tr, 0, sizeof(double) * (size_t)(N > 1 ? N - 1 : 1) * n);
        backward(cy, NULL);
        memcpy(x, cy->x, sizeof(double) * (size_t)N * n);
    }
    free(s);
    free(VT);
    free(work);
    return info ? -1 : 0;
}
