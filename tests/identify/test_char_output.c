/*
 * Tests of the outputs of the characteristics stage: the CSV table (the
 * columns of DESIGN.md section 7 in order, one row per window, empty cells
 * for NaN, atomic write) and the JSON summary (keys of section 7, checked
 * against tests/schema/summary.schema.json with python3-jsonschema).
 */
#include <jansson.h>
#include <stdio.h>
#include <sys/stat.h>
#include <dirent.h>

#include "tests/identify/char_test.h"
#include "tests/support/test_support.h"

static const char *const section7[] = {
    "t_start_s",   "t_end_s",       "t_mid_s",    "f_hz",          "v_mps",
    "lambda_m",    "a_m",           "lambda_over_a", "amp_y_m",    "amp_psi_deg",
    "eta_m",       "eta_over_a",    "xi_deg",     "growth_per_s",  "damping_ratio"};

static int analyse(const char *name, ct_input *c, ident_char_params *p,
                   ident_char_result *r)
{
    ct_noise nz;
    ct_noise_default(&nz);
    if (ct_make(c, name, 3, &nz))
        return -1;
    ct_params(&c->scn, p);
    ident_char_result_init(r);
    char err[SHIMMY_ERRLEN];
    return ident_char_analyse(&c->in, p, r, err, sizeof err) == SHIMMY_OK ? 0 : -1;
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    if (s != NULL && fread(s, 1, (size_t)n, f) != (size_t)n) {
        free(s);
        s = NULL;
    }
    if (s != NULL)
        s[n] = '\0';
    fclose(f);
    return s;
}

static void csv_table(void **state)
{
    (void)state;
    ct_input c;
    ident_char_params p;
    ident_char_result r;
    assert_int_equal(analyse("flight228", &c, &p, &r), 0);
    char *dir = test_support_tmpdir();
    assert_non_null(dir);
    char path[512];
    snprintf(path, sizeof path, "%s/char.csv", dir);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_char_write_csv(&r, path, err, sizeof err), SHIMMY_OK);
    char *text = slurp(path);
    assert_non_null(text);
    /* header: section 7 columns in order, then W_<model> for every model */
    char want[2048] = "";
    for (size_t i = 0; i < sizeof section7 / sizeof section7[0]; i++) {
        strcat(want, i ? "," : "");
        strcat(want, section7[i]);
    }
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        strcat(want, ",W_");
        strcat(want, model_tyre_model_name((model_tyre_model)m));
    }
    assert_int_equal(strncmp(text, want, strlen(want)), 0);
    char *eol = strchr(text, '\n');
    assert_non_null(eol);
    *eol = '\0';
    assert_non_null(strstr(text, ",f_stderr_hz,eta_stderr_m,xi_stderr_deg,"));
    assert_non_null(strstr(text, ",wheel_1_hz,wheel_2_hz,locked_harmonic,fit_ok,present,"
                                 "usable,reason,event"));
    size_t ncols = 1;
    for (const char *q = text; *q; q++)
        ncols += *q == ',';
    /* one row per window, each with the header's number of cells */
    size_t rows = 0, lateral_invalid = 0;
    for (char *line = eol + 1; *line; rows++) {
        char *end = strchr(line, '\n');
        assert_non_null(end);
        *end = '\0';
        size_t cells = 1;
        for (const char *q = line; *q; q++)
            cells += *q == ',';
        assert_int_equal(cells, ncols);
        if (strstr(line, ",0,lateral_invalid,") != NULL) /* usable 0 */
            lateral_invalid++;
        line = end + 1;
    }
    assert_int_equal(rows, r.n_windows);
    /* flight228: the windows after the lateral clip (18 s) are marked */
    assert_true(lateral_invalid > 50);
    free(text);
    /* written atomically: no temporary left beside it */
    DIR *d = opendir(dir);
    struct dirent *de;
    size_t files = 0;
    while ((de = readdir(d)) != NULL)
        files += de->d_name[0] != '.';
    closedir(d);
    assert_int_equal(files, 1);
    /* an unwritable place: a clear error */
    snprintf(path, sizeof path, "%s/no/such/dir/char.csv", dir);
    assert_int_not_equal(ident_char_write_csv(&r, path, err, sizeof err), SHIMMY_OK);
    assert_non_null(strstr(err, "no/such/dir"));
    test_support_rmtree(dir);
    ident_char_result_release(&r);
    ct_free(&c);
}

static void json_summary_keys(void **state)
{
    (void)state;
    ct_input c;
    ident_char_params p;
    ident_char_result r;
    assert_int_equal(analyse("flight228", &c, &p, &r), 0);
    json_t *j = ident_char_summary_json(&r, &p);
    assert_non_null(j);
    assert_string_equal(json_string_value(json_object_get(j, "version")), SHIMMY_VERSION);
    assert_string_equal(json_string_value(json_object_get(j, "verdict")), "shimmy");
    json_t *ev = json_object_get(j, "events");
    assert_true(json_array_size(ev) >= 1);
    json_t *e = json_array_get(ev, 0);
    const char *keys[] = {"t_start_s", "t_end_s", "f_hz", "lambda_m", "a_m", "eta_m",
                          "xi_deg", "growth_per_s", "damping_ratio"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        assert_non_null(json_object_get(e, keys[i]));
        if (i >= 2) {
            char k[64];
            snprintf(k, sizeof k, "%s_min", keys[i]);
            assert_non_null(json_object_get(e, k));
            snprintf(k, sizeof k, "%s_max", keys[i]);
            assert_non_null(json_object_get(e, k));
            snprintf(k, sizeof k, "%s_stderr", keys[i]);
            assert_non_null(json_object_get(e, k));
        }
    }
    json_t *inside = json_object_get(e, "inside"), *rob = json_object_get(e, "robustness");
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        const char *name = model_tyre_model_name((model_tyre_model)m);
        /* flight228: inside every model's circle */
        assert_true(json_is_true(json_object_get(inside, name)));
        double f = json_real_value(json_object_get(rob, name));
        assert_true(f > 0 && f <= 1);
    }
    assert_true(json_array_size(json_object_get(e, "reasons")) >= 3);
    json_t *set = json_object_get(json_object_get(j, "settings"), "characteristics");
    assert_string_equal(json_string_value(json_object_get(set, "reference_model")),
                        "straight_tangent");
    assert_true(json_real_value(json_object_get(set, "min_amp_psi_deg")) == 0.05);
    json_decref(j);
    ident_char_result_release(&r);
    ct_free(&c);
}

/* Every scenario's summary (with the "recording" the command adds) is valid
 * against the committed schema (python3-jsonschema, run from the repository
 * root as make check does). */
static void json_matches_schema(void **state)
{
    (void)state;
    const char *py = getenv("PYTHON");
    if (py == NULL || py[0] == '\0')
        py = "/usr/bin/python3";
    char *dir = test_support_tmpdir();
    assert_non_null(dir);
    const char *const *names = testdata_scenario_names();
    char cmd[4096];
    int used = snprintf(cmd, sizeof cmd, "'%s' tests/schema/validate.py "
                        "tests/schema/summary.schema.json", py);
    for (size_t i = 0; names[i] != NULL; i++) {
        ct_input c;
        ident_char_params p;
        ident_char_result r;
        assert_int_equal(analyse(names[i], &c, &p, &r), 0);
        json_t *j = ident_char_summary_json(&r, &p);
        json_object_set_new(j, "recording", json_string(names[i]));
        char path[512];
        snprintf(path, sizeof path, "%s/%s.json", dir, names[i]);
        assert_int_equal(json_dump_file(j, path, JSON_INDENT(1)), 0);
        used += snprintf(cmd + used, sizeof cmd - (size_t)used, " '%s'", path);
        json_decref(j);
        ident_char_result_release(&r);
        ct_free(&c);
    }
    assert_true(used < (int)sizeof cmd);
    int rc = system(cmd);
    if (rc != 0)
        print_error("schema check failed: %s\n", cmd);
    assert_int_equal(rc, 0);
    test_support_rmtree(dir);
}

int test_identify_char_output(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(csv_table),
        cmocka_unit_test(json_summary_keys),
        cmocka_unit_test(json_matches_schema),
    };
    return cmocka_run_group_tests_name("identify_char_output", tests, NULL, NULL);
}
