/* modal — undamped and damped modes of a vehicle model, named by their dominant motion, with the
 * comfort checks of Martinod et al. (2012), Appendix C. */
#include "modal.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../la/la.h"

static const double kPi = 3.14159265358979323846;

struct rc_modal {
    rc_error err;
    const rc_vehicle *v;
    rc_vehicle_work *w;
    int nq, n;
    double zeta_min, roll_min, band_lo, band_hi;
    /* workspace */
    double *M, *K, *Mc, *lam, *work, *A, *wr, *wi, *VR, *u0, *f, *tmp;
    int lwork_s, lwork_e;
    int *order;
    /* results */
    double *ushape;    /* nq x nq */
    double *dre, *dim; /* n x nq (at most n damped modes) */
    rc_mode *und, *dmp;
    int ndmp;
};

RC_ERROR_ACCESSORS(modal)

void rc_modal_free(rc_modal *m)
{
    if (!m)
        return;
    rc_vehicle_work_free(m->w);
    free(m->M);
    free(m->K);
    free(m->Mc);
    free(m->lam);
    free(m->work);
    free(m->A);
    free(m->wr);
    free(m->wi);
    free(m->VR);
    free(m->u0);
    free(m->f);
    free(m->tmp);
    free(m->order);
    free(m->ushape);
    free(m->dre);
    free(m->dim);
    free(m->und);
    free(m->dmp);
    free(m);
}

rc_modal *rc_modal_create(const rc_vehicle *v)
{
    if (!v)
        return NULL;
    rc_modal *m = rc_calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->v = v;
    m->nq = rc_vehicle_nq(v);
    m->n = 2 * m->nq + rc_vehicle_nmaxwell(v);
    m->zeta_min = 0.05;
    m->roll_min = 0.5;
    m->band_lo = 8;
    m->band_hi = 10;
    size_t nq = (size_t)m->nq, n = (size_t)m->n;
    m->lwork_s = rc_la_sygv_lwork(m->nq);
    m->lwork_e = rc_la_eig_lwork(m->n);
    int lw = m->lwork_s > m->lwork_e ? m->lwork_s : m->lwork_e;
    m->w = rc_vehicle_work_create(v);
    m->M = rc_calloc(nq * nq, sizeof(double));
    m->K = rc_calloc(nq * nq, sizeof(double));
    m->Mc = rc_calloc(nq * nq, sizeof(double));
    m->lam = rc_calloc(nq, sizeof(double));
    m->work = rc_calloc((size_t)lw + 1, sizeof(double));
    m->A = rc_calloc(n * n, sizeof(double));
    m->wr = rc_calloc(n, sizeof(double));
    m->wi = rc_calloc(n, sizeof(double));
    m->VR = rc_calloc(n * n, sizeof(double));
    m->u0 = rc_calloc(n, sizeof(double));
    m->f = rc_calloc(n, sizeof(double));
    m->tmp = rc_calloc(2 * n, sizeof(double));
    m->order = rc_calloc(n, sizeof(int));
    m->ushape = rc_calloc(nq * nq, sizeof(double));
    m->dre = rc_calloc(n * nq, sizeof(double));
    m->dim = rc_calloc(n * nq, sizeof(double));
    m->und = rc_calloc(nq, sizeof(rc_mode));
    m->dmp = rc_calloc(n, sizeof(rc_mode));
    if (!m->w || !m->M || !m->K || !m->Mc || !m->lam || !m->work || !m->A || !m->wr || !m->wi ||
        !m->VR || !m->u0 || !m->f || !m->tmp || !m->order || !m->ushape || !m->dre || !m->dim ||
        !m->und || !m->dmp) {
        rc_modal_free(m);
        return NULL;
    }
    return m;
}

int rc_modal_set_criteria(rc_modal *m, double zeta_min, double roll_min_hz, double band_lo_hz,
                          double band_hi_hz)
{
    if (!m)
        return RC_ERR_ARG;
    if (!(band_lo_hz <= band_hi_hz))
        return RC_ERR(&m->err, RC_ERR_ARG, "the comfort band must have lo <= hi");
    m->zeta_min = zeta_min;
    m->roll_min = roll_min_hz;
    m->band_lo = band_lo_hz;
    m->band_hi = band_hi_hz;
    return RC_OK;
}

/* Names the mode with shape (re, im) and sets body, dof, share. */
static void name_mode(const rc_modal *m, rc_mode *md, const double *re, const double *im)
{
    const rc_vehicle *v = m->v;
    int nq = m->nq, nb = rc_vehicle_nbodies(v);
    double *e = m->tmp; /* per-coordinate energy */
    double tot = 0;
    for (int i = 0; i < nq; i++) {
        double ar = 0, ai = 0;
        for (int j = 0; j < nq; j++) {
            ar += m->M[i + (size_t)nq * j] * re[j];
            ai += m->M[i + (size_t)nq * j] * (im ? im[j] : 0);
        }
        e[i] = re[i] * ar + (im ? im[i] * ai : 0);
        tot += e[i];
    }
    int best = -1;
    double bestE = -INFINITY;
    for (int b = 0; b < nb; b++) {
        double E = 0;
        for (int i = 0; i < nq; i++)
            if (rc_vehicle_coord_body(v, i) == b)
                E += e[i];
        if (E > bestE) {
            bestE = E;
            best = b;
        }
    }
    int bi = -1;
    for (int i = 0; i < nq; i++)
        if (rc_vehicle_coord_body(v, i) == best && (bi < 0 || e[i] > e[bi]))
            bi = i;
    md->body = best;
    md->dof = rc_vehicle_coord_dof(v, bi);
    md->share = tot > 0 ? bestE / tot : 0;
    static const char *const motion[6] = {"longitudinal", "lateral", "bounce",
                                          "roll",         "pitch",   "yaw"};
    /* the coordinates of a flexbody are the free-free modes of its reduced model: a vehicle
     * mode dominated by one is named after it, with that mode's own frequency */
    char flexname[64] = "";
    if (md->dof >= RC_DOF_COUNT) {
        int k = md->dof - RC_DOF_COUNT;
        double hz = rc_vehicle_flex_mode_hz(v, best, k);
        if (hz > 0)
            snprintf(flexname, sizeof flexname, "elastic %d (%.4g Hz)", k + 1, hz);
        else
            snprintf(flexname, sizeof flexname, "rigid-body %d", k + 1);
    }
    const char *what = md->dof < RC_DOF_COUNT ? motion[md->dof] : flexname;
    int iy = rc_vehicle_coord_index(v, best, RC_DOF_Y),
        ir = rc_vehicle_coord_index(v, best, RC_DOF_ROLL);
    if (iy >= 0 && ir >= 0 && (md->dof == RC_DOF_Y || md->dof == RC_DOF_ROLL) &&
        e[iy] >= 0.02 * bestE && e[ir] >= 0.02 * bestE) {
        /* align the phase with the dominant coordinate, then compare y and roll */
        double pr = re[bi], pi = im ? im[bi] : 0, nrm = hypot(pr, pi);
        double y = (re[iy] * pr + (im ? im[iy] * pi : 0)) / nrm;
        double th = (re[ir] * pr + (im ? im[ir] * pi : 0)) / nrm;
        /* u_y at height h above the CG is y - roll h: zero at h = y / roll */
        what = (y / th < 0) ? "lower roll" : "upper roll";
    }
    snprintf(md->name, sizeof md->name, "%s %s", rc_vehicle_body_name(v, best), what);
}

static void set_flags(const rc_modal *m, rc_mode *md, int damped)
{
    if (damped && !(md->flags & RC_MODAL_REAL) && md->zeta <= m->zeta_min)
        md->flags |= RC_MODAL_LOW_DAMPING;
    if (strstr(md->name, "roll") && md->freq < m->roll_min)
        md->flags |= RC_MODAL_LOW_ROLL;
    if (md->freq >= m->band_lo && md->freq <= m->band_hi && !(md->flags & RC_MODAL_REAL))
        md->flags |= RC_MODAL_BAND;
}

int rc_modal_compute(rc_modal *m, const double *p)
{
    if (!m || !p)
        return RC_ERR_ARG;
    rc_error_clear(&m->err);
    const rc_vehicle *v = m->v;
    int nq = m->nq, n = m->n;
    size_t nn = (size_t)nq * (size_t)nq;
    if (rc_vehicle_matrices(v, m->w, p, m->M, NULL, m->K))
        return RC_ERR(&m->err, RC_ERR_CONVERGENCE, "modes: %s", rc_errmsg(m->w));
    /* undamped: K phi = lambda M phi */
    memcpy(m->ushape, m->K, sizeof(double) * nn);
    memcpy(m->Mc, m->M, sizeof(double) * nn);
    int info = rc_la_sygv(nq, m->ushape, nq, m->Mc, nq, m->lam, 1, m->work, m->lwork_s);
    if (info)
        return RC_ERR(&m->err, RC_ERR_LAPACK,
                      "modes: the generalized eigenproblem failed "
                      "(dsygv info %d)",
                      info);
    for (int i = 0; i < nq; i++) {
        rc_mode *md = &m->und[i];
        memset(md, 0, sizeof *md);
        double l = m->lam[i];
        double scale = 1e-10 * fabs(m->lam[nq - 1]);
        md->freq = (l >= 0 ? sqrt(l) : -sqrt(-l)) / (2 * kPi);
        md->fd = md->freq;
        md->im = 2 * kPi * md->freq;
        if (l <= scale)
            md->flags |= RC_MODAL_RIGID;
        md->shape = m->ushape + (size_t)nq * i;
        name_mode(m, md, md->shape, NULL);
        set_flags(m, md, 0);
    }
    /* damped: eigenvalues of the Jacobian at the static equilibrium */
    /* with the inputs off: a road input moves the road ends of the elements, and a nonlinear
     * law (a stop, a lift-off table) would be linearized about the road's position at t = 0 */
    if (rc_vehicle_equilibrium(v, m->w, p, m->u0) ||
        rc_vehicle_eval_unforced(v, m->w, m->u0, p, m->f, m->A))
        return RC_ERR(&m->err, RC_ERR_CONVERGENCE, "modes: %s", rc_errmsg(m->w));
    info = rc_la_eig(n, m->A, n, m->wr, m->wi, m->VR, n, m->work, m->lwork_e);
    if (info)
        return RC_ERR(&m->err, RC_ERR_LAPACK,
                      "modes: the eigenvalue problem failed (dgeev info "
                      "%d)",
                      info);
    int nd = 0;
    for (int j = 0; j < n; j++) {
        if (m->wi[j] < 0)
            continue;
        rc_mode *md = &m->dmp[nd];
        memset(md, 0, sizeof *md);
        double *sr = m->dre + (size_t)nq * nd, *si = m->dim + (size_t)nq * nd;
        const double *vr = m->VR + (size_t)n * j;
        const double *vi = m->wi[j] > 0 ? m->VR + (size_t)n * (j + 1) : NULL;
        /* scale: the largest coordinate component becomes 1 */
        int imax = 0;
        double amax = -1;
        for (int i = 0; i < nq; i++) {
            double a = hypot(vr[i], vi ? vi[i] : 0);
            if (a > amax) {
                amax = a;
                imax = i;
            }
        }
        double cr = vr[imax], ci = vi ? vi[imax] : 0, d = cr * cr + ci * ci;
        for (int i = 0; i < nq; i++) {
            double a = vr[i], b = vi ? vi[i] : 0;
            if (d > 0) {
                /* (a + ib) / (cr + i ci) */
                sr[i] = (a * cr + b * ci) / d;
                si[i] = (b * cr - a * ci) / d;
            } else {
                sr[i] = si[i] = 0;
            }
        }
        md->re = m->wr[j];
        md->im = m->wi[j];
        double mod = hypot(md->re, md->im);
        md->freq = mod / (2 * kPi);
        md->fd = fabs(md->im) / (2 * kPi);
        md->zeta = mod > 0 ? -md->re / mod : 0;
        if (m->wi[j] == 0)
            md->flags |= RC_MODAL_REAL;
        md->shape = sr;
        md->shape_im = vi ? si : NULL;
        /* a motion mostly of a Maxwell state (bushing deflection) is that element's
         * relaxation */
        int emax = -1;
        double ea = amax;
        for (int i = 2 * nq; i < n; i++) {
            double a = hypot(vr[i], vi ? vi[i] : 0);
            if (a > ea) {
                ea = a;
                emax = i - 2 * nq;
            }
        }
        if (d > 0 && emax < 0) {
            name_mode(m, md, sr, vi ? si : NULL);
        } else {
            md->body = -1;
            md->dof = -1;
            snprintf(md->name, sizeof md->name, "%s relaxation (Maxwell)",
                     emax >= 0 ? rc_vehicle_maxwell_name(v, emax) : "internal");
        }
        set_flags(m, md, 1);
        nd++;
    }
    /* ascending natural frequency (insertion sort of the few modes, shapes stay in place) */
    for (int i = 1; i < nd; i++) {
        rc_mode t = m->dmp[i];
        int k = i - 1;
        while (k >= 0 && m->dmp[k].freq > t.freq) {
            m->dmp[k + 1] = m->dmp[k];
            k--;
        }
        m->dmp[k + 1] = t;
    }
    m->ndmp = nd;
    return RC_OK;
}

int rc_modal_nq(const rc_modal *m)
{
    return m ? m->nq : 0;
}

int rc_modal_count(const rc_modal *m, int kind)
{
    if (!m)
        return 0;
    return kind == RC_MODES_DAMPED ? m->ndmp : m->nq;
}

const rc_mode *rc_modal_mode(const rc_modal *m, int kind, int i)
{
    if (!m || i < 0 || i >= rc_modal_count(m, kind))
        return NULL;
    return kind == RC_MODES_DAMPED ? &m->dmp[i] : &m->und[i];
}

int rc_modal_find(const rc_modal *m, int kind, const char *text)
{
    for (int i = 0; i < rc_modal_count(m, kind); i++)
        if (rc_contains_ci(rc_modal_mode(m, kind, i)->name, text))
            return i;
    return -1;
}

double rc_modal_mac(int n, const double *ar, const double *ai, const double *br, const double *bi)
{
    /* a^H b = sum (ar - i ai)(br + i bi) */
    double cr = 0, ci = 0, na = 0, nb = 0;
    for (int k = 0; k < n; k++) {
        double a1 = ar[k], a2 = ai ? ai[k] : 0, b1 = br[k], b2 = bi ? bi[k] : 0;
        cr += a1 * b1 + a2 * b2;
        ci += a1 * b2 - a2 * b1;
        na += a1 * a1 + a2 * a2;
        nb += b1 * b1 + b2 * b2;
    }
    if (!(na > 0 && nb > 0))
        return 0;
    return (cr * cr + ci * ci) / (na * nb);
}

const char *rc_modal_flags_str(unsigned flags, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = '\0';
    const char *parts[5] = {"low damping", "roll below limit", "in comfort band", "real", "rigid"};
    for (int i = 0; i < 5; i++)
        if (flags & (1u << i) && k < len)
            k += (size_t)snprintf(buf + k, len - k, "%s%s", k ? ", " : "", parts[i]);
    return buf;
}
