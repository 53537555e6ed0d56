/* cont — the pseudo-arclength driver: predictor, Newton corrector, step control, test
 * functions, location of special points, reporting. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../floquet/floquet.h"
#include "cont_impl.h"
#include "../la/la.h"

RC_ERROR_ACCESSORS(cont)

static const double kPi = 3.14159265358979323846;

const char *rc_point_type_str(int type)
{
    switch (type) {
#define RC_PT_CASE_(name, text)                                                                \
    case name:                                                                                 \
        return text;
        RC_POINT_TYPES(RC_PT_CASE_)
#undef RC_PT_CASE_
#define RC_PT_CASE_(name, text)                                                                \
    case name + RC_PT_UNLOCATED:                                                               \
        return text "?";
        RC_POINT_TYPES(RC_PT_CASE_)
#undef RC_PT_CASE_
    default:
        return "??";
    }
}

int rc_point_type_unlocated(int type)
{
    return type >= RC_PT_UNLOCATED && type < RC_PT_UNLOCATED + RC_PT_COUNT;
}

int rc_point_type_from_str(const char *s)
{
    for (int t = 0; t < RC_PT_COUNT; t++) {
        if (!rc_strcasecmp(s, rc_point_type_str(t)))
            return t;
        if (!rc_strcasecmp(s, rc_point_type_str(t + RC_PT_UNLOCATED)))
            return t + RC_PT_UNLOCATED;
    }
    return -1;
}

/* The fields of a handle that has not run, on the zeroed c (the arrays aside). */
static void init_fields(rc_cont *c, const rc_system *sys)
{
    c->sys = c->base = sys;
    c->npar = rc_system_npar(sys);
    c->n = rc_system_dim(sys);
    c->icp = -1;
    c->ifold = -1;
    c->wsign = 1;
    c->itheta = -1;
    c->ibeta = -1;
    c->old_good = 1;
}

rc_cont *rc_cont_create(const rc_system *sys)
{
    if (!sys)
        return NULL;
    rc_cont *c = rc_calloc(1, sizeof *c);
    if (!c)
        return NULL;
    init_fields(c, sys);
    rc_cont_opts_default(&c->o);
    c->par = rc_calloc((size_t)(c->npar ? c->npar : 1), sizeof(double));
    c->par_set = rc_calloc((size_t)(c->npar ? c->npar : 1), sizeof(int));
    c->pbuf = rc_calloc((size_t)(c->npar ? c->npar : 1), sizeof(double));
    if (!c->par || !c->par_set || !c->pbuf) {
        free(c->par);
        free(c->pbuf);
        free(c->par_set);
        free(c);
        return NULL;
    }
    rc_system_get_pars(sys, c->par);
    return c;
}

void rc_state_free(rc_state *S)
{
    free(S->X);
    free(S->Xdot);
    free(S->mr);
    free(S->mi);
    free(S->tf);
    memset(S, 0, sizeof *S);
}

static void free_engine(rc_cont *c)
{
    rc_coll_free(c->coll);
    rc_floquet_free(c->flq);
    c->coll = NULL;
    c->flq = NULL;
    rc_state_free(&c->cur);
    rc_state_free(&c->nxt);
    rc_state_free(&c->loc);
    rc_state_free(&c->probe);
    free(c->Xa);
    free(c->dira);
    free(c->Yb);
    free(c->Yd);
    free(c->wst);
    free(c->Kref);
    free(c->Kosc);
    free(c->bw);
    free(c->dX);
    free(c->Xprev);
    free(c->X0);
    free(c->brd);
    free(c->mesh_new);
    c->X0 = c->brd = c->mesh_new = NULL;
    rc_state_free(&c->bra);
    rc_state_free(&c->brb);
    c->Xa = c->dira = c->Yb = c->Yd = c->wst = c->Kref = c->Kosc = c->bw = c->dX = c->Xprev = NULL;
    rc_sol_free(c->sol);
    rc_sol_free(c->tan);
    rc_sol_free(c->colsol);
    c->sol = c->tan = c->colsol = NULL;
    free(c->eigwork);
    c->eigwork = NULL;
    free(c->phil);
    c->phil = NULL;
}

/* everything but the parameter arrays and c */
static void free_run(rc_cont *c)
{
    free_engine(c);
    rc_monitor_free(c->mon);
    rc_sol_free(c->restart);
    rc_sol_free(c->restart_tan);
    rc_system_free(c->fsys);
    rc_eqlocus_free(c->eql);
    rc_eqlocus_free(c->hbl);
    free(c->thq);
    free(c->monv);
    free(c->colmon);
    rc_cont_curve_free(c);
    rc_cont_retrace_free(c);
}

void rc_cont_free(rc_cont *c)
{
    if (!c)
        return;
    free_run(c);
    free(c->par);
    free(c->pbuf);
    free(c->par_set);
    free(c);
}

int rc_cont_set(rc_cont *c, const char *key, const char *value)
{
    if (!c)
        return RC_ERR_ARG;
    if (c->started)
        return RC_ERR(&c->err, RC_ERR_STATE, "run keys must be set before the run starts");
    if (!key || !*key)
        return RC_ERR(&c->err, RC_ERR_CONFIG, "empty key");
    if (rc_cont_is_key(key))
        return rc_cont_opts_set(&c->o, c->sys, key, value, &c->err);
    int ip = rc_system_find_par(c->sys, key);
    if (ip < 0)
        return RC_ERR(&c->err, RC_ERR_CONFIG, "'%s' is neither a run key nor a parameter", key);
    char *end;
    double v = value ? strtod(value, &end) : 0;
    if (!value || end == value || !isfinite(v))
        return RC_ERR(&c->err, RC_ERR_CONFIG, "parameter %s: '%s' is not a number", key,
                      value ? value : "");
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end)
        return RC_ERR(&c->err, RC_ERR_CONFIG, "parameter %s: '%s' is not a number", key, value);
    c->par[ip] = v;
    c->par_set[ip] = 1;
    return RC_OK;
}

/* the common checks of the setters */
static int settable(rc_cont *c, const char *key)
{
    if (!c)
        return RC_ERR_ARG;
    if (c->started)
        return RC_ERR(&c->err, RC_ERR_STATE, "run keys must be set before the run starts");
    if (key && !*key)
        return RC_ERR(&c->err, RC_ERR_CONFIG, "empty key");
    return RC_OK;
}

int rc_cont_set_par(rc_cont *c, int index, double value)
{
    int st = settable(c, NULL);
    if (st)
        return st;
    if (index < 0 || index >= c->npar)
        return RC_ERR(&c->err, RC_ERR_CONFIG, "parameter index %d outside 0..%d", index,
                      c->npar - 1);
    if (!isfinite(value))
        return RC_ERR(&c->err, RC_ERR_CONFIG, "parameter %s: %g is not a finite number",
                      rc_system_par_name(c->sys, index), value);
    c->par[index] = value;
    c->par_set[index] = 1;
    return RC_OK;
}

int rc_cont_set_double(rc_cont *c, const char *key, double value)
{
    int st = settable(c, key);
    if (st || !key)
        return st ? st : RC_ERR(&c->err, RC_ERR_CONFIG, "empty key");
    if (rc_cont_is_key(key))
        return rc_cont_opts_set_double(&c->o, key, value, &c->err);
    int ip = rc_system_find_par(c->sys, key);
    if (ip < 0)
        return RC_ERR(&c->err, RC_ERR_CONFIG, "'%s' is neither a run key nor a parameter", key);
    return rc_cont_set_par(c, ip, value);
}

int rc_cont_set_int(rc_cont *c, const char *key, int value)
{
    int st = settable(c, key);
    if (st || !key)
        return st ? st : RC_ERR(&c->err, RC_ERR_CONFIG, "empty key");
    return rc_cont_opts_set_int(&c->o, key, value, &c->err);
}

int rc_cont_reset(rc_cont *c)
{
    if (!c)
        return RC_ERR_ARG;
    if (!c->started)
        return RC_OK;
    /* what rc_cont_create and the setters established */
    const rc_system *sys = c->base;
    rc_cont_opts o = c->o_user;
    double *par = c->par, *pbuf = c->pbuf;
    int *par_set = c->par_set;
    rc_point_fn cb = c->cb;
    void *cb_ctx = c->cb_ctx;
    free_run(c);
    rc_system_get_pars(sys, pbuf);
    for (int i = 0; i < rc_system_npar(sys); i++)
        if (!par_set[i])
            par[i] = pbuf[i];
    memset(c, 0, sizeof *c);
    init_fields(c, sys);
    c->o = o;
    c->par = par;
    c->pbuf = pbuf;
    c->par_set = par_set;
    c->cb = cb;
    c->cb_ctx = cb_ctx;
    return RC_OK;
}

int rc_cont_set_callback(rc_cont *c, rc_point_fn fn, void *ctx)
{
    if (!c)
        return RC_ERR_ARG;
    c->cb = fn;
    c->cb_ctx = ctx;
    return RC_OK;
}

int rc_cont_set_restart(rc_cont *c, const rc_sol *sol, int type)
{
    if (!c)
        return RC_ERR_ARG;
    /* n states, or a point of a locus: 2n (LP, PD), 2n + 2 (HB of equilibria), 3n with the
     * angle theta as one more parameter (TR), 2n with beta as one more parameter (LP of
     * autonomous orbits) */
    int extra = sol && (sol->n == 3 * c->n ||
                        (sol->n == 2 * c->n && sol->kind == RC_PROBLEM_AUTONOMOUS)) &&
                sol->npar == c->npar + 1;
    if (!sol ||
        (!extra && ((sol->n != c->n && sol->n != 2 * c->n && sol->n != 2 * c->n + 2) ||
                    sol->npar != c->npar)))
        return RC_ERR(&c->err, RC_ERR_ARG,
                      "the restart solution does not belong to this system (%d states, %d "
                      "parameters expected)",
                      c->n, c->npar);
    rc_sol_free(c->restart);
    rc_sol_free(c->restart_tan); /* a direction belongs to the solution it came with */
    c->restart_tan = NULL;
    c->restart = rc_sol_copy(sol);
    c->restart_type = type;
    return c->restart ? RC_OK : RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
}

int rc_cont_set_restart_direction(rc_cont *c, const rc_sol *tangent)
{
    if (!c)
        return RC_ERR_ARG;
    if (tangent && (!c->restart || tangent->n != c->restart->n ||
                    tangent->npar != c->restart->npar ||
                    tangent->kind != c->restart->kind || tangent->ntst != c->restart->ntst ||
                    tangent->ncol != c->restart->ncol))
        return RC_ERR(&c->err, RC_ERR_ARG,
                      "the restart direction does not match the restart solution (set that "
                      "first)");
    rc_sol_free(c->restart_tan);
    c->restart_tan = NULL;
    if (tangent && !(c->restart_tan = rc_sol_copy(tangent)))
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    return RC_OK;
}

const rc_system *rc_cont_system(const rc_cont *c) { return c ? c->sys : NULL; }
int rc_cont_fold_parameter(const rc_cont *c) { return c ? c->ifold : -1; }

int rc_cont_monitor_count(const rc_cont *c) { return c ? rc_monitor_count(c->mon) : 0; }
const char *rc_cont_monitor_name(const rc_cont *c, int k) { return rc_monitor_name(c->mon, k); }
int rc_cont_monitor_output(const rc_cont *c, int k) { return rc_monitor_output(c->mon, k); }
const char *rc_cont_monitor_unit(const rc_cont *c, int k)
{
    return c ? rc_monitor_unit(c->mon, k) : "";
}
int rc_cont_problem(const rc_cont *c) { return c->kind; }
int rc_cont_parameter(const rc_cont *c) { return c->icp; }
int rc_cont_points(const rc_cont *c) { return c->pt; }

const rc_sol *rc_cont_solution(rc_cont *c)
{
    if (!c->started || !c->coll)
        return NULL;
    if (rc_coll_to_sol(c->coll, c->cur.X, c->sol))
        return NULL;
    return c->sol;
}

/* ---------------------------------------------------------------------------------------------
 * Engine setup
 * ------------------------------------------------------------------------------------------- */
int rc_state_alloc(rc_cont *c, rc_state *S)
{
    S->X = rc_calloc((size_t)c->nX, sizeof(double));
    S->Xdot = rc_calloc((size_t)c->nX, sizeof(double));
    S->mr = rc_calloc((size_t)c->n, sizeof(double));
    S->mi = rc_calloc((size_t)c->n, sizeof(double));
    S->tf = rc_calloc((size_t)c->ntf, sizeof(double));
    return (S->X && S->Xdot && S->mr && S->mi && S->tf) ? 0 : -1;
}

/* (Re)creates the discretization with ntst intervals. */
int rc_cont_engine(rc_cont *c, int ntst, int ncol, int mult)
{
    free_engine(c);
    int ifree[4], nfree = 0;
    if (c->icp >= 0)
        ifree[nfree++] = c->icp;
    if (c->ifold >= 0)
        ifree[nfree++] = c->ifold;
    if (c->itheta >= 0)
        ifree[nfree++] = c->itheta;
    if (c->ibeta >= 0)
        ifree[nfree++] = c->ibeta;
    c->coll = rc_coll_create(c->sys, c->kind, ntst, ncol, mult, nfree, ifree);
    if (!c->coll)
        return RC_ERR(&c->err, RC_ERR_NOMEM,
                      "could not create the discretization (NTST %d, NCOL %d): out of memory",
                      ntst, ncol);
    rc_coll_set_pars(c->coll, c->par);
    int cst = rc_locus_set_closure(c);
    if (cst)
        return cst;
    c->nX = rc_coll_size(c->coll);
    int nst = rc_coll_nstage(c->coll), nq = rc_coll_nq(c->coll);
    /* a locus of orbits with nl2 > 0 reports the orbit's multipliers (leading blocks) */
    int nfl = c->nl2 > 0 ? c->nl2 : c->n;
    if (c->kind != RC_PROBLEM_EQUILIBRIUM && !(c->flq = rc_floquet_create(nfl, ntst)))
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    if (c->kind != RC_PROBLEM_EQUILIBRIUM && c->nl2 > 0 &&
        !(c->phil = rc_calloc((size_t)ntst * nfl * nfl, sizeof(double))))
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    c->Xa = rc_calloc((size_t)c->nX, sizeof(double));
    c->dira = rc_calloc((size_t)c->nX, sizeof(double));
    c->dX = rc_calloc((size_t)c->nX, sizeof(double));
    c->Xprev = rc_calloc((size_t)c->nX, sizeof(double));
    c->X0 = rc_calloc((size_t)c->nX, sizeof(double));
    c->brd = rc_calloc((size_t)c->nX, sizeof(double));
    c->mesh_new = rc_calloc((size_t)ntst + 1, sizeof(double));
    c->Yb = rc_calloc((size_t)nst, sizeof(double));
    c->Yd = rc_calloc((size_t)nst, sizeof(double));
    c->wst = rc_calloc((size_t)nst, sizeof(double));
    c->Kref = rc_calloc((size_t)nst, sizeof(double));
    c->Kosc = rc_calloc((size_t)nst, sizeof(double));
    c->kosc_ok = 0;
    c->bw = rc_calloc((size_t)nst + (size_t)nq + 1, sizeof(double));
    c->sol = rc_sol_create(c->kind, c->n, c->npar, ntst, ncol);
    c->tan = rc_sol_create(c->kind, c->n, c->npar, ntst, ncol);
    c->colsol = rc_sol_create(c->kind, c->n, c->npar, ntst, ncol);
    c->eigwork = rc_calloc((size_t)c->n * c->n + (size_t)rc_la_eig_lwork(c->n), sizeof(double));
    if (!c->eigwork || !c->Xa || !c->dira || !c->dX || !c->Xprev || !c->X0 || !c->brd ||
        !c->mesh_new ||
        !c->Yb || !c->Yd || !c->wst || !c->Kref || !c->Kosc || !c->bw || !c->sol || !c->tan ||
        !c->colsol ||
        rc_state_alloc(c, &c->cur) || rc_state_alloc(c, &c->nxt) ||
        rc_state_alloc(c, &c->loc) || rc_state_alloc(c, &c->probe) ||
        rc_state_alloc(c, &c->bra) || rc_state_alloc(c, &c->brb))
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    rc_coll_stage_weights(c->coll, c->wst);
    return RC_OK;
}

/* Replaces the discretization's mesh and with it the quadrature weights of the inner product:
 * weights of another mesh would turn the arclength and phase borders into functionals that the
 * current orbit does not satisfy. */
int rc_cont_set_mesh(rc_cont *c, const double *mesh)
{
    if (rc_coll_set_mesh(c->coll, mesh))
        return rc_error_copy(&c->err, (const rc_error *)c->coll);
    rc_coll_stage_weights(c->coll, c->wst);
    c->kosc_ok = 0;
    return RC_OK;
}

static double *qpart(const rc_cont *c, const double *X)
{
    return (double *)X + (c->nX - rc_coll_nq(c->coll));
}

/* index of the continued parameter within q */
static int qcp(const rc_cont *c) { return c->kind == RC_PROBLEM_AUTONOMOUS ? 1 : 0; }

/* arclength = oscillator: the stage derivatives k = u' of the step's base point c->cur.X and
 * 1 / (integral of k.k + (2 pi M)^2), the squared speed of the orbit and of the appended
 * oscillator (sin, cos) at the forcing frequency, M forcing periods per orbit. Computed at the
 * first use after rc_cont_arclength_ref, a new engine or a new mesh. */
static void osc_ref(rc_cont *c)
{
    if (c->kosc_ok)
        return;
    int nst = rc_coll_nstage(c->coll);
    rc_coll_stage_derivs(c->coll, c->cur.X, c->Kosc);
    double kk = 0, m = rc_coll_mult(c->coll);
    for (int k = 0; k < nst; k++)
        kk += c->wst[k] * c->Kosc[k] * c->Kosc[k];
    c->kosc_inv = 1 / (kk + 4 * kPi * kPi * m * m);
    c->kosc_ok = 1;
}

void rc_cont_arclength_ref(rc_cont *c) { c->kosc_ok = 0; }

/* integral of Y.Kosc (the oscillator product's projection) */
static double osc_proj(const rc_cont *c, const double *Y)
{
    int nst = rc_coll_nstage(c->coll);
    double a = 0;
    for (int k = 0; k < nst; k++)
        a += c->wst[k] * Y[k] * c->Kosc[k];
    return a;
}

/* The inner product of two vectors from their stage values Y1, Y2 and their q parts (the
 * stage loops unrolled four times: each sum still in increasing k, the same bits). */
static double dot_parts(rc_cont *c, const double *Y1, const double *Y2, const double *q1,
                        const double *q2)
{
    int nst = rc_coll_nstage(c->coll), nq = rc_coll_nq(c->coll);
    double acc = 0;
    if (c->osc) {
        /* the three sums of the plain product and osc_proj (for Y1 and Y2) in one pass, each
         * in its own order */
        osc_ref(c);
        double a1 = 0, a2 = 0;
        const double *w = c->wst, *kos = c->Kosc;
        if (Y2 == Y1)
#pragma GCC unroll 4
            for (int k = 0; k < nst; k++) {
                double w1 = w[k] * Y1[k];
                acc += w1 * Y2[k];
                a1 += w1 * kos[k];
            }
        else
#pragma GCC unroll 4
            for (int k = 0; k < nst; k++) {
                double w1 = w[k] * Y1[k];
                acc += w1 * Y2[k];
                a1 += w1 * kos[k];
                a2 += w[k] * Y2[k] * kos[k];
            }
        acc -= a1 * (Y2 == Y1 ? a1 : a2) * c->kosc_inv;
    } else {
#pragma GCC unroll 4
        for (int k = 0; k < nst; k++)
            acc += c->wst[k] * Y1[k] * Y2[k];
    }
    acc *= c->o.thu;
    for (int k = 0; k < nq; k++)
        acc += c->thq[k] * q1[k] * q2[k];
    return acc;
}

/* The AUTO inner product: THU * integral of u.v + sum THL_k q_k r_k. With arclength =
 * oscillator (forced orbits), the product of AUTO's formulation with the appended oscillator,
 * in which an orbit may shift in phase against the forcing at the cost of the oscillator's
 * shift: the u-part is THU (integral u.v - (integral u.k)(integral v.k) / (integral k.k +
 * (2 pi M)^2)), k = u' of the step's base orbit, the minimum over phase shifts that AUTO's
 * integral phase condition selects (doc/methods.md section 5). */
double rc_cont_dot(rc_cont *c, const double *X1, const double *X2)
{
    rc_coll_stage_values(c->coll, X1, c->Yb);
    const double *Y2 = c->Yb;
    if (X2 != X1) {
        rc_coll_stage_values(c->coll, X2, c->Yd);
        Y2 = c->Yd;
    }
    return dot_parts(c, c->Yb, Y2, qpart(c, X1), qpart(c, X2));
}

void rc_cont_normalize(rc_cont *c, double *V)
{
    double nv = sqrt(fabs(rc_cont_dot(c, V, V)));
    /* by the reciprocal: a product a value instead of a division (within an ulp of V / nv;
     * a norm too small for its reciprocal to be finite keeps the divisions) */
    if (nv > 0) {
        double r = 1 / nv;
        if (isfinite(r))
            for (int i = 0; i < c->nX; i++)
                V[i] *= r;
        else
            for (int i = 0; i < c->nX; i++)
                V[i] /= nv;
    }
}

static int arclength_row(rc_cont *c) { return c->kind == RC_PROBLEM_AUTONOMOUS ? 1 : 0; }

/* Border: <X - base, dir> = s. */
void rc_cont_border_arclength(rc_cont *c, const double *base, const double *dir, double s)
{
    int nst = rc_coll_nstage(c->coll), nq = rc_coll_nq(c->coll);
    rc_coll_stage_values(c->coll, dir, c->Yd);
    double ad = 0;
    if (c->osc) {
        osc_ref(c);
        ad = osc_proj(c, c->Yd) * c->kosc_inv;
    }
    for (int k = 0; k < nst; k++)
        c->bw[k] = c->o.thu * c->wst[k] * (c->osc ? c->Yd[k] - ad * c->Kosc[k] : c->Yd[k]);
    const double *qd = qpart(c, dir);
    double *wq = c->bw + nst;
    for (int k = 0; k < nq; k++)
        wq[k] = c->thq[k] * qd[k];
    rc_coll_stage_values(c->coll, base, c->Yb);
    double rhs = dot_parts(c, c->Yb, c->Yd, qpart(c, base), qd) + s;
    rc_coll_set_border(c->coll, arclength_row(c), c->bw, wq, rhs);
    if (c->border_fixed) {
        c->border_changed = 1;
        c->border_fixed = 0;
    }
}

/* Border: the continued parameter fixed at `value`. */
void rc_cont_border_fix(rc_cont *c, double value)
{
    int nst = rc_coll_nstage(c->coll), nq = rc_coll_nq(c->coll);
    memset(c->bw, 0, sizeof(double) * (size_t)(nst + nq));
    c->bw[nst + qcp(c)] = 1;
    rc_coll_set_border(c->coll, arclength_row(c), c->bw, c->bw + nst, value);
    /* a factorization made with another kind of border row is no chord matrix for this one */
    c->border_changed = 1;
    c->border_fixed = 1;
}

void rc_cont_border_fold(rc_cont *c, const double *X)
{
    if (c->ifold < 0)
        return;
    if (c->itheta >= 0) {
        rc_tr_locus_borders(c, X);
        return;
    }
    if (c->ibeta >= 0)
        rc_lp_locus_phase_border(c, X);
    int nst = rc_coll_nstage(c->coll), nq = rc_coll_nq(c->coll), n2 = c->n, nb = n2 / 2;
    rc_coll_stage_values(c->coll, X, c->Yd);
    double acc = 0;
    for (int k = 0; k < nst; k++) {
        double v = k % n2 >= nb ? c->Yd[k] : 0;
        c->bw[k] = c->wst[k] * v;
        acc += c->wst[k] * v * v;
    }
    if (acc > 0)
        for (int k = 0; k < nst; k++)
            c->bw[k] /= acc;
    memset(c->bw + nst, 0, sizeof(double) * (size_t)nq);
    rc_coll_set_border(c->coll, nq - 1, c->bw, c->bw + nst, 1.0);
}

/* Border: integral phase condition against the stage derivatives in c->Kref, those of ref
 * (NULL: of a direction). int <u, u_ref'> = 0, which a periodic u_ref satisfies; a rotation's
 * u_ref does not (int <u_ref, u_ref'> = (|u_ref(1)|^2 - |u_ref(0)|^2) / 2), so for rotations
 * it is int <u - u_ref, u_ref'> = 0 (AUTO-07p's form). Uses c->Yb. */
void rc_cont_border_phase(rc_cont *c, const double *ref)
{
    if (c->kind != RC_PROBLEM_AUTONOMOUS)
        return;
    int nst = rc_coll_nstage(c->coll), nq = rc_coll_nq(c->coll);
    for (int k = 0; k < nst; k++)
        c->bw[k] = c->wst[k] * c->Kref[k];
    memset(c->bw + nst, 0, sizeof(double) * (size_t)nq);
    double value = 0;
    if (ref && rc_coll_rotating(c->coll)) {
        rc_coll_stage_values(c->coll, ref, c->Yb);
        for (int k = 0; k < nst; k++)
            value += c->bw[k] * c->Yb[k];
    }
    rc_coll_set_border(c->coll, 0, c->bw, c->bw + nst, value);
}

/* ---------------------------------------------------------------------------------------------
 * Newton corrector and point evaluation
 * ------------------------------------------------------------------------------------------- */

/* Relative size of a correction: states (mesh values) and free scalars; NaN for a correction
 * that is not finite (fmax would pass over a NaN, and a correction of NaNs would look like
 * convergence: the maxima are taken by comparisons, the finiteness by rc_all_finite). */
static void correction_size(rc_cont *c, const double *X, const double *dX, double *du,
                            double *dq)
{
    int nu = c->kind == RC_PROBLEM_EQUILIBRIUM ? c->n : rc_coll_ntst(c->coll) * c->n;
    double mx = rc_max_abs(X, (size_t)nu), mu = rc_max_abs(dX, (size_t)nu);
    *du = rc_all_finite(dX, (size_t)nu) ? mu / (1 + mx) : NAN;
    int nq = rc_coll_nq(c->coll);
    const double *q = qpart(c, X), *d = qpart(c, dX);
    double m = 0;
    for (int k = 0; k < nq; k++) {
        double r = fabs(d[k]) / (1 + fabs(q[k]));
        m = r > m ? r : m;
    }
    *dq = rc_all_finite(d, (size_t)nq) ? m : NAN;
}

/* One Newton step at X with a fresh (full) or the last factorization; X += dX. */
static int newton_update(rc_cont *c, double *X, int full)
{
    int st = rc_coll_eval(c->coll, X, full);
    if (st) {
        rc_error_copy(&c->err, (const rc_error *)c->coll);
        return st < 0 ? st : 1;
    }
    if (rc_coll_solve(c->coll, c->dX)) {
        rc_error_copy(&c->err, (const rc_error *)c->coll);
        return 1;
    }
    for (int i = 0; i < c->nX; i++)
        X[i] += c->dX[i];
    return 0;
}

enum { CORR_CHORD, CORR_AUTO, CORR_FULL };

/* One corrector pass of at most itmax iterations. CORR_CHORD iterates on the last
 * factorization (that of the previous point, normally), refactoring whenever an iteration
 * contracts by less than a factor 4, and gives up when three factorizations still contract by
 * less than 2; CORR_AUTO is AUTO's scheme, full Newton for the first NWTN iterations and chord
 * after; CORR_FULL refactors at every iteration. On success the factorization is at X (to
 * 1e-10), as the tangent and the multipliers need. Returns 0, 1 when not converged (reason
 * recorded), < 0 on fatal errors. */
static int correct_pass(rc_cont *c, double *X, int *iters, int mode, int itmax)
{
    double prev = INFINITY;
    /* chord: start on the factorization of the last point while that has been contracting
     * well (cheap for small steps); otherwise factor at the predicted point first, and retry
     * the old factorization every 8 steps */
    int chord = mode == CORR_CHORD;
    int old = chord && rc_coll_has_factor(c->coll) && !c->border_changed &&
              (c->old_good || ++c->old_retry >= 8);
    if (old)
        c->old_retry = 0;
    int refactor_next = !old;
    c->border_changed = 0;
    int nfac = 0;
    for (int it = 1; it <= itmax; it++) {
        int full = mode == CORR_FULL || (chord ? refactor_next : it <= c->o.nwtn);
        int st = newton_update(c, X, full);
        if (st)
            return st;
        nfac += full;
        double du, dq;
        correction_size(c, X, c->dX, &du, &dq);
        if (!isfinite(du) || !isfinite(dq)) {
            RC_ERR(&c->err, RC_ERR_NAN, "the corrector produced a non-finite correction");
            return 1;
        }
        double size = fmax(du, dq);
        if (du < c->o.epsu && dq < c->o.epsl) {
            if (iters)
                *iters = it;
            if (full && size < 1e-10)
                return 0;
            /* one more full iteration puts the factorization at the solution; its correction
             * is applied unmeasured, but a factorization that overflowed there (a Jacobian of
             * finite entries whose blocks are not) gives a correction of NaNs */
            if ((st = newton_update(c, X, 1)))
                return st;
            if (!rc_all_finite(c->dX, (size_t)c->nX)) {
                RC_ERR(&c->err, RC_ERR_NAN, "the corrector produced a non-finite correction "
                                            "(the Jacobian at the solution overflows?)");
                return 1;
            }
            return 0;
        }
        /* a fresh Newton step that does not contract: diverging */
        if (it >= 3 && size > 2 * prev && full) {
            RC_ERR(&c->err, RC_ERR_CONVERGENCE, "Newton diverged (correction %.3g after %d "
                                                "iterations)",
                   size, it);
            return 1;
        }
        /* refactor unless the chord contracts well and will converge in a few iterations */
        double ratio = size / prev, tol = fmin(c->o.epsu, c->o.epsl);
        if (old && it == 2)
            c->old_good = ratio < 0.1;
        refactor_next = chord && !(ratio < 0.25 && (it == 1 || log(tol / size) / log(ratio) <= 3));
        if (chord && nfac >= 3 && size > 0.5 * prev) {
            RC_ERR(&c->err, RC_ERR_CONVERGENCE,
                   "the corrector does not converge (correction %.3g after %d iterations)",
                   size, it);
            return 1;
        }
        prev = size;
    }
    RC_ERR(&c->err, RC_ERR_CONVERGENCE,
           "the corrector did not converge in %d iterations (last correction %.3g)", itmax,
           prev);
    return 1;
}

/* The corrector on the current borders: the configured scheme (chord or AUTO's Newton) for
 * ITNW iterations, and when that does not converge, full Newton from the same predicted
 * point. The chord's linear contraction near singular points (folds, branch points) and
 * AUTO's ITNW = 5 would otherwise fail points that Newton reaches in two or three
 * iterations. While a special point is located (c->locating) the Newton pass may take
 * max(2 ITNW, 20) iterations: next to a branch point Newton converges only linearly, and
 * the location must reach the point to EPSS. */
int rc_cont_correct(rc_cont *c, double *X, int *iters)
{
    memcpy(c->X0, X, sizeof(double) * (size_t)c->nX);
    int itnw = c->o.itnw, itmax = c->locating ? (2 * itnw > 20 ? 2 * itnw : 20) : itnw;
    int st = correct_pass(c, X, iters, c->o.chord ? CORR_CHORD : CORR_AUTO, itnw);
    if (st <= 0 || (!c->o.chord && c->o.nwtn >= itmax))
        return st;
    char first[256];
    snprintf(first, sizeof first, "%s", rc_errmsg(c));
    memcpy(X, c->X0, sizeof(double) * (size_t)c->nX);
    c->border_changed = 1;
    int it2 = 0;
    st = correct_pass(c, X, &it2, CORR_FULL, itmax);
    if (st > 0)
        rc_error_prefix(&c->err, "%s; with Newton: ", first);
    if (iters)
        *iters = itnw + it2; /* the step control sees both passes */
    return st;
}

/* The bordered Jacobian of an autonomous orbit has the phase condition's row psi, and its
 * determinant the factor psi . u' (the phase condition applied to the phase shift u', the
 * direction it removes), whose sign follows the reference orbit's: the first step from a Hopf
 * point takes the reference from the Hopf eigenvector, the next ones from the orbit, and with
 * the opposite sign there the determinant's sign flipped one step after every Hopf point (a
 * spurious BP). Divided out of S's determinant, the BP test no longer depends on the phase
 * row. Uses c->Yd. */
static void phase_factor_out(rc_cont *c, rc_state *S)
{
    if (c->kind != RC_PROBLEM_AUTONOMOUS)
        return;
    int nst = rc_coll_nstage(c->coll);
    rc_coll_stage_derivs(c->coll, S->X, c->Yd);
    double pf = 0;
    for (int k = 0; k < nst; k++)
        pf += c->wst[k] * c->Kref[k] * c->Yd[k];
    if (!(pf != 0)) {
        S->det_sign = 0;
        return;
    }
    if (pf < 0)
        S->det_sign = -S->det_sign;
    S->det_log -= log(fabs(pf));
}

/* With the factorization at S->X and the borders of the last solve (arclength along `dir`, or
 * the fixed parameter at the start): tangent, multipliers, stability, test functions. */
int rc_cont_finalize(rc_cont *c, rc_state *S)
{
    int nq = rc_coll_nq(c->coll);
    double brhs[4] = {0, 0, 0, 0};
    brhs[arclength_row(c)] = 1;
    if (nq > 0) {
        if (rc_coll_solve_border(c->coll, brhs, S->Xdot)) {
            rc_error_copy(&c->err, (const rc_error *)c->coll);
            return 1;
        }
        rc_cont_normalize(c, S->Xdot);
    }
    S->det_sign = rc_coll_det_sign(c->coll);
    S->det_log = rc_coll_det_log(c->coll);
    phase_factor_out(c, S);
    int n = c->n, aut = c->kind == RC_PROBLEM_AUTONOMOUS;
    if (c->kind == RC_PROBLEM_EQUILIBRIUM && c->nl2 > 0) {
        int st = rc_locus_equilibrium_eigen(c, rc_coll_equilibrium_jacobian(c->coll), S);
        if (st)
            return st;
    } else if (c->kind == RC_PROBLEM_EQUILIBRIUM) {
        int st = rc_floquet_eigenvalues(n, rc_coll_equilibrium_jacobian(c->coll), S->mr, S->mi,
                                        c->eigwork);
        if (st)
            return RC_ERR(&c->err, RC_ERR_LAPACK, "eigenvalues of the Jacobian failed");
        S->mu = rc_floquet_max_real(n, S->mr);
        S->stable = S->mu < 0;
    } else if (c->nl2 > 0) {
        rc_coll_pars(c->coll, S->X, c->pbuf);
        int st = rc_locus_orbit_multipliers(c, S, rc_locus_theta(c, S->X, c->pbuf));
        if (st)
            return st;
    } else {
        int st = rc_floquet_multipliers(c->flq, rc_coll_transfer(c->coll), S->mr, S->mi);
        if (st)
            return rc_error_copy(&c->err, (const rc_error *)c->flq);
        S->mu = rc_floquet_max_modulus(n, S->mr, S->mi, aut);
        S->stable = S->mu < 1;
    }
    /* test functions */
    unsigned det = c->o.detect;
    for (int k = 0; k < c->ntf; k++)
        S->tf[k] = NAN;
    int skip = aut ? rc_floquet_trivial_index(n, S->mr, S->mi) : -1;
    if (nq > 0 && (det & (1u << RC_PT_LP)))
        S->tf[TF_LP] = qpart(c, S->Xdot)[qcp(c)];
    if (nq > 0 && (det & (1u << RC_PT_BP)))
        S->tf[TF_BP] = S->det_sign;
    if (c->kind == RC_PROBLEM_EQUILIBRIUM) {
        if (det & (1u << RC_PT_HB))
            S->tf[TF_HB] = rc_floquet_test_hb(n, S->mr, S->mi);
    } else {
        if (det & (1u << RC_PT_PD))
            S->tf[TF_PD] = rc_floquet_test_pd(n, S->mr, S->mi, skip);
        if (det & (1u << RC_PT_TR))
            S->tf[TF_TR] = rc_floquet_test_tr(n, S->mr, S->mi, skip);
    }
    int st = rc_columns_eval(c, S);
    if (st)
        return st;
    if (c->eql) { /* the codimension-two tests of a locus of equilibria, after them too */
        if ((st = rc_eqlocus_tests(c, S, S->tf + TF_NFIXED + c->o.nuzr + c->o.nstop)))
            return st;
    } else if (c->nlt > 0) { /* a PD or TR locus's own ends follow the UZR and STOP values */
        double *p = c->pbuf;
        rc_coll_pars(c->coll, S->X, p);
        rc_locus_end_tests(c, S, rc_locus_theta(c, S->X, p),
                           S->tf + TF_NFIXED + c->o.nuzr + c->o.nstop);
    }
    return 0;
}
