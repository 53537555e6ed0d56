/* model/vehicle — the force laws' evaluation functions (doc/models.md, "Force laws"; the
 * formulas are a contract), shared by the law descriptors (vehicle_laws.c) and the assembly
 * (vehicle.c), which calls them directly so that they inline into its element loop: the same
 * operations on the same operands either way, so the same values bit for bit. Each function
 * writes F, dF/ds and dF/ds' (all non-NULL), allocates nothing and never fails for finite
 * input. */
#ifndef RC_MODEL_VEHICLE_LAWS_IMPL_H
#define RC_MODEL_VEHICLE_LAWS_IMPL_H

#include <math.h>

#include "vehicle.h"

/* Inlined always where the compiler supports the request (GCC, Clang): the assembly's element
 * loop calls the laws through a switch, and a call would cost more than most laws. */
#if defined(__GNUC__)
#define RC_LAW_INLINE static inline __attribute__((always_inline))
#else
#define RC_LAW_INLINE static inline
#endif

/* The laws by number, for a switch in the assembly's element loop (rc_veh_law_id). */
enum {
    LAW_SPRING,
    LAW_POLY,
    LAW_TABLE,
    LAW_STOP_BUMP,
    LAW_STOP_REBOUND,
    LAW_DAMPER,
    LAW_ASYMMETRIC,
    LAW_DIGRESSIVE,
    LAW_ASYM_DIGRESSIVE,
    LAW_DAMPER_TABLE
};

/* The number of a law descriptor (LAW_*), -1 for a descriptor that is not one of the
 * library's. */
int rc_veh_law_id(const rc_law_type *law);

/* rc_softplus(y) into *sp and rc_sigmoid(y) into *sg from one exponential, e^-|y|: the same
 * operations on the same operands as the two functions, so the same values bit for bit. A
 * stop's force and stiffness need both at every evaluation. */
RC_LAW_INLINE void softplus_sigmoid(double y, double *sp, double *sg)
{
    double e = exp(-fabs(y));
    /* max(y, 0) as fmax gives it (fmax is a library call; the sign of a zero y cannot show:
     * log1p(1) is added). log1p(e) = e - e^2/2 + ... is e itself, correctly rounded, for
     * e < 2^-54 (glibc returns its argument there): far from a stop's contact, |y| > 37.4,
     * where most of its evaluations are, the call is skipped with the same value. */
    *sp = (y > 0 ? y : 0.0) + (e < 0x1p-54 ? e : log1p(e));
    *sg = y >= 0 ? 1.0 / (1.0 + e) : e / (1.0 + e);
}

/* tanh(y) into *th and 1 - tanh(y)^2 into *sech2 from one exponential, e = e^-2|y|:
 * tanh |y| = (1 - e)/(1 + e) and 1 - tanh^2 y = 4 e/(1 + e)^2. The laws use tanh only as
 * 1 +- tanh, c tanh and 1 - tanh^2, where an absolute error of a few ulp(1) is all they need:
 * this is within 4 ulp(1) = 8.9e-16 of tanh over the whole line (tests/test_model.c), and the
 * second value keeps its relative accuracy for large |y| (1 - th * th would cancel to 0 from
 * |y| = 19). It costs one exp and one division, less than half the instructions of glibc's
 * tanh, which calls expm1, and a shorter dependency chain. Finite for every finite y (e underflows to 0 beyond
 * |y| = 372: th = +-1, sech2 = 0); tiny y give th = 0 (absolute error |y|). */
RC_LAW_INLINE void tanh_sech2(double y, double *th, double *sech2)
{
    double e = exp(-2 * fabs(y)), r = 1 / (1 + e), t = (1 - e) * r;
    *th = y < 0 ? -t : t;
    *sech2 = 4 * e * r * r;
}

/* max(x, 0) with its corner rounded over [-w/2, w/2], and its derivative into *d; w <= 0: the
 * sharp ramp. With h = w/2 and t = x/h inside the interval the rounding is the quartic
 *   R(x) = h (1 + t)^3 (3 - t) / 16,   R'(x) = (1 + t)^2 (2 - t) / 4   (the smoothstep),
 * R''(x) = 3 (1 - t^2) / (4 h): R, R' and R'' meet 0 and x, 0 and 1, 0 and 0 at t = -1 and 1, so
 * the rounded ramp is C2 and exact outside the interval (doc/models.md, "Force laws"). C2 and not
 * just C1 because the loci's extended systems contain the Jacobian, whose derivative is then
 * continuous (doc/methods.md). R'(x) + R'(-x) = 1, so R(x) - R(-x) = x: a knee pair at +-v_knee
 * keeps a law odd. */
RC_LAW_INLINE double ramp(double x, double w, double *d)
{
    if (w <= 0) {
        *d = x > 0 ? 1.0 : 0.0;
        return x > 0 ? x : 0.0;
    }
    double h = 0.5 * w;
    if (x <= -h) {
        *d = 0;
        return 0;
    }
    if (x >= h) {
        *d = 1;
        return x;
    }
    double t = x / h, a = 1 + t;
    *d = 0.25 * a * a * (2 - t);
    return h * a * a * a * (3 - t) / 16;
}

RC_LAW_INLINE void spring_eval(double s, double v, const double *c, double *F, double *Fs,
                               double *Fv)
{
    (void)v;
    *F = c[1] + c[0] * s;
    *Fs = c[0];
    *Fv = 0;
}

RC_LAW_INLINE void poly_eval(double s, double v, const double *c, double *F, double *Fs, double *Fv)
{
    (void)v;
    *F = s * (c[0] + s * (c[1] + s * c[2]));
    *Fs = c[0] + s * (2 * c[1] + 3 * s * c[2]);
    *Fv = 0;
}

/* piecewise linear through (x_i, y_i), i = 0..n-1, as a sum of ramps at the interior points */
RC_LAW_INLINE double table_value(double x, const double *c, double *d)
{
    int n = (int)c[0];
    double w = c[1];
    const double *xs = c + 2, *ys = c + 2 + n;
    double m_prev = (ys[1] - ys[0]) / (xs[1] - xs[0]);
    double y = ys[0] + m_prev * (x - xs[0]);
    double dy = m_prev;
    for (int k = 1; k < n - 1; k++) {
        double m = (ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k]);
        double dr, r = ramp(x - xs[k], w, &dr);
        y += (m - m_prev) * r;
        dy += (m - m_prev) * dr;
        m_prev = m;
    }
    *d = dy;
    return y;
}

RC_LAW_INLINE void table_eval(double s, double v, const double *c, double *F, double *Fs,
                              double *Fv)
{
    (void)v;
    *F = table_value(s, c, Fs);
    *Fv = 0;
}

RC_LAW_INLINE void stop_bump_eval(double s, double v, const double *c, double *F, double *Fs,
                                  double *Fv)
{
    (void)v;
    double d = c[0], k = c[1], w = c[2];
    *Fv = 0;
    if (w <= 0) {
        double x = -s - d;
        *F = x > 0 ? -k * x : 0.0;
        *Fs = x > 0 ? k : 0.0;
        return;
    }
    double sp, sg;
    softplus_sigmoid((-s - d) / w, &sp, &sg);
    *F = -k * w * sp;
    *Fs = k * sg;
}

RC_LAW_INLINE void stop_rebound_eval(double s, double v, const double *c, double *F, double *Fs,
                                     double *Fv)
{
    (void)v;
    double d = c[0], k = c[1], w = c[2];
    *Fv = 0;
    if (w <= 0) {
        double x = s - d;
        *F = x > 0 ? k * x : 0.0;
        *Fs = x > 0 ? k : 0.0;
        return;
    }
    double sp, sg;
    softplus_sigmoid((s - d) / w, &sp, &sg);
    *F = k * w * sp;
    *Fs = k * sg;
}

RC_LAW_INLINE void damper_eval(double s, double v, const double *c, double *F, double *Fs,
                               double *Fv)
{
    (void)s;
    *F = c[0] * v;
    *Fs = 0;
    *Fv = c[0];
}

RC_LAW_INLINE void asym_eval(double s, double v, const double *c, double *F, double *Fs, double *Fv)
{
    (void)s;
    double cm = 0.5 * (c[0] + c[1]), cd = 0.5 * (c[0] - c[1]), v0 = c[2];
    *Fs = 0;
    if (v0 <= 0) {
        double cv = v > 0 ? c[0] : (v < 0 ? c[1] : cm);
        *F = cv * v;
        *Fv = cv;
        return;
    }
    double th, s2;
    tanh_sech2(v / v0, &th, &s2);
    *F = (cm + cd * th) * v;
    *Fv = cm + cd * th + cd * (v / v0) * s2;
}

RC_LAW_INLINE void digressive_eval(double s, double v, const double *c, double *F, double *Fs,
                                   double *Fv)
{
    (void)s;
    double c1 = c[0], c2 = c[1], vk = c[2], w = c[3];
    double d1, d2;
    double r1 = ramp(v - vk, w, &d1), r2 = ramp(-v - vk, w, &d2);
    *F = c1 * v + (c2 - c1) * (r1 - r2);
    *Fv = c1 + (c2 - c1) * (d1 + d2);
    *Fs = 0;
}

/* the asymmetric law with a digressive knee on each side: rebound curve cr v + (crh - cr)
 * R(v - vk), jounce curve cj v - (cjh - cj) R(-v - vk), blended by (1 + tanh(v / w)) / 2 (a step
 * for w = 0); the knees are rounded over the same w. With crh = cr and cjh = cj this is exactly
 * the asymmetric law. */
RC_LAW_INLINE void asym_digressive_eval(double s, double v, const double *c, double *F, double *Fs,
                                        double *Fv)
{
    (void)s;
    double cr = c[0], cj = c[1], crh = c[2], cjh = c[3], vk = c[4], w = c[5];
    double d1, d2;
    double Dr = cr * v + (crh - cr) * ramp(v - vk, w, &d1), Drp = cr + (crh - cr) * d1;
    double Dj = cj * v - (cjh - cj) * ramp(-v - vk, w, &d2), Djp = cj + (cjh - cj) * d2;
    double b, bp;
    if (w <= 0) {
        b = v > 0 ? 1.0 : (v < 0 ? 0.0 : 0.5);
        bp = 0;
    } else {
        double th, s2;
        tanh_sech2(v / w, &th, &s2);
        b = 0.5 * (1 + th);
        bp = 0.5 * s2 / w;
    }
    *F = b * Dr + (1 - b) * Dj;
    *Fv = bp * (Dr - Dj) + b * Drp + (1 - b) * Djp;
    *Fs = 0;
}

RC_LAW_INLINE void damper_table_eval(double s, double v, const double *c, double *F, double *Fs,
                                     double *Fv)
{
    (void)s;
    *F = table_value(v, c, Fv);
    *Fs = 0;
}

#endif
