/* The user system's analytic time derivative (rc_system_set_dfdt): rc_system_eval uses it
 * instead of central differences in t (no further right-hand-side calls), it agrees with those
 * differences, its failures are reported as the right-hand side's are, rc_system_check_dfdt
 * refuses a wrong one, and the Duffing demo's branch is the same with and without it to the
 * corrector's tolerance; rc_system_eval_points gives what rc_system_eval gives point by point,
 * and rc_system_eval_points_dpar what rc_system_eval and rc_system_eval_dpar give. */
#include "test_util.h"

#include "../demos/duffing/duffing.c"

static const char *const duffing_keys[] = {"parameter=omega", "STOP=0.2,3", "UZR=1.5",
                                           "NTST=40",         "NCOL=4",     "DSMAX=0.02",
                                           NULL};

/* The demo's right-hand side, counting its calls in *(int *)ctx. */
static int counted_rhs(double t, const double *u, const double *p, double *f, double *dfdu,
                       double *dfdp, void *ctx)
{
    ++*(int *)ctx;
    return rhs(t, u, p, f, dfdu, dfdp, NULL);
}

/* With the time derivative, an evaluation of f, df/du, df/domega and df/dt calls the
 * right-hand side once and gives the demo's df/dt bit for bit; without it (NULL removes it),
 * three times (central differences in t), and the two agree to the differences' accuracy. */
static void test_dfdt_used_and_agrees(void **state)
{
    (void)state;
    rc_system *s = ridecont_system();
    int calls = 0;
    assert_int_equal(rc_system_set_rhs(s, counted_rhs, RC_DERIV_DFDU | RC_DERIV_DFDP), RC_OK);
    assert_int_equal(rc_system_set_context(s, &calls, NULL), RC_OK);
    assert_true(rc_system_has_dfdt(s));
    rc_syswork *w = rc_syswork_create(s);
    double p[NPAR], f[2], J[4], Jp[2], ft[2], fd[2], exact[2];
    rc_system_get_pars(s, p);
    p[OMEGA] = 1.7319;
    const double ts[] = {0.0, 0.4137, 2.9081, 17.23};
    const double us[][2] = {{0.7313, -1.2417}, {-0.2219, 0.0871}, {1.9034, 0.6651}, {0, 0}};
    int ip = OMEGA;
    rc_error e;
    for (int c = 0; c < 4; c++) {
        calls = 0;
        assert_int_equal(rc_system_eval(s, w, ts[c], us[c], p, f, J, 1, &ip, Jp, ft, &e), 0);
        assert_int_equal(calls, 1);
        assert_int_equal(dfdt(ts[c], us[c], p, exact, NULL), 0);
        assert_true(ft[0] == exact[0] && ft[1] == exact[1]);
    }
    assert_int_equal(rc_system_set_dfdt(s, NULL), RC_OK);
    assert_false(rc_system_has_dfdt(s));
    for (int c = 0; c < 4; c++) {
        calls = 0;
        assert_int_equal(rc_system_eval(s, w, ts[c], us[c], p, f, J, 1, &ip, Jp, fd, &e), 0);
        assert_int_equal(calls, 3);
        assert_int_equal(dfdt(ts[c], us[c], p, exact, NULL), 0);
        /* relative to |F omega| = 0.87 (the size of df/dt's second component): truncation
         * (h omega)^2 / 6 of the step h = eps^(1/3) max(|t|, 1) (5.4e-9 at t = 17.23), twice
         * that allowed, plus the rounding eps^(2/3) ~ 4e-11 */
        double h = 6.0554544523933395e-06 * fmax(fabs(ts[c]), 1.0);
        double tol = (h * p[OMEGA]) * (h * p[OMEGA]) / 3 + 1e-10;
        for (int i = 0; i < 2; i++)
            assert_rel_floor(fd[i], exact[i], tol, p[FORCE] * p[OMEGA]);
    }
    rc_syswork_free(w);
    rc_system_free(s);
}

/* A time derivative that fails or is not finite: *(int *)ctx selects which. */
static int bad_dfdt(double t, const double *u, const double *p, double *ft, void *ctx)
{
    (void)t, (void)u, (void)p;
    int how = *(int *)ctx;
    ft[0] = 0;
    ft[1] = how == 0 ? NAN : 1.0;
    return how;
}

static void test_dfdt_failures(void **state)
{
    (void)state;
    rc_system *s = ridecont_system();
    int how = 0;
    rc_system_set_context(s, &how, NULL);
    assert_int_equal(rc_system_set_dfdt(s, bad_dfdt), RC_OK);
    assert_int_equal(rc_system_set_dfdt(NULL, bad_dfdt), RC_ERR_ARG);
    assert_false(rc_system_has_dfdt(NULL));
    rc_syswork *w = rc_syswork_create(s);
    double p[NPAR], u[2] = {0.31, -0.62}, f[2], ft[2];
    rc_system_get_pars(s, p);
    rc_error e;
    const struct {
        int how, status, code;
        const char *msg;
    } cases[] = {
        {0, 1, RC_ERR_NAN, "the time derivative df/dt is not finite at t = 0.25"},
        {3, 1, RC_ERR_USER, "the time derivative df/dt reported a failure (status 3) at t = 0.25"},
        {-2, RC_ERR_USER, RC_ERR_USER,
         "the time derivative df/dt asked to stop (status -2) at t = 0.25"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        how = cases[c].how;
        rc_error_clear(&e);
        assert_int_equal(rc_system_eval(s, w, 0.25, u, p, f, NULL, 0, NULL, NULL, ft, &e),
                         cases[c].status);
        assert_int_equal(e.status, cases[c].code);
        assert_string_equal(e.msg, cases[c].msg);
    }
    /* without ft the callback is not called */
    how = -2;
    assert_int_equal(rc_system_eval(s, w, 0.25, u, p, f, NULL, 0, NULL, NULL, NULL, &e), 0);
    rc_syswork_free(w);
    rc_system_free(s);
}

/* The demo's df/dt scaled by *(double *)ctx. */
static int scaled_dfdt(double t, const double *u, const double *p, double *ft, void *ctx)
{
    int st = dfdt(t, u, p, ft, NULL);
    ft[1] *= *(double *)ctx;
    return st;
}

/* rc_system_check_dfdt: the demo's df/dt and one 1e-6 off pass, 1e-3 off is refused with both
 * values named, no df/dt passes at once, a failing one checks nothing (1). At t = 11.6239
 * (0.37 of the forcing period at omega = 0.2, where `ridecont run` checks) df/dt is -0.0729. */
static void test_check_dfdt(void **state)
{
    (void)state;
    rc_system *s = ridecont_system();
    double scale = 1, p[NPAR], u[2] = {0, 0}, t = 0.37 * 2 * M_PI / 0.2;
    rc_system_get_pars(s, p);
    rc_system_set_context(s, &scale, NULL);
    rc_error e;
    assert_int_equal(rc_system_check_dfdt(s, t, u, p, 1e-4, &e), RC_OK);
    assert_int_equal(rc_system_set_dfdt(s, scaled_dfdt), RC_OK);
    const double ok[] = {1, 1 + 1e-6, 1 - 1e-6}, bad[] = {1 + 1e-3, 1.1, -1, 0};
    for (int k = 0; k < 3; k++) {
        scale = ok[k];
        assert_int_equal(rc_system_check_dfdt(s, t, u, p, 1e-4, &e), RC_OK);
    }
    for (int k = 0; k < 4; k++) {
        scale = bad[k];
        rc_error_clear(&e);
        assert_int_equal(rc_system_check_dfdt(s, t, u, p, 1e-4, &e), RC_ERR_CONFIG);
        assert_non_null(strstr(e.msg, "the time derivative df/dt disagrees with central "
                                      "differences in t: at t = 11.6239, dv/dt is "));
    }
    scale = 1.1;
    rc_error_clear(&e);
    rc_system_check_dfdt(s, t, u, p, 1e-4, &e);
    assert_string_equal(e.msg, "the time derivative df/dt disagrees with central differences in "
                               "t: at t = 11.6239, dv/dt is -0.080186549 and the differences "
                               "give -0.0728968627 (tolerance 8.02e-06)");
    scale = NAN;
    assert_int_equal(rc_system_check_dfdt(s, t, u, p, 1e-4, &e), 1);
    assert_int_equal(rc_system_set_dfdt(s, NULL), RC_OK);
    scale = 1.1;
    assert_int_equal(rc_system_check_dfdt(s, t, u, p, 1e-4, &e), RC_OK);
    rc_system_free(s);
}

/* The Duffing branch (551 points under the CLI's oscillator arclength, here the default one)
 * with the analytic df/dt and with central differences in t: the same points and special
 * points, omega and L2 of every point to 1e-8 relative (EPSL, the corrector's tolerance; the
 * CLI run differs by at most 1e-11). */
static void test_branch_with_and_without_dfdt(void **state)
{
    (void)state;
    rc_system *a = ridecont_system(), *b = ridecont_system();
    rc_system_set_dfdt(b, NULL);
    recorder ra = {0}, rb = {0};
    assert_int_equal(run_branch(a, duffing_keys, &ra, NULL, 0), RC_DONE);
    assert_int_equal(run_branch(b, duffing_keys, &rb, NULL, 0), RC_DONE);
    assert_int_equal(ra.n, rb.n);
    assert_int_equal(rec_count(&ra, RC_PT_LP), 2);
    assert_int_equal(rec_count(&ra, RC_PT_UZ), 3);
    for (int k = 0; k < ra.n; k++) {
        assert_int_equal(ra.p[k].type, rb.p[k].type);
        assert_int_equal(ra.p[k].stable, rb.p[k].stable);
        assert_rel(ra.p[k].par[OMEGA], rb.p[k].par[OMEGA], 1e-8);
        assert_rel(ra.p[k].l2, rb.p[k].l2, 1e-8);
    }
    rec_free(&ra);
    rec_free(&rb);
    rc_system_free(a);
    rc_system_free(b);
}

/* A right-hand side and df/dt that fail on purpose: at call nan_call the result `what` selects
 * (0 f, 1 df/du, 2 df/dp, 3 df/dt) gets a NaN or an infinity, at call stat_call the callback
 * (the right-hand side, or df/dt with stat_dfdt) returns status; calls counted from 0. */
typedef struct {
    int calls, dcalls, nan_call, what, stat_call, status, stat_dfdt;
} faulty;

static int faulty_rhs(double t, const double *u, const double *p, double *f, double *dfdu,
                      double *dfdp, void *ctx)
{
    faulty *q = ctx;
    int k = q->calls++;
    rhs(t, u, p, f, dfdu, dfdp, NULL);
    if (k == q->nan_call && q->what == 0)
        f[1] = NAN;
    if (k == q->nan_call && q->what == 1 && dfdu)
        dfdu[2] = INFINITY;
    if (k == q->nan_call && q->what == 2 && dfdp)
        dfdp[2 * OMEGA] = -INFINITY;
    return k == q->stat_call && !q->stat_dfdt ? q->status : 0;
}

static int faulty_dfdt(double t, const double *u, const double *p, double *ft, void *ctx)
{
    faulty *q = ctx;
    int k = q->dcalls++;
    dfdt(t, u, p, ft, NULL);
    if (k == q->nan_call && q->what == 3)
        ft[0] = NAN;
    return k == q->stat_call && q->stat_dfdt ? q->status : 0;
}

/* The two ways' statuses and recorded errors are the same. */
static void same_report(const int st[2], const rc_error e[2])
{
    assert_int_equal(st[1], st[0]);
    assert_int_equal(e[1].status, e[0].status);
    assert_string_equal(e[1].msg, e[0].msg);
}

/* rc_system_eval_points at four points against four calls of rc_system_eval in turn: the same
 * values bit for bit, and with a non-finite value or a failing callback at some point the same
 * status and the same message (the first failure in the order of the calls: a NaN at point 1
 * is reported before a status at point 2, a status at point 1 before a NaN at point 2), with
 * analytic derivatives (one finiteness check for the block) and with df/dp by differences. */
static void test_eval_points(void **state)
{
    (void)state;
    rc_system *s = ridecont_system();
    faulty q = {0};
    assert_int_equal(rc_system_set_context(s, &q, NULL), RC_OK);
    assert_int_equal(rc_system_set_dfdt(s, faulty_dfdt), RC_OK);
    rc_syswork *w = rc_syswork_create(s);
    double p[NPAR];
    rc_system_get_pars(s, p);
    p[OMEGA] = 1.3171;
    const double t[4] = {0.1173, 0.9021, 1.7718, 3.0409};
    const double y[8] = {0.7313, -1.2417, -0.2219, 0.0871, 1.9034, 0.6651, -0.5127, 0.3309};
    int ip = OMEGA;
    const struct {
        int nan_call, what, stat_call, status, stat_dfdt;
    } cases[] = {
        {-1, 0, -1, 0, 0}, {2, 0, -1, 0, 0}, {1, 1, -1, 0, 0},  {3, 2, -1, 0, 0},
        {2, 3, -1, 0, 0},  {-1, 0, 2, 3, 0}, {-1, 0, 1, -4, 0}, {-1, 0, 3, 2, 1},
        {1, 0, 2, 3, 0},   {2, 2, 1, 5, 0},  {2, 0, 2, 3, 1},   {0, 3, 0, -1, 0},
    };
    for (int derivs = 0; derivs < 2; derivs++) {
        unsigned flags = derivs ? RC_DERIV_DFDU | RC_DERIV_DFDP : RC_DERIV_DFDU;
        assert_int_equal(rc_system_set_rhs(s, faulty_rhs, flags), RC_OK);
        for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
            double f[2][8], J[2][16], Jp[2][8], ft[2][8];
            rc_error e[2];
            int st[2];
            for (int way = 0; way < 2; way++) {
                q = (faulty){0, 0, cases[c].nan_call, cases[c].what, cases[c].stat_call,
                             cases[c].status, cases[c].stat_dfdt};
                rc_error_clear(&e[way]);
                if (way == 0) {
                    st[0] = 0;
                    for (int k = 0; k < 4 && !st[0]; k++)
                        st[0] = rc_system_eval(s, w, t[k], y + 2 * k, p, f[0] + 2 * k,
                                               J[0] + 4 * k, 1, &ip, Jp[0] + 2 * k,
                                               ft[0] + 2 * k, &e[0]);
                } else {
                    st[1] = rc_system_eval_points(s, w, 4, t, y, p, f[1], J[1], 1, &ip, Jp[1],
                                                  ft[1], &e[1]);
                }
            }
            same_report(st, e);
            if (c == 0) {
                assert_int_equal(st[0], 0);
                assert_memory_equal(f[0], f[1], sizeof f[0]);
                assert_memory_equal(J[0], J[1], sizeof J[0]);
                assert_memory_equal(Jp[0], Jp[1], sizeof Jp[0]);
                assert_memory_equal(ft[0], ft[1], sizeof ft[0]);
            } else if (derivs) { /* by differences the calls are counted otherwise */
                assert_int_not_equal(st[0], 0);
            }
        }
    }
    /* the messages themselves: f not finite at point 2, whose df/dt then fails too; df/dt
     * asking to stop at point 3 */
    q = (faulty){0, 0, 2, 0, 2, 3, 1};
    rc_error e;
    double f[8], ft[8];
    rc_error_clear(&e);
    assert_int_equal(rc_system_eval_points(s, w, 4, t, y, p, f, NULL, 0, NULL, NULL, ft, &e), 1);
    assert_string_equal(e.msg, "the right-hand side returned a non-finite value at t = 1.7718");
    q = (faulty){0, 0, -1, 0, 3, -2, 1};
    rc_error_clear(&e);
    assert_int_equal(rc_system_eval_points(s, w, 4, t, y, p, f, NULL, 0, NULL, NULL, ft, &e),
                     RC_ERR_USER);
    assert_string_equal(e.msg, "the time derivative df/dt asked to stop (status -2) at t = 3.0409");
    rc_syswork_free(w);
    rc_system_free(s);
}

/* A total derivative in omega and a combined right-hand side for the demo (rc_system_set_dpar,
 * rc_system_set_rhs_dpar): each call counted, and at call nan_call of its kind a non-finite f
 * (what 0), df/du (1) or column (2), at call stat_call of the right-hand side (or of the
 * combined function) the status `status`. */
typedef struct {
    int rcalls, dcalls, ccalls, nan_call, what, stat_call, status;
} fusedq;

static void omega_column(double t, double dtdp, const double *u, const double *p, int ip,
                         double *col)
{
    double f[2], fp[2 * NPAR], ft[2];
    rhs(t, u, p, f, NULL, fp, NULL);
    dfdt(t, u, p, ft, NULL);
    for (int i = 0; i < 2; i++)
        col[i] = fp[i + 2 * ip] + dtdp * ft[i];
}

static void fused_faults(const fusedq *q, int k, double *f, double *dfdu, double *col)
{
    if (k != q->nan_call)
        return;
    if (q->what == 0 && f)
        f[1] = NAN;
    if (q->what == 1 && dfdu)
        dfdu[2] = INFINITY;
    if (q->what == 2 && col)
        col[0] = NAN;
}

static int fq_rhs(double t, const double *u, const double *p, double *f, double *dfdu,
                  double *dfdp, void *ctx)
{
    fusedq *q = ctx;
    int k = q->rcalls++;
    rhs(t, u, p, f, dfdu, dfdp, NULL);
    fused_faults(q, k, f, dfdu, NULL);
    return k == q->stat_call ? q->status : 0;
}

static int fq_dpar(double t, double dtdp, const double *u, const double *p, int ip, double *col,
                   void *ctx)
{
    fusedq *q = ctx;
    int k = q->dcalls++;
    omega_column(t, dtdp, u, p, ip, col);
    fused_faults(q, k, NULL, NULL, col);
    return 0;
}

static int fq_combined(double t, double dtdp, const double *u, const double *p, int ip,
                       double *f, double *dfdu, double *col, void *ctx)
{
    fusedq *q = ctx;
    int k = q->ccalls++;
    rhs(t, u, p, f, dfdu, NULL, NULL);
    omega_column(t, dtdp, u, p, ip, col);
    fused_faults(q, k, f, dfdu, col);
    return k == q->stat_call ? q->status : 0;
}

/* rc_system_eval_points_dpar at four points against rc_system_eval (f, df/du) and
 * rc_system_eval_dpar in turn: with the combined function (called once a point, the others not
 * at all) and without it (rc_system_set_rhs_dpar(NULL); rc_system_set_rhs and
 * rc_system_set_dpar remove it: the two in turn), the same values bit for bit, and with a non-finite f, df/du or column or a
 * failing call at some point the same status and message. Fails when the combined function is
 * not used, a failure goes unreported, or the order of the reports differs from the calls'. */
static void test_eval_points_dpar(void **state)
{
    (void)state;
    rc_system *s = ridecont_system();
    fusedq q = {0};
    unsigned char which[NPAR] = {0};
    which[OMEGA] = 1;
    assert_int_equal(rc_system_set_context(s, &q, NULL), RC_OK);
    assert_int_equal(rc_system_set_rhs(s, fq_rhs, RC_DERIV_DFDU | RC_DERIV_DFDP), RC_OK);
    assert_int_equal(rc_system_set_dpar(s, fq_dpar, which), RC_OK);
    rc_syswork *w = rc_syswork_create(s);
    double p[NPAR];
    rc_system_get_pars(s, p);
    p[OMEGA] = 1.3171;
    const double t[4] = {0.1173, 0.9021, 1.7718, 3.0409}, dtdp[4] = {-0.07, -0.55, -1.1, -1.9};
    const double y[8] = {0.7313, -1.2417, -0.2219, 0.0871, 1.9034, 0.6651, -0.5127, 0.3309};
    const struct {
        int nan_call, what, stat_call, status;
    } cases[] = {{-1, 0, -1, 0}, {2, 0, -1, 0}, {1, 1, -1, 0}, {1, 2, -1, 0}, {3, 2, -1, 0},
                 {-1, 0, 2, 3},  {-1, 0, 1, -4}, {1, 2, 2, 3}, {2, 0, 1, 5}};
    for (int fused = 0; fused < 4; fused++) {
        /* 0: the combined function; 1: removed by NULL; 2: removed by rc_system_set_rhs; 3:
         * by rc_system_set_dpar (a new total derivative) */
        assert_int_equal(rc_system_set_rhs_dpar(s, fq_combined), RC_OK);
        assert_true(rc_system_has_rhs_dpar(s));
        if (fused == 1)
            assert_int_equal(rc_system_set_rhs_dpar(s, NULL), RC_OK);
        if (fused == 2)
            assert_int_equal(rc_system_set_rhs(s, fq_rhs, RC_DERIV_DFDU | RC_DERIV_DFDP), RC_OK);
        if (fused == 3)
            assert_int_equal(rc_system_set_dpar(s, fq_dpar, which), RC_OK);
        assert_int_equal(rc_system_has_rhs_dpar(s), fused == 0);
        for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
            double f[2][8], J[2][16], col[2][8];
            rc_error e[2];
            int st[2];
            for (int way = 0; way < 2; way++) {
                q = (fusedq){0, 0, 0, cases[c].nan_call, cases[c].what, cases[c].stat_call,
                             cases[c].status};
                rc_error_clear(&e[way]);
                if (way == 0) {
                    st[0] = 0;
                    for (int k = 0; k < 4 && !st[0]; k++) {
                        st[0] = rc_system_eval(s, w, t[k], y + 2 * k, p, f[0] + 2 * k,
                                               J[0] + 4 * k, 0, NULL, NULL, NULL, &e[0]);
                        if (!st[0])
                            st[0] = rc_system_eval_dpar(s, t[k], dtdp[k], y + 2 * k, p, OMEGA,
                                                        col[0] + 2 * k, &e[0]);
                    }
                } else {
                    st[1] = rc_system_eval_points_dpar(s, w, 4, t, dtdp, y, p, f[1], J[1], OMEGA,
                                                       col[1], &e[1]);
                    if (c == 0) {
                        assert_int_equal(q.ccalls, fused == 0 ? 4 : 0);
                        assert_int_equal(q.rcalls + q.dcalls, fused == 0 ? 0 : 8);
                    }
                }
            }
            same_report(st, e);
            if (c == 0) {
                assert_int_equal(st[0], 0);
                assert_memory_equal(f[0], f[1], sizeof f[0]);
                assert_memory_equal(J[0], J[1], sizeof J[0]);
                assert_memory_equal(col[0], col[1], sizeof col[0]);
            } else {
                assert_int_not_equal(st[0], 0);
            }
        }
    }
    /* the column's message, at the combined function's second point */
    assert_int_equal(rc_system_set_rhs_dpar(s, fq_combined), RC_OK);
    q = (fusedq){0, 0, 0, 1, 2, -1, 0};
    rc_error e;
    double f[8], J[16], col[8];
    rc_error_clear(&e);
    assert_int_equal(rc_system_eval_points_dpar(s, w, 4, t, dtdp, y, p, f, J, OMEGA, col, &e), 1);
    assert_string_equal(e.msg, "the parameter derivative is not finite at t = 0.9021");
    /* a parameter without a total derivative is refused */
    rc_error_clear(&e);
    assert_int_equal(rc_system_eval_points_dpar(s, w, 4, t, dtdp, y, p, f, J, ZETA, col, &e),
                     RC_ERR_STATE);
    rc_syswork_free(w);
    rc_system_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dfdt_used_and_agrees),
        cmocka_unit_test(test_dfdt_failures),
        cmocka_unit_test(test_eval_points),
        cmocka_unit_test(test_eval_points_dpar),
        cmocka_unit_test(test_check_dfdt),
        cmocka_unit_test(test_branch_with_and_without_dfdt),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
