/* model/vehicle — private structures shared by the reader, the assembly and the outputs. */
#ifndef RC_MODEL_VEHICLE_IMPL_H
#define RC_MODEL_VEHICLE_IMPL_H

#include "vehicle.h"

/* A numeric value: a constant, or (minus) a parameter. */
typedef struct vref {
    double val;
    int par; /* -1: constant */
    int neg;
} vref;

static inline double vref_eval(const vref *r, const double *p)
{
    if (r->par < 0)
        return r->val;
    return r->neg ? -p[r->par] : p[r->par];
}

enum { END_BODY, END_GROUND, END_ROAD };
enum { DIR_TRANS, DIR_ROT };
enum { FREQ_HZ, FREQ_RAD, FREQ_SPEED };
enum { PROF_SINE, PROF_HARMONICS, PROF_TABLE };
enum { INPUT_ROAD, INPUT_FORCE };
enum { OUT_DISP, OUT_VEL, OUT_ACC, OUT_DEFL, OUT_FORCE };
enum { W_NONE, W_K, W_D };
/* comfort measures of an acceleration output ([output] measures = ...) */
enum { M_CREST = 1u << 0, M_VDV = 1u << 1, M_CC = 1u << 2, M_WZ = 1u << 3 };

/* A direction: translational or rotational, three components (normalized when prepared). */
typedef struct vdir {
    int kind;
    vref c[3];
} vdir;

/* A flexible body (vehicle_flex.c): its coordinates are the amplitudes of s modes of the
 * Craig–Bampton reduced model (M-normalized: unit modal mass), so M = I and K = diag(om2). */
typedef struct vflex {
    int s, nb, nbi;    /* kept modes; DOF rows: the nbi interface DOFs, then output-only DOFs */
    int *bnode, *bdir; /* node and direction (1..6) of DOF row j */
    double *phi;       /* nb x s: displacements of each row's DOF in each kept mode */
    double *om2;       /* s: (2 pi f)^2, exactly 0 for the rigid-body modes */
    double *C;         /* s x s: modal damping V' C_r V */
} vflex;

typedef struct vbody {
    char *name;
    int line;
    vflex *flex;             /* NULL: a rigid body ([body]); else a [flexbody] */
    vref mass, cg[3], I[6];  /* Ixx Iyy Izz Ixy Ixz Iyz */
    int coord[RC_DOF_COUNT]; /* coordinate index or -1 */
    int ncoord, first;       /* active coordinates are first .. first+ncoord-1 */
} vbody;

/* Sparse kinematic vector: coordinates and values, over the two ends of an element (a rigid end
 * has at most 6 entries, a flexbody end one per kept mode). Each workspace allocates its own
 * arrays with rc_veh_gvec_cap(v) entries. */
typedef struct gvec {
    int nz;
    int *i;
    double *g; /* ds/dq_i */
    double *h; /* (M^-1 g)_i over the same coordinates */
} gvec;

typedef struct velem {
    char *name;
    int line;
    const rc_law_type *law; /* for Maxwell elements: the damper law */
    int maxwell;
    int ncoef;
    vref *coef;      /* ncoef refs (tables: counts are constants stored as refs too) */
    vref kser;       /* Maxwell series stiffness */
    vref scale;      /* 1 unless scale = PARAM */
    int from;        /* body */
    int to_kind, to; /* END_*, body or input index */
    /* FE node of a flexbody end (from, to), else -1 */
    int node_a, node_b;
    vref pa[3], pb[3];
    vdir dir;
    int state; /* Maxwell: state index of e */
    /* prepared at the current parameters */
    double *c; /* resolved coefficients (ncoef) */
    gvec gv;
    double road_c;          /* n . d_input (road ends) */
    double road_x, road_y;  /* position of the road end */
    double road_ph;         /* phase offset of the road signal at this element */
    double road_tau;        /* its delay behind the input's reference point, s */
    double sc, ks;          /* scale and series stiffness */
    double s0, F0, Ks, Kv;  /* static deflection and the law's Taylor coefficients there */
    double e0, phi0, dphi0; /* Maxwell: static bushing deflection, damper inverse there */
} velem;

typedef struct vinput {
    char *name;
    int line;
    int type;
    int prof;
    int fkind;
    vref freq;           /* Hz, rad/s, or speed (FREQ_SPEED) */
    double speed_factor; /* to m/s */
    vref wavelength;
    int has_wavelength;
    vref speed; /* speed for the delays when the frequency is given (has_speed) */
    int has_speed;
    vref amp, phase, phase_right, xref;
    double phase_scale, phase_right_scale; /* to radians (1, or pi/180 for _deg keys) */
    int has_xref, has_phase_right;
    int nh;        /* harmonics / table points */
    vref *ha, *hp; /* harmonics: amplitudes, phases; table: positions, heights */
    vref smooth;
    vdir dir; /* road: direction of the road displacement; force: direction */
    int body; /* force input */
    int node; /* FE node on a flexbody, else -1 */
    vref pt[3];
    int freq_line;
    /* prepared */
    double omega, V, A, ph, lam, sw;
    double *hva, *hvp; /* resolved harmonics (amplitudes, phases) or table (positions,
                          heights) */
    gvec gv;           /* force input: generalized force direction */
} vinput;

typedef struct voutput {
    char *name;
    int line;
    int quantity;
    int body, elem;
    int node; /* FE node on a flexbody, else -1 */
    vref pt[3];
    vdir dir;
    int weighting;
    unsigned measures; /* M_* flags */
    double vdv_time;   /* exposure of the VDV, s */
    int vertical;      /* translational and mostly along z */
    gvec gv; /* prepared kinematic vector of the point (no M^-1 part used) */
} voutput;

/* The evaluation's view of a group of elements in parallel (see rc_vehicle_work): built with
 * the groups at each change of the geometry, its parameter-dependent fields (road phase,
 * members' scales) refreshed at each change of the parameters, so that the element loop reads
 * two small contiguous tables instead of the element records. */
typedef struct vgrp {
    int nz;                 /* entries of the kinematic vector */
    const int *i;           /* the first member's kinematic vector (its gvec's arrays): */
    const double *g, *h;    /* coordinates, ds/dq and M^-1 g */
    int m0, m1;             /* members m0 .. m1-1 of the member table */
    int input;              /* the road input of a road end; -1 without one */
    int maxwell;            /* a Maxwell element (always a group of one) */
    int lead;               /* element index of the first member */
    double road_c, road_ph; /* the first member's */
} vgrp;

typedef struct vmem {
    int law;               /* LAW_* (vehicle_laws_impl.h), -1: call lt->eval */
    int k;                 /* element index */
    const rc_law_type *lt; /* the law's descriptor */
    const double *c;       /* resolved coefficients (the element's array) */
    double sc;             /* scale */
} vmem;

struct rc_vehicle_work {
    rc_error err;
    const rc_vehicle *v;
    double *pc; /* parameters the prepared data belong to */
    int prepared, have_eq, geo_done;
    double g;                    /* gravitational acceleration at pc */
    double *pe;                  /* parameters with excitation off (equilibrium) */
    double *u, *f, *J, *du, *Jt; /* Newton workspace */
    int *ipiv;
    double *q0;         /* static equilibrium state */
    double *ftmp;       /* outputs: accelerations */
    double *rho, *rhod; /* road signal per element (value, rate) */
    double *Fe;         /* element forces of the groups the outputs evaluated (outputs_core) */
    /* the total parameter derivative (sys_dpar): d omega/dp, dA/dp, dV/dp per input and the
     * rate of each road group's phase, gdph[g], for parameter rates_ip at pc (-1: none yet) */
    double *dom, *dA, *dV, *gdph;
    int rates_ip;
    /* element data prepared at pc; separate copies per workspace */
    velem *el;
    vinput *in;
    voutput *out;
    double *Minv; /* per body 6x6 blocks (active part) */
    /* elements with the same kinematic vector (same ends, points and direction) share one
     * deflection and one Jacobian update: gstart[g] .. gstart[g+1]-1 index gmem */
    int ngroup;
    int *gstart, *gmem, *glead;
    vgrp *grp; /* ngroup groups in evaluation order */
    vmem *mem; /* their members, gmem's order */
    /* the outputs' evaluation of a selection (sys_outputs_select), built with the groups:
     * egrp[k], emem[k] the group and member-table index of element k; oacc[o * (ne + 1) + g]
     * 1 when group g acts on a coordinate of acceleration output o (every group when the model
     * has a flexible body); gall[g] the marks of the selection of every output (GRP_* of
     * vehicle.c), all_acc and all_kin whether it has an acceleration and a deflection or
     * force; per evaluation gmark[g] and the group's deflection and rate gs[g], gsd[g] */
    int *egrp, *emem, all_acc, all_kin;
    unsigned char *oacc, *gmark, *gall;
    double *gs, *gsd;
};

/* A sign condition on a value the file gives by a parameter (mass = m, smooth = w_stop): the
 * reader checks it at the file's values, rc_vehicle_check_parameters at any others. */
typedef struct vrule {
    vref x;
    int strict;  /* 1: > 0, 0: >= 0 */
    char *where; /* "file:line: [type name]: key" */
} vrule;

/* [comfort NAME]: the EN 12299 comfort index N_MV of three floor accelerations */
typedef struct vcomfort {
    char *name;
    int out[3]; /* x, y, z outputs, -1 when absent */
} vcomfort;

struct rc_vehicle {
    rc_error err;
    rc_vehicle_progress_fn prog; /* progress of flexbody reductions while loading, or NULL */
    void *pctx;
    char *name;
    char *path;
    int linear;
    int gravity;
    double g;
    vref gref;
    int npar, exc_par;
    int nb, ne, ni, no;
    vbody *b;
    velem *e;
    vinput *in;
    voutput *out;
    vcomfort *cf;
    int ncf;
    int nq, nm, n;
    int nflex;  /* flexbodies among the bodies */
    int nforce; /* force inputs among the inputs */
    int *coord_body, *coord_dof;
    int forced;
    unsigned char *geo_par; /* parameters the geometry (masses, points, directions) uses */
    rc_system *sys;
    rc_vehicle_work *w; /* the system's workspace */
    char **out_names;
    vrule *rules;
    int nrules;
};

/* reader (vehicle_read.c): fills the definition and creates v->sys with the parameters */
int rc_veh_read(rc_vehicle *v, rc_conf *conf, rc_error *err);
/* flexbodies (vehicle_flex.c) */
/* Reads [flexbody NAME] section s and reduces it into b->flex (b->ncoord = its size). */
int rc_veh_flex_read(const rc_vehicle *v, rc_conf *c, rc_conf_sec *s, vbody *b, rc_error *err);
void rc_veh_flex_free(vflex *f);
/* Splits "NAME:NODE": 1 with the node, 0 without a colon (name = tok), -1 malformed. */
int rc_veh_flex_split(const char *tok, char *name, size_t len, int *node);
/* 1 when node has a DOF row: an interface row, or with any = 1 an output-only row too. */
int rc_veh_flex_has_node(const vflex *f, int node, int any);
/* 1 when the node has a DOF along n (rot: rotations) in the interface. */
int rc_veh_flex_moves(const vbody *b, int node, const double *n, int rot);
/* Kinematic entries of a flexbody end at an interface node (h = g: unit modal masses). */
void rc_veh_flex_end(const vbody *b, int node, const double *n, int rot, double sign, gvec *gv);
/* Adds the internal forces -om2 x - C x' of every flexbody to fv (and their derivatives to J's
 * velocity rows). */
void rc_veh_flex_forces(const rc_vehicle *v, const double *q, const double *qd, double *fv,
                        double *J);
/* Adds the flexbodies' reduced M, C, K blocks (nq x nq; any may be NULL). */
void rc_veh_flex_matrices(const rc_vehicle *v, double *M, double *C, double *K);
/* "n12.z" or "mode3": the name of coordinate j of a flexbody. */
void rc_veh_flex_coord_name(const vbody *b, int j, char *buf, size_t len);
/* Entries a kinematic vector can need: two ends of max(6, largest flexbody) coordinates. */
int rc_veh_gvec_cap(const rc_vehicle *v);

/* assembly (vehicle.c) */
int rc_veh_prepare(const rc_vehicle *v, rc_vehicle_work *w, const double *p);

#endif
