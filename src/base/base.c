/* base — status strings, error records, small helpers. */
#include "base.h"
#include "sincos_impl.h"

#include <ctype.h>
#include <errno.h>
#include <sys/stat.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

const char *rc_status_str(int status)
{
    switch (status) {
#define RC_STATUS_CASE_(name, value, text)                                                     \
    case value:                                                                                \
        return text;
        RC_STATUS_LIST(RC_STATUS_CASE_)
#undef RC_STATUS_CASE_
    default:
        return status < 0 ? "unknown error" : "unknown status";
    }
}

void rc_error_clear(rc_error *e)
{
    if (!e)
        return;
    e->status = RC_OK;
    e->src_file = NULL;
    e->src_line = 0;
    e->msg[0] = '\0';
}

int rc_error_vset(rc_error *e, int status, const char *src_file, int src_line, const char *fmt,
                  va_list ap)
{
    if (!e)
        return status;
    e->status = status;
    e->src_file = src_file;
    e->src_line = src_line;
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    /* one line only: the CLI prints the message as it is */
    for (char *c = e->msg; *c; c++)
        if (*c == '\n' || *c == '\r')
            *c = ' ';
    return status;
}

int rc_error_set(rc_error *e, int status, const char *src_file, int src_line, const char *fmt,
                 ...)
{
    va_list ap;
    va_start(ap, fmt);
    rc_error_vset(e, status, src_file, src_line, fmt, ap);
    va_end(ap);
    return status;
}

int rc_error_copy(rc_error *to, const rc_error *from)
{
    if (to && from && to != from)
        *to = *from;
    return from ? from->status : RC_OK;
}

void rc_error_prefix(rc_error *e, const char *fmt, ...)
{
    if (!e)
        return;
    char head[RC_ERRMSG_MAX], old[RC_ERRMSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(head, sizeof head, fmt, ap);
    va_end(ap);
    memcpy(old, e->msg, sizeof old);
    size_t hl = strlen(head);
    if (hl >= sizeof e->msg)
        hl = sizeof e->msg - 1;
    memcpy(e->msg, head, hl);
    size_t ol = strlen(old);
    if (hl + ol >= sizeof e->msg)
        ol = sizeof e->msg - 1 - hl;
    memcpy(e->msg + hl, old, ol);
    e->msg[hl + ol] = '\0';
}

const char *rc_errmsg(const void *handle)
{
    if (!handle)
        return "no handle (out of memory?)";
    return ((const rc_error *)handle)->msg;
}

int rc_errstatus(const void *handle)
{
    if (!handle)
        return RC_ERR_NOMEM;
    return ((const rc_error *)handle)->status;
}

void *rc_calloc(size_t count, size_t size)
{
    if (count == 0 || size == 0)
        count = size = 1;
    return calloc(count, size);
}

int rc_contains_ci(const char *hay, const char *needle)
{
    size_t ln = strlen(needle);
    for (; *hay; hay++) {
        size_t k = 0;
        while (k < ln && hay[k] &&
               tolower((unsigned char)hay[k]) == tolower((unsigned char)needle[k]))
            k++;
        if (k == ln)
            return 1;
    }
    return ln == 0;
}

double rc_monotonic_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int rc_mkdirs(const char *path)
{
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s", path);
    for (char *p = tmp + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(tmp, 0755) && errno != EEXIST)
                return -1;
            *p = '/';
        }
    return (mkdir(tmp, 0755) && errno != EEXIST) ? -1 : 0;
}

char *rc_strdup(const char *s)
{
    if (!s)
        return NULL;
    size_t len = strlen(s) + 1;
    char *d = malloc(len);
    if (d)
        memcpy(d, s, len);
    return d;
}

int rc_strcasecmp(const char *a, const char *b)
{
    for (;; a++, b++) {
        int ca = tolower((unsigned char)*a), cb = tolower((unsigned char)*b);
        if (ca != cb || !ca)
            return ca - cb;
    }
}

/* the external definition of the inline function in base.h */
extern inline int rc_all_finite(const double *x, size_t count);
extern inline double rc_max_abs(const double *x, size_t count);

void rc_sincos(double x, double *sn, double *cs) { rc_sincos_inline(x, sn, cs); }
