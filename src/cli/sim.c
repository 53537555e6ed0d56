/* cli — `ridecont sim FILE.ini [--from S-FILE --label N] [options]`: time integration of a
 * forced system (CVODE, rc_sim) from a labelled orbit or from rest, a history file, a figure
 * (history, phase portrait, Poincaré section, amplitude spectrum) and what the motion settles
 * on, from the Poincaré-map return distances (rc_sim_classify). Argument handling, files and
 * printing only. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

#define MAX_SETS 256
/* relative distance (as d_M) within which the settled response is the starting orbit */
#define ORBIT_TOL_FACTOR 100.0

typedef struct sim_opts {
    const char *ini, *from, *dir, *name, *out_png, *ycol, *phase;
    const char *sets[MAX_SETS];
    int nsets, label, periods, record, samples, force, quiet, plot;
    double perturb, tol, rtol;
    char stem[256];
} sim_opts;

/* What one simulation holds: the trajectory sampled at S points per forcing period. */
typedef struct sim_run {
    const rc_system *sys;
    int n, nout, npar;
    double *p, TF;
    int nt;       /* rows: periods * samples + 1 */
    double *t, *U, *Y; /* nt times, nt x n states, nt x nout outputs (row-major) */
    rc_sol *orbit;     /* the starting orbit, or NULL (from rest) */
    double *scale;     /* n state ranges over the recorded window */
    rc_sim_class cls;
    double orbit_dist; /* scaled distance of the last Poincaré point to the orbit, or -1 */
    int iy, iy_state;  /* the history/spectrum quantity: output iy, or state iy when iy_state */
    int ia, ib;        /* the phase portrait: states ia (x) and ib (y) */
} sim_run;

static int parse_int(const char *opt, const char *v, int lo, int *out)
{
    char *end;
    long x = strtol(v, &end, 10);
    if (!*v || *end || x < lo || x > 1000000) {
        rc_cli_error("%s %s: expected an integer >= %d", opt, v, lo);
        return -1;
    }
    *out = (int)x;
    return 0;
}

static int parse_real(const char *opt, const char *v, double lo, double hi, double *out)
{
    double x;
    if (rc_conf_parse_number(v, &x) || !(x >= lo && x < hi)) {
        rc_cli_error("%s %s: expected a number in [%g, %g)", opt, v, lo, hi);
        return -1;
    }
    *out = x;
    return 0;
}

static int parse_args(int argc, char **argv, sim_opts *o)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int r = 0, took = 1;
        if (!strcmp(a, "--set") && v) {
            if (o->nsets == MAX_SETS) {
                rc_cli_error("too many --set options");
                return -1;
            }
            o->sets[o->nsets++] = v;
        } else if (!strcmp(a, "--from") && v)
            o->from = v;
        else if (!strcmp(a, "--label") && v)
            r = parse_int(a, v, 1, &o->label);
        else if (!strcmp(a, "--periods") && v)
            r = parse_int(a, v, RC_SIM_CLASSIFY_MIN_POINTS, &o->periods);
        else if (!strcmp(a, "--record") && v)
            r = parse_int(a, v, RC_SIM_CLASSIFY_MIN_POINTS, &o->record);
        else if (!strcmp(a, "--samples") && v)
            r = parse_int(a, v, 8, &o->samples);
        else if (!strcmp(a, "--perturb") && v)
            r = parse_real(a, v, -1, 1, &o->perturb);
        else if (!strcmp(a, "--tol") && v)
            r = parse_real(a, v, 1e-12, 0.1, &o->tol);
        else if (!strcmp(a, "--rtol") && v)
            r = parse_real(a, v, 1e-14, 1e-3, &o->rtol);
        else if (!strcmp(a, "--out") && v)
            o->dir = v;
        else if (!strcmp(a, "--name") && v)
            o->name = v;
        else if (!strcmp(a, "-o") && v)
            o->out_png = v;
        else if (!strcmp(a, "--y") && v)
            o->ycol = v;
        else if (!strcmp(a, "--phase") && v)
            o->phase = v;
        else {
            took = 0;
            if (!strcmp(a, "--force"))
                o->force = 1;
            else if (!strcmp(a, "--no-plot"))
                o->plot = 0;
            else if (!strcmp(a, "--quiet") || !strcmp(a, "-q"))
                o->quiet = 1;
            else if (rc_cli_operand("sim", a, v != NULL, &o->ini))
                return -1;
        }
        if (r)
            return -1;
        i += took;
    }
    if (!o->ini) {
        rc_cli_error("sim: no constants file (usage: ridecont sim FILE.ini [options])");
        return -1;
    }
    if ((o->from != NULL) != (o->label > 0)) {
        rc_cli_error("sim: --from S-FILE and --label N go together");
        return -1;
    }
    if (o->record > o->periods) {
        rc_cli_error("sim: --record %d is more than --periods %d", o->record, o->periods);
        return -1;
    }
    if (rc_cli_file_name(o->ini, &o->name, o->stem, sizeof o->stem))
        return -1;
    return 0;
}

/* Index of a state by name (case-insensitive), or -1. */
static int find_state(const rc_system *sys, const char *name)
{
    for (int j = 0; j < rc_system_dim(sys); j++)
        if (!rc_strcasecmp(rc_system_state_name(sys, j), name))
            return j;
    return -1;
}

static int find_output(const rc_system *sys, const char *name)
{
    for (int j = 0; j < rc_system_nout(sys); j++)
        if (!rc_strcasecmp(rc_system_output_name(sys, j), name))
            return j;
    return -1;
}

/* The plotted quantities: --y (an output, else a state; default the first output) and
 * --phase A,B (two states; default the first state and, for n > 2 even, state n/2, which is
 * the velocity of the first coordinate in a vehicle model). */
static int choose_columns(const sim_opts *o, sim_run *r)
{
    r->iy_state = r->nout == 0;
    r->iy = 0;
    if (o->ycol) {
        int k = find_output(r->sys, o->ycol);
        r->iy_state = k < 0;
        r->iy = k >= 0 ? k : find_state(r->sys, o->ycol);
        if (r->iy < 0) {
            rc_cli_error("--y %s: no output or state of that name", o->ycol);
            return -1;
        }
    }
    r->ia = 0;
    r->ib = r->n > 2 && r->n % 2 == 0 ? r->n / 2 : (r->n > 1 ? 1 : 0);
    if (o->phase) {
        char a[256];
        const char *comma = strchr(o->phase, ',');
        snprintf(a, sizeof a, "%.*s", comma ? (int)(comma - o->phase) : 0, o->phase);
        r->ia = comma ? find_state(r->sys, a) : -1;
        r->ib = comma ? find_state(r->sys, comma + 1) : -1;
        if (r->ia < 0 || r->ib < 0) {
            rc_cli_error("--phase %s: expected two state names A,B", o->phase);
            return -1;
        }
    }
    return 0;
}

/* Parameters: the file's (with --set applied to the system), or the orbit's with the --set
 * parameters applied on top. */
static int apply_orbit_pars(const sim_opts *o, sim_run *r)
{
    memcpy(r->p, r->orbit->par, (size_t)r->npar * sizeof(double));
    for (int i = 0; i < o->nsets; i++) {
        const char *eq = strchr(o->sets[i], '=');
        char key[256];
        snprintf(key, sizeof key, "%.*s", (int)(eq - o->sets[i]), o->sets[i]);
        int ip = rc_system_find_par(r->sys, key);
        if (ip >= 0)
            r->p[ip] = rc_system_par_value(r->sys, ip);
    }
    return 0;
}

/* The initial state: the orbit at t = 0 (or rest), each state moved by perturb times its range
 * along the orbit (the absolute perturb from rest or for a state constant on the orbit). */
static void initial_state(const sim_opts *o, const sim_run *r, double *u0)
{
    double *range = rc_calloc((size_t)r->n, sizeof(double));
    if (r->orbit && range) {
        enum { NPH = 64 };
        double *lo = rc_calloc((size_t)r->n * 2, sizeof(double)), *hi = lo ? lo + r->n : NULL;
        double *u = rc_calloc((size_t)r->n, sizeof(double));
        for (int k = 0; lo && u && k < NPH; k++) {
            rc_sol_eval(r->orbit, (double)k / NPH, u, NULL);
            for (int j = 0; j < r->n; j++) {
                lo[j] = k == 0 || u[j] < lo[j] ? u[j] : lo[j];
                hi[j] = k == 0 || u[j] > hi[j] ? u[j] : hi[j];
            }
        }
        for (int j = 0; lo && j < r->n; j++)
            range[j] = hi[j] - lo[j];
        free(lo);
        free(u);
        rc_sol_eval(r->orbit, 0.0, u0, NULL);
    } else
        memset(u0, 0, (size_t)r->n * sizeof(double));
    for (int j = 0; j < r->n; j++)
        u0[j] += o->perturb * (range && range[j] > 0 ? range[j] : 1.0);
    free(range);
}

static int integrate(const sim_opts *o, sim_run *r)
{
    rc_error err;
    rc_error_clear(&err);
    if (!rc_system_is_forced(r->sys) || rc_system_eval_period(r->sys, r->p, &r->TF, &err)) {
        rc_cli_error("sim: %s", rc_system_is_forced(r->sys)
                                    ? err.msg
                                    : "the system is not forced (no forcing period): sim "
                                      "samples the response once per forcing period");
        return RC_EXIT_INPUT;
    }
    r->nt = o->periods * o->samples + 1;
    r->t = rc_calloc((size_t)r->nt, sizeof(double));
    r->U = rc_calloc((size_t)r->nt * r->n, sizeof(double));
    r->Y = rc_calloc((size_t)r->nt * (r->nout ? r->nout : 1), sizeof(double));
    rc_sim *s = rc_sim_create(r->sys);
    if (!r->t || !r->U || !r->Y || !s) {
        rc_sim_free(s);
        rc_cli_error("out of memory");
        return RC_EXIT_FAIL;
    }
    for (int i = 0; i < r->nt; i++)
        r->t[i] = r->TF * i / o->samples;
    initial_state(o, r, r->U);
    int st = o->rtol > 0 ? rc_sim_set_tolerances(s, o->rtol, 1e-2 * o->rtol) : RC_OK;
    if (!st)
        st = rc_sim_sample(s, r->p, 0.0, r->U, r->nt - 1, r->t + 1, r->U + r->n);
    for (int i = 0; !st && i < r->nt && r->nout; i++)
        st = rc_system_eval_outputs(r->sys, r->t[i], r->U + (size_t)i * r->n, r->p,
                                    r->Y + (size_t)i * r->nout, &err);
    if (st) {
        rc_cli_error("sim: %s", *rc_sim_errmsg(s) ? rc_sim_errmsg(s) : err.msg);
        rc_sim_free(s);
        return RC_EXIT_FAIL;
    }
    rc_sim_free(s);
    if (!rc_all_finite(r->U, (size_t)r->nt * r->n) ||
        !rc_all_finite(r->Y, (size_t)r->nt * (r->nout ? r->nout : 1))) {
        rc_cli_error("sim: the integrated response is not finite");
        return RC_EXIT_FAIL;
    }
    return RC_EXIT_OK;
}

/* The scaled distance of the last Poincaré point to the starting orbit's points at the forcing
 * phases (min over the M of an orbit of M forcing periods). */
static double orbit_distance(const sim_run *r, const double *plast, double *u)
{
    double best = INFINITY;
    int m = r->orbit->mult > 0 ? r->orbit->mult : 1;
    for (int k = 0; k < m; k++) {
        rc_sol_eval(r->orbit, (double)k / m, u, NULL);
        double d = 0;
        for (int j = 0; j < r->n; j++)
            d = fmax(d, fabs(plast[j] - u[j]) / r->scale[j]);
        best = fmin(best, d);
    }
    return best;
}

static int classify(const sim_opts *o, sim_run *r)
{
    int first = (o->periods - o->record) * o->samples; /* row of the window's first sample */
    r->scale = rc_calloc((size_t)r->n, sizeof(double));
    double *u = rc_calloc((size_t)r->n, sizeof(double));
    rc_error err;
    rc_error_clear(&err);
    if (!r->scale || !u) {
        free(u);
        rc_cli_error("out of memory");
        return RC_EXIT_FAIL;
    }
    rc_sim_scale(r->n, r->nt - first, r->U + (size_t)first * r->n, r->n, r->scale);
    int st = rc_sim_classify(r->n, o->record + 1, r->U + (size_t)first * r->n,
                             r->n * o->samples, r->scale, o->tol, &r->cls, &err);
    r->orbit_dist = -1;
    if (!st && r->orbit)
        r->orbit_dist = orbit_distance(r, r->U + (size_t)(r->nt - 1) * r->n, u);
    free(u);
    if (st) {
        rc_cli_error("sim: %s", err.msg);
        return RC_EXIT_FAIL;
    }
    return RC_EXIT_OK;
}

static const char *yname(const sim_run *r)
{
    return r->iy_state ? rc_system_state_name(r->sys, r->iy)
                       : rc_system_output_name(r->sys, r->iy);
}

static const char *yunit(const sim_run *r)
{
    return r->iy_state ? "" : rc_system_output_unit(r->sys, r->iy);
}

static double yval(const sim_run *r, int row)
{
    return r->iy_state ? r->U[(size_t)row * r->n + r->iy] : r->Y[(size_t)row * r->nout + r->iy];
}

/* One line: the verdict, the numbers it rests on. */
static void print_result(const sim_opts *o, const sim_run *r)
{
    const rc_sim_class *c = &r->cls;
    printf("  Poincaré return distances d_M = max |P(k+M) - P(k)| / range, forcing periods "
           "%d-%d (and %d-%d before):\n",
           o->periods - o->record / 2, o->periods, o->periods - 2 * (o->record / 2),
           o->periods - o->record / 2);
    printf("   ");
    for (int m = 1; m <= RC_SIM_MAX_ORDER; m++)
        printf("  d_%d %.3g (%.3g)", m, c->dist[m - 1], c->dist_first[m - 1]);
    printf("\n");
    if (c->kind == RC_SIM_PERIODIC && r->orbit && c->order == (r->orbit->mult > 0 ? r->orbit->mult : 1) &&
        r->orbit_dist <= ORBIT_TOL_FACTOR * o->tol)
        printf("  result: the starting orbit, period %d (d_%d = %.3g <= tol %.3g; distance to "
               "the orbit %.3g <= %.3g)\n",
               c->order, c->order, c->dist[c->order - 1], o->tol, r->orbit_dist,
               ORBIT_TOL_FACTOR * o->tol);
    else if (c->kind == RC_SIM_PERIODIC) {
        printf("  result: period %d (d_%d = %.3g <= tol %.3g)", c->order, c->order,
               c->dist[c->order - 1], o->tol);
        if (r->orbit)
            printf(", not the starting orbit (period %d, distance %.3g)",
                   r->orbit->mult > 0 ? r->orbit->mult : 1, r->orbit_dist);
        printf("\n");
    } else
        printf("  result: %s (no d_M <= tol %.3g; smallest d_%d = %.3g, %.3g before)%s\n",
               rc_sim_class_str(c->kind), o->tol, c->order, c->dist[c->order - 1],
               c->dist_first[c->order - 1],
               c->kind == RC_SIM_TRANSIENT ? ": integrate longer (--periods)" : "");
}

/* The amplitude spectrum of the plotted quantity over the recorded window (record * samples
 * values, whole forcing periods): amp[0 .. len/2]. */
static double *spectrum(const sim_opts *o, const sim_run *r, int *len)
{
    *len = o->record * o->samples;
    int first = r->nt - 1 - *len;
    double *x = rc_calloc((size_t)*len + (size_t)*len / 2 + 1, sizeof(double));
    rc_error err;
    rc_error_clear(&err);
    if (!x)
        return NULL;
    for (int i = 0; i < *len; i++)
        x[i] = yval(r, first + i);
    double *amp = x + *len;
    if (rc_sim_spectrum(*len, x, 1, amp, &err)) {
        free(x);
        return NULL;
    }
    memmove(x, amp, (size_t)(*len / 2 + 1) * sizeof(double));
    return x;
}

/* The largest spectral lines (local maxima above 1 % of the largest line), at most 4. */
static void print_lines(const sim_opts *o, const sim_run *r, const double *amp, int len)
{
    double df = 1.0 / (o->record * r->TF), top = 0;
    for (int k = 1; k <= len / 2; k++)
        top = fmax(top, amp[k]);
    printf("  largest lines of %s (f / f_F):", yname(r));
    for (int shown = 0, used[4] = {0}; shown < 4; shown++) {
        int best = 0;
        for (int k = 1; k < len / 2; k++) {
            int taken = 0;
            for (int q = 0; q < shown; q++)
                taken |= used[q] == k;
            if (!taken && amp[k] >= amp[k - 1] && amp[k] >= amp[k + 1] &&
                amp[k] >= 0.01 * top && (!best || amp[k] > amp[best]))
                best = k;
        }
        if (!best)
            break;
        used[shown] = best;
        printf(" %.6g %s at %.6g (%.4g)", amp[best], yunit(r), best * df, best * df * r->TF);
    }
    printf("\n");
}

static void header_line(FILE *f, const sim_run *r, int units)
{
    const char *tu = rc_system_time_unit(r->sys);
    /* "-" for a system without a time unit: one entry per column */
    fprintf(f, units ? "# units: %s" : "#%21s", units ? (*tu ? tu : "-") : "t");
    for (int j = 0; j < r->n; j++)
        fprintf(f, units ? " -" : " %22s", rc_system_state_name(r->sys, j));
    for (int j = 0; j < r->nout; j++) {
        const char *un = rc_system_output_unit(r->sys, j);
        if (units)
            fprintf(f, " %s", *un ? un : "-");
        else
            fprintf(f, " %22s", rc_system_output_name(r->sys, j));
    }
    fputc('\n', f);
}

static int write_history(const sim_opts *o, const sim_run *r, const char *path, const char *cmd)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        rc_cli_error("sim: cannot write %s", path);
        return RC_EXIT_FAIL;
    }
    fprintf(f, "# ridecont sim history: %s\n# %s\n# par", rc_system_name(r->sys), cmd);
    for (int i = 0; i < r->npar; i++)
        fprintf(f, " %s=%.17g", rc_system_par_name(r->sys, i), r->p[i]);
    fprintf(f, "\n# forcing_period=%.17g samples=%d periods=%d record=%d\n", r->TF, o->samples,
            o->periods, o->record);
    fprintf(f, "# result: %s order=%d tol=%.3g", rc_sim_class_str(r->cls.kind), r->cls.order,
            o->tol);
    for (int m = 0; m < RC_SIM_MAX_ORDER; m++)
        fprintf(f, " d%d=%.6g", m + 1, r->cls.dist[m]);
    fprintf(f, "\n");
    header_line(f, r, 1);
    header_line(f, r, 0);
    for (int i = 0; i < r->nt; i++) {
        fprintf(f, "%22.15e", r->t[i]);
        for (int j = 0; j < r->n; j++)
            fprintf(f, " %22.15e", r->U[(size_t)i * r->n + j]);
        for (int j = 0; j < r->nout; j++)
            fprintf(f, " %22.15e", r->Y[(size_t)i * r->nout + j]);
        fputc('\n', f);
    }
    if (fclose(f)) {
        rc_cli_error("sim: error writing %s", path);
        return RC_EXIT_FAIL;
    }
    return RC_EXIT_OK;
}

static void gp_label(FILE *f, const char *axis, const char *name, const char *unit)
{
    char buf[512];
    snprintf(buf, sizeof buf, *unit ? "%s [%s]" : "%s", name, unit);
    fprintf(f, "set %slabel ", axis);
    rc_plot_fputs_quoted(f, buf);
    fputc('\n', f);
}

/* The 2 x 2 figure: history (all periods), phase portrait and Poincaré section (the recorded
 * window), amplitude spectrum (the recorded window, log scale). Data inline. */
static void write_script(FILE *f, const sim_opts *o, const sim_run *r, const double *amp,
                         int len, const char *png)
{
    int first = r->nt - 1 - o->record * o->samples;
    const char *tu = rc_system_time_unit(r->sys);
    char title[512], verdict[64];
    if (r->cls.kind == RC_SIM_PERIODIC)
        snprintf(verdict, sizeof verdict, "period %d", r->cls.order);
    else
        snprintf(verdict, sizeof verdict, "%s", rc_sim_class_str(r->cls.kind));
    snprintf(title, sizeof title, "%s: %s, T_F = %.6g%s%s", rc_system_name(r->sys), verdict,
             r->TF, *tu ? " " : "", tu);
    double top = 0;
    for (int k = 1; k <= len / 2; k++)
        top = fmax(top, amp[k]);
    fprintf(f, "# gnuplot script written by ridecont sim; run it with: gnuplot THIS_FILE\n"
               "set terminal pngcairo size 1200,900 noenhanced\nset output ");
    rc_plot_fputs_quoted(f, png);
    fprintf(f, "\n$H << EOD\n");
    for (int i = 0; i < r->nt; i++)
        fprintf(f, "%.10g %.10g %.10g %.10g\n", r->t[i], yval(r, i), r->U[(size_t)i * r->n + r->ia],
                r->U[(size_t)i * r->n + r->ib]);
    fprintf(f, "EOD\n$S << EOD\n");
    for (int k = 1; k <= len / 2; k++)
        fprintf(f, "%.10g %.10g\n", k / (o->record * r->TF), fmax(amp[k], 1e-300));
    fprintf(f, "EOD\nset multiplot layout 2,2 title ");
    rc_plot_fputs_quoted(f, title);
    fprintf(f, "\nset grid\nunset key\nset title 'history'\n");
    gp_label(f, "x", "t", tu);
    gp_label(f, "y", yname(r), yunit(r));
    fprintf(f, "plot $H using 1:2 with lines lw 1 lc rgb '#1f77b4'\n");
    fprintf(f, "set title 'phase portrait (last %d forcing periods)'\nset xtics rotate by -30\n",
            o->record);
    gp_label(f, "x", rc_system_state_name(r->sys, r->ia), "");
    gp_label(f, "y", rc_system_state_name(r->sys, r->ib), "");
    fprintf(f, "plot $H every ::%d using 3:4 with lines lw 1 lc rgb '#1f77b4'\n", first);
    fprintf(f, "set title 'Poincaré section at t = k T_F (last %d)'\n"
               "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n", o->record);
    fprintf(f, "plot $H every %d::%d using 3:4 with points pt 7 ps 0.6 lc rgb '#d62728'\n",
            o->samples, first);
    /* eight decades below the largest line: the integration noise floor stays out of view */
    fprintf(f, "set title 'amplitude spectrum (last %d forcing periods)'\nset offsets 0, 0, 0, 0\n"
               "set logscale y\nset yrange [%.6g:*]\nset format y '%%g'\nset xtics norotate\n",
            o->record, top > 0 ? 1e-8 * top : 1e-300);
    char fu[64];
    snprintf(fu, sizeof fu, "1/%s", tu);
    gp_label(f, "x", "frequency", !strcmp(tu, "s") ? "Hz" : fu);
    gp_label(f, "y", "amplitude", yunit(r));
    fprintf(f, "plot $S using 1:2 with impulses lw 2 lc rgb '#2ca02c'\nunset multiplot\n");
}

static int on_path(const char *prog)
{
    const char *path = getenv("PATH");
    char buf[4096];
    while (path && *path) {
        size_t l = strcspn(path, ":");
        snprintf(buf, sizeof buf, "%.*s/%s", (int)l, path, prog);
        if (!access(buf, X_OK))
            return 1;
        path += l + (path[l] == ':');
    }
    return 0;
}

/* Writes the script to gp and, when gnuplot is on PATH, runs it (*drawn = 1). */
static int plot(const sim_opts *o, const sim_run *r, const double *amp, int len,
                const char *gp, const char *png, int *drawn)
{
    char *text = NULL;
    size_t tlen = 0;
    FILE *m = open_memstream(&text, &tlen);
    FILE *f = m ? fopen(gp, "w") : NULL;
    if (m)
        write_script(m, o, r, amp, len, png);
    int bad = !m || fclose(m) || !f || fputs(text, f) < 0;
    if ((f && fclose(f)) || bad) {
        free(text);
        rc_cli_error("sim: cannot write %s", gp);
        return RC_EXIT_FAIL;
    }
    *drawn = on_path("gnuplot");
    rc_error err;
    rc_error_clear(&err);
    int st = *drawn ? rc_gnuplot_run(NULL, text, &err) : RC_OK;
    free(text);
    if (st) {
        rc_cli_error("sim: %s (script %s)", err.msg, gp);
        return RC_EXIT_FAIL;
    }
    if (!*drawn && !o->quiet)
        printf("  no gnuplot on PATH: no figure (the script is %s)\n", gp);
    return RC_EXIT_OK;
}

int rc_cli_load_for_pars(rc_conf *conf, const char *const *sets, int nsets, rc_model **model)
{
    int code;
    *model = rc_cli_load_model(conf, sets, nsets, NULL, &code);
    if (!*model)
        return code;
    rc_system *sys = rc_model_system(*model);
    rc_error err;
    rc_error_clear(&err);
    /* the [run] keys and the run keys of --set are validated as `run` does, though the
     * caller uses none of them */
    rc_cont *c = rc_cont_create(sys);
    code = !c ? RC_EXIT_FAIL : rc_cli_apply_run_section(conf, c) ? RC_EXIT_INPUT : RC_EXIT_OK;
    if (!code && rc_conf_check_unused(conf, &err)) {
        rc_cli_error("%s", err.msg);
        code = RC_EXIT_INPUT;
    }
    for (int i = 0; !code && i < nsets; i++) {
        char key[256];
        const char *val;
        int st = rc_cli_set_par(sys, sets[i], key, sizeof key, &val);
        if (st < 0 || (st == 0 && rc_cli_apply_set(c, sets[i])))
            code = RC_EXIT_INPUT;
    }
    rc_cont_free(c);
    return code;
}

static int load(const sim_opts *o, rc_conf *conf, rc_model **model, sim_run *r)
{
    int code = rc_cli_load_for_pars(conf, o->sets, o->nsets, model);
    if (code)
        return code;
    rc_system *sys = rc_model_system(*model);
    rc_error err;
    rc_error_clear(&err);
    r->sys = sys;
    r->n = rc_system_dim(sys);
    r->nout = rc_system_nout(sys);
    r->npar = rc_system_npar(sys);
    r->p = rc_calloc((size_t)r->npar + 1, sizeof(double));
    if (!r->p)
        return RC_EXIT_FAIL;
    rc_system_get_pars(sys, r->p);
    if (o->from) {
        int type = 0, br = 0;
        if (rc_io_read_solution(o->from, o->label, &r->orbit, NULL, &type, &br, sys, &err)) {
            rc_cli_error("--label %d: %s", o->label, err.msg);
            return RC_EXIT_INPUT;
        }
        if (r->orbit->n != r->n) {
            rc_cli_error("--label %d: %s holds a fold-curve block there (the orbit and its null "
                         "vector, %d values a row), not an orbit of the %d states",
                         o->label, o->from, r->orbit->n, r->n);
            return RC_EXIT_INPUT;
        }
        if (r->orbit->kind != RC_PROBLEM_FORCED) {
            rc_cli_error("--label %d: %s holds a %s solution there, not a forced orbit",
                         o->label, o->from, rc_problem_name(r->orbit->kind));
            return RC_EXIT_INPUT;
        }
        apply_orbit_pars(o, r);
    }
    return choose_columns(o, r) ? RC_EXIT_INPUT : RC_EXIT_OK;
}

static int report(const sim_opts *o, sim_run *r, const char *cmd)
{
    char hpath[4400], gp[4400], png[4400];
    snprintf(hpath, sizeof hpath, "%s/h.%s", o->dir, o->name);
    snprintf(gp, sizeof gp, "%s/h.%s.gp", o->dir, o->name);
    snprintf(png, sizeof png, "%s", o->out_png ? o->out_png : "");
    if (!o->out_png)
        snprintf(png, sizeof png, "%s/h.%s.png", o->dir, o->name);
    struct stat st;
    if (!o->force && !stat(hpath, &st)) {
        rc_cli_error("sim: %s exists (--force replaces it)", hpath);
        return RC_EXIT_INPUT;
    }
    if (rc_mkdirs(o->dir)) {
        rc_cli_error("sim: cannot create the output directory %s", o->dir);
        return RC_EXIT_FAIL;
    }
    int len = 0;
    double *amp = spectrum(o, r, &len);
    if (!amp) {
        rc_cli_error("sim: no spectrum (out of memory or no FFT plan)");
        return RC_EXIT_FAIL;
    }
    int drawn = 0, code = write_history(o, r, hpath, cmd);
    if (!code && o->plot)
        code = plot(o, r, amp, len, gp, png, &drawn);
    if (!code && !o->quiet) {
        print_lines(o, r, amp, len);
        printf("  files: %s%s%s%s%s\n", hpath, o->plot ? " " : "", o->plot ? gp : "",
               drawn ? " " : "", drawn ? png : "");
    }
    free(amp);
    return code;
}

int rc_cli_sim(int argc, char **argv)
{
    sim_opts o = {.dir = ".", .periods = 600, .record = 64, .samples = 32, .plot = 1,
                  .tol = RC_SIM_CLASSIFY_TOL_DEFAULT, .rtol = 0};
    if (parse_args(argc, argv, &o))
        return RC_EXIT_INPUT;
    rc_conf *conf = rc_cli_read_conf(o.ini);
    if (!conf)
        return RC_EXIT_INPUT;
    rc_model *model = NULL;
    sim_run r = {0};
    int code = load(&o, conf, &model, &r);
    if (!code)
        code = integrate(&o, &r);
    if (!code)
        code = classify(&o, &r);
    char cmd[2048];
    size_t len = (size_t)snprintf(cmd, sizeof cmd, "command: ridecont sim");
    for (int i = 1; i < argc && len < sizeof cmd - 2; i++)
        len += (size_t)snprintf(cmd + len, sizeof cmd - len, " %s", argv[i]);
    if (!code && !o.quiet) {
        const char *tu = rc_system_time_unit(r.sys);
        printf("ridecont sim: %s, %d forcing periods of %.6g%s%s from %s", rc_system_name(r.sys),
               o.periods, r.TF, *tu ? " " : "", tu, o.from ? o.from : "rest");
        if (o.from)
            printf(" label %d", o.label);
        printf(o.perturb != 0 ? ", perturbed by %g\n" : "\n", o.perturb);
        print_result(&o, &r);
    }
    if (!code)
        code = report(&o, &r, cmd);
    free(r.p);
    free(r.t);
    free(r.U);
    free(r.Y);
    free(r.scale);
    rc_sol_free(r.orbit);
    rc_model_free(model);
    rc_conf_free(conf);
    return code;
}
