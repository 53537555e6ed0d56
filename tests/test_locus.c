/* Two-parameter loci of codimension-one points of equilibria against closed forms: the fold
 * (LP) locus of the cusp normal form x' = a + b x - x^3 (4 b^3 = 27 a^2) and the Hopf (HB)
 * locus of the Brusselator (b = 1 + a^2, omega^2 = a^2); the restart syntax (`free`, its
 * older name `fold`) and its refusals. The codimension-two points on them against the normal
 * forms (Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed., Springer 2004, ch. 8):
 * cusp (CP), Bogdanov-Takens (BT), generalized Hopf (GH, with l1 in closed form), zero-Hopf
 * (ZH) and double Hopf (HH). */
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
    /* the cusp: a CP at (0, 0) to the location tolerance, where b turns (the LP test of the
     * locus changes sign there too: no LP is reported besides the CP); the locus goes on */
    assert_int_equal(rec_count(&f, RC_PT_LP), 0);
    assert_int_equal(rec_count(&f, RC_PT_CP), 1);
    assert_int_equal(rec_count(&f, RC_PT_BT) + rec_count(&f, RC_PT_ZH), 0);
    rec_point *cp = rec_find(&f, RC_PT_CP, 0);
    print_message("cusp located at a = %.3g, b = %.3g, x = %.3g\n", cp->par[0], cp->par[1],
                  cp->sol->u[0]);
    assert_true(fabs(cp->par[1]) < 1e-6 && fabs(cp->par[0]) < 1e-8);
    assert_true(fabs(cp->sol->u[0]) < 1e-4);
    assert_non_null(strstr(cp->reason, "cusp"));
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

/* The LP locus of the cusp continued in a (b free) from the fold at b = 1.3: a is monotone
 * along it (a = -2 x^3, b = 3 x^2), so the cusp is no turning point of the continued
 * parameter, and the CP test alone finds it. */
static void test_cusp_in_a(void **state)
{
    (void)state;
    rc_system *s = sys_cusp(1.3);
    const char *const kv[] = {"parameter=a", "STOP=-2,2", "DSMAX=0.05", NULL};
    recorder r = {0}, f = {0};
    rec_point *lp = first_of(s, kv, RC_PT_LP, &r);
    f.keep_sols = 1;
    const char *const kl[] = {"parameter=a", "free=b", lp->par[0] < 0 ? "DS=0.01" : "DS=-0.01",
                              "DSMAX=0.05", "STOP=-0.6,0.6", NULL};
    assert_int_equal(run_restart(s, lp, kl, &f, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&f, RC_PT_CP), 1);
    assert_int_equal(rec_count(&f, RC_PT_LP), 0);
    rec_point *cp = rec_find(&f, RC_PT_CP, 0);
    print_message("cusp (continued in a) at a = %.3g, b = %.3g\n", cp->par[0], cp->par[1]);
    assert_true(fabs(cp->par[0]) < 1e-9 && fabs(cp->par[1]) < 1e-5);
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* ---- Bogdanov-Takens normal form x' = y, y' = m1 + m2 x + x^2 + s x y ---- */
static int bt_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                  void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    double x = u[0], y = u[1], sg = p[2];
    f[0] = y;
    f[1] = p[0] + p[1] * x + x * x + sg * x * y;
    if (J) {
        J[0] = 0;
        J[1] = p[1] + 2 * x + sg * y;
        J[2] = 1;
        J[3] = sg * x;
    }
    return 0;
}
static int bt_start(double t, const double *p, double *u, void *ctx)
{
    (void)t;
    (void)ctx;
    /* the equilibrium x = (-m2 - sqrt(m2^2 - 4 m1)) / 2 */
    u[0] = (-p[1] - sqrt(p[1] * p[1] - 4 * p[0])) / 2;
    u[1] = 0;
    return 0;
}
static rc_system *sys_bt(double m1, double m2, double sg)
{
    rc_system *s = rc_system_create(2, 3);
    rc_system_set_rhs(s, bt_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "m1", m1);
    rc_system_set_par(s, 1, "m2", m2);
    rc_system_set_par(s, 2, "s", sg);
    rc_system_set_start(s, bt_start);
    return s;
}

/* The Bogdanov-Takens normal form, s = +1 and -1. Equilibria (x, 0) with m1 + m2 x + x^2 = 0,
 * f_u = [0 1; m2 + 2 x, s x]: the LP locus is m1 = m2^2 / 4 (x = -m2 / 2, eigenvalues 0 and
 * -s m2 / 2), the HB locus m1 = 0 with m2 < 0 (x = 0, trace 0, omega^2 = -m2). Both meet at the
 * BT point (0, 0). The HB locus from m2 = -0.47 ends there with a BT; the LP locus from the fold
 * at m2 = -0.47 passes it (a BT and no other codimension-two point) to m2 = 0.31. */
static void test_bt_normal_form(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        double sg = k ? -1 : 1;
        /* the HB locus (x = 0 is the equilibrium with m1 = 0 for m2 < 0) */
        rc_system *s = sys_bt(-0.1, -0.47, sg);
        const char *const kv[] = {"parameter=m1", "STOP=0.05", "DSMAX=0.02", "EPSS=1e-10",
                                  NULL};
        recorder r = {0}, f = {0};
        rec_point *hb = first_of(s, kv, RC_PT_HB, &r);
        assert_true(fabs(hb->par[0]) < 1e-9);
        const char *const kl[] = {"parameter=m2", "free=m1", "DS=0.01", "DSMAX=0.02",
                                  "STOP=0.31", NULL};
        f.keep_sols = 2;
        assert_int_equal(run_restart(s, hb, kl, &f, NULL, 0), RC_DONE);
        for (int i = 0; i < f.n; i++) {
            const rc_sol *x = f.p[i].sol;
            double m2 = f.p[i].par[1];
            assert_true(fabs(f.p[i].par[0]) < 1e-9);
            assert_true(fabs(x->u[0]) < 1e-9 && fabs(x->u[1]) < 1e-9);
            assert_true(fabs(x->u[2] + m2) < 1e-8);
            assert_true(x->u[2] > 0); /* it ends before the neutral saddles */
        }
        rec_point *bt = &f.p[f.n - 1];
        print_message("s = %+g: HB locus ends with %s at m1 = %.3g, m2 = %.3g (%s)\n", sg,
                      rc_point_type_str(bt->type), bt->par[0], bt->par[1], bt->reason);
        assert_int_equal(bt->type, RC_PT_BT);
        assert_int_equal(rec_count(&f, RC_PT_BT), 1);
        assert_int_equal(rec_count(&f, RC_PT_GH) + rec_count(&f, RC_PT_ZH), 0);
        assert_true(fabs(bt->par[1]) < 1e-7 && fabs(bt->par[0]) < 1e-9);
        assert_non_null(strstr(bt->reason, "Bogdanov-Takens"));
        assert_non_null(strstr(bt->reason, "HB locus ends"));
        rec_free(&f);
        rec_free(&r);
        /* the LP locus, through the BT point */
        const char *const kp[] = {"parameter=m1", "STOP=0.1", "DSMAX=0.02", NULL};
        rec_point *lp = first_of(s, kp, RC_PT_LP, &r);
        assert_rel(lp->par[0], 0.47 * 0.47 / 4, 1e-9);
        const char *const kq[] = {"parameter=m2", "free=m1", "DS=0.01", "DSMAX=0.02",
                                  "STOP=0.31", NULL};
        f.keep_sols = 1;
        assert_int_equal(run_restart(s, lp, kq, &f, NULL, 0), RC_DONE);
        double worst = 0;
        for (int i = 0; i < f.n; i++)
            worst = fmax(worst, fabs(f.p[i].par[0] - f.p[i].par[1] * f.p[i].par[1] / 4));
        assert_true(worst < 1e-10);
        assert_int_equal(rec_count(&f, RC_PT_BT), 1);
        assert_int_equal(rec_count(&f, RC_PT_CP) + rec_count(&f, RC_PT_ZH), 0);
        bt = rec_find(&f, RC_PT_BT, 0);
        print_message("s = %+g: LP locus passes %s at m1 = %.3g, m2 = %.3g (%s)\n", sg,
                      rc_point_type_str(bt->type), bt->par[0], bt->par[1], bt->reason);
        assert_true(fabs(bt->par[1]) < 1e-7 && fabs(bt->par[0]) < 1e-9);
        assert_true(fabs(bt->sol->u[0]) < 1e-7);
        assert_rel(f.p[f.n - 1].par[1], 0.31, 1e-12);
        /* a = <p, B(q, q)> / 2 with q = (1, 0) and p = -+(0, 1): |a| = 1 */
        assert_non_null(strstr(bt->reason, "a = -1") ? bt->reason : strstr(bt->reason, "a = 1"));
        rec_free(&f);
        rec_free(&r);
        rc_system_free(s);
    }
}

/* ---- Bautin normal form z' = (b1 + i) z + b2 z |z|^2 - z |z|^4, in x + i y ---- */
static int bautin_rhs(double t, const double *u, const double *p, double *f, double *J,
                      double *Jp, void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    double x = u[0], y = u[1], r2 = x * x + y * y, g = p[1] * r2 - r2 * r2;
    f[0] = p[0] * x - y + g * x;
    f[1] = x + p[0] * y + g * y;
    if (J) {
        double gx = (2 * p[1] - 4 * r2) * x, gy = (2 * p[1] - 4 * r2) * y;
        J[0] = p[0] + g + gx * x;
        J[1] = 1 + gx * y;
        J[2] = -1 + gy * x;
        J[3] = p[0] + g + gy * y;
    }
    return 0;
}

/* The HB locus of the Bautin normal form is b1 = 0 (omega = 1). Its first Lyapunov
 * coefficient is b2 in the normal form's coordinate z (Kuznetsov, sec. 8.3); l1 is computed
 * with the eigenvector normalized as |q| = 1, in whose coordinate |x|^2 = 2 |z_q|^2, so that
 * l1 = 2 b2 (the scaling changes l1's size, not its sign). Continued in b2 from -0.6 to 0.7 the
 * locus passes a GH point at b2 = 0, and the b-file column l1 equals 2 b2 along it. */
static void test_bautin_gh(void **state)
{
    (void)state;
    rc_system *s = rc_system_create(2, 2);
    rc_system_set_rhs(s, bautin_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "b1", -0.2);
    rc_system_set_par(s, 1, "b2", -0.6);
    const char *const kv[] = {"parameter=b1", "STOP=0.2", "DSMAX=0.05", NULL};
    recorder r = {0}, f = {0};
    rec_point *hb = first_of(s, kv, RC_PT_HB, &r);
    assert_true(fabs(hb->par[0]) < 1e-9);
    /* the one-parameter Hopf point's note: l1 = 2 b2 = -1.2 */
    print_message("HB at b2 = -0.6: %s\n", hb->reason);
    assert_non_null(strstr(hb->reason, "l1 = -1.2 (supercritical"));
    const char *const kl[] = {"parameter=b2", "free=b1", "DS=0.02", "DSMAX=0.05", "STOP=0.7",
                              NULL};
    f.keep_sols = 1;
    assert_int_equal(run_restart(s, hb, kl, &f, NULL, 0), RC_DONE);
    double worst = 0;
    for (int i = 0; i < f.n; i++) {
        assert_true(fabs(f.p[i].par[0]) < 1e-10);
        worst = fmax(worst, fabs(f.p[i].mon[f.p[i].nmon - 1] - 2 * f.p[i].par[1]));
    }
    print_message("Bautin HB locus: %d points, max |l1 - 2 b2| = %.2g\n", f.n, worst);
    assert_true(worst < 1e-8);
    assert_int_equal(rec_count(&f, RC_PT_GH), 1);
    assert_int_equal(rec_count(&f, RC_PT_BT) + rec_count(&f, RC_PT_ZH) + rec_count(&f, RC_PT_HH),
                     0);
    rec_point *gh = rec_find(&f, RC_PT_GH, 0);
    print_message("GH at b1 = %.3g, b2 = %.3g (%s)\n", gh->par[0], gh->par[1], gh->reason);
    assert_true(fabs(gh->par[1]) < 1e-6);
    assert_non_null(strstr(gh->reason, "generalized Hopf"));
    assert_rel(f.p[f.n - 1].par[1], 0.7, 1e-12);
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* The run key detect and STOP on the new types: without GH in detect the Bautin locus shows
 * no GH; with detect = none an HB locus still ends at its BT (the defining system would go on
 * into neutral saddles); STOP = GH1 ends the locus at the GH. */
static void test_codim2_detect_and_stop(void **state)
{
    (void)state;
    rc_system *s = rc_system_create(2, 2);
    rc_system_set_rhs(s, bautin_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "b1", -0.2);
    rc_system_set_par(s, 1, "b2", -0.6);
    const char *const kv[] = {"parameter=b1", "STOP=0.2", "DSMAX=0.05", NULL};
    recorder r = {0}, f = {0};
    rec_point *hb = first_of(s, kv, RC_PT_HB, &r);
    const char *const k1[] = {"parameter=b2", "free=b1", "DS=0.02", "DSMAX=0.05", "STOP=0.7",
                              "detect=LP HB", NULL};
    assert_int_equal(run_restart(s, hb, k1, &f, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&f, RC_PT_GH), 0);
    assert_rel(f.p[f.n - 1].par[1], 0.7, 1e-12);
    rec_free(&f);
    const char *const k2[] = {"parameter=b2", "free=b1", "DS=0.02", "DSMAX=0.05", "STOP=GH1",
                              NULL};
    assert_int_equal(run_restart(s, hb, k2, &f, NULL, 0), RC_DONE);
    assert_int_equal(f.p[f.n - 1].type, RC_PT_GH);
    assert_true(fabs(f.p[f.n - 1].par[1]) < 1e-6);
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
    /* the BT normal form's HB locus with detect = none */
    s = sys_bt(-0.1, -0.47, 1);
    const char *const kb[] = {"parameter=m1", "STOP=0.05", "DSMAX=0.02", "EPSS=1e-10", NULL};
    hb = first_of(s, kb, RC_PT_HB, &r);
    const char *const k3[] = {"parameter=m2", "free=m1", "DS=0.01", "DSMAX=0.02", "STOP=0.31",
                              "detect=none", NULL};
    assert_int_equal(run_restart(s, hb, k3, &f, NULL, 0), RC_DONE);
    assert_int_equal(f.p[f.n - 1].type, RC_PT_BT);
    assert_true(fabs(f.p[f.n - 1].par[1]) < 1e-7);
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* ---- l1 = 0 identically: x' = b1 x - (1 + b2^2) y, y' = (1 + b2^2) x + b1 y (linear), each
 * evaluated as (... + c) - c, which leaves rounding of c's size in f ---- */
static int lin_rot_rhs(double t, const double *u, const double *p, double *f, double *J,
                       double *Jp, void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    (void)J;
    double w = 1 + p[1] * p[1], c = p[2];
    f[0] = (p[0] * u[0] - w * u[1] + c) - c;
    f[1] = (w * u[0] + p[0] * u[1] + c) - c;
    return 0;
}

/* A linear rotation has l1 = 0 on its whole HB locus b1 = 0; with c = 1000 the differences
 * leave l1 at the rounding level 1e-4. No GH is reported: the GH test is below its rounding
 * estimate at the first point and not used (here the rounding keeps one sign, so the
 * confirmation alone would also hold). */
static void test_l1_identically_zero(void **state)
{
    (void)state;
    rc_system *s = rc_system_create(2, 3);
    rc_system_set_rhs(s, lin_rot_rhs, 0);
    rc_system_set_par(s, 0, "b1", -0.2);
    rc_system_set_par(s, 1, "b2", -0.9);
    rc_system_set_par(s, 2, "c", 1000);
    const char *const kv[] = {"parameter=b1", "STOP=0.2", "DSMAX=0.05", NULL};
    recorder r = {0}, f = {0};
    rec_point *hb = first_of(s, kv, RC_PT_HB, &r);
    const char *const kl[] = {"parameter=b2", "free=b1", "DS=0.02", "DSMAX=0.05", "STOP=0.9",
                              NULL};
    assert_int_equal(run_restart(s, hb, kl, &f, NULL, 0), RC_DONE);
    double worst = 0;
    for (int i = 0; i < f.n; i++)
        worst = fmax(worst, fabs(f.p[i].mon[f.p[i].nmon - 1]));
    print_message("linear rotation: %d points, max |l1| = %.2g, %d GH\n", f.n, worst,
                  rec_count(&f, RC_PT_GH));
    assert_true(worst < 1e-2);
    assert_int_equal(rec_count(&f, RC_PT_GH), 0);
    assert_rel(f.p[f.n - 1].par[1], 0.9, 1e-12);
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* ---- zero-Hopf: x' = b1 - x^2 beside a Bautin-like plane (y, z) rotating at 1 whose growth
 * rate is b2 + x:  y' = (b2 + x) y - z - y (y^2 + z^2),  z' = y + (b2 + x) z - z (y^2 + z^2).
 * Equilibria (+-sqrt(b1), 0, 0) with eigenvalues -2 x and b2 + x +- i: the LP locus is b1 = 0
 * (x = 0), where the pair crosses the axis at b2 = 0; the HB locus is b2 = -x, b1 = x^2, where
 * the real eigenvalue -2 x crosses 0 at the origin. Both pass the ZH point (0, 0). ---- */
static int zh_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                  void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    (void)J;
    double x = u[0], y = u[1], z = u[2], r2 = y * y + z * z, g = p[1] + x - r2;
    f[0] = p[0] - x * x;
    f[1] = g * y - z;
    f[2] = y + g * z;
    return 0;
}
static int zh_start(double t, const double *p, double *u, void *ctx)
{
    (void)t;
    (void)ctx;
    u[0] = sqrt(p[0]);
    u[1] = u[2] = 0;
    return 0;
}

static void test_zero_hopf(void **state)
{
    (void)state;
    rc_system *s = rc_system_create(3, 2);
    rc_system_set_rhs(s, zh_rhs, 0);
    rc_system_set_par(s, 0, "b1", 0.25);
    rc_system_set_par(s, 1, "b2", -0.8);
    rc_system_set_start(s, zh_start);
    /* the Hopf point at b2 = -0.5 (x = 0.5), its HB locus in b2 through the origin */
    const char *const kv[] = {"parameter=b2", "STOP=0", "DSMAX=0.05", NULL};
    recorder r = {0}, f = {0};
    rec_point *hb = first_of(s, kv, RC_PT_HB, &r);
    assert_rel(hb->par[1], -0.5, 1e-9);
    const char *const kl[] = {"parameter=b2", "free=b1", "DS=0.02", "DSMAX=0.05", "STOP=0.4",
                              NULL};
    f.keep_sols = 1;
    assert_int_equal(run_restart(s, hb, kl, &f, NULL, 0), RC_DONE);
    double worst = 0;
    for (int i = 0; i < f.n; i++)
        worst = fmax(worst, fabs(f.p[i].par[0] - f.p[i].par[1] * f.p[i].par[1]));
    assert_true(worst < 1e-9);
    assert_int_equal(rec_count(&f, RC_PT_ZH), 1);
    assert_int_equal(rec_count(&f, RC_PT_BT) + rec_count(&f, RC_PT_HH), 0);
    rec_point *zh = rec_find(&f, RC_PT_ZH, 0);
    print_message("HB locus: ZH at b1 = %.3g, b2 = %.3g (%s)\n", zh->par[0], zh->par[1],
                  zh->reason);
    assert_true(fabs(zh->par[1]) < 1e-6 && fabs(zh->par[0]) < 1e-9);
    assert_rel(f.p[f.n - 1].par[1], 0.4, 1e-12);
    rec_free(&f);
    rec_free(&r);
    /* the fold at b1 = 0 (b2 = -0.8), its LP locus b1 = 0 in b2 through b2 = 0 */
    const char *const kp[] = {"parameter=b1", "DS=-0.01", "STOP=-0.1", "DSMAX=0.05", NULL};
    rec_point *lp = first_of(s, kp, RC_PT_LP, &r);
    assert_true(fabs(lp->par[0]) < 1e-9);
    const char *const kq[] = {"parameter=b2", "free=b1", "DS=0.02", "DSMAX=0.05", "STOP=0.4",
                              NULL};
    assert_int_equal(run_restart(s, lp, kq, &f, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&f, RC_PT_ZH), 1);
    assert_int_equal(rec_count(&f, RC_PT_BT) + rec_count(&f, RC_PT_CP), 0);
    zh = rec_find(&f, RC_PT_ZH, 0);
    print_message("LP locus: ZH at b1 = %.3g, b2 = %.3g (%s)\n", zh->par[0], zh->par[1],
                  zh->reason);
    assert_true(fabs(zh->par[1]) < 1e-6 && fabs(zh->par[0]) < 1e-9);
    assert_non_null(strstr(zh->reason, "zero-Hopf: a pair +-i 1 "));
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* ---- double Hopf: two Bautin-like planes rotating at 1 and 2 with growth rates b1 and b2:
 * (x1, y1) and (x2, y2), z_k' = (b_k + i k) z_k - z_k |z_k|^2 (l1 = -1 on the first). The
 * HB locus of the first pair is b1 = 0, where the second pair crosses the axis at b2 = 0. ---- */
static int hh_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                  void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    (void)J;
    for (int k = 0; k < 2; k++) {
        double x = u[2 * k], y = u[2 * k + 1], g = p[k] - x * x - y * y, w = k + 1;
        f[2 * k] = g * x - w * y;
        f[2 * k + 1] = w * x + g * y;
    }
    return 0;
}

static void test_double_hopf(void **state)
{
    (void)state;
    rc_system *s = rc_system_create(4, 2);
    rc_system_set_rhs(s, hh_rhs, 0);
    rc_system_set_par(s, 0, "b1", -0.3);
    rc_system_set_par(s, 1, "b2", -0.45);
    const char *const kv[] = {"parameter=b1", "STOP=0.2", "DSMAX=0.05", NULL};
    recorder r = {0}, f = {0};
    rec_point *hb = first_of(s, kv, RC_PT_HB, &r);
    assert_true(fabs(hb->par[0]) < 1e-9);
    const char *const kl[] = {"parameter=b2", "free=b1", "DS=0.02", "DSMAX=0.05", "STOP=0.3",
                              NULL};
    f.keep_sols = 1;
    assert_int_equal(run_restart(s, hb, kl, &f, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&f, RC_PT_HH), 1);
    assert_int_equal(rec_count(&f, RC_PT_BT) + rec_count(&f, RC_PT_ZH) + rec_count(&f, RC_PT_GH),
                     0);
    rec_point *hh = rec_find(&f, RC_PT_HH, 0);
    print_message("HH at b1 = %.3g, b2 = %.3g (%s)\n", hh->par[0], hh->par[1], hh->reason);
    assert_true(fabs(hh->par[1]) < 1e-6 && fabs(hh->par[0]) < 1e-10);
    assert_non_null(strstr(hh->reason, "a second pair +-i 2 "));
    assert_non_null(strstr(hh->reason, "l1 = -2"));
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
        cmocka_unit_test(test_cusp_in_a),
        cmocka_unit_test(test_bt_normal_form),
        cmocka_unit_test(test_bautin_gh),
        cmocka_unit_test(test_codim2_detect_and_stop),
        cmocka_unit_test(test_l1_identically_zero),
        cmocka_unit_test(test_zero_hopf),
        cmocka_unit_test(test_double_hopf),
        cmocka_unit_test(test_locus_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
