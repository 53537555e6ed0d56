/* fit — optimisation: the NLopt stages, the starts and the run. */
#include "fit_impl.h"

/* ---------------------------------------------------------------------------------------------
 * NLopt
 * ------------------------------------------------------------------------------------------- */
static double nl_objective(unsigned n, const double *x, double *grad, void *data)
{
    rc_fit *f = data;
    if (f->failed || f->stopped) {
        nlopt_force_stop(f->opt);
        return HUGE_VAL;
    }
    double S;
    if (rc_fit_objective_at(f, x, &S)) {
        f->failed = 1;
        nlopt_force_stop(f->opt);
        return HUGE_VAL;
    }
    if (grad) {
        /* central differences in the normalized coordinates (one-sided at the bounds) */
        double *xg = f->xg;
        memcpy(xg, x, sizeof(double) * n);
        double h = f->fd_step;
        for (unsigned j = 0; j < n; j++) {
            double a = fmax(x[j] - h, 0), b = fmin(x[j] + h, 1), Sa, Sb;
            xg[j] = a;
            if (rc_fit_objective_at(f, xg, &Sa)) {
                f->failed = 1;
                nlopt_force_stop(f->opt);
                return HUGE_VAL;
            }
            xg[j] = b;
            if (rc_fit_objective_at(f, xg, &Sb)) {
                f->failed = 1;
                nlopt_force_stop(f->opt);
                return HUGE_VAL;
            }
            xg[j] = x[j];
            grad[j] = (Sb - Sa) / (b - a);
        }
    }
    if (S < f->best_obj)
        f->best_obj = S;
    if (f->progress &&
        f->progress(f->cur_start, f->cur_stage, f->evals, S, f->best_obj, f->progress_ctx)) {
        f->stopped = 1;
        nlopt_force_stop(f->opt);
    }
    return S;
}

static nlopt_opt make_opt(rc_fit *f, const char *alg, int maxeval)
{
    unsigned n = (unsigned)f->nfree;
    nlopt_opt o = nlopt_create((nlopt_algorithm)rc_fit_algorithm_of(alg), n);
    if (!o)
        return NULL;
    /* the box [0, 1]^n (NLopt copies the bounds) */
    double *b = f->xg;
    for (unsigned j = 0; j < n; j++)
        b[j] = 0;
    nlopt_set_lower_bounds(o, b);
    for (unsigned j = 0; j < n; j++)
        b[j] = 1;
    nlopt_set_upper_bounds(o, b);
    nlopt_set_min_objective(o, nl_objective, f);
    nlopt_set_xtol_abs1(o, f->xtol);
    if (f->ftol_rel > 0)
        nlopt_set_ftol_rel(o, f->ftol_rel);
    if (f->ftol_abs > 0)
        nlopt_set_ftol_abs(o, f->ftol_abs);
    nlopt_set_maxeval(o, maxeval);
    if (f->maxtime > 0)
        nlopt_set_maxtime(o, f->maxtime);
    nlopt_set_initial_step1(o, f->step0);
    return o;
}

/* one optimization stage from x (updated); returns the NLopt result */
static int run_stage(rc_fit *f, const char *alg, int maxeval, double *x, double *fx)
{
    nlopt_opt o = make_opt(f, alg, maxeval);
    if (!o)
        return NLOPT_OUT_OF_MEMORY;
    nlopt_opt loc = NULL;
    if (rc_fit_needs_local(rc_fit_algorithm_of(alg))) {
        loc = make_opt(f, f->local, maxeval);
        if (!loc) {
            nlopt_destroy(o);
            return NLOPT_OUT_OF_MEMORY;
        }
        nlopt_set_local_optimizer(o, loc);
    }
    f->opt = o;
    *fx = HUGE_VAL;
    int r = (int)nlopt_optimize(o, x, fx);
    if (r < 0 && !f->failed && !f->stopped) {
        const char *m = nlopt_get_errmsg(o);
        RC_ERR(&f->err, RC_ERR_OPTIMIZER, "NLopt %s failed: %s (%s)%s%s", alg,
               rc_fit_result_name(r), rc_fit_result_str(r), m && *m ? ": " : "", m ? m : "");
    }
    f->opt = NULL;
    nlopt_destroy(loc);
    nlopt_destroy(o);
    return r;
}

static int converged(int r)
{
    return r == NLOPT_SUCCESS || r == NLOPT_STOPVAL_REACHED || r == NLOPT_FTOL_REACHED ||
           r == NLOPT_XTOL_REACHED;
}

const char *rc_fit_result_name(int r)
{
    const char *s = nlopt_result_to_string((nlopt_result)r);
    return s ? s : "UNKNOWN";
}

const char *rc_fit_result_str(int r)
{
    switch (r) {
    case NLOPT_SUCCESS:
        return "converged";
    case NLOPT_STOPVAL_REACHED:
        return "converged: the objective reached the stop value";
    case NLOPT_FTOL_REACHED:
        return "converged: the objective changed by less than ftol_rel/ftol_abs";
    case NLOPT_XTOL_REACHED:
        return "converged: the parameters changed by less than xtol";
    case NLOPT_MAXEVAL_REACHED:
        return "stopped: the evaluation budget (maxeval) was used up";
    case NLOPT_MAXTIME_REACHED:
        return "stopped: the time budget (maxtime) was used up";
    case NLOPT_FAILURE:
        return "failed (generic NLopt failure)";
    case NLOPT_INVALID_ARGS:
        return "failed: invalid arguments (an algorithm this NLopt cannot run with these "
               "settings, or not compiled in)";
    case NLOPT_OUT_OF_MEMORY:
        return "failed: out of memory";
    case NLOPT_ROUNDOFF_LIMITED:
        return "failed: progress stopped by roundoff errors (the tolerances may be too tight)";
    case NLOPT_FORCED_STOP:
        return "stopped: the fit was stopped (an evaluation failed or the caller stopped it)";
    default:
        return "unknown result";
    }
}

/* ---------------------------------------------------------------------------------------------
 * the fit
 * ------------------------------------------------------------------------------------------- */
/* resolves the mode targets against the modes at the start */
static int resolve_modes(rc_fit *f)
{
    f->refs = rc_calloc((size_t)f->nt + 1, sizeof(fref));
    if (!f->refs)
        return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
    int ncmax = rc_modal_count(f->modal, RC_MODES_DAMPED);
    if (rc_modal_count(f->modal, RC_MODES_UNDAMPED) > ncmax)
        ncmax = rc_modal_count(f->modal, RC_MODES_UNDAMPED);
    f->macw = rc_calloc((size_t)(f->nt + 1) * (size_t)(ncmax + 1), sizeof(double));
    f->cand = rc_calloc((size_t)ncmax + 1, sizeof(int));
    if (!f->macw || !f->cand)
        return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
    for (int i = 0; i < f->nt; i++) {
        ftarget *t = &f->t[i];
        if (t->type > RC_FIT_DAMPING)
            continue;
        int nm = rc_modal_count(f->modal, t->kind), sel = -1;
        const char *kw = t->kind ? "damped" : "undamped";
        if (t->mode_text) {
            for (int j = 0; j < nm && sel < 0; j++)
                if (!rc_strcasecmp(rc_modal_mode(f->modal, t->kind, j)->name, t->mode_text))
                    sel = j;
            for (int j = 0; j < nm && sel < 0; j++)
                if (rc_contains_ci(rc_modal_mode(f->modal, t->kind, j)->name, t->mode_text))
                    sel = j;
            if (sel < 0) {
                char list[2048];
                size_t n = 0;
                list[0] = '\0';
                for (int j = 0; j < nm && n < sizeof list; j++)
                    n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", j ? ", " : "",
                                          rc_modal_mode(f->modal, t->kind, j)->name);
                return RC_ERR(&f->err, RC_ERR_CONFIG,
                              "%s:%d: [target %s]: no %s mode is named like '%s' at the start "
                              "(the %s modes are: %s)",
                              f->path, t->sel_line, t->name, kw, t->mode_text, kw, list);
            }
        } else {
            if (t->index > nm)
                return RC_ERR(&f->err, RC_ERR_CONFIG,
                              "%s:%d: [target %s]: index = %d, but the model has %d %s modes",
                              f->path, t->sel_line, t->name, t->index, nm, kw);
            sel = t->index - 1;
        }
        const rc_mode *md = rc_modal_mode(f->modal, t->kind, sel);
        if (t->type != RC_FIT_FREQUENCY && (md->flags & RC_MODAL_REAL))
            return RC_ERR(&f->err, RC_ERR_CONFIG,
                          "%s:%d: [target %s]: the damped mode '%s' does not oscillate (a real "
                          "eigenvalue): it has no %s",
                          f->path, t->sel_line, t->name, md->name,
                          t->type == RC_FIT_DAMPING ? "damping ratio" : "damped frequency");
        /* share the reference with an earlier target on the same mode */
        int r = -1;
        for (int k = 0; k < f->nrefs; k++)
            if (f->refs[k].kind == t->kind && f->refs[k].start_index == sel)
                r = k;
        if (r < 0) {
            r = f->nrefs++;
            fref *rf = &f->refs[r];
            rf->kind = t->kind;
            rf->start_index = sel;
            rf->oscillatory = !(md->flags & RC_MODAL_REAL);
            rf->re = rc_calloc((size_t)f->nq, sizeof(double));
            if (!rf->re)
                return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
            memcpy(rf->re, md->shape, sizeof(double) * (size_t)f->nq);
            if (md->shape_im) {
                rf->im = rc_calloc((size_t)f->nq, sizeof(double));
                if (!rf->im)
                    return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
                memcpy(rf->im, md->shape_im, sizeof(double) * (size_t)f->nq);
            }
            snprintf(rf->name, sizeof rf->name, "%s", md->name);
        }
        t->ref = r;
        rc_fit_resid *q = &f->res[t->r0];
        snprintf(q->what, sizeof q->what, "%s (%s)", md->name, kw);
    }
    return RC_OK;
}

/* Halton point s (s >= 1) in dimension j */
static double halton(int s, int j)
{
    static const int primes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31,  37,  41,  43,  47,
                                 53, 59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113};
    int b = primes[j % 30];
    double fct = 1, r = 0;
    int i = s + 20 * (j / 30); /* beyond 30 dimensions: a shifted sequence */
    while (i > 0) {
        fct /= b;
        r += fct * (i % b);
        i /= b;
    }
    return r;
}

int rc_fit_run(rc_fit *f)
{
    if (!f)
        return RC_ERR_ARG;
    rc_error_clear(&f->err);
    if (!f->nfree || !f->nt || !f->res)
        return RC_ERR(&f->err, RC_ERR_STATE, "nothing to fit: read the fit sections first");
    rc_fit_free_results(f);
    int n = f->nfree, m = f->nres;
    f->evals = 0;
    f->failed = f->stopped = 0;
    f->result = 0;
    rc_system_get_pars(f->sys, f->p0);
    /* starting values inside the bounds */
    for (int j = 0; j < n; j++) {
        rc_fit_param *q = &f->fp[j];
        q->start = f->p0[q->par];
        q->value = q->start;
        q->flags = 0;
        q->sigma = NAN;
        if (!(q->start >= q->lower && q->start <= q->upper))
            return RC_ERR(&f->err, RC_ERR_CONFIG,
                          "%s:%d: [free %s]: the starting value %g lies outside [lower, upper] "
                          "= [%g, %g]",
                          f->path, q->line, q->name, q->start, q->lower, q->upper);
        for (int k = 0; k < q->ntied; k++) {
            ((double *)q->tied_start)[k] = f->p0[q->tied[k]];
            if (q->start == 0)
                return RC_ERR(&f->err, RC_ERR_CONFIG,
                              "%s:%d: [free %s]: tied parameters change by the factor value / "
                              "start, but the start is 0",
                              f->path, q->line, q->name);
        }
    }
    rc_fit_algorithm_str(f);
    int galg = rc_fit_is_global(rc_fit_algorithm_of(f->alg));
    /* response targets without `parameter`: the run parameter */
    for (int i = 0; i < f->nt; i++) {
        ftarget *t = &f->t[i];
        if (t->type != RC_FIT_RESPONSE || t->ipar >= 0)
            continue;
        for (int k = 0; k < f->nrk; k++)
            if (!rc_strcasecmp(f->rk_key[k], "parameter")) {
                char b[256];
                t->ipar = rc_system_find_par(f->sys, rc_fit_trimmed(f->rk_val[k], b, sizeof b));
            }
        if (t->ipar < 0)
            return RC_ERR(&f->err, RC_ERR_CONFIG,
                          "%s:%d: [target %s]: which parameter does 'at' give? Set parameter = "
                          "NAME (or the model's [run] parameter)",
                          f->path, t->line, t->name);
    }
    /* the modes at the start */
    if (f->any_modal) {
        if (rc_modal_compute(f->modal, f->p0))
            return RC_ERR(&f->err, RC_ERR_CONVERGENCE, "at the start: %s", rc_errmsg(f->modal));
        int st = resolve_modes(f);
        if (st)
            return st;
    }
    double *x0 = rc_calloc((size_t)n, sizeof(double));
    double *D = rc_calloc((size_t)m * (size_t)n, sizeof(double));
    double *Jx = rc_calloc((size_t)m * (size_t)n, sizeof(double));
    double *sv = rc_calloc((size_t)n + 1, sizeof(double));
    f->st = rc_calloc((size_t)f->starts, sizeof(fstart));
    int ret = RC_OK;
    if (!x0 || !D || !Jx || !sv || !f->st) {
        ret = RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
        goto out;
    }
    for (int j = 0; j < n; j++)
        x0[j] = rc_fit_to_x(&f->fp[j], f->fp[j].start);
    /* the start: model values and identifiability */
    double S0;
    if ((ret = rc_fit_objective_at(f, x0, &S0))) {
        rc_error_prefix(&f->err, "at the start: ");
        goto out;
    }
    f->obj0 = S0;
    for (int i = 0; i < m; i++) {
        f->res[i].start = f->y[i];
        f->res[i].model = f->y[i];
        f->res[i].residual = f->r[i];
    }
    if ((ret = rc_fit_sensitivities(f, x0, D, Jx)))
        goto out;
    {
        double cond;
        char why[2048];
        int nfl = rc_fit_identifiability(f, D, sv, &cond, why, sizeof why);
        if (nfl > 0 && f->unident_error) {
            ret = RC_ERR(&f->err, RC_ERR_CONFIG,
                         "%s: not identifiable from these targets at the start: %s%s; fix "
                         "them (remove their [free] sections), add targets, or set "
                         "unidentifiable = warn",
                         f->path, why, m < n ? " (fewer residuals than free parameters)" : "");
            goto out;
        }
    }
    /* the starts */
    f->nstarts = f->starts;
    f->best = -1;
    for (int s = 0; s < f->starts; s++) {
        fstart *sp = &f->st[s];
        sp->x0 = rc_calloc((size_t)n, sizeof(double));
        sp->x = rc_calloc((size_t)n, sizeof(double));
        sp->v0 = rc_calloc((size_t)n, sizeof(double));
        sp->v = rc_calloc((size_t)n, sizeof(double));
        if (!sp->x0 || !sp->x || !sp->v0 || !sp->v) {
            ret = RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
            goto out;
        }
        for (int j = 0; j < n; j++)
            sp->x0[j] = s == 0 ? x0[j] : halton(s, j);
        memcpy(sp->x, sp->x0, sizeof(double) * (size_t)n);
        f->cur_start = s;
        f->best_obj = HUGE_VAL;
        int e0 = f->evals;
        double fx = HUGE_VAL;
        f->cur_stage = galg ? 0 : 1;
        int r = run_stage(f, f->alg, f->maxeval, sp->x, &fx);
        if (r >= 0 && *f->polish && !f->failed && !f->stopped) {
            f->cur_stage = 1;
            r = run_stage(f, f->polish, f->polish_maxeval ? f->polish_maxeval : f->maxeval, sp->x,
                          &fx);
        }
        sp->result = r;
        sp->obj = fx;
        for (int j = 0; j < n; j++) {
            sp->v0[j] = rc_fit_from_x(&f->fp[j], sp->x0[j]);
            sp->v[j] = rc_fit_from_x(&f->fp[j], sp->x[j]);
        }
        sp->evals = f->evals - e0;
        if (f->failed) {
            ret = RC_ERR_CONVERGENCE;
            f->result = r;
            goto out;
        }
        if (f->stopped) {
            f->result = r;
            ret = RC_ERR(&f->err, RC_ERR_OPTIMIZER, "the fit was stopped by the caller");
            goto out;
        }
        if (r < 0) {
            f->result = r;
            rc_error_prefix(&f->err, "start %d: ", s + 1);
            ret = RC_ERR_OPTIMIZER;
            goto out;
        }
        if (f->best < 0 || fx < f->st[f->best].obj)
            f->best = s;
    }
    /* agreement of the starts */
    fstart *b = &f->st[f->best];
    f->noptima = 0;
    {
        /* cluster the optima: a start is "same" as the best within starts_tol */
        int *cl = rc_calloc((size_t)f->starts, sizeof(int));
        if (!cl) {
            ret = RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
            goto out;
        }
        for (int s = 0; s < f->starts; s++)
            cl[s] = -1;
        for (int s = 0; s < f->starts; s++) {
            if (cl[s] >= 0)
                continue;
            cl[s] = f->noptima++;
            for (int t = s + 1; t < f->starts; t++) {
                double d = 0;
                for (int j = 0; j < n; j++)
                    d = fmax(d, fabs(f->st[t].x[j] - f->st[s].x[j]));
                if (cl[t] < 0 && d <= f->starts_tol)
                    cl[t] = cl[s];
            }
        }
        for (int s = 0; s < f->starts; s++)
            f->st[s].same = cl[s] == cl[f->best];
        free(cl);
    }
    f->result = b->result;
    /* the optimum */
    double Sb;
    if ((ret = rc_fit_objective_at(f, b->x, &Sb)))
        goto out;
    f->obj = Sb;
    for (int j = 0; j < n; j++) {
        rc_fit_param *q = &f->fp[j];
        q->value = b->x[j] <= 0 ? q->lower : b->x[j] >= 1 ? q->upper : rc_fit_from_x(q, b->x[j]);
        if (b->x[j] <= 1e-9 || b->x[j] >= 1 - 1e-9)
            q->flags |= RC_FIT_AT_BOUND;
    }
    for (int i = 0; i < m; i++) {
        f->res[i].model = f->y[i];
        f->res[i].residual = f->r[i];
    }
    for (int i = 0; i < f->nt; i++) {
        ftarget *t = &f->t[i];
        if (t->type <= RC_FIT_DAMPING) {
            const fref *rf = &f->refs[t->ref];
            f->res[t->r0].mac = rf->mac;
            snprintf(f->res[t->r0].matched, sizeof f->res[t->r0].matched, "%s",
                     rc_modal_mode(f->modal, rf->kind, rf->cur)->name);
        } else if (t->type == RC_FIT_RESPONSE) {
            snprintf(f->res[t->r0].what, sizeof f->res[t->r0].what, "%s(%s) at %s = %g",
                     rc_fit_measure_words[t->measure], t->output,
                     t->ipar >= 0 ? rc_system_par_name(f->sys, t->ipar) : "the run parameter",
                     t->at);
        }
    }
    for (int i = 0; i < f->nt; i++) {
        const ftarget *t = &f->t[i];
        if (t->type <= RC_FIT_DAMPING && f->refs[t->ref].mac < f->mac_min) {
            ret = RC_ERR(&f->err, RC_ERR_CONVERGENCE,
                         "%s:%d: [target %s]: at the optimum the best match of its start mode "
                         "'%s' is '%s' with MAC %.3f < mac_min = %g: the pairing is doubtful "
                         "(compare the model's mode shapes with the reference's)",
                         f->path, t->line, t->name, f->refs[t->ref].name, f->res[t->r0].matched,
                         f->refs[t->ref].mac, f->mac_min);
            goto out;
        }
    }
    if ((ret = rc_fit_sensitivities(f, b->x, D, Jx)))
        goto out;
    {
        char why[2048];
        double cond;
        int nfl = rc_fit_identifiability(f, D, sv, &cond, why, sizeof why);
        f->cond = cond;
        f->D = D;
        f->sv = sv;
        D = sv = NULL;
        rc_fit_uncertainties(f, Jx, b->x);
        f->ran = 1;
        if (nfl > 0 && f->unident_error) {
            ret = RC_ERR(&f->err, RC_ERR_CONFIG,
                         "%s: not identifiable from these targets at the optimum: %s; fix "
                         "them, add targets, or set unidentifiable = warn",
                         f->path, why);
            goto out;
        }
    }
    if (!converged(f->result) && !(galg && !*f->polish && f->result > 0)) {
        ret = RC_ERR(&f->err, RC_ERR_OPTIMIZER,
                     "the fit did not converge: NLopt %s returned %s (%s) after %d evaluations",
                     *f->polish ? f->polish : f->alg, rc_fit_result_name(f->result),
                     rc_fit_result_str(f->result), b->evals);
        goto out;
    }
out:
    free(x0);
    free(D);
    free(Jx);
    free(sv);
    return ret;
}
