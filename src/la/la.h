/*
 * la — dense linear algebra over LAPACK/BLAS (OpenBLAS), the periodic eigenvalue problem over
 * SLICOT, and real FFTs over FFTW.
 *
 * Contract: thin wrappers; matrices are column-major with explicit leading dimensions; no
 * function allocates memory except the *_create functions, whose workspaces are then reused.
 * Return values are LAPACK's INFO (0 ok, < 0 bad argument, > 0 numerical failure) unless said
 * otherwise.
 */
#ifndef RC_LA_H
#define RC_LA_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Element (i, j) of a column-major matrix with leading dimension ld. */
static inline double *rc_la_at(double *a, int ld, int i, int j)
{
    return a + (size_t)i + (size_t)ld * (size_t)j;
}

/* b := P b for the row interchanges ipiv of an LU factorization (LAPACK's 1-based pivots: row
 * i exchanged with row ipiv[i] - 1, for i = 0 .. n-1 in turn). */
static inline void rc_la_pivot_rows(int n, const int *ipiv, double *b)
{
    for (int i = 0; i < n; i++) {
        int p = ipiv[i] - 1;
        if (p != i) {
            double t = b[i];
            b[i] = b[p];
            b[p] = t;
        }
    }
}

/* C = alpha * op(A) * op(B) + beta * C, op = 'N' or 'T' (BLAS dgemm). */
void rc_la_gemm(char ta, char tb, int m, int n, int k, double alpha, const double *A, int lda,
                const double *B, int ldb, double beta, double *C, int ldc);
/* y = alpha * op(A) * x + beta * y (BLAS dgemv). */
void rc_la_gemv(char ta, int m, int n, double alpha, const double *A, int lda, const double *x,
                double beta, double *y);
/* Solves op(R) X = B in place, R upper triangular n x n, B n x nrhs (BLAS dtrsm). */
void rc_la_trsm_upper(char ta, int n, int nrhs, const double *R, int ldr, double *B, int ldb);

/* LU with partial pivoting of an m x n matrix (dgetrf; a square one up to order 100 by the
 * library's elimination, rc_la_lu_panel); ipiv has min(m,n) entries. */
int rc_la_lu(int m, int n, double *A, int lda, int *ipiv);
/* Solves op(A) X = B with the LU from rc_la_lu (dgetrs; up to n * n * nrhs = 32768 for
 * 'N' by the library's loops, four columns at a time, each exactly as alone). */
int rc_la_lu_solve(char trans, int n, int nrhs, const double *LU, int lda, const int *ipiv,
                   double *B, int ldb);
/* LU with partial pivoting of a tall m x n panel (m >= n) by the library's own elimination,
 * dgetf2's pivot choice and order of operations with the trailing update delayed over four
 * columns (no BLAS calls: for the 2n x n panels of the cyclic reduction OpenBLAS's
 * per-column calls cost more than the arithmetic; rc_la_lu uses it up to order 100). Contract of
 * rc_la_lu: P A = L U with L unit lower trapezoidal m x n below the diagonal, U upper n x n,
 * 1-based ipiv[n]; returns 0, the first zero pivot (1-based) when U is singular, -1 when
 * m < n. */
int rc_la_lu_panel(int m, int n, double *A, int lda, int *ipiv);
/* C := L^{-1} P C for the factors of the first k columns of an m-row LU (rc_la_lu_panel or
 * rc_la_lu): the k row interchanges, then the k Gauss transforms on all m rows, so that rows
 * 0..k-1 of C hold L11^{-1} (P C)_top and rows k..m-1 (P C)_bottom - L21 times those. C is
 * m x ncol. */
void rc_la_lu_apply_linv(int m, int ncol, int k, const double *LU, int lda, const int *ipiv,
                         double *C, int ldc);
/* Sign of det(A) and log|det(A)| from an LU of a square matrix (or of P L U's n x n U and
 * n interchanges of a panel). Sign 0 when singular. log|det| is one log of the pivots'
 * product (rescaled by powers of 2 against overflow and underflow), not a sum of logs: it
 * agrees with the sum to rounding, relative 1e-16 times a few n. */
int rc_la_lu_det_sign(int n, const double *LU, int lda, const int *ipiv, double *logabs);

/* Eigenvalues (and optionally right eigenvectors, VR n x n) of a general n x n matrix
 * (dgeev). A is overwritten. work needs rc_la_eig_lwork(n) doubles. Returns dgeev's info, or
 * -4 (dgeev's code for A) without calling it when A has an entry that is not finite: newer
 * LAPACKs reject such an A through xerbla, which prints, and a library must not. */
int rc_la_eig_lwork(int n);
int rc_la_eig(int n, double *A, int lda, double *wr, double *wi, double *VR, int ldvr,
              double *work, int lwork);
/* Generalized symmetric-definite eigenproblem K x = lambda M x (dsygv, itype 1), eigenvalues
 * ascending in w, eigenvectors in K (M-orthonormal) when want_vectors. work needs
 * rc_la_sygv_lwork(n) doubles. */
int rc_la_sygv_lwork(int n);
int rc_la_sygv(int n, double *K, int ldk, double *M, int ldm, double *w, int want_vectors,
               double *work, int lwork);
/* Singular values of an m x n matrix and the right singular vectors (VT n x n, rows) (dgesvd,
 * A overwritten). work needs rc_la_svd_lwork(m, n) doubles. */
int rc_la_svd_lwork(int m, int n);
int rc_la_svd(int m, int n, double *A, int lda, double *s, double *VT, int ldvt, double *work,
              int lwork);
/* Eigenvalues (ascending, in d) and orthonormal eigenvectors (Z n x n, when non-NULL) of the
 * symmetric tridiagonal matrix with diagonal d[n] and off-diagonal e[n-1] (dstev; e is
 * destroyed). work needs max(1, 2n-2) doubles. */
int rc_la_stev(int n, double *d, double *e, double *Z, int ldz, double *work);
/* Complex linear solve (zgesv); A and B are interleaved (re, im) column-major. */
int rc_la_zgesv(int n, int nrhs, double *A, int lda, int *ipiv, double *B, int ldb);

/* ---------------------------------------------------------------------------------------------
 * Periodic eigenvalue problem: the eigenvalues of the product A_1 A_2 ... A_p of p real n x n
 * matrices without forming it, by SLICOT's periodic Hessenberg reduction (MB03VD) and periodic
 * QZ algorithm (MB03BD) [Bojanczyk, Golub & Van Dooren 1992; Kressner 2001]. Eigenvalues whose
 * moduli differ by many orders of magnitude keep their relative accuracy.
 * ------------------------------------------------------------------------------------------- */
typedef struct rc_la_periodic rc_la_periodic;
rc_la_periodic *rc_la_periodic_create(int n, int p);
void rc_la_periodic_free(rc_la_periodic *w);
/* The array where the caller stores A_k (k = 1..p) as n x n column-major blocks:
 * A_k starts at mats + (k-1)*n*n. It is overwritten by rc_la_periodic_eig. */
double *rc_la_periodic_mats(rc_la_periodic *w);
/* The number of factors the next rc_la_periodic_eig takes, the first p blocks of
 * rc_la_periodic_mats (1 <= p <= the p of rc_la_periodic_create, which is also the default);
 * -1 when outside, the count then unchanged. */
int rc_la_periodic_set_count(rc_la_periodic *w, int p);
/* Computes the eigenvalues (wr, wi of length n) of the product. Returns 0, > 0 when the QZ
 * iteration did not converge or the eigenvalues may be wrong, < 0 on a bad argument. */
int rc_la_periodic_eig(rc_la_periodic *w, double *wr, double *wi);
/* An estimate of |A^-1|_1 of an n x n matrix from its LU (rc_la_lu, ipiv 1-based), by Hager's
 * method (W. W. Hager, Condition estimates, SIAM J. Sci. Stat. Comput. 5(2), 1984): a lower
 * bound that is almost always within a factor 3, from at most 5 pairs of solves with A and
 * A^T, so O(n^2) against the LU's O(n^3). work[2n]. INFINITY when U has a zero pivot. */
double rc_la_lu_inv_norm1(int n, const double *LU, int lda, const int *ipiv, double *work);

/* ---------------------------------------------------------------------------------------------
 * Real FFT of a fixed length: SLICOT's DG01ND for a power of two from 4 to 1 024 (no plan),
 * FFTW otherwise. Creating and freeing an FFTW transform take a process-wide lock around FFTW's
 * planner (which is not thread-safe), so threads may create, run and free their own
 * transforms at the same time; one transform is used by one thread at a time.
 * ------------------------------------------------------------------------------------------- */
typedef struct rc_la_fft rc_la_fft;
rc_la_fft *rc_la_fft_create(int len);
void rc_la_fft_free(rc_la_fft *f);
int rc_la_fft_len(const rc_la_fft *f);
/* The input buffer (len doubles) to fill before rc_la_fft_exec. */
double *rc_la_fft_in(rc_la_fft *f);
/* Forward transform; out holds len/2 + 1 complex values (re, im interleaved), unnormalized:
 * X_k = sum_j x_j exp(-2 pi i j k / len). */
const double *rc_la_fft_exec(rc_la_fft *f);

#ifdef __cplusplus
}
#endif
#endif
