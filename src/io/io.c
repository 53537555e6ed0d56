/* io — b/s/d files: writing point by point, reading solutions and branch tables. */
#define __STDC_WANT_IEC_60559_BFP_EXT__ 1 /* strfromd (ISO/IEC TS 18661-1, C23) */
#include "io.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#define RC_IO_VERSION "ridecont 0.1"

/* strfromd: glibc from 2.25 (ISO/IEC TS 18661-1); elsewhere the numbers go through snprintf */
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 25))
#define RC_IO_STRFROMD 1
#endif

/* A text formatted in memory and written whole by emit(); its buffer is kept and reused from
 * point to point (it grows to the largest block and then allocates no more). */
typedef struct rc_text {
    char *buf;
    size_t len, cap;
    int failed; /* an allocation failed: the text is incomplete */
} rc_text;

struct rc_output {
    rc_error err;
    const rc_system *sys;
    int fd_b, fd_s, fd_d; /* -1 when not open */
    char path_b[4096], path_s[4096], path_d[4096];
    int label_offset, branch_offset;
    int header_done;
    int kind, icp, nmon;
    char **monnames, **monunits;

    double *ybuf;
    rc_text text[3]; /* the b row, the d row, the s block of a point */
    char note[1024];
    char notice[RC_ERRMSG_MAX]; /* what opening repaired, "" when nothing */
};

RC_ERROR_ACCESSORS(output)

/* Opens one of the run's files. Every mode appends (the writer always adds at the end); a
 * file to replace is truncated only once the run's lock is held (truncate_file). */
static int open_file(const char *path, int mode, rc_error *err)
{
    int flags = O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC;
    if (mode == RC_OUTPUT_CREATE)
        flags |= O_EXCL;
    int fd = open(path, flags, 0644);
    if (fd < 0) {
        if (errno == EEXIST)
            RC_ERR(err, RC_ERR_IO,
                   "%s " RC_EXISTS_NOT_REPLACED, path);
        else
            RC_ERR(err, RC_ERR_IO, "cannot open %s: %s", path, strerror(errno));
    }
    return fd;
}

/* Empties a regular file (a device such as /dev/null given as a file is left alone). */
static int truncate_file(int fd, const char *path, rc_error *err)
{
    struct stat st;
    if (fstat(fd, &st) == 0 && !S_ISREG(st.st_mode))
        return RC_OK;
    if (ftruncate(fd, 0))
        return RC_ERR(err, RC_ERR_IO, "cannot truncate %s: %s", path, strerror(errno));
    return RC_OK;
}

/* The lock on a run: an exclusive flock on its b-file, held while the output is open. Two
 * writers of the same files would interleave blocks and repeat branch numbers and labels,
 * so a second one is refused at once rather than made to wait. */
static int lock_run(int fd, const char *path, rc_error *err)
{
    if (flock(fd, LOCK_EX | LOCK_NB) == 0)
        return RC_OK;
    if (errno == EWOULDBLOCK)
        return RC_ERR(err, RC_ERR_IO,
                      "%s is being written by another ridecont run; wait until it ends or "
                      "write to other files", path);
    return RC_ERR(err, RC_ERR_IO, "cannot lock %s: %s", path, strerror(errno));
}

/* Writes one formatted row or block with a single write (a signal or a kill between two
 * points never leaves half of it); when the disk is full or the write fails part way, the
 * part written is cut off again, so the file ends with the last whole row or block. */
static int emit(rc_output *o, int fd, const char *path, const char *buf, size_t len)
{
    off_t start = lseek(fd, 0, SEEK_END);
    size_t done = 0;
    while (done < len) {
        ssize_t n = write(fd, buf + done, len - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            int e = n < 0 ? errno : ENOSPC;
            if (done > 0 && start >= 0 && ftruncate(fd, start) == 0)
                return RC_ERR(&o->err, RC_ERR_IO,
                              "writing %s failed: %s (its incomplete last entry was removed)",
                              path, strerror(e));
            return RC_ERR(&o->err, RC_ERR_IO, "writing %s failed: %s", path, strerror(e));
        }
        done += (size_t)n;
    }
    return RC_OK;
}

/* Room for `more` characters and the terminating NUL at the end of t; 0, or -1 (t->failed
 * set) when the buffer cannot grow. */
static int text_reserve(rc_text *t, size_t more)
{
    if (t->failed)
        return -1;
    if (t->len + more + 1 <= t->cap)
        return 0;
    size_t cap = t->cap ? t->cap : 256;
    while (cap < t->len + more + 1)
        cap *= 2;
    char *b = realloc(t->buf, cap);
    if (!b) {
        t->failed = 1;
        return -1;
    }
    t->buf = b;
    t->cap = cap;
    return 0;
}

/* Appends the NUL-terminated s, padded with spaces to `width` characters (on the left when
 * width > 0, on the right when width < 0, as printf's %*s and %-*s). */
static void text_pad(rc_text *t, int width, const char *s)
{
    size_t n = strlen(s), w = (size_t)(width < 0 ? -width : width);
    size_t pad = w > n ? w - n : 0;
    if (text_reserve(t, n + pad))
        return;
    if (width > 0) {
        memset(t->buf + t->len, ' ', pad);
        t->len += pad;
    }
    memcpy(t->buf + t->len, s, n);
    t->len += n;
    if (width < 0) {
        memset(t->buf + t->len, ' ', pad);
        t->len += pad;
    }
    t->buf[t->len] = '\0';
}

/* Appends what printf(fmt, ...) prints (headers and other rare lines). */
static void text_printf(rc_text *t, const char *fmt, ...)
{
    va_list ap, aq;
    va_start(ap, fmt);
    va_copy(aq, ap);
    char small[256];
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n >= 0 && (size_t)n < sizeof small) {
        text_pad(t, 0, small);
    } else if (n >= 0 && !text_reserve(t, (size_t)n)) {
        vsnprintf(t->buf + t->len, (size_t)n + 1, fmt, aq);
        t->len += (size_t)n;
    } else if (n < 0) {
        t->failed = 1;
    }
    va_end(aq);
}

/* Appends v as printf's "%*d" with this width. */
static void text_int(rc_text *t, int width, int v)
{
    char d[16];
    int k = (int)sizeof d - 1;
    d[k] = '\0';
    unsigned u = v < 0 ? 0u - (unsigned)v : (unsigned)v;
    do {
        d[--k] = (char)('0' + u % 10);
        u /= 10;
    } while (u);
    if (v < 0)
        d[--k] = '-';
    text_pad(t, width, d + k);
}

/* ---- decimal digits of a double, printf's %.Pe without printf -------------------------------
 * x is scaled by a power of ten into [10^P, 10^(P+1)) in double-double arithmetic (a pair hi
 * + lo, about 106 bits; T. J. Dekker, A floating-point technique for extending the available
 * precision, Numer. Math. 18, 1971), whose relative error after the at most 20 operations is
 * below 2^-96; the integer nearest to the scaled value is the digits. When the scaled value
 * lies within that error of a half-way point (or |x| is outside 1e-290 .. 1e300, not 0) the
 * rounding is not decided and the caller converts with strfromd, which is exact: the result
 * is always printf's. */
typedef struct dd {
    double hi, lo;
} dd;

static dd dd_mul(dd a, dd b)
{
    double p = a.hi * b.hi, e = fma(a.hi, b.hi, -p) + (a.hi * b.lo + a.lo * b.hi);
    dd r = {p + e, 0};
    r.lo = e - (r.hi - p);
    return r;
}

static dd dd_div(dd a, dd b)
{
    double q1 = a.hi / b.hi;
    dd t = dd_mul((dd){q1, 0}, b);
    double r = ((a.hi - t.hi) - t.lo + a.lo) / b.hi; /* a.hi - t.hi is exact */
    dd q = {q1 + r, 0};
    q.lo = r - (q.hi - q1);
    return q;
}

/* 10^k, 0 <= k <= 340, by binary powering (10^1 .. 10^16 exact, then within 2^-100). */
static dd dd_pow10(int k)
{
    dd r = {1, 0}, b = {10, 0};
    while (k) {
        if (k & 1)
            r = dd_mul(r, b);
        b = dd_mul(b, b);
        k >>= 1;
    }
    return r;
}

/* The digits of a finite x as printf's "%.{prec}e" (prec 2 .. 17) into d: 0, or -1 when the
 * rounding is not decided here (then nothing is written). */
static int digits_e(double x, int prec, char *d)
{
    double a = fabs(x);
    if (!(a == 0 || (a >= 1e-290 && a <= 1e300)) || prec < 1 || prec > 17)
        return -1;
    static const double kTen[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9,
                                  1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18};
    int E = a > 0 ? (int)floor(log10(a)) : 0;
    uint64_t D = 0;
    for (int tries = 0; tries < 3 && a > 0; tries++) {
        int k = prec - E;
        dd y = k >= 0 ? dd_mul((dd){a, 0}, dd_pow10(k)) : dd_div((dd){a, 0}, dd_pow10(-k));
        /* y against the powers of ten as the pair's value (hi may round up to one) */
        double lo10 = kTen[prec], hi10 = kTen[prec + 1];
        if (y.hi < lo10 || (y.hi == lo10 && y.lo < 0)) {
            E--;
            continue;
        }
        if (y.hi > hi10 || (y.hi == hi10 && y.lo >= 0)) {
            E++;
            continue;
        }
        double fh = floor(y.hi), fl = floor(y.lo);
        double r = (y.hi - fh) + (y.lo - fl); /* both parts exact, in [0, 2) */
        D = (uint64_t)fh + (uint64_t)(int64_t)fl; /* fl may be negative: modular sum */
        if (r >= 1) {
            D++;
            r -= 1;
        }
        double tol = y.hi * 0x1p-96 + 0x1p-50;
        if (fabs(r - 0.5) <= tol)
            return -1; /* too close to a half-way point to decide here */
        D += r > 0.5;
        if (D >= (uint64_t)kTen[prec + 1]) { /* rounded up to the next power of ten */
            D /= 10;
            E++;
        }
        break;
    }
    if (a > 0 && (D < (uint64_t)kTen[prec] || D >= (uint64_t)kTen[prec + 1]))
        return -1; /* the decimal exponent was not found: left to the exact conversion */
    char m[24];
    for (int i = prec; i >= 0; i--) {
        m[i] = (char)('0' + D % 10);
        D /= 10;
    }
    int n = 0;
    if (signbit(x))
        d[n++] = '-';
    d[n++] = m[0];
    d[n++] = '.';
    memcpy(d + n, m + 1, (size_t)prec);
    n += prec;
    d[n++] = 'e';
    d[n++] = E < 0 ? '-' : '+';
    int ae = E < 0 ? -E : E;
    if (ae >= 100)
        d[n++] = (char)('0' + ae / 100);
    d[n++] = (char)('0' + ae / 10 % 10);
    d[n++] = (char)('0' + ae % 10);
    d[n] = '\0';
    return 0;
}

void rc_io_format_e(char *buf, size_t len, double x, int prec)
{
    char d[48];
    if (len == 0)
        return;
    if (digits_e(x, prec, d) != 0) {
#ifdef RC_IO_STRFROMD
        const char *f = prec == 17 ? "%.17e" : prec == 13 ? "%.13e" : prec == 2 ? "%.2e" : NULL;
        if (f)
            strfromd(d, sizeof d, f, x);
        else
#endif
            snprintf(d, sizeof d, "%.*e", prec, x);
    }
    size_t n = strlen(d);
    if (n >= len)
        n = len - 1;
    memcpy(buf, d, n);
    buf[n] = '\0';
}

/* Appends a finite x as printf's " %*.*e" with this width and precision: a space, then the
 * number right-aligned in `width`. The digits are rc_io_format_e's: glibc takes its slow path
 * for every printf call once any custom conversion is registered, as libquadmath does for
 * __float128 (it is loaded with gfortran's runtime, which LAPACK and SLICOT need), and its
 * exact conversion is general-purpose multi-precision arithmetic. */
static void text_e(rc_text *t, int width, int prec, double x)
{
    char d[48];
    rc_io_format_e(d, sizeof d, x, prec);
    text_pad(t, 0, " ");
    text_pad(t, width, d);
}

/* Control characters (a newline in a name would start a new row) written as \n, \t, \r or
 * \xHH, so header lines stay single lines. */
static void escape_text(char *dst, size_t cap, const char *src)
{
    size_t n = 0;
    for (const unsigned char *p = (const unsigned char *)src; *p && n + 5 < cap; p++) {
        if (*p >= 0x20 && *p != 0x7f)
            dst[n++] = (char)*p;
        else if (*p == '\n' || *p == '\t' || *p == '\r') {
            dst[n++] = '\\';
            dst[n++] = *p == '\n' ? 'n' : *p == '\t' ? 't' : 'r';
        } else
            n += (size_t)snprintf(dst + n, cap - n, "\\x%02x", *p);
    }
    dst[n] = '\0';
}

/* Largest label and branch already in the run's files (0 when none), after cutting off an
 * incomplete block at the end of the s-file (note: what was cut, "" when nothing). Labels come
 * from the s-file's blocks and the b-file's LAB column: a b row whose s block a kill or a full
 * disk kept out still owns its number. Files that cannot be read are an error: appending would
 * reuse their labels. */
static int scan_existing(rc_output *o, char *note, size_t len, rc_error *err)
{
    if (rc_sfile_drop_incomplete_tail(o->path_s, note, len, err))
        return err->status;
    struct stat st;
    if (stat(o->path_s, &st) == 0) {
        rc_sfile_index *x = rc_sfile_scan(o->path_s, err);
        if (!x)
            return err->status;
        o->label_offset = x->max_label;
        rc_sfile_index_free(x);
    }
    int lab_b = 0;
    if (rc_table_scan_max(o->path_b, &o->branch_offset, &lab_b, err))
        return err->status;
    if (lab_b > o->label_offset)
        o->label_offset = lab_b;
    return RC_OK;
}

rc_output *rc_output_open(const char *dir, const char *name, const rc_system *sys,
                          const rc_cont *c, int mode, rc_error *err)
{
    rc_output *o = rc_calloc(1, sizeof *o);
    if (!o) {
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    o->sys = sys;
    snprintf(o->path_b, sizeof o->path_b, "%s/b.%s", dir, name);
    snprintf(o->path_s, sizeof o->path_s, "%s/s.%s", dir, name);
    snprintf(o->path_d, sizeof o->path_d, "%s/d.%s", dir, name);
    char tail_note[RC_ERRMSG_MAX] = "";
    if (mode == RC_OUTPUT_APPEND) {
        struct stat st;
        if (stat(o->path_b, &st) != 0)
            mode = RC_OUTPUT_CREATE;
    }
    if (mode == RC_OUTPUT_CREATE) {
        /* refuse before creating anything */
        const char *paths[3] = {o->path_b, o->path_s, o->path_d};
        for (int i = 0; i < 3; i++) {
            struct stat st;
            if (stat(paths[i], &st) == 0) {
                RC_ERR(err, RC_ERR_IO,
                       "%s " RC_EXISTS_NOT_REPLACED,
                       paths[i]);
                free(o);
                return NULL;
            }
        }
    }
    o->fd_s = o->fd_d = -1;
    o->fd_b = open_file(o->path_b, mode, err);
    if (o->fd_b < 0 || lock_run(o->fd_b, o->path_b, err) ||
        (mode == RC_OUTPUT_REPLACE && truncate_file(o->fd_b, o->path_b, err))) {
        rc_output_close(o);
        return NULL;
    }
    /* under the lock: no other writer adds labels or cuts the s-file meanwhile */
    if (mode == RC_OUTPUT_APPEND && scan_existing(o, tail_note, sizeof tail_note, err)) {
        rc_output_close(o);
        return NULL;
    }
    o->fd_s = open_file(o->path_s, mode, err);
    o->fd_d = o->fd_s >= 0 ? open_file(o->path_d, mode, err) : -1;
    if (o->fd_d < 0 ||
        (mode == RC_OUTPUT_REPLACE && (truncate_file(o->fd_s, o->path_s, err) ||
                                       truncate_file(o->fd_d, o->path_d, err)))) {
        rc_output_close(o);
        return NULL;
    }
    if (tail_note[0]) {
        snprintf(o->notice, sizeof o->notice, "%s", tail_note);
        if (rc_output_comment(o, tail_note)) {
            rc_error_copy(err, &o->err);
            rc_output_close(o);
            return NULL;
        }
    }
    o->kind = rc_cont_problem(c);
    o->icp = rc_cont_parameter(c);
    o->nmon = rc_cont_monitor_count(c);
    o->monnames = rc_calloc((size_t)(o->nmon ? o->nmon : 1), sizeof(char *));
    o->monunits = rc_calloc((size_t)(o->nmon ? o->nmon : 1), sizeof(char *));
    o->ybuf = rc_calloc((size_t)rc_system_nout(sys) + 1, sizeof(double));
    if (!o->monnames || !o->monunits || !o->ybuf) {
        rc_output_close(o);
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    for (int k = 0; k < o->nmon; k++) {
        o->monnames[k] = rc_strdup(rc_cont_monitor_name(c, k));
        o->monunits[k] = rc_strdup(rc_cont_monitor_unit(c, k));
        if (!o->monnames[k] || !o->monunits[k]) {
            rc_output_close(o);
            RC_ERR(err, RC_ERR_NOMEM, "out of memory");
            return NULL;
        }
    }
    return o;
}

const char *rc_output_notice(const rc_output *o) { return o->notice; }

void rc_output_set_note(rc_output *o, const char *note)
{
    if (o && note)
        escape_text(o->note, sizeof o->note, note);
}

int rc_output_comment(rc_output *o, const char *text)
{
    char line[1100];
    escape_text(line + 3, sizeof line - 4, text);
    memcpy(line, "#! ", 3);
    size_t n = strlen(line);
    line[n++] = '\n';
    return emit(o, o->fd_d, o->path_d, line, n);
}

void rc_output_close(rc_output *o)
{
    if (!o)
        return;
    /* closing the b-file releases the run's lock, so it goes last */
    if (o->fd_s >= 0)
        close(o->fd_s);
    if (o->fd_d >= 0)
        close(o->fd_d);
    if (o->fd_b >= 0)
        close(o->fd_b);
    for (int k = 0; k < o->nmon; k++) {
        free(o->monnames ? o->monnames[k] : NULL);
        free(o->monunits ? o->monunits[k] : NULL);
    }
    free(o->monnames);
    free(o->monunits);
    free(o->ybuf);
    for (int i = 0; i < 3; i++)
        free(o->text[i].buf);
    free(o);
}

int rc_output_label(const rc_output *o, int label)
{
    return label > 0 ? label + o->label_offset : 0;
}

int rc_output_branch(const rc_output *o, int br) { return br + o->branch_offset; }

const char *rc_output_path(const rc_output *o, char which)
{
    return which == 'b' ? o->path_b : which == 's' ? o->path_s : o->path_d;
}

/* parameter order in the files: the continued parameter first, then the others */
static int par_at(const rc_output *o, int npar, int k)
{
    if (o->icp < 0)
        return k;
    if (k == 0)
        return o->icp;
    return k <= o->icp ? k - 1 : k;
    (void)npar;
}

/* The header lines of the b-file (into fb) and the d-file (into fd). */
static void write_headers(rc_output *o, const rc_point *p, rc_text *fb, rc_text *fd)
{
    const rc_system *sys = o->sys;
    int npar = p->npar, orbit = p->kind != RC_PROBLEM_EQUILIBRIUM;
    int appended = o->branch_offset > 0;
    if (appended) {
        text_printf(fb, "\n\n");
        text_printf(fd, "\n\n");
    }
    rc_text *f[2] = {fb, fd};
    for (int i = 0; i < 2; i++) {
        text_printf(f[i], "# %s %s file\n", RC_IO_VERSION, i == 0 ? "branch" : "diagnostics");
        char model[512];
        escape_text(model, sizeof model, rc_system_name(sys));
        text_printf(f[i], "# model: %s\n", model);
        text_printf(f[i], "# problem: %s; continued parameter: %s; NTST %d; NCOL %d\n",
                rc_problem_name(p->kind),
                p->icp >= 0 ? rc_system_par_name(sys, p->icp) : "(none)", p->ntst, p->ncol);
        if (o->note[0])
            text_printf(f[i], "# %s\n", o->note);
    }
    /* units, one per column ("-" for none), then the column names */
    text_printf(fb, "# units: %s %s %s %s", "-", "-", "-", "-");
    for (int k = 0; k < npar; k++) {
        const char *u = rc_system_par_unit(sys, par_at(o, npar, k));
        text_printf(fb, " %s", *u ? u : "-");
    }
    if (orbit)
        text_printf(fb, " %s", *rc_system_time_unit(sys) ? rc_system_time_unit(sys) : "-");
    text_printf(fb, " -");
    for (int k = 0; k < o->nmon; k++) {
        const char *u = o->monunits[k];
        text_printf(fb, " %s", *u ? u : "-");
    }
    text_printf(fb, " - -\n");
    text_printf(fb, "# %4s %6s %3s %5s", "BR", "PT", "TY", "LAB");
    for (int k = 0; k < npar; k++)
        text_printf(fb, " %21s", rc_system_par_name(sys, par_at(o, npar, k)));
    if (orbit)
        text_printf(fb, " %21s", "PERIOD");
    text_printf(fb, " %21s", "L2");
    for (int k = 0; k < o->nmon; k++)
        text_printf(fb, " %21s", o->monnames[k]);
    text_printf(fb, " %4s %21s\n", "STAB", "MU");
    text_printf(fd, "# %4s %6s %3s %5s %5s %21s %21s %5s %9s", "BR", "PT", "TY", "LAB", "ITERS",
            "DS", "ARCLENGTH", "NTST", "ERR");
    for (int k = 0; k < p->nmult; k++) {
        char re[32], im[32];
        snprintf(re, sizeof re, orbit ? "re(mu%d)" : "re(lambda%d)", k + 1);
        snprintf(im, sizeof im, orbit ? "im(mu%d)" : "im(lambda%d)", k + 1);
        text_printf(fd, " %21s %21s", re, im);
    }
    text_printf(fd, "\n");
    o->header_done = 1;
}

static int finite_point(const rc_point *p)
{
    if (!rc_all_finite(p->par, (size_t)p->npar) || !isfinite(p->period) || !isfinite(p->l2) ||
        !isfinite(p->mu) || !isfinite(p->ds) || !isfinite(p->arclength))
        return 0;
    if (!rc_all_finite(p->mon, (size_t)p->nmon) ||
        !rc_all_finite(p->mult_re, (size_t)p->nmult) ||
        !rc_all_finite(p->mult_im, (size_t)p->nmult))
        return 0;
    const rc_sol *s = p->sol;
    if (s && !rc_all_finite(s->u, (size_t)rc_sol_rows(s) * s->n))
        return 0;
    return 1;
}

/* The s-file block of a labelled point, into f. */
static void write_solution(rc_output *o, const rc_point *p, int label, int branch, rc_text *f)
{
    const rc_sol *s = p->sol;
    const rc_system *sys = o->sys;
    text_printf(f, "#@ label=%d type=%s branch=%d point=%d problem=%s n=%d npar=%d ntst=%d ncol=%d "
               "mult=%d period=%.17g\n",
            label, rc_point_type_str(p->type), branch, p->pt, rc_problem_name(s->kind), s->n,
            s->npar, s->ntst, s->ncol, s->mult, s->period);
    text_printf(f, "#@ par");
    for (int k = 0; k < s->npar; k++)
        text_printf(f, " %s=%.17g", rc_system_par_name(sys, k), s->par[k]);
    text_printf(f, "\n#@ mesh");
    for (int j = 0; j <= s->ntst; j++)
        text_printf(f, " %.17g", s->mesh[j]);
    /* the branch direction (a BP restart switches branches with it) */
    const rc_sol *tg = p->tangent;
    if (tg && (tg->ntst != s->ntst || tg->ncol != s->ncol || tg->n != s->n))
        tg = NULL;
    if (tg) {
        text_printf(f, "\n#@ tangent period=%.17g", tg->period);
        for (int k = 0; k < tg->npar; k++)
            text_printf(f, " %s=%.17g", rc_system_par_name(sys, k), tg->par[k]);
    }
    /* the outputs at each row, when they can all be evaluated, follow the states */
    int nout = rc_system_nout(sys), with_out = 1;
    double *y = o->ybuf;
    rc_error e;
    for (int r = 0; r < rc_sol_rows(s) && with_out; r++)
        if (rc_system_eval_outputs(sys, s->period * rc_sol_tau(s, r), s->u + (size_t)r * s->n,
                                   s->par, y, &e))
            with_out = 0;
    text_printf(f, "\n#@ columns tau=1 states=2-%d", s->n + 1);
    int tcol = s->n + 2 + (with_out ? nout : 0);
    if (with_out)
        text_printf(f, " outputs=%d-%d", s->n + 2, s->n + 1 + nout);
    if (tg)
        text_printf(f, " tangent=%d-%d", tcol, tcol + s->n - 1);
    text_printf(f, " time=tau*period\n# %22s", "tau");
    for (int i = 0; i < s->n; i++)
        text_printf(f, " %24s", rc_system_state_name(sys, i));
    for (int i = 0; with_out && i < nout; i++)
        text_printf(f, " %24s", rc_system_output_name(sys, i));
    for (int i = 0; tg && i < s->n; i++) {
        char h[80];
        snprintf(h, sizeof h, "d(%s)", rc_system_state_name(sys, i));
        text_printf(f, " %24s", h);
    }
    text_printf(f, "\n");
    for (int r = 0; r < rc_sol_rows(s); r++) {
        const double *u = s->u + (size_t)r * s->n;
        double tau = rc_sol_tau(s, r);
        text_pad(f, 0, " ");
        text_e(f, 24, 17, tau);
        for (int i = 0; i < s->n; i++)
            text_e(f, 24, 17, u[i]);
        if (with_out && !rc_system_eval_outputs(sys, s->period * tau, u, s->par, y, &e))
            for (int i = 0; i < nout; i++)
                text_e(f, 24, 17, y[i]);
        for (int i = 0; tg && i < s->n; i++)
            text_e(f, 24, 17, tg->u[(size_t)r * s->n + i]);
        text_pad(f, 0, "\n");
    }
    text_printf(f, "\n\n");
}

/* The columns every b and d row starts with, printf's "  %4d %6d  %-3s%5d". */
static void text_row_start(rc_text *t, int branch, int pt, const char *ty, int label)
{
    text_pad(t, 0, "  ");
    text_int(t, 4, branch);
    text_pad(t, 0, " ");
    text_int(t, 6, pt);
    text_pad(t, 0, "  ");
    text_pad(t, -3, ty);
    text_int(t, 5, label);
}

/* The b and d rows go out before the s block: when the disk fills up, every completed row
 * is kept (an s block is the largest write). Each is formatted into its text of the handle. */
int rc_output_point(rc_output *o, const rc_point *p)
{
    if (!finite_point(p))
        return RC_ERR(&o->err, RC_ERR_NAN,
                      "point %d has a non-finite value; it was not written", p->pt);
    rc_text *fb = &o->text[0], *fd = &o->text[1], *fs = &o->text[2];
    for (int i = 0; i < 3; i++)
        o->text[i].len = 0;
    if (!o->header_done)
        write_headers(o, p, fb, fd);
    int label = rc_output_label(o, p->label), branch = p->br + o->branch_offset;
    int orbit = p->kind != RC_PROBLEM_EQUILIBRIUM;
    const char *ty = rc_point_type_str(p->type);
    /* then " %21.13e" per value and " %4d %21.13e" */
    text_row_start(fb, branch, p->pt, ty, label);
    for (int k = 0; k < p->npar; k++)
        text_e(fb, 21, 13, p->par[par_at(o, p->npar, k)]);
    if (orbit)
        text_e(fb, 21, 13, p->period);
    text_e(fb, 21, 13, p->l2);
    for (int k = 0; k < p->nmon; k++)
        text_e(fb, 21, 13, p->mon[k]);
    text_pad(fb, 0, " ");
    text_int(fb, 4, p->stable);
    text_e(fb, 21, 13, p->mu);
    text_pad(fb, 0, "\n");
    /* then " %5d %21.13e %21.13e %5d %9.2e" and the multipliers */
    text_row_start(fd, branch, p->pt, ty, label);
    text_pad(fd, 0, " ");
    text_int(fd, 5, p->iters);
    text_e(fd, 21, 13, p->ds);
    text_e(fd, 21, 13, p->arclength);
    text_pad(fd, 0, " ");
    text_int(fd, 5, p->ntst);
    text_e(fd, 9, 2, p->err);
    for (int k = 0; k < p->nmult; k++) {
        text_e(fd, 21, 13, p->mult_re[k]);
        text_e(fd, 21, 13, p->mult_im[k]);
    }
    text_pad(fd, 0, "\n");
    if (p->reason && p->reason[0]) {
        char reason[1024];
        escape_text(reason, sizeof reason, p->reason);
        text_printf(fd, "#! point %d %s: %s\n", p->pt, ty, reason);
    }
    if (label > 0 && p->sol)
        write_solution(o, p, label, branch, fs);
    int st = RC_OK;
    for (int i = 0; i < 3; i++)
        if (o->text[i].failed) {
            o->text[i].failed = 0;
            if (st == RC_OK)
                st = RC_ERR(&o->err, RC_ERR_NOMEM, "out of memory");
        }
    if (st == RC_OK)
        st = emit(o, o->fd_b, o->path_b, fb->buf, fb->len);
    if (st == RC_OK)
        st = emit(o, o->fd_d, o->path_d, fd->buf, fd->len);
    if (st == RC_OK && fs->len)
        st = emit(o, o->fd_s, o->path_s, fs->buf, fs->len);
    return st;
}
