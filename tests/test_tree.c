/* Automatic branch switching (rc_cont_tree, run keys branches = all, branch_depth) on equilibrium
 * problems whose branches are known in closed form: a pitchfork cascade (nine branches through
 * three branch points, two generations) and a transcritical crossing (the new branch in both
 * directions); the depth limit; a tree without branches = all. */
#include "test_util.h"

#include "systems.h"

/* The points of every branch of a tree: branch number, type, parameter and the two states. */
typedef struct tree_pt {
    int br, type;
    double p, u[2];
} tree_pt;

typedef struct tree_rec {
    tree_pt *pt;
    int n, cap;
} tree_rec;

static int tree_rec_cb(const rc_point *p, void *ctx)
{
    tree_rec *r = ctx;
    if (r->n == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 256;
        r->pt = realloc(r->pt, sizeof *r->pt * (size_t)r->cap);
        assert_non_null(r->pt);
    }
    tree_pt *q = &r->pt[r->n++];
    q->br = p->br;
    q->type = p->type;
    q->p = p->par[0];
    q->u[0] = p->sol->u[0];
    q->u[1] = p->sol->n > 1 ? p->sol->u[1] : 0;
    return 0;
}

/* Runs the tree rooted at a continuation of s with the keys kv; returns the number of
 * branches, every one of which must end normally (RC_DONE). */
static int run_tree(const rc_system *s, const char *const *kv, tree_rec *r, int *npoints)
{
    rc_cont *c = rc_cont_create(s);
    set_keys(c, kv);
    rc_cont_set_callback(c, tree_rec_cb, r);
    rc_cont_tree *t = rc_cont_tree_create(c);
    assert_non_null(t);
    int nbr = 0;
    for (rc_cont *b = c; b; b = rc_cont_tree_next(t)) {
        int st = rc_cont_start(b);
        while (st == RC_OK)
            st = rc_cont_step(b);
        if (st != RC_DONE)
            print_error("branch %d: %s\n", nbr + 1, rc_errmsg(b));
        assert_int_equal(st, RC_DONE);
        nbr++;
    }
    assert_int_equal(rc_cont_tree_status(t), RC_OK);
    if (npoints)
        *npoints = rc_cont_tree_switching_points(t);
    rc_cont_tree_free(t);
    rc_cont_free(c);
    return nbr;
}

/* Which closed-form value v is: 0 for 0, 1 for +sqrt(a), 2 for -sqrt(a) (a < 0: only 0);
 * -1 when none within 1e-8. */
static int root_class(double v, double a)
{
    if (fabs(v) < 1e-8)
        return 0;
    if (a > 0 && fabs(v - sqrt(a)) < 1e-8)
        return 1;
    if (a > 0 && fabs(v + sqrt(a)) < 1e-8)
        return 2;
    return -1;
}

/* u1 (p - u1^2) = 0, u2 (p - 1 - u2^2) = 0 from the origin at p = -0.5 to p = 2, every branch
 * followed (depth 2): the origin (BPs at p = 0 and 1), u1 = +-sqrt(p) from p = 0 (each with a
 * BP at p = 1), u2 = +-sqrt(p - 1) from p = 1, and from the BPs of u1 = +-sqrt(p) the four
 * branches u1 = +-sqrt(p), u2 = +-sqrt(p - 1): nine branches, numbered 1 to 9, one for each
 * of the nine combinations, every point on its closed form to 1e-8, every branch from its
 * switching point to the STOP at p = 2. With depth 1 the last four are not followed. */
static void test_tree_pitchfork_cascade(void **state)
{
    (void)state;
    rc_system *s = sys_cascade(-0.5);
    const char *const kv[] = {"parameter=p",  "STOP=-0.5,2",    "DSMAX=0.05", "EPSS=1e-9",
                              "branches=all", "branch_depth=2", NULL};
    tree_rec r = {0};
    assert_int_equal(run_tree(s, kv, &r, NULL), 9);
    int seen[9] = {0}, nbp[10] = {0};
    double first[10], last[10];
    int cls[10];
    for (int b = 1; b <= 9; b++)
        cls[b] = -1;
    for (int i = 0; i < r.n; i++) {
        const tree_pt *q = &r.pt[i];
        assert_true(q->br >= 1 && q->br <= 9);
        int c1 = root_class(q->u[0], q->p), c2 = root_class(q->u[1], q->p - 1);
        assert_true(c1 >= 0 && c2 >= 0);
        if (i == 0 || r.pt[i - 1].br != q->br)
            first[q->br] = q->p;
        last[q->br] = q->p;
        if (q->type == RC_PT_BP)
            nbp[q->br]++;
        /* past its first point (the switching point) a branch keeps its combination */
        if (i > 0 && r.pt[i - 1].br == q->br) {
            int k = 3 * c1 + c2;
            if (cls[q->br] < 0 && fabs(q->p - first[q->br]) > 0.02) {
                cls[q->br] = k;
                seen[k]++;
            } else if (cls[q->br] >= 0 && fabs(q->p - first[q->br]) > 0.02) {
                assert_int_equal(cls[q->br], k);
            }
        }
    }
    for (int k = 0; k < 9; k++)
        assert_int_equal(seen[k], 1);
    /* the origin first, then u1 = +-sqrt(p) from p = 0, u2 = +-sqrt(p - 1) from p = 1, then
     * the four mixed ones from p = 1 */
    assert_int_equal(cls[1], 0);
    assert_true(cls[2] / 3 > 0 && cls[2] % 3 == 0 && cls[3] / 3 > 0 && cls[3] % 3 == 0);
    assert_true(cls[4] / 3 == 0 && cls[4] % 3 > 0 && cls[5] / 3 == 0 && cls[5] % 3 > 0);
    for (int b = 6; b <= 9; b++)
        assert_true(cls[b] / 3 > 0 && cls[b] % 3 > 0);
    static const double start[10] = {0, -0.5, 0, 0, 1, 1, 1, 1, 1, 1};
    static const int bps[10] = {0, 2, 1, 1, 0, 0, 0, 0, 0, 0};
    for (int b = 1; b <= 9; b++) {
        assert_true(fabs(first[b] - start[b]) < 1e-8);
        assert_rel(last[b], 2.0, 1e-12);
        assert_int_equal(nbp[b], bps[b]);
    }
    free(r.pt);
    /* depth 1: the origin and the four branches of its BPs */
    const char *const kv1[] = {"parameter=p",  "STOP=-0.5,2",    "DSMAX=0.05", "EPSS=1e-9",
                               "branches=all", "branch_depth=1", NULL};
    tree_rec r1 = {0};
    assert_int_equal(run_tree(s, kv1, &r1, NULL), 5);
    free(r1.pt);
    rc_system_free(s);
}

/* u' = p u - u^2 from u = 0 at p = -1: the BP at p = 0 gives u = p in both directions, to the
 * STOP at p = 1 (DS > 0) and p = -1 (DS < 0); three branches. Without branches = all the tree
 * hands out nothing. */
static void test_tree_both_directions(void **state)
{
    (void)state;
    rc_system *s = sys_transcritical(-1.0);
    const char *const kv[] = {"parameter=p", "STOP=-1,1",    "DSMAX=0.1",
                              "EPSS=1e-10",  "branches=all", NULL};
    tree_rec r = {0};
    assert_int_equal(run_tree(s, kv, &r, NULL), 3);
    double last[4] = {0, 0, 0, 0};
    for (int i = 0; i < r.n; i++) {
        const tree_pt *q = &r.pt[i];
        double want = q->br == 1 ? 0 : q->p; /* the root u = 0, the others u = p */
        assert_true(fabs(q->u[0] - want) < 1e-10);
        last[q->br] = q->p;
    }
    assert_rel(last[1], 1.0, 1e-12);
    assert_rel(last[2], 1.0, 1e-12);
    assert_rel(last[3], -1.0, 1e-12);
    free(r.pt);
    const char *const kv0[] = {"parameter=p", "STOP=-1,1", "DSMAX=0.1", "EPSS=1e-10", NULL};
    tree_rec r0 = {0};
    assert_int_equal(run_tree(s, kv0, &r0, NULL), 1);
    free(r0.pt);
    rc_system_free(s);
}

/* u' = u (p - u) (p + u - 2): the lines u = 0, u = p and u = 2 - p cross pairwise at three
 * transcritical BPs, (0, 0), (2, 0) and (1, 1). */
static int triangle_rhs(double t, const double *u, const double *p, double *f, double *J,
                        double *Jp, void *ctx)
{
    (void)t;
    (void)Jp;
    (void)ctx;
    double x = u[0], q = p[0];
    f[0] = x * (q - x) * (q + x - 2);
    if (J)
        J[0] = q * q - 2 * q - 3 * x * x + 4 * x;
    return 0;
}

/* From u = 0 at p = -1 to the STOPs p = -1 and 3 (depth 2): the BPs (0, 0) and (2, 0) of the
 * root give u = p and u = 2 - p, both ways; both of these meet (1, 1), which is followed once
 * (from the branch that found it first): 1 + 2 + 2 + 2 = 7 branches, every point on its line.
 * Without the check that recognises (1, 1) the second time, there would be 9. */
static void test_tree_point_met_twice(void **state)
{
    (void)state;
    rc_system *s = rc_system_create(1, 1);
    rc_system_set_rhs(s, triangle_rhs, RC_DERIV_DFDU);
    rc_system_set_par(s, 0, "p", -1.0);
    const char *const kv[] = {"parameter=p",  "STOP=-1,3",      "DSMAX=0.05", "EPSS=1e-10",
                              "branches=all", "branch_depth=2", NULL};
    tree_rec r = {0};
    int npoints = 0;
    assert_int_equal(run_tree(s, kv, &r, &npoints), 7);
    assert_int_equal(npoints, 3); /* (0, 0), (2, 0), (1, 1) */
    int bp11 = 0;
    for (int i = 0; i < r.n; i++) {
        const tree_pt *q = &r.pt[i];
        double x = q->u[0];
        assert_true(fabs(x) < 1e-9 || fabs(x - q->p) < 1e-9 || fabs(x - 2 + q->p) < 1e-9);
        if (q->type == RC_PT_BP && fabs(q->p - 1) < 1e-6 && fabs(x - 1) < 1e-6)
            bp11++;
        assert_true(q->p > -1 - 1e-12 && q->p < 3 + 1e-12);
    }
    /* met on u = p going up and on u = 2 - p going left (the branches from it, of the last
     * generation, keep no points) */
    assert_true(bp11 >= 2);
    free(r.pt);
    rc_system_free(s);
}

/* Bad values of the keys are errors; a tree is refused for a started continuation. */
static void test_tree_keys(void **state)
{
    (void)state;
    rc_system *s = sys_transcritical(-1.0);
    rc_cont *c = rc_cont_create(s);
    assert_true(rc_cont_set(c, "branches", "some") != RC_OK);
    assert_non_null(strstr(rc_errmsg(c), "branches"));
    assert_true(rc_cont_set(c, "branch_depth", "0") != RC_OK);
    assert_int_equal(rc_cont_set(c, "branch_depth", "3"), RC_OK);
    assert_int_equal(rc_cont_set(c, "parameter", "p"), RC_OK);
    assert_int_equal(rc_cont_set(c, "STOP", "1"), RC_OK);
    assert_int_equal(rc_cont_start(c), RC_OK);
    assert_null(rc_cont_tree_create(c));
    rc_cont_free(c);
    rc_system_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tree_pitchfork_cascade),
        cmocka_unit_test(test_tree_both_directions),
        cmocka_unit_test(test_tree_keys),
        cmocka_unit_test(test_tree_point_met_twice),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
