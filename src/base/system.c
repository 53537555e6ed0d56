/* base — the user-system descriptor and its evaluation with finite-difference fallbacks. */
#include "base.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct rc_system {
    rc_error err;
    int n, npar;
    char *name;
    char **par_names;
    char **par_units;
    double *par_values;
    char **state_names;
    rc_rhs_fn rhs;
    unsigned derivs;
    rc_dpar_fn dpar;
    unsigned char *dpar_which; /* npar flags: the parameters dpar serves */
    rc_rhs_dpar_fn rhs_dpar;   /* NULL: rhs and dpar in turn */
    rc_dfdt_fn dfdt;           /* NULL: df/dt by central differences */
    rc_period_fn period;
    rc_start_fn start;
    int nout;
    char **out_names;
    char **out_units;
    char *time_unit;
    rc_output_fn out_fn;
    rc_output_select_fn out_sel; /* NULL: out_fn for every selection */
    rc_weight_fn *weights;
    void **wctx;
    int ncol;
    char **col_names, **col_units;
    rc_column_fn *col_fn;
    void **col_ctx; /* borrowed; NULL: the system's context */
    rc_measure_def *measures; /* names and units owned */
    int nmeasures;
    int excitation;
    void *ctx;
    void (*destroy)(void *);
};

RC_ERROR_ACCESSORS(system)

struct rc_syswork {
    int n, npar;
    double *u, *p, *fa, *fb, *jp_all;
};

static void free_names(char **v, int count)
{
    if (!v)
        return;
    for (int i = 0; i < count; i++)
        free(v[i]);
    free(v);
}

static char **default_names(const char *prefix, int count)
{
    char **v = rc_calloc((size_t)count, sizeof *v);
    if (!v)
        return NULL;
    for (int i = 0; i < count; i++) {
        char buf[32];
        snprintf(buf, sizeof buf, "%s%d", prefix, i + 1);
        if (!(v[i] = rc_strdup(buf))) {
            free_names(v, count);
            return NULL;
        }
    }
    return v;
}

static void free_measures(rc_system *s)
{
    for (int k = 0; k < s->nmeasures; k++) {
        free((char *)s->measures[k].name);
        free((char *)s->measures[k].unit);
    }
    free(s->measures);
    s->measures = NULL;
    s->nmeasures = 0;
}

rc_system *rc_system_create(int n, int npar)
{
    if (n < 1 || npar < 0)
        return NULL;
    rc_system *s = rc_calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->n = n;
    s->npar = npar;
    s->excitation = -1;
    s->name = rc_strdup("system");
    s->par_names = default_names("p", npar);
    s->par_values = rc_calloc((size_t)npar, sizeof(double));
    s->par_units = rc_calloc((size_t)npar, sizeof(char *));
    s->state_names = default_names("u", n);
    s->time_unit = rc_strdup("");
    if (!s->name || !s->par_names || !s->par_values || !s->state_names || !s->par_units ||
        !s->time_unit) {
        rc_system_free(s);
        return NULL;
    }
    return s;
}

void rc_system_free(rc_system *s)
{
    if (!s)
        return;
    if (s->destroy)
        s->destroy(s->ctx);
    free(s->name);
    free_names(s->par_names, s->npar);
    free_names(s->par_units, s->npar);
    free(s->par_values);
    free(s->dpar_which);
    free_names(s->state_names, s->n);
    free_names(s->out_names, s->nout);
    free_names(s->out_units, s->nout);
    free(s->time_unit);
    free(s->weights);
    free(s->wctx);
    free_names(s->col_names, s->ncol);
    free_names(s->col_units, s->ncol);
    free(s->col_fn);
    free(s->col_ctx);
    free_measures(s);
    free(s);
}

static int valid_name(const char *name)
{
    if (!name || !*name)
        return 0;
    for (const char *c = name; *c; c++)
        if (*c == ' ' || *c == '\t' || *c == '=' || *c == '#' || *c == ';' || *c == ',' ||
            *c == '(' || *c == ')')
            return 0;
    return 1;
}

static int replace_name(rc_system *s, char **slot, const char *name)
{
    if (!valid_name(name))
        return RC_ERR(&s->err, RC_ERR_ARG,
                      "invalid name '%s' (names are non-empty, without blanks, '=', ',', "
                      "'#', ';' or parentheses)",
                      name ? name : "(null)");
    char *d = rc_strdup(name);
    if (!d)
        return RC_ERR(&s->err, RC_ERR_NOMEM, "out of memory");
    free(*slot);
    *slot = d;
    return RC_OK;
}

int rc_system_set_rhs(rc_system *s, rc_rhs_fn f, unsigned derivs)
{
    if (!s)
        return RC_ERR_ARG;
    if (!f)
        return RC_ERR(&s->err, RC_ERR_ARG, "the right-hand side function is NULL");
    if (derivs & ~(unsigned)(RC_DERIV_DFDU | RC_DERIV_DFDP))
        return RC_ERR(&s->err, RC_ERR_ARG, "unknown derivative flags 0x%x", derivs);
    s->rhs = f;
    s->rhs_dpar = NULL;
    s->derivs = derivs;
    return RC_OK;
}

int rc_system_set_par(rc_system *s, int index, const char *name, double value)
{
    if (!s)
        return RC_ERR_ARG;
    if (index < 0 || index >= s->npar)
        return RC_ERR(&s->err, RC_ERR_ARG, "parameter index %d outside 0..%d", index,
                      s->npar - 1);
    if (!isfinite(value))
        return RC_ERR(&s->err, RC_ERR_ARG, "parameter '%s' is not a finite number",
                      name ? name : "?");
    if (name) {
        for (int i = 0; i < s->npar; i++)
            if (i != index && !rc_strcasecmp(s->par_names[i], name))
                return RC_ERR(&s->err, RC_ERR_ARG, "parameter name '%s' is used twice", name);
        int st = replace_name(s, &s->par_names[index], name);
        if (st)
            return st;
    }
    s->par_values[index] = value;
    return RC_OK;
}

int rc_system_set_state_name(rc_system *s, int index, const char *name)
{
    if (!s)
        return RC_ERR_ARG;
    if (index < 0 || index >= s->n)
        return RC_ERR(&s->err, RC_ERR_ARG, "state index %d outside 0..%d", index, s->n - 1);
    return replace_name(s, &s->state_names[index], name);
}

int rc_system_set_name(rc_system *s, const char *name)
{
    if (!s)
        return RC_ERR_ARG;
    if (!name || !*name)
        return RC_ERR(&s->err, RC_ERR_ARG, "empty system name");
    char *d = rc_strdup(name);
    if (!d)
        return RC_ERR(&s->err, RC_ERR_NOMEM, "out of memory");
    free(s->name);
    s->name = d;
    return RC_OK;
}

int rc_system_set_forcing_period(rc_system *s, rc_period_fn period)
{
    if (!s)
        return RC_ERR_ARG;
    s->period = period;
    return RC_OK;
}

int rc_system_set_start(rc_system *s, rc_start_fn start)
{
    if (!s)
        return RC_ERR_ARG;
    s->start = start;
    return RC_OK;
}

int rc_system_set_outputs(rc_system *s, int nout, const char *const *names, rc_output_fn fn)
{
    if (!s)
        return RC_ERR_ARG;
    if (nout < 0 || (nout > 0 && (!names || !fn)))
        return RC_ERR(&s->err, RC_ERR_ARG, "outputs need a count >= 0, names and a function");
    char **v = rc_calloc((size_t)nout, sizeof *v);
    char **un = rc_calloc((size_t)nout, sizeof *un);
    rc_weight_fn *w = rc_calloc((size_t)nout, sizeof *w);
    void **wc = rc_calloc((size_t)nout, sizeof *wc);
    if (!v || !w || !wc || !un) {
        free(v);
        free(un);
        free(w);
        free(wc);
        return RC_ERR(&s->err, RC_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < nout; i++) {
        if (!valid_name(names[i]) || !(v[i] = rc_strdup(names[i]))) {
            const char *bad = names[i] ? names[i] : "(null)";
            free_names(v, nout);
            free(un);
            free(w);
            free(wc);
            return RC_ERR(&s->err, RC_ERR_ARG, "invalid output name '%s'", bad);
        }
    }
    free_names(s->out_names, s->nout);
    free_names(s->out_units, s->nout);
    free(s->weights);
    free(s->wctx);
    free_measures(s);
    s->nout = nout;
    s->out_names = v;
    s->out_units = un;
    s->out_fn = nout ? fn : NULL;
    s->out_sel = NULL;
    s->weights = w;
    s->wctx = wc;
    return RC_OK;
}

int rc_system_set_output_select(rc_system *s, rc_output_select_fn fn)
{
    if (!s)
        return RC_ERR_ARG;
    if (!s->nout)
        return RC_ERR(&s->err, RC_ERR_ARG, "a selection of outputs needs outputs");
    s->out_sel = fn;
    return RC_OK;
}

int rc_system_set_output_weight(rc_system *s, int index, rc_weight_fn weight, void *wctx)
{
    if (!s)
        return RC_ERR_ARG;
    if (index < 0 || index >= s->nout)
        return RC_ERR(&s->err, RC_ERR_ARG, "output index %d outside 0..%d", index, s->nout - 1);
    s->weights[index] = weight;
    s->wctx[index] = wctx;
    return RC_OK;
}

static int set_unit(rc_system *s, char **slot, const char *unit);

/* Grows a list of count entries of `size` bytes by one zeroed entry: 0, or -1 (list kept). */
static int grow(void **list, int count, size_t size)
{
    void *v = realloc(*list, size * (size_t)(count + 1));
    if (!v)
        return -1;
    memset((char *)v + size * (size_t)count, 0, size);
    *list = v;
    return 0;
}

int rc_system_add_column(rc_system *s, const char *name, const char *unit, rc_column_fn fn)
{
    return rc_system_add_column_ctx(s, name, unit, fn, NULL);
}

int rc_system_add_column_ctx(rc_system *s, const char *name, const char *unit, rc_column_fn fn,
                             void *ctx)
{
    if (!s)
        return RC_ERR_ARG;
    if (!fn)
        return RC_ERR(&s->err, RC_ERR_ARG, "column '%s': no function", name ? name : "(null)");
    if (!valid_name(name) || strchr(name, ':'))
        return RC_ERR(&s->err, RC_ERR_ARG,
                      "invalid column name '%s' (names are non-empty, without blanks, '=', "
                      "':', ',', '#', ';' or parentheses)",
                      name ? name : "(null)");
    for (int k = 0; k < s->ncol; k++)
        if (!rc_strcasecmp(s->col_names[k], name))
            return RC_ERR(&s->err, RC_ERR_ARG, "column '%s' is already defined", name);
    int n = s->ncol;
    if (grow((void **)&s->col_names, n, sizeof(char *)) ||
        grow((void **)&s->col_units, n, sizeof(char *)) ||
        grow((void **)&s->col_fn, n, sizeof(rc_column_fn)) ||
        grow((void **)&s->col_ctx, n, sizeof(void *)))
        return RC_ERR(&s->err, RC_ERR_NOMEM, "out of memory");
    if (!(s->col_names[n] = rc_strdup(name)))
        return RC_ERR(&s->err, RC_ERR_NOMEM, "out of memory");
    if (set_unit(s, &s->col_units[n], unit)) {
        free(s->col_names[n]);
        s->col_names[n] = NULL;
        return s->err.status;
    }
    s->col_fn[n] = fn;
    s->col_ctx[n] = ctx;
    s->ncol = n + 1;
    return RC_OK;
}

int rc_system_ncolumns(const rc_system *s) { return s ? s->ncol : 0; }

const char *rc_system_column_name(const rc_system *s, int i)
{
    return s && i >= 0 && i < s->ncol ? s->col_names[i] : NULL;
}

const char *rc_system_column_unit(const rc_system *s, int i)
{
    return s && i >= 0 && i < s->ncol ? s->col_units[i] : NULL;
}

int rc_system_eval_column(const rc_system *s, int i, const rc_sol *sol, double *value,
                          rc_error *err)
{
    if (i < 0 || i >= s->ncol)
        return RC_ERR(err, RC_ERR_ARG, "column index %d outside 0..%d", i, s->ncol - 1);
    int st = s->col_fn[i](sol, value, s->col_ctx[i] ? s->col_ctx[i] : s->ctx);
    if (st < 0)
        return RC_ERR(err, RC_ERR_USER, "column %s: the function asked to stop (status %d)",
                      s->col_names[i], st);
    if (st > 0) {
        RC_ERR(err, RC_ERR_USER, "column %s: the function reported a failure (status %d)",
               s->col_names[i], st);
        return 1;
    }
    if (!isfinite(*value))
        return RC_ERR(err, RC_ERR_NAN, "column %s is not finite", s->col_names[i]);
    return 0;
}

int rc_system_add_measure(rc_system *s, rc_measure_kind kind, const char *name,
                          const char *unit, double param, int nout, const int *out,
                          const rc_response_fn *w, void *const *wctx)
{
    if (!s)
        return RC_ERR_ARG;
    if (kind < RC_MEASURE_RMS || kind > RC_MEASURE_RSS)
        return RC_ERR(&s->err, RC_ERR_ARG, "unknown measure kind %d", (int)kind);
    int maxn = kind == RC_MEASURE_RSS ? RC_MEASURE_MAX_OUTPUTS : 1;
    if (nout < 1 || nout > maxn || !out)
        return RC_ERR(&s->err, RC_ERR_ARG, "measure '%s': %d outputs (1..%d allowed)",
                      name ? name : "(null)", nout, maxn);
    if (!name || !*name || strpbrk(name, " \t"))
        return RC_ERR(&s->err, RC_ERR_ARG, "invalid measure name '%s'", name ? name : "(null)");
    if ((kind == RC_MEASURE_VDV || kind == RC_MEASURE_SPERLING || kind == RC_MEASURE_RSS) &&
        !(param > 0 && isfinite(param)))
        return RC_ERR(&s->err, RC_ERR_ARG, "measure '%s': parameter %g is not positive", name,
                      param);
    for (int i = 0; i < nout; i++)
        if (out[i] < 0 || out[i] >= rc_system_nout(s))
            return RC_ERR(&s->err, RC_ERR_ARG, "measure '%s': output index %d outside 0..%d",
                          name, out[i], rc_system_nout(s) - 1);
    rc_measure_def *v = realloc(s->measures, sizeof *v * (size_t)(s->nmeasures + 1));
    if (!v)
        return RC_ERR(&s->err, RC_ERR_NOMEM, "out of memory");
    s->measures = v;
    rc_measure_def *d = &v[s->nmeasures];
    memset(d, 0, sizeof *d);
    d->kind = kind;
    d->param = param;
    d->nout = nout;
    for (int i = 0; i < nout; i++) {
        d->out[i] = out[i];
        d->w[i] = w ? w[i] : NULL;
        d->wctx[i] = wctx ? wctx[i] : NULL;
    }
    d->name = rc_strdup(name);
    d->unit = rc_strdup(unit ? unit : "");
    if (!d->name || !d->unit) {
        free((char *)d->name);
        free((char *)d->unit);
        return RC_ERR(&s->err, RC_ERR_NOMEM, "out of memory");
    }
    s->nmeasures++;
    return RC_OK;
}

int rc_system_measure_count(const rc_system *s) { return s ? s->nmeasures : 0; }

const rc_measure_def *rc_system_measure(const rc_system *s, int k)
{
    return (s && k >= 0 && k < s->nmeasures) ? &s->measures[k] : NULL;
}

int rc_system_copy_measures(rc_system *dst, const rc_system *src)
{
    for (int k = 0; k < rc_system_measure_count(src); k++) {
        const rc_measure_def *d = &src->measures[k];
        int st = rc_system_add_measure(dst, d->kind, d->name, d->unit, d->param, d->nout, d->out,
                                       d->w, d->wctx);
        if (st)
            return st;
    }
    return RC_OK;
}

static int set_unit(rc_system *s, char **slot, const char *unit)
{
    if (!unit)
        unit = "";
    for (const char *c = unit; *c; c++)
        if (*c == ' ' || *c == '\t')
            return RC_ERR(&s->err, RC_ERR_ARG, "a unit has no blanks ('%s')", unit);
    char *d = rc_strdup(unit);
    if (!d)
        return RC_ERR(&s->err, RC_ERR_NOMEM, "out of memory");
    free(*slot);
    *slot = d;
    return RC_OK;
}

int rc_system_set_par_unit(rc_system *s, int index, const char *unit)
{
    if (!s)
        return RC_ERR_ARG;
    if (index < 0 || index >= s->npar)
        return RC_ERR(&s->err, RC_ERR_ARG, "parameter index %d outside 0..%d", index,
                      s->npar - 1);
    return set_unit(s, &s->par_units[index], unit);
}

int rc_system_set_output_unit(rc_system *s, int index, const char *unit)
{
    if (!s)
        return RC_ERR_ARG;
    if (index < 0 || index >= s->nout)
        return RC_ERR(&s->err, RC_ERR_ARG, "output index %d outside 0..%d", index, s->nout - 1);
    return set_unit(s, &s->out_units[index], unit);
}

int rc_system_set_time_unit(rc_system *s, const char *unit)
{
    if (!s)
        return RC_ERR_ARG;
    return set_unit(s, &s->time_unit, unit);
}

const char *rc_system_par_unit(const rc_system *s, int i)
{
    return (s && i >= 0 && i < s->npar && s->par_units[i]) ? s->par_units[i] : "";
}

const char *rc_system_output_unit(const rc_system *s, int i)
{
    return (s && s->nout && i >= 0 && i < s->nout && s->out_units[i]) ? s->out_units[i] : "";
}

const char *rc_system_time_unit(const rc_system *s) { return s ? s->time_unit : ""; }

int rc_system_set_excitation_par(rc_system *s, int index)
{
    if (!s)
        return RC_ERR_ARG;
    if (index < -1 || index >= s->npar)
        return RC_ERR(&s->err, RC_ERR_ARG, "parameter index %d outside 0..%d", index,
                      s->npar - 1);
    s->excitation = index;
    return RC_OK;
}

int rc_system_set_context(rc_system *s, void *ctx, void (*destroy)(void *))
{
    if (!s)
        return RC_ERR_ARG;
    if (s->destroy && s->ctx != ctx)
        s->destroy(s->ctx);
    s->ctx = ctx;
    s->destroy = destroy;
    return RC_OK;
}

int rc_system_dim(const rc_system *s) { return s ? s->n : 0; }
int rc_system_npar(const rc_system *s) { return s ? s->npar : 0; }
int rc_system_nout(const rc_system *s) { return s ? (s->nout ? s->nout : s->n) : 0; }
const char *rc_system_name(const rc_system *s) { return s ? s->name : ""; }
int rc_system_is_forced(const rc_system *s) { return s && s->period; }
int rc_system_set_dpar(rc_system *s, rc_dpar_fn fn, const unsigned char *which)
{
    if (!s)
        return RC_ERR_ARG;
    free(s->dpar_which);
    s->dpar_which = NULL;
    s->dpar = NULL;
    s->rhs_dpar = NULL; /* it served the total derivative replaced here */
    if (!fn || !which || s->npar == 0)
        return RC_OK;
    s->dpar_which = rc_calloc((size_t)s->npar, 1);
    if (!s->dpar_which)
        return RC_ERR(&s->err, RC_ERR_NOMEM, "out of memory");
    memcpy(s->dpar_which, which, (size_t)s->npar);
    s->dpar = fn;
    return RC_OK;
}

int rc_system_set_rhs_dpar(rc_system *s, rc_rhs_dpar_fn fn)
{
    if (!s)
        return RC_ERR_ARG;
    s->rhs_dpar = fn;
    return RC_OK;
}

int rc_system_has_rhs_dpar(const rc_system *s) { return s && s->rhs_dpar; }

int rc_system_has_dpar(const rc_system *s, int i)
{
    return s && s->dpar && i >= 0 && i < s->npar && s->dpar_which[i];
}

int rc_system_set_dfdt(rc_system *s, rc_dfdt_fn fn)
{
    if (!s)
        return RC_ERR_ARG;
    s->dfdt = fn;
    return RC_OK;
}

int rc_system_has_dfdt(const rc_system *s) { return s && s->dfdt; }

unsigned rc_system_derivs(const rc_system *s) { return s ? s->derivs : 0; }
int rc_system_excitation_par(const rc_system *s) { return s ? s->excitation : -1; }
int rc_system_has_start(const rc_system *s) { return s && s->start; }

const char *rc_system_par_name(const rc_system *s, int i)
{
    return (s && i >= 0 && i < s->npar) ? s->par_names[i] : NULL;
}

double rc_system_par_value(const rc_system *s, int i)
{
    return (s && i >= 0 && i < s->npar) ? s->par_values[i] : NAN;
}

const char *rc_system_state_name(const rc_system *s, int i)
{
    return (s && i >= 0 && i < s->n) ? s->state_names[i] : NULL;
}

const char *rc_system_output_name(const rc_system *s, int i)
{
    if (!s || i < 0)
        return NULL;
    if (!s->nout)
        return i < s->n ? s->state_names[i] : NULL;
    return i < s->nout ? s->out_names[i] : NULL;
}

int rc_system_output_weighted(const rc_system *s, int i)
{
    return s && s->nout && i >= 0 && i < s->nout && s->weights[i];
}

double rc_system_output_weight(const rc_system *s, int i, double f)
{
    if (!rc_system_output_weighted(s, i))
        return 1.0;
    return s->weights[i](f, s->wctx[i]);
}

int rc_system_find_par(const rc_system *s, const char *name)
{
    if (!s || !name)
        return -1;
    for (int i = 0; i < s->npar; i++)
        if (!rc_strcasecmp(s->par_names[i], name))
            return i;
    return -1;
}

void rc_system_get_pars(const rc_system *s, double *p)
{
    if (s && p && s->npar)
        memcpy(p, s->par_values, (size_t)s->npar * sizeof *p);
}

/* ---------------------------------------------------------------------------------------------
 * Evaluation
 * ------------------------------------------------------------------------------------------- */
rc_syswork *rc_syswork_create(const rc_system *s)
{
    if (!s)
        return NULL;
    rc_syswork *w = rc_calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->n = s->n;
    w->npar = s->npar;
    w->u = rc_calloc((size_t)s->n, sizeof(double));
    w->p = rc_calloc((size_t)s->npar, sizeof(double));
    w->fa = rc_calloc((size_t)s->n, sizeof(double));
    w->fb = rc_calloc((size_t)s->n, sizeof(double));
    w->jp_all = rc_calloc((size_t)s->n * (size_t)(s->npar ? s->npar : 1), sizeof(double));
    if (!w->u || !w->p || !w->fa || !w->fb || !w->jp_all) {
        rc_syswork_free(w);
        return NULL;
    }
    return w;
}

void rc_syswork_free(rc_syswork *w)
{
    if (!w)
        return;
    free(w->u);
    free(w->p);
    free(w->fa);
    free(w->fb);
    free(w->jp_all);
    free(w);
}

/* The step of the documented central-difference rule. */
static double fd_step(double x)
{
    static const double cbrt_eps = 6.0554544523933395e-06; /* DBL_EPSILON^(1/3) */
    return cbrt_eps * fmax(fabs(x), 1.0);
}

/* The checks after a user callback `what` ("the right-hand side") at t returned st and filled
 * v[n]: 0; 1 for a recoverable failure (st > 0) or a non-finite value (said as `nonfinite`);
 * RC_ERR_USER when it asked to abort (st < 0). The reason is recorded in err. */
static int user_checked(int st, const char *what, const char *nonfinite, double t,
                        const double *v, int n, rc_error *err)
{
    if (st < 0)
        return RC_ERR(err, RC_ERR_USER, "%s asked to stop (status %d) at t = %g", what, st, t);
    if (st > 0) {
        RC_ERR(err, RC_ERR_USER, "%s reported a failure (status %d) at t = %g", what, st, t);
        return 1;
    }
    if (!rc_all_finite(v, (size_t)n)) {
        RC_ERR(err, RC_ERR_NAN, "%s %s at t = %g", what, nonfinite, t);
        return 1;
    }
    return 0;
}

static int call_rhs(const rc_system *s, double t, const double *u, const double *p, double *f,
                    double *J, double *Jp, rc_error *err)
{
    return user_checked(s->rhs(t, u, p, f, J, Jp, s->ctx), "the right-hand side",
                        "returned a non-finite value", t, f, s->n, err);
}

/* The user's df/dt into ft[n] (user_checked). */
static int call_dfdt(const rc_system *s, double t, const double *u, const double *p, double *ft,
                     rc_error *err)
{
    return user_checked(s->dfdt(t, u, p, ft, s->ctx), "the time derivative df/dt", "is not finite",
                        t, ft, s->n, err);
}

/* Central difference of f along one perturbed scalar: col = (f(x+h) - f(x-h)) / 2h, where the
 * caller perturbs through *slot (a component of u, p or t). */
static int fd_column(const rc_system *s, rc_syswork *w, double *t, double *slot, const double *u,
                     const double *p, double *col, rc_error *err)
{
    double x0 = *slot, h = fd_step(x0);
    volatile double xp = x0 + h, xm = x0 - h; /* the exact steps taken */
    *slot = xp;
    int st = call_rhs(s, *t, u, p, w->fa, NULL, NULL, err);
    if (!st) {
        *slot = xm;
        st = call_rhs(s, *t, u, p, w->fb, NULL, NULL, err);
    }
    *slot = x0;
    if (st)
        return st;
    double inv = 1.0 / (xp - xm);
    for (int i = 0; i < s->n; i++)
        col[i] = (w->fa[i] - w->fb[i]) * inv;
    return 0;
}

/* The finiteness checks of one point's analytic results in the order rc_system_eval makes them
 * (f, df/du, df/dp, df/dt; NULL ones skipped), the first failure recorded in err: 0, or 1. */
static int point_checked(const rc_system *s, double t, const double *f, const double *J,
                         const double *Jp, int nip, const double *ft, rc_error *err)
{
    size_t n = (size_t)s->n;
    if (f && !rc_all_finite(f, n)) {
        RC_ERR(err, RC_ERR_NAN, "the right-hand side returned a non-finite value at t = %g", t);
        return 1;
    }
    if (J && !rc_all_finite(J, n * n)) {
        RC_ERR(err, RC_ERR_NAN, "the Jacobian df/du is not finite at t = %g", t);
        return 1;
    }
    if (Jp && !rc_all_finite(Jp, n * (size_t)nip)) {
        RC_ERR(err, RC_ERR_NAN, "the Jacobian df/dp is not finite at t = %g", t);
        return 1;
    }
    if (ft && !rc_all_finite(ft, n)) {
        RC_ERR(err, RC_ERR_NAN, "the time derivative df/dt is not finite at t = %g", t);
        return 1;
    }
    return 0;
}

/* 1 when rc_system_eval needs no differences for what the pointers ask. */
static int all_analytic(const rc_system *s, const double *J, int nip, const double *Jp,
                        const double *ft)
{
    return (!J || (s->derivs & RC_DERIV_DFDU)) &&
           (!Jp || nip <= 0 || (s->derivs & RC_DERIV_DFDP)) && (!ft || s->dfdt);
}

/* The analytic evaluation of rc_system_eval_points: the callbacks at the m points in turn
 * (stopping at the first status other than 0), the finiteness of all results tested once per
 * array (rc_all_finite: a sum without a branch per value), and only when that finds a
 * non-finite value or a callback failed, the points rechecked in order so that the error
 * recorded is the one m calls of rc_system_eval would give. */
static int points_analytic(const rc_system *s, rc_syswork *w, int m, const double *t,
                           const double *y, const double *p, double *f, double *J, int nip,
                           const int *ip, double *Jp, double *ft, rc_error *err)
{
    size_t n = (size_t)s->n, nn = J ? n * n : 0, np = Jp && nip > 0 ? n * (size_t)nip : 0;
    int k = 0, st = 0, in_dfdt = 0;
    for (; k < m; k++) {
        double *Jk = J ? J + nn * k : NULL, *Jpk = np ? Jp + np * k : NULL;
        st = s->rhs(t[k], y + n * k, p, f + n * k, Jk, Jpk ? w->jp_all : NULL, s->ctx);
        if (st)
            break;
        for (int c = 0; c < (np ? nip : 0); c++) /* the selected columns, read once */
            for (size_t i = 0; i < n; i++)
                Jpk[n * c + i] = w->jp_all[n * ip[c] + i];
        if (ft && (st = s->dfdt(t[k], y + n * k, p, ft + n * k, s->ctx))) {
            in_dfdt = 1;
            break;
        }
    }
    /* the points done, and at a failing df/dt its point's f and derivatives */
    int done = k + in_dfdt;
    if (rc_all_finite(f, n * (size_t)done) && rc_all_finite(J, nn * (size_t)done) &&
        rc_all_finite(Jp, np * (size_t)done) && rc_all_finite(ft, (ft ? n : 0) * (size_t)k)) {
        if (!st)
            return 0;
    } else {
        for (int i = 0; i < done; i++)
            if (point_checked(s, t[i], f + n * i, J ? J + nn * i : NULL, np ? Jp + np * i : NULL,
                              nip, ft && i < k ? ft + n * i : NULL, err))
                return 1;
    }
    return user_checked(st, in_dfdt ? "the time derivative df/dt" : "the right-hand side", "",
                        t[k], NULL, 0, err);
}

int rc_system_eval_points(const rc_system *s, rc_syswork *w, int m, const double *t,
                          const double *y, const double *p, double *f, double *J, int nip,
                          const int *ip, double *Jp, double *ft, rc_error *err)
{
    if (!s->rhs)
        return RC_ERR(err, RC_ERR_STATE, "the system has no right-hand side");
    if (all_analytic(s, J, nip, Jp, ft))
        return points_analytic(s, w, m, t, y, p, f, J, nip, ip, Jp, ft, err);
    size_t n = (size_t)s->n, np = n * (size_t)(nip > 0 ? nip : 0);
    for (int k = 0; k < m; k++) {
        int st = rc_system_eval(s, w, t[k], y + n * k, p, f + n * k, J ? J + n * n * k : NULL,
                                nip, ip, Jp ? Jp + np * k : NULL, ft ? ft + n * k : NULL, err);
        if (st)
            return st;
    }
    return 0;
}

int rc_system_eval(const rc_system *s, rc_syswork *w, double t, const double *u,
                   const double *p, double *f, double *J, int nip, const int *ip, double *Jp,
                   double *ft, rc_error *err)
{
    if (!s->rhs)
        return RC_ERR(err, RC_ERR_STATE, "the system has no right-hand side");
    if (all_analytic(s, J, nip, Jp, ft))
        return points_analytic(s, w, 1, &t, u, p, f, J, nip, ip, Jp, ft, err);
    int n = s->n;
    int want_jp_analytic = Jp && nip > 0 && (s->derivs & RC_DERIV_DFDP);
    double *Ja = (J && (s->derivs & RC_DERIV_DFDU)) ? J : NULL;
    int st = call_rhs(s, t, u, p, f, Ja, want_jp_analytic ? w->jp_all : NULL, err);
    if (st)
        return st;
    if (point_checked(s, t, NULL, Ja, NULL, 0, NULL, err))
        return 1;
    if (J && !Ja) {
        memcpy(w->u, u, (size_t)n * sizeof *u);
        for (int j = 0; j < n; j++)
            if ((st = fd_column(s, w, &t, &w->u[j], w->u, p, J + (size_t)n * j, err)))
                return st;
    }
    if (Jp && nip > 0) {
        if (want_jp_analytic) {
            for (int k = 0; k < nip; k++)
                memcpy(Jp + (size_t)n * k, w->jp_all + (size_t)n * ip[k], (size_t)n * sizeof *Jp);
            if (point_checked(s, t, NULL, NULL, Jp, nip, NULL, err))
                return 1;
        } else {
            if (s->npar)
                memcpy(w->p, p, (size_t)s->npar * sizeof *p);
            for (int k = 0; k < nip; k++)
                if ((st = fd_column(s, w, &t, &w->p[ip[k]], u, w->p, Jp + (size_t)n * k, err)))
                    return st;
        }
    }
    if (ft)
        return s->dfdt ? call_dfdt(s, t, u, p, ft, err) : fd_column(s, w, &t, &t, u, p, ft, err);
    return 0;
}

int rc_system_check_dfdt(const rc_system *s, double t, const double *u, const double *p,
                         double tol, rc_error *err)
{
    if (!s->dfdt)
        return RC_OK;
    if (!s->rhs)
        return RC_ERR(err, RC_ERR_STATE, "the system has no right-hand side");
    int n = s->n, at = 0;
    rc_syswork *w = rc_syswork_create(s);
    double *buf = rc_calloc(3 * (size_t)n, sizeof *buf);
    int st = !w || !buf ? RC_ERR(err, RC_ERR_NOMEM, "out of memory") : 0;
    double *f = buf, *an = buf + n, *fd = buf + 2 * (size_t)n;
    if (!st)
        st = rc_system_eval(s, w, t, u, p, f, NULL, 0, NULL, NULL, an, err);
    if (!st)
        st = fd_column(s, w, &t, &t, u, p, fd, err);
    if (!st) {
        double d = -1, scale = 0, fsize = 1; /* the worst difference, |df/dt|_inf, |f|_inf */
        for (int i = 0; i < n; i++) {
            if (fabs(an[i] - fd[i]) > d) {
                d = fabs(an[i] - fd[i]);
                at = i;
            }
            scale = fmax(scale, fmax(fabs(an[i]), fabs(fd[i])));
            fsize = fmax(fsize, fabs(f[i]));
        }
        double allowed = tol * scale + 1e3 * DBL_EPSILON * fsize / fd_step(t);
        if (!(d <= allowed))
            st = RC_ERR(err, RC_ERR_CONFIG,
                        "the time derivative df/dt disagrees with central differences in t: at "
                        "t = %g, d%s/dt is %.9g and the differences give %.9g (tolerance %.3g)",
                        t, s->state_names[at], an[at], fd[at], allowed);
    }
    free(buf);
    rc_syswork_free(w);
    return st;
}

int rc_system_eval_dpar(const rc_system *s, double t, double dtdp, const double *u, const double *p,
                        int ip, double *col, rc_error *err)
{
    if (!rc_system_has_dpar(s, ip))
        return RC_ERR(err, RC_ERR_STATE, "parameter %d has no total derivative", ip + 1);
    return user_checked(s->dpar(t, dtdp, u, p, ip, col, s->ctx), "the parameter derivative",
                        "is not finite", t, col, s->n, err);
}

int rc_system_eval_points_dpar(const rc_system *s, rc_syswork *w, int m, const double *t,
                               const double *dtdp, const double *y, const double *p, double *f,
                               double *J, int ip, double *col, rc_error *err)
{
    if (!rc_system_has_dpar(s, ip))
        return RC_ERR(err, RC_ERR_STATE, "parameter %d has no total derivative", ip + 1);
    size_t n = (size_t)s->n, nn = n * n;
    if (!s->rhs_dpar || !(s->derivs & RC_DERIV_DFDU)) {
        for (int k = 0; k < m; k++) {
            int st = rc_system_eval(s, w, t[k], y + n * k, p, f + n * k, J + nn * k, 0, NULL,
                                    NULL, NULL, err);
            if (!st)
                st = rc_system_eval_dpar(s, t[k], dtdp[k], y + n * k, p, ip, col + n * k, err);
            if (st)
                return st;
        }
        return 0;
    }
    /* the callbacks in turn, the results' finiteness tested once per array (as
     * points_analytic), and the points rechecked in order only when that fails */
    int k = 0, st = 0;
    for (; k < m; k++)
        if ((st = s->rhs_dpar(t[k], dtdp[k], y + n * k, p, ip, f + n * k, J + nn * k,
                              col + n * k, s->ctx)))
            break;
    if (rc_all_finite(f, n * (size_t)k) && rc_all_finite(J, nn * (size_t)k) &&
        rc_all_finite(col, n * (size_t)k)) {
        if (!st)
            return 0;
    } else {
        for (int i = 0; i < k; i++) {
            if (point_checked(s, t[i], f + n * i, J + nn * i, NULL, 0, NULL, err))
                return 1;
            if (user_checked(0, "the parameter derivative", "is not finite", t[i], col + n * i,
                             s->n, err))
                return 1;
        }
    }
    return user_checked(st, "the right-hand side", "", t[k], NULL, 0, err);
}

/* The checks after an output evaluation at t that returned st: its status, then the finiteness
 * of y[sel[i]] for i < nsel (sel NULL: of y[0..nsel-1]). */
static int outputs_checked(int st, double t, const double *y, const int *sel, int nsel,
                           rc_error *err)
{
    if (st)
        return RC_ERR(err, RC_ERR_USER, "the output function failed (status %d) at t = %g", st,
                      t);
    for (int i = 0; i < nsel; i++)
        if (!isfinite(y[sel ? sel[i] : i]))
            return RC_ERR(err, RC_ERR_NAN, "an output is not finite at t = %g", t);
    return 0;
}

int rc_system_eval_outputs(const rc_system *s, double t, const double *u, const double *p,
                           double *y, rc_error *err)
{
    if (!s->nout) {
        memcpy(y, u, (size_t)s->n * sizeof *y);
        return 0;
    }
    return outputs_checked(s->out_fn(t, u, p, y, s->ctx), t, y, NULL, s->nout, err);
}

int rc_system_eval_outputs_select(const rc_system *s, double t, const double *u, const double *p,
                                  const int *sel, int nsel, double *y, rc_error *err)
{
    if (!s->out_sel)
        return rc_system_eval_outputs(s, t, u, p, y, err);
    return outputs_checked(s->out_sel(t, u, p, sel, nsel, y, s->ctx), t, y, sel, nsel, err);
}

int rc_system_eval_period(const rc_system *s, const double *p, double *period, rc_error *err)
{
    if (!s->period)
        return RC_ERR(err, RC_ERR_STATE, "the system has no forcing period");
    int st = s->period(p, period, s->ctx);
    if (st < 0)
        return RC_ERR(err, RC_ERR_USER, "the forcing-period function asked to stop (status %d)",
                      st);
    if (st > 0) {
        /* recoverable, as for the right-hand side: a corrector that wandered to a negative
         * frequency halves its step */
        RC_ERR(err, RC_ERR_USER,
               "the forcing-period function reported a failure (status %d): is the forcing "
               "frequency zero or negative?",
               st);
        return 1;
    }
    if (!isfinite(*period) || *period <= 0)
        return RC_ERR(err, RC_ERR_ARG,
                      "the forcing period is %g; it must be positive (is the forcing "
                      "frequency zero or negative?)",
                      *period);
    return 0;
}

int rc_system_eval_start(const rc_system *s, double t, const double *p, double *u, rc_error *err)
{
    if (!s->start)
        return RC_ERR(err, RC_ERR_STATE, "the system has no starting guess");
    int st = s->start(t, p, u, s->ctx);
    if (st)
        return RC_ERR(err, RC_ERR_USER, "the starting-guess function failed (status %d)", st);
    if (!rc_all_finite(u, (size_t)s->n))
        return RC_ERR(err, RC_ERR_NAN, "the starting guess is not finite at t = %g", t);
    return 0;
}
