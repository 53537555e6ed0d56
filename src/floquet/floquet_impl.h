/* floquet — the private state of a multiplier computation (floquet.c; tests). */
#ifndef RC_FLOQUET_IMPL_H
#define RC_FLOQUET_IMPL_H

#include "../base/base.h"
#include "../la/la.h"
#include "floquet.h"

struct rc_floquet {
    rc_error err;
    int n, ntst, p; /* p: the groups of the last computation */
    rc_la_periodic *per;
    double *prod, *tmp, *tmp2, *work, *lu, *cwork; /* tmp2: the inverse of a group's product */
    int *ipiv;
    int fallback;
    int fused; /* 1: the grouping by floquet.c's fused loops with n a literal (set by
                * rc_floquet_create for n <= RC_FLOQUET_FUSED_MAX; the same groups bit for bit
                * as by the calls of the library's routines, 0) */
};

#endif
