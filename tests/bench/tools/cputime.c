/*
 * cputime OUT COMMAND [ARG...]: runs COMMAND and writes its CPU time to the file OUT as
 * "USER SYS" in seconds with microseconds (from wait4's rusage of the finished child, which
 * counts whatever the child execs in its place, e.g. through env). make bench times with it
 * instead of /usr/bin/time, whose %U and %S print hundredths of a second: the smallest runs
 * compared take 10-40 ms, two to four of those ticks. The child's stdout and stderr are
 * inherited. Exit status: the command's (128 + signal when it was killed), 127 when it could not
 * be started, 2 on a usage or output-file error.
 */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* wait4 */
#endif
#include <errno.h>
#include <stdio.h>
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

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: cputime OUT COMMAND [ARG...]\n");
        return 2;
    }
    pid_t pid = fork();
    if (pid < 0) {
        fprintf(stderr, "cputime: fork: %s\n", strerror(errno));
        return 2;
    }
    if (pid == 0) {
        execvp(argv[2], argv + 2);
        fprintf(stderr, "cputime: %s: %s\n", argv[2], strerror(errno));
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
    if (write_times(argv[1], &ru)) {
        fprintf(stderr, "cputime: %s: %s\n", argv[1], strerror(errno));
        return 2;
    }
    if (WIFSIGNALED(status))
        return 128 + WTERMSIG(status);
    return WEXITSTATUS(status);
}
