/* Shared helpers for the cmocka tests: relative comparisons with stated tolerances and a
 * recorder that keeps every point of a continuation run. */
#ifndef RC_TEST_UTIL_H
#define RC_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ridecont.h"

/* |a - b| <= tol * max(|b|, floor): fails with both values and the tolerance. */
#define assert_rel(a, b, tol) assert_rel_((a), (b), (tol), 1e-300, #a, __FILE__, __LINE__)
#define assert_rel_floor(a, b, tol, floor)                                                     \
    assert_rel_((a), (b), (tol), (floor), #a, __FILE__, __LINE__)

static inline void assert_rel_(double a, double b, double tol, double floor_, const char *what,
                               const char *file, int line)
{
    double scale = fmax(fabs(b), floor_);
    double err = fabs(a - b) / scale;
    if (!(err <= tol)) {
        print_error("%s = %.15g, expected %.15g: relative error %.3g > tolerance %.3g\n", what,
                    a, b, err, tol);
        _fail(file, line);
    }
}

/* Every point of a run. */
typedef struct rec_point {
    int type, label, stable, pt, ntst;
    double par[16], period, l2, mu, err;
    double arclength; /* along the branch from its first point */
    double mr[16], mi[16];
    int nmult;
    double mon[32];
    int nmon;
    rc_sol *sol, *tan; /* kept with keep_sols: the solution and the branch direction */
    char reason[200];  /* the point's note (truncated) */
    int inaccurate;    /* rc_point.inaccurate */
} rec_point;

typedef struct recorder {
    rec_point *p;
    int n, cap;
    int keep_sols;
} recorder;

static inline int rec_cb(const rc_point *p, void *ctx)
{
    recorder *r = ctx;
    if (r->n == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 256;
        r->p = realloc(r->p, sizeof *r->p * (size_t)r->cap);
    }
    rec_point *q = &r->p[r->n++];
    memset(q, 0, sizeof *q);
    q->type = p->type;
    q->label = p->label;
    q->stable = p->stable;
    q->pt = p->pt;
    q->ntst = p->ntst;
    q->err = p->err;
    q->inaccurate = p->inaccurate;
    for (int i = 0; i < p->npar && i < 16; i++)
        q->par[i] = p->par[i];
    q->period = p->period;
    q->arclength = p->arclength;
    q->l2 = p->l2;
    q->mu = p->mu;
    q->nmult = p->nmult < 16 ? p->nmult : 16;
    for (int i = 0; i < q->nmult; i++) {
        q->mr[i] = p->mult_re[i];
        q->mi[i] = p->mult_im[i];
    }
    q->nmon = p->nmon < 32 ? p->nmon : 32;
    for (int i = 0; i < q->nmon; i++)
        q->mon[i] = p->mon[i];
    snprintf(q->reason, sizeof q->reason, "%s", p->reason ? p->reason : "");
    if (r->keep_sols == 2 || (r->keep_sols && p->label > 0)) {
        q->sol = rc_sol_copy(p->sol);
        q->tan = rc_sol_copy(p->tangent);
    }
    return 0;
}

static inline void rec_free(recorder *r)
{
    for (int i = 0; i < r->n; i++) {
        rc_sol_free(r->p[i].sol);
        rc_sol_free(r->p[i].tan);
    }
    free(r->p);
    memset(r, 0, sizeof *r);
}

static inline int rec_count(const recorder *r, int type)
{
    int k = 0;
    for (int i = 0; i < r->n; i++)
        k += r->p[i].type == type;
    return k;
}

/* i-th point of a type (0-based), or NULL. */
static inline rec_point *rec_find(recorder *r, int type, int i)
{
    for (int k = 0; k < r->n; k++)
        if (r->p[k].type == type && i-- == 0)
            return &r->p[k];
    return NULL;
}

/* Sets run keys from "KEY=VALUE" strings; NULL-terminated. */
static inline void set_keys(rc_cont *c, const char *const *kv)
{
    for (; *kv; kv++) {
        char key[64];
        const char *eq = strchr(*kv, '=');
        snprintf(key, sizeof key, "%.*s", (int)(eq - *kv), *kv);
        int st = rc_cont_set(c, key, eq + 1);
        if (st)
            print_error("rc_cont_set(%s): %s\n", *kv, rc_errmsg(c));
        assert_int_equal(st, RC_OK);
    }
}

/* Runs c into r and frees it; the final status, the handle's message in errbuf. */
static inline int run_and_free(rc_cont *c, recorder *r, char *errbuf, size_t errlen)
{
    rc_cont_set_callback(c, rec_cb, r);
    int st = rc_cont_run(c);
    if (errbuf)
        snprintf(errbuf, errlen, "%s", rc_errmsg(c));
    rc_cont_free(c);
    return st;
}

/* Runs a whole branch and returns the final status. */
static inline int run_branch(const rc_system *sys, const char *const *kv, recorder *r,
                             char *errbuf, size_t errlen)
{
    rc_cont *c = rc_cont_create(sys);
    assert_non_null(c);
    set_keys(c, kv);
    return run_and_free(c, r, errbuf, errlen);
}

/* Continues from `from` (a labelled point with its direction) with the run keys kv. */
static inline int run_restart(const rc_system *sys, const rec_point *from,
                              const char *const *kv, recorder *r, char *errbuf, size_t errlen)
{
    rc_cont *c = rc_cont_create(sys);
    set_keys(c, kv);
    assert_int_equal(rc_cont_set_restart(c, from->sol, from->type), RC_OK);
    if (from->tan)
        assert_int_equal(rc_cont_set_restart_direction(c, from->tan), RC_OK);
    rc_cont_set_callback(c, rec_cb, r);
    int st = rc_cont_run(c);
    if (st != RC_DONE)
        print_message("%s\n", rc_errmsg(c));
    if (errbuf)
        snprintf(errbuf, errlen, "%s", rc_errmsg(c));
    rc_cont_free(c);
    return st;
}

/* Runs the one-parameter branch kv of sys into r (labelled points kept) and returns its first
 * point of `type`. */
static inline rec_point *first_of(const rc_system *sys, const char *const *kv, int type,
                                  recorder *r)
{
    r->keep_sols = 1;
    assert_int_equal(run_branch(sys, kv, r, NULL, 0), RC_DONE);
    rec_point *p = rec_find(r, type, 0);
    assert_non_null(p);
    return p;
}

/* Path of a reference data file of tests/data/reference (see its README.md for provenance),
 * found from the source tree the test was built from, so the test runs from any directory. */
static inline const char *ref_path(const char *name, char *buf, size_t len)
{
    snprintf(buf, len, "%s/../tests/data/reference/%s", RIDECONT_SRCDIR, name);
    return buf;
}

/* A model from a constants file (text NULL) or from text named path, nonlinear or linearized
 * (linear); fails the test with the reader's message. The caller frees both. */
static inline rc_model *tu_load_model(const char *path, const char *text, int linear,
                                      rc_conf **confp)
{
    rc_error err;
    rc_error_clear(&err);
    rc_conf *conf = text ? rc_conf_read_string(text, path, &err) : rc_conf_read(path, &err);
    if (!conf)
        print_error("%s\n", err.msg);
    assert_non_null(conf);
    rc_model_options opt = {.incdir = "", .linear = linear};
    rc_model *m = rc_model_load(conf, &opt, NULL, &err);
    if (!m)
        print_error("%s\n", err.msg);
    assert_non_null(m);
    *confp = conf;
    return m;
}

/* Runs a branch from a restart point (its solution, type and, when not NULL, its direction)
 * into r; the final status, the handle's message in errbuf. */
static inline int run_from_restart(const rc_system *sys, const char *const *kv, const rc_sol *sol,
                              int type, const rc_sol *tan, recorder *r, char *errbuf,
                              size_t errlen)
{
    rc_cont *c = rc_cont_create(sys);
    assert_non_null(c);
    set_keys(c, kv);
    assert_int_equal(rc_cont_set_restart(c, sol, type), RC_OK);
    if (tan)
        assert_int_equal(rc_cont_set_restart_direction(c, tan), RC_OK);
    return run_and_free(c, r, errbuf, errlen);
}

/* ---- runs written to files DIR/{b,s,d}.t ---- */
typedef struct file_writer {
    rc_output *out;
    rc_cont *c;
    const rc_system *sys;
    const char *dir;
    int mode, n;
    rc_error err;
} file_writer;

static inline int file_writer_cb(const rc_point *p, void *ctx)
{
    file_writer *w = ctx;
    if (!w->out && !(w->out = rc_output_open(w->dir, "t", w->sys, w->c, w->mode, &w->err)))
        return 1;
    w->n++;
    return rc_output_point(w->out, p) ? 1 : 0;
}

/* Runs kv (from `restart` of type rtype when not NULL) into DIR/{b,s,d}.t with the output
 * mode (RC_OUTPUT_*); the final status, the number of points written in *npoints. */
static inline int run_into_files(const char *dir, const rc_system *sys, const char *const *kv,
                                 int mode, const rc_sol *restart, int rtype, int *npoints)
{
    rc_cont *c = rc_cont_create(sys);
    set_keys(c, kv);
    if (restart)
        assert_int_equal(rc_cont_set_restart(c, restart, rtype), RC_OK);
    file_writer w = {NULL, c, sys, dir, mode, 0, {0}};
    rc_cont_set_callback(c, file_writer_cb, &w);
    int st = rc_cont_run(c);
    rc_output_close(w.out);
    rc_cont_free(c);
    if (npoints)
        *npoints = w.n;
    return st;
}

/* A template NAME-XXXXXX for mkdtemp or mkstemp in $TMPDIR (/tmp when unset or empty), into
 * buf of len bytes. */
static inline void test_tmp_template(char *buf, size_t len, const char *name)
{
    const char *t = getenv("TMPDIR");
    snprintf(buf, len, "%s/%s-XXXXXX", t && *t ? t : "/tmp", name);
}

/* A fresh directory $TMPDIR/ridecont-test-TAG-XXXXXX in dir, and its removal. Returns 0, or -1
 * when it cannot be made. */
static inline int test_dir_make(char *dir, size_t len, const char *tag)
{
    char name[64];
    snprintf(name, sizeof name, "ridecont-test-%s", tag);
    test_tmp_template(dir, len, name);
    return mkdtemp(dir) ? 0 : -1;
}
static inline int test_dir_remove(const char *dir)
{
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd);
}

/* The discretization error of orbit a against b, the same orbit of a forced system on a much
 * finer mesh: the largest state difference over 4000 equally spaced tau, relative to 1 + the
 * largest state magnitude of a there (the scale of the d-file's ERR column). */
static inline double orbit_error(const rc_sol *a, const rc_sol *b)
{
    int n = a->n;
    double *ua = malloc(sizeof(double) * 2 * (size_t)n), *ub = ua + n, dmax = 0, umax = 0;
    assert_non_null(ua);
    for (int k = 0; k < 4000; k++) {
        rc_sol_eval(a, k / 4000.0, ua, NULL);
        rc_sol_eval(b, k / 4000.0, ub, NULL);
        for (int i = 0; i < n; i++) {
            dmax = fmax(dmax, fabs(ua[i] - ub[i]));
            umax = fmax(umax, fabs(ua[i]));
        }
    }
    free(ua);
    return dmax / (1 + umax);
}

/* The error estimate (rc_point.err, the d-file's ERR) of every UZ point of `coarse` against its
 * orbit's error, measured on the UZ point of `fine` (a much finer mesh) at the same value of
 * parameter ipar with the nearest L2 (the same orbit where several coexist): each ratio ERR /
 * error is printed and must lie in [lo, hi]. Returns the number of points compared. */
static inline int check_err_estimate(const recorder *coarse, const recorder *fine, int ipar,
                                     double lo, double hi)
{
    int compared = 0;
    for (int a = 0; a < coarse->n; a++) {
        const rec_point *P = &coarse->p[a], *Q = NULL;
        if (P->type != RC_PT_UZ)
            continue;
        for (int b = 0; b < fine->n; b++) {
            const rec_point *R = &fine->p[b];
            int same = fabs(R->par[ipar] - P->par[ipar]) <= 1e-9 * fabs(P->par[ipar]);
            if (R->type == RC_PT_UZ && same && (!Q || fabs(R->l2 - P->l2) < fabs(Q->l2 - P->l2)))
                Q = R;
        }
        assert_non_null(Q);
        assert_rel(Q->l2, P->l2, 1e-3);
        double e = orbit_error(P->sol, Q->sol), ratio = P->err / e;
        print_message("  at %.6g: ERR %.3g, the error against NTST %d %.3g, ratio %.0f\n",
                      P->par[ipar], P->err, Q->ntst, e, ratio);
        assert_true(ratio >= lo && ratio <= hi);
        compared++;
    }
    return compared;
}

#endif
