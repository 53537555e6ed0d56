/* Time integration (sim over CVODE) against closed forms and against collocation: a forced
 * linear oscillator (steady state, transient, monodromy exp(A T)), a stiff linear system, and
 * the three coexisting orbits of the forced Duffing oscillator at omega = 1.5 from a
 * continuation run (the stable ones reproduced and attracting, the unstable one drifting away
 * at the rate of its multiplier). Tolerances are stated next to each assertion. */
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "test_util.h"

#include "sim/sim.h"
#include "systems.h"
#include "../demos/duffing/duffing.c"

/* ---- closed forms of x'' + 2 z wn x' + wn^2 x = cos(W t) ---- */
typedef struct linsol {
    double z, wn, W, A, B; /* steady state x = A cos(W t) + B sin(W t) */
} linsol;

static linsol lin_closed(double z, double wn, double W)
{
    linsol s = {z, wn, W, 0, 0};
    double a = wn * wn - W * W, b = 2 * z * wn * W, D = a * a + b * b;
    s.A = a / D;
    s.B = b / D;
    return s;
}

static void lin_steady(const linsol *s, double t, double *u)
{
    u[0] = s->A * cos(s->W * t) + s->B * sin(s->W * t);
    u[1] = s->W * (-s->A * sin(s->W * t) + s->B * cos(s->W * t));
}

/* The full solution from u(t0) = u0: steady state plus the damped homogeneous part. */
static void lin_full(const linsol *s, double t0, const double *u0, double t, double *u)
{
    double us0[2], us[2];
    lin_steady(s, t0, us0);
    lin_steady(s, t, us);
    double sg = s->z * s->wn, wd = s->wn * sqrt(1 - s->z * s->z);
    double c1 = u0[0] - us0[0], c2 = (u0[1] - us0[1] + sg * c1) / wd, tt = t - t0;
    double e = exp(-sg * tt), c = cos(wd * tt), sn = sin(wd * tt);
    u[0] = us[0] + e * (c1 * c + c2 * sn);
    u[1] = us[1] + e * (-sg * (c1 * c + c2 * sn) + wd * (-c1 * sn + c2 * c));
}

/* value <= bound, printing both when not (and always with RIDECONT_TEST_VERBOSE set, to
 * see the measured values) */
#define assert_le(value, bound) assert_le_((value), (bound), #value, __FILE__, __LINE__)
static void assert_le_(double v, double bound, const char *what, const char *file, int line)
{
    if (getenv("RIDECONT_TEST_VERBOSE"))
        print_message("%s:%d: %s = %.3g (bound %.3g)\n", file, line, what, v, bound);
    if (!(v <= bound)) {
        print_error("%s = %.6g, above the bound %.3g\n", what, v, bound);
        _fail(file, line);
    }
}

/* assert_rel that also shows the measured value with RIDECONT_TEST_VERBOSE */
#define assert_relv(a, b, tol)                                                                     \
    do {                                                                                           \
        double a_ = (a), b_ = (b);                                                                 \
        if (getenv("RIDECONT_TEST_VERBOSE"))                                                       \
            print_message("%s:%d: %s = %.10g, expected %.10g (rel. %.2g, tol %.2g)\n", __FILE__,   \
                          __LINE__, #a, a_, b_, fabs(a_ - b_) / fabs(b_), tol);                    \
        assert_rel(a_, b_, tol);                                                                   \
    } while (0)

static double dist_inf(const double *a, const double *b, int n)
{
    double d = 0;
    for (int i = 0; i < n; i++)
        d = fmax(d, fabs(a[i] - b[i]));
    return d;
}

/* The linear test system with a counter of Jacobian requests (to see that CVODE's Newton
 * matrix comes from the system) and optionally without an analytic Jacobian. */
typedef struct count_ctx {
    long jac_calls;
} count_ctx;

static int lin_rhs_counting(double t, const double *u, const double *p, double *f, double *J,
                            double *Jp, void *ctx)
{
    count_ctx *c = ctx;
    if (J)
        c->jac_calls++;
    return lin_rhs(t, u, p, f, J, Jp, NULL);
}

static int lin_rhs_nojac(double t, const double *u, const double *p, double *f, double *J,
                         double *Jp, void *ctx)
{
    (void)J;
    (void)Jp;
    return lin_rhs(t, u, p, f, NULL, NULL, ctx);
}

static const double LZ = 0.07, LWN = 1.3, LW = 0.9; /* not round, off resonance */

static void test_linear_closed_form(void **state)
{
    (void)state;
    rc_system *sys = sys_linear(LZ, LWN, LW);
    count_ctx cnt = {0};
    rc_system_set_rhs(sys, lin_rhs_counting, RC_DERIV_DFDU);
    rc_system_set_context(sys, &cnt, NULL);
    rc_sim *s = rc_sim_create(sys);
    assert_non_null(s);
    assert_int_equal(rc_sim_set_tolerances(s, 1e-11, 1e-13), RC_OK);
    linsol L = lin_closed(LZ, LWN, LW);
    double p[3] = {LZ, LWN, LW}, T = 2 * M_PI / LW;

    /* (a) from the exact steady state at t0 = 0.37 over 3.5 periods: still on it. BDF's global
     * error at rtol 1e-11 over ~25 time units is 100 to 1000 times rtol (measured 4e-10):
     * 1e-8 absolute (|u| ~ 1.3) */
    double t0 = 0.37, u0[2], u1[2], ue[2];
    lin_steady(&L, t0, u0);
    assert_int_equal(rc_sim_integrate(s, p, t0, u0, t0 + 3.5 * T, u1), RC_OK);
    lin_steady(&L, t0 + 3.5 * T, ue);
    assert_le(dist_inf(u1, ue, 2), 1e-8);
    long steps, nrhs, njac;
    rc_sim_get_stats(s, &steps, &nrhs, &njac);
    assert_true(steps > 0 && nrhs >= steps && njac > 0);
    /* CVODE's Newton matrix came from the system's analytic df/du */
    assert_true(cnt.jac_calls == njac);

    /* (b) backwards: from u1 at t0 + 3.5 T back to t0 (the oscillator is damped, so backwards
     * it is mildly unstable: growth exp(z wn 3.5 T) = 9.3, measured 1.2e-8): 1e-7 absolute */
    double ub[2];
    assert_int_equal(rc_sim_integrate(s, p, t0 + 3.5 * T, u1, t0, ub), RC_OK);
    assert_le(dist_inf(ub, u0, 2), 1e-7);

    /* (c) a transient sampled at 41 times from an arbitrary state, against the full closed
     * form: the interpolant is as accurate as the steps, 1e-8 absolute as in (a) */
    double us[2] = {0.8317, -0.4472}, ts[41], U[82];
    for (int i = 0; i < 41; i++)
        ts[i] = t0 + 0.61 * i; /* ts[0] == t0: the initial state itself */
    assert_int_equal(rc_sim_sample(s, p, t0, us, 41, ts, U), RC_OK);
    double worst = 0;
    for (int i = 0; i < 41; i++) {
        lin_full(&L, t0, us, ts[i], ue);
        worst = fmax(worst, dist_inf(U + 2 * i, ue, 2));
    }
    assert_le(worst, 1e-8);
    assert_true(U[0] == us[0] && U[1] == us[1]);

    /* (d) steady state from rest: the multipliers have modulus exp(-z wn T) = 0.530, so from
     * |u| ~ 1 a period-to-period difference of 1e-10 (above the ~1e-11 integration error of
     * one period, which bounds the reachable difference) takes about
     * ln(1e-10)/ln(0.530) = 36 periods; the distance left is 0.53/(1-0.53) = 1.1 times the
     * last difference, plus the integration error (4e-10 in (a); measured 6e-10): 2e-9
     * absolute */
    assert_int_equal(rc_sim_set_steady_tolerance(s, 1e-10, 200), RC_OK);
    double zero[2] = {0, 0}, uss[2];
    assert_int_equal(rc_sim_steady_state(s, p, 1, t0, zero, uss), RC_OK);
    lin_steady(&L, t0, ue);
    assert_le(dist_inf(uss, ue, 2), 2e-9);
    int k = rc_sim_get_periods(s);
    assert_true(k >= 28 && k <= 45);
    assert_true(rc_sim_get_defect(s) <= 1e-10);

    /* (e) monodromy exp(A T) = e^{-sg T} [c + sg/wd s, s/wd; -wn^2 s/wd, c - sg/wd s] with
     * c = cos(wd T), s = sin(wd T): central differences at rtol 1e-11 are good to ~rtol^(2/3)
     * = 5e-8; 2e-7 absolute (entries are O(1)) */
    double M[4], sg = LZ * LWN, wd = LWN * sqrt(1 - LZ * LZ), e = exp(-sg * T);
    double c = cos(wd * T), sn = sin(wd * T);
    double Me[4] = {e * (c + sg / wd * sn), e * (-LWN * LWN * sn / wd), e * (sn / wd),
                    e * (c - sg / wd * sn)};
    assert_int_equal(rc_sim_monodromy(s, p, t0, uss, T, M), RC_OK);
    for (int i = 0; i < 4; i++)
        assert_le(fabs(M[i] - Me[i]), 2e-7);
    rc_sim_free(s);
    rc_system_free(sys);
}

/* The same integration with df/du from central differences (the system gives none): the same
 * trajectory to within the integration error (1e-8 absolute over 3.5 periods, as above). */
static void test_finite_difference_jacobian(void **state)
{
    (void)state;
    rc_system *sys = sys_linear(LZ, LWN, LW);
    rc_system_set_rhs(sys, lin_rhs_nojac, 0);
    rc_sim *s = rc_sim_create(sys);
    assert_int_equal(rc_sim_set_tolerances(s, 1e-11, 1e-13), RC_OK);
    linsol L = lin_closed(LZ, LWN, LW);
    double p[3] = {LZ, LWN, LW}, T = 2 * M_PI / LW, u0[2] = {0.8317, -0.4472}, u1[2], ue[2];
    assert_int_equal(rc_sim_integrate(s, p, 0.0, u0, 3.5 * T, u1), RC_OK);
    lin_full(&L, 0.0, u0, 3.5 * T, ue);
    assert_le(dist_inf(u1, ue, 2), 1e-8);
    rc_sim_free(s);
    rc_system_free(sys);
}

/* A stiff six-state linear system (modes with Re(lambda) T = -0.31, -29, -60, multipliers
 * down to 1e-26): the steady state by BDF integration equals the collocation orbit's initial
 * state. */
static void test_stiff_against_collocation(void **state)
{
    (void)state;
    static stiff_ctx ctx;
    const double zeta[3] = {0.05, 0.5766, 0.2387}, wn[3] = {1.0, 8.0, 40.0};
    rc_system *sys = sys_stiff(&ctx, zeta, wn);
    const char *const kv[] = {"NMX=0", "NTST=200", "NCOL=4", NULL};
    recorder r = {0};
    r.keep_sols = 2;
    assert_int_equal(run_branch(sys, kv, &r, NULL, 0), RC_DONE);
    assert_non_null(r.p[0].sol);
    double orbit[6], u[6], zero[6] = {0};
    rc_sol_eval(r.p[0].sol, 0.0, orbit, NULL);
    rc_sim *s = rc_sim_create(sys);
    assert_int_equal(rc_sim_set_tolerances(s, 1e-12, 1e-14), RC_OK);
    /* |u| ~ 10 here. The slowest multiplier exp(-0.314) = 0.73 leaves a distance of ~2.7
     * times the last difference 1e-10 * 10; one period's integration error at rtol 1e-12 is
     * 1.4e-9; the collocation orbit (NTST 200, NCOL 4) agrees with NTST 400 to 6e-14.
     * Measured 7e-9: 3e-8 absolute (3e-9 relative) */
    assert_int_equal(rc_sim_set_steady_tolerance(s, 1e-10, 500), RC_OK);
    assert_int_equal(rc_sim_steady_state(s, r.p[0].par, 1, 0.0, zero, u), RC_OK);
    assert_le(dist_inf(u, orbit, 6), 3e-8);
    /* ln(1e-10 / 10) / ln(0.73) = 73 periods (measured 69): between 50 and 100 */
    assert_true(rc_sim_get_periods(s) >= 50 && rc_sim_get_periods(s) <= 100);
    rc_sim_free(s);
    rec_free(&r);
    rc_system_free(sys);
}

/* ---- the forced Duffing oscillator at omega = 1.5 ---- */
static const char *const duffing_keys[] = {"parameter=omega", "STOP=0.2,3", "UZR=1.5", "NTST=40",
                                           "NCOL=4",          "DSMAX=0.02", NULL};

/* Largest multiplier modulus and determinant of a 2 x 2 matrix. */
static double max_mult(const double *M, double *det)
{
    double tr = M[0] + M[3], d = M[0] * M[3] - M[1] * M[2], disc = tr * tr / 4 - d;
    *det = d;
    if (disc < 0)
        return sqrt(d);
    return fmax(fabs(tr / 2 + sqrt(disc)), fabs(tr / 2 - sqrt(disc)));
}

static void test_duffing_orbits(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(sys, duffing_keys, &r, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&r, RC_PT_UZ), 3);
    rec_point *orb[3];
    for (int k = 0; k < 3; k++) {
        orb[k] = rec_find(&r, RC_PT_UZ, k);
        assert_non_null(orb[k]->sol);
        assert_relv(orb[k]->par[OMEGA], 1.5, 1e-12);
    }
    /* branch order: upper (stable), middle (unstable), lower (stable) */
    assert_int_equal(orb[0]->stable, 1);
    assert_int_equal(orb[1]->stable, 0);
    assert_int_equal(orb[2]->stable, 1);

    rc_sim *s = rc_sim_create(sys);
    assert_int_equal(rc_sim_set_tolerances(s, 1e-12, 1e-14), RC_OK);
    const double T = 2 * M_PI / 1.5;
    const int stable_idx[2] = {0, 2};
    double u0[2], u[2], U[2 * 8], ts[8];
    for (int q = 0; q < 2; q++) {
        rec_point *o = orb[stable_idx[q]];
        const double *p = o->sol->par;
        assert_relv(o->sol->period, T, 1e-14);
        rc_sol_eval(o->sol, 0.0, u0, NULL);
        /* the orbit over one period, sampled at 8 phases, equals the collocation polynomials:
         * between mesh points their error is O(h^(NCOL+1)), at NTST 40, NCOL 4 measured 3.5e-8
         * (the integration error at rtol 1e-12 is below 1e-10): 2e-7 absolute (|u| ~ 1.5) */
        for (int i = 0; i < 8; i++)
            ts[i] = T * (i + 1) / 8.0;
        assert_int_equal(rc_sim_sample(s, p, 0.0, u0, 8, ts, U), RC_OK);
        for (int i = 0; i < 8; i++) {
            double uc[2];
            rc_sol_eval(o->sol, (i + 1) / 8.0, uc, NULL);
            assert_le(dist_inf(U + 2 * i, uc, 2), 2e-7);
        }
        /* after 1 and 10 periods the state returns to the initial one (stable: errors do not
         * grow; the mesh point u(0) is superconvergent, O(h^(2 NCOL))): 1e-8 absolute */
        assert_int_equal(rc_sim_integrate(s, p, 0.0, u0, T, u), RC_OK);
        assert_le(dist_inf(u, u0, 2), 1e-8);
        assert_int_equal(rc_sim_integrate(s, p, 0.0, u0, 10 * T, u), RC_OK);
        assert_le(dist_inf(u, u0, 2), 1e-8);
        /* attracting: from a perturbed state the steady state is this orbit again. The
         * multipliers have modulus 0.811 (coll. MU), so the distance left is ~4.3 times the
         * last difference 1e-10: 1e-8 absolute */
        double up[2] = {u0[0] + 0.05, u0[1] - 0.05};
        assert_int_equal(rc_sim_set_steady_tolerance(s, 1e-10, 2000), RC_OK);
        assert_int_equal(rc_sim_steady_state(s, p, 1, 0.0, up, u), RC_OK);
        assert_le(dist_inf(u, u0, 2), 1e-8);
        /* ln(1e-10 / 0.05) / ln(0.811) = 96 periods: between 60 and 150 */
        assert_true(rc_sim_get_periods(s) >= 60 && rc_sim_get_periods(s) <= 150);
        /* multipliers by differences of the period map, independently of the collocation
         * Floquet computation: |mu| to 1e-6 relative (rtol^(2/3) = 1e-8 in the differences),
         * det to Liouville's exp(-2 zeta T) to 1e-6 */
        double M[4], det;
        assert_int_equal(rc_sim_monodromy(s, p, 0.0, u0, T, M), RC_OK);
        assert_relv(max_mult(M, &det), o->mu, 1e-6);
        assert_relv(det, exp(-2 * 0.05 * T), 1e-6);
    }

    /* the unstable middle orbit: integrated from the collocation state it stays close for a
     * few periods (its 1e-11 error grows by |mu| = 2.14 per period) and then drifts away */
    rec_point *m = orb[1];
    const double *p = m->sol->par;
    rc_sol_eval(m->sol, 0.0, u0, NULL);
    assert_int_equal(rc_sim_integrate(s, p, 0.0, u0, 3 * T, u), RC_OK);
    assert_le(dist_inf(u, u0, 2), 1e-8);
    /* growth per period of the deviation along one trajectory (samples at k T), once the
     * unstable mode dominates (the stable one, multiplier 0.307, has decayed relative to it by
     * (0.307/2.14)^k): at periods 17..21 the deviation is 2e-6..5e-5, far above the ~1e-11
     * integration error per period (which perturbs the ratio by < 1e-5) and far below the
     * nonlinear scale (< 2e-5): the unstable multiplier of the collocation run to 1e-4 */
    double tk[40], Uk[80];
    for (int k = 0; k < 40; k++)
        tk[k] = (k + 1) * T;
    assert_int_equal(rc_sim_sample(s, p, 0.0, u0, 40, tk, Uk), RC_OK);
    for (int k = 17; k <= 21; k++) {
        double d1 = dist_inf(Uk + 2 * (k - 1), u0, 2), d0 = dist_inf(Uk + 2 * (k - 2), u0, 2);
        assert_relv(d1 / d0, m->mu, 1e-4);
    }
    /* after 40 periods it has left the orbit (by more than 0.1) ... */
    memcpy(u, Uk + 2 * 39, sizeof u);
    assert_true(dist_inf(u, u0, 2) > 0.1);
    /* ... for one of the stable orbits: the steady state from there is the upper or the
     * lower orbit (1e-8 absolute, as above) */
    double uss[2], up0[2], lo0[2];
    assert_int_equal(rc_sim_steady_state(s, p, 1, 40 * T, u, uss), RC_OK);
    rc_sol_eval(orb[0]->sol, 0.0, up0, NULL);
    rc_sol_eval(orb[2]->sol, 0.0, lo0, NULL);
    assert_le(fmin(dist_inf(uss, up0, 2), dist_inf(uss, lo0, 2)), 1e-8);
    /* its instability independently: the period-map Jacobian has a real multiplier
     * 2.1405 > 1 (collocation MU to 1e-6 relative; reference duffing.json 2.1405 to 5 digits)
     * and det = exp(-2 zeta T) (1e-6) */
    double M[4], det;
    assert_int_equal(rc_sim_monodromy(s, p, 0.0, u0, T, M), RC_OK);
    double mu = max_mult(M, &det);
    assert_true(mu > 1);
    assert_relv(mu, m->mu, 1e-6);
    assert_relv(mu, 2.1405, 5e-5);
    assert_relv(det, exp(-2 * 0.05 * T), 1e-6);
    rc_sim_free(s);
    rec_free(&r);
    rc_system_free(sys);
}

/* ---- error paths: each recorded on the handle, nothing printed ---- */
static int fail_after_one(double t, const double *u, const double *p, double *f, double *J,
                          double *Jp, void *ctx)
{
    if (t > 1.0)
        return -3; /* abort */
    return lin_rhs(t, u, p, f, J, Jp, ctx);
}

static int nan_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                   void *ctx)
{
    int st = lin_rhs(t, u, p, f, J, Jp, ctx);
    f[1] = NAN;
    return st;
}

/* While stderr is redirected, failures are recorded (cmocka would print into the file) and
 * reported after it is restored. */
typedef struct checks {
    int failed_line;
    char what[256];
} checks;
#define CHECK(cond)                                                                                \
    do {                                                                                           \
        if (!(cond) && !ck.failed_line) {                                                          \
            ck.failed_line = __LINE__;                                                             \
            snprintf(ck.what, sizeof ck.what, "%s (message: %s)", #cond, s ? rc_errmsg(s) : "");   \
        }                                                                                          \
    } while (0)

static void test_errors(void **state)
{
    (void)state;
    checks ck = {0, ""};
    rc_sim *s = NULL;
    /* everything CVODE would print goes to our handler: stderr must stay empty */
    char path[256];
    test_tmp_template(path, sizeof path, "ridecont-test-sim");
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    fflush(stderr);
    int saved = dup(2);
    dup2(fd, 2);

    rc_system *sys = sys_linear(LZ, LWN, LW);
    s = rc_sim_create(sys);
    double p[3] = {LZ, LWN, LW}, u0[2] = {1, 0}, u[2];
    CHECK((rc_sim_set_tolerances(s, 0, 1e-10)) == RC_ERR_ARG);
    CHECK(strstr(rc_errmsg(s), "rtol"));
    CHECK((rc_sim_set_tolerances(s, 1e-8, -1)) == RC_ERR_ARG);
    CHECK((rc_sim_set_max_steps(s, 0)) == RC_ERR_ARG);
    CHECK((rc_sim_set_max_step_size(s, -1)) == RC_ERR_ARG);
    CHECK((rc_sim_set_steady_tolerance(s, 0, 10)) == RC_ERR_ARG);
    CHECK((rc_sim_set_steady_tolerance(s, 1e-8, 0)) == RC_ERR_ARG);
    /* non-finite input */
    double bad[2] = {NAN, 0};
    CHECK((rc_sim_integrate(s, p, 0, bad, 1, u)) == RC_ERR_ARG);
    /* too much work: 10 steps cannot cover 100 time units at the default rtol 1e-10 */
    CHECK((rc_sim_set_max_steps(s, 10)) == RC_OK);
    CHECK((rc_sim_integrate(s, p, 0, u0, 100, u)) == RC_ERR_CONVERGENCE);
    CHECK(strstr(rc_errmsg(s), "more than 10 steps"));
    CHECK((rc_sim_set_max_steps(s, RC_SIM_MAX_STEPS_DEFAULT)) == RC_OK);
    /* the handle is usable again after a failure */
    CHECK((rc_sim_integrate(s, p, 0, u0, 1, u)) == RC_OK);
    CHECK(!strcmp(rc_errmsg(s), ""));
    /* limiting the step size costs steps: hmax 0.01 over 1 time unit needs >= 100 */
    long steps;
    CHECK((rc_sim_set_max_step_size(s, 0.01)) == RC_OK);
    CHECK((rc_sim_integrate(s, p, 0, u0, 1, u)) == RC_OK);
    rc_sim_get_stats(s, &steps, NULL, NULL);
    CHECK(steps >= 100);
    CHECK((rc_sim_set_max_step_size(s, 0)) == RC_OK);
    /* sample times out of order */
    double ts[3] = {0.5, 0.2, 1.0}, U[6];
    CHECK((rc_sim_sample(s, p, 0, u0, 3, ts, U)) == RC_ERR_ARG);
    CHECK(strstr(rc_errmsg(s), "out of order"));
    /* steady state: no convergence within 3 periods (multiplier 0.53 per period) */
    CHECK((rc_sim_set_steady_tolerance(s, 1e-10, 3)) == RC_OK);
    CHECK((rc_sim_steady_state(s, p, 1, 0, u0, u)) == RC_ERR_CONVERGENCE);
    CHECK((rc_sim_get_periods(s)) == 3);
    CHECK(rc_sim_get_defect(s) > 1e-10 && isfinite(rc_sim_get_defect(s)));
    CHECK(strstr(rc_errmsg(s), "after 3 periods"));
    CHECK(isfinite(u[0]) && isfinite(u[1]));
    CHECK((rc_sim_steady_state(s, p, 0, 0, u0, u)) == RC_ERR_ARG);
    /* monodromy over a non-positive time */
    double M[4];
    CHECK((rc_sim_monodromy(s, p, 0, u0, 0, M)) == RC_ERR_ARG);
    rc_sim_free(s);
    s = NULL;

    /* the callback aborts: its status and message come back */
    rc_system_set_rhs(sys, fail_after_one, RC_DERIV_DFDU);
    s = rc_sim_create(sys);
    int st = rc_sim_integrate(s, p, 0, u0, 5, u);
    CHECK(st < 0);
    CHECK(strstr(rc_errmsg(s), "time integration stopped"));
    rc_sim_free(s);
    s = NULL;
    /* a non-finite right-hand side at the initial state: a recoverable failure for CVODE,
     * which cannot take a first step */
    rc_system_set_rhs(sys, nan_rhs, RC_DERIV_DFDU);
    s = rc_sim_create(sys);
    CHECK((rc_sim_integrate(s, p, 0, u0, 5, u)) == RC_ERR_NAN);
    CHECK(strstr(rc_errmsg(s), "non-finite"));
    rc_sim_free(s);
    s = NULL;
    rc_system_free(sys);

    /* steady state of an autonomous system */
    rc_system *br = sys_brusselator(1.0, 1.5);
    s = rc_sim_create(br);
    double pb[2] = {1.0, 1.5}, ub0[2] = {1.0, 1.5};
    CHECK((rc_sim_steady_state(s, pb, 1, 0, ub0, u)) == RC_ERR_ARG);
    CHECK(strstr(rc_errmsg(s), "forced"));
    rc_sim_free(s);
    s = NULL;
    rc_system_free(br);
    rc_sim_free(NULL);
    CHECK(!rc_sim_create(NULL));

    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    struct stat stt;
    assert_int_equal(fstat(fd, &stt), 0);
    char printed[256] = "";
    ssize_t got = pread(fd, printed, sizeof printed - 1, 0);
    printed[got > 0 ? got : 0] = '\0';
    close(fd);
    unlink(path);
    if (ck.failed_line) {
        print_error("line %d: %s\n", ck.failed_line, ck.what);
        fail();
    }
    if (stt.st_size) {
        print_error("the library printed to stderr: %s\n", printed);
        fail();
    }
}

/* The default tolerances fit together: the steady-state test (1e-7) lies above the
 * period-to-period integration noise at rtol 1e-10, so a steady state is reached. */
static void test_defaults(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    rc_sim *s = rc_sim_create(sys);
    double p[NPAR], u[2], u0[2] = {1.0, 0.0};
    rc_system_get_pars(sys, p);
    p[OMEGA] = 1.5;
    assert_int_equal(rc_sim_steady_state(s, p, 1, 0.0, u0, u), RC_OK);
    assert_true(rc_sim_get_defect(s) <= RC_SIM_STEADY_TOL_DEFAULT);
    /* one more period returns to it: |mu| = 0.811 leaves ~4.3 x 1e-7 of transient: 1e-6 */
    double u1[2];
    assert_int_equal(rc_sim_integrate(s, p, 0.0, u, 2 * M_PI / 1.5, u1), RC_OK);
    assert_le(dist_inf(u, u1, 2), 1e-6);
    rc_sim_free(s);
    rc_system_free(sys);
}

/* Two handles interleaved give what each gives alone (no shared state). */
static void test_independent_handles(void **state)
{
    (void)state;
    rc_system *sys = sys_linear(LZ, LWN, LW);
    rc_sim *a = rc_sim_create(sys), *b = rc_sim_create(sys);
    assert_int_equal(rc_sim_set_tolerances(b, 1e-6, 1e-8), RC_OK);
    double p[3] = {LZ, LWN, LW}, u0[2] = {0.3, 0.1}, ua1[2], ua2[2], ub1[2], ub2[2];
    assert_int_equal(rc_sim_integrate(a, p, 0, u0, 7.7, ua1), RC_OK);
    assert_int_equal(rc_sim_integrate(b, p, 0, u0, 7.7, ub1), RC_OK);
    assert_int_equal(rc_sim_integrate(a, p, 0, u0, 7.7, ua2), RC_OK);
    assert_int_equal(rc_sim_integrate(b, p, 0, u0, 7.7, ub2), RC_OK);
    /* bitwise repeatable per handle; different tolerances give different results, close to
     * the global error at rtol 1e-6 (measured 1.1e-5): 1e-4 */
    assert_true(ua1[0] == ua2[0] && ua1[1] == ua2[1]);
    assert_true(ub1[0] == ub2[0] && ub1[1] == ub2[1]);
    assert_true(ua1[0] != ub1[0]);
    assert_le(dist_inf(ua1, ub1, 2), 1e-4);
    rc_sim_free(a);
    rc_sim_free(b);
    rc_system_free(sys);
}


/* ---- constants/bus-full.ini at 30 mm: lift-off, period doubling and torus region ----
 * The continuation (demos/bus-frequency-response) finds, for the front-left road excitation of
 * 30 mm, the period-1 response unstable between the period doublings at 13.20 and 16.14 Hz, a
 * stable period-2 branch there, and the period-1 response unstable between the torus points at
 * 7.72 and 8.63 Hz. Integrated from rest, the bus settles at 14.5 Hz on a period-2 orbit equal
 * to the continuation's (its extremes below, from demos/bus-frequency-response/expected.txt),
 * and at 8.2 Hz on no periodic response of period up to 21 forcing periods. */
static rc_model *load_bus_full(rc_conf **confp)
{
    return tu_load_model("constants/bus-full.ini", NULL, 0, confp);
}

/* integrates bus-full at amp 0.03 m and frequency f from rest over np periods, then samples
 * K periods N times each into U (K N rows of n states) and the outputs into Y (K N x nout) */
static void bus_full_settle(rc_model *m, double f, int np, int K, int N, double *U, double *Y)
{
    rc_system *sys = rc_model_system(m);
    int n = rc_system_dim(sys), nout = rc_system_nout(sys);
    double p[16], u[14] = {0}, T = 1 / f;
    assert_true(n == 14 && rc_system_npar(sys) <= 16);
    rc_system_get_pars(sys, p);
    p[rc_system_find_par(sys, "amp")] = 0.03;
    p[rc_system_find_par(sys, "freq")] = f;
    assert_true(p[rc_system_find_par(sys, "liftoff")] == 1);
    rc_sim *s = rc_sim_create(sys);
    /* the contact switches within 2 mm of tyre deflection (w_stop): steps of at most T/50 */
    assert_int_equal(rc_sim_set_tolerances(s, 1e-9, 1e-11), RC_OK);
    assert_int_equal(rc_sim_set_max_step_size(s, T / 50), RC_OK);
    for (int k = 0; k < np; k++) /* period by period: at most max_steps steps per call */
        assert_int_equal(rc_sim_integrate(s, p, k * T, u, (k + 1) * T, u), RC_OK);
    double *ts = malloc(sizeof(double) * K * N);
    assert_non_null(ts);
    for (int i = 0; i < K * N; i++)
        ts[i] = np * T + T * i / N;
    assert_int_equal(rc_sim_sample(s, p, np * T, u, K * N, ts, U), RC_OK);
    rc_error err;
    for (int i = 0; i < K * N; i++)
        assert_int_equal(rc_system_eval_outputs(sys, ts[i], U + (size_t)n * i, p, Y + (size_t)nout * i, &err), 0);
    free(ts);
    rc_sim_free(s);
}

/* largest |q(t + k T) - q(t)| over the positions (the first 7 states) of the samples */
static double bus_return(const double *U, int K, int N, int k)
{
    double d = 0;
    for (int i = 0; i < (K - k) * N; i++)
        for (int j = 0; j < 7; j++)
            d = fmax(d, fabs(U[14 * (i + k * N) + j] - U[14 * i + j]));
    return d;
}

static int output_index(const rc_system *sys, const char *name)
{
    for (int i = 0; i < rc_system_nout(sys); i++)
        if (!strcmp(rc_system_output_name(sys, i), name))
            return i;
    fail_msg("no output %s", name);
    return -1;
}

static void test_bus_full_period2(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load_bus_full(&conf);
    rc_system *sys = rc_model_system(m);
    int nout = rc_system_nout(sys);
    enum { K = 10, N = 400 }; /* 14.5 Hz: 10 periods sampled 400 times each; 8.2 Hz: 30 x 100 */
    double *U = malloc(sizeof(double) * 14 * K * N), *Y = malloc(sizeof(double) * nout * K * N);
    assert_true(U && Y);
    /* 14.5 Hz: 400 periods from rest (the slowest multiplier of the period-2 orbit is 0.94 per
     * two periods: the transient has decayed far below the tolerances). Period 2: the state
     * returns after two periods (measured 6e-9 m), not after one (0.044 m) */
    bus_full_settle(m, 14.5, 400, K, N, U, Y);
    assert_le(bus_return(U, K, N, 2), 1e-6);
    assert_true(bus_return(U, K, N, 1) > 1e-2);
    /* its extremes over two periods against the continuation's period-2 orbit at 14.5 Hz
     * (UZ of demos/bus-frequency-response, NTST 90 x 2: its expected.txt's p2_14.5_* values):
     * measured within 2.5e-5 with 400 samples a period; 3e-4 */
    int it = output_index(sys, "travel_fl"), iy = output_index(sys, "tyre_fl");
    double tmax = -1e300, tmin = 1e300, ymax = -1e300, ymin = 1e300;
    for (int i = 0; i < 2 * N; i++) {
        tmax = fmax(tmax, Y[nout * i + it]);
        tmin = fmin(tmin, Y[nout * i + it]);
        ymax = fmax(ymax, Y[nout * i + iy]);
        ymin = fmin(ymin, Y[nout * i + iy]);
    }
    assert_relv(tmax, 0.015282731273, 3e-4);
    assert_relv(tmin, -0.040593644929, 3e-4);
    assert_relv(ymax, 59676.661914, 3e-4);
    assert_relv(ymin, -46166.703085, 3e-4);
    /* the tyre spring's force exceeds the static load: the wheel leaves the road in both
     * periods (it would pull on it by 34 kN with a linear tyre) */
    assert_true(ymax > 25791.5);
    /* 8.2 Hz, between the torus points, where the secondary frequency of the torus is about
     * 0.144 f = 1.2 Hz (the angle of the critical multipliers at the TR points, near the body
     * modes): after 400 periods, 30 periods sampled 100 times each. No return after 1 ... 6
     * periods (measured >= 0.05 m); after 7, 14, 21 periods a small distance that grows with
     * the number of periods (measured 5.6, 9.4, 11.9 mm; 2.5, 4.5, 6.3 mm after 2000 periods,
     * 8.3, 15, 20 mm after 6000): the phase drifts, the rotation number is near but not at 1/7,
     * the motion quasi-periodic, not a locked period-7 orbit */
    bus_full_settle(m, 8.2, 400, 30, 100, U, Y);
    double r[22];
    for (int k = 1; k <= 21; k++) {
        r[k] = bus_return(U, 30, 100, k);
        if (getenv("RIDECONT_TEST_VERBOSE"))
            print_message("8.2 Hz: return after %d periods %.3g m\n", k, r[k]);
    }
    for (int k = 1; k <= 6; k++)
        assert_true(r[k] > 1e-2);
    assert_true(r[7] > 1e-3 && r[14] > 1.2 * r[7] && r[21] > 1.1 * r[14]);
    free(U);
    free(Y);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* ---- what a response settles on: rc_sim_classify on Poincaré points with known answers ---- */

/* 66 points in the plane: P_k = (x_k, y_k) from gen(k) */
enum { NPTS = 66 };
static void classify_points(double (*gen)(int k, int j), rc_sim_class *c)
{
    double P[2 * NPTS], scale[2];
    for (int k = 0; k < NPTS; k++)
        for (int j = 0; j < 2; j++)
            P[2 * k + j] = gen(k, j);
    rc_sim_scale(2, NPTS, P, 2, scale);
    rc_error err;
    rc_error_clear(&err);
    assert_int_equal(rc_sim_classify(2, NPTS, P, 2, scale, 1e-4, c, &err), RC_OK);
}

/* a period-3 cycle of three points (ranges 2.5 and 0.7), with 1e-7 of deterministic noise */
static double gen_period3(int k, int j)
{
    static const double pts[3][2] = {{0.3, -0.2}, {2.8, 0.5}, {1.1, 0.1}};
    return pts[k % 3][j] + 1e-7 * sin(1.7 * k + j);
}
/* rotation on the unit circle by the golden mean: a torus section */
static double gen_torus(int k, int j)
{
    double a = 2 * M_PI * 0.5 * (sqrt(5.0) - 1) * k;
    return j ? sin(a) : cos(a);
}
/* a fixed point approached at the rate 0.95 per period, turning by 40 degrees */
static double gen_transient(int k, int j)
{
    double a = 0.7 * k, r = pow(0.95, k);
    return 0.4 + r * (j ? sin(a) : cos(a));
}

static void test_classify_known(void **state)
{
    (void)state;
    rc_sim_class c;
    classify_points(gen_period3, &c);
    assert_int_equal(c.kind, RC_SIM_PERIODIC);
    assert_int_equal(c.order, 3);
    /* the noise, relative to the ranges 2.5 and 0.7: d_3 <= 2e-7 / 0.7 */
    assert_le(c.dist[2], 3e-7);
    /* d_1 = max |P_{k+1} - P_k| / range = |2.8 - 0.3| / 2.5 = 1 exactly (up to the noise) */
    assert_relv(c.dist[0], 1.0, 1e-6);
    assert_le(c.dist[5], 3e-7); /* 6 = 2 x 3 */

    /* the circle: d_M = max_k |e^{i a (k+M)} - e^{i a k}| per coordinate / range 2, at most
     * |sin(pi rho M)|, reached to within 5 % over 33 points; the smallest is M = 8
     * (rho M = 4.944, sin = 0.175): far above the tolerance and not falling */
    classify_points(gen_torus, &c);
    assert_int_equal(c.kind, RC_SIM_QUASI);
    double rho = 0.5 * (sqrt(5.0) - 1);
    for (int m = 1; m <= RC_SIM_MAX_ORDER; m++) {
        double bound = fabs(sin(M_PI * rho * m)); /* ranges over 66 points: 1.99 to 2 */
        assert_true(c.dist[m - 1] <= 1.01 * bound);
        assert_true(c.dist[m - 1] >= 0.95 * bound);
    }
    assert_int_equal(c.order, 8);

    /* the spiral: nothing within 1e-4 after 66 periods (0.95^33 = 0.18 of the start), but
     * the distances of the last half are 0.95^33 = 0.18 of the first half's */
    classify_points(gen_transient, &c);
    assert_int_equal(c.kind, RC_SIM_TRANSIENT);
    assert_relv(c.dist[c.order - 1] / c.dist_first[c.order - 1], pow(0.95, 33), 0.05);
    assert_string_equal(rc_sim_class_str(RC_SIM_TRANSIENT), "still converging");
    assert_string_equal(rc_sim_class_str(RC_SIM_QUASI), "quasi-periodic or irregular");
}

/* The forced linear oscillator's Poincaré points from rest: the transient decays at
 * exp(-zeta wn T) = 0.53 per period, so after 100 periods the points are the steady state's
 * (A, W B) to the integration error: period 1, and P equal to the closed form. */
static void test_classify_linear(void **state)
{
    (void)state;
    rc_system *sys = sys_linear(LZ, LWN, LW);
    rc_sim *s = rc_sim_create(sys);
    assert_non_null(s);
    double p[3] = {LZ, LWN, LW}, T = 2 * M_PI / LW, u0[2] = {0, 0};
    enum { NK = 100 };
    double t[NK], U[2 * NK], scale[2];
    for (int k = 0; k < NK; k++)
        t[k] = (k + 1) * T;
    assert_int_equal(rc_sim_sample(s, p, 0.0, u0, NK, t, U), RC_OK);
    rc_sim_scale(2, NK, U, 2, scale);
    rc_sim_class c;
    rc_error err;
    rc_error_clear(&err);
    /* the last 40 points: 60 periods from rest, 0.53^60 = 3e-17 of the transient left */
    assert_int_equal(rc_sim_classify(2, 40, U + 2 * 60, 2, scale, 1e-4, &c, &err), RC_OK);
    assert_int_equal(c.kind, RC_SIM_PERIODIC);
    assert_int_equal(c.order, 1);
    linsol L = lin_closed(LZ, LWN, LW);
    double ue[2];
    lin_steady(&L, 0.0, ue);
    assert_le(dist_inf(U + 2 * (NK - 1), ue, 2), 1e-8);
    /* from rest: points 0..33 (periods 1-17 and 18-34), where d_1 is about 0.53^17 = 2e-5 of
     * the range, far above the integration error (1e-9) and 0.53^17 of the first half's:
     * with tolerance 1e-9 still converging */
    assert_int_equal(rc_sim_classify(2, 34, U, 2, scale, 1e-9, &c, &err), RC_OK);
    assert_int_equal(c.kind, RC_SIM_TRANSIENT);
    rc_sim_free(s);
    rc_system_free(sys);
}

static void test_classify_errors(void **state)
{
    (void)state;
    double P[2 * NPTS] = {0}, scale[2] = {1, 1};
    rc_sim_class c;
    rc_error err;
    rc_error_clear(&err);
    assert_int_equal(rc_sim_classify(2, RC_SIM_CLASSIFY_MIN_POINTS - 1, P, 2, scale, 1e-4, &c,
                                     &err),
                     RC_ERR_ARG);
    assert_non_null(strstr(err.msg, "at least 34"));
    assert_int_equal(rc_sim_classify(2, NPTS, P, 2, scale, 0, &c, &err), RC_ERR_ARG);
    assert_non_null(strstr(err.msg, "tolerance"));
    assert_int_equal(rc_sim_classify(2, NPTS, P, 1, scale, 1e-4, &c, &err), RC_ERR_ARG);
    scale[1] = 0;
    assert_int_equal(rc_sim_classify(2, NPTS, P, 2, scale, 1e-4, &c, &err), RC_ERR_ARG);
    assert_non_null(strstr(err.msg, "scale[1]"));
    /* constant states: every range floored (1 when all are constant, else 1e-9 x the largest) */
    rc_sim_scale(2, NPTS, P, 2, scale);
    assert_true(scale[0] == 1 && scale[1] == 1);
    P[2] = 3.0;
    rc_sim_scale(2, NPTS, P, 2, scale);
    assert_true(scale[0] == 3.0);
    assert_relv(scale[1], 3e-9, 1e-15);
    /* a constant sequence is a period-1 orbit */
    assert_int_equal(rc_sim_classify(2, NPTS - 2, P + 4, 2, scale, 1e-4, &c, &err), RC_OK);
    assert_true(c.kind == RC_SIM_PERIODIC && c.order == 1 && c.dist[0] == 0);
    double amp[3];
    assert_int_equal(rc_sim_spectrum(1, P, 1, amp, &err), RC_ERR_ARG);
    assert_int_equal(rc_sim_spectrum(4, P, 0, amp, &err), RC_ERR_ARG);
}

/* amplitudes of a sum of sines at exact bins, even and odd lengths, strided input */
static void test_spectrum(void **state)
{
    (void)state;
    for (int len = 128; len <= 129; len++) {
        double x[2 * 129], amp[65];
        for (int i = 0; i < len; i++) {
            double a = 2 * M_PI * i / len;
            x[2 * i] = 0.37 + 1.7 * sin(5 * a + 0.3) + 0.25 * cos(12 * a) +
                       (len % 2 ? 0 : 0.11 * cos(M_PI * i));
            x[2 * i + 1] = NAN; /* skipped by the stride */
        }
        rc_error err;
        rc_error_clear(&err);
        assert_int_equal(rc_sim_spectrum(len, x, 2, amp, &err), RC_OK);
        assert_relv(amp[0], 0.37, 1e-12);
        assert_relv(amp[5], 1.7, 1e-12);
        assert_relv(amp[12], 0.25, 1e-12);
        if (len % 2 == 0)
            assert_relv(amp[64], 0.11, 1e-12);
        for (int k = 1; k < len / 2; k++)
            if (k != 5 && k != 12)
                assert_le(amp[k], 1e-13);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linear_closed_form),
        cmocka_unit_test(test_finite_difference_jacobian),
        cmocka_unit_test(test_stiff_against_collocation),
        cmocka_unit_test(test_duffing_orbits),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_independent_handles),
        cmocka_unit_test(test_bus_full_period2),
        cmocka_unit_test(test_classify_known),
        cmocka_unit_test(test_classify_linear),
        cmocka_unit_test(test_classify_errors),
        cmocka_unit_test(test_spectrum),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
