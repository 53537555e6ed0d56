/*
 * model/vehicle — vehicle models described in constants files (doc/models.md).
 *
 * A vehicle model is a set of rigid bodies, each with active degrees of freedom among
 * x y z roll pitch yaw (coordinates of its centre of gravity and small rotations about axes
 * through it), connected to each other, to the ground or to road inputs by one-dimensional
 * elements. Every element has a force law F(s, s') of its deflection s and rate s'.
 *
 * Sign convention (a contract, doc/models.md): for an element from body A to body B (or ground,
 * or a road input) along the unit direction n, the deflection is s = n . (u_A - u_B) at the
 * attachment points (extension positive); the force F is tension positive; body A receives
 * -F n, body B +F n. With small rotations the displacement of a point P of a body is
 * u_P = t + theta x (P - CG), so s = g . q is linear in the generalized coordinates q and the
 * generalized force of the element is -F g.
 *
 * Flexible bodies ([flexbody NAME], doc/models.md): a finite-element model reduced by
 * Craig–Bampton (src/flex); its coordinates are the amplitudes of the reduced body's own modes
 * (unit modal mass, stiffness omega^2, modal damping), and element ends, force inputs and
 * outputs attach to its interface nodes (NAME:NODE). Its states are "NAME.mode1", ...
 *
 * State layout of the system handed to the engine: u = [q (nq), q' (nq), e (nm)] where q are
 * the active coordinates in body order (x y z roll pitch yaw within a body) and e the bushing
 * deflections of the nm Maxwell elements (their internal states). States are named
 * "body.z", "body.vz", "element.e".
 *
 * Thread use: the system built here evaluates in a workspace held by the vehicle; use one
 * vehicle (one rc_model) per thread. rc_vehicle_work_create() gives extra workspaces for
 * rc_vehicle_eval() from other code (modal analysis).
 */
#ifndef RC_MODEL_VEHICLE_H
#define RC_MODEL_VEHICLE_H

#include "../base/base.h"
#include "../conf/conf.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------------
 * Force laws: const descriptors with one evaluation function.
 *
 * eval(s, v, c, F, dFds, dFdv) computes the force (tension positive) and both partial
 * derivatives at deflection s and rate v from the law's resolved coefficients c[]; all three
 * outputs must be non-NULL. It allocates nothing and never fails for finite input. The
 * coefficient layouts (what the reader stores in c) are:
 *   spring         k, preload                       F = preload + k s
 *   poly           k1, k2, k3                       F = k1 s + k2 s^2 + k3 s^3
 *   table          n, w, s_1..s_n, F_1..F_n         piecewise linear through (s_i, F_i),
 *                                                   linear extrapolation of the end segments,
 *                                                   each interior corner rounded (C2) over
 *                                                   [s_i - w/2, s_i + w/2] (w = 0: sharp)
 *   stop bump      d, k, w                          F = -k w softplus((-s - d)/w)
 *   stop rebound   d, k, w                          F =  k w softplus(( s - d)/w)
 *                                                   (w = 0: the sharp piecewise-linear law)
 *   damper         c                                F = c v
 *   asymmetric     c_rebound, c_jounce, v0          F = c(v) v, c(v) = (cr + cj)/2
 *                                                       + (cr - cj)/2 tanh(v / v0)
 *                                                   (v0 = 0: c = cr for v > 0, cj for v < 0)
 *   digressive     c, c_high, v_knee, w             slope c for |v| < v_knee, c_high beyond,
 *                                                   knees rounded as table corners over w
 *   asymmetric     cr, cj, crh, cjh, v_knee, w      b(v) Dr(v) + (1 - b(v)) Dj(v) with
 *   digressive                                      b = (1 + tanh(v/w))/2, Dr = cr v + (crh - cr)
 *                                                   R(v - v_knee), Dj = cj v - (cjh - cj)
 *                                                   R(-v - v_knee), R the rounded ramp over w
 *                                                   (crh = cr, cjh = cj: the asymmetric law)
 *   damper table   n, w, v_1..v_n, F_1..F_n         the table law in the rate v
 * softplus(y) = log(1 + e^y) is evaluated as max(y, 0) + log1p(e^-|y|), without overflow.
 * A rounded corner adds (m_right - m_left) (R(s - s_i) - max(s - s_i, 0)) to the piecewise-linear
 * law, R the quartic ramp of vehicle_laws_impl.h (its slope the smoothstep): it meets both
 * segments at s_i -+ w/2 with the same value, slope and curvature (C2) and passes
 * (m_right - m_left) 3 w / 32 above or below the point (so a damper table rounded at v = 0 has a
 * small force at rest; the asymmetric laws do not).
 * ------------------------------------------------------------------------------------------- */
enum {
    RC_LAW_OF_S = 1, /* depends on the deflection (a spring-like law) */
    RC_LAW_OF_V = 2  /* depends on the rate (a damper-like law; usable in a Maxwell element) */
};

typedef struct rc_law_type {
    const char *name; /* "spring", "poly", "table", "stop bump", ... */
    unsigned depends; /* RC_LAW_OF_S or RC_LAW_OF_V */
    int ncoef;        /* number of coefficients; 0 for tables (2 + 2 n) */
    void (*eval)(double s, double v, const double *c, double *F, double *dFds, double *dFdv);
} rc_law_type;

extern const rc_law_type rc_law_spring, rc_law_poly, rc_law_table, rc_law_stop_bump,
    rc_law_stop_rebound, rc_law_damper, rc_law_asymmetric, rc_law_digressive,
    rc_law_asym_digressive, rc_law_damper_table;

/* All laws, NULL-terminated (for conformance tests). */
const rc_law_type *const *rc_law_all(void);

/* softplus(y) = log(1 + e^y) and its derivative, the logistic sigmoid, without overflow. */
double rc_softplus(double y);
double rc_sigmoid(double y);

/* tanh(y) into *th (within 4 ulp(1) absolute) and 1 - tanh(y)^2 into *sech2 (to a few ulp
 * relative), from one exponential: the evaluation the smooth asymmetric dampers use. */
void rc_tanh_sech2(double y, double *th, double *sech2);

/* ---------------------------------------------------------------------------------------------
 * Vehicle models
 * ------------------------------------------------------------------------------------------- */
typedef struct rc_vehicle rc_vehicle;
/* The typed forms of rc_errmsg and rc_errstatus for an rc_vehicle. */
const char *rc_vehicle_errmsg(const rc_vehicle *h);
int rc_vehicle_status(const rc_vehicle *h);

/* Coordinates of a body, in this order within a body. */
enum { RC_DOF_X, RC_DOF_Y, RC_DOF_Z, RC_DOF_ROLL, RC_DOF_PITCH, RC_DOF_YAW, RC_DOF_COUNT };
/* "x", "y", "z", "roll", "pitch", "yaw". */
const char *rc_dof_name(int dof);

/* Reads the vehicle sections of a constants file ([model], [parameter], [body], [element],
 * [input], [output]) and builds its system. linear = 1 replaces every force law by its
 * first-order Taylor expansion about the static equilibrium (s0, s' = 0) at the current
 * parameter values. Sections it reads are marked used in conf (so rc_conf_check_unused()
 * afterwards reports the unknown ones). On error NULL with "file:line: message" in err. */
rc_vehicle *rc_vehicle_load(rc_conf *conf, int linear, rc_error *err);
/* Progress of a long model build: the reduction of flexbody `body` is at `stage`, fraction
 * `done` in [0, 1]. Called only when a reduction runs (not when it comes from the cache).
 * A nonzero return stops the load with RC_STOPPED. */
typedef int (*rc_vehicle_progress_fn)(const char *body, const char *stage, double done,
                                      void *ctx);
/* rc_vehicle_load with a progress callback (fn may be NULL). */
rc_vehicle *rc_vehicle_load_progress(rc_conf *conf, int linear, rc_vehicle_progress_fn fn,
                                     void *ctx, rc_error *err);
/* 1 when the file describes a vehicle (has a [body] section). */
int rc_vehicle_is_vehicle_file(const rc_conf *conf);
/* Frees the vehicle and its system. NULL is a no-op. */
void rc_vehicle_free(rc_vehicle *v);
/* The system (owned by the vehicle; valid until rc_vehicle_free). */
rc_system *rc_vehicle_system(rc_vehicle *v);
const char *rc_vehicle_name(const rc_vehicle *v);
/* Checks, for parameters p (--set values, a restart, a continuation), the sign conditions the
 * reader checks at the file's values on every value given by a parameter (mass = m,
 * smooth = w_stop, ...). RC_OK, or RC_ERR_CONFIG with the reader's message and the parameter:
 * "file:line: [section]: key = value must be positive (parameter NAME = value)". The system's
 * right-hand side applies the same check whenever its parameters change: a recoverable
 * failure (the step is halved) whose reason rc_vehicle_failure gives. */
int rc_vehicle_check_parameters(const rc_vehicle *v, const double *p, rc_error *err);
/* Why the model's last evaluation failed ("" when none has failed). */
const char *rc_vehicle_failure(const rc_vehicle *v);
int rc_vehicle_is_linear(const rc_vehicle *v);

/* Sizes: nq generalized coordinates, nm Maxwell states, n = 2 nq + nm states. */
int rc_vehicle_nq(const rc_vehicle *v);
int rc_vehicle_nmaxwell(const rc_vehicle *v);
int rc_vehicle_nbodies(const rc_vehicle *v);
const char *rc_vehicle_body_name(const rc_vehicle *v, int body);
/* Body and dof (RC_DOF_*) of coordinate i; for mode k of a flexbody the dof is
 * RC_DOF_COUNT + k. */
int rc_vehicle_coord_body(const rc_vehicle *v, int i);
int rc_vehicle_coord_dof(const rc_vehicle *v, int i);
/* Free-free natural frequency (Hz) of mode k of flexbody `body`'s reduced model: 0 for its
 * rigid-body modes, -1 when body is not a flexbody or k is out of range. */
double rc_vehicle_flex_mode_hz(const rc_vehicle *v, int body, int k);
/* Name of the element of Maxwell state m (0 .. nm-1). */
const char *rc_vehicle_maxwell_name(const rc_vehicle *v, int m);
/* Coordinate index of (body, dof), or -1 when that dof is not active. */
int rc_vehicle_coord_index(const rc_vehicle *v, int body, int dof);

/* Evaluation workspace (sized once; rc_vehicle_eval allocates nothing). */
typedef struct rc_vehicle_work rc_vehicle_work;
/* The typed forms of rc_errmsg and rc_errstatus for an rc_vehicle_work. */
const char *rc_vehicle_work_errmsg(const rc_vehicle_work *h);
int rc_vehicle_work_status(const rc_vehicle_work *h);
rc_vehicle_work *rc_vehicle_work_create(const rc_vehicle *v);
void rc_vehicle_work_free(rc_vehicle_work *w);

/* The right-hand side f (n) and, when J is non-NULL, df/du (n x n column-major) at (t, u, p),
 * as the system does. Returns 0, 1 for a recoverable failure (non-finite value, no static
 * equilibrium for the linear model), < 0 on bad arguments; the reason in rc_errmsg(w). */
int rc_vehicle_eval(const rc_vehicle *v, rc_vehicle_work *w, double t, const double *u,
                    const double *p, double *f, double *J);
/* The same with every input off (the road at rest, no applied force): the autonomous vehicle,
 * whose Jacobian at the static equilibrium gives the damped modes. */
int rc_vehicle_eval_unforced(const rc_vehicle *v, rc_vehicle_work *w, const double *u,
                             const double *p, double *f, double *J);

/* Static equilibrium u0 (n states) at parameters p, with every input switched off: u = 0 when
 * it already is one (gravity off and laws without force at zero deflection), otherwise a
 * damped Newton solve from u = 0. Returns 0, or 1 when it does not converge. */
int rc_vehicle_equilibrium(const rc_vehicle *v, rc_vehicle_work *w, const double *p, double *u0);

/* The linearized second-order model about the static equilibrium at p:
 *   M q'' + C q' + K q = ...   (nq x nq, column-major; any may be NULL)
 * where M is the mass matrix and K, C the tangent stiffness and damping of every element
 * except Maxwell elements (a Maxwell element has its own state; use the full Jacobian
 * rc_vehicle_eval at u0 for it). With all dampers and Maxwell elements removed, K and M give
 * the undamped natural frequencies. */
int rc_vehicle_matrices(const rc_vehicle *v, rc_vehicle_work *w, const double *p, double *M,
                        double *C, double *K);

/* Elements by name (case-insensitive; -1 when there is none), their count and names. */
int rc_vehicle_nelements(const rc_vehicle *v);
int rc_vehicle_find_element(const rc_vehicle *v, const char *name);
const char *rc_vehicle_element_name(const rc_vehicle *v, int e);
/* RC_LAW_OF_S or RC_LAW_OF_V: what element e's law depends on (a Maxwell element: its
 * damper law, RC_LAW_OF_V). */
unsigned rc_vehicle_element_depends(const rc_vehicle *v, int e);
/* The force of element e's law at deflection s and rate sdot, times the element's scale, at
 * parameters p: F = scale * F_law(s, sdot). For a Maxwell element the force of its damper law
 * alone (a damper test at constant velocity, where the series bushing carries a constant
 * force). The law is the one in the file even for the linear model. Returns 0, 1 when p is
 * invalid for the model (reason in rc_errmsg(w)), < 0 on bad arguments. Allocates nothing. */
int rc_vehicle_element_force(const rc_vehicle *v, rc_vehicle_work *w, int e, const double *p,
                             double s, double sdot, double *F);

#ifdef __cplusplus
}
#endif
#endif
