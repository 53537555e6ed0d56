/* Two-parameter loci of codimension-one points of equilibria against closed forms: the fold
 * (LP) locus of the cusp normal form x' = a + b x - x^3 (4 b^3 = 27 a^2) and the Hopf (HB)
 * locus of the Brusselator (b = 1 + a^2, omega^2 = a^2); the restart syntax (`free`, its
 * older name `fold`) and its refusals. */
#include "test_util.h"

#include "systems.h"

/* ---- cusp normal form x' = a + b x - x^3 ---- */
static int cusp_rhs(double t, const double *u, const double *p, double *f, double *J,
                    double *Jp, void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    double x = u[0];
    f[0] = p[0] + p[1] * x - x * x * x;
    if (J)
        J[0] = p[1] - 3 * x * x;
    return 0;
}
static int cusp_start(double t, const double *p, double *u, void *ctx)
{
    (void)t;
    (void)ctx;
    u[0] = -sqrt(p[1]); /* an equilibrium at a = 0 */
    return 0;
}
static rc_system *sys_cusp(double b)
{
    rc_system *s = rc_system_create(1, 2);
    rc_system_set_rhs(s, cusp_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "a", 0.0);
    rc_system_set_par(s, 1, "b", b);
    rc_system_set_start(s, cusp_start);
    return s;
}

/* The LP locus of the cusp normal form, from the fold at b = 1.3 (a = -2 (b/3)^(3/2)) down to
 * the cusp at (0, 0), where b is extremal (an LP of the locus), and back up the other side to
 * b = 1.3 (a = +2 (b/3)^(3/2)). Every point on 4 b^3 = 27 a^2, and the null vector w on the
 * kernel of f_u = b - 3 x^2. */
static void test_cusp_lp_locus(void **state)
{
    (void)state;
    double b0 = 1.3, afold = 2 * pow(b0 / 3, 1.5);
    rc_system *s = sys_cusp(b0);
    const char *const kv[] = {"parameter=a", "STOP=-2,2", "DSMAX=0.05", NULL};
    recorder r = {0};
    rec_point *lp = first_of(s, kv, RC_PT_LP, &r);
    assert_int_equal(rec_count(&r, RC_PT_LP), 2);
    assert_rel(fabs(lp->par[0]), afold, 1e-9);
    const char *const kl[] = {"parameter=b", "free=a", "DS=-0.01", "DSMAX=0.05", "STOP=1.3",
                              "UZR=0.7", NULL};
    recorder f = {0};
    f.keep_sols = 2;
    assert_int_equal(run_restart(s, lp, kl, &f, NULL, 0), RC_DONE);
    assert_true(f.n > 20);
    double worst = 0;
    for (int i = 0; i < f.n; i++) {
        double a = f.p[i].par[0], b = f.p[i].par[1], x = f.p[i].sol->u[0];
        worst = fmax(worst, fabs(4 * b * b * b - 27 * a * a));
        /* f = 0 and f_u = 0 at the point (the u-part of the extended solution) */
        assert_true(fabs(a + b * x - x * x * x) < 1e-10);
        assert_true(fabs(b - 3 * x * x) < 1e-9);
        assert_int_equal(f.p[i].sol->n, 2);
        /* L2 and the eigenvalue are the equilibrium's (not of the null vector); the eigenvalue
         * is of the Jacobian of the last corrector iterate (EPSU 1e-8): 1e-8 */
        assert_true(fabs(f.p[i].l2 - fabs(x)) < 1e-12);
        assert_int_equal(f.p[i].nmult, 1);
        assert_true(fabs(f.p[i].mr[0]) < 1e-8);
    }
    print_message("cusp LP locus: %d points, max |4 b^3 - 27 a^2| = %.2g\n", f.n, worst);
    assert_true(worst < 1e-9);
    /* the cusp: one LP of the locus, at (0, 0) to the location tolerance */
    assert_int_equal(rec_count(&f, RC_PT_LP), 1);
    rec_point *cp = rec_find(&f, RC_PT_LP, 0);
    print_message("cusp located at a = %.3g, b = %.3g\n", cp->par[0], cp->par[1]);
    assert_true(fabs(cp->par[1]) < 1e-6 && fabs(cp->par[0]) < 1e-8);
    /* UZ at b = 0.7 on both sides: a = -+2 (0.7/3)^(3/2) */
    assert_int_equal(rec_count(&f, RC_PT_UZ), 2);
    double a7 = 2 * pow(0.7 / 3, 1.5);
    assert_rel(rec_find(&f, RC_PT_UZ, 0)->par[0], lp->par[0] < 0 ? -a7 : a7, 1e-10);
    assert_rel(rec_find(&f, RC_PT_UZ, 1)->par[0], lp->par[0] < 0 ? a7 : -a7, 1e-10);
    /* the end: the other fold of the one-parameter branch at b = 1.3 */
    rec_point *end = &f.p[f.n - 1];
    assert_rel(end->par[1], b0, 1e-12);
    assert_rel(end->par[0], rec_find(&r, RC_PT_LP, 1)->par[0], 1e-9);
    /* restarting from a point of the locus (2 states) with the older key name `fold` */
    const char *const kr[] = {"parameter=b", "fold=a", "NMX=5", NULL};
    recorder g = {0};
    assert_int_equal(run_restart(s, rec_find(&f, RC_PT_UZ, 0), kr, &g, NULL, 0), RC_DONE);
    assert_int_equal(g.n, 6);
    for (int i = 0; i < g.n; i++)
        assert_true(fabs(4 * pow(g.p[i].par[1], 3) - 27 * g.p[i].par[0] * g.p[i].par[0]) <
                    1e-9);
    rec_free(&g);
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* The HB locus of the Brusselator from the Hopf point at a = 1.5 (b = 3.25), continued in a
 * with b free from a = 0.45 to 2.6: every point on b = 1 + a^2 with omega^2 = a^2 (the extended
 * system's last state); and the user value a = 2.2 against the Hopf point of a one-parameter
 * run in b at a = 2.2. */
static void test_brusselator_hb_locus(void **state)
{
    (void)state;
    rc_system *s = sys_brusselator(1.5, 2.0);
    const char *const kv[] = {"parameter=b", "STOP=4", "DSMAX=0.05", "EPSS=1e-10", NULL};
    recorder r = {0};
    rec_point *hb = first_of(s, kv, RC_PT_HB, &r);
    for (int dir = 0; dir < 2; dir++) {
        const char *const kl[] = {"parameter=a", "free=b", dir ? "DS=0.01" : "DS=-0.01",
                                  "DSMAX=0.05", "STOP=0.45,2.6", "UZR=2.2", NULL};
        recorder f = {0};
        f.keep_sols = 2;
        assert_int_equal(run_restart(s, hb, kl, &f, NULL, 0), RC_DONE);
        assert_true(f.n > 10);
        double worst = 0, worstk = 0;
        for (int i = 0; i < f.n; i++) {
            double a = f.p[i].par[0], b = f.p[i].par[1];
            const rc_sol *x = f.p[i].sol;
            assert_int_equal(x->n, 6);
            worst = fmax(worst, fabs(b - 1 - a * a));
            worstk = fmax(worstk, fabs(x->u[2] - a * a));
            /* the equilibrium (a, b / a) */
            assert_true(fabs(x->u[0] - a) < 1e-9 && fabs(x->u[1] - b / a) < 1e-8);
            /* the equilibrium's eigenvalues +-i a, and L2 = |u| */
            assert_int_equal(f.p[i].nmult, 2);
            assert_true(fabs(f.p[i].mr[0]) < 1e-8 && fabs(f.p[i].mr[1]) < 1e-8);
            assert_true(fabs(fabs(f.p[i].mi[0]) - a) < 1e-8);
            assert_true(fabs(f.p[i].l2 - hypot(a, b / a)) < 1e-8);
        }
        rec_point *end = &f.p[f.n - 1];
        print_message("Brusselator HB locus to a = %g: %d points, max |b - 1 - a^2| = %.2g, "
                      "max |omega^2 - a^2| = %.2g\n",
                      end->par[0], f.n, worst, worstk);
        assert_true(worst < 1e-9);
        assert_true(worstk < 1e-8);
        assert_rel(end->par[0], dir ? 2.6 : 0.45, 1e-12);
        if (dir) {
            assert_int_equal(rec_count(&f, RC_PT_UZ), 1);
            rec_point *uz = rec_find(&f, RC_PT_UZ, 0);
            rc_system *s2 = sys_brusselator(2.2, 5.0);
            const char *const k2[] = {"parameter=b", "STOP=7", "DSMAX=0.05", "EPSS=1e-10",
                                      NULL};
            recorder o = {0};
            assert_int_equal(run_branch(s2, k2, &o, NULL, 0), RC_DONE);
            assert_int_equal(rec_count(&o, RC_PT_HB), 1);
            assert_true(fabs(uz->par[1] - rec_find(&o, RC_PT_HB, 0)->par[1]) < 1e-8);
            rec_free(&o);
            rc_system_free(s2);
            /* a restart from a point of the locus (2n + 2 states) stays on it */
            const char *const kr[] = {"parameter=a", "free=b", "NMX=5", NULL};
            recorder g = {0};
            assert_int_equal(run_restart(s, uz, kr, &g, NULL, 0), RC_DONE);
            assert_int_equal(g.n, 6);
            for (int i = 0; i < g.n; i++)
                assert_true(fabs(g.p[i].par[1] - 1 - g.p[i].par[0] * g.p[i].par[0]) < 1e-9);
            rec_free(&g);
        }
        rec_free(&f);
    }
    rec_free(&r);
    rc_system_free(s);
}

/* ---- Bogdanov-Takens normal form x' = y, y' = m1 + m2 x + x^2 + x y ---- */
static int bt_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                  void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    double x = u[0], y = u[1];
    f[0] = y;
    f[1] = p[0] + p[1] * x + x * x + x * y;
    if (J) {
        J[0] = 0;
        J[1] = p[1] + 2 * x + y;
        J[2] = 1;
        J[3] = x;
    }
    return 0;
}
static int bt_start(double t, const double *p, double *u, void *ctx)
{
    (void)t;
    (void)ctx;
    u[0] = (-p[1] - sqrt(p[1] * p[1] - 4 * p[0])) / 2; /* the equilibrium with trace x < 0 */
    u[1] = 0;
    return 0;
}

/* The HB locus of the Bogdanov-Takens normal form is m1 = 0, m2 < 0 with omega^2 = -m2 (at
 * x = y = 0: trace x = 0, det = -m2); continued in m2 through the BT point (0, 0) it goes on
 * as the neutral-saddle curve m1 = 0, m2 > 0 with kappa = -m2 < 0 (eigenvalues +-sqrt(m2)):
 * the documented behaviour (the BT point is passed, not located), and kappa's sign tells. */
static void test_hb_locus_through_bt(void **state)
{
    (void)state;
    rc_system *s = rc_system_create(2, 2);
    rc_system_set_rhs(s, bt_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "m1", -0.1);
    rc_system_set_par(s, 1, "m2", -0.47);
    rc_system_set_start(s, bt_start);
    const char *const kv[] = {"parameter=m1", "STOP=0.05", "DSMAX=0.02", "EPSS=1e-10", NULL};
    recorder r = {0};
    rec_point *hb = first_of(s, kv, RC_PT_HB, &r);
    assert_true(fabs(hb->par[0]) < 1e-9);
    const char *const kl[] = {"parameter=m2", "free=m1", "DS=0.01", "DSMAX=0.02", "STOP=0.31",
                              NULL};
    recorder f = {0};
    f.keep_sols = 2;
    assert_int_equal(run_restart(s, hb, kl, &f, NULL, 0), RC_DONE);
    int changes = 0;
    for (int i = 0; i < f.n; i++) {
        const rc_sol *x = f.p[i].sol;
        double m2 = f.p[i].par[1];
        assert_true(fabs(f.p[i].par[0]) < 1e-9);
        assert_true(fabs(x->u[0]) < 1e-9 && fabs(x->u[1]) < 1e-9);
        assert_true(fabs(x->u[2] + m2) < 1e-8);
        if (i > 0)
            changes += (x->u[2] > 0) != (f.p[i - 1].sol->u[2] > 0);
    }
    assert_int_equal(changes, 1);
    assert_rel(f.p[f.n - 1].par[1], 0.31, 1e-12);
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* The refusals: a point type without a locus, an unknown or the continued parameter as the
 * free one. */
static void test_locus_errors(void **state)
{
    (void)state;
    rc_system *s = sys_brusselator(1.5, 2.0);
    const char *const kv[] = {"parameter=b", "STOP=4", "DSMAX=0.05", "UZR=2.5", NULL};
    recorder r = {0};
    rec_point *uz = first_of(s, kv, RC_PT_UZ, &r);
    char err[RC_ERRMSG_MAX];
    struct {
        const char *k1, *k2, *msg;
    } cases[] = {
        {"parameter=a", "free=b", "no locus of UZ points of equilibria yet"},
        {"parameter=a", "free=c", "free: 'c' is not a parameter of the model"},
        {"parameter=a", "free=a", "which must be another parameter"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const char *const kl[] = {cases[k].k1, cases[k].k2, NULL};
        recorder f = {0};
        int st = run_restart(s, uz, kl, &f, err, sizeof err);
        assert_true(st < 0);
        if (!strstr(err, cases[k].msg))
            print_error("'%s' lacks '%s'\n", err, cases[k].msg);
        assert_non_null(strstr(err, cases[k].msg));
        rec_free(&f);
    }
    rec_free(&r);
    rc_system_free(s);
}

/* One handle, two LP loci of the cusp through rc_cont_reset: the locus's extended system
 * replaced the handle's system during the first run, and the reset gives the user's system
 * back, so the second run (its restart set again) repeats the first bit for bit */
static void test_reset_after_locus(void **state)
{
    (void)state;
    rc_system *s = sys_cusp(1.3);
    const char *const kv[] = {"parameter=a", "STOP=-2,2", "DSMAX=0.05", NULL};
    recorder r = {0}, f[2] = {{0}, {0}};
    rec_point *lp = first_of(s, kv, RC_PT_LP, &r);
    const char *const kl[] = {"parameter=b", "free=a", "DS=-0.01", "DSMAX=0.05", "STOP=1.3",
                              NULL};
    rc_cont *c = rc_cont_create(s);
    set_keys(c, kl);
    for (int k = 0; k < 2; k++) {
        if (k)
            assert_int_equal(rc_cont_reset(c), RC_OK);
        assert_ptr_equal(rc_cont_system(c), s);
        assert_int_equal(rc_cont_set_restart(c, lp->sol, lp->type), RC_OK);
        assert_int_equal(rc_cont_set_restart_direction(c, lp->tan), RC_OK);
        rc_cont_set_callback(c, rec_cb, &f[k]);
        int st = rc_cont_run(c);
        if (st != RC_DONE)
            print_message("%s\n", rc_errmsg(c));
        assert_int_equal(st, RC_DONE);
        assert_ptr_not_equal(rc_cont_system(c), s);
    }
    assert_true(f[0].n > 20);
    assert_int_equal(f[0].n, f[1].n);
    for (int i = 0; i < f[0].n; i++) {
        assert_true(f[0].p[i].par[0] == f[1].p[i].par[0]);
        assert_true(f[0].p[i].par[1] == f[1].p[i].par[1]);
        assert_int_equal(f[0].p[i].type, f[1].p[i].type);
    }
    rc_cont_free(c);
    rec_free(&f[0]);
    rec_free(&f[1]);
    rec_free(&r);
    rc_system_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cusp_lp_locus),
        cmocka_unit_test(test_reset_after_locus),
        cmocka_unit_test(test_brusselator_hb_locus),
        cmocka_unit_test(test_hb_locus_through_bt),
        cmocka_unit_test(test_locus_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
