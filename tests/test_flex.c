/* Tests of flex: the matrix readers and their errors, and the Craig–Bampton reduction of
 * CalculiX models generated here (a free-free beam, a cantilever, a simply supported plate),
 * against CalculiX's own *FREQUENCY solution of the same mesh, against Euler–Bernoulli and
 * Kirchhoff plate values, and against the full static solution. Needs ccx (calculix-ccx). */
#include <sys/stat.h>

#include "flex_mesh.h"
#include "test_util.h"

#define OUT "tests/out/flex"

static const char *kMatrixStorage = "*FREQUENCY, SOLVER=MATRIXSTORAGE\n";

static void path_of(char *buf, size_t len, const char *job, const char *ext)
{
    snprintf(buf, len, "%s/%s.%s", OUT, job, ext);
}

/* Writes and runs the matrix deck JOB and the reference deck JOB_f (nfreq modes, shift 0). */
static void run_decks(const char *job, const fm_box *b, const char *bc, int nfreq)
{
    char inp[256], step[128], fjob[128];
    rc_mkdirs(OUT);
    path_of(inp, sizeof inp, job, "inp");
    assert_int_equal(fm_write(inp, b, bc, kMatrixStorage), 0);
    assert_int_equal(fm_ccx(OUT, job), 0);
    if (nfreq > 0) {
        snprintf(fjob, sizeof fjob, "%s_f", job);
        snprintf(step, sizeof step, "*FREQUENCY\n%d\n", nfreq);
        path_of(inp, sizeof inp, fjob, "inp");
        assert_int_equal(fm_write(inp, b, bc, step), 0);
        assert_int_equal(fm_ccx(OUT, fjob), 0);
    }
}

static rc_flex_fe *read_job(const char *job)
{
    char sti[256], mas[256], dof[256];
    path_of(sti, sizeof sti, job, "sti");
    path_of(mas, sizeof mas, job, "mas");
    path_of(dof, sizeof dof, job, "dof");
    rc_error err = {0};
    rc_flex_fe *fe = rc_flex_fe_read_ccx(sti, mas, dof, &err);
    if (!fe)
        fail_msg("%s", err.msg);
    return fe;
}

static int ccx_freqs(const char *job, double *hz, int max)
{
    char dat[256], fjob[128];
    snprintf(fjob, sizeof fjob, "%s_f", job);
    path_of(dat, sizeof dat, fjob, "dat");
    int n = fm_dat_freqs(dat, hz, max);
    assert_true(n > 0);
    return n;
}

/* Runs the decks of JOB and reads its matrices; ref (nfreq) gets CalculiX's frequencies. */
static rc_flex_fe *prepare(const char *job, const fm_box *b, const char *bc, int nfreq, double *ref)
{
    run_decks(job, b, bc, nfreq);
    if (nfreq > 0)
        assert_int_equal(ccx_freqs(job, ref, nfreq), nfreq);
    return read_job(job);
}

static rc_flex *reduce(const rc_flex_fe *fe, int nnode, const int *nodes, int modes, double cutoff)
{
    rc_flex *r = rc_flex_create(fe, nnode, nodes);
    assert_non_null(r);
    if (cutoff > 0)
        assert_int_equal(rc_flex_set_cutoff(r, cutoff), 0);
    else
        assert_int_equal(rc_flex_set_modes(r, modes), 0);
    if (rc_flex_reduce(r))
        fail_msg("%s", rc_errmsg(r));
    return r;
}

/* ---------------------------------------------------------------------------------------------
 * free-free beam: 1 m, 20 mm square, 20 C3D20 elements
 * ------------------------------------------------------------------------------------------- */
static const fm_box kBeam = {{1.0, 0.02, 0.02}, {20, 1, 1}, 1};

/* The four corner nodes of both end faces: they hold the beam against rigid motion. */
static void beam_interface(const fm_box *b, int *nodes)
{
    int P[3] = {fm_pts(b, 0) - 1, fm_pts(b, 1) - 1, fm_pts(b, 2) - 1}, n = 0;
    for (int e = 0; e < 2; e++)
        for (int k = 0; k < 2; k++)
            for (int j = 0; j < 2; j++)
                nodes[n++] = fm_node(b, e * P[0], j * P[1], k * P[2]);
}

/* Euler–Bernoulli free-free bending frequency n (1-based) of a square section. */
static double eb_free_free(int n, double L, double a)
{
    static const double bl[] = {4.730040744862704, 7.853204624095838, 10.99560783800167,
                                14.13716549125746};
    double I = a * a * a * a / 12, A = a * a;
    return bl[n - 1] * bl[n - 1] / (2 * M_PI * L * L) * sqrt(FM_E * I / (FM_RHO * A));
}

static void test_beam_free_free(void **state)
{
    (void)state;
    double ref[20];
    const int nref = 20;
    rc_flex_fe *fe = prepare("beam", &kBeam, "", nref, ref);
    assert_int_equal(rc_flex_fe_ndof(fe), 3 * 248);
    int nodes[8];
    beam_interface(&kBeam, nodes);
    /* fixed-interface modes to 2.5 times the highest frequency compared (with modes only to
     * 1200 Hz the 575 Hz pair is 0.52 % high, doc/validation.md) */
    const double range = 1200;
    rc_flex *r = reduce(fe, 8, nodes, 0, 2.5 * range);
    assert_int_equal(rc_flex_nboundary(r), 24);
    int s = rc_flex_size(r);
    double *hz = malloc(sizeof(double) * (size_t)s);
    assert_int_equal(rc_flex_frequencies(r, hz, NULL), 0);
    /* six rigid-body modes, exactly 0 Hz; CalculiX's are below 0.01 Hz */
    for (int k = 0; k < 6; k++) {
        assert_true(hz[k] == 0);
        assert_true(ref[k] < 0.01);
    }
    assert_true(hz[6] > 50);
    int compared = 0;
    for (int k = 6; k < nref && ref[k] < range; k++, compared++) {
        print_message("beam mode %d: reduced %.4f Hz, CalculiX %.4f Hz (%+.4f %%)\n", k + 1, hz[k],
                      ref[k], 100 * (hz[k] / ref[k] - 1));
        assert_rel(hz[k], ref[k], 0.005);
    }
    assert_int_equal(compared, 8); /* four bending pairs below 1200 Hz */
    /* Euler–Bernoulli: the pairs (both planes) at 106.3, 293.1, 574.6, 949.8 Hz; shear and
     * rotary inertia lower the solid's by 0.13, 0.37, 0.7, 1.1 % */
    const double tol[4] = {0.003, 0.006, 0.01, 0.015};
    for (int m = 1; m <= 4; m++)
        for (int p = 0; p < 2; p++)
            assert_rel(hz[6 + 2 * (m - 1) + p], eb_free_free(m, 1.0, 0.02), tol[m - 1]);
    free(hz);
    rc_flex_free(r);
    rc_flex_fe_free(fe);
}

/* Craig–Bampton is a Ritz method: each frequency is an upper bound of the full model's, and
 * adding fixed-interface modes enlarges the basis, so the errors never grow. */
static void test_beam_convergence(void **state)
{
    (void)state;
    double ref[20];
    ccx_freqs("beam", ref, 20);
    rc_flex_fe *fe = read_job("beam");
    int nodes[8];
    beam_interface(&kBeam, nodes);
    const int counts[] = {0, 2, 4, 8, 16, 32};
    double prev[8];
    for (int c = 0; c < 6; c++) {
        rc_flex *r = reduce(fe, 8, nodes, counts[c], 0);
        double hz[24 + 32];
        assert_int_equal(rc_flex_frequencies(r, hz, NULL), 0);
        double worst = 0;
        for (int k = 0; k < 8; k++) {
            double e = hz[6 + k] / ref[6 + k] - 1;
            assert_true(e > -2e-6); /* upper bound (CalculiX prints 7 digits) */
            if (c > 0)
                assert_true(e <= prev[k] + 2e-6);
            prev[k] = e;
            worst = fmax(worst, e);
        }
        print_message("beam, %2d fixed-interface modes: largest error of modes 7-14 %.3e\n",
                      counts[c], worst);
        if (counts[c] == 16)
            assert_true(worst < 0.005);
        rc_flex_free(r);
    }
    assert_true(prev[7] < 1e-3);
    rc_flex_fe_free(fe);
}

/* ---------------------------------------------------------------------------------------------
 * cantilever: the same beam clamped at x = 0, loaded at the interface nodes of the free end
 * ------------------------------------------------------------------------------------------- */
static void test_cantilever_static(void **state)
{
    (void)state;
    rc_flex_fe *fe = prepare("cantilever", &kBeam, "*BOUNDARY\nX0, 1, 3\n", 0, NULL);
    const int n = rc_flex_fe_ndof(fe);
    assert_int_equal(n, 3 * (248 - 8)); /* the clamped face is not in the matrices */
    int P1 = fm_pts(&kBeam, 1) - 1, P2 = fm_pts(&kBeam, 2) - 1, P0 = fm_pts(&kBeam, 0) - 1;
    int nodes[8], nn = 0;
    for (int k = 0; k <= P2; k++)
        for (int j = 0; j <= P1; j++)
            if (fm_exists(&kBeam, P0, j, k))
                nodes[nn++] = fm_node(&kBeam, P0, j, k);
    assert_int_equal(nn, 8);
    rc_flex *r = reduce(fe, nn, nodes, 6, 0);
    const int nb = rc_flex_nboundary(r), s = rc_flex_size(r);
    assert_int_equal(nb, 24);
    const double *Kr = rc_flex_K(r), *Mr = rc_flex_M(r);
    /* the modes decouple from the boundary in K and are M-normalized */
    double kmax = 0;
    for (int k = 0; k < s * s; k++)
        kmax = fmax(kmax, fabs(Kr[k]));
    for (int m = 0; m < 6; m++) {
        int c = nb + m;
        double lam = pow(2 * M_PI * rc_flex_mode_hz(r, m), 2);
        assert_rel(Kr[c + s * c], lam, 1e-9);
        assert_rel(Mr[c + s * c], 1, 1e-9);
        for (int i = 0; i < nb; i++)
            assert_true(fabs(Kr[i + s * c]) < 1e-10 * kmax);
    }
    /* loads at the tip nodes: 100 N down in total, and uneven x and y loads */
    double *f = calloc((size_t)n, sizeof(double)), *fb = calloc((size_t)s, sizeof(double));
    double Fz = 0;
    for (int j = 0; j < nb; j++) {
        int node, dir;
        rc_flex_boundary_dof(r, j, &node, &dir);
        double v = dir == 3 ? -12.5 : (dir == 1 ? 3.7 * sin(node) : 1.3 * cos(node));
        fb[j] = v;
        f[rc_flex_fe_find(fe, node, dir)] = v;
        if (dir == 3)
            Fz += v;
    }
    /* full solution by dense LU */
    double *K = calloc((size_t)n * (size_t)n, sizeof(double)),
           *e = calloc((size_t)n, sizeof(double));
    for (int j = 0; j < n; j++) {
        e[j] = 1;
        rc_flex_fe_apply(fe, RC_FLEX_K, e, K + (size_t)n * (size_t)j);
        e[j] = 0;
    }
    int *ipiv = malloc(sizeof(int) * (size_t)n);
    assert_int_equal(rc_la_lu(n, n, K, n, ipiv), 0);
    assert_int_equal(rc_la_lu_solve('N', n, 1, K, n, ipiv, f, n), 0);
    /* reduced solution */
    double *Kc = malloc(sizeof(double) * (size_t)s * (size_t)s),
           *u = malloc(sizeof(double) * (size_t)n);
    memcpy(Kc, Kr, sizeof(double) * (size_t)s * (size_t)s);
    int ip[64];
    assert_int_equal(rc_la_lu(s, s, Kc, s, ip), 0);
    assert_int_equal(rc_la_lu_solve('N', s, 1, Kc, s, ip, fb, s), 0);
    rc_flex_expand(r, fb, u);
    double umax = 0, dmax = 0;
    for (int i = 0; i < n; i++) {
        umax = fmax(umax, fabs(f[i]));
        dmax = fmax(dmax, fabs(u[i] - f[i]));
    }
    print_message("cantilever: static displacements, reduced vs full: max difference %.3e of "
                  "%.6e m\n",
                  dmax, umax);
    /* equal to rounding: cond(K) is about 1e9 here, so two factorizations agree to ~1e-8 */
    assert_true(dmax <= 1e-7 * umax);
    /* and the tip deflection against Euler–Bernoulli P L^3 / (3 E I) */
    double I = pow(0.02, 4) / 12, tip = 0;
    for (int j = 0; j < nb; j++) {
        int node, dir;
        rc_flex_boundary_dof(r, j, &node, &dir);
        if (dir == 3)
            tip += fb[j] / 8;
    }
    print_message("cantilever: tip deflection %.6e m, Euler-Bernoulli %.6e m\n", tip,
                  Fz / (3 * FM_E * I));
    assert_rel(tip, Fz / (3 * FM_E * I), 0.01);
    free(f);
    free(fb);
    free(K);
    free(e);
    free(ipiv);
    free(Kc);
    free(u);
    rc_flex_free(r);
    rc_flex_fe_free(fe);
}

/* ---------------------------------------------------------------------------------------------
 * simply supported plate 0.6 x 0.4 x 0.006 m, 12 x 8 x 1 C3D20, supported at mid-thickness
 * ------------------------------------------------------------------------------------------- */
static const fm_box kPlate = {{0.6, 0.4, 0.006}, {12, 8, 1}, 1};

static double plate_ss(int m, int n)
{
    double a = 0.6, b = 0.4, h = 0.006;
    double D = FM_E * h * h * h / (12 * (1 - FM_NU * FM_NU));
    return M_PI / 2 * (m * m / (a * a) + n * n / (b * b)) * sqrt(D / (FM_RHO * h));
}

static void test_plate_simply_supported(void **state)
{
    (void)state;
    double ref[12];
    const int nref = 12;
    rc_flex_fe *fe = prepare("plate", &kPlate, "*BOUNDARY\nEDGEMID, 3, 3\n", nref, ref);
    /* four attachment points at mid-thickness, a quarter in from the edges */
    int P0 = fm_pts(&kPlate, 0) - 1, P1 = fm_pts(&kPlate, 1) - 1, nodes[4], nn = 0;
    for (int j = 1; j <= 3; j += 2)
        for (int i = 1; i <= 3; i += 2)
            nodes[nn++] = fm_node(&kPlate, i * P0 / 4, j * P1 / 4, 1);
    const double range = 700;
    rc_flex *r = reduce(fe, 4, nodes, 0, 2.5 * range);
    int s = rc_flex_size(r);
    double *hz = malloc(sizeof(double) * (size_t)s);
    assert_int_equal(rc_flex_frequencies(r, hz, NULL), 0);
    /* in-plane rigid motion (x, y, rotation about z) is free: three 0 Hz modes */
    for (int k = 0; k < 3; k++)
        assert_true(hz[k] == 0 && ref[k] < 0.01);
    /* Kirchhoff: (1,1) 133.2, (2,1) 256.1, (1,2) 409.8, (3,1) 461.0, (2,2) 532.9 Hz */
    const int mn[5][2] = {{1, 1}, {2, 1}, {1, 2}, {3, 1}, {2, 2}};
    int compared = 0;
    for (int k = 3; k < nref && ref[k] < range; k++, compared++) {
        print_message("plate mode %d: reduced %.4f Hz, CalculiX %.4f Hz (%+.4f %%)\n", k + 1, hz[k],
                      ref[k], 100 * (hz[k] / ref[k] - 1));
        assert_rel(hz[k], ref[k], 0.005);
    }
    assert_true(compared >= 5);
    for (int k = 0; k < 5; k++) {
        double a = plate_ss(mn[k][0], mn[k][1]);
        print_message("plate (%d,%d): reduced %.4f Hz, Kirchhoff %.4f Hz (%+.3f %%)\n", mn[k][0],
                      mn[k][1], hz[3 + k], a, 100 * (hz[3 + k] / a - 1));
        /* the mesh itself (CalculiX) is +1.8 % at (1,2): 4 quadratic elements per half wave */
        assert_rel(hz[3 + k], a, 0.025);
    }
    free(hz);
    rc_flex_free(r);
    rc_flex_fe_free(fe);
}

/* ---------------------------------------------------------------------------------------------
 * Matrix Market input gives the same model
 * ------------------------------------------------------------------------------------------- */
static void write_mtx(const rc_flex_fe *fe, int which, const char *path)
{
    int n = rc_flex_fe_ndof(fe);
    double *e = calloc((size_t)n, sizeof(double)), *col = malloc(sizeof(double) * (size_t)n);
    size_t nz = 0;
    for (int pass = 0; pass < 2; pass++) {
        FILE *f = pass ? fopen(path, "w") : NULL;
        if (pass) {
            assert_non_null(f);
            fprintf(f, "%%%%MatrixMarket matrix coordinate real symmetric\n%% test\n%d %d %zu\n", n,
                    n, nz);
        }
        for (int j = 0; j < n; j++) {
            e[j] = 1;
            rc_flex_fe_apply(fe, which, e, col);
            e[j] = 0;
            for (int i = j; i < n; i++)
                if (col[i] != 0) {
                    if (pass)
                        fprintf(f, "%d %d %.17g\n", i + 1, j + 1, col[i]);
                    else
                        nz++;
                }
        }
        if (pass)
            fclose(f);
    }
    free(e);
    free(col);
}

static void test_matrix_market(void **state)
{
    (void)state;
    rc_flex_fe *fe = read_job("beam");
    write_mtx(fe, RC_FLEX_K, OUT "/beam_k.mtx");
    write_mtx(fe, RC_FLEX_M, OUT "/beam_m.mtx");
    rc_error err = {0};
    rc_flex_fe *fm =
        rc_flex_fe_read_mtx(OUT "/beam_k.mtx", OUT "/beam_m.mtx", OUT "/beam.dof", &err);
    if (!fm)
        fail_msg("%s", err.msg);
    int nodes[8];
    beam_interface(&kBeam, nodes);
    rc_flex *a = reduce(fe, 8, nodes, 8, 0), *b = reduce(fm, 8, nodes, 8, 0);
    double ha[32], hb[32];
    assert_int_equal(rc_flex_frequencies(a, ha, NULL), 0);
    assert_int_equal(rc_flex_frequencies(b, hb, NULL), 0);
    for (int k = 6; k < rc_flex_size(a); k++)
        assert_rel(hb[k], ha[k], 1e-10);
    assert_true(rc_flex_fe_hash(fe) != rc_flex_fe_hash(fm));
    rc_flex_free(a);
    rc_flex_free(b);
    rc_flex_fe_free(fm);
    rc_flex_fe_free(fe);
}

/* ---------------------------------------------------------------------------------------------
 * progress and stopping
 * ------------------------------------------------------------------------------------------- */
typedef struct prog_rec {
    int calls, stop_at;
    double last;
} prog_rec;

static int on_progress(const char *stage, double done, void *ctx)
{
    prog_rec *p = ctx;
    assert_non_null(stage);
    assert_true(done >= p->last && done <= 1);
    p->last = done;
    return ++p->calls == p->stop_at;
}

static void test_progress(void **state)
{
    (void)state;
    rc_flex_fe *fe = read_job("beam");
    int nodes[8];
    beam_interface(&kBeam, nodes);
    prog_rec all = {0, -1, 0}, stop = {0, 2, 0};
    rc_flex *r = rc_flex_create(fe, 8, nodes);
    rc_flex_set_progress(r, on_progress, &all);
    assert_int_equal(rc_flex_reduce(r), 0);
    assert_true(all.calls >= 6 && all.last == 1);
    rc_flex_set_progress(r, on_progress, &stop);
    assert_int_equal(rc_flex_reduce(r), RC_STOPPED);
    assert_true(strstr(rc_errmsg(r), "stopped") != NULL);
    assert_int_equal(rc_flex_size(r), 0);
    rc_flex_free(r);
    rc_flex_fe_free(fe);
}

/* ---------------------------------------------------------------------------------------------
 * bad files: every error names the file (and the line when there is one)
 * ------------------------------------------------------------------------------------------- */
static void put(const char *name, const char *text)
{
    char p[256];
    snprintf(p, sizeof p, "%s/%s", OUT, name);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* Reads K (ccx or mtx syntax) with a valid 3-DOF mass and DOF map; expects an error with
 * `want` in the message. */
static void expect_read_error(const char *ktext, int mtx, const char *dof, const char *want)
{
    put("bad.dof", dof ? dof : "1.1\n1.2\n2.3\n");
    put(mtx ? "bad_k.mtx" : "bad.sti", ktext);
    put(mtx ? "bad_m.mtx" : "bad.mas",
        mtx ? "%%MatrixMarket matrix coordinate real symmetric\n3 3 3\n1 1 1\n2 2 1\n3 3 1\n"
            : "1 1 1\n2 2 1\n3 3 1\n");
    rc_error err = {0};
    rc_flex_fe *fe =
        mtx ? rc_flex_fe_read_mtx(OUT "/bad_k.mtx", OUT "/bad_m.mtx", OUT "/bad.dof", &err)
            : rc_flex_fe_read_ccx(OUT "/bad.sti", OUT "/bad.mas", OUT "/bad.dof", &err);
    assert_null(fe);
    if (!strstr(err.msg, want))
        fail_msg("expected '%s' in: %s", want, err.msg);
}

static void test_bad_files(void **state)
{
    (void)state;
    rc_mkdirs(OUT);
    /* wrong sizes */
    expect_read_error("1 1 4\n2 2 4\n4 4 1\n", 0, NULL, "bad.sti:3: entry (4, 4) outside the 3");
    expect_read_error("1 1 4\n2 2 4\n", 0, NULL,
                      "bad.sti: the matrix has 2 rows but the DOF map lists 3");
    expect_read_error("%%MatrixMarket matrix coordinate real general\n3 4 2\n1 1 1\n2 2 1\n", 1,
                      NULL, "bad_k.mtx:2: the matrix is 3 x 4, not square");
    expect_read_error("%%MatrixMarket matrix coordinate real general\n4 4 2\n1 1 1\n2 2 1\n", 1,
                      NULL, "bad_k.mtx:2: the matrix has 4 rows but the DOF map lists 3");
    expect_read_error("%%MatrixMarket matrix coordinate real symmetric\n3 3 4\n1 1 1\n3 3 1\n", 1,
                      NULL, "bad_k.mtx: 2 entries, the size line announces 4");
    /* unsymmetric: both triangles given and different, or one entry without its mirror */
    expect_read_error("1 1 4\n1 2 -1\n2 1 -1.5\n2 2 4\n3 3 2\n", 0, NULL,
                      "bad.sti:2: the matrix is not symmetric: (1, 2) = -1 but (2, 1) = -1.5");
    expect_read_error("1 1 4\n1 2 -1\n2 1 -1\n2 3 1\n3 3 2\n", 0, NULL,
                      "bad.sti:4: the matrix is not symmetric: (2, 3) = 1 but (3, 2) = 0");
    expect_read_error("1 1 4\n1 1 4\n2 2 4\n3 3 2\n", 0, NULL,
                      "bad.sti:2: entry (1, 1) given twice");
    /* not positive semi-definite */
    expect_read_error("1 1 4\n2 2 -4\n3 3 2\n", 0, NULL,
                      "bad.sti:2: negative diagonal entry (2, 2) = -4: the matrix is not positive");
    expect_read_error("1 1 4\n2 2 x\n3 3 2\n", 0, NULL, "bad.sti:2: expected 'row column value'");
    expect_read_error("1 1 4\n2 2 nan\n3 3 2\n", 0, NULL, "bad.sti:2: non-finite value");
    expect_read_error("%%MatrixMarket matrix array real general\n", 1, NULL,
                      "bad_k.mtx:1: only 'matrix coordinate");
    /* DOF map */
    expect_read_error("1 1 1\n", 0, "1.1\n1.7\n", "bad.dof:2: '1.7' is not node.direction");
    expect_read_error("1 1 1\n", 0, "1.1\n2.1\n1.1\n",
                      "bad.dof:3: 1.1 is listed twice (also line 1)");

    /* an indefinite K with positive diagonal, and a node not in the map, found by the reduction */
    put("ind.dof", "1.1\n1.2\n2.3\n");
    put("ind.sti", "1 1 1\n1 2 2\n2 2 1\n3 3 1\n");
    put("ind.mas", "1 1 1\n2 2 1\n3 3 1\n");
    rc_error err = {0};
    rc_flex_fe *fe = rc_flex_fe_read_ccx(OUT "/ind.sti", OUT "/ind.mas", OUT "/ind.dof", &err);
    assert_non_null(fe);
    int node2 = 2, node9 = 9;
    rc_flex *r = rc_flex_create(fe, 1, &node2);
    rc_flex_set_modes(r, 0);
    assert_int_equal(rc_flex_reduce(r), RC_ERR_SINGULAR);
    assert_true(strstr(rc_errmsg(r), "ind.dof: the stiffness with the interface nodes held is "
                                     "not positive definite") != NULL);
    rc_flex_free(r);
    r = rc_flex_create(fe, 1, &node9);
    assert_int_equal(rc_flex_reduce(r), RC_ERR_CONFIG);
    assert_true(strstr(rc_errmsg(r), "ind.dof: interface node 9 is not in the DOF map") != NULL);
    rc_flex_free(r);
    /* more modes than the interior has */
    r = rc_flex_create(fe, 1, &node2);
    rc_flex_set_modes(r, 5);
    assert_int_equal(rc_flex_reduce(r), RC_ERR_CONFIG);
    assert_true(strstr(rc_errmsg(r), "modes = 5, but only 1 modes") != NULL);
    rc_flex_free(r);
    /* setters refuse bad values */
    r = rc_flex_create(fe, 1, &node2);
    assert_int_equal(rc_flex_set_cutoff(r, -3), RC_ERR_ARG);
    assert_int_equal(rc_flex_reduce(r), RC_ERR_ARG);
    assert_true(strstr(rc_errmsg(r), "cutoff = -3 Hz") != NULL);
    rc_flex_free(r);
    /* a negative interface count is an argument error, not an empty interface */
    r = rc_flex_create(fe, -1, &node2);
    assert_non_null(r);
    assert_int_equal(rc_flex_reduce(r), RC_ERR_ARG);
    assert_true(strstr(rc_errmsg(r), "-1 interface nodes: the count must be >= 0") != NULL);
    rc_flex_free(r);
    rc_flex_fe_free(fe);
}

/* ---------------------------------------------------------------------------------------------
 * [flexbody] in a vehicle model
 * ------------------------------------------------------------------------------------------- */
static rc_vehicle *load_vehicle(const char *text, rc_conf **conf)
{
    rc_error err = {0};
    *conf = rc_conf_read_string(text, OUT "/vehicle.ini", &err);
    assert_non_null(*conf);
    rc_vehicle *v = rc_vehicle_load(*conf, 0, &err);
    if (!v)
        fail_msg("%s", err.msg);
    return v;
}

/* natural frequencies (Hz) of a vehicle's undamped linear model */
static void vehicle_freqs(rc_vehicle *v, double *hz)
{
    int nq = rc_vehicle_nq(v);
    double *M = malloc(sizeof(double) * (size_t)(nq * nq)),
           *K = malloc(sizeof(double) * (size_t)(nq * nq));
    double *w = malloc(sizeof(double) * (size_t)nq);
    int lw = rc_la_sygv_lwork(nq);
    double *work = malloc(sizeof(double) * (size_t)lw);
    rc_vehicle_work *ws = rc_vehicle_work_create(v);
    double p[8];
    rc_system_get_pars(rc_vehicle_system(v), p);
    assert_int_equal(rc_vehicle_matrices(v, ws, p, M, NULL, K), 0);
    assert_int_equal(rc_la_sygv(nq, K, nq, M, nq, w, 0, work, lw), 0);
    for (int k = 0; k < nq; k++)
        hz[k] = w[k] > 0 ? sqrt(w[k]) / (2 * M_PI) : 0;
    rc_vehicle_work_free(ws);
    free(M);
    free(K);
    free(w);
    free(work);
}

static const char *kFreeBeam = "[flexbody beam]\nstiffness = beam.sti\nmass = beam.mas\n"
                               "dofs = beam.dof\ninterface = %s\nmodes = 16\n";

static void interface_list(char *buf, size_t len)
{
    int nodes[8];
    beam_interface(&kBeam, nodes);
    size_t k = 0;
    for (int i = 0; i < 8; i++)
        k += (size_t)snprintf(buf + k, len - k, "%d ", nodes[i]);
}

/* A free flexbody alone: the vehicle's modes are the reduction's, six of them at 0 Hz. */
static void test_vehicle_free_flexbody(void **state)
{
    (void)state;
    char ifc[128], text[1024];
    interface_list(ifc, sizeof ifc);
    snprintf(text, sizeof text, kFreeBeam, ifc);
    rc_conf *conf;
    rc_vehicle *v = load_vehicle(text, &conf);
    assert_int_equal(rc_vehicle_nq(v), 24 + 16);
    assert_string_equal(rc_system_state_name(rc_vehicle_system(v), 0), "beam.mode1");
    assert_string_equal(rc_system_state_name(rc_vehicle_system(v), 40), "beam.vmode1");
    double hz[40], ref[40];
    vehicle_freqs(v, hz);
    rc_flex_fe *fe = read_job("beam");
    int nodes[8];
    beam_interface(&kBeam, nodes);
    rc_flex *r = reduce(fe, 8, nodes, 16, 0);
    assert_int_equal(rc_flex_frequencies(r, ref, NULL), 0);
    for (int k = 0; k < 6; k++)
        assert_true(hz[k] < 1e-3 * hz[6]); /* the rigid-body modes */
    for (int k = 6; k < 40; k++)
        assert_rel(hz[k], ref[k], 1e-9);
    rc_flex_free(r);
    rc_flex_fe_free(fe);
    rc_vehicle_free(v);
    rc_conf_free(conf);
}

/* The beam on eight z springs at its end corners, with a 2 kg rigid mass on a spring at one
 * corner: the vehicle's frequencies against the full finite-element model with the same springs
 * and mass (dense, 745 DOFs). */
static void beam_on_springs(double fcut, int nq_want, int nmodes, double tol)
{
    char ifc[128], text[4096];
    interface_list(ifc, sizeof ifc);
    int nodes[8];
    beam_interface(&kBeam, nodes);
    size_t k = (size_t)snprintf(text, sizeof text, kFreeBeam, ifc);
    if (fcut > 0)
        k += (size_t)snprintf(text + k, sizeof text - k, "max_frequency = %g\n", fcut);
    const double ks = 2e5, km = 3e4, mass = 2;
    for (int i = 0; i < 8; i++)
        k += (size_t)snprintf(text + k, sizeof text - k,
                              "[element s%d]\nlaw = spring\nfrom = beam:%d\nto = ground\n"
                              "direction = z\nk = %g\n",
                              i, nodes[i], ks);
    k += (size_t)snprintf(text + k, sizeof text - k,
                          "[body m]\nmass = %g\ndofs = z\n[element mount]\nlaw = spring\n"
                          "from = m\nto = beam : %d\ndirection = z\nk = %g\n"
                          "[output tip]\nquantity = acceleration\nbody = beam:%d\ndirection = z\n",
                          mass, nodes[7], km, nodes[7]);
    rc_conf *conf;
    rc_vehicle *v = load_vehicle(text, &conf);
    const int nq = rc_vehicle_nq(v);
    assert_int_equal(nq, nq_want);
    double hz[41];
    vehicle_freqs(v, hz);
    /* full model */
    rc_flex_fe *fe = read_job("beam");
    const int n = rc_flex_fe_ndof(fe) + 1;
    double *K = calloc((size_t)n * (size_t)n, sizeof(double)),
           *M = calloc((size_t)n * (size_t)n, sizeof(double));
    double *e = calloc((size_t)n, sizeof(double));
    for (int j = 0; j < n - 1; j++) {
        e[j] = 1;
        rc_flex_fe_apply(fe, RC_FLEX_K, e, K + (size_t)n * (size_t)j);
        rc_flex_fe_apply(fe, RC_FLEX_M, e, M + (size_t)n * (size_t)j);
        e[j] = 0;
    }
    /* fe_apply wrote n-1 rows with leading dimension n: shift nothing, the last row is 0 */
    for (int i = 0; i < 8; i++) {
        int d = rc_flex_fe_find(fe, nodes[i], 3);
        K[d + (size_t)n * (size_t)d] += ks;
    }
    int d7 = rc_flex_fe_find(fe, nodes[7], 3), dm = n - 1;
    K[d7 + (size_t)n * (size_t)d7] += km;
    K[dm + (size_t)n * (size_t)dm] += km;
    K[d7 + (size_t)n * (size_t)dm] -= km;
    K[dm + (size_t)n * (size_t)d7] -= km;
    M[dm + (size_t)n * (size_t)dm] = mass;
    int lw = rc_la_sygv_lwork(n);
    double *w = malloc(sizeof(double) * (size_t)n), *work = malloc(sizeof(double) * (size_t)lw);
    assert_int_equal(rc_la_sygv(n, K, n, M, n, w, 0, work, lw), 0);
    /* three rigid modes remain (x, y, yaw); then the springs' and the bending modes */
    for (int m = 0; m < 3; m++) {
        print_message("beam on springs, rigid mode %d: vehicle %.3g Hz\n", m + 1, hz[m]);
        assert_true(hz[m] < 1e-3 * hz[3]);
    }
    for (int m = 3; m < nmodes; m++) {
        double f = sqrt(fmax(w[m], 0)) / (2 * M_PI);
        print_message("beam on springs (max_frequency %g), mode %d: vehicle %.4f Hz, full FE %.4f "
                      "Hz\n",
                      fcut, m + 1, hz[m], f);
        assert_rel(hz[m], f, tol);
    }
    free(K);
    free(M);
    free(e);
    free(w);
    free(work);
    rc_flex_fe_free(fe);
    rc_vehicle_free(v);
    rc_conf_free(conf);
}

static void test_vehicle_beam_on_springs(void **state)
{
    (void)state;
    beam_on_springs(0, 1 + 40, 14, 0.005);
    /* only the reduced model's modes below 1500 Hz: 6 rigid + 10 bending and torsion, and the
     * rigid mass: the springs' modes move by less than 1e-4 */
    beam_on_springs(1500, 1 + 16, 9, 0.005);
}

/* The Jacobian with flexbodies (the M_r^-1 pass over the raw rows) against differences. */
static void test_vehicle_flex_jacobian(void **state)
{
    (void)state;
    char ifc[128], text[2048];
    interface_list(ifc, sizeof ifc);
    int nodes[8];
    beam_interface(&kBeam, nodes);
    size_t k = (size_t)snprintf(text, sizeof text, kFreeBeam, ifc);
    snprintf(text + k, sizeof text - k,
             "damping = 0.02\n[element a]\nlaw = spring\nfrom = beam:%d\nto = ground\n"
             "direction = 0, 0.6, 0.8\nk = 1e5\n[element b]\nlaw = damper\nfrom = beam:%d\n"
             "to = ground\ndirection = z\nc = 300\n[body m]\nmass = 3\ndofs = z\n"
             "[element c]\nlaw = poly\nfrom = m\nto = beam:%d\ndirection = z\nk1 = 2e4\n"
             "k3 = 1e9\n",
             nodes[0], nodes[5], nodes[7]);
    rc_conf *conf;
    rc_vehicle *v = load_vehicle(text, &conf);
    const int n = 2 * rc_vehicle_nq(v);
    rc_vehicle_work *ws = rc_vehicle_work_create(v);
    double p[8], *u = malloc(sizeof(double) * (size_t)n), *f0 = malloc(sizeof(double) * (size_t)n);
    double *f1 = malloc(sizeof(double) * (size_t)n), *J = malloc(sizeof(double) * (size_t)(n * n));
    rc_system_get_pars(rc_vehicle_system(v), p);
    for (int i = 0; i < n; i++)
        u[i] = 1e-4 * sin(1.3 * i + 0.2);
    assert_int_equal(rc_vehicle_eval_unforced(v, ws, u, p, f0, J), 0);
    double worst = 0, scale = 0;
    for (int j = 0; j < n; j++) {
        double h = 1e-7, uj = u[j];
        u[j] = uj + h;
        rc_vehicle_eval_unforced(v, ws, u, p, f1, NULL);
        u[j] = uj - h;
        rc_vehicle_eval_unforced(v, ws, u, p, f0, NULL);
        u[j] = uj;
        for (int i = 0; i < n; i++) {
            double fd = (f1[i] - f0[i]) / (2 * h), a = J[i + (size_t)n * (size_t)j];
            worst = fmax(worst, fabs(fd - a));
            scale = fmax(scale, fabs(a));
        }
    }
    print_message("flexbody Jacobian: largest difference %.3e of %.3e\n", worst, scale);
    assert_true(worst < 1e-6 * scale);
    free(u);
    free(f0);
    free(f1);
    free(J);
    rc_vehicle_work_free(ws);
    rc_vehicle_free(v);
    rc_conf_free(conf);
}

/* The reduction is cached by content: a second load reads the cache (a cache entry altered on
 * purpose shows through), a changed matrix file is a new key. */
static int count_cache(const char *dir)
{
    char cmd[512], line[64];
    snprintf(cmd, sizeof cmd, "ls '%s' 2>/dev/null | grep -c '^flex-.*\\.bin$'", dir);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    int n = fgets(line, sizeof line, p) ? atoi(line) : -1;
    pclose(p);
    return n;
}

static void test_vehicle_flex_cache(void **state)
{
    (void)state;
    const char *dir = OUT "/cache";
    assert_int_equal(system("rm -rf " OUT "/cache " OUT "/c && mkdir -p " OUT "/c"), 0);
    assert_int_equal(system("cp " OUT "/beam.sti " OUT "/beam.mas " OUT "/beam.dof " OUT "/c/"), 0);
    const char *old = getenv("RIDECONT_CACHE");
    char *saved = old ? rc_strdup(old) : NULL;
    setenv("RIDECONT_CACHE", dir, 1);
    char ifc[128], text[1024];
    interface_list(ifc, sizeof ifc);
    snprintf(text, sizeof text,
             "[flexbody beam]\nstiffness = c/beam.sti\nmass = c/beam.mas\ndofs = c/beam.dof\n"
             "interface = %s\nmodes = 16\n",
             ifc);
    double h1[40], h2[40], h3[40];
    rc_conf *conf;
    rc_vehicle *v = load_vehicle(text, &conf);
    vehicle_freqs(v, h1);
    rc_vehicle_free(v);
    rc_conf_free(conf);
    assert_int_equal(count_cache(dir), 1);
    /* quadruple the cached squared frequencies: the next load doubles every frequency */
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "ls %s/flex-*.bin", dir);
    FILE *p = popen(cmd, "r");
    char path[512] = "";
    assert_non_null(fgets(path, sizeof path, p));
    pclose(p);
    path[strcspn(path, "\n")] = 0;
    FILE *f = fopen(path, "r+b");
    assert_non_null(f);
    long om2 = 28 + 8 * 24 + 8 * 24 * 40; /* magic, key, 3 sizes; rows; phi */
    double x[40];
    fseek(f, om2, SEEK_SET);
    assert_int_equal(fread(x, sizeof(double), 40, f), 40);
    for (int k = 0; k < 40; k++)
        x[k] *= 4;
    fseek(f, om2, SEEK_SET);
    assert_int_equal(fwrite(x, sizeof(double), 40, f), 40);
    fclose(f);
    v = load_vehicle(text, &conf);
    vehicle_freqs(v, h2);
    rc_vehicle_free(v);
    rc_conf_free(conf);
    for (int k = 6; k < 40; k++)
        assert_rel(h2[k], 2 * h1[k], 1e-9);
    /* another matrix file content (a blank line more): a new key, reduced again */
    assert_int_equal(system("echo >> " OUT "/c/beam.sti"), 0);
    v = load_vehicle(text, &conf);
    vehicle_freqs(v, h3);
    rc_vehicle_free(v);
    rc_conf_free(conf);
    for (int k = 6; k < 40; k++)
        assert_rel(h3[k], h1[k], 1e-9);
    assert_int_equal(count_cache(dir), 2);
    if (saved)
        setenv("RIDECONT_CACHE", saved, 1);
    else
        unsetenv("RIDECONT_CACHE");
    free(saved);
}

static void expect_vehicle_error(const char *text, const char *want)
{
    rc_error err = {0};
    rc_conf *conf = rc_conf_read_string(text, OUT "/vehicle.ini", &err);
    assert_non_null(conf);
    rc_vehicle *v = rc_vehicle_load(conf, 0, &err);
    assert_null(v);
    if (!strstr(err.msg, want))
        fail_msg("expected '%s' in: %s", want, err.msg);
    rc_conf_free(conf);
}

static void test_vehicle_flex_errors(void **state)
{
    (void)state;
    const char *fb = "[flexbody beam]\nstiffness = beam.sti\nmass = beam.mas\ndofs = beam.dof\n"
                     "interface = 1 41 83 123 247 287 329 369\nmodes = 4\n";
    char text[2048];
    snprintf(text, sizeof text,
             "%s[element e]\nlaw = spring\nfrom = beam\nto = ground\n"
             "direction = z\nk = 1\n",
             fb);
    expect_vehicle_error(
        text, "vehicle.ini:9: [element e]: from = beam: 'beam' is a flexbody: name its node");
    snprintf(text, sizeof text,
             "%s[element e]\nlaw = spring\nfrom = beam:2\nto = ground\n"
             "direction = z\nk = 1\n",
             fb);
    expect_vehicle_error(text, "from = beam:2: node 2 is not in the interface of flexbody 'beam'");
    snprintf(text, sizeof text,
             "%s[element e]\nlaw = spring\nfrom = beam:x\nto = ground\n"
             "direction = z\nk = 1\n",
             fb);
    expect_vehicle_error(text, "from = beam:x: expected NAME:NODE with a node number");
    snprintf(text, sizeof text,
             "%s[body m]\nmass = 1\ndofs = z\n[element e]\nlaw = spring\n"
             "from = m:3\nto = ground\ndirection = z\nk = 1\n",
             fb);
    expect_vehicle_error(text, "from = m:3: 'm' is a rigid body");
    snprintf(text, sizeof text, "[model]\ngravity = on\n%s", fb);
    expect_vehicle_error(text, "vehicle.ini:3: [flexbody beam]: flexbodies need gravity = off");
    expect_vehicle_error("[flexbody beam]\nstiffness = beam.sti\nmass = beam.mas\ndofs = beam.dof\n"
                         "interface = 1 41 83 123 247 287 329 369\n",
                         "vehicle.ini:1: [flexbody beam]: give modes = N or cutoff = F");
    expect_vehicle_error("[flexbody beam]\nstiffness = beam.sti\nmass = beam.mas\ndofs = beam.dof\n"
                         "interface = 1 41 99999\nmodes = 2\n",
                         "vehicle.ini:1: [flexbody beam]: tests/out/flex/beam.dof: interface node "
                         "99999 is not in the DOF map");
    expect_vehicle_error(
        "[flexbody beam]\nstiffness = nothere.sti\nmass = beam.mas\ndofs = beam.dof\n"
        "interface = 1\nmodes = 2\n",
        "tests/out/flex/nothere.sti: cannot read: No such file");
}

/* test_beam_free_free writes the beam's files that the three tests after it read */
int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_files),
        cmocka_unit_test(test_beam_free_free),
        cmocka_unit_test(test_beam_convergence),
        cmocka_unit_test(test_cantilever_static),
        cmocka_unit_test(test_plate_simply_supported),
        cmocka_unit_test(test_matrix_market),
        cmocka_unit_test(test_progress),
        cmocka_unit_test(test_vehicle_free_flexbody),
        cmocka_unit_test(test_vehicle_beam_on_springs),
        cmocka_unit_test(test_vehicle_flex_jacobian),
        cmocka_unit_test(test_vehicle_flex_cache),
        cmocka_unit_test(test_vehicle_flex_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
