/* cli — hints printed with errors: the nearest run key or parameter for a misspelt --set or
 * [run] key, and what to try when a branch ends at an MX point. */
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "cli.h"

const char *rc_cli_key_hint(const rc_system *sys, const char *key, char *buf, size_t len)
{
    if (len)
        buf[0] = '\0';
    if (rc_cont_is_key(key) || !strcasecmp(key, "model") ||
        (sys && rc_system_find_par(sys, key) >= 0))
        return buf; /* a known name: the error is about its value */
    rc_conf_near n;
    rc_conf_near_init(&n, key);
    for (const char *const *k = rc_cont_keys(); *k; k++)
        rc_conf_near_offer(&n, *k);
    rc_conf_near_offer(&n, "model");
    for (int i = 0; sys && i < rc_system_npar(sys); i++)
        rc_conf_near_offer(&n, rc_system_par_name(sys, i));
    for (const char *const *k = rc_cli_fit_keys(); k && *k; k++) {
        const char *dot = strchr(*k, '.');
        if (dot && !strncmp(*k, "fit.", 4))
            rc_conf_near_offer(&n, dot + 1);
    }
    if (n.best)
        snprintf(buf, len, " (did you mean '%s'?)", n.best);
    return buf;
}

const char *rc_cli_column_hint(const rc_system *sys, const char *key, const char *value,
                               const char *msg, char *buf, size_t len)
{
    if (len)
        buf[0] = '\0';
    if (!sys || !value || !msg || !strstr(msg, "unknown column") ||
        (strcasecmp(key, "UZR") && strcasecmp(key, "STOP")))
        return buf;
    /* the entry the engine refused: the first NAME=VALUE whose name is no column */
    const char *p = value;
    while (*p) {
        size_t n = strcspn(p, ",");
        const char *sep = memchr(p, '=', n);
        if (!sep)
            sep = memchr(p, ':', n);
        if (sep) {
            const char *a = p, *b = sep;
            while (a < b && (*a == ' ' || *a == '\t'))
                a++;
            while (b > a && (b[-1] == ' ' || b[-1] == '\t'))
                b--;
            char name[128], cand[128], best[128] = "";
            snprintf(name, sizeof name, "%.*s", (int)(b - a), a);
            rc_conf_near near;
            rc_conf_near_init(&near, name);
            int known = 0;
            for (int k = 0; !known && !rc_cont_column_name(sys, k, cand, sizeof cand); k++) {
                known = !strcasecmp(cand, name);
                const char *was = near.best;
                rc_conf_near_offer(&near, cand);
                if (near.best != was) { /* cand is overwritten by the next name */
                    snprintf(best, sizeof best, "%s", cand);
                    near.best = best;
                }
            }
            if (!known) {
                if (near.best)
                    snprintf(buf, len, "; did you mean '%s'?", near.best);
                return buf;
            }
        }
        p += n + (p[n] == ',');
    }
    return buf;
}

/* What to try for an MX reason, by the words the engine uses in it (src/cont, src/coll): the
 * first rule whose word the reason contains applies. */
typedef struct mx_rule {
    const char *word, *hint;
} mx_rule;

static const mx_rule mx_rules[] = {
    {"finite",
     "a value became non-finite (NaN or Inf): check the model near the last point (force "
     "laws, parameter values and units, a division by a quantity that reaches zero); the "
     "d-file shows the last steps; if the model is sound, lower DSMAX"},
    {"singular",
     "a singular Jacobian: the branch may cross a branch point (detect = BP locates it), or "
     "the model has a free motion (a body without stiffness to ground in one of its dofs); "
     "check the constraints, or lower DSMAX"},
    {"period became",
     "the period left its range: continue in a parameter other than the period, or start "
     "nearer the orbit"},
    {"tangent turned",
     "the branch turns sharply: lower DSMAX, or rescale THL/THU so that the parameter and the "
     "solution weigh alike"},
    {"DSMIN",
     "the corrector failed even at the smallest step: lower DSMAX (smaller steps near the "
     "trouble), raise NTST (a finer mesh for a sharp orbit) or set MESH_TOL > 0 (NTST follows "
     "the error estimate), raise ITNW when the corrector ran out of iterations, give "
     "non-smooth force laws a smoothing width; --verbose shows the iterations"},
    {"converge",
     "the corrector did not converge: lower DS and DSMAX, raise ITNW, or raise NTST"},
};

const char *rc_cli_mx_hint(const char *reason)
{
    for (size_t i = 0; i < sizeof mx_rules / sizeof mx_rules[0]; i++)
        if (reason && strstr(reason, mx_rules[i].word))
            return mx_rules[i].hint;
    return "see doc/manual.md, section Troubleshooting, for the usual causes";
}
