/* Continuation layer on AUTO-07p's demos pp2, lrz, pp3, tor and plp with their own constants
 * (the systems in systems.h): special points located to EPSS or marked unlocated, STOP and UZR
 * values met exactly whatever else falls in the step, the chord corrector with ITNW = 5, no
 * branch points of orbits without a multiplier at +1; unlocated points in the files and as
 * restarts; branch numbers in files with mixed branch kinds. Reference values are AUTO's
 * (its test log test/hyper.all) or exact. */
#include "test_util.h"

#include "systems.h"

/* pp3's exact branch points: on u = (1, 0, 0) the u2-eigenvalue -p2 + p4 - p6 p1 vanishes at
 * p1 = 0.75; on u3 = 0 the u3-eigenvalue -p3 + p5 u2 vanishes at u2 = 1/6, u1 = 1/3. */
static double pp3_bp2(void) { return (1.0 / 6) * (-0.25 + 4.0 / 3) / (1 - exp(-5.0 / 6)); }

/* The Lorenz pitchfork of the origin at rho = 1 with lrz's constants (DS = 0.1, DSMAX = 5,
 * EPSS = 1e-4): the step over rho = 1 is 0.8 long and its bisection along the step's
 * direction landed on rho = 1 exactly, where the bordered Jacobian is singular, which counted
 * as a failure: the BP went to the step's end, rho = 1.5. */
static void test_lrz_pitchfork(void **state)
{
    (void)state;
    rc_system *s = sys_lrz();
    const char *const kv[] = {"parameter=rho", "ITMX=8",    "ITNW=7",  "NWTN=3",
                              "EPSL=1e-7",     "EPSU=1e-7", "EPSS=1e-4", "DS=0.1",
                              "DSMIN=0.01",    "DSMAX=5",   "NMX=50",  "STOP=30",
                              NULL};
    recorder r = {0};
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&r, RC_PT_BP), 1);
    assert_int_equal(rec_count(&r, RC_PT_BP + RC_PT_UNLOCATED), 0);
    /* regula falsi on the determinant's value, linear in rho along the trivial branch:
     * 1.00000008 (the sign alone, bisected to EPSS * |DS| = 1e-4 * 0.8, gave 0.99995117) */
    assert_true(fabs(rec_find(&r, RC_PT_BP, 0)->par[0] - 1.0) < 1e-6);
    assert_rel(r.p[r.n - 1].par[0], 30.0, 1e-14);
    rec_free(&r);
    rc_system_free(s);
}

/* pp2 from the fish-only equilibrium u = (1, 0) at quota 0 (AUTO's branch 2, run the other
 * way): its fold (AUTO 0.832929) and the branch point where the sharks' eigenvalue -1 + 3 u1
 * vanishes, quota = (2/3) / (1 - exp(-5/3)) (AUTO 0.821904). The chord corrector used to
 * fail next to the BP, which was then written at the step's end, quota 0.808374. */
static void test_pp2_branch_point(void **state)
{
    (void)state;
    double fish = 1;
    rc_system *s = sys_pp2(0, &fish);
    /* AUTO's step rule and predictor, as AUTO's run (the curve control steps differently
     * near the BP at 0.6, where the corrector may land on either branch) */
    const char *const kv[] = {"parameter=quota", "DS=0.02", "DSMIN=0.01", "DSMAX=0.06",
                              "NMX=100",         "STOP=0,1", "CURVE_TOL=0",
                              "predictor=tangent", NULL};
    recorder r = {0};
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    rec_point *lp = rec_find(&r, RC_PT_LP, 0), *bp = rec_find(&r, RC_PT_BP, 0);
    assert_non_null(lp);
    assert_non_null(bp);
    assert_true(lp < bp);
    assert_true(fabs(lp->par[0] - 0.832929) < 1e-6);
    /* EPSS 1e-7 of a 0.06 step */
    assert_true(fabs(bp->par[0] - (2.0 / 3) / (1 - exp(-5.0 / 3))) < 1e-8);
    assert_true(fabs(bp->l2 - 1.0 / 3) < 1e-8);
    /* further on the branch passes the BP with the trivial branch at quota 0.6 (u = 0) and the
     * corrector lands on the trivial branch: the step between the two branches holds no BP
     * that could be located (one was "located" at 0.600248, on the trivial branch), and the BP
     * at 0.6 is found on the trivial branch. Every located BP is an exact one. */
    int n06 = 0;
    for (int i = 0; i < r.n; i++) {
        if (r.p[i].type != RC_PT_BP || &r.p[i] == bp)
            continue;
        assert_true(fabs(r.p[i].par[0] - 0.6) < 1e-8);
        n06++;
    }
    assert_int_equal(n06, 1);
    rec_free(&r);
    rc_system_free(s);
}

/* pp3 as in its demo: ITNW = 5 throughout. The trivial branch's BP at p1 = 0.75, the switched
 * branch's HB (AUTO 0.459600) and BP (exact above; the chord corrector failed there and the
 * BP went to 0.317945), then the orbits from the HB with IAD = 0, UZR and the STOP at 0.3:
 * the BP of orbits (AUTO 0.301234) and the STOP fall in one step. Before, the failed BP
 * location and the STOP were both written at the step's end, p1 = 0.2903. */
/* pp3's run keys (its c.pp3: ITNW = 5) followed by `more` (NULL-terminated); in kv. */
static const char *const *pp3_keys(const char **kv, const char *const *more)
{
    static const char *const base[] = {"parameter=p1", "NTST=20",   "ITMX=9",     "ITNW=5",
                                       "NWTN=3",       "EPSL=1e-8", "EPSU=1e-8",  "EPSS=1e-6",
                                       "DS=0.01",      "DSMIN=1e-4", "DSMAX=0.02", "NMX=200"};
    int n = 0;
    for (size_t i = 0; i < sizeof base / sizeof base[0]; i++)
        kv[n++] = base[i];
    while (*more)
        kv[n++] = *more++;
    kv[n] = NULL;
    return kv;
}

static void test_pp3_stop_after_bp(void **state)
{
    (void)state;
    rc_system *s = sys_pp3();
    const char *kv[32];
    const char *const eq[] = {"STOP=1,0", NULL}, *const eq2[] = {"STOP=1,0", "DS=-0.01", NULL};
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(s, pp3_keys(kv, eq), &r, NULL, 0), RC_DONE);
    rec_point *bp = rec_find(&r, RC_PT_BP, 0);
    assert_non_null(bp);
    assert_true(fabs(bp->par[0] - 0.75) < 1e-7);
    /* the other branch, towards smaller p1 */
    recorder o = {0};
    o.keep_sols = 1;
    assert_int_equal(run_from_restart(s, pp3_keys(kv, eq2), bp->sol, RC_PT_BP, bp->tan, &o, NULL, 0),
                     RC_DONE);
    rec_point *hb = rec_find(&o, RC_PT_HB, 0), *bp2 = rec_find(&o, RC_PT_BP, 0);
    assert_non_null(hb);
    assert_non_null(bp2);
    assert_true(fabs(hb->par[0] - 0.459600) < 1e-6);
    assert_true(fabs(bp2->par[0] - pp3_bp2()) < 1e-7);
    assert_int_equal(rec_count(&o, RC_PT_BP + RC_PT_UNLOCATED), 0);
    /* orbits from the HB */
    const char *const orb[] = {"problem=autonomous", "IAD=0", "STOP=1,0,0.3",
                               "UZR=0.15,0.2,0.25,0.35,0.4", NULL};
    recorder p = {0};
    assert_int_equal(run_from_restart(s, pp3_keys(kv, orb), hb->sol, RC_PT_HB, NULL, &p, NULL, 0),
                     RC_DONE);
    assert_int_equal(rec_count(&p, RC_PT_UZ), 2);
    assert_rel(rec_find(&p, RC_PT_UZ, 0)->par[0], 0.4, 1e-14);
    assert_rel(rec_find(&p, RC_PT_UZ, 1)->par[0], 0.35, 1e-14);
    rec_point *bpo = rec_find(&p, RC_PT_BP, 0);
    assert_non_null(bpo);
    assert_true(fabs(bpo->par[0] - 0.301234) < 2e-6);
    /* the located BP: a second multiplier at +1 */
    int near1 = 0;
    for (int i = 0; i < bpo->nmult; i++)
        near1 += hypot(bpo->mr[i] - 1, bpo->mi[i]) < 1e-4;
    assert_int_equal(near1, 2);
    /* then the STOP, exactly, as the last point */
    rec_point *last = &p.p[p.n - 1];
    assert_int_equal(last->type, RC_PT_EP);
    assert_rel(last->par[0], 0.3, 1e-14);
    assert_true(bpo == last - 1);
    assert_int_equal(rec_count(&p, RC_PT_BP + RC_PT_UNLOCATED), 0);
    rec_free(&p);
    /* with the mesh adapted (IAD = 3) the chord corrector failed by a hair (last correction
     * 1.07e-8 against EPSU 1e-8) until the branch ended in MX at p1 = 0.4379; with its Newton
     * fallback the branch reaches the STOP */
    const char *const orb3[] = {"problem=autonomous", "STOP=1,0,0.3", "UZR=0.35,0.4", NULL};
    assert_int_equal(run_from_restart(s, pp3_keys(kv, orb3), hb->sol, RC_PT_HB, NULL, &p, NULL, 0),
                     RC_DONE);
    assert_int_equal(rec_count(&p, RC_PT_MX), 0);
    assert_int_equal(rec_count(&p, RC_PT_UZ), 2);
    assert_int_equal(p.p[p.n - 1].type, RC_PT_EP);
    assert_rel(p.p[p.n - 1].par[0], 0.3, 1e-14);
    rec_free(&p);
    rec_free(&o);
    rec_free(&r);
    rc_system_free(s);
}

/* tor's symmetric orbits from the HB (its demo's constants): strongly unstable orbits
 * (multipliers up to 1e3) with folds where the near-Jordan pair of multipliers is resolved
 * poorly. The folds are found as LP (AUTO: -0.584335, -0.832514, -0.787590, -0.799899) and
 * the branch points of orbits are located: AUTO's two (-0.587029, -0.832438) and the two next
 * to its folds at -0.787590 and -0.799899, which AUTO does not report and mesh refinement
 * confirms (NTST 80 and 160: -0.7875928462, -0.7998991433, two multipliers at +1). Before,
 * the BP at -0.78759 was rejected: its multiplier pair came out 0.028 from +1 at NTST 20. */
static void test_tor_folds_not_branch_points(void **state)
{
    (void)state;
    rc_system *s = sys_tor();
    const char *const kv[] = {"parameter=rn", "NTST=20",   "ITMX=8",     "ITNW=5",
                              "NWTN=3",       "EPSL=1e-7", "EPSU=1e-7",  "EPSS=1e-5",
                              "DS=0.001",     "DSMIN=1e-5", "DSMAX=0.01", "NMX=125",
                              "STOP=-0.9,-0.4", NULL};
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    rec_point *hb = rec_find(&r, RC_PT_HB, 0);
    assert_non_null(hb);
    assert_true(fabs(hb->par[0] - -0.589337) < 1e-6);
    const char *const kv2[] = {"problem=autonomous", "parameter=rn", "NTST=20",   "IAD=3",
                               "ITMX=8",             "ITNW=5",       "NWTN=3",    "EPSL=1e-7",
                               "EPSU=1e-7",          "EPSS=1e-5",    "DS=0.001",  "DSMIN=1e-5",
                               "DSMAX=0.01",         "NMX=103",       NULL};
    recorder o = {0};
    assert_int_equal(run_from_restart(s, kv2, hb->sol, RC_PT_HB, NULL, &o, NULL, 0), RC_DONE);
    static const double lp[4] = {-0.584335, -0.832514, -0.787590, -0.799899};
    static const double bp[4] = {-0.587029, -0.8324379313, -0.7875928462, -0.7998991433};
    /* NTST 20 resolves the period-39 orbits of the last pair to about 2e-6 in rn */
    static const double tol[4] = {2e-6, 2e-6, 2e-6, 5e-6};
    assert_int_equal(rec_count(&o, RC_PT_LP), 4);
    for (int k = 0; k < 4; k++)
        assert_true(fabs(rec_find(&o, RC_PT_LP, k)->par[0] - lp[k]) < tol[k]);
    assert_int_equal(rec_count(&o, RC_PT_BP), 4);
    assert_int_equal(rec_count(&o, RC_PT_BP + RC_PT_UNLOCATED), 0);
    for (int k = 0; k < 4; k++)
        assert_true(fabs(rec_find(&o, RC_PT_BP, k)->par[0] - bp[k]) < tol[k]);
    /* the branch goes on past the folds: no reversal at a regular point, the parameter
     * moves monotonically from one fold to the next */
    double dir = 0;
    for (int i = 1; i < o.n; i++) {
        double d = o.p[i].par[0] - o.p[i - 1].par[0];
        if (o.p[i - 1].type == RC_PT_LP || dir == 0)
            dir = d;
        else
            assert_true(d * dir >= 0);
    }
    rec_free(&o);
    rec_free(&r);
    rc_system_free(s);
}

/* The largest and smallest x of an orbit (interpolant at 1000 points). */
static void orbit_range(const rc_sol *q, double *xmax, double *xmin)
{
    double u[8];
    *xmax = -HUGE_VAL;
    *xmin = HUGE_VAL;
    for (int i = 0; i < 1000; i++) {
        rc_sol_eval(q, i / 1000.0, u, NULL);
        *xmax = fmax(*xmax, u[0]);
        *xmin = fmin(*xmin, u[0]);
    }
}

/* Switching at the period doubling of tor's asymmetric orbits (rn = -0.614955): the new
 * branch starts from the PD orbit traversed twice (period 2 T_PD) and leaves it: its orbits
 * are no longer T/2-periodic, x(tau + 1/2) - x(tau) grows from 0 as the branch moves away.
 * Before, a PD of autonomous orbits restarted the same branch (period T_PD). */
static void check_tor_pd_switch(const rc_system *s, const rec_point *pd)
{
    const char *const kv[] = {"problem=autonomous", "parameter=rn", "ITMX=8",    "ITNW=5",
                              "NWTN=3",             "EPSL=1e-7",    "EPSU=1e-7", "EPSS=1e-5",
                              "DS=-0.001",          "DSMIN=1e-5",   "DSMAX=0.01", "NMX=15",
                              NULL};
    recorder q = {0};
    q.keep_sols = 2;
    assert_int_equal(run_from_restart(s, kv, pd->sol, RC_PT_PD, NULL, &q, NULL, 0), RC_DONE);
    assert_true(q.n > 10);
    assert_rel(q.p[0].period, 2 * pd->period, 1e-12);
    double last = 0;
    for (int i = 1; i < q.n; i++) {
        double u1[8], u2[8], d = 0;
        for (int k = 0; k < 500; k++) {
            rc_sol_eval(q.p[i].sol, k / 1000.0, u1, NULL);
            rc_sol_eval(q.p[i].sol, k / 1000.0 + 0.5, u2, NULL);
            d = fmax(d, fabs(u1[0] - u2[0]));
        }
        assert_true(d > last); /* the doubled orbit separates from the old one */
        last = d;
        assert_rel(q.p[i].period, 2 * pd->period, 0.05);
    }
    assert_true(last > 1e-2);
    rec_free(&q);
}

/* Switching at tor's branch point of orbits (AUTO's third run, ISW = -1): the branch that
 * bifurcates there has its torus point at rn = -0.591650 and its period doubling at -0.614955
 * (AUTO, test/hyper.all; to 1e-6), and its orbits have lost the symmetry u -> -u of the
 * branch from the Hopf point: max x + min x is 0 on the old branch, not on the new one, with
 * opposite signs in the two directions (mirror images). Before, a BP of autonomous orbits
 * was refused with switch = bp and restarted the same branch with switch = auto. */
static void test_tor_switch_at_bp_of_orbits(void **state)
{
    (void)state;
    rc_system *s = sys_tor();
    const char *const kv[] = {"parameter=rn", "NTST=25",   "ITMX=8",     "ITNW=5",
                              "NWTN=3",       "EPSL=1e-7", "EPSU=1e-7",  "EPSS=1e-5",
                              "DS=0.001",     "DSMIN=1e-5", "DSMAX=0.01", "NMX=125",
                              "STOP=-0.9,-0.4", "CURVE_TOL=0", "predictor=tangent", NULL};
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    /* AUTO's step rule and predictor (AUTO's runs): NMX = 40 of its steps reach the BP */
    const char *const kv2[] = {"problem=autonomous", "parameter=rn", "NTST=25",   "IAD=0",
                               "ITMX=8",             "ITNW=5",       "NWTN=3",    "EPSL=1e-7",
                               "EPSU=1e-7",          "EPSS=1e-5",    "DS=0.001",  "DSMIN=1e-5",
                               "DSMAX=0.01",         "NMX=40",       "CURVE_TOL=0",
                               "predictor=tangent",  NULL};
    recorder o = {0};
    o.keep_sols = 1;
    assert_int_equal(run_from_restart(s, kv2, rec_find(&r, RC_PT_HB, 0)->sol, RC_PT_HB, NULL,
                                      &o, NULL, 0),
                     RC_DONE);
    rec_point *bp = rec_find(&o, RC_PT_BP, 0);
    assert_non_null(bp);
    double hi, lo;
    orbit_range(bp->sol, &hi, &lo);
    assert_true(fabs(hi + lo) < 1e-6 * hi);
    double side[2] = {0, 0};
    for (int dir = 0; dir < 2; dir++) {
        const char *const kv3[] = {"problem=autonomous", "parameter=rn", "ITMX=8",   "ITNW=5",
                                   "NWTN=3",  "EPSL=1e-7", "EPSU=1e-7", "EPSS=1e-5",
                                   dir ? "DS=-0.001" : "DS=0.001", "DSMIN=1e-5",
                                   "DSMAX=0.01", "NMX=25", "CURVE_TOL=0",
                                   "predictor=tangent", NULL};
        recorder q = {0};
        q.keep_sols = 1;
        assert_int_equal(run_from_restart(s, kv3, bp->sol, RC_PT_BP, bp->tan, &q, NULL, 0),
                         RC_DONE);
        rec_point *tr = rec_find(&q, RC_PT_TR, 0), *pd = rec_find(&q, RC_PT_PD, 0);
        assert_non_null(tr);
        assert_non_null(pd);
        assert_true(fabs(tr->par[0] - -0.591650) < 1e-6);
        assert_true(fabs(pd->par[0] - -0.614955) < 1e-6);
        orbit_range(pd->sol, &hi, &lo);
        side[dir] = hi + lo;
        assert_true(fabs(side[dir]) > 1e-2);
        if (dir == 0)
            check_tor_pd_switch(s, pd);
        rec_free(&q);
    }
    assert_true(side[0] * side[1] < 0);
    rec_free(&o);
    rec_free(&r);
    rc_system_free(s);
}

/* plp's orbits from its first HB (c.plp.ps, IAD = 0): a planar autonomous system, where an
 * orbit has one multiplier besides the trivial one, so no branch point of orbits; the fold
 * (AUTO 2.75969) and the STOP at rh = 4 (AUTO's L2 norm there 79.2438). */
static void test_plp_planar_orbits(void **state)
{
    (void)state;
    rc_system *s = sys_plp();
    const char *const kv[] = {"parameter=rh", "NTST=20",   "ITMX=8",    "ITNW=5",
                              "NWTN=3",       "EPSL=1e-9", "EPSU=1e-9", "EPSS=1e-7",
                              "DS=0.1",       "DSMIN=0.01", "DSMAX=3",  "NMX=200",
                              "STOP=6",       NULL};
    recorder r = {0};
    r.keep_sols = 1;
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    rec_point *hb = rec_find(&r, RC_PT_HB, 0);
    assert_non_null(hb);
    assert_true(fabs(hb->par[3] - 3.49995) < 1e-5);
    const char *const kv2[] = {"problem=autonomous", "parameter=rh", "NTST=20",    "IAD=0",
                               "ITMX=8",             "ITNW=5",       "NWTN=3",     "EPSL=1e-8",
                               "EPSU=1e-8",          "EPSS=1e-6",    "DS=0.1",     "DSMIN=1e-4",
                               "DSMAX=3",            "NMX=500",      "STOP=4",     NULL};
    recorder o = {0};
    assert_int_equal(run_from_restart(s, kv2, hb->sol, RC_PT_HB, NULL, &o, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&o, RC_PT_LP), 1);
    assert_true(fabs(rec_find(&o, RC_PT_LP, 0)->par[3] - 2.75969) < 1e-5);
    assert_int_equal(rec_count(&o, RC_PT_BP) + rec_count(&o, RC_PT_BP + RC_PT_UNLOCATED), 0);
    assert_rel(o.p[o.n - 1].par[3], 4.0, 1e-14);
    assert_rel(o.p[o.n - 1].l2, 79.2438, 1e-5);
    rec_free(&o);
    rec_free(&r);
    rc_system_free(s);
}

/* ---- two folds in one step ---- */

/* u' = p - u^3 + a u: an S-shaped branch with folds at u = -+sqrt(a/3), p = +-(2a/3)sqrt(a/3) */
static int scurve_rhs(double t, const double *u, const double *p, double *f, double *J,
                      double *Jp, void *ctx)
{
    (void)t, (void)Jp, (void)ctx;
    f[0] = p[0] - u[0] * u[0] * u[0] + p[1] * u[0];
    if (J)
        J[0] = -3 * u[0] * u[0] + p[1];
    return 0;
}
static int scurve_start(double t, const double *p, double *u, void *ctx)
{
    (void)t, (void)p, (void)ctx;
    u[0] = -1;
    return 0;
}

/* A recorder that also keeps the notes of regular points. */
typedef struct note_rec {
    recorder r;
    int nnotes;
    char last[600];
} note_rec;

static int note_cb(const rc_point *p, void *ctx)
{
    note_rec *n = ctx;
    if (p->reason && strstr(p->reason, "two folds")) {
        n->nnotes++;
        snprintf(n->last, sizeof n->last, "%s", p->reason);
    }
    return rec_cb(p, &n->r);
}

/* The S-curve of the two-fold tests: a = 0.003, from p = -0.97 (the caller frees it). */
static rc_system *scurve_system(void)
{
    rc_system *s = rc_system_create(1, 2);
    rc_system_set_rhs(s, scurve_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "p", -0.97);
    rc_system_set_par(s, 1, "a", 0.003);
    rc_system_set_start(s, scurve_start);
    return s;
}

/* Runs kv on s into n (its points and the notes of two folds in one step). */
static void run_noted(rc_system *s, const char *const *kv, note_rec *n)
{
    rc_cont *c = rc_cont_create(s);
    set_keys(c, kv);
    rc_cont_set_callback(c, note_cb, n);
    assert_int_equal(rc_cont_run(c), RC_DONE);
    rc_cont_free(c);
}

/* With a = 0.003 the two folds are 0.063 apart in u and 1.3e-4 in p: with the iteration count
 * alone (CURVE_TOL = 0) steps of up to 0.5 take them in one step, which is noted; steps of up
 * to 0.002 locate both. The curve control locates both with DSMAX = 0.5 too (the turn of the
 * parameter's column across the folds shortens the steps; test_curve_tol_two_folds). */
static void test_two_folds_in_one_step(void **state)
{
    (void)state;
    rc_system *s = scurve_system();
    double pf = 0.002 * sqrt(0.001);
    for (int k = 0; k < 2; k++) {
        const char *const kv[] = {"parameter=p", "STOP=1", "DS=0.1",
                                  k ? "DSMAX=0.002" : "DSMAX=0.5", "CURVE_TOL=0", NULL};
        note_rec n = {0};
        run_noted(s, kv, &n);
        if (k) {
            assert_int_equal(rec_count(&n.r, RC_PT_LP), 2);
            assert_true(fabs(rec_find(&n.r, RC_PT_LP, 0)->par[0] - pf) < 1e-9);
            assert_true(fabs(rec_find(&n.r, RC_PT_LP, 1)->par[0] + pf) < 1e-9);
            assert_int_equal(n.nnotes, 0);
        } else {
            assert_int_equal(rec_count(&n.r, RC_PT_LP), 0);
            assert_int_equal(n.nnotes, 1);
            assert_non_null(strstr(n.last, "probably two folds within this step"));
        }
        rec_free(&n.r);
    }
    rc_system_free(s);
}

/* The two folds of test_two_folds_in_one_step with DSMAX = 0.5 and the curve control (the
 * default CURVE_TOL): the parameter's column turns across them, so the steps shrink and both
 * are located to the same 1e-9 as with DSMAX = 0.002, and nothing is noted; AUTO's rule alone
 * took them in one step and located neither. */
static void test_curve_tol_two_folds(void **state)
{
    (void)state;
    rc_system *s = scurve_system();
    double pf = 0.002 * sqrt(0.001);
    const char *const kv[] = {"parameter=p", "STOP=1", "DS=0.1", "DSMAX=0.5", NULL};
    note_rec n = {0};
    run_noted(s, kv, &n);
    print_message("%d points\n", n.r.n);
    assert_int_equal(rec_count(&n.r, RC_PT_LP), 2);
    assert_true(fabs(rec_find(&n.r, RC_PT_LP, 0)->par[0] - pf) < 1e-9);
    assert_true(fabs(rec_find(&n.r, RC_PT_LP, 1)->par[0] + pf) < 1e-9);
    assert_int_equal(n.nnotes, 0);
    rec_free(&n.r);
    rc_system_free(s);
}

/* ---- a pair of torus points and a pair of period doublings within one step ---- */

/* A forced linear system whose Floquet multipliers are known in closed form, p = (p, W, ptr,
 * ppd, delta), forcing period 2 pi / W:
 *   u0' = a(p) u0 - w u1 + cos(W t),  u1' = w u0 + a(p) u1   (w = 0.37), multipliers
 *   exp((a -+ i w) 2 pi / W): a torus pair on the unit circle where a = 0. a(p) =
 *   sqrt((p - ptr)^2 + e^2) - sqrt(delta^2 + e^2), e = 3e-3: V-shaped, zero at ptr -+ delta.
 *   (u2, u3)' = (W/2 J + R D R^T) (u2, u3) + (cos(W t), 0), R the rotation by W t / 2,
 *   D = diag(d(p), -0.3): with (u2, u3) = R z, z' = D z, so the monodromy matrix is
 *   R(pi) exp(2 pi D / W) = -exp(2 pi D / W), multipliers -exp(2 pi d / W) and
 *   -exp(-0.6 pi / W): a period doubling where d = 0. d(p) = ((p - ppd)^2 - delta^2) /
 *   (1 + 10 (p - ppd)^2): smooth, zero at ppd -+ delta. */
static int hid_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                   void *ctx)
{
    (void)Jp, (void)ctx;
    const double w = 0.37, e = 3e-3, W = p[1];
    double a = sqrt(pow(p[0] - p[2], 2) + e * e) - sqrt(p[4] * p[4] + e * e);
    double x = p[0] - p[3], d = (x * x - p[4] * p[4]) / (1 + 10 * x * x), d2 = -0.3;
    double c = cos(0.5 * W * t), s = sin(0.5 * W * t), fc = cos(W * t);
    double A[4] = {d * c * c + d2 * s * s, (d - d2) * c * s + 0.5 * W, /* column 0 */
                   (d - d2) * c * s - 0.5 * W, d * s * s + d2 * c * c}; /* column 1 */
    f[0] = a * u[0] - w * u[1] + fc;
    f[1] = w * u[0] + a * u[1];
    f[2] = A[0] * u[2] + A[2] * u[3] + fc;
    f[3] = A[1] * u[2] + A[3] * u[3];
    if (J) {
        memset(J, 0, 16 * sizeof(double));
        J[0] = a, J[1] = w, J[4] = -w, J[5] = a;
        J[2 + 4 * 2] = A[0], J[3 + 4 * 2] = A[1], J[2 + 4 * 3] = A[2], J[3 + 4 * 3] = A[3];
    }
    return 0;
}
static int hid_period(const double *p, double *T, void *ctx)
{
    (void)ctx;
    *T = 2 * M_PI / p[1];
    return 0;
}

/* With DSMAX = 0.5 the steps grow to 0.5 long before the torus points at p = 0.3173 -+ 5e-4
 * and the period doublings at 0.7129 -+ 5e-4: each pair falls into one step, whose ends have
 * the same sign of the test, and none was found. The multiplier nearest the unit circle
 * (the torus pair's modulus V-shaped, the real one's smooth) predicts the hidden zeros, the
 * step is sampled there and all four are located (EPSS 1e-7: to 1e-8), with the curve control
 * and with the iteration count alone. The quadratic predictor's steps put the end of one step
 * 0.011 past the PD pair (at 0.93 of the step) and the first sample on the pair's other flank,
 * at 0.83: the smallest sample is then the step's end, where the search gave up and lost both
 * points; the vertex between the end and its neighbour finds them. */
static void test_pairs_within_one_step(void **state)
{
    (void)state;
    const char *const names[] = {"p", "W", "ptr", "ppd", "delta"};
    const double p[5] = {0, 1, 0.3173, 0.7129, 5e-4};
    rc_system *s = rc_system_create(4, 5);
    rc_system_set_rhs(s, hid_rhs, RC_DERIV_DFDU);
    for (int i = 0; i < 5; i++)
        rc_system_set_par(s, i, names[i], p[i]);
    rc_system_set_forcing_period(s, hid_period);
    const char *const pred[] = {"predictor=tangent", "predictor=tangent", "predictor=quadratic"};
    for (int k = 0; k < 3; k++) {
        const char *const kv[] = {"parameter=p", "NTST=20", "DS=0.05", "DSMAX=0.5", "STOP=1.1",
                                  "EPSS=1e-7", k ? "CURVE_TOL=0" : "CURVE_TOL=0.01", pred[k], NULL};
        recorder r = {0};
        assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
        print_message("%d points, %d TR, %d PD\n", r.n, rec_count(&r, RC_PT_TR),
                      rec_count(&r, RC_PT_PD));
        assert_int_equal(rec_count(&r, RC_PT_TR), 2);
        assert_int_equal(rec_count(&r, RC_PT_PD), 2);
        assert_true(fabs(rec_find(&r, RC_PT_TR, 0)->par[0] - (p[2] - p[4])) < 1e-8);
        assert_true(fabs(rec_find(&r, RC_PT_TR, 1)->par[0] - (p[2] + p[4])) < 1e-8);
        assert_true(fabs(rec_find(&r, RC_PT_PD, 0)->par[0] - (p[3] - p[4])) < 1e-8);
        assert_true(fabs(rec_find(&r, RC_PT_PD, 1)->par[0] - (p[3] + p[4])) < 1e-8);
        rec_free(&r);
    }
    rc_system_free(s);
}

/* Two torus pairs that leave the unit circle 1e-3 apart, p = (p, W, q1, q2): u0' = a1 u0 -
 * 0.37 u1 + cos(W t), u1' = 0.37 u0 + a1 u1, and the same for (u2, u3) with 0.21 and a2,
 * a1 = 0.5 (p - q1), a2 = 0.8 (p - q2): torus points at p = q1 and q2, where the count of
 * multipliers outside the circle goes from 0 to 2 and then 4. */
static int two_tr_rhs(double t, const double *u, const double *p, double *f, double *J,
                      double *Jp, void *ctx)
{
    (void)Jp, (void)ctx;
    const double w[2] = {0.37, 0.21}, a[2] = {0.5 * (p[0] - p[2]), 0.8 * (p[0] - p[3])};
    double fc = cos(p[1] * t);
    if (J)
        memset(J, 0, 16 * sizeof(double));
    for (int b = 0; b < 2; b++) {
        const double *v = u + 2 * b;
        f[2 * b] = a[b] * v[0] - w[b] * v[1] + fc;
        f[2 * b + 1] = w[b] * v[0] + a[b] * v[1];
        if (J) {
            int i = 2 * b;
            J[i + 4 * i] = a[b], J[i + 1 + 4 * i] = w[b];
            J[i + 4 * (i + 1)] = -w[b], J[i + 1 + 4 * (i + 1)] = a[b];
        }
    }
    return 0;
}

/* The torus points of two_tr_rhs at q1 = 0.4113 and q2 = 0.4123 with DSMAX = 0.5: one step
 * takes both pairs out of the circle, the TR test's sign is the same at its ends and neither
 * was found; the count of the multipliers outside tells, the step is split between the
 * crossings and both are located (EPSS 1e-7: to 1e-8). */
static void test_two_torus_pairs_in_one_step(void **state)
{
    (void)state;
    const char *const names[] = {"p", "W", "q1", "q2"};
    const double p[4] = {0, 1, 0.4113, 0.4123};
    rc_system *s = rc_system_create(4, 4);
    rc_system_set_rhs(s, two_tr_rhs, RC_DERIV_DFDU);
    for (int i = 0; i < 4; i++)
        rc_system_set_par(s, i, names[i], p[i]);
    rc_system_set_forcing_period(s, hid_period);
    const char *const kv[] = {"parameter=p", "NTST=20", "DS=0.05", "DSMAX=0.5", "STOP=1",
                              "EPSS=1e-7", "CURVE_TOL=0", NULL};
    recorder r = {0};
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    print_message("%d points, %d TR\n", r.n, rec_count(&r, RC_PT_TR));
    assert_int_equal(rec_count(&r, RC_PT_TR), 2);
    assert_true(fabs(rec_find(&r, RC_PT_TR, 0)->par[0] - p[2]) < 1e-8);
    assert_true(fabs(rec_find(&r, RC_PT_TR, 1)->par[0] - p[3]) < 1e-8);
    rec_free(&r);
    rc_system_free(s);
}

/* ---- unlocated points ---- */

/* u' = p u - u^2 whose right-hand side fails (recoverably) for |p| < 2e-3: the BP at p = 0
 * cannot be located, every point near it fails */
static int holey_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                     void *ctx)
{
    (void)t, (void)Jp, (void)ctx;
    if (fabs(p[0]) < 2e-3)
        return 1;
    f[0] = p[0] * u[0] - u[0] * u[0];
    if (J)
        J[0] = p[0] - 2 * u[0];
    return 0;
}

static char dir[256];

/* The typed setters give the run the text keys give, and one handle reused through
 * rc_cont_reset runs exactly as a new one (pp2 from the fish-only equilibrium, as above) */
static void same_points(const recorder *a, const recorder *b)
{
    assert_int_equal(a->n, b->n);
    for (int i = 0; i < a->n; i++) {
        assert_int_equal(a->p[i].type, b->p[i].type);
        assert_true(a->p[i].par[0] == b->p[i].par[0]); /* bit for bit */
        assert_true(a->p[i].l2 == b->p[i].l2);
    }
}

static void set_typed(rc_cont *c)
{
    assert_int_equal(rc_cont_set(c, "parameter", "quota"), RC_OK);
    assert_int_equal(rc_cont_set_double(c, "DS", 0.02), RC_OK);
    assert_int_equal(rc_cont_set_double(c, "dsmin", 0.01), RC_OK);
    assert_int_equal(rc_cont_set_double(c, "DSMAX", 0.06), RC_OK);
    assert_int_equal(rc_cont_set_int(c, "NMX", 100), RC_OK);
    assert_int_equal(rc_cont_set_double(c, "STOP", 1), RC_OK);
}

static void test_typed_setters_and_reset(void **state)
{
    (void)state;
    double fish = 1;
    rc_system *s = sys_pp2(0, &fish);
    const char *const kv[] = {"parameter=quota", "DS=0.02", "DSMIN=0.01", "DSMAX=0.06",
                              "NMX=100",         "STOP=1",  NULL};
    recorder ref = {0}, r1 = {0}, r2 = {0}, r3 = {0}, r4 = {0};
    assert_int_equal(run_branch(s, kv, &ref, NULL, 0), RC_DONE);
    assert_true(ref.n > 10 && rec_count(&ref, RC_PT_LP) == 1);
    rc_cont *c = rc_cont_create(s);
    assert_int_equal(rc_cont_reset(c), RC_OK); /* before a start: nothing to do */
    set_typed(c);
    rc_cont_set_callback(c, rec_cb, &r1);
    assert_int_equal(rc_cont_run(c), RC_DONE);
    same_points(&ref, &r1);
    /* set after the start: refused until a reset */
    assert_int_equal(rc_cont_set_double(c, "DS", 0.03), RC_ERR_STATE);
    assert_int_equal(rc_cont_reset(c), RC_OK);
    rc_cont_set_callback(c, rec_cb, &r2);
    assert_int_equal(rc_cont_run(c), RC_DONE);
    same_points(&ref, &r2);
    /* reset, another parameter value (by index and by name): as a new handle given it */
    int iq = rc_system_find_par(s, "quota");
    assert_int_equal(rc_cont_reset(c), RC_OK);
    assert_int_equal(rc_cont_set_par(c, iq, 0.1), RC_OK);
    rc_cont_set_callback(c, rec_cb, &r3);
    assert_int_equal(rc_cont_run(c), RC_DONE);
    rc_cont *fresh = rc_cont_create(s);
    set_keys(fresh, kv);
    assert_int_equal(rc_cont_set_double(fresh, "quota", 0.1), RC_OK);
    assert_int_equal(run_and_free(fresh, &r4, NULL, 0), RC_DONE);
    assert_true(r3.p[0].par[0] == 0.1);
    same_points(&r3, &r4);
    /* the checks and messages of the text keys */
    assert_int_equal(rc_cont_reset(c), RC_OK);
    assert_int_equal(rc_cont_set_double(c, "DS", 0), RC_ERR_CONFIG);
    assert_string_equal(rc_errmsg(c), "DS must not be zero (its sign sets the direction)");
    assert_int_equal(rc_cont_set_double(c, "DSMAX", -1), RC_ERR_CONFIG);
    assert_string_equal(rc_errmsg(c), "DSMAX must be positive (got -1)");
    assert_int_equal(rc_cont_set(c, "DSMAX", "-1"), RC_ERR_CONFIG);
    assert_string_equal(rc_errmsg(c), "DSMAX must be positive (got -1)");
    assert_int_equal(rc_cont_set_int(c, "NTST", 0), RC_ERR_CONFIG);
    assert_string_equal(rc_errmsg(c), "NTST must be between 1 and 100000 (got 0)");
    assert_int_equal(rc_cont_set(c, "ntst", "x"), RC_ERR_CONFIG);
    assert_string_equal(rc_errmsg(c), "NTST: 'x' is not an integer");
    assert_int_equal(rc_cont_set_double(c, "NTST", 30), RC_ERR_CONFIG);
    assert_string_equal(rc_errmsg(c), "NTST does not take a number (rc_cont_set or "
                                      "rc_cont_set_int)");
    assert_int_equal(rc_cont_set_int(c, "DS", 1), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set_double(c, "detect", 1), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set_double(c, "nosuch", 1), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set_double(c, "quota", NAN), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set_par(c, 99, 1), RC_ERR_CONFIG);
    assert_int_equal(rc_cont_set_double(c, "THU", 0), RC_OK);
    rc_cont_free(c);
    rec_free(&ref);
    rec_free(&r1);
    rec_free(&r2);
    rec_free(&r3);
    rec_free(&r4);
    rc_system_free(s);
}

static int setup(void **state)
{
    (void)state;
    return test_dir_make(dir, sizeof dir, "cont");
}

static int teardown(void **state)
{
    (void)state;
    return test_dir_remove(dir);
}

/* The BP of the holey system is written as "BP?" (b-, s- and d-file), read back as such, and
 * refused as a switching point; switch = none continues from it. */
static void test_unlocated_branch_point(void **state)
{
    (void)state;
    rc_system *s = rc_system_create(1, 1);
    rc_system_set_rhs(s, holey_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "p", -0.5);
    const char *const kv[] = {"parameter=p", "STOP=0.5", "DSMAX=0.05", NULL};
    recorder r = {0};
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&r, RC_PT_BP), 0);
    assert_int_equal(rec_count(&r, RC_PT_BP + RC_PT_UNLOCATED), 1);
    rec_point *u = rec_find(&r, RC_PT_BP + RC_PT_UNLOCATED, 0);
    assert_true(u->label > 0);
    /* the row is the last converged point before the hole, not beyond the BP */
    assert_true(u->par[0] < -2e-3);
    rec_free(&r);
    assert_string_equal(rc_point_type_str(RC_PT_BP + RC_PT_UNLOCATED), "BP?");
    assert_int_equal(rc_point_type_from_str("bp?"), RC_PT_BP + RC_PT_UNLOCATED);
    assert_int_equal(rc_point_type_unlocated(RC_PT_BP), 0);

    assert_int_equal(run_into_files(dir, s, kv, RC_OUTPUT_REPLACE, NULL, 0, NULL), RC_DONE);
    char b[300], sp[300];
    snprintf(b, sizeof b, "%s/b.t", dir);
    snprintf(sp, sizeof sp, "%s/s.t", dir);
    rc_error e;
    rc_table *t = rc_table_read(b, &e);
    assert_non_null(t);
    int cty = rc_table_column(t, "TY"), clab = rc_table_column(t, "LAB"), lab = 0, n = 0;
    for (int i = 0; i < t->nrow; i++)
        if ((int)t->v[(size_t)i * t->ncol + cty] == RC_PT_BP + RC_PT_UNLOCATED) {
            lab = (int)t->v[(size_t)i * t->ncol + clab];
            n++;
        }
    assert_int_equal(n, 1);
    rc_table_free(t);
    rc_sol *sol = NULL, *tan = NULL;
    int type = -1, br = 0;
    assert_int_equal(rc_io_read_solution(sp, lab, &sol, &tan, &type, &br, s, &e), 0);
    assert_int_equal(type, RC_PT_BP + RC_PT_UNLOCATED);
    /* no branch switching from it, with switch = bp or auto */
    for (int k = 0; k < 2; k++) {
        const char *const kv2[] = {"parameter=p", "STOP=0.5", k ? "switch=bp" : "switch=auto",
                                   NULL};
        rc_cont *c = rc_cont_create(s);
        set_keys(c, kv2);
        assert_int_equal(rc_cont_set_restart(c, sol, type), RC_OK);
        assert_int_equal(rc_cont_set_restart_direction(c, tan), RC_OK);
        assert_int_equal(rc_cont_start(c), RC_ERR_CONFIG);
        assert_non_null(strstr(rc_errmsg(c), "is BP?"));
        assert_non_null(strstr(rc_errmsg(c), "no switching point"));
        rc_cont_free(c);
    }
    const char *const kv3[] = {"parameter=p", "STOP=-0.4", "DS=-0.01", "switch=none", NULL};
    recorder o = {0};
    assert_int_equal(run_from_restart(s, kv3, sol, type, NULL, &o, NULL, 0), RC_DONE);
    assert_rel(o.p[o.n - 1].par[0], -0.4, 1e-14);
    rec_free(&o);
    rc_sol_free(sol);
    rc_sol_free(tan);
    rc_system_free(s);
}

/* A restart block of 2n + 2 states of a forced orbit (the HB locus's layout, which has no
 * orbit loci): without `free` it is no point of any locus of the model, a clear error, not
 * an ordinary start from its first n states. */
static void test_locus_layout_refused(void **state)
{
    (void)state;
    rc_system *s = sys_linear(0.1, 1.0, 1.2);
    rc_sol *sol = rc_sol_create(RC_PROBLEM_FORCED, 2 * 2 + 2, 3, 10, 4);
    assert_non_null(sol);
    sol->period = 2 * M_PI / 1.2;
    rc_cont *c = rc_cont_create(s);
    const char *const kv[] = {"parameter=Omega", "NMX=2", NULL};
    set_keys(c, kv);
    assert_int_equal(rc_cont_set_restart(c, sol, RC_PT_UZ), RC_OK);
    assert_int_equal(rc_cont_start(c), RC_ERR_CONFIG);
    assert_non_null(strstr(rc_errmsg(c), "6 states and 3 parameters: no point of a locus"));
    rc_cont_free(c);
    rc_sol_free(sol);
    rc_system_free(s);
}

/* The largest BR of the data rows of a b-file, read line by line (a file with equilibrium and
 * periodic branches has several column headers). */
static int last_branch(const char *path)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[4096];
    int br = 0;
    while (fgets(line, sizeof line, f))
        if (line[0] != '#' && atoi(line) > br)
            br = atoi(line);
    fclose(f);
    return br;
}

/* Equilibria, then orbits from their HB, then equilibria again in one file: branches 1, 2, 3
 * (the third was numbered 1: the scan for the largest BR read the file as one table, which
 * mixed column headers refuse). */
static void test_branch_numbers_mixed_kinds(void **state)
{
    (void)state;
    rc_system *s = sys_brusselator(1.5, 2.0);
    char b[300], sp[300];
    snprintf(b, sizeof b, "%s/b.t", dir);
    snprintf(sp, sizeof sp, "%s/s.t", dir);
    const char *const kv[] = {"parameter=b", "STOP=4", "DSMAX=0.05", NULL};
    assert_int_equal(run_into_files(dir, s, kv, RC_OUTPUT_REPLACE, NULL, 0, NULL), RC_DONE);
    assert_int_equal(last_branch(b), 1);
    int labels[64], types[64], hb = -1;
    rc_error e;
    int nl = rc_io_list_labels(sp, labels, types, 64, &e);
    for (int i = 0; i < nl; i++)
        if (types[i] == RC_PT_HB)
            hb = labels[i];
    assert_true(hb > 0);
    rc_sol *sol = NULL;
    int type = 0, br = 0;
    assert_int_equal(rc_io_read_solution(sp, hb, &sol, NULL, &type, &br, s, &e), 0);
    const char *const kv2[] = {"problem=autonomous", "parameter=b", "NMX=8", "NTST=20", NULL};
    assert_int_equal(run_into_files(dir, s, kv2, RC_OUTPUT_APPEND, sol, type, NULL), RC_DONE);
    assert_int_equal(last_branch(b), 2);
    rc_sol_free(sol);
    assert_int_equal(rc_io_read_solution(sp, 1, &sol, NULL, &type, &br, s, &e), 0);
    const char *const kv3[] = {"parameter=b", "NMX=5", NULL};
    assert_int_equal(run_into_files(dir, s, kv3, RC_OUTPUT_APPEND, sol, type, NULL), RC_DONE);
    assert_int_equal(last_branch(b), 3);
    rc_sol_free(sol);
    rc_system_free(s);
}

/* Two forced linear oscillators, x1'' + 2 z1 x1' + x1 = cos(W t) and x2'' + 2 z2 w2 x2' +
 * w2^2 x2 = e cos(W t), the output x2: a resonance at w2 of a coordinate too small (e = 1e-3)
 * to weigh in the arclength, as a wheel-hop peak of an acceleration output is for a vehicle's
 * displacements. p = (W, z1, z2, w2, e). */
static int two_osc_rhs(double t, const double *u, const double *p, double *f, double *J,
                       double *Jp, void *ctx)
{
    (void)Jp;
    (void)ctx;
    double c = cos(p[0] * t);
    f[0] = u[1];
    f[1] = -2 * p[1] * u[1] - u[0] + c;
    f[2] = u[3];
    f[3] = -2 * p[2] * p[3] * u[3] - p[3] * p[3] * u[2] + p[4] * c;
    if (J) {
        memset(J, 0, 16 * sizeof(double));
        J[1] = -1;
        J[4] = 1;
        J[5] = -2 * p[1];
        J[3 + 4 * 2] = -p[3] * p[3];
        J[2 + 4 * 3] = 1;
        J[3 + 4 * 3] = -2 * p[2] * p[3];
    }
    return 0;
}
static int two_osc_period(const double *p, double *T, void *ctx)
{
    (void)ctx;
    *T = 2 * M_PI / p[0];
    return 0;
}
static int two_osc_out(double t, const double *u, const double *p, double *y, void *ctx)
{
    (void)t;
    (void)p;
    (void)ctx;
    y[0] = u[2];
    return 0;
}
/* max x2 of the orbit at W: e / sqrt((w2^2 - W^2)^2 + (2 z2 w2 W)^2) */
static double two_osc_max_x2(const double *p, double W)
{
    return p[4] / sqrt(pow(p[3] * p[3] - W * W, 2) + pow(2 * p[2] * p[3] * W, 2));
}

/* The largest distance, in units of the exact curve's range over [w0, w1], between the
 * polyline through the recorded (W, max(x2)) points and the exact curve, sampled finely. */
static double two_osc_polyline_error(const recorder *r, const double *p, double w0, double w1)
{
    double lo = HUGE_VAL, hi = -HUGE_VAL, worst = 0;
    for (int k = 0; k <= 20000; k++) {
        double y = two_osc_max_x2(p, w0 + (w1 - w0) * k / 20000.0);
        lo = fmin(lo, y);
        hi = fmax(hi, y);
    }
    for (int i = 0; i + 1 < r->n; i++) {
        double a = r->p[i].par[0], b = r->p[i + 1].par[0];
        for (int k = 0; k <= 200; k++) {
            double w = a + (b - a) * k / 200.0;
            double y = r->p[i].mon[0] + (r->p[i + 1].mon[0] - r->p[i].mon[0]) * k / 200.0;
            worst = fmax(worst, fabs(y - two_osc_max_x2(p, w)));
        }
    }
    return worst / (hi - lo);
}

/* The drawn curve at a resonance of a small output (the bus example's flat-topped peak): with
 * DSMAX = 0.5 the iteration count alone (CURVE_TOL = 0) takes steps of DSMAX across the
 * resonance of x2 at w2 = 3 (z2 = 0.01: 0.06 wide at half height), whose coordinates hardly
 * change the arclength, and the polyline cuts the peak; the curve control (CURVE_TOL = 0.01)
 * keeps the polyline within 1.4 % of the range of max(x2) everywhere (measured: 0.79 with 43
 * points, 0.0139 with 64; the three-point estimate of the curvature lags behind the peak's
 * top). The branch is exact (a linear system): any deviation is the steps'. */
static void test_curve_tol_resolves_the_peak(void **state)
{
    (void)state;
    const double p[5] = {0.5, 0.1, 0.01, 3, 1e-3};
    const char *const names[] = {"W", "z1", "z2", "w2", "e"}, *const out[] = {"x2"};
    rc_system *s = rc_system_create(4, 5);
    rc_system_set_rhs(s, two_osc_rhs, RC_DERIV_DFDU);
    for (int i = 0; i < 5; i++)
        rc_system_set_par(s, i, names[i], p[i]);
    rc_system_set_forcing_period(s, two_osc_period);
    assert_int_equal(rc_system_set_outputs(s, 1, out, two_osc_out), RC_OK);
    double err[2];
    int npt[2];
    for (int k = 0; k < 2; k++) {
        const char *const kv[] = {"parameter=W", "NTST=20", "DS=0.05", "DSMAX=0.5", "STOP=5",
                                  k ? "CURVE_TOL=0.01" : "CURVE_TOL=0", NULL};
        recorder r = {0};
        assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
        assert_rel(r.p[r.n - 1].par[0], 5.0, 1e-12);
        err[k] = two_osc_polyline_error(&r, p, 0.5, 5);
        npt[k] = r.n;
        rec_free(&r);
    }
    print_message("polyline error: %.4f of the range with %d points (CURVE_TOL 0), %.4f with "
                  "%d (CURVE_TOL 0.01)\n", err[0], npt[0], err[1], npt[1]);
    assert_true(err[0] > 0.1);
    assert_true(err[1] < 0.015);
    rc_system_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lrz_pitchfork),
        cmocka_unit_test(test_pp2_branch_point),
        cmocka_unit_test(test_pp3_stop_after_bp),
        cmocka_unit_test(test_tor_folds_not_branch_points),
        cmocka_unit_test(test_tor_switch_at_bp_of_orbits),
        cmocka_unit_test(test_plp_planar_orbits),
        cmocka_unit_test(test_two_folds_in_one_step),
        cmocka_unit_test(test_curve_tol_two_folds),
        cmocka_unit_test(test_pairs_within_one_step),
        cmocka_unit_test(test_two_torus_pairs_in_one_step),
        cmocka_unit_test(test_typed_setters_and_reset),
        cmocka_unit_test_setup_teardown(test_unlocated_branch_point, setup, teardown),
        cmocka_unit_test_setup_teardown(test_branch_numbers_mixed_kinds, setup, teardown),
        cmocka_unit_test(test_curve_tol_resolves_the_peak),
        cmocka_unit_test(test_locus_layout_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
