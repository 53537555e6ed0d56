/*
 * sincos_impl.h — rc_sincos's body (base.h) as an inline function for the library's own hot
 * loops (the vehicle models' inputs), private to the library.
 *
 * x is reduced to r = x - k pi/2, |r| <= pi/4, with pi/2 in three parts (33 + 33 + 53 bits:
 * k pi/2's first two parts exact for |k| < 2^20, and r the difference of nearly equal numbers
 * without cancellation error); sin r and cos r are the degree-13 and degree-14 minimax
 * polynomials of fdlibm's kernels (their published coefficients), cos r with 1 - r^2/2's
 * rounding error carried; k mod 4 picks the signs and the swap without a branch. Below 2^-27
 * sin x is x and cos x is 1 to rounding (as libm gives them, -0 included). The reduction's
 * k comes from adding and subtracting 1.5 * 2^52, which rounds to an integer in the default
 * rounding mode, and the cosine's correction is a difference that is zero in real numbers:
 * reassociating compilers (-ffast-math) fold both away, so the library is not built so.
 */
#ifndef RC_SINCOS_IMPL_H
#define RC_SINCOS_IMPL_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#if defined(__FAST_MATH__) || defined(__ASSOCIATIVE_MATH__)
#error "sincos_impl.h needs IEEE arithmetic as written: build the library without -ffast-math"
#endif

#if defined(__GNUC__)
#define RC_SINCOS_INLINE static inline __attribute__((always_inline))
#else
#define RC_SINCOS_INLINE static inline
#endif

RC_SINCOS_INLINE void rc_sincos_inline(double x, double *sn, double *cs)
{
    double ax = fabs(x);
    if (!(ax < 1e6)) {
        *sn = sin(x);
        *cs = cos(x);
        return;
    }
    if (ax < 0x1p-27) {
        *sn = x;
        *cs = 1;
        return;
    }
    const double pio2_1 = 1.57079632673412561417e+00, pio2_2 = 6.07710050630396597660e-11,
                 pio2_3 = 2.02226624879595063154e-21, two_over_pi = 6.36619772367581382433e-01;
    /* 1.5 * 2^52 added rounds to the nearest integer, whose last bits are k's */
    const double shift = 6755399441055744.0;
    double kd = x * two_over_pi + shift;
    uint64_t kb;
    memcpy(&kb, &kd, sizeof kb);
    double k = kd - shift;
    double r = ((x - k * pio2_1) - k * pio2_2) - k * pio2_3, z = r * r;
    double ps = -1.66666666666666324348e-01 +
                z * (8.33333333332248946124e-03 +
                     z * (-1.98412698298579493134e-04 +
                          z * (2.75573137070700676789e-06 +
                               z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10))));
    double pc = 4.16666666666666019037e-02 +
                z * (-1.38888888888741095749e-03 +
                     z * (2.48015872894767294178e-05 +
                          z * (-2.75573143513906633035e-07 +
                               z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11))));
    double sr = r + r * z * ps, hz = 0.5 * z, w = 1 - hz;
    double cr = w + (((1 - w) - hz) + z * z * pc);
    unsigned q = (unsigned)kb & 3;
    double a = q & 1 ? cr : sr, b = q & 1 ? sr : cr;
    *sn = q & 2 ? -a : a;
    *cs = (q + 1) & 2 ? -b : b;
}

#endif
