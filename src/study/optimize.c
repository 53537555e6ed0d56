/* study — design optimisation: [optimize] and [design NAME], the measures of a branch, the
 * population and NLopt's COBYLA (study.h says what each measure is). */
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../io/io.h"
#include "study_impl.h"

#define MAX_DESIGN 16
#define MAX_LIMITS 8

typedef struct design {
    char *name;
    double lo, hi, start;
} design;

struct rc_optim {
    char *model, *objective;
    double band[2], stable[2];
    int no_fold, use_stable;
    char *limit_col[MAX_LIMITS];
    double limit_val[MAX_LIMITS];
    int nlimit;
    char *set[RC_STUDY_MAX_VARS]; /* NAME=VALUE held fixed in every evaluation */
    int nset;
    design d[MAX_DESIGN];
    int nd, population, maxeval;
    double xtol;
    /* while running */
    rc_optim_batch_fn eval;
    void *ctx;
    double *x;       /* scratch: one design in its units */
    double *memo_u;  /* the last design COBYLA asked for, and its evaluation */
    rc_optim_eval memo;
    int have_memo, nevals, stop;
    double *best;
    rc_optim_eval ebest;
    rc_error *err;
};

static int get_pair(rc_conf *c, rc_conf_sec *s, const char *key, double *v, int *given,
                    rc_error *err)
{
    rc_conf_kv *kv = rc_conf_get(s, key);
    *given = 0;
    if (!kv)
        return RC_OK;
    if (!rc_strcasecmp(kv->value, "none"))
        return RC_OK;
    int n = 0;
    if (rc_conf_numlist(c, s, key, 1, v, 2, &n, err))
        return err->status;
    if (n != 2 || !(v[0] < v[1]))
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: [optimize]: %s = '%s': expected LO, HI with LO < HI",
                      c->path, kv->line, key, kv->value);
    *given = 1;
    return RC_OK;
}

/* One "COLUMN VALUE" item of the limit list: the `len` characters at p, blanks (spaces or tabs)
 * around and between the two words. The column (at most colsz - 1 characters) goes to col, the
 * value to v. Returns 0, or -1 when the item is not exactly two words or is too long. */
static int parse_limit(const char *p, size_t len, char *col, size_t colsz, double *v)
{
    while (len && (p[len - 1] == ' ' || p[len - 1] == '\t'))
        len--;
    size_t w1 = strcspn(p, " \t");
    if (w1 >= len || w1 >= colsz)
        return -1;
    const char *q = p + w1;
    q += strspn(q, " \t");
    size_t w2 = len - (size_t)(q - p);
    char num[64];
    if (!w2 || w2 >= sizeof num || strcspn(q, " \t") < w2)
        return -1;
    memcpy(col, p, w1);
    col[w1] = 0;
    memcpy(num, q, w2);
    num[w2] = 0;
    return rc_conf_parse_number(num, v) ? -1 : 0;
}

static int read_limits(rc_optim *o, rc_conf *c, rc_conf_sec *s, rc_error *err)
{
    rc_conf_kv *kv = rc_conf_get(s, "limit");
    for (const char *p = kv ? kv->value : ""; *(p += strspn(p, " \t"));) {
        size_t len = strcspn(p, ",");
        char col[256];
        double v;
        if (o->nlimit == MAX_LIMITS || parse_limit(p, len, col, sizeof col, &v))
            return RC_ERR(err, RC_ERR_CONFIG,
                          "%s:%d: [optimize]: limit = '%.*s': expected COLUMN VALUE, ... (at most "
                          "%d limits, column names under 256 characters)",
                          c->path, kv->line, (int)len, p, MAX_LIMITS);
        if (!(o->limit_col[o->nlimit] = rc_strdup(col)))
            return RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        o->limit_val[o->nlimit++] = v;
        p += len + (p[len] == ',');
    }
    return RC_OK;
}

static int read_designs(rc_optim *o, rc_conf *c, rc_error *err)
{
    for (int i = 0; i < c->nsec; i++) {
        rc_conf_sec *s = &c->sec[i];
        if (rc_strcasecmp(s->type, "design"))
            continue;
        s->used = 1;
        if (o->nd == MAX_DESIGN || !s->name[0])
            return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: [design]: %s", c->path, s->line,
                          s->name[0] ? "too many design variables" : "needs a parameter name");
        design *d = &o->d[o->nd++];
        if (!(d->name = rc_strdup(s->name)))
            return RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        if (rc_conf_num(c, s, "lower", 1, &d->lo, err) || rc_conf_num(c, s, "upper", 1, &d->hi, err) ||
            rc_conf_num(c, s, "start", 1, &d->start, err))
            return err->status;
        if (!(d->lo < d->hi) || d->start < d->lo || d->start > d->hi)
            return RC_ERR(err, RC_ERR_CONFIG,
                          "%s:%d: [design %s]: needs lower < upper and start between them",
                          c->path, s->line, s->name);
    }
    if (!o->nd)
        return RC_ERR(err, RC_ERR_CONFIG, "%s: no [design NAME] section (a design variable)",
                      c->path);
    return RC_OK;
}

static int read_options(rc_optim *o, rc_conf *c, rc_conf_sec *s, rc_error *err)
{
    const char *v;
    rc_conf_kv *kv;
    int given;
    if (rc_conf_str(c, s, "model", 1, &v, err))
        return err->status;
    if (!(o->model = study_beside(c, v)))
        return RC_ERR(err, RC_ERR_NOMEM, "out of memory");
    if (rc_conf_str(c, s, "objective", 1, &v, err))
        return err->status;
    if (!(o->objective = rc_strdup(v)))
        return RC_ERR(err, RC_ERR_NOMEM, "out of memory");
    o->band[0] = -INFINITY;
    o->band[1] = INFINITY;
    if (get_pair(c, s, "band", o->band, &given, err) || get_pair(c, s, "stable", o->stable, &o->use_stable, err))
        return err->status;
    o->no_fold = 1;
    if ((kv = rc_conf_get(s, "no_fold"))) {
        if (rc_strcasecmp(kv->value, "yes") && rc_strcasecmp(kv->value, "no"))
            return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: [optimize]: no_fold = '%s': expected yes or no",
                          c->path, kv->line, kv->value);
        o->no_fold = !rc_strcasecmp(kv->value, "yes");
    }
    o->population = 8;
    o->maxeval = 40;
    o->xtol = 1e-3;
    if (rc_conf_int(c, s, "population", 0, &o->population, err) ||
        rc_conf_int(c, s, "maxeval", 0, &o->maxeval, err) ||
        rc_conf_num(c, s, "xtol_rel", 0, &o->xtol, err))
        return err->status;
    if (o->population < 0 || o->maxeval < 0 || !(o->xtol > 0))
        return RC_ERR(err, RC_ERR_CONFIG,
                      "%s:%d: [optimize]: population and maxeval must be >= 0, xtol_rel > 0",
                      c->path, s->line);
    if ((kv = rc_conf_get(s, "set")) &&
        study_split_sets(c, kv, "optimize", o->set, RC_STUDY_MAX_VARS, &o->nset, err))
        return err->status;
    return read_limits(o, c, s, err);
}

rc_optim *rc_optim_read(rc_conf *conf, rc_error *err)
{
    rc_conf_sec *s = rc_conf_find(conf, "optimize", NULL);
    if (!s) {
        RC_ERR(err, RC_ERR_CONFIG, "%s: no [optimize] section", conf->path);
        return NULL;
    }
    rc_optim *o = rc_calloc(1, sizeof *o);
    if (!o) {
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    if (read_options(o, conf, s, err) || read_designs(o, conf, err)) {
        rc_optim_free(o);
        return NULL;
    }
    return o;
}

void rc_optim_free(rc_optim *o)
{
    if (!o)
        return;
    for (int i = 0; i < o->nd; i++)
        free(o->d[i].name);
    for (int i = 0; i < o->nlimit; i++)
        free(o->limit_col[i]);
    for (int i = 0; i < o->nset; i++)
        free(o->set[i]);
    free(o->model);
    free(o->objective);
    free(o);
}

const char *rc_optim_model(const rc_optim *o) { return o->model; }
const char *rc_optim_objective(const rc_optim *o) { return o->objective; }
int rc_optim_ndesign(const rc_optim *o) { return o->nd; }
int rc_optim_nsets(const rc_optim *o) { return o->nset; }
const char *rc_optim_set(const rc_optim *o, int i) { return o->set[i]; }
const char *rc_optim_design(const rc_optim *o, int i, double *lower, double *upper,
                            double *start)
{
    if (lower)
        *lower = o->d[i].lo;
    if (upper)
        *upper = o->d[i].hi;
    if (start)
        *start = o->d[i].start;
    return o->d[i].name;
}

/* ---- the measures of a branch ------------------------------------------------------------- */

/* the length of [a, b] (either order) inside [lo, hi] */
static double inside(double a, double b, double lo, double hi)
{
    return fmax(0, fmin(fmax(a, b), hi) - fmax(fmin(a, b), lo));
}

/* the largest value of column c over the stable rows r0..r1 in the band, or -inf */
static double peak(const rc_optim *o, const rc_table *t, int c, int cstab, int r0, int r1)
{
    double m = -INFINITY;
    for (int r = r0; r <= r1; r++) {
        const double *v = t->v + (size_t)r * t->ncol;
        if (v[4] >= o->band[0] && v[4] <= o->band[1] && v[cstab] == 1 && v[c] > m)
            m = v[c];
    }
    return m;
}

int rc_optim_measure(const rc_optim *o, const char *bfile, rc_optim_eval *e, rc_error *err)
{
    memset(e, 0, sizeof *e);
    rc_table *t = rc_table_read(bfile, err);
    if (!t)
        return err->status;
    int cstab = rc_table_column(t, "STAB"), cty = rc_table_column(t, "TY");
    int oc = rc_table_column(t, o->objective), st = RC_OK;
    if (oc < 0 || cstab < 0 || cty < 0)
        st = RC_ERR(err, RC_ERR_CONFIG, "%s: no column '%s'", bfile, oc < 0 ? o->objective : "STAB");
    /* the first branch: a restart's branches do not count */
    int r0 = 0, r1 = t->nbranch > 0 ? t->branch_start[1] - 1 : t->nrow - 1;
    double dir = r1 > r0 ? copysign(1.0, t->v[(size_t)r1 * t->ncol + 4] - t->v[4]) : 1;
    for (int r = r0; !st && r < r1; r++) {
        const double *a = t->v + (size_t)r * t->ncol, *b = a + t->ncol;
        if ((b[4] - a[4]) * dir < 0)
            e->fold += inside(a[4], b[4], o->band[0], o->band[1]);
        if (o->use_stable)
            e->unstable += 0.5 * (2 - a[cstab] - b[cstab]) * inside(a[4], b[4], o->stable[0], o->stable[1]);
    }
    for (int r = r0; !st && r <= r1; r++) {
        const double *v = t->v + (size_t)r * t->ncol;
        e->nlp += (int)v[cty] == RC_PT_LP && v[4] >= o->band[0] && v[4] <= o->band[1];
    }
    e->limit = o->nlimit ? -INFINITY : 0;
    for (int i = 0; !st && i < o->nlimit; i++) {
        int c = rc_table_column(t, o->limit_col[i]);
        if (c < 0)
            st = RC_ERR(err, RC_ERR_CONFIG, "%s: no column '%s' (limit)", bfile, o->limit_col[i]);
        else
            e->limit = fmax(e->limit, peak(o, t, c, cstab, r0, r1) - o->limit_val[i]);
    }
    if (!st) {
        e->objective = peak(o, t, oc, cstab, r0, r1);
        e->ok = isfinite(e->objective) && isfinite(e->limit);
    }
    rc_table_free(t);
    return st;
}

int rc_optim_feasible(const rc_optim *o, const rc_optim_eval *e)
{
    return e->ok && (!o->no_fold || e->fold <= 0) && e->unstable <= 0 && e->limit <= 0;
}

/* ---- the search --------------------------------------------------------------------------- */

static double violation(const rc_optim *o, const rc_optim_eval *e)
{
    if (!e->ok)
        return INFINITY;
    return (o->no_fold ? fmax(0, e->fold) : 0) + fmax(0, e->unstable) + fmax(0, e->limit);
}

/* a is better than b: less violation, then a lower objective */
static int better(const rc_optim *o, const rc_optim_eval *a, const rc_optim_eval *b)
{
    double va = violation(o, a), vb = violation(o, b);
    return va < vb || (va == vb && va < INFINITY && a->objective < b->objective);
}

static void to_units(const rc_optim *o, const double *u, double *x)
{
    for (int i = 0; i < o->nd; i++)
        x[i] = o->d[i].lo + u[i] * (o->d[i].hi - o->d[i].lo);
}

static void note(rc_optim *o, const double *x, const rc_optim_eval *e)
{
    o->nevals++;
    if (o->nevals == 1 || better(o, e, &o->ebest)) {
        memcpy(o->best, x, (size_t)o->nd * sizeof *x);
        o->ebest = *e;
    }
}

/* the radical inverse of i in base b: the Halton sequence's coordinate */
static double halton(int i, int b)
{
    double f = 1, r = 0;
    for (; i > 0; i /= b) {
        f /= b;
        r += f * (i % b);
    }
    return r;
}

static int population(rc_optim *o, rc_optim_eval *estart)
{
    static const int primes[MAX_DESIGN] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
    int m = 1 + o->population;
    double *x = rc_calloc((size_t)m * o->nd, sizeof *x);
    rc_optim_eval *e = rc_calloc((size_t)m, sizeof *e);
    int st = x && e ? RC_OK : RC_ERR(o->err, RC_ERR_NOMEM, "out of memory");
    for (int i = 0; !st && i < o->nd; i++) {
        x[i] = o->d[i].start;
        for (int k = 1; k < m; k++)
            x[(size_t)k * o->nd + i] = o->d[i].lo + halton(k, primes[i]) * (o->d[i].hi - o->d[i].lo);
    }
    if (!st && (st = o->eval(x, m, e, o->ctx)))
        RC_ERR(o->err, st, "the evaluation of the population failed");
    for (int k = 0; !st && k < m; k++)
        note(o, x + (size_t)k * o->nd, &e[k]);
    if (!st && estart)
        *estart = e[0];
    free(x);
    free(e);
    return st;
}

/* one design for COBYLA, evaluated once for the objective and the constraints */
static int evaluate_u(rc_optim *o, const double *u)
{
    if (o->have_memo && !memcmp(u, o->memo_u, (size_t)o->nd * sizeof *u))
        return RC_OK;
    to_units(o, u, o->x);
    int st = o->eval(o->x, 1, &o->memo, o->ctx);
    if (st) {
        RC_ERR(o->err, st, "a design evaluation failed");
        o->stop = 1;
        return st;
    }
    memcpy(o->memo_u, u, (size_t)o->nd * sizeof *u);
    o->have_memo = 1;
    note(o, o->x, &o->memo);
    return RC_OK;
}

static double nl_objective(unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    (void)grad; /* COBYLA: no gradients */
    rc_optim *o = data;
    if (o->stop || evaluate_u(o, u)) {
        o->stop = 1;
        return HUGE_VAL;
    }
    /* a failed run: worse than any design that ran (the start's objective, doubled) */
    return o->memo.ok ? o->memo.objective : 2 * fabs(o->ebest.objective) + 1;
}

static void nl_constraints(unsigned m, double *c, unsigned n, const double *u, double *grad,
                           void *data)
{
    (void)n;
    (void)grad;
    rc_optim *o = data;
    int bad = o->stop || evaluate_u(o, u) || !o->memo.ok;
    unsigned k = 0;
    if (o->no_fold)
        c[k++] = bad ? 1 : o->memo.fold;
    if (o->use_stable)
        c[k++] = bad ? 1 : o->memo.unstable;
    if (o->nlimit)
        c[k++] = bad ? 1 : o->memo.limit;
    (void)m;
}

static int cobyla(rc_optim *o)
{
    int n = o->nd;
    nlopt_opt opt = nlopt_create(NLOPT_LN_COBYLA, (unsigned)n);
    double *u = rc_calloc((size_t)n, sizeof *u);
    o->memo_u = rc_calloc((size_t)n, sizeof *o->memo_u);
    if (!opt || !u || !o->memo_u) {
        nlopt_destroy(opt);
        free(u);
        return RC_ERR(o->err, RC_ERR_NOMEM, "out of memory");
    }
    nlopt_set_lower_bounds1(opt, 0);
    nlopt_set_upper_bounds1(opt, 1);
    nlopt_set_min_objective(opt, nl_objective, o);
    unsigned m = (unsigned)(o->no_fold + o->use_stable + (o->nlimit > 0));
    if (m)
        nlopt_add_inequality_mconstraint(opt, m, nl_constraints, o, NULL);
    nlopt_set_maxeval(opt, o->maxeval);
    nlopt_set_xtol_rel(opt, o->xtol);
    nlopt_set_initial_step1(opt, 0.1);
    for (int i = 0; i < n; i++)
        u[i] = (o->best[i] - o->d[i].lo) / (o->d[i].hi - o->d[i].lo);
    /* COBYLA starts at the population's best: that evaluation is known */
    memcpy(o->memo_u, u, (size_t)n * sizeof *u);
    o->memo = o->ebest;
    o->have_memo = 1;
    double f;
    nlopt_result r = nlopt_optimize(opt, u, &f);
    int st = RC_OK;
    if (o->stop)
        st = o->err->status ? o->err->status : RC_ERR(o->err, RC_ERR_OPTIMIZER, "stopped");
    else if (r < 0)
        st = RC_ERR(o->err, RC_ERR_OPTIMIZER, "NLopt COBYLA: %s", nlopt_result_to_string(r));
    nlopt_destroy(opt);
    free(u);
    return st;
}

int rc_optim_run(rc_optim *o, rc_optim_batch_fn eval, void *ctx, double *best,
                 rc_optim_eval *ebest, rc_optim_eval *estart, int *nevals, rc_error *err)
{
    o->eval = eval;
    o->ctx = ctx;
    o->err = err;
    o->best = best;
    o->nevals = 0;
    o->have_memo = o->stop = 0;
    o->x = rc_calloc((size_t)o->nd, sizeof *o->x);
    int st = o->x ? population(o, estart) : RC_ERR(err, RC_ERR_NOMEM, "out of memory");
    if (!st && o->maxeval > 0)
        st = cobyla(o);
    free(o->x);
    free(o->memo_u);
    o->x = o->memo_u = NULL;
    if (ebest)
        *ebest = o->ebest;
    if (nevals)
        *nevals = o->nevals;
    return st;
}
