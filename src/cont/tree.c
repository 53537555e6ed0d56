/* cont — automatic branch switching (run key branches = all, AUTO's MXBF): the tree of the
 * branches that meet at the BP and PD points of a run. The caller runs each branch as any other
 * continuation; the tree sees its points through a callback placed in front of the caller's,
 * keeps the located BP and PD points (solution and direction) with their generation, and hands
 * out, one after another, continuations that switch there: two per BP (DS > 0 and DS < 0, the
 * two halves of the new branch), one per PD (the two directions of a period doubling give the
 * same orbits, shifted by the old period). A point met again from another branch (the same
 * parameters, period and range of every state) is followed once. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cont_impl.h"

/* A switching point waiting for its branches. */
typedef struct tree_node {
    rc_sol *sol, *tan; /* owned copies of the point and of its branch's direction */
    int type;          /* RC_PT_BP or RC_PT_PD */
    int depth;         /* generation of the branches that start here (1: from the root) */
    int parent_br;     /* branch number of the branch it lies on */
    double par;        /* the continued parameter there */
    int todo;      /* branches still to hand out from it: 2 (BP) or 1 (PD), then 0 */
    double *range; /* max and min of every state over the orbit (2 n values) */
} tree_node;

struct rc_cont_tree {
    rc_error err;
    rc_cont *root;        /* borrowed */
    const rc_system *sys; /* the root's system as given (not a locus system) */
    rc_cont_opts o;       /* the root's run keys as set */
    rc_point_fn user_cb;  /* the caller's callback and context, called first */
    void *user_ctx;
    rc_cont *cur;          /* the branch handed out last (owned; NULL: the root) */
    int cur_depth;         /* its generation (0: the root) */
    tree_node *nodes;      /* every switching point kept so far, in the order found */
    int nnodes, cap, next; /* next: the first node with branches still to hand out */
    int last_br;           /* the largest branch number used */
    int last_label;        /* the largest label given so far (the next branch's go on) */
    int from;              /* node of the branch handed out last (-1: the root) */
};

const char *rc_cont_tree_errmsg(const rc_cont_tree *t)
{
    return t ? t->err.msg : "no tree";
}
int rc_cont_tree_status(const rc_cont_tree *t)
{
    return t ? t->err.status : RC_ERR_ARG;
}

/* Records "out of memory" on t; 1 (the callback's "stop"). */
static int tree_nomem(rc_cont_tree *t)
{
    RC_ERR(&t->err, RC_ERR_NOMEM, "out of memory");
    return 1;
}

/* The largest and smallest value of every state of s over its orbit (the state itself for an
 * equilibrium) into r (2 n values: max then min per state). Phase-free, so that a point
 * reached from two branches compares equal, and a mirror image (x -> -x) does not. */
static void state_range(const rc_sol *s, double *r)
{
    int n = s->n;
    for (int i = 0; i < n; i++) {
        r[2 * i] = -HUGE_VAL;
        r[2 * i + 1] = HUGE_VAL;
    }
    int rows = rc_sol_rows(s);
    for (int k = 0; k < rows; k++)
        for (int i = 0; i < n; i++) {
            double v = s->u[(size_t)k * n + i];
            r[2 * i] = fmax(r[2 * i], v);
            r[2 * i + 1] = fmin(r[2 * i + 1], v);
        }
}

/* 1 when node a and the point (s, range r) are the same point: every parameter, the period
 * and the range of every state agree to 1e-5 relative (far above the location tolerance of a
 * point met from two branches, far below the distance of distinct BPs in practice). */
static int same_point(const tree_node *a, const rc_sol *s, const double *r)
{
    const double tol = 1e-5;
    const rc_sol *b = a->sol;
    if (b->kind != s->kind || b->n != s->n ||
        fabs(b->period - s->period) > tol * (1 + fabs(s->period)))
        return 0;
    for (int k = 0; k < s->npar; k++)
        if (fabs(b->par[k] - s->par[k]) > tol * (1 + fabs(s->par[k])))
            return 0;
    double scale = 0;
    for (int i = 0; i < 2 * s->n; i++)
        scale = fmax(scale, fabs(r[i]));
    for (int i = 0; i < 2 * s->n; i++)
        if (fabs(a->range[i] - r[i]) > tol * (1 + scale))
            return 0;
    return 1;
}

/* Keeps the point p (a located BP, or a PD of orbits) of a branch of generation `depth - 1`.
 * 0, or 1 out of memory. */
static int keep_point(rc_cont_tree *t, const rc_point *p, int depth)
{
    double *r = malloc(sizeof(double) * 2 * (size_t)p->sol->n);
    if (!r)
        return tree_nomem(t);
    state_range(p->sol, r);
    for (int i = 0; i < t->nnodes; i++)
        if (same_point(&t->nodes[i], p->sol, r)) {
            free(r);
            return 0;
        }
    if (t->nnodes == t->cap) {
        int cap = t->cap ? 2 * t->cap : 16;
        tree_node *nn = realloc(t->nodes, sizeof *nn * (size_t)cap);
        if (!nn) {
            free(r);
            return tree_nomem(t);
        }
        t->nodes = nn;
        t->cap = cap;
    }
    tree_node *nd = &t->nodes[t->nnodes];
    memset(nd, 0, sizeof *nd);
    nd->range = r;
    nd->sol = rc_sol_copy(p->sol);
    nd->tan = p->tangent ? rc_sol_copy(p->tangent) : NULL;
    if (!nd->sol || (p->tangent && !nd->tan)) {
        rc_sol_free(nd->sol);
        rc_sol_free(nd->tan);
        free(r);
        return tree_nomem(t);
    }
    nd->type = p->type;
    nd->depth = depth;
    nd->parent_br = p->br;
    nd->par = p->icp >= 0 ? p->par[p->icp] : NAN;
    nd->todo = p->type == RC_PT_BP ? 2 : 1;
    t->nnodes++;
    return 0;
}

/* The callback in front of the caller's: the caller sees the point first, then the tree keeps
 * it when it is a switching point of a generation below the depth limit. */
static int tree_cb(const rc_point *p, void *ctx)
{
    rc_cont_tree *t = ctx;
    int st = t->user_cb ? t->user_cb(p, t->user_ctx) : 0;
    if (p->br > t->last_br)
        t->last_br = p->br;
    if (p->label > t->last_label)
        t->last_label = p->label;
    int switching =
        p->type == RC_PT_BP || (p->type == RC_PT_PD && p->kind != RC_PROBLEM_EQUILIBRIUM);
    if (switching && t->o.branches_all && t->cur_depth < t->o.branch_depth && p->pt > 1 &&
        keep_point(t, p, t->cur_depth + 1))
        return 1;
    return st;
}

rc_cont_tree *rc_cont_tree_create(rc_cont *root)
{
    if (!root || root->started)
        return NULL;
    rc_cont_tree *t = rc_calloc(1, sizeof *t);
    if (!t)
        return NULL;
    t->root = root;
    t->sys = root->sys;
    t->o = root->o;
    t->user_cb = root->cb;
    t->user_ctx = root->cb_ctx;
    t->last_br = root->o.branch;
    t->from = -1;
    root->cb = tree_cb;
    root->cb_ctx = t;
    /* a locus has no branches to switch to: refused before anything runs */
    if (root->o.foldname[0] && root->o.branches_all) {
        RC_ERR(&t->err, RC_ERR_CONFIG,
               "branches = all follows the BP and PD points of a branch; a locus (free = %s) "
               "has none: leave one of the two keys out",
               root->o.foldname);
        t->o.branches_all = 0;
    }
    return t;
}

/* A continuation of t's system with the root's run keys that switches at node nd in the
 * direction `sign` (DS's sign), as branch number br. NULL with the reason in t->err. */
static rc_cont *branch_at(rc_cont_tree *t, const tree_node *nd, int sign, int br)
{
    rc_cont *c = rc_cont_create(t->sys);
    if (!c) {
        RC_ERR(&t->err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    c->o = t->o;
    c->o.ds = sign * fabs(t->o.ds);
    c->o.branch = br;
    c->o.sw = 0; /* switch = auto: BP or PD by the point's type */
    if (rc_cont_set_restart(c, nd->sol, nd->type) || rc_cont_set_restart_direction(c, nd->tan)) {
        rc_error_copy(&t->err, &c->err);
        rc_cont_free(c);
        return NULL;
    }
    c->cb = tree_cb;
    c->cb_ctx = t;
    c->label = t->last_label; /* labels go on across the tree: one set of files holds it */
    return c;
}

rc_cont *rc_cont_tree_next(rc_cont_tree *t)
{
    if (!t)
        return NULL;
    rc_cont_free(t->cur);
    t->cur = NULL;
    rc_error_clear(&t->err);
    while (t->next < t->nnodes && t->nodes[t->next].todo == 0)
        t->next++;
    if (t->next >= t->nnodes)
        return NULL;
    tree_node *nd = &t->nodes[t->next];
    int sign = nd->todo == 2 || nd->type == RC_PT_PD ? 1 : -1;
    nd->todo--;
    t->from = t->next;
    t->cur_depth = nd->depth;
    t->cur = branch_at(t, nd, sign, ++t->last_br);
    return t->cur;
}

int rc_cont_tree_origin(const rc_cont_tree *t, int *br, int *parent_br, int *type, double *par)
{
    if (!t || t->from < 0)
        return -1;
    const tree_node *nd = &t->nodes[t->from];
    if (br)
        *br = t->last_br;
    if (parent_br)
        *parent_br = nd->parent_br;
    if (type)
        *type = nd->type;
    if (par)
        *par = nd->par;
    return nd->depth;
}

int rc_cont_tree_switching_points(const rc_cont_tree *t)
{
    return t ? t->nnodes : 0;
}

void rc_cont_tree_free(rc_cont_tree *t)
{
    if (!t)
        return;
    rc_cont_free(t->cur);
    for (int i = 0; i < t->nnodes; i++) {
        rc_sol_free(t->nodes[i].sol);
        rc_sol_free(t->nodes[i].tan);
        free(t->nodes[i].range);
    }
    free(t->nodes);
    /* the root keeps working after the tree: give it its callback back */
    if (t->root && t->root->cb == tree_cb && t->root->cb_ctx == t) {
        t->root->cb = t->user_cb;
        t->root->cb_ctx = t->user_ctx;
    }
    free(t);
}
