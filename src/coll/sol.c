/* coll — stored solutions: creation, copies, evaluation by the interval polynomials. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "coll_impl.h"

rc_sol *rc_sol_create(int kind, int n, int npar, int ntst, int ncol)
{
    if (n < 1 || npar < 0)
        return NULL;
    if (kind == RC_PROBLEM_EQUILIBRIUM) {
        ntst = 0;
        ncol = 0;
    } else if (ntst < 1 || ncol < 1 || ncol > RC_NCOL_MAX) {
        return NULL;
    }
    rc_sol *s = rc_calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->kind = kind;
    s->n = n;
    s->npar = npar;
    s->ntst = ntst;
    s->ncol = ncol;
    s->mult = 1;
    s->mesh = rc_calloc((size_t)ntst + 1, sizeof(double));
    s->u = rc_calloc((size_t)rc_sol_rows(s) * n, sizeof(double));
    s->par = rc_calloc((size_t)(npar ? npar : 1), sizeof(double));
    if (!s->mesh || !s->u || !s->par) {
        rc_sol_free(s);
        return NULL;
    }
    for (int j = 0; j <= ntst; j++)
        s->mesh[j] = ntst ? (double)j / ntst : 0;
    return s;
}

void rc_sol_free(rc_sol *s)
{
    if (!s)
        return;
    free(s->mesh);
    free(s->u);
    free(s->par);
    free(s);
}

rc_sol *rc_sol_copy(const rc_sol *s)
{
    if (!s)
        return NULL;
    rc_sol *d = rc_sol_create(s->kind, s->n, s->npar, s->ntst, s->ncol);
    if (d)
        rc_sol_copy_into(d, s);
    return d;
}

int rc_sol_rows(const rc_sol *s) { return s->ntst ? s->ntst * s->ncol + 1 : 1; }

double rc_sol_tau(const rc_sol *s, int r)
{
    if (!s->ntst)
        return 0;
    int j = r / s->ncol, i = r % s->ncol;
    if (j >= s->ntst)
        return 1;
    return s->mesh[j] + (double)i / s->ncol * (s->mesh[j + 1] - s->mesh[j]);
}

void rc_sol_eval(const rc_sol *s, double tau, double *u, double *du)
{
    int n = s->n;
    if (!s->ntst) {
        if (u)
            memcpy(u, s->u, sizeof(double) * (size_t)n);
        if (du)
            memset(du, 0, sizeof(double) * (size_t)n);
        return;
    }
    tau -= floor(tau);
    if (tau >= 1)
        tau = 0;
    int lo = 0, hi = s->ntst - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (s->mesh[mid] <= tau)
            lo = mid;
        else
            hi = mid - 1;
    }
    int j = lo, m = s->ncol;
    double h = s->mesh[j + 1] - s->mesh[j], x = (tau - s->mesh[j]) / h;
    const double *rows = s->u + (size_t)j * m * n;
    double w[RC_NCOL_MAX + 1];
    if (!du) {
        /* second barycentric formula; exact at the nodes */
        double den;
        int node = rc_sol_value_weights(m, x, w, &den);
        if (node >= 0) {
            memcpy(u, rows + (size_t)node * n, sizeof(double) * (size_t)n);
            return;
        }
        for (int c = 0; c < n; c++) {
            double v = 0;
            for (int i = 0; i <= m; i++)
                v += w[i] * rows[(size_t)i * n + c];
            u[c] = v / den;
        }
        return;
    }
    /* value and derivative from the Lagrange basis and its derivative */
    double dw[RC_NCOL_MAX + 1], dnm[RC_NCOL_MAX + 1];
    rc_sol_node_products(m, dnm);
    rc_sol_deriv_weights(m, x, dnm, w, dw);
    for (int c = 0; c < n; c++) {
        double v = 0, dv = 0;
        for (int i = 0; i <= m; i++) {
            v += w[i] * rows[(size_t)i * n + c];
            dv += dw[i] * rows[(size_t)i * n + c];
        }
        if (u)
            u[c] = v;
        du[c] = dv / h;
    }
}

/* Integrals over [0, 1] of the Lagrange basis of the m + 1 equally spaced nodes l/m (closed
 * Newton-Cotes weights), by a Gauss rule exact for their degree m. */
static int newton_cotes(int m, double *W)
{
    rc_gauss g;
    if (rc_gauss_init(&g, m / 2 + 1))
        return -1;
    const double *bw = rc_kbary[m];
    for (int l = 0; l <= m; l++)
        W[l] = 0;
    for (int q = 0; q < g.s; q++) {
        /* the barycentric form, or the node itself (the middle Gauss node is 1/2) */
        double den = 0, w[RC_NCOL_MAX + 1];
        int node = -1;
        for (int l = 0; l <= m && node < 0; l++) {
            double d = g.c[q] - (double)l / m;
            if (d == 0)
                node = l;
            else
                den += w[l] = bw[l] / d;
        }
        for (int l = 0; l <= m; l++)
            W[l] += node >= 0 ? (l == node ? g.b[q] : 0) : g.b[q] * w[l] / den;
    }
    return 0;
}

double rc_sol_integral(const rc_sol *s, int i)
{
    if (!s || i < 0 || i >= s->n)
        return NAN;
    if (!s->ntst)
        return s->u[i];
    int m = s->ncol, n = s->n;
    double W[RC_NCOL_MAX + 1], acc = 0;
    if (m < 1 || m > RC_NCOL_MAX || newton_cotes(m, W))
        return NAN;
    for (int j = 0; j < s->ntst; j++) {
        const double *rows = s->u + (size_t)j * m * n;
        double v = 0;
        for (int l = 0; l <= m; l++)
            v += W[l] * rows[(size_t)l * n + i];
        acc += (s->mesh[j + 1] - s->mesh[j]) * v;
    }
    return acc;
}

void rc_sol_mesh_resample(const rc_sol *s, int ntst, double *mesh)
{
    /* the mesh as a piecewise-linear function of the interval index, sampled at ntst + 1
     * equally spaced indices: the same point density, and the mesh itself for ntst = s->ntst */
    mesh[0] = 0;
    mesh[ntst] = 1;
    for (int i = 1; i < ntst; i++) {
        if (s->ntst == ntst) {
            mesh[i] = s->mesh[i];
            continue;
        }
        double x = (double)i * s->ntst / ntst;
        int j = (int)x;
        if (j >= s->ntst)
            j = s->ntst - 1;
        mesh[i] = s->mesh[j] + (x - j) * (s->mesh[j + 1] - s->mesh[j]);
    }
}

int rc_sol_copy_into(rc_sol *d, const rc_sol *s)
{
    if (d->kind != s->kind || d->n != s->n || d->npar != s->npar || d->ntst != s->ntst ||
        d->ncol != s->ncol)
        return RC_ERR_ARG;
    d->mult = s->mult;
    d->period = s->period;
    memcpy(d->mesh, s->mesh, sizeof(double) * (size_t)(s->ntst + 1));
    memcpy(d->u, s->u, sizeof(double) * (size_t)rc_sol_rows(s) * s->n);
    if (s->npar)
        memcpy(d->par, s->par, sizeof(double) * (size_t)s->npar);
    return RC_OK;
}
