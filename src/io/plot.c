/* io — gnuplot scripts for branch and solution files, and running gnuplot. */
#include "io.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

/* ---------------------------------------------------------------------------------------------
 * A growing string
 * ------------------------------------------------------------------------------------------- */
typedef struct sbuf {
    char *s;
    size_t len, cap;
    int oom;
} sbuf;

static void sb_vadd(sbuf *b, const char *fmt, va_list ap)
{
    if (b->oom)
        return;
    for (;;) {
        va_list aq;
        va_copy(aq, ap);
        size_t room = b->cap - b->len;
        int n = vsnprintf(b->s ? b->s + b->len : NULL, b->s ? room : 0, fmt, aq);
        va_end(aq);
        if (n < 0) {
            b->oom = 1;
            return;
        }
        if (b->s && (size_t)n < room) {
            b->len += (size_t)n;
            return;
        }
        size_t cap = b->cap ? b->cap : 4096;
        while (cap - b->len <= (size_t)n)
            cap *= 2;
        char *ns = realloc(b->s, cap);
        if (!ns) {
            b->oom = 1;
            return;
        }
        b->s = ns;
        b->cap = cap;
    }
}

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void
sb_add(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sb_vadd(b, fmt, ap);
    va_end(ap);
}

void rc_plot_fputs_quoted(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; s && *s; s++) {
        if (*s == '\'')
            fputs("''", f);
        else
            fputc((unsigned char)*s < 0x20 || *s == 0x7f ? ' ' : *s, f);
    }
    fputc('\'', f);
}

/* A gnuplot single-quoted string: taken literally, '' for a quote; control characters (a
 * newline would end the command) become spaces (as rc_plot_fputs_quoted). */
static void sb_quote(sbuf *b, const char *s)
{
    sb_add(b, "'");
    for (; s && *s; s++) {
        if (*s == '\'')
            sb_add(b, "''");
        else if ((unsigned char)*s < 0x20 || *s == 0x7f)
            sb_add(b, " ");
        else
            sb_add(b, "%c", *s);
    }
    sb_add(b, "'");
}

/* A comment line "# TEXT 'NAME' 'COLUMN'...": file and column names come from the input and
 * are quoted, so neither a newline in them (which would end the comment and make the rest a
 * command) nor a final backslash (which would continue the comment onto the next line) can
 * change the script. */
static void sb_comment(sbuf *b, const char *name, const char *what)
{
    sb_add(b, "# ");
    sb_quote(b, name);
    sb_add(b, "%s; columns", what);
}

static void sb_comment_column(sbuf *b, const char *col)
{
    sb_add(b, " ");
    sb_quote(b, col);
}

/* ---------------------------------------------------------------------------------------------
 * Sources
 * ------------------------------------------------------------------------------------------- */
/* One s-file block with what the branch file of the run tells about it. */
typedef struct soldata {
    int label, type;
    double period;
    int ncol, nrow; /* file columns: tau, states, outputs */
    int st0, nst;   /* first state column (0-based) and count */
    int out0, nout; /* first output column and count */
    char **names;   /* ncol */
    char **units;   /* ncol, "" when unknown; units[0] is the time unit */
    double *v;      /* nrow x ncol, row-major */
    char model[256];
    char pname[160]; /* continued parameter (from the b-file), "" when unknown */
    double pvalue;
    int stab; /* 1, 0, or -1 when unknown */
    /* a `ridecont sim` time history (rc_plot_add_history): column 0 is t itself (period 1),
     * the rows are the last `record` forcing periods, `samples` rows each, so every
     * samples-th row from row 0 is a Poincare point (t = k T_F); result and order are sim's */
    int history, samples, record, order;
    char result[64];
} soldata;

typedef struct plot_src {
    char *name;
    char *legend; /* the legend's name for it (NULL: from name) */
    rc_table *owned;
    const rc_table *t;
    soldata *sol;
} plot_src;

struct rc_plot {
    rc_error err;
    plot_src *src;
    int nsrc, capsrc;
    char *xcol, *title, *output, *gnuplot;
    char **ycols;
    int ny, capy;
    int format, width, height;
    /* axes: ranges (lo < hi when set), log scales, dB (20 log10(y / db_ref)), reference lines */
    double xlo, xhi, ylo, yhi;
    int xrange, yrange, logx, logy, db;
    double db_ref;
    double *refs;
    char **ref_labels;
    int nref;
    int branch; /* the BR number to plot (0: every branch) */
};

RC_ERROR_ACCESSORS(plot)

static void sol_free(soldata *d)
{
    if (!d)
        return;
    for (int i = 0; i < d->ncol; i++) {
        if (d->names)
            free(d->names[i]);
        if (d->units)
            free(d->units[i]);
    }
    free(d->names);
    free(d->units);
    free(d->v);
    free(d);
}

rc_plot *rc_plot_create(void)
{
    rc_plot *pl = rc_calloc(1, sizeof *pl);
    if (!pl)
        return NULL;
    pl->width = RC_PLOT_WIDTH_DEFAULT;
    pl->height = RC_PLOT_HEIGHT_DEFAULT;
    return pl;
}

void rc_plot_free(rc_plot *pl)
{
    if (!pl)
        return;
    for (int i = 0; i < pl->nsrc; i++) {
        plot_src *s = &pl->src[i];
        free(s->name);
        free(s->legend);
        rc_table_free(s->owned);
        sol_free(s->sol);
    }
    free(pl->src);
    for (int i = 0; i < pl->ny; i++)
        free(pl->ycols[i]);
    free(pl->ycols);
    for (int i = 0; i < pl->nref; i++)
        free(pl->ref_labels[i]);
    free(pl->refs);
    free(pl->ref_labels);
    free(pl->xcol);
    free(pl->title);
    free(pl->output);
    free(pl->gnuplot);
    free(pl);
}

static int set_str(rc_plot *pl, char **dst, const char *v)
{
    char *c = NULL;
    if (v && !(c = rc_strdup(v)))
        return RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory");
    free(*dst);
    *dst = c;
    return RC_OK;
}

static int n_solutions(const rc_plot *pl)
{
    int k = 0;
    for (int i = 0; i < pl->nsrc; i++)
        k += pl->src[i].sol != NULL;
    return k;
}

static plot_src *new_src(rc_plot *pl, const char *name, int is_sol)
{
    if (pl->nsrc && (n_solutions(pl) > 0) != is_sol) {
        RC_ERR(&pl->err, RC_ERR_ARG,
               "%s: branch files and solution files cannot be mixed in one plot", name);
        return NULL;
    }
    if (pl->nsrc == pl->capsrc) {
        int cap = pl->capsrc ? 2 * pl->capsrc : 4;
        plot_src *ns = realloc(pl->src, sizeof *ns * (size_t)cap);
        if (!ns) {
            RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory");
            return NULL;
        }
        pl->src = ns;
        pl->capsrc = cap;
    }
    plot_src *s = &pl->src[pl->nsrc];
    memset(s, 0, sizeof *s);
    if (!(s->name = rc_strdup(name ? name : "table"))) {
        RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    return s;
}

int rc_plot_add_table(rc_plot *pl, const rc_table *t, const char *name)
{
    rc_error_clear(&pl->err);
    if (!t || t->ncol < 1)
        return RC_ERR(&pl->err, RC_ERR_ARG, "no table");
    plot_src *s = new_src(pl, name, 0);
    if (!s)
        return pl->err.status;
    s->t = t;
    pl->nsrc++;
    return RC_OK;
}

int rc_plot_add_branch_file(rc_plot *pl, const char *path)
{
    rc_error_clear(&pl->err);
    rc_table *t = rc_table_read(path, &pl->err);
    if (!t)
        return pl->err.status;
    if (t->nrow == 0) {
        rc_table_free(t);
        return RC_ERR(&pl->err, RC_ERR_CONFIG, "%s: no rows to plot", path);
    }
    plot_src *s = new_src(pl, path, 0);
    if (!s) {
        rc_table_free(t);
        return pl->err.status;
    }
    s->t = s->owned = t;
    pl->nsrc++;
    return RC_OK;
}

/* A column ridecont itself names (PERIOD, L2, STAB, MU): matched exactly and searched from
 * the end, so that a parameter named "mu" or "period" (matched without regard to case when a
 * user names a column) is not taken for it; -1 if none. */
static int reserved_col(char *const *names, int ncol, const char *name)
{
    for (int i = ncol - 1; i >= 0; i--)
        if (!strcmp(names[i], name))
            return i;
    return -1;
}

/* ---- one s-file block (rc_sfile_read_block) with what the run's branch file adds ---- */
/* Units, model, continued parameter and stability from DIR/b.NAME beside DIR/s.NAME (when it
 * can be read; a plot of the solution does not need it). */
static void sibling_info(soldata *d, const char *spath, const rc_sblock *blk)
{
    const char *base = strrchr(spath, '/');
    base = base ? base + 1 : spath;
    if (strncmp(base, "s.", 2))
        return;
    char bpath[4096];
    snprintf(bpath, sizeof bpath, "%.*sb.%s", (int)(base - spath), spath, base + 2);
    rc_error e;
    rc_table *t = rc_table_read(bpath, &e);
    if (!t)
        return;
    /* the label's row and branch first: the branches may have different columns (an
     * equilibrium branch, then the orbits from its Hopf point) */
    int row = -1, br = 0;
    for (int r = 0; r < t->nrow; r++)
        if ((int)t->v[(size_t)r * t->ncol + 3] == d->label) /* LAB, column 4 of every branch */
            row = r;
    while (row >= 0 && br + 1 < t->nbranch && t->branch_start[br + 1] <= row)
        br++;
    char **units = t->branch_units[br];
    snprintf(d->model, sizeof d->model, "%s",
             t->branch_models[br] ? t->branch_models[br] : t->model);
    int nc = rc_table_branch_ncol(t, br);
    int cp = reserved_col(t->branch_names[br], nc, "PERIOD");
    if (cp >= 0 && units[cp][0]) {
        free(d->units[0]);
        d->units[0] = rc_strdup(units[cp]);
    }
    for (int i = 0; i < d->nout; i++) {
        char mx[300];
        snprintf(mx, sizeof mx, "max(%s)", d->names[d->out0 + i]);
        int c = rc_table_branch_column(t, br, mx);
        if (c >= 0 && units[c][0]) {
            free(d->units[d->out0 + i]);
            d->units[d->out0 + i] = rc_strdup(units[c]);
        }
    }
    /* the stability at this label, and the continued parameter: column 5 of the header of
     * the label's branch (an appended branch may continue another parameter); its value from
     * the block's parameters */
    int cs = reserved_col(t->branch_names[br], nc, "STAB");
    if (row >= 0 && cs >= 0)
        d->stab = (int)t->v[(size_t)row * t->ncol + cs];
    const char *pn = rc_table_branch_ncol(t, br) >= 5 ? t->branch_names[br][4] : NULL;
    for (int k = 0; pn && k < blk->npar; k++)
        if (!strcmp(blk->par_names[k], pn)) {
            snprintf(d->pname, sizeof d->pname, "%s", pn);
            d->pvalue = blk->par[k];
        }
    rc_table_free(t);
}

static soldata *read_solution_block(const char *path, int label, rc_error *err)
{
    rc_sblock *blk = NULL;
    if (rc_sfile_read_block(path, label, &blk, err))
        return NULL;
    if (blk->kind == RC_PROBLEM_EQUILIBRIUM) {
        RC_ERR(err, RC_ERR_ARG, "%s: label %d is an equilibrium: it has no time history", path,
               label);
        rc_sblock_free(blk);
        return NULL;
    }
    soldata *d = rc_calloc(1, sizeof *d);
    if (d) {
        d->label = label;
        d->type = blk->type;
        d->stab = -1;
        d->period = blk->period;
        d->st0 = 1;
        d->nst = blk->n;
        d->out0 = blk->nout ? blk->n + 1 : 0;
        d->nout = blk->nout;
        d->nrow = blk->nrow;
        /* the block's arrays move into the plot's */
        d->ncol = blk->width;
        d->names = blk->names;
        d->v = blk->v;
        blk->names = NULL;
        blk->nnames = 0;
        blk->v = NULL;
        d->units = rc_calloc((size_t)d->ncol, sizeof(char *));
    }
    int ok = d && d->units;
    for (int i = 0; ok && i < d->ncol; i++)
        ok = (d->units[i] = rc_strdup("")) != NULL;
    if (!ok) {
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        sol_free(d);
        rc_sblock_free(blk);
        return NULL;
    }
    sibling_info(d, path, blk);
    rc_sblock_free(blk);
    return d;
}

/* Adds a solution or history read for `path` (d NULL: reading failed, the error is set);
 * the plot keeps d. */
static int add_soldata(rc_plot *pl, const char *path, soldata *d)
{
    if (!d)
        return pl->err.status;
    plot_src *s = new_src(pl, path, 1);
    if (!s) {
        sol_free(d);
        return pl->err.status;
    }
    s->sol = d;
    pl->nsrc++;
    return RC_OK;
}

int rc_plot_add_solution(rc_plot *pl, const char *spath, int label)
{
    rc_error_clear(&pl->err);
    if (!spath)
        return RC_ERR(&pl->err, RC_ERR_ARG, "no s-file");
    if (pl->nsrc && !n_solutions(pl))
        return RC_ERR(&pl->err, RC_ERR_ARG,
                      "%s: branch files and solution files cannot be mixed in one plot", spath);
    return add_soldata(pl, spath, read_solution_block(spath, label, &pl->err));
}

/* ---- a `ridecont sim` time history (h.NAME, doc/files.md) ---- */
/* One header line of a history into d (model, forcing period and counts, result, units,
 * column names); 0, or an error for a malformed one. */
static int history_header(soldata *d, const char *l, const char *path, int lineno, double *tf,
                          int *periods, rc_error *err)
{
    if (lineno == 1) {
        if (strncmp(l, "# ridecont sim history: ", 24))
            return RC_ERR(err, RC_ERR_CONFIG, "%s:1: not a ridecont sim history", path);
        snprintf(d->model, sizeof d->model, "%s", l + 24);
    } else if (!strncmp(l, "# forcing_period=", 17)) {
        if (sscanf(l + 17, "%lf samples=%d periods=%d record=%d", tf, &d->samples, periods,
                   &d->record) != 4 ||
            !(*tf > 0) || !isfinite(*tf) || d->samples < 1 || d->record < 1 || *periods < 1)
            return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: bad forcing period line", path, lineno);
    } else if (!strncmp(l, "# result: ", 10)) {
        const char *o = strstr(l, " order=");
        if (!o || sscanf(o, " order=%d", &d->order) != 1)
            return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: bad result line", path, lineno);
        snprintf(d->result, sizeof d->result, "%.*s", (int)(o - l - 10), l + 10);
    } else if (!strncmp(l, "# units: ", 9) || (d->units && !d->names)) {
        /* the units line, then the column names */
        int names = d->units != NULL, n = 0;
        char **v = NULL;
        for (const char *q = l + (names ? 1 : 9);;) {
            while (isspace((unsigned char)*q))
                q++;
            if (!*q)
                break;
            size_t len = strcspn(q, " \t");
            char **nv = realloc(v, sizeof *nv * (size_t)(n + 1));
            if (nv)
                v = nv;
            if (!nv || !(v[n] = malloc(len + 1))) {
                for (int i = 0; i < n; i++)
                    free(v[i]);
                free(v);
                return RC_ERR(err, RC_ERR_NOMEM, "out of memory");
            }
            snprintf(v[n], len + 1, "%.*s", (int)len, q);
            if (!names && !strcmp(v[n], "-"))
                v[n][0] = '\0';
            n++;
            q += len;
        }
        if (names && n != d->ncol) {
            for (int i = 0; i < n; i++)
                free(v[i]);
            free(v);
            return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: %d column names for %d units", path,
                          lineno, n, d->ncol);
        }
        if (names)
            d->names = v;
        else {
            d->units = v;
            d->ncol = n;
        }
    }
    return RC_OK;
}

/* One data row of a history appended to d->v (capacity *cap rows). */
static int history_row(soldata *d, const char *l, const char *path, int lineno, size_t *cap,
                       rc_error *err)
{
    if (!d->names || d->ncol < 2)
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: data before the units and column names", path,
                      lineno);
    if ((size_t)d->nrow == *cap) {
        size_t nc = *cap ? 2 * *cap : 1024;
        double *nv = realloc(d->v, sizeof *nv * nc * (size_t)d->ncol);
        if (!nv)
            return RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        d->v = nv;
        *cap = nc;
    }
    double *row = d->v + (size_t)d->nrow * d->ncol;
    const char *q = l;
    for (int i = 0; i < d->ncol; i++) {
        char *end;
        row[i] = strtod(q, &end);
        if (end == q || !isfinite(row[i]))
            return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: column %d (%s): %s", path, lineno, i + 1,
                          d->names[i], end == q ? "missing or not a number" : "not finite");
        q = end;
    }
    while (isspace((unsigned char)*q))
        q++;
    if (*q)
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: more than %d values", path, lineno, d->ncol);
    d->nrow++;
    return RC_OK;
}

/* Reads a history; keeps the rows of its last `record` forcing periods. */
static soldata *read_history(const char *path, rc_error *err)
{
    rc_linereader *lr = rc_linereader_open(path, err);
    if (!lr)
        return NULL;
    soldata *d = rc_calloc(1, sizeof *d);
    int st = d ? RC_OK : RC_ERR(err, RC_ERR_NOMEM, "out of memory"), periods = 0;
    double tf = 0;
    size_t cap = 0;
    const char *l;
    while (!st && (st = rc_linereader_next(lr, &l, err)) > 0) {
        int lineno = rc_linereader_lineno(lr);
        if (l[0] == '#' || lineno == 1)
            st = history_header(d, l, path, lineno, &tf, &periods, err);
        else if (l[strspn(l, " \t")])
            st = history_row(d, l, path, lineno, &cap, err);
    }
    rc_linereader_close(lr);
    if (!st && (!d->samples || !d->result[0] || !d->names))
        st = RC_ERR(err, RC_ERR_CONFIG,
                    "%s: no forcing period, result or column lines (is it a ridecont sim "
                    "history?)",
                    path);
    if (!st && d->nrow < 2)
        st = RC_ERR(err, RC_ERR_CONFIG, "%s: no rows to plot", path);
    if (st) {
        sol_free(d);
        return NULL;
    }
    /* the recorded periods: the last record * samples + 1 rows */
    int keep = d->record * d->samples + 1;
    if (keep < d->nrow) {
        memmove(d->v, d->v + (size_t)(d->nrow - keep) * d->ncol,
                sizeof(double) * (size_t)keep * d->ncol);
        d->nrow = keep;
    }
    d->history = 1;
    d->label = 0;
    d->type = -1;
    d->stab = -1;
    d->period = tf;
    d->st0 = 1;
    d->nst = d->ncol - 1; /* states and outputs alike: looked up by name */
    return d;
}

int rc_plot_add_history(rc_plot *pl, const char *path)
{
    rc_error_clear(&pl->err);
    if (!path)
        return RC_ERR(&pl->err, RC_ERR_ARG, "no history file");
    if (pl->nsrc && !n_solutions(pl))
        return RC_ERR(&pl->err, RC_ERR_ARG,
                      "%s: branch files and solution files cannot be mixed in one plot", path);
    return add_soldata(pl, path, read_history(path, &pl->err));
}

int rc_plot_file_kind(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    char line[32] = "";
    int kind = fgets(line, sizeof line, f) ? 'b' : 0;
    if (!strncmp(line, "# ridecont sim history: ", 24))
        kind = 'h';
    else if (!strncmp(line, "#@ label=", 9))
        kind = 's';
    fclose(f);
    return kind;
}

/* ---------------------------------------------------------------------------------------------
 * Settings
 * ------------------------------------------------------------------------------------------- */
int rc_plot_set_x(rc_plot *pl, const char *col)
{
    rc_error_clear(&pl->err);
    return set_str(pl, &pl->xcol, col);
}

int rc_plot_add_y(rc_plot *pl, const char *col)
{
    rc_error_clear(&pl->err);
    if (!col || !*col)
        return RC_ERR(&pl->err, RC_ERR_ARG, "empty y column");
    if (pl->ny == pl->capy) {
        int cap = pl->capy ? 2 * pl->capy : 4;
        char **ny = realloc(pl->ycols, sizeof *ny * (size_t)cap);
        if (!ny)
            return RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory");
        pl->ycols = ny;
        pl->capy = cap;
    }
    if (!(pl->ycols[pl->ny] = rc_strdup(col)))
        return RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory");
    pl->ny++;
    return RC_OK;
}

int rc_plot_set_title(rc_plot *pl, const char *title)
{
    rc_error_clear(&pl->err);
    return set_str(pl, &pl->title, title);
}

int rc_plot_format(const char *path)
{
    const char *dot = path ? strrchr(path, '.') : NULL;
    const char *slash = path ? strrchr(path, '/') : NULL;
    if (!dot || (slash && dot < slash))
        return -1;
    if (!rc_strcasecmp(dot, ".png"))
        return RC_PLOT_PNG;
    if (!rc_strcasecmp(dot, ".svg"))
        return RC_PLOT_SVG;
    if (!rc_strcasecmp(dot, ".pdf"))
        return RC_PLOT_PDF;
    return -1;
}

int rc_plot_set_output(rc_plot *pl, const char *path)
{
    rc_error_clear(&pl->err);
    int fmt = rc_plot_format(path);
    if (fmt < 0) {
        const char *dot = path ? strrchr(path, '.') : NULL;
        return RC_ERR(&pl->err, RC_ERR_ARG,
                      "%s: unsupported image type%s%s%s (use .png, .svg or .pdf)",
                      path ? path : "(null)", dot ? " '" : "", dot ? dot : "", dot ? "'" : "");
    }
    int st = set_str(pl, &pl->output, path);
    if (!st)
        pl->format = fmt;
    return st;
}

int rc_plot_set_size(rc_plot *pl, int width, int height)
{
    rc_error_clear(&pl->err);
    if (width < 100 || width > 10000 || height < 100 || height > 10000)
        return RC_ERR(&pl->err, RC_ERR_ARG, "plot size %dx%d: each side must be 100..10000", width,
                      height);
    pl->width = width;
    pl->height = height;
    return RC_OK;
}

int rc_plot_set_gnuplot(rc_plot *pl, const char *program)
{
    rc_error_clear(&pl->err);
    return set_str(pl, &pl->gnuplot, program && *program ? program : NULL);
}

/* ---------------------------------------------------------------------------------------------
 * Script generation
 * ------------------------------------------------------------------------------------------- */
int rc_plot_set_range(rc_plot *pl, char axis, double lo, double hi)
{
    rc_error_clear(&pl->err);
    if (axis != 'x' && axis != 'y')
        return RC_ERR(&pl->err, RC_ERR_ARG, "range of axis '%c': x or y", axis);
    if (!isfinite(lo) || !isfinite(hi) || !(lo < hi))
        return RC_ERR(&pl->err, RC_ERR_ARG, "%crange %g:%g: two finite numbers, low < high",
                      axis, lo, hi);
    if (axis == 'x') {
        pl->xlo = lo, pl->xhi = hi, pl->xrange = 1;
    } else {
        pl->ylo = lo, pl->yhi = hi, pl->yrange = 1;
    }
    return RC_OK;
}

int rc_plot_set_log(rc_plot *pl, char axis, int on)
{
    rc_error_clear(&pl->err);
    if (axis != 'x' && axis != 'y')
        return RC_ERR(&pl->err, RC_ERR_ARG, "log scale of axis '%c': x or y", axis);
    *(axis == 'x' ? &pl->logx : &pl->logy) = on != 0;
    return RC_OK;
}

int rc_plot_set_db(rc_plot *pl, double ref)
{
    rc_error_clear(&pl->err);
    if (!isfinite(ref) || !(ref > 0))
        return RC_ERR(&pl->err, RC_ERR_ARG, "dB reference %g: a positive number", ref);
    pl->db = 1;
    pl->db_ref = ref;
    return RC_OK;
}

int rc_plot_add_ref(rc_plot *pl, double y, const char *label)
{
    rc_error_clear(&pl->err);
    if (!isfinite(y))
        return RC_ERR(&pl->err, RC_ERR_ARG, "reference line at %g: a finite number", y);
    double *nv = realloc(pl->refs, sizeof *nv * (size_t)(pl->nref + 1));
    if (nv)
        pl->refs = nv;
    char **nl = nv ? realloc(pl->ref_labels, sizeof *nl * (size_t)(pl->nref + 1)) : NULL;
    if (nl)
        pl->ref_labels = nl;
    char *l = nl ? rc_strdup(label ? label : "") : NULL;
    if (!l)
        return RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory");
    pl->refs[pl->nref] = y;
    pl->ref_labels[pl->nref++] = l;
    return RC_OK;
}

int rc_plot_set_legend(rc_plot *pl, const char *name)
{
    rc_error_clear(&pl->err);
    if (!pl->nsrc)
        return RC_ERR(&pl->err, RC_ERR_ARG, "a legend name before any file");
    return set_str(pl, &pl->src[pl->nsrc - 1].legend, name);
}

int rc_plot_set_branch(rc_plot *pl, int br)
{
    rc_error_clear(&pl->err);
    if (br < 0)
        return RC_ERR(&pl->err, RC_ERR_ARG, "branch %d: a BR number (1, 2, ...)", br);
    pl->branch = br;
    return RC_OK;
}

/* The value a y row is drawn at: in dB, 20 log10(y / ref). */
static double y_drawn(const rc_plot *pl, double y)
{
    return pl->db ? 20 * log10(y / pl->db_ref) : y;
}

/* Ranges, log scales and reference lines (after the axis labels). A reference line is at a
 * y value in the plotted unit (dB when --db), labelled at its left end above the line. */
static int axis_settings(rc_plot *pl, sbuf *b)
{
    if (pl->logy && pl->yrange && pl->ylo <= 0)
        return RC_ERR(&pl->err, RC_ERR_ARG, "log y axis with the range starting at %g", pl->ylo);
    if (pl->logx && pl->xrange && pl->xlo <= 0)
        return RC_ERR(&pl->err, RC_ERR_ARG, "log x axis with the range starting at %g", pl->xlo);
    if (pl->xrange)
        sb_add(b, "\nset xrange [%.12g:%.12g]", pl->xlo, pl->xhi);
    if (pl->yrange)
        sb_add(b, "\nset yrange [%.12g:%.12g]", pl->ylo, pl->yhi);
    /* on a log axis '%g' labels decades 1, 0.1, 0.0001 (gnuplot's default format can print
     * 1.00000 and 0.00010 there) */
    if (pl->logx)
        sb_add(b, "\nset logscale x\nset format x '%%g'");
    if (pl->logy)
        sb_add(b, "\nset logscale y\nset format y '%%g'");
    for (int i = 0; i < pl->nref; i++) {
        if (pl->logy && pl->refs[i] <= 0)
            return RC_ERR(&pl->err, RC_ERR_ARG, "reference line at %g on a log y axis",
                          pl->refs[i]);
        sb_add(b, "\nset arrow from graph 0, first %.12g to graph 1, first %.12g nohead "
                  "lw 1.5 lc rgb '#555555' dt 3 front",
               pl->refs[i], pl->refs[i]);
        if (pl->ref_labels[i][0]) {
            sb_add(b, "\nset label ");
            sb_quote(b, pl->ref_labels[i]);
            sb_add(b, " at graph 0.01, first %.12g offset 0,0.6 left tc rgb '#333333' front",
                   pl->refs[i]);
        }
    }
    return RC_OK;
}

/* Colour-blind-safe (Okabe-Ito) line colours, then further distinct ones. */
static const char *const colours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00",
                                      "#56B4E9", "#000000", "#8C564B", "#7F7F7F", "#BCBD22"};
#define NCOLOURS ((int)(sizeof colours / sizeof colours[0]))

static void axis_label(sbuf *b, const char *name, const char *unit)
{
    char text[600];
    if (unit && *unit)
        snprintf(text, sizeof text, "%s [%s]", name, unit);
    else
        snprintf(text, sizeof text, "%s", name);
    sb_quote(b, text);
}

/* "a, b [m]" when the units agree; "a [m], b [s]" otherwise */
static void multi_label(sbuf *b, int n, const char *const *names, const char *const *units)
{
    int same = 1;
    for (int i = 1; i < n; i++)
        same &= !strcmp(units[i], units[0]);
    sbuf t = {0};
    for (int i = 0; i < n; i++) {
        sb_add(&t, "%s%s", i ? ", " : "", names[i]);
        if (!same && units[i][0])
            sb_add(&t, " [%s]", units[i]);
    }
    if (same && units[0][0])
        sb_add(&t, " [%s]", units[0]);
    sb_quote(b, t.s ? t.s : "");
    free(t.s);
}

/* room around the data: branch plots for the special-point labels at the ends, time
 * histories only vertically */
static void preamble(const rc_plot *pl, sbuf *b, int branch)
{
    sb_add(b, "# gnuplot script written by ridecont plot; run it with: gnuplot THIS_FILE\n"
              "# Self-contained: the data are the datablocks ($NAME << EOD ... EOD) below.\n"
              "# Edit the settings, the colours (lc) and dash types (dt) in the plot command\n"
              "# freely; change the terminal line for another format or size.\n");
    switch (pl->format) {
    case RC_PLOT_SVG:
        sb_add(b,
               "set terminal svg size %d,%d font 'sans,11' noenhanced background rgb "
               "'white'\n",
               pl->width, pl->height);
        break;
    case RC_PLOT_PDF:
        sb_add(b, "set terminal pdfcairo size %gin,%gin font 'sans,10' noenhanced\n",
               pl->width / 100.0, pl->height / 100.0);
        break;
    default:
        sb_add(b, "set terminal pngcairo size %d,%d font 'sans,11' noenhanced\n", pl->width,
               pl->height);
    }
    sb_add(b, "set output ");
    sb_quote(b, pl->output);
    sb_add(b, "\nset encoding utf8\nset grid\nset key below\nset autoscale fix\n");
    if (branch)
        sb_add(b, "set offsets graph 0.02, graph 0.08, graph 0.08, graph 0.04\n");
    else
        sb_add(b, "set offsets 0, 0, graph 0.05, graph 0.05\n");
}

/* The column names and units of one branch of a source: a branch file records them in the
 * header of every branch (an appended branch may be continued in another parameter, so its
 * column 5 is another one); a table added by the caller has one set. */
static char **bnames(const plot_src *s, int br)
{
    return s->t->branch_names ? s->t->branch_names[br] : s->t->names;
}

static char **bunits(const plot_src *s, int br)
{
    return s->t->branch_units ? s->t->branch_units[br] : s->t->units;
}

/* The number of columns of that branch's own header. */
static int bncol(const plot_src *s, int br)
{
    return rc_table_branch_ncol(s->t, br);
}

/* Column by name (case-insensitive) or 1-based number; -1 if none. */
static int col_lookup(char *const *names, int ncol, const char *spec)
{
    for (int i = 0; i < ncol; i++)
        if (!rc_strcasecmp(names[i], spec))
            return i;
    char *end;
    long k = strtol(spec, &end, 10);
    if (*spec && !*end && k >= 1 && k <= ncol)
        return (int)k - 1;
    return -1;
}

static int column_list(rc_error *err, const char *what, char *const *names, int ncol,
                       const char *col)
{
    sbuf b = {0};
    for (int i = 0; i < ncol && b.len < 600; i++)
        sb_add(&b, "%s%s", i ? " " : "", names[i]);
    RC_ERR(err, RC_ERR_NOTFOUND, "%s: no column '%s' (columns: %s)", what, col, b.s ? b.s : "");
    free(b.s);
    return RC_ERR_NOTFOUND;
}

/* Default y column: the first monitor after L2, or L2 itself. */
static int default_y(char *const *names, int ncol)
{
    int l2 = reserved_col(names, ncol, "L2");
    if (l2 < 0)
        return -1;
    if (l2 + 1 < ncol && strcmp(names[l2 + 1], "STAB") && strcmp(names[l2 + 1], "MU"))
        return l2 + 1;
    return l2;
}

/* DIR/b.NAME -> b.NAME */
static const char *base_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* 1 when the sources' file names without their directories differ from each other: legend
 * entries can then use those */
static int short_legend_names(const rc_plot *pl)
{
    for (int i = 0; i < pl->nsrc; i++)
        for (int j = i + 1; j < pl->nsrc; j++)
            if (!strcmp(base_name(pl->src[i].name), base_name(pl->src[j].name)))
                return 0;
    return 1;
}

/* 1 when the sources are not all the same file (solutions: a label of each) */
static int several_files(const rc_plot *pl)
{
    for (int i = 1; i < pl->nsrc; i++)
        if (strcmp(pl->src[i].name, pl->src[0].name))
            return 1;
    return 0;
}

/* Is row r a bifurcation point (LP, BP, PD, TR, HB)? cty is the TY column (or -1). */
static int bifurcation_row(const rc_table *t, int cty, int r)
{
    if (cty < 0)
        return 0;
    int ty = (int)t->v[(size_t)r * t->ncol + cty];
    return ty == RC_PT_LP || ty == RC_PT_BP || ty == RC_PT_PD || ty == RC_PT_TR ||
           ty == RC_PT_HB;
}

/* Writes the rows a..e (inclusive) as "x y1 .. yk", then, with envelopes (cm not NULL), k
 * more columns: the envelope column cm[k] of y k, or y k again where it has none. */
static void write_rows(const rc_plot *pl, sbuf *b, const rc_table *t, int a, int e, int cx,
                       const int *cy, const int *cm, int ny)
{
    for (int r = a; r <= e; r++) {
        const double *row = t->v + (size_t)r * t->ncol;
        sb_add(b, "%.12g", row[cx]);
        for (int k = 0; k < ny; k++)
            sb_add(b, " %.12g", y_drawn(pl, row[cy[k]]));
        for (int k = 0; cm && k < ny; k++)
            sb_add(b, " %.12g", y_drawn(pl, row[cm[k] >= 0 ? cm[k] : cy[k]]));
        sb_add(b, "\n");
    }
}

typedef struct plot_item {
    char block[64];
    int ycol; /* using column of y (2..) */
    int colour, dashed, labels, thin; /* thin: lw 1 (a long trajectory), else lw 2 */
    int kind; /* ITEM_LINES (or labels when `labels`), ITEM_DOTS, ITEM_TEXT, ITEM_LEADERS,
                 ITEM_POINTS (dots with a legend entry) */
    char title[512]; /* "" = notitle */
} plot_item;

enum { ITEM_LINES, ITEM_DOTS, ITEM_TEXT, ITEM_LEADERS, ITEM_POINTS };

typedef struct item_list {
    plot_item *v;
    int n, cap, oom;
} item_list;

static plot_item *add_item(item_list *l)
{
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 16;
        plot_item *nv = realloc(l->v, sizeof *nv * (size_t)cap);
        if (!nv) {
            l->oom = 1;
            return NULL;
        }
        l->v = nv;
        l->cap = cap;
    }
    plot_item *it = &l->v[l->n++];
    memset(it, 0, sizeof *it);
    return it;
}

static void plot_line(sbuf *b, const item_list *items, int with_keys)
{
    sb_add(b, "plot ");
    for (int i = 0; i < items->n; i++) {
        const plot_item *it = &items->v[i];
        if (i)
            sb_add(b, ", \\\n     ");
        const char *col = colours[it->colour % NCOLOURS];
        if (it->kind == ITEM_DOTS)
            sb_add(b, "%s using 1:%d with points pt 7 ps 0.8 lc rgb '%s' notitle", it->block,
                   it->ycol, col);
        else if (it->kind == ITEM_TEXT)
            sb_add(b, "%s using 1:2:3:4 with labels left tc rgb variable notitle", it->block);
        else if (it->kind == ITEM_LEADERS)
            sb_add(b, "%s using 1:2 with lines lw 0.5 lc rgb '#999999' notitle", it->block);
        else if (it->kind == ITEM_POINTS) { /* black, to stand out on the curve; a shape
                                                 * per source (filled circle, square, ...) */
            static const int shapes[] = {7, 5, 9, 11, 13};
            sb_add(b, "%s using 1:%d with points pt %d ps 1.1 lc rgb '#000000' title ", it->block,
                   it->ycol, shapes[it->colour % 5]);
            sb_quote(b, it->title);
        }
        else if (it->labels)
            sb_add(b,
                   "%s using 1:%d:%d with labels point pt 7 ps 0.8 lc rgb '%s' "
                   "tc rgb 'black' offset char 0.6,0.6 left notitle",
                   it->block, it->ycol, it->labels, col);
        else {
            sb_add(b, "%s using 1:%d with lines lw %d lc rgb '%s' dt %d ", it->block, it->ycol,
                   it->thin ? 1 : 2, col, it->dashed ? 2 : 1);
            if (it->title[0]) {
                sb_add(b, "title ");
                sb_quote(b, it->title);
            } else
                sb_add(b, "notitle");
        }
    }
    if (with_keys)
        sb_add(b, ", \\\n     keyentry with lines lw 2 lc rgb 'black' dt 1 title 'stable'"
                  ", \\\n     keyentry with lines lw 2 lc rgb 'black' dt 2 title 'unstable'");
    sb_add(b, "\n");
}

static void plot_command(sbuf *b, const item_list *items, int with_keys)
{
    plot_line(b, items, with_keys);
    sb_add(b, "unset output\n");
}

/* Two rows drawn at the same place: every plotted coordinate equal to 1e-5 relative (far
 * below what a plot resolves; a restart recomputes its first point only to the Newton
 * tolerance). */
static int near(double a, double b)
{
    return fabs(a - b) <= 1e-5 * fmax(fmax(fabs(a), fabs(b)), 1e-12);
}

static int same_point(const rc_table *t, int r, int q, int cx, const int *cy, int ny)
{
    const double *a = t->v + (size_t)r * t->ncol, *c = t->v + (size_t)q * t->ncol;
    if (!near(a[cx], c[cx]))
        return 0;
    for (int k = 0; k < ny; k++)
        if (!near(a[cy[k]], c[cy[k]]))
            return 0;
    return 1;
}

/* A special point's type: located, or unlocated (its text "BP?" says so in the plot). */
static int special_type(int ty)
{
    return (ty > RC_PT_NONE && ty < RC_PT_COUNT) || rc_point_type_unlocated(ty);
}

/* A special point's text, placed by place_labels so that no two overlap. */
typedef struct plabel {
    double x, y;   /* the point, as drawn */
    double lx, ly; /* where its text starts (left end, vertical middle) */
    int colour;    /* of its curve */
    char text[96];
} plabel;

typedef struct label_list {
    plabel *v;
    int n, cap, oom;
} label_list;

static void add_label(label_list *l, double x, double y, int colour, const char *text)
{
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 16;
        plabel *nv = realloc(l->v, sizeof *nv * (size_t)cap);
        if (!nv) {
            l->oom = 1;
            return;
        }
        l->v = nv;
        l->cap = cap;
    }
    plabel *p = &l->v[l->n++];
    p->x = p->lx = x;
    p->y = p->ly = y;
    p->colour = colour;
    snprintf(p->text, sizeof p->text, "%s", text);
}

/* An axis position in [0, 1] of the data range (log axes in log10), and back. */
static double to_unit(double v, double lo, double hi, int lg)
{
    return lg ? (log10(v) - log10(lo)) / (log10(hi) - log10(lo)) : (v - lo) / (hi - lo);
}

static double from_unit(double u, double lo, double hi, int lg)
{
    return lg ? pow(10, log10(lo) + u * (log10(hi) - log10(lo))) : lo + u * (hi - lo);
}

/* Text boxes in plot-area units: a character's width and a line's height, from the image
 * size (11 pt sans, about 7 by 16 pixels, in an area about 85 % by 80 % of the image). */
typedef struct box {
    double u0, v0, u1, v1;
} box;

static int boxes_meet(const box *a, const box *b)
{
    return a->u0 < b->u1 && b->u0 < a->u1 && a->v0 < b->v1 && b->v0 < a->v1;
}

/* Greedy placement: each text, in the order of the list, goes to the first of a ring of
 * candidate places around its point (right and above first, then further up and down, then
 * left) where its box meets no text placed before and no other point's dot, and stays in
 * the plot area; when none is free it keeps the first. lo/hi: the drawn data range. */
static void place_labels(const rc_plot *pl, label_list *l, double xlo, double xhi, double ylo,
                         double yhi)
{
    double cw = 7.0 / (0.85 * pl->width), lh = 16.0 / (0.8 * pl->height);
    box *placed = rc_calloc((size_t)l->n + 1, sizeof *placed);
    if (!placed) {
        l->oom = 1;
        return;
    }
    /* candidate offsets in (character widths, line heights) of the text's left middle */
    static const double cand[][2] = {{0.8, 0.7},  {0.8, -0.7}, {0.8, 1.7},  {0.8, -1.7},
                                     {0.8, 2.7},  {0.8, -2.7}, {0.8, 3.7},  {0.8, -3.7},
                                     {0.8, 4.7},  {0.8, -4.7}, {-1, 0.7},   {-1, -0.7},
                                     {-1, 1.7},   {-1, -1.7},  {0.8, 5.7},  {0.8, -5.7}};
    const int nc = (int)(sizeof cand / sizeof cand[0]);
    for (int i = 0; i < l->n; i++) {
        plabel *p = &l->v[i];
        double u = to_unit(p->x, xlo, xhi, pl->logx), v = to_unit(p->y, ylo, yhi, pl->logy);
        double w = cw * (double)strlen(p->text);
        box best = {0, 0, 0, 0};
        if (!isfinite(u) || !isfinite(v)) { /* not on a log axis: drawn by nobody, not moved */
            placed[i] = (box){-1, -1, -1, -1};
            continue;
        }
        for (int c = 0; c < nc; c++) {
            double du = cand[c][0] < 0 ? -w - 0.8 * cw : cand[c][0] * cw;
            box bx = {u + du, v + cand[c][1] * lh - 0.5 * lh, u + du + w,
                      v + cand[c][1] * lh + 0.5 * lh};
            if (c == 0)
                best = bx;
            int free_ = bx.u0 >= 0 && bx.u1 <= 1.02 && bx.v0 >= -0.02 && bx.v1 <= 1.05;
            for (int k = 0; k < i && free_; k++)
                free_ = !boxes_meet(&bx, &placed[k]);
            for (int k = 0; k < l->n && free_; k++) { /* the dots of the other points */
                double pu = to_unit(l->v[k].x, xlo, xhi, pl->logx);
                double pv = to_unit(l->v[k].y, ylo, yhi, pl->logy);
                box dot = {pu - 0.5 * cw, pv - 0.25 * lh, pu + 0.5 * cw, pv + 0.25 * lh};
                free_ = k == i || !boxes_meet(&bx, &dot);
            }
            if (free_) {
                best = bx;
                break;
            }
        }
        placed[i] = best;
        p->lx = from_unit(best.u0, xlo, xhi, pl->logx);
        p->ly = from_unit(0.5 * (best.v0 + best.v1), ylo, yhi, pl->logy);
    }
    free(placed);
}

/* The placed texts as a datablock $LABELS (x y "text") and, for a text moved away from its
 * point, a thin leader line in $LEADERS; adds their plot items. */
static void label_blocks(sbuf *b, const label_list *l, item_list *items)
{
    int nlead = 0;
    if (!l->n)
        return;
    sb_add(b, "$LABELS << EOD\n");
    for (int i = 0; i < l->n; i++)
        sb_add(b, "%.12g %.12g \"%s\" 0x%s\n", l->v[i].lx, l->v[i].ly, l->v[i].text,
               colours[l->v[i].colour % NCOLOURS] + 1);
    sb_add(b, "EOD\n");
    for (int i = 0; i < l->n; i++) {
        const plabel *p = &l->v[i];
        if (p->lx == p->x && p->ly == p->y)
            continue;
        if (!nlead++)
            sb_add(b, "$LEADERS << EOD\n");
        sb_add(b, "%.12g %.12g\n%.12g %.12g\n\n", p->x, p->y, p->lx, p->ly);
    }
    if (nlead)
        sb_add(b, "EOD\n");
    plot_item *it = add_item(items);
    if (it) {
        snprintf(it->block, sizeof it->block, "$LABELS");
        it->kind = ITEM_TEXT;
    }
    if (nlead && (it = add_item(items))) {
        snprintf(it->block, sizeof it->block, "$LEADERS");
        it->kind = ITEM_LEADERS;
    }
}

/* The special points of rows r0..r1 as "x y1 .. yk "TY LAB"": consecutive points at the same
 * place (the EP where a run restarted from an LP and that LP found again) share one label
 * "EP 8, LP 9". With quiet_ends (several curves in one plot, whose end points pile up at the
 * ends of the x range) a point that is only an EP keeps its dot but gets no text. Returns the
 * number of points. */
static int special_block(const rc_plot *pl, sbuf *b, const char *base, const rc_table *t, int r0,
                         int r1, int cx, const int *cy, int ny, int cty, int clab, int quiet_ends,
                         int colour0, label_list *ll)
{
    int nsp = 0;
    for (int r = r0; r <= r1 && cty >= 0; r++) {
        int ty = (int)t->v[(size_t)r * t->ncol + cty];
        if (!special_type(ty))
            continue;
        if (!nsp++)
            sb_add(b, "%s_P << EOD\n", base);
        write_rows(pl, b, t, r, r, cx, cy, NULL, ny);
        if (!b->oom)
            b->len--; /* the label goes after the numbers, before the newline */
        sbuf txt = {0};
        int only_ep = 1;
        for (int q = r, n = 0; q <= r1; q++) {
            int tq = (int)t->v[(size_t)q * t->ncol + cty];
            if (!special_type(tq))
                continue;
            if (q > r && !same_point(t, r, q, cx, cy, ny))
                break;
            int lab = clab >= 0 ? (int)t->v[(size_t)q * t->ncol + clab] : 0;
            sb_add(&txt, "%s%s", n++ ? ", " : "", rc_point_type_str(tq));
            if (lab > 0)
                sb_add(&txt, " %d", lab);
            only_ep &= tq == RC_PT_EP;
            r = q;
        }
        const char *text = quiet_ends && only_ep ? "" : txt.s ? txt.s : "";
        sb_add(b, " \"%s\"\n", text);
        for (int k = 0; k < ny && *text; k++)
            add_label(ll, t->v[(size_t)r * t->ncol + cx],
                      y_drawn(pl, t->v[(size_t)r * t->ncol + cy[k]]), colour0 + k, text);
        b->oom |= txt.oom;
        free(txt.s);
    }
    if (nsp)
        sb_add(b, "EOD\n");
    return nsp;
}

static int branch_selected(const rc_plot *pl, const rc_table *t, int br);

/* The x and y range drawn (r: xlo xhi ylo yhi): the ranges set, else the data's over the
 * branches drawn (positive values only on a log axis); never empty. */
static void drawn_range(const rc_plot *pl, const int *cx, const int *cy, const int *cm, int ny,
                        double *r)
{
    r[0] = r[2] = INFINITY;
    r[1] = r[3] = -INFINITY;
    for (int s = 0, ib = 0; s < pl->nsrc; s++) {
        const rc_table *t = pl->src[s].t;
        for (int br = 0; br < t->nbranch; br++, ib++) {
            if (!branch_selected(pl, t, br))
                continue;
            for (int row = t->branch_start[br]; row < t->branch_start[br + 1]; row++) {
                const double *v = t->v + (size_t)row * t->ncol;
                if (!pl->logx || v[cx[ib]] > 0) {
                    r[0] = fmin(r[0], v[cx[ib]]);
                    r[1] = fmax(r[1], v[cx[ib]]);
                }
                for (int k = 0; k < 2 * ny; k++) { /* the y columns, then their envelopes */
                    int c = k < ny ? cy[(size_t)ib * ny + k] : cm[(size_t)ib * ny + k - ny];
                    double y = c >= 0 ? y_drawn(pl, v[c]) : NAN;
                    if (isfinite(y) && (!pl->logy || y > 0)) {
                        r[2] = fmin(r[2], y);
                        r[3] = fmax(r[3], y);
                    }
                }
            }
        }
    }
    if (pl->xrange)
        r[0] = pl->xlo, r[1] = pl->xhi;
    if (pl->yrange)
        r[2] = pl->ylo, r[3] = pl->yhi;
    for (int a = 0; a < 4; a += 2) {
        int lg = a ? pl->logy : pl->logx;
        if (!(r[a] < r[a + 1])) { /* one value, or none: a range around it */
            double c = isfinite(r[a]) ? r[a] : 1;
            r[a] = lg ? c / 2 : c - 0.5 * fmax(fabs(c), 1);
            r[a + 1] = lg ? c * 2 : c + 0.5 * fmax(fabs(c), 1);
        }
    }
}

/* Is branch br of t drawn: every branch, or the one whose BR is pl->branch? */
static int branch_selected(const rc_plot *pl, const rc_table *t, int br)
{
    int r0 = t->branch_start[br];
    if (!pl->branch)
        return 1;
    if (r0 >= t->branch_start[br + 1])
        return 0;
    int cbr = rc_table_branch_column(t, br, "BR");
    return cbr >= 0 ? (int)t->v[(size_t)r0 * t->ncol + cbr] == pl->branch : br + 1 == pl->branch;
}

/* In dB every drawn y must be positive: the first row that is not, as an error. */
static int db_check(rc_plot *pl, const char *what, const rc_table *t, int br, const int *ys,
                    int ny, char *const *nm)
{
    for (int r = t->branch_start[br]; pl->db && r < t->branch_start[br + 1]; r++)
        for (int k = 0; k < ny; k++)
            if (!(t->v[(size_t)r * t->ncol + ys[k]] > 0))
                return RC_ERR(&pl->err, RC_ERR_CONFIG,
                              "%s, row %d: %s = %g cannot be drawn in dB (not positive)", what,
                              r + 1, nm[ys[k]], t->v[(size_t)r * t->ncol + ys[k]]);
    return RC_OK;
}

/* A periodic branch (orbits) has a PERIOD column; an equilibrium branch has none. */
static int periodic_branch(const plot_src *s, int br)
{
    return reserved_col(bnames(s, br), bncol(s, br), "PERIOD") >= 0;
}

/* A Hopf diagram: the branches drawn include equilibria and orbits (the orbits from a Hopf
 * point, in the same file or another). */
static int hopf_diagram(const rc_plot *pl)
{
    int eq = 0, po = 0;
    for (int s = 0; s < pl->nsrc; s++)
        for (int br = 0; br < pl->src[s].t->nbranch; br++)
            if (branch_selected(pl, pl->src[s].t, br)) {
                int p = periodic_branch(&pl->src[s], br);
                po |= p;
                eq |= !p;
            }
    return eq && po;
}

/* In a Hopf diagram an orbit's y column max(NAME) is drawn with its min(NAME), the envelope
 * of the oscillation about the equilibrium's NAME (whose max and min are NAME itself): the
 * column of min(NAME) in branch br, or -1 (not a Hopf diagram, not an orbit, no such column,
 * min(NAME) drawn as a y column of its own, or dB, where a minimum has no meaning). */
static int envelope_column(const rc_plot *pl, const plot_src *s, int br, const char *yname,
                           int hopf)
{
    size_t n = strlen(yname);
    char head[5];
    snprintf(head, sizeof head, "%s", yname);
    if (!hopf || pl->db || !periodic_branch(s, br) || n < 6 || rc_strcasecmp(head, "max(") ||
        yname[n - 1] != ')')
        return -1;
    char mn[300];
    snprintf(mn, sizeof mn, "min(%.*s)", (int)(n - 5), yname + 4);
    for (int k = 0; k < pl->ny; k++)
        if (!rc_strcasecmp(pl->ycols[k], mn))
            return -1;
    return col_lookup(bnames(s, br), bncol(s, br), mn);
}

/* The y axis label: the columns' names and units; in a Hopf diagram an enveloped max(NAME)
 * reads "NAME; orbits: max(NAME), min(NAME)". */
static void branch_ylabel(const rc_plot *pl, sbuf *b, char *const *n0, char *const *u0,
                          const int *cy0, const int *env, int ny)
{
    const char *names[64], *units[64];
    char text[64][320], dbu[64][160];
    int m = ny < 64 ? ny : 64;
    for (int k = 0; k < m; k++) {
        const char *nm = n0[cy0[k]];
        size_t n = strlen(nm);
        if (env[k] && n > 5)
            snprintf(text[k], sizeof text[k], "%.*s; orbits: %s, min(%.*s)", (int)(n - 5), nm + 4,
                     nm, (int)(n - 5), nm + 4);
        else
            snprintf(text[k], sizeof text[k], "%s", nm);
        names[k] = text[k];
        units[k] = u0[cy0[k]];
        if (pl->db) {
            snprintf(dbu[k], sizeof dbu[k], "dB re %g%s%s", pl->db_ref, *units[k] ? " " : "",
                     units[k]);
            units[k] = dbu[k];
        }
    }
    multi_label(b, m, names, units);
}

/* The stability a row is drawn with: its STAB (1 when there is no STAB column), except for a
 * branch's first row when it is marginal, a multiplier on the unit circle (MU within 1e-6 of
 * 1 for orbits, of 0 for equilibria): a branch started at a bifurcation (the orbits from a
 * Hopf point, a branch switched at a period doubling) is drawn from its start with the
 * stability of its second row, not with a dashed first step. */
static int drawn_stab(const rc_table *t, int cs, int cmu, int periodic, int r, int r0, int r1)
{
    if (cs < 0)
        return 1;
    if (r == r0 && r0 < r1 && cmu >= 0 &&
        fabs(t->v[(size_t)r * t->ncol + cmu] - (periodic ? 1 : 0)) <= 1e-6)
        r = r0 + 1;
    return t->v[(size_t)r * t->ncol + cs] != 0;
}

static int branch_script(rc_plot *pl, sbuf *b)
{
    /* The columns, by name from the first branch of the first source (x: its column 5, the
     * continued parameter; y: its first monitor), or as given, then found in every branch. */
    int ny = pl->ny ? pl->ny : 1, nb_total = 0, fs = -1, fb = 0, ib0 = 0;
    for (int s = 0; s < pl->nsrc; s++)
        for (int br = 0; br < pl->src[s].t->nbranch; br++, nb_total++)
            if (fs < 0 && branch_selected(pl, pl->src[s].t, br))
                fs = s, fb = br, ib0 = nb_total;
    /* the defaults and axis labels come from the first branch drawn */
    const plot_src *s0 = &pl->src[fs < 0 ? 0 : fs];
    int *cx = rc_calloc((size_t)nb_total, sizeof(int));
    int *cy = rc_calloc((size_t)nb_total * (size_t)ny, sizeof(int));
    int *cm = rc_calloc((size_t)nb_total * (size_t)ny, sizeof(int)); /* envelopes, or -1 */
    int *env = rc_calloc((size_t)ny, sizeof(int)); /* y column k has an envelope somewhere */
    const char **yspec = rc_calloc((size_t)ny, sizeof(char *));
    item_list items = {0};
    label_list ll = {0};
    int st = RC_OK;
    if (!cx || !cy || !cm || !env || !yspec) {
        st = RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    if (fs < 0) {
        st = RC_ERR(&pl->err, RC_ERR_CONFIG, "%s: no branch %d (BR)", s0->name, pl->branch);
        goto out;
    }
    char *const *n0 = bnames(s0, fb);
    const char *xspec = pl->xcol;
    int hopf = hopf_diagram(pl);
    if (!xspec) {
        if (bncol(s0, fb) < 5) {
            st = RC_ERR(&pl->err, RC_ERR_CONFIG, "%s: fewer than 5 columns; give the x column",
                        s0->name);
            goto out;
        }
        xspec = n0[4];
    }
    for (int k = 0; k < ny; k++) {
        yspec[k] = pl->ny ? pl->ycols[k] : NULL;
        if (!yspec[k]) {
            int c = default_y(n0, bncol(s0, fb));
            if (c < 0) {
                st = RC_ERR(&pl->err, RC_ERR_CONFIG, "%s: no L2 column; give the y column",
                            s0->name);
                goto out;
            }
            yspec[k] = n0[c];
        }
    }
    for (int s = 0, ib = 0; s < pl->nsrc; s++)
        for (int br = 0; br < pl->src[s].t->nbranch; br++, ib++) {
            char *const *nm = bnames(&pl->src[s], br);
            int nc = bncol(&pl->src[s], br);
            if (!branch_selected(pl, pl->src[s].t, br))
                continue;
            char what[600];
            if (pl->src[s].t->nbranch > 1)
                snprintf(what, sizeof what, "%s, branch %d", pl->src[s].name, br + 1);
            else
                snprintf(what, sizeof what, "%s", pl->src[s].name);
            if ((cx[ib] = col_lookup(nm, nc, xspec)) < 0) {
                st = column_list(&pl->err, what, nm, nc, xspec);
                goto out;
            }
            for (int k = 0; k < ny; k++) {
                if ((cy[(size_t)ib * ny + k] = col_lookup(nm, nc, yspec[k])) < 0) {
                    st = column_list(&pl->err, what, nm, nc, yspec[k]);
                    goto out;
                }
                cm[(size_t)ib * ny + k] = envelope_column(pl, &pl->src[s], br, nm[cy[(size_t)ib * ny + k]], hopf);
                env[k] |= cm[(size_t)ib * ny + k] >= 0;
            }
            if ((st = db_check(pl, what, pl->src[s].t, br, cy + (size_t)ib * ny, ny, nm)))
                goto out;
        }
    preamble(pl, b, 1);
    /* title */
    sb_add(b, "set title ");
    if (pl->title)
        sb_quote(b, pl->title);
    else {
        sbuf tt = {0};
        for (int s = 0; s < pl->nsrc; s++) {
            const char *m = pl->src[s].t->model;
            int dup = 0;
            for (int q = 0; q < s; q++)
                dup |= !strcmp(pl->src[q].t->model, m);
            if (!dup && *m)
                sb_add(&tt, "%s%s", tt.len ? " / " : "", m);
        }
        sb_quote(b, tt.s ? tt.s : s0->name);
        free(tt.s);
    }
    char *const *u0 = bunits(s0, fb);
    sb_add(b, "\nset xlabel ");
    axis_label(b, n0[cx[ib0]], u0[cx[ib0]]);
    sb_add(b, "\nset ylabel ");
    branch_ylabel(pl, b, n0, u0, cy + (size_t)ib0 * ny, env, ny);
    if ((st = axis_settings(pl, b)))
        goto out;
    sb_add(b, "\n\n");
    /* datablocks: per source and branch the stable parts, the unstable parts (segments
     * separated by a blank line, each extended to the first row of the next part so the
     * curve is continuous) and the special points */
    int colour = 0, any_unstable = 0, any_stab = 0;
    /* legend entries name the files without their directories when that stays unambiguous */
    int short_names = short_legend_names(pl);
    for (int s = 0, ib = 0; s < pl->nsrc; s++) {
        const plot_src *src = &pl->src[s];
        const rc_table *t = src->t;
        for (int br = 0; br < t->nbranch; br++, ib++) {
            char *const *nm = bnames(src, br);
            int nc = bncol(src, br);
            int cs = reserved_col(nm, nc, "STAB"), cty = col_lookup(nm, nc, "TY");
            int clab = col_lookup(nm, nc, "LAB"), cbr = col_lookup(nm, nc, "BR");
            int cmu = reserved_col(nm, nc, "MU"), po = periodic_branch(src, br);
            const int *ys = cy + (size_t)ib * ny, *ms = cm + (size_t)ib * ny;
            int xc = cx[ib], nenv = 0;
            for (int k = 0; k < ny; k++)
                nenv += ms[k] >= 0;
            int r0 = t->branch_start[br], r1 = t->branch_start[br + 1] - 1;
            if (r1 < r0 || !branch_selected(pl, t, br))
                continue;
            any_stab |= cs >= 0;
            int brno = cbr >= 0 ? (int)t->v[(size_t)r0 * t->ncol + cbr] : br + 1;
            char base[48];
            snprintf(base, sizeof base, "$F%d_B%d", s + 1, br + 1);
            char what[96];
            snprintf(what, sizeof what, ", branch %d: rows %d to %d", brno, r0 + 1, r1 + 1);
            sb_comment(b, src->name, what);
            sb_comment_column(b, nm[xc]);
            for (int k = 0; k < ny; k++)
                sb_comment_column(b, nm[ys[k]]);
            for (int k = 0; k < ny && nenv; k++)
                sb_comment_column(b, nm[ms[k] >= 0 ? ms[k] : ys[k]]);
            sb_add(b, "\n");
            int nstab[2] = {0, 0};
            for (int part = 1; part >= 0; part--) { /* stable, then unstable */
                sbuf blk = {0};
                int first = 1, from = r0;
                for (int r = r0; r <= r1;) {
                    int stab = drawn_stab(t, cs, cmu, po, r, r0, r1), e = r;
                    while (e + 1 <= r1 && drawn_stab(t, cs, cmu, po, e + 1, r0, r1) == stab)
                        e++;
                    /* the row both parts share at the change: a bifurcation point there (whose
                     * own STAB is marginal: a multiplier on the unit circle) or else the first
                     * row of the next part */
                    int shared = e;
                    if (e < r1)
                        shared = (bifurcation_row(t, cty, e) && !bifurcation_row(t, cty, e + 1))
                                     ? e
                                     : e + 1;
                    if (stab == part) {
                        if (!first)
                            sb_add(&blk, "\n");
                        first = 0;
                        write_rows(pl, &blk, t, from, shared, xc, ys, nenv ? ms : NULL, ny);
                        nstab[part]++;
                    }
                    from = shared;
                    r = e + 1;
                }
                if (nstab[part]) {
                    sb_add(b, "%s_%s << EOD\n%sEOD\n", base, part ? "S" : "U", blk.s);
                    if (!part)
                        any_unstable = 1;
                }
                free(blk.s);
            }
            int nsp =
                special_block(pl, b, base, t, r0, r1, xc, ys, ny, cty, clab, nb_total * ny > 1,
                              colour, &ll);
            for (int k = 0; k < ny; k++, colour++) {
                char title[512];
                size_t tl = 0;
                title[0] = '\0';
                if (ny > 1)
                    tl += (size_t)snprintf(title + tl, sizeof title - tl, "%s, ", nm[ys[k]]);
                snprintf(title + tl, sizeof title - tl, "%s",
                         src->legend ? src->legend
                                     : short_names ? base_name(src->name) : src->name);
                if (t->nbranch > 1 && !pl->branch) {
                    tl = strlen(title);
                    snprintf(title + tl, sizeof title - tl, ", branch %d", brno);
                }
                if (hopf) {
                    tl = strlen(title);
                    snprintf(title + tl, sizeof title - tl, "%s",
                             periodic_branch(src, br) ? " (orbits)" : " (equilibria)");
                }
                for (int part = 1; part >= 0; part--) {
                    if (!nstab[part])
                        continue;
                    plot_item *it = add_item(&items);
                    if (!it)
                        break;
                    snprintf(it->block, sizeof it->block, "%s_%s", base, part ? "S" : "U");
                    it->ycol = 2 + k;
                    it->colour = colour;
                    it->dashed = !part;
                    /* the legend entry on the first part drawn */
                    if (part == 1 || !nstab[1])
                        snprintf(it->title, sizeof it->title, "%s", title);
                    if (ms[k] >= 0 && (it = add_item(&items))) { /* the envelope: no entry */
                        snprintf(it->block, sizeof it->block, "%s_%s", base, part ? "S" : "U");
                        it->ycol = 2 + ny + k;
                        it->colour = colour;
                        it->dashed = !part;
                    }
                }
                if (nsp) {
                    plot_item *it = add_item(&items);
                    if (!it)
                        break;
                    snprintf(it->block, sizeof it->block, "%s_P", base);
                    it->ycol = 2 + k;
                    it->colour = colour;
                    it->kind = ITEM_DOTS;
                }
            }
        }
    }
    if (!items.n) {
        st = RC_ERR(&pl->err, RC_ERR_CONFIG, "nothing to plot: the branch files have no rows");
        goto out;
    }
    {
        double r[4];
        drawn_range(pl, cx, cy, cm, ny, r);
        place_labels(pl, &ll, r[0], r[1], r[2], r[3]);
    }
    label_blocks(b, &ll, &items);
    if (items.oom || ll.oom) {
        st = RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    sb_add(b, "\n");
    plot_command(b, &items, any_stab && any_unstable);
out:
    free(cx);
    free(cy);
    free(cm);
    free(env);
    free(yspec);
    free(items.v);
    free(ll.v);
    return st;
}

/* Column of a solution by name: "t"/"time" (-1), "tau" (0, an s-file's phase t / period),
 * outputs first, then states, or a 1-based number of the s-file columns (1 = tau, given as
 * t). -2 when none. */
static int sol_column(const soldata *d, const char *name)
{
    if (!rc_strcasecmp(name, "t") || !rc_strcasecmp(name, "time"))
        return -1;
    if (!d->history && !rc_strcasecmp(name, "tau")) /* the phase t / period, 0 to 1 */
        return 0;
    for (int i = 0; i < d->nout; i++)
        if (!rc_strcasecmp(d->names[d->out0 + i], name))
            return d->out0 + i;
    for (int i = 0; i < d->nst; i++)
        if (!rc_strcasecmp(d->names[d->st0 + i], name))
            return d->st0 + i;
    char *end;
    long k = strtol(name, &end, 10);
    if (*name && !*end && k >= 1 && k <= d->ncol)
        return k == 1 ? -1 : (int)k - 1;
    return -2;
}

/* An unknown column, or (name NULL) a history plotted without naming its y columns: the
 * error lists the columns there are. */
static int sol_unknown(rc_plot *pl, const plot_src *s, const char *name)
{
    const soldata *d = s->sol;
    sbuf b = {0};
    sb_add(&b, "t");
    for (int i = 0; i < d->nout; i++)
        sb_add(&b, " %s", d->names[d->out0 + i]);
    if (d->nst) {
        sb_add(&b, "%s", d->history ? "" : "; states:");
        for (int i = 0; i < d->nst; i++)
            sb_add(&b, " %s", d->names[d->st0 + i]);
    }
    if (!name)
        RC_ERR(&pl->err, RC_ERR_NOTFOUND,
               "%s: a time history; name the y column (or x and y for a phase portrait; "
               "columns: %s)",
               s->name, b.s ? b.s : "");
    else if (d->history)
        RC_ERR(&pl->err, RC_ERR_NOTFOUND, "%s: no column '%s' (columns: %s)", s->name, name,
               b.s ? b.s : "");
    else
        RC_ERR(&pl->err, RC_ERR_NOTFOUND, "%s, label %d: no output or state '%s' (outputs: %s)",
               s->name, d->label, name, b.s ? b.s : "");
    free(b.s);
    return RC_ERR_NOTFOUND;
}

static double sol_value(const soldata *d, int r, int c)
{
    const double *row = d->v + (size_t)r * d->ncol;
    return c < 0 ? (d->history ? row[0] : row[0] * d->period) : row[c];
}

/* A phase portrait of a history: its Poincare points (every samples-th row from the first,
 * t = k T_F) as datablock $P<s+1>; 1 when written. */
static int poincare_block(sbuf *b, const soldata *d, int s, int cx, const int *ys, int ny)
{
    sb_add(b, "$P%d << EOD\n", s + 1);
    for (int r = 0; r < d->nrow; r += d->samples) {
        sb_add(b, "%.12g", sol_value(d, r, cx));
        for (int k = 0; k < ny; k++)
            sb_add(b, " %.12g", sol_value(d, r, ys[k]));
        sb_add(b, "\n");
    }
    sb_add(b, "EOD\n");
    return 1;
}

static const char *sol_name(const soldata *d, int c)
{
    return c < 0 ? "t" : d->names[c];
}

/* units[0] is the time unit, that of t (c < 0); tau = t / period (an s-file's column 0) has
 * none */
static const char *sol_unit(const soldata *d, int c)
{
    return c < 0 ? d->units[0] : c == 0 && !d->history ? "" : d->units[c];
}

/* The default time history: outputs in different units (m/s^2, m, N) on one axis would hide
 * all but the largest, so one panel per unit, stacked (gnuplot multiplot), each with its own
 * y label. One unit: the single plot. Items are source-major, ycol 2 + k for column k. */
static int unit_panels(rc_plot *pl, sbuf *b, const item_list *items, const soldata *d0,
                       const int *cy, int ny)
{
    int *group = rc_calloc((size_t)ny, sizeof *group), ng = 0;
    const char **gunit = rc_calloc((size_t)ny, sizeof *gunit);
    item_list sub = {0};
    if (!group || !gunit) {
        free(group);
        free(gunit);
        return RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory");
    }
    for (int k = 0; k < ny; k++) {
        const char *u = sol_unit(d0, cy[k]);
        int g = 0;
        while (g < ng && strcmp(gunit[g], u))
            g++;
        if (g == ng)
            gunit[ng++] = u;
        group[k] = g;
    }
    if (ng < 2) {
        plot_command(b, items, 0);
    } else {
        sb_add(b, "set multiplot layout %d,1\nunset xlabel\n", ng);
        for (int g = 0; g < ng; g++) {
            const char *names[64], *units[64];
            int m = 0;
            for (int k = 0; k < ny && m < 64; k++)
                if (group[k] == g)
                    names[m] = sol_name(d0, cy[k]), units[m++] = gunit[g];
            sb_add(b, "set ylabel ");
            multi_label(b, m, names, units);
            sb_add(b, "\n");
            sub.n = 0;
            for (int i = 0; i < items->n; i++) {
                if (group[items->v[i].ycol - 2] != g)
                    continue;
                plot_item *it = add_item(&sub);
                if (it)
                    *it = items->v[i];
            }
            /* one curve: the y label names it; the time axis labelled under the last panel */
            sb_add(b, sub.n > 1 ? "set key below\n" : "unset key\n");
            if (g == ng - 1) {
                sb_add(b, "set xlabel ");
                axis_label(b, sol_name(d0, -1), sol_unit(d0, -1));
                sb_add(b, "\n");
            }
            plot_line(b, &sub, 0);
            if (!g)
                sb_add(b, "unset title\n");
        }
        sb_add(b, "unset multiplot\nunset output\n");
    }
    int st = sub.oom ? RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory") : RC_OK;
    free(sub.v);
    free(group);
    free(gunit);
    return st;
}

/* A history's part of a title: "period 2 (h.bus, last 64 forcing periods)". */
static void history_title(sbuf *tt, const plot_src *src)
{
    const soldata *d = src->sol;
    if (!strcmp(d->result, "periodic"))
        sb_add(tt, "period %d", d->order);
    else
        sb_add(tt, "%s", d->result);
    sb_add(tt, " (%s, last %d forcing periods)", base_name(src->name), d->record);
}

/* The title: as set, or "MODEL: label 4 (UZ, omega = 1.5, unstable)" for one label, "MODEL,
 * omega = 1.5: labels 2 (UZ, stable), 4 (UZ, unstable)" for several at the same parameter
 * value; a sim history is described by its result (history_title). */
static void solution_title(const rc_plot *pl, sbuf *b)
{
    const soldata *d0 = pl->src[0].sol;
    if (pl->title) {
        sb_quote(b, pl->title);
        return;
    }
    int common = d0->pname[0] != '\0' && pl->nsrc > 1, nlab = 0;
    for (int s = 1; s < pl->nsrc && common; s++)
        common =
            !strcmp(pl->src[s].sol->pname, d0->pname) && pl->src[s].sol->pvalue == d0->pvalue;
    for (int s = 0; s < pl->nsrc; s++)
        nlab += !pl->src[s].sol->history;
    sbuf tt = {0};
    sb_add(&tt, "%s", d0->model[0] ? d0->model : pl->src[0].name);
    if (common)
        sb_add(&tt, ", %s = %.6g", d0->pname, d0->pvalue);
    sb_add(&tt, ": ");
    if (nlab)
        sb_add(&tt, "label%s ", nlab > 1 ? "s" : "");
    for (int s = 0, n = 0; s < pl->nsrc; s++) {
        const soldata *d = pl->src[s].sol;
        if (d->history) {
            sb_add(&tt, "%s", s ? "; " : "");
            history_title(&tt, &pl->src[s]);
            continue;
        }
        sb_add(&tt, "%s%d (%s", n++ ? ", " : s ? "; label " : "", d->label,
               d->type >= 0 ? rc_point_type_str(d->type) : "?");
        if (d->pname[0] && !common)
            sb_add(&tt, ", %s = %.6g", d->pname, d->pvalue);
        if (d->stab >= 0)
            sb_add(&tt, ", %s", d->stab ? "stable" : "unstable");
        sb_add(&tt, ")");
    }
    sb_quote(b, tt.s ? tt.s : "");
    free(tt.s);
}

/* A solution curve's legend entry: "NAME, " (the y column; NULL: a phase portrait of one y,
 * whose axes name it) and what the source is: its --legend name, a history's file, or the
 * label (with the file when the labels come from several files). */
static void solution_legend(const rc_plot *pl, int s, const char *yname, int files,
                            int short_names, char *out, size_t len)
{
    const plot_src *src = &pl->src[s];
    const char *file = short_names ? base_name(src->name) : src->name;
    char what[400];
    if (src->legend)
        snprintf(what, sizeof what, "%s", src->legend);
    else if (src->sol->history)
        snprintf(what, sizeof what, "%s", file);
    else if (files)
        snprintf(what, sizeof what, "%s label %d", file, src->sol->label);
    else if (pl->nsrc > 1 || !yname)
        snprintf(what, sizeof what, "label %d", src->sol->label);
    else
        what[0] = '\0';
    snprintf(out, len, "%s%s%s", yname ? yname : "", yname && what[0] ? ", " : "", what);
}

static int solution_script(rc_plot *pl, sbuf *b)
{
    const soldata *d0 = pl->src[0].sol;
    int ny = pl->ny ? pl->ny : (d0->nout ? d0->nout : d0->nst);
    int *cy = rc_calloc((size_t)pl->nsrc * (size_t)ny, sizeof(int));
    int *cx = rc_calloc((size_t)pl->nsrc, sizeof(int));
    item_list items = {0};
    int st = RC_OK;
    if (!cy || !cx) {
        st = RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    for (int s = 0; s < pl->nsrc; s++) {
        const soldata *d = pl->src[s].sol;
        if (d->history && !pl->ny) {
            st = sol_unknown(pl, &pl->src[s], NULL);
            goto out;
        }
        cx[s] = pl->xcol ? sol_column(d, pl->xcol) : -1;
        if (cx[s] == -2) {
            st = sol_unknown(pl, &pl->src[s], pl->xcol);
            goto out;
        }
        for (int k = 0; k < ny; k++) {
            int c;
            if (pl->ny) {
                if ((c = sol_column(d, pl->ycols[k])) == -2) {
                    st = sol_unknown(pl, &pl->src[s], pl->ycols[k]);
                    goto out;
                }
            } else {
                int dn = d->nout ? d->nout : d->nst;
                if (dn != ny) {
                    st = RC_ERR(&pl->err, RC_ERR_CONFIG,
                                "%s, label %d: other outputs than the first solution; name "
                                "the y columns",
                                pl->src[s].name, d->label);
                    goto out;
                }
                c = d->nout ? d->out0 + k : d->st0 + k;
            }
            cy[(size_t)s * ny + k] = c;
        }
    }
    preamble(pl, b, 0);
    sb_add(b, "set title ");
    solution_title(pl, b);
    sb_add(b, "\nset xlabel ");
    axis_label(b, sol_name(d0, cx[0]), sol_unit(d0, cx[0]));
    sb_add(b, "\nset ylabel ");
    {
        const char *names[64], *units[64];
        int m = ny < 64 ? ny : 64;
        for (int k = 0; k < m; k++) {
            names[k] = sol_name(d0, cy[k]);
            units[k] = sol_unit(d0, cy[k]);
        }
        multi_label(b, m, names, units);
    }
    if (pl->db)
        st = RC_ERR(&pl->err, RC_ERR_ARG, "dB is for branch plots (amplitudes), not orbits");
    if (st || (st = axis_settings(pl, b)))
        goto out;
    sb_add(b, "\n\n");
    int colour = 0, files = several_files(pl), short_names = short_legend_names(pl);
    for (int s = 0; s < pl->nsrc; s++) {
        const soldata *d = pl->src[s].sol;
        const int *ys = cy + (size_t)s * ny;
        char what[160];
        if (d->history)
            snprintf(what, sizeof what, ": sim history, the last %d forcing periods of %.12g",
                     d->record, d->period);
        else
            snprintf(what, sizeof what, ", label %d: period %.12g", d->label, d->period);
        sb_comment(b, pl->src[s].name, what);
        sb_comment_column(b, sol_name(d, cx[s]));
        for (int k = 0; k < ny; k++)
            sb_comment_column(b, sol_name(d, ys[k]));
        sb_add(b, "\n$S%d << EOD\n", s + 1);
        for (int r = 0; r < d->nrow; r++) {
            sb_add(b, "%.12g", sol_value(d, r, cx[s]));
            for (int k = 0; k < ny; k++)
                sb_add(b, " %.12g", sol_value(d, r, ys[k]));
            sb_add(b, "\n");
        }
        sb_add(b, "EOD\n");
        int poincare = d->history && cx[s] >= 0 && poincare_block(b, d, s, cx[s], ys, ny);
        for (int k = 0; k < ny; k++, colour++) {
            plot_item *it = add_item(&items);
            if (!it)
                break;
            snprintf(it->block, sizeof it->block, "$S%d", s + 1);
            it->ycol = 2 + k;
            it->colour = colour;
            it->thin = d->history;
            it->dashed = d->stab == 0; /* an unstable orbit dashed, as on branches */
            if (poincare && (it = add_item(&items))) {
                snprintf(it->block, sizeof it->block, "$P%d", s + 1);
                it->ycol = 2 + k;
                it->colour = s;
                it->kind = ITEM_POINTS;
                snprintf(it->title, sizeof it->title, "Poincare section (t = k T_F)%s%s",
                         pl->nsrc > 1 ? ", " : "", pl->nsrc > 1 ? base_name(pl->src[s].name) : "");
                it = &items.v[items.n - 2]; /* the curve's entry, below */
            }
            solution_legend(pl, s, cx[s] >= 0 && ny == 1 ? NULL : sol_name(d, ys[k]), files,
                            short_names, it->title, sizeof it->title);
        }
    }
    if (items.oom) {
        st = RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    sb_add(b, "\n");
    if (!pl->ny && cx[0] == -1)
        st = unit_panels(pl, b, &items, d0, cy, ny);
    else
        plot_command(b, &items, 0);
out:
    free(cx);
    free(cy);
    free(items.v);
    return st;
}

char *rc_plot_script(rc_plot *pl)
{
    rc_error_clear(&pl->err);
    if (!pl->nsrc) {
        RC_ERR(&pl->err, RC_ERR_ARG, "nothing to plot: add a branch file or a solution");
        return NULL;
    }
    if (!pl->output) {
        RC_ERR(&pl->err, RC_ERR_ARG, "no output file set (rc_plot_set_output)");
        return NULL;
    }
    sbuf b = {0};
    int st = n_solutions(pl) ? solution_script(pl, &b) : branch_script(pl, &b);
    if (!st && b.oom)
        st = RC_ERR(&pl->err, RC_ERR_NOMEM, "out of memory");
    if (st) {
        free(b.s);
        return NULL;
    }
    return b.s;
}

int rc_plot_write_script(rc_plot *pl, const char *path)
{
    char *s = rc_plot_script(pl);
    if (!s)
        return pl->err.status;
    FILE *f = fopen(path, "w");
    if (!f) {
        free(s);
        return RC_ERR(&pl->err, RC_ERR_IO, "cannot write %s: %s", path, strerror(errno));
    }
    size_t n = strlen(s);
    int bad = fwrite(s, 1, n, f) != n;
    bad |= fclose(f) != 0;
    free(s);
    if (bad)
        return RC_ERR(&pl->err, RC_ERR_IO, "writing %s failed: %s", path, strerror(errno));
    return RC_OK;
}

int rc_plot_render(rc_plot *pl)
{
    char *s = rc_plot_script(pl);
    if (!s)
        return pl->err.status;
    /* a stale image must not pass for a new one */
    if (unlink(pl->output) && errno != ENOENT) {
        free(s);
        return RC_ERR(&pl->err, RC_ERR_IO, "cannot replace %s: %s", pl->output, strerror(errno));
    }
    int st = rc_gnuplot_run(pl->gnuplot, s, &pl->err);
    free(s);
    if (st)
        return st;
    struct stat sb;
    if (stat(pl->output, &sb) || sb.st_size == 0)
        return RC_ERR(&pl->err, RC_ERR_IO, "gnuplot wrote no image to %s", pl->output);
    return RC_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Running gnuplot
 * ------------------------------------------------------------------------------------------- */
/* The most useful line of gnuplot's output: the one naming the script line, else the last. */
static void gnuplot_message(char *out, size_t len, const char *text, const char *script_path)
{
    const char *best = NULL, *last = NULL;
    size_t best_n = 0, last_n = 0;
    for (const char *p = text; *p;) {
        size_t n = strcspn(p, "\n");
        const char *q = p;
        while (q < p + n && isspace((unsigned char)*q))
            q++;
        if (q < p + n && strncmp(q, "^", 1)) {
            last = p;
            last_n = n;
            if (strstr(p, " line ") && strstr(p, " line ") < p + n && memchr(p, ':', n)) {
                best = p;
                best_n = n;
            }
        }
        p += n;
        if (*p)
            p++;
    }
    if (!best) {
        best = last;
        best_n = last_n;
    }
    if (!best) {
        snprintf(out, len, "no message");
        return;
    }
    /* the temporary file's name means nothing to the reader: call it "script" */
    char line[1024];
    snprintf(line, sizeof line, "%.*s", (int)(best_n < sizeof line ? best_n : sizeof line - 1),
             best);
    char *hit = strstr(line, script_path);
    if (hit) {
        char tmp[1024];
        size_t pre = (size_t)(hit - line);
        const char *after = hit + strlen(script_path);
        if (pre > 0 && line[pre - 1] == '"' && *after == '"') {
            pre--;
            after++;
        }
        snprintf(tmp, sizeof tmp, "%.*sscript%s", (int)pre, line, after);
        snprintf(line, sizeof line, "%s", tmp);
    }
    snprintf(out, len, "%s", line);
}

int rc_gnuplot_run(const char *program, const char *script, rc_error *err)
{
    if (!program || !*program)
        program = "gnuplot";
    const char *tmpdir = getenv("TMPDIR");
    char path[4096];
    snprintf(path, sizeof path, "%s/ridecont-plot-XXXXXX", tmpdir && *tmpdir ? tmpdir : "/tmp");
    int fd = mkstemp(path);
    if (fd < 0)
        return RC_ERR(err, RC_ERR_IO, "cannot create a temporary script in %s: %s",
                      tmpdir && *tmpdir ? tmpdir : "/tmp", strerror(errno));
    size_t n = strlen(script), done = 0;
    while (done < n) {
        ssize_t w = write(fd, script + done, n - done);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0) {
            close(fd);
            unlink(path);
            return RC_ERR(err, RC_ERR_IO, "cannot write the temporary script %s", path);
        }
        done += (size_t)w;
    }
    close(fd);

    int pipefd[2];
    if (pipe(pipefd)) {
        unlink(path);
        return RC_ERR(err, RC_ERR_IO, "pipe: %s", strerror(errno));
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, pipefd[1], 1);
    posix_spawn_file_actions_adddup2(&fa, pipefd[1], 2);
    posix_spawn_file_actions_addclose(&fa, pipefd[0]);
    posix_spawn_file_actions_addclose(&fa, pipefd[1]);
    char *argv[3] = {(char *)program, path, NULL};
    pid_t pid;
    int sp = posix_spawnp(&pid, program, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    close(pipefd[1]);
    if (sp) {
        close(pipefd[0]);
        unlink(path);
        if (sp == ENOENT)
            return RC_ERR(err, RC_ERR_IO,
                          "%s: not found; plotting needs gnuplot (Debian: apt-get install "
                          "gnuplot-nox)",
                          program);
        return RC_ERR(err, RC_ERR_IO, "cannot run %s: %s", program, strerror(sp));
    }
    /* everything gnuplot says, up to 64 KiB (the rest is read and dropped) */
    size_t cap = 65536, len = 0;
    char *text = malloc(cap + 1), chunk[4096];
    for (;;) {
        ssize_t r = read(pipefd[0], chunk, sizeof chunk);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            break;
        size_t take = text && len < cap ? ((size_t)r < cap - len ? (size_t)r : cap - len) : 0;
        if (take)
            memcpy(text + len, chunk, take);
        len += take;
    }
    close(pipefd[0]);
    if (text)
        text[len] = '\0';
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    int st = RC_OK;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        char msg[1024];
        gnuplot_message(msg, sizeof msg, text ? text : "", path);
        if (WIFEXITED(status) && WEXITSTATUS(status) == 127 && (!text || !len))
            st = RC_ERR(err, RC_ERR_IO, "%s: not found; plotting needs gnuplot", program);
        else if (WIFEXITED(status))
            st = RC_ERR(err, RC_ERR_IO, "gnuplot failed (exit %d): %s", WEXITSTATUS(status), msg);
        else
            st = RC_ERR(err, RC_ERR_IO, "gnuplot was killed by signal %d",
                        WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    }
    free(text);
    unlink(path);
    return st;
}
