/* cli — command dispatch and shared helpers. */
#include <cblas.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

extern char **environ; /* POSIX: declared by the program */

void rc_cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("ridecont: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int rc_cli_exit_for(int status)
{
    /* an MX end (RC_ENDED_MX) is reported by the caller, which knows the MX reason */
    if (status == RC_OK || status == RC_DONE || status == RC_ENDED_MX || status == RC_STOPPED)
        return RC_EXIT_OK;
    if (status == RC_ERR_CONFIG || status == RC_ERR_ARG || status == RC_ERR_COMPILE ||
        status == RC_ERR_NOTFOUND)
        return RC_EXIT_INPUT;
    return RC_EXIT_FAIL;
}

const char *rc_cli_replace_hint(const char *msg, const char *how)
{
    return msg && strstr(msg, RC_EXISTS_NOT_REPLACED) ? how : "";
}

static int file_exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

int rc_cli_exe_dir(char *buf, size_t len)
{
    ssize_t n = readlink("/proc/self/exe", buf, len - 1);
    if (n <= 0 || (size_t)n >= len - 1)
        return -1;
    buf[n] = '\0';
    char *slash = strrchr(buf, '/');
    if (!slash)
        return -1;
    *slash = '\0';
    return 0;
}

void rc_cli_include_dir(char *buf, size_t len)
{
    const char *env = getenv("RIDECONT_INCLUDE");
    if (env && *env) {
        snprintf(buf, len, "%s", env);
        return;
    }
    char exe[4096];
    if (!rc_cli_exe_dir(exe, sizeof exe)) {
        char cand[4200 + 64];
        snprintf(cand, sizeof cand, "%s/../src/ridecont.h", exe);
        if (file_exists(cand)) {
            snprintf(buf, len, "%s/../src", exe);
            return;
        }
        snprintf(cand, sizeof cand, "%s/../include/ridecont/ridecont.h", exe);
        if (file_exists(cand)) {
            snprintf(buf, len, "%s/../include/ridecont", exe);
            return;
        }
    }
    /* a build outside bin/ (make sanitize, BINDIR=...): the source tree it was built from */
    char cand[4200];
    snprintf(cand, sizeof cand, "%s/ridecont.h", RIDECONT_SRCDIR);
    if (file_exists(cand)) {
        snprintf(buf, len, "%s", RIDECONT_SRCDIR);
        return;
    }
    snprintf(buf, len, "%s", RIDECONT_INCLUDEDIR);
}

int rc_cli_apply_set(rc_cont *c, const char *arg)
{
    const char *eq = strchr(arg, '=');
    if (!eq || eq == arg) {
        rc_cli_error("--set %s: expected NAME=VALUE", arg);
        return RC_ERR_CONFIG;
    }
    char key[256];
    snprintf(key, sizeof key, "%.*s", (int)(eq - arg), arg);
    int st = rc_cont_set(c, key, eq + 1);
    char hint[128], chint[200];
    if (st)
        rc_cli_error("--set %s: %s%s%s", arg, rc_cont_errmsg(c),
                     rc_cli_column_hint(rc_cont_system(c), key, eq + 1, rc_cont_errmsg(c), chint,
                                        sizeof chint),
                     rc_cli_key_hint(rc_cont_system(c), key, hint, sizeof hint));
    return st;
}

int rc_cli_set_par(rc_system *sys, const char *arg, char *key, size_t klen, const char **value)
{
    const char *eq = strchr(arg, '=');
    if (!eq || eq == arg) {
        rc_cli_error("--set %s: expected NAME=VALUE", arg);
        return -1;
    }
    snprintf(key, klen, "%.*s", (int)(eq - arg), arg);
    *value = eq + 1;
    if (!strcasecmp(key, "model"))
        return 1; /* consumed by rc_cli_model_key */
    int ip = rc_system_find_par(sys, key);
    if (ip < 0)
        return 0;
    double x;
    if (rc_conf_parse_number(eq + 1, &x)) {
        rc_cli_error("--set %s: '%s' is not a number", arg, eq + 1);
        return -1;
    }
    rc_system_set_par(sys, ip, NULL, x);
    return 1;
}

int rc_cli_apply_run_section(rc_conf *conf, rc_cont *c)
{
    rc_conf_sec *run = rc_conf_find(conf, "run", NULL);
    for (int k = 0; run && k < run->nkv; k++) {
        rc_conf_kv *kv = &run->kv[k];
        kv->used = 1;
        if (!rc_strcasecmp(kv->key, "model") || !rc_strcasecmp(kv->key, "memory_limit"))
            continue; /* consumed by rc_cli_model_key and rc_cli_run */
        int st = rc_cont_set(c, kv->key, kv->value);
        char hint[128], chint[200];
        if (st) {
            rc_cli_error("%s:%d: [run]: %s%s%s", conf->path, kv->line, rc_cont_errmsg(c),
                         rc_cli_column_hint(rc_cont_system(c), kv->key, kv->value,
                                            rc_cont_errmsg(c), chint, sizeof chint),
                         rc_cli_key_hint(rc_cont_system(c), kv->key, hint, sizeof hint));
            return st;
        }
    }
    return RC_OK;
}

/* What the reduction progress printed last: a line per stage and per tenth. */
typedef struct load_progress {
    char stage[64];
    int tenth;
    int tty;
} load_progress;

/* Prints the progress of a flexbody reduction on stderr: on a terminal one line updated in
 * place, otherwise a line each time the stage or the tenth done changes. */
static int load_progress_cb(const char *body, const char *stage, double done, void *ctx)
{
    load_progress *lp = ctx;
    int tenth = (int)(done * 10 + 1e-9);
    if (!strcmp(lp->stage, stage) && tenth == lp->tenth)
        return 0;
    snprintf(lp->stage, sizeof lp->stage, "%s", stage);
    lp->tenth = tenth;
    fprintf(stderr, "%sridecont: reducing flexbody %s: %s, %3.0f %%%s", lp->tty ? "\r" : "", body,
            stage, 100 * done, lp->tty && done < 1 ? "\033[K" : "\n");
    return 0;
}

rc_model *rc_cli_load_model(rc_conf *conf, const char *const *sets, int nsets,
                            const char *need_vehicle, int *code)
{
    rc_error err;
    rc_error_clear(&err);
    *code = RC_EXIT_INPUT;
    if (need_vehicle && !rc_vehicle_is_vehicle_file(conf)) {
        rc_cli_error("%s: %s", conf->path, need_vehicle);
        return NULL;
    }
    char incdir[4096];
    rc_cli_include_dir(incdir, sizeof incdir);
    load_progress lp = {"", -1, isatty(STDERR_FILENO)};
    rc_model_options mopt = {.incdir = incdir, .progress = load_progress_cb, .progress_ctx = &lp};
    if (rc_cli_model_key(conf, sets, nsets, &mopt, &err)) {
        rc_cli_error("%s", err.msg);
        return NULL;
    }
    char *log = NULL;
    rc_model *model = rc_model_load(conf, &mopt, &log, &err);
    if (!model) {
        if (log) /* the compiler's messages */
            fputs(log, stderr);
        rc_cli_error("%s", err.msg);
        if (rc_cli_exit_for(err.status) == RC_EXIT_FAIL)
            *code = RC_EXIT_FAIL;
    }
    free(log);
    if (model)
        *code = RC_EXIT_OK;
    return model;
}

static int model_word(const char *v, int *linear)
{
    if (!rc_strcasecmp(v, "linear"))
        *linear = 1;
    else if (!rc_strcasecmp(v, "nonlinear"))
        *linear = 0;
    else
        return -1;
    return 0;
}

int rc_cli_model_key(rc_conf *conf, const char *const *sets, int nsets, rc_model_options *opt,
                     rc_error *err)
{
    rc_conf_sec *run = rc_conf_find(conf, "run", NULL);
    rc_conf_kv *kv = run ? rc_conf_get(run, "model") : NULL;
    if (kv && model_word(kv->value, &opt->linear))
        return RC_ERR(err, RC_ERR_CONFIG, "%s:%d: [run]: model = '%s' is not linear or nonlinear",
                      conf->path, kv->line, kv->value);
    for (int i = 0; i < nsets; i++)
        if (!strncasecmp(sets[i], "model=", 6) && model_word(sets[i] + 6, &opt->linear))
            return RC_ERR(err, RC_ERR_CONFIG, "--set %s: expected model=linear or model=nonlinear",
                          sets[i]);
    return RC_OK;
}

int rc_cli_operand(const char *cmd, const char *arg, int has_value, const char **ini)
{
    if (arg[0] == '-') {
        rc_cli_error("%s: unknown option '%s'%s", cmd, arg,
                     has_value || strncmp(arg, "--", 2) ? "" : " (or it needs a value)");
        return -1;
    }
    if (*ini) {
        rc_cli_error("%s: more than one constants file ('%s', '%s')", cmd, *ini, arg);
        return -1;
    }
    *ini = arg;
    return 0;
}

int rc_cli_file_name(const char *ini, const char **name, char *stem, size_t len)
{
    if (!*name) {
        const char *b = strrchr(ini, '/');
        b = b ? b + 1 : ini;
        snprintf(stem, len, "%.*s", (int)strcspn(b, "."), b);
        *name = stem;
    }
    if (!**name || strchr(*name, '/')) {
        rc_cli_error("--name '%s': a name must be non-empty and contain no '/'", *name);
        return -1;
    }
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: ridecont COMMAND [ARGS]\n"
            "\n"
            "  run FILE.ini [--set NAME=VALUE]... [--out DIR] [--name NAME]\n"
            "               [--restart LABEL [--from S-FILE]] [--force] [--quiet|--verbose]\n"
            "        continue a branch; writes DIR/b.NAME, s.NAME, d.NAME\n"
            "  modes FILE.ini [--set NAME=VALUE]...\n"
            "        natural frequencies, damping ratios and mode shapes of a vehicle model\n"
            "  plot DIR/b.NAME... [--x COL] [--y COL]... [-o FILE.png|.svg|.pdf] [--script F]\n"
            "  plot DIR/s.NAME --label N [--y OUTPUT]... [-o FILE]\n"
            "        plot branches or a solution with gnuplot\n"
            "  fit FILE.ini [--set NAME=VALUE]... [-o FITTED.ini [--force]] [--quiet|--verbose]\n"
            "        model updating and identification with NLopt\n"
            "  summary DIR/b.NAME... [--x COL] [--y COL]...\n"
            "        special points, peaks, and the ISO 2631 comfort class of a branch\n"
            "  sim FILE.ini [--from S-FILE --label N] [--periods N] [--perturb EPS] [--set ...]\n"
            "        time integration (CVODE); history file, figure, and what the motion settles on\n"
            "  export --auto DIR/b.NAME [--out DIR] [--name NAME] [--force]\n"
            "        the run's b/s/d files in AUTO-07p's format (default DIR/auto)\n"
            "  psd FILE.ini --class A..H --speed KM/H --amplitude PAR [--set ...]\n"
            "        RMS response of the linearized model to an ISO 8608 random road\n"
            "  keys\n"
            "        every constants-file and run key, one section.key per line\n"
            "  family FILE.ini [-j N] [--out DIR] [--slurm | --collect | --member K]\n"
            "        a family of runs on local processes, MPI ranks or a Slurm job array\n"
            "  optimize FILE.ini [-j N] [--out DIR]\n"
            "        design optimisation with NLopt on continued branches\n"
            "  sweep FILE.ini [--from F0 --to F1 --points N] [--up|--down|--both] [--tol TOL]\n"
            "        steady states by time integration, up and down; writes DIR/sweep.NAME\n"
            "  help [COMMAND] | version\n"
            "        `ridecont COMMAND --help` (or `ridecont help COMMAND`): its options\n"
            "\n"
            "Exit status: 0 ok, 1 failure, 2 bad input, 3 branch ended at an MX point,\n"
            "130/143 run interrupted by SIGINT/SIGTERM (restartable from its last label).\n"
            "See `man ridecont` or doc/manual.md.\n");
}

rc_conf *rc_cli_read_conf(const char *path)
{
    rc_error err;
    rc_error_clear(&err);
    rc_conf *conf = rc_conf_read(path, &err);
    if (!conf)
        rc_cli_error("%s", err.msg);
    return conf;
}

/* The command's own getenv: the C library's answer, except for two variables that libraries
 * read in their constructors, before main, where the command wants its own default when the
 * environment does not set them:
 * - OMP_WAIT_POLICY: PASSIVE. OpenMP workers that spin between the parallel condensations take
 *   the core the serial work needs (bus-full on the loaded 2-core machine: 1.44 s of CPU with
 *   libgomp's default policy, 0.48 s passive).
 * - OPENBLAS_NUM_THREADS: 1. The matrices are small, and OpenBLAS's thread pool, started in its
 *   constructor, spins for a while on an idle core in every process.
 * The executable comes first in the dynamic linker's lookup order, so libgomp's and OpenBLAS's
 * calls reach this definition (the C library's internal calls do not; a static OpenBLAS, the
 * Makefile's LINK=static, has its calls bound here by the static linker); it is what lets the
 * command set both without starting itself a second time, and it leaves the environment its
 * children inherit as it was. It reads environ as the C library's does, and is as safe to call
 * from threads. */
char *getenv(const char *name)
{
    size_t len = strlen(name);
    for (char **e = environ; e && *e; e++)
        if (!strncmp(*e, name, len) && (*e)[len] == '=')
            return *e + len + 1;
    if (!strcmp(name, "OMP_WAIT_POLICY"))
        return (char *)"PASSIVE";
    if (!strcmp(name, "OPENBLAS_NUM_THREADS"))
        return (char *)"1";
    return NULL;
}

int main(int argc, char **argv)
{
    /* the matrices are small: BLAS threads only add overhead (also when OPENBLAS_NUM_THREADS
     * asked for more) */
    openblas_set_num_threads(1);
    if (argc < 2) {
        usage(stderr);
        return RC_EXIT_INPUT;
    }
    const char *cmd = argv[1];
    if (rc_cli_wants_help(argc - 1, argv + 1) && !rc_cli_help(cmd, stdout))
        return RC_EXIT_OK;
    if (!strcmp(cmd, "run"))
        return rc_cli_run(argc - 1, argv + 1);
    if (!strcmp(cmd, "modes"))
        return rc_cli_modes(argc - 1, argv + 1);
    if (!strcmp(cmd, "plot"))
        return rc_cli_plot(argc - 1, argv + 1);
    if (!strcmp(cmd, "fit"))
        return rc_cli_fit(argc - 1, argv + 1);
    if (!strcmp(cmd, "summary"))
        return rc_cli_summary(argc - 1, argv + 1);
    if (!strcmp(cmd, "export"))
        return rc_cli_export(argc - 1, argv + 1);
    if (!strcmp(cmd, "psd"))
        return rc_cli_psd(argc - 1, argv + 1);
    if (!strcmp(cmd, "sim"))
        return rc_cli_sim(argc - 1, argv + 1);
    if (!strcmp(cmd, "keys"))
        return rc_cli_keys(argc - 1, argv + 1);
    if (!strcmp(cmd, "family"))
        return rc_cli_family(argc - 1, argv + 1);
    if (!strcmp(cmd, "optimize"))
        return rc_cli_optimize(argc - 1, argv + 1);
    if (!strcmp(cmd, "sweep"))
        return rc_cli_sweep(argc - 1, argv + 1);
    if (!strcmp(cmd, "help") || !strcmp(cmd, "--help") || !strcmp(cmd, "-h")) {
        if (argc > 2 && rc_cli_help(argv[2], stdout)) {
            rc_cli_error("help: no command '%s' (try: ridecont help)", argv[2]);
            return RC_EXIT_INPUT;
        }
        if (argc <= 2)
            usage(stdout);
        return RC_EXIT_OK;
    }
    if (!strcmp(cmd, "version") || !strcmp(cmd, "--version")) {
        printf("ridecont %s\n", RIDECONT_VERSION);
        return RC_EXIT_OK;
    }
    rc_cli_error("unknown command '%s' (try: ridecont help)", cmd);
    return RC_EXIT_INPUT;
}
