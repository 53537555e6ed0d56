/* A branch that returns to a point it located before ends there (src/cont/retrace.c).
 * The equilibria of u' = u^2 + p^2 - 1 form the unit circle in (p, u): a closed branch with
 * its two folds at p = +1 and p = -1 (u = 0). Continued in p from (0, 1), it meets the fold at
 * p = 1, the fold at p = -1 and then p = 1 again, where it ends with that LP row and the note
 * naming the first one; before, it went round until NMX (62 LP rows at NMX = 2000). */
#include "test_util.h"

static int circle_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                      void *ctx)
{
    (void)t, (void)Jp, (void)ctx;
    f[0] = u[0] * u[0] + p[0] * p[0] - 1;
    if (J)
        J[0] = 2 * u[0];
    return 0;
}

static int circle_start(double t, const double *p, double *u, void *ctx)
{
    (void)t, (void)ctx;
    u[0] = sqrt(fmax(0.0, 1 - p[0] * p[0]));
    return 0;
}

static void test_circle_ends_at_its_first_fold(void **state)
{
    (void)state;
    rc_system *s = rc_system_create(1, 1);
    rc_system_set_rhs(s, circle_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "p", 0);
    rc_system_set_start(s, circle_start);
    const char *const kv[] = {
        "problem=equilibrium", "parameter=p", "DS=0.05", "DSMAX=0.1", "NMX=2000",
        "STOP=-5,5",           NULL};
    recorder r = {0};
    rc_cont *c = rc_cont_create(s);
    set_keys(c, kv);
    rc_cont_set_callback(c, rec_cb, &r);
    assert_int_equal(rc_cont_run(c), RC_DONE);
    rc_cont_free(c);
    /* the start, the folds at 1, -1 and 1 again; the last row is that fold */
    assert_int_equal(rec_count(&r, RC_PT_LP), 3);
    const rec_point *a = rec_find(&r, RC_PT_LP, 0), *b = rec_find(&r, RC_PT_LP, 1);
    const rec_point *e = &r.p[r.n - 1];
    assert_int_equal(e->type, RC_PT_LP);
    assert_true(fabs(a->par[0] - 1) < 1e-9 && fabs(b->par[0] + 1) < 1e-9);
    assert_true(fabs(e->par[0] - a->par[0]) < 1e-9 && fabs(e->l2 - a->l2) < 1e-6);
    char want[80];
    snprintf(want, sizeof want, "returns to point %d (label %d)", a->pt, a->label);
    assert_non_null(strstr(e->reason, want));
    assert_non_null(strstr(e->reason, "closed or retraces itself"));
    /* once round: the circle is 2 pi long, the steps at most 0.1 */
    assert_true(r.n < 2 * 63 + 10);
    rec_free(&r);
    rc_system_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_circle_ends_at_its_first_fold),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
