/* model/vehicle — force laws (doc/models.md, "Force laws"; the formulas are a contract). Each law
 * is a const descriptor with one allocation-free evaluation function. */
#include <math.h>
#include <stddef.h>

#include "vehicle.h"
#include "vehicle_laws_impl.h"

double rc_softplus(double y)
{
    /* log(1 + e^y) = max(y, 0) + log(1 + e^-|y|): no overflow for large |y| */
    return fmax(y, 0.0) + log1p(exp(-fabs(y)));
}

double rc_sigmoid(double y)
{
    if (y >= 0)
        return 1.0 / (1.0 + exp(-y));
    double e = exp(y);
    return e / (1.0 + e);
}

void rc_tanh_sech2(double y, double *th, double *sech2)
{
    tanh_sech2(y, th, sech2);
}

const rc_law_type rc_law_spring = {"spring", RC_LAW_OF_S, 2, spring_eval};
const rc_law_type rc_law_poly = {"poly", RC_LAW_OF_S, 3, poly_eval};
const rc_law_type rc_law_table = {"table", RC_LAW_OF_S, 0, table_eval};
const rc_law_type rc_law_stop_bump = {"stop bump", RC_LAW_OF_S, 3, stop_bump_eval};
const rc_law_type rc_law_stop_rebound = {"stop rebound", RC_LAW_OF_S, 3, stop_rebound_eval};
const rc_law_type rc_law_damper = {"damper", RC_LAW_OF_V, 1, damper_eval};
const rc_law_type rc_law_asymmetric = {"asymmetric damper", RC_LAW_OF_V, 3, asym_eval};
const rc_law_type rc_law_digressive = {"digressive damper", RC_LAW_OF_V, 4, digressive_eval};
const rc_law_type rc_law_asym_digressive = {"asymmetric digressive damper", RC_LAW_OF_V, 6,
                                            asym_digressive_eval};
const rc_law_type rc_law_damper_table = {"damper table", RC_LAW_OF_V, 0, damper_table_eval};

static const rc_law_type *const all_laws[] = {&rc_law_spring,
                                              &rc_law_poly,
                                              &rc_law_table,
                                              &rc_law_stop_bump,
                                              &rc_law_stop_rebound,
                                              &rc_law_damper,
                                              &rc_law_asymmetric,
                                              &rc_law_digressive,
                                              &rc_law_asym_digressive,
                                              &rc_law_damper_table,
                                              NULL};

int rc_veh_law_id(const rc_law_type *law)
{
    /* all_laws lists the laws in the order of the LAW_* numbers */
    for (int k = 0; all_laws[k]; k++)
        if (all_laws[k] == law)
            return k;
    return -1;
}

const rc_law_type *const *rc_law_all(void)
{
    return all_laws;
}
