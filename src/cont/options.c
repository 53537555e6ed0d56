/* cont — run keys: defaults, parsing and validation. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cont_impl.h"

static const char *const run_keys[] = {
    "parameter", "problem", "NTST",     "NCOL",     "M",      "IAD",    "NMX",
    "NPR",       "DS",      "DSMIN",    "DSMAX",    "EPSL",   "EPSU",   "EPSS",
    "ITMX",      "ITNW",    "NWTN",     "THL",      "THU",    "UZR",    "STOP",
    "detect",    "predictor", "MESH_TOL", "NTST_MAX", "period", "branch", "switch",
    "corrector", "free",  "fold",     "ERR_TOL", "branches", "branch_depth", NULL};

const char *const *rc_cont_keys(void) { return run_keys; }

int rc_cont_is_key(const char *key)
{
    for (int i = 0; run_keys[i]; i++)
        if (!rc_strcasecmp(run_keys[i], key))
            return 1;
    return 0;
}

void rc_cont_opts_default(rc_cont_opts *o)
{
    memset(o, 0, sizeof *o);
    o->kind = -1;
    o->ntst = 40;
    o->ncol = 4;
    o->mult = 1;
    o->iad = 3;
    o->nmx = 2000;
    o->npr = 0;
    o->ds = 0.01;
    o->dsmin = 1e-6;
    o->dsmax = 0.1;
    o->epsl = 1e-8;
    o->epsu = 1e-8;
    o->epss = 1e-7;
    o->itmx = 16;
    o->itnw = 8;
    o->nwtn = 3;
    o->thu = 1;
    o->chord = 1;
    o->detect = ~0u;
    o->ntst_max = 1000;
    o->err_tol = 1e-3;
    o->branch = 1;
    o->branch_depth = 2;
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}

static int parse_double(const char *s, double *v)
{
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || errno == ERANGE || !isfinite(x))
        return -1;
    while (isspace((unsigned char)*end))
        end++;
    if (*end)
        return -1;
    *v = x;
    return 0;
}

static int parse_int(const char *s, int *v)
{
    char *end;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (end == s || errno == ERANGE || x > 1000000000L || x < -1000000000L)
        return -1;
    while (isspace((unsigned char)*end))
        end++;
    if (*end)
        return -1;
    *v = (int)x;
    return 0;
}

/* "v1, v2" or "name=v1, name2:v2"; bare values refer to the continued parameter (-1); the name
 * T refers to the period (-2) when allow_period. */
static int parse_parvals(const char *key, const char *value, const rc_system *sys,
                         int allow_period, rc_parval *out, int *count, rc_error *err)
{
    char buf[2048];
    if (strlen(value) >= sizeof buf)
        return RC_ERR(err, RC_ERR_CONFIG, "%s: value too long", key);
    strcpy(buf, value);
    int k = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        tok = trim(tok);
        if (!*tok)
            return RC_ERR(err, RC_ERR_CONFIG, "%s: empty entry in '%s'", key, value);
        if (k >= RC_MAX_LIST)
            return RC_ERR(err, RC_ERR_CONFIG, "%s: more than %d entries", key, RC_MAX_LIST);
        char *sep = strpbrk(tok, "=:");
        int ip = -1;
        char *num = tok;
        if (sep) {
            *sep = '\0';
            char *name = trim(tok);
            num = trim(sep + 1);
            if (allow_period && !rc_strcasecmp(name, "T"))
                ip = -2;
            else if ((ip = rc_system_find_par(sys, name)) < 0)
                return RC_ERR(err, RC_ERR_CONFIG, "%s: '%s' is not a parameter", key, name);
        }
        double v;
        if (parse_double(num, &v))
            return RC_ERR(err, RC_ERR_CONFIG, "%s: '%s' is not a number", key, num);
        out[k].ipar = ip;
        out[k].value = v;
        k++;
    }
    if (k == 0)
        return RC_ERR(err, RC_ERR_CONFIG, "%s: no values given", key);
    *count = k;
    return RC_OK;
}

static int parse_detect(const char *value, unsigned *mask, rc_error *err)
{
    char buf[256];
    if (strlen(value) >= sizeof buf)
        return RC_ERR(err, RC_ERR_CONFIG, "detect: value too long");
    strcpy(buf, value);
    char *v = trim(buf);
    if (!rc_strcasecmp(v, "all")) {
        *mask = ~0u;
        return RC_OK;
    }
    if (!rc_strcasecmp(v, "none")) {
        *mask = 0;
        return RC_OK;
    }
    unsigned m = 0;
    char *save = NULL;
    for (char *tok = strtok_r(v, ", ", &save); tok; tok = strtok_r(NULL, ", ", &save)) {
        int t = rc_point_type_from_str(tok);
        if (t != RC_PT_LP && t != RC_PT_BP && t != RC_PT_PD && t != RC_PT_TR && t != RC_PT_HB)
            return RC_ERR(err, RC_ERR_CONFIG,
                          "detect: '%s' is not one of LP, BP, PD, TR, HB (or all, none)", tok);
        m |= 1u << t;
    }
    *mask = m;
    return RC_OK;
}

static int need_int(const char *key, const char *value, int lo, int hi, int *out, rc_error *err)
{
    int v;
    if (parse_int(value, &v))
        return RC_ERR(err, RC_ERR_CONFIG, "%s: '%s' is not an integer", key, value);
    if (v < lo || v > hi) {
        if (hi >= 1000000000)
            return RC_ERR(err, RC_ERR_CONFIG, "%s must be at least %d (got %d)", key, lo, v);
        return RC_ERR(err, RC_ERR_CONFIG, "%s must be between %d and %d (got %d)", key, lo, hi,
                      v);
    }
    *out = v;
    return RC_OK;
}

static int need_pos(const char *key, const char *value, int allow_zero, double *out,
                    rc_error *err)
{
    double v;
    if (parse_double(value, &v))
        return RC_ERR(err, RC_ERR_CONFIG, "%s: '%s' is not a number", key, value);
    if (allow_zero ? v < 0 : v <= 0)
        return RC_ERR(err, RC_ERR_CONFIG, "%s must be %s (got %g)", key,
                      allow_zero ? "zero or positive" : "positive", v);
    *out = v;
    return RC_OK;
}

int rc_cont_opts_set(rc_cont_opts *o, const rc_system *sys, const char *key, const char *value,
                     rc_error *err)
{
    const int BIG = 1000000000;
#define IS(k) (!rc_strcasecmp(key, (k)))
    if (!value)
        return RC_ERR(err, RC_ERR_CONFIG, "%s: no value", key);
    char vbuf[2048];
    if (strlen(value) >= sizeof vbuf)
        return RC_ERR(err, RC_ERR_CONFIG, "%s: value too long", key);
    strcpy(vbuf, value);
    const char *v = trim(vbuf);
    if (IS("parameter")) {
        if (rc_system_find_par(sys, v) < 0)
            return RC_ERR(err, RC_ERR_CONFIG, "parameter: '%s' is not a parameter of the model",
                          v);
        snprintf(o->parname, sizeof o->parname, "%s", v);
        return RC_OK;
    }
    if (IS("problem")) {
        if (!rc_strcasecmp(v, "forced"))
            o->kind = RC_PROBLEM_FORCED;
        else if (!rc_strcasecmp(v, "autonomous"))
            o->kind = RC_PROBLEM_AUTONOMOUS;
        else if (!rc_strcasecmp(v, "equilibrium"))
            o->kind = RC_PROBLEM_EQUILIBRIUM;
        else
            return RC_ERR(err, RC_ERR_CONFIG,
                          "problem: '%s' is not one of forced, autonomous, equilibrium", v);
        return RC_OK;
    }
    if (IS("NTST")) {
        o->ntst_set = 1;
        return need_int("NTST", v, 1, 100000, &o->ntst, err);
    }
    if (IS("NCOL"))
        return need_int("NCOL", v, RC_NCOL_MIN, RC_NCOL_MAX, &o->ncol, err);
    if (IS("M"))
        return need_int("M", v, 1, 64, &o->mult, err);
    if (IS("IAD"))
        return need_int("IAD", v, 0, BIG, &o->iad, err);
    if (IS("NMX"))
        return need_int("NMX", v, 0, BIG, &o->nmx, err);
    if (IS("NPR"))
        return need_int("NPR", v, 0, BIG, &o->npr, err);
    if (IS("ITMX"))
        return need_int("ITMX", v, 1, 1000, &o->itmx, err);
    if (IS("ITNW"))
        return need_int("ITNW", v, 1, 1000, &o->itnw, err);
    if (IS("NWTN"))
        return need_int("NWTN", v, 1, 1000, &o->nwtn, err);
    if (IS("NTST_MAX"))
        return need_int("NTST_MAX", v, 1, 100000, &o->ntst_max, err);
    if (IS("branch"))
        return need_int("branch", v, 0, BIG, &o->branch, err);
    if (IS("branch_depth"))
        return need_int("branch_depth", v, 1, 1000, &o->branch_depth, err);
    if (IS("branches")) { /* tree.c follows them */
        if (!rc_strcasecmp(v, "one") || !rc_strcasecmp(v, "all")) {
            o->branches_all = !rc_strcasecmp(v, "all");
            return RC_OK;
        }
        return RC_ERR(err, RC_ERR_CONFIG, "branches: '%s' is not one or all", v);
    }
    if (IS("DS")) {
        double d;
        if (parse_double(v, &d))
            return RC_ERR(err, RC_ERR_CONFIG, "DS: '%s' is not a number", v);
        if (d == 0)
            return RC_ERR(err, RC_ERR_CONFIG, "DS must not be zero (its sign sets the direction)");
        o->ds = d;
        return RC_OK;
    }
    if (IS("DSMIN"))
        return need_pos("DSMIN", v, 0, &o->dsmin, err);
    if (IS("DSMAX"))
        return need_pos("DSMAX", v, 0, &o->dsmax, err);
    if (IS("EPSL"))
        return need_pos("EPSL", v, 0, &o->epsl, err);
    if (IS("EPSU"))
        return need_pos("EPSU", v, 0, &o->epsu, err);
    if (IS("EPSS"))
        return need_pos("EPSS", v, 0, &o->epss, err);
    if (IS("THU"))
        return need_pos("THU", v, 1, &o->thu, err);
    if (IS("MESH_TOL"))
        return need_pos("MESH_TOL", v, 1, &o->mesh_tol, err);
    if (IS("ERR_TOL"))
        return need_pos("ERR_TOL", v, 1, &o->err_tol, err);
    if (IS("period"))
        return need_pos("period", v, 0, &o->period, err);
    if (IS("THL")) {
        int st = parse_parvals("THL", v, sys, 1, o->thl, &o->nthl, err);
        if (st)
            return st;
        for (int i = 0; i < o->nthl; i++)
            if (o->thl[i].value < 0)
                return RC_ERR(err, RC_ERR_CONFIG, "THL: weights must not be negative");
        return RC_OK;
    }
    if (IS("UZR"))
        return parse_parvals("UZR", v, sys, 0, o->uzr, &o->nuzr, err);
    if (IS("STOP"))
        return parse_parvals("STOP", v, sys, 0, o->stop, &o->nstop, err);
    if (IS("detect"))
        return parse_detect(v, &o->detect, err);
    if (IS("predictor")) {
        if (!rc_strcasecmp(v, "tangent"))
            o->secant = 0;
        else if (!rc_strcasecmp(v, "secant"))
            o->secant = 1;
        else
            return RC_ERR(err, RC_ERR_CONFIG, "predictor: '%s' is not tangent or secant", v);
        return RC_OK;
    }
    if (IS("corrector")) {
        if (!rc_strcasecmp(v, "chord"))
            o->chord = 1;
        else if (!rc_strcasecmp(v, "newton"))
            o->chord = 0;
        else
            return RC_ERR(err, RC_ERR_CONFIG, "corrector: '%s' is not chord or newton", v);
        return RC_OK;
    }
    if (IS("free") || IS("fold")) { /* fold: the older name */
        snprintf(o->foldname, sizeof o->foldname, "%s", v);
        return RC_OK;
    }
    if (IS("switch")) {
        static const char *const words[] = {"auto", "none", "hopf", "pd", "bp", NULL};
        for (int i = 0; words[i]; i++)
            if (!rc_strcasecmp(v, words[i])) {
                o->sw = i;
                return RC_OK;
            }
        return RC_ERR(err, RC_ERR_CONFIG, "switch: '%s' is not one of auto, none, hopf, pd, bp", v);
    }
#undef IS
    return RC_ERR(err, RC_ERR_CONFIG, "'%s' is neither a run key nor a parameter", key);
}

/* Measured peak memory of runs (bus-half, bus-full, rail-full: 8, 14, 34 states; NTST 480 and
 * 1920; NCOL 4 and 7) grows per mesh interval by n^2 (NCOL (NCOL + 1) + 11) + 43 n NCOL
 * doubles: the collocation blocks (NCOL n x (NCOL + 1) n), the condensed and Floquet blocks
 * (n x n each) and the solution, tangent and output rows. doc/validation.md lists the runs. */
size_t rc_cont_memory_estimate(const rc_cont *c)
{
    const rc_cont_opts *o = &c->o;
    double n = rc_system_dim(c->sys) * (o->foldname[0] ? 2.0 : 1.0);
    double ntst = o->mesh_tol > 0 && o->ntst_max > o->ntst ? o->ntst_max : o->ntst;
    double per = n * n * (o->ncol * (o->ncol + 1.0) + 11) + 43 * n * o->ncol;
    double bytes = 8 * ntst * per + 16e6; /* 16 MB: the program and its libraries */
    return bytes < (double)SIZE_MAX ? (size_t)bytes : SIZE_MAX;
}
