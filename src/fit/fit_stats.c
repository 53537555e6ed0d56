/* fit — statistics: sensitivities, identifiability and linearized uncertainties at the
 * optimum. */
#include "fit_impl.h"

/* ---------------------------------------------------------------------------------------------
 * sensitivities and identifiability
 * ------------------------------------------------------------------------------------------- */
/* D = dr/dln(theta) at x (nres x nfree), by central differences; also J = dr/dx into Jx */
int rc_fit_sensitivities(rc_fit *f, const double *x, double *D, double *Jx)
{
    int n = f->nfree, m = f->nres;
    double *xx = rc_calloc((size_t)n, sizeof(double));
    double *ra = rc_calloc((size_t)m, sizeof(double));
    double *rb = rc_calloc((size_t)m, sizeof(double));
    double *ya = rc_calloc((size_t)m, sizeof(double));
    if (!xx || !ra || !rb || !ya) {
        free(xx);
        free(ra);
        free(rb);
        free(ya);
        return RC_ERR(&f->err, RC_ERR_NOMEM, "out of memory");
    }
    int st = RC_OK;
    memcpy(xx, x, sizeof(double) * (size_t)n);
    for (int j = 0; j < n && !st; j++) {
        double h = f->fd_step;
        double a = x[j] - h, b = x[j] + h;
        if (a < 0) {
            a = x[j];
            b = x[j] + h;
        } else if (b > 1) {
            a = x[j] - h;
            b = x[j];
        }
        xx[j] = a;
        rc_fit_fill_pars(f, xx, f->p);
        if ((st = rc_fit_eval_model(f, f->p, ya)))
            break;
        rc_fit_residuals(f, ya, ra);
        xx[j] = b;
        rc_fit_fill_pars(f, xx, f->p);
        if ((st = rc_fit_eval_model(f, f->p, ya)))
            break;
        rc_fit_residuals(f, ya, rb);
        xx[j] = x[j];
        const rc_fit_param *q = &f->fp[j];
        double th = rc_fit_from_x(q, x[j]);
        double dxdln = q->log    ? 1 / log(q->upper / q->lower)
                       : th != 0 ? fabs(th) / (q->upper - q->lower)
                                 : 1;
        for (int i = 0; i < m; i++) {
            double g = (rb[i] - ra[i]) / (b - a);
            if (Jx)
                Jx[i + (size_t)m * j] = g;
            D[i + (size_t)m * j] = g * dxdln;
        }
    }
    if (st) {
        char pars[1024];
        rc_fit_describe_pars(f, f->p, pars, sizeof pars);
        rc_error_prefix(&f->err, "sensitivities: the model could not be evaluated at %s: ", pars);
    }
    free(xx);
    free(ra);
    free(rb);
    free(ya);
    return st;
}

/* Singular values of the column-equilibrated D into sv (min(m, n)), condition number, and the
 * flags of the parameters. Returns the number of flagged parameters; names into why. */
int rc_fit_identifiability(rc_fit *f, const double *D, double *sv, double *cond, char *why,
                           size_t wl)
{
    int n = f->nfree, m = f->nres, k = m < n ? m : n;
    int mm = m > n ? m : n; /* pad with zero rows so that VT has all n rows */
    double *A = rc_calloc((size_t)mm * (size_t)n, sizeof(double));
    double *VT = rc_calloc((size_t)n * (size_t)n, sizeof(double));
    double *s = rc_calloc((size_t)n, sizeof(double));
    double *cn = rc_calloc((size_t)n, sizeof(double));
    int lw = rc_la_svd_lwork(mm, n);
    double *work = rc_calloc((size_t)lw + 1, sizeof(double));
    int nflag = 0;
    size_t wk = 0;
    why[0] = '\0';
    if (!A || !VT || !s || !cn || !work) {
        free(A);
        free(VT);
        free(s);
        free(cn);
        free(work);
        *cond = NAN;
        return -1;
    }
    double cmax = 0;
    for (int j = 0; j < n; j++) {
        double ss = 0;
        for (int i = 0; i < m; i++)
            ss += D[i + (size_t)m * j] * D[i + (size_t)m * j];
        cn[j] = sqrt(ss);
        cmax = fmax(cmax, cn[j]);
    }
    for (int j = 0; j < n; j++) {
        f->fp[j].flags &= ~(unsigned)(RC_FIT_INSENSITIVE | RC_FIT_UNRESOLVED);
        if (!(cn[j] > 1e-10 * cmax) || cn[j] == 0) {
            f->fp[j].flags |= RC_FIT_INSENSITIVE;
            continue;
        }
        for (int i = 0; i < m; i++)
            A[i + (size_t)mm * j] = D[i + (size_t)m * j] / cn[j];
    }
    int info = rc_la_svd(mm, n, A, mm, s, VT, n, work, lw);
    if (info) {
        *cond = NAN;
    } else {
        for (int i = 0; i < k; i++)
            sv[i] = s[i];
        int rank = 0;
        for (int i = 0; i < k; i++)
            if (s[i] > f->rank_tol * s[0])
                rank++;
        *cond = (m < n || rank < n || s[n - 1] == 0) ? INFINITY : s[0] / s[n - 1];
        if (m >= n && rank == n && isfinite(*cond))
            *cond = s[0] / s[n - 1];
        /* right singular vectors of the unresolved directions: rows rank..n-1 of VT */
        for (int r = rank; r < n; r++)
            for (int j = 0; j < n; j++)
                if (fabs(VT[r + (size_t)n * j]) >= 0.2 && !(f->fp[j].flags & RC_FIT_INSENSITIVE))
                    f->fp[j].flags |= RC_FIT_UNRESOLVED;
    }
    for (int j = 0; j < n; j++)
        if (f->fp[j].flags & (RC_FIT_INSENSITIVE | RC_FIT_UNRESOLVED)) {
            nflag++;
            if (wk < wl)
                wk += (size_t)snprintf(
                    why + wk, wl - wk, "%s%s (%s)", wk ? ", " : "", f->fp[j].name,
                    f->fp[j].flags & RC_FIT_INSENSITIVE ? "no target depends on it"
                                                        : "only in a combination with others");
        }
    free(A);
    free(VT);
    free(s);
    free(cn);
    free(work);
    return nflag;
}

/* linearized standard uncertainties from Jx (dr/dx) */
void rc_fit_uncertainties(rc_fit *f, const double *Jx, const double *x)
{
    int n = f->nfree, m = f->nres;
    int all_sigma = 1;
    for (int i = 0; i < f->nt; i++)
        all_sigma &= f->t[i].has_sigma;
    double s2 = 1;
    f->sigma_scaled = !all_sigma;
    for (int j = 0; j < n; j++)
        f->fp[j].sigma = NAN;
    if (!all_sigma) {
        if (m <= n)
            return; /* no residual degrees of freedom */
        s2 = f->obj / (m - n);
    }
    if (m < n)
        return;
    double *A = rc_calloc((size_t)m * (size_t)n, sizeof(double));
    double *VT = rc_calloc((size_t)n * (size_t)n, sizeof(double));
    double *s = rc_calloc((size_t)n, sizeof(double));
    int lw = rc_la_svd_lwork(m, n);
    double *work = rc_calloc((size_t)lw + 1, sizeof(double));
    if (A && VT && s && work) {
        memcpy(A, Jx, sizeof(double) * (size_t)m * (size_t)n);
        if (!rc_la_svd(m, n, A, m, s, VT, n, work, lw) && s[n - 1] > f->rank_tol * s[0]) {
            for (int j = 0; j < n; j++) {
                /* C_jj = sum_k V_jk^2 / s_k^2 */
                double cjj = 0;
                for (int k = 0; k < n; k++) {
                    double vjk = VT[k + (size_t)n * j];
                    cjj += vjk * vjk / (s[k] * s[k]);
                }
                double sx = sqrt(cjj * s2);
                const rc_fit_param *q = &f->fp[j];
                double th = rc_fit_from_x(q, x[j]);
                f->fp[j].sigma =
                    q->log ? th * log(q->upper / q->lower) * sx : (q->upper - q->lower) * sx;
            }
        }
    }
    free(A);
    free(VT);
    free(s);
    free(work);
}
