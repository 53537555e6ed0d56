/* cont — the first point of a branch: starting guesses (the linear response in the frequency
 * domain), a damped Newton, the excitation homotopy, restarts and branch switching at Hopf and
 * period-doubling points. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../la/la.h"
#include "cont_impl.h"

static const double kPi = 3.14159265358979323846;

/* ---------------------------------------------------------------------------------------------
 * Damped Newton for the first point (the continued parameter fixed by the border)
 * ------------------------------------------------------------------------------------------- */
static int newton_damped(rc_cont *c, double *X, int *iters)
{
    int nX = c->nX, maxit = c->o.itnw > 40 ? c->o.itnw : 40;
    double *Xt = malloc(sizeof(double) * (size_t)nX);
    if (!Xt)
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    int st = 0;
    for (int it = 1; it <= maxit; it++) {
        if ((st = rc_coll_eval(c->coll, X, 1)))
            break;
        double r0 = rc_coll_resnorm(c->coll);
        if ((st = rc_coll_solve(c->coll, c->dX)))
            break;
        /* converged when the full Newton correction is negligible */
        double mx = 0, md = 0;
        for (int i = 0; i < nX; i++) {
            mx = fmax(mx, fabs(X[i]));
            md = fmax(md, fabs(c->dX[i]));
        }
        if (md <= 1e-10 * (1 + mx)) {
            for (int i = 0; i < nX; i++)
                X[i] += c->dX[i];
            if (iters)
                *iters = it;
            /* the factorization must be at X for the tangent and multipliers */
            st = rc_coll_eval(c->coll, X, 1);
            free(Xt);
            if (st)
                rc_error_copy(&c->err, (const rc_error *)c->coll);
            return st ? (st < 0 ? st : 1) : 0;
        }
        double lam = 1;
        for (;;) {
            for (int i = 0; i < nX; i++)
                Xt[i] = X[i] + lam * c->dX[i];
            int e = rc_coll_eval(c->coll, Xt, 0);
            if (e < 0) {
                st = e;
                break;
            }
            if ((e == 0 && rc_coll_resnorm(c->coll) < (1 - 0.25 * lam) * r0) || lam < 1.0 / 64)
                break;
            lam *= 0.5;
        }
        if (st < 0)
            break;
        memcpy(X, Xt, sizeof(double) * (size_t)nX);
        st = 0;
    }
    free(Xt);
    if (st) {
        rc_error_copy(&c->err, (const rc_error *)c->coll);
        return st < 0 ? st : 1;
    }
    RC_ERR(&c->err, RC_ERR_CONVERGENCE, "Newton did not converge from the starting guess");
    return 1;
}

/* Borders for the first point: phase against the current guess, continued parameter fixed. */
static void start_borders(rc_cont *c, const double *X, const double *dir)
{
    if (c->kind == RC_PROBLEM_AUTONOMOUS) {
        rc_coll_stage_derivs(c->coll, X, c->Kref);
        rc_cont_border_phase(c, X);
    }
    if (dir)
        rc_cont_border_arclength(c, X, dir, 0.0);
    else if (c->icp >= 0)
        rc_cont_border_fix(c, c->par[c->icp]);
    rc_cont_border_fold(c, X);
}

/* The restart solution's mesh, resampled to the engine's NTST, for the discretization: with the
 * same NTST the stored (adapted) mesh itself, so that the restart point solves the equations the
 * stored point solved. */
static int restart_mesh(rc_cont *c, const rc_sol *r)
{
    int ntst = rc_coll_ntst(c->coll);
    if (ntst < 1 || r->ntst < 1)
        return RC_OK;
    double *mesh = malloc(sizeof(double) * (size_t)(ntst + 1));
    if (!mesh)
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    rc_sol_mesh_resample(r, ntst, mesh);
    int st = rc_cont_set_mesh(c, mesh);
    free(mesh);
    return st;
}

/* Is the converged restart point X the stored solution r, from which X0 was interpolated? It is
 * when r lives on this discretization (same sizes, its own mesh), with the same parameters, and
 * the corrector moved it by less than its tolerances EPSU, EPSL: r then solves the equations
 * as it stands, and it is reported as it is, bit for bit (a round trip through the interval
 * polynomials changes the last bits of the rows). */
static int restart_is_stored(rc_cont *c, const rc_sol *r, const double *X0, const double *X)
{
    if (r->kind != c->kind || r->n != c->n || r->ntst != rc_coll_ntst(c->coll) ||
        r->ncol != rc_coll_ncol(c->coll) || (r->ntst && r->mult != rc_coll_mult(c->coll)) ||
        (c->npar && memcmp(r->par, c->par, sizeof(double) * (size_t)c->npar)))
        return 0;
    if (r->ntst && memcmp(r->mesh, rc_coll_mesh(c->coll), sizeof(double) * (size_t)(r->ntst + 1)))
        return 0;
    int nq = rc_coll_nq(c->coll), nu = c->nX - nq;
    double mx = 0, du = 0;
    for (int i = 0; i < nu; i++) {
        mx = fmax(mx, fabs(X0[i]));
        du = fmax(du, fabs(X[i] - X0[i]));
    }
    if (!(du <= c->o.epsu * (1 + mx)))
        return 0;
    for (int k = nu; k < c->nX; k++)
        if (!(fabs(X[k] - X0[k]) <= c->o.epsl * (1 + fabs(X0[k]))))
            return 0;
    return 1;
}

/* The first point from the guess X: the continued parameter fixed or, with dir, on the hyperplane
 * through the guess normal to dir (in the continuation's inner product). */
static int solve_start_along(rc_cont *c, double *X, const double *dir)
{
    int it = 0, st;
    start_borders(c, X, dir);
    if ((st = newton_damped(c, X, &it)))
        return st;
    if (c->kind == RC_PROBLEM_AUTONOMOUS) {
        /* re-anchor the phase condition at the converged orbit and polish */
        start_borders(c, X, dir);
        if ((st = newton_damped(c, X, &it)))
            return st;
    }
    c->cur.iters = it;
    return 0;
}

static int solve_start(rc_cont *c, double *X) { return solve_start_along(c, X, NULL); }

/* The restart point X (the stored solution) when the Jacobian with the continued parameter
 * fixed is singular there: a restart from an LP label in another parameter is, on the stored
 * mesh, a fold of the new branch as well. The hyperplane through X normal to the stored
 * direction, or else to the null vector of that Jacobian (one step of inverse iteration), cuts
 * the new branch transversally. */
static int restart_at_fold(rc_cont *c, double *X)
{
    int st;
    double *dir = c->dira;
    if (c->restart_tan) {
        if ((st = rc_coll_tangent_from_sol(c->coll, c->restart_tan, dir)))
            return rc_error_copy(&c->err, (const rc_error *)c->coll);
    } else {
        start_borders(c, X, NULL);
        if ((st = rc_coll_eval(c->coll, X, 1)) || (st = rc_coll_solve_random(c->coll, dir))) {
            rc_error_copy(&c->err, (const rc_error *)c->coll);
            return st < 0 ? st : 1;
        }
    }
    rc_cont_normalize(c, dir);
    if (!(rc_cont_dot(c, dir, dir) > 0))
        return RC_ERR(&c->err, RC_ERR_CONVERGENCE, "no direction at the restart point");
    return solve_start_along(c, X, dir);
}

/* ---------------------------------------------------------------------------------------------
 * Starting guesses
 * ------------------------------------------------------------------------------------------- */

/* The largest |re| or |im| of v[n] (a complex is its real and imaginary parts in turn). */
static double cmaxabs(const double complex *v, int n)
{
    return rc_max_abs((const double *)v, 2 * (size_t)n);
}

/* The periodic response of the linearization about the equilibrium of the period-averaged
 * system, computed in the frequency domain:
 *     u(t) = ubar + 2 Re sum_k uh_k exp(i k W t),   (i k W I - A) uh_k = bh_k
 * where A is the averaged Jacobian at ubar and bh_k the Fourier coefficients of f(t, ubar). It
 * is the exact periodic solution for a linear system with additive forcing. With at_rest, ubar
 * and A are those of the system at rest (the excitation parameter at 0): the linearization
 * about the static equilibrium, which a strong input (a road that engages stops or lifts a
 * wheel) does not distort. */
int rc_cont_linear_response(rc_cont *c, rc_sol *s, int at_rest)
{
    const rc_system *sys = c->sys;
    int n = c->n, ns = 256 * s->mult;
    double T;
    int st = rc_system_eval_period(sys, c->par, &T, &c->err);
    if (st)
        return st;
    T *= s->mult;
    rc_syswork *w = rc_syswork_create(sys);
    double *u = calloc((size_t)n, sizeof(double)), *f = calloc((size_t)n, sizeof(double));
    double *J = calloc((size_t)n * n, sizeof(double)), *A = calloc((size_t)n * n, sizeof(double));
    double *g = calloc((size_t)n, sizeof(double));
    double *b = calloc((size_t)ns * n, sizeof(double));
    int *piv = calloc((size_t)n, sizeof(int));
    int K = ns / 2 - 1, ie = at_rest ? rc_system_excitation_par(sys) : -1;
    double pe = ie >= 0 ? c->par[ie] : 0;
    double complex *uh = calloc((size_t)K * n, sizeof(double complex));
    double complex *M = calloc((size_t)n * n, sizeof(double complex));
    double complex *tw = malloc(sizeof(double complex) * (size_t)ns);
    double *sre = malloc(sizeof(double) * 2 * (size_t)n), *sim = sre ? sre + n : NULL;
    if (!w || !u || !f || !J || !A || !g || !b || !piv || !uh || !M || !tw || !sre) {
        st = RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    /* equilibrium of the averaged system by Newton */
    if (ie >= 0)
        c->par[ie] = 0;
    for (int it = 0; it < 50; it++) {
        memset(g, 0, sizeof(double) * (size_t)n);
        memset(A, 0, sizeof(double) * (size_t)n * n);
        for (int i = 0; i < ns; i++) {
            if ((st = rc_system_eval(sys, w, T * i / ns, u, c->par, f, J, 0, NULL, NULL, NULL,
                                     &c->err)))
                goto out;
            for (int k = 0; k < n; k++)
                g[k] += f[k] / ns;
            for (int k = 0; k < n * n; k++)
                A[k] += J[k] / ns;
        }
        memcpy(J, A, sizeof(double) * (size_t)n * n);
        if (rc_la_lu(n, n, J, n, piv)) {
            st = RC_ERR(&c->err, RC_ERR_SINGULAR,
                        "the averaged Jacobian is singular (is the model fixed to the ground?)");
            goto out;
        }
        rc_la_lu_solve('N', n, 1, J, n, piv, g, n);
        double mu = 0, mg = 0;
        for (int k = 0; k < n; k++) {
            u[k] -= g[k];
            mu = fmax(mu, fabs(u[k]));
            mg = fmax(mg, fabs(g[k]));
        }
        if (mg <= 1e-13 * (1 + mu))
            break;
    }
    if (ie >= 0)
        c->par[ie] = pe;
    /* forcing samples and their Fourier coefficients */
    for (int i = 0; i < ns; i++)
        if ((st = rc_system_eval(sys, w, T * i / ns, u, c->par, b + (size_t)i * n, NULL, 0, NULL,
                                 NULL, NULL, &c->err)))
            goto out;
    double W = 2 * kPi / T;
    /* the DFT's factors e^(-2 pi i k i' / ns) / ns, k i' taken modulo ns (stepped by k: an
     * integer division per sample would cost more than its product) */
    for (int j = 0; j < ns; j++)
        tw[j] = cexp(-I * 2 * kPi * (double)j / ns) / ns;
    double bmax = 0;
    for (int k = 1; k <= K; k++) {
        double complex *bk = uh + (size_t)(k - 1) * n;
        /* the components' sums side by side (each over the samples in order) */
        memset(sre, 0, sizeof(double) * (size_t)n);
        memset(sim, 0, sizeof(double) * (size_t)n);
        for (int i = 0, r = 0; i < ns; i++, r = r + k < ns ? r + k : r + k - ns) {
            const double *bi = b + (size_t)i * n;
            double er = creal(tw[r]), ei = cimag(tw[r]);
#pragma omp simd
            for (int m = 0; m < n; m++) {
                sre[m] += bi[m] * er;
                sim[m] += bi[m] * ei;
            }
        }
        for (int m = 0; m < n; m++)
            bk[m] = CMPLX(sre[m], sim[m]);
        double bk_max = cmaxabs(bk, n);
        bmax = bk_max > bmax ? bk_max : bmax;
    }
    /* the harmonics whose forcing is at the samples' rounding (below 1e-13 of the largest, as
     * all but the first of a sine forcing) are left out: their responses are below what the
     * corrector removes from this guess, and each would cost a complex solve and a pass of the
     * synthesis below; kmax is the last one kept */
    int kmax = 0;
    for (int k = 1; k <= K; k++) {
        double complex *bk = uh + (size_t)(k - 1) * n;
        if (!(cmaxabs(bk, n) > 1e-13 * bmax)) {
            memset(bk, 0, sizeof(double complex) * (size_t)n);
            continue;
        }
        kmax = k;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++)
                M[i + (size_t)n * j] = (i == j ? I * k * W : 0) - A[i + (size_t)n * j];
        if (rc_la_zgesv(n, 1, (double *)M, n, piv, (double *)bk, n)) {
            memset(bk, 0, sizeof(double complex) * (size_t)n); /* resonance: drop harmonic */
            continue;
        }
    }
    for (int r = 0; r < rc_sol_rows(s); r++) {
        double tau = rc_sol_tau(s, r), *row = s->u + (size_t)r * n;
        for (int m = 0; m < n; m++)
            row[m] = u[m];
        /* e^(2 pi i k tau) by powers of the first: the rounding grows as k ulps, far below
         * what the corrector removes from this guess */
        double complex e1 = cexp(I * 2 * kPi * tau);
        double c1 = creal(e1), s1 = cimag(e1), er = c1, ei = s1;
        /* the products written out as the complex ones form them (ac - bd, ad + bc), without
         * their checks for infinities, which finite factors never need: the same bits */
        for (int k = 1; k <= kmax; k++) {
            const double *h = (const double *)(uh + (size_t)(k - 1) * n);
            for (int m = 0; m < n; m++)
                row[m] += 2 * (h[2 * m] * er - h[2 * m + 1] * ei); /* Re(uh_k e) */
            double nr = er * c1 - ei * s1;
            ei = er * s1 + ei * c1;
            er = nr;
        }
    }
    s->period = T;
out:
    if (ie >= 0)
        c->par[ie] = pe;
    rc_syswork_free(w);
    free(u);
    free(f);
    free(J);
    free(A);
    free(g);
    free(b);
    free(piv);
    free(uh);
    free(M);
    free(tw);
    free(sre);
    return st;
}

/* A user's starting guess u(t), t in [0, T), sampled on the rows of s. */
static int user_guess(rc_cont *c, rc_sol *s, double T)
{
    for (int r = 0; r < rc_sol_rows(s); r++) {
        double tau = rc_sol_tau(s, r);
        int st = rc_system_eval_start(c->sys, T * tau, c->par, s->u + (size_t)r * c->n, &c->err);
        if (st)
            return st;
    }
    s->period = T;
    return 0;
}

/* Reach the first forced orbit by continuation in the excitation parameter from zero. */
typedef struct {
    rc_sol *last;
    int type;
} homotopy_ctx;

static int homotopy_cb(const rc_point *p, void *ctx)
{
    homotopy_ctx *h = ctx;
    rc_sol_free(h->last);
    h->last = rc_sol_copy(p->sol);
    h->type = p->type;
    return h->last ? 0 : 1;
}

static int excitation_homotopy(rc_cont *c, double *X)
{
    int ie = rc_system_excitation_par(c->sys);
    if (ie < 0 || c->par[ie] == 0)
        return 1;
    double target = c->par[ie];
    rc_cont *h = rc_cont_create(c->sys);
    if (!h)
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    char buf[64];
    h->o = c->o;
    h->o.nuzr = 0;
    h->o.nstop = 0;
    h->o.ntstop = 0;
    h->o.npr = 0;
    h->o.detect = 0;
    h->o.nmx = 400;
    h->o.kind = RC_PROBLEM_FORCED;
    h->o.ds = target / 20;
    h->o.dsmax = fabs(target) / 4;
    h->o.dsmin = fabs(target) * 1e-7;
    h->o.branch = 0;
    snprintf(h->o.parname, sizeof h->o.parname, "%s", rc_system_par_name(c->sys, ie));
    memcpy(h->par, c->par, sizeof(double) * (size_t)c->npar);
    h->par[ie] = 0;
    snprintf(buf, sizeof buf, "%.17g", target);
    int st = rc_cont_opts_set(&h->o, c->sys, "STOP", buf, &c->err);
    homotopy_ctx hc = {NULL, 0};
    rc_cont_set_callback(h, homotopy_cb, &hc);
    if (!st)
        st = rc_cont_run(h);
    int ok = hc.last && fabs(hc.last->par[ie] - target) <= 1e-9 * (1 + fabs(target));
    if (!ok)
        RC_ERR(&c->err, RC_ERR_CONVERGENCE,
               "continuation in the excitation '%s' from 0 did not reach %g: %s",
               rc_system_par_name(c->sys, ie), target, rc_errmsg(h));
    else
        st = rc_coll_from_sol(c->coll, hc.last, X);
    rc_sol_free(hc.last);
    rc_cont_free(h);
    if (!ok)
        return 1;
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * Branch switching
 * ------------------------------------------------------------------------------------------- */

/* Periodic orbits from a Hopf point of an equilibrium: u = u* + eps Re(q exp(2 pi i tau)),
 * T = 2 pi / omega, along the critical eigenvector q. */
static int hopf_start(rc_cont *c, const rc_sol *r, int ntst, int ncol)
{
    int n = c->n, st;
    rc_syswork *w = rc_syswork_create(c->sys);
    double *f = calloc((size_t)n, sizeof(double)), *J = calloc((size_t)n * n, sizeof(double));
    double *VR = calloc((size_t)n * n, sizeof(double));
    double *er = calloc((size_t)n, sizeof(double)), *ei = calloc((size_t)n, sizeof(double));
    int lw = rc_la_eig_lwork(n);
    double *work = calloc((size_t)lw, sizeof(double));
    rc_sol *s = NULL, *d = NULL;
    if (!w || !f || !J || !VR || !er || !ei || !work) {
        st = RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    if ((st = rc_system_eval(c->sys, w, 0.0, r->u, c->par, f, J, 0, NULL, NULL, NULL,
                             &c->err)))
        goto out;
    if (rc_la_eig(n, J, n, er, ei, VR, n, work, lw)) {
        st = RC_ERR(&c->err, RC_ERR_LAPACK, "eigenvectors at the Hopf point failed");
        goto out;
    }
    int best = -1;
    for (int i = 0; i < n; i++)
        if (ei[i] > 0 && (best < 0 || fabs(er[i]) < fabs(er[best])))
            best = i;
    if (best < 0) {
        st = RC_ERR(&c->err, RC_ERR_CONFIG,
                    "the restart point has no complex pair of eigenvalues: not a Hopf point");
        goto out;
    }
    double om = ei[best], T0 = 2 * kPi / om;
    const double *vr = VR + (size_t)n * best, *vi = VR + (size_t)n * (best + 1);
    if ((st = rc_cont_engine(c, ntst, ncol, 1)))
        goto out;
    s = rc_sol_create(RC_PROBLEM_AUTONOMOUS, n, c->npar, ntst, ncol);
    d = rc_sol_create(RC_PROBLEM_AUTONOMOUS, n, c->npar, ntst, ncol);
    if (!s || !d) {
        st = RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    memcpy(s->par, c->par, sizeof(double) * (size_t)c->npar);
    s->period = T0;
    for (int rr = 0; rr < rc_sol_rows(s); rr++) {
        double tau = rc_sol_tau(s, rr), cs = cos(2 * kPi * tau), sn = sin(2 * kPi * tau);
        for (int m = 0; m < n; m++) {
            s->u[(size_t)rr * n + m] = r->u[m];
            d->u[(size_t)rr * n + m] = vr[m] * cs - vi[m] * sn;
        }
    }
    rc_coll_from_sol(c->coll, s, c->cur.X);
    rc_coll_vec_from_sol(c->coll, d, c->cur.Xdot);
    rc_cont_normalize(c, c->cur.Xdot);
    /* the constant orbit's multipliers are exp(lambda T0) */
    for (int i = 0; i < n; i++) {
        double complex m = cexp((er[i] + I * ei[i]) * T0);
        c->cur.mr[i] = creal(m);
        c->cur.mi[i] = cimag(m);
    }
    rc_floquet_sort(n, c->cur.mr, c->cur.mi, 1);
    c->cur.mu = rc_floquet_max_modulus(n, c->cur.mr, c->cur.mi, 1);
    c->cur.stable = c->cur.mu < 1;
    c->first_step_ref = 1;
out:
    rc_syswork_free(w);
    free(f);
    free(J);
    free(VR);
    free(er);
    free(ei);
    free(work);
    rc_sol_free(s);
    rc_sol_free(d);
    return st;
}

/* The doubled-period branch from a period-doubling point of a forced or an autonomous orbit:
 * the old orbit traversed twice (M doubled for forced orbits, the period doubled for
 * autonomous ones), with the antiperiodic Floquet mode (multiplier -1) as the direction; the
 * mode has no period or parameter component, and the phase condition of an autonomous orbit
 * keeps the doubled orbit's phase. The doubled orbit is discretized with ntst2 intervals of
 * NCOL = ncol (the caller's choice: 2 NTST of r unless NTST is given). */
static int pd_start(rc_cont *c, const rc_sol *r, int ntst2, int ncol)
{
    int n = c->n, st, N = r->ntst, m = r->ncol, kind = r->kind;
    int aut = kind == RC_PROBLEM_AUTONOMOUS, mult2 = aut ? 1 : 2 * r->mult;
    rc_sol *sx = NULL, *sm = NULL, *s2 = NULL, *d2 = NULL;
    if ((st = rc_cont_engine(c, N, m, r->mult)) || (st = restart_mesh(c, r)))
        return st;
    if ((st = rc_coll_from_sol(c->coll, r, c->cur.X)) || (st = solve_start(c, c->cur.X)))
        return st;
    if ((st = rc_coll_antiperiodic_mode(c->coll, c->dX)))
        return rc_error_copy(&c->err, (const rc_error *)c->coll);
    double mr[64], mi[64];
    if (n > 64)
        return RC_ERR(&c->err, RC_ERR_ARG, "period-doubling switch supports up to 64 states");
    if ((st = rc_floquet_multipliers(c->flq, rc_coll_transfer(c->coll), mr, mi)))
        return rc_error_copy(&c->err, (const rc_error *)c->flq);
    sx = rc_sol_create(kind, n, c->npar, N, m);
    sm = rc_sol_create(kind, n, c->npar, N, m);
    if (!sx || !sm) {
        st = RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    rc_coll_to_sol(c->coll, c->cur.X, sx);
    rc_coll_vec_to_sol(c->coll, c->dX, sm);
    s2 = rc_sol_create(kind, n, c->npar, 2 * N, m);
    d2 = rc_sol_create(kind, n, c->npar, 2 * N, m);
    if (!s2 || !d2) {
        st = RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    for (int j = 0; j <= N; j++) {
        s2->mesh[j] = 0.5 * sx->mesh[j];
        s2->mesh[N + j] = 0.5 + 0.5 * sx->mesh[j];
    }
    int rows = N * m;
    /* a rotation's second period starts where its first ends (d: 2 pi k on its angles) */
    for (int rr = 0; rr < 2 * rows; rr++) {
        int src = rr % rows;
        double sg = rr < rows ? 1.0 : -1.0;
        for (int k = 0; k < n; k++) {
            double d = rr < rows ? 0 : rc_coll_shift(c->coll, k);
            s2->u[(size_t)rr * n + k] = sx->u[(size_t)src * n + k] + d;
            d2->u[(size_t)rr * n + k] = sg * sm->u[(size_t)src * n + k];
        }
    }
    for (int k = 0; k < n; k++) {
        s2->u[(size_t)2 * rows * n + k] = sx->u[k] + 2 * rc_coll_shift(c->coll, k);
        d2->u[(size_t)2 * rows * n + k] = sm->u[k];
    }
    memcpy(s2->par, sx->par, sizeof(double) * (size_t)c->npar);
    s2->mult = mult2;
    s2->period = 2 * sx->period;
    /* the doubled orbit's mesh: the old one twice, resampled to the run's NTST (any, odd too)
     * and the orbit and mode interpolated to it and to the run's NCOL */
    if ((st = rc_cont_engine(c, ntst2, ncol, mult2)) || (st = restart_mesh(c, s2)))
        goto out;
    rc_coll_from_sol(c->coll, s2, c->cur.X);
    rc_coll_vec_from_sol(c->coll, d2, c->cur.Xdot);
    rc_cont_normalize(c, c->cur.Xdot);
    /* multipliers of the doubled orbit: squares of the old ones */
    for (int i = 0; i < n; i++) {
        double complex q = (mr[i] + I * mi[i]) * (mr[i] + I * mi[i]);
        c->cur.mr[i] = creal(q);
        c->cur.mi[i] = cimag(q);
    }
    rc_floquet_sort(n, c->cur.mr, c->cur.mi, 1);
    c->cur.mu = rc_floquet_max_modulus(n, c->cur.mr, c->cur.mi, aut);
    c->cur.stable = c->cur.mu < 1;
out:
    rc_sol_free(sx);
    rc_sol_free(sm);
    rc_sol_free(s2);
    rc_sol_free(d2);
    return st;
}

/* The d-file note of a period-doubling switch into why[len]. Only on the stored orbit's mesh
 * traversed twice (2 N intervals of its NCOL) is the stored PD this discretization's own
 * branch point; on any other the doubled orbit is interpolated and the new branch starts off
 * its bifurcation (by mHz on the bus's under-resolved period-2 branch), which the note says. */
static void pd_start_note(char *why, size_t len, const rc_sol *r, int ntst2, int ncol)
{
    if (ntst2 == 2 * r->ntst && ncol == r->ncol)
        snprintf(why, len, "branch switched at a period doubling");
    else
        snprintf(why, len,
                 "branch switched at a period doubling; the doubled orbit on NTST %d, NCOL %d, "
                 "not the stored mesh twice (NTST %d, NCOL %d): the branch starts off this "
                 "mesh's own period doubling",
                 ntst2, ncol, 2 * r->ntst, r->ncol);
}

/* The other branch through a branch point (AUTO's ISW = -1). At a BP the Jacobian F_X of the
 * discretized problem has a two-dimensional null space: the old branch's direction t1 and one
 * more. Bordered by t1, the matrix is singular, and one solve with a fixed pseudo-random
 * right-hand side (a step of inverse iteration) gives its null vector: the direction in that
 * null space orthogonal to t1 in the continuation's inner product. The new branch starts from
 * the BP along it (the sign: its largest entry positive; DS < 0 goes the other way). The
 * discretization is the run's (ntst, ncol, mult): on another mesh than the stored one, the BP
 * and its direction are interpolated to it, as at a plain restart. */
static int bp_start(rc_cont *c, const rc_sol *r, const rc_sol *t, int ntst, int ncol, int mult)
{
    int st;
    if (!t)
        return RC_ERR(&c->err, RC_ERR_CONFIG,
                      "switching at a branch point needs the old branch's direction, which this "
                      "restart solution does not carry (an s-file of an older version): "
                      "recompute the branch, or restart with switch = none");
    for (int k = 0; k < c->npar; k++)
        if (k != c->icp && t->par[k] != 0)
            return RC_ERR(&c->err, RC_ERR_CONFIG,
                          "switching at a branch point continues in the parameter of the old "
                          "branch (%s)",
                          rc_system_par_name(c->sys, k));
    if ((st = rc_cont_engine(c, ntst, ncol, mult)) || (st = restart_mesh(c, r)))
        return st;
    double *X = c->cur.X, *t1 = c->dira, *phi = c->dX;
    if (rc_coll_from_sol(c->coll, r, X) || rc_coll_tangent_from_sol(c->coll, t, t1))
        return rc_error_copy(&c->err, (const rc_error *)c->coll);
    rc_cont_normalize(c, t1);
    if (!(rc_cont_dot(c, t1, t1) > 0))
        return RC_ERR(&c->err, RC_ERR_CONFIG, "the stored branch direction is zero");
    /* autonomous orbits: the phase condition against the BP orbit removes the shift along
     * the orbit from the null space, which leaves t1 and the new branch's direction */
    start_borders(c, X, t1);
    if ((st = rc_coll_eval(c->coll, X, 1)) || (st = rc_coll_solve_random(c->coll, phi))) {
        rc_error_copy(&c->err, (const rc_error *)c->coll);
        rc_error_prefix(&c->err, "branch switching at a BP: ");
        return st < 0 ? st : RC_ERR_CONVERGENCE;
    }
    double a = rc_cont_dot(c, phi, t1), big = 0;
    for (int i = 0; i < c->nX; i++)
        phi[i] -= a * t1[i];
    rc_cont_normalize(c, phi);
    /* the direction whose largest component is positive; among components within 0.1 % of
     * each other (the mirror-image states of a symmetric pitchfork, equal up to the location
     * error) the first, so that the choice does not depend on where in EPSS the BP landed */
    for (int i = 0; i < c->nX; i++)
        if (fabs(phi[i]) > fabs(big) * (1 + 1e-3))
            big = phi[i];
    if (!isfinite(big) || big == 0)
        return RC_ERR(&c->err, RC_ERR_CONVERGENCE,
                      "branch switching at a BP: no second direction (is the point a BP?)");
    /* multipliers and the rest at the BP, from this factorization; then the new direction */
    if ((st = rc_cont_finalize(c, &c->cur)))
        return st < 0 ? st : RC_ERR_CONVERGENCE;
    for (int i = 0; i < c->nX; i++)
        c->cur.Xdot[i] = big > 0 ? phi[i] : -phi[i];
    c->border_changed = 1; /* the chord must not reuse the singular factorization */
    return 0;
}

/* A locus: the extended system replaces the user's, and the restart becomes its solution.
 * From an LP point, w is the u-part of its tangent (at a fold the tangent's parameter
 * component vanishes and its u-part spans the null space of the linearization); from a PD or
 * TR point the Floquet vectors of the stored orbit; a point of a locus (2n or 3n states) is
 * used as it is. */
static int fold_setup(rc_cont *c)
{
    int n = c->n;
    rc_sol *r = c->restart;
    c->ifold = rc_system_find_par(c->sys, c->o.foldname);
    if (c->ifold < 0)
        return RC_ERR(&c->err, RC_ERR_CONFIG, "free: '%s' is not a parameter of the model",
                      c->o.foldname);
    if (c->icp < 0 || c->ifold == c->icp)
        return RC_ERR(&c->err, RC_ERR_CONFIG,
                      "free = %s: the locus is continued in `parameter`, which must be "
                      "another parameter",
                      c->o.foldname);
    if (!r)
        return RC_ERR(&c->err, RC_ERR_CONFIG,
                      "free = %s: a locus starts from a labelled point: restart from an LP "
                      "label (orbits, equilibria), a PD or TR label (orbits, forced or "
                      "autonomous), an HB label (equilibria) or a point of a locus",
                      c->o.foldname);
    int orbit = c->kind != RC_PROBLEM_EQUILIBRIUM, ty = c->restart_type;
    if (!orbit && (r->n == 2 * n + 2 || (r->n == n && ty == RC_PT_HB)))
        return rc_hopf_locus_setup(c);
    int pd = r->n == 2 * n && rc_pd_locus_restart_is_pd(r);
    if (orbit && ((r->n == n && ty == RC_PT_PD) || pd))
        return rc_pd_locus_setup(c);
    if (orbit && ((r->n == n && ty == RC_PT_TR) || r->n == 3 * n))
        return rc_tr_locus_setup(c);
    if (r->n == n && ty != RC_PT_LP)
        return RC_ERR(&c->err, RC_ERR_CONFIG,
                      "free = %s: no locus of %s points of %s yet (two-parameter loci start "
                      "from LP, PD and TR points of orbits and from LP and HB points of "
                      "equilibria)",
                      c->o.foldname, rc_point_type_str(ty),
                      c->kind == RC_PROBLEM_EQUILIBRIUM ? "equilibria"
                      : c->kind == RC_PROBLEM_FORCED    ? "forced orbits"
                                                        : "autonomous orbits");
    return rc_lp_locus_setup(c);
}

/* The kind of locus a restart block r of n' != n states belongs to ("LP", "PD", "TR", "HB"),
 * from its layout (doc/files.md, s-files): equilibria 2n (LP) or 2n + 2 (HB); orbits 3n with
 * one parameter more (TR), 2n with one parameter more (LP of autonomous orbits), 2n with an
 * antiperiodic second half (PD) or a periodic one (LP). NULL for any other layout. */
static const char *locus_kind(const rc_cont *c, const rc_sol *r)
{
    int n = c->n, more = r->npar == c->npar + 1;
    if (r->kind == RC_PROBLEM_EQUILIBRIUM)
        return r->npar != c->npar ? NULL : r->n == 2 * n ? "LP" : r->n == 2 * n + 2 ? "HB" : NULL;
    if (r->n == 3 * n)
        return more ? "TR" : NULL;
    if (r->n != 2 * n)
        return NULL;
    if (more)
        return r->kind == RC_PROBLEM_AUTONOMOUS ? "LP" : NULL;
    return r->npar != c->npar ? NULL : rc_pd_locus_restart_is_pd(r) ? "PD" : "LP";
}

/* An ordinary branch from a point of a locus (no locus key): the restart becomes the point's
 * orbit or equilibrium (the first n states of each row) and the model's parameters (a TR or
 * an autonomous LP locus's extra parameter dropped), on the stored mesh and period. The
 * stored direction is the locus's and is dropped: the start computes its own, as for a point
 * without one (at a fold of the new branch, restart_at_fold's null vector). The restart
 * type becomes EP (the point is an ordinary start, no switching point), restart_note
 * names the locus for the first point's d-file note, and start_zero the test function of the
 * locus's kind, which vanishes at the start. RC_ERR_CONFIG for a layout that is no
 * locus of this model. */
static int locus_point_orbit(rc_cont *c)
{
    const rc_sol *r = c->restart;
    const char *kind = locus_kind(c, r);
    if (!kind)
        return RC_ERR(&c->err, RC_ERR_CONFIG,
                      "the restart solution has %d states and %d parameters: no point of a "
                      "locus of this model (%d states, %d parameters)",
                      r->n, r->npar, c->n, c->npar);
    rc_sol *o = rc_sol_create(r->kind, c->n, c->npar, r->ntst, r->ncol);
    if (!o)
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    o->mult = r->mult;
    o->period = r->period;
    if (r->ntst > 0)
        memcpy(o->mesh, r->mesh, sizeof(double) * (size_t)(r->ntst + 1));
    memcpy(o->par, r->par, sizeof(double) * (size_t)c->npar);
    for (int i = 0, rows = rc_sol_rows(r); i < rows; i++)
        memcpy(o->u + (size_t)i * c->n, r->u + (size_t)i * r->n, sizeof(double) * (size_t)c->n);
    int eq = r->kind == RC_PROBLEM_EQUILIBRIUM;
    snprintf(c->restart_note, sizeof c->restart_note,
             "restart from a point of %s %s locus of %s: its %s",
             kind[0] == 'P' || kind[0] == 'T' ? "a" : "an", kind, eq ? "equilibria" : "orbits",
             eq ? "equilibrium" : "orbit");
    c->start_zero = 1 + (kind[0] == 'P' ? TF_PD : kind[0] == 'T' ? TF_TR : kind[0] == 'H' ? TF_HB
                                                                                : TF_LP);
    rc_sol_free(c->restart); /* r and kind are not used below */
    rc_sol_free(c->restart_tan);
    c->restart = o;
    c->restart_tan = NULL;
    c->restart_type = RC_PT_EP;
    return 0;
}

/* Test-function values at a switching start: only those that follow from the multipliers, and
 * the columns of UZR and STOP. */
static int switch_tests(rc_cont *c)
{
    int n = c->n, aut = c->kind == RC_PROBLEM_AUTONOMOUS;
    int skip = aut ? rc_floquet_trivial_index(n, c->cur.mr, c->cur.mi) : -1;
    for (int k = 0; k < c->ntf; k++)
        c->cur.tf[k] = NAN;
    if (c->o.detect & (1u << RC_PT_PD))
        c->cur.tf[TF_PD] = rc_floquet_test_pd(n, c->cur.mr, c->cur.mi, skip);
    if (c->o.detect & (1u << RC_PT_TR))
        c->cur.tf[TF_TR] = rc_floquet_test_tr(n, c->cur.mr, c->cur.mi, skip);
    /* a switching start sits on the old branch: a PD there must not be found again */
    c->cur.tf[TF_PD] = NAN;
    c->cur.tf[TF_TR] = NAN;
    return rc_columns_eval(c, &c->cur);
}

/* ---------------------------------------------------------------------------------------------
 * The first point
 * ------------------------------------------------------------------------------------------- */
int rc_cont_first_point(rc_cont *c)
{
    const rc_sol *r = c->restart;
    int ntst = c->o.ntst, ncol = c->o.ncol, mult = c->o.mult, st;
    /* a restart keeps the stored NTST unless NTST is given; with MESH_TOL, NTST is the lower
     * bound of the adaptive NTST, and a stored point refined beyond it keeps its intervals */
    if (r && r->ntst > 0 &&
        (!c->o.ntst_set || (c->o.mesh_tol > 0 && r->ntst > ntst && r->ntst <= c->o.ntst_max)))
        ntst = r->ntst;
    if (r && r->kind == RC_PROBLEM_FORCED && c->o.mult == 1)
        mult = r->mult;
    int sw = c->o.sw;
    if (r && sw != 1 && rc_point_type_unlocated(c->restart_type)) {
        int t = c->restart_type - RC_PT_UNLOCATED;
        if (sw >= 2 || t == RC_PT_BP || t == RC_PT_HB || t == RC_PT_PD)
            return RC_ERR(&c->err, RC_ERR_CONFIG,
                          "the restart point is %s, a %s whose location failed: it is no "
                          "switching point (switch = none continues its branch from it)",
                          rc_point_type_str(c->restart_type), rc_point_type_str(t));
    }
    if (r && c->kind == RC_PROBLEM_AUTONOMOUS && r->kind == RC_PROBLEM_EQUILIBRIUM) {
        if (sw == 1)
            return RC_ERR(&c->err, RC_ERR_CONFIG,
                          "an autonomous branch cannot start from an equilibrium without "
                          "switching (switch = none)");
        if (c->restart_type != RC_PT_HB && sw != 2)
            return RC_ERR(&c->err, RC_ERR_CONFIG,
                          "periodic orbits start from a Hopf (HB) point; the restart point is "
                          "%s",
                          rc_point_type_str(c->restart_type));
        if ((st = hopf_start(c, r, ntst, ncol)))
            return st;
        if ((st = switch_tests(c)))
            return st < 0 ? st : RC_ERR_CONVERGENCE;
        c->cur.iters = 0;
        return rc_cont_report(c, &c->cur, RC_PT_EP, "branch switched at a Hopf point");
    }
    if (r && c->kind != RC_PROBLEM_EQUILIBRIUM && r->kind == c->kind &&
        ((c->restart_type == RC_PT_PD && sw == 0) || sw == 3)) {
        /* the doubled orbit needs twice the stored intervals; a given NTST is used (with
         * MESH_TOL as the lower bound) */
        int n2 = 2 * r->ntst;
        if (c->o.ntst_set)
            n2 = c->o.mesh_tol > 0 && n2 > c->o.ntst && n2 <= c->o.ntst_max ? n2 : c->o.ntst;
        if ((st = pd_start(c, r, n2, ncol)))
            return st;
        if ((st = switch_tests(c)))
            return st < 0 ? st : RC_ERR_CONVERGENCE;
        c->cur.iters = 0;
        char why[256];
        pd_start_note(why, sizeof why, r, n2, ncol);
        return rc_cont_report(c, &c->cur, RC_PT_EP, why);
    }
    if (r && r->kind == c->kind && c->restart_type == RC_PT_BP && (sw == 0 || sw == 4)) {
        if ((st = bp_start(c, r, c->restart_tan, ntst, ncol, mult)))
            return st;
        if ((st = switch_tests(c)))
            return st < 0 ? st : RC_ERR_CONVERGENCE;
        c->cur.iters = 0;
        c->cur.s = 0;
        return rc_cont_report(c, &c->cur, RC_PT_EP, "branch switched at a branch point");
    }
    if (sw >= 2) {
        static const char *const what[] = {"", "", "hopf", "pd", "bp"};
        static const char *const from[] = {"", "", "an HB point of an equilibrium branch",
                                           "a PD point", "a BP point"};
        return RC_ERR(&c->err, RC_ERR_CONFIG, "switch = %s needs a restart from %s", what[sw],
                      from[sw]);
    }
    if (r && r->kind != c->kind)
        return RC_ERR(&c->err, RC_ERR_CONFIG,
                      "cannot start a%s %s branch from a%s %s solution", "n",
                      rc_problem_name(c->kind), "n", rc_problem_name(r->kind));
    if ((st = rc_cont_engine(c, ntst, ncol, mult)))
        return st;
    double *X = c->cur.X;
    if (r) {
        if ((st = restart_mesh(c, r)))
            return st;
        if ((st = rc_coll_from_sol(c->coll, r, X)))
            return rc_error_copy(&c->err, (const rc_error *)c->coll);
        rc_coll_set_pars(c->coll, c->par);
        if (c->icp >= 0)
            X[c->nX - rc_coll_nq(c->coll) + (c->kind == RC_PROBLEM_AUTONOMOUS)] = c->par[c->icp];
        double *X0 = malloc(sizeof(double) * (size_t)c->nX);
        if (!X0)
            return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        memcpy(X0, X, sizeof(double) * (size_t)c->nX);
        st = solve_start(c, X);
        if (st > 0 && c->icp >= 0) {
            char first[RC_ERRMSG_MAX];
            snprintf(first, sizeof first, "%s", rc_errmsg(c));
            memcpy(X, X0, sizeof(double) * (size_t)c->nX);
            if ((st = restart_at_fold(c, X)) > 0)
                RC_ERR(&c->err, RC_ERR_CONVERGENCE, "%s", first);
        }
        if (st)
            rc_error_prefix(&c->err, "restart: ");
        else if (restart_is_stored(c, r, X0, X))
            c->report_sol = r;
        free(X0);
    } else if (c->kind == RC_PROBLEM_EQUILIBRIUM) {
        rc_sol *s = rc_sol_create(RC_PROBLEM_EQUILIBRIUM, c->n, c->npar, 0, 0);
        if (!s)
            return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        memcpy(s->par, c->par, sizeof(double) * (size_t)c->npar);
        if (rc_system_has_start(c->sys))
            st = rc_system_eval_start(c->sys, 0.0, c->par, s->u, &c->err);
        if (!st)
            st = rc_coll_from_sol(c->coll, s, X);
        rc_sol_free(s);
        if (!st)
            st = solve_start(c, X);
    } else {
        rc_sol *s = rc_sol_create(c->kind, c->n, c->npar, ntst, ncol);
        if (!s)
            return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        s->mult = mult;
        memcpy(s->par, c->par, sizeof(double) * (size_t)c->npar);
        memcpy(s->mesh, rc_coll_mesh(c->coll), sizeof(double) * (size_t)(ntst + 1));
        if (c->kind == RC_PROBLEM_AUTONOMOUS) {
            if (!rc_system_has_start(c->sys) || !(c->o.period > 0))
                st = RC_ERR(&c->err, RC_ERR_CONFIG,
                            "an autonomous periodic orbit starts from a Hopf point (restart from "
                            "an HB label) or from a starting guess with the run key 'period'");
            else
                st = user_guess(c, s, c->o.period);
        } else if (rc_system_has_start(c->sys)) {
            double TF;
            if (!(st = rc_system_eval_period(c->sys, c->par, &TF, &c->err)))
                st = user_guess(c, s, mult * TF);
        } else {
            st = rc_cont_linear_response(c, s, 0);
        }
        if (!st)
            st = rc_coll_from_sol(c->coll, s, X);
        if (!st) {
            st = solve_start(c, X);
            /* second guess: the linearization at rest (a strong input distorts the averaged
             * one); then the homotopy from zero excitation */
            if (st > 0 && c->kind == RC_PROBLEM_FORCED && !rc_system_has_start(c->sys) &&
                rc_system_excitation_par(c->sys) >= 0) {
                int st2 = rc_cont_linear_response(c, s, 1);
                if (!st2)
                    st2 = rc_coll_from_sol(c->coll, s, X);
                if (!st2)
                    st2 = solve_start(c, X);
                if (st2 <= 0)
                    st = st2;
            }
            if (st > 0 && c->kind == RC_PROBLEM_FORCED) {
                char first[RC_ERRMSG_MAX];
                snprintf(first, sizeof first, "%s", rc_errmsg(c));
                int h = excitation_homotopy(c, X);
                if (h == 0)
                    st = solve_start(c, X);
                else if (h > 0 && rc_system_excitation_par(c->sys) < 0)
                    RC_ERR(&c->err, RC_ERR_CONVERGENCE,
                           "no first orbit: Newton from the linear response failed (%s)", first);
                if (h < 0)
                    st = h;
            }
        }
        rc_sol_free(s);
    }
    if (st)
        return st < 0 ? st : RC_ERR_CONVERGENCE;
    if ((st = rc_cont_finalize(c, &c->cur)))
        return st < 0 ? st : RC_ERR_CONVERGENCE;
    c->cur.s = 0;
    return rc_cont_report(c, &c->cur, RC_PT_EP,
                          r ? (c->restart_note[0] ? c->restart_note : "restart") : "");
}

int rc_cont_start(rc_cont *c)
{
    if (!c)
        return RC_ERR_ARG;
    if (c->started)
        return RC_ERR(&c->err, RC_ERR_STATE, "the run has already started");
    rc_error_clear(&c->err);
    c->o_user = c->o;
    rc_cont_opts *o = &c->o;
    int forced = rc_system_is_forced(c->sys);
    c->kind = o->kind >= 0 ? o->kind
                           : (c->restart ? c->restart->kind
                                         : (forced ? RC_PROBLEM_FORCED : RC_PROBLEM_EQUILIBRIUM));
    if (c->kind == RC_PROBLEM_FORCED && !forced)
        return RC_ERR(&c->err, RC_ERR_CONFIG,
                      "problem = forced needs a forced system (it has no forcing period)");
    c->icp = -1;
    if (o->parname[0])
        c->icp = rc_system_find_par(c->sys, o->parname);
    else if (o->nmx > 0)
        return RC_ERR(&c->err, RC_ERR_CONFIG,
                      "no continuation parameter: set the run key 'parameter' (or NMX = 0 for a "
                      "single point)");
    if ((o->nuzr || o->nstop || o->ntstop) && c->icp < 0)
        return RC_ERR(&c->err, RC_ERR_CONFIG, "UZR and STOP values need a continued parameter");
    if (o->dsmin > o->dsmax)
        return RC_ERR(&c->err, RC_ERR_CONFIG, "DSMIN (%g) is larger than DSMAX (%g)", o->dsmin,
                      o->dsmax);
    if (c->kind == RC_PROBLEM_EQUILIBRIUM)
        o->detect &= (1u << RC_PT_LP) | (1u << RC_PT_BP) | (1u << RC_PT_HB);
    else
        o->detect &= ~(1u << RC_PT_HB);
    double a = fmin(fmax(fabs(o->ds), o->dsmin), o->dsmax);
    c->ds = o->ds < 0 ? -a : a;
    c->ntf = TF_NFIXED + o->nuzr + o->nstop;
    /* restart parameters, unless set explicitly */
    if (c->restart)
        for (int i = 0; i < c->npar; i++)
            if (!c->par_set[i])
                c->par[i] = c->restart->par[i];
    c->ifold = -1;
    if (o->foldname[0]) {
        int st = fold_setup(c);
        if (st)
            return st;
    } else if (c->restart && c->restart->n != c->n) {
        int st = locus_point_orbit(c);
        if (st)
            return st;
    }
    /* l1 at the Hopf points of a branch of equilibria (their d-file notes) */
    if (c->kind == RC_PROBLEM_EQUILIBRIUM && !c->eql && (o->detect & (1u << RC_PT_HB)) &&
        !(c->hbl = rc_eqlocus_create(c->sys, 1)))
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    /* the arclength of AUTO's appended oscillator: a forced orbit's own branch only (a
     * locus's vector holds more than the orbit) */
    if (o->arclength == RC_ARC_OSCILLATOR &&
        (c->kind != RC_PROBLEM_FORCED || c->ifold >= 0 || c->itheta >= 0 || c->nl2 > 0))
        return RC_ERR(&c->err, RC_ERR_CONFIG,
                      "arclength = oscillator applies to a branch of forced orbits, not to %s",
                      c->kind != RC_PROBLEM_FORCED ? "this problem" : "a locus");
    c->osc = o->arclength == RC_ARC_OSCILLATOR;
    /* inner-product weights of q */
    int aut = c->kind == RC_PROBLEM_AUTONOMOUS;
    int kf = aut + (c->icp >= 0); /* q: [T,] parameter, free parameter[, theta] */
    int nq = kf + (c->ifold >= 0) + (c->itheta >= 0) + (c->ibeta >= 0);
    free(c->thq);
    c->thq = rc_calloc((size_t)(nq ? nq : 1), sizeof(double));
    if (!c->thq)
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    if (aut)
        c->thq[0] = 0; /* AUTO's convention: the period does not enter the arclength */
    if (c->icp >= 0)
        c->thq[aut] = 1;
    if (c->ifold >= 0)
        c->thq[kf] = 1;
    if (c->itheta >= 0)
        c->thq[kf + 1] = 1;
    if (c->ibeta >= 0)
        c->thq[kf + 1 + (c->itheta >= 0)] = 1;
    for (int i = 0; i < o->nthl; i++) {
        if (o->thl[i].ipar == -2 && aut)
            c->thq[0] = o->thl[i].value;
        else if (o->thl[i].ipar == -1 || (o->thl[i].ipar == c->icp && c->icp >= 0))
            c->thq[aut] = o->thl[i].value;
        else if (c->ifold >= 0 && o->thl[i].ipar == c->ifold)
            c->thq[kf] = o->thl[i].value;
    }
    if (!(c->mon = rc_monitor_create(c->sys)))
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    if (c->ifold >= 0)
        rc_monitor_set_l2_states(c->mon, c->nl2 > 0 ? c->nl2 : c->n / 2);
    c->monv = rc_calloc((size_t)(rc_monitor_count(c->mon) + 1), sizeof(double));
    c->colmon = rc_calloc((size_t)(rc_monitor_count(c->mon) + 1), sizeof(double));
    if (!c->monv || !c->colmon || rc_cont_curve_alloc(c) || rc_cont_retrace_alloc(c))
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    int rs = rc_columns_resolve(c);
    if (rs)
        return rs;
    c->mguard = 0;
    c->started = 1;
    int st = rc_cont_first_point(c);
    if (st == RC_STOPPED)
        return st;
    if (st) {
        c->done = 1;
        if (c->err.status == RC_OK)
            RC_ERR(&c->err, st < 0 ? st : RC_ERR_CONVERGENCE, "the first point failed");
        if (c->err.status > 0)
            c->err.status = RC_ERR_CONVERGENCE;
        return c->err.status;
    }
    return RC_OK;
}
