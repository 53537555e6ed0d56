/* io — the readers: one line reader, one s-file block parser, one table parser for b- and
 * d-files. Every array grows with the input (no fixed limits); every malformed input is an
 * error "file:line: what is wrong", never a crash and never a silently dropped value. */
#include "io.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---------------------------------------------------------------------------------------------
 * Lines
 * ------------------------------------------------------------------------------------------- */
struct rc_linereader {
    FILE *f;
    char *path;
    char *line;
    size_t cap;
    int lineno;
    int terminated; /* the current line ended with '\n' */
    long offset;    /* byte offset just after the current line */
};

rc_linereader *rc_linereader_open(const char *path, rc_error *err)
{
    rc_linereader *lr = rc_calloc(1, sizeof *lr);
    if (!lr || !(lr->path = rc_strdup(path))) {
        free(lr);
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    if (!(lr->f = fopen(path, "r"))) {
        RC_ERR(err, RC_ERR_IO, "cannot open %s: %s", path, strerror(errno));
        free(lr->path);
        free(lr);
        return NULL;
    }
    return lr;
}

void rc_linereader_close(rc_linereader *lr)
{
    if (!lr)
        return;
    if (lr->f)
        fclose(lr->f);
    free(lr->line);
    free(lr->path);
    free(lr);
}

int rc_linereader_next(rc_linereader *lr, const char **line, rc_error *err)
{
    errno = 0;
    ssize_t len = getline(&lr->line, &lr->cap, lr->f);
    if (len < 0) {
        if (ferror(lr->f))
            return RC_ERR(err, RC_ERR_IO, "%s:%d: read error: %s", lr->path, lr->lineno + 1,
                          strerror(errno ? errno : EIO));
        return 0;
    }
    lr->lineno++;
    lr->offset += (long)len;
    if (strlen(lr->line) != (size_t)len)
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: the line contains a NUL byte (not a text "
                                               "file?)",
                      lr->path, lr->lineno);
    lr->terminated = len > 0 && lr->line[len - 1] == '\n';
    while (len > 0 && (lr->line[len - 1] == '\n' || lr->line[len - 1] == '\r'))
        lr->line[--len] = '\0';
    *line = lr->line;
    return 1;
}

int rc_linereader_lineno(const rc_linereader *lr) { return lr->lineno; }
const char *rc_linereader_path(const rc_linereader *lr) { return lr->path; }
int rc_linereader_terminated(const rc_linereader *lr) { return lr->terminated; }
long rc_linereader_offset(const rc_linereader *lr) { return lr->offset; }

/* ---------------------------------------------------------------------------------------------
 * Tokens
 * ------------------------------------------------------------------------------------------- */
/* A decimal int with overflow check; the whole text must be the number. */
static int parse_int(const char *s, int *out)
{
    char *end;
    errno = 0;
    if (!isdigit((unsigned char)s[0]) && s[0] != '-' && s[0] != '+')
        return -1;
    long v = strtol(s, &end, 10);
    if (end == s || *end || errno == ERANGE || v < INT_MIN || v > INT_MAX)
        return -1;
    *out = (int)v;
    return 0;
}

int rc_io_parse_label(const char *s, int *label)
{
    int v;
    if (parse_int(s, &v) || v < 1)
        return -1;
    *label = v;
    return 0;
}

/* A finite double; the whole text must be the number. */
static int parse_real(const char *s, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

/* The next whitespace-separated token of *p copied into tok (len bytes); 0 when none is left,
 * -1 when it is longer than len - 1. */
static int next_token(const char **p, char *tok, size_t len)
{
    const char *q = *p;
    while (isspace((unsigned char)*q))
        q++;
    if (!*q)
        return 0;
    size_t n = strcspn(q, " \t\r\n\v\f");
    *p = q + n;
    if (n >= len)
        return -1;
    memcpy(tok, q, n);
    tok[n] = '\0';
    return 1;
}

#define RC_TOKEN_MAX 256
/* states or outputs of an s-file block: a bound only so that the column arithmetic (1 + n +
 * nout + n) cannot overflow an int */
#define RC_SFILE_NMAX (INT_MAX / 4)

/* a growable array of doubles */
typedef struct dvec {
    double *v;
    size_t n, cap;
} dvec;

static int dvec_push(dvec *d, double x)
{
    if (d->n == d->cap) {
        size_t cap = d->cap ? 2 * d->cap : 16;
        double *nv = realloc(d->v, sizeof(double) * cap);
        if (!nv)
            return -1;
        d->v = nv;
        d->cap = cap;
    }
    d->v[d->n++] = x;
    return 0;
}

/* a growable array of strings */
typedef struct svec {
    char **v;
    size_t n, cap;
} svec;

static int svec_push(svec *s, const char *x)
{
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 16;
        char **nv = realloc(s->v, sizeof(char *) * cap);
        if (!nv)
            return -1;
        s->v = nv;
        s->cap = cap;
    }
    if (!(s->v[s->n] = rc_strdup(x)))
        return -1;
    s->n++;
    return 0;
}

static void strings_free(char **v, size_t n)
{
    if (!v)
        return;
    for (size_t i = 0; i < n; i++)
        free(v[i]);
    free(v);
}

/* The tokens of text, split at white space. */
static int split(const char *text, svec *out)
{
    for (const char *p = text;;) {
        while (isspace((unsigned char)*p))
            p++;
        if (!*p)
            return 0;
        size_t n = strcspn(p, " \t\r\n\v\f");
        char *tok = malloc(n + 1);
        if (!tok)
            return -1;
        memcpy(tok, p, n);
        tok[n] = '\0';
        int st = svec_push(out, tok);
        free(tok);
        if (st)
            return -1;
        p += n;
    }
}

/* ---------------------------------------------------------------------------------------------
 * s-files
 * ------------------------------------------------------------------------------------------- */
/* The parser's state: the line reader and the line it has read but not consumed. */
typedef struct sreader {
    rc_linereader *lr;
    rc_error *err;
    const char *line; /* current line, NULL at end of file */
    int have;         /* line holds an unconsumed line */
    int last;         /* what s_next returned for it */
} sreader;

/* s_next's "a last line without its end of line": the file was cut while it was written */
#define S_CUT 2

/* 1 with the next line in r->line, S_CUT for a line without its end of line, 0 at end of
 * file, < 0 on a read error */
static int s_next(sreader *r)
{
    if (r->have) {
        r->have = 0;
        return r->last;
    }
    int st = rc_linereader_next(r->lr, &r->line, r->err);
    if (st < 0)
        return st;
    if (st == 0)
        r->line = NULL;
    else if (!rc_linereader_terminated(r->lr))
        st = S_CUT;
    return r->last = st;
}

static void s_unread(sreader *r) { r->have = 1; }

#define S_PATH(r) ((r)->lr->path)
#define S_LINE(r) ((r)->lr->lineno)
/* the parser's "the input ended inside the block" status (not an error code) */
#define S_INCOMPLETE 1

static int s_fail(sreader *r, const char *fmt, const char *what)
{
    return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: %s%s", S_PATH(r), S_LINE(r), fmt, what);
}

static int kind_from_str(const char *s)
{
    return !strcmp(s, "forced")        ? RC_PROBLEM_FORCED
           : !strcmp(s, "autonomous")  ? RC_PROBLEM_AUTONOMOUS
           : !strcmp(s, "equilibrium") ? RC_PROBLEM_EQUILIBRIUM
                                       : -1;
}

/* one "key=value" of the label line into the block */
static int header_key(sreader *r, rc_sblock *b, const char *key, const char *val, unsigned *seen)
{
    static const char *const keys[] = {"label", "type",  "branch", "point", "problem", "n",
                                       "npar",  "ntst",  "ncol",   "mult",  "period"};
    int k = -1;
    for (int i = 0; i < (int)(sizeof keys / sizeof keys[0]); i++)
        if (!strcmp(key, keys[i]))
            k = i;
    if (k < 0)
        return 0; /* later versions may add keys */
    if (*seen & (1u << k))
        return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: '%s=' given twice", S_PATH(r), S_LINE(r),
                      key);
    *seen |= 1u << k;
    int *ints[] = {&b->label, NULL, &b->branch, &b->point, NULL, &b->n,
                   &b->npar,  &b->ntst, &b->ncol, &b->mult, NULL};
    if (ints[k]) {
        if (parse_int(val, ints[k]))
            return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: '%s=%s' is not an integer", S_PATH(r),
                          S_LINE(r), key, val);
        return 0;
    }
    if (k == 1 && (b->type = rc_point_type_from_str(val)) < 0)
        return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: unknown point type '%s'", S_PATH(r),
                      S_LINE(r), val);
    if (k == 4 && (b->kind = kind_from_str(val)) < 0)
        return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: unknown problem '%s'", S_PATH(r), S_LINE(r),
                      val);
    if (k == 10 && parse_real(val, &b->period))
        return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: 'period=%s' is not a finite number",
                      S_PATH(r), S_LINE(r), val);
    return 0;
}

/* the "#@ label=..." line */
static int parse_label_line(sreader *r, rc_sblock *b)
{
    const char *p = r->line + 2;
    char tok[RC_TOKEN_MAX];
    unsigned seen = 0;
    int st;
    while ((st = next_token(&p, tok, sizeof tok)) != 0) {
        if (st < 0)
            return s_fail(r, "overlong word in the header", "");
        char *eq = strchr(tok, '=');
        if (!eq || eq == tok)
            return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: '%s' is not key=value", S_PATH(r),
                          S_LINE(r), tok);
        *eq = '\0';
        if ((st = header_key(r, b, tok, eq + 1, &seen)))
            return st;
    }
    static const char *const req[] = {"label", "type", "branch", NULL, "problem", "n",
                                      "npar",  "ntst", "ncol",   "mult", "period"};
    for (int k = 0; k < 11; k++)
        if (req[k] && !(seen & (1u << k)))
            return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: missing '%s='", S_PATH(r), S_LINE(r),
                          req[k]);
    if (b->label < 1)
        return s_fail(r, "labels are positive", "");
    if (b->n < 1 || b->npar < 0)
        return s_fail(r, "n must be positive and npar not negative", "");
    if (b->n > RC_SFILE_NMAX)
        return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: n=%d: more states than a row can hold",
                      S_PATH(r), S_LINE(r), b->n);
    if (b->kind == RC_PROBLEM_EQUILIBRIUM) {
        if (b->ntst != 0 || b->ncol != 0)
            return s_fail(r, "an equilibrium has ntst=0 ncol=0", "");
    } else {
        if (b->ntst < 1 || b->ntst > INT_MAX / (RC_NCOL_MAX + 1) || b->ncol < 1 ||
            b->ncol > RC_NCOL_MAX)
            return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: bad ntst/ncol (ntst >= 1, ncol 1..%d)",
                          S_PATH(r), S_LINE(r), RC_NCOL_MAX);
        if (!(b->period > 0))
            return s_fail(r, "the period of an orbit must be positive", "");
    }
    if (b->mult < 0)
        return s_fail(r, "mult must not be negative", "");
    return 0;
}

/* npar "name=value" pairs (after `p`) into names/values */
static int parse_pairs(sreader *r, const char *p, int npar, char ***names, double **values,
                       const char *what)
{
    svec nm = {0};
    dvec val = {0};
    char tok[RC_TOKEN_MAX];
    int st;
    while ((st = next_token(&p, tok, sizeof tok)) != 0) {
        char *eq = st > 0 ? strchr(tok, '=') : NULL;
        double v;
        if (!eq || eq == tok) {
            st = s_fail(r, "expected name=value in the ", what);
            goto fail;
        }
        *eq = '\0';
        if (parse_real(eq + 1, &v)) {
            st = RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: bad value of %s", S_PATH(r), S_LINE(r),
                        tok);
            goto fail;
        }
        for (size_t i = 0; i < nm.n; i++)
            if (!strcmp(nm.v[i], tok)) {
                st = RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: '%s' given twice", S_PATH(r),
                            S_LINE(r), tok);
                goto fail;
            }
        if (svec_push(&nm, tok) || dvec_push(&val, v)) {
            st = RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
            goto fail;
        }
    }
    if (nm.n != (size_t)npar) {
        st = RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: %zu parameters in the %s, npar=%d", S_PATH(r),
                    S_LINE(r), nm.n, what, npar);
        goto fail;
    }
    *names = nm.v;
    *values = val.v;
    return 0;
fail:
    strings_free(nm.v, nm.n);
    free(val.v);
    return st;
}

/* all numbers of text into d; `count` of them expected (-1: any) */
static int parse_numbers(sreader *r, const char *p, dvec *d, long count, const char *what)
{
    char tok[RC_TOKEN_MAX];
    int st;
    d->n = 0;
    while ((st = next_token(&p, tok, sizeof tok)) != 0) {
        double v;
        if (st < 0 || parse_real(tok, &v))
            return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: '%.40s' in the %s is not a finite number",
                          S_PATH(r), S_LINE(r), st < 0 ? "(overlong word)" : tok, what);
        if (count >= 0 && d->n == (size_t)count)
            return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: more than %ld numbers in the %s",
                          S_PATH(r), S_LINE(r), count, what);
        if (dvec_push(d, v))
            return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    }
    if (count >= 0 && d->n != (size_t)count)
        return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: expected %ld numbers in the %s, found %zu",
                      S_PATH(r), S_LINE(r), count, what, d->n);
    return 0;
}

/* "a-b" (1-based, a <= b) */
static int parse_range(const char *s, int *a, int *b)
{
    char buf[64];
    const char *dash = strchr(s, '-');
    if (!dash || (size_t)(dash - s) >= sizeof buf)
        return -1;
    memcpy(buf, s, (size_t)(dash - s));
    buf[dash - s] = '\0';
    if (parse_int(buf, a) || parse_int(dash + 1, b) || *a < 1 || *b < *a)
        return -1;
    return 0;
}

/* the "#@ columns" line: tau=1 states=2-(n+1) [outputs=a-b] [tangent=a-b] [time=...] */
static int parse_columns(sreader *r, rc_sblock *b, int with_tangent)
{
    const char *p = r->line + 10;
    char tok[RC_TOKEN_MAX];
    int st, tau = 0, states = 0, a, e;
    b->nout = 0;
    b->tan0 = -1;
    while ((st = next_token(&p, tok, sizeof tok)) != 0) {
        char *eq = st > 0 ? strchr(tok, '=') : NULL;
        if (!eq)
            return s_fail(r, "expected key=value in '#@ columns'", "");
        *eq = '\0';
        const char *v = eq + 1;
        if (!strcmp(tok, "tau")) {
            if (strcmp(v, "1"))
                return s_fail(r, "tau must be column 1", "");
            tau = 1;
        } else if (!strcmp(tok, "states")) {
            if (parse_range(v, &a, &e) || a != 2 || e != b->n + 1)
                return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: states=%s, expected states=2-%d",
                              S_PATH(r), S_LINE(r), v, b->n + 1);
            states = 1;
        } else if (!strcmp(tok, "outputs")) {
            if (parse_range(v, &a, &e) || a != b->n + 2 || e > RC_SFILE_NMAX)
                return RC_ERR(r->err, RC_ERR_CONFIG,
                              "%s:%d: outputs=%s, expected outputs=%d-LAST", S_PATH(r), S_LINE(r),
                              v, b->n + 2);
            b->nout = e - a + 1;
        } else if (!strcmp(tok, "tangent")) {
            int want = b->n + 2 + b->nout;
            if (parse_range(v, &a, &e) || a != want || e - a + 1 != b->n)
                return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: tangent=%s, expected tangent=%d-%d",
                              S_PATH(r), S_LINE(r), v, want, want + b->n - 1);
            b->tan0 = a - 1;
        } else if (strcmp(tok, "time")) {
            return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: unknown key '%s' in '#@ columns'",
                          S_PATH(r), S_LINE(r), tok);
        }
    }
    if (!tau || !states)
        return s_fail(r, "'#@ columns' needs tau=1 and states=", "");
    b->width = 1 + b->n + b->nout + (b->tan0 >= 0 ? b->n : 0);
    /* the direction needs both its line and its columns; with one of them the block has
     * none (the columns are still read) */
    if (b->tan0 < 0 || !with_tangent) {
        b->tan0 = -1;
        free(b->tangent_par);
        b->tangent_par = NULL;
    }
    return 0;
}

/* reads the next line that belongs to the block: S_INCOMPLETE at end of file */
static int s_need(sreader *r, const char *what)
{
    int st = s_next(r);
    if (st < 0)
        return st;
    if (st == 0 || st == S_CUT)
        return S_INCOMPLETE;
    if (!strncmp(r->line, "#@ label=", 9))
        return s_fail(r, "the block ends before ", what);
    return 0;
}

/* The body of a block after its label line: par, mesh, [tangent], columns, names, rows.
 * keep_rows 0: the rows are checked, not stored. */
static int parse_body(sreader *r, rc_sblock *b, int keep_rows)
{
    int st;
    if ((st = s_need(r, "its '#@ par' line")))
        return st;
    if (strncmp(r->line, "#@ par", 6) || (r->line[6] && !isspace((unsigned char)r->line[6])))
        return s_fail(r, "expected the '#@ par' line", "");
    if ((st = parse_pairs(r, r->line + 6, b->npar, &b->par_names, &b->par, "'#@ par' line")))
        return st;
    if ((st = s_need(r, "its '#@ mesh' line")))
        return st;
    if (strncmp(r->line, "#@ mesh", 7) || (r->line[7] && !isspace((unsigned char)r->line[7])))
        return s_fail(r, "expected the '#@ mesh' line", "");
    dvec mesh = {0};
    st = parse_numbers(r, r->line + 7, &mesh, (long)b->ntst + 1, "mesh");
    b->mesh = mesh.v;
    if (st)
        return st;
    for (int j = 0; j < b->ntst; j++)
        if (!(b->mesh[j + 1] > b->mesh[j]))
            return s_fail(r, "mesh points must increase", "");
    if ((st = s_need(r, "its '#@ columns' line")))
        return st;
    int with_tangent = !strncmp(r->line, "#@ tangent", 10);
    if (with_tangent) {
        const char *p = r->line + 10;
        char tok[RC_TOKEN_MAX];
        if (next_token(&p, tok, sizeof tok) != 1 || strncmp(tok, "period=", 7) ||
            parse_real(tok + 7, &b->tangent_period))
            return s_fail(r, "expected 'period=' in the tangent line", "");
        char **tn = NULL;
        if ((st = parse_pairs(r, p, b->npar, &tn, &b->tangent_par, "'#@ tangent' line")))
            return st;
        for (int k = 0; k < b->npar && !st; k++)
            if (strcmp(tn[k], b->par_names[k]))
                st = RC_ERR(r->err, RC_ERR_CONFIG,
                            "%s:%d: the tangent's parameter %d is '%s', the block's '%s'",
                            S_PATH(r), S_LINE(r), k + 1, tn[k], b->par_names[k]);
        strings_free(tn, (size_t)b->npar);
        if (st)
            return st;
        if ((st = s_need(r, "its '#@ columns' line")))
            return st;
    }
    if (strncmp(r->line, "#@ columns", 10))
        return s_fail(r, "expected the '#@ columns' line", "");
    if ((st = parse_columns(r, b, with_tangent)))
        return st;
    /* the names line: "# tau NAME..." */
    if ((st = s_need(r, "its column names")))
        return st;
    if (r->line[0] != '#' || r->line[1] == '@')
        return s_fail(r, "expected the column names ('# tau ...')", "");
    svec names = {0};
    if (split(r->line + 1, &names)) {
        strings_free(names.v, names.n);
        return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    }
    b->names = names.v;
    b->nnames = (int)names.n;
    if (names.n != (size_t)b->width)
        return RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: %zu column names, '#@ columns' gives %d",
                      S_PATH(r), S_LINE(r), names.n, b->width);
    if (strcmp(b->names[0], "tau"))
        return s_fail(r, "the first column must be tau", "");
    /* the rows */
    int rows = b->ntst ? b->ntst * b->ncol + 1 : 1;
    dvec row = {0}, all = {0};
    for (int got = 0; got < rows;) {
        st = s_next(r);
        if (st <= 0 || st == S_CUT) {
            st = st < 0 ? st : S_INCOMPLETE;
            break;
        }
        if (!strncmp(r->line, "#@ label=", 9)) {
            st = RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: label %d has %d solution rows, expected %d",
                        S_PATH(r), S_LINE(r), b->label, got, rows);
            break;
        }
        if (!strncmp(r->line, "#@ columns", 10)) {
            st = s_fail(r, "a second '#@ columns' line in the block", "");
            break;
        }
        if (r->line[0] == '#') {
            st = s_fail(r, "a header line among the solution rows", "");
            break;
        }
        const char *p = r->line;
        while (isspace((unsigned char)*p))
            p++;
        if (!*p) {
            st = RC_ERR(r->err, RC_ERR_CONFIG, "%s:%d: label %d has %d solution rows, expected %d",
                        S_PATH(r), S_LINE(r), b->label, got, rows);
            break;
        }
        if ((st = parse_numbers(r, p, &row, b->width, "solution row")))
            break;
        for (int i = 0; keep_rows && i < b->width && !st; i++)
            if (dvec_push(&all, row.v[i]))
                st = RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
        if (st)
            break;
        got++;
        b->nrow = keep_rows ? got : 0;
    }
    free(row.v);
    b->v = all.v;
    if (st)
        return st;
    b->end_offset = rc_linereader_offset(r->lr);
    /* the two blank lines that end a block (and nothing else before the next label line) */
    while ((st = s_next(r)) > 0) {
        if (st == S_CUT || !strncmp(r->line, "#@ label=", 9)) { /* the next block's */
            s_unread(r);
            break;
        }
        const char *p = r->line;
        while (isspace((unsigned char)*p))
            p++;
        if (*p)
            return s_fail(r, "text after the last solution row of the block", "");
    }
    return st < 0 ? st : 0;
}

void rc_sblock_free(rc_sblock *b)
{
    if (!b)
        return;
    strings_free(b->par_names, b->par_names ? (size_t)b->npar : 0);
    strings_free(b->names, (size_t)b->nnames);
    free(b->par);
    free(b->tangent_par);
    free(b->mesh);
    free(b->v);
    free(b);
}

/* Parses the block whose label line is r->line. */
static int parse_block(sreader *r, rc_sblock **out, int want_label)
{
    rc_sblock *b = rc_calloc(1, sizeof *b);
    if (!b)
        return RC_ERR(r->err, RC_ERR_NOMEM, "out of memory");
    b->tan0 = -1;
    b->lineno = S_LINE(r);
    int st = parse_label_line(r, b);
    if (!st)
        st = parse_body(r, b, b->label == want_label);
    if (st) {
        rc_sblock_free(b);
        return st;
    }
    *out = b;
    return 0;
}

void rc_sfile_index_free(rc_sfile_index *x)
{
    if (!x)
        return;
    free(x->labels);
    free(x->types);
    free(x);
}

/* Reads the s-file up to the block with `label` (0: every block, into the index). */
static int sfile_walk(const char *path, int label, rc_sblock **found, rc_sfile_index *x,
                      rc_error *err)
{
    rc_linereader *lr = rc_linereader_open(path, err);
    if (!lr)
        return err->status;
    sreader r = {lr, err, NULL, 0, 0};
    int st, cap = 0;
    while ((st = s_next(&r)) > 0) {
        const char *p = r.line;
        while (isspace((unsigned char)*p))
            p++;
        if (!*p)
            continue;
        int line0 = S_LINE(&r);
        rc_sblock *b = NULL;
        if (st == S_CUT && !strncmp(r.line, "#@ label=", strlen(r.line) < 9 ? strlen(r.line) : 9))
            st = S_INCOMPLETE; /* a label line cut short */
        else if (strncmp(r.line, "#@ label=", 9)) {
            st = RC_ERR(err, RC_ERR_CONFIG, "%s:%d: expected a '#@ label=' line (is it a "
                                            "ridecont s-file?)",
                        path, S_LINE(&r));
            break;
        } else
            st = parse_block(&r, &b, label);
        if (st == S_INCOMPLETE) {
            if (x) {
                x->incomplete = 1;
                x->incomplete_line = line0;
            } else {
                st = RC_ERR(err, RC_ERR_CONFIG,
                            "%s:%d: the block is incomplete (the file ends inside it)", path,
                            line0);
            }
            break;
        }
        if (st)
            break;
        if (label > 0 && b->label == label) {
            *found = b;
            break;
        }
        if (x) {
            if (x->n == cap) {
                cap = cap ? 2 * cap : 64;
                int *nl = realloc(x->labels, sizeof(int) * (size_t)cap);
                if (nl)
                    x->labels = nl;
                int *nt = nl ? realloc(x->types, sizeof(int) * (size_t)cap) : NULL;
                if (nt)
                    x->types = nt;
                if (!nl || !nt) {
                    rc_sblock_free(b);
                    st = RC_ERR(err, RC_ERR_NOMEM, "out of memory");
                    break;
                }
            }
            x->labels[x->n] = b->label;
            x->types[x->n] = b->type;
            if (b->label > x->max_label)
                x->max_label = b->label;
            x->n++;
            x->complete_size = b->end_offset;
        }
        rc_sblock_free(b);
    }
    rc_linereader_close(lr);
    return st < 0 ? st : 0;
}

rc_sfile_index *rc_sfile_scan(const char *path, rc_error *err)
{
    rc_sfile_index *x = rc_calloc(1, sizeof *x);
    if (!x) {
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    if (sfile_walk(path, 0, NULL, x, err)) {
        rc_sfile_index_free(x);
        return NULL;
    }
    return x;
}

int rc_sfile_read_block(const char *path, int label, rc_sblock **out, rc_error *err)
{
    *out = NULL;
    int st = sfile_walk(path, label, out, NULL, err);
    if (st)
        return st;
    if (!*out) {
        rc_sfile_index *x = rc_sfile_scan(path, err);
        if (!x)
            return err->status;
        char list[256] = "";
        size_t len = 0;
        for (int i = 0; i < x->n && len < sizeof list - 16; i++)
            len += (size_t)snprintf(list + len, sizeof list - len, "%s%d", i ? " " : "",
                                    x->labels[i]);
        if (x->n)
            RC_ERR(err, RC_ERR_NOTFOUND, "%s: no label %d (labels: %s%s)", path, label, list,
                   len >= sizeof list - 16 ? " ..." : "");
        else
            RC_ERR(err, RC_ERR_NOTFOUND, "%s: no label %d (no solution blocks: is it an s-file?)",
                   path, label);
        rc_sfile_index_free(x);
        return RC_ERR_NOTFOUND;
    }
    return 0;
}

int rc_io_list_labels(const char *path, int *labels, int *types, int max, rc_error *err)
{
    rc_sfile_index *x = rc_sfile_scan(path, err);
    if (!x)
        return err->status < 0 ? err->status : RC_ERR_CONFIG;
    int n = x->n < max ? x->n : max;
    for (int i = 0; i < n; i++) {
        labels[i] = x->labels[i];
        types[i] = x->types[i];
    }
    rc_sfile_index_free(x);
    return n;
}

/* the block's values into a solution: rows from column c0 (1 + states, or the tangent) */
static rc_sol *block_sol(const rc_sblock *b, int c0, double period)
{
    rc_sol *s = rc_sol_create(b->kind, b->n, b->npar, b->ntst, b->ncol);
    if (!s)
        return NULL;
    s->mult = b->mult;
    s->period = period;
    memcpy(s->mesh, b->mesh, sizeof(double) * (size_t)(b->ntst + 1));
    for (int r = 0; r < b->nrow; r++)
        memcpy(s->u + (size_t)r * b->n, b->v + (size_t)r * b->width + c0,
               sizeof(double) * (size_t)b->n);
    return s;
}

/* the block's parameters by the system's names (in file order without a system) */
static int block_pars(const rc_sblock *b, const double *vals, double *par,
                      const rc_system *sys, const char *path, rc_error *err)
{
    for (int k = 0; k < b->npar; k++) {
        int ip = sys ? rc_system_find_par(sys, b->par_names[k]) : k;
        /* a point of a TR locus (its angle theta, or for autonomous orbits the rate nu) or of
         * an LP locus of autonomous orbits (beta): that scalar follows the model's parameters */
        static const char *const extra[] = {"theta", "TR_theta", "nu", "TR_nu", "beta",
                                            "LP_beta"};
        for (size_t e = 0; ip < 0 && sys && b->npar == rc_system_npar(sys) + 1 &&
                           e < sizeof extra / sizeof extra[0];
             e++)
            if (!strcmp(b->par_names[k], extra[e]))
                ip = b->npar - 1;
        if (ip < 0)
            return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: '%s' is not a parameter of the model",
                          path, b->lineno + 1, b->par_names[k]);
        par[ip] = vals[k];
    }
    return 0;
}

int rc_io_read_solution(const char *path, int label, rc_sol **out, rc_sol **tangent,
                        int *type, int *branch, const rc_system *sys, rc_error *err)
{
    *out = NULL;
    if (tangent)
        *tangent = NULL;
    rc_sblock *b = NULL;
    int st = rc_sfile_read_block(path, label, &b, err);
    if (st)
        return st;
    /* 2n states: a point of a fold curve or a PD locus (the orbit and its Floquet vector);
     * 3n states and one more parameter (theta or nu): a point of a TR locus; 2n states and
     * one more parameter (beta): a point of an LP locus of autonomous orbits; 2n + 2 states
     * (equilibria): a point of an HB locus */
    int dim = sys ? rc_system_dim(sys) : 0, np = sys ? rc_system_npar(sys) : 0;
    int extra = (b->n == 3 * dim || (b->n == 2 * dim && b->kind == RC_PROBLEM_AUTONOMOUS)) &&
                b->npar == np + 1;
    int hb = b->kind == RC_PROBLEM_EQUILIBRIUM && b->n == 2 * dim + 2;
    if (sys && !extra && ((b->n != dim && b->n != 2 * dim && !hb) || b->npar != np)) {
        st = RC_ERR(err, RC_ERR_CONFIG,
                    "%s:%d: label %d has %d states and %d parameters; the model has %d and %d",
                    path, b->lineno, label, b->n, b->npar, rc_system_dim(sys),
                    rc_system_npar(sys));
        rc_sblock_free(b);
        return st;
    }
    rc_sol *s = block_sol(b, 1, b->period);
    rc_sol *tg = b->tan0 >= 0 && tangent ? block_sol(b, b->tan0, b->tangent_period)
                                         : NULL;
    if (!s || (b->tan0 >= 0 && tangent && !tg))
        st = RC_ERR(err, RC_ERR_NOMEM, "out of memory");
    if (!st)
        st = block_pars(b, b->par, s->par, sys, path, err);
    if (!st && tg)
        st = block_pars(b, b->tangent_par, tg->par, sys, path, err);
    if (!st) {
        *type = b->type;
        if (branch)
            *branch = b->branch;
    }
    rc_sblock_free(b);
    if (st) {
        rc_sol_free(s);
        rc_sol_free(tg);
        return st;
    }
    *out = s;
    if (tangent)
        *tangent = tg;
    return 0;
}

int rc_sfile_drop_incomplete_tail(const char *path, char *note, size_t len, rc_error *err)
{
    if (note && len)
        note[0] = '\0';
    struct stat sb;
    if (stat(path, &sb) != 0)
        return 0; /* nothing to repair */
    rc_sfile_index *x = rc_sfile_scan(path, err);
    if (!x)
        return err->status;
    int st = 0;
    if (x->incomplete) {
        long keep = x->complete_size;
        if (truncate(path, (off_t)keep) != 0) {
            st = RC_ERR(err, RC_ERR_IO, "cannot truncate %s: %s", path, strerror(errno));
        } else {
            FILE *f = keep > 0 ? fopen(path, "a") : NULL;
            if (f) {
                fputs("\n\n", f); /* the blank lines the cut removed */
                fclose(f);
            }
            if (note && len)
                snprintf(note, len,
                         "%s:%d: dropped an incomplete solution block (%ld bytes) at the end of "
                         "the file",
                         path, x->incomplete_line, (long)sb.st_size - keep);
        }
    }
    rc_sfile_index_free(x);
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * b- and d-files
 * ------------------------------------------------------------------------------------------- */
void rc_table_free(rc_table *t)
{
    if (!t)
        return;
    for (int b = 0; b < t->nbranch; b++) {
        if (t->branch_names)
            strings_free(t->branch_names[b], (size_t)t->ncol);
        if (t->branch_units)
            strings_free(t->branch_units[b], (size_t)t->ncol);
        if (t->branch_models)
            free(t->branch_models[b]);
    }
    free(t->branch_models);
    free(t->branch_ncol);
    free(t->branch_names);
    free(t->branch_units);
    free(t->units_line);
    free(t->v);
    free(t->branch_start);
    free(t);
}

int rc_table_branch_ncol(const rc_table *t, int b)
{
    return t->branch_ncol ? t->branch_ncol[b] : t->ncol;
}

int rc_table_branch_column(const rc_table *t, int b, const char *name)
{
    char *const *names = t->branch_names ? t->branch_names[b] : t->names;
    int nc = rc_table_branch_ncol(t, b);
    for (int i = 0; i < nc; i++)
        if (!rc_strcasecmp(names[i], name))
            return i;
    int k;
    if (!parse_int(name, &k) && k >= 1 && k <= nc)
        return k - 1;
    return -1;
}

int rc_table_column(const rc_table *t, const char *name)
{
    return rc_table_branch_column(t, 0, name);
}

/* the reader's state: the table, the pending units line, capacities */
typedef struct treader {
    rc_linereader *lr;
    rc_table *t;
    rc_error *err;
    svec units; /* of the next column header */
    int have_units;
    size_t vcap;
    int bcap;
    char kind;         /* 'b' or 'd', from the first line; 0 unknown */
    int scan;          /* 1: rows are checked, not kept; branches may differ in columns */
    char **cur_names;  /* the current branch's column names */
    int cur_ncol;      /* and their count (t->ncol is the widest branch's) */
    double *scratch;   /* scan: one row */
    int max_branch;    /* scan: the largest BR */
    int max_label;     /* scan: the largest LAB */
    char *model;       /* the last "# model:" line, for the next column header */
} treader;

#define T_FAIL(tr, ...) RC_ERR((tr)->err, RC_ERR_CONFIG, __VA_ARGS__)

/* the first columns each format requires */
static int check_header(treader *tr, char **names, int nc)
{
    static const char *const bcols[] = {"BR", "PT", "TY", "LAB", NULL};
    static const char *const dcols[] = {"BR", "PT", "TY", "LAB", "ITERS", "DS", "ARCLENGTH",
                                        "NTST", NULL};
    const char *const *want = tr->kind == 'd' ? dcols : bcols;
    for (int i = 0; want[i]; i++)
        if (i >= nc || strcmp(names[i], want[i]))
            return T_FAIL(tr, "%s:%d: column %d must be %s", tr->lr->path, tr->lr->lineno, i + 1,
                          want[i]);
    if (tr->kind == 'b' && (nc < 7 || strcmp(names[nc - 2], "STAB") || strcmp(names[nc - 1], "MU")))
        return T_FAIL(tr, "%s:%d: a branch file's last columns are STAB MU", tr->lr->path,
                      tr->lr->lineno);
    /* after NTST a d-file may have ERR, the error estimate (older files lack it) */
    int mult0 = nc > 8 && !strcmp(names[8], "ERR") ? 9 : 8;
    if (tr->kind == 'd' && (nc - mult0) % 2)
        return T_FAIL(tr, "%s:%d: the multipliers come in re/im pairs", tr->lr->path,
                      tr->lr->lineno);
    for (int i = 0; i < nc; i++)
        for (int j = 0; j < i; j++)
            if (!strcmp(names[i], names[j]))
                return T_FAIL(tr, "%s:%d: column %s given twice", tr->lr->path, tr->lr->lineno,
                              names[i]);
    return 0;
}

/* A new array of m strings: the n pointers of v (moved, not copied; m >= n), then "". NULL
 * when out of memory, v untouched. */
static char **grown_strings(char *const *v, int n, int m)
{
    char **nv = rc_calloc((size_t)(m > 0 ? m : 1), sizeof(char *));
    int ok = nv != NULL;
    for (int i = n; ok && i < m; i++)
        ok = (nv[i] = rc_strdup("")) != NULL;
    if (!ok) {
        for (int i = n; nv && i < m; i++)
            free(nv[i]);
        free(nv);
        return NULL;
    }
    if (n > 0)
        memcpy(nv, v, sizeof(char *) * (size_t)n);
    return nv;
}

/* Replaces the array *v of n strings by its grown copy of m; 0, or -1 (then *v unchanged). */
static int grow_strings(char ***v, int n, int m)
{
    char **nv = grown_strings(*v, n, m);
    if (!nv)
        return -1;
    free(*v);
    *v = nv;
    return 0;
}

/* A branch of `width` columns joins a table of t->ncol: the narrower side is padded, so that
 * every branch's names and units arrays have t->ncol entries ("" past the branch's own count)
 * and every row t->ncol values (NaN past its branch's count; they are never read: every
 * lookup is within the branch's own count). A wider branch re-lays the rows read so far.
 * *names and *units (width each) may be replaced by padded arrays. */
static int widen(treader *tr, char ***names, char ***units, int width)
{
    rc_table *t = tr->t;
    int old = t->ncol;
    if (width < old) {
        if (grow_strings(names, width, old))
            return RC_ERR(tr->err, RC_ERR_NOMEM, "out of memory");
        if (grow_strings(units, width, old)) {
            for (int i = width; i < old; i++) /* back to width entries for the caller */
                free((*names)[i]);
            return RC_ERR(tr->err, RC_ERR_NOMEM, "out of memory");
        }
        return 0;
    }
    if (width == old)
        return 0;
    /* every new array first, then the swap: a failure leaves the table as it was */
    int nb = t->nbranch, ok = 1;
    char ***nn = rc_calloc((size_t)nb, sizeof *nn), ***nu = rc_calloc((size_t)nb, sizeof *nu);
    double *nv = t->nrow ? realloc(t->v, sizeof(double) * (size_t)t->nrow * (size_t)width) : t->v;
    if (nv)
        t->v = nv; /* larger, same contents */
    ok = nn && nu && (nv || !t->nrow);
    for (int b = 0; ok && b < nb; b++)
        ok = (nn[b] = grown_strings(t->branch_names[b], old, width)) &&
             (nu[b] = grown_strings(t->branch_units[b], old, width));
    for (int b = 0; b < nb && nn && nu; b++) {
        if (ok) {
            free(t->branch_names[b]);
            free(t->branch_units[b]);
            t->branch_names[b] = nn[b];
            t->branch_units[b] = nu[b];
            continue;
        }
        for (int i = old; i < width; i++) {
            if (nn[b])
                free(nn[b][i]);
            if (nu[b])
                free(nu[b][i]);
        }
        free(nn[b]);
        free(nu[b]);
    }
    free(nn);
    free(nu);
    if (!ok)
        return RC_ERR(tr->err, RC_ERR_NOMEM, "out of memory");
    for (int r = t->nrow - 1; r >= 0; r--) { /* from the end: a row only moves up */
        memmove(t->v + (size_t)r * width, t->v + (size_t)r * old, sizeof(double) * (size_t)old);
        for (int c = old; c < width; c++)
            t->v[(size_t)r * width + c] = NAN;
    }
    if (t->nrow)
        tr->vcap = (size_t)t->nrow * (size_t)width;
    t->ncol = width;
    t->names = t->branch_names[0];
    t->units = t->branch_units[0];
    return 0;
}

/* a column header "# BR PT ...": a new branch */
static int table_header(treader *tr, const char *q)
{
    rc_table *t = tr->t;
    svec nm = {0};
    int st = 0;
    if (split(q, &nm))
        st = RC_ERR(tr->err, RC_ERR_NOMEM, "out of memory");
    if (!st && tr->have_units && tr->units.n != nm.n)
        st = T_FAIL(tr, "%s:%d: %zu units for %zu columns", tr->lr->path, tr->lr->lineno,
                    tr->units.n, nm.n);
    if (!st)
        st = check_header(tr, nm.v, (int)nm.n);
    if (!st && t->nbranch + 2 > tr->bcap) {
        int cap = tr->bcap ? 2 * tr->bcap : 8;
        int *bs = realloc(t->branch_start, sizeof(int) * (size_t)cap);
        if (bs)
            t->branch_start = bs;
        char ***bn = bs ? realloc(t->branch_names, sizeof(char **) * (size_t)cap) : NULL;
        if (bn)
            t->branch_names = bn;
        char ***bu = bn ? realloc(t->branch_units, sizeof(char **) * (size_t)cap) : NULL;
        if (bu)
            t->branch_units = bu;
        char **bm = bu ? realloc(t->branch_models, sizeof(char *) * (size_t)cap) : NULL;
        if (bm)
            t->branch_models = bm;
        int *bc = bm ? realloc(t->branch_ncol, sizeof(int) * (size_t)cap) : NULL;
        if (bc)
            t->branch_ncol = bc;
        if (!bc)
            st = RC_ERR(tr->err, RC_ERR_NOMEM, "out of memory");
        else
            tr->bcap = cap;
    }
    char **un = st ? NULL : rc_calloc(nm.n, sizeof(char *));
    if (!st && !un)
        st = RC_ERR(tr->err, RC_ERR_NOMEM, "out of memory");
    for (size_t i = 0; !st && i < nm.n; i++) {
        const char *u = tr->have_units ? tr->units.v[i] : "";
        if (!(un[i] = rc_strdup(strcmp(u, "-") ? u : "")))
            st = RC_ERR(tr->err, RC_ERR_NOMEM, "out of memory");
    }
    strings_free(tr->units.v, tr->units.n);
    tr->units = (svec){0};
    tr->have_units = 0;
    if (!st && tr->scan) {
        double *row = realloc(tr->scratch, sizeof(double) * (nm.n + 1));
        if (row)
            tr->scratch = row;
        else
            st = RC_ERR(tr->err, RC_ERR_NOMEM, "out of memory");
    }
    if (!st && tr->scan && t->nbranch) { /* a scan keeps the current branch's names only:
                                            * branches may have different columns */
        strings_free(t->branch_names[t->nbranch - 1], (size_t)t->ncol);
        strings_free(t->branch_units[t->nbranch - 1], (size_t)t->ncol);
        t->branch_names[t->nbranch - 1] = t->branch_units[t->nbranch - 1] = NULL;
    }
    int width = (int)nm.n;
    if (!st && !tr->scan && t->nbranch)
        st = widen(tr, &nm.v, &un, width);
    if (st) {
        strings_free(nm.v, nm.n);
        strings_free(un, nm.n);
        return st;
    }
    if (tr->scan || !t->nbranch)
        t->ncol = width;
    tr->cur_names = nm.v;
    tr->cur_ncol = width;
    t->branch_ncol[t->nbranch] = width;
    t->branch_names[t->nbranch] = nm.v;
    t->branch_units[t->nbranch] = un;
    t->branch_models[t->nbranch] = tr->model; /* handed over */
    tr->model = NULL;
    t->branch_start[t->nbranch++] = t->nrow;
    t->names = t->branch_names[tr->scan ? t->nbranch - 1 : 0];
    t->units = t->branch_units[tr->scan ? t->nbranch - 1 : 0];
    return 0;
}

/* a comment line: model, units, column header, notes */
static int table_comment(treader *tr, const char *l)
{
    rc_table *t = tr->t;
    if (tr->lr->lineno == 1 && strstr(l, " branch file"))
        tr->kind = 'b';
    if (tr->lr->lineno == 1 && strstr(l, " diagnostics file"))
        tr->kind = 'd';
    if (!strncmp(l, "# model: ", 9)) {
        if (!t->model[0])
            snprintf(t->model, sizeof t->model, "%s", l + 9);
        free(tr->model);
        if (!(tr->model = rc_strdup(l + 9)))
            return RC_ERR(tr->err, RC_ERR_NOMEM, "out of memory");
        return 0;
    }
    if (!strncmp(l, "# units: ", 9)) {
        if (!t->units_line && !(t->units_line = rc_strdup(l + 9)))
            return RC_ERR(tr->err, RC_ERR_NOMEM, "out of memory");
        strings_free(tr->units.v, tr->units.n);
        tr->units = (svec){0};
        tr->have_units = 1;
        if (split(l + 9, &tr->units))
            return RC_ERR(tr->err, RC_ERR_NOMEM, "out of memory");
        return 0;
    }
    const char *q = l + 1;
    while (isspace((unsigned char)*q))
        q++;
    if (!strncmp(q, "BR ", 3) || !strncmp(q, "BR\t", 3))
        return table_header(tr, q);
    return 0;
}

/* a data row */
static int table_row(treader *tr, const char *p)
{
    rc_table *t = tr->t;
    const char *path = tr->lr->path;
    int lineno = tr->lr->lineno;
    if (!t->nbranch)
        return T_FAIL(tr, "%s:%d: data before the column header", path, lineno);
    if (!rc_linereader_terminated(tr->lr))
        return T_FAIL(tr, "%s:%d: the last line is incomplete (no end of line)", path, lineno);
    if (!tr->scan && (size_t)(t->nrow + 1) * (size_t)t->ncol > tr->vcap) {
        size_t cap = tr->vcap ? 2 * tr->vcap : (size_t)t->ncol * 256;
        double *nv = realloc(t->v, sizeof(double) * cap);
        if (!nv)
            return RC_ERR(tr->err, RC_ERR_NOMEM, "out of memory");
        t->v = nv;
        tr->vcap = cap;
    }
    double *row = tr->scan ? tr->scratch : t->v + (size_t)t->nrow * t->ncol;
    char **names = tr->cur_names;
    char tok[RC_TOKEN_MAX];
    for (int i = 0; i < tr->cur_ncol; i++) {
        int st = next_token(&p, tok, sizeof tok);
        if (st == 0)
            return T_FAIL(tr, "%s:%d: %d values, expected %d", path, lineno, i,
                          tr->cur_ncol);
        if (st < 0)
            return T_FAIL(tr, "%s:%d: column %d (%s): overlong word", path, lineno, i + 1,
                          names[i]);
        if (i == 2) { /* TY */
            if ((row[i] = rc_point_type_from_str(tok)) < 0)
                return T_FAIL(tr, "%s:%d: column 3 (TY): unknown point type '%s'", path, lineno,
                              tok);
            continue;
        }
        if (parse_real(tok, &row[i]))
            return T_FAIL(tr, "%s:%d: column %d (%s) is not a finite number: '%s'", path, lineno,
                          i + 1, names[i], tok);
        if (i < 2 && (row[i] != floor(row[i]) || fabs(row[i]) > INT_MAX))
            return T_FAIL(tr, "%s:%d: column %d (%s) must be an integer", path, lineno, i + 1,
                          names[i]);
        if (i == 3 && (row[i] != floor(row[i]) || row[i] < 0 || row[i] > INT_MAX))
            return T_FAIL(tr, "%s:%d: column 4 (LAB) must be a label number", path, lineno);
    }
    if (next_token(&p, tok, sizeof tok))
        return T_FAIL(tr, "%s:%d: more than %d values", path, lineno, tr->cur_ncol);
    for (int i = tr->cur_ncol; i < t->ncol; i++)
        row[i] = NAN;
    if (row[0] > tr->max_branch)
        tr->max_branch = (int)row[0];
    if (t->ncol > 3 && row[3] > tr->max_label)
        tr->max_label = (int)row[3];
    t->nrow++;
    return 0;
}

/* Reads a b- or d-file; scan: only checked (rows not kept), *max_branch its largest BR. */
static rc_table *table_read(const char *path, int scan, int *max_branch, int *max_label,
                            rc_error *err)
{
    rc_linereader *lr = rc_linereader_open(path, err);
    if (!lr)
        return NULL;
    rc_table *t = rc_calloc(1, sizeof *t);
    treader tr = {lr, t, err, {0}, 0, 0, 0, 0, scan, NULL, 0, NULL, 0, 0, NULL};
    int st = t ? 0 : RC_ERR(err, RC_ERR_NOMEM, "out of memory");
    const char *l;
    while (!st && (st = rc_linereader_next(lr, &l, err)) > 0) {
        if (l[0] == '#') {
            st = table_comment(&tr, l);
            continue;
        }
        const char *p = l;
        while (isspace((unsigned char)*p))
            p++;
        st = *p ? table_row(&tr, p) : 0;
    }
    strings_free(tr.units.v, tr.units.n);
    free(tr.scratch);
    free(tr.model);
    rc_linereader_close(lr);
    if (!st && !t->nbranch)
        st = RC_ERR(err, RC_ERR_CONFIG, "%s: no column header (is it a ridecont b-file?)", path);
    if (st) {
        rc_table_free(t);
        return NULL;
    }
    t->kind = tr.kind ? tr.kind : 'b';
    t->branch_start[t->nbranch] = t->nrow;
    if (max_branch)
        *max_branch = tr.max_branch;
    if (max_label)
        *max_label = tr.max_label;
    return t;
}

rc_table *rc_table_read(const char *path, rc_error *err)
{
    return table_read(path, 0, NULL, NULL, err);
}

int rc_table_scan_max(const char *path, int *max_branch, int *max_label, rc_error *err)
{
    rc_table *t = table_read(path, 1, max_branch, max_label, err);
    if (!t)
        return err->status;
    rc_table_free(t);
    return 0;
}

int rc_table_max_branch(const char *path, int *max_branch, rc_error *err)
{
    return rc_table_scan_max(path, max_branch, NULL, err);
}
