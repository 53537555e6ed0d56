/*
 * cputime [-c CPU] OUT COMMAND [ARG...]: runs COMMAND and writes its CPU time to the file OUT as
 * "USER SYS" in seconds with microseconds (from wait4's rusage of the finished child, which
 * counts whatever the child execs in its place, e.g. through env). make bench times with it
 * instead of /usr/bin/time, whose %U and %S print hundredths of a second: the smallest runs
 * compared take 10-40 ms, two to four of those ticks. The child's stdout and stderr are
 * inherited. With -c CPU the command runs on that processor alone (sched_setaffinity in the child
 * before the exec, so no other program is started): the cores of a virtual machine need not be
 * equally fast (doc/validation.md), and programs compared must see the same one. Exit status:
 * the command's (128 + signal when it was killed), 127 when it could not be started or pinned,
 * 2 on a usage or output-file error.
 */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE /* wait4, sched_setaffinity and the CPU_* macros */
#endif
#include <errno.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* The seconds of a timeval. */
static double seconds(struct timeval tv) { return (double)tv.tv_sec + 1e-6 * (double)tv.tv_usec; }

/* Writes the child's user and system seconds to the file at path; 0, or -1 when it cannot. */
static int write_times(const char *path, const struct rusage *ru)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    int bad = fprintf(f, "%.6f %.6f\n", seconds(ru->ru_utime), seconds(ru->ru_stime)) < 0;
    return (fclose(f) != 0 || bad) ? -1 : 0;
}

/* The processor number of -c's argument, or -1 when it is not one. */
static int cpu_arg(const char *a)
{
    char *end;
    long c = strtol(a, &end, 10);
    return (*a && !*end && c >= 0 && c < CPU_SETSIZE) ? (int)c : -1;
}

int main(int argc, char **argv)
{
    int cpu = -1, first = 1;
    if (argc > 2 && !strcmp(argv[1], "-c")) {
        if ((cpu = cpu_arg(argv[2])) < 0) {
            fprintf(stderr, "cputime: -c %s: not a processor number\n", argv[2]);
            return 2;
        }
        first = 3;
    }
    if (argc < first + 2) {
        fprintf(stderr, "usage: cputime [-c CPU] OUT COMMAND [ARG...]\n");
        return 2;
    }
    const char *out = argv[first];
    char **cmd = argv + first + 1;
    pid_t pid = fork();
    if (pid < 0) {
        fprintf(stderr, "cputime: fork: %s\n", strerror(errno));
        return 2;
    }
    if (pid == 0) {
        if (cpu >= 0) {
            cpu_set_t set;
            CPU_ZERO(&set);
            CPU_SET(cpu, &set);
            if (sched_setaffinity(0, sizeof set, &set)) {
                fprintf(stderr, "cputime: processor %d: %s\n", cpu, strerror(errno));
                _exit(127);
            }
        }
        execvp(cmd[0], cmd);
        fprintf(stderr, "cputime: %s: %s\n", cmd[0], strerror(errno));
        _exit(127);
    }
    int status = 0;
    struct rusage ru;
    pid_t got;
    while ((got = wait4(pid, &status, 0, &ru)) < 0 && errno == EINTR)
        ;
    if (got < 0) {
        fprintf(stderr, "cputime: wait4: %s\n", strerror(errno));
        return 2;
    }
    if (write_times(out, &ru)) {
        fprintf(stderr, "cputime: %s: %s\n", out, strerror(errno));
        return 2;
    }
    if (WIFSIGNALED(status))
        return 128 + WTERMSIG(status);
    return WEXITSTATUS(status);
}
