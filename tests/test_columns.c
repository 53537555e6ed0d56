/* UZR and STOP on b-file columns other than parameters, stops at the n-th point of a type, and
 * user columns (rc_system_add_column), against closed forms: the amplitude and the multiplier
 * of a forced linear oscillator, the equilibria of u' = p + u - u^3 (its L2 norm and its two
 * folds), and the circles of a Hopf normal form whose period depends on the amplitude. */
#include "test_util.h"

#include "systems.h"

/* monitors of a system without outputs: max, min, rms of each state */
enum { MAX_U1, MIN_U1, RMS_U1, MAX_U2 };

/* x'' + 2 zeta wn x' + wn^2 x = cos(Omega t): the amplitude of x is
 * A = 1 / sqrt((wn^2 - Omega^2)^2 + (2 zeta wn Omega)^2), the multipliers' modulus
 * exp(-zeta wn T) with T = 2 pi / Omega. max(u1) = A is met at Omega^2 = s, the smaller root of
 * s^2 + (4 zeta^2 wn^2 - 2 wn^2) s + wn^4 - 1/A^2 = 0; MU = m at Omega = -2 pi zeta wn / ln m;
 * rms(u1) = A / sqrt(2). */
static void test_forced_linear_columns(void **state)
{
    (void)state;
    const double z = 0.1, wn = 1.3, A = 1.7, m = 0.45, R = 0.9;
    rc_system *s = sys_linear(z, wn, 0.5);
    const char *const kv[] = {"parameter=Omega", "DS=0.02", "DSMAX=0.05", "NMX=200",
                              "STOP=3, max(u1)=1.7", "UZR=MU=0.45, rms(U1)=0.9", NULL};
    recorder r = {0};
    char err[RC_ERRMSG_MAX];
    assert_int_equal(run_branch(s, kv, &r, err, sizeof err), RC_DONE);
    double b = 4 * z * z * wn * wn - 2 * wn * wn, c = pow(wn, 4) - 1 / (A * A);
    double om_stop = sqrt((-b - sqrt(b * b - 4 * c)) / 2);
    double om_mu = -2 * M_PI * z * wn / log(m);
    /* rms = R: amplitude R sqrt(2), the same quadratic */
    double c2 = pow(wn, 4) - 1 / (2 * R * R), om_rms = sqrt((-b - sqrt(b * b - 4 * c2)) / 2);
    assert_true(om_rms < om_mu && om_mu < om_stop);
    /* in their order along the branch: the UZ points, then the STOP as the last row */
    assert_int_equal(rec_count(&r, RC_PT_UZ), 2);
    rec_point *u1 = rec_find(&r, RC_PT_UZ, 0), *u2 = rec_find(&r, RC_PT_UZ, 1);
    assert_true(fabs(u1->mon[RMS_U1] - R) < 1e-9);
    assert_true(fabs(u1->par[2] - om_rms) < 1e-8);
    assert_true(fabs(u2->mu - m) < 1e-9);
    assert_true(fabs(u2->par[2] - om_mu) < 1e-8);
    rec_point *last = &r.p[r.n - 1];
    assert_int_equal(last->type, RC_PT_EP);
    assert_true(u2 < last);
    assert_true(fabs(last->mon[MAX_U1] - A) < 1e-9);
    assert_true(fabs(last->par[2] - om_stop) < 1e-8);
    rec_free(&r);
    rc_system_free(s);
}

/* ---- u' = p + u - u^3: p = u^3 - u, folds at u = -+1/sqrt(3), p = +-2/(3 sqrt(3)) ---- */
static int scurve_rhs(double t, const double *u, const double *p, double *f, double *J,
                      double *Jp, void *ctx)
{
    (void)t, (void)Jp, (void)ctx;
    f[0] = p[0] + u[0] - u[0] * u[0] * u[0];
    if (J)
        J[0] = 1 - 3 * u[0] * u[0];
    return 0;
}
/* the lower equilibrium at p = -1: the real root of u^3 - u + 1 = 0 */
static int scurve_start(double t, const double *p, double *u, void *ctx)
{
    (void)t, (void)p, (void)ctx;
    u[0] = -1.324717957244746;
    return 0;
}
static rc_system *sys_scurve(void)
{
    rc_system *s = rc_system_create(1, 1);
    rc_system_set_rhs(s, scurve_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "p", -1.0);
    rc_system_set_start(s, scurve_start);
    return s;
}

/* STOP = LP2 ends the branch at the second fold, an LP row; L2 = |u| = 0.9 is met on the lower
 * branch at p = 0.9 - 0.729; with STOP = L2=0.3 the branch ends on the middle branch at
 * u = -0.3, p = 0.273, after the first fold. */
static void test_equilibrium_l2_and_second_fold(void **state)
{
    (void)state;
    rc_system *s = sys_scurve();
    const double plp = 2 / (3 * sqrt(3.0));
    const char *const kv[] = {"parameter=p", "DS=0.05", "DSMAX=0.1", "NMX=200",
                              "STOP=2, LP2",   "UZR=L2=0.9", NULL};
    recorder r = {0};
    assert_int_equal(run_branch(s, kv, &r, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&r, RC_PT_LP), 2);
    assert_int_equal(rec_count(&r, RC_PT_UZ), 1);
    rec_point *uz = rec_find(&r, RC_PT_UZ, 0), *last = &r.p[r.n - 1];
    assert_true(fabs(uz->l2 - 0.9) < 1e-12);
    assert_true(fabs(uz->par[0] - (0.9 - 0.729)) < 1e-10);
    assert_true(fabs(rec_find(&r, RC_PT_LP, 0)->par[0] - plp) < 1e-9);
    /* the branch ends at the second LP: no EP row after it */
    assert_int_equal(last->type, RC_PT_LP);
    assert_true(fabs(last->par[0] + plp) < 1e-9);
    assert_true(fabs(last->l2 - 1 / sqrt(3.0)) < 1e-4);
    rec_free(&r);

    const char *const kv2[] = {"parameter=p", "DS=0.05", "DSMAX=0.1", "NMX=200",
                               "STOP=2, L2=0.3", NULL};
    assert_int_equal(run_branch(s, kv2, &r, NULL, 0), RC_DONE);
    assert_int_equal(rec_count(&r, RC_PT_LP), 1);
    last = &r.p[r.n - 1];
    assert_int_equal(last->type, RC_PT_EP);
    assert_true(fabs(last->l2 - 0.3) < 1e-12);
    assert_true(fabs(last->par[0] - 0.273) < 1e-10);
    rec_free(&r);
    rc_system_free(s);
}

/* ---- x' = (p - r^2) x - (1 + r^2) y, y' = (1 + r^2) x + (p - r^2) y: a Hopf point at p = 0,
 * orbits r = sqrt(p) with period 2 pi / (1 + p) ---- */
static int hopf_rhs(double t, const double *u, const double *p, double *f, double *J,
                    double *Jp, void *ctx)
{
    (void)t, (void)J, (void)Jp, (void)ctx;
    double r2 = u[0] * u[0] + u[1] * u[1];
    f[0] = (p[0] - r2) * u[0] - (1 + r2) * u[1];
    f[1] = (1 + r2) * u[0] + (p[0] - r2) * u[1];
    return 0;
}
/* the user column rsq: r^2 at t = 0 */
static int rsq_column(const rc_sol *sol, double *value, void *ctx)
{
    (void)ctx;
    *value = sol->u[0] * sol->u[0] + sol->u[1] * sol->u[1];
    return 0;
}
/* the user column xbar: the mean of x over the period (0 on every circle) */
static int xbar_column(const rc_sol *sol, double *value, void *ctx)
{
    (void)ctx;
    *value = rc_sol_integral(sol, 0);
    return 0;
}
static rc_system *sys_hopf(void)
{
    rc_system *s = rc_system_create(2, 1);
    rc_system_set_rhs(s, hopf_rhs, 0);
    rc_system_set_par(s, 0, "p", -0.3);
    rc_system_set_state_name(s, 0, "x");
    rc_system_set_state_name(s, 1, "y");
    assert_int_equal(rc_system_add_column(s, "rsq", "m^2", rsq_column), RC_OK);
    assert_int_equal(rc_system_add_column(s, "xbar", "m", xbar_column), RC_OK);
    return s;
}

/* The HB point of the equilibria (problem = equilibrium), kept in r. */
static rec_point *hopf_point(const rc_system *s, recorder *r)
{
    const char *const kv[] = {"parameter=p", "problem=equilibrium", "DS=0.05", "STOP=0.2",
                              NULL};
    r->keep_sols = 1;
    char err[RC_ERRMSG_MAX];
    int st = run_branch(s, kv, r, err, sizeof err);
    if (st != RC_DONE)
        print_error("%s\n", err);
    assert_int_equal(st, RC_DONE);
    rec_point *hb = rec_find(r, RC_PT_HB, 0);
    assert_non_null(hb);
    assert_true(fabs(hb->par[0]) < 1e-9);
    return hb;
}

/* The orbits from the HB: UZ at the user column rsq = 0.25 (p = 0.25) and at L2 = 0.6
 * (p = 0.36), the STOP at PERIOD = 4 (p = pi/2 - 1). The user columns are on every point. */
static void test_orbits_period_stop_and_user_columns(void **state)
{
    (void)state;
    rc_system *s = sys_hopf();
    recorder req = {0};
    rec_point *hb = hopf_point(s, &req);
    /* the equilibria's columns too: rsq = |u|^2 = 0 and xbar = x = 0 */
    assert_int_equal(hb->nmon, 8);
    assert_true(fabs(hb->mon[6]) < 1e-12 && fabs(hb->mon[7]) < 1e-12);
    const char *const kv[] = {"parameter=p", "problem=autonomous", "DS=0.02", "DSMAX=0.05",
                              "NMX=300", "STOP=1, PERIOD=4", "UZR=rsq=0.25, L2=0.6", NULL};
    recorder r = {0};
    char err[RC_ERRMSG_MAX];
    assert_int_equal(run_from_restart(s, kv, hb->sol, RC_PT_HB, NULL, &r, err, sizeof err),
                     RC_DONE);
    assert_int_equal(rec_count(&r, RC_PT_UZ), 2);
    rec_point *a = rec_find(&r, RC_PT_UZ, 0), *b = rec_find(&r, RC_PT_UZ, 1);
    /* located by regula falsi to EPSS |DS| (1e-7 x 0.05): 1.6e-9 off with the curve control's
     * steps */
    assert_true(fabs(a->mon[6] - 0.25) < 1e-8);
    assert_true(fabs(a->par[0] - 0.25) < 1e-8);
    assert_true(fabs(b->l2 - 0.6) < 1e-10);
    assert_true(fabs(b->par[0] - 0.36) < 1e-8);
    rec_point *last = &r.p[r.n - 1];
    assert_int_equal(last->type, RC_PT_EP);
    assert_true(fabs(last->period - 4) < 1e-9);
    assert_true(fabs(last->par[0] - (M_PI / 2 - 1)) < 1e-8);
    /* rsq = p and xbar = 0 on every orbit */
    for (int i = 1; i < r.n; i++) {
        assert_true(fabs(r.p[i].mon[6] - r.p[i].par[0]) < 1e-8);
        assert_true(fabs(r.p[i].mon[7]) < 1e-10);
    }
    rec_free(&r);
    rec_free(&req);
    rc_system_free(s);
}

/* The b-file names the user columns after the monitors, with their units. */
static void test_user_columns_in_bfile(void **state)
{
    (void)state;
    char dir[256], path[300], line[4096];
    test_dir_make(dir, sizeof dir, "columns");
    rc_system *s = sys_hopf();
    const char *const kv[] = {"parameter=p", "problem=equilibrium", "NMX=3", NULL};
    assert_int_equal(run_into_files(dir, s, kv, RC_OUTPUT_CREATE, NULL, 0, NULL), RC_DONE);
    snprintf(path, sizeof path, "%s/b.t", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    int units = 0, names = 0;
    while (fgets(line, sizeof line, f)) {
        if (!strncmp(line, "# units:", 8))
            units = strstr(line, " - - - - - - - - - - m^2 m - -") != NULL;
        if (!strncmp(line, "#   BR", 6))
            names = strstr(line, "max(y)") && strstr(line, "rsq") > strstr(line, "rms(y)") &&
                    strstr(line, "xbar") > strstr(line, "rsq");
    }
    fclose(f);
    assert_true(units);
    assert_true(names);
    rc_system_free(s);
    test_dir_remove(dir);
}

/* ---- a locus carries the system's user columns: the LP locus of u' = a + b u - u^3 ---- */
static int cusp2_rhs(double t, const double *u, const double *p, double *f, double *J,
                     double *Jp, void *ctx)
{
    (void)t, (void)Jp, (void)ctx;
    f[0] = p[0] + p[1] * u[0] - u[0] * u[0] * u[0];
    if (J)
        J[0] = p[1] - 3 * u[0] * u[0];
    return 0;
}
/* the equilibrium at a = -2 (b = 1.3): the real root of u^3 - 1.3 u + 2 = 0, by Newton */
static int cusp2_start(double t, const double *p, double *u, void *ctx)
{
    (void)t, (void)ctx;
    double x = -1.5;
    for (int i = 0; i < 60; i++)
        x -= (p[0] + p[1] * x - x * x * x) / (p[1] - 3 * x * x);
    u[0] = x;
    return 0;
}
/* the user column usq = u^2 of the equilibrium (ctx: the system's context, checked) */
static const char usq_ctx[] = "the cusp's context";
static int usq_column(const rc_sol *sol, double *value, void *ctx)
{
    if (ctx != (const void *)usq_ctx)
        return -1;
    *value = sol->u[0] * sol->u[0];
    return 0;
}

/* On the fold locus b = 3 u^2, a = -2 u^3: the user column usq = u^2 = b/3 at every point,
 * from the base's function on the equilibrium part of the extended solution (u, w); UZR on it
 * (usq = 0.3: b = 0.9) and the b-file name it. */
static void test_user_columns_on_locus(void **state)
{
    (void)state;
    char dir[256], path[300], line[4096];
    rc_system *s = rc_system_create(1, 2);
    rc_system_set_rhs(s, cusp2_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "a", -2.0);
    rc_system_set_par(s, 1, "b", 1.3);
    rc_system_set_start(s, cusp2_start);
    rc_system_set_context(s, (void *)usq_ctx, NULL);
    assert_int_equal(rc_system_add_column(s, "usq", "", usq_column), RC_OK);
    const char *const kv[] = {"parameter=a", "problem=equilibrium", "STOP=2", "DSMAX=0.05", NULL};
    recorder r = {0};
    r.keep_sols = 1;
    char err[RC_ERRMSG_MAX];
    int st = run_branch(s, kv, &r, err, sizeof err);
    if (st != RC_DONE)
        print_error("%s\n", err);
    assert_int_equal(st, RC_DONE);
    rec_point *lp = rec_find(&r, RC_PT_LP, 0);
    assert_non_null(lp);
    const char *const kl[] = {"parameter=b", "free=a", "DS=-0.01", "DSMAX=0.05", "STOP=0.5",
                              "UZR=usq=0.3", NULL};
    recorder f = {0};
    assert_int_equal(run_restart(s, lp, kl, &f, err, sizeof err), RC_DONE);
    assert_true(f.n > 10);
    for (int i = 0; i < f.n; i++) {
        assert_int_equal(f.p[i].nmon, 4); /* max, min, rms of u, then usq */
        assert_true(fabs(f.p[i].mon[3] - f.p[i].par[1] / 3) < 1e-9);
    }
    assert_int_equal(rec_count(&f, RC_PT_UZ), 1);
    rec_point *uz = rec_find(&f, RC_PT_UZ, 0);
    assert_true(fabs(uz->par[1] - 0.9) < 1e-9);
    assert_true(fabs(uz->mon[3] - 0.3) < 1e-10);
    /* the locus's b-file names the column */
    assert_int_equal(test_dir_make(dir, sizeof dir, "columns-locus"), 0);
    rc_cont *c = rc_cont_create(s);
    set_keys(c, kl);
    assert_int_equal(rc_cont_set_restart(c, lp->sol, lp->type), RC_OK);
    assert_int_equal(rc_cont_set_restart_direction(c, lp->tan), RC_OK);
    file_writer w = {NULL, c, s, dir, RC_OUTPUT_CREATE, 0, {0}};
    rc_cont_set_callback(c, file_writer_cb, &w);
    assert_int_equal(rc_cont_run(c), RC_DONE);
    rc_output_close(w.out);
    rc_cont_free(c);
    snprintf(path, sizeof path, "%s/b.t", dir);
    FILE *fb = fopen(path, "r");
    assert_non_null(fb);
    int named = 0;
    while (fgets(line, sizeof line, fb))
        if (!strncmp(line, "#   BR", 6))
            named = strstr(line, " usq") != NULL;
    fclose(fb);
    assert_true(named);
    test_dir_remove(dir);
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* a column of the Mathieu system that needs its own sizes (2 states, 4 parameters: a TR
 * locus's extended solution has 6 states and theta as a fifth parameter): delta + zeta + the
 * mean of x over the period */
static int dz_column(const rc_sol *sol, double *value, void *ctx)
{
    (void)ctx;
    if (sol->n != 2 || sol->npar != 4)
        return -1;
    *value = sol->par[0] + sol->par[2] + rc_sol_integral(sol, 0);
    return 0;
}

/* The TR locus of the Mathieu trivial solution (tests/test_locus_cycles.c) carries the column:
 * the system's sizes reach the function, and its value is delta + zeta (x = 0) at every point. */
static void test_user_columns_on_orbit_locus(void **state)
{
    (void)state;
    rc_system *s = sys_mathieu(0.1, 0.1, -0.05);
    assert_int_equal(rc_system_add_column(s, "dz", "", dz_column), RC_OK);
    const char *const kz[] = {"parameter=zeta", "STOP=0.05", "NTST=20", "DSMAX=0.01", NULL};
    recorder r = {0};
    rec_point *tr = first_of(s, kz, RC_PT_TR, &r);
    const char *const kl[] = {"parameter=delta", "free=zeta", "DS=0.01", "NTST=20", "NMX=15",
                              NULL};
    recorder f = {0};
    char err[RC_ERRMSG_MAX];
    int st = run_restart(s, tr, kl, &f, err, sizeof err);
    if (st != RC_DONE)
        print_error("%s\n", err);
    assert_int_equal(st, RC_DONE);
    assert_true(f.n >= 15);
    int k = f.p[0].nmon - 1; /* the last column */
    for (int i = 0; i < f.n; i++)
        assert_true(fabs(f.p[i].mon[k] - (f.p[i].par[0] + f.p[i].par[2])) < 1e-12);
    assert_true(f.p[f.n - 1].par[0] > 0.12);
    rec_free(&f);
    rec_free(&r);
    rc_system_free(s);
}

/* exact for the collocation polynomials: u(tau) = tau^4 - tau on a graded mesh, NCOL 4 */
static void test_sol_integral(void **state)
{
    (void)state;
    rc_sol *s = rc_sol_create(RC_PROBLEM_FORCED, 2, 0, 3, 4);
    assert_non_null(s);
    const double mesh[] = {0, 0.1, 0.45, 1};
    memcpy(s->mesh, mesh, sizeof mesh);
    for (int r = 0; r < rc_sol_rows(s); r++) {
        double t = rc_sol_tau(s, r);
        s->u[2 * r] = pow(t, 4) - t;
        s->u[2 * r + 1] = 3.25;
    }
    assert_true(fabs(rc_sol_integral(s, 0) - (0.2 - 0.5)) < 1e-15);
    assert_true(fabs(rc_sol_integral(s, 1) - 3.25) < 1e-14);
    assert_true(isnan(rc_sol_integral(s, 2)));
    rc_sol_free(s);
}

static int fails(const rc_sol *sol, double *value, void *ctx)
{
    (void)sol, (void)ctx;
    *value = 0;
    return -3;
}

/* Every refusal, with its message. */
static void test_column_errors(void **state)
{
    (void)state;
    rc_system *s = sys_hopf();
    rc_cont *c = rc_cont_create(s);
    static const struct {
        const char *key, *value, *msg;
    } bad[] = {
        {"STOP", "maxx(x)=3", "STOP: unknown column 'maxx(x)'"},
        {"UZR", "PT=3", "UZR: column 'PT' is no value along the branch"},
        {"STOP", "STAB=1", "column 'STAB' is no value along the branch"},
        {"STOP", "LP0", "'LP0' is neither a number, NAME=VALUE, nor a point type"},
        {"STOP", "EP2", "'EP2' is neither a number"},
        {"STOP", "LP2x", "'LP2x' is neither a number"},
        {"UZR", "LP2", "UZR: 'LP2' is not a number"},
        {"STOP", "L2=", "STOP: '' is not a number"},
        {"UZR", "rsq=1, x", "UZR: 'x' is not a number"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(rc_cont_set(c, bad[i].key, bad[i].value), RC_ERR_CONFIG);
        if (!strstr(rc_errmsg(c), bad[i].msg))
            print_error("%s = %s: %s\n", bad[i].key, bad[i].value, rc_errmsg(c));
        assert_non_null(strstr(rc_errmsg(c), bad[i].msg));
    }
    /* an equilibrium branch has no period */
    assert_int_equal(rc_cont_set(c, "parameter", "p"), RC_OK);
    assert_int_equal(rc_cont_set(c, "problem", "equilibrium"), RC_OK);
    assert_int_equal(rc_cont_set(c, "STOP", "PERIOD=3"), RC_OK);
    assert_int_equal(rc_cont_start(c), RC_ERR_CONFIG);
    assert_non_null(strstr(rc_errmsg(c), "STOP: an equilibrium branch has no PERIOD"));
    rc_cont_free(c);
    /* user columns: names, clashes, a failing function */
    assert_int_equal(rc_system_add_column(s, "a:b", "", rsq_column), RC_ERR_ARG);
    assert_int_equal(rc_system_add_column(s, "f(x)", "", rsq_column), RC_ERR_ARG);
    assert_int_equal(rc_system_add_column(s, "RSQ", "", rsq_column), RC_ERR_ARG);
    assert_non_null(strstr(rc_errmsg(s), "column 'RSQ' is already defined"));
    assert_int_equal(rc_system_add_column(s, "q", "a b", rsq_column), RC_ERR_ARG);
    assert_int_equal(rc_system_add_column(s, "q", "", NULL), RC_ERR_ARG);
    assert_int_equal(rc_system_ncolumns(s), 2);
    assert_null(rc_system_column_name(s, 2));
    rc_system_free(s);
    /* a user column named as another column or a parameter, or one whose function fails */
    static const struct {
        const char *name, *msg;
        rc_column_fn fn;
    } user[] = {
        {"L2", "the user column 'L2' has the name of a column", rsq_column},
        {"p", "the user column 'p' has the name of a parameter", rsq_column},
        {"bad", "column bad: the function asked to stop", fails},
    };
    for (size_t i = 0; i < sizeof user / sizeof user[0]; i++) {
        s = sys_hopf();
        assert_int_equal(rc_system_add_column(s, user[i].name, "", user[i].fn), RC_OK);
        c = rc_cont_create(s);
        assert_int_equal(rc_cont_set(c, "parameter", "p"), RC_OK);
        assert_true(rc_cont_start(c) < 0);
        assert_non_null(strstr(rc_errmsg(c), user[i].msg));
        rc_cont_free(c);
        if (i + 1 < sizeof user / sizeof user[0])
            rc_system_free(s);
    }
    /* the columns UZR and STOP accept, in b-file order */
    static const char *const names[] = {"p",      "PERIOD", "L2",     "MU",     "max(x)",
                                        "min(x)", "rms(x)", "max(y)", "min(y)", "rms(y)",
                                        "rsq",    "xbar",   "bad"};
    char buf[64];
    for (int k = 0; k < 13; k++) {
        assert_int_equal(rc_cont_column_name(s, k, buf, sizeof buf), 0);
        assert_string_equal(buf, names[k]);
    }
    assert_int_equal(rc_cont_column_name(s, 13, buf, sizeof buf), -1);
    rc_system_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_forced_linear_columns),
        cmocka_unit_test(test_equilibrium_l2_and_second_fold),
        cmocka_unit_test(test_orbits_period_stop_and_user_columns),
        cmocka_unit_test(test_user_columns_in_bfile),
        cmocka_unit_test(test_user_columns_on_locus),
        cmocka_unit_test(test_user_columns_on_orbit_locus),
        cmocka_unit_test(test_sol_integral),
        cmocka_unit_test(test_column_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
