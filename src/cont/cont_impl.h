/* cont — private parts. */
#ifndef RC_CONT_IMPL_H
#define RC_CONT_IMPL_H

#include "../floquet/floquet.h"
#include "cont.h"

#define RC_MAX_LIST 32

typedef struct rc_parval {
    int ipar;     /* parameter index; -1 = the continued parameter */
    double value;
} rc_parval;

/* What a UZR or STOP value is a value of: a parameter or another b-file column. */
enum { RC_COL_PAR, RC_COL_PERIOD, RC_COL_L2, RC_COL_MU, RC_COL_MON };

/* A UZR or STOP value: a root of column(point) - value along the branch. */
typedef struct rc_colval {
    int col;       /* RC_COL_* */
    int index;     /* RC_COL_PAR: the parameter (-1 = the continued one, until the start);
                      RC_COL_MON: the monitor (resolved at the start) */
    double value;
    char name[96]; /* the column's name as given ("" for the continued parameter) */
} rc_colval;

/* A stop at the n-th point of a type (STOP = LP2). */
typedef struct rc_typestop {
    int type, n;
} rc_typestop;

typedef struct rc_cont_opts {
    int kind;       /* -1 = default (forced when the system is forced, else equilibrium) */
    char parname[128];
    char foldname[128]; /* fold curve: the second free parameter ("" = none) */
    int ntst, ncol, mult, iad, nmx, npr;
    double ds, dsmin, dsmax;
    double epsl, epsu, epss;
    int itmx, itnw, nwtn;
    int chord;      /* corrector: 1 chord on the last factorization, 0 AUTO's Newton */
    double thu;
    int nthl;
    rc_parval thl[RC_MAX_LIST]; /* ipar = -2 means the period T */
    int nuzr;
    rc_colval uzr[RC_MAX_LIST];
    int nstop;
    rc_colval stop[RC_MAX_LIST];
    int ntstop;
    rc_typestop tstop[RC_MAX_LIST];
    unsigned detect; /* bit per rc_point_type */
    int predictor;    /* RC_PRED_*: the guess of the next point (step.c) */
    int arclength;    /* RC_ARC_*: the inner product of the arclength (cont.c) */
    double curve_tol; /* step control from the drawn curve (step.c); 0: the iterations alone */
    double mesh_tol;
    double err_tol;  /* warn for points above it that the mesh cannot follow (0 = never) */
    int ntst_max;
    double period;
    int branch;
    int sw;          /* 0 auto, 1 none, 2 hopf, 3 pd, 4 bp */
    int branches_all;  /* branches = all: rc_cont_tree follows the branches of BP and PD points */
    int branch_depth;  /* ... through this many generations of switching */
    int ntst_set;
} rc_cont_opts;

/* locus_eq.c: the codimension-two tests of a locus of equilibria */
typedef struct rc_eqlocus rc_eqlocus;
/* The loci of orbits whose ends are codimension-two points found from the multipliers. */
enum { RC_LOCUS_NONE, RC_LOCUS_LP, RC_LOCUS_PD, RC_LOCUS_TR };
#define RC_LOCUS_NEND 3 /* end tests of a locus of orbits, at most */
/* Predictors: along the tangent; along the secant through the last two points; on the
 * parabola through the previous point that is tangent to the branch at the current one. */
enum { RC_PRED_TANGENT, RC_PRED_SECANT, RC_PRED_QUADRATIC };
/* The arclength's inner product: AUTO's on the problem as posed; on forced orbits, that of
 * AUTO's formulation with an appended oscillator (rc_cont_dot). */
enum { RC_ARC_PLAIN, RC_ARC_OSCILLATOR };

/* Test functions, in location priority. */
enum { TF_LP, TF_BP, TF_PD, TF_TR, TF_HB, TF_NFIXED };

/* A fully evaluated point: solution, tangent and what was derived from them. */
typedef struct rc_state {
    double *X, *Xdot;
    double *mr, *mi;
    double *tf; /* TF_NFIXED + nuzr + nstop values */
    int det_sign;
    double det_log; /* log|det| of the bordered Jacobian: with det_sign, the BP test's value */
    int stable;
    double mu;
    int iters;
    double s; /* arclength position within the current step */
} rc_state;

struct rc_cont {
    rc_error err;
    const rc_system *sys;
    rc_cont_opts o;
    rc_cont_opts o_user;      /* the options as set, saved at start (rc_cont_start adapts o) */
    const rc_system *base;    /* the system of rc_cont_create (sys may become a locus's) */
    rc_point_fn cb;
    void *cb_ctx;
    rc_sol *restart, *restart_tan; /* restart point and its branch direction (may be NULL) */
    char restart_note[96];         /* d-file note of a locus point's restart ("" otherwise) */
    int restart_type;
    int start_zero; /* 1 + the test function that vanishes at the start, a point of a locus of
                     * its kind (TF_LP, TF_PD, TF_TR, TF_HB; locus_point_orbit); 0: none.
                     * Read by the first step's specials, then cleared */
    /* resolved at start */
    int kind, icp, n, npar, ntf;
    int ifold;                /* fold curve: index of the second free parameter, else -1 */
    int nl2;                  /* a locus: the states the L2 norm covers (0: the first half) */
    int wsign;                /* a locus of orbits: w(T) = wsign w(0) (-1: PD locus), else 1 */
    int itheta;               /* TR locus: index of the rotation angle theta (forced orbits)
                                 or of the rotation rate theta / T (autonomous orbits), a
                                 parameter of the extended system, free; else -1 */
    int ibeta;                /* LP locus of autonomous orbits: index of the period component
                                 beta of the null vector (a parameter of the extended system,
                                 free), else -1 */
    int locus;                /* a locus of orbits: RC_LOCUS_*, else RC_LOCUS_NONE */
    int nlt;                  /* test functions that end a locus (after the STOP values) */
    int lt_dead[RC_LOCUS_NEND]; /* such a test zero at the first point: not used */
    double *phil;             /* TR locus: the leading nl2 x nl2 blocks of the transfer
                                 matrices (the orbit's), NTST of them */
    rc_eqlocus *eql;          /* a locus of equilibria: its codimension-two tests (owned) */
    rc_eqlocus *hbl;          /* a branch of equilibria detecting HB: l1 at its Hopf points */
    rc_system *fsys;          /* fold curve: the extended system (owned; c->sys points to it) */
    rc_coll *coll;
    rc_floquet *flq;
    rc_monitor *mon;
    int nX;
    rc_state cur, nxt, loc;
    rc_state probe;           /* location: the point being tried */
    double *Xa, *dira;        /* base point and direction of the current step */
    double *Yb, *Yd, *wst, *Kref, *bw, *dX, *Xprev, *eigwork;
    double *X0;               /* the corrector's starting point (its Newton fallback) */
    double *mesh_new;         /* mesh adaptation with the same NTST: the next mesh (NTST + 1) */
    rc_state bra, brb;        /* location: the bracket's ends */
    double *brd;              /* location: a trial's border row; differences of points */
    double *thq;              /* weight per q entry of the inner product */
    int osc;                  /* arclength = oscillator on this run (a forced orbit's branch) */
    double *Kosc, kosc_inv;   /* ... its reference u' and weight (cont.c, osc_ref) */
    int kosc_ok;              /* ... Kosc is that of cur.X on the current mesh */
    double *par, *pbuf, *monv, l2;
    rc_sol *colsol;           /* columns.c: the point whose columns a UZR or STOP needs */
    double *colmon;           /* columns.c: its monitor values */
    int ntype[RC_PT_COUNT];   /* points of each type reported on the branch (STOP = LP2) */
    double *rtsig;            /* retrace.c: the b-file columns of the last located points */
    int *rtid, nrt;           /* ... their type, point and label; how many were recorded */
    int *par_set;             /* parameters set by rc_cont_set (they override a restart) */
    int have_prev;
    int border_fixed, border_changed; /* border row kind, for the chord corrector */
    int old_good, old_retry;          /* does the last point's factorization contract well? */
    rc_sol *sol, *tan;        /* the reported point's solution and tangent */
    const rc_sol *report_sol; /* borrowed: the next report's solution instead of X's (a restart
                                 point that is the stored one), then NULL */
    double ds, arclength;
    int locating;             /* a special point is being located (rc_cont_correct) */
    int pt, label, steps, since_adapt, started, done, first_step_ref;
    int ended_mx; /* the branch ended with an MX row: rc_cont_step returns RC_ENDED_MX */
    /* step.c, the curve control: the b-file columns it watches (the parameters, L2, the
     * monitors, the period), ncv of them, for the point before cur, cur and the candidate
     * nxt (rows of cvy), their smallest, largest and largest absolute values so far */
    int ncv, cvhave;          /* cvhave: points of the history known (0, 1: cur, 2) */
    int cvcand;               /* row 2 holds the candidate nxt's columns */
    int *cvmon, ncvmon;       /* the monitors watched (curve_watches), ncvmon of them */
    double *cvy, *cvmin, *cvmax, *cvabs;
    double cvh0;              /* the arclength of the step into cur */
    /* step.c, hidden pairs of sign changes: the signed distance from the unit circle (log of
     * the modulus) of the torus pair and of the real negative multiplier nearest it at the
     * point before cur (NAN: none), the step's length from it to cur, and c->steps + 1 when
     * they were stored (they are cur's predecessor's only while that equals c->steps) */
    double hid_g[2], hid_h;
    int hid_step;
    const double *mon_ready;  /* the X whose solution and monitors c->sol, c->monv and c->l2
                                 hold (the report of that point reuses them), else NULL */
    double report_err;        /* the error estimate of the point last reported (the step's
                                 accuracy guard and mesh adaptation reuse it for cur) */
    int mguard;               /* step.c: the multipliers of the point last reported are not
                                 trusted (its trivial multiplier left +1: mult_untrusted) */
    char reason[512];
};

/* options.c: the typed setters' option part (RC_ERR_CONFIG when key takes no such value) */
int rc_cont_opts_set_double(rc_cont_opts *o, const char *key, double v, rc_error *err);
int rc_cont_opts_set_int(rc_cont_opts *o, const char *key, int v, rc_error *err);
/* cont.c */
int rc_cont_engine(rc_cont *c, int ntst, int ncol, int mult);
/* A new mesh (ntst + 1 points) for the discretization, with the inner product's weights. */
int rc_cont_set_mesh(rc_cont *c, const double *mesh);
double rc_cont_dot(rc_cont *c, const double *X1, const double *X2);
/* A new step's base point in c->cur: the reference orbit of arclength = oscillator follows it
 * (recomputed from cur.X at the next product). */
void rc_cont_arclength_ref(rc_cont *c);
void rc_cont_normalize(rc_cont *c, double *V);
void rc_cont_border_arclength(rc_cont *c, const double *base, const double *dir, double s);
void rc_cont_border_fix(rc_cont *c, double value);
void rc_cont_border_phase(rc_cont *c, const double *ref);
/* Fold curve: the normalization <w, w_ref> = 1 with w_ref from X (the w-part scaled so that X
 * satisfies it). No-op otherwise. */
void rc_cont_border_fold(rc_cont *c, const double *X);
/* fold.c: the extended system (u, w), w' = f_u w, of the folds of base's forced orbits or
 * equilibria, and of the period doublings of forced orbits (closed antiperiodically in w);
 * named base's name + ", " + what. */
rc_system *rc_fold_system_create(const rc_system *base, const char *what);
/* fold.c: the extended system (u, zr, zi) of the torus bifurcations of base's forced orbits
 * of mult forcing periods, with the rotation angle theta as parameter npar(base), named
 * theta_name (see fold.c). */
rc_system *rc_torus_system_create(const rc_system *base, const char *theta_name, int mult);
/* fold.c: the extended system (u, w) of the folds of base's autonomous orbits,
 * w' = f_u w + beta f, with beta a parameter after the base's, named beta_name (see fold.c). */
rc_system *rc_cycle_fold_system_create(const rc_system *base, const char *beta_name);
/* fold.c: the start of an LP locus of equilibria or orbits (forced or autonomous) from an LP
 * point (n states: w and, for autonomous orbits, beta from the stored direction) or from a
 * point of such a locus (2n states; autonomous: beta its last parameter); on orbits the
 * codimension-two ends (c->locus = RC_LOCUS_LP, c->nlt). */
int rc_lp_locus_setup(rc_cont *c);
/* fold.c: the phase condition int <w, u_ref'> dtau = 0 of the null vector of an LP locus of
 * autonomous orbits (row nq - 2), u_ref the u-part of X. */
void rc_lp_locus_phase_border(rc_cont *c, const double *X);
/* locus_tr.c: the parameter arrays of c grown by one entry of value v (a free scalar of a
 * locus's extended system: theta, beta). 0 or RC_ERR_NOMEM. */
int rc_locus_grow_pars(rc_cont *c, double v);
/* The collocation of the user's system (c->sys, r's kind: forced, or autonomous with the
 * phase condition against r) on r's mesh with its factorization at r (no free parameters),
 * and *X (owned by the caller, 2 rc_coll_size doubles: r's vector,
 * then room for a direction). NULL with the reason on c. */
rc_coll *rc_locus_base_engine(rc_cont *c, const rc_sol *r, double **X);
/* Makes fsys (owned from here; NULL: out of memory) the continued system of c: the restart
 * becomes the locus's first point (no switching, its direction dropped), c->n its dimension,
 * and only LP (extrema of the continued parameter) and the user values are detected: the
 * multipliers of the extended system are the critical ones by construction. */
int rc_locus_install(rc_cont *c, rc_system *fsys);
/* The restart of a locus: r's rows (n states) followed on each row by those of the nv
 * vectors v[k] (same mesh and sizes as r), so n (1 + nv) states, with r's mesh, period,
 * multiple and parameters (npar entries: r's, then zeros when npar > r->npar). NULL when out
 * of memory. */
rc_sol *rc_locus_join(const rc_sol *r, int nv, const rc_sol *const *v, int npar);
/* locus_pd.c: the start of a PD locus of forced orbits from a PD point (n states: w is the
 * antiperiodic Floquet vector of the stored orbit) or from a point of a PD locus (2n states):
 * the extended system replaces the user's, c->wsign = -1, c->nl2 = n, and the 1:2 resonance
 * and the fold-flip end the locus (c->nlt = 2, added to c->ntf). */
int rc_pd_locus_setup(rc_cont *c);
/* Is r (2n states) a point of a PD locus, i.e. is its w-part antiperiodic (w(1) = -w(0))? */
int rc_pd_locus_restart_is_pd(const rc_sol *r);
/* locus_tr.c: the start of a TR locus of forced orbits from a TR point (n states: theta and
 * the complex Floquet vector in the rotating frame from the monodromy) or from a point of a
 * TR locus (3n states, theta its last parameter): the extended system (u, zr, zi) replaces
 * the user's, theta becomes a parameter of c (npar + 1) and free, c->nl2 = n, and theta = 0,
 * pi end the locus (c->nlt = 2, added to c->ntf). */
int rc_tr_locus_setup(rc_cont *c);
/* The two normalization borders of a TR locus (rows nq - 2, nq - 1) with the reference z of
 * X (scaled so that X satisfies them). */
void rc_tr_locus_borders(rc_cont *c, const double *X);
/* locus_cycle.c: on an LP, PD or TR locus of orbits (c->locus, c->nl2 = n), the orbit's
 * multipliers (from the leading blocks of the transfer matrices, via c->phil) into S, and MU
 * and the stability apart from the critical ones (the multiplier nearest +1, two for an
 * autonomous orbit; the one nearest -1; the pair nearest exp(+-i theta); and an autonomous
 * orbit's trivial one). */
int rc_locus_orbit_multipliers(rc_cont *c, rc_state *S, double theta);
/* The c->nlt end tests of a locus of orbits at S (its multipliers set) and the angle theta
 * (TR) into tf: NAN for a test that was zero at the first point (c->lt_dead, set while
 * c->pt = 0). The name of end test i for the d-file. */
void rc_locus_end_tests(rc_cont *c, const rc_state *S, double theta, double *tf);
const char *rc_locus_end_name(const rc_cont *c, int i);
/* The value of end test i below which an end of its location's final bracket is the end
 * when the bracket cannot be closed to EPSS (0: such an end stays unlocated). */
double rc_locus_end_ftol(const rc_cont *c, int i);
/* Is the zero of end test i at S (located) the point the test stands for? 1, or 0 with the
 * reason in note (a pair test's zero at a neutral saddle). */
int rc_locus_end_confirm(const rc_cont *c, int i, const rc_state *S, char *note, size_t len);
/* The rotation angle theta of a TR locus at X with parameters p (the rate p[itheta] times the
 * period for autonomous orbits); 0 on other branches. */
double rc_locus_theta(rc_cont *c, const double *X, const double *p);
/* Is S within 1e-4 of an end of a TR locus (an end test nearly zero)? There the locus turns
 * back on itself (beyond the end it is traced again with the conjugate pair), so every
 * parameter has a turning point: it is no LP of the locus. */
int rc_locus_at_end(rc_cont *c, const rc_state *S);
/* The closure of the engine's extended system: w-part antiperiodic when c->wsign = -1. */
int rc_locus_set_closure(rc_cont *c);
/* What every locus system's context starts with: the base system (borrowed), the output
 * weightings' contexts and the error of the last base evaluation. */
typedef struct rc_locus_out {
    const rc_system *base;
    int index;
} rc_locus_out;
struct rc_locus_head;
typedef struct rc_locus_col {
    struct rc_locus_head *head;
    int index; /* the base's column */
} rc_locus_col;
typedef struct rc_locus_head {
    const rc_system *base;
    rc_locus_out *outs; /* owned; freed by the context's destructor */
    rc_locus_col *cols; /* owned: one per user column of the base */
    rc_sol *view;       /* owned: the base's part of a solution, for its user columns */
    rc_error err;
} rc_locus_head;
/* Gives s (a locus system whose context begins with h) the base's name + ", what", its
 * forcing period, time unit, parameters, outputs and user columns evaluated on the first n
 * states. 0, or -1 out of memory. */
int rc_locus_inherit(rc_system *s, rc_locus_head *h, const char *what);
/* columns.c: gives s the base's user columns, each evaluated by the base's function on the
 * base's part of the locus's solution (its first n states, the base's parameters). 0, or -1
 * out of memory. */
int rc_locus_inherit_columns(rc_system *s, rc_locus_head *h);
/* Frees what h owns (for the contexts' destructors; h itself is not freed). */
void rc_locus_head_release(rc_locus_head *h);
/* locus_hb.c: the start of an HB locus of equilibria from an HB point or from a point of such
 * a locus (2n + 2 states): the extended system (u, kappa, v, b) replaces the user's. */
int rc_hopf_locus_setup(rc_cont *c);
/* locus_eq.c: on a locus of equilibria (c->nl2 > 0), the equilibrium's eigenvalues (those of
 * the leading nl2 x nl2 block of the extended Jacobian Jext) into S->mr, S->mi, and MU and
 * the stability apart from the critical eigenvalues. Uses c->eigwork. */
int rc_locus_equilibrium_eigen(rc_cont *c, const double *Jext, rc_state *S);
/* locus_eq.c: the codimension-two tests of an LP (hopf = 0: cusp CP, Bogdanov-Takens BT,
 * zero-Hopf ZH) or HB locus (hopf = 1: BT, generalized Hopf GH, ZH, double Hopf HH) of
 * equilibria, after the locus's system is installed (c->base the user's): c->eql (freed with
 * the run), c->nlt tests added to c->ntf, those off in the run key detect not evaluated. */
int rc_eqlocus_setup(rc_cont *c, int hopf);
/* The workspace alone, for base (borrowed), every test on; NULL when out of memory. Freed by
 * rc_eqlocus_free (NULL: no-op). */
rc_eqlocus *rc_eqlocus_create(const rc_system *base, int hopf);
void rc_eqlocus_free(rc_eqlocus *e);
/* The first Lyapunov coefficient l1 at the point x = (u, kappa, v) of an HB locus at the
 * parameters p (NAN when kappa <= 0 or f_u is singular). 0, or a failed evaluation of the base
 * system with the reason in err. */
int rc_eqlocus_lyapunov(rc_eqlocus *e, const double *x, const double *p, double *l1,
                        rc_error *err);
/* The tests at S (its eigenvalues set, S->X of c's engine) into tf[c->nlt]: NAN for a test
 * that is off, undefined (l1 beyond BT) or was zero at the first point. 0, > 0 recoverable
 * (an evaluation of the base system failed), < 0 fatal; the reason on c. */
int rc_eqlocus_tests(rc_cont *c, const rc_state *S, double *tf);
/* Test i's point type, and whether the locus ends there (BT on an HB locus). */
int rc_eqlocus_type(const rc_cont *c, int i);
int rc_eqlocus_ends(const rc_cont *c, int i);
/* Is the point L located for test i what the test says (ZH and HH: a complex pair on the
 * axis, not a neutral saddle; GH: l1 through zero, not through a pole)? 0 with the reason in
 * note otherwise. */
int rc_eqlocus_confirm(rc_cont *c, int i, const rc_state *L, char *note, size_t len);
/* The d-file note of the point located for test i (name, what continues, coefficients). */
void rc_eqlocus_note(const rc_cont *c, int i, const rc_state *L, char *note, size_t len);
/* The d-file note of the Hopf point S of a branch of equilibria (c->hbl set): its first
 * Lyapunov coefficient, super- or subcritical, and omega; or why l1 was not computed. */
void rc_hopf_point_note(rc_cont *c, const rc_state *S, char *note, size_t len);
/* Is the LP located at L on an LP locus of equilibria the cusp of the current step (the CP
 * test changes sign within the step and is near zero at L)? At a cusp both parameters turn. */
int rc_eqlocus_is_cusp(const rc_cont *c, const rc_state *L);
int rc_cont_correct(rc_cont *c, double *X, int *iters);
/* The arrays of a state, sized for c's discretization (0, or -1 out of memory; free with
 * rc_state_free even then), and their release (zeroes S). */
int rc_state_alloc(rc_cont *c, rc_state *S);
void rc_state_free(rc_state *S);
int rc_cont_finalize(rc_cont *c, rc_state *S);
/* step.c */
/* The curve control's history, sized for c's monitors and parameters (after c->mon exists):
 * 0, or -1 out of memory. Freed by rc_cont_curve_free. */
int rc_cont_curve_alloc(rc_cont *c);
void rc_cont_curve_free(rc_cont *c);
/* retrace.c: the record of located points (after the monitors are created; 0, or -1 out of
 * memory; freed by rc_cont_retrace_free), and the check that a located point repeats one
 * (1, with the note, when it does). */
int rc_cont_retrace_alloc(rc_cont *c);
void rc_cont_retrace_free(rc_cont *c);
int rc_cont_retrace_seen(rc_cont *c, const rc_state *S, int type, char *note, size_t len);
int rc_cont_report(rc_cont *c, rc_state *S, int type, const char *reason);
/* start.c */
int rc_cont_first_point(rc_cont *c);
/* The first orbit's guess of a forced system without a user's start, the linear response (its
 * comment in start.c), on the rows of s (mesh, ntst, ncol and mult set) at c->par, with
 * s->period = mult T_F: exact for a linear system whose forcing has no harmonic above
 * 127 mult. 0, or an error status with the reason in c->err. */
int rc_cont_linear_response(rc_cont *c, rc_sol *s, int at_rest);

/* columns.c: UZR and STOP on any b-file column, and stops at the n-th point of a type */
/* The column `name` as the target of a UZR or STOP value (key names the list in messages): a
 * parameter, PERIOD, L2, MU or a monitor of sys (outputs' and user columns). 0 or a config
 * error ("unknown column 'NAME'"). */
int rc_columns_lookup(const char *key, const rc_system *sys, const char *name, rc_colval *cv,
                      rc_error *err);
/* "LP2": a stop at the second LP (types LP, BP, HB, PD, TR, UZ). 0 or a config error. */
int rc_columns_parse_typestop(const char *key, const char *tok, rc_typestop *ts, rc_error *err);
/* Resolves the UZR and STOP columns against the monitors of c (after they are created) and
 * checks user columns' names against the other columns. 0 or a config error on c. */
int rc_columns_resolve(rc_cont *c);
/* The UZR and STOP test functions of S (S->tf[TF_NFIXED...]): column(S) - value. Needs S->X
 * and S->mu; evaluates the monitors only when a value is on one. 0, > 0 recoverable (an
 * output or column callback failed), < 0 fatal; the reason on c. */
int rc_columns_eval(rc_cont *c, rc_state *S);
/* Counts a reported point of `type`; 1 when a STOP = TYPEn is reached by it (the reason into
 * why), else 0. */
int rc_columns_type_stop(rc_cont *c, int type, char *why, size_t len);

/* options.c */
void rc_cont_opts_default(rc_cont_opts *o);
int rc_cont_opts_set(rc_cont_opts *o, const rc_system *sys, const char *key, const char *value,
                     rc_error *err);

#endif
