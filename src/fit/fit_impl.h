/* fit — private parts shared by the files of the module: the fit's handle and its targets,
 * and the helpers more than one file uses. By role: fit.c the handle (create, options,
 * results), fit_read.c the [fit], [free] and [target] sections, fit_eval.c the model's value of
 * every residual, fit_opt.c the NLopt stages and the run, fit_stats.c sensitivities,
 * identifiability and uncertainties, fit_write.c the fitted constants file. */
#ifndef RC_FIT_IMPL_H
#define RC_FIT_IMPL_H

#include "fit.h"
#include "../io/io.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <nlopt.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../cont/cont.h"
#include "../la/la.h"
#include "../modal/modal.h"

/* ---------------------------------------------------------------------------------------------
 * structures
 * ------------------------------------------------------------------------------------------- */
enum { MEAS_MAX, MEAS_MIN, MEAS_RMS, MEAS_WRMS, MEAS_AMPLITUDE, MEAS_RANGE };
enum { METHOD_SOLVE, METHOD_CONT };

typedef struct fref {
    int kind;        /* RC_MODES_* */
    int start_index; /* index among the modes at the start */
    int oscillatory; /* damped: a complex pair at the start */
    double *re, *im; /* start shape (im NULL for undamped) */
    char name[128];  /* name at the start */
    int cur;         /* matched mode at the last evaluation */
    double mac;      /* its MAC */
} fref;

typedef struct ftarget {
    char *name;
    int line, type;
    int kind;        /* modes: RC_MODES_UNDAMPED / DAMPED */
    char *mode_text; /* mode selection by name, or NULL */
    int index;       /* 1-based index, or 0 */
    int sel_line;    /* line of the selection key */
    int ref;         /* reference mode */
    char *output;    /* response */
    int measure, method, ipar;
    double at;
    int mon[2]; /* monitor indices (max, min for amplitude/range) */
    int elem;   /* damper */
    double defl;
    int npts;
    double *vel, *force;
    double value, sigma, weight;
    int has_sigma;
    int r0;     /* first residual */
    rc_cont *c; /* response: the continuation, made at the first evaluation, reset for the
                   next (owned) */
} ftarget;

typedef struct fstart {
    double *x0, *x; /* normalized */
    double *v0, *v; /* in the parameters' units */
    double obj;
    int result, evals, same;
    rc_fit_start pub; /* the view handed out by rc_fit_start_get */
} fstart;

struct rc_fit {
    rc_error err;
    rc_vehicle *v;
    rc_system *sys;
    int npar, nq;
    char path[4096]; /* the fit file */
    /* options */
    char alg[64], polish[64], local[64];
    int maxeval, polish_maxeval, starts, unident_error;
    double maxtime, xtol, ftol_rel, ftol_abs, step0, starts_tol, rank_tol, fd_step, mac_min;
    /* free parameters */
    int nfree, capfree;
    rc_fit_param *fp;
    /* targets */
    int nt, capt;
    ftarget *t;
    int nres;
    rc_fit_resid *res;
    int any_modal;
    /* run keys for the response continuations */
    int nrk, caprk;
    char **rk_key, **rk_val;
    /* progress */
    rc_fit_progress_fn progress;
    void *progress_ctx;
    /* work */
    rc_modal *modal;
    rc_vehicle_work *vw;
    fref *refs;
    int nrefs;
    double *p0, *p, *y, *r, *th, *xw, *xg;
    double *macw; /* nrefs x ncandidates */
    int *cand;
    /* run state */
    nlopt_opt opt; /* the running optimizer (for force_stop) */
    int cur_start, cur_stage, evals, failed, stopped;
    double best_obj;
    /* results */
    int ran, nstarts, best, noptima, result;
    fstart *st;
    double obj0, obj;
    double *D, *sv, cond;
    int sigma_scaled;
    char algstr[160];
};

/* the words of a response target's `measure` (fit_read.c), in MEAS_* order, NULL-terminated */
extern const char *const rc_fit_measure_words[];

/* ---- fit.c ---- */
/* Frees the results of a run (starts, sensitivities, reference modes) and marks f not run. */
void rc_fit_free_results(rc_fit *f);
/* s without leading and trailing blanks, into buf (len bytes); returns buf. */
const char *rc_fit_trimmed(const char *s, char *buf, size_t len);
/* A whole string as a finite number / an int: 0, or -1 (out untouched). */
int rc_fit_parse_num(const char *v, double *out);
int rc_fit_parse_int(const char *v, int *out);
/* Index of v (trimmed, case-insensitive) in the NULL-terminated words, or -1; the words as
 * "a, b, c" into buf. */
int rc_fit_word_index(const char *v, const char *const *words);
void rc_fit_words_list(const char *const *words, char *buf, size_t len);
/* An NLopt algorithm by name (case-insensitive), or -1; whether it needs a local optimizer;
 * whether it is global. */
int rc_fit_algorithm_of(const char *name);
int rc_fit_needs_local(int a);
int rc_fit_is_global(int a);
/* One [fit] key: 0, or -1 with the reason in msg (ml bytes). */
int rc_fit_option(rc_fit *f, const char *key, const char *v, char *msg, size_t ml);

/* ---- fit_eval.c ---- */
/* A free parameter's value th and its normalized coordinate x in [0, 1] (log or linear). */
double rc_fit_to_x(const rc_fit_param *q, double th);
double rc_fit_from_x(const rc_fit_param *q, double x);
/* The full parameter vector p[npar] for normalized x (ties applied). */
void rc_fit_fill_pars(const rc_fit *f, const double *x, double *p);
/* "name = value, ..." of the free parameters in p, for messages. */
void rc_fit_describe_pars(const rc_fit *f, const double *p, char *buf, size_t len);
/* The model's value y[nres] of every residual at the full parameter vector p; counts an
 * evaluation. RC_OK or an error recorded on f. */
int rc_fit_eval_model(rc_fit *f, const double *p, double *y);
/* The weighted residuals r[nres] of y; returns their sum of squares. */
double rc_fit_residuals(const rc_fit *f, const double *y, double *r);
/* S at normalized x; RC_OK or an error (recorded, with the parameter values). */
int rc_fit_objective_at(rc_fit *f, const double *x, double *S);

/* ---- fit_stats.c ---- */
/* D = dr/dln(theta) at x (nres x nfree), by central differences; also J = dr/dx into Jx. */
int rc_fit_sensitivities(rc_fit *f, const double *x, double *D, double *Jx);
/* Singular values of the column-equilibrated D into sv (min(m, n)), condition number, and the
 * flags of the parameters. Returns the number of flagged parameters; names into why. */
int rc_fit_identifiability(rc_fit *f, const double *D, double *sv, double *cond, char *why,
                           size_t wl);
/* Linearized standard uncertainties of the free parameters from Jx (dr/dx) at x. */
void rc_fit_uncertainties(rc_fit *f, const double *Jx, const double *x);

#endif
