/* make bench: the cost of the vehicle model's right-hand side with its analytic Jacobian for
 * constants/bus-full.ini (14 states) against a hand-written C function of the same equations
 * (the same force laws written inline), and the time of the whole bus-full branch over
 * 0.5-30 Hz at NTST 60, NCOL 4. Prints the ratio (the goal: model / hand-written <= 1.5); it
 * asserts nothing but that both functions agree. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ridecont.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* ---- bus-full by hand: q = (z, roll, pitch, zfl, zfr, zrl, zrr); each tyre with its
 * lift-off table (scaled by the parameter liftoff) ---- */
typedef struct corner {
    double x, y, k, cr, cj, crh, cjh, vk, w, kb, kr, mw, kt;
    double s0, fl; /* lift-off table: the static compression and the force 0.1 m beyond it */
} corner;

static const corner kC[4] = {
    {3.658, 0.80, 1.5e5, 13000, 5500, 6000, 2500, 0.3, 0.05, 1.5e6, 2.0e6, 350, 0.95e6, 0.027149,
     -95000},
    {3.658, -0.80, 1.5e5, 13000, 5500, 6000, 2500, 0.3, 0.05, 1.5e6, 2.0e6, 350, 0.95e6, 0.027149,
     -95000},
    {-2.242, 0.65, 2.5e5, 20800, 8800, 9600, 4000, 0.3, 0.05, 2.0e6, 2.5e6, 600, 1.9e6, 0.022297,
     -190000},
    {-2.242, -0.65, 2.5e5, 20800, 8800, 9600, 4000, 0.3, 0.05, 2.0e6, 2.5e6, 600, 1.9e6, 0.022297,
     -190000}};

static inline double ramp(double x, double w, double *d)
{
    double h = 0.5 * w;
    if (x <= -h) {
        *d = 0;
        return 0;
    }
    if (x >= h) {
        *d = 1;
        return x;
    }
    /* the C2 rounding: (x + h)^3 (3h - x) / (16 h^3), written independently of the library's */
    double xp = x + h, h3 = h * h * h;
    *d = xp * xp * (2 * h - x) / (4 * h3);
    return xp * xp * xp * (3 * h - x) / (16 * h3);
}

static inline double sp(double y)
{
    return fmax(y, 0.0) + log1p(exp(-fabs(y)));
}
static inline double sg(double y)
{
    if (y >= 0)
        return 1 / (1 + exp(-y));
    double e = exp(y);
    return e / (1 + e);
}

static void hand_rhs(double t, const double *u, const double *p, double *f, double *J)
{
    const int n = 14;
    const double M = 12000, Ixx = 1.8e4, Iyy = 1.45e5, wst = 0.002;
    double freq = p[0], A = p[1] * p[7], eps = p[2], lift = p[5];
    const double *q = u, *v = u + 7;
    for (int i = 0; i < 7; i++)
        f[i] = v[i];
    double Fz = 0, Mx = 0, My = 0;
    memset(J, 0, sizeof(double) * n * n);
    for (int i = 0; i < 7; i++)
        J[i + n * (7 + i)] = 1;
    double w = 2 * M_PI * freq, r = A * sin(w * t), rd = A * w * cos(w * t);
    for (int c = 0; c < 4; c++) {
        const corner *k = &kC[c];
        double g[4] = {1, k->y, -k->x, -1};
        int idx[4] = {0, 1, 2, 3 + c};
        double s = q[0] + k->y * q[1] - k->x * q[2] - q[3 + c];
        double sd = v[0] + k->y * v[1] - k->x * v[2] - v[3 + c];
        /* spring, asymmetric digressive damper, bump and rebound stops */
        double F = k->k * s, Fs = k->k;
        double d1, d2, th = tanh(sd / k->w), b = 0.5 * (1 + th), bp = 0.5 * (1 - th * th) / k->w;
        double Dr = k->cr * sd + (k->crh - k->cr) * ramp(sd - k->vk, k->w, &d1);
        double Dj = k->cj * sd - (k->cjh - k->cj) * ramp(-sd - k->vk, k->w, &d2);
        double Fd = b * Dr + (1 - b) * Dj;
        double Fv = bp * (Dr - Dj) + b * (k->cr + (k->crh - k->cr) * d1) +
                    (1 - b) * (k->cj + (k->cjh - k->cj) * d2);
        F += eps * Fd;
        Fv *= eps;
        double yb = (-s - 0.06) / wst, yr = (s - 0.08) / wst;
        F += -k->kb * wst * sp(yb) + k->kr * wst * sp(yr);
        Fs += k->kb * sg(yb) + k->kr * sg(yr);
        /* generalized forces -F g, divided by the masses */
        Fz -= F;
        Mx -= F * k->y;
        My += F * k->x;
        double mass[4] = {M, Ixx, Iyy, k->mw};
        for (int a = 0; a < 4; a++)
            for (int bb = 0; bb < 4; bb++) {
                J[7 + idx[a] + n * idx[bb]] -= Fs * g[a] * g[bb] / mass[a];
                J[7 + idx[a] + n * (7 + idx[bb])] -= Fv * g[a] * g[bb] / mass[a];
            }
        /* the wheel: +F from the suspension, the tyre and its lift-off table (points s0 - 0.1,
         * s0, s0 + 0.1 with forces 0, 0, fl: one rounded corner at s0, slope fl / 0.1 beyond) */
        double st = q[3 + c] - (c == 0 ? r : 0);
        (void)rd;
        double dl, m = k->fl / ((k->s0 + 0.1) - k->s0);
        double Ft = k->kt * st + lift * m * ramp(st - k->s0, wst, &dl);
        double Fts = k->kt + lift * m * dl;
        f[7 + 3 + c] = (F - Ft) / k->mw;
        J[7 + 3 + c + n * (3 + c)] -= Fts / k->mw;
    }
    f[7] = Fz / M;
    f[8] = Mx / Ixx;
    f[9] = My / Iyy;
}

int main(void)
{
    rc_error err;
    rc_conf *conf = rc_conf_read("constants/bus-full.ini", &err);
    if (!conf) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    rc_model_options opt = {.incdir = "", .linear = 0};
    rc_model *m = rc_model_load(conf, &opt, NULL, &err);
    if (!m) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    rc_system *sys = rc_model_system(m);
    rc_vehicle *v = rc_model_vehicle(m);
    rc_vehicle_work *w = rc_vehicle_work_create(v);
    int n = rc_system_dim(sys), np = rc_system_npar(sys);
    double p[16], u[14], f1[14], f2[14], J1[196], J2[196];
    rc_system_get_pars(sys, p);
    /* the hand-written function reads freq, amp, eps, liftoff, excitation at these indices */
    if (n != 14 || np != 8 || rc_system_find_par(sys, "freq") != 0 ||
        rc_system_find_par(sys, "amp") != 1 || rc_system_find_par(sys, "eps") != 2 ||
        rc_system_find_par(sys, "liftoff") != 5 || rc_system_find_par(sys, "excitation") != 7) {
        fprintf(stderr, "bench_model: bus-full.ini changed; update the hand-written equations\n");
        return 1;
    }
    p[0] = 7.3;
    /* agreement at states that reach the stops and the digressive branches */
    double maxd = 0;
    for (int k = 0; k < 50; k++) {
        for (int i = 0; i < n; i++)
            u[i] = 0.08 * sin(0.7 * i + 0.37 * k) * (i >= 7 ? 8 : 1);
        double t = 0.013 * k;
        rc_vehicle_eval(v, w, t, u, p, f1, J1);
        hand_rhs(t, u, p, f2, J2);
        for (int i = 0; i < n; i++)
            maxd = fmax(maxd, fabs(f1[i] - f2[i]) / (1 + fabs(f2[i])));
        for (int i = 0; i < n * n; i++)
            maxd = fmax(maxd, fabs(J1[i] - J2[i]) / (1 + fabs(J2[i])));
    }
    printf("bus-full right-hand side + Jacobian (14 states): model vs hand-written C\n");
    printf("  largest relative difference of f and J over 50 states: %.2e\n", maxd);
    if (maxd > 1e-10) {
        fprintf(stderr, "bench_model: the two functions disagree\n");
        return 1;
    }
    const int N = 400000;
    double acc = 0, best_m = INFINITY, best_h = INFINITY;
    for (int rep = 0; rep < 5; rep++) {
        double t0 = now();
        for (int k = 0; k < N; k++) {
            u[k % n] += 1e-9;
            rc_vehicle_eval(v, w, 1e-5 * k, u, p, f1, J1);
            acc += f1[7] + J1[7 * 14 + 7];
        }
        double t1 = now();
        for (int k = 0; k < N; k++) {
            u[k % n] += 1e-9;
            hand_rhs(1e-5 * k, u, p, f2, J2);
            acc += f2[7] + J2[7 * 14 + 7];
        }
        double t2 = now();
        best_m = fmin(best_m, (t1 - t0) / N);
        best_h = fmin(best_h, (t2 - t1) / N);
    }
    printf("  model:        %8.1f ns per evaluation (best of 5 x %d)\n", 1e9 * best_m, N);
    printf("  hand-written: %8.1f ns per evaluation\n", 1e9 * best_h);
    printf("  ratio model / hand-written: %.2f (goal <= 1.5)%s\n", best_m / best_h,
           acc == 12345.678 ? " " : "");
    /* the same evaluation through the engine's entry point (finite checks, no dfdp) */
    rc_syswork *sw = rc_syswork_create(sys);
    double t0 = now();
    for (int k = 0; k < N; k++)
        rc_system_eval(sys, sw, 1e-5 * k, u, p, f1, J1, 0, NULL, NULL, NULL, &err);
    printf("  through rc_system_eval: %8.1f ns per evaluation\n", 1e9 * (now() - t0) / N);
    rc_syswork_free(sw);
    /* the whole bus-full branch: 0.5-30 Hz, NTST 60, NCOL 4 */
    rc_cont *c = rc_cont_create(sys);
    rc_conf_sec *run = rc_conf_find(conf, "run", NULL);
    for (int k = 0; run && k < run->nkv; k++)
        rc_cont_set(c, run->kv[k].key, run->kv[k].value);
    rc_cont_set(c, "NTST", "60");
    rc_cont_set(c, "NCOL", "4");
    t0 = now();
    int st = rc_cont_run(c);
    double tb = now() - t0;
    printf("bus-full branch 0.5-30 Hz, NTST 60, NCOL 4: %d points in %.3f s (status %s; the "
           "target: <= 1 s)\n",
           rc_cont_points(c), tb, rc_status_str(st));
    rc_cont_free(c);
    rc_vehicle_work_free(w);
    rc_model_free(m);
    rc_conf_free(conf);
    return 0;
}
