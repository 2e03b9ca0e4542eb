/*
 * The recording layouts of ingest_read_mat (rules at the top of
 * ingest/mat_reader.c), on files written here with matio in v5 and v7.3,
 * and on real recordings (FieldTrip via pymatreader, SciPy savemat).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/ingest.h"
#include "ingest/mat_internal.h"
#include "tests/ingest/test_mat_util.h"
#include "tests/support/test_support.h"

#define DATA_DIR "tests/data/mat"
#define N 50

static double sample(int channel, size_t i)
{
    return channel * 100.0 + sin(0.1 * (double)i * (channel + 1));
}

static matvar_t *channel_vec(const char *name, int channel, size_t n, int row)
{
    double x[4 * N];
    for (size_t i = 0; i < n; i++)
        x[i] = sample(channel, i);
    return row ? tmu_double(name, 1, n, x) : tmu_double(name, n, 1, x);
}

static matvar_t *time_vec(const char *name, size_t n, double rate, double t0)
{
    double t[4 * N];
    for (size_t i = 0; i < n; i++)
        t[i] = t0 + (double)i / rate;
    return tmu_double(name, n, 1, t);
}

static matvar_t *scalar(const char *name, double x)
{
    return tmu_double(name, 1, 1, &x);
}

/* Writes vars into dir/name (v5 or v7.3) and reads the recording. */
static shimmy_status write_and_read(const char *dir, const char *name, int v73,
                                    matvar_t **vars, size_t n,
                                    const ingest_read_options *opt, ingest_recording *rec,
                                    char *err)
{
    char *path = tmu_path(dir, name);
    assert_int_equal(tmu_write_vars(path, v73, vars, n), 0);
    ingest_recording_init(rec);
    shimmy_status st = ingest_read_mat(path, opt, rec, err, SHIMMY_ERRLEN);
    free(path);
    return st;
}

static const ingest_channel *get(const ingest_recording *rec, const char *name)
{
    const ingest_channel *ch = ingest_find_channel(rec, name);
    if (ch == NULL) {
        fprintf(stderr, "no channel '%s' among:", name);
        for (size_t i = 0; i < rec->n_channels; i++)
            fprintf(stderr, " %s", rec->channels[i].name);
        for (size_t i = 0; i < rec->n_notes; i++)
            fprintf(stderr, "\n  note: %s", rec->notes[i]);
        fprintf(stderr, "\n");
    }
    assert_non_null(ch);
    return ch;
}

static int has_note(const ingest_recording *rec, const char *phrase)
{
    for (size_t i = 0; i < rec->n_notes; i++)
        if (strstr(rec->notes[i], phrase) != NULL)
            return 1;
    for (size_t i = 0; i < rec->n_notes; i++)
        fprintf(stderr, "  note: %s\n", rec->notes[i]);
    fprintf(stderr, "no note with '%s'\n", phrase);
    return 0;
}

static void expect_samples(const ingest_channel *ch, int channel, size_t n)
{
    for (size_t i = 0; i < n; i++)
        assert_true(tmu_same(ch->samples[i], sample(channel, i)));
}

/* ------------------------------------------------ vectors + time -- */

static void vectors_with_time(int v73)
{
    char *dir = test_support_tmpdir();
    char err[SHIMMY_ERRLEN];
    int16_t counts[N];
    float psi[N];
    for (size_t i = 0; i < N; i++) {
        counts[i] = (int16_t)(i * 37 - 900);
        psi[i] = (float)sample(1, i);
    }
    double re[2] = {1, 2}, im[2] = {3, 4};
    mat_complex_split_t z = {re, im};
    size_t zd[2] = {1, 2};
    const char *ufields[] = {"PSI", "ACC_X"};
    matvar_t *uvals[] = {tmu_char(NULL, "rad"), tmu_char(NULL, "g")};
    matvar_t *cells[] = {scalar(NULL, 1), scalar(NULL, 2)};
    matvar_t *vars[] = {
        channel_vec("ACC_X", 0, N, 1), /* a row vector */
        tmu_typed("CNT", MAT_C_INT16, MAT_T_INT16, N, 1, counts),
        time_vec("time", N, 100.0, 2.0),
        tmu_typed("PSI", MAT_C_SINGLE, MAT_T_SINGLE, N, 1, psi),
        tmu_struct("units", ufields, uvals, 2),
        Mat_VarCreate("Z", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, zd, &z, MAT_F_COMPLEX),
        tmu_cell("stuff", cells, 2),
        channel_vec("SHORT", 3, N - 5, 0),
        scalar("gain", 2.5),
        tmu_char("comment", "flight 228"),
    };
    ingest_recording rec;
    assert_int_equal(write_and_read(dir, "v.mat", v73, vars, 10, NULL, &rec, err), SHIMMY_OK);
    assert_int_equal(rec.format, v73 ? INGEST_FORMAT_MAT_V73 : INGEST_FORMAT_MAT_V5);
    assert_int_equal(rec.n_channels, 3);
    /* The units struct gives the order; CNT follows. */
    assert_string_equal(rec.channels[0].name, "PSI");
    assert_string_equal(rec.channels[1].name, "ACC_X");
    assert_string_equal(rec.channels[2].name, "CNT");
    assert_string_equal(rec.channels[0].unit, "rad");
    assert_string_equal(rec.channels[1].unit_file, "g");
    assert_string_equal(rec.channels[2].unit, "");
    expect_samples(get(&rec, "ACC_X"), 0, N);
    const ingest_channel *p = get(&rec, "PSI"), *c = get(&rec, "CNT");
    for (size_t i = 0; i < N; i++) {
        assert_true(tmu_same(p->samples[i], (double)psi[i]));
        assert_true(tmu_same(c->samples[i], (double)counts[i]));
    }
    assert_int_equal(rec.n_timebases, 1);
    const ingest_timebase *tb = &rec.timebases[0];
    assert_string_equal(tb->source, "time");
    assert_non_null(tb->t_s);
    assert_close(tb->rate_hz, 100.0, 1e-9, 0);
    assert_true(tmu_same(ingest_channel_time(&rec, p, 7), 2.0 + 7 / 100.0));
    assert_true(has_note(&rec, "variable 'Z' (1x2 complex): skipped"));
    assert_true(has_note(&rec, "variable 'stuff' (1x2 cell): skipped"));
    assert_true(has_note(&rec, "variable 'SHORT' (45 samples, the time vector 'time' has 50)"));
    ingest_recording_release(&rec);

    /* The gear file names the time, or gives a rate instead. */
    matvar_t *v2[] = {channel_vec("A", 0, N, 0), time_vec("TIME_S", N, 50.0, 0),
                      time_vec("time", N, 10.0, 0)};
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    opt.time_name = "TIME_S";
    assert_int_equal(write_and_read(dir, "t.mat", v73, v2, 3, &opt, &rec, err), SHIMMY_OK);
    assert_int_equal(rec.n_channels, 2); /* A and time */
    assert_string_equal(rec.timebases[get(&rec, "A")->timebase].source, "TIME_S");
    assert_close(rec.timebases[0].rate_hz, 50.0, 1e-9, 0);
    ingest_recording_release(&rec);
    char *path = tmu_path(dir, "t.mat");
    opt.time_name = "TIME";
    assert_int_equal(ingest_read_mat(path, &opt, &rec, err, sizeof err), SHIMMY_ERR_NOT_FOUND);
    assert_non_null(strstr(err, "time variable 'TIME' not found (variables: "));
    assert_non_null(strstr(err, "TIME_S (double 50x1)"));
    opt.time_name = NULL;
    opt.rate_hz = 2048.0;
    opt.start_s = 1.0;
    assert_int_equal(ingest_read_mat(path, &opt, &rec, err, sizeof err), SHIMMY_OK);
    assert_int_equal(rec.n_channels, 3); /* time vectors are channels now */
    assert_int_equal(rec.n_timebases, 1);
    assert_null(rec.timebases[0].t_s);
    assert_string_equal(rec.timebases[0].source, "rate");
    assert_true(tmu_same(ingest_channel_time(&rec, get(&rec, "A"), 2048), 2.0));
    ingest_recording_release(&rec);
    free(path);

    /* No time at all: indices, with a note; a used name that is skipped is
     * an error. */
    matvar_t *v3[] = {channel_vec("A", 0, N, 0),
                      Mat_VarCreate("Z", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, zd, &z, MAT_F_COMPLEX)};
    assert_int_equal(write_and_read(dir, "i.mat", v73, v3, 2, NULL, &rec, err), SHIMMY_OK);
    assert_string_equal(rec.timebases[0].source, "index");
    assert_true(rec.timebases[0].rate_hz == 0.0);
    assert_true(has_note(&rec, "samples are indexed, rate unknown"));
    ingest_recording_release(&rec);
    path = tmu_path(dir, "i.mat");
    const char *used[] = {"Z"};
    ingest_read_options_init(&opt);
    opt.used_names = used;
    opt.n_used_names = 1;
    assert_int_equal(ingest_read_mat(path, &opt, &rec, err, sizeof err),
                     SHIMMY_ERR_UNSUPPORTED);
    assert_non_null(strstr(err, "variable 'Z' (1x2 complex) cannot be read as channel 'Z'"));
    free(path);
    test_support_rmtree(dir);
}

static void vectors_with_time_v5(void **state)
{
    (void)state;
    vectors_with_time(0);
}

static void vectors_with_time_v73(void **state)
{
    (void)state;
    vectors_with_time(1);
}

/* ------------------------------------------------ matrix + names -- */

static void matrix_with_names(int v73)
{
    char *dir = test_support_tmpdir();
    char err[SHIMMY_ERRLEN];
    double data[3 * N], rows[3 * N];
    for (size_t i = 0; i < N; i++)
        for (int c = 0; c < 3; c++) {
            data[i + (size_t)c * N] = sample(c, i); /* samples x channels */
            rows[(size_t)c + 3 * i] = sample(c + 3, i); /* channels x samples */
        }
    const char *names[] = {"ACC X", "ACC-Y", "Wheel speed"};
    const char *units[] = {"g", "m/s^2", "rpm"};
    matvar_t *vars[] = {time_vec("t", N, 256.0, 0.0), tmu_double("data", N, 3, data),
                        tmu_cellstr("names", names, 3), tmu_cellstr("units", units, 3)};
    ingest_recording rec;
    assert_int_equal(write_and_read(dir, "m.mat", v73, vars, 4, NULL, &rec, err), SHIMMY_OK);
    assert_int_equal(rec.n_channels, 3);
    for (int c = 0; c < 3; c++) {
        assert_string_equal(rec.channels[c].name, names[c]);
        assert_string_equal(rec.channels[c].unit, units[c]);
        expect_samples(&rec.channels[c], c, N);
    }
    assert_string_equal(rec.timebases[0].source, "t");
    ingest_recording_release(&rec);

    /* Channels x samples with a char-matrix of labels and a rate. */
    const char *labels[] = {"P1", "P22", "P333"};
    matvar_t *v2[] = {tmu_double("X", 3, N, rows), tmu_charmat("labels", labels, 3),
                      scalar("fs", 1000.0), scalar("t0", -0.5)};
    assert_int_equal(write_and_read(dir, "r.mat", v73, v2, 4, NULL, &rec, err), SHIMMY_OK);
    assert_int_equal(rec.n_channels, 3);
    for (int c = 0; c < 3; c++) {
        assert_string_equal(rec.channels[c].name, labels[c]);
        expect_samples(&rec.channels[c], c + 3, N);
    }
    assert_null(rec.timebases[0].t_s);
    assert_true(rec.timebases[0].rate_hz == 1000.0);
    assert_true(rec.timebases[0].t0_s == -0.5);
    assert_string_equal(rec.timebases[0].source, "fs");
    ingest_recording_release(&rec);

    /* Without names: columns named M_1.., with a note. */
    matvar_t *v3[] = {tmu_double("M", N, 3, data), time_vec("time", N, 10.0, 0.0)};
    assert_int_equal(write_and_read(dir, "n.mat", v73, v3, 2, NULL, &rec, err), SHIMMY_OK);
    assert_int_equal(rec.n_channels, 3);
    assert_string_equal(rec.channels[2].name, "M_3");
    expect_samples(&rec.channels[2], 2, N);
    assert_true(has_note(&rec, "matrix 'M' (50x3) has no channel names"));
    ingest_recording_release(&rec);
    test_support_rmtree(dir);
}

static void matrix_with_names_v5(void **state)
{
    (void)state;
    matrix_with_names(0);
}

static void matrix_with_names_v73(void **state)
{
    (void)state;
    matrix_with_names(1);
}

/* --------------------------------------- one struct per channel -- */

static matvar_t *struct_array2(const char *name, const char *const *fields, size_t nf,
                               matvar_t **values /* nf x 2, element-major */)
{
    const char *f[8] = {0};
    for (size_t i = 0; i < nf; i++)
        f[i] = fields[i];
    size_t dims[2] = {1, 2};
    matvar_t *s = Mat_VarCreateStruct2(name, 2, dims, f);
    for (size_t e = 0; e < 2; e++)
        for (size_t i = 0; i < nf; i++)
            Mat_VarSetStructFieldByIndex(s, i, e, values[e * nf + i]);
    return s;
}

static void struct_per_channel(int v73)
{
    char *dir = test_support_tmpdir();
    char err[SHIMMY_ERRLEN];
    const char *f1[] = {"data", "fs", "unit"};
    matvar_t *a1[] = {channel_vec("data", 0, N, 0), scalar("fs", 200.0), tmu_char("unit", "g")};
    const char *f2[] = {"values", "rate", "t0", "units"};
    matvar_t *a2[] = {channel_vec("values", 1, N / 2, 1), scalar("rate", 10.0),
                      scalar("t0", 1.5), tmu_char("units", "kt")};
    const char *f3[] = {"data", "time", "unit"};
    matvar_t *a3[] = {channel_vec("data", 2, N, 0), time_vec("time", N, 64.0, 3.0),
                      tmu_char("unit", "deg")};
    const char *f4[] = {"name", "data", "fs"};
    matvar_t *a4[] = {tmu_char("name", "LEFT"), channel_vec("data", 3, N, 0), scalar("fs", 200.0),
                      tmu_char("name", "RIGHT"), channel_vec("data", 4, N, 0), scalar("fs", 200.0)};
    matvar_t *vars[] = {tmu_struct("acc", f1, a1, 3), tmu_struct("speed", f2, a2, 4),
                        tmu_struct("yaw", f3, a3, 3), struct_array2("wheel", f4, 3, a4)};
    ingest_recording rec;
    assert_int_equal(write_and_read(dir, "s.mat", v73, vars, 4, NULL, &rec, err), SHIMMY_OK);
    assert_int_equal(rec.n_channels, 5);
    const ingest_channel *acc = get(&rec, "acc"), *spd = get(&rec, "speed"),
                         *yaw = get(&rec, "yaw"), *left = get(&rec, "LEFT"),
                         *right = get(&rec, "RIGHT");
    expect_samples(acc, 0, N);
    expect_samples(spd, 1, N / 2);
    expect_samples(yaw, 2, N);
    expect_samples(left, 3, N);
    expect_samples(right, 4, N);
    assert_string_equal(acc->unit, "g");
    assert_string_equal(spd->unit, "kt");
    assert_string_equal(yaw->unit, "deg");
    /* Three time bases: 200 Hz (shared), 10 Hz from 1.5 s, explicit. */
    assert_int_equal(rec.n_timebases, 3);
    assert_int_equal(acc->timebase, left->timebase);
    assert_int_equal(left->timebase, right->timebase);
    const ingest_timebase *ta = &rec.timebases[acc->timebase];
    const ingest_timebase *ts = &rec.timebases[spd->timebase];
    const ingest_timebase *ty = &rec.timebases[yaw->timebase];
    assert_true(ta->rate_hz == 200.0 && ta->t_s == NULL);
    assert_string_equal(ta->source, "acc.fs");
    assert_true(ts->rate_hz == 10.0 && ts->t0_s == 1.5 && ts->n == N / 2);
    assert_non_null(ty->t_s);
    assert_string_equal(ty->source, "yaw.time");
    assert_close(ty->rate_hz, 64.0, 1e-9, 0);
    assert_true(tmu_same(ingest_channel_time(&rec, spd, 3), 1.8));
    ingest_recording_release(&rec);
    test_support_rmtree(dir);
}

static void struct_per_channel_v5(void **state)
{
    (void)state;
    struct_per_channel(0);
}

static void struct_per_channel_v73(void **state)
{
    (void)state;
    struct_per_channel(1);
}

/* ---------------------- struct of channels, FieldTrip-style data -- */

static void struct_of_channels(int v73)
{
    char *dir = test_support_tmpdir();
    char err[SHIMMY_ERRLEN];
    /* rec.time, rec.ACC_X, rec.ACC_Y, rec.units.ACC_Y */
    const char *uf[] = {"ACC_Y"};
    matvar_t *uv[] = {tmu_char(NULL, "m/s^2")};
    const char *rf[] = {"time", "ACC_X", "ACC_Y", "units", "note"};
    matvar_t *rv[] = {time_vec("time", N, 500.0, 0.0), channel_vec("ACC_X", 0, N, 0),
                      channel_vec("ACC_Y", 1, N, 1), tmu_struct("units", uf, uv, 1),
                      tmu_char("note", "ok")};
    /* data.label, data.trial{1,2}, data.time{1,2}, data.fsample, data.sampleinfo;
     * cfg.crop: settings, not channels */
    double tr1[2 * N], tr2[2 * N], t1[N], t2[N], info[2] = {1, 50}, crop[2] = {0, 1};
    for (size_t i = 0; i < N; i++) {
        for (int c = 0; c < 2; c++) {
            tr1[(size_t)c + 2 * i] = sample(c + 5, i);
            tr2[(size_t)c + 2 * i] = sample(c + 7, i);
        }
        t1[i] = (double)i / 250.0;
        t2[i] = 10.0 + (double)i / 250.0;
    }
    const char *labels[] = {"MEG1", "MEG2"};
    matvar_t *trials[] = {tmu_double(NULL, 2, N, tr1), tmu_double(NULL, 2, N, tr2)};
    matvar_t *times[] = {tmu_double(NULL, 1, N, t1), tmu_double(NULL, 1, N, t2)};
    const char *df[] = {"label", "trial", "time", "fsample", "sampleinfo"};
    matvar_t *dv[] = {tmu_cellstr("label", labels, 2), tmu_cell("trial", trials, 2),
                      tmu_cell("time", times, 2), scalar("fsample", 250.0),
                      tmu_double("sampleinfo", 1, 2, info)};
    const char *cf[] = {"crop"};
    matvar_t *cv[] = {tmu_double("crop", 1, 2, crop)};
    matvar_t *vars[] = {tmu_struct("rec", rf, rv, 5), tmu_struct("data", df, dv, 5),
                        tmu_struct("cfg", cf, cv, 1)};
    ingest_recording rec;
    assert_int_equal(write_and_read(dir, "f.mat", v73, vars, 3, NULL, &rec, err), SHIMMY_OK);
    assert_int_equal(rec.n_channels, 6);
    expect_samples(get(&rec, "ACC_X"), 0, N);
    expect_samples(get(&rec, "ACC_Y"), 1, N);
    assert_string_equal(get(&rec, "ACC_Y")->unit, "m/s^2");
    assert_string_equal(rec.timebases[get(&rec, "ACC_X")->timebase].source, "rec.time");
    expect_samples(get(&rec, "MEG1"), 5, N);
    expect_samples(get(&rec, "MEG2"), 6, N);
    expect_samples(get(&rec, "MEG1_trial2"), 7, N);
    expect_samples(get(&rec, "MEG2_trial2"), 8, N);
    const ingest_channel *m2 = get(&rec, "MEG2_trial2");
    assert_string_equal(rec.timebases[m2->timebase].source, "data.time{2}");
    assert_true(tmu_same(ingest_channel_time(&rec, m2, 5), t2[5]));
    assert_close(rec.timebases[m2->timebase].rate_hz, 250.0, 1e-9, 0);
    assert_true(has_note(&rec, "'data.trial' holds 2 trials"));
    assert_true(has_note(&rec, "variable 'data.sampleinfo' (2 samples"));
    assert_true(has_note(&rec, "struct 'cfg': 1 numeric field(s) not read as channels"));
    ingest_recording_release(&rec);
    test_support_rmtree(dir);
}

static void struct_of_channels_v5(void **state)
{
    (void)state;
    struct_of_channels(0);
}

static void struct_of_channels_v73(void **state)
{
    (void)state;
    struct_of_channels(1);
}

/* Files with arrays of 4 MiB or more are read header first, numeric data
 * straight into huge-page buffers, the rest by name (mat_file.c): the same
 * recording as any other file. */
static void large_arrays(int v73)
{
    enum { BIG = 600000 };
    char *dir = test_support_tmpdir();
    char err[SHIMMY_ERRLEN];
    double *t = malloc(BIG * sizeof *t), *x = malloc(BIG * sizeof *x);
    int16_t *k = malloc(BIG * sizeof *k);
    float *y = malloc(BIG * sizeof *y);
    for (size_t i = 0; i < BIG; i++) {
        t[i] = (double)i / 4096.0;
        x[i] = sin(1e-3 * (double)i);
        k[i] = (int16_t)(i % 65536 - 32768);
        y[i] = (float)cos(1e-3 * (double)i);
    }
    const char *uf[] = {"X"};
    matvar_t *uv[] = {tmu_char(NULL, "g")};
    const char *sf[] = {"data", "fs"};
    matvar_t *sv[] = {channel_vec("data", 2, N, 0), scalar("fs", 8.0)};
    matvar_t *stuff[] = {scalar(NULL, 1)};
    matvar_t *vars[] = {tmu_char("source", "test"), tmu_double("time", BIG, 1, t),
                        tmu_struct("units", uf, uv, 1),
                        tmu_typed("K", MAT_C_INT16, MAT_T_INT16, 1, BIG, k),
                        tmu_double("X", BIG, 1, x), tmu_cell("c", stuff, 1),
                        tmu_typed("Y", MAT_C_SINGLE, MAT_T_SINGLE, BIG, 1, y),
                        tmu_struct("slow", sf, sv, 2)};
    ingest_recording rec;
    assert_int_equal(write_and_read(dir, "big.mat", v73, vars, 8, NULL, &rec, err), SHIMMY_OK);
    assert_int_equal(rec.n_channels, 4);
    assert_string_equal(rec.channels[0].name, "X");
    assert_string_equal(rec.channels[0].unit, "g");
    const ingest_channel *cx = get(&rec, "X"), *ck = get(&rec, "K"), *cy = get(&rec, "Y");
    for (size_t i = 0; i < BIG; i++) {
        assert_true(tmu_same(cx->samples[i], x[i]));
        assert_true(tmu_same(ck->samples[i], (double)k[i]));
        assert_true(tmu_same(cy->samples[i], (double)y[i]));
        assert_true(tmu_same(ingest_channel_time(&rec, cx, i), t[i]));
    }
    expect_samples(get(&rec, "slow"), 2, N);
    assert_true(rec.timebases[get(&rec, "slow")->timebase].rate_hz == 8.0);
    assert_non_null(strstr(rec.format_detail, "source: test"));
    assert_true(has_note(&rec, "variable 'c' (1x1 cell): skipped"));
    ingest_recording_release(&rec);
    free(t);
    free(x);
    free(k);
    free(y);
    test_support_rmtree(dir);
}

static void large_arrays_v5(void **state)
{
    (void)state;
    large_arrays(0);
}

static void large_arrays_v73(void **state)
{
    (void)state;
    large_arrays(1);
}

/* A file with nothing a recording can use. */
static void no_channels_is_an_error(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    ingest_recording rec;
    ingest_recording_init(&rec);
    assert_int_equal(ingest_read_mat(DATA_DIR "/matjl_v6_simple.mat", NULL, &rec, err,
                                     sizeof err), SHIMMY_ERR_NOT_FOUND);
    assert_non_null(strstr(err, "matjl_v6_simple.mat: no channels found"));
    assert_non_null(strstr(err, "int8 (int8 1x1)"));
}

/* ------------------------------------------------ real recordings -- */

static void fieldtrip_recording(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    ingest_recording rec;
    ingest_recording_init(&rec);
    assert_int_equal(ingest_read_mat(DATA_DIR "/pymatreader_bti_raw_v7.mat", NULL, &rec, err,
                                     sizeof err), SHIMMY_OK);
    assert_int_equal(rec.n_channels, 191);
    assert_int_equal(rec.n_timebases, 1);
    assert_int_equal(rec.timebases[0].n, 1018);
    assert_string_equal(rec.timebases[0].source, "data.time{1}");
    assert_non_null(strstr(rec.format_detail, "MAT v5, little-endian, compressed"));
    /* Oracle: loadmat's data.trial{1} (191x1018, column-major: the first
     * values are sample 1 of channels 1..6) and data.fsample. */
    json_error_t je;
    json_t *g = json_load_file("tests/golden/mat/pymatreader_bti_raw_v7.json", 0, &je);
    assert_non_null(g);
    const json_t *trial = tmu_dump_array(g, "data.trial{1}");
    const json_t *fs = tmu_dump_array(g, "data.fsample");
    assert_non_null(trial);
    assert_non_null(fs);
    const json_t *head = json_object_get(trial, "head");
    for (size_t k = 0; k < json_array_size(head); k++)
        assert_true(tmu_same(rec.channels[k].samples[0], tmu_json_num(json_array_get(head, k))));
    double fsample = tmu_json_num(json_array_get(json_object_get(fs, "values"), 0));
    assert_close(rec.timebases[0].rate_hz, fsample, 1e-6, 0);
    const char *label0 = json_string_value(json_object_get(json_object_get(g, "text"),
                                                           "data.label{1}"));
    assert_non_null(label0);
    assert_string_equal(rec.channels[0].name, label0);
    json_decref(g);
    ingest_recording_release(&rec);
}

static void scipy_written_recordings(void **state)
{
    (void)state;
    static const char *files[] = {"savemat_recording_v5.mat", "savemat_recording_v7.mat",
                                  "savemat_recording_v4.mat"};
    for (size_t f = 0; f < 3; f++) {
        char *p = tmu_path(DATA_DIR, files[f]);
        char err[SHIMMY_ERRLEN];
        ingest_recording rec;
        ingest_recording_init(&rec);
        assert_int_equal(ingest_read_mat(p, NULL, &rec, err, sizeof err), SHIMMY_OK);
        assert_int_equal(rec.n_channels, 3);
        assert_int_equal(rec.n_timebases, 1);
        assert_close(rec.timebases[0].rate_hz, 512.0, 1e-9, 0);
        const ingest_channel *acc = get(&rec, "ACC_JD_Y"), *cnt = get(&rec, "COUNTS");
        assert_int_equal(ingest_channel_length(&rec, get(&rec, "PSI")), 200);
        assert_true(tmu_same(cnt->samples[0], -100.0));
        assert_true(tmu_same(cnt->samples[199], 99.0));
        assert_true(tmu_same(ingest_channel_time(&rec, acc, 3), 3.0 / 512.0));
        assert_string_equal(acc->unit, f < 2 ? "g" : "");
        ingest_recording_release(&rec);
        free(p);
    }
}

int test_ingest_mat_layouts(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(vectors_with_time_v5),
        cmocka_unit_test(vectors_with_time_v73),
        cmocka_unit_test(matrix_with_names_v5),
        cmocka_unit_test(matrix_with_names_v73),
        cmocka_unit_test(struct_per_channel_v5),
        cmocka_unit_test(struct_per_channel_v73),
        cmocka_unit_test(struct_of_channels_v5),
        cmocka_unit_test(struct_of_channels_v73),
        cmocka_unit_test(large_arrays_v5),
        cmocka_unit_test(large_arrays_v73),
        cmocka_unit_test(no_channels_is_an_error),
        cmocka_unit_test(fieldtrip_recording),
        cmocka_unit_test(scipy_written_recordings),
    };
    return cmocka_run_group_tests_name("ingest/mat layouts", tests, NULL, NULL);
}
