/* floquet — multipliers by periodic QZ, stability and test functions. */
#include "floquet.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../la/la.h"
#include "../la/la_impl.h"
#include "floquet_impl.h"

/* Up to this order the grouping's products, LUs and condition estimates are the library's
 * inline loops (la_impl.h) with n a literal (RC_FLOQUET_FUSED_ORDERS): the operations of
 * rc_la_gemm's, rc_la_lu's and rc_la_lu_inv_norm1's small paths in their order, so the same
 * groups and multipliers bit for bit, without the calls and the loops' set-up for unknown
 * lengths per 2 x 2 product (Duffing: 540 instructions per rc_la_gemm; bus-full, 14 states:
 * the grouping 102.6 -> 81.5 million instructions with orders 9 to 16 added). The LU is inline
 * up to order 4 (one panel of four columns), a call above. */
#define RC_FLOQUET_FUSED_MAX 16
#define RC_FLOQUET_FUSED_ORDERS(X)                                                                 \
    X(1) X(2) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10) X(11) X(12) X(13) X(14) X(15) X(16)
#define RC_FLOQUET_LU_INLINE 4

/* Consecutive transfer matrices are multiplied into groups before the periodic QZ method,
 * whose cost is proportional to the number of factors: RC_FLOQUET_MIN intervals always (a
 * product over a small fraction of the period, as before the condition test), and further
 * intervals as long as the group's product stays well conditioned, its 1-norm condition
 * number (|A^-1|_1 estimated from an LU) at most RC_FLOQUET_KAPPA. The periodic QZ is
 * backward stable in each factor, and forming a product of condition kappa perturbs it by
 * about eps kappa relative to its smallest singular value, so the groups beyond the first
 * RC_FLOQUET_MIN intervals cost the small multipliers (rail-full's reach 1e-46) no accuracy
 * beyond eps RC_FLOQUET_KAPPA each. Where the transfer matrices are near the identity (short
 * periods, light damping) the whole period is one group. */
#define RC_FLOQUET_MIN 4
#define RC_FLOQUET_KAPPA 1e4

RC_ERROR_ACCESSORS(floquet)

rc_floquet *rc_floquet_create(int n, int ntst)
{
    if (n < 1 || ntst < 1)
        return NULL;
    rc_floquet *f = rc_calloc(1, sizeof *f);
    if (!f)
        return NULL;
    f->n = n;
    f->ntst = ntst;
    f->fused = n <= RC_FLOQUET_FUSED_MAX;
    /* room for the most groups, each of RC_FLOQUET_MIN intervals but the last */
    f->per = rc_la_periodic_create(n, (ntst + RC_FLOQUET_MIN - 1) / RC_FLOQUET_MIN);
    f->prod = rc_calloc((size_t)n * n, sizeof(double));
    f->tmp = rc_calloc((size_t)n * n, sizeof(double));
    f->tmp2 = rc_calloc((size_t)n * n, sizeof(double));
    f->work = rc_calloc((size_t)rc_la_eig_lwork(n), sizeof(double));
    f->lu = rc_calloc((size_t)n * n, sizeof(double));
    f->cwork = rc_calloc((size_t)2 * n, sizeof(double));
    f->ipiv = rc_calloc((size_t)n, sizeof(int));
    if (!f->per || !f->prod || !f->tmp || !f->tmp2 || !f->work || !f->lu || !f->cwork || !f->ipiv) {
        rc_floquet_free(f);
        return NULL;
    }
    return f;
}

void rc_floquet_free(rc_floquet *f)
{
    if (!f)
        return;
    rc_la_periodic_free(f->per);
    free(f->prod);
    free(f->tmp);
    free(f->tmp2);
    free(f->work);
    free(f->lu);
    free(f->cwork);
    free(f->ipiv);
    free(f);
}

int rc_floquet_used_fallback(const rc_floquet *f) { return f ? f->fallback : 0; }

int rc_floquet_groups(const rc_floquet *f) { return f ? f->p : 0; }

/* The fused grouping accepts a product without the condition estimate when the exact 1-norm
 * of its inverse, times |A|_1, is at most RC_FLOQUET_KAPPA (1 - RC_FLOQUET_SURE): the estimate
 * is a lower bound of that norm (|A^-1 x|_1 for one x of |x|_1 = 1) up to rounding, relative
 * about eps kappa <= 1e-11 here, as is the computed exact norm, so the estimate's test accepts
 * it too and the groups are the same. The estimate's solves (two per iteration, each a chain of
 * n divisions) are the cost it saves; a product the exact norm does not accept goes to the
 * estimate as before (once per grouping at most, as the first failure ends the extensions).
 * Up to RC_FLOQUET_EXACT_MAX states. */
#define RC_FLOQUET_SURE 1e-6
/* The largest order tested by the exact norm: above it the n columns of the inverse cost more
 * than the estimate's few solves (bus-half, 8 states: the grouping 30.8 -> 32.0 million
 * instructions with the exact norm; bus-full, 14: 81.5 -> 90.8 million). */
#define RC_FLOQUET_EXACT_MAX 4

/* |A|_1 of an n x n A: the largest column sum of moduli. */
RC_LA_INLINE double norm1_n(int n, const double *A)
{
    double mx = 0;
    for (int j = 0; j < n; j++) {
        double c = 0;
        for (int i = 0; i < n; i++)
            c += fabs(A[i + (size_t)n * j]);
        mx = c > mx ? c : mx;
    }
    return mx;
}

/* |A^-1|_1 of a 2 x 2 A from its adjugate (NaN or infinite for a singular A). */
static inline double inv_norm1_2(const double *A)
{
    double det = A[0] * A[3] - A[2] * A[1];
    double c0 = fabs(A[3]) + fabs(A[1]), c1 = fabs(A[2]) + fabs(A[0]);
    return (c0 > c1 ? c0 : c1) / fabs(det);
}

/* |A^-1|_1 from the LU (P A = L U) of an n x n A: the inverse's columns solved together (their
 * substitutions interleaved; n divisions a column, the columns' chains independent) into X
 * (n x n workspace). */
RC_LA_INLINE double inv_norm1_lu(int n, const double *LU, const int *ipiv, double *X)
{
    memset(X, 0, sizeof(double) * (size_t)n * n);
    for (int i = 0; i < n; i++)
        X[i + (size_t)n * i] = 1;
    rc_la_k_pivot_cols(0, n, ipiv, n, X, (size_t)n);
    rc_la_k_lower_apply(0, n, n, LU, (size_t)n, n, X, (size_t)n);
    rc_la_k_upper_solve(n, LU, (size_t)n, n, X, (size_t)n);
    return norm1_n(n, X);
}

/* 1 when the n x n matrix A is well conditioned enough to be a group: its estimated 1-norm
 * condition number at most RC_FLOQUET_KAPPA (a singular A is not). fused: by the library's
 * inline loops (n a literal at the calls from group), up to RC_FLOQUET_EXACT_MAX a product
 * that the exact norm of its inverse accepts (RC_FLOQUET_SURE) without the estimate; else by
 * the library's calls. */
RC_LA_INLINE int well_conditioned_n(int n, int fused, rc_floquet *f, const double *A)
{
    const double sure = RC_FLOQUET_KAPPA * (1 - RC_FLOQUET_SURE);
    double anorm = norm1_n(n, A);
    if (fused && n == 2 && anorm * inv_norm1_2(A) <= sure)
        return 1;
    memcpy(f->lu, A, sizeof(double) * (size_t)n * n);
    int info = 0;
    if (fused && n <= RC_FLOQUET_LU_INLINE)
        rc_la_k_lu_panel(n, 0, n, f->lu, (size_t)n, f->ipiv, &info);
    else
        info = rc_la_lu(n, n, f->lu, n, f->ipiv);
    if (info)
        return 0;
    if (fused && n > 2 && n <= RC_FLOQUET_EXACT_MAX &&
        anorm * inv_norm1_lu(n, f->lu, f->ipiv, f->tmp2) <= sure)
        return 1;
    double inv = fused ? rc_la_k_inv_norm1(n, f->lu, n, f->ipiv, f->cwork)
                       : rc_la_lu_inv_norm1(n, f->lu, n, f->ipiv, f->cwork);
    return anorm * inv <= RC_FLOQUET_KAPPA;
}

/* The groups of the ntst transfer matrices Phi in time order into the periodic solver's
 * blocks, the last group first as SLICOT wants (A_1 A_2 ... A_p with A_1 leftmost); group g
 * is Phi_{j1-1} ... Phi_{j0} of consecutive intervals, RC_FLOQUET_MIN of them and more while
 * the product is well conditioned. After the first extension that fails, the later groups
 * keep RC_FLOQUET_MIN intervals untried: where one fails the period is stiff throughout as a
 * rule (rail-full at every frequency, the vehicles at low ones), and each try costs a product
 * and an LU (on rail-full, 34 states, trying every group cost 0.8 % of all instructions).
 * Returns the number of groups. fused as in well_conditioned_n. */
RC_LA_INLINE int group_n(int n, int fused, rc_floquet *f, const double *Phi)
{
    int N = f->ntst, p = 0;
    size_t nn = (size_t)n * n;
    double *mats = rc_la_periodic_mats(f->per);
    int extend = 1; /* 0 once an extension failed: the others are not tried in this call */
    for (int j = 0; j < N; p++) {
        double *A = mats + (size_t)p * nn;
        memcpy(A, Phi + (size_t)j * nn, sizeof(double) * nn);
        for (int len = 1; ++j < N; len++) {
            if (len >= RC_FLOQUET_MIN && !extend)
                break;
            if (fused)
                rc_la_k_gemm_n(0, n, n, n, 1.0, Phi + (size_t)j * nn, n, A, n, 0.0, f->tmp, n);
            else
                rc_la_gemm('N', 'N', n, n, n, 1.0, Phi + (size_t)j * nn, n, A, n, 0.0, f->tmp, n);
            if (len >= RC_FLOQUET_MIN && !(extend = well_conditioned_n(n, fused, f, f->tmp)))
                break;
            memcpy(A, f->tmp, sizeof(double) * nn);
        }
    }
    for (int g = 0; g < p / 2; g++) { /* into SLICOT's order */
        double *a = mats + (size_t)g * nn, *b = mats + (size_t)(p - 1 - g) * nn;
        for (size_t k = 0; k < nn; k++) {
            double t = a[k];
            a[k] = b[k];
            b[k] = t;
        }
    }
    return p;
}

/* group_n with n a literal up to RC_FLOQUET_FUSED_MAX when f->fused, else by the calls. */
static int group(rc_floquet *f, const double *Phi)
{
#define RC_FLOQUET_GROUP_CASE(K)                                                                   \
    case K:                                                                                        \
        return group_n(K, 1, f, Phi);
    switch (f->fused ? f->n : 0) {
        RC_FLOQUET_FUSED_ORDERS(RC_FLOQUET_GROUP_CASE)
    default:
        return group_n(f->n, 0, f, Phi);
    }
#undef RC_FLOQUET_GROUP_CASE
}

/* Explicit product with the scale factored out per step; eigenvalues by dgeev, then scaled
 * back. Only used if the periodic QZ fails. */
static int fallback(rc_floquet *f, const double *Phi, double *mr, double *mi)
{
    int n = f->n;
    size_t nn = (size_t)n * n;
    memcpy(f->prod, Phi, sizeof(double) * nn);
    double logscale = 0;
    for (int j = 1; j < f->ntst; j++) {
        rc_la_gemm('N', 'N', n, n, n, 1.0, Phi + (size_t)j * nn, n, f->prod, n, 0.0, f->tmp, n);
        double mx = 0;
        for (size_t k = 0; k < nn; k++)
            mx = fmax(mx, fabs(f->tmp[k]));
        if (mx > 0) {
            for (size_t k = 0; k < nn; k++)
                f->tmp[k] /= mx;
            logscale += log(mx);
        }
        memcpy(f->prod, f->tmp, sizeof(double) * nn);
    }
    int info = rc_la_eig(n, f->prod, n, mr, mi, NULL, 0, f->work, rc_la_eig_lwork(n));
    if (info == -4)
        return RC_ERR(&f->err, RC_ERR_NAN, "the monodromy matrix is not finite");
    if (info)
        return RC_ERR(&f->err, RC_ERR_LAPACK, "eigenvalues of the monodromy matrix failed");
    double sc = exp(logscale);
    for (int i = 0; i < n; i++) {
        mr[i] *= sc;
        mi[i] *= sc;
    }
    return 0;
}

int rc_floquet_multipliers(rc_floquet *f, const double *Phi, double *mr, double *mi)
{
    int n = f->n;
    rc_error_clear(&f->err);
    f->fallback = 0;
    /* SLICOT's and LAPACK's routines are not for NaNs (newer LAPACKs reject them through
     * xerbla, which prints) */
    if (!rc_all_finite(Phi, (size_t)f->ntst * (size_t)n * (size_t)n))
        return RC_ERR(&f->err, RC_ERR_NAN, "the monodromy matrix's factors are not finite");
    f->p = group(f, Phi);
    rc_la_periodic_set_count(f->per, f->p);
    int info = rc_la_periodic_eig(f->per, mr, mi);
    if (info < 0)
        return RC_ERR(&f->err, RC_ERR_LAPACK, "periodic QZ: bad argument %d", -info);
    if (info > 0 || !rc_all_finite(mr, (size_t)n) || !rc_all_finite(mi, (size_t)n)) {
        f->fallback = 1;
        int st = fallback(f, Phi, mr, mi);
        if (st)
            return st;
    }
    rc_floquet_sort(n, mr, mi, 1);
    return 0;
}

int rc_floquet_eigenvalues(int n, const double *A, double *er, double *ei, double *work)
{
    double *Ac = work, *w = work + (size_t)n * n;
    memcpy(Ac, A, sizeof(double) * (size_t)n * n);
    int info = rc_la_eig(n, Ac, n, er, ei, NULL, 0, w, rc_la_eig_lwork(n));
    if (info)
        return RC_ERR_LAPACK;
    rc_floquet_sort(n, er, ei, 0);
    return 0;
}

void rc_floquet_sort(int n, double *re, double *im, int by_modulus)
{
    /* insertion sort: n is small; keeps conjugate pairs adjacent (positive imaginary first) */
    for (int i = 1; i < n; i++) {
        double r = re[i], m = im[i];
        double key = by_modulus ? hypot(r, m) : r;
        int j = i - 1;
        while (j >= 0) {
            double kj = by_modulus ? hypot(re[j], im[j]) : re[j];
            int before = kj < key || (kj == key && im[j] < m);
            if (!before)
                break;
            re[j + 1] = re[j];
            im[j + 1] = im[j];
            j--;
        }
        re[j + 1] = r;
        im[j + 1] = m;
    }
}

int rc_floquet_trivial_index(int n, const double *mr, const double *mi)
{
    int best = -1;
    double bd = INFINITY;
    for (int i = 0; i < n; i++) {
        double d = hypot(mr[i] - 1, mi[i]);
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    return best;
}

double rc_floquet_max_modulus(int n, const double *mr, const double *mi, int autonomous)
{
    int skip = autonomous ? rc_floquet_trivial_index(n, mr, mi) : -1;
    double mx = 0;
    for (int i = 0; i < n; i++)
        if (i != skip)
            mx = fmax(mx, hypot(mr[i], mi[i]));
    return mx;
}

int rc_floquet_stable(int n, const double *mr, const double *mi, int autonomous)
{
    return rc_floquet_max_modulus(n, mr, mi, autonomous) < 1.0;
}

double rc_floquet_max_real(int n, const double *er)
{
    double mx = -INFINITY;
    for (int i = 0; i < n; i++)
        mx = fmax(mx, er[i]);
    return mx;
}

double rc_floquet_test_pd(int n, const double *mr, const double *mi, int skip)
{
    double complex acc = 1;
    for (int i = 0; i < n; i++) {
        if (i == skip)
            continue;
        double complex mu = mr[i] + I * mi[i];
        acc *= (1 + mu) / fmax(1.0, cabs(mu));
    }
    return creal(acc);
}

double rc_floquet_test_tr(int n, const double *mr, const double *mi, int skip)
{
    double complex acc = 1;
    for (int i = 0; i < n; i++) {
        if (i == skip)
            continue;
        for (int j = i + 1; j < n; j++) {
            if (j == skip)
                continue;
            double complex p = (mr[i] + I * mi[i]) * (mr[j] + I * mi[j]);
            acc *= (p - 1) / fmax(1.0, cabs(p));
        }
    }
    return creal(acc);
}

double rc_floquet_test_hb(int n, const double *er, const double *ei)
{
    double complex acc = 1;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            double complex a = er[i] + I * ei[i], b = er[j] + I * ei[j];
            acc *= (a + b) / fmax(1.0, cabs(a) + cabs(b));
        }
    return creal(acc);
}

double rc_floquet_dist_to(int n, const double *mr, const double *mi, double target, int skip)
{
    double best = INFINITY;
    for (int i = 0; i < n; i++)
        if (i != skip)
            best = fmin(best, hypot(mr[i] - target, mi[i]));
    return best;
}

int rc_floquet_torus_pair(int n, const double *mr, const double *mi, int skip, double *dist,
                          double *angle)
{
    int best = -1;
    double bd = INFINITY;
    for (int i = 0; i < n; i++) {
        if (i == skip || mi[i] <= 0)
            continue;
        double d = fabs(hypot(mr[i], mi[i]) - 1);
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    if (best >= 0) {
        if (dist)
            *dist = bd;
        if (angle)
            *angle = atan2(mi[best], mr[best]);
    }
    return best;
}

int rc_floquet_hopf_pair(int n, const double *er, const double *ei, double *re, double *im)
{
    int best = -1;
    double bd = INFINITY;
    for (int i = 0; i < n; i++) {
        if (ei[i] <= 0)
            continue;
        if (fabs(er[i]) < bd) {
            bd = fabs(er[i]);
            best = i;
        }
    }
    if (best >= 0) {
        if (re)
            *re = er[best];
        if (im)
            *im = ei[best];
    }
    return best;
}
