/*
 * floquet — Floquet multipliers of periodic orbits and eigenvalues of equilibria, stability,
 * and the bifurcation test functions built from them.
 *
 * The multipliers of an orbit are the eigenvalues of the monodromy matrix
 * M = Phi_{N-1} ... Phi_1 Phi_0, the product of the interval transfer matrices of the condensed
 * collocation system (coll). The monodromy matrix is not formed where that would lose
 * accuracy: la's periodic QZ solver (SLICOT MB03VD/MB03BD) works on the factors, so
 * multipliers spread over many decades (stiff wheel-hop modes at low forcing frequency) keep
 * their relative accuracy; consecutive factors are multiplied into one, four of them and more
 * while their product's condition number stays at most 1e4 (the whole period when it does). Should the periodic QZ
 * fail to converge, the product is formed with scaling and LAPACK's dgeev used instead, and
 * the fallback is reported through rc_floquet_used_fallback().
 *
 * Multipliers are returned sorted by decreasing modulus.
 */
#ifndef RC_FLOQUET_H
#define RC_FLOQUET_H

#include "../base/base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rc_floquet rc_floquet;
/* The typed forms of rc_errmsg and rc_errstatus for an rc_floquet. */
const char *rc_floquet_errmsg(const rc_floquet *h);
int rc_floquet_status(const rc_floquet *h);

/* Workspace for n x n transfer matrices over ntst intervals. */
rc_floquet *rc_floquet_create(int n, int ntst);
void rc_floquet_free(rc_floquet *f);
/* The n multipliers (re, im) of the product of the ntst blocks Phi (column-major n x n each, in
 * time order). Returns 0 or a negative status (message in rc_errmsg(f)). */
int rc_floquet_multipliers(rc_floquet *f, const double *Phi, double *mr, double *mi);
/* 1 when the last computation used the explicit-product fallback. */
int rc_floquet_used_fallback(const rc_floquet *f);
/* The number of factors (groups of at least four consecutive transfer matrices, longer while
 * the product's condition number is at most 1e4) the last computation gave the periodic QZ
 * method; 0 before the first. */
int rc_floquet_groups(const rc_floquet *f);

/* Eigenvalues (re, im) of an n x n matrix A (not modified), sorted by decreasing real part.
 * work needs n*n + rc_la_eig_lwork(n) doubles. */
int rc_floquet_eigenvalues(int n, const double *A, double *er, double *ei, double *work);

/* Sorts (re, im) pairs by decreasing modulus (by_modulus) or decreasing real part. */
void rc_floquet_sort(int n, double *re, double *im, int by_modulus);

/* Index of the multiplier closest to +1 (the trivial multiplier of an autonomous orbit). */
int rc_floquet_trivial_index(int n, const double *mr, const double *mi);

/* Stability of an orbit: largest modulus (excluding the trivial multiplier when autonomous) and
 * 1 when all those are < 1. tol widens the unit circle: |mu| < 1 + tol counts as stable only
 * for tol > 0 (use 0 for the strict test). */
double rc_floquet_max_modulus(int n, const double *mr, const double *mi, int autonomous);
int rc_floquet_stable(int n, const double *mr, const double *mi, int autonomous);
/* Stability of an equilibrium: largest real part, stable when < 0. */
double rc_floquet_max_real(int n, const double *er);

/* Test functions (continuous in the multipliers; a sign change brackets the bifurcation):
 *   PD: prod (1 + mu_i) / max(1, |mu_i|)                 = 0 at a multiplier -1 (det(M + I))
 *   TR: prod_{i<j} (mu_i mu_j - 1) / max(1, |mu_i mu_j|) = 0 at a pair on the unit circle
 *   HB: prod_{i<j} (l_i + l_j) / max(1, |l_i| + |l_j|)   = 0 at a pair on the imaginary axis
 * The trivial multiplier of autonomous orbits is left out (skip = its index, or -1). */
double rc_floquet_test_pd(int n, const double *mr, const double *mi, int skip);
double rc_floquet_test_tr(int n, const double *mr, const double *mi, int skip);
double rc_floquet_test_hb(int n, const double *er, const double *ei);

/* Confirmation of a located point:
 *   distance of the nearest multiplier to +1 (LP) or to -1 (PD): min |mu -/+ 1|;
 *   TR: the complex pair nearest the unit circle, its |(|mu| - 1)| and angle in (0, pi);
 *   HB: the complex pair nearest the imaginary axis, |Re| and Im > 0. */
double rc_floquet_dist_to(int n, const double *mr, const double *mi, double target, int skip);
int rc_floquet_torus_pair(int n, const double *mr, const double *mi, int skip, double *dist,
                          double *angle);
int rc_floquet_hopf_pair(int n, const double *er, const double *ei, double *re, double *im);

#ifdef __cplusplus
}
#endif
#endif
