/* A road input given by its frequency and a speed (model/vehicle_read.c): the speed sets only
 * the wheels' delays x/V, so the frequency can be continued at a constant speed (the metro
 * car of demos/rail-frequency-response at 80 km/h). Checked against the same input given by
 * speed and wavelength (the wavelength V/f), and the error when all three are given. */
#include "test_util.h"

#define TWO_AXLE(INPUT)                                                                            \
    "[parameter freq]\nvalue = 1.3\nunit = Hz\n[parameter V]\nvalue = 72\nunit = km/h\n"           \
    "[parameter lam]\nvalue = 15.384615384615385\n"                                                \
    "[body car]\nmass = 1000\ndofs = z, pitch\nIyy = 2000\n"                                       \
    "[element kf]\nlaw = spring\nfrom = car\nto = road track\npoint = 2, 0, 0\n"                   \
    "direction = z\nk = 1e5\n"                                                                     \
    "[element cf]\nlaw = damper\nfrom = car\nto = road track\npoint = 2, 0, 0\n"                   \
    "direction = z\nc = 2000\n"                                                                    \
    "[element kr]\nlaw = spring\nfrom = car\nto = road track\npoint = -2, 0, 0\n"                  \
    "direction = z\nk = 1e5\n"                                                                     \
    "[element cr]\nlaw = damper\nfrom = car\nto = road track\npoint = -2, 0, 0\n"                  \
    "direction = z\nc = 2000\n"                                                                    \
    "[input track]\ntype = road\namplitude = 0.01\n" INPUT                                         \
    "[output front]\nquantity = acceleration\nbody = car\npoint = 2, 0, 0\ndirection = z\n"        \
    "[output pitch]\nquantity = displacement\nbody = car\ndirection = pitch\n"

static int mon_cb(const rc_point *pt, void *ctx)
{
    double *m = ctx;
    for (int k = 0; k < pt->nmon && k < 8; k++)
        m[k] = pt->mon[k];
    m[8] = pt->nmon;
    return 1; /* one solve */
}

static void solve(const char *text, double *mon)
{
    rc_error err;
    rc_error_clear(&err);
    rc_conf *c = rc_conf_read_string(text, "two.ini", &err);
    assert_non_null(c);
    rc_model_options opt = {.incdir = "", .linear = 0};
    rc_model *m = rc_model_load(c, &opt, NULL, &err);
    if (!m)
        print_error("%s\n", err.msg);
    assert_non_null(m);
    rc_cont *cc = rc_cont_create(rc_model_system(m));
    assert_int_equal(rc_cont_set(cc, "parameter", "freq"), 0);
    rc_cont_set_callback(cc, mon_cb, mon);
    int st = rc_cont_start(cc);
    assert_true(st == RC_OK || st == RC_STOPPED);
    rc_cont_free(cc);
    rc_model_free(m);
    rc_conf_free(c);
}

static void test_frequency_with_speed(void **state)
{
    (void)state;
    double a[9], b[9];
    /* 72 km/h = 20 m/s; f = 1.3 Hz: wavelength 20 / 1.3 m, the rear axle 4 m / 20 m/s late */
    solve(TWO_AXLE("frequency = freq\nspeed = V\n"), a);
    /* freq is unused in the second model: the frequency is V / lam */
    solve(TWO_AXLE("speed = V\nwavelength = lam\n"), b);
    assert_int_equal((int)a[8], (int)b[8]);
    assert_true(a[8] >= 6);
    for (int k = 0; k < (int)a[8]; k++)
        assert_rel_floor(a[k], b[k], 1e-9, 1e-12); /* the same equations: collocation noise */
    /* the delay matters: pitch is excited (a wavelength of 15.4 m over a 4 m wheelbase) */
    assert_true(a[6] > 1e-4);
    /* frequency, speed and wavelength together are ambiguous */
    rc_error err;
    rc_error_clear(&err);
    rc_conf *c = rc_conf_read_string(TWO_AXLE("frequency = freq\nspeed = V\nwavelength = lam\n"),
                                     "three.ini", &err);
    rc_model_options opt = {.incdir = "", .linear = 0};
    assert_null(rc_model_load(c, &opt, NULL, &err));
    if (!strstr(err.msg, "give only one of frequency, angular_frequency, speed"))
        fail_msg("%s", err.msg);
    rc_conf_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_frequency_with_speed)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
