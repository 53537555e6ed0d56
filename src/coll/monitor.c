/* coll — monitors: max, min, rms and frequency-weighted rms of the outputs over one response
 * period, and the L2 norm of the orbit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../la/la.h"
#include "coll_impl.h"

struct rc_monitor {
    rc_error err;
    const rc_system *sys;
    int n, npar, nout, count;
    int nl2;         /* the L2 norm is over the first nl2 states */
    char **names;
    int *kind, *out; /* per monitor: 0 max, 1 min, 2 rms, 3 wrms; and its output */
    rc_gauss quad;   /* quadrature rule (set per evaluation from NCOL) */
    int quad_s;
    rc_la_fft *fft;
    double *ys;      /* samples: ns x nout */
    double *taus;    /* sample times of the extremum seeds */
    double *sq;      /* integrals of the squared outputs */
    int ns;
    double *u, *y, *pbuf;
};

RC_ERROR_ACCESSORS(monitor)

enum { MON_MAX, MON_MIN, MON_RMS, MON_WRMS };

rc_monitor *rc_monitor_create(const rc_system *sys)
{
    if (!sys)
        return NULL;
    rc_monitor *m = rc_calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->sys = sys;
    m->n = rc_system_dim(sys);
    m->nl2 = m->n;
    m->npar = rc_system_npar(sys);
    m->nout = rc_system_nout(sys);
    int cnt = 0;
    for (int i = 0; i < m->nout; i++)
        cnt += 3 + (rc_system_output_weighted(sys, i) ? 1 : 0);
    m->count = cnt;
    m->names = rc_calloc((size_t)(cnt ? cnt : 1), sizeof(char *));
    m->kind = rc_calloc((size_t)(cnt ? cnt : 1), sizeof(int));
    m->out = rc_calloc((size_t)(cnt ? cnt : 1), sizeof(int));
    m->u = rc_calloc((size_t)m->n, sizeof(double));
    m->y = rc_calloc((size_t)(m->nout ? m->nout : 1), sizeof(double));
    m->pbuf = rc_calloc((size_t)(m->npar ? m->npar : 1), sizeof(double));
    m->sq = rc_calloc((size_t)(m->nout ? m->nout : 1), sizeof(double));
    if (!m->names || !m->kind || !m->out || !m->u || !m->y || !m->pbuf || !m->sq) {
        rc_monitor_free(m);
        return NULL;
    }
    static const char *const fmt[] = {"max(%s)", "min(%s)", "rms(%s)", "wrms(%s)"};
    int k = 0;
    for (int i = 0; i < m->nout; i++) {
        int nk = rc_system_output_weighted(sys, i) ? 4 : 3;
        for (int t = 0; t < nk; t++, k++) {
            const char *nm = rc_system_output_name(sys, i);
            size_t len = strlen(nm) + 8;
            m->names[k] = malloc(len);
            if (!m->names[k]) {
                rc_monitor_free(m);
                return NULL;
            }
            snprintf(m->names[k], len, fmt[t], nm);
            m->kind[k] = t;
            m->out[k] = i;
        }
    }
    return m;
}

void rc_monitor_free(rc_monitor *m)
{
    if (!m)
        return;
    if (m->names)
        for (int k = 0; k < m->count; k++)
            free(m->names[k]);
    free(m->names);
    free(m->kind);
    free(m->out);
    rc_la_fft_free(m->fft);
    free(m->ys);
    free(m->taus);
    free(m->sq);
    free(m->u);
    free(m->y);
    free(m->pbuf);
    free(m);
}

int rc_monitor_count(const rc_monitor *m) { return m ? m->count : 0; }

void rc_monitor_set_l2_states(rc_monitor *m, int nl2)
{
    if (m && nl2 >= 1 && nl2 <= m->n)
        m->nl2 = nl2;
}

int rc_monitor_output(const rc_monitor *m, int k)
{
    return (m && k >= 0 && k < m->count) ? m->out[k] : -1;
}

const char *rc_monitor_name(const rc_monitor *m, int k)
{
    return (m && k >= 0 && k < m->count) ? m->names[k] : NULL;
}

/* Output `out` of solution s at tau. */
static int output_at(rc_monitor *m, const rc_sol *s, double tau, int out, double *val)
{
    rc_sol_eval(s, tau, m->u, NULL);
    int st = rc_system_eval_outputs(m->sys, s->period * tau, m->u, s->par, m->y, &m->err);
    if (st)
        return st;
    *val = m->y[out];
    return 0;
}

/* Refinement of an extremum of output `out` bracketed by [a, b] (sign = +1 for a maximum, -1
 * for a minimum) from the best sample, at x0 inside the bracket with value f0: Brent's method
 * (R. P. Brent, Algorithms for Minimization without Derivatives, Prentice-Hall, 1973, ch. 5),
 * parabolic steps through the three best points while they shrink the bracket fast enough,
 * golden sections otherwise. On a smooth output the parabola converges superlinearly (13
 * evaluations on average on the quarter car's branch where golden sections alone took 34 for
 * the same 1e-9 in tau); at a kink (a stop's corner) it falls back to golden sections. *best becomes the best value seen when that
 * beats it. Returns 0 or the output evaluation's status. */
static int refine(rc_monitor *m, const rc_sol *s, int out, double a, double b, double x0,
                  double f0, double sign, double *best)
{
    const double cgold = 0.3819660112501051; /* (3 - sqrt 5) / 2 */
    const double tol = 2.5e-10;              /* in tau: the final bracket is within 1e-9 */
    /* minimize g = -sign f: x the best point, w the second best, v the previous w */
    double x = x0, w = x0, v = x0, gx = -sign * f0, gw = gx, gv = gx;
    double d = 0, e = 0;
    for (int it = 0; it < 100; it++) {
        double mid = 0.5 * (a + b);
        if (fabs(x - mid) <= 2 * tol - 0.5 * (b - a))
            break;
        int parabolic = 0;
        if (fabs(e) > tol) {
            double r = (x - w) * (gx - gv), q = (x - v) * (gx - gw);
            double p = (x - v) * q - (x - w) * r;
            q = 2 * (q - r);
            if (q > 0)
                p = -p;
            else
                q = -q;
            double eprev = e;
            e = d;
            /* accepted when inside the bracket and less than half the step before last */
            if (fabs(p) < fabs(0.5 * q * eprev) && p > q * (a - x) && p < q * (b - x)) {
                d = p / q;
                parabolic = 1;
                double u = x + d;
                if (u - a < 2 * tol || b - u < 2 * tol)
                    d = x < mid ? tol : -tol;
            }
        }
        if (!parabolic) {
            e = x < mid ? b - x : a - x;
            d = cgold * e;
        }
        double u = fabs(d) >= tol ? x + d : x + (d > 0 ? tol : -tol), fu;
        int st = output_at(m, s, u, out, &fu);
        if (st)
            return st;
        double gu = -sign * fu;
        if (gu <= gx) {
            if (u >= x)
                a = x;
            else
                b = x;
            v = w;
            gv = gw;
            w = x;
            gw = gx;
            x = u;
            gx = gu;
        } else {
            if (u < x)
                a = u;
            else
                b = u;
            if (gu <= gw || w == x) {
                v = w;
                gv = gw;
                w = u;
                gw = gu;
            } else if (gu <= gv || v == x || v == w) {
                v = u;
                gv = gu;
            }
        }
    }
    double f = -sign * gx;
    if (sign * f > sign * *best)
        *best = f;
    return 0;
}

/* sample buffers for at least ns samples per output */
static int ensure_samples(rc_monitor *m, int ns)
{
    if (m->ns >= ns)
        return 0;
    free(m->ys);
    free(m->taus);
    m->ys = malloc(sizeof(double) * (size_t)ns * (m->nout ? m->nout : 1));
    m->taus = malloc(sizeof(double) * (size_t)ns);
    m->ns = (m->ys && m->taus) ? ns : 0;
    return m->ns ? 0 : RC_ERR(&m->err, RC_ERR_NOMEM, "out of memory");
}

int rc_monitor_eval_sol(rc_monitor *m, const rc_sol *s, double *values, double *l2)
{
    int nout = m->nout, st;
    rc_error_clear(&m->err);
    if (s->ntst == 0) {
        if ((st = rc_system_eval_outputs(m->sys, 0.0, s->u, s->par, m->y, &m->err)))
            return st;
        for (int k = 0; k < m->count; k++) {
            double y = m->y[m->out[k]];
            switch (m->kind[k]) {
            case MON_MAX:
            case MON_MIN:
                values[k] = y;
                break;
            case MON_RMS:
                values[k] = fabs(y);
                break;
            default:
                values[k] = fabs(y) * rc_system_output_weight(m->sys, m->out[k], 0.0);
            }
        }
        if (l2) {
            double acc = 0;
            for (int i = 0; i < m->nl2; i++)
                acc += s->u[i] * s->u[i];
            *l2 = sqrt(acc);
        }
        return 0;
    }
    /* quadrature exact for squares of the degree-NCOL polynomials */
    int qs = s->ncol + 1 > RC_GAUSS_MAX ? RC_GAUSS_MAX : s->ncol + 1;
    if (m->quad_s != qs) {
        if (rc_gauss_init(&m->quad, qs))
            return RC_ERR(&m->err, RC_ERR_LAPACK, "quadrature rule failed");
        m->quad_s = qs;
    }
    /* One pass over the mesh points and the quadrature nodes of every interval: the squares
     * integrate by the Gauss rule, and the samples seed the search for the extrema. */
    int per = qs + 1, nseed = s->ntst * per;
    int any_w = 0;
    for (int k = 0; k < m->count; k++)
        any_w |= m->kind[k] == MON_WRMS;
    /* uniform samples for the DFT of weighted outputs (enough for the mesh's resolution) */
    int ns = 256;
    while (any_w && ns < 2 * s->ntst * s->ncol && ns < (1 << 16))
        ns *= 2;
    if ((st = ensure_samples(m, nseed > ns ? nseed : ns)))
        return st;
    double *sq = m->sq, *taus = m->taus, l2acc = 0;
    memset(sq, 0, sizeof(double) * (size_t)(nout ? nout : 1));
    for (int j = 0; j < s->ntst; j++) {
        double h = s->mesh[j + 1] - s->mesh[j];
        for (int k = 0; k < per; k++) {
            double tau = s->mesh[j] + (k ? m->quad.c[k - 1] * h : 0);
            double w = k ? m->quad.b[k - 1] * h : 0;
            int r = j * per + k;
            taus[r] = tau;
            rc_sol_eval(s, tau, m->u, NULL);
            if ((st = rc_system_eval_outputs(m->sys, s->period * tau, m->u, s->par, m->y,
                                             &m->err)))
                return st;
            for (int i = 0; i < m->nl2; i++)
                l2acc += w * m->u[i] * m->u[i];
            for (int i = 0; i < nout; i++) {
                sq[i] += w * m->y[i] * m->y[i];
                m->ys[(size_t)i * m->ns + r] = m->y[i];
            }
        }
    }
    if (l2)
        *l2 = sqrt(l2acc);
    for (int k = 0; k < m->count; k++) {
        int o = m->out[k];
        const double *ys = m->ys + (size_t)o * m->ns;
        if (m->kind[k] == MON_RMS) {
            values[k] = sqrt(sq[o]);
            continue;
        }
        if (m->kind[k] == MON_WRMS)
            continue;
        double sign = m->kind[k] == MON_MAX ? 1.0 : -1.0;
        int best = 0;
        for (int r = 1; r < nseed; r++)
            if (sign * ys[r] > sign * ys[best])
                best = r;
        double v = ys[best];
        double a = best > 0 ? taus[best - 1] : taus[nseed - 1] - 1;
        double b = best + 1 < nseed ? taus[best + 1] : 1 + taus[0];
        if ((st = refine(m, s, o, a, b, taus[best], v, sign, &v)))
            return st;
        values[k] = v;
    }
    if (any_w) {
        for (int r = 0; r < ns; r++) {
            double tau = (double)r / ns;
            rc_sol_eval(s, tau, m->u, NULL);
            if ((st = rc_system_eval_outputs(m->sys, s->period * tau, m->u, s->par, m->y,
                                             &m->err)))
                return st;
            for (int i = 0; i < nout; i++)
                m->ys[(size_t)i * m->ns + r] = m->y[i];
        }
        rc_la_fft *fft = m->fft;
        if (rc_la_fft_len(fft) != ns) {
            rc_la_fft_free(m->fft);
            fft = m->fft = rc_la_fft_create(ns);
            if (!fft)
                return RC_ERR(&m->err, RC_ERR_NOMEM, "out of memory");
        }
        for (int k = 0; k < m->count; k++) {
            if (m->kind[k] != MON_WRMS)
                continue;
            int o = m->out[k];
            double *in = rc_la_fft_in(fft);
            memcpy(in, m->ys + (size_t)o * m->ns, sizeof(double) * (size_t)ns);
            const double *X = rc_la_fft_exec(fft);
            double acc = 0, T = s->period;
            for (int q = 0; q <= ns / 2; q++) {
                double re = X[2 * q], im = X[2 * q + 1];
                double w = rc_system_output_weight(m->sys, o, T > 0 ? q / T : 0.0);
                double mult = (q == 0 || q == ns / 2) ? 1.0 : 2.0;
                acc += mult * (re * re + im * im) * w * w;
            }
            values[k] = sqrt(acc) / ns;
        }
    }
    return 0;
}

int rc_monitor_eval(rc_monitor *m, rc_coll *c, const double *X, double *values, double *l2)
{
    rc_sol *s = rc_sol_create(rc_coll_kind(c), rc_coll_dim(c), rc_system_npar(m->sys),
                              rc_coll_ntst(c), rc_coll_ncol(c));
    if (!s)
        return RC_ERR(&m->err, RC_ERR_NOMEM, "out of memory");
    int st = rc_coll_to_sol(c, X, s);
    if (st) {
        rc_error_copy(&m->err, (const rc_error *)c);
        rc_sol_free(s);
        return st;
    }
    st = rc_monitor_eval_sol(m, s, values, l2);
    rc_sol_free(s);
    return st;
}
