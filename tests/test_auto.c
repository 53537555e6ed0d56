/* AUTO-07p s-files read for restarts (src/io/auto.c): a block written by AUTO-07p itself
 * (tests/data/auto/s.ab, the periodic orbit at label 6 of AUTO-07p's `ab` demo) against its
 * own numbers and against the ab equations; the tangent it stores; the errors. The export in
 * AUTO-07p's format is checked with AUTO-07p's own Python readers in tests/cli/test_auto.sh. */
#include "test_util.h"

#include <unistd.h>

#define SAB "tests/data/auto/s.ab"

/* AUTO-07p's demo ab: u1' = -u1 + p1 (1 - u1) e^u2, u2' = -u2 + p1 p2 (1 - u1) e^u2 - p3 u2 */
static int ab_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                  void *ctx)
{
    (void)t, (void)J, (void)Jp, (void)ctx;
    double e = exp(u[1]);
    f[0] = -u[0] + p[0] * (1 - u[0]) * e;
    f[1] = -u[1] + p[0] * p[1] * (1 - u[0]) * e - p[2] * u[1];
    return 0;
}

static rc_system *sys_ab(void)
{
    rc_system *s = rc_system_create(2, 3);
    rc_system_set_rhs(s, ab_rhs, 0);
    rc_system_set_par(s, 0, "p1", 0);
    rc_system_set_par(s, 1, "p2", 0);
    rc_system_set_par(s, 2, "p3", 0);
    return s;
}

static void test_read_ab(void **state)
{
    (void)state;
    rc_system *sys = sys_ab();
    rc_sol *sol = NULL, *tan = NULL;
    int type = -1;
    rc_error err;
    rc_error_clear(&err);
    assert_int_equal(rc_auto_is_sfile(SAB), 1);
    assert_int_equal(rc_auto_read_solution(SAB, 6, sys, &sol, &tan, &type, &err), RC_OK);
    /* the header: NTST 50, NCOL 4, 201 rows; TY 4 is a regular point (no ridecont type) */
    assert_int_equal(sol->kind, RC_PROBLEM_AUTONOMOUS);
    assert_int_equal(sol->ntst, 50);
    assert_int_equal(sol->ncol, 4);
    assert_int_equal(type, RC_PT_NONE);
    /* PAR(1..3) and PAR(11) = the period, as printed in the file */
    assert_rel(sol->par[0], 1.1988147848e-01, 1e-10);
    assert_rel(sol->par[1], 14.0, 1e-15);
    assert_rel(sol->par[2], 2.0, 1e-15);
    assert_rel(sol->period, 2.7210436536, 1e-10);
    /* the first and the 14th row (tau = mesh[3] + 1/4 h) */
    assert_rel(sol->u[0], 8.4126680320e-01, 1e-10);
    assert_rel(sol->u[1], 5.2580565499, 1e-10);
    assert_rel(sol->mesh[1], 2.5771951107e-03, 1e-9);
    assert_rel(rc_sol_tau(sol, 5), 3.2304971151e-03, 1e-9);
    assert_rel(sol->u[2 * 5 + 1], 5.6019044536, 1e-10);
    /* it solves the ab equations: du/dtau = T f(u) at interior points, to the collocation
     * error of NTST 50, NCOL 4 and the 11 printed digits (measured 1.2e-5 of max |T f|) */
    double fmaxv = 0, res = 0;
    for (int k = 1; k < 40; k++) {
        double tau = (k + 0.37) / 40, u[2], du[2], f[2];
        rc_sol_eval(sol, tau, u, du);
        ab_rhs(0, u, sol->par, f, NULL, NULL, NULL);
        for (int i = 0; i < 2; i++) {
            res = fmax(res, fabs(du[i] - sol->period * f[i]));
            fmaxv = fmax(fmaxv, fabs(sol->period * f[i]));
        }
    }
    if (getenv("RIDECONT_TEST_VERBOSE"))
        print_message("ab residual %.3g of %.3g\n", res, fmaxv);
    assert_true(res <= 1e-4 * fmaxv);
    /* the direction: ICP 1 and 11, their RLDOT values, and the UDOT rows */
    assert_non_null(tan);
    assert_true(tan->par[0] != 0 && tan->par[1] == 0 && tan->par[2] == 0);
    assert_true(tan->period != 0);
    int nonzero = 0;
    for (int r = 0; r < rc_sol_rows(tan); r++)
        nonzero += tan->u[2 * r] != 0;
    assert_true(nonzero > 100);
    rc_sol_free(sol);
    rc_sol_free(tan);
    rc_system_free(sys);
}

static int count_lines(const char *path)
{
    FILE *f = fopen(path, "r");
    int n = 0, c;
    while (f && (c = fgetc(f)) != EOF)
        n += c == '\n';
    if (f)
        fclose(f);
    return n;
}

/* the first `lines` lines of s.ab, and optionally a replacement first line */
static void write_part(const char *path, int lines, const char *first)
{
    FILE *in = fopen(SAB, "r"), *out = fopen(path, "w");
    assert_true(in && out);
    char buf[512];
    for (int i = 0; i < lines && fgets(buf, sizeof buf, in); i++)
        fputs(i == 0 && first ? first : buf, out);
    fclose(in);
    fclose(out);
}

static void test_read_errors(void **state)
{
    (void)state;
    rc_system *sys = sys_ab();
    rc_sol *sol = NULL;
    rc_error err;
    rc_error_clear(&err);
    assert_int_equal(count_lines(SAB), 411);
    assert_int_equal(rc_auto_read_solution(SAB, 7, sys, &sol, NULL, NULL, &err), RC_ERR_NOTFOUND);
    assert_non_null(strstr(err.msg, "no label 7"));
    char path[256];
    test_tmp_template(path, sizeof path, "ridecont-auto");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    /* cut inside the rows */
    write_part(path, 100, NULL);
    assert_int_equal(rc_auto_read_solution(path, 6, sys, &sol, NULL, NULL, &err), RC_ERR_CONFIG);
    assert_non_null(strstr(err.msg, ":100: the block ends early"));
    /* a header that is not one, and NTPL inconsistent with NTST x NCOL */
    write_part(path, 411, "    4   30    4    6    2    1  201    3\n");
    assert_int_equal(rc_auto_is_sfile(path), 0);
    assert_int_equal(rc_auto_read_solution(path, 6, sys, &sol, NULL, NULL, &err), RC_ERR_CONFIG);
    assert_non_null(strstr(err.msg, ":1: not an AUTO-07p solution header"));
    write_part(path, 411, "    4   30    4    6    2    1  201    3  410   40    4   36\n");
    assert_int_equal(rc_auto_read_solution(path, 6, sys, &sol, NULL, NULL, &err), RC_ERR_CONFIG);
    assert_non_null(strstr(err.msg, "NTPL 201 is not NTST 40"));
    /* a system with another number of states */
    rc_system *s3 = rc_system_create(3, 3);
    assert_int_equal(rc_auto_read_solution(SAB, 6, s3, &sol, NULL, NULL, &err), RC_ERR_CONFIG);
    assert_non_null(strstr(err.msg, "has 2 states; the system has 3"));
    /* a non-number among the values */
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "    4   30    4    6    2    1    1    3    7    0    0   36\n 0.0 1.0 x\n");
    fclose(f);
    assert_int_equal(rc_auto_read_solution(path, 6, sys, &sol, NULL, NULL, &err), RC_ERR_CONFIG);
    assert_non_null(strstr(err.msg, ":2: not a number: 'x"));
    assert_null(sol);
    unlink(path);
    rc_system_free(s3);
    rc_system_free(sys);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_read_ab),
        cmocka_unit_test(test_read_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
