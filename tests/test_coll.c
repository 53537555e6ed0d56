/* Collocation-layer regression tests: mesh adaptation on limit cycles from Hopf points (AUTO-07p
 * demos ab, plp, tor), the per-point discretization error estimate and its guard, and exact
 * restarts on an adapted mesh. Reference values come from AUTO-07p's test log (hyper.all, 6
 * digits) and from mesh refinement of ridecont itself (stated next to each assertion). */
#include "test_util.h"

#include "systems.h"
#include "../demos/duffing/duffing.c"
#include "../src/coll/coll_impl.h"
#include "../src/la/la.h"

/* The Hopf point of the equilibrium branch of s (keys eq), then the cycles from it (keys po);
 * returns the status of the cycle run, its points in o, and the HB parameter value. */
static int cycles_from_hopf(const rc_system *s, const char *const *eq, const char *const *po,
                            recorder *o, int ipar, double *p_hb)
{
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(s, eq, &r, NULL, 0), RC_DONE);
    rec_point *hb = rec_find(&r, RC_PT_HB, 0);
    assert_non_null(hb);
    *p_hb = hb->par[ipar];
    rc_cont *c = rc_cont_create(s);
    set_keys(c, po);
    assert_int_equal(rc_cont_set_restart(c, hb->sol, RC_PT_HB), RC_OK);
    rc_cont_set_callback(c, rec_cb, o);
    int st = rc_cont_run(c);
    if (st != RC_DONE)
        print_message("cycle run: %s\n", rc_errmsg(c));
    rc_cont_free(c);
    rec_free(&r);
    return st;
}

static const rec_point *last_point(const recorder *o) { return &o->p[o->n - 1]; }

/* ab (p2 = 14) with AUTO's constants (NTST 70, DSMAX 0.5) and the default mesh adaptation: the
 * cycles reach p1 = 0.25. Before the inner product's weights followed the adapted mesh, the
 * branch ended at an MX after 9 points for IAD 3 (and after 5 for IAD 1). */
static void test_ab_cycles_adapted(void **state)
{
    (void)state;
    rc_system *s = sys_ab(14.0);
    const char *const eq[] = {"parameter=p1", "STOP=0.25", "DS=0.1",  "DSMIN=0.001",
                              "DSMAX=0.05",   "NMX=400",   NULL};
    const char *const iads[] = {"IAD=1", "IAD=3", "IAD=10"};
    for (int k = 0; k < 3; k++) {
        const char *const po[] = {"problem=autonomous", "parameter=p1", "NTST=70", "DS=0.01",
                                  "DSMAX=0.5",          "NMX=500",      "STOP=0.25", iads[k],
                                  NULL};
        recorder o = {0};
        double p_hb = 0;
        assert_int_equal(cycles_from_hopf(s, eq, po, &o, 0, &p_hb), RC_DONE);
        /* AUTO: HB at 1.65042E-01 */
        assert_rel(p_hb, 0.165042, 3e-6);
        const rec_point *e = last_point(&o);
        assert_int_equal(e->type, RC_PT_EP);
        assert_rel(e->par[0], 0.25, 1e-12);
        /* AUTO: period 2.22034E+00, L2 3.02968E+00 at p1 = 0.25 (6 digits); ridecont at NTST
         * 140 and 280: T = 2.2203418904553, L2 = 3.0296777830926 (IAD 0 at NTST 70: 8e-7 off) */
        print_message("%s: T %.14g, L2 %.14g\n", iads[k], e->period, e->l2);
        assert_rel(e->period, 2.2203418904553, 1e-8);
        assert_rel(e->l2, 3.0296777830926, 1e-8);
        assert_int_equal(rec_count(&o, RC_PT_MX), 0);
        rec_free(&o);
    }
    rc_system_free(s);
}

/* plp from its first Hopf point (NTST 20, AUTO's c.plp.ps constants): the cycles reach the
 * user value rh = 4 and the fold LP1 (AUTO: 2.75969E+00, period 1.00064E+01; UZ at rh = 4 with
 * period 6.73966E+00). Before: MX after 44 points. */
static void test_plp_cycles_adapted(void **state)
{
    (void)state;
    rc_system *s = sys_plp();
    const char *const eq[] = {"parameter=rh", "STOP=6",    "DS=0.1",    "DSMIN=0.01", "DSMAX=3",
                              "EPSL=1e-9",    "EPSU=1e-9", "EPSS=1e-7", NULL};
    const char *const po[] = {"problem=autonomous", "parameter=rh", "NTST=20",   "DS=0.1",
                              "DSMIN=0.01",         "DSMAX=2",      "ITNW=7",    "EPSL=1e-8",
                              "EPSU=1e-8",          "EPSS=1e-6",    "UZR=4",     "STOP=2.7",
                              "NMX=300",            NULL};
    recorder o = {0};
    double p_hb = 0;
    /* the branch ends at the STOP value beyond the fold */
    assert_int_equal(cycles_from_hopf(s, eq, po, &o, 3, &p_hb), RC_DONE);
    assert_rel(p_hb, 3.49995, 2e-6);
    rec_point *uz = rec_find(&o, RC_PT_UZ, 0), *lp = rec_find(&o, RC_PT_LP, 0);
    assert_non_null(uz);
    assert_non_null(lp);
    assert_rel(uz->period, 6.73966, 1e-6);
    assert_rel(lp->par[3], 2.75969, 2e-6);
    assert_rel(lp->period, 10.0064, 1e-5);
    assert_int_equal(rec_count(&o, RC_PT_MX), 0);
    rec_free(&o);
    rc_system_free(s);
}

/* tor on AUTO's default mesh (NTST 25): the fold near period 39 is where a refined mesh puts it.
 * Reference: ridecont at NTST 100, rn = -0.79989917415541 (NTST 50 agrees to 2e-10). Before,
 * NTST 25 put it at -0.79981363 (1.1e-4 off); now 1.3e-7 off (the location brackets the fold on
 * the mesh adapted at that moment: 1.3e-9 with the older location, AUTO 2e-8). */
static void test_tor_long_period_fold(void **state)
{
    (void)state;
    rc_system *s = sys_tor();
    const char *const eq[] = {"parameter=rn", "STOP=-0.4", "DS=0.001", "DSMIN=1e-5",
                              "DSMAX=0.01",   "NMX=125",   NULL};
    const char *const po[] = {"problem=autonomous", "parameter=rn", "NTST=25",   "DS=0.001",
                              "DSMIN=1e-5",         "DSMAX=0.01",   "NMX=110",   NULL};
    recorder o = {0};
    double p_hb = 0;
    int st = cycles_from_hopf(s, eq, po, &o, 0, &p_hb);
    assert_true(st == RC_DONE);
    /* AUTO: HB at -5.89337E-01 */
    assert_rel(p_hb, -0.589337, 1e-6);
    rec_point *lp = NULL;
    for (int k = 0; (lp = rec_find(&o, RC_PT_LP, k)); k++)
        if (fabs(lp->period - 39.37) < 0.5)
            break;
    assert_non_null(lp);
    assert_rel(lp->par[0], -0.79989917415541, 5e-7);
    rec_free(&o);
    rc_system_free(s);
}

/* max |a - b| / (1 + max |b|) over len values */
static double max_rel_diff(const double *a, const double *b, size_t len)
{
    double d = 0, m = 0;
    for (size_t i = 0; i < len; i++) {
        d = fmax(d, fabs(a[i] - b[i]));
        m = fmax(m, fabs(b[i]));
    }
    return d / (1 + m);
}

/* Restarting from a labelled point on an adapted, non-uniform mesh gives back the stored point:
 * its mesh, rows, parameters, period and monitors bit for bit. Before, the restart interpolated
 * onto a uniform mesh (the point moved by the discretization error). */
static void check_restart_exact(const rc_system *s, const char *const *kv, const rec_point *lab)
{
    rc_cont *c = rc_cont_create(s);
    set_keys(c, kv);
    assert_int_equal(rc_cont_set_restart(c, lab->sol, lab->type), RC_OK);
    recorder q = {0};
    q.keep_sols = 2;
    rc_cont_set_callback(c, rec_cb, &q);
    assert_int_equal(rc_cont_start(c), RC_OK);
    rc_cont_free(c);
    const rc_sol *a = q.p[0].sol, *b = lab->sol;
    assert_int_equal(a->ntst, b->ntst);
    size_t nu = (size_t)rc_sol_rows(b) * b->n;
    print_message("restart: mesh %.3g, rows %.3g, period %.3g apart\n",
                  max_rel_diff(a->mesh, b->mesh, (size_t)b->ntst + 1),
                  max_rel_diff(a->u, b->u, nu), fabs(a->period - b->period));
    assert_memory_equal(a->mesh, b->mesh, sizeof(double) * ((size_t)b->ntst + 1));
    assert_memory_equal(a->u, b->u, sizeof(double) * nu);
    assert_memory_equal(a->par, b->par, sizeof(double) * (size_t)b->npar);
    assert_true(a->period == b->period);
    assert_true(q.p[0].l2 == lab->l2);
    assert_memory_equal(q.p[0].mon, lab->mon, sizeof(double) * (size_t)lab->nmon);
    rec_free(&q);
}

/* the mesh of a labelled point is non-uniform (adapted) */
static void assert_adapted(const rc_sol *s)
{
    double hmin = 1, hmax = 0;
    for (int j = 0; j < s->ntst; j++) {
        hmin = fmin(hmin, s->mesh[j + 1] - s->mesh[j]);
        hmax = fmax(hmax, s->mesh[j + 1] - s->mesh[j]);
    }
    assert_true(hmax > 1.5 * hmin);
}

static void test_restart_exact(void **state)
{
    (void)state;
    /* autonomous: an ab cycle halfway to p1 = 0.25 */
    rc_system *s = sys_ab(14.0);
    const char *const eq[] = {"parameter=p1", "STOP=0.25", "DSMAX=0.05", NULL};
    /* NPR 5: a labelled orbit beyond p1 = 0.2 (the curve control's 41 steps label 0.1759 and
     * 0.2489 with NPR 5; with NPR 10 the labels stopped at 0.1759) */
    const char *const po[] = {"problem=autonomous", "parameter=p1", "NTST=40", "DS=0.01",
                              "DSMAX=0.5",          "STOP=0.25",    "NPR=5",   NULL};
    recorder o = {0};
    o.keep_sols = 1;
    double p_hb;
    assert_int_equal(cycles_from_hopf(s, eq, po, &o, 0, &p_hb), RC_DONE);
    rec_point *lab = NULL;
    for (int i = 1; i < o.n && !lab; i++)
        if (o.p[i].label > 0 && o.p[i].type == RC_PT_NONE && o.p[i].par[0] > 0.2)
            lab = &o.p[i];
    assert_non_null(lab);
    assert_adapted(lab->sol);
    check_restart_exact(s, po, lab);
    rec_free(&o);
    rc_system_free(s);
    /* forced: a Duffing orbit between the folds */
    s = ridecont_system();
    const char *const kv[] = {"parameter=omega", "STOP=0.2,3", "NTST=30", "DSMAX=0.02",
                              "NPR=50",          NULL};
    o.keep_sols = 1;
    assert_int_equal(run_branch(s, kv, &o, NULL, 0), RC_DONE);
    lab = NULL;
    for (int i = 1; i < o.n && !lab; i++)
        if (o.p[i].label > 0 && o.p[i].type == RC_PT_NONE && o.p[i].mon[0] > 1.5)
            lab = &o.p[i];
    assert_non_null(lab);
    assert_adapted(lab->sol);
    check_restart_exact(s, kv, lab);
    rec_free(&o);
    rc_system_free(s);
}

/* A restart from a fold label in another parameter: on the stored mesh the point is exactly a
 * fold of the new continuation too (the Jacobian with the new parameter fixed is singular), and
 * the first point is found on the hyperplane normal to the stored direction instead, or without
 * one normal to the null vector of that Jacobian. */
static void test_restart_fold_other_parameter(void **state)
{
    (void)state;
    rc_system *s = ridecont_system();
    const char *const kv[] = {"parameter=omega", "STOP=0.2,3", "NTST=40", "DSMAX=0.02", NULL};
    recorder o = {0};
    o.keep_sols = 1;
    assert_int_equal(run_branch(s, kv, &o, NULL, 0), RC_DONE);
    rec_point *lp = rec_find(&o, RC_PT_LP, 1);
    assert_non_null(lp);
    for (int with_dir = 1; with_dir >= 0; with_dir--) {
        rc_cont *c = rc_cont_create(s);
        const char *const kv2[] = {"parameter=F", "STOP=0.1,0.8", NULL};
        set_keys(c, kv2);
        assert_int_equal(rc_cont_set_restart(c, lp->sol, lp->type), RC_OK);
        if (with_dir)
            assert_int_equal(rc_cont_set_restart_direction(c, lp->tan), RC_OK);
        recorder q = {0};
        rc_cont_set_callback(c, rec_cb, &q);
        int st = rc_cont_run(c);
        if (st != RC_DONE)
            print_message("%s\n", rc_errmsg(c));
        assert_int_equal(st, RC_DONE);
        rc_cont_free(c);
        /* the first point is the stored fold; the branch reaches a STOP value */
        assert_true(q.p[0].par[OMEGA] == lp->par[OMEGA]);
        assert_rel(q.p[0].l2, lp->l2, 1e-12);
        double Fend = q.p[q.n - 1].par[FORCE];
        assert_true(fabs(Fend - 0.1) < 1e-12 || fabs(Fend - 0.8) < 1e-12);
        rec_free(&q);
    }
    rec_free(&o);
    rc_system_free(s);
}

/* The accuracy guard on ab's cycles from NTST 12. Fixed NTST: the points whose error estimate
 * exceeds ERR_TOL (default 1e-3) are flagged, with the reason in the note. MESH_TOL 1e-5: the
 * mesh is refined instead, no point is flagged, and the branch reaches p1 = 0.25 with the
 * refined period; with IAD 10 the first refinement still comes at once, not 10 steps later. */
typedef struct guard_rec {
    recorder r;
    int flagged, noted, ntst_max, first_refined;
} guard_rec;

static int guard_cb(const rc_point *p, void *ctx)
{
    guard_rec *g = ctx;
    g->flagged += (p->inaccurate & RC_INACCURATE_ERR) != 0;
    g->noted += (p->inaccurate & RC_INACCURATE_ERR) && strstr(p->reason, "ERR_TOL") != NULL;
    if (p->ntst > g->ntst_max)
        g->ntst_max = p->ntst;
    if (!g->first_refined && p->ntst > 12)
        g->first_refined = p->pt;
    return rec_cb(p, &g->r);
}

static void test_error_guard(void **state)
{
    (void)state;
    rc_system *s = sys_ab(14.0);
    recorder r = {0};
    r.keep_sols = 1;
    const char *const eq[] = {"parameter=p1", "STOP=0.25", "DSMAX=0.05", NULL};
    assert_int_equal(run_branch(s, eq, &r, NULL, 0), RC_DONE);
    rec_point *hb = rec_find(&r, RC_PT_HB, 0);
    assert_non_null(hb);
    const char *const fixed[] = {"problem=autonomous", "parameter=p1", "NTST=12", "DS=0.01",
                                 "DSMAX=0.5", "STOP=0.25", NULL, NULL};
    const char *extra[] = {NULL, "MESH_TOL=1e-5", "IAD=10"};
    for (int k = 0; k < 3; k++) {
        const char *kv[9];
        memcpy(kv, fixed, sizeof fixed);
        kv[6] = k ? extra[1] : NULL;
        kv[7] = k == 2 ? extra[2] : NULL;
        kv[8] = NULL;
        rc_cont *c = rc_cont_create(s);
        set_keys(c, kv);
        assert_int_equal(rc_cont_set_restart(c, hb->sol, RC_PT_HB), RC_OK);
        guard_rec g = {0};
        rc_cont_set_callback(c, guard_cb, &g);
        int st = rc_cont_run(c);
        rc_cont_free(c);
        print_message("guard %d: status %d, %d points, %d flagged, NTST up to %d (first > 12 at "
                      "point %d)\n",
                      k, st, g.r.n, g.flagged, g.ntst_max, g.first_refined);
        if (k == 0) {
            /* the coarse mesh cannot resolve the cycles: flagged, with the note */
            assert_true(g.flagged > 5);
            assert_int_equal(g.noted, g.flagged);
        } else {
            assert_int_equal(st, RC_DONE);
            assert_int_equal(g.flagged, 0);
            assert_true(g.ntst_max > 12);
            assert_rel(g.r.p[g.r.n - 1].period, 2.2203418904553, 1e-9);
            /* IAD 10 alone would first adapt after point 11 */
            assert_true(g.first_refined > 0 && g.first_refined <= 8);
        }
        rec_free(&g.r);
    }
    rec_free(&r);
    rc_system_free(s);
}

/* The d-file's ERR (h^(NCOL+1) |u^(NCOL+1)| / (NCOL+1)! relative to 1 + max|u|) against the
 * orbits' true discretization error: Duffing's orbits at omega 0.8, 1.5 (all three) and 2.5 on
 * the demo's NTST 40, against the same orbits on NTST 320, whose own error is (40/320)^5 =
 * 3e-5 of theirs. The estimate bounds the error, by a wide margin for Gauss collocation: the
 * leading term of the error between mesh points is h^(s+1) |u^(s+1)| max|psi| / s!, psi the
 * integral of the nodes' polynomial prod (x - c_k), max|psi| = 5.9e-4 for s = NCOL = 4, a
 * factor 340 below the estimate's 1/(s+1)!; measured 313-338 here. Fails when the estimate no
 * longer bounds the error, or exceeds it by more than a factor 1000. */
static void test_err_estimate_against_error(void **state)
{
    (void)state;
    rc_system *s = ridecont_system();
    recorder r[2] = {{0}, {0}};
    const char *ntst[2] = {"NTST=40", "NTST=320"};
    for (int k = 0; k < 2; k++) {
        const char *const kv[] = {"parameter=omega", "STOP=0.2,3", ntst[k], "DS=0.01",
                                  "DSMAX=0.02",      "UZR=0.8,1.5,2.5", NULL};
        r[k].keep_sols = 1;
        assert_int_equal(run_branch(s, kv, &r[k], NULL, 0), RC_DONE);
    }
    assert_int_equal(check_err_estimate(&r[0], &r[1], OMEGA, 1, 1000), 5);
    rec_free(&r[0]);
    rec_free(&r[1]);
    rc_system_free(s);
}

/* ---- kinematic rows: the stage unknowns of u_i' = u_m eliminated before the LU ----
 * A forced system with seven states whose Jacobian has the row shapes the elimination sorts
 * out: u0' = u1 (its target is itself kinematic: kept in the LU), u1' = u2 and u5' = u4
 * (eliminated), u6' = u6 (a unit row on the diagonal: kept), the others dense. Parameter eps
 * adds eps times another state to the four unit rows: with eps = 1e-30 no row is an exact unit
 * row and the whole stage block is factored; the two Jacobians differ by 1e-30. */
static int kin_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                   void *ctx)
{
    (void)Jp;
    (void)ctx;
    double e = p[1];
    f[0] = u[1] + e * u[2];
    f[1] = u[2] + e * u[3];
    f[2] = -0.7 * u[2] - 1.3 * u[1] - u[0] - 0.4 * u[0] * u[0] * u[0] - 0.3 * u[3] +
           0.05 * u[4] + cos(p[0] * t);
    f[3] = -u[3] + 0.5 * u[2];
    f[4] = -0.5 * u[4] - 2 * u[5] + 0.2 * u[2];
    f[5] = u[4] + e * u[6];
    f[6] = u[6] + e * u[0];
    if (J) {
        memset(J, 0, sizeof(double) * 49);
        double *c[7];
        for (int k = 0; k < 7; k++)
            c[k] = J + 7 * k; /* c[k][i] = df_i/du_k */
        c[1][0] = 1;
        c[2][0] = e;
        c[2][1] = 1;
        c[3][1] = e;
        c[0][2] = -1 - 1.2 * u[0] * u[0];
        c[1][2] = -1.3;
        c[2][2] = -0.7;
        c[3][2] = -0.3;
        c[4][2] = 0.05;
        c[3][3] = -1;
        c[2][3] = 0.5;
        c[4][4] = -0.5;
        c[5][4] = -2;
        c[2][4] = 0.2;
        c[4][5] = 1;
        c[6][5] = e;
        c[6][6] = 1;
        c[0][6] = e;
    }
    return 0;
}
static int kin_period(const double *p, double *T, void *ctx)
{
    (void)ctx;
    *T = 2 * M_PI / p[0];
    return 0;
}

/* Condenses and solves one system (eps as given) at a fixed non-trivial X; returns nr. */
static int kin_solve(int kind, int ncol, double eps, double *dX, double *phi, double *logdet,
                     int *sign)
{
    rc_system *sys = rc_system_create(7, 2);
    rc_system_set_rhs(sys, kin_rhs, RC_DERIV_DFDU);
    rc_system_set_par(sys, 0, "w", 1.7);
    rc_system_set_par(sys, 1, "eps", eps);
    rc_system_set_forcing_period(sys, kin_period);
    int ifree = 0, ntst = 7;
    rc_coll *c = rc_coll_create(sys, kind, ntst, ncol, 1, 1, &ifree);
    assert_non_null(c);
    int N = rc_coll_size(c), nst = rc_coll_nstage(c), nq = rc_coll_nq(c);
    double *X = calloc((size_t)N, sizeof(double)), *wY = calloc((size_t)nst, sizeof(double));
    for (int i = 0; i < N; i++)
        X[i] = 0.9 * sin(0.37 * i + 0.2) + 0.1 * cos(1.9 * i);
    X[N - nq] = kind == RC_PROBLEM_AUTONOMOUS ? 3.1 : 1.7; /* the period, or w */
    if (nq == 2)
        X[N - 1] = 1.7;
    double wq[2][2] = {{0.3, -0.2}, {0.4, 1.1}};
    for (int b = 0; b < nq; b++) {
        for (int i = 0; i < nst; i++)
            wY[i] = cos((0.11 + 0.05 * b) * i + b);
        assert_int_equal(rc_coll_set_border(c, b, wY, wq[b], 0.5 + b), RC_OK);
    }
    double mesh[8] = {0, 0.1, 0.25, 0.3, 0.5, 0.62, 0.8, 1};
    assert_int_equal(rc_coll_set_mesh(c, mesh), RC_OK);
    assert_int_equal(rc_coll_eval(c, X, 1), 0);
    int nr = c->nr;
    assert_int_equal(rc_coll_solve_random(c, dX), 0);
    memcpy(phi, rc_coll_transfer(c), sizeof(double) * 49 * (size_t)ntst);
    *logdet = rc_coll_det_log(c);
    *sign = rc_coll_det_sign(c);
    free(X);
    free(wY);
    rc_coll_free(c);
    rc_system_free(sys);
    return nr;
}

static void test_kinematic_elimination(void **state)
{
    (void)state;
    const int kinds[2] = {RC_PROBLEM_FORCED, RC_PROBLEM_AUTONOMOUS};
    for (int ik = 0; ik < 2; ik++)
        for (int ncol = 2; ncol <= 5; ncol += 3) {
            int size = 7 * 7 * (1 + ncol) + 2;
            double *d0 = calloc((size_t)size, sizeof(double));
            double *d1 = calloc((size_t)size, sizeof(double));
            double p0[343], p1[343], l0, l1;
            int s0, s1;
            /* u1 and u5 are eliminated; with eps no row is */
            assert_int_equal(kin_solve(kinds[ik], ncol, 0.0, d0, p0, &l0, &s0), 5);
            assert_int_equal(kin_solve(kinds[ik], ncol, 1e-30, d1, p1, &l1, &s1), 7);
            double scale = 0;
            for (int i = 0; i < size; i++)
                scale = fmax(scale, fabs(d1[i]));
            assert_true(scale > 1e-3);
            for (int i = 0; i < size; i++)
                assert_true(fabs(d0[i] - d1[i]) <= 1e-11 * scale);
            for (int i = 0; i < 343; i++)
                assert_true(fabs(p0[i] - p1[i]) <= 1e-11 * (1 + fabs(p1[i])));
            assert_int_equal(s0, s1);
            assert_true(s0 != 0);
            assert_true(fabs(l0 - l1) <= 1e-11 * (1 + fabs(l1)));
            free(d0);
            free(d1);
        }
}

/* A stored solution's interval polynomials reproduce polynomials of their degree NCOL, with
 * their derivatives, at any tau: between the nodes, on each node (the value is the row; the
 * derivative takes the node's other factors), on the mesh points and at tau = 1 (doc/validation.md,
 * issue 12: the distances to the nodes are computed once per evaluation). Two states, one the
 * polynomial, one its negative plus a constant, on a non-uniform mesh; NCOL 1 to 7. */
static void test_sol_eval_polynomials(void **state)
{
    (void)state;
    for (int m = 1; m <= RC_NCOL_MAX; m++) {
        int N = 3;
        rc_sol *s = rc_sol_create(RC_PROBLEM_FORCED, 2, 1, N, m);
        assert_non_null(s);
        s->mesh[1] = 0.2;
        s->mesh[2] = 0.65;
        /* p(t) = sum_k c_k (t - 0.3)^k, degree m */
        double cf[RC_NCOL_MAX + 1];
        for (int k = 0; k <= m; k++)
            cf[k] = (k % 2 ? -1.0 : 1.0) * (1.0 + 0.37 * k);
        for (int r = 0; r < rc_sol_rows(s); r++) {
            double t = rc_sol_tau(s, r) - 0.3, p = 0;
            for (int k = m; k >= 0; k--)
                p = p * t + cf[k];
            s->u[2 * r] = p;
            s->u[2 * r + 1] = 2.5 - p;
        }
        for (int q = 0; q <= 200; q++) {
            /* generic points, and every node of every interval exactly */
            double tau = q < 100 ? q / 100.0 + 0.0031 : rc_sol_tau(s, (q - 100) % rc_sol_rows(s));
            if (tau >= 1)
                tau -= 1;
            double t = tau - 0.3, p = 0, dp = 0;
            for (int k = m; k >= 0; k--) {
                dp = dp * t + p;
                p = p * t + cf[k];
            }
            double u[2], du[2], v[2];
            rc_sol_eval(s, tau, u, du);
            rc_sol_eval(s, tau, v, NULL);
            assert_rel_floor(u[0], p, 1e-12, 1e-12);
            assert_rel_floor(u[1], 2.5 - p, 1e-12, 1e-12);
            assert_rel_floor(du[0], dp, 1e-10, 1e-10);
            assert_rel_floor(du[1], -dp, 1e-10, 1e-10);
            assert_rel_floor(v[0], p, 1e-12, 1e-12);
            rc_sol_eval(s, tau, NULL, du); /* the derivative alone */
            assert_rel_floor(du[0], dp, 1e-10, 1e-10);
        }
        rc_sol_free(s);
    }
}

/* A chain of m masses (n = 2m states, m = p[2]): x_i' = v_i (kinematic rows),
 * v_i' = -k (2 x_i - x_{i-1} - x_{i+1}) - c_i v_i - 0.3 x_i^3 + eps x_i, the first mass forced
 * by a cos(w t) (a = 0 for the autonomous problem); the dampers c_i range from 0.05 to 30, so the interval transfer matrices have
 * decaying and slow modes several orders of magnitude apart. */
static int chain_rhs(double t, const double *u, const double *p, double *f, double *J,
                     double *Jp, void *ctx)
{
    (void)Jp;
    (void)ctx;
    int m = (int)p[2], n = 2 * m;
    const double *x = u, *v = u + m;
    if (J)
        memset(J, 0, sizeof(double) * (size_t)n * n);
    for (int i = 0; i < m; i++) {
        double k = 1.0 + 0.1 * i, ci = 0.05 * pow(600.0, (double)i / (m > 1 ? m - 1 : 1));
        double xl = i > 0 ? x[i - 1] : 0, xr = i < m - 1 ? x[i + 1] : 0;
        f[i] = v[i];
        f[m + i] = -k * (2 * x[i] - xl - xr) - ci * v[i] - 0.3 * x[i] * x[i] * x[i] +
                   (i == 0 ? p[3] * cos(p[0] * t) : 0) + p[1] * x[i];
        if (J) {
            J[i + (size_t)n * (m + i)] = 1;
            J[(m + i) + (size_t)n * i] = -2 * k - 0.9 * x[i] * x[i] + p[1];
            if (i > 0)
                J[(m + i) + (size_t)n * (i - 1)] = k;
            if (i < m - 1)
                J[(m + i) + (size_t)n * (i + 1)] = k;
            J[(m + i) + (size_t)n * (m + i)] = -ci;
        }
    }
    return 0;
}

/* The residual (G, C, bres) of the last rc_coll_eval into F. */
static void coll_residual(const rc_coll *c, double *F)
{
    size_t nst = (size_t)rc_coll_nstage(c), nc = (size_t)c->ntst * c->n;
    memcpy(F, c->G, sizeof(double) * nst);
    memcpy(F + nst, c->C, sizeof(double) * nc);
    memcpy(F + nst + nc, c->bres, sizeof(double) * (size_t)c->nq);
}

/* The chain of n / 2 masses (chain_rhs) with w 1.3, eps 0.02 and the forcing amplitude a. */
static rc_system *chain_system(int n, double a)
{
    rc_system *sys = rc_system_create(n, 4);
    rc_system_set_rhs(sys, chain_rhs, RC_DERIV_DFDU);
    rc_system_set_par(sys, 0, "w", 1.3);
    rc_system_set_par(sys, 1, "eps", 0.02);
    rc_system_set_par(sys, 2, "m", n / 2);
    rc_system_set_par(sys, 3, "a", a);
    rc_system_set_forcing_period(sys, kin_period);
    return sys;
}

/* rc_coll_remesh against the round trip through rc_sol rows that it replaces (rc_coll_to_sol
 * and rc_coll_vec_to_sol, the new mesh, rc_coll_from_sol and rc_coll_vec_from_sol): the same
 * vectors bit for bit, for NCOL 2 to 5 (literal) and 6, 2 (literal) and 6 states, forced and
 * autonomous, in place on the same NTST and into an engine with another NTST (which also gets
 * the parameters and a rotation d), for a point whose intervals do not join (not converged: the
 * rows' last value is the next interval's start, not the interval's own end). And the errors:
 * another NCOL, no mesh. */
static void test_remesh_matches_rows(void **state)
{
    (void)state;
    const int ns[2] = {2, 6};
    for (int in = 0; in < 2; in++)
        for (int ncol = 2; ncol <= 6; ncol++)
            for (int other = 0; other < 2; other++) {
                int n = ns[in], kind = ncol % 2 ? RC_PROBLEM_AUTONOMOUS : RC_PROBLEM_FORCED;
                rc_system *sys = chain_system(n, 1.0);
                int ifree = 1, ntst = 7, ntst2 = other ? 11 : ntst, npar = 4;
                rc_coll *c = rc_coll_create(sys, kind, ntst, ncol, 1, 1, &ifree);
                rc_coll *d = rc_coll_create(sys, kind, ntst2, ncol, 1, 1, &ifree);
                rc_coll *e = other ? rc_coll_create(sys, kind, ntst2, ncol, 1, 1, &ifree) : c;
                rc_sol *sx = rc_sol_create(kind, n, npar, ntst, ncol);
                rc_sol *sd = rc_sol_create(kind, n, npar, ntst, ncol);
                assert_true(c && d && e && sx && sd);
                int N = rc_coll_size(c), N2 = rc_coll_size(d), nq = rc_coll_nq(c);
                double mesh[8] = {0, 0.05, 0.21, 0.3, 0.52, 0.6, 0.83, 1}, mesh2[12];
                for (int j = 0; j <= ntst2; j++) /* graded; through the old 0.3 exactly */
                    mesh2[j] = other ? pow((double)j / ntst2, 1.3) : mesh[j] + 0.01 * sin(j);
                mesh2[other ? 5 : 3] = 0.3;
                mesh2[ntst2] = 1;
                assert_int_equal(rc_coll_set_mesh(c, mesh), RC_OK);
                c->shift[0] = other ? 2 * M_PI : 0; /* a rotating first state */
                double *X = calloc((size_t)N, 8), *dX = calloc((size_t)N, 8);
                double *Y = calloc((size_t)N2, 8), *dY = calloc((size_t)N2, 8);
                double *Z = calloc((size_t)N2, 8), *dZ = calloc((size_t)N2, 8);
                for (int i = 0; i < N; i++) {
                    X[i] = 0.4 * sin(0.37 * i + 0.2) + 0.1 * cos(1.9 * i);
                    dX[i] = 0.3 * cos(0.53 * i) - 0.05 * i / N;
                }
                X[N - nq] = 4.1; /* the period (autonomous) or w */
                X[N - 1] = 0.023;
                /* the reference: through the rows onto d's mesh */
                assert_int_equal(rc_coll_to_sol(c, X, sx), RC_OK);
                assert_int_equal(rc_coll_tangent_to_sol(c, dX, sd), RC_OK);
                assert_int_equal(rc_coll_set_mesh(d, mesh2), RC_OK);
                assert_int_equal(rc_coll_from_sol(d, sx, Y), RC_OK);
                assert_int_equal(rc_coll_vec_from_sol(d, sd, dY), RC_OK);
                memcpy(dY + N2 - nq, dX + N - nq, sizeof(double) * (size_t)nq);
                /* in place (same NTST) or into e */
                double *Xn = other ? Z : X, *dXn = other ? dZ : dX;
                assert_int_equal(rc_coll_remesh(c, X, dX, e, mesh2, Xn, dXn), RC_OK);
                assert_memory_equal(Xn, Y, sizeof(double) * (size_t)N2);
                assert_memory_equal(dXn, dY, sizeof(double) * (size_t)N2);
                assert_memory_equal(e->par, d->par, sizeof(double) * (size_t)npar);
                assert_memory_equal(e->shift, d->shift, sizeof(double) * (size_t)n);
                assert_true(d->shift[0] == (other ? 2 * M_PI : 0));
                /* without a direction */
                if (other) {
                    memset(Z, 0, sizeof(double) * (size_t)N2);
                    assert_int_equal(rc_coll_remesh(c, X, NULL, e, mesh2, Z, NULL), RC_OK);
                    assert_memory_equal(Z, Y, sizeof(double) * (size_t)N2);
                }
                /* another NCOL; a mesh that does not increase */
                rc_coll *f = rc_coll_create(sys, kind, ntst2, ncol == 2 ? 3 : 2, 1, 1, &ifree);
                assert_non_null(f);
                assert_int_equal(rc_coll_remesh(c, X, dX, f, mesh2, Z, dZ), RC_ERR_ARG);
                assert_non_null(strstr(rc_errmsg(c), "same NCOL"));
                double swap = mesh2[1];
                mesh2[1] = mesh2[2];
                mesh2[2] = swap;
                assert_int_equal(rc_coll_remesh(c, X, dX, d, mesh2, Z, dZ), RC_ERR_ARG);
                assert_non_null(strstr(rc_errmsg(c), "must increase"));
                rc_coll_free(f);
                free(X);
                free(dX);
                free(Y);
                free(dY);
                free(Z);
                free(dZ);
                rc_sol_free(sx);
                rc_sol_free(sd);
                if (other)
                    rc_coll_free(e);
                rc_coll_free(d);
                rc_coll_free(c);
                rc_system_free(sys);
            }
}

/* The Newton step of the condensation and the cyclic reduction, checked against the residual
 * function itself: (F(X + e dX) - F(X - e dX)) / 2e = J dX must equal -F(X) (to O(e^2) and
 * rounding, 1e-6 of max|F| asserted) for the chain with n = 2, 4, 8, 14 and 34 states, NCOL 2
 * to 5, forced and autonomous (period and parameter free): the stage blocks and solves with
 * the state counts as literals (2 to 4 states, 2 + 2, 4 + 4 and 7 + 7 rest and kinematic
 * states) and the general ones, each literal one also against the general loops on the same
 * system (c->literal = 0: the same step bit for bit). A wrong reduction gives errors of order
 * 1. */
static void test_newton_step_sizes(void **state)
{
    (void)state;
    const int ns[5] = {2, 4, 8, 14, 34};
    for (int in = 0; in < 5; in++)
        for (int ncol = 2; ncol <= 5; ncol++) {
            int n = ns[in], kind = ncol % 2 ? RC_PROBLEM_AUTONOMOUS : RC_PROBLEM_FORCED;
            rc_system *sys = chain_system(n, kind == RC_PROBLEM_FORCED ? 1.0 : 0.0);
            int ifree = 1, ntst = 9;
            rc_coll *c = rc_coll_create(sys, kind, ntst, ncol, 1, 1, &ifree);
            assert_non_null(c);
            int N = rc_coll_size(c), nst = rc_coll_nstage(c), nq = rc_coll_nq(c);
            int nF = nst + ntst * n + nq;
            double *X = calloc((size_t)N, sizeof(double)), *dX = calloc((size_t)N, 8);
            double *Xe = calloc((size_t)N, sizeof(double)), *wY = calloc((size_t)nst, 8);
            double *F0 = calloc((size_t)nF, 8), *Fp = calloc((size_t)nF, 8);
            double *Fm = calloc((size_t)nF, 8);
            for (int i = 0; i < N; i++)
                X[i] = 0.4 * sin(0.37 * i + 0.2) + 0.1 * cos(1.9 * i);
            if (kind == RC_PROBLEM_AUTONOMOUS)
                X[N - nq] = 4.1; /* the period */
            X[N - 1] = 0.02;     /* eps */
            double wq[2][2] = {{0.3, -0.2}, {0.4, 1.1}};
            for (int b = 0; b < nq; b++) {
                for (int i = 0; i < nst; i++)
                    wY[i] = cos((0.11 + 0.05 * b) * i + b) / nst;
                assert_int_equal(rc_coll_set_border(c, b, wY, wq[b], 0.5 + b), RC_OK);
            }
            assert_int_equal(rc_coll_eval(c, X, 1), 0);
            coll_residual(c, F0);
            assert_int_equal(rc_coll_solve(c, dX), 0);
            /* the generic stage loops (c->literal = 0) give the same step bit for bit */
            double *dG = calloc((size_t)N, sizeof(double));
            c->literal = 0;
            assert_int_equal(rc_coll_eval(c, X, 1), 0);
            assert_int_equal(rc_coll_solve(c, dG), 0);
            assert_memory_equal(dX, dG, sizeof(double) * (size_t)N);
            c->literal = 1;
            free(dG);
            double e = 1e-5, fs = 0, err = 0;
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                for (int i = 0; i < N; i++)
                    Xe[i] = X[i] + sgn * e * dX[i];
                assert_int_equal(rc_coll_eval(c, Xe, 0), 0);
                coll_residual(c, sgn > 0 ? Fp : Fm);
            }
            for (int i = 0; i < nF; i++) {
                fs = fmax(fs, fabs(F0[i]));
                err = fmax(err, fabs((Fp[i] - Fm[i]) / (2 * e) + F0[i]));
            }
            assert_true(fs > 1e-2);
            if (!(err <= 1e-6 * fs))
                print_message("n %d NCOL %d: |J dX + F| = %.3g of max|F| %.3g\n", n, ncol, err,
                              fs);
            assert_true(err <= 1e-6 * fs);
            free(X);
            free(dX);
            free(Xe);
            free(wY);
            free(F0);
            free(Fp);
            free(Fm);
            rc_coll_free(c);
            rc_system_free(sys);
        }
}

/* ---- the small kernels of the condensation against the library's (issue 12) ----
 * rc_coll_small_lu_solve must give rc_la_lu_solve's solutions exactly (== compares -0 and +0
 * equal: the documented "up to the sign of zeros") with rc_la_lu's factors at every order up to
 * 17, on the orders unrolled (8, 12, 16) and the others, with 1, 3 and 5 right-hand sides, for
 * general matrices, pivots tied in modulus and a pivot below DBL_MIN;
 * rc_coll_stage_back rc_la_gemv's results up to its m n = 1024 edge (sn 8, 12, 16 unrolled);
 * rc_coll_stage_combine, rc_coll_stage_values and a solution's rows (rc_coll_vec_to_sol) the
 * textbook sums in ascending order, bit for bit, for NCOL 2 to 7. */
static double kern_rand(unsigned long long *x)
{
    *x = *x * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*x >> 11) / 9007199254740992.0 - 0.5;
}

static void check_small_lu(int m, int shape, unsigned long long *seed)
{
    int lda = m + 3, nb = 5;
    double *A = calloc((size_t)lda * m, 8), *B1 = calloc((size_t)lda * nb, 8);
    double *B2 = calloc((size_t)lda * nb, 8);
    int p1[20];
    for (int j = 0; j < m; j++)
        for (int i = 0; i < m; i++)
            A[i + (size_t)lda * j] = kern_rand(seed) + (i == j ? 0.3 : 0);
    if (shape == 1 && m > 1) { /* ties: the first pivot column holds +-max twice */
        A[0] = 0.75;
        A[m - 1] = -0.75;
    }
    if (shape == 3) /* a pivot below DBL_MIN */
        for (int i = 0; i < m; i++)
            A[i] *= 1e-310;
    assert_int_equal(rc_la_lu(m, m, A, lda, p1), 0);
    for (int nrhs = 1; nrhs <= nb; nrhs += 2) {
        for (size_t k = 0; k < (size_t)lda * nrhs; k++)
            B1[k] = B2[k] = kern_rand(seed);
        rc_coll_small_lu_solve(m, nrhs, A, lda, p1, B1, lda);
        assert_int_equal(rc_la_lu_solve('N', m, nrhs, A, lda, p1, B2, lda), 0);
        for (int c = 0; c < nrhs; c++)
            for (int i = 0; i < m; i++)
                if (B1[i + (size_t)lda * c] != B2[i + (size_t)lda * c])
                    fail_msg("order %d shape %d nrhs %d: x[%d] %.17g against %.17g", m, shape, nrhs,
                             i, B1[i + (size_t)lda * c], B2[i + (size_t)lda * c]);
    }
    free(A);
    free(B1);
    free(B2);
}

/* ---- the stage solves of four intervals in lanes (issue 12) ----
 * rc_coll_lane_lu_solve, four intervals a call from rc_coll_lane_pack's copy of their factors,
 * the remainder of 1 to 3 intervals by rc_coll_small_lu_solve, must give rc_la_lu_solve's
 * solutions bit for bit (memcmp) for random well-conditioned blocks of the orders unrolled (8,
 * 12, 16) and others (7, 13), for 1 to 7 intervals, 1 and 3 right-hand sides, with pivots
 * that differ between the four intervals (a permutation, shifted by the interval, dominant in
 * each block: well conditioned). */
static void check_lanes(int m, int N, int nrhs, unsigned long long *seed)
{
    int lda = m + 1, ldb = m + 2;
    double *A = calloc((size_t)N * lda * m, 8), *B1 = calloc((size_t)N * ldb * nrhs, 8);
    double *B2 = calloc((size_t)N * ldb * nrhs, 8), *Lp = calloc((size_t)4 * m * m, 8);
    int *piv = calloc((size_t)N * m, sizeof(int)), npiv = 0;
    for (int j = 0; j < N; j++) {
        double *Aj = A + (size_t)j * lda * m;
        for (int k = 0; k < m; k++)
            for (int i = 0; i < m; i++)
                Aj[i + (size_t)lda * k] = kern_rand(seed) + (i == (k + j + 1) % m ? 1.5 : 0);
        assert_int_equal(rc_la_lu(m, m, Aj, lda, piv + (size_t)j * m), 0);
        for (int i = 0; i < m; i++)
            npiv += piv[(size_t)j * m + i] != i + 1;
    }
    assert_true(npiv > 0); /* the interchanges are exercised */
    for (size_t k = 0; k < (size_t)N * ldb * nrhs; k++)
        B1[k] = B2[k] = kern_rand(seed);
    int j = 0;
    for (; j + 4 <= N; j += 4) {
        const double *LU[4];
        const int *ip[4];
        double *b[4];
        for (int l = 0; l < 4; l++) {
            LU[l] = A + (size_t)(j + l) * lda * m;
            ip[l] = piv + (size_t)(j + l) * m;
            b[l] = B1 + (size_t)(j + l) * ldb * nrhs;
        }
        rc_coll_lane_pack(m, LU, lda, Lp);
        rc_coll_lane_lu_solve(m, nrhs, Lp, ip, b, ldb);
    }
    for (; j < N; j++)
        rc_coll_small_lu_solve(m, nrhs, A + (size_t)j * lda * m, lda, piv + (size_t)j * m,
                               B1 + (size_t)j * ldb * nrhs, ldb);
    for (j = 0; j < N; j++)
        assert_int_equal(rc_la_lu_solve('N', m, nrhs, A + (size_t)j * lda * m, lda,
                                        piv + (size_t)j * m, B2 + (size_t)j * ldb * nrhs, ldb),
                         0);
    if (memcmp(B1, B2, sizeof(double) * (size_t)N * ldb * nrhs) != 0)
        fail_msg("lanes: order %d, %d intervals, %d right-hand sides differ", m, N, nrhs);
    free(A);
    free(B1);
    free(B2);
    free(Lp);
    free(piv);
}

static void test_lane_solves(void **state)
{
    (void)state;
    unsigned long long seed = 424242;
    const int orders[5] = {8, 12, 16, 7, 13};
    for (int t = 0; t < 5; t++)
        for (int N = 1; N <= 7; N++)
            for (int nrhs = 1; nrhs <= 3; nrhs += 2)
                check_lanes(orders[t], N, nrhs, &seed);
}

static void test_small_kernels(void **state)
{
    (void)state;
    unsigned long long seed = 12345;
    for (int m = 1; m <= 17; m++)
        for (int shape = 0; shape < 4; shape += shape == 1 ? 2 : 1)
            check_small_lu(m, shape, &seed);
    /* the back substitution against two rc_la_gemv calls, to sn max(n, nq) = 1024 */
    const int sz[7][3] = {{4, 2, 0},  {8, 2, 1},   {12, 3, 1}, {16, 4, 2},
                          {35, 7, 1}, {56, 14, 2}, {64, 16, 1}};
    for (int t = 0; t < 7; t++) {
        int sn = sz[t][0], n = sz[t][1], nq = sz[t][2];
        double W[64 * 18], x[16], q[2], WG[64], d1[64], d2[64];
        for (int k = 0; k < sn * (n + nq); k++)
            W[k] = kern_rand(&seed);
        for (int k = 0; k < n; k++)
            x[k] = kern_rand(&seed);
        for (int k = 0; k < nq; k++)
            q[k] = kern_rand(&seed);
        for (int r = 0; r < sn; r++) {
            WG[r] = kern_rand(&seed);
            d2[r] = -WG[r];
        }
        rc_coll_stage_back(sn, n, nq, W, x, q, WG, d1);
        rc_la_gemv('N', sn, n, -1.0, W, sn, x, 1.0, d2);
        if (nq > 0)
            rc_la_gemv('N', sn, nq, -1.0, W + (size_t)sn * n, sn, q, 1.0, d2);
        for (int r = 0; r < sn; r++)
            assert_true(d1[r] == d2[r]);
    }
    /* the collocation sums of the reduced solves */
    for (int s = RC_NCOL_MIN; s <= RC_NCOL_MAX; s++) {
        rc_gauss g;
        assert_int_equal(rc_gauss_init(&g, s), 0);
        for (int nk = 1; nk <= 10; nk += 3) {
            double in[RC_NCOL_MAX * 10], out[RC_NCOL_MAX * 10], th = 0.37 + kern_rand(&seed);
            for (int k = 0; k < s * nk; k++)
                in[k] = kern_rand(&seed);
            rc_coll_stage_combine(s, g.a, nk, th, in, out);
            for (int k = 0; k < s; k++)
                for (int a = 0; a < nk; a++) {
                    double o = 0;
                    for (int l = 0; l < s; l++)
                        o += g.a[k * s + l] * in[l * nk + a];
                    o *= th;
                    assert_true(memcmp(&o, &out[k * nk + a], sizeof o) == 0);
                }
        }
    }
    /* the stage values, on a non-uniform mesh, for n = 2 and 6 */
    for (int m = 1; m <= 3; m += 2)
        for (int s = RC_NCOL_MIN; s <= RC_NCOL_MAX; s++) {
            int n = 2 * m, ntst = 5;
            rc_system *sys = rc_system_create(n, 4);
            rc_system_set_rhs(sys, chain_rhs, RC_DERIV_DFDU);
            rc_system_set_par(sys, 2, "m", m);
            rc_system_set_forcing_period(sys, kin_period);
            int ifree = 1;
            rc_coll *c = rc_coll_create(sys, RC_PROBLEM_FORCED, ntst, s, 1, 1, &ifree);
            assert_non_null(c);
            double mesh[6] = {0, 0.13, 0.4, 0.41, 0.77, 1};
            assert_int_equal(rc_coll_set_mesh(c, mesh), RC_OK);
            int N = rc_coll_size(c), nst = rc_coll_nstage(c);
            double *X = calloc((size_t)N, 8), *Y = calloc((size_t)nst, 8);
            for (int i = 0; i < N; i++)
                X[i] = kern_rand(&seed);
            rc_coll_stage_values(c, X, Y);
            rc_sol *sol = rc_sol_create(RC_PROBLEM_FORCED, n, 4, ntst, s);
            assert_non_null(sol);
            assert_int_equal(rc_coll_vec_to_sol(c, X, sol), RC_OK);
            for (int j = 0; j < ntst; j++)
                for (int k = 0; k < s; k++)
                    for (int i = 0; i < n; i++) {
                        const double *U = X + (size_t)j * n,
                                     *K = X + (size_t)ntst * n + (size_t)j * s * n;
                        double acc = 0;
                        for (int l = 0; l < s; l++)
                            acc += c->g.a[k * s + l] * K[l * n + i];
                        double y = U[i] + (mesh[j + 1] - mesh[j]) * acc;
                        assert_true(memcmp(&y, &Y[((size_t)j * s + k) * n + i], sizeof y) == 0);
                        /* the solution's row k of the interval, from Lrow */
                        acc = 0;
                        for (int l = 0; l < s; l++)
                            acc += c->Lrow[k * s + l] * K[l * n + i];
                        y = U[i] + (mesh[j + 1] - mesh[j]) * acc;
                        assert_true(memcmp(&y, &sol->u[((size_t)j * s + k) * n + i], sizeof y) ==
                                    0);
                    }
            free(X);
            free(Y);
            rc_sol_free(sol);
            rc_coll_free(c);
            rc_system_free(sys);
        }
}

/* The stage blocks without kinematic rows (stage_block's own loop for 2 to 4 states and the
 * general one): the factors kept after rc_coll_eval must equal, bit for bit, rc_la_lu of the
 * block delta_kl I - T h a_kl J_k built here from the stored stage Jacobians, for the chain
 * with n = 2 (NCOL 2 to 5) and 4 (NCOL 2) and the seven-state system with eps = 1e-30 (no unit
 * rows; NCOL 2 and 5). */
static void check_stage_blocks(rc_system *sys, int ncol, int kind)
{
    int ifree = 0, ntst = 6, n = rc_system_dim(sys);
    rc_coll *c = rc_coll_create(sys, kind, ntst, ncol, 1, 1, &ifree);
    assert_non_null(c);
    double mesh[7] = {0, 0.1, 0.3, 0.35, 0.6, 0.8, 1};
    assert_int_equal(rc_coll_set_mesh(c, mesh), RC_OK);
    int N = rc_coll_size(c), sn = ncol * n;
    double *X = calloc((size_t)N, 8), *D = calloc((size_t)sn * sn, 8);
    int piv[64];
    for (int i = 0; i < N; i++)
        X[i] = 0.4 * sin(0.37 * i + 0.2) + 0.1 * cos(1.9 * i);
    int nst = rc_coll_nstage(c), nq = rc_coll_nq(c);
    if (kind == RC_PROBLEM_AUTONOMOUS)
        X[N - nq] = 3.3; /* the period */
    X[N - 1] = 1.3;      /* w */
    double *wY = calloc((size_t)nst, 8), wq[2][2] = {{0.3, -0.2}, {0.4, 1.1}};
    for (int b = 0; b < nq; b++) {
        for (int i = 0; i < nst; i++)
            wY[i] = cos((0.11 + 0.05 * b) * i + b) / nst;
        assert_int_equal(rc_coll_set_border(c, b, wY, wq[b], 0.5 + b), RC_OK);
    }
    free(wY);
    int est = rc_coll_eval(c, X, 1);
    if (est)
        print_message("n %d NCOL %d kind %d: %s\n", n, ncol, kind, rc_coll_errmsg(c));
    assert_int_equal(est, 0);
    assert_int_equal(c->nr, n);
    for (int j = 0; j < ntst; j++) {
        double th = c->Tfac * (mesh[j + 1] - mesh[j]);
        for (int k = 0; k < ncol; k++)
            for (int l = 0; l < ncol; l++) {
                double f1 = -th * c->g.a[k * ncol + l];
                const double *Jk = c->Jst + ((size_t)j * ncol + k) * n * n;
                for (int m = 0; m < n; m++)
                    for (int r = 0; r < n; r++)
                        D[(size_t)sn * (l * n + m) + k * n + r] =
                            f1 * Jk[r + n * m] + (l == k && r == m ? 1.0 : 0.0);
            }
        assert_int_equal(rc_la_lu(sn, sn, D, sn, piv), 0);
        const double *Dj = c->D + (size_t)j * sn * sn;
        for (int i = 0; i < sn * sn; i++)
            if (D[i] != Dj[i])
                fail_msg("n %d NCOL %d interval %d: factor entry %d %.17g against %.17g", n, ncol,
                         j, i, Dj[i], D[i]);
        for (int i = 0; i < sn; i++)
            assert_int_equal(piv[i], c->piv[(size_t)j * sn + i]);
    }
    free(X);
    free(D);
    rc_coll_free(c);
}

static void test_stage_blocks(void **state)
{
    (void)state;
    for (int m = 1; m <= 2; m++)
        for (int ncol = 2; ncol <= (m == 1 ? 5 : 2); ncol++) {
            rc_system *sys = rc_system_create(2 * m, 4);
            rc_system_set_rhs(sys, chain_rhs, RC_DERIV_DFDU);
            rc_system_set_par(sys, 0, "w", 1.3);
            rc_system_set_par(sys, 1, "eps", 0.02);
            rc_system_set_par(sys, 2, "m", m);
            rc_system_set_par(sys, 3, "a", 1.0);
            rc_system_set_forcing_period(sys, kin_period);
            check_stage_blocks(sys, ncol, ncol % 2 ? RC_PROBLEM_AUTONOMOUS : RC_PROBLEM_FORCED);
            rc_system_free(sys);
        }
    for (int ncol = 2; ncol <= 5; ncol += 3) {
        rc_system *sys = rc_system_create(7, 2);
        rc_system_set_rhs(sys, kin_rhs, RC_DERIV_DFDU);
        rc_system_set_par(sys, 0, "w", 1.7);
        rc_system_set_par(sys, 1, "eps", 1e-30);
        rc_system_set_forcing_period(sys, kin_period);
        check_stage_blocks(sys, ncol, RC_PROBLEM_FORCED);
        rc_system_free(sys);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sol_eval_polynomials),
        cmocka_unit_test(test_ab_cycles_adapted),
        cmocka_unit_test(test_plp_cycles_adapted),
        cmocka_unit_test(test_tor_long_period_fold),
        cmocka_unit_test(test_error_guard),
        cmocka_unit_test(test_err_estimate_against_error),
        cmocka_unit_test(test_restart_exact),
        cmocka_unit_test(test_restart_fold_other_parameter),
        cmocka_unit_test(test_kinematic_elimination),
        cmocka_unit_test(test_newton_step_sizes),
        cmocka_unit_test(test_small_kernels),
        cmocka_unit_test(test_lane_solves),
        cmocka_unit_test(test_stage_blocks),
        cmocka_unit_test(test_remesh_matches_rows),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
