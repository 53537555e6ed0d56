/* study — a member's result file, the index over the family, the Slurm job array. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../io/io.h"
#include "../model/iso2631.h"
#include "study_impl.h"

#define MAX_FIELDS 512
#define MAX_LINE 65536

/* ---- CSV ---------------------------------------------------------------------------------- */

static void csv_field(FILE *f, const char *v, int last)
{
    if (strpbrk(v, ",\"\n") || (*v && (v[0] == ' ' || v[strlen(v) - 1] == ' '))) {
        fputc('"', f);
        for (const char *c = v; *c; c++) {
            if (*c == '"')
                fputc('"', f);
            fputc(*c == '\n' ? ' ' : *c, f);
        }
        fputc('"', f);
    } else
        fputs(v, f);
    fputc(last ? '\n' : ',', f);
}

/* splits one CSV line in place (quotes removed); returns the field count */
static int csv_split(char *line, char **field, int max)
{
    int n = 0;
    char *w = line, *r = line;
    while (n < max) {
        field[n++] = w;
        if (*r == '"') {
            for (r++; *r && !(*r == '"' && r[1] != '"'); r++) {
                if (*r == '"')
                    r++;
                *w++ = *r;
            }
            if (*r == '"')
                r++;
        }
        while (*r && *r != ',' && *r != '\n')
            *w++ = *r++;
        int more = *r == ',';
        *w++ = '\0';
        if (!more)
            break;
        r++;
    }
    return n;
}

void study_csv_free(study_csv *t)
{
    if (!t)
        return;
    for (int i = 0; i < t->ncol; i++)
        free(t->head[i]);
    for (size_t i = 0; t->cell && i < (size_t)t->nrow * t->ncol; i++)
        free(t->cell[i]);
    free(t->head);
    free(t->cell);
    free(t);
}

int study_csv_col(const study_csv *t, const char *name)
{
    for (int i = 0; i < t->ncol; i++)
        if (!strcmp(t->head[i], name))
            return i;
    return -1;
}

/* appends a row of n fields (copied) */
static int csv_add_row(study_csv *t, char **field, int n)
{
    char **nc = realloc(t->cell, (size_t)(t->nrow + 1) * t->ncol * sizeof *nc);
    if (!nc)
        return -1;
    t->cell = nc;
    char **row = nc + (size_t)t->nrow * t->ncol;
    for (int c = 0; c < t->ncol; c++)
        row[c] = NULL;
    t->nrow++;
    for (int c = 0; c < t->ncol; c++)
        if (!(row[c] = rc_strdup(c < n ? field[c] : "")))
            return -1;
    return 0;
}

study_csv *study_csv_read(const char *path, rc_error *err)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        RC_ERR(err, RC_ERR_IO, "%s: cannot open", path);
        return NULL;
    }
    study_csv *t = rc_calloc(1, sizeof *t);
    char *line = malloc(MAX_LINE), *field[MAX_FIELDS];
    int ok = t && line && fgets(line, MAX_LINE, f);
    if (ok) {
        t->ncol = csv_split(line, field, MAX_FIELDS);
        ok = (t->head = rc_calloc((size_t)t->ncol, sizeof *t->head)) != NULL;
        for (int c = 0; ok && c < t->ncol; c++)
            ok = (t->head[c] = rc_strdup(field[c])) != NULL;
    }
    while (ok && fgets(line, MAX_LINE, f))
        if (line[0] != '\n')
            ok = !csv_add_row(t, field, csv_split(line, field, MAX_FIELDS));
    int bad = ferror(f) || !t || !t->head;
    fclose(f);
    free(line);
    if (!ok || bad) {
        RC_ERR(err, RC_ERR_IO, "%s:1: cannot read a CSV header and rows", path);
        study_csv_free(t);
        return NULL;
    }
    return t;
}

/* ---- a member's result -------------------------------------------------------------------- */

/* one result row being built: names and values */
typedef struct row {
    char *name[MAX_FIELDS], *val[MAX_FIELDS];
    int n;
} row;

static void row_add(row *r, const char *name, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static void row_add(row *r, const char *name, const char *fmt, ...)
{
    if (r->n == MAX_FIELDS)
        return;
    char buf[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    r->name[r->n] = rc_strdup(name);
    r->val[r->n] = rc_strdup(buf);
    r->n++;
}

static void row_free(row *r)
{
    for (int i = 0; i < r->n; i++) {
        free(r->name[i]);
        free(r->val[i]);
    }
}

static int is_accel_wrms(const rc_table *t, int c)
{
    return !strncmp(t->names[c], "wrms(", 5) && !strcmp(t->units[c], "m/s^2");
}

/* special-point counts and the continued parameter at LP, PD and TR points */
static void row_specials(row *r, const rc_table *t)
{
    static const int types[] = {RC_PT_LP, RC_PT_PD, RC_PT_TR, RC_PT_BP, RC_PT_MX};
    int cty = rc_table_column(t, "TY");
    for (size_t k = 0; k < sizeof types / sizeof types[0]; k++) {
        char at[4096] = "";
        size_t len = 0;
        int count = 0, shown = 0;
        for (int i = 0; cty >= 0 && i < t->nrow; i++)
            if ((int)t->v[(size_t)i * t->ncol + cty] == types[k]) {
                count++;
                if (len < sizeof at - 64) {
                    len += (size_t)snprintf(at + len, sizeof at - len, "%s%.6g", len ? ";" : "",
                                            t->v[(size_t)i * t->ncol + 4]);
                    shown++;
                }
            }
        if (shown < count) /* the list is cut: say how much is missing */
            snprintf(at + len, sizeof at - len, ";...(%d more)", count - shown);
        const char *ty = rc_point_type_str(types[k]);
        row_add(r, ty, "%d", count);
        if (types[k] == RC_PT_LP || types[k] == RC_PT_PD || types[k] == RC_PT_TR) {
            char name[16];
            snprintf(name, sizeof name, "%s at", ty);
            row_add(r, name, "%s", at);
        }
    }
}

/* the output columns the index reports: the [family] outputs, else every weighted acceleration,
 * else the first monitor column */
static int pick_outputs(const rc_study *s, const rc_table *t, int *cols, int max, rc_error *err)
{
    int n = 0;
    for (int i = 0; i < s->noutputs && n < max; i++)
        if ((cols[n++] = rc_table_column(t, s->outputs[i])) < 0)
            return RC_ERR(err, RC_ERR_CONFIG, "[family] outputs: the branch has no column '%s'",
                          s->outputs[i]);
    for (int c = 0; !s->noutputs && c < t->ncol && n < max; c++)
        if (is_accel_wrms(t, c))
            cols[n++] = c;
    int l2 = rc_table_column(t, "L2");
    if (!n && l2 >= 0 && l2 + 1 < t->ncol - 2)
        cols[n++] = l2 + 1;
    return n;
}

/* the largest value of each output over the stable points, where it is reached, and the ISO
 * 2631-1 comfort class of the first weighted acceleration */
static int row_outputs(row *r, const rc_study *s, const rc_table *t, rc_error *err)
{
    int cols[64];
    int n = pick_outputs(s, t, cols, 64, err);
    if (n < 0)
        return n;
    int cstab = rc_table_column(t, "STAB");
    const char *comfort = "";
    char cls[160];
    for (int i = 0; i < n; i++) {
        double best = -INFINITY, at = NAN;
        for (int k = 0; k < t->nrow; k++) {
            const double *v = t->v + (size_t)k * t->ncol;
            if ((cstab < 0 || v[cstab] == 1) && v[cols[i]] > best) {
                best = v[cols[i]];
                at = v[4];
            }
        }
        char name[300];
        snprintf(name, sizeof name, "peak %s", t->names[cols[i]]);
        int have = isfinite(best);
        char vbest[64] = "", vat[64] = "";
        if (have) { /* no stable point: empty, never NaN */
            snprintf(vbest, sizeof vbest, "%.8g", best);
            snprintf(vat, sizeof vat, "%.8g", at);
        }
        row_add(r, name, "%s", vbest);
        snprintf(name, sizeof name, "at %s", t->names[cols[i]]);
        row_add(r, name, "%s", vat);
        if (have && !*comfort && is_accel_wrms(t, cols[i]))
            comfort = rc_iso2631_comfort(best, cls, sizeof cls);
    }
    row_add(r, "comfort", "%s", comfort);
    return RC_OK;
}

static int write_row(const row *r, const char *path, rc_error *err)
{
    char tmp[4300];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f)
        return RC_ERR(err, RC_ERR_IO, "%s: cannot write", tmp);
    for (int i = 0; i < r->n; i++)
        csv_field(f, r->name[i], i == r->n - 1);
    for (int i = 0; i < r->n; i++)
        csv_field(f, r->val[i], i == r->n - 1);
    int bad = ferror(f);
    if (fclose(f) || bad || rename(tmp, path))
        return RC_ERR(err, RC_ERR_IO, "%s: cannot write", path);
    return RC_OK;
}

static void row_member(row *r, const rc_study *s, int k)
{
    row_add(r, "member", "m%04d", k + 1);
    for (int j = 0; j < s->nvar; j++)
        row_add(r, s->var[j].name, "%s", rc_study_value(s, k, j));
}

int rc_study_record(const rc_study *s, const char *out, int k, int exit, const char *reason,
                    double seconds, rc_error *err)
{
    char dir[4096], path[4200];
    rc_study_member_dir(s, out, k, dir, sizeof dir);
    row r = {{0}, {0}, 0};
    row_member(&r, s, k);
    snprintf(path, sizeof path, "%s/b.run", dir);
    rc_error terr;
    rc_error_clear(&terr);
    rc_table *t = access(path, F_OK) ? NULL : rc_table_read(path, &terr);
    int st = RC_OK;
    char why[RC_ERRMSG_MAX + 64] = "";
    if (reason)
        snprintf(why, sizeof why, "%s", reason);
    if (exit == 0 && !t)
        snprintf(why, sizeof why, "no branch: %s", terr.msg[0] ? terr.msg : "no b.run");
    int ist = r.n;
    row_add(&r, "status", "%s", exit == 3 && t ? "mx" : exit == 0 && t ? "ok" : "failed");
    row_add(&r, "points", "%d", t ? t->nrow : 0);
    if (t) {
        row_specials(&r, t);
        rc_error oerr;
        rc_error_clear(&oerr);
        if (row_outputs(&r, s, t, &oerr) < 0) {
            free(r.val[ist]);
            r.val[ist] = rc_strdup("failed");
            snprintf(why, sizeof why, "%s", oerr.msg);
        }
    }
    row_add(&r, "reason", "%s", why);
    row_add(&r, "seconds", "%.3f", seconds);
    snprintf(path, sizeof path, "%s/result.csv", dir);
    for (int i = 0; !st && i < r.n; i++)
        if (!r.name[i] || !r.val[i])
            st = RC_ERR(err, RC_ERR_NOMEM, "out of memory");
    if (!st)
        st = write_row(&r, path, err);
    row_free(&r);
    rc_table_free(t);
    return st;
}

int rc_study_member_state(const rc_study *s, const char *out, int k)
{
    char dir[4096], path[4200];
    rc_study_member_dir(s, out, k, dir, sizeof dir);
    snprintf(path, sizeof path, "%s/result.csv", dir);
    rc_error err;
    rc_error_clear(&err);
    study_csv *t = access(path, F_OK) ? NULL : study_csv_read(path, &err);
    int c = t ? study_csv_col(t, "status") : -1;
    int state = c < 0 || t->nrow < 1 ? RC_STUDY_PENDING
                : strcmp(t->cell[c], "failed") ? RC_STUDY_OK
                                                : RC_STUDY_FAILED;
    study_csv_free(t);
    return state;
}

/* ---- the index ---------------------------------------------------------------------------- */

/* adds the columns of a member's header that the index does not have yet, keeping `reason` and
 * `seconds` last */
static int merge_header(study_csv *ix, const study_csv *m)
{
    for (int c = 0; c < m->ncol; c++) {
        if (study_csv_col(ix, m->head[c]) >= 0)
            continue;
        char **nh = realloc(ix->head, (size_t)(ix->ncol + 1) * sizeof *nh);
        if (!nh)
            return -1;
        ix->head = nh;
        int at = ix->ncol;
        while (at > 0 && (!strcmp(nh[at - 1], "reason") || !strcmp(nh[at - 1], "seconds")) &&
               strcmp(m->head[c], "seconds") && strcmp(m->head[c], "reason"))
            at--;
        memmove(nh + at + 1, nh + at, (size_t)(ix->ncol - at) * sizeof *nh);
        if (!(nh[at] = rc_strdup(m->head[c])))
            return -1;
        ix->ncol++;
    }
    return 0;
}

static void write_index_row(FILE *f, const study_csv *ix, const study_csv *m)
{
    for (int c = 0; c < ix->ncol; c++) {
        int mc = m ? study_csv_col(m, ix->head[c]) : -1;
        csv_field(f, mc >= 0 && m->nrow ? m->cell[mc] : "", c == ix->ncol - 1);
    }
}

int rc_study_collect(const rc_study *s, const char *out, int *nok, int *nfailed, int *npending,
                     rc_error *err)
{
    study_csv **m = rc_calloc((size_t)s->n, sizeof *m);
    study_csv ix = {0, 0, NULL, NULL};
    int counts[3] = {0, 0, 0}, st = m ? RC_OK : RC_ERR(err, RC_ERR_NOMEM, "out of memory");
    for (int k = 0; !st && k < s->n; k++) {
        char dir[4096], path[4200];
        rc_study_member_dir(s, out, k, dir, sizeof dir);
        snprintf(path, sizeof path, "%s/result.csv", dir);
        if (!access(path, F_OK) && !(m[k] = study_csv_read(path, err)))
            st = err->status;
        else if (m[k] && merge_header(&ix, m[k]))
            st = RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        counts[rc_study_member_state(s, out, k)]++;
    }
    char path[4200], tmp[4300];
    snprintf(path, sizeof path, "%s/index.csv", out);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = st ? NULL : fopen(tmp, "w");
    if (!st && !f)
        st = RC_ERR(err, RC_ERR_IO, "%s: cannot write", tmp);
    if (f) {
        if (!ix.ncol) { /* nothing finished yet: the member columns alone */
            row r = {{0}, {0}, 0};
            row_member(&r, s, 0);
            for (int i = 0; i < r.n; i++)
                csv_field(f, r.name[i], 0);
            fputs("status\n", f);
            row_free(&r);
        } else
            for (int c = 0; c < ix.ncol; c++)
                csv_field(f, ix.head[c], c == ix.ncol - 1);
        for (int k = 0; k < s->n; k++) {
            if (m[k] && ix.ncol) {
                write_index_row(f, &ix, m[k]);
                continue;
            }
            row r = {{0}, {0}, 0};
            row_member(&r, s, k);
            for (int c = 0; c < (ix.ncol ? ix.ncol : r.n + 1); c++) {
                int last = c == (ix.ncol ? ix.ncol : r.n + 1) - 1;
                const char *h = ix.ncol ? ix.head[c] : c < r.n ? r.name[c] : "status";
                const char *v = !strcmp(h, "status") ? "pending" : "";
                for (int i = 0; i < r.n; i++)
                    if (!strcmp(h, r.name[i]))
                        v = r.val[i];
                csv_field(f, v, last);
            }
            row_free(&r);
        }
        int bad = ferror(f);
        if (fclose(f) || bad || rename(tmp, path))
            st = RC_ERR(err, RC_ERR_IO, "%s: cannot write", path);
    }
    for (int k = 0; m && k < s->n; k++)
        study_csv_free(m[k]);
    free(m);
    for (int c = 0; c < ix.ncol; c++)
        free(ix.head[c]);
    free(ix.head);
    if (nok)
        *nok = counts[RC_STUDY_OK];
    if (nfailed)
        *nfailed = counts[RC_STUDY_FAILED];
    if (npending)
        *npending = counts[RC_STUDY_PENDING];
    return st;
}

/* ---- Slurm -------------------------------------------------------------------------------- */

/* the shell word for s in single quotes */
static void sh_quote(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++)
        if (*s == '\'')
            fputs("'\\''", f);
        else
            fputc(*s, f);
    fputc('\'', f);
}

int rc_study_write_slurm(const rc_study *s, const char *exe, const char *file, const char *out,
                         rc_error *err)
{
    int ntask = 0;
    for (int k = 0; k < s->n; k++)
        ntask += rc_study_member_state(s, out, k) == RC_STUDY_PENDING;
    if (!ntask)
        return 0;
    char path[4200];
    snprintf(path, sizeof path, "%s/family.sbatch", out);
    FILE *f = fopen(path, "w");
    if (!f)
        return RC_ERR(err, RC_ERR_IO, "%s: cannot write", path);
    fprintf(f, "#!/bin/sh\n"
               "# A Slurm job array over the %d pending members of %s (of %d):\n"
               "#   sbatch %s\n"
               "# then build the index with: ridecont family %s --out %s --collect\n",
            ntask, file, s->n, path, file, out);
    fprintf(f, "#SBATCH --job-name=ridecont-family\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n");
    fprintf(f, "#SBATCH --output=%s/slurm-%%A_%%a.log\n#SBATCH --array=", out);
    /* the pending members as ranges "1-4,7,9-12" of their numbers (k + 1) */
    int first = 1;
    for (int k = 0; k < s->n; k++) {
        if (rc_study_member_state(s, out, k) != RC_STUDY_PENDING)
            continue;
        int e = k;
        while (e + 1 < s->n && rc_study_member_state(s, out, e + 1) == RC_STUDY_PENDING)
            e++;
        fprintf(f, e > k ? "%s%d-%d" : "%s%d", first ? "" : ",", k + 1, e + 1);
        first = 0;
        k = e;
    }
    fprintf(f, "\n\n# one thread per member: the array runs members side by side\n"
               "export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1\nexec ");
    sh_quote(f, exe);
    fputs(" family ", f);
    sh_quote(f, file);
    fputs(" --out ", f);
    sh_quote(f, out);
    fputs(" --member \"$SLURM_ARRAY_TASK_ID\"\n", f);
    int bad = ferror(f);
    if (fclose(f) || bad)
        return RC_ERR(err, RC_ERR_IO, "%s: cannot write", path);
    return ntask;
}
