/*
 * model — systems described by constants files.
 *
 * A constants file either names a user system written in C
 *     [system]
 *     source = duffing.c      ; relative to the constants file
 * or describes a vehicle model (bodies, elements, inputs, outputs: see model/vehicle.h and
 * doc/models.md); a file with [body] sections is a vehicle model. In both
 * cases `[parameter NAME]` sections give parameter values (for C systems they may only set
 * parameters the C file defines) and the `[run]` section holds run keys, which the caller hands
 * to rc_cont_set().
 */
#ifndef RC_MODEL_H
#define RC_MODEL_H

#include "../base/base.h"
#include "../conf/conf.h"
#include "vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rc_model rc_model;
/* The typed forms of rc_errmsg and rc_errstatus for an rc_model. */
const char *rc_model_errmsg(const rc_model *h);
int rc_model_status(const rc_model *h);

typedef struct rc_model_options {
    const char *incdir; /* where ridecont.h lives, for compiling user C systems */
    int linear;         /* 1: the linearized model (run key `model = linear`), 0: nonlinear */
    rc_vehicle_progress_fn progress; /* progress of flexbody reductions (may be NULL) */
    void *progress_ctx;
} rc_model_options;

/* Builds the system of a constants file. Sections it uses are marked used in conf. On error
 * NULL, with "file:line: ..." in err; *log receives a compiler log when a C system does not
 * compile (caller frees; may be NULL). */
rc_model *rc_model_load(rc_conf *conf, const rc_model_options *opt, char **log, rc_error *err);
rc_system *rc_model_system(rc_model *m);
/* Every section.key a model file may contain ([system], [parameter], vehicle sections), as a
 * NULL-terminated list of "type.key" strings (declared to the reader with
 * rc_conf_declare_keys, printed by `ridecont keys`). */
const char *const *rc_model_keys(void);
/* The vehicle model behind the system (owned by m), or NULL for a user C system. */
rc_vehicle *rc_model_vehicle(rc_model *m);
void rc_model_free(rc_model *m);

#ifdef __cplusplus
}
#endif
#endif
