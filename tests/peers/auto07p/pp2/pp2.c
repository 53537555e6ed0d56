/*
 * AUTO-07p demo pp2: a predator-prey model with harvesting of the prey (fish, sharks):
 *     u1' = p2 u1 (1 - u1) - u1 u2 - quota (1 - exp(-p3 u1))
 *     u2' = -u2 + p4 u1 u2
 * AUTO's STPNT: u = 0, quota = 0, p2 = 3, p3 = 5, p4 = 3 (AUTO's parameter name for PAR(1)
 * is `quota`). AUTO's user function PAR(9) (PVLS: the fish at t = 0), on which the first run
 * stops, is the user column fish0.
 */
#include <math.h>
#include "../peer.h"

enum { QUOTA, P2, P3, P4, NPAR };

static int rhs(double t, const double *u, const double *p, double *f, double *dfdu, double *dfdp,
               void *ctx)
{
    (void)t;
    (void)dfdp;
    (void)ctx;
    double e = exp(-p[P3] * u[0]);
    f[0] = p[P2] * u[0] * (1 - u[0]) - u[0] * u[1] - p[QUOTA] * (1 - e);
    f[1] = -u[1] + p[P4] * u[0] * u[1];
    if (dfdu) { /* column-major */
        dfdu[0] = p[P2] * (1 - 2 * u[0]) - u[1] - p[QUOTA] * p[P3] * e;
        dfdu[1] = p[P4] * u[1];
        dfdu[2] = -u[0];
        dfdu[3] = -1 + p[P4] * u[0];
    }
    return 0;
}

/* AUTO's PVLS of pp2: PAR(9) = GETP('BV0', 1, U), the fish at t = 0 (the equilibrium's fish),
 * here the user column fish0 */
static int fish0(const rc_sol *sol, double *value, void *ctx)
{
    (void)ctx;
    *value = sol->u[0];
    return 0;
}

rc_system *ridecont_system(void)
{
    static const char *const par[] = {"quota", "p2", "p3", "p4"};
    static const double p0[] = {0.0, 3.0, 5.0, 3.0};
    static const char *const state[] = {"fish", "sharks"};
    static const double u0[] = {0, 0};
    static const peer_stpnt stpnt = {
        "AUTO-07p pp2: predator-prey with harvesting", 2, 4, par, p0, state, u0};
    rc_system *sys = peer_system(&stpnt, rhs);
    if (sys && rc_system_add_column(sys, "fish0", "", fish0)) {
        rc_system_free(sys);
        return NULL;
    }
    return sys;
}
