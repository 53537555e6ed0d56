/*
 * The forced Duffing oscillator
 *     x'' + 2 zeta x' + x + gamma x^3 = F cos(omega t)
 * as a user system for ridecont: the state is u = (x, v), the forcing period 2 pi / omega, with
 * analytic df/du, df/dp and df/dt, the forcing's sine and cosine by rc_sincos (ridecont.h: both
 * in one call, half the time of libm's).
 * `ridecont run duffing.ini` compiles this file and continues its periodic response in omega.
 */
#include <math.h>
#include <ridecont.h>

enum { ZETA, GAMMA, FORCE, OMEGA, NPAR };

static int rhs(double t, const double *u, const double *p, double *f, double *dfdu,
               double *dfdp, void *ctx)
{
    (void)ctx;
    /* the forcing's sine and cosine in one call: f, df/dF and df/domega use them */
    double x = u[0], v = u[1], sn, c;
    rc_sincos(p[OMEGA] * t, &sn, &c);
    f[0] = v;
    f[1] = -2 * p[ZETA] * v - x - p[GAMMA] * x * x * x + p[FORCE] * c;
    if (dfdu) { /* column-major: dfdu[i + 2*j] = df_i/du_j */
        dfdu[0] = 0;
        dfdu[1] = -1 - 3 * p[GAMMA] * x * x;
        dfdu[2] = 1;
        dfdu[3] = -2 * p[ZETA];
    }
    if (dfdp) {
        for (int k = 0; k < 2 * NPAR; k++)
            dfdp[k] = 0;
        dfdp[1 + 2 * ZETA] = -2 * v;
        dfdp[1 + 2 * GAMMA] = -x * x * x;
        dfdp[1 + 2 * FORCE] = c;
        dfdp[1 + 2 * OMEGA] = -p[FORCE] * t * sn;
    }
    return 0;
}

/* df/dt at fixed (x, v): the forcing's rate. The collocation Jacobian needs it because the
 * forcing period 2 pi / omega moves with omega; given, it saves two right-hand-side calls a
 * collocation point that central differences in t would take. */
static int dfdt(double t, const double *u, const double *p, double *ft, void *ctx)
{
    (void)u;
    (void)ctx;
    double sn, cs;
    rc_sincos(p[OMEGA] * t, &sn, &cs);
    ft[0] = 0;
    ft[1] = -p[FORCE] * p[OMEGA] * sn;
    return 0;
}

static int period(const double *p, double *T, void *ctx)
{
    (void)ctx;
    *T = 2 * M_PI / p[OMEGA];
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
    rc_system *sys = rc_system_create(2, NPAR);
    if (!sys)
        return NULL;
    static const char *const out[] = {"x"};
    rc_system_set_name(sys, "forced Duffing oscillator");
    rc_system_set_rhs(sys, rhs, RC_DERIV_DFDU | RC_DERIV_DFDP);
    rc_system_set_dfdt(sys, dfdt);
    rc_system_set_par(sys, ZETA, "zeta", 0.05);
    rc_system_set_par(sys, GAMMA, "gamma", 1.0);
    rc_system_set_par(sys, FORCE, "F", 0.5);
    rc_system_set_par(sys, OMEGA, "omega", 0.2);
    rc_system_set_state_name(sys, 0, "x");
    rc_system_set_state_name(sys, 1, "v");
    rc_system_set_forcing_period(sys, period);
    rc_system_set_outputs(sys, 1, out, outputs);
    rc_system_set_excitation_par(sys, FORCE);
    return sys;
}
