/* la — LAPACK/BLAS/SLICOT/FFTW wrappers. Fortran routines are declared here with the gfortran
 * calling convention (hidden character lengths as size_t after the last argument). */
#include "la.h"

#include <cblas.h>
#include <float.h>
#include <fftw3.h>
#include <pthread.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../base/base.h"
#include "la_impl.h"

/* LAPACK */
extern void dgetrf_(const int *m, const int *n, double *a, const int *lda, int *ipiv, int *info);
extern void dgetrs_(const char *trans, const int *n, const int *nrhs, const double *a,
                    const int *lda, const int *ipiv, double *b, const int *ldb, int *info,
                    size_t);
extern void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda,
                   double *wr, double *wi, double *vl, const int *ldvl, double *vr,
                   const int *ldvr, double *work, const int *lwork, int *info, size_t, size_t);
extern void dsygv_(const int *itype, const char *jobz, const char *uplo, const int *n, double *a,
                   const int *lda, double *b, const int *ldb, double *w, double *work,
                   const int *lwork, int *info, size_t, size_t);
extern void dgesvd_(const char *jobu, const char *jobvt, const int *m, const int *n, double *a,
                    const int *lda, double *s, double *u, const int *ldu, double *vt,
                    const int *ldvt, double *work, const int *lwork, int *info, size_t, size_t);
extern void dstev_(const char *jobz, const int *n, double *d, double *e, double *z,
                   const int *ldz, double *work, int *info, size_t);
extern void zgesv_(const int *n, const int *nrhs, double *a, const int *lda, int *ipiv,
                   double *b, const int *ldb, int *info);
/* SLICOT */
extern void mb03vd_(const int *n, const int *p, const int *ilo, const int *ihi, double *a,
                    const int *lda1, const int *lda2, double *tau, const int *ldtau,
                    double *dwork, int *info);
extern void dg01nd_(const char *indi, const int *n, double *xr, double *xi, int *info);
extern void mb03bd_(const char *job, const char *defl, const char *compq, const int *qind,
                    const int *k, const int *n, const int *h, const int *ilo, const int *ihi,
                    const int *s, double *a, const int *lda1, const int *lda2, double *q,
                    const int *ldq1, const int *ldq2, double *alphar, double *alphai,
                    double *beta, int *scal, int *iwork, const int *liwork, double *dwork,
                    const int *ldwork, int *iwarn, int *info, size_t, size_t, size_t);

static CBLAS_TRANSPOSE tr(char t) { return (t == 'T' || t == 't') ? CblasTrans : CblasNoTrans; }
static int is_t(char t) { return t == 'T' || t == 't'; }

/* The small kernels below are compiled for AVX2 and the baseline x86-64 (RC_LA_KERNEL,
 * la_impl.h). */

/* Below these sizes the wrappers use plain loops: the call overhead of the optimized BLAS
 * (argument checks, buffer allocation under a lock) exceeds the arithmetic for the 2..16-state
 * blocks that dominate small models. The loops are the textbook kernels, nothing more. */
#define RC_LA_SMALL2 1024 /* m*n for level-2 */
#define RC_LA_SMALL3 8192 /* m*n*k for level-3 */

/* rc_la_k_gemm_n compiled for the processor (RC_LA_KERNEL). */
RC_LA_KERNEL static void gemm_small_n(int bt, int m, int n, int k, double alpha, const double *A,
                                      int lda, const double *B, int ldb, double beta, double *C,
                                      int ldc)
{
    rc_la_k_gemm_n(bt, m, n, k, alpha, A, lda, B, ldb, beta, C, ldc);
}

void rc_la_gemm(char ta, char tb, int m, int n, int k, double alpha, const double *A, int lda,
                const double *B, int ldb, double beta, double *C, int ldc)
{
    if (m <= 0 || n <= 0)
        return;
    if (k <= 0) {
        for (int j = 0; j < n; j++)
            for (int i = 0; i < m; i++)
                C[i + (size_t)ldc * j] = beta == 0 ? 0 : beta * C[i + (size_t)ldc * j];
        return;
    }
    if ((long)m * n * k <= RC_LA_SMALL3) {
        int at = is_t(ta), bt = is_t(tb);
        if (!at) {
            gemm_small_n(bt, m, n, k, alpha, A, lda, B, ldb, beta, C, ldc);
            return;
        }
        rc_la_k_gemm_t(bt, m, n, k, alpha, A, lda, B, ldb, beta, C, ldc);
        return;
    }
    cblas_dgemm(CblasColMajor, tr(ta), tr(tb), m, n, k, alpha, A, lda, B, ldb, beta, C, ldc);
}

RC_LA_KERNEL void rc_la_gemv(char ta, int m, int n, double alpha, const double *A, int lda,
                             const double *x, double beta, double *y)
{
    if (m <= 0 || n <= 0) {
        int len = (ta == 'T' || ta == 't') ? n : m;
        for (int i = 0; i < len; i++)
            y[i] = beta == 0 ? 0 : beta * y[i];
        return;
    }
    if ((long)m * n <= RC_LA_SMALL2) {
        if (is_t(ta))
            rc_la_k_gemv_t(m, n, alpha, A, lda, x, beta, y);
        else
            rc_la_k_gemv_n(m, n, alpha, A, lda, x, beta, y);
        return;
    }
    cblas_dgemv(CblasColMajor, tr(ta), m, n, alpha, A, lda, x, 1, beta, y, 1);
}

void rc_la_trsm_upper(char ta, int n, int nrhs, const double *R, int ldr, double *B, int ldb)
{
    if (n <= 0 || nrhs <= 0)
        return;
    if ((long)n * n * nrhs <= RC_LA_SMALL3) {
        rc_la_k_trsm_upper(is_t(ta), n, nrhs, R, ldr, B, ldb);
        return;
    }
    cblas_dtrsm(CblasColMajor, CblasLeft, CblasUpper, tr(ta), CblasNonUnit, n, nrhs, 1.0, R, ldr,
                B, ldb);
}

/* Up to this order a square LU is the library's panel elimination (lu_panels): OpenBLAS's
 * dgetrf spends more on its per-column calls (idamax, dgemv, dswap, dscal) than on the
 * arithmetic of the 8..32-row stage blocks of small models (quarter car: 16, Duffing: 8), and
 * with the AVX2 version of the loops it is also slower up to order 100 (rail-full's reduced
 * stage blocks, order 76: 23.3 against 17.6 us; order 100: 42.7 against 34.9 us; order 136:
 * 84 against 100 us, best of 5 series, one thread; doc/validation.md). */
#define RC_LA_SMALL_LU 100

/* rc_la_k_lower_update and rc_la_k_lower_apply compiled for the processor (RC_LA_KERNEL). */
RC_LA_KERNEL static void lower_update(int mb, int ncol, int k, const double *L21, int lda,
                                      double *C, int ldc)
{
    rc_la_k_lower_update(mb, ncol, k, L21, lda, C, ldc);
}

RC_LA_KERNEL static void lower_apply(int kb, int ke, int n, const double *LU, size_t lda, int nc,
                                     double *X, size_t ldx);

void rc_la_lu_apply_linv(int m, int ncol, int k, const double *LU, int lda, const int *ipiv,
                         double *C, int ldc)
{
    int mb = m - k, big = (long)(mb > 0 ? mb : 1) * ncol * k > RC_LA_SMALL3;
    /* the interchanges row by row across the columns (each column takes them in the same
     * order as alone; one test of ipiv per row instead of per row and column) */
    rc_la_k_pivot_cols(0, k, ipiv, ncol, C, (size_t)ldc);
    if (big) { /* the top rows by dtrsm on all columns at once (BLAS 3) */
        cblas_dtrsm(CblasColMajor, CblasLeft, CblasLower, CblasNoTrans, CblasUnit, k, ncol, 1.0,
                    LU, lda, C, ldc);
        if (mb > 0)
            rc_la_gemm('N', 'N', mb, ncol, k, -1.0, LU + k, lda, C, ldc, 1.0, C + k, ldc);
        return;
    }
    /* the top rows: L11 (unit lower) solved in place, four columns of L per pass over all
     * columns of C (each entry takes the column-by-column substitution's operations) */
    lower_apply(0, k, k, LU, (size_t)lda, ncol, C, (size_t)ldc);
    if (mb > 0)
        lower_update(mb, ncol, k, LU + k, lda, C, ldc);
}

RC_LA_KERNEL static void lower_apply(int kb, int ke, int n, const double *LU, size_t lda, int nc,
                                     double *X, size_t ldx)
{
    rc_la_k_lower_apply(kb, ke, n, LU, lda, nc, X, ldx);
}

/* rc_la_k_upper_solve compiled for the processor. */
RC_LA_KERNEL static void upper_solve(int n, const double *LU, size_t lda, int nc, double *X,
                                     size_t ldx)
{
    rc_la_k_upper_solve(n, LU, lda, nc, X, ldx);
}

int rc_la_lu_generic(int m, int n, double *A, int lda, int *ipiv)
{
    return rc_la_k_lu_panels(m, n, A, (size_t)lda, ipiv);
}

/* The square orders of the stage blocks at NCOL 4 with 2, 3, 4 and 7 states (or rest states:
 * Duffing and the quarter car 8, bus-half 16, bus-full 28), eliminated by rc_la_k_lu_fixed
 * with the order a literal: the panels and columns written out, every loop of the elimination
 * with a literal start and length, 757 instead of 1716 instructions a call of order 8
 * (Duffing's 36 286 stage LUs; the loops with the order literal but the panels and columns
 * looped over before) and 11.8 instead of 18.0 thousand of order 28 (bus-full's 13 260;
 * callgrind, inclusive). */
#define RC_LA_LU_ORDERS(X) X(8) X(12) X(16) X(28)

/* rc_la_k_lu_panels, by rc_la_k_lu_fixed with the order a literal for RC_LA_LU_ORDERS. */
RC_LA_KERNEL static int lu_panels(int m, int n, double *A, int lda, int *ipiv)
{
#define RC_LA_LU_CASE(K)                                                                           \
    case K:                                                                                        \
        return rc_la_k_lu_fixed(K, K, A, (size_t)lda, ipiv);
    switch (m == n ? n : 0) {
        RC_LA_LU_ORDERS(RC_LA_LU_CASE)
    default:
        return rc_la_k_lu_panels(m, n, A, (size_t)lda, ipiv);
    }
#undef RC_LA_LU_CASE
}

int rc_la_lu_panel(int m, int n, double *A, int lda, int *ipiv)
{
    if (m <= 0 || n <= 0)
        return 0;
    if (m < n)
        return -1;
    return lu_panels(m, n, A, lda, ipiv);
}

int rc_la_lu(int m, int n, double *A, int lda, int *ipiv)
{
    int info = 0;
    if (m <= 0 || n <= 0)
        return 0;
    if (m == n && n <= RC_LA_SMALL_LU)
        return lu_panels(n, n, A, lda, ipiv);
    dgetrf_(&m, &n, A, &lda, ipiv, &info);
    return info;
}

/* Below this n * n * nrhs a solve is the library's substitution (lower_apply, upper_solve) on
 * four columns at a time; above, dgetrs. */
#define RC_LA_SMALL_SOLVE (4 * RC_LA_SMALL3)

int rc_la_lu_solve(char trans, int n, int nrhs, const double *LU, int lda, const int *ipiv,
                   double *B, int ldb)
{
    int info = 0;
    if (n <= 0 || nrhs <= 0)
        return 0;
    if (!is_t(trans) && (long)n * n * nrhs <= RC_LA_SMALL_SOLVE) {
        for (int c = 0; c < nrhs; c++)
            rc_la_pivot_rows(n, ipiv, B + (size_t)ldb * c);
        for (int c = 0; c < nrhs; c += 4) {
            int nc = nrhs - c < 4 ? nrhs - c : 4;
            double *X = B + (size_t)ldb * c;
            lower_apply(0, n, n, LU, (size_t)lda, nc, X, (size_t)ldb);
            upper_solve(n, LU, (size_t)lda, nc, X, (size_t)ldb);
        }
        return 0;
    }
    dgetrs_(&trans, &n, &nrhs, LU, &lda, ipiv, B, &ldb, &info, 1);
    return info;
}

/* The pivots' moduli are multiplied within [2^-RC_LA_DET_EXP, 2^RC_LA_DET_EXP]: a factor
 * outside it, or a product leaving it, has its binary exponent split off (frexp, exact), so
 * that no product overflows or underflows (2^(2 RC_LA_DET_EXP) stays in the normal range) and
 * one log of the product replaces a log per pivot. */
#define RC_LA_DET_EXP 500

int rc_la_lu_det_sign(int n, const double *LU, int lda, const int *ipiv, double *logabs)
{
    const double hi = ldexp(1.0, RC_LA_DET_EXP), lo = ldexp(1.0, -RC_LA_DET_EXP);
    int sign = 1;
    long e2 = 0; /* the exponents split off: |det| = prod 2^e2 */
    double prod = 1;
    for (int i = 0; i < n; i++) {
        double d = LU[i + (size_t)lda * i];
        if (d == 0) {
            if (logabs)
                *logabs = -INFINITY;
            return 0;
        }
        if (d < 0)
            sign = -sign;
        if (ipiv[i] != i + 1)
            sign = -sign;
        double a = fabs(d);
        int e;
        if (a > hi || a < lo) {
            a = frexp(a, &e);
            e2 += e;
        }
        prod *= a;
        if (prod > hi || prod < lo) {
            prod = frexp(prod, &e);
            e2 += e;
        }
    }
    if (logabs)
        *logabs = log(prod) + (double)e2 * M_LN2;
    return sign;
}

int rc_la_eig_lwork(int n) { return n < 1 ? 4 : 8 * n + 64; }

int rc_la_eig(int n, double *A, int lda, double *wr, double *wi, double *VR, int ldvr,
              double *work, int lwork)
{
    int info = 0, one = 1;
    if (n <= 0)
        return 0;
    for (int j = 0; j < n; j++)
        if (!rc_all_finite(A + (size_t)lda * j, (size_t)n))
            return -4;
    double dummy = 0;
    dgeev_("N", VR ? "V" : "N", &n, A, &lda, wr, wi, &dummy, &one, VR ? VR : &dummy,
           VR ? &ldvr : &one, work, &lwork, &info, 1, 1);
    return info;
}

int rc_la_sygv_lwork(int n) { return n < 1 ? 4 : 8 * n + 64; }

int rc_la_sygv(int n, double *K, int ldk, double *M, int ldm, double *w, int want_vectors,
               double *work, int lwork)
{
    int info = 0, itype = 1;
    if (n <= 0)
        return 0;
    dsygv_(&itype, want_vectors ? "V" : "N", "U", &n, K, &ldk, M, &ldm, w, work, &lwork, &info,
           1, 1);
    return info;
}

int rc_la_svd_lwork(int m, int n)
{
    int mx = m > n ? m : n, mn = m < n ? m : n;
    return 5 * mn + 3 * mx + 64;
}

int rc_la_svd(int m, int n, double *A, int lda, double *s, double *VT, int ldvt, double *work,
              int lwork)
{
    int info = 0, one = 1;
    if (m <= 0 || n <= 0)
        return 0;
    double dummy = 0;
    dgesvd_("N", VT ? "A" : "N", &m, &n, A, &lda, s, &dummy, &one, VT ? VT : &dummy,
            VT ? &ldvt : &one, work, &lwork, &info, 1, 1);
    return info;
}

int rc_la_stev(int n, double *d, double *e, double *Z, int ldz, double *work)
{
    int info = 0, one = 1;
    if (n <= 0)
        return 0;
    double dummy = 0;
    dstev_(Z ? "V" : "N", &n, d, e, Z ? Z : &dummy, Z ? &ldz : &one, work, &info, 1);
    return info;
}

int rc_la_zgesv(int n, int nrhs, double *A, int lda, int *ipiv, double *B, int ldb)
{
    int info = 0;
    if (n <= 0 || nrhs <= 0)
        return 0;
    zgesv_(&n, &nrhs, A, &lda, ipiv, B, &ldb, &info);
    return info;
}

/* ---------------------------------------------------------------------------------------------
 * Periodic eigenvalues
 * ------------------------------------------------------------------------------------------- */
struct rc_la_periodic {
    int n, p, pmax, ldwork, liwork; /* p factors used of the pmax allotted */
    double *mats, *tau, *dwork, *beta;
    int *sig, *qind, *scal, *iwork;
};

rc_la_periodic *rc_la_periodic_create(int n, int p)
{
    if (n < 1 || p < 1)
        return NULL;
    rc_la_periodic *w = rc_calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->n = n;
    w->p = w->pmax = p;
    /* MB03BD: LDWORK >= K + max(2N, 8K), LIWORK >= 2K + N; MB03VD: N */
    w->ldwork = p + (2 * n > 8 * p ? 2 * n : 8 * p);
    w->liwork = 2 * p + n;
    w->mats = rc_calloc((size_t)n * n * p, sizeof(double));
    w->tau = rc_calloc((size_t)(n > 1 ? n - 1 : 1) * p, sizeof(double));
    w->dwork = rc_calloc((size_t)w->ldwork, sizeof(double));
    w->beta = rc_calloc((size_t)n, sizeof(double));
    w->sig = rc_calloc((size_t)p, sizeof(int));
    w->qind = rc_calloc((size_t)p, sizeof(int));
    w->scal = rc_calloc((size_t)n, sizeof(int));
    w->iwork = rc_calloc((size_t)w->liwork, sizeof(int));
    if (!w->mats || !w->tau || !w->dwork || !w->beta || !w->sig || !w->qind || !w->scal ||
        !w->iwork) {
        rc_la_periodic_free(w);
        return NULL;
    }
    for (int k = 0; k < p; k++)
        w->sig[k] = 1;
    return w;
}

void rc_la_periodic_free(rc_la_periodic *w)
{
    if (!w)
        return;
    free(w->mats);
    free(w->tau);
    free(w->dwork);
    free(w->beta);
    free(w->sig);
    free(w->qind);
    free(w->scal);
    free(w->iwork);
    free(w);
}

double *rc_la_periodic_mats(rc_la_periodic *w) { return w ? w->mats : NULL; }

int rc_la_periodic_set_count(rc_la_periodic *w, int p)
{
    if (!w || p < 1 || p > w->pmax)
        return -1;
    w->p = p;
    return 0;
}

double rc_la_lu_inv_norm1(int n, const double *LU, int lda, const int *ipiv, double *work)
{
    return rc_la_k_inv_norm1(n, LU, lda, ipiv, work);
}

int rc_la_periodic_eig(rc_la_periodic *w, double *wr, double *wi)
{
    int n = w->n, p = w->p, ilo = 1, ihi = n, info = 0, iwarn = 0, hess = 1, one = 1;
    int ldtau = n > 1 ? n - 1 : 1;
    mb03vd_(&n, &p, &ilo, &ihi, w->mats, &n, &n, w->tau, &ldtau, w->dwork, &info);
    if (info)
        return info < 0 ? info : 1000 + info;
    /* MB03VD leaves its reflectors below the Hessenberg (A_1) and triangular (A_k, k > 1)
     * parts; the periodic QZ reads the full factors */
    size_t nn = (size_t)n * n;
    for (int k = 0; k < p; k++)
        for (int j = 0; j < n; j++)
            for (int i = j + (k ? 1 : 2); i < n; i++)
                w->mats[(size_t)k * nn + i + (size_t)n * j] = 0;
    /* Kressner's periodic QZ (MB03BD) with careful deflation: its eigenvalues come as
     * (alphar + i alphai) / beta * 2^scal, so moduli spanning any range neither overflow nor
     * lose relative accuracy. MB03WD (periodic QR) was used before; it returned wrong
     * eigenvalues, a complex pair split into two reals, for strongly non-normal factors with
     * near-double pairs (the stiff Maxwell elements of rail-full). */
    double q = 0;
    mb03bd_("E", "C", "N", w->qind, &p, &n, &hess, &ilo, &ihi, w->sig, w->mats, &n, &n, &q, &one,
            &one, wr, wi, w->beta, w->scal, w->iwork, &w->liwork, w->dwork, &w->ldwork, &iwarn,
            &info, 1, 1, 1);
    if (info)
        return info;
    for (int i = 0; i < n; i++) {
        if (w->beta[i] == 0)
            return 2000 + i + 1; /* an infinite eigenvalue: cannot be, the factors are finite */
        double f = ldexp(1.0, w->scal[i]) / w->beta[i];
        wr[i] *= f;
        wi[i] *= f;
    }
    /* iwarn in 1..n-1: the 2 x 2 blocks revealed nothing about their eigenvalues */
    return iwarn > 0 && iwarn < n ? 3000 + iwarn : 0;
}

/* ---------------------------------------------------------------------------------------------
 * FFT
 * ------------------------------------------------------------------------------------------- */
/* FFTW's planner and plan destruction use tables global to the process (only fftw_execute is
 * thread-safe), so separate problems in threads of one process must not plan at the same
 * time. This one mutex is the library's only static object: the state it guards is FFTW's,
 * not ridecont's, and it is shared by every FFTW caller in the process that uses these
 * functions. */
static pthread_mutex_t fftw_planner_lock = PTHREAD_MUTEX_INITIALIZER;

struct rc_la_fft {
    int len;
    double *in;
    fftw_complex *out;
    fftw_plan plan; /* NULL for a power of two: SLICOT's DG01ND on xr, xi */
    double *xr, *xi;
};

/* 1 when len is a power of two from 4 to 1 024: SLICOT's DG01ND takes those without a plan.
 * FFTW's first plan in a process costs about 2 ms (the registration of its solvers, 1.3 ms,
 * then the plan, with FFTW_ESTIMATE): more than the monitors' weighted columns of a whole
 * quarter-car branch spend in their transforms, for which DG01ND's 3 us a transform of 256
 * values (FFTW's: 0.9 us) is as good. Its radix-2 loops fall behind FFTW's codelets with the
 * length (6 times at 4 096, 30 times at 65 536): longer transforms, whose plan their cost
 * amortizes, are FFTW's. */
#define FFT_SLICOT_MAX 1024
static int fft_slicot(int len)
{
    return len >= 4 && len <= FFT_SLICOT_MAX && (len & (len - 1)) == 0;
}

rc_la_fft *rc_la_fft_create(int len)
{
    if (len < 2)
        return NULL;
    rc_la_fft *f = rc_calloc(1, sizeof *f);
    if (!f)
        return NULL;
    f->len = len;
    f->in = fftw_malloc(sizeof(double) * (size_t)len);
    f->out = fftw_malloc(sizeof(fftw_complex) * (size_t)(len / 2 + 1));
    if (!f->in || !f->out) {
        rc_la_fft_free(f);
        return NULL;
    }
    if (fft_slicot(len)) {
        f->xr = malloc(sizeof(double) * (size_t)(len + 2));
        if (!f->xr) {
            rc_la_fft_free(f);
            return NULL;
        }
        f->xi = f->xr + len / 2 + 1;
        return f;
    }
    pthread_mutex_lock(&fftw_planner_lock);
    f->plan = fftw_plan_dft_r2c_1d(len, f->in, f->out, FFTW_ESTIMATE);
    pthread_mutex_unlock(&fftw_planner_lock);
    if (!f->plan) {
        rc_la_fft_free(f);
        return NULL;
    }
    return f;
}

void rc_la_fft_free(rc_la_fft *f)
{
    if (!f)
        return;
    if (f->plan) {
        pthread_mutex_lock(&fftw_planner_lock);
        fftw_destroy_plan(f->plan);
        pthread_mutex_unlock(&fftw_planner_lock);
    }
    fftw_free(f->in);
    fftw_free(f->out);
    free(f->xr);
    free(f);
}

int rc_la_fft_len(const rc_la_fft *f) { return f ? f->len : 0; }
double *rc_la_fft_in(rc_la_fft *f) { return f->in; }

const double *rc_la_fft_exec(rc_la_fft *f)
{
    if (f->plan) {
        fftw_execute(f->plan);
        return (const double *)f->out;
    }
    /* DG01ND: the even samples in xr, the odd ones in xi (n = len / 2 of each); out: the
     * transform's n + 1 values in xr + i xi, with FFTW's sign and scale */
    int n = f->len / 2, info = 0;
    for (int j = 0; j < n; j++) {
        f->xr[j] = f->in[2 * j];
        f->xi[j] = f->in[2 * j + 1];
    }
    dg01nd_("D", &n, f->xr, f->xi, &info);
    double *out = (double *)f->out;
    for (int q = 0; q <= n; q++) {
        out[2 * q] = f->xr[q];
        out[2 * q + 1] = f->xi[q];
    }
    return out;
}
