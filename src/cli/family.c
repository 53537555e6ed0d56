/* cli — `ridecont family FILE.ini`: the members of a [family] section run by a local process
 * pool (-j N), by MPI ranks (under mpirun: family_mpi.c), or by a Slurm job array (--slurm
 * writes it, --collect builds the index afterwards). Every engine runs a member the same way
 * (run_member: the `run` command in-process, its output into the member's log) and ends with
 * the same index, so their results are identical. */
#include <fcntl.h>
#include <omp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "family.h"

#define MAX_ARGS 160

/* the last non-empty line of a file (a member's log: its error), or "" */
static void last_line(const char *path, char *buf, size_t len)
{
    buf[0] = '\0';
    FILE *f = fopen(path, "r");
    char line[2048];
    while (f && fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        size_t l = strlen(line);
        if (l) { /* a long line is cut */
            l = l < len ? l : len - 1;
            memcpy(buf, line, l);
            buf[l] = '\0';
        }
    }
    if (f)
        fclose(f);
}

/* `ridecont run` of member k into dir (with the restart, when [family] asks for one):
 * the exit status of the run command */
static int run_command(const family *fm, int k, const char *dir, int restart_label)
{
    const rc_study *s = fm->study;
    char sets[RC_FAMILY_MAX_VARS][512], lab[16];
    char *argv[MAX_ARGS];
    int argc = 0;
    argv[argc++] = "run";
    argv[argc++] = (char *)rc_study_model(s);
    argv[argc++] = "--out";
    argv[argc++] = (char *)dir;
    argv[argc++] = "--name";
    argv[argc++] = "run";
    argv[argc++] = "--force";
    argv[argc++] = "--quiet";
    for (int j = 0; j < rc_study_nvars(s) && argc < MAX_ARGS - 4; j++) {
        snprintf(sets[j], sizeof sets[j], "%s=%s", rc_study_var(s, j), rc_study_value(s, k, j));
        argv[argc++] = "--set";
        argv[argc++] = sets[j];
    }
    if (restart_label > 0) {
        snprintf(lab, sizeof lab, "%d", restart_label);
        argv[argc++] = "--restart";
        argv[argc++] = lab;
        for (int i = 0; i < rc_study_nrestart_sets(s) && argc < MAX_ARGS - 2; i++) {
            argv[argc++] = "--set";
            argv[argc++] = (char *)rc_study_restart_set(s, i);
        }
    }
    argv[argc] = NULL;
    return rc_cli_run(argc, argv);
}

/* the first label of the restart type in dir/s.run, or 0 */
static int restart_label(const family *fm, const char *dir)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/s.run", dir);
    int labels[4096], types[4096];
    rc_error err;
    rc_error_clear(&err);
    int n = rc_io_list_labels(path, labels, types, 4096, &err);
    for (int i = 0; i < n && i < 4096; i++)
        if (types[i] == rc_point_type_from_str(rc_study_restart(fm->study)))
            return labels[i];
    return 0;
}

int rc_family_run_member(family *fm, int k)
{
    char dir[4096], log[4200];
    rc_study_member_dir(fm->study, fm->out, k, dir, sizeof dir);
    snprintf(log, sizeof log, "%s/log", dir);
    double t0 = rc_monotonic_seconds();
    int fd = rc_mkdirs(dir) ? -1 : open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) {
        rc_cli_error("family: cannot write %s", log);
        return RC_EXIT_FAIL;
    }
    /* the run command prints its errors: they go to the member's log */
    fflush(stdout);
    fflush(stderr);
    int out1 = dup(1), out2 = dup(2);
    dup2(fd, 1);
    dup2(fd, 2);
    close(fd);
    int code = run_command(fm, k, dir, 0);
    int lab = 0;
    if ((code == RC_EXIT_OK || code == RC_EXIT_MX) && rc_study_restart(fm->study)[0]) {
        if ((lab = restart_label(fm, dir)) > 0) {
            int c2 = run_command(fm, k, dir, lab);
            code = c2 == RC_EXIT_OK ? code : c2;
        } else
            fprintf(stderr, "family: no %s point to restart from\n", rc_study_restart(fm->study));
    }
    fflush(stdout);
    fflush(stderr);
    dup2(out1, 1);
    dup2(out2, 2);
    close(out1);
    close(out2);
    char reason[1024] = "";
    if (code != RC_EXIT_OK)
        last_line(log, reason, sizeof reason);
    rc_error err;
    rc_error_clear(&err);
    if (rc_study_record(fm->study, fm->out, k, code, reason, rc_monotonic_seconds() - t0, &err)) {
        rc_cli_error("family: %s", err.msg);
        return RC_EXIT_FAIL;
    }
    return RC_EXIT_OK;
}

void rc_family_progress(family *fm, int k, int rank)
{
    int st = rc_study_member_state(fm->study, fm->out, k);
    fm->ndone += st == RC_STUDY_OK;
    fm->nfailed += st != RC_STUDY_OK;
    fm->nrunning--;
    if (fm->quiet)
        return;
    char where[32] = "";
    if (rank >= 0)
        snprintf(where, sizeof where, ", rank %d", rank);
    fprintf(fm->msg, "family: m%04d %s%s: %d done, %d running, %d failed, %d to go\n", k + 1,
            st == RC_STUDY_OK ? "done" : "FAILED", where, fm->ndone, fm->nrunning, fm->nfailed,
            fm->ntodo - fm->ndone - fm->nfailed - fm->nrunning);
}

/* a member whose process ended without a result file: recorded as failed */
static void record_lost(family *fm, int k, int status)
{
    if (rc_study_member_state(fm->study, fm->out, k) != RC_STUDY_PENDING)
        return;
    char reason[256];
    if (WIFSIGNALED(status))
        snprintf(reason, sizeof reason, "the member's process was killed by signal %d",
                 WTERMSIG(status));
    else
        snprintf(reason, sizeof reason, "the member's process exited with status %d and no result",
                 WEXITSTATUS(status));
    rc_error err;
    rc_error_clear(&err);
    if (rc_study_record(fm->study, fm->out, k, RC_EXIT_FAIL, reason, 0, &err))
        rc_cli_error("family: %s", err.msg);
}

int rc_family_local(family *fm, const char *file)
{
    pid_t *pid = rc_calloc((size_t)fm->jobs, sizeof *pid);
    int *slot_k = rc_calloc((size_t)fm->jobs, sizeof *slot_k);
    if (!pid || !slot_k) {
        free(pid);
        free(slot_k);
        rc_cli_error("out of memory");
        return RC_EXIT_FAIL;
    }
    int next = 0, n = rc_study_size(fm->study);
    for (;;) {
        for (int i = 0; i < fm->jobs; i++) {
            while (next < n && !fm->todo[next])
                next++;
            if (pid[i] || next >= n)
                continue;
            char kbuf[16];
            snprintf(kbuf, sizeof kbuf, "%d", next + 1);
            fflush(NULL);
            pid_t p = fork();
            if (p == 0) {
                char *args[] = {"ridecont", "family", (char *)file, "--out", (char *)fm->out,
                                "--member", kbuf, "--quiet", NULL};
                execv("/proc/self/exe", args);
                _exit(127);
            }
            if (p < 0) {
                rc_cli_error("family: cannot start a member process");
                break;
            }
            pid[i] = p;
            slot_k[i] = next++;
            fm->nrunning++;
        }
        if (!fm->nrunning)
            break;
        int status;
        pid_t p = wait(&status);
        if (p < 0)
            break;
        for (int i = 0; i < fm->jobs; i++)
            if (pid[i] == p) {
                pid[i] = 0;
                record_lost(fm, slot_k[i], status);
                rc_family_progress(fm, slot_k[i], -1);
            }
    }
    free(pid);
    free(slot_k);
    return RC_EXIT_OK;
}

/* every assigned name is a parameter of the model or a run key: bad input before any run */
static int check_names(const rc_study *s, const char *file)
{
    rc_error err;
    rc_error_clear(&err);
    rc_conf *mc = rc_conf_read(rc_study_model(s), &err);
    if (!mc) {
        rc_cli_error("%s: [family] model: %s", file, err.msg);
        return RC_EXIT_INPUT;
    }
    int code;
    rc_model *model = rc_cli_load_model(mc, NULL, 0, NULL, &code);
    for (int j = 0; model && j < rc_study_nvars(s); j++) {
        const char *name = rc_study_var(s, j);
        int known = rc_system_find_par(rc_model_system(model), name) >= 0 ||
                    !rc_strcasecmp(name, "model");
        for (const char *const *k = rc_cont_keys(); !known && *k; k++)
            known = !rc_strcasecmp(*k, name);
        if (!known) {
            rc_cli_error("%s:%d: [family]: '%s' is neither a parameter of %s nor a run key", file,
                         rc_study_var_line(s, j), name, rc_study_model(s));
            code = RC_EXIT_INPUT;
            break;
        }
    }
    rc_model_free(model);
    rc_conf_free(mc);
    return code;
}

int rc_family_jobs(const char *cmd, const char *arg, int *jobs)
{
    char *end;
    long v = strtol(arg, &end, 10);
    if (*end || v < 1 || v > 4096) {
        rc_cli_error("%s: -j %s: expected a number of processes, 1 to 4096", cmd, arg);
        return RC_EXIT_INPUT;
    }
    *jobs = (int)v;
    return RC_EXIT_OK;
}

static int parse_args(int argc, char **argv, family *fm, const char **file, int *member,
                      int *slurm, int *collect)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if ((!strcmp(a, "-j") || !strcmp(a, "--jobs")) && more) {
            if (rc_family_jobs("family", argv[++i], &fm->jobs))
                return RC_EXIT_INPUT;
        } else if (!strcmp(a, "--out") && more)
            fm->out = argv[++i];
        else if (!strcmp(a, "--member") && more) {
            char *end;
            long v = strtol(argv[++i], &end, 10);
            if (*end || v < 1) {
                rc_cli_error("family: --member %s: expected a member number from 1", argv[i]);
                return RC_EXIT_INPUT;
            }
            *member = (int)v;
        } else if (!strcmp(a, "--slurm"))
            *slurm = 1;
        else if (!strcmp(a, "--collect"))
            *collect = 1;
        else if (!strcmp(a, "--quiet") || !strcmp(a, "-q"))
            fm->quiet = 1;
        else if (a[0] == '-') {
            rc_cli_error("family: unknown option '%s'%s", a,
                         (!strcmp(a, "-j") || !strcmp(a, "--out") || !strcmp(a, "--member"))
                             ? " (it needs a value)"
                             : "");
            return RC_EXIT_INPUT;
        } else if (!*file)
            *file = a;
        else {
            rc_cli_error("family: more than one family file ('%s', '%s')", *file, a);
            return RC_EXIT_INPUT;
        }
    }
    if (!*file) {
        rc_cli_error("family: no family file (usage: ridecont family FILE.ini [options])");
        return RC_EXIT_INPUT;
    }
    if (*slurm + *collect + (*member > 0) > 1) {
        rc_cli_error("family: --slurm, --collect and --member exclude each other");
        return RC_EXIT_INPUT;
    }
    return RC_EXIT_OK;
}

/* the index and the plots; the exit status of the whole family */
int rc_family_finish(family *fm)
{
    rc_error err;
    rc_error_clear(&err);
    int nok, nfailed, npending;
    if (rc_study_collect(fm->study, fm->out, &nok, &nfailed, &npending, &err)) {
        rc_cli_error("family: %s", err.msg);
        return RC_EXIT_FAIL;
    }
    int np = rc_study_plot(fm->study, fm->out, getenv("RIDECONT_GNUPLOT"), &err);
    if (np < 0)
        rc_cli_error("family: no plots: %s", err.msg);
    if (!fm->quiet)
        printf("ridecont: family of %d members: %d done, %d failed, %d pending; index %s/index.csv"
               "%s\n",
               rc_study_size(fm->study), nok, nfailed, npending, fm->out,
               np > 0 ? ", plots family-*.png" : "");
    return nfailed || npending ? RC_EXIT_FAIL : RC_EXIT_OK;
}

/* absolute path of p into buf (for the Slurm script, which runs elsewhere) */
static void absolute(const char *p, char *buf, size_t len)
{
    char cwd[4096];
    if (p[0] == '/' || !getcwd(cwd, sizeof cwd))
        snprintf(buf, len, "%s", p);
    else
        snprintf(buf, len, "%s/%s", cwd, p);
}

static int slurm_script(family *fm, const char *file)
{
    char exe[4096], afile[8200], aout[8200];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    exe[n > 0 ? n : 0] = '\0';
    absolute(file, afile, sizeof afile);
    absolute(fm->out, aout, sizeof aout);
    rc_error err;
    rc_error_clear(&err);
    if (rc_mkdirs(fm->out)) {
        rc_cli_error("family: cannot create %s", fm->out);
        return RC_EXIT_FAIL;
    }
    int nt = rc_study_write_slurm(fm->study, exe, afile, aout, &err);
    if (nt < 0) {
        rc_cli_error("family: %s", err.msg);
        return RC_EXIT_FAIL;
    }
    if (!fm->quiet) {
        if (nt)
            printf("ridecont: %s/family.sbatch: a job array of %d members; submit it with sbatch,"
                   " then: ridecont family %s --out %s --collect\n",
                   fm->out, nt, file, fm->out);
        else
            printf("ridecont: every member of the family has finished; nothing to submit\n");
    }
    return RC_EXIT_OK;
}

int rc_cli_family(int argc, char **argv)
{
    family fm = {0};
    const char *file = NULL;
    int member = 0, slurm = 0, collect = 0;
    fm.jobs = (int)sysconf(_SC_NPROCESSORS_ONLN);
    if (fm.jobs < 1)
        fm.jobs = 1;
    int code = parse_args(argc, argv, &fm, &file, &member, &slurm, &collect);
    if (code)
        return code;
    rc_error err;
    rc_error_clear(&err);
    rc_conf *conf = rc_conf_read(file, &err);
    if (conf)
        fm.study = rc_study_read(conf, &err);
    if (fm.study && rc_conf_check_unused(conf, &err)) {
        rc_study_free(fm.study);
        fm.study = NULL;
    }
    rc_conf_free(conf);
    if (!fm.study) {
        rc_cli_error("%s", err.msg);
        return RC_EXIT_INPUT;
    }
    char outbuf[4096];
    if (!fm.out) { /* default: FILE's stem with ".family", in the current directory */
        const char *b = strrchr(file, '/');
        b = b ? b + 1 : file;
        snprintf(outbuf, sizeof outbuf, "%.*s.family", (int)strcspn(b, "."), b);
        fm.out = outbuf;
    }
    int n = rc_study_size(fm.study);
    int fd2 = dup(2);
    fm.msg = fd2 >= 0 ? fdopen(fd2, "w") : NULL;
    if (!fm.msg) {
        rc_cli_error("family: cannot duplicate stderr");
        rc_study_free(fm.study);
        return RC_EXIT_FAIL;
    }
    setvbuf(fm.msg, NULL, _IOLBF, 0);
    /* members run side by side: one thread each unless told otherwise */
    if (!getenv("OMP_NUM_THREADS")) {
        setenv("OMP_NUM_THREADS", "1", 1);
        omp_set_num_threads(1);
    }
    if (member > n) {
        rc_cli_error("family: --member %d: the family has %d members", member, n);
        code = RC_EXIT_INPUT;
    } else if (member)
        code = rc_family_run_member(&fm, member - 1);
    else if (collect)
        code = rc_family_finish(&fm);
    else if ((code = check_names(fm.study, file)))
        ;
    else if (slurm)
        code = slurm_script(&fm, file);
    else if (rc_mkdirs(fm.out)) {
        rc_cli_error("family: cannot create %s", fm.out);
        code = RC_EXIT_FAIL;
    } else if (rc_family_under_mpi())
        code = rc_family_mpi(&fm);
    else {
        fm.todo = rc_calloc((size_t)n, 1);
        for (int k = 0; fm.todo && k < n; k++)
            fm.ntodo += fm.todo[k] = rc_study_member_state(fm.study, fm.out, k) == RC_STUDY_PENDING;
        if (!fm.quiet)
            fprintf(fm.msg, "family: %d members, %d to run, %d processes\n", n, fm.ntodo, fm.jobs);
        code = fm.todo ? rc_family_local(&fm, file) : RC_EXIT_FAIL;
        if (!code)
            code = rc_family_finish(&fm);
    }
    free(fm.todo);
    rc_study_free(fm.study);
    fclose(fm.msg);
    return code;
}
