/* cont — continuing torus bifurcations (TR, Neimark-Sacker) of forced orbits in two
 * parameters.
 *
 * A torus bifurcation of a forced orbit u with response period T is a pair of multipliers
 * exp(+-i theta), 0 < theta < pi, on the unit circle: the linearization has a complex solution
 *     w' = f_u(t, u, p) w,   w(T) = exp(i theta) w(0).
 * In the rotating frame z(t) = exp(-i theta t / T) w(t) the boundary condition becomes
 * periodic, z(T) = z(0), and z' = f_u z - i (theta / T) z; with z = zr + i zi (fold.c,
 * rc_torus_system_create) the locus is the curve of solutions of
 *     u' = f,   zr' = f_u zr + (theta/T) zi,   zi' = f_u zi - (theta/T) zr,   all periodic,
 *     int <zr_ref, zr> + <zi_ref, zi> dtau = 1,   int <zr_ref, zi> - <zi_ref, zr> dtau = 0
 * in (u, zr, zi, theta) and two free parameters: the two normalizations fix the complex scale
 * of z (its modulus and phase). This is the extended system of a torus bifurcation of cycles
 * with the boundary condition w(T) = exp(i theta) w(0) (Doedel, Govaerts and Kuznetsov,
 * Computation of periodic solution bifurcations in ODEs using bordered systems, SIAM J.
 * Numer. Anal. 41 (2003) 401-435; Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed.,
 * Springer 2004, sec. 10.3), the exponential factor moved into the equations so that the
 * collocation keeps its periodic closure and theta is an ordinary free scalar (a parameter of
 * the extended system, reported as its column).
 *
 * The locus is regular while the pair is simple and 0 < theta < pi. It ends where the pair
 * becomes real: at theta = 0 (a double multiplier +1, the 1:1 resonance, where the locus
 * meets a fold curve) and at theta = pi (double -1, the 1:2 resonance, where it meets a PD
 * locus). Beyond them the same curve comes back with -theta or 2 pi - theta (the conjugate
 * pair), so the continuation stops there with a labelled point: theta and theta - pi are
 * test functions of the locus.
 *
 * An autonomous orbit (u' = T f(u, p), T unknown, with its phase condition) has the same
 * locus with the period free and the rate nu = theta / T as the parameter (fold.c): the
 * rotating frame is z' = T (f_u z - i nu z), and theta = nu T is what the ends test. The
 * trivial multiplier +1 is no solution of z(1) = z(0) while 0 < theta < pi.
 *
 * The extended monodromy is block lower triangular with the orbit's monodromy M as its
 * leading block; the orbit's multipliers are computed from the leading n x n blocks of the
 * transfer matrices, and MU is the largest modulus apart from the critical pair
 * (locus_cycle.c, with the end tests). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../la/la.h"
#include "cont_impl.h"

/* The monodromy M (n x n) of the factorization of e: Phi_{N-1} ... Phi_0; tmp n x n. */
static void monodromy(const rc_coll *e, int n, double *M, double *tmp)
{
    const double *Phi = rc_coll_transfer(e);
    int N = rc_coll_ntst(e);
    memcpy(M, Phi, sizeof(double) * (size_t)n * n);
    for (int j = 1; j < N; j++) {
        rc_la_gemm('N', 'N', n, n, n, 1.0, Phi + (size_t)j * n * n, n, M, n, 0.0, tmp, n);
        memcpy(M, tmp, sizeof(double) * (size_t)n * n);
    }
}

/* The complex pair of M nearest the unit circle: theta in (0, pi) and its eigenvector
 * vr + i vi. RC_ERR_CONFIG when M has no complex pair. */
static int critical_pair(rc_cont *c, int n, double *M, double *theta, double *vr, double *vi)
{
    int lw = rc_la_eig_lwork(n), st = 0, best = -1;
    double *VR = malloc(sizeof(double) * ((size_t)n * n + 2 * (size_t)n + (size_t)lw));
    if (!VR)
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    double *er = VR + (size_t)n * n, *ei = er + n, *work = ei + n;
    if (rc_la_eig(n, M, n, er, ei, VR, n, work, lw))
        st = RC_ERR(&c->err, RC_ERR_LAPACK, "eigenvectors of the monodromy matrix failed");
    for (int i = 0; !st && i + 1 < n; i++)
        if (ei[i] > 0 &&
            (best < 0 || fabs(hypot(er[i], ei[i]) - 1) < fabs(hypot(er[best], ei[best]) - 1)))
            best = i;
    if (!st && best < 0)
        st = RC_ERR(&c->err, RC_ERR_CONFIG,
                    "the restart point has no complex pair of multipliers: not a torus "
                    "bifurcation");
    if (!st) {
        *theta = atan2(ei[best], er[best]);
        memcpy(vr, VR + (size_t)n * best, sizeof(double) * (size_t)n);
        memcpy(vi, VR + (size_t)n * (best + 1), sizeof(double) * (size_t)n);
    }
    free(VR);
    return st;
}

/* zr, zi (rows on r's mesh) of the Floquet vector of the TR point r in the rotating frame,
 * and theta. */
static int rotating_vector(rc_cont *c, const rc_sol *r, rc_sol *zr, rc_sol *zi, double *theta)
{
    int n = r->n, st;
    double *X = NULL;
    rc_coll *e = rc_locus_base_engine(c, r, &X);
    if (!e)
        return c->err.status;
    double *dX = X + rc_coll_size(e);
    double *M = malloc(sizeof(double) * ((size_t)n * n * 2 + 2 * (size_t)n));
    if (!M) {
        st = RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    double *tmp = M + (size_t)n * n, *vr = tmp + (size_t)n * n, *vi = vr + n;
    monodromy(e, n, M, tmp);
    if ((st = critical_pair(c, n, M, theta, vr, vi)))
        goto out;
    if (rc_coll_linear_solution(e, vr, dX) || rc_coll_vec_to_sol(e, dX, zr) ||
        rc_coll_linear_solution(e, vi, dX) || rc_coll_vec_to_sol(e, dX, zi)) {
        st = RC_ERR(&c->err, RC_ERR_CONVERGENCE, "the Floquet vector of the TR point: %s",
                    rc_errmsg(e));
        goto out;
    }
    /* z = exp(-i theta tau) w at every row; z(1) = z(0) (the rows hold w(0) there) */
    double big = 0;
    int rows = rc_sol_rows(zr);
    for (int row = 0; row + 1 < rows; row++) {
        double a = *theta * rc_sol_tau(zr, row), ca = cos(a), sa = sin(a);
        double *pr = zr->u + (size_t)row * n, *pi = zi->u + (size_t)row * n;
        for (int i = 0; i < n; i++) {
            double wr = pr[i], wi = pi[i];
            pr[i] = ca * wr + sa * wi;
            pi[i] = ca * wi - sa * wr;
            big = fmax(big, hypot(pr[i], pi[i]));
        }
    }
    for (int k = 0; k < rows * n; k++) {
        zr->u[k] /= big;
        zi->u[k] /= big;
    }
    memcpy(zr->u + (size_t)(rows - 1) * n, zr->u, sizeof(double) * (size_t)n);
    memcpy(zi->u + (size_t)(rows - 1) * n, zi->u, sizeof(double) * (size_t)n);
out:
    free(M);
    free(X);
    rc_coll_free(e);
    return st;
}

int rc_locus_grow_pars(rc_cont *c, double th)
{
    int np = c->npar + 1;
    double *par = realloc(c->par, sizeof(double) * (size_t)np);
    if (par)
        c->par = par;
    double *pbuf = par ? realloc(c->pbuf, sizeof(double) * (size_t)np) : NULL;
    if (pbuf)
        c->pbuf = pbuf;
    int *set = pbuf ? realloc(c->par_set, sizeof(int) * (size_t)np) : NULL;
    if (!set)
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    c->par_set = set;
    c->par[c->npar] = th;
    c->pbuf[c->npar] = 0;
    c->par_set[c->npar] = 0;
    c->npar = np;
    return RC_OK;
}

int rc_tr_locus_setup(rc_cont *c)
{
    int n = c->n, npar = c->npar, st;
    rc_sol *r = c->restart;
    double theta = 0;
    if (r->n == n) {
        rc_sol *zr = rc_sol_create(r->kind, n, npar, r->ntst, r->ncol);
        rc_sol *zi = rc_sol_create(r->kind, n, npar, r->ntst, r->ncol);
        st = zr && zi ? rotating_vector(c, r, zr, zi, &theta)
                      : RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        const rc_sol *v[2] = {zr, zi};
        rc_sol *a = st ? NULL : rc_locus_join(r, 2, v, npar + 1);
        rc_sol_free(zr);
        rc_sol_free(zi);
        if (st)
            return st;
        if (!a)
            return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        /* an autonomous orbit's locus carries the rate theta / T */
        a->par[npar] = c->kind == RC_PROBLEM_AUTONOMOUS ? theta / r->period : theta;
        rc_sol_free(c->restart);
        c->restart = r = a;
    } else if (r->npar != npar + 1) {
        return RC_ERR(&c->err, RC_ERR_CONFIG,
                      "a point of a TR locus has %d parameters (the model's and theta); this "
                      "one has %d",
                      npar + 1, r->npar);
    }
    theta = r->par[npar];
    const char *name = c->kind == RC_PROBLEM_AUTONOMOUS
                           ? (rc_system_find_par(c->sys, "nu") < 0 ? "nu" : "TR_nu")
                           : (rc_system_find_par(c->sys, "theta") < 0 ? "theta" : "TR_theta");
    if ((st = rc_locus_grow_pars(c, theta)) ||
        (st = rc_locus_install(c, rc_torus_system_create(c->sys, name, r->mult))))
        return st;
    c->itheta = npar;
    c->locus = RC_LOCUS_TR;
    c->nl2 = n;
    c->nlt = 2; /* theta = 0 and theta = pi end the locus */
    c->ntf += c->nlt;
    return 0;
}

void rc_tr_locus_borders(rc_cont *c, const double *X)
{
    int nst = rc_coll_nstage(c->coll), nq = rc_coll_nq(c->coll), N = c->n, n = N / 3;
    const double *Y = c->Yd;
    rc_coll_stage_values(c->coll, X, c->Yd);
    double acc = 0;
    for (int k = 0; k < nst; k++)
        acc += k % N >= n ? c->wst[k] * Y[k] * Y[k] : 0;
    double s = acc > 0 ? 1 / acc : 1;
    memset(c->bw + nst, 0, sizeof(double) * (size_t)nq);
    /* magnitude: <zr_ref, zr> + <zi_ref, zi> = 1 */
    for (int k = 0; k < nst; k++)
        c->bw[k] = k % N >= n ? s * c->wst[k] * Y[k] : 0;
    rc_coll_set_border(c->coll, nq - 2, c->bw, c->bw + nst, 1.0);
    /* phase: <zr_ref, zi> - <zi_ref, zr> = 0 */
    for (int k = 0; k < nst; k++) {
        int i = k % N;
        c->bw[k] = i < n ? 0 : i < 2 * n ? -s * c->wst[k] * Y[k + n] : s * c->wst[k] * Y[k - n];
    }
    rc_coll_set_border(c->coll, nq - 1, c->bw, c->bw + nst, 0.0);
}
