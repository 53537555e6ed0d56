/* cont — UZR and STOP on any b-file column (parameters, PERIOD, L2, MU, the output monitors and
 * the system's user columns), and stops at the n-th special point of a type (STOP = LP2).
 *
 * A value of a column is located like a parameter value: its test function column(point) -
 * value changes sign within a step, and locate_in (step.c) finds the root with the same
 * regula falsi, to the same tolerance. Only the continued parameter is then landed on exactly
 * (land_on_value); every other column is exact to the location tolerance. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cont_impl.h"

/* the columns after the parameters, in RC_COL_PERIOD.. order */
static const char *const fixed_names[] = {"PERIOD", "L2", "MU"};
enum { NFIXED_COLS = 3 };
/* b-file columns that are no values along a branch */
static const char *const not_values[] = {"BR", "PT", "TY", "LAB", "STAB", NULL};
/* the point types a STOP may count */
static const int countable[] = {RC_PT_LP, RC_PT_BP, RC_PT_HB, RC_PT_PD, RC_PT_TR, RC_PT_UZ,
                                RC_PT_CP, RC_PT_BT, RC_PT_GH, RC_PT_ZH, RC_PT_HH, -1};

int rc_cont_column_name(const rc_system *sys, int k, char *buf, size_t len)
{
    if (!sys || k < 0 || !buf || !len)
        return -1;
    int npar = rc_system_npar(sys);
    if (k < npar) {
        snprintf(buf, len, "%s", rc_system_par_name(sys, k));
        return 0;
    }
    k -= npar;
    if (k < NFIXED_COLS) {
        snprintf(buf, len, "%s", fixed_names[k]);
        return 0;
    }
    k -= NFIXED_COLS;
    rc_monitor *m = rc_monitor_create(sys);
    const char *name = m ? rc_monitor_name(m, k) : NULL;
    if (name)
        snprintf(buf, len, "%s", name);
    rc_monitor_free(m);
    return name ? 0 : -1;
}

int rc_columns_lookup(const char *key, const rc_system *sys, const char *name, rc_colval *cv,
                      rc_error *err)
{
    if (strlen(name) >= sizeof cv->name)
        return RC_ERR(err, RC_ERR_CONFIG, "%s: column name '%.40s...' too long", key, name);
    int ip = rc_system_find_par(sys, name);
    cv->col = RC_COL_PAR;
    cv->index = ip;
    snprintf(cv->name, sizeof cv->name, "%s", name);
    if (ip >= 0)
        return RC_OK;
    for (int i = 0; i < NFIXED_COLS; i++)
        if (!rc_strcasecmp(name, fixed_names[i])) {
            cv->col = RC_COL_PERIOD + i;
            return RC_OK;
        }
    for (int i = 0; not_values[i]; i++)
        if (!rc_strcasecmp(name, not_values[i]))
            return RC_ERR(err, RC_ERR_CONFIG,
                          "%s: column '%s' is no value along the branch (a number or a "
                          "stability flag)",
                          key, name);
    rc_monitor *m = rc_monitor_create(sys);
    if (!m)
        return RC_ERR(err, RC_ERR_NOMEM, "out of memory");
    int found = 0;
    for (int k = 0; k < rc_monitor_count(m) && !found; k++)
        found = !rc_strcasecmp(rc_monitor_name(m, k), name);
    rc_monitor_free(m);
    if (!found)
        return RC_ERR(err, RC_ERR_CONFIG, "%s: unknown column '%s'", key, name);
    cv->col = RC_COL_MON;
    cv->index = -1; /* resolved at the start, against the branch's monitors */
    return RC_OK;
}

int rc_columns_parse_typestop(const char *key, const char *tok, rc_typestop *ts, rc_error *err)
{
    size_t nl = 0;
    while (isalpha((unsigned char)tok[nl]))
        nl++;
    char code[8];
    int type = -1;
    if (nl > 0 && nl < sizeof code) {
        memcpy(code, tok, nl);
        code[nl] = '\0';
        for (int i = 0; countable[i] >= 0; i++)
            if (!rc_strcasecmp(code, rc_point_type_str(countable[i])))
                type = countable[i];
    }
    char *end = NULL;
    long n = type >= 0 && isdigit((unsigned char)tok[nl]) ? strtol(tok + nl, &end, 10) : 0;
    if (type < 0 || !end || *end || n < 1 || n > 1000000)
        return RC_ERR(err, RC_ERR_CONFIG,
                      "%s: '%s' is neither a number, NAME=VALUE, nor a point type with a count "
                      "(LP2: the second LP; types LP, BP, HB, PD, TR, UZ, CP, BT, GH, ZH, HH)",
                      key, tok);
    ts->type = type;
    ts->n = (int)n;
    return RC_OK;
}

/* Index of the monitor called `name` in c's monitors, or -1. */
static int find_monitor(const rc_cont *c, const char *name)
{
    for (int k = 0; k < rc_monitor_count(c->mon); k++)
        if (!rc_strcasecmp(rc_monitor_name(c->mon, k), name))
            return k;
    return -1;
}

static int resolve_list(rc_cont *c, const char *key, rc_colval *v, int count)
{
    for (int i = 0; i < count; i++) {
        if (v[i].col == RC_COL_PAR && v[i].index == -1)
            v[i].index = c->icp;
        if (v[i].col == RC_COL_PERIOD && c->kind == RC_PROBLEM_EQUILIBRIUM)
            return RC_ERR(&c->err, RC_ERR_CONFIG, "%s: an equilibrium branch has no PERIOD",
                          key);
        if (v[i].col == RC_COL_MON && (v[i].index = find_monitor(c, v[i].name)) < 0)
            return RC_ERR(&c->err, RC_ERR_CONFIG,
                          "%s: column '%s' is not computed on this branch", 
                          key, v[i].name);
    }
    return RC_OK;
}

/* A user column's name must be its column's alone: the b-file and UZR/STOP find columns by
 * name. */
static int check_user_names(rc_cont *c)
{
    int nm = rc_monitor_count(c->mon), nuser = rc_system_ncolumns(c->sys);
    for (int k = nm - nuser; k < nm; k++) {
        const char *name = rc_monitor_name(c->mon, k), *clash = NULL;
        if (rc_system_find_par(c->sys, name) >= 0)
            clash = "a parameter";
        for (int i = 0; i < NFIXED_COLS && !clash; i++)
            if (!rc_strcasecmp(name, fixed_names[i]))
                clash = "a column of every branch";
        for (int j = 0; j < nm && !clash; j++)
            if (j != k && !rc_strcasecmp(name, rc_monitor_name(c->mon, j)))
                clash = "an output monitor";
        if (clash)
            return RC_ERR(&c->err, RC_ERR_CONFIG, "the user column '%s' has the name of %s",
                          name, clash);
    }
    return RC_OK;
}

int rc_columns_resolve(rc_cont *c)
{
    int st = check_user_names(c);
    if (!st)
        st = resolve_list(c, "UZR", c->o.uzr, c->o.nuzr);
    if (!st)
        st = resolve_list(c, "STOP", c->o.stop, c->o.nstop);
    return st;
}

/* Does any value of the lists need the solution (PERIOD) or the monitors (L2 and monitors)? */
static void needs(const rc_cont *c, int *sol, int *mon)
{
    *sol = *mon = 0;
    for (int i = 0; i < c->o.nuzr + c->o.nstop; i++) {
        const rc_colval *v = i < c->o.nuzr ? &c->o.uzr[i] : &c->o.stop[i - c->o.nuzr];
        *sol |= v->col == RC_COL_PERIOD || v->col == RC_COL_L2 || v->col == RC_COL_MON;
        *mon |= v->col == RC_COL_L2 || v->col == RC_COL_MON;
    }
}

int rc_columns_eval(rc_cont *c, rc_state *S)
{
    int need_sol, need_mon;
    needs(c, &need_sol, &need_mon);
    double *p = c->pbuf, l2 = 0;
    rc_coll_pars(c->coll, S->X, p);
    if (need_sol && rc_coll_to_sol(c->coll, S->X, c->colsol))
        return rc_error_copy(&c->err, (const rc_error *)c->coll);
    if (need_mon) {
        int st = rc_monitor_eval_sol(c->mon, c->colsol, c->colmon, &l2);
        if (st) {
            rc_error_copy(&c->err, (const rc_error *)c->mon);
            rc_error_prefix(&c->err, "monitors: ");
            return st < 0 ? st : 1;
        }
    }
    for (int i = 0; i < c->o.nuzr + c->o.nstop; i++) {
        const rc_colval *v = i < c->o.nuzr ? &c->o.uzr[i] : &c->o.stop[i - c->o.nuzr];
        double x = 0;
        switch (v->col) {
        case RC_COL_PAR:
            x = p[v->index];
            break;
        case RC_COL_PERIOD:
            x = c->colsol->period;
            break;
        case RC_COL_L2:
            x = l2;
            break;
        case RC_COL_MU:
            x = S->mu;
            break;
        default:
            x = c->colmon[v->index];
        }
        S->tf[TF_NFIXED + i] = x - v->value;
    }
    return 0;
}

int rc_columns_type_stop(rc_cont *c, int type, char *why, size_t len)
{
    if (type < 0 || type >= RC_PT_COUNT)
        return 0; /* unlocated points are not counted */
    int n = ++c->ntype[type];
    for (int i = 0; i < c->o.ntstop; i++)
        if (c->o.tstop[i].type == type && c->o.tstop[i].n == n) {
            snprintf(why, len, "STOP = %s%d: the branch ends at its %s number %d",
                     rc_point_type_str(type), n, rc_point_type_str(type), n);
            return 1;
        }
    return 0;
}

/* A base's user column on a locus: the base's part of the locus's solution sol (rows of the
 * first n states, the base's parameters) into the head's view, then the base's function. The
 * view is made again only when the mesh's size changes. */
static int locus_column(const rc_sol *sol, double *value, void *ctx)
{
    rc_locus_col *lc = ctx;
    rc_locus_head *h = lc->head;
    int n = rc_system_dim(h->base), npar = rc_system_npar(h->base);
    rc_sol *v = h->view;
    if (!v || v->kind != sol->kind || v->ntst != sol->ntst || v->ncol != sol->ncol) {
        rc_sol_free(v);
        v = h->view = rc_sol_create(sol->kind, n, npar, sol->ntst, sol->ncol);
        if (!v) {
            RC_ERR(&h->err, RC_ERR_NOMEM, "out of memory");
            return -1;
        }
    }
    v->mult = sol->mult;
    v->period = sol->period;
    memcpy(v->mesh, sol->mesh, sizeof(double) * (size_t)(sol->ntst + 1));
    memcpy(v->par, sol->par, sizeof(double) * (size_t)npar);
    for (int r = 0; r < rc_sol_rows(sol); r++)
        memcpy(v->u + (size_t)r * n, sol->u + (size_t)r * sol->n, sizeof(double) * (size_t)n);
    return rc_system_eval_column(h->base, lc->index, v, value, &h->err);
}

int rc_locus_inherit_columns(rc_system *s, rc_locus_head *h)
{
    int nc = rc_system_ncolumns(h->base);
    if (nc == 0)
        return 0;
    if (!(h->cols = calloc((size_t)nc, sizeof *h->cols)))
        return -1;
    for (int i = 0; i < nc; i++) {
        h->cols[i].head = h;
        h->cols[i].index = i;
        if (rc_system_add_column_ctx(s, rc_system_column_name(h->base, i),
                                     rc_system_column_unit(h->base, i), locus_column,
                                     &h->cols[i]))
            return -1;
    }
    return 0;
}

void rc_locus_head_release(rc_locus_head *h)
{
    free(h->outs);
    free(h->cols);
    rc_sol_free(h->view);
    h->outs = NULL;
    h->cols = NULL;
    h->view = NULL;
}
