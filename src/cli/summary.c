/* cli — `ridecont summary`: what a branch file says, in a few lines. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

enum { FMT_TEXT, FMT_CSV, FMT_JSON };

/* one branch as it is summarized: its header, the x and y columns (by its own names) */
typedef struct sbranch {
    const rc_table *t;
    int b, r0, r1, xc, fold_curve;
    int cycle_locus; /* a PD, TR or Hopf locus or a fold curve of equilibria (its cusps are CP
                        points): its LPs are turning points in the parameter */
    int ctheta;      /* a TR locus: the column of its angle theta, else -1 */
    int nend;        /* a PD locus: its ends named in the d-file (point, note) */
    int end_pt[4];
    char end_note[4][160];
    char **names, **units;
    const char *model;
    int *ys, nys;
} sbranch;

static int is_accel_wrms(const sbranch *s, int c)
{
    return !strncmp(s->names[c], "wrms(", 5) && !strcmp(s->units[c], "m/s^2");
}

static double val(const sbranch *s, int r, int c)
{
    return s->t->v[(size_t)r * s->t->ncol + c];
}

/* column index by name (case-insensitive) in branch s's own header, or -1 */
static int bcolumn(const sbranch *s, const char *name)
{
    for (int c = 0; c < rc_table_branch_ncol(s->t, s->b); c++)
        if (!rc_strcasecmp(s->names[c], name))
            return c;
    return -1;
}

/* The notes "the PD locus ends" (LP, TR loci of orbits as well) of branch s->b in the d-file
 * beside the b-file path (d.NAME for b.NAME; none when there is no such file). */
static void locus_end_notes(sbranch *s, const char *path)
{
    char dpath[4200];
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    if (strncmp(base, "b.", 2) || strlen(path) >= sizeof dpath)
        return;
    snprintf(dpath, sizeof dpath, "%s", path);
    dpath[base - path] = 'd';
    FILE *f = fopen(dpath, "r");
    if (!f)
        return;
    char line[1024];
    int b = -1, pt;
    while (fgets(line, sizeof line, f) && s->nend < 4) {
        if (!strncmp(line, "# ridecont ", 11))
            b++; /* each branch's header */
        char note[160];
        if (b == s->b && sscanf(line, "#! point %d EP: %159[^\n]", &pt, note) == 2 &&
            (strstr(note, "the PD locus ends") || strstr(note, "the LP locus ends") ||
             strstr(note, "the TR locus ends"))) {
            s->end_pt[s->nend] = pt;
            snprintf(s->end_note[s->nend++], sizeof s->end_note[0], "%s", note);
        }
    }
    fclose(f);
}

/* What the special point of row r means on this branch: an LP on a fold curve is where two
 * folds meet (a cusp), not a jump; a TR locus ends at theta = 0 or pi, a resonance; the ends
 * of loci of orbits are named in the d-file. */
static const char *meaning(const sbranch *s, int r, int ty)
{
    int cpt = bcolumn(s, "PT");
    for (int i = 0; ty == RC_PT_EP && cpt >= 0 && i < s->nend; i++)
        if ((int)val(s, r, cpt) == s->end_pt[i])
            return s->end_note[i];
    if (ty == RC_PT_EP && s->ctheta >= 0) {
        double th = val(s, r, s->ctheta);
        if (fabs(th) < 1e-6)
            return "1:1 resonance (theta = 0): end of the TR locus";
        if (fabs(th - M_PI) < 1e-6)
            return "1:2 resonance (theta = pi): end of the TR locus";
    }
    switch (ty) {
    case RC_PT_LP:
        return s->cycle_locus ? "turning point of the locus" : s->fold_curve ? "cusp" : "fold (jump)";
    case RC_PT_PD: return "period doubling";
    case RC_PT_TR: return "torus bifurcation";
    case RC_PT_BP: return "branch point";
    case RC_PT_HB: return "Hopf point";
    case RC_PT_MX: return "failure";
    case RC_PT_EP: return "end point";
    case RC_PT_UZ: return "user point";
    case RC_PT_CP: return "cusp (the LP locus goes on)";
    case RC_PT_BT: return "Bogdanov-Takens point";
    case RC_PT_GH: return "generalized Hopf point (l1 = 0)";
    case RC_PT_ZH: return "zero-Hopf point";
    case RC_PT_HH: return "double Hopf point";
    default: return rc_point_type_unlocated(ty) ? "not located (the row is near, not at, the point)" : "";
    }
}

/* Fills s for branch b; 0, or RC_EXIT_INPUT after naming a missing column. */
static int branch_setup(sbranch *s, const char *path, const rc_table *t, int b, const char *xname,
                        const char *const *ynames, int ny, int *ys)
{
    s->t = t;
    s->b = b;
    s->r0 = t->branch_start[b];
    s->r1 = t->branch_start[b + 1] - 1;
    s->names = t->branch_names ? t->branch_names[b] : t->names;
    s->units = t->branch_units ? t->branch_units[b] : t->units;
    s->model = t->branch_models && t->branch_models[b] ? t->branch_models[b] : t->model;
    s->fold_curve = strstr(s->model, ", fold curve") != NULL;
    s->cycle_locus = strstr(s->model, ", PD locus") || strstr(s->model, ", TR locus") ||
                     strstr(s->model, ", Hopf locus") ||
                     (s->fold_curve && bcolumn(s, "PERIOD") < 0);
    s->ctheta = -1;
    s->nend = 0;
    if (strstr(s->model, ", TR locus"))
        s->ctheta = bcolumn(s, bcolumn(s, "TR_theta") >= 0 ? "TR_theta" : "theta");
    /* the d-file names the ends; a TR locus of forced orbits is read from its theta */
    if (strstr(s->model, ", PD locus") || s->fold_curve ||
        (strstr(s->model, ", TR locus") && s->ctheta < 0))
        locus_end_notes(s, path);
    s->ys = ys;
    s->nys = 0;
    int nc = rc_table_branch_ncol(t, b); /* the branches may differ: equilibria, then orbits */
    s->xc = xname ? bcolumn(s, xname) : 4;
    if (s->xc < 0 || s->xc >= nc) {
        rc_cli_error(xname ? "%s: branch %d has no column '%s'"
                           : "%s: branch %d has fewer than 5 columns; give the x column (--x)",
                     path, b + 1, xname);
        return RC_EXIT_INPUT;
    }
    if (ny == 0) {
        /* default: every weighted acceleration, else the first monitor column */
        for (int c = 0; c < nc; c++)
            if (is_accel_wrms(s, c))
                ys[s->nys++] = c;
        int l2 = bcolumn(s, "L2");
        if (!s->nys && l2 >= 0 && l2 + 1 < nc - 2)
            ys[s->nys++] = l2 + 1;
        return 0;
    }
    for (int i = 0; i < ny; i++) {
        if ((ys[s->nys++] = bcolumn(s, ynames[i])) < 0) {
            rc_cli_error("%s: branch %d has no column '%s'", path, b + 1, ynames[i]);
            return RC_EXIT_INPUT;
        }
    }
    return 0;
}

static void text_branch(const char *path, const sbranch *s)
{
    const char *xn = s->names[s->xc], *xu = s->units[s->xc];
    int cty = bcolumn(s, "TY"), clab = bcolumn(s, "LAB"), cpt = bcolumn(s, "PT");
    double xmin = INFINITY, xmax = -INFINITY;
    for (int r = s->r0; r <= s->r1; r++) {
        xmin = fmin(xmin, val(s, r, s->xc));
        xmax = fmax(xmax, val(s, r, s->xc));
    }
    printf("%s: %s, branch %d: %d points, %s from %.6g to %.6g%s%s\n", path, s->model, s->b + 1,
           s->r1 - s->r0 + 1, xn, xmin, xmax, *xu ? " " : "", xu);
    static const int types[] = {RC_PT_LP, RC_PT_PD, RC_PT_TR, RC_PT_BP, RC_PT_HB, RC_PT_MX};
    static const char *const what[] = {"folds (jumps)", "period doublings", "torus bifurcations",
                                       "branch points", "Hopf points", "failures"};
    int nsp = 0;
    for (size_t k = 0; k < sizeof types / sizeof types[0]; k++) {
        int first = 1;
        for (int r = s->r0; r <= s->r1; r++) {
            if ((int)val(s, r, cty) != types[k])
                continue;
            printf(first ? "  %s at %s =" : ",",
                   types[k] == RC_PT_LP && s->cycle_locus  ? "turning points"
                   : types[k] == RC_PT_LP && s->fold_curve ? "cusps"
                                                           : what[k],
                   xn);
            printf(" %.6g", val(s, r, s->xc));
            if (clab >= 0)
                printf(" (label %d)", (int)val(s, r, clab));
            first = 0;
        }
        if (!first)
            printf("%s%s\n", *xu ? " " : "", xu);
    }
    /* special points whose location failed: their rows are not at the point */
    int first = 1;
    for (int r = s->r0; r <= s->r1 && cty >= 0; r++) {
        int ty = (int)val(s, r, cty);
        if (!rc_point_type_unlocated(ty))
            continue;
        printf(first ? "  not located (the row is near, not at, the point): %s at %s = %.6g"
                     : ", %s at %s = %.6g",
               rc_point_type_str(ty), xn, val(s, r, s->xc));
        if (clab >= 0)
            printf(" (label %d)", (int)val(s, r, clab));
        first = 0;
    }
    if (!first)
        printf("%s%s\n", *xu ? " " : "", xu);
    for (int i = 0; i < s->nys; i++) {
        int yc = s->ys[i];
        rc_peak pk[5];
        int np = rc_table_peaks(s->t, s->xc, yc, s->r0, s->r1, 0.05, pk, 5);
        const char *yu = s->units[yc];
        printf("  %s: peaks", s->names[yc]);
        for (int k = 0; k < np; k++)
            printf("%s %.6g%s%s at %s = %.4g%s%s", k ? "," : "", pk[k].y, *yu ? " " : "", yu, xn,
                   pk[k].x, *xu ? " " : "", xu);
        if (!np)
            printf(" none");
        printf("\n");
        if (np && is_accel_wrms(s, yc)) {
            char cls[160];
            printf("    largest %.4g m/s^2 (ISO 2631-1 comfort: %s)\n", pk[0].y,
                   rc_iso2631_comfort(pk[0].y, cls, sizeof cls));
        }
    }
    /* the special points as a table: label, type, point, x and the y columns */
    for (int r = s->r0; r <= s->r1; r++)
        nsp += (int)val(s, r, cty) != RC_PT_NONE;
    if (!nsp)
        return;
    printf("  special points:\n    %5s %-2s %6s %14s", "LAB", "TY", "PT", xn);
    for (int i = 0; i < s->nys; i++)
        printf(" %14s", s->names[s->ys[i]]);
    printf("  meaning\n");
    for (int r = s->r0; r <= s->r1; r++) {
        int ty = (int)val(s, r, cty);
        if (ty == RC_PT_NONE)
            continue;
        printf("    %5d %-2s %6d %14.8g", clab >= 0 ? (int)val(s, r, clab) : 0,
               rc_point_type_str(ty), cpt >= 0 ? (int)val(s, r, cpt) : r - s->r0 + 1,
               val(s, r, s->xc));
        for (int i = 0; i < s->nys; i++)
            printf(" %14.8g", val(s, r, s->ys[i]));
        printf("  %s\n", meaning(s, r, ty));
    }
}

/* a CSV field: quoted when it holds a comma, quote or line break */
static void csv_field(const char *f)
{
    if (!strpbrk(f, ",\"\n\r")) {
        fputs(f, stdout);
        return;
    }
    putchar('"');
    for (; *f; f++) {
        if (*f == '"')
            putchar('"');
        putchar(*f);
    }
    putchar('"');
}

/* one row per special point and y column (one row, y empty, when there is none) */
static void csv_branch(const char *path, const sbranch *s)
{
    int cty = bcolumn(s, "TY"), clab = bcolumn(s, "LAB"), cpt = bcolumn(s, "PT");
    for (int r = s->r0; r <= s->r1; r++) {
        int ty = (int)val(s, r, cty);
        if (ty == RC_PT_NONE)
            continue;
        for (int i = 0; i < (s->nys ? s->nys : 1); i++) {
            csv_field(path);
            printf(",%d,", s->b + 1);
            csv_field(s->model);
            printf(",%d,%d,%s,%s,", clab >= 0 ? (int)val(s, r, clab) : 0,
                   cpt >= 0 ? (int)val(s, r, cpt) : r - s->r0 + 1, rc_point_type_str(ty),
                   meaning(s, r, ty));
            csv_field(s->names[s->xc]);
            printf(",%.10g,", val(s, r, s->xc));
            csv_field(s->units[s->xc]);
            putchar(',');
            if (s->nys) {
                int yc = s->ys[i];
                csv_field(s->names[yc]);
                printf(",%.10g,", val(s, r, yc));
                csv_field(s->units[yc]);
            } else
                printf(",,");
            putchar('\n');
        }
    }
}

static void json_str(const char *f)
{
    putchar('"');
    for (; *f; f++) {
        unsigned char c = (unsigned char)*f;
        if (c == '"' || c == '\\')
            printf("\\%c", c);
        else if (c < 0x20)
            printf("\\u%04x", c);
        else
            putchar(c);
    }
    putchar('"');
}

static void json_branch(const sbranch *s)
{
    int cty = bcolumn(s, "TY"), clab = bcolumn(s, "LAB"), cpt = bcolumn(s, "PT");
    double xmin = INFINITY, xmax = -INFINITY;
    for (int r = s->r0; r <= s->r1; r++) {
        xmin = fmin(xmin, val(s, r, s->xc));
        xmax = fmax(xmax, val(s, r, s->xc));
    }
    printf("    {\"branch\": %d, \"model\": ", s->b + 1);
    json_str(s->model);
    printf(", \"fold_curve\": %s, \"points\": %d, \"x\": ", s->fold_curve ? "true" : "false",
           s->r1 - s->r0 + 1);
    json_str(s->names[s->xc]);
    printf(", \"x_unit\": ");
    json_str(s->units[s->xc]);
    printf(", \"x_min\": %.10g, \"x_max\": %.10g,\n     \"special_points\": [", xmin, xmax);
    int first = 1;
    for (int r = s->r0; r <= s->r1; r++) {
        int ty = (int)val(s, r, cty);
        if (ty == RC_PT_NONE)
            continue;
        printf("%s\n      {\"label\": %d, \"pt\": %d, \"type\": \"%s\", \"meaning\": \"%s\", "
               "\"x\": %.10g, \"y\": {",
               first ? "" : ",", clab >= 0 ? (int)val(s, r, clab) : 0,
               cpt >= 0 ? (int)val(s, r, cpt) : r - s->r0 + 1, rc_point_type_str(ty),
               meaning(s, r, ty), val(s, r, s->xc));
        for (int i = 0; i < s->nys; i++) {
            printf(i ? ", " : "");
            json_str(s->names[s->ys[i]]);
            printf(": %.10g", val(s, r, s->ys[i]));
        }
        printf("}}");
        first = 0;
    }
    printf("],\n     \"peaks\": {");
    for (int i = 0; i < s->nys; i++) {
        rc_peak pk[5];
        int np = rc_table_peaks(s->t, s->xc, s->ys[i], s->r0, s->r1, 0.05, pk, 5);
        printf(i ? ", " : "");
        json_str(s->names[s->ys[i]]);
        printf(": {\"unit\": ");
        json_str(s->units[s->ys[i]]);
        printf(", \"at\": [");
        for (int k = 0; k < np; k++)
            printf("%s{\"y\": %.10g, \"x\": %.10g}", k ? ", " : "", pk[k].y, pk[k].x);
        printf("]}");
    }
    printf("}}");
}

static int summarize(const char *path, const rc_table *t, const char *xname,
                     const char *const *ynames, int ny, int fmt, int first_file)
{
    int *ys = rc_calloc((size_t)(t->ncol > ny ? t->ncol : ny) + 1, sizeof *ys);
    if (!ys) {
        rc_cli_error("out of memory");
        return RC_EXIT_FAIL;
    }
    if (fmt == FMT_JSON) {
        printf("%s  {\"file\": ", first_file ? "" : ",\n");
        json_str(path);
        printf(", \"branches\": [\n");
    }
    int st = 0, nb = 0;
    for (int b = 0; !st && b < t->nbranch; b++) {
        sbranch s;
        if (t->branch_start[b + 1] <= t->branch_start[b])
            continue;
        if ((st = branch_setup(&s, path, t, b, xname, ynames, ny, ys)))
            break;
        if (fmt == FMT_TEXT)
            text_branch(path, &s);
        else if (fmt == FMT_CSV)
            csv_branch(path, &s);
        else {
            printf(nb ? ",\n" : "");
            json_branch(&s);
        }
        nb++;
    }
    if (fmt == FMT_JSON)
        printf("\n  ]}");
    free(ys);
    return st;
}

static int summary_command(int argc, char **argv, const char **files, const char **ynames);

int rc_cli_summary(int argc, char **argv)
{
    /* no more files or --y options than arguments */
    const char **files = rc_calloc((size_t)argc + 1, sizeof *files);
    const char **ynames = rc_calloc((size_t)argc + 1, sizeof *ynames);
    int code = RC_EXIT_FAIL;
    if (files && ynames)
        code = summary_command(argc, argv, files, ynames);
    else
        rc_cli_error("out of memory");
    free(files);
    free(ynames);
    return code;
}

static int summary_command(int argc, char **argv, const char **files, const char **ynames)
{
    const char *xname = NULL;
    int nf = 0, ny = 0, fmt = FMT_TEXT;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--x") && i + 1 < argc)
            xname = argv[++i];
        else if (!strcmp(argv[i], "--y") && i + 1 < argc)
            ynames[ny++] = argv[++i];
        else if (!strcmp(argv[i], "--format") && i + 1 < argc) {
            const char *f = argv[++i];
            if (!strcmp(f, "text"))
                fmt = FMT_TEXT;
            else if (!strcmp(f, "csv"))
                fmt = FMT_CSV;
            else if (!strcmp(f, "json"))
                fmt = FMT_JSON;
            else {
                rc_cli_error("summary: --format '%s': text, csv or json", f);
                return RC_EXIT_INPUT;
            }
        } else if (argv[i][0] == '-') {
            rc_cli_error("summary: unknown option '%s'", argv[i]);
            return RC_EXIT_INPUT;
        } else
            files[nf++] = argv[i];
    }
    if (!nf) {
        rc_cli_error("summary: no branch file (usage: ridecont summary DIR/b.NAME... [--x COL] "
                     "[--y COL]... [--format text|csv|json])");
        return RC_EXIT_INPUT;
    }
    if (fmt == FMT_CSV)
        printf("file,branch,model,label,pt,type,meaning,x_name,x,x_unit,y_name,y,y_unit\n");
    if (fmt == FMT_JSON)
        printf("[\n");
    for (int f = 0; f < nf; f++) {
        rc_error err;
        rc_table *t = rc_table_read(files[f], &err);
        if (!t) {
            rc_cli_error("%s", err.msg);
            return RC_EXIT_INPUT;
        }
        int st = summarize(files[f], t, xname, ynames, ny, fmt, f == 0);
        rc_table_free(t);
        if (st)
            return st;
    }
    if (fmt == FMT_JSON)
        printf("\n]\n");
    return RC_EXIT_OK;
}
