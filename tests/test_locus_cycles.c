/* Two-parameter loci of codimension-one points of periodic orbits against independent
 * references: the period-doubling (PD) locus of the Mathieu equation against its first
 * instability tongue, undamped (the Mathieu characteristic numbers b_1, a_1 of
 * tests/data/reference/mathieu.json) and damped (a Floquet computation by shooting in this
 * file, which shares no code with the collocation); the torus (TR) locus of its trivial
 * solution in (delta, zeta), which is zeta = 0 with the multipliers exp(+-i theta) of the
 * undamped equation, ending at the 1:1 and 1:2 resonances (the boundaries of the stability
 * zone).
 *
 * Loci of autonomous (and forced) cycles against closed forms, with the system of
 * tests/data/bautin/bautin.c: the Bautin normal form r' = r (b1 + b2 r^2 - r^4), phi' = 1 in
 * Cartesian coordinates, cycles r^2 = rho = (b2 +- sqrt(b2^2 + 4 b1)) / 2 of period 2 pi, fold
 * of cycles on b1 = -b2^2 / 4, carrying a Moebius block (PD on c1 = -rho) and a rotating block
 * (TR on c2 = -rho with theta = 2 pi om). On the LP locus the Moebius multiplier reaches -1 at
 * b2 = -2 c1 (fold-flip) and the rotating pair the unit circle at b2 = -2 c2
 * (fold-Neimark-Sacker); on the PD locus the pair reaches it at rho = -c2
 * (flip-Neimark-Sacker); the TR locus in om ends at om = 0 (1:1) and om = 1/2 (1:2). */
#include "test_util.h"

#include "systems.h"

#include "coll/coll.h"

/* ---- the reference: monodromy of x'' + 2 zeta x' + (delta + eps cos t) x = 0 over 2 pi by
 * the classical 4th-order Runge-Kutta method, 4000 steps (local error h^5 ~ 1e-13) ---- */
static void hill_rhs(double t, const double *y, double d, double e, double z, double *f)
{
    f[0] = y[1];
    f[1] = -2 * z * y[1] - (d + e * cos(t)) * y[0];
}

static void hill_monodromy(double d, double e, double z, double M[4])
{
    const int ns = 4000;
    const double h = 2 * M_PI / ns;
    for (int col = 0; col < 2; col++) {
        double y[2] = {col == 0, col == 1}, k1[2], k2[2], k3[2], k4[2], yt[2];
        for (int i = 0; i < ns; i++) {
            double t = i * h;
            hill_rhs(t, y, d, e, z, k1);
            for (int j = 0; j < 2; j++)
                yt[j] = y[j] + 0.5 * h * k1[j];
            hill_rhs(t + 0.5 * h, yt, d, e, z, k2);
            for (int j = 0; j < 2; j++)
                yt[j] = y[j] + 0.5 * h * k2[j];
            hill_rhs(t + 0.5 * h, yt, d, e, z, k3);
            for (int j = 0; j < 2; j++)
                yt[j] = y[j] + h * k3[j];
            hill_rhs(t + h, yt, d, e, z, k4);
            for (int j = 0; j < 2; j++)
                y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
        }
        M[2 * col] = y[0];
        M[2 * col + 1] = y[1];
    }
}

/* det(M + I): zero exactly where a multiplier is -1 */
static double pd_test(double d, double e, double z)
{
    double M[4];
    hill_monodromy(d, e, z, M);
    return (M[0] + 1) * (M[3] + 1) - M[1] * M[2];
}

/* Distance of (d, e) from the curve det(M + I) = 0 to first order: |g| / |grad g| (central
 * differences with step 1e-5). */
static double pd_distance(double d, double e, double z)
{
    const double h = 1e-5;
    double g = pd_test(d, e, z);
    double gd = (pd_test(d + h, e, z) - pd_test(d - h, e, z)) / (2 * h);
    double ge = (pd_test(d, e + h, z) - pd_test(d, e - h, z)) / (2 * h);
    return fabs(g) / hypot(gd, ge);
}

/* trace of the monodromy (undamped: 2 cos theta in the stability zones) */
static double hill_trace(double d, double e, double z)
{
    double M[4];
    hill_monodromy(d, e, z, M);
    return M[0] + M[3];
}

/* delta in [lo, hi] where trace M = target (bisection; the trace is monotone there) */
static double trace_root(double lo, double hi, double e, double target)
{
    double flo = hill_trace(lo, e, 0) - target;
    for (int it = 0; it < 60; it++) {
        double mid = 0.5 * (lo + hi), fm = hill_trace(mid, e, 0) - target;
        if ((fm < 0) == (flo < 0)) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

static const char *const kOne[] = {"parameter=delta", "STOP=0.6",   "detect=PD", "NTST=40",
                                   "NCOL=4",          "DSMAX=0.02", "EPSS=1e-9", NULL};

/* The undamped tongue from eps = 0.5 to 0.1 and 1.0 along both of its boundaries: every point
 * of the locus on det(M + I) = 0 (1e-8), the user values at eps = 0.1 and 1.0 at b_1(2 eps)/4
 * and a_1(2 eps)/4 (mathieu.json, delta_lo_mathieu_b1 and delta_hi_mathieu_a1) to 1e-7. */
static void test_mathieu_pd_locus(void **state)
{
    (void)state;
    const double b1[2] = {0.19878096702096582, -0.34766912530633076};
    const double a1[2] = {0.2987185148011154, 0.5947999701221716};
    rc_system *s = sys_mathieu(-0.1, 0.5, 0.0);
    recorder r = {0};
    rec_point *pd[2];
    pd[0] = first_of(s, kOne, RC_PT_PD, &r);
    assert_int_equal(rec_count(&r, RC_PT_PD), 2);
    pd[1] = rec_find(&r, RC_PT_PD, 1);
    double worst = 0;
    for (int side = 0; side < 2; side++)
        for (int dir = 0; dir < 2; dir++) {
            const char *const kl[] = {"parameter=eps",
                                      "free=delta",
                                      dir ? "DS=0.02" : "DS=-0.02",
                                      dir ? "STOP=1.05" : "STOP=0.05",
                                      dir ? "UZR=1.0" : "UZR=0.1",
                                      "DSMAX=0.05",
                                      "NTST=40",
                                      "EPSS=1e-9",
                                      NULL};
            recorder f = {0};
            f.keep_sols = 2;
            assert_int_equal(run_restart(s, pd[side], kl, &f, NULL, 0), RC_DONE);
            assert_true(f.n > 5);
            for (int i = 0; i < f.n; i++) {
                double d = f.p[i].par[0], e = f.p[i].par[1];
                worst = fmax(worst, pd_distance(d, e, 0.0));
                /* the orbit is x = 0; w antiperiodic: the last row is -w(0) */
                const rc_sol *so = f.p[i].sol;
                int last = rc_sol_rows(so) - 1;
                assert_int_equal(so->n, 4);
                assert_true(fabs(so->u[0]) < 1e-10 && fabs(so->u[1]) < 1e-10);
                assert_true(fabs(so->u[(size_t)last * 4 + 2] + so->u[2]) < 1e-12);
                assert_true(fabs(so->u[2]) + fabs(so->u[3]) > 1e-3);
            }
            assert_int_equal(rec_count(&f, RC_PT_UZ), 1);
            double ref = side == 0 ? b1[dir] : a1[dir];
            rec_point *uz = rec_find(&f, RC_PT_UZ, 0);
            print_message("PD locus %s, eps = %g: delta = %.12f (Mathieu %.12f)\n",
                          side ? "a1" : "b1", uz->par[1], uz->par[0], ref);
            assert_rel(uz->par[1], dir ? 1.0 : 0.1, 1e-12);
            assert_true(fabs(uz->par[0] - ref) < 1e-7);
            rec_free(&f);
        }
    print_message("undamped PD loci: largest distance from det(M + I) = 0: %.2g\n", worst);
    assert_true(worst < 1e-8);
    rec_free(&r);
    rc_system_free(s);
}

/* With damping (zeta = 0.05) the tongue lifts off eps = 0: the locus from the lower PD of the
 * delta-branch at eps = 0.5 runs down to the tip, an LP of the locus (minimal eps), and up
 * the upper boundary. Every point on det(M + I) = 0 by shooting (1e-8), the tip's eps where
 * d eps / d delta = 0 along the reference curve, and the return to eps = 0.5 at the upper PD
 * of the one-parameter branch (1e-7). */
static void test_mathieu_damped_pd_locus(void **state)
{
    (void)state;
    const double z = 0.05;
    rc_system *s = sys_mathieu(-0.08, 0.5, z);
    recorder r = {0};
    rec_point *lo = first_of(s, kOne, RC_PT_PD, &r);
    assert_int_equal(rec_count(&r, RC_PT_PD), 2);
    rec_point *hi = rec_find(&r, RC_PT_PD, 1);
    const char *const kl[] = {"parameter=eps", "free=delta", "DS=-0.02", "DSMAX=0.05", "NTST=40",
                              "EPSS=1e-9",     "UZR=0.5",    "STOP=0.8", NULL};
    recorder f = {0};
    f.keep_sols = 1;
    assert_int_equal(run_restart(s, lo, kl, &f, NULL, 0), RC_DONE);
    double worst = 0;
    for (int i = 0; i < f.n; i++)
        worst = fmax(worst, pd_distance(f.p[i].par[0], f.p[i].par[1], z));
    print_message("damped PD locus: %d points, largest distance from det(M + I) = 0: %.2g\n", f.n,
                  worst);
    assert_true(worst < 1e-8);
    /* the tip: one LP, with eps minimal along the reference curve there: g(delta, eps_tip)
     * has a double root in delta, so g keeps its sign at delta +- 0.01 */
    assert_int_equal(rec_count(&f, RC_PT_LP), 1);
    rec_point *tip = rec_find(&f, RC_PT_LP, 0);
    print_message("tongue tip: delta = %.9f, eps = %.9f\n", tip->par[0], tip->par[1]);
    double g0 = pd_test(tip->par[0] - 0.01, tip->par[1], z);
    double g1 = pd_test(tip->par[0] + 0.01, tip->par[1], z);
    double gm = pd_test(tip->par[0] - 0.01, tip->par[1] - 1e-4, z);
    assert_true(g0 * g1 > 0);
    assert_true(pd_test(tip->par[0], tip->par[1] - 1e-4, z) * gm > 0);
    for (int i = 0; i < f.n; i++)
        assert_true(f.p[i].par[1] >= tip->par[1] - 1e-9);
    /* eps = 0.5 again on the upper boundary: the other PD of the delta-branch */
    assert_int_equal(rec_count(&f, RC_PT_UZ), 1);
    rec_point *uz = rec_find(&f, RC_PT_UZ, 0);
    print_message("return to eps = 0.5: delta = %.10f, one-parameter PD %.10f\n", uz->par[0],
                  hi->par[0]);
    assert_true(fabs(uz->par[0] - hi->par[0]) < 1e-7);
    /* the PD bounds a stable orbit (x = 0 is stable outside the tongue): MU < 1 */
    assert_true(uz->mu < 1 && uz->stable);
    /* a restart from a point of the locus (4 states, w antiperiodic) continues the PD locus,
     * not a fold curve */
    const char *const kr[] = {"parameter=eps", "free=delta", "NMX=6", "DS=0.02", NULL};
    recorder g = {0};
    assert_int_equal(run_restart(s, uz, kr, &g, NULL, 0), RC_DONE);
    assert_true(g.n >= 6);
    for (int i = 0; i < g.n; i++)
        assert_true(pd_distance(g.p[i].par[0], g.p[i].par[1], z) < 1e-8);
    assert_true(g.p[g.n - 1].par[1] > 0.55);
    rec_free(&g);
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* The trivial solution of x'' + 2 zeta x' + (delta + 0.1 cos t) x = 0 at delta = 0.1 has the
 * multipliers exp(-2 pi zeta) exp(+-i theta): a torus point at zeta = 0 on the branch in
 * zeta. Its locus in (delta, zeta) is zeta = 0 with 2 cos theta = trace M(delta) of the
 * undamped equation; it ends where theta reaches pi at the first tongue's lower boundary
 * b_1(0.2)/4 (mathieu.json) and where theta reaches 0 at the boundary of the tongue of
 * delta < 0 (trace M = 2, by shooting), named there, not with MX. */
static void test_mathieu_tr_locus(void **state)
{
    (void)state;
    const double b1 = 0.19878096702096582, a0 = trace_root(-0.02, 0.0, 0.1, 2.0);
    rc_system *s = sys_mathieu(0.1, 0.1, -0.05);
    const char *const kz[] = {"parameter=zeta", "STOP=0.05", "NTST=40", "NCOL=4",
                              "DSMAX=0.01",     "EPSS=1e-9", NULL};
    recorder r = {0};
    rec_point *tr = first_of(s, kz, RC_PT_TR, &r);
    assert_true(fabs(tr->par[2]) < 1e-9);
    const double ends[2] = {a0, b1};
    /* the 1:2 end also on the meshes where its location depended on rounding (the end test's
     * zero is where the locus's system is singular): NTST 20 and 30 gave EP? */
    const struct {
        int dir;
        const char *ntst;
    } cases[] = {{0, "NTST=40"}, {1, "NTST=40"}, {1, "NTST=20"}, {1, "NTST=30"}};
    for (int ic = 0; ic < 4; ic++) {
        int dir = cases[ic].dir;
        const char *const kl[] = {"parameter=delta", "free=zeta",    dir ? "DS=0.01" : "DS=-0.01",
                                  "DSMAX=0.02",      cases[ic].ntst, "EPSS=1e-9",
                                  "NMX=400",         NULL};
        recorder f = {0};
        f.keep_sols = 2;
        assert_int_equal(run_restart(s, tr, kl, &f, NULL, 0), RC_DONE);
        double worst = 0, wz = 0;
        for (int i = 0; i < f.n; i++) {
            double d = f.p[i].par[0], th = f.p[i].par[4];
            assert_int_equal(f.p[i].sol->n, 6);
            assert_int_equal(f.p[i].sol->npar, 5);
            assert_int_equal(f.p[i].nmult, 2);
            /* away from the end (where the pair meets) the angle by shooting */
            if (fabs(sin(th)) > 0.05)
                worst = fmax(worst, fabs(2 * cos(th) - hill_trace(d, 0.1, 0)));
            wz = fmax(wz, fabs(f.p[i].par[2]));
            assert_true(th > -1e-8 && th < M_PI + 1e-8); /* the end: see below */
        }
        rec_point *end = &f.p[f.n - 1];
        print_message("TR locus to %s (%s): %d points, max |2 cos theta - trace M| = %.2g, "
                      "max |zeta| = %.2g; ends at delta = %.10f (reference %.10f), theta = "
                      "%.3g\n",
                      dir ? "1:2" : "1:1", cases[ic].ntst, f.n, worst, wz, end->par[0],
                      ends[dir], end->par[4]);
        assert_true(worst < 1e-8);
        assert_true(wz < 1e-7);
        /* the end: a labelled EP (not MX, no LP at the end's turning point) at the resonance */
        assert_int_equal(end->type, RC_PT_EP);
        assert_true(end->label > 0);
        assert_int_equal(rec_count(&f, RC_PT_MX) + rec_count(&f, RC_PT_LP), 0);
        /* theta within 1e-8 of its end value: a bracket end accepted as the end where the
         * bracket cannot close has |theta - pi| < sqrt(EPSS) (the parameters are within about
         * EPSS); on NTST 20 it closes to 1.3e-9 */
        assert_true(fabs(end->par[4] - (dir ? M_PI : 0)) < 1e-8);
        assert_true(fabs(end->par[0] - ends[dir]) < 1e-7);
        rec_free(&f);
    }
    rec_free(&r);
    rc_system_free(s);
}

/* The PD locus of the damped Mathieu equation in (zeta, delta) at eps = 0.5: the other
 * multiplier is -exp(-4 pi zeta) (Liouville), so it reaches -1 at zeta = 0, the 1:2
 * resonance, where the locus meets the undamped tongue boundary b_1(1.0)/4 (mathieu.json) and
 * the TR locus of the trivial solution. The locus ends there with a named EP. */
static void test_mathieu_pd_locus_to_1_2(void **state)
{
    (void)state;
    rc_system *s = sys_mathieu(-0.08, 0.5, 0.05);
    recorder r = {0};
    rec_point *lo = first_of(s, kOne, RC_PT_PD, &r);
    const char *const kl[] = {"parameter=zeta", "free=delta", "DS=-0.01",   "DSMAX=0.02",
                              "NTST=40",        "EPSS=1e-9",  "STOP=-0.05", NULL};
    recorder f = {0};
    assert_int_equal(run_restart(s, lo, kl, &f, NULL, 0), RC_DONE);
    rec_point *end = &f.p[f.n - 1];
    print_message("PD locus in zeta: ends at zeta = %.3g, delta = %.12f (b1/4 %.12f), "
                  "multipliers %.9f, %.9f\n",
                  end->par[2], end->par[0], -0.027562204248023803, end->mr[0], end->mr[1]);
    assert_int_equal(end->type, RC_PT_EP);
    assert_true(end->label > 0);
    assert_int_equal(rec_count(&f, RC_PT_MX), 0);
    assert_true(fabs(end->par[2]) < 1e-9);
    assert_true(fabs(end->par[0] - -0.027562204248023803) < 1e-7);
    /* the orbit's two multipliers, both at -1 there; -exp(-4 pi zeta) along the way */
    assert_int_equal(end->nmult, 2);
    assert_true(fabs(end->mr[0] + 1) < 1e-6 && fabs(end->mr[1] + 1) < 1e-6);
    for (int i = 0; i < f.n; i++) {
        double z = f.p[i].par[2], other = -exp(-4 * M_PI * z);
        double a =
            fabs(f.p[i].mr[0] - other) < fabs(f.p[i].mr[1] - other) ? f.p[i].mr[0] : f.p[i].mr[1];
        assert_true(fabs(a - other) < 1e-6);
    }
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* ---- the Bautin normal form with a Moebius and a rotating block (see the top) ---- */
#include "data/bautin/bautin.c"

/* ---- rotations: AUTO-07p's pen (tests/peers/auto07p/pen/pen.c, its starting data) ---- */
#define ridecont_system pen_system
#include "peers/auto07p/pen/pen.c"
#undef ridecont_system

/* k = 0: autonomous; k > 0: forced with the period 2 pi, the phase locked to t (the orbits
 * are the same circles, with the multiplier exp(-2 pi k) for the phase instead of 1); the
 * rotating block's angular velocity 0.3 */
static rc_system *sys_bautin_k(double b1, double b2, double c1, double c2, double k)
{
    const double p[6] = {b1, b2, c1, c2, k, 0.3};
    return bautin_create(p);
}
static rc_system *sys_bautin(double b1, double b2, double c1, double c2)
{
    return sys_bautin_k(b1, b2, c1, c2, 0.0);
}

/* A recorder that also keeps the reason of the last point (a locus's end name). */
typedef struct {
    recorder r;
    char last[400];
} named_recorder;
static int named_cb(const rc_point *p, void *ctx)
{
    named_recorder *nr = ctx;
    snprintf(nr->last, sizeof nr->last, "%s", p->reason ? p->reason : "");
    return rec_cb(p, &nr->r);
}
static int run_named(const rc_system *sys, const rec_point *from, const char *const *kv,
                     named_recorder *nr)
{
    rc_cont *c = rc_cont_create(sys);
    set_keys(c, kv);
    assert_int_equal(rc_cont_set_restart(c, from->sol, from->type), RC_OK);
    if (from->tan)
        assert_int_equal(rc_cont_set_restart_direction(c, from->tan), RC_OK);
    rc_cont_set_callback(c, named_cb, nr);
    int st = rc_cont_run(c);
    if (st != RC_DONE)
        print_message("%s\n", rc_errmsg(c));
    rc_cont_free(c);
    return st;
}

/* Runs the locus of `from` in p2 with p1 free (DS = +-0.02 by dir) into h and returns its
 * last point, checked to be a labelled end (EP; located or not when any_ep), not MX, whose
 * name contains `name`. */
static rec_point *locus_end(const rc_system *s, const rec_point *from, const char *p2,
                            const char *p1, int dir, const char *name, int any_ep,
                            named_recorder *h)
{
    char kp[64], kf[64];
    snprintf(kp, sizeof kp, "parameter=%s", p2);
    snprintf(kf, sizeof kf, "free=%s", p1);
    const char *const kl[] = {kp,           kf,        dir ? "DS=0.02" : "DS=-0.02",
                              "DSMAX=0.05", "NTST=30", "EPSS=1e-9",
                              "NMX=200",    NULL};
    assert_int_equal(run_named(s, from, kl, h), RC_DONE);
    rec_point *end = &h->r.p[h->r.n - 1];
    if (any_ep)
        assert_true(end->type % RC_PT_UNLOCATED == RC_PT_EP);
    else
        assert_int_equal(end->type, RC_PT_EP);
    assert_true(end->label > 0);
    assert_int_equal(rec_count(&h->r, RC_PT_MX), 0);
    assert_non_null(strstr(h->last, name));
    return end;
}

static const char *const kBautinCycles[] = {"problem=autonomous",
                                            "period=6.283185307179586",
                                            "parameter=b1",
                                            "DS=-0.01",
                                            "DSMAX=0.02",
                                            "NTST=30",
                                            "NCOL=4",
                                            "EPSS=1e-9",
                                            "STOP=-0.6",
                                            "NMX=200",
                                            NULL};

static const char *const kBautinForced[] = {"parameter=b1", "DS=-0.01", "DSMAX=0.02",
                                            "NTST=30",      "NCOL=4",   "EPSS=1e-9",
                                            "STOP=-0.6",    "NMX=200",  NULL};

/* The LP locus of autonomous cycles in (b2, b1) from the fold of the b1-branch at b2 = 1:
 * every point on b1 = -b2^2/4 with r^2 = b2/2 and the period 2 pi (1e-8), the user values at
 * b2 = 0.7 and 1.3 equal to the LPs of one-parameter continuations in b1 at those b2 (1e-6)
 * and a restart from a point of the locus (12 states, beta). */
static void test_bautin_lp_locus(void **state)
{
    (void)state;
    rc_system *s = sys_bautin(0.1, 1.0, -2.0, -2.0);
    recorder r = {0};
    rec_point *lp = first_of(s, kBautinCycles, RC_PT_LP, &r);
    assert_true(fabs(lp->par[0] + 0.25) < 1e-7);
    double worst = 0, wT = 0, wr = 0;
    rec_point uz[2];
    int nuz = 0;
    for (int dir = 0; dir < 2; dir++) {
        const char *const kl[] = {"parameter=b2",
                                  "free=b1",
                                  dir ? "DS=0.02" : "DS=-0.02",
                                  "DSMAX=0.05",
                                  "NTST=30",
                                  "EPSS=1e-9",
                                  dir ? "UZR=1.3" : "UZR=0.7",
                                  dir ? "STOP=1.6" : "STOP=0.5",
                                  NULL};
        named_recorder f = {0};
        f.r.keep_sols = 1;
        assert_int_equal(run_named(s, lp, kl, &f), RC_DONE);
        assert_true(f.r.n > 5);
        for (int i = 0; i < f.r.n; i++) {
            rec_point *q = &f.r.p[i];
            worst = fmax(worst, fabs(q->par[0] + q->par[1] * q->par[1] / 4));
            wT = fmax(wT, fabs(q->period - 2 * M_PI));
            if (q->sol) {
                assert_int_equal(q->sol->n, 12);
                assert_int_equal(q->sol->npar, 7);
                const double *u = q->sol->u;
                wr = fmax(wr, fabs(u[0] * u[0] + u[1] * u[1] - q->par[1] / 2));
            }
            assert_int_equal(q->nmult, 6);
        }
        assert_int_equal(rec_count(&f.r, RC_PT_UZ), 1);
        assert_int_equal(rec_count(&f.r, RC_PT_MX), 0);
        uz[nuz] = *rec_find(&f.r, RC_PT_UZ, 0);
        uz[nuz].sol = rc_sol_copy(uz[nuz].sol);
        uz[nuz].tan = NULL;
        nuz++;
        rec_free(&f.r);
    }
    print_message("Bautin LP locus: max |b1 + b2^2/4| = %.2g, max |T - 2 pi| = %.2g, max "
                  "|r^2 - b2/2| = %.2g\n",
                  worst, wT, wr);
    assert_true(worst < 1e-8 && wT < 1e-8 && wr < 1e-8);
    /* one-parameter continuations in b1 at the locus's b2 values */
    for (int k = 0; k < 2; k++) {
        rc_system *s2 = sys_bautin(0.1, uz[k].par[1], -2.0, -2.0);
        recorder g = {0};
        rec_point *l1 = first_of(s2, kBautinCycles, RC_PT_LP, &g);
        print_message("b2 = %.3f: locus b1 = %.12f, one-parameter LP %.12f, -b2^2/4 = %.12f\n",
                      uz[k].par[1], uz[k].par[0], l1->par[0], -uz[k].par[1] * uz[k].par[1] / 4);
        assert_true(fabs(uz[k].par[0] - l1->par[0]) < 1e-6);
        assert_true(fabs(uz[k].period - l1->period) < 1e-6);
        rec_free(&g);
        rc_system_free(s2);
    }
    /* a point of the locus (12 states, beta its seventh parameter) continues the locus */
    const char *const kr[] = {"parameter=b2", "free=b1", "NMX=5", "DS=0.02", NULL};
    recorder h = {0};
    assert_int_equal(run_restart(s, &uz[1], kr, &h, NULL, 0), RC_DONE);
    assert_true(h.n >= 5);
    for (int i = 0; i < h.n; i++)
        assert_true(fabs(h.p[i].par[0] + h.p[i].par[1] * h.p[i].par[1] / 4) < 1e-8);
    rec_free(&h);
    rc_sol_free(uz[0].sol);
    rc_sol_free(uz[1].sol);
    rec_free(&r);
    rc_system_free(s);
}

/* The LP locus ends, named, at the fold-flip b2 = -2 c1 (c1 = -0.45: b2 = 0.9) and at the
 * fold-Neimark-Sacker point b2 = -2 c2 (c2 = -0.7: b2 = 1.4), not with MX; there the Moebius
 * multiplier is -1, the rotating pair on the unit circle at exp(+-0.6 pi i). */
static void lp_locus_ends(int forced)
{
    rc_system *s = sys_bautin_k(0.1, 1.0, -0.45, -0.7, forced ? 0.3 : 0.0);
    recorder r = {0};
    rec_point *lp = first_of(s, forced ? kBautinForced : kBautinCycles, RC_PT_LP, &r);
    assert_int_equal(lp->sol->kind, forced ? RC_PROBLEM_FORCED : RC_PROBLEM_AUTONOMOUS);
    const double ends[2] = {0.9, 1.4};
    const char *names[2] = {"fold-flip", "fold-Neimark-Sacker"};
    for (int dir = 0; dir < 2; dir++) {
        named_recorder f = {0};
        rec_point *end = locus_end(s, lp, "b2", "b1", dir, names[dir], 0, &f);
        print_message("%s LP locus end: b2 = %.10f (exact %.1f), b1 = %.10f: %s\n",
                      forced ? "forced" : "autonomous", end->par[1], ends[dir], end->par[0],
                      f.last);
        assert_true(fabs(end->par[1] - ends[dir]) < 1e-6);
        assert_true(fabs(end->par[0] + ends[dir] * ends[dir] / 4) < 1e-6);
        rec_free(&f.r);
    }
    rec_free(&r);
    rc_system_free(s);
}

static void test_bautin_lp_locus_ends(void **state)
{
    (void)state;
    lp_locus_ends(0);
}

/* The same ends on the LP locus of the forced variant (the phase locked to t, k = 0.3). */
static void test_bautin_forced_lp_locus_ends(void **state)
{
    (void)state;
    lp_locus_ends(1);
}

/* The first point of `type` of the one-parameter continuation of the outer cycle in par (c1
 * or c2, started 0.1 above the PD or TR at -rho+: 30 steps of at most 0.02 pass it) into r. */
static rec_point *first_in(const rc_system *s, const char *par, int type, recorder *r)
{
    char kp[64];
    snprintf(kp, sizeof kp, "parameter=%s", par);
    const char *const kv[] = {"problem=autonomous",
                              "period=6.283185307179586",
                              kp,
                              "DS=-0.01",
                              "DSMAX=0.02",
                              "NTST=30",
                              "NCOL=4",
                              "EPSS=1e-9",
                              "NMX=30",
                              NULL};
    return first_of(s, kv, type, r);
}

/* The PD locus of autonomous cycles in (b1, c1) from the PD of the c1-branch at b1 = 0.1,
 * b2 = 1: c1 = -rho+(b1) at every point (1e-8), against one-parameter continuations in c1 at
 * b1 = 0.3 and -0.1 (1e-6); the PD locus ends at the fold of cycles b1 = -1/4, the fold-flip
 * point (a multiplier at +1 besides the trivial one). */
static void test_bautin_pd_locus(void **state)
{
    (void)state;
    /* the c1-branches start 0.1 above the PD and stop 0.2 below it */
    rc_system *s = sys_bautin(0.1, 1.0, 0.1 - bautin_rho(0.1, 1.0, 1), -2.0);
    recorder r = {0};
    rec_point *pd = first_in(s, "c1", RC_PT_PD, &r);
    assert_true(fabs(pd->par[2] + bautin_rho(0.1, 1.0, 1)) < 1e-7);
    double worst = 0;
    for (int dir = 0; dir < 2; dir++) {
        const char *const kl[] = {"parameter=b1",
                                  "free=c1",
                                  dir ? "DS=0.02" : "DS=-0.02",
                                  "DSMAX=0.05",
                                  "NTST=30",
                                  "EPSS=1e-9",
                                  dir ? "UZR=0.3" : "UZR=-0.1",
                                  dir ? "STOP=0.4" : "STOP=-0.3",
                                  "NMX=300",
                                  NULL};
        named_recorder f = {0};
        assert_int_equal(run_named(s, pd, kl, &f), RC_DONE);
        for (int i = 0; i < f.r.n; i++) {
            rec_point *q = &f.r.p[i];
            if (q->par[0] > -0.2499)
                worst = fmax(worst, fabs(q->par[2] + bautin_rho(q->par[0], 1.0, 1)));
        }
        rec_point *uz = rec_find(&f.r, RC_PT_UZ, 0);
        assert_non_null(uz);
        rc_system *s2 = sys_bautin(uz->par[0], 1.0, 0.1 - bautin_rho(uz->par[0], 1.0, 1), -2.0);
        recorder g = {0};
        rec_point *p1 = first_in(s2, "c1", RC_PT_PD, &g);
        print_message("b1 = %.3f: PD locus c1 = %.12f, one-parameter PD %.12f, -rho = %.12f\n",
                      uz->par[0], uz->par[2], p1->par[2], -bautin_rho(uz->par[0], 1.0, 1));
        assert_true(fabs(uz->par[2] - p1->par[2]) < 1e-6);
        rec_free(&g);
        rc_system_free(s2);
        if (!dir) {
            rec_point *end = &f.r.p[f.r.n - 1];
            print_message("PD locus end: b1 = %.10f, c1 = %.10f: %s\n", end->par[0], end->par[2],
                          f.last);
            assert_int_equal(end->type, RC_PT_EP);
            assert_int_equal(rec_count(&f.r, RC_PT_MX), 0);
            assert_non_null(strstr(f.last, "fold-flip"));
            assert_true(fabs(end->par[0] + 0.25) < 1e-6 && fabs(end->par[2] + 0.5) < 1e-3);
        }
        rec_free(&f.r);
    }
    print_message("Bautin PD locus: max |c1 + rho+| = %.2g\n", worst);
    assert_true(worst < 1e-8);
    rec_free(&r);
    rc_system_free(s);
}

/* The TR locus of autonomous cycles in (b1, c2): c2 = -rho+(b1) with theta = 0.6 pi and the
 * rate nu = theta / T = 0.3 at every point (1e-8). */
static void test_bautin_tr_locus(void **state)
{
    (void)state;
    rc_system *s = sys_bautin(0.1, 1.0, -2.0, -1.0);
    recorder r = {0};
    rec_point *tr = first_in(s, "c2", RC_PT_TR, &r);
    assert_true(fabs(tr->par[3] + bautin_rho(0.1, 1.0, 1)) < 1e-7);
    const char *const kl[] = {"parameter=b1", "free=c2", "DS=0.02",  "DSMAX=0.05", "NTST=30",
                              "EPSS=1e-9",    "UZR=0.3", "STOP=0.4", NULL};
    recorder f = {0};
    assert_int_equal(run_restart(s, tr, kl, &f, NULL, 0), RC_DONE);
    assert_true(f.n > 5);
    double worst = 0, wn = 0;
    for (int i = 0; i < f.n; i++) {
        worst = fmax(worst, fabs(f.p[i].par[3] + bautin_rho(f.p[i].par[0], 1.0, 1)));
        wn = fmax(wn, fabs(f.p[i].par[6] - 0.3));
    }
    print_message("Bautin TR locus: %d points, max |c2 + rho+| = %.2g, max |nu - 0.3| = %.2g\n",
                  f.n, worst, wn);
    assert_true(worst < 1e-8 && wn < 1e-8);
    assert_int_equal(rec_count(&f, RC_PT_UZ), 1);
    /* against the TR of a continuation in c2 at the user value's b1 */
    rec_point *uz = rec_find(&f, RC_PT_UZ, 0);
    rc_system *s2 = sys_bautin(uz->par[0], 1.0, -2.0, 0.1 - bautin_rho(uz->par[0], 1.0, 1));
    recorder g = {0};
    rec_point *t1 = first_in(s2, "c2", RC_PT_TR, &g);
    print_message("b1 = %.3f: TR locus c2 = %.12f, one-parameter TR %.12f\n", uz->par[0],
                  uz->par[3], t1->par[3]);
    assert_true(fabs(uz->par[3] - t1->par[3]) < 1e-6);
    rec_free(&g);
    rc_system_free(s2);
    /* in the rotating block's angular velocity om (theta = 2 pi om, the rate nu = om) the
     * locus ends at the 1:1 resonance om = 0 and the 1:2 resonance om = 1/2, named */
    const char *names[2] = {"1:1 resonance", "1:2 resonance"};
    for (int dir = 0; dir < 2; dir++) {
        named_recorder h = {0};
        rec_point *end = locus_end(s, tr, "om", "c2", dir, names[dir], 1, &h);
        print_message("TR locus in om: ends at om = %.10f, nu = %.10f: %s\n", end->par[5],
                      end->par[6], h.last);
        assert_true(fabs(end->par[5] - 0.5 * dir) < 1e-6);
        rec_free(&h.r);
    }
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* The PD locus in (b1, c1) at c2 = -1.2 ends where the rotating pair reaches the unit circle,
 * rho+ = 1.2 (b1 = 0.24): the flip-Neimark-Sacker point. */
static void test_bautin_pd_locus_flip_ns(void **state)
{
    (void)state;
    rc_system *s = sys_bautin(0.1, 1.0, 0.1 - bautin_rho(0.1, 1.0, 1), -1.2);
    recorder r = {0};
    rec_point *pd = first_in(s, "c1", RC_PT_PD, &r);
    const char *const kl[] = {"parameter=b1", "free=c1",   "DS=0.02",  "DSMAX=0.05",
                              "NTST=30",      "EPSS=1e-9", "STOP=0.4", NULL};
    named_recorder f = {0};
    assert_int_equal(run_named(s, pd, kl, &f), RC_DONE);
    rec_point *end = &f.r.p[f.r.n - 1];
    print_message("PD locus end: b1 = %.10f (exact 0.24), c1 = %.10f: %s\n", end->par[0],
                  end->par[2], f.last);
    assert_int_equal(end->type, RC_PT_EP);
    assert_non_null(strstr(f.last, "flip-Neimark-Sacker"));
    assert_true(fabs(end->par[0] - 0.24) < 1e-6 && fabs(end->par[2] + 1.2) < 1e-6);
    rec_free(&f.r);
    rec_free(&r);
    rc_system_free(s);
}

/* ---- a neutral saddle on the PD locus, with a complex pair near the unit circle ---- */
/* The Bautin cycles with the Moebius block, the rotating block at the constant rate c2 (its
 * pair exp(2 pi (c2 +- i om)) off the unit circle for c2 != 0) and a saddle block (z1, z2)
 * with the rates 0.1 + 0.3 r^2 and -0.4: on the cycle r^2 = rho its multipliers
 * exp(2 pi (0.1 + 0.3 rho)) and exp(-0.8 pi), whose product is 1 at rho = 1 (b1 = 0 for
 * b2 = 1). */
static int saddle_rhs(double t, const double *u, const double *p, double *f, double *J,
                      double *Jp, void *ctx)
{
    enum { n = 8 };
    double J6[36];
    int st = bautin_rhs(t, u, p, f, J ? J6 : NULL, Jp, ctx);
    if (st)
        return st;
    double r2 = u[0] * u[0] + u[1] * u[1], c2 = p[3], om = p[5];
    f[4] = c2 * u[4] - om * u[5];
    f[5] = om * u[4] + c2 * u[5];
    f[6] = (0.1 + 0.3 * r2) * u[6];
    f[7] = -0.4 * u[7];
    if (!J)
        return 0;
    memset(J, 0, sizeof(double) * n * n);
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 4; i++)
            J[i + n * j] = J6[i + 6 * j];
    J[4 + n * 4] = J[5 + n * 5] = c2;
    J[4 + n * 5] = -om;
    J[5 + n * 4] = om;
    J[6 + n * 0] = 0.6 * u[0] * u[6];
    J[6 + n * 1] = 0.6 * u[1] * u[6];
    J[6 + n * 6] = 0.1 + 0.3 * r2;
    J[7 + n * 7] = -0.4;
    return 0;
}
static int saddle_start(double t, const double *p, double *u, void *ctx)
{
    u[6] = u[7] = 0;
    return bautin_start(t, p, u, ctx);
}
static rc_system *sys_saddle(double b1, double c1, double c2)
{
    static const char *const state[] = {"x", "y", "p1", "p2", "q1", "q2", "z1", "z2"};
    static const char *const par[] = {"b1", "b2", "c1", "c2", "k", "om"};
    const double p[6] = {b1, 1.0, c1, c2, 0.0, 0.3};
    rc_system *s = rc_system_create(8, 6);
    assert_non_null(s);
    rc_system_set_rhs(s, saddle_rhs, RC_DERIV_DFDU);
    for (int i = 0; i < 6; i++)
        rc_system_set_par(s, i, par[i], p[i]);
    for (int i = 0; i < 8; i++)
        rc_system_set_state_name(s, i, state[i]);
    rc_system_set_start(s, saddle_start);
    return s;
}

/* The PD locus in (b1, c1) from b1 = 0.1 downwards meets the neutral saddle at b1 = 0 while
 * the rotating pair lies at |mu| = exp(2 pi 0.0008) = 1.005, within the pair test's 2e-2 of the
 * unit circle but never on it: the pair test's zero there is the saddle's (its two real
 * multipliers' product 1), so the candidate is rejected with that reason and the locus runs on,
 * past a second neutral saddle (z1's multiplier times the cycle's, exp(2 pi (0.1 + 0.3 rho) +
 * 4 pi rho (1 - 2 rho)) = 1 at b1 = -0.23663), to the fold of cycles b1 = -1/4 (fold-flip), not
 * ending as a flip-Neimark-Sacker point. */
static void test_pd_locus_neutral_saddle(void **state)
{
    (void)state;
    rc_system *s = sys_saddle(0.1, 0.1 - bautin_rho(0.1, 1.0, 1), 0.0008);
    recorder r = {0};
    rec_point *pd = first_in(s, "c1", RC_PT_PD, &r);
    assert_true(fabs(pd->par[2] + bautin_rho(0.1, 1.0, 1)) < 1e-7);
    const char *const kl[] = {"parameter=b1", "free=c1",   "DS=-0.02", "DSMAX=0.05",
                              "NTST=30",      "EPSS=1e-9", "STOP=-0.3", "NMX=300", NULL};
    named_recorder f = {0};
    assert_int_equal(run_named(s, pd, kl, &f), RC_DONE);
    rec_point *end = &f.r.p[f.r.n - 1];
    print_message("PD locus past the neutral saddle: ends at b1 = %.10f, c1 = %.10f: %s\n",
                  end->par[0], end->par[2], f.last);
    /* the rejections are noted on the point that ends the step (DSMAX 0.05) past each */
    const double saddle[2] = {0.0, -0.2366343}; /* rho = 1; rho = (2.3 + sqrt(6.89)) / 8 */
    int rejected = 0;
    for (int i = 0; i < f.r.n; i++)
        if (strstr(f.r.p[i].reason, "two real multipliers with product 1")) {
            print_message("at b1 = %.3g: %s\n", f.r.p[i].par[0], f.r.p[i].reason);
            assert_true(rejected < 2);
            double b1 = f.r.p[i].par[0];
            assert_true(b1 <= saddle[rejected] && b1 > saddle[rejected] - 0.05);
            rejected++;
        }
    assert_int_equal(rejected, 2);
    assert_int_equal(end->type, RC_PT_EP);
    assert_int_equal(rec_count(&f.r, RC_PT_MX), 0);
    assert_non_null(strstr(f.last, "fold-flip"));
    assert_true(fabs(end->par[0] + 0.25) < 1e-6 && fabs(end->par[2] + 0.5) < 1e-3);
    rec_free(&f.r);
    rec_free(&r);
    rc_system_free(s);
}

/* ---- rotations ---- */
/* theta' = a - sin theta (a > 1): one rotation per period T = 2 pi / sqrt(a^2 - 1). */
static int adler_rhs(double t, const double *u, const double *p, double *f, double *J,
                     double *Jp, void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    f[0] = p[0] - sin(u[0]);
    if (J)
        J[0] = -cos(u[0]);
    return 0;
}
/* the guess: the uniform rotation theta = 2 pi t / T */
static int adler_start(double t, const double *p, double *u, void *ctx)
{
    (void)ctx;
    u[0] = t * sqrt(p[0] * p[0] - 1);
    return 0;
}

/* The rotations of theta' = a - sin theta continued in a from 2 to 3 (autonomous, the period
 * free): the period 2 pi / sqrt(a^2 - 1) at every point (1e-9) and the last row of each
 * solution its first plus 2 pi (the closure u(1) = u(0) + 2 pi; with the periodic closure
 * Newton does not converge from the start). */
static void test_rotation_branch(void **state)
{
    (void)state;
    rc_system *s = rc_system_create(1, 1);
    assert_non_null(s);
    rc_system_set_rhs(s, adler_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "a", 2.0);
    rc_system_set_state_name(s, 0, "theta");
    rc_system_set_start(s, adler_start);
    const char *const kv[] = {"problem=autonomous", "period=3.627598728468436", "parameter=a",
                              "DS=0.05",            "DSMAX=0.1",              "NTST=20",
                              "STOP=3",             NULL};
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    assert_true(r.n > 5);
    double worst = 0, wshift = 0;
    for (int i = 0; i < r.n; i++) {
        double a = r.p[i].par[0];
        worst = fmax(worst, fabs(r.p[i].period - 2 * M_PI / sqrt(a * a - 1)));
        const rc_sol *so = r.p[i].sol;
        if (so)
            wshift = fmax(wshift, fabs(so->u[rc_sol_rows(so) - 1] - so->u[0] - 2 * M_PI));
    }
    print_message("rotations of theta' = a - sin theta: %d points, max |T - 2 pi / sqrt(a^2 - 1)| "
                  "= %.2g, max |theta(1) - theta(0) - 2 pi| = %.2g\n",
                  r.n, worst, wshift);
    assert_true(worst < 1e-9 && wshift < 1e-12);
    assert_true(fabs(r.p[r.n - 1].par[0] - 3) < 1e-12);
    rec_free(&r);
    rc_system_free(s);
}

/* AUTO-07p's pen (coupled pendula, in-phase rotations from its starting data): the branch in I
 * from 0.4 has its period doubling at I = 0.179163 (AUTO-07p: 1.79163E-01, period 3.70528);
 * the PD locus from it in (eps, I) agrees at eps = 0.2 with the PD of a continuation in I at
 * eps = 0.2 (reached from the data by a continuation in eps) to 1e-8, and its solutions are
 * rotations with antiperiodic Floquet vectors (u(1) = u(0) + 2 pi on the angles, w(1) =
 * -w(0)). */
static void test_pen_pd_locus(void **state)
{
    (void)state;
    rc_system *s = pen_system();
    assert_non_null(s);
    const char *const kri[] = {"problem=autonomous", "period=1.5738797205", "parameter=RI",
                               "detect=PD",          "NTST=15",             "DS=-0.1",
                               "DSMAX=0.1",          "STOP=0.15",           NULL};
    recorder r = {0};
    rec_point *pd = first_of(s, kri, RC_PT_PD, &r);
    print_message("pen: PD at I = %.9f, period %.9f (AUTO-07p 0.179163, 3.70528)\n", pd->par[2],
                  pd->period);
    assert_true(fabs(pd->par[2] - 0.179163) < 2e-6 && fabs(pd->period - 3.70528) < 1e-5);
    const char *const kl[] = {"parameter=eps", "free=RI", "NTST=15",  "DS=0.05",
                              "DSMAX=0.1",     "UZR=0.2", "STOP=0.3", NULL};
    recorder f = {0};
    f.keep_sols = 1;
    assert_int_equal(run_restart(s, pd, kl, &f, NULL, 0), RC_DONE);
    rec_point *uz = rec_find(&f, RC_PT_UZ, 0);
    assert_non_null(uz);
    const rc_sol *so = uz->sol;
    int last = rc_sol_rows(so) - 1;
    assert_int_equal(so->n, 8);
    for (int i = 0; i < 8; i++) {
        double d = so->u[(size_t)last * 8 + i] - (i < 2 ? 2 * M_PI : 0) -
                   (i < 4 ? 1 : -1) * so->u[i];
        assert_true(fabs(d) < 1e-12);
    }
    /* the one-parameter PD at eps = 0.2 */
    const char *const keps[] = {"problem=autonomous", "period=1.5738797205", "parameter=eps",
                                "NTST=15",            "DS=0.02",             "DSMAX=0.1",
                                "UZR=0.2",            "STOP=0.25",           NULL};
    recorder g = {0}, h = {0};
    rec_point *at = first_of(s, keps, RC_PT_UZ, &g);
    const char *const kri2[] = {"parameter=RI", "NTST=15",   "DS=-0.05",
                                "DSMAX=0.1",    "STOP=0.3",  NULL};
    h.keep_sols = 1;
    assert_int_equal(run_restart(s, at, kri2, &h, NULL, 0), RC_DONE);
    rec_point *p1 = rec_find(&h, RC_PT_PD, 0);
    assert_non_null(p1);
    print_message("eps = 0.2: PD locus I = %.12f, one-parameter PD I = %.12f\n", uz->par[2],
                  p1->par[2]);
    assert_true(fabs(uz->par[2] - p1->par[2]) < 1e-8 && fabs(uz->period - p1->period) < 1e-7);
    rec_free(&h);
    rec_free(&g);
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* Points of r from index i0 on whose note contains text. */
static int rec_notes(const recorder *r, int i0, const char *text)
{
    int k = 0;
    for (int i = i0; i < r->n; i++)
        k += strstr(r->p[i].reason, text) != NULL;
    return k;
}

/* The multiplier guard (AUTO-07p's "Multiplier inaccurate") on pen's branch in I with AUTO's
 * settings (NTST 15, down to the period 30): near the homoclinic end the discretization's
 * trivial multiplier leaves +1 (O(1) at the end) and, unguarded, three spurious PDs are
 * labelled at I = 0.127009. The guard starts once, with a note, flags every point from there,
 * and the only PD is the real one at I = 0.179163. Back up the branch from its end the guard
 * is on from the first point and ends once, with a note, where the trivial multiplier is
 * within 1e-2 of +1 again; no PD or TR is labelled while it is on. */
static void test_pen_multiplier_guard(void **state)
{
    (void)state;
    rc_system *s = pen_system();
    assert_non_null(s);
    const char *const kv[] = {"problem=autonomous",
                              "period=1.5738797205",
                              "parameter=RI",
                              "CURVE_TOL=0",
                              "detect=BP PD TR",
                              "NTST=15",
                              "NCOL=4",
                              "IAD=3",
                              "NMX=200",
                              "ITMX=8",
                              "ITNW=7",
                              "NWTN=3",
                              "corrector=newton",
                              "EPSL=1e-7",
                              "EPSU=1e-7",
                              "EPSS=1e-4",
                              "DS=-0.1",
                              "DSMIN=0.01",
                              "DSMAX=0.1",
                              "STOP=PERIOD=30",
                              NULL};
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    int npd = rec_count(&r, RC_PT_PD), first = -1;
    for (int i = 0; i < r.n && first < 0; i++)
        if (r.p[i].inaccurate & RC_INACCURATE_MULT)
            first = i;
    print_message("pen guard: %d PD, the guard from point %d (I = %.6f, of %d)\n", npd, first,
                  first >= 0 ? r.p[first].par[2] : NAN, r.n);
    assert_int_equal(npd, 1);
    assert_true(fabs(rec_find(&r, RC_PT_PD, 0)->par[2] - 0.179163) < 2e-6);
    assert_true(first > 0);
    for (int i = first; i < r.n; i++)
        assert_true(r.p[i].inaccurate & RC_INACCURATE_MULT);
    assert_int_equal(rec_notes(&r, 0, "multipliers inaccurate from here"), 1);
    assert_non_null(strstr(r.p[first].reason, "multipliers inaccurate from here"));
    assert_int_equal(rec_notes(&r, 0, "multipliers accurate again"), 0);
    rec_point *end = &r.p[r.n - 1];
    assert_true(end->type == RC_PT_EP && end->label > 0 && fabs(end->period - 30) < 1e-6);
    /* back from the end, the period falling */
    const char *const kb[] = {"parameter=RI", "CURVE_TOL=0",   "detect=BP PD TR",
                              "NTST=15",      "DS=-0.01",      "DSMIN=1e-5",
                              "DSMAX=0.1",    "STOP=PERIOD=5", NULL};
    recorder b = {0};
    assert_int_equal(run_restart(s, end, kb, &b, NULL, 0), RC_DONE);
    int last = -1;
    for (int i = 0; i < b.n; i++)
        if (b.p[i].inaccurate & RC_INACCURATE_MULT)
            last = i;
    print_message("back: the guard to point %d (I = %.6f, of %d), %d PD\n", last,
                  last >= 0 ? b.p[last].par[2] : NAN, b.n, rec_count(&b, RC_PT_PD));
    assert_true(b.p[0].inaccurate & RC_INACCURATE_MULT);
    assert_true(last >= 0 && last + 1 < b.n);
    assert_int_equal(rec_notes(&b, 0, "multipliers accurate again"), 1);
    assert_non_null(strstr(b.p[last + 1].reason, "multipliers accurate again"));
    for (int i = 0; i <= last; i++)
        assert_true(b.p[i].type != RC_PT_PD && b.p[i].type != RC_PT_TR);
    rec_free(&b);
    rec_free(&r);
    rc_system_free(s);
}

/* The refusals: a TR restart from an orbit without a complex pair, a PD locus of an autonomous
 * branch, and closure signs other than +-1 (and on an equilibrium). */
static void test_cycle_locus_errors(void **state)
{
    (void)state;
    rc_system *s = sys_mathieu(-0.08, 0.5, 0.05);
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(s, kOne, &r, NULL, 0), RC_DONE);
    rec_point *pd = rec_find(&r, RC_PT_PD, 0);
    assert_non_null(pd);
    /* the PD orbit (multipliers -1 and -0.53, real) restarted as if it were a TR point */
    rec_point fake = *pd;
    fake.type = RC_PT_TR;
    char err[RC_ERRMSG_MAX];
    const char *const kl[] = {"parameter=eps", "free=delta", NULL};
    recorder f = {0};
    assert_true(run_restart(s, &fake, kl, &f, err, sizeof err) < 0);
    assert_non_null(strstr(err, "no complex pair of multipliers: not a torus bifurcation"));
    rec_free(&f);
    /* closure signs */
    int ifree = 0, bad[2] = {1, 2}, ok[2] = {1, -1};
    rc_coll *c = rc_coll_create(s, RC_PROBLEM_FORCED, 4, 3, 1, 1, &ifree);
    assert_non_null(c);
    assert_int_equal(rc_coll_set_closure(c, bad), RC_ERR_ARG);
    assert_non_null(strstr(rc_coll_errmsg(c), "closure sign 2 of component 2 is not +1 or -1"));
    assert_int_equal(rc_coll_set_closure(c, ok), RC_OK);
    assert_int_equal(rc_coll_closure(c, 1), -1);
    assert_int_equal(rc_coll_set_closure(c, NULL), RC_OK);
    assert_int_equal(rc_coll_closure(c, 1), 1);
    rc_coll_free(c);
    rc_coll *e = rc_coll_create(s, RC_PROBLEM_EQUILIBRIUM, 0, 0, 1, 1, &ifree);
    assert_int_equal(rc_coll_set_closure(e, ok), RC_ERR_ARG);
    rc_coll_free(e);
    rec_free(&r);
    rc_system_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mathieu_tr_locus),
        cmocka_unit_test(test_mathieu_pd_locus),
        cmocka_unit_test(test_mathieu_damped_pd_locus),
        cmocka_unit_test(test_mathieu_pd_locus_to_1_2),
        cmocka_unit_test(test_bautin_lp_locus),
        cmocka_unit_test(test_bautin_lp_locus_ends),
        cmocka_unit_test(test_bautin_forced_lp_locus_ends),
        cmocka_unit_test(test_bautin_pd_locus),
        cmocka_unit_test(test_bautin_tr_locus),
        cmocka_unit_test(test_bautin_pd_locus_flip_ns),
        cmocka_unit_test(test_pd_locus_neutral_saddle),
        cmocka_unit_test(test_rotation_branch),
        cmocka_unit_test(test_pen_multiplier_guard),
        cmocka_unit_test(test_pen_pd_locus),
        cmocka_unit_test(test_cycle_locus_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
