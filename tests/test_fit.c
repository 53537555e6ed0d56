/* Model updating and identification (src/fit): mode targets that follow their modes through a
 * crossing, the metro-car update against Table 1 of Martinod et al. (2012) (several starts, the
 * same optimum), the updated constants files, the damper state from a damping ratio, a damper law
 * from a force-velocity table, frequency-response targets against the exact linear response,
 * two optima reported as such, gradient-based and global algorithms, the fitted file, and every
 * error path of the reader and of rc_fit_run. Tolerances are stated next to each assertion. */
#include <sys/stat.h>
#include <unistd.h>

#include "test_util.h"

/* a loaded fit: the fit file, the model file (may be the same) and the model */
typedef struct loaded {
    rc_conf *fconf, *mconf;
    rc_model *model;
    rc_fit *fit;
    int read_status;
    char err[RC_ERRMSG_MAX];
} loaded;

static void unload(loaded *L)
{
    rc_fit_free(L->fit);
    rc_model_free(L->model);
    if (L->mconf != L->fconf)
        rc_conf_free(L->mconf);
    rc_conf_free(L->fconf);
    memset(L, 0, sizeof *L);
}

/* Reads a fit (from a file, or from text named path) as `ridecont fit` does; the model's [run]
 * keys become run keys. Returns the status of rc_fit_read (the message in L->err). */
static int load_fit(loaded *L, const char *path, const char *text)
{
    memset(L, 0, sizeof *L);
    rc_error err;
    rc_error_clear(&err);
    L->fconf = text ? rc_conf_read_string(text, path, &err) : rc_conf_read(path, &err);
    if (!L->fconf)
        print_error("%s\n", err.msg);
    assert_non_null(L->fconf);
    char mpath[4096];
    int st = rc_fit_model_path(L->fconf, mpath, sizeof mpath, &err);
    if (st) {
        snprintf(L->err, sizeof L->err, "%s", err.msg);
        return L->read_status = st;
    }
    if (!strcmp(mpath, L->fconf->path))
        L->mconf = L->fconf;
    else
        L->mconf = rc_conf_read(mpath, &err);
    assert_non_null(L->mconf);
    rc_model_options opt = {.incdir = "", .linear = 0};
    L->model = rc_model_load(L->mconf, &opt, NULL, &err);
    if (!L->model)
        print_error("%s\n", err.msg);
    assert_non_null(L->model);
    L->fit = rc_fit_create(rc_model_vehicle(L->model));
    assert_non_null(L->fit);
    rc_conf_sec *run = rc_conf_find(L->mconf, "run", NULL);
    for (int k = 0; run && k < run->nkv; k++) {
        run->kv[k].used = 1;
        if (rc_strcasecmp(run->kv[k].key, "model"))
            assert_int_equal(rc_fit_add_run_key(L->fit, run->kv[k].key, run->kv[k].value), 0);
    }
    st = rc_fit_read(L->fit, L->fconf);
    snprintf(L->err, sizeof L->err, "%s", rc_errmsg(L->fit));
    return L->read_status = st;
}

static const rc_fit_param *param(const rc_fit *f, const char *name)
{
    for (int i = 0; i < rc_fit_nfree(f); i++)
        if (!strcmp(rc_fit_param_get(f, i)->name, name))
            return rc_fit_param_get(f, i);
    fail_msg("no free parameter %s", name);
    return NULL;
}

static void expect_contains(const char *msg, const char *part)
{
    if (!strstr(msg, part))
        fail_msg("message '%s' does not contain '%s'", msg, part);
}

/* ---------------------------------------------------------------------------------------------
 * doc/fit.md lists every key the reader accepts, in the table of its section
 * ------------------------------------------------------------------------------------------- */
static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    if (b && fread(b, 1, (size_t)n, fp) != (size_t)n) {
        free(b);
        b = NULL;
    }
    if (b)
        b[n] = '\0';
    fclose(fp);
    return b;
}

static void test_keys_documented(void **state)
{
    (void)state;
    char *doc = slurp("doc/fit.md");
    assert_non_null(doc);
    const char *const *lists[3] = {rc_fit_fit_keys(), rc_fit_free_keys(), rc_fit_target_keys()};
    const char *heads[3] = {"### `[fit]` keys", "### `[free NAME]` keys",
                            "### `[target NAME]` keys"};
    int total = 0;
    for (int l = 0; l < 3; l++) {
        char *a = strstr(doc, heads[l]);
        if (!a)
            fail_msg("doc/fit.md has no heading '%s'", heads[l]);
        /* the section runs to the next heading: end the string there for the search */
        char *b = strstr(a + 4, "\n### "), saved = 0;
        if (b) {
            saved = *b;
            *b = '\0';
        }
        for (const char *const *k = lists[l]; *k; k++, total++) {
            char want[128];
            snprintf(want, sizeof want, "| `%s` |", strchr(*k, '.') + 1);
            if (!strstr(a, want))
                fail_msg("doc/fit.md, section '%s', has no row for %s", heads[l], *k);
        }
        if (b)
            *b = saved;
    }
    /* rc_fit_keys() is the three lists together, each "type.key" */
    int n = 0;
    for (const char *const *k = rc_fit_keys(); *k; k++, n++)
        assert_non_null(strchr(*k, '.'));
    assert_int_equal(n, total);
    assert_true(rc_fit_is_key("algorithm") && rc_fit_is_key("MAXEVAL") && !rc_fit_is_key("lower"));
    free(doc);
}

/* ---------------------------------------------------------------------------------------------
 * targets follow their modes by shape through a crossing
 * ------------------------------------------------------------------------------------------- */
/* one body of 10 kg on a lateral spring ky (1.0 Hz at the start) and a vertical spring kz
 * (1.5 Hz); the targets move the lateral mode to 2.0 Hz and the vertical one to 1.2 Hz: the
 * two cross, so at the optimum the lowest mode is the vertical one */
#define CROSS_MODEL                                                                                \
    "[parameter ky]\nvalue = 394.784176043574\n[parameter kz]\nvalue = 888.264396098042\n"         \
    "[body a]\nmass = 10\ndofs = y, z\n"                                                           \
    "[element sy]\nlaw = spring\nfrom = a\nto = ground\ndirection = y\nk = ky\n"                   \
    "[element sz]\nlaw = spring\nfrom = a\nto = ground\ndirection = z\nk = kz\n"
#define CROSS_FREE                                                                                 \
    "[free ky]\nlower = 100\nupper = 5000\nscale = log\n"                                          \
    "[free kz]\nlower = 100\nupper = 5000\nscale = log\n"

static void test_crossing_modes(void **state)
{
    (void)state;
    const double ky = 10 * pow(2 * M_PI * 2.0, 2), kz = 10 * pow(2 * M_PI * 1.2, 2);
    /* by name and by index (the lateral mode is the first at the start) */
    const char *sel[2] = {"mode = a lateral\n", "index = 1\n"};
    for (int v = 0; v < 2; v++) {
        char text[4096];
        snprintf(text, sizeof text,
                 CROSS_MODEL "[fit]\nxtol = 1e-10\n" CROSS_FREE
                             "[target lat]\ntype = frequency\n%svalue = 2.0\n"
                             "[target vert]\ntype = frequency\nmode = a bounce\nvalue = 1.2\n",
                 sel[v]);
        loaded L;
        assert_int_equal(load_fit(&L, "cross.ini", text), 0);
        int st = rc_fit_run(L.fit);
        if (st)
            print_error("%s\n", rc_errmsg(L.fit));
        assert_int_equal(st, RC_OK);
        /* exact stiffnesses to 1e-7 (the fit converges to 1e-10 of the log range) */
        assert_rel(param(L.fit, "ky")->value, ky, 1e-7);
        assert_rel(param(L.fit, "kz")->value, kz, 1e-7);
        const rc_fit_resid *r0 = rc_fit_resid_get(L.fit, 0), *r1 = rc_fit_resid_get(L.fit, 1);
        assert_string_equal(r0->what, "a lateral (undamped)");
        assert_string_equal(r0->matched, "a lateral");
        assert_string_equal(r1->matched, "a bounce");
        assert_rel(r0->mac, 1, 1e-12); /* uncoupled: the shapes do not change */
        assert_rel(r0->model, 2.0, 1e-8);
        assert_rel(r1->model, 1.2, 1e-8);
        /* sorted by frequency the order changed: a target by sorted index would have swapped */
        rc_modal *md = rc_modal_create(rc_model_vehicle(L.model));
        double p[3];
        rc_fit_get_pars(L.fit, p);
        assert_int_equal(rc_modal_compute(md, p), 0);
        assert_string_equal(rc_modal_mode(md, RC_MODES_UNDAMPED, 0)->name, "a bounce");
        assert_string_equal(rc_modal_mode(md, RC_MODES_UNDAMPED, 1)->name, "a lateral");
        rc_modal_free(md);
        /* 2 targets, 2 parameters, no sigma: no uncertainties, condition number 1 (uncoupled) */
        assert_true(isnan(param(L.fit, "ky")->sigma));
        assert_rel(rc_fit_condition(L.fit), 1, 1e-4);
        assert_int_equal(rc_fit_nlopt_result(L.fit) > 0, 1);
        unload(&L);
    }
}

/* ---------------------------------------------------------------------------------------------
 * the metro car against Table 1
 * ------------------------------------------------------------------------------------------- */
static const char *const kModes[5] = {"carbody lower roll", "carbody bounce", "carbody yaw",
                                      "carbody upper roll", "carbody pitch"};
static const double kTable1[5] = {0.80, 1.47, 1.68, 1.80, 2.10};

static void test_rail_update(void **state)
{
    (void)state;
    loaded L;
    assert_int_equal(load_fit(&L, "demos/rail-update/rail-update.ini", NULL), 0);
    assert_int_equal(rc_fit_run(L.fit), RC_OK);
    /* every carbody mode on its Table 1 value (the fit is exact: 5 parameters, 5 targets; to
     * 1e-8, far inside the 0.5 % asked for; the paper's own models reached 2.33 %) */
    assert_int_equal(rc_fit_nresid(L.fit), 5);
    for (int i = 0; i < 5; i++) {
        const rc_fit_resid *r = rc_fit_resid_get(L.fit, i);
        assert_rel(r->model, kTable1[i], 1e-8);
        assert_string_equal(r->matched, kModes[i]);
        assert_true(r->mac > 0.9); /* shapes stay close to the Appendix-A ones */
    }
    /* the fitted values (stored in demos/rail-update/expected.txt; 1e-5: the optimum is
     * located to xtol = 1e-9 of the log ranges and the condition number is 5.5) and their
     * plausibility against tests/data/reference/README.md (0.63 MN/m, 0.35 MN/m, 1.9 m, roll
     * radius of gyration 1.2 m, pitch/yaw radius 0.70 a) */
    const double m = 24486.4, a = 7.5;
    assert_rel(param(L.fit, "k_air_z")->value, 631568.14, 1e-5);
    assert_rel(param(L.fit, "k_air_y")->value, 344298.53, 1e-5);
    assert_rel(param(L.fit, "h_cg")->value, 1.8922345, 1e-5);
    assert_rel(param(L.fit, "Ixx_carbody")->value, 34759.44, 1e-5);
    assert_rel(param(L.fit, "Iyy_carbody")->value, 670378.51, 1e-5);
    assert_rel(param(L.fit, "k_air_z")->value, 0.63e6, 0.01);
    assert_rel(param(L.fit, "k_air_y")->value, 0.35e6, 0.02);
    assert_rel(param(L.fit, "h_cg")->value, 1.9, 0.01);
    assert_rel(sqrt(param(L.fit, "Ixx_carbody")->value / m), 1.2, 0.01);
    assert_rel(sqrt(param(L.fit, "Iyy_carbody")->value / m) / a, 0.70, 0.01);
    /* tied parameters: k_air_x follows k_air_y, Izz keeps its ratio to Iyy */
    double p[64];
    rc_system *sys = rc_model_system(L.model);
    assert_true(rc_system_npar(sys) <= 64);
    rc_fit_get_pars(L.fit, p);
    assert_rel(p[rc_system_find_par(sys, "k_air_x")], p[rc_system_find_par(sys, "k_air_y")], 1e-14);
    assert_rel(p[rc_system_find_par(sys, "Izz_carbody")] /
                   p[rc_system_find_par(sys, "Iyy_carbody")],
               1.00598e6 / 1.00851e6, 1e-12);
    /* eight starts, one optimum; well conditioned, nothing flagged */
    assert_int_equal(rc_fit_nstarts(L.fit), 8);
    assert_int_equal(rc_fit_noptima(L.fit), 1);
    for (int s = 0; s < 8; s++) {
        const rc_fit_start *st = rc_fit_start_get(L.fit, s);
        assert_true(st->same);
        assert_true(st->objective < 1e-15);
        assert_rel(st->x[0], 631568.14, 1e-4);
    }
    assert_true(rc_fit_condition(L.fit) > 5 && rc_fit_condition(L.fit) < 6.5);
    for (int j = 0; j < rc_fit_nfree(L.fit); j++)
        assert_int_equal(rc_fit_param_get(L.fit, j)->flags, 0);
    /* sensitivities: bounce depends on the vertical stiffness alone (0.41 per unit log
     * change, about 1/2 as for sqrt(k/m) with the primary spring in series), yaw not on the
     * height of the centre of gravity */
    const double *D = rc_fit_sensitivity(L.fit);
    assert_true(D[1 + 5 * 0] > 0.35 && D[1 + 5 * 0] < 0.5);
    assert_true(fabs(D[1 + 5 * 1]) < 1e-6 && fabs(D[1 + 5 * 2]) < 1e-6);
    assert_true(fabs(D[2 + 5 * 2]) < 1e-6);
    assert_int_equal(rc_fit_nlopt_result(L.fit), 4); /* XTOL_REACHED */
    assert_string_equal(rc_fit_result_name(4), "XTOL_REACHED");
    unload(&L);
}

/* a global search with a local polish, and a gradient-based algorithm (differences) */
static void test_global_and_gradient(void **state)
{
    (void)state;
    loaded L;
    assert_int_equal(load_fit(&L, "demos/rail-update/rail-update.ini", NULL), 0);
    assert_int_equal(rc_fit_set(L.fit, "algorithm", "GN_DIRECT_L"), 0);
    assert_int_equal(rc_fit_set(L.fit, "polish", "ln_bobyqa"), 0); /* any case */
    assert_int_equal(rc_fit_set(L.fit, "maxeval", "400"), 0);
    assert_int_equal(rc_fit_set(L.fit, "starts", "1"), 0);
    assert_int_equal(rc_fit_run(L.fit), RC_OK);
    assert_string_equal(rc_fit_algorithm_str(L.fit), "GN_DIRECT_L then LN_BOBYQA");
    /* the same optimum as the local fit (1e-5) */
    assert_rel(param(L.fit, "k_air_z")->value, 631568.14, 1e-5);
    assert_rel(param(L.fit, "Iyy_carbody")->value, 670378.51, 1e-5);
    unload(&L);
    /* LD_SLSQP on the crossing problem: gradients by central differences */
    assert_int_equal(load_fit(&L, "cross.ini",
                              CROSS_MODEL "[fit]\nalgorithm = LD_SLSQP\nxtol = 1e-10\n" CROSS_FREE
                                          "[target lat]\ntype = frequency\nmode = a lateral\n"
                                          "value = 2.0\n[target vert]\ntype = frequency\n"
                                          "mode = a bounce\nvalue = 1.2\n"),
                     0);
    assert_int_equal(rc_fit_run(L.fit), RC_OK);
    /* 1e-6: the finite-difference gradient limits the final accuracy */
    assert_rel(param(L.fit, "ky")->value, 10 * pow(2 * M_PI * 2.0, 2), 1e-6);
    assert_rel(param(L.fit, "kz")->value, 10 * pow(2 * M_PI * 1.2, 2), 1e-6);
    unload(&L);
}

/* the shipped models are the updated ones: `ridecont modes constants/rail-full.ini` gives the
 * five carbody modes within 0.5 % of Table 1 (asserted to 1e-6: the file holds the fitted
 * values to 8 digits); the half model its three, the quarter model its bounce */
static void test_updated_constants(void **state)
{
    (void)state;
    const char *files[3] = {"constants/rail-full.ini", "constants/rail-half.ini",
                            "constants/rail-quarter.ini"};
    const int nmode[3] = {5, 3, 1};
    const int which[3][5] = {{0, 1, 2, 3, 4}, {0, 1, 3, -1, -1}, {1, -1, -1, -1, -1}};
    const double tol[3] = {1e-6, 1e-6, 1e-3};
    for (int f = 0; f < 3; f++) {
        rc_error err;
        rc_error_clear(&err);
        rc_conf *c = rc_conf_read(files[f], &err);
        assert_non_null(c);
        rc_model_options opt = {.incdir = "", .linear = 0};
        rc_model *m = rc_model_load(c, &opt, NULL, &err);
        assert_non_null(m);
        rc_system *sys = rc_model_system(m);
        rc_modal *md = rc_modal_create(rc_model_vehicle(m));
        double p[64];
        rc_system_get_pars(sys, p);
        assert_int_equal(rc_modal_compute(md, p), 0);
        for (int k = 0; k < nmode[f]; k++) {
            int t = which[f][k];
            int i = rc_modal_find(md, RC_MODES_UNDAMPED, kModes[t]);
            assert_true(i >= 0);
            double fr = rc_modal_mode(md, RC_MODES_UNDAMPED, i)->freq;
            print_message("  %-28s %-20s %.6f Hz  Table 1 %.2f Hz  %+.4f %%\n", files[f], kModes[t],
                          fr, kTable1[t], 100 * (fr / kTable1[t] - 1));
            assert_true(fabs(fr / kTable1[t] - 1) < 0.005);
            assert_rel(fr, kTable1[t], tol[f]);
        }
        rc_modal_free(md);
        rc_model_free(m);
        rc_conf_free(c);
    }
}

/* ---------------------------------------------------------------------------------------------
 * the secondary dampers' state from the bounce mode
 * ------------------------------------------------------------------------------------------- */
static void test_damper_state(void **state)
{
    (void)state;
    /* the "measurement": the damped bounce mode at eps2 = 0.4, noise-free */
    rc_error err;
    rc_error_clear(&err);
    rc_conf *c = rc_conf_read("constants/rail-full.ini", &err);
    rc_model_options opt = {.incdir = "", .linear = 0};
    rc_model *m = rc_model_load(c, &opt, NULL, &err);
    assert_non_null(m);
    rc_system *sys = rc_model_system(m);
    double p[64];
    rc_system_get_pars(sys, p);
    p[rc_system_find_par(sys, "eps2")] = 0.4;
    rc_modal *md = rc_modal_create(rc_model_vehicle(m));
    assert_int_equal(rc_modal_compute(md, p), 0);
    const rc_mode *b =
        rc_modal_mode(md, RC_MODES_DAMPED, rc_modal_find(md, RC_MODES_DAMPED, "carbody bounce"));
    double fn = b->freq, zeta = b->zeta;
    rc_modal_free(md);
    rc_model_free(m);
    rc_conf_free(c);
    char text[2048];
    snprintf(text, sizeof text,
             "[fit]\nmodel = %s/constants/rail-full.ini\nxtol = 1e-10\n"
             "[free eps2]\nlower = 0.01\nupper = 1.5\n"
             "[target f]\ntype = frequency\nmodes = damped\nmode = carbody bounce\n"
             "value = %.17g\nsigma = %.17g\n"
             "[target zeta]\ntype = damping\nmode = carbody bounce\nvalue = %.17g\n"
             "sigma = %.17g\n",
             getcwd((char[4096]){0}, 4096), fn, 0.01 * fn, zeta, 0.01 * zeta);
    loaded L;
    assert_int_equal(load_fit(&L, "state.ini", text), 0);
    int st = rc_fit_run(L.fit);
    if (st)
        print_error("%s\n", rc_errmsg(L.fit));
    assert_int_equal(st, RC_OK);
    const rc_fit_param *e = param(L.fit, "eps2");
    assert_rel(e->start, 1.0, 0);
    /* back to 0.4 (1e-7; the data are exact) */
    assert_rel(e->value, 0.4, 1e-7);
    /* 1 % on the damping ratio makes about 1.1 % on eps2 (the damping ratio is nearly
     * proportional to eps2, with a small offset from the primary dampers); the frequency
     * hardly depends on eps2 and adds nothing */
    assert_false(rc_fit_sigma_scaled(L.fit));
    assert_true(e->sigma / e->value > 0.009 && e->sigma / e->value < 0.013);
    const double *D = rc_fit_sensitivity(L.fit);
    assert_true(fabs(D[0]) < 0.05 * fabs(D[1]));
    unload(&L);
}

/* ---------------------------------------------------------------------------------------------
 * a damper law from a force-velocity table
 * ------------------------------------------------------------------------------------------- */
static void test_damper_law(void **state)
{
    (void)state;
    loaded L;
    assert_int_equal(load_fit(&L, "demos/damper-fit/damper-fit.ini", NULL), 0);
    rc_system *sys = rc_model_system(L.model);
    rc_vehicle *veh = rc_model_vehicle(L.model);
    const char *names[5] = {"cr", "cj", "crh", "cjh", "vk"};
    const double truth[5] = {13000, 5500, 6000, 2500, 0.3};
    /* the stored table is the law at the true parameters plus noise of 60 N: the normalized
     * deviations have an rms near 1 (0.5..1.5 for 17 points) and none beyond 4 sigma */
    double p[16];
    rc_system_get_pars(sys, p);
    for (int k = 0; k < 5; k++)
        p[rc_system_find_par(sys, names[k])] = truth[k];
    rc_vehicle_work *w = rc_vehicle_work_create(veh);
    int e = rc_vehicle_find_element(veh, "test_damper");
    assert_true(e >= 0);
    assert_int_equal(rc_vehicle_find_element(veh, "TEST_DAMPER"), e);
    assert_int_equal(rc_vehicle_find_element(veh, "none"), -1);
    assert_string_equal(rc_vehicle_element_name(veh, e), "test_damper");
    double ss = 0, mx = 0;
    int n = rc_fit_nresid(L.fit);
    assert_int_equal(n, 17);
    for (int i = 0; i < n; i++) {
        const rc_fit_resid *r = rc_fit_resid_get(L.fit, i);
        double F;
        assert_int_equal(rc_vehicle_element_force(veh, w, e, p, 0, r->at, &F), 0);
        double z = (r->value - F) / 60;
        ss += z * z;
        mx = fmax(mx, fabs(z));
    }
    /* a spring law is not a damper */
    assert_int_equal(rc_vehicle_element_depends(veh, rc_vehicle_find_element(veh, "rig_spring")),
                     RC_LAW_OF_S);
    rc_vehicle_work_free(w);
    assert_true(sqrt(ss / n) > 0.5 && sqrt(ss / n) < 1.5);
    assert_true(mx < 4);
    int st = rc_fit_run(L.fit);
    if (st)
        print_error("%s\n", rc_errmsg(L.fit));
    assert_int_equal(st, RC_OK);
    /* recovered within the noise: each parameter within 3 of its standard uncertainties
     * (absolute, from sigma = 60 N), and those uncertainties are a few percent */
    for (int k = 0; k < 5; k++) {
        const rc_fit_param *q = param(L.fit, names[k]);
        print_message("  %-4s true %-8g fitted %-10.6g +- %-8.3g (%+.2f sigma)\n", names[k],
                      truth[k], q->value, q->sigma, (q->value - truth[k]) / q->sigma);
        assert_true(isfinite(q->sigma) && q->sigma > 0);
        assert_true(fabs(q->value - truth[k]) <= 3 * q->sigma);
        assert_true(q->sigma / truth[k] < 0.06);
    }
    /* the residuals are consistent with the noise: S / (m - n) = 12.6 / 12 */
    assert_true(rc_fit_objective(L.fit) / (17 - 5) > 0.5 && rc_fit_objective(L.fit) / (17 - 5) < 2);
    assert_int_equal(rc_fit_noptima(L.fit), 1);
    unload(&L);
}

/* ---------------------------------------------------------------------------------------------
 * frequency-response targets against the exact linear response
 * ------------------------------------------------------------------------------------------- */
#define OSC_MODEL                                                                                  \
    "[parameter freq]\nvalue = 0.5\n[parameter k]\nvalue = 3000\n[parameter c]\nvalue = 200\n"     \
    "[body mass]\nmass = 100\ndofs = z\n"                                                          \
    "[element spring]\nlaw = spring\nfrom = mass\nto = ground\ndirection = z\nk = k\n"             \
    "[element damper]\nlaw = damper\nfrom = mass\nto = ground\ndirection = z\nc = c\n"             \
    "[input push]\ntype = force\nbody = mass\ndirection = z\namplitude = 100\n"                    \
    "frequency = freq\n"                                                                           \
    "[output x]\nquantity = displacement\nbody = mass\ndirection = z\n"                            \
    "[run]\nparameter = freq\nSTOP = 3\n"

static double osc_amp(double k, double c, double f)
{
    double w = 2 * M_PI * f;
    return 100 / hypot(k - 100 * w * w, c * w);
}

static void test_response_targets(void **state)
{
    (void)state;
    /* true k = 4200, c = 260: the amplitude at 1.2 Hz by a single periodic solve, the maximum
     * at 0.8 Hz at the end of a continuation from 0.5 Hz */
    char text[4096];
    snprintf(text, sizeof text,
             OSC_MODEL "[fit]\nxtol = 1e-10\n[free k]\nlower = 1000\nupper = 10000\nscale = log\n"
                       "[free c]\nlower = 50\nupper = 1000\nscale = log\n"
                       "[target a12]\ntype = response\noutput = x\nmeasure = amplitude\n"
                       "at = 1.2\nvalue = %.17g\n"
                       "[target a08]\ntype = response\noutput = x\nmeasure = max\nat = 0.8\n"
                       "method = continuation\nvalue = %.17g\n",
             osc_amp(4200, 260, 1.2), osc_amp(4200, 260, 0.8));
    loaded L;
    assert_int_equal(load_fit(&L, "osc.ini", text), 0);
    int st = rc_fit_run(L.fit);
    if (st)
        print_error("%s\n", rc_errmsg(L.fit));
    assert_int_equal(st, RC_OK);
    /* the start's values are the exact responses at k = 3000, c = 200 (collocation: 1e-8) */
    assert_rel(rc_fit_resid_get(L.fit, 0)->start, osc_amp(3000, 200, 1.2), 1e-8);
    assert_rel(rc_fit_resid_get(L.fit, 1)->start, osc_amp(3000, 200, 0.8), 1e-8);
    /* recovered to 1e-6 (collocation error and the exactly determined fit) */
    assert_rel(param(L.fit, "k")->value, 4200, 1e-6);
    assert_rel(param(L.fit, "c")->value, 260, 1e-6);
    expect_contains(rc_fit_resid_get(L.fit, 0)->what, "amplitude(x) at freq = 1.2");
    unload(&L);
    /* a target parameter that is not the run parameter; a frequency the branch never reaches */
    snprintf(text, sizeof text,
             OSC_MODEL "[fit]\n[free c]\nlower = 50\nupper = 1000\n"
                       "[target a]\ntype = response\noutput = x\nat = 1.2\nvalue = 0.01\n"
                       "method = continuation\nparameter = freq\n");
    assert_int_equal(load_fit(&L, "osc.ini", text), 0);
    assert_int_equal(rc_fit_add_run_key(L.fit, "NMX", "2"), 0);
    assert_int_equal(rc_fit_run(L.fit), RC_ERR_CONVERGENCE);
    expect_contains(rc_errmsg(L.fit), "the periodic response at freq = 1.2 was not found");
    expect_contains(rc_errmsg(L.fit), "c = 200");
    unload(&L);
    /* run keys are validated when added */
    assert_int_equal(load_fit(&L, "osc.ini",
                              OSC_MODEL "[free c]\nlower = 50\nupper = 1000\n"
                                        "[target a]\ntype = response\noutput = x\n"
                                        "at = 1.2\nvalue = 0.01\n"),
                     0);
    assert_int_not_equal(rc_fit_add_run_key(L.fit, "NTST", "-3"), 0);
    assert_int_not_equal(rc_fit_add_run_key(L.fit, "bogus", "1"), 0);
    unload(&L);
}

/* ---------------------------------------------------------------------------------------------
 * two optima: the starts say so
 * ------------------------------------------------------------------------------------------- */
static void test_two_optima(void **state)
{
    (void)state;
    /* the pitch stiffness of springs at x = +-xs is 2 k xs^2: xs = +a and -a fit equally */
    const char *text = "[parameter xs]\nvalue = 0.7\n"
                       "[body b]\nmass = 1\ndofs = z, pitch\nIyy = 1\n"
                       "[element s1]\nlaw = spring\nfrom = b\nto = ground\npoint = xs, 0, 0\n"
                       "direction = z\nk = 1000\n"
                       "[element s2]\nlaw = spring\nfrom = b\nto = ground\npoint = -xs, 0, 0\n"
                       "direction = z\nk = 1000\n"
                       "[fit]\nstarts = 6\nxtol = 1e-10\n"
                       "[free xs]\nlower = -2\nupper = 2\n"
                       "[target pitch]\ntype = frequency\nmode = b pitch\nvalue = 6\n";
    loaded L;
    assert_int_equal(load_fit(&L, "two.ini", text), 0);
    int st = rc_fit_run(L.fit);
    if (st)
        print_error("%s\n", rc_errmsg(L.fit));
    assert_int_equal(st, RC_OK);
    /* pitch: sqrt(2 1000 xs^2 / Iyy) = 2 pi 6 (the springs at +-xs do not couple it to bounce) */
    double a = 2 * M_PI * 6 / sqrt(2000.0);
    assert_rel(fabs(param(L.fit, "xs")->value), a, 1e-7);
    assert_true(rc_fit_noptima(L.fit) >= 2);
    int plus = 0, minus = 0, same = 0;
    for (int s = 0; s < rc_fit_nstarts(L.fit); s++) {
        const rc_fit_start *sp = rc_fit_start_get(L.fit, s);
        plus += fabs(sp->x[0] - a) < 1e-5;
        minus += fabs(sp->x[0] + a) < 1e-5;
        same += sp->same;
    }
    assert_true(plus >= 1 && minus >= 1);
    assert_true(same < rc_fit_nstarts(L.fit));
    assert_rel(rc_fit_start_get(L.fit, 0)->x0[0], 0.7, 1e-12);
    unload(&L);
}

/* ---------------------------------------------------------------------------------------------
 * the fitted file
 * ------------------------------------------------------------------------------------------- */
static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

static void test_write(void **state)
{
    (void)state;
    char dir[200];
    test_tmp_template(dir, sizeof dir, "ridecont-fit");
    assert_non_null(mkdtemp(dir));
    char in[256], out[256], model[256], fitf[256];
    snprintf(in, sizeof in, "%s/cross.ini", dir);
    snprintf(out, sizeof out, "%s/cross-fitted.ini", dir);
    const char *text = "; the crossing model\n" CROSS_MODEL "[fit]\nxtol = 1e-10\n" CROSS_FREE
                       "[target lat]\ntype = frequency\nmode = a lateral\nvalue = 2.0\n"
                       "[target vert]  ; a comment\ntype = frequency\nmode = a bounce\n"
                       "value = 1.2\n[run]\nNTST = 20\n";
    write_file(in, text);
    loaded L;
    assert_int_equal(load_fit(&L, in, NULL), 0);
    assert_int_equal(rc_fit_run(L.fit), RC_OK);
    assert_int_equal(rc_fit_write(L.fit, L.mconf, out, 0, "ridecont fit cross.ini -o x"), 0);
    /* again: refused without force, accepted with it */
    assert_int_equal(rc_fit_write(L.fit, L.mconf, out, 0, NULL), RC_ERR_IO);
    /* in library terms: the command-line option is the CLI's to name */
    expect_contains(rc_fit_errmsg(L.fit), "exists and replacing it was not asked for");
    assert_null(strstr(rc_fit_errmsg(L.fit), "--"));
    assert_int_equal(rc_fit_check_output(L.fit, L.mconf, out, 0), RC_ERR_IO);
    assert_int_equal(rc_fit_write(L.fit, L.mconf, out, 1, "ridecont fit cross.ini -o x"), 0);
    /* never onto the model or the fit file, also through another spelling of the path */
    char other[300];
    snprintf(other, sizeof other, "%s/./cross.ini", dir);
    assert_int_equal(rc_fit_write(L.fit, L.mconf, other, 1, NULL), RC_ERR_ARG);
    expect_contains(rc_errmsg(L.fit), "is the model file itself");
    snprintf(other, sizeof other, "%s/no/such/dir/x.ini", dir);
    assert_int_equal(rc_fit_write(L.fit, L.mconf, other, 1, NULL), RC_ERR_IO);
    char *orig = slurp(in);
    assert_string_equal(orig, text); /* the original is untouched */
    free(orig);
    /* the written file: a plain model with the fitted values and the record */
    char *w = slurp(out);
    expect_contains(w, "; ---- model updating: written by ridecont fit");
    expect_contains(w, "; command: ridecont fit cross.ini -o x");
    expect_contains(w, "fitted (was 394.784176043574)");
    assert_null(strstr(w, "[fit]"));
    assert_null(strstr(w, "[target"));
    assert_null(strstr(w, "[free"));
    expect_contains(w, "[run]\nNTST = 20\n");
    free(w);
    rc_error err;
    rc_conf *c = rc_conf_read(out, &err);
    assert_non_null(c);
    rc_model_options opt = {.incdir = "", .linear = 0};
    rc_model *m = rc_model_load(c, &opt, NULL, &err);
    assert_non_null(m);
    rc_conf_find(c, "run", NULL)->kv[0].used = 1;
    assert_int_equal(rc_conf_check_unused(c, &err), 0);
    rc_system *sys = rc_model_system(m);
    /* the values to the 8 digits written */
    assert_rel(rc_system_par_value(sys, rc_system_find_par(sys, "ky")), param(L.fit, "ky")->value,
               1e-8);
    assert_rel(rc_system_par_value(sys, rc_system_find_par(sys, "kz")), param(L.fit, "kz")->value,
               1e-8);
    rc_model_free(m);
    rc_conf_free(c);
    unload(&L);
    /* a separate model file: the output may not replace it or the fit file; parameters
     * without a [parameter] section (excitation) are appended */
    snprintf(model, sizeof model, "%s/m.ini", dir);
    snprintf(fitf, sizeof fitf, "%s/f.ini", dir);
    write_file(model, CROSS_MODEL);
    write_file(fitf, "[fit]\nmodel = m.ini\n[free excitation]\nlower = 0.5\nupper = 2\n"
                     "[free kz]\nlower = 100\nupper = 5000\n"
                     "[target vert]\ntype = frequency\nmode = a bounce\nvalue = 1.2\n");
    assert_int_equal(load_fit(&L, fitf, NULL), 0);
    assert_int_equal(rc_fit_set(L.fit, "unidentifiable", "warn"), 0);
    assert_int_equal(rc_fit_run(L.fit), RC_OK);
    /* excitation moves no mode: flagged, not silently fitted */
    assert_true(param(L.fit, "excitation")->flags & RC_FIT_INSENSITIVE);
    assert_false(param(L.fit, "kz")->flags);
    assert_true(isinf(rc_fit_condition(L.fit)));
    assert_int_equal(rc_fit_write(L.fit, L.mconf, model, 1, NULL), RC_ERR_ARG);
    assert_int_equal(rc_fit_write(L.fit, L.mconf, fitf, 1, NULL), RC_ERR_ARG);
    expect_contains(rc_errmsg(L.fit), "is the fit file itself");
    assert_int_equal(rc_fit_write(L.fit, L.mconf, out, 1, NULL), 0);
    w = slurp(out);
    expect_contains(w, "[parameter excitation]\nvalue = ");
    expect_contains(w, "NOT IDENTIFIABLE");
    free(w);
    unload(&L);
    unlink(in);
    unlink(out);
    unlink(model);
    unlink(fitf);
    rmdir(dir);
}

/* ---------------------------------------------------------------------------------------------
 * errors: reading, resolving, NLopt
 * ------------------------------------------------------------------------------------------- */
static void read_error(const char *fit_sections, const char *part)
{
    char text[4096];
    snprintf(text, sizeof text, CROSS_MODEL "%s", fit_sections);
    loaded L;
    int st = load_fit(&L, "bad.ini", text);
    if (st == 0)
        fail_msg("no error for:\n%s", fit_sections);
    assert_int_equal(st, RC_ERR_CONFIG);
    expect_contains(L.err, part);
    expect_contains(L.err, "bad.ini:");
    unload(&L);
}

static void run_error(const char *fit_sections, int status, const char *part)
{
    char text[4096];
    snprintf(text, sizeof text, CROSS_MODEL "%s", fit_sections);
    loaded L;
    int st = load_fit(&L, "bad.ini", text);
    if (st)
        fail_msg("read error '%s' for:\n%s", L.err, fit_sections);
    st = rc_fit_run(L.fit);
    if (st != status)
        fail_msg("status %d (%s), expected %d, for:\n%s", st, rc_errmsg(L.fit), status,
                 fit_sections);
    expect_contains(rc_errmsg(L.fit), part);
    if (status == RC_ERR_CONFIG) { /* refused before optimizing: no results */
        assert_int_equal(rc_fit_nstarts(L.fit), 0);
        double p[4];
        assert_int_equal(rc_fit_get_pars(L.fit, p), RC_ERR_ARG);
    }
    unload(&L);
}

#define T_LAT  "[target lat]\ntype = frequency\nmode = a lateral\nvalue = 2.0\n"
#define T_VERT "[target vert]\ntype = frequency\nmode = a bounce\nvalue = 1.2\n"

static void test_errors(void **state)
{
    (void)state;
    /* free parameters */
    read_error("[free ky]\nlower = 100\n" T_LAT, "bad.ini:20: [free ky]: a free parameter needs "
                                                 "bounds: missing key 'upper'");
    read_error("[free ky]\nupper = 100\n" T_LAT, "missing key 'lower'");
    read_error("[free ky]\nlower = 600\nupper = 500\n" T_LAT,
               "bad.ini:22: [free ky]: lower = 600 must be less than upper = 500");
    read_error("[free ky]\nlower = 0\nupper = 500\nscale = log\n" T_LAT,
               "scale = log needs lower > 0");
    read_error("[free ky]\nlower = 1\nupper = 500\nscale = cubic\n" T_LAT,
               "scale = 'cubic' is not linear or log");
    read_error("[free kk]\nlower = 1\nupper = 500\n" T_LAT, "'kk' is not a parameter of the model");
    read_error("[free]\nlower = 1\nupper = 500\n" T_LAT, "needs its name");
    read_error("[free ky]\nlower = 1\nupper = 500\nlimits = 3\n" T_LAT, "unknown key 'limits'");
    read_error("[free ky]\nlower = a\nupper = 500\n" T_LAT, "lower = 'a' is not a number");
    read_error(
        "[free ky]\nlower = 1\nupper = 500\ntied = kz\n[free kz]\nlower = 1\nupper = 2\n" T_LAT,
        "tied parameter 'kz' is itself free");
    read_error("[free ky]\nlower = 1\nupper = 500\ntied = nope\n" T_LAT, "tied: 'nope' is not a");
    read_error("[free ky]\nlower = 1\nupper = 500\ntied = ky\n" T_LAT, "the free parameter itself");
    read_error(T_LAT, "no free parameters");
    read_error("[free ky]\nlower = 1\nupper = 500\n", "no targets");
    /* [fit] keys */
    read_error("[fit]\nalgorithm = LN_NOPE\n[free ky]\nlower = 1\nupper = 500\n" T_LAT,
               "bad.ini:21: [fit]: algorithm = 'LN_NOPE' is not an NLopt algorithm");
    read_error("[fit]\npolish = fast\n[free ky]\nlower = 1\nupper = 500\n" T_LAT,
               "polish = 'fast' is not an NLopt algorithm");
    read_error("[fit]\nmaxeval = 0\n[free ky]\nlower = 1\nupper = 500\n" T_LAT,
               "maxeval = '0' must be an integer >= 1");
    read_error("[fit]\nxtol = -1\n[free ky]\nlower = 1\nupper = 500\n" T_LAT,
               "xtol = '-1' must be a number in [0, 1]");
    read_error("[fit]\nunidentifiable = ignore\n[free ky]\nlower = 1\nupper = 500\n" T_LAT,
               "unidentifiable = 'ignore' is not error or warn");
    read_error("[fit]\nspeed = 3\n[free ky]\nlower = 1\nupper = 500\n" T_LAT,
               "unknown key 'speed'");
    read_error("[fit]\nmodel = other.ini\n[free ky]\nlower = 1\nupper = 500\n" T_LAT,
               "this file describes a model itself");
    read_error("[fit x]\n[free ky]\nlower = 1\nupper = 500\n" T_LAT, "[fit] takes no name");
    /* targets */
    const char *F = "[free ky]\nlower = 1\nupper = 5000\n";
    char b[2048];
#define TGT(body, part)                                                                            \
    do {                                                                                           \
        snprintf(b, sizeof b, "%s[target t]\n%s", F, body);                                        \
        read_error(b, part);                                                                       \
    } while (0)
    TGT("value = 1\n", "missing key 'type'");
    TGT("type = period\nvalue = 1\n", "type = 'period' is not one of frequency, damped_frequency");
    TGT("type = frequency\nmode = a bounce\n", "missing key 'value'");
    TGT("type = frequency\nvalue = 1\n", "missing key 'mode'");
    TGT("type = frequency\nmode = a bounce\nindex = 1\nvalue = 1\n", "not both");
    TGT("type = frequency\nindex = 0\nvalue = 1\n", "index = '0' must be a positive integer");
    TGT("type = frequency\nmode = a bounce\nvalue = -1\n", "a frequency must be positive");
    TGT("type = damping\nmode = a bounce\nvalue = 1.5\n", "a damping ratio lies in [0, 1)");
    TGT("type = damping\nmode = a bounce\nvalue = 0.1\nmodes = undamped\n",
        "a damping target needs the damped modes");
    TGT("type = frequency\nmode = a bounce\nvalue = 1\nmodes = both\n",
        "is not undamped or damped");
    TGT("type = frequency\nmode = a bounce\nvalue = 1\nweight = 0\n", "weight = '0' must be a "
                                                                      "positive number");
    TGT("type = frequency\nmode = a bounce\nvalue = 1\nsigma = -1\n", "sigma = '-1' must be a");
    TGT("type = frequency\nmode = a bounce\nvalue = 1\noutput = x\n",
        "output is not a key of a frequency target");
    TGT("type = frequency\nmode = a bounce\nvalue = 1\nfoo = 1\n", "unknown key 'foo'");
    TGT("type = response\nvalue = 1\nat = 1\n", "a response target needs a forced model");
    TGT("type = damper\nelement = sz\nvelocities = 1\nforces = 1\n", "has a spring-like law");
    TGT("type = damper\nelement = nope\nvelocities = 1\nforces = 1\n",
        "element = 'nope' is not an element of the model");
    TGT("type = damper\nvelocities = 1\nforces = 1\n", "missing key 'element'");
    TGT("type = damper\nelement = sz\nvalue = 3\nvelocities = 1\nforces = 1\n", "from 'forces'");
    /* response targets on the oscillator */
#define OSCT(body, part)                                                                           \
    do {                                                                                           \
        char t2[4096];                                                                             \
        snprintf(t2, sizeof t2, OSC_MODEL "[free c]\nlower = 50\nupper = 1000\n[target t]\n%s",    \
                 body);                                                                            \
        loaded L2;                                                                                 \
        assert_int_equal(load_fit(&L2, "osc.ini", t2), RC_ERR_CONFIG);                             \
        expect_contains(L2.err, part);                                                             \
        expect_contains(L2.err, "osc.ini:");                                                       \
        unload(&L2);                                                                               \
    } while (0)
    OSCT("type = response\nvalue = 1\nat = 1\noutput = y\n",
         "output = 'y' is not an output of the model (x)");
    OSCT("type = response\nvalue = 1\nat = 1\n", "missing key 'output'");
    OSCT("type = response\nvalue = 1\noutput = x\n", "missing key 'at'");
    OSCT("type = response\nvalue = 1\nat = 1\noutput = x\nmeasure = peak\n",
         "measure = 'peak' is not one of max, min, rms, wrms, amplitude, range");
    OSCT("type = response\nvalue = 1\nat = 1\noutput = x\nmeasure = wrms\n",
         "has no frequency weighting");
    OSCT("type = response\nvalue = 1\nat = 1\noutput = x\nmethod = shooting\n",
         "method = 'shooting' is not solve or continuation");
    OSCT("type = response\nvalue = 1\nat = 1\noutput = x\nparameter = omega\n",
         "parameter = 'omega' is not a parameter of the model");
    OSCT("type = response\nvalue = 0\nat = 1\noutput = x\n", "value = 0: give sigma");
    OSCT("type = damper\nelement = damper\nvelocities = 1, 2\nforces = 1\n",
         "1 forces for 2 velocities");
    OSCT("type = damper\nelement = damper\nvelocities = 1, 2\nforces = 0, 0\n",
         "all forces are zero: give sigma");
    /* rc_fit_run: names resolved at the start, bounds, identifiability, NLopt */
    run_error("[free ky]\nlower = 100\nupper = 5000\n[target t]\ntype = frequency\n"
              "mode = a roll\nvalue = 2\n",
              RC_ERR_CONFIG,
              "bad.ini:25: [target t]: no undamped mode is named like 'a roll' at the start "
              "(the undamped modes are: a lateral, a bounce)");
    run_error("[free ky]\nlower = 100\nupper = 5000\n[target t]\ntype = frequency\n"
              "index = 3\nvalue = 2\n",
              RC_ERR_CONFIG, "index = 3, but the model has 2 undamped modes");
    run_error("[free ky]\nlower = 500\nupper = 5000\n" T_LAT, RC_ERR_CONFIG,
              "[free ky]: the starting value 394.784 lies outside [lower, upper] = [500, 5000]");
    run_error("[free ky]\nlower = 100\nupper = 5000\n[free kz]\nlower = 100\nupper = 5000\n" T_LAT,
              RC_ERR_CONFIG,
              "not identifiable from these targets at the start: kz (no target depends on it)");
    run_error("[fit]\nalgorithm = GD_STOGO\n[free ky]\nlower = 100\nupper = 5000\n" T_LAT,
              RC_ERR_OPTIMIZER, "NLopt GD_STOGO failed: INVALID_ARGS");
    run_error("[fit]\nmaxeval = 3\n[free ky]\nlower = 100\nupper = 5000\n" T_LAT, RC_ERR_OPTIMIZER,
              "did not converge: NLopt LN_BOBYQA returned MAXEVAL_REACHED");
    run_error("[fit]\nmac_min = 1\n[free ky]\nlower = 100\nupper = 5000\n[free kz]\n"
              "lower = 100\nupper = 5000\n" T_LAT T_VERT,
              RC_OK, "");
    /* the model cannot be evaluated at the start: the message names the parameters */
    {
        loaded L;
        char t2[4096];
        snprintf(t2, sizeof t2,
                 OSC_MODEL "[free c]\nlower = 50\nupper = 1000\n[target t]\n"
                           "type = response\nvalue = 1\nat = -1\noutput = x\n");
        assert_int_equal(load_fit(&L, "osc.ini", t2), 0);
        assert_int_equal(rc_fit_run(L.fit), RC_ERR_CONVERGENCE);
        expect_contains(rc_errmsg(L.fit),
                        "at the start: the model could not be evaluated at c = 200");
        unload(&L);
    }
    /* result names and words */
    assert_string_equal(rc_fit_result_name(-2), "INVALID_ARGS");
    expect_contains(rc_fit_result_str(5), "maxeval");
    expect_contains(rc_fit_result_str(-4), "roundoff");
    /* a model without [fit] model = and without bodies */
    {
        rc_error err;
        rc_conf *c =
            rc_conf_read_string("[fit]\n[free k]\nlower = 1\nupper = 2\n", "nomodel.ini", &err);
        char path[256];
        assert_int_equal(rc_fit_model_path(c, path, sizeof path, &err), RC_ERR_CONFIG);
        expect_contains(err.msg, "nomodel.ini:1: [fit]: no model");
        rc_conf_free(c);
        c = rc_conf_read_string("[fit]\nmodel = missing.ini\n", "dir/f.ini", &err);
        assert_int_equal(rc_fit_model_path(c, path, sizeof path, &err), RC_ERR_CONFIG);
        expect_contains(err.msg,
                        "dir/f.ini:2: [fit]: model = missing.ini: cannot read dir/missing.ini");
        rc_conf_free(c);
    }
    /* NULL handles */
    rc_fit_free(NULL);
    assert_null(rc_fit_create(NULL));
    assert_int_equal(rc_fit_run(NULL), RC_ERR_ARG);
}

/* mac_min = 1 is met in the uncoupled model (MAC exactly 1); a coupled one fails it at the
 * optimum and says which target */
static void test_mac_min(void **state)
{
    (void)state;
    loaded L;
    assert_int_equal(load_fit(&L, "demos/rail-update/rail-update.ini", NULL), 0);
    assert_int_equal(rc_fit_set(L.fit, "mac_min", "0.95"), 0);
    assert_int_equal(rc_fit_set(L.fit, "starts", "1"), 0);
    assert_int_equal(rc_fit_run(L.fit), RC_ERR_CONVERGENCE);
    expect_contains(rc_errmsg(L.fit), "[target upper_roll]: at the optimum the best match of its "
                                      "start mode 'carbody upper roll' is 'carbody upper roll' "
                                      "with MAC 0.934 < mac_min = 0.95");
    unload(&L);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_keys_documented),
        cmocka_unit_test(test_crossing_modes),
        cmocka_unit_test(test_rail_update),
        cmocka_unit_test(test_global_and_gradient),
        cmocka_unit_test(test_updated_constants),
        cmocka_unit_test(test_damper_state),
        cmocka_unit_test(test_damper_law),
        cmocka_unit_test(test_response_targets),
        cmocka_unit_test(test_two_optima),
        cmocka_unit_test(test_write),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_mac_min),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
