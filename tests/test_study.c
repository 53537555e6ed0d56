/* study: the members of a [family] section (grid and list, ranges), result files from branch
 * files, the index (with failed and pending members, quoted reasons), the Slurm array over the
 * pending members, and every error of the reader. */
#include <unistd.h>

#include "test_util.h"

static rc_study *read_family(const char *text, rc_error *err)
{
    rc_conf *c = rc_conf_read_string(text, "dir/fam.ini", err);
    assert_non_null(c);
    rc_study *s = rc_study_read(c, err);
    rc_conf_free(c);
    return s;
}

static void test_grid(void **state)
{
    (void)state;
    rc_error err;
    rc_error_clear(&err);
    rc_study *s = read_family("[family]\nmodel = m.ini\neps = 0.1:0.1:0.3\namp = 0.005, 0.01\n"
                              "outputs = wrms(driver)\n",
                              &err);
    assert_non_null(s);
    assert_int_equal(rc_study_size(s), 6);
    assert_int_equal(rc_study_nvars(s), 2);
    assert_string_equal(rc_study_var(s, 0), "eps");
    assert_string_equal(rc_study_model(s), "dir/m.ini");
    assert_string_equal(rc_study_restart(s), "");
    /* the last name varies fastest; 0.1 + 2 * 0.1 is written 0.3 */
    const char *want[6][2] = {{"0.1", "0.005"}, {"0.1", "0.01"}, {"0.2", "0.005"},
                              {"0.2", "0.01"},  {"0.3", "0.005"}, {"0.3", "0.01"}};
    for (int k = 0; k < 6; k++)
        for (int j = 0; j < 2; j++)
            assert_string_equal(rc_study_value(s, k, j), want[k][j]);
    char dir[64];
    rc_study_member_dir(s, "out", 4, dir, sizeof dir);
    assert_string_equal(dir, "out/m0005");
    rc_study_free(s);
    /* a descending range, an absolute model path, a list of run-key words */
    s = read_family("[family]\nmodel = /abs/m.ini\nfreq = 30:-7.5:0.5\nNTST = 40, 60 , 80\n", &err);
    assert_non_null(s);
    assert_int_equal(rc_study_size(s), 12);
    assert_string_equal(rc_study_model(s), "/abs/m.ini");
    assert_string_equal(rc_study_value(s, 11, 0), "7.5");
    assert_string_equal(rc_study_value(s, 11, 1), "80");
    assert_string_equal(rc_study_value(s, 1, 1), "60");
    rc_study_free(s);
}

static void test_list_and_restart(void **state)
{
    (void)state;
    rc_error err;
    rc_error_clear(&err);
    rc_study *s = read_family("[family]\nmodel = m.ini\ncombine = list\nF = 0.1, 0.2, 0.3\n"
                              "zeta = 0.05:0.025:0.1\nrestart = pd\n"
                              "restart_set = parameter=F  STOP=0,1\n",
                              &err);
    assert_non_null(s);
    assert_int_equal(rc_study_size(s), 3);
    assert_string_equal(rc_study_value(s, 2, 0), "0.3");
    assert_string_equal(rc_study_value(s, 2, 1), "0.1");
    assert_string_equal(rc_study_restart(s), "PD");
    assert_int_equal(rc_study_nrestart_sets(s), 2);
    assert_string_equal(rc_study_restart_set(s, 1), "STOP=0,1");
    rc_study_free(s);
    /* no assignment at all: one member, the model as it is */
    s = read_family("[family]\nmodel = m.ini\n", &err);
    assert_non_null(s);
    assert_int_equal(rc_study_size(s), 1);
    rc_study_free(s);
}

static void test_errors(void **state)
{
    (void)state;
    static const struct {
        const char *text, *msg;
    } cases[] = {
        {"[run]\nNTST = 4\n", "dir/fam.ini: no [family] section"},
        {"[family]\nF = 1\n", "dir/fam.ini:1: [family]: missing key 'model'"},
        {"[family]\nmodel = m\nF = 0.1:0.2\n", "dir/fam.ini:3: [family]: F = '0.1:0.2': expected"},
        {"[family]\nmodel = m\nF = 0:1:2:3\n", "expected FIRST:STEP:LAST"},
        {"[family]\nmodel = m\nF = a:1:2\n", "needs three numbers"},
        {"[family]\nmodel = m\nF = 0:0:2\n", "the step does not lead"},
        {"[family]\nmodel = m\nF = 0:1e-6:2\n", "in at most 100000 steps"},
        {"[family]\nmodel = m\nF = 1,\n", "dir/fam.ini:3: [family]: F = '1,': an empty list entry"},
        {"[family]\nmodel = m\nF = 1, \"2\"\n", "a value cannot hold"},
        {"[family]\nmodel = m\ncombine = list\nF = 1, 2\nG = 3\n",
         "dir/fam.ini:3: [family]: combine = list needs lists of one length: F has 2 values, G 1"},
        {"[family]\nmodel = m\ncombine = both\n", "expected grid or list"},
        {"[family]\nmodel = m\nrestart = EP\n", "expected a special-point type"},
        {"[family]\nmodel = m\nrestart = LP\nrestart_set = =1\n", "expected NAME=VALUE"},
        {"[family]\nmodel = m\nrestart_set = a=1\n", "restart_set needs restart = TYPE"},
        {"[family]\nmodel = m\na = 1:1:400\nb = 1:1:400\n", "dir/fam.ini:4: [family]: more than 100000 members"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        rc_error err;
        rc_error_clear(&err);
        rc_study *s = read_family(cases[i].text, &err);
        if (s || !strstr(err.msg, cases[i].msg))
            fail_msg("case %zu: got '%s', expected '%s'", i, err.msg, cases[i].msg);
        assert_int_equal(err.status, RC_ERR_CONFIG);
    }
}

/* a branch file of two branches as ridecont writes it (columns, units, TY words, STAB) */
static void write_branch(const char *path)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("# ridecont 0.1 branch file\n# model: test\n# units: - - - - Hz - m/s^2 - -\n"
          "#   BR PT TY LAB freq L2 wrms(driver) STAB MU\n"
          "1 1 EP 1 0.5 1 0.20 1 0.1\n"
          "1 2 -- 0 1.5 1 0.71 1 0.5\n"
          "1 3 LP 2 2.25 1 0.93 0 1.0\n" /* unstable: not a peak the vehicle sees */
          "1 4 LP 3 2.0 1 0.64 1 1.0\n"
          "1 5 EP 4 3.0 1 0.30 1 0.2\n"
          "2 1 PD 5 2.75 1 0.55 1 1.0\n",
          f);
    fclose(f);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    static char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

static void test_results_index_slurm(void **state)
{
    (void)state;
    char out[256];
    test_tmp_template(out, sizeof out, "rc-test-study");
    assert_non_null(mkdtemp(out));
    rc_error err;
    rc_error_clear(&err);
    rc_study *s = read_family("[family]\nmodel = m.ini\neps = 0.2, 0.4, 0.6, 0.8\n", &err);
    assert_non_null(s);
    char dir[256], path[300];
    /* member 1: a branch; member 3: failed with a reason holding a comma and quotes */
    rc_study_member_dir(s, out, 0, dir, sizeof dir);
    assert_int_equal(rc_mkdirs(dir), 0);
    snprintf(path, sizeof path, "%s/b.run", dir);
    write_branch(path);
    assert_int_equal(rc_study_member_state(s, out, 0), RC_STUDY_PENDING);
    assert_int_equal(rc_study_record(s, out, 0, 0, NULL, 1.25, &err), RC_OK);
    assert_int_equal(rc_study_member_state(s, out, 0), RC_STUDY_OK);
    rc_study_member_dir(s, out, 2, dir, sizeof dir);
    assert_int_equal(rc_mkdirs(dir), 0);
    assert_int_equal(rc_study_record(s, out, 2, 2, "x.ini:3: bad \"NTST\", really", 0.5, &err),
                     RC_OK);
    assert_int_equal(rc_study_member_state(s, out, 2), RC_STUDY_FAILED);
    /* exit 0 without a branch file is a failure, not a silent success */
    rc_study_member_dir(s, out, 3, dir, sizeof dir);
    assert_int_equal(rc_mkdirs(dir), 0);
    assert_int_equal(rc_study_record(s, out, 3, 0, NULL, 0.1, &err), RC_OK);
    assert_int_equal(rc_study_member_state(s, out, 3), RC_STUDY_FAILED);

    int nok, nfailed, npending;
    assert_int_equal(rc_study_collect(s, out, &nok, &nfailed, &npending, &err), RC_OK);
    assert_int_equal(nok, 1);
    assert_int_equal(nfailed, 2);
    assert_int_equal(npending, 1);
    snprintf(path, sizeof path, "%s/index.csv", out);
    const char *ix = slurp(path);
    const char *want =
        "member,eps,status,points,LP,LP at,PD,PD at,TR,TR at,BP,MX,peak wrms(driver),"
        "at wrms(driver),comfort,reason,seconds\n"
        "m0001,0.2,ok,6,2,2.25;2,1,2.75,0,,0,0,0.71,1.5,fairly "
        "uncomfortable,,1.250\n"
        "m0002,0.4,pending,,,,,,,,,,,,,,\n"
        "m0003,0.6,failed,0,,,,,,,,,,,,\"x.ini:3: bad \"\"NTST\"\", really\",0.500\n";
    if (strncmp(ix, want, strlen(want)))
        fail_msg("index:\n%s\nexpected:\n%s", ix, want);
    assert_non_null(strstr(ix, "m0004,0.8,failed,0,,,,,,,,,,,,no branch: no b.run,0.100\n"));

    /* the Slurm array covers the pending member only, then nothing */
    assert_int_equal(rc_study_write_slurm(s, "/bin/rc", "/f/fam.ini", out, &err), 1);
    snprintf(path, sizeof path, "%s/family.sbatch", out);
    const char *sb = slurp(path);
    assert_non_null(strstr(sb, "#SBATCH --array=2\n"));
    assert_non_null(strstr(sb, "exec '/bin/rc' family '/f/fam.ini' --out '"));
    assert_non_null(strstr(sb, "' --member \"$SLURM_ARRAY_TASK_ID\"\n"));
    rc_study_member_dir(s, out, 1, dir, sizeof dir);
    assert_int_equal(rc_mkdirs(dir), 0);
    assert_int_equal(rc_study_record(s, out, 1, 1, "crashed", 0, &err), RC_OK);
    unlink(path);
    assert_int_equal(rc_study_write_slurm(s, "/bin/rc", "/f/fam.ini", out, &err), 0);
    assert_int_equal(access(path, F_OK), -1);

    /* an output column the branch does not have */
    rc_study_free(s);
    s = read_family("[family]\nmodel = m.ini\neps = 0.2\noutputs = max(zz)\n", &err);
    assert_non_null(s);
    assert_int_equal(rc_study_record(s, out, 0, 0, NULL, 1, &err), RC_OK);
    assert_int_equal(rc_study_member_state(s, out, 0), RC_STUDY_FAILED);
    rc_study_member_dir(s, out, 0, dir, sizeof dir);
    snprintf(path, sizeof path, "%s/result.csv", dir);
    assert_non_null(strstr(slurp(path), "the branch has no column 'max(zz)'"));
    rc_study_free(s);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", out);
    assert_int_equal(system(cmd), 0);
}

/* A member with more LPs than the index's "LP at" list holds: the list ends with the cut marker
 * ";...(N more)", the values shown are the first ones in order, and shown + N is the LP count. */
static void test_lp_list_cut(void **state)
{
    (void)state;
    enum { NLP = 700 };
    char out[256], dir[300], path[400];
    test_tmp_template(out, sizeof out, "rc-test-study-cut");
    assert_non_null(mkdtemp(out));
    rc_error err;
    rc_error_clear(&err);
    rc_study *s = read_family("[family]\nmodel = m.ini\neps = 0.3\n", &err);
    assert_non_null(s);
    rc_study_member_dir(s, out, 0, dir, sizeof dir);
    assert_int_equal(rc_mkdirs(dir), 0);
    snprintf(path, sizeof path, "%s/b.run", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("# ridecont 0.1 branch file\n# model: test\n# units: - - - - Hz - m/s^2 - -\n"
          "#   BR PT TY LAB freq L2 wrms(driver) STAB MU\n1 1 EP 1 0.5 1 0.2 1 0.1\n",
          f);
    for (int i = 0; i < NLP; i++)
        fprintf(f, "1 %d LP %d %.9f 1 0.5 1 1.0\n", i + 2, i + 2, 1.2345671 + 1e-3 * i);
    fclose(f);
    assert_int_equal(rc_study_record(s, out, 0, 0, NULL, 1, &err), RC_OK);
    snprintf(path, sizeof path, "%s/result.csv", dir);
    const char *r = slurp(path);
    /* the header names the column; the row's field after the count NLP is the list */
    assert_non_null(strstr(r, ",LP,LP at,"));
    const char *row = strchr(r, '\n');
    assert_non_null(row);
    char key[32];
    snprintf(key, sizeof key, ",%d,", NLP);
    const char *at = strstr(row, key);
    assert_non_null(at);
    at += strlen(key);
    const char *end = strchr(at, ',');
    assert_non_null(end);
    const char *cut = strstr(at, ";...(");
    assert_true(cut != NULL && cut < end);
    int more = 0;
    assert_int_equal(sscanf(cut, ";...(%d more)", &more), 1);
    assert_true(strncmp(end - 6, " more)", 6) == 0);
    /* the values before the marker: the first LPs, in order */
    int shown = 0;
    for (const char *q = at; q < cut; shown++) {
        char want[32];
        snprintf(want, sizeof want, "%.6g", 1.2345671 + 1e-3 * shown);
        assert_int_equal(strncmp(q, want, strlen(want)), 0);
        q += strlen(want);
        assert_true(q == cut || *q == ';');
        if (q < cut)
            q++;
    }
    print_message("LP at: %d values shown (%d characters), %d more\n", shown, (int)(cut - at),
                  more);
    assert_true(shown > 100 && more > 0);
    assert_int_equal(shown + more, NLP);
    assert_true(end - at < 4096);
    rc_study_free(s);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", out);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid),
        cmocka_unit_test(test_list_and_restart),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_results_index_slurm),
        cmocka_unit_test(test_lp_list_cut),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
