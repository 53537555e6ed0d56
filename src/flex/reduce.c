/* flex — Craig–Bampton reduction: CHOLMOD for K_II, ARPACK for the fixed-interface modes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <suitesparse/cholmod.h>

#include "../la/la.h"
#include "flex_impl.h"

/* ARPACK (Fortran; the trailing arguments are the hidden lengths of the character ones). */
extern void dsaupd_(int *ido, const char *bmat, const int *n, const char *which, const int *nev,
                    const double *tol, double *resid, const int *ncv, double *v, const int *ldv,
                    int *iparam, int *ipntr, double *workd, double *workl, const int *lworkl,
                    int *info, size_t lbmat, size_t lwhich);
extern void dseupd_(const int *rvec, const char *howmny, int *select, double *d, double *z,
                    const int *ldz, const double *sigma, const char *bmat, const int *n,
                    const char *which, const int *nev, const double *tol, double *resid,
                    const int *ncv, double *v, const int *ldv, int *iparam, int *ipntr,
                    double *workd, double *workl, const int *lworkl, int *info, size_t lhowmny,
                    size_t lbmat, size_t lwhich);

struct rc_flex {
    rc_error err;
    const rc_flex_fe *fe;
    int nnode;
    int *nodes; /* sorted */
    int nmodes_req;
    double cutoff; /* Hz; 0: use nmodes_req */
    double zeta, rigid_tol;
    rc_flex_progress_fn prog;
    void *pctx;
    /* results of rc_flex_reduce */
    int reduced;
    int nb, ni, nm;
    int *bdof, *idof; /* global DOF of boundary coordinate j / interior index k */
    double *psi;      /* ni x nb constraint modes */
    double *phi;      /* ni x nm fixed-interface modes, M_II-normalized */
    double *lam;      /* their eigenvalues (rad/s)^2 */
    double *K, *M, *C;
};

RC_ERROR_ACCESSORS(flex)

/* The interior blocks as CHOLMOD matrices and the coupling blocks dense. */
typedef struct parts {
    cholmod_common cc;
    cholmod_sparse *Kii, *Mii;
    cholmod_factor *L;
    double *Kib, *Mib; /* ni x nb */
    double *Kbb, *Mbb; /* nb x nb */
} parts;

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

rc_flex *rc_flex_create(const rc_flex_fe *fe, int nnode, const int *nodes)
{
    rc_flex *r = rc_calloc(1, sizeof *r);
    if (!r)
        return NULL;
    r->fe = fe;
    r->nmodes_req = 10;
    r->rigid_tol = 1e-8;
    int bad = nnode < 0 || (nnode > 0 && !nodes);
    r->nnode = bad ? 0 : nnode;
    r->nodes = malloc(sizeof(int) * (size_t)(r->nnode + 1));
    if (!r->nodes) {
        free(r);
        return NULL;
    }
    if (bad)
        RC_ERR(&r->err, RC_ERR_ARG, "%d interface nodes%s: the count must be >= 0 and the list "
               "given", nnode, nodes ? "" : " and no list");
    else if (nnode > 0)
        memcpy(r->nodes, nodes, sizeof(int) * (size_t)nnode);
    qsort(r->nodes, (size_t)r->nnode, sizeof(int), cmp_int);
    return r;
}

static void clear_results(rc_flex *r)
{
    free(r->bdof);
    free(r->idof);
    free(r->psi);
    free(r->phi);
    free(r->lam);
    free(r->K);
    free(r->M);
    free(r->C);
    r->bdof = r->idof = NULL;
    r->psi = r->phi = r->lam = r->K = r->M = r->C = NULL;
    r->reduced = 0;
}

void rc_flex_free(rc_flex *r)
{
    if (!r)
        return;
    clear_results(r);
    free(r->nodes);
    free(r);
}

int rc_flex_set_modes(rc_flex *r, int n)
{
    if (n < 0)
        return RC_ERR(&r->err, RC_ERR_ARG, "modes = %d: must be >= 0", n);
    r->nmodes_req = n;
    r->cutoff = 0;
    return 0;
}

int rc_flex_set_cutoff(rc_flex *r, double hz)
{
    if (!(hz > 0) || !isfinite(hz))
        return RC_ERR(&r->err, RC_ERR_ARG, "cutoff = %g Hz: must be positive", hz);
    r->cutoff = hz;
    return 0;
}

int rc_flex_set_damping(rc_flex *r, double zeta)
{
    if (!(zeta >= 0) || !isfinite(zeta))
        return RC_ERR(&r->err, RC_ERR_ARG, "damping = %g: must be >= 0", zeta);
    r->zeta = zeta;
    return 0;
}

int rc_flex_set_rigid_tol(rc_flex *r, double rel)
{
    if (!(rel > 0 && rel < 1))
        return RC_ERR(&r->err, RC_ERR_ARG, "rigid-body tolerance %g: must be in (0, 1)", rel);
    r->rigid_tol = rel;
    return 0;
}

int rc_flex_set_progress(rc_flex *r, rc_flex_progress_fn fn, void *ctx)
{
    r->prog = fn;
    r->pctx = ctx;
    return 0;
}

static int progress(rc_flex *r, const char *stage, double done)
{
    if (r->prog && r->prog(stage, done, r->pctx))
        return RC_ERR(&r->err, RC_STOPPED, "flex: reduction stopped by the caller (%s)", stage);
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * partition of the DOFs and of the matrices
 * ------------------------------------------------------------------------------------------- */
static int is_interface(const rc_flex *r, int node)
{
    return bsearch(&node, r->nodes, (size_t)r->nnode, sizeof(int), cmp_int) != NULL;
}

/* Boundary and interior DOF lists; checks the interface nodes. */
static int split_dofs(rc_flex *r)
{
    const rc_flex_fe *fe = r->fe;
    for (int k = 0; k < r->nnode; k++) {
        if (k > 0 && r->nodes[k] == r->nodes[k - 1])
            return RC_ERR(&r->err, RC_ERR_CONFIG, "%s: interface node %d is given twice",
                          fe->dof_path, r->nodes[k]);
        if (!rc_flex_fe_has_node(fe, r->nodes[k]))
            return RC_ERR(&r->err, RC_ERR_CONFIG, "%s: interface node %d is not in the DOF map",
                          fe->dof_path, r->nodes[k]);
    }
    r->bdof = malloc(sizeof(int) * (size_t)fe->n);
    r->idof = malloc(sizeof(int) * (size_t)fe->n);
    if (!r->bdof || !r->idof)
        return RC_ERR(&r->err, RC_ERR_NOMEM, "flex: out of memory");
    r->nb = r->ni = 0;
    for (int g = 0; g < fe->n; g++) {
        if (is_interface(r, fe->node[g]))
            r->bdof[r->nb++] = g;
        else
            r->idof[r->ni++] = g;
    }
    if (r->cutoff == 0 && r->nmodes_req > 0 && r->nmodes_req > r->ni - 1)
        return RC_ERR(&r->err, RC_ERR_CONFIG,
                      "%s: modes = %d, but only %d modes can be computed from the %d interior DOFs",
                      fe->dof_path, r->nmodes_req, r->ni > 0 ? r->ni - 1 : 0, r->ni);
    return 0;
}

/* Upper-triangle CHOLMOD triplets of the interior block, dense coupling and boundary blocks. */
static int split_matrix(rc_flex *r, const flex_trip *t, const int *where, parts *P,
                        cholmod_sparse **Aii, double *Aib, double *Abb)
{
    const int ni = r->ni, nb = r->nb;
    size_t nii = 0;
    for (size_t k = 0; k < t->nz; k++)
        nii += where[t->i[k]] >= 0 && where[t->j[k]] >= 0;
    cholmod_triplet *T =
        cholmod_allocate_triplet((size_t)ni, (size_t)ni, nii ? nii : 1, 1, CHOLMOD_REAL, &P->cc);
    if (!T)
        return RC_ERR(&r->err, RC_ERR_NOMEM, "flex: out of memory (CHOLMOD)");
    int *ti = T->i, *tj = T->j;
    double *tv = T->x;
    for (size_t k = 0; k < t->nz; k++) {
        int a = where[t->i[k]], b = where[t->j[k]]; /* >= 0 interior, < 0: -1 - boundary */
        double v = t->v[k];
        if (a >= 0 && b >= 0) {
            ti[T->nnz] = a < b ? a : b;
            tj[T->nnz] = a < b ? b : a;
            tv[T->nnz++] = v;
        } else if (a >= 0) {
            Aib[a + (size_t)ni * (size_t)(-1 - b)] += v;
        } else if (b >= 0) {
            Aib[b + (size_t)ni * (size_t)(-1 - a)] += v;
        } else {
            int p = -1 - a, q = -1 - b;
            Abb[p + nb * q] = v;
            Abb[q + nb * p] = v;
        }
    }
    *Aii = cholmod_triplet_to_sparse(T, T->nnz, &P->cc);
    cholmod_free_triplet(&T, &P->cc);
    if (!*Aii)
        return RC_ERR(&r->err, RC_ERR_NOMEM, "flex: out of memory (CHOLMOD)");
    return 0;
}

static void parts_free(parts *P)
{
    cholmod_free_sparse(&P->Kii, &P->cc);
    cholmod_free_sparse(&P->Mii, &P->cc);
    cholmod_free_factor(&P->L, &P->cc);
    free(P->Kib);
    free(P->Mib);
    free(P->Kbb);
    free(P->Mbb);
    cholmod_finish(&P->cc);
}

static int make_parts(rc_flex *r, parts *P)
{
    const int n = r->fe->n, ni = r->ni, nb = r->nb;
    int *where = malloc(sizeof(int) * (size_t)n);
    size_t sib = (size_t)ni * (size_t)nb, sbb = (size_t)nb * (size_t)nb;
    P->Kib = calloc(sib ? sib : 1, sizeof(double));
    P->Mib = calloc(sib ? sib : 1, sizeof(double));
    P->Kbb = calloc(sbb ? sbb : 1, sizeof(double));
    P->Mbb = calloc(sbb ? sbb : 1, sizeof(double));
    if (!where || !P->Kib || !P->Mib || !P->Kbb || !P->Mbb) {
        free(where);
        return RC_ERR(&r->err, RC_ERR_NOMEM, "flex: out of memory");
    }
    for (int k = 0; k < ni; k++)
        where[r->idof[k]] = k;
    for (int j = 0; j < nb; j++)
        where[r->bdof[j]] = -1 - j;
    int rc = split_matrix(r, &r->fe->a[RC_FLEX_K], where, P, &P->Kii, P->Kib, P->Kbb);
    if (!rc)
        rc = split_matrix(r, &r->fe->a[RC_FLEX_M], where, P, &P->Mii, P->Mib, P->Mbb);
    free(where);
    return rc;
}

/* ---------------------------------------------------------------------------------------------
 * linear algebra on the interior
 * ------------------------------------------------------------------------------------------- */
static cholmod_dense dense_view(double *x, int nrow, int ncol)
{
    cholmod_dense d;
    memset(&d, 0, sizeof d);
    d.nrow = (size_t)nrow;
    d.ncol = (size_t)ncol;
    d.nzmax = (size_t)nrow * (size_t)ncol;
    d.d = (size_t)nrow;
    d.x = x;
    d.xtype = CHOLMOD_REAL;
    d.dtype = CHOLMOD_DOUBLE;
    return d;
}

/* Y = A X for a symmetric interior block and ncol columns. */
static int sym_mult(parts *P, cholmod_sparse *A, double *X, double *Y, int ncol)
{
    cholmod_dense x = dense_view(X, (int)A->nrow, ncol), y = dense_view(Y, (int)A->nrow, ncol);
    double one[2] = {1, 0}, zero[2] = {0, 0};
    return cholmod_sdmult(A, 0, one, zero, &x, &y, &P->cc) ? 0 : -1;
}

static int factor_kii(rc_flex *r, parts *P)
{
    P->L = cholmod_analyze(P->Kii, &P->cc);
    if (!P->L)
        return RC_ERR(&r->err, RC_ERR_NOMEM, "flex: CHOLMOD analysis failed (status %d)",
                      P->cc.status);
    cholmod_factorize(P->Kii, P->L, &P->cc);
    if (P->cc.status == CHOLMOD_NOT_POSDEF || P->L->minor < P->L->n)
        return RC_ERR(&r->err, RC_ERR_SINGULAR,
                      "%s: the stiffness with the interface nodes held is not positive definite "
                      "(pivot %zu of %d): K is not positive semi-definite, or the interface "
                      "nodes do not hold the body against rigid motion",
                      r->fe->dof_path, (size_t)P->L->minor + 1, r->ni);
    if (P->cc.status < 0)
        return RC_ERR(&r->err, RC_ERR_NOMEM, "flex: CHOLMOD factorization failed (status %d)",
                      P->cc.status);
    return 0;
}

/* Psi = -K_II^-1 K_IB. */
static int constraint_modes(rc_flex *r, parts *P)
{
    const int ni = r->ni, nb = r->nb;
    cholmod_dense b = dense_view(P->Kib, ni, nb);
    cholmod_dense *x = cholmod_solve(CHOLMOD_A, P->L, &b, &P->cc);
    if (!x)
        return RC_ERR(&r->err, RC_ERR_NOMEM, "flex: CHOLMOD solve failed (status %d)",
                      P->cc.status);
    r->psi = malloc(sizeof(double) * (size_t)ni * (size_t)nb + 1);
    if (!r->psi) {
        cholmod_free_dense(&x, &P->cc);
        return RC_ERR(&r->err, RC_ERR_NOMEM, "flex: out of memory");
    }
    const double *xs = x->x;
    for (size_t k = 0; k < (size_t)ni * (size_t)nb; k++)
        r->psi[k] = -xs[k];
    cholmod_free_dense(&x, &P->cc);
    return 0;
}

/* ARPACK state for one run of nev modes. */
typedef struct arpack {
    int n, nev, ncv, lworkl;
    double *resid, *v, *workd, *workl, *d, *z;
    int *select;
    cholmod_dense *X, *Y, *E; /* cholmod_solve2 workspaces */
} arpack;

static void arpack_free(arpack *a, parts *P)
{
    free(a->resid);
    free(a->v);
    free(a->workd);
    free(a->workl);
    free(a->d);
    free(a->z);
    free(a->select);
    cholmod_free_dense(&a->X, &P->cc);
    cholmod_free_dense(&a->Y, &P->cc);
    cholmod_free_dense(&a->E, &P->cc);
}

static int arpack_alloc(arpack *a, int n, int nev)
{
    memset(a, 0, sizeof *a);
    a->n = n;
    a->nev = nev;
    a->ncv = 2 * nev + 1 > 20 ? 2 * nev + 1 : 20;
    if (a->ncv > n)
        a->ncv = n;
    a->lworkl = a->ncv * (a->ncv + 8);
    size_t nn = (size_t)n;
    a->resid = malloc(sizeof(double) * nn);
    a->v = malloc(sizeof(double) * nn * (size_t)a->ncv);
    a->workd = malloc(sizeof(double) * 3 * nn);
    a->workl = malloc(sizeof(double) * (size_t)a->lworkl);
    a->d = malloc(sizeof(double) * (size_t)a->ncv);
    a->z = malloc(sizeof(double) * nn * (size_t)nev);
    a->select = malloc(sizeof(int) * (size_t)a->ncv);
    if (!a->resid || !a->v || !a->workd || !a->workl || !a->d || !a->z || !a->select)
        return -1;
    /* a fixed starting vector: ARPACK's random one continues a saved seed between calls */
    for (int i = 0; i < n; i++)
        a->resid[i] = 1 + 0.5 * sin(0.7 * i + 0.3);
    return 0;
}

/* y = K_II^-1 x (one column). */
static int kii_solve(parts *P, arpack *a, double *x, double *y)
{
    cholmod_dense b = dense_view(x, a->n, 1);
    if (!cholmod_solve2(CHOLMOD_A, P->L, &b, NULL, &a->X, NULL, &a->Y, &a->E, &P->cc))
        return -1;
    memcpy(y, a->X->x, sizeof(double) * (size_t)a->n);
    return 0;
}

/* The lowest nev eigenpairs of K_II phi = lambda M_II phi by ARPACK mode 3, shift 0, into
 * a->d (ascending) and a->z. */
static int arpack_run(rc_flex *r, parts *P, arpack *a, double done)
{
    int ido = 0, info = 1, iparam[11] = {0}, ipntr[11] = {0};
    const double tol = 0, sigma = 0; /* tol 0: ARPACK's default, machine precision */
    iparam[0] = 1;
    iparam[2] = 1000;
    iparam[6] = 3;
    const int n = a->n;
    long solves = 0;
    for (;;) {
        dsaupd_(&ido, "G", &n, "LM", &a->nev, &tol, a->resid, &a->ncv, a->v, &n, iparam, ipntr,
                a->workd, a->workl, &a->lworkl, &info, 1, 2);
        double *x = a->workd + ipntr[0] - 1, *y = a->workd + ipntr[1] - 1;
        if (ido == -1) {
            if (sym_mult(P, P->Mii, x, y, 1) || kii_solve(P, a, y, y))
                return RC_ERR(&r->err, RC_ERR_LAPACK, "flex: CHOLMOD failed in ARPACK");
        } else if (ido == 1) {
            if (kii_solve(P, a, a->workd + ipntr[2] - 1, y))
                return RC_ERR(&r->err, RC_ERR_LAPACK, "flex: CHOLMOD failed in ARPACK");
        } else if (ido == 2) {
            if (sym_mult(P, P->Mii, x, y, 1))
                return RC_ERR(&r->err, RC_ERR_LAPACK, "flex: CHOLMOD failed in ARPACK");
        } else {
            break;
        }
        if (++solves % 50 == 0 && progress(r, "fixed-interface modes", done))
            return r->err.status;
    }
    if (info < 0 || info == 1 || info == 3)
        return RC_ERR(&r->err, RC_ERR_CONVERGENCE,
                      "flex: ARPACK dsaupd failed (info %d) for %d fixed-interface modes", info,
                      a->nev);
    int rvec = 1;
    dseupd_(&rvec, "A", a->select, a->d, a->z, &n, &sigma, "G", &n, "LM", &a->nev, &tol, a->resid,
            &a->ncv, a->v, &n, iparam, ipntr, a->workd, a->workl, &a->lworkl, &info, 1, 1, 2);
    if (info != 0 || iparam[4] < a->nev)
        return RC_ERR(&r->err, RC_ERR_CONVERGENCE,
                      "flex: ARPACK found %d of %d fixed-interface modes (dseupd info %d)",
                      iparam[4], a->nev, info);
    /* ascending order (dseupd gives it for this mode; sorting makes it a contract) */
    for (int k = 1; k < a->nev; k++)
        for (int m = k; m > 0 && a->d[m] < a->d[m - 1]; m--) {
            double t = a->d[m];
            a->d[m] = a->d[m - 1];
            a->d[m - 1] = t;
            for (int i = 0; i < n; i++) {
                double *p = a->z + (size_t)n * (size_t)m + i, *q = p - n;
                t = *p;
                *p = *q;
                *q = t;
            }
        }
    return 0;
}

/* Keeps the first nm pairs of a run. */
static int keep_modes(rc_flex *r, const arpack *a, int nm)
{
    r->nm = nm;
    r->lam = malloc(sizeof(double) * (size_t)(nm + 1));
    r->phi = malloc(sizeof(double) * (size_t)r->ni * (size_t)nm + 1);
    if (!r->lam || !r->phi)
        return RC_ERR(&r->err, RC_ERR_NOMEM, "flex: out of memory");
    if (nm > 0) { /* with no modes there is no ARPACK run (a->d, a->z are NULL) */
        memcpy(r->lam, a->d, sizeof(double) * (size_t)nm);
        memcpy(r->phi, a->z, sizeof(double) * (size_t)r->ni * (size_t)nm);
    }
    return 0;
}

/* The requested modes: a count, or every mode below the cutoff (runs with doubling counts
 * until one mode beyond the cutoff is found). */
static int fixed_interface_modes(rc_flex *r, parts *P)
{
    const int ni = r->ni;
    int want = r->cutoff > 0 ? 16 : r->nmodes_req;
    if (want == 0 || ni == 0)
        return keep_modes(r, &(arpack){0}, 0);
    double lcut = pow(2 * M_PI * r->cutoff, 2);
    for (;;) {
        if (want > ni - 1)
            want = ni - 1;
        arpack a;
        int rc = arpack_alloc(&a, ni, want) ? RC_ERR(&r->err, RC_ERR_NOMEM, "flex: out of memory")
                                            : arpack_run(r, P, &a, 0.3);
        int nm = want, again = 0;
        if (!rc && r->cutoff > 0) {
            nm = 0;
            while (nm < want && a.d[nm] <= lcut)
                nm++;
            again = nm == want && want < ni - 1;
        }
        if (!rc && !again)
            rc = keep_modes(r, &a, nm);
        arpack_free(&a, P);
        if (rc || !again)
            return rc;
        want *= 2;
    }
}

/* ---------------------------------------------------------------------------------------------
 * reduced matrices
 * ------------------------------------------------------------------------------------------- */
/* Reduced matrix of A: [A_BB + A_IB' Psi + Psi' A_IB + Psi' A_II Psi, (A_IB' + Psi' A_II) Phi;
 * ., Phi' A_II Phi] into R (size x size). */
static int reduced_matrix(rc_flex *r, parts *P, cholmod_sparse *Aii, const double *Aib,
                          const double *Abb, double *R)
{
    const int ni = r->ni, nb = r->nb, nm = r->nm, s = nb + nm;
    int nc = nb + nm;
    double *T = malloc(sizeof(double) * (size_t)ni * (size_t)nc + 1);
    double *AT = malloc(sizeof(double) * (size_t)ni * (size_t)nc + 1);
    if (!T || !AT) {
        free(T);
        free(AT);
        return RC_ERR(&r->err, RC_ERR_NOMEM, "flex: out of memory");
    }
    /* interior rows of the basis, T_I = [Psi Phi], and A_II T_I + [A_IB 0] */
    memcpy(T, r->psi, sizeof(double) * (size_t)ni * (size_t)nb);
    memcpy(T + (size_t)ni * (size_t)nb, r->phi, sizeof(double) * (size_t)ni * (size_t)nm);
    int rc = ni > 0 ? sym_mult(P, Aii, T, AT, nc) : 0;
    if (rc) {
        free(T);
        free(AT);
        return RC_ERR(&r->err, RC_ERR_NOMEM, "flex: CHOLMOD multiply failed");
    }
    for (size_t k = 0; k < (size_t)ni * (size_t)nb; k++)
        AT[k] += Aib[k];
    /* R = T_I' (A_II T_I + [A_IB 0]) + [A_IB' T_I; 0] + [A_BB 0; 0 0] */
    if (ni > 0) {
        rc_la_gemm('T', 'N', s, s, ni, 1, T, ni, AT, ni, 0, R, s);
        rc_la_gemm('T', 'N', nb, s, ni, 1, Aib, ni, T, ni, 1, R, s);
    } else {
        memset(R, 0, sizeof(double) * (size_t)s * (size_t)s);
    }
    for (int j = 0; j < nb; j++)
        for (int i = 0; i < nb; i++)
            R[i + s * j] += Abb[i + nb * j];
    /* exact symmetry (rounding leaves it symmetric to about 1e-16 relative) */
    for (int j = 0; j < s; j++)
        for (int i = 0; i < j; i++) {
            double m = 0.5 * (R[i + s * j] + R[j + s * i]);
            R[i + s * j] = R[j + s * i] = m;
        }
    free(T);
    free(AT);
    return 0;
}

static int assemble(rc_flex *r, parts *P)
{
    const int s = r->nb + r->nm;
    size_t ss = (size_t)s * (size_t)s;
    r->K = malloc(sizeof(double) * ss + 1);
    r->M = malloc(sizeof(double) * ss + 1);
    r->C = calloc(ss + 1, sizeof(double));
    if (!r->K || !r->M || !r->C)
        return RC_ERR(&r->err, RC_ERR_NOMEM, "flex: out of memory");
    int rc = reduced_matrix(r, P, P->Kii, P->Kib, P->Kbb, r->K);
    if (!rc)
        rc = reduced_matrix(r, P, P->Mii, P->Mib, P->Mbb, r->M);
    for (int k = 0; !rc && k < r->nm; k++) {
        int i = r->nb + k;
        r->C[i + (size_t)s * (size_t)i] = 2 * r->zeta * sqrt(r->lam[k] > 0 ? r->lam[k] : 0);
    }
    return rc;
}

int rc_flex_reduce(rc_flex *r)
{
    if (!r)
        return RC_ERR_ARG;
    if (r->err.status < 0)
        return r->err.status;
    clear_results(r);
    parts P;
    memset(&P, 0, sizeof P);
    cholmod_start(&P.cc);
    P.cc.print = 0;
    P.cc.error_handler = NULL;
    P.cc.quick_return_if_not_posdef = 1;
    P.cc.supernodal = CHOLMOD_SUPERNODAL; /* LL' always: LDL' would accept an indefinite K_II */
    int rc = split_dofs(r);
    if (!rc)
        rc = progress(r, "partition", 0);
    if (!rc)
        rc = make_parts(r, &P);
    if (!rc && r->ni > 0) {
        rc = progress(r, "factorization", 0.05);
        if (!rc)
            rc = factor_kii(r, &P);
        if (!rc)
            rc = progress(r, "constraint modes", 0.2);
        if (!rc)
            rc = constraint_modes(r, &P);
    } else if (!rc) {
        r->psi = malloc(1);
    }
    if (!rc)
        rc = progress(r, "fixed-interface modes", 0.3);
    if (!rc)
        rc = fixed_interface_modes(r, &P);
    if (!rc)
        rc = progress(r, "reduced matrices", 0.9);
    if (!rc)
        rc = assemble(r, &P);
    if (!rc)
        rc = progress(r, "done", 1);
    parts_free(&P);
    if (rc) {
        clear_results(r);
        return rc;
    }
    r->reduced = 1;
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * results
 * ------------------------------------------------------------------------------------------- */
int rc_flex_nboundary(const rc_flex *r)
{
    return r->reduced ? r->nb : 0;
}

int rc_flex_nmodes(const rc_flex *r)
{
    return r->reduced ? r->nm : 0;
}

int rc_flex_size(const rc_flex *r)
{
    return r->reduced ? r->nb + r->nm : 0;
}

void rc_flex_boundary_dof(const rc_flex *r, int j, int *node, int *dir)
{
    rc_flex_fe_dof(r->fe, r->bdof[j], node, dir);
}

double rc_flex_mode_hz(const rc_flex *r, int k)
{
    return sqrt(r->lam[k] > 0 ? r->lam[k] : 0) / (2 * M_PI);
}

const double *rc_flex_K(const rc_flex *r)
{
    return r->K;
}

const double *rc_flex_M(const rc_flex *r)
{
    return r->M;
}

const double *rc_flex_C(const rc_flex *r)
{
    return r->C;
}

void rc_flex_expand(const rc_flex *r, const double *x, double *u)
{
    const int ni = r->ni, nb = r->nb;
    for (int j = 0; j < nb; j++)
        u[r->bdof[j]] = x[j];
    for (int k = 0; k < ni; k++) {
        double s = 0;
        for (int j = 0; j < nb; j++)
            s += r->psi[k + (size_t)ni * (size_t)j] * x[j];
        for (int m = 0; m < r->nm; m++)
            s += r->phi[k + (size_t)ni * (size_t)m] * x[nb + m];
        u[r->idof[k]] = s;
    }
}

int rc_flex_frequencies(rc_flex *r, double *hz, double *shapes)
{
    if (!r->reduced)
        return RC_ERR(&r->err, RC_ERR_STATE, "flex: rc_flex_frequencies before rc_flex_reduce");
    const int s = r->nb + r->nm;
    size_t ss = (size_t)s * (size_t)s;
    int lwork = rc_la_sygv_lwork(s);
    double *K = malloc(sizeof(double) * ss), *M = malloc(sizeof(double) * ss);
    double *w = malloc(sizeof(double) * (size_t)s), *work = malloc(sizeof(double) * (size_t)lwork);
    int rc = 0;
    if (!K || !M || !w || !work) {
        rc = RC_ERR(&r->err, RC_ERR_NOMEM, "flex: out of memory");
    } else {
        memcpy(K, r->K, sizeof(double) * ss);
        memcpy(M, r->M, sizeof(double) * ss);
        int info = rc_la_sygv(s, K, s, M, s, w, shapes != NULL, work, lwork);
        if (!info && shapes)
            memcpy(shapes, K, sizeof(double) * ss);
        if (info > s)
            rc = RC_ERR(&r->err, RC_ERR_SINGULAR,
                        "%s: the reduced mass matrix is not positive definite", r->fe->dof_path);
        else if (info != 0)
            rc = RC_ERR(&r->err, RC_ERR_LAPACK, "flex: dsygv failed (info %d)", info);
    }
    if (!rc) {
        double top = s > 0 ? fabs(w[s - 1]) : 0;
        for (int k = 0; k < s && !rc; k++) {
            if (w[k] < -r->rigid_tol * top)
                rc = RC_ERR(&r->err, RC_ERR_CONFIG,
                            "%s: the reduced stiffness is not positive semi-definite "
                            "(eigenvalue %g)",
                            r->fe->dof_path, w[k]);
            hz[k] = w[k] <= r->rigid_tol * top ? 0 : sqrt(w[k]) / (2 * M_PI);
        }
    }
    free(K);
    free(M);
    free(w);
    free(work);
    return rc;
}
