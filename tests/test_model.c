/* Vehicle models from constants files: force-law conformance (analytic derivatives against
 * finite differences), the assembled Jacobian, the Duffing oscillator as a one-body model
 * (against tests/data/reference/duffing.json and the C system of demos/duffing), the linear quarter
 * car against its closed-form frequency response, Maxwell and stop limits, road inputs
 * (delays, phases, profiles, speed units), continuation in frequency and in speed, the bus-half
 * wheelbase delay against a closed-form response, static equilibrium with gravity, outputs
 * and ISO 2631 weightings. Tolerances are stated next to each assertion. */
#include <complex.h>
#include <float.h>
#include <pthread.h>

#include "test_util.h"

#include "../demos/duffing/duffing.c"

static rc_model *load_text(const char *text, const char *name, int linear, rc_conf **confp)
{
    return tu_load_model(name, text, linear, confp);
}

static rc_model *load_file(const char *path, int linear, rc_conf **confp)
{
    return tu_load_model(path, NULL, linear, confp);
}

/* Runs the branch of the file's [run] section with extra "KEY=VALUE" keys (NULL-terminated). */
static int run_conf(rc_model *m, rc_conf *conf, const char *const *extra, recorder *r)
{
    rc_cont *c = rc_cont_create(rc_model_system(m));
    assert_non_null(c);
    rc_conf_sec *run = rc_conf_find(conf, "run", NULL);
    for (int k = 0; run && k < run->nkv; k++) {
        run->kv[k].used = 1;
        if (!rc_strcasecmp(run->kv[k].key, "model"))
            continue;
        int st = rc_cont_set(c, run->kv[k].key, run->kv[k].value);
        if (st)
            print_error("%s: %s\n", run->kv[k].key, rc_errmsg(c));
        assert_int_equal(st, RC_OK);
    }
    rc_error err;
    if (rc_conf_check_unused(conf, &err))
        print_error("%s\n", err.msg);
    assert_int_equal(rc_conf_check_unused(conf, &err), RC_OK);
    if (extra)
        set_keys(c, extra);
    rc_cont_set_callback(c, rec_cb, r);
    int st = rc_cont_run(c);
    if (st < 0)
        print_error("%s\n", rc_errmsg(c));
    rc_cont_free(c);
    return st;
}

static int mon_index(rc_model *m, const char *name)
{
    /* monitors are max, min, rms (+ wrms) per output, in output order */
    rc_system *s = rc_model_system(m);
    int k = 0;
    for (int i = 0; i < rc_system_nout(s); i++) {
        char buf[256];
        snprintf(buf, sizeof buf, "max(%s)", rc_system_output_name(s, i));
        if (!strcmp(buf, name))
            return k;
        snprintf(buf, sizeof buf, "min(%s)", rc_system_output_name(s, i));
        if (!strcmp(buf, name))
            return k + 1;
        k += 3 + rc_system_output_weighted(s, i);
    }
    fail_msg("no monitor %s", name);
    return -1;
}

/* ---------------------------------------------------------------------------------------------
 * force laws
 * ------------------------------------------------------------------------------------------- */
typedef struct law_case {
    const rc_law_type *law;
    double c[16];
} law_case;

/* Every law with coefficients that are not round numbers, smooth and sharp variants; sample
 * points avoid the kinks of the sharp ones. */
static void test_law_derivatives(void **state)
{
    (void)state;
    const law_case cases[] = {
        {&rc_law_spring, {2.17e5, -3.1e3}},
        {&rc_law_poly, {1.3, -0.71, 2.9}},
        {&rc_law_table, {4, 0.013, -0.1, -0.02, 0.03, 0.11, -2.1e3, -170, 260, 4.4e3}},
        {&rc_law_table, {3, 0, -0.1, 0.013, 0.11, -2.1e3, 0, 4.4e3}},
        {&rc_law_stop_bump, {0.071, 1.53e6, 0.0021}},
        {&rc_law_stop_rebound, {0.083, 2.1e6, 0.0017}},
        {&rc_law_stop_bump, {0.071, 1.53e6, 0}},
        {&rc_law_stop_rebound, {0.083, 2.1e6, 0}},
        {&rc_law_damper, {1234.5}},
        {&rc_law_asymmetric, {1.83e4, 7.1e3, 0.0113}},
        {&rc_law_asymmetric, {1.83e4, 7.1e3, 0}},
        {&rc_law_digressive, {1.21e4, 3.3e3, 0.27, 0.041}},
        {&rc_law_asym_digressive, {1.83e4, 7.1e3, 6.3e3, 2.4e3, 0.29, 0.047}},
        {&rc_law_asym_digressive, {1.83e4, 7.1e3, 6.3e3, 2.4e3, 0.29, 0}},
        {&rc_law_damper_table,
         {5, 0.047, -1.5, -0.31, 0.002, 0.29, 1.6, -4650, -1650, 3, 3900, 11100}},
    };
    const double pts[] = {-0.1731, -0.0913, -0.0712, -0.0701, -0.0251, 0.00417, 0.0193,
                          0.0529,  0.0827,  0.0839,  0.1212,  0.2734,  0.6121,  -0.4417};
    int ncase = (int)(sizeof cases / sizeof cases[0]);
    /* every registered law has a case */
    for (const rc_law_type *const *l = rc_law_all(); *l; l++) {
        int found = 0;
        for (int i = 0; i < ncase; i++)
            found |= cases[i].law == *l;
        if (!found)
            fail_msg("law %s has no conformance case", (*l)->name);
    }
    for (int i = 0; i < ncase; i++) {
        const law_case *lc = &cases[i];
        for (size_t a = 0; a < sizeof pts / sizeof pts[0]; a++)
            for (size_t b = 0; b < sizeof pts / sizeof pts[0]; b += 3) {
                double s = pts[a], v = pts[b] * 3.1, F, Fs, Fv;
                lc->law->eval(s, v, lc->c, &F, &Fs, &Fv);
                assert_true(isfinite(F) && isfinite(Fs) && isfinite(Fv));
                /* central differences, h = 1e-6: truncation O(h^2 F''') and rounding
                 * O(eps F / h) keep the error below 1e-6 of the force scale; where a smooth
                 * corner's parabola ends (a jump in F''), the error is O(h F'') ~ 1e-6 too */
                double h = 1e-6, Fp, Fm, d1, d2;
                lc->law->eval(s + h, v, lc->c, &Fp, &d1, &d2);
                lc->law->eval(s - h, v, lc->c, &Fm, &d1, &d2);
                double fds = (Fp - Fm) / (2 * h);
                lc->law->eval(s, v + h, lc->c, &Fp, &d1, &d2);
                lc->law->eval(s, v - h, lc->c, &Fm, &d1, &d2);
                double fdv = (Fp - Fm) / (2 * h);
                double scale = fmax(fabs(Fs) + fabs(Fv), 1e-3 * (fabs(F) + 1));
                if (fabs(fds - Fs) > 1e-6 * scale || fabs(fdv - Fv) > 1e-6 * scale)
                    fail_msg("%s case %d at s=%g v=%g: dF/ds %.10g (fd %.10g), dF/dv %.10g "
                             "(fd %.10g)",
                             lc->law->name, i, s, v, Fs, fds, Fv, fdv);
                /* the law depends on what it says it depends on */
                if (lc->law->depends == RC_LAW_OF_S)
                    assert_true(Fv == 0);
                else
                    assert_true(Fs == 0);
            }
    }
}

/* The contract formulas at chosen points (doc/models.md, "Force laws"), and softplus without
 * overflow. */
static void test_law_formulas(void **state)
{
    (void)state;
    double F, Fs, Fv;
    /* stop bump: F = -k w softplus((-s - d)/w), exactly (1e-14: a few roundings) */
    const double cb[3] = {0.07, 1.5e6, 0.002};
    rc_law_stop_bump.eval(-0.0731, 0, cb, &F, &Fs, &Fv);
    assert_rel(F, -1.5e6 * 0.002 * log1p(exp((0.0731 - 0.07) / 0.002)), 1e-14);
    const double cr[3] = {0.08, 2e6, 0.003};
    rc_law_stop_rebound.eval(0.0777, 0, cr, &F, &Fs, &Fv);
    assert_rel(F, 2e6 * 0.003 * log1p(exp((0.0777 - 0.08) / 0.003)), 1e-14);
    /* softplus at +-800 (exp would overflow): y and ~e^-800 = 0 */
    assert_true(rc_softplus(800.0) == 800.0);
    assert_true(rc_softplus(-800.0) >= 0 && rc_softplus(-800.0) < 1e-300);
    assert_true(rc_sigmoid(-800.0) >= 0 && rc_sigmoid(800.0) == 1.0);
    /* the stops skip log1p where e^-|y| < 2^-54 (|y| > 37.43): their force is k w
     * softplus(y) bit for bit on both sides of that bound, and their stiffness k sigmoid(y) */
    const double ys[] = {-800, -60, -37.5, -37.43, -37.42, -37.3, -20, -1e-3, 0, 2.5, 37.3, 37.5, 60};
    for (size_t i = 0; i < sizeof ys / sizeof ys[0]; i++) {
        const double cs[3] = {0.05, 1.7e6, 0.0023};
        double s = 0.0023 * ys[i] + 0.05; /* rebound: y = (s - d)/w */
        rc_law_stop_rebound.eval(s, 0, cs, &F, &Fs, &Fv);
        double y = (s - 0.05) / 0.0023;
        assert_true(F == 1.7e6 * 0.0023 * rc_softplus(y));
        assert_true(Fs == 1.7e6 * rc_sigmoid(y));
    }
    /* asymmetric damper: c(v) = (cr + cj)/2 + (cr - cj)/2 tanh(v / v0) */
    const double ca[3] = {1.8e4, 7.0e3, 0.01};
    rc_law_asymmetric.eval(0, 0.0137, ca, &F, &Fs, &Fv);
    assert_rel(F, (1.25e4 + 5.5e3 * tanh(1.37)) * 0.0137, 1e-14);
    /* table: through its points outside the rounded corners, linear extrapolation */
    const double ct[10] = {4, 0.01, -0.1, -0.02, 0.03, 0.11, -2.1e3, -170, 260, 4.4e3};
    rc_law_table.eval(-0.02 - 0.0051, 0, ct, &F, &Fs, &Fv);
    assert_rel(F, -170 + (-170 + 2.1e3) / 0.08 * (-0.0051), 1e-13);
    rc_law_table.eval(0.2, 0, ct, &F, &Fs, &Fv);
    assert_rel(F, 4.4e3 + (4.4e3 - 260) / 0.08 * 0.09, 1e-13);
    /* at a corner the rounding lies 3 w/32 times the slope change below/above the point, with
     * half of the slope change (R(0) = 3 w/32, R'(0) = 1/2) */
    rc_law_table.eval(0.03, 0, ct, &F, &Fs, &Fv);
    double m1 = (260 + 170) / 0.05, m2 = (4.4e3 - 260) / 0.08;
    assert_rel(F, 260 + (m2 - m1) * 3 * 0.01 / 32, 1e-13);
    assert_rel(Fs, 0.5 * (m1 + m2), 1e-13);
    /* digressive: slope c below the knee, c_high above */
    const double cd[4] = {1.2e4, 3e3, 0.3, 0.02};
    rc_law_digressive.eval(0, 0.5, cd, &F, &Fs, &Fv);
    assert_rel(F, 1.2e4 * 0.3 + 3e3 * 0.2, 1e-14);
    rc_law_digressive.eval(0, -0.1, cd, &F, &Fs, &Fv);
    assert_rel(F, -1.2e3, 1e-14);
}

/* rc_tanh_sech2, the smooth asymmetric dampers' tanh (doc/models.md, "Force laws"): against
 * long-double tanhl and 1/coshl^2 over |y| in [0, 40] (a dense grid, tiny y down to 1e-300,
 * tanh = 1/2 at 0.5493, glibc's changes of formula at 1 and 22, |y| = 19 where 1 - tanh^2 would
 * cancel),
 * tanh to 4 ulp(1) absolute and 1 - tanh^2 to 8 ulp relative; odd, |th| <= 1, and finite with
 * th = +-1, sech2 = 0 far out (sech2 may round to 1 ulp above 1 at tiny y). The asymmetric digressive law then equals its contract formula
 * with libm's tanh to 1e-14 of its force. */
static void test_tanh_accuracy(void **state)
{
    (void)state;
    double worst_t = 0, worst_s = 0;
    for (int i = 0; i <= 400000; i++) {
        double y = i < 200000 ? 40.0 * i / 200000 + 1.3e-7 * (i % 11)
                              : pow(10.0, -300.0 + 300.0 * (i - 200000) / 200000.0);
        const double special[] = {0.5493, 0.5494, 0.9999, 1, 1.0001, 19, 21.99, 22, 22.01, 40};
        if (i < (int)(sizeof special / sizeof special[0]))
            y = special[i];
        for (int sg = -1; sg <= 1; sg += 2) {
            double x = sg * y, th, s2;
            rc_tanh_sech2(x, &th, &s2);
            long double c = coshl((long double)x);
            double et = (double)fabsl((long double)th - tanhl((long double)x)) / DBL_EPSILON;
            double es = (double)(fabsl((long double)s2 - 1 / (c * c)) * (c * c)) / DBL_EPSILON;
            worst_t = fmax(worst_t, et);
            worst_s = fmax(worst_s, es);
            assert_true(fabs(th) <= 1 && s2 >= 0 && s2 <= 1 + 2 * DBL_EPSILON);
            double tm, sm;
            rc_tanh_sech2(-x, &tm, &sm);
            assert_true(tm == -th && sm == s2);
        }
    }
    if (!(worst_t <= 4 && worst_s <= 8))
        fail_msg("tanh: %.2f ulp(1) absolute, 1 - tanh^2: %.2f ulp relative", worst_t, worst_s);
    const double far[] = {400, 1e10, 1e300};
    for (size_t i = 0; i < sizeof far / sizeof far[0]; i++) {
        double th, s2;
        rc_tanh_sech2(far[i], &th, &s2);
        assert_true(th == 1 && s2 == 0);
    }
    const double c[6] = {1.83e4, 7.1e3, 6.3e3, 2.4e3, 0.29, 0.047};
    for (int i = -20; i <= 20; i++) {
        double v = 0.0371 * i, F, Fs, Fv;
        rc_law_asym_digressive.eval(0, v, c, &F, &Fs, &Fv);
        /* the ramps with their corners rounded (R of doc/models.md) */
        double h = 0.5 * c[5], x1 = v - c[4], x2 = -v - c[4];
        double r1 = x1 >= h ? x1 : x1 <= -h ? 0 : h * pow(1 + x1 / h, 3) * (3 - x1 / h) / 16;
        double r2 = x2 >= h ? x2 : x2 <= -h ? 0 : h * pow(1 + x2 / h, 3) * (3 - x2 / h) / 16;
        double b = 0.5 * (1 + tanh(v / c[5]));
        double Fc = b * (c[0] * v + (c[2] - c[0]) * r1) + (1 - b) * (c[1] * v - (c[3] - c[1]) * r2);
        if (!(fabs(F - Fc) <= 1e-14 * (fabs(Fc) + c[0] * 0.0371)))
            fail_msg("asymmetric digressive at v = %g: %.17g, formula %.17g", v, F, Fc);
    }
}

/* The rounded corner (tables, digressive knees) is C2 and exact outside [x_i - w/2, x_i + w/2]:
 * at both ends the force and its slope equal the segments' (exactly: the same formula), and the
 * second derivative, taken by one-sided differences of the analytic slope over d = 1e-4 w/2
 * just inside, is at most 1e-3 of the scale (m_right - m_left) / w (C2: of order d/(w/2) =
 * 1e-4 of it; the former parabola's second derivative jumped by that whole scale). Inside, the
 * analytic second derivative 3 (1 - t^2)/(2 w) (t = 2 (x - x_i)/w) against a central difference
 * of the slope (1e-7 relative: truncation O(d^2) and rounding O(eps Fs/d)). The digressive law,
 * two knees at -+v_knee, stays odd. */
static void test_rounded_corner_c2(void **state)
{
    (void)state;
    const double w = 0.013, h = 0.5 * w, x1 = 0.03;
    const double ct[8] = {3, w, -0.1, x1, 0.11, -2.1e3, 260, 4.4e3};
    const double m1 = (260 + 2.1e3) / 0.13, m2 = (4.4e3 - 260) / 0.08, scale = (m2 - m1) / w;
    double F, Fs, Fv, Fa, Fb, d2;
    for (int side = -1; side <= 1; side += 2) {
        double xe = x1 + side * h, m = side < 0 ? m1 : m2;
        rc_law_table.eval(xe, 0, ct, &F, &Fs, &Fv);
        assert_rel(F, 260 + m * (xe - x1), 1e-13);
        assert_rel(Fs, m, 1e-13);
        double d = 1e-4 * h, xi = xe - side * d; /* just inside */
        rc_law_table.eval(xi, 0, ct, &Fa, &Fb, &Fv);
        double inside = (Fs - Fb) / (xe - xi);
        if (!(fabs(inside) <= 1e-3 * scale))
            fail_msg("table corner: F'' just inside x_i %+g w/2 is %.6g, scale %.6g (not C2)",
                     (double)side, inside, scale);
        rc_law_table.eval(xe + side * d, 0, ct, &Fa, &Fb, &Fv);
        assert_true(Fb == m); /* outside: the segment, exactly */
    }
    for (int i = -9; i <= 9; i++) {
        double t = i / 10.0, x = x1 + t * h, d = 1e-6 * h, Fp, Fm;
        rc_law_table.eval(x + d, 0, ct, &F, &Fp, &Fv);
        rc_law_table.eval(x - d, 0, ct, &F, &Fm, &Fv);
        d2 = (Fp - Fm) / (2 * d);
        assert_rel(d2, (m2 - m1) * 3 * (1 - t * t) / (2 * w), 1e-7);
    }
    /* the digressive damper's knees: C2 at v_knee -+ w/2 as well, and F(-v) = -F(v) */
    const double cd[4] = {1.21e4, 3.3e3, 0.27, 0.041};
    const double dscale = (3.3e3 - 1.21e4) / 0.041;
    for (int side = -1; side <= 1; side += 2) {
        double ve = 0.27 + side * 0.0205, dv = 1e-4 * 0.0205, Fve, Fvi;
        rc_law_digressive.eval(0, ve, cd, &F, &Fs, &Fve);
        rc_law_digressive.eval(0, ve - side * dv, cd, &F, &Fs, &Fvi);
        double inside = (Fve - Fvi) / (side * dv);
        if (!(fabs(inside) <= 1e-3 * fabs(dscale)))
            fail_msg("digressive knee: F'' just inside %+g w/2 is %.6g (not C2)", (double)side,
                     inside);
    }
    for (int i = 0; i <= 40; i++) {
        double v = 0.255 + 0.03 * i / 40.0, Fp, Fm;
        rc_law_digressive.eval(0, v, cd, &Fp, &Fs, &Fv);
        rc_law_digressive.eval(0, -v, cd, &Fm, &Fs, &Fv);
        assert_rel(Fm, -Fp, 1e-14);
    }
}

/* A stop with smoothing w -> 0 converges to the sharp law: 0 <= F_w - F_0 <= k w log 2 for the
 * rebound side (softplus(y) - max(y, 0) in (0, log 2]), and the largest gap is at s = d. */
static void test_stop_converges(void **state)
{
    (void)state;
    double prev = INFINITY;
    for (double w = 1e-2; w >= 1e-7; w /= 10) {
        const double c[3] = {0.07, 1.5e6, w}, c0[3] = {0.07, 1.5e6, 0};
        double gap = 0;
        for (int i = 0; i <= 4000; i++) {
            double s = -0.2 + 0.4 * i / 4000.0, F, F0, d1, d2;
            rc_law_stop_rebound.eval(s, 0, c, &F, &d1, &d2);
            rc_law_stop_rebound.eval(s, 0, c0, &F0, &d1, &d2);
            assert_true(F - F0 >= -1e-13 * fabs(F0)); /* >= 0 up to rounding */
            gap = fmax(gap, F - F0);
            rc_law_stop_bump.eval(-s, 0, c, &F, &d1, &d2);
            rc_law_stop_bump.eval(-s, 0, c0, &F0, &d1, &d2);
            gap = fmax(gap, F0 - F);
        }
        /* the bound k w log 2 (1e-12 relative: rounding of the softplus) */
        assert_true(gap <= 1.5e6 * w * log(2.0) * (1 + 1e-12));
        assert_true(gap < prev / 9.9); /* linear convergence in w */
        prev = gap;
    }
}

/* ---------------------------------------------------------------------------------------------
 * assembly: analytic Jacobian against finite differences on whole models
 * ------------------------------------------------------------------------------------------- */
/* The vehicle's analytic df/du at five states (reaching stops and digressive branches) against
 * central differences of its f; name labels the failures. */
static void check_jacobian_fd(const char *path, rc_model *m)
{
    rc_system *sys = rc_model_system(m);
    rc_vehicle *v = rc_model_vehicle(m);
    assert_non_null(v);
    int n = rc_system_dim(sys), np = rc_system_npar(sys);
    double *p = calloc((size_t)np, sizeof *p), *u = calloc((size_t)n, sizeof *u);
    double *f = calloc((size_t)n, sizeof *f), *J = calloc((size_t)n * n, sizeof *J);
    double *fp = calloc((size_t)n, sizeof *fp), *fm = calloc((size_t)n, sizeof *fm);
    rc_system_get_pars(sys, p);
    rc_vehicle_work *w = rc_vehicle_work_create(v);
    /* states large enough to reach the stops and the damper tables' digressive branches */
    for (int trial = 0; trial < 5; trial++) {
        for (int i = 0; i < n; i++)
            u[i] = 0.04 * sin(1.7 * i + 2.3 * trial + 0.4) * (i < rc_vehicle_nq(v) ? 1 : 10);
        double t = 0.137 + 0.31 * trial;
        assert_int_equal(rc_vehicle_eval(v, w, t, u, p, f, J), 0);
        for (int j = 0; j < n; j++) {
            double h = 1e-7, keep = u[j];
            u[j] = keep + h;
            rc_vehicle_eval(v, w, t, u, p, fp, NULL);
            u[j] = keep - h;
            rc_vehicle_eval(v, w, t, u, p, fm, NULL);
            u[j] = keep;
            for (int i = 0; i < n; i++) {
                double fd = (fp[i] - fm[i]) / (2 * h), an = J[i + (size_t)n * j];
                /* 1e-5 of the column's scale: central differences with h = 1e-7 on forces of
                 * order 1e5 N and stop rates 1e6 N/m */
                double scale = 1e-5 * (fabs(an) + 1);
                if (fabs(fd - an) > scale)
                    fail_msg("%s: J[%d,%d] = %.10g, finite differences %.10g", path, i, j, an, fd);
            }
        }
    }
    rc_vehicle_work_free(w);
    free(p);
    free(u);
    free(f);
    free(J);
    free(fp);
    free(fm);
}

static void check_model_jacobian(const char *path, int linear)
{
    rc_conf *conf;
    rc_model *m = load_file(path, linear, &conf);
    check_jacobian_fd(path, m);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* The d-file's ERR on the quarter car at its defaults (NTST 60), where the run warns of points
 * above ERR_TOL = 1e-3 at the wheel-hop resonance (the stops and the tyre's lift-off give the
 * orbit sharp corners), against the orbits' true error, measured against NTST 480 at the same
 * frequencies: the estimate bounds it there too, by factors 83-536 (test_coll's Duffing:
 * 313-338, the leading-order constant 340): the points flagged have errors of 6e-6 to 3e-5.
 * Fails when the estimate no longer bounds the error, or exceeds it by more than 2000. */
static void test_err_estimate_quarter_car(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load_file("constants/bus-quarter.ini", 0, &conf);
    int ifreq = rc_system_find_par(rc_model_system(m), "freq");
    recorder r[2] = {{0}, {0}};
    const char *ntst[2] = {"NTST=60", "NTST=480"};
    for (int k = 0; k < 2; k++) {
        const char *const extra[] = {ntst[k], "UZR=6.94219287,8.03055214,8.34451983,9.17383350",
                                     NULL};
        r[k].keep_sols = 1;
        assert_int_equal(run_conf(m, conf, extra, &r[k]), RC_DONE);
    }
    assert_int_equal(check_err_estimate(&r[0], &r[1], ifreq, 1, 2000), 4);
    rec_free(&r[0]);
    rec_free(&r[1]);
    rc_model_free(m);
    rc_conf_free(conf);
}

static void test_model_jacobians(void **state)
{
    (void)state;
    const char *files[] = {"constants/bus-quarter.ini", "constants/bus-half.ini",
                           "constants/bus-full.ini",    "constants/rail-quarter.ini",
                           "constants/rail-half.ini",   "constants/rail-full.ini"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        check_model_jacobian(files[i], 0);
        check_model_jacobian(files[i], 1);
    }
}

/* Every law in one model, for the assembly's direct law calls (eval_core's switch over the
 * laws, its group and member tables, its f-only pass): ten laws in parallel between body a and
 * the ground (one group), a sharp stop between a and b, a spring on b, a Maxwell element
 * between a and b and a spring to a sine road on b; every element's force is an output. */
static const char *const kEveryLawIni =
    "[parameter freq]\nvalue = 1.37\n[parameter eps]\nvalue = 0.93\n"
    "[body a]\nmass = 1.7\ndofs = z\n[body b]\nmass = 0.9\ndofs = z\n"
    "[element spring]\nlaw = spring\nfrom = a\nto = ground\ndirection = z\nk = 2.1e4\n"
    "preload = 35\nscale = eps\n"
    "[element poly]\nlaw = poly\nfrom = a\nto = ground\ndirection = z\nk1 = 1.3e4\n"
    "k2 = -3.1e4\nk3 = 2.2e6\n"
    "[element table]\nlaw = table\nfrom = a\nto = ground\ndirection = z\n"
    "displacements = -0.1, -0.02, 0.03, 0.11\nforces = -2.1e3, -170, 260, 4.4e3\n"
    "smooth = 0.013\n"
    "[element bump]\nlaw = stop\nside = bump\nfrom = a\nto = ground\ndirection = z\n"
    "clearance = 0.031\nk = 1.53e5\nsmooth = 0.0021\n"
    "[element rebound]\nlaw = stop\nside = rebound\nfrom = a\nto = ground\ndirection = z\n"
    "clearance = 0.027\nk = 2.1e5\nsmooth = 0.0017\n"
    "[element lin]\nlaw = damper\nfrom = a\nto = ground\ndirection = z\nc = 123.45\n"
    "[element asym]\nlaw = damper\nfrom = a\nto = ground\ndirection = z\n"
    "c_rebound = 183\nc_jounce = 71\nsmooth = 0.0113\n"
    "[element digr]\nlaw = damper\nfrom = a\nto = ground\ndirection = z\nc = 121\n"
    "c_high = 33\nv_knee = 0.027\nsmooth = 0.0041\n"
    "[element asdg]\nlaw = damper\nfrom = a\nto = ground\ndirection = z\n"
    "c_rebound = 183\nc_jounce = 71\nc_rebound_high = 63\nc_jounce_high = 24\n"
    "v_knee = 0.029\nsmooth = 0.0047\nscale = eps\n"
    "[element dtab]\nlaw = damper\nfrom = a\nto = ground\ndirection = z\n"
    "velocities = -1.5, -0.031, 0.002, 0.029, 1.6\nforces = -465, -165, 0.3, 39, 111\n"
    "smooth = 0.0047\n"
    "[element sharp]\nlaw = stop\nside = rebound\nfrom = a\nto = b\ndirection = z\n"
    "clearance = 0.011\nk = 3.3e5\n"
    "[element sb]\nlaw = spring\nfrom = b\nto = ground\ndirection = z\nk = 4.4e4\n"
    "[element mx]\nlaw = maxwell\nfrom = a\nto = b\ndirection = z\nk_series = 2.3e4\n"
    "c_rebound = 150\nc_jounce = 90\nsmooth = 0.02\n"
    "[element tyre]\nlaw = spring\nfrom = b\nto = road r\ndirection = z\nk = 9.5e4\n"
    "[input r]\ntype = road\nprofile = sine\namplitude = 0.013\nfrequency = freq\n"
    "[output F1]\nquantity = force\nelement = spring\n"
    "[output F2]\nquantity = force\nelement = poly\n"
    "[output F3]\nquantity = force\nelement = table\n"
    "[output F4]\nquantity = force\nelement = bump\n"
    "[output F5]\nquantity = force\nelement = rebound\n"
    "[output F6]\nquantity = force\nelement = lin\n"
    "[output F7]\nquantity = force\nelement = asym\n"
    "[output F8]\nquantity = force\nelement = digr\n"
    "[output F9]\nquantity = force\nelement = asdg\n"
    "[output F10]\nquantity = force\nelement = dtab\n"
    "[output F11]\nquantity = force\nelement = sharp\n"
    "[output F12]\nquantity = force\nelement = sb\n";

/* The element loop's direct law calls against the law descriptors, bit for bit: each
 * element's force (an output) equals rc_vehicle_element_force at its deflection and rate, the
 * f of the f-only pass equals the f of the pass with the Jacobian, and the Jacobian agrees with
 * central differences (the same model linearized too). Fails when the switch calls the wrong
 * law, a member table entry points at another element's coefficients or scale, or the f-only
 * pass drops more than the derivatives. */
static void test_every_law_direct(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load_text(kEveryLawIni, "every-law.ini", 0, &conf);
    rc_system *sys = rc_model_system(m);
    rc_vehicle *v = rc_model_vehicle(m);
    assert_int_equal(rc_vehicle_nq(v), 2);
    assert_int_equal(rc_vehicle_nmaxwell(v), 1);
    int n = rc_system_dim(sys), no = rc_system_nout(sys);
    assert_int_equal(no, 12);
    double p[8], u[5], f[5], f0[5], J[25], y[12];
    assert_true(rc_system_npar(sys) <= 8);
    rc_system_get_pars(sys, p);
    rc_vehicle_work *w = rc_vehicle_work_create(v);
    rc_error err;
    for (int trial = 0; trial < 9; trial++) {
        /* deflections over the stops and tables' corners, rates over the dampers' knees */
        u[0] = 0.045 * sin(1.3 * trial + 0.2);
        u[1] = 0.021 * cos(0.7 * trial + 0.5);
        u[2] = 0.06 * sin(2.1 * trial + 0.9);
        u[3] = 0.04 * cos(1.9 * trial);
        u[4] = 0.003 * sin(trial + 0.3);
        double t = 0.071 * trial;
        assert_int_equal(rc_vehicle_eval(v, w, t, u, p, f, J), 0);
        assert_int_equal(rc_vehicle_eval(v, w, t, u, p, f0, NULL), 0);
        for (int i = 0; i < n; i++)
            if (f[i] != f0[i])
                fail_msg("trial %d: f[%d] = %.17g with the Jacobian, %.17g without", trial, i, f[i],
                         f0[i]);
        assert_int_equal(rc_system_eval_outputs(sys, t, u, p, y, &err), 0);
        for (int k = 0; k < no; k++) {
            /* elements 0..9 act between a and the ground, 10 between a and b, 11 on b */
            double s = k < 10 ? u[0] : k == 10 ? u[0] - u[1] : u[1];
            double sd = k < 10 ? u[2] : k == 10 ? u[2] - u[3] : u[3];
            double F;
            assert_int_equal(rc_vehicle_element_force(v, w, k, p, s, sd, &F), 0);
            if (y[k] != F)
                fail_msg("trial %d: element %s: force %.17g in the model, %.17g by its law", trial,
                         rc_vehicle_element_name(v, k), y[k], F);
        }
    }
    rc_vehicle_work_free(w);
    check_jacobian_fd("every-law.ini", m);
    rc_model_free(m);
    rc_conf_free(conf);
    m = load_text(kEveryLawIni, "every-law.ini", 1, &conf);
    check_jacobian_fd("every-law.ini (linear)", m);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* ---------------------------------------------------------------------------------------------
 * Duffing as a one-body vehicle model (poly spring, damper, force input)
 * ------------------------------------------------------------------------------------------- */
static const char *const kDuffingIni =
    "[parameter omega]\nvalue = 0.5\n[parameter F]\nvalue = 0.5\n"
    "[body mass]\nmass = 1\ndofs = z\n"
    "[element spring]\nlaw = poly\nfrom = mass\nto = ground\ndirection = z\nk1 = 1\nk3 = 1\n"
    "[element damper]\nlaw = damper\nfrom = mass\nto = ground\ndirection = z\nc = 0.1\n"
    "[input push]\ntype = force\nbody = mass\ndirection = z\namplitude = F\n"
    "angular_frequency = omega\n"
    "[output x]\nquantity = displacement\nbody = mass\ndirection = z\n"
    "[run]\nparameter = omega\nstop = 3\n"
    "UZR = 1.5, 2.0          ; label points where the continued parameter takes these values\n";

static void test_duffing_model(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load_text(kDuffingIni, "duffing-model.ini", 0, &conf);
    const char *const extra[] = {"NTST=40", "NCOL=4", "DSMAX=0.02", NULL};
    recorder r = {0};
    assert_int_equal(run_conf(m, conf, extra, &r), RC_DONE);
    /* the C system of demos/duffing from the same start with the same keys */
    rc_system *cs = ridecont_system();
    rc_system_set_par(cs, OMEGA, NULL, 0.5);
    const char *const ckeys[] = {"parameter=omega", "STOP=3",     "UZR=1.5,2.0", "NTST=40",
                                 "NCOL=4",          "DSMAX=0.02", NULL};
    recorder rc = {0};
    assert_int_equal(run_branch(cs, ckeys, &rc, NULL, 0), RC_DONE);
    int iom = rc_system_find_par(rc_model_system(m), "omega");
    assert_int_equal(rec_count(&r, RC_PT_LP), 2);
    assert_int_equal(rec_count(&rc, RC_PT_LP), 2);
    /* folds of duffing.json (shooting, rtol 1e-11) to 1e-6 relative (the required tolerance) */
    assert_rel(rec_find(&r, RC_PT_LP, 0)->par[iom], 2.211935317018751, 1e-6);
    assert_rel(rec_find(&r, RC_PT_LP, 1)->par[iom], 1.4386701455142763, 1e-6);
    /* the same special points as the C system to 1e-8 (the same equations and discretization;
     * only the finite-difference parameter derivatives of the model differ, which move the
     * located points by far less) */
    for (int k = 0; k < 2; k++) {
        assert_rel(rec_find(&r, RC_PT_LP, k)->par[iom], rec_find(&rc, RC_PT_LP, k)->par[OMEGA],
                   1e-8);
        assert_rel(rec_find(&r, RC_PT_LP, k)->mon[0], rec_find(&rc, RC_PT_LP, k)->mon[0], 1e-8);
    }
    assert_int_equal(rec_count(&r, RC_PT_UZ), rec_count(&rc, RC_PT_UZ));
    assert_int_equal(rec_count(&r, RC_PT_UZ), 6);
    for (int k = 0; k < rec_count(&r, RC_PT_UZ); k++) {
        rec_point *a = rec_find(&r, RC_PT_UZ, k), *b = rec_find(&rc, RC_PT_UZ, k);
        assert_rel(a->par[iom], b->par[OMEGA], 1e-12);
        for (int j = 0; j < 3; j++) /* max, min, rms of x */
            assert_rel_floor(a->mon[j], b->mon[j], 1e-8, 1e-3);
        assert_rel(a->mu, b->mu, 1e-8);
    }
    rec_free(&r);
    rec_free(&rc);
    rc_system_free(cs);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* ---------------------------------------------------------------------------------------------
 * the linear quarter car (tests/data/reference/quarter_car_linear.json)
 * ------------------------------------------------------------------------------------------- */
static const char *const kQuarterIni =
    "[model]\nname = linear quarter car\n"
    "[parameter freq]\nvalue = 0.5\nunit = Hz\n"
    "[body sprung]\nmass = 250\ndofs = z\n[body wheel]\nmass = 35\ndofs = z\n"
    "[element spring]\nlaw = spring\nfrom = sprung\nto = wheel\ndirection = z\nk = 16e3\n"
    "[element damper]\nlaw = damper\nfrom = sprung\nto = wheel\ndirection = z\nc = 1.0e3\n"
    "[element tyre]\nlaw = spring\nfrom = wheel\nto = road r\ndirection = z\nk = 160e3\n"
    "[input r]\ntype = road\namplitude = 0.0123\nfrequency = freq\n"
    "[output zs]\nquantity = displacement\nbody = sprung\ndirection = z\n"
    "[output as]\nquantity = acceleration\nbody = sprung\ndirection = z\n"
    "[output tyre]\nquantity = force\nelement = tyre\n"
    "[run]\nparameter = freq\nSTOP = 20.5\nUZR = 1.0, 1.5, 2.0, 5.0, 10.0, 15.0, 20.0\n"
    "NTST = 60\nNCOL = 4\nDSMAX = 0.5\n";

static double complex quarter_hs(double f)
{
    const double ms = 250, mu = 35, ks = 16e3, cs = 1e3, kt = 160e3;
    double w = 2 * M_PI * f;
    double complex Ks = ks + I * w * cs;
    double complex D = (Ks - ms * w * w) * (Ks + kt - mu * w * w) - Ks * Ks;
    return kt * Ks / D;
}

static void test_quarter_car_linear(void **state)
{
    (void)state;
    /* |Zs/Zr| of quarter_car_linear.json at its tabulated frequencies: the closed form here
     * reproduces them (1e-12) */
    const double fs[] = {0.5, 1.0, 1.5, 2.0, 5.0, 10.0, 15.0, 20.0};
    const double hs[] = {1.1979497303424704,  2.218516303100656,   1.6166209969253114,
                         0.7238648469030285,  0.17033978723895477, 0.14605216071330984,
                         0.04113683653610602, 0.01284345862361049};
    for (int i = 0; i < 8; i++)
        assert_rel(cabs(quarter_hs(fs[i])), hs[i], 1e-12);
    for (int linear = 0; linear < 2; linear++) {
        rc_conf *conf;
        rc_model *m = load_text(kQuarterIni, "quarter.ini", linear, &conf);
        recorder r = {0};
        assert_int_equal(run_conf(m, conf, NULL, &r), RC_DONE);
        int izs = mon_index(m, "max(zs)"), ias = mon_index(m, "max(as)"),
            ift = mon_index(m, "max(tyre)");
        const double A = 0.0123;
        /* the starting point (0.5 Hz) and the user points */
        assert_int_equal(rec_count(&r, RC_PT_UZ), 7);
        for (int k = 0; k < 8; k++) {
            rec_point *q = k ? rec_find(&r, RC_PT_UZ, k - 1) : &r.p[0];
            double f = q->par[0], w = 2 * M_PI * f;
            assert_rel(f, fs[k], 1e-12);
            double complex H = quarter_hs(f);
            /* periodic response amplitude = |Zs/Zr| A to 1e-7 (the required tolerance; the
             * collocation error at NTST 60, NCOL 4 is ~1e-10 here) */
            assert_rel(q->mon[izs], cabs(H) * A, 1e-7);
            assert_rel(q->mon[ias], w * w * cabs(H) * A, 1e-7);
            /* the tyre force kt (Zu - Zr): tension positive */
            double complex Hu =
                160e3 * ((16e3 + I * w * 1e3) - 250 * w * w) /
                ((16e3 + I * w * 1e3 - 250 * w * w) * (16e3 + I * w * 1e3 + 160e3 - 35 * w * w) -
                 (16e3 + I * w * 1e3) * (16e3 + I * w * 1e3));
            assert_rel(q->mon[ift], 160e3 * cabs(Hu - 1) * A, 1e-7);
        }
        rec_free(&r);
        rc_model_free(m);
        rc_conf_free(conf);
    }
}

/* The [output] measures and [comfort] index of a vehicle, on the linear quarter car whose
 * sprung acceleration is the sine (2 pi f)^2 |Zs/Zr| A: crest sqrt 2, VDV, Cc (EN 12299 Wb),
 * Sperling's Wz and N_MV = 6 Cc_z in closed form at the user points */
static void test_vehicle_comfort_columns(void **state)
{
    (void)state;
    char ini[4096];
    const char *cut = strstr(kQuarterIni, "[output tyre]");
    snprintf(ini, sizeof ini, "%.*smeasures = crest, vdv, cc, wz\nvdv_time = 3600\n%s"
             "[comfort seat]\nz = as\n",
             (int)(cut - kQuarterIni), kQuarterIni, cut);
    rc_conf *conf;
    rc_model *m = load_text(ini, "quarter.ini", 1, &conf);
    rc_system *sys = rc_model_system(m);
    assert_int_equal(rc_system_measure_count(sys), 5);
    const char *const names[] = {"crest(as)", "vdv(as)", "cc(as)", "wz(as)", "nmv(seat)"};
    const char *const units[] = {"", "m/s^1.75", "m/s^2", "", ""};
    for (int k = 0; k < 5; k++) {
        assert_string_equal(rc_system_measure(sys, k)->name, names[k]);
        assert_string_equal(rc_system_measure(sys, k)->unit, units[k]);
    }
    recorder r = {0};
    assert_int_equal(run_conf(m, conf, NULL, &r), RC_DONE);
    const int base = 10; /* zs 3, as 4 (weighted), tyre 3 columns */
    for (int k = 0; k < 7; k++) {
        rec_point *q = rec_find(&r, RC_PT_UZ, k);
        double f = q->par[0], w = 2 * M_PI * f;
        double a = w * w * cabs(quarter_hs(f)) * 0.0123;
        double ak = a * rc_iso2631_gain(RC_ISO_WK, f), cc = a * rc_iso2631_gain(RC_ISO_WB, f);
        /* the collocation orbit matches the sine to about 1e-10 */
        assert_rel(q->mon[base], sqrt(2.0), 1e-8);
        assert_rel(q->mon[base + 1], ak * pow(3 * 3600 / 8.0, 0.25), 1e-7);
        assert_rel(q->mon[base + 2], cc / sqrt(2.0), 1e-7);
        assert_rel(q->mon[base + 3],
                   0.896 * pow(pow(100 * a, 3) * rc_sperling_weight(0, f) / f, 0.1), 1e-7);
        assert_rel(q->mon[base + 4], 6 * cc / sqrt(2.0), 1e-7);
    }
    rec_free(&r);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* ---------------------------------------------------------------------------------------------
 * Maxwell element: frequency response of the linearization
 * ------------------------------------------------------------------------------------------- */
static const char *const kMaxwellIni =
    "[parameter freq]\nvalue = 1\n"
    "[body mass]\nmass = 3.7\ndofs = z\n"
    "[element mx]\nlaw = maxwell\nfrom = mass\nto = ground\ndirection = z\n"
    "c_rebound = 1300\nc_jounce = 1100\nsmooth = 0.05\nk_series = 2.3e5\n"
    "[input push]\ntype = force\nbody = mass\ndirection = z\namplitude = 10\nfrequency = freq\n";

/* Z(w) = F / X of the element from the model's linear state space: the mass is driven by the
 * force input; X/F = 1 / (Z - m w^2). The state-space response is (i w I - A)^-1 b. */
static double complex maxwell_impedance(rc_vehicle *v, const double *p, double w)
{
    rc_vehicle_work *wk = rc_vehicle_work_create(v);
    double u0[3], f[3], J[9], fb[3];
    assert_int_equal(rc_vehicle_equilibrium(v, wk, p, u0), 0);
    assert_int_equal(rc_vehicle_eval(v, wk, 0, u0, p, f, J), 0);
    /* b: the force input at t = 0 (cos = 1) is 10 N on the mass */
    assert_int_equal(rc_vehicle_eval(v, wk, 0, u0, p, fb, NULL), 0);
    double complex M[9], b[3] = {0, fb[1] / 10.0 * 3.7 / 3.7, 0};
    for (int i = 0; i < 9; i++)
        M[i] = -J[i];
    for (int i = 0; i < 3; i++)
        M[i + 3 * i] += I * w;
    /* solve 3x3 by Cramer */
    double complex a = M[0], bb = M[3], c = M[6], d = M[1], e = M[4], ff = M[7], g = M[2], h = M[5],
                   k = M[8];
    double complex det = a * (e * k - ff * h) - bb * (d * k - ff * g) + c * (d * h - e * g);
    double complex x0 =
        (b[0] * (e * k - ff * h) - bb * (b[1] * k - ff * b[2]) + c * (b[1] * h - e * b[2])) / det;
    rc_vehicle_work_free(wk);
    /* x0 = X per unit force divided by the mass (b holds 1/m): X/F = x0 */
    double complex XF = x0;
    return 1.0 / XF + 3.7 * w * w;
}

static void test_maxwell_limits(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load_text(kMaxwellIni, "maxwell.ini", 1, &conf);
    rc_vehicle *v = rc_model_vehicle(m);
    assert_int_equal(rc_vehicle_nmaxwell(v), 1);
    double p[2];
    rc_system_get_pars(rc_model_system(m), p);
    /* the linearized damper is c = (cr + cj)/2 = 1200 N s/m; k = 2.3e5 N/m; corner w = k/c */
    const double c = 1200, k = 2.3e5, wc = k / c;
    for (int i = -3; i <= 3; i++) {
        double w = wc * pow(10.0, i);
        double complex Z = maxwell_impedance(v, p, w);
        /* exactly the series combination k c i w / (k + c i w) (1e-9: LAPACK-free 3x3
         * solve in double precision) */
        double complex Zx = k * c * I * w / (k + c * I * w);
        assert_true(cabs(Z - Zx) <= 1e-9 * cabs(Zx));
        if (i == -3) /* a pure damper: Z = c i w to 1e-3 (the next term is w / wc) */
            assert_true(cabs(Z - c * I * w) <= 1.1e-3 * c * w);
        if (i == 3) /* a pure spring: Z = k to 1e-3 (the next term is wc / w) */
            assert_true(cabs(Z - k) <= 1.1e-3 * k);
    }
    rc_model_free(m);
    rc_conf_free(conf);
}

/* ---------------------------------------------------------------------------------------------
 * inputs: delays, phases, profiles, speed units (the tyre deflection at u = 0 is -r(t))
 * ------------------------------------------------------------------------------------------- */
static const char *const kRoadIni =
    "[parameter V]\nvalue = 36\nunit = km/h\n"
    "[body b]\nmass = 1000\ndofs = z, roll, pitch\nIxx = 400\nIyy = 900\n"
    "[element front_left]\nlaw = spring\nfrom = b\nto = road r\npoint = 1.3, 0.8, 0\n"
    "direction = z\nk = 1e5\n"
    "[element front_right]\nlaw = spring\nfrom = b\nto = road r\npoint = 1.3, -0.8, 0\n"
    "direction = z\nk = 1e5\n"
    "[element rear_left]\nlaw = spring\nfrom = b\nto = road r\npoint = -1.7, 0.8, 0\n"
    "direction = z\nk = 1e5\n"
    "[input r]\ntype = road\nprofile = sine\namplitude = 0.02\nphase_deg = 30\n"
    "speed = V\nwavelength = 2.5\nphase_right = 1.1\n"
    "[output dfl]\nquantity = deflection\nelement = front_left\n"
    "[output dfr]\nquantity = deflection\nelement = front_right\n"
    "[output drl]\nquantity = deflection\nelement = rear_left\n";

static void test_road_delays(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load_text(kRoadIni, "road.ini", 0, &conf);
    rc_system *sys = rc_model_system(m);
    double p[2], u[6] = {0}, y[3], T;
    rc_system_get_pars(sys, p);
    rc_error err;
    /* f = V / lambda = 10 m/s / 2.5 m = 4 Hz (km/h taken from the parameter's unit) */
    assert_int_equal(rc_system_eval_period(sys, p, &T, &err), 0);
    assert_rel(T, 0.25, 1e-15);
    for (int i = 0; i < 7; i++) {
        double t = 0.0313 * i, w = 2 * M_PI * 4;
        assert_int_equal(rc_system_eval_outputs(sys, t, u, p, y, &err), 0);
        double ph = 30 * M_PI / 180;
        /* front wheels: no delay (the front-most wheel is the reference); the right one has
         * the extra phase; the rear wheel is delayed by the wheelbase 3 m / V (1e-14) */
        assert_rel_floor(y[0], -0.02 * sin(w * t + ph), 1e-13, 0.02);
        assert_rel_floor(y[1], -0.02 * sin(w * t + ph + 1.1), 1e-13, 0.02);
        assert_rel_floor(y[2], -0.02 * sin(w * (t - 3.0 / 10.0) + ph), 1e-13, 0.02);
    }
    rc_model_free(m);
    rc_conf_free(conf);
}

/* Elements whose road inputs share the phase (an axle's two wheels, one wheel's elements)
 * reuse the last element's profile value: consecutive elements here alternate between a hit
 * (fr after fl), a new input of another profile at the same phase (s_fl), a new phase (rl) and the first phase
 * again (fl2); each deflection must be its own input's profile at its own delay. */
static const char *const kRoadShareIni =
    "[parameter V]\nvalue = 36\nunit = km/h\n"
    "[body b]\nmass = 1000\ndofs = z, roll, pitch\nIxx = 400\nIyy = 900\n"
    "[element fl]\nlaw = spring\nfrom = b\nto = road r\npoint = 1.3, 0.8, 0\n"
    "direction = z\nk = 1e5\n"
    "[element fr]\nlaw = spring\nfrom = b\nto = road r\npoint = 1.3, -0.8, 0\n"
    "direction = z\nk = 1e5\n"
    "[element s_fl]\nlaw = spring\nfrom = b\nto = road s\npoint = 1.3, 0.8, 0\n"
    "direction = z\nk = 1e5\n"
    "[element rl]\nlaw = spring\nfrom = b\nto = road r\npoint = -1.7, 0.8, 0\n"
    "direction = z\nk = 1e5\n"
    "[element fl2]\nlaw = spring\nfrom = b\nto = road r\npoint = 1.3, 0.5, 0\n"
    "direction = z\nk = 1e5\n"
    "[input r]\ntype = road\nprofile = sine\namplitude = 0.02\nphase_deg = 30\n"
    "speed = V\nwavelength = 2.5\n"
    "[input s]\ntype = road\nprofile = harmonics\namplitudes = 0.01, 0.004\nphases = 0, 0\n"
    "phase_deg = 30\nspeed = V\nwavelength = 2.5\n"
    "[output dfl]\nquantity = deflection\nelement = fl\n"
    "[output dfr]\nquantity = deflection\nelement = fr\n"
    "[output dsfl]\nquantity = deflection\nelement = s_fl\n"
    "[output drl]\nquantity = deflection\nelement = rl\n"
    "[output dfl2]\nquantity = deflection\nelement = fl2\n";

static void test_road_shared_phases(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load_text(kRoadShareIni, "road-share.ini", 0, &conf);
    rc_system *sys = rc_model_system(m);
    double p[2], u[6] = {0}, y[5];
    rc_system_get_pars(sys, p);
    rc_error err;
    const double amp[5] = {0.02, 0.02, 0, 0.02, 0.02}, delay[5] = {0, 0, 0, 0.3, 0};
    for (int i = 0; i < 7; i++) {
        double t = 0.0313 * i, w = 2 * M_PI * 4, ph = 30 * M_PI / 180;
        assert_int_equal(rc_system_eval_outputs(sys, t, u, p, y, &err), 0);
        for (int k = 0; k < 5; k++) {
            double th = w * (t - delay[k]) + ph;
            /* s: the series 0.01 sin(th) + 0.004 sin(2 th) at the same phase as r's sine */
            double r = k == 2 ? 0.01 * sin(th) + 0.004 * sin(2 * th) : amp[k] * sin(th);
            assert_rel_floor(y[k], -r, 1e-13, 0.02);
        }
    }
    rc_model_free(m);
    rc_conf_free(conf);
}

/* rc_sincos (base.h), the inputs' sines and cosines, against libm's sin and cos: 4 million
 * arguments (uniform in |x| < 8 and < 1e6, and near multiples of pi/2 up to 3e5 pi, where the
 * reduction cancels most), within 1.2e-16 absolute and 2 units in the last place; exact at 0,
 * odd in x for sin and even for cos bit for bit, libm's values from |x| = 1e6 and NaN for NaN
 * and infinities, x and 1 below 2^-27 (-0 included). Fails with the last part of pi/2 dropped
 * from the reduction (1.3e-15), a coefficient's tenth digit changed (3e-13), a quadrant's sign
 * or swap wrong, or sin(-0) = +0. */
static void test_sincos(void **state)
{
    (void)state;
    unsigned long long seed = 88172645463325252ull;
    double worst_abs = 0, worst_ulp = 0;
    for (long i = 0; i < 4000000; i++) {
        seed ^= seed << 13, seed ^= seed >> 7, seed ^= seed << 17; /* xorshift64 */
        double r = (double)(seed >> 11) / 9007199254740992.0, x;   /* [0, 1) */
        if (i % 3 == 0)
            x = (2 * r - 1) * 8;
        else if (i % 3 == 1)
            x = (2 * r - 1) * 1e6 * 0.999999;
        else
            x = (double)(seed % 600000) * (M_PI / 2) + (r - 0.5) * 1e-6;
        double sn, cs, rs = sin(x), rcos = cos(x);
        rc_sincos(x, &sn, &cs);
        double es = fabs(sn - rs), ec = fabs(cs - rcos);
        worst_abs = fmax(worst_abs, fmax(es, ec));
        double us = es / (nextafter(fabs(rs), INFINITY) - fabs(rs));
        double uc = ec / (nextafter(fabs(rcos), INFINITY) - fabs(rcos));
        worst_ulp = fmax(worst_ulp, fmax(us, uc));
        double sm, cm, msn = -sn;
        rc_sincos(-x, &sm, &cm);
        assert_memory_equal(&sm, &msn, sizeof sm);
        assert_memory_equal(&cm, &cs, sizeof cm);
    }
    printf("    rc_sincos against libm: largest error %.3g absolute, %.3g ulp\n", worst_abs,
           worst_ulp);
    assert_true(worst_abs <= 1.2e-16);
    assert_true(worst_ulp <= 2.0);
    double sn, cs;
    rc_sincos(0.0, &sn, &cs);
    assert_true(sn == 0 && !signbit(sn) && cs == 1);
    rc_sincos(-0.0, &sn, &cs); /* sin is odd at 0 too, as libm's */
    assert_true(sn == 0 && signbit(sn) && cs == 1);
    const double tiny[] = {1e-300, -3e-9, 7.4e-9, 0x1p-27, -0x1p-27};
    for (int k = 0; k < 5; k++) { /* below 2^-27 and at it: libm's values bit for bit */
        rc_sincos(tiny[k], &sn, &cs);
        double rs = sin(tiny[k]), rcos = cos(tiny[k]);
        assert_memory_equal(&sn, &rs, sizeof sn);
        assert_memory_equal(&cs, &rcos, sizeof cs);
    }
    const double big[] = {1e6, -1e6, 3.7e9, 1e300};
    for (int k = 0; k < 4; k++) {
        rc_sincos(big[k], &sn, &cs);
        assert_true(sn == sin(big[k]) && cs == cos(big[k]));
    }
    const double bad[] = {NAN, INFINITY, -INFINITY};
    for (int k = 0; k < 3; k++) {
        rc_sincos(bad[k], &sn, &cs);
        assert_true(isnan(sn) && isnan(cs));
    }
}

/* The inputs' sines and cosines are a function of the phase alone: every value must be that
 * of a first evaluation, whatever was evaluated before. One model evaluates 6 000 times once
 * each in order, the other the same times three times in a scrambled order; the outputs, f,
 * df/du and the frequency column (sine and harmonic roads, a damper on the road's rate) must
 * agree bit for bit, and the deflections with the profile. rc_sincos keeps nothing between
 * calls, so this guards the model's evaluation against any state it may come to keep (a memo
 * that returns a stale value fails it). */
static void test_road_trig_order(void **state)
{
    (void)state;
    const char *ini =
        "[parameter f]\nvalue = 2.37\nunit = Hz\n"
        "[body b]\nmass = 10\ndofs = z\n"
        "[element t1]\nlaw = spring\nfrom = b\nto = road r\ndirection = z\nk = 1e4\n"
        "[element t2]\nlaw = spring\nfrom = b\nto = road h\ndirection = z\nk = 1e4\n"
        "[element t3]\nlaw = damper\nfrom = b\nto = road r\ndirection = z\nc = 30\n"
        "[input r]\ntype = road\nprofile = sine\namplitude = 0.02\nfrequency = f\n"
        "[input h]\ntype = road\nprofile = harmonics\namplitudes = 0.01, 0.003\n"
        "phases = 0.3, -1.2\nfrequency = f\n"
        "[output d1]\nquantity = deflection\nelement = t1\n"
        "[output d2]\nquantity = deflection\nelement = t2\n"
        "[output F3]\nquantity = force\nelement = t3\n";
    enum { NT = 6000, NV = 3 + 2 + 4 + 2 };
    rc_conf *ca, *cb;
    rc_model *ma = load_text(ini, "memo-a.ini", 0, &ca), *mb = load_text(ini, "memo-b.ini", 0, &cb);
    rc_system *sa = rc_model_system(ma), *sb = rc_model_system(mb);
    rc_syswork *wa = rc_syswork_create(sa), *wb = rc_syswork_create(sb);
    double p[4], u[2] = {0.004, -0.03};
    assert_true(rc_system_npar(sa) <= 4);
    rc_system_get_pars(sa, p);
    double *ref = calloc((size_t)NT * NV, sizeof *ref), got[NV];
    assert_non_null(ref);
    rc_error err;
    for (int pass = 0; pass < 4; pass++)
        for (int i = 0; i < NT; i++) {
            /* pass 0: model b in order; passes 1-3: model a, scrambled (7919 is prime) */
            int k = pass == 0 ? i : (int)(((long)i * 7919 + pass * 1013) % NT);
            double t = 0.4219 * k / NT * (1 + k % 3);
            rc_system *s = pass == 0 ? sb : sa;
            double *v = pass == 0 ? ref + (size_t)k * NV : got;
            assert_int_equal(rc_system_eval_outputs(s, t, u, p, v, &err), 0);
            assert_int_equal(rc_system_eval(s, pass == 0 ? wb : wa, t, u, p, v + 3, v + 5, 0,
                                            NULL, NULL, NULL, &err),
                             0);
            assert_int_equal(rc_system_eval_dpar(s, t, -t / p[0], u, p, 0, v + 9, &err), 0);
            if (pass == 0) {
                double th = 2 * M_PI * p[0] * t;
                double r = 0.01 * sin(th + 0.3) + 0.003 * sin(2 * th - 1.2);
                assert_rel_floor(v[0], u[0] - 0.02 * sin(th), 1e-12, 0.02);
                assert_rel_floor(v[1], u[0] - r, 1e-12, 0.02);
            } else {
                assert_memory_equal(got, ref + (size_t)k * NV, sizeof got);
            }
        }
    free(ref);
    rc_syswork_free(wa);
    rc_syswork_free(wb);
    rc_model_free(ma);
    rc_model_free(mb);
    rc_conf_free(ca);
    rc_conf_free(cb);
}

/* The column of parameter ip of the model text ini at (t, dtdp, u, p) from a model loaded for
 * it alone (nothing evaluated before). */
static void dpar_fresh(const char *ini, double t, double dtdp, const double *u, const double *p,
                       int ip, double *col)
{
    rc_conf *conf;
    rc_model *m = load_text(ini, "rates-fresh.ini", 0, &conf);
    rc_error err;
    assert_int_equal(rc_system_eval_dpar(rc_model_system(m), t, dtdp, u, p, ip, col, &err), 0);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* sys_dpar keeps the inputs' rates (d omega/dp, dA/dp, the delays' phase rates) from one call
 * to the next while the parameter and the prepared parameters stay: columns of the frequency
 * and the amplitude, alternating and at two speeds (the rear wheel's delay, and with it the
 * rate of its phase in the frequency, depends on the speed), must equal those of a model that
 * evaluates nothing else, bit for bit. Fails when the kept rates ignore the parameter or
 * survive a new preparation. */
static void test_dpar_rates_follow(void **state)
{
    (void)state;
    const char *ini =
        "[parameter f]\nvalue = 3.1\nunit = Hz\n[parameter V]\nvalue = 36\nunit = km/h\n"
        "[parameter A]\nvalue = 0.02\n"
        "[body b]\nmass = 1000\ndofs = z, pitch\nIyy = 900\n"
        "[element front]\nlaw = spring\nfrom = b\nto = road r\npoint = 1.3, 0, 0\n"
        "direction = z\nk = 1e5\n"
        "[element rear]\nlaw = damper\nfrom = b\nto = road r\npoint = -1.7, 0, 0\n"
        "direction = z\nc = 3e3\n"
        "[input r]\ntype = road\nprofile = sine\namplitude = A\nfrequency = f\nspeed = V\n";
    rc_conf *conf;
    rc_model *m = load_text(ini, "rates.ini", 0, &conf);
    rc_system *sys = rc_model_system(m);
    int iv = rc_system_find_par(sys, "V"), ia = rc_system_find_par(sys, "A");
    int iff = rc_system_find_par(sys, "f");
    assert_true(iv >= 0 && ia >= 0 && iff >= 0 && rc_system_npar(sys) <= 4);
    assert_true(rc_system_has_dpar(sys, iff) && rc_system_has_dpar(sys, ia));
    double p[4], u[4] = {0.01, -0.002, 0.03, 0.1}, col[4], ref[4];
    rc_system_get_pars(sys, p);
    rc_error err;
    const int seq[6] = {iff, ia, iff, iff, ia, iff};
    for (int k = 0; k < 6; k++) {
        if (k == 3)
            p[iv] = 61.7; /* a new preparation with other delays */
        double t = 0.071 + 0.05 * k, dtdp = -0.003 * k;
        assert_int_equal(rc_system_eval_dpar(sys, t, dtdp, u, p, seq[k], col, &err), 0);
        dpar_fresh(ini, t, dtdp, u, p, seq[k], ref);
        assert_memory_equal(col, ref, sizeof col);
    }
    rc_model_free(m);
    rc_conf_free(conf);
}

static void test_road_profiles(void **state)
{
    (void)state;
    const char *ini =
        "[parameter f]\nvalue = 2\n"
        "[body b]\nmass = 10\ndofs = z\n"
        "[element t1]\nlaw = spring\nfrom = b\nto = road h\ndirection = z\nk = 1e4\n"
        "[element t2]\nlaw = spring\nfrom = b\nto = road tab\ndirection = z\nk = 1e4\n"
        "[element t3]\nlaw = damper\nfrom = b\nto = road tab\ndirection = z\nc = 1\n"
        "[input h]\ntype = road\nprofile = harmonics\namplitudes = 0.01, 0.003, 0.002\n"
        "phases = 0.3, -1.2, 2.0\nfrequency = f\n"
        "[input tab]\ntype = road\nprofile = table\npositions = 0, 1, 2.5\n"
        "heights = 0, 0.02, -0.01\nwavelength = 4\nfrequency = f\nsmooth = 0.2\n"
        "[output d1]\nquantity = deflection\nelement = t1\n"
        "[output d2]\nquantity = deflection\nelement = t2\n"
        "[output F3]\nquantity = force\nelement = t3\n";
    rc_conf *conf;
    rc_model *m = load_text(ini, "profiles.ini", 0, &conf);
    rc_system *sys = rc_model_system(m);
    double p[2], u[2] = {0, 0}, y[3];
    rc_system_get_pars(sys, p);
    rc_error err;
    for (int i = 0; i < 40; i++) {
        double t = 0.5 * i / 40, th = 2 * M_PI * 2 * t;
        assert_int_equal(rc_system_eval_outputs(sys, t, u, p, y, &err), 0);
        double r = 0.01 * sin(th + 0.3) + 0.003 * sin(2 * th - 1.2) + 0.002 * sin(3 * th + 2.0);
        assert_rel_floor(y[0], -r, 1e-13, 0.01); /* the series, exactly */
        /* the table: position x = lambda f t (mod 4 m), linear between the points away from
         * the rounded corners (|x - x_i| >= 0.1 m) */
        double x = fmod(4 * 2 * t, 4.0), rt;
        if (x < 1)
            rt = 0.02 * x;
        else if (x < 2.5)
            rt = 0.02 - 0.03 * (x - 1) / 1.5;
        else
            rt = -0.01 + 0.01 * (x - 2.5) / 1.5;
        int near = fabs(x - 1) < 0.1 || fabs(x - 2.5) < 0.1 || x < 0.1 || x > 3.9;
        if (!near) {
            assert_rel_floor(y[1], -rt, 1e-12, 0.01);
            /* the damper sees -r'(t) = -lambda f dr/dx: the segment slope times 8 m/s */
            double slope = x < 1 ? 0.02 : (x < 2.5 ? -0.02 : 0.01 / 1.5);
            assert_rel_floor(y[2], -8 * slope, 1e-12, 0.01);
        }
    }
    /* at a corner: the parabola is w/8 (slope change) off the point (x = 1 at t = 1/8 s) */
    assert_int_equal(rc_system_eval_outputs(sys, 0.125, u, p, y, &err), 0);
    assert_rel_floor(-y[1], 0.02 + (-0.02 - 0.02) * 0.2 / 8, 1e-12, 0.01);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* The vehicle's combined evaluation (rc_system_eval_points_dpar by its rc_rhs_dpar_fn) gives
 * f, df/du and the column `col` of sys_dpar bit for bit as the separate calls do. */
static void fused_same(rc_system *sys, rc_syswork *sw, double t, double dtdp, const double *u,
                       const double *p, int ip, const double *col)
{
    int n = rc_system_dim(sys);
    double *f = calloc((size_t)n, sizeof *f), *J = calloc((size_t)n * n, sizeof *J);
    double *f1 = calloc((size_t)n, sizeof *f1), *J1 = calloc((size_t)n * n, sizeof *J1);
    double *c1 = calloc((size_t)n, sizeof *c1);
    rc_error err;
    assert_true(rc_system_has_rhs_dpar(sys));
    assert_int_equal(rc_system_eval(sys, sw, t, u, p, f, J, 0, NULL, NULL, NULL, &err), 0);
    assert_int_equal(rc_system_eval_points_dpar(sys, sw, 1, &t, &dtdp, u, p, f1, J1, ip, c1, &err),
                     0);
    assert_memory_equal(f1, f, sizeof(double) * (size_t)n);
    assert_memory_equal(J1, J, sizeof(double) * (size_t)n * n);
    assert_memory_equal(c1, col, sizeof(double) * (size_t)n);
    free(f);
    free(J);
    free(f1);
    free(J1);
    free(c1);
}

/* The total parameter derivative of the input parameters (rc_system_eval_dpar: frequency,
 * speed, amplitude, excitation) against central differences of f along (t + dtdp h, p + h),
 * on models with road inputs of every kind of frequency (Hz, rad/s, a speed with a
 * wavelength), delays, a right-wheel phase, harmonic profiles, a force input and the linear
 * model; and only those parameters have it. Fails when a rate of rc_veh_prepare's formulas
 * (omega, A, V, the delays' phases) or of the profile is wrong, or a parameter used elsewhere
 * is taken for an input's; and the combined evaluation (fused_same) gives the same column, f
 * and df/du as the separate calls. */
static void check_dpar(const char *name, rc_model *m, int expect)
{
    rc_system *sys = rc_model_system(m);
    int n = rc_system_dim(sys), np = rc_system_npar(sys), nq = rc_vehicle_nq(rc_model_vehicle(m));
    double *p = calloc((size_t)np, sizeof *p), *u = calloc((size_t)n, sizeof *u);
    double *col = calloc((size_t)n, sizeof *col), *fp = calloc((size_t)n, sizeof *fp);
    double *fm = calloc((size_t)n, sizeof *fm);
    rc_syswork *sw = rc_syswork_create(sys);
    rc_error err;
    rc_system_get_pars(sys, p);
    int found = 0;
    for (int ip = 0; ip < np; ip++) {
        if (!rc_system_has_dpar(sys, ip))
            continue;
        found++;
        for (int trial = 0; trial < 4; trial++) {
            for (int i = 0; i < n; i++)
                u[i] = 0.03 * sin(1.3 * i + 2.1 * trial + 0.3) * (i < nq ? 1 : 4);
            double t = 0.093 + 0.217 * trial, dtdp = trial == 0 ? 0 : -0.41 * trial;
            assert_int_equal(rc_system_eval_dpar(sys, t, dtdp, u, p, ip, col, &err), 0);
            fused_same(sys, sw, t, dtdp, u, p, ip, col);
            double p0 = p[ip], h = 1e-6 * fmax(fabs(p0), 1.0);
            p[ip] = p0 + h;
            assert_int_equal(
                rc_system_eval(sys, sw, t + dtdp * h, u, p, fp, NULL, 0, NULL, NULL, NULL, &err),
                0);
            p[ip] = p0 - h;
            assert_int_equal(
                rc_system_eval(sys, sw, t - dtdp * h, u, p, fm, NULL, 0, NULL, NULL, NULL, &err),
                0);
            p[ip] = p0;
            double scale = 0;
            for (int i = 0; i < n; i++)
                scale = fmax(scale, fabs(col[i]));
            for (int i = 0; i < n; i++) {
                double fd = (fp[i] - fm[i]) / (2 * h);
                /* central differences with h = 1e-6 relative: truncation and rounding below
                 * 1e-6 of the column's largest entry */
                if (!(fabs(fd - col[i]) <= 1e-6 * (scale + 1e-3)))
                    fail_msg("%s: d/d%s row %d (t %g, dtdp %g): %.10g, differences %.10g", name,
                             rc_system_par_name(sys, ip), i, t, dtdp, col[i], fd);
            }
        }
    }
    assert_int_equal(found, expect);
    rc_syswork_free(sw);
    free(p);
    free(u);
    free(col);
    free(fp);
    free(fm);
}

static void test_input_par_derivative(void **state)
{
    (void)state;
    const struct {
        const char *name, *text;
        int expect;
    } texts[] = {{"road.ini", kRoadIni, 2},              /* V (a speed), excitation */
                 {"road-share.ini", kRoadShareIni, 2},   /* V, excitation; harmonics */
                 {"every-law.ini", kEveryLawIni, 2},     /* freq (Hz), excitation; not eps */
                 {"duffing-model.ini", kDuffingIni, 3}}; /* omega (rad/s), F (force), exc. */
    for (size_t k = 0; k < sizeof texts / sizeof texts[0]; k++)
        for (int linear = 0; linear < 2; linear++) {
            rc_conf *conf;
            rc_model *m = load_text(texts[k].text, texts[k].name, linear, &conf);
            check_dpar(texts[k].name, m, texts[k].expect);
            rc_model_free(m);
            rc_conf_free(conf);
        }
    /* bus-quarter: freq and A (not eps, k_air, liftoff, w_stop); bus-half and rail-full have
     * delays; bus-full four wheels on one input */
    const struct {
        const char *path;
        int expect;
    } files[] = {{"constants/bus-quarter.ini", 3},
                 {"constants/bus-half.ini", -1},
                 {"constants/bus-full.ini", -1},
                 {"constants/rail-full.ini", -1}};
    for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
        rc_conf *conf;
        rc_model *m = load_file(files[k].path, 0, &conf);
        rc_system *sys = rc_model_system(m);
        int cnt = 0;
        for (int ip = 0; ip < rc_system_npar(sys); ip++)
            cnt += rc_system_has_dpar(sys, ip);
        assert_true(cnt >= 2);
        check_dpar(files[k].path, m, files[k].expect < 0 ? cnt : files[k].expect);
        rc_model_free(m);
        rc_conf_free(conf);
    }
}

/* ---------------------------------------------------------------------------------------------
 * the same branch continued in frequency and in speed
 * ------------------------------------------------------------------------------------------- */
static const char *const kHalfFreq =
    "[parameter f]\nvalue = 1.0\n[parameter V]\nvalue = 3.0\n"
    "[body body]\nmass = 1200\ndofs = z, pitch\nIyy = 1500\n"
    "[body fa]\nmass = 60\ndofs = z\ncg = 1.2, 0, 0\n[body ra]\nmass = 70\ndofs = z\n"
    "cg = -1.4, 0, 0\n"
    "[element fs]\nlaw = spring\nfrom = body\nto = fa\npoint = 1.2, 0, 0\ndirection = z\n"
    "k = 3e4\n"
    "[element fd]\nlaw = damper\nfrom = body\nto = fa\npoint = 1.2, 0, 0\ndirection = z\n"
    "c_rebound = 2600\nc_jounce = 1100\nsmooth = 0.02\n"
    "[element fstop]\nlaw = stop\nside = bump\nfrom = body\nto = fa\npoint = 1.2, 0, 0\n"
    "direction = z\nclearance = 0.02\nk = 4e5\nsmooth = 0.003\n"
    "[element rs]\nlaw = spring\nfrom = body\nto = ra\npoint = -1.4, 0, 0\ndirection = z\n"
    "k = 3.3e4\n"
    "[element rd]\nlaw = damper\nfrom = body\nto = ra\npoint = -1.4, 0, 0\ndirection = z\n"
    "c = 1500\n"
    "[element ft]\nlaw = spring\nfrom = fa\nto = road r\npoint = 1.2, 0, 0\ndirection = z\n"
    "k = 2e5\n"
    "[element rt]\nlaw = spring\nfrom = ra\nto = road r\npoint = -1.4, 0, 0\ndirection = z\n"
    "k = 2e5\n"
    "[output zf]\nquantity = displacement\nbody = body\npoint = 1.9, 0, 0\ndirection = z\n"
    "[output tr]\nquantity = deflection\nelement = fs\n";

static void test_frequency_vs_speed(void **state)
{
    (void)state;
    char a[4096], b[4096];
    /* wavelength 3 m: f = V / 3; the start and the user points are the same orbits */
    snprintf(a, sizeof a,
             "%s[input r]\ntype = road\namplitude = 0.015\nfrequency = f\n"
             "wavelength = 3\n[run]\nparameter = f\nSTOP = 6\nUZR = 1.5, 2.25, 3.4, 5.2\n"
             "NTST = 50\nDSMAX = 0.1\nIAD = 0\nEPSU = 1e-11\nEPSL = 1e-11\n",
             kHalfFreq);
    snprintf(b, sizeof b,
             "%s[input r]\ntype = road\namplitude = 0.015\nspeed = V\n"
             "wavelength = 3\n[run]\nparameter = V\nSTOP = 18\nUZR = 4.5, 6.75, 10.2, 15.6\n"
             "NTST = 50\nDSMAX = 0.3\nIAD = 0\nEPSU = 1e-11\nEPSL = 1e-11\n",
             kHalfFreq);
    rc_conf *ca, *cb;
    rc_model *ma = load_text(a, "freq.ini", 0, &ca), *mb = load_text(b, "speed.ini", 0, &cb);
    recorder ra = {0}, rb = {0};
    assert_int_equal(run_conf(ma, ca, NULL, &ra), RC_DONE);
    assert_int_equal(run_conf(mb, cb, NULL, &rb), RC_DONE);
    assert_int_equal(rec_count(&ra, RC_PT_UZ), 4);
    assert_int_equal(rec_count(&rb, RC_PT_UZ), 4);
    for (int k = -1; k < 4; k++) {
        rec_point *x = k < 0 ? &ra.p[0] : rec_find(&ra, RC_PT_UZ, k);
        rec_point *y = k < 0 ? &rb.p[0] : rec_find(&rb, RC_PT_UZ, k);
        /* the same orbit of the same discretization (fixed uniform mesh, IAD = 0): periods to
         * 1e-12, monitors to 1e-8 (each is converged to EPSU 1e-11 on its own path) */
        assert_rel(x->period, y->period, 1e-12);
        for (int j = 0; j < x->nmon; j++)
            assert_rel_floor(x->mon[j], y->mon[j], 1e-8, 1e-6);
        assert_rel(x->mu, y->mu, 1e-7);
    }
    rec_free(&ra);
    rec_free(&rb);
    rc_model_free(ma);
    rc_model_free(mb);
    rc_conf_free(ca);
    rc_conf_free(cb);
}

/* ---------------------------------------------------------------------------------------------
 * bus-half: the rear wheel's delay wheelbase / V against the closed-form linear response
 * ------------------------------------------------------------------------------------------- */
/* the linearized bus-half.ini written out by hand: q = (z, theta, zf, zr); a body point at x
 * moves z - x theta; the asymmetric dampers linearize to (c_rebound + c_jounce)/2 (the knees at
 * 0.3 m/s are far from v = 0); the stops contribute k sigmoid(-d/w) */
static void bus_half_closed(double Vkmh, double lambda, double A, double *drv, double *trf)
{
    const double M[4] = {12000, 1.45e5, 700, 1200};
    const double a = 3.658, b = 2.242, kf = 3.0e5, kr = 5.0e5, ktf = 1.9e6, ktr = 3.8e6;
    const double cf = 0.5 * (26000 + 11000), cr = 0.5 * (41600 + 17600);
    const double w_stop = 0.002;
    double kstf = 3.0e6 * rc_sigmoid(-0.06 / w_stop) + 4.0e6 * rc_sigmoid(-0.08 / w_stop);
    double kstr = 4.0e6 * rc_sigmoid(-0.06 / w_stop) + 5.0e6 * rc_sigmoid(-0.08 / w_stop);
    double V = Vkmh / 3.6, f = V / lambda, w = 2 * M_PI * f;
    /* kinematic vectors: front suspension g = (1, -a, -1, 0), rear (1, b, 0, -1) */
    const double gf[4] = {1, -a, -1, 0}, gr[4] = {1, b, 0, -1};
    double complex D[16] = {0}, B[4] = {0};
    for (int i = 0; i < 4; i++) {
        D[i + 4 * i] += -w * w * M[i];
        for (int j = 0; j < 4; j++) {
            D[i + 4 * j] += (kf + kstf + I * w * cf) * gf[i] * gf[j];
            D[i + 4 * j] += (kr + kstr + I * w * cr) * gr[i] * gr[j];
        }
    }
    D[2 + 4 * 2] += ktf;
    D[3 + 4 * 3] += ktr;
    /* road r = A sin(w t) at the front, A sin(w (t - L/V)) at the rear: phasors */
    double tau = (a + b) / V;
    B[2] = ktf * A;
    B[3] = ktr * A * cexp(-I * w * tau);
    /* Gaussian elimination */
    for (int c = 0; c < 4; c++) {
        for (int r = c + 1; r < 4; r++) {
            double complex fct = D[r + 4 * c] / D[c + 4 * c];
            for (int k = c; k < 4; k++)
                D[r + 4 * k] -= fct * D[c + 4 * k];
            B[r] -= fct * B[c];
        }
    }
    double complex X[4];
    for (int r = 3; r >= 0; r--) {
        double complex s = B[r];
        for (int k = r + 1; k < 4; k++)
            s -= D[r + 4 * k] * X[k];
        X[r] = s / D[r + 4 * r];
    }
    /* driver: 1 m ahead of the front axle; accelerations are w^2 times displacements */
    *drv = w * w * cabs(X[0] - 4.658 * X[1]);
    *trf = cabs(X[0] - a * X[1] - X[2]);
}

static void test_bus_half_delay(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load_file("constants/bus-half.ini", 1, &conf);
    const char *const extra[] = {"STOP=120", "UZR=20, 37.5, 55, 80, 110", NULL};
    recorder r = {0};
    assert_int_equal(run_conf(m, conf, extra, &r), RC_DONE);
    int idr = mon_index(m, "max(driver)"), itr = mon_index(m, "max(front_travel)");
    assert_int_equal(rec_count(&r, RC_PT_UZ), 5);
    int iV = rc_system_find_par(rc_model_system(m), "V");
    for (int k = 0; k < 5; k++) {
        rec_point *q = rec_find(&r, RC_PT_UZ, k);
        double drv, trf;
        bus_half_closed(q->par[iV], 1.5, 0.01, &drv, &trf);
        /* 1e-7 relative: the linear model's periodic response is sinusoidal; the collocation
         * error at NTST 60, NCOL 4 is far below */
        assert_rel(q->mon[idr], drv, 1e-7);
        assert_rel(q->mon[itr], trf, 1e-7);
        /* without the delay the response would differ by far more than the tolerance */
        double d0, t0;
        bus_half_closed(q->par[iV] * 1e9, 1.5 * 1e9, 0.01, &d0, &t0); /* same f, ~no delay */
        assert_true(fabs(d0 - drv) > 1e-3 * drv);
    }
    rec_free(&r);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* ---------------------------------------------------------------------------------------------
 * static equilibrium with gravity, the linear model, outputs and weightings
 * ------------------------------------------------------------------------------------------- */
static void test_gravity_equilibrium(void **state)
{
    (void)state;
    /* two bodies on springs under gravity: static deflections -m g / k (tension positive),
     * and a spring preloaded by the weight it carries stays at zero deflection */
    const char *ini = "[model]\ngravity = on\ng = 9.81\n"
                      "[body a]\nmass = 250\ndofs = z\n[body b]\nmass = 35\ndofs = z\n"
                      "[element s]\nlaw = spring\nfrom = a\nto = b\ndirection = z\nk = 16e3\n"
                      "[element stop]\nlaw = stop\nside = bump\nfrom = a\nto = b\n"
                      "direction = z\nclearance = 0.12\nk = 1e6\nsmooth = 0.001\n"
                      "[element t]\nlaw = spring\nfrom = b\nto = ground\ndirection = z\n"
                      "k = 160e3\npreload = -343.35\n"
                      "[output ds]\nquantity = deflection\nelement = s\n"
                      "[output dt]\nquantity = deflection\nelement = t\n";
    for (int linear = 0; linear < 2; linear++) {
        rc_conf *conf;
        rc_model *m = load_text(ini, "gravity.ini", linear, &conf);
        rc_vehicle *v = rc_model_vehicle(m);
        rc_vehicle_work *w = rc_vehicle_work_create(v);
        double p[1], u0[4], y[2];
        rc_system_get_pars(rc_model_system(m), p);
        assert_int_equal(rc_vehicle_equilibrium(v, w, p, u0), 0);
        rc_error err;
        assert_int_equal(rc_system_eval_outputs(rc_model_system(m), 0, u0, p, y, &err), 0);
        /* s = -250 g / 16e3 = -0.1533 m: 0.033 m past the bump stop's clearance, so the stop
         * carries part of the load: solve 16e3 s + F_stop(s) = -250 g independently */
        double s = -0.15;
        for (int it = 0; it < 60; it++) {
            const double c[3] = {0.12, 1e6, 0.001};
            double F, Fs, Fv;
            rc_law_stop_bump.eval(s, 0, c, &F, &Fs, &Fv);
            s -= (16e3 * s + F + 250 * 9.81) / (16e3 + Fs);
        }
        assert_rel(y[0], s, 1e-10); /* Newton to 1e-12 relative */
        /* the tyre: preload -343.35 N = -(35 + 250) g + ... its deflection carries the rest:
         * 160e3 s_t - 343.35 = -285 g */
        assert_rel(y[1], (-285 * 9.81 + 343.35) / 160e3, 1e-10);
        rc_vehicle_work_free(w);
        rc_model_free(m);
        rc_conf_free(conf);
    }
}

/* Parameters anywhere: g, a mass, a point (-a), direction components, a phase in degrees; a
 * change of a geometry parameter is seen by the next evaluation. */
static void test_parameters_everywhere(void **state)
{
    (void)state;
    const char *ini = "[model]\ngravity = on\ng = gg\n"
                      "[parameter gg]\nvalue = 9.81\n[parameter m]\nvalue = 20\n"
                      "[parameter a]\nvalue = 0.5\n[parameter tilt]\nvalue = 0\n"
                      "[parameter ph]\nvalue = 30\n"
                      "[body b]\nmass = m\ndofs = z, pitch\nIyy = 3\n"
                      "[element s1]\nlaw = spring\nfrom = b\nto = ground\npoint = -a, 0, 0\n"
                      "direction = tilt, 0, 1\nk = 1e4\n"
                      "[element s2]\nlaw = spring\nfrom = b\nto = ground\npoint = a, 0, 0\n"
                      "direction = z\nk = 1e4\n"
                      "[input f]\ntype = force\nbody = b\ndirection = z\namplitude = 1\n"
                      "frequency = 1\nphase_deg = ph\n"
                      "[output d1]\nquantity = deflection\nelement = s1\n"
                      "[output z]\nquantity = displacement\nbody = b\npoint = -a, 0, 0\n"
                      "direction = z\n";
    rc_conf *conf;
    rc_model *m = load_text(ini, "params.ini", 0, &conf);
    rc_system *sys = rc_model_system(m);
    rc_vehicle *v = rc_model_vehicle(m);
    rc_vehicle_work *w = rc_vehicle_work_create(v);
    double p[6], u0[4], y[2], f[4];
    rc_system_get_pars(sys, p);
    /* equilibrium: two springs share the weight: s = -m g / (2 k) (1e-12) */
    assert_int_equal(rc_vehicle_equilibrium(v, w, p, u0), 0);
    assert_rel(u0[0], -20 * 9.81 / 2e4, 1e-12);
    p[0] = 5.0; /* g */
    p[1] = 30;  /* mass */
    assert_int_equal(rc_vehicle_equilibrium(v, w, p, u0), 0);
    assert_rel(u0[0], -30 * 5.0 / 2e4, 1e-12);
    /* a pitch of the body moves the point at x = -a by +a theta: with a = 0.8 */
    double u[4] = {0, 0.01, 0, 0};
    p[2] = 0.8;
    rc_error err;
    assert_int_equal(rc_system_eval_outputs(sys, 0, u, p, y, &err), 0);
    assert_rel(y[1], 0.8 * 0.01, 1e-14);
    assert_rel(y[0], 0.8 * 0.01, 1e-14);
    /* tilting s1's direction to (1, 0, 1)/sqrt 2: its deflection is n . u_P */
    p[3] = 1.0;
    assert_int_equal(rc_system_eval_outputs(sys, 0, u, p, y, &err), 0);
    assert_rel(y[0], 0.8 * 0.01 / sqrt(2.0), 1e-14);
    /* the force phase in degrees from a parameter: F = cos(2 pi t + 30 deg) at t = 0; the
     * body's z acceleration is F / m - g at u = 0 */
    double z0[4] = {0, 0, 0, 0};
    assert_int_equal(rc_vehicle_eval(v, w, 0, z0, p, f, NULL), 0);
    assert_rel(f[2], cos(30 * M_PI / 180) / 30 - 5.0, 1e-14);
    p[4] = 90;
    assert_int_equal(rc_vehicle_eval(v, w, 0, z0, p, f, NULL), 0);
    assert_rel(f[2], cos(M_PI / 2) / 30 - 5.0, 1e-14);
    rc_vehicle_work_free(w);
    rc_model_free(m);
    rc_conf_free(conf);
}

static void test_outputs_and_weights(void **state)
{
    (void)state;
    rc_conf *conf;
    rc_model *m = load_text(kQuarterIni, "quarter.ini", 0, &conf);
    rc_system *sys = rc_model_system(m);
    /* names, units, weighting: the vertical acceleration is Wk weighted */
    assert_string_equal(rc_system_output_name(sys, 0), "zs");
    assert_string_equal(rc_system_output_unit(sys, 0), "m");
    assert_string_equal(rc_system_output_unit(sys, 1), "m/s^2");
    assert_string_equal(rc_system_output_unit(sys, 2), "N");
    assert_int_equal(rc_system_output_weighted(sys, 0), 0);
    assert_int_equal(rc_system_output_weighted(sys, 1), 1);
    assert_rel(rc_system_output_weight(sys, 1, 1.0), 0.482473354411086, 1e-12);
    assert_string_equal(rc_system_state_name(sys, 0), "sprung.z");
    assert_string_equal(rc_system_state_name(sys, 3), "wheel.vz");
    assert_int_equal(rc_system_excitation_par(sys), rc_system_find_par(sys, "excitation"));
    /* accelerations are the right-hand side's velocity rows; forces tension positive */
    double p[2], u[4] = {0.013, -0.004, 0.21, -0.37}, y[3], f[4];
    rc_system_get_pars(sys, p);
    rc_error err;
    rc_syswork *sw = rc_syswork_create(sys);
    assert_int_equal(rc_system_eval_outputs(sys, 0.11, u, p, y, &err), 0);
    assert_int_equal(rc_system_eval(sys, sw, 0.11, u, p, f, NULL, 0, NULL, NULL, NULL, &err), 0);
    assert_rel(y[0], 0.013, 1e-15);
    assert_rel(y[1], f[2], 1e-15);
    double r = 0.0123 * sin(2 * M_PI * 0.5 * 0.11);
    assert_rel(y[2], 160e3 * (-0.004 - r), 1e-14);
    /* the sprung mass: -(ks (zs - zu) + cs (vs - vu)) / ms */
    assert_rel(f[2], -(16e3 * 0.017 + 1e3 * 0.58) / 250, 1e-14);
    /* the excitation parameter scales the input: 0 switches it off */
    int ie = rc_system_excitation_par(sys);
    p[ie] = 0;
    assert_int_equal(rc_system_eval_outputs(sys, 0.11, u, p, y, &err), 0);
    assert_rel(y[2], 160e3 * -0.004, 1e-14);
    rc_syswork_free(sw);
    rc_model_free(m);
    rc_conf_free(conf);
}

/* ---------------------------------------------------------------------------------------------
 * outputs evaluated alone (rc_system_eval_outputs_select; vehicle.c outputs_eval)
 * ------------------------------------------------------------------------------------------- */
static const char *const kSelectIni =
    "[model]\nname = outputs of every kind\n"
    "[parameter freq]\nvalue = 1.7\nunit = Hz\n"
    "[body sprung]\nmass = 250\ndofs = z\n[body wheel]\nmass = 35\ndofs = z\n"
    "[body seat]\nmass = 80\ndofs = z\n"
    "[element spring]\nlaw = spring\nfrom = sprung\nto = wheel\ndirection = z\nk = 16e3\n"
    "[element damper]\nlaw = damper\nfrom = sprung\nto = wheel\ndirection = z\nc = 1.1e3\n"
    "[element bump]\nlaw = stop\nside = bump\nfrom = sprung\nto = wheel\ndirection = z\n"
    "clearance = 0.02\nk = 4e5\nsmooth = 0.003\nscale = 0.8\n"
    "[element bush]\nlaw = maxwell\nfrom = seat\nto = sprung\ndirection = z\nc = 900\n"
    "k_series = 3.17e4\nscale = 1.37\n"
    "[element seat_spring]\nlaw = spring\nfrom = seat\nto = sprung\ndirection = z\nk = 7e3\n"
    "[element tyre]\nlaw = spring\nfrom = wheel\nto = road r\ndirection = z\nk = 160e3\n"
    "[element tyre_damper]\nlaw = damper\nfrom = wheel\nto = road r\ndirection = z\nc = 150\n"
    "[input r]\ntype = road\namplitude = 0.0123\nfrequency = freq\n"
    "[output zs]\nquantity = displacement\nbody = sprung\ndirection = z\n"
    "[output vw]\nquantity = velocity\nbody = wheel\ndirection = z\n"
    "[output as]\nquantity = acceleration\nbody = sprung\ndirection = z\n"
    "[output aseat]\nquantity = acceleration\nbody = seat\ndirection = z\n"
    "[output aw]\nquantity = acceleration\nbody = wheel\ndirection = z\n"
    "[output travel]\nquantity = deflection\nelement = spring\n"
    "[output bump_force]\nquantity = force\nelement = bump\n"
    "[output bush_force]\nquantity = force\nelement = bush\n"
    "[output bush_defl]\nquantity = deflection\nelement = bush\n"
    "[output tyre_force]\nquantity = force\nelement = tyre\n"
    "[output tyre_damping]\nquantity = force\nelement = tyre_damper\n";

enum { SEL_NOUT = 11 };

/* Every output alone, and in subsets, is bit for bit the whole evaluation's value, and the
 * entries not selected are left alone; the whole evaluation's accelerations are the right-hand
 * side's velocity rows bit for bit and its forces the laws' (the nonlinear model), so that a
 * group left out of an acceleration, a force from the wrong member or scale, or a deflection
 * of the wrong group fails. Nonlinear and linear model, states with the bump stop open and
 * closed. */
static void test_output_selection(void **state)
{
    (void)state;
    for (int linear = 0; linear <= 1; linear++) {
        rc_conf *conf;
        rc_model *m = load_text(kSelectIni, "select.ini", linear, &conf);
        rc_system *sys = rc_model_system(m);
        rc_vehicle *v = rc_model_vehicle(m);
        assert_int_equal(rc_system_nout(sys), SEL_NOUT);
        int n = rc_system_dim(sys), nq = rc_vehicle_nq(v);
        assert_int_equal(n, 7);
        int is = rc_vehicle_coord_index(v, 0, RC_DOF_Z),
            iw = rc_vehicle_coord_index(v, 1, RC_DOF_Z),
            ie = rc_vehicle_coord_index(v, 2, RC_DOF_Z);
        double p[2];
        rc_system_get_pars(sys, p);
        rc_error err;
        rc_syswork *sw = rc_syswork_create(sys);
        rc_vehicle_work *vw = rc_vehicle_work_create(v);
        const int subsets[3][4] = {{3, 10, -1}, {5, 6, 9, -1}, {0, 2, 7, 8}};
        for (int trial = 0; trial < 6; trial++) {
            double u[7], y[SEL_NOUT], f[7], t = 0.037 + 0.211 * trial;
            for (int i = 0; i < n; i++)
                u[i] = 0.013 * sin(1.3 * trial + 2.1 * i + 0.4) * (i < nq ? 1 : 40);
            u[is] += trial % 2 ? -0.05 : 0.0; /* the bump stop closed on odd trials */
            assert_int_equal(rc_system_eval_outputs(sys, t, u, p, y, &err), 0);
            assert_int_equal(rc_system_eval(sys, sw, t, u, p, f, NULL, 0, NULL, NULL, NULL, &err),
                             0);
            assert_true(y[2] == f[nq + is] && y[3] == f[nq + ie] && y[4] == f[nq + iw]);
            assert_true(y[0] == u[is] && y[1] == u[nq + iw]);
            double s = u[is] - u[iw], sd = u[nq + is] - u[nq + iw];
            assert_rel_floor(y[5], s, 1e-15, 1e-18);
            double r = 0.0123 * sin(2 * M_PI * 1.7 * t),
                   rd = 0.0123 * 2 * M_PI * 1.7 * cos(2 * M_PI * 1.7 * t);
            assert_rel_floor(y[9], 160e3 * (u[iw] - r), 1e-13, 1e-9);
            assert_rel_floor(y[10], 150 * (u[nq + iw] - rd), 1e-13, 1e-9);
            assert_rel_floor(y[8], u[ie] - u[is], 1e-15, 1e-18);
            assert_rel(y[7], 1.37 * 3.17e4 * u[2 * nq], 1e-15);
            if (!linear) {
                double F;
                assert_int_equal(rc_vehicle_element_force(v, vw, 2, p, s, sd, &F), 0);
                assert_rel_floor(y[6], F, 1e-15, 1e-12);
                if (trial % 2)
                    assert_true(fabs(y[6]) > 1e3);
            }
            for (int k = 0; k < SEL_NOUT; k++) {
                double y1[SEL_NOUT];
                for (int j = 0; j < SEL_NOUT; j++)
                    y1[j] = NAN;
                assert_int_equal(rc_system_eval_outputs_select(sys, t, u, p, &k, 1, y1, &err), 0);
                for (int j = 0; j < SEL_NOUT; j++)
                    assert_true(j == k ? !memcmp(&y1[j], &y[j], sizeof y[j]) : isnan(y1[j]));
            }
            for (int b = 0; b < 3; b++) {
                double y1[SEL_NOUT];
                int ns = 0;
                while (ns < 4 && subsets[b][ns] >= 0)
                    ns++;
                for (int j = 0; j < SEL_NOUT; j++)
                    y1[j] = NAN;
                assert_int_equal(
                    rc_system_eval_outputs_select(sys, t, u, p, subsets[b], ns, y1, &err), 0);
                for (int a = 0; a < ns; a++)
                    assert_true(!memcmp(&y1[subsets[b][a]], &y[subsets[b][a]], sizeof y[0]));
            }
        }
        rc_vehicle_work_free(vw);
        rc_syswork_free(sw);
        rc_model_free(m);
        rc_conf_free(conf);
    }
}

/* A selection function's failures: its status and a non-finite selected value are errors; a
 * system without one serves a selection by its whole output function; a selection needs
 * outputs. */
static int sel_outputs_all(double t, const double *u, const double *p, double *y, void *ctx)
{
    (void)t;
    (void)p;
    (void)ctx;
    y[0] = u[0];
    y[1] = 2 * u[1];
    return 0;
}

static int sel_outputs_some(double t, const double *u, const double *p, const int *sel, int nsel,
                            double *y, void *ctx)
{
    (void)p;
    (void)ctx;
    if (t < 0)
        return 3;
    for (int i = 0; i < nsel; i++)
        y[sel[i]] = sel[i] == 1 && t > 1 ? NAN : (sel[i] + 1) * u[sel[i]];
    return 0;
}

static void test_output_selection_errors(void **state)
{
    (void)state;
    rc_system *sys = rc_system_create(2, 1);
    assert_non_null(sys);
    assert_int_equal(rc_system_set_output_select(sys, sel_outputs_some), RC_ERR_ARG);
    static const char *const names[] = {"a", "b"};
    assert_int_equal(rc_system_set_outputs(sys, 2, names, sel_outputs_all), RC_OK);
    double u[2] = {0.25, -1.5}, p[1] = {0}, y[2] = {NAN, NAN};
    rc_error err;
    int one = 1;
    assert_int_equal(rc_system_eval_outputs_select(sys, 0.5, u, p, &one, 1, y, &err), 0);
    assert_true(y[0] == 0.25 && y[1] == -3.0); /* the whole function: both */
    assert_int_equal(rc_system_set_output_select(sys, sel_outputs_some), RC_OK);
    y[0] = y[1] = NAN;
    assert_int_equal(rc_system_eval_outputs_select(sys, 0.5, u, p, &one, 1, y, &err), 0);
    assert_true(isnan(y[0]) && y[1] == -3.0);
    rc_error_clear(&err);
    assert_int_equal(rc_system_eval_outputs_select(sys, 1.5, u, p, &one, 1, y, &err), RC_ERR_NAN);
    assert_non_null(strstr(err.msg, "not finite"));
    rc_error_clear(&err);
    assert_int_equal(rc_system_eval_outputs_select(sys, -1, u, p, &one, 1, y, &err), RC_ERR_USER);
    assert_non_null(strstr(err.msg, "status 3"));
    /* new outputs drop the selection function */
    assert_int_equal(rc_system_set_outputs(sys, 2, names, sel_outputs_all), RC_OK);
    y[0] = NAN;
    assert_int_equal(rc_system_eval_outputs_select(sys, 1.5, u, p, &one, 1, y, &err), 0);
    assert_true(y[0] == 0.25);
    rc_system_free(sys);
}

/* Two problems in two threads of one process: each loads the quarter car and continues it in
 * frequency (its Wk-weighted rms needs an FFT plan per run, made while the other thread plans
 * or runs), twice; every run must give the branch of a serial run. (The race on FFTW's planner
 * itself is provoked by test_la's test_fft_threads, which aborted without the lock.) */
typedef struct thread_run {
    const char *stop;
    int npts[2];
    double mon[2][32];
    int nmon, st;
} thread_run;

static void *continue_quarter(void *arg)
{
    thread_run *t = arg;
    t->st = -1;
    for (int rep = 0; rep < 2; rep++) {
        rc_error err;
        rc_error_clear(&err);
        rc_conf *conf = rc_conf_read_string(kQuarterIni, "quarter.ini", &err);
        rc_model_options opt = {.incdir = "", .linear = 0};
        rc_model *m = conf ? rc_model_load(conf, &opt, NULL, &err) : NULL;
        rc_cont *c = m ? rc_cont_create(rc_model_system(m)) : NULL;
        rc_conf_sec *run = conf ? rc_conf_find(conf, "run", NULL) : NULL;
        int st = c && run ? RC_OK : -1;
        for (int k = 0; st == RC_OK && k < run->nkv; k++)
            st = rc_cont_set(c, run->kv[k].key, run->kv[k].value);
        if (st == RC_OK)
            st = rc_cont_set(c, "STOP", t->stop);
        recorder r = {0};
        if (st == RC_OK) {
            rc_cont_set_callback(c, rec_cb, &r);
            st = rc_cont_run(c);
        }
        if (st == RC_DONE && r.n > 0) {
            t->npts[rep] = r.n;
            t->nmon = r.p[r.n - 1].nmon;
            memcpy(t->mon[rep], r.p[r.n - 1].mon, sizeof(double) * (size_t)t->nmon);
        }
        rec_free(&r);
        rc_cont_free(c);
        rc_model_free(m);
        rc_conf_free(conf);
        if (st != RC_DONE)
            return NULL;
    }
    t->st = RC_DONE;
    return NULL;
}

static void test_two_problems_in_threads(void **state)
{
    (void)state;
    thread_run serial[2] = {{"20.5", {0}, {{0}}, 0, 0}, {"7.25", {0}, {{0}}, 0, 0}};
    thread_run par[2] = {{"20.5", {0}, {{0}}, 0, 0}, {"7.25", {0}, {{0}}, 0, 0}};
    for (int k = 0; k < 2; k++) {
        continue_quarter(&serial[k]);
        assert_int_equal(serial[k].st, RC_DONE);
    }
    pthread_t th[2];
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_create(&th[k], NULL, continue_quarter, &par[k]), 0);
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_join(th[k], NULL), 0);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(par[k].st, RC_DONE);
        for (int rep = 0; rep < 2; rep++) {
            assert_int_equal(par[k].npts[rep], serial[k].npts[0]);
            /* the same arithmetic in each thread: equal to rounding of the reductions */
            for (int j = 0; j < serial[k].nmon; j++)
                assert_rel_floor(par[k].mon[rep][j], serial[k].mon[0][j], 1e-12, 1e-12);
        }
    }
}

/* ---------------------------------------------------------------------------------------------
 * ISO 2631-1 weightings against tests/data/reference/iso2631_weightings.json
 * ------------------------------------------------------------------------------------------- */
static void test_iso2631(void **state)
{
    (void)state;
    /* "checks" of iso2631_weightings.json (transcribed): to 1e-12 relative (the same
     * formulas; only rounding differs) */
    assert_rel(rc_iso2631_gain(RC_ISO_WK, 1), 0.482473354411086, 1e-12);
    assert_rel(rc_iso2631_gain(RC_ISO_WK, 5), 1.0388256519858028, 1e-12);
    assert_rel(rc_iso2631_gain(RC_ISO_WK, 6.3), 1.054377161220786, 1e-12);
    assert_rel(rc_iso2631_gain(RC_ISO_WK, 16), 0.7686990983495536, 1e-12);
    assert_rel(rc_iso2631_gain(RC_ISO_WD, 1), 1.0110167914793426, 1e-12);
    assert_rel(rc_iso2631_gain(RC_ISO_WD, 8), 0.2531252198917607, 1e-12);
    assert_rel(rc_iso2631_gain(RC_ISO_WK, 6.171205378066621), 1.054499436386037, 1e-12);
    assert_rel(rc_iso2631_gain(RC_ISO_WD, 1.086288045019369), 1.012553503393017, 1e-12);
    /* "bands" (one-third octaves) of the same file, Wk and Wd columns */
    const double bf[] = {0.1, 0.315, 0.5, 0.8, 1};
    const double bk[] = {0.031210054613063955, 0.2629240583656821, 0.418245750721612,
                         0.47697637550700994, 0.482473354411086};
    const double bd[] = {0.062415495455238154, 0.5299663964284835, 0.8528206639656168,
                         0.9923223165811268, 1.0110167914793426};
    for (int i = 0; i < 5; i++) {
        assert_rel(rc_iso2631_gain(RC_ISO_WK, bf[i]), bk[i], 1e-12);
        assert_rel(rc_iso2631_gain(RC_ISO_WD, bf[i]), bd[i], 1e-12);
    }
    /* EN 12299's Wb ("WbEN_4Hz", "WbEN_16Hz"), and the phase: W(-f) = conj W(f) */
    assert_rel(rc_iso2631_gain(RC_ISO_WB, 4), 0.8217891389193546, 1e-12);
    assert_rel(rc_iso2631_gain(RC_ISO_WB, 16), 0.918252382270899, 1e-12);
    double re, im, re2, im2;
    rc_iso2631_response(RC_ISO_WK, 3.7, &re, &im);
    rc_iso2631_response(RC_ISO_WK, -3.7, &re2, &im2);
    assert_rel(hypot(re, im), rc_iso2631_gain(RC_ISO_WK, 3.7), 1e-15);
    assert_true(re2 == re && im2 == -im && im != 0);
    assert_rel(rc_iso2631_wk(5, NULL), rc_iso2631_gain(RC_ISO_WK, 5), 1e-15);
    assert_rel(rc_iso2631_wd(5, NULL), rc_iso2631_gain(RC_ISO_WD, 5), 1e-15);
    /* the gain (|W|^2 in real arithmetic) is the complex response's modulus to rounding, from
     * far below the 0.4 Hz high-pass to far above the 100 Hz low-pass, and 0 at f = 0 */
    const rc_iso_weighting ws[] = {RC_ISO_WK, RC_ISO_WD, RC_ISO_WB};
    for (int k = 0; k < 3; k++) {
        for (double f = 1.3e-3; f < 3e4; f *= 1.0717) {
            rc_iso2631_response(ws[k], f, &re, &im);
            assert_rel(rc_iso2631_gain(ws[k], f), hypot(re, im), 4e-15);
            assert_rel(rc_iso2631_gain(ws[k], -f), hypot(re, im), 4e-15);
        }
        assert_true(rc_iso2631_gain(ws[k], 0.0) == 0.0);
    }
}

/* The whole band table of iso2631_weightings.json read from the file (the "bands" object:
 * "f": {"Wk": ..., "Wd": ..., "Wb_EN12299": ...}). */
static void test_iso2631_bands_file(void **state)
{
    (void)state;
    char path[4096];
    FILE *fp = fopen(ref_path("iso2631_weightings.json", path, sizeof path), "r");
    if (!fp)
        fail_msg("%s: cannot open the reference file", path);
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    buf[n] = '\0';
    char *bands = strstr(buf, "\"bands\""), *end = strstr(buf, "\"checks\"");
    assert_non_null(bands);
    int count = 0;
    for (char *q = bands; q && (!end || q < end);) {
        q = strchr(q + 1, '"');
        if (!q || (end && q > end))
            break;
        double f;
        char *e;
        f = strtod(q + 1, &e);
        if (e == q + 1 || *e != '"')
            continue;
        char *wk = strstr(e, "\"Wk\""), *wd = strstr(e, "\"Wd\"");
        assert_non_null(wk);
        assert_non_null(wd);
        double vk = strtod(strchr(wk, ':') + 1, NULL), vd = strtod(strchr(wd, ':') + 1, NULL);
        assert_rel(rc_iso2631_gain(RC_ISO_WK, f), vk, 1e-12);
        assert_rel(rc_iso2631_gain(RC_ISO_WD, f), vd, 1e-12);
        char *wb = strstr(e, "\"Wb_EN12299\"");
        assert_non_null(wb);
        assert_rel(rc_iso2631_gain(RC_ISO_WB, f), strtod(strchr(wb, ':') + 1, NULL), 1e-12);
        count++;
        q = wb + 12;
    }
    assert_true(count >= 20);
}

/* ---------------------------------------------------------------------------------------------
 * Comfort measures of the monitors on prescribed periodic signals (the outputs depend on t
 * only), against closed forms
 * ------------------------------------------------------------------------------------------- */
typedef struct sig_ctx {
    double f;
} sig_ctx;

/* y0 = 1.7 sin(2 pi f t), y1 = 0.9 cos(2 pi 3f t), y2 = sin(2 pi f t) + 0.8 sin(2 pi 3f t) */
static int sig_outputs(double t, const double *u, const double *p, double *y, void *ctx)
{
    (void)u;
    (void)p;
    double w = 2 * M_PI * ((const sig_ctx *)ctx)->f;
    y[0] = 1.7 * sin(w * t);
    y[1] = 0.9 * cos(3 * w * t);
    y[2] = sin(w * t) + 0.8 * sin(3 * w * t);
    return 0;
}

static int sig_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                   void *ctx)
{
    (void)t, (void)u, (void)p, (void)J, (void)Jp, (void)ctx;
    f[0] = 0;
    return 0;
}

/* |W(f)| alone, to show what ignoring the phase would give */
static void wk_magnitude(double f, double *re, double *im, void *ctx)
{
    (void)ctx;
    *re = rc_iso2631_gain(RC_ISO_WK, f);
    *im = 0;
}

/* the Wk-filtered y2 at t: |W| sin(wt + arg W) per harmonic (magnitude only when `mag`) */
static double y2_filtered(double f, double t, int mag)
{
    double r1, i1, r3, i3;
    rc_iso2631_response(RC_ISO_WK, f, &r1, &i1);
    rc_iso2631_response(RC_ISO_WK, 3 * f, &r3, &i3);
    double p1 = mag ? 0 : atan2(i1, r1), p3 = mag ? 0 : atan2(i3, r3);
    return hypot(r1, i1) * sin(2 * M_PI * f * t + p1) +
           0.8 * hypot(r3, i3) * sin(6 * M_PI * f * t + p3);
}

/* The monitors m of a forced "orbit" of period T on NTST 20, NCOL 4 whose outputs depend on t
 * alone into v; returns the solution (the caller frees it). */
static rc_sol *signal_monitors(rc_monitor *m, double T, double *v)
{
    rc_sol *sol = rc_sol_create(RC_PROBLEM_FORCED, 1, 1, 20, 4);
    assert_non_null(sol);
    sol->period = T;
    double l2;
    assert_int_equal(rc_monitor_eval_sol(m, sol, v, &l2), 0);
    return sol;
}

static void test_comfort_measures(void **state)
{
    (void)state;
    sig_ctx sc = {2.3};
    const double f = sc.f, T = 1 / f, texp = 28800;
    rc_system *sys = rc_system_create(1, 1);
    const char *const names[] = {"a", "b", "c"};
    assert_int_equal(rc_system_set_rhs(sys, sig_rhs, 0), RC_OK);
    assert_int_equal(rc_system_set_outputs(sys, 3, names, sig_outputs), RC_OK);
    rc_system_set_context(sys, &sc, NULL);
    rc_system_set_output_weight(sys, 0, rc_iso2631_wk, NULL);
    rc_response_fn wk = rc_iso2631_wk_response, wb = rc_iso2631_wb_response,
                   wd = rc_iso2631_wd_response, sv = rc_sperling_vertical, wm = wk_magnitude;
    int o0 = 0, o2 = 2, o01[2] = {0, 1};
    rc_response_fn w01[2] = {wd, wb};
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_CREST, "crest(a)", "", 0, 1, &o0, &wk,
                                           NULL), RC_OK);
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_VDV, "vdv(a)", "m/s^1.75", texp, 1,
                                           &o0, &wk, NULL), RC_OK);
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_RMS, "cc(a)", "m/s^2", 0, 1, &o0, &wb,
                                           NULL), RC_OK);
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_SPERLING, "wz(a)", "", 100, 1, &o0,
                                           &sv, NULL), RC_OK);
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_RSS, "nmv(ab)", "", 6, 2, o01, w01,
                                           NULL), RC_OK);
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_CREST, "crest(c)", "", 0, 1, &o2, &wk,
                                           NULL), RC_OK);
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_CREST, "crestmag(c)", "", 0, 1, &o2,
                                           &wm, NULL), RC_OK);
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_VDV, "vdv(c)", "", texp, 1, &o2, &wk,
                                           NULL), RC_OK);
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_SPERLING, "wz(c)", "", 100, 1, &o2,
                                           &sv, NULL), RC_OK);
    /* bad measures are refused */
    int o9 = 9;
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_VDV, "v", "", 0, 1, &o0, &wk, NULL),
                     RC_ERR_ARG);
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_RMS, "v", "", 0, 1, &o9, &wk, NULL),
                     RC_ERR_ARG);
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_RMS, "v", "", 0, 2, o01, w01, NULL),
                     RC_ERR_ARG);
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_RMS, "a b", "", 0, 1, &o0, &wk, NULL),
                     RC_ERR_ARG);
    assert_int_equal(rc_system_measure_count(sys), 9);

    rc_monitor *m = rc_monitor_create(sys);
    assert_non_null(m);
    /* 3 x (max, min, rms) + wrms(a), then the measures in order */
    assert_int_equal(rc_monitor_count(m), 19);
    assert_string_equal(rc_monitor_name(m, 10), "crest(a)");
    assert_string_equal(rc_monitor_unit(m, 11), "m/s^1.75");
    assert_string_equal(rc_monitor_unit(m, 0), "");
    double v[19], l2;
    rc_sol *sol = signal_monitors(m, T, v);
    double gk = rc_iso2631_gain(RC_ISO_WK, f), gb = rc_iso2631_gain(RC_ISO_WB, f);
    double gd = rc_iso2631_gain(RC_ISO_WD, f), gb3 = rc_iso2631_gain(RC_ISO_WB, 3 * f);
    /* a sine: crest factor sqrt 2 after any weighting (the peak is refined to 1e-10 in tau:
     * 1e-9 relative); VDV = a_w,peak (3 T_exp / 8)^(1/4) exactly (the mean of a^4 of a sine
     * is 3/8 of its peak^4); rms = peak / sqrt 2 */
    assert_rel(v[3], 1.7 * gk / sqrt(2.0), 1e-12);
    assert_rel(v[10], sqrt(2.0), 1e-9);
    assert_rel(v[11], 1.7 * gk * pow(3 * texp / 8, 0.25), 1e-12);
    assert_rel(v[12], 1.7 * gb / sqrt(2.0), 1e-12);
    /* Sperling of one harmonic by hand: Wz = 0.896 ((170 cm/s^2)^3 F(f) / f)^(1/10), with
     * F(2.3) = 0.588 sqrt((1.911 f^2 + (0.25 f^2)^2) / ((1 - 0.277 f^2)^2 +
     * (1.563 f - 0.0368 f^3)^2)) = 0.588 sqrt(11.85820 / 10.12111) = 0.636462 (by hand from the
     * formula, 6 digits) */
    double F = 0.588 * sqrt((1.911 * f * f + pow(0.25 * f * f, 2)) /
                            (pow(1 - 0.277 * f * f, 2) + pow(1.563 * f - 0.0368 * f * f * f, 2)));
    assert_rel(F, 0.636462, 1e-6);
    assert_rel(rc_sperling_weight(0, f), F, 1e-15);
    assert_rel(rc_sperling_weight(1, f), 1.25 * F, 1e-15);
    assert_rel(v[13], 0.896 * pow(pow(170.0, 3) * F / f, 0.1), 1e-12);
    /* N_MV = 6 sqrt(Cc_a^2 + Cc_b^2) with Wd on a and Wb on b (at 3f) */
    assert_rel(v[14], 6 * sqrt(pow(1.7 * gd, 2) / 2 + pow(0.9 * gb3, 2) / 2), 1e-12);
    /* two harmonics: the peak and the fourth power depend on the weighting's phase; against
     * the filtered signal summed on 200000 points (peak to 1e-9 after a parabola through the
     * best three samples; VDV by the rectangle rule, exact for a trigonometric polynomial) */
    int np = 200000, best = 0;
    double s2 = 0, s4 = 0, s2m = 0, pk = 0, pkm = 0;
    for (int i = 0; i < np; i++) {
        double t = T * i / np, a = y2_filtered(f, t, 0), am = y2_filtered(f, t, 1);
        s2 += a * a / np;
        s4 += a * a * a * a / np;
        s2m += am * am / np;
        if (fabs(a) > pk)
            pk = fabs(a), best = i;
        pkm = fmax(pkm, fabs(am));
    }
    double ym = fabs(y2_filtered(f, T * (best - 1) / np, 0)),
           yp = fabs(y2_filtered(f, T * (best + 1) / np, 0));
    pk += 0.125 * (yp - ym) * (yp - ym) / (2 * pk - ym - yp);
    assert_rel(v[15], pk / sqrt(s2), 1e-8);
    assert_rel(v[16], pkm / sqrt(s2m), 1e-6);
    assert_true(fabs(v[15] - v[16]) > 0.01); /* ignoring the phase would be visibly wrong */
    assert_rel(v[17], pow(texp * s4, 0.25), 1e-12);
    double gv1 = rc_sperling_weight(0, f), gv3 = rc_sperling_weight(0, 3 * f);
    assert_rel(v[18], 0.896 * pow(pow(100.0, 3) * gv1 / f + pow(80.0, 3) * gv3 / (3 * f), 0.1),
               1e-12);
    /* an equilibrium: the ISO and EN weightings remove a constant (W(0) = 0): all zero */
    rc_sol *eq = rc_sol_create(RC_PROBLEM_EQUILIBRIUM, 1, 1, 0, 0);
    assert_int_equal(rc_monitor_eval_sol(m, eq, v, &l2), 0);
    for (int k = 10; k < 19; k++)
        assert_true(v[k] == 0);
    rc_sol_free(eq);
    rc_sol_free(sol);
    rc_monitor_free(m);
    /* outputs redefined: the measures are gone with them */
    assert_int_equal(rc_system_set_outputs(sys, 3, names, sig_outputs), RC_OK);
    assert_int_equal(rc_system_measure_count(sys), 0);
    rc_system_free(sys);
}

/* y0 = |sin(2 pi f t - 0.3)|: kinks at f t = 0.0477 and 0.5477, inside mesh intervals;
 * y1 = 1.7 sin(2 pi f t), smooth */
static int kink_outputs(double t, const double *u, const double *p, double *y, void *ctx)
{
    (void)u;
    (void)p;
    double w = 2 * M_PI * ((const sig_ctx *)ctx)->f;
    y[0] = fabs(sin(w * t - 0.3));
    y[1] = 1.7 * sin(w * t);
    return 0;
}

/* The weighted rms from the DFT of the outputs at ns uniform times: the monitors interpolate
 * these samples from the outputs at the quadrature nodes where that is accurate and evaluate
 * them where it is not (a kink inside an interval). Both outputs against the DFT of ns samples
 * of the exact signal, summed here directly. */
/* A crest factor and a VDV of one output and weighting share the weighted signal within one
 * evaluation; a second orbit (another frequency) through the same monitor must give what a
 * fresh monitor gives, bit for bit (a signal kept from the first orbit would not). */
static void test_measures_shared_signal(void **state)
{
    (void)state;
    sig_ctx sc = {2.3};
    rc_system *sys = rc_system_create(1, 1);
    const char *const names[] = {"a", "b", "c"};
    assert_int_equal(rc_system_set_rhs(sys, sig_rhs, 0), RC_OK);
    assert_int_equal(rc_system_set_outputs(sys, 3, names, sig_outputs), RC_OK);
    rc_system_set_context(sys, &sc, NULL);
    rc_response_fn wk = rc_iso2631_wk_response;
    int o2 = 2;
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_VDV, "vdv(c)", "", 28800, 1, &o2,
                                           &wk, NULL), RC_OK);
    assert_int_equal(rc_system_add_measure(sys, RC_MEASURE_CREST, "crest(c)", "", 0, 1, &o2,
                                           &wk, NULL), RC_OK);
    rc_monitor *m = rc_monitor_create(sys);
    assert_non_null(m);
    int nm = rc_monitor_count(m);
    assert_int_equal(nm, 11);
    double v1[11], v2[11];
    rc_sol_free(signal_monitors(m, 1 / sc.f, v1));
    sc.f = 3.1;
    rc_sol_free(signal_monitors(m, 1 / sc.f, v1));
    rc_monitor *fresh = rc_monitor_create(sys);
    rc_sol_free(signal_monitors(fresh, 1 / sc.f, v2));
    for (int k = 0; k < nm; k++)
        assert_true(v1[k] == v2[k]);
    rc_monitor_free(fresh);
    rc_monitor_free(m);
    rc_system_free(sys);
}

static void test_wrms_interpolated_samples(void **state)
{
    (void)state;
    sig_ctx sc = {1.9};
    const double T = 1 / sc.f;
    const int ns = 256; /* the monitors' sample count for NTST 20, NCOL 4 */
    rc_system *sys = rc_system_create(1, 1);
    const char *const names[] = {"k", "s"};
    assert_int_equal(rc_system_set_rhs(sys, sig_rhs, 0), RC_OK);
    assert_int_equal(rc_system_set_outputs(sys, 2, names, kink_outputs), RC_OK);
    rc_system_set_context(sys, &sc, NULL);
    rc_system_set_output_weight(sys, 0, rc_iso2631_wk, NULL);
    rc_system_set_output_weight(sys, 1, rc_iso2631_wk, NULL);
    rc_monitor *m = rc_monitor_create(sys);
    assert_non_null(m);
    assert_int_equal(rc_monitor_count(m), 8);
    assert_string_equal(rc_monitor_name(m, 3), "wrms(k)");
    assert_string_equal(rc_monitor_name(m, 7), "wrms(s)");
    double v[8];
    rc_sol *sol = signal_monitors(m, T, v);
    for (int o = 0; o < 2; o++) {
        double y[256], acc = 0, yy[2];
        for (int r = 0; r < ns; r++) {
            kink_outputs(T * r / ns, NULL, NULL, yy, &sc);
            y[r] = yy[o];
        }
        for (int q = 0; q <= ns / 2; q++) {
            double re = 0, im = 0;
            for (int r = 0; r < ns; r++) {
                re += y[r] * cos(2 * M_PI * q * r / ns);
                im -= y[r] * sin(2 * M_PI * q * r / ns);
            }
            double w = rc_system_output_weight(sys, o, q / T);
            acc += (q == 0 || q == ns / 2 ? 1.0 : 2.0) * (re * re + im * im) * w * w;
        }
        assert_rel(v[4 * o + 3], sqrt(acc) / ns, 1e-9);
    }
    rc_sol_free(sol);
    rc_monitor_free(m);
    rc_system_free(sys);
}

/* ---------------------------------------------------------------------------------------------
 * The monitors' evaluations per point: the states at the quadrature nodes from the tabulated
 * basis, the extrema's refinement, the uniform samples only of the outputs that take them
 * ------------------------------------------------------------------------------------------- */
typedef struct count_ctx {
    double f;
    int calls; /* output evaluations */
} count_ctx;

/* A system of one (constant) state whose nout outputs fn depend on t alone (ctx: fn's) */
static rc_system *signal_system(int nout, const char *const *names, rc_output_fn fn, void *ctx)
{
    rc_system *sys = rc_system_create(1, 1);
    assert_non_null(sys);
    assert_int_equal(rc_system_set_rhs(sys, sig_rhs, 0), RC_OK);
    assert_int_equal(rc_system_set_outputs(sys, nout, names, fn), RC_OK);
    rc_system_set_context(sys, ctx, NULL);
    return sys;
}

/* y0 = 1.7 sin(w t) + 0.5 sin(3 w t + 0.4) (smooth; its extrema lie between the samples),
 * counted */
static int smooth_output(double t, const double *u, const double *p, double *y, void *ctx)
{
    (void)u;
    (void)p;
    count_ctx *c = ctx;
    double w = 2 * M_PI * c->f;
    y[0] = 1.7 * sin(w * t) + 0.5 * sin(3 * w * t + 0.4);
    c->calls++;
    return 0;
}

/* The extremum of y0 nearest t0 (Newton on the derivative, to rounding) */
static double smooth_extremum(double f, double t0)
{
    double w = 2 * M_PI * f, t = t0;
    for (int it = 0; it < 50; it++) {
        double d1 = 1.7 * w * cos(w * t) + 1.5 * w * cos(3 * w * t + 0.4);
        double d2 = -1.7 * w * w * sin(w * t) - 4.5 * w * w * sin(3 * w * t + 0.4);
        t -= d1 / d2;
    }
    return 1.7 * sin(w * t) + 0.5 * sin(3 * w * t + 0.4);
}

/* max and min of a smooth output between the samples: to 1e-13 of its range, with at most 6
 * output evaluations per extremum beyond the 120 samples (NTST 20, NCOL 4: the mesh point and
 * 5 Gauss nodes per interval). Brent's method from one point to 1e-9 in tau took 13 on
 * average on the quarter car's branch and 11 here. */
static void test_extrema_refinement(void **state)
{
    (void)state;
    count_ctx cc = {1.3, 0};
    const double T = 1 / cc.f;
    const char *const names[] = {"y"};
    rc_system *sys = signal_system(1, names, smooth_output, &cc);
    rc_monitor *m = rc_monitor_create(sys);
    assert_non_null(m);
    double v[3], hi = -INFINITY, lo = INFINITY, thi = 0, tlo = 0;
    rc_sol *sol = signal_monitors(m, T, v);
    int refine_calls = cc.calls - 20 * 6;
    for (int i = 0; i < 20000; i++) {
        double t = T * i / 20000, y = 1.7 * sin(2 * M_PI * cc.f * t) +
                                       0.5 * sin(6 * M_PI * cc.f * t + 0.4);
        if (y > hi)
            hi = y, thi = t;
        if (y < lo)
            lo = y, tlo = t;
    }
    double emax = smooth_extremum(cc.f, thi), emin = smooth_extremum(cc.f, tlo);
    print_message("extrema: %d evaluations for 2, errors %.2g and %.2g of the range\n",
                  refine_calls, fabs(v[0] - emax) / (emax - emin),
                  fabs(v[1] - emin) / (emax - emin));
    assert_true(fabs(v[0] - emax) <= 1e-13 * (emax - emin));
    assert_true(fabs(v[1] - emin) <= 1e-13 * (emax - emin));
    assert_true(refine_calls > 0 && refine_calls <= 2 * 6);
    rc_sol_free(sol);
    rc_monitor_free(m);
    rc_system_free(sys);
}

/* Two signals of t, y0 as smooth_output's, y1 = 0.9 cos(2 w t + 0.3) - 0.2 sin(5 w t) */
typedef struct sel_ctx {
    double f;
    int whole, single, several; /* calls of the whole output function and of selections */
} sel_ctx;

static void two_signals(double t, double f, double *y)
{
    double w = 2 * M_PI * f;
    y[0] = 1.7 * sin(w * t) + 0.5 * sin(3 * w * t + 0.4);
    y[1] = 0.9 * cos(2 * w * t + 0.3) - 0.2 * sin(5 * w * t);
}

static int two_whole(double t, const double *u, const double *p, double *y, void *ctx)
{
    (void)u;
    (void)p;
    sel_ctx *c = ctx;
    c->whole++;
    two_signals(t, c->f, y);
    return 0;
}

/* only the selected entries are written: a monitor that reads another one reads a stale value */
static int two_select(double t, const double *u, const double *p, const int *sel, int nsel,
                      double *y, void *ctx)
{
    (void)u;
    (void)p;
    sel_ctx *c = ctx;
    double all[2];
    two_signals(t, c->f, all);
    for (int i = 0; i < nsel; i++)
        y[sel[i]] = all[sel[i]];
    if (nsel == 1)
        c->single++;
    else
        c->several++;
    return 0;
}

static double two_weight(double f, void *ctx)
{
    (void)ctx;
    return 1 / (1 + 0.3 * f);
}

/* The monitors with a selection function: the extrema's refinement evaluates the output it
 * refines alone and the uniform samples (here all 256 and the end: the fifth harmonic is not
 * interpolated to 1e-8 on 20 intervals) the weighted one alone, the samples at the nodes take
 * the whole function, and every column is bit for bit the one of the same system without the
 * selection function (which evaluates every output everywhere). Fails when the refinement or
 * the uniform samples select another output than the one they read. */
static void test_monitor_selected_outputs(void **state)
{
    (void)state;
    const char *const names[] = {"y0", "y1"};
    sel_ctx ca = {1.3, 0, 0, 0}, cb = {1.3, 0, 0, 0};
    rc_system *sa = signal_system(2, names, two_whole, &ca);
    rc_system *sb = signal_system(2, names, two_whole, &cb);
    assert_int_equal(rc_system_set_output_select(sb, two_select), RC_OK);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(rc_system_set_output_weight(k ? sb : sa, 1, two_weight, NULL), RC_OK);
    }
    rc_monitor *ma = rc_monitor_create(sa), *mb = rc_monitor_create(sb);
    assert_non_null(ma);
    assert_non_null(mb);
    assert_int_equal(rc_monitor_count(ma), 7);
    double va[7], vb[7];
    rc_sol *sol_a = signal_monitors(ma, 1 / ca.f, va);
    rc_sol *sol_b = signal_monitors(mb, 1 / cb.f, vb);
    print_message("selection: %d whole evaluations, %d of one output, %d of several; without "
                  "it %d whole\n",
                  cb.whole, cb.single, cb.several, ca.whole);
    for (int k = 0; k < 7; k++)
        assert_true(!memcmp(&va[k], &vb[k], sizeof va[k]));
    assert_int_equal(cb.whole, 20 * 6);
    assert_true(cb.single > 4); /* the refinements, the uniform samples, the end */
    assert_int_equal(ca.whole, cb.whole + cb.single + cb.several);
    rc_sol_free(sol_a);
    rc_sol_free(sol_b);
    rc_monitor_free(ma);
    rc_monitor_free(mb);
    rc_system_free(sa);
    rc_system_free(sb);
}

/* The states at the Gauss nodes from the tabulated basis: two states without an output
 * function (the states are the outputs), polynomials of degree 3 and NCOL in tau on a
 * non-uniform mesh, NCOL 3 ... 7: rms and L2 are the Gauss rule of the squares, exact for
 * these polynomials, against their integrals in closed form (1e-14); max and min of the cubic
 * against its critical points (1e-13). A wrong basis weight or node gives neither. */
/* f = 0 for the *(int *)ctx states */
static int zero_rhs(double t, const double *u, const double *p, double *f, double *J, double *Jp,
                    void *ctx)
{
    (void)t, (void)u, (void)p, (void)J, (void)Jp;
    for (int i = 0; i < *(const int *)ctx; i++)
        f[i] = 0;
    return 0;
}

/* The states at the quadrature nodes for every state count of the monitors' fixed-size kernels
 * (NCOL 4, n = 1 .. 8) and beyond them (n 9, 10; NCOL 3 and 5): the rms of each state (the
 * default outputs) that of u_c = (1 + c) t^(c % 5) - 0.3 c, which the solution's polynomials
 * of degree NCOL >= 4 reproduce (NCOL 3: c % 5 <= 3 only), and the L2 norm their root-sum. */
static void test_monitor_node_kernels(void **state)
{
    (void)state;
    for (int n = 1; n <= 10; n++)
        for (int ncol = 3; ncol <= 5; ncol++) {
            rc_system *sys = rc_system_create(n, 1);
            assert_int_equal(rc_system_set_rhs(sys, zero_rhs, 0), RC_OK);
            assert_int_equal(rc_system_set_context(sys, &n, NULL), RC_OK);
            rc_monitor *m = rc_monitor_create(sys);
            assert_non_null(m);
            assert_int_equal(rc_monitor_count(m), 3 * n);
            int N = 7;
            rc_sol *s = rc_sol_create(RC_PROBLEM_FORCED, n, 1, N, ncol);
            assert_non_null(s);
            s->period = 2.1;
            for (int j = 1; j < N; j++)
                s->mesh[j] = (j + 0.3 * sin(3.0 * j)) / N;
            int deg = ncol < 4 ? 4 : 5;
            for (int r = 0; r < rc_sol_rows(s); r++)
                for (int c = 0; c < n; c++)
                    s->u[(size_t)r * n + c] = (1 + c) * pow(rc_sol_tau(s, r), c % deg) - 0.3 * c;
            double v[30], l2, sum = 0;
            assert_int_equal(rc_monitor_eval_sol(m, s, v, &l2), 0);
            for (int c = 0; c < n; c++) {
                double a = 1 + c, b = -0.3 * c, q = c % deg;
                double i2 = a * a / (2 * q + 1) + 2 * a * b / (q + 1) + b * b;
                assert_rel(v[3 * c + 2], sqrt(i2), 1e-13);
                sum += i2;
            }
            assert_rel(l2, sqrt(sum), 1e-13);
            rc_sol_free(s);
            rc_monitor_free(m);
            rc_system_free(sys);
        }
}

static void test_monitor_states_at_nodes(void **state)
{
    (void)state;
    rc_system *sys = rc_system_create(2, 1);
    assert_int_equal(rc_system_set_rhs(sys, sig_rhs, 0), RC_OK);
    rc_monitor *m = rc_monitor_create(sys);
    assert_non_null(m);
    assert_int_equal(rc_monitor_count(m), 6);
    for (int ncol = 3; ncol <= 7; ncol++) {
        int N = 11;
        rc_sol *s = rc_sol_create(RC_PROBLEM_FORCED, 2, 1, N, ncol);
        assert_non_null(s);
        s->period = 1.3;
        for (int j = 1; j < N; j++)
            s->mesh[j] = (j + 0.35 * sin(2.0 * j)) / N;
        for (int r = 0; r < rc_sol_rows(s); r++) {
            double t = rc_sol_tau(s, r);
            s->u[2 * r] = t * (1 - t) * (t - 0.35) + 0.2;
            s->u[2 * r + 1] = pow(t, ncol) - 0.6 * t;
        }
        double v[6], l2;
        assert_int_equal(rc_monitor_eval_sol(m, s, v, &l2), 0);
        /* int_0^1 u0^2 for u0 = -t^3 + 1.35 t^2 - 0.35 t + 0.2, and of u1 = t^k - 0.6 t */
        const double c[4] = {0.2, -0.35, 1.35, -1};
        double i0 = 0, k = ncol;
        for (int a = 0; a < 4; a++)
            for (int b = 0; b < 4; b++)
                i0 += c[a] * c[b] / (a + b + 1);
        double i1 = 1 / (2 * k + 1) - 1.2 / (k + 2) + 0.36 / 3;
        assert_rel(v[2], sqrt(i0), 1e-14);
        assert_rel(v[5], sqrt(i1), 1e-14);
        assert_rel(l2, sqrt(i0 + i1), 1e-14);
        /* critical points of the cubic: t = (2.7 -+ sqrt(3.09)) / 6 */
        double tmax = (2.7 + sqrt(3.09)) / 6, tmin = (2.7 - sqrt(3.09)) / 6;
        assert_rel(v[0], tmax * (1 - tmax) * (tmax - 0.35) + 0.2, 1e-13);
        assert_rel(v[1], tmin * (1 - tmin) * (tmin - 0.35) + 0.2, 1e-13);
        rc_sol_free(s);
    }
    rc_monitor_free(m);
    rc_system_free(sys);
}

/* y0 = |sin(2 pi f t - 0.3)| (kinks inside intervals), not weighted and in no measure;
 * y1 = 1.7 sin(2 pi f t), weighted; counted */
static int kink_smooth_outputs(double t, const double *u, const double *p, double *y, void *ctx)
{
    (void)u;
    (void)p;
    count_ctx *c = ctx;
    double w = 2 * M_PI * c->f;
    y[0] = fabs(sin(w * t - 0.3));
    y[1] = 1.7 * sin(w * t);
    c->calls++;
    return 0;
}

/* Only the outputs a column samples uniformly decide where the samples are evaluated: with
 * the kinky output unweighted, the smooth weighted one's 512 samples (NTST 64) are all
 * interpolated, so the evaluations are the samples at the nodes, the refinements and the
 * interval end; before, the kinks sent their intervals' samples to evaluation (21 more).
 * wrms(y1) against its closed form 1.7 |W(f)| / sqrt 2 (1e-9). */
static void test_uniform_samples_of_weighted_outputs(void **state)
{
    (void)state;
    count_ctx cc = {1.9, 0};
    const double T = 1 / cc.f;
    const char *const names[] = {"k", "s"};
    rc_system *sys = signal_system(2, names, kink_smooth_outputs, &cc);
    rc_system_set_output_weight(sys, 1, rc_iso2631_wk, NULL);
    rc_monitor *m = rc_monitor_create(sys);
    assert_non_null(m);
    assert_int_equal(rc_monitor_count(m), 7);
    assert_string_equal(rc_monitor_name(m, 6), "wrms(s)");
    /* NCOL 4 (the unrolled interpolants) and 3, 5 (the general ones) */
    for (int ncol = 3; ncol <= 5; ncol++) {
        rc_sol *sol = rc_sol_create(RC_PROBLEM_FORCED, 1, 1, 64, ncol);
        assert_non_null(sol);
        sol->period = T;
        double v[7], l2;
        cc.calls = 0;
        assert_int_equal(rc_monitor_eval_sol(m, sol, v, &l2), 0);
        /* the samples at the nodes are 64 x (NCOL + 2), the interval end 1 */
        int total = cc.calls, beyond = total - 64 * (ncol + 2) - 1;
        print_message("uniform samples, NCOL %d: %d output evaluations for NTST 64 (%d beyond the "
                      "samples at the nodes and the end)\n",
                      ncol, total, beyond);
        assert_rel(v[6], 1.7 * rc_iso2631_gain(RC_ISO_WK, cc.f) / sqrt(2.0), 1e-9);
        /* the refinements alone: 4 extrema, the kink's minimum (0) by golden sections (measured
         * 26 in all at NCOL 4; 96 when the kinky output's intervals were evaluated) */
        assert_true(beyond <= 40);
        assert_true(fabs(v[1]) <= 2e-8);
        rc_sol_free(sol);
    }
    rc_monitor_free(m);
    rc_system_free(sys);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_law_derivatives),
        cmocka_unit_test(test_law_formulas),
        cmocka_unit_test(test_tanh_accuracy),
        cmocka_unit_test(test_rounded_corner_c2),
        cmocka_unit_test(test_stop_converges),
        cmocka_unit_test(test_model_jacobians),
        cmocka_unit_test(test_err_estimate_quarter_car),
        cmocka_unit_test(test_every_law_direct),
        cmocka_unit_test(test_extrema_refinement),
        cmocka_unit_test(test_monitor_states_at_nodes),
        cmocka_unit_test(test_monitor_node_kernels),
        cmocka_unit_test(test_uniform_samples_of_weighted_outputs),
        cmocka_unit_test(test_input_par_derivative),
        cmocka_unit_test(test_duffing_model),
        cmocka_unit_test(test_quarter_car_linear),
        cmocka_unit_test(test_maxwell_limits),
        cmocka_unit_test(test_road_delays),
        cmocka_unit_test(test_road_shared_phases),
        cmocka_unit_test(test_sincos),
        cmocka_unit_test(test_road_trig_order),
        cmocka_unit_test(test_dpar_rates_follow),
        cmocka_unit_test(test_road_profiles),
        cmocka_unit_test(test_frequency_vs_speed),
        cmocka_unit_test(test_bus_half_delay),
        cmocka_unit_test(test_gravity_equilibrium),
        cmocka_unit_test(test_parameters_everywhere),
        cmocka_unit_test(test_outputs_and_weights),
        cmocka_unit_test(test_two_problems_in_threads),
        cmocka_unit_test(test_iso2631),
        cmocka_unit_test(test_iso2631_bands_file),
        cmocka_unit_test(test_comfort_measures),
        cmocka_unit_test(test_measures_shared_signal),
        cmocka_unit_test(test_wrms_interpolated_samples),
        cmocka_unit_test(test_vehicle_comfort_columns),
        cmocka_unit_test(test_output_selection),
        cmocka_unit_test(test_output_selection_errors),
        cmocka_unit_test(test_monitor_selected_outputs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
