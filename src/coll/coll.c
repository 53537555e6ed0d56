/* coll — the collocation engine: residual, Jacobian, condensation, solves, conversions. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "../la/la.h"
#include "../la/la_impl.h"
#include "coll_impl.h"

/* The threads a parallel region of the condensation may use (OMP_NUM_THREADS at creation)
 * and the calling thread's number in it: each thread has its own scratch block. */
static int max_threads(void)
{
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}
static int thread_num(void)
{
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}

RC_ERROR_ACCESSORS(coll)

const char *rc_problem_name(int kind)
{
    switch (kind) {
    case RC_PROBLEM_EQUILIBRIUM:
        return "equilibrium";
    case RC_PROBLEM_FORCED:
        return "forced";
    case RC_PROBLEM_AUTONOMOUS:
        return "autonomous";
    default:
        return "unknown";
    }
}

static int is_orbit(const rc_coll *c) { return c->kind != RC_PROBLEM_EQUILIBRIUM; }

int rc_coll_kind(const rc_coll *c) { return c->kind; }
int rc_coll_ntst(const rc_coll *c) { return is_orbit(c) ? c->ntst : 0; }
int rc_coll_ncol(const rc_coll *c) { return is_orbit(c) ? c->s : 0; }
int rc_coll_dim(const rc_coll *c) { return c->n; }
int rc_coll_mult(const rc_coll *c) { return c->mult; }
int rc_coll_nq(const rc_coll *c) { return c->nq; }
const double *rc_coll_mesh(const rc_coll *c) { return c->mesh; }

int rc_coll_nstage(const rc_coll *c)
{
    return is_orbit(c) ? c->ntst * c->s * c->n : c->n;
}

int rc_coll_size(const rc_coll *c)
{
    if (!is_orbit(c))
        return c->n + c->nq;
    return c->ntst * c->n * (1 + c->s) + c->nq;
}

/* offsets into X */
static double *Uof(const rc_coll *c, const double *X, int j)
{
    return (double *)X + (size_t)j * c->n;
}
static double *Kof(const rc_coll *c, const double *X, int j)
{
    return (double *)X + (size_t)c->ntst * c->n + (size_t)j * c->s * c->n;
}
static double *qof(const rc_coll *c, const double *X)
{
    return (double *)X + (rc_coll_size(c) - c->nq);
}

/* The powers of the interval lengths that error_density scales with, once a mesh (it runs at
 * every point, the mesh changes at an adaptation): hpw[j] = h_j^(1-s) (s-1)!, hpw[N + j] =
 * h_j^(s+1). Orbits only. */
static void mesh_powers(rc_coll *c)
{
    int N = c->ntst, s = c->s;
    double fact = 1; /* (s-1)! */
    for (int k = 2; k < s; k++)
        fact *= k;
    for (int j = 0; j < N; j++) {
        double h = c->mesh[j + 1] - c->mesh[j];
        c->hpw[j] = pow(h, 1 - s) * fact;
        c->hpw[N + j] = pow(h, s + 1);
    }
}

rc_coll *rc_coll_create(const rc_system *sys, int kind, int ntst, int ncol, int mult, int nfree,
                        const int *ifree)
{
    if (!sys || kind < RC_PROBLEM_EQUILIBRIUM || kind > RC_PROBLEM_AUTONOMOUS || nfree < 0 ||
        (nfree > 0 && !ifree))
        return NULL;
    int orbit = kind != RC_PROBLEM_EQUILIBRIUM;
    if (orbit && (ntst < 1 || ncol < RC_NCOL_MIN || ncol > RC_NCOL_MAX))
        return NULL;
    if (kind == RC_PROBLEM_FORCED && (mult < 1 || !rc_system_is_forced(sys)))
        return NULL;
    int npar = rc_system_npar(sys);
    for (int k = 0; k < nfree; k++) {
        if (ifree[k] < 0 || ifree[k] >= npar)
            return NULL;
        for (int m = 0; m < k; m++)
            if (ifree[m] == ifree[k])
                return NULL;
    }
    rc_coll *c = rc_calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->sys = sys;
    c->kind = kind;
    c->n = rc_system_dim(sys);
    c->npar = npar;
    c->ntst = orbit ? ntst : 1;
    c->s = orbit ? ncol : 1;
    c->literal = 1;
    c->mult = kind == RC_PROBLEM_FORCED ? mult : 1;
    c->nfree = nfree;
    c->nq = nfree + (kind == RC_PROBLEM_AUTONOMOUS);
    if (orbit && rc_gauss_init(&c->g, ncol)) {
        free(c);
        return NULL;
    }
    for (int r = 0; orbit && r < ncol; r++)
        rc_gauss_basis(&c->g, (double)r / ncol, NULL, c->Lrow + r * ncol);
    for (int k = 0; orbit && k < ncol; k++)
        for (int l = 0; l < ncol; l++) {
            double acc = 0;
            for (int m = 0; m < ncol; m++)
                acc += c->g.a[k * ncol + m] * c->g.a[m * ncol + l];
            c->a2[k * ncol + l] = acc;
        }
    int n = c->n, N = c->ntst, s = c->s, nq = c->nq, sn = s * n;
    int nst = rc_coll_nstage(c);
    size_t nqa = (size_t)(nq ? nq : 1);
    c->sw = rc_syswork_create(sys);
    c->ifree = rc_calloc((size_t)(nfree ? nfree : 1), sizeof(int));
    c->mesh = rc_calloc((size_t)N + 1, sizeof(double));
    c->par = rc_calloc((size_t)(npar ? npar : 1), sizeof(double));
    c->bwY = rc_calloc(nqa * nst, sizeof(double));
    c->bwq = rc_calloc(nqa * nqa, sizeof(double));
    c->brhs = rc_calloc(nqa, sizeof(double));
    c->Tp = rc_calloc((size_t)(nfree ? nfree : 1), sizeof(double));
    c->Y = rc_calloc((size_t)nst, sizeof(double));
    c->Fv = rc_calloc((size_t)nst, sizeof(double));
    c->G = rc_calloc((size_t)nst, sizeof(double));
    c->C = rc_calloc((size_t)N * n, sizeof(double));
    c->bres = rc_calloc(nqa, sizeof(double));
    c->Jpk = rc_calloc((size_t)sn * (nfree ? nfree : 1), sizeof(double));
    c->ftk = rc_calloc((size_t)sn, sizeof(double));
    c->tstage = rc_calloc(3 * (size_t)s, sizeof(double));
    c->qs = rc_calloc(nqa, sizeof(double));
    size_t nfa = (size_t)(nfree ? nfree : 1);
    c->Tpl = rc_calloc(nfa, sizeof(double));
    c->Tmi = rc_calloc(nfa, sizeof(double));
    c->ppl = rc_calloc(nfa, sizeof(double));
    c->pmi = rc_calloc(nfa, sizeof(double));
    c->fa = rc_calloc((size_t)sn, sizeof(double));
    c->fb = rc_calloc((size_t)n, sizeof(double));
    c->pwork = rc_calloc((size_t)(npar ? npar : 1), sizeof(double));
    c->Jpall = rc_calloc((size_t)nst * nfa, sizeof(double));
    int ok = c->Jpall && c->Tpl && c->Tmi && c->ppl && c->pmi && c->fa && c->fb && c->pwork && c->sw && c->ifree && c->mesh && c->par && c->bwY && c->bwq && c->brhs && c->Tp &&
             c->Y && c->Fv && c->G && c->C && c->bres && c->Jpk && c->ftk && c->tstage && c->qs;
    if (ok && orbit) {
        c->Jst = rc_calloc((size_t)N * sn * n, sizeof(double));
        c->kin = rc_calloc((size_t)n, sizeof(int));
        c->kin_of = rc_calloc((size_t)n, sizeof(int));
        c->rest = rc_calloc((size_t)n, sizeof(int));
        c->kl = rc_calloc((size_t)n, sizeof(int));
        c->rpos = rc_calloc((size_t)n, sizeof(int));
        c->tpos = rc_calloc((size_t)n, sizeof(int));
        c->nthr = max_threads();
        /* the lane copy: the stage order s nr is at most 16 for some nr in [ceil(n/2), n]
         * (kinematic rows have distinct targets that are not kinematic) */
        int nrl = n < 16 / s ? n : 16 / s;
        c->lane_max = nrl >= (n + 1) / 2 ? s * nrl : 0;
        /* with lanes, at least 8 sn (n + nq): four intervals' reduced solves (stage_solve4) */
        c->tscr_len = 3 * (size_t)sn * (n + nq) + 2 * (size_t)n * n;
        if (c->lane_max > 0 && c->tscr_len < 8 * (size_t)sn * (n + nq))
            c->tscr_len = 8 * (size_t)sn * (n + nq);
        c->tscr = rc_calloc((size_t)c->nthr * c->tscr_len, sizeof(double));
        c->D = rc_calloc((size_t)N * sn * sn, sizeof(double));
        c->piv = rc_calloc((size_t)N * sn, sizeof(int));
        if (c->lane_max > 0 && N >= 4)
            c->Dl = rc_calloc((size_t)(N / 4) * 4 * c->lane_max * c->lane_max, sizeof(double));
        c->W = rc_calloc((size_t)N * sn * (n + nq), sizeof(double));
        c->WG = rc_calloc((size_t)N * sn, sizeof(double));
        c->Z = rc_calloc((size_t)N * sn * nqa, sizeof(double));
        c->Phi = rc_calloc((size_t)N * n * n, sizeof(double));
        c->r = rc_calloc((size_t)N * n, sizeof(double));
        c->rho = rc_calloc(nqa, sizeof(double));
        c->xs = rc_calloc((size_t)N * n, sizeof(double));
        c->cy = rc_cyclic_create(N, n, nq, nq);
        c->sgn = rc_calloc((size_t)N, sizeof(int));
        c->lgd = rc_calloc((size_t)N, sizeof(double));
        c->dqpart = rc_calloc((size_t)N * nqa * nqa, sizeof(double));
        c->rhopart = rc_calloc((size_t)N * nqa, sizeof(double));
        c->errwork = rc_calloc((size_t)N * n, sizeof(double));
        c->adw = rc_calloc(2 * (size_t)N + 1, sizeof(double));
        c->hpw = rc_calloc(2 * (size_t)N, sizeof(double));
        c->rows = rc_calloc(2 * ((size_t)N * s + 1) * n, sizeof(double));
        c->closure = rc_calloc((size_t)n, sizeof(int));
        c->shift = rc_calloc((size_t)n, sizeof(double));
        c->anti = rc_calloc((size_t)n, sizeof(int));
        ok = c->Jst && c->kin && c->kin_of && c->rest && c->kl && c->rpos && c->tpos && c->tscr &&
             c->closure && c->anti && c->D && c->piv && c->W && c->WG && c->Z && c->Phi && c->r &&
             c->rho && c->xs && c->cy && c->sgn && c->lgd && c->dqpart && c->rhopart &&
             c->errwork && c->shift && c->adw && c->hpw && c->rows &&
             (c->Dl || c->lane_max == 0 || N < 4);
    } else if (ok) {
        c->Je = rc_calloc((size_t)n * n, sizeof(double));
        c->Jfull = rc_calloc((size_t)(n + nq) * (n + nq), sizeof(double));
        c->jpiv = rc_calloc((size_t)(n + nq), sizeof(int));
        c->xs = rc_calloc((size_t)(n + nq), sizeof(double));
        ok = c->Je && c->Jfull && c->jpiv && c->xs;
    }
    if (!ok) {
        rc_coll_free(c);
        return NULL;
    }
    for (int k = 0; k < nfree; k++)
        c->ifree[k] = ifree[k];
    for (int j = 0; j <= N; j++)
        c->mesh[j] = (double)j / N;
    if (orbit)
        mesh_powers(c);
    for (int i = 0; orbit && i < n; i++)
        c->closure[i] = 1;
    rc_system_get_pars(sys, c->par);
    return c;
}

void rc_coll_free(rc_coll *c)
{
    if (!c)
        return;
    rc_syswork_free(c->sw);
    free(c->ifree);
    free(c->mesh);
    free(c->par);
    free(c->bwY);
    free(c->bwq);
    free(c->brhs);
    free(c->Tp);
    free(c->Y);
    free(c->Fv);
    free(c->G);
    free(c->C);
    free(c->bres);
    free(c->Jpk);
    free(c->ftk);
    free(c->tstage);
    free(c->qs);
    free(c->Tpl);
    free(c->Tmi);
    free(c->ppl);
    free(c->pmi);
    free(c->fa);
    free(c->fb);
    free(c->pwork);
    free(c->Jpall);
    free(c->Jst);
    free(c->kin);
    free(c->kin_of);
    free(c->rest);
    free(c->kl);
    free(c->rpos);
    free(c->tpos);
    free(c->tscr);
    free(c->D);
    free(c->piv);
    free(c->Dl);
    free(c->W);
    free(c->WG);
    free(c->Z);
    free(c->Phi);
    free(c->r);
    free(c->rho);
    free(c->xs);
    free(c->errwork);
    free(c->adw);
    free(c->hpw);
    free(c->rows);
    rc_cyclic_free(c->cy);
    rc_cyclic_free(c->cy_anti);
    free(c->closure);
    free(c->shift);
    free(c->anti);
    free(c->sgn);
    free(c->lgd);
    free(c->dqpart);
    free(c->rhopart);
    free(c->Je);
    free(c->Jfull);
    free(c->jpiv);
    free(c);
}

/* Why mesh (N intervals) is no mesh, NULL when it is one. */
static const char *mesh_fault(const double *mesh, int N)
{
    if (mesh[0] != 0 || mesh[N] != 1)
        return "a mesh must run from 0 to 1";
    for (int j = 0; j < N; j++)
        if (!(mesh[j + 1] > mesh[j]))
            return "mesh points must increase";
    return NULL;
}

int rc_coll_set_mesh(rc_coll *c, const double *mesh)
{
    if (!is_orbit(c))
        return RC_OK;
    int N = c->ntst;
    const char *why = mesh_fault(mesh, N);
    if (why)
        return RC_ERR(&c->err, RC_ERR_ARG, "%s", why);
    memcpy(c->mesh, mesh, sizeof(double) * (size_t)(N + 1));
    mesh_powers(c);
    c->have_factor = 0;
    return RC_OK;
}

int rc_coll_set_closure(rc_coll *c, const int *sign)
{
    if (!is_orbit(c))
        return RC_ERR(&c->err, RC_ERR_ARG, "a closure sign needs an orbit problem");
    for (int i = 0; sign && i < c->n; i++)
        if (sign[i] != 1 && sign[i] != -1)
            return RC_ERR(&c->err, RC_ERR_ARG, "closure sign %d of component %d is not +1 or -1",
                          sign[i], i + 1);
    for (int i = 0; i < c->n; i++) {
        c->closure[i] = sign ? sign[i] : 1;
        if (c->closure[i] < 0)
            c->shift[i] = 0; /* an antiperiodic component is no angle */
    }
    c->have_factor = 0;
    return RC_OK;
}

int rc_coll_closure(const rc_coll *c, int i)
{
    return is_orbit(c) && i >= 0 && i < c->n ? c->closure[i] : 1;
}

double rc_coll_shift(const rc_coll *c, int i)
{
    return is_orbit(c) && i >= 0 && i < c->n ? c->shift[i] : 0;
}

int rc_coll_rotating(const rc_coll *c)
{
    for (int i = 0; is_orbit(c) && i < c->n; i++)
        if (c->shift[i] != 0)
            return 1;
    return 0;
}

/* The rotation of s: for each periodic component i whose end value exceeds its start by
 * 2 pi k (k != 0, to RC_ROTATION_TOL), shift[i] = 2 pi k, else 0 (AUTO-07p's test of the
 * starting data, NRTN, with a tolerance: a component that is not closed is no rotation). */
#define RC_ROTATION_TOL 0.1
static void rotation_of(rc_coll *c, const rc_sol *s)
{
    const double twopi = 6.283185307179586;
    int n = c->n, last = rc_sol_rows(s) - 1;
    for (int i = 0; i < n; i++) {
        c->shift[i] = 0;
        if (s->ntst < 1 || last < 1 || c->closure[i] != 1)
            continue;
        double d = s->u[(size_t)last * n + i] - s->u[i], k = nearbyint(d / twopi);
        if (k != 0 && fabs(d - twopi * k) < RC_ROTATION_TOL)
            c->shift[i] = twopi * k;
    }
}

int rc_coll_set_pars(rc_coll *c, const double *p)
{
    if (c->npar)
        memcpy(c->par, p, sizeof(double) * (size_t)c->npar);
    return RC_OK;
}

static int qpar_offset(const rc_coll *c) { return c->kind == RC_PROBLEM_AUTONOMOUS ? 1 : 0; }

static void load_pars(rc_coll *c, const double *X)
{
    const double *q = qof(c, X);
    int off = qpar_offset(c);
    for (int k = 0; k < c->nfree; k++)
        c->par[c->ifree[k]] = q[off + k];
}

void rc_coll_pars(const rc_coll *c, const double *X, double *p)
{
    if (c->npar)
        memcpy(p, c->par, sizeof(double) * (size_t)c->npar);
    const double *q = qof(c, X);
    int off = qpar_offset(c);
    for (int k = 0; k < c->nfree; k++)
        p[c->ifree[k]] = q[off + k];
}

/* Response period and, for forced orbits, its derivatives with respect to the free parameters
 * (central differences of T_F). */
static int period_of(rc_coll *c, const double *X, int want_derivs)
{
    if (c->kind == RC_PROBLEM_EQUILIBRIUM) {
        c->T = 0;
        return 0;
    }
    if (c->kind == RC_PROBLEM_AUTONOMOUS) {
        c->T = qof(c, X)[0];
        if (!(c->T > 0) || !isfinite(c->T)) {
            RC_ERR(&c->err, RC_ERR_CONVERGENCE, "the period became %g", c->T);
            return 1;
        }
        return 0;
    }
    double TF;
    int st = rc_system_eval_period(c->sys, c->par, &TF, &c->err);
    if (st)
        return st == RC_ERR_USER ? -1 : 1;
    c->T = c->mult * TF;
    for (int k = 0; k < c->nfree; k++) {
        c->Tp[k] = 0;
        if (!want_derivs)
            continue;
        double *pk = &c->par[c->ifree[k]], p0 = *pk;
        double h = 6.0554544523933395e-06 * fmax(fabs(p0), 1.0), Ta, Tb;
        volatile double pa = p0 + h, pb = p0 - h;
        *pk = pa;
        st = rc_system_eval_period(c->sys, c->par, &Ta, &c->err);
        *pk = pb;
        if (!st)
            st = rc_system_eval_period(c->sys, c->par, &Tb, &c->err);
        *pk = p0;
        if (st)
            return st == RC_ERR_USER ? -1 : 1;
        c->Tp[k] = c->mult * (Ta - Tb) / (pa - pb);
        c->Tpl[k] = c->mult * Ta;
        c->Tmi[k] = c->mult * Tb;
        c->ppl[k] = pa;
        c->pmi[k] = pb;
    }
    return 0;
}

int rc_coll_period(rc_coll *c, const double *X, double *T)
{
    load_pars(c, X);
    int st = period_of(c, X, 0);
    *T = c->T;
    return st;
}

int rc_coll_set_border(rc_coll *c, int i, const double *wY, const double *wq, double rhs)
{
    if (i < 0 || i >= c->nq)
        return RC_ERR(&c->err, RC_ERR_ARG, "border row %d outside 0..%d", i, c->nq - 1);
    int nst = rc_coll_nstage(c);
    memcpy(c->bwY + (size_t)i * nst, wY, sizeof(double) * (size_t)nst);
    for (int k = 0; k < c->nq; k++)
        c->bwq[i + (size_t)c->nq * k] = wq ? wq[k] : 0;
    c->brhs[i] = rhs;
    return RC_OK;
}

/* Calls F(s, ...) with s as a literal for the usual NCOL (2 to 5), so that the inlined F has its
 * loops over the collocation points unrolled; other s take the same code with s unknown. */
#define NCOL_DISPATCH(s, F, ...)                                                                   \
    do {                                                                                           \
        switch (s) {                                                                               \
        case 2:                                                                                    \
            F(2, __VA_ARGS__);                                                                     \
            break;                                                                                 \
        case 3:                                                                                    \
            F(3, __VA_ARGS__);                                                                     \
            break;                                                                                 \
        case 4:                                                                                    \
            F(4, __VA_ARGS__);                                                                     \
            break;                                                                                 \
        case 5:                                                                                    \
            F(5, __VA_ARGS__);                                                                     \
            break;                                                                                 \
        default:                                                                                   \
            F(s, __VA_ARGS__);                                                                     \
            break;                                                                                 \
        }                                                                                          \
    } while (0)

/* Calls F(n, s, ...) with the state count n and the stage count s as literals for NCOL 4 and
 * 2 to 4 states, so that the inlined F has its loops over the states and the collocation points
 * unrolled; other sizes take the same code with n and s unknown (the same operations in the
 * same order either way). */
#define NS_DISPATCH(n, s, F, ...)                                                                  \
    do {                                                                                           \
        switch ((s) == 4 ? (n) : 0) {                                                              \
        case 2:                                                                                    \
            F(2, 4, __VA_ARGS__);                                                                  \
            break;                                                                                 \
        case 3:                                                                                    \
            F(3, 4, __VA_ARGS__);                                                                  \
            break;                                                                                 \
        case 4:                                                                                    \
            F(4, 4, __VA_ARGS__);                                                                  \
            break;                                                                                 \
        default:                                                                                   \
            F(n, s, __VA_ARGS__);                                                                  \
            break;                                                                                 \
        }                                                                                          \
    } while (0)

/* The stage values of one interval, y[k n + i] = U[i] + h sum_l a[k s + l] K[l n + i], each sum
 * in ascending l from 0. The callers pass s as a constant (ncol_dispatch), so that the sum over
 * l is unrolled and the loop over the states is the only loop left: the same operations in the
 * same order for every s. */
RC_LA_INLINE void stage_values_interval(int s, int n, const double *restrict a, double h,
                                        const double *restrict U, const double *restrict K,
                                        double *restrict y)
{
    for (int k = 0; k < s; k++) {
        const double *ak = a + k * s;
        double *yk = y + (size_t)k * n;
        for (int i = 0; i < n; i++) {
            double acc = 0;
            for (int l = 0; l < s; l++)
                acc += ak[l] * K[(size_t)l * n + i];
            yk[i] = U[i] + h * acc;
        }
    }
}

/* The values at s points of every interval from the table a (a[k s + l], k, l < s: the
 * collocation matrix for the stage values, Lrow for a solution's rows) into Y (s n per
 * interval): s a literal in each case of NCOL_DISPATCH, the states a literal too for 2 to 4 of
 * them. */
RC_LA_INLINE void interval_values_all(int s, const rc_coll *c, const double *a, const double *X,
                                      double *Y)
{
    for (int j = 0; j < c->ntst; j++) {
        double h = c->mesh[j + 1] - c->mesh[j], *y = Y + (size_t)j * s * c->n;
        const double *U = Uof(c, X, j), *K = Kof(c, X, j);
        switch (c->n) {
        case 2:
            stage_values_interval(s, 2, a, h, U, K, y);
            break;
        case 3:
            stage_values_interval(s, 3, a, h, U, K, y);
            break;
        case 4:
            stage_values_interval(s, 4, a, h, U, K, y);
            break;
        default:
            stage_values_interval(s, c->n, a, h, U, K, y);
            break;
        }
    }
}

/* Compiled for AVX2 and the baseline (RC_LA_KERNEL), the kernels inlined with s and n literal:
 * the sums over the states four wide instead of two (Duffing: 30.0 -> 21.6 million
 * instructions, the quarter car 20.8 -> 11.2), the same operations per entry. */
RC_LA_KERNEL void rc_coll_stage_values(const rc_coll *c, const double *X, double *Y)
{
    if (!is_orbit(c)) {
        memcpy(Y, X, sizeof(double) * (size_t)c->n);
        return;
    }
    NCOL_DISPATCH(c->s, interval_values_all, c, c->g.a, X, Y);
}

void rc_coll_stage_weights(const rc_coll *c, double *w)
{
    int n = c->n, s = c->s;
    if (!is_orbit(c)) {
        for (int i = 0; i < n; i++)
            w[i] = 1;
        return;
    }
    for (int j = 0; j < c->ntst; j++) {
        double h = c->mesh[j + 1] - c->mesh[j];
        for (int k = 0; k < s; k++)
            for (int i = 0; i < n; i++)
                w[((size_t)j * s + k) * n + i] = h * c->g.b[k];
    }
}

void rc_coll_stage_derivs(const rc_coll *c, const double *X, double *dY)
{
    if (!is_orbit(c)) {
        memset(dY, 0, sizeof(double) * (size_t)c->n);
        return;
    }
    memcpy(dY, Kof(c, X, 0), sizeof(double) * (size_t)rc_coll_nstage(c));
}

double rc_coll_resnorm(const rc_coll *c) { return c->resnorm; }
int rc_coll_has_factor(const rc_coll *c) { return c->have_factor; }


static void border_residuals(rc_coll *c, const double *X)
{
    int nst = rc_coll_nstage(c), nq = c->nq;
    const double *q = qof(c, X);
    for (int i = 0; i < nq; i++) {
        const double *wY = c->bwY + (size_t)i * nst;
        double acc = -c->brhs[i];
        for (int k = 0; k < nst; k++)
            acc += wY[k] * c->Y[k];
        for (int k = 0; k < nq; k++)
            acc += c->bwq[i + (size_t)nq * k] * q[k];
        c->bres[i] = acc;
    }
}

/* ---------------------------------------------------------------------------------------------
 * Equilibria
 * ------------------------------------------------------------------------------------------- */
static int eval_equilibrium(rc_coll *c, const double *X, int want_jac)
{
    int n = c->n, nq = c->nq, nf = n + nq, nfree = c->nfree;
    if (want_jac)
        c->have_factor = 0;
    memcpy(c->Y, X, sizeof(double) * (size_t)n);
    int st = rc_system_eval(c->sys, c->sw, 0.0, X, c->par, c->Fv, want_jac ? c->Je : NULL,
                            nfree, c->ifree, want_jac ? c->Jpk : NULL, NULL, &c->err);
    if (st)
        return st;
    border_residuals(c, X);
    c->resnorm = fmax(rc_max_abs(c->Fv, (size_t)n), rc_max_abs(c->bres, (size_t)nq));
    if (!want_jac)
        return 0;
    double *J = c->Jfull;
    for (int j = 0; j < n; j++) {
        for (int i = 0; i < n; i++)
            J[i + (size_t)nf * j] = c->Je[i + (size_t)n * j];
        for (int i = 0; i < nq; i++)
            J[n + i + (size_t)nf * j] = c->bwY[(size_t)i * n + j];
    }
    for (int k = 0; k < nq; k++) {
        for (int i = 0; i < n; i++)
            J[i + (size_t)nf * (n + k)] = c->Jpk[i + (size_t)n * k];
        for (int i = 0; i < nq; i++)
            J[n + i + (size_t)nf * (n + k)] = c->bwq[i + (size_t)nq * k];
    }
    int info = rc_la_lu(nf, nf, J, nf, c->jpiv);
    if (info < 0)
        return RC_ERR(&c->err, RC_ERR_LAPACK, "LU of the equilibrium Jacobian failed");
    c->sign_D = rc_la_lu_det_sign(nf, J, nf, c->jpiv, &c->logdet_D);
    double tr = 0;
    for (int i = 0; i < n; i++)
        tr += c->Je[i + (size_t)n * i];
    c->trace_int = tr;
    if (info > 0) {
        RC_ERR(&c->err, RC_ERR_SINGULAR, "the equilibrium Jacobian is singular");
        return 1;
    }
    c->have_factor = 1;
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * Periodic orbits
 * ------------------------------------------------------------------------------------------- */

/* The column of free parameter p from the system's total parameter derivative (t = T tau
 * moving at T'(p) tau) at every stage (c->Y) into col: no evaluations of f. */
static int analytic_dp(rc_coll *c, int p, double *col)
{
    int n = c->n, s = c->s;
    for (int j = 0; j < c->ntst; j++) {
        double h = c->mesh[j + 1] - c->mesh[j];
        for (int k = 0; k < s; k++) {
            double tau = c->mesh[j] + c->g.c[k] * h;
            size_t at = ((size_t)j * s + k) * n;
            int st = rc_system_eval_dpar(c->sys, c->T * tau, c->Tp[p] * tau, c->Y + at, c->par,
                                         c->ifree[p], col + at, &c->err);
            if (st)
                return st;
        }
    }
    return 0;
}

/* Without analytic df/dp: the columns of the free parameters by central differences, the
 * ones that change the forcing period as the total derivative d/dp f(T(p) tau, u, p), at every
 * stage (c->Y) into c->Jpall (a parameter with the system's total derivative takes that
 * instead; with c->fused the first parameter's columns are left to eval_interval_ns). The stages are swept once per perturbed parameter set: a model
 * that caches what it derives from the parameters (the vehicle) then derives it 2 nfree times
 * per Jacobian, not 2 nfree times per stage. */
static int combined_dp(rc_coll *c)
{
    int n = c->n, s = c->s, nst = rc_coll_nstage(c);
    memcpy(c->pwork, c->par, sizeof(double) * (size_t)c->npar);
    for (int p = c->fused; p < c->nfree; p++) {
        int ip = c->ifree[p];
        double Ta = c->Tp[p] != 0 ? c->Tpl[p] : c->T, Tb = c->Tp[p] != 0 ? c->Tmi[p] : c->T;
        double *col = c->Jpall + (size_t)nst * p, inv = 1.0 / (c->ppl[p] - c->pmi[p]);
        if (rc_system_has_dpar(c->sys, ip)) {
            int st = analytic_dp(c, p, col);
            if (st)
                return st;
            continue;
        }
        for (int side = 0; side < 2; side++) {
            c->pwork[ip] = side ? c->pmi[p] : c->ppl[p];
            for (int j = 0; j < c->ntst; j++) {
                double h = c->mesh[j + 1] - c->mesh[j];
                for (int k = 0; k < s; k++) {
                    double tau = c->mesh[j] + c->g.c[k] * h;
                    size_t at = ((size_t)j * s + k) * n;
                    int st = rc_system_eval(c->sys, c->sw, (side ? Tb : Ta) * tau, c->Y + at,
                                            c->pwork, c->fa, NULL, 0, NULL, NULL, NULL, &c->err);
                    if (st) {
                        c->pwork[ip] = c->par[ip];
                        return st;
                    }
                    /* the same operations as (fa - fb) * inv */
                    for (int i = 0; i < n; i++)
                        col[at + i] = side ? (col[at + i] - c->fa[i]) * inv : c->fa[i];
                }
            }
        }
        c->pwork[ip] = c->par[ip];
    }
    return 0;
}

/* Residual and (optionally) condensed Jacobian of interval j for n = c->n states and s = c->s
 * stages (literals at the calls for NCOL 4 and 2 to 4 states, NS_DISPATCH, so that the loops
 * over the states and the stages are unrolled). The system is evaluated at the s stages by one
 * call (rc_system_eval_points), its results then read in place: f into c->Fv, df/du into
 * c->Jst, df/dp and df/dt of the s stages into c->Jpk and c->ftk. */
static inline int eval_interval_ns(int n, int s, rc_coll *c, const double *X, int j,
                                   int want_jac, int want_ft)
{
    int nq = c->nq, sn = s * n, nfree = c->nfree;
    double h = c->mesh[j + 1] - c->mesh[j], T = c->T;
    const double *U = Uof(c, X, j), *K = Kof(c, X, j);
    double *Yj = c->Y + (size_t)j * sn, *Fj = c->Fv + (size_t)j * sn, *Gj = c->G + (size_t)j * sn;
    double *W = c->W + (size_t)j * sn * (n + nq), *Jj = c->Jst + (size_t)j * s * n * n;
    double *tk = c->tstage, *tauk = c->tstage + s, *dtk = c->tstage + 2 * s;
    int aut = c->kind == RC_PROBLEM_AUTONOMOUS, off = qpar_offset(c);
    int comb = want_jac && c->combined, fused = comb && c->fused;
    for (int k = 0; k < s; k++) {
        tauk[k] = c->mesh[j] + c->g.c[k] * h;
        tk[k] = T * tauk[k];
        if (fused)
            dtk[k] = c->Tp[0] * tauk[k];
    }
    /* with `fused`, the first free parameter's total derivative beside f and df/du (into its
     * columns of c->Jpall, where combined_dp puts the others') */
    int st = fused ? rc_system_eval_points_dpar(c->sys, c->sw, s, tk, dtk, Yj, c->par, Fj, Jj,
                                                c->ifree[0], c->Jpall + (size_t)j * sn, &c->err)
                   : rc_system_eval_points(c->sys, c->sw, s, tk, Yj, c->par, Fj,
                                           want_jac ? Jj : NULL, comb ? 0 : nfree, c->ifree,
                                           want_jac && !comb ? c->Jpk : NULL,
                                           want_jac && want_ft && !comb ? c->ftk : NULL, &c->err);
    if (st)
        return st;
    double tr = 0;
    for (int k = 0; k < s; k++) {
        const double *f = Fj + (size_t)k * n, *Jk = Jj + (size_t)k * n * n;
        const double *ftk = c->ftk + (size_t)k * n;
        double tau = tauk[k];
        for (int i = 0; i < n; i++)
            Gj[(size_t)k * n + i] = K[(size_t)k * n + i] - T * f[i];
        if (!want_jac)
            continue;
        for (int i = 0; i < n; i++)
            tr += c->g.b[k] * h * Jk[i + (size_t)n * i];
        /* E (columns 0..n-1 of W): -T J_k */
        for (int m = 0; m < n; m++)
            for (int i = 0; i < n; i++)
                W[(size_t)sn * m + (size_t)k * n + i] = -T * Jk[i + (size_t)n * m];
        /* g (columns n..n+nq-1): derivatives with respect to q */
        if (aut)
            for (int i = 0; i < n; i++)
                W[(size_t)sn * n + (size_t)k * n + i] = -f[i];
        for (int p = 0; p < nfree; p++) {
            double *col = W + (size_t)sn * (n + off + p) + (size_t)k * n;
            double Tp = aut ? 0 : c->Tp[p];
            const double *jp = comb ? c->Jpall + (size_t)rc_coll_nstage(c) * p +
                                          ((size_t)j * s + k) * n
                                    : c->Jpk + ((size_t)nfree * k + p) * n;
            for (int i = 0; i < n; i++) {
                /* df/dp, or with comb the total d/dp f(T(p) tau, u, p) */
                double v = T * jp[i];
                if (Tp != 0)
                    v += Tp * f[i] + (comb ? 0 : T * ftk[i] * tau * Tp);
                col[i] = -v;
            }
        }
    }
    /* continuity; the last interval ends at S U_0 (the closure) */
    const double *Un = Uof(c, X, (j + 1) % c->ntst);
    double *Cj = c->C + (size_t)j * n;
    int last = j == c->ntst - 1;
    for (int i = 0; i < n; i++) {
        double acc = 0;
        for (int k = 0; k < s; k++)
            acc += c->g.b[k] * K[(size_t)k * n + i];
        Cj[i] = (last ? c->closure[i] * Un[i] + c->shift[i] : Un[i]) - U[i] - h * acc;
    }
    if (!want_jac)
        return 0;
    c->trace_int += T * tr;
    return 0;
}

/* eval_interval_ns's status into *st (a statement for NS_DISPATCH). */
#define EVAL_INTERVAL_NS(n, s, st, c, X, j, want_jac, want_ft)                                    \
    (*(st) = eval_interval_ns(n, s, c, X, j, want_jac, want_ft))

/* Residual and (optionally) condensed Jacobian of interval j (eval_interval_ns). */
static int eval_interval(rc_coll *c, const double *X, int j, int want_jac, int want_ft)
{
    int st = 0;
    NS_DISPATCH(c->n, c->s, EVAL_INTERVAL_NS, &st, c, X, j, want_jac, want_ft);
    return st;
}

/* Threads pay off when the condensation's arithmetic is well above the cost of waking them
 * (tens of microseconds): factor_work estimates its multiply-adds, N (ns^3/3 + ns^2 (n + nq))
 * for the LU of order ns = NCOL nr and its solves. The threshold keeps the choice made before
 * the kinematic rows were eliminated: threads from n = 14 on (bus-full at NTST 60: 1.1e6),
 * none for the half car (2.2e5) and smaller models. */
#define RC_PAR_FACTOR 1000000L
static long factor_work(const rc_coll *c)
{
    long ns = (long)c->s * c->nr;
    return (long)c->ntst * (ns * ns * ns / 3 + ns * ns * (c->n + c->nq));
}

/* The stage blocks up to this order are solved by rc_coll_small_lu_solve, with up to
 * RC_COLL_SMALL_SOLVE = order^2 nrhs: sizes at which rc_la_lu_solve runs its own loops (to
 * 32 768), whose results it gives (the same operations in the same order). */
#define RC_COLL_SMALL_LU    16
#define RC_COLL_SMALL_SOLVE 32768L

/* y[i] -= a[i] t for i in [i0, i1): one column of a triangular factor on the rows past a block
 * of small_lu_subst, four rows at a time as one vector operation of GCC's vector extension
 * where the rows come in whole groups of four (each lane the scalar x - a t: the same
 * rounding), the scalar loop otherwise. */
#if defined(__GNUC__)
typedef double small_v4 __attribute__((vector_size(32), aligned(8)));
#endif
RC_LA_INLINE void small_col_update(int i0, int i1, const double *restrict a, double t,
                                   double *restrict y)
{
#if defined(__GNUC__)
    if ((i1 - i0) % 4 == 0) {
#pragma GCC unroll 4
        for (int i = i0; i < i1; i += 4) {
            small_v4 v = *(small_v4 *)(y + i), w = *(const small_v4 *)(a + i);
            *(small_v4 *)(y + i) = v - w * t;
        }
        return;
    }
#endif
#pragma GCC unroll 16
    for (int i = i0; i < i1; i++)
        y[i] -= a[i] * t;
}

/* The forward substitution of small_lu_subst on the rows k0 .. k1 - 1 alone: x[i] -= L(i, k)
 * x[k] for k0 <= k < i < k1, in ascending k for every row (the whole of it for k0 = 0,
 * k1 = m; a block's own triangle in small_lu_fwd4). */
RC_LA_INLINE void small_lu_fwd_rows(int k0, int k1, const double *restrict LU, size_t ld,
                                    double *restrict x)
{
#pragma GCC unroll 16
    for (int k = k0; k < k1; k++) {
        const double *restrict l = LU + ld * k;
        double tk = x[k];
#pragma GCC unroll 16
        for (int i = k + 1; i < k1; i++)
            x[i] -= l[i] * tk;
    }
}

/* The back substitution of small_lu_subst on the rows k0 .. k1 - 1 alone: for k = k1 - 1 down
 * to k0, x[k] /= U(k, k), then x[i] -= U(i, k) x[k] for k0 <= i < k (the whole of it for
 * k0 = 0, k1 = m; a block's own triangle in small_lu_back4). */
RC_LA_INLINE void small_lu_back_rows(int k0, int k1, const double *restrict LU, size_t ld,
                                     double *restrict x)
{
#pragma GCC unroll 16
    for (int k = k1 - 1; k >= k0; k--) {
        const double *restrict u = LU + ld * k;
        x[k] /= u[k];
        double tk = x[k];
#pragma GCC unroll 16
        for (int i = k0; i < k; i++)
            x[i] -= u[i] * tk;
    }
}

/* x := U^-1 L^-1 x for rc_la_lu's factors of an order-m matrix (the interchanges already
 * applied): the column-by-column forward and back substitutions, each x[i] taking the columns'
 * products in ascending (forward) and descending (back) order, the operations of
 * rc_la_lu_solve's loops in their order. A zero x[k] is not skipped: x[i] - l[i] 0 is x[i] for
 * finite factors, up to the sign of a zero. */
RC_LA_INLINE void small_lu_subst(int m, const double *restrict LU, size_t ld, double *restrict x)
{
    small_lu_fwd_rows(0, m, LU, ld, x);
    small_lu_back_rows(0, m, LU, ld, x);
}

/* The forward substitution's rows kb .. kb + 3 of small_lu_subst4 (m a multiple of 4): the
 * block's own triangle (small_lu_fwd_rows), then each of its columns in ascending order on the
 * rows kb + 4 .. m - 1, so that every x[i] takes the columns in ascending order as column by
 * column. */
RC_LA_INLINE void small_lu_fwd4(int m, int kb, const double *restrict LU, size_t ld,
                                double *restrict x)
{
    small_lu_fwd_rows(kb, kb + 4, LU, ld, x);
#pragma GCC unroll 4
    for (int k = kb; k < kb + 4; k++)
        small_col_update(kb + 4, m, LU + ld * k, x[k], x);
}

/* The back substitution's rows kb .. kb + 3 of small_lu_subst4 (blocks taken from the last):
 * the block's own triangle (small_lu_back_rows), then each of its columns in descending order
 * on the rows 0 .. kb - 1, so that every x[i] takes the columns in descending order as column
 * by column. */
RC_LA_INLINE void small_lu_back4(int kb, const double *restrict LU, size_t ld,
                                 double *restrict x)
{
    small_lu_back_rows(kb, kb + 4, LU, ld, x);
#pragma GCC unroll 4
    for (int k = kb + 3; k >= kb; k--)
        small_col_update(0, kb, LU + ld * k, x[k], x);
}

/* small_lu_subst for m a literal multiple of 4 (8, 12, 16): the same products in the same
 * order for every x[i], with the rows in blocks of four (small_lu_fwd4, small_lu_back4): a
 * block's own triangle column by column, then the rows past it take each of the block's
 * columns as whole groups of four (small_col_update), where column by column the rows start
 * at k + 1, one past the groups. */
RC_LA_INLINE void small_lu_subst4(int m, const double *restrict LU, size_t ld,
                                  double *restrict x)
{
#pragma GCC unroll 4
    for (int kb = 0; kb < m; kb += 4)
        small_lu_fwd4(m, kb, LU, ld, x);
#pragma GCC unroll 4
    for (int kb = m - 4; kb >= 0; kb -= 4)
        small_lu_back4(kb, LU, ld, x);
}

/* small_lu_subst of one column b of order m <= RC_COLL_SMALL_LU in a local copy, which the
 * compiler keeps in registers where m is a literal (its indices are constants once the loops
 * are unrolled) instead of loading and storing b[i] for every product; by4 (a literal, set
 * only where m is a literal multiple of 4): by small_lu_subst4. */
RC_LA_INLINE void small_lu_subst_copy(int m, int by4, const double *restrict LU, size_t ld,
                                      double *restrict b)
{
    double x[RC_COLL_SMALL_LU];
    for (int i = 0; i < m; i++)
        x[i] = b[i];
    if (by4)
        small_lu_subst4(m, LU, ld, x);
    else
        small_lu_subst(m, LU, ld, x);
    for (int i = 0; i < m; i++)
        b[i] = x[i];
}

/* Solves A X = B for the nrhs columns of B (leading dimension ldb) with rc_la_lu's factors of
 * the order-m A: the interchanges, then small_lu_subst (the same results as rc_la_lu_solve up
 * to the sign of zeros), up to order RC_COLL_SMALL_LU in a local copy (small_lu_subst_copy).
 * Every function here is inlined (RC_LA_INLINE) so that m stays a literal in the clones of
 * rc_coll_small_lu_solve, and one right-hand side (the Newton steps' solves) has its own copy
 * without the loop over the columns: 278 instead of 386 instructions a solve of order 8. by4:
 * as small_lu_subst_copy's. */
RC_LA_INLINE void small_lu_solve_m(int m, int by4, int nrhs, const double *restrict LU, int lda,
                                   const int *restrict ipiv, double *restrict B, int ldb)
{
    size_t ld = (size_t)lda;
    for (int c = 0; c < nrhs; c++)
        rc_la_pivot_rows(m, ipiv, B + (size_t)ldb * c);
    if (m > RC_COLL_SMALL_LU)
        for (int c = 0; c < nrhs; c++)
            small_lu_subst(m, LU, ld, B + (size_t)ldb * c);
    else if (nrhs == 1)
        small_lu_subst_copy(m, by4, LU, ld, B);
    else
        for (int c = 0; c < nrhs; c++)
            small_lu_subst_copy(m, by4, LU, ld, B + (size_t)ldb * c);
}

/* The orders of the stage blocks at NCOL 4 with 2, 3 and 4 states (or rest states) as literals,
 * so that small_lu_solve_m has its loops unrolled. */
RC_LA_KERNEL void rc_coll_small_lu_solve(int m, int nrhs, const double *restrict LU, int lda,
                            const int *restrict ipiv, double *restrict B, int ldb)
{
    switch (m) {
    case 8:
        small_lu_solve_m(8, 1, nrhs, LU, lda, ipiv, B, ldb);
        break;
    case 12:
        small_lu_solve_m(12, 1, nrhs, LU, lda, ipiv, B, ldb);
        break;
    case 16:
        small_lu_solve_m(16, 1, nrhs, LU, lda, ipiv, B, ldb);
        break;
    default:
        small_lu_solve_m(m, 0, nrhs, LU, lda, ipiv, B, ldb);
        break;
    }
}

/* ---- the stage solves of four intervals side by side (issue 12) ----
 * One interval's substitution of order m is a chain of m dependent divisions and of products
 * each waiting for the last: few instructions, a long latency. The intervals are independent,
 * so four of them run in the four lanes of one vector (GCC's vector extension; AVX2 in the
 * RC_LA_KERNEL clone): the lane copy of their factors holds element (i, k) of the four
 * intervals side by side, Lp[4 (k m + i) + lane], so that one vector load takes the same
 * element of all four. Each lane takes small_lu_subst's operations in its order (x - l t and
 * x / u round in a lane as in the scalar code; -std=c11 contracts nothing into an FMA), so the
 * results are small_lu_subst's bit for bit. */
#if defined(__GNUC__)
typedef double lane_v4 __attribute__((vector_size(32))); /* a local: 32-byte aligned */
#endif

/* rc_coll_lane_pack for one m (a literal at the calls that unroll it): each element's four
 * lanes built and stored as one vector. */
RC_LA_INLINE void lane_pack_m(int m, const double *const *LU, int lda, double *restrict Lp)
{
    for (int k = 0; k < m; k++) {
        const double *c0 = LU[0] + (size_t)lda * k, *c1 = LU[1] + (size_t)lda * k;
        const double *c2 = LU[2] + (size_t)lda * k, *c3 = LU[3] + (size_t)lda * k;
        double *restrict o = Lp + (size_t)4 * m * k;
#pragma GCC unroll 16
        for (int i = 0; i < m; i++) {
#if defined(__GNUC__)
            *(small_v4 *)(o + 4 * i) = (lane_v4){c0[i], c1[i], c2[i], c3[i]};
#else
            o[4 * i] = c0[i];
            o[4 * i + 1] = c1[i];
            o[4 * i + 2] = c2[i];
            o[4 * i + 3] = c3[i];
#endif
        }
    }
}

RC_LA_KERNEL void rc_coll_lane_pack(int m, const double *const *LU, int lda, double *Lp)
{
    switch (m) {
    case 8:
        lane_pack_m(8, LU, lda, Lp);
        break;
    case 12:
        lane_pack_m(12, LU, lda, Lp);
        break;
    case 16:
        lane_pack_m(16, LU, lda, Lp);
        break;
    default:
        lane_pack_m(m, LU, lda, Lp);
        break;
    }
}

#if defined(__GNUC__)
/* small_lu_subst in the four lanes of x (m vectors) with the lane copy Lp of the factors. */
RC_LA_INLINE void lane_subst(int m, const double *restrict Lp, lane_v4 *restrict x)
{
#pragma GCC unroll 16
    for (int k = 0; k < m; k++) {
        const double *restrict l = Lp + (size_t)4 * m * k;
        lane_v4 tk = x[k];
#pragma GCC unroll 16
        for (int i = k + 1; i < m; i++)
            x[i] -= *(const small_v4 *)(l + 4 * i) * tk;
    }
#pragma GCC unroll 16
    for (int k = m - 1; k >= 0; k--) {
        const double *restrict u = Lp + (size_t)4 * m * k;
        x[k] /= *(const small_v4 *)(u + 4 * k);
        lane_v4 tk = x[k];
#pragma GCC unroll 16
        for (int i = 0; i < k; i++)
            x[i] -= *(const small_v4 *)(u + 4 * i) * tk;
    }
}
#endif

/* One column of rc_coll_lane_lu_solve, b[l] + off for every lane l (m a literal at the calls
 * that unroll it). GCC 12 warns that x[m - 1] "may be used uninitialized" where it unrolls the
 * loop over the columns at m = 16, although every x[i] read is written first in the same
 * column: the warning is off here alone. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
RC_LA_INLINE void lane_solve_col(int m, const double *restrict Lp, const int *const *ipiv,
                                 double *const *b, size_t off)
{
    double *bq[4];
    for (int l = 0; l < 4; l++) {
        bq[l] = b[l] + off;
        rc_la_pivot_rows(m, ipiv[l], bq[l]);
    }
#if defined(__GNUC__)
    lane_v4 x[RC_COLL_SMALL_LU];
    for (int i = 0; i < m; i++)
        x[i] = (lane_v4){bq[0][i], bq[1][i], bq[2][i], bq[3][i]};
    lane_subst(m, Lp, x);
    for (int i = 0; i < m; i++)
        for (int l = 0; l < 4; l++)
            bq[l][i] = x[i][l];
#else
    for (int l = 0; l < 4; l++) {
        double *x = bq[l];
        for (int k = 0; k < m; k++)
            for (int i = k + 1; i < m; i++)
                x[i] -= Lp[4 * ((size_t)k * m + i) + l] * x[k];
        for (int k = m - 1; k >= 0; k--) {
            x[k] /= Lp[4 * ((size_t)k * m + k) + l];
            for (int i = 0; i < k; i++)
                x[i] -= Lp[4 * ((size_t)k * m + i) + l] * x[k];
        }
    }
#endif
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/* rc_coll_lane_lu_solve for one m, column by column. */
RC_LA_INLINE void lane_solve_m(int m, int nrhs, const double *restrict Lp, const int *const *ipiv,
                               double *const *b, int ldb)
{
    for (int q = 0; q < nrhs; q++)
        lane_solve_col(m, Lp, ipiv, b, (size_t)ldb * q);
}

/* The orders 8, 12 and 16 as literals (NCOL 4 with 2, 3 and 4 states or rest states), and one
 * right-hand side (the Newton solves) as a literal with them. */
RC_LA_KERNEL void rc_coll_lane_lu_solve(int m, int nrhs, const double *restrict Lp,
                                        const int *const *ipiv, double *const *b, int ldb)
{
#define RC_LANE_M(mm)                                                                              \
    (nrhs == 1 ? lane_solve_col(mm, Lp, ipiv, b, 0) : lane_solve_m(mm, nrhs, Lp, ipiv, b, ldb))
    switch (m) {
    case 8:
        RC_LANE_M(8);
        break;
    case 12:
        RC_LANE_M(12);
        break;
    case 16:
        RC_LANE_M(16);
        break;
    default:
        lane_solve_m(m, nrhs, Lp, ipiv, b, ldb);
        break;
    }
#undef RC_LANE_M
}

/* rc_la_lu_solve('N', ...) through rc_coll_small_lu_solve where it gives the same results. */
static void stage_lu_solve(int m, int nrhs, const double *LU, int lda, const int *ipiv, double *B,
                           int ldb)
{
    if (m <= RC_COLL_SMALL_LU && (long)m * m * nrhs <= RC_COLL_SMALL_SOLVE)
        rc_coll_small_lu_solve(m, nrhs, LU, lda, ipiv, B, ldb);
    else
        rc_la_lu_solve('N', m, nrhs, LU, lda, ipiv, B, ldb);
}

/* Whether row i of the stage Jacobian at flat stage index st is exactly the unit row e_m. */
static int is_unit_row(const rc_coll *c, size_t st, int i, int m)
{
    int n = c->n;
    const double *J = c->Jst + st * n * n;
    for (int col = 0; col < n; col++)
        if (J[i + (size_t)n * col] != (col == m ? 1.0 : 0.0))
            return 0;
    return 1;
}

/* Below this order of the stage block the gathers and scatters around the reduced LU cost
 * more than they save (Duffing, NCOL 4, order 8: 2 % more instructions; the quarter car,
 * order 16, gains). */
#define RC_KIN_MIN_ORDER 12

/* Finds the kinematic rows of the stage Jacobians in c->Jst: row i equal to e_m (m != i) at
 * every stage, as in u_i' = u_m for a mechanical model's positions and velocities. Only rows
 * whose target is not itself kinematic, and no two rows with the same target, are kept: then
 * the kinematic block of the stage matrix is the identity. None are kept for stage blocks of
 * order below RC_KIN_MIN_ORDER. Sets kin, kin_of, rest, kl, rpos, nr. */
static void find_kinematic(rc_coll *c)
{
    int n = c->n, small = c->s * n < RC_KIN_MIN_ORDER;
    size_t nst = (size_t)c->ntst * c->s;
    const double *J0 = c->Jst;
    for (int i = 0; i < n; i++) {
        int m = -1;
        for (int col = 0; col < n && m > -2; col++)
            if (J0[i + (size_t)n * col] != 0)
                m = m == -1 && J0[i + (size_t)n * col] == 1 ? col : -2;
        if (m == i || m < 0 || small)
            m = -1;
        for (size_t st = 1; m >= 0 && st < nst; st++)
            if (!is_unit_row(c, st, i, m))
                m = -1;
        c->kin[i] = m;
    }
    for (int m = 0; m < n; m++)
        c->kin_of[m] = -1;
    for (int i = 0; i < n; i++) {
        int m = c->kin[i];
        if (m >= 0 && (c->kin[m] >= 0 || c->kin_of[m] >= 0))
            c->kin[i] = -1;
        else if (m >= 0)
            c->kin_of[m] = i;
    }
    int nk = 0;
    c->nr = 0;
    for (int i = 0; i < n; i++) {
        c->rpos[i] = c->kin[i] >= 0 ? -1 : c->nr;
        if (c->kin[i] < 0)
            c->rest[c->nr++] = i;
        else
            c->kl[nk++] = i;
    }
    for (int a = 0; a < nk; a++)
        c->tpos[a] = c->rpos[c->kin[c->kl[a]]];
}

/* stage_block without kinematic rows: block (k, l) of D (order s n) is delta_kl I - th a_kl J_k
 * for the s stage Jacobians J (n x n each), the same operations as the general loop (f1 =
 * -th a_kl times each entry, then 1 added on the diagonal). n is a literal at the calls for
 * 2 to 4 states, so that the loops over the block's entries are unrolled. */
RC_LA_INLINE void stage_block_full(int n, int s, double th, const double *restrict a,
                                   const double *restrict J, double *restrict D)
{
    size_t ld = (size_t)s * n;
    for (int k = 0; k < s; k++) {
        const double *Jk = J + (size_t)k * n * n;
        for (int l = 0; l < s; l++) {
            double f1 = -th * a[k * s + l];
            for (int m = 0; m < n; m++) {
                double *col = D + ld * ((size_t)l * n + m) + (size_t)k * n;
                for (int r = 0; r < n; r++)
                    col[r] = f1 * Jk[r + (size_t)n * m];
                if (l == k)
                    col[m] += 1.0;
            }
        }
    }
}

/* The stage block of interval j into D (leading dimension s nr): block (k, l) is
 *     delta_kl I - T h a_kl J_k                            (no kinematic rows, nr = n),
 * and with the kinematic unknowns dK_{k,i} = b_{k,i} + T h sum_l a_kl dK_{l,m(i)} substituted
 * into the other rows (the Schur complement of the identity block), on the rest states R
 *     delta_kl I - T h a_kl J_k[R, R] - (T h)^2 (A^2)_kl J_k[R, kin_of(R)].
 * Its determinant equals the full block's. With kinematic rows, also the s blocks J_k[R, K]
 * (nr x (n - nr), column-major) of the reduced solves (stage_solve) after D's s nr x s nr
 * entries. work: 2 nr^2 doubles (J_k's rows R gathered once per stage instead of once per
 * block). */
RC_LA_INLINE void stage_block_reduced(int nr, int nk, int s, const rc_coll *c, int j, double *D,
                                      double *work)
{
    int n = nr + nk, ld = s * nr;
    double th = c->Tfac * (c->mesh[j + 1] - c->mesh[j]);
    double *JRK = D + (size_t)ld * ld;
    const int *rest = c->rest;
    for (int k = 0; k < s; k++) {
        const double *Jk = c->Jst + ((size_t)j * s + k) * n * n;
        /* JRR = J_k[R, R] and JRQ = J_k[R, kin_of(R)] (nr x nr; J_k itself when nr = n) */
        const double *JRR = Jk, *JRQ = work + (size_t)nr * nr;
        if (nr < n) {
            double *G = work;
            for (int mm = 0; mm < nr; mm++) {
                const double *Jc = Jk + (size_t)n * rest[mm];
                int ik = c->kin_of[rest[mm]];
                for (int rr = 0; rr < nr; rr++)
                    G[rr + (size_t)nr * mm] = Jc[rest[rr]];
                for (int rr = 0; ik >= 0 && rr < nr; rr++)
                    work[(size_t)nr * nr + rr + (size_t)nr * mm] = Jk[rest[rr] + (size_t)n * ik];
            }
            for (int a = 0; a < nk; a++)
                for (int rr = 0; rr < nr; rr++)
                    JRK[((size_t)k * nk + a) * nr + rr] = Jk[rest[rr] + (size_t)n * c->kl[a]];
            JRR = G;
        }
        for (int l = 0; l < s; l++) {
            double f1 = -th * c->g.a[k * s + l], f2 = -th * th * c->a2[k * s + l];
            for (int mm = 0; mm < nr; mm++) {
                double *restrict col = D + (size_t)ld * (l * nr + mm) + (size_t)k * nr;
                const double *restrict jr = JRR + (size_t)nr * mm, *restrict jq = JRQ + (size_t)nr * mm;
                if (c->kin_of[rest[mm]] < 0) {
                    for (int rr = 0; rr < nr; rr++)
                        col[rr] = f1 * jr[rr];
                } else {
                    for (int rr = 0; rr < nr; rr++)
                        col[rr] = f1 * jr[rr] + f2 * jq[rr];
                }
                if (l == k)
                    col[mm] += 1.0;
            }
        }
    }
}

/* stage_block_reduced, or stage_block_full without kinematic rows, with the state counts as
 * literals for the usual sizes (2 to 4 states; 2 + 2, 4 + 4 and 7 + 7 rest and kinematic
 * states: the quarter, half and full bus) and NCOL 4 a literal with them, unless c->literal
 * is 0. */
static void stage_block(const rc_coll *c, int j, double *D, double *work)
{
    int n = c->n, s = c->s, nr = c->nr, nk = n - nr, lit = c->literal;
    double th = c->Tfac * (c->mesh[j + 1] - c->mesh[j]);
    const double *J = c->Jst + (size_t)j * s * n * n;
    /* the literal state counts with NCOL 4 a literal too */
#define RC_BLOCK_FULL(nn)                                                                          \
    (s == 4 ? stage_block_full(nn, 4, th, c->g.a, J, D) : stage_block_full(nn, s, th, c->g.a, J, D))
#define RC_BLOCK_RED(a, b)                                                                         \
    (s == 4 ? stage_block_reduced(a, b, 4, c, j, D, work)                                         \
            : stage_block_reduced(a, b, s, c, j, D, work))
    if (lit && nr == n && n == 2)
        RC_BLOCK_FULL(2);
    else if (lit && nr == n && n == 3)
        RC_BLOCK_FULL(3);
    else if (lit && nr == n && n == 4)
        RC_BLOCK_FULL(4);
    else if (nr == n)
        stage_block_full(n, s, th, c->g.a, J, D);
    else if (lit && nr == 2 && nk == 2)
        RC_BLOCK_RED(2, 2);
    else if (lit && nr == 4 && nk == 4)
        RC_BLOCK_RED(4, 4);
    else if (lit && nr == 7 && nk == 7)
        RC_BLOCK_RED(7, 7);
    else
        stage_block_reduced(nr, nk, s, c, j, D, work);
#undef RC_BLOCK_FULL
#undef RC_BLOCK_RED
}

/* out[k nk + a] = th sum_l a_kl in[l nk + a] (k, l < s, a < nk): the collocation matrix a
 * (stride s) applied to the stage values of nk states, each sum in ascending l from 0, then
 * scaled by th. s is a literal at the call (NCOL_DISPATCH). */
static inline void stage_combine_s(int s, const double *restrict a, int nk, double th,
                                   const double *restrict in, double *restrict out)
{
    for (int k = 0; k < s; k++) {
        const double *ak = a + k * s;
        double *restrict o = out + (size_t)k * nk;
        for (int m = 0; m < nk; m++) {
            double acc = 0;
            for (int l = 0; l < s; l++)
                acc += ak[l] * in[(size_t)l * nk + m];
            o[m] = acc * th;
        }
    }
}

void rc_coll_stage_combine(int s, const double *a, int nk, double th, const double *in, double *out)
{
    NCOL_DISPATCH(s, stage_combine_s, a, nk, th, in, out);
}

/* rc_coll_stage_combine inlined where s is the literal 4 (the callers' NCOL 4 instantiations),
 * dispatched on s otherwise. */
static inline void stage_combine(int s, const double *a, int nk, double th, const double *in,
                                 double *out)
{
    if (s == 4)
        stage_combine_s(4, a, nk, th, in, out);
    else
        rc_coll_stage_combine(s, a, nk, th, in, out);
}

/* The first half of stage_solve_reduced: into work[0 .. s nr nrhs) the rest rows' right-hand
 * sides b_R - D_RK b_K (D_RK = -T h a_kl J_k[R, K]) of the nrhs columns of B (leading
 * dimension sn); work as stage_solve_reduced's. The kinematic stage values of all columns are
 * gathered into one array, so that the collocation sums over them (rc_coll_stage_combine) run
 * over nrhs (n - nr) values at a time. */
RC_LA_INLINE void reduced_rhs(int nr, int nk, int s, int nrhs, const rc_coll *c, int j,
                               const double *B, double *work)
{
    int n = nr + nk, sn = s * n, ld = s * nr;
    const double *JRK = c->D + (size_t)j * sn * sn + (size_t)ld * ld;
    double th = c->Tfac * (c->mesh[j + 1] - c->mesh[j]);
    int mk = nk * nrhs;
    const int *rest = c->rest, *kl = c->kl;
    double *g = work + (size_t)ld * nrhs, *v = g + (size_t)s * mk;
    for (int q = 0; q < nrhs; q++)
        for (int l = 0; l < s; l++)
            for (int a = 0; a < nk; a++)
                g[(size_t)l * mk + (size_t)q * nk + a] = B[(size_t)sn * q + (size_t)l * n + kl[a]];
    stage_combine(s, c->g.a, mk, th, g, v);
    for (int q = 0; q < nrhs; q++) {
        const double *b = B + (size_t)sn * q;
        double *w = work + (size_t)ld * q;
        for (int k = 0; k < s; k++) {
            double *restrict wk = w + (size_t)k * nr;
            const double *vk = v + (size_t)k * mk + (size_t)q * nk;
            for (int rr = 0; rr < nr; rr++)
                wk[rr] = b[(size_t)k * n + rest[rr]];
            for (int a = 0; a < nk; a++) {
                const double *restrict Jc = JRK + ((size_t)k * nk + a) * nr;
                double va = vk[a];
                if (va != 0)
                    for (int rr = 0; rr < nr; rr++)
                        wk[rr] += Jc[rr] * va;
            }
        }
    }
}

/* The second half of stage_solve_reduced, after the LU solve of work's s nr nrhs rest values:
 * the rest unknowns into B, then the kinematic ones from them. */
RC_LA_INLINE void reduced_back(int nr, int nk, int s, int nrhs, const rc_coll *c, int j,
                                double *B, double *work)
{
    int n = nr + nk, sn = s * n, ld = s * nr;
    double th = c->Tfac * (c->mesh[j + 1] - c->mesh[j]);
    int mk = nk * nrhs;
    const int *rest = c->rest, *kl = c->kl;
    double *g = work + (size_t)ld * nrhs, *v = g + (size_t)s * mk;
    for (int q = 0; q < nrhs; q++)
        for (int l = 0; l < s; l++)
            for (int a = 0; a < nk; a++)
                g[(size_t)l * mk + (size_t)q * nk + a] =
                    work[(size_t)ld * q + (size_t)l * nr + c->tpos[a]];
    stage_combine(s, c->g.a, mk, th, g, v);
    for (int q = 0; q < nrhs; q++) {
        double *b = B + (size_t)sn * q;
        const double *w = work + (size_t)ld * q;
        for (int k = 0; k < s; k++) {
            const double *vk = v + (size_t)k * mk + (size_t)q * nk;
            for (int a = 0; a < nk; a++)
                b[(size_t)k * n + kl[a]] += vk[a];
            for (int rr = 0; rr < nr; rr++)
                b[(size_t)k * n + rest[rr]] = w[(size_t)k * nr + rr];
        }
    }
}

/* Solves D_j X = B in place for the nrhs columns of B (leading dimension sn) with interval
 * j's factorization from stage_block and rc_la_lu. work: (s nr + 2 s (n - nr)) nrhs doubles
 * (used only when kinematic rows were eliminated). */
RC_LA_INLINE void stage_solve_reduced(int nr, int nk, int s, int nrhs, const rc_coll *c, int j,
                                      double *B, double *work)
{
    int sn = s * (nr + nk), ld = s * nr;
    reduced_rhs(nr, nk, s, nrhs, c, j, B, work);
    stage_lu_solve(ld, nrhs, c->D + (size_t)j * sn * sn, ld, c->piv + (size_t)j * sn, work, ld);
    reduced_back(nr, nk, s, nrhs, c, j, B, work);
}

/* F (stage_solve_reduced or reduced_solve4) for NCOL 4 and nr + nk states, with one
 * right-hand side (the Newton solves) and n + 1 (a condensation with one free parameter: the
 * blocks W of factor_interval) as literals too, so that the collocation sums over the
 * kinematic values of all columns have a literal length. */
#define STAGE_SOLVE_LIT(F, nr, nk, nrhs, ...)                                                      \
    do {                                                                                           \
        if ((nrhs) == 1)                                                                           \
            F(nr, nk, 4, 1, __VA_ARGS__);                                                          \
        else if ((nrhs) == (nr) + (nk) + 1)                                                        \
            F(nr, nk, 4, (nr) + (nk) + 1, __VA_ARGS__);                                            \
        else                                                                                       \
            F(nr, nk, 4, nrhs, __VA_ARGS__);                                                       \
    } while (0)

/* stage_solve_reduced with the rest and kinematic state counts as literals for the usual
 * mechanical models (2 + 2: the quarter car; 4 + 4: the half car; 7 + 7: the full bus) at
 * NCOL 4, so that its gathers, scatters and collocation sums are unrolled, unless c->literal is
 * 0; without kinematic rows the LU solve alone. */
static void stage_solve(const rc_coll *c, int j, int nrhs, double *B, double *work)
{
    int n = c->n, s = c->s, sn = s * n, nr = c->nr, nk = n - nr, lit = c->literal && s == 4;
    if (nr == n)
        stage_lu_solve(sn, nrhs, c->D + (size_t)j * sn * sn, sn, c->piv + (size_t)j * sn, B, sn);
    else if (lit && nr == 2 && nk == 2)
        STAGE_SOLVE_LIT(stage_solve_reduced, 2, 2, nrhs, c, j, B, work);
    else if (lit && nr == 4 && nk == 4)
        STAGE_SOLVE_LIT(stage_solve_reduced, 4, 4, nrhs, c, j, B, work);
    else if (lit && nr == 7 && nk == 7)
        STAGE_SOLVE_LIT(stage_solve_reduced, 7, 7, nrhs, c, j, B, work);
    else
        stage_solve_reduced(nr, nk, s, nrhs, c, j, B, work);
}

/* The lane copy of group j0 / 4 (j0 a multiple of 4). */
static const double *lane_group(const rc_coll *c, int j0)
{
    int ns = c->s * c->nr;
    return c->Dl + (size_t)j0 * ns * ns;
}

/* stage_solve_reduced of intervals j0 .. j0 + 3 for nrhs columns each (interval j0 + l's at
 * B + bstride l, leading dimension sn), their LU solves in lanes (rc_coll_lane_lu_solve; the
 * same values as four stage_solve_reduced). work: 4 (s nr + 2 s (n - nr)) nrhs doubles. */
RC_LA_INLINE void reduced_solve4(int nr, int nk, int s, int nrhs, const rc_coll *c, int j0,
                                  double *B, size_t bstride, double *work)
{
    int sn = s * (nr + nk), ld = s * nr;
    size_t wl = ((size_t)ld + 2 * (size_t)s * nk) * nrhs;
    double *b[4];
    const int *ip[4];
    for (int l = 0; l < 4; l++) {
        b[l] = work + wl * l;
        ip[l] = c->piv + (size_t)(j0 + l) * sn;
        reduced_rhs(nr, nk, s, nrhs, c, j0 + l, B + bstride * l, b[l]);
    }
    rc_coll_lane_lu_solve(ld, nrhs, lane_group(c, j0), ip, b, ld);
    for (int l = 0; l < 4; l++)
        reduced_back(nr, nk, s, nrhs, c, j0 + l, B + bstride * l, b[l]);
}

/* stage_solve(c, j, nrhs, B_j, ...) for j = j0 .. j0 + 3 (j0 a multiple of 4, c->lanes), with
 * interval j0 + l's columns at B + bstride l, in lanes: the same values bit for bit. The rest
 * and kinematic state counts as literals as in stage_solve. work: 8 s n nrhs doubles. */
static void stage_solve4(const rc_coll *c, int j0, int nrhs, double *B, size_t bstride,
                         double *work)
{
    int n = c->n, s = c->s, sn = s * n, nr = c->nr, nk = n - nr, lit = c->literal && s == 4;
    if (nr == n) {
        double *b[4];
        const int *ip[4];
        for (int l = 0; l < 4; l++) {
            b[l] = B + bstride * l;
            ip[l] = c->piv + (size_t)(j0 + l) * sn;
        }
        rc_coll_lane_lu_solve(sn, nrhs, lane_group(c, j0), ip, b, sn);
    } else if (lit && nr == 2 && nk == 2) {
        STAGE_SOLVE_LIT(reduced_solve4, 2, 2, nrhs, c, j0, B, bstride, work);
    } else if (lit && nr == 4 && nk == 4) {
        STAGE_SOLVE_LIT(reduced_solve4, 4, 4, nrhs, c, j0, B, bstride, work);
    } else {
        reduced_solve4(nr, nk, s, nrhs, c, j0, B, bstride, work);
    }
}

/* Interval j's rows of the reduced cyclic system from its condensed block W = D_j^-1 [E g]
 * (sn x (n + nq), already solved): the transfer matrix Phi_j, the cyclic blocks A_j = -Phi_j,
 * B_j = I and the parameter columns P_j, then the border rows' pieces z, Cb_j and Dq's part.
 * n = c->n and s = c->s, literals at the call (NS_DISPATCH). Writes only interval j's blocks. */
static inline void relation_ns(int n, int s, rc_coll *c, int j)
{
    int nq = c->nq, sn = s * n;
    double h = c->mesh[j + 1] - c->mesh[j];
    const double *W = c->W + (size_t)j * sn * (n + nq);
    /* transfer matrix and parameter columns of the relation */
    double *Phi = c->Phi + (size_t)j * n * n;
    double *A = c->cy->A + (size_t)j * n * n, *B = c->cy->B + (size_t)j * n * n;
    double *P = c->cy->P + (size_t)j * n * nq;
    for (int m = 0; m < n + nq; m++) {
        for (int i = 0; i < n; i++) {
            double acc = 0;
            for (int k = 0; k < s; k++)
                acc += c->g.b[k] * W[(size_t)sn * m + (size_t)k * n + i];
            acc *= h;
            if (m < n) {
                Phi[i + (size_t)n * m] = (i == m ? 1.0 : 0.0) - acc;
                A[i + (size_t)n * m] = -Phi[i + (size_t)n * m];
                B[i + (size_t)n * m] = (i == m) ? 1.0 : 0.0;
            } else {
                P[i + (size_t)n * (m - n)] = acc;
            }
        }
    }
    /* border rows: z_i = h (A^T (x) I) wY_i; Cb_j = sum_k wY_ik - z_i^T W_E; Dq -= z_i^T W_g
     * (the Dq part is summed over the intervals afterwards) */
    size_t nst = (size_t)c->ntst * sn;
    double *Z = c->Z + (size_t)j * sn * nq;
    double *Cb = c->cy->Cb + (size_t)j * nq * n;
    double *dq = c->dqpart + (size_t)j * nq * nq;
    for (int ib = 0; ib < nq; ib++) {
        const double *wY = c->bwY + (size_t)ib * nst + (size_t)j * sn;
        double *z = Z + (size_t)ib * sn;
        for (int l = 0; l < s; l++)
            for (int i = 0; i < n; i++) {
                double acc = 0;
                for (int k = 0; k < s; k++)
                    acc += c->g.a[k * s + l] * wY[(size_t)k * n + i];
                z[(size_t)l * n + i] = h * acc;
            }
        for (int m = 0; m < n; m++) {
            double acc = 0;
            for (int k = 0; k < s; k++)
                acc += wY[(size_t)k * n + m];
            const double *Wc = W + (size_t)sn * m;
            for (int r = 0; r < sn; r++)
                acc -= z[r] * Wc[r];
            Cb[ib + (size_t)nq * m] = acc;
        }
        for (int p = 0; p < nq; p++) {
            const double *Wc = W + (size_t)sn * (n + p);
            double acc = 0;
            for (int r = 0; r < sn; r++)
                acc += z[r] * Wc[r];
            dq[ib + (size_t)nq * p] = acc;
        }
    }
}

/* Interval j's stage block and its LU (with the determinant's sign and log): 0, 1 when the
 * block is singular, -1 on a LAPACK argument error. Writes only interval j's blocks and the
 * calling thread's scratch. */
static int factor_lu(rc_coll *c, int j)
{
    int n = c->n, s = c->s, sn = s * n, ns = s * c->nr;
    double *D = c->D + (size_t)j * sn * sn;
    int *piv = c->piv + (size_t)j * sn;
    stage_block(c, j, D, c->tscr + (size_t)thread_num() * c->tscr_len);
    int info = rc_la_lu(ns, ns, D, ns, piv);
    if (info < 0)
        return -1;
    if (info > 0)
        return 1;
    c->sgn[j] = rc_la_lu_det_sign(ns, D, ns, piv, &c->lgd[j]);
    return 0;
}

/* The dense part of interval j's condensation: independent of the other intervals (it writes
 * only interval j's blocks and the calling thread's scratch), so intervals run in parallel.
 * Returns 0, 1 when the stage block is singular, -1 on a LAPACK argument error. */
static int factor_interval(rc_coll *c, int j)
{
    int n = c->n, s = c->s, nq = c->nq, sn = s * n;
    int r = factor_lu(c, j);
    if (r)
        return r;
    stage_solve(c, j, n + nq, c->W + (size_t)j * sn * (n + nq),
                c->tscr + (size_t)thread_num() * c->tscr_len);
    NS_DISPATCH(n, s, relation_ns, c, j);
    return 0;
}

/* A failure r of interval j recorded in *bad and *badj (shared by the threads): the first
 * failure found, replaced by a LAPACK argument error (-1) found later. */
static void factor_fail(int r, int j, int *bad, int *badj)
{
#pragma omp critical
    {
        if (!*bad || r < 0) {
            *bad = r;
            *badj = j;
        }
    }
}

/* factor_interval for the intervals 4 g .. 4 g + 3 (those below N), failures recorded by
 * factor_fail: a whole group with lanes has its four LU first and their lane copy, then the
 * condensed blocks W_j = D_j^-1 [E g] of all four side by side (stage_solve4), then each
 * relation; one interval after the other otherwise. The same values either way. */
static void factor_group(rc_coll *c, int g, int *bad, int *badj)
{
    int j0 = 4 * g, j1 = j0 + 4 < c->ntst ? j0 + 4 : c->ntst, r, failed = 0;
    if (j1 - j0 < 4 || !c->lanes) {
        for (int j = j0; j < j1; j++)
            if ((r = factor_interval(c, j)))
                factor_fail(r, j, bad, badj);
        return;
    }
    for (int j = j0; j < j1; j++)
        if ((r = factor_lu(c, j))) {
            factor_fail(r, j, bad, badj);
            failed = 1;
        }
    if (failed)
        return;
    int n = c->n, s = c->s, nq = c->nq, sn = s * n, ns = s * c->nr;
    const double *LU[4];
    for (int l = 0; l < 4; l++)
        LU[l] = c->D + (size_t)(j0 + l) * sn * sn;
    rc_coll_lane_pack(ns, LU, ns, c->Dl + (size_t)j0 * ns * ns);
    size_t wsz = (size_t)s * n * (n + nq);
    stage_solve4(c, j0, n + nq, c->W + (size_t)j0 * wsz, wsz,
                 c->tscr + (size_t)thread_num() * c->tscr_len);
    for (int j = j0; j < j1; j++)
        NS_DISPATCH(n, s, relation_ns, c, j);
}

int rc_coll_eval(rc_coll *c, const double *X, int want_jac)
{
    rc_error_clear(&c->err);
    if (!rc_all_finite(X, (size_t)rc_coll_size(c))) {
        RC_ERR(&c->err, RC_ERR_NAN, "the solution vector is not finite");
        return 1;
    }
    load_pars(c, X);
    if (!is_orbit(c))
        return eval_equilibrium(c, X, want_jac);
    if (want_jac)
        c->have_factor = 0;
    int st = period_of(c, X, want_jac);
    if (st)
        return st;
    int want_ft = 0;
    if (c->kind == RC_PROBLEM_FORCED)
        for (int k = 0; k < c->nfree; k++)
            if (c->Tp[k] != 0)
                want_ft = 1;
    c->combined = c->kind == RC_PROBLEM_FORCED && c->nfree > 0 &&
                  !(rc_system_derivs(c->sys) & RC_DERIV_DFDP);
    c->fused = c->combined && rc_system_has_dpar(c->sys, c->ifree[0]);
    rc_coll_stage_values(c, X, c->Y);
    if (want_jac && c->combined && (st = combined_dp(c)))
        return st;
    int nq = c->nq;
    if (want_jac) {
        c->sign_D = 1;
        c->logdet_D = 0;
        c->trace_int = 0;
        for (int i = 0; i < nq; i++)
            for (int k = 0; k < nq; k++)
                c->cy->Dq[i + (size_t)nq * k] = c->bwq[i + (size_t)nq * k];
    }
    for (int j = 0; j < c->ntst; j++)
        if ((st = eval_interval(c, X, j, want_jac, want_ft)))
            return st;
    if (want_jac) {
        c->Tfac = c->T;
        find_kinematic(c);
        /* lanes where the stage order s nr fits the lane copy, unless the tests ask for the
         * generic loops (c->literal = 0: then one interval after the other) */
        c->lanes = c->Dl && c->literal && c->s * c->nr <= c->lane_max;
        int N = c->ntst, ng = (N + 3) / 4, bad = 0, badj = 0;
        /* a parallel region only where threads pay: entering one with if(false) costs a few
         * thousand instructions a call, as much as a small interval's factorization */
        if (factor_work(c) > RC_PAR_FACTOR) {
#pragma omp parallel for schedule(static) num_threads(c->nthr)
            for (int g = 0; g < ng; g++)
                factor_group(c, g, &bad, &badj);
        } else {
            for (int g = 0; g < ng; g++)
                factor_group(c, g, &bad, &badj);
        }
        if (bad < 0)
            return RC_ERR(&c->err, RC_ERR_LAPACK, "LU of a collocation block failed");
        if (bad > 0) {
            RC_ERR(&c->err, RC_ERR_SINGULAR,
                   "a collocation block is singular (interval %d); the step h*T*|df/du| may be "
                   "too large: increase NTST",
                   badj + 1);
            return 1;
        }
        int nq2 = nq * nq;
        for (int j = 0; j < N; j++) {
            c->sign_D *= c->sgn[j];
            c->logdet_D += c->lgd[j];
            for (int k = 0; k < nq2; k++)
                c->cy->Dq[k] -= c->dqpart[(size_t)j * nq2 + k];
        }
    }
    border_residuals(c, X);
    size_t nst = (size_t)rc_coll_nstage(c);
    c->resnorm = fmax(fmax(rc_max_abs(c->G, nst), rc_max_abs(c->C, (size_t)c->ntst * c->n)),
                      rc_max_abs(c->bres, (size_t)nq));
    if (!isfinite(c->resnorm)) {
        RC_ERR(&c->err, RC_ERR_NAN, "the residual is not finite");
        return 1;
    }
    if (!want_jac)
        return 0;
    st = rc_cyclic_factor(c->cy, c->closure);
    if (st < 0)
        return RC_ERR(&c->err, RC_ERR_LAPACK, "the reduced cyclic system could not be factored");
    if (st > 0) {
        RC_ERR(&c->err, RC_ERR_SINGULAR, "the Jacobian of the orbit problem is singular");
        return 1;
    }
    c->have_factor = 1;
    return 0;
}

int rc_coll_det_sign(const rc_coll *c)
{
    if (!c->have_factor)
        return 0;
    return is_orbit(c) ? c->sign_D * rc_cyclic_det(c->cy, NULL) : c->sign_D;
}

double rc_coll_det_log(const rc_coll *c)
{
    if (!c->have_factor)
        return -INFINITY;
    double lc = 0;
    return is_orbit(c) ? (rc_cyclic_det(c->cy, &lc), c->logdet_D + lc) : c->logdet_D;
}

/* Up to this sn * max(n, nq) the stage unknowns' back substitution is rc_coll_stage_back, in one
 * pass over W's n + nq columns; above it, rc_la_gemv (OpenBLAS from its m n > 1024 on). */
#define RC_COLL_SMALL_BACK 1024

/* dK = -WG - W [x; q] for one interval (W sn x (n + nq), x n, q nq): each entry takes the
 * columns in ascending order as dK += W_m (-x_m), the operations of rc_la_gemv's own loops
 * with alpha = -1, beta = 1 (the same rounding), without two calls per interval. */
static inline void stage_back_sn(int sn, int n, int nq, const double *restrict W,
                                 const double *restrict x, const double *restrict q,
                                 const double *restrict WG, double *restrict dK)
{
    for (int r = 0; r < sn; r++)
        dK[r] = -WG[r];
    for (int m = 0; m < n + nq; m++) {
        double xm = -(m < n ? x[m] : q[m - n]);
        const double *restrict w = W + (size_t)sn * m;
        for (int r = 0; r < sn; r++)
            dK[r] += w[r] * xm;
    }
}

/* stage_back_sn with the stage count sn a literal for NCOL 4 and 2 to 4 states. */
void rc_coll_stage_back(int sn, int n, int nq, const double *restrict W, const double *restrict x,
                        const double *restrict q, const double *restrict WG, double *restrict dK)
{
    switch (sn) {
    case 8:
        stage_back_sn(8, n, nq, W, x, q, WG, dK);
        break;
    case 12:
        stage_back_sn(12, n, nq, W, x, q, WG, dK);
        break;
    case 16:
        stage_back_sn(16, n, nq, W, x, q, WG, dK);
        break;
    default:
        stage_back_sn(sn, n, nq, W, x, q, WG, dK);
        break;
    }
}

/* The reduced cyclic system's r_j = -C_j - h sum_k b_k WG_jk (C_j zero without C) and the
 * border rows' parts z_i^T WG_j from interval j's WG_j = D_j^-1 G_j. n = c->n and s = c->s,
 * literals at the call (NS_DISPATCH). */
static inline void rhs_parts_ns(int n, int s, rc_coll *c, const double *C, int j)
{
    int sn = s * n, nq = c->nq;
    double h = c->mesh[j + 1] - c->mesh[j];
    const double *WG = c->WG + (size_t)j * sn;
    double *rj = c->r + (size_t)j * n;
    for (int i = 0; i < n; i++) {
        double acc = 0;
        for (int k = 0; k < s; k++)
            acc += c->g.b[k] * WG[(size_t)k * n + i];
        rj[i] = -(C ? C[(size_t)j * n + i] : 0) - h * acc;
    }
    const double *Z = c->Z + (size_t)j * sn * nq;
    for (int ib = 0; ib < nq; ib++) {
        double acc = 0;
        for (int r = 0; r < sn; r++)
            acc += Z[(size_t)ib * sn + r] * WG[r];
        c->rhopart[(size_t)j * nq + ib] = acc;
    }
}

/* Interval j's part of a solve's right-hand side: WG_j = D_j^-1 G_j (zero without G), then
 * rhs_parts_ns. */
static void rhs_interval(rc_coll *c, const double *G, const double *C, int j)
{
    int sn = c->s * c->n;
    double *WG = c->WG + (size_t)j * sn;
    if (G) {
        memcpy(WG, G + (size_t)j * sn, sizeof(double) * (size_t)sn);
        stage_solve(c, j, 1, WG, c->tscr + (size_t)thread_num() * c->tscr_len);
    } else {
        memset(WG, 0, sizeof(double) * (size_t)sn);
    }
    NS_DISPATCH(c->n, c->s, rhs_parts_ns, c, C, j);
}

/* rhs_interval for the intervals 4 g .. 4 g + 3 (those below N): a whole group's stage solves
 * side by side in lanes where the lane copy holds its factors (stage_solve4), one by one
 * otherwise; the same values either way. */
static void rhs_group(rc_coll *c, const double *G, const double *C, int g)
{
    int j0 = 4 * g, j1 = j0 + 4 < c->ntst ? j0 + 4 : c->ntst, sn = c->s * c->n;
    if (!G || j1 - j0 < 4 || !c->lanes) {
        for (int j = j0; j < j1; j++)
            rhs_interval(c, G, C, j);
        return;
    }
    memcpy(c->WG + (size_t)j0 * sn, G + (size_t)j0 * sn, sizeof(double) * 4 * (size_t)sn);
    stage_solve4(c, j0, 1, c->WG + (size_t)j0 * sn, (size_t)sn,
                 c->tscr + (size_t)thread_num() * c->tscr_len);
    for (int j = j0; j < j1; j++)
        NS_DISPATCH(c->n, c->s, rhs_parts_ns, c, C, j);
}

/* Interval j's unknowns of a solve from the reduced system's mesh values c->xs and border
 * unknowns c->qs: dU_j = x_j, dK_j = -WG_j - W_j [x_j; q]. n = c->n and s = c->s, literals at
 * the call (NS_DISPATCH). */
static inline void back_interval_ns(int n, int s, rc_coll *c, double *dX, int j)
{
    int sn = s * n, nq = c->nq;
    memcpy(Uof(c, dX, j), c->xs + (size_t)j * n, sizeof(double) * (size_t)n);
    const double *W = c->W + (size_t)j * sn * (n + nq), *WG = c->WG + (size_t)j * sn;
    double *dK = Kof(c, dX, j);
    if ((long)sn * (n > nq ? n : nq) <= RC_COLL_SMALL_BACK) {
        stage_back_sn(sn, n, nq, W, c->xs + (size_t)j * n, c->qs, WG, dK);
        return;
    }
    for (int r = 0; r < sn; r++)
        dK[r] = -WG[r];
    rc_la_gemv('N', sn, n, -1.0, W, sn, c->xs + (size_t)j * n, 1.0, dK);
    if (nq > 0)
        rc_la_gemv('N', sn, nq, -1.0, W + (size_t)sn * n, sn, c->qs, 1.0, dK);
}

/* back_interval_ns with the sizes dispatched. */
static void back_interval(rc_coll *c, double *dX, int j)
{
    NS_DISPATCH(c->n, c->s, back_interval_ns, c, dX, j);
}

/* J dX = -(G, C, bres) with the stored factorization and the given residual pieces. */
static int solve_with(rc_coll *c, const double *G, const double *C, const double *bres,
                      double *dX)
{
    if (!c->have_factor)
        return RC_ERR(&c->err, RC_ERR_STATE, "no factorization to solve with");
    int n = c->n, nq = c->nq;
    if (!is_orbit(c)) {
        int nf = n + nq;
        for (int i = 0; i < n; i++)
            dX[i] = G ? -G[i] : 0;
        for (int i = 0; i < nq; i++)
            dX[n + i] = -bres[i];
        if (rc_la_lu_solve('N', nf, 1, c->Jfull, nf, c->jpiv, dX, nf))
            return RC_ERR(&c->err, RC_ERR_LAPACK, "equilibrium solve failed");
        return 0;
    }
    int s = c->s, N = c->ntst, ns = s * c->nr;
    /* threads for the larger models only; no parallel region otherwise (as in rc_coll_eval) */
    int par = (long)ns * ns * N > 200000L;
    int ng = (N + 3) / 4; /* groups of four intervals (rhs_group) */
    if (par) {
#pragma omp parallel for schedule(static) num_threads(c->nthr)
        for (int g = 0; g < ng; g++)
            rhs_group(c, G, C, g);
    } else {
        for (int g = 0; g < ng; g++)
            rhs_group(c, G, C, g);
    }
    for (int i = 0; i < nq; i++) {
        double acc = -bres[i];
        for (int j = 0; j < N; j++)
            acc += c->rhopart[(size_t)j * nq + i];
        c->rho[i] = acc;
    }
    if (rc_cyclic_solve(c->cy, c->r, c->rho, c->xs, c->qs))
        return RC_ERR(&c->err, RC_ERR_LAPACK, "the reduced cyclic solve failed");
    double *dq = qof(c, dX);
    for (int k = 0; k < nq; k++)
        dq[k] = c->qs[k];
    if (par) {
#pragma omp parallel for schedule(static)
        for (int j = 0; j < N; j++)
            back_interval(c, dX, j);
    } else {
        for (int j = 0; j < N; j++)
            back_interval(c, dX, j);
    }
    return 0;
}

int rc_coll_solve(rc_coll *c, double *dX)
{
    return solve_with(c, is_orbit(c) ? c->G : c->Fv, is_orbit(c) ? c->C : NULL, c->bres, dX);
}

int rc_coll_solve_border(rc_coll *c, const double *brhs, double *dX)
{
    double *neg = c->bres; /* reuse as scratch: the residual is re-evaluated before use */
    double saved[64];
    int nq = c->nq;
    if (nq > 64)
        return RC_ERR(&c->err, RC_ERR_ARG, "too many border rows");
    for (int i = 0; i < nq; i++) {
        saved[i] = neg[i];
        neg[i] = -brhs[i];
    }
    int st = solve_with(c, NULL, NULL, neg, dX);
    for (int i = 0; i < nq; i++)
        neg[i] = saved[i];
    return st;
}

/* a fixed pseudo-random sequence in [-1, 1) (a 64-bit LCG): reproducible runs */
static double lcg_next(unsigned long long *x)
{
    *x = *x * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*x >> 11) / 4503599627370496.0 - 1.0;
}

int rc_coll_solve_random(rc_coll *c, double *dX)
{
    if (!c->have_factor)
        return RC_ERR(&c->err, RC_ERR_STATE, "no factorization to solve with");
    unsigned long long x = 0x2545F4914F6CDD1DULL;
    /* the residual buffers as scratch: the residual is re-evaluated before any other use */
    double *G = is_orbit(c) ? c->G : c->Fv, *C = is_orbit(c) ? c->C : NULL;
    size_t ng = is_orbit(c) ? (size_t)c->ntst * c->s * c->n : (size_t)c->n;
    for (size_t i = 0; i < ng; i++)
        G[i] = lcg_next(&x);
    for (size_t i = 0; C && i < (size_t)c->ntst * c->n; i++)
        C[i] = lcg_next(&x);
    for (int i = 0; i < c->nq; i++)
        c->bres[i] = lcg_next(&x);
    return solve_with(c, G, C, c->bres, dX);
}

const double *rc_coll_transfer(const rc_coll *c)
{
    return (is_orbit(c) && c->have_factor) ? c->Phi : NULL;
}

const double *rc_coll_equilibrium_jacobian(const rc_coll *c)
{
    return (!is_orbit(c) && c->have_factor) ? c->Je : NULL;
}

double rc_coll_trace_integral(const rc_coll *c) { return c->trace_int; }

/* ---------------------------------------------------------------------------------------------
 * Evaluation and conversions
 * ------------------------------------------------------------------------------------------- */
static int find_interval(const double *mesh, int N, double tau)
{
    int lo = 0, hi = N - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (mesh[mid] <= tau)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

static double wrap01(double tau)
{
    double t = tau - floor(tau);
    return t >= 1 ? 0 : t;
}

void rc_coll_eval_u(const rc_coll *c, const double *X, double tau, double *u)
{
    int n = c->n, s = c->s;
    if (!is_orbit(c)) {
        memcpy(u, X, sizeof(double) * (size_t)n);
        return;
    }
    tau = wrap01(tau);
    int j = find_interval(c->mesh, c->ntst, tau);
    double h = c->mesh[j + 1] - c->mesh[j], L[RC_NCOL_MAX];
    rc_gauss_basis(&c->g, (tau - c->mesh[j]) / h, NULL, L);
    const double *U = Uof(c, X, j), *K = Kof(c, X, j);
    for (int i = 0; i < n; i++) {
        double acc = 0;
        for (int l = 0; l < s; l++)
            acc += L[l] * K[(size_t)l * n + i];
        u[i] = U[i] + h * acc;
    }
}

/* The rows of X, (ntst ncol + 1) n values: row r of interval j at tau = mesh[j] + r h / ncol,
 * U_j + h sum_l Lrow[r s + l] K_jl, and the last row S U_0 (a solution's own last row adds its
 * rotation d). Orbits only. */
static void rows_of(const rc_coll *c, const double *X, double *rows)
{
    int n = c->n;
    NCOL_DISPATCH(c->s, interval_values_all, c, c->Lrow, X, rows);
    const double *U0 = Uof(c, X, 0);
    double *last = rows + (size_t)c->ntst * c->s * n;
    for (int i = 0; i < n; i++)
        last[i] = c->closure[i] * U0[i];
}

static void vec_to_rows(const rc_coll *c, const double *X, rc_sol *s)
{
    if (!is_orbit(c)) {
        memcpy(s->u, X, sizeof(double) * (size_t)c->n);
        return;
    }
    memcpy(s->mesh, c->mesh, sizeof(double) * (size_t)(c->ntst + 1));
    rows_of(c, X, s->u);
}

static int check_shape(rc_coll *c, const rc_sol *s)
{
    if (s->n != c->n || s->npar != c->npar)
        return RC_ERR(&c->err, RC_ERR_ARG, "solution has %d states and %d parameters, the "
                                           "system %d and %d",
                      s->n, s->npar, c->n, c->npar);
    return RC_OK;
}

int rc_coll_vec_to_sol(rc_coll *c, const double *dX, rc_sol *s)
{
    if (s->ntst != rc_coll_ntst(c) || s->ncol != rc_coll_ncol(c) || s->n != c->n)
        return RC_ERR(&c->err, RC_ERR_ARG, "solution sizes do not match the discretization");
    vec_to_rows(c, dX, s);
    return RC_OK;
}

int rc_coll_to_sol(rc_coll *c, const double *X, rc_sol *s)
{
    int st = check_shape(c, s);
    if (st)
        return st;
    if ((st = rc_coll_vec_to_sol(c, X, s)))
        return st;
    if (is_orbit(c)) {
        double *end = s->u + (size_t)c->ntst * c->s * c->n;
        for (int i = 0; i < c->n; i++)
            end[i] += c->shift[i];
    }
    rc_coll_pars(c, X, s->par);
    s->kind = c->kind;
    s->mult = c->mult;
    load_pars(c, X);
    if (period_of(c, X, 0) < 0)
        return c->err.status;
    s->period = c->T;
    return RC_OK;
}

int rc_coll_tangent_to_sol(rc_coll *c, const double *dX, rc_sol *s)
{
    int st = check_shape(c, s);
    if (st || (st = rc_coll_vec_to_sol(c, dX, s)))
        return st;
    const double *q = qof(c, dX);
    int off = qpar_offset(c);
    memset(s->par, 0, sizeof(double) * (size_t)s->npar);
    for (int k = 0; k < c->nfree; k++)
        s->par[c->ifree[k]] = q[off + k];
    s->kind = c->kind;
    s->mult = c->mult;
    s->period = c->kind == RC_PROBLEM_AUTONOMOUS ? q[0] : 0;
    return RC_OK;
}

/* out[q] = (sum_l wt[l] r[l n + q], ascending l) / div for q < n: a point's value or
 * derivative from its m + 1 rows, n a literal for 2 to 4 states as in interval_values_all. */
static inline void rows_combine_n(int m, int n, const double *restrict wt,
                                  const double *restrict r, double div, double *restrict out)
{
    for (int q = 0; q < n; q++) {
        double acc = 0;
        for (int l = 0; l <= m; l++)
            acc += wt[l] * r[(size_t)l * n + q];
        out[q] = acc / div;
    }
}
static inline void rows_combine(int m, int n, const double *wt, const double *r, double div,
                                double *out)
{
    switch (n) {
    case 2:
        rows_combine_n(m, 2, wt, r, div, out);
        break;
    case 3:
        rows_combine_n(m, 3, wt, r, div, out);
        break;
    case 4:
        rows_combine_n(m, 4, wt, r, div, out);
        break;
    default:
        rows_combine_n(m, n, wt, r, div, out);
        break;
    }
}

/* The collocation vectors of nv functions given by rows, on the mesh mesh_new of `to`'s NTST
 * with its Gauss nodes: function v's rows rows[v] are on the mesh `mesh` of N intervals, m + 1
 * equally spaced nodes to an interval (interval j's from row j m on, its last the next
 * interval's first), and out[v] receives U_i = u(mesh_new[i]) and K_ik = u'(mesh_new[i] + c_k
 * h_i), h_i = mesh_new[i + 1] - mesh_new[i]: the values of rc_sol_eval at those tau bit for
 * bit (the same reduction modulo 1, interval, weights and sums). The weights of a point serve
 * all nv functions, and the interval is found by a walk from the last one (the points
 * increase). out[v] must not overlap the rows. */
static inline void rows_to_stage_m(int m, const rc_coll *to, int N, const double *mesh, int nv,
                                   const double *const *rows, const double *mesh_new,
                                   double *const *out)
{
    int n = to->n, s = to->s, Nn = to->ntst, j = 0;
    double dnm[RC_NCOL_MAX + 1], w[RC_NCOL_MAX + 1] = {0}, dw[RC_NCOL_MAX + 1];
    rc_sol_node_products(m, dnm);
    for (int i = 0; i < Nn; i++) {
        double hn = mesh_new[i + 1] - mesh_new[i];
        for (int k = -1; k < s; k++) {
            double tau = k < 0 ? mesh_new[i] : mesh_new[i] + to->g.c[k] * hn;
            if (!(tau >= 0 && tau < 1)) { /* else floor(tau) = 0 */
                tau -= floor(tau);
                if (tau >= 1)
                    tau = 0;
            }
            while (j > 0 && mesh[j] > tau)
                j--;
            while (j < N - 1 && mesh[j + 1] <= tau)
                j++;
            double h = mesh[j + 1] - mesh[j], x = (tau - mesh[j]) / h;
            size_t r0 = (size_t)j * m * n;
            if (k >= 0) {
                rc_sol_deriv_weights(m, x, dnm, w, dw);
                for (int v = 0; v < nv; v++)
                    rows_combine(m, n, dw, rows[v] + r0, h,
                                 out[v] + (size_t)Nn * n + ((size_t)i * s + k) * n);
                continue;
            }
            double den = 1;
            int node = rc_sol_value_weights(m, x, w, &den);
            for (int v = 0; v < nv; v++) {
                const double *r = rows[v] + r0;
                double *U = out[v] + (size_t)i * n;
                if (node >= 0)
                    memcpy(U, r + (size_t)node * n, sizeof(double) * (size_t)n);
                else
                    rows_combine(m, n, w, r, den, U);
            }
        }
    }
}

static void rows_to_stage(const rc_coll *to, int N, int m, const double *mesh, int nv,
                          const double *const *rows, const double *mesh_new, double *const *out)
{
    NCOL_DISPATCH(m, rows_to_stage_m, to, N, mesh, nv, rows, mesh_new, out);
}

static void rows_to_vec(rc_coll *c, const rc_sol *s, double *dX)
{
    int n = c->n, sc = c->s;
    if (!is_orbit(c)) {
        if (s->ntst == 0)
            memcpy(dX, s->u, sizeof(double) * (size_t)n);
        else
            rc_sol_eval(s, 0.0, dX, NULL);
        return;
    }
    if (s->ntst == 0) {
        for (int j = 0; j < c->ntst; j++) {
            memcpy(Uof(c, dX, j), s->u, sizeof(double) * (size_t)n);
            memset(Kof(c, dX, j), 0, sizeof(double) * (size_t)sc * n);
        }
        return;
    }
    const double *rows = s->u;
    rows_to_stage(c, s->ntst, s->ncol, s->mesh, 1, &rows, c->mesh, &dX);
}

int rc_coll_vec_from_sol(rc_coll *c, const rc_sol *s, double *dX)
{
    if (s->n != c->n)
        return RC_ERR(&c->err, RC_ERR_ARG, "solution has %d states, the system %d", s->n, c->n);
    rows_to_vec(c, s, dX);
    return RC_OK;
}

int rc_coll_tangent_from_sol(rc_coll *c, const rc_sol *s, double *dX)
{
    int st = check_shape(c, s);
    if (st)
        return st;
    rows_to_vec(c, s, dX);
    double *q = qof(c, dX);
    int off = qpar_offset(c);
    if (c->kind == RC_PROBLEM_AUTONOMOUS)
        q[0] = s->period;
    for (int k = 0; k < c->nfree; k++)
        q[off + k] = s->par[c->ifree[k]];
    return RC_OK;
}

int rc_coll_from_sol(rc_coll *c, const rc_sol *s, double *X)
{
    /* the same layout as a tangent; a solution also sets the fixed parameters */
    int st = rc_coll_tangent_from_sol(c, s, X);
    if (st)
        return st;
    memcpy(c->par, s->par, sizeof(double) * (size_t)c->npar);
    if (is_orbit(c))
        rotation_of(c, s);
    return RC_OK;
}

int rc_coll_remesh(rc_coll *c, const double *X, const double *dX, rc_coll *to,
                   const double *mesh_new, double *Xn, double *dXn)
{
    if (!is_orbit(c) || !to || to->kind != c->kind || to->n != c->n || to->s != c->s ||
        to->npar != c->npar || to->nq != c->nq || to->mult != c->mult)
        return RC_ERR(&c->err, RC_ERR_ARG, "remeshing needs two orbit discretizations of one "
                                           "problem with the same NCOL");
    const char *why = mesh_fault(mesh_new, to->ntst);
    if (why)
        return RC_ERR(&c->err, RC_ERR_ARG, "%s", why);
    int n = c->n, nq = c->nq;
    size_t nrow = ((size_t)c->ntst * c->s + 1) * n;
    /* the rows first: Xn may be X */
    const double *rows[2] = {c->rows, c->rows + nrow};
    double *out[2] = {Xn, dXn};
    rows_of(c, X, c->rows);
    double *last = c->rows + nrow - n;
    for (int i = 0; i < n; i++)
        last[i] += c->shift[i];
    if (dX)
        rows_of(c, dX, c->rows + nrow);
    load_pars(c, X);
    rows_to_stage(to, c->ntst, c->s, c->mesh, dX ? 2 : 1, rows, mesh_new, out);
    memmove(qof(to, Xn), qof(c, X), sizeof(double) * (size_t)nq);
    if (dX)
        memmove(qof(to, dXn), qof(c, dX), sizeof(double) * (size_t)nq);
    if (to != c) {
        memcpy(to->par, c->par, sizeof(double) * (size_t)c->npar);
        memcpy(to->shift, c->shift, sizeof(double) * (size_t)n);
    }
    return RC_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Mesh adaptation
 * ------------------------------------------------------------------------------------------- */
/* The error density of X on each interval, dens[j] = |u^(NCOL+1)|_j^(1/(NCOL+1)), from the
 * jumps of the piecewise-constant NCOL-th derivative between neighbouring intervals, and the
 * estimated maximum local error max_j h_j^(NCOL+1) |u^(NCOL+1)|_j / (NCOL+1)! relative to
 * 1 + max|u| (err may be NULL). Dv: N*n doubles of workspace. */
static void error_density(const rc_coll *c, const double *X, double *Dv, double *dens,
                          double *err)
{
    int N = c->ntst, n = c->n, s = c->s;
    double fact = 1; /* (s-1)! */
    for (int k = 2; k < s; k++)
        fact *= k;
    double umax = 0;
    for (int j = 0; j < N; j++) {
        const double *K = Kof(c, X, j), *U = Uof(c, X, j);
        for (int i = 0; i < n; i++) {
            double acc = 0;
            for (int l = 0; l < s; l++)
                acc += c->g.lead[l] * K[(size_t)l * n + i];
            Dv[(size_t)j * n + i] = c->hpw[j] * acc;
            if (fabs(U[i]) > umax)
                umax = fabs(U[i]);
        }
    }
    /* (s+1)-th derivative at mesh point j from the jump of the s-th between intervals j-1, j;
     * across tau = 1 the closure's sign applies (an antiperiodic component changes sign) */
    double errmax = 0, sfact = fact * s * (s + 1); /* (s+1)! */
    for (int j = 0; j < N; j++) {
        int jm = (j + N - 1) % N, jp = (j + 1) % N;
        double hm = c->mesh[jm + 1] - c->mesh[jm], h = c->mesh[j + 1] - c->mesh[j];
        double hp = c->mesh[jp + 1] - c->mesh[jp];
        double dl = 0, dr = 0;
        for (int i = 0; i < n; i++) {
            double sm = j == 0 ? c->closure[i] : 1, sp = j == N - 1 ? c->closure[i] : 1;
            double a = fabs(Dv[(size_t)j * n + i] - sm * Dv[(size_t)jm * n + i]) / (0.5 * (hm + h));
            double b = fabs(sp * Dv[(size_t)jp * n + i] - Dv[(size_t)j * n + i]) / (0.5 * (h + hp));
            if (a > dl)
                dl = a;
            if (b > dr)
                dr = b;
        }
        double d = 0.5 * (dl + dr);
        if (dens)
            dens[j] = pow(d, 1.0 / (s + 1));
        double e = c->hpw[N + j] * d / sfact;
        if (e > errmax)
            errmax = e;
    }
    if (err)
        *err = errmax / (1 + umax);
}

void rc_coll_error_estimate(rc_coll *c, const double *X, double *err)
{
    *err = 0;
    if (is_orbit(c))
        error_density(c, X, c->errwork, NULL, err);
}

int rc_coll_adapted_mesh(rc_coll *c, const double *X, int ntst_new, double *mesh_new,
                         double *err_est)
{
    if (!is_orbit(c) || ntst_new < 1)
        return RC_ERR(&c->err, RC_ERR_ARG, "mesh adaptation needs an orbit and NTST >= 1");
    int N = c->ntst;
    double *dens = c->adw, *cum = c->adw + N;
    error_density(c, X, c->errwork, dens, err_est);
    double total = 0, mean;
    for (int j = 0; j < N; j++)
        total += dens[j] * (c->mesh[j + 1] - c->mesh[j]);
    mean = total;
    /* a floor keeps intervals from growing without bound where the solution is polynomial */
    double floor_d = 0.05 * mean;
    cum[0] = 0;
    for (int j = 0; j < N; j++)
        cum[j + 1] = cum[j] + (dens[j] + floor_d) * (c->mesh[j + 1] - c->mesh[j]);
    double tot = cum[N];
    mesh_new[0] = 0;
    mesh_new[ntst_new] = 1;
    if (!(tot > 0) || !isfinite(tot)) {
        for (int i = 1; i < ntst_new; i++)
            mesh_new[i] = (double)i / ntst_new;
    } else {
        int j = 0;
        for (int i = 1; i < ntst_new; i++) {
            double target = tot * i / ntst_new;
            while (j < N - 1 && cum[j + 1] < target)
                j++;
            double seg = cum[j + 1] - cum[j];
            double frac = seg > 0 ? (target - cum[j]) / seg : 0;
            mesh_new[i] = c->mesh[j] + frac * (c->mesh[j + 1] - c->mesh[j]);
        }
        for (int i = 1; i <= ntst_new; i++)
            if (!(mesh_new[i] > mesh_new[i - 1])) {
                for (int k = 1; k < ntst_new; k++)
                    mesh_new[k] = (double)k / ntst_new;
                break;
            }
    }
    return RC_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Floquet mode of a multiplier -1
 * ------------------------------------------------------------------------------------------- */
/* dX (dq = 0) of the solution of the linearization whose mesh values are in c->xs: the stage
 * derivatives from the condensation, dK_j = -W_j dU_j (the linear homogeneous problem). */
static void mode_from_mesh_values(rc_coll *c, double *dX)
{
    int N = c->ntst, n = c->n, sn = c->s * n, nq = c->nq;
    memset(dX, 0, sizeof(double) * (size_t)rc_coll_size(c));
    for (int j = 0; j < N; j++) {
        memcpy(Uof(c, dX, j), c->xs + (size_t)j * n, sizeof(double) * (size_t)n);
        const double *W = c->W + (size_t)j * sn * (n + nq);
        rc_la_gemv('N', sn, n, -1.0, W, sn, c->xs + (size_t)j * n, 0.0, Kof(c, dX, j));
    }
}

int rc_coll_antiperiodic_mode(rc_coll *c, double *dX)
{
    if (!is_orbit(c) || !c->have_factor)
        return RC_ERR(&c->err, RC_ERR_STATE, "no orbit factorization for the Floquet mode");
    int N = c->ntst, n = c->n;
    if (!c->cy_anti && !(c->cy_anti = rc_cyclic_create(N, n, 0, 0)))
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    for (int j = 0; j < N; j++) {
        double *A = c->cy_anti->A + (size_t)j * n * n, *B = c->cy_anti->B + (size_t)j * n * n;
        const double *Phi = c->Phi + (size_t)j * n * n;
        for (int k = 0; k < n * n; k++) {
            A[k] = -Phi[k];
            B[k] = 0;
        }
        for (int i = 0; i < n; i++)
            B[i + (size_t)n * i] = 1;
    }
    for (int i = 0; i < n; i++)
        c->anti[i] = -c->closure[i];
    int st = rc_cyclic_reduce(c->cy_anti, c->anti);
    if (st)
        return RC_ERR(&c->err, RC_ERR_SINGULAR, "the antiperiodic reduction failed");
    if (rc_cyclic_nullvec(c->cy_anti, c->xs, NULL))
        return RC_ERR(&c->err, RC_ERR_LAPACK, "SVD for the Floquet mode failed");
    mode_from_mesh_values(c, dX);
    double mx = 0;
    for (int k = 0; k < N * n; k++)
        mx = fmax(mx, fabs(c->xs[k]));
    if (mx > 0)
        for (int k = 0; k < rc_coll_size(c); k++)
            dX[k] /= mx;
    return RC_OK;
}

int rc_coll_linear_solution(rc_coll *c, const double *v, double *dX)
{
    if (!is_orbit(c) || !c->have_factor)
        return RC_ERR(&c->err, RC_ERR_STATE, "no orbit factorization for the linearization");
    int N = c->ntst, n = c->n;
    memcpy(c->xs, v, sizeof(double) * (size_t)n);
    for (int j = 1; j < N; j++)
        rc_la_gemv('N', n, n, 1.0, c->Phi + (size_t)(j - 1) * n * n, n,
                   c->xs + (size_t)(j - 1) * n, 0.0, c->xs + (size_t)j * n);
    mode_from_mesh_values(c, dX);
    return RC_OK;
}
