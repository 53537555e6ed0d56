/* cont — the extended system for continuing period doublings (PD) of forced orbits in two
 * parameters.
 *
 * A period doubling of a forced orbit u of u' = f(t, u, p) with response period T is a
 * multiplier -1 of its monodromy matrix: the linearization has a solution w != 0 with
 *     w' = f_u(t, u, p) w,   w(T) = -w(0)
 * (an antiperiodic Floquet vector). The pair (u, w) satisfies the same 2n-dimensional system
 * as a fold (fold.c), u' = f, w' = f_u w, closed by
 *     u(T) = u(0),   w(T) = -w(0),
 * i.e. U(1) = S U(0) with S = diag(I_n, -I_n) in the collocation (rc_coll_set_closure), and
 * normalized by <w, w_ref> = 1 (the engine's fold border). With two free parameters its
 * solutions form the PD locus (Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed.,
 * Springer 2004, sec. 10.3; Doedel, Govaerts and Kuznetsov, Computation of periodic solution
 * bifurcations in ODEs using bordered systems, SIAM J. Numer. Anal. 41 (2003) 401-435,
 * sec. 2: the boundary condition w(T) + w(0) = 0 with a normalization is the standard
 * extended system of a PD of cycles). The point is regular where the multiplier -1 is simple
 * and crosses the unit circle transversally as the parameters move; it degenerates where a
 * second multiplier reaches -1 (1:2 resonance) or +1 (fold-flip).
 *
 * An autonomous orbit (u' = T f(u, p), T unknown, with its phase condition) has the same
 * extended system with the period free (the collocation scales it by T): w' = T f_u w,
 * w(1) = -w(0). Its trivial multiplier +1 is no solution of the antiperiodic problem, so the
 * system stays regular without a further condition on w.
 *
 * The extended monodromy is block lower triangular with the orbit's monodromy M twice on its
 * diagonal (the u-equations do not involve w); the orbit's multipliers, the stability and the
 * ends are in locus_cycle.c. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cont_impl.h"

int rc_pd_locus_restart_is_pd(const rc_sol *r)
{
    int n2 = r->n, n = n2 / 2, last = rc_sol_rows(r) - 1;
    if (r->kind == RC_PROBLEM_EQUILIBRIUM || n2 % 2 || last < 1)
        return 0;
    const double *a = r->u, *b = r->u + (size_t)last * n2;
    double sum = 0, dif = 0;
    for (int i = n; i < n2; i++) {
        sum += fabs(b[i] + a[i]);
        dif += fabs(b[i] - a[i]);
    }
    return sum < dif;
}

/* The antiperiodic Floquet vector of the stored orbit r (n states, a PD point) as rows of a
 * solution-shaped m on r's mesh (last row -w(0)), normalized to unit maximum. */
static int floquet_vector(rc_cont *c, const rc_sol *r, rc_sol *m)
{
    double *X = NULL;
    rc_coll *e = rc_locus_base_engine(c, r, &X);
    if (!e)
        return c->err.status;
    int st = 0;
    double *dX = X + rc_coll_size(e);
    if (rc_coll_antiperiodic_mode(e, dX) || rc_coll_vec_to_sol(e, dX, m)) {
        st = RC_ERR(&c->err, RC_ERR_CONVERGENCE, "the Floquet vector of the PD point: %s",
                    rc_errmsg(e));
    } else {
        int n = r->n, last = rc_sol_rows(m) - 1;
        for (int i = 0; i < n; i++)
            m->u[(size_t)last * n + i] = -m->u[i];
    }
    free(X);
    rc_coll_free(e);
    return st;
}

int rc_pd_locus_setup(rc_cont *c)
{
    int n = c->n, npar = c->npar, st;
    rc_sol *r = c->restart;
    if (r->n == n) {
        rc_sol *m = rc_sol_create(r->kind, n, npar, r->ntst, r->ncol);
        if (!m)
            return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        if ((st = floquet_vector(c, r, m))) {
            rc_sol_free(m);
            return st;
        }
        const rc_sol *mv = m;
        rc_sol *a = rc_locus_join(r, 1, &mv, npar);
        rc_sol_free(m);
        if (!a)
            return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        rc_sol_free(c->restart);
        c->restart = a;
    }
    if ((st = rc_locus_install(c, rc_fold_system_create(c->sys, "PD locus"))))
        return st;
    c->wsign = -1;
    c->nl2 = n;
    c->locus = RC_LOCUS_PD;
    c->nlt = RC_LOCUS_NEND; /* a second multiplier at -1, one at +1 or a pair on the unit
                               circle ends the locus */
    c->ntf += c->nlt;
    return 0;
}

int rc_locus_set_closure(rc_cont *c)
{
    if (c->wsign >= 0 || c->kind == RC_PROBLEM_EQUILIBRIUM)
        return RC_OK;
    int n2 = c->n, *sg = malloc(sizeof(int) * (size_t)n2);
    if (!sg)
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    for (int i = 0; i < n2; i++)
        sg[i] = i < n2 / 2 ? 1 : c->wsign;
    int st = rc_coll_set_closure(c->coll, sg);
    free(sg);
    return st ? rc_error_copy(&c->err, (const rc_error *)c->coll) : RC_OK;
}
