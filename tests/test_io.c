/* io: b/s/d files written point by point and read back — columns and units, solutions that
 * restart exactly, appended branches with continuing labels, refusal of non-finite points and
 * of existing files. */
#include "test_util.h"

#include <stdint.h>

#include <float.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>

#include "../demos/duffing/duffing.c"

static char dir[256];

static int setup(void **state)
{
    (void)state;
    return test_dir_make(dir, sizeof dir, "io");
}

static int teardown(void **state)
{
    (void)state;
    return test_dir_remove(dir);
}

static int run_to_files(rc_system *sys, const char *const *kv, int mode, const rc_sol *restart,
                        int rtype)
{
    int n = 0;
    return run_into_files(dir, sys, kv, mode, restart, rtype, &n) == RC_DONE ? n : -1;
}

static void test_branch_and_solutions(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    rc_system_set_par_unit(sys, OMEGA, "rad/s");
    const char *const kv[] = {"parameter=omega", "STOP=0.2,3", "UZR=1.5", "DSMAX=0.05", NULL};
    int n = run_to_files(sys, kv, RC_OUTPUT_CREATE, NULL, 0);
    assert_true(n > 50);
    char b[300], s[300];
    snprintf(b, sizeof b, "%s/b.t", dir);
    snprintf(s, sizeof s, "%s/s.t", dir);
    rc_error e;
    rc_table *t = rc_table_read(b, &e);
    assert_non_null(t);
    assert_int_equal(t->nrow, n);
    assert_int_equal(t->nbranch, 1);
    /* BR PT TY LAB, the continued parameter first, then the others, PERIOD, L2, monitors,
     * STAB MU */
    assert_string_equal(t->names[0], "BR");
    assert_string_equal(t->names[4], "omega");
    assert_string_equal(t->units[4], "rad/s");
    int cper = rc_table_column(t, "PERIOD"), cmax = rc_table_column(t, "max(x)");
    assert_true(cper > 4 && cmax > cper);
    assert_string_equal(t->names[t->ncol - 1], "MU");
    assert_int_equal((int)t->v[2], RC_PT_EP); /* first row EP */
    assert_int_equal((int)t->v[(size_t)(t->nrow - 1) * t->ncol + 2], RC_PT_EP);
    /* the period column is 2 pi / omega (13 significant digits written) */
    for (int r = 0; r < t->nrow; r++)
        assert_rel(t->v[(size_t)r * t->ncol + cper], 2 * M_PI / t->v[(size_t)r * t->ncol + 4],
                   1e-12);
    /* labels: 1 EP, 2..4 UZ, 5 LP ..., the s-file lists them all */
    int labels[32], types[32];
    int nl = rc_io_list_labels(s, labels, types, 32, &e);
    assert_true(nl >= 7);
    assert_int_equal(labels[0], 1);
    assert_int_equal(types[0], RC_PT_EP);
    /* a solution read back restarts exactly: the first point of the restart is that point */
    rc_sol *sol = NULL;
    int type = -1, br = 0;
    assert_int_equal(rc_io_read_solution(s, 2, &sol, NULL, &type, &br, sys, &e), 0);
    assert_int_equal(type, RC_PT_UZ);
    assert_int_equal(br, 1);
    assert_rel(sol->par[OMEGA], 1.5, 1e-15);
    assert_rel(sol->period, 2 * M_PI / 1.5, 1e-15);
    /* appending a new branch (restart in F): BR 2, labels continue after the largest */
    const char *const kv2[] = {"parameter=F", "STOP=0.6", "NMX=20", NULL};
    int n2 = run_to_files(sys, kv2, RC_OUTPUT_APPEND, sol, type);
    assert_true(n2 > 2);
    rc_table_free(t);
    t = rc_table_read(b, &e);
    assert_non_null(t);
    assert_int_equal(t->nbranch, 2);
    assert_int_equal(t->nrow, n + n2);
    int r2 = t->branch_start[1];
    assert_int_equal((int)t->v[(size_t)r2 * t->ncol], 2);
    assert_true(t->v[(size_t)r2 * t->ncol + 3] > labels[nl - 1]);
    /* the restart's first point is the stored solution: same L2 to 1e-10 */
    int cl2 = rc_table_column(t, "L2");
    int ruz = -1;
    for (int r = 0; r < n; r++)
        if ((int)t->v[(size_t)r * t->ncol + 3] == 2)
            ruz = r;
    assert_true(ruz >= 0);
    assert_rel(t->v[(size_t)r2 * t->ncol + cl2], t->v[(size_t)ruz * t->ncol + cl2], 1e-10);
    rc_table_free(t);
    rc_sol_free(sol);
    /* an existing file is refused in CREATE mode, and nothing is written */
    rc_cont *c = rc_cont_create(sys);
    set_keys(c, kv);
    assert_int_equal(rc_cont_start(c), RC_OK);
    assert_null(rc_output_open(dir, "t", sys, c, RC_OUTPUT_CREATE, &e));
    assert_non_null(strstr(e.msg, "exists and replacing it was not asked for"));
    assert_null(strstr(e.msg, "--")); /* no command-line option in a library message */
    rc_cont_free(c);
    rc_system_free(sys);
}

static int keep_first(const rc_point *p, void *ctx)
{
    rc_point *q = ctx;
    if (!q->npar)
        *q = *p;
    return 1; /* stop after the first point */
}

/* A continuation of Duffing in omega stopped at its first point, which is copied into *p
 * (its arrays belong to the handle). */
static rc_cont *first_point(rc_system *sys, rc_point *p)
{
    rc_cont *c = rc_cont_create(sys);
    const char *const kv[] = {"parameter=omega", "NMX=1", NULL};
    set_keys(c, kv);
    memset(p, 0, sizeof *p);
    rc_cont_set_callback(c, keep_first, p);
    rc_cont_start(c);
    return c;
}

/* Duffing's system, its first point in p (without its solution, so no s block) and an output
 * NAME replacing files in dir: the three handles a test of the writer frees. */
typedef struct {
    rc_system *sys;
    rc_cont *c;
    rc_output *o;
} first_out;

static first_out open_first(const char *name, rc_point *p)
{
    first_out f;
    rc_error e;
    f.sys = ridecont_system();
    f.c = first_point(f.sys, p);
    f.o = rc_output_open(dir, name, f.sys, f.c, RC_OUTPUT_REPLACE, &e);
    assert_non_null(f.o);
    p->sol = NULL;
    return f;
}

static void close_first(first_out *f)
{
    rc_output_close(f->o);
    rc_cont_free(f->c);
    rc_system_free(f->sys);
}

static void test_refuses_non_finite(void **state)
{
    (void)state;
    rc_point p;
    first_out fo = open_first("nan", &p);
    double mon[8];
    memcpy(mon, p.mon, sizeof(double) * (size_t)p.nmon);
    mon[1] = NAN;
    p.mon = mon;
    assert_int_equal(rc_output_point(fo.o, &p), RC_ERR_NAN);
    close_first(&fo);
    /* nothing but headers in the file */
    char b[300];
    snprintf(b, sizeof b, "%s/b.nan", dir);
    FILE *f = fopen(b, "r");
    char line[4096];
    int data = 0;
    while (f && fgets(line, sizeof line, f))
        data += line[0] != '#' && line[0] != '\n';
    if (f)
        fclose(f);
    assert_int_equal(data, 0);
}

/* A write cut short (here by the file-size limit, as by a full disk) leaves the file as it was
 * before the point: the part written is removed again and the error says so. */
static void test_cut_write_removed(void **state)
{
    (void)state;
    rc_point p;
    first_out fo = open_first("cut", &p);
    rc_output *o = fo.o;
    assert_int_equal(rc_output_point(o, &p), RC_OK);
    assert_int_equal(rc_output_flush(o), RC_OK);
    char b[300];
    snprintf(b, sizeof b, "%s/b.cut", dir);
    struct stat st;
    assert_int_equal(stat(b, &st), 0);
    off_t before = st.st_size;
    struct rlimit old, lim;
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
    lim = old;
    lim.rlim_cur = (rlim_t)before + 40; /* the next b row is longer: 40 of its bytes fit */
    void (*h)(int) = signal(SIGXFSZ, SIG_IGN);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);
    assert_int_equal(rc_output_point(o, &p), RC_OK); /* held back: nothing written yet */
    int rc = rc_output_flush(o);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &old), 0);
    signal(SIGXFSZ, h);
    assert_int_equal(rc, RC_ERR_IO);
    assert_non_null(strstr(rc_output_errmsg(o), "its incomplete last entry was removed"));
    assert_int_equal(stat(b, &st), 0);
    assert_int_equal(st.st_size, before);
    /* and the next point is written whole after it (the failed rows are not repeated) */
    assert_int_equal(rc_output_point(o, &p), RC_OK);
    assert_int_equal(rc_output_flush(o), RC_OK);
    assert_int_equal(stat(b, &st), 0);
    assert_true(st.st_size > before + 40);
    close_first(&fo);
}

/* The outputs of test_solution_outputs: x, counted, and failing from t = fail_t on. */
typedef struct {
    int calls;
    double fail_t;
} out_probe;

static int probe_outputs(double t, const double *u, const double *p, double *y, void *ctx)
{
    (void)p;
    out_probe *q = ctx;
    q->calls++;
    y[0] = u[0];
    return t >= q->fail_t;
}

/* Whether the "#@ columns" lines of the s-file name outputs (has[k] for the k-th block, at most
 * max) and the numbers of each block's first data row (cols[k]); the count of blocks. */
static int block_columns(const char *path, int *has, int *cols, int max)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[16384];
    int k = -1, first = 0;
    while (fgets(line, sizeof line, f)) {
        if (!strncmp(line, "#@ columns", 10) && k + 1 < max) {
            has[++k] = strstr(line, " outputs=") != NULL;
            first = 1;
        } else if (first && line[0] != '#' && line[0] != '\n') {
            int n = 0;
            for (char *t = strtok(line, " \n"); t; t = strtok(NULL, " \n"))
                n++;
            cols[k] = n;
            first = 0;
        }
    }
    fclose(f);
    return k + 1;
}

/* An s block evaluates the outputs once a row and writes those values after the states; when
 * one of them cannot be evaluated, the block has no output columns (its header says so). */
static void test_solution_outputs(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    out_probe q = {0, INFINITY};
    static const char *const names[] = {"xo"};
    assert_int_equal(rc_system_set_context(sys, &q, NULL), RC_OK);
    assert_int_equal(rc_system_set_outputs(sys, 1, names, probe_outputs), RC_OK);
    rc_point p;
    rc_cont *c = first_point(sys, &p);
    assert_true(p.label > 0 && p.sol);
    rc_error e;
    rc_output *o = rc_output_open(dir, "outs", sys, c, RC_OUTPUT_REPLACE, &e);
    assert_non_null(o);
    q.calls = 0;
    assert_int_equal(rc_output_point(o, &p), RC_OK);
    assert_int_equal(q.calls, rc_sol_rows(p.sol));
    q.fail_t = 0.5 * p.sol->period;
    assert_int_equal(rc_output_point(o, &p), RC_OK);
    rc_output_close(o);
    char sf[300];
    snprintf(sf, sizeof sf, "%s/s.outs", dir);
    int has[4], cols[4];
    assert_int_equal(block_columns(sf, has, cols, 4), 2);
    assert_true(has[0] && !has[1]);
    assert_int_equal(cols[0], 1 + 2 + 1 + 2); /* tau, x, v, xo, the tangent's d(x), d(v) */
    assert_int_equal(cols[1], 1 + 2 + 2);
    rc_cont_free(c);
    rc_system_free(sys);
}

/* The next data line (not a comment, not empty) of f into line; 0 at the end. */
static int next_data_line(FILE *f, char *line, size_t len)
{
    while (fgets(line, (int)len, f))
        if (line[0] != '#' && line[0] != '\n')
            return 1;
    return 0;
}

/* Data rows of a file (neither comments nor empty lines); -1 when it cannot be read. */
static int data_rows(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    char line[4096];
    int n = 0;
    while (next_data_line(f, line, sizeof line))
        n++;
    fclose(f);
    return n;
}

/* Rows are held back and written together: by rc_output_flush, after the hold time (0.1 s
 * unless set), with a labelled
 * point's s block (so that every s label is in the b-file), by a d-file comment (which
 * follows them) and at close; the b and d files always hold the same rows. */
static void test_rows_held_back(void **state)
{
    (void)state;
    rc_point p;
    first_out fo = open_first("held", &p);
    rc_output *o = fo.o;
    char b[300], d[300], sf[300];
    snprintf(b, sizeof b, "%s/b.held", dir);
    snprintf(d, sizeof d, "%s/d.held", dir);
    snprintf(sf, sizeof sf, "%s/s.held", dir);
    rc_output_set_hold(o, 1e9); /* held until written for one of the other reasons */
    assert_int_equal(rc_output_point(o, &p), RC_OK);
    assert_int_equal(rc_output_point(o, &p), RC_OK);
    assert_int_equal(data_rows(b), 0);
    assert_int_equal(rc_output_flush(o), RC_OK);
    assert_int_equal(data_rows(b), 2);
    assert_int_equal(data_rows(d), 2);
    assert_int_equal(rc_output_flush(o), RC_OK); /* nothing held: nothing written */
    assert_int_equal(data_rows(b), 2);
    /* held no longer than the hold time: the next point takes the one before it out */
    rc_output_set_hold(o, 0.05);
    assert_int_equal(rc_output_point(o, &p), RC_OK);
    struct timespec nap = {0, 120000000};
    nanosleep(&nap, NULL);
    assert_int_equal(rc_output_point(o, &p), RC_OK);
    assert_int_equal(data_rows(b), 4);
    rc_output_set_hold(o, 1e9);
    /* a comment in the d-file comes after the rows held */
    assert_int_equal(rc_output_point(o, &p), RC_OK);
    assert_int_equal(rc_output_comment(o, "after five points"), RC_OK);
    assert_int_equal(data_rows(d), 5);
    assert_int_equal(data_rows(b), 5);
    /* a labelled point with its solution: its rows go out with its block */
    rc_point q;
    rc_cont *c2 = first_point(fo.sys, &q);
    assert_true(q.label > 0 && q.sol);
    assert_int_equal(rc_output_point(o, &p), RC_OK);
    assert_int_equal(rc_output_point(o, &q), RC_OK);
    assert_int_equal(data_rows(b), 7);
    assert_int_equal(data_rows(d), 7);
    /* a hold of 0 writes every point at once */
    rc_output_set_hold(o, 0);
    assert_int_equal(rc_output_point(o, &p), RC_OK);
    assert_int_equal(data_rows(b), 8);
    rc_output_set_hold(o, 1e9);
    /* and close writes what is held */
    assert_int_equal(rc_output_point(o, &p), RC_OK);
    close_first(&fo);
    rc_cont_free(c2);
    assert_int_equal(data_rows(b), 9);
    assert_int_equal(data_rows(d), 9);
    FILE *f = fopen(sf, "r");
    assert_non_null(f);
    fclose(f);
}

/* The b row printf's formats give for p (doc/files.md), into want. */
static void expect_b_row(const rc_cont *c, const rc_point *p, char *want, size_t len)
{
    int icp = rc_cont_parameter(c);
    size_t n = (size_t)snprintf(want, len, "  %4d %6d  %-3s%5d", p->br, p->pt,
                                rc_point_type_str(p->type), p->label);
    n += (size_t)snprintf(want + n, len - n, " %21.13e", p->par[icp]);
    for (int k = 0; k < p->npar; k++)
        if (k != icp)
            n += (size_t)snprintf(want + n, len - n, " %21.13e", p->par[k]);
    n += (size_t)snprintf(want + n, len - n, " %21.13e %21.13e", p->period, p->l2);
    for (int k = 0; k < p->nmon; k++)
        n += (size_t)snprintf(want + n, len - n, " %21.13e", p->mon[k]);
    snprintf(want + n, len - n, " %4d %21.13e\n", p->stable, p->mu);
}

/* The d row printf's formats give for p, into want. */
static void expect_d_row(const rc_point *p, char *want, size_t len)
{
    size_t n = (size_t)snprintf(want, len, "  %4d %6d  %-3s%5d %5d %21.13e %21.13e %5d %9.2e",
                                p->br, p->pt, rc_point_type_str(p->type), p->label, p->iters,
                                p->ds, p->arclength, p->ntst, p->err);
    for (int k = 0; k < p->nmult; k++)
        n += (size_t)snprintf(want + n, len - n, " %21.13e %21.13e", p->mult_re[k],
                              p->mult_im[k]);
    snprintf(want + n, len - n, "\n");
}

/* The b and d rows and the s block are formatted without printf (io.c's text_*): every column
 * must be what printf's formats of doc/files.md give, for values at the edges of the formats
 * (rounding carries, subnormals, -0, the largest double, integers wider than their columns). */
static void test_rows_as_printf(void **state)
{
    (void)state;
    rc_system *sys = ridecont_system();
    rc_point p;
    rc_cont *c = first_point(sys, &p);
    assert_true(p.npar > 0 && p.npar <= 8 && p.nmon <= 8 && p.nmult <= 4 && p.sol);
    static const double v[] = {-0.0, 4.9406564584124654e-324, 2.2250738585072014e-308,
                               1.7976931348623157e308, -1.2345678901234567e-100,
                               0.99999999999995, 9.99999999999995e22, -0.049999999999999996,
                               123456789.0, 1.0 / 3.0, -7.0, 1e21};
    const size_t nv = sizeof v / sizeof v[0];
    size_t iv = 0;
#define NEXT_V() (v[iv++ % nv])
    double par[8], mon[8], mr[4], mi[4];
    for (int k = 0; k < p.npar; k++)
        par[k] = NEXT_V();
    for (int k = 0; k < p.nmon; k++)
        mon[k] = NEXT_V();
    for (int k = 0; k < p.nmult; k++) {
        mr[k] = NEXT_V();
        mi[k] = NEXT_V();
    }
    p.par = par;
    p.mon = mon;
    p.mult_re = mr;
    p.mult_im = mi;
    p.period = NEXT_V();
    p.l2 = NEXT_V();
    p.mu = NEXT_V();
    p.ds = NEXT_V();
    p.arclength = NEXT_V();
    p.err = 0.0995;
    p.br = 12345;   /* wider than %4d */
    p.pt = 1234567; /* wider than %6d */
    p.label = 3;
    p.iters = 123456;
    p.ntst = 40;
    p.stable = 1;
    p.reason = "a note";
    rc_sol *sol = rc_sol_copy(p.sol);
    size_t nu = (size_t)rc_sol_rows(sol) * (size_t)sol->n;
    for (size_t k = 0; k < nu; k++)
        sol->u[k] = k % 3 ? NEXT_V() * (k % 2 ? 1 : -1e-3) : sol->u[k];
    p.sol = sol;
    p.tangent = NULL;
    rc_error e;
    rc_output *o = rc_output_open(dir, "fmt", sys, c, RC_OUTPUT_REPLACE, &e);
    assert_non_null(o);
    assert_int_equal(rc_output_point(o, &p), RC_OK);

    /* a second point with narrow integers (the first's are wider than their columns) */
    rc_point q = p;
    q.br = 1;
    q.pt = 7;
    q.label = 0;
    q.iters = 2;
    q.stable = 0;
    q.reason = "";
    assert_int_equal(rc_output_point(o, &q), RC_OK);
    rc_output_close(o);

    char want[4096], line[8192], path[300];
    snprintf(path, sizeof path, "%s/b.fmt", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    const rc_point *pts[2] = {&p, &q};
    for (int i = 0; i < 2; i++) {
        expect_b_row(c, pts[i], want, sizeof want);
        assert_true(next_data_line(f, line, sizeof line));
        assert_string_equal(line, want);
    }
    fclose(f);
    snprintf(path, sizeof path, "%s/d.fmt", dir);
    f = fopen(path, "r");
    assert_non_null(f);
    for (int i = 0; i < 2; i++) {
        expect_d_row(pts[i], want, sizeof want);
        assert_true(next_data_line(f, line, sizeof line));
        assert_string_equal(line, want);
        if (i == 0) {
            assert_true(fgets(line, sizeof line, f) != NULL);
            snprintf(want, sizeof want, "#! point %d %s: a note\n", p.pt,
                     rc_point_type_str(p.type));
            assert_string_equal(line, want);
        }
    }
    fclose(f);

    /* the s block's rows: "  %24.17e" for tau, " %24.17e" for each state and output */
    snprintf(path, sizeof path, "%s/s.fmt", dir);
    f = fopen(path, "r");
    assert_non_null(f);
    int rows = 0, nout = rc_system_nout(sys);
    double y[16];
    assert_true(nout <= 16);
    while (next_data_line(f, line, sizeof line)) {
        const double *u = sol->u + (size_t)rows * (size_t)sol->n;
        double tau = rc_sol_tau(sol, rows);
        size_t n = (size_t)snprintf(want, sizeof want, "  %24.17e", tau);
        for (int i = 0; i < sol->n; i++)
            n += (size_t)snprintf(want + n, sizeof want - n, " %24.17e", u[i]);
        assert_int_equal(rc_system_eval_outputs(sys, sol->period * tau, u, sol->par, y, &e), 0);
        for (int i = 0; i < nout; i++)
            n += (size_t)snprintf(want + n, sizeof want - n, " %24.17e", y[i]);
        snprintf(want + n, sizeof want - n, "\n");
        assert_string_equal(line, want);
        rows++;
    }
    fclose(f);
    assert_int_equal(rows, rc_sol_rows(sol));
#undef NEXT_V
    rc_sol_free(sol);
    rc_cont_free(c);
    rc_system_free(sys);
}

/* rc_io_format_e gives printf's "%.Pe" character for character: random bit patterns of every
 * exponent, powers of ten and their neighbours (where the decimal exponent's estimate is off
 * by one), values next to half-way points of the last digit (where the double-double rounding
 * must defer to the exact conversion), and the edges of the range it decides itself. */
static int format_differs(double x, int prec)
{
    char want[64], got[64];
    snprintf(want, sizeof want, "%.*e", prec, x);
    rc_io_format_e(got, sizeof got, x, prec);
    if (strcmp(want, got)) {
        print_message("x = %a, prec %d: printf %s, rc_io_format_e %s\n", x, prec, want, got);
        return 1;
    }
    return 0;
}

static void test_format_e_as_printf(void **state)
{
    (void)state;
    static const int precs[] = {2, 13, 17, 1, 5, 9, 16};
    int bad = 0;
    uint64_t z = 0x9e3779b97f4a7c15u;
    for (int i = 0; i < 100000; i++) {
        z ^= z << 13;
        z ^= z >> 7;
        z ^= z << 17;
        double x;
        memcpy(&x, &z, sizeof x);
        if (!isfinite(x))
            continue;
        bad += format_differs(x, precs[i % 3]);
        if (i % 10 == 0)
            bad += format_differs(x, precs[3 + i / 10 % 4]);
    }
    for (int k = -300; k <= 300; k++) {
        double p = pow(10, k);
        const double v[] = {p, nextafter(p, 0), nextafter(p, INFINITY), -p, 0.5 * p, 9.5 * p,
                            9.99999999999995 * p, 9.999999999999999e-1 * p};
        for (size_t j = 0; j < sizeof v / sizeof v[0]; j++)
            for (size_t q = 0; q < 3; q++)
                bad += format_differs(v[j], precs[q]);
    }
    /* decimal half-way points of the last digit and their neighbouring doubles */
    for (int i = 0; i < 2000; i++) {
        z ^= z << 13;
        z ^= z >> 7;
        z ^= z << 17;
        for (size_t q = 0; q < 3; q++) {
            int prec = precs[q];
            char txt[64];
            snprintf(txt, sizeof txt, "%d.%017llu5e%d", (int)(1 + z % 9),
                     (unsigned long long)(z / 9 % 100000000000000000ull), (int)(z % 600) - 300);
            /* keep prec digits after the point, then the 5 */
            char *dot = strchr(txt, '.'), *e = strchr(txt, 'e');
            memmove(dot + 1 + prec, e - 1, strlen(e - 1) + 1);
            double x = strtod(txt, NULL);
            bad += format_differs(x, prec) + format_differs(nextafter(x, 0), prec) +
                   format_differs(nextafter(x, INFINITY), prec);
        }
    }
    /* subnormals, the largest binades, values next to the powers of ten from both sides (the
     * last digit rounding up to a new power), and values whose exponent estimate from the
     * binary exponent is one too small (just above a power of ten) */
    for (int i = 0; i < 20000; i++) {
        z ^= z << 13;
        z ^= z >> 7;
        z ^= z << 17;
        uint64_t sub = z & 0x800fffffffffffffu, big = sub | (uint64_t)(0x7e0 + z % 31) << 52;
        double xs, xb, u = (double)(z >> 11) * 0x1p-53, p = pow(10, (int)(z % 601) - 300);
        memcpy(&xs, &sub, sizeof xs);
        memcpy(&xb, &big, sizeof xb);
        const double v[] = {xs, xb, p * (1 - u * 1e-13), p * (1 + u * 1e-13), -p * (1 - u * 1e-3),
                            p * (1 + u * 1e-3)};
        for (size_t j = 0; j < sizeof v / sizeof v[0]; j++)
            bad += format_differs(v[j], precs[(i + j) % 3]);
    }
    const double edge[] = {0.0, -0.0, 1e-290, nextafter(1e-290, 0), 1e300,
                           nextafter(1e300, INFINITY), DBL_MAX, -DBL_MIN,
                           4.9406564584124654e-324, 1.5, 2.5, 0.125, 1e23, 9007199254740993.0};
    for (size_t j = 0; j < sizeof edge / sizeof edge[0]; j++)
        for (int prec = 0; prec <= 17; prec++)
            bad += format_differs(edge[j], prec);
    /* exact ties of the last digit, which printf rounds to even (here: up) */
    const struct {
        double x;
        int prec;
    } tie[] = {{1.375, 2}, {123456789012335.0, 13}, {1.000011444091796875, 17}};
    for (size_t j = 0; j < sizeof tie / sizeof tie[0]; j++)
        bad += format_differs(tie[j].x, tie[j].prec) + format_differs(-tie[j].x, tie[j].prec);
    assert_int_equal(bad, 0);
    /* truncated as snprintf truncates */
    char small[6];
    rc_io_format_e(small, sizeof small, -1.25, 13);
    assert_string_equal(small, "-1.25");
}

static void test_bad_solution_files(void **state)
{
    (void)state;
    char p[300];
    snprintf(p, sizeof p, "%s/s.bad", dir);
    const char *cases[][2] = {
        {"#@ label=1 type=EP branch=1 point=1 problem=forced n=2 npar=4 ntst=2 ncol=2 mult=1 "
         "period=1\n#@ par zeta=1 gamma=1 F=1 omega=1\n#@ mesh 0 0.7 0.5\n",
         "mesh points must increase"},
        {"#@ label=1 type=EP branch=1 point=1 problem=forced n=2 npar=4 ntst=1 ncol=2 mult=1 "
         "period=1\n#@ par zeta=1 gamma=1 F=1 omega=1\n#@ mesh 0 1\n#@ columns tau=1 states=2-3\n"
         "# tau x v\n0 1 2\n0.5 1 x\n",
         "s.bad:7: 'x' in the solution row is not a finite number"},
        {"#@ label=1 type=EP branch=1 point=1 problem=forced n=2 npar=4 ntst=1 ncol=2 mult=1 "
         "period=1\n#@ par zeta=1 nope=1 F=1 omega=1\n#@ mesh 0 1\n#@ columns tau=1 states=2-3\n"
         "# tau x v\n0 1 2\n0.5 1 2\n1 1 2\n",
         "s.bad:2: 'nope' is not a parameter"},
        {"#@ label=1 type=EP branch=1 point=1 problem=forced n=3 npar=4 ntst=1 ncol=2 mult=1 "
         "period=1\n#@ par zeta=1 gamma=1 F=1 omega=1\n#@ mesh 0 1\n#@ columns tau=1 states=2-4\n"
         "# tau x v w\n0 1 2 3\n0.5 1 2 3\n1 1 2 3\n",
         "has 3 states"},
    };
    rc_system *sys = ridecont_system();
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        FILE *f = fopen(p, "w");
        fputs(cases[i][0], f);
        fclose(f);
        rc_sol *sol = NULL;
        int type = 0;
        rc_error e;
        assert_true(rc_io_read_solution(p, 1, &sol, NULL, &type, NULL, sys, &e) != 0);
        assert_null(sol);
        if (!strstr(e.msg, cases[i][1]))
            print_error("got '%s', want '%s'\n", e.msg, cases[i][1]);
        assert_non_null(strstr(e.msg, cases[i][1]));
    }
    rc_error e;
    rc_sol *sol = NULL;
    int type;
    assert_int_equal(rc_io_read_solution(p, 7, &sol, NULL, &type, NULL, sys, &e), RC_ERR_NOTFOUND);
    rc_system_free(sys);
}

static void write_text(const char *path, const char *text, size_t len)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, len, f), len);
    fclose(f);
}

/* one well-formed block of the Duffing system: label L, 3 rows */
#define SBLOCK(L)                                                                                  \
    "#@ label=" #L " type=UZ branch=1 point=4 problem=forced n=2 npar=4 ntst=1 ncol=2 mult=1 "   \
    "period=6.5\n#@ par zeta=0.05 gamma=1 F=0.5 omega=1\n#@ mesh 0 1\n"                         \
    "#@ tangent period=0 zeta=0 gamma=0 F=0 omega=1\n"                                          \
    "#@ columns tau=1 states=2-3 tangent=4-5 time=tau*period\n# tau x v d(x) d(v)\n"            \
    "0 1 2 0.1 0.2\n0.5 -1 3 0.3 0.4\n1 1 2 0.1 0.2\n\n\n"

/* Every rule of the s-file reader is enforced with the line it is about. */
static void test_sfile_rules(void **state)
{
    (void)state;
    char p[300];
    snprintf(p, sizeof p, "%s/s.rules", dir);
    const char *hdr = "#@ label=1 type=UZ branch=1 point=4 problem=forced n=2 npar=4 ntst=1 ncol=2 "
                      "mult=1 period=6.5\n";
    const char *par = "#@ par zeta=0.05 gamma=1 F=0.5 omega=1\n";
    const char *rest = "#@ mesh 0 1\n#@ columns tau=1 states=2-3\n# tau x v\n0 1 2\n0.5 1 2\n1 1 2\n";
    char buf[4096];
    const struct {
        const char *head, *par, *rest, *want;
    } cases[] = {
        {"#@ label=99999999999 type=UZ\n", "", "", "s.rules:1: 'label=99999999999' is not an integer"},
        {"#@ label=1 type=ZZ branch=1 problem=forced n=2 npar=4 ntst=1 ncol=2 mult=1 period=1\n", par,
         rest, "s.rules:1: unknown point type 'ZZ'"},
        {"#@ label=1 label=1 type=UZ\n", par, rest, "s.rules:1: 'label=' given twice"},
        {"#@ label=1 type=UZ branch=1 problem=forced n=2 npar=4 ntst=1 ncol=2 mult=1\n", par, rest,
         "s.rules:1: missing 'period='"},
        {"#@ label=1 type=UZ branch=1 problem=forced n=2 npar=4 ntst=1 ncol=9 mult=1 period=1\n",
         par, rest, "s.rules:1: bad ntst/ncol"},
        {"#@ label=1 type=UZ branch=1 problem=forced n=2 npar=4 ntst=1 ncol=2 mult=1 period=nan\n",
         par, rest, "s.rules:1: 'period=nan' is not a finite number"},
        {hdr, "#@ par zeta=0.05 gamma=1 F=0.5\n", rest, "s.rules:2: 3 parameters in the '#@ par' line, npar=4"},
        {hdr, "#@ par zeta=0.05 zeta=1 F=0.5 omega=1\n", rest, "s.rules:2: 'zeta' given twice"},
        {hdr, par, "#@ mesh 0 1 2\n", "s.rules:3: more than 2 numbers in the mesh"},
        {hdr, par, "#@ mesh 0 1\n#@ columns tau=1 states=2-4\n", "s.rules:4: states=2-4, expected states=2-3"},
        {hdr, par, "#@ mesh 0 1\n#@ columns tau=1 states=2-3 outputs=5-6\n",
         "s.rules:4: outputs=5-6, expected outputs=4-LAST"},
        {hdr, par, "#@ mesh 0 1\n#@ columns tau=1 states=2-3 tangent=4-6\n",
         "s.rules:4: tangent=4-6, expected tangent=4-5"},
        {hdr, par, "#@ mesh 0 1\n#@ columns tau=1 states=2-3 colour=red\n",
         "s.rules:4: unknown key 'colour' in '#@ columns'"},
        {hdr, par, "#@ mesh 0 1\n#@ columns tau=1 states=2-3\n# tau x\n",
         "s.rules:5: 2 column names, '#@ columns' gives 3"},
        {hdr, par, "#@ mesh 0 1\n#@ columns tau=1 states=2-3\n# tau x v\n0 1 2 3\n",
         "s.rules:6: more than 3 numbers in the solution row"},
        {hdr, par, "#@ mesh 0 1\n#@ columns tau=1 states=2-3\n# tau x v\n0 1 2\n\n0.5 1 2\n",
         "s.rules:7: label 1 has 1 solution rows, expected 3"},
        {hdr, par, "#@ mesh 0 1\n#@ columns tau=1 states=2-3\n# tau x v\n0 1 2\n0.5 1 inf\n",
         "s.rules:7: 'inf' in the solution row is not a finite number"},
        {hdr, par, "#@ mesh 0 1\n#@ columns tau=1 states=2-3\n# tau x v\n0 1 2\n0.5 1 2\n1 1 2\nx\n",
         "s.rules:9: text after the last solution row"},
        {"junk\n", "", "", "s.rules:1: expected a '#@ label=' line"},
    };
    rc_system *sys = ridecont_system();
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        snprintf(buf, sizeof buf, "%s%s%s", cases[i].head, cases[i].par, cases[i].rest);
        write_text(p, buf, strlen(buf));
        rc_sol *sol = NULL;
        int type = 0;
        rc_error e;
        rc_error_clear(&e);
        assert_true(rc_io_read_solution(p, 1, &sol, NULL, &type, NULL, sys, &e) < 0);
        assert_null(sol);
        if (!strstr(e.msg, cases[i].want))
            print_error("case %zu: got '%s', want '%s'\n", i, e.msg, cases[i].want);
        assert_non_null(strstr(e.msg, cases[i].want));
    }
    /* a NUL byte */
    write_text(p, "#@ label=1\0 type=UZ\n", 20);
    rc_error e;
    rc_sol *sol = NULL, *tg = NULL;
    int type = 0, br = 0;
    assert_true(rc_io_read_solution(p, 1, &sol, NULL, &type, NULL, sys, &e) < 0);
    assert_non_null(strstr(e.msg, "s.rules:1: the line contains a NUL byte"));
    /* a well-formed block reads back with its direction */
    write_text(p, SBLOCK(1) SBLOCK(2), strlen(SBLOCK(1) SBLOCK(2)));
    assert_int_equal(rc_io_read_solution(p, 2, &sol, &tg, &type, &br, sys, &e), RC_OK);
    assert_int_equal(type, RC_PT_UZ);
    assert_non_null(tg);
    assert_rel(sol->u[2], -1, 0);
    assert_rel(tg->u[3], 0.4, 0);
    assert_rel(tg->par[OMEGA], 1, 0);
    rc_sol_free(sol);
    rc_sol_free(tg);
    rc_system_free(sys);
}

/* A block the file ends inside: readable before it, cut off by the repair, labels kept. */
static void test_sfile_incomplete_tail(void **state)
{
    (void)state;
    char p[300];
    snprintf(p, sizeof p, "%s/s.tail", dir);
    const char *full = SBLOCK(1) SBLOCK(2);
    size_t one = strlen(SBLOCK(1));
    rc_error e;
    /* cut at every byte of the second block: always one complete block and an incomplete one */
    for (size_t cut = one + 1; cut < strlen(full) - 2; cut += 7) {
        write_text(p, full, cut);
        rc_sfile_index *x = rc_sfile_scan(p, &e);
        assert_non_null(x);
        assert_int_equal(x->n, 1);
        assert_int_equal(x->incomplete, 1);
        assert_int_equal(x->incomplete_line, 12);
        rc_sfile_index_free(x);
        rc_sblock *b = NULL;
        assert_int_equal(rc_sfile_read_block(p, 1, &b, &e), RC_OK);
        rc_sblock_free(b);
        assert_true(rc_sfile_read_block(p, 2, &b, &e) < 0);
        assert_non_null(strstr(e.msg, "s.tail:12: the block is incomplete"));
        char note[RC_ERRMSG_MAX];
        assert_int_equal(rc_sfile_drop_incomplete_tail(p, note, sizeof note, &e), RC_OK);
        assert_non_null(strstr(note, "s.tail:12: dropped an incomplete solution block"));
        /* what is left is the first block exactly */
        struct stat st;
        assert_int_equal(stat(p, &st), 0);
        assert_int_equal((size_t)st.st_size, one);
    }
    /* nothing to drop: the file is not touched */
    write_text(p, full, strlen(full));
    char note[RC_ERRMSG_MAX];
    assert_int_equal(rc_sfile_drop_incomplete_tail(p, note, sizeof note, &e), RC_OK);
    assert_string_equal(note, "");
    struct stat st;
    assert_int_equal(stat(p, &st), 0);
    assert_int_equal((size_t)st.st_size, strlen(full));
}

/* Every rule of the b/d-table reader, and branches with other columns for the BR scan. */
static void test_table_rules(void **state)
{
    (void)state;
    char p[300];
    snprintf(p, sizeof p, "%s/b.rules", dir);
    const char *hb = "# ridecont 0.1 branch file\n# units: - - - - - - - -\n"
                     "#   BR PT TY LAB omega L2 STAB MU\n";
    char buf[2048];
    const struct {
        const char *head, *rows, *want;
    } cases[] = {
        {"# ridecont 0.1 branch file\n", "1 1 EP 1 0.2 1 1 0.5\n", "b.rules:2: data before the column header"},
        {hb, "1 1 EP 1 0.2 1 1\n", "b.rules:4: 7 values, expected 8"},
        {hb, "1 1 EP 1 0.2 1 1 0.5 9\n", "b.rules:4: more than 8 values"},
        {hb, "1 1 XX 1 0.2 1 1 0.5\n", "b.rules:4: column 3 (TY): unknown point type 'XX'"},
        {hb, "1 1 EP 1 nan 1 1 0.5\n", "b.rules:4: column 5 (omega) is not a finite number: 'nan'"},
        {hb, "1.5 1 EP 1 0.2 1 1 0.5\n", "b.rules:4: column 1 (BR) must be an integer"},
        {hb, "1 1 EP -1 0.2 1 1 0.5\n", "b.rules:4: column 4 (LAB) must be a label number"},
        {hb, "1 1 EP 1 0.2 1 1 0.5", "b.rules:4: the last line is incomplete"},
        {hb, "\n\n#   BR PT TY LAB omega L2 MU\n", "b.rules:6: a branch file's last columns are STAB MU"},
        {hb, "\n\n#   BR PT TY LAB omega PERIOD L2 STAB MU\n2 1 EP 3 0.3 6.1 1 1\n",
         "b.rules:7: 8 values, expected 9"},
        {"# ridecont 0.1 branch file\n# units: - -\n#   BR PT TY LAB omega L2 STAB MU\n", "",
         "b.rules:3: 2 units for 8 columns"},
        {"# ridecont 0.1 branch file\n#   BR PT TY omega L2 STAB MU\n", "", "b.rules:2: column 4 must be LAB"},
        {"# ridecont 0.1 branch file\n#   BR PT TY LAB omega L2 MU STAB\n", "",
         "b.rules:2: a branch file's last columns are STAB MU"},
        {"# ridecont 0.1 branch file\n#   BR PT TY LAB L2 L2 STAB MU\n", "", "b.rules:2: column L2 given twice"},
        {"# ridecont 0.1 diagnostics file\n#   BR PT TY LAB ITERS DS ARCLENGTH NTST re(mu1)\n", "",
         "b.rules:2: the multipliers come in re/im pairs"},
        {"# ridecont 0.1 diagnostics file\n#   BR PT TY LAB ITERS DS ARCLENGTH NTST ERR re(mu1)\n", "",
         "b.rules:2: the multipliers come in re/im pairs"},
        {"# ridecont 0.1 diagnostics file\n#   BR PT TY LAB DS\n", "", "b.rules:2: column 5 must be ITERS"},
        {"# nothing\n", "", "b.rules: no column header"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        snprintf(buf, sizeof buf, "%s%s", cases[i].head, cases[i].rows);
        write_text(p, buf, strlen(buf));
        rc_error e;
        rc_error_clear(&e);
        rc_table *t = rc_table_read(p, &e);
        assert_null(t);
        if (!strstr(e.msg, cases[i].want))
            print_error("case %zu: got '%s', want '%s'\n", i, e.msg, cases[i].want);
        assert_non_null(strstr(e.msg, cases[i].want));
    }
    /* an equilibrium branch, then orbits from its Hopf point (one more column, PERIOD), then
     * equilibria again: one table, each branch with its own columns */
    snprintf(buf, sizeof buf, "%s1 1 EP 1 0.2 1 1 0.5\n1 2 HB 2 0.3 1 0 0.1\n\n\n"
                              "# ridecont 0.1 branch file\n# units: - - - - - s - - -\n"
                              "#   BR PT TY LAB omega PERIOD L2 STAB MU\n"
                              "2 1 EP 3 0.3 6.1 1.5 1 0.9\n2 2 EP 4 0.35 6.2 1.7 1 0.8\n\n\n%s"
                              "3 1 EP 5 0.4 2 0 0.2\n",
             hb, hb);
    write_text(p, buf, strlen(buf));
    rc_error e;
    rc_table *th = rc_table_read(p, &e);
    assert_non_null(th);
    assert_int_equal(th->nbranch, 3);
    assert_int_equal(th->ncol, 9);
    assert_int_equal(rc_table_branch_ncol(th, 0), 8);
    assert_int_equal(rc_table_branch_ncol(th, 1), 9);
    assert_int_equal(rc_table_branch_ncol(th, 2), 8);
    assert_int_equal(rc_table_branch_column(th, 0, "PERIOD"), -1);
    assert_int_equal(rc_table_branch_column(th, 1, "PERIOD"), 5);
    assert_int_equal(rc_table_branch_column(th, 1, "STAB"), 7);
    assert_int_equal(rc_table_branch_column(th, 0, "STAB"), 6);
    assert_int_equal(rc_table_branch_column(th, 0, "9"), -1); /* past its own columns */
    assert_int_equal(rc_table_branch_column(th, 1, "9"), 8);
    assert_int_equal(rc_table_column(th, "L2"), 5);
    assert_string_equal(th->branch_units[1][5], "s");
    assert_string_equal(th->branch_names[0][8], ""); /* padded */
    /* the rows read before the wider branch were re-laid: values in place, NaN past them */
    assert_true(th->v[1 * 9 + 4] == 0.3 && th->v[1 * 9 + 7] == 0.1 && isnan(th->v[1 * 9 + 8]));
    assert_true(th->v[3 * 9 + 5] == 6.2 && th->v[3 * 9 + 8] == 0.8);
    assert_true(th->v[4 * 9 + 4] == 0.4 && th->v[4 * 9 + 7] == 0.2 && isnan(th->v[4 * 9 + 8]));
    assert_int_equal(th->branch_start[1], 2);
    assert_int_equal(th->branch_start[2], 4);
    rc_table_free(th);
    int maxbr = -1;
    assert_int_equal(rc_table_max_branch(p, &maxbr, &e), RC_OK);
    assert_int_equal(maxbr, 3);
    /* a d-file with the error estimate ERR between NTST and the multipliers */
    snprintf(buf, sizeof buf, "# ridecont 0.1 diagnostics file\n"
                              "#   BR PT TY LAB ITERS DS ARCLENGTH NTST ERR re(mu1) im(mu1)\n"
                              "1 1 EP 1 3 0.01 0 20 1.5e-05 0.5 0\n");
    write_text(p, buf, strlen(buf));
    rc_table *td = rc_table_read(p, &e);
    assert_non_null(td);
    assert_int_equal(td->ncol, 11);
    assert_int_equal(rc_table_column(td, "ERR"), 8);
    rc_table_free(td);
    /* per-branch names and units */
    snprintf(buf, sizeof buf, "%s1 1 EP 1 0.2 1 1 0.5\n\n\n# units: - - - - N - - -\n"
                              "#   BR PT TY LAB F L2 STAB MU\n2 1 EP 3 0.4 1 1 1\n", hb);
    write_text(p, buf, strlen(buf));
    rc_table *t = rc_table_read(p, &e);
    assert_non_null(t);
    assert_int_equal(t->nbranch, 2);
    assert_string_equal(t->branch_names[1][4], "F");
    assert_string_equal(t->branch_units[1][4], "N");
    assert_string_equal(t->names[4], "omega");
    assert_int_equal(t->kind, 'b');
    assert_int_equal(t->branch_start[1], 1);
    rc_table_free(t);
}

/* Labels: decimal, positive, within int. */
static void test_parse_label(void **state)
{
    (void)state;
    int v = -7;
    assert_int_equal(rc_io_parse_label("2147483647", &v), 0);
    assert_int_equal(v, 2147483647);
    const char *bad[] = {"2147483648", "99999999999", "0", "-3", "", "4x", " 4", "0x10"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        assert_int_equal(rc_io_parse_label(bad[i], &v), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_branch_and_solutions),
        cmocka_unit_test(test_refuses_non_finite),
        cmocka_unit_test(test_cut_write_removed),
        cmocka_unit_test(test_rows_held_back),
        cmocka_unit_test(test_solution_outputs),
        cmocka_unit_test(test_rows_as_printf),
        cmocka_unit_test(test_format_e_as_printf),
        cmocka_unit_test(test_bad_solution_files),
        cmocka_unit_test(test_sfile_rules),
        cmocka_unit_test(test_sfile_incomplete_tail),
        cmocka_unit_test(test_table_rules),
        cmocka_unit_test(test_parse_label),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
