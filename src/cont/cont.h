/*
 * cont — pseudo-arclength continuation of equilibria, forced and autonomous periodic orbits,
 * with stability, special points and branch switching.
 *
 * Usage (caller-driven iteration, as GSL's evolve/step):
 *     rc_cont *c = rc_cont_create(sys);              // sys is borrowed
 *     rc_cont_set(c, "parameter", "omega");          // any run key, by name (see below)
 *     rc_cont_set(c, "STOP", "3");                   // or rc_cont_set_double(c, "STOP", 3)
 *     rc_cont_set_callback(c, write_point, ctx);     // every computed point, in order
 *     int st = rc_cont_start(c);                     // the first point (type EP)
 *     while (st == RC_OK) st = rc_cont_step(c);      // RC_DONE at the end, RC_ENDED_MX at an MX
 *     rc_cont_free(c);
 * rc_cont_run() is that loop. Progress display belongs in the caller's loop.
 *
 * Run keys (AUTO's names where they exist; values are words, numbers or lists):
 *   parameter  continued parameter (name)            problem  forced|autonomous|equilibrium
 *   NTST (40)  mesh intervals                        NCOL (4)  collocation points 2..7
 *   M (1)      response period in forcing periods    IAD (3)   mesh adaptation every IAD steps
 *   NMX (2000) maximum number of steps               NPR (0)   label every NPR steps
 *   DS (0.01)  first step (its sign sets the direction) DSMIN (1e-6) DSMAX (0.1)
 *   EPSL, EPSU (1e-8) Newton tolerances (parameters, states, relative)
 *   EPSS (1e-7) special-point location tolerance (relative to the step)
 *   ITMX (16)  location iterations   ITNW (8) corrector iterations
 *   corrector (chord)  chord: iterate on the factorization of the last point, refactoring
 *              when an iteration contracts by less than 4; newton: AUTO's scheme, full Newton
 *              for the first NWTN (3) iterations, chord after; either falls back to full
 *              Newton from the same prediction when it does not converge
 *   THL (1)    parameter weight(s) "1" or "omega:1,T:0"   THU (1) state weight
 *   arclength (plain)  plain|oscillator: oscillator (forced orbits) measures the steps as
 *              AUTO's formulation with an appended oscillator does, the orbit's phase shift
 *              against the forcing weighed by the oscillator's (rc_cont_dot in cont.c)
 *   UZR        user values of any b-file column, labelled UZ: "1.5, 2.0" (continued
 *              parameter) or "NAME=v1, v2, NAME2=v3" (a bare value belongs to the column named
 *              last); columns: parameters, PERIOD, L2, MU, the monitors ("max(x)") and the
 *              system's user columns (rc_system_add_column)
 *   STOP       end points, the same syntax ("3", "0.2, 3", "PERIOD=36"), and the n-th point of
 *              a type: "LP2" ends the branch at its second LP (LP, BP, HB, PD, TR, UZ)
 *   detect (all)  special points to detect: all|none or a list of LP BP PD TR HB
 *   predictor (tangent)  tangent|secant|quadratic (the parabola through the previous point,
 *              tangent to the branch at the current one; on loci the tangent)
 *   CURVE_TOL (0.01) step control from the drawn curve: the polyline through the points stays
 *              within CURVE_TOL of each watched column's range (parameters, L2, the outputs'
 *              max/min/rms/wrms), besides the corrector's iterations; 0 = AUTO's rule alone
 *   MESH_TOL (0) adaptive NTST against this error estimate (0 = off); NTST_MAX (1000)
 *   ERR_TOL (1e-3) points whose error estimate exceeds it while the mesh cannot be refined
 *              (MESH_TOL 0, IAD 0 or NTST_MAX reached) are flagged: rc_point.inaccurate
 *   period     starting guess of the period of an autonomous orbit
 *   branch (1) branch number written to the BR column
 *   switch (auto) branch switching at the restart point: auto|none|hopf|pd|bp
 *   branches (one) all: rc_cont_tree follows the branches of every BP and PD point, both ways
 *   branch_depth (2) generations of branches rc_cont_tree follows (1: those of the first branch)
 *   free           at an LP restart (forced orbits, equilibria) or an HB restart
 *                  (equilibria): continue that point's locus in `parameter` with this
 *                  parameter free (two-parameter continuation); `fold` is its older name
 */
#ifndef RC_CONT_H
#define RC_CONT_H

#include "../base/base.h"
#include "../coll/coll.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RC_POINT_TYPES(X)                                                                      \
    X(RC_PT_NONE, "--")                                                                        \
    X(RC_PT_EP, "EP")                                                                          \
    X(RC_PT_LP, "LP")                                                                          \
    X(RC_PT_BP, "BP")                                                                          \
    X(RC_PT_PD, "PD")                                                                          \
    X(RC_PT_TR, "TR")                                                                          \
    X(RC_PT_HB, "HB")                                                                          \
    X(RC_PT_UZ, "UZ")                                                                          \
    X(RC_PT_MX, "MX")                                                                          \
    X(RC_PT_CP, "CP")                                                                          \
    X(RC_PT_BT, "BT")                                                                          \
    X(RC_PT_GH, "GH")                                                                          \
    X(RC_PT_ZH, "ZH")                                                                          \
    X(RC_PT_HH, "HH")

typedef enum {
#define RC_PT_ENUM_(name, text) name,
    RC_POINT_TYPES(RC_PT_ENUM_)
#undef RC_PT_ENUM_
        RC_PT_COUNT
} rc_point_type;

/* A special point whose test function changed sign within a step but whose location did not
 * reach EPSS after every fallback carries its type plus RC_PT_UNLOCATED; its code is the
 * type's followed by '?' ("BP?"). Such a point is no switching point. */
#define RC_PT_UNLOCATED 64

/* Two-letter code of a point type ("--" for ordinary points; "BP?" for RC_PT_BP +
 * RC_PT_UNLOCATED). */
const char *rc_point_type_str(int type);
/* Type from its code (case-insensitive; "BP?" gives RC_PT_BP + RC_PT_UNLOCATED), or -1. */
int rc_point_type_from_str(const char *s);
/* 1 for a type carrying RC_PT_UNLOCATED. */
int rc_point_type_unlocated(int type);

/* The bits of rc_point.inaccurate. */
enum { RC_INACCURATE_ERR = 1, RC_INACCURATE_MULT = 2 };

/* One computed point, handed to the callback. Pointers are valid during the callback only. */
typedef struct rc_point {
    int br, pt, label, type;   /* label 0 = unlabelled; type may carry RC_PT_UNLOCATED */
    int kind;                  /* rc_problem */
    int icp;                   /* index of the continued parameter (-1: none) */
    int npar;
    const double *par;         /* all parameter values */
    double period;             /* response period (0 for equilibria) */
    double l2;                 /* L2 norm of the orbit (|u| for equilibria) */
    int nmon;
    const double *mon;         /* monitor values, named by rc_cont_monitor_name */
    int stable;                /* 1 stable, 0 unstable */
    double mu;                 /* largest multiplier modulus (orbits) or eigenvalue real part */
    int nmult;
    const double *mult_re, *mult_im; /* multipliers (orbits) or eigenvalues (equilibria) */
    int iters;                 /* Newton iterations of this point */
    double ds;                 /* step that led to it */
    double arclength;          /* arclength from the start */
    int ntst, ncol;
    double err;                /* estimated discretization error (rc_coll_error_estimate;
                                  0 for equilibria) */
    int inaccurate;            /* 0, or RC_INACCURATE_* bits: RC_INACCURATE_ERR, err is above
                                  ERR_TOL and the mesh cannot be refined (MESH_TOL 0, IAD 0, or
                                  NTST_MAX reached; reason says so); RC_INACCURATE_MULT, the
                                  multipliers of an autonomous cycle are not trusted (its
                                  trivial multiplier left +1: stable and mu are doubtful, no
                                  PD or TR is detected; the reasons of the first and the
                                  next trusted point say so) */
    const char *reason;        /* MX: why the branch ended; other points: a note or "" */
    const rc_sol *sol;         /* the solution */
    const rc_sol *tangent;     /* the branch direction there, shaped as a solution (rows: du,
                                  par: the continued parameter's component, period: dT) */
} rc_point;

/* Called for each point in branch order. Return 0 to go on, non-zero to stop the run (the
 * step then returns RC_STOPPED). */
typedef int (*rc_point_fn)(const rc_point *pt, void *ctx);

typedef struct rc_cont rc_cont;
/* The typed forms of rc_errmsg and rc_errstatus for an rc_cont. */
const char *rc_cont_errmsg(const rc_cont *h);
int rc_cont_status(const rc_cont *h);

/* A continuation for `sys` (borrowed; must outlive the handle). NULL when out of memory. */
rc_cont *rc_cont_create(const rc_system *sys);
void rc_cont_free(rc_cont *c);

/* Sets a run key (see the header comment) or a parameter value by name. Keys are
 * case-insensitive. Errors: unknown key, malformed value, value out of range. */
int rc_cont_set(rc_cont *c, const char *key, const char *value);
/* Typed forms of rc_cont_set, with the same checks and messages, for programs that set values
 * they computed (no formatting to text and back):
 *   rc_cont_set_double  a parameter by name, or a run key holding one number: DS, DSMIN, DSMAX,
 *                       EPSL, EPSU, EPSS, THU, MESH_TOL, ERR_TOL, period, and STOP or UZR (one
 *                       value of the continued parameter, replacing the list)
 *   rc_cont_set_int     NTST, NCOL, M, IAD, NMX, NPR, ITMX, ITNW, NWTN, NTST_MAX, branch
 *   rc_cont_set_par     parameter `index` (0-based) to `value` (finite)
 * RC_ERR_CONFIG for a key that does not take that type, or a value out of range; RC_ERR_STATE
 * after the run started (rc_cont_reset first). */
int rc_cont_set_double(rc_cont *c, const char *key, double value);
int rc_cont_set_int(rc_cont *c, const char *key, int value);
int rc_cont_set_par(rc_cont *c, int index, double value);
/* Makes c ready for another run on the same system, as if re-created and given the same
 * rc_cont_set* calls as before its last start: the run keys and parameter values set stay (the
 * parameters not set return to the system's values), the callback stays; the run's points,
 * solutions and workspaces are released, and the restart solution and its direction are
 * cleared. Points, solutions and monitor names obtained from c become invalid. A no-op before
 * the first start. */
int rc_cont_reset(rc_cont *c);
/* 1 when `key` is a run key (not a parameter). */
int rc_cont_is_key(const char *key);
/* The list of run keys (NULL-terminated), for documentation checks. */
const char *const *rc_cont_keys(void);

int rc_cont_set_callback(rc_cont *c, rc_point_fn fn, void *ctx);
/* Start from a stored solution (copied) instead of computing the first point; `type` is its
 * point type (an HB, PD or BP point enables branch switching; from one carrying
 * RC_PT_UNLOCATED rc_cont_start refuses to switch: switch = hopf, pd or bp, or auto at a BP?,
 * HB? or PD?). */
int rc_cont_set_restart(rc_cont *c, const rc_sol *sol, int type);
/* The branch direction at the restart point (rc_point.tangent, or the tangent block of an
 * s-file), after rc_cont_set_restart; a BP restart needs it to switch branches. NULL clears. */
int rc_cont_set_restart_direction(rc_cont *c, const rc_sol *tangent);
/* The system being continued: the one given to rc_cont_create, or after rc_cont_start of a
 * locus (run key `free`) its extended system: 2n states (u and the null vector w) for LP
 * loci, 2n + 2 (u, omega^2, v, a padding state) for HB loci of equilibria. */
const rc_system *rc_cont_system(const rc_cont *c);
/* The free parameter of a locus (run key `free`), or -1. */
int rc_cont_fold_parameter(const rc_cont *c);

/* Computes (or loads) the first point and reports it. RC_OK, or an error (no branch). */
int rc_cont_start(rc_cont *c);
/* One step; reports special points located in it and the new point. RC_OK to go on, RC_DONE
 * when the branch ended normally (EP or a STOP value reported), RC_ENDED_MX when it ended at a
 * failure point (an MX row reported; rc_errmsg(c) holds the reason), RC_STOPPED when the
 * callback asked, < 0 on errors that prevented even an MX report. Once the branch has ended,
 * further calls return the same RC_DONE or RC_ENDED_MX. */
int rc_cont_step(rc_cont *c);
/* rc_cont_start and rc_cont_step until the branch ends. Returns RC_DONE, RC_ENDED_MX,
 * RC_STOPPED or an error. */
int rc_cont_run(rc_cont *c);

/* Monitors: count and names (valid while c lives; after rc_cont_start). */
int rc_cont_monitor_count(const rc_cont *c);
const char *rc_cont_monitor_name(const rc_cont *c, int k);
/* The system output that monitor k reduces (-1 for a user column). */
int rc_cont_monitor_output(const rc_cont *c, int k);
/* The unit of monitor k ("" when none). */
const char *rc_cont_monitor_unit(const rc_cont *c, int k);
/* The name of b-file column k of sys's branches that UZR and STOP accept, into buf: the
 * parameters, PERIOD, L2, MU, the output monitors and the user columns, in that order (for
 * listings and "did you mean" hints; a locus's extended system has its own). 0, or -1 when k
 * is past the last. */
int rc_cont_column_name(const rc_system *sys, int k, char *buf, size_t len);
/* Problem class and continued parameter (after rc_cont_start). */
int rc_cont_problem(const rc_cont *c);
int rc_cont_parameter(const rc_cont *c);
/* The current solution (after rc_cont_start), valid until the next step. */
const rc_sol *rc_cont_solution(rc_cont *c);
/* Number of points reported so far. */
int rc_cont_points(const rc_cont *c);
/* The peak memory (bytes) a run with the keys set so far will need, estimated before anything
 * is allocated (from NTST, or NTST_MAX when MESH_TOL adapts the mesh, NCOL and the number of
 * states, doubled for a fold curve), so a caller can refuse a run that would not fit. */
size_t rc_cont_memory_estimate(const rc_cont *c);

/* ---- Automatic branch switching (run keys branches = all, branch_depth; AUTO's MXBF) ----
 * The branches through the BP and PD points of a run, followed one after another:
 *     rc_cont *c = rc_cont_create(sys);  ... keys, restart, callback ...
 *     rc_cont_tree *t = rc_cont_tree_create(c);    // after every key and the callback
 *     for (rc_cont *b = c; b; b = rc_cont_tree_next(t)) {
 *         int st = rc_cont_start(b);
 *         while (st == RC_OK) st = rc_cont_step(b); // each branch as any continuation
 *     }
 *     rc_cont_tree_free(t); rc_cont_free(c);
 * Every branch calls c's callback; with branches = all each located BP (equilibria, forced
 * and autonomous orbits) and PD (orbits) of a branch of generation g < branch_depth (the first
 * branch is generation 0) gives branches of generation g + 1: two at a BP (DS > 0 and DS < 0,
 * the halves of the new branch), one at a PD (its two directions are the same orbits shifted by
 * the old period). They are numbered after c's `branch`, in the order they are handed out
 * (breadth first), and their labels go on from the last label of the branches before, so
 * that one set of files (one rc_output) holds the whole tree. A point met again from another
 * branch (the same parameters and period, each state's range over the orbit to 1e-5) is
 * followed once; unlocated BP?/PD? points are none. Without branches = all,
 * rc_cont_tree_next returns NULL at once. */
typedef struct rc_cont_tree rc_cont_tree;
/* A tree rooted at c (borrowed; not started yet; it must outlive the tree): c's run keys as
 * set now go to every branch, and c's callback gets a recorder in front of it (restored by
 * rc_cont_tree_free). NULL when out of memory or c has started. With branches = all and a
 * locus (free) its status is RC_ERR_CONFIG at once, and it hands out no branch. */
rc_cont_tree *rc_cont_tree_create(rc_cont *c);
/* The next branch, configured and not started, owned by the tree and valid until the next
 * rc_cont_tree_next or rc_cont_tree_free; NULL when no branch is left, or on an error
 * (rc_cont_tree_status < 0, rc_cont_tree_errmsg says why). A branch that fails to start is
 * the caller's to report; the others are still handed out. */
rc_cont *rc_cont_tree_next(rc_cont_tree *t);
/* The branch handed out last: its number, and where it starts: the number of the branch it
 * leaves, the point type (BP, PD) and the continued parameter there (NULL: not needed).
 * Returns its generation (>= 1), or -1 before the first rc_cont_tree_next. */
int rc_cont_tree_origin(const rc_cont_tree *t, int *br, int *parent_br, int *type, double *par);
/* The number of switching points kept so far (each followed once). */
int rc_cont_tree_switching_points(const rc_cont_tree *t);
/* The last error: out of memory while keeping a point (the branch then stopped with
 * RC_STOPPED), or a branch that could not be configured. RC_OK otherwise. */
int rc_cont_tree_status(const rc_cont_tree *t);
const char *rc_cont_tree_errmsg(const rc_cont_tree *t);
void rc_cont_tree_free(rc_cont_tree *t);

#ifdef __cplusplus
}
#endif
#endif
