/* la and coll internals: the small-size loop paths against the optimized BLAS/LAPACK paths, the
 * periodic Schur eigenvalues of products with known spectra, Gauss-Legendre tables, and the
 * cyclic block reduction against a dense LU of the same system. */
#include "test_util.h"

#include <float.h>
#include <pthread.h>

#include "../src/coll/coll_impl.h"
#include "../src/floquet/floquet_impl.h"
#include "../src/la/la_impl.h"

static double frand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffff) / 65535.0 - 0.5;
}

/* rc_la_gemm/gemv/trsm/lu_solve/lu_apply_linv take plain loops below a size threshold and the
 * optimized library above it: both must agree to rounding (1e-12 relative). */
static void test_small_and_large_paths(void **state)
{
    (void)state;
    unsigned seed = 7;
    const int sizes[3] = {5, 24, 70};
    for (int t = 0; t < 3; t++) {
        int n = sizes[t];
        double *A = malloc(sizeof(double) * n * n), *B = malloc(sizeof(double) * n * 3);
        double *C = malloc(sizeof(double) * n * 3), *X = malloc(sizeof(double) * n * 3);
        int *piv = malloc(sizeof(int) * n);
        for (int i = 0; i < n * n; i++)
            A[i] = frand(&seed) + (i % (n + 1) == 0 ? n : 0); /* diagonally dominant */
        for (int i = 0; i < n * 3; i++)
            B[i] = frand(&seed);
        /* C = A B by gemm, compared with a naive sum */
        rc_la_gemm('N', 'N', n, 3, n, 1.0, A, n, B, n, 0.0, C, n);
        for (int j = 0; j < 3; j++)
            for (int i = 0; i < n; i++) {
                double acc = 0;
                for (int k = 0; k < n; k++)
                    acc += A[i + n * k] * B[k + n * j];
                assert_rel_floor(C[i + n * j], acc, 1e-12, 1.0);
            }
        /* solve A X = C by LU: X = B */
        double *LU = malloc(sizeof(double) * n * n);
        memcpy(LU, A, sizeof(double) * n * n);
        memcpy(X, C, sizeof(double) * n * 3);
        assert_int_equal(rc_la_lu(n, n, LU, n, piv), 0);
        assert_int_equal(rc_la_lu_solve('N', n, 3, LU, n, piv, X, n), 0);
        for (int i = 0; i < n * 3; i++)
            assert_rel_floor(X[i], B[i], 1e-11, 1.0);
        /* the panel LU of [A; A2] (2n x n): L^{-1} P applied to the panel itself gives
         * [U; 0]; and L U = P [A; A2] */
        double *S = malloc(sizeof(double) * 2 * n * n), *S2 = malloc(sizeof(double) * 2 * n * n);
        int *ppiv = malloc(sizeof(int) * n);
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                S[i + 2 * n * j] = A[i + n * j];
                S[n + i + 2 * n * j] = 3 * frand(&seed); /* larger: rows are swapped */
            }
        memcpy(S2, S, sizeof(double) * 2 * n * n);
        assert_int_equal(rc_la_lu_panel(2 * n, n, S, 2 * n, ppiv), 0);
        rc_la_lu_apply_linv(2 * n, n, n, S, 2 * n, ppiv, S2, 2 * n);
        double scale = 0;
        for (int i = 0; i < n; i++)
            scale = fmax(scale, fabs(S[i + 2 * n * i]));
        for (int j = 0; j < n; j++)
            for (int i = 0; i < 2 * n; i++) {
                double want = i <= j ? S[i + 2 * n * j] : 0;
                assert_true(fabs(S2[i + 2 * n * j] - want) <= 1e-12 * scale);
            }
        /* 16 right-hand sides (four at a time in the loops, dgetrs for n = 70) against one at a
         * time */
        double *B16 = malloc(sizeof(double) * n * 16), *B1 = malloc(sizeof(double) * n * 16);
        for (int i = 0; i < n * 16; i++)
            B16[i] = B1[i] = frand(&seed);
        assert_int_equal(rc_la_lu_solve('N', n, 16, LU, n, piv, B16, n), 0);
        for (int j = 0; j < 16; j++)
            assert_int_equal(rc_la_lu_solve('N', n, 1, LU, n, piv, B1 + n * j, n), 0);
        for (int i = 0; i < n * 16; i++) {
            assert_rel_floor(B16[i], B1[i], 1e-12, 1.0);
            if (n * n * 16 <= 32768) /* the loops: each column exactly as alone */
                assert_true(B16[i] == B1[i]);
        }
        free(B16);
        free(B1);
        free(ppiv);
        free(A);
        free(B);
        free(C);
        free(X);
        free(piv);
        free(LU);
        free(S);
        free(S2);
    }
}

extern void dgetrf_(const int *m, const int *n, double *a, const int *lda, int *ipiv, int *info);

/* rc_la_lu's own elimination (orders up to 100) against LAPACK's dgetrf on the same matrices:
 * the same pivots, the same factors to rounding, the same first zero pivot of a singular
 * matrix, and above 100 the LAPACK path itself. Not diagonally dominant, so rows are swapped. */
static void test_small_lu_against_dgetrf(void **state)
{
    (void)state;
    unsigned seed = 11;
    const int sizes[] = {1, 2, 3, 8, 13, 16, 31, 32, 33, 56, 76, 100, 101};
    for (size_t t = 0; t < sizeof sizes / sizeof sizes[0]; t++) {
        int n = sizes[t], lda = n + 3, info = 0;
        double *A = malloc(sizeof(double) * lda * n), *R = malloc(sizeof(double) * lda * n);
        int *piv = malloc(sizeof(int) * n), *rpiv = malloc(sizeof(int) * n);
        for (int sing = 0; sing < 2; sing++) {
            for (int i = 0; i < lda * n; i++)
                A[i] = frand(&seed);
            /* singular: column 1 (column 0 for n = 1) zero, so that its pivot is exactly 0 and
             * the elimination must go on past it */
            if (sing)
                for (int i = 0; i < n; i++)
                    A[i + lda * (n > 1)] = 0;
            memcpy(R, A, sizeof(double) * lda * n);
            int st = rc_la_lu(n, n, A, lda, piv);
            dgetrf_(&n, &n, R, &lda, rpiv, &info);
            assert_int_equal(st, info);
            if (sing)
                assert_true(st > 0);
            for (int i = 0; i < n; i++)
                assert_int_equal(piv[i], rpiv[i]);
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++)
                    assert_true(fabs(A[i + lda * j] - R[i + lda * j]) <= 1e-12 * (1 + fabs(R[i + lda * j])));
        }
        free(A);
        free(R);
        free(piv);
        free(rpiv);
    }
}

/* The textbook elimination rc_la_lu's and rc_la_lu_panel's own path must reproduce: dgetf2's
 * order (pivot, whole-row interchange, reciprocal scaling, rank-1 update skipped for a zero
 * multiplier) on an m x n matrix, m >= n. */
static int plain_lu(int m, int n, double *A, int lda, int *ipiv)
{
    int info = 0;
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < m; i++)
            if (fabs(A[i + lda * k]) > fabs(A[p + lda * k]))
                p = i;
        ipiv[k] = p + 1;
        if (A[p + lda * k] == 0) {
            if (!info)
                info = k + 1;
            continue;
        }
        for (int j = 0; j < n; j++) {
            double t = A[k + lda * j];
            A[k + lda * j] = A[p + lda * j];
            A[p + lda * j] = t;
        }
        double piv = A[k + lda * k], r = 1.0 / piv;
        for (int i = k + 1; i < m; i++)
            A[i + lda * k] = fabs(piv) >= DBL_MIN ? A[i + lda * k] * r : A[i + lda * k] / piv;
        for (int j = k + 1; j < n; j++) {
            double a = A[k + lda * j];
            if (a != 0)
                for (int i = k + 1; i < m; i++)
                    A[i + lda * j] -= A[i + lda * k] * a;
        }
    }
    return info;
}

/* The column-by-column substitution rc_la_lu_solve's own path must reproduce. */
static void plain_solve(int n, const double *LU, int lda, const int *ipiv, double *b)
{
    for (int i = 0; i < n; i++) {
        double t = b[i];
        b[i] = b[ipiv[i] - 1];
        b[ipiv[i] - 1] = t;
    }
    for (int k = 0; k < n; k++)
        if (b[k] != 0)
            for (int i = k + 1; i < n; i++)
                b[i] -= LU[i + lda * k] * b[k];
    for (int k = n - 1; k >= 0; k--) {
        b[k] /= LU[k + lda * k];
        if (b[k] != 0)
            for (int i = 0; i < k; i++)
                b[i] -= LU[i + lda * k] * b[k];
    }
}

/* rc_la_lu's panel elimination and rc_la_lu_solve's blocked substitution (four columns of the
 * factors per pass, four right-hand sides interleaved) against the plain loops above: for the
 * orders of the condensation's stage blocks (2 .. 136: 14 and 34 states, NCOL 4, with and
 * without the kinematic rows) on general, singular (a zero column: the same first zero
 * pivot, the elimination going on past it) and near-singular matrices (two columns equal to
 * 1e-13), the same pivots and factors and the same solutions bit for bit (up to the sign of
 * zeros) where the library's loops run (LU to order 100 and the tall panels of the cyclic
 * reduction, solves to n^2 nrhs = 32768), to
 * 1e-12 where LAPACK runs; the solutions of the regular systems satisfy A x = b to 1e-10. */
static void test_blocked_lu_and_solves(void **state)
{
    (void)state;
    unsigned seed = 23;
    const int sizes[] = {2, 4, 5, 7, 14, 28, 32, 34, 56, 76, 136};
    const int nrhs_list[] = {1, 3, 16};
    for (size_t t = 0; t < sizeof sizes / sizeof sizes[0]; t++) {
        int n = sizes[t], lda = n + 3;
        double *A = malloc(sizeof(double) * lda * n), *F = malloc(sizeof(double) * lda * n);
        double *R = malloc(sizeof(double) * lda * n);
        int *piv = malloc(sizeof(int) * n), *rpiv = malloc(sizeof(int) * n);
        double *B = malloc(sizeof(double) * lda * 16), *X = malloc(sizeof(double) * lda * 16);
        double *Y = malloc(sizeof(double) * lda * 16);
        for (int kind = 0; kind < 3; kind++) {
            for (int i = 0; i < lda * n; i++)
                A[i] = frand(&seed);
            if (kind == 1) /* singular: column 1 (0 for n = 1) exactly zero */
                for (int i = 0; i < n; i++)
                    A[i + lda * (n > 1)] = 0;
            if (kind == 2) /* near-singular: column n-1 = column 0 + 1e-13 */
                for (int i = 0; i < n; i++)
                    A[i + lda * (n - 1)] = A[i] + 1e-13 * frand(&seed);
            memcpy(F, A, sizeof(double) * lda * n);
            memcpy(R, A, sizeof(double) * lda * n);
            int st = rc_la_lu(n, n, F, lda, piv), rst = plain_lu(n, n, R, lda, rpiv);
            assert_int_equal(st, rst);
            assert_true(kind == 1 ? st > 0 : st == 0);
            for (int i = 0; i < n; i++)
                assert_int_equal(piv[i], rpiv[i]);
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++) {
                    double f = F[i + lda * j], r = R[i + lda * j];
                    if (n <= 100) /* the library's elimination, rail-full's 76 too */
                        assert_true(f == r);
                    else
                        assert_true(fabs(f - r) <= 1e-12 * (1 + fabs(r)));
                }
            if (kind == 1)
                continue;
            for (size_t q = 0; q < sizeof nrhs_list / sizeof nrhs_list[0]; q++) {
                int nrhs = nrhs_list[q];
                for (int i = 0; i < lda * nrhs; i++)
                    B[i] = X[i] = Y[i] = frand(&seed);
                assert_int_equal(rc_la_lu_solve('N', n, nrhs, F, lda, piv, X, lda), 0);
                for (int c = 0; c < nrhs; c++)
                    plain_solve(n, F, lda, piv, Y + lda * c);
                double xmax = 0;
                for (int c = 0; c < nrhs; c++)
                    for (int i = 0; i < n; i++) {
                        double x = X[i + lda * c], y = Y[i + lda * c];
                        xmax = fmax(xmax, fabs(y));
                        if ((long)n * n * nrhs <= 32768)
                            assert_true(x == y);
                        else
                            assert_true(fabs(x - y) <= 1e-12 * (1 + fabs(y)) * (kind ? 1e13 : 1));
                    }
                if (kind == 2)
                    continue;
                for (int c = 0; c < nrhs; c++)
                    for (int i = 0; i < n; i++) {
                        double acc = 0;
                        for (int k = 0; k < n; k++)
                            acc += A[i + lda * k] * X[k + lda * c];
                        assert_true(fabs(acc - B[i + lda * c]) <= 1e-10 * (1 + xmax));
                    }
            }
        }
        free(A);
        free(F);
        free(R);
        free(piv);
        free(rpiv);
        free(B);
        free(X);
        free(Y);
    }
    /* the cyclic reduction's 2n x n panels (n = 2, 14, 34) by rc_la_lu_panel: bit for bit */
    const int pn[] = {2, 14, 34};
    for (int t = 0; t < 3; t++) {
        int n = pn[t], m = 2 * n, lda = m + 1;
        double *P = malloc(sizeof(double) * lda * n), *Q = malloc(sizeof(double) * lda * n);
        int *piv = malloc(sizeof(int) * n), *rpiv = malloc(sizeof(int) * n);
        for (int i = 0; i < lda * n; i++)
            P[i] = Q[i] = frand(&seed);
        assert_int_equal(rc_la_lu_panel(m, n, P, lda, piv), plain_lu(m, n, Q, lda, rpiv));
        for (int i = 0; i < n; i++)
            assert_int_equal(piv[i], rpiv[i]);
        for (int j = 0; j < n; j++)
            for (int i = 0; i < m; i++)
                assert_true(P[i + lda * j] == Q[i + lda * j]);
        free(P);
        free(Q);
        free(piv);
        free(rpiv);
    }
}

/* The small paths of rc_la_gemm with A not transposed (the Floquet groups' products: n = 14,
 * 34 above the threshold) and of rc_la_lu_apply_linv (the cyclic reduction's merges: 2n rows,
 * 2n + 1 columns) against the textbook loops: the products bit for bit as the dot product of
 * each entry in ascending order (alpha acc + beta c), B plain and transposed, beta 0 and not,
 * more rows than one pass of the accumulation (64) and k not a multiple of four; the top rows
 * of L^{-1} P C bit for bit as column-by-column interchanges and substitution, the bottom rows
 * to 1e-13 of the column's largest entry (their four-column sums round otherwise). */
static void test_small_products_bit_for_bit(void **state)
{
    (void)state;
    unsigned seed = 41;
    const int dims[][3] = {{1, 1, 1}, {3, 2, 5}, {14, 14, 14}, {70, 3, 7}, {130, 2, 9}, {5, 7, 1}};
    for (size_t t = 0; t < sizeof dims / sizeof dims[0]; t++) {
        int m = dims[t][0], n = dims[t][1], k = dims[t][2], lda = m + 2, ldb = k + n + 1;
        int ldc = m + 1;
        double *A = malloc(sizeof(double) * lda * k), *B = malloc(sizeof(double) * ldb * ldb);
        double *C = malloc(sizeof(double) * ldc * n), *D = malloc(sizeof(double) * ldc * n);
        for (int i = 0; i < lda * k; i++)
            A[i] = frand(&seed) * (i % 3 ? 1 : 1e-9);
        for (int i = 0; i < ldb * ldb; i++)
            B[i] = frand(&seed);
        for (int bt = 0; bt < 2; bt++)
            for (int bz = 0; bz < 2; bz++) {
                double alpha = -1.3, beta = bz ? 0 : 0.7;
                for (int i = 0; i < ldc * n; i++)
                    C[i] = D[i] = frand(&seed);
                rc_la_gemm('N', bt ? 'T' : 'N', m, n, k, alpha, A, lda, B, ldb, beta, C, ldc);
                for (int j = 0; j < n; j++)
                    for (int i = 0; i < m; i++) {
                        double acc = 0;
                        for (int l = 0; l < k; l++)
                            acc += A[i + lda * l] * (bt ? B[j + ldb * l] : B[l + ldb * j]);
                        double *d = &D[i + ldc * j];
                        *d = alpha * acc + (beta == 0 ? 0 : beta * *d);
                    }
                for (int i = 0; i < ldc * n; i++)
                    assert_true(C[i] == D[i]);
            }
        free(A);
        free(B);
        free(C);
        free(D);
    }
    const int pn[] = {2, 5, 14};
    for (int t = 0; t < 3; t++) {
        int n = pn[t], m = 2 * n, ld = m + 1, ncol = 2 * n + 1;
        double *P = malloc(sizeof(double) * ld * n), *C = malloc(sizeof(double) * ld * ncol);
        double *D = malloc(sizeof(double) * ld * ncol);
        int *piv = malloc(sizeof(int) * n);
        for (int i = 0; i < ld * n; i++)
            P[i] = frand(&seed);
        for (int i = 0; i < ld * ncol; i++)
            C[i] = D[i] = (i / ld) % 3 == 1 ? 0 : frand(&seed); /* zero columns too */
        assert_int_equal(rc_la_lu_panel(m, n, P, ld, piv), 0);
        rc_la_lu_apply_linv(m, ncol, n, P, ld, piv, C, ld);
        for (int c = 0; c < ncol; c++) {
            double *d = D + ld * c, dmax = 0;
            for (int i = 0; i < n; i++) {
                double x = d[i];
                d[i] = d[piv[i] - 1];
                d[piv[i] - 1] = x;
            }
            for (int j = 0; j < n; j++)
                if (d[j] != 0)
                    for (int i = j + 1; i < m; i++)
                        d[i] -= P[i + ld * j] * d[j];
            for (int i = 0; i < m; i++)
                dmax = fmax(dmax, fabs(d[i]));
            for (int i = 0; i < m; i++) {
                if (i < n)
                    assert_true(C[i + ld * c] == d[i]);
                else
                    assert_true(fabs(C[i + ld * c] - d[i]) <= 1e-13 * dmax);
            }
        }
        free(P);
        free(C);
        free(D);
        free(piv);
    }
}

/* eigenvalues of a product of p factors with a known spectrum: A_k = S D_k S^-1 with block
 * diagonal D_k (rotations and scalings), so the product has eigenvalues prod r_k e^{i sum a_k} */
static void test_periodic_eigenvalues(void **state)
{
    (void)state;
    int n = 4, p = 37;
    rc_la_periodic *w = rc_la_periodic_create(n, p);
    double *mats = rc_la_periodic_mats(w);
    /* S = [1 .3 0 .1; 0 1 .2 0; .1 0 1 .4; 0 .2 0 1], S^-1 computed by LU */
    double S[16] = {1, 0, .1, 0, .3, 1, 0, .2, 0, .2, 1, 0, .1, 0, .4, 1}, Si[16];
    double LU[16];
    int piv[4];
    memcpy(LU, S, sizeof LU);
    rc_la_lu(4, 4, LU, 4, piv);
    for (int j = 0; j < 4; j++) {
        for (int i = 0; i < 4; i++)
            Si[i + 4 * j] = i == j;
        rc_la_lu_solve('N', 4, 1, LU, 4, piv, Si + 4 * j, 4);
    }
    double r1 = 0.99, a1 = 0.05, r2 = 0.45; /* pair: (r1 e^{i a1})^p ; pair: real 0.45 and 0.2 */
    for (int k = 0; k < p; k++) {
        double D[16] = {0}, T[16];
        D[0] = r1 * cos(a1);
        D[1] = r1 * sin(a1);
        D[4] = -r1 * sin(a1);
        D[5] = r1 * cos(a1);
        D[10] = r2;
        D[15] = 0.2;
        rc_la_gemm('N', 'N', 4, 4, 4, 1.0, S, 4, D, 4, 0.0, T, 4);
        rc_la_gemm('N', 'N', 4, 4, 4, 1.0, T, 4, Si, 4, 0.0, mats + 16 * k, 4);
    }
    double wr[4], wi[4];
    assert_int_equal(rc_la_periodic_eig(w, wr, wi), 0);
    rc_floquet_sort(4, wr, wi, 1);
    double mod = pow(r1, p), ang = a1 * p;
    /* the complex pair to 1e-12; 0.45^37 = 1.5e-13 (13 decades below) to 1e-10; 0.2^37 =
     * 1.4e-26 (26 decades below, far outside the 1e-14 range where 1e-6 is required) to
     * 1e-12: an explicit product would give pure rounding */
    print_message("periodic eigenvalues of 37 factors: pair %.2g, 1.5e-13: %.2g, 1.4e-26: %.2g "
                  "(relative errors)\n",
                  fabs(hypot(wr[0], wi[0]) / mod - 1), fabs(wr[2] / pow(r2, p) - 1),
                  fabs(wr[3] / pow(0.2, p) - 1));
    assert_rel(hypot(wr[0], wi[0]), mod, 1e-12);
    assert_rel(fabs(atan2(wi[0], wr[0])), ang, 1e-12);
    assert_rel(wr[2], pow(r2, p), 1e-10);
    assert_rel(wr[3], pow(0.2, p), 1e-12);
    assert_true(wi[2] == 0 && wi[3] == 0);
    rc_la_periodic_free(w);
}

/* Hager's estimate of |A^-1|_1 from an LU against the exact norm of the inverse, n = 1 ... 9:
 * a lower bound (to rounding) and here within a factor 2 (smallest ratio measured 0.77; the
 * transposed solve without its permutation undone gave 0.35: the gradient then points to a
 * worse vertex). The periodic-QZ count: set within 1..p only. */
static void test_inv_norm1(void **state)
{
    (void)state;
    enum { NMAX = 9 };
    double worst = 1;
    for (int n = 1; n <= NMAX; n++)
        for (int c = 0; c < 4; c++) {
            double A[NMAX * NMAX], LU[NMAX * NMAX], X[NMAX * NMAX], work[2 * NMAX];
            int piv[NMAX];
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++)
                    A[i + n * j] = sin(0.7 * (i + 1) * (j + 1) + 0.3 * c) +
                                   (i == j ? 0.2 * c : 0) + (c == 3 && i == 0 ? 1e3 : 0);
            memcpy(LU, A, sizeof(double) * (size_t)(n * n));
            assert_int_equal(rc_la_lu(n, n, LU, n, piv), 0);
            memset(X, 0, sizeof(double) * (size_t)(n * n));
            for (int i = 0; i < n; i++)
                X[i + n * i] = 1;
            assert_int_equal(rc_la_lu_solve('N', n, n, LU, n, piv, X, n), 0);
            double exact = 0;
            for (int j = 0; j < n; j++) {
                double s = 0;
                for (int i = 0; i < n; i++)
                    s += fabs(X[i + n * j]);
                exact = fmax(exact, s);
            }
            double est = rc_la_lu_inv_norm1(n, LU, n, piv, work);
            assert_true(est <= exact * (1 + 1e-12));
            assert_true(est >= exact / 2);
            worst = fmin(worst, est / exact);
        }
    print_message("inverse 1-norm estimates: the smallest ratio to the exact norm %.3g\n", worst);
    /* a zero pivot: infinite */
    double Z[4] = {1, 2, 2, 4}, work[4];
    int zp[2];
    rc_la_lu(2, 2, Z, 2, zp);
    assert_true(isinf(rc_la_lu_inv_norm1(2, Z, 2, zp, work)));
    rc_la_periodic *w = rc_la_periodic_create(3, 5);
    assert_int_equal(rc_la_periodic_set_count(w, 0), -1);
    assert_int_equal(rc_la_periodic_set_count(w, 6), -1);
    assert_int_equal(rc_la_periodic_set_count(w, 5), 0);
    rc_la_periodic_free(w);
}

/* Gauss-Legendre tables: nodes symmetric, weights sum to 1, the rule integrates x^k exactly
 * for k <= 2s - 1, and a_kl integrates the Lagrange basis (row sums = c_k). */
static void test_gauss_tables(void **state)
{
    (void)state;
    for (int s = 1; s <= RC_GAUSS_MAX; s++) {
        rc_gauss g;
        assert_int_equal(rc_gauss_init(&g, s), 0);
        double sum = 0;
        for (int k = 0; k < s; k++)
            sum += g.b[k];
        assert_rel(sum, 1.0, 1e-15);
        for (int p = 0; p <= 2 * s - 1; p++) {
            double q = 0;
            for (int k = 0; k < s; k++)
                q += g.b[k] * pow(g.c[k], p);
            assert_rel(q, 1.0 / (p + 1), 1e-14);
        }
        for (int k = 0; k < s; k++) {
            double rs = 0;
            for (int l = 0; l < s; l++)
                rs += g.a[k * s + l];
            assert_rel(rs, g.c[k], 1e-14);
        }
    }
    /* s = 2: c = 1/2 -+ sqrt(3)/6 */
    rc_gauss g;
    rc_gauss_init(&g, 2);
    assert_rel(g.c[0], 0.5 - sqrt(3) / 6, 1e-15);
}

/* Fills cy's blocks with a random system
 *   A_j x_j + B_j x_{j+1} + P_j q = r_j (x_N = S x_0), sum_j Cb_j x_j + Dq q = rho
 * (nb = nq border rows) and J (M x M, M = N n + nq, zeroed by the caller) and b with the same
 * system densely. dich: A_j = -Phi_j with Phi_j's diagonal alternating 20 and 0.05 and B_j = I,
 * the transfer matrices of an orbit with strongly growing and decaying modes (pivots then
 * come from either block of a merged pair). sg: the closure S (n signs). */
static void fill_cyclic(rc_cyclic *cy, const int *sg, int dich, unsigned *seed, double *J,
                        double *b, double *r, double *rho)
{
    int N = cy->N, n = cy->n, nq = cy->nq, nb = cy->nb, M = N * n + nq;
    for (int j = 0; j < N; j++) {
        for (int c = 0; c < n; c++)
            for (int i = 0; i < n; i++) {
                double a, bb;
                if (dich) {
                    a = -(0.05 * frand(seed) + (i == c ? (i % 2 ? 0.05 : 20.0) : 0));
                    bb = i == c;
                } else {
                    a = frand(seed) - (i == c ? 1.1 : 0);
                    bb = (i == c) + 0.1 * frand(seed);
                }
                cy->A[(size_t)j * n * n + i + n * c] = a;
                cy->B[(size_t)j * n * n + i + n * c] = bb;
                J[(j * n + i) + (size_t)M * (j * n + c)] += a;
                J[(j * n + i) + (size_t)M * (((j + 1) % N) * n + c)] +=
                    j == N - 1 ? sg[c] * bb : bb;
            }
        for (int k = 0; k < nq; k++)
            for (int i = 0; i < n; i++) {
                double pv = frand(seed);
                cy->P[(size_t)j * n * nq + i + n * k] = pv;
                J[(j * n + i) + (size_t)M * (N * n + k)] = pv;
            }
        for (int i = 0; i < n; i++)
            b[j * n + i] = r[j * n + i] = frand(seed);
        for (int ib = 0; ib < nb; ib++)
            for (int c = 0; c < n; c++) {
                double cv = frand(seed);
                cy->Cb[(size_t)j * nb * n + ib + nb * c] = cv;
                J[(N * n + ib) + (size_t)M * (j * n + c)] = cv;
            }
    }
    for (int ib = 0; ib < nb; ib++) {
        for (int k = 0; k < nq; k++) {
            double dv = frand(seed) + (ib == k);
            cy->Dq[ib + nb * k] = dv;
            J[(N * n + ib) + (size_t)M * (N * n + k)] = dv;
        }
        b[N * n + ib] = rho[ib] = frand(seed);
    }
}

/* One system: the reduction's solution against the dense LU's (1e-10), its log|det| against
 * the dense one, and the product of the two determinant signs (returned: fixed by the sizes
 * alone, whatever the values). t is added to entry (0, 0) of A_0 (and of J). */
static int cyclic_vs_dense(int N, int n, int nq, const int *sg, int dich, unsigned seed,
                           double t, double *logdet, int *sdense)
{
    rc_cyclic *cy = rc_cyclic_create(N, n, nq, nq);
    assert_non_null(cy);
    int M = N * n + nq;
    double *J = calloc((size_t)M * M, sizeof(double)), *b = calloc((size_t)M, sizeof(double));
    double *r = calloc((size_t)N * n, sizeof(double)), *x = calloc((size_t)N * n, sizeof(double));
    double rho[4], q[4];
    int *piv = malloc(sizeof(int) * M);
    fill_cyclic(cy, sg, dich, &seed, J, b, r, rho);
    cy->A[0] += t;
    J[0] += t;
    assert_int_equal(rc_cyclic_factor(cy, sg), 0);
    assert_int_equal(rc_cyclic_solve(cy, r, rho, x, q), 0);
    assert_int_equal(rc_la_lu(M, M, J, M, piv), 0);
    double ld = 0;
    int sd = rc_la_lu_det_sign(M, J, M, piv, &ld);
    double lc = 0;
    int sc = rc_cyclic_det(cy, &lc);
    assert_true(sc != 0 && sd != 0);
    /* the merges' and the final LU's factors have determinant +-1 apart from U: |det| agrees */
    assert_true(fabs(lc - ld) <= 1e-9 * (1 + fabs(ld)));
    rc_la_lu_solve('N', M, 1, J, M, piv, b, M);
    double xs = 0;
    for (int i = 0; i < N * n; i++)
        xs = fmax(xs, fabs(b[i]));
    for (int i = 0; i < N * n; i++)
        assert_true(fabs(x[i] - b[i]) <= 1e-10 * fmax(xs, 1.0));
    for (int k = 0; k < nq; k++)
        assert_rel_floor(q[k], b[N * n + k], 1e-10, fmax(xs, 1.0));
    *logdet = ld;
    *sdense = sd;
    int prod = sc * sd;
    free(piv);
    free(J);
    free(b);
    free(r);
    free(x);
    rc_cyclic_free(cy);
    return prod;
}

/* rc_la_lu_det_sign's log|det| (one log of the pivots' product, rescaled by powers of 2)
 * against the sum of the pivots' logs: pivots whose product overflows (1e200 four times),
 * underflows (1e-200), a subnormal pivot, large and small alternating, and ordinary values
 * near 1; the sign counts the negative pivots and the interchanges. */
static void test_det_sign_extreme_pivots(void **state)
{
    (void)state;
    enum { M = 9 };
    const double sets[][M] = {
        {1e200, 1e200, -1e200, 1e200, 1e200, 2.5, 1e200, 3e-7, 1e250},
        {1e-200, 1e-200, 1e-200, -1e-200, 1e-200, 0.75, 1e-300, 1e-200, 4e-310},
        {1e300, 1e-300, 1e300, 1e-300, -1e300, 1e-300, 7.25e-320, 1e300, 1.0},
        {1.0625, -0.9375, 1.125, 0.875, 1.0000001, -3.5, 0.3, 2.75, 1.5},
    };
    const int ipiv[M] = {3, 2, 3, 5, 5, 6, 9, 8, 9}; /* interchanges at rows 0, 3 and 6 */
    for (size_t t = 0; t < sizeof sets / sizeof sets[0]; t++) {
        double LU[M * M] = {0}, sum = 0;
        int neg = 0;
        for (int i = 0; i < M; i++) {
            LU[i + M * i] = sets[t][i];
            for (int k = i + 1; k < M; k++)
                LU[i + M * k] = 0.5 * (k - i); /* U above the diagonal does not matter */
            sum += log(fabs(sets[t][i]));
            neg += sets[t][i] < 0;
        }
        double la = 0;
        int sign = rc_la_lu_det_sign(M, LU, M, ipiv, &la);
        assert_int_equal(sign, (neg + 3) % 2 ? -1 : 1);
        assert_true(isfinite(la));
        assert_true(fabs(la - sum) <= 1e-13 * fmax(1.0, fabs(sum)));
    }
    /* a zero pivot: sign 0, log -inf */
    double Z[4] = {2.0, 0.0, 1.0, 0.0}, lz = 0;
    int one[2] = {1, 2};
    assert_int_equal(rc_la_lu_det_sign(2, Z, 2, one, &lz), 0);
    assert_true(isinf(lz) && lz < 0);
}

/* The cyclic reduction with borders against a dense LU of the same system, S periodic,
 * mixed (+1, -1, +1, -1: a PD locus's closure) and antiperiodic. */
static void test_cyclic_against_dense(void **state)
{
    (void)state;
    const int cases[3][3] = {{7, 3, 1}, {16, 4, 2}, {5, 2, 0}}; /* N, n, nq */
    for (int t = 0; t < 3; t++) {
        int sg[8];
        for (int c = 0; c < cases[t][1]; c++)
            sg[c] = t == 0 ? 1 : t == 1 ? (c % 2 ? -1 : 1) : -1;
        double ld;
        int sd;
        cyclic_vs_dense(cases[t][0], cases[t][1], cases[t][2], sg, 0, 11 + t, 0.0, &ld, &sd);
    }
}

/* The reduction at every size class it serves, from one state to the vehicle models (n = 1;
 * Duffing 2; the quarter car 4; bus-half 8; bus-full 14; rail-full 34), with general and with
 * strongly dichotomic (growing and decaying) blocks: solutions and log|det| against a dense
 * LU; the determinant's sign, tracked through the merges' row interchanges and U factors, is
 * the dense sign times a factor fixed by the sizes, for every system of those sizes, and
 * flips with it across a zero of the determinant (a fold of the branch). */
static void test_cyclic_sizes_and_sign(void **state)
{
    (void)state;
    const int cases[6][3] = {{12, 1, 1}, {9, 2, 1},   {10, 4, 2},
                             {7, 8, 1},  {16, 14, 2}, {6, 34, 1}}; /* N, n, nq */
    int sg[34];
    for (int c = 0; c < 34; c++)
        sg[c] = 1;
    for (int t = 0; t < 6; t++) {
        int N = cases[t][0], n = cases[t][1], nq = cases[t][2], fixed = 0, nfold = 0;
        for (int dich = 0; dich < 2; dich++)
            for (unsigned seed = 3; seed < 6; seed++) {
                double l0, l1, lm, lp;
                int s0, s1, sm, spl;
                int p = cyclic_vs_dense(N, n, nq, sg, dich, seed, 0.0, &l0, &s0);
                if (!fixed)
                    fixed = p;
                assert_int_equal(p, fixed);
                /* det is affine in the entry: d(t) = d0 (1 + t (ratio - 1)), ratio = d(1)/d0 */
                assert_int_equal(cyclic_vs_dense(N, n, nq, sg, dich, seed, 1.0, &l1, &s1), fixed);
                double ratio = s0 * s1 * exp(l1 - l0);
                if (fabs(ratio - 1) < 1e-3)
                    continue; /* the entry hardly moves det: no zero within reach */
                double tz = -1 / (ratio - 1), dt = 0.05 * fmax(1.0, fabs(tz));
                int pm = cyclic_vs_dense(N, n, nq, sg, dich, seed, tz - dt, &lm, &sm);
                int pp = cyclic_vs_dense(N, n, nq, sg, dich, seed, tz + dt, &lp, &spl);
                assert_int_equal(sm, -spl); /* the dense determinant changes sign */
                nfold++;
                assert_int_equal(pm, fixed);
                assert_int_equal(pp, fixed);
            }
        assert_true(nfold >= 3);
    }
}

/* rc_la_lu at every order 1..29 (8, 12, 16 and 28 by the elimination with the order a literal)
 * against the same elimination with run-time sizes (rc_la_lu_generic): general matrices,
 * matrices with exact zeros (a third of the entries: the zero multipliers' skips) and singular
 * ones (a zero column), the same return value, pivots and factors bit for bit (signs of zeros
 * too). */
static void test_lu_fixed_orders_bit_for_bit(void **state)
{
    (void)state;
    unsigned seed = 91;
    for (int n = 1; n <= 29; n++)
        for (int kind = 0; kind < 3; kind++) {
            int lda = n + 2, piv[29], gpiv[29];
            double A[31 * 29], G[31 * 29];
            for (int i = 0; i < lda * n; i++) {
                double v = frand(&seed);
                A[i] = G[i] = kind == 1 && i % 3 == 0 ? 0 : v;
            }
            if (kind == 2)
                for (int i = 0; i < n; i++)
                    A[i + lda * (n / 2)] = G[i + lda * (n / 2)] = 0;
            int st = rc_la_lu(n, n, A, lda, piv);
            assert_int_equal(st, rc_la_lu_generic(n, n, G, lda, gpiv));
            if (kind == 2)
                assert_true(st > 0);
            assert_memory_equal(piv, gpiv, sizeof(int) * (size_t)n);
            assert_memory_equal(A, G, sizeof(double) * (size_t)lda * n);
        }
}

/* rc_la_k_lu_fixed instantiated with m and n literal, as la.c's stage LUs (m = n) and the
 * cyclic reduction's merges (m = 2n) call it. */
#define LU_FIXED_FN(M, N)                                                                          \
    static int lu_fixed_##M##_##N(double *A, size_t ld, int *ipiv)                                 \
    {                                                                                              \
        return rc_la_k_lu_fixed(M, N, A, ld, ipiv);                                                \
    }
#define LU_FIXED_SQUARE(X)                                                                         \
    X(1, 1) X(2, 2) X(3, 3) X(4, 4) X(5, 5) X(6, 6) X(7, 7) X(8, 8) X(9, 9) X(10, 10) X(11, 11)   \
    X(12, 12) X(13, 13) X(14, 14) X(15, 15) X(16, 16) X(17, 17) X(18, 18) X(19, 19) X(20, 20)     \
    X(21, 21) X(22, 22) X(23, 23) X(24, 24) X(25, 25) X(26, 26) X(27, 27) X(28, 28) X(29, 29)     \
    X(30, 30) X(31, 31) X(32, 32)
#define LU_FIXED_TALL(X)                                                                           \
    X(2, 1) X(4, 2) X(6, 3) X(8, 4) X(10, 5) X(12, 6) X(14, 7) X(16, 8) X(18, 9) X(20, 10)        \
    X(22, 11) X(24, 12) X(26, 13) X(28, 14) X(30, 15) X(32, 16)
LU_FIXED_SQUARE(LU_FIXED_FN)
LU_FIXED_TALL(LU_FIXED_FN)

/* rc_la_k_lu_fixed (the panels and columns written out, m and n literal) against the same
 * elimination with run-time sizes (rc_la_lu_generic), at every square order 1..32 and every
 * 2n x n panel of the cyclic reduction to n = 16: general matrices, a third of the entries
 * zero (the zero multipliers' skips), entries from {-2, -1, 0, 1, 2} (tied pivots: the first of
 * largest modulus), a zero column (singular: the same info), and a pivot below DBL_MIN (the
 * division instead of the reciprocal): the same return value, pivots and factors bit for bit
 * (signs of zeros too). */
static void test_lu_fixed_kernel_bit_for_bit(void **state)
{
    (void)state;
    struct {
        int m, n, (*f)(double *, size_t, int *);
    } cases[] = {
#define LU_FIXED_ROW(M, N) {M, N, lu_fixed_##M##_##N},
        LU_FIXED_SQUARE(LU_FIXED_ROW) LU_FIXED_TALL(LU_FIXED_ROW)
#undef LU_FIXED_ROW
    };
    unsigned seed = 517;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (int kind = 0; kind < 5; kind++) {
            int m = cases[c].m, n = cases[c].n, ld = m + 1, piv[32], gpiv[32];
            double A[33 * 32], G[33 * 32];
            for (int i = 0; i < ld * n; i++) {
                double v = frand(&seed);
                if (kind == 1 && i % 3 == 0)
                    v = 0;
                if (kind == 2)
                    v = (double)((int)(5 * (v + 1)) % 5 - 2);
                A[i] = G[i] = v;
            }
            if (kind == 3)
                for (int i = 0; i < m; i++)
                    A[i + ld * (n / 2)] = G[i + ld * (n / 2)] = 0;
            if (kind == 4) /* column 0 tiny: its pivot is below DBL_MIN */
                for (int i = 0; i < m; i++)
                    A[i] = G[i] = A[i] * 1e-310;
            int st = cases[c].f(A, (size_t)ld, piv);
            assert_int_equal(st, rc_la_lu_generic(m, n, G, ld, gpiv));
            if (kind == 3)
                assert_true(st > 0);
            assert_memory_equal(piv, gpiv, sizeof(int) * (size_t)n);
            assert_memory_equal(A, G, sizeof(double) * (size_t)ld * n);
        }
}

/* The cyclic reduction's fused kernels (n a literal: 1 and 2 in the baseline build, 3 to 16 in
 * the processor clones, as far as the library's small paths reach: n <= 15, and 16 without
 * borders) against its calls of the library's routines (cy->fused = 0) on the same systems,
 * for n = 1..17 (where not fused both are the calls), with 0, 1 and 2 borders, mixed
 * closure signs, and blocks with exact zeros (the substitutions skip zero multipliers): the
 * determinant's sign and log, the final relation, the solution and the null vector bit for
 * bit. */
static void test_cyclic_fused_bit_for_bit(void **state)
{
    (void)state;
    for (int n = 1; n <= 17; n++)
        for (int nq = 0; nq <= 2; nq++) {
            int N = 9, M = N * n + nq, sg[17];
            for (int c = 0; c < n; c++)
                sg[c] = c % 3 == 1 ? -1 : 1;
            rc_cyclic *cy[2] = {rc_cyclic_create(N, n, nq, nq), rc_cyclic_create(N, n, nq, nq)};
            assert_non_null(cy[0]);
            assert_non_null(cy[1]);
            assert_int_equal(cy[0]->fused, n <= 15 || (n == 16 && nq == 0));
            cy[1]->fused = 0;
            double *J = calloc((size_t)M * M, sizeof(double)), *b = calloc((size_t)M, sizeof(double));
            double *r = calloc((size_t)N * n, sizeof(double)), rho[2], q[2][2];
            double *x[2] = {calloc((size_t)N * n, sizeof(double)), calloc((size_t)N * n, sizeof(double))};
            for (int v = 0; v < 2; v++) {
                unsigned seed = 100 + (unsigned)(n * 3 + nq);
                fill_cyclic(cy[v], sg, 0, &seed, J, b, r, rho);
                memset(J, 0, sizeof(double) * (size_t)M * M);
                /* exact zeros: a third of the off-diagonal entries of the A and B blocks, half
                 * the right-hand side */
                for (int j = 0; j < N; j++)
                    for (int c = 0; c < n; c++)
                        for (int i = 0; i < n; i++)
                            if (i != c && (i + c + j) % 3 == 0) {
                                cy[v]->A[(size_t)j * n * n + i + n * c] = 0;
                                cy[v]->B[(size_t)j * n * n + c + n * i] = 0;
                            }
                for (int k = 0; k < N * n; k += 2)
                    r[k] = 0;
                assert_int_equal(rc_cyclic_factor(cy[v], sg), 0);
                assert_int_equal(rc_cyclic_solve(cy[v], r, rho, x[v], q[v]), 0);
            }
            double lc[2];
            int sc[2] = {rc_cyclic_det(cy[0], &lc[0]), rc_cyclic_det(cy[1], &lc[1])};
            assert_int_equal(sc[0], sc[1]);
            assert_memory_equal(&lc[0], &lc[1], sizeof(double));
            int nf = n + nq;
            assert_memory_equal(cy[0]->Fm, cy[1]->Fm, sizeof(double) * (size_t)nf * nf);
            assert_memory_equal(x[0], x[1], sizeof(double) * (size_t)N * n);
            if (nq)
                assert_memory_equal(q[0], q[1], sizeof(double) * (size_t)nq);
            if (nq == 0) { /* the null vector's back substitution */
                for (int v = 0; v < 2; v++) {
                    unsigned seed = 7;
                    fill_cyclic(cy[v], sg, 0, &seed, J, b, r, rho);
                    assert_int_equal(rc_cyclic_reduce(cy[v], sg), 0);
                    assert_int_equal(rc_cyclic_nullvec(cy[v], x[v], NULL), 0);
                }
                assert_memory_equal(x[0], x[1], sizeof(double) * (size_t)N * n);
            }
            for (int v = 0; v < 2; v++) {
                free(x[v]);
                rc_cyclic_free(cy[v]);
            }
            free(J);
            free(b);
            free(r);
        }
}

/* The Floquet grouping's fused loops (n a literal up to 16: the products, the LUs and the
 * condition estimates) against its calls of the library's routines (f->fused = 0), for
 * n = 1..17 (above 16 both are the calls): transfer matrices near the identity (the whole
 * period one group) and stiff ones (entries 20 and 0.05 on the diagonal: the extensions stop
 * at the condition bound from n = 2 on), the same number of groups and the same multipliers bit for bit. */
static void test_floquet_fused_bit_for_bit(void **state)
{
    (void)state;
    unsigned seed = 77;
    for (int n = 1; n <= 17; n++)
        for (int stiff = 0; stiff < 2; stiff++) {
            int N = 23;
            double *Phi = malloc(sizeof(double) * (size_t)N * n * n);
            double mr[2][17], mi[2][17];
            for (int j = 0; j < N; j++)
                for (int c = 0; c < n; c++)
                    for (int i = 0; i < n; i++) {
                        double d = i != c ? 0 : !stiff ? 1.0 : (i % 2 ? 0.05 : 20.0);
                        Phi[(size_t)j * n * n + i + n * c] = d + 0.02 * frand(&seed);
                    }
            rc_floquet *f[2] = {rc_floquet_create(n, N), rc_floquet_create(n, N)};
            assert_non_null(f[0]);
            assert_non_null(f[1]);
            assert_int_equal(f[0]->fused, n <= 16);
            f[1]->fused = 0;
            for (int v = 0; v < 2; v++)
                assert_int_equal(rc_floquet_multipliers(f[v], Phi, mr[v], mi[v]), 0);
            assert_int_equal(rc_floquet_groups(f[0]), rc_floquet_groups(f[1]));
            assert_true(stiff && n > 1 ? rc_floquet_groups(f[0]) > 1 : rc_floquet_groups(f[0]) == 1);
            assert_memory_equal(mr[0], mr[1], sizeof(double) * (size_t)n);
            assert_memory_equal(mi[0], mi[1], sizeof(double) * (size_t)n);
            rc_floquet_free(f[0]);
            rc_floquet_free(f[1]);
            free(Phi);
        }
}

/* rc_la_fft against the direct sum X_k = sum_j x_j e^(-2 pi i j k / len) of a signal with
 * every harmonic, for powers of two from 4 to 1 024 (SLICOT's DG01ND) and other lengths
 * (FFTW, 2 048 among them): the
 * same sign, scale and layout (k = 0 .. len/2, re and im interleaved) within 1e-13 of the
 * largest coefficient. Fails when a path conjugates, scales, shifts or swaps the halves. */
static void test_fft_against_dft(void **state)
{
    (void)state;
    const int lens[] = {4, 8, 16, 64, 256, 512, 1024, 2048, 6, 10, 96, 250, 257};
    for (size_t c = 0; c < sizeof lens / sizeof lens[0]; c++) {
        int len = lens[c];
        rc_la_fft *f = rc_la_fft_create(len);
        assert_non_null(f);
        assert_int_equal(rc_la_fft_len(f), len);
        double *in = rc_la_fft_in(f), *x = malloc(sizeof(double) * (size_t)len);
        assert_non_null(x);
        for (int j = 0; j < len; j++)
            x[j] = in[j] = sin(0.37 * j + 0.2) + 0.3 * cos(1.9 * j * j / len);
        const double *X = rc_la_fft_exec(f);
        double err = 0, big = 0;
        for (int k = 0; k <= len / 2; k++) {
            long double re = 0, im = 0;
            for (int j = 0; j < len; j++) {
                long double a = -2 * (long double)M_PI * (long double)((long)j * k % len) / len;
                re += x[j] * cosl(a);
                im += x[j] * sinl(a);
            }
            err = fmax(err, fmax(fabs(X[2 * k] - (double)re), fabs(X[2 * k + 1] - (double)im)));
            big = fmax(big, fabs((double)re) + fabs((double)im));
        }
        if (!(err <= 1e-13 * big))
            fail_msg("length %d: largest difference %.3g of %.3g", len, err, big);
        free(x);
        rc_la_fft_free(f);
    }
}

/* FFTW's planner keeps global tables: two threads planning at once corrupted the heap before
 * rc_la_fft_create/free took a lock. Each thread plans, runs and frees transforms of many
 * lengths and checks every coefficient of a cosine against its exact value len/2. */
typedef struct fft_job {
    int first, failures;
} fft_job;

static void *fft_worker(void *arg)
{
    fft_job *job = arg;
    for (int it = 0; it < 3000; it++) {
        int len = job->first + 2 * (it % 97) + (it % 7);
        rc_la_fft *f = rc_la_fft_create(len);
        if (!f) {
            job->failures++;
            continue;
        }
        double *in = rc_la_fft_in(f);
        for (int i = 0; i < len; i++)
            in[i] = cos(2 * M_PI * 3 * i / len);
        const double *out = rc_la_fft_exec(f);
        for (int k = 0; k <= len / 2; k++) {
            double want = k == 3 ? len / 2.0 : 0.0;
            if (fabs(out[2 * k] - want) > 1e-9 * len || fabs(out[2 * k + 1]) > 1e-9 * len)
                job->failures++;
        }
        rc_la_fft_free(f);
    }
    return NULL;
}

static void test_fft_threads(void **state)
{
    (void)state;
    fft_job jobs[2] = {{16, 0}, {17, 0}};
    pthread_t th[2];
    for (int t = 0; t < 2; t++)
        assert_int_equal(pthread_create(&th[t], NULL, fft_worker, &jobs[t]), 0);
    for (int t = 0; t < 2; t++)
        assert_int_equal(pthread_join(th[t], NULL), 0);
    assert_int_equal(jobs[0].failures, 0);
    assert_int_equal(jobs[1].failures, 0);
}

/* A matrix with an entry that is not finite never reaches LAPACK or SLICOT (newer LAPACKs
 * reject a NaN through xerbla, which prints): rc_la_eig returns -4 without calling dgeev, and
 * rc_floquet_multipliers refuses transfer matrices with an infinity as RC_ERR_NAN with its
 * reason; the same matrices made finite give their eigenvalues. */
static void test_not_finite_refused(void **state)
{
    (void)state;
    enum { n = 3, N = 8 };
    double A[n * n] = {2, 0, 0, 1, 3, 0, 0, 1, 5}, wr[n], wi[n];
    double work[256];
    assert_true(rc_la_eig_lwork(n) <= 256);
    A[4] = NAN;
    assert_int_equal(rc_la_eig(n, A, n, wr, wi, NULL, 0, work, rc_la_eig_lwork(n)), -4);
    A[4] = 3;
    assert_int_equal(rc_la_eig(n, A, n, wr, wi, NULL, 0, work, rc_la_eig_lwork(n)), 0);
    double Phi[N * n * n];
    for (int j = 0; j < N; j++)
        for (int k = 0; k < n * n; k++)
            Phi[j * n * n + k] = k % (n + 1) == 0 ? 0.9 : 0.01 * (k + 1);
    rc_floquet *f = rc_floquet_create(n, N);
    assert_non_null(f);
    double mr[n], mi[n];
    assert_int_equal(rc_floquet_multipliers(f, Phi, mr, mi), 0);
    Phi[5 * n * n + 2] = INFINITY;
    assert_int_equal(rc_floquet_multipliers(f, Phi, mr, mi), RC_ERR_NAN);
    assert_non_null(strstr(rc_floquet_errmsg(f), "not finite"));
    rc_floquet_free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_small_and_large_paths),
        cmocka_unit_test(test_small_lu_against_dgetrf),
        cmocka_unit_test(test_blocked_lu_and_solves),
        cmocka_unit_test(test_small_products_bit_for_bit),
        cmocka_unit_test(test_periodic_eigenvalues),
        cmocka_unit_test(test_inv_norm1),
        cmocka_unit_test(test_gauss_tables),
        cmocka_unit_test(test_det_sign_extreme_pivots),
        cmocka_unit_test(test_cyclic_against_dense),
        cmocka_unit_test(test_cyclic_sizes_and_sign),
        cmocka_unit_test(test_lu_fixed_orders_bit_for_bit),
        cmocka_unit_test(test_lu_fixed_kernel_bit_for_bit),
        cmocka_unit_test(test_cyclic_fused_bit_for_bit),
        cmocka_unit_test(test_floquet_fused_bit_for_bit),
        cmocka_unit_test(test_fft_against_dft),
        cmocka_unit_test(test_fft_threads),
        cmocka_unit_test(test_not_finite_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
