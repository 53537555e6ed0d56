/* model/vehicle — assembly: kinematic vectors, the right-hand side with its analytic Jacobian,
 * inputs, outputs, static equilibrium, linearization and the rc_system handed to the engine.
 *
 * Everything that depends on parameters only (inverse mass blocks, kinematic vectors, resolved
 * law coefficients, input phases and, for the linear model, the static equilibrium and the
 * Taylor coefficients) is prepared once per parameter vector and cached in the workspace; an
 * evaluation at the same parameters then costs one pass over the elements and allocates
 * nothing. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../base/sincos_impl.h"
#include "../la/la.h"
#include "iso2631.h"
#include "vehicle_impl.h"
#include "vehicle_laws_impl.h"

RC_ERROR_ACCESSORS(vehicle)

RC_ERROR_ACCESSORS(vehicle_work)

static const double kPi = 3.14159265358979323846;

enum { MODE_LINEAR = 1, MODE_INPUTS = 2 };
/* w->gmark: the group's deflection and rate are needed; its forces on the bodies too */
enum { GRP_KIN = 1, GRP_FULL = 2 };

const char *rc_dof_name(int dof)
{
    static const char *const names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    return dof >= 0 && dof < 6 ? names[dof] : "?";
}

/* ---------------------------------------------------------------------------------------------
 * workspace
 * ------------------------------------------------------------------------------------------- */
static int gvec_alloc(gvec *g, int cap)
{
    g->nz = 0;
    g->i = rc_calloc((size_t)cap, sizeof(int));
    g->g = rc_calloc((size_t)cap, sizeof(double));
    g->h = rc_calloc((size_t)cap, sizeof(double));
    return g->i && g->g && g->h ? 0 : -1;
}

static void gvec_free(gvec *g)
{
    free(g->i);
    free(g->g);
    free(g->h);
}

void rc_vehicle_work_free(rc_vehicle_work *w)
{
    if (!w)
        return;
    if (w->el)
        for (int i = 0; i < w->v->ne; i++)
            free(w->el[i].c);
    if (w->in)
        for (int i = 0; i < w->v->ni; i++) {
            free(w->in[i].hva);
            free(w->in[i].hvp);
        }
    for (int i = 0; w->el && i < w->v->ne; i++)
        gvec_free(&w->el[i].gv);
    for (int i = 0; w->in && i < w->v->ni; i++)
        gvec_free(&w->in[i].gv);
    for (int i = 0; w->out && i < w->v->no; i++)
        gvec_free(&w->out[i].gv);
    free(w->el);
    free(w->in);
    free(w->out);
    free(w->pc);
    free(w->pe);
    free(w->u);
    free(w->f);
    free(w->J);
    free(w->du);
    free(w->Jt);
    free(w->ipiv);
    free(w->q0);
    free(w->ftmp);
    free(w->Fe);
    free(w->dom);
    free(w->dA);
    free(w->dV);
    free(w->gdph);
    free(w->Minv);
    free(w->gstart);
    free(w->gmem);
    free(w->glead);
    free(w->grp);
    free(w->mem);
    free(w->egrp);
    free(w->emem);
    free(w->oacc);
    free(w->gmark);
    free(w->gall);
    free(w->gs);
    free(w->gsd);
    free(w);
}

rc_vehicle_work *rc_vehicle_work_create(const rc_vehicle *v)
{
    if (!v)
        return NULL;
    rc_vehicle_work *w = rc_calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->v = v;
    size_t n = (size_t)v->n;
    w->pc = rc_calloc((size_t)v->npar + 1, sizeof(double));
    w->pe = rc_calloc((size_t)v->npar + 1, sizeof(double));
    w->u = rc_calloc(n, sizeof(double));
    w->f = rc_calloc(n, sizeof(double));
    w->J = rc_calloc(n * n, sizeof(double));
    w->du = rc_calloc(n, sizeof(double));
    w->Jt = rc_calloc(n * n, sizeof(double));
    w->ipiv = rc_calloc(n, sizeof(int));
    w->q0 = rc_calloc(n, sizeof(double));
    w->ftmp = rc_calloc(n, sizeof(double));
    w->Fe = rc_calloc((size_t)v->ne + 1, sizeof(double));
    w->dom = rc_calloc((size_t)v->ni + 1, sizeof(double));
    w->dA = rc_calloc((size_t)v->ni + 1, sizeof(double));
    w->dV = rc_calloc((size_t)v->ni + 1, sizeof(double));
    w->gdph = rc_calloc((size_t)v->ne + 1, sizeof(double));
    w->rates_ip = -1;
    w->Minv = rc_calloc((size_t)v->nb * 36, sizeof(double));
    w->el = rc_calloc((size_t)v->ne + 1, sizeof *w->el);
    w->in = rc_calloc((size_t)v->ni + 1, sizeof *w->in);
    w->out = rc_calloc((size_t)v->no + 1, sizeof *w->out);
    w->gstart = rc_calloc((size_t)v->ne + 2, sizeof(int));
    w->gmem = rc_calloc((size_t)v->ne + 1, sizeof(int));
    w->glead = rc_calloc((size_t)v->ne + 1, sizeof(int));
    w->grp = rc_calloc((size_t)v->ne + 1, sizeof *w->grp);
    w->mem = rc_calloc((size_t)v->ne + 1, sizeof *w->mem);
    w->egrp = rc_calloc((size_t)v->ne + 1, sizeof(int));
    w->emem = rc_calloc((size_t)v->ne + 1, sizeof(int));
    w->oacc = rc_calloc(((size_t)v->no + 1) * ((size_t)v->ne + 1), 1);
    w->gmark = rc_calloc((size_t)v->ne + 1, 1);
    w->gall = rc_calloc((size_t)v->ne + 1, 1);
    w->gs = rc_calloc((size_t)v->ne + 1, sizeof(double));
    w->gsd = rc_calloc((size_t)v->ne + 1, sizeof(double));
    int ok = w->egrp && w->emem && w->oacc && w->gmark && w->gall && w->gs && w->gsd && w->gstart &&
             w->gmem && w->glead && w->grp && w->mem && w->dom && w->dA && w->dV && w->gdph && w->pc &&
             w->pe && w->u && w->f && w->J && w->du && w->Jt && w->ipiv && w->q0 && w->ftmp &&
             w->Fe && w->Minv && w->el && w->in && w->out;
    if (ok) {
        memcpy(w->el, v->e, sizeof *w->el * (size_t)v->ne);
        memcpy(w->in, v->in, sizeof *w->in * (size_t)v->ni);
        memcpy(w->out, v->out, sizeof *w->out * (size_t)v->no);
        for (int i = 0; i < v->ne; i++)
            w->el[i].c = NULL;
        for (int i = 0; i < v->ni; i++)
            w->in[i].hva = w->in[i].hvp = NULL;
        for (int i = 0; i < v->ne; i++)
            w->el[i].gv = (gvec){0};
        for (int i = 0; i < v->ni; i++)
            w->in[i].gv = (gvec){0};
        for (int i = 0; i < v->no; i++)
            w->out[i].gv = (gvec){0};
        int cap = rc_veh_gvec_cap(v);
        for (int i = 0; ok && i < v->ne; i++)
            ok = !gvec_alloc(&w->el[i].gv, cap);
        for (int i = 0; ok && i < v->ni; i++)
            ok = !gvec_alloc(&w->in[i].gv, cap);
        for (int i = 0; ok && i < v->no; i++)
            ok = !gvec_alloc(&w->out[i].gv, cap);
        for (int i = 0; ok && i < v->ne; i++)
            ok = (w->el[i].c = rc_calloc((size_t)v->e[i].ncoef + 1, sizeof(double))) != NULL;
        for (int i = 0; ok && i < v->ni; i++) {
            w->in[i].hva = rc_calloc((size_t)v->in[i].nh + 1, sizeof(double));
            w->in[i].hvp = rc_calloc((size_t)v->in[i].nh + 1, sizeof(double));
            ok = w->in[i].hva && w->in[i].hvp;
        }
    }
    if (!ok) {
        rc_vehicle_work_free(w);
        return NULL;
    }
    return w;
}

/* ---------------------------------------------------------------------------------------------
 * preparation at a parameter vector
 * ------------------------------------------------------------------------------------------- */

/* Inverse of the body's active mass block (ncoord x ncoord, ld 6) by Gauss-Jordan. */
static int body_minv(const vbody *b, const double *p, double *Mi)
{
    int m = b->ncoord;
    double A[6][12];
    int dofs[6], k = 0;
    for (int d = 0; d < 6; d++)
        if (b->coord[d] >= 0)
            dofs[k++] = d;
    double mass = vref_eval(&b->mass, p);
    double I[3][3] = {{vref_eval(&b->I[0], p), -vref_eval(&b->I[3], p), -vref_eval(&b->I[4], p)},
                      {-vref_eval(&b->I[3], p), vref_eval(&b->I[1], p), -vref_eval(&b->I[5], p)},
                      {-vref_eval(&b->I[4], p), -vref_eval(&b->I[5], p), vref_eval(&b->I[2], p)}};
    if (!(mass > 0))
        return 1;
    for (int i = 0; i < m; i++)
        for (int j = 0; j < 2 * m; j++) {
            double x = 0;
            if (j < m) {
                int a = dofs[i], c = dofs[j];
                if (a < 3 || c < 3)
                    x = a == c ? mass : 0;
                else
                    x = I[a - 3][c - 3];
            } else {
                x = (j - m == i);
            }
            A[i][j] = x;
        }
    for (int c = 0; c < m; c++) {
        int piv = c;
        for (int i = c + 1; i < m; i++)
            if (fabs(A[i][c]) > fabs(A[piv][c]))
                piv = i;
        if (!(fabs(A[piv][c]) > 0))
            return 1;
        if (piv != c)
            for (int j = 0; j < 2 * m; j++) {
                double t = A[c][j];
                A[c][j] = A[piv][j];
                A[piv][j] = t;
            }
        double d = A[c][c];
        if (!(d > 0) && c < m) {
            /* a positive definite block never needs a non-positive pivot after pivoting on
             * the diagonal; a negative one means the inertia is not positive definite */
            if (piv == c)
                return 1;
        }
        for (int j = 0; j < 2 * m; j++)
            A[c][j] /= d;
        for (int i = 0; i < m; i++)
            if (i != c && A[i][c] != 0) {
                double f = A[i][c];
                for (int j = 0; j < 2 * m; j++)
                    A[i][j] -= f * A[c][j];
            }
    }
    for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++)
            Mi[i + 6 * j] = A[i][m + j];
    return 0;
}

/* Appends the kinematic entries of one body end: d(n . u_P)/dq for a translational direction n
 * at a point with arm r from the CG, or d(n . theta)/dq for a rotational one; times sign. */
static void add_end(const rc_vehicle *v, const double *Minv, int bi, int node, const double *r,
                    const double *n, int rot, double sign, gvec *gv)
{
    const vbody *b = &v->b[bi];
    if (b->flex) {
        rc_veh_flex_end(b, node, n, rot, sign, gv);
        return;
    }
    double full[6];
    if (rot) {
        full[0] = full[1] = full[2] = 0;
        full[3] = n[0];
        full[4] = n[1];
        full[5] = n[2];
    } else {
        full[0] = n[0];
        full[1] = n[1];
        full[2] = n[2];
        full[3] = r[1] * n[2] - r[2] * n[1];
        full[4] = r[2] * n[0] - r[0] * n[2];
        full[5] = r[0] * n[1] - r[1] * n[0];
    }
    double g[6];
    int m = 0;
    for (int d = 0; d < 6; d++)
        if (b->coord[d] >= 0)
            g[m++] = sign * full[d];
    const double *Mi = Minv + 36 * bi;
    for (int i = 0; i < m; i++) {
        double h = 0;
        for (int j = 0; j < m; j++)
            h += Mi[i + 6 * j] * g[j];
        if (g[i] == 0 && h == 0)
            continue;
        gv->i[gv->nz] = b->first + i;
        gv->g[gv->nz] = g[i];
        gv->h[gv->nz] = h;
        gv->nz++;
    }
}

static int unit_dir(const vdir *d, const double *p, double *n)
{
    double nn = 0;
    for (int k = 0; k < 3; k++) {
        n[k] = vref_eval(&d->c[k], p);
        nn += n[k] * n[k];
    }
    if (!(nn > 0))
        return 1;
    nn = sqrt(nn);
    for (int k = 0; k < 3; k++)
        n[k] /= nn;
    return 0;
}

static void point_arm(const vbody *b, const vref *pt, const double *p, double *r)
{
    for (int k = 0; k < 3; k++)
        r[k] = vref_eval(&pt[k], p) - vref_eval(&b->cg[k], p);
}

typedef struct vdcol vdcol;
static int eval_core(const rc_vehicle *v, rc_vehicle_work *w, double t, const double *u, double *f,
                     double *J, int mode, const vdcol *dc);
static int equilibrium_solve(const rc_vehicle *v, rc_vehicle_work *w, double *u0);
static int ensure_equilibrium(const rc_vehicle *v, rc_vehicle_work *w);

/* the damper velocity v with F_d(v) = F (F_d increasing) and 1/F_d'(v) */
static double invert_damper(const rc_law_type *law, const double *c, double F, double *dphi)
{
    double G, Fs, Fv;
    law->eval(0, 0, c, &G, &Fs, &Fv);
    if (law == &rc_law_damper) {
        *dphi = 1 / c[0];
        return F / c[0];
    }
    double x = Fv > 0 ? (F - G) / Fv : 0;
    double lo = -INFINITY, hi = INFINITY;
    for (int it = 0; it < 200; it++) {
        law->eval(0, x, c, &G, &Fs, &Fv);
        double r = G - F;
        if (r == 0)
            break;
        if (r < 0)
            lo = x;
        else
            hi = x;
        double xn = Fv > 0 ? x - r / Fv : NAN;
        if (!(xn > lo && xn < hi)) {
            if (isfinite(lo) && isfinite(hi))
                xn = 0.5 * (lo + hi);
            else if (isfinite(lo))
                xn = lo + fmax(1.0, 2 * fabs(lo));
            else
                xn = hi - fmax(1.0, 2 * fabs(hi));
        }
        double dx = xn - x;
        x = xn;
        if (fabs(dx) <= 1e-15 * (1e-6 + fabs(x)))
            break;
    }
    law->eval(0, x, c, &G, &Fs, &Fv);
    *dphi = Fv > 0 ? 1 / Fv : 0;
    return x;
}

static int prep_fail(rc_vehicle_work *w, const char *fmt, const char *name)
{
    RC_ERR(&w->err, RC_ERR_USER, fmt, name);
    w->prepared = 0;
    return 1;
}

static int same_kinematics(const velem *a, const velem *b)
{
    if (a->maxwell || b->maxwell || a->to_kind != b->to_kind || a->gv.nz != b->gv.nz)
        return 0;
    if (a->to_kind == END_ROAD && (a->to != b->to || a->road_c != b->road_c ||
                                   a->road_x != b->road_x || a->road_y != b->road_y))
        return 0;
    for (int j = 0; j < a->gv.nz; j++)
        if (a->gv.i[j] != b->gv.i[j] || a->gv.g[j] != b->gv.g[j] || a->gv.h[j] != b->gv.h[j])
            return 0;
    return 1;
}

/* mark[g] (GRP_*) for the outputs sel[0..nsel-1] (sel NULL: all), and whether they include an
 * acceleration (*acc) and a deflection or force (*kin); w->oacc and the groups built. */
static void mark_groups(const rc_vehicle *v, const rc_vehicle_work *w, const int *sel, int nsel,
                        unsigned char *mark, int *acc, int *kin)
{
    int ng = w->ngroup;
    size_t stride = (size_t)v->ne + 1;
    memset(mark, 0, (size_t)ng);
    *acc = *kin = 0;
    for (int a = 0; a < nsel; a++) {
        int k = sel ? sel[a] : a;
        const voutput *o = &w->out[k];
        if (o->quantity == OUT_ACC) {
            const unsigned char *row = w->oacc + (size_t)k * stride;
            for (int g = 0; g < ng; g++)
                mark[g] |= row[g] ? GRP_FULL : 0;
            *acc = 1;
        } else if (o->quantity == OUT_DEFL || o->quantity == OUT_FORCE) {
            mark[w->egrp[o->elem]] |= GRP_KIN;
            *kin = 1;
        }
    }
}

/* w->oacc: for each acceleration output, the groups whose kinematic vector shares a coordinate
 * with the output's (those are the groups whose forces reach the coordinates the output reads:
 * a group writes its forces at its own vector's coordinates only); every group when the model
 * has a flexible body, whose reduced mass matrix couples its coordinates after the forces are
 * gathered (vehicle_flex.c). The other outputs need no row. */
static void output_groups(const rc_vehicle *v, rc_vehicle_work *w)
{
    size_t stride = (size_t)v->ne + 1;
    for (int o = 0; o < v->no; o++) {
        const gvec *go = &w->out[o].gv;
        unsigned char *row = w->oacc + (size_t)o * stride;
        for (int gi = 0; gi < w->ngroup; gi++) {
            const vgrp *gr = &w->grp[gi];
            int hit = v->nflex > 0;
            for (int a = 0; a < gr->nz && !hit; a++)
                for (int b = 0; b < go->nz && !hit; b++)
                    hit = gr->i[a] == go->i[b];
            row[gi] = w->out[o].quantity == OUT_ACC && hit;
        }
    }
    mark_groups(v, w, NULL, v->no, w->gall, &w->all_acc, &w->all_kin);
}

/* The group and member tables of eval_core from the groups (gstart, gmem): what depends on
 * the geometry. The parameter-dependent fields are set by refresh_tables. */
static void build_tables(rc_vehicle_work *w)
{
    for (int gi = 0; gi < w->ngroup; gi++) {
        int lead = w->gmem[w->gstart[gi]];
        const velem *e = &w->el[lead];
        w->grp[gi] = (vgrp){.nz = e->gv.nz,
                            .i = e->gv.i,
                            .g = e->gv.g,
                            .h = e->gv.h,
                            .m0 = w->gstart[gi],
                            .m1 = w->gstart[gi + 1],
                            .input = e->to_kind == END_ROAD ? e->to : -1,
                            .maxwell = e->maxwell,
                            .lead = lead,
                            .road_c = e->road_c};
        for (int mi = w->gstart[gi]; mi < w->gstart[gi + 1]; mi++) {
            const velem *el = &w->el[w->gmem[mi]];
            w->mem[mi] =
                (vmem){.law = rc_veh_law_id(el->law), .k = w->gmem[mi], .lt = el->law, .c = el->c};
            w->egrp[w->gmem[mi]] = gi;
            w->emem[w->gmem[mi]] = mi;
        }
    }
    output_groups(w->v, w);
}

/* The tables' fields that depend on the parameters: the road phases and the scales. */
static void refresh_tables(rc_vehicle_work *w)
{
    for (int gi = 0; gi < w->ngroup; gi++) {
        vgrp *gr = &w->grp[gi];
        gr->road_ph = w->el[gr->lead].road_ph;
        for (int mi = gr->m0; mi < gr->m1; mi++)
            w->mem[mi].sc = w->el[w->mem[mi].k].sc;
    }
}

/* groups of elements in parallel (identical kinematic vectors): each group listed from its
 * first element, members in element order */
static void group_elements(const rc_vehicle *v, rc_vehicle_work *w)
{
    int ne = v->ne, *lead = w->glead, pos = 0, g = 0;
    for (int k = 0; k < ne; k++) {
        lead[k] = k;
        for (int j = 0; j < k; j++)
            if (lead[j] == j && same_kinematics(&w->el[j], &w->el[k])) {
                lead[k] = j;
                break;
            }
    }
    for (int k = 0; k < ne; k++) {
        if (lead[k] != k)
            continue;
        w->gstart[g++] = pos;
        for (int j = k; j < ne; j++)
            if (lead[j] == k)
                w->gmem[pos++] = j;
    }
    w->gstart[g] = pos;
    w->ngroup = g;
    build_tables(w);
}

/* masses, kinematic vectors and positions: what depends on the geometry parameters only */
static int prepare_geometry(const rc_vehicle *v, rc_vehicle_work *w, const double *p)
{
    for (int b = 0; b < v->nb; b++)
        if (!v->b[b].flex && body_minv(&v->b[b], p, w->Minv + 36 * b))
            return prep_fail(w, "body '%s': mass or inertia not positive", v->b[b].name);
    for (int i = 0; i < v->ni; i++) {
        vinput *in = &w->in[i];
        in->gv.nz = 0;
        if (in->type == INPUT_FORCE) {
            double n[3], r[3];
            if (unit_dir(&in->dir, p, n))
                return prep_fail(w, "input '%s': zero direction", in->name);
            point_arm(&v->b[in->body], in->pt, p, r);
            add_end(v, w->Minv, in->body, in->node, r, n, in->dir.kind == DIR_ROT, 1.0, &in->gv);
        }
    }
    for (int k = 0; k < v->ne; k++) {
        velem *e = &w->el[k];
        double n[3], r[3];
        if (unit_dir(&e->dir, p, n))
            return prep_fail(w, "element '%s': zero direction", e->name);
        e->gv.nz = 0;
        int rot = e->dir.kind == DIR_ROT;
        point_arm(&v->b[e->from], e->pa, p, r);
        add_end(v, w->Minv, e->from, e->node_a, r, n, rot, 1.0, &e->gv);
        if (e->to_kind == END_BODY) {
            point_arm(&v->b[e->to], e->pb, p, r);
            add_end(v, w->Minv, e->to, e->node_b, r, n, rot, -1.0, &e->gv);
        }
        e->road_c = 0;
        if (e->to_kind == END_ROAD) {
            double d[3];
            if (unit_dir(&w->in[e->to].dir, p, d))
                return prep_fail(w, "input '%s': zero direction", w->in[e->to].name);
            e->road_c = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
            e->road_x = vref_eval(&e->pb[0], p);
            e->road_y = vref_eval(&e->pb[1], p);
        }
    }
    for (int k = 0; k < v->no; k++) {
        voutput *o = &w->out[k];
        o->gv.nz = 0;
        if (o->body < 0)
            continue;
        double n[3], r[3];
        if (unit_dir(&o->dir, p, n))
            return prep_fail(w, "output '%s': zero direction", o->name);
        point_arm(&v->b[o->body], o->pt, p, r);
        add_end(v, w->Minv, o->body, o->node, r, n, o->dir.kind == DIR_ROT, 1.0, &o->gv);
    }
    group_elements(v, w);
    return 0;
}

/* 1 when w is prepared at parameters with the same bits as p: inline, because the right-hand
 * side asks at every evaluation. */
static inline int prepared_at(const rc_vehicle *v, const rc_vehicle_work *w, const double *p)
{
    return w->prepared && !memcmp(p, w->pc, sizeof(double) * (size_t)v->npar);
}

int rc_veh_prepare(const rc_vehicle *v, rc_vehicle_work *w, const double *p)
{
    size_t np = (size_t)v->npar;
    if (prepared_at(v, w, p))
        return 0;
    int geo = !w->geo_done;
    for (size_t i = 0; !geo && i < np; i++)
        geo = v->geo_par[i] && p[i] != w->pc[i];
    memcpy(w->pc, p, sizeof(double) * np);
    w->prepared = 0;
    w->rates_ip = -1;
    if (rc_vehicle_check_parameters(v, p, &w->err))
        return 1;
    if (geo) {
        w->geo_done = 0;
        if (prepare_geometry(v, w, p))
            return 1;
        w->geo_done = 1;
    }
    double exc = p[v->exc_par];
    w->g = vref_eval(&v->gref, p);
    for (int i = 0; i < v->ni; i++) {
        vinput *in = &w->in[i];
        double x = vref_eval(&in->freq, p), fr;
        in->lam = in->has_wavelength ? vref_eval(&in->wavelength, p) : 0;
        if (in->fkind == FREQ_HZ)
            fr = x;
        else if (in->fkind == FREQ_RAD)
            fr = x / (2 * kPi);
        else
            fr = in->lam > 0 ? x * in->speed_factor / in->lam : NAN;
        if (!(fr > 0) || (in->has_wavelength && !(in->lam > 0)))
            return prep_fail(w, "input '%s': the forcing frequency is not positive", in->name);
        in->omega = 2 * kPi * fr;
        in->V = in->fkind == FREQ_SPEED ? x * in->speed_factor
                : in->has_speed         ? vref_eval(&in->speed, p) * in->speed_factor
                : in->lam > 0           ? fr * in->lam
                                        : 0;
        if (in->has_speed && !(in->V > 0))
            return prep_fail(w, "input '%s': the speed is not positive", in->name);
        in->A = vref_eval(&in->amp, p) * exc;
        in->ph = vref_eval(&in->phase, p) * in->phase_scale;
        in->sw = vref_eval(&in->smooth, p);
        for (int k = 0; k < in->nh; k++) {
            in->hva[k] = vref_eval(&in->ha[k], p);
            in->hvp[k] = vref_eval(&in->hp[k], p);
        }
    }
    for (int k = 0; k < v->ne; k++) {
        velem *e = &w->el[k];
        for (int j = 0; j < e->ncoef; j++)
            e->c[j] = vref_eval(&e->coef[j], p);
        e->sc = vref_eval(&e->scale, p);
        e->ks = e->maxwell ? vref_eval(&e->kser, p) : 0;
        if (e->maxwell && !(e->ks > 0))
            return prep_fail(w, "element '%s': k_series must be positive", e->name);
        e->road_ph = e->road_tau = 0;
        if (e->to_kind == END_ROAD) {
            const vinput *in = &w->in[e->to];
            double xref = -INFINITY;
            if (in->has_xref)
                xref = vref_eval(&in->xref, p);
            else
                for (int j = 0; j < v->ne; j++)
                    if (w->el[j].to_kind == END_ROAD && w->el[j].to == e->to)
                        xref = fmax(xref, w->el[j].road_x);
            double tau = in->V > 0 ? (xref - e->road_x) / in->V : 0;
            e->road_tau = tau;
            e->road_ph = in->ph - in->omega * tau;
            if (e->road_y < 0 && in->has_phase_right)
                e->road_ph += vref_eval(&in->phase_right, p) * in->phase_right_scale;
        }
    }
    refresh_tables(w);
    w->prepared = 1;
    w->have_eq = 0;
    return v->linear ? ensure_equilibrium(v, w) : 0;
}

/* the static equilibrium at the prepared parameters and the laws' Taylor coefficients there */
static int ensure_equilibrium(const rc_vehicle *v, rc_vehicle_work *w)
{
    if (w->have_eq)
        return 0;
    if (equilibrium_solve(v, w, w->q0)) {
        w->prepared = 0;
        return 1;
    }
    int nq = v->nq;
    for (int k = 0; k < v->ne; k++) {
        velem *e = &w->el[k];
        double s0 = 0;
        for (int j = 0; j < e->gv.nz; j++)
            s0 += e->gv.g[j] * w->q0[e->gv.i[j]];
        e->s0 = s0;
        double Fs, Fv;
        if (!e->maxwell) {
            e->law->eval(s0, 0, e->c, &e->F0, &Fs, &Fv);
            e->Ks = Fs;
            e->Kv = Fv;
        } else {
            e->e0 = w->q0[2 * nq + e->state];
            double G;
            e->law->eval(0, 0, e->c, &G, &Fs, &Fv);
            e->phi0 = G;   /* F_d(0) */
            e->dphi0 = Fv; /* F_d'(0) */
            if (v->linear && !(Fv > 0))
                return prep_fail(w,
                                 "element '%s': the damper has no slope at zero velocity "
                                 "(cannot linearize the Maxwell element)",
                                 e->name);
        }
    }
    w->have_eq = 1;
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * evaluation
 * ------------------------------------------------------------------------------------------- */
static inline double ramp_corr(double d, double w, double *dd)
{
    /* rounded ramp minus the sharp one: nonzero only for |d| < w/2 */
    double h = 0.5 * w;
    if (w <= 0 || d <= -h || d >= h) {
        *dd = 0;
        return 0;
    }
    double r = (d + h) * (d + h) / (2 * w), dr = (d + h) / w;
    if (d > 0) {
        r -= d;
        dr -= 1;
    }
    *dd = dr;
    return r;
}

static inline int imod(int j, int n)
{
    return ((j % n) + n) % n;
}
static inline double table_x(const vinput *in, int j)
{
    int n = in->nh;
    return in->hva[imod(j, n)] + in->lam * floor((double)j / n);
}
static inline double table_slope(const vinput *in, int j)
{
    int n = in->nh;
    return (in->hvp[imod(j + 1, n)] - in->hvp[imod(j, n)]) / (table_x(in, j + 1) - table_x(in, j));
}

/* road profile R(theta) and dR/dtheta */
RC_LAW_INLINE double profile(const vinput *in, double th, double *dR)
{
    double sn, cs;
    if (in->prof == PROF_SINE) {
        rc_sincos_inline(th, &sn, &cs);
        *dR = cs;
        return sn;
    }
    if (in->prof == PROF_HARMONICS) {
        double R = 0, D = 0;
        for (int k = 0; k < in->nh; k++) {
            rc_sincos_inline((k + 1) * th + in->hvp[k], &sn, &cs);
            R += in->hva[k] * sn;
            D += (k + 1) * in->hva[k] * cs;
        }
        *dR = D;
        return R;
    }
    /* periodic table over one wavelength: point j (any integer) is at X(j), height H(j) */
    int n = in->nh;
    double lam = in->lam, x0 = in->hva[0];
    double x = lam * th / (2 * kPi) - x0;
    x = x0 + (x - lam * floor(x / lam));
    int k = 0;
    while (k < n - 1 && x >= in->hva[k + 1])
        k++;
    double m0 = table_slope(in, k - 1), m1 = table_slope(in, k), m2 = table_slope(in, k + 1);
    double xa = table_x(in, k), xb = table_x(in, k + 1);
    double R = in->hvp[k] + m1 * (x - xa), D = m1, dd;
    R += (m1 - m0) * ramp_corr(x - xa, in->sw, &dd);
    D += (m1 - m0) * dd;
    R += (m2 - m1) * ramp_corr(x - xb, in->sw, &dd);
    D += (m2 - m1) * dd;
    *dR = D * lam / (2 * kPi);
    return R;
}

/* sine or harmonic profile R(theta) with its first and second derivatives */
RC_LAW_INLINE double profile2(const vinput *in, double th, double *dR, double *d2R)
{
    double sn, cs;
    if (in->prof == PROF_SINE) {
        rc_sincos_inline(th, &sn, &cs);
        *dR = cs;
        *d2R = -sn;
        return sn;
    }
    double R = 0, D = 0, D2 = 0;
    for (int k = 0; k < in->nh; k++) {
        rc_sincos_inline((k + 1) * th + in->hvp[k], &sn, &cs);
        R += in->hva[k] * sn;
        D += (k + 1) * in->hva[k] * cs;
        D2 -= (k + 1) * (k + 1) * in->hva[k] * sn;
    }
    *dR = D;
    *d2R = D2;
    return R;
}

/* Force of one member's law at (s, sd), with the derivatives (all three non-NULL): the law
 * functions called directly, so that they inline here (an unknown descriptor through its
 * pointer). */
RC_LAW_INLINE void member_law(const vmem *m, double s, double sd, double *F, double *Fs, double *Fv)
{
    switch (m->law) {
    case LAW_SPRING:
        spring_eval(s, sd, m->c, F, Fs, Fv);
        break;
    case LAW_POLY:
        poly_eval(s, sd, m->c, F, Fs, Fv);
        break;
    case LAW_TABLE:
        table_eval(s, sd, m->c, F, Fs, Fv);
        break;
    case LAW_STOP_BUMP:
        stop_bump_eval(s, sd, m->c, F, Fs, Fv);
        break;
    case LAW_STOP_REBOUND:
        stop_rebound_eval(s, sd, m->c, F, Fs, Fv);
        break;
    case LAW_DAMPER:
        damper_eval(s, sd, m->c, F, Fs, Fv);
        break;
    case LAW_ASYMMETRIC:
        asym_eval(s, sd, m->c, F, Fs, Fv);
        break;
    case LAW_DIGRESSIVE:
        digressive_eval(s, sd, m->c, F, Fs, Fv);
        break;
    case LAW_ASYM_DIGRESSIVE:
        asym_digressive_eval(s, sd, m->c, F, Fs, Fv);
        break;
    case LAW_DAMPER_TABLE:
        damper_table_eval(s, sd, m->c, F, Fs, Fv);
        break;
    default:
        m->lt->eval(s, sd, m->c, F, Fs, Fv);
    }
}

/* The summed scaled force of the members of group gr at deflection s and rate sd by their
 * laws; with keep = 1 each member's scaled force into w->Fe (what the outputs read); with
 * deriv = 1 also the summed scaled dF/ds, dF/ds' into *Fst, *Fvt (which must then be
 * non-NULL). deriv and keep are constants at each call, so the f-only call drops the
 * derivatives' arithmetic and the right-hand side and the frequency column the stores; the sums
 * are those of the same operations in member order either way. */
RC_LAW_INLINE double law_members(rc_vehicle_work *w, const vgrp *gr, double s, double sd,
                                 double *Fst, double *Fvt, int deriv, int keep)
{
    double Ft = 0, St = 0, Vt = 0;
    for (int mi = gr->m0; mi < gr->m1; mi++) {
        const vmem *m = &w->mem[mi];
        double F, Fs, Fv;
        member_law(m, s, sd, &F, &Fs, &Fv);
        double Fsc = F * m->sc;
        if (keep)
            w->Fe[m->k] = Fsc;
        Ft += Fsc;
        if (deriv) {
            St += Fs * m->sc;
            Vt += Fv * m->sc;
        }
    }
    if (deriv) {
        *Fst = St;
        *Fvt = Vt;
    }
    return Ft;
}

/* The same for the linear model: each law's Taylor expansion about the static equilibrium;
 * the derivatives always (they are the coefficients); the forces into w->Fe with keep = 1. */
static double linear_members(rc_vehicle_work *w, const vgrp *gr, double s, double sd, double *Fst,
                             double *Fvt, int keep)
{
    double Ft = 0, St = 0, Vt = 0;
    for (int mi = gr->m0; mi < gr->m1; mi++) {
        const vmem *m = &w->mem[mi];
        const velem *el = &w->el[m->k];
        double F = el->F0 + el->Ks * (s - el->s0) + el->Kv * sd;
        if (keep)
            w->Fe[m->k] = F * el->sc;
        Ft += F * el->sc;
        St += el->Ks * el->sc;
        Vt += el->Kv * el->sc;
    }
    *Fst = St;
    *Fvt = Vt;
    return Ft;
}

/* A Maxwell element (group gr of one member) at bushing-end rate sd (its force depends on the
 * internal state alone): its force on the bodies and into w->Fe, the rate of its internal state
 * e into f and, when J is non-NULL, its Jacobian entries. */
static void maxwell_group(const rc_vehicle *v, rc_vehicle_work *w, const vgrp *gr, double sd,
                          const double *ee, double *f, double *J, int lin)
{
    const int nq = v->nq, n = v->n;
    double *fv = f + nq, *fe = f + 2 * nq;
    const velem *e = &w->el[gr->lead];
    const gvec *g = &e->gv;
    int k = gr->lead;
    int m = e->state;
    double Fi = e->ks * ee[m], vd, dphi;
    if (lin) {
        dphi = 1 / e->dphi0;
        vd = (Fi - e->phi0) * dphi;
    } else {
        vd = invert_damper(e->law, e->c, Fi, &dphi);
    }
    fe[m] = sd - vd;
    double F = e->sc * Fi;
    w->Fe[k] = F;
    for (int a = 0; a < g->nz; a++)
        fv[g->i[a]] -= F * g->h[a];
    if (J) {
        size_t col = (size_t)n * (size_t)(2 * nq + m), row = (size_t)(2 * nq + m);
        for (int a = 0; a < g->nz; a++) {
            J[nq + g->i[a] + col] -= e->sc * e->ks * g->h[a];
            J[row + (size_t)n * (size_t)(nq + g->i[a])] += g->g[a];
        }
        J[row + col] = -dphi * e->ks;
    }
}

/* The road profile of the last group evaluated (the wheels of an axle, and the elements at one
 * wheel, share the input and the phase: its profile is reused, bit for bit). */
typedef struct road_memo {
    const vinput *in;
    double ph, R, dR, d2R;
} road_memo;

/* The deflection *s and rate *sd of group gr at q, qd (with its road input at t when
 * `inputs`); with d2 (a constant at each call: the frequency column) the profile's second
 * derivative too, into rm->d2R (profile2, whose R and dR are profile's bit for bit; 0 for a
 * table, whose column is 0: the parameters of a total derivative move no table input). */
RC_LAW_INLINE void group_kinematics(const rc_vehicle_work *w, const vgrp *gr, const double *q,
                                    const double *qd, double t, int inputs, int d2,
                                    road_memo *rm, double *s_out, double *sd_out)
{
    const int nz = gr->nz, *gix = gr->i;
    const double *gg = gr->g;
    double s = 0, sd = 0;
    for (int j = 0; j < nz; j++) {
        s += gg[j] * q[gix[j]];
        sd += gg[j] * qd[gix[j]];
    }
    if (gr->input >= 0 && inputs) {
        const vinput *in = &w->in[gr->input];
        if (in != rm->in || gr->road_ph != rm->ph) {
            double th = in->omega * t + gr->road_ph;
            rm->d2R = 0;
            rm->R = d2 && in->prof != PROF_TABLE ? profile2(in, th, &rm->dR, &rm->d2R)
                                                 : profile(in, th, &rm->dR);
            rm->in = in;
            rm->ph = gr->road_ph;
        }
        s -= gr->road_c * in->A * rm->R;
        sd -= gr->road_c * in->A * in->omega * rm->dR;
    }
    *s_out = s;
    *sd_out = sd;
}

/* Group gr's forces at deflection s and rate sd on the bodies (into f's velocity part), with J
 * its Jacobian entries, and with keep = 1 (a constant at each call: the outputs) its members'
 * forces into w->Fe (a Maxwell element's always). With st (a pointer constant at each call)
 * the summed dF/ds and dF/ds' into st[0], st[1] (0 for a Maxwell element). */
RC_LAW_INLINE void group_forces(const rc_vehicle *v, rc_vehicle_work *w, const vgrp *gr, double s,
                                double sd, const double *ee, double *f, double *J, int lin,
                                int keep, double *st)
{
    const int nq = v->nq, n = v->n, nz = gr->nz, *gix = gr->i;
    const double *gg = gr->g, *gh = gr->h;
    double *fv = f + nq;
    if (gr->maxwell) {
        maxwell_group(v, w, gr, sd, ee, f, J, lin);
        if (st)
            st[0] = st[1] = 0;
        return;
    }
    /* the elements of the group act in parallel: their forces and rates add */
    double Ft, Fst = 0, Fvt = 0;
    if (lin)
        Ft = linear_members(w, gr, s, sd, &Fst, &Fvt, keep);
    else if (J || st)
        Ft = law_members(w, gr, s, sd, &Fst, &Fvt, 1, keep);
    else
        Ft = law_members(w, gr, s, sd, NULL, NULL, 0, keep);
    if (st) {
        st[0] = Fst;
        st[1] = Fvt;
    }
    for (int a = 0; a < nz; a++)
        fv[gix[a]] -= Ft * gh[a];
    if (J) {
        for (int b = 0; b < nz; b++) {
            double *cq = J + nq + (size_t)n * (size_t)gix[b];
            double *cv = J + nq + (size_t)n * (size_t)(nq + gix[b]);
            double gs = Fst * gg[b], gd = Fvt * gg[b];
            for (int a = 0; a < nz; a++) {
                cq[gix[a]] -= gs * gh[a];
                cv[gix[a]] -= gd * gh[a];
            }
        }
    }
}

/* The velocity part of f (zero) and the loads that are no element's: gravity and, with
 * `inputs`, the force inputs at t. */
RC_LAW_INLINE void body_loads(const rc_vehicle *v, const rc_vehicle_work *w, double t, int inputs,
                              double *fv)
{
    memset(fv, 0, sizeof(double) * (size_t)(v->nq + v->nm));
    if (v->gravity)
        for (int b = 0; b < v->nb; b++)
            if (v->b[b].coord[RC_DOF_Z] >= 0)
                fv[v->b[b].coord[RC_DOF_Z]] -= w->g;
    if (inputs && v->nforce)
        for (int i = 0; i < v->ni; i++) {
            const vinput *in = &w->in[i];
            if (in->type != INPUT_FORCE)
                continue;
            double sn, cs;
            rc_sincos_inline(in->omega * t + in->ph, &sn, &cs);
            double F = in->A * cs;
            for (int j = 0; j < in->gv.nz; j++)
                fv[in->gv.i[j]] += F * in->gv.h[j];
        }
}

/* The column of the total parameter derivative (rc_dpar_fn) that eval_core forms beside f and J
 * (sys_rhs_dpar): at the parameter of w's input rates (input_rates), the time moving at dtdp;
 * col has n entries. */
struct vdcol {
    double dtdp;
    double *col;
};

/* The force inputs' part of the column: the rates of their forces into the velocity rows cv. */
static void dcol_force_inputs(const rc_vehicle *v, const rc_vehicle_work *w, double t,
                              double dtdp, double *cv)
{
    for (int i = 0; i < v->ni; i++) {
        const vinput *in = &w->in[i];
        if (in->type != INPUT_FORCE)
            continue;
        double th = in->omega * t + in->ph, dth = w->dom[i] * t + in->omega * dtdp;
        double sn, cs;
        rc_sincos_inline(th, &sn, &cs);
        double dF = w->dA[i] * cs - in->A * sn * dth;
        for (int j = 0; j < in->gv.nz; j++)
            cv[in->gv.i[j]] += dF * in->gv.h[j];
    }
}

/* Road group gi's part of the column, from its profile R, dR, d2R at t and its members' summed
 * stiffness Fst and damping Fvt there: the rates of its deflection and deflection rate through
 * them into the velocity rows (a Maxwell element's rate into its internal state's row). */
RC_LAW_INLINE void dcol_road_group(const rc_vehicle *v, const rc_vehicle_work *w, int gi,
                                   double t, double dtdp, const road_memo *rm, double Fst,
                                   double Fvt, double *col)
{
    const vgrp *gr = &w->grp[gi];
    const int i = gr->input, nq = v->nq;
    const vinput *in = &w->in[i];
    double R = rm->R, dR = rm->dR, d2R = rm->d2R;
    double dth = w->dom[i] * t + in->omega * dtdp + w->gdph[gi], dA = w->dA[i];
    double ds = -gr->road_c * (dA * R + in->A * dR * dth);
    double dsd = -gr->road_c *
                 (dA * in->omega * dR + in->A * w->dom[i] * dR + in->A * in->omega * d2R * dth);
    if (gr->maxwell) {
        col[2 * nq + w->el[gr->lead].state] += dsd;
        return;
    }
    for (int a = 0; a < gr->nz; a++)
        col[nq + gr->i[a]] -= (Fst * ds + Fvt * dsd) * gr->h[a];
}

/* f (and J when non-NULL) at (t, u); with dc also the column dc->col, whose road groups take
 * the stiffness and damping of the laws evaluated for f and J (the same values sys_dpar
 * evaluates them to: the same operations at the same deflections). */
static int eval_core(const rc_vehicle *v, rc_vehicle_work *w, double t, const double *u, double *f,
                     double *J, int mode, const vdcol *dc)
{
    const int nq = v->nq, n = v->n;
    const double *q = u, *qd = u + nq, *ee = u + 2 * nq;
    int lin = mode & MODE_LINEAR, inputs = mode & MODE_INPUTS;
    memcpy(f, qd, sizeof(double) * (size_t)nq);
    if (J) {
        memset(J, 0, sizeof(double) * (size_t)n * (size_t)n);
        for (int i = 0; i < nq; i++)
            J[i + (size_t)n * (size_t)(nq + i)] = 1;
    }
    body_loads(v, w, t, inputs, f + nq);
    if (dc) {
        memset(dc->col, 0, sizeof(double) * (size_t)n);
        if (inputs)
            dcol_force_inputs(v, w, t, dc->dtdp, dc->col + nq);
    }
    road_memo rm = {NULL, 0, 0, 0, 0};
    for (int gi = 0; gi < w->ngroup; gi++) {
        const vgrp *gr = &w->grp[gi];
        double s, sd, st[2];
        if (!dc) {
            group_kinematics(w, gr, q, qd, t, inputs, 0, &rm, &s, &sd);
            group_forces(v, w, gr, s, sd, ee, f, J, lin, 0, NULL);
            continue;
        }
        group_kinematics(w, gr, q, qd, t, inputs, 1, &rm, &s, &sd);
        group_forces(v, w, gr, s, sd, ee, f, J, lin, 0, st);
        if (gr->input >= 0 && inputs)
            dcol_road_group(v, w, gi, t, dc->dtdp, &rm, st[0], st[1], dc->col);
    }
    if (v->nflex)
        rc_veh_flex_forces(v, q, qd, f + nq, J);
    return 0;
}

/* eval_core for the outputs of a selection (the right-hand side without J, at the inputs):
 * only the groups w->gmark marks, each one's deflection and rate into w->gs, w->gsd and its
 * forces only when marked GRP_FULL; with `accel` (an acceleration is asked for) the
 * velocity part of f, the other loads and the flexible bodies' forces. */
static void outputs_core(const rc_vehicle *v, rc_vehicle_work *w, double t, const double *u,
                         double *f, int accel)
{
    const int nq = v->nq;
    const double *q = u, *qd = u + nq, *ee = u + 2 * nq;
    if (accel)
        body_loads(v, w, t, 1, f + nq);
    road_memo rm = {NULL, 0, 0, 0, 0};
    for (int gi = 0; gi < w->ngroup; gi++) {
        if (!w->gmark[gi])
            continue;
        const vgrp *gr = &w->grp[gi];
        double s, sd;
        group_kinematics(w, gr, q, qd, t, 1, 0, &rm, &s, &sd);
        w->gs[gi] = s;
        w->gsd[gi] = sd;
        if (w->gmark[gi] & GRP_FULL)
            group_forces(v, w, gr, s, sd, ee, f, NULL, v->linear, 1, NULL);
    }
    if (v->nflex && accel)
        rc_veh_flex_forces(v, q, qd, f + nq, NULL);
}

int rc_vehicle_eval(const rc_vehicle *v, rc_vehicle_work *w, double t, const double *u,
                    const double *p, double *f, double *J)
{
    if (!v || !w || !u || !p || !f)
        return RC_ERR_ARG;
    if (rc_veh_prepare(v, w, p))
        return 1;
    eval_core(v, w, t, u, f, J, MODE_INPUTS | (v->linear ? MODE_LINEAR : 0), NULL);
    return 0;
}

int rc_vehicle_eval_unforced(const rc_vehicle *v, rc_vehicle_work *w, const double *u,
                             const double *p, double *f, double *J)
{
    if (!v || !w || !u || !p || !f)
        return RC_ERR_ARG;
    if (rc_veh_prepare(v, w, p))
        return 1;
    eval_core(v, w, 0, u, f, J, v->linear ? MODE_LINEAR : 0, NULL);
    return 0;
}

/* damped Newton for f(0, u) = 0 with the inputs off and the nonlinear laws */
static int equilibrium_solve(const rc_vehicle *v, rc_vehicle_work *w, double *u0)
{
    int n = v->n;
    double *u = w->u, *f = w->f, *J = w->J, *du = w->du;
    memset(u, 0, sizeof(double) * (size_t)n);
    eval_core(v, w, 0, u, f, J, 0, NULL);
    double res = 0;
    for (int i = 0; i < n; i++)
        res = fmax(res, fabs(f[i]));
    if (!(res > 1e-12)) {
        memset(u0, 0, sizeof(double) * (size_t)n);
        return 0;
    }
    for (int it = 0; it < 100; it++) {
        memcpy(w->Jt, J, sizeof(double) * (size_t)n * n);
        if (rc_la_lu(n, n, w->Jt, n, w->ipiv)) {
            RC_ERR(&w->err, RC_ERR_SINGULAR,
                   "static equilibrium: the stiffness is singular (a coordinate without "
                   "elastic support?)");
            return 1;
        }
        for (int i = 0; i < n; i++)
            du[i] = -f[i];
        rc_la_lu_solve('N', n, 1, w->Jt, n, w->ipiv, du, n);
        double mu = 0, md = 0;
        for (int i = 0; i < n; i++) {
            mu = fmax(mu, fabs(u[i]));
            md = fmax(md, fabs(du[i]));
        }
        double lam = 1, r1 = res;
        for (;;) {
            for (int i = 0; i < n; i++)
                u0[i] = u[i] + lam * du[i];
            eval_core(v, w, 0, u0, f, J, 0, NULL);
            r1 = 0;
            for (int i = 0; i < n; i++)
                r1 = fmax(r1, fabs(f[i]));
            if (r1 < (1 - 0.25 * lam) * res || lam < 1.0 / 256 || md <= 1e-13 * (1 + mu))
                break;
            lam *= 0.5;
        }
        memcpy(u, u0, sizeof(double) * (size_t)n);
        res = r1;
        if (md <= 1e-12 * (1 + mu) || res == 0)
            return 0;
    }
    RC_ERR(&w->err, RC_ERR_CONVERGENCE, "static equilibrium: Newton did not converge");
    return 1;
}

int rc_vehicle_equilibrium(const rc_vehicle *v, rc_vehicle_work *w, const double *p, double *u0)
{
    if (!v || !w || !p || !u0)
        return RC_ERR_ARG;
    if (rc_veh_prepare(v, w, p) || ensure_equilibrium(v, w))
        return 1;
    memcpy(u0, w->q0, sizeof(double) * (size_t)v->n);
    return 0;
}

int rc_vehicle_matrices(const rc_vehicle *v, rc_vehicle_work *w, const double *p, double *M,
                        double *C, double *K)
{
    if (!v || !w || !p)
        return RC_ERR_ARG;
    if (rc_veh_prepare(v, w, p) || ensure_equilibrium(v, w))
        return 1;
    int nq = v->nq;
    size_t nn = (size_t)nq * (size_t)nq;
    if (M) {
        memset(M, 0, sizeof(double) * nn);
        for (int b = 0; b < v->nb; b++) {
            const vbody *bd = &v->b[b];
            double mass = vref_eval(&bd->mass, p);
            double I[3][3] = {
                {vref_eval(&bd->I[0], p), -vref_eval(&bd->I[3], p), -vref_eval(&bd->I[4], p)},
                {-vref_eval(&bd->I[3], p), vref_eval(&bd->I[1], p), -vref_eval(&bd->I[5], p)},
                {-vref_eval(&bd->I[4], p), -vref_eval(&bd->I[5], p), vref_eval(&bd->I[2], p)}};
            for (int a = 0; a < 6; a++)
                for (int c = 0; c < 6; c++) {
                    int ia = bd->coord[a], ic = bd->coord[c];
                    if (ia < 0 || ic < 0)
                        continue;
                    double x = (a < 3 || c < 3) ? (a == c ? mass : 0) : I[a - 3][c - 3];
                    M[ia + (size_t)nq * ic] = x;
                }
        }
    }
    if (C)
        memset(C, 0, sizeof(double) * nn);
    if (K)
        memset(K, 0, sizeof(double) * nn);
    for (int k = 0; k < v->ne; k++) {
        const velem *e = &w->el[k];
        if (e->maxwell)
            continue;
        double F, Fs, Fv;
        e->law->eval(e->s0, 0, e->c, &F, &Fs, &Fv);
        Fs *= e->sc;
        Fv *= e->sc;
        const gvec *g = &e->gv;
        for (int a = 0; a < g->nz; a++)
            for (int b = 0; b < g->nz; b++) {
                size_t ij = (size_t)g->i[a] + (size_t)nq * g->i[b];
                if (K)
                    K[ij] += Fs * g->g[a] * g->g[b];
                if (C)
                    C[ij] += Fv * g->g[a] * g->g[b];
            }
    }
    rc_veh_flex_matrices(v, M, C, K);
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * total derivative along an input parameter (rc_dpar_fn)
 * ------------------------------------------------------------------------------------------- */

/* Uses of parameter ip among refs r[0..count-1]. */
static int par_uses(const vref *r, int count, int ip)
{
    int k = 0;
    for (int i = 0; i < count; i++)
        k += r[i].par == ip;
    return k;
}

/* 1 when parameter ip enters the model only through the frequencies and amplitudes of inputs
 * with a sine or harmonic profile (and the excitation scale of every input's amplitude): then
 * the total derivative of sys_dpar is exact. Every vref of the model is counted here (the
 * fields of vehicle_impl.h); a use anywhere else leaves the parameter to differences. */
static int input_only_par(const rc_vehicle *v, int ip)
{
    int all = par_uses(&v->gref, 1, ip), inputs = 0;
    for (int b = 0; b < v->nb; b++)
        all += par_uses(&v->b[b].mass, 1, ip) + par_uses(v->b[b].cg, 3, ip) +
               par_uses(v->b[b].I, 6, ip);
    for (int k = 0; k < v->ne; k++) {
        const velem *e = &v->e[k];
        all += par_uses(e->coef, e->ncoef, ip) + par_uses(&e->kser, 1, ip) +
               par_uses(&e->scale, 1, ip) + par_uses(e->pa, 3, ip) + par_uses(e->pb, 3, ip) +
               par_uses(e->dir.c, 3, ip);
    }
    for (int i = 0; i < v->ni; i++) {
        const vinput *in = &v->in[i];
        int fa = par_uses(&in->freq, 1, ip) + par_uses(&in->amp, 1, ip);
        if (fa && in->prof == PROF_TABLE)
            return 0;
        inputs += fa;
        all += fa + par_uses(&in->wavelength, 1, ip) + par_uses(&in->speed, 1, ip) +
               par_uses(&in->phase, 1, ip) + par_uses(&in->phase_right, 1, ip) +
               par_uses(&in->xref, 1, ip) + par_uses(in->ha, in->nh, ip) +
               par_uses(in->hp, in->nh, ip) + par_uses(&in->smooth, 1, ip) +
               par_uses(in->dir.c, 3, ip) + par_uses(in->pt, 3, ip);
        if (ip == v->exc_par && in->prof == PROF_TABLE)
            return 0;
    }
    for (int k = 0; k < v->no; k++)
        all += par_uses(v->out[k].pt, 3, ip) + par_uses(v->out[k].dir.c, 3, ip);
    return ip == v->exc_par ? all == 0 : inputs > 0 && all == inputs;
}

/* d omega/dp, dA/dp and dV/dp (the speed that sets the delays) of every input into w->dom,
 * w->dA, w->dV, and the rate of each road group's phase road_ph = ph - omega tau (tau = dx / V)
 * into w->gdph, at the prepared parameters p: the derivatives of rc_veh_prepare's formulas.
 * They depend on p and ip only, so sys_dpar computes them once per parameter and preparation
 * (w->rates_ip; rc_veh_prepare resets it). */
static void input_rates(const rc_vehicle *v, rc_vehicle_work *w, const double *p, int ip)
{
    double exc = p[v->exc_par];
    for (int i = 0; i < v->ni; i++) {
        const vinput *in = &w->in[i];
        double dx = in->freq.par == ip ? (in->freq.neg ? -1.0 : 1.0) : 0.0, dfr;
        if (in->fkind == FREQ_HZ)
            dfr = dx;
        else if (in->fkind == FREQ_RAD)
            dfr = dx / (2 * kPi);
        else
            dfr = dx * in->speed_factor / in->lam;
        w->dom[i] = 2 * kPi * dfr;
        w->dV[i] = in->fkind == FREQ_SPEED ? dx * in->speed_factor
                   : in->has_speed         ? 0
                   : in->lam > 0           ? dfr * in->lam
                                           : 0;
        double da = in->amp.par == ip ? (in->amp.neg ? -1.0 : 1.0) : 0.0;
        w->dA[i] = da * exc + (ip == v->exc_par ? vref_eval(&in->amp, p) : 0);
    }
    for (int gi = 0; gi < w->ngroup; gi++) {
        const vgrp *gr = &w->grp[gi];
        if (gr->input < 0)
            continue;
        const int i = gr->input;
        const vinput *in = &w->in[i];
        const velem *e = &w->el[gr->lead];
        double dtau = in->V > 0 ? -e->road_tau * w->dV[i] / in->V : 0;
        w->gdph[gi] = -w->dom[i] * e->road_tau - in->omega * dtau;
    }
    w->rates_ip = ip;
}

/* col = d/dp_ip f(t(p), u, p) with dt/dp = dtdp, for a parameter of input_only_par: only the
 * inputs move, so only the road groups and the force inputs contribute, through the rates of
 * their deflections and forces times the laws' stiffness and damping at (t, u). */
static int sys_dpar(double t, double dtdp, const double *u, const double *p, int ip, double *col,
                    void *ctx)
{
    const rc_vehicle *v = ctx;
    rc_vehicle_work *w = v->w;
    if (!prepared_at(v, w, p) && rc_veh_prepare(v, w, p))
        return 1;
    const int nq = v->nq;
    const double *q = u, *qd = u + nq;
    memset(col, 0, sizeof(double) * (size_t)v->n);
    if (w->rates_ip != ip)
        input_rates(v, w, p, ip);
    dcol_force_inputs(v, w, t, dtdp, col + nq);
    road_memo rm = {NULL, 0, 0, 0, 0};
    for (int gi = 0; gi < w->ngroup; gi++) {
        const vgrp *gr = &w->grp[gi];
        if (gr->input < 0)
            continue;
        double s, sd, Fst = 0, Fvt = 0;
        group_kinematics(w, gr, q, qd, t, 1, 1, &rm, &s, &sd);
        if (gr->maxwell)
            ;
        else if (v->linear)
            linear_members(w, gr, s, sd, &Fst, &Fvt, 0);
        else
            law_members(w, gr, s, sd, &Fst, &Fvt, 1, 0);
        dcol_road_group(v, w, gi, t, dtdp, &rm, Fst, Fvt, col);
    }
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * the system
 * ------------------------------------------------------------------------------------------- */
static int sys_rhs(double t, const double *u, const double *p, double *f, double *dfdu,
                   double *dfdp, void *ctx)
{
    (void)dfdp;
    const rc_vehicle *v = ctx;
    if (!prepared_at(v, v->w, p) && rc_veh_prepare(v, v->w, p))
        return 1;
    eval_core(v, v->w, t, u, f, dfdu, MODE_INPUTS | (v->linear ? MODE_LINEAR : 0), NULL);
    return 0;
}

/* rc_rhs_dpar_fn: f, df/du and sys_dpar's column in one evaluation of the laws. */
static int sys_rhs_dpar(double t, double dtdp, const double *u, const double *p, int ip,
                        double *f, double *dfdu, double *col, void *ctx)
{
    const rc_vehicle *v = ctx;
    rc_vehicle_work *w = v->w;
    if (!prepared_at(v, w, p) && rc_veh_prepare(v, w, p))
        return 1;
    if (w->rates_ip != ip)
        input_rates(v, w, p, ip);
    vdcol dc = {dtdp, col};
    eval_core(v, w, t, u, f, dfdu, MODE_INPUTS | (v->linear ? MODE_LINEAR : 0), &dc);
    return 0;
}

static int sys_period(const double *p, double *T, void *ctx)
{
    const rc_vehicle *v = ctx;
    const vinput *in = &v->in[0];
    double x = vref_eval(&in->freq, p), fr;
    if (in->fkind == FREQ_HZ)
        fr = x;
    else if (in->fkind == FREQ_RAD)
        fr = x / (2 * kPi);
    else
        fr = x * in->speed_factor / vref_eval(&in->wavelength, p);
    if (!(fr > 0) || !isfinite(fr))
        return 1;
    *T = 1 / fr;
    return 0;
}

/* The force of element k at its group's deflection and rate w->gs, w->gsd (outputs_core with
 * the group marked): the value eval_core's full evaluation puts into w->Fe,
 * by the same operations (its law alone; the other members of the group are not evaluated). */
static double element_force(const rc_vehicle *v, const rc_vehicle_work *w, int k, const double *u)
{
    const velem *e = &w->el[k];
    int g = w->egrp[k];
    double s = w->gs[g], sd = w->gsd[g];
    if (e->maxwell)
        return e->sc * (e->ks * u[2 * v->nq + e->state]);
    if (v->linear) {
        double F = e->F0 + e->Ks * (s - e->s0) + e->Kv * sd;
        return F * e->sc;
    }
    const vmem *m = &w->mem[w->emem[k]];
    double F, Fs, Fv;
    member_law(m, s, sd, &F, &Fs, &Fv);
    return F * m->sc;
}

/* Outputs sel[0..nsel-1] (sel NULL: all v->no of them) of state u at time t into y[sel[i]], w
 * prepared: displacements and velocities from u alone; a deflection from its group's
 * kinematics; a force from its element's law alone; an acceleration from the velocity part of
 * the right-hand side restricted to the groups acting on the output's coordinates (w->oacc).
 * Each value is bit for bit the one of the whole right-hand side: every entry an output reads
 * gets the same operations in the same order, and a group left out writes none of them. */
static void outputs_eval(const rc_vehicle *v, rc_vehicle_work *w, double t, const double *u,
                         const int *sel, int nsel, double *y)
{
    int ng = w->ngroup, nq = v->nq, acc = w->all_acc, kin = w->all_kin;
    if (sel)
        mark_groups(v, w, sel, nsel, w->gmark, &acc, &kin);
    else
        memcpy(w->gmark, w->gall, (size_t)ng);
    if (acc || kin)
        outputs_core(v, w, t, u, w->ftmp, acc);
    const double *src[3] = {u, u + nq, w->ftmp + nq};
    for (int a = 0; a < nsel; a++) {
        int k = sel ? sel[a] : a;
        const voutput *o = &w->out[k];
        if (o->quantity == OUT_DEFL) {
            y[k] = w->gs[w->egrp[o->elem]];
        } else if (o->quantity == OUT_FORCE) {
            y[k] = w->gmark[w->egrp[o->elem]] & GRP_FULL ? w->Fe[o->elem]
                                                         : element_force(v, w, o->elem, u);
        } else {
            const double *x = src[o->quantity];
            double acc_k = 0;
            for (int j = 0; j < o->gv.nz; j++)
                acc_k += o->gv.g[j] * x[o->gv.i[j]];
            y[k] = acc_k;
        }
    }
}

static int sys_outputs(double t, const double *u, const double *p, double *y, void *ctx)
{
    const rc_vehicle *v = ctx;
    if (!prepared_at(v, v->w, p) && rc_veh_prepare(v, v->w, p))
        return 1;
    outputs_eval(v, v->w, t, u, NULL, v->no, y);
    return 0;
}

static int sys_outputs_select(double t, const double *u, const double *p, const int *sel, int nsel,
                              double *y, void *ctx)
{
    const rc_vehicle *v = ctx;
    if (!prepared_at(v, v->w, p) && rc_veh_prepare(v, v->w, p))
        return 1;
    outputs_eval(v, v->w, t, u, sel, nsel, y);
    return 0;
}

/* The columns of [output] measures (models.md §7): crest(NAME) and vdv(NAME) of the ISO 2631-1
 * weighted signal, cc(NAME) the EN 12299 continuous comfort (Wb vertical, Wd horizontal),
 * wz(NAME) Sperling's index (acceleration converted to cm/s^2). */
static int add_measures(rc_system *s, const voutput *o, int k)
{
    rc_response_fn iso = o->weighting == W_K ? rc_iso2631_wk_response : rc_iso2631_wd_response;
    rc_response_fn en = o->vertical ? rc_iso2631_wb_response : rc_iso2631_wd_response;
    rc_response_fn sp = o->vertical ? rc_sperling_vertical : rc_sperling_lateral;
    static const struct {
        unsigned flag;
        rc_measure_kind kind;
        const char *fmt, *unit;
    } tab[] = {{M_CREST, RC_MEASURE_CREST, "crest(%s)", ""},
               {M_VDV, RC_MEASURE_VDV, "vdv(%s)", "m/s^1.75"},
               {M_CC, RC_MEASURE_RMS, "cc(%s)", "m/s^2"},
               {M_WZ, RC_MEASURE_SPERLING, "wz(%s)", ""}};
    for (size_t t = 0; t < sizeof tab / sizeof tab[0]; t++) {
        if (!(o->measures & tab[t].flag))
            continue;
        char name[300];
        snprintf(name, sizeof name, tab[t].fmt, o->name);
        rc_response_fn w = tab[t].flag == M_CC ? en : tab[t].flag == M_WZ ? sp : iso;
        double param = tab[t].flag == M_VDV ? o->vdv_time : tab[t].flag == M_WZ ? 100.0 : 0.0;
        int st = rc_system_add_measure(s, tab[t].kind, name, tab[t].unit, param, 1, &k, &w, NULL);
        if (st)
            return st;
    }
    return 0;
}

/* nmv(NAME) = 6 sqrt(Cc_x^2 + Cc_y^2 + Cc_z^2) of [comfort NAME] (EN 12299's simplified
 * method with the 95th percentiles of a periodic steady state, which equal its rms). */
static int add_comfort_index(rc_system *s, const vcomfort *c)
{
    int out[3], n = 0;
    rc_response_fn w[3];
    for (int d = 0; d < 3; d++)
        if (c->out[d] >= 0) {
            out[n] = c->out[d];
            w[n++] = d == 2 ? rc_iso2631_wb_response : rc_iso2631_wd_response;
        }
    char name[300];
    snprintf(name, sizeof name, "nmv(%s)", c->name);
    return rc_system_add_measure(s, RC_MEASURE_RSS, name, "", 6.0, n, out, w, NULL);
}

static int build_system(rc_vehicle *v, rc_error *err)
{
    rc_system *s = v->sys;
    rc_system_set_name(s, v->name);
    rc_system_set_time_unit(s, "s");
    rc_system_set_rhs(s, sys_rhs, RC_DERIV_DFDU);
    rc_system_set_context(s, v, NULL);
    if (v->forced) {
        int np = rc_system_npar(s);
        unsigned char *which = rc_calloc((size_t)np + 1, 1);
        if (!which)
            return RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        for (int ip = 0; ip < np; ip++)
            which[ip] = (unsigned char)input_only_par(v, ip);
        int st = rc_system_set_dpar(s, sys_dpar, which);
        free(which);
        if (!st)
            st = rc_system_set_rhs_dpar(s, sys_rhs_dpar);
        if (st)
            return rc_error_copy(err, (const rc_error *)s);
    }
    char buf[600];
    int nq = v->nq;
    for (int i = 0; i < nq; i++) {
        const vbody *b = &v->b[v->coord_body[i]];
        char fdn[64];
        const char *bn = b->name, *dn = fdn;
        if (b->flex)
            rc_veh_flex_coord_name(b, i - b->first, fdn, sizeof fdn);
        else
            dn = rc_dof_name(v->coord_dof[i]);
        snprintf(buf, sizeof buf, "%s.%s", bn, dn);
        rc_system_set_state_name(s, i, buf);
        snprintf(buf, sizeof buf, "%s.v%s", bn, dn);
        rc_system_set_state_name(s, nq + i, buf);
    }
    for (int k = 0; k < v->ne; k++)
        if (v->e[k].maxwell) {
            snprintf(buf, sizeof buf, "%s.e", v->e[k].name);
            rc_system_set_state_name(s, 2 * nq + v->e[k].state, buf);
        }
    if (v->forced)
        rc_system_set_forcing_period(s, sys_period);
    rc_system_set_excitation_par(s, v->exc_par);
    if (v->no > 0) {
        v->out_names = rc_calloc((size_t)v->no, sizeof(char *));
        if (!v->out_names)
            return RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        for (int k = 0; k < v->no; k++)
            v->out_names[k] = v->out[k].name;
        if (rc_system_set_outputs(s, v->no, (const char *const *)v->out_names, sys_outputs))
            return RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        rc_system_set_output_select(s, sys_outputs_select);
        for (int k = 0; k < v->no; k++) {
            const voutput *o = &v->out[k];
            int rot = o->body >= 0 ? o->dir.kind == DIR_ROT : v->e[o->elem].dir.kind == DIR_ROT;
            static const char *const tu[5] = {"m", "m/s", "m/s^2", "m", "N"};
            static const char *const ru[5] = {"rad", "rad/s", "rad/s^2", "rad", "N m"};
            rc_system_set_output_unit(s, k, rot ? ru[o->quantity] : tu[o->quantity]);
            if (o->weighting == W_K)
                rc_system_set_output_weight(s, k, rc_iso2631_wk, NULL);
            else if (o->weighting == W_D)
                rc_system_set_output_weight(s, k, rc_iso2631_wd, NULL);
        }
        for (int k = 0; k < v->no; k++)
            if (add_measures(s, &v->out[k], k))
                return rc_error_copy(err, (const rc_error *)s);
        for (int k = 0; k < v->ncf; k++)
            if (add_comfort_index(s, &v->cf[k]))
                return rc_error_copy(err, (const rc_error *)s);
    }
    return RC_OK;
}

static void mark(rc_vehicle *v, const vref *r, int count)
{
    for (int k = 0; k < count; k++)
        if (r[k].par >= 0)
            v->geo_par[r[k].par] = 1;
}

static void mark_geometry(rc_vehicle *v)
{
    for (int b = 0; b < v->nb; b++) {
        mark(v, &v->b[b].mass, 1);
        mark(v, v->b[b].cg, 3);
        mark(v, v->b[b].I, 6);
    }
    for (int k = 0; k < v->ne; k++) {
        mark(v, v->e[k].pa, 3);
        mark(v, v->e[k].pb, 3);
        mark(v, v->e[k].dir.c, 3);
    }
    for (int i = 0; i < v->ni; i++) {
        mark(v, v->in[i].pt, 3);
        mark(v, v->in[i].dir.c, 3);
    }
    for (int k = 0; k < v->no; k++) {
        mark(v, v->out[k].pt, 3);
        mark(v, v->out[k].dir.c, 3);
    }
}

int rc_vehicle_is_vehicle_file(const rc_conf *conf)
{
    return conf && rc_conf_count(conf, "body") + rc_conf_count(conf, "flexbody") > 0;
}

rc_vehicle *rc_vehicle_load(rc_conf *conf, int linear, rc_error *err)
{
    return rc_vehicle_load_progress(conf, linear, NULL, NULL, err);
}

rc_vehicle *rc_vehicle_load_progress(rc_conf *conf, int linear, rc_vehicle_progress_fn fn,
                                     void *ctx, rc_error *err)
{
    rc_vehicle *v = rc_calloc(1, sizeof *v);
    if (!v) {
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    v->prog = fn;
    v->pctx = ctx;
    v->linear = linear ? 1 : 0;
    v->path = rc_strdup(conf->path);
    if (rc_veh_read(v, conf, err) || build_system(v, err)) {
        rc_vehicle_free(v);
        return NULL;
    }
    for (int b = 0; b < v->nb; b++)
        v->nflex += v->b[b].flex != NULL;
    for (int i = 0; i < v->ni; i++)
        v->nforce += v->in[i].type == INPUT_FORCE;
    v->geo_par = rc_calloc((size_t)v->npar + 1, 1);
    v->w = v->geo_par ? rc_vehicle_work_create(v) : NULL;
    if (!v->w) {
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        rc_vehicle_free(v);
        return NULL;
    }
    mark_geometry(v);
    /* the starting parameters must give a valid model (and, if needed, an equilibrium) */
    double *p = rc_calloc((size_t)v->npar + 1, sizeof(double));
    if (!p) {
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        rc_vehicle_free(v);
        return NULL;
    }
    rc_system_get_pars(v->sys, p);
    int st = rc_veh_prepare(v, v->w, p);
    free(p);
    if (st) {
        RC_ERR(err, RC_ERR_CONFIG, "%s:1: at the starting parameters: %s", conf->path,
               rc_errmsg(v->w));
        rc_vehicle_free(v);
        return NULL;
    }
    return v;
}

void rc_vehicle_free(rc_vehicle *v)
{
    if (!v)
        return;
    rc_vehicle_work_free(v->w);
    rc_system_free(v->sys);
    for (int i = 0; i < v->nb; i++) {
        free(v->b[i].name);
        rc_veh_flex_free(v->b[i].flex);
    }
    for (int i = 0; i < v->ne; i++) {
        free(v->e[i].name);
        free(v->e[i].coef);
    }
    for (int i = 0; i < v->ni; i++) {
        free(v->in[i].name);
        free(v->in[i].ha);
        free(v->in[i].hp);
    }
    for (int i = 0; i < v->no; i++)
        free(v->out[i].name);
    for (int i = 0; i < v->ncf; i++)
        free(v->cf[i].name);
    free(v->cf);
    free(v->b);
    free(v->e);
    free(v->in);
    free(v->out);
    free(v->out_names);
    for (int k = 0; k < v->nrules; k++)
        free(v->rules[k].where);
    free(v->rules);
    free(v->coord_body);
    free(v->coord_dof);
    free(v->geo_par);
    free(v->name);
    free(v->path);
    free(v);
}

rc_system *rc_vehicle_system(rc_vehicle *v)
{
    return v ? v->sys : NULL;
}
const char *rc_vehicle_name(const rc_vehicle *v)
{
    return v ? v->name : "";
}

int rc_vehicle_check_parameters(const rc_vehicle *v, const double *p, rc_error *err)
{
    for (int k = 0; k < v->nrules; k++) {
        const vrule *rule = &v->rules[k];
        double val = vref_eval(&rule->x, p);
        if (rule->strict ? val > 0 : val >= 0)
            continue;
        return RC_ERR(err, RC_ERR_CONFIG, "%s = %g must be %s (parameter %s = %g)", rule->where,
                      val, rule->strict ? "positive" : "non-negative",
                      rc_system_par_name(v->sys, rule->x.par), p[rule->x.par]);
    }
    return RC_OK;
}

const char *rc_vehicle_failure(const rc_vehicle *v)
{
    return v && v->w ? rc_errmsg(v->w) : "";
}
int rc_vehicle_is_linear(const rc_vehicle *v)
{
    return v ? v->linear : 0;
}
int rc_vehicle_nq(const rc_vehicle *v)
{
    return v ? v->nq : 0;
}
int rc_vehicle_nmaxwell(const rc_vehicle *v)
{
    return v ? v->nm : 0;
}
int rc_vehicle_nbodies(const rc_vehicle *v)
{
    return v ? v->nb : 0;
}
const char *rc_vehicle_body_name(const rc_vehicle *v, int b)
{
    return v && b >= 0 && b < v->nb ? v->b[b].name : "";
}
int rc_vehicle_coord_body(const rc_vehicle *v, int i)
{
    return v && i >= 0 && i < v->nq ? v->coord_body[i] : -1;
}
int rc_vehicle_coord_dof(const rc_vehicle *v, int i)
{
    return v && i >= 0 && i < v->nq ? v->coord_dof[i] : -1;
}
int rc_vehicle_coord_index(const rc_vehicle *v, int b, int dof)
{
    if (!v || b < 0 || b >= v->nb || dof < 0 || dof >= RC_DOF_COUNT)
        return -1;
    return v->b[b].coord[dof];
}

const char *rc_vehicle_maxwell_name(const rc_vehicle *v, int m)
{
    if (v)
        for (int k = 0; k < v->ne; k++)
            if (v->e[k].maxwell && v->e[k].state == m)
                return v->e[k].name;
    return "";
}

/* ---------------------------------------------------------------------------------------------
 * elements by name and their laws (damper tests for model fitting)
 * ------------------------------------------------------------------------------------------- */
int rc_vehicle_nelements(const rc_vehicle *v)
{
    return v ? v->ne : 0;
}

const char *rc_vehicle_element_name(const rc_vehicle *v, int e)
{
    return v && e >= 0 && e < v->ne ? v->e[e].name : "";
}

int rc_vehicle_find_element(const rc_vehicle *v, const char *name)
{
    if (v && name)
        for (int k = 0; k < v->ne; k++)
            if (!rc_strcasecmp(v->e[k].name, name))
                return k;
    return -1;
}

unsigned rc_vehicle_element_depends(const rc_vehicle *v, int e)
{
    return v && e >= 0 && e < v->ne ? v->e[e].law->depends : 0;
}

int rc_vehicle_element_force(const rc_vehicle *v, rc_vehicle_work *w, int e, const double *p,
                             double s, double sdot, double *F)
{
    if (!v || !w || !p || !F || e < 0 || e >= v->ne)
        return RC_ERR_ARG;
    if (rc_veh_prepare(v, w, p))
        return 1;
    const velem *el = &w->el[e];
    double f, fs, fv;
    el->law->eval(s, sdot, el->c, &f, &fs, &fv);
    *F = el->sc * f;
    if (!isfinite(*F))
        return prep_fail(w, "element '%s': the force is not finite", el->name);
    return 0;
}
