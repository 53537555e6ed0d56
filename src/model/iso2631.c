/* model/iso2631 — ISO 2631-1 and EN 12299 weighting filters evaluated on the imaginary axis;
 * Sperling's frequency weighting. */
#include "iso2631.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>

typedef struct wdef {
    double f1, f2, f3, f4, q4, f5, q5, f6, q6, k;
} wdef;

/* 0 marks an absent corner frequency */
static const wdef kWk = {0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0};
static const wdef kWd = {0.4, 100, 2.0, 2.0, 0.63, 0, 1, 0, 1, 1.0};
static const wdef kWb = {0.4, 100, 16.0, 16.0, 0.63, 2.5, 0.8, 4.0, 0.8, 1.024};

static const wdef *def_of(rc_iso_weighting w)
{
    return w == RC_ISO_WK ? &kWk : w == RC_ISO_WD ? &kWd : &kWb;
}

/* W(i 2 pi f) of a filter definition (the product of iso2631.h). */
static double complex response(const wdef *d, double f)
{
    const double tp = 2 * 3.14159265358979323846;
    double complex s = I * tp * f;
    double complex h = d->k;
    const double q12 = 1 / sqrt(2.0);
    if (d->f1 > 0) {
        double w1 = tp * d->f1;
        h *= s * s / (s * s + s * w1 / q12 + w1 * w1);
    }
    if (d->f2 > 0) {
        double w2 = tp * d->f2;
        h *= w2 * w2 / (s * s + s * w2 / q12 + w2 * w2);
    }
    if (d->f4 > 0) {
        double w4 = tp * d->f4;
        double complex num = d->f3 > 0 ? 1 + s / (tp * d->f3) : 1;
        h *= num / (1 + s / (d->q4 * w4) + s * s / (w4 * w4));
    }
    if (d->f5 > 0 && d->f6 > 0) {
        double w5 = tp * d->f5, w6 = tp * d->f6;
        h *= (s * s + s * w5 / d->q5 + w5 * w5) / (s * s + s * w6 / d->q6 + w6 * w6);
    }
    return h;
}

/* |D|^2 of the second-order factor D = s^2 + s w/q + w^2 at s = i om, x = om^2:
 * (w^2 - x)^2 + x (w/q)^2. */
static double quad_sq(double w, double q, double x)
{
    double r = w * w - x, b = w / q;
    return r * r + x * b * b;
}

/* |W(i 2 pi f)|^2 of a filter definition, f >= 0, in real arithmetic: on the imaginary axis
 * the squared modulus of each factor of iso2631.h is a rational function of x = (2 pi f)^2
 * (with D(w, q) = s^2 + s w/q + w^2, |D|^2 = quad_sq):
 *   |Hh|^2 = x^2 / |D(w1, Q1)|^2          |Hl|^2 = w2^4 / |D(w2, Q2)|^2
 *   |Ht|^2 = w4^4 (1 + x/w3^2) / |D(w4, Q4)|^2   (Ht = w4^2 (1 + s/w3) / D(w4, Q4))
 *   |Hs|^2 = |D(w5, Q5)|^2 / |D(w6, Q6)|^2
 * so that the gain needs neither complex divisions nor a modulus: about 40 operations against
 * the complex product's four complex divisions (the monitors weight ns/2 + 1 harmonics of
 * every wrms column on every point). Equal to |response(d, f)|^2 to rounding
 * (tests/test_model.c compares them from 1e-3 Hz to 3e4 Hz). */
static double gain_sq(const wdef *d, double f)
{
    const double tp = 2 * 3.14159265358979323846;
    const double q12 = 1 / sqrt(2.0);
    double om = tp * f, x = om * om, g = d->k * d->k;
    if (d->f1 > 0)
        g *= x * x / quad_sq(tp * d->f1, q12, x);
    if (d->f2 > 0) {
        double w2 = tp * d->f2, w22 = w2 * w2;
        g *= w22 * w22 / quad_sq(w2, q12, x);
    }
    if (d->f4 > 0) {
        double w4 = tp * d->f4, w42 = w4 * w4, num = 1;
        if (d->f3 > 0) {
            double w3 = tp * d->f3;
            num += x / (w3 * w3);
        }
        g *= num * (w42 * w42) / quad_sq(w4, d->q4, x);
    }
    if (d->f5 > 0 && d->f6 > 0)
        g *= quad_sq(tp * d->f5, d->q5, x) / quad_sq(tp * d->f6, d->q6, x);
    return g;
}

double rc_iso2631_gain(rc_iso_weighting w, double f)
{
    return sqrt(gain_sq(def_of(w), fabs(f)));
}

void rc_iso2631_response(rc_iso_weighting w, double f, double *re, double *im)
{
    /* a real filter: W(-f) = conj W(f) */
    double complex h = response(def_of(w), fabs(f));
    *re = creal(h);
    *im = f < 0 ? -cimag(h) : cimag(h);
}

double rc_iso2631_wk(double f, void *ctx)
{
    (void)ctx;
    return rc_iso2631_gain(RC_ISO_WK, f);
}

double rc_iso2631_wd(double f, void *ctx)
{
    (void)ctx;
    return rc_iso2631_gain(RC_ISO_WD, f);
}

void rc_iso2631_wk_response(double f, double *re, double *im, void *ctx)
{
    (void)ctx;
    rc_iso2631_response(RC_ISO_WK, f, re, im);
}

void rc_iso2631_wd_response(double f, double *re, double *im, void *ctx)
{
    (void)ctx;
    rc_iso2631_response(RC_ISO_WD, f, re, im);
}

void rc_iso2631_wb_response(double f, double *re, double *im, void *ctx)
{
    (void)ctx;
    rc_iso2631_response(RC_ISO_WB, f, re, im);
}

const char *rc_iso2631_name(rc_iso_weighting w)
{
    return w == RC_ISO_WK ? "Wk" : w == RC_ISO_WD ? "Wd" : "Wb";
}

double rc_sperling_weight(int lateral, double f)
{
    f = fabs(f);
    double f2 = f * f, num = 1.911 * f2 + 0.0625 * f2 * f2;
    double d1 = 1 - 0.277 * f2, d2 = 1.563 * f - 0.0368 * f2 * f;
    double fv = 0.588 * sqrt(num / (d1 * d1 + d2 * d2));
    return lateral ? 1.25 * fv : fv;
}

void rc_sperling_vertical(double f, double *re, double *im, void *ctx)
{
    (void)ctx;
    *re = rc_sperling_weight(0, f);
    *im = 0;
}

void rc_sperling_lateral(double f, double *re, double *im, void *ctx)
{
    (void)ctx;
    *re = rc_sperling_weight(1, f);
    *im = 0;
}

const char *rc_iso2631_comfort(double aw, char *buf, size_t len)
{
    static const struct {
        double lo, hi;
        const char *name;
    } cls[] = {{0, 0.315, "not uncomfortable"},       {0.315, 0.63, "a little uncomfortable"},
               {0.5, 1.0, "fairly uncomfortable"},    {0.8, 1.6, "uncomfortable"},
               {1.25, 2.5, "very uncomfortable"},     {2.0, INFINITY, "extremely uncomfortable"}};
    size_t k = 0;
    if (len)
        buf[0] = '\0';
    for (size_t i = 0; i < sizeof cls / sizeof cls[0]; i++)
        if (aw >= cls[i].lo && aw < cls[i].hi && k + 1 < len)
            k += (size_t)snprintf(buf + k, len - k, "%s%s", k ? " / " : "", cls[i].name);
    return buf;
}
