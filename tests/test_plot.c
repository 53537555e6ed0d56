/* Plotting (rc_plot in io): gnuplot script generation from branch tables and solutions — the
 * stable/unstable split and its continuity, special-point labels, axis labels with units,
 * titles, column selection, quoting, error paths — and rendering with gnuplot (PNG, SVG, PDF)
 * of a real Duffing run. Set RIDECONT_TEST_KEEP=DIR to keep the rendered images. */
#include <sys/stat.h>
#include <unistd.h>

#include "test_util.h"

#include "../demos/duffing/duffing.c"

/* ---- a small table built in memory: 10 rows, stability 1 1 1 0 0 0 0 1 1 1 ---- */
static char *tnames[] = {"BR",     "PT", "TY",     "LAB",    "freq", "zeta",
                         "PERIOD", "L2", "max(a)", "rms(a)", "STAB", "MU"};
static char *tunits[] = {"", "", "", "", "Hz", "", "s", "", "m/s^2", "m/s^2", "", ""};
enum { NC = 12, NR = 10 };
static double tv[NR * NC];
static int tstarts[2] = {0, NR};
static const int tstab[NR] = {1, 1, 1, 0, 0, 0, 0, 1, 1, 1};

static rc_table make_table(void)
{
    for (int r = 0; r < NR; r++) {
        double *row = tv + r * NC;
        row[0] = 1;
        row[1] = r + 1;
        row[2] = RC_PT_NONE;
        row[3] = 0;
        row[4] = 0.5 + 0.37 * r; /* freq */
        row[5] = 0.05;
        row[6] = 1 / row[4];
        row[7] = 1.1 + 0.01 * r * r; /* L2 */
        row[8] = 0.25 + 0.125 * r;   /* max(a) */
        row[9] = 0.1 + 0.05 * r;
        row[10] = tstab[r];
        row[11] = tstab[r] ? 0.8 : 1.3;
    }
    /* EP 1 at the start, LP 2 where it turns unstable, LP 3 where it turns stable, UZ 4 in
     * the middle of the unstable part, an unlabelled BP, EP 5 at the end */
    tv[0 * NC + 2] = RC_PT_EP, tv[0 * NC + 3] = 1;
    tv[3 * NC + 2] = RC_PT_LP, tv[3 * NC + 3] = 2;
    tv[5 * NC + 2] = RC_PT_UZ, tv[5 * NC + 3] = 4;
    tv[6 * NC + 2] = RC_PT_BP, tv[6 * NC + 3] = 0;
    tv[7 * NC + 2] = RC_PT_LP, tv[7 * NC + 3] = 3;
    tv[9 * NC + 2] = RC_PT_EP, tv[9 * NC + 3] = 5;
    rc_table t;
    memset(&t, 0, sizeof t);
    t.ncol = NC;
    t.nrow = NR;
    t.names = tnames;
    t.units = tunits;
    t.v = tv;
    t.branch_start = tstarts;
    t.nbranch = 1;
    snprintf(t.model, sizeof t.model, "bus quarter car");
    return t;
}

/* The same rows as two branches: BR 1 rows 0..3, BR 2 rows 4..9 (v: NR x NC, starts: 3). */
static rc_table make_two_branches(double *v, int *starts)
{
    rc_table t = make_table();
    memcpy(v, tv, sizeof tv);
    for (int r = 4; r < NR; r++)
        v[r * NC] = 2; /* BR */
    t.v = v;
    starts[0] = 0, starts[1] = 4, starts[2] = NR;
    t.branch_start = starts;
    t.nbranch = 2;
    return t;
}

/* Rows of datablock `name` in a script: up to max rows of ncol numbers into v; seg[i] is the
 * segment (blank-line separated) of row i. Returns the row count, -1 when the block is
 * missing. */
static int read_block(const char *script, const char *name, int ncol, double *v, int *seg, int max)
{
    char head[80];
    snprintf(head, sizeof head, "\n%s << EOD\n", name);
    const char *p = strstr(script, head);
    if (!p)
        return -1;
    p += strlen(head);
    int n = 0, s = 0;
    while (*p && strncmp(p, "EOD\n", 4)) {
        if (*p == '\n') {
            s++;
            p++;
            continue;
        }
        for (int k = 0; k < ncol; k++) {
            char *end;
            double x = strtod(p, &end);
            if (n < max)
                v[n * ncol + k] = x;
            p = end;
        }
        if (n < max)
            seg[n] = s;
        n++;
        p = strchr(p, '\n');
        if (!p)
            break;
        p++;
    }
    return n;
}

static int count(const char *hay, const char *needle)
{
    int k = 0;
    for (const char *p = hay; (p = strstr(p, needle)); p += strlen(needle))
        k++;
    return k;
}

/* Names from the input (legend/file name, column names) are quoted in the script's comments:
 * a newline in them cannot start a command, a final backslash cannot swallow the next line. */
static void test_names_cannot_inject(void **state)
{
    (void)state;
    rc_table t = make_table();
    char *names[NC];
    memcpy(names, t.names, sizeof names);
    names[4] = "freq\nsystem 'touch pwned-col'\\";
    t.names = names;
    rc_plot *pl = rc_plot_create();
    assert_int_equal(rc_plot_add_table(pl, &t, "b.x\nsystem 'touch pwned'\n#\\"), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, "plots/x.png"), RC_OK);
    char *s = rc_plot_script(pl);
    assert_non_null(s);
    assert_null(strstr(s, "\nsystem"));
    assert_non_null(strstr(s, "\n# 'b.x system ''touch pwned'' #\\', branch 1: rows 1 to 10; columns "
                              "'freq system ''touch pwned-col''\\' 'max(a)'\n"));
    free(s);
    rc_plot_free(pl);
}

static void test_split_and_labels(void **state)
{
    (void)state;
    rc_table t = make_table();
    rc_plot *pl = rc_plot_create();
    assert_non_null(pl);
    assert_int_equal(rc_plot_add_table(pl, &t, "b.bus"), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, "plots/x.png"), RC_OK);
    char *s = rc_plot_script(pl);
    assert_non_null(s);
    /* defaults: x = column 5 (freq), y = the first monitor max(a); units in brackets */
    assert_non_null(strstr(s, "\nset xlabel 'freq [Hz]'\n"));
    assert_non_null(strstr(s, "\nset ylabel 'max(a) [m/s^2]'\n"));
    assert_non_null(strstr(s, "\nset title 'bus quarter car'\n"));
    assert_non_null(strstr(s, "set terminal pngcairo size 900,600"));
    assert_non_null(strstr(s, "set output 'plots/x.png'"));
    /* stable parts: rows 0..3 (extended to the first unstable row) and 7..9; unstable part:
     * rows 3..7 (extended to the first stable row again): each boundary row appears in both,
     * so the drawn curve has no gap */
    double v[64];
    int seg[32];
    int ns = read_block(s, "$F1_B1_S", 2, v, seg, 32);
    assert_int_equal(ns, 7);
    const int srows[7] = {0, 1, 2, 3, 7, 8, 9}, sseg[7] = {0, 0, 0, 0, 1, 1, 1};
    /* values are written with 12 significant digits */
    for (int i = 0; i < ns; i++) {
        assert_rel(v[2 * i], tv[srows[i] * NC + 4], 1e-11);
        assert_rel(v[2 * i + 1], tv[srows[i] * NC + 8], 1e-11);
        assert_int_equal(seg[i], sseg[i]);
    }
    double u[64];
    int useg[32];
    int nu = read_block(s, "$F1_B1_U", 2, u, useg, 32);
    assert_int_equal(nu, 5);
    for (int i = 0; i < nu; i++) {
        assert_rel(u[2 * i], tv[(3 + i) * NC + 4], 1e-11);
        assert_rel(u[2 * i + 1], tv[(3 + i) * NC + 8], 1e-11);
        assert_int_equal(useg[i], 0);
    }
    /* no gap: the stable part ends where the unstable one starts, and vice versa */
    assert_true(v[2 * 3] == u[0] && v[2 * 3 + 1] == u[1]);
    assert_true(u[2 * 4] == v[2 * 4] && u[2 * 4 + 1] == v[2 * 4 + 1]);
    /* stable solid (dt 1) with the legend entry, unstable dashed (dt 2) */
    assert_non_null(strstr(s, "$F1_B1_S using 1:2 with lines lw 2 lc rgb '#0072B2' dt 1 "
                              "title 'b.bus'"));
    assert_non_null(strstr(s, "$F1_B1_U using 1:2 with lines lw 2 lc rgb '#0072B2' dt 2 "
                              "notitle"));
    assert_non_null(strstr(s, "keyentry with lines lw 2 lc rgb 'black' dt 2 title 'unstable'"));
    /* special points: six rows, "TY LAB" (the unlabelled BP as "BP"), at their x, y */
    double sp[32];
    int spseg[16];
    assert_int_equal(read_block(s, "$F1_B1_P", 2, sp, spseg, 16), 6);
    const int sprow[6] = {0, 3, 5, 6, 7, 9};
    for (int i = 0; i < 6; i++) {
        assert_rel(sp[2 * i], tv[sprow[i] * NC + 4], 1e-11);
        assert_rel(sp[2 * i + 1], tv[sprow[i] * NC + 8], 1e-11);
    }
    const char *labels[6] = {" \"EP 1\"\n", " \"LP 2\"\n", " \"UZ 4\"\n",
                             " \"BP\"\n",   " \"LP 3\"\n", " \"EP 5\"\n"};
    for (int i = 0; i < 6; i++)
        assert_int_equal(count(s, labels[i]), 1);
    assert_null(strstr(s, "\"--"));
    /* dots at the points, texts placed apart from them (in the curve's colour) */
    assert_non_null(strstr(s, "$F1_B1_P using 1:2 with points pt 7"));
    assert_non_null(strstr(s, "$LABELS using 1:2:3:4 with labels left tc rgb variable"));
    assert_int_equal(read_block(s, "$LABELS", 2, sp, spseg, 16), 6);
    assert_non_null(strstr(s, "\nunset output\n"));
    free(s);

    /* columns by name (any case) and number; a column without a unit has no brackets; the
     * title can be set (and is quoted for gnuplot: ' doubled) */
    assert_int_equal(rc_plot_set_x(pl, "period"), RC_OK);
    assert_int_equal(rc_plot_add_y(pl, "L2"), RC_OK);
    assert_int_equal(rc_plot_set_title(pl, "driver's seat"), RC_OK);
    s = rc_plot_script(pl);
    assert_non_null(s);
    assert_non_null(strstr(s, "\nset xlabel 'PERIOD [s]'\n"));
    assert_non_null(strstr(s, "\nset ylabel 'L2'\n"));
    assert_non_null(strstr(s, "\nset title 'driver''s seat'\n"));
    assert_int_equal(read_block(s, "$F1_B1_S", 2, v, seg, 32), 7);
    assert_rel(v[0], tv[6], 1e-11);
    assert_rel(v[1], tv[7], 1e-11);
    free(s);
    /* two y columns (by number 10 = rms(a) and by name): one colour each, legend names them,
     * the y label lists both with the common unit */
    rc_plot_free(pl);
    pl = rc_plot_create();
    assert_int_equal(rc_plot_add_table(pl, &t, "b.bus"), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, "plots/x.svg"), RC_OK);
    assert_int_equal(rc_plot_set_x(pl, "5"), RC_OK);
    assert_int_equal(rc_plot_add_y(pl, "MAX(A)"), RC_OK);
    assert_int_equal(rc_plot_add_y(pl, "10"), RC_OK);
    assert_int_equal(rc_plot_set_size(pl, 640, 480), RC_OK);
    s = rc_plot_script(pl);
    assert_non_null(s);
    assert_non_null(strstr(s, "set terminal svg size 640,480"));
    assert_non_null(strstr(s, "\nset ylabel 'max(a), rms(a) [m/s^2]'\n"));
    assert_non_null(strstr(s, "$F1_B1_S using 1:3 with lines lw 2 lc rgb '#D55E00' dt 1 "
                              "title 'rms(a), b.bus'"));
    assert_non_null(strstr(s, "$F1_B1_P using 1:3 with points"));
    /* 2 curves: 4 texts each (several curves: the end points without text) */
    assert_int_equal(read_block(s, "$LABELS", 2, u, useg, 32), 8);
    assert_int_equal(read_block(s, "$F1_B1_U", 3, u, useg, 32), 5);
    assert_rel(u[2], tv[3 * NC + 9], 1e-11);
    free(s);
    rc_plot_free(pl);
}

/* Two files, one of them with two branches; a table without monitor columns. */
static void test_several_branches(void **state)
{
    (void)state;
    rc_table t = make_table();
    static double tv2[NR * NC];
    int starts[3];
    rc_table t2 = make_two_branches(tv2, starts);
    snprintf(t2.model, sizeof t2.model, "bus quarter car, linear");
    rc_plot *pl = rc_plot_create();
    assert_int_equal(rc_plot_add_table(pl, &t, "a/b.bus"), RC_OK);
    assert_int_equal(rc_plot_add_table(pl, &t2, "b/b.bus"), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, "x.pdf"), RC_OK);
    char *s = rc_plot_script(pl);
    assert_non_null(s);
    assert_non_null(strstr(s, "set terminal pdfcairo size 9in,6in"));
    assert_non_null(strstr(s, "\nset title 'bus quarter car / bus quarter car, linear'\n"));
    /* one colour per file and branch, with legend entries */
    assert_non_null(strstr(s, "lc rgb '#0072B2' dt 1 title 'a/b.bus'"));
    assert_non_null(strstr(s, "lc rgb '#D55E00' dt 1 title 'b/b.bus, branch 1'"));
    assert_non_null(strstr(s, "$F2_B2_S using 1:2 with lines lw 2 lc rgb '#009E73' dt 1 "
                              "title 'b/b.bus, branch 2'"));
    assert_non_null(strstr(s, "$F2_B2_U using 1:2 with lines lw 2 lc rgb '#009E73' dt 2 "
                              "notitle"));
    /* branch 2 of the second file: rows 4..9 */
    double v[64];
    int seg[32];
    assert_int_equal(read_block(s, "$F2_B2_S", 2, v, seg, 32), 3);
    assert_int_equal(read_block(s, "$F2_B2_U", 2, v, seg, 32), 4);
    assert_rel(v[0], tv[4 * NC + 4], 1e-11); /* starts at its own first row, not before */
    assert_int_equal(read_block(s, "$F2_B1_U", 2, v, seg, 32), 1);
    /* several curves: the end points keep their dots but not their text (they pile up at
     * the ends of the x range); the other special points keep both */
    assert_int_equal(count(s, " \"EP "), 0);
    assert_true(count(s, " \"\"\n") >= 4);
    assert_int_equal(count(s, " \"LP 2\"\n"), 2);
    assert_int_equal(read_block(s, "$F1_B1_P", 2, v, seg, 32), 6);
    free(s);
    rc_plot_free(pl);

    /* no monitors: L2 is the default y; an all-stable table draws no dashed part */
    static char *n2[] = {"BR", "PT", "TY", "LAB", "p", "L2", "STAB", "MU"};
    static char *u2[] = {"", "", "", "", "", "", "", ""};
    double v2[3 * 8] = {1,   1,   1, 1,   0.1, 2.0, 1, 0.1, 1,   2,    0, 0,
                        0.2, 2.5, 1, 0.2, 1,   3,   1, 2,   0.3, 2.75, 1, 0.3};
    int st2[2] = {0, 3};
    rc_table t3;
    memset(&t3, 0, sizeof t3);
    t3.ncol = 8;
    t3.nrow = 3;
    t3.names = n2;
    t3.units = u2;
    t3.v = v2;
    t3.branch_start = st2;
    t3.nbranch = 1;
    pl = rc_plot_create();
    assert_int_equal(rc_plot_add_table(pl, &t3, "b.eq"), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, "x.png"), RC_OK);
    s = rc_plot_script(pl);
    assert_non_null(s);
    assert_non_null(strstr(s, "\nset ylabel 'L2'\n"));
    assert_non_null(strstr(s, "\nset xlabel 'p'\n"));
    assert_non_null(strstr(s, "\nset title 'b.eq'\n")); /* no model name: the file name */
    assert_int_equal(read_block(s, "$F1_B1_S", 2, v, seg, 32), 3);
    assert_null(strstr(s, "$F1_B1_U"));
    assert_null(strstr(s, "keyentry"));
    free(s);
    rc_plot_free(pl);
}

static void test_errors(void **state)
{
    (void)state;
    rc_table t = make_table();
    rc_plot *pl = rc_plot_create();
    /* nothing added, no output */
    assert_null(rc_plot_script(pl));
    assert_int_equal(rc_errstatus(pl), RC_ERR_ARG);
    assert_int_equal(rc_plot_add_table(pl, &t, "b.bus"), RC_OK);
    assert_null(rc_plot_script(pl));
    assert_non_null(strstr(rc_errmsg(pl), "no output"));
    /* image types by extension only */
    assert_int_equal(rc_plot_set_output(pl, "plot.jpg"), RC_ERR_ARG);
    assert_non_null(strstr(rc_errmsg(pl), "'.jpg' (use .png, .svg or .pdf)"));
    assert_int_equal(rc_plot_set_output(pl, "dir.png/plot"), RC_ERR_ARG);
    assert_int_equal(rc_plot_format("A.PNG"), RC_PLOT_PNG);
    assert_int_equal(rc_plot_format("a.Svg"), RC_PLOT_SVG);
    assert_int_equal(rc_plot_format("x/a.pdf"), RC_PLOT_PDF);
    assert_int_equal(rc_plot_format("a.eps"), -1);
    assert_int_equal(rc_plot_set_size(pl, 50, 600), RC_ERR_ARG);
    assert_int_equal(rc_plot_set_output(pl, "plot.png"), RC_OK);
    /* unknown columns: by name and by number out of range; the message lists the columns */
    assert_int_equal(rc_plot_add_y(pl, "wrms(seat)"), RC_OK);
    assert_null(rc_plot_script(pl));
    assert_int_equal(rc_errstatus(pl), RC_ERR_NOTFOUND);
    assert_non_null(strstr(rc_errmsg(pl), "b.bus: no column 'wrms(seat)' (columns: BR PT TY"));
    rc_plot_free(pl);
    pl = rc_plot_create();
    assert_int_equal(rc_plot_add_table(pl, &t, "b.bus"), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, "plot.png"), RC_OK);
    assert_int_equal(rc_plot_set_x(pl, "13"), RC_OK);
    assert_null(rc_plot_script(pl));
    assert_non_null(strstr(rc_errmsg(pl), "no column '13'"));
    assert_int_equal(rc_plot_add_y(pl, ""), RC_ERR_ARG);
    /* files */
    assert_int_equal(rc_plot_add_branch_file(pl, "/nonexistent/b.x"), RC_ERR_IO);
    assert_non_null(strstr(rc_errmsg(pl), "cannot open /nonexistent/b.x"));
    assert_int_equal(rc_plot_add_solution(pl, "/nonexistent/s.x", 1), RC_ERR_ARG);
    assert_non_null(strstr(rc_errmsg(pl), "cannot be mixed"));
    rc_plot_free(pl);
    pl = rc_plot_create();
    assert_int_equal(rc_plot_add_solution(pl, "/nonexistent/s.x", 1), RC_ERR_IO);
    rc_plot_free(pl);
    rc_plot_free(NULL);
}

/* ---- a real run: the Duffing branch with units, written by rc_output ---- */
typedef struct writer {
    rc_cont *c;
    rc_system *sys;
    rc_output *out;
    const char *dir, *name;
    int mode;
} writer;

static int write_cb(const rc_point *p, void *ctx)
{
    writer *w = ctx;
    rc_error e;
    if (!w->out)
        w->out = rc_output_open(w->dir, w->name, w->sys, w->c, w->mode, &e);
    if (!w->out) {
        print_error("rc_output_open: %s\n", e.msg);
        return 1;
    }
    return rc_output_point(w->out, p) ? 1 : 0;
}

static char dir[4096];

static int copy_file(const char *from, const char *to)
{
    FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
    char buf[65536];
    size_t n;
    int bad = !a || !b;
    while (!bad && (n = fread(buf, 1, sizeof buf, a)) > 0)
        bad = fwrite(buf, 1, n, b) != n;
    if (a)
        fclose(a);
    if (b)
        bad |= fclose(b) != 0;
    return bad ? -1 : 0;
}

static int set_all(rc_cont *c, const char *const *kv)
{
    for (const char *const *k = kv; *k; k++) {
        char key[64];
        const char *eq = strchr(*k, '=');
        snprintf(key, sizeof key, "%.*s", (int)(eq - *k), *k);
        if (rc_cont_set(c, key, eq + 1))
            return -1;
    }
    return 0;
}

static int setup_run(void **state)
{
    (void)state;
    const char *keep = getenv("RIDECONT_TEST_KEEP");
    if (keep && *keep) {
        snprintf(dir, sizeof dir, "%s", keep);
        mkdir(dir, 0755);
    } else {
        test_tmp_template(dir, sizeof dir, "ridecont-test-plot");
        if (!mkdtemp(dir))
            return -1;
    }
    rc_system *sys = ridecont_system();
    rc_system_set_par_unit(sys, OMEGA, "rad/s");
    rc_system_set_output_unit(sys, 0, "m");
    rc_system_set_time_unit(sys, "s");
    rc_cont *c = rc_cont_create(sys);
    const char *const kv[] = {"parameter=omega", "STOP=0.2,3", "UZR=1.5", "NTST=40",
                              "NCOL=4",          "DSMAX=0.02", NULL};
    if (set_all(c, kv))
        return -1;
    writer w = {c, sys, NULL, dir, "duffing", RC_OUTPUT_REPLACE};
    rc_cont_set_callback(c, write_cb, &w);
    int st = rc_cont_run(c);
    rc_output_close(w.out);
    rc_cont_free(c);
    /* the same files as "two", with a second branch appended: from the upper orbit at
     * omega = 1.5 (label 2) continued in F, so that branch's column 5 is F and omega is column
     * 8 (a restart at a fold, label 5, is a fold in F too: that branch only turns back) */
    char a[4200], b[4200];
    const char *kinds = "bsd";
    for (int k = 0; k < 3 && st == RC_DONE; k++) {
        snprintf(a, sizeof a, "%s/%c.duffing", dir, kinds[k]);
        snprintf(b, sizeof b, "%s/%c.two", dir, kinds[k]);
        if (copy_file(a, b))
            st = -1;
    }
    rc_sol *sol = NULL;
    int type = 0, br = 0;
    rc_error e;
    snprintf(a, sizeof a, "%s/s.two", dir);
    if (st == RC_DONE && rc_io_read_solution(a, 2, &sol, NULL, &type, &br, sys, &e))
        st = -1;
    if (st == RC_DONE) {
        rc_cont *c2 = rc_cont_create(sys);
        const char *const kv2[] = {"parameter=F", "STOP=0.1,0.8", "UZR=0.6", NULL};
        writer w2 = {c2, sys, NULL, dir, "two", RC_OUTPUT_APPEND};
        if (set_all(c2, kv2) || rc_cont_set_restart(c2, sol, type))
            st = -1;
        rc_cont_set_callback(c2, write_cb, &w2);
        if (st == RC_DONE)
            st = rc_cont_run(c2);
        rc_output_close(w2.out);
        rc_cont_free(c2);
    }
    rc_sol_free(sol);
    rc_system_free(sys);
    return st == RC_DONE ? 0 : -1;
}

static int teardown_run(void **state)
{
    (void)state;
    const char *keep = getenv("RIDECONT_TEST_KEEP");
    if (keep && *keep)
        return 0;
    const char *files[] = {"b.duffing",  "s.duffing",  "d.duffing",  "b.two",     "s.two",  "d.two",
                           "branch.png", "branch.svg", "branch.pdf", "orbit.png", "bad.png"};
    char p[4200];
    for (size_t i = 0; i < sizeof files / sizeof *files; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, files[i]);
        unlink(p);
    }
    rmdir(dir);
    return 0;
}

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) ? -1 : (long)st.st_size;
}

/* PNG signature and the IHDR width and height. */
static void check_png(const char *path, int w, int h)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    unsigned char b[24];
    assert_int_equal(fread(b, 1, 24, f), 24);
    fclose(f);
    const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    assert_memory_equal(b, sig, 8);
    assert_memory_equal(b + 12, "IHDR", 4);
    int pw = (b[16] << 24) | (b[17] << 16) | (b[18] << 8) | b[19];
    int ph = (b[20] << 24) | (b[21] << 16) | (b[22] << 8) | b[23];
    assert_int_equal(pw, w);
    assert_int_equal(ph, h);
}

static void test_duffing_branch_render(void **state)
{
    (void)state;
    char bpath[4200], png[4200], svg[4200], pdf[4200];
    snprintf(bpath, sizeof bpath, "%s/b.duffing", dir);
    snprintf(png, sizeof png, "%s/branch.png", dir);
    snprintf(svg, sizeof svg, "%s/branch.svg", dir);
    snprintf(pdf, sizeof pdf, "%s/branch.pdf", dir);
    rc_plot *pl = rc_plot_create();
    assert_int_equal(rc_plot_add_branch_file(pl, bpath), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, png), RC_OK);
    char *s = rc_plot_script(pl);
    assert_non_null(s);
    /* the file's units and model name */
    assert_non_null(strstr(s, "\nset xlabel 'omega [rad/s]'\n"));
    assert_non_null(strstr(s, "\nset ylabel 'max(x) [m]'\n"));
    assert_non_null(strstr(s, "\nset title 'forced Duffing oscillator'\n"));
    /* two folds, three UZ at omega = 1.5, the two end points: each in the special points'
     * block and in the placed texts */
    assert_int_equal(count(s, " \"LP "), 4);
    assert_int_equal(count(s, " \"UZ "), 6);
    assert_int_equal(count(s, " \"EP "), 4);
    /* one unstable part (between the folds), two stable ones; the unstable part runs from
     * the upper fold (x = 2.21193532, max(x) = 2.31598) to the lower fold (1.43867015,
     * 0.699672), both of which are drawn in both parts */
    double v[2 * 2000], u[2 * 600];
    int seg[2000], useg[600];
    int ns = read_block(s, "$F1_B1_S", 2, v, seg, 2000);
    int nu = read_block(s, "$F1_B1_U", 2, u, useg, 600);
    assert_true(ns > 100 && nu > 20);
    assert_int_equal(seg[ns - 1], 1);
    assert_int_equal(useg[nu - 1], 0);
    assert_rel(u[0], 2.2119353170141, 1e-9);
    assert_rel(u[1], 2.3159797, 1e-6);
    assert_rel(u[2 * (nu - 1)], 1.4386701455141, 1e-9);
    assert_rel(u[2 * (nu - 1) + 1], 0.69967190, 1e-6);
    int last_upper = 0;
    while (seg[last_upper + 1] == 0)
        last_upper++;
    assert_true(v[2 * last_upper] == u[0] && v[2 * last_upper + 1] == u[1]);
    assert_true(v[2 * (last_upper + 1)] == u[2 * (nu - 1)]);
    free(s);
    /* render: PNG signature, 900 x 600, a plausible size for a line plot */
    assert_int_equal(rc_plot_render(pl), RC_OK);
    check_png(png, 900, 600);
    long n = file_size(png);
    assert_true(n > 15000 && n < 1000000);
    /* SVG and PDF */
    assert_int_equal(rc_plot_set_output(pl, svg), RC_OK);
    assert_int_equal(rc_plot_render(pl), RC_OK);
    FILE *f = fopen(svg, "r");
    char head[512] = "";
    assert_non_null(f);
    assert_true(fread(head, 1, sizeof head - 1, f) > 100);
    fclose(f);
    assert_non_null(strstr(head, "<svg"));
    assert_int_equal(rc_plot_set_output(pl, pdf), RC_OK);
    assert_int_equal(rc_plot_render(pl), RC_OK);
    f = fopen(pdf, "rb");
    assert_non_null(f);
    assert_int_equal(fread(head, 1, 5, f), 5);
    fclose(f);
    assert_memory_equal(head, "%PDF-", 5);
    rc_plot_free(pl);
}

static void test_duffing_solution(void **state)
{
    (void)state;
    char spath[4200], png[4200];
    snprintf(spath, sizeof spath, "%s/s.duffing", dir);
    snprintf(png, sizeof png, "%s/orbit.png", dir);
    rc_plot *pl = rc_plot_create();
    /* label 4 is the unstable orbit at omega = 1.5 (labels 1 EP, 2 UZ, 3 LP, 4 UZ, ...) */
    assert_int_equal(rc_plot_add_solution(pl, spath, 4), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, png), RC_OK);
    char *s = rc_plot_script(pl);
    assert_non_null(s);
    assert_non_null(strstr(s, "\nset xlabel 't [s]'\n"));
    assert_non_null(strstr(s, "\nset ylabel 'x [m]'\n"));
    assert_non_null(strstr(
        s, "\nset title 'forced Duffing oscillator: label 4 (UZ, omega = 1.5, unstable)'\n"));
    /* t = tau * period over one period 2 pi / 1.5 (161 rows: NTST 40 x NCOL 4 + 1), y = the
     * output x, whose extremes are the branch's max(x) = 1.02665 at this point (1e-4: the
     * rows are the polynomial nodes, not the refined maximum) */
    double v[2 * 200];
    int seg[200];
    int n = read_block(s, "$S1", 2, v, seg, 200);
    assert_int_equal(n, 161);
    assert_true(v[0] == 0);
    assert_rel(v[2 * 160], 2 * M_PI / 1.5, 1e-11);
    double mx = -INFINITY;
    for (int i = 0; i < n; i++) {
        mx = fmax(mx, v[2 * i + 1]);
        if (i)
            assert_true(v[2 * i] > v[2 * (i - 1)]);
    }
    assert_rel(mx, 1.0266475, 1e-4);
    free(s);
    assert_int_equal(rc_plot_render(pl), RC_OK);
    check_png(png, 900, 600);
    assert_true(file_size(png) > 10000);
    /* a phase portrait: x against the state v (no unit known for states) */
    assert_int_equal(rc_plot_set_x(pl, "x"), RC_OK);
    assert_int_equal(rc_plot_add_y(pl, "v"), RC_OK);
    s = rc_plot_script(pl);
    assert_non_null(s);
    assert_non_null(strstr(s, "\nset xlabel 'x [m]'\n"));
    assert_non_null(strstr(s, "\nset ylabel 'v'\n"));
    free(s);
    /* unknown names, missing labels, branch files as solutions */
    assert_int_equal(rc_plot_add_y(pl, "nope"), RC_OK);
    assert_null(rc_plot_script(pl));
    assert_non_null(strstr(rc_errmsg(pl), "no output or state 'nope' (outputs: t x; states: x v)"));
    assert_int_equal(rc_plot_add_solution(pl, spath, 99), RC_ERR_NOTFOUND);
    assert_non_null(strstr(rc_errmsg(pl), "no label 99 (labels: 1 2 3 4 5 6 7)"));
    char bpath[4200];
    snprintf(bpath, sizeof bpath, "%s/b.duffing", dir);
    assert_int_equal(rc_plot_add_solution(pl, bpath, 1), RC_ERR_CONFIG);
    assert_non_null(strstr(rc_errmsg(pl), "b.duffing:1: expected a '#@ label=' line (is it a "
                                          "ridecont s-file?)"));
    rc_plot_free(pl);
    /* two labels overlaid: the upper and lower stable orbits */
    pl = rc_plot_create();
    assert_int_equal(rc_plot_add_solution(pl, spath, 2), RC_OK);
    assert_int_equal(rc_plot_add_solution(pl, spath, 6), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, png), RC_OK);
    s = rc_plot_script(pl);
    assert_non_null(s);
    assert_non_null(strstr(s, "title 'x, label 2'"));
    assert_non_null(strstr(s, "title 'x, label 6'"));
    assert_non_null(strstr(s, "\nset title 'forced Duffing oscillator, omega = 1.5: labels 2 "
                              "(UZ, stable), 6 (UZ, stable)'\n"));
    free(s);
    rc_plot_free(pl);
}

/* An appended branch continued in another parameter: columns are found by name in each
 * branch's own header, so x = omega is omega on both branches. */
static void test_appended_branch(void **state)
{
    (void)state;
    char bpath[4200];
    snprintf(bpath, sizeof bpath, "%s/b.two", dir);
    rc_plot *pl = rc_plot_create();
    assert_int_equal(rc_plot_add_branch_file(pl, bpath), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, "two.png"), RC_OK);
    char *s = rc_plot_script(pl);
    assert_non_null(s);
    assert_non_null(strstr(s, "\nset xlabel 'omega [rad/s]'\n"));
    /* legend entries: the file name without its directory (one file: unambiguous) */
    assert_non_null(strstr(s, "title 'b.two, branch 1'"));
    assert_non_null(strstr(s, "title 'b.two, branch 2'"));
    /* branch 2 runs at omega = 1.5 (its column 8) while F (its column 5) goes from 0.5 to
     * 0.8: every x of its datablocks is omega */
    static double v[2 * 4000];
    static int seg[4000];
    int nb = 0;
    /* the upper orbit stays stable: its stable part holds every point */
    int n2 = read_block(s, "$F1_B2_S", 2, v, seg, 4000);
    assert_true(n2 > 0);
    for (int i = 0; i < n2; i++)
        assert_rel(v[2 * i], 1.5, 1e-12);
    nb += n2;
    assert_true(nb >= 8);
    free(s);
    /* by name again: x = F is 0.5 all along branch 1 (continued in omega at F = 0.5) */
    assert_int_equal(rc_plot_set_x(pl, "f"), RC_OK);
    s = rc_plot_script(pl);
    assert_non_null(s);
    int n = read_block(s, "$F1_B1_S", 2, v, seg, 4000);
    assert_true(n > 100);
    for (int i = 0; i < n; i++)
        assert_rel(v[2 * i], 0.5, 1e-12);
    free(s);
    rc_plot_free(pl);
    /* a solution on the appended branch: its title names that branch's parameter, F */
    char spath[4200];
    snprintf(spath, sizeof spath, "%s/s.two", dir);
    int labels[64], types[64], uz = -1;
    rc_error e;
    int nl = rc_io_list_labels(spath, labels, types, 64, &e);
    for (int i = 0; i < nl; i++)
        if (types[i] == RC_PT_UZ && labels[i] > 7)
            uz = labels[i];
    assert_true(uz > 7);
    pl = rc_plot_create();
    assert_int_equal(rc_plot_add_solution(pl, spath, uz), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, "two.png"), RC_OK);
    s = rc_plot_script(pl);
    assert_non_null(s);
    char want[128];
    snprintf(want, sizeof want, ": label %d (UZ, F = 0.6, stable)'\n", uz);
    assert_non_null(strstr(s, want));
    free(s);
    rc_plot_free(pl);
}

/* gnuplot's failures come back as one line; a missing gnuplot is named. */
static void test_gnuplot_errors(void **state)
{
    (void)state;
    rc_error e;
    rc_error_clear(&e);
    assert_int_equal(rc_gnuplot_run("/nonexistent/gnuplot", "plot x\n", &e), RC_ERR_IO);
    assert_non_null(strstr(e.msg, "/nonexistent/gnuplot: not found"));
    char png[4200];
    snprintf(png, sizeof png, "%s/bad.png", dir);
    char script[4400];
    snprintf(script, sizeof script,
             "set terminal pngcairo\nset output '%s'\nset xrange [0:1]\nplot $nosuchblock "
             "using 1:2 with lines\n",
             png);
    rc_error_clear(&e);
    assert_int_equal(rc_gnuplot_run(NULL, script, &e), RC_ERR_IO);
    assert_string_equal(e.msg,
                        "gnuplot failed (exit 1): script line 4: no datablock named $nosuchblock");
    assert_null(strchr(e.msg, '\n'));
    /* a working script */
    snprintf(script, sizeof script,
             "set terminal pngcairo size 200,100\nset output '%s'\n"
             "plot x\nunset output\n",
             png);
    rc_error_clear(&e);
    assert_int_equal(rc_gnuplot_run(NULL, script, &e), RC_OK);
    check_png(png, 200, 100);
    /* the plot handle reports a missing gnuplot and leaves no stale image behind */
    rc_table t = make_table();
    rc_plot *pl = rc_plot_create();
    assert_int_equal(rc_plot_add_table(pl, &t, "b.bus"), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, png), RC_OK);
    assert_int_equal(rc_plot_set_gnuplot(pl, "/nonexistent/gnuplot"), RC_OK);
    assert_int_equal(rc_plot_render(pl), RC_ERR_IO);
    assert_non_null(strstr(rc_errmsg(pl), "not found"));
    assert_int_equal(file_size(png), -1);
    rc_plot_free(pl);
}

/* Axis options on the in-memory table: ranges and log scales as gnuplot settings, dB values
 * of the rows and the special points, reference lines, a legend name, one branch by BR. */
static void test_axis_options(void **state)
{
    (void)state;
    rc_table t = make_table();
    static double tv2[NR * NC];
    int starts[3];
    rc_table t2 = make_two_branches(tv2, starts);
    rc_plot *pl = rc_plot_create();
    assert_int_equal(rc_plot_add_table(pl, &t, "a/b.bus"), RC_OK);
    assert_int_equal(rc_plot_set_legend(pl, "soft damper"), RC_OK);
    assert_int_equal(rc_plot_add_table(pl, &t2, "b/b.bus"), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, "x.png"), RC_OK);
    assert_int_equal(rc_plot_add_y(pl, "max(a)"), RC_OK);
    assert_int_equal(rc_plot_set_range(pl, 'x', 0.75, 3.25), RC_OK);
    assert_int_equal(rc_plot_set_log(pl, 'x', 1), RC_OK);
    assert_int_equal(rc_plot_set_db(pl, 0.315), RC_OK);
    assert_int_equal(rc_plot_add_ref(pl, 6.02, "twice"), RC_OK);
    assert_int_equal(rc_plot_set_branch(pl, 2), RC_OK);
    char *s = rc_plot_script(pl);
    assert_non_null(s);
    static const char *const has[] = {
        "\nset xrange [0.75:3.25]\n", "\nset logscale x\n",
        "\nset ylabel 'max(a) [dB re 0.315 m/s^2]'\n",
        "\nset arrow from graph 0, first 6.02 to graph 1, first 6.02 ",
        "\nset label 'twice' at graph 0.01, first 6.02 "};
    for (size_t i = 0; i < sizeof has / sizeof has[0]; i++)
        assert_non_null(strstr(s, has[i]));
    /* no log y; only BR 2 (the second file's rows 4..9): no block of BR 1, none of file 1 */
    static const char *const hasnt[] = {"logscale y", "$F1_B1", "$F2_B1"};
    for (size_t i = 0; i < sizeof hasnt / sizeof hasnt[0]; i++)
        assert_null(strstr(s, hasnt[i]));
    double v[64];
    int seg[32];
    int n = read_block(s, "$F2_B2_S", 2, v, seg, 32);
    assert_int_equal(n, 3);
    assert_rel(v[1], 20 * log10(tv[7 * NC + 8] / 0.315), 1e-11); /* row 7: the LP 3 */
    assert_int_equal(read_block(s, "$F2_B2_P", 2, v, seg, 32), 4);
    assert_rel(v[1], 20 * log10(tv[5 * NC + 8] / 0.315), 1e-11); /* UZ 4 */
    free(s);
    /* the legend name; no branch selection: BR 1 of the first file drawn under that name */
    assert_int_equal(rc_plot_set_branch(pl, 0), RC_OK);
    s = rc_plot_script(pl);
    assert_non_null(s);
    assert_non_null(strstr(s, "title 'soft damper'"));
    assert_null(strstr(s, "title 'a/b.bus'"));
    free(s);
    /* errors: bad arguments at once, impossible combinations when the script is made */
    assert_int_equal(rc_plot_set_range(pl, 'y', 2, 2), RC_ERR_ARG);
    assert_int_equal(rc_plot_set_range(pl, 'z', 0, 1), RC_ERR_ARG);
    assert_int_equal(rc_plot_set_range(pl, 'x', NAN, 1), RC_ERR_ARG);
    assert_int_equal(rc_plot_set_db(pl, 0), RC_ERR_ARG);
    assert_int_equal(rc_plot_add_ref(pl, INFINITY, NULL), RC_ERR_ARG);
    assert_int_equal(rc_plot_set_branch(pl, 3), RC_OK);
    assert_null(rc_plot_script(pl));
    assert_non_null(strstr(rc_errmsg(pl), "no branch 3 (BR)"));
    assert_int_equal(rc_plot_set_branch(pl, 0), RC_OK);
    assert_int_equal(rc_plot_set_log(pl, 'y', 1), RC_OK);
    assert_int_equal(rc_plot_add_ref(pl, -1, NULL), RC_OK); /* -1 dB: below 0 on a log axis */
    assert_null(rc_plot_script(pl));
    assert_non_null(strstr(rc_errmsg(pl), "reference line at -1 on a log y axis"));
    rc_plot_free(pl);
    pl = rc_plot_create();
    assert_int_equal(rc_plot_set_legend(pl, "x"), RC_ERR_ARG); /* no source yet */
    rc_plot_free(pl);
}

/* Special points crowded together (a wheel-hop resonance: folds and torus points within
 * 0.05 Hz and a tenth of the y range) get texts that do not overlap: any two placed texts
 * are a line height apart vertically or a text width apart horizontally. */
static void test_labels_apart(void **state)
{
    (void)state;
    rc_table t = make_table();
    for (int r = 2; r < 8; r++) {
        tv[r * NC + 2] = r % 2 ? RC_PT_LP : RC_PT_TR;
        tv[r * NC + 3] = r;
        tv[r * NC + 4] = 2.0 + 0.01 * r; /* freq */
        tv[r * NC + 8] = 0.8 + 0.02 * r; /* max(a) */
    }
    rc_plot *pl = rc_plot_create();
    assert_int_equal(rc_plot_add_table(pl, &t, "b.bus"), RC_OK);
    assert_int_equal(rc_plot_set_output(pl, "x.png"), RC_OK);
    char *s = rc_plot_script(pl);
    assert_non_null(s);
    double v[2 * 16];
    int seg[16];
    int n = read_block(s, "$LABELS", 2, v, seg, 16);
    assert_int_equal(n, 8); /* EP 1, six crowded points, EP 5 */
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (int r = 0; r < NR; r++) {
        xlo = fmin(xlo, tv[r * NC + 4]), xhi = fmax(xhi, tv[r * NC + 4]);
        ylo = fmin(ylo, tv[r * NC + 8]), yhi = fmax(yhi, tv[r * NC + 8]);
    }
    double lh = (yhi - ylo) * 16.0 / (0.8 * 600), w = (xhi - xlo) * 4 * 7.0 / (0.85 * 900);
    for (int i = 0; i < n; i++)
        for (int k = 0; k < i; k++) {
            int apart = fabs(v[2 * i + 1] - v[2 * k + 1]) >= 0.99 * lh ||
                        fabs(v[2 * i] - v[2 * k]) >= 0.99 * w;
            if (!apart)
                fail_msg("texts %d and %d overlap: (%g, %g) and (%g, %g)", k, i, v[2 * k],
                         v[2 * k + 1], v[2 * i], v[2 * i + 1]);
        }
    /* moved texts are tied to their points by leader lines */
    assert_non_null(strstr(s, "$LEADERS using 1:2 with lines"));
    free(s);
    rc_plot_free(pl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_split_and_labels), cmocka_unit_test(test_several_branches),
        cmocka_unit_test(test_errors),           cmocka_unit_test(test_duffing_branch_render),
        cmocka_unit_test(test_duffing_solution), cmocka_unit_test(test_appended_branch),
        cmocka_unit_test(test_gnuplot_errors),   cmocka_unit_test(test_names_cannot_inject),
        cmocka_unit_test(test_axis_options),     cmocka_unit_test(test_labels_apart),
    };
    return cmocka_run_group_tests(tests, setup_run, teardown_run);
}
