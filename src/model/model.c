/* model — loading the system of a constants file. */
#include "model.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "usersys.h"
#include "vehicle.h"

static const char *const model_keys[] = {
    "system.source", "system.name",
    "model.name", "model.gravity", "model.g",
    "parameter.value", "parameter.unit",
    "body.mass", "body.dofs", "body.cg", "body.Ixx", "body.Iyy", "body.Izz", "body.Ixy",
    "body.Ixz", "body.Iyz",
    "flexbody.stiffness", "flexbody.mass", "flexbody.dofs", "flexbody.interface",
    "flexbody.output_nodes",
    "flexbody.modes", "flexbody.cutoff", "flexbody.damping", "flexbody.max_frequency",
    "element.law", "element.from", "element.to", "element.point", "element.from_point",
    "element.to_point", "element.direction", "element.scale", "element.k", "element.preload",
    "element.k1", "element.k2", "element.k3", "element.displacements", "element.forces",
    "element.smooth", "element.side", "element.clearance", "element.c", "element.c_rebound",
    "element.c_jounce", "element.c_high", "element.v_knee", "element.c_rebound_high",
    "element.c_jounce_high", "element.velocities", "element.k_series",
    "input.type", "input.profile", "input.amplitude", "input.amplitudes", "input.phases",
    "input.positions", "input.heights", "input.smooth", "input.frequency",
    "input.angular_frequency", "input.speed", "input.speed_unit", "input.wavelength",
    "input.phase", "input.phase_deg", "input.phase_right", "input.phase_right_deg",
    "input.reference_x", "input.direction", "input.body", "input.point",
    "output.quantity", "output.body", "output.point", "output.direction", "output.element",
    "output.weighting",
    NULL};

const char *const *rc_model_keys(void) { return model_keys; }

struct rc_model {
    rc_error err;
    rc_usersys *user;
    rc_vehicle *veh;
    rc_system *sys; /* owned through user or veh, or directly */
};

RC_ERROR_ACCESSORS(model)

static void dir_of(const char *path, char *buf, size_t len)
{
    const char *s = strrchr(path, '/');
    if (!s)
        snprintf(buf, len, ".");
    else
        snprintf(buf, len, "%.*s", (int)(s - path), path);
}

/* [parameter NAME] value = number: values of parameters the system defines. */
static int apply_parameters(rc_conf *conf, rc_system *sys, rc_error *err)
{
    for (int i = 0; i < conf->nsec; i++) {
        rc_conf_sec *s = &conf->sec[i];
        if (rc_strcasecmp(s->type, "parameter"))
            continue;
        s->used = 1;
        if (!*s->name)
            return rc_conf_error(conf, s, NULL, RC_ERR_CONFIG, "a parameter needs a name"),
                   rc_error_copy(err, &conf->err);
        int ip = rc_system_find_par(sys, s->name);
        if (ip < 0) {
            rc_conf_error(conf, s, NULL, RC_ERR_CONFIG, "'%s' is not a parameter of the system",
                          s->name);
            return rc_error_copy(err, &conf->err);
        }
        double v;
        int st = rc_conf_num(conf, s, "value", 1, &v, err);
        if (st)
            return st;
        rc_system_set_par(sys, ip, NULL, v);
    }
    return RC_OK;
}

rc_model *rc_model_load(rc_conf *conf, const rc_model_options *opt, char **log, rc_error *err)
{
    if (log)
        *log = NULL;
    rc_model *m = rc_calloc(1, sizeof *m);
    if (!m) {
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    rc_conf_declare_keys(conf, model_keys);
    rc_conf_sec *sys = rc_conf_find(conf, "system", NULL);
    if (sys) {
        const char *src = NULL;
        if (rc_conf_str(conf, sys, "source", 1, &src, err)) {
            free(m);
            return NULL;
        }
        char dir[4096], path[8192];
        dir_of(conf->path, dir, sizeof dir);
        if (src[0] == '/')
            snprintf(path, sizeof path, "%s", src);
        else
            snprintf(path, sizeof path, "%s/%s", dir, src);
        if (opt->linear) {
            RC_ERR(err, RC_ERR_CONFIG,
                   "%s:%d: model = linear is for vehicle models; a C system defines its own "
                   "equations",
                   conf->path, sys->line);
            free(m);
            return NULL;
        }
        m->user = rc_usersys_load(path, opt->incdir, log, err);
        if (!m->user) {
            rc_conf_kv *kv = rc_conf_get(sys, "source");
            char msg[RC_ERRMSG_MAX];
            snprintf(msg, sizeof msg, "%s", err->msg);
            int st = err->status;
            RC_ERR(err, st, "%s:%d: %s", conf->path, kv ? kv->line : sys->line, msg);
            free(m);
            return NULL;
        }
        m->sys = rc_usersys_system(m->user);
        const char *name = NULL;
        rc_conf_str(conf, sys, "name", 0, &name, err);
        if (name)
            rc_system_set_name(m->sys, name);
        if (apply_parameters(conf, m->sys, err)) {
            rc_model_free(m);
            return NULL;
        }
        return m;
    }
    if (rc_vehicle_is_vehicle_file(conf)) {
        m->veh = rc_vehicle_load_progress(conf, opt->linear, opt->progress, opt->progress_ctx, err);
        if (!m->veh) {
            free(m);
            return NULL;
        }
        m->sys = rc_vehicle_system(m->veh);
        return m;
    }
    RC_ERR(err, RC_ERR_CONFIG,
           "%s:1: no [system] section and no vehicle model (a vehicle needs [body] sections)",
           conf->path);
    free(m);
    return NULL;
}

rc_system *rc_model_system(rc_model *m)
{
    return m ? m->sys : NULL;
}

rc_vehicle *rc_model_vehicle(rc_model *m)
{
    return m ? m->veh : NULL;
}

void rc_model_free(rc_model *m)
{
    if (!m)
        return;
    if (m->user)
        rc_usersys_free(m->user);
    else if (m->veh)
        rc_vehicle_free(m->veh);
    else
        rc_system_free(m->sys);
    free(m);
}
