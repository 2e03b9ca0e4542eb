/* Tests of the files the generator writes: the recording reads back through
 * ingest/ identically, the gear file reads back to the generated description
 * and applies to the recording (units to SI), and the same seed writes the
 * same bytes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/support/test_support.h"
#include "tests/testdata/td_test.h"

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

static void gear_file_reads_back_and_applies(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir(), path[512], err[SHIMMY_ERRLEN];
    const char *const *names = testdata_scenario_names();
    for (size_t n = 0; names[n] != NULL; n++) {
        testdata_scenario s;
        ingest_recording rec;
        ingest_gear gear, back;
        assert_int_equal(testdata_scenario_make(names[n], 1, &s, err, sizeof err), SHIMMY_OK);
        ingest_recording_init(&rec);
        ingest_gear_init(&gear);
        ingest_gear_init(&back);
        assert_int_equal(testdata_generate(&s, &rec, &gear, err, sizeof err), SHIMMY_OK);
        snprintf(path, sizeof path, "%s/%s.gear", dir, names[n]);
        assert_int_equal(ingest_gear_write(&gear, path, err, sizeof err), SHIMMY_OK);
        assert_int_equal(ingest_gear_read(path, &back, err, sizeof err), SHIMMY_OK);
        assert_string_equal(back.time_channel, "time");
        assert_true(back.loaded_radius_m == s.loaded_radius_m);
        assert_true(back.rolling_radius_m == s.rolling_radius_m);
        assert_true(back.half_contact_length_m == s.a_m);
        assert_true(back.relaxation_length_m == s.sigma_m);
        assert_true(back.pneumatic_trail_m == s.tp_m);
        assert_int_equal(back.n_channels, s.n_sensors);
        for (size_t k = 0; k < s.n_sensors; k++) {
            const ingest_gear_channel *a = &gear.channels[k], *b = &back.channels[k];
            assert_string_equal(a->name, b->name);
            assert_int_equal(a->role, b->role);
            assert_string_equal(a->unit, b->unit);
            assert_int_equal(a->has_position, b->has_position);
            for (int j = 0; j < 3; j++) {
                assert_true(a->position_m[j] == b->position_m[j]);
                assert_true(a->axis[j] == b->axis[j]);
            }
        }
        /* Applying it converts to SI: g, rpm, kt, mm, bar as the truth says. */
        double raw[TESTDATA_MAX_SENSORS];
        size_t i = rec.timebases[0].n / 2;
        for (size_t k = 0; k < rec.n_channels; k++)
            raw[k] = rec.channels[k].samples[i];
        assert_int_equal(ingest_gear_apply(&back, &rec, err, sizeof err), SHIMMY_OK);
        for (size_t k = 0; k < rec.n_channels; k++)
            if (!isnan(raw[k]))
                assert_close(rec.channels[k].samples[i], raw[k] * s.sensors[k].si_per_unit,
                             1e-12, 1e-12);
        ingest_recording_release(&rec);
        ingest_gear_release(&gear);
        ingest_gear_release(&back);
    }
    test_support_rmtree(dir);
}

static void same_seed_same_bytes_csv(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir(), a[512], b[512], err[SHIMMY_ERRLEN];
    testdata_scenario s;
    assert_int_equal(testdata_scenario_make("quiet", 9, &s, err, sizeof err), SHIMMY_OK);
    snprintf(a, sizeof a, "%s/a.csv", dir);
    snprintf(b, sizeof b, "%s/b.csv", dir);
    assert_int_equal(testdata_write(&s, a, INGEST_FORMAT_CSV, err, sizeof err), SHIMMY_OK);
    assert_int_equal(testdata_write(&s, b, INGEST_FORMAT_CSV, err, sizeof err), SHIMMY_OK);
    static const char *const ext[] = {".csv", ".gear", ".truth.json"};
    for (size_t e = 0; e < 3; e++) {
        char pa[600], pb[600];
        snprintf(pa, sizeof pa, "%s/a%s", dir, ext[e]);
        snprintf(pb, sizeof pb, "%s/b%s", dir, ext[e]);
        size_t na, nb;
        char *ba = slurp(pa, &na), *bb = slurp(pb, &nb);
        if (e == 2) {
            /* The truth names its recording: a.csv or b.csv. */
            char *p = strstr(ba, "\"a.csv\"");
            assert_non_null(p);
            p[1] = 'b';
        }
        assert_int_equal(na, nb);
        assert_memory_equal(ba, bb, na);
        free(ba);
        free(bb);
    }
    test_support_rmtree(dir);
}

/* The recording written as `format` reads back through ingest/ to the
 * generated one: names, units, NaN positions, every sample and time
 * bit-identical. */
static void check_round_trip(const char *name, uint64_t seed, ingest_format format,
                             const char *ext)
{
    char *dir = test_support_tmpdir(), path[512], gpath[512], err[SHIMMY_ERRLEN];
    testdata_scenario s;
    ingest_recording mem, rec;
    ingest_gear gear;
    assert_int_equal(testdata_scenario_make(name, seed, &s, err, sizeof err), SHIMMY_OK);
    snprintf(path, sizeof path, "%s/%s%s", dir, name, ext);
    snprintf(gpath, sizeof gpath, "%s/%s.gear", dir, name);
    assert_int_equal(testdata_write(&s, path, format, err, sizeof err), SHIMMY_OK);
    ingest_recording_init(&mem);
    ingest_recording_init(&rec);
    ingest_gear_init(&gear);
    assert_int_equal(testdata_generate(&s, &mem, NULL, err, sizeof err), SHIMMY_OK);
    assert_int_equal(ingest_gear_read(gpath, &gear, err, sizeof err), SHIMMY_OK);
    ingest_read_options opt;
    ingest_gear_read_options(&gear, &opt);
    shimmy_status st = ingest_read(path, &opt, &rec, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    assert_int_equal(rec.format, format);
    assert_int_equal(rec.n_channels, mem.n_channels);
    for (size_t c = 0; c < mem.n_channels; c++) {
        const ingest_channel *a = &mem.channels[c];
        const ingest_channel *b = ingest_find_channel(&rec, a->name);
        assert_non_null(b);
        assert_string_equal(b->unit_file, a->unit_file);
        size_t n = ingest_channel_length(&mem, a);
        assert_int_equal(ingest_channel_length(&rec, b), n);
        assert_int_equal(b->nan_count, a->nan_count);
        for (size_t i = 0; i < n; i++) {
            double x = a->samples[i], y = b->samples[i];
            assert_true(isnan(x) ? isnan(y) : x == y);
            assert_true(ingest_channel_time(&rec, b, i) == ingest_channel_time(&mem, a, i));
        }
    }
    ingest_recording_release(&mem);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    test_support_rmtree(dir);
}

static void csv_reads_back_identically(void **state)
{
    (void)state;
    const char *const *names = testdata_scenario_names();
    for (size_t n = 0; names[n] != NULL; n++)
        check_round_trip(names[n], n, INGEST_FORMAT_CSV, ".csv");
}

static void companion_paths(void **state)
{
    (void)state;
    static const char *const cases[][3] = {
        {"dir/rec.csv", ".gear", "dir/rec.gear"},
        {"rec.v5.mat", ".truth.json", "rec.v5.truth.json"},
        {"dir.x/rec", ".gear", "dir.x/rec.gear"},
        {".hidden", ".gear", ".hidden.gear"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *p = testdata_companion_path(cases[i][0], cases[i][1]);
        assert_string_equal(p, cases[i][2]);
        free(p);
    }
}

int test_testdata_files(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gear_file_reads_back_and_applies),
        cmocka_unit_test(same_seed_same_bytes_csv),
        cmocka_unit_test(csv_reads_back_identically),
        cmocka_unit_test(companion_paths),
    };
    return cmocka_run_group_tests_name("testdata/files", tests, NULL, NULL);
}
