/*
 * ingest_write_mat: every layout (see ingest/mat_writer.c) in v5 and v7.3
 * reads back through ingest_read_mat to the same names, units, samples (bit
 * for bit, NaN and -0 included) and times; SciPy's loadmat reads the v5
 * files to the same values (tests/golden/make_mat_expected.py --dump); the
 * file is replaced atomically; bad requests fail with a message.
 */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/ingest.h"
#include "tests/ingest/test_mat_util.h"
#include "tests/support/test_support.h"

typedef struct spec {
    const char *name, *unit;
    size_t base;
} spec;

/* Builds a recording: bases[] = {n, rate, t0, explicit}, channels on them. */
typedef struct base_spec {
    size_t n;
    double rate, t0;
    int explicit_times;
} base_spec;

static double value(size_t c, size_t i)
{
    if (c == 1 && i == 3)
        return NAN;
    if (c == 1 && i == 4)
        return -0.0;
    if (c == 1 && i == 5)
        return 4.9e-324; /* denormal */
    return (double)c * 1e3 + cos(0.37 * (double)i) * 1e-3 * (double)(i + 1);
}

static void make(ingest_recording *rec, const base_spec *bases, size_t nb, const spec *chs,
                 size_t nc)
{
    char err[SHIMMY_ERRLEN];
    ingest_recording_init(rec);
    for (size_t b = 0; b < nb; b++) {
        double *t = NULL;
        if (bases[b].explicit_times) {
            t = malloc(bases[b].n * sizeof *t);
            for (size_t i = 0; i < bases[b].n; i++) /* irregular */
                t[i] = bases[b].t0 + 0.001 * (double)i + 1e-5 * (double)(i % 3);
        }
        assert_int_equal(ingest_recording_add_timebase(rec, bases[b].n, bases[b].rate,
                                                       bases[b].t0, t, NULL, NULL, err,
                                                       sizeof err), SHIMMY_OK);
    }
    for (size_t c = 0; c < nc; c++) {
        size_t n = bases[chs[c].base].n;
        double *x = malloc(n * sizeof *x);
        for (size_t i = 0; i < n; i++)
            x[i] = value(c, i);
        assert_int_equal(ingest_recording_add_channel(rec, chs[c].name, chs[c].unit, x,
                                                      chs[c].base, err, sizeof err),
                         SHIMMY_OK);
    }
    rec->source_path = shimmy_strdup("flight228.csv");
    rec->format = INGEST_FORMAT_CSV;
}

static void expect_same(const ingest_recording *a, const ingest_recording *b)
{
    assert_int_equal(b->n_channels, a->n_channels);
    for (size_t c = 0; c < a->n_channels; c++) {
        const ingest_channel *x = &a->channels[c], *y = &b->channels[c];
        assert_string_equal(y->name, x->name);
        assert_string_equal(y->unit, x->unit);
        size_t n = ingest_channel_length(a, x);
        assert_int_equal(ingest_channel_length(b, y), n);
        const ingest_timebase *tx = &a->timebases[x->timebase], *ty = &b->timebases[y->timebase];
        int indexed = tx->t_s == NULL && !(tx->rate_hz > 0.0);
        assert_int_equal(ty->t_s == NULL && !(ty->rate_hz > 0.0), indexed);
        for (size_t i = 0; i < n; i++) {
            assert_true(tmu_same(y->samples[i], x->samples[i]));
            assert_true(tmu_same(ingest_channel_time(b, y, i), ingest_channel_time(a, x, i)));
        }
    }
}

static void expect_scipy_array(const json_t *dump, const char *name, const ingest_recording *rec,
                               const ingest_channel *ch, int times, size_t column)
{
    const json_t *a = tmu_dump_array(dump, name);
    if (a == NULL)
        fprintf(stderr, "loadmat has no '%s'\n", name);
    assert_non_null(a);
    assert_string_equal(json_string_value(json_object_get(a, "class")), "double");
    const json_t *v = json_object_get(a, "values");
    size_t n = ingest_channel_length(rec, ch);
    assert_int_equal(json_integer_value(json_array_get(json_object_get(a, "dims"), 0)), n);
    for (size_t i = 0; i < n; i++) {
        double want = times ? ingest_channel_time(rec, ch, i) : ch->samples[i];
        assert_true(tmu_same(tmu_json_num(json_array_get(v, column * n + i)), want));
    }
}

static void expect_scipy_text(const json_t *dump, const char *name, const char *want)
{
    const char *got = tmu_dump_text(dump, name);
    if (got == NULL || strcmp(got, want) != 0)
        fprintf(stderr, "loadmat '%s' = '%s', want '%s'\n", name, got ? got : "(none)", want);
    assert_non_null(got);
    assert_string_equal(got, want);
}

/* Writes rec as v5 and v7.3 into dir, reads both back; returns the v5 dump
 * by SciPy (NULL when no interpreter: then that part is skipped). */
static json_t *round_trip(const ingest_recording *rec, const char *dir, const char *stem)
{
    json_t *dump = NULL;
    for (int v73 = 0; v73 < 2; v73++) {
        char name[64], err[SHIMMY_ERRLEN];
        snprintf(name, sizeof name, "%s_%s.mat", stem, v73 ? "v73" : "v5");
        char *path = tmu_path(dir, name);
        shimmy_status st = ingest_write_mat(rec, path, v73 ? INGEST_FORMAT_MAT_V73
                                                           : INGEST_FORMAT_MAT_V5,
                                            err, sizeof err);
        if (st != SHIMMY_OK)
            fprintf(stderr, "%s\n", err);
        assert_int_equal(st, SHIMMY_OK);
        ingest_recording back;
        ingest_recording_init(&back);
        st = ingest_read_mat(path, NULL, &back, err, sizeof err);
        if (st != SHIMMY_OK)
            fprintf(stderr, "%s\n", err);
        assert_int_equal(st, SHIMMY_OK);
        expect_same(rec, &back);
        assert_non_null(strstr(back.format_detail, "source: shimmy " SHIMMY_VERSION
                                                   " from flight228.csv (csv)"));
        ingest_recording_release(&back);
        if (!v73) {
            int skipped;
            dump = tmu_scipy_dump(path, dir, &skipped);
            if (!skipped)
                assert_non_null(dump);
        }
        free(path);
    }
    return dump;
}

/* Layout a: time + one vector per channel + units struct. */
static void vectors_layout(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    base_spec b[] = {{1000, 2048.0, 0.25, 0}};
    spec c[] = {{"ACC_X", "g", 0}, {"PSI", "rad", 0}, {"SPEED", "", 0}};
    ingest_recording rec;
    make(&rec, b, 1, c, 3);
    json_t *d = round_trip(&rec, dir, "a");
    if (d != NULL) {
        expect_scipy_array(d, "time", &rec, &rec.channels[0], 1, 0);
        for (size_t k = 0; k < 3; k++)
            expect_scipy_array(d, rec.channels[k].name, &rec, &rec.channels[k], 0, 0);
        expect_scipy_text(d, "units.ACC_X", "g");
        expect_scipy_text(d, "units.SPEED", "");
        expect_scipy_text(d, "source", "shimmy " SHIMMY_VERSION " from flight228.csv (csv)");
        json_decref(d);
    }
    ingest_recording_release(&rec);
    /* Indexed samples: no time variable; they read back as indexed. */
    base_spec bi[] = {{30, 0.0, 0.0, 0}};
    make(&rec, bi, 1, c, 2);
    d = round_trip(&rec, dir, "ai");
    if (d != NULL) {
        assert_null(tmu_dump_array(d, "time"));
        json_decref(d);
    }
    ingest_recording_release(&rec);
    test_support_rmtree(dir);
}

/* Layout b: names that cannot be variables -> data matrix + names. */
static void matrix_layout(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    base_spec b[] = {{300, 0.0, 10.0, 1}};
    spec c[] = {{"ACC X", "m/s^2", 0}, {"a-b", "", 0}, {"P\xc3\x9f", "\xc2\xb5m", 0},
                {"time", "s", 0}};
    ingest_recording rec;
    make(&rec, b, 1, c, 4);
    json_t *d = round_trip(&rec, dir, "b");
    if (d != NULL) {
        expect_scipy_array(d, "time", &rec, &rec.channels[0], 1, 0);
        for (size_t k = 0; k < 4; k++)
            expect_scipy_array(d, "data", &rec, &rec.channels[k], 0, k);
        expect_scipy_text(d, "names{1}", "ACC X");
        expect_scipy_text(d, "names{3}", "P\xc3\x9f");
        expect_scipy_text(d, "units{3}", "\xc2\xb5m");
        expect_scipy_text(d, "units{2}", "");
        json_decref(d);
    }
    ingest_recording_release(&rec);
    test_support_rmtree(dir);
}

/* Layout c: several time bases -> one struct per channel. */
static void struct_layout(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    base_spec b[] = {{1000, 2048.0, 0.0, 0}, {40, 64.0, 1.0, 0}, {10, 0.0, 0.0, 0},
                     {25, 0.0, 3.0, 1}};
    spec c[] = {{"ACC_X", "g", 0}, {"WS", "rpm", 1}, {"wheel speed", "kt", 2},
                {"ch_1", "bar", 3}, {"units", "", 1}};
    ingest_recording rec;
    make(&rec, b, 4, c, 5);
    json_t *d = round_trip(&rec, dir, "c");
    if (d != NULL) {
        expect_scipy_array(d, "ACC_X.data", &rec, &rec.channels[0], 0, 0);
        expect_scipy_array(d, "ACC_X.time", &rec, &rec.channels[0], 1, 0);
        expect_scipy_array(d, "WS.time", &rec, &rec.channels[1], 1, 0);
        expect_scipy_array(d, "ch_3.data", &rec, &rec.channels[2], 0, 0);
        assert_null(tmu_dump_array(d, "ch_3.time")); /* indexed */
        expect_scipy_text(d, "ch_3.name", "wheel speed");
        expect_scipy_text(d, "ch_4.name", "ch_1");
        expect_scipy_text(d, "ch_5.name", "units");
        expect_scipy_text(d, "units.WS", "rpm");
        expect_scipy_text(d, "ACC_X.unit", "g");
        json_decref(d);
    }
    ingest_recording_release(&rec);
    /* One channel whose name cannot be a variable: a struct too. */
    base_spec b1[] = {{20, 100.0, 0.0, 0}};
    spec c1[] = {{"a b", "N", 0}};
    make(&rec, b1, 1, c1, 1);
    json_decref(round_trip(&rec, dir, "c1"));
    ingest_recording_release(&rec);
    test_support_rmtree(dir);
}

static int temp_files_in(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    while (d != NULL && (e = readdir(d)) != NULL)
        n += strstr(e->d_name, ".tmp") != NULL;
    if (d)
        closedir(d);
    return n;
}

static void writes_atomically_and_checks_requests(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char *path = tmu_path(dir, "out.mat"), err[SHIMMY_ERRLEN];
    FILE *fp = fopen(path, "wb");
    fputs("previous", fp);
    fclose(fp);
    base_spec b[] = {{100, 10.0, 0.0, 0}, {1, 10.0, 0.0, 0}};
    spec c[] = {{"A", "g", 0}, {"B", "", 1}};
    ingest_recording rec;
    make(&rec, b, 2, c, 2);
    /* A channel of one sample cannot be written: the old file stays. */
    assert_int_equal(ingest_write_mat(&rec, path, INGEST_FORMAT_MAT_V5, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "out.mat: channel 'B' has 1 sample(s)"));
    assert_int_equal(tmu_file_size(path), 8);
    assert_int_equal(ingest_write_mat(&rec, path, INGEST_FORMAT_CSV, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "written as v5 or v7.3, not csv"));
    rec.n_channels = 1; /* drop B */
    for (int v73 = 0; v73 < 2; v73++) {
        assert_int_equal(ingest_write_mat(&rec, path, v73 ? INGEST_FORMAT_MAT_V73
                                                          : INGEST_FORMAT_MAT_V5, err,
                                          sizeof err), SHIMMY_OK);
        assert_true(tmu_file_size(path) > 8);
        assert_int_equal(temp_files_in(dir), 0);
        ingest_recording back;
        ingest_recording_init(&back);
        assert_int_equal(ingest_read_mat(path, NULL, &back, err, sizeof err), SHIMMY_OK);
        assert_int_equal(back.format, v73 ? INGEST_FORMAT_MAT_V73 : INGEST_FORMAT_MAT_V5);
        ingest_recording_release(&back);
    }
    rec.n_channels = 2;
    ingest_recording_release(&rec);
    ingest_recording empty;
    ingest_recording_init(&empty);
    assert_int_equal(ingest_write_mat(&empty, path, INGEST_FORMAT_MAT_V5, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "no channels to write"));
    make(&rec, b, 1, c, 1);
    assert_int_equal(ingest_write_mat(&rec, "no/such/dir/x.mat", INGEST_FORMAT_MAT_V5, err,
                                      sizeof err), SHIMMY_ERR_IO);
    assert_non_null(strstr(err, "no/such/dir/x.mat"));
    ingest_recording_release(&rec);
    assert_int_equal(temp_files_in(dir), 0);
    free(path);
    test_support_rmtree(dir);
}

int test_ingest_mat_writer(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(vectors_layout),
        cmocka_unit_test(matrix_layout),
        cmocka_unit_test(struct_layout),
        cmocka_unit_test(writes_atomically_and_checks_requests),
    };
    return cmocka_run_group_tests_name("ingest/mat writer", tests, NULL, NULL);
}
