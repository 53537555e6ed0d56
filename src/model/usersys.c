/* model/usersys — compile, cache and load user systems written in C. */
#include "usersys.h"

#include <dlfcn.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

struct rc_usersys {
    void *dl;
    rc_system *sys;
};

static uint64_t fnv1a(uint64_t h, const void *data, size_t len)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < len; i++) {
        h ^= p[i];
        h *= 1099511628211ull;
    }
    return h;
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 8192, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (n < cap)
            break;
        char *nb = realloc(buf, cap *= 2);
        if (!nb) {
            free(buf);
            buf = NULL;
        } else {
            buf = nb;
        }
    }
    fclose(f);
    if (len)
        *len = n;
    return buf;
}

static void cache_dir(char *buf, size_t len)
{
    const char *e = getenv("RIDECONT_CACHE");
    if (e && *e) {
        snprintf(buf, len, "%s", e);
        return;
    }
    e = getenv("XDG_CACHE_HOME");
    if (e && *e) {
        snprintf(buf, len, "%s/ridecont", e);
        return;
    }
    e = getenv("HOME");
    if (e && *e) {
        snprintf(buf, len, "%s/.cache/ridecont", e);
        return;
    }
    snprintf(buf, len, "/tmp/ridecont-cache-%ld", (long)getuid());
}

/* Runs argv, capturing stdout+stderr; returns the exit status (or -1). */
static int run_capture(char *const argv[], char **out)
{
    int fds[2];
    if (pipe(fds))
        return -1;
    pid_t pid = fork();
    if (pid < 0) {
        close(fds[0]);
        close(fds[1]);
        return -1;
    }
    if (pid == 0) {
        dup2(fds[1], 1);
        dup2(fds[1], 2);
        close(fds[0]);
        close(fds[1]);
        execvp(argv[0], argv);
        fprintf(stderr, "cannot run %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(fds[1]);
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (buf && n + 1024 > cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) {
                free(buf);
                buf = NULL;
            } else {
                buf = nb;
            }
        }
        char tmp[1024];
        ssize_t got = read(fds[0], buf ? buf + n : tmp, buf ? cap - n - 1 : sizeof tmp);
        if (got <= 0)
            break;
        if (buf)
            n += (size_t)got;
    }
    close(fds[0]);
    if (buf)
        buf[n] = '\0';
    int status = 0;
    waitpid(pid, &status, 0);
    if (out)
        *out = buf;
    else
        free(buf);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* The first line of compiler output that mentions an error (or the first line). */
static void first_error(const char *log, char *buf, size_t len)
{
    const char *p = log ? strstr(log, "error") : NULL;
    const char *line = log ? log : "";
    if (p) {
        while (p > log && p[-1] != '\n')
            p--;
        line = p;
    }
    size_t n = strcspn(line, "\n");
    if (n >= len)
        n = len - 1;
    memcpy(buf, line, n);
    buf[n] = '\0';
}

rc_usersys *rc_usersys_load(const char *source, const char *incdir, char **log, rc_error *err)
{
    if (log)
        *log = NULL;
    size_t slen = 0;
    char *src = slurp(source, &slen);
    if (!src) {
        RC_ERR(err, RC_ERR_IO, "cannot read the system source %s: %s", source, strerror(errno));
        return NULL;
    }
    char hdr_path[4096];
    snprintf(hdr_path, sizeof hdr_path, "%s/base/base.h", incdir);
    size_t hlen = 0;
    char *hdr = slurp(hdr_path, &hlen);
    if (!hdr) {
        free(src);
        RC_ERR(err, RC_ERR_NOTFOUND,
               "cannot find ridecont's header under %s (set RIDECONT_INCLUDE to the directory "
               "holding ridecont.h)",
               incdir);
        return NULL;
    }
    const char *cc = getenv("CC");
    if (!cc || !*cc)
        cc = "cc";
    uint64_t h = 1469598103934665603ull;
    h = fnv1a(h, src, slen);
    h = fnv1a(h, hdr, hlen);
    h = fnv1a(h, cc, strlen(cc));
    h = fnv1a(h, incdir, strlen(incdir));
    free(src);
    free(hdr);
    char dir[4096], so[4400], tmp[4500], inc[4200];
    cache_dir(dir, sizeof dir);
    if (rc_mkdirs(dir)) {
        RC_ERR(err, RC_ERR_IO, "cannot create the cache directory %s: %s", dir, strerror(errno));
        return NULL;
    }
    const char *base = strrchr(source, '/');
    base = base ? base + 1 : source;
    char stem[256];
    snprintf(stem, sizeof stem, "%.*s", (int)strcspn(base, "."), base);
    snprintf(so, sizeof so, "%s/%s-%016llx.so", dir, stem, (unsigned long long)h);
    struct stat stt;
    if (stat(so, &stt) != 0) {
        snprintf(tmp, sizeof tmp, "%s.%ld.tmp", so, (long)getpid());
        snprintf(inc, sizeof inc, "-I%s", incdir);
        char *argv[] = {(char *)cc, "-std=c11", "-D_DEFAULT_SOURCE", "-O2", "-fPIC",
                        "-shared", "-Wall", inc, "-o", tmp, (char *)source, "-lm", NULL};
        char *out = NULL;
        int rc = run_capture(argv, &out);
        if (rc != 0) {
            char first[512];
            first_error(out, first, sizeof first);
            RC_ERR(err, RC_ERR_COMPILE, "%s does not compile (%s exit %d): %s", source, cc, rc,
                   first[0] ? first : "no output");
            if (log)
                *log = out;
            else
                free(out);
            unlink(tmp);
            return NULL;
        }
        free(out);
        if (rename(tmp, so)) {
            RC_ERR(err, RC_ERR_IO, "cannot store %s: %s", so, strerror(errno));
            unlink(tmp);
            return NULL;
        }
    }
    void *dl = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    if (!dl) {
        RC_ERR(err, RC_ERR_COMPILE, "cannot load %s: %s", so, dlerror());
        return NULL;
    }
    rc_system *(*entry)(void);
    *(void **)(&entry) = dlsym(dl, "ridecont_system");
    if (!entry) {
        dlclose(dl);
        RC_ERR(err, RC_ERR_COMPILE,
               "%s defines no function 'rc_system *ridecont_system(void)'", source);
        return NULL;
    }
    rc_system *sys = entry();
    if (!sys) {
        dlclose(dl);
        RC_ERR(err, RC_ERR_USER, "%s: ridecont_system() returned NULL", source);
        return NULL;
    }
    if (rc_errstatus(sys) != RC_OK) {
        RC_ERR(err, RC_ERR_CONFIG, "%s: the system reported an error: %s", source,
               rc_errmsg(sys));
        rc_system_free(sys);
        dlclose(dl);
        return NULL;
    }
    rc_usersys *u = rc_calloc(1, sizeof *u);
    if (!u) {
        rc_system_free(sys);
        dlclose(dl);
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    u->dl = dl;
    u->sys = sys;
    return u;
}

rc_system *rc_usersys_system(rc_usersys *u) { return u ? u->sys : NULL; }

void rc_usersys_free(rc_usersys *u)
{
    if (!u)
        return;
    rc_system_free(u->sys);
    if (u->dl)
        dlclose(u->dl);
    free(u);
}
