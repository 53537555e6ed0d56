/* model/vehicle — reading the vehicle sections of a constants file, with strict validation.
 * Every error is "file:line: [section]: message" at the offending key (or section). */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vehicle_impl.h"

static const double kPi = 3.14159265358979323846;

typedef struct reader {
    rc_conf *c;
    rc_vehicle *v;
    rc_error *err;
    char **pname;
    char **punit;
    double *pval;
    int npar;
    int *kv_line_scratch;
} reader;

/* an error at a key (kv may be NULL: at the section) */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static int
fail(reader *r, const rc_conf_sec *s, const rc_conf_kv *kv, const char *fmt, ...)
{
    char msg[RC_ERRMSG_MAX], typo[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    /* a misspelt key often causes the error (a required key seems missing): name it */
    if (rc_conf_undeclared_key(r->c, s, typo, sizeof typo))
        rc_conf_error(r->c, s, kv, RC_ERR_CONFIG, "%s; %s", msg, typo);
    else
        rc_conf_error(r->c, s, kv, RC_ERR_CONFIG, "%s", msg);
    return rc_error_copy(r->err, &r->c->err);
}

static int ncmp_ci(const char *a, const char *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        int x = tolower((unsigned char)a[i]), y = tolower((unsigned char)b[i]);
        if (x != y || !x)
            return x - y;
    }
    return 0;
}

/* 0 when s starts with prefix (case-insensitive) */
static int prefix_ci(const char *s, const char *prefix)
{
    return ncmp_ci(s, prefix, strlen(prefix));
}

static int is_ident(const char *s)
{
    if (!(isalpha((unsigned char)*s) || *s == '_'))
        return 0;
    for (s++; *s; s++)
        if (!(isalnum((unsigned char)*s) || *s == '_' || *s == '.'))
            return 0;
    return 1;
}

static int find_par(const reader *r, const char *name)
{
    for (int i = 0; i < r->npar; i++)
        if (!rc_strcasecmp(r->pname[i], name))
            return i;
    return -1;
}

/* a token: number, parameter name or -name */
static int parse_token(reader *r, const rc_conf_sec *s, const rc_conf_kv *kv, const char *tok,
                       vref *out)
{
    double x;
    if (!rc_conf_parse_number(tok, &x)) {
        out->val = x;
        out->par = -1;
        out->neg = 0;
        return RC_OK;
    }
    const char *id = tok;
    int neg = 0;
    if (*id == '-' || *id == '+') {
        neg = *id == '-';
        id++;
    }
    if (!is_ident(id))
        return fail(r, s, kv, "%s = '%s': '%s' is not a number", kv->key, kv->value, tok);
    int ip = find_par(r, id);
    if (ip < 0)
        return fail(r, s, kv, "%s = '%s': '%s' is neither a number nor a parameter", kv->key,
                    kv->value, id);
    out->val = 0;
    out->par = ip;
    out->neg = neg;
    return RC_OK;
}

static void none(vref *r, int count)
{
    for (int k = 0; k < count; k++) {
        r[k].val = 0;
        r[k].par = -1;
        r[k].neg = 0;
    }
}

static void init_input(vinput *in)
{
    none(&in->freq, 1);
    none(&in->wavelength, 1);
    none(&in->speed, 1);
    none(&in->amp, 1);
    none(&in->phase, 1);
    none(&in->phase_right, 1);
    none(&in->xref, 1);
    none(&in->smooth, 1);
    none(in->dir.c, 3);
    none(in->pt, 3);
    in->phase_scale = in->phase_right_scale = 1;
    in->node = -1;
}

static void init_elem(velem *e)
{
    none(&e->kser, 1);
    none(&e->scale, 1);
    none(e->pa, 3);
    none(e->pb, 3);
    none(e->dir.c, 3);
    e->node_a = e->node_b = -1;
}

static void init_output(voutput *o)
{
    none(o->pt, 3);
    none(o->dir.c, 3);
    o->node = -1;
}

static double ref_start(const reader *r, const vref *x)
{
    return vref_eval(x, r->pval);
}

static void trim_into(char *dst, size_t len, const char *src)
{
    while (isspace((unsigned char)*src))
        src++;
    snprintf(dst, len, "%s", src);
    size_t n = strlen(dst);
    while (n > 0 && isspace((unsigned char)dst[n - 1]))
        dst[--n] = '\0';
}

/* number or parameter; *present = whether the key was there */
static int get_ref(reader *r, rc_conf_sec *s, const char *key, int required, double def, vref *out,
                   int *present)
{
    rc_conf_kv *kv = rc_conf_get(s, key);
    if (present)
        *present = kv != NULL;
    if (!kv) {
        if (required)
            return fail(r, s, NULL, "missing key '%s'", key);
        out->val = def;
        out->par = -1;
        out->neg = 0;
        return RC_OK;
    }
    char tok[512];
    trim_into(tok, sizeof tok, kv->value);
    if (strpbrk(tok, ", \t"))
        return fail(r, s, kv, "%s = '%s': expected one value", key, kv->value);
    return parse_token(r, s, kv, tok, out);
}

/* a list of numbers or parameters separated by commas and/or blanks */
static int get_list(reader *r, rc_conf_sec *s, const char *key, int required, vref **out,
                    int *count, rc_conf_kv **kvout)
{
    rc_conf_kv *kv = rc_conf_get(s, key);
    *count = 0;
    *out = NULL;
    if (kvout)
        *kvout = kv;
    if (!kv)
        return required ? fail(r, s, NULL, "missing key '%s'", key) : RC_OK;
    int cap = 1;
    for (const char *p = kv->value; *p; p++)
        cap += (*p == ',' || isspace((unsigned char)*p));
    vref *v = rc_calloc((size_t)cap, sizeof *v);
    if (!v)
        return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    const char *p = kv->value;
    int n = 0;
    for (;;) {
        while (*p == ',' || isspace((unsigned char)*p))
            p++;
        if (!*p)
            break;
        size_t len = strcspn(p, ", \t");
        char tok[256];
        snprintf(tok, sizeof tok, "%.*s", (int)(len < 255 ? len : 255), p);
        if (parse_token(r, s, kv, tok, &v[n])) {
            free(v);
            return RC_ERR_CONFIG;
        }
        n++;
        p += len;
    }
    if (n == 0) {
        free(v);
        return fail(r, s, kv, "%s: no values", key);
    }
    *out = v;
    *count = n;
    return RC_OK;
}

/* three values x, y, z */
static int get_point(reader *r, rc_conf_sec *s, const char *key, vref out[3], int *present)
{
    vref *l = NULL;
    int n = 0;
    rc_conf_kv *kv;
    int st = get_list(r, s, key, 0, &l, &n, &kv);
    *present = kv != NULL;
    if (st)
        return st;
    if (!kv)
        return RC_OK;
    if (n != 3) {
        free(l);
        return fail(r, s, kv, "%s: expected three coordinates x, y, z (m), got %d", key, n);
    }
    memcpy(out, l, 3 * sizeof *l);
    free(l);
    return RC_OK;
}

static void zero_point(vref p[3])
{
    for (int k = 0; k < 3; k++) {
        p[k].val = 0;
        p[k].par = -1;
        p[k].neg = 0;
    }
}

/* direction: x y z, roll pitch yaw (each with an optional sign), or three components */
static int get_dir(reader *r, rc_conf_sec *s, const char *key, int required, int allow_rot, vdir *d,
                   int *present)
{
    rc_conf_kv *kv = rc_conf_get(s, key);
    if (present)
        *present = kv != NULL;
    if (!kv) {
        if (required)
            return fail(r, s, NULL, "missing key '%s'", key);
        d->kind = DIR_TRANS;
        zero_point(d->c);
        d->c[2].val = 1;
        return RC_OK;
    }
    char tok[256];
    trim_into(tok, sizeof tok, kv->value);
    const char *w = tok;
    double sg = 1;
    if (*w == '-' || *w == '+') {
        sg = *w == '-' ? -1 : 1;
        w++;
    }
    static const char *const names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    for (int k = 0; k < 6; k++)
        if (!rc_strcasecmp(w, names[k])) {
            if (k >= 3 && !allow_rot)
                return fail(r, s, kv, "%s = %s: a rotation is not allowed here (x, y or z)", key,
                            kv->value);
            d->kind = k < 3 ? DIR_TRANS : DIR_ROT;
            zero_point(d->c);
            d->c[k % 3].val = sg;
            return RC_OK;
        }
    vref *l = NULL;
    int n = 0;
    /* three components (a translation) */
    if (!strpbrk(tok, ", \t") && !isdigit((unsigned char)*w) && *w != '.')
        return fail(r, s, kv,
                    "%s = '%s': expected x, y, z, roll, pitch, yaw (optionally signed) or three "
                    "components",
                    key, kv->value);
    int st = get_list(r, s, key, 1, &l, &n, NULL);
    if (st)
        return st;
    if (n != 3) {
        free(l);
        return fail(r, s, kv, "%s: expected three components, got %d", key, n);
    }
    d->kind = DIR_TRANS;
    memcpy(d->c, l, 3 * sizeof *l);
    free(l);
    double nn = 0;
    for (int k = 0; k < 3; k++)
        nn += pow(ref_start(r, &d->c[k]), 2);
    if (!(nn > 0))
        return fail(r, s, kv, "%s = %s: a zero direction", key, kv->value);
    return RC_OK;
}

static int get_word(reader *r, rc_conf_sec *s, const char *key, int required,
                    const char *const *words, int *out, int def)
{
    rc_conf_kv *kv = rc_conf_get(s, key);
    if (!kv) {
        if (required)
            return fail(r, s, NULL, "missing key '%s'", key);
        *out = def;
        return RC_OK;
    }
    char tok[256];
    trim_into(tok, sizeof tok, kv->value);
    for (int k = 0; words[k]; k++)
        if (!rc_strcasecmp(tok, words[k])) {
            *out = k;
            return RC_OK;
        }
    char list[512] = "";
    size_t len = 0;
    for (int k = 0; words[k] && len < sizeof list - 32; k++)
        len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", k ? ", " : "", words[k]);
    return fail(r, s, kv, "%s = '%s': expected one of %s", key, kv->value, list);
}

/* a value given by a parameter: the condition is kept for other parameter values */
static int add_rule(reader *r, rc_conf_sec *s, const rc_conf_kv *kv, const char *key,
                    const vref *x, int strict)
{
    rc_vehicle *v = r->v;
    vrule *nr = realloc(v->rules, sizeof *nr * (size_t)(v->nrules + 1));
    if (!nr)
        return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    v->rules = nr;
    char sb[600], where[1200];
    snprintf(where, sizeof where, "%s:%d: %s: %s", r->c->path, kv ? kv->line : s->line,
             rc_conf_secname(s, sb, sizeof sb), key);
    vrule *rule = &v->rules[v->nrules];
    rule->x = *x;
    rule->strict = strict;
    rule->where = rc_strdup(where);
    if (!rule->where)
        return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    v->nrules++;
    return RC_OK;
}

/* a value that must be > 0 (or >= 0) at the starting parameters, and at any others when a
 * parameter gives it */
static int check_sign(reader *r, rc_conf_sec *s, const char *key, const vref *x, int strict)
{
    double val = ref_start(r, x);
    rc_conf_kv *kv = rc_conf_get(s, key);
    if (strict ? val > 0 : val >= 0)
        return x->par >= 0 ? add_rule(r, s, kv, key, x, strict) : RC_OK;
    return fail(r, s, kv, "%s = %g must be %s", key, val, strict ? "positive" : "non-negative");
}

static int find_body(const rc_vehicle *v, const char *name)
{
    for (int i = 0; i < v->nb; i++)
        if (!rc_strcasecmp(v->b[i].name, name))
            return i;
    return -1;
}

static int find_input(const rc_vehicle *v, const char *name)
{
    for (int i = 0; i < v->ni; i++)
        if (!rc_strcasecmp(v->in[i].name, name))
            return i;
    return -1;
}

static int find_elem(const rc_vehicle *v, const char *name)
{
    for (int i = 0; i < v->ne; i++)
        if (v->e[i].name && !rc_strcasecmp(v->e[i].name, name))
            return i;
    return -1;
}

/* A body, or NAME:NODE on a flexbody (the node an interface node; -1 on a rigid body). */
static int find_body_node(reader *r, rc_conf_sec *s, const char *key, const char *tok, int *out,
                          int *node)
{
    char name[256];
    int has = rc_veh_flex_split(tok, name, sizeof name, node);
    rc_conf_kv *kv = rc_conf_get(s, key);
    if (has < 0)
        return fail(r, s, kv, "%s = %s: expected NAME:NODE with a node number", key, tok);
    *out = find_body(r->v, name);
    if (*out < 0)
        return RC_ERR_NOTFOUND;
    const vflex *f = r->v->b[*out].flex;
    if (f && !has)
        return fail(r, s, kv, "%s = %s: '%s' is a flexbody: name its node, %s = %s:NODE", key, tok,
                    name, key, name);
    if (!f && has)
        return fail(r, s, kv, "%s = %s: '%s' is a rigid body (NAME:NODE is for flexbodies)", key,
                    tok, name);
    /* outputs may read output-only nodes; elements and inputs attach at the interface */
    int any = !rc_strcasecmp(s->type, "output");
    if (f && !rc_veh_flex_has_node(f, *node, any))
        return fail(r, s, kv, "%s = %s: node %d is not in the interface%s of flexbody '%s'", key,
                    tok, *node, any ? " or output_nodes" : "", name);
    return RC_OK;
}

/* a body reference key */
static int get_body(reader *r, rc_conf_sec *s, const char *key, int *out, int *node)
{
    const char *name = NULL;
    if (rc_conf_str(r->c, s, key, 1, &name, r->err))
        return RC_ERR_CONFIG;
    char tok[256];
    trim_into(tok, sizeof tok, name);
    int st = find_body_node(r, s, key, tok, out, node);
    if (st == RC_ERR_NOTFOUND)
        return fail(r, s, rc_conf_get(s, key), "%s = %s: no body of that name", key, tok);
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * sections
 * ------------------------------------------------------------------------------------------- */
static int read_model(reader *r)
{
    rc_vehicle *v = r->v;
    rc_conf_sec *s = rc_conf_find(r->c, "model", NULL);
    v->g = 9.80665;
    const char *name = NULL;
    if (s) {
        if (*s->name)
            return fail(r, s, NULL, "the [model] section takes no name (use name = ...)");
        if (rc_conf_str(r->c, s, "name", 0, &name, r->err))
            return RC_ERR_CONFIG;
        static const char *const onoff[] = {"off", "on", "no", "yes", "false", "true", NULL};
        int g = 0;
        if (get_word(r, s, "gravity", 0, onoff, &g, 0))
            return RC_ERR_CONFIG;
        v->gravity = g % 2;
        v->gref.val = v->g;
        v->gref.par = -1;
        v->gref.neg = 0;
    }
    if (!name) {
        const char *b = strrchr(r->c->path, '/');
        b = b ? b + 1 : r->c->path;
        char stem[256];
        snprintf(stem, sizeof stem, "%.*s", (int)strcspn(b, "."), b);
        v->name = rc_strdup(stem);
    } else {
        v->name = rc_strdup(name);
    }
    return v->name ? RC_OK : RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
}

/* [model] g may be a parameter: read after the parameters */
static int read_model_g(reader *r)
{
    rc_vehicle *v = r->v;
    v->gref.val = 9.80665;
    v->gref.par = -1;
    v->gref.neg = 0;
    rc_conf_sec *s = rc_conf_find(r->c, "model", NULL);
    if (!s)
        return RC_OK;
    if (get_ref(r, s, "g", 0, 9.80665, &v->gref, NULL) || check_sign(r, s, "g", &v->gref, 1))
        return RC_ERR_CONFIG;
    return RC_OK;
}

/* The [TYPE NAME] sections in file order: the next one after *i (start with -1), marked used;
 * NULL at the end, or for a section without a name (*st then holds the reported error; else 0). */
static rc_conf_sec *next_section(reader *r, const char *type, int *i, int *st)
{
    *st = 0;
    while (++*i < r->c->nsec) {
        rc_conf_sec *s = &r->c->sec[*i];
        if (rc_strcasecmp(s->type, type))
            continue;
        s->used = 1;
        if (!*s->name) {
            *st = fail(r, s, NULL, "%s %s needs a name: [%s NAME]",
                       strchr("aeiou", type[0]) ? "an" : "a", type, type);
            return NULL;
        }
        return s;
    }
    return NULL;
}

static int read_parameters(reader *r)
{
    int n = rc_conf_count(r->c, "parameter");
    r->pname = rc_calloc((size_t)n + 1, sizeof(char *));
    r->punit = rc_calloc((size_t)n + 1, sizeof(char *));
    r->pval = rc_calloc((size_t)n + 1, sizeof(double));
    if (!r->pname || !r->punit || !r->pval)
        return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    int st;
    rc_conf_sec *s;
    for (int i = -1; (s = next_section(r, "parameter", &i, &st));) {
        if (!is_ident(s->name))
            return fail(r, s, NULL,
                        "'%s' is not a valid parameter name (letters, digits, '_' and '.', "
                        "starting with a letter)",
                        s->name);
        double val;
        if (rc_conf_num(r->c, s, "value", 1, &val, r->err))
            return RC_ERR_CONFIG;
        const char *unit = "";
        if (rc_conf_str(r->c, s, "unit", 0, &unit, r->err))
            return RC_ERR_CONFIG;
        r->pname[r->npar] = s->name;
        r->punit[r->npar] = (char *)unit;
        r->pval[r->npar] = val;
        r->npar++;
    }
    if (st)
        return st;
    int ie = find_par(r, "excitation");
    if (ie < 0) {
        ie = r->npar;
        r->pname[r->npar] = "excitation";
        r->punit[r->npar] = "";
        r->pval[r->npar] = 1.0;
        r->npar++;
    }
    r->v->npar = r->npar;
    r->v->exc_par = ie;
    return RC_OK;
}

/* [flexbody NAME] sections, appended to the bodies (vehicle_flex.c reduces them) */
static int read_flexbodies(reader *r)
{
    rc_vehicle *v = r->v;
    int st;
    rc_conf_sec *s;
    for (int i = -1; (s = next_section(r, "flexbody", &i, &st));) {
        if (find_body(v, s->name) >= 0)
            return fail(r, s, NULL, "'%s' is already the name of a body", s->name);
        if (v->gravity)
            return fail(r, s, NULL, "flexbodies need gravity = off (their weight is not modelled)");
        vbody *b = &v->b[v->nb++];
        none(&b->mass, 1);
        none(b->cg, 3);
        none(b->I, 6);
        for (int k = 0; k < RC_DOF_COUNT; k++)
            b->coord[k] = -1;
        b->name = rc_strdup(s->name);
        b->line = s->line;
        if (!b->name)
            return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
        if ((st = rc_veh_flex_read(v, r->c, s, b, r->err)))
            return st;
    }
    return st;
}

static int read_bodies(reader *r)
{
    rc_vehicle *v = r->v;
    int n = rc_conf_count(r->c, "body") + rc_conf_count(r->c, "flexbody");
    v->b = rc_calloc((size_t)n + 1, sizeof *v->b);
    if (!v->b)
        return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    static const char *const dofn[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    static const char *const ikey[6] = {"Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"};
    int st;
    rc_conf_sec *s;
    for (int i = -1; (s = next_section(r, "body", &i, &st));) {
        if (!rc_strcasecmp(s->name, "ground") ||
            !(prefix_ci(s->name, "road ") && rc_strcasecmp(s->name, "road")))
            return fail(r, s, NULL, "'%s' is reserved ('ground' and 'road NAME' are element ends)",
                        s->name);
        vbody *b = &v->b[v->nb++];
        none(&b->mass, 1);
        none(b->cg, 3);
        none(b->I, 6);
        b->name = rc_strdup(s->name);
        b->line = s->line;
        if (get_ref(r, s, "mass", 1, 0, &b->mass, NULL) || check_sign(r, s, "mass", &b->mass, 1))
            return RC_ERR_CONFIG;
        for (int k = 0; k < RC_DOF_COUNT; k++)
            b->coord[k] = -1;
        rc_conf_kv *kv = rc_conf_get(s, "dofs");
        if (!kv)
            return fail(r, s, NULL, "missing key 'dofs' (any of x y z roll pitch yaw)");
        int active[6] = {0};
        const char *p = kv->value;
        int count = 0;
        for (;;) {
            while (*p == ',' || isspace((unsigned char)*p))
                p++;
            if (!*p)
                break;
            size_t len = strcspn(p, ", \t");
            int k;
            for (k = 0; k < 6; k++)
                if (strlen(dofn[k]) == len && !ncmp_ci(p, dofn[k], len))
                    break;
            if (k == 6)
                return fail(r, s, kv, "dofs: '%.*s' is not one of x y z roll pitch yaw", (int)len,
                            p);
            if (active[k])
                return fail(r, s, kv, "dofs: '%s' is listed twice", dofn[k]);
            active[k] = 1;
            count++;
            p += len;
        }
        if (!count)
            return fail(r, s, kv, "dofs: no degree of freedom");
        for (int k = 0; k < 6; k++)
            b->coord[k] = active[k] ? 1 : -1;
        int present;
        zero_point(b->cg);
        if (get_point(r, s, "cg", b->cg, &present))
            return RC_ERR_CONFIG;
        for (int k = 0; k < 6; k++) {
            int need = k < 3 && active[3 + k];
            if (get_ref(r, s, ikey[k], need, 0, &b->I[k], &present))
                return RC_ERR_CONFIG;
            if (k < 3 && present && check_sign(r, s, ikey[k], &b->I[k], 1))
                return RC_ERR_CONFIG;
        }
        /* the active rotational inertia block must be positive definite */
        double Ixx = ref_start(r, &b->I[0]), Iyy = ref_start(r, &b->I[1]),
               Izz = ref_start(r, &b->I[2]), Ixy = ref_start(r, &b->I[3]),
               Ixz = ref_start(r, &b->I[4]), Iyz = ref_start(r, &b->I[5]);
        double A[3][3] = {{Ixx, -Ixy, -Ixz}, {-Ixy, Iyy, -Iyz}, {-Ixz, -Iyz, Izz}};
        int idx[3], m = 0;
        for (int k = 0; k < 3; k++)
            if (active[3 + k])
                idx[m++] = k;
        double d1 = m >= 1 ? A[idx[0]][idx[0]] : 1;
        double d2 =
            m >= 2 ? A[idx[0]][idx[0]] * A[idx[1]][idx[1]] - A[idx[0]][idx[1]] * A[idx[1]][idx[0]]
                   : 1;
        double d3 = m == 3 ? Ixx * (Iyy * Izz - Iyz * Iyz) - Ixy * (Ixy * Izz + Iyz * Ixz) +
                                 -Ixz * (Ixy * Iyz + Iyy * Ixz)
                           : 1;
        if (!(d1 > 0 && d2 > 0 && d3 > 0))
            return fail(r, s, NULL,
                        "the inertia matrix of the active rotations is not positive "
                        "definite (check Ixx, Iyy, Izz and the products)");
    }
    if (st || (st = read_flexbodies(r)))
        return st;
    if (v->nb == 0)
        return RC_ERR(r->err, RC_ERR_CONFIG, "%s:1: a vehicle model needs at least one [body]",
                      r->c->path);
    /* coordinates in body order */
    int nq = 0;
    for (int i = 0; i < v->nb; i++) {
        v->b[i].first = nq;
        for (int k = 0; k < 6; k++)
            if (v->b[i].coord[k] >= 0)
                v->b[i].coord[k] = nq++;
        if (v->b[i].flex)
            nq += v->b[i].flex->s;
        v->b[i].ncoord = nq - v->b[i].first;
    }
    v->nq = nq;
    v->coord_body = rc_calloc((size_t)nq, sizeof(int));
    v->coord_dof = rc_calloc((size_t)nq, sizeof(int));
    if (!v->coord_body || !v->coord_dof)
        return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    for (int i = 0; i < v->nb; i++) {
        for (int k = 0; k < 6; k++)
            if (v->b[i].coord[k] >= 0) {
                v->coord_body[v->b[i].coord[k]] = i;
                v->coord_dof[v->b[i].coord[k]] = k;
            }
        for (int j = 0; v->b[i].flex && j < v->b[i].flex->s; j++) {
            v->coord_body[v->b[i].first + j] = i;
            v->coord_dof[v->b[i].first + j] = RC_DOF_COUNT + j; /* flexbody coordinate j */
        }
    }
    return RC_OK;
}

/* a phase from `key` (rad) or `key_deg` (degrees); *scale receives the factor to radians */
static int get_phase(reader *r, rc_conf_sec *s, const char *key, vref *out, double *scale,
                     int *present)
{
    char kd[64];
    snprintf(kd, sizeof kd, "%s_deg", key);
    int pr = 0, pd = 0;
    if (get_ref(r, s, key, 0, 0, out, &pr))
        return RC_ERR_CONFIG;
    vref deg;
    if (get_ref(r, s, kd, 0, 0, &deg, &pd))
        return RC_ERR_CONFIG;
    if (pr && pd)
        return fail(r, s, rc_conf_get(s, kd), "give %s (rad) or %s (degrees), not both", key, kd);
    *scale = 1;
    if (pd) {
        *out = deg;
        *scale = kPi / 180;
    }
    if (present)
        *present = pr || pd;
    return RC_OK;
}

static int read_frequency(reader *r, rc_conf_sec *s, vinput *in, int allow_speed)
{
    int pf, pw, pv, pl;
    vref f, w, V;
    if (get_ref(r, s, "frequency", 0, 0, &f, &pf) ||
        get_ref(r, s, "angular_frequency", 0, 0, &w, &pw))
        return RC_ERR_CONFIG;
    pv = 0;
    if (allow_speed && get_ref(r, s, "speed", 0, 0, &V, &pv))
        return RC_ERR_CONFIG;
    pl = 0;
    if (allow_speed && get_ref(r, s, "wavelength", 0, 0, &in->wavelength, &pl))
        return RC_ERR_CONFIG;
    in->has_wavelength = pl;
    /* speed with frequency (no wavelength): the speed only sets the wheels' delays x/V, so a
     * continuation in frequency keeps the speed (the wavelength V/f follows) */
    int speed_delays = pv && (pf || pw) && !pl;
    int count = pf + pw + pv - speed_delays;
    if (count == 0)
        return fail(r, s, NULL,
                    allow_speed
                        ? "missing key 'frequency' (Hz; or angular_frequency in rad/s, or speed "
                          "with wavelength)"
                        : "missing key 'frequency' (Hz; or angular_frequency in rad/s)");
    if (count > 1)
        return fail(r, s, rc_conf_get(s, pv ? "speed" : "angular_frequency"),
                    "give only one of frequency, angular_frequency%s",
                    allow_speed ? ", speed" : "");
    const char *key = pf ? "frequency" : pw ? "angular_frequency" : "speed";
    in->freq_line = rc_conf_get(s, key)->line;
    in->fkind = pf ? FREQ_HZ : pw ? FREQ_RAD : FREQ_SPEED;
    in->freq = pf ? f : pw ? w : V;
    in->speed_factor = 1;
    if (check_sign(r, s, key, &in->freq, 1))
        return RC_ERR_CONFIG;
    if (speed_delays) {
        in->speed = V;
        in->has_speed = 1;
        if (check_sign(r, s, "speed", &in->speed, 1))
            return RC_ERR_CONFIG;
    }
    if (pl && check_sign(r, s, "wavelength", &in->wavelength, 1))
        return RC_ERR_CONFIG;
    if (pv && !pl && !speed_delays)
        return fail(r, s, rc_conf_get(s, "speed"), "speed needs a wavelength (m)");
    if (allow_speed) {
        rc_conf_kv *ku = rc_conf_get(s, "speed_unit");
        int unit = -1;
        if (ku) {
            if (!pv)
                return fail(r, s, ku, "speed_unit without speed");
            static const char *const units[] = {"m/s", "km/h", "kmh", "kph", NULL};
            if (get_word(r, s, "speed_unit", 1, units, &unit, 0))
                return RC_ERR_CONFIG;
        } else if (pv && V.par >= 0) {
            const char *pu = r->punit[V.par];
            if (!rc_strcasecmp(pu, "km/h"))
                unit = 1;
        }
        if (unit >= 1)
            in->speed_factor = 1 / 3.6;
    }
    return RC_OK;
}

static int read_inputs(reader *r)
{
    rc_vehicle *v = r->v;
    int n = rc_conf_count(r->c, "input");
    v->in = rc_calloc((size_t)n + 1, sizeof *v->in);
    if (!v->in)
        return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    int st;
    rc_conf_sec *s;
    for (int i = -1; (s = next_section(r, "input", &i, &st));) {
        vinput *in = &v->in[v->ni++];
        init_input(in);
        in->name = rc_strdup(s->name);
        in->line = s->line;
        in->body = -1;
        static const char *const types[] = {"road", "force", NULL};
        if (get_word(r, s, "type", 1, types, &in->type, 0))
            return RC_ERR_CONFIG;
        int present;
        if (get_phase(r, s, "phase", &in->phase, &in->phase_scale, &present))
            return RC_ERR_CONFIG;
        if (in->type == INPUT_FORCE) {
            if (get_body(r, s, "body", &in->body, &in->node))
                return RC_ERR_CONFIG;
            zero_point(in->pt);
            if (get_point(r, s, "point", in->pt, &present))
                return RC_ERR_CONFIG;
            if (!present)
                memcpy(in->pt, v->b[in->body].cg, sizeof in->pt);
            if (get_dir(r, s, "direction", 1, 1, &in->dir, NULL))
                return RC_ERR_CONFIG;
            if (get_ref(r, s, "amplitude", 1, 0, &in->amp, NULL))
                return RC_ERR_CONFIG;
            if (read_frequency(r, s, in, 0))
                return RC_ERR_CONFIG;
            continue;
        }
        static const char *const profiles[] = {"sine", "harmonics", "table", NULL};
        if (get_word(r, s, "profile", 0, profiles, &in->prof, PROF_SINE))
            return RC_ERR_CONFIG;
        if (read_frequency(r, s, in, 1))
            return RC_ERR_CONFIG;
        if (get_phase(r, s, "phase_right", &in->phase_right, &in->phase_right_scale,
                      &in->has_phase_right))
            return RC_ERR_CONFIG;
        if (get_ref(r, s, "reference_x", 0, 0, &in->xref, &in->has_xref))
            return RC_ERR_CONFIG;
        if (get_dir(r, s, "direction", 0, 0, &in->dir, NULL))
            return RC_ERR_CONFIG;
        in->amp.val = 1;
        in->amp.par = -1;
        if (in->prof == PROF_SINE) {
            if (get_ref(r, s, "amplitude", 1, 0, &in->amp, NULL))
                return RC_ERR_CONFIG;
        } else if (in->prof == PROF_HARMONICS) {
            rc_conf_kv *ka, *kp;
            int np = 0;
            if (get_list(r, s, "amplitudes", 1, &in->ha, &in->nh, &ka) ||
                get_list(r, s, "phases", 0, &in->hp, &np, &kp))
                return RC_ERR_CONFIG;
            if (kp && np != in->nh)
                return fail(r, s, kp, "phases: %d values for %d amplitudes", np, in->nh);
            if (!kp) {
                in->hp = rc_calloc((size_t)in->nh, sizeof *in->hp);
                if (!in->hp)
                    return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
                for (int k = 0; k < in->nh; k++)
                    in->hp[k].par = -1;
            }
        } else {
            rc_conf_kv *kx, *kh;
            int nhh = 0;
            if (get_list(r, s, "positions", 1, &in->ha, &in->nh, &kx) ||
                get_list(r, s, "heights", 1, &in->hp, &nhh, &kh))
                return RC_ERR_CONFIG;
            if (nhh != in->nh)
                return fail(r, s, kh, "heights: %d values for %d positions", nhh, in->nh);
            if (in->nh < 2)
                return fail(r, s, kx, "positions: a table needs at least two points");
            if (!in->has_wavelength)
                return fail(r, s, NULL, "profile = table needs a wavelength (m)");
            if (get_ref(r, s, "smooth", 0, 0, &in->smooth, NULL) ||
                check_sign(r, s, "smooth", &in->smooth, 0))
                return RC_ERR_CONFIG;
            double lam = ref_start(r, &in->wavelength), w = ref_start(r, &in->smooth);
            double prev = -INFINITY;
            for (int k = 0; k < in->nh; k++) {
                double x = ref_start(r, &in->ha[k]);
                if (!(x > prev))
                    return fail(r, s, kx, "positions must increase");
                if (x < 0 || x >= lam)
                    return fail(r, s, kx, "positions must lie in [0, wavelength) = [0, %g)", lam);
                prev = x;
            }
            double x0 = ref_start(r, &in->ha[0]), minseg = lam - (prev - x0);
            for (int k = 1; k < in->nh; k++)
                minseg = fmin(minseg, ref_start(r, &in->ha[k]) - ref_start(r, &in->ha[k - 1]));
            if (w >= minseg)
                return fail(r, s, rc_conf_get(s, "smooth"),
                            "smooth = %g must be smaller than the shortest segment (%g m)", w,
                            minseg);
        }
    }
    if (st)
        return st;
    return RC_OK;
}

/* ---------------------------------------------------------------------------------------------
 * elements and their laws
 * ------------------------------------------------------------------------------------------- */
static int alloc_coef(reader *r, velem *e, int n)
{
    e->coef = rc_calloc((size_t)n, sizeof *e->coef);
    e->ncoef = n;
    if (!e->coef)
        return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    for (int k = 0; k < n; k++)
        e->coef[k].par = -1;
    return RC_OK;
}

static int read_table(reader *r, rc_conf_sec *s, velem *e, const char *xkey, const char *ykey,
                      int monotone)
{
    vref *x = NULL, *y = NULL;
    int nx = 0, ny = 0;
    rc_conf_kv *kx, *ky;
    if (get_list(r, s, xkey, 1, &x, &nx, &kx) || get_list(r, s, ykey, 1, &y, &ny, &ky)) {
        free(x);
        return RC_ERR_CONFIG;
    }
    int st = RC_OK;
    if (nx != ny)
        st = fail(r, s, ky, "%s: %d values for %d %s", ykey, ny, nx, xkey);
    else if (nx < 2)
        st = fail(r, s, kx, "%s: a table needs at least two points", xkey);
    if (!st && !(st = alloc_coef(r, e, 2 + 2 * nx))) {
        e->coef[0].val = nx;
        st = get_ref(r, s, "smooth", 0, 0, &e->coef[1], NULL);
        if (!st)
            st = check_sign(r, s, "smooth", &e->coef[1], 0);
        for (int k = 0; k < nx; k++) {
            e->coef[2 + k] = x[k];
            e->coef[2 + nx + k] = y[k];
        }
        double w = ref_start(r, &e->coef[1]);
        for (int k = 1; !st && k < nx; k++) {
            double a = ref_start(r, &x[k - 1]), b = ref_start(r, &x[k]);
            if (!(b > a))
                st = fail(r, s, kx, "%s must increase", xkey);
            else if (w >= b - a)
                st = fail(r, s, rc_conf_get(s, "smooth"),
                          "smooth = %g must be smaller than the shortest segment (%g)", w, b - a);
            else if (monotone && !(ref_start(r, &y[k]) > ref_start(r, &y[k - 1])))
                st = fail(r, s, ky, "%s must increase with %s for a damper in a Maxwell element",
                          ykey, xkey);
        }
    }
    free(x);
    free(y);
    return st;
}

/* a damper in a Maxwell element must have an increasing force-velocity curve (it is inverted):
 * F'(v) > 0 checked on a grid over -20..20 m/s that is fine near v = 0 */
static int check_monotone(reader *r, rc_conf_sec *s, velem *e)
{
    double *c = rc_calloc((size_t)e->ncoef + 1, sizeof(double));
    if (!c)
        return fail(r, s, NULL, "out of memory");
    for (int k = 0; k < e->ncoef; k++)
        c[k] = ref_start(r, &e->coef[k]);
    int st = RC_OK;
    for (int i = -4000; i <= 4000 && !st; i++) {
        double x = i / 4000.0, v = 20 * x * x * x, F, Fs, Fv;
        e->law->eval(0, v, c, &F, &Fs, &Fv);
        if (!(Fv > 0))
            st = fail(r, s, NULL,
                      "the damper's force does not increase with velocity near v = %.3g m/s "
                      "(slope %.3g): a Maxwell element needs an invertible damper law",
                      v, Fv);
    }
    free(c);
    return st;
}

/* damper keys: c | c_rebound, c_jounce | c, c_high, v_knee | velocities, forces */
static int read_damper(reader *r, rc_conf_sec *s, velem *e, int in_maxwell)
{
    int has_c = rc_conf_get(s, "c") != NULL, has_r = rc_conf_get(s, "c_rebound") != NULL,
        has_j = rc_conf_get(s, "c_jounce") != NULL, has_h = rc_conf_get(s, "c_high") != NULL,
        has_k = rc_conf_get(s, "v_knee") != NULL, has_v = rc_conf_get(s, "velocities") != NULL,
        has_f = rc_conf_get(s, "forces") != NULL;
    const char *law = in_maxwell ? "maxwell" : "damper";
    if (has_v || has_f) {
        if (has_c || has_r || has_j || has_h || has_k)
            return fail(r, s,
                        rc_conf_get(s, has_c   ? "c"
                                       : has_r ? "c_rebound"
                                       : has_j ? "c_jounce"
                                       : has_h ? "c_high"
                                               : "v_knee"),
                        "a velocity-force table (velocities, forces) takes no damping "
                        "coefficients");
        e->law = &rc_law_damper_table;
        return read_table(r, s, e, "velocities", "forces", in_maxwell);
    }
    if (has_r || has_j) {
        if (!(has_r && has_j))
            return fail(r, s, NULL,
                        "law = %s: an asymmetric damper needs both c_rebound and "
                        "c_jounce (N s/m)",
                        law);
        if (has_c || has_h)
            return fail(r, s, rc_conf_get(s, has_c ? "c" : "c_high"),
                        "an asymmetric damper (c_rebound, c_jounce) takes no c or c_high (use "
                        "c_rebound_high and c_jounce_high for a digressive one)");
        int has_rh = rc_conf_get(s, "c_rebound_high") != NULL,
            has_jh = rc_conf_get(s, "c_jounce_high") != NULL;
        if (has_rh || has_jh || has_k) {
            if (!(has_rh && has_jh && has_k))
                return fail(r, s, NULL,
                            "law = %s: an asymmetric digressive damper needs c_rebound, c_jounce, "
                            "c_rebound_high, c_jounce_high (N s/m) and v_knee (m/s)",
                            law);
            e->law = &rc_law_asym_digressive;
            if (alloc_coef(r, e, 6) || get_ref(r, s, "c_rebound", 1, 0, &e->coef[0], NULL) ||
                get_ref(r, s, "c_jounce", 1, 0, &e->coef[1], NULL) ||
                get_ref(r, s, "c_rebound_high", 1, 0, &e->coef[2], NULL) ||
                get_ref(r, s, "c_jounce_high", 1, 0, &e->coef[3], NULL) ||
                get_ref(r, s, "v_knee", 1, 0, &e->coef[4], NULL) ||
                get_ref(r, s, "smooth", 0, 0, &e->coef[5], NULL) ||
                check_sign(r, s, "c_rebound", &e->coef[0], 0) ||
                check_sign(r, s, "c_jounce", &e->coef[1], 0) ||
                check_sign(r, s, "c_rebound_high", &e->coef[2], 0) ||
                check_sign(r, s, "c_jounce_high", &e->coef[3], 0) ||
                check_sign(r, s, "v_knee", &e->coef[4], 1) ||
                check_sign(r, s, "smooth", &e->coef[5], 0))
                return RC_ERR_CONFIG;
            if (ref_start(r, &e->coef[5]) >= 2 * ref_start(r, &e->coef[4]))
                return fail(r, s, rc_conf_get(s, "smooth"), "smooth must be below 2 v_knee");
        } else {
            e->law = &rc_law_asymmetric;
            if (alloc_coef(r, e, 3) || get_ref(r, s, "c_rebound", 1, 0, &e->coef[0], NULL) ||
                get_ref(r, s, "c_jounce", 1, 0, &e->coef[1], NULL) ||
                get_ref(r, s, "smooth", 0, 0, &e->coef[2], NULL) ||
                check_sign(r, s, "c_rebound", &e->coef[0], 0) ||
                check_sign(r, s, "c_jounce", &e->coef[1], 0) ||
                check_sign(r, s, "smooth", &e->coef[2], 0))
                return RC_ERR_CONFIG;
        }
        return in_maxwell ? check_monotone(r, s, e) : RC_OK;
    }
    if (has_h || has_k) {
        if (!(has_c && has_h && has_k))
            return fail(r, s, NULL,
                        "law = %s: a digressive damper needs c, c_high (N s/m) and v_knee (m/s)",
                        law);
        e->law = &rc_law_digressive;
        if (alloc_coef(r, e, 4) || get_ref(r, s, "c", 1, 0, &e->coef[0], NULL) ||
            get_ref(r, s, "c_high", 1, 0, &e->coef[1], NULL) ||
            get_ref(r, s, "v_knee", 1, 0, &e->coef[2], NULL) ||
            get_ref(r, s, "smooth", 0, 0, &e->coef[3], NULL) ||
            check_sign(r, s, "c", &e->coef[0], in_maxwell) ||
            check_sign(r, s, "c_high", &e->coef[1], in_maxwell) ||
            check_sign(r, s, "v_knee", &e->coef[2], 1) ||
            check_sign(r, s, "smooth", &e->coef[3], 0))
            return RC_ERR_CONFIG;
        if (ref_start(r, &e->coef[3]) >= 2 * ref_start(r, &e->coef[2]))
            return fail(r, s, rc_conf_get(s, "smooth"), "smooth must be below 2 v_knee");
        return RC_OK;
    }
    if (!has_c)
        return fail(r, s, NULL,
                    "law = %s needs c (N s/m), or c_rebound and c_jounce, or c, c_high and "
                    "v_knee, or velocities and forces",
                    law);
    e->law = &rc_law_damper;
    if (alloc_coef(r, e, 1) || get_ref(r, s, "c", 1, 0, &e->coef[0], NULL) ||
        check_sign(r, s, "c", &e->coef[0], in_maxwell))
        return RC_ERR_CONFIG;
    return RC_OK;
}

static int read_law(reader *r, rc_conf_sec *s, velem *e)
{
    static const char *const laws[] = {"spring", "poly",    "table", "stop",
                                       "damper", "maxwell", NULL};
    int law;
    if (get_word(r, s, "law", 1, laws, &law, 0))
        return RC_ERR_CONFIG;
    switch (law) {
    case 0:
        e->law = &rc_law_spring;
        if (alloc_coef(r, e, 2) || get_ref(r, s, "k", 1, 0, &e->coef[0], NULL) ||
            get_ref(r, s, "preload", 0, 0, &e->coef[1], NULL))
            return RC_ERR_CONFIG;
        return RC_OK;
    case 1: {
        e->law = &rc_law_poly;
        int p1, p2, p3;
        if (alloc_coef(r, e, 3) || get_ref(r, s, "k1", 0, 0, &e->coef[0], &p1) ||
            get_ref(r, s, "k2", 0, 0, &e->coef[1], &p2) ||
            get_ref(r, s, "k3", 0, 0, &e->coef[2], &p3))
            return RC_ERR_CONFIG;
        if (!(p1 || p2 || p3))
            return fail(r, s, NULL,
                        "law = poly needs at least one of k1 (N/m), k2 (N/m^2), k3 "
                        "(N/m^3)");
        return RC_OK;
    }
    case 2:
        e->law = &rc_law_table;
        return read_table(r, s, e, "displacements", "forces", 0);
    case 3: {
        static const char *const sides[] = {"bump", "rebound", NULL};
        int side;
        if (get_word(r, s, "side", 1, sides, &side, 0))
            return RC_ERR_CONFIG;
        e->law = side ? &rc_law_stop_rebound : &rc_law_stop_bump;
        if (alloc_coef(r, e, 3) || get_ref(r, s, "clearance", 1, 0, &e->coef[0], NULL) ||
            get_ref(r, s, "k", 1, 0, &e->coef[1], NULL) ||
            get_ref(r, s, "smooth", 0, 0, &e->coef[2], NULL) ||
            check_sign(r, s, "clearance", &e->coef[0], 0) ||
            check_sign(r, s, "smooth", &e->coef[2], 0))
            return RC_ERR_CONFIG;
        return RC_OK;
    }
    case 4:
        return read_damper(r, s, e, 0);
    default:
        e->maxwell = 1;
        if (get_ref(r, s, "k_series", 1, 0, &e->kser, NULL) ||
            check_sign(r, s, "k_series", &e->kser, 1))
            return RC_ERR_CONFIG;
        return read_damper(r, s, e, 1);
    }
}

static int read_elements(reader *r)
{
    rc_vehicle *v = r->v;
    int n = rc_conf_count(r->c, "element");
    v->e = rc_calloc((size_t)n + 1, sizeof *v->e);
    if (!v->e)
        return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    int st;
    rc_conf_sec *s;
    for (int i = -1; (s = next_section(r, "element", &i, &st));) {
        velem *e = &v->e[v->ne++];
        init_elem(e);
        e->name = rc_strdup(s->name);
        e->line = s->line;
        e->scale.val = 1;
        e->scale.par = -1;
        e->state = -1;
        if (get_body(r, s, "from", &e->from, &e->node_a))
            return RC_ERR_CONFIG;
        const char *to = NULL;
        if (rc_conf_str(r->c, s, "to", 1, &to, r->err))
            return RC_ERR_CONFIG;
        char tok[256];
        trim_into(tok, sizeof tok, to);
        rc_conf_kv *kto = rc_conf_get(s, "to");
        if (!rc_strcasecmp(tok, "ground")) {
            e->to_kind = END_GROUND;
        } else if (!prefix_ci(tok, "road") && (tok[4] == '\0' || isspace((unsigned char)tok[4]))) {
            char nm[256];
            trim_into(nm, sizeof nm, tok + 4);
            if (!*nm)
                return fail(r, s, kto, "to = road: name the input (to = road NAME)");
            e->to_kind = END_ROAD;
            e->to = find_input(v, nm);
            if (e->to < 0)
                return fail(r, s, kto, "to = %s: no [input %s]", tok, nm);
            if (v->in[e->to].type != INPUT_ROAD)
                return fail(r, s, kto, "to = %s: input '%s' is a force, not a road input", tok, nm);
        } else {
            e->to_kind = END_BODY;
            int fst = find_body_node(r, s, "to", tok, &e->to, &e->node_b);
            if (fst == RC_ERR_NOTFOUND)
                return fail(r, s, kto, "to = %s: no body of that name (or ground, or road NAME)",
                            tok);
            if (fst)
                return fst;
            if (e->to == e->from)
                return fail(r, s, kto, "to = %s: an element must join two different bodies", tok);
        }
        int pp, pa, pb;
        vref p[3];
        zero_point(p);
        if (get_point(r, s, "point", p, &pp) || get_point(r, s, "from_point", e->pa, &pa) ||
            get_point(r, s, "to_point", e->pb, &pb))
            return RC_ERR_CONFIG;
        if (pp && (pa || pb))
            return fail(r, s, rc_conf_get(s, "point"),
                        "give point (both ends) or from_point/to_point, not both");
        if (!pa)
            memcpy(e->pa, pp ? p : v->b[e->from].cg, sizeof e->pa);
        if (!pb)
            memcpy(e->pb, pp ? p : (e->to_kind == END_BODY ? v->b[e->to].cg : e->pa), sizeof e->pb);
        if (get_dir(r, s, "direction", 1, 1, &e->dir, NULL))
            return RC_ERR_CONFIG;
        if (e->dir.kind == DIR_ROT && e->to_kind == END_ROAD)
            return fail(r, s, rc_conf_get(s, "direction"),
                        "a rotational element cannot end on a road input");
        int ps;
        if (get_ref(r, s, "scale", 0, 1, &e->scale, &ps))
            return RC_ERR_CONFIG;
        if (read_law(r, s, e))
            return RC_ERR_CONFIG;
        if (e->maxwell)
            e->state = v->nm++;
        /* an element must move: some active coordinate along its direction */
        double nvec[3], nn = 0;
        for (int k = 0; k < 3; k++) {
            nvec[k] = ref_start(r, &e->dir.c[k]);
            nn += nvec[k] * nvec[k];
        }
        int moves = 0;
        for (int side = 0; side < 2; side++) {
            int bi = side ? (e->to_kind == END_BODY ? e->to : -1) : e->from;
            if (bi < 0)
                continue;
            const vbody *b = &v->b[bi];
            if (b->flex) {
                moves |= rc_veh_flex_moves(b, side ? e->node_b : e->node_a, nvec,
                                           e->dir.kind == DIR_ROT);
                continue;
            }
            const vref *pt = side ? e->pb : e->pa;
            double rr[3];
            for (int k = 0; k < 3; k++)
                rr[k] = ref_start(r, &pt[k]) - ref_start(r, &b->cg[k]);
            double gt[3] = {0, 0, 0}, gr[3];
            if (e->dir.kind == DIR_TRANS) {
                for (int k = 0; k < 3; k++)
                    gt[k] = nvec[k];
                gr[0] = rr[1] * nvec[2] - rr[2] * nvec[1];
                gr[1] = rr[2] * nvec[0] - rr[0] * nvec[2];
                gr[2] = rr[0] * nvec[1] - rr[1] * nvec[0];
            } else {
                for (int k = 0; k < 3; k++)
                    gr[k] = nvec[k];
            }
            for (int k = 0; k < 3; k++) {
                if (b->coord[k] >= 0 && fabs(gt[k]) > 1e-12 * sqrt(nn))
                    moves = 1;
                if (b->coord[3 + k] >= 0 && fabs(gr[k]) > 1e-12 * sqrt(nn))
                    moves = 1;
            }
        }
        if (!moves)
            return fail(r, s, rc_conf_get(s, "direction"),
                        "the element cannot deflect: no active degree of freedom of '%s'%s%s "
                        "moves its ends along this direction",
                        v->b[e->from].name, e->to_kind == END_BODY ? " or " : "",
                        e->to_kind == END_BODY ? v->b[e->to].name : "");
    }
    if (st)
        return st;
    return RC_OK;
}

static int read_outputs(reader *r)
{
    rc_vehicle *v = r->v;
    int n = rc_conf_count(r->c, "output");
    v->out = rc_calloc((size_t)n + 1, sizeof *v->out);
    if (!v->out)
        return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    int st;
    rc_conf_sec *s;
    for (int i = -1; (s = next_section(r, "output", &i, &st));) {
        if (strpbrk(s->name, " \t()"))
            return fail(r, s, NULL,
                        "an output name may not contain blanks or parentheses (it "
                        "names branch-file columns)");
        voutput *o = &v->out[v->no++];
        init_output(o);
        o->name = rc_strdup(s->name);
        o->line = s->line;
        o->body = o->elem = -1;
        static const char *const qs[] = {"displacement", "velocity", "acceleration",
                                         "deflection",   "force",    NULL};
        if (get_word(r, s, "quantity", 1, qs, &o->quantity, 0))
            return RC_ERR_CONFIG;
        if (o->quantity >= OUT_DEFL) {
            const char *en = NULL;
            if (rc_conf_str(r->c, s, "element", 1, &en, r->err))
                return RC_ERR_CONFIG;
            char tok[256];
            trim_into(tok, sizeof tok, en);
            o->elem = find_elem(v, tok);
            if (o->elem < 0)
                return fail(r, s, rc_conf_get(s, "element"), "element = %s: no such element", tok);
            continue;
        }
        if (get_body(r, s, "body", &o->body, &o->node))
            return RC_ERR_CONFIG;
        int present;
        zero_point(o->pt);
        if (get_point(r, s, "point", o->pt, &present))
            return RC_ERR_CONFIG;
        if (!present)
            memcpy(o->pt, v->b[o->body].cg, sizeof o->pt);
        if (get_dir(r, s, "direction", 1, 1, &o->dir, NULL))
            return RC_ERR_CONFIG;
        o->weighting = W_NONE;
        if (o->quantity == OUT_ACC) {
            static const char *const ws[] = {"auto", "Wk", "Wd", "none", NULL};
            int w;
            if (get_word(r, s, "weighting", 0, ws, &w, 0))
                return RC_ERR_CONFIG;
            if (w == 0) {
                if (o->dir.kind == DIR_TRANS) {
                    double a[3];
                    for (int k = 0; k < 3; k++)
                        a[k] = fabs(ref_start(r, &o->dir.c[k]));
                    o->weighting = (a[2] >= a[0] && a[2] >= a[1]) ? W_K : W_D;
                }
            } else {
                o->weighting = w == 1 ? W_K : w == 2 ? W_D : W_NONE;
            }
        }
    }
    if (st)
        return st;
    return RC_OK;
}

/* all inputs share one forcing frequency definition */
static int same_ref(const vref *a, const vref *b)
{
    if (a->par >= 0 || b->par >= 0)
        return a->par == b->par && a->neg == b->neg;
    return a->val == b->val;
}

static double start_freq(const reader *r, const vinput *in)
{
    double x = ref_start(r, &in->freq);
    if (in->fkind == FREQ_RAD)
        return x / (2 * kPi);
    if (in->fkind == FREQ_SPEED)
        return x * in->speed_factor / ref_start(r, &in->wavelength);
    return x;
}

static int check_inputs(reader *r)
{
    rc_vehicle *v = r->v;
    for (int i = 1; i < v->ni; i++) {
        const vinput *a = &v->in[0], *b = &v->in[i];
        int same;
        if (a->fkind == b->fkind) {
            same = same_ref(&a->freq, &b->freq);
            if (same && a->fkind == FREQ_SPEED)
                same =
                    same_ref(&a->wavelength, &b->wavelength) && a->speed_factor == b->speed_factor;
        } else {
            /* two constant definitions of the same frequency are the same */
            same = a->freq.par < 0 && b->freq.par < 0 && a->fkind != FREQ_SPEED &&
                   b->fkind != FREQ_SPEED &&
                   fabs(start_freq(r, a) - start_freq(r, b)) <= 1e-14 * start_freq(r, a);
        }
        if (!same)
            return RC_ERR(r->err, RC_ERR_CONFIG,
                          "%s:%d: [input %s]: its forcing frequency is defined differently from "
                          "that of [input %s] (line %d): all inputs must share one forcing "
                          "period (use the same parameter, or the same speed and wavelength)",
                          r->c->path, b->freq_line, b->name, a->name, a->freq_line);
    }
    /* every road input drives some element; wheels at different x need a speed */
    for (int i = 0; i < v->ni; i++) {
        const vinput *in = &v->in[i];
        if (in->type != INPUT_ROAD)
            continue;
        int used = 0;
        double xmin = INFINITY, xmax = -INFINITY;
        for (int k = 0; k < v->ne; k++)
            if (v->e[k].to_kind == END_ROAD && v->e[k].to == i) {
                used++;
                double x = ref_start(r, &v->e[k].pb[0]);
                xmin = fmin(xmin, x);
                xmax = fmax(xmax, x);
            }
        if (!used)
            return RC_ERR(r->err, RC_ERR_CONFIG,
                          "%s:%d: [input %s]: no element ends on this road input (to = road %s)",
                          r->c->path, in->line, in->name, in->name);
        int has_speed = in->fkind == FREQ_SPEED || in->has_wavelength || in->has_speed;
        if (!has_speed && (xmax > xmin || in->has_xref))
            return RC_ERR(r->err, RC_ERR_CONFIG,
                          "%s:%d: [input %s]: its wheels are at different x (or reference_x is "
                          "given): the delays x/V need speed and wavelength, or a wavelength",
                          r->c->path, in->line, in->name);
    }
    return RC_OK;
}

int rc_veh_read(rc_vehicle *v, rc_conf *conf, rc_error *err)
{
    reader r;
    memset(&r, 0, sizeof r);
    r.c = conf;
    r.v = v;
    r.err = err;
    int st = read_model(&r);
    if (!st)
        st = read_parameters(&r);
    if (!st)
        st = read_model_g(&r);
    if (!st)
        st = read_bodies(&r);
    if (!st)
        st = read_inputs(&r);
    if (!st)
        st = read_elements(&r);
    if (!st)
        st = read_outputs(&r);
    if (!st)
        st = check_inputs(&r);
    if (!st) {
        v->forced = v->ni > 0;
        v->n = 2 * v->nq + v->nm;
        v->sys = rc_system_create(v->n, r.npar);
        if (!v->sys)
            st = RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        for (int i = 0; !st && i < r.npar; i++) {
            rc_system_set_par(v->sys, i, r.pname[i], r.pval[i]);
            rc_system_set_par_unit(v->sys, i, r.punit[i]);
        }
    }
    free(r.pname);
    free(r.punit);
    free(r.pval);
    return st;
}
