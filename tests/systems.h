/* Test systems with known answers. Each builder returns a new rc_system. */
#ifndef RC_TEST_SYSTEMS_H
#define RC_TEST_SYSTEMS_H

#include <math.h>
#include <string.h>

#include "ridecont.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- forced linear oscillator x'' + 2 zeta wn x' + wn^2 x = cos(Omega t) ---- */
static int lin_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                   void *ctx)
{
    (void)Jp;
    (void)ctx;
    double z = p[0], wn = p[1], W = p[2];
    f[0] = u[1];
    f[1] = -2 * z * wn * u[1] - wn * wn * u[0] + cos(W * t);
    if (J) {
        J[0] = 0;
        J[1] = -wn * wn;
        J[2] = 1;
        J[3] = -2 * z * wn;
    }
    return 0;
}
static int lin_period(const double *p, double *T, void *ctx)
{
    (void)ctx;
    *T = 2 * M_PI / p[2];
    return 0;
}
static inline rc_system *sys_linear(double zeta, double wn, double Omega)
{
    rc_system *s = rc_system_create(2, 3);
    rc_system_set_rhs(s, lin_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "zeta", zeta);
    rc_system_set_par(s, 1, "wn", wn);
    rc_system_set_par(s, 2, "Omega", Omega);
    rc_system_set_forcing_period(s, lin_period);
    return s;
}

/* ---- stiff coupled linear system u' = S B S^-1 u + b cos(Omega t), three modes ---- */
typedef struct stiff_ctx {
    double A[36];
    double lam_re[6], lam_im[6];
} stiff_ctx;

static int stiff_rhs(double t, const double *u, const double *p, double *f, double *J,
                     double *Jp, void *ctx)
{
    (void)Jp;
    const stiff_ctx *c = ctx;
    for (int i = 0; i < 6; i++) {
        double acc = 0;
        for (int j = 0; j < 6; j++)
            acc += c->A[i + 6 * j] * u[j];
        f[i] = acc + (i == 1 ? cos(p[0] * t) : 0) + (i == 4 ? 0.3 * sin(p[0] * t) : 0);
    }
    if (J)
        memcpy(J, c->A, sizeof c->A);
    return 0;
}
static int stiff_period(const double *p, double *T, void *ctx)
{
    (void)ctx;
    *T = 2 * M_PI / p[0];
    return 0;
}
/* modes (zeta_k, wn_k); coupled by a fixed non-orthogonal similarity S */
static inline rc_system *sys_stiff(stiff_ctx *c, const double *zeta, const double *wn)
{
    double B[36] = {0}, S[36], Si[36];
    for (int k = 0; k < 3; k++) {
        int i = 2 * k;
        B[i + 6 * (i + 1)] = 1;
        B[i + 1 + 6 * i] = -wn[k] * wn[k];
        B[i + 1 + 6 * (i + 1)] = -2 * zeta[k] * wn[k];
        double re = -zeta[k] * wn[k], im = wn[k] * sqrt(1 - zeta[k] * zeta[k]);
        c->lam_re[i] = c->lam_re[i + 1] = re;
        c->lam_im[i] = im;
        c->lam_im[i + 1] = -im;
    }
    /* S = I + 0.3 * (a fixed pattern): well conditioned, not orthogonal */
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            S[i + 6 * j] = (i == j) + 0.3 * sin(1.7 * i + 2.3 * j + 0.5);
    /* Si = S^-1 by Gauss-Jordan (6x6, test only) */
    double M[72];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 12; j++)
            M[i * 12 + j] = j < 6 ? S[i + 6 * j] : (j - 6 == i);
    for (int col = 0; col < 6; col++) {
        int piv = col;
        for (int r = col + 1; r < 6; r++)
            if (fabs(M[r * 12 + col]) > fabs(M[piv * 12 + col]))
                piv = r;
        for (int j = 0; j < 12; j++) {
            double t = M[col * 12 + j];
            M[col * 12 + j] = M[piv * 12 + j];
            M[piv * 12 + j] = t;
        }
        double d = M[col * 12 + col];
        for (int j = 0; j < 12; j++)
            M[col * 12 + j] /= d;
        for (int r = 0; r < 6; r++)
            if (r != col) {
                double fct = M[r * 12 + col];
                for (int j = 0; j < 12; j++)
                    M[r * 12 + j] -= fct * M[col * 12 + j];
            }
    }
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            Si[i + 6 * j] = M[i * 12 + 6 + j];
    double SB[36];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double acc = 0;
            for (int k = 0; k < 6; k++)
                acc += S[i + 6 * k] * B[k + 6 * j];
            SB[i + 6 * j] = acc;
        }
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double acc = 0;
            for (int k = 0; k < 6; k++)
                acc += SB[i + 6 * k] * Si[k + 6 * j];
            c->A[i + 6 * j] = acc;
        }
    rc_system *s = rc_system_create(6, 1);
    rc_system_set_rhs(s, stiff_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "Omega", 1.0);
    rc_system_set_forcing_period(s, stiff_period);
    rc_system_set_context(s, c, NULL);
    return s;
}

/* ---- damped Mathieu equation x'' + 2 zeta x' + (delta + eps cos t) x + beta x^3 = 0 ---- */
static int mathieu_rhs(double t, const double *u, const double *p, double *f, double *J,
                       double *Jp, void *ctx)
{
    (void)Jp;
    (void)ctx;
    double d = p[0], e = p[1], z = p[2], b = p[3];
    f[0] = u[1];
    f[1] = -2 * z * u[1] - (d + e * cos(t)) * u[0] - b * u[0] * u[0] * u[0];
    if (J) {
        J[0] = 0;
        J[1] = -(d + e * cos(t)) - 3 * b * u[0] * u[0];
        J[2] = 1;
        J[3] = -2 * z;
    }
    return 0;
}
static int mathieu_period(const double *p, double *T, void *ctx)
{
    (void)p;
    (void)ctx;
    *T = 2 * M_PI;
    return 0;
}
static inline rc_system *sys_mathieu(double delta, double eps, double zeta)
{
    rc_system *s = rc_system_create(2, 4);
    rc_system_set_rhs(s, mathieu_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "delta", delta);
    rc_system_set_par(s, 1, "eps", eps);
    rc_system_set_par(s, 2, "zeta", zeta);
    rc_system_set_par(s, 3, "beta", 0.0);
    rc_system_set_forcing_period(s, mathieu_period);
    return s;
}

/* ---- x'' + c x' + x + x^3 = A (cos^3 t - c sin t): exact solution x = cos t at A = 1 ----
 * The linear response about x = 0 is resonant (amplitude 2.5), so the first orbit is reached
 * through the excitation homotopy in A. */
static int exact_rhs(double t, const double *u, const double *p, double *f, double *J,
                     double *Jp, void *ctx)
{
    (void)Jp;
    (void)ctx;
    double c = p[0], A = p[1], ct = cos(t);
    f[0] = u[1];
    f[1] = -c * u[1] - u[0] - u[0] * u[0] * u[0] + A * (ct * ct * ct - c * sin(t));
    if (J) {
        J[0] = 0;
        J[1] = -1 - 3 * u[0] * u[0];
        J[2] = 1;
        J[3] = -c;
    }
    return 0;
}
static inline rc_system *sys_exact(void)
{
    rc_system *s = rc_system_create(2, 2);
    rc_system_set_rhs(s, exact_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "c", 0.3);
    rc_system_set_par(s, 1, "A", 1.0);
    rc_system_set_excitation_par(s, 1);
    rc_system_set_forcing_period(s, mathieu_period);
    return s;
}

/* ---- Brusselator x' = a - (b+1) x + x^2 y, y' = b x - x^2 y: Hopf at b = 1 + a^2 ---- */
static int bruss_rhs(double t, const double *u, const double *p, double *f, double *J,
                     double *Jp, void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    double a = p[0], b = p[1], x = u[0], y = u[1];
    f[0] = a - (b + 1) * x + x * x * y;
    f[1] = b * x - x * x * y;
    if (J) {
        J[0] = -(b + 1) + 2 * x * y;
        J[1] = b - 2 * x * y;
        J[2] = x * x;
        J[3] = -x * x;
    }
    return 0;
}
static int bruss_start(double t, const double *p, double *u, void *ctx)
{
    (void)t;
    (void)ctx;
    u[0] = p[0];
    u[1] = p[1] / p[0];
    return 0;
}
static inline rc_system *sys_brusselator(double a, double b)
{
    rc_system *s = rc_system_create(2, 2);
    rc_system_set_rhs(s, bruss_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "a", a);
    rc_system_set_par(s, 1, "b", b);
    rc_system_set_start(s, bruss_start);
    return s;
}

/* ---- transcritical equilibrium u' = p u - u^2: branches u = 0 and u = p cross at p = 0 ---- */
static int transc_rhs(double t, const double *u, const double *p, double *f, double *J,
                      double *Jp, void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    f[0] = p[0] * u[0] - u[0] * u[0];
    if (J)
        J[0] = p[0] - 2 * u[0];
    return 0;
}
static inline rc_system *sys_transcritical(double p0)
{
    rc_system *s = rc_system_create(1, 1);
    rc_system_set_rhs(s, transc_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "p", p0);
    return s;
}

/* ---- forced pitchfork u1' = p u1 - u1^3, u2' = -u2 + cos t: the orbits u1 = 0 and
 * u1 = +-sqrt(p) (u2 = the forced response) meet at p = 0 ---- */
static int pitch_rhs(double t, const double *u, const double *p, double *f, double *J,
                     double *Jp, void *ctx)
{
    (void)Jp;
    (void)ctx;
    f[0] = p[0] * u[0] - u[0] * u[0] * u[0];
    f[1] = -u[1] + cos(t);
    if (J) {
        J[0] = p[0] - 3 * u[0] * u[0];
        J[1] = 0;
        J[2] = 0;
        J[3] = -1;
    }
    return 0;
}
static int two_pi_period(const double *p, double *T, void *ctx)
{
    (void)p;
    (void)ctx;
    *T = 2 * M_PI;
    return 0;
}
static inline rc_system *sys_forced_pitchfork(double p0)
{
    rc_system *s = rc_system_create(2, 1);
    rc_system_set_rhs(s, pitch_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "p", p0);
    rc_system_set_forcing_period(s, two_pi_period);
    return s;
}

/* ---- symmetric forced Duffing x'' + c x' + x + x^3 = F cos(w t), p = (w, F, c): invariant
 * under (x, t) -> (-x, t + pi / w), its symmetric orbits lose the symmetry at pitchforks ---- */
static int duffsym_rhs(double t, const double *u, const double *p, double *f, double *J,
                       double *Jp, void *ctx)
{
    (void)Jp;
    (void)ctx;
    f[0] = u[1];
    f[1] = -p[2] * u[1] - u[0] - u[0] * u[0] * u[0] + p[1] * cos(p[0] * t);
    if (J) {
        J[0] = 0;
        J[1] = -1 - 3 * u[0] * u[0];
        J[2] = 1;
        J[3] = -p[2];
    }
    return 0;
}
static int duffsym_period(const double *p, double *T, void *ctx)
{
    (void)ctx;
    *T = 2 * M_PI / p[0];
    return 0;
}
static inline rc_system *sys_duffing_sym(double w, double F, double c)
{
    rc_system *s = rc_system_create(2, 3);
    rc_system_set_rhs(s, duffsym_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "w", w);
    rc_system_set_par(s, 1, "F", F);
    rc_system_set_par(s, 2, "c", c);
    rc_system_set_forcing_period(s, duffsym_period);
    return s;
}

/* ---- pitchfork cascade u1' = u1 (p - u1^2), u2' = u2 (p - 1 - u2^2): the equilibria are
 * u1 in {0, +-sqrt(p)} times u2 in {0, +-sqrt(p - 1)}; the origin has pitchforks at p = 0
 * (u1) and p = 1 (u2), and u1 = +-sqrt(p), u2 = 0 a pitchfork at p = 1 (u2) ---- */
static int cascade_rhs(double t, const double *u, const double *p, double *f, double *J,
                       double *Jp, void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    f[0] = u[0] * (p[0] - u[0] * u[0]);
    f[1] = u[1] * (p[0] - 1 - u[1] * u[1]);
    if (J) {
        J[0] = p[0] - 3 * u[0] * u[0];
        J[1] = 0;
        J[2] = 0;
        J[3] = p[0] - 1 - 3 * u[1] * u[1];
    }
    return 0;
}
static inline rc_system *sys_cascade(double p0)
{
    rc_system *s = rc_system_create(2, 1);
    rc_system_set_rhs(s, cascade_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "p", p0);
    return s;
}

/* ---- AUTO-07p demos (equations and constants from the demos' .f90 and c. files of
 * E. J. Doedel et al., AUTO-07p: continuation and bifurcation software for ordinary
 * differential equations, Concordia University, 2007; reference values from its test log
 * test/hyper.all). Jacobians by ridecont's central differences, as AUTO's JAC = 0. ---- */

/* pp2: predator-prey with harvesting, u = (fish, sharks), p = (quota, p2, p3, p4) */
static int pp2_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                   void *ctx)
{
    (void)t, (void)J, (void)Jp, (void)ctx;
    double e = exp(-p[2] * u[0]);
    f[0] = p[1] * u[0] * (1 - u[0]) - u[0] * u[1] - p[0] * (1 - e);
    f[1] = -u[1] + p[3] * u[0] * u[1];
    return 0;
}
/* start u = (fish, 0) */
static int pp2_start(double t, const double *p, double *u, void *ctx)
{
    (void)t, (void)p;
    u[0] = *(const double *)ctx;
    u[1] = 0;
    return 0;
}
static inline rc_system *sys_pp2(double quota, double *fish)
{
    rc_system *s = rc_system_create(2, 4);
    rc_system_set_rhs(s, pp2_rhs, 0);
    rc_system_set_par(s, 0, "quota", quota);
    rc_system_set_par(s, 1, "p2", 3.0);
    rc_system_set_par(s, 2, "p3", 5.0);
    rc_system_set_par(s, 3, "p4", 3.0);
    rc_system_set_start(s, pp2_start);
    rc_system_set_context(s, fish, NULL);
    return s;
}

/* lrz: the Lorenz equations, p = (rho, beta, sigma) */
static int lrz_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                   void *ctx)
{
    (void)t, (void)J, (void)Jp, (void)ctx;
    f[0] = p[2] * (u[1] - u[0]);
    f[1] = p[0] * u[0] - u[1] - u[0] * u[2];
    f[2] = u[0] * u[1] - p[1] * u[2];
    return 0;
}
static inline rc_system *sys_lrz(void)
{
    rc_system *s = rc_system_create(3, 3);
    rc_system_set_rhs(s, lrz_rhs, 0);
    rc_system_set_par(s, 0, "rho", 0.0);
    rc_system_set_par(s, 1, "beta", 8.0 / 3.0);
    rc_system_set_par(s, 2, "sigma", 10.0);
    return s;
}

/* pp3: a three-species food chain with harvesting, p = (p1 .. p6) */
static int pp3_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                   void *ctx)
{
    (void)t, (void)J, (void)Jp, (void)ctx;
    f[0] = u[0] * (1 - u[0]) - p[3] * u[0] * u[1];
    f[1] = -p[1] * u[1] + p[3] * u[0] * u[1] - p[4] * u[1] * u[2] -
           p[0] * (1 - exp(-p[5] * u[1]));
    f[2] = -p[2] * u[2] + p[4] * u[1] * u[2];
    return 0;
}
static int pp3_start(double t, const double *p, double *u, void *ctx)
{
    (void)t, (void)p, (void)ctx;
    u[0] = 1;
    u[1] = u[2] = 0;
    return 0;
}
static inline rc_system *sys_pp3(void)
{
    static const char *const nm[6] = {"p1", "p2", "p3", "p4", "p5", "p6"};
    static const double p0[6] = {0.0, 0.25, 0.5, 4.0, 3.0, 5.0};
    rc_system *s = rc_system_create(3, 6);
    rc_system_set_rhs(s, pp3_rhs, 0);
    for (int i = 0; i < 6; i++)
        rc_system_set_par(s, i, nm[i], p0[i]);
    rc_system_set_start(s, pp3_start);
    return s;
}

/* ---- Three demos of AUTO-07p (E. J. Doedel et al., "AUTO-07P: Continuation and bifurcation
 * software for ordinary differential equations", Concordia University, 2007; demos ab, plp,
 * tor): the equations and constants of their FUNC and STPNT routines. The equilibrium
 * branches start from u = 0 (the default without a start callback) or from plp_start. ---- */

/* ab: an A -> B reaction (Uppal, Ray, Poore, "On the dynamic behaviour of continuous stirred
 * tank reactors", Chem. Eng. Sci. 29, 1974), u1' = -u1 + p1 (1 - u1) e^u2,
 * u2' = -u2 + p1 p2 (1 - u1) e^u2 - p3 u2 (parameters p1, p2, p3). */
static int ab_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                  void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    double e = exp(u[1]);
    f[0] = -u[0] + p[0] * (1 - u[0]) * e;
    f[1] = -u[1] + p[0] * p[1] * (1 - u[0]) * e - p[2] * u[1];
    if (J) {
        J[0] = -1 - p[0] * e;
        J[1] = -p[0] * p[1] * e;
        J[2] = p[0] * (1 - u[0]) * e;
        J[3] = -1 + p[0] * p[1] * (1 - u[0]) * e - p[2];
    }
    return 0;
}
static inline rc_system *sys_ab(double p2)
{
    rc_system *s = rc_system_create(2, 3);
    rc_system_set_rhs(s, ab_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "p1", 0.0);
    rc_system_set_par(s, 1, "p2", p2);
    rc_system_set_par(s, 2, "p3", 3.0);
    rc_system_set_state_name(s, 0, "u1");
    rc_system_set_state_name(s, 1, "u2");
    return s;
}

/* plp: a one-compartment activator-inhibitor system (Doedel, Keller, Kernevez, "Numerical
 * analysis and control of bifurcation problems (I)", Int. J. Bifurcation and Chaos 1, 1991),
 * s' = (s0 - s) - rh r, a' = al (a0 - a) - rh r, r = s a / (1 + s + rk s^2)
 * (parameters s0, a0, al, rh, rk). */
static int plp_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                   void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    double s = u[0], a = u[1], d = 1 + s + p[4] * s * s, r = s * a / d;
    f[0] = (p[0] - s) - p[3] * r;
    f[1] = p[2] * (p[1] - a) - p[3] * r;
    if (J) {
        double drds = (a * d - s * a * (1 + 2 * p[4] * s)) / (d * d), drda = s / d;
        J[0] = -1 - p[3] * drds;
        J[1] = -p[3] * drds;
        J[2] = -p[3] * drda;
        J[3] = -p[2] - p[3] * drda;
    }
    return 0;
}
static int plp_start(double t, const double *p, double *u, void *ctx)
{
    (void)t;
    (void)p;
    (void)ctx;
    u[0] = 45.55974;
    u[1] = 177.7987;
    return 0;
}
static inline rc_system *sys_plp(void)
{
    rc_system *s = rc_system_create(2, 5);
    rc_system_set_rhs(s, plp_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "s0", 110.0);
    rc_system_set_par(s, 1, "a0", 500.0);
    rc_system_set_par(s, 2, "al", 0.2);
    rc_system_set_par(s, 3, "rh", 2.021628);
    rc_system_set_par(s, 4, "rk", 0.1);
    rc_system_set_start(s, plp_start);
    return s;
}

/* tor: an electronic circuit (Freire, Rodriguez-Luis, Gamero, Ponce, "A case study for
 * homoclinic chaos in an autonomous electronic circuit", Physica D 62, 1993),
 * x' = (-(be + rn) x + be y - a3 x^3 + b3 (y - x)^3) / r, y' = be x - (be + ga) y - z
 * - b3 (y - x)^3, z' = y (parameters rn, be, ga, r, a3, b3). */
static int tor_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                   void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    double x = u[0], y = u[1], z = u[2], d = y - x, be = p[1], r = p[3];
    f[0] = (-(be + p[0]) * x + be * y - p[4] * x * x * x + p[5] * d * d * d) / r;
    f[1] = be * x - (be + p[2]) * y - z - p[5] * d * d * d;
    f[2] = y;
    if (J) {
        J[0] = (-(be + p[0]) - 3 * p[4] * x * x - 3 * p[5] * d * d) / r;
        J[1] = be + 3 * p[5] * d * d;
        J[2] = 0;
        J[3] = (be + 3 * p[5] * d * d) / r;
        J[4] = -(be + p[2]) - 3 * p[5] * d * d;
        J[5] = 1;
        J[6] = 0;
        J[7] = -1;
        J[8] = 0;
    }
    return 0;
}
static inline rc_system *sys_tor(void)
{
    rc_system *s = rc_system_create(3, 6);
    rc_system_set_rhs(s, tor_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "rn", -0.9);
    rc_system_set_par(s, 1, "be", 0.5);
    rc_system_set_par(s, 2, "ga", -0.6);
    rc_system_set_par(s, 3, "r", 0.6);
    rc_system_set_par(s, 4, "a3", 0.328578);
    rc_system_set_par(s, 5, "b3", 0.933578);
    return s;
}

#endif
