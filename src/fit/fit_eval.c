/* fit — evaluation: normalized coordinates, mode matching, the periodic responses and damper
 * forces of the targets, residuals. */
#include "fit_impl.h"

/* ---------------------------------------------------------------------------------------------
 * parameters: normalized coordinates
 * ------------------------------------------------------------------------------------------- */
double rc_fit_to_x(const rc_fit_param *q, double th)
{
    if (q->log)
        return log(th / q->lower) / log(q->upper / q->lower);
    return (th - q->lower) / (q->upper - q->lower);
}

double rc_fit_from_x(const rc_fit_param *q, double x)
{
    if (q->log)
        return q->lower * exp(x * log(q->upper / q->lower));
    return q->lower + x * (q->upper - q->lower);
}

/* the full parameter vector for normalized x */
void rc_fit_fill_pars(const rc_fit *f, const double *x, double *p)
{
    memcpy(p, f->p0, sizeof(double) * (size_t)f->npar);
    for (int i = 0; i < f->nfree; i++) {
        const rc_fit_param *q = &f->fp[i];
        double th = rc_fit_from_x(q, x[i]);
        /* exact at the bounds and at the start (no round trip through exp/log) */
        if (x[i] <= 0)
            th = q->lower;
        else if (x[i] >= 1)
            th = q->upper;
        p[q->par] = th;
        for (int k = 0; k < q->ntied; k++)
            p[q->tied[k]] = q->start != 0 ? q->tied_start[k] * (th / q->start) : q->tied_start[k];
    }
}

/* ---------------------------------------------------------------------------------------------
 * model evaluation
 * ------------------------------------------------------------------------------------------- */
void rc_fit_describe_pars(const rc_fit *f, const double *p, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int i = 0; i < f->nfree && k < len; i++)
        k += (size_t)snprintf(buf + k, len - k, "%s%s = %.9g", i ? ", " : "", f->fp[i].name,
                              p[f->fp[i].par]);
}

/* one-to-one assignment of the reference modes to the current modes, largest MAC first */
static int match_modes(rc_fit *f)
{
    for (int kind = 0; kind < 2; kind++) {
        int nc = 0;
        for (int j = 0; j < rc_modal_count(f->modal, kind); j++)
            f->cand[nc++] = j;
        int nr = 0;
        for (int i = 0; i < f->nrefs; i++)
            if (f->refs[i].kind == kind) {
                f->refs[i].cur = -1;
                nr++;
            }
        if (!nr)
            continue;
        /* MAC of every reference with every candidate (-1: not comparable) */
        for (int i = 0; i < f->nrefs; i++) {
            fref *rf = &f->refs[i];
            if (rf->kind != kind)
                continue;
            for (int j = 0; j < nc; j++) {
                const rc_mode *m = rc_modal_mode(f->modal, kind, f->cand[j]);
                int osc = !(m->flags & RC_MODAL_REAL);
                double mac = -1;
                if (kind == RC_MODES_UNDAMPED || osc == rf->oscillatory)
                    mac = rc_modal_mac(f->nq, rf->re, rf->im, m->shape, m->shape_im);
                f->macw[(size_t)i * (size_t)nc + (size_t)j] = mac;
            }
        }
        for (int step = 0; step < nr; step++) {
            int bi = -1, bj = -1;
            double bm = -2;
            for (int i = 0; i < f->nrefs; i++) {
                if (f->refs[i].kind != kind || f->refs[i].cur >= 0)
                    continue;
                for (int j = 0; j < nc; j++) {
                    double mac = f->macw[(size_t)i * (size_t)nc + (size_t)j];
                    if (mac > bm) {
                        bm = mac;
                        bi = i;
                        bj = j;
                    }
                }
            }
            if (bi < 0 || bm < 0)
                return RC_ERR(&f->err, RC_ERR_CONVERGENCE,
                              "no mode is left to match the start mode '%s'",
                              bi >= 0 ? f->refs[bi].name : "?");
            f->refs[bi].cur = f->cand[bj];
            f->refs[bi].mac = bm;
            for (int i = 0; i < f->nrefs; i++)
                f->macw[(size_t)i * (size_t)nc + (size_t)bj] = -1;
        }
    }
    return RC_OK;
}

typedef struct resp_ctx {
    rc_fit *f;
    rc_cont *c;
    ftarget *t;
    int have;
    double v[2], par;
} resp_ctx;

static int resp_cb(const rc_point *pt, void *ctx)
{
    resp_ctx *rc = ctx;
    ftarget *t = rc->t;
    if (t->mon[0] < 0) {
        char want[2][300];
        static const char *const mk[4] = {"max", "min", "rms", "wrms"};
        int m0 = t->measure <= MEAS_WRMS ? t->measure : MEAS_MAX;
        snprintf(want[0], sizeof want[0], "%s(%s)", mk[m0], t->output);
        snprintf(want[1], sizeof want[1], "min(%s)", t->output);
        for (int k = 0; k < rc_cont_monitor_count(rc->c); k++) {
            const char *nm = rc_cont_monitor_name(rc->c, k);
            if (!rc_strcasecmp(nm, want[0]))
                t->mon[0] = k;
            if (!rc_strcasecmp(nm, want[1]))
                t->mon[1] = k;
        }
        if (t->mon[0] < 0 || t->mon[1] < 0)
            return 1;
    }
    if (t->mon[0] >= pt->nmon || t->mon[1] >= pt->nmon)
        return 1;
    rc->v[0] = pt->mon[t->mon[0]];
    rc->v[1] = pt->mon[t->mon[1]];
    rc->par = pt->icp >= 0 ? pt->par[pt->icp] : NAN;
    rc->have = pt->type == RC_PT_EP || rc->t->method == METHOD_SOLVE ? 2 : 1;
    return rc->t->method == METHOD_SOLVE; /* a single solve: stop after the first point */
}

/* Target t's continuation ready for a run at p: made with the run keys and the continued
 * parameter at the first evaluation, reset at the next ones; the parameter values, and for a
 * continuation to `at` its STOP and the direction of DS, set for p. */
static int response_cont(rc_fit *f, ftarget *t, const double *p)
{
    int icp = t->ipar, st = RC_OK;
    rc_cont *c = t->c;
    if (c) {
        st = rc_cont_reset(c);
    } else {
        if (!(c = t->c = rc_cont_create(f->sys)))
            return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        for (int i = 0; i < f->nrk && !st; i++)
            st = rc_cont_set(c, f->rk_key[i], f->rk_val[i]);
        if (!st && icp >= 0)
            st = rc_cont_set(c, "parameter", rc_system_par_name(f->sys, icp));
    }
    for (int i = 0; i < f->npar && !st; i++)
        st = rc_cont_set_par(c, i, i == icp && t->method == METHOD_SOLVE ? t->at : p[i]);
    double ds = 0.01;
    for (int i = 0; i < f->nrk; i++)
        if (!rc_strcasecmp(f->rk_key[i], "DS"))
            rc_fit_parse_num(f->rk_val[i], &ds);
    if (!st && t->method == METHOD_CONT && icp >= 0) {
        st = rc_cont_set_double(c, "STOP", t->at);
        if (!st)
            st = rc_cont_set_double(c, "DS", p[icp] > t->at ? -fabs(ds) : fabs(ds));
    }
    if (st)
        return RC_ERR(&f->err, RC_ERR_CONFIG, "target %s: %s", t->name, rc_errmsg(c));
    return RC_OK;
}

static int eval_response(rc_fit *f, ftarget *t, const double *p, double *y)
{
    int st = response_cont(f, t, p), icp = t->ipar;
    if (st)
        return st;
    rc_cont *c = t->c;
    resp_ctx rc = {f, c, t, 0, {0, 0}, NAN};
    t->mon[0] = t->mon[1] = -1;
    rc_cont_set_callback(c, resp_cb, &rc);
    st = rc_cont_start(c);
    while (st == RC_OK && t->method == METHOD_CONT)
        st = rc_cont_step(c);
    int ok = rc.have == 2;
    if (ok && t->method == METHOD_CONT && icp >= 0)
        ok = fabs(rc.par - t->at) <= 1e-8 * fmax(1, fabs(t->at));
    if (!ok) {
        if (t->mon[0] < 0 && rc.have == 0 && st >= 0)
            RC_ERR(&f->err, RC_ERR_CONVERGENCE, "target %s: no monitor for output '%s'", t->name,
                   t->output);
        else
            RC_ERR(&f->err, RC_ERR_CONVERGENCE,
                   "target %s: the periodic response at %s = %g "
                   "was not found (%s)",
                   t->name, icp >= 0 ? rc_system_par_name(f->sys, icp) : "?", t->at,
                   *rc_errmsg(c) ? rc_errmsg(c) : "the branch did not reach it");
        return RC_ERR_CONVERGENCE;
    }
    double mx = rc.v[0], mn = rc.v[1];
    switch (t->measure) {
    case MEAS_AMPLITUDE:
        *y = 0.5 * (mx - mn);
        break;
    case MEAS_RANGE:
        *y = mx - mn;
        break;
    default:
        *y = mx;
    }
    return RC_OK;
}

/* the model's value of every residual at the full parameter vector p */
int rc_fit_eval_model(rc_fit *f, const double *p, double *y)
{
    f->evals++;
    if (f->any_modal) {
        if (rc_modal_compute(f->modal, p))
            return RC_ERR(&f->err, RC_ERR_CONVERGENCE, "%s", rc_errmsg(f->modal));
        int st = match_modes(f);
        if (st)
            return st;
    }
    for (int i = 0; i < f->nt; i++) {
        ftarget *t = &f->t[i];
        if (t->type <= RC_FIT_DAMPING) {
            const fref *rf = &f->refs[t->ref];
            const rc_mode *m = rc_modal_mode(f->modal, rf->kind, rf->cur);
            y[t->r0] = t->type == RC_FIT_FREQUENCY     ? m->freq
                       : t->type == RC_FIT_DAMPED_FREQ ? m->fd
                                                       : m->zeta;
        } else if (t->type == RC_FIT_RESPONSE) {
            int st = eval_response(f, t, p, &y[t->r0]);
            if (st)
                return st;
        } else {
            for (int k = 0; k < t->npts; k++) {
                int st = rc_vehicle_element_force(f->v, f->vw, t->elem, p, t->defl, t->vel[k],
                                                  &y[t->r0 + k]);
                if (st)
                    return RC_ERR(&f->err, RC_ERR_CONVERGENCE, "target %s: %s", t->name,
                                  rc_errmsg(f->vw));
            }
        }
    }
    for (int i = 0; i < f->nres; i++)
        if (!isfinite(y[i]))
            return RC_ERR(&f->err, RC_ERR_NAN, "target %s: the model value is not finite",
                          f->res[i].target);
    return RC_OK;
}

double rc_fit_residuals(const rc_fit *f, const double *y, double *r)
{
    double S = 0;
    for (int i = 0; i < f->nres; i++) {
        const rc_fit_resid *q = &f->res[i];
        r[i] = q->weight * (y[i] - q->value) / q->sigma;
        S += r[i] * r[i];
    }
    return S;
}

/* S at normalized x; RC_OK or an error (recorded, with the parameter values) */
int rc_fit_objective_at(rc_fit *f, const double *x, double *S)
{
    rc_fit_fill_pars(f, x, f->p);
    int st = rc_fit_eval_model(f, f->p, f->y);
    if (st) {
        char pars[1024];
        rc_fit_describe_pars(f, f->p, pars, sizeof pars);
        rc_error_prefix(&f->err, "the model could not be evaluated at %s: ", pars);
        return st;
    }
    *S = rc_fit_residuals(f, f->y, f->r);
    return RC_OK;
}
