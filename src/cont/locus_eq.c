/* cont — stability along loci of equilibria (LP and HB loci, run key `free`).
 *
 * The extended systems of both loci have Jacobians that are block lower triangular with the
 * base Jacobian f_u as their leading n x n block (the rows of f = 0 depend on u only), so the
 * equilibrium's eigenvalues are those of that block; the rest of the extended spectrum says
 * nothing about the equilibrium (it is f_u's again for an LP locus, and that of the bordered
 * eigenvector equations for an HB locus). The stability of the point is that of the
 * equilibrium apart from its critical eigenvalues: the one nearest 0 on an LP locus, the pair
 * nearest the imaginary axis on an HB locus. MU is the largest real part of the others
 * (stable: the fold bounds a stable branch, the Hopf point is one where a stable equilibrium
 * loses its stability). The second part of the file: the codimension-two points on them. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../la/la.h"
#include "cont_impl.h"

/* The eigenvalue other than `other` nearest the critical set: 0 (LP) or the imaginary axis
 * (HB), or -1. */
static int critical(int n, const rc_state *S, int hopf, int other)
{
    int best = -1;
    double db = INFINITY;
    for (int i = 0; i < n; i++) {
        double d = hopf ? fabs(S->mr[i]) : hypot(S->mr[i], S->mi[i]);
        if (i != other && d < db) {
            best = i;
            db = d;
        }
    }
    return best;
}

int rc_locus_equilibrium_eigen(rc_cont *c, const double *Jext, rc_state *S)
{
    int N = c->n, n = c->nl2, lw = rc_la_eig_lwork(n);
    double *A = c->eigwork, *w = c->eigwork + (size_t)n * n;
    for (int j = 0; j < n; j++)
        memcpy(A + (size_t)n * j, Jext + (size_t)N * j, sizeof(double) * (size_t)n);
    if (rc_la_eig(n, A, n, S->mr, S->mi, NULL, 0, w, lw))
        return RC_ERR(&c->err, RC_ERR_LAPACK, "eigenvalues of the Jacobian failed");
    rc_floquet_sort(n, S->mr, S->mi, 0);
    for (int i = n; i < N; i++)
        S->mr[i] = S->mi[i] = 0; /* not reported (rc_point.nmult = n) */
    int hopf = N == 2 * n + 2;
    int skip1 = critical(n, S, hopf, -1), skip2 = hopf ? critical(n, S, hopf, skip1) : -1;
    double mx = -INFINITY;
    for (int i = 0; i < n; i++)
        if (i != skip1 && i != skip2)
            mx = fmax(mx, S->mr[i]);
    /* nothing left (n = 1 on an LP locus, n = 2 on an HB locus): neutral, reported as 0 */
    S->mu = isfinite(mx) ? mx : 0;
    S->stable = S->mu < 0;
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * Codimension-two points on loci of equilibria.
 *
 * With A = f_u at a point of the locus, q and p its right and left critical vectors, and B, C
 * the second and third derivatives of f (multilinear forms, by central differences of f), the
 * test functions are (Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed., Springer
 * 2004, sec. 8.2-8.6 and 10.2; Govaerts, Numerical Methods for Bifurcations of Dynamical
 * Equilibria, SIAM 2000, ch. 4):
 *   LP locus (A q = 0, A^T p = 0, |q| = |p| = 1)
 *     CP  a = <p, B(q, q)> / 2, the fold's normal-form coefficient (the locus passes);
 *     BT  <p, q>: a second eigenvalue 0, the Jordan block (the locus passes);
 *     ZH  Re prod_{i<j} (l_i + l_j) / (|l_i| + |l_j|) over the eigenvalues other than the
 *         zero one: zero when a pair +-i omega crosses the axis (a neutral saddle +-l too,
 *         which the confirmation rejects);
 *   HB locus (A q = i omega q, A^T p = -i omega p, |q| = 1, <p, q> = 1)
 *     BT  kappa = omega^2: the pair meets at 0; the defining system goes on as the neutral
 *         saddles (kappa < 0), so the HB locus ends there;
 *     GH  the first Lyapunov coefficient (Kuznetsov's (3.20))
 *           l1 = Re[<p, C(q, q, conj q)> - 2 <p, B(q, A^-1 B(q, conj q))>
 *                   + <p, B(conj q, (2 i omega - A)^-1 B(q, q))>] / (2 omega),
 *         with |q| = 1 (MATCONT's scaling: l1's size depends on it, its sign does not; a
 *         planar z' = i omega z + c z |z|^2 in z = x + i y has l1 = 2 Re c / omega);
 *     ZH  Re prod l_i / (1 + |l_i|) over all eigenvalues, the sign of det A (a real eigenvalue
 *         crosses 0; the locus passes);
 *     HH  the pair sums as for ZH above, over the eigenvalues other than the Hopf pair.
 * The left null vector of the LP locus is p = adj(A)^T q / |adj(A)^T q|: its sign follows A
 * smoothly (a sign fixed by the eigen or singular-value solver would jump). adj(A)^T q =
 * -det(M) z for the bordered M = [A b; q^T 0] and z the first n entries of M^-T e_{n+1}, for any
 * b that keeps M regular: b is the left singular vector of the smallest singular value.
 * ------------------------------------------------------------------------------------------- */
enum { LT_CP, LT_BT, LT_ZH };           /* the LP locus's tests */
enum { HT_BT, HT_GH, HT_ZH, HT_HH };    /* the HB locus's tests */
#define EQ_NTEST 4

struct rc_eqlocus {
    const rc_system *base; /* borrowed */
    rc_error *err;         /* where evaluation errors go (borrowed) */
    int hopf, n, nt;
    int on[EQ_NTEST];   /* detected (the run key detect) */
    int dead[EQ_NTEST]; /* zero at the first point: not used */
    rc_syswork *w;
    double h2, h3;      /* difference steps of B and C, relative to max(1, |u|) */
    double fmax;        /* the largest |f_i| of the differences since it was reset */
    double l1_noise;    /* the rounding level of the last l1 (its third differences') */
    double *A, *M, *sv, *VT, *work, *y, *up, *fa, *fb, *v1, *v2, *v3, *v4;
    double *E, *VR, *wr, *wi, *ework; /* HB workspaces: eigenvectors at a Hopf point */
    int lwork, elwork, *ipiv;
    double complex *q, *p, *Z, *r, *b1, *b2, *t;
};

void rc_eqlocus_free(rc_eqlocus *e)
{
    if (!e)
        return;
    rc_syswork_free(e->w);
    free(e->A);
    free(e->E);
    free(e->ipiv);
    free(e->q);
    free(e);
}

static const int lp_types[] = {RC_PT_CP, RC_PT_BT, RC_PT_ZH};
static const int hb_types[] = {RC_PT_BT, RC_PT_GH, RC_PT_ZH, RC_PT_HH};

rc_eqlocus *rc_eqlocus_create(const rc_system *base, int hopf)
{
    int n = rc_system_dim(base), m = n + 1;
    rc_eqlocus *e = rc_calloc(1, sizeof *e);
    if (!e)
        return NULL;
    e->base = base;
    e->hopf = hopf;
    e->n = n;
    e->nt = hopf ? 4 : 3;
    e->h2 = pow(DBL_EPSILON, 0.25);
    e->h3 = pow(DBL_EPSILON, 0.2);
    e->lwork = rc_la_svd_lwork(n, n);
    size_t nr = (size_t)n * n * 2 + (size_t)m * m + (size_t)e->lwork + 11 * (size_t)m;
    e->A = rc_calloc(nr, sizeof(double));
    e->ipiv = rc_calloc((size_t)m, sizeof(int));
    e->q = rc_calloc((size_t)m * m + 6 * (size_t)m, sizeof(double complex));
    e->w = rc_syswork_create(base);
    e->elwork = rc_la_eig_lwork(n);
    if (hopf)
        e->E = rc_calloc((size_t)n * n * 2 + 2 * (size_t)n + (size_t)e->elwork, sizeof(double));
    if (!e->A || !e->ipiv || !e->q || !e->w || (hopf && !e->E)) {
        rc_eqlocus_free(e);
        return NULL;
    }
    e->VT = e->A + (size_t)n * n;
    e->M = e->VT + (size_t)n * n;
    e->work = e->M + (size_t)m * m;
    e->sv = e->work + e->lwork;
    double **vec[] = {&e->y, &e->up, &e->fa, &e->fb, &e->v1, &e->v2, &e->v3, &e->v4};
    for (size_t k = 0; k < sizeof vec / sizeof vec[0]; k++)
        *vec[k] = e->sv + (size_t)m * (k + 1);
    e->Z = e->q + m;
    e->p = e->Z + (size_t)m * m;
    e->r = e->p + m;
    e->b1 = e->r + m;
    e->b2 = e->b1 + m;
    e->t = e->b2 + m;
    if (hopf) {
        e->VR = e->E + (size_t)n * n;
        e->wr = e->VR + (size_t)n * n;
        e->wi = e->wr + n;
        e->ework = e->wi + n;
    }
    for (int i = 0; i < e->nt; i++)
        e->on[i] = 1;
    return e;
}

int rc_eqlocus_setup(rc_cont *c, int hopf)
{
    rc_eqlocus *e = c->eql = rc_eqlocus_create(c->base, hopf);
    if (!e)
        return RC_ERR(&c->err, RC_ERR_NOMEM, "out of memory");
    e->err = &c->err;
    /* BT always ends an HB locus: beyond it the defining system continues neutral saddles */
    const int *ty = hopf ? hb_types : lp_types;
    for (int i = 0; i < e->nt; i++)
        e->on[i] = ((c->o_user.detect >> ty[i]) & 1u) || (hopf && i == HT_BT);
    c->nlt = e->nt;
    c->ntf += c->nlt;
    return 0;
}

int rc_eqlocus_type(const rc_cont *c, int i)
{
    return c->eql->hopf ? hb_types[i] : lp_types[i];
}

int rc_eqlocus_ends(const rc_cont *c, int i) { return c->eql->hopf && i == HT_BT; }

/* f at u (and A = f_u when J): the base system at the point's parameters p. */
static int feval(rc_eqlocus *e, const double *u, const double *p, double *f, double *J)
{
    return rc_system_eval(e->base, e->w, 0.0, u, p, f, J, 0, NULL, NULL, NULL, e->err);
}

static double norm2(int n, const double *x)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += x[i] * x[i];
    return sqrt(s);
}

/* f(u + s1 h a + s2 h b) accumulated with weight wgt into acc (b may be NULL). */
static int fadd(rc_eqlocus *e, const double *u, const double *p, double h, double s1,
                const double *a, double s2, const double *b, double wgt, double *acc)
{
    int n = e->n;
    for (int i = 0; i < n; i++)
        e->up[i] = u[i] + s1 * h * a[i] + (b ? s2 * h * b[i] : 0);
    int st = feval(e, e->up, p, e->fa, NULL);
    for (int i = 0; !st && i < n; i++) {
        acc[i] += wgt * e->fa[i];
        e->fmax = fmax(e->fmax, fabs(e->fa[i]));
    }
    return st;
}

/* out = B(a, b) for real a, b: the mixed central second difference of f along the unit
 * directions, scaled back by |a| |b|. */
static int bform(rc_eqlocus *e, const double *u, const double *p, const double *a, const double *b,
                 double *out)
{
    int n = e->n, st = 0;
    double na = norm2(n, a), nb = norm2(n, b), h = e->h2 * fmax(1, norm2(n, u));
    memset(out, 0, sizeof(double) * (size_t)n);
    if (!(na > 0 && nb > 0))
        return 0;
    double *ah = e->v3, *bh = e->v4;
    for (int i = 0; i < n; i++) {
        ah[i] = a[i] / na;
        bh[i] = b[i] / nb;
    }
    double w = na * nb / (4 * h * h);
    static const double sg[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    for (int k = 0; k < 4 && !st; k++)
        st = fadd(e, u, p, h, sg[k][0], ah, sg[k][1], bh, sg[k][2] * w, out);
    return st;
}

/* out += wgt C(a, a, a): the central third difference of f along a / |a| of fourth order (the
 * seven-point stencil (-1, 8, -13, 0, 13, -8, 1) / (8 h^3)): the second-order one leaves
 * h^2 f^(5) / 4, 1e-5 with the h that rounding allows. */
static int cform_add(rc_eqlocus *e, const double *u, const double *p, const double *a, double wgt,
                     double *out)
{
    int n = e->n, st = 0;
    double na = norm2(n, a), h = e->h3 * fmax(1, norm2(n, u));
    if (!(na > 0))
        return 0;
    double *ah = e->v3;
    for (int i = 0; i < n; i++)
        ah[i] = a[i] / na;
    double w = wgt * na * na * na / (8 * h * h * h);
    static const double sg[6][2] = {{3, -1}, {2, 8}, {1, -13}, {-1, 13}, {-2, -8}, {-3, 1}};
    for (int k = 0; k < 6 && !st; k++)
        st = fadd(e, u, p, h, sg[k][0], ah, 0, NULL, sg[k][1] * w, out);
    return st;
}

/* out = B(x, y) for complex x, y (bilinear, not sesquilinear). Uses v1, v2, fb. */
static int bform_c(rc_eqlocus *e, const double *u, const double *p, const double complex *x,
                   const double complex *y, double complex *out)
{
    int n = e->n, st = 0;
    double *xr = e->v1, *yr = e->v2, *b = e->fb;
    for (int i = 0; i < n; i++)
        out[i] = 0;
    /* (xr + i xi, yr + i yi): four real forms */
    static const double complex wt[4] = {1, -1, I, I};
    static const int im[4][2] = {{0, 0}, {1, 1}, {0, 1}, {1, 0}};
    for (int k = 0; k < 4 && !st; k++) {
        for (int i = 0; i < n; i++) {
            xr[i] = im[k][0] ? cimag(x[i]) : creal(x[i]);
            yr[i] = im[k][1] ? cimag(y[i]) : creal(y[i]);
        }
        st = bform(e, u, p, xr, yr, b);
        for (int i = 0; !st && i < n; i++)
            out[i] += wt[k] * b[i];
    }
    return st;
}

/* <p, x> = sum conj(p_i) x_i */
static double complex cdot(int n, const double complex *p, const double complex *x)
{
    double complex s = 0;
    for (int i = 0; i < n; i++)
        s += conj(p[i]) * x[i];
    return s;
}

/* Re prod_{i<j} (l_i + l_j) / (|l_i| + |l_j|) over the eigenvalues but s1 and s2. */
static double pair_sums(int n, const double *mr, const double *mi, int s1, int s2)
{
    double complex pr = 1;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            if (i == s1 || i == s2 || j == s1 || j == s2)
                continue;
            double complex li = mr[i] + I * mi[i], lj = mr[j] + I * mi[j];
            double d = cabs(li) + cabs(lj);
            pr *= d > 0 ? (li + lj) / d : 0;
        }
    return creal(pr);
}

/* The LP locus's tests at (u, w) into tf. */
static int lp_tests(rc_cont *c, const double *u, const double *w, const double *p,
                    const rc_state *S, double *tf)
{
    rc_eqlocus *e = c->eql;
    int n = e->n, m = n + 1, st;
    double *A = e->A, *M = e->M, *ph = e->y, *bqq = e->fb;
    if ((st = feval(e, u, p, e->fb, A)))
        return st;
    /* b: the left singular vector of the smallest singular value (A^T's right one) */
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            M[j + (size_t)n * i] = A[i + (size_t)n * j];
    if (rc_la_svd(n, n, M, n, e->sv, e->VT, n, e->work, e->lwork))
        return RC_ERR(&c->err, RC_ERR_LAPACK, "codimension-two tests: the SVD failed");
    double nw = norm2(n, w);
    for (int j = 0; j < n; j++) {
        for (int i = 0; i < n; i++)
            M[i + (size_t)m * j] = A[i + (size_t)n * j];
        M[n + (size_t)m * j] = w[j] / nw;
        M[j + (size_t)m * n] = e->VT[(n - 1) + (size_t)n * j];
    }
    M[n + (size_t)m * n] = 0;
    double logabs = 0;
    int sgn = rc_la_lu(m, m, M, m, e->ipiv) ? 0 : rc_la_lu_det_sign(m, M, m, e->ipiv, &logabs);
    for (int i = 0; i < m; i++)
        ph[i] = i == n;
    if (!sgn || rc_la_lu_solve('T', m, 1, M, m, e->ipiv, ph, m)) {
        for (int i = 0; i < e->nt; i++)
            tf[i] = NAN;
        return 0;
    }
    double np = norm2(n, ph), *q = e->v1;
    for (int i = 0; i < n; i++) {
        ph[i] *= -sgn / np;
        q[i] = w[i] / nw;
    }
    if ((st = bform(e, u, p, q, q, bqq)))
        return st;
    double a = 0, pq = 0;
    for (int i = 0; i < n; i++) {
        a += ph[i] * bqq[i];
        pq += ph[i] * q[i];
    }
    tf[LT_CP] = a / 2;
    tf[LT_BT] = pq;
    int z = critical(n, S, 0, -1);
    tf[LT_ZH] = pair_sums(n, S->mr, S->mi, z, -1);
    return 0;
}

/* The first Lyapunov coefficient at (u, kappa, v) (NAN when kappa <= 0 or A is singular).
 * 0, or the status of a failed evaluation of the base system (the reason in e->err). */
static int lyapunov(rc_eqlocus *e, const double *u, double kappa, const double *v, const double *p,
                    double *l1)
{
    int n = e->n, m = n + 1, st;
    double *A = e->A;
    double complex *q = e->q, *pv = e->p, *Z = e->Z, *r = e->r, *b1 = e->b1, *b2 = e->b2;
    *l1 = NAN;
    if (!(kappa > 0))
        return 0;
    if ((st = feval(e, u, p, e->fb, A)))
        return st;
    double om = sqrt(kappa), nq = 0;
    for (int i = 0; i < n; i++) {
        double av = 0;
        for (int j = 0; j < n; j++)
            av += A[i + (size_t)n * j] * v[j];
        q[i] = av + I * om * v[i];
        nq += creal(q[i] * conj(q[i]));
    }
    for (int i = 0; i < n; i++)
        q[i] /= sqrt(nq);
    /* p: [A^T + i omega, q; q^H, 0] (p, s) = (0, 1), so that <p, q> = 1 */
    for (int j = 0; j < m; j++)
        for (int i = 0; i < m; i++)
            Z[i + (size_t)m * j] = i < n && j < n ? A[j + (size_t)n * i] + (i == j ? I * om : 0)
                                   : i < n && j == n ? q[i]
                                   : j < n           ? conj(q[j])
                                                     : 0;
    for (int i = 0; i < m; i++)
        pv[i] = i == n;
    if (rc_la_zgesv(m, 1, (double *)Z, m, e->ipiv, (double *)pv, m))
        return 0;
    /* h11 = A^-1 B(q, conj q) (real) */
    double *h11 = e->y, *M = e->M;
    for (int i = 0; i < n; i++)
        b2[i] = conj(q[i]);
    if ((st = bform_c(e, u, p, q, b2, b1)))
        return st;
    for (int i = 0; i < n; i++)
        h11[i] = creal(b1[i]);
    memcpy(M, A, sizeof(double) * (size_t)n * n);
    if (rc_la_lu(n, n, M, n, e->ipiv) || rc_la_lu_solve('N', n, 1, M, n, e->ipiv, h11, n))
        return 0;
    /* h20 = (2 i omega - A)^-1 B(q, q) */
    if ((st = bform_c(e, u, p, q, q, r)))
        return st;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            Z[i + (size_t)n * j] = -A[i + (size_t)n * j] + (i == j ? 2 * I * om : 0);
    if (rc_la_zgesv(n, 1, (double *)Z, n, e->ipiv, (double *)r, n))
        return 0;
    /* C(q, q, conj q) = C(a,a,a) + C(a,b,b) + i (C(a,a,b) + C(b,b,b)) for q = a + i b, by
     * polarization of the cubic form g(x) = C(x, x, x):
     * C(a,b,b) = (g(a+b) + g(a-b) - 2 g(a)) / 6, C(a,a,b) = (g(a+b) - g(a-b) - 2 g(b)) / 6 */
    double *ga = e->v1, *gi = e->v2;
    memset(ga, 0, sizeof(double) * (size_t)n);
    memset(gi, 0, sizeof(double) * (size_t)n);
    double *dir = (double *)b1; /* b1 (2m doubles) is free now */
    double *pa = dir, *pb = dir + n;
    for (int i = 0; i < n; i++) {
        pa[i] = creal(q[i]);
        pb[i] = cimag(q[i]);
    }
    /* real part: g(a) (1 - 2/6) + (g(a+b) + g(a-b)) / 6; imaginary: g(b) (1 - 2/6) +
     * (g(a+b) - g(a-b)) / 6 */
    double *sp = (double *)b2, *sm = sp + n;
    for (int i = 0; i < n; i++) {
        sp[i] = pa[i] + pb[i];
        sm[i] = pa[i] - pb[i];
    }
    e->fmax = 0;
    if ((st = cform_add(e, u, p, pa, 2.0 / 3, ga)) || (st = cform_add(e, u, p, sp, 1.0 / 6, ga)) ||
        (st = cform_add(e, u, p, sm, 1.0 / 6, ga)) || (st = cform_add(e, u, p, pb, 2.0 / 3, gi)) ||
        (st = cform_add(e, u, p, sp, 1.0 / 6, gi)) || (st = cform_add(e, u, p, sm, -1.0 / 6, gi)))
        return st;
    double complex c3 = 0;
    for (int i = 0; i < n; i++)
        c3 += conj(pv[i]) * (ga[i] + I * gi[i]);
    /* B(q, h11) and B(conj q, h20) */
    for (int i = 0; i < n; i++) {
        b1[i] = h11[i];
        b2[i] = conj(q[i]);
    }
    if ((st = bform_c(e, u, p, q, b1, e->t)))
        return st;
    double complex c2 = cdot(n, pv, e->t);
    if ((st = bform_c(e, u, p, b2, r, e->t)))
        return st;
    double complex c4 = cdot(n, pv, e->t);
    *l1 = creal(c3 - 2 * c2 + c4) / (2 * om);
    /* rounding in the third differences: about eps max|f| / h^3 per difference, and l1 sums
     * a dozen of them */
    double h = e->h3 * fmax(1, norm2(n, u));
    e->l1_noise = 100 * DBL_EPSILON * e->fmax / (h * h * h) / (2 * om);
    return 0;
}

/* The HB locus's tests at (u, kappa, v) into tf. */
static int hb_tests(rc_eqlocus *e, const double *u, double kappa, const double *v,
                    const double *p, const rc_state *S, double *tf)
{
    int n = e->n;
    tf[HT_BT] = kappa;
    int st = lyapunov(e, u, kappa, v, p, &tf[HT_GH]);
    if (st)
        return st;
    double complex det = 1;
    for (int i = 0; i < n; i++) {
        double complex l = S->mr[i] + I * S->mi[i];
        det *= l / (1 + cabs(l));
    }
    tf[HT_ZH] = creal(det);
    int s1 = critical(n, S, 1, -1), s2 = critical(n, S, 1, s1);
    tf[HT_HH] = pair_sums(n, S->mr, S->mi, s1, s2);
    return 0;
}

int rc_eqlocus_tests(rc_cont *c, const rc_state *S, double *tf)
{
    rc_eqlocus *e = c->eql;
    int n = e->n;
    rc_coll_pars(c->coll, S->X, c->pbuf);
    e->err = &c->err;
    int st = e->hopf ? hb_tests(e, S->X, S->X[n], S->X + n + 1, c->pbuf, S, tf)
                     : lp_tests(c, S->X, S->X + n, c->pbuf, S, tf);
    if (st)
        return st > 0 ? 1 : st;
    for (int i = 0; i < e->nt; i++) {
        /* a test zero at the first point (to rounding; l1 to its differences' rounding) is
         * identically zero on the locus: a model with l1 = 0 (a Lotka-Volterra system, a
         * linear plane) would otherwise show GH points at every sign of the rounding */
        if (c->pt == 0)
            e->dead[i] = !(fabs(tf[i]) > (e->hopf && i == HT_GH ? e->l1_noise : 1e-10));
        if (e->dead[i] || !e->on[i])
            tf[i] = NAN;
    }
    return 0;
}

/* The pair of S's eigenvalues other than s1, s2 nearest the imaginary axis with a nonzero
 * imaginary part: its index (im > 0), or -1. */
static int axis_pair(int n, const rc_state *S, int s1, int s2)
{
    int best = -1;
    for (int i = 0; i < n; i++)
        if (i != s1 && i != s2 && S->mi[i] > 0 &&
            (best < 0 || fabs(S->mr[i]) < fabs(S->mr[best])))
            best = i;
    return best;
}

int rc_eqlocus_confirm(rc_cont *c, int i, const rc_state *L, char *note, size_t len)
{
    rc_eqlocus *e = c->eql;
    int n = e->n, k = TF_NFIXED + c->o.nuzr + c->o.nstop + i;
    if (e->hopf && i == HT_GH) {
        /* l1 passes through infinity next to a zero-Hopf point (A^-1): no GH there */
        double ref = fmax(fabs(c->cur.tf[k]), fabs(c->nxt.tf[k]));
        if (fabs(L->tf[k]) <= 0.05 * ref)
            return 1;
        snprintf(note, len, "generalized-Hopf candidate rejected: l1 changed sign through a pole "
                            "(%.3g at the located point)", L->tf[k]);
        return 0;
    }
    int zh = !e->hopf && i == LT_ZH, hh = e->hopf && i == HT_HH;
    if (!zh && !hh)
        return 1;
    int s1 = critical(n, L, e->hopf, -1), s2 = e->hopf ? critical(n, L, 1, s1) : -1;
    int j = axis_pair(n, L, s1, s2);
    if (j >= 0 && fabs(L->mr[j]) < 1e-2 * L->mi[j])
        return 1;
    snprintf(note, len, "%s candidate rejected (neutral saddle: no other complex pair on the "
                        "imaginary axis)", zh ? "zero-Hopf" : "double-Hopf");
    return 0;
}

void rc_eqlocus_note(const rc_cont *c, int i, const rc_state *L, char *note, size_t len)
{
    const rc_eqlocus *e = c->eql;
    int n = e->n, k0 = TF_NFIXED + c->o.nuzr + c->o.nstop;
    const double *tf = L->tf + k0;
    if (!e->hopf) {
        int s1 = critical(n, L, 0, -1), j = axis_pair(n, L, s1, -1);
        if (i == LT_CP)
            snprintf(note, len, "cusp: the fold's normal-form coefficient a = <p, B(q, q)>/2 "
                                "changes sign; the LP locus goes on");
        else if (i == LT_BT)
            snprintf(note, len, "Bogdanov-Takens: a second zero eigenvalue (<p, q> = 0), "
                                "a = %.6g; the LP locus goes on", tf[LT_CP]);
        else
            snprintf(note, len, "zero-Hopf: a pair +-i %.6g crosses the imaginary axis, "
                                "a = %.6g; the LP locus goes on", j >= 0 ? L->mi[j] : NAN,
                     tf[LT_CP]);
        return;
    }
    int s1 = critical(n, L, 1, -1), s2 = critical(n, L, 1, s1), j = axis_pair(n, L, s1, s2);
    if (i == HT_BT)
        snprintf(note, len, "Bogdanov-Takens: omega^2 = 0, the Hopf pair meets at 0; the HB "
                            "locus ends (beyond it the system's solutions are neutral saddles)");
    else if (i == HT_GH)
        snprintf(note, len, "generalized Hopf: the first Lyapunov coefficient l1 changes sign "
                            "(between sub- and supercritical Hopf points); omega = %.6g", sqrt(fabs(L->X[n])));
    else if (i == HT_ZH)
        snprintf(note, len, "zero-Hopf: a real eigenvalue crosses 0 (det f_u = 0); omega = %.6g; "
                            "the HB locus goes on", sqrt(fabs(L->X[n])));
    else
        snprintf(note, len, "double Hopf: a second pair +-i %.6g on the imaginary axis, "
                            "omega = %.6g, l1 = %.6g; the HB locus goes on",
                 j >= 0 ? L->mi[j] : NAN, sqrt(fabs(L->X[n])), tf[HT_GH]);
}

int rc_eqlocus_is_cusp(const rc_cont *c, const rc_state *L)
{
    const rc_eqlocus *e = c->eql;
    if (!e || e->hopf || !e->on[LT_CP] || e->dead[LT_CP])
        return 0;
    int k = TF_NFIXED + c->o.nuzr + c->o.nstop + LT_CP;
    double ref = fmax(fabs(c->cur.tf[k]), fabs(c->nxt.tf[k]));
    return isfinite(L->tf[k]) && c->cur.tf[k] * c->nxt.tf[k] < 0 && fabs(L->tf[k]) <= 0.05 * ref;
}

int rc_eqlocus_lyapunov(rc_eqlocus *e, const double *x, const double *p, double *l1,
                        rc_error *err)
{
    e->err = err;
    return lyapunov(e, x, x[e->n], x + e->n + 1, p, l1);
}

/* At the Hopf point (u, p) of a one-parameter branch: the pair nearest the imaginary axis, v
 * the real part of its eigenvector, kappa = |lambda|^2, and l1 from them into the note. */
static int hopf_point_note(rc_eqlocus *e, const double *u, const double *p, char *note,
                           size_t len)
{
    int n = e->n, best = -1, st;
    if ((st = feval(e, u, p, e->fb, e->A)))
        return st;
    memcpy(e->E, e->A, sizeof(double) * (size_t)n * n);
    if (rc_la_eig(n, e->E, n, e->wr, e->wi, e->VR, n, e->ework, e->elwork))
        return RC_ERR(e->err, RC_ERR_LAPACK, "eigenvectors at the Hopf point failed");
    for (int i = 0; i < n; i++)
        if (e->wi[i] > 0 && (best < 0 || fabs(e->wr[i]) < fabs(e->wr[best])))
            best = i;
    if (best < 0)
        return RC_ERR(e->err, RC_ERR_CONFIG, "no complex pair at the Hopf point");
    double *v = e->VR + (size_t)n * best, nv = norm2(n, v), l1 = NAN;
    for (int i = 0; i < n; i++)
        v[i] /= nv;
    double kappa = e->wr[best] * e->wr[best] + e->wi[best] * e->wi[best];
    if ((st = lyapunov(e, u, kappa, v, p, &l1)))
        return st;
    if (!isfinite(l1))
        return RC_ERR(e->err, RC_ERR_NAN, "f_u is singular at the Hopf point");
    snprintf(note, len, "first Lyapunov coefficient l1 = %.6g (%s), omega = %.6g", l1,
             l1 < 0 ? "supercritical: the cycles born here are stable" : "subcritical",
             sqrt(kappa));
    return 0;
}

void rc_hopf_point_note(rc_cont *c, const rc_state *S, char *note, size_t len)
{
    rc_eqlocus *e = c->hbl;
    rc_error err = {0};
    e->err = &err;
    rc_coll_pars(c->coll, S->X, c->pbuf);
    if (hopf_point_note(e, S->X, c->pbuf, note, len))
        snprintf(note, len, "l1 not computed: %s", err.msg);
}
