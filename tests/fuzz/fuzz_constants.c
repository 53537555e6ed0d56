/* Fuzz harness: the constants reader, the vehicle model assembly and the modal analysis.
 * Files with a [system] section are read but not loaded (they name C code to compile). */
#include "fuzz.h"

static void modes(rc_model *m)
{
    rc_vehicle *veh = rc_model_vehicle(m);
    rc_system *sys = rc_model_system(m);
    double *p = rc_calloc((size_t)rc_system_npar(sys) + 1, sizeof(double));
    rc_modal *md = veh ? rc_modal_create(veh) : NULL;
    if (p && md) {
        rc_system_get_pars(sys, p);
        if (!rc_modal_compute(md, p))
            for (int kind = RC_MODES_UNDAMPED; kind <= RC_MODES_DAMPED; kind++)
                for (int i = 0; i < rc_modal_count(md, kind); i++) {
                    char fb[256];
                    const rc_mode *mo = rc_modal_mode(md, kind, i);
                    if (!mo || !rc_modal_flags_str(mo->flags, fb, sizeof fb))
                        abort();
                }
    }
    rc_modal_free(md);
    free(p);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    if (!text)
        return 0;
    rc_error err;
    rc_error_clear(&err);
    rc_conf *conf = rc_conf_read_string(text, "fuzz.ini", &err);
    if (conf && !rc_conf_find(conf, "system", NULL)) {
        rc_model_options opt = {.incdir = NULL, .linear = 0};
        char *log = NULL;
        rc_model *m = rc_model_load(conf, &opt, &log, &err);
        free(log);
        if (m) {
            rc_conf_check_unused(conf, &err);
            modes(m);
        }
        rc_model_free(m);
    }
    rc_conf_free(conf);
    free(text);
    return 0;
}
