/* The vehicle model's right-hand side, Jacobian, outputs and parameter derivatives allocate
 * nothing (the workspace is sized once), at the same parameters and when the parameters change (the
 * prepared data are refreshed in place). Allocations are counted by interposing
 * malloc/calloc/realloc in this executable (glibc's __libc_* entry points do the work). */
#include "test_util.h"

static volatile long n_alloc; /* volatile: the compiler assumes malloc touches no globals */
static volatile int counting;
#if defined(__SANITIZE_ADDRESS__)
/* AddressSanitizer owns malloc: the count is not possible there (make sanitize) */
#define NO_COUNT 1
#else
extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t a, size_t b);
extern void *__libc_realloc(void *p, size_t n);
void *malloc(size_t n)
{
    n_alloc += counting;
    return __libc_malloc(n);
}
void *calloc(size_t a, size_t b)
{
    n_alloc += counting;
    return __libc_calloc(a, b);
}
void *realloc(void *p, size_t n)
{
    n_alloc += counting;
    return __libc_realloc(p, n);
}
#endif

static void check_file(const char *path, int linear)
{
    rc_error err;
    rc_conf *conf = rc_conf_read(path, &err);
    assert_non_null(conf);
    rc_model_options opt = {.incdir = "", .linear = linear};
    rc_model *m = rc_model_load(conf, &opt, NULL, &err);
    assert_non_null(m);
    rc_system *sys = rc_model_system(m);
    int n = rc_system_dim(sys), np = rc_system_npar(sys), no = rc_system_nout(sys);
    double *u = calloc((size_t)n, sizeof *u), *f = calloc((size_t)n, sizeof *f);
    double *J = calloc((size_t)n * n, sizeof *J), *p = calloc((size_t)np, sizeof *p);
    double *y = calloc((size_t)no + 1, sizeof *y);
    rc_system_get_pars(sys, p);
    rc_syswork *w = rc_syswork_create(sys);
    for (int i = 0; i < n; i++)
        u[i] = 0.01 * sin(1.3 * i + 0.2);
    /* one evaluation first: nothing is allocated lazily later either */
    assert_int_equal(rc_system_eval(sys, w, 0.1, u, p, f, J, 0, NULL, NULL, NULL, &err), 0);
    n_alloc = 0;
    counting = 1;
    for (int k = 0; k < 200; k++) {
        /* every tenth call with another value of the first parameter (re-preparation) */
        if (k % 10 == 0)
            p[0] *= 1.001;
        rc_system_eval(sys, w, 0.01 * k, u, p, f, J, 0, NULL, NULL, NULL, &err);
        rc_system_eval_outputs(sys, 0.01 * k, u, p, y, &err);
        /* the total derivative of every input parameter (into f: the values do not matter) */
        for (int ip = 0; ip < np; ip++)
            if (rc_system_has_dpar(sys, ip))
                rc_system_eval_dpar(sys, 0.01 * k, 0.3, u, p, ip, f, &err);
    }
    counting = 0;
    if (n_alloc)
        print_error("%s (linear %d): %ld allocations\n", path, linear, n_alloc);
    assert_int_equal(n_alloc, 0);
    rc_syswork_free(w);
    free(u);
    free(f);
    free(J);
    free(p);
    free(y);
    rc_model_free(m);
    rc_conf_free(conf);
}

static void test_no_alloc(void **state)
{
    (void)state;
#ifdef NO_COUNT
    skip();
#endif
    const char *files[] = {"constants/bus-quarter.ini", "constants/bus-half.ini",
                           "constants/bus-full.ini", "constants/rail-full.ini"};
    for (int i = 0; i < 4; i++)
        for (int lin = 0; lin < 2; lin++)
            check_file(files[i], lin);
}

/* the counter works: an allocation is seen */
static void test_counter(void **state)
{
    (void)state;
#ifdef NO_COUNT
    skip();
#endif
    n_alloc = 0;
    counting = 1;
    void *volatile q = malloc(16);
    counting = 0;
    free(q);
    assert_int_equal(n_alloc, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_counter),
        cmocka_unit_test(test_no_alloc),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
