/* cont — a branch that returns to a special point it has already located.
 *
 * Through a regular point of the continued system passes one solution curve, so a branch
 * that comes back to a point it computed before goes on along a path it has already
 * followed: round a closed curve (an isola, a closed locus) or back along itself. Every
 * closed curve has at least two turning points in the continued parameter, which the
 * continuation locates as LP points, so a repeat is seen at located special points: when a
 * located point has the type of one located before on the branch and all its b-file columns
 * (the parameters, the L2 norm, the period and every monitor column) agree with that one's
 * within RETRACE_TOL (1 + |value|), mixed absolute and relative as the corrector's tolerance
 * (a column that vanishes at the point, u at a fold of x^2 + p^2 = 1, is rounding there),
 * the branch ends there (rc_cont_retrace_seen). The location places a
 * zero within EPSS |DS| of arclength (default 1e-7 of a step), so a point located twice
 * agrees far inside that tolerance; two distinct points agreeing in every column to 1e-6 are
 * hardly told apart by the b-file either. The record holds the last RETRACE_MAX located points. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cont_impl.h"

enum { RETRACE_MAX = 64 };
static const double RETRACE_TOL = 1e-6;

/* The signature's length: the parameters, L2, the period and the monitors. */
static int sig_len(const rc_cont *c)
{
    return c->npar + 2 + rc_monitor_count(c->mon);
}

int rc_cont_retrace_alloc(rc_cont *c)
{
    rc_cont_retrace_free(c);
    c->rtsig = rc_calloc((size_t)(RETRACE_MAX + 1) * (size_t)sig_len(c), sizeof(double));
    c->rtid = rc_calloc((size_t)RETRACE_MAX * 3, sizeof(int));
    return c->rtsig && c->rtid ? 0 : -1;
}

void rc_cont_retrace_free(rc_cont *c)
{
    free(c->rtsig);
    free(c->rtid);
    c->rtsig = NULL;
    c->rtid = NULL;
    c->nrt = 0;
}

/* The signature of the point whose solution and monitors are in c->sol, c->monv, c->l2 into
 * sig (sig_len entries). */
static void signature(const rc_cont *c, double *sig)
{
    int np = c->npar, nm = rc_monitor_count(c->mon);
    memcpy(sig, c->sol->par, sizeof(double) * (size_t)np);
    sig[np] = c->l2;
    sig[np + 1] = c->sol->period;
    memcpy(sig + np + 2, c->monv, sizeof(double) * (size_t)nm);
}

static int same_columns(const double *a, const double *b, int m)
{
    for (int i = 0; i < m; i++)
        if (!(fabs(a[i] - b[i]) <= RETRACE_TOL * (1 + fabs(a[i]))))
            return 0;
    return 1;
}

/* Is the located point S of type `type`, about to be reported, one located before on this
 * branch? Evaluates S's solution and monitors for its report (c->mon_ready), compares them
 * with the record, and records S. 1 when it repeats one (note: which, and that the branch
 * ends), else 0 (also when S cannot be evaluated: its report meets the failure). Points of
 * type UZ, EP and MX and unlocated ones ("LP?") are not compared. */
int rc_cont_retrace_seen(rc_cont *c, const rc_state *S, int type, char *note, size_t len)
{
    if (!c->rtsig || type == RC_PT_UZ || type == RC_PT_EP || type == RC_PT_MX ||
        rc_point_type_unlocated(type))
        return 0;
    if (rc_coll_to_sol(c->coll, S->X, c->sol) ||
        rc_monitor_eval_sol(c->mon, c->sol, c->monv, &c->l2))
        return 0;
    c->mon_ready = S->X;
    int m = sig_len(c), n = c->nrt < RETRACE_MAX ? c->nrt : RETRACE_MAX;
    double *cur = c->rtsig + (size_t)RETRACE_MAX * (size_t)m; /* the scratch row */
    signature(c, cur);
    for (int i = 0; i < n; i++) {
        const int *id = c->rtid + 3 * i;
        if (id[0] == type && same_columns(c->rtsig + (size_t)i * (size_t)m, cur, m)) {
            snprintf(note, len,
                     "the branch returns to point %d (label %d), located before: it is closed "
                     "or retraces itself, and ends here",
                     id[1], id[2]);
            return 1;
        }
    }
    int slot = c->nrt % RETRACE_MAX;
    memcpy(c->rtsig + (size_t)slot * (size_t)m, cur, sizeof(double) * (size_t)m);
    /* the numbers its report will give it (rc_cont_report) */
    c->rtid[3 * slot] = type;
    c->rtid[3 * slot + 1] = c->pt + 1;
    c->rtid[3 * slot + 2] = c->label + 1;
    c->nrt++;
    return 0;
}
