/*
 * la — the library's small dense kernels as inline functions, private to the library.
 *
 * Contract: each kernel is the one copy of a loop that la.c's small paths run (rc_la_gemm,
 * rc_la_gemv, rc_la_trsm_upper, rc_la_lu, rc_la_lu_panel, rc_la_lu_solve,
 * rc_la_lu_apply_linv, rc_la_lu_inv_norm1), and that the cyclic reduction's fused merges and
 * substitutions (src/coll/cyclic.c) and the Floquet grouping (src/floquet/floquet.c)
 * instantiate with the block order as a literal (1..16 states in the cyclic reduction and in
 * the grouping), so that the compiler unrolls the loops of small blocks without a call per
 * 2 x 2 product. A literal
 * size changes which instructions run, never the operations or their order (no reassociation,
 * no contraction into FMA under -std=c11), so every instantiation gives the same values bit
 * for bit. Matrices are column-major with explicit leading dimensions; nothing allocates.
 */
#ifndef RC_LA_IMPL_H
#define RC_LA_IMPL_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "la.h"

/* Every kernel is inlined where it is called, also into the processor-specific clones of la.c
 * (which GCC otherwise leaves calling a baseline copy of a large kernel) and into the callers'
 * fixed-size instantiations (which would otherwise share one copy of unknown sizes). */
/* rc_la_lu_panel's elimination with the sizes unknown at compile time, whatever m and n (the
 * reference of the fixed orders, for the tests; m >= n >= 1). */
int rc_la_lu_generic(int m, int n, double *A, int lda, int *ipiv);

#if defined(__GNUC__)
#define RC_LA_INLINE static inline __attribute__((always_inline))
#else
#define RC_LA_INLINE static inline
#endif

/* Functions marked RC_LA_KERNEL are compiled twice where the compiler can dispatch at run time
 * (GCC on x86-64, glibc's ifunc; not Clang 14, whose clones of an external function leave its
 * plain symbol undefined in a static library): for AVX2 and for the baseline x86-64 (SSE2),
 * the processor choosing at the first call. The loops are vectorized over independent entries
 * only (no reassociation; -std=c11 contracts no multiply-add into an FMA), so both versions
 * give the same values bit for bit; AVX2's four-wide vectors halve the instructions of the
 * stage blocks' and the cyclic reduction's loops (orders 14 to 100). Used by la.c and by the
 * cyclic reduction's fused kernels of 5 to 16 states (src/coll/cyclic.c). */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__) && \
    !defined(RC_LA_NO_CLONES)
#define RC_LA_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define RC_LA_KERNEL
#endif

/* x[i] := (((x[i] - l0[i] t0) - l1[i] t1) - l2[i] t2) - l3[i] t3 for i in [i0, i1): four
 * columns of a triangular factor applied to x in the order given, so that every x[i] gets the
 * operations of four single-column updates in their order (the same rounding), with x[i]
 * loaded and stored once instead of four times. */
RC_LA_INLINE void rc_la_k_sub4_seq(int i0, int i1, const double *restrict l0,
                                    const double *restrict l1, const double *restrict l2,
                                    const double *restrict l3, double t0, double t1, double t2,
                                    double t3, double *restrict x)
{
    for (int i = i0; i < i1; i++) {
        double v = x[i];
        v -= l0[i] * t0;
        v -= l1[i] * t1;
        v -= l2[i] * t2;
        v -= l3[i] * t3;
        x[i] = v;
    }
}

/* x[i] -= l[i] t for i in [i0, i1) (nothing when t == 0, as dgetf2 and dgetrs skip). */
RC_LA_INLINE void rc_la_k_sub1(int i0, int i1, const double *restrict l, double t,
                                double *restrict x)
{
    if (t != 0)
        for (int i = i0; i < i1; i++)
            x[i] -= l[i] * t;
}

/* C_bot -= L21 C_top for column-major L21 ((m - k) x k, leading dimension lda, mb = m - k
 * rows) and C (ncol columns, leading dimension ldc; C_top its first k rows, C_bot the next
 * mb): four columns of L21 per pass over C_bot, the four products summed pairwise before they
 * are subtracted, so each entry of C_bot is loaded and stored k/4 times instead of k times. */
RC_LA_INLINE void rc_la_k_lower_update(int mb, int ncol, int k, const double *L21, int lda,
                                        double *C, int ldc)
{
    for (int c = 0; c < ncol; c++) {
        const double *t = C + (size_t)ldc * c;
        double *restrict b = C + (size_t)ldc * c + k;
        int j = 0;
        for (; j + 4 <= k; j += 4) {
            const double *restrict l0 = L21 + (size_t)lda * j, *restrict l1 = l0 + lda;
            const double *restrict l2 = l1 + lda, *restrict l3 = l2 + lda;
            double t0 = t[j], t1 = t[j + 1], t2 = t[j + 2], t3 = t[j + 3];
            for (int i = 0; i < mb; i++)
                b[i] -= (l0[i] * t0 + l1[i] * t1) + (l2[i] * t2 + l3[i] * t3);
        }
        for (; j < k; j++) {
            const double *restrict l0 = L21 + (size_t)lda * j;
            double t0 = t[j];
            for (int i = 0; i < mb; i++)
                b[i] -= l0[i] * t0;
        }
    }
}

/* Columns kb..ke-1 of the unit lower trapezoidal L of an LU with n rows (leading dimension
 * lda) applied to the nc columns of X (leading dimension ldx, n rows each): x[i] -= L(i, k)
 * x[k] for i > k, k = kb..ke-1 in turn. Four columns of L per pass over x, each x[i] updated
 * by them in turn, as by the column-by-column substitution (the same results up to the sign
 * of zeros); the columns of X interleaved in each pass, so that their dependency chains
 * overlap. kb = 0, ke = n is the forward substitution of a solve. */
RC_LA_INLINE void rc_la_k_lower_apply(int kb, int ke, int n, const double *LU, size_t lda,
                                       int nc, double *X, size_t ldx)
{
    int k4 = ke - kb < 4 ? kb : kb + ((ke - kb) / 4) * 4; /* the end of the four-column passes */
    for (int k = kb; k < k4; k += 4) {
        const double *l0 = LU + lda * k, *l1 = l0 + lda, *l2 = l1 + lda, *l3 = l2 + lda;
        for (int c = 0; c < nc; c++) {
            double *x = X + ldx * c;
            double t0 = x[k];
            x[k + 1] -= l0[k + 1] * t0;
            x[k + 2] -= l0[k + 2] * t0;
            x[k + 3] -= l0[k + 3] * t0;
            double t1 = x[k + 1];
            x[k + 2] -= l1[k + 2] * t1;
            x[k + 3] -= l1[k + 3] * t1;
            double t2 = x[k + 2];
            x[k + 3] -= l2[k + 3] * t2;
            double t3 = x[k + 3];
            if (t0 != 0 || t1 != 0 || t2 != 0 || t3 != 0)
                rc_la_k_sub4_seq(k + 4, n, l0, l1, l2, l3, t0, t1, t2, t3, x);
        }
    }
    for (int k = k4; k < ke; k++)
        for (int c = 0; c < nc; c++) {
            double *x = X + ldx * c;
            rc_la_k_sub1(k + 1, n, LU + lda * k, x[k], x);
        }
}

/* X := U^{-1} X for the upper triangular U of an n x n LU and the nc columns of X: four
 * columns of U per pass, from the last, each x[i] updated by columns n-1, n-2, .. in turn, as
 * by the column-by-column back substitution (the same results up to the sign of zeros), the
 * columns of X interleaved. */
RC_LA_INLINE void rc_la_k_upper_solve(int n, const double *LU, size_t lda, int nc, double *X,
                                       size_t ldx)
{
    int k = n - 1;
    for (; k >= 3; k -= 4) {
        const double *u3 = LU + lda * k, *u2 = u3 - lda, *u1 = u2 - lda, *u0 = u1 - lda;
        for (int c = 0; c < nc; c++) {
            double *x = X + ldx * c;
            x[k] /= u3[k];
            double t3 = x[k];
            x[k - 1] -= u3[k - 1] * t3;
            x[k - 2] -= u3[k - 2] * t3;
            x[k - 3] -= u3[k - 3] * t3;
            x[k - 1] /= u2[k - 1];
            double t2 = x[k - 1];
            x[k - 2] -= u2[k - 2] * t2;
            x[k - 3] -= u2[k - 3] * t2;
            x[k - 2] /= u1[k - 2];
            double t1 = x[k - 2];
            x[k - 3] -= u1[k - 3] * t1;
            x[k - 3] /= u0[k - 3];
            double t0 = x[k - 3];
            if (t0 != 0 || t1 != 0 || t2 != 0 || t3 != 0)
                rc_la_k_sub4_seq(0, k - 3, u3, u2, u1, u0, t3, t2, t1, t0, x);
        }
    }
    for (; k >= 0; k--) {
        const double *u = LU + lda * k;
        for (int c = 0; c < nc; c++) {
            double *x = X + ldx * c;
            x[k] /= u[k];
            rc_la_k_sub1(0, k, u, x[k], x);
        }
    }
}

/* Column k of the panel of columns k0..ke-1 (k0 <= k < ke, at most four) of an LU with partial
 * pivoting of an m-row matrix, by dgetf2's elimination: pivot on the first entry of largest
 * modulus, interchange the rows of columns 0..ke-1, scale by the pivot's reciprocal (divide
 * below DBL_MIN), then update the panel's columns to its right, skipped for a zero multiplier.
 * Sets ipiv[k] (1-based), and *info to k + 1 for a zero pivot if it is still 0. */
RC_LA_INLINE void rc_la_k_lu_col(int m, int k, int ke, double *A, size_t ld, int *ipiv,
                                  int *info)
{
    double *ck = A + ld * k;
    int p = k;
    double amax = fabs(ck[k]);
    for (int i = k + 1; i < m; i++) { /* selects, no branch to mispredict */
        double v = fabs(ck[i]);
        p = v > amax ? i : p;
        amax = v > amax ? v : amax;
    }
    ipiv[k] = p + 1;
    if (ck[p] == 0) {
        if (!*info)
            *info = k + 1;
        return;
    }
    if (p != k)
        for (int j = 0; j < ke; j++) {
            double *cj = A + ld * j, t = cj[k];
            cj[k] = cj[p];
            cj[p] = t;
        }
    double piv = ck[k];
    if (fabs(piv) >= DBL_MIN) {
        double r = 1.0 / piv;
        for (int i = k + 1; i < m; i++)
            ck[i] *= r;
    } else {
        for (int i = k + 1; i < m; i++)
            ck[i] /= piv;
    }
    for (int j = k + 1; j < ke; j++) {
        double *cj = A + ld * j;
        rc_la_k_sub1(k + 1, m, ck, cj[k], cj);
    }
}

/* The panel of columns k0..ke-1 (at most four) of an LU with partial pivoting of an m-row
 * matrix, its columns eliminated in turn (rc_la_k_lu_col); the columns from ke on take the
 * panel's interchanges and its columns of L afterwards (rc_la_k_lu_trail). Sets
 * ipiv[k0..ke-1] (1-based) and *info to the first zero pivot (1-based) if it is still 0. */
RC_LA_INLINE void rc_la_k_lu_panel(int m, int k0, int ke, double *A, size_t ld, int *ipiv,
                                    int *info)
{
    for (int k = k0; k < ke; k++)
        rc_la_k_lu_col(m, k, ke, A, ld, ipiv, info);
}

/* Rows i = k0..ke-1 interchanged with rows ipiv[i] - 1 in the ncol columns of C, row by row
 * across the columns (each column takes them in the same order as alone). */
RC_LA_INLINE void rc_la_k_pivot_cols(int k0, int ke, const int *ipiv, int ncol, double *C,
                                      size_t ldc)
{
    for (int i = k0; i < ke; i++) {
        int p = ipiv[i] - 1;
        if (p != i)
            for (int c = 0; c < ncol; c++) {
                double *b = C + ldc * c, t = b[i];
                b[i] = b[p];
                b[p] = t;
            }
    }
}

/* After the panel k0..ke-1 of an m x n LU: the columns ke..n-1 take the panel's interchanges
 * and then its columns of L in one pass (rc_la_k_lower_apply). */
RC_LA_INLINE void rc_la_k_lu_trail(int m, int n, int k0, int ke, double *A, size_t ld,
                                    const int *ipiv)
{
    for (int j = ke; j < n; j++)
        rc_la_k_pivot_cols(k0, ke, ipiv, 1, A + ld * j, ld);
    if (ke < n)
        rc_la_k_lower_apply(k0, ke, m, A, ld, n - ke, A + ld * ke, ld);
}

/* LU with partial pivoting of an m x n matrix, m >= n, by dgetf2's elimination with the
 * trailing update delayed over panels of four columns: each panel eliminated column by column
 * (rc_la_k_lu_panel), then every column to its right takes the panel's four interchanges and
 * its four columns of L in one pass (rc_la_k_lu_trail). Each entry gets dgetf2's operations
 * in dgetf2's order, so the factors and pivots are the same (up to the sign of zeros); the
 * trailing entries are loaded and stored once per panel instead of once per column, and the
 * trailing columns are independent of each other. Contract of rc_la_lu_panel (leading
 * dimension ld); returns its info. */
RC_LA_INLINE int rc_la_k_lu_panels(int m, int n, double *A, size_t ld, int *ipiv)
{
    int info = 0;
    for (int k0 = 0; k0 < n; k0 += 4) {
        int ke = n - k0 < 4 ? n : k0 + 4;
        rc_la_k_lu_panel(m, k0, ke, A, ld, ipiv, &info);
        rc_la_k_lu_trail(m, n, k0, ke, A, ld, ipiv);
    }
    return info;
}

/* The panel from column k0 < n of rc_la_k_lu_fixed: its columns as up to four calls instead
 * of a loop, so that k is a literal in each where m, n and k0 are. */
RC_LA_INLINE void rc_la_k_lu_panel_fixed(int m, int n, int k0, double *A, size_t ld, int *ipiv,
                                          int *info)
{
    int ke = n - k0 < 4 ? n : k0 + 4;
    rc_la_k_lu_col(m, k0, ke, A, ld, ipiv, info);
    if (k0 + 1 < ke)
        rc_la_k_lu_col(m, k0 + 1, ke, A, ld, ipiv, info);
    if (k0 + 2 < ke)
        rc_la_k_lu_col(m, k0 + 2, ke, A, ld, ipiv, info);
    if (k0 + 3 < ke)
        rc_la_k_lu_col(m, k0 + 3, ke, A, ld, ipiv, info);
    rc_la_k_lu_trail(m, n, k0, ke, A, ld, ipiv);
}

/* The largest n of rc_la_k_lu_fixed. */
#define RC_LA_LU_FIXED_MAX 32

/* rc_la_k_lu_panels for m >= n, 1 <= n <= RC_LA_LU_FIXED_MAX, meant for m and n literal at the
 * call: the panels and their columns written out as calls instead of loops (GCC's unroll
 * pragma on the loops reports undefined behaviour in the copies past n under
 * -Waggressive-loop-optimizations), so that every loop of the elimination (the pivot search,
 * the scaling, the updates, the trailing columns) has a literal start and length. The same
 * calls in the same order as rc_la_k_lu_panels: the same factors, pivots and info bit for
 * bit. */
RC_LA_INLINE int rc_la_k_lu_fixed(int m, int n, double *A, size_t ld, int *ipiv)
{
    int info = 0;
#define RC_LA_LU_FIXED_PANEL(K0)                                                                   \
    if (K0 < n)                                                                                    \
        rc_la_k_lu_panel_fixed(m, n, K0, A, ld, ipiv, &info);
    RC_LA_LU_FIXED_PANEL(0)
    RC_LA_LU_FIXED_PANEL(4)
    RC_LA_LU_FIXED_PANEL(8)
    RC_LA_LU_FIXED_PANEL(12)
    RC_LA_LU_FIXED_PANEL(16)
    RC_LA_LU_FIXED_PANEL(20)
    RC_LA_LU_FIXED_PANEL(24)
    RC_LA_LU_FIXED_PANEL(28)
#undef RC_LA_LU_FIXED_PANEL
    return info;
}

/* rc_la_lu_apply_linv's small path: C := L^{-1} P C for the factors of the first k columns of
 * an m-row LU, the k interchanges (rc_la_k_pivot_cols), then L11 solved in place
 * (rc_la_k_lower_apply) and the bottom rows updated (rc_la_k_lower_update). */
RC_LA_INLINE void rc_la_k_apply_linv(int m, int ncol, int k, const double *LU, int lda,
                                      const int *ipiv, double *C, int ldc)
{
    rc_la_k_pivot_cols(0, k, ipiv, ncol, C, (size_t)ldc);
    rc_la_k_lower_apply(0, k, k, LU, (size_t)lda, ncol, C, (size_t)ldc);
    if (m > k)
        rc_la_k_lower_update(m - k, ncol, k, LU + k, lda, C, ldc);
}

/* rc_la_gemv's small path for 'N', m, n >= 1: y = beta y (y untouched when beta is 1, zeroed
 * when it is 0), then y[i] += A(i, j) (alpha x[j]) for j = 0..n-1 in turn, four columns per
 * pass over y (each y[i] taking them in ascending order, the same rounding as column by
 * column). */
RC_LA_INLINE void rc_la_k_gemv_n(int m, int n, double alpha, const double *A, int lda,
                                  const double *x, double beta, double *y)
{
    if (beta == 0)
        for (int i = 0; i < m; i++)
            y[i] = 0;
    else if (beta != 1)
        for (int i = 0; i < m; i++)
            y[i] *= beta;
    int j = 0;
    for (; j + 4 <= n; j += 4) {
        const double *restrict a0 = A + (size_t)lda * j, *restrict a1 = a0 + lda;
        const double *restrict a2 = a1 + lda, *restrict a3 = a2 + lda;
        double x0 = alpha * x[j], x1 = alpha * x[j + 1], x2 = alpha * x[j + 2];
        double x3 = alpha * x[j + 3];
        for (int i = 0; i < m; i++) {
            double v = y[i];
            v += a0[i] * x0;
            v += a1[i] * x1;
            v += a2[i] * x2;
            v += a3[i] * x3;
            y[i] = v;
        }
    }
    for (; j < n; j++) {
        double xj = alpha * x[j];
        const double *a = A + (size_t)lda * j;
        for (int i = 0; i < m; i++)
            y[i] += a[i] * xj;
    }
}

/* rc_la_gemv's small path for 'T', m, n >= 1: y[j] = alpha (sum_i A(i, j) x[i], in ascending
 * i from 0) + beta y[j] (0 for beta 0). */
RC_LA_INLINE void rc_la_k_gemv_t(int m, int n, double alpha, const double *A, int lda,
                                  const double *x, double beta, double *y)
{
    for (int j = 0; j < n; j++) {
        double acc = 0;
        const double *a = A + (size_t)lda * j;
        for (int i = 0; i < m; i++)
            acc += a[i] * x[i];
        y[j] = alpha * acc + (beta == 0 ? 0 : beta * y[j]);
    }
}

/* rc_la_trsm_upper's small path: op(R) X = B in place by column substitution, each entry
 * b[i] = (b[i] - sum_k R(i, k) b[k]) / R(i, i), the sum in ascending k (trans: R^T, the rows
 * from the first). */
RC_LA_INLINE void rc_la_k_trsm_upper(int trans, int n, int nrhs, const double *R, int ldr,
                                      double *B, int ldb)
{
    for (int c = 0; c < nrhs; c++) {
        double *b = B + (size_t)ldb * c;
        if (!trans) {
            for (int i = n - 1; i >= 0; i--) {
                double acc = b[i];
                for (int k = i + 1; k < n; k++)
                    acc -= R[i + (size_t)ldr * k] * b[k];
                b[i] = acc / R[i + (size_t)ldr * i];
            }
        } else {
            for (int i = 0; i < n; i++) {
                double acc = b[i];
                for (int k = 0; k < i; k++)
                    acc -= R[k + (size_t)ldr * i] * b[k];
                b[i] = acc / R[i + (size_t)ldr * i];
            }
        }
    }
}

/* rc_la_gemm's small path with A transposed: C(i, j) = alpha acc + beta C(i, j) (0 for beta
 * 0), acc = sum_l A(l, i) op(B)(l, j) in ascending l from 0 (bt: B transposed). */
RC_LA_INLINE void rc_la_k_gemm_t(int bt, int m, int n, int k, double alpha, const double *A,
                                  int lda, const double *B, int ldb, double beta, double *C,
                                  int ldc)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++) {
            double acc = 0;
            for (int l = 0; l < k; l++) {
                double b = bt ? B[j + (size_t)ldb * l] : B[l + (size_t)ldb * j];
                acc += A[l + (size_t)lda * i] * b;
            }
            double *cij = &C[i + (size_t)ldc * j];
            *cij = alpha * acc + (beta == 0 ? 0 : beta * *cij);
        }
}

/* The rows of C that rc_la_k_gemm_n accumulates at a time (a buffer on the stack). */
#define RC_LA_GEMM_ROWS 64

/* The small product C = alpha A op(B) + beta C for A not transposed (bt: B transposed), each
 * entry by the operations of the dot product column i of A^T times column j of op(B): acc = 0,
 * acc += A(i, l) B(l, j) for l = 0..k-1 in turn, then alpha acc + beta C(i, j) (0 when beta is
 * 0), so the same values bit for bit. The sum runs over up to RC_LA_GEMM_ROWS entries of a
 * column of C at once, four columns of A per pass, so that the compiler vectorizes it over i
 * (the dot product's order forbids that within one entry). */
RC_LA_INLINE void rc_la_k_gemm_n(int bt, int m, int n, int k, double alpha, const double *A,
                                  int lda, const double *B, int ldb, double beta, double *C,
                                  int ldc)
{
    double acc[RC_LA_GEMM_ROWS];
    for (int j = 0; j < n; j++)
        for (int i0 = 0; i0 < m; i0 += RC_LA_GEMM_ROWS) {
            int mb = m - i0 < RC_LA_GEMM_ROWS ? m - i0 : RC_LA_GEMM_ROWS;
            const double *Ai = A + i0;
            for (int i = 0; i < mb; i++)
                acc[i] = 0;
            int l = 0;
            for (; l + 4 <= k; l += 4) {
                const double *restrict a0 = Ai + (size_t)lda * l, *restrict a1 = a0 + lda;
                const double *restrict a2 = a1 + lda, *restrict a3 = a2 + lda;
                double b0 = bt ? B[j + (size_t)ldb * l] : B[l + (size_t)ldb * j];
                double b1 = bt ? B[j + (size_t)ldb * (l + 1)] : B[l + 1 + (size_t)ldb * j];
                double b2 = bt ? B[j + (size_t)ldb * (l + 2)] : B[l + 2 + (size_t)ldb * j];
                double b3 = bt ? B[j + (size_t)ldb * (l + 3)] : B[l + 3 + (size_t)ldb * j];
                for (int i = 0; i < mb; i++) {
                    double v = acc[i];
                    v += a0[i] * b0;
                    v += a1[i] * b1;
                    v += a2[i] * b2;
                    v += a3[i] * b3;
                    acc[i] = v;
                }
            }
            for (; l < k; l++) {
                const double *restrict a0 = Ai + (size_t)lda * l;
                double b0 = bt ? B[j + (size_t)ldb * l] : B[l + (size_t)ldb * j];
                for (int i = 0; i < mb; i++)
                    acc[i] += a0[i] * b0;
            }
            double *c = C + i0 + (size_t)ldc * j;
            if (beta == 0)
                for (int i = 0; i < mb; i++)
                    c[i] = alpha * acc[i] + 0;
            else
                for (int i = 0; i < mb; i++)
                    c[i] = alpha * acc[i] + beta * c[i];
        }
}

/* x := A^-1 x (trans 0) or A^-T x (trans 1) from P A = L U (unit L below U in LU). */
RC_LA_INLINE void rc_la_k_lu_solve_vec(int n, const double *LU, int lda, const int *ipiv,
                                       int trans, double *x)
{
    if (!trans) {
        rc_la_pivot_rows(n, ipiv, x);
        for (int k = 0; k < n; k++)
            for (int i = k + 1; i < n; i++)
                x[i] -= LU[i + (size_t)lda * k] * x[k];
        for (int k = n - 1; k >= 0; k--) {
            x[k] /= LU[k + (size_t)lda * k];
            for (int i = 0; i < k; i++)
                x[i] -= LU[i + (size_t)lda * k] * x[k];
        }
        return;
    }
    /* A^T = (P^T L U)^T = U^T L^T P: U^T w = x, L^T v = w, then x = P^T v */
    for (int k = 0; k < n; k++) {
        double v = x[k];
        for (int i = 0; i < k; i++)
            v -= LU[i + (size_t)lda * k] * x[i];
        x[k] = v / LU[k + (size_t)lda * k];
    }
    for (int k = n - 1; k >= 0; k--) {
        double v = x[k];
        for (int i = k + 1; i < n; i++)
            v -= LU[i + (size_t)lda * k] * x[i];
        x[k] = v;
    }
    for (int i = n - 1; i >= 0; i--) {
        int p = ipiv[i] - 1;
        double t = x[i];
        x[i] = x[p];
        x[p] = t;
    }
}

/* rc_la_lu_inv_norm1 (its contract in la.h). */
RC_LA_INLINE double rc_la_k_inv_norm1(int n, const double *LU, int lda, const int *ipiv,
                                        double *work)
{
    double *x = work, *z = work + n, est = 0;
    for (int i = 0; i < n; i++)
        if (LU[i + (size_t)lda * i] == 0)
            return INFINITY;
    for (int i = 0; i < n; i++)
        x[i] = 1.0 / n;
    /* maximize |A^-1 x|_1 over |x|_1 = 1: x the uniform vector, then vertices e_j */
    for (int it = 0, jprev = -1; it < 5; it++) {
        rc_la_k_lu_solve_vec(n, LU, lda, ipiv, 0, x); /* y = A^-1 x, into x */
        est = 0;
        for (int i = 0; i < n; i++) {
            est += fabs(x[i]);
            z[i] = x[i] >= 0 ? 1.0 : -1.0;
        }
        rc_la_k_lu_solve_vec(n, LU, lda, ipiv, 1, z); /* the gradient z = A^-T sign(y) */
        int j = 0;
        double ztx = 0; /* z^T x of this iteration's x: the uniform vector or e_jprev */
        for (int i = 0; i < n; i++) {
            j = fabs(z[i]) > fabs(z[j]) ? i : j;
            ztx += z[i];
        }
        ztx = jprev < 0 ? ztx / n : z[jprev];
        if (fabs(z[j]) <= ztx || j == jprev)
            break; /* no vertex is better: a local maximum */
        memset(x, 0, sizeof(double) * (size_t)n);
        x[j] = 1;
        jprev = j;
    }
    return est;
}

#endif
