/* io — AUTO-07p's b., s. and d. file formats: writing a ridecont run in them, and reading a
 * solution from an AUTO-07p s-file for a restart. The layout (fixed columns, header integers,
 * line counts) is AUTO-07p's; doc/files.md describes it and the mapping of ridecont's points,
 * types and parameters. */
#include "io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* PAR(11) holds the period in AUTO-07p; ridecont's parameters fill the other slots in order. */
#define AUTO_PERIOD_SLOT 11
#define AUTO_NPAR_MIN 36

static int par_slot(int i) { return i + 1 < AUTO_PERIOD_SLOT ? i + 1 : i + 2; }

static int nparx(int npar)
{
    int last = npar ? par_slot(npar - 1) : 0;
    return last > AUTO_NPAR_MIN ? last : AUTO_NPAR_MIN;
}

/* AUTO-07p's 19-character real: %19.10E with a three-digit exponent. */
static void put19(FILE *f, double x)
{
    char m[40];
    snprintf(m, sizeof m, "%.10E", x);
    char *e = strchr(m, 'E');
    int ex = atoi(e + 1);
    *e = '\0';
    fprintf(f, "%14s%c%c%03d", m, 'E', ex < 0 ? '-' : '+', ex < 0 ? -ex : ex);
}

/* AUTO-07p's type numbers (ITP mod 10): algebraic (equilibrium) or ODE (periodic) codes. */
static int auto_type(int type, int periodic)
{
    switch (type) {
    case RC_PT_EP:
        return 9;
    case RC_PT_MX:
        return -9;
    case RC_PT_UZ:
        return -4;
    case RC_PT_HB:
        return 3;
    case RC_PT_LP:
        return periodic ? 5 : 2;
    case RC_PT_BP:
        return periodic ? 6 : 1;
    case RC_PT_PD:
        return 7;
    case RC_PT_TR:
        return 8;
    case RC_PT_BT:
        return -1;
    case RC_PT_CP:
        return -2;
    case RC_PT_ZH:
        return -3;
    case RC_PT_GH:
        return -32;
    default:
        return 0; /* HH has no AUTO-07p code */
    }
}

static int rc_type(int ty)
{
    if (ty == -32)
        return RC_PT_GH;
    switch (ty < 0 ? -((-ty) % 10) : ty % 10) {
    case -1:
        return RC_PT_BT;
    case -2:
        return RC_PT_CP;
    case -3:
        return RC_PT_ZH;
    case 9:
        return RC_PT_EP;
    case -9:
        return RC_PT_MX;
    case -4:
        return RC_PT_UZ;
    case 3:
        return RC_PT_HB;
    case 2:
    case 5:
        return RC_PT_LP;
    case 1:
    case 6:
        return RC_PT_BP;
    case 7:
        return RC_PT_PD;
    case 8:
        return RC_PT_TR;
    default:
        return RC_PT_NONE;
    }
}

typedef struct cols {
    int br, pt, ty, lab, stab, period, l2;
} cols;

/* The columns of branch b (the branches of a file may differ: equilibria, then orbits). */
static cols find_cols(const rc_table *t, int b)
{
    cols c = {rc_table_branch_column(t, b, "BR"),   rc_table_branch_column(t, b, "PT"),
              rc_table_branch_column(t, b, "TY"),   rc_table_branch_column(t, b, "LAB"),
              rc_table_branch_column(t, b, "STAB"), rc_table_branch_column(t, b, "PERIOD"),
              rc_table_branch_column(t, b, "L2")};
    return c;
}

/* The branch holding row r. */
static int row_branch(const rc_table *t, int r)
{
    int b = 0;
    while (b + 1 < t->nbranch && t->branch_start[b + 1] <= r)
        b++;
    return b;
}

/* Branch b's column names. */
static char *const *branch_names(const rc_table *t, int b)
{
    return t->branch_names ? t->branch_names[b] : t->names;
}

static double cell(const rc_table *t, int row, int col) { return t->v[(size_t)row * t->ncol + col]; }

/* the exported columns: everything after LAB but STAB (which goes into the sign of PT) */
static int exported(const cols *c, int i) { return i > c->lab && i != c->stab; }

static void b_header(FILE *f, const rc_table *t, int b, const cols *c, int icp)
{
    int r0 = t->branch_start[b], r1 = t->branch_start[b + 1], nc = rc_table_branch_ncol(t, b);
    char *const *names = branch_names(t, b);
    double lo = INFINITY, hi = -INFINITY, l2lo = INFINITY, l2hi = -INFINITY;
    for (int r = r0; r < r1; r++) {
        lo = fmin(lo, cell(t, r, c->lab + 1));
        hi = fmax(hi, cell(t, r, c->lab + 1));
        if (c->l2 >= 0) {
            l2lo = fmin(l2lo, cell(t, r, c->l2));
            l2hi = fmax(l2hi, cell(t, r, c->l2));
        }
    }
    fprintf(f, "   0  ");
    put19(f, lo);
    put19(f, hi);
    put19(f, c->l2 >= 0 ? l2lo : 0);
    put19(f, c->l2 >= 0 ? l2hi : 0);
    fprintf(f, "\n   0   User-specified parameter:  %d\n", icp);
    fprintf(f, "   0   Active continuation parameter:  %d\n", icp);
    fprintf(f, "   0    PT  TY  LAB ");
    for (int i = 0; i < nc; i++)
        if (exported(c, i))
            fprintf(f, "%-19.18s", i == c->l2 ? "L2-NORM" : names[i]);
    fprintf(f, "\n");
}

static void b_rows(FILE *f, const rc_table *t, int b, const cols *c)
{
    int r0 = t->branch_start[b], r1 = t->branch_start[b + 1], nc = rc_table_branch_ncol(t, b);
    int periodic = c->period >= 0;
    for (int r = r0; r < r1; r++) {
        int pt = ((int)cell(t, r, c->pt) - 1) % 9999 + 1;
        int stable = c->stab >= 0 && cell(t, r, c->stab) > 0.5;
        int lab = (int)cell(t, r, c->lab);
        int ty = lab > 0 ? auto_type((int)cell(t, r, c->ty), periodic) : 0;
        fprintf(f, "%4d%6d%4d%5d", (int)cell(t, r, c->br), stable ? -pt : pt, ty, lab);
        for (int i = 0; i < nc; i++)
            if (exported(c, i))
                put19(f, cell(t, r, i));
        fprintf(f, "\n");
    }
}

/* The row of the b-table holding label lab, or -1. */
static int label_row(const rc_table *t, const cols *c, int lab)
{
    for (int r = 0; r < t->nrow; r++)
        if ((int)cell(t, r, c->lab) == lab)
            return r;
    return -1;
}

/* Values in lines of at most `per` after a 4-blank indent; returns the lines written. */
static int put_values(FILE *f, const double *v, int n, int per)
{
    int lines = 0;
    for (int i = 0; i < n; i++) {
        if (i % per == 0)
            fprintf(f, "    ");
        put19(f, v[i]);
        if (i % per == per - 1 || i == n - 1) {
            fprintf(f, "\n");
            lines++;
        }
    }
    return lines;
}

/* The free parameters of a labelled solution: those its tangent moves (ICP, 1-based slots),
 * and PAR(11) for an autonomous orbit, whose period is free. */
static int free_pars(const rc_sol *sol, const rc_sol *tan, int *icp, double *rldot)
{
    int nf = 0;
    for (int i = 0; tan && i < tan->npar; i++)
        if (tan->par[i] != 0) {
            icp[nf] = par_slot(i);
            rldot[nf++] = tan->par[i];
        }
    if (tan && sol->kind == RC_PROBLEM_AUTONOMOUS) {
        icp[nf] = AUTO_PERIOD_SLOT;
        rldot[nf++] = tan->period;
    }
    return nf;
}

static int s_block(FILE *f, const rc_sol *sol, const rc_sol *tan, int br, int pt, int ty, int lab)
{
    int n = sol->n, ntpl = rc_sol_rows(sol), npx = nparx(sol->npar);
    int *icp = rc_calloc((size_t)sol->npar + 2, sizeof(int));
    double *rl = rc_calloc((size_t)sol->npar + 2, sizeof(double));
    double *par = rc_calloc((size_t)npx, sizeof(double));
    double *row = rc_calloc((size_t)n + 1, sizeof(double));
    if (!icp || !rl || !par || !row) {
        free(icp), free(rl), free(par), free(row);
        return RC_ERR_NOMEM;
    }
    int dir = tan && tan->n == n && rc_sol_rows(tan) == ntpl && sol->ntst > 0;
    int nf = dir ? free_pars(sol, tan, icp, rl) : 0;
    dir = dir && nf > 0;
    int nrowpr = (n / 7 + 1) * ntpl + (npx + 6) / 7;
    if (dir)
        nrowpr += (nf + 19) / 20 + (nf + 6) / 7 + (n + 6) / 7 * ntpl;
    int ips = sol->kind == RC_PROBLEM_EQUILIBRIUM ? 1 : 2;
    fprintf(f, "%6d%6d%6d%6d%6d%6d%8d%6d%8d%5d%5d%5d%5d%5d%5d%5d\n", br, pt, ty, lab,
            dir ? nf : 1, 1, ntpl, n + 1, nrowpr, sol->ntst, sol->ncol, npx, 0, n, ips, 0);
    for (int r = 0; r < ntpl; r++) {
        row[0] = rc_sol_tau(sol, r);
        memcpy(row + 1, sol->u + (size_t)r * n, (size_t)n * sizeof(double));
        /* the time and the first six states on the first line, then seven a line */
        put_values(f, row, 7 < n + 1 ? 7 : n + 1, 7);
        if (n + 1 > 7)
            put_values(f, row + 7, n - 6, 7);
    }
    if (dir) {
        for (int i = 0; i < nf; i++)
            fprintf(f, "%5d%s", icp[i], i % 20 == 19 || i == nf - 1 ? "\n" : "");
        put_values(f, rl, nf, 7);
        for (int r = 0; r < ntpl; r++)
            put_values(f, tan->u + (size_t)r * n, n, 7);
    }
    for (int i = 0; i < sol->npar; i++)
        par[par_slot(i) - 1] = sol->par[i];
    par[AUTO_PERIOD_SLOT - 1] = sol->period;
    put_values(f, par, npx, 7);
    free(icp), free(rl), free(par), free(row);
    return RC_OK;
}

static int write_b(const char *path, const rc_table *t, int icp, rc_error *err)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return RC_ERR(err, RC_ERR_IO, "%s: cannot write", path);
    for (int b = 0; b < t->nbranch; b++) {
        cols c = find_cols(t, b);
        b_header(f, t, b, &c, icp);
        b_rows(f, t, b, &c);
    }
    return fclose(f) ? RC_ERR(err, RC_ERR_IO, "%s: write error", path) : RC_OK;
}

static int write_s(const char *path, const char *spath, const rc_table *t, const cols *c,
                   int *icp, rc_error *err)
{
    /* the labels: rc_io_list_labels returns at most max, so grow until it returns fewer */
    int nl = 0, cap = 64, *labels = NULL, *types = NULL;
    for (;;) {
        free(labels);
        free(types);
        labels = rc_calloc((size_t)cap, sizeof(int));
        types = rc_calloc((size_t)cap, sizeof(int));
        nl = labels && types ? rc_io_list_labels(spath, labels, types, cap, err) : -1;
        if (nl < cap)
            break;
        cap *= 2;
    }
    FILE *f = nl >= 0 ? fopen(path, "w") : NULL;
    int st = nl < 0 ? (err->status ? err->status : RC_ERR(err, RC_ERR_NOMEM, "out of memory"))
             : f   ? RC_OK
                   : RC_ERR(err, RC_ERR_IO, "%s: cannot write", path);
    for (int k = 0; !st && k < nl; k++) {
        rc_sol *sol = NULL, *tan = NULL;
        int type = 0, br = 0, row = label_row(t, c, labels[k]);
        st = rc_io_read_solution(spath, labels[k], &sol, &tan, &type, &br, NULL, err);
        if (!st && row < 0)
            st = RC_ERR(err, RC_ERR_CONFIG, "%s: label %d is not in the branch file", spath,
                        labels[k]);
        if (!st) {
            int pt = ((int)cell(t, row, c->pt) - 1) % 9999 + 1;
            st = s_block(f, sol, tan, br, pt, auto_type(type, sol->kind != RC_PROBLEM_EQUILIBRIUM),
                         labels[k]);
            if (st == RC_ERR_NOMEM)
                st = RC_ERR(err, RC_ERR_NOMEM, "%s: out of memory writing label %d", path,
                            labels[k]);
            for (int i = 0; !*icp && tan && i < tan->npar; i++)
                if (tan->par[i] != 0)
                    *icp = par_slot(i);
        }
        rc_sol_free(sol);
        rc_sol_free(tan);
    }
    if (f && fclose(f) && !st)
        st = RC_ERR(err, RC_ERR_IO, "%s: write error", path);
    free(labels);
    free(types);
    return st;
}

/* d-file: one block per point, AUTO-07p's separator line between them. */
static int write_d(const char *path, const rc_table *d, rc_error *err)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return RC_ERR(err, RC_ERR_IO, "%s: cannot write", path);
    cols c = find_cols(d, 0); /* BR PT TY LAB ITERS: the first columns of every branch */
    int iters = rc_table_column(d, "ITERS");
    for (int r = 0; r < d->nrow; r++) {
        int b = row_branch(d, r), nc = rc_table_branch_ncol(d, b);
        char *const *names = branch_names(d, b);
        int ty = (int)cell(d, r, c.ty);
        fprintf(f, "  BR    PT  TY  LAB  ITERS\n%4d%6d  %2s%5d%7d\n", (int)cell(d, r, c.br),
                (int)cell(d, r, c.pt), ty > RC_PT_NONE ? rc_point_type_str(ty) : "0",
                (int)cell(d, r, c.lab), iters >= 0 ? (int)cell(d, r, iters) : 0);
        for (int i = 0, k = 1; i + 1 < nc; i++) {
            const char *nm = names[i];
            int mult = !strncmp(nm, "re(mu", 5), eig = !strncmp(nm, "re(lambda", 9);
            if (!mult && !eig)
                continue;
            double re = cell(d, r, i), im = cell(d, r, i + 1);
            fprintf(f, " %s %3d ", mult ? "Multiplier" : "Eigenvalue", k++);
            put19(f, re);
            put19(f, im);
            if (mult) {
                fprintf(f, "  Abs. Val.");
                put19(f, hypot(re, im));
            }
            fprintf(f, "\n");
        }
        fprintf(f, "===============================================\n");
    }
    return fclose(f) ? RC_ERR(err, RC_ERR_IO, "%s: write error", path) : RC_OK;
}

/* DIR/b.NAME -> DIR/X.NAME */
static void sibling(const char *bpath, char which, char *out, size_t len)
{
    const char *slash = strrchr(bpath, '/');
    size_t d = slash ? (size_t)(slash - bpath + 1) : 0;
    snprintf(out, len, "%.*s%c%s", (int)d, bpath, which, bpath + d + 1);
}

int rc_auto_export(const char *bpath, const char *outdir, const char *name, int force,
                   rc_error *err)
{
    const char *base = strrchr(bpath, '/') ? strrchr(bpath, '/') + 1 : bpath;
    if (strncmp(base, "b.", 2) || !base[2])
        return RC_ERR(err, RC_ERR_ARG, "%s: not a branch file name (DIR/b.NAME)", bpath);
    char spath[4200], dpath[4200], out[3][4400];
    sibling(bpath, 's', spath, sizeof spath);
    sibling(bpath, 'd', dpath, sizeof dpath);
    const char *nm = name ? name : base + 2;
    struct stat st;
    for (int i = 0; i < 3; i++) {
        snprintf(out[i], sizeof out[i], "%s/%c.%s", outdir, "bsd"[i], nm);
        if (!force && !stat(out[i], &st))
            return RC_ERR(err, RC_ERR_ARG, "%s " RC_EXISTS_NOT_REPLACED, out[i]);
    }
    if (!strcmp(out[0], bpath))
        return RC_ERR(err, RC_ERR_ARG, "%s: the export would replace its own input", bpath);
    if (rc_mkdirs(outdir))
        return RC_ERR(err, RC_ERR_IO, "cannot create the directory %s", outdir);
    rc_table *t = rc_table_read(bpath, err);
    if (!t)
        return err->status;
    cols c = find_cols(t, 0); /* BR PT TY LAB: the first columns of every branch */
    int icp = 0, s = c.br < 0 || c.pt < 0 || c.ty < 0 || c.lab < 0 || t->nrow == 0
                         ? RC_ERR(err, RC_ERR_CONFIG, "%s: no BR, PT, TY, LAB columns or no rows",
                                  bpath)
                         : RC_OK;
    if (!s && !stat(spath, &st))
        s = write_s(out[1], spath, t, &c, &icp, err);
    if (!s)
        s = write_b(out[0], t, icp ? icp : 1, err);
    rc_table *d = !s && !stat(dpath, &st) ? rc_table_read(dpath, err) : NULL;
    if (!s && !stat(dpath, &st))
        s = d ? write_d(out[2], d, err) : err->status;
    rc_table_free(d);
    rc_table_free(t);
    return s;
}

/* ---- reading an AUTO-07p s-file -------------------------------------------------------- */

typedef struct auto_head {
    int br, pt, ty, lab, nfpr, isw, ntpl, nar, nrowpr, ntst, ncol, npar, ips;
    long extra; /* values of the direction (ICP, RLDOT, UDOT) between the rows and PAR */
} auto_head;

/* The header line of a block: 12 or 16 integers. Returns 1 when it is one. */
static int parse_head(const char *line, auto_head *h)
{
    int v[16], k = 0;
    const char *p = line;
    char *end;
    while (k < 16) {
        long x = strtol(p, &end, 10);
        if (end == p)
            break;
        if (x < -1000000000L || x > 1000000000L) /* no header value is that large */
            return 0;
        v[k++] = (int)x;
        p = end;
    }
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
        p++;
    if (*p || (k != 12 && k != 16))
        return 0;
    *h = (auto_head){v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11],
                     k == 16 ? v[14] : 0, 0};
    return 1;
}

int rc_auto_is_sfile(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[512];
    auto_head h;
    int is = f && fgets(line, sizeof line, f) && parse_head(line, &h);
    if (f)
        fclose(f);
    return is;
}

/* Reads `count` reals (Fortran D exponents accepted) from the lines that follow. */
static int read_reals(FILE *f, double *v, long count, const char *path, int *lineno, rc_error *err)
{
    char line[4096];
    long k = 0;
    while (k < count && fgets(line, sizeof line, f)) {
        ++*lineno;
        for (char *q = line; *q; q++)
            if (*q == 'D' || *q == 'd')
                *q = 'E';
        char *p = line, *end;
        for (;;) {
            double x = strtod(p, &end);
            if (end == p)
                break;
            if (k < count)
                v[k] = x;
            k++;
            p = end;
        }
        while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')
            p++;
        if (*p)
            return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: not a number: '%.20s'", path, *lineno, p);
    }
    if (k < count)
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: the block ends early (%ld of %ld values)",
                      path, *lineno, k, count);
    return RC_OK;
}

static int skip_lines(FILE *f, int n, int *lineno)
{
    char line[4096];
    for (int i = 0; i < n; i++) {
        if (!fgets(line, sizeof line, f))
            return -1;
        ++*lineno;
        while (!strchr(line, '\n') && fgets(line, sizeof line, f))
            ;
    }
    return 0;
}

/* The block's values into a solution of sys: rows (t, u), PAR slots, period PAR(11). */
static int block_to_sol(const auto_head *h, const double *v, const rc_system *sys, rc_sol **out,
                        const char *path, int lineno, rc_error *err)
{
    int n = h->nar - 1, npar = rc_system_npar(sys), eq = h->ips == 1 || h->ntst == 0;
    int kind = eq ? RC_PROBLEM_EQUILIBRIUM
                  : rc_system_is_forced(sys) ? RC_PROBLEM_FORCED : RC_PROBLEM_AUTONOMOUS;
    if (n != rc_system_dim(sys))
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: label %d has %d states; the system has %d",
                      path, lineno, h->lab, n, rc_system_dim(sys));
    if (!eq && h->ntpl != h->ntst * h->ncol + 1)
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: NTPL %d is not NTST %d x NCOL %d + 1", path,
                      lineno, h->ntpl, h->ntst, h->ncol);
    if (npar && par_slot(npar - 1) > h->npar)
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: %d parameters in the file; the system needs "
                      "PAR(1..%d)", path, lineno, h->npar, par_slot(npar - 1));
    rc_sol *s = rc_sol_create(kind, n, npar, h->ntst, h->ncol);
    if (!s)
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: NTST %d, NCOL %d not usable", path, lineno,
                      h->ntst, h->ncol);
    const double *par = v + (size_t)h->nar * h->ntpl + (size_t)h->extra;
    for (int i = 0; i < npar; i++)
        s->par[i] = par[par_slot(i) - 1];
    s->period = eq ? 0 : par[AUTO_PERIOD_SLOT - 1];
    for (int j = 0; !eq && j <= h->ntst; j++)
        s->mesh[j] = v[(size_t)j * h->ncol * h->nar];
    for (int r = 0; r < rc_sol_rows(s); r++)
        memcpy(s->u + (size_t)r * n, v + (size_t)r * h->nar + 1, (size_t)n * sizeof(double));
    double tf = 0;
    rc_error e2;
    rc_error_clear(&e2);
    s->mult = 1;
    if (kind == RC_PROBLEM_FORCED && !rc_system_eval_period(sys, s->par, &tf, &e2) && tf > 0)
        s->mult = (int)lround(s->period / tf);
    if (kind == RC_PROBLEM_FORCED && (s->mult < 1 || fabs(s->period - s->mult * tf) > 1e-6 * s->period)) {
        rc_sol_free(s);
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: label %d: the period PAR(11) = %g is no "
                      "multiple of the forcing period %g", path, lineno, h->lab,
                      par[AUTO_PERIOD_SLOT - 1], tf);
    }
    /* a forced orbit's period is the forcing's: PAR(11) has only the file's ten digits */
    if (kind == RC_PROBLEM_FORCED)
        s->period = s->mult * tf;
    if (!rc_all_finite(s->u, (size_t)rc_sol_rows(s) * n) || !rc_all_finite(s->par, (size_t)npar)) {
        rc_sol_free(s);
        return RC_ERR(err, RC_ERR_NAN, "%s:%d: label %d holds a non-finite value", path, lineno,
                      h->lab);
    }
    *out = s;
    return RC_OK;
}

/* The direction stored with a block (ICP, RLDOT, UDOT after the rows) as a tangent of sol. */
static rc_sol *block_tangent(const auto_head *h, const double *v, const rc_sol *sol)
{
    rc_sol *t = rc_sol_create(sol->kind, sol->n, sol->npar, sol->ntst, sol->ncol);
    if (!t)
        return NULL;
    const double *icp = v + (size_t)h->nar * h->ntpl, *rl = icp + h->nfpr, *ud = rl + h->nfpr;
    memcpy(t->mesh, sol->mesh, (size_t)(sol->ntst + 1) * sizeof(double));
    t->mult = sol->mult;
    for (int k = 0; k < h->nfpr; k++) {
        int slot = (int)icp[k];
        for (int i = 0; i < sol->npar; i++)
            if (par_slot(i) == slot)
                t->par[i] = rl[k];
        if (slot == AUTO_PERIOD_SLOT && sol->kind == RC_PROBLEM_AUTONOMOUS)
            t->period = rl[k];
    }
    memcpy(t->u, ud, (size_t)rc_sol_rows(sol) * sol->n * sizeof(double));
    return t;
}

int rc_auto_read_solution(const char *path, int label, const rc_system *sys, rc_sol **sol,
                          rc_sol **tangent, int *type, rc_error *err)
{
    if (tangent)
        *tangent = NULL;
    FILE *f = fopen(path, "r");
    if (!f)
        return RC_ERR(err, RC_ERR_IO, "%s: cannot open", path);
    char line[4096];
    int lineno = 0, st = RC_ERR_NOTFOUND;
    auto_head h;
    while (st == RC_ERR_NOTFOUND && fgets(line, sizeof line, f)) {
        lineno++;
        if (!parse_head(line, &h) || h.nar < 2 || h.ntpl < 1 || h.nrowpr < 1 || h.npar < 1 ||
            h.nfpr < 0 || h.nfpr > h.npar + 1) {
            st = RC_ERR(err, RC_ERR_CONFIG, "%s:%d: not an AUTO-07p solution header", path,
                        lineno);
            break;
        }
        if (h.lab != label) {
            if (skip_lines(f, h.nrowpr, &lineno))
                st = RC_ERR(err, RC_ERR_CONFIG, "%s:%d: the file ends inside label %d", path,
                            lineno, h.lab);
            continue;
        }
        int n = h.nar - 1;
        long small = (long)(n / 7 + 1) * h.ntpl + (h.npar + 6) / 7;
        h.extra = h.ntst && h.nrowpr > small ? 2L * h.nfpr + (long)n * h.ntpl : 0;
        long total = (long)h.nar * h.ntpl + h.extra + h.npar;
        double *v = rc_calloc((size_t)total, sizeof(double));
        st = v ? read_reals(f, v, total, path, &lineno, err)
               : RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        if (!st)
            st = block_to_sol(&h, v, sys, sol, path, lineno, err);
        if (!st && type)
            *type = rc_type(h.ty);
        if (!st && tangent && h.extra && !(*tangent = block_tangent(&h, v, *sol)))
            st = RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        free(v);
    }
    fclose(f);
    if (st == RC_ERR_NOTFOUND)
        RC_ERR(err, RC_ERR_NOTFOUND, "%s: no label %d", path, label);
    return st;
}
