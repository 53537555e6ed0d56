/* coll — private parts shared by the module's files. */
#ifndef RC_COLL_IMPL_H
#define RC_COLL_IMPL_H

#include "coll.h"

/* Gauss-Legendre collocation tables on [0, 1] (up to RC_GAUSS_MAX points: one more than the
 * largest NCOL, for quadratures exact on squares of the collocation polynomials). */
#define RC_GAUSS_MAX (RC_NCOL_MAX + 1)
typedef struct rc_gauss {
    int s;
    double c[RC_GAUSS_MAX];                /* nodes */
    double b[RC_GAUSS_MAX];                /* weights */
    double a[RC_GAUSS_MAX * RC_GAUSS_MAX]; /* a[k*s + l] = int_0^{c_k} l_l */
    double lead[RC_GAUSS_MAX];             /* leading coefficient of l_l: 1/prod_{m!=l}(c_l-c_m) */
} rc_gauss;

/* s = 1..RC_GAUSS_MAX */
int rc_gauss_init(rc_gauss *g, int s);
/* Lagrange basis on the nodes at sigma: l[l] = l_l(sigma) and L[l] = int_0^sigma l_l (either
 * may be NULL). */
void rc_gauss_basis(const rc_gauss *g, double sigma, double *l, double *L);

/* The interpolation of a solution's rows: on [0, 1] the polynomial of degree m through values
 * at the m + 1 equally spaced nodes i/m, in the arithmetic of rc_sol_eval (which calls these),
 * so that a caller that tabulates the weights gets its values bit for bit; inline, so that a
 * caller with m a literal has the loops unrolled. m = 1..RC_NCOL_MAX throughout. */
/* Barycentric weights of the nodes i/m, (-1)^i binom(m, i), row m (exact in double). */
static const double rc_kbary[RC_NCOL_MAX + 1][RC_NCOL_MAX + 1] = {
    {1},
    {1, -1},
    {1, -2, 1},
    {1, -3, 3, -1},
    {1, -4, 6, -4, 1},
    {1, -5, 10, -10, 5, -1},
    {1, -6, 15, -20, 15, -6, 1},
    {1, -7, 21, -35, 35, -21, 7, -1},
};

/* The weights of the value at x by the second barycentric formula, u = sum_i w[i] r_i / *den:
 * returns -1, or the node i that x equals (u = r_i; w and *den then unset). */
static inline int rc_sol_value_weights(int m, double x, double *w, double *den)
{
    const double *bw = rc_kbary[m];
    double sum = 0;
    for (int i = 0; i <= m; i++) {
        double d = x - (double)i / m;
        if (d == 0)
            return i;
        w[i] = bw[i] / d;
        sum += w[i];
    }
    *den = sum;
    return -1;
}

/* dnm[i] = prod_{k != i} (i/m - k/m), ascending k: the denominators of the Lagrange basis (m + 1
 * values, the same for every x). */
static inline void rc_sol_node_products(int m, double *dnm)
{
    for (int i = 0; i <= m; i++) {
        double den = 1;
        for (int k = 0; k <= m; k++)
            if (k != i)
                den *= (double)i / m - (double)k / m;
        dnm[i] = den;
    }
}

/* The Lagrange basis l_i(x) into w and its derivative l_i'(x) into dw (m + 1 each; per unit x,
 * so du/dtau divides by the interval's length) with dnm from rc_sol_node_products; x may sit on
 * a node. The distances to the nodes and their reciprocals are formed once, not once per basis
 * function. */
static inline void rc_sol_deriv_weights(int m, double x, const double *dnm, double *w, double *dw)
{
    double dk[RC_NCOL_MAX + 1], ik[RC_NCOL_MAX + 1];
    int on = -1; /* the node x sits on, if any */
    for (int k = 0; k <= m; k++) {
        dk[k] = x - (double)k / m;
        ik[k] = 0; /* the node x sits on has none, and the sums skip it */
        if (dk[k] == 0)
            on = k;
        else
            ik[k] = 1 / dk[k];
    }
    if (on < 0) {
        /* off the nodes (the rule): the loops below without their tests, unrolled for m a
         * literal */
        for (int i = 0; i <= m; i++) {
            double num = 1, dsum = 0;
            for (int k = 0; k <= m; k++)
                if (k != i) {
                    dsum += ik[k];
                    num *= dk[k];
                }
            w[i] = num / dnm[i];
            dw[i] = w[i] * dsum;
        }
        return;
    }
    for (int i = 0; i <= m; i++) {
        double num = 1, dsum = 0;
        for (int k = 0; k <= m; k++) {
            if (k == i)
                continue;
            if (k != on)
                dsum += ik[k];
            num *= dk[k];
        }
        w[i] = num / dnm[i];
        if (on < 0 || on == i) {
            dw[i] = w[i] * dsum;
        } else {
            /* x sits on another node: the derivative is the product of the other factors */
            double p = 1;
            for (int k = 0; k <= m; k++)
                if (k != i && k != on)
                    p *= dk[k];
            dw[i] = p / dnm[i];
        }
    }
}

/* Cyclic block system
 *     A_j x_j + B_j x_{j+1} + P_j q = r_j     j = 0..N-1,   x_N = S x_0
 *     sum_j Cb_j x_j + Dq q = rho             (nb border rows)
 * solved by cyclic reduction with partial pivoting of each eliminated block column. */
typedef struct rc_cyclic {
    int N, n, nq, nb;
    double *A, *B, *P; /* N blocks: n x n, n x n, n x nq (inputs; overwritten by factor) */
    double *Cb;        /* N + 1 blocks nb x n (input for 0..N-1; block N is set to zero) */
    double *Dq;        /* nb x nq */
    int nmerge;
    int *mg;           /* per merge: slot a, slot b, left, mid, right */
    double *lu, *T, *w; /* per merge: the LU of the 2n x n column, L^{-1} P of the rest, border */
    int *ipiv;          /* per merge: n row interchanges (1-based) */
    int ldT;           /* 2n: T blocks are 2n x (2n + nq) per merge */
    double *Fm;        /* final (n + nb) x (n + nq) */
    int *fpiv;
    int *slot_left, *slot_right;
    int root;          /* slot holding the final relation */
    int factored;      /* 1 after a successful rc_cyclic_factor, 0 from the next reduction on */
    int det_ready;     /* sign and logabs hold the factorization's (rc_cyclic_det) */
    int sign;          /* sign of the determinant (up to a sign fixed by N, n, nq) */
    double logabs;     /* log|det| of the reduced system (U diagonals and the final LU) */
    double *v, *rho, *fr, *rr, *tr, *x;
    int *list;
    int *closure; /* n signs: the diagonal of S in x_N = S x_0 */
    int fused;    /* 1: the merges and substitutions by cyclic.c's fused kernels with n a
                   * literal (set by rc_cyclic_create for n <= RC_CYCLIC_FUSED_MAX; the same
                   * values bit for bit as the calls of the library's routines, 0) */
} rc_cyclic;

rc_cyclic *rc_cyclic_create(int N, int n, int nq, int nb);
void rc_cyclic_free(rc_cyclic *cy);
/* Factors the system currently in A, B, P, Cb, Dq closed by x_N = S x_0, S = diag(sigma) (n
 * entries +-1, copied; NULL: all +1, periodic). Returns 0, 1 when the final system is
 * singular, < 0 on LAPACK errors. */
int rc_cyclic_factor(rc_cyclic *cy, const int *sigma);
/* The same reduction without the final LU, for rc_cyclic_nullvec (nq = nb = 0): 0, 1 when a
 * merged block column is rank deficient, < 0 on errors. */
int rc_cyclic_reduce(rc_cyclic *cy, const int *sigma);
/* The sign of the determinant of the system of the last rc_cyclic_factor (up to a sign fixed
 * by N, n, nq) and, when logabs is not NULL, log|det|: 0 and -inf when the last reduction was
 * not factored or was singular. Computed at the first call after a factorization from the
 * merges' and the final LU's U diagonals, which stay until the next reduction (the Newton
 * iterations that do not ask for it skip a log per merge), and kept for the later calls. */
int rc_cyclic_det(rc_cyclic *cy, double *logabs);
/* Solves for right-hand sides r (N blocks of n) and rho (nb); x receives N blocks, q nq. */
int rc_cyclic_solve(rc_cyclic *cy, const double *r, const double *rho, double *x, double *q);
/* For nq = nb = 0, after rc_cyclic_reduce: the null vector of the (singular) system, x (N blocks), and the
 * smallest singular value of the final block relative to its largest (may be NULL). */
int rc_cyclic_nullvec(rc_cyclic *cy, double *x, double *rel_sigma);

/* Small dense kernels of the condensation (coll.c; internal, exported for the tests). */
/* out[k nk + m] = th sum_l a[k s + l] in[l nk + m], k < s, m < nk, each sum in ascending l
 * from 0 and then scaled by th: the collocation matrix a (s x s, row stride s) applied to nk
 * stage values. */
void rc_coll_stage_combine(int s, const double *a, int nk, double th, const double *in,
                           double *out);
/* dK = -WG - W [x; q] (W sn x (n + nq), column-major): the operations of rc_la_gemv's own
 * loops (alpha -1, beta 1; OpenBLAS above sn max(n, nq) = 1024) in their order. */
void rc_coll_stage_back(int sn, int n, int nq, const double *restrict W, const double *restrict x,
                        const double *restrict q, const double *restrict WG, double *restrict dK);
/* A X = B for nrhs columns with rc_la_lu's factors of the order-m A: rc_la_lu_solve('N') up to
 * the sign of zeros where that runs its own loops (m^2 nrhs <= 32 768; used to order 16). */
void rc_coll_small_lu_solve(int m, int nrhs, const double *restrict LU, int lda,
                            const int *restrict ipiv, double *restrict B, int ldb);
/* The lane copy Lp (4 m^2 doubles) of four order-m LU factors LU[l] (rc_la_lu's, leading
 * dimension lda): Lp[4 (k m + i) + l] = LU[l](i, k), every entry. */
void rc_coll_lane_pack(int m, const double *const *LU, int lda, double *Lp);
/* Four systems A_l X_l = B_l at once (l = 0..3, m <= RC_COLL_SMALL_LU = 16), each for nrhs
 * columns b[l] + ldb q, in place, with the factors of lane l of Lp (rc_coll_lane_pack) and
 * their pivots ipiv[l]: the interchanges, then in each lane small_lu_subst's operations in its
 * order, so that every X_l is what rc_coll_small_lu_solve(m, nrhs, ...) gives, bit for bit.
 * The B_l must not overlap. */
void rc_coll_lane_lu_solve(int m, int nrhs, const double *restrict Lp, const int *const *ipiv,
                           double *const *b, int ldb);

struct rc_coll {
    rc_error err;
    const rc_system *sys;
    rc_syswork *sw;
    int kind, n, npar, ntst, s, mult, nfree, nq;
    int *ifree;
    rc_gauss g;
    double Lrow[RC_NCOL_MAX * RC_NCOL_MAX]; /* Lrow[r*s + l] = int_0^{r/s} l_l, r = 0..s-1 */
    double *mesh;
    double *par;
    /* borders: nq rows */
    double *bwY, *bwq, *brhs;
    /* last evaluation */
    double T, *Tp;
    /* perturbed periods and parameters of the central differences behind Tp: when the system
     * gives no df/dp, a parameter that changes the period is differentiated in one go, as
     * d/dp f(T(p) tau, u, p) (2 evaluations instead of 4 for df/dp and df/dt, no cancellation
     * between the two) */
    double *Tpl, *Tmi, *ppl, *pmi, *fa, *fb, *pwork;
    int combined;
    /* with `combined`: 1 when the first free parameter has the system's total derivative, which
     * the stages' evaluations then give beside f and df/du (rc_system_eval_points_dpar) */
    int fused;
    /* with `combined`: the total derivatives at every stage, nst x nfree (one pass over the
     * stages per perturbed parameter set, so that a model that prepares per parameter set,
     * as the vehicle does, prepares 2 nfree times per evaluation instead of at every stage) */
    double *Jpall;
    double *Y, *Fv, *G, *C, *bres;
    double resnorm;
    /* factorization */
    int have_factor;
    double *Jst; /* per interval s blocks n x n: df/du at the stages (the last Jacobian) */
    double Tfac; /* the period T of the factorization (the stage blocks are I - T h A (x) J) */
    /* kinematic rows (u_i' = u_m with row i of df/du exactly e_m at every stage): their stage
     * unknowns are explicit in u_m's and are eliminated before the LU (coll.c, stage_block) */
    int *kin;    /* n: the target m of a kinematic row i, -1 for the other rows */
    int *kin_of; /* n: the kinematic row whose target is state m, -1 if none */
    int *rest;   /* nr states that are not kinematic, ascending */
    int *kl;     /* the n - nr kinematic states, ascending */
    int *rpos;   /* n: position of a state in rest, -1 for a kinematic state */
    int *tpos;   /* n - nr: position in rest of the target of kinematic state kl[a] */
    int nr;      /* n - (number of kinematic rows); n: nothing is eliminated */
    int literal; /* 1: stage_block and stage_solve run their instantiations with the state
                  * counts literal where there is one, and whole groups of four intervals their
                  * stage solves in lanes; 0 (set by the tests): the generic loops, one
                  * interval after the other */
    double a2[RC_NCOL_MAX * RC_NCOL_MAX]; /* (A^2)_kl of the collocation matrix */
    double *D;   /* per interval: LU of the (reduced) stage block, order s nr, then (nr < n)
                  * the s blocks J_k[R, K] of the reduced solves; sn^2 allotted */
    int *piv;
    /* the lane copy of the stage LU factors (rc_coll_lane_pack), lane_max^2 doubles an interval
     * for the whole groups of four intervals, written by factor_group, for its condensation
     * and the Newton solves of rhs_group; NULL when no stage order s nr can be small enough */
    double *Dl;
    int lane_max; /* the largest stage order s nr <= RC_COLL_SMALL_LU possible (nr >= n/2) */
    int lanes;    /* 1: the last factorization wrote the lane copy (rc_coll_eval) */
    int nthr;       /* threads of the condensation: scratch blocks below */
    double *tscr;   /* nthr blocks of tscr_len doubles (the reduced solves' gather/scatter) */
    size_t tscr_len;
    double *W;    /* per interval sn x (n + nq) */
    double *WG;   /* per interval sn (solve scratch) */
    double *Z;    /* per interval sn x nq: column i = h (A^T (x) I) wY_i */
    double *Phi;  /* per interval n x n */
    rc_cyclic *cy, *cy_anti;
    int sign_D;
    int *sgn;        /* per interval: sign of det(D_j) */
    double *lgd;     /* per interval: log|det(D_j)| */
    double logdet_D; /* log|det| of the Jacobian: sum of lgd and the reduced system's */
    double *dqpart;  /* per interval: its part of the border's q block */
    double *rhopart; /* per interval: its part of the border right-hand side */
    double trace_int;
    /* equilibria */
    double *Je, *Jfull;
    int *jpiv;
    /* scratch */
    double *Jpk, *ftk, *r, *rho, *xs, *qs; /* Jpk and ftk: for an interval's s stages */
    double *tstage; /* 3 s: an interval's stage times t_k, their tau_k, then the first free
                     * parameter's rates dt_k/dp (eval_interval, with `fused`) */
    double *errwork; /* N x n: the NCOL-th derivatives of the error estimate */
    double *adw;     /* 2 N + 1: the error density and its running integral (adapted mesh) */
    double *hpw;     /* 2 N: the mesh's h_j^(1-NCOL) (NCOL-1)! and h_j^(NCOL+1) (error_density) */
    double *rows;    /* 2 (N NCOL + 1) n: a point's and a direction's rows (rc_coll_remesh) */
    int *closure;    /* n signs: U_N = S U_0 + shift, S = diag(closure) (all +1: periodic) */
    double *shift;   /* n: 2 pi k_i on the angles of a rotation (rc_coll_from_sol), else 0 */
    int *anti;       /* n: -closure, the antiperiodic mode's closure */
};

#endif
