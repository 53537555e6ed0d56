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
 * with theta a parameter after the base's (the response period T = mult T_F(p)). */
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
    int itheta; /* TR: index of the rotation angle theta among the parameters, else -1 */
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

/* The rotation rate nu = theta / T of a TR locus (0 otherwise). */
static int rotation_rate(fold_ctx *c, const double *p, double *nu)
{
    *nu = 0;
    if (c->itheta < 0)
        return 0;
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

rc_coll *rc_locus_base_engine(rc_cont *c, const rc_sol *r, double **X)
{
    *X = NULL;
    rc_coll *e = rc_coll_create(c->sys, RC_PROBLEM_FORCED, r->ntst, r->ncol, r->mult, 0, NULL);
    double *x = e ? malloc(sizeof(double) * (size_t)rc_coll_size(e) * 2) : NULL;
    if (!e || !x) {
        RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    } else if (rc_coll_set_mesh(e, r->mesh) || rc_coll_from_sol(e, r, x) ||
               rc_coll_eval(e, x, 1) != 0) {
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
 * the parameter after the base's, named theta_name) for base (borrowed). */
static rc_system *vector_system_create(const rc_system *base, const char *what, int nvec,
                                       const char *theta_name, int mult)
{
    int n = rc_system_dim(base), npar = rc_system_npar(base), rot = nvec == 2;
    rc_system *s = rc_system_create((1 + nvec) * n, npar + rot);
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
        (rot && rc_system_set_par(s, npar, theta_name, 0.0))) {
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
    return vector_system_create(base, what, 1, NULL, 1);
}

rc_system *rc_torus_system_create(const rc_system *base, const char *theta_name, int mult)
{
    return vector_system_create(base, "TR locus", 2, theta_name, mult);
}
