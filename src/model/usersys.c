/* model/usersys — compile, cache and load user systems written in C. */
#include "usersys.h"

#include "cache_impl.h"

#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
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

/* h extended by the len bytes at data, eight at a time: each word is xored into the state,
 * which is then multiplied by an odd constant and xor-shifted, both bijections, so that a
 * change of any one word always changes the result; the last len % 8 bytes and the length by
 * fnv1a. For the contents of the files a cached object depends on (about 800 kB of headers for
 * a system including math.h), about eight times fewer instructions than fnv1a byte by byte. */
static uint64_t hash_words(uint64_t h, const void *data, size_t len)
{
    const unsigned char *p = data;
    size_t i = 0;
    for (; i + 8 <= len; i += 8) {
        uint64_t w;
        memcpy(&w, p + i, sizeof w);
        h = (h ^ w) * 0x9e3779b97f4a7c15ull;
        h ^= h >> 29;
    }
    h = fnv1a(h, p + i, len - i);
    return fnv1a(h, &len, sizeof len);
}

/* The contents of path (malloc'ed, NUL-terminated: the dependency lists are parsed as strings)
 * and their length in *len (may be NULL); NULL when it cannot be read. */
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
    if (buf)
        buf[n] = '\0'; /* n < cap after the loop */
    if (len)
        *len = n;
    return buf;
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
        /* only async-signal-safe calls after fork: the library may be running threads */
        static const char msg[] = "cannot run the compiler\n";
        ssize_t w = write(2, msg, sizeof msg - 1);
        (void)w;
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

/* Calls fn(name, ctx) for each file a make rule "target: dep dep \\\n dep ..." (the output
 * of cc -M) names after its target, in order; stops at the first non-zero return of fn and
 * returns it (0 when every call returned 0). */
static int for_each_dep(const char *rule, int (*fn)(const char *name, void *ctx), void *ctx)
{
    char name[4096];
    size_t n = 0;
    int first = 1;
    for (const char *p = rule;; p++) {
        int end = !*p || *p == ' ' || *p == '\t' || *p == '\n';
        if (*p == '\\' && (p[1] == '\n' || p[1] == '\r')) {
            end = 1;
            p++;
        } else if (*p == '\\' && p[1] == ' ') { /* an escaped blank inside a name */
            p++;
            end = 0;
        }
        if (!end) {
            if (n + 1 < sizeof name)
                name[n++] = *p;
            continue;
        }
        if (n > 0) {
            name[n] = '\0';
            int st = 0;
            if (first || name[n - 1] == ':')
                first = 0;
            else
                st = fn(name, ctx);
            if (st)
                return st;
            n = 0;
        }
        if (!*p)
            break;
    }
    return 0;
}

/* for_each_dep: the name and the contents of one file into the hash at ctx. */
static int hash_contents(const char *name, void *ctx)
{
    uint64_t *h = ctx;
    size_t len = 0;
    char *text = slurp(name, &len);
    *h = fnv1a(*h, name, strlen(name) + 1);
    if (text)
        *h = hash_words(*h, text, len);
    free(text);
    return 0;
}

/* The key of the files' identities: what stat says of each, the newest change among them. */
typedef struct {
    uint64_t h;
    double newest; /* the latest st_ctim of the files (s since the epoch) */
} stat_key;

/* for_each_dep: the name and the identity of one file (device, inode, size, mode, modification
 * and change times to the nanosecond) into the key at ctx; 1 when it cannot be stat'ed. Any
 * write or replacement of a file changes its change time, which no user can set. */
static int key_stat(const char *name, void *ctx)
{
    stat_key *k = ctx;
    struct stat st;
    if (stat(name, &st))
        return 1;
    uint64_t v[8] = {(uint64_t)st.st_dev,          (uint64_t)st.st_ino,
                     (uint64_t)st.st_size,         (uint64_t)st.st_mode,
                     (uint64_t)st.st_mtim.tv_sec,  (uint64_t)st.st_mtim.tv_nsec,
                     (uint64_t)st.st_ctim.tv_sec,  (uint64_t)st.st_ctim.tv_nsec};
    k->h = fnv1a(k->h, name, strlen(name) + 1);
    k->h = hash_words(k->h, v, sizeof v);
    double changed = (double)st.st_ctim.tv_sec + 1e-9 * (double)st.st_ctim.tv_nsec;
    if (changed > k->newest)
        k->newest = changed;
    return 0;
}

/* Runs the compiler; on failure sets err (and *log) from its messages. */
static int compile_step(char *const argv[], const char *source, const char *cc, char **log,
                        rc_error *err)
{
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
        return RC_ERR_COMPILE;
    }
    free(out);
    return RC_OK;
}

/* The path of the dependency manifest of source (the output of its last cc -M) in the cache:
 * named by the compiler, its include directory, the working directory and the source's name,
 * the things that decide which files the name and its includes resolve to. Returns RC_OK, or
 * RC_ERR_IO in err when the working directory is unknown. */
static int dep_manifest_path(char *path, size_t len, const char *dir, const char *stem,
                             const char *cc, const char *incdir, const char *source,
                             rc_error *err)
{
    char cwd[4096];
    if (!getcwd(cwd, sizeof cwd))
        return RC_ERR(err, RC_ERR_IO, "cannot read the working directory: %s", strerror(errno));
    uint64_t k = 1469598103934665603ull;
    k = fnv1a(k, cc, strlen(cc) + 1);
    k = fnv1a(k, incdir, strlen(incdir) + 1);
    k = fnv1a(k, cwd, strlen(cwd) + 1);
    k = fnv1a(k, source, strlen(source) + 1);
    snprintf(path, len, "%s/%s-%016llx.deps", dir, stem, (unsigned long long)k);
    return RC_OK;
}

/* The recorded dependency list at path into *rule (malloc'ed), or *rule = NULL when none is
 * recorded. Returns RC_OK, or an error in err for a list that is not the user's alone (as for
 * a compiled object) or cannot be read. */
static int read_manifest(const char *path, char **rule, rc_error *err)
{
    *rule = NULL;
    struct stat sb;
    if (lstat(path, &sb) != 0)
        return RC_OK;
    int fd = rc_model_cache_open(path, "the dependency list", err);
    if (fd < 0)
        return RC_ERR_IO;
    char fdpath[64];
    snprintf(fdpath, sizeof fdpath, "/proc/self/fd/%d", fd);
    *rule = slurp(fdpath, NULL);
    close(fd);
    return *rule ? RC_OK : RC_ERR(err, RC_ERR_IO, "cannot read the dependency list %s", path);
}

/* Both keys' start: the hash of the compiler and its include directory. */
static uint64_t compiler_hash(const char *cc, const char *incdir)
{
    uint64_t h = fnv1a(1469598103934665603ull, cc, strlen(cc) + 1);
    return fnv1a(h, incdir, strlen(incdir) + 1);
}

/* The cached object's hash for the dependency list `rule`: of the compiler, its include
 * directory and the names and current contents of the files the list names. */
static uint64_t object_hash(const char *cc, const char *incdir, const char *rule)
{
    uint64_t h = compiler_hash(cc, incdir);
    for_each_dep(rule, hash_contents, &h);
    return h;
}

static void object_path(char *so, size_t len, const char *dir, const char *stem, uint64_t h)
{
    snprintf(so, len, "%s/%s-%016llx.so", dir, stem, (unsigned long long)h);
}

/* The contents of the files a system includes are about 800 kB (math.h and ridecont.h's
 * headers), and reading and hashing them at every start took 1.7 ms of a 12 ms Duffing run
 * to its first point. So the cache also records, beside the dependency list (dmf), the files'
 * identities (key_stat) and the object hash their contents gave: while every file is the one
 * it was, the record gives the object without reading them. A record is written only when the
 * newest change of the files is kRecordSettled seconds old, so that on a file system whose
 * times are coarse (a second) a later edit within the same tick cannot match it. */
static const double kRecordSettled = 2.0;

static void record_path(char *path, size_t len, const char *dmf)
{
    size_t n = strlen(dmf), k = n > 5 && !strcmp(dmf + n - 5, ".deps") ? n - 5 : n;
    snprintf(path, len, "%.*s.key", (int)k, dmf);
}

/* The identity key of the files `rule` names (with the compiler and its include directory);
 * 0, or 1 when a file cannot be stat'ed (no record then). */
static int files_key(const char *cc, const char *incdir, const char *rule, stat_key *k)
{
    k->h = compiler_hash(cc, incdir);
    k->newest = 0;
    return for_each_dep(rule, key_stat, k);
}

/* The object hash recorded at path for the identity key `key` into *h: 1 when the record is
 * there, the user's alone (rc_model_cache_open) and for this key; 0 when there is none or it
 * is for other files (the contents are hashed instead); -1 with the reason in err when it is
 * not the user's alone (refused, as an object or a dependency list would be). */
static int read_record(const char *path, uint64_t key, uint64_t *h, rc_error *err)
{
    struct stat sb;
    if (lstat(path, &sb) != 0)
        return 0;
    int fd = rc_model_cache_open(path, "the cache record", err);
    if (fd < 0)
        return -1;
    char buf[64];
    ssize_t got = read(fd, buf, sizeof buf - 1);
    close(fd);
    if (got <= 0)
        return 0;
    buf[got] = '\0';
    unsigned long long k = 0, v = 0;
    return sscanf(buf, "%16llx %16llx", &k, &v) == 2 && k == key ? (*h = v, 1) : 0;
}

/* Records (key, h) at path (mode 0600, replaced atomically) when the files are settled. A
 * record that cannot be written costs the next run a hash of the contents, nothing else. */
static void write_record(const char *path, const stat_key *key, uint64_t h)
{
    struct timespec now;
    clock_gettime(CLOCK_REALTIME, &now);
    if ((double)now.tv_sec + 1e-9 * (double)now.tv_nsec - key->newest < kRecordSettled)
        return;
    char tmp[4700];
    snprintf(tmp, sizeof tmp, "%s.%ld.tmp", path, (long)getpid());
    int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0)
        return;
    char line[64];
    int n = snprintf(line, sizeof line, "%016llx %016llx\n", (unsigned long long)key->h,
                     (unsigned long long)h);
    int bad = write(fd, line, (size_t)n) != n;
    bad |= close(fd) != 0;
    if (bad || rename(tmp, path))
        unlink(tmp);
}

/* Runs cc -M on source and records its output as the manifest at dmf (mode 0600, replaced
 * atomically). Returns the list (malloc'ed), or NULL with the reason in err (and *log). */
static char *list_dependencies(const char *dir, const char *stem, const char *cc,
                               const char *inc, const char *source, const char *dmf,
                               char **log, rc_error *err)
{
    char tmp[4500];
    snprintf(tmp, sizeof tmp, "%s/%s.%ld.d", dir, stem, (long)getpid());
    char *deps_argv[] = {(char *)cc, "-std=c11", "-D_DEFAULT_SOURCE", "-O2", "-fPIC",
                         (char *)inc, "-M", "-MF", tmp, (char *)source, NULL};
    if (compile_step(deps_argv, source, cc, log, err)) {
        unlink(tmp);
        return NULL;
    }
    char *rule = slurp(tmp, NULL);
    if (!rule) {
        unlink(tmp);
        RC_ERR(err, RC_ERR_IO, "cannot read the dependency list of %s", source);
        return NULL;
    }
    /* a list that cannot be recorded costs the next run another cc -M, nothing else */
    if (chmod(tmp, 0600) || rename(tmp, dmf))
        unlink(tmp);
    return rule;
}

/* A system's df/dt (rc_system_set_dfdt) against central differences in t, once, at its own
 * parameters, t = 0.37 of the forcing period (an arbitrary phase where a forcing is seldom at
 * an extremum) and the starting guess there (without one, u = 0): a wrong one would slow or stop
 * the corrector and move or hide folds. 0, or RC_ERR_CONFIG with the comparison in err. A
 * point where the system cannot be evaluated checks nothing (the run reports it). */
static int check_dfdt(const rc_system *sys, const char *source, rc_error *err)
{
    if (!rc_system_has_dfdt(sys))
        return 0;
    int n = rc_system_dim(sys), npar = rc_system_npar(sys);
    double *u = rc_calloc((size_t)n, sizeof *u), *p = rc_calloc((size_t)(npar + 1), sizeof *p);
    double T = 1;
    rc_error e = {0};
    int st = !u || !p ? RC_ERR(err, RC_ERR_NOMEM, "out of memory") : 0;
    if (!st) {
        rc_system_get_pars(sys, p);
        if (rc_system_is_forced(sys) && rc_system_eval_period(sys, p, &T, &e))
            T = 1;
        if (rc_system_has_start(sys) && rc_system_eval_start(sys, 0.37 * T, p, u, &e))
            memset(u, 0, (size_t)n * sizeof *u);
        if (rc_system_check_dfdt(sys, 0.37 * T, u, p, 1e-4, &e) == RC_ERR_CONFIG)
            st = RC_ERR(err, RC_ERR_CONFIG, "%s: %s", source, e.msg);
    }
    free(u);
    free(p);
    return st;
}

rc_usersys *rc_usersys_load(const char *source, const char *incdir, char **log, rc_error *err)
{
    if (log)
        *log = NULL;
    char hdr_path[4096];
    snprintf(hdr_path, sizeof hdr_path, "%s/base/base.h", incdir);
    struct stat stt;
    if (stat(hdr_path, &stt)) {
        RC_ERR(err, RC_ERR_NOTFOUND,
               "cannot find ridecont's header under %s (set RIDECONT_INCLUDE to the directory "
               "holding ridecont.h)",
               incdir);
        return NULL;
    }
    if (access(source, R_OK)) {
        RC_ERR(err, RC_ERR_IO, "cannot read the system source %s: %s", source, strerror(errno));
        return NULL;
    }
    const char *cc = getenv("CC");
    if (!cc || !*cc)
        cc = "cc";
    char dir[4096], so[4400], tmp[4500], inc[4200];
    if (rc_model_cache_dir(dir, sizeof dir, "compiled systems", err))
        return NULL;
    const char *base = strrchr(source, '/');
    base = base ? base + 1 : source;
    char stem[256];
    snprintf(stem, sizeof stem, "%.*s", (int)strcspn(base, "."), base);
    snprintf(inc, sizeof inc, "-I%s", incdir);
    /* the key: the compiler, its include directory, the source and every file it includes
     * (the compiler's own dependency list), so an edited header is a new object. The list of
     * the last run is reused: while the files it names are unchanged the includes are the
     * same, and an object for them exists; when one changed (no object for the new contents)
     * the compiler lists the includes again, which may now be others. */
    char dmf[4500];
    char *rule = NULL;
    if (dep_manifest_path(dmf, sizeof dmf, dir, stem, cc, incdir, source, err) ||
        read_manifest(dmf, &rule, err))
        return NULL;
    int fresh = !rule;
    if (fresh && !(rule = list_dependencies(dir, stem, cc, inc, source, dmf, log, err)))
        return NULL;
    char rec[4600];
    record_path(rec, sizeof rec, dmf);
    stat_key key;
    int keyed = !files_key(cc, incdir, rule, &key);
    uint64_t h = 0;
    int recorded = keyed ? read_record(rec, key.h, &h, err) : 0;
    if (recorded < 0) {
        free(rule);
        return NULL;
    }
    if (!recorded)
        h = object_hash(cc, incdir, rule);
    object_path(so, sizeof so, dir, stem, h);
    if (!fresh && lstat(so, &stt) != 0) {
        free(rule);
        if (!(rule = list_dependencies(dir, stem, cc, inc, source, dmf, log, err)))
            return NULL;
        keyed = !files_key(cc, incdir, rule, &key);
        recorded = 0;
        h = object_hash(cc, incdir, rule);
        object_path(so, sizeof so, dir, stem, h);
    }
    free(rule);
    if (lstat(so, &stt) != 0) {
        snprintf(tmp, sizeof tmp, "%s.%ld.tmp", so, (long)getpid());
        char *argv[] = {(char *)cc, "-std=c11", "-D_DEFAULT_SOURCE", "-O2", "-fPIC",
                        "-shared", "-Wall", inc, "-o", tmp, (char *)source, "-lm", NULL};
        if (compile_step(argv, source, cc, log, err)) {
            unlink(tmp);
            return NULL;
        }
        /* the compiler made the object with the umask's mode (0775 under umask 002): the
         * cache holds only what the user alone may change */
        if (chmod(tmp, 0700) || rename(tmp, so)) {
            RC_ERR(err, RC_ERR_IO, "cannot store %s: %s", so, strerror(errno));
            unlink(tmp);
            return NULL;
        }
    }
    if (keyed && !recorded)
        write_record(rec, &key, h);
    int fd = rc_model_cache_open(so, "the compiled system", err);
    if (fd < 0)
        return NULL;
    char fdpath[64];
    snprintf(fdpath, sizeof fdpath, "/proc/self/fd/%d", fd);
    void *dl = dlopen(fdpath, RTLD_NOW | RTLD_LOCAL);
    close(fd);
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
    if (check_dfdt(sys, source, err)) {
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
