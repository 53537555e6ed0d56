/* cli — `ridecont optimize FILE.ini [-j N] [--out DIR] [--quiet]`: design optimisation
 * (study.h, "design optimisation"). Every batch of designs the optimiser asks for is a family
 * (DIR/evals/bNNNN.ini, combine = list) run by the local process pool, so a population is
 * evaluated in parallel; DIR/history.csv lists every evaluation, DIR/final holds the start and
 * the best design re-run side by side, DIR/optimize.png compares their branches. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "family.h"

typedef struct opt_ctx {
    rc_optim *o;
    const char *out;
    char model[4096];
    int jobs, quiet, batch, nevals;
    FILE *history, *msg;
    rc_error err;
} opt_ctx;

/* writes DIR/evals/bNNNN.ini (or the name given) for m designs; returns 0 */
static int write_batch(opt_ctx *c, const double *x, int m, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return RC_ERR(&c->err, RC_ERR_IO, "%s: cannot write", path);
    fprintf(f, "; designs asked for by ridecont optimize\n[family]\nmodel = %s\ncombine = list\n",
            c->model);
    for (int i = 0; i < rc_optim_nsets(c->o); i++) { /* NAME=VALUE, the same in each member */
        const char *a = rc_optim_set(c->o, i);
        fprintf(f, "%.*s =", (int)strcspn(a, "="), a);
        for (int k = 0; k < m; k++)
            fprintf(f, "%s %s", k ? "," : "", strchr(a, '=') + 1);
        fputc('\n', f);
    }
    for (int i = 0; i < rc_optim_ndesign(c->o); i++) {
        fprintf(f, "%s =", rc_optim_design(c->o, i, NULL, NULL, NULL));
        for (int k = 0; k < m; k++)
            fprintf(f, "%s %.10g", k ? "," : "", x[(size_t)k * rc_optim_ndesign(c->o) + i]);
        fputc('\n', f);
    }
    return fclose(f) ? RC_ERR(&c->err, RC_ERR_IO, "%s: cannot write", path) : RC_OK;
}

/* runs the family in path into dir with the local engine; the study (caller frees) or NULL */
static rc_study *run_batch(opt_ctx *c, const char *path, const char *dir)
{
    rc_conf *conf = rc_conf_read(path, &c->err);
    rc_study *s = conf ? rc_study_read(conf, &c->err) : NULL;
    rc_conf_free(conf);
    if (!s)
        return NULL;
    family fm = {0};
    fm.study = s;
    fm.out = dir;
    fm.jobs = c->jobs;
    fm.quiet = 1;
    fm.msg = c->msg;
    int n = rc_study_size(s);
    fm.todo = rc_calloc((size_t)n, 1);
    for (int k = 0; fm.todo && k < n; k++)
        fm.ntodo += fm.todo[k] = rc_study_member_state(s, dir, k) == RC_STUDY_PENDING;
    int code = !fm.todo || rc_mkdirs(dir) ? RC_EXIT_FAIL : rc_family_local(&fm, path);
    free(fm.todo);
    if (code) {
        RC_ERR(&c->err, RC_ERR_IO, "%s: the designs could not be run", dir);
        rc_study_free(s);
        return NULL;
    }
    return s;
}

static void history_row(opt_ctx *c, const char *dir, const double *x, const rc_optim_eval *e)
{
    fprintf(c->history, "%d,%s", ++c->nevals, dir);
    for (int i = 0; i < rc_optim_ndesign(c->o); i++)
        fprintf(c->history, ",%.10g", x[i]);
    if (e->ok)
        fprintf(c->history, ",ok,%.8g,%.6g,%.6g,%.6g,%d,%s\n", e->objective, e->fold, e->unstable,
                e->limit, e->nlp, rc_optim_feasible(c->o, e) ? "yes" : "no");
    else
        fprintf(c->history, ",failed,,,,,,no\n");
    fflush(c->history);
}

/* the optimiser's callback: m designs as one family */
static int evaluate(const double *x, int m, rc_optim_eval *out, void *ctx)
{
    opt_ctx *c = ctx;
    char path[4200], dir[4200], mdir[4300], bfile[4400];
    c->batch++;
    snprintf(path, sizeof path, "%s/evals/b%04d.ini", c->out, c->batch);
    snprintf(dir, sizeof dir, "%s/evals/b%04d", c->out, c->batch);
    rc_study *s = write_batch(c, x, m, path) ? NULL : run_batch(c, path, dir);
    if (!s)
        return c->err.status ? c->err.status : RC_ERR_IO;
    for (int k = 0; k < m; k++) {
        rc_study_member_dir(s, dir, k, mdir, sizeof mdir);
        snprintf(bfile, sizeof bfile, "%s/b.run", mdir);
        rc_error e2;
        rc_error_clear(&e2);
        if (rc_study_member_state(s, dir, k) != RC_STUDY_OK ||
            rc_optim_measure(c->o, bfile, &out[k], &e2))
            out[k].ok = 0;
        history_row(c, mdir, x + (size_t)k * rc_optim_ndesign(c->o), &out[k]);
    }
    if (!c->quiet)
        fprintf(c->msg, "optimize: batch %d: %d design%s, %d evaluations so far\n", c->batch, m,
                m > 1 ? "s" : "", c->nevals);
    rc_study_free(s);
    return RC_OK;
}

static void report(opt_ctx *c, const char *what, const double *x, const rc_optim_eval *e)
{
    printf("  %-6s", what);
    for (int i = 0; i < rc_optim_ndesign(c->o); i++)
        printf(" %s = %-11.6g", rc_optim_design(c->o, i, NULL, NULL, NULL), x[i]);
    if (e->ok)
        printf(" objective %.6g; folds %d (width %.4g), unstable %.4g, limit excess %.4g: %s\n",
               e->objective, e->nlp, e->fold, e->unstable, e->limit,
               rc_optim_feasible(c->o, e) ? "feasible" : "infeasible");
    else
        printf(" the run failed\n");
}

/* re-runs the start and the best design side by side in DIR/final and plots both branches */
static void final_plot(opt_ctx *c, const double *x0, const double *xb, const char *ycol)
{
    int n = rc_optim_ndesign(c->o);
    double *x = rc_calloc((size_t)2 * n, sizeof *x);
    if (!x)
        return;
    memcpy(x, x0, (size_t)n * sizeof *x);
    memcpy(x + n, xb, (size_t)n * sizeof *x);
    char path[4200], dir[4200], b0[4400], b1[4400], png[4200];
    snprintf(path, sizeof path, "%s/final.ini", c->out);
    snprintf(dir, sizeof dir, "%s/final", c->out);
    rc_study *s = write_batch(c, x, 2, path) ? NULL : run_batch(c, path, dir);
    free(x);
    if (!s) {
        rc_cli_error("optimize: %s", c->err.msg);
        return;
    }
    snprintf(b0, sizeof b0, "%s/m0001/b.run", dir);
    snprintf(b1, sizeof b1, "%s/m0002/b.run", dir);
    snprintf(png, sizeof png, "%s/optimize.png", c->out);
    rc_plot *pl = rc_plot_create();
    char title[256];
    snprintf(title, sizeof title, "%s: the start (m0001) and the optimum (m0002)", ycol);
    int st = !pl || rc_plot_add_branch_file(pl, b0) || rc_plot_set_legend(pl, "start (m0001)") ||
             rc_plot_add_branch_file(pl, b1) || rc_plot_set_legend(pl, "optimum (m0002)") ||
             rc_plot_add_y(pl, ycol) || rc_plot_set_title(pl, title) ||
             rc_plot_set_output(pl, png);
    if (!st && getenv("RIDECONT_GNUPLOT"))
        rc_plot_set_gnuplot(pl, getenv("RIDECONT_GNUPLOT"));
    if (st || rc_plot_render(pl))
        rc_cli_error("optimize: no plot: %s", pl ? rc_plot_errmsg(pl) : "out of memory");
    else if (!c->quiet)
        printf("  plot: %s (branches in %s/m0001, m0002)\n", png, dir);
    rc_plot_free(pl);
    rc_study_free(s);
}

static int parse(int argc, char **argv, opt_ctx *c, const char **file)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if ((!strcmp(a, "-j") || !strcmp(a, "--jobs")) && i + 1 < argc) {
            if (rc_family_jobs("optimize", argv[++i], &c->jobs))
                return RC_EXIT_INPUT;
        } else if (!strcmp(a, "--out") && i + 1 < argc)
            c->out = argv[++i];
        else if (!strcmp(a, "--quiet") || !strcmp(a, "-q"))
            c->quiet = 1;
        else if (a[0] == '-' || *file) {
            rc_cli_error("optimize: %s '%s'", a[0] == '-' ? "unknown option" : "a second file", a);
            return RC_EXIT_INPUT;
        } else
            *file = a;
    }
    if (!*file) {
        rc_cli_error("optimize: no file (usage: ridecont optimize FILE.ini [-j N] [--out DIR])");
        return RC_EXIT_INPUT;
    }
    return RC_EXIT_OK;
}

int rc_cli_optimize(int argc, char **argv)
{
    opt_ctx c = {0};
    const char *file = NULL;
    c.jobs = (int)sysconf(_SC_NPROCESSORS_ONLN);
    c.jobs = c.jobs < 1 ? 1 : c.jobs;
    int code = parse(argc, argv, &c, &file);
    if (code)
        return code;
    rc_conf *conf = rc_conf_read(file, &c.err);
    if (conf && (c.o = rc_optim_read(conf, &c.err)) && rc_conf_check_unused(conf, &c.err)) {
        rc_optim_free(c.o);
        c.o = NULL;
    }
    rc_conf_free(conf);
    if (!c.o) {
        rc_cli_error("%s", c.err.msg);
        return RC_EXIT_INPUT;
    }
    char outbuf[4096], hpath[4200], edir[4200];
    if (!c.out) {
        const char *b = strrchr(file, '/');
        b = b ? b + 1 : file;
        snprintf(outbuf, sizeof outbuf, "%.*s.optimize", (int)strcspn(b, "."), b);
        c.out = outbuf;
    }
    /* the batches' family files name the model by an absolute path */
    const char *m = rc_optim_model(c.o);
    char cwd[2048];
    if (m[0] == '/' || !getcwd(cwd, sizeof cwd))
        snprintf(c.model, sizeof c.model, "%s", m);
    else
        snprintf(c.model, sizeof c.model, "%s/%s", cwd, m);
    snprintf(edir, sizeof edir, "%s/evals", c.out);
    snprintf(hpath, sizeof hpath, "%s/history.csv", c.out);
    if (access(c.model, R_OK)) {
        rc_cli_error("optimize: the model %s cannot be read", c.model);
        rc_optim_free(c.o);
        return RC_EXIT_INPUT;
    }
    if (rc_mkdirs(edir) || !(c.history = fopen(hpath, "w"))) {
        rc_cli_error("optimize: cannot write in %s", c.out);
        rc_optim_free(c.o);
        return RC_EXIT_FAIL;
    }
    if (!getenv("OMP_NUM_THREADS"))
        setenv("OMP_NUM_THREADS", "1", 1); /* the members run side by side */
    c.msg = stderr;
    int n = rc_optim_ndesign(c.o);
    fprintf(c.history, "eval,dir");
    for (int i = 0; i < n; i++)
        fprintf(c.history, ",%s", rc_optim_design(c.o, i, NULL, NULL, NULL));
    fprintf(c.history, ",status,objective,fold,unstable,limit,LP,feasible\n");
    double *best = rc_calloc((size_t)n, sizeof *best), *x0 = rc_calloc((size_t)n, sizeof *x0);
    rc_optim_eval eb, e0;
    int nev = 0;
    int st = best && x0 ? rc_optim_run(c.o, evaluate, &c, best, &eb, &e0, &nev, &c.err) : RC_ERR_NOMEM;
    fclose(c.history);
    if (st) {
        rc_cli_error("optimize: %s", c.err.msg);
        code = RC_EXIT_FAIL;
    } else {
        for (int i = 0; i < n; i++)
            rc_optim_design(c.o, i, NULL, NULL, &x0[i]);
        if (!c.quiet) {
            printf("ridecont optimize: %d evaluations (history: %s)\n", nev, hpath);
            report(&c, "start", x0, &e0);
            report(&c, "best", best, &eb);
        }
        final_plot(&c, x0, best, rc_optim_objective(c.o));
        code = rc_optim_feasible(c.o, &eb) ? RC_EXIT_OK : RC_EXIT_FAIL;
        if (code)
            rc_cli_error("optimize: no design met the constraints");
    }
    free(best);
    free(x0);
    rc_optim_free(c.o);
    return code;
}
