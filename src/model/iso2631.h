/*
 * model/iso2631 — frequency weightings of accelerations for ride comfort: ISO 2631-1 (Annex A)
 * Wk and Wd, EN 12299 Wb, as rc_weight_fn callbacks (|W|, for rc_system_set_output_weight) and
 * rc_response_fn callbacks (complex W, for rc_system_add_measure); Sperling's weighting.
 *
 * With s = i 2 pi f and w_k = 2 pi f_k:
 *   Hh = s^2 / (s^2 + s w1/Q1 + w1^2), Hl = w2^2 / (s^2 + s w2/Q2 + w2^2), Q1 = Q2 = 1/sqrt 2
 *   Ht = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)
 *   Hs = (s^2 + s w5/Q5 + w5^2) / (s^2 + s w6/Q6 + w6^2)   (gain 1 at high frequency)
 *   W  = K Hh Hl Ht Hs, a factor whose corner frequency is absent being 1
 *   Wk (vertical z): f1 0.4, f2 100, f3 12.5, f4 12.5, Q4 0.63, f5 2.37, Q5 0.91, f6 3.35,
 *                    Q6 0.91
 *   Wd (horizontal x, y): f1 0.4, f2 100, f3 2, f4 2, Q4 0.63, no upward step
 *   Wb (EN 12299:2009 Annex A, vertical comfort in rail vehicles): f1 0.4, f2 100, f3 16, f4 16,
 *                    Q4 0.63, f5 2.5, Q5 0.8, f6 4, Q6 0.8, K 1.024
 * (the formulas and values of tests/data/reference/README.md, "iso2631_weightings.json").
 *
 * The weightings live in model, not modal, because the vehicle model attaches them to its
 * outputs and model must not depend on modal.
 */
#ifndef RC_MODEL_ISO2631_H
#define RC_MODEL_ISO2631_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { RC_ISO_WK, RC_ISO_WD, RC_ISO_WB } rc_iso_weighting;

/* |W(f)| of a weighting at f Hz (any sign). */
double rc_iso2631_gain(rc_iso_weighting w, double f);
/* W(f) = *re + i *im at f Hz (W(-f) is the conjugate of W(f)). */
void rc_iso2631_response(rc_iso_weighting w, double f, double *re, double *im);
/* rc_response_fn callbacks (ctx unused): Wk, Wd and Wb. */
void rc_iso2631_wk_response(double f, double *re, double *im, void *ctx);
void rc_iso2631_wd_response(double f, double *re, double *im, void *ctx);
void rc_iso2631_wb_response(double f, double *re, double *im, void *ctx);
/* rc_weight_fn callbacks (ctx unused): |Wk(f)| and |Wd(f)|. */
double rc_iso2631_wk(double f, void *ctx);
double rc_iso2631_wd(double f, void *ctx);
/* Name ("Wk", "Wd", "Wb"). */
const char *rc_iso2631_name(rc_iso_weighting w);

/* Sperling's frequency weighting F(f) at f Hz, in the closed form of Garg and Dukkipati
 * (Dynamics of Railway Vehicle Systems, Academic Press, 1984, ch. 12) for Sperling's curve:
 *   F_vertical(f) = 0.588 sqrt((1.911 f^2 + (0.25 f^2)^2) /
 *                              ((1 - 0.277 f^2)^2 + (1.563 f - 0.0368 f^3)^2))
 *   F_lateral(f) = 1.25 F_vertical(f)
 * (lateral != 0 selects the lateral one). It enters the ride index
 * Wz = 0.896 (a^3 F(f) / f)^(1/10), a the peak acceleration in cm/s^2 of a harmonic at f Hz. */
double rc_sperling_weight(int lateral, double f);
/* rc_response_fn callbacks (real, ctx unused) of the vertical and lateral weighting. */
void rc_sperling_vertical(double f, double *re, double *im, void *ctx);
void rc_sperling_lateral(double f, double *re, double *im, void *ctx);

/* The ISO 2631-1 (Annex C) likely comfort reactions to a weighted r.m.s. acceleration a_w in
 * m/s^2, whose ranges overlap: < 0.315 not uncomfortable; 0.315-0.63 a little uncomfortable;
 * 0.5-1 fairly uncomfortable; 0.8-1.6 uncomfortable; 1.25-2.5 very uncomfortable; > 2
 * extremely uncomfortable. Writes every class whose range holds a_w ("fairly uncomfortable /
 * uncomfortable") into buf and returns buf. */
const char *rc_iso2631_comfort(double aw, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
