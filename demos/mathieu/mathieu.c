/*
 * The (damped) Mathieu equation with an optional cubic stiffness,
 *     x'' + 2 zeta x' + (delta + eps cos t) x + beta x^3 = 0,
 * parametrically excited with period 2 pi. Its trivial solution x = 0 loses stability through
 * a Floquet multiplier -1 (period doubling) on the boundaries of the first instability tongue
 * around delta = 1/4; with beta != 0 a period-2 orbit branches off there.
 */
#include <math.h>
#include <ridecont.h>

enum { DELTA, EPS, ZETA, BETA, NPAR };

static int rhs(double t, const double *u, const double *p, double *f, double *dfdu,
               double *dfdp, void *ctx)
{
    (void)dfdp;
    (void)ctx;
    double x = u[0], v = u[1], k = p[DELTA] + p[EPS] * cos(t);
    f[0] = v;
    f[1] = -2 * p[ZETA] * v - k * x - p[BETA] * x * x * x;
    if (dfdu) {
        dfdu[0] = 0;
        dfdu[1] = -k - 3 * p[BETA] * x * x;
        dfdu[2] = 1;
        dfdu[3] = -2 * p[ZETA];
    }
    return 0;
}

static int period(const double *p, double *T, void *ctx)
{
    (void)p;
    (void)ctx;
    *T = 2 * M_PI;
    return 0;
}

rc_system *ridecont_system(void)
{
    rc_system *sys = rc_system_create(2, NPAR);
    if (!sys)
        return NULL;
    rc_system_set_name(sys, "Mathieu equation");
    rc_system_set_rhs(sys, rhs, RC_DERIV_DFDU);
    rc_system_set_par(sys, DELTA, "delta", 0.2);
    rc_system_set_par(sys, EPS, "eps", 0.0);
    rc_system_set_par(sys, ZETA, "zeta", 0.0);
    rc_system_set_par(sys, BETA, "beta", 0.0);
    rc_system_set_state_name(sys, 0, "x");
    rc_system_set_state_name(sys, 1, "v");
    rc_system_set_forcing_period(sys, period);
    return sys;
}
