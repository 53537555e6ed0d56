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
 * base system's, evaluated on u. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cont_impl.h"

typedef struct fold_ctx {
    rc_locus_head head; /* first: the shared period and output callbacks see it */
    rc_syswork *w;
    int n;
    double *J, *Jp, *Jm, *up, *um, *f2;
} fold_ctx;

static void fold_ctx_free(void *p)
{
    fold_ctx *c = p;
    if (!c)
        return;
    rc_syswork_free(c->w);
    free(c->head.outs);
    free(c->J);
    free(c->Jp);
    free(c->Jm);
    free(c->up);
    free(c->um);
    free(c->f2);
    free(c);
}

static int fold_rhs(double t, const double *x, const double *p, double *f, double *dfdu,
                    double *dfdp, void *ctx)
{
    (void)dfdp;
    fold_ctx *c = ctx;
    int n = c->n, n2 = 2 * n;
    const double *u = x, *w = x + n;
    int st = rc_system_eval(c->head.base, c->w, t, u, p, f, c->J, 0, NULL, NULL, NULL, &c->head.err);
    if (st)
        return st;
    /* f_u w */
    for (int i = 0; i < n; i++) {
        double acc = 0;
        for (int j = 0; j < n; j++)
            acc += c->J[i + (size_t)n * j] * w[j];
        f[n + i] = acc;
    }
    if (!dfdu)
        return 0;
    for (int j = 0; j < n2; j++)
        for (int i = 0; i < n2; i++)
            dfdu[i + (size_t)n2 * j] = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double v = c->J[i + (size_t)n * j];
            dfdu[i + (size_t)n2 * j] = v;
            dfdu[n + i + (size_t)n2 * (n + j)] = v;
        }
    /* (f_u w)_u along w: step relative to the sizes of u and w */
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
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            dfdu[n + i + (size_t)n2 * j] =
                (c->Jp[i + (size_t)n * j] - c->Jm[i + (size_t)n * j]) / (2 * e);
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
    return 0;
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

rc_system *rc_fold_system_create(const rc_system *base, const char *what)
{
    int n = rc_system_dim(base), npar = rc_system_npar(base);
    rc_system *s = rc_system_create(2 * n, npar);
    fold_ctx *c = rc_calloc(1, sizeof *c);
    if (!s || !c) {
        rc_system_free(s);
        free(c);
        return NULL;
    }
    c->head.base = base;
    c->n = n;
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
    if (rc_locus_inherit(s, &c->head, what)) {
        rc_system_free(s);
        return NULL;
    }
    rc_system_set_rhs(s, fold_rhs, RC_DERIV_DFDU);
    for (int i = 0; i < n; i++) {
        char sn[160];
        rc_system_set_state_name(s, i, rc_system_state_name(base, i));
        snprintf(sn, sizeof sn, "w(%s)", rc_system_state_name(base, i));
        rc_system_set_state_name(s, n + i, sn);
    }
    return s;
}
