/* fit — reading: the keys of the fit file and its [fit], [free] and [target] sections. */
#include "fit_impl.h"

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

const char *const rc_fit_measure_words[] = {"max",       "min",   "rms", "wrms",
                                            "amplitude", "range", NULL};
static const char *const type_words[] = {"frequency", "damped_frequency", "damping",
                                         "response",  "damper",           NULL};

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
    rc_fit_trimmed(kv->value, b, sizeof b);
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
        if (rc_fit_option(f, kv->key, kv->value, msg, sizeof msg))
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
    if (rc_fit_parse_num(klo->value, &q->lower))
        return conf_fail(f, c, s, klo, "lower = '%s' is not a number", klo->value);
    if (rc_fit_parse_num(khi->value, &q->upper))
        return conf_fail(f, c, s, khi, "upper = '%s' is not a number", khi->value);
    if (!(q->lower < q->upper))
        return conf_fail(f, c, s, khi, "lower = %g must be less than upper = %g", q->lower,
                         q->upper);
    rc_conf_kv *ks = rc_conf_get(s, "scale");
    if (ks) {
        static const char *const w[] = {"linear", "log", NULL};
        int k = rc_fit_word_index(ks->value, w);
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
        rc_fit_words_list(type_words, wl, sizeof wl);
        return conf_fail(f, c, s, NULL, "missing key 'type' (%s)", wl);
    }
    t->type = rc_fit_word_index(kt->value, type_words);
    if (t->type < 0) {
        rc_fit_words_list(type_words, wl, sizeof wl);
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
    if (kw && (rc_fit_parse_num(kw->value, &t->weight) || !(t->weight > 0)))
        return conf_fail(f, c, s, kw, "weight = '%s' must be a positive number", kw->value);
    rc_conf_kv *ksg = rc_conf_get(s, "sigma");
    if (ksg) {
        if (rc_fit_parse_num(ksg->value, &t->sigma) || !(t->sigma > 0))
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
        if (rc_fit_parse_num(kv->value, &t->value))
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
            rc_fit_trimmed(km->value, b, sizeof b);
            if (!*b)
                return conf_fail(f, c, s, km, "mode is empty");
            t->mode_text = rc_strdup(b);
            if (!t->mode_text)
                return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
            t->sel_line = km->line;
        } else {
            if (rc_fit_parse_int(ki->value, &t->index) || t->index < 1)
                return conf_fail(f, c, s, ki, "index = '%s' must be a positive integer", ki->value);
            t->sel_line = ki->line;
        }
        t->kind = t->type == RC_FIT_FREQUENCY ? RC_MODES_UNDAMPED : RC_MODES_DAMPED;
        rc_conf_kv *kk = rc_conf_get(s, "modes");
        if (kk) {
            static const char *const w[] = {"undamped", "damped", NULL};
            int k = rc_fit_word_index(kk->value, w);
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
        rc_fit_trimmed(ko->value, b, sizeof b);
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
            t->measure = rc_fit_word_index(kme->value, rc_fit_measure_words);
            if (t->measure < 0) {
                rc_fit_words_list(rc_fit_measure_words, wl, sizeof wl);
                return conf_fail(f, c, s, kme, "measure = '%s' is not one of %s", kme->value, wl);
            }
            if (t->measure == MEAS_WRMS && !rc_system_output_weighted(f->sys, io))
                return conf_fail(f, c, s, kme,
                                 "measure = wrms: output '%s' has no frequency weighting", b);
        }
        rc_conf_kv *kp = rc_conf_get(s, "parameter");
        if (kp) {
            rc_fit_trimmed(kp->value, b, sizeof b);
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
        if (rc_fit_parse_num(ka->value, &t->at))
            return conf_fail(f, c, s, ka, "at = '%s' is not a number", ka->value);
        t->method = METHOD_SOLVE;
        rc_conf_kv *kmt = rc_conf_get(s, "method");
        if (kmt) {
            static const char *const w[] = {"solve", "continuation", NULL};
            t->method = rc_fit_word_index(kmt->value, w);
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
        rc_fit_trimmed(ke->value, b, sizeof b);
        t->elem = rc_vehicle_find_element(f->v, b);
        if (t->elem < 0)
            return conf_fail(f, c, s, ke, "element = '%s' is not an element of the model", b);
        if (!(rc_vehicle_element_depends(f->v, t->elem) & RC_LAW_OF_V))
            return conf_fail(f, c, s, ke,
                             "element '%s' has a spring-like law: a damper test needs a damper "
                             "or Maxwell element",
                             b);
        rc_conf_kv *kd = rc_conf_get(s, "deflection");
        if (kd && rc_fit_parse_num(kd->value, &t->defl))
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
