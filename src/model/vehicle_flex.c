/* model/vehicle — flexible bodies ([flexbody NAME]): a finite-element model reduced by
 * Craig–Bampton (src/flex) whose reduced coordinates become the body's coordinates.
 *
 * The reduced coordinates are x = [x_B; eta]: the displacements of the interface DOFs and the
 * amplitudes of the kept fixed-interface modes. An element or output at interface node N
 * reads n . u_N from the node's x_B entries, so its kinematic vector has at most three (six
 * with rotations) entries on the flexbody. The reduced mass matrix is dense, so the element
 * forces on a flexbody are gathered as generalized forces (h = g) and multiplied by M_r^-1
 * once, after the internal forces -K_r x - C_r x' are added (rc_veh_flex_forces). */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../flex/flex.h"
#include "../la/la.h"
#include "cache_impl.h"
#include "vehicle_impl.h"

/* Returns the status of an rc_conf_error() call after copying its message into err. */
static int copied(rc_conf *c, rc_error *err, int status)
{
    rc_error_copy(err, &c->err);
    return status;
}

/* path relative to the constants file's directory */
static void file_path(const rc_conf *c, const char *name, char *buf, size_t len)
{
    const char *sl = strrchr(c->path, '/');
    if (name[0] == '/' || !sl)
        snprintf(buf, len, "%s", name);
    else
        snprintf(buf, len, "%.*s/%s", (int)(sl - c->path), c->path, name);
}

static int ends_with(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    return a >= b && !rc_strcasecmp(s + a - b, suf);
}

/* What a [flexbody] section asks for (the cache key is made of all of it). */
typedef struct flex_opts {
    char k[4096], m[4096], d[4096]; /* matrix files and DOF map, resolved */
    int mtx;                        /* Matrix Market instead of CalculiX */
    int *nodes, nn;                 /* interface */
    int *onodes, non;               /* output-only nodes (output_nodes), may be none */
    int modes;                      /* -1 when cutoff is given */
    double cutoff, zeta, fmax;      /* fmax 0: every mode */
} flex_opts;

static int read_files(rc_conf *c, rc_conf_sec *s, flex_opts *o, rc_error *err)
{
    const char *k = NULL, *m = NULL, *d = NULL;
    if (rc_conf_str(c, s, "stiffness", 1, &k, err) || rc_conf_str(c, s, "mass", 1, &m, err) ||
        rc_conf_str(c, s, "dofs", 1, &d, err))
        return RC_ERR_CONFIG;
    int mk = ends_with(k, ".mtx"), mm = ends_with(m, ".mtx");
    if (mk != mm)
        return copied(c, err,
                      rc_conf_error(c, s, rc_conf_get(s, "mass"), RC_ERR_CONFIG,
                                    "stiffness and mass must both be Matrix Market (.mtx) or "
                                    "both CalculiX files (stiffness = %s)",
                                    k));
    o->mtx = mk;
    file_path(c, k, o->k, sizeof o->k);
    file_path(c, m, o->m, sizeof o->m);
    file_path(c, d, o->d, sizeof o->d);
    return 0;
}

/* KEY = N1 N2 ...: positive integers. An absent key is an error when required, else
 * *nodes = NULL and *count = 0. */
static int read_nodes(rc_conf *c, rc_conf_sec *s, const char *key, int required, int **nodes,
                      int *count, rc_error *err)
{
    rc_conf_kv *kv = rc_conf_get(s, key);
    if (!kv && !required) {
        *nodes = NULL;
        *count = 0;
        return 0;
    }
    if (!kv) /* only interface is required */
        return copied(c, err,
                      rc_conf_error(c, s, NULL, RC_ERR_CONFIG,
                                    "missing key 'interface' (the FE nodes elements attach to)"));
    size_t len = strlen(kv->value);
    int *nd = malloc(sizeof(int) * (len / 2 + 2));
    double *x = malloc(sizeof(double) * (len / 2 + 2));
    int n = 0, st = nd && x ? 0 : RC_ERR(err, RC_ERR_NOMEM, "out of memory");
    if (!st)
        st = rc_conf_numlist(c, s, key, 1, x, (int)(len / 2 + 1), &n, err);
    for (int k = 0; !st && k < n; k++) {
        if (!(x[k] >= 1 && x[k] <= 2e9 && x[k] == floor(x[k])))
            st = copied(c, err,
                        rc_conf_error(c, s, kv, RC_ERR_CONFIG, "%s: '%g' is not a node number",
                                      key, x[k]));
        else
            nd[k] = (int)x[k];
    }
    if (!st && n == 0)
        st = copied(c, err, rc_conf_error(c, s, kv, RC_ERR_CONFIG, "%s: no nodes", key));
    free(x);
    if (st) {
        free(nd);
        return st;
    }
    *nodes = nd;
    *count = n;
    return 0;
}

static int read_numbers(rc_conf *c, rc_conf_sec *s, flex_opts *o, rc_error *err)
{
    rc_conf_kv *km = rc_conf_get(s, "modes"), *kc = rc_conf_get(s, "cutoff");
    if (!!km == !!kc)
        return copied(c, err,
                      rc_conf_error(c, s, km, RC_ERR_CONFIG,
                                    "give modes = N or cutoff = F (Hz), one of them"));
    o->modes = -1;
    if (km && rc_conf_int(c, s, "modes", 1, &o->modes, err))
        return RC_ERR_CONFIG;
    if (km && o->modes < 0)
        return copied(c, err,
                      rc_conf_error(c, s, km, RC_ERR_CONFIG, "modes = %d must be >= 0", o->modes));
    if (kc && rc_conf_num(c, s, "cutoff", 1, &o->cutoff, err))
        return RC_ERR_CONFIG;
    if (kc && !(o->cutoff > 0))
        return copied(
            c, err,
            rc_conf_error(c, s, kc, RC_ERR_CONFIG, "cutoff = %g Hz must be positive", o->cutoff));
    rc_conf_kv *kz = rc_conf_get(s, "damping"), *kf = rc_conf_get(s, "max_frequency");
    if (rc_conf_num(c, s, "damping", 0, &o->zeta, err) ||
        rc_conf_num(c, s, "max_frequency", 0, &o->fmax, err))
        return RC_ERR_CONFIG;
    if (!(o->zeta >= 0))
        return copied(c, err,
                      rc_conf_error(c, s, kz, RC_ERR_CONFIG, "damping = %g must be >= 0", o->zeta));
    if (kf && !(o->fmax > 0))
        return copied(c, err,
                      rc_conf_error(c, s, kf, RC_ERR_CONFIG,
                                    "max_frequency = %g Hz must be positive", o->fmax));
    return 0;
}

/* The FE DOFs of the output-only nodes, in node order then direction: their count, and when
 * idx is non-NULL their indexes in fe (node and direction in node[], dir[]). */
static int output_dofs(const rc_flex_fe *fe, const flex_opts *o, int *idx, int *node, int *dir)
{
    int n = 0;
    for (int k = 0; k < o->non; k++)
        for (int d = 1; d <= 6; d++) {
            int i = rc_flex_fe_find(fe, o->onodes[k], d);
            if (i < 0)
                continue;
            if (idx) {
                idx[n] = i;
                node[n] = o->onodes[k];
                dir[n] = d;
            }
            n++;
        }
    return n;
}

/* Rows nbi .. nb-1 of f->phi: the displacements of the output-only DOFs in each kept mode
 * (column k of V, in reduced coordinates, expanded to the whole mesh). */
static int output_rows(rc_flex *r, const rc_flex_fe *fe, const flex_opts *o, const double *V,
                       vflex *f, rc_error *err)
{
    int nout = f->nb - f->nbi, s0 = rc_flex_size(r);
    int *idx = malloc(sizeof(int) * (size_t)(nout + 1));
    double *u = malloc(sizeof(double) * (size_t)(rc_flex_fe_ndof(fe) + 1));
    if (!idx || !u) {
        free(idx);
        free(u);
        return RC_ERR(err, RC_ERR_NOMEM, "out of memory");
    }
    output_dofs(fe, o, idx, f->bnode + f->nbi, f->bdir + f->nbi);
    for (int k = 0; k < f->s; k++) {
        rc_flex_expand(r, V + (size_t)s0 * (size_t)k, u);
        for (int j = 0; j < nout; j++)
            f->phi[f->nbi + j + (size_t)f->nb * (size_t)k] = u[idx[j]];
    }
    free(idx);
    free(u);
    return 0;
}

/* The reduced model's own modes (of K_r, M_r, the body free) below fmax (all when fmax is 0)
 * become the flexbody's coordinates; the output-only nodes of o get rows of their own. */
static vflex *keep_modes(rc_flex *r, const rc_flex_fe *fe, const flex_opts *o, rc_error *err)
{
    const double fmax = o->fmax;
    const int s0 = rc_flex_size(r), nbi = rc_flex_nboundary(r);
    const int nb = nbi + output_dofs(fe, o, NULL, NULL, NULL);
    size_t ss = (size_t)s0 * (size_t)s0;
    double *hz = malloc(sizeof(double) * (size_t)s0), *V = malloc(sizeof(double) * ss);
    double *CV = malloc(sizeof(double) * ss);
    vflex *f = rc_calloc(1, sizeof *f);
    if (!hz || !V || !CV || !f) {
        free(hz);
        free(V);
        free(CV);
        free(f);
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
        return NULL;
    }
    int st = rc_flex_frequencies(r, hz, V);
    int nk = 0;
    while (!st && nk < s0 && (fmax <= 0 || hz[nk] <= fmax))
        nk++;
    if (!st) {
        f->s = nk;
        f->nb = nb;
        f->nbi = nbi;
        f->bnode = malloc(sizeof(int) * (size_t)(nb + 1));
        f->bdir = malloc(sizeof(int) * (size_t)(nb + 1));
        f->phi = malloc(sizeof(double) * ((size_t)nb * (size_t)nk + 1));
        f->om2 = malloc(sizeof(double) * ((size_t)nk + 1));
        f->C = malloc(sizeof(double) * ((size_t)nk * (size_t)nk + 1));
        if (!f->bnode || !f->bdir || !f->phi || !f->om2 || !f->C)
            st = RC_ERR(err, RC_ERR_NOMEM, "out of memory");
    } else {
        rc_error_copy(err, (const rc_error *)r);
    }
    if (!st) {
        for (int j = 0; j < nbi; j++)
            rc_flex_boundary_dof(r, j, &f->bnode[j], &f->bdir[j]);
        for (int k = 0; k < nk; k++) {
            f->om2[k] = pow(2 * M_PI * hz[k], 2);
            for (int j = 0; j < nbi; j++)
                f->phi[j + (size_t)nb * (size_t)k] = V[j + (size_t)s0 * (size_t)k];
        }
        st = output_rows(r, fe, o, V, f, err);
    }
    if (!st) {
        if (nk > 0) {
            rc_la_gemm('N', 'N', s0, nk, s0, 1, rc_flex_C(r), s0, V, s0, 0, CV, s0);
            rc_la_gemm('T', 'N', nk, nk, s0, 1, V, s0, CV, s0, 0, f->C, nk);
        }
    }
    free(hz);
    free(V);
    free(CV);
    if (st) {
        rc_veh_flex_free(f);
        return NULL;
    }
    return f;
}

/* ---------------------------------------------------------------------------------------------
 * cache: the kept modes, keyed by the files' contents and the section's numbers
 * ------------------------------------------------------------------------------------------- */
static const char kMagic[8] = "RCFLEX2";

/* The cache file of a key: in the per-user cache directory (cache_impl.h). Returns RC_OK, or
 * RC_ERR_CONFIG when no directory is configured (the reduction then goes uncached), or an
 * error for a directory that is not the user's alone. */
static int cache_path(uint64_t key, char *buf, size_t len, rc_error *err)
{
    char dir[4096];
    int st = rc_model_cache_dir(dir, sizeof dir, "reduced flexbodies", err);
    if (st)
        return st;
    snprintf(buf, len, "%s/flex-%016llx.bin", dir, (unsigned long long)key);
    return RC_OK;
}

static int cache_key(const flex_opts *o, uint64_t *key, rc_error *err)
{
    uint64_t h = 14695981039346656037ull;
    const char *files[3] = {o->k, o->m, o->d};
    for (int k = 0; k < 3; k++)
        if (rc_flex_hash_file(files[k], &h))
            return RC_ERR(err, RC_ERR_IO, "%s: cannot read: %s", files[k], strerror(errno));
    h = rc_flex_hash_bytes(h, kMagic, sizeof kMagic);
    h = rc_flex_hash_bytes(h, &o->mtx, sizeof o->mtx);
    h = rc_flex_hash_bytes(h, o->nodes, sizeof(int) * (size_t)o->nn);
    h = rc_flex_hash_bytes(h, &o->non, sizeof o->non);
    if (o->non)
        h = rc_flex_hash_bytes(h, o->onodes, sizeof(int) * (size_t)o->non);
    h = rc_flex_hash_bytes(h, &o->modes, sizeof o->modes);
    double x[3] = {o->cutoff, o->zeta, o->fmax};
    *key = rc_flex_hash_bytes(h, x, sizeof x);
    return 0;
}

static int io_all(FILE *f, void *p, size_t size, size_t n, int wr)
{
    return (wr ? fwrite(p, size, n, f) : fread(p, size, n, f)) == n ? 0 : -1;
}

/* Writes or reads (wr = 0, into a fresh f) the arrays of a vflex. */
static int cache_io(FILE *fp, vflex *f, int wr)
{
    size_t nb = (size_t)f->nb, s = (size_t)f->s;
    if (!wr) {
        f->bnode = malloc(sizeof(int) * (nb + 1));
        f->bdir = malloc(sizeof(int) * (nb + 1));
        f->phi = malloc(sizeof(double) * (nb * s + 1));
        f->om2 = malloc(sizeof(double) * (s + 1));
        f->C = malloc(sizeof(double) * (s * s + 1));
        if (!f->bnode || !f->bdir || !f->phi || !f->om2 || !f->C)
            return -1;
    }
    return io_all(fp, f->bnode, sizeof(int), nb, wr) || io_all(fp, f->bdir, sizeof(int), nb, wr) ||
           io_all(fp, f->phi, sizeof(double), nb * s, wr) ||
           io_all(fp, f->om2, sizeof(double), s, wr) || io_all(fp, f->C, sizeof(double), s * s, wr);
}

/* The cached modes, or NULL (no entry, or one that does not read back whole and finite).
 * A cache file that is not the user's alone is an error (*bad set, reason in err). */
static vflex *cache_load(const char *path, uint64_t key, int *bad, rc_error *err)
{
    char magic[8];
    *bad = 0;
    if (access(path, F_OK))
        return NULL;
    int fd = rc_model_cache_open(path, "the cached flexbody", err);
    FILE *fp = fd >= 0 ? fdopen(fd, "rb") : NULL;
    if (!fp) {
        if (fd >= 0)
            close(fd);
        *bad = 1;
        return NULL;
    }
    uint64_t k = 0;
    int dims[3];
    vflex *f = rc_calloc(1, sizeof *f);
    int ok = f && !io_all(fp, magic, 1, 8, 0) && !memcmp(magic, kMagic, 8) &&
             !io_all(fp, &k, sizeof k, 1, 0) && k == key && !io_all(fp, dims, sizeof(int), 3, 0) &&
             dims[0] >= 0 && dims[1] > 0 && dims[0] < 1 << 20 && dims[1] < 1 << 20 &&
             dims[2] > 0 && dims[2] <= dims[1];
    if (ok) {
        f->s = dims[0];
        f->nb = dims[1];
        f->nbi = dims[2];
        size_t nb = (size_t)f->nb, sm = (size_t)f->s;
        ok = !cache_io(fp, f, 0) && rc_all_finite(f->phi, nb * sm) && rc_all_finite(f->om2, sm) &&
             rc_all_finite(f->C, sm * sm);
    }
    fclose(fp);
    if (!ok) {
        rc_veh_flex_free(f);
        return NULL;
    }
    return f;
}

/* Stores the modes (written to a temporary file, then renamed). A cache that cannot be
 * written only costs the next load a reduction. */
static void cache_store(const char *path, uint64_t key, vflex *f)
{
    char tmp[8300];
    snprintf(tmp, sizeof tmp, "%s.%ld.tmp", path, (long)getpid());
    /* mode 0600 whatever the umask: a cache file others may write is refused when read */
    int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    FILE *fp = fd >= 0 ? fdopen(fd, "wb") : NULL;
    if (!fp && fd >= 0)
        close(fd);
    if (!fp)
        return;
    int dims[3] = {f->s, f->nb, f->nbi};
    int bad = io_all(fp, (void *)kMagic, 1, 8, 1) || io_all(fp, &key, sizeof key, 1, 1) ||
              io_all(fp, dims, sizeof(int), 3, 1) || cache_io(fp, f, 1);
    if (fclose(fp) || bad || rename(tmp, path))
        remove(tmp);
}

/* The reduction's progress handed to the vehicle's callback with the flexbody's name. */
typedef struct flex_progress {
    const rc_vehicle *v;
    const char *body;
} flex_progress;

static int flex_progress_cb(const char *stage, double done, void *ctx)
{
    const flex_progress *fp = ctx;
    return fp->v->prog(fp->body, stage, done, fp->v->pctx);
}

/* Reads the matrices and reduces them, reporting progress to v's callback if it has one. */
static vflex *reduce_files(const rc_vehicle *v, const char *body, rc_conf *c, rc_conf_sec *s,
                           const flex_opts *o, rc_error *err)
{
    flex_progress fp = {v, body};
    rc_flex_fe *fe = o->mtx ? rc_flex_fe_read_mtx(o->k, o->m, o->d, err)
                            : rc_flex_fe_read_ccx(o->k, o->m, o->d, err);
    if (!fe)
        return NULL;
    rc_flex *r = rc_flex_create(fe, o->nn, o->nodes);
    vflex *f = NULL;
    if (!r) {
        RC_ERR(err, RC_ERR_NOMEM, "out of memory");
    } else {
        if (o->modes >= 0)
            rc_flex_set_modes(r, o->modes);
        else
            rc_flex_set_cutoff(r, o->cutoff);
        rc_flex_set_damping(r, o->zeta);
        if (v->prog)
            rc_flex_set_progress(r, flex_progress_cb, &fp);
        if (rc_flex_reduce(r)) {
            char sn[300];
            RC_ERR(err, rc_errstatus(r), "%s:%d: %s: %s", c->path, s->line,
                   rc_conf_secname(s, sn, sizeof sn), rc_errmsg(r));
        } else {
            f = keep_modes(r, fe, o, err);
        }
    }
    rc_flex_free(r);
    rc_flex_fe_free(fe);
    return f;
}

int rc_veh_flex_read(const rc_vehicle *v, rc_conf *c, rc_conf_sec *s, vbody *b, rc_error *err)
{
    flex_opts o;
    memset(&o, 0, sizeof o);
    uint64_t key = 0;
    int st = read_files(c, s, &o, err);
    if (!st)
        st = read_nodes(c, s, "interface", 1, &o.nodes, &o.nn, err);
    if (!st)
        st = read_nodes(c, s, "output_nodes", 0, &o.onodes, &o.non, err);
    for (int i = 0; !st && i < o.non; i++)
        for (int j = 0; !st && j < o.nn; j++)
            if (o.onodes[i] == o.nodes[j])
                st = copied(c, err,
                            rc_conf_error(c, s, rc_conf_get(s, "output_nodes"), RC_ERR_CONFIG,
                                          "output_nodes: node %d is an interface node already",
                                          o.onodes[i]));
    if (!st)
        st = read_numbers(c, s, &o, err);
    if (!st)
        st = cache_key(&o, &key, err);
    char path[8192];
    int cached = 0, bad = 0;
    if (!st) {
        /* no cache directory configured: reduce every time; one not the user's: an error */
        st = cache_path(key, path, sizeof path, err);
        cached = st == RC_OK;
        if (st == RC_ERR_CONFIG)
            st = RC_OK;
    }
    if (!st && cached) {
        b->flex = cache_load(path, key, &bad, err);
        if (bad)
            st = err->status;
    }
    if (!st && !b->flex) {
        if ((b->flex = reduce_files(v, b->name, c, s, &o, err)) && cached)
            cache_store(path, key, b->flex);
        st = b->flex ? 0 : (err->status ? err->status : RC_ERR_CONFIG);
    }
    if (!st)
        b->ncoord = b->flex->s;
    free(o.nodes);
    free(o.onodes);
    return st;
}

void rc_veh_flex_free(vflex *f)
{
    if (!f)
        return;
    free(f->bnode);
    free(f->bdir);
    free(f->phi);
    free(f->om2);
    free(f->C);
    free(f);
}

int rc_veh_flex_split(const char *tok, char *name, size_t len, int *node)
{
    const char *colon = strrchr(tok, ':');
    *node = -1;
    if (!colon) {
        snprintf(name, len, "%s", tok);
        return 0;
    }
    char *end;
    long nd = strtol(colon + 1, &end, 10);
    while (*end == ' ' || *end == '\t')
        end++;
    if (end == colon + 1 || *end || nd < 1 || nd > 2000000000L)
        return -1;
    size_t n = (size_t)(colon - tok);
    while (n > 0 && (tok[n - 1] == ' ' || tok[n - 1] == '\t'))
        n--;
    snprintf(name, len, "%.*s", (int)n, tok);
    *node = (int)nd;
    return 1;
}

int rc_veh_flex_has_node(const vflex *f, int node, int any)
{
    for (int j = 0; j < (any ? f->nb : f->nbi); j++)
        if (f->bnode[j] == node)
            return 1;
    return 0;
}

/* Component of n along interface DOF j of the node (0 when j is not the node's or not of the
 * kind: translations 1..3, rotations 4..6). */
static double along(const vflex *f, int j, int node, const double *n, int rot)
{
    int d = f->bdir[j] - 1 - (rot ? 3 : 0);
    return f->bnode[j] == node && d >= 0 && d <= 2 ? n[d] : 0;
}

int rc_veh_flex_moves(const vbody *b, int node, const double *n, int rot)
{
    for (int j = 0; j < b->flex->nb; j++)
        if (along(b->flex, j, node, n, rot) != 0)
            return 1;
    return 0;
}

void rc_veh_flex_end(const vbody *b, int node, const double *n, int rot, double sign, gvec *gv)
{
    const vflex *f = b->flex;
    for (int k = 0; k < f->s; k++) {
        double g = 0;
        for (int j = 0; j < f->nb; j++)
            g += along(f, j, node, n, rot) * f->phi[j + (size_t)f->nb * (size_t)k];
        if (g == 0)
            continue;
        gv->i[gv->nz] = b->first + k;
        gv->g[gv->nz] = gv->h[gv->nz] = sign * g;
        gv->nz++;
    }
}

void rc_veh_flex_forces(const rc_vehicle *v, const double *q, const double *qd, double *fv,
                        double *J)
{
    const int nq = v->nq, n = v->n;
    for (int bi = 0; bi < v->nb; bi++) {
        const vflex *f = v->b[bi].flex;
        if (!f)
            continue;
        const int s = f->s, o = v->b[bi].first;
        for (int i = 0; i < s; i++) {
            double acc = f->om2[i] * q[o + i];
            for (int j = 0; j < s; j++)
                acc += f->C[i + (size_t)s * j] * qd[o + j];
            fv[o + i] -= acc;
        }
        if (!J)
            continue;
        for (int i = 0; i < s; i++) {
            J[nq + o + i + (size_t)n * (size_t)(o + i)] -= f->om2[i];
            for (int j = 0; j < s; j++)
                J[nq + o + i + (size_t)n * (size_t)(nq + o + j)] -= f->C[i + (size_t)s * j];
        }
    }
}

void rc_veh_flex_matrices(const rc_vehicle *v, double *M, double *C, double *K)
{
    const int nq = v->nq;
    for (int bi = 0; bi < v->nb; bi++) {
        const vflex *f = v->b[bi].flex;
        if (!f)
            continue;
        const int s = f->s, o = v->b[bi].first;
        for (int j = 0; j < s; j++) {
            size_t d = (size_t)(o + j) * (size_t)(nq + 1);
            if (M)
                M[d] += 1;
            if (K)
                K[d] += f->om2[j];
            for (int i = 0; C && i < s; i++)
                C[(size_t)(o + i) + (size_t)nq * (size_t)(o + j)] += f->C[i + (size_t)s * j];
        }
    }
}

double rc_vehicle_flex_mode_hz(const rc_vehicle *v, int body, int k)
{
    if (!v || body < 0 || body >= v->nb || !v->b[body].flex || k < 0 || k >= v->b[body].flex->s)
        return -1;
    return sqrt(v->b[body].flex->om2[k]) / (2 * M_PI);
}

void rc_veh_flex_coord_name(const vbody *b, int j, char *buf, size_t len)
{
    (void)b;
    snprintf(buf, len, "mode%d", j + 1);
}

int rc_veh_gvec_cap(const rc_vehicle *v)
{
    int m = 6;
    for (int bi = 0; bi < v->nb; bi++)
        if (v->b[bi].flex && v->b[bi].flex->s > m)
            m = v->b[bi].flex->s;
    return 2 * m;
}
