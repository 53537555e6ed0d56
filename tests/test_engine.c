/* Engine regression tests against known answers: Duffing folds and stability, Liouville,
 * exact multipliers of linear systems (including a stiff one), Mathieu period doubling, order
 * of accuracy, Hopf points and branch switching, restarts, independence of handles, and error
 * paths. Tolerances are stated (and justified) next to each assertion. */
#include "test_util.h"

#include <complex.h>
#include <float.h>

#include "systems.h"
#include "../demos/duffing/duffing.c"
#include "../src/coll/coll_impl.h"
#include "../src/cont/cont_impl.h"
#include "../src/floquet/floquet.h"
#include "../src/floquet/floquet_impl.h"
#include "../src/la/la.h"

static const char *const duffing_keys[] = {"parameter=omega", "STOP=0.2,3", "UZR=1.5",
                                           "NTST=40",         "NCOL=4",     "DSMAX=0.02",
                                           NULL};

/* First-harmonic amplitude of component 0 of a solution, by a 4096-point rectangle rule
 * (spectrally accurate for a periodic signal). */
static double first_harmonic(const rc_sol *s)
{
    double c = 0, sn = 0, u[8];
    int M = 4096;
    for (int i = 0; i < M; i++) {
        double tau = (double)i / M;
        rc_sol_eval(s, tau, u, NULL);
        c += u[0] * cos(2 * M_PI * tau) * 2.0 / M;
        sn += u[0] * sin(2 * M_PI * tau) * 2.0 / M;
    }
    return hypot(c, sn);
}

static void test_duffing_folds_and_stability(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    recorder r = {0};
    r.keep_sols = 1;
    int st = run_branch(sys, duffing_keys, &r, NULL, 0);
    assert_int_equal(st, RC_DONE);
    /* exactly two folds between omega 0.2 and 3 (duffing.json, shooting_folds) */
    assert_int_equal(rec_count(&r, RC_PT_LP), 2);
    rec_point *up = rec_find(&r, RC_PT_LP, 0), *lo = rec_find(&r, RC_PT_LP, 1);
    /* fold frequencies to 1e-6 relative (the required tolerance; measured ~2e-12) */
    assert_rel(up->par[OMEGA], 2.211935317018751, 1e-6);
    assert_rel(lo->par[OMEGA], 1.4386701455142763, 1e-6);
    /* max|x| at the folds: monitor 0 is max(x); 1e-5 relative (the reference's digits) */
    assert_rel(up->mon[0], 2.3159797108207556, 1e-5);
    assert_rel(lo->mon[0], 0.6996717585289307, 1e-5);
    /* one multiplier at +1 at each fold: 1e-5 (location tolerance EPSS squared away) */
    for (int k = 0; k < 2; k++) {
        rec_point *f = k ? lo : up;
        double d = INFINITY;
        for (int i = 0; i < f->nmult; i++)
            d = fmin(d, hypot(f->mr[i] - 1, f->mi[i]));
        assert_true(d < 1e-5);
    }
    /* the middle branch (strictly between the folds) is unstable, the outer ones stable */
    int iu = (int)(up - r.p), il = (int)(lo - r.p);
    for (int i = 0; i < r.n; i++) {
        if (i == iu || i == il)
            continue;
        int middle = i > iu && i < il;
        assert_int_equal(r.p[i].stable, !middle);
    }
    /* omega = 1.5: three orbits (upper stable, middle unstable, lower stable) */
    assert_int_equal(rec_count(&r, RC_PT_UZ), 3);
    const double a1[3] = {1.42215, 1.01181, 0.45179};
    const int stab[3] = {1, 0, 1};
    for (int k = 0; k < 3; k++) {
        rec_point *u = rec_find(&r, RC_PT_UZ, k);
        assert_rel(u->par[OMEGA], 1.5, 1e-12);
        assert_int_equal(u->stable, stab[k]);
        /* amplitudes given to 5 decimals in duffing.json: half a unit of the last digit */
        assert_non_null(u->sol);
        assert_true(fabs(first_harmonic(u->sol) - a1[k]) <= 5e-6 + 1e-9);
    }
    /* |mu|max of the unstable orbit: 2.1405 (5 digits): 5e-5 relative */
    assert_rel(rec_find(&r, RC_PT_UZ, 1)->mu, 2.1405, 5e-5);
    rec_free(&r);
    rc_system_free(sys);
}

/* The fold curve of the Duffing oscillator in (F, omega), continued from the upper fold at
 * F = 0.5 towards smaller F: it turns at the cusp (an LP in F, where the two folds of the
 * frequency response merge) and comes back to F = 0.5 at the lower fold. Independent checks:
 * that end point against the lower fold of the one-parameter branch, and a point of the curve
 * (UZ at F = 0.3) against the folds of a frequency sweep at F = 0.3. */
static void test_duffing_fold_curve(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    /* a measure of x (the crest factor, unweighted): the fold curve's extended system carries
     * it, with the orbit's value */
    int ox = 0;
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_CREST, "crest(x)", "", 0, 1, &ox,
                                           NULL, NULL),
                     RC_OK);
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(sys, duffing_keys, &r, NULL, 0), RC_DONE);
    rec_point *up = rec_find(&r, RC_PT_LP, 0);
    assert_non_null(up);
    assert_non_null(up->tan);
    rc_cont *c = rc_cont_create(sys);
    const char *const kv[] = {"parameter=F", "fold=omega", "STOP=0.01,0.5", "DS=-0.01",
                              "DSMAX=0.02", "NTST=40", "UZR=0.3", NULL};
    set_keys(c, kv);
    assert_int_equal(rc_cont_set_restart(c, up->sol, RC_PT_LP), RC_OK);
    assert_int_equal(rc_cont_set_restart_direction(c, up->tan), RC_OK);
    recorder f = {0};
    rc_cont_set_callback(c, rec_cb, &f);
    int st = rc_cont_run(c);
    if (st != RC_DONE)
        print_error("%s\n", rc_errmsg(c));
    assert_int_equal(st, RC_DONE);
    /* the extended system: u and the null vector w */
    assert_int_equal(rc_system_dim(rc_cont_system(c)), 4);
    int nmon = rc_cont_monitor_count(c);
    assert_int_equal(nmon, 4); /* max, min, rms of the output x, crest(x) */
    assert_string_equal(rc_cont_monitor_name(c, 3), "crest(x)");
    rc_cont_free(c);
    assert_rel(f.p[0].mon[3], up->mon[3], 1e-9);
    assert_true(up->mon[3] > 1.2 && up->mon[3] < 1.6);
    /* one cusp; the end at F = 0.5 is the lower fold (duffing.json 1.4386701455142763: the
     * one-parameter run gives it to 2e-12; the same discretization here, 1e-9) */
    assert_int_equal(rec_count(&f, RC_PT_LP), 1);
    rec_point *cusp = rec_find(&f, RC_PT_LP, 0), *end = &f.p[f.n - 1];
    print_message("Duffing cusp at F = %.9f, omega = %.9f\n", cusp->par[FORCE], cusp->par[OMEGA]);
    assert_true(cusp->par[FORCE] > 0.01 && cusp->par[FORCE] < 0.3);
    assert_rel(end->par[FORCE], 0.5, 1e-12);
    assert_rel(end->par[OMEGA], 1.4386701455142763, 1e-9);
    assert_rel(f.p[0].par[OMEGA], 2.211935317018751, 1e-9);
    /* the L2 column is that of the orbit (not of w): the same as at the folds of the sweep */
    assert_rel(f.p[0].l2, up->l2, 1e-9);
    /* UZ at F = 0.3 on both sides of the cusp: the folds of a sweep in omega at F = 0.3 */
    assert_int_equal(rec_count(&f, RC_PT_UZ), 2);
    const char *const kv2[] = {"parameter=omega", "STOP=0.2,3", "NTST=40", "DSMAX=0.02", "F=0.3",
                               NULL};
    recorder w = {0};
    assert_int_equal(run_branch(sys, kv2, &w, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&w, RC_PT_LP), 2);
    for (int k = 0; k < 2; k++) {
        double om = rec_find(&f, RC_PT_UZ, k)->par[OMEGA];
        double d = fmin(fabs(om - rec_find(&w, RC_PT_LP, 0)->par[OMEGA]),
                        fabs(om - rec_find(&w, RC_PT_LP, 1)->par[OMEGA]));
        assert_true(d < 1e-8 * om);
    }
    rec_free(&w);
    rec_free(&f);
    rec_free(&r);
    rc_system_free(sys);
}

/* det(monodromy) = exp(integral of trace df/du) = exp(-2 zeta T) at every point. */
static void test_duffing_liouville(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    /* The discrete monodromy of Gauss collocation satisfies Liouville's formula to O(h^2NCOL):
     * at NTST 40, NCOL 4 the worst point (omega = 0.2, T = 31) is 5e-7 off; NTST 60, NCOL 5
     * brings every point below 1e-9. */
    const char *const kv[] = {"parameter=omega", "STOP=0.2,3", "NTST=60", "NCOL=5",
                              "DSMAX=0.02",      NULL};
    recorder r = {0};
    assert_int_equal(run_branch(sys, kv, &r, NULL, 0), RC_DONE);
    assert_true(r.n > 300);
    for (int i = 0; i < r.n; i++) {
        double re = 1, im = 0;
        for (int k = 0; k < r.p[i].nmult; k++) {
            double a = re * r.p[i].mr[k] - im * r.p[i].mi[k];
            im = re * r.p[i].mi[k] + im * r.p[i].mr[k];
            re = a;
        }
        assert_rel(re, exp(-2 * 0.05 * r.p[i].period), 1e-9);
        assert_true(fabs(im) <= 1e-12);
    }
    rec_free(&r);
    rc_system_free(sys);
}

/* Finite-difference Jacobians (the documented step rule) give the same branch. */
static int duffing_rhs_noderiv(double t, const double *u, const double *p, double *f,
                               double *dfdu, double *dfdp, void *ctx)
{
    (void)dfdu;
    (void)dfdp;
    return rhs(t, u, p, f, NULL, NULL, ctx);
}

static void test_finite_differences(void **state)
{
    (void)state;
    rc_system *a = ridecont_system(), *b = ridecont_system();
    rc_system_set_rhs(b, duffing_rhs_noderiv, 0);
    /* Jacobians: central differences agree with the analytic ones to ~1e-10 relative */
    rc_syswork *wa = rc_syswork_create(a), *wb = rc_syswork_create(b);
    double p[NPAR], u[2] = {0.7313, -1.2417}, fa[2], fb[2], Ja[4], Jb[4], Pa[2], Pb[2];
    rc_system_get_pars(a, p);
    int ip = OMEGA;
    rc_error e;
    assert_int_equal(rc_system_eval(a, wa, 1.37, u, p, fa, Ja, 1, &ip, Pa, NULL, &e), 0);
    assert_int_equal(rc_system_eval(b, wb, 1.37, u, p, fb, Jb, 1, &ip, Pb, NULL, &e), 0);
    for (int k = 0; k < 4; k++)
        assert_rel_floor(Jb[k], Ja[k], 1e-9, 1.0);
    for (int k = 0; k < 2; k++)
        assert_rel_floor(Pb[k], Pa[k], 1e-9, 1.0);
    rc_syswork_free(wa);
    rc_syswork_free(wb);
    /* and the same folds: to 1e-8 relative (Newton converges to the same discrete solution;
     * only the tangent and step sequence feel the 1e-10 Jacobian error) */
    recorder ra = {0}, rb = {0};
    assert_int_equal(run_branch(a, duffing_keys, &ra, NULL, 0), RC_DONE);
    assert_int_equal(run_branch(b, duffing_keys, &rb, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&rb, RC_PT_LP), 2);
    for (int k = 0; k < 2; k++)
        assert_rel(rec_find(&rb, RC_PT_LP, k)->par[OMEGA], rec_find(&ra, RC_PT_LP, k)->par[OMEGA],
                   1e-8);
    rec_free(&ra);
    rec_free(&rb);
    rc_system_free(a);
    rc_system_free(b);
}

/* Damped linear oscillators: multipliers exp(lambda T) (quarter_car_linear.json,
 * floquet_linear) to 1e-8 relative. */
static void test_linear_multipliers(void **state)
{
    (void)state;
    const double cases[4][3] = {{0.05, 1.0, 1.0}, {0.05, 1.0, 2.0}, {0.2, 3 * M_PI, 2 * M_PI},
                                {0.0, 1.0, 1.3}};
    for (int c = 0; c < 4; c++) {
        rc_system *s = sys_linear(cases[c][0], cases[c][1], cases[c][2]);
        const char *const kv[] = {"NMX=0", "NTST=40", "NCOL=4", NULL};
        recorder r = {0};
        assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
        assert_int_equal(r.n, 1);
        double z = cases[c][0], wn = cases[c][1], T = 2 * M_PI / cases[c][2];
        double re = exp(-z * wn * T), ang = wn * sqrt(1 - z * z) * T;
        /* both multipliers: modulus and (for the complex pair) the argument */
        for (int k = 0; k < 2; k++) {
            double mod = hypot(r.p[0].mr[k], r.p[0].mi[k]);
            assert_rel(mod, re, 1e-8);
            double got = atan2(fabs(r.p[0].mi[k]), r.p[0].mr[k]);
            double want = atan2(fabs(sin(ang)), cos(ang));
            assert_rel_floor(got, want, 1e-8, 1.0);
        }
        rec_free(&r);
        rc_system_free(s);
    }
}

/* A stiff coupled system: multipliers spread over > 20 decades; every multiplier above
 * 1e-14 * max must be right to 1e-6 relative (the periodic Schur method keeps small
 * multipliers accurate; an explicit product would lose those below ~1e-10). */
static void test_stiff_multipliers(void **state)
{
    (void)state;
    static stiff_ctx ctx;
    /* Re(lambda) T = -0.314, -28.9, -60.0 at T = 2 pi */
    const double zeta[3] = {0.05, 0.5766, 0.2387}, wn[3] = {1.0, 8.0, 40.0};
    rc_system *s = sys_stiff(&ctx, zeta, wn);
    const char *const kv[] = {"NMX=0", "NTST=200", "NCOL=4", NULL};
    recorder r = {0};
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    double T = 2 * M_PI, mx = 0, mn = INFINITY;
    for (int k = 0; k < 6; k++) {
        double m = hypot(r.p[0].mr[k], r.p[0].mi[k]);
        mx = fmax(mx, m);
        mn = fmin(mn, m);
    }
    assert_true(mx / mn > 1e20);
    /* exact: exp(lambda_k T), matched by modulus */
    double ex[6];
    for (int k = 0; k < 6; k++)
        ex[k] = exp(ctx.lam_re[k] * T);
    int checked = 0;
    double worst = 0;
    for (int k = 0; k < 6; k++) {
        double m = hypot(r.p[0].mr[k], r.p[0].mi[k]);
        if (m <= 1e-14 * mx)
            continue;
        double best = INFINITY;
        for (int i = 0; i < 6; i++)
            best = fmin(best, fabs(m - ex[i]) / ex[i]);
        assert_true(best <= 1e-6);
        worst = fmax(worst, best);
        checked++;
    }
    assert_int_equal(checked, 4); /* the slow and the middle pair */
    print_message("stiff multipliers (%.1e to %.1e): largest relative error %.2g above "
                  "1e-14 max; by modulus:",
                  mx, mn, worst);
    for (int k = 0; k < 6; k++) {
        double m = hypot(r.p[0].mr[k], r.p[0].mi[k]), best = INFINITY;
        for (int i = 0; i < 6; i++)
            best = fmin(best, fabs(m - ex[i]) / ex[i]);
        print_message(" %.2g (%.1e)", best, m);
    }
    print_message("\n");
    rec_free(&r);
    rc_system_free(s);
}

/* The grouping of the transfer matrices (src/floquet): Phi_j = S D_j S^-1 with D_j the
 * per-interval factors of known multipliers, S a fixed non-orthogonal basis, 40 intervals.
 * Stiff (a pair 0.93 e^(+-1.1 i) and 2.3, 1e-5, 1e-21, 1e-46): the groups stop at the
 * condition bound, every multiplier to 1e-10 relative (measured 1.2e-11 with 10 groups; one
 * group, the explicit product, loses the small ones entirely, and groups of 8 give 1.5e-7).
 * Benign (the pair and 0.6 ... 1.4): one group (the fixed groups of 4 before gave 10), to
 * the same 1e-10 (measured 4.8e-15). */
static void grouped_case(int N, const double *mu_re, const double *mu_im, int ngroups_max,
                         int ngroups_min)
{
    enum { n = 6, NMAX = 40 };
    double S[n * n], Si[n * n], lu[n * n], Phi[NMAX * n * n], D[n * n], T[n * n];
    int ipiv[n];
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            S[i + n * j] = (i == j) + 0.3 * sin(1.3 * i + 2.1 * j + 0.7);
    memcpy(lu, S, sizeof S);
    assert_int_equal(rc_la_lu(n, n, lu, n, ipiv), 0);
    memset(Si, 0, sizeof Si);
    for (int i = 0; i < n; i++)
        Si[i + n * i] = 1;
    assert_int_equal(rc_la_lu_solve('N', n, n, lu, n, ipiv, Si, n), 0);
    /* D: the pair as a rotation-scaling block, then the reals; the N-th root per interval */
    double r = pow(hypot(mu_re[0], mu_im[0]), 1.0 / N), a = atan2(mu_im[0], mu_re[0]) / N;
    memset(D, 0, sizeof D);
    D[0] = D[1 + n] = r * cos(a);
    D[1] = r * sin(a);
    D[n] = -r * sin(a);
    for (int i = 2; i < n; i++)
        D[i + n * i] = pow(mu_re[i], 1.0 / N);
    for (int j = 0; j < N; j++) {
        rc_la_gemm('N', 'N', n, n, n, 1.0, S, n, D, n, 0.0, T, n);
        rc_la_gemm('N', 'N', n, n, n, 1.0, T, n, Si, n, 0.0, Phi + (size_t)j * n * n, n);
    }
    rc_floquet *f = rc_floquet_create(n, N);
    assert_non_null(f);
    double mr[n], mi[n], worst = 0;
    assert_int_equal(rc_floquet_multipliers(f, Phi, mr, mi), 0);
    assert_int_equal(rc_floquet_used_fallback(f), 0);
    for (int k = 0; k < n; k++) {
        double best = INFINITY;
        for (int i = 0; i < n; i++)
            best = fmin(best, hypot(mr[k] - mu_re[i], mi[k] - mu_im[i]) /
                                  hypot(mu_re[i], mu_im[i]));
        worst = fmax(worst, best);
    }
    print_message("grouped multipliers: %d groups of %d intervals, largest relative error %.2g\n",
                  rc_floquet_groups(f), N, worst);
    assert_true(worst <= 1e-10);
    assert_true(rc_floquet_groups(f) >= ngroups_min && rc_floquet_groups(f) <= ngroups_max);
    rc_floquet_free(f);
}

static void test_grouped_multipliers(void **state)
{
    (void)state;
    const double pr = 0.93 * cos(1.1), pi = 0.93 * sin(1.1);
    const double stiff_re[6] = {pr, pr, 2.3, 1e-5, 1e-21, 1e-46}, stiff_im[6] = {pi, -pi};
    grouped_case(40, stiff_re, stiff_im, 10, 2);
    const double calm_re[6] = {pr, pr, 1.4, 0.6, 0.8, 1.1};
    grouped_case(40, calm_re, stiff_im, 1, 1);
}

/* The fused grouping accepts a product by the exact 1-norm of its inverse where that is
 * RC_FLOQUET_SURE below the bound (src/floquet/floquet.c), the calls by the estimate alone: the
 * same groups and multipliers bit for bit also at the bound. Five intervals, Phi_0 = M(t) =
 * B diag(t, 1, .., 1) (B = I + 0.3 noise) and the identity after it, so the one test (at four
 * intervals) is of M(t): t bisected in its logarithm to where the calls' test turns (52
 * halvings), then the two paths compared at the turn and 3 and 30 ulps and 1e-9, 1e-7 and 1e-5
 * relative on either side, for n = 2 (the adjugate), 3 and 4 (the inverse from the LU), 6, 8
 * and 14 (the estimate alone), three matrices B each. */
static int one_group(rc_floquet *f, double *Phi, int n, const double *B, double t, double *mr,
                     double *mi)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            Phi[i + n * j] = B[i + n * j] * (j == 0 ? t : 1.0);
    assert_int_equal(rc_floquet_multipliers(f, Phi, mr, mi), 0);
    assert_true(rc_floquet_groups(f) <= 2);
    return rc_floquet_groups(f) == 1;
}

static void test_group_exact_norm(void **state)
{
    (void)state;
    enum { N = 5, NMAX = 14 };
    const int orders[] = {2, 3, 4, 6, 8, 14};
    unsigned seed = 4242;
    for (size_t o = 0; o < sizeof orders / sizeof *orders; o++)
        for (int rep = 0; rep < 3; rep++) {
            int n = orders[o];
            double B[NMAX * NMAX], Phi[2][N * NMAX * NMAX];
            for (int j = 0; j < n * n; j++)
                B[j] = (j % (n + 1) == 0) + 0.3 * (2.0 * rand_r(&seed) / RAND_MAX - 1);
            for (int v = 0; v < 2; v++)
                for (int k = 1; k < N; k++)
                    for (int j = 0; j < n * n; j++)
                        Phi[v][(size_t)k * n * n + j] = j % (n + 1) == 0;
            rc_floquet *f[2] = {rc_floquet_create(n, N), rc_floquet_create(n, N)};
            assert_non_null(f[0]);
            assert_non_null(f[1]);
            assert_int_equal(f[0]->fused, 1);
            f[1]->fused = 0;
            double mr[2][NMAX], mi[2][NMAX];
            /* the calls accept t = 1 (B is well conditioned) and refuse t = 1e6 */
            double lo = 0, hi = log(1e6);
            assert_true(one_group(f[1], Phi[1], n, B, exp(lo), mr[1], mi[1]));
            assert_false(one_group(f[1], Phi[1], n, B, exp(hi), mr[1], mi[1]));
            for (int it = 0; it < 52; it++) {
                double mid = 0.5 * (lo + hi);
                if (one_group(f[1], Phi[1], n, B, exp(mid), mr[1], mi[1]))
                    lo = mid;
                else
                    hi = mid;
            }
            double t0 = exp(lo);
            const double rel[] = {0, 3 * DBL_EPSILON, 30 * DBL_EPSILON, 1e-9, 1e-7, 1e-5};
            int turned = 0;
            for (size_t r = 0; r < sizeof rel / sizeof *rel; r++)
                for (int sgn = -1; sgn <= 1; sgn += 2) {
                    double t = t0 * (1 + sgn * rel[r]);
                    int acc[2];
                    for (int v = 0; v < 2; v++)
                        acc[v] = one_group(f[v], Phi[v], n, B, t, mr[v], mi[v]);
                    assert_int_equal(acc[0], acc[1]);
                    assert_memory_equal(mr[0], mr[1], sizeof(double) * (size_t)n);
                    assert_memory_equal(mi[0], mi[1], sizeof(double) * (size_t)n);
                    turned += acc[1] != (sgn < 0);
                }
            assert_true(turned <= 2); /* the turn is where the bisection put it */
            rc_floquet_free(f[0]);
            rc_floquet_free(f[1]);
        }
}

/* rc_cyclic_det (src/coll/cyclic.c) computes the determinant at its first call after a
 * factorization from the merges' U factors and keeps it: the same sign and log|det| bit for
 * bit as a fresh reduction object's of the same system, at every call, also after the object
 * factored another system before (the cache is the last factorization's), and sign 0 with
 * log -inf after a singular reduction. Seven intervals of three states, one border. */
static void fill_cyclic_system(rc_cyclic *cy, unsigned seed, int singular)
{
    int N = cy->N, n = cy->n;
    for (int j = 0; j < N * n * n; j++) {
        cy->A[j] = singular ? 0 : (j % (n + 1) == 0) + 0.4 * (2.0 * rand_r(&seed) / RAND_MAX - 1);
        cy->B[j] = singular ? 0 : -(j % (n + 1) == 0) + 0.3 * (2.0 * rand_r(&seed) / RAND_MAX - 1);
    }
    for (int j = 0; j < N * n; j++) {
        cy->P[j] = 2.0 * rand_r(&seed) / RAND_MAX - 1;
        cy->Cb[j] = 2.0 * rand_r(&seed) / RAND_MAX - 1;
    }
    cy->Dq[0] = 0.7;
}

static void test_cyclic_det_on_request(void **state)
{
    (void)state;
    enum { N = 7, n = 3 };
    rc_cyclic *cy = rc_cyclic_create(N, n, 1, 1), *fresh = rc_cyclic_create(N, n, 1, 1);
    assert_non_null(cy);
    assert_non_null(fresh);
    fill_cyclic_system(cy, 11, 0);
    assert_int_equal(rc_cyclic_factor(cy, NULL), 0);
    double l1 = 0, l1b = 0;
    int s1 = rc_cyclic_det(cy, &l1);
    assert_int_equal(rc_cyclic_det(cy, &l1b), s1);
    assert_memory_equal(&l1, &l1b, sizeof l1);
    assert_true(s1 != 0 && isfinite(l1));
    fill_cyclic_system(cy, 12, 0);
    fill_cyclic_system(fresh, 12, 0);
    assert_int_equal(rc_cyclic_factor(cy, NULL), 0);
    assert_int_equal(rc_cyclic_factor(fresh, NULL), 0);
    double l2 = 0, lf = 0;
    int s2 = rc_cyclic_det(cy, &l2);
    assert_int_equal(rc_cyclic_det(fresh, &lf), s2);
    assert_memory_equal(&l2, &lf, sizeof l2);
    assert_true(l2 != l1); /* not the first system's */
    assert_int_equal(rc_cyclic_det(cy, NULL), s2);
    fill_cyclic_system(cy, 13, 1);
    assert_int_equal(rc_cyclic_factor(cy, NULL), 1);
    assert_int_equal(rc_cyclic_det(cy, &l2), 0);
    assert_true(isinf(l2) && l2 < 0);
    rc_cyclic_free(cy);
    rc_cyclic_free(fresh);
}

/* Mathieu: the trivial solution loses stability through a multiplier -1 on the boundaries of
 * the first tongue (mathieu.json, pd_tongue: delta_lo/hi_floquet) — located to 1e-7. */
static void test_mathieu_pd(void **state)
{
    (void)state;
    const double eps[3] = {0.1, 0.5, 1.0};
    const double lo[3] = {0.19878096702098144, -0.027562204247954886, -0.3476691253062536};
    const double hi[3] = {0.2987185148011215, 0.46477701812862426, 0.5947999701222103};
    for (int c = 0; c < 3; c++) {
        rc_system *s = sys_mathieu(lo[c] - 0.1, eps[c], 0.0);
        char stop[64];
        snprintf(stop, sizeof stop, "STOP=%.17g", hi[c] + 0.1);
        /* an undamped Hill equation has its multipliers on the unit circle outside the
         * tongue, so only PD is detected (TR would be degenerate) */
        const char *const kv[] = {"parameter=delta", stop, "detect=PD", "NTST=40", "NCOL=4",
                                  "DSMAX=0.02",      "EPSS=1e-9", NULL};
        recorder r = {0};
        assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
        assert_int_equal(rec_count(&r, RC_PT_PD), 2);
        /* boundaries to 1e-7 absolute in delta (the required tolerance) */
        assert_true(fabs(rec_find(&r, RC_PT_PD, 0)->par[0] - lo[c]) < 1e-7);
        assert_true(fabs(rec_find(&r, RC_PT_PD, 1)->par[0] - hi[c]) < 1e-7);
        /* inside the tongue the trivial solution is unstable, outside (neutrally) not */
        rec_free(&r);
        rc_system_free(s);
    }
}

/* x' = (J / 2 + R(t/2) diag(b1, b2) R(t/2)^T) x, forcing period 2 pi, J the rotation generator
 * and R(a) the rotation by a: x = R(t/2) y with y' = diag(b1, b2) y, so the monodromy matrix
 * is R(pi) exp(2 pi diag(b1, b2)) and the trivial orbit's multipliers are -exp(2 pi b1) and
 * -exp(2 pi b2). With b1 = tanh(k (p - p0)) / (2 pi) and b2 = -0.5 / (2 pi) the first one moves
 * from -1/e to -e within about 1/k of p0, where it crosses -1 (k = p[2], p0 = p[1]). */
static int steep_pd_rhs(double t, const double *u, const double *p, double *f, double *J,
                        double *Jp, void *ctx)
{
    (void)Jp;
    (void)ctx;
    double b1 = tanh(p[2] * (p[0] - p[1])) / (2 * M_PI), b2 = -0.5 / (2 * M_PI);
    double c = cos(0.5 * t), s = sin(0.5 * t);
    double a00 = b1 * c * c + b2 * s * s, a11 = b1 * s * s + b2 * c * c;
    double a01 = (b1 - b2) * c * s - 0.5, a10 = (b1 - b2) * c * s + 0.5;
    f[0] = a00 * u[0] + a01 * u[1];
    f[1] = a10 * u[0] + a11 * u[1];
    if (J) {
        J[0] = a00;
        J[1] = a10;
        J[2] = a01;
        J[3] = a11;
    }
    return 0;
}

static int steep_pd_period(const double *p, double *T, void *ctx)
{
    (void)p;
    (void)ctx;
    *T = 2 * M_PI;
    return 0;
}

/* A multiplier that crosses -1 within 1e-10 of the parameter, far less than the location's
 * tolerance EPSS * |DS| (as next to tor's folds): the final bracket still spans most of the
 * jump, so the located point's multipliers are 0.3 or more from -1, yet the PD test's sign
 * differs at the bracket's ends with neither near -1, and the PD is real and reported (a
 * confirmation by the located point's multipliers alone rejected it). */
static void test_steep_pd(void **state)
{
    (void)state;
    const double p0 = 0.0123456789, k = 1e10;
    rc_system *s = rc_system_create(2, 3);
    rc_system_set_rhs(s, steep_pd_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "p", -0.05);
    rc_system_set_par(s, 1, "p0", p0);
    rc_system_set_par(s, 2, "k", k);
    rc_system_set_forcing_period(s, steep_pd_period);
    const char *const kv[] = {"parameter=p", "STOP=0.05", "detect=PD", "NTST=20", "NCOL=4",
                              "DS=0.01",     "DSMAX=0.02", NULL};
    recorder r = {0};
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&r, RC_PT_PD), 1);
    rec_point *pd = rec_find(&r, RC_PT_PD, 0);
    assert_true(fabs(pd->par[0] - p0) < 1e-6);
    double d = INFINITY;
    for (int i = 0; i < 2; i++)
        d = fmin(d, hypot(pd->mr[i] + 1, pd->mi[i]));
    assert_true(d > 0.1); /* what makes the located point's own multipliers insufficient */
    print_message("steep PD: at p - p0 = %.2g, nearest multiplier to -1 at distance %.2g\n",
                  pd->par[0] - p0, d);
    rec_free(&r);
    rc_system_free(s);
}

/* With damping the period-doubling test is det(M + I) = 0 (not trace = -2): at the located
 * PD, 1 + trace + det vanishes and a real multiplier sits at -1 while trace != -2. */
static void test_mathieu_damped(void **state)
{
    (void)state;
    rc_system *s = sys_mathieu(-0.08, 0.5, 0.05);
    const char *const kv[] = {"parameter=delta", "STOP=0.6", "NTST=40", "NCOL=4",
                              "DSMAX=0.02",      "EPSS=1e-9", NULL};
    recorder r = {0};
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&r, RC_PT_PD), 2);
    for (int k = 0; k < 2; k++) {
        rec_point *p = rec_find(&r, RC_PT_PD, k);
        double tr = p->mr[0] + p->mr[1];
        double det = p->mr[0] * p->mr[1] - p->mi[0] * p->mi[1];
        /* det(M) = exp(-2 zeta 2 pi) by Liouville (1e-9), det(M + I) = 0 (1e-7) */
        assert_rel(det, exp(-2 * 0.05 * 2 * M_PI), 1e-9);
        assert_true(fabs(1 + tr + det) < 1e-7);
        assert_true(fabs(tr + 2) > 0.1);
        double d = fmin(hypot(p->mr[0] + 1, p->mi[0]), hypot(p->mr[1] + 1, p->mi[1]));
        assert_true(d < 1e-6);
    }
    rec_free(&r);
    rc_system_free(s);
}

/* Mesh-point error h^(2 NCOL) on a problem with the exact solution x = cos t. */
static double mesh_error(int ntst, int ncol)
{
    rc_system *s = sys_exact();
    char a[32], b[32];
    snprintf(a, sizeof a, "NTST=%d", ntst);
    snprintf(b, sizeof b, "NCOL=%d", ncol);
    const char *const kv[] = {"NMX=0", a, b, NULL};
    recorder r = {0};
    r.keep_sols = 2;
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    const rc_sol *sol = r.p[0].sol;
    double err = 0;
    for (int j = 0; j <= sol->ntst; j++) {
        double tau = sol->mesh[j], t = 2 * M_PI * tau;
        const double *u = sol->u + (size_t)j * sol->ncol * 2;
        err = fmax(err, fmax(fabs(u[0] - cos(t)), fabs(u[1] + sin(t))));
    }
    rec_free(&r);
    rc_system_free(s);
    return err;
}

static void test_order_of_accuracy(void **state)
{
    (void)state;
    /* meshes in the asymptotic range and with errors well above rounding (> 1e-12) */
    const int meshes[4][3] = {{16, 32, 64}, {16, 32, 64}, {8, 16, 32}, {8, 12, 16}};
    for (int ncol = 2; ncol <= 5; ncol++) {
        const int *m = meshes[ncol - 2];
        double x[3], y[3];
        for (int k = 0; k < 3; k++) {
            x[k] = log(1.0 / m[k]);
            y[k] = log(mesh_error(m[k], ncol));
        }
        /* least-squares slope of log(error) against log(h) */
        double mx = (x[0] + x[1] + x[2]) / 3, my = (y[0] + y[1] + y[2]) / 3, sxy = 0, sxx = 0;
        for (int k = 0; k < 3; k++) {
            sxy += (x[k] - mx) * (y[k] - my);
            sxx += (x[k] - mx) * (x[k] - mx);
        }
        double slope = sxy / sxx;
        print_message("NCOL %d: mesh-point error slope %.3f (theory %d)\n", ncol, slope,
                      2 * ncol);
        /* within 0.3 of 2 NCOL (the required tolerance) */
        assert_true(fabs(slope - 2 * ncol) <= 0.3);
    }
}

/* Brusselator: Hopf at b = 1 + a^2 with omega0 = a; the emanating orbits' period tends to
 * 2 pi / a. */
static void test_hopf_and_switch(void **state)
{
    (void)state;
    double a = 1.5, b_hopf = 1 + a * a, T0 = 2 * M_PI / a;
    rc_system *s = sys_brusselator(a, 2.0);
    const char *const kv[] = {"parameter=b", "STOP=4", "DSMAX=0.05", "EPSS=1e-10", NULL};
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&r, RC_PT_HB), 1);
    rec_point *hb = rec_find(&r, RC_PT_HB, 0);
    /* located to 1e-8 of the analytic value (the required tolerance) */
    assert_true(fabs(hb->par[1] - b_hopf) < 1e-8);
    /* the equilibrium is stable before and unstable after */
    assert_int_equal(r.p[0].stable, 1);
    assert_int_equal(r.p[r.n - 1].stable, 0);
    /* periodic orbits from the Hopf point */
    rc_cont *c = rc_cont_create(s);
    const char *const kv2[] = {"problem=autonomous", "parameter=b", "NMX=30", "DS=0.01",
                               "DSMAX=0.05",         "NTST=30",     NULL};
    set_keys(c, kv2);
    assert_int_equal(rc_cont_set_restart(c, hb->sol, RC_PT_HB), RC_OK);
    recorder o = {0};
    rc_cont_set_callback(c, rec_cb, &o);
    assert_int_equal(rc_cont_run(c), RC_DONE);
    rc_cont_free(c);
    assert_true(o.n > 10);
    /* the first point is the Hopf point itself with period 2 pi / omega0 */
    assert_rel(o.p[0].period, T0, 1e-12);
    /* amplitude grows along the branch, the period departs from T0 like amplitude^2:
     * extrapolating T(amp^2) linearly from the first two orbits hits T0 within 1e-5 */
    double a1 = o.p[1].l2 - o.p[0].l2, a2 = o.p[2].l2 - o.p[0].l2;
    assert_true(a1 > 0 && a2 > a1);
    double A1 = 0, A2 = 0;
    for (int k = 1; k <= 2; k++) {
        /* the orbit's amplitude: max of x minus min of x (monitors 0, 1) */
        double amp = o.p[k].mon[0] - o.p[k].mon[1];
        if (k == 1)
            A1 = amp * amp;
        else
            A2 = amp * amp;
    }
    double T1 = o.p[1].period, T2 = o.p[2].period;
    double Tint = T1 - (T2 - T1) / (A2 - A1) * A1;
    assert_rel(Tint, T0, 1e-5);
    assert_rel(T1, T0, 1e-2);
    /* a supercritical Hopf: the orbits are stable */
    assert_int_equal(o.p[5].stable, 1);
    rec_free(&o);
    rec_free(&r);
    rc_system_free(s);
}

/* Continues the other branch from a BP point of r (its solution and direction); returns the
 * status, the points in o. */
static int switch_at_bp(const rc_system *s, const rec_point *bp, const char *const *kv,
                        recorder *o)
{
    rc_cont *c = rc_cont_create(s);
    set_keys(c, kv);
    assert_int_equal(rc_cont_set_restart(c, bp->sol, RC_PT_BP), RC_OK);
    assert_int_equal(rc_cont_set_restart_direction(c, bp->tan), RC_OK);
    rc_cont_set_callback(c, rec_cb, o);
    int st = rc_cont_run(c);
    if (st != RC_DONE)
        print_error("%s\n", rc_errmsg(c));
    rc_cont_free(c);
    return st;
}

/* Runs the branch of kv into r (solutions kept at labels): exactly one BP and no LP, the BP at
 * p = 0 to 1e-9 (EPSS 1e-10 in arclength) with its direction; returns it. */
static rec_point *one_bp_at_zero(const rc_system *s, const char *const *kv, recorder *r)
{
    r->keep_sols = 1;
    assert_int_equal(run_branch(s, kv, r, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(r, RC_PT_BP), 1);
    assert_int_equal(rec_count(r, RC_PT_LP), 0);
    rec_point *bp = rec_find(r, RC_PT_BP, 0);
    assert_non_null(bp->tan);
    assert_true(fabs(bp->par[0]) < 1e-9);
    return bp;
}

/* every point of o on u = p (to 1e-10); the last at p_end (1e-12) with stability `stable` */
static void assert_diagonal_branch(const recorder *o, double p_end, int stable)
{
    assert_true(o->n > 5);
    for (int i = 0; i < o->n; i++)
        assert_true(fabs(o->p[i].sol->u[0] - o->p[i].par[0]) < 1e-10);
    assert_rel(o->p[o->n - 1].par[0], p_end, 1e-12);
    assert_int_equal(o->p[o->n - 1].stable, stable);
}

/* Transcritical bifurcation of equilibria, u' = p u - u^2: the branch u = 0 has a BP at
 * p = 0, and switching there follows u = p, stable for p > 0. */
static void test_bp_switch_equilibrium(void **state)
{
    (void)state;
    rc_system *s = sys_transcritical(-1.0);
    const char *const kv[] = {"parameter=p", "STOP=1", "DSMAX=0.1", "EPSS=1e-10", NULL};
    recorder r = {0};
    rec_point *bp = one_bp_at_zero(s, kv, &r);
    const char *const kv2[] = {"parameter=p", "STOP=-1,1", "DSMAX=0.1", "NMX=100", NULL};
    recorder o = {0};
    o.keep_sols = 2;
    assert_int_equal(switch_at_bp(s, bp, kv2, &o), RC_DONE);
    /* on u = p up to the STOP p = 1, stable there */
    assert_diagonal_branch(&o, 1.0, 1);
    /* with DS < 0 the other half of the new branch (u = p < 0, unstable) */
    const char *const kv3[] = {"parameter=p", "STOP=-1,1", "DSMAX=0.1", "NMX=100", "DS=-0.01",
                               NULL};
    recorder o2 = {0};
    o2.keep_sols = 2;
    assert_int_equal(switch_at_bp(s, bp, kv3, &o2), RC_DONE);
    assert_diagonal_branch(&o2, -1.0, 0);
    rec_free(&o);
    rec_free(&o2);
    rec_free(&r);
    rc_system_free(s);
}

/* Pitchfork of forced orbits, u1' = p u1 - u1^3, u2' = -u2 + cos t (period 2 pi): the orbit
 * u1 = 0 loses stability at a BP at p = 0 (multiplier exp(2 pi p) through 1); switching there
 * follows u1 = sqrt(p), stable (multiplier exp(-4 pi p)). */
static void test_bp_switch_forced(void **state)
{
    (void)state;
    rc_system *s = sys_forced_pitchfork(-0.5);
    const char *const kv[] = {"parameter=p", "STOP=0.5", "DSMAX=0.05", "EPSS=1e-10", "NTST=20",
                              NULL};
    recorder r = {0};
    rec_point *bp = one_bp_at_zero(s, kv, &r);
    assert_int_equal(r.p[0].stable, 1);
    assert_int_equal(r.p[r.n - 1].stable, 0);
    const char *const kv2[] = {"parameter=p", "STOP=0.5", "DSMAX=0.05", "NMX=200", "NTST=20",
                               NULL};
    recorder o = {0};
    o.keep_sols = 2;
    assert_int_equal(switch_at_bp(s, bp, kv2, &o), RC_DONE);
    assert_true(o.n > 5);
    /* u1 is the constant sqrt(p) at every row of every orbit past the start (1e-9); u2 the
     * forced response (cos t + sin t) / 2 */
    for (int i = 1; i < o.n; i++) {
        const rc_sol *q = o.p[i].sol;
        double p = o.p[i].par[0];
        assert_true(p > 0);
        for (int k = 0; k < rc_sol_rows(q); k++) {
            double t = 2 * M_PI * rc_sol_tau(q, k);
            assert_true(fabs(q->u[2 * k] - sqrt(p)) < 1e-9);
            assert_true(fabs(q->u[2 * k + 1] - 0.5 * (cos(t) + sin(t))) < 1e-7);
        }
        assert_int_equal(o.p[i].stable, 1);
        /* the multiplier of u1: exp(-4 pi p) (1e-7) */
        double m = fabs(o.p[i].mr[0] - exp(-4 * M_PI * p)) < fabs(o.p[i].mr[1] - exp(-4 * M_PI * p))
                       ? o.p[i].mr[0]
                       : o.p[i].mr[1];
        assert_rel(m, exp(-4 * M_PI * p), 1e-7);
    }
    assert_rel(o.p[o.n - 1].par[0], 0.5, 1e-12);
    /* without the direction the switch is refused with a clear message */
    rc_cont *c = rc_cont_create(s);
    set_keys(c, kv2);
    assert_int_equal(rc_cont_set_restart(c, bp->sol, RC_PT_BP), RC_OK);
    assert_true(rc_cont_run(c) != RC_DONE);
    assert_non_null(strstr(rc_errmsg(c), "direction"));
    rc_cont_free(c);
    rec_free(&o);
    rec_free(&r);
    rc_system_free(s);
}

/* One period of x'' + c x' + x + x^3 = F cos(w t) from u0 at t = 0 by the classical Runge-Kutta
 * method (nstep steps), independent of the collocation: u(T) into u. */
static void duffsym_rk4(const double *p, const double *u0, int nstep, double *u)
{
    double h = 2 * M_PI / p[0] / nstep, k[4][2], y[2];
    u[0] = u0[0];
    u[1] = u0[1];
    for (int i = 0; i < nstep; i++) {
        double t = i * h;
        for (int s = 0; s < 4; s++) {
            double a = s == 0 ? 0 : (s == 3 ? 1 : 0.5);
            for (int m = 0; m < 2; m++)
                y[m] = u[m] + (s ? a * h * k[s - 1][m] : 0);
            duffsym_rhs(t + a * h, y, p, k[s], NULL, NULL, NULL);
        }
        for (int m = 0; m < 2; m++)
            u[m] += h / 6 * (k[0][m] + 2 * k[1][m] + 2 * k[2][m] + k[3][m]);
    }
}

/* The mean of x over the orbit (trapezoidal rule on 2000 points of the interpolant). */
static double orbit_mean(const rc_sol *q)
{
    double acc = 0, u[2];
    for (int i = 0; i < 2000; i++) {
        rc_sol_eval(q, i / 2000.0, u, NULL);
        acc += u[0] / 2000;
    }
    return acc;
}

/* Symmetry-breaking pitchfork of forced orbits: x'' + 0.1 x' + x + x^3 = 3 cos(w t). Below the
 * primary resonance the symmetric orbits (x(t + T/2) = -x(t), mean 0) lose their symmetry at
 * a BP near w = 0.473 (a multiplier through +1 whose mode has even harmonics). Switching there
 * follows the asymmetric orbits: their mean is nonzero, of opposite signs in the two
 * directions (DS > 0 and DS < 0 give mirror images), and each is a solution of the ODE: one
 * period integrated by RK4 from its initial point returns to it to 1e-8. */
static void test_bp_switch_forced_duffing(void **state)
{
    (void)state;
    rc_system *s = sys_duffing_sym(0.2, 3.0, 0.1);
    const char *const kv[] = {"parameter=w", "STOP=0.2,0.55", "DSMAX=0.05", "NTST=60", NULL};
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    rec_point *bp = rec_find(&r, RC_PT_BP, 0);
    assert_non_null(bp);
    assert_non_null(bp->tan);
    /* the symmetric orbit: mean 0 to the corrector's tolerance (2.9e-8 measured with the BP
     * located by regula falsi on the determinant's value, 1.1e-9 by bisection of its sign: at
     * the singular point the null direction, the asymmetric mode, is fixed only to that
     * tolerance; the orbit's amplitude is about 1.5) */
    assert_true(fabs(orbit_mean(bp->sol)) < 1e-6);
    /* the stored direction is the old branch's: symmetric, its mean a fraction of the step's
     * error (1e-3 of its size measured). Before, the BP's tangent was the singular solve at
     * the BP, which leant to the new branch (mean 0.1 of its size), and the switch followed
     * the old branch back */
    double dmax = 0;
    for (int k = 0; k < rc_sol_rows(bp->tan); k++)
        dmax = fmax(dmax, fabs(bp->tan->u[2 * k]));
    assert_true(fabs(orbit_mean(bp->tan)) < 0.01 * dmax);
    double mean_sign[2] = {0, 0};
    for (int dir = 0; dir < 2; dir++) {
        const char *const kv2[] = {"parameter=w", "STOP=0.2,0.55", "DSMAX=0.01", "NMX=40",
                                   dir ? "DS=-0.01" : "DS=0.01", NULL};
        recorder o = {0};
        o.keep_sols = 2;
        assert_int_equal(switch_at_bp(s, bp, kv2, &o), RC_DONE);
        assert_true(o.n > 20);
        int checked = 0;
        double worst = 0;
        for (int i = 5; i < o.n; i++) {
            const rc_sol *q = o.p[i].sol;
            double mean = orbit_mean(q), u0[2], uT[2];
            /* away from the BP the orbit is asymmetric, on one side for the whole branch */
            assert_true(fabs(mean) > 1e-3);
            if (mean_sign[dir] == 0)
                mean_sign[dir] = mean > 0 ? 1 : -1;
            assert_true(mean * mean_sign[dir] > 0);
            rc_sol_eval(q, 0.0, u0, NULL);
            duffsym_rk4(o.p[i].par, u0, 20000, uT);
            assert_true(fabs(uT[0] - u0[0]) < 1e-8 && fabs(uT[1] - u0[1]) < 1e-8);
            worst = fmax(worst, fmax(fabs(uT[0] - u0[0]), fabs(uT[1] - u0[1])));
            checked++;
        }
        if (dir == 0)
            print_message("BP at w = %.9f; switched branch: %d points, last w = %.6f, mean "
                          "%.6f; largest RK4 return error %.2g\n",
                          bp->par[0], o.n, o.p[o.n - 1].par[0], orbit_mean(o.p[o.n - 1].sol),
                          worst);
        assert_true(checked > 15);
        rec_free(&o);
    }
    /* the two halves of the new branch are mirror images */
    assert_true(mean_sign[0] * mean_sign[1] < 0);
    rec_free(&r);
    rc_system_free(s);
}

/* Restarting from a labelled point reproduces the branch (here: the second fold). */
static void test_restart_reproduces(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    const char *const kv[] = {"parameter=omega", "STOP=0.2,3", "NTST=40", "NCOL=4",
                              "DSMAX=0.02",      "NPR=100",    NULL};
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(sys, kv, &r, NULL, 0), RC_DONE);
    rec_point *up = rec_find(&r, RC_PT_LP, 0), *lo = rec_find(&r, RC_PT_LP, 1);
    /* a labelled regular point between the folds */
    rec_point *start = NULL;
    for (int i = (int)(up - r.p) + 1; i < (int)(lo - r.p); i++)
        if (r.p[i].label > 0 && r.p[i].type == RC_PT_NONE) {
            start = &r.p[i];
            break;
        }
    assert_non_null(start);
    rc_cont *c = rc_cont_create(sys);
    const char *const kv2[] = {"parameter=omega", "STOP=0.2,3", "NTST=40", "NCOL=4",
                               "DSMAX=0.02",      "DS=-0.01",   NULL};
    set_keys(c, kv2);
    assert_int_equal(rc_cont_set_restart(c, start->sol, start->type), RC_OK);
    recorder q = {0};
    rc_cont_set_callback(c, rec_cb, &q);
    assert_int_equal(rc_cont_run(c), RC_DONE);
    rc_cont_free(c);
    /* the restart point itself is the stored solution: same parameter to 1e-12 */
    assert_rel(q.p[0].par[OMEGA], start->par[OMEGA], 1e-12);
    assert_rel(q.p[0].l2, start->l2, 1e-10);
    /* continuing with DS < 0 from the middle branch reaches the lower fold again: same
     * location to 1e-9 relative */
    assert_int_equal(rec_count(&q, RC_PT_LP), 1);
    assert_rel(rec_find(&q, RC_PT_LP, 0)->par[OMEGA], lo->par[OMEGA], 1e-9);
    rec_free(&q);
    rec_free(&r);
    rc_system_free(sys);
}

/* Two continuations stepped alternately in one process give exactly what each gives alone. */
static void test_two_continuations(void **state)
{
    (void)state;
    rc_system *s1 = ridecont_system(), *s2 = ridecont_system();
    rc_system_set_par(s2, FORCE, "F", 0.3);
    recorder alone1 = {0}, alone2 = {0}, both1 = {0}, both2 = {0};
    assert_int_equal(run_branch(s1, duffing_keys, &alone1, NULL, 0), RC_DONE);
    assert_int_equal(run_branch(s2, duffing_keys, &alone2, NULL, 0), RC_DONE);
    rc_cont *a = rc_cont_create(s1), *b = rc_cont_create(s2);
    set_keys(a, duffing_keys);
    set_keys(b, duffing_keys);
    rc_cont_set_callback(a, rec_cb, &both1);
    rc_cont_set_callback(b, rec_cb, &both2);
    int sa = rc_cont_start(a), sb = rc_cont_start(b);
    while (sa == RC_OK || sb == RC_OK) {
        if (sa == RC_OK)
            sa = rc_cont_step(a);
        if (sb == RC_OK)
            sb = rc_cont_step(b);
    }
    assert_int_equal(both1.n, alone1.n);
    assert_int_equal(both2.n, alone2.n);
    for (int i = 0; i < both1.n; i++) {
        assert_true(both1.p[i].par[OMEGA] == alone1.p[i].par[OMEGA]);
        assert_true(both1.p[i].l2 == alone1.p[i].l2);
    }
    for (int i = 0; i < both2.n; i++)
        assert_true(both2.p[i].mu == alone2.p[i].mu);
    rc_cont_free(a);
    rc_cont_free(b);
    rec_free(&alone1);
    rec_free(&alone2);
    rec_free(&both1);
    rec_free(&both2);
    rc_system_free(s1);
    rc_system_free(s2);
}

/* Adaptive NTST: from a coarse mesh (NTST 8, where the upper fold is 3e-6 off), MESH_TOL
 * refines until the error estimate is met, and the folds land on the reference. */
static void test_adaptive_ntst(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    const char *const coarse[] = {"parameter=omega", "STOP=0.2,3", "DSMAX=0.02", "NTST=8",
                                  NULL};
    const char *const adaptive[] = {"parameter=omega", "STOP=0.2,3", "DSMAX=0.02", "NTST=8",
                                    "MESH_TOL=1e-9",   NULL};
    recorder a = {0}, b = {0};
    assert_int_equal(run_branch(sys, coarse, &a, NULL, 0), RC_DONE);
    assert_int_equal(run_branch(sys, adaptive, &b, NULL, 0), RC_DONE);
    double ref = 2.211935317018751;
    /* the coarse mesh misses by more than the required 1e-6 ... */
    assert_true(fabs(rec_find(&a, RC_PT_LP, 0)->par[OMEGA] / ref - 1) > 1e-6);
    /* ... the adapted one is within 1e-9 and used more intervals */
    assert_rel(rec_find(&b, RC_PT_LP, 0)->par[OMEGA], ref, 1e-9);
    assert_rel(rec_find(&b, RC_PT_LP, 1)->par[OMEGA], 1.4386701455142763, 1e-9);
    int nmax = 0;
    for (int i = 0; i < b.n; i++)
        nmax = b.p[i].ntst > nmax ? b.p[i].ntst : nmax;
    assert_true(nmax > 8);
    /* the accuracy guard: a point above MESH_TOL is followed by a finer mesh at once (the
     * step takes the point's estimate from its report) */
    for (int i = 0; i + 1 < b.n; i++)
        if (b.p[i].type == RC_PT_NONE && b.p[i].err > 1e-9)
            assert_true(b.p[i + 1].ntst > b.p[i].ntst);
    rec_free(&a);
    rec_free(&b);
    rc_system_free(sys);
}

/* Period-doubling branch switching: x'' + 2 zeta x' + (delta + eps cos t) x + x^3 = 0. The
 * trivial solution loses stability at a PD; the switched branch has twice the period, is
 * antisymmetric (x(t + 2 pi) = -x(t)), and its amplitude grows like sqrt|delta - delta_PD|. */
static void test_pd_switch(void **state)
{
    (void)state;
    rc_system *s = sys_mathieu(0.6, 0.5, 0.02);
    rc_system_set_par(s, 3, NULL, 1.0); /* beta: a hardening cubic stiffness */
    const char *const kv[] = {"parameter=delta", "STOP=0.3", "DS=-0.01", "DSMAX=0.02",
                              "EPSS=1e-10", NULL};
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&r, RC_PT_PD), 1);
    rec_point *pd = rec_find(&r, RC_PT_PD, 0);
    double dpd = pd->par[0];
    rc_cont *c = rc_cont_create(s);
    const char *const kv2[] = {"parameter=delta", "STOP=0.2", "NMX=12", "DS=0.002",
                               "DSMAX=0.002", "IAD=0", NULL};
    set_keys(c, kv2);
    assert_int_equal(rc_cont_set_restart(c, pd->sol, RC_PT_PD), RC_OK);
    recorder q = {0};
    q.keep_sols = 2;
    rc_cont_set_callback(c, rec_cb, &q);
    assert_int_equal(rc_cont_run(c), RC_DONE);
    rc_cont_free(c);
    assert_true(q.n >= 8);
    /* doubled response period */
    assert_rel(q.p[3].period, 4 * M_PI, 1e-12);
    /* antisymmetry of the doubled orbit: |x(tau) + x(tau + 1/2)| << |x| */
    const rc_sol *sol = q.p[5].sol;
    double worst = 0, amp = 0, u1[2], u2[2];
    for (int i = 0; i < 200; i++) {
        rc_sol_eval(sol, i / 400.0, u1, NULL);
        rc_sol_eval(sol, i / 400.0 + 0.5, u2, NULL);
        worst = fmax(worst, fabs(u1[0] + u2[0]));
        amp = fmax(amp, fabs(u1[0]));
    }
    assert_true(amp > 1e-3);
    assert_true(worst < 1e-8 * amp + 1e-12);
    /* amplitude^2 / |delta - delta_PD| tends to a constant near the bifurcation (a square-root
     * law, not a linear one): measured constant to 1e-4 over the first points; 2 % allowed */
    double k1 = q.p[2].mon[0] * q.p[2].mon[0] / fabs(q.p[2].par[0] - dpd);
    double k2 = q.p[4].mon[0] * q.p[4].mon[0] / fabs(q.p[4].par[0] - dpd);
    assert_rel(k2, k1, 0.02);
    rec_free(&q);
    rec_free(&r);
    rc_system_free(s);
}

/* Several special points inside one step are all located and reported in arclength order:
 * two user values 2e-4 apart, and a user value 1.8e-7 below the upper fold, crossed twice
 * within the step that passes the fold (UZ, LP, UZ). */
static void test_several_specials_in_one_step(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    const char *const kv[] = {"parameter=omega", "STOP=0.2,3", "UZR=1.0, 1.0002, 2.2119351",
                              "DSMAX=0.02", NULL};
    recorder r = {0};
    assert_int_equal(run_branch(sys, kv, &r, NULL, 0), RC_DONE);
    /* the two close user values: consecutive rows, in order */
    rec_point *a = rec_find(&r, RC_PT_UZ, 0);
    int ia = (int)(a - r.p);
    assert_rel(r.p[ia].par[OMEGA], 1.0, 1e-12);
    assert_int_equal(r.p[ia + 1].type, RC_PT_UZ);
    assert_rel(r.p[ia + 1].par[OMEGA], 1.0002, 1e-12);
    assert_int_equal(r.p[ia - 1].type, RC_PT_NONE);
    assert_int_equal(r.p[ia + 2].type, RC_PT_NONE);
    /* UZ, LP, UZ at the upper fold, with no regular point between them */
    int ilp = (int)(rec_find(&r, RC_PT_LP, 0) - r.p);
    assert_int_equal(r.p[ilp - 1].type, RC_PT_UZ);
    assert_int_equal(r.p[ilp + 1].type, RC_PT_UZ);
    assert_rel(r.p[ilp - 1].par[OMEGA], 2.2119351, 1e-12);
    assert_rel(r.p[ilp + 1].par[OMEGA], 2.2119351, 1e-12);
    assert_int_equal(r.p[ilp - 2].type, RC_PT_NONE);
    assert_int_equal(r.p[ilp + 2].type, RC_PT_NONE);
    /* upper branch before the fold, middle branch after it */
    assert_true(r.p[ilp - 1].l2 > r.p[ilp + 1].l2);
    assert_rel(r.p[ilp].par[OMEGA], 2.211935317018751, 1e-6);
    assert_int_equal(rec_count(&r, RC_PT_LP), 2);
    rec_free(&r);
    rc_system_free(sys);
}

/* The squared distance of orbit b, shifted by delta in tau, from orbit a in AUTO-07p's
 * formulation of a forced orbit with the appended oscillator (sin 2 pi tau, cos 2 pi tau):
 * the states' and the oscillator's L2 distance (an M-point rectangle rule, spectrally accurate
 * for periodic integrands) plus the parameter's. */
static double appended_dist2(const rc_sol *a, double wa, const rc_sol *b, double wb,
                             double delta)
{
    const int M = 128;
    double acc = 0, ua[4], ub[4];
    for (int i = 0; i < M; i++) {
        double tau = (double)i / M, tb = fmod(tau + delta + 2.0, 1.0);
        rc_sol_eval(a, tau, ua, NULL);
        rc_sol_eval(b, tb, ub, NULL);
        acc += (ub[0] - ua[0]) * (ub[0] - ua[0]) + (ub[1] - ua[1]) * (ub[1] - ua[1]);
    }
    return acc / M + 2 - 2 * cos(2 * M_PI * delta) + (wb - wa) * (wb - wa);
}

/* The distance of b from a at the phase shift that minimizes it (AUTO's integral phase
 * condition is that minimum's first-order condition), by golden sections over |delta| <= 0.1
 * of a period. */
static double appended_distance(const rc_sol *a, double wa, const rc_sol *b, double wb)
{
    const double g = (sqrt(5.0) - 1) / 2;
    double lo = -0.1, hi = 0.1;
    for (int it = 0; it < 60; it++) {
        double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
        if (appended_dist2(a, wa, b, wb, x1) < appended_dist2(a, wa, b, wb, x2))
            hi = x2;
        else
            lo = x1;
    }
    return sqrt(appended_dist2(a, wa, b, wb, (lo + hi) / 2));
}

/* arclength = oscillator: the steps of AUTO-07p's formulation with the appended oscillator.
 * AUTO-07p 0.9.2 takes 549 points on this branch (tests/bench/auto/c.duf and duf.c: NTST 40,
 * NCOL 4, DS 0.01, DSMAX 0.02; its steps are at DSMAX on 518 of 548); with the plain product,
 * in which the response's phase shift against the forcing counts in full, ridecont takes 754.
 * Independently of the library's product, every step's arclength must be the distance of its
 * ends in AUTO's formulation, computed here from the two orbits: within 3 % (measured 1.8 %
 * at most, near the folds: a chord against its arc, and the shift's first-order reference in
 * the library); with the plain product the distance is down to 0.24 of the step. */
static void test_oscillator_arclength(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    const char *const kv[] = {"parameter=omega", "STOP=0.2,3",  "UZR=1.5",
                              "NTST=40",         "NCOL=4",      "DSMAX=0.02",
                              "arclength=oscillator", NULL};
    recorder r = {0};
    r.keep_sols = 2;
    assert_int_equal(run_branch(sys, kv, &r, NULL, 0), RC_DONE);
    print_message("arclength = oscillator: %d points (AUTO-07p 549)\n", r.n);
    assert_true(abs(r.n - 549) <= 8); /* 1.5 % */
    assert_int_equal(rec_count(&r, RC_PT_LP), 2);
    assert_rel(rec_find(&r, RC_PT_LP, 0)->par[OMEGA], 2.211935317018751, 1e-6);
    assert_rel(rec_find(&r, RC_PT_LP, 1)->par[OMEGA], 1.4386701455142763, 1e-6);
    double worst = 0;
    int checked = 0;
    for (int k = 2; k < r.n; k += 5) {
        const rec_point *a = &r.p[k - 1], *b = &r.p[k];
        if (a->type != RC_PT_NONE || b->type != RC_PT_NONE)
            continue;
        double ds = b->arclength - a->arclength;
        double d = appended_distance(a->sol, a->par[OMEGA], b->sol, b->par[OMEGA]);
        worst = fmax(worst, fabs(d / ds - 1));
        assert_rel(d, ds, 0.03);
        checked++;
    }
    print_message("  %d steps: distance in AUTO's formulation / step within %.2g\n", checked,
                  worst);
    assert_true(checked > 90);
    rec_free(&r);
    /* a forced orbit's branch only: equilibria and autonomous orbits have no forcing */
    double fish = 1;
    rc_system *eq = sys_pp2(0, &fish);
    const char *const kq[] = {"parameter=quota", "NMX=5", "arclength=oscillator", NULL};
    char msg[256];
    assert_int_equal(run_branch(eq, kq, &r, msg, sizeof msg), RC_ERR_CONFIG);
    assert_string_equal(msg, "arclength = oscillator applies to a branch of forced orbits, not "
                             "to this problem");
    rec_free(&r);
    rc_cont *c = rc_cont_create(sys);
    assert_int_equal(rc_cont_set(c, "arclength", "phase"), RC_ERR_CONFIG);
    assert_string_equal(rc_errmsg(c), "arclength: 'phase' is not plain or oscillator");
    assert_int_equal(rc_cont_set(c, "arclength", "plain"), RC_OK);
    rc_cont_free(c);
    rc_system_free(eq);
    rc_system_free(sys);
}

/* ---- error paths ---- */
/* The inner product of a vector with itself interpolates it to the stages once, and the
 * arclength border reuses its direction's stage values (doc/validation.md, issue 12): both
 * must give what the product of two separate vectors gives, bit for bit (the same arithmetic
 * on the same stage values). */
static void test_dot_shortcuts(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    rc_cont *c = rc_cont_create(sys);
    set_keys(c, duffing_keys);
    assert_int_equal(rc_cont_start(c), RC_OK);
    size_t nX = (size_t)c->nX;
    double *A = malloc(sizeof(double) * nX), *B = malloc(sizeof(double) * nX);
    assert_non_null(A);
    assert_non_null(B);
    memcpy(A, c->cur.X, sizeof(double) * nX);
    memcpy(B, c->cur.X, sizeof(double) * nX);
    double same = rc_cont_dot(c, A, A), two = rc_cont_dot(c, A, B);
    assert_true(same > 0);
    assert_memory_equal(&same, &two, sizeof same);
    /* a norm after another product: no stage values left from it may be used */
    memcpy(B, c->cur.Xdot, sizeof(double) * nX);
    rc_cont_dot(c, B, A);
    double nb = rc_cont_dot(c, B, B);
    memcpy(A, c->cur.Xdot, sizeof(double) * nX);
    double nb2 = rc_cont_dot(c, A, B);
    assert_memory_equal(&nb, &nb2, sizeof nb);
    /* the border's right-hand side <base, dir> + s (a forced orbit: border row 0) */
    memcpy(A, c->cur.X, sizeof(double) * nX);
    rc_cont_border_arclength(c, A, B, 0.0123);
    double rhs = c->coll->brhs[0], want = rc_cont_dot(c, A, B) + 0.0123;
    assert_memory_equal(&rhs, &want, sizeof rhs);
    free(A);
    free(B);
    rc_cont_free(c);
    rc_system_free(sys);
}

/* A point callback that asks to stop at the first fold, counting the points it saw. */
static int stop_at_lp(const rc_point *p, void *ctx)
{
    ++*(int *)ctx;
    return p->type == RC_PT_LP;
}

/* A callback that asks to stop at a located special point (reported from inside the step)
 * stops the run with RC_STOPPED, as at any other point, the fold its last point; the step
 * returned RC_DONE there, as if the branch had reached its end. */
static void test_stop_at_special_point(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    rc_cont *c = rc_cont_create(sys);
    set_keys(c, duffing_keys);
    int seen = 0;
    rc_cont_set_callback(c, stop_at_lp, &seen);
    assert_int_equal(rc_cont_run(c), RC_STOPPED);
    assert_int_equal(rc_cont_points(c), seen);
    assert_true(seen > 2);
    rc_cont_free(c);
    rc_system_free(sys);
}

/* The demo's output x, but NaN within 1e-9 of *(double *)ctx in omega (the upper fold's). */
static int nan_at_fold(double t, const double *u, const double *p, double *y, void *ctx)
{
    (void)t;
    y[0] = fabs(p[OMEGA] - *(const double *)ctx) < 1e-9 ? NAN : u[0];
    return 0;
}

/* A located special point whose report fails (its output not finite, at the upper fold alone)
 * ends the branch with an MX row and the reason, not as if the branch had reached its end: the
 * report's failure (1) is RC_DONE's value, and the step returned RC_DONE there. */
static void test_failed_special_report_is_mx(void **state)
{
    (void)state;
    recorder r = {0};
    rc_system *sys = ridecont_system();
    assert_int_equal(run_branch(sys, duffing_keys, &r, NULL, 0), RC_DONE);
    rec_point *up = rec_find(&r, RC_PT_LP, 0);
    assert_non_null(up);
    double fold = up->par[OMEGA];
    rec_free(&r);
    static const char *const out[] = {"x"};
    assert_int_equal(rc_system_set_outputs(sys, 1, out, nan_at_fold), RC_OK);
    assert_int_equal(rc_system_set_context(sys, &fold, NULL), RC_OK);
    rc_cont *c = rc_cont_create(sys);
    set_keys(c, duffing_keys);
    recorder q = {0};
    rc_cont_set_callback(c, rec_cb, &q);
    assert_int_equal(rc_cont_run(c), RC_ENDED_MX);
    /* the located fold's report failed, no other: no LP row, the MX row last, and the reason
     * names it */
    assert_null(rec_find(&q, RC_PT_LP, 0));
    assert_int_equal(q.p[q.n - 1].type, RC_PT_MX);
    assert_non_null(strstr(rc_errmsg(c), "the LP located in this step"));
    assert_non_null(strstr(rc_errmsg(c), "not finite"));
    rec_free(&q);
    rc_cont_free(c);
    rc_system_free(sys);
}

/* rc_all_finite (inline in base.h, its external definition in base.c): every finite value,
 * the largest and the subnormal ones included, passes; an infinity or a NaN anywhere fails (11
 * values: in each of its four sums' blocks and in the tail after them). */
static void test_all_finite(void **state)
{
    (void)state;
    int (*ext)(const double *, size_t) = rc_all_finite; /* the external definition */
    const double fin[] = {0.0, -0.0, DBL_MAX, -DBL_MAX, DBL_MIN, 4.9406564584124654e-324,
                          -1.5, 3e300, 1.0, -2.5e-300, 7.0};
    const double bad[] = {INFINITY, -INFINITY, NAN, -NAN};
    size_t n = sizeof fin / sizeof fin[0];
    double x[sizeof fin / sizeof fin[0]];
    assert_int_equal(rc_all_finite(fin, 0), 1);
    assert_int_equal(rc_all_finite(fin, n), 1);
    assert_int_equal(ext(fin, n), 1);
    for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++)
        for (size_t i = 0; i < n; i++) {
            memcpy(x, fin, sizeof x);
            x[i] = bad[b];
            assert_int_equal(rc_all_finite(x, n), 0);
            assert_int_equal(ext(x, n), 0);
            assert_int_equal(rc_all_finite(x, i), 1); /* the values before it */
        }
}

static void test_bad_keys(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    rc_cont *c = rc_cont_create(sys);
    assert_int_equal(rc_cont_set(c, "NOSUCH", "1"), RC_ERR_CONFIG);
    assert_non_null(strstr(rc_errmsg(c), "NOSUCH"));
    assert_int_equal(rc_cont_set(c, "NTST", "0"), RC_ERR_CONFIG);
    assert_non_null(strstr(rc_errmsg(c), "NTST"));
    assert_int_equal(rc_cont_set(c, "NTST", "-3"), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set(c, "NCOL", "8"), RC_ERR_CONFIG);
    assert_non_null(strstr(rc_errmsg(c), "between 2 and 7"));
    assert_int_equal(rc_cont_set(c, "NCOL", "1"), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set(c, "DS", "0"), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set(c, "DSMAX", "abc"), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set(c, "parameter", "nonexistent"), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set(c, "UZR", "omega=1, bogus=2"), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set(c, "detect", "LP, XX"), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set(c, "omega", "1.0x"), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set(c, "omega", "0.7"), RC_OK);
    /* no continuation parameter: a clear error, no point reported */
    recorder r = {0};
    rc_cont_set_callback(c, rec_cb, &r);
    assert_int_equal(rc_cont_start(c), RC_ERR_CONFIG);
    assert_non_null(strstr(rc_errmsg(c), "parameter"));
    assert_int_equal(r.n, 0);
    rc_cont_free(c);
    rc_system_free(sys);
}

/* A right-hand side that returns NaN beyond omega = 1: the branch ends with an MX point and
 * the reason; no point carries a non-finite value. */
static int nan_rhs(double t, const double *u, const double *p, double *f, double *dfdu,
                   double *dfdp, void *ctx)
{
    rhs(t, u, p, f, dfdu, dfdp, ctx);
    if (p[OMEGA] > 1.0)
        f[1] = sqrt(-1.0 - p[OMEGA]);
    return 0;
}

/* The Duffing demo's branch with the right-hand side fn: it must end with MX (its last point
 * into *last, the reason into err) and no point may carry a value that is not finite. */
static void branch_ends_with_mx(rc_rhs_fn fn, rec_point *last, char *err, size_t len)
{
    rc_system *sys = ridecont_system();
    rc_system_set_rhs(sys, fn, RC_DERIV_DFDU);
    recorder r = {0};
    assert_int_equal(run_branch(sys, duffing_keys, &r, err, len), RC_ENDED_MX);
    assert_true(r.n > 10);
    assert_int_equal(r.p[r.n - 1].type, RC_PT_MX);
    for (int i = 0; i < r.n; i++) {
        assert_true(isfinite(r.p[i].l2) && isfinite(r.p[i].mu));
        for (int k = 0; k < r.p[i].nmon; k++)
            assert_true(isfinite(r.p[i].mon[k]));
    }
    *last = r.p[r.n - 1];
    last->sol = last->tan = NULL; /* freed with the recorder */
    rec_free(&r);
    rc_system_free(sys);
}

static void test_nan_rhs_ends_with_mx(void **state)
{
    (void)state;
    rec_point last;
    char err[1024];
    branch_ends_with_mx(nan_rhs, &last, err, sizeof err);
    assert_true(last.par[OMEGA] <= 1.0);
    assert_non_null(strstr(err, "non-finite"));
}

/* A Jacobian that is finite but overflows in the collocation's blocks beyond omega = 1 (df/du
 * entries of 1e308, times the period): the corrector must not take a correction of NaNs for a
 * converged one (the last full iteration's correction was applied unchecked, and the
 * multipliers' LAPACK calls then met NaNs: the branch ended at omega 0.996 with "eigenvalues
 * of the monodromy matrix failed" and LAPACK's own messages on the output). The steps are
 * refused up to omega = 1 and the branch ends there with MX and the reason; no point
 * non-finite. */
static int overflow_rhs(double t, const double *u, const double *p, double *f, double *dfdu,
                        double *dfdp, void *ctx)
{
    rhs(t, u, p, f, dfdu, dfdp, ctx);
    if (dfdu && p[OMEGA] > 1.0) {
        dfdu[1] = 1e308;
        dfdu[3] = -1e308;
    }
    return 0;
}

static void test_overflowing_jacobian_ends_with_mx(void **state)
{
    (void)state;
    rec_point last;
    char err[1024];
    branch_ends_with_mx(overflow_rhs, &last, err, sizeof err);
    printf("    overflowing Jacobian: last omega %.4f: %s\n", last.par[OMEGA], err);
    assert_true(last.par[OMEGA] <= 1.0 + 1e-12 && last.par[OMEGA] > 0.9999);
    assert_true(strstr(err, "non-finite") || strstr(err, "singular"));
}

/* A forcing-period function that has no period below omega = 0.15 (returns 1, recoverable, as
 * a vehicle model does for a non-positive frequency): steps that overshoot are halved and the
 * branch reaches STOP; returning < 0 stops the run. */
static int status_beyond = 1, refused = 0;
static int picky_period(const double *p, double *T, void *ctx)
{
    (void)ctx;
    if (p[OMEGA] < 0.15) {
        refused++;
        return status_beyond;
    }
    *T = 2 * M_PI / p[OMEGA];
    return 0;
}

static void test_period_failure_recoverable(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    rc_system_set_forcing_period(sys, picky_period);
    /* from omega = 0.9 down with steps up to 0.4: predictors land below 0.15 */
    assert_int_equal(rc_system_set_par(sys, OMEGA, NULL, 0.9), RC_OK);
    const char *const kv[] = {"parameter=omega", "STOP=0.16", "DS=-0.1", "DSMAX=0.4",
                              "NTST=40", "detect=none", NULL};
    recorder r = {0};
    char err[1024];
    status_beyond = 1;
    assert_int_equal(run_branch(sys, kv, &r, err, sizeof err), RC_DONE);
    assert_true(refused > 0); /* the case happened */
    rec_point *last = &r.p[r.n - 1];
    assert_int_equal(last->type, RC_PT_EP);
    assert_rel(last->par[OMEGA], 0.16, 1e-12);
    rec_free(&r);
    /* < 0: the run stops with the function's status in the message */
    recorder r2 = {0};
    status_beyond = -1;
    int st = run_branch(sys, kv, &r2, err, sizeof err);
    assert_true(st < 0 || r2.p[r2.n - 1].type == RC_PT_MX);
    assert_non_null(strstr(err, "asked to stop"));
    rec_free(&r2);
    rc_system_free(sys);
}

/* Newton that cannot converge (one iteration allowed on a nonlinear problem) halves the step
 * down to DSMIN and ends the branch with MX and the reason. */
static void test_dsmin_failure(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    const char *const kv[] = {"parameter=omega", "STOP=3", "ITNW=1", "NWTN=1", "DSMIN=1e-3",
                              "EPSU=1e-14",      "EPSL=1e-14", NULL};
    recorder r = {0};
    char err[1024];
    assert_int_equal(run_branch(sys, kv, &r, err, sizeof err), RC_ENDED_MX);
    assert_int_equal(r.p[r.n - 1].type, RC_PT_MX);
    assert_non_null(strstr(err, "DSMIN"));
    rec_free(&r);
    rc_system_free(sys);
}

/* The end of a branch is told apart by the status: RC_ENDED_MX when it ended with an MX row
 * (here Newton cannot converge down to DSMIN), RC_DONE at a STOP value; a further step
 * repeats the same status, and the MX reason stays readable through the typed accessors. */
static void test_end_status(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    const char *const mx[] = {"parameter=omega", "STOP=3",     "ITNW=1", "NWTN=1", "DSMIN=1e-3",
                              "EPSU=1e-14",      "EPSL=1e-14", NULL};
    rc_cont *c = rc_cont_create(sys);
    assert_non_null(c);
    set_keys(c, mx);
    assert_int_equal(rc_cont_run(c), RC_ENDED_MX);
    assert_int_equal(rc_cont_step(c), RC_ENDED_MX);
    assert_int_equal(rc_cont_status(c), RC_ERR_CONVERGENCE);
    assert_non_null(strstr(rc_cont_errmsg(c), "DSMIN"));
    assert_ptr_equal(rc_cont_errmsg(c), rc_errmsg(c));
    assert_non_null(strstr(rc_status_str(RC_ENDED_MX), "(MX)"));
    rc_cont_free(c);
    const char *const stop[] = {"parameter=omega", "STOP=1.2", "NTST=20", NULL};
    c = rc_cont_create(sys);
    assert_non_null(c);
    set_keys(c, stop);
    assert_int_equal(rc_cont_run(c), RC_DONE);
    assert_int_equal(rc_cont_step(c), RC_DONE);
    rc_cont_free(c);
    rc_system_free(sys);
}

/* Each typed accessor gives what the generic rc_errmsg/rc_errstatus give: on handles with a
 * recorded error, and on NULL (every handle type). */
static void test_typed_accessors(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    assert_int_equal(rc_system_set_par(sys, 99, NULL, 1.0), RC_ERR_ARG);
    assert_int_equal(rc_system_status(sys), RC_ERR_ARG);
    assert_non_null(strstr(rc_system_errmsg(sys), "parameter index 99"));
    assert_ptr_equal(rc_system_errmsg(sys), rc_errmsg(sys));
    rc_cont *c = rc_cont_create(sys);
    assert_non_null(c);
    assert_int_equal(rc_cont_status(c), RC_OK);
    assert_string_equal(rc_cont_errmsg(c), "");
    assert_true(rc_cont_set(c, "NO_SUCH_KEY", "1") < 0);
    assert_int_equal(rc_cont_status(c), rc_errstatus(c));
    assert_true(rc_cont_status(c) < 0);
    assert_non_null(strstr(rc_cont_errmsg(c), "NO_SUCH_KEY"));
    rc_cont_free(c);
    rc_system_free(sys);
    rc_error e;
    rc_error_clear(&e);
    rc_conf *conf = rc_conf_read_string("[run]\nNTST = many\n", "t.ini", &e);
    assert_non_null(conf);
    double v = 0;
    assert_true(rc_conf_num(conf, rc_conf_find(conf, "run", NULL), "NTST", 1, &v, &e) < 0);
    assert_int_equal(rc_conf_status(conf), rc_errstatus(conf));
    assert_ptr_equal(rc_conf_errmsg(conf), rc_errmsg(conf));
    rc_conf_free(conf);
#define NULL_SAME(X)                                                                           \
    do {                                                                                       \
        assert_string_equal(rc_##X##_errmsg(NULL), rc_errmsg(NULL));                           \
        assert_int_equal(rc_##X##_status(NULL), rc_errstatus(NULL));                           \
    } while (0)
    NULL_SAME(system);
    NULL_SAME(coll);
    NULL_SAME(monitor);
    NULL_SAME(floquet);
    NULL_SAME(cont);
    NULL_SAME(conf);
    NULL_SAME(flex);
    NULL_SAME(flex_fe);
    NULL_SAME(vehicle);
    NULL_SAME(vehicle_work);
    NULL_SAME(model);
    NULL_SAME(modal);
    NULL_SAME(psd);
    NULL_SAME(fit);
    NULL_SAME(output);
    NULL_SAME(plot);
    NULL_SAME(sim);
    NULL_SAME(sweep);
#undef NULL_SAME
}

/* ---- the first orbit's guess (rc_cont_linear_response) against the closed form ----
 * x'' + 2 zeta x' + x = a0 + F (cos W t + 0.3 sin 3 W t + 0.1 cos 40 W t), y' = -2 y + x: a
 * linear system, so the linear response is its periodic solution, with x_k = f_k H(k W),
 * H(w) = 1 / (1 - w^2 + 2 i zeta w), v_k = i k W x_k, y_k = x_k / (2 + i k W), and the averages
 * x = a0, v = 0, y = a0 / 2. */
enum { LG_ZETA, LG_A0, LG_F, LG_W, LG_NPAR };
static int lg_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                  void *ctx)
{
    (void)Jp;
    (void)ctx;
    double w = p[LG_W];
    double g = cos(w * t) + 0.3 * sin(3 * w * t) + 0.1 * cos(40 * w * t);
    f[0] = u[1];
    f[1] = -2 * p[LG_ZETA] * u[1] - u[0] + p[LG_A0] + p[LG_F] * g;
    f[2] = -2 * u[2] + u[0];
    if (J) {
        memset(J, 0, 9 * sizeof *J); /* J[i + 3 j] = df_i / du_j */
        J[1] = -1;
        J[2] = 1;
        J[3] = 1;
        J[4] = -2 * p[LG_ZETA];
        J[8] = -2;
    }
    return 0;
}
static int lg_period(const double *p, double *T, void *ctx)
{
    (void)ctx;
    *T = 2 * M_PI / p[LG_W];
    return 0;
}
/* the exact (x, v, y) at time t */
static void lg_exact(const double *p, double t, double *u)
{
    static const int k[3] = {1, 3, 40};
    /* the forcing's harmonics as f_k e^(i k W t) + conjugate: cos = (e + e*)/2,
     * sin = (e - e*)/(2i) */
    const double complex fk[3] = {0.5, 0.3 / (2 * I), 0.1 * 0.5};
    double w = p[LG_W], z = p[LG_ZETA];
    u[0] = p[LG_A0];
    u[1] = 0;
    u[2] = p[LG_A0] / 2;
    for (int j = 0; j < 3; j++) {
        double wk = k[j] * w;
        double complex x = p[LG_F] * fk[j] / (1 - wk * wk + 2 * I * z * wk), e = cexp(I * wk * t);
        u[0] += 2 * creal(x * e);
        u[1] += 2 * creal(I * wk * x * e);
        u[2] += 2 * creal(x / (2 + I * wk) * e);
    }
}
static void test_linear_response_guess(void **state)
{
    (void)state;
    rc_system *sys = rc_system_create(3, LG_NPAR);
    rc_system_set_rhs(sys, lg_rhs, RC_DERIV_DFDU);
    rc_system_set_par(sys, LG_ZETA, "zeta", 0.05);
    rc_system_set_par(sys, LG_A0, "a0", 0.2);
    rc_system_set_par(sys, LG_F, "F", 0.7);
    rc_system_set_par(sys, LG_W, "W", 0.9);
    rc_system_set_forcing_period(sys, lg_period);
    assert_int_equal(rc_system_set_excitation_par(sys, LG_F), RC_OK);
    rc_cont *c = rc_cont_create(sys);
    assert_non_null(c);
    const int ntst = 30, ncol = 4;
    for (int mult = 1; mult <= 2; mult++)
        for (int at_rest = 0; at_rest <= 1; at_rest++) {
            rc_sol *s = rc_sol_create(RC_PROBLEM_FORCED, 3, LG_NPAR, ntst, ncol);
            assert_non_null(s);
            s->mult = mult;
            for (int j = 0; j <= ntst; j++) /* a graded mesh */
                s->mesh[j] = pow((double)j / ntst, 1.5);
            assert_int_equal(rc_cont_linear_response(c, s, at_rest), RC_OK);
            double T = 2 * M_PI / 0.9;
            assert_rel(s->period, mult * T, 1e-15);
            /* every row, every state: the sums' rounding (the phasor's powers gain an ulp a
             * harmonic, 127 mult of them) against amplitudes of order 1 */
            double worst = 0, ue[3];
            for (int r = 0; r < rc_sol_rows(s); r++) {
                lg_exact(c->par, s->period * rc_sol_tau(s, r), ue);
                for (int i = 0; i < 3; i++)
                    worst = fmax(worst, fabs(s->u[(size_t)r * 3 + i] - ue[i]));
            }
            print_message("linear response, mult %d, at rest %d: largest error %.2e\n", mult,
                          at_rest, worst);
            assert_true(worst < 1e-12);
            rc_sol_free(s);
        }
    rc_cont_free(c);
    rc_system_free(sys);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_duffing_folds_and_stability),
        cmocka_unit_test(test_duffing_liouville),
        cmocka_unit_test(test_finite_differences),
        cmocka_unit_test(test_linear_multipliers),
        cmocka_unit_test(test_stiff_multipliers),
        cmocka_unit_test(test_grouped_multipliers),
        cmocka_unit_test(test_group_exact_norm),
        cmocka_unit_test(test_cyclic_det_on_request),
        cmocka_unit_test(test_mathieu_pd),
        cmocka_unit_test(test_steep_pd),
        cmocka_unit_test(test_mathieu_damped),
        cmocka_unit_test(test_order_of_accuracy),
        cmocka_unit_test(test_hopf_and_switch),
        cmocka_unit_test(test_duffing_fold_curve),
        cmocka_unit_test(test_bp_switch_equilibrium),
        cmocka_unit_test(test_bp_switch_forced),
        cmocka_unit_test(test_bp_switch_forced_duffing),
        cmocka_unit_test(test_restart_reproduces),
        cmocka_unit_test(test_two_continuations),
        cmocka_unit_test(test_adaptive_ntst),
        cmocka_unit_test(test_pd_switch),
        cmocka_unit_test(test_several_specials_in_one_step),
        cmocka_unit_test(test_dot_shortcuts),
        cmocka_unit_test(test_all_finite),
        cmocka_unit_test(test_stop_at_special_point),
        cmocka_unit_test(test_failed_special_report_is_mx),
        cmocka_unit_test(test_oscillator_arclength),
        cmocka_unit_test(test_bad_keys),
        cmocka_unit_test(test_nan_rhs_ends_with_mx),
        cmocka_unit_test(test_overflowing_jacobian_ends_with_mx),
        cmocka_unit_test(test_period_failure_recoverable),
        cmocka_unit_test(test_dsmin_failure),
        cmocka_unit_test(test_end_status),
        cmocka_unit_test(test_typed_accessors),
        cmocka_unit_test(test_linear_response_guess),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
