/* The inner loops allocate nothing: Newton iterations (residual, Jacobian, condensation,
 * cyclic reduction, solves), Floquet multipliers and monitors are counted with the linker's
 * --wrap of malloc/calloc/realloc (see the Makefile rule for this test). */
#include "test_util.h"

#include "systems.h"
#include "../demos/duffing/duffing.c"

static long n_alloc;
static int counting;
void *__real_malloc(size_t n);
void *__real_calloc(size_t a, size_t b);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n)
{
    n_alloc += counting;
    return __real_malloc(n);
}
void *__wrap_calloc(size_t a, size_t b)
{
    n_alloc += counting;
    return __real_calloc(a, b);
}
void *__wrap_realloc(void *p, size_t n)
{
    n_alloc += counting;
    return __real_realloc(p, n);
}

/* Newton iterations, a tangent solve and Floquet multipliers on a converged Duffing orbit */
static void test_newton_floquet_no_alloc(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    int icp = OMEGA;
    rc_coll *c = rc_coll_create(sys, RC_PROBLEM_FORCED, 40, 4, 1, 1, &icp);
    rc_floquet *f = rc_floquet_create(2, 40);
    rc_monitor *m = rc_monitor_create(sys);
    rc_sol *s = rc_sol_create(RC_PROBLEM_FORCED, 2, NPAR, 40, 4);
    assert_true(c && f && m && s);
    int N = rc_coll_size(c), nst = rc_coll_nstage(c);
    double *X = calloc((size_t)N, sizeof(double)), *dX = calloc((size_t)N, sizeof(double));
    double *wY = calloc((size_t)nst, sizeof(double)), wq = 1, mr[2], mi[2], mon[8], l2;
    rc_system_get_pars(sys, s->par);
    s->par[OMEGA] = 1.2;
    for (int r = 0; r < rc_sol_rows(s); r++) {
        double tau = rc_sol_tau(s, r);
        s->u[2 * r] = 0.8 * cos(2 * M_PI * tau);
        s->u[2 * r + 1] = -0.8 * 1.2 * sin(2 * M_PI * tau);
    }
    assert_int_equal(rc_coll_from_sol(c, s, X), RC_OK);
    rc_coll_set_border(c, 0, wY, &wq, 1.2); /* omega fixed at 1.2 */
    /* warm up: the first calls may size workspaces */
    assert_int_equal(rc_coll_eval(c, X, 1), 0);
    assert_int_equal(rc_monitor_eval_sol(m, s, mon, &l2), 0);
    n_alloc = 0;
    counting = 1;
    for (int it = 0; it < 12; it++) {
        assert_int_equal(rc_coll_eval(c, X, it % 3 != 2), 0); /* full and chord steps */
        assert_int_equal(rc_coll_solve(c, dX), 0);
        for (int i = 0; i < N; i++)
            X[i] += dX[i];
    }
    assert_int_equal(rc_coll_eval(c, X, 1), 0);
    double one = 1;
    assert_int_equal(rc_coll_solve_border(c, &one, dX), 0);
    assert_int_equal(rc_floquet_multipliers(f, rc_coll_transfer(c), mr, mi), 0);
    assert_int_equal(rc_coll_to_sol(c, X, s), 0);
    assert_int_equal(rc_monitor_eval_sol(m, s, mon, &l2), 0);
    counting = 0;
    assert_true(rc_coll_resnorm(c) < 1e-10); /* converged: the loop did real work */
    assert_int_equal(n_alloc, 0);
    /* a mesh adaptation with the same NTST (every IAD points): the error estimate, the
     * equidistributed mesh, the point and the tangent moved to it in place, the new mesh (the
     * adapted mesh allocated three arrays a call before it used the engine's workspace) */
    double mesh[41], err, err2;
    counting = 1;
    rc_coll_error_estimate(c, X, &err);
    assert_int_equal(rc_coll_adapted_mesh(c, X, 40, mesh, &err2), 0);
    assert_int_equal(rc_coll_remesh(c, X, dX, c, mesh, X, dX), 0);
    assert_int_equal(rc_coll_set_mesh(c, mesh), 0);
    counting = 0;
    assert_int_equal(n_alloc, 0);
    assert_true(err > 0 && err == err2 && mesh[20] != 0.5); /* a real, nonuniform mesh */
    free(X);
    free(dX);
    free(wY);
    rc_sol_free(s);
    rc_monitor_free(m);
    rc_floquet_free(f);
    rc_coll_free(c);
    rc_system_free(sys);
}

/* the whole corrector of a continuation step, after the first step sized the buffers */
static int count_cb(const rc_point *p, void *ctx)
{
    (void)p;
    (void)ctx;
    return 0;
}

static void test_steps_allocation_bounded(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    rc_cont *c = rc_cont_create(sys);
    /* the STOP values on monitor columns, never reached, are evaluated at every point */
    const char *const kv[] = {"parameter=omega", "STOP=3, max(x)=10, L2=50", "IAD=0",
                              "detect=none",     "DSMAX=0.02",               NULL};
    set_keys(c, kv);
    rc_cont_set_callback(c, count_cb, NULL);
    assert_int_equal(rc_cont_start(c), RC_OK);
    for (int i = 0; i < 5; i++)
        assert_int_equal(rc_cont_step(c), RC_OK);
    n_alloc = 0;
    counting = 1;
    for (int i = 0; i < 50; i++)
        assert_int_equal(rc_cont_step(c), RC_OK);
    counting = 0;
    /* no special points, no mesh adaptation: steps allocate nothing at all */
    assert_int_equal(n_alloc, 0);
    rc_cont_free(c);
    rc_system_free(sys);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_newton_floquet_no_alloc),
        cmocka_unit_test(test_steps_allocation_bounded),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
