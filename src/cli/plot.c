/* cli — `ridecont plot`: branch files or solutions to PNG/SVG/PDF through gnuplot. The
 * script and the gnuplot call are the library's (rc_plot in io.h); this file only handles
 * arguments, defaults and messages. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define MAX_ITEMS 256

/* "PATH:N" with an existing PATH and a positive N: the label of that file alone, with *path
 * set to a copy of PATH (the caller frees it). Else 0 and *path NULL: the argument is a plain
 * path. -1 when out of memory. */
static int own_label(const char *arg, char **path)
{
    *path = NULL;
    const char *colon = strrchr(arg, ':');
    if (!colon || !colon[1])
        return 0;
    int v;
    if (rc_io_parse_label(colon + 1, &v))
        return 0;
    char *p = malloc((size_t)(colon - arg) + 1);
    if (!p)
        return -1;
    memcpy(p, arg, (size_t)(colon - arg));
    p[colon - arg] = '\0';
    FILE *f = fopen(p, "r");
    if (!f) {
        free(p);
        return 0;
    }
    fclose(f);
    *path = p;
    return v;
}

static void sfile_hint(const char *path)
{
    rc_error e;
    rc_error_clear(&e);
    rc_sfile_index *x = rc_sfile_scan(path, &e);
    if (!x) {
        rc_cli_error("%s", e.msg);
        return;
    }
    char list[512] = "";
    size_t len = 0;
    int i = 0;
    for (; i < x->n && len < sizeof list - 32; i++)
        len += (size_t)snprintf(list + len, sizeof list - len, "%s%d %s", i ? ", " : "",
                                x->labels[i], rc_point_type_str(x->types[i]));
    rc_cli_error("%s is a solution file: give --label N (labels: %s%s)", path,
                 x->n > 0 ? list : "none", i < x->n ? ", ..." : "");
    rc_sfile_index_free(x);
}

/* A whole argument as a finite number; 0, or -1. */
static int parse_num(const char *a, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(a, &end);
    return end == a || *end || errno || !isfinite(*v) ? -1 : 0;
}

/* "LO:HI" for --xrange/--yrange (the library checks LO < HI). */
static int parse_range(const char *opt, const char *a, double *lo, double *hi)
{
    const char *c = strchr(a, ':');
    char left[128];
    if (c && (size_t)(c - a) < sizeof left) {
        snprintf(left, sizeof left, "%.*s", (int)(c - a), a);
        if (!parse_num(left, lo) && !parse_num(c + 1, hi))
            return 0;
    }
    rc_cli_error("%s %s: expected LOW:HIGH, e.g. 0.5:20", opt, a);
    return -1;
}

/* the axis options, kept until the plot exists */
typedef struct axis_opts {
    double xlo, xhi, ylo, yhi, db;
    int xrange, yrange, logx, logy, branch;
    const char *refs[MAX_ITEMS];
    int nref;
} axis_opts;

/* One axis option at argv[*i] (1 when it was one, 0 when not, -1 after an error). */
static int axis_option(int argc, char **argv, int *i, axis_opts *o)
{
    const char *a = argv[*i];
    int more = *i + 1 < argc;
    if (!strcmp(a, "--logx") || !strcmp(a, "--logy")) {
        *(a[5] == 'x' ? &o->logx : &o->logy) = 1;
        return 1;
    }
    if (!more)
        return 0;
    const char *v = argv[*i + 1];
    if (!strcmp(a, "--xrange") || !strcmp(a, "--yrange")) {
        int x = a[2] == 'x';
        if (parse_range(a, v, x ? &o->xlo : &o->ylo, x ? &o->xhi : &o->yhi))
            return -1;
        *(x ? &o->xrange : &o->yrange) = 1;
    } else if (!strcmp(a, "--db")) {
        if (parse_num(v, &o->db) || !(o->db > 0)) {
            rc_cli_error("--db %s: expected the reference value (> 0) in the y unit", v);
            return -1;
        }
    } else if (!strcmp(a, "--branch")) {
        if (rc_io_parse_label(v, &o->branch)) {
            rc_cli_error("--branch %s: expected a branch number (BR: 1, 2, ...)", v);
            return -1;
        }
    } else if (!strcmp(a, "--ref")) {
        if (o->nref == MAX_ITEMS) {
            rc_cli_error("plot: too many --ref options");
            return -1;
        }
        o->refs[o->nref++] = v;
    } else
        return 0;
    ++*i;
    return 1;
}

/* Hands the axis options to the plot; "VALUE[=LABEL]" for each --ref. */
static int apply_axis(rc_plot *pl, const axis_opts *o)
{
    int st = RC_OK;
    if (o->xrange)
        st = rc_plot_set_range(pl, 'x', o->xlo, o->xhi);
    if (!st && o->yrange)
        st = rc_plot_set_range(pl, 'y', o->ylo, o->yhi);
    if (!st)
        st = rc_plot_set_log(pl, 'x', o->logx);
    if (!st)
        st = rc_plot_set_log(pl, 'y', o->logy);
    if (!st && o->db > 0)
        st = rc_plot_set_db(pl, o->db);
    if (!st)
        st = rc_plot_set_branch(pl, o->branch);
    for (int k = 0; k < o->nref && !st; k++) {
        const char *eq = strchr(o->refs[k], '=');
        char num[128];
        double y;
        snprintf(num, sizeof num, "%.*s", eq ? (int)(eq - o->refs[k]) : (int)strlen(o->refs[k]),
                 o->refs[k]);
        if (parse_num(num, &y)) {
            rc_cli_error("--ref %s: expected VALUE or VALUE=LABEL, e.g. 0.315='a little "
                         "uncomfortable'",
                         o->refs[k]);
            return RC_EXIT_INPUT;
        }
        st = rc_plot_add_ref(pl, y, eq ? eq + 1 : NULL);
    }
    if (st) {
        rc_cli_error("%s", rc_plot_errmsg(pl));
        return RC_EXIT_INPUT;
    }
    return RC_EXIT_OK;
}

/* The command line: files (each a plain path, or PATH:N whose PATH copy `owned` holds),
 * options as given. plot_args_free frees the copies. */
typedef struct plot_args {
    const char *files[MAX_ITEMS], *ys[MAX_ITEMS], *legends[MAX_ITEMS];
    char *owned[MAX_ITEMS];
    int labels[MAX_ITEMS], flabel[MAX_ITEMS];
    int nfiles, ny, nlabels, quiet, width, height;
    const char *x, *out, *script, *title;
    char *phase; /* --phase X,Y: a copy, cut at the comma into x and ys[0] */
    axis_opts ax;
} plot_args;

static void plot_args_free(plot_args *a)
{
    for (int f = 0; f < a->nfiles; f++)
        free(a->owned[f]);
    free(a->phase);
}

/* --phase X,Y: x = X and the one y column Y; neither --x nor --y besides. */
static int phase_option(plot_args *a, const char *v)
{
    const char *comma = strchr(v, ',');
    if (!comma || comma == v || !comma[1] || strchr(comma + 1, ',')) {
        rc_cli_error("--phase %s: expected X,Y (two column names, e.g. x,v)", v);
        return RC_EXIT_INPUT;
    }
    if (a->phase || a->x || a->ny) {
        rc_cli_error("--phase %s: give the phase portrait's columns once, without --x or --y", v);
        return RC_EXIT_INPUT;
    }
    if (!(a->phase = malloc(strlen(v) + 1))) {
        rc_cli_error("out of memory");
        return RC_EXIT_FAIL;
    }
    strcpy(a->phase, v);
    a->phase[comma - v] = '\0';
    a->x = a->phase;
    a->ys[a->ny++] = a->phase + (comma - v) + 1;
    return RC_EXIT_OK;
}

/* Reads argv into *a (zeroed by the caller); RC_EXIT_OK, or the exit code after printing the
 * error. What it copied is in a->owned, also after an error. */
static int parse_args(int argc, char **argv, plot_args *a)
{
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        int more = i + 1 < argc, axis = axis_option(argc, argv, &i, &a->ax);
        if (axis < 0)
            return RC_EXIT_INPUT;
        if (axis)
            continue;
        if (!strcmp(o, "--legend") && more) {
            if (!a->nfiles) {
                rc_cli_error("--legend %s: give it after the file it names", argv[i + 1]);
                return RC_EXIT_INPUT;
            }
            a->legends[a->nfiles - 1] = argv[++i];
        } else if (!strcmp(o, "--phase") && more) {
            int code = phase_option(a, argv[++i]);
            if (code)
                return code;
        } else if ((!strcmp(o, "--x") || !strcmp(o, "-x")) && more) {
            if (a->phase) {
                rc_cli_error("--x %s: --phase gave the x column already", argv[i + 1]);
                return RC_EXIT_INPUT;
            }
            a->x = argv[++i];
        } else if ((!strcmp(o, "--y") || !strcmp(o, "-y")) && more) {
            if (a->phase) {
                rc_cli_error("--y %s: --phase gave the y column already", argv[i + 1]);
                return RC_EXIT_INPUT;
            }
            if (a->ny == MAX_ITEMS) {
                rc_cli_error("plot: too many --y options");
                return RC_EXIT_INPUT;
            }
            a->ys[a->ny++] = argv[++i];
        } else if ((!strcmp(o, "-o") || !strcmp(o, "--output")) && more)
            a->out = argv[++i];
        else if (!strcmp(o, "--script") && more)
            a->script = argv[++i];
        else if (!strcmp(o, "--title") && more)
            a->title = argv[++i];
        else if (!strcmp(o, "--label") && more) {
            int v;
            if (rc_io_parse_label(argv[++i], &v)) {
                rc_cli_error("--label %s: expected a label number (1 to %d)", argv[i], INT_MAX);
                return RC_EXIT_INPUT;
            }
            if (a->nlabels == MAX_ITEMS) {
                rc_cli_error("plot: too many --label options");
                return RC_EXIT_INPUT;
            }
            a->labels[a->nlabels++] = v;
        } else if (!strcmp(o, "--size") && more) {
            if (sscanf(argv[++i], "%dx%d", &a->width, &a->height) != 2) {
                rc_cli_error("--size %s: expected WIDTHxHEIGHT in pixels, e.g. 1200x800", argv[i]);
                return RC_EXIT_INPUT;
            }
        } else if (!strcmp(o, "--quiet") || !strcmp(o, "-q"))
            a->quiet = 1;
        else if (o[0] == '-' && o[1]) {
            int needs = !strcmp(o, "--x") || !strcmp(o, "--y") || !strcmp(o, "-o") ||
                        !strcmp(o, "--output") || !strcmp(o, "--script") || !strcmp(o, "--title") ||
                        !strcmp(o, "--label") || !strcmp(o, "--size") ||
                        !strcmp(o, "--xrange") || !strcmp(o, "--yrange") || !strcmp(o, "--db") ||
                        !strcmp(o, "--ref") || !strcmp(o, "--branch") || !strcmp(o, "--legend") ||
                        !strcmp(o, "--phase");
            rc_cli_error("plot: unknown option '%s'%s", o, needs ? " (it needs a value)" : "");
            return RC_EXIT_INPUT;
        } else {
            if (a->nfiles == MAX_ITEMS) {
                rc_cli_error("plot: too many files");
                return RC_EXIT_INPUT;
            }
            int f = a->nfiles++, lab = own_label(o, &a->owned[f]);
            if (lab < 0) {
                rc_cli_error("out of memory");
                return RC_EXIT_FAIL;
            }
            a->flabel[f] = lab;
            a->files[f] = lab ? a->owned[f] : o;
        }
    }
    if (!a->nfiles) {
        rc_cli_error("plot: no file (usage: ridecont plot DIR/b.NAME [options]; "
                     "ridecont plot --help)");
        return RC_EXIT_INPUT;
    }
    return RC_EXIT_OK;
}

/* Adds the inputs to the plot: sim histories, PATH:N solutions, every --label of an s-file,
 * branch files. */
static int add_inputs(rc_plot *pl, const plot_args *a)
{
    for (int f = 0; f < a->nfiles; f++) {
        const char *file = a->files[f], *legend = a->legends[f];
        if (!a->flabel[f] && rc_plot_file_kind(file) == 'h') {
            if (rc_plot_add_history(pl, file) || (legend && rc_plot_set_legend(pl, legend)))
                goto fail;
        } else if (a->flabel[f]) {
            if (rc_plot_add_solution(pl, file, a->flabel[f]) ||
                (legend && rc_plot_set_legend(pl, legend)))
                goto fail;
        } else if (a->nlabels) {
            for (int k = 0; k < a->nlabels; k++)
                if (rc_plot_add_solution(pl, file, a->labels[k]) ||
                    (legend && rc_plot_set_legend(pl, legend)))
                    goto fail;
        } else if (rc_plot_file_kind(file) == 's') {
            sfile_hint(file);
            return RC_EXIT_INPUT;
        } else if (rc_plot_add_branch_file(pl, file) ||
                   (legend && rc_plot_set_legend(pl, legend)))
            goto fail;
    }
    return RC_EXIT_OK;
fail:
    rc_cli_error("%s", rc_plot_errmsg(pl));
    return RC_EXIT_INPUT;
}

int rc_cli_plot(int argc, char **argv)
{
    plot_args a;
    memset(&a, 0, sizeof a);
    int code = parse_args(argc, argv, &a);
    if (code) {
        plot_args_free(&a);
        return code;
    }
    rc_plot *pl = rc_plot_create();
    if (!pl) {
        rc_cli_error("out of memory");
        plot_args_free(&a);
        return RC_EXIT_FAIL;
    }
    /* the image: -o, or beside the first input */
    char defout[4200];
    const char *out = a.out;
    if (!out) {
        if (a.flabel[0])
            snprintf(defout, sizeof defout, "%s.%d.png", a.files[0], a.flabel[0]);
        else if (a.nlabels)
            snprintf(defout, sizeof defout, "%s.%d.png", a.files[0], a.labels[0]);
        else
            snprintf(defout, sizeof defout, "%s.png", a.files[0]);
        out = defout;
    }
    if (rc_plot_set_output(pl, out)) {
        rc_cli_error("-o %s", rc_plot_errmsg(pl));
        code = RC_EXIT_INPUT;
        goto done;
    }
    if ((code = add_inputs(pl, &a)) || (code = apply_axis(pl, &a.ax)))
        goto done;
    int st = a.x ? rc_plot_set_x(pl, a.x) : RC_OK;
    for (int k = 0; k < a.ny && !st; k++)
        st = rc_plot_add_y(pl, a.ys[k]);
    if (!st && a.title)
        st = rc_plot_set_title(pl, a.title);
    if (!st && (a.width || a.height))
        st = rc_plot_set_size(pl, a.width, a.height);
    const char *gp = getenv("RIDECONT_GNUPLOT");
    if (!st && gp && *gp)
        st = rc_plot_set_gnuplot(pl, gp);
    if (st) {
        rc_cli_error("%s", rc_plot_errmsg(pl));
        code = rc_cli_exit_for(st);
        goto done;
    }
    if (a.script) {
        st = rc_plot_write_script(pl, a.script);
        if (!st && !a.quiet)
            printf("ridecont: wrote %s (for %s; run: gnuplot %s)\n", a.script, out, a.script);
    } else {
        st = rc_plot_render(pl);
        if (!st && !a.quiet)
            printf("ridecont: wrote %s\n", out);
    }
    if (st) {
        rc_cli_error("%s", rc_plot_errmsg(pl));
        code = rc_cli_exit_for(st);
    }
done:
    rc_plot_free(pl);
    plot_args_free(&a);
    return code;
}
