/* cont — continuation steps: predictor-corrector with step control, location and confirmation
 * of special points, mesh adaptation, reporting. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cont_impl.h"

static const double kPi = 3.14159265358979323846;

static int values_finite(const rc_cont *c, const rc_point *p)
{
    return rc_all_finite(p->par, (size_t)p->npar) && isfinite(p->period) && isfinite(p->l2) &&
           rc_all_finite(p->mon, (size_t)p->nmon) && isfinite(p->mu) && isfinite(p->err) &&
           rc_all_finite(p->mult_re, (size_t)c->n) && rc_all_finite(p->mult_im, (size_t)c->n);
}

/* Can the accuracy guard refine the mesh of the current discretization? */
static int can_refine(const rc_cont *c)
{
    return c->o.mesh_tol > 0 && c->o.iad > 0 && rc_coll_ntst(c->coll) < c->o.ntst_max;
}

/* Why the mesh cannot follow the error estimate (!can_refine). */
static const char *why_not_refined(const rc_cont *c)
{
    if (!(c->o.mesh_tol > 0))
        return "MESH_TOL = 0: NTST fixed";
    return c->o.iad > 0 ? "NTST_MAX reached" : "IAD = 0: no mesh adaptation";
}

/* The multiplier guard's thresholds on |mu_0 - 1|, mu_0 the trivial multiplier of an
 * autonomous cycle (exactly +1 for the exact orbit): the guard starts above kMultOff and ends
 * below kMultBack. A discretization whose trivial multiplier is 5 % off +1 has an error of
 * that order in the multipliers near the unit circle too, so their test functions' signs say
 * nothing; the gap between the two values keeps the guard from flickering at the threshold.
 * AUTO-07p's values (E. Doedel et al., AUTO-07p manual, Concordia University, 2007: "Multiplier
 * inaccurate", detection resumed when the multiplier is within 1e-2 of +1 again). */
static const double kMultOff = 5e-2, kMultBack = 1e-2;

/* |mu_0 - 1| of S's trivial multiplier (the one nearest +1) for a cycle of an autonomous
 * system (not a locus: its multipliers have their own checks), else 0. */
static double trivial_off(const rc_cont *c, const rc_state *S)
{
    if (c->kind != RC_PROBLEM_AUTONOMOUS || c->nl2 > 0)
        return 0;
    int i = rc_floquet_trivial_index(c->n, S->mr, S->mi);
    return i < 0 ? 0 : hypot(S->mr[i] - 1, S->mi[i]);
}

/* Are S's multipliers untrusted, S the point after the one last reported (c->mguard its
 * state)? Above kMultOff from a trusted point, not yet below kMultBack from an untrusted one. */
static int mult_untrusted(const rc_cont *c, const rc_state *S)
{
    double d = trivial_off(c, S);
    return c->mguard ? !(d < kMultBack) : d > kMultOff;
}

/* Appends "; text" (or text, when buf is empty) to the note buf of size len. */
static void note_add(char *buf, size_t len, const char *text)
{
    size_t u = strlen(buf);
    if (u + 1 < len)
        snprintf(buf + u, len - u, "%s%s", u ? "; " : "", text);
}

/* The multiplier guard at the report of S: flags p and, where the guard starts or ends,
 * says so in note (size len) and updates c->mguard. */
static void mult_guard(rc_cont *c, const rc_state *S, rc_point *p, char *note, size_t len)
{
    int u = mult_untrusted(c, S);
    if (u)
        p->inaccurate |= RC_INACCURATE_MULT;
    if (u == c->mguard)
        return;
    char t[320];
    double d = trivial_off(c, S);
    if (u)
        snprintf(t, sizeof t,
                 "multipliers inaccurate from here: the trivial multiplier is %.3g from +1 "
                 "(above %g); no PD or TR is detected and STAB is not trusted until it is "
                 "within %g again (raise NTST)",
                 d, kMultOff, kMultBack);
    else
        snprintf(t, sizeof t,
                 "multipliers accurate again: the trivial multiplier is %.3g from +1 (below %g)", d,
                 kMultBack);
    note_add(note, len, t);
    c->mguard = u;
}

int rc_cont_report(rc_cont *c, rc_state *S, int type, const char *reason)
{
    /* a report_sol has the engine's sizes (checked where it is set) */
    /* the curve control evaluated this point's solution and monitors already */
    int ready = !c->report_sol && c->mon_ready == S->X;
    c->mon_ready = NULL;
    int st = c->report_sol ? rc_sol_copy_into(c->sol, c->report_sol)
                           : ready ? 0 : rc_coll_to_sol(c->coll, S->X, c->sol);
    c->report_sol = NULL;
    /* at a BP the tangent solve is singular and its result leans to the other branch: the
     * step's direction is the old branch's, which a switch there needs (start.c, bp_start) */
    if (!st)
        st = rc_coll_tangent_to_sol(c->coll, type == RC_PT_BP ? c->dira : S->Xdot, c->tan);
    if (st)
        return rc_error_copy(&c->err, (const rc_error *)c->coll);
    st = ready ? 0 : rc_monitor_eval_sol(c->mon, c->sol, c->monv, &c->l2);
    if (st) {
        rc_error_copy(&c->err, (const rc_error *)c->mon);
        rc_error_prefix(&c->err, "monitors: ");
        return 1;
    }
    rc_point p;
    memset(&p, 0, sizeof p);
    p.br = c->o.branch;
    p.type = type;
    p.kind = c->kind;
    p.icp = c->icp;
    p.npar = c->npar;
    p.par = c->sol->par;
    p.period = c->sol->period;
    p.l2 = c->l2;
    p.nmon = rc_monitor_count(c->mon);
    p.mon = c->monv;
    p.stable = S->stable;
    p.mu = S->mu;
    p.nmult = c->nl2 > 0 ? c->nl2 : c->n; /* a locus of equilibria: the equilibrium's */
    p.mult_re = S->mr;
    p.mult_im = S->mi;
    p.iters = S->iters;
    p.ds = c->ds;
    p.arclength = c->arclength + fabs(S->s);
    p.ntst = rc_coll_ntst(c->coll);
    p.ncol = rc_coll_ncol(c->coll);
    rc_coll_error_estimate(c->coll, S->X, &p.err);
    c->report_err = p.err;
    char note[1400];
    snprintf(note, sizeof note, "%s", reason ? reason : "");
    if (c->o.err_tol > 0 && p.err > c->o.err_tol && !can_refine(c)) {
        p.inaccurate = RC_INACCURATE_ERR;
        char t[200];
        snprintf(t, sizeof t,
                 "discretization error estimate %.2g above ERR_TOL = %g with NTST %d (%s)", p.err,
                 c->o.err_tol, p.ntst, why_not_refined(c));
        note_add(note, sizeof note, t);
    }
    mult_guard(c, S, &p, note, sizeof note);
    p.reason = note;
    p.sol = c->sol;
    p.tangent = c->tan;
    if (!values_finite(c, &p)) {
        RC_ERR(&c->err, RC_ERR_NAN, "a value of the point is not finite; it is not written");
        return 1;
    }
    if (type != RC_PT_NONE || (c->o.npr > 0 && c->steps > 0 && c->steps % c->o.npr == 0))
        p.label = ++c->label;
    p.pt = ++c->pt;
    if (c->cb && c->cb(&p, c->cb_ctx))
        return RC_STOPPED;
    return 0;
}

/* Ends the branch at the current (last reported) point with an MX row. Returns RC_ENDED_MX
 * (the reason stays on the handle as an RC_ERR_CONVERGENCE message), or RC_STOPPED when the
 * callback asked to stop at the MX row. */
static int end_mx(rc_cont *c, const char *why)
{
    snprintf(c->reason, sizeof c->reason, "%s", why);
    c->done = 1;
    c->ended_mx = 1;
    int st = rc_cont_report(c, &c->cur, RC_PT_MX, c->reason);
    if (st == RC_STOPPED)
        return RC_STOPPED;
    /* the reason stays on the handle, reported or not; from the copy: `why` is often the
     * handle's own message, which RC_ERR overwrites */
    RC_ERR(&c->err, RC_ERR_CONVERGENCE, "%s", c->reason);
    return RC_ENDED_MX;
}

static void state_copy(rc_cont *c, rc_state *d, const rc_state *s)
{
    memcpy(d->X, s->X, sizeof(double) * (size_t)c->nX);
    memcpy(d->Xdot, s->Xdot, sizeof(double) * (size_t)c->nX);
    memcpy(d->mr, s->mr, sizeof(double) * (size_t)c->n);
    memcpy(d->mi, s->mi, sizeof(double) * (size_t)c->n);
    memcpy(d->tf, s->tf, sizeof(double) * (size_t)c->ntf);
    d->det_sign = s->det_sign;
    d->det_log = s->det_log;
    d->stable = s->stable;
    d->mu = s->mu;
    d->iters = s->iters;
    d->s = s->s;
}

static void set_phase_ref(rc_cont *c)
{
    rc_cont_border_fold(c, c->cur.X);
    if (c->kind != RC_PROBLEM_AUTONOMOUS)
        return;
    rc_coll_stage_derivs(c->coll, c->first_step_ref ? c->cur.Xdot : c->cur.X, c->Kref);
    rc_cont_border_phase(c, c->first_step_ref ? NULL : c->cur.X);
}

/* The point at arclength s from the base Xa along dira, corrected from the guess in S->X
 * and fully evaluated into S. */
static int point_from_guess(rc_cont *c, double s, rc_state *S)
{
    rc_cont_border_arclength(c, c->Xa, c->dira, s);
    int it = 0, st = rc_cont_correct(c, S->X, &it);
    if (st)
        return st;
    S->iters = it;
    S->s = s;
    return rc_cont_finalize(c, S);
}

/* The point at arclength s, predicted along dira. */
static int point_at(rc_cont *c, double s, rc_state *S)
{
    for (int i = 0; i < c->nX; i++)
        S->X[i] = c->Xa[i] + s * c->dira[i];
    return point_from_guess(c, s, S);
}

/* The distance h0 of the previous point from the step's base along dira, <Xa - Xprev, dira>
 * (the scale of the quadratic predictor; c->brd is overwritten), or 0 when there is no
 * previous point or it does not lie behind the base, and on a locus (nl2 > 0): a fold curve's
 * staircase of turns whose arms lie 1e-3 apart (tests/cli/test_locus_smooth_laws.sh) had two
 * turns taken within one step from the parabola's guess, which the orientation test cannot
 * see (an even number), and the locus retraced itself. */
static double prev_behind(rc_cont *c)
{
    if (c->o.predictor != RC_PRED_QUADRATIC || !c->have_prev || c->nl2 > 0)
        return 0;
    for (int i = 0; i < c->nX; i++)
        c->brd[i] = c->Xa[i] - c->Xprev[i];
    double h0 = rc_cont_dot(c, c->brd, c->dira);
    return h0 > 0 && isfinite(h0) ? h0 : 0;
}

/* The point at arclength s predicted on the parabola X(t) = Xa + t dira + (t / h0)^2 (Xprev -
 * Xa + h0 dira), which is tangent to dira at the base and passes through the previous point at
 * t = -h0 (h0 = prev_behind > 0): its second-order term is orthogonal to dira, so the guess
 * lies on the step's hyperplane as the tangent's does, and it follows the branch's bend. */
static int point_quadratic(rc_cont *c, double s, double h0, rc_state *S)
{
    double w = (s / h0) * (s / h0);
    for (int i = 0; i < c->nX; i++)
        S->X[i] = c->Xa[i] + s * c->dira[i] + w * (c->Xprev[i] - c->Xa[i] + h0 * c->dira[i]);
    return point_from_guess(c, s, S);
}

/* The tangent of S oriented as the step's direction (<Xdot, dira> > 0), and with it the fold
 * test, its parameter component: the borders of a location (the parameter fixed, another
 * hyperplane) or a poorly conditioned solve may give the other orientation. */
static void orient_tangent(rc_cont *c, rc_state *S)
{
    if (!(rc_cont_dot(c, S->Xdot, c->dira) < 0))
        return;
    for (int i = 0; i < c->nX; i++)
        S->Xdot[i] = -S->Xdot[i];
    S->tf[TF_LP] = -S->tf[TF_LP];
}

/* Does a test function change sign between cur and S (a special point within the step)? */
static int any_test_crosses(const rc_cont *c, const rc_state *S)
{
    for (int k = 0; k < c->ntf; k++)
        if (isfinite(c->cur.tf[k]) && isfinite(S->tf[k]) && c->cur.tf[k] * S->tf[k] < 0)
            return 1;
    return 0;
}

/* Did the step from cur to S reverse the branch's orientation, the sign of the determinant of
 * the Jacobian bordered by the step's direction (which S's tangent is oriented by)? Along one
 * branch that sign is constant between branch points (E. L. Allgower and K. Georg,
 * Introduction to Numerical Continuation Methods, SIAM, 2003, ch. 2), so where BPs are not
 * detected (loci, or `detect` without BP) a change means that the corrector converged onto
 * another arm of the solution set, across the gap of a thin fold, and the branch would go on
 * along that arm back towards the fold it skipped; unless a test function changes sign too
 * (a codimension-two point of a locus, a Bogdanov-Takens point of an HB locus, where the
 * extended system is singular): that point is located as before. Only a step from a point
 * reached by a step on the same mesh (have_prev): the start's determinant has another
 * border, a new mesh another discretization. */
static int orientation_reversed(const rc_cont *c, const rc_state *S)
{
    return c->have_prev && !(c->o.detect & (1u << RC_PT_BP)) && c->cur.det_sign != 0 &&
           S->det_sign != 0 && S->det_sign != c->cur.det_sign && !any_test_crosses(c, S);
}

/* The continued parameter's index in X. */
static int par_index(const rc_cont *c)
{
    return c->nX - rc_coll_nq(c->coll) + (c->kind == RC_PROBLEM_AUTONOMOUS);
}

static int tf_type(const rc_cont *c, int k)
{
    switch (k) {
    case TF_LP:
        return RC_PT_LP;
    case TF_BP:
        return RC_PT_BP;
    case TF_PD:
        return RC_PT_PD;
    case TF_TR:
        return RC_PT_TR;
    case TF_HB:
        return RC_PT_HB;
    default:
        if (c->eql && k >= TF_NFIXED + c->o.nuzr + c->o.nstop)
            return rc_eqlocus_type(c, k - TF_NFIXED - c->o.nuzr - c->o.nstop);
        return k < TF_NFIXED + c->o.nuzr ? RC_PT_UZ : RC_PT_EP;
    }
}

/* The bracket of a test function's zero: two converged points of the step and their
 * positions, the arclength of the step at first and then the parameter of the interpolation
 * between them at which each new end was sought. */
typedef struct bracket {
    double sa, fa, sb, fb; /* fb: the value on the step's end side */
    rc_state *A, *B;       /* the converged points at sa and sb (c->bra, c->brb) */
    double width;          /* |Xb - Xa| in the continuation's norm */
    int side;              /* Illinois: which end moved last (-1 b, +1 a) */
    int have;              /* the output state holds a converged point inside the bracket */
    double ref;            /* the BP test's scale: log|det| at the bracket's first start */
} bracket;

/* Test function k's value at S for the location. The BP test is the bordered Jacobian's
 * determinant, scaled by exp(-ref) (the determinant itself under- or overflows on fine
 * meshes): a smooth function with a simple zero at a branch point, where its sign alone
 * allows only bisection. */
static double tf_value(int k, const rc_state *S, double ref)
{
    if (k != TF_BP)
        return S->tf[k];
    return S->det_sign * exp(fmin(fmax(S->det_log - ref, -700.0), 700.0));
}

static void bracket_width(rc_cont *c, bracket *b)
{
    for (int i = 0; i < c->nX; i++)
        c->brd[i] = b->B->X[i] - b->A->X[i];
    b->width = sqrt(fabs(rc_cont_dot(c, c->brd, c->brd)));
}

/* Evaluates test function k at the position s inside the bracket (into c->probe); a converged
 * point narrows the bracket and becomes the output L. The point is sought on the hyperplane
 * through the interpolation between the bracket's ends, normal to the interpolation of their
 * tangents: as the bracket narrows the guess approaches the branch and the hyperplane its
 * normal section, whereas the step's own hyperplanes may meet a branch that turns within the
 * step (at a fold next to the point sought) at a grazing angle, where Newton fails. (The
 * chord between the ends would do as well until the ends are so close that the chord is
 * their rounding, and the BP test's sign, which depends on the border row, with it.)
 * Returns 0, 1 when the point did not converge, < 0 on fatal errors. */
static int probe(rc_cont *c, int k, double s, bracket *b, rc_state *L, int illinois)
{
    double w = b->sb != b->sa ? (s - b->sa) / (b->sb - b->sa) : 0;
    rc_state *P = &c->probe;
    for (int i = 0; i < c->nX; i++) {
        P->X[i] = b->A->X[i] + w * (b->B->X[i] - b->A->X[i]);
        c->brd[i] = b->A->Xdot[i] + w * (b->B->Xdot[i] - b->A->Xdot[i]);
    }
    /* oriented as the step's direction: the sign of the bordered determinant (the BP test)
     * depends on the border row's */
    double o = rc_cont_dot(c, c->brd, c->dira) < 0 ? -1 : 1;
    for (int i = 0; i < c->nX; i++)
        c->brd[i] *= o;
    rc_cont_normalize(c, c->brd);
    rc_cont_border_arclength(c, P->X, c->brd, 0.0);
    c->border_changed = 1; /* no chord on a factorization with another border row */
    c->locating = 1;
    int it = 0, st = rc_cont_correct(c, P->X, &it);
    c->locating = 0;
    if (!st) {
        P->iters = it;
        st = rc_cont_finalize(c, P);
    }
    c->border_changed = 1;
    if (st)
        return st;
    /* a point outside the bracket is another part of the branch (or another branch) */
    for (int i = 0; i < c->nX; i++)
        c->brd[i] = P->X[i] - c->X0[i];
    double dist = sqrt(fabs(rc_cont_dot(c, c->brd, c->brd)));
    if (dist > b->width) {
        RC_ERR(&c->err, RC_ERR_CONVERGENCE,
               "the corrector left the bracket (%.3g from the guess, the bracket %.3g wide)",
               dist, b->width);
        return 1;
    }
    orient_tangent(c, P);
    double f = tf_value(k, P, b->ref);
    if (!isfinite(f)) {
        RC_ERR(&c->err, RC_ERR_NAN, "the test function is not finite");
        return 1;
    }
    /* its place in the step's order: the arclength coordinate of the step's hyperplanes
     * (the bracket keeps s, the interpolation's parameter, so that it only narrows) */
    for (int i = 0; i < c->nX; i++)
        c->brd[i] = P->X[i] - c->Xa[i];
    P->s = fmin(fmax(rc_cont_dot(c, c->brd, c->dira), fmin(b->sa, b->sb)), fmax(b->sa, b->sb));
    state_copy(c, L, P);
    b->have = 1;
    if (f == 0) {
        b->sa = b->sb = s;
        b->fa = b->fb = 0;
    } else if (f * b->fb > 0) {
        b->sb = s;
        b->fb = f;
        state_copy(c, b->B, P);
        if (illinois && b->side == -1)
            b->fa *= 0.5;
        b->side = -1;
    } else {
        b->sa = s;
        b->fa = f;
        state_copy(c, b->A, P);
        if (illinois && b->side == +1)
            b->fb *= 0.5;
        b->side = +1;
    }
    bracket_width(c, b);
    return 0;
}

/* probe at s, and when that point does not converge (the location landed on the singular
 * point itself, where the bordered Jacobian of a BP is exactly singular) at s -+ d inside the
 * bracket, d = tol/1000 and then tol/2: two converged points 2 d apart on either side of the
 * zero locate it, the nearer the better; the wider pair serves where Newton's domain around
 * the singular point is wider. */
static int probe_near(rc_cont *c, int k, double s, double tol, bracket *b, rc_state *L,
                      int illinois)
{
    int st = probe(c, k, s, b, L, illinois);
    if (st <= 0)
        return st;
    for (int w = 0; w < 2; w++) {
        double d = w ? 0.5 * tol : 1e-3 * tol;
        int any = 0;
        for (int side = -1; side <= 1; side += 2) {
            double s2 = s + side * d;
            if (!(s2 > fmin(b->sa, b->sb) && s2 < fmax(b->sa, b->sb)))
                continue;
            int e = probe(c, k, s2, b, L, illinois);
            if (e < 0)
                return e;
            any |= e == 0;
        }
        if (any)
            return 0;
    }
    return 1;
}

/* A user value or end point of the continued parameter: L corrected with that parameter
 * fixed, so that the point lies on the value exactly. Returns 0, or 1 with L unchanged. */
static int land_on_value(rc_cont *c, const rc_colval *pv, rc_state *L)
{
    rc_state *P = &c->probe;
    state_copy(c, P, L);
    rc_cont_border_fix(c, pv->value);
    int it = 0, st = rc_cont_correct(c, P->X, &it);
    if (st == 0)
        st = rc_cont_finalize(c, P);
    if (st)
        return st < 0 ? st : 1;
    orient_tangent(c, P);
    P->iters = it;
    for (int i = 0; i < c->nX; i++)
        c->brd[i] = P->X[i] - c->Xa[i];
    /* its position along the step, within the step (where a turning branch meets the
     * value again beyond the step's end, the end is its place in the order) */
    double sp = rc_cont_dot(c, c->brd, c->dira), lo = fmin(0, c->ds), hi = fmax(0, c->ds);
    P->s = fmin(hi, fmax(lo, sp));
    state_copy(c, L, P);
    return 0;
}

enum { LOC_OK = 0, LOC_FAILED = 2 };

/* Locates the zero of test function k between the points A and B of the step (values fa,
 * fb; their arclengths A->s, B->s bracket it) to EPSS * |DS|: Illinois regula falsi on the
 * test function's value (tf_value; the BP test's is the scaled determinant, not the sign
 * that detects it) for ITMX iterations and on while it converges, up to max(ITMX, 64), then
 * bisection for up to max(ITMX, 64) halvings (the fallback when regula falsi stalls or meets
 * a point that does not converge); the corrector itself falls back to Newton. A zero landed
 * on exactly is located. Returns LOC_OK with the point in L, LOC_FAILED with L the start of the
 * final bracket (A, or the last point found before the zero) and the reason on the handle,
 * or < 0 on fatal errors. */
static int locate_in(rc_cont *c, int k, const rc_state *A, double fa, const rc_state *B,
                     double fb, rc_state *L)
{
    bracket b = {A->s, fa, B->s, fb, &c->bra, &c->brb, 0, 0, 0, A->det_log};
    if (k == TF_BP) {
        b.fa = tf_value(k, A, b.ref);
        b.fb = tf_value(k, B, b.ref);
    }
    state_copy(c, b.A, A);
    state_copy(c, b.B, B);
    bracket_width(c, &b);
    double tol = c->o.epss * fabs(c->ds), ftol = 0;
    const rc_colval *pv = NULL;
    if (k >= TF_NFIXED && k < TF_NFIXED + c->o.nuzr + c->o.nstop) {
        int i = k - TF_NFIXED;
        pv = i < c->o.nuzr ? &c->o.uzr[i] : &c->o.stop[i - c->o.nuzr];
        ftol = 1e-12 * (1 + fabs(pv->value));
    }
    int located = 0, itlong = c->o.itmx > 64 ? c->o.itmx : 64;
    for (int pass = 0; pass < 2 && !located; pass++) {
        double s_last = NAN, f_last = INFINITY;
        for (int it = 0; it < itlong; it++) {
            double s = 0.5 * (b.sa + b.sb);
            if (!pass) {
                double rf = (b.sa * b.fb - b.sb * b.fa) / (b.fb - b.fa);
                if (rf > fmin(b.sa, b.sb) && rf < fmax(b.sa, b.sb))
                    s = rf;
            }
            int st = probe_near(c, k, s, tol, &b, L, !pass);
            if (st < 0)
                return st;
            if (st > 0)
                break;
            if (b.sa == b.sb || (ftol > 0 && fabs(L->tf[k]) < ftol) || b.width <= tol ||
                (!pass && fabs(s - s_last) <= tol)) {
                located = 1;
                break;
            }
            /* regula falsi goes on past ITMX iterations while it converges (each trial's
             * value below 3/4 of the last one's): next to a branch point that a fold
             * accompanies it converges slowly, and bisection from the whole bracket would
             * meet the crossing branch (tor at NTST 25: an LP? and a BP? at ITMX = 8) */
            double f = fabs(tf_value(k, L, b.ref));
            if (!pass && it + 1 >= c->o.itmx && !(f <= 0.75 * f_last))
                break;
            s_last = s;
            f_last = f;
        }
    }
    /* a locus's end that the bracket cannot close on (its system is singular there): a
     * bracket end close enough to it by its test function's value */
    if (!located && c->nlt > 0 && k >= TF_NFIXED + c->o.nuzr + c->o.nstop) {
        double fend = rc_locus_end_ftol(c, k - TF_NFIXED - c->o.nuzr - c->o.nstop);
        const rc_state *E = fabs(b.A->tf[k]) <= fabs(b.B->tf[k]) ? b.A : b.B;
        if (fabs(E->tf[k]) < fend) {
            state_copy(c, L, E);
            located = 1;
        }
    }
    if (!located) {
        char why[300];
        snprintf(why, sizeof why, "%s", rc_errmsg(c));
        RC_ERR(&c->err, RC_ERR_CONVERGENCE,
               "not located to EPSS: the zero lies between two points %.3g apart (EPSS * |DS| "
               "= %.3g) at arclength %.6g..%.6g of the step (%s)",
               b.width, tol, fmin(b.sa, b.sb), fmax(b.sa, b.sb), why);
        /* the row: the last point before the zero (the bracket's start), so that it comes
         * before whatever else the step holds beyond */
        state_copy(c, L, b.A);
    }
    /* a user value or end point of the continued parameter: land on it exactly */
    if (pv && pv->col == RC_COL_PAR && pv->index == c->icp) {
        int st = land_on_value(c, pv, L);
        if (st < 0)
            return st;
        return st ? LOC_FAILED : LOC_OK;
    }
    return located ? LOC_OK : LOC_FAILED;
}

/* The distance to -1 of the nearest nontrivial multiplier of S. */
static double pd_dist(const rc_cont *c, const rc_state *S)
{
    int n = c->n;
    int skip = c->kind == RC_PROBLEM_AUTONOMOUS ? rc_floquet_trivial_index(n, S->mr, S->mi) : -1;
    return rc_floquet_dist_to(n, S->mr, S->mi, -1.0, skip);
}

/* The parity of the number of multipliers of S (the trivial one, for autonomous orbits the
 * one nearest +1, left out) with real part below -1, which is the PD test's sign (a complex
 * pair counts twice), when no multiplier lies within 2e-2 of -1 to make it rounding;
 * otherwise -1. (Real multipliers may come with imaginary parts of 1e-13 from the Floquet
 * solver, which this count ignores.) */
static int pd_parity(const rc_cont *c, const rc_state *S)
{
    int n = c->n;
    int skip = c->kind == RC_PROBLEM_AUTONOMOUS ? rc_floquet_trivial_index(n, S->mr, S->mi) : -1;
    if (!(pd_dist(c, S) >= 2e-2))
        return -1;
    int below = 0;
    for (int i = 0; i < n; i++)
        below += i != skip && S->mr[i] < -1;
    return below % 2;
}

/* Does a real multiplier cross -1 within the final bracket of a PD location (c->bra, c->brb):
 * the PD test's sign differs at its ends and is not rounding at either? Where the multiplier
 * changes fast along the branch (tor's orbits next to a homoclinic one: from -1e4 to +1e4
 * within 1e-10 of the parameter, next to a fold) a bracket EPSS * |DS| wide still spans much
 * of that, and the located point's nearest multiplier may lie 0.1 or 1 from -1; multipliers
 * are continuous along the branch and a real one cannot change sign other than through zero
 * (the monodromy matrix is regular) or a collision with another, so the crossing is real. */
static int pd_crosses(const rc_cont *c)
{
    int a = pd_parity(c, &c->bra), b = pd_parity(c, &c->brb);
    return a >= 0 && b >= 0 && a != b;
}

/* Is the located point what its test function says? Writes a note when not. */
static int confirm(rc_cont *c, int k, const rc_state *L, char *note, size_t len)
{
    int n = c->n, aut = c->kind == RC_PROBLEM_AUTONOMOUS;
    int skip = aut ? rc_floquet_trivial_index(n, L->mr, L->mi) : -1;
    int kend = TF_NFIXED + c->o.nuzr + c->o.nstop; /* a locus's own ends follow the STOPs */
    if (c->eql && k >= kend)
        return rc_eqlocus_confirm(c, k - kend, L, note, len);
    if (c->nlt > 0 && k >= kend)
        return rc_locus_end_confirm(c, k - kend, L, note, len);
    if (k == TF_LP && c->nlt > 0 && rc_locus_at_end(c, L)) {
        snprintf(note, len, "the turning point at the end of the locus is not an LP");
        return 0;
    }
    if (k == TF_LP && c->eql && rc_eqlocus_is_cusp(c, L)) {
        snprintf(note, len, "the turning point of the LP locus is its cusp (CP), not an LP");
        return 0;
    }
    if (k == TF_LP) {
        double ref = fmax(fabs(c->cur.tf[k]), fabs(c->nxt.tf[k]));
        double d;
        if (c->kind == RC_PROBLEM_EQUILIBRIUM) {
            d = INFINITY;
            for (int i = 0; i < n; i++)
                d = fmin(d, hypot(L->mr[i], L->mi[i]));
            d /= 1 + fabs(L->mr[0]);
        } else {
            d = rc_floquet_dist_to(n, L->mr, L->mi, 1.0, skip);
        }
        if (d < 1e-2 || fabs(L->tf[k]) < 0.05 * ref)
            return 1;
        snprintf(note, len, "fold candidate rejected: no multiplier at +1 (distance %.2g)", d);
        return 0;
    }
    if (k == TF_BP && c->kind != RC_PROBLEM_EQUILIBRIUM && c->ifold < 0) {
        /* a branch point of orbits has a (second, for autonomous ones) multiplier at +1; but
         * next to a fold of a strongly unstable orbit (tor's) that multiplier and the trivial
         * one form a near-Jordan pair, which the monodromy matrix resolves no better than to
         * sqrt(rounding * its condition): 1.137 at a branch point that mesh refinement
         * confirms with 1 - 3e-6. The determinant's value decides as well: at a branch point
         * it falls through zero (to about EPSS of its values at the step's ends once located),
         * whereas a sign that flips from rounding leaves it of their order */
        double d = rc_floquet_dist_to(n, L->mr, L->mi, 1.0, skip);
        double ref = c->cur.det_log, fl = fabs(tf_value(k, L, ref));
        double fe = fmax(fabs(tf_value(k, &c->cur, ref)), fabs(tf_value(k, &c->nxt, ref)));
        if (d < 2e-2 || fl <= sqrt(c->o.epss) * fe)
            return 1;
        snprintf(note, len,
                 "branch-point candidate rejected: the determinant changed sign but did not "
                 "fall through zero (%.2g of its value at the step's ends) and no %s"
                 "multiplier is at +1 (nearest at distance %.2g)",
                 fl / fe, aut ? "nontrivial " : "", d);
        return 0;
    }
    if (k == TF_PD) {
        /* the located point is one of the final bracket's ends or between them: where the
         * multiplier moves fast, the other end may hold it nearer -1 */
        double d = fmin(pd_dist(c, L), fmin(pd_dist(c, &c->bra), pd_dist(c, &c->brb)));
        if (d < 2e-2 || pd_crosses(c))
            return 1;
        snprintf(note, len, "period-doubling candidate rejected: nearest multiplier to -1 at "
                            "distance %.2g",
                 d);
        return 0;
    }
    if (k == TF_TR) {
        double d = INFINITY, ang = 0;
        if (rc_floquet_torus_pair(n, L->mr, L->mi, skip, &d, &ang) >= 0 && d < 2e-2 &&
            ang > 1e-2 && ang < kPi - 1e-2)
            return 1;
        snprintf(note, len, "torus candidate rejected (neutral saddle: no complex pair on the "
                            "unit circle)");
        return 0;
    }
    if (k == TF_HB) {
        double re = 0, im = 0;
        if (rc_floquet_hopf_pair(n, L->mr, L->mi, &re, &im) >= 0 && fabs(re) < 1e-2 * im)
            return 1;
        snprintf(note, len, "Hopf candidate rejected (neutral saddle: no complex pair on the "
                            "imaginary axis)");
        return 0;
    }
    return 1;
}

typedef struct located {
    int k, type;
    int ends; /* the branch ends here (besides STOP values): BT on an HB locus */
    rc_state S;
    char note[400];
} located;

/* room for one more located point (zeroed) */
static located *realloc_located(located **L, int *cap, int n)
{
    if (n < *cap)
        return *L;
    int nc = *cap ? 2 * *cap : 4;
    located *T = realloc(*L, sizeof *T * (size_t)nc);
    if (!T)
        return NULL;
    memset(T + *cap, 0, sizeof *T * (size_t)(nc - *cap));
    *L = T;
    *cap = nc;
    return T;
}

/* Locates test function k between A and B and appends the point to the list: located and
 * confirmed with its type, not located with its type + RC_PT_UNLOCATED and the reason,
 * rejected by the confirmation (an unlocated BP too) not at all, the reason appended to
 * `note`. Returns 0 or a fatal error. */
static int add_special(rc_cont *c, int k, const rc_state *A, double fa, const rc_state *B,
                       double fb, located **L, int *cap, int *nl, char *note, size_t notelen)
{
    if (!realloc_located(L, cap, *nl))
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    located *P = &(*L)[*nl];
    if (rc_state_alloc(c, &P->S)) {
        rc_state_free(&P->S);
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    }
    int st = locate_in(c, k, A, fa, B, fb, &P->S);
    if (st < 0) {
        rc_state_free(&P->S);
        return st;
    }
    P->k = k;
    P->type = tf_type(c, k);
    int kend = TF_NFIXED + c->o.nuzr + c->o.nstop; /* a locus's own ends follow the STOPs */
    P->ends = c->eql && k >= kend && rc_eqlocus_ends(c, k - kend);
    if (!confirm(c, k, &P->S, P->note, sizeof P->note) && (st != LOC_FAILED || k == TF_BP)) {
        /* the rejection is noted at the step's end */
        note_add(note, notelen, P->note);
        rc_state_free(&P->S);
        return 0;
    }
    if (st == LOC_FAILED) {
        snprintf(P->note, sizeof P->note, "%s %s", rc_point_type_str(P->type), rc_errmsg(c));
        P->type += RC_PT_UNLOCATED;
    } else if (k >= kend && c->eql) {
        rc_eqlocus_note(c, k - kend, &P->S, P->note, sizeof P->note);
    } else if (k >= kend) {
        snprintf(P->note, sizeof P->note, "%s", rc_locus_end_name(c, k - kend));
    } else {
        P->note[0] = 0;
        if (P->type == RC_PT_HB && c->hbl)
            rc_hopf_point_note(c, &P->S, P->note, sizeof P->note);
    }
    (*nl)++;
    return 0;
}

static int is_end(const located *P)
{
    return P->ends || P->type % RC_PT_UNLOCATED == RC_PT_EP;
}

/* Is P before Q along the step? */
static int before(const located *P, const located *Q)
{
    double a = fabs(P->S.s), b = fabs(Q->S.s);
    return a < b || (a == b && is_end(P) && !is_end(Q));
}

/* L[0..nl-1] in their order along the step (insertion sort by `before`): an end point first
 * among points at one place. */
static void sort_located(located *L, int nl)
{
    for (int i = 1; i < nl; i++)
        for (int j = i; j > 0 && before(&L[j], &L[j - 1]); j--) {
            located t = L[j];
            L[j] = L[j - 1];
            L[j - 1] = t;
        }
}

/* Two folds within the step leave the fold test with the same sign at both ends. The cubic
 * through the parameter's values and rates (the tangents' parameter components) at the ends
 * tells: when its rate changes sign twice within the step, p(s) probably turns twice there.
 * Noted, since such folds cannot be located from this step. */
static void note_fold_pair(rc_cont *c, char *note, size_t notelen)
{
    if (!(c->o.detect & (1u << RC_PT_LP)) || rc_coll_nq(c->coll) == 0)
        return;
    double dir = c->ds < 0 ? -1 : 1, ra = dir * c->cur.tf[TF_LP], rb = dir * c->nxt.tf[TF_LP];
    int ip = par_index(c);
    double dp = c->nxt.X[ip] - c->cur.X[ip], m = dp / fabs(c->ds);
    if (!(ra * rb > 0) || !isfinite(m))
        return;
    /* the rate along the step, sigma in [0, 1]: q = ra + b sigma + k sigma^2, mean m */
    double b = 6 * (m - ra) - 2 * (rb - ra), k = rb - ra - b;
    if (!(fabs(k) > 0))
        return;
    double sig = -b / (2 * k), qmin = ra + b * sig + k * sig * sig;
    if (!(sig > 0 && sig < 1 && qmin * ra < 0))
        return;
    size_t len = strlen(note);
    snprintf(note + len, notelen - len,
             "%sprobably two folds within this step (the parameter's rate, %.3g and %.3g at "
             "the ends, changes sign twice on the cubic through them): not located; a smaller "
             "DSMAX resolves them",
             len ? "; " : "", ra, rb);
}

/* Is the sign change of test function k between the values a and b rounding? The fold test
 * is the parameter component of the unit tangent: on a vertical branch (a family of orbits at
 * one parameter value) it is rounding noise, 1e-17, of either sign. A fold moves the parameter
 * by about |p'| |DS| / 2 within the step; with |p'| at most EPSS * EPSL at both ends that is
 * a fraction EPSS of the parameter's resolution by the corrector, EPSL: no fold that the
 * points could show. */
static int tf_noise(const rc_cont *c, int k, double a, double b)
{
    return k == TF_LP && fmax(fabs(a), fabs(b)) <= c->o.epss * c->o.epsl;
}

/* A branch point where the branch is tangent to parameter = const (the asymmetric branch of
 * a pitchfork, seen from it) zeroes both the fold test and the BP test. It is a branch point:
 * at a fold the bordered Jacobian is regular. The two located points are one when they cannot
 * be told apart: their parameters within the location tolerance tol = EPSS * |DS|, and their
 * places along the branch within sqrt(EPSS) * |DS|, which is where the parameter stays within
 * tol of a fold whose curvature the step control has kept below about 1 / |DS|. (Along the
 * branch the BP itself is located no better: next to a branch point the location's
 * hyperplanes meet both branches. A fold next to a distinct branch point, as tor's orbits
 * have them, is kept.) Such an LP is dropped from L, and the BP notes the fold. */
static void merge_fold_into_bp(rc_cont *c, located *L, int *nl)
{
    double tol = c->o.epss * fabs(c->ds), near = sqrt(c->o.epss) * fabs(c->ds);
    int ip = par_index(c);
    for (int i = 0; i < *nl; i++) {
        if (L[i].type != RC_PT_LP)
            continue;
        int bp = -1;
        for (int j = 0; j < *nl && bp < 0; j++) {
            if (L[j].type != RC_PT_BP || !(fabs(L[i].S.X[ip] - L[j].S.X[ip]) <= tol))
                continue;
            for (int m = 0; m < c->nX; m++)
                c->brd[m] = L[i].S.X[m] - L[j].S.X[m];
            if (sqrt(fabs(rc_cont_dot(c, c->brd, c->brd))) <= near)
                bp = j;
        }
        if (bp < 0)
            continue;
        size_t len = strlen(L[bp].note);
        snprintf(L[bp].note + len, sizeof L[bp].note - len,
                 "%sthe branch is tangent to %s = const here (its fold test changes sign too): "
                 "a branch point, not a fold",
                 len ? "; " : "", rc_system_par_name(c->sys, c->icp));
        rc_state_free(&L[i].S);
        for (int m = i + 1; m < *nl; m++)
            L[m - 1] = L[m];
        memset(&L[*nl - 1], 0, sizeof L[0]);
        (*nl)--;
        i--;
    }
}

/* ---- a pair of sign changes within one step ----
 * Two torus pairs that leave the unit circle within one step, a torus pair that leaves it and
 * comes back, or a real multiplier that passes -1 and returns, leave the TR or PD test with
 * the same sign at the step's ends: the two points are lost (two torus points 0.002 Hz apart
 * fell into one step of the bus's damper demo). The multipliers show it: the count outside
 * the circle changes by two pairs (two real ones for PD), or the one nearest the circle
 * approaches it and recedes, its distance from the circle predicted to pass zero inside the
 * step by the point before, the step's start and its end. The step is then sampled between
 * the crossings, or where the distance is smallest, until the test's sign differs there, and
 * both zeros are located in the two pieces. The steps themselves are not changed. */

/* the points tried per step, and the neighbourhood (a fraction of the step) in which the
 * parabola that decides hid_search's end is made */
enum { HID_SAMPLES = 8 };
static const double HID_LOCAL = 0.05;

/* log |mu_i| of S when test function k (TF_TR, TF_PD) watches its i-th multiplier, else NAN:
 * for TR a complex one at an angle that confirm accepts, for PD a real negative one (the
 * trivial multiplier of autonomous orbits, index skip, left out). */
static double hid_logmod(int k, const rc_state *S, int i, int skip)
{
    double m = hypot(S->mr[i], S->mi[i]), ang = atan2(fabs(S->mi[i]), S->mr[i]);
    int watched = k == TF_TR ? ang > 1e-2 && ang < kPi - 1e-2
                             : k == TF_PD && S->mr[i] < 0 && fabs(S->mi[i]) <= 1e-8 * m;
    return i != skip && watched && m > 0 ? log(m) : NAN;
}

static int hid_skip(const rc_cont *c, const rc_state *S)
{
    return c->kind == RC_PROBLEM_AUTONOMOUS ? rc_floquet_trivial_index(c->n, S->mr, S->mi) : -1;
}

/* The signed distance from the unit circle, log |mu| (> 0 outside), of the multiplier of S
 * that test function k watches (hid_logmod) and that lies nearest the circle; NAN when S has
 * none or k is another test. */
static double hid_signal(const rc_cont *c, int k, const rc_state *S)
{
    int skip = hid_skip(c, S);
    double best = NAN;
    for (int i = 0; i < c->n; i++) {
        double g = hid_logmod(k, S, i, skip);
        if (isfinite(g) && !(fabs(g) >= fabs(best)))
            best = g;
    }
    return best;
}

/* The number of the multipliers of S that test function k watches outside the unit circle
 * (*out), and the r-th largest log-modulus among the watched ones (r = 0 the largest; NAN
 * when fewer are watched). A quadratic count, for n of a few dozen at most. */
static double hid_ranked(const rc_cont *c, int k, const rc_state *S, int r, int *out)
{
    int skip = hid_skip(c, S);
    double v = NAN;
    *out = 0;
    for (int i = 0; i < c->n; i++) {
        double g = hid_logmod(k, S, i, skip);
        if (!isfinite(g))
            continue;
        *out += g > 0;
        int above = 0;
        for (int j = 0; j < c->n; j++) {
            double h = hid_logmod(k, S, j, skip);
            above += isfinite(h) && (h > g || (h == g && j < i));
        }
        if (above == r)
            v = g;
    }
    return v;
}

/* The parabola through (t[i], g[i]), i = 0, 1, 2 (distinct t): its vertex *tv, its value
 * there *qv and its second derivative's sign times sigma > 0 (a minimum of sigma g). Returns
 * 0 when it has no such minimum. */
static int hid_vertex(const double *t, const double *g, double sigma, double *tv, double *qv)
{
    double d01 = (g[1] - g[0]) / (t[1] - t[0]), d12 = (g[2] - g[1]) / (t[2] - t[1]);
    double a = (d12 - d01) / (t[2] - t[0]);
    if (!(sigma * a > 0) || !isfinite(a))
        return 0;
    *tv = 0.5 * (t[0] + t[1]) - d01 / (2 * a);
    *qv = g[0] + d01 * (*tv - t[0]) + a * (*tv - t[0]) * (*tv - t[1]);
    return isfinite(*tv) && isfinite(*qv);
}

/* Where, as a fraction t of the step, a hidden pair of zeros of the signal (g0 at t = -r, the
 * point before cur; g1 at cur, t = 0; g2 at nxt, t = 1; g1 and g2 of one sign sigma) should
 * be sought: the vertex of the parabola through the three when it lies inside the step and
 * below zero (times sigma); or, when the signal approached zero from g0 to g1 fast enough to
 * reach it within the step on that line but g2 is not past it, where that line meets its
 * mirror through g2 (a V-shaped turn). Returns 0 when neither predicts a zero. */
static int hid_suspect(double g0, double r, double g1, double g2, double *t)
{
    double sigma = g1 > 0 ? 1 : -1, tv, qv;
    const double tt[3] = {-r, 0, 1}, gg[3] = {g0, g1, g2};
    if (!(g1 * g2 > 0) || !isfinite(g0) || !(r > 0))
        return 0;
    if (hid_vertex(tt, gg, sigma, &tv, &qv) && tv > 0 && tv < 1 && sigma * qv < 0) {
        *t = tv;
        return 1;
    }
    double m = (g1 - g0) / r;
    if (!(sigma * m < 0 && sigma * (g1 + m) < 0))
        return 0;
    *t = fmin(0.95, fmax(0.05, (g2 - g1 + m) / (2 * m)));
    return 1;
}

/* The point at the fraction t of the step into M: probe's, on the hyperplane through the
 * interpolation between cur and nxt at t normal to the interpolation of their tangents (t is
 * the coordinate of the search: t = 0 and 1 give cur and nxt, and the points move smoothly
 * with it). Returns probe's status. */
static int hid_sample(rc_cont *c, int k, double t, rc_state *M)
{
    bracket b = {0, c->cur.tf[k], c->ds, c->nxt.tf[k], &c->bra, &c->brb, 0, 0, 0, 0};
    state_copy(c, b.A, &c->cur);
    state_copy(c, b.B, &c->nxt);
    bracket_width(c, &b);
    return probe(c, k, t * c->ds, &b, M, 0);
}

/* The next sample when the smallest of the ns + 1 sorted samples (t, g) is the end j (0 or
 * ns) of the step: the dip of a narrow V may lie between that end and its neighbour, the first
 * sample having landed on its far flank (the pair of test_pairs_within_one_step at 0.93 of a
 * step, sampled at 0.83). The parabola through the end and its two neighbours has its minimum
 * (times sigma) strictly between the end and its neighbour: *tn is that vertex, returns 1.
 * Returns 0 when it has none there, so that a signal that falls to the end and beyond (its
 * dip in the next step) gives up as before. */
static int hid_end_vertex(const double *t, const double *g, int ns, int j, double sigma,
                          double *tn)
{
    int e = j == 0 ? 0 : ns - 2; /* the first of the three samples at that end */
    double tv, qv;
    if (ns < 2 || !hid_vertex(t + e, g + e, sigma, &tv, &qv))
        return 0;
    double lo = j == 0 ? t[0] : t[ns - 1], hi = j == 0 ? t[1] : t[ns];
    if (!(tv > lo && tv < hi) || fmin(tv - lo, hi - tv) <= 1e-12)
        return 0;
    *tn = tv;
    return 1;
}

/* Seeks, from the fraction t0 of the step on, a point M inside the step where test function k
 * has the sign opposite to its sign at both ends, by sampling the signal (hid_signal) towards
 * its smallest value times the ends' sign sigma, up to HID_SAMPLES times. With the smallest
 * sample j and its neighbours: the vertex of their parabola when it predicts a zero; when it
 * predicts none but the neighbours are farther than HID_LOCAL, points HID_LOCAL / 2 (or half
 * the distance) on either side of j first, so that the parabola that decides is local (the
 * three-point parabola through distant points misjudges a narrow dip); the midpoint of the
 * wider side when the three have no minimum (a V-shaped dip). When the smallest value is at
 * an end of the step, the vertex between that end and its neighbour (hid_end_vertex). Gives
 * up when there is none or a local parabola predicts no zero. Returns 1 with M, 0
 * when none was found, < 0 on fatal errors. */
static int hid_search(rc_cont *c, int k, double t0, rc_state *M)
{
    double t[HID_SAMPLES + 2] = {0, 1}, g[HID_SAMPLES + 2];
    g[0] = hid_signal(c, k, &c->cur);
    g[1] = hid_signal(c, k, &c->nxt);
    double sigma = g[0] > 0 ? 1 : -1, tn = t0;
    for (int ns = 2; ns < HID_SAMPLES + 2; ns++) {
        int st = hid_sample(c, k, tn, M);
        if (st)
            return st < 0 ? st : 0;
        if (M->tf[k] * c->cur.tf[k] < 0)
            return 1;
        double gm = hid_signal(c, k, M);
        if (!isfinite(gm))
            return 0;
        int i = ns;
        for (; i > 0 && t[i - 1] > tn; i--) {
            t[i] = t[i - 1];
            g[i] = g[i - 1];
        }
        t[i] = tn;
        g[i] = gm;
        int j = 0; /* the smallest sample */
        for (int m = 1; m <= ns; m++)
            if (sigma * g[m] < sigma * g[j])
                j = m;
        if (j == 0 || j == ns) {
            if (!hid_end_vertex(t, g, ns, j, sigma, &tn))
                return 0;
            continue;
        }
        double tv, qv, left = t[j] - t[j - 1], right = t[j + 1] - t[j];
        double h = 0.5 * fmin(HID_LOCAL, fmin(left, right));
        if (!hid_vertex(t + j - 1, g + j - 1, sigma, &tv, &qv) || !(tv > t[j - 1] && tv < t[j + 1]))
            tn = right > left ? 0.5 * (t[j] + t[j + 1]) : 0.5 * (t[j - 1] + t[j]);
        else if (sigma * qv < 0)
            tn = tv;
        else if (right > HID_LOCAL)
            tn = t[j] + h;
        else if (left > HID_LOCAL)
            tn = t[j] - h;
        else
            return 0;
        if (fabs(tn - t[j]) <= 1e-12)
            return 0;
    }
    return 0;
}

/* Two or more multipliers that test function k watches cross the unit circle within the step
 * in the same direction (two torus pairs leave it), so that the count outside changes from n1
 * at cur to n2 at nxt by an even number and the test's sign does not: seeks a point M between
 * the crossings, first midway between the crossings that the ranked log-moduli interpolated
 * linearly between the ends predict, then by bisection of the part whose ends' counts are n1
 * and n2. Returns 1 with M, 0 when none was found within HID_SAMPLES points, < 0 on fatal
 * errors. */
static int hid_split(rc_cont *c, int k, int n1, int n2, rc_state *M)
{
    double t1 = 1, t2 = 0, lo = 0, hi = 1;
    int o;
    for (int r = n1 < n2 ? n1 : n2; r < (n1 < n2 ? n2 : n1); r++) {
        double ga = hid_ranked(c, k, &c->cur, r, &o), gb = hid_ranked(c, k, &c->nxt, r, &o);
        double t = ga / (ga - gb);
        if (ga * gb < 0 && t > 0 && t < 1) {
            t1 = fmin(t1, t);
            t2 = fmax(t2, t);
        }
    }
    double tn = t1 <= t2 ? 0.5 * (t1 + t2) : 0.5;
    for (int it = 0; it < HID_SAMPLES; it++) {
        int st = hid_sample(c, k, tn, M);
        if (st)
            return st < 0 ? st : 0;
        if (M->tf[k] * c->cur.tf[k] < 0)
            return 1;
        hid_ranked(c, k, M, 0, &o);
        if (o == n1)
            lo = tn;
        else if (o == n2)
            hi = tn;
        else
            return 0;
        tn = 0.5 * (lo + hi);
    }
    return 0;
}

/* Both zeros of test function k within the step, with c->loc a point of the other sign
 * between them: located in the two pieces and appended as add_special does. */
static int hid_add_pair(rc_cont *c, int k, located **L, int *cap, int *nl, char *note,
                        size_t notelen)
{
    double a = c->cur.tf[k], fm = c->loc.tf[k], b = c->nxt.tf[k];
    int st = add_special(c, k, &c->cur, a, &c->loc, fm, L, cap, nl, note, notelen);
    return st ? st : add_special(c, k, &c->loc, fm, &c->nxt, b, L, cap, nl, note, notelen);
}

/* A hidden pair of zeros of test function k (TF_TR, TF_PD) within the step: when the signals
 * of the point before cur, cur and nxt predict one (hid_suspect) and a point of the other
 * sign is found inside the step, both zeros are located and appended to the list as
 * add_special does. Returns 0 or a fatal error. */
static int hidden_pair(rc_cont *c, int k, located **L, int *cap, int *nl, char *note,
                       size_t notelen)
{
    double a = c->cur.tf[k], b = c->nxt.tf[k], t0;
    if ((k != TF_TR && k != TF_PD) || c->kind == RC_PROBLEM_EQUILIBRIUM || c->nl2 > 0 ||
        !(a * b > 0))
        return 0;
    int n1, n2;
    hid_ranked(c, k, &c->cur, 0, &n1);
    hid_ranked(c, k, &c->nxt, 0, &n2);
    if (abs(n2 - n1) >= (k == TF_TR ? 4 : 2)) { /* two pairs, or two real multipliers */
        int st = hid_split(c, k, n1, n2, &c->loc);
        return st <= 0 ? st : hid_add_pair(c, k, L, cap, nl, note, notelen);
    }
    if (c->steps == 0 || c->hid_step != c->steps)
        return 0;
    double g0 = c->hid_g[k == TF_PD], g1 = hid_signal(c, k, &c->cur);
    if (!hid_suspect(g0, c->hid_h / fabs(c->ds), g1, hid_signal(c, k, &c->nxt), &t0))
        return 0;
    int st = hid_search(c, k, t0, &c->loc);
    return st <= 0 ? st : hid_add_pair(c, k, L, cap, nl, note, notelen);
}

/* Keeps cur's signals for the next step's hidden_pair (cur is then the point before). */
static void hid_remember(rc_cont *c)
{
    c->hid_g[0] = hid_signal(c, TF_TR, &c->cur);
    c->hid_g[1] = hid_signal(c, TF_PD, &c->cur);
    c->hid_h = fabs(c->ds);
    c->hid_step = c->steps + 1;
}

/* The value a of test function k at the start of the first step from a point of a locus of
 * k's kind (c->start_zero), b its value at the step's end. The start is a zero of k to the
 * locus's accuracy, and the sign of its rounding-level value decides whether the step's
 * crossing is seen: a value within START_ZERO_REL of b's magnitude with b's sign is taken
 * with the opposite sign, so that the point is located at the start, as the locus put it
 * there. Any other value, and every other test function, is returned as it is. */
#define START_ZERO_REL 1e-6
static double start_value(const rc_cont *c, int k, double a, double b)
{
    if (c->steps != 0 || k != c->start_zero - 1 || !(fabs(a) <= START_ZERO_REL * fabs(b)) ||
        a * b < 0)
        return a;
    return a == 0 ? -copysign(DBL_MIN, b) : -a;
}

/* Reports the located points L[0..*nl) of a step: a fold that is a branch point merged into
 * it, then in their order along the step. A STOP value or STOP = TYPEn, or a point located
 * before (the branch would go round again), ends the branch there: c->cur becomes that point,
 * c->done is set, and the points after it are not reported; `note` (the step's) goes with an
 * end that has no note of its own. Returns 0, RC_DONE when the branch ended, RC_STOPPED when
 * the point callback asked to stop, RC_ENDED_MX when a report failed (the step then ends the
 * branch with an MX row and the reason), or a fatal status. */
static int report_located(rc_cont *c, located *L, int *nl, const char *note)
{
    merge_fold_into_bp(c, L, nl);
    sort_located(L, *nl);
    for (int i = 0; i < *nl; i++) {
        /* the branch ends at a STOP: the step's notes go with it */
        char tstop[128];
        int nth = rc_columns_type_stop(c, L[i].type, tstop, sizeof tstop);
        /* a point located before: the branch would go round or back again */
        if (!nth && !is_end(&L[i]))
            nth = rc_cont_retrace_seen(c, &L[i].S, L[i].type, tstop, sizeof tstop);
        const char *why = (is_end(&L[i]) || nth) && !L[i].note[0] ? note : L[i].note;
        char both[1024];
        if (nth) {
            snprintf(both, sizeof both, "%s%s%s", tstop, why[0] ? "; " : "", why);
            why = both;
        }
        int st = rc_cont_report(c, &L[i].S, L[i].type, why);
        if (st == RC_STOPPED)
            return st;
        if (st) { /* a report that failed (1) is not the end of the branch (RC_DONE, also 1) */
            rc_error_prefix(&c->err, "the %s located in this step: ",
                            rc_point_type_str(L[i].type));
            return st > 0 ? RC_ENDED_MX : st;
        }
        if (is_end(&L[i]) || nth) {
            /* a STOP value or STOP = TYPEn: the branch ends here */
            state_copy(c, &c->cur, &L[i].S);
            c->arclength += fabs(L[i].S.s);
            c->done = 1;
            return RC_DONE;
        }
    }
    return 0;
}

/* Finds, confirms, sorts and reports the special points between cur and nxt, in their order
 * along the step; a STOP ends the branch there, and what lies beyond it is not reported.
 * Rejected candidates are described in `note` (for the step's end point). Returns 0, RC_DONE
 * when a STOP point ended the branch, RC_STOPPED, RC_ENDED_MX when a report failed, or a
 * fatal error. */
static int specials(rc_cont *c, char *note, size_t notelen)
{
    int cap = 0, nl = 0, ret = 0;
    located *L = NULL;
    note_fold_pair(c, note, notelen);
    /* a step with an end whose multipliers are not trusted labels no PD or TR (BPs are the
     * determinant's: at a BP next to a fold the trivial multiplier and the critical one form a
     * near-Jordan pair, both off +1) */
    int guard = c->mguard || mult_untrusted(c, &c->nxt);
    for (int k = 0; k < c->ntf && !ret; k++) {
        double b = c->nxt.tf[k], a = start_value(c, k, c->cur.tf[k], b);
        if (guard && (k == TF_PD || k == TF_TR))
            continue;
        if (isfinite(a) && isfinite(b) && a * b < 0 && !tf_noise(c, k, a, b))
            ret = add_special(c, k, &c->cur, a, &c->nxt, b, &L, &cap, &nl, note, notelen);
        else
            ret = hidden_pair(c, k, &L, &cap, &nl, note, notelen);
    }
    /* A user value or end point close to a fold can be crossed twice within the step over
     * the fold: no sign change at the ends, but one at the located fold. */
    int nlp = nl;
    for (int i = 0; i < nlp && !ret; i++) {
        if (L[i].k != TF_LP || rc_point_type_unlocated(L[i].type))
            continue;
        for (int k = TF_NFIXED; k < c->ntf && !ret; k++) {
            double fa = c->cur.tf[k], fb = c->nxt.tf[k], fl = L[i].S.tf[k];
            if (!(isfinite(fa) && isfinite(fb) && isfinite(fl)) || fa * fb < 0 ||
                !(fa * fl < 0))
                continue;
            /* L may move when the list grows: the fold is copied first */
            state_copy(c, &c->loc, &L[i].S);
            ret = add_special(c, k, &c->cur, fa, &c->loc, fl, &L, &cap, &nl, note, notelen);
            if (!ret)
                ret = add_special(c, k, &c->loc, fl, &c->nxt, fb, &L, &cap, &nl, note, notelen);
        }
    }
    if (!ret)
        ret = report_located(c, L, &nl, note);
    if (!ret)
        hid_remember(c);
    for (int i = 0; i < cap; i++)
        rc_state_free(&L[i].S);
    free(L);
    return ret;
}

/* Is monitor k a column of an output's own scale (its max, min, rms or wrms)? The system's
 * measures (crest factors, ratios, counts) and user columns have no scale the control could
 * derive a tolerance from: a crest factor of an output that is zero is rounding noise of
 * order one. */
static int curve_watches(const rc_monitor *m, int k)
{
    static const char *const kinds[] = {"max(", "min(", "rms(", "wrms("};
    const char *name = rc_monitor_name(m, k);
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
        if (!strncmp(name, kinds[i], strlen(kinds[i])))
            return 1;
    return 0;
}

int rc_cont_curve_alloc(rc_cont *c)
{
    rc_cont_curve_free(c);
    int nmon = rc_monitor_count(c->mon), nw = 0;
    c->cvmon = rc_calloc((size_t)nmon + 1, sizeof(int));
    if (!c->cvmon)
        return -1;
    for (int k = 0; k < nmon; k++)
        if (curve_watches(c->mon, k))
            c->cvmon[nw++] = k;
    c->ncvmon = nw;
    c->ncv = c->npar + 2 + nw;
    size_t n = (size_t)c->ncv;
    c->cvy = rc_calloc(3 * n, sizeof(double));
    c->cvmin = rc_calloc(n, sizeof(double));
    c->cvmax = rc_calloc(n, sizeof(double));
    c->cvabs = rc_calloc(n, sizeof(double));
    if (!c->cvy || !c->cvmin || !c->cvmax || !c->cvabs)
        return -1;
    for (size_t j = 0; j < n; j++) {
        c->cvmin[j] = HUGE_VAL;
        c->cvmax[j] = -HUGE_VAL;
    }
    c->cvhave = 0;
    return 0;
}

void rc_cont_curve_free(rc_cont *c)
{
    free(c->cvy);
    free(c->cvmin);
    free(c->cvmax);
    free(c->cvabs);
    free(c->cvmon);
    c->cvy = c->cvmin = c->cvmax = c->cvabs = NULL;
    c->cvmon = NULL;
    c->ncv = c->ncvmon = c->cvhave = 0;
}

/* The watched columns of the point X into row r of the history (0: the point before cur, 1:
 * cur, 2: the candidate): every parameter, L2, the outputs' monitors (curve_watches) and, for autonomous orbits, the
 * period (a forced orbit's is a function of the parameter, no property of the branch). The
 * solution and monitors stay in c->sol, c->monv and c->l2 for the point's report
 * (c->mon_ready). 0, or 1 when a monitor could not be evaluated (the report meets the same
 * failure and says why). */
static int curve_columns(rc_cont *c, const double *X, int r)
{
    c->mon_ready = NULL;
    c->cvcand = 0;
    if (rc_coll_to_sol(c->coll, X, c->sol) ||
        rc_monitor_eval_sol(c->mon, c->sol, c->monv, &c->l2))
        return 1;
    c->mon_ready = X;
    c->cvcand = r == 2;
    double *y = c->cvy + (size_t)r * (size_t)c->ncv;
    memcpy(y, c->sol->par, sizeof(double) * (size_t)c->npar);
    y[c->npar] = c->l2;
    for (int k = 0; k < c->ncvmon; k++)
        y[c->npar + 1 + k] = c->monv[c->cvmon[k]];
    y[c->npar + 1 + c->ncvmon] = c->kind == RC_PROBLEM_AUTONOMOUS ? c->sol->period : 0;
    return 0;
}

/* Row r of the history into the extents of the columns so far. */
static void curve_extend(rc_cont *c, int r)
{
    const double *y = c->cvy + (size_t)r * (size_t)c->ncv;
    for (int j = 0; j < c->ncv; j++) {
        c->cvmin[j] = fmin(c->cvmin[j], y[j]);
        c->cvmax[j] = fmax(c->cvmax[j], y[j]);
        c->cvabs[j] = fmax(c->cvabs[j], fabs(y[j]));
    }
}

/* The drawn curve's deviation on the step of arclength h1 into the candidate (row 2), in units
 * of its tolerance, the largest over the watched columns: the chord between two points of a
 * curve y(s) deviates from it by h1^2 |y''| / 8, y'' the second divided difference through
 * the last three points. The tolerance of a column is CURVE_TOL times its scale, the larger of
 * its range so far (the final range is larger: the test is conservative) and its largest
 * magnitude so far (the range of the first points is no scale), plus the corrector's
 * resolution of it, 10 EPSU (1 + |y|), under which a difference is rounding. 0 while the
 * history has fewer than two points. */
static double curve_ratio(const rc_cont *c, double h1)
{
    double h0 = c->cvh0;
    if (c->cvhave < 2 || !(h1 > 0) || !(h0 > 0))
        return 0;
    const double *y0 = c->cvy, *y1 = y0 + c->ncv, *y2 = y1 + c->ncv;
    double worst = 0;
    for (int j = 0; j < c->ncv; j++) {
        double d2 = 2 * ((y2[j] - y1[j]) / h1 - (y1[j] - y0[j]) / h0) / (h0 + h1);
        double ab = fmax(c->cvabs[j], fabs(y2[j]));
        double range = fmax(c->cvmax[j], y2[j]) - fmin(c->cvmin[j], y2[j]);
        double tol = c->o.curve_tol * fmax(range, ab) + 10 * c->o.epsu * (1 + ab);
        double dev = h1 * h1 * fabs(d2) / 8;
        if (isfinite(dev))
            worst = fmax(worst, dev / tol);
    }
    return worst;
}

/* The largest turn of the tangent per step the curve control allows: a chord of an arc of
 * radius R that turns by theta deviates from it by R theta^2 / 8, CURVE_TOL when R is the
 * branch's unit of length. */
static double curve_max_turn(const rc_cont *c) { return sqrt(8 * c->o.curve_tol); }

/* A step is retried when its deviation exceeds this many tolerances (the three-point estimate
 * of y'' lags behind a peak: a sharp resonance, tests/test_cont.c, is cut by 3.3 % of its range
 * with 4, 1.4 % with 2, at the same number of points), at most CURVE_REJECT_MAX times. */
#define CURVE_REJECT_RATIO 2.0
enum { CURVE_REJECT_MAX = 4 };

/* After the corrector converged the candidate c->nxt at the step c->ds: the candidate's
 * columns (row 2, reused by its report) and the step's verdict. Returns 1 with *a the
 * arclength of the retry when the drawn curve deviates on this step by more than
 * CURVE_REJECT_RATIO times its tolerance, else 0. A candidate whose
 * columns cannot be evaluated is accepted (its report ends the branch with the reason). */
static int curve_reject(rc_cont *c, int tries, double *a)
{
    if (!(c->o.curve_tol > 0) || c->cvhave < 1)
        return 0;
    if (curve_columns(c, c->nxt.X, 2))
        return 0;
    double h1 = fabs(c->ds), r = curve_ratio(c, h1);
    if (!(r > CURVE_REJECT_RATIO) || tries >= CURVE_REJECT_MAX || !(h1 / 2 >= c->o.dsmin))
        return 0;
    *a = fmax(fmin(0.9 * h1 / sqrt(r), h1 / 2), fmax(h1 / 8, c->o.dsmin));
    return 1;
}

/* The next step from the iterations the last point took (a chord iteration more than
 * Newton's is the norm), AUTO's rule (IADS): twice the step after at most two iterations,
 * 1.3 times after three, half near ITNW. A point that needed the corrector's Newton fallback
 * counts its first pass's ITNW iterations too, so the step shrinks. With CURVE_TOL the step
 * is also at most the one at which the drawn curve meets its tolerance (ratio: curve_ratio
 * of the step just taken; the deviation grows as the square of the step) and at which the tangent
 * turns by at most curve_max_turn (cosang: the cosine of its turn on the last step). DSMAX
 * and DSMIN bound the result. */
static void adapt_step(rc_cont *c, double cosang, double ratio)
{
    int it = c->cur.iters - (c->o.chord ? 1 : 0);
    double fac = 1, h = fabs(c->ds);
    if (it <= 2)
        fac = 2;
    else if (it <= 3)
        fac = 1.3;
    else if (it >= c->o.itnw - 1)
        fac = 0.5;
    double a = fmin(h * fac, c->o.dsmax);
    if (c->o.curve_tol > 0) {
        if (ratio > 0)
            a = fmin(a, 0.9 * h / sqrt(ratio));
        double turn = acos(fmax(-1.0, fmin(1.0, cosang)));
        if (turn > 0)
            a = fmin(a, h * curve_max_turn(c) / turn);
    }
    a = fmax(a, c->o.dsmin);
    c->ds = c->ds < 0 ? -a : a;
}

/* The accepted step's candidate (row 2) becomes cur (row 1), cur the point before it. */
static void curve_advance(rc_cont *c)
{
    if (!(c->o.curve_tol > 0))
        return;
    if (c->cvhave < 1 || !c->cvcand) {
        c->cvhave = 0; /* the candidate's columns are unknown: start the history again */
        return;
    }
    size_t n = (size_t)c->ncv;
    memmove(c->cvy, c->cvy + n, 2 * n * sizeof(double));
    curve_extend(c, 1);
    c->cvh0 = fabs(c->ds);
    c->cvhave = 2;
}

/* NTST for the next mesh: with MESH_TOL, enough intervals for the error estimate err to meet
 * it (the error scales like h^(NCOL+1)), fewer when far below it, within NTST .. NTST_MAX. */
static int next_ntst(const rc_cont *c, int ntst, int ncol, double err)
{
    if (!(c->o.mesh_tol > 0))
        return ntst;
    int ntst_new = ntst;
    if (err > c->o.mesh_tol)
        ntst_new = (int)ceil(ntst * pow(err / c->o.mesh_tol, 1.0 / (ncol + 1)) * 1.15);
    else if (err < c->o.mesh_tol / 64 && ntst > c->o.ntst)
        ntst_new = (int)(ntst * 0.75);
    if (ntst_new > c->o.ntst_max)
        ntst_new = c->o.ntst_max;
    if (ntst_new < c->o.ntst)
        ntst_new = c->o.ntst;
    return ntst_new;
}

/* After the mesh adaptation at the current point P (c->cur, re-converged on the new mesh
 * from Xa = P along dira = its tangent): the fold, branch-point, period-doubling and torus
 * tests whose sign the new discretization changed at P (`old`, P's values on the old mesh, the
 * ones its step compared). The zero of such a test lies within the change of discretization
 * of P, behind it on the new mesh: the step that ended at P saw the old sign at both ends, and
 * the next one starts from the new sign, so neither would report it. It is sought between P
 * and a point Q behind it on the new mesh (a step back of |ds|/16, ds the next step's, doubled
 * up to |ds|, until Q has the old sign of one of them), located as within a step from Q to P
 * and reported after P as a step's points are (report_located: a STOP = TYPEn counts it), with
 * a note; its arclength is its own, a little less than P's. A test without the old sign at Q
 * is reported at P, unlocated, with the reason; a candidate the confirmation rejects is not
 * reported. Returns 0 (c->done set when a STOP ended the branch at such a point),
 * RC_STOPPED, RC_ENDED_MX when a report failed, or a fatal status. */
static int remesh_specials(rc_cont *c, const double *old, int ntst_old)
{
    int flip[TF_HB] = {0}, any = 0;
    int guard = c->mguard || mult_untrusted(c, &c->cur);
    for (int k = TF_LP; k < TF_HB; k++) {
        double a = old[k], b = c->cur.tf[k];
        flip[k] = (c->o.detect & (1u << tf_type(c, k))) && isfinite(a) && isfinite(b) &&
                  a * b < 0 && !tf_noise(c, k, a, b) && !(guard && (k == TF_PD || k == TF_TR));
        any |= flip[k];
    }
    if (!any)
        return 0;
    double ds = c->ds, dir = ds < 0 ? -1 : 1, hmax = fabs(ds), h = hmax / 16, arc = c->arclength;
    rc_state *P = &c->cur, *Q = &c->nxt;
    int found = 0, failed = 0, st = 0;
    for (; h <= hmax * (1 + 1e-12) && !found; h *= 2) {
        if ((st = point_at(c, -dir * h, Q)) < 0)
            return st;
        if (st > 0) { /* no point there: the tests are reported at P, unlocated */
            st = 0;
            failed = 1;
            break;
        }
        for (int k = TF_LP; k < TF_HB; k++)
            found |= flip[k] && Q->tf[k] * old[k] > 0;
        if (found)
            break;
    }
    const char *why = failed  ? "not located (no point behind it converged)"
                      : found ? "not located (the point behind it that has another test's old "
                                "sign does not have this one's)"
                              : "not located (no point within the step size behind it has the "
                                "old sign)";
    char note[200];
    int cap = 0, nl = 0;
    located *L = NULL;
    if (found) {
        /* the step from Q to P: Q at 0, P at h along the direction of travel */
        memcpy(c->Xa, Q->X, sizeof(double) * (size_t)c->nX);
        Q->s = 0;
        P->s = dir * h;
        c->ds = dir * h;
        c->arclength = arc - h;
    }
    for (int k = TF_LP; k < TF_HB && !st; k++) {
        if (!flip[k])
            continue;
        snprintf(note, sizeof note,
                 "the mesh adaptation at point %d (NTST %d to %d) changed the sign of the %s "
                 "test there",
                 c->pt, ntst_old, rc_coll_ntst(c->coll), rc_point_type_str(tf_type(c, k)));
        if (found && Q->tf[k] * old[k] > 0) {
            int n0 = nl;
            st = add_special(c, k, Q, Q->tf[k], P, P->tf[k], &L, &cap, &nl, note, sizeof note);
            if (!st && nl > n0)
                note_add(L[n0].note, sizeof L[n0].note, note);
        } else if (realloc_located(&L, &cap, nl) && !rc_state_alloc(c, &L[nl].S)) {
            state_copy(c, &L[nl].S, P);
            L[nl].k = k;
            L[nl].type = tf_type(c, k) + RC_PT_UNLOCATED;
            snprintf(L[nl].note, sizeof L[nl].note, "%s", note);
            note_add(L[nl].note, sizeof L[nl].note, why);
            nl++;
        } else {
            st = RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
        }
    }
    if (!st)
        st = report_located(c, L, &nl, "");
    c->ds = ds;
    if (c->done) { /* a STOP at one of them: the branch ended there (c->cur) */
        st = 0;
    } else { /* back to P as the next step's base */
        c->arclength = arc;
        P->s = 0;
        memcpy(c->Xa, P->X, sizeof(double) * (size_t)c->nX);
    }
    for (int i = 0; i < cap; i++)
        rc_state_free(&L[i].S);
    free(L);
    return st;
}

/* Mesh adaptation: the current point, whose error estimate is err, moves to the mesh that
 * equidistributes its error density (with MESH_TOL, over a new NTST). Everything the next step
 * derives from the point moves with it: the orbit and the tangent are interpolated as
 * functions of tau (rc_coll_remesh, in place with the same NTST, into the new engine's point
 * otherwise), the inner product's quadrature weights are the new mesh's (set_phase_ref
 * rebuilds the phase reference and the borders from them), the tangent is renormalized in
 * that inner product, and the secant's previous point, which lives on the old mesh, is
 * dropped. With the same NTST nothing is allocated. */
static int adapt_mesh(rc_cont *c, double err)
{
    if (c->kind == RC_PROBLEM_EQUILIBRIUM)
        return 0;
    rc_coll *co = c->coll;
    int ntst = rc_coll_ntst(co), ncol = rc_coll_ncol(co);
    int ntst_new = next_ntst(c, ntst, ncol, err), iters = c->cur.iters, st = 0;
    double told[TF_HB];
    memcpy(told, c->cur.tf, sizeof told);
    int same = ntst_new == ntst;
    double *mesh = same ? c->mesh_new : malloc(sizeof(double) * (size_t)(ntst_new + 1));
    double *X = c->cur.X, *Xdot = c->cur.Xdot; /* the old engine's, until remeshed */
    c->have_prev = 0;
    c->since_adapt = 0;
    if (!mesh)
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    if (rc_coll_adapted_mesh(co, X, ntst_new, mesh, NULL)) {
        if (!same) /* the engine is still the old one */
            free(mesh);
        return rc_error_copy(&c->err, (const rc_error *)co);
    }
    if (!same) {
        /* a new engine: the old discretization and point stay out of its teardown until the
         * point is interpolated into the new one */
        c->coll = NULL;
        c->cur.X = c->cur.Xdot = NULL;
        if ((st = rc_cont_engine(c, ntst_new, ncol, rc_coll_mult(co))))
            goto out;
    }
    if (rc_coll_remesh(co, X, Xdot, c->coll, mesh, c->cur.X, c->cur.Xdot)) {
        st = rc_error_copy(&c->err, (const rc_error *)co);
        goto out;
    }
    if ((st = rc_cont_set_mesh(c, mesh)))
        goto out;
    rc_cont_normalize(c, c->cur.Xdot);
    if (!same) {
        /* a new discretization: converge the point on it (its test functions, the BP sign
         * above all, must come from the new one) */
        memcpy(c->Xa, c->cur.X, sizeof(double) * (size_t)c->nX);
        memcpy(c->dira, c->cur.Xdot, sizeof(double) * (size_t)c->nX);
        set_phase_ref(c);
        if (!(st = point_at(c, 0.0, &c->cur)))
            c->cur.iters = iters;
        if (!st)
            st = remesh_specials(c, told, ntst);
    }
    /* with the same NTST the interpolated point is the next step's base: its corrector
     * converges the new point on the new mesh, which saves a factorization here */
out:
    if (!same) {
        free(mesh);
        rc_coll_free(co);
        free(X);
        free(Xdot);
    }
    return st;
}

int rc_cont_step(rc_cont *c)
{
    if (!c || !c->started)
        return c ? RC_ERR(&c->err, RC_ERR_STATE, "rc_cont_start first") : RC_ERR_ARG;
    if (c->done)
        return c->ended_mx ? RC_ENDED_MX : RC_DONE;
    if (c->icp < 0 || c->o.nmx == 0) {
        c->done = 1;
        return RC_DONE;
    }
    int nX = c->nX;
    memcpy(c->Xa, c->cur.X, sizeof(double) * (size_t)nX);
    rc_cont_arclength_ref(c);
    if (c->o.predictor == RC_PRED_SECANT && c->have_prev) {
        for (int i = 0; i < nX; i++)
            c->dira[i] = c->cur.X[i] - c->Xprev[i];
        rc_cont_normalize(c, c->dira);
    } else {
        memcpy(c->dira, c->cur.Xdot, sizeof(double) * (size_t)nX);
        if (c->osc) /* normalized against the reference of the step before */
            rc_cont_normalize(c, c->dira);
    }
    /* the curve control's history starts at cur */
    if (c->o.curve_tol > 0 && c->cvhave == 0 && !curve_columns(c, c->cur.X, 1)) {
        curve_extend(c, 1);
        c->cvhave = 1;
    }
    char why[512];
    double cosang = 1, h0 = prev_behind(c);
    for (int tries = 0;; tries++) {
        c->mon_ready = NULL;
        c->cvcand = 0;
        set_phase_ref(c);
        int st = h0 > 0 ? point_quadratic(c, c->ds, h0, &c->nxt) : point_at(c, c->ds, &c->nxt);
        if (st < 0)
            return end_mx(c, rc_errmsg(c));
        if (st == 0) {
            /* the border row gives <Xdot, dira> > 0; a solve that loses that sign (an
             * ill-conditioned system at DSMIN, where the turn check below is off) must not
             * reverse the branch at a regular point */
            orient_tangent(c, &c->nxt);
            cosang = rc_cont_dot(c, c->cur.Xdot, c->nxt.Xdot);
            if (cosang < 0.5 && fabs(c->ds) > 4 * c->o.dsmin) {
                RC_ERR(&c->err, RC_ERR_CONVERGENCE,
                       "step rejected: the tangent turned by %.0f degrees",
                       acos(fmax(-1.0, fmin(1.0, cosang))) * 180 / kPi);
                st = 1;
            } else if (orientation_reversed(c, &c->nxt) && fabs(c->ds) > 4 * c->o.dsmin) {
                RC_ERR(&c->err, RC_ERR_CONVERGENCE,
                       "step rejected: the orientation of the branch reversed (the corrector "
                       "reached another arm of a fold)");
                st = 1;
            }
        }
        double a;
        if (st == 0 && curve_reject(c, tries, &a)) {
            c->ds = c->ds < 0 ? -a : a;
            continue;
        }
        if (st == 0)
            break;
        snprintf(why, sizeof why, "%s", rc_errmsg(c));
        a = fabs(c->ds) / 2;
        if (a < c->o.dsmin) {
            char msg[700];
            snprintf(msg, sizeof msg, "no convergence with the step at DSMIN = %g: %s",
                     c->o.dsmin, why);
            return end_mx(c, msg);
        }
        c->ds = c->ds < 0 ? -a : a;
    }
    c->first_step_ref = 0;
    char note[512] = "";
    int st = specials(c, note, sizeof note);
    c->start_zero = 0;
    if (st == RC_DONE || st == RC_STOPPED)
        return st;
    if (st < 0)
        return end_mx(c, rc_errmsg(c));
    if (st > 0)
        return end_mx(c, rc_errmsg(c));
    memcpy(c->Xprev, c->cur.X, sizeof(double) * (size_t)nX);
    c->have_prev = 1;
    rc_state t = c->cur;
    c->cur = c->nxt;
    c->nxt = t;
    c->cur.s = 0;
    c->arclength += fabs(c->ds);
    c->steps++;
    int type = c->steps >= c->o.nmx ? RC_PT_EP : RC_PT_NONE;
    double ratio = c->cvcand ? curve_ratio(c, fabs(c->ds)) : 0;
    st = rc_cont_report(c, &c->cur, type, note);
    if (st == RC_STOPPED)
        return st;
    if (st)
        return end_mx(c, rc_errmsg(c));
    if (type == RC_PT_EP) {
        c->done = 1;
        return RC_DONE;
    }
    curve_advance(c);
    adapt_step(c, cosang, ratio);
    /* the accuracy guard: a point above MESH_TOL is adapted at once, not IAD steps later */
    double err = c->report_err; /* cur's, from its report just above */
    int refine = err > c->o.mesh_tol && can_refine(c);
    if (c->o.iad > 0 && (++c->since_adapt >= c->o.iad || refine)) {
        st = adapt_mesh(c, err);
        if (c->done) /* a STOP at a point located after the adaptation */
            return RC_DONE;
        if (st == RC_STOPPED)
            return st;
        if (st)
            return end_mx(c, rc_errmsg(c));
    }
    return RC_OK;
}

int rc_cont_run(rc_cont *c)
{
    int st = rc_cont_start(c);
    while (st == RC_OK)
        st = rc_cont_step(c);
    return st;
}
