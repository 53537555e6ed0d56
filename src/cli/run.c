/* cli — `ridecont run`. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>
#include <limits.h>

#include "cli.h"


typedef struct special {
    int lab, type, pt, br;
    double par, par2, l2, mu; /* par2: the free parameter of a fold curve */
    int stable;
} special;

typedef struct run_ctx {
    rc_cont *c;
    const rc_system *sys;
    rc_output *out;
    const char *dir, *name;
    int mode, quiet, verbose, tty;
    double t0, last;
    special *sp; /* nsp special points (capsp allocated) */
    int nsp, capsp, npts, mx, failed;
    char mxreason[1024], note[1024];
    int ninacc, worst_pt; /* points above MESH_TOL that the mesh could not follow */
    int nmult;            /* points whose multipliers are not trusted (RC_INACCURATE_MULT) */
    double worst_err;
    rc_error err;
    int progress_shown;
    int last_label;  /* largest label the library gave so far */
    int signal_at;   /* RIDECONT_TEST_SIGNAL: raise SIGTERM/SIGINT at this point (0: never) */
    int signal_test; /* which one */
    int stop_label;  /* the label the interrupted run ended with (0: none) */
    int nbr;         /* branches run (branches = all: more than one) */
    int nbr_failed;  /* of those, branches after the first that failed or ended at MX */
    int sub_status;  /* the status of the last branch after the first that failed */
} run_ctx;

/* SIGINT or SIGTERM received (its number; 0: none). A signal handler gets no context, so this
 * flag is the command's one piece of static state; the library never sees signals: the
 * callback below ends the run at the next completed point. */
static volatile sig_atomic_t stop_signal;

static void on_signal(int sig) { stop_signal = sig; }

/* SA_RESETHAND: a second Ctrl-C kills at once, as without ridecont's handler. The previous
 * actions go to old[2] for restore_signals (a family runs members in one process). */
static void catch_signals(struct sigaction old[2])
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &sa, &old[0]);
    sigaction(SIGTERM, &sa, &old[1]);
}

/* After the run: the previous actions again. A signal received stays recorded, so a later run
 * in the same process (a family's next member) ends at once, as interrupted. */
static void restore_signals(const struct sigaction old[2])
{
    sigaction(SIGINT, &old[0], NULL);
    sigaction(SIGTERM, &old[1], NULL);
}

/* RIDECONT_TEST_SIGNAL=N[:INT]: the run raises SIGTERM (or SIGINT) on itself just before it
 * writes point N, so tests interrupt it at an exact point. */
static int test_signal_hook(run_ctx *r)
{
    const char *e = getenv("RIDECONT_TEST_SIGNAL");
    if (!e || !*e)
        return 0;
    char *end;
    long n = strtol(e, &end, 10);
    if (n < 1 || (*end && strcmp(end, ":INT") && strcmp(end, ":TERM"))) {
        rc_cli_error("RIDECONT_TEST_SIGNAL=%s: expected N, N:INT or N:TERM", e);
        return -1;
    }
    r->signal_at = (int)n;
    r->signal_test = strcmp(end, ":INT") ? SIGTERM : SIGINT;
    return 0;
}

/* A name that goes into file names and the files' header lines: a control character (a
 * newline would start a new row) is refused. */
static int check_name(const char *what, const char *v)
{
    if (!*v) {
        rc_cli_error("%s '': the name is empty", what);
        return -1;
    }
    for (const unsigned char *q = (const unsigned char *)v; *q; q++)
        if (*q < 0x20 || *q == 0x7f) {
            rc_cli_error("%s: control character 0x%02x in the name (not allowed in names)",
                         what, *q);
            return -1;
        }
    return 0;
}

static void clear_progress(run_ctx *r)
{
    if (r->progress_shown) {
        fprintf(stderr, "\r%*s\r", 79, "");
        r->progress_shown = 0;
    }
}

static void progress(run_ctx *r, const rc_point *p)
{
    if (!r->tty || r->quiet)
        return;
    double t = rc_monotonic_seconds();
    if (t - r->last < 0.1 && p->type == RC_PT_NONE)
        return;
    r->last = t;
    char spc[128] = "";
    int counts[RC_PT_UNLOCATED + RC_PT_COUNT] = {0};
    for (int i = 0; i < r->nsp; i++)
        counts[r->sp[i].type]++;
    size_t len = 0;
    for (int ty = RC_PT_LP; ty < RC_PT_UNLOCATED + RC_PT_COUNT && len < sizeof spc - 16; ty++)
        if (counts[ty])
            len += (size_t)snprintf(spc + len, sizeof spc - len, " %s %d", rc_point_type_str(ty),
                                    counts[ty]);
    const char *pn = p->icp >= 0 ? rc_system_par_name(r->sys, p->icp) : "-";
    fprintf(stderr, "\r  point %6d  %s = %-12.6g%s  %6.1f s   ", p->pt, pn,
            p->icp >= 0 ? p->par[p->icp] : 0.0, spc, t - r->t0);
    r->progress_shown = 1;
}

static int on_point(const rc_point *pt, void *ctx)
{
    run_ctx *r = ctx;
    if (r->signal_at && r->npts + 1 == r->signal_at)
        raise(r->signal_test);
    /* after SIGINT/SIGTERM: this point is the last one, stored with a label (restartable); the
     * flag is read once, so a signal arriving meanwhile waits for the next point */
    int stopping = stop_signal != 0;
    rc_point last;
    const rc_point *p = pt;
    if (stopping && pt->label == 0) {
        last = *pt;
        last.label = r->last_label + 1;
        last.type = RC_PT_EP;
        p = &last;
    }
    if (p->label > r->last_label)
        r->last_label = p->label;
    if (!r->out) {
        if (rc_mkdirs(r->dir)) {
            RC_ERR(&r->err, RC_ERR_IO, "cannot create the output directory %s: %s", r->dir,
                   strerror(errno));
            r->failed = 1;
            return 1;
        }
        r->out = rc_output_open(r->dir, r->name, rc_cont_system(r->c), r->c, r->mode, &r->err);
        if (!r->out) {
            r->failed = 1;
            return 1;
        }
        rc_output_set_note(r->out, r->note);
        if (*rc_output_notice(r->out)) {
            clear_progress(r);
            fprintf(stderr, "ridecont: %s\n", rc_output_notice(r->out));
        }
    }
    if (rc_output_point(r->out, p)) {
        rc_error_copy(&r->err, (const rc_error *)r->out);
        r->failed = 1;
        return 1;
    }
    r->npts++;
    double pv = p->icp >= 0 ? p->par[p->icp] : NAN;
    if (p->type != RC_PT_NONE && r->nsp == r->capsp) {
        int cap = r->capsp ? 2 * r->capsp : 64;
        special *ns = realloc(r->sp, sizeof *ns * (size_t)cap);
        if (!ns) {
            RC_ERR(&r->err, RC_ERR_NOMEM, "out of memory");
            r->failed = 1;
            return 1;
        }
        r->sp = ns;
        r->capsp = cap;
    }
    if (p->type != RC_PT_NONE) {
        special *s = &r->sp[r->nsp++];
        s->lab = rc_output_label(r->out, p->label);
        s->type = p->type;
        s->pt = p->pt;
        s->br = rc_output_branch(r->out, p->br);
        s->par = pv;
        s->par2 = rc_cont_fold_parameter(r->c) >= 0 ? p->par[rc_cont_fold_parameter(r->c)] : NAN;
        s->l2 = p->l2;
        s->mu = p->mu;
        s->stable = p->stable;
        if (r->tty && !r->quiet && p->type != RC_PT_EP && p->type != RC_PT_MX) {
            clear_progress(r);
            fprintf(stderr, "  %s at %s = %.8g (label %d)\n", rc_point_type_str(p->type),
                    rc_system_par_name(r->sys, p->icp), pv, s->lab);
        }
    }
    r->nmult += (p->inaccurate & RC_INACCURATE_MULT) != 0;
    if (p->inaccurate & RC_INACCURATE_ERR) {
        if (!r->ninacc++ || p->err > r->worst_err) {
            r->worst_err = p->err;
            r->worst_pt = p->pt;
        }
    }
    if (p->type == RC_PT_MX) {
        r->mx = 1;
        snprintf(r->mxreason, sizeof r->mxreason, "%s", p->reason);
    }
    if (r->verbose) {
        clear_progress(r);
        printf("  %6d %s %4d  %.10g  L2 %.6g  %s  MU %.6g  (%d iterations)\n", p->pt,
               rc_point_type_str(p->type), rc_output_label(r->out, p->label), pv, p->l2,
               p->stable ? "stable" : "unstable", p->mu, p->iters);
    }
    progress(r, p);
    if (stopping) {
        r->stop_label = rc_output_label(r->out, p->label);
        return 1;
    }
    return 0;
}

/* The end of an interrupted run: the reason in the d-file and on stderr; exit 128 + signal. */
static int interrupted(run_ctx *r)
{
    int sig = stop_signal;
    const char *name = sig == SIGINT ? "SIGINT" : "SIGTERM";
    char msg[512];
    if (r->stop_label > 0)
        snprintf(msg, sizeof msg, "interrupted by %s after point %d; restart with --restart %d",
                 name, r->npts, r->stop_label);
    else
        snprintf(msg, sizeof msg, "interrupted by %s after point %d", name, r->npts);
    clear_progress(r);
    if (r->out && rc_output_comment(r->out, msg))
        rc_cli_error("%s", rc_output_errmsg(r->out));
    rc_cli_error("%s", msg);
    return 128 + sig;
}

/* The starting parameters after the --set values (the restart's or the file's otherwise),
 * checked against the model's conditions as the file's own values were: a --set value out of
 * range is bad input, not a failing right-hand side. */
static int check_start_parameters(rc_model *model, const rc_sol *rsol, const char *const *sets,
                                  int nsets)
{
    rc_vehicle *v = rc_model_vehicle(model);
    if (!v)
        return RC_OK;
    const rc_system *sys = rc_model_system(model);
    double *p = rc_calloc((size_t)rc_system_npar(sys) + 1, sizeof(double));
    if (!p) {
        rc_cli_error("out of memory");
        return RC_ERR_NOMEM;
    }
    if (rsol)
        memcpy(p, rsol->par, sizeof(double) * (size_t)rc_system_npar(sys));
    else
        rc_system_get_pars(sys, p);
    for (int i = 0; i < nsets; i++) {
        char key[256];
        const char *eq = strchr(sets[i], '=');
        snprintf(key, sizeof key, "%.*s", eq ? (int)(eq - sets[i]) : 0, sets[i]);
        int ip = rc_cont_is_key(key) ? -1 : rc_system_find_par(sys, key);
        if (ip >= 0)
            p[ip] = strtod(eq + 1, NULL); /* a number: rc_cont_set accepted it */
    }
    rc_error err;
    rc_error_clear(&err);
    int st = rc_vehicle_check_parameters(v, p, &err);
    if (st)
        rc_cli_error("%s", err.msg);
    free(p);
    return st;
}

/* memory_limit: "N%" of the physical memory, or a size with K, M, G or T (powers of 1024). */
static int parse_memory_limit(const char *v, double *bytes)
{
    char *end;
    errno = 0;
    double x = strtod(v, &end);
    if (end == v || errno || !(x > 0) || !isfinite(x))
        return -1;
    while (*end == ' ')
        end++;
    double phys = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGESIZE);
    const char *units = "KMGT";
    const char *u = *end ? strchr(units, toupper((unsigned char)*end)) : NULL;
    if (*end == '%' && !end[1] && x <= 100)
        *bytes = x / 100 * phys;
    else if (u && (!end[1] || ((end[1] == 'B' || end[1] == 'b') && !end[2])))
        *bytes = x * pow(1024, (double)(u - units + 1));
    else
        return -1;
    return 0;
}

/* The run's estimated memory against memory_limit ([run] or --set; default a quarter of the
 * physical memory, as the machine is usually shared): a run that would not fit is refused
 * before anything is allocated. */
static int check_memory(rc_conf *conf, const char *const *sets, int nsets, rc_cont *c)
{
    const char *v = "25%", *where = "the default";
    char wbuf[4200];
    rc_conf_sec *run = rc_conf_find(conf, "run", NULL);
    rc_conf_kv *kv = run ? rc_conf_get(run, "memory_limit") : NULL;
    if (kv) {
        v = kv->value;
        snprintf(wbuf, sizeof wbuf, "%s:%d: [run]: memory_limit", conf->path, kv->line);
        where = wbuf;
    }
    for (int i = 0; i < nsets; i++)
        if (!strncasecmp(sets[i], "memory_limit=", 13)) {
            v = sets[i] + 13;
            where = "--set memory_limit";
        }
    double limit;
    if (parse_memory_limit(v, &limit)) {
        rc_cli_error("%s = '%s': expected a size such as 4G or 512M, or a share of the physical "
                     "memory such as 50%%",
                     where, v);
        return RC_EXIT_INPUT;
    }
    double need = (double)rc_cont_memory_estimate(c);
    if (need <= limit)
        return RC_EXIT_OK;
    rc_cli_error("the run would need about %.3g GiB of memory (estimated from NTST, NCOL and "
                 "the number of states), more than the limit of %.3g GiB (%s = %s); lower NTST "
                 "or raise memory_limit",
                 need / 1073741824.0, limit / 1073741824.0, where, v);
    return RC_EXIT_INPUT;
}

/* After a failed run: the model's own reason, which the engine's message does not carry. */
static void model_failure(rc_model *model)
{
    const char *why = rc_vehicle_failure(rc_model_vehicle(model));
    if (why && *why)
        rc_cli_error("the model's last failed evaluation: %s", why);
}

static void summary(run_ctx *r)
{
    clear_progress(r);
    if (r->quiet)
        return;
    const char *pn = rc_cont_parameter(r->c) >= 0
                         ? rc_system_par_name(r->sys, rc_cont_parameter(r->c))
                         : "(none)";
    int ifold = rc_cont_fold_parameter(r->c);
    const char *fn = ifold >= 0 ? rc_system_par_name(r->sys, ifold) : "";
    printf("ridecont: %s, %s, continued in %s%s%s%s: %d points in %.2f s\n",
           rc_system_name(r->sys), rc_problem_name(rc_cont_problem(r->c)), pn,
           ifold >= 0 ? " (locus, " : "", fn, ifold >= 0 ? " free)" : "", r->npts,
           rc_monotonic_seconds() - r->t0);
    if (r->out)
        printf("  files: %s %s %s\n", rc_output_path(r->out, 'b'), rc_output_path(r->out, 's'),
               rc_output_path(r->out, 'd'));
    if (r->nbr > 1)
        printf("  %d branches (branches = all)\n", r->nbr);
    printf("  %s%4s %-3s%6s %16s", r->nbr > 1 ? "  BR" : "", "LAB", "TY", "PT", pn);
    if (ifold >= 0)
        printf(" %16s", fn);
    printf(" %14s %8s %12s\n", "L2", "STAB", "MU");
    for (int i = 0; i < r->nsp; i++) {
        const special *s = &r->sp[i];
        if (r->nbr > 1)
            printf("  %4d", s->br);
        printf("%s%4d %-3s%6d %16.9g", r->nbr > 1 ? "" : "  ", s->lab,
               rc_point_type_str(s->type), s->pt, s->par);
        if (ifold >= 0)
            printf(" %16.9g", s->par2);
        printf(" %14.6g %8s %12.6g\n", s->l2, s->stable ? "stable" : "unstable", s->mu);
    }
    if (r->mx)
        printf("  the branch ended at an MX point: %s\n", r->mxreason);
}

/* Runs one branch b into r's files (the tree's branches share them: their branch numbers
 * and labels go on). Returns rc_cont_step's last status. */
static int run_one_branch(run_ctx *r, rc_cont *b)
{
    r->c = b;
    r->mx = 0;
    int st = stop_signal ? RC_STOPPED : rc_cont_start(b);
    while (st == RC_OK)
        st = rc_cont_step(b); /* after a signal, on_point stops at the next point */
    r->nbr++;
    return st;
}

/* Runs c and then (branches = all) every branch the tree hands out. A later branch that
 * cannot start or ends at MX is reported with where it comes from and counted; the others
 * are still run. Returns the first branch's status, or RC_STOPPED when a signal or a write
 * failure stopped any branch, or the tree's error. */
static int run_branches(run_ctx *r, rc_cont *c, rc_cont_tree *tree)
{
    int st = run_one_branch(r, c), mx = r->mx;
    char mxreason[sizeof r->mxreason];
    snprintf(mxreason, sizeof mxreason, "%s", r->mxreason);
    rc_cont *b;
    while (st != RC_STOPPED && !r->failed && (b = rc_cont_tree_next(tree))) {
        int br = 0, from_br = 0, type = 0;
        double at = 0;
        rc_cont_tree_origin(tree, &br, &from_br, &type, &at);
        int sb = run_one_branch(r, b);
        if (sb == RC_STOPPED) {
            st = sb;
            break;
        }
        if (sb < 0 || r->mx) {
            clear_progress(r);
            /* the numbers as written (an appended run's go on after the file's) */
            if (r->out) {
                br = rc_output_branch(r->out, br);
                from_br = rc_output_branch(r->out, from_br);
            }
            rc_cli_error("branch %d (from the %s at %s = %.9g of branch %d)%s: %s", br,
                         rc_point_type_str(type), rc_system_par_name(r->sys, rc_cont_parameter(c)),
                         at, from_br, r->mx ? " ended at an MX point" : "",
                         r->mx ? r->mxreason : rc_cont_errmsg(b));
            r->nbr_failed++;
            r->sub_status = r->mx ? RC_ENDED_MX : sb;
        }
    }
    r->c = c;
    r->mx = mx; /* the first branch's MX decides the exit status with it */
    snprintf(r->mxreason, sizeof r->mxreason, "%s", mxreason);
    if (rc_cont_tree_status(tree) < 0) {
        RC_ERR(&r->err, rc_cont_tree_status(tree), "%s", rc_cont_tree_errmsg(tree));
        r->failed = 1;
    }
    return st;
}

static int run_command(int argc, char **argv, const char **sets);

int rc_cli_run(int argc, char **argv)
{
    /* no more --set options than arguments */
    const char **sets = rc_calloc((size_t)argc + 1, sizeof *sets);
    if (!sets) {
        rc_cli_error("out of memory");
        return RC_EXIT_FAIL;
    }
    int code = run_command(argc, argv, sets);
    free(sets);
    return code;
}

static int run_command(int argc, char **argv, const char **sets)
{
    const char *ini = NULL, *dir = ".", *name = NULL, *from = NULL;
    int nsets = 0, restart = -1, force = 0, quiet = 0, verbose = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (!strcmp(a, "--set") && more)
            sets[nsets++] = argv[++i];
        else if (!strncmp(a, "--set=", 6))
            sets[nsets++] = a + 6;
        else if (!strcmp(a, "--out") && more)
            dir = argv[++i];
        else if (!strcmp(a, "--name") && more)
            name = argv[++i];
        else if (!strcmp(a, "--from") && more)
            from = argv[++i];
        else if (!strcmp(a, "--restart") && more) {
            if (rc_io_parse_label(argv[++i], &restart)) {
                rc_cli_error("--restart %s: expected a label number (1 to %d)", argv[i], INT_MAX);
                return RC_EXIT_INPUT;
            }
        } else if (!strcmp(a, "--force"))
            force = 1;
        else if (!strcmp(a, "--quiet") || !strcmp(a, "-q"))
            quiet = 1;
        else if (!strcmp(a, "--verbose") || !strcmp(a, "-v"))
            verbose = 1;
        else if (a[0] == '-') {
            rc_cli_error("run: unknown option '%s'%s", a,
                         (!strcmp(a, "--set") || !strcmp(a, "--out") || !strcmp(a, "--name") ||
                          !strcmp(a, "--restart") || !strcmp(a, "--from"))
                             ? " (it needs a value)"
                             : "");
            return RC_EXIT_INPUT;
        } else if (!ini)
            ini = a;
        else {
            rc_cli_error("run: more than one constants file ('%s', '%s')", ini, a);
            return RC_EXIT_INPUT;
        }
    }
    if (!ini) {
        rc_cli_error("run: no constants file (usage: ridecont run FILE.ini [options])");
        return RC_EXIT_INPUT;
    }
    if (from && restart < 0) {
        rc_cli_error("--from needs --restart LABEL");
        return RC_EXIT_INPUT;
    }
    char stem[256];
    if (!name) {
        const char *b = strrchr(ini, '/');
        b = b ? b + 1 : ini;
        snprintf(stem, sizeof stem, "%.*s", (int)strcspn(b, "."), b);
        name = stem;
    }
    if (check_name("--name", name) || check_name("--out", dir))
        return RC_EXIT_INPUT;
    if (strchr(name, '/')) {
        rc_cli_error("--name '%s': a name must be non-empty and contain no '/'", name);
        return RC_EXIT_INPUT;
    }

    rc_error err;
    rc_error_clear(&err);
    rc_conf *conf = rc_conf_read(ini, &err);
    if (!conf) {
        rc_cli_error("%s", err.msg);
        return RC_EXIT_INPUT;
    }
    int code;
    rc_model *model = rc_cli_load_model(conf, sets, nsets, NULL, &code);
    if (!model) {
        rc_conf_free(conf);
        return code;
    }
    rc_system *sys = rc_model_system(model);
    rc_cont *c = rc_cont_create(sys);
    run_ctx *r = rc_calloc(1, sizeof *r);
    rc_sol *rsol = NULL, *rtan = NULL;
    rc_cont_tree *tree = NULL;
    if (!c || !r) {
        rc_cli_error("out of memory");
        code = RC_EXIT_FAIL;
        goto out;
    }
    if (rc_cli_apply_run_section(conf, c)) {
        code = RC_EXIT_INPUT;
        goto out;
    }
    if (rc_conf_check_unused(conf, &err)) {
        rc_cli_error("%s", err.msg);
        code = RC_EXIT_INPUT;
        goto out;
    }
    for (int i = 0; i < nsets; i++)
        if (strncasecmp(sets[i], "model=", 6) && strncasecmp(sets[i], "memory_limit=", 13) &&
            rc_cli_apply_set(c, sets[i])) {
            code = RC_EXIT_INPUT;
            goto out;
        }
    if ((code = check_memory(conf, sets, nsets, c)))
        goto out;
    int mode = force ? RC_OUTPUT_REPLACE : RC_OUTPUT_CREATE;
    if (restart > 0) {
        char spath[4200];
        if (from)
            snprintf(spath, sizeof spath, "%s", from);
        else
            snprintf(spath, sizeof spath, "%s/s.%s", dir, name);
        int type = 0, br = 0;
        int st = from && rc_auto_is_sfile(from) /* an AUTO-07p s-file */
                     ? rc_auto_read_solution(from, restart, sys, &rsol, &rtan, &type, &err)
                     : rc_io_read_solution(spath, restart, &rsol, &rtan, &type, &br, sys, &err);
        if (st) {
            rc_cli_error("--restart %d: %s", restart, err.msg);
            code = RC_EXIT_INPUT;
            goto out;
        }
        if (rc_cont_set_restart(c, rsol, type) || rc_cont_set_restart_direction(c, rtan)) {
            rc_cli_error("--restart %d: %s", restart, rc_cont_errmsg(c));
            code = RC_EXIT_INPUT;
            goto out;
        }
        if (!from)
            mode = RC_OUTPUT_APPEND; /* a new branch in the same files */
    }
    if (check_start_parameters(model, rsol, sets, nsets)) {
        code = RC_EXIT_INPUT;
        goto out;
    }
    r->c = c;
    r->sys = sys;
    r->dir = dir;
    r->name = name;
    r->mode = mode;
    r->quiet = quiet;
    r->verbose = verbose;
    r->tty = isatty(2);
    r->t0 = rc_monotonic_seconds();
    if (test_signal_hook(r)) {
        code = RC_EXIT_INPUT;
        goto out;
    }
    {
        size_t len = (size_t)snprintf(r->note, sizeof r->note, "command: ridecont run");
        for (int i = 1; i < argc && len < sizeof r->note - 2; i++)
            len += (size_t)snprintf(r->note + len, sizeof r->note - len, " %s", argv[i]);
    }
    rc_cont_set_callback(c, on_point, r);
    if (!(tree = rc_cont_tree_create(c))) {
        rc_cli_error("out of memory");
        code = RC_EXIT_FAIL;
        goto out;
    }
    if (rc_cont_tree_status(tree) < 0) {
        rc_cli_error("%s", rc_cont_tree_errmsg(tree));
        code = rc_cli_exit_for(rc_cont_tree_status(tree));
        goto out;
    }
    struct sigaction old_actions[2];
    catch_signals(old_actions);
    int st = run_branches(r, c, tree);
    restore_signals(old_actions);
    /* the rows the output still holds back: a failure to write them fails the run */
    if (!r->failed && r->out && rc_output_flush(r->out)) {
        rc_error_copy(&r->err, (const rc_error *)r->out);
        r->failed = 1;
    }
    if (stop_signal && st == RC_STOPPED && !r->failed) {
        code = interrupted(r);
    } else if (r->failed) {
        clear_progress(r);
        rc_cli_error("%s%s", r->err.msg,
                     rc_cli_replace_hint(r->err.msg, "; choose another --name, or --force to "
                                                     "replace it"));
        /* a malformed file to append to is bad input; writing failures are not */
        code = r->err.status == RC_ERR_CONFIG ? RC_EXIT_INPUT : RC_EXIT_FAIL;
    } else if (st < 0 && !r->mx) {
        clear_progress(r);
        rc_cli_error("%s", rc_cont_errmsg(c));
        model_failure(model);
        code = rc_cli_exit_for(st);
    } else {
        summary(r);
        if (r->ninacc)
            fprintf(stderr,
                    "ridecont: warning: %d points have a discretization error estimate above "
                    "ERR_TOL (largest %.2g at point %d): raise NTST, or set MESH_TOL; notes in "
                    "%s\n",
                    r->ninacc, r->worst_err, r->worst_pt, rc_output_path(r->out, 'd'));
        if (r->nmult)
            fprintf(stderr,
                    "ridecont: warning: %d points have inaccurate multipliers (the trivial "
                    "multiplier left +1): no PD or TR detected there; raise NTST; notes in "
                    "%s\n",
                    r->nmult, rc_output_path(r->out, 'd'));
        if (r->mx) {
            rc_cli_error("the branch ended at an MX point: %s", r->mxreason);
            model_failure(model);
            rc_cli_error("what to try: %s", rc_cli_mx_hint(r->mxreason));
            code = RC_EXIT_MX;
        }
        if (!code && r->nbr_failed) {
            rc_cli_error("%d of the %d branches failed or ended at MX (above)", r->nbr_failed,
                         r->nbr);
            code = r->sub_status == RC_ENDED_MX ? RC_EXIT_MX : rc_cli_exit_for(r->sub_status);
        }
    }
out:
    rc_cont_tree_free(tree);
    rc_output_close(r ? r->out : NULL);
    if (r)
        free(r->sp);
    free(r);
    rc_sol_free(rsol);
    rc_sol_free(rtan);
    rc_cont_free(c);
    rc_model_free(model);
    rc_conf_free(conf);
    return code;
}
