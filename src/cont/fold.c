/* cont — the extended system for continuing folds (LP) of forced orbits in two parameters.
 *
 * A fold of the forced orbits of u' = f(t, u, p) is an orbit u whose linearization has a
 * periodic solution w != 0: w' = f_u(t, u, p) w, w(T) = w(0) (a multiplier +1 with the
 * parameter fixed). The pair (u, w) is a forced periodic orbit of the 2n-dimensional system
 *     u' = f(t, u, p),   w' = f_u(t, u, p) w,
 * and with the normalization <w, w_ref> = 1 (a border row of the engine) and two free
 * parameters it has isolated solutions along a curve: the fold curve in those parameters
 * (AUTO's ISW = 2 at an LP). This file builds that system from the user's; the continuation
 * treats it as any forced system. Its Jacobian is
 *     [ f_u          0   ]
 *     [ (f_u w)_u    f_u ],   (f_u w)_u = d/du (f_u(u) w) ~ (f_u(u + e w) - f_u(u - e w)) / 2e
 * (the symmetric second derivative taken along w, central differences); the parameter
 * derivatives are left to the engine's differences. Outputs, their weights and units are the
 * base system's, evaluated on u.
 *
 * The same system closed by w(T) = -w(0) continues period doublings (locus_pd.c). For torus
 * bifurcations (locus_tr.c) it carries two vectors, the real and imaginary parts of
 * z(t) = exp(-i theta t / T) w(t), where w' = f_u w and w(T) = exp(i theta) w(0):
 *     zr' = f_u zr + (theta / T) zi,   zi' = f_u zi - (theta / T) zr,   z periodic,
 * with theta a parameter after the base's (the response period T = mult T_F(p)).
 *
 * Autonomous orbits (u' = T f(u, p) on tau in [0, 1], T unknown, with the phase condition)
 * use the same systems, which the collocation scales by T as it scales any autonomous system:
 *   PD: w' = T f_u w, w(1) = -w(0), <w, w_ref> = 1; the trivial multiplier +1 of the orbit
 *       is no solution of the antiperiodic problem, so no further condition is needed.
 *   TR: the rotation rate nu = theta / T is the parameter (the collocation cannot pass T to
 *       the right-hand side), z' = T (f_u z - i nu z); theta = nu T is reported and tested.
 *   LP: a fold of autonomous orbits is a multiplier +1 of algebraic multiplicity two; the
 *       eigenvector is the flow direction u', which solves w' = T f_u w for every orbit. The
 *       null vector of the linearized periodic problem with the parameters fixed is a pair
 *       (w, beta T) with
 *           w' = T f_u w + beta T f(u),   w(1) = w(0),   int <w, u_ref'> dtau = 0,
 *       the generalized eigenvector: the phase condition on w excludes w = u', and beta is
 *       the period component of the fold's tangent (dT / T). With <w, w_ref> = 1 the orbit,
 *       its phase condition and this null vector form a regular system along the LP locus
 *       (Doedel, Govaerts and Kuznetsov, Computation of periodic solution bifurcations in
 *       ODEs using bordered systems, SIAM J. Numer. Anal. 41 (2003) 401-435, sec. 2, the fold
 *       of cycles: the null vector of the Jacobian in (u, T) with its own phase condition).
 *       Here w' = f_u w + beta f before the scaling by T, beta a free parameter after the
 *       base's, and d/du of the w-equation gains beta f_u. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cont_impl.h"

typedef struct fold_ctx {
    rc_locus_head head; /* first: the shared period and output callbacks see it */
    rc_syswork *w;
    int n;
    int nvec;   /* Floquet vectors after u: 1 (fold, PD) or 2 (TR: the real and imaginary part) */
    int itheta; /* TR: index of the rotation angle theta (forced) or rate theta / T (autonomous)
                   among the parameters, else -1 */
    int ibeta;  /* LP of autonomous orbits: index of beta among the parameters, else -1 */
    int mult;   /* TR: the response period is mult forcing periods */
    double *J, *Jp, *Jm, *up, *um, *f2;
} fold_ctx;

static void fold_ctx_free(void *p)
{
    fold_ctx *c = p;
    if (!c)
        return;
    rc_syswork_free(c->w);
    rc_locus_head_release(&c->head);
    free(c->J);
    free(c->Jp);
    free(c->Jm);
    free(c->up);
    free(c->um);
    free(c->f2);
    free(c);
}

/* Column block (0: u, 1 + k: the k-th vector) of the N x N Jacobian dfdu: the n x n block
 * (row block r, column block q) at dfdu + offset. */
static double *block(double *dfdu, int N, int n, int r, int q)
{
    return dfdu + (size_t)n * r + (size_t)N * n * q;
}

/* (f_u w)_u along w: (J(u + e w) - J(u - e w)) / 2e into the (1 + k, 0) block of dfdu, the
 * step relative to the sizes of u and w. */
static int second_derivative(fold_ctx *c, double t, const double *u, const double *w,
                             const double *p, double *dfdu, int N, int k)
{
    int n = c->n, st;
    double nu = 0, nw = 0;
    for (int i = 0; i < n; i++) {
        nu = fmax(nu, fabs(u[i]));
        nw = fmax(nw, fabs(w[i]));
    }
    if (nw == 0)
        return 0;
    double e = 1e-5 * (1 + nu) / nw;
    for (int i = 0; i < n; i++) {
        c->up[i] = u[i] + e * w[i];
        c->um[i] = u[i] - e * w[i];
    }
    if ((st = rc_system_eval(c->head.base, c->w, t, c->up, p, c->f2, c->Jp, 0, NULL, NULL, NULL,
                             &c->head.err)) ||
        (st = rc_system_eval(c->head.base, c->w, t, c->um, p, c->f2, c->Jm, 0, NULL, NULL, NULL,
                             &c->head.err)))
        return st;
    double *B = block(dfdu, N, n, 1 + k, 0);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            B[i + (size_t)N * j] = (c->Jp[i + (size_t)n * j] - c->Jm[i + (size_t)n * j]) / (2 * e);
    return 0;
}

/* The rotation rate nu = theta / T of a TR locus (0 otherwise); for autonomous orbits nu is
 * the parameter itself. */
static int rotation_rate(fold_ctx *c, const double *p, double *nu)
{
    *nu = 0;
    if (c->itheta < 0)
        return 0;
    if (!rc_system_is_forced(c->head.base)) {
        *nu = p[c->itheta];
        return 0;
    }
    double TF;
    int st = rc_system_eval_period(c->head.base, p, &TF, &c->head.err);
    if (st)
        return st;
    *nu = p[c->itheta] / (c->mult * TF);
    return 0;
}

static int fold_rhs(double t, const double *x, const double *p, double *f, double *dfdu,
                    double *dfdp, void *ctx)
{
    (void)dfdp;
    fold_ctx *c = ctx;
    int n = c->n, N = n * (1 + c->nvec);
    const double *u = x;
    double nu;
    int st = rc_system_eval(c->head.base, c->w, t, u, p, f, c->J, 0, NULL, NULL, NULL, &c->head.err);
    if (st || (st = rotation_rate(c, p, &nu)))
        return st;
    /* f_u w for each vector; with two, the rotation (zr, zi)' += nu (zi, -zr) */
    for (int k = 0; k < c->nvec; k++) {
        const double *w = x + (size_t)n * (1 + k);
        for (int i = 0; i < n; i++) {
            double acc = 0;
            for (int j = 0; j < n; j++)
                acc += c->J[i + (size_t)n * j] * w[j];
            f[n * (1 + k) + i] = acc;
        }
    }
    if (c->nvec == 2)
        for (int i = 0; i < n; i++) {
            f[n + i] += nu * x[2 * n + i];
            f[2 * n + i] -= nu * x[n + i];
        }
    double beta = c->ibeta >= 0 ? p[c->ibeta] : 0;
    for (int i = 0; beta != 0 && i < n; i++)
        f[n + i] += beta * f[i];
    if (!dfdu)
        return 0;
    memset(dfdu, 0, sizeof(double) * (size_t)N * N);
    for (int q = 0; q <= c->nvec; q++) {
        double *B = block(dfdu, N, n, q, q);
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                B[i + (size_t)N * j] = c->J[i + (size_t)n * j];
    }
    if (c->nvec == 2) {
        double *B12 = block(dfdu, N, n, 1, 2), *B21 = block(dfdu, N, n, 2, 1);
        for (int i = 0; i < n; i++) {
            B12[i + (size_t)N * i] = nu;
            B21[i + (size_t)N * i] = -nu;
        }
    }
    for (int k = 0; k < c->nvec; k++)
        if ((st = second_derivative(c, t, u, x + (size_t)n * (1 + k), p, dfdu, N, k)))
            return st;
    if (beta != 0) {
        double *B = block(dfdu, N, n, 1, 0);
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                B[i + (size_t)N * j] += beta * c->J[i + (size_t)n * j];
    }
    return 0;
}

static int locus_period(const double *p, double *T, void *ctx)
{
    rc_locus_head *c = ctx;
    return rc_system_eval_period(c->base, p, T, &c->err);
}

static int locus_outputs(double t, const double *x, const double *p, double *y, void *ctx)
{
    rc_locus_head *c = ctx;
    return rc_system_eval_outputs(c->base, t, x, p, y, &c->err);
}

static double locus_weight(double f, void *wctx)
{
    const rc_locus_out *o = wctx;
    return rc_system_output_weight(o->base, o->index, f);
}

int rc_locus_inherit(rc_system *s, rc_locus_head *h, const char *what)
{
    const rc_system *base = h->base;
    int npar = rc_system_npar(base), nout = rc_system_nout(base);
    char **names = rc_calloc((size_t)(nout ? nout : 1), sizeof(char *));
    h->outs = rc_calloc((size_t)(nout ? nout : 1), sizeof(rc_locus_out));
    if (!names || !h->outs) {
        free(names);
        return -1;
    }
    char name[512];
    snprintf(name, sizeof name, "%s, %s", rc_system_name(base), what);
    rc_system_set_name(s, name);
    if (rc_system_is_forced(base))
        rc_system_set_forcing_period(s, locus_period);
    rc_system_set_time_unit(s, rc_system_time_unit(base));
    for (int k = 0; k < npar; k++) {
        rc_system_set_par(s, k, rc_system_par_name(base, k), rc_system_par_value(base, k));
        rc_system_set_par_unit(s, k, rc_system_par_unit(base, k));
    }
    /* the base's outputs (its states when it has no output function) on u */
    for (int k = 0; k < nout; k++)
        names[k] = (char *)rc_system_output_name(base, k);
    rc_system_set_outputs(s, nout, (const char *const *)names, locus_outputs);
    free(names);
    for (int k = 0; k < nout; k++) {
        rc_system_set_output_unit(s, k, rc_system_output_unit(base, k));
        if (rc_system_output_weighted(base, k)) {
            h->outs[k].base = base;
            h->outs[k].index = k;
            rc_system_set_output_weight(s, k, locus_weight, &h->outs[k]);
        }
    }
    return rc_system_copy_measures(s, base) || rc_locus_inherit_columns(s, h) ? -1 : 0;
}

/* The phase condition int <u, u_r'> dtau = 0 of an autonomous orbit against r's own x, border
 * row 0 of e. 0 or -1 out of memory. */
static int base_phase_border(rc_coll *e, const double *x)
{
    int nst = rc_coll_nstage(e);
    double *w = malloc(sizeof(double) * (2 * (size_t)nst + 1));
    if (!w)
        return -1;
    double *dY = w + nst, wq = 0;
    rc_coll_stage_weights(e, w);
    rc_coll_stage_derivs(e, x, dY);
    for (int k = 0; k < nst; k++)
        w[k] *= dY[k];
    rc_coll_set_border(e, 0, w, &wq, 0.0);
    free(w);
    return 0;
}

rc_coll *rc_locus_base_engine(rc_cont *c, const rc_sol *r, double **X)
{
    *X = NULL;
    rc_coll *e = rc_coll_create(c->sys, r->kind, r->ntst, r->ncol, r->mult, 0, NULL);
    double *x = e ? malloc(sizeof(double) * (size_t)rc_coll_size(e) * 2) : NULL;
    int aut = r->kind == RC_PROBLEM_AUTONOMOUS;
    if (!e || !x) {
        RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    } else if (rc_coll_set_mesh(e, r->mesh) || rc_coll_from_sol(e, r, x)) {
        RC_ERR(&c->err, RC_ERR_CONVERGENCE, "the restart point: %s", rc_errmsg(e));
    } else if (aut && base_phase_border(e, x)) {
        RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    } else if (rc_coll_eval(e, x, 1) != 0) {
        RC_ERR(&c->err, RC_ERR_CONVERGENCE,
               "the linearization at the restart point could not be factored: %s", rc_errmsg(e));
    } else {
        *X = x;
        return e;
    }
    free(x);
    rc_coll_free(e);
    return NULL;
}

int rc_locus_install(rc_cont *c, rc_system *fsys)
{
    if (!fsys)
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    rc_sol_free(c->restart_tan);
    c->restart_tan = NULL;
    c->restart_type = RC_PT_EP; /* no branch switching: the start is the locus's first point */
    c->fsys = fsys;
    c->sys = fsys;
    c->n = rc_system_dim(fsys);
    c->o.detect &= 1u << RC_PT_LP;
    return 0;
}

rc_sol *rc_locus_join(const rc_sol *r, int nv, const rc_sol *const *v, int npar)
{
    int n = r->n, N = n * (1 + nv);
    rc_sol *a = rc_sol_create(r->kind, N, npar, r->ntst, r->ncol);
    if (!a)
        return NULL;
    a->mult = r->mult;
    a->period = r->period;
    memcpy(a->mesh, r->mesh, sizeof(double) * (size_t)(r->ntst + 1));
    memcpy(a->par, r->par, sizeof(double) * (size_t)(npar < r->npar ? npar : r->npar));
    for (int row = 0; row < rc_sol_rows(r); row++) {
        double *dst = a->u + (size_t)row * N;
        memcpy(dst, r->u + (size_t)row * n, sizeof(double) * (size_t)n);
        for (int k = 0; k < nv; k++)
            memcpy(dst + (size_t)(k + 1) * n, v[k]->u + (size_t)row * n,
                   sizeof(double) * (size_t)n);
    }
    return a;
}

/* The extended system with nvec vectors (1: fold or PD, 2: TR with the rotation angle as
 * the parameter after the base's, named theta_name) for base (borrowed); with beta_name (a
 * fold of autonomous orbits, nvec = 1) the parameter beta after the base's. */
static rc_system *vector_system_create(const rc_system *base, const char *what, int nvec,
                                       const char *theta_name, int mult, const char *beta_name)
{
    int n = rc_system_dim(base), npar = rc_system_npar(base), rot = nvec == 2;
    int extra = rot || beta_name;
    rc_system *s = rc_system_create((1 + nvec) * n, npar + extra);
    fold_ctx *c = rc_calloc(1, sizeof *c);
    if (!s || !c) {
        rc_system_free(s);
        free(c);
        return NULL;
    }
    c->head.base = base;
    c->n = n;
    c->nvec = nvec;
    c->itheta = rot ? npar : -1;
    c->ibeta = beta_name && !rot ? npar : -1;
    c->mult = mult;
    c->w = rc_syswork_create(base);
    c->J = rc_calloc((size_t)n * n, sizeof(double));
    c->Jp = rc_calloc((size_t)n * n, sizeof(double));
    c->Jm = rc_calloc((size_t)n * n, sizeof(double));
    c->up = rc_calloc((size_t)n, sizeof(double));
    c->um = rc_calloc((size_t)n, sizeof(double));
    c->f2 = rc_calloc((size_t)n, sizeof(double));
    int ok = c->w && c->J && c->Jp && c->Jm && c->up && c->um && c->f2;
    if (!ok) {
        fold_ctx_free(c);
        rc_system_free(s);
        return NULL;
    }
    rc_system_set_context(s, c, fold_ctx_free); /* s owns c from here */
    if (rc_locus_inherit(s, &c->head, what) ||
        (extra && rc_system_set_par(s, npar, rot ? theta_name : beta_name, 0.0))) {
        rc_system_free(s);
        return NULL;
    }
    rc_system_set_rhs(s, fold_rhs, RC_DERIV_DFDU);
    static const char *const pre[3][2] = {{"w(", ")"}, {"Re z(", ")"}, {"Im z(", ")"}};
    for (int i = 0; i < n; i++) {
        rc_system_set_state_name(s, i, rc_system_state_name(base, i));
        for (int k = 0; k < nvec; k++) {
            char sn[160];
            snprintf(sn, sizeof sn, "%s%s%s", pre[rot + k][0], rc_system_state_name(base, i),
                     pre[rot + k][1]);
            rc_system_set_state_name(s, n * (1 + k) + i, sn);
        }
    }
    return s;
}

rc_system *rc_fold_system_create(const rc_system *base, const char *what)
{
    return vector_system_create(base, what, 1, NULL, 1, NULL);
}

rc_system *rc_torus_system_create(const rc_system *base, const char *theta_name, int mult)
{
    return vector_system_create(base, "TR locus", 2, theta_name, mult, NULL);
}

rc_system *rc_cycle_fold_system_create(const rc_system *base, const char *beta_name)
{
    return vector_system_create(base, "fold curve", 1, NULL, 1, beta_name);
}

void rc_lp_locus_phase_border(rc_cont *c, const double *X)
{
    int nst = rc_coll_nstage(c->coll), nq = rc_coll_nq(c->coll), N = c->n, n = N / 2;
    rc_coll_stage_derivs(c->coll, X, c->Yd);
    double acc = 0;
    for (int k = 0; k < nst; k++)
        acc += k % N < n ? c->wst[k] * c->Yd[k] * c->Yd[k] : 0;
    double s = acc > 0 ? 1 / sqrt(acc) : 1;
    /* the w-part's weights are the u-part's derivative, one component block further */
    for (int k = 0; k < nst; k++)
        c->bw[k] = k % N >= n ? s * c->wst[k] * c->Yd[k - n] : 0;
    memset(c->bw + nst, 0, sizeof(double) * (size_t)nq);
    rc_coll_set_border(c->coll, nq - 2, c->bw, c->bw + nst, 0.0);
}

/* beta's name: "beta", or "LP_beta" when the model has a parameter beta. */
static const char *beta_name(const rc_system *sys)
{
    return rc_system_find_par(sys, "beta") < 0 ? "beta" : "LP_beta";
}

/* The restart of an LP locus from an LP point r (n states) with its direction t: (u, w = the
 * u-part of t), and for an autonomous orbit beta = dT / T (t's period component over r's
 * period) as parameter npar. NULL when out of memory. */
static rc_sol *lp_restart(const rc_sol *r, const rc_sol *t, int npar, int aut)
{
    rc_sol *a = rc_locus_join(r, 1, &t, npar + aut);
    if (a && aut)
        a->par[npar] = t->period / r->period;
    return a;
}

int rc_lp_locus_setup(rc_cont *c)
{
    int n = c->n, npar = c->npar, aut = c->kind == RC_PROBLEM_AUTONOMOUS, st;
    rc_sol *r = c->restart;
    if (r->n == n) {
        const rc_sol *t = c->restart_tan;
        if (!t)
            return RC_ERR(&c->err, RC_ERR_CONFIG,
                          "a fold curve needs the direction stored with the LP point, which "
                          "this restart solution does not carry (an s-file of an older "
                          "version): recompute the branch");
        rc_sol *a = lp_restart(r, t, npar, aut);
        if (!a)
            return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        rc_sol_free(c->restart);
        c->restart = r = a;
    } else if (r->n != 2 * n) {
        return RC_ERR(&c->err, RC_ERR_CONFIG, "the restart solution has %d states, not %d",
                      r->n, n);
    } else if (aut && r->npar != npar + 1) {
        return RC_ERR(&c->err, RC_ERR_CONFIG,
                      "a point of an LP locus of autonomous orbits has %d parameters (the "
                      "model's and beta); this one has %d",
                      npar + 1, r->npar);
    }
    if (aut && (st = rc_locus_grow_pars(c, r->par[npar])))
        return st;
    /* along a fold curve every orbit has a multiplier +1: the extremes of the continued
     * parameter (e.g. a cusp), the user values and, for orbits, the codimension-two ends
     * are looked for */
    st = rc_locus_install(c, aut ? rc_cycle_fold_system_create(c->sys, beta_name(c->sys))
                                 : rc_fold_system_create(c->sys, "fold curve"));
    if (st)
        return st;
    c->ibeta = aut ? npar : -1;
    c->nl2 = n; /* L2, multipliers or eigenvalues (locus_eq.c) of u */
    if (c->kind == RC_PROBLEM_EQUILIBRIUM)
        return rc_eqlocus_setup(c, 0);
    c->locus = RC_LOCUS_LP;
    c->nlt = RC_LOCUS_NEND;
    c->ntf += c->nlt;
    return 0;
}
