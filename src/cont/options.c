/* cont — run keys: defaults, parsing and validation. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stddef.h>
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
    "corrector", "free",  "fold",     "ERR_TOL", "branches", "branch_depth", "CURVE_TOL",
    "arclength", NULL};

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
    o->curve_tol = 0.01;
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

/* THL: "v1, v2" or "name=v1, name2:v2"; bare values refer to the continued parameter (-1); the
 * name T refers to the period (-2). */
static int parse_parvals(const char *key, const char *value, const rc_system *sys,
                         rc_parval *out, int *count, rc_error *err)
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
            if (!rc_strcasecmp(name, "T"))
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

/* "v1, v2", "NAME=v1, v2, NAME2:v3" and, for STOP, "LP2": values of b-file columns (a bare value
 * belongs to the column named last, the continued parameter before any name) and stops at the
 * n-th point of a type. */
static int parse_colvals(const char *key, const char *value, const rc_system *sys,
                         rc_colval *out, int *count, rc_typestop *ts, int *nts, rc_error *err)
{
    char buf[2048];
    if (strlen(value) >= sizeof buf)
        return RC_ERR(err, RC_ERR_CONFIG, "%s: value too long", key);
    strcpy(buf, value);
    int k = 0, nt = 0;
    rc_colval cur = {RC_COL_PAR, -1, 0, ""};
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        tok = trim(tok);
        if (!*tok)
            return RC_ERR(err, RC_ERR_CONFIG, "%s: empty entry in '%s'", key, value);
        char *sep = strpbrk(tok, "=:");
        char *num = tok;
        double v;
        if (!sep && ts && parse_double(tok, &v)) {
            if (nt >= RC_MAX_LIST)
                return RC_ERR(err, RC_ERR_CONFIG, "%s: more than %d entries", key, RC_MAX_LIST);
            int st = rc_columns_parse_typestop(key, tok, &ts[nt], err);
            if (st)
                return st;
            nt++;
            continue;
        }
        if (sep) {
            *sep = '\0';
            char *name = trim(tok);
            num = trim(sep + 1);
            int st = rc_columns_lookup(key, sys, name, &cur, err);
            if (st)
                return st;
        }
        if (k >= RC_MAX_LIST)
            return RC_ERR(err, RC_ERR_CONFIG, "%s: more than %d entries", key, RC_MAX_LIST);
        if (parse_double(num, &v))
            return RC_ERR(err, RC_ERR_CONFIG, "%s: '%s' is not a number", key, num);
        out[k] = cur;
        out[k].value = v;
        k++;
    }
    if (k == 0 && nt == 0)
        return RC_ERR(err, RC_ERR_CONFIG, "%s: no values given", key);
    *count = k;
    if (nts)
        *nts = nt;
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
        if (t != RC_PT_LP && t != RC_PT_BP && t != RC_PT_PD && t != RC_PT_TR && t != RC_PT_HB &&
            (t < RC_PT_CP || t > RC_PT_HH))
            return RC_ERR(err, RC_ERR_CONFIG,
                          "detect: '%s' is not one of LP, BP, PD, TR, HB, CP, BT, GH, ZH, HH (or "
                          "all, none)",
                          tok);
        m |= 1u << t;
    }
    *mask = m;
    return RC_OK;
}

/* The one-number run keys: name, field, and the rule of the text form (need_pos's allow_zero,
 * or 2 for DS: any value but zero). */
typedef struct dbl_key {
    const char *name;
    size_t off;
    int rule;
} dbl_key;

static const dbl_key dbl_keys[] = {
        {"DS", offsetof(rc_cont_opts, ds), 2},
        {"DSMIN", offsetof(rc_cont_opts, dsmin), 0},
        {"DSMAX", offsetof(rc_cont_opts, dsmax), 0},
        {"EPSL", offsetof(rc_cont_opts, epsl), 0},
        {"EPSU", offsetof(rc_cont_opts, epsu), 0},
        {"EPSS", offsetof(rc_cont_opts, epss), 0},
        {"THU", offsetof(rc_cont_opts, thu), 1},
        {"MESH_TOL", offsetof(rc_cont_opts, mesh_tol), 1},
        {"CURVE_TOL", offsetof(rc_cont_opts, curve_tol), 1},
        {"ERR_TOL", offsetof(rc_cont_opts, err_tol), 1},
        {"period", offsetof(rc_cont_opts, period), 0},
};

/* The integer run keys: name, field, range. */
typedef struct int_key {
    const char *name;
    size_t off;
    int lo, hi;
} int_key;

static const int_key int_keys[] = {
    {"NTST", offsetof(rc_cont_opts, ntst), 1, 100000},
    {"NCOL", offsetof(rc_cont_opts, ncol), RC_NCOL_MIN, RC_NCOL_MAX},
    {"M", offsetof(rc_cont_opts, mult), 1, 64},
    {"IAD", offsetof(rc_cont_opts, iad), 0, 1000000000},
    {"NMX", offsetof(rc_cont_opts, nmx), 0, 1000000000},
    {"NPR", offsetof(rc_cont_opts, npr), 0, 1000000000},
    {"ITMX", offsetof(rc_cont_opts, itmx), 1, 1000},
    {"ITNW", offsetof(rc_cont_opts, itnw), 1, 1000},
    {"NWTN", offsetof(rc_cont_opts, nwtn), 1, 1000},
    {"NTST_MAX", offsetof(rc_cont_opts, ntst_max), 1, 100000},
    {"branch", offsetof(rc_cont_opts, branch), 0, 1000000000},
    {"branch_depth", offsetof(rc_cont_opts, branch_depth), 1, 1000},
};

#define NKEYS(t) (sizeof(t) / sizeof((t)[0]))

/* Index of key in dbl_keys / int_keys, or -1. */
static int dbl_index(const char *key)
{
    for (size_t i = 0; i < NKEYS(dbl_keys); i++)
        if (!rc_strcasecmp(key, dbl_keys[i].name))
            return (int)i;
    return -1;
}

static int int_index(const char *key)
{
    for (size_t i = 0; i < NKEYS(int_keys); i++)
        if (!rc_strcasecmp(key, int_keys[i].name))
            return (int)i;
    return -1;
}

int rc_cont_opts_set_double(rc_cont_opts *o, const char *key, double v, rc_error *err)
{
    if (!isfinite(v))
        return RC_ERR(err, RC_ERR_CONFIG, "%s: %g is not a finite number", key, v);
    if (!rc_strcasecmp(key, "STOP") || !rc_strcasecmp(key, "UZR")) {
        int stop = !rc_strcasecmp(key, "STOP");
        rc_colval *cv = stop ? o->stop : o->uzr;
        *(stop ? &o->nstop : &o->nuzr) = 1;
        if (stop)
            o->ntstop = 0; /* as the text form: the list replaces every STOP */
        memset(&cv[0], 0, sizeof cv[0]);
        cv[0].col = RC_COL_PAR;
        cv[0].index = -1; /* the continued parameter */
        cv[0].value = v;
        return RC_OK;
    }
    int i = dbl_index(key);
    if (i >= 0) {
        const dbl_key *k = &dbl_keys[i];
        if (k->rule == 2 && v == 0)
            return RC_ERR(err, RC_ERR_CONFIG, "DS must not be zero (its sign sets the direction)");
        if (k->rule == 0 && v <= 0)
            return RC_ERR(err, RC_ERR_CONFIG, "%s must be positive (got %g)", k->name, v);
        if (k->rule == 1 && v < 0)
            return RC_ERR(err, RC_ERR_CONFIG, "%s must be zero or positive (got %g)", k->name, v);
        *(double *)((char *)o + k->off) = v;
        return RC_OK;
    }
    return RC_ERR(err, RC_ERR_CONFIG, "%s does not take a number (rc_cont_set%s)", key,
                  rc_cont_is_key(key) ? " or rc_cont_set_int" : "_par");
}

int rc_cont_opts_set_int(rc_cont_opts *o, const char *key, int v, rc_error *err)
{
    int i = int_index(key);
    if (i < 0)
        return RC_ERR(err, RC_ERR_CONFIG, "%s does not take an integer (rc_cont_set%s)", key,
                      rc_cont_is_key(key) ? " or rc_cont_set_double" : "_double");
    const int_key *k = &int_keys[i];
    if (v < k->lo || v > k->hi) {
        if (k->hi >= 1000000000)
            return RC_ERR(err, RC_ERR_CONFIG, "%s must be at least %d (got %d)", k->name, k->lo,
                          v);
        return RC_ERR(err, RC_ERR_CONFIG, "%s must be between %d and %d (got %d)", k->name,
                      k->lo, k->hi, v);
    }
    if (i == 0)
        o->ntst_set = 1;
    *(int *)((char *)o + k->off) = v;
    return RC_OK;
}

int rc_cont_opts_set(rc_cont_opts *o, const rc_system *sys, const char *key, const char *value,
                     rc_error *err)
{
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
    if (IS("branches")) { /* tree.c follows them */
        if (!rc_strcasecmp(v, "one") || !rc_strcasecmp(v, "all")) {
            o->branches_all = !rc_strcasecmp(v, "all");
            return RC_OK;
        }
        return RC_ERR(err, RC_ERR_CONFIG, "branches: '%s' is not one or all", v);
    }
    int ik = int_index(key), dk = dbl_index(key), iv;
    double dv;
    if (ik >= 0) {
        if (parse_int(v, &iv))
            return RC_ERR(err, RC_ERR_CONFIG, "%s: '%s' is not an integer", int_keys[ik].name, v);
        return rc_cont_opts_set_int(o, key, iv, err);
    }
    if (dk >= 0) {
        if (parse_double(v, &dv))
            return RC_ERR(err, RC_ERR_CONFIG, "%s: '%s' is not a number", dbl_keys[dk].name, v);
        return rc_cont_opts_set_double(o, key, dv, err);
    }
    if (IS("THL")) {
        int st = parse_parvals("THL", v, sys, o->thl, &o->nthl, err);
        if (st)
            return st;
        for (int i = 0; i < o->nthl; i++)
            if (o->thl[i].value < 0)
                return RC_ERR(err, RC_ERR_CONFIG, "THL: weights must not be negative");
        return RC_OK;
    }
    if (IS("UZR"))
        return parse_colvals("UZR", v, sys, o->uzr, &o->nuzr, NULL, NULL, err);
    if (IS("STOP"))
        return parse_colvals("STOP", v, sys, o->stop, &o->nstop, o->tstop, &o->ntstop, err);
    if (IS("detect"))
        return parse_detect(v, &o->detect, err);
    if (IS("predictor")) {
        if (!rc_strcasecmp(v, "tangent"))
            o->predictor = RC_PRED_TANGENT;
        else if (!rc_strcasecmp(v, "secant"))
            o->predictor = RC_PRED_SECANT;
        else if (!rc_strcasecmp(v, "quadratic"))
            o->predictor = RC_PRED_QUADRATIC;
        else
            return RC_ERR(err, RC_ERR_CONFIG,
                          "predictor: '%s' is not tangent, secant or quadratic", v);
        return RC_OK;
    }
    if (IS("arclength")) {
        if (!rc_strcasecmp(v, "plain"))
            o->arclength = RC_ARC_PLAIN;
        else if (!rc_strcasecmp(v, "oscillator"))
            o->arclength = RC_ARC_OSCILLATOR;
        else
            return RC_ERR(err, RC_ERR_CONFIG, "arclength: '%s' is not plain or oscillator", v);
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

