/* cont — stability and ends along loci of folds (LP), period doublings (PD) and torus
 * bifurcations (TR) of orbits, forced or autonomous.
 *
 * The extended systems of these loci (fold.c) have block lower triangular monodromy matrices
 * with the orbit's monodromy M as the leading n x n block (the u-equations do not involve the
 * Floquet vectors), so the orbit's multipliers are those of the leading blocks of the transfer
 * matrices. The critical ones are the multiplier nearest +1 on an LP locus (the two nearest
 * +1 for an autonomous orbit: the fold's and the trivial one, a Jordan pair), the one nearest
 * -1 on a PD locus and the pair nearest exp(+-i theta) on a TR locus, and for an autonomous
 * orbit on PD and TR loci the trivial multiplier (nearest +1 among the others); MU is the
 * largest modulus of the others.
 *
 * A locus ends where it meets a codimension-two point that its defining system cannot pass
 * as the same kind of point (Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed.,
 * Springer 2004, sec. 9.5-9.7 and 10.3; the names are his):
 *   LP: fold-flip (a multiplier at -1), fold-Neimark-Sacker (a complex pair on the unit
 *       circle) and the 1:1 resonance (a second multiplier at +1), the test functions
 *       Re prod (mu_k + 1), Re prod_{k<l} (mu_k mu_l - 1) and Re prod (mu_k - 1) over the
 *       non-critical multipliers;
 *   PD: another real multiplier at -1 (1:2 resonance) or at +1 (fold-flip), and a complex
 *       pair on the unit circle (flip-Neimark-Sacker), the test functions Re prod (mu_k + 1),
 *       Re prod (mu_k - 1) and Re prod_{k<l} (mu_k mu_l - 1) over the non-critical
 *       multipliers (a complex pair contributes |mu -+ 1|^2 > 0 to the first two: only real
 *       multipliers change their sign);
 *   TR: theta = 0 (1:1 resonance, a double multiplier +1) and theta = pi (1:2 resonance,
 *       double -1), the test functions theta and theta - pi.
 * The pair test also vanishes at a neutral saddle (two real multipliers with mu_k mu_l = 1,
 * no bifurcation): its zero is accepted only when the factor nearest zero there is a complex
 * pair's, |mu|^2 - 1, and that pair lies within 2e-2 of the unit circle (as the TR test of
 * one-parameter branches); a pair of real multipliers with a product nearer 1 is the zero's
 * cause, whatever complex pair lies near the circle. The cusp of cycles on an LP locus is an
 * extremum of the continued parameter there, found as an LP of the locus.
 * A test that is zero at the locus's first point (to 1e-5) is not used: such a locus lies on
 * the codimension-two set (an undamped Hill equation has det M = 1, so its PD points all
 * carry a double -1, a Jordan block whose computed eigenvalues split by ~1e-8 into a real or
 * a complex pair at random: the product's sign is noise). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cont_impl.h"

static const double kPi = 3.14159265358979323846;

/* The index in [0, n) nearest (re, im) outside the ncrit indices crit, or -1. */
static int nearest(int n, const double *mr, const double *mi, double re, double im, const int *crit,
                   int ncrit)
{
    int best = -1;
    double db = INFINITY;
    for (int i = 0; i < n; i++) {
        int taken = 0;
        for (int k = 0; k < ncrit; k++)
            taken |= crit[k] == i;
        double d = hypot(mr[i] - re, mi[i] - im);
        if (!taken && d < db) {
            best = i;
            db = d;
        }
    }
    return best;
}

/* The critical multipliers of S (the orbit's, nl2 of them) into crit (room for 3); their
 * number. theta: the angle of a TR locus. */
static int critical(const rc_cont *c, const rc_state *S, double theta, int *crit)
{
    int n = c->nl2, k = 0, aut = c->kind == RC_PROBLEM_AUTONOMOUS;
    if (c->locus == RC_LOCUS_LP) {
        crit[k] = nearest(n, S->mr, S->mi, 1, 0, crit, k);
        k++;
    } else if (c->locus == RC_LOCUS_PD) {
        crit[k] = nearest(n, S->mr, S->mi, -1, 0, crit, k);
        k++;
    } else {
        crit[k] = nearest(n, S->mr, S->mi, cos(theta), sin(theta), crit, k);
        k++;
        crit[k] = nearest(n, S->mr, S->mi, cos(theta), -sin(theta), crit, k);
        k++;
    }
    if (aut) {
        crit[k] = nearest(n, S->mr, S->mi, 1, 0, crit, k);
        k++;
    }
    return k;
}

static int is_critical(int i, const int *crit, int ncrit)
{
    for (int k = 0; k < ncrit; k++)
        if (crit[k] == i)
            return 1;
    return 0;
}

int rc_locus_orbit_multipliers(rc_cont *c, rc_state *S, double theta)
{
    int N = c->n, n = c->nl2, nt = rc_coll_ntst(c->coll);
    const double *Phi = rc_coll_transfer(c->coll);
    for (int j = 0; j < nt; j++)
        for (int q = 0; q < n; q++)
            memcpy(c->phil + ((size_t)j * n + q) * n, Phi + ((size_t)j * N + q) * N,
                   sizeof(double) * (size_t)n);
    if (rc_floquet_multipliers(c->flq, c->phil, S->mr, S->mi))
        return rc_error_copy(&c->err, (const rc_error *)c->flq);
    for (int i = n; i < N; i++)
        S->mr[i] = S->mi[i] = 0; /* not reported (rc_point.nmult = n) */
    int crit[3], nc = critical(c, S, theta, crit);
    double mx = 0;
    for (int i = 0; i < n; i++)
        if (!is_critical(i, crit, nc))
            mx = fmax(mx, hypot(S->mr[i], S->mi[i]));
    S->mu = mx;
    S->stable = S->mu < 1;
    return 0;
}

/* Re prod (mu_k - target) over the non-critical multipliers, each factor scaled by
 * 1 / max(1, |mu_k|) (a strongly unstable orbit's product stays representable). */
static double product_test(int n, const double *mr, const double *mi, const int *crit, int nc,
                           double target)
{
    double complex acc = 1;
    for (int i = 0; i < n; i++)
        if (!is_critical(i, crit, nc)) {
            double complex mu = mr[i] + I * mi[i];
            acc *= (mu - target) / fmax(1.0, cabs(mu));
        }
    return creal(acc);
}

/* Re prod_{k<l} (mu_k mu_l - 1) over the non-critical multipliers, scaled as above. */
static double pair_test(int n, const double *mr, const double *mi, const int *crit, int nc)
{
    double complex acc = 1;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            if (!is_critical(i, crit, nc) && !is_critical(j, crit, nc)) {
                double complex p = (mr[i] + I * mi[i]) * (mr[j] + I * mi[j]);
                acc *= (p - 1) / fmax(1.0, cabs(p));
            }
    return creal(acc);
}

/* What end test i of c's locus looks for: a non-critical multiplier at -1 or +1 (the real
 * target), or 0 for a complex pair on the unit circle; TR loci: unused. */
static double end_target(const rc_cont *c, int i)
{
    static const double lp[RC_LOCUS_NEND] = {-1, 0, 1}, pd[RC_LOCUS_NEND] = {-1, 1, 0};
    return c->locus == RC_LOCUS_LP ? lp[i] : pd[i];
}

void rc_locus_end_tests(rc_cont *c, const rc_state *S, double theta, double *tf)
{
    if (c->nlt < 1)
        return;
    if (c->locus == RC_LOCUS_TR) {
        tf[0] = theta;
        tf[1] = theta - kPi;
    } else {
        int crit[3], nc = critical(c, S, theta, crit), n = c->nl2;
        for (int i = 0; i < c->nlt; i++) {
            double t = end_target(c, i);
            tf[i] = t != 0 ? product_test(n, S->mr, S->mi, crit, nc, t)
                           : pair_test(n, S->mr, S->mi, crit, nc);
        }
    }
    for (int i = 0; i < c->nlt; i++) {
        if (c->pt == 0)
            c->lt_dead[i] = !(fabs(tf[i]) > 1e-5);
        if (c->lt_dead[i])
            tf[i] = NAN;
    }
}

/* TR ends: the locus turns back on itself at theta = 0 and pi (rc_locus_at_end: beyond, the
 * same orbits with the conjugate pair), so the orbit and the parameters are even functions of
 * theta - pi (of theta) there. A point with |theta - pi| < sqrt(EPSS) is within about EPSS of
 * the end in them (the distance is quadratic in theta - pi). It is accepted as the end where
 * the bracket cannot close, since the end itself is a singular point of the locus's system:
 * with EPSS = 1e-9 the trial points of a bracket 2e-11 wide (the test function 1e-9) leave the
 * bracket or do not converge, depending on the rounding of the stage blocks' LU and of the
 * multipliers. PD ends (another real multiplier at -1 or +1) cross the test's zero
 * transversally: 0. */
double rc_locus_end_ftol(const rc_cont *c, int i)
{
    (void)i;
    return c->itheta >= 0 ? sqrt(c->o.epss) : 0;
}

/* The factors of the pair test nearest zero at S: over the non-critical complex pairs
 * (0 < angle < pi, 1e-2 away from both) ||mu|^2 - 1| into *dc, over the pairs of non-critical
 * real multipliers |mu_k mu_l - 1| into *dr (INFINITY: none). */
static void pair_factors(const rc_cont *c, const rc_state *S, double *dc, double *dr)
{
    int crit[3], nc = critical(c, S, 0, crit), n = c->nl2;
    *dc = *dr = INFINITY;
    for (int k = 0; k < n; k++) {
        if (is_critical(k, crit, nc))
            continue;
        double ang = atan2(S->mi[k], S->mr[k]), m = hypot(S->mr[k], S->mi[k]);
        if (S->mi[k] > 0 && ang > 1e-2 && ang < kPi - 1e-2)
            *dc = fmin(*dc, fabs(m * m - 1));
        if (S->mi[k] != 0)
            continue;
        for (int l = k + 1; l < n; l++)
            if (!is_critical(l, crit, nc) && S->mi[l] == 0)
                *dr = fmin(*dr, fabs(S->mr[k] * S->mr[l] - 1));
    }
}

int rc_locus_end_confirm(const rc_cont *c, int i, const rc_state *S, char *note, size_t len)
{
    if (c->locus == RC_LOCUS_TR || end_target(c, i) != 0)
        return 1;
    double dc, dr;
    pair_factors(c, S, &dc, &dr);
    /* the located zero is that of the factor nearest zero: a complex pair on the unit circle
       (within 2e-2 in |mu|^2), or two real multipliers with mu_k mu_l = 1 */
    if (dc < 4e-2 && dc <= dr)
        return 1;
    const char *what = c->locus == RC_LOCUS_LP ? "fold-Neimark-Sacker" : "flip-Neimark-Sacker";
    if (dr < dc)
        snprintf(note, len,
                 "%s candidate rejected (neutral saddle: two real multipliers with product "
                 "1 to %.1e; the complex pair nearest the unit circle at |mu|^2 - 1 = %.1e)",
                 what, dr, dc);
    else
        snprintf(note, len,
                 "%s candidate rejected (neutral saddle: no complex pair on the unit circle)",
                 what);
    return 0;
}

int rc_locus_at_end(rc_cont *c, const rc_state *S)
{
    int k = TF_NFIXED + c->o.nuzr + c->o.nstop;
    for (int i = 0; c->locus == RC_LOCUS_TR && i < c->nlt; i++)
        if (fabs(S->tf[k + i]) < 1e-4)
            return 1;
    return 0;
}

const char *rc_locus_end_name(const rc_cont *c, int i)
{
    static const char *const lp[RC_LOCUS_NEND] = {
        "fold-flip (a multiplier at -1): the LP locus ends",
        "fold-Neimark-Sacker (fold-torus: a complex pair on the unit circle): the LP locus ends",
        "1:1 resonance (a second multiplier at +1): the LP locus ends"};
    static const char *const pd[RC_LOCUS_NEND] = {
        "1:2 resonance (a second multiplier at -1): the PD locus ends",
        "fold-flip (a multiplier at +1): the PD locus ends",
        "flip-Neimark-Sacker (a complex pair on the unit circle): the PD locus ends"};
    static const char *const tr[2] = {
        "1:1 resonance (theta = 0, a double multiplier +1): the TR locus ends",
        "1:2 resonance (theta = pi, a double multiplier -1): the TR locus ends"};
    if (c->locus == RC_LOCUS_TR)
        return tr[i];
    return c->locus == RC_LOCUS_LP ? lp[i] : pd[i];
}

double rc_locus_theta(rc_cont *c, const double *X, const double *p)
{
    if (c->itheta < 0)
        return 0;
    double T = 1;
    if (c->kind == RC_PROBLEM_AUTONOMOUS)
        rc_coll_period(c->coll, X, &T);
    return p[c->itheta] * T;
}
