/* cont — the extended system for continuing Hopf points (HB) of equilibria in two parameters.
 *
 * At a Hopf point the Jacobian A = f_u(u, p) has a pair of eigenvalues +-i omega, so A^2 +
 * kappa I with kappa = omega^2 is singular on the real plane spanned by the pair's
 * eigenvector. The locus is the curve of solutions of (Kuznetsov, Elements of Applied
 * Bifurcation Theory, 3rd ed., Springer 2004, sec. 10.2.2; Govaerts, Numerical Methods for
 * Bifurcations of Dynamical Equilibria, SIAM 2000, ch. 4)
 *     f(u, p) = 0,   (A^2 + kappa I) v = 0,   <l, v> = 0,   <v, v_ref> = 1
 * in (u, v, kappa) and two free parameters: n + n + 2 equations in 2n + 3 unknowns. The vector
 * l lies in the critical plane, orthogonal to v at the start, and fixes v's phase in that
 * plane; the last equation is the engine's fold border. The engine normalizes the upper half
 * of the states, so the states are laid out as
 *     x = (u, kappa, v, b),  2n + 2 states,  with the padding equation -b = 0,
 * and the normalization <(v, b), (v, b)_ref> = |ref|^2 is <v, v_ref> = |v_ref|^2 (b = 0; kappa
 * must stay out of it: with kappa in the normalized part, v could shrink to the trivial
 * solution v = 0 as kappa grows, a spurious turning point). The L2 norm is that of u.
 *
 * For an eigenvalue lambda = alpha + i beta of A, A^2 + kappa I has the eigenvalue
 * alpha^2 - beta^2 + kappa + 2 i alpha beta: zero only for alpha = 0, kappa = beta^2 > 0 (a
 * Hopf point) or beta = 0 with a real pair +-alpha, kappa = -alpha^2 < 0 (a neutral saddle,
 * which the same system continues: a Bogdanov-Takens point, kappa = 0, is passed, not
 * located). The Jacobian is left to the engine's central differences. Outputs are the base
 * system's, evaluated on u. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../la/la.h"
#include "cont_impl.h"

typedef struct hopf_ctx {
    rc_locus_head head; /* first: the shared output callbacks see it */
    rc_syswork *w;
    int n;
    double *J, *Jv, *l; /* l: the phase vector (copied at creation) */
    rc_eqlocus *lw;     /* the l1 column's workspace */
} hopf_ctx;

static void hopf_ctx_free(void *p)
{
    hopf_ctx *c = p;
    if (!c)
        return;
    rc_syswork_free(c->w);
    rc_eqlocus_free(c->lw);
    rc_locus_head_release(&c->head);
    free(c->J);
    free(c->Jv);
    free(c->l);
    free(c);
}

static void matvec(int n, const double *A, const double *x, double *y)
{
    for (int i = 0; i < n; i++) {
        double acc = 0;
        for (int j = 0; j < n; j++)
            acc += A[i + (size_t)n * j] * x[j];
        y[i] = acc;
    }
}

static int hopf_rhs(double t, const double *x, const double *p, double *f, double *dfdu,
                    double *dfdp, void *ctx)
{
    (void)dfdu;
    (void)dfdp;
    hopf_ctx *c = ctx;
    int n = c->n;
    const double *u = x, *v = x + n + 1;
    double kappa = x[n];
    int st = rc_system_eval(c->head.base, c->w, t, u, p, f, c->J, 0, NULL, NULL, NULL,
                            &c->head.err);
    if (st)
        return st;
    matvec(n, c->J, v, c->Jv);
    matvec(n, c->J, c->Jv, f + n + 1);
    double lv = 0;
    for (int i = 0; i < n; i++) {
        f[n + 1 + i] += kappa * v[i];
        lv += c->l[i] * v[i];
    }
    f[n] = lv;
    f[2 * n + 1] = -x[2 * n + 1];
    return 0;
}

/* The b-file column l1: the first Lyapunov coefficient of the Hopf point (locus_eq.c). */
static int l1_column(const rc_sol *sol, double *value, void *ctx)
{
    hopf_ctx *c = ctx;
    return rc_eqlocus_lyapunov(c->lw, sol->u, sol->par, value, &c->head.err);
}

/* The system for base (borrowed) with the phase vector l[n] (copied). */
static rc_system *hopf_system_create(const rc_system *base, const double *l)
{
    int n = rc_system_dim(base), npar = rc_system_npar(base);
    rc_system *s = rc_system_create(2 * n + 2, npar);
    hopf_ctx *c = rc_calloc(1, sizeof *c);
    if (!s || !c) {
        rc_system_free(s);
        free(c);
        return NULL;
    }
    c->head.base = base;
    c->n = n;
    c->w = rc_syswork_create(base);
    c->J = rc_calloc((size_t)n * n, sizeof(double));
    c->Jv = rc_calloc((size_t)n, sizeof(double));
    c->l = rc_calloc((size_t)n, sizeof(double));
    c->lw = rc_eqlocus_create(base, 1);
    if (!c->w || !c->J || !c->Jv || !c->l || !c->lw) {
        hopf_ctx_free(c);
        rc_system_free(s);
        return NULL;
    }
    memcpy(c->l, l, sizeof(double) * (size_t)n);
    rc_system_set_context(s, c, hopf_ctx_free); /* s owns c from here */
    if (rc_locus_inherit(s, &c->head, "Hopf locus")) {
        rc_system_free(s);
        return NULL;
    }
    rc_system_set_rhs(s, hopf_rhs, 0);
    /* l1 as a column, unless the model has a parameter of that name */
    if (rc_system_find_par(base, "l1") < 0 && rc_system_add_column(s, "l1", "", l1_column)) {
        rc_system_free(s);
        return NULL;
    }
    char sn[160];
    for (int i = 0; i < n; i++) {
        rc_system_set_state_name(s, i, rc_system_state_name(base, i));
        snprintf(sn, sizeof sn, "v(%s)", rc_system_state_name(base, i));
        rc_system_set_state_name(s, n + 1 + i, sn);
    }
    rc_system_set_state_name(s, n, "omega^2");
    rc_system_set_state_name(s, 2 * n + 1, "pad");
    return s;
}

/* From the Jacobian J (n x n) at a Hopf point: v (unit) in the critical plane and kappa =
 * |lambda|^2 of the complex pair nearest the imaginary axis. */
static int hopf_vector(rc_cont *c, int n, const double *J, double *v, double *kappa)
{
    int lw = rc_la_eig_lwork(n);
    double *A = malloc(sizeof(double) * ((size_t)n * n * 2 + 2 * (size_t)n + (size_t)lw));
    if (!A)
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    double *VR = A + (size_t)n * n, *er = VR + (size_t)n * n, *ei = er + n, *work = ei + n;
    memcpy(A, J, sizeof(double) * (size_t)n * n);
    int st = 0, best = -1;
    if (rc_la_eig(n, A, n, er, ei, VR, n, work, lw))
        st = RC_ERR(&c->err, RC_ERR_LAPACK, "eigenvectors at the Hopf point failed");
    for (int i = 0; !st && i < n; i++)
        if (ei[i] > 0 && (best < 0 || fabs(er[i]) < fabs(er[best])))
            best = i;
    if (!st && best < 0)
        st = RC_ERR(&c->err, RC_ERR_CONFIG,
                    "the restart point has no complex pair of eigenvalues: not a Hopf point");
    if (!st) {
        double nv = 0;
        for (int i = 0; i < n; i++)
            nv += VR[(size_t)n * best + i] * VR[(size_t)n * best + i];
        for (int i = 0; i < n; i++)
            v[i] = VR[(size_t)n * best + i] / sqrt(nv);
        *kappa = er[best] * er[best] + ei[best] * ei[best];
    }
    free(A);
    return st;
}

/* l = J v - <J v, v> v / <v, v>, normalized: in the critical plane, orthogonal to v. */
static int phase_vector(rc_cont *c, int n, const double *J, const double *v, double *l)
{
    double vv = 0, jv = 0, ll = 0;
    matvec(n, J, v, l);
    for (int i = 0; i < n; i++) {
        vv += v[i] * v[i];
        jv += l[i] * v[i];
    }
    for (int i = 0; i < n; i++) {
        l[i] -= jv / vv * v[i];
        ll += l[i] * l[i];
    }
    if (!(ll > 0))
        return RC_ERR(&c->err, RC_ERR_CONFIG,
                      "Hopf locus: the critical plane is degenerate at the restart point");
    for (int i = 0; i < n; i++)
        l[i] /= sqrt(ll);
    return 0;
}

int rc_hopf_locus_setup(rc_cont *c)
{
    int n = c->n, N = 2 * n + 2, npar = c->npar, st;
    rc_sol *r = c->restart;
    double *J = rc_calloc((size_t)n * n + 3 * (size_t)n, sizeof(double));
    rc_syswork *w = rc_syswork_create(c->sys);
    rc_sol *a = rc_sol_create(RC_PROBLEM_EQUILIBRIUM, N, npar, 0, 0);
    if (!J || !w || !a) {
        st = RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    double *f = J + (size_t)n * n, *v = f + n, *l = v + n, kappa = 0;
    if ((st = rc_system_eval(c->sys, w, 0.0, r->u, c->par, f, J, 0, NULL, NULL, NULL, &c->err)))
        goto out;
    if (r->n == n) {
        if ((st = hopf_vector(c, n, J, v, &kappa)))
            goto out;
    } else {
        memcpy(v, r->u + n + 1, sizeof(double) * (size_t)n);
        kappa = r->u[n];
    }
    if ((st = phase_vector(c, n, J, v, l)))
        goto out;
    memcpy(a->par, r->par, sizeof(double) * (size_t)npar);
    memcpy(a->u, r->u, sizeof(double) * (size_t)n);
    a->u[n] = kappa;
    memcpy(a->u + n + 1, v, sizeof(double) * (size_t)n);
    a->u[N - 1] = 0;
    if (!(c->fsys = hopf_system_create(c->sys, l))) {
        st = RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    rc_sol_free(c->restart);
    c->restart = a;
    a = NULL;
    rc_sol_free(c->restart_tan);
    c->restart_tan = NULL;
    c->restart_type = RC_PT_EP; /* the start is the locus's first point */
    c->sys = c->fsys;
    c->n = N;
    c->nl2 = n;
    /* the eigenvalues of the extended system are not the equilibrium's: only extrema of the
     * continued parameter (LP) and the user values are looked for */
    c->o.detect &= 1u << RC_PT_LP;
    st = rc_eqlocus_setup(c, 1);
out:
    free(J);
    rc_syswork_free(w);
    rc_sol_free(a);
    return st;
}
