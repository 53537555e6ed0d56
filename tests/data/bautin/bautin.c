/*
 * The Bautin normal form r' = r (b1 + b2 r^2 - r^4), phi' = 1 in Cartesian coordinates (x, y),
 * with two linear blocks that vanish on its cycles r^2 = rho = (b2 +- sqrt(b2^2 + 4 b1)) / 2
 * (period 2 pi, nontrivial multiplier exp(4 pi rho (b2 - 2 rho)), fold of cycles on
 * b1 = -b2^2 / 4):
 *   a Moebius block (p1, p2): a plane turned by half a revolution per revolution of the
 *     cycle, with the rates a1 = c1 + r^2 and a2 = -1/2 along its axes: the multipliers
 *     -exp(2 pi a1) and -exp(2 pi a2), so a period doubling on c1 = -rho;
 *   a rotating block (q1, q2) with the rate c2 + r^2 and the angular velocity om: the
 *     multipliers exp(2 pi (c2 + rho)) exp(+-2 pi om i), a torus bifurcation on c2 = -rho
 *     with theta = 2 pi om (om = 3/10 by default).
 * On the fold of cycles the Moebius multiplier is -1 at b2 = -2 c1 (fold-flip) and the
 * rotating pair on the unit circle at b2 = -2 c2 (fold-Neimark-Sacker). With k > 0 (and a
 * forcing period 2 pi) the phase is locked to t by -k sin(phi - t): the same circles as forced
 * orbits. tests/test_locus_cycles.c includes this file; bautin.ini runs it from the command
 * line (k = 0: autonomous).
 */
#include <math.h>
#include <string.h>

#include <ridecont.h>

static int bautin_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                      void *ctx)
{
    (void)Jp;
    (void)ctx;
    const int n = 6;
    const double a2 = -0.5;
    double x = u[0], y = u[1], p1 = u[2], p2 = u[3], q1 = u[4], q2 = u[5];
    double b1 = p[0], b2 = p[1], c1 = p[2], c2 = p[3];
    double r2 = x * x + y * y, r = sqrt(r2), g = b1 + b2 * r2 - r2 * r2;
    double cx = x / r, sy = y / r, a1 = c1 + r2, m = (a1 + a2) / 2, d = (a1 - a2) / 2;
    double s = c2 + r2, k = p[4], om = p[5];
    /* forced variant: the phase phi locked to t by -k sin(phi - t) */
    double ct = cos(t), st = sin(t), ls = (y * ct - x * st) / r;
    f[0] = x * g - y + k * ls * y;
    f[1] = y * g + x - k * ls * x;
    f[2] = -p2 / 2 + m * p1 + d * (cx * p1 + sy * p2);
    f[3] = p1 / 2 + m * p2 + d * (sy * p1 - cx * p2);
    f[4] = s * q1 - om * q2;
    f[5] = om * q1 + s * q2;
    if (!J)
        return 0;
    memset(J, 0, sizeof(double) * n * n);
#define JE(i, j) J[(i) + n * (j)]
    double gx = 2 * x * (b2 - 2 * r2), gy = 2 * y * (b2 - 2 * r2), r3 = r2 * r;
    double e = cx * p1 + sy * p2, h = sy * p1 - cx * p2;
    double lx = -st / r - (y * ct - x * st) * x / r3, ly = ct / r - (y * ct - x * st) * y / r3;
    JE(0, 0) = g + x * gx + k * y * lx;
    JE(0, 1) = x * gy - 1 + k * (ls + y * ly);
    JE(1, 0) = y * gx + 1 - k * (ls + x * lx);
    JE(1, 1) = g + y * gy - k * x * ly;
    JE(2, 0) = x * p1 + x * e + d * (y * y * p1 - x * y * p2) / r3;
    JE(2, 1) = y * p1 + y * e + d * (-x * y * p1 + x * x * p2) / r3;
    JE(3, 0) = x * p2 + x * h + d * (-x * y * p1 - y * y * p2) / r3;
    JE(3, 1) = y * p2 + y * h + d * (x * x * p1 + x * y * p2) / r3;
    JE(2, 2) = m + d * cx;
    JE(2, 3) = -0.5 + d * sy;
    JE(3, 2) = 0.5 + d * sy;
    JE(3, 3) = m - d * cx;
    JE(4, 0) = 2 * x * q1;
    JE(4, 1) = 2 * y * q1;
    JE(5, 0) = 2 * x * q2;
    JE(5, 1) = 2 * y * q2;
    JE(4, 4) = s;
    JE(4, 5) = -om;
    JE(5, 4) = om;
    JE(5, 5) = s;
#undef JE
    return 0;
}

/* the outer cycle r^2 = rho+ at phase 0 */
static double bautin_rho(double b1, double b2, int outer)
{
    return (b2 + (outer ? 1 : -1) * sqrt(b2 * b2 + 4 * b1)) / 2;
}
static int bautin_start(double t, const double *p, double *u, void *ctx)
{
    (void)ctx;
    double a = sqrt(bautin_rho(p[0], p[1], 1));
    memset(u, 0, sizeof(double) * 6);
    u[0] = a * cos(t);
    u[1] = a * sin(t);
    return 0;
}
static int bautin_period(const double *p, double *T, void *ctx)
{
    (void)p;
    (void)ctx;
    *T = 2 * M_PI;
    return 0;
}
/* The system with the parameters b1, b2, c1, c2, k, om = p[0..5] (forced when k > 0); NULL
 * when out of memory. */
static rc_system *bautin_create(const double *p)
{
    static const char *const state[] = {"x", "y", "p1", "p2", "q1", "q2"};
    static const char *const par[] = {"b1", "b2", "c1", "c2", "k", "om"};
    rc_system *s = rc_system_create(6, 6);
    if (!s)
        return NULL;
    rc_system_set_name(s, "Bautin normal form with a Moebius and a rotating block");
    rc_system_set_rhs(s, bautin_rhs, RC_DERIV_DFDU);
    for (int i = 0; i < 6; i++)
        rc_system_set_par(s, i, par[i], p[i]);
    for (int i = 0; i < 6; i++)
        rc_system_set_state_name(s, i, state[i]);
    rc_system_set_start(s, bautin_start);
    if (p[4] > 0)
        rc_system_set_forcing_period(s, bautin_period);
    return s;
}

rc_system *ridecont_system(void)
{
    static const double p0[] = {0.1, 1.0, -0.45, -0.7, 0.0, 0.3};
    return bautin_create(p0);
}
