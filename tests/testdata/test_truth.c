/* Tests of the truth file: it carries the scenario's exact values (reals
 * read back to the same doubles), the event's interior ranges and circle
 * position, the layout and faults; the same seed writes the same bytes. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/support/test_support.h"
#include "tests/testdata/td_test.h"

static json_t *write_and_load(const char *dir, const char *name, uint64_t seed,
                              testdata_scenario *s, char *path, size_t pathlen)
{
    char err[SHIMMY_ERRLEN];
    assert_int_equal(testdata_scenario_make(name, seed, s, err, sizeof err), SHIMMY_OK);
    snprintf(path, pathlen, "%s/%s-%llu.truth.json", dir, name, (unsigned long long)seed);
    assert_int_equal(testdata_truth_write(s, "rec.csv", path, err, sizeof err), SHIMMY_OK);
    json_error_t jerr;
    json_t *root = json_load_file(path, 0, &jerr);
    assert_non_null(root);
    return root;
}

static double real_at(json_t *root, const char *p1, const char *p2, const char *p3)
{
    json_t *o = json_object_get(root, p1);
    if (p2)
        o = json_object_get(o, p2);
    if (p3)
        o = json_object_get(o, p3);
    assert_non_null(o);
    return json_number_value(o);
}

static void truth_carries_the_exact_values(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir(), path[512];
    const char *const *names = testdata_scenario_names();
    for (size_t n = 0; names[n] != NULL; n++) {
        testdata_scenario s;
        json_t *r = write_and_load(dir, names[n], 2, &s, path, sizeof path);
        assert_string_equal(json_string_value(json_object_get(r, "scenario")), names[n]);
        assert_int_equal(json_integer_value(json_object_get(r, "seed")), 2);
        assert_string_equal(json_string_value(json_object_get(r, "expected_verdict")),
                            s.expected_verdict);
        assert_true(real_at(r, "sample_rate_hz", NULL, NULL) == s.rate_hz);
        assert_true(real_at(r, "tyre", "a_m", NULL) == s.a_m);
        assert_true(real_at(r, "tyre", "sigma_m", NULL) == s.sigma_m);
        assert_true(real_at(r, "tyre", "t_p_m", NULL) == s.tp_m);
        assert_true(real_at(r, "ground_speed_law", "v_td_mps", NULL) == s.speed.v_td_mps);
        json_t *ev = json_object_get(r, "event");
        assert_int_equal(json_is_true(json_object_get(ev, "present")), s.event.present);
        if (s.event.present) {
            const testdata_wave *w = &s.event.yaw;
            assert_true(real_at(ev, "growth_per_s", NULL, NULL) == w->growth_per_s);
            assert_true(real_at(ev, "interior_start_s", NULL, NULL) == w->win.t_in_s);
            assert_true(real_at(ev, "interior_end_s", NULL, NULL) == w->win.t_out_s);
            assert_true(real_at(ev, "eta_m", NULL, NULL) == s.event.eta_m);
            assert_true(real_at(ev, "xi_deg", NULL, NULL) == s.event.xi_deg);
            assert_true(real_at(ev, "frequency_law", "f0_hz", NULL) == w->f0_hz);
            assert_true(real_at(ev, "frequency_law", "df_hz", NULL) == w->df_hz);
            assert_true(real_at(ev, "roll", "ratio_rad_per_rad", NULL) == s.event.roll_ratio);
            /* Table rows are the laws at their times. */
            json_t *table = json_object_get(ev, "table");
            assert_true(json_array_size(table) > 10);
            for (size_t i = 0; i < json_array_size(table); i++) {
                json_t *row = json_array_get(table, i);
                double t = real_at(row, "t_s", NULL, NULL);
                assert_true(real_at(row, "f_hz", NULL, NULL) ==
                            testdata_event_frequency(&s, t));
                assert_true(real_at(row, "lambda_m", NULL, NULL) ==
                            testdata_event_wavelength(&s, t));
            }
            int inside = json_is_true(json_object_get(json_object_get(ev, "interior"),
                                                      "inside_straight_tangent"));
            assert_int_equal(inside, strcmp(s.expected_verdict, "shimmy") == 0);
        }
        json_t *sensors = json_object_get(r, "sensors");
        assert_int_equal(json_array_size(sensors), s.n_sensors);
        for (size_t k = 0; k < s.n_sensors; k++) {
            json_t *o = json_array_get(sensors, k);
            assert_string_equal(json_string_value(json_object_get(o, "name")),
                                s.sensors[k].name);
            assert_string_equal(json_string_value(json_object_get(o, "unit")),
                                s.sensors[k].unit);
            if (s.sensors[k].quantity == TESTDATA_Q_ACCELERATION)
                for (size_t j = 0; j < 3; j++) {
                    assert_true(json_number_value(json_array_get(
                                    json_object_get(o, "position_m"), j)) ==
                                s.sensors[k].position_m[j]);
                    assert_true(json_number_value(json_array_get(
                                    json_object_get(o, "axis"), j)) == s.sensors[k].axis[j]);
                }
        }
        json_t *clip = json_object_get(json_object_get(r, "faults"), "clip");
        if (s.clip.present)
            assert_true(real_at(clip, "level", NULL, NULL) == s.clip.level);
        else
            assert_true(json_is_null(clip));
        assert_int_equal(json_array_size(json_object_get(json_object_get(r, "faults"),
                                                         "dropouts")),
                         s.n_dropouts);
        assert_int_equal(json_array_size(json_object_get(r, "varied")), s.n_varied);
        json_decref(r);
    }
    test_support_rmtree(dir);
}

static void flight228_truth_ranges(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir(), path[512];
    testdata_scenario s;
    json_t *r = write_and_load(dir, "flight228", 0, &s, path, sizeof path);
    json_t *in = json_object_get(json_object_get(r, "event"), "interior");
    assert_true(real_at(in, "f_min_hz", NULL, NULL) >= 12.2);
    assert_true(real_at(in, "f_max_hz", NULL, NULL) <= 13.5);
    assert_true(real_at(in, "lambda_min_m", NULL, NULL) >= 4.2);
    assert_true(real_at(in, "lambda_max_m", NULL, NULL) <= 4.7);
    json_decref(r);
    test_support_rmtree(dir);
}

static char *slurp(const char *path, size_t *n)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    fseek(fp, 0, SEEK_END);
    long len = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *buf = malloc((size_t)len + 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)len, fp), (size_t)len);
    fclose(fp);
    *n = (size_t)len;
    return buf;
}

static void same_seed_same_truth_bytes(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir(), pa[512], pb[512];
    testdata_scenario s;
    json_t *a = write_and_load(dir, "roll", 4, &s, pa, sizeof pa);
    char err[SHIMMY_ERRLEN];
    snprintf(pb, sizeof pb, "%s/again.truth.json", dir);
    assert_int_equal(testdata_truth_write(&s, "rec.csv", pb, err, sizeof err), SHIMMY_OK);
    size_t na, nb;
    char *ba = slurp(pa, &na), *bb = slurp(pb, &nb);
    assert_int_equal(na, nb);
    assert_memory_equal(ba, bb, na);
    free(ba);
    free(bb);
    json_decref(a);
    test_support_rmtree(dir);
}

int test_testdata_truth(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(truth_carries_the_exact_values),
        cmocka_unit_test(flight228_truth_ranges),
        cmocka_unit_test(same_seed_same_truth_bytes),
    };
    return cmocka_run_group_tests_name("testdata/truth", tests, NULL, NULL);
}
