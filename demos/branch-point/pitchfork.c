/*
 * A forced pitchfork: the second state is driven by the forcing, the first has the normal form
 * of a symmetry-breaking bifurcation,
 *     u1' = p u1 - u1^3,   u2' = -u2 + cos t     (forcing period 2 pi),
 * so the periodic responses are u1 = 0 and, for p > 0, u1 = +-sqrt(p), with
 * u2 = (cos t + sin t) / 2 on all of them. The branch u1 = 0 continued in p has a branch point
 * (BP) at p = 0; restarting from its label switches to u1 = sqrt(p).
 */
#include <math.h>
#include <ridecont.h>

static int rhs(double t, const double *u, const double *p, double *f, double *dfdu,
               double *dfdp, void *ctx)
{
    (void)ctx;
    f[0] = p[0] * u[0] - u[0] * u[0] * u[0];
    f[1] = -u[1] + cos(t);
    if (dfdu) { /* column-major */
        dfdu[0] = p[0] - 3 * u[0] * u[0];
        dfdu[1] = 0;
        dfdu[2] = 0;
        dfdu[3] = -1;
    }
    if (dfdp) {
        dfdp[0] = u[0];
        dfdp[1] = 0;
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

static int outputs(double t, const double *u, const double *p, double *y, void *ctx)
{
    (void)t;
    (void)p;
    (void)ctx;
    y[0] = u[0];
    return 0;
}

rc_system *ridecont_system(void)
{
    rc_system *sys = rc_system_create(2, 1);
    if (!sys)
        return NULL;
    static const char *const out[] = {"u1"};
    rc_system_set_name(sys, "forced pitchfork");
    rc_system_set_rhs(sys, rhs, RC_DERIV_DFDU | RC_DERIV_DFDP);
    rc_system_set_par(sys, 0, "p", -0.5);
    rc_system_set_forcing_period(sys, period);
    rc_system_set_outputs(sys, 1, out, outputs);
    return sys;
}
