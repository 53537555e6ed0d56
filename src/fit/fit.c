/* fit — model updating and identification with NLopt (see fit.h and doc/fit.md): the handle,
 * its options and its results.
 *
 * The objective is evaluated in normalized coordinates x in [0, 1]^n; everything that depends
 * on the targets (modal analysis with mode matching by MAC, periodic solves, damper laws) is
 * behind rc_fit_eval_model() (fit_eval.c), which maps a full parameter vector to the model's
 * values of all residuals. */
#include "fit_impl.h"

RC_ERROR_ACCESSORS(fit)

/* ---------------------------------------------------------------------------------------------
 * create / free
 * ------------------------------------------------------------------------------------------- */
void rc_fit_free_results(rc_fit *f)
{
    if (f->st)
        for (int s = 0; s < f->nstarts; s++) {
            free(f->st[s].x0);
            free(f->st[s].x);
            free(f->st[s].v0);
            free(f->st[s].v);
        }
    free(f->st);
    f->st = NULL;
    f->nstarts = 0;
    free(f->D);
    free(f->sv);
    f->D = f->sv = NULL;
    if (f->refs)
        for (int i = 0; i < f->nrefs; i++) {
            free(f->refs[i].re);
            free(f->refs[i].im);
        }
    free(f->refs);
    f->refs = NULL;
    f->nrefs = 0;
    free(f->macw);
    free(f->cand);
    f->macw = NULL;
    f->cand = NULL;
    f->ran = 0;
}

void rc_fit_free(rc_fit *f)
{
    if (!f)
        return;
    rc_fit_free_results(f);
    for (int i = 0; i < f->nfree; i++) {
        free((char *)f->fp[i].name);
        free((int *)f->fp[i].tied);
        free((double *)f->fp[i].tied_start);
    }
    free(f->fp);
    for (int i = 0; i < f->nt; i++) {
        free(f->t[i].name);
        free(f->t[i].mode_text);
        free(f->t[i].output);
        free(f->t[i].vel);
        free(f->t[i].force);
        rc_cont_free(f->t[i].c);
    }
    free(f->t);
    free(f->res);
    for (int i = 0; i < f->nrk; i++) {
        free(f->rk_key[i]);
        free(f->rk_val[i]);
    }
    free(f->rk_key);
    free(f->rk_val);
    rc_modal_free(f->modal);
    rc_vehicle_work_free(f->vw);
    free(f->p0);
    free(f->p);
    free(f->y);
    free(f->r);
    free(f->th);
    free(f->xw);
    free(f->xg);
    free(f);
}

rc_fit *rc_fit_create(rc_vehicle *v)
{
    if (!v)
        return NULL;
    rc_fit *f = rc_calloc(1, sizeof *f);
    if (!f)
        return NULL;
    f->v = v;
    f->sys = rc_vehicle_system(v);
    f->npar = rc_system_npar(f->sys);
    f->nq = rc_vehicle_nq(v);
    snprintf(f->alg, sizeof f->alg, "LN_BOBYQA");
    f->polish[0] = '\0';
    snprintf(f->local, sizeof f->local, "LN_BOBYQA");
    f->maxeval = 2000;
    f->polish_maxeval = 0; /* 0: as maxeval */
    f->starts = 1;
    f->unident_error = 1;
    f->maxtime = 0;
    f->xtol = 1e-7;
    f->ftol_rel = 0;
    f->ftol_abs = 0;
    f->step0 = 0.1;
    f->starts_tol = 1e-3;
    f->rank_tol = 1e-6;
    f->fd_step = 1e-4;
    f->mac_min = 0.5;
    size_t np = (size_t)f->npar + 1;
    f->p0 = rc_calloc(np, sizeof(double));
    f->p = rc_calloc(np, sizeof(double));
    f->modal = rc_modal_create(v);
    f->vw = rc_vehicle_work_create(v);
    if (!f->p0 || !f->p || !f->modal || !f->vw) {
        rc_fit_free(f);
        return NULL;
    }
    return f;
}

/* ---------------------------------------------------------------------------------------------
 * parsing helpers
 * ------------------------------------------------------------------------------------------- */
const char *rc_fit_trimmed(const char *s, char *buf, size_t len)
{
    while (isspace((unsigned char)*s))
        s++;
    snprintf(buf, len, "%s", s);
    size_t n = strlen(buf);
    while (n > 0 && isspace((unsigned char)buf[n - 1]))
        buf[--n] = '\0';
    return buf;
}

int rc_fit_parse_num(const char *v, double *out)
{
    return rc_conf_parse_number(v, out);
}

int rc_fit_parse_int(const char *v, int *out)
{
    double d;
    if (rc_conf_parse_number(v, &d) || d != floor(d) || fabs(d) > 1e9)
        return -1;
    *out = (int)d;
    return 0;
}

int rc_fit_word_index(const char *v, const char *const *words)
{
    char b[256];
    rc_fit_trimmed(v, b, sizeof b);
    for (int i = 0; words[i]; i++)
        if (!rc_strcasecmp(b, words[i]))
            return i;
    return -1;
}

void rc_fit_words_list(const char *const *words, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int i = 0; words[i] && k < len; i++)
        k += (size_t)snprintf(buf + k, len - k, "%s%s", i ? ", " : "", words[i]);
}

/* an NLopt algorithm by name (case-insensitive), or -1 */
int rc_fit_algorithm_of(const char *name)
{
    char b[64];
    size_t n = strlen(name);
    if (n == 0 || n >= sizeof b)
        return -1;
    for (size_t i = 0; i <= n; i++)
        b[i] = (char)toupper((unsigned char)name[i]);
    return (int)nlopt_algorithm_from_string(b);
}

int rc_fit_needs_local(int a)
{
    return a == NLOPT_G_MLSL || a == NLOPT_G_MLSL_LDS || a == NLOPT_GN_MLSL ||
           a == NLOPT_GN_MLSL_LDS || a == NLOPT_GD_MLSL || a == NLOPT_GD_MLSL_LDS ||
           a == NLOPT_AUGLAG || a == NLOPT_AUGLAG_EQ || a == NLOPT_LD_AUGLAG ||
           a == NLOPT_LN_AUGLAG || a == NLOPT_LD_AUGLAG_EQ || a == NLOPT_LN_AUGLAG_EQ;
}

int rc_fit_is_global(int a)
{
    const char *s = nlopt_algorithm_to_string((nlopt_algorithm)a);
    return s && s[0] == 'G';
}

static int set_alg(char *dst, size_t len, const char *key, const char *v, char *msg, size_t ml,
                   int allow_none)
{
    char b[64];
    rc_fit_trimmed(v, b, sizeof b);
    if (allow_none && (!*b || !rc_strcasecmp(b, "none"))) {
        dst[0] = '\0';
        return 0;
    }
    if (rc_fit_algorithm_of(b) < 0) {
        snprintf(msg, ml,
                 "%s = '%s' is not an NLopt algorithm (its NLopt name, e.g. LN_BOBYQA, "
                 "LN_COBYLA, LN_SBPLX, LN_NELDERMEAD, GN_DIRECT_L, GN_CRS2_LM, GN_ISRES%s)",
                 key, b, allow_none ? "; or none" : "");
        return -1;
    }
    for (size_t i = 0; b[i]; i++)
        b[i] = (char)toupper((unsigned char)b[i]);
    snprintf(dst, len, "%s", b);
    return 0;
}

/* One [fit] key; msg receives the reason on failure. */
int rc_fit_option(rc_fit *f, const char *key, const char *v, char *msg, size_t ml)
{
#define IS(k) (!rc_strcasecmp(key, (k)))
    double d;
    int n;
    if (IS("model")) {
        snprintf(msg, ml, "model can only be given in the fit file");
        return -1;
    }
    if (IS("algorithm"))
        return set_alg(f->alg, sizeof f->alg, key, v, msg, ml, 0);
    if (IS("polish"))
        return set_alg(f->polish, sizeof f->polish, key, v, msg, ml, 1);
    if (IS("local"))
        return set_alg(f->local, sizeof f->local, key, v, msg, ml, 0);
    if (IS("maxeval") || IS("polish_maxeval") || IS("starts")) {
        if (rc_fit_parse_int(v, &n) || n < (IS("polish_maxeval") ? 0 : 1)) {
            snprintf(msg, ml, "%s = '%s' must be an integer >= %d", key, v,
                     IS("polish_maxeval") ? 0 : 1);
            return -1;
        }
        if (IS("starts") && n > 1000) {
            snprintf(msg, ml, "starts = %d: at most 1000", n);
            return -1;
        }
        *(IS("maxeval") ? &f->maxeval : IS("starts") ? &f->starts : &f->polish_maxeval) = n;
        return 0;
    }
    if (IS("unidentifiable")) {
        static const char *const w[] = {"error", "warn", NULL};
        int k = rc_fit_word_index(v, w);
        if (k < 0) {
            snprintf(msg, ml, "unidentifiable = '%s' is not error or warn", v);
            return -1;
        }
        f->unident_error = k == 0;
        return 0;
    }
    struct {
        const char *k;
        double *dst;
        int allow_zero;
        double max;
    } nums[] = {{"maxtime", &f->maxtime, 1, INFINITY}, {"xtol", &f->xtol, 1, 1},
                {"ftol_rel", &f->ftol_rel, 1, 1},      {"ftol_abs", &f->ftol_abs, 1, INFINITY},
                {"initial_step", &f->step0, 0, 1},     {"starts_tol", &f->starts_tol, 0, 1},
                {"rank_tol", &f->rank_tol, 0, 1},      {"fd_step", &f->fd_step, 0, 0.1},
                {"mac_min", &f->mac_min, 1, 1}};
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++)
        if (IS(nums[i].k)) {
            if (rc_fit_parse_num(v, &d) || (nums[i].allow_zero ? d < 0 : d <= 0) || d > nums[i].max) {
                if (isinf(nums[i].max))
                    snprintf(msg, ml, "%s = '%s' must be a number %s 0", key, v,
                             nums[i].allow_zero ? ">=" : ">");
                else
                    snprintf(msg, ml, "%s = '%s' must be a number in %s0, %g]", key, v,
                             nums[i].allow_zero ? "[" : "(", nums[i].max);
                return -1;
            }
            *nums[i].dst = d;
            return 0;
        }
    snprintf(msg, ml, "unknown key '%s' of [fit]", key);
    return -1;
#undef IS
}

int rc_fit_set(rc_fit *f, const char *key, const char *value)
{
    if (!f || !key || !value)
        return RC_ERR_ARG;
    char msg[RC_ERRMSG_MAX];
    if (rc_fit_option(f, key, value, msg, sizeof msg))
        return RC_ERR(&f->err, RC_ERR_CONFIG, "%s", msg);
    return RC_OK;
}

int rc_fit_add_run_key(rc_fit *f, const char *key, const char *value)
{
    if (!f || !key || !value)
        return RC_ERR_ARG;
    /* validate it now, on a throwaway continuation */
    rc_cont *c = rc_cont_create(f->sys);
    if (!c)
        return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
    int st = rc_cont_set(c, key, value);
    if (st) {
        RC_ERR(&f->err, st, "%s", rc_errmsg(c));
        rc_cont_free(c);
        return st;
    }
    rc_cont_free(c);
    if (f->nrk == f->caprk) {
        int cap = f->caprk ? 2 * f->caprk : 16;
        char **k = realloc(f->rk_key, sizeof(char *) * (size_t)cap);
        if (!k)
            return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        f->rk_key = k;
        char **v = realloc(f->rk_val, sizeof(char *) * (size_t)cap);
        if (!v)
            return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        f->rk_val = v;
        f->caprk = cap;
    }
    f->rk_key[f->nrk] = rc_strdup(key);
    f->rk_val[f->nrk] = rc_strdup(value);
    if (!f->rk_key[f->nrk] || !f->rk_val[f->nrk])
        return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
    f->nrk++;
    return RC_OK;
}

int rc_fit_set_progress(rc_fit *f, rc_fit_progress_fn fn, void *ctx)
{
    if (!f)
        return RC_ERR_ARG;
    f->progress = fn;
    f->progress_ctx = ctx;
    return RC_OK;
}

/* ---------------------------------------------------------------------------------------------
 * results
 * ------------------------------------------------------------------------------------------- */
int rc_fit_nfree(const rc_fit *f)
{
    return f ? f->nfree : 0;
}
const rc_fit_param *rc_fit_param_get(const rc_fit *f, int i)
{
    return f && i >= 0 && i < f->nfree ? &f->fp[i] : NULL;
}
int rc_fit_nresid(const rc_fit *f)
{
    return f ? f->nres : 0;
}
const rc_fit_resid *rc_fit_resid_get(const rc_fit *f, int i)
{
    return f && i >= 0 && i < f->nres ? &f->res[i] : NULL;
}
int rc_fit_nstarts(const rc_fit *f)
{
    return f && f->ran ? f->nstarts : 0;
}
const rc_fit_start *rc_fit_start_get(const rc_fit *f, int i)
{
    if (!f || !f->ran || i < 0 || i >= f->nstarts)
        return NULL;
    fstart *sp = &f->st[i];
    sp->pub.x0 = sp->v0;
    sp->pub.x = sp->v;
    sp->pub.objective = sp->obj;
    sp->pub.result = sp->result;
    sp->pub.evaluations = sp->evals;
    sp->pub.same = sp->same;
    return &sp->pub;
}
int rc_fit_noptima(const rc_fit *f)
{
    return f && f->ran ? f->noptima : 0;
}
double rc_fit_objective_start(const rc_fit *f)
{
    return f ? f->obj0 : NAN;
}
double rc_fit_objective(const rc_fit *f)
{
    return f && f->ran ? f->obj : NAN;
}
int rc_fit_evaluations(const rc_fit *f)
{
    return f ? f->evals : 0;
}
int rc_fit_nlopt_result(const rc_fit *f)
{
    return f ? f->result : 0;
}
const char *rc_fit_algorithm_str(const rc_fit *f)
{
    if (!f)
        return "";
    rc_fit *m = (rc_fit *)f;
    snprintf(m->algstr, sizeof m->algstr, "%s%s%s%s%s", f->alg,
             rc_fit_needs_local(rc_fit_algorithm_of(f->alg)) ? " (local " : "",
             rc_fit_needs_local(rc_fit_algorithm_of(f->alg)) ? f->local : "",
             rc_fit_needs_local(rc_fit_algorithm_of(f->alg)) ? ")" : "", "");
    size_t k = strlen(m->algstr);
    if (*f->polish)
        snprintf(m->algstr + k, sizeof m->algstr - k, " then %s", f->polish);
    return m->algstr;
}
const double *rc_fit_sensitivity(const rc_fit *f)
{
    return f && f->ran ? f->D : NULL;
}
const double *rc_fit_singular_values(const rc_fit *f)
{
    return f && f->ran ? f->sv : NULL;
}
double rc_fit_condition(const rc_fit *f)
{
    return f && f->ran ? f->cond : NAN;
}
int rc_fit_sigma_scaled(const rc_fit *f)
{
    return f ? f->sigma_scaled : 0;
}

int rc_fit_get_pars(const rc_fit *f, double *p)
{
    if (!f || !p || !f->ran)
        return RC_ERR_ARG;
    memcpy(p, f->p0, sizeof(double) * (size_t)f->npar);
    for (int i = 0; i < f->nfree; i++) {
        const rc_fit_param *q = &f->fp[i];
        p[q->par] = q->value;
        for (int k = 0; k < q->ntied; k++)
            p[q->tied[k]] = q->tied_start[k] * (q->value / q->start);
    }
    return RC_OK;
}
