/* coll — Gauss-Legendre collocation tables.
 *
 * Nodes and weights by the Golub-Welsch algorithm (eigenvalues of the Jacobi matrix of the
 * Legendre polynomials, LAPACK dstev), mapped to [0, 1]. The Runge-Kutta matrix
 * a_kl = int_0^{c_k} l_l is integrated with the same s-point rule on [0, c_k], exact because
 * l_l has degree s-1; l_l is evaluated in product form, avoiding Vandermonde matrices. */
#include <math.h>
#include <string.h>

#include "../la/la.h"
#include "coll_impl.h"

int rc_gauss_init(rc_gauss *g, int s)
{
    if (s < 1 || s > RC_GAUSS_MAX)
        return RC_ERR_ARG;
    memset(g, 0, sizeof *g);
    g->s = s;
    double d[RC_GAUSS_MAX], e[RC_GAUSS_MAX], Z[RC_GAUSS_MAX * RC_GAUSS_MAX], work[2 * RC_GAUSS_MAX];
    for (int k = 0; k < s; k++) {
        d[k] = 0;
        if (k < s - 1) {
            double m = k + 1;
            e[k] = m / sqrt(4 * m * m - 1);
        }
    }
    if (rc_la_stev(s, d, e, Z, s, work))
        return RC_ERR_LAPACK;
    for (int k = 0; k < s; k++) {
        g->c[k] = 0.5 * (d[k] + 1);
        g->b[k] = Z[(size_t)s * k] * Z[(size_t)s * k]; /* 2 v0^2 on [-1,1] -> v0^2 on [0,1] */
    }
    /* symmetrize against rounding: c_k + c_{s-1-k} = 1, equal weights */
    for (int k = 0; k < s / 2; k++) {
        double c = 0.5 * (g->c[k] + 1 - g->c[s - 1 - k]);
        double b = 0.5 * (g->b[k] + g->b[s - 1 - k]);
        g->c[k] = c;
        g->c[s - 1 - k] = 1 - c;
        g->b[k] = g->b[s - 1 - k] = b;
    }
    if (s % 2)
        g->c[s / 2] = 0.5;
    for (int l = 0; l < s; l++) {
        double prod = 1;
        for (int m = 0; m < s; m++)
            if (m != l)
                prod *= g->c[l] - g->c[m];
        g->lead[l] = 1 / prod;
    }
    for (int k = 0; k < s; k++) {
        double L[RC_GAUSS_MAX];
        rc_gauss_basis(g, g->c[k], NULL, L);
        for (int l = 0; l < s; l++)
            g->a[k * s + l] = L[l];
    }
    return RC_OK;
}

static void lagrange(const rc_gauss *g, double x, double *l)
{
    int s = g->s;
    for (int j = 0; j < s; j++) {
        double v = g->lead[j];
        for (int m = 0; m < s; m++)
            if (m != j)
                v *= x - g->c[m];
        l[j] = v;
    }
}

void rc_gauss_basis(const rc_gauss *g, double sigma, double *l, double *L)
{
    int s = g->s;
    if (l)
        lagrange(g, sigma, l);
    if (L) {
        double tmp[RC_GAUSS_MAX];
        for (int j = 0; j < s; j++)
            L[j] = 0;
        for (int q = 0; q < s; q++) {
            lagrange(g, sigma * g->c[q], tmp);
            for (int j = 0; j < s; j++)
                L[j] += g->b[q] * tmp[j];
        }
        for (int j = 0; j < s; j++)
            L[j] *= sigma;
    }
}
