/*
 * The Brusselator  x' = a - (b + 1) x + x^2 y,  y' = b x - x^2 y.
 * Its equilibrium (a, b/a) has eigenvalues on the imaginary axis at b = 1 + a^2, with
 * omega0 = a: a supercritical Hopf bifurcation from which a family of stable limit cycles
 * emanates with period 2 pi / a at zero amplitude.
 */
#include <ridecont.h>

enum { A, B, NPAR };

static int rhs(double t, const double *u, const double *p, double *f, double *dfdu,
               double *dfdp, void *ctx)
{
    (void)t;
    (void)dfdp;
    (void)ctx;
    double x = u[0], y = u[1];
    f[0] = p[A] - (p[B] + 1) * x + x * x * y;
    f[1] = p[B] * x - x * x * y;
    if (dfdu) {
        dfdu[0] = -(p[B] + 1) + 2 * x * y;
        dfdu[1] = p[B] - 2 * x * y;
        dfdu[2] = x * x;
        dfdu[3] = -x * x;
    }
    return 0;
}

/* starting guess: the equilibrium */
static int start(double t, const double *p, double *u, void *ctx)
{
    (void)t;
    (void)ctx;
    u[0] = p[A];
    u[1] = p[B] / p[A];
    return 0;
}

rc_system *ridecont_system(void)
{
    rc_system *sys = rc_system_create(2, NPAR);
    if (!sys)
        return NULL;
    rc_system_set_name(sys, "Brusselator");
    rc_system_set_rhs(sys, rhs, RC_DERIV_DFDU);
    rc_system_set_par(sys, A, "a", 1.5);
    rc_system_set_par(sys, B, "b", 2.0);
    rc_system_set_state_name(sys, 0, "x");
    rc_system_set_state_name(sys, 1, "y");
    rc_system_set_start(sys, start);
    return sys;
}
