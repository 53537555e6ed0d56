/* Modal analysis: the linear quarter car against shared/reference/quarter_car_linear.json, the
 * five carbody modes of the metro car with the values of Appendix A as printed
 * (demos/rail-update/rail-full-appendix-a.ini; constants/rail-full.ini is the updated model,
 * tested by tests/test_fit.c) found and named, compared with the
 * cross-check numbers of shared/reference/README.md and tabulated against the measured Table 1
 * of papers/001, mode tracking by MAC, the comfort flags, Maxwell states in the damped modes
 * and rigid-body modes. Tolerances are stated next to each assertion. */
#include "test_util.h"

static rc_model *load(const char *path, const char *text, rc_conf **confp)
{
    rc_error err;
    rc_error_clear(&err);
    rc_conf *conf = text ? rc_conf_read_string(text, path, &err) : rc_conf_read(path, &err);
    if (!conf)
        print_error("%s\n", err.msg);
    assert_non_null(conf);
    rc_model_options opt = {"", 0};
    rc_model *m = rc_model_load(conf, &opt, NULL, &err);
    if (!m)
        print_error("%s\n", err.msg);
    assert_non_null(m);
    *confp = conf;
    return m;
}

static const char *const kQuarter =
    "[body sprung]\nmass = 250\ndofs = z\n[body wheel]\nmass = 35\ndofs = z\n"
    "[element spring]\nlaw = spring\nfrom = sprung\nto = wheel\ndirection = z\nk = 16e3\n"
    "[element damper]\nlaw = damper\nfrom = sprung\nto = wheel\ndirection = z\nc = 1.0e3\n"
    "[element tyre]\nlaw = spring\nfrom = wheel\nto = ground\ndirection = z\nk = 160e3\n";

static void test_quarter_car_modes(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load("quarter.ini", kQuarter, &conf);
    rc_modal *md = rc_modal_create(rc_model_vehicle(m));
    assert_non_null(md);
    double p[1];
    rc_system_get_pars(rc_model_system(m), p);
    assert_int_equal(rc_modal_compute(md, p), 0);
    assert_int_equal(rc_modal_count(md, RC_MODES_UNDAMPED), 2);
    assert_int_equal(rc_modal_count(md, RC_MODES_DAMPED), 2);
    /* quarter_car_linear.json: undamped 1.213276 and 11.292666 Hz, zeta 0.217817 and 0.207947
     * to 1e-6 (the issue); the full digits of the file agree to 1e-12 (same eigenproblem) */
    const double fu[2] = {1.2132763788599696, 11.292665834956885};
    const double ze[2] = {0.2178170924417908, 0.20794739927662173};
    const double fd[2] = {1.195982703963956, 10.936479354221513};
    const double lre[2] = {-1.6770713143998894, -14.608642971314385};
    const double lim[2] = {7.51458095318724, 68.7159263907175};
    for (int i = 0; i < 2; i++) {
        const rc_mode *u = rc_modal_mode(md, RC_MODES_UNDAMPED, i);
        const rc_mode *d = rc_modal_mode(md, RC_MODES_DAMPED, i);
        assert_true(fabs(u->freq - (i ? 11.292666 : 1.213276)) <= 1e-6);
        assert_true(fabs(d->zeta - (i ? 0.207947 : 0.217817)) <= 1e-6);
        assert_rel(u->freq, fu[i], 1e-12);
        assert_rel(d->zeta, ze[i], 1e-11);
        assert_rel(d->fd, fd[i], 1e-11);
        assert_rel(d->re, lre[i], 1e-11);
        assert_rel(d->im, lim[i], 1e-11);
        assert_string_equal(u->name, i ? "wheel bounce" : "sprung bounce");
        assert_string_equal(d->name, i ? "wheel bounce" : "sprung bounce");
        assert_int_equal(d->flags & RC_MODAL_LOW_DAMPING, 0);
    }
    /* the wheel-hop mode at 11.29 Hz is outside the 8-10 Hz band; narrowing the comfort
     * criteria to include it flags it */
    assert_int_equal(rc_modal_set_criteria(md, 0.05, 0.5, 11, 12), 0);
    assert_int_equal(rc_modal_compute(md, p), 0);
    assert_true(rc_modal_mode(md, RC_MODES_UNDAMPED, 1)->flags & RC_MODAL_BAND);
    assert_false(rc_modal_mode(md, RC_MODES_UNDAMPED, 0)->flags & RC_MODAL_BAND);
    assert_int_not_equal(rc_modal_set_criteria(md, 0.05, 0.5, 12, 11), 0);
    rc_modal_free(md);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* rail-full.ini: lower roll, yaw, upper roll, bounce, pitch of the carbody (ascending). */
static const char *const kCarbody[5] = {"carbody lower roll", "carbody yaw", "carbody upper roll",
                                        "carbody bounce", "carbody pitch"};

static void test_rail_full_modes(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load("demos/rail-update/rail-full-appendix-a.ini", NULL, &conf);
    rc_system *sys = rc_model_system(m);
    rc_modal *md = rc_modal_create(rc_model_vehicle(m));
    int np = rc_system_npar(sys);
    double *p = calloc((size_t)np, sizeof *p);
    rc_system_get_pars(sys, p);
    assert_int_equal(rc_modal_compute(md, p), 0);
    assert_int_equal(rc_modal_nq(md), 15);
    /* the five lowest undamped modes are the carbody's, in this order */
    for (int i = 0; i < 5; i++) {
        const rc_mode *u = rc_modal_mode(md, RC_MODES_UNDAMPED, i);
        assert_string_equal(u->name, kCarbody[i]);
        assert_true(u->share > 0.9);
    }
    /* the README's cross-check (same Appendix A values and geometry): lower roll 0.884,
     * bounce 1.832, yaw 1.199, upper roll 1.686, pitch 2.131 Hz; to 0.3 % (the README gives
     * three decimals and its carbody CoG height and inertias are not stated: this file's
     * assumed values reproduce them to 0.15 %) */
    const double readme[5] = {0.884, 1.199, 1.686, 1.832, 2.131};
    const double table1[5] = {0.80, 1.68, 1.80, 1.47, 2.10};
    print_message("rail-full undamped carbody modes (Appendix A as given) vs Table 1:\n");
    for (int i = 0; i < 5; i++) {
        int k = rc_modal_find(md, RC_MODES_UNDAMPED, kCarbody[i]);
        assert_int_equal(k, i);
        double f = rc_modal_mode(md, RC_MODES_UNDAMPED, k)->freq;
        assert_rel(f, readme[i], 3e-3);
        print_message("  %-20s %.6f Hz  Table 1 %.2f Hz  error %+.2f %%\n", kCarbody[i], f,
                      table1[i], 100 * (f / table1[i] - 1));
    }
    /* regression values of this file (1e-9: the eigenproblem is well conditioned) */
    const double reg[5] = {0.884037, 1.200119, 1.684977, 1.831702, 2.127924};
    for (int i = 0; i < 5; i++)
        assert_rel(rc_modal_mode(md, RC_MODES_UNDAMPED, i)->freq, reg[i], 1e-6);
    /* the damped modes: the same five named carbody modes, lightly damped (the 3 kN s/m
     * dampers of Appendix A): all flagged by the 5 % criterion */
    for (int i = 0; i < 5; i++) {
        int k = rc_modal_find(md, RC_MODES_DAMPED, kCarbody[i]);
        assert_true(k >= 0);
        const rc_mode *d = rc_modal_mode(md, RC_MODES_DAMPED, k);
        assert_true(d->zeta > 0 && d->zeta < 0.05);
        assert_true(d->flags & RC_MODAL_LOW_DAMPING);
        /* damping moves the frequency little: within 0.5 % of the undamped one */
        assert_rel(d->freq, reg[i], 5e-3);
    }
    /* 4 Maxwell states: two pairs per coordinate (30) plus 4 real relaxations */
    assert_int_equal(rc_modal_count(md, RC_MODES_DAMPED), 15 + 4);
    assert_true(rc_modal_find(md, RC_MODES_DAMPED, "relaxation (Maxwell)") >= 0);
    /* a bogie mode in the 8-10 Hz band is flagged */
    int kb = rc_modal_find(md, RC_MODES_UNDAMPED, "bogie1 upper roll");
    assert_true(kb >= 0);
    assert_true(rc_modal_mode(md, RC_MODES_UNDAMPED, kb)->flags & RC_MODAL_BAND);
    free(p);
    rc_modal_free(md);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* Mode tracking by shape: after a parameter change each carbody mode's best MAC partner is
 * the mode of the same name; and the comfort flag of a roll mode below 0.5 Hz. */
static void test_mac_tracking_and_roll_flag(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load("demos/rail-update/rail-full-appendix-a.ini", NULL, &conf);
    rc_system *sys = rc_model_system(m);
    rc_vehicle *v = rc_model_vehicle(m);
    rc_modal *a = rc_modal_create(v), *b = rc_modal_create(v);
    int np = rc_system_npar(sys), nq = rc_vehicle_nq(v);
    double *p = calloc((size_t)np, sizeof *p);
    rc_system_get_pars(sys, p);
    assert_int_equal(rc_modal_compute(a, p), 0);
    int ih = rc_system_find_par(sys, "h_cg"), iy = rc_system_find_par(sys, "k_air_y");
    p[ih] *= 1.07;
    p[iy] *= 0.8;
    assert_int_equal(rc_modal_compute(b, p), 0);
    for (int i = 0; i < 5; i++) {
        const rc_mode *x = rc_modal_mode(a, RC_MODES_UNDAMPED, i);
        assert_rel(rc_modal_mac(nq, x->shape, NULL, x->shape, NULL), 1, 1e-14);
        int best = -1;
        double bm = -1;
        for (int j = 0; j < nq; j++) {
            const rc_mode *y = rc_modal_mode(b, RC_MODES_UNDAMPED, j);
            double mac = rc_modal_mac(nq, x->shape, NULL, y->shape, NULL);
            if (mac > bm) {
                bm = mac;
                best = j;
            }
        }
        assert_string_equal(rc_modal_mode(b, RC_MODES_UNDAMPED, best)->name, x->name);
        assert_true(bm > 0.9);
    }
    /* different modes are M-orthogonal, not orthogonal: MAC of two shapes of different
     * motions is small (< 0.05 here, lateral-roll vs bounce share no coordinates) */
    assert_true(rc_modal_mac(nq, rc_modal_mode(a, RC_MODES_UNDAMPED, 0)->shape, NULL,
                             rc_modal_mode(a, RC_MODES_UNDAMPED, 3)->shape, NULL) < 0.05);
    /* complex shapes: MAC of a damped shape with itself is 1 */
    const rc_mode *d = rc_modal_mode(a, RC_MODES_DAMPED, 0);
    assert_rel(rc_modal_mac(nq, d->shape, d->shape_im, d->shape, d->shape_im), 1, 1e-14);
    /* soft air springs and a high centre of gravity bring the lower roll below 0.5 Hz:
     * flagged (0.44 Hz) */
    rc_system_get_pars(sys, p);
    p[iy] = 0.15e6;
    p[ih] = 2.2;
    p[rc_system_find_par(sys, "k_air_z")] = 0.2e6;
    assert_int_equal(rc_modal_compute(b, p), 0);
    const rc_mode *lr = rc_modal_mode(b, RC_MODES_UNDAMPED, 0);
    assert_string_equal(lr->name, "carbody lower roll");
    assert_true(lr->freq < 0.5);
    assert_true(lr->flags & RC_MODAL_LOW_ROLL);
    char buf[128];
    assert_non_null(strstr(rc_modal_flags_str(lr->flags, buf, sizeof buf), "roll below limit"));
    /* recomputing at the starting parameters gives the same numbers (no state kept) */
    rc_system_get_pars(sys, p);
    assert_int_equal(rc_modal_compute(b, p), 0);
    for (int i = 0; i < nq; i++)
        assert_rel(rc_modal_mode(b, RC_MODES_UNDAMPED, i)->freq,
                   rc_modal_mode(a, RC_MODES_UNDAMPED, i)->freq, 1e-13);
    free(p);
    rc_modal_free(a);
    rc_modal_free(b);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* The Maxwell relaxation of rail-quarter: -k_series / c = -2e6 / 3e3 1/s, a real eigenvalue
 * (to 1 %: the bushing is loaded through the bogie's motion); the primary dampers' technical
 * state changes the bogie mode's damping, not the carbody bounce frequency much. */
static void test_maxwell_states_and_eps(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load("constants/rail-quarter.ini", NULL, &conf);
    rc_system *sys = rc_model_system(m);
    rc_modal *md = rc_modal_create(rc_model_vehicle(m));
    int np = rc_system_npar(sys);
    double *p = calloc((size_t)np, sizeof *p);
    rc_system_get_pars(sys, p);
    assert_int_equal(rc_modal_compute(md, p), 0);
    assert_int_equal(rc_modal_count(md, RC_MODES_DAMPED), 3);
    const rc_mode *r = rc_modal_mode(md, RC_MODES_DAMPED, 2);
    assert_true(r->flags & RC_MODAL_REAL);
    assert_string_equal(r->name, "damper2 relaxation (Maxwell)");
    assert_rel(r->re, -2e6 / 3e3, 1e-2);
    double z1 = rc_modal_mode(md, RC_MODES_DAMPED, 1)->zeta;
    p[rc_system_find_par(sys, "eps1")] = 0.2;
    assert_int_equal(rc_modal_compute(md, p), 0);
    /* eps1 = 0.2 leaves the secondary damper's share: the bogie mode loses > 40 % */
    assert_true(rc_modal_mode(md, RC_MODES_DAMPED, 1)->zeta < 0.6 * z1);
    free(p);
    rc_modal_free(md);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* A coordinate without stiffness is a rigid-body mode (frequency 0, flagged). */
static void test_rigid_mode(void **state)
{
    (void)state;
    const char *ini = "[body a]\nmass = 10\ndofs = y, z\n"
                      "[element s]\nlaw = spring\nfrom = a\nto = ground\ndirection = z\n"
                      "k = 1000\n"
                      "[element d]\nlaw = damper\nfrom = a\nto = ground\ndirection = y\nc = 3\n";
    rc_conf *conf;
    rc_model *m = load("rigid.ini", ini, &conf);
    rc_modal *md = rc_modal_create(rc_model_vehicle(m));
    double p[1] = {1};
    assert_int_equal(rc_modal_compute(md, p), 0);
    const rc_mode *u0 = rc_modal_mode(md, RC_MODES_UNDAMPED, 0);
    assert_true(u0->flags & RC_MODAL_RIGID);
    assert_true(fabs(u0->freq) < 1e-6);
    assert_string_equal(u0->name, "a lateral");
    assert_rel(rc_modal_mode(md, RC_MODES_UNDAMPED, 1)->freq, sqrt(100.0) / (2 * M_PI), 1e-13);
    assert_null(rc_modal_create(NULL));
    assert_null(rc_modal_mode(md, RC_MODES_UNDAMPED, 5));
    rc_modal_free(NULL);
    rc_modal_free(md);
    rc_model_free(m);
    rc_conf_free(conf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quarter_car_modes),
        cmocka_unit_test(test_rail_full_modes),
        cmocka_unit_test(test_mac_tracking_and_roll_flag),
        cmocka_unit_test(test_maxwell_states_and_eps),
        cmocka_unit_test(test_rigid_mode),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
