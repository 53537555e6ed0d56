/* fit — model updating and identification with NLopt (see fit.h and doc/fit.md).
 *
 * The objective is evaluated in normalized coordinates x in [0, 1]^n; everything that depends
 * on the targets (modal analysis with mode matching by MAC, periodic solves, damper laws) is
 * behind eval_model(), which maps a full parameter vector to the model's values of all
 * residuals. */
#include "fit.h"
#include "../io/io.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <nlopt.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../cont/cont.h"
#include "../la/la.h"
#include "../modal/modal.h"

/* ---------------------------------------------------------------------------------------------
 * keys
 * ------------------------------------------------------------------------------------------- */
#define FIT_KEYS(X)                                                                                \
    X("model")                                                                                     \
    X("algorithm") X("polish") X("local") X("maxeval") X("polish_maxeval") X("maxtime") X("xtol")  \
        X("ftol_rel") X("ftol_abs") X("initial_step") X("starts") X("starts_tol")                  \
            X("unidentifiable") X("rank_tol") X("fd_step") X("mac_min")
#define FREE_KEYS(X) X("lower") X("upper") X("scale") X("tied")
#define TARGET_KEYS(X)                                                                             \
    X("type")                                                                                      \
    X("mode") X("index") X("modes") X("value") X("sigma") X("weight") X("output") X("measure")     \
        X("parameter") X("at") X("method") X("element") X("velocities") X("forces")                \
            X("deflection")

#define AS_FIT(k)    "fit." k,
#define AS_FREE(k)   "free." k,
#define AS_TARGET(k) "target." k,
static const char *const all_keys[] = {FIT_KEYS(AS_FIT) FREE_KEYS(AS_FREE) TARGET_KEYS(AS_TARGET)
                                           NULL};
static const char *const fit_keys[] = {FIT_KEYS(AS_FIT) NULL};
static const char *const free_keys[] = {FREE_KEYS(AS_FREE) NULL};
static const char *const target_keys[] = {TARGET_KEYS(AS_TARGET) NULL};

const char *const *rc_fit_keys(void)
{
    return all_keys;
}
const char *const *rc_fit_fit_keys(void)
{
    return fit_keys;
}
const char *const *rc_fit_free_keys(void)
{
    return free_keys;
}
const char *const *rc_fit_target_keys(void)
{
    return target_keys;
}

int rc_fit_is_key(const char *key)
{
    for (int i = 0; key && fit_keys[i]; i++)
        if (!rc_strcasecmp(fit_keys[i] + 4, key))
            return 1;
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * structures
 * ------------------------------------------------------------------------------------------- */
enum { MEAS_MAX, MEAS_MIN, MEAS_RMS, MEAS_WRMS, MEAS_AMPLITUDE, MEAS_RANGE };
static const char *const measure_words[] = {"max",       "min",   "rms", "wrms",
                                            "amplitude", "range", NULL};
static const char *const type_words[] = {"frequency", "damped_frequency", "damping",
                                         "response",  "damper",           NULL};
enum { METHOD_SOLVE, METHOD_CONT };

typedef struct fref {
    int kind;        /* RC_MODES_* */
    int start_index; /* index among the modes at the start */
    int oscillatory; /* damped: a complex pair at the start */
    double *re, *im; /* start shape (im NULL for undamped) */
    char name[128];  /* name at the start */
    int cur;         /* matched mode at the last evaluation */
    double mac;      /* its MAC */
} fref;

typedef struct ftarget {
    char *name;
    int line, type;
    int kind;        /* modes: RC_MODES_UNDAMPED / DAMPED */
    char *mode_text; /* mode selection by name, or NULL */
    int index;       /* 1-based index, or 0 */
    int sel_line;    /* line of the selection key */
    int ref;         /* reference mode */
    char *output;    /* response */
    int measure, method, ipar;
    double at;
    int mon[2]; /* monitor indices (max, min for amplitude/range) */
    int elem;   /* damper */
    double defl;
    int npts;
    double *vel, *force;
    double value, sigma, weight;
    int has_sigma;
    int r0; /* first residual */
} ftarget;

typedef struct fstart {
    double *x0, *x; /* normalized */
    double *v0, *v; /* in the parameters' units */
    double obj;
    int result, evals, same;
    rc_fit_start pub; /* the view handed out by rc_fit_start_get */
} fstart;

struct rc_fit {
    rc_error err;
    rc_vehicle *v;
    rc_system *sys;
    int npar, nq;
    char path[4096]; /* the fit file */
    /* options */
    char alg[64], polish[64], local[64];
    int maxeval, polish_maxeval, starts, unident_error;
    double maxtime, xtol, ftol_rel, ftol_abs, step0, starts_tol, rank_tol, fd_step, mac_min;
    /* free parameters */
    int nfree, capfree;
    rc_fit_param *fp;
    /* targets */
    int nt, capt;
    ftarget *t;
    int nres;
    rc_fit_resid *res;
    int any_modal;
    /* run keys for the response continuations */
    int nrk, caprk;
    char **rk_key, **rk_val;
    /* progress */
    rc_fit_progress_fn progress;
    void *progress_ctx;
    /* work */
    rc_modal *modal;
    rc_vehicle_work *vw;
    fref *refs;
    int nrefs;
    double *p0, *p, *y, *r, *th, *xw, *xg;
    double *macw; /* nrefs x ncandidates */
    int *cand;
    /* run state */
    nlopt_opt opt; /* the running optimizer (for force_stop) */
    int cur_start, cur_stage, evals, failed, stopped;
    double best_obj;
    /* results */
    int ran, nstarts, best, noptima, result;
    fstart *st;
    double obj0, obj;
    double *D, *sv, cond;
    int sigma_scaled;
    char algstr[160];
};

RC_ERROR_ACCESSORS(fit)

/* ---------------------------------------------------------------------------------------------
 * create / free
 * ------------------------------------------------------------------------------------------- */
static void free_results(rc_fit *f)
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
    free_results(f);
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
static const char *trimmed(const char *s, char *buf, size_t len)
{
    while (isspace((unsigned char)*s))
        s++;
    snprintf(buf, len, "%s", s);
    size_t n = strlen(buf);
    while (n > 0 && isspace((unsigned char)buf[n - 1]))
        buf[--n] = '\0';
    return buf;
}

static int parse_num(const char *v, double *out)
{
    return rc_conf_parse_number(v, out);
}

static int parse_int(const char *v, int *out)
{
    double d;
    if (rc_conf_parse_number(v, &d) || d != floor(d) || fabs(d) > 1e9)
        return -1;
    *out = (int)d;
    return 0;
}

static int word_index(const char *v, const char *const *words)
{
    char b[256];
    trimmed(v, b, sizeof b);
    for (int i = 0; words[i]; i++)
        if (!rc_strcasecmp(b, words[i]))
            return i;
    return -1;
}

static void words_list(const char *const *words, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int i = 0; words[i] && k < len; i++)
        k += (size_t)snprintf(buf + k, len - k, "%s%s", i ? ", " : "", words[i]);
}

/* an NLopt algorithm by name (case-insensitive), or -1 */
static int algorithm_of(const char *name)
{
    char b[64];
    size_t n = strlen(name);
    if (n == 0 || n >= sizeof b)
        return -1;
    for (size_t i = 0; i <= n; i++)
        b[i] = (char)toupper((unsigned char)name[i]);
    return (int)nlopt_algorithm_from_string(b);
}

static int needs_local(int a)
{
    return a == NLOPT_G_MLSL || a == NLOPT_G_MLSL_LDS || a == NLOPT_GN_MLSL ||
           a == NLOPT_GN_MLSL_LDS || a == NLOPT_GD_MLSL || a == NLOPT_GD_MLSL_LDS ||
           a == NLOPT_AUGLAG || a == NLOPT_AUGLAG_EQ || a == NLOPT_LD_AUGLAG ||
           a == NLOPT_LN_AUGLAG || a == NLOPT_LD_AUGLAG_EQ || a == NLOPT_LN_AUGLAG_EQ;
}

static int is_global(int a)
{
    const char *s = nlopt_algorithm_to_string((nlopt_algorithm)a);
    return s && s[0] == 'G';
}

static int set_alg(char *dst, size_t len, const char *key, const char *v, char *msg, size_t ml,
                   int allow_none)
{
    char b[64];
    trimmed(v, b, sizeof b);
    if (allow_none && (!*b || !rc_strcasecmp(b, "none"))) {
        dst[0] = '\0';
        return 0;
    }
    if (algorithm_of(b) < 0) {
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
static int fit_key(rc_fit *f, const char *key, const char *v, char *msg, size_t ml)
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
        if (parse_int(v, &n) || n < (IS("polish_maxeval") ? 0 : 1)) {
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
        int k = word_index(v, w);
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
            if (parse_num(v, &d) || (nums[i].allow_zero ? d < 0 : d <= 0) || d > nums[i].max) {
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
    if (fit_key(f, key, value, msg, sizeof msg))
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
 * reading
 * ------------------------------------------------------------------------------------------- */
int rc_fit_model_path(rc_conf *conf, char *path, size_t len, rc_error *err)
{
    if (!conf || !path)
        return RC_ERR_ARG;
    rc_conf_sec *fs = rc_conf_find(conf, "fit", NULL);
    rc_conf_kv *kv = fs ? rc_conf_get(fs, "model") : NULL;
    int here = rc_vehicle_is_vehicle_file(conf) || rc_conf_count(conf, "system") > 0;
    if (kv && here)
        return RC_ERR(err, RC_ERR_CONFIG,
                      "%s:%d: [fit]: model = %s, but this file describes a model itself ([body] "
                      "sections): give one or the other",
                      conf->path, kv->line, kv->value);
    if (!kv) {
        if (!here)
            return RC_ERR(err, RC_ERR_CONFIG,
                          "%s:%d: %s: no model: give [fit] model = FILE.ini (a vehicle model) or "
                          "put the fit sections into the model file",
                          conf->path, fs ? fs->line : 1, fs ? "[fit]" : "the file");
        snprintf(path, len, "%s", conf->path);
        return RC_OK;
    }
    char b[4096];
    trimmed(kv->value, b, sizeof b);
    if (!*b)
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: [fit]: model is empty", conf->path, kv->line);
    if (b[0] == '/') {
        snprintf(path, len, "%s", b);
    } else {
        const char *slash = strrchr(conf->path, '/');
        if (slash)
            snprintf(path, len, "%.*s/%s", (int)(slash - conf->path), conf->path, b);
        else
            snprintf(path, len, "%s", b);
    }
    if (access(path, R_OK))
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: [fit]: model = %s: cannot read %s (%s)",
                      conf->path, kv->line, b, path, strerror(errno));
    return RC_OK;
}

static int conf_fail(rc_fit *f, rc_conf *c, const rc_conf_sec *s, const rc_conf_kv *kv,
                     const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
static int conf_fail(rc_fit *f, rc_conf *c, const rc_conf_sec *s, const rc_conf_kv *kv,
                     const char *fmt, ...)
{
    char msg[RC_ERRMSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    rc_conf_error(c, s, kv, RC_ERR_CONFIG, "%s", msg);
    return rc_error_copy(&f->err, &c->err);
}

/* The section's keys must be among words (each "type.key"). */
static int check_keys(rc_fit *f, rc_conf *c, rc_conf_sec *s, const char *const *keys)
{
    for (int i = 0; i < s->nkv; i++) {
        int ok = 0;
        for (int k = 0; keys[k] && !ok; k++) {
            const char *dot = strchr(keys[k], '.');
            ok = !rc_strcasecmp(dot + 1, s->kv[i].key);
        }
        if (!ok) {
            char list[1024];
            size_t n = 0;
            list[0] = '\0';
            for (int k = 0; keys[k] && n < sizeof list; k++)
                n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", k ? ", " : "",
                                      strchr(keys[k], '.') + 1);
            return conf_fail(f, c, s, &s->kv[i], "unknown key '%s' (keys: %s)", s->kv[i].key, list);
        }
    }
    return RC_OK;
}

static int read_fit_section(rc_fit *f, rc_conf *c)
{
    int n = rc_conf_count(c, "fit");
    rc_conf_sec *s = rc_conf_find(c, "fit", NULL);
    if (!s)
        return RC_OK;
    if (n > 1) {
        for (int i = 0; i < c->nsec; i++)
            if (!rc_strcasecmp(c->sec[i].type, "fit") && &c->sec[i] != s)
                return conf_fail(f, c, &c->sec[i], NULL, "only one [fit] section is allowed");
    }
    if (*s->name)
        return conf_fail(f, c, s, NULL, "[fit] takes no name");
    int st = check_keys(f, c, s, fit_keys);
    if (st)
        return st;
    for (int i = 0; i < s->nkv; i++) {
        rc_conf_kv *kv = rc_conf_get(s, s->kv[i].key);
        if (!rc_strcasecmp(kv->key, "model"))
            continue; /* rc_fit_model_path */
        char msg[RC_ERRMSG_MAX];
        if (fit_key(f, kv->key, kv->value, msg, sizeof msg))
            return conf_fail(f, c, s, kv, "%s", msg);
    }
    return RC_OK;
}

static int read_free(rc_fit *f, rc_conf *c, rc_conf_sec *s)
{
    int st = check_keys(f, c, s, free_keys);
    if (st)
        return st;
    if (!*s->name)
        return conf_fail(f, c, s, NULL, "a free parameter needs its name: [free NAME]");
    int ip = rc_system_find_par(f->sys, s->name);
    if (ip < 0)
        return conf_fail(f, c, s, NULL, "'%s' is not a parameter of the model", s->name);
    for (int i = 0; i < f->nfree; i++)
        if (f->fp[i].par == ip)
            return conf_fail(f, c, s, NULL, "parameter '%s' is already free (line %d)", s->name,
                             f->fp[i].line);
    if (f->nfree == f->capfree) {
        int cap = f->capfree ? 2 * f->capfree : 8;
        rc_fit_param *fp = realloc(f->fp, sizeof *fp * (size_t)cap);
        if (!fp)
            return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        f->fp = fp;
        f->capfree = cap;
    }
    rc_fit_param *q = &f->fp[f->nfree];
    memset(q, 0, sizeof *q);
    q->par = ip;
    q->line = s->line;
    q->sigma = NAN;
    q->name = rc_strdup(rc_system_par_name(f->sys, ip));
    if (!q->name)
        return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
    f->nfree++;
    rc_conf_kv *klo = rc_conf_get(s, "lower"), *khi = rc_conf_get(s, "upper");
    if (!klo || !khi)
        return conf_fail(f, c, s, NULL,
                         "a free parameter needs bounds: missing key '%s' (lower and upper, "
                         "in the parameter's unit)",
                         klo ? "upper" : "lower");
    if (parse_num(klo->value, &q->lower))
        return conf_fail(f, c, s, klo, "lower = '%s' is not a number", klo->value);
    if (parse_num(khi->value, &q->upper))
        return conf_fail(f, c, s, khi, "upper = '%s' is not a number", khi->value);
    if (!(q->lower < q->upper))
        return conf_fail(f, c, s, khi, "lower = %g must be less than upper = %g", q->lower,
                         q->upper);
    rc_conf_kv *ks = rc_conf_get(s, "scale");
    if (ks) {
        static const char *const w[] = {"linear", "log", NULL};
        int k = word_index(ks->value, w);
        if (k < 0)
            return conf_fail(f, c, s, ks, "scale = '%s' is not linear or log", ks->value);
        q->log = k;
        if (q->log && !(q->lower > 0))
            return conf_fail(f, c, s, klo, "scale = log needs lower > 0 (got %g)", q->lower);
    }
    rc_conf_kv *kt = rc_conf_get(s, "tied");
    if (kt) {
        int *tied = rc_calloc((size_t)f->npar + 1, sizeof(int));
        if (!tied)
            return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        q->tied = tied;
        q->tied_start = rc_calloc((size_t)f->npar + 1, sizeof(double));
        if (!q->tied_start)
            return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        const char *p = kt->value;
        while (*p) {
            while (*p == ',' || isspace((unsigned char)*p))
                p++;
            if (!*p)
                break;
            size_t len = strcspn(p, ", \t");
            char nm[256];
            snprintf(nm, sizeof nm, "%.*s", (int)len, p);
            p += len;
            int it = rc_system_find_par(f->sys, nm);
            if (it < 0)
                return conf_fail(f, c, s, kt, "tied: '%s' is not a parameter of the model", nm);
            if (it == ip)
                return conf_fail(f, c, s, kt, "tied: '%s' is the free parameter itself", nm);
            for (int k = 0; k < q->ntied; k++)
                if (tied[k] == it)
                    return conf_fail(f, c, s, kt, "tied: '%s' is listed twice", nm);
            if (q->ntied >= f->npar)
                return conf_fail(f, c, s, kt, "tied: too many parameters");
            tied[q->ntied++] = it;
        }
        if (!q->ntied)
            return conf_fail(f, c, s, kt, "tied: no parameters");
    }
    return RC_OK;
}

static int read_target(rc_fit *f, rc_conf *c, rc_conf_sec *s)
{
    int st = check_keys(f, c, s, target_keys);
    if (st)
        return st;
    if (!*s->name)
        return conf_fail(f, c, s, NULL, "a target needs a name: [target NAME]");
    if (f->nt == f->capt) {
        int cap = f->capt ? 2 * f->capt : 8;
        ftarget *t = realloc(f->t, sizeof *t * (size_t)cap);
        if (!t)
            return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        f->t = t;
        f->capt = cap;
    }
    ftarget *t = &f->t[f->nt++];
    memset(t, 0, sizeof *t);
    t->line = s->line;
    t->weight = 1;
    t->ref = -1;
    t->elem = -1;
    t->ipar = -1;
    t->name = rc_strdup(s->name);
    if (!t->name)
        return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
    char wl[256];
    rc_conf_kv *kt = rc_conf_get(s, "type");
    if (!kt) {
        words_list(type_words, wl, sizeof wl);
        return conf_fail(f, c, s, NULL, "missing key 'type' (%s)", wl);
    }
    t->type = word_index(kt->value, type_words);
    if (t->type < 0) {
        words_list(type_words, wl, sizeof wl);
        return conf_fail(f, c, s, kt, "type = '%s' is not one of %s", kt->value, wl);
    }
    int modal = t->type <= RC_FIT_DAMPING;
    /* keys that belong to other types */
    static const char *const mode_only[] = {"mode", "index", "modes", NULL};
    static const char *const resp_only[] = {"output", "measure", "parameter", "at", "method", NULL};
    static const char *const damp_only[] = {"element", "velocities", "forces", "deflection", NULL};
    const char *const *lists[3] = {mode_only, resp_only, damp_only};
    int mine = modal ? 0 : t->type == RC_FIT_RESPONSE ? 1 : 2;
    for (int l = 0; l < 3; l++)
        for (int k = 0; l != mine && lists[l][k]; k++) {
            rc_conf_kv *kv = rc_conf_get(s, lists[l][k]);
            if (kv)
                return conf_fail(f, c, s, kv, "%s is not a key of a %s target", kv->key,
                                 type_words[t->type]);
        }
    rc_conf_kv *kw = rc_conf_get(s, "weight");
    if (kw && (parse_num(kw->value, &t->weight) || !(t->weight > 0)))
        return conf_fail(f, c, s, kw, "weight = '%s' must be a positive number", kw->value);
    rc_conf_kv *ksg = rc_conf_get(s, "sigma");
    if (ksg) {
        if (parse_num(ksg->value, &t->sigma) || !(t->sigma > 0))
            return conf_fail(f, c, s, ksg, "sigma = '%s' must be a positive number", ksg->value);
        t->has_sigma = 1;
    }
    rc_conf_kv *kv = rc_conf_get(s, "value");
    if (t->type != RC_FIT_DAMPER) {
        if (!kv)
            return conf_fail(f, c, s, NULL, "missing key 'value' (the measured %s)",
                             t->type == RC_FIT_DAMPING    ? "damping ratio"
                             : t->type == RC_FIT_RESPONSE ? "value of the monitor"
                                                          : "frequency in Hz");
        if (parse_num(kv->value, &t->value))
            return conf_fail(f, c, s, kv, "value = '%s' is not a number", kv->value);
        if (!t->has_sigma && t->value == 0)
            return conf_fail(f, c, s, kv,
                             "value = 0: give sigma (residuals are relative to the value "
                             "otherwise)");
        if (!t->has_sigma)
            t->sigma = fabs(t->value);
        if (t->type <= RC_FIT_DAMPED_FREQ && !(t->value > 0))
            return conf_fail(f, c, s, kv, "value = %g: a frequency must be positive", t->value);
    } else if (kv) {
        return conf_fail(f, c, s, kv,
                         "a damper target takes its values from 'forces' (and 'velocities')");
    }
    if (modal) {
        rc_conf_kv *km = rc_conf_get(s, "mode"), *ki = rc_conf_get(s, "index");
        if (km && ki)
            return conf_fail(f, c, s, ki, "give mode (a name) or index, not both");
        if (!km && !ki)
            return conf_fail(f, c, s, NULL,
                             "missing key 'mode' (the mode's name at the start, e.g. carbody "
                             "bounce) or 'index' (its number in ascending frequency)");
        if (km) {
            char b[256];
            trimmed(km->value, b, sizeof b);
            if (!*b)
                return conf_fail(f, c, s, km, "mode is empty");
            t->mode_text = rc_strdup(b);
            if (!t->mode_text)
                return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
            t->sel_line = km->line;
        } else {
            if (parse_int(ki->value, &t->index) || t->index < 1)
                return conf_fail(f, c, s, ki, "index = '%s' must be a positive integer", ki->value);
            t->sel_line = ki->line;
        }
        t->kind = t->type == RC_FIT_FREQUENCY ? RC_MODES_UNDAMPED : RC_MODES_DAMPED;
        rc_conf_kv *kk = rc_conf_get(s, "modes");
        if (kk) {
            static const char *const w[] = {"undamped", "damped", NULL};
            int k = word_index(kk->value, w);
            if (k < 0)
                return conf_fail(f, c, s, kk, "modes = '%s' is not undamped or damped", kk->value);
            if (t->type != RC_FIT_FREQUENCY && k == RC_MODES_UNDAMPED)
                return conf_fail(f, c, s, kk,
                                 "modes = undamped: a %s target needs the damped modes",
                                 type_words[t->type]);
            t->kind = k;
        }
        if (t->type == RC_FIT_DAMPING && !(t->value >= 0 && t->value < 1))
            return conf_fail(f, c, s, kv, "value = %g: a damping ratio lies in [0, 1)", t->value);
        t->npts = 1;
        f->any_modal = 1;
    } else if (t->type == RC_FIT_RESPONSE) {
        if (!rc_system_is_forced(f->sys))
            return conf_fail(f, c, s, NULL,
                             "a response target needs a forced model (an [input] section)");
        rc_conf_kv *ko = rc_conf_get(s, "output");
        if (!ko)
            return conf_fail(f, c, s, NULL, "missing key 'output' (an [output] of the model)");
        char b[256];
        trimmed(ko->value, b, sizeof b);
        int io = -1;
        for (int i = 0; i < rc_system_nout(f->sys); i++)
            if (!rc_strcasecmp(rc_system_output_name(f->sys, i), b))
                io = i;
        if (io < 0) {
            char list[1024];
            size_t n = 0;
            list[0] = '\0';
            for (int i = 0; i < rc_system_nout(f->sys) && n < sizeof list; i++)
                n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", i ? ", " : "",
                                      rc_system_output_name(f->sys, i));
            return conf_fail(f, c, s, ko, "output = '%s' is not an output of the model (%s)", b,
                             *list ? list : "it has none");
        }
        t->output = rc_strdup(rc_system_output_name(f->sys, io));
        if (!t->output)
            return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        t->measure = MEAS_MAX;
        rc_conf_kv *kme = rc_conf_get(s, "measure");
        if (kme) {
            t->measure = word_index(kme->value, measure_words);
            if (t->measure < 0) {
                words_list(measure_words, wl, sizeof wl);
                return conf_fail(f, c, s, kme, "measure = '%s' is not one of %s", kme->value, wl);
            }
            if (t->measure == MEAS_WRMS && !rc_system_output_weighted(f->sys, io))
                return conf_fail(f, c, s, kme,
                                 "measure = wrms: output '%s' has no frequency weighting", b);
        }
        rc_conf_kv *kp = rc_conf_get(s, "parameter");
        if (kp) {
            trimmed(kp->value, b, sizeof b);
            t->ipar = rc_system_find_par(f->sys, b);
            if (t->ipar < 0)
                return conf_fail(f, c, s, kp, "parameter = '%s' is not a parameter of the model",
                                 b);
        }
        rc_conf_kv *ka = rc_conf_get(s, "at");
        if (!ka)
            return conf_fail(f, c, s, NULL,
                             "missing key 'at' (the value of the continued parameter, e.g. the "
                             "forcing frequency)");
        if (parse_num(ka->value, &t->at))
            return conf_fail(f, c, s, ka, "at = '%s' is not a number", ka->value);
        t->method = METHOD_SOLVE;
        rc_conf_kv *kmt = rc_conf_get(s, "method");
        if (kmt) {
            static const char *const w[] = {"solve", "continuation", NULL};
            t->method = word_index(kmt->value, w);
            if (t->method < 0)
                return conf_fail(f, c, s, kmt, "method = '%s' is not solve or continuation",
                                 kmt->value);
        }
        t->npts = 1;
    } else { /* damper */
        rc_conf_kv *ke = rc_conf_get(s, "element");
        if (!ke)
            return conf_fail(f, c, s, NULL, "missing key 'element' (the damper's [element])");
        char b[256];
        trimmed(ke->value, b, sizeof b);
        t->elem = rc_vehicle_find_element(f->v, b);
        if (t->elem < 0)
            return conf_fail(f, c, s, ke, "element = '%s' is not an element of the model", b);
        if (!(rc_vehicle_element_depends(f->v, t->elem) & RC_LAW_OF_V))
            return conf_fail(f, c, s, ke,
                             "element '%s' has a spring-like law: a damper test needs a damper "
                             "or Maxwell element",
                             b);
        rc_conf_kv *kd = rc_conf_get(s, "deflection");
        if (kd && parse_num(kd->value, &t->defl))
            return conf_fail(f, c, s, kd, "deflection = '%s' is not a number", kd->value);
        rc_conf_kv *kvl = rc_conf_get(s, "velocities"), *kf = rc_conf_get(s, "forces");
        if (!kvl || !kf)
            return conf_fail(f, c, s, NULL, "missing key '%s' (the test's %s)",
                             kvl ? "forces" : "velocities",
                             kvl ? "forces in N" : "velocities in m/s");
        int cnt = 1;
        for (const char *p = kvl->value; *p; p++)
            cnt += (*p == ',' || *p == ' ' || *p == '\t');
        t->vel = rc_calloc((size_t)cnt + 1, sizeof(double));
        t->force = rc_calloc((size_t)cnt + 1, sizeof(double));
        if (!t->vel || !t->force)
            return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        int nv = 0, nf = 0;
        rc_error e2;
        rc_error_clear(&e2);
        if (rc_conf_numlist(c, s, "velocities", 1, t->vel, cnt, &nv, &e2))
            return rc_error_copy(&f->err, &e2);
        int cntf = 1;
        for (const char *p = kf->value; *p; p++)
            cntf += (*p == ',' || *p == ' ' || *p == '\t');
        if (cntf > cnt) {
            double *nfp = realloc(t->force, sizeof(double) * (size_t)(cntf + 1));
            if (!nfp)
                return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
            t->force = nfp;
        }
        if (rc_conf_numlist(c, s, "forces", 1, t->force, cntf, &nf, &e2))
            return rc_error_copy(&f->err, &e2);
        if (nv != nf)
            return conf_fail(f, c, s, kf, "%d forces for %d velocities", nf, nv);
        t->npts = nv;
        if (!t->has_sigma) {
            double ss = 0;
            for (int k = 0; k < nv; k++)
                ss += t->force[k] * t->force[k];
            t->sigma = sqrt(ss / nv);
            if (!(t->sigma > 0))
                return conf_fail(f, c, s, kf, "all forces are zero: give sigma (N)");
        }
    }
    return RC_OK;
}

int rc_fit_read(rc_fit *f, rc_conf *c)
{
    if (!f || !c)
        return RC_ERR_ARG;
    rc_error_clear(&f->err);
    if (f->nfree || f->nt)
        return RC_ERR(&f->err, RC_ERR_STATE, "the fit sections were read already");
    snprintf(f->path, sizeof f->path, "%s", c->path);
    rc_conf_declare_keys(c, all_keys);
    int st = read_fit_section(f, c);
    if (st)
        return st;
    for (int i = 0; i < c->nsec; i++) {
        rc_conf_sec *s = &c->sec[i];
        if (!rc_strcasecmp(s->type, "free")) {
            s->used = 1;
            if ((st = read_free(f, c, s)))
                return st;
        } else if (!rc_strcasecmp(s->type, "target")) {
            s->used = 1;
            if ((st = read_target(f, c, s)))
                return st;
        }
    }
    if (f->nfree == 0)
        return RC_ERR(&f->err, RC_ERR_CONFIG,
                      "%s:%d: no free parameters: give a [free NAME] section (lower, upper) for "
                      "each parameter to fit",
                      c->path, 1);
    if (f->nt == 0)
        return RC_ERR(&f->err, RC_ERR_CONFIG,
                      "%s:%d: no targets: give [target NAME] sections (type, value, ...)", c->path,
                      1);
    /* tied parameters must not be free or tied twice */
    for (int i = 0; i < f->nfree; i++)
        for (int k = 0; k < f->fp[i].ntied; k++) {
            int it = f->fp[i].tied[k];
            for (int j = 0; j < f->nfree; j++) {
                if (f->fp[j].par == it)
                    return RC_ERR(&f->err, RC_ERR_CONFIG,
                                  "%s:%d: [free %s]: tied parameter '%s' is itself free (line "
                                  "%d)",
                                  c->path, f->fp[i].line, f->fp[i].name,
                                  rc_system_par_name(f->sys, it), f->fp[j].line);
                for (int l = 0; l < f->fp[j].ntied && (j > i); l++)
                    if (f->fp[j].tied[l] == it)
                        return RC_ERR(&f->err, RC_ERR_CONFIG,
                                      "%s:%d: [free %s]: '%s' is already tied to %s (line %d)",
                                      c->path, f->fp[j].line, f->fp[j].name,
                                      rc_system_par_name(f->sys, it), f->fp[i].name, f->fp[i].line);
            }
        }
    /* residual layout */
    f->nres = 0;
    for (int i = 0; i < f->nt; i++) {
        f->t[i].r0 = f->nres;
        f->nres += f->t[i].npts;
    }
    free(f->res);
    size_t nr = (size_t)f->nres, nf = (size_t)f->nfree;
    f->res = rc_calloc(nr, sizeof *f->res);
    free(f->y);
    free(f->r);
    free(f->th);
    free(f->xw);
    free(f->xg);
    f->y = rc_calloc(nr, sizeof(double));
    f->r = rc_calloc(nr, sizeof(double));
    f->th = rc_calloc(nf, sizeof(double));
    f->xw = rc_calloc(nf, sizeof(double));
    f->xg = rc_calloc(nf, sizeof(double));
    if (!f->res || !f->y || !f->r || !f->th || !f->xw || !f->xg)
        return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
    for (int i = 0; i < f->nt; i++) {
        ftarget *t = &f->t[i];
        for (int k = 0; k < t->npts; k++) {
            rc_fit_resid *q = &f->res[t->r0 + k];
            q->target = t->name;
            q->type = t->type;
            q->point = k;
            q->weight = t->weight;
            q->sigma = t->sigma;
            q->mac = NAN;
            if (t->type == RC_FIT_DAMPER) {
                q->at = t->vel[k];
                q->value = t->force[k];
                snprintf(q->what, sizeof q->what, "force of %s at %g m/s",
                         rc_vehicle_element_name(f->v, t->elem), t->vel[k]);
            } else {
                q->value = t->value;
                q->at = t->type == RC_FIT_RESPONSE ? t->at : 0;
            }
        }
    }
    return RC_OK;
}

/* ---------------------------------------------------------------------------------------------
 * parameters: normalized coordinates
 * ------------------------------------------------------------------------------------------- */
static double to_x(const rc_fit_param *q, double th)
{
    if (q->log)
        return log(th / q->lower) / log(q->upper / q->lower);
    return (th - q->lower) / (q->upper - q->lower);
}

static double from_x(const rc_fit_param *q, double x)
{
    if (q->log)
        return q->lower * exp(x * log(q->upper / q->lower));
    return q->lower + x * (q->upper - q->lower);
}

/* the full parameter vector for normalized x */
static void fill_pars(const rc_fit *f, const double *x, double *p)
{
    memcpy(p, f->p0, sizeof(double) * (size_t)f->npar);
    for (int i = 0; i < f->nfree; i++) {
        const rc_fit_param *q = &f->fp[i];
        double th = from_x(q, x[i]);
        /* exact at the bounds and at the start (no round trip through exp/log) */
        if (x[i] <= 0)
            th = q->lower;
        else if (x[i] >= 1)
            th = q->upper;
        p[q->par] = th;
        for (int k = 0; k < q->ntied; k++)
            p[q->tied[k]] = q->start != 0 ? q->tied_start[k] * (th / q->start) : q->tied_start[k];
    }
}

/* ---------------------------------------------------------------------------------------------
 * model evaluation
 * ------------------------------------------------------------------------------------------- */
static void describe_pars(const rc_fit *f, const double *p, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int i = 0; i < f->nfree && k < len; i++)
        k += (size_t)snprintf(buf + k, len - k, "%s%s = %.9g", i ? ", " : "", f->fp[i].name,
                              p[f->fp[i].par]);
}

/* one-to-one assignment of the reference modes to the current modes, largest MAC first */
static int match_modes(rc_fit *f)
{
    for (int kind = 0; kind < 2; kind++) {
        int nc = 0;
        for (int j = 0; j < rc_modal_count(f->modal, kind); j++)
            f->cand[nc++] = j;
        int nr = 0;
        for (int i = 0; i < f->nrefs; i++)
            if (f->refs[i].kind == kind) {
                f->refs[i].cur = -1;
                nr++;
            }
        if (!nr)
            continue;
        /* MAC of every reference with every candidate (-1: not comparable) */
        for (int i = 0; i < f->nrefs; i++) {
            fref *rf = &f->refs[i];
            if (rf->kind != kind)
                continue;
            for (int j = 0; j < nc; j++) {
                const rc_mode *m = rc_modal_mode(f->modal, kind, f->cand[j]);
                int osc = !(m->flags & RC_MODAL_REAL);
                double mac = -1;
                if (kind == RC_MODES_UNDAMPED || osc == rf->oscillatory)
                    mac = rc_modal_mac(f->nq, rf->re, rf->im, m->shape, m->shape_im);
                f->macw[(size_t)i * (size_t)nc + (size_t)j] = mac;
            }
        }
        for (int step = 0; step < nr; step++) {
            int bi = -1, bj = -1;
            double bm = -2;
            for (int i = 0; i < f->nrefs; i++) {
                if (f->refs[i].kind != kind || f->refs[i].cur >= 0)
                    continue;
                for (int j = 0; j < nc; j++) {
                    double mac = f->macw[(size_t)i * (size_t)nc + (size_t)j];
                    if (mac > bm) {
                        bm = mac;
                        bi = i;
                        bj = j;
                    }
                }
            }
            if (bi < 0 || bm < 0)
                return RC_ERR(&f->err, RC_ERR_CONVERGENCE,
                              "no mode is left to match the start mode '%s'",
                              bi >= 0 ? f->refs[bi].name : "?");
            f->refs[bi].cur = f->cand[bj];
            f->refs[bi].mac = bm;
            for (int i = 0; i < f->nrefs; i++)
                f->macw[(size_t)i * (size_t)nc + (size_t)bj] = -1;
        }
    }
    return RC_OK;
}

typedef struct resp_ctx {
    rc_fit *f;
    rc_cont *c;
    ftarget *t;
    int have;
    double v[2], par;
} resp_ctx;

static int resp_cb(const rc_point *pt, void *ctx)
{
    resp_ctx *rc = ctx;
    ftarget *t = rc->t;
    if (t->mon[0] < 0) {
        char want[2][300];
        static const char *const mk[4] = {"max", "min", "rms", "wrms"};
        int m0 = t->measure <= MEAS_WRMS ? t->measure : MEAS_MAX;
        snprintf(want[0], sizeof want[0], "%s(%s)", mk[m0], t->output);
        snprintf(want[1], sizeof want[1], "min(%s)", t->output);
        for (int k = 0; k < rc_cont_monitor_count(rc->c); k++) {
            const char *nm = rc_cont_monitor_name(rc->c, k);
            if (!rc_strcasecmp(nm, want[0]))
                t->mon[0] = k;
            if (!rc_strcasecmp(nm, want[1]))
                t->mon[1] = k;
        }
        if (t->mon[0] < 0 || t->mon[1] < 0)
            return 1;
    }
    if (t->mon[0] >= pt->nmon || t->mon[1] >= pt->nmon)
        return 1;
    rc->v[0] = pt->mon[t->mon[0]];
    rc->v[1] = pt->mon[t->mon[1]];
    rc->par = pt->icp >= 0 ? pt->par[pt->icp] : NAN;
    rc->have = pt->type == RC_PT_EP || rc->t->method == METHOD_SOLVE ? 2 : 1;
    return rc->t->method == METHOD_SOLVE; /* a single solve: stop after the first point */
}

static int eval_response(rc_fit *f, ftarget *t, const double *p, double *y)
{
    rc_cont *c = rc_cont_create(f->sys);
    if (!c)
        return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
    char buf[64];
    int st = RC_OK;
    for (int i = 0; i < f->nrk && !st; i++)
        st = rc_cont_set(c, f->rk_key[i], f->rk_val[i]);
    int icp = t->ipar;
    if (!st && icp >= 0)
        st = rc_cont_set(c, "parameter", rc_system_par_name(f->sys, icp));
    for (int i = 0; i < f->npar && !st; i++) {
        double val = p[i];
        if (i == icp && t->method == METHOD_SOLVE)
            val = t->at;
        snprintf(buf, sizeof buf, "%.17g", val);
        st = rc_cont_set(c, rc_system_par_name(f->sys, i), buf);
    }
    double ds = 0.01;
    for (int i = 0; i < f->nrk; i++)
        if (!rc_strcasecmp(f->rk_key[i], "DS"))
            parse_num(f->rk_val[i], &ds);
    if (!st && t->method == METHOD_CONT && icp >= 0) {
        snprintf(buf, sizeof buf, "%.17g", t->at);
        st = rc_cont_set(c, "STOP", buf);
        if (!st) {
            snprintf(buf, sizeof buf, "%.17g", p[icp] > t->at ? -fabs(ds) : fabs(ds));
            st = rc_cont_set(c, "DS", buf);
        }
    }
    if (st) {
        RC_ERR(&f->err, RC_ERR_CONFIG, "target %s: %s", t->name, rc_errmsg(c));
        rc_cont_free(c);
        return RC_ERR_CONFIG;
    }
    resp_ctx rc = {f, c, t, 0, {0, 0}, NAN};
    t->mon[0] = t->mon[1] = -1;
    rc_cont_set_callback(c, resp_cb, &rc);
    st = rc_cont_start(c);
    while (st == RC_OK && t->method == METHOD_CONT)
        st = rc_cont_step(c);
    int ok = rc.have == 2;
    if (ok && t->method == METHOD_CONT && icp >= 0)
        ok = fabs(rc.par - t->at) <= 1e-8 * fmax(1, fabs(t->at));
    if (!ok) {
        if (t->mon[0] < 0 && rc.have == 0 && st >= 0)
            RC_ERR(&f->err, RC_ERR_CONVERGENCE, "target %s: no monitor for output '%s'", t->name,
                   t->output);
        else
            RC_ERR(&f->err, RC_ERR_CONVERGENCE,
                   "target %s: the periodic response at %s = %g "
                   "was not found (%s)",
                   t->name, icp >= 0 ? rc_system_par_name(f->sys, icp) : "?", t->at,
                   *rc_errmsg(c) ? rc_errmsg(c) : "the branch did not reach it");
        rc_cont_free(c);
        return RC_ERR_CONVERGENCE;
    }
    double mx = rc.v[0], mn = rc.v[1];
    switch (t->measure) {
    case MEAS_AMPLITUDE:
        *y = 0.5 * (mx - mn);
        break;
    case MEAS_RANGE:
        *y = mx - mn;
        break;
    default:
        *y = mx;
    }
    rc_cont_free(c);
    return RC_OK;
}

/* the model's value of every residual at the full parameter vector p */
static int eval_model(rc_fit *f, const double *p, double *y)
{
    f->evals++;
    if (f->any_modal) {
        if (rc_modal_compute(f->modal, p))
            return RC_ERR(&f->err, RC_ERR_CONVERGENCE, "%s", rc_errmsg(f->modal));
        int st = match_modes(f);
        if (st)
            return st;
    }
    for (int i = 0; i < f->nt; i++) {
        ftarget *t = &f->t[i];
        if (t->type <= RC_FIT_DAMPING) {
            const fref *rf = &f->refs[t->ref];
            const rc_mode *m = rc_modal_mode(f->modal, rf->kind, rf->cur);
            y[t->r0] = t->type == RC_FIT_FREQUENCY     ? m->freq
                       : t->type == RC_FIT_DAMPED_FREQ ? m->fd
                                                       : m->zeta;
        } else if (t->type == RC_FIT_RESPONSE) {
            int st = eval_response(f, t, p, &y[t->r0]);
            if (st)
                return st;
        } else {
            for (int k = 0; k < t->npts; k++) {
                int st = rc_vehicle_element_force(f->v, f->vw, t->elem, p, t->defl, t->vel[k],
                                                  &y[t->r0 + k]);
                if (st)
                    return RC_ERR(&f->err, RC_ERR_CONVERGENCE, "target %s: %s", t->name,
                                  rc_errmsg(f->vw));
            }
        }
    }
    for (int i = 0; i < f->nres; i++)
        if (!isfinite(y[i]))
            return RC_ERR(&f->err, RC_ERR_NAN, "target %s: the model value is not finite",
                          f->res[i].target);
    return RC_OK;
}

static double residuals(const rc_fit *f, const double *y, double *r)
{
    double S = 0;
    for (int i = 0; i < f->nres; i++) {
        const rc_fit_resid *q = &f->res[i];
        r[i] = q->weight * (y[i] - q->value) / q->sigma;
        S += r[i] * r[i];
    }
    return S;
}

/* S at normalized x; RC_OK or an error (recorded, with the parameter values) */
static int objective_at(rc_fit *f, const double *x, double *S)
{
    fill_pars(f, x, f->p);
    int st = eval_model(f, f->p, f->y);
    if (st) {
        char pars[1024];
        describe_pars(f, f->p, pars, sizeof pars);
        rc_error_prefix(&f->err, "the model could not be evaluated at %s: ", pars);
        return st;
    }
    *S = residuals(f, f->y, f->r);
    return RC_OK;
}

/* ---------------------------------------------------------------------------------------------
 * NLopt
 * ------------------------------------------------------------------------------------------- */
static double nl_objective(unsigned n, const double *x, double *grad, void *data)
{
    rc_fit *f = data;
    if (f->failed || f->stopped) {
        nlopt_force_stop(f->opt);
        return HUGE_VAL;
    }
    double S;
    if (objective_at(f, x, &S)) {
        f->failed = 1;
        nlopt_force_stop(f->opt);
        return HUGE_VAL;
    }
    if (grad) {
        /* central differences in the normalized coordinates (one-sided at the bounds) */
        double *xg = f->xg;
        memcpy(xg, x, sizeof(double) * n);
        double h = f->fd_step;
        for (unsigned j = 0; j < n; j++) {
            double a = fmax(x[j] - h, 0), b = fmin(x[j] + h, 1), Sa, Sb;
            xg[j] = a;
            if (objective_at(f, xg, &Sa)) {
                f->failed = 1;
                nlopt_force_stop(f->opt);
                return HUGE_VAL;
            }
            xg[j] = b;
            if (objective_at(f, xg, &Sb)) {
                f->failed = 1;
                nlopt_force_stop(f->opt);
                return HUGE_VAL;
            }
            xg[j] = x[j];
            grad[j] = (Sb - Sa) / (b - a);
        }
    }
    if (S < f->best_obj)
        f->best_obj = S;
    if (f->progress &&
        f->progress(f->cur_start, f->cur_stage, f->evals, S, f->best_obj, f->progress_ctx)) {
        f->stopped = 1;
        nlopt_force_stop(f->opt);
    }
    return S;
}

static nlopt_opt make_opt(rc_fit *f, const char *alg, int maxeval)
{
    unsigned n = (unsigned)f->nfree;
    nlopt_opt o = nlopt_create((nlopt_algorithm)algorithm_of(alg), n);
    if (!o)
        return NULL;
    /* the box [0, 1]^n (NLopt copies the bounds) */
    double *b = f->xg;
    for (unsigned j = 0; j < n; j++)
        b[j] = 0;
    nlopt_set_lower_bounds(o, b);
    for (unsigned j = 0; j < n; j++)
        b[j] = 1;
    nlopt_set_upper_bounds(o, b);
    nlopt_set_min_objective(o, nl_objective, f);
    nlopt_set_xtol_abs1(o, f->xtol);
    if (f->ftol_rel > 0)
        nlopt_set_ftol_rel(o, f->ftol_rel);
    if (f->ftol_abs > 0)
        nlopt_set_ftol_abs(o, f->ftol_abs);
    nlopt_set_maxeval(o, maxeval);
    if (f->maxtime > 0)
        nlopt_set_maxtime(o, f->maxtime);
    nlopt_set_initial_step1(o, f->step0);
    return o;
}

/* one optimization stage from x (updated); returns the NLopt result */
static int run_stage(rc_fit *f, const char *alg, int maxeval, double *x, double *fx)
{
    nlopt_opt o = make_opt(f, alg, maxeval);
    if (!o)
        return NLOPT_OUT_OF_MEMORY;
    nlopt_opt loc = NULL;
    if (needs_local(algorithm_of(alg))) {
        loc = make_opt(f, f->local, maxeval);
        if (!loc) {
            nlopt_destroy(o);
            return NLOPT_OUT_OF_MEMORY;
        }
        nlopt_set_local_optimizer(o, loc);
    }
    f->opt = o;
    *fx = HUGE_VAL;
    int r = (int)nlopt_optimize(o, x, fx);
    if (r < 0 && !f->failed && !f->stopped) {
        const char *m = nlopt_get_errmsg(o);
        RC_ERR(&f->err, RC_ERR_OPTIMIZER, "NLopt %s failed: %s (%s)%s%s", alg,
               rc_fit_result_name(r), rc_fit_result_str(r), m && *m ? ": " : "", m ? m : "");
    }
    f->opt = NULL;
    nlopt_destroy(loc);
    nlopt_destroy(o);
    return r;
}

static int converged(int r)
{
    return r == NLOPT_SUCCESS || r == NLOPT_STOPVAL_REACHED || r == NLOPT_FTOL_REACHED ||
           r == NLOPT_XTOL_REACHED;
}

const char *rc_fit_result_name(int r)
{
    const char *s = nlopt_result_to_string((nlopt_result)r);
    return s ? s : "UNKNOWN";
}

const char *rc_fit_result_str(int r)
{
    switch (r) {
    case NLOPT_SUCCESS:
        return "converged";
    case NLOPT_STOPVAL_REACHED:
        return "converged: the objective reached the stop value";
    case NLOPT_FTOL_REACHED:
        return "converged: the objective changed by less than ftol_rel/ftol_abs";
    case NLOPT_XTOL_REACHED:
        return "converged: the parameters changed by less than xtol";
    case NLOPT_MAXEVAL_REACHED:
        return "stopped: the evaluation budget (maxeval) was used up";
    case NLOPT_MAXTIME_REACHED:
        return "stopped: the time budget (maxtime) was used up";
    case NLOPT_FAILURE:
        return "failed (generic NLopt failure)";
    case NLOPT_INVALID_ARGS:
        return "failed: invalid arguments (an algorithm this NLopt cannot run with these "
               "settings, or not compiled in)";
    case NLOPT_OUT_OF_MEMORY:
        return "failed: out of memory";
    case NLOPT_ROUNDOFF_LIMITED:
        return "failed: progress stopped by roundoff errors (the tolerances may be too tight)";
    case NLOPT_FORCED_STOP:
        return "stopped: the fit was stopped (an evaluation failed or the caller stopped it)";
    default:
        return "unknown result";
    }
}

/* ---------------------------------------------------------------------------------------------
 * sensitivities and identifiability
 * ------------------------------------------------------------------------------------------- */
/* D = dr/dln(theta) at x (nres x nfree), by central differences; also J = dr/dx into Jx */
static int sensitivities(rc_fit *f, const double *x, double *D, double *Jx)
{
    int n = f->nfree, m = f->nres;
    double *xx = rc_calloc((size_t)n, sizeof(double));
    double *ra = rc_calloc((size_t)m, sizeof(double));
    double *rb = rc_calloc((size_t)m, sizeof(double));
    double *ya = rc_calloc((size_t)m, sizeof(double));
    if (!xx || !ra || !rb || !ya) {
        free(xx);
        free(ra);
        free(rb);
        free(ya);
        return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
    }
    int st = RC_OK;
    memcpy(xx, x, sizeof(double) * (size_t)n);
    for (int j = 0; j < n && !st; j++) {
        double h = f->fd_step;
        double a = x[j] - h, b = x[j] + h;
        if (a < 0) {
            a = x[j];
            b = x[j] + h;
        } else if (b > 1) {
            a = x[j] - h;
            b = x[j];
        }
        xx[j] = a;
        fill_pars(f, xx, f->p);
        if ((st = eval_model(f, f->p, ya)))
            break;
        residuals(f, ya, ra);
        xx[j] = b;
        fill_pars(f, xx, f->p);
        if ((st = eval_model(f, f->p, ya)))
            break;
        residuals(f, ya, rb);
        xx[j] = x[j];
        const rc_fit_param *q = &f->fp[j];
        double th = from_x(q, x[j]);
        double dxdln = q->log    ? 1 / log(q->upper / q->lower)
                       : th != 0 ? fabs(th) / (q->upper - q->lower)
                                 : 1;
        for (int i = 0; i < m; i++) {
            double g = (rb[i] - ra[i]) / (b - a);
            if (Jx)
                Jx[i + (size_t)m * j] = g;
            D[i + (size_t)m * j] = g * dxdln;
        }
    }
    if (st) {
        char pars[1024];
        describe_pars(f, f->p, pars, sizeof pars);
        rc_error_prefix(&f->err, "sensitivities: the model could not be evaluated at %s: ", pars);
    }
    free(xx);
    free(ra);
    free(rb);
    free(ya);
    return st;
}

/* Singular values of the column-equilibrated D into sv (min(m, n)), condition number, and the
 * flags of the parameters. Returns the number of flagged parameters; names into why. */
static int identifiability(rc_fit *f, const double *D, double *sv, double *cond, char *why,
                           size_t wl)
{
    int n = f->nfree, m = f->nres, k = m < n ? m : n;
    int mm = m > n ? m : n; /* pad with zero rows so that VT has all n rows */
    double *A = rc_calloc((size_t)mm * (size_t)n, sizeof(double));
    double *VT = rc_calloc((size_t)n * (size_t)n, sizeof(double));
    double *s = rc_calloc((size_t)n, sizeof(double));
    double *cn = rc_calloc((size_t)n, sizeof(double));
    int lw = rc_la_svd_lwork(mm, n);
    double *work = rc_calloc((size_t)lw + 1, sizeof(double));
    int nflag = 0;
    size_t wk = 0;
    why[0] = '\0';
    if (!A || !VT || !s || !cn || !work) {
        free(A);
        free(VT);
        free(s);
        free(cn);
        free(work);
        *cond = NAN;
        return -1;
    }
    double cmax = 0;
    for (int j = 0; j < n; j++) {
        double ss = 0;
        for (int i = 0; i < m; i++)
            ss += D[i + (size_t)m * j] * D[i + (size_t)m * j];
        cn[j] = sqrt(ss);
        cmax = fmax(cmax, cn[j]);
    }
    for (int j = 0; j < n; j++) {
        f->fp[j].flags &= ~(unsigned)(RC_FIT_INSENSITIVE | RC_FIT_UNRESOLVED);
        if (!(cn[j] > 1e-10 * cmax) || cn[j] == 0) {
            f->fp[j].flags |= RC_FIT_INSENSITIVE;
            continue;
        }
        for (int i = 0; i < m; i++)
            A[i + (size_t)mm * j] = D[i + (size_t)m * j] / cn[j];
    }
    int info = rc_la_svd(mm, n, A, mm, s, VT, n, work, lw);
    if (info) {
        *cond = NAN;
    } else {
        for (int i = 0; i < k; i++)
            sv[i] = s[i];
        int rank = 0;
        for (int i = 0; i < k; i++)
            if (s[i] > f->rank_tol * s[0])
                rank++;
        *cond = (m < n || rank < n || s[n - 1] == 0) ? INFINITY : s[0] / s[n - 1];
        if (m >= n && rank == n && isfinite(*cond))
            *cond = s[0] / s[n - 1];
        /* right singular vectors of the unresolved directions: rows rank..n-1 of VT */
        for (int r = rank; r < n; r++)
            for (int j = 0; j < n; j++)
                if (fabs(VT[r + (size_t)n * j]) >= 0.2 && !(f->fp[j].flags & RC_FIT_INSENSITIVE))
                    f->fp[j].flags |= RC_FIT_UNRESOLVED;
    }
    for (int j = 0; j < n; j++)
        if (f->fp[j].flags & (RC_FIT_INSENSITIVE | RC_FIT_UNRESOLVED)) {
            nflag++;
            if (wk < wl)
                wk += (size_t)snprintf(
                    why + wk, wl - wk, "%s%s (%s)", wk ? ", " : "", f->fp[j].name,
                    f->fp[j].flags & RC_FIT_INSENSITIVE ? "no target depends on it"
                                                        : "only in a combination with others");
        }
    free(A);
    free(VT);
    free(s);
    free(cn);
    free(work);
    return nflag;
}

/* linearized standard uncertainties from Jx (dr/dx) */
static void uncertainties(rc_fit *f, const double *Jx, const double *x)
{
    int n = f->nfree, m = f->nres;
    int all_sigma = 1;
    for (int i = 0; i < f->nt; i++)
        all_sigma &= f->t[i].has_sigma;
    double s2 = 1;
    f->sigma_scaled = !all_sigma;
    for (int j = 0; j < n; j++)
        f->fp[j].sigma = NAN;
    if (!all_sigma) {
        if (m <= n)
            return; /* no residual degrees of freedom */
        s2 = f->obj / (m - n);
    }
    if (m < n)
        return;
    double *A = rc_calloc((size_t)m * (size_t)n, sizeof(double));
    double *VT = rc_calloc((size_t)n * (size_t)n, sizeof(double));
    double *s = rc_calloc((size_t)n, sizeof(double));
    int lw = rc_la_svd_lwork(m, n);
    double *work = rc_calloc((size_t)lw + 1, sizeof(double));
    if (A && VT && s && work) {
        memcpy(A, Jx, sizeof(double) * (size_t)m * (size_t)n);
        if (!rc_la_svd(m, n, A, m, s, VT, n, work, lw) && s[n - 1] > f->rank_tol * s[0]) {
            for (int j = 0; j < n; j++) {
                /* C_jj = sum_k V_jk^2 / s_k^2 */
                double cjj = 0;
                for (int k = 0; k < n; k++) {
                    double vjk = VT[k + (size_t)n * j];
                    cjj += vjk * vjk / (s[k] * s[k]);
                }
                double sx = sqrt(cjj * s2);
                const rc_fit_param *q = &f->fp[j];
                double th = from_x(q, x[j]);
                f->fp[j].sigma =
                    q->log ? th * log(q->upper / q->lower) * sx : (q->upper - q->lower) * sx;
            }
        }
    }
    free(A);
    free(VT);
    free(s);
    free(work);
}

/* ---------------------------------------------------------------------------------------------
 * the fit
 * ------------------------------------------------------------------------------------------- */
/* resolves the mode targets against the modes at the start */
static int resolve_modes(rc_fit *f)
{
    f->refs = rc_calloc((size_t)f->nt + 1, sizeof(fref));
    if (!f->refs)
        return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
    int ncmax = rc_modal_count(f->modal, RC_MODES_DAMPED);
    if (rc_modal_count(f->modal, RC_MODES_UNDAMPED) > ncmax)
        ncmax = rc_modal_count(f->modal, RC_MODES_UNDAMPED);
    f->macw = rc_calloc((size_t)(f->nt + 1) * (size_t)(ncmax + 1), sizeof(double));
    f->cand = rc_calloc((size_t)ncmax + 1, sizeof(int));
    if (!f->macw || !f->cand)
        return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
    for (int i = 0; i < f->nt; i++) {
        ftarget *t = &f->t[i];
        if (t->type > RC_FIT_DAMPING)
            continue;
        int nm = rc_modal_count(f->modal, t->kind), sel = -1;
        const char *kw = t->kind ? "damped" : "undamped";
        if (t->mode_text) {
            for (int j = 0; j < nm && sel < 0; j++)
                if (!rc_strcasecmp(rc_modal_mode(f->modal, t->kind, j)->name, t->mode_text))
                    sel = j;
            for (int j = 0; j < nm && sel < 0; j++)
                if (rc_contains_ci(rc_modal_mode(f->modal, t->kind, j)->name, t->mode_text))
                    sel = j;
            if (sel < 0) {
                char list[2048];
                size_t n = 0;
                list[0] = '\0';
                for (int j = 0; j < nm && n < sizeof list; j++)
                    n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", j ? ", " : "",
                                          rc_modal_mode(f->modal, t->kind, j)->name);
                return RC_ERR(&f->err, RC_ERR_CONFIG,
                              "%s:%d: [target %s]: no %s mode is named like '%s' at the start "
                              "(the %s modes are: %s)",
                              f->path, t->sel_line, t->name, kw, t->mode_text, kw, list);
            }
        } else {
            if (t->index > nm)
                return RC_ERR(&f->err, RC_ERR_CONFIG,
                              "%s:%d: [target %s]: index = %d, but the model has %d %s modes",
                              f->path, t->sel_line, t->name, t->index, nm, kw);
            sel = t->index - 1;
        }
        const rc_mode *md = rc_modal_mode(f->modal, t->kind, sel);
        if (t->type != RC_FIT_FREQUENCY && (md->flags & RC_MODAL_REAL))
            return RC_ERR(&f->err, RC_ERR_CONFIG,
                          "%s:%d: [target %s]: the damped mode '%s' does not oscillate (a real "
                          "eigenvalue): it has no %s",
                          f->path, t->sel_line, t->name, md->name,
                          t->type == RC_FIT_DAMPING ? "damping ratio" : "damped frequency");
        /* share the reference with an earlier target on the same mode */
        int r = -1;
        for (int k = 0; k < f->nrefs; k++)
            if (f->refs[k].kind == t->kind && f->refs[k].start_index == sel)
                r = k;
        if (r < 0) {
            r = f->nrefs++;
            fref *rf = &f->refs[r];
            rf->kind = t->kind;
            rf->start_index = sel;
            rf->oscillatory = !(md->flags & RC_MODAL_REAL);
            rf->re = rc_calloc((size_t)f->nq, sizeof(double));
            if (!rf->re)
                return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
            memcpy(rf->re, md->shape, sizeof(double) * (size_t)f->nq);
            if (md->shape_im) {
                rf->im = rc_calloc((size_t)f->nq, sizeof(double));
                if (!rf->im)
                    return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
                memcpy(rf->im, md->shape_im, sizeof(double) * (size_t)f->nq);
            }
            snprintf(rf->name, sizeof rf->name, "%s", md->name);
        }
        t->ref = r;
        rc_fit_resid *q = &f->res[t->r0];
        snprintf(q->what, sizeof q->what, "%s (%s)", md->name, kw);
    }
    return RC_OK;
}

/* Halton point s (s >= 1) in dimension j */
static double halton(int s, int j)
{
    static const int primes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31,  37,  41,  43,  47,
                                 53, 59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113};
    int b = primes[j % 30];
    double fct = 1, r = 0;
    int i = s + 20 * (j / 30); /* beyond 30 dimensions: a shifted sequence */
    while (i > 0) {
        fct /= b;
        r += fct * (i % b);
        i /= b;
    }
    return r;
}

int rc_fit_run(rc_fit *f)
{
    if (!f)
        return RC_ERR_ARG;
    rc_error_clear(&f->err);
    if (!f->nfree || !f->nt || !f->res)
        return RC_ERR(&f->err, RC_ERR_STATE, "nothing to fit: read the fit sections first");
    free_results(f);
    int n = f->nfree, m = f->nres;
    f->evals = 0;
    f->failed = f->stopped = 0;
    f->result = 0;
    rc_system_get_pars(f->sys, f->p0);
    /* starting values inside the bounds */
    for (int j = 0; j < n; j++) {
        rc_fit_param *q = &f->fp[j];
        q->start = f->p0[q->par];
        q->value = q->start;
        q->flags = 0;
        q->sigma = NAN;
        if (!(q->start >= q->lower && q->start <= q->upper))
            return RC_ERR(&f->err, RC_ERR_CONFIG,
                          "%s:%d: [free %s]: the starting value %g lies outside [lower, upper] "
                          "= [%g, %g]",
                          f->path, q->line, q->name, q->start, q->lower, q->upper);
        for (int k = 0; k < q->ntied; k++) {
            ((double *)q->tied_start)[k] = f->p0[q->tied[k]];
            if (q->start == 0)
                return RC_ERR(&f->err, RC_ERR_CONFIG,
                              "%s:%d: [free %s]: tied parameters change by the factor value / "
                              "start, but the start is 0",
                              f->path, q->line, q->name);
        }
    }
    rc_fit_algorithm_str(f);
    int galg = is_global(algorithm_of(f->alg));
    /* response targets without `parameter`: the run parameter */
    for (int i = 0; i < f->nt; i++) {
        ftarget *t = &f->t[i];
        if (t->type != RC_FIT_RESPONSE || t->ipar >= 0)
            continue;
        for (int k = 0; k < f->nrk; k++)
            if (!rc_strcasecmp(f->rk_key[k], "parameter")) {
                char b[256];
                t->ipar = rc_system_find_par(f->sys, trimmed(f->rk_val[k], b, sizeof b));
            }
        if (t->ipar < 0)
            return RC_ERR(&f->err, RC_ERR_CONFIG,
                          "%s:%d: [target %s]: which parameter does 'at' give? Set parameter = "
                          "NAME (or the model's [run] parameter)",
                          f->path, t->line, t->name);
    }
    /* the modes at the start */
    if (f->any_modal) {
        if (rc_modal_compute(f->modal, f->p0))
            return RC_ERR(&f->err, RC_ERR_CONVERGENCE, "at the start: %s", rc_errmsg(f->modal));
        int st = resolve_modes(f);
        if (st)
            return st;
    }
    double *x0 = rc_calloc((size_t)n, sizeof(double));
    double *D = rc_calloc((size_t)m * (size_t)n, sizeof(double));
    double *Jx = rc_calloc((size_t)m * (size_t)n, sizeof(double));
    double *sv = rc_calloc((size_t)n + 1, sizeof(double));
    f->st = rc_calloc((size_t)f->starts, sizeof(fstart));
    int ret = RC_OK;
    if (!x0 || !D || !Jx || !sv || !f->st) {
        ret = RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    for (int j = 0; j < n; j++)
        x0[j] = to_x(&f->fp[j], f->fp[j].start);
    /* the start: model values and identifiability */
    double S0;
    if ((ret = objective_at(f, x0, &S0))) {
        rc_error_prefix(&f->err, "at the start: ");
        goto out;
    }
    f->obj0 = S0;
    for (int i = 0; i < m; i++) {
        f->res[i].start = f->y[i];
        f->res[i].model = f->y[i];
        f->res[i].residual = f->r[i];
    }
    if ((ret = sensitivities(f, x0, D, Jx)))
        goto out;
    {
        double cond;
        char why[2048];
        int nfl = identifiability(f, D, sv, &cond, why, sizeof why);
        if (nfl > 0 && f->unident_error) {
            ret = RC_ERR(&f->err, RC_ERR_CONFIG,
                         "%s: not identifiable from these targets at the start: %s%s; fix "
                         "them (remove their [free] sections), add targets, or set "
                         "unidentifiable = warn",
                         f->path, why, m < n ? " (fewer residuals than free parameters)" : "");
            goto out;
        }
    }
    /* the starts */
    f->nstarts = f->starts;
    f->best = -1;
    for (int s = 0; s < f->starts; s++) {
        fstart *sp = &f->st[s];
        sp->x0 = rc_calloc((size_t)n, sizeof(double));
        sp->x = rc_calloc((size_t)n, sizeof(double));
        sp->v0 = rc_calloc((size_t)n, sizeof(double));
        sp->v = rc_calloc((size_t)n, sizeof(double));
        if (!sp->x0 || !sp->x || !sp->v0 || !sp->v) {
            ret = RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
            goto out;
        }
        for (int j = 0; j < n; j++)
            sp->x0[j] = s == 0 ? x0[j] : halton(s, j);
        memcpy(sp->x, sp->x0, sizeof(double) * (size_t)n);
        f->cur_start = s;
        f->best_obj = HUGE_VAL;
        int e0 = f->evals;
        double fx = HUGE_VAL;
        f->cur_stage = galg ? 0 : 1;
        int r = run_stage(f, f->alg, f->maxeval, sp->x, &fx);
        if (r >= 0 && *f->polish && !f->failed && !f->stopped) {
            f->cur_stage = 1;
            r = run_stage(f, f->polish, f->polish_maxeval ? f->polish_maxeval : f->maxeval, sp->x,
                          &fx);
        }
        sp->result = r;
        sp->obj = fx;
        for (int j = 0; j < n; j++) {
            sp->v0[j] = from_x(&f->fp[j], sp->x0[j]);
            sp->v[j] = from_x(&f->fp[j], sp->x[j]);
        }
        sp->evals = f->evals - e0;
        if (f->failed) {
            ret = RC_ERR_CONVERGENCE;
            f->result = r;
            goto out;
        }
        if (f->stopped) {
            f->result = r;
            ret = RC_ERR(&f->err, RC_ERR_OPTIMIZER, "the fit was stopped by the caller");
            goto out;
        }
        if (r < 0) {
            f->result = r;
            rc_error_prefix(&f->err, "start %d: ", s + 1);
            ret = RC_ERR_OPTIMIZER;
            goto out;
        }
        if (f->best < 0 || fx < f->st[f->best].obj)
            f->best = s;
    }
    /* agreement of the starts */
    fstart *b = &f->st[f->best];
    f->noptima = 0;
    {
        /* cluster the optima: a start is "same" as the best within starts_tol */
        int *cl = rc_calloc((size_t)f->starts, sizeof(int));
        if (!cl) {
            ret = RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
            goto out;
        }
        for (int s = 0; s < f->starts; s++)
            cl[s] = -1;
        for (int s = 0; s < f->starts; s++) {
            if (cl[s] >= 0)
                continue;
            cl[s] = f->noptima++;
            for (int t = s + 1; t < f->starts; t++) {
                double d = 0;
                for (int j = 0; j < n; j++)
                    d = fmax(d, fabs(f->st[t].x[j] - f->st[s].x[j]));
                if (cl[t] < 0 && d <= f->starts_tol)
                    cl[t] = cl[s];
            }
        }
        for (int s = 0; s < f->starts; s++)
            f->st[s].same = cl[s] == cl[f->best];
        free(cl);
    }
    f->result = b->result;
    /* the optimum */
    double Sb;
    if ((ret = objective_at(f, b->x, &Sb)))
        goto out;
    f->obj = Sb;
    for (int j = 0; j < n; j++) {
        rc_fit_param *q = &f->fp[j];
        q->value = b->x[j] <= 0 ? q->lower : b->x[j] >= 1 ? q->upper : from_x(q, b->x[j]);
        if (b->x[j] <= 1e-9 || b->x[j] >= 1 - 1e-9)
            q->flags |= RC_FIT_AT_BOUND;
    }
    for (int i = 0; i < m; i++) {
        f->res[i].model = f->y[i];
        f->res[i].residual = f->r[i];
    }
    for (int i = 0; i < f->nt; i++) {
        ftarget *t = &f->t[i];
        if (t->type <= RC_FIT_DAMPING) {
            const fref *rf = &f->refs[t->ref];
            f->res[t->r0].mac = rf->mac;
            snprintf(f->res[t->r0].matched, sizeof f->res[t->r0].matched, "%s",
                     rc_modal_mode(f->modal, rf->kind, rf->cur)->name);
        } else if (t->type == RC_FIT_RESPONSE) {
            snprintf(f->res[t->r0].what, sizeof f->res[t->r0].what, "%s(%s) at %s = %g",
                     measure_words[t->measure], t->output,
                     t->ipar >= 0 ? rc_system_par_name(f->sys, t->ipar) : "the run parameter",
                     t->at);
        }
    }
    for (int i = 0; i < f->nt; i++) {
        const ftarget *t = &f->t[i];
        if (t->type <= RC_FIT_DAMPING && f->refs[t->ref].mac < f->mac_min) {
            ret = RC_ERR(&f->err, RC_ERR_CONVERGENCE,
                         "%s:%d: [target %s]: at the optimum the best match of its start mode "
                         "'%s' is '%s' with MAC %.3f < mac_min = %g: the pairing is doubtful "
                         "(compare the model's mode shapes with the reference's)",
                         f->path, t->line, t->name, f->refs[t->ref].name, f->res[t->r0].matched,
                         f->refs[t->ref].mac, f->mac_min);
            goto out;
        }
    }
    if ((ret = sensitivities(f, b->x, D, Jx)))
        goto out;
    {
        char why[2048];
        double cond;
        int nfl = identifiability(f, D, sv, &cond, why, sizeof why);
        f->cond = cond;
        f->D = D;
        f->sv = sv;
        D = sv = NULL;
        uncertainties(f, Jx, b->x);
        f->ran = 1;
        if (nfl > 0 && f->unident_error) {
            ret = RC_ERR(&f->err, RC_ERR_CONFIG,
                         "%s: not identifiable from these targets at the optimum: %s; fix "
                         "them, add targets, or set unidentifiable = warn",
                         f->path, why);
            goto out;
        }
    }
    if (!converged(f->result) && !(galg && !*f->polish && f->result > 0)) {
        ret = RC_ERR(&f->err, RC_ERR_OPTIMIZER,
                     "the fit did not converge: NLopt %s returned %s (%s) after %d evaluations",
                     *f->polish ? f->polish : f->alg, rc_fit_result_name(f->result),
                     rc_fit_result_str(f->result), b->evals);
        goto out;
    }
out:
    free(x0);
    free(D);
    free(Jx);
    free(sv);
    return ret;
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
             needs_local(algorithm_of(f->alg)) ? " (local " : "",
             needs_local(algorithm_of(f->alg)) ? f->local : "",
             needs_local(algorithm_of(f->alg)) ? ")" : "", "");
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

/* ---------------------------------------------------------------------------------------------
 * the fitted constants file
 * ------------------------------------------------------------------------------------------- */
typedef struct lines {
    char **l;
    int n, cap;
} lines;

static void lines_free(lines *L)
{
    for (int i = 0; i < L->n; i++)
        free(L->l[i]);
    free(L->l);
}

/* every line of the file (through the io line reader) */
static int lines_read(const char *path, lines *L, rc_error *err)
{
    rc_linereader *lr = rc_linereader_open(path, err);
    if (!lr)
        return err->status;
    const char *line;
    int st;
    while ((st = rc_linereader_next(lr, &line, err)) > 0) {
        if (L->n == L->cap) {
            int nc = L->cap ? 2 * L->cap : 256;
            char **nl = realloc(L->l, sizeof(char *) * (size_t)nc);
            if (!nl) {
                st = RC_ERR(err, RC_ERR_NOMEM, "out of memory");
                break;
            }
            L->l = nl;
            L->cap = nc;
        }
        if (!(L->l[L->n] = rc_strdup(line))) {
            st = RC_ERR(err, RC_ERR_NOMEM, "out of memory");
            break;
        }
        L->n++;
    }
    rc_linereader_close(lr);
    return st;
}

/* canonical path of a file that may not exist yet (its directory must) */
static int canon(const char *path, char *out, size_t len)
{
    char *r = realpath(path, NULL);
    if (r) {
        snprintf(out, len, "%s", r);
        free(r);
        return 0;
    }
    char dir[4096];
    const char *slash = strrchr(path, '/');
    if (slash)
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    else
        snprintf(dir, sizeof dir, ".");
    if (!*dir)
        snprintf(dir, sizeof dir, "/");
    r = realpath(dir, NULL);
    if (!r)
        return -1;
    snprintf(out, len, "%s/%s", r, slash ? slash + 1 : path);
    free(r);
    return 0;
}

/* "value = NEW  ; fitted (was OLD); comment" from the original line */
static char *value_line(const char *orig, double val)
{
    const char *p = orig;
    while (isspace((unsigned char)*p))
        p++;
    int indent = (int)(p - orig);
    const char *eq = strchr(p, '=');
    const char *v = eq ? eq + 1 : p;
    while (isspace((unsigned char)*v))
        v++;
    /* the comment: ';' anywhere, '#' after a blank */
    const char *cm = NULL;
    for (const char *q = v; *q && !cm; q++)
        if (*q == ';' || (*q == '#' && q > v && isspace((unsigned char)q[-1])))
            cm = q;
    size_t vl = cm ? (size_t)(cm - v) : strlen(v);
    while (vl > 0 && isspace((unsigned char)v[vl - 1]))
        vl--;
    const char *ct = "";
    if (cm) {
        ct = cm + 1;
        while (isspace((unsigned char)*ct))
            ct++;
    }
    char num[64];
    snprintf(num, sizeof num, "%.8g", val);
    size_t len = strlen(orig) + vl + 256;
    char *out = malloc(len);
    if (!out)
        return NULL;
    snprintf(out, len, "%*svalue = %-15s ; fitted (was %.*s)%s%s", indent, "", num, (int)vl, v,
             *ct ? "; " : "", ct);
    return out;
}

static int is_fit_section(const char *type)
{
    return !rc_strcasecmp(type, "fit") || !rc_strcasecmp(type, "free") ||
           !rc_strcasecmp(type, "target");
}

static const char *const kTypeLabel[] = {"frequency [Hz]", "damped frequency [Hz]", "damping ratio",
                                         "response", "damper force [N]"};

int rc_fit_check_output(rc_fit *f, const rc_conf *mc, const char *out, int force)
{
    if (!f || !mc || !out)
        return RC_ERR_ARG;
    char co[4096], cm[4096], cf[4096];
    if (!*out)
        return RC_ERR(&f->err, RC_ERR_ARG, "the output file name is empty");
    if (canon(out, co, sizeof co))
        return RC_ERR(&f->err, RC_ERR_IO, "cannot write %s: its directory does not exist", out);
    if (!canon(mc->path, cm, sizeof cm) && !strcmp(co, cm))
        return RC_ERR(&f->err, RC_ERR_ARG,
                      "the output %s is the model file itself: the original is never modified "
                      "(choose another name)",
                      out);
    if (*f->path && !canon(f->path, cf, sizeof cf) && !strcmp(co, cf))
        return RC_ERR(&f->err, RC_ERR_ARG,
                      "the output %s is the fit file itself: the original is never modified "
                      "(choose another name)",
                      out);
    if (!force && access(out, F_OK) == 0)
        return RC_ERR(&f->err, RC_ERR_IO, "%s " RC_EXISTS_NOT_REPLACED, out);
    return RC_OK;
}

int rc_fit_write(const rc_fit *fc, rc_conf *mc, const char *out, int force, const char *command)
{
    rc_fit *f = (rc_fit *)fc;
    if (!f || !mc || !out)
        return RC_ERR_ARG;
    if (!f->ran)
        return RC_ERR(&f->err, RC_ERR_STATE, "no fitted values to write (run the fit first)");
    int cst = rc_fit_check_output(f, mc, out, force);
    if (cst)
        return cst;
    char co[4096];
    if (canon(out, co, sizeof co))
        return RC_ERR(&f->err, RC_ERR_IO, "cannot write %s", out);
    lines L = {NULL, 0, 0};
    if (lines_read(mc->path, &L, &f->err)) {
        lines_free(&L);
        return f->err.status;
    }
    double *pv = rc_calloc((size_t)f->npar + 1, sizeof(double));
    char *drop = rc_calloc((size_t)L.n + 1, 1);
    char **repl = rc_calloc((size_t)L.n + 1, sizeof(char *));
    int *changed = rc_calloc((size_t)f->npar + 1, sizeof(int));
    int ret = RC_OK;
    FILE *fp = NULL;
    char tmp[4200];
    tmp[0] = '\0';
    if (!pv || !drop || !repl || !changed) {
        ret = RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        goto done;
    }
    rc_fit_get_pars(f, pv);
    for (int i = 0; i < f->nfree; i++) {
        changed[f->fp[i].par] = 1;
        for (int k = 0; k < f->fp[i].ntied; k++)
            changed[f->fp[i].tied[k]] = 1;
    }
    /* fit sections of the model file are left out */
    for (int i = 0; i < mc->nsec; i++) {
        if (!is_fit_section(mc->sec[i].type))
            continue;
        int a = mc->sec[i].line, b = L.n + 1;
        for (int j = 0; j < mc->nsec; j++)
            if (mc->sec[j].line > a && mc->sec[j].line < b)
                b = mc->sec[j].line;
        for (int ln = a; ln < b && ln <= L.n; ln++)
            drop[ln - 1] = 1;
    }
    /* the value lines of the changed parameters */
    int nappend = 0;
    for (int ip = 0; ip < f->npar; ip++) {
        if (!changed[ip])
            continue;
        rc_conf_sec *s = rc_conf_find(mc, "parameter", rc_system_par_name(f->sys, ip));
        rc_conf_kv *kv = s ? rc_conf_get(s, "value") : NULL;
        if (!kv || kv->line < 1 || kv->line > L.n) {
            nappend++;
            continue;
        }
        free(repl[kv->line - 1]);
        repl[kv->line - 1] = value_line(L.l[kv->line - 1], pv[ip]);
        if (!repl[kv->line - 1]) {
            ret = RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
            goto done;
        }
        /* continuation lines of that value */
        for (int ln = kv->line;
             ln < L.n && L.l[ln][0] && isspace((unsigned char)L.l[ln][0]) &&
             strspn(L.l[ln], " \t") < strlen(L.l[ln]) && L.l[ln][strspn(L.l[ln], " \t")] != ';' &&
             L.l[ln][strspn(L.l[ln], " \t")] != '#';
             ln++)
            drop[ln] = 1;
    }
    {
        const char *slash = strrchr(co, '/');
        snprintf(tmp, sizeof tmp, "%.*s/.%s.XXXXXX", (int)(slash - co), co, slash + 1);
        int fd = mkstemp(tmp);
        /* mkstemp makes the file private: give it the mode of the file it replaces, or the
         * usual one of a constants file */
        struct stat st;
        if (fd >= 0)
            fchmod(fd, stat(out, &st) == 0 ? (st.st_mode & 07777) : 0644);
        if (fd < 0 || !(fp = fdopen(fd, "w"))) {
            if (fd >= 0)
                close(fd);
            ret = RC_ERR(&f->err, RC_ERR_IO, "cannot write %s: %s", out, strerror(errno));
            tmp[0] = '\0';
            goto done;
        }
    }
    /* the record of the fit */
    fprintf(fp, "; ---- model updating: written by ridecont fit "
                "--------------------------------------------\n");
    if (command)
        fprintf(fp, "; command: %s\n", command);
    fprintf(fp, "; model: %s%s%s\n", mc->path, strcmp(f->path, mc->path) ? "; fit: " : "",
            strcmp(f->path, mc->path) ? f->path : "");
    fprintf(fp, "; algorithm %s; NLopt %s (%s); %d model evaluations; %d start%s, %s\n", f->algstr,
            rc_fit_result_name(f->result), rc_fit_result_str(f->result), f->evals, f->nstarts,
            f->nstarts == 1 ? "" : "s",
            f->nstarts == 1   ? "one optimum"
            : f->noptima == 1 ? "all reached the same optimum"
                              : "NOT all at the same optimum");
    fprintf(fp, "; objective (sum of squared residuals) %.6g at the start, %.6g fitted\n", f->obj0,
            f->obj);
    fprintf(fp, ";   %-22s %15s %15s %10s %12s\n", "free parameter", "start", "fitted", "change",
            "1-sigma");
    for (int i = 0; i < f->nfree; i++) {
        const rc_fit_param *q = &f->fp[i];
        char sg[32] = "-";
        if (isfinite(q->sigma))
            snprintf(sg, sizeof sg, "%.3g", q->sigma);
        fprintf(fp, ";   %-22s %15.8g %15.8g %+9.2f%% %12s%s%s\n", q->name, q->start, q->value,
                q->start != 0 ? 100 * (q->value / q->start - 1) : 0.0, sg,
                q->flags & RC_FIT_AT_BOUND ? "  at a bound" : "",
                q->flags & (RC_FIT_INSENSITIVE | RC_FIT_UNRESOLVED) ? "  NOT IDENTIFIABLE" : "");
        for (int k = 0; k < q->ntied; k++)
            fprintf(fp, ";     %-20s %15.8g %15.8g %+9.2f%%   (tied to %s)\n",
                    rc_system_par_name(f->sys, q->tied[k]), q->tied_start[k], pv[q->tied[k]],
                    q->start != 0 ? 100 * (q->value / q->start - 1) : 0.0, q->name);
    }
    fprintf(fp, ";   %-22s %-34s %12s %12s %12s %9s\n", "target", "quantity", "value", "start",
            "fitted", "error");
    for (int i = 0; i < f->nres; i++) {
        const rc_fit_resid *q = &f->res[i];
        char nm[64];
        if (q->type == RC_FIT_DAMPER)
            snprintf(nm, sizeof nm, "%s[%d]", q->target, q->point + 1);
        else
            snprintf(nm, sizeof nm, "%s", q->target);
        fprintf(fp, ";   %-22s %-34.34s %12.6g %12.6g %12.6g %+8.3f%%\n", nm,
                q->type <= RC_FIT_DAMPING ? q->what : kTypeLabel[q->type], q->value, q->start,
                q->model, q->value != 0 ? 100 * (q->model / q->value - 1) : 0.0);
    }
    fprintf(fp,
            "; condition number of the sensitivity matrix %.4g. The values before the fit are "
            "kept in the\n; comment of each changed line (\"fitted (was ...)\").\n",
            f->cond);
    fprintf(fp, "; ------------------------------------------------------------------------------"
                "------------\n");
    for (int i = 0; i < L.n; i++) {
        if (drop[i])
            continue;
        fprintf(fp, "%s\n", repl[i] ? repl[i] : L.l[i]);
    }
    if (nappend) {
        for (int ip = 0; ip < f->npar; ip++) {
            if (!changed[ip])
                continue;
            rc_conf_sec *s = rc_conf_find(mc, "parameter", rc_system_par_name(f->sys, ip));
            rc_conf_kv *kv = s ? rc_conf_get(s, "value") : NULL;
            if (kv && kv->line >= 1 && kv->line <= L.n)
                continue;
            fprintf(fp, "[parameter %s]\nvalue = %.8g        ; fitted (was %.8g)\n",
                    rc_system_par_name(f->sys, ip), pv[ip], f->p0[ip]);
        }
    }
    if (fflush(fp) || ferror(fp)) {
        ret = RC_ERR(&f->err, RC_ERR_IO, "cannot write %s: %s", out, strerror(errno));
        goto done;
    }
    if (fclose(fp)) {
        fp = NULL;
        ret = RC_ERR(&f->err, RC_ERR_IO, "cannot write %s: %s", out, strerror(errno));
        goto done;
    }
    fp = NULL;
    if (rename(tmp, out)) {
        ret = RC_ERR(&f->err, RC_ERR_IO, "cannot write %s: %s", out, strerror(errno));
        goto done;
    }
    tmp[0] = '\0';
done:
    if (fp)
        fclose(fp);
    if (tmp[0])
        unlink(tmp);
    if (repl)
        for (int i = 0; i < L.n; i++)
            free(repl[i]);
    free(repl);
    free(drop);
    free(changed);
    free(pv);
    lines_free(&L);
    return ret;
}
