/*
 * base — status codes, error records and the user-system descriptor.
 *
 * Everything else in ridecont depends on this module and it depends on nothing but libc and
 * libm. It holds:
 *   - rc_status: one enum built from an X-macro list, with rc_status_str();
 *     negative = error, positive = informative stop, zero = ok.
 *   - rc_error: the error record every handle carries as its first member, so rc_errmsg()
 *     works on any handle. The library never prints, exits or aborts: it records and returns.
 *   - rc_system: the description of an ODE system u' = f(t, u, p) with its parameters,
 *     optional analytic Jacobians, forcing period, starting guess and outputs. Users build one
 *     with rc_system_create() and the rc_system_set_*() setters (in their own program, or in the
 *     `ridecont_system()` entry point of a C file that `ridecont run` compiles and loads).
 *
 * Callback contract (SUNDIALS/NLopt style): the user pointer `ctx` comes last; a NULL output
 * pointer means "not needed"; return 0 on success, > 0 for a recoverable failure (the
 * continuation halves its step and retries), < 0 to abort.
 */
#ifndef RC_BASE_H
#define RC_BASE_H

#include <math.h>
#include <stdarg.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------------
 * Status codes
 * ------------------------------------------------------------------------------------------- */
#define RC_STATUS_LIST(X)                                                                      \
    X(RC_OK, 0, "ok")                                                                          \
    X(RC_DONE, 1, "end of branch reached")                                                     \
    X(RC_STOPPED, 2, "stopped by the caller")                                                  \
    X(RC_ENDED_MX, 3, "branch ended at a failure point (MX)")                                  \
    X(RC_ERR_ARG, -1, "invalid argument")                                                      \
    X(RC_ERR_NOMEM, -2, "out of memory")                                                       \
    X(RC_ERR_IO, -3, "input/output error")                                                     \
    X(RC_ERR_CONFIG, -4, "invalid input")                                                      \
    X(RC_ERR_CONVERGENCE, -5, "no convergence")                                                \
    X(RC_ERR_NAN, -6, "non-finite value")                                                      \
    X(RC_ERR_USER, -7, "user callback failed")                                                 \
    X(RC_ERR_LAPACK, -8, "linear algebra failure")                                             \
    X(RC_ERR_SINGULAR, -9, "singular system")                                                  \
    X(RC_ERR_STATE, -10, "call out of sequence")                                               \
    X(RC_ERR_COMPILE, -11, "compilation failed")                                               \
    X(RC_ERR_NOTFOUND, -12, "not found")                                                       \
    X(RC_ERR_OPTIMIZER, -13, "optimizer failure")

typedef enum {
#define RC_STATUS_ENUM_(name, value, text) name = value,
    RC_STATUS_LIST(RC_STATUS_ENUM_)
#undef RC_STATUS_ENUM_
} rc_status;

/* A short English description of a status code; never NULL. */
const char *rc_status_str(int status);

/* ---------------------------------------------------------------------------------------------
 * Error records
 * ------------------------------------------------------------------------------------------- */
#define RC_ERRMSG_MAX 1024

typedef struct rc_error {
    int status;             /* RC_OK when no error is recorded */
    const char *src_file;   /* where in ridecont the error was recorded (for bug reports) */
    int src_line;
    char msg[RC_ERRMSG_MAX]; /* one line, complete: "bus.ini:12: unknown key 'foo'" */
} rc_error;

void rc_error_clear(rc_error *e);
/* Records an error and returns `status` so callers can write `return RC_ERR(...)`. */
int rc_error_set(rc_error *e, int status, const char *src_file, int src_line, const char *fmt,
                 ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
int rc_error_vset(rc_error *e, int status, const char *src_file, int src_line, const char *fmt,
                  va_list ap);
/* Copies `from` into `to` (used when a handle reports an error of a handle it owns). */
int rc_error_copy(rc_error *to, const rc_error *from);
/* Prefixes the recorded message with `prefix` ("while starting: ..."). */
void rc_error_prefix(rc_error *e, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* How a message says that a file exists when replacing it was not asked for: "PATH "
 * RC_EXISTS_NOT_REPLACED. A caller that offers a way to ask (a command-line option) may look for
 * the phrase and say how; the library's messages name no such option. */
#define RC_EXISTS_NOT_REPLACED "exists and replacing it was not asked for"

#define RC_ERR(e, status, ...) rc_error_set((e), (status), __FILE__, __LINE__, __VA_ARGS__)

/* The message recorded on any ridecont handle (every handle's first member is an rc_error);
 * "" when there is none. The pointer is valid until the next call on that handle. This is the
 * generic form; each handle type rc_X also has the type-checked rc_X_errmsg(const rc_X *). */
const char *rc_errmsg(const void *handle);
/* The status recorded on any ridecont handle (generic form of rc_X_status). */
int rc_errstatus(const void *handle);

/* Defines rc_X_errmsg and rc_X_status, the typed forms of rc_errmsg and rc_errstatus (same
 * results, NULL included), for a handle type rc_X whose first member is `rc_error err`. Used
 * once, without a trailing semicolon, in the file that completes struct rc_X. */
#define RC_ERROR_ACCESSORS(X)                                                                  \
    _Static_assert(offsetof(struct rc_##X, err) == 0, "rc_" #X ": the rc_error comes first");  \
    const char *rc_##X##_errmsg(const rc_##X *h) { return rc_errmsg(h); }                      \
    int rc_##X##_status(const rc_##X *h) { return rc_errstatus(h); }

/* ---------------------------------------------------------------------------------------------
 * Small helpers shared by all modules (not part of the stable API)
 * ------------------------------------------------------------------------------------------- */
void *rc_calloc(size_t count, size_t size);
char *rc_strdup(const char *s);
/* Case-insensitive ASCII string comparison. */
int rc_strcasecmp(const char *a, const char *b);
/* 1 when needle occurs in hay, ignoring ASCII case (an empty needle always does). */
int rc_contains_ci(const char *hay, const char *needle);
/* 1 when every value is finite. Inline (base.c holds the external definition): it guards
 * every right-hand side and output evaluation, mostly of a few values, where the call cost
 * more than the test. */
inline int rc_all_finite(const double *x, size_t count)
{
    /* x * 0 is 0 for a finite x and NaN for an infinite or NaN one: sums without a branch per
     * value (fewer instructions than a test and exit per value at every length), four of them
     * side by side so that their additions do not wait for each other (one sum's chain of
     * dependent additions took four cycles a value) */
    double z0 = 0, z1 = 0, z2 = 0, z3 = 0;
    size_t i = 0;
    for (; i + 4 <= count; i += 4) {
        z0 += x[i] * 0.0;
        z1 += x[i + 1] * 0.0;
        z2 += x[i + 2] * 0.0;
        z3 += x[i + 3] * 0.0;
    }
    for (; i < count; i++)
        z0 += x[i] * 0.0;
    return (z0 + z1) + (z2 + z3) == 0;
}
/* max |x_i| over count values (0 for none; a NaN is passed over). Inline (base.c holds the
 * external definition): four maxima side by side, since one maximum's chain of dependent
 * comparisons takes three cycles a value (the corrector's residuals and corrections); the
 * largest of the four is the same value in any order. */
inline double rc_max_abs(const double *x, size_t count)
{
    double m0 = 0, m1 = 0, m2 = 0, m3 = 0;
    size_t i = 0;
    for (; i + 4 <= count; i += 4) {
        double a0 = fabs(x[i]), a1 = fabs(x[i + 1]), a2 = fabs(x[i + 2]), a3 = fabs(x[i + 3]);
        m0 = a0 > m0 ? a0 : m0;
        m1 = a1 > m1 ? a1 : m1;
        m2 = a2 > m2 ? a2 : m2;
        m3 = a3 > m3 ? a3 : m3;
    }
    for (; i < count; i++) {
        double a = fabs(x[i]);
        m0 = a > m0 ? a : m0;
    }
    m0 = m1 > m0 ? m1 : m0;
    m2 = m3 > m2 ? m3 : m2;
    return m2 > m0 ? m2 : m0;
}
/* mkdir -p with mode 0755: 0, or -1 with errno set. */
int rc_mkdirs(const char *path);
/* Seconds on the monotonic clock (CLOCK_MONOTONIC): for intervals, not dates. */
double rc_monotonic_seconds(void);

/* ---------------------------------------------------------------------------------------------
 * User systems
 * ------------------------------------------------------------------------------------------- */

/* Right-hand side u' = f(t, u, p).
 *   t      time (seconds for vehicle models)
 *   u[n]   state, p[npar] all parameters
 *   f[n]   output, never NULL
 *   dfdu   n x n column-major Jacobian df_i/du_j (dfdu[i + n*j]); NULL = not needed
 *   dfdp   n x npar column-major df_i/dp_k; NULL = not needed
 * Only fill dfdu/dfdp when the system declared them with RC_DERIV_DFDU/RC_DERIV_DFDP;
 * otherwise ridecont computes them by central differences (see rc_system_set_rhs). */
typedef int (*rc_rhs_fn)(double t, const double *u, const double *p, double *f, double *dfdu,
                         double *dfdp, void *ctx);

/* Forcing period T_F(p) > 0 of a forced (non-autonomous) system. Returns 0; > 0 when p has
 * no valid period (a non-positive frequency: recoverable, the step is halved); < 0 to stop. */
typedef int (*rc_period_fn)(const double *p, double *period, void *ctx);
/* Total derivative of f along parameter `ip` when the time moves with it at rate dtdp:
 * col[n] = df/dp_ip (t, u, p) + dtdp df/dt (t, u, p). A forced orbit's Jacobian needs it at
 * t = T(p) tau with dtdp = T'(p) tau (the engine differences f along both otherwise). Called
 * only for the parameters given to rc_system_set_dpar. Returns 0; > 0 recoverable; < 0 to
 * abort. */
typedef int (*rc_dpar_fn)(double t, double dtdp, const double *u, const double *p, int ip,
                          double *col, void *ctx);

/* The right-hand side f[n] and df/du (dfdu[n*n], column-major) with the total parameter
 * derivative col[n] of rc_dpar_fn for parameter ip, the time moving at dtdp, from one call:
 * the values rc_rhs_fn and rc_dpar_fn give at (t, u, p), for a model whose laws' derivatives
 * serve both (evaluated once instead of twice). Called only for a parameter of
 * rc_system_set_dpar and only for a system that declared RC_DERIV_DFDU. Returns 0; > 0
 * recoverable; < 0 to abort. */
typedef int (*rc_rhs_dpar_fn)(double t, double dtdp, const double *u, const double *p, int ip,
                              double *f, double *dfdu, double *col, void *ctx);

/* Partial time derivative of the right-hand side: ft[n] = df/dt (t, u, p), the forcing's rate
 * of change (u and p held fixed). A forced orbit's Jacobian needs it at every collocation point
 * when the forcing period depends on a free parameter (T = 2 pi / omega); without it the engine
 * takes central differences in t (two more right-hand-side calls a point). Returns 0; > 0
 * recoverable; < 0 to abort. */
typedef int (*rc_dfdt_fn)(double t, const double *u, const double *p, double *ft, void *ctx);

/* Starting guess: u(t) for t in [0, T) at the starting parameters (T = response period for
 * forced systems, the guessed period for autonomous ones; for equilibria t = 0). */
typedef int (*rc_start_fn)(double t, const double *p, double *u, void *ctx);

/* Outputs y[nout] = g(t, u, p): the quantities whose max, min, rms (and weighted rms) per
 * response period become monitor columns of the branch file. */
typedef int (*rc_output_fn)(double t, const double *u, const double *p, double *y, void *ctx);
/* Some of the outputs: y[sel[i]] = g_sel[i](t, u, p) for i < nsel (sel increasing, without
 * repeats); the other entries of y are left alone. Each value must equal the one rc_output_fn
 * gives (bit for bit): the monitors mix both. Optional, for outputs that cost less alone. */
typedef int (*rc_output_select_fn)(double t, const double *u, const double *p, const int *sel,
                                   int nsel, double *y, void *ctx);

/* A solution of the continuation (defined by the coll module, coll.h: its states on the mesh,
 * period and parameters; rc_sol_eval, rc_sol_integral read it). */
typedef struct rc_sol rc_sol;

/* A user column (AUTO-07p's PVLS): *value = a number computed from the whole solution `sol`
 * (an equilibrium or one period of an orbit: e.g. a state at t = 0, the orbit's integral of a
 * state), which becomes a b-file column and a column UZR and STOP accept. ctx is the system's
 * context. Returns 0; > 0 recoverable (the step is halved); < 0 to abort. */
typedef int (*rc_column_fn)(const rc_sol *sol, double *value, void *ctx);

/* Frequency weighting |W(f)| for f in cycles per time unit (Hz when time is in seconds). */
typedef double (*rc_weight_fn)(double f, void *ctx);
/* Complex frequency response W(f) = *re + i *im of a weighting filter, f in cycles per time
 * unit: the phase matters for measures of the weighted time signal (peak, fourth power). */
typedef void (*rc_response_fn)(double f, double *re, double *im, void *ctx);

/* Measures of outputs over one response period, beyond max, min, rms and wrms; each becomes one
 * monitor column. With a_w the output filtered by W (its harmonics multiplied by W(q/T)):
 *   RC_MEASURE_RMS       rms of a_w (|W| only)
 *   RC_MEASURE_CREST     max |a_w| / rms of a_w (0 when a_w is identically 0)
 *   RC_MEASURE_VDV       (param * mean of a_w^4)^(1/4): the vibration dose value of a_w
 *                        repeated over an exposure of `param` time units
 *   RC_MEASURE_SPERLING  0.896 (sum over harmonics q >= 1 of (param A_q)^3 |W(f_q)| / f_q)^(1/10),
 *                        A_q the peak amplitude of harmonic q of the output (unfiltered), f_q
 *                        = q/T: Sperling's ride index with A in cm/s^2 when param converts the
 *                        output to cm/s^2 and f is in Hz
 *   RC_MEASURE_RSS       param * sqrt(sum over the measure's outputs i of rms(W_i y_i)^2)
 * For an equilibrium (a constant y) a_w = W(0) y: rms |a_w|, crest 1 (0 if a_w = 0), VDV
 * param^(1/4) |a_w|, Sperling 0. */
typedef enum {
    RC_MEASURE_RMS,
    RC_MEASURE_CREST,
    RC_MEASURE_VDV,
    RC_MEASURE_SPERLING,
    RC_MEASURE_RSS
} rc_measure_kind;

enum { RC_MEASURE_MAX_OUTPUTS = 3 };

/* One measure as the system holds it (read-only for callers). */
typedef struct rc_measure_def {
    rc_measure_kind kind;
    const char *name; /* the column name */
    const char *unit; /* its unit ("" none) */
    double param;
    int nout;                                 /* 1, or 1..RC_MEASURE_MAX_OUTPUTS for RSS */
    int out[RC_MEASURE_MAX_OUTPUTS];          /* output indices */
    rc_response_fn w[RC_MEASURE_MAX_OUTPUTS]; /* their weightings (NULL: W = 1) */
    void *wctx[RC_MEASURE_MAX_OUTPUTS];       /* borrowed */
} rc_measure_def;

enum {
    RC_DERIV_DFDU = 1u << 0, /* the rhs fills dfdu */
    RC_DERIV_DFDP = 1u << 1  /* the rhs fills dfdp */
};

typedef struct rc_system rc_system;
/* The typed forms of rc_errmsg and rc_errstatus for a system. */
const char *rc_system_errmsg(const rc_system *s);
int rc_system_status(const rc_system *s);

/* A system with n >= 1 states and npar >= 0 parameters. Parameters are named p1..pnpar and
 * zero until set. Returns NULL when out of memory or n < 1 or npar < 0. */
rc_system *rc_system_create(int n, int npar);
/* Frees the system (and calls the context destructor, if one was given). NULL is a no-op. */
void rc_system_free(rc_system *sys);

/* The right-hand side and which derivatives it provides (RC_DERIV_* flags). Derivatives it
 * does not provide are computed by central differences with steps
 *     h_i = eps^(1/3) * max(|x_i|, 1)       (eps = DBL_EPSILON, x = u, p or t)
 * which balances truncation O(h^2) against rounding O(eps/h): about 1e-10 relative accuracy
 * for smooth f. */
int rc_system_set_rhs(rc_system *sys, rc_rhs_fn f, unsigned derivs);
/* The total parameter derivative (rc_dpar_fn) for the parameters with which[i] != 0 (npar
 * flags, copied; which = NULL: none, which also removes fn). The other parameters' columns stay
 * central differences. */
int rc_system_set_dpar(rc_system *sys, rc_dpar_fn fn, const unsigned char *which);
/* The right-hand side with one parameter's total derivative (rc_rhs_dpar_fn; NULL removes it,
 * and so do rc_system_set_rhs and rc_system_set_dpar): a forced orbit's Jacobian then takes
 * the column of its first free parameter, when that one has a total derivative, from it, one
 * call per collocation point. */
int rc_system_set_rhs_dpar(rc_system *sys, rc_rhs_dpar_fn fn);
/* 1 when the system has the combined function of rc_system_set_rhs_dpar. */
int rc_system_has_rhs_dpar(const rc_system *sys);
/* 1 when parameter `index` has the total derivative of rc_system_set_dpar. */
int rc_system_has_dpar(const rc_system *sys, int index);
/* The analytic time derivative df/dt (rc_dfdt_fn; NULL removes it: central differences in t
 * again). Kept apart from the right-hand side so that its signature, and every system written
 * for it, stays as it is; only a forced system whose period moves with a free parameter needs
 * it. */
int rc_system_set_dfdt(rc_system *sys, rc_dfdt_fn fn);
/* 1 when the system has the time derivative of rc_system_set_dfdt. */
int rc_system_has_dfdt(const rc_system *sys);
/* Compares the system's df/dt (rc_system_set_dfdt) with central differences in t at (t, u, p):
 * RC_OK when every component agrees within tol * max(|df/dt|_inf) plus the differences' own
 * rounding (1e3 eps max(|f|_inf, 1) / h), and at once when the system has no df/dt;
 * RC_ERR_CONFIG, naming the worst component and both values, when not; 1 when f or df/dt
 * failed recoverably or was not finite at that point (nothing compared); < 0 when a callback
 * asked to abort; RC_ERR_NOMEM. The reason is recorded in err. `ridecont run` checks a loaded C
 * system this way (rc_usersys_load). */
int rc_system_check_dfdt(const rc_system *sys, double t, const double *u, const double *p,
                         double tol, rc_error *err);
/* Name and value of parameter `index` (0-based). The name is copied. */
int rc_system_set_par(rc_system *sys, int index, const char *name, double value);
/* Name of state `index` (0-based; default u1..un). The name is copied. */
int rc_system_set_state_name(rc_system *sys, int index, const char *name);
/* A model name, used in file headers and plot titles. Copied. */
int rc_system_set_name(rc_system *sys, const char *name);
/* Makes the system forced: its forcing period is T_F(p). */
int rc_system_set_forcing_period(rc_system *sys, rc_period_fn period);
/* A starting guess; without one, forced orbits start from the linear response about the
 * equilibrium, computed in the frequency domain. */
int rc_system_set_start(rc_system *sys, rc_start_fn start);
/* Outputs: nout functions of (t, u, p), computed together by `fn`. Names are copied. Without
 * outputs the states themselves are the outputs. */
int rc_system_set_outputs(rc_system *sys, int nout, const char *const *names, rc_output_fn fn);
/* The evaluation of a selection of the outputs (rc_output_select_fn; NULL: none, the whole
 * output function serves every selection). rc_system_set_outputs removes it. RC_ERR_ARG
 * without outputs. */
int rc_system_set_output_select(rc_system *sys, rc_output_select_fn fn);
/* A frequency weighting for output `index`; its weighted RMS becomes a wrms(NAME) column.
 * `wctx` is borrowed. */
int rc_system_set_output_weight(rc_system *sys, int index, rc_weight_fn weight, void *wctx);
/* Adds a user column `name` (a name as for parameters, without ':'; copied) with its unit
 * ("" = none; copied), computed by fn after the output monitors on every point. Its name must
 * differ from the parameters' and the other columns' (checked when a continuation starts). */
int rc_system_add_column(rc_system *sys, const char *name, const char *unit, rc_column_fn fn);
/* As rc_system_add_column, with ctx (borrowed; NULL: the system's context) passed to fn
 * instead of the system's context: a locus system carries its base's columns this way. */
int rc_system_add_column_ctx(rc_system *sys, const char *name, const char *unit, rc_column_fn fn,
                             void *ctx);
/* Adds a measure column (rc_measure_kind) called `name` (copied; unit copied, "" none) of
 * outputs out[0..nout-1] (nout = 1 except for RC_MEASURE_RSS, which takes 1..3) with the
 * weightings w[i] (NULL: none) and their borrowed contexts wctx[i] (wctx may be NULL). The
 * measures are kept in the order added, after the max/min/rms/wrms columns of every output;
 * rc_system_set_outputs removes them. RC_ERR_ARG for a bad kind, index, count, name or param
 * (VDV: param > 0; Sperling: param > 0). */
int rc_system_add_measure(rc_system *sys, rc_measure_kind kind, const char *name,
                          const char *unit, double param, int nout, const int *out,
                          const rc_response_fn *w, void *const *wctx);
/* Number of measures and measure k (valid until the measures or outputs change; NULL outside
 * 0..count-1). */
int rc_system_measure_count(const rc_system *sys);
const rc_measure_def *rc_system_measure(const rc_system *sys, int k);
/* Copies the measures of src onto dst, whose outputs must have the same indices (the
 * weighting contexts stay borrowed from src's owner). */
int rc_system_copy_measures(rc_system *dst, const rc_system *src);
/* The parameter (0-based index) that scales the excitation from zero (no forcing) to its value:
 * used to reach the first forced orbit by continuation when Newton from the linear response
 * fails. */
int rc_system_set_excitation_par(rc_system *sys, int index);
/* Units, for file headers and plot axes ("Hz", "m/s^2"; copied; "" = none). The time unit is
 * that of t (vehicle models use "s"); it labels periods and fixes the frequency unit of output
 * weightings (1/time unit). */
int rc_system_set_par_unit(rc_system *sys, int index, const char *unit);
int rc_system_set_output_unit(rc_system *sys, int index, const char *unit);
int rc_system_set_time_unit(rc_system *sys, const char *unit);

/* The user pointer passed to every callback; borrowed unless `destroy` is non-NULL, in which
 * case rc_system_free calls destroy(ctx). */
int rc_system_set_context(rc_system *sys, void *ctx, void (*destroy)(void *ctx));

/* Read-only accessors. */
int rc_system_dim(const rc_system *sys);
int rc_system_npar(const rc_system *sys);
int rc_system_nout(const rc_system *sys);
const char *rc_system_name(const rc_system *sys);
const char *rc_system_par_name(const rc_system *sys, int index);
double rc_system_par_value(const rc_system *sys, int index);
const char *rc_system_state_name(const rc_system *sys, int index);
const char *rc_system_output_name(const rc_system *sys, int index);
int rc_system_output_weighted(const rc_system *sys, int index);
/* User columns: count, name and unit of column `index` (NULL outside the range). */
int rc_system_ncolumns(const rc_system *sys);
const char *rc_system_column_name(const rc_system *sys, int index);
const char *rc_system_column_unit(const rc_system *sys, int index);
/* Units ("" when not set; never NULL). */
const char *rc_system_par_unit(const rc_system *sys, int index);
const char *rc_system_output_unit(const rc_system *sys, int index);
const char *rc_system_time_unit(const rc_system *sys);
int rc_system_is_forced(const rc_system *sys);
/* The RC_DERIV_* flags given with the right-hand side. */
unsigned rc_system_derivs(const rc_system *sys);
int rc_system_excitation_par(const rc_system *sys);
/* Index of the parameter called `name` (case-insensitive), or -1. */
int rc_system_find_par(const rc_system *sys, const char *name);
/* Copies all parameter values into p[npar]. */
void rc_system_get_pars(const rc_system *sys, double *p);

/* sin x into *sn and cos x into *cs in one call, for the forcing terms of user systems (a
 * right-hand side's cos(omega t), its df/dp's and df/dt's sin(omega t)); the vehicle models
 * use it for their inputs. A pure function of x: in the default rounding mode (to nearest)
 * within 2 units in the last place of libm's sin and cos and 1.2e-16 absolute for |x| < 1e6
 * (test_model, test_sincos), x itself and 1 for |x| < 2^-27, libm's own values for larger |x|
 * and for x not finite; 7 ns a call against libm's sincos 13 ns on the machine of
 * doc/validation.md (libm guards the rounding mode and reduces any x). Compiled in the
 * library (base/sincos_impl.h), so that the caller's floating-point flags (-ffast-math would
 * undo the reduction's rounding) cannot change it. */
void rc_sincos(double x, double *sn, double *cs);

/* ---------------------------------------------------------------------------------------------
 * Evaluation (used by the engine; users normally do not call these)
 * ------------------------------------------------------------------------------------------- */
typedef struct rc_syswork rc_syswork;
/* Workspace for evaluations with finite-difference derivatives; one per thread of use. */
rc_syswork *rc_syswork_create(const rc_system *sys);
void rc_syswork_free(rc_syswork *w);

/* f(t,u,p) and, where non-NULL, J = df/du (n x n), Jp = df/dp for the nip parameters listed in
 * ip (n x nip) and ft = df/dt. Analytic derivatives are used where the system declared them
 * (RC_DERIV_* flags; rc_system_set_dfdt for ft), central differences otherwise. Returns 0; 1
 * for a recoverable failure (a callback returned > 0 or produced a non-finite value); a
 * negative status when a callback asked to abort. The reason is recorded in err. */
int rc_system_eval(const rc_system *sys, rc_syswork *w, double t, const double *u,
                   const double *p, double *f, double *J, int nip, const int *ip, double *Jp,
                   double *ft, rc_error *err);
/* rc_system_eval at the m points t[k], u = y + k n (k < m), into f + k n and, where non-NULL,
 * J + k n n, Jp + k n nip and ft + k n: the same values, the same callbacks in the same order
 * and the same status and error as m calls of rc_system_eval in turn, but with analytic
 * derivatives the finiteness of the m points' results is checked once (a point after one that
 * gave a non-finite value is then evaluated too, and its results are not used). */
int rc_system_eval_points(const rc_system *sys, rc_syswork *w, int m, const double *t,
                          const double *y, const double *p, double *f, double *J, int nip,
                          const int *ip, double *Jp, double *ft, rc_error *err);
/* rc_system_eval_points with df/du into J (non-NULL) and, instead of df/dp and df/dt, the total
 * derivative of parameter ip (rc_system_has_dpar) at the rates dtdp[k] into col + k n: from the
 * combined function (rc_system_set_rhs_dpar) when the system has one and declared
 * RC_DERIV_DFDU, else rc_system_eval and rc_system_eval_dpar in turn at each point. The status
 * and error are those of these calls in turn. */
int rc_system_eval_points_dpar(const rc_system *sys, rc_syswork *w, int m, const double *t,
                               const double *dtdp, const double *y, const double *p, double *f,
                               double *J, int ip, double *col, rc_error *err);
/* The total parameter derivative col[n] of rc_dpar_fn for parameter ip (which must have one,
 * rc_system_has_dpar): 0; 1 for a recoverable failure or a non-finite value; < 0 when the
 * callback asked to abort. The reason is recorded in err. */
int rc_system_eval_dpar(const rc_system *sys, double t, double dtdp, const double *u,
                        const double *p, int ip, double *col, rc_error *err);
/* Outputs y[nout] (the states when the system has no output function). */
int rc_system_eval_outputs(const rc_system *sys, double t, const double *u, const double *p,
                           double *y, rc_error *err);
/* Outputs sel[0..nsel-1] (increasing, without repeats) into y[sel[i]] (y holds nout values;
 * without a selection function every output is evaluated), with the status and finiteness
 * checks of rc_system_eval_outputs on the selected ones. */
int rc_system_eval_outputs_select(const rc_system *sys, double t, const double *u, const double *p,
                                  const int *sel, int nsel, double *y, rc_error *err);
/* User column `index` of sol: 0; 1 when the callback reported a recoverable failure; < 0 when it
 * asked to stop or gave a non-finite value. The reason is recorded in err. */
int rc_system_eval_column(const rc_system *sys, int index, const rc_sol *sol, double *value,
                          rc_error *err);
/* Frequency weighting of output `index` at frequency f (1 when it has none). */
double rc_system_output_weight(const rc_system *sys, int index, double f);
/* Forcing period T_F(p): 0; 1 when the period function reported a recoverable failure; < 0
 * when it asked to stop, the system is not forced, or T_F is not positive and finite. */
int rc_system_eval_period(const rc_system *sys, const double *p, double *period, rc_error *err);
/* 1 when a starting guess function is set; rc_system_eval_start calls it. */
int rc_system_has_start(const rc_system *sys);
int rc_system_eval_start(const rc_system *sys, double t, const double *p, double *u,
                         rc_error *err);

#ifdef __cplusplus
}
#endif
#endif
