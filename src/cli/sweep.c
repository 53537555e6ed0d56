/* cli — `ridecont sweep`: the brute-force frequency response by time integration (rc_sweep),
 * up and down the swept parameter, into DIR/sweep.NAME, with the jump frequencies. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "cli.h"

#define MAX_SETS 256

typedef struct sweep_opts {
    const char *ini, *dir, *name, *sets[MAX_SETS];
    int nsets, points, up, down, force, quiet, max_periods, samples;
    double from, to, tol, rtol, atol, jump_tol;
    int have_from, have_to;
} sweep_opts;

/* One sweep direction: the rows it settled on. */
typedef struct sweep_dir {
    double *u;   /* points x n: the Poincare states */
    int *settled;
} sweep_dir;

typedef struct sweep_ctx {
    const rc_system *sys;
    rc_sweep *w;
    FILE *f;
    int ipar, n, npar, nout, points, tty, quiet, done, total, nbr;
    double t0, last;
    const double *values;
} sweep_ctx;

static int parse_double(const char *opt, const char *s, double *x)
{
    if (rc_conf_parse_number(s, x) || !isfinite(*x)) {
        rc_cli_error("%s %s: expected a number", opt, s);
        return -1;
    }
    return 0;
}

static int parse_int(const char *opt, const char *s, int lo, int *v)
{
    char *end;
    long x = strtol(s, &end, 10);
    if (!*s || *end || x < lo || x > 100000000L) {
        rc_cli_error("%s %s: expected an integer >= %d", opt, s, lo);
        return -1;
    }
    *v = (int)x;
    return 0;
}

/* Options with a value; returns 1 when a was one of them (consumed), -1 on bad input, 0 else. */
static int value_option(sweep_opts *o, const char *a, const char *v)
{
    if (!strcmp(a, "--from"))
        return parse_double(a, v, &o->from) ? -1 : (o->have_from = 1);
    if (!strcmp(a, "--to"))
        return parse_double(a, v, &o->to) ? -1 : (o->have_to = 1);
    if (!strcmp(a, "--points"))
        return parse_int(a, v, 2, &o->points) ? -1 : 1;
    if (!strcmp(a, "--tol"))
        return parse_double(a, v, &o->tol) ? -1 : 1;
    if (!strcmp(a, "--rtol"))
        return parse_double(a, v, &o->rtol) ? -1 : 1;
    if (!strcmp(a, "--atol"))
        return parse_double(a, v, &o->atol) ? -1 : 1;
    if (!strcmp(a, "--jump-tol"))
        return parse_double(a, v, &o->jump_tol) ? -1 : 1;
    if (!strcmp(a, "--max-periods"))
        return parse_int(a, v, 1, &o->max_periods) ? -1 : 1;
    if (!strcmp(a, "--samples"))
        return parse_int(a, v, 8, &o->samples) ? -1 : 1;
    if (!strcmp(a, "--out"))
        return (o->dir = v), 1;
    if (!strcmp(a, "--name"))
        return (o->name = v), 1;
    if (!strcmp(a, "--set")) {
        if (o->nsets == MAX_SETS) {
            rc_cli_error("too many --set options");
            return -1;
        }
        o->sets[o->nsets++] = v;
        return 1;
    }
    return 0;
}

static int parse_args(int argc, char **argv, sweep_opts *o)
{
    static const char *const valued[] = {"--from", "--to", "--points", "--tol", "--rtol",
                                         "--atol", "--jump-tol", "--max-periods", "--samples",
                                         "--out", "--name", "--set", NULL};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int needs = 0;
        for (int k = 0; valued[k]; k++)
            needs |= !strcmp(a, valued[k]);
        if (needs && i + 1 < argc) {
            int r = value_option(o, a, argv[++i]);
            if (r < 0)
                return -1;
        } else if (!strcmp(a, "--up"))
            o->up = 1;
        else if (!strcmp(a, "--down"))
            o->down = 1;
        else if (!strcmp(a, "--both"))
            o->up = o->down = 1;
        else if (!strcmp(a, "--force"))
            o->force = 1;
        else if (!strcmp(a, "--quiet") || !strcmp(a, "-q"))
            o->quiet = 1;
        else if (a[0] == '-') {
            rc_cli_error("sweep: unknown option '%s'%s", a, needs ? " (it needs a value)" : "");
            return -1;
        } else if (!o->ini)
            o->ini = a;
        else {
            rc_cli_error("sweep: more than one constants file ('%s', '%s')", o->ini, a);
            return -1;
        }
    }
    if (!o->ini) {
        rc_cli_error("sweep: no constants file (usage: ridecont sweep FILE.ini [options])");
        return -1;
    }
    if (!o->up && !o->down)
        o->up = o->down = 1;
    if (!(o->tol > 0) || !(o->jump_tol > 0)) {
        rc_cli_error("sweep: --tol and --jump-tol must be positive");
        return -1;
    }
    return 0;
}

/* The swept range from [run] STOP = A, B when --from/--to are not given. */
static int range_from_stop(rc_conf *conf, sweep_opts *o)
{
    rc_conf_sec *run = rc_conf_find(conf, "run", NULL);
    rc_conf_kv *kv = run ? rc_conf_get(run, "STOP") : NULL;
    if (!o->have_from || !o->have_to) {
        double a, b;
        char *end;
        if (!kv) {
            rc_cli_error("%s: no [run] STOP = A, B: give --from and --to", conf->path);
            return -1;
        }
        a = strtod(kv->value, &end);
        while (*end == ' ' || *end == ',')
            end++;
        b = strtod(end, &end);
        if (*end || !isfinite(a) || !isfinite(b)) {
            rc_cli_error("%s:%d: [run] STOP = %s: the sweep needs two values (or --from, --to)",
                         conf->path, kv->line, kv->value);
            return -1;
        }
        if (!o->have_from)
            o->from = a;
        if (!o->have_to)
            o->to = b;
    }
    if (o->from == o->to) {
        rc_cli_error("sweep: --from and --to are equal (%g)", o->from);
        return -1;
    }
    return 0;
}

static void clear_progress(sweep_ctx *s)
{
    if (s->tty && !s->quiet)
        fprintf(stderr, "\r%*s\r", 79, "");
}

static void progress(sweep_ctx *s, double value)
{
    double t = rc_monotonic_seconds();
    if (!s->tty || s->quiet || (t - s->last < 0.1 && s->done < s->total))
        return;
    s->last = t;
    int width = 30, filled = s->total ? width * s->done / s->total : 0;
    char bar[64];
    for (int i = 0; i < width; i++)
        bar[i] = i < filled ? '#' : '.';
    bar[width] = '\0';
    fprintf(stderr, "\r  [%s] %4d/%d  %s = %-12.6g %6.1f s ", bar, s->done, s->total,
            rc_system_par_name(s->sys, s->ipar), value, t - s->t0);
}

static void write_header(sweep_ctx *s, const sweep_opts *o, const char *note, const char *dir)
{
    FILE *f = s->f;
    if (s->nbr > 1)
        fprintf(f, "\n\n");
    fprintf(f, "# ridecont %s sweep file\n# model: %s\n", RIDECONT_VERSION, rc_system_name(s->sys));
    fprintf(f, "# problem: sweep %s; swept parameter: %s; tol %g; rtol %g; atol %g\n", dir,
            rc_system_par_name(s->sys, s->ipar), o->tol, o->rtol, o->atol);
    fprintf(f, "# %s\n", note);
    fprintf(f, "# units: - - - -");
    const char *pu = rc_system_par_unit(s->sys, s->ipar);
    fprintf(f, " %s", *pu ? pu : "-");
    for (int k = 0; k < s->npar; k++)
        if (k != s->ipar)
            fprintf(f, " %s", *rc_system_par_unit(s->sys, k) ? rc_system_par_unit(s->sys, k) : "-");
    fprintf(f, " %s -", *rc_system_time_unit(s->sys) ? rc_system_time_unit(s->sys) : "-");
    for (int k = 0; k < s->nout; k++) {
        const char *u = rc_system_nout(s->sys) ? rc_system_output_unit(s->sys, k) : "";
        fprintf(f, " %s %s %s", *u ? u : "-", *u ? u : "-", *u ? u : "-");
    }
    fprintf(f, " - - -\n# %4s %6s %3s %5s %21s", "BR", "PT", "TY", "LAB",
            rc_system_par_name(s->sys, s->ipar));
    for (int k = 0; k < s->npar; k++)
        if (k != s->ipar)
            fprintf(f, " %21s", rc_system_par_name(s->sys, k));
    fprintf(f, " %21s %21s", "PERIOD", "L2");
    for (int k = 0; k < s->nout; k++) {
        const char *y = rc_system_nout(s->sys) ? rc_system_output_name(s->sys, k)
                                               : rc_system_state_name(s->sys, k);
        char c[3][96];
        snprintf(c[0], sizeof c[0], "max(%s)", y);
        snprintf(c[1], sizeof c[1], "min(%s)", y);
        snprintf(c[2], sizeof c[2], "rms(%s)", y);
        fprintf(f, " %21s %21s %21s", c[0], c[1], c[2]);
    }
    fprintf(f, " %4s %7s %21s\n", "STAB", "PERIODS", "DEFECT");
}

static void write_row(sweep_ctx *s, int pt, const double *p, const rc_sweep_result *r)
{
    FILE *f = s->f;
    fprintf(f, "  %4d %6d  %2s %5d %21.13e", s->nbr, pt,
            (pt == 1 || pt == s->points) ? "EP" : "--", 0, r->value);
    for (int k = 0; k < s->npar; k++)
        if (k != s->ipar)
            fprintf(f, " %21.13e", p[k]);
    fprintf(f, " %21.13e %21.13e", r->period, r->l2);
    for (int k = 0; k < s->nout; k++)
        fprintf(f, " %21.13e %21.13e %21.13e", r->ymax[k], r->ymin[k], r->yrms[k]);
    fprintf(f, " %4d %7d %21.13e\n", r->settled, r->periods, r->defect);
}

/* One direction over values[] in the given order (step +1 or -1), rows into s->f and the
 * Poincare states into d. Returns the number of unsettled points, or -1 on failure. */
static int run_dir(sweep_ctx *s, const sweep_opts *o, const double *p, const double *u0,
                   int reverse, const char *note, sweep_dir *d)
{
    s->nbr++;
    write_header(s, o, note, reverse ? "down" : "up");
    if (rc_sweep_reset(s->w, p, u0)) {
        rc_cli_error("%s", rc_sweep_errmsg(s->w));
        return -1;
    }
    int unsettled = 0;
    for (int k = 0; k < s->points; k++) {
        int i = reverse ? s->points - 1 - k : k;
        rc_sweep_result r;
        int st = rc_sweep_point(s->w, s->values[i], &r);
        if (st && !(st == RC_ERR_CONVERGENCE && r.periods > 0 && !r.settled)) {
            clear_progress(s);
            rc_cli_error("%s", rc_sweep_errmsg(s->w));
            return -1;
        }
        if (!r.settled) {
            clear_progress(s);
            rc_cli_error("warning: %s", rc_sweep_errmsg(s->w));
            unsettled++;
        }
        write_row(s, k + 1, p, &r);
        fflush(s->f);
        memcpy(d->u + (size_t)i * s->n, r.u, (size_t)s->n * sizeof(double));
        d->settled[i] = r.settled;
        s->done++;
        progress(s, s->values[i]);
    }
    return unsettled;
}

static int differ(const sweep_ctx *s, const sweep_dir *up, const sweep_dir *dn, int i, double tol)
{
    const double *a = up->u + (size_t)i * s->n, *b = dn->u + (size_t)i * s->n;
    double d = 0, m = 1;
    for (int j = 0; j < s->n; j++) {
        d = fmax(d, fabs(a[j] - b[j]));
        m = fmax(m, fmax(fabs(a[j]), fabs(b[j])));
    }
    return d > tol * m;
}

/* Each maximal run i0..i1 of values where up and down settled on different orbits: the up
 * sweep jumps between values i1 and i1 + 1, the down sweep between i0 and i0 - 1 (in the order
 * of values[], which runs from --from to --to). */
static void report_jumps(const sweep_ctx *s, const sweep_dir *up, const sweep_dir *dn,
                         double tol)
{
    const char *pn = rc_system_par_name(s->sys, s->ipar);
    int nj = 0;
    for (int i = 0; i < s->points; i++) {
        if (!differ(s, up, dn, i, tol))
            continue;
        int i0 = i;
        while (i + 1 < s->points && differ(s, up, dn, i + 1, tol))
            i++;
        if (i0 > 0)
            printf("  jump (down sweep) between %s = %.10g and %.10g\n", pn, s->values[i0],
                   s->values[i0 - 1]);
        else
            printf("  up and down differ from the first value %s = %.10g\n", pn, s->values[0]);
        if (i + 1 < s->points)
            printf("  jump (up sweep)   between %s = %.10g and %.10g\n", pn, s->values[i],
                   s->values[i + 1]);
        else
            printf("  up and down differ up to the last value %s = %.10g\n", pn, s->values[i]);
        nj++;
    }
    if (!nj)
        printf("  no jump: up and down settled on the same orbits (within %g)\n", tol);
}

/* The swept values, from the first state: the system's start function or zero. */
static int setup(sweep_ctx *s, const sweep_opts *o, double *values, double *u0, const double *p)
{
    for (int i = 0; i < o->points; i++)
        values[i] = o->from + (o->to - o->from) * i / (o->points - 1);
    s->values = values;
    rc_error err;
    rc_error_clear(&err);
    if (rc_system_has_start(s->sys) && rc_system_eval_start(s->sys, 0, p, u0, &err)) {
        rc_cli_error("%s", err.msg);
        return -1;
    }
    int st = rc_sweep_set_tolerances(s->w, o->rtol, o->atol);
    if (!st)
        st = rc_sweep_set_steady_tolerance(s->w, o->tol, o->max_periods);
    if (!st)
        st = rc_sweep_set_samples(s->w, o->samples);
    if (st)
        rc_cli_error("sweep: %s", rc_sweep_errmsg(s->w));
    return st ? -1 : 0;
}

static int sweep_model(rc_system *sys, int ipar, const sweep_opts *o, const char *note,
                       const char *path)
{
    sweep_ctx s = {0};
    s.sys = sys;
    s.ipar = ipar;
    s.n = rc_system_dim(sys);
    s.npar = rc_system_npar(sys);
    s.nout = rc_system_nout(sys) > 0 ? rc_system_nout(sys) : s.n;
    s.points = o->points;
    s.tty = isatty(2);
    s.quiet = o->quiet;
    s.total = o->points * (o->up + o->down);
    s.t0 = rc_monotonic_seconds();
    s.w = rc_sweep_create(sys, ipar);
    double *values = rc_calloc((size_t)o->points, sizeof(double));
    double *u0 = rc_calloc((size_t)s.n, sizeof(double));
    double *p = rc_calloc((size_t)s.npar, sizeof(double));
    sweep_dir d[2];
    for (int k = 0; k < 2; k++) {
        d[k].u = rc_calloc((size_t)o->points * (size_t)s.n, sizeof(double));
        d[k].settled = rc_calloc((size_t)o->points, sizeof(int));
    }
    int code = RC_EXIT_FAIL, unsettled = 0;
    if (!s.w || !values || !u0 || !p || !d[0].u || !d[1].u || !d[0].settled || !d[1].settled) {
        rc_cli_error("out of memory");
        goto out;
    }
    rc_system_get_pars(sys, p);
    if (setup(&s, o, values, u0, p)) {
        code = RC_EXIT_INPUT;
        goto out;
    }
    s.f = fopen(path, o->force ? "w" : "wx");
    if (!s.f) {
        rc_cli_error("cannot create %s%s", path, o->force ? "" : " (it exists? --force replaces it)");
        goto out;
    }
    for (int k = 0; k < 2; k++) {
        if (!(k ? o->down : o->up))
            continue;
        int r = run_dir(&s, o, p, u0, k, note, &d[k]);
        if (r < 0)
            goto out;
        unsettled += r;
    }
    clear_progress(&s);
    long steps = 0, nrhs = 0;
    rc_sweep_get_stats(s.w, &steps, &nrhs);
    if (!o->quiet) {
        printf("ridecont: %s, swept in %s from %g to %g: %d points %s in %.2f s (%ld CVODE "
               "steps, %ld rhs evaluations)\n  file: %s\n",
               rc_system_name(sys), rc_system_par_name(sys, ipar), o->from, o->to, o->points,
               o->up && o->down ? "up and down" : o->up ? "up" : "down",
               rc_monotonic_seconds() - s.t0, steps, nrhs, path);
        if (o->up && o->down)
            report_jumps(&s, &d[0], &d[1], o->jump_tol);
    }
    code = RC_EXIT_OK;
    if (unsettled) {
        rc_cli_error("%d points did not settle (STAB 0 in %s)", unsettled, path);
        code = RC_EXIT_FAIL;
    }
out:
    if (s.f && fclose(s.f) && code == RC_EXIT_OK) {
        rc_cli_error("cannot write %s", path);
        code = RC_EXIT_FAIL;
    }
    for (int k = 0; k < 2; k++) {
        free(d[k].u);
        free(d[k].settled);
    }
    free(values);
    free(u0);
    free(p);
    rc_sweep_free(s.w);
    return code;
}

/* The model with the [run] keys checked (as `ridecont run` would) and the --set parameters
 * applied; *ipar the swept parameter ([run] parameter). */
static int load(rc_conf *conf, sweep_opts *o, rc_model **model, int *ipar)
{
    int code;
    *model = rc_cli_load_model(conf, o->sets, o->nsets, NULL, &code);
    if (!*model)
        return code;
    rc_system *sys = rc_model_system(*model);
    rc_cont *c = rc_cont_create(sys);
    if (!c) {
        rc_cli_error("out of memory");
        return RC_EXIT_FAIL;
    }
    rc_error err;
    rc_error_clear(&err);
    code = RC_EXIT_INPUT;
    if (rc_cli_apply_run_section(conf, c))
        goto out;
    if (rc_conf_check_unused(conf, &err)) {
        rc_cli_error("%s", err.msg);
        goto out;
    }
    for (int i = 0; i < o->nsets; i++) {
        char key[256];
        const char *value;
        int r = rc_cli_set_par(sys, o->sets[i], key, sizeof key, &value);
        if (r < 0)
            goto out;
        if (!r) {
            rc_cli_error("--set %s: '%s' is no parameter of %s", o->sets[i], key,
                         rc_system_name(sys));
            goto out;
        }
    }
    rc_conf_sec *run = rc_conf_find(conf, "run", NULL);
    rc_conf_kv *kv = run ? rc_conf_get(run, "parameter") : NULL;
    *ipar = kv ? rc_system_find_par(sys, kv->value) : -1;
    if (*ipar < 0) { /* a name that is no parameter was refused by the run keys already */
        rc_cli_error("%s: no [run] parameter: the sweep needs the parameter to sweep", conf->path);
        goto out;
    }
    if (!rc_system_is_forced(sys)) {
        rc_cli_error("%s: %s is not forced: a sweep needs a forcing period", conf->path,
                     rc_system_name(sys));
        goto out;
    }
    code = range_from_stop(conf, o) ? RC_EXIT_INPUT : RC_EXIT_OK;
out:
    rc_cont_free(c);
    return code;
}

int rc_cli_sweep(int argc, char **argv)
{
    sweep_opts o = {0};
    o.dir = ".";
    o.points = 60;
    o.tol = RC_SIM_STEADY_TOL_DEFAULT;
    o.rtol = RC_SIM_RTOL_DEFAULT;
    o.atol = RC_SIM_ATOL_DEFAULT;
    o.max_periods = RC_SIM_MAX_PERIODS_DEFAULT;
    o.samples = RC_SWEEP_SAMPLES_DEFAULT;
    o.jump_tol = 1e-3;
    if (parse_args(argc, argv, &o))
        return RC_EXIT_INPUT;
    char stem[256];
    if (rc_cli_file_name(o.ini, &o.name, stem, sizeof stem))
        return RC_EXIT_INPUT;
    rc_conf *conf = rc_cli_read_conf(o.ini);
    if (!conf)
        return RC_EXIT_INPUT;
    rc_model *model = NULL;
    int ipar = -1;
    int code = load(conf, &o, &model, &ipar);
    char path[4400], note[1024];
    if (code == RC_EXIT_OK && rc_mkdirs(o.dir)) {
        rc_cli_error("cannot create the output directory %s", o.dir);
        code = RC_EXIT_FAIL;
    }
    if (code == RC_EXIT_OK) {
        snprintf(path, sizeof path, "%s/sweep.%s", o.dir, o.name);
        size_t len = (size_t)snprintf(note, sizeof note, "command: ridecont sweep");
        for (int i = 1; i < argc && len < sizeof note - 2; i++)
            len += (size_t)snprintf(note + len, sizeof note - len, " %s", argv[i]);
        code = sweep_model(rc_model_system(model), ipar, &o, note, path);
    }
    rc_model_free(model);
    rc_conf_free(conf);
    return code;
}
