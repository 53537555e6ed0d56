/* coll — monitors: max, min, rms and frequency-weighted rms of the outputs over one response
 * period, the system's further measures (crest factor, vibration dose value, Sperling's index,
 * root-sum-square combinations; base.h rc_measure_kind), the system's user columns, and the L2
 * norm of the orbit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../la/la_impl.h"
#include "coll_impl.h"

/* The state u (n entries) at one quadrature node of an interval from the interval's ncol + 1
 * rows (rows, n apart) and the node's Lagrange basis l (ncol + 1 values): u[c] = sum_i l[i]
 * rows[i n + c], each sum from 0 in increasing i. */
typedef void (*node_state_fn)(const double *l, const double *rows, int n, int ncol, double *u);

struct rc_monitor {
    rc_error err;
    const rc_system *sys;
    int n, npar, nout, count;
    int nl2;         /* the L2 norm is over the first nl2 states */
    char **names;
    int *kind, *out; /* per monitor: 0 max, 1 min, 2 rms, 3 wrms, 4 a measure, 5 a user column;
                        its output (the column's index for user columns) */
    int *meas;       /* per monitor: the system's measure index (kind 4), else -1 */
    rc_gauss quad;   /* quadrature rule (set per evaluation from NCOL) */
    int quad_s;
    rc_la_fft *fft;
    double *ys;      /* samples at the mesh points and quadrature nodes: ns x nout */
    double *taus;    /* sample times of the extremum seeds */
    double *yu;      /* samples at the nsu uniform times of the DFT: nsu x nout */
    double *yend;    /* the outputs m->uo at tau = 1 (room for nout) */
    int nsu;
    /* the interpolation nodes on [0, 1] (0, the quadrature nodes, 1) and their barycentric
     * weights, for the quad_s of quad */
    double bx[RC_GAUSS_MAX + 2], bw[RC_GAUSS_MAX + 2], bw5[RC_GAUSS_MAX + 2];
    /* lag[k * (ncol + 1) + i]: the Lagrange basis of the solution's ncol + 1 equidistant rows
     * of an interval at its quadrature node c_k (the same for every interval) */
    double lag[RC_GAUSS_MAX * (RC_NCOL_MAX + 1)];
    node_state_fn node_state; /* the node states' kernel for m->n and node_ncol (node_kernel) */
    int node_ncol;
    int nuo;         /* the outputs the uniform samples are for (weighted, or in a measure) */
    int *uo;         /* their indices (nuo) */
    double *rng;     /* per output: its range over the mesh points and nodes (nout) */
    double *sq;      /* integrals of the squared outputs */
    int ns;
    rc_la_fft *fft2; /* length 2 ns: the weighted signals of the measures */
    double *spec;    /* a weighted spectrum, ns/2 + 1 complex values */
    double *aw;      /* a weighted signal at 2 ns uniform times */
    int nsm;         /* ns the measure buffers are sized for */
    /* what m->aw holds: the output and weighting whose signal was synthesised last in this
     * evaluation (aw_out < 0: nothing; spectrum() clears it), so that a crest factor and a
     * VDV of one weighted output share one pair of transforms */
    int aw_out;
    rc_response_fn aw_w;
    void *aw_ctx;
    double *u, *y, *pbuf;
};

RC_ERROR_ACCESSORS(monitor)

enum { MON_MAX, MON_MIN, MON_RMS, MON_WRMS, MON_MEASURE, MON_USER };

/* m->uo, m->nuo: the outputs whose uniform samples a column takes (a wrms column, or an
 * output of a measure), in increasing order; the others are never sampled uniformly. */
static void uniform_outputs(rc_monitor *m)
{
    m->nuo = 0;
    for (int o = 0; o < m->nout; o++) {
        int need = rc_system_output_weighted(m->sys, o);
        for (int j = 0; j < rc_system_measure_count(m->sys) && !need; j++) {
            const rc_measure_def *d = rc_system_measure(m->sys, j);
            for (int i = 0; i < d->nout; i++)
                need |= d->out[i] == o;
        }
        if (need)
            m->uo[m->nuo++] = o;
    }
}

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
    int nmeas = rc_system_measure_count(sys);
    int nuser = rc_system_ncolumns(sys);
    cnt += nmeas + nuser;
    m->count = cnt;
    m->names = rc_calloc((size_t)(cnt ? cnt : 1), sizeof(char *));
    m->kind = rc_calloc((size_t)(cnt ? cnt : 1), sizeof(int));
    m->out = rc_calloc((size_t)(cnt ? cnt : 1), sizeof(int));
    m->meas = rc_calloc((size_t)(cnt ? cnt : 1), sizeof(int));
    m->u = rc_calloc((size_t)m->n, sizeof(double));
    m->y = rc_calloc((size_t)(m->nout ? m->nout : 1), sizeof(double));
    m->pbuf = rc_calloc((size_t)(m->npar ? m->npar : 1), sizeof(double));
    m->sq = rc_calloc((size_t)(m->nout ? m->nout : 1), sizeof(double));
    m->yend = rc_calloc((size_t)(m->nout ? m->nout : 1), sizeof(double));
    m->rng = rc_calloc((size_t)(m->nout ? m->nout : 1), sizeof(double));
    m->uo = rc_calloc((size_t)(m->nout ? m->nout : 1), sizeof(int));
    if (!m->names || !m->kind || !m->out || !m->meas || !m->u || !m->y || !m->pbuf || !m->sq ||
        !m->yend || !m->rng || !m->uo) {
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
            m->meas[k] = -1;
        }
    }
    for (int j = 0; j < nmeas; j++, k++) {
        const rc_measure_def *d = rc_system_measure(sys, j);
        if (!(m->names[k] = rc_strdup(d->name))) {
            rc_monitor_free(m);
            return NULL;
        }
        m->kind[k] = MON_MEASURE;
        m->out[k] = d->out[0];
        m->meas[k] = j;
    }
    for (int i = 0; i < nuser; i++, k++) {
        if (!(m->names[k] = rc_strdup(rc_system_column_name(sys, i)))) {
            rc_monitor_free(m);
            return NULL;
        }
        m->kind[k] = MON_USER;
        m->out[k] = i;
        m->meas[k] = -1;
    }
    uniform_outputs(m);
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
    free(m->meas);
    rc_la_fft_free(m->fft);
    rc_la_fft_free(m->fft2);
    free(m->spec);
    free(m->aw);
    free(m->ys);
    free(m->taus);
    free(m->yu);
    free(m->yend);
    free(m->rng);
    free(m->uo);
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
    return (m && k >= 0 && k < m->count && m->kind[k] != MON_USER) ? m->out[k] : -1;
}

/* The user columns of s into values (the other monitors are not touched). */
static int user_columns(rc_monitor *m, const rc_sol *s, double *values)
{
    for (int k = 0; k < m->count; k++) {
        if (m->kind[k] != MON_USER)
            continue;
        int st = rc_system_eval_column(m->sys, m->out[k], s, &values[k], &m->err);
        if (st)
            return st;
    }
    return 0;
}

const char *rc_monitor_name(const rc_monitor *m, int k)
{
    return (m && k >= 0 && k < m->count) ? m->names[k] : NULL;
}

const char *rc_monitor_unit(const rc_monitor *m, int k)
{
    if (!m || k < 0 || k >= m->count)
        return "";
    if (m->kind[k] == MON_MEASURE)
        return rc_system_measure(m->sys, m->meas[k])->unit;
    if (m->kind[k] == MON_USER)
        return rc_system_column_unit(m->sys, m->out[k]);
    return rc_system_output_unit(m->sys, m->out[k]);
}

/* Output `out` of solution s at tau (evaluated alone: a deflection needs no right-hand side). */
static int output_at(rc_monitor *m, const rc_sol *s, double tau, int out, double *val)
{
    rc_sol_eval(s, tau, m->u, NULL);
    int st = rc_system_eval_outputs_select(m->sys, s->period * tau, m->u, s->par, &out, 1, m->y,
                                           &m->err);
    if (st)
        return st;
    *val = m->y[out];
    return 0;
}

/* Golden-section search for the maximum of g(x) (evaluated by g(ctx, x, &v): 0, or a status
 * that ends the search and is returned) on the bracket [a, b], to a bracket of tol; the
 * largest value found into *vmax. */
typedef int (*golden_fn)(void *ctx, double x, double *v);
static int golden_max(golden_fn g, void *ctx, double a, double b, double tol, double *vmax)
{
    const double gr = 0.6180339887498949;
    double x1 = b - gr * (b - a), x2 = a + gr * (b - a), f1, f2;
    int st;
    if ((st = g(ctx, x1, &f1)) || (st = g(ctx, x2, &f2)))
        return st;
    for (int it = 0; it < 60 && b - a > tol; it++) {
        if (f1 > f2) {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - gr * (b - a);
            if ((st = g(ctx, x1, &f1)))
                return st;
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + gr * (b - a);
            if ((st = g(ctx, x2, &f2)))
                return st;
        }
    }
    *vmax = fmax(f1, f2);
    return 0;
}

/* Refinement of an extremum of output `out` (sign = +1 for a maximum, -1 for a minimum) from
 * the best sample at t[1], value f[1], and its neighbours t[0] < t[1] < t[2] (values f[0],
 * f[2]), which bracket it: Brent's method (R. P. Brent, Algorithms for Minimization without
 * Derivatives, Prentice-Hall, 1973, ch. 5), parabolic steps through the three best points
 * while they shrink the bracket fast enough, golden sections otherwise. The neighbours are the
 * first parabola's other two points, so the first step is already the vertex through the
 * three samples (Brent's own start, from one point, takes two golden sections first). It ends
 * when a parabolic step gains at most vtol on the best value: on a smooth output the parabola
 * converges superlinearly, so the gain still to come is below the last one; at a kink (a
 * stop's corner) the parabola is rejected, golden sections shrink the bracket, and the search
 * ends as Brent's does, at a bracket within 1e-9 in tau. *best becomes the best value seen
 * when that beats it. Returns 0 or the output evaluation's status. */
#define REFINE_TOL 1e-13 /* of the output's range over the samples */
static int refine(rc_monitor *m, const rc_sol *s, int out, const double t[3], const double f[3],
                  double sign, double vtol, double *best)
{
    const double cgold = 0.3819660112501051; /* (3 - sqrt 5) / 2 */
    const double tol = 2.5e-10;              /* in tau: the final bracket is within 1e-9 */
    /* minimize g = -sign f: x the best point, w the second best, v the previous w */
    int lw = -sign * f[0] <= -sign * f[2] ? 0 : 2;
    double a = t[0], b = t[2], x = t[1], w = t[lw], v = t[2 - lw];
    double gx = -sign * f[1], gw = -sign * f[lw], gv = -sign * f[2 - lw];
    double d = 0, e = b - a;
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
            int done = parabolic && gx - gu <= vtol;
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
            if (done)
                break;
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
    double fx = -sign * gx;
    if (sign * fx > sign * *best)
        *best = fx;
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

/* uniform sample buffers for ns samples per output */
static int ensure_uniform(rc_monitor *m, int ns)
{
    if (m->nsu >= ns)
        return 0;
    free(m->yu);
    m->yu = malloc(sizeof(double) * (size_t)ns * (m->nout ? m->nout : 1));
    m->nsu = m->yu ? ns : 0;
    return m->nsu ? 0 : RC_ERR(&m->err, RC_ERR_NOMEM, "out of memory");
}

/* m->bx, m->bw: the nodes 0, c_1 .. c_qs, 1 of one mesh interval (on [0, 1]; m->quad with
 * quad_s = qs set) and their barycentric weights 1 / prod_{l != i} (x_i - x_l); m->bw5 the
 * weights of the first qs + 1 nodes alone (all but the interval's end). From the rule's own
 * 1 / prod_{m != l} (c_l - c_m) (quad.lead), times the factors of the two ends. */
static void interp_nodes(rc_monitor *m, int qs)
{
    double p0 = 1, p1 = 1; /* prod_k (0 - c_k), prod_k (1 - c_k) */
    m->bx[0] = 0;
    for (int k = 0; k < qs; k++) {
        double c = m->quad.c[k];
        m->bx[k + 1] = c;
        m->bw5[k + 1] = m->quad.lead[k] / c;
        m->bw[k + 1] = m->bw5[k + 1] / (c - 1);
        p0 *= -c;
        p1 *= 1 - c;
    }
    m->bx[qs + 1] = 1;
    m->bw5[0] = 1 / p0;
    m->bw[0] = -m->bw5[0];
    m->bw[qs + 1] = 1 / p1;
}

/* m->lag: the Lagrange basis of the ncol + 1 equidistant rows i / ncol of an interval at its
 * qs quadrature nodes (m->quad set), l_i(c) = prod_{l != i} (ncol c - l) / (i - l). */
static void node_basis(rc_monitor *m, int ncol, int qs)
{
    for (int k = 0; k < qs; k++) {
        double x = ncol * m->quad.c[k];
        for (int i = 0; i <= ncol; i++) {
            double v = 1;
            for (int l = 0; l <= ncol; l++)
                if (l != i)
                    v *= (x - l) / (i - l);
            m->lag[k * (ncol + 1) + i] = v;
        }
    }
}

/* node_state_fn's sums, inlined into each kernel below so that literal n and ncol unroll them
 * (the same operations in the same order at every size: the states are bit for bit the same
 * whichever kernel computes them). */
#define MON_UNROLL _Pragma("GCC unroll 8")
RC_LA_INLINE void node_sums(const double *l, const double *rows, int n, int ncol, double *u)
{
    MON_UNROLL
    for (int c = 0; c < n; c++) {
        double v = 0;
        MON_UNROLL
        for (int i = 0; i <= ncol; i++)
            v += l[i] * rows[(size_t)i * n + c];
        u[c] = v;
    }
}

/* node_state_fn for any n and ncol */
static void node_state_any(const double *l, const double *rows, int n, int ncol, double *u)
{
    node_sums(l, rows, n, ncol, u);
}

/* node_state_fn for NCOL 4 (AUTO's default) and any n */
static void node_state_c4(const double *l, const double *rows, int n, int ncol, double *u)
{
    (void)ncol;
    node_sums(l, rows, n, 4, u);
}

/* node_state_fn for NCOL 4 and n = N (its arguments n and ncol are these) */
#define NODE_STATE_C4(N)                                                                       \
    static void node_state_c4_n##N(const double *l, const double *rows, int n, int ncol,       \
                                   double *u)                                                  \
    {                                                                                          \
        (void)n;                                                                               \
        (void)ncol;                                                                            \
        node_sums(l, rows, N, 4, u);                                                           \
    }
NODE_STATE_C4(1)
NODE_STATE_C4(2)
NODE_STATE_C4(3)
NODE_STATE_C4(4)
NODE_STATE_C4(5)
NODE_STATE_C4(6)
NODE_STATE_C4(7)
NODE_STATE_C4(8)

/* The node states' kernel for n states and ncol: literal sizes for NCOL 4 and n <= 8. */
static node_state_fn node_kernel(int n, int ncol)
{
    static const node_state_fn c4[] = {node_state_c4_n1, node_state_c4_n2, node_state_c4_n3,
                                       node_state_c4_n4, node_state_c4_n5, node_state_c4_n6,
                                       node_state_c4_n7, node_state_c4_n8};
    if (ncol != 4)
        return node_state_any;
    return n >= 1 && n <= 8 ? c4[n - 1] : node_state_c4;
}

/* The state at quadrature node k of interval j of s (s->n = m->n; m->lag and m->node_state
 * set for s->ncol) into u. */
static void state_at_node(const rc_monitor *m, const rc_sol *s, int j, int k, double *u)
{
    int n = m->n, nc = s->ncol;
    const double *rows = s->u + (size_t)j * nc * n, *l = m->lag + k * (nc + 1);
    m->node_state(l, rows, n, nc, u);
}

/* The barycentric factors at x of the interpolants through the np nodes (l, sums into *den)
 * and through the first np - 1 (l5, *den5). Returns the index of the node x equals, if any
 * (the factors are then not set), else -1. */
RC_LA_INLINE int interp_factors(const rc_monitor *m, int np, double x, double *l, double *l5,
                              double *den, double *den5)
{
    double d0 = 0, d5 = 0;
    MON_UNROLL
    for (int i = 0; i < np; i++) {
        if (x == m->bx[i])
            return i;
        double d = x - m->bx[i];
        l[i] = m->bw[i] / d;
        d0 += l[i];
        if (i < np - 1) {
            l5[i] = m->bw5[i] / d;
            d5 += l5[i];
        }
    }
    *den = d0;
    *den5 = d5;
    return -1;
}

/* The outputs m->uo at the ns uniform times r / ns into m->yu (the other outputs' rows are not
 * touched). On each mesh interval the samples are first interpolated from the outputs already
 * known there, at the mesh points and the quadrature nodes (m->ys with `per` = qs + 1 samples
 * per interval, the mesh point first; m->yend at tau = 1): the polynomial through these qs + 2
 * values (degree NCOL + 2; barycentric formula, J.-P. Berrut and L. N. Trefethen, Barycentric
 * Lagrange interpolation, SIAM Review 46(3), 2004). Where it differs from the interpolant of
 * one degree less (without the interval's end) by more than INTERP_TOL of an output's range
 * over the nodes, as where a stop or a lift-off turns the outputs sharply inside the interval,
 * the interval's samples are evaluated from the solution instead. Smooth outputs, and outputs
 * linear in the state (polynomials of degree NCOL in tau), are interpolated, which costs about
 * 4 (NCOL + 3) operations per sample and output against an evaluation of the solution and of
 * the outputs. Only the outputs of m->uo decide, so that an output no column samples (a
 * deflection beside a weighted acceleration) neither costs its interpolation nor sends an
 * interval to evaluation. Returns 0 or an output evaluation's status. */
#define INTERP_TOL 1e-8
RC_LA_INLINE int uniform_samples_np(rc_monitor *m, const rc_sol *s, int qs, int ns)
{
    int per = qs + 1, np = qs + 2, nuo = m->nuo, r0 = 0, st;
    const int *uo = m->uo;
    double *rng = m->rng;
    for (int a = 0; a < nuo; a++) {
        int o = uo[a];
        const double *y = m->ys + (size_t)o * m->ns;
        double lo = m->yend[o], hi = lo;
        for (int r = 0; r < s->ntst * per; r++) {
            lo = y[r] < lo ? y[r] : lo;
            hi = y[r] > hi ? y[r] : hi;
        }
        rng[o] = hi - lo;
    }
    for (int j = 0; j < s->ntst && r0 < ns; j++) {
        double a = s->mesh[j], h = s->mesh[j + 1] - a;
        int r1 = r0; /* the samples r0 .. r1 - 1 lie in [mesh j, mesh j+1) (the last: to 1) */
        while (r1 < ns && (j == s->ntst - 1 || (double)r1 / ns < s->mesh[j + 1]))
            r1++;
        int exact = 0;
        for (int r = r0; r < r1 && !exact; r++) {
            double l[RC_GAUSS_MAX + 2], l5[RC_GAUSS_MAX + 2], den = 1, den5 = 1;
            int at = interp_factors(m, np, ((double)r / ns - a) / h, l, l5, &den, &den5);
            for (int b = 0; b < nuo && !exact; b++) {
                int o = uo[b];
                const double *y = m->ys + (size_t)o * m->ns + (size_t)j * per;
                double yl = j + 1 < s->ntst ? y[per] : m->yend[o], v = 0, v5 = 0;
                if (at >= 0) {
                    v = at < np - 1 ? y[at] : yl;
                } else {
                    MON_UNROLL
                    for (int i = 0; i < np - 1; i++) {
                        v += l[i] * y[i];
                        v5 += l5[i] * y[i];
                    }
                    v = (v + l[np - 1] * yl) / den;
                    exact = fabs(v - v5 / den5) > INTERP_TOL * rng[o];
                }
                m->yu[(size_t)o * m->nsu + r] = v;
            }
        }
        for (int r = r0; r < r1 && exact; r++) {
            double tau = (double)r / ns;
            rc_sol_eval(s, tau, m->u, NULL);
            if ((st = rc_system_eval_outputs_select(m->sys, s->period * tau, m->u, s->par, uo, nuo,
                                                    m->y, &m->err)))
                return st;
            for (int b = 0; b < nuo; b++)
                m->yu[(size_t)uo[b] * m->nsu + r] = m->y[uo[b]];
        }
        r0 = r1;
    }
    return 0;
}

/* uniform_samples_np, with the literal rule size of NCOL 4 (qs = 5: the interpolants' loops
 * unrolled) or any other. */
static int uniform_samples(rc_monitor *m, const rc_sol *s, int qs, int ns)
{
    return qs == 5 ? uniform_samples_np(m, s, 5, ns) : uniform_samples_np(m, s, qs, ns);
}

/* W(f) of weighting i of measure d (1 when it has none). */
static void response(const rc_measure_def *d, int i, double f, double *re, double *im)
{
    *re = 1;
    *im = 0;
    if (d->w[i])
        d->w[i](f, re, im, d->wctx[i]);
}

/* Value of measure d for an equilibrium, whose outputs are m->y (base.h: a_w = W(0) y). */
static double measure_const(const rc_monitor *m, const rc_measure_def *d)
{
    double acc = 0;
    for (int i = 0; i < d->nout; i++) {
        double re, im;
        response(d, i, 0.0, &re, &im);
        double a = hypot(re, im) * fabs(m->y[d->out[i]]);
        acc += a * a;
    }
    double a = sqrt(acc);
    switch (d->kind) {
    case RC_MEASURE_CREST:
        return a > 0 ? 1.0 : 0.0;
    case RC_MEASURE_VDV:
        return pow(d->param, 0.25) * a;
    case RC_MEASURE_SPERLING:
        return 0.0;
    case RC_MEASURE_RSS:
        return d->param * a;
    default:
        return a;
    }
}

/* Buffers and the second transform of the measures for ns samples per period (allocated when
 * ns grows, not per evaluation). */
static int ensure_measure_ws(rc_monitor *m, int ns)
{
    if (m->nsm == ns)
        return 0;
    rc_la_fft_free(m->fft2);
    free(m->spec);
    free(m->aw);
    m->fft2 = rc_la_fft_create(2 * ns);
    m->spec = malloc(sizeof(double) * (size_t)(ns + 2));
    m->aw = malloc(sizeof(double) * (size_t)(2 * ns));
    m->nsm = (m->fft2 && m->spec && m->aw) ? ns : 0;
    return m->nsm ? 0 : RC_ERR(&m->err, RC_ERR_NOMEM, "out of memory");
}

/* m->spec = the DFT X_q = sum_r y_r e^(-2 pi i q r/ns), q = 0..ns/2, of output o's ns uniform
 * samples (m->ys), times W(q/T) of weighting i of d when `weighted`. */
static void spectrum(rc_monitor *m, const rc_measure_def *d, int i, int weighted, double T,
                     int ns)
{
    m->aw_out = -1;
    double *in = rc_la_fft_in(m->fft);
    memcpy(in, m->yu + (size_t)d->out[i] * m->nsu, sizeof(double) * (size_t)ns);
    const double *X = rc_la_fft_exec(m->fft);
    for (int q = 0; q <= ns / 2; q++) {
        double re = 1, im = 0, xr = X[2 * q], xi = X[2 * q + 1];
        if (weighted)
            response(d, i, T > 0 ? q / T : 0.0, &re, &im);
        m->spec[2 * q] = re * xr - im * xi;
        m->spec[2 * q + 1] = re * xi + im * xr;
    }
}

/* Mean square of the signal whose DFT is m->spec (Parseval). */
static double spec_ms(const rc_monitor *m, int ns)
{
    double acc = 0;
    for (int q = 0; q <= ns / 2; q++) {
        double mult = (q == 0 || q == ns / 2) ? 1.0 : 2.0;
        acc += mult * (m->spec[2 * q] * m->spec[2 * q] + m->spec[2 * q + 1] * m->spec[2 * q + 1]);
    }
    return acc / ((double)ns * ns);
}

/* The signal of m->spec without its Nyquist term, a(tau) = (Y_0 + 2 sum_{q=1}^{ns/2-1}
 * Re(Y_q e^(2 pi i q tau)))/ns, at tau = r/(2 ns) into m->aw, by one real forward transform:
 * for Z Hermitian (Z_k = A_k + i B_k, A even, B odd in k) the real sequence g = A - B has
 * the transform G_r = sum A_k cos(2 pi k r/N) + i sum B_k sin(2 pi k r/N), so that
 * sum_k Z_k e^(+2 pi i k r/N) = Re G_r - Im G_r. On 2 ns points the mean of a^4 (degree
 * 2 ns - 4) is exact. */
static void synthesise(rc_monitor *m, int ns)
{
    int n2 = 2 * ns, h = ns / 2 - 1;
    double *g = rc_la_fft_in(m->fft2);
    memset(g, 0, sizeof(double) * (size_t)n2);
    g[0] = m->spec[0];
    for (int q = 1; q <= h; q++) {
        g[q] = m->spec[2 * q] - m->spec[2 * q + 1];
        g[n2 - q] = m->spec[2 * q] + m->spec[2 * q + 1];
    }
    const double *G = rc_la_fft_exec(m->fft2);
    for (int r = 0; r <= ns; r++)
        m->aw[r] = (G[2 * r] - G[2 * r + 1]) / ns;
    /* G of a real sequence is Hermitian: G_{n2-r} = conj(G_r) */
    for (int r = ns + 1; r < n2; r++)
        m->aw[r] = (G[2 * (n2 - r)] + G[2 * (n2 - r) + 1]) / ns;
}

/* |a(tau)| of m->spec's signal (as in synthesise), summed directly. */
static double abs_at(const rc_monitor *m, int ns, double tau)
{
    const double tp = 2 * 3.14159265358979323846;
    double c1 = cos(tp * tau), s1 = sin(tp * tau), c = 1, sn = 0, acc = m->spec[0];
    for (int q = 1; q < ns / 2; q++) {
        double cn = c * c1 - sn * s1;
        sn = sn * c1 + c * s1;
        c = cn;
        acc += 2 * (m->spec[2 * q] * c - m->spec[2 * q + 1] * sn);
    }
    return fabs(acc) / ns;
}

typedef struct abs_ctx {
    const rc_monitor *m;
    int ns;
} abs_ctx;

/* abs_at for golden_max */
static int abs_signal(void *ctx, double tau, double *v)
{
    const abs_ctx *a = ctx;
    *v = abs_at(a->m, a->ns, tau);
    return 0;
}

/* max |a| over the period: the largest of the 2 ns samples, refined by golden-section search
 * between its neighbours (the peak lies there when the weighted signal's harmonics are well
 * below the sampling's ns/2, as the weightings' low-pass makes them). */
static double peak(const rc_monitor *m, int ns)
{
    int n2 = 2 * ns, best = 0;
    for (int r = 1; r < n2; r++)
        if (fabs(m->aw[r]) > fabs(m->aw[best]))
            best = r;
    abs_ctx ac = {m, ns};
    double v = 0;
    golden_max(abs_signal, &ac, (best - 1.0) / n2, (best + 1.0) / n2, 1e-10, &v);
    return fmax(fabs(m->aw[best]), v);
}

/* Value of measure d of an orbit of period T from the ns uniform samples in m->ys. */
static double measure_orbit(rc_monitor *m, const rc_measure_def *d, double T, int ns)
{
    if (d->kind == RC_MEASURE_RSS || d->kind == RC_MEASURE_RMS) {
        double acc = 0;
        for (int i = 0; i < d->nout; i++) {
            spectrum(m, d, i, 1, T, ns);
            acc += spec_ms(m, ns);
        }
        return (d->kind == RC_MEASURE_RSS ? d->param : 1.0) * sqrt(acc);
    }
    if (d->kind == RC_MEASURE_SPERLING) {
        spectrum(m, d, 0, 0, T, ns);
        double acc = 0;
        for (int q = 1; q < ns / 2 && T > 0; q++) {
            double f = q / T, re, im;
            response(d, 0, f, &re, &im);
            double amp = d->param * 2 * hypot(m->spec[2 * q], m->spec[2 * q + 1]) / ns;
            acc += amp * amp * amp * hypot(re, im) / f;
        }
        return 0.896 * pow(acc, 0.1);
    }
    /* crest factor and VDV: the weighted signal a_w at 2 ns times, reused when the last
     * one synthesised in this evaluation is of the same output and weighting */
    if (m->aw_out != d->out[0] || m->aw_w != d->w[0] || m->aw_ctx != d->wctx[0]) {
        spectrum(m, d, 0, 1, T, ns);
        synthesise(m, ns);
        m->aw_out = d->out[0];
        m->aw_w = d->w[0];
        m->aw_ctx = d->wctx[0];
    }
    double s2 = 0, s4 = 0;
    for (int r = 0; r < 2 * ns; r++) {
        double a2 = m->aw[r] * m->aw[r];
        s2 += a2;
        s4 += a2 * a2;
    }
    s2 /= 2 * ns;
    s4 /= 2 * ns;
    if (d->kind == RC_MEASURE_VDV)
        return pow(d->param * s4, 0.25);
    return s2 > 0 ? peak(m, ns) / sqrt(s2) : 0.0;
}

int rc_monitor_eval_sol(rc_monitor *m, const rc_sol *s, double *values, double *l2)
{
    int nout = m->nout, st;
    rc_error_clear(&m->err);
    if (s->ntst == 0) {
        if ((st = rc_system_eval_outputs(m->sys, 0.0, s->u, s->par, m->y, &m->err)))
            return st;
        for (int k = 0; k < m->count; k++) {
            if (m->kind[k] == MON_USER)
                continue;
            double y = m->y[m->out[k]];
            switch (m->kind[k]) {
            case MON_MAX:
            case MON_MIN:
                values[k] = y;
                break;
            case MON_RMS:
                values[k] = fabs(y);
                break;
            case MON_MEASURE:
                values[k] = measure_const(m, rc_system_measure(m->sys, m->meas[k]));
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
        return user_columns(m, s, values);
    }
    /* quadrature exact for squares of the degree-NCOL polynomials */
    int qs = s->ncol + 1 > RC_GAUSS_MAX ? RC_GAUSS_MAX : s->ncol + 1;
    if (m->quad_s != qs || m->node_ncol != s->ncol) {
        if (rc_gauss_init(&m->quad, qs))
            return RC_ERR(&m->err, RC_ERR_LAPACK, "quadrature rule failed");
        m->quad_s = qs;
        interp_nodes(m, qs);
        node_basis(m, s->ncol, qs);
        m->node_state = node_kernel(m->n, s->ncol);
        m->node_ncol = s->ncol;
    }
    /* One pass over the mesh points and the quadrature nodes of every interval: the squares
     * integrate by the Gauss rule, and the samples seed the search for the extrema. */
    int per = qs + 1, nseed = s->ntst * per;
    int any_w = 0;
    for (int k = 0; k < m->count; k++)
        any_w |= m->kind[k] == MON_WRMS || m->kind[k] == MON_MEASURE;
    /* uniform samples for the DFT of weighted outputs (enough for the mesh's resolution) */
    int ns = 256;
    while (any_w && ns < 2 * s->ntst * s->ncol && ns < (1 << 16))
        ns *= 2;
    if ((st = ensure_samples(m, nseed)) || (any_w && (st = ensure_uniform(m, ns))))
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
            /* the mesh point is the interval's first row; the nodes from the tabulated basis
             * (the same in every interval: no search, no divisions) */
            const double *u = s->u + (size_t)j * s->ncol * m->n;
            if (k) {
                state_at_node(m, s, j, k - 1, m->u);
                u = m->u;
            }
            if ((st = rc_system_eval_outputs(m->sys, s->period * tau, u, s->par, m->y, &m->err)))
                return st;
            for (int i = 0; i < m->nl2; i++)
                l2acc += w * u[i] * u[i];
            for (int i = 0; i < nout; i++) {
                sq[i] += w * m->y[i] * m->y[i];
                m->ys[(size_t)i * m->ns + r] = m->y[i];
            }
        }
    }
    if (l2)
        *l2 = sqrt(l2acc);
    int seen = -1, imax = 0, imin = 0;
    for (int k = 0; k < m->count; k++) {
        if (m->kind[k] == MON_USER)
            continue;
        int o = m->out[k];
        const double *ys = m->ys + (size_t)o * m->ns;
        if (m->kind[k] == MON_RMS) {
            values[k] = sqrt(sq[o]);
            continue;
        }
        if (m->kind[k] == MON_WRMS || m->kind[k] == MON_MEASURE)
            continue;
        /* the samples' largest and smallest (their first places), once for an output's max
         * and min columns */
        if (o != seen) {
            seen = o;
            imax = imin = 0;
            for (int r = 1; r < nseed; r++) {
                imax = ys[r] > ys[imax] ? r : imax;
                imin = ys[r] < ys[imin] ? r : imin;
            }
        }
        double sign = m->kind[k] == MON_MAX ? 1.0 : -1.0, lo = ys[imin], hi = ys[imax];
        int best = m->kind[k] == MON_MAX ? imax : imin;
        double v = ys[best];
        /* the neighbours across the period's end are the samples of the other end */
        int ra = best > 0 ? best - 1 : nseed - 1, rb = best + 1 < nseed ? best + 1 : 0;
        double t[3] = {best > 0 ? taus[ra] : taus[ra] - 1, taus[best],
                       best + 1 < nseed ? taus[rb] : 1 + taus[rb]};
        double f[3] = {ys[ra], v, ys[rb]};
        if ((st = refine(m, s, o, t, f, sign, REFINE_TOL * (hi - lo), &v)))
            return st;
        values[k] = v;
    }
    if (any_w) {
        /* the last interval's own end, its last row (rc_sol_eval(1) would take tau = 0) */
        memcpy(m->u, s->u + (size_t)s->ntst * s->ncol * m->n, sizeof(double) * (size_t)m->n);
        if ((st = rc_system_eval_outputs_select(m->sys, s->period, m->u, s->par, m->uo, m->nuo,
                                                m->yend, &m->err)))
            return st;
        if ((st = uniform_samples(m, s, qs, ns)))
            return st;
        rc_la_fft *fft = m->fft;
        if (rc_la_fft_len(fft) != ns) {
            rc_la_fft_free(m->fft);
            fft = m->fft = rc_la_fft_create(ns);
            if (!fft)
                return RC_ERR(&m->err, RC_ERR_NOMEM, "out of memory");
        }
        if (rc_system_measure_count(m->sys) && (st = ensure_measure_ws(m, ns)))
            return st;
        m->aw_out = -1; /* the samples are this orbit's: nothing synthesised from them yet */
        for (int k = 0; k < m->count; k++) {
            if (m->kind[k] == MON_MEASURE)
                values[k] = measure_orbit(m, rc_system_measure(m->sys, m->meas[k]), s->period,
                                          ns);
            if (m->kind[k] != MON_WRMS)
                continue;
            int o = m->out[k];
            double *in = rc_la_fft_in(fft);
            memcpy(in, m->yu + (size_t)o * m->nsu, sizeof(double) * (size_t)ns);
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
    return user_columns(m, s, values);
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
