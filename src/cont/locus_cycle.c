/* cont — stability and ends along loci of period doublings and torus bifurcations of orbits.
 *
 * The extended systems of both loci (fold.c) have block lower triangular monodromy matrices
 * with the orbit's monodromy M as the leading n x n block (the u-equations do not involve the
 * Floquet vectors), so the orbit's multipliers are those of the leading blocks of the transfer
 * matrices. The critical ones are the multiplier nearest -1 on a PD locus and the pair nearest
 * exp(+-i theta) on a TR locus; MU is the largest modulus of the others.
 *
 * A locus ends where it meets a codimension-two point that its defining system cannot pass
 * as the same kind of point (Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed.,
 * Springer 2004, sec. 9.5 and 10.3):
 *   TR: theta = 0 (1:1 resonance, a double multiplier +1) and theta = pi (1:2 resonance,
 *       double -1), the test functions theta and theta - pi;
 *   PD: another real multiplier at -1 (1:2 resonance) or at +1 (fold-flip), the test
 *       functions Re prod (mu_k + 1) and Re prod (mu_k - 1) over the non-critical multipliers
 *       (a complex pair contributes |mu -+ 1|^2 > 0: only real multipliers change their
 *       sign).
 * A test that is zero at the locus's first point (to 1e-5) is not used: such a locus lies on
 * the codimension-two set (an undamped Hill equation has det M = 1, so its PD points all
 * carry a double -1, a Jordan block whose computed eigenvalues split by ~1e-8 into a real or
 * a complex pair at random: the product's sign is noise). */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "cont_impl.h"

static const double kPi = 3.14159265358979323846;

/* The index in [0, n) other than skip nearest (re, im), or -1. */
static int nearest(int n, const double *mr, const double *mi, double re, double im, int skip)
{
    int best = -1;
    double db = INFINITY;
    for (int i = 0; i < n; i++) {
        double d = hypot(mr[i] - re, mi[i] - im);
        if (i != skip && d < db) {
            best = i;
            db = d;
        }
    }
    return best;
}

/* The critical multipliers of S (the orbit's, nl2 of them): a, and b (-1 on a PD locus). */
static void critical(const rc_cont *c, const rc_state *S, double theta, int *a, int *b)
{
    int n = c->nl2;
    if (c->itheta < 0) {
        *a = nearest(n, S->mr, S->mi, -1, 0, -1);
        *b = -1;
        return;
    }
    *a = nearest(n, S->mr, S->mi, cos(theta), sin(theta), -1);
    *b = nearest(n, S->mr, S->mi, cos(theta), -sin(theta), *a);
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
    int a, b;
    critical(c, S, theta, &a, &b);
    double mx = 0;
    for (int i = 0; i < n; i++)
        if (i != a && i != b)
            mx = fmax(mx, hypot(S->mr[i], S->mi[i]));
    S->mu = mx;
    S->stable = S->mu < 1;
    return 0;
}

void rc_locus_end_tests(rc_cont *c, const rc_state *S, double theta, double *tf)
{
    if (c->nlt != 2)
        return;
    if (c->itheta >= 0) {
        tf[0] = theta;
        tf[1] = theta - kPi;
    } else {
        int a, b;
        critical(c, S, theta, &a, &b);
        /* complex products: a pair contributes |mu -+ 1|^2; the real part also when a pair
         * is split by the critical one (a double -1 computed as -1 +- i delta) */
        double complex pp = 1, pm = 1;
        for (int i = 0; i < c->nl2; i++) {
            if (i == a)
                continue;
            double complex mu = S->mr[i] + I * S->mi[i];
            pp *= mu + 1;
            pm *= mu - 1;
        }
        tf[0] = creal(pp);
        tf[1] = creal(pm);
    }
    for (int i = 0; i < 2; i++) {
        if (c->pt == 0)
            c->lt_dead[i] = !(fabs(tf[i]) > 1e-5);
        if (c->lt_dead[i])
            tf[i] = NAN;
    }
}

/* TR ends: the locus turns back on itself at theta = 0 and pi (rc_locus_at_end: beyond, the
 * same orbits with the conjugate pair), so the orbit and the parameters are even functions of
 * theta - pi (of theta) there. A point with |theta - pi| < EPSS is within about EPSS^2 of the
 * end in them, better than the bracket's EPSS * |DS|. It is accepted as the end where the
 * bracket cannot close, since the end itself is a singular point of the locus's system: with
 * EPSS = 1e-9 the trial points of a bracket 2e-11 wide (the test function 1e-10) leave the
 * bracket or do not converge, depending on the rounding of the stage blocks' LU. PD ends
 * (another real multiplier at -1 or +1) cross the test's zero transversally: 0. */
double rc_locus_end_ftol(const rc_cont *c, int i)
{
    (void)i;
    return c->itheta >= 0 ? c->o.epss : 0;
}

int rc_locus_at_end(rc_cont *c, const rc_state *S)
{
    int k = TF_NFIXED + c->o.nuzr + c->o.nstop;
    for (int i = 0; c->itheta >= 0 && i < c->nlt; i++)
        if (fabs(S->tf[k + i]) < 1e-4)
            return 1;
    return 0;
}

const char *rc_locus_end_name(const rc_cont *c, int i)
{
    if (c->itheta < 0)
        return i == 0 ? "1:2 resonance (a second multiplier at -1): the PD locus ends"
                      : "fold-flip (a multiplier at +1): the PD locus ends";
    return i == 0 ? "1:1 resonance (theta = 0, a double multiplier +1): the TR locus ends"
                  : "1:2 resonance (theta = pi, a double multiplier -1): the TR locus ends";
}
