/*
 * coll — periodic boundary-value problems by orthogonal collocation, and equilibria.
 *
 * Problem classes (rc_problem):
 *   RC_PROBLEM_FORCED      u' = f(t, u, p), response period T = M * T_F(p); no phase condition
 *   RC_PROBLEM_AUTONOMOUS  u' = f(u, p), unknown period T, integral phase condition (a border)
 *   RC_PROBLEM_EQUILIBRIUM f(0, u, p) = 0
 *
 * Discretization: time scaled to tau in [0, 1]; NTST mesh intervals; on each a polynomial of
 * degree NCOL (2..7) that satisfies the ODE at the NCOL Gauss-Legendre points (equivalently, one
 * step of the NCOL-stage Gauss Runge-Kutta method). Unknowns per interval j: the mesh value U_j
 * and the stage derivatives K_jk = du/dtau at the Gauss points; the unknown vector is
 *     X = [ U_0 .. U_{N-1} | K_00 .. K_{N-1,NCOL-1} | q ]
 * where q are the free scalars: the continued parameters and, for autonomous orbits, first the
 * period T. Periodicity: U_N = U_0.
 *
 * Border rows (arclength, phase condition) are linear functionals of the stage values Y_jk and
 * of q, set by the caller: row_i(X) = sum wY_i . Y + sum wq_i . q - rhs_i.
 *
 * Linear algebra: each interval's stage unknowns are condensed independently (an LU of the
 * NCOL*n x NCOL*n stage block), which leaves the cyclic block system
 *     -Phi_j dU_j + dU_{j+1} + P_j dq = r_j   (j = 0..N-1, dU_N = dU_0)
 * whose Phi_j are exactly the interval transfer matrices (the monodromy is their product). It is
 * solved by cyclic reduction with partial pivoting (AUTO-07p's structured elimination) of
 * each eliminated block column (the border rows are eliminated alongside) and one final dense
 * (n + nq) system. No N x N matrix is ever formed. Workspace: O(NTST * NCOL^2 * n^2) doubles.
 */
#ifndef RC_COLL_H
#define RC_COLL_H

#include "../base/base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    RC_PROBLEM_EQUILIBRIUM = 0,
    RC_PROBLEM_FORCED = 1,
    RC_PROBLEM_AUTONOMOUS = 2
} rc_problem;

/* Name of a problem class ("equilibrium", "forced", "autonomous"). */
const char *rc_problem_name(int kind);

#define RC_NCOL_MIN 2
#define RC_NCOL_MAX 7

/* ---------------------------------------------------------------------------------------------
 * Solutions: the interchange form of an orbit (files, restarts, mesh changes, evaluation).
 * On each mesh interval the polynomial is stored by its values at NCOL+1 equally spaced points;
 * neighbouring intervals share their end point. Equilibria have ntst = 0 and one row.
 * ------------------------------------------------------------------------------------------- */
typedef struct rc_sol {
    int kind;      /* rc_problem */
    int n, npar;
    int ntst, ncol;
    int mult;      /* M: response period = M forcing periods (forced orbits) */
    double period; /* response period T (0 for equilibria) */
    double *mesh;  /* ntst + 1 values, 0 .. 1 */
    double *u;     /* rows of n values; row r = j*ncol + i at tau = mesh[j] + i/ncol * h_j,
                      r = 0 .. ntst*ncol (the last row is tau = 1) */
    double *par;   /* npar parameter values */
} rc_sol;

/* A zeroed solution with a uniform mesh; NULL when out of memory or sizes are invalid. */
rc_sol *rc_sol_create(int kind, int n, int npar, int ntst, int ncol);
void rc_sol_free(rc_sol *s);
rc_sol *rc_sol_copy(const rc_sol *s);
/* Copies s into d of the same kind and sizes (RC_ERR_ARG otherwise). */
int rc_sol_copy_into(rc_sol *d, const rc_sol *s);
/* Number of rows of s->u. */
int rc_sol_rows(const rc_sol *s);
/* tau of row r. */
double rc_sol_tau(const rc_sol *s, int r);
/* u(tau) and du/dtau (either may be NULL) by the interval's interpolating polynomial; tau is
 * taken modulo 1 for periodic orbits. */
void rc_sol_eval(const rc_sol *s, double tau, double *u, double *du);
/* The integral of state i over one period in tau, int_0^1 u_i(tau) dtau (exact for the
 * collocation polynomials; the state itself for an equilibrium; AUTO's GETP('INT', i)); NaN
 * for an index outside 0..n-1. A state at t = 0 is s->u[i]. */
double rc_sol_integral(const rc_sol *s, int i);
/* A mesh of ntst intervals (ntst + 1 points into mesh) with the point density of s's mesh: s's
 * own mesh, bit for bit, when ntst = s->ntst (orbits only, s->ntst >= 1). A restart uses it so
 * that the stored (adapted) discretization is the one the run continues on. */
void rc_sol_mesh_resample(const rc_sol *s, int ntst, double *mesh);

/* ---------------------------------------------------------------------------------------------
 * The collocation engine (used by cont)
 * ------------------------------------------------------------------------------------------- */
typedef struct rc_coll rc_coll;
/* The typed forms of rc_errmsg and rc_errstatus for an rc_coll. */
const char *rc_coll_errmsg(const rc_coll *h);
int rc_coll_status(const rc_coll *h);

/* A discretization of `sys` (borrowed; must outlive the engine) for problem class `kind` with
 * nfree continued parameters (indices ifree, copied). For equilibria ntst and ncol are
 * ignored. mult is M for forced orbits (>= 1). The number of free scalars nq is nfree (+1 for
 * the period of autonomous orbits) and the engine expects exactly nq border rows. */
rc_coll *rc_coll_create(const rc_system *sys, int kind, int ntst, int ncol, int mult, int nfree,
                        const int *ifree);
void rc_coll_free(rc_coll *c);

int rc_coll_kind(const rc_coll *c);
int rc_coll_ntst(const rc_coll *c);
int rc_coll_ncol(const rc_coll *c);
int rc_coll_dim(const rc_coll *c);
int rc_coll_mult(const rc_coll *c);
/* Number of free scalars q and the length of X. */
int rc_coll_nq(const rc_coll *c);
int rc_coll_size(const rc_coll *c);
/* Length of a border's stage-value weight vector (ntst*ncol*n, or n for equilibria). */
int rc_coll_nstage(const rc_coll *c);
/* The mesh (ntst + 1 points). */
const double *rc_coll_mesh(const rc_coll *c);
/* Replaces the mesh (ntst + 1 increasing points from 0 to 1). */
int rc_coll_set_mesh(rc_coll *c, const double *mesh);

/* The closure U(1) = S U(0), S = diag(sign) with sign[i] = +1 (periodic component) or -1
 * (antiperiodic), n entries copied; NULL restores the periodic closure (the default). Orbits
 * only; the residual, the factorization, the rows of rc_coll_to_sol (the last row is S U(0))
 * and the error estimate all follow it. An extended system whose Floquet vector must satisfy
 * w(T) = -w(0) (a period-doubling locus) is closed so. RC_ERR_ARG for other values. */
int rc_coll_set_closure(rc_coll *c, const int *sign);
/* The closure sign of component i (1 for equilibria and out-of-range i). */
int rc_coll_closure(const rc_coll *c, int i);
/* Rotations: the closure is U(1) = S U(0) + d, with d_i = 2 pi k_i on a periodic component
 * that rotates (an angle growing by k_i turns per period, k_i != 0) and 0 elsewhere.
 * rc_coll_from_sol sets d from the solution it loads (component i rotates when its last row
 * exceeds its first by 2 pi k to 0.1), so a restart, a new mesh and a new engine keep it; the
 * residual and rc_coll_to_sol's last row include it, directions (rc_coll_vec_to_sol, the
 * tangents) and the linearization do not. An antiperiodic component (rc_coll_set_closure)
 * never rotates. rc_coll_shift: d_i (0 for equilibria and out-of-range i); rc_coll_rotating:
 * 1 when some d_i != 0. */
double rc_coll_shift(const rc_coll *c, int i);
int rc_coll_rotating(const rc_coll *c);

/* Values of all parameters; the free ones are overwritten from q on every evaluation. */
int rc_coll_set_pars(rc_coll *c, const double *p);
/* Full parameter vector for X (fixed values with the free ones from q). */
void rc_coll_pars(const rc_coll *c, const double *X, double *p);
/* Response period of X (0 for equilibria). */
int rc_coll_period(rc_coll *c, const double *X, double *T);

/* Border row i: wY (length rc_coll_nstage), wq (length nq), rhs. Copied. */
int rc_coll_set_border(rc_coll *c, int i, const double *wY, const double *wq, double rhs);

/* Evaluates the residual at X and, when want_jac, the Jacobian, its condensation and
 * factorization. Returns 0; 1 when a user callback failed recoverably or the Jacobian is
 * singular (reason in rc_errmsg); < 0 on fatal errors. */
int rc_coll_eval(rc_coll *c, const double *X, int want_jac);
/* 1 when a factorization is available (from any earlier point with the current mesh). */
int rc_coll_has_factor(const rc_coll *c);
/* Max-norm of the residual of the last rc_coll_eval (including border rows). */
double rc_coll_resnorm(const rc_coll *c);
/* dX = -J^{-1} F(X) for the residual of the last evaluation and the last factorization
 * (a Newton step when both are at the same X, a chord step otherwise). */
int rc_coll_solve(rc_coll *c, double *dX);
/* Solves J dX = b for a right-hand side that is zero except for the border rows (brhs[nq]):
 * tangents. */
int rc_coll_solve_border(rc_coll *c, const double *brhs, double *dX);
/* Sign of det of the factored Jacobian (0 when singular); comparable between evaluations with
 * the same ntst, ncol and nq. */
int rc_coll_det_sign(const rc_coll *c);
/* log|det| of the factored Jacobian (-inf when there is no factorization): with the sign, the
 * determinant's value, a smooth function along a branch whose zeros are its branch points
 * (comparable under the same conditions as the sign). */
double rc_coll_det_log(const rc_coll *c);

/* Stage values Y (length rc_coll_nstage) of X; for equilibria a copy of u. */
void rc_coll_stage_values(const rc_coll *c, const double *X, double *Y);
/* Quadrature weight of each stage (h_j * b_k, repeated n times; 1 for equilibria). */
void rc_coll_stage_weights(const rc_coll *c, double *w);
/* Stage derivatives du/dtau of X at the Gauss points (length rc_coll_nstage). */
void rc_coll_stage_derivs(const rc_coll *c, const double *X, double *dY);

/* Transfer matrices Phi_j (ntst blocks of n x n) of the last factorization (NULL for
 * equilibria); the monodromy matrix is Phi_{N-1} ... Phi_0. */
const double *rc_coll_transfer(const rc_coll *c);
/* df/du at the equilibrium of the last factorization (n x n; NULL for orbits). */
const double *rc_coll_equilibrium_jacobian(const rc_coll *c);
/* Time integral of trace(df/du) over the response period for the last factorization
 * (log of det of the monodromy by Liouville's formula, evaluated by the Gauss quadrature). */
double rc_coll_trace_integral(const rc_coll *c);

/* The solution X (and its parameters) as an rc_sol, its last row S U(0) + d; s must have this
 * engine's sizes. */
int rc_coll_to_sol(rc_coll *c, const double *X, rc_sol *s);
/* X from a solution on any mesh (interpolated), with q from its parameters and period; the
 * rotation d of the closure from s (see rc_coll_shift). */
int rc_coll_from_sol(rc_coll *c, const rc_sol *s, double *X);
/* The u-part of a direction vector dX as a function (for interpolating tangents): like
 * rc_coll_to_sol/rc_coll_from_sol but without parameters. */
int rc_coll_vec_to_sol(rc_coll *c, const double *dX, rc_sol *s);
int rc_coll_vec_from_sol(rc_coll *c, const rc_sol *s, double *dX);

/* A direction vector dX (a branch tangent) as a solution-shaped rc_sol: the u-part as rows,
 * par the tangent's parameter components (0 for the fixed parameters), period its period
 * component (autonomous orbits; 0 otherwise); and back (rows interpolated onto this mesh).
 * s must have this engine's n and npar. */
int rc_coll_tangent_to_sol(rc_coll *c, const double *dX, rc_sol *s);
int rc_coll_tangent_from_sol(rc_coll *c, const rc_sol *s, double *dX);

/* A point X of the orbit discretization c and a direction dX (NULL: none) moved to another
 * mesh: Xn (and dXn) receive the collocation vectors on the mesh mesh_new (to's NTST + 1
 * increasing points from 0 to 1) of the functions that rc_coll_to_sol (rc_coll_vec_to_sol for
 * dX) makes of them, on each interval of c's mesh the polynomial of degree NCOL through its
 * rows, and their q parts (the period, the free parameters) unchanged: the vectors
 * rc_coll_from_sol (rc_coll_vec_from_sol) would read from those rows after to's mesh became
 * mesh_new, bit for bit, without the rc_sol (c's own workspace holds the rows). `to` is c itself
 * (the same NTST; the caller sets mesh_new afterwards, as the mesh of Xn) or another engine of
 * the same problem and NCOL with mesh_new's NTST, which receives X's parameters and c's
 * rotation d. Xn may be X and dXn dX (the rows are taken first); X's free parameters are
 * loaded into c. Allocates nothing. RC_ERR_ARG for engines that differ otherwise or no mesh. */
int rc_coll_remesh(rc_coll *c, const double *X, const double *dX, rc_coll *to,
                   const double *mesh_new, double *Xn, double *dXn);

/* u(tau) of X (for orbits; equilibria return u). */
void rc_coll_eval_u(const rc_coll *c, const double *X, double tau, double *u);

/* The equidistributed mesh for X: the error density |u^(NCOL+1)|^(1/(NCOL+1)) estimated from
 * differences of the piecewise-constant NCOL-th derivative (AUTO's IAD) is equidistributed over
 * ntst_new intervals. err_est (may be NULL) receives the estimated maximum local error
 * max_j h_j^(NCOL+1) |u^(NCOL+1)|_j / (NCOL+1)!, relative to 1 + max|u|. Allocates nothing
 * (the engine's workspace). */
int rc_coll_adapted_mesh(rc_coll *c, const double *X, int ntst_new, double *mesh_new,
                         double *err_est);

/* The error estimate of rc_coll_adapted_mesh alone (0 for equilibria): an estimate of the
 * discretization error of X on the current mesh, as a fraction of 1 + max|u|. Allocates
 * nothing. */
void rc_coll_error_estimate(rc_coll *c, const double *X, double *err);

/* Solves J dX = -b with the last factorization for a fixed pseudo-random b (the same in every
 * run): near a singular J, a branch point, dX is dominated by the null vector of J (one step
 * of inverse iteration). Overwrites the stored residual (re-evaluate before other solves). */
int rc_coll_solve_random(rc_coll *c, double *dX);

/* Null vector of the linearized orbit problem with the antiperiodic closure dU_N = -S dU_0
 * (S the closure: the Floquet mode of a multiplier -1 of a periodic orbit), as a direction vector dX with dq = 0, normalized to
 * unit maximum. Needs a factorization at the point. */
int rc_coll_antiperiodic_mode(rc_coll *c, double *dX);

/* The solution of the linearization about the orbit of the last factorization with the
 * initial value v (n entries) over one response period, dq = 0: its mesh values are
 * Phi_{j-1} ... Phi_0 v and its stage derivatives those of the collocation. No closure is
 * imposed (the orbit's Floquet vector of a multiplier mu when v is mu's eigenvector of the
 * monodromy; for a complex mu, call it for the real and the imaginary part). */
int rc_coll_linear_solution(rc_coll *c, const double *v, double *dX);

/* ---------------------------------------------------------------------------------------------
 * Monitors of the outputs over one response period
 * ------------------------------------------------------------------------------------------- */
typedef struct rc_monitor rc_monitor;
/* The typed forms of rc_errmsg and rc_errstatus for an rc_monitor. */
const char *rc_monitor_errmsg(const rc_monitor *h);
int rc_monitor_status(const rc_monitor *h);
/* Workspace for the monitors of an engine's system (outputs as declared by the system). */
rc_monitor *rc_monitor_create(const rc_system *sys);
void rc_monitor_free(rc_monitor *m);
/* Number of monitor values: per output max, min, rms (+ wrms when weighted), then the
 * system's measures (rc_system_add_measure), then its user columns (rc_system_add_column). */
int rc_monitor_count(const rc_monitor *m);
/* The L2 norm over the first nl2 states only (default: all; a fold curve's extended system
 * reports the orbit's norm, not that of the null vector). */
void rc_monitor_set_l2_states(rc_monitor *m, int nl2);
/* Column name of monitor k ("max(x)"); valid while m lives. */
const char *rc_monitor_name(const rc_monitor *m, int k);
/* The output index monitor k reduces (a measure's first output; -1 for a user column). */
int rc_monitor_output(const rc_monitor *m, int k);
/* Unit of monitor k's column: the measure's for a system measure, the column's for a user
 * column, else its output's ("" when none; valid while the system lives). */
const char *rc_monitor_unit(const rc_monitor *m, int k);
/* Computes the monitors of X. max/min come from a dense evaluation of the polynomials refined
 * by golden-section search; rms from Gauss quadrature; wrms from the DFT of the periodic
 * signal weighted by the output's frequency weighting. l2 (may be NULL) receives the L2 norm
 * sqrt(integral |u|^2 dtau) of the orbit (|u| for equilibria). */
int rc_monitor_eval(rc_monitor *m, rc_coll *c, const double *X, double *values, double *l2);
/* The same for a stored solution. */
int rc_monitor_eval_sol(rc_monitor *m, const rc_sol *s, double *values, double *l2);

#ifdef __cplusplus
}
#endif
#endif
