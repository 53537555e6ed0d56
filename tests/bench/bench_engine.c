/* Engine speed measurements (make bench; never part of make check).
 *   1. the Duffing branch omega 0.2 -> 3 (NTST 40, NCOL 4, DSMAX 0.02) through the library
 *   2. time per step against NTST (50 .. 400): linear?
 *   3. the condensation's efficiency for n = 4 .. 64 states: GFLOP/s of a Jacobian
 *      factorization against a DGEMM of the same block sizes, run in the same process
 *   4. workspace memory against NTST and n
 * Each timing is the best of several repetitions (wall clock, CLOCK_MONOTONIC). */
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "ridecont.h"

#include "../demos/duffing/duffing.c"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int count_cb(const rc_point *p, void *ctx)
{
    (void)p;
    ++*(int *)ctx;
    return 0;
}

static double duffing_branch(int *points)
{
    rc_system *sys = ridecont_system();
    double best = INFINITY;
    for (int rep = 0; rep < 5; rep++) {
        rc_cont *c = rc_cont_create(sys);
        const char *kv[][2] = {{"parameter", "omega"}, {"STOP", "0.2, 3"}, {"NTST", "40"},
                               {"NCOL", "4"},          {"DSMAX", "0.02"}};
        for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
            rc_cont_set(c, kv[i][0], kv[i][1]);
        int n = 0;
        rc_cont_set_callback(c, count_cb, &n);
        double t0 = now();
        rc_cont_run(c);
        double t = now() - t0;
        rc_cont_free(c);
        if (t < best)
            best = t;
        *points = n;
    }
    rc_system_free(sys);
    return best;
}

/* ---- a chain of m masses with cubic springs, forced at the first: n = 2m states ---- */
typedef struct chain {
    int m;
} chain;

static int chain_rhs(double t, const double *u, const double *p, double *f, double *J,
                     double *Jp, void *ctx)
{
    (void)Jp;
    int m = ((const chain *)ctx)->m, n = 2 * m;
    const double *x = u, *v = u + m;
    if (J)
        memset(J, 0, sizeof(double) * (size_t)n * n);
    for (int i = 0; i < m; i++) {
        f[i] = v[i];
        double acc = -0.1 * v[i] + (i == 0 ? cos(p[0] * t) : 0);
        if (J) {
            J[i + (size_t)n * (m + i)] = 1;
            J[m + i + (size_t)n * (m + i)] = -0.1;
        }
        for (int side = -1; side <= 1; side += 2) {
            int k = i + side;
            double d = x[i] - (k >= 0 && k < m ? x[k] : 0);
            acc -= d + 0.2 * d * d * d;
            double kd = 1 + 0.6 * d * d;
            if (J) {
                J[m + i + (size_t)n * i] -= kd;
                if (k >= 0 && k < m)
                    J[m + i + (size_t)n * k] += kd;
            }
        }
        f[m + i] = acc;
    }
    return 0;
}

static int chain_period(const double *p, double *T, void *ctx)
{
    (void)ctx;
    *T = 2 * M_PI / p[0];
    return 0;
}

static rc_system *chain_system(chain *ch)
{
    rc_system *s = rc_system_create(2 * ch->m, 1);
    rc_system_set_rhs(s, chain_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "omega", 0.7);
    rc_system_set_forcing_period(s, chain_period);
    rc_system_set_context(s, ch, NULL);
    return s;
}

/* Best time of one Jacobian factorization (eval with jac) and one solve at NTST, NCOL 4. */
static void factor_time(rc_system *sys, int ntst, double *t_factor, double *t_solve)
{
    int icp = 0, n = rc_system_dim(sys);
    rc_coll *c = rc_coll_create(sys, RC_PROBLEM_FORCED, ntst, 4, 1, 1, &icp);
    int N = rc_coll_size(c), nst = rc_coll_nstage(c);
    double *X = calloc((size_t)N, sizeof(double)), *dX = calloc((size_t)N, sizeof(double));
    double *wY = calloc((size_t)nst, sizeof(double)), wq = 1;
    for (int i = 0; i < N - 1; i++)
        X[i] = 0.01 * sin(0.37 * i);
    X[N - 1] = 0.7;
    rc_coll_set_border(c, 0, wY, &wq, 0.7);
    (void)n;
    double bf = INFINITY, bs = INFINITY;
    int reps = ntst <= 100 ? 30 : 10;
    for (int r = 0; r < reps; r++) {
        double t0 = now();
        rc_coll_eval(c, X, 1);
        double t1 = now();
        rc_coll_solve(c, dX);
        double t2 = now();
        bf = fmin(bf, t1 - t0);
        bs = fmin(bs, t2 - t1);
    }
    *t_factor = bf;
    *t_solve = bs;
    free(X);
    free(dX);
    free(wY);
    rc_coll_free(c);
}

/* flops of one factorization: per interval LU of sn x sn, solves with n + 1 right-hand
 * sides, the transfer/border products; per merge a QR of 2n x n applied to 2n + 1 columns */
static double factor_flops(int n, int ntst, int s)
{
    double sn = (double)s * n;
    double per = 2.0 / 3 * sn * sn * sn + 2 * sn * sn * (n + 1) + 2 * sn * (n + 1) * n;
    double merge = 2 * (2.0 * n) * n * n + 4 * (2.0 * n) * n * (2 * n + 1);
    return ntst * per + (ntst - 1) * merge;
}

static double dgemm_gflops(int m, int k, int ncol)
{
    double *A = malloc(sizeof(double) * (size_t)m * k), *B = malloc(sizeof(double) * (size_t)k * ncol);
    double *C = malloc(sizeof(double) * (size_t)m * ncol);
    for (int i = 0; i < m * k; i++)
        A[i] = sin(i);
    for (int i = 0; i < k * ncol; i++)
        B[i] = cos(i);
    int reps = (int)fmax(10, 2e7 / (2.0 * m * k * ncol));
    double best = INFINITY;
    for (int r = 0; r < 5; r++) {
        double t0 = now();
        for (int q = 0; q < reps; q++)
            rc_la_gemm('N', 'N', m, ncol, k, 1.0, A, m, B, k, 0.0, C, m);
        best = fmin(best, (now() - t0) / reps);
    }
    free(A);
    free(B);
    free(C);
    return 2.0 * m * k * ncol / best * 1e-9;
}

static size_t workspace_bytes(rc_system *sys, int ntst)
{
    int icp = 0;
    struct mallinfo2 a = mallinfo2();
    rc_coll *c = rc_coll_create(sys, RC_PROBLEM_FORCED, ntst, 4, 1, 1, &icp);
    struct mallinfo2 b = mallinfo2();
    rc_coll_free(c);
    return b.uordblks - a.uordblks;
}

int main(void)
{
    printf("== ridecont engine benchmark ==\n");
    int pts = 0;
    double t = duffing_branch(&pts);
    printf("Duffing branch omega 0.2 -> 3, NTST 40, NCOL 4, DSMAX 0.02 (library, no files):\n");
    printf("  %d points in %.4f s (%.1f us per point)\n", pts, t, 1e6 * t / pts);

    printf("\nTime per step against NTST (Duffing, n = 2; chain, n = 14):\n");
    printf("  %6s %14s %14s %10s %14s %14s %10s\n", "NTST", "factor n=2", "solve n=2", "per NTST",
           "factor n=14", "solve n=14", "per NTST");
    rc_system *duf = ridecont_system();
    chain ch14 = {7};
    rc_system *c14 = chain_system(&ch14);
    const int ntsts[4] = {50, 100, 200, 400};
    for (int k = 0; k < 4; k++) {
        double f2, s2, f14, s14;
        factor_time(duf, ntsts[k], &f2, &s2);
        factor_time(c14, ntsts[k], &f14, &s14);
        printf("  %6d %11.1f us %11.1f us %7.2f us %11.1f us %11.1f us %7.2f us\n", ntsts[k],
               1e6 * f2, 1e6 * s2, 1e6 * (f2 + s2) / ntsts[k], 1e6 * f14, 1e6 * s14,
               1e6 * (f14 + s14) / ntsts[k]);
    }

    printf("\nCondensation efficiency (NTST 100, NCOL 4) against DGEMM of the same blocks\n");
    printf("(DGEMM (4n x 4n) x (4n x n) in this process):\n");
    printf("  %4s %12s %12s %12s %8s\n", "n", "factor", "GFLOP/s", "DGEMM", "ratio");
    const int ns[5] = {4, 8, 16, 32, 64};
    for (int k = 0; k < 5; k++) {
        chain ch = {ns[k] / 2};
        rc_system *s = chain_system(&ch);
        double f, sv;
        factor_time(s, 100, &f, &sv);
        double gf = factor_flops(ns[k], 100, 4) / f * 1e-9;
        double gd = dgemm_gflops(4 * ns[k], 4 * ns[k], ns[k]);
        printf("  %4d %9.2f ms %12.2f %12.2f %8.2f\n", ns[k], 1e3 * f, gf, gd, gf / gd);
        rc_system_free(s);
    }

    /* the condensation's intervals in parallel: the same factorization with one and two
     * threads (the thread count is read when the discretization is created); wall time, so
     * the machine's load is printed with it */
    printf("\nThreads: one factorization (eval with Jacobian), chain, NTST 100, NCOL 4, best of 30\n");
#ifdef _OPENMP
    double load[3] = {0, 0, 0};
    if (getloadavg(load, 3) < 1)
        load[0] = -1;
    printf("  (load average %.1f at the start, %d processors)\n", load[0], omp_get_num_procs());
    printf("  %4s %14s %14s %8s\n", "n", "1 thread", "2 threads", "speedup");
    const int nt[2] = {14, 34};
    for (int k = 0; k < 2; k++) {
        chain ch = {nt[k] / 2};
        rc_system *s = chain_system(&ch);
        double f1, f2, sv;
        omp_set_num_threads(1);
        factor_time(s, 100, &f1, &sv);
        omp_set_num_threads(2);
        factor_time(s, 100, &f2, &sv);
        printf("  %4d %11.1f us %11.1f us %8.2f\n", nt[k], 1e6 * f1, 1e6 * f2, f1 / f2);
        rc_system_free(s);
    }
    omp_set_num_threads(1);
#else
    printf("  (built without OpenMP)\n");
#endif

    printf("\nWorkspace of the discretization (bytes, NCOL 4):\n");
    printf("  %6s %14s %14s\n", "NTST", "n = 2", "n = 14");
    size_t w[2][4];
    for (int k = 0; k < 4; k++) {
        w[0][k] = workspace_bytes(duf, ntsts[k]);
        w[1][k] = workspace_bytes(c14, ntsts[k]);
        printf("  %6d %14zu %14zu\n", ntsts[k], w[0][k], w[1][k]);
    }
    /* the slope between the extremes: bytes each added interval costs */
    printf("  per interval (NTST 50 -> 400): %.0f bytes (n = 2), %.0f bytes (n = 14)\n",
           ((double)w[0][3] - (double)w[0][0]) / (ntsts[3] - ntsts[0]),
           ((double)w[1][3] - (double)w[1][0]) / (ntsts[3] - ntsts[0]));
    rc_system_free(duf);
    rc_system_free(c14);
    return 0;
}
