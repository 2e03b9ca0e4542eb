/*
 * Tests of the range reading (ingest_load_range, ingest_probe_span in
 * ingest/survey.h): on every recording form of the repository (the flight
 * recordings in CSV, MAT v5 and v7.3 with their gear files, the real MAT
 * and CSV files of tests/data) and ranges at the start, the middle, the
 * end, beyond the end, open at either end, empty and reversed, the result
 * must equal ingest_load followed by ingest_recording_crop bit for bit
 * (samples, flags, time bases with every fitted field, notes, events,
 * units, parts) and fail with the same message where that fails; the probe
 * must give the span of the whole load's longest base. The oracle is the
 * whole reading itself, which the other tests check against SciPy and the
 * truth files. Where the MAT reading must go by rows (the flight
 * recordings), that it did is checked too, so the range path is the one
 * compared; the time bases kept between readings of one file (fresh files
 * are not kept) are compared so as well.
 */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "common/numeric.h"
#include "ingest/mat_internal.h"
#include "ingest/range_internal.h"
#include "ingest/survey.h"
#include "tests/ingest/test_mat_util.h"
#include "tests/support/test_support.h"

static int same_double(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static int same_str(const char *a, const char *b)
{
    if (a == NULL || b == NULL)
        return a == b;
    return strcmp(a, b) == 0;
}

/* 0 when a and b are the same recording; else prints the first difference. */
static int compare(const char *what, const ingest_recording *a, const ingest_recording *b)
{
#define DIFF(...)                                                                          \
    do {                                                                                   \
        fprintf(stderr, "%s: ", what);                                                     \
        fprintf(stderr, __VA_ARGS__);                                                      \
        fprintf(stderr, "\n");                                                             \
        return 1;                                                                          \
    } while (0)
    if (!same_str(a->source_path, b->source_path) || a->format != b->format ||
        !same_str(a->format_detail, b->format_detail))
        DIFF("source or format");
    if (a->n_timebases != b->n_timebases)
        DIFF("%zu vs %zu time bases", a->n_timebases, b->n_timebases);
    for (size_t i = 0; i < a->n_timebases; i++) {
        const ingest_timebase *x = &a->timebases[i], *y = &b->timebases[i];
        if (x->n != y->n || !same_double(x->rate_hz, y->rate_hz) ||
            !same_double(x->t0_s, y->t0_s) || !same_str(x->source, y->source) ||
            x->fitted != y->fitted || !same_double(x->res_quantum_s, y->res_quantum_s) ||
            x->res_digits != y->res_digits || !same_double(x->res_unit_s, y->res_unit_s) ||
            !same_double(x->resolution_s, y->resolution_s) ||
            !same_double(x->residual_s, y->residual_s) ||
            !same_double(x->residual_rms_s, y->residual_rms_s) || x->n_gaps != y->n_gaps ||
            x->n_inserted != y->n_inserted || !same_double(x->first_gap_s, y->first_gap_s) ||
            !same_double(x->largest_gap_s, y->largest_gap_s) || x->jittered != y->jittered ||
            x->unit_assumed != y->unit_assumed || x->origin != y->origin ||
            !same_double(x->origin_s, y->origin_s) || (x->t_s == NULL) != (y->t_s == NULL))
            DIFF("time base %zu: n %zu/%zu rate %.17g/%.17g t0 %.17g/%.17g", i, x->n, y->n,
                 x->rate_hz, y->rate_hz, x->t0_s, y->t0_s);
        if (x->t_s != NULL && memcmp(x->t_s, y->t_s, x->n * sizeof *x->t_s) != 0)
            DIFF("time base %zu: times differ", i);
    }
    if (a->n_channels != b->n_channels)
        DIFF("%zu vs %zu channels", a->n_channels, b->n_channels);
    for (size_t c = 0; c < a->n_channels; c++) {
        const ingest_channel *x = &a->channels[c], *y = &b->channels[c];
        if (!same_str(x->name, y->name) || !same_str(x->unit_file, y->unit_file) ||
            !same_str(x->unit, y->unit) || x->converted != y->converted ||
            x->timebase != y->timebase || x->nan_count != y->nan_count ||
            (x->flags == NULL) != (y->flags == NULL))
            DIFF("channel %zu ('%s' / '%s')", c, x->name, y->name);
        size_t n = a->timebases[x->timebase].n;
        if (memcmp(x->samples, y->samples, n * sizeof *x->samples) != 0)
            DIFF("channel '%s': samples differ", x->name);
        if (x->flags != NULL && memcmp(x->flags, y->flags, n) != 0)
            DIFF("channel '%s': flags differ", x->name);
    }
    if (a->n_notes != b->n_notes)
        DIFF("%zu vs %zu notes", a->n_notes, b->n_notes);
    for (size_t i = 0; i < a->n_notes; i++)
        if (!same_str(a->notes[i], b->notes[i]))
            DIFF("note %zu: '%s' / '%s'", i, a->notes[i], b->notes[i]);
    if (a->notes_lost != b->notes_lost || a->n_events != b->n_events)
        DIFF("%zu vs %zu events", a->n_events, b->n_events);
    for (size_t i = 0; i < a->n_events; i++) {
        const ingest_event *x = &a->events[i], *y = &b->events[i];
        if (!same_str(x->label, y->label) || !same_str(x->source, y->source) ||
            x->timebase != y->timebase || !same_double(x->t_s, y->t_s) || x->line != y->line)
            DIFF("event %zu", i);
    }
    if (a->n_parts != b->n_parts)
        DIFF("%zu vs %zu parts", a->n_parts, b->n_parts);
    for (size_t i = 0; i < a->n_parts; i++) {
        const ingest_part *x = &a->parts[i], *y = &b->parts[i];
        if (!same_str(x->path, y->path) || x->format != y->format ||
            !same_str(x->channels, y->channels) || x->n != y->n ||
            !same_double(x->rate_hz, y->rate_hz) || !same_double(x->t_first_s, y->t_first_s) ||
            !same_double(x->t_last_s, y->t_last_s) || x->rows_before != y->rows_before)
            DIFF("part %zu", i);
    }
    return 0;
#undef DIFF
}

/* ingest_load_range against ingest_load + crop for one range; returns the
 * number of differences (printed). */
static int check_range(const char *rec_path, const char *gear_path, double from, double to)
{
    char what[600], e1[SHIMMY_ERRLEN] = "", e2[SHIMMY_ERRLEN] = "";
    snprintf(what, sizeof what, "%s (%s) from %.17g to %.17g", rec_path,
             gear_path ? gear_path : "no gear", from, to);
    ingest_gear g1, g2;
    ingest_recording r1, r2;
    ingest_gear_init(&g1);
    ingest_gear_init(&g2);
    ingest_recording_init(&r1);
    ingest_recording_init(&r2);
    shimmy_status s1 = ingest_load(rec_path, gear_path, &g1, &r1, e1, sizeof e1);
    if (s1 == SHIMMY_OK && (!isnan(from) || !isnan(to)))
        s1 = ingest_recording_crop(&r1, from, to, e1, sizeof e1);
    shimmy_status s2 = ingest_load_range(rec_path, gear_path, from, to, &g2, &r2, e2, sizeof e2);
    int bad = 0;
    if (s1 != s2 || (s1 != SHIMMY_OK && strcmp(e1, e2) != 0)) {
        fprintf(stderr, "%s: status %d '%s' vs %d '%s'\n", what, (int)s1, e1, (int)s2, e2);
        bad = 1;
    } else if (s1 == SHIMMY_OK) {
        bad = compare(what, &r1, &r2);
    }
    ingest_recording_release(&r1);
    ingest_recording_release(&r2);
    ingest_gear_release(&g1);
    ingest_gear_release(&g2);
    return bad;
}

/* The probe against the whole load's longest base; the ranges of check_range
 * over that span. Returns the number of differences. */
static int check_file(const char *rec_path, const char *gear_path)
{
    ingest_gear g;
    ingest_recording r;
    ingest_gear_init(&g);
    ingest_recording_init(&r);
    char err[SHIMMY_ERRLEN] = "", perr[SHIMMY_ERRLEN] = "";
    shimmy_status st = ingest_load(rec_path, gear_path, &g, &r, err, sizeof err);
    ingest_span sp;
    shimmy_status ps = ingest_probe_span(rec_path, gear_path, &sp, perr, sizeof perr);
    int bad = 0;
    double t0 = 0.0, t1 = 1.0;
    if (st == SHIMMY_OK && r.n_timebases == 0) {
        st = SHIMMY_ERR_FORMAT;
        snprintf(err, sizeof err, "%s: no samples", rec_path);
    }
    if (st != ps || (st != SHIMMY_OK && strcmp(err, perr) != 0)) {
        fprintf(stderr, "%s: probe status %d '%s', load %d '%s'\n", rec_path, (int)ps, perr,
                (int)st, err);
        bad++;
    } else if (st == SHIMMY_OK) {
        size_t best = 0;
        for (size_t b = 1; b < r.n_timebases; b++)
            if (r.timebases[b].n > r.timebases[best].n)
                best = b;
        const ingest_timebase *tb = &r.timebases[best];
        t0 = tb->t_s ? tb->t_s[0] : tb->t0_s;
        t1 = tb->t_s                ? tb->t_s[tb->n - 1]
             : tb->rate_hz > 0      ? tb->t0_s + (double)(tb->n - 1) / tb->rate_hz
                                    : (double)(tb->n - 1);
        if (sp.n_samples != tb->n || !same_double(sp.rate_hz, tb->rate_hz) ||
            !same_double(sp.t_first_s, t0) || !same_double(sp.t_last_s, t1)) {
            fprintf(stderr, "%s: probe %zu samples %.17g Hz %.17g-%.17g s, load %zu %.17g Hz "
                    "%.17g-%.17g s\n", rec_path, sp.n_samples, sp.rate_hz, sp.t_first_s,
                    sp.t_last_s, tb->n, tb->rate_hz, t0, t1);
            bad++;
        }
    }
    ingest_recording_release(&r);
    ingest_gear_release(&g);
    double d = t1 - t0;
    if (!(d > 0))
        d = 1.0;
    const double ranges[][2] = {
        {t0, t0 + 0.25 * d},                  /* the start */
        {t0 - 5.0, t0 + 0.1 * d},             /* from before the start */
        {t0 + 0.3 * d, t0 + 0.6 * d},         /* the middle */
        {t0 + 0.7 * d, t1},                   /* the end */
        {t0 + 0.8 * d, t1 + 10.0},            /* beyond the end */
        {NAN, t0 + 0.5 * d},                  /* open start */
        {t0 + 0.5 * d, NAN},                  /* open end */
        {t0 + 0.4 * d, t0 + 0.4 * d + 1e-9},  /* inside one interval: too few */
        {t1 + 1.0, t1 + 2.0},                 /* after the record */
        {t0 - 2.0, t0 - 1.0},                 /* before it */
        {t0 + 0.6 * d, t0 + 0.3 * d},         /* reversed */
        {t0 + 0.5 * d, t0 + 0.5 * d},         /* empty */
        {NAN, NAN},                           /* none */
    };
    for (size_t i = 0; i < sizeof ranges / sizeof ranges[0]; i++)
        bad += check_range(rec_path, gear_path, ranges[i][0], ranges[i][1]);
    return bad;
}

/* 1 when the range reading of path (with gear_path) went by rows. */
static int read_by_rows(const char *rec_path, const char *gear_path)
{
    ingest_gear g;
    ingest_gear_init(&g);
    char err[SHIMMY_ERRLEN];
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    if (gear_path != NULL) {
        assert_int_equal(ingest_gear_read(gear_path, &g, err, sizeof err), SHIMMY_OK);
        ingest_gear_read_options(&g, &opt);
    }
    ingest_span sp;
    if (ingest_probe_span(rec_path, gear_path, &sp, err, sizeof err) != SHIMMY_OK) {
        fprintf(stderr, "%s: %s\n", rec_path, err);
        ingest_gear_release(&g);
        return 0;
    }
    double d = sp.t_last_s - sp.t_first_s;
    ingest_range_req req = {.lo = sp.t_first_s + 0.25 * d, .hi = sp.t_first_s + 0.5 * d};
    ingest_recording r;
    ingest_recording_init(&r);
    assert_int_equal(ingest_read_range(rec_path, &opt, &req, &r, err, sizeof err), SHIMMY_OK);
    int rows = !req.fallback && r.n_timebases > 0;
    for (size_t b = 0; rows && b < r.n_timebases; b++)
        rows = r.timebases[b].t0_s >= req.lo && r.timebases[b].n > 0 &&
               r.timebases[b].n < sp.n_samples;
    if (!rows)
        fprintf(stderr, "%s: not read by rows\n", rec_path);
    ingest_range_req_release(&req);
    ingest_recording_release(&r);
    ingest_gear_release(&g);
    return rows;
}

static void flight_recordings(void **state)
{
    (void)state;
    static const char *const pairs[][2] = {
        {"testdata/flight228.csv", "testdata/flight228.gear"},
        {"testdata/flight228_v5.mat", "testdata/flight228_v5.gear"},
        {"testdata/flight228_v73.mat", "testdata/flight228_v73.gear"},
        {"testdata/flight228_v5.mat", NULL},
        {"testdata/flight228_v73.mat", NULL},
        {"testdata/flight228.csv", NULL},
    };
    int bad = 0;
    size_t hits = ingest_range_cache_hits();
    for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++)
        bad += check_file(pairs[i][0], pairs[i][1]);
    assert_int_equal(bad, 0);
    /* the files of the repository are old enough to be kept: the later
     * ranges came from the kept time bases (and equalled the whole load) */
    assert_true(ingest_range_cache_hits() > hits);
    assert_true(read_by_rows("testdata/flight228_v5.mat", "testdata/flight228_v5.gear"));
    /* the gear file giving a rate instead of the time vector (which is
     * then a channel, read by rows too) */
    char *dir = test_support_tmpdir();
    char gp[1024], line[512];
    snprintf(gp, sizeof gp, "%s/rate.gear", dir);
    FILE *in = fopen("testdata/flight228_v5.gear", "r"), *out = fopen(gp, "w");
    assert_non_null(in);
    assert_non_null(out);
    while (fgets(line, sizeof line, in) != NULL)
        fputs(strcmp(line, "time = time\n") == 0 ? "rate = 1024\nstart = 9.5\n" : line, out);
    fclose(in);
    assert_int_equal(fclose(out), 0);
    assert_int_equal(check_file("testdata/flight228_v5.mat", gp), 0);
    assert_true(read_by_rows("testdata/flight228_v5.mat", gp));
    test_support_rmtree(dir);
    assert_true(read_by_rows("testdata/flight228_v73.mat", "testdata/flight228_v73.gear"));
}

/* Every file of a folder of tests/data (recursively one level), no gear
 * file: good and bad files, their errors must be the whole reading's. */
static int check_folder(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int bad = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' || strstr(e->d_name, ".md") != NULL)
            continue;
        char p[1024];
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        DIR *sub = opendir(p);
        if (sub != NULL) {
            closedir(sub);
            continue;
        }
        bad += check_file(p, NULL);
    }
    closedir(d);
    return bad;
}

static void real_mat_files(void **state)
{
    (void)state;
    assert_int_equal(check_folder("tests/data/mat"), 0);
    /* a real file read by rows (MATLAB v5, v7 compressed: savemat's layout) */
    assert_true(read_by_rows("tests/data/mat/savemat_recording_v5.mat", NULL) ||
                read_by_rows("tests/data/mat/savemat_recording_v7.mat", NULL));
}

static void real_csv_files(void **state)
{
    (void)state;
    assert_int_equal(check_folder("tests/data/csv"), 0);
}

/* ingest_median_interval (the regularising's median without a copy of the
 * intervals) against shimmy_select_kth on a copy, on times as files hold
 * them: uniform, rounded to few decimals (many equal intervals), with gaps,
 * jittered, decreasing, of both signs and huge magnitudes. */
static void median_interval_is_select_kth(void **state)
{
    (void)state;
    unsigned long long x = 88172645463325252ULL;
    int bad = 0;
    for (int form = 0; form < 7; form++)
        for (size_t n = 2; n < 3000; n = n * 3 + 1) {
            double *t = malloc(n * sizeof *t), *d = malloc(n * sizeof *d);
            assert_non_null(t);
            assert_non_null(d);
            for (size_t i = 0; i < n; i++) {
                x ^= x << 13, x ^= x >> 7, x ^= x << 17;
                double u = (double)(x >> 11) / 9007199254740992.0; /* [0, 1) */
                double ti = (double)i / 1024.0;
                switch (form) {
                case 0: t[i] = 10.0 + ti; break;
                case 1: t[i] = round((1e4 + ti) * 1e4) / 1e4; break;
                case 2: t[i] = ti + (i > n / 2 ? 3.0 : 0.0) + (i % 97 == 0 ? 0.5 : 0.0); break;
                case 3: t[i] = ti + 1e-4 * (u - 0.5); break;
                case 4: t[i] = -ti * (1.0 + u); break;
                case 5: t[i] = (u - 0.5) * 1e300; break;
                default: t[i] = i % 3 == 0 ? 0.0 : -0.0 + (double)(i / 5); break;
                }
            }
            for (size_t i = 0; i + 1 < n; i++)
                d[i] = t[i + 1] - t[i];
            double want = shimmy_select_kth(d, n - 1, (n - 1) / 2);
            int oom = 1;
            double got = ingest_median_interval(t, n, &oom);
            if (oom || !(got == want)) {
                fprintf(stderr, "form %d n %zu: median interval %.17g, select_kth %.17g\n",
                        form, n, got, want);
                bad++;
            }
            free(t);
            free(d);
        }
    assert_int_equal(bad, 0);
    int oom = 0;
    double one = 1.0;
    assert_true(isnan(ingest_median_interval(&one, 1, &oom)) && !oom);
}

/* ------------------------------------------------ MAT layouts by rows -- */

#define LN 600

static double lsample(int channel, size_t i)
{
    return channel * 10.0 + sin(0.05 * (double)i * (channel + 1)) + 1e-3 * (double)(i % 7);
}

static matvar_t *lvec(const char *name, int channel, int row)
{
    double x[LN];
    for (size_t i = 0; i < LN; i++)
        x[i] = lsample(channel, i);
    return row ? tmu_double(name, 1, LN, x) : tmu_double(name, LN, 1, x);
}

/* Times at 256 Hz from t0; form 1: a gap of 40 rows after row 300 (the
 * regularising fills it); form 2: jitter of 20 % of an interval (kept). */
static matvar_t *ltime(const char *name, double t0, int form)
{
    double t[LN];
    for (size_t i = 0; i < LN; i++) {
        t[i] = t0 + (double)(i + (form == 1 && i > 300 ? 40 : 0)) / 256.0;
        if (form == 2)
            t[i] += (i % 3 == 1 ? 0.2 : 0.0) / 256.0;
    }
    return tmu_double(name, LN, 1, t);
}

static matvar_t *lscalar(const char *name, double x)
{
    return tmu_double(name, 1, 1, &x);
}

/* Writes vars (freed) as v5 (numeric variables compressed or not) or v7.3.
 * (matio 1.5 writes compressed cells and char matrices that its own reader
 * and ingest_mat_check refuse: those stay uncompressed.) */
static void lwrite(const char *path, int version, int compress, matvar_t **vars, size_t n)
{
    mat_t *mat = Mat_CreateVer(path, NULL, version == 73 ? MAT_FT_MAT73 : MAT_FT_MAT5);
    assert_non_null(mat);
    for (size_t i = 0; i < n; i++) {
        assert_non_null(vars[i]);
        int z = compress && vars[i]->class_type != MAT_C_CELL &&
                vars[i]->class_type != MAT_C_CHAR;
        assert_int_equal(Mat_VarWrite(mat, vars[i], z ? MAT_COMPRESSION_ZLIB
                                                      : MAT_COMPRESSION_NONE),
                         0);
        Mat_VarFree(vars[i]);
    }
    assert_int_equal(Mat_Close(mat), 0);
}

/* Every layout of mat_reader.c's rules that holds channel vectors or
 * matrices, as v5, v7 (compressed) and v7.3: by range equal to the whole
 * load cropped, and read by rows; a time vector with a gap or with jitter
 * (which the regularising changes) too, read whole. */
static void mat_layouts_by_rows(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    int bad = 0;
    static const int forms[][2] = {{5, 0}, {5, 1}, {73, 0}};
    for (size_t f = 0; f < sizeof forms / sizeof forms[0]; f++) {
        int ver = forms[f][0], z = forms[f][1];
        char path[1024];
        /* A: vectors, a time vector, int16 and single channels, a units struct */
        short cnt[LN];
        float psi[LN];
        for (size_t i = 0; i < LN; i++) {
            cnt[i] = (short)(i * 37 % 2000 - 1000);
            psi[i] = (float)lsample(5, i);
        }
        const char *uf[] = {"ACC", "PSI"};
        matvar_t *uv[] = {tmu_char(NULL, "g"), tmu_char(NULL, "rad")};
        matvar_t *a[] = {ltime("time", 2.0, 0), lvec("ACC", 0, 0),
                         tmu_typed("PSI", MAT_C_SINGLE, MAT_T_SINGLE, 1, LN, psi),
                         tmu_typed("CNT", MAT_C_INT16, MAT_T_INT16, LN, 1, cnt),
                         tmu_struct("units", uf, uv, 2), tmu_char("source", "test")};
        snprintf(path, sizeof path, "%s/a%d%d.mat", dir, ver, z);
        lwrite(path, ver, z, a, 6);
        bad += check_file(path, NULL);
        bad += !read_by_rows(path, NULL);
        /* B: samples x channels with names; C: channels x samples with labels
         * and a rate; D: no names, the time's length */
        double m[3 * LN], mr[3 * LN];
        for (size_t i = 0; i < LN; i++)
            for (int c = 0; c < 3; c++) {
                m[i + (size_t)c * LN] = lsample(c, i);
                mr[(size_t)c + 3 * i] = lsample(c + 3, i);
            }
        const char *names[] = {"X", "Y Z", "W"}, *units[] = {"g", "m/s^2", "rpm"};
        matvar_t *b[] = {ltime("t", -1.0, 0), tmu_double("data", LN, 3, m),
                         tmu_cellstr("names", names, 3), tmu_cellstr("units", units, 3)};
        snprintf(path, sizeof path, "%s/b%d%d.mat", dir, ver, z);
        lwrite(path, ver, z, b, 4);
        bad += check_file(path, NULL) + !read_by_rows(path, NULL);
        const char *labels[] = {"P1", "P22", "P333"};
        matvar_t *c[] = {tmu_double("X", 3, LN, mr), tmu_charmat("labels", labels, 3),
                         lscalar("fs", 1000.0), lscalar("t0", -0.5)};
        snprintf(path, sizeof path, "%s/c%d%d.mat", dir, ver, z);
        lwrite(path, ver, z, c, 4);
        bad += check_file(path, NULL) + !read_by_rows(path, NULL);
        matvar_t *d[] = {tmu_double("M", LN, 3, m), ltime("time", 0.0, 0)};
        snprintf(path, sizeof path, "%s/d%d%d.mat", dir, ver, z);
        lwrite(path, ver, z, d, 2);
        bad += check_file(path, NULL) + !read_by_rows(path, NULL);
        /* E: one struct per channel (fields read whole, windows copied) */
        const char *ef[] = {"data", "fs", "unit"};
        matvar_t *ev[] = {lvec("data", 1, 0), lscalar("fs", 200.0), tmu_char("unit", "g")};
        matvar_t *e[] = {tmu_struct("acc", ef, ev, 3), lvec("OTHER", 2, 1), lscalar("fs", 200.0)};
        snprintf(path, sizeof path, "%s/e%d%d.mat", dir, ver, z);
        lwrite(path, ver, z, e, 3);
        bad += check_file(path, NULL) + !read_by_rows(path, NULL);
        /* F, G: a gap, jitter: read whole, the same */
        for (int form = 1; form <= 2; form++) {
            matvar_t *g[] = {ltime("time", 5.0, form), lvec("A", 0, 0), lvec("B", 1, 1)};
            snprintf(path, sizeof path, "%s/g%d%d%d.mat", dir, form, ver, z);
            lwrite(path, ver, z, g, 3);
            bad += check_file(path, NULL);
        }
    }
    test_support_rmtree(dir);
    assert_int_equal(bad, 0);
}

/* The check of a compressed file is kept while the file is the same: a
 * second reading of an unchanged file is answered from it (and reads the
 * same), a file changed in place (one byte of its compressed data, same
 * size) is checked again and refused; a fresh file is not kept. */
static void compressed_check_kept_while_unchanged(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char path[1024], err[SHIMMY_ERRLEN];
    snprintf(path, sizeof path, "%s/z.mat", dir);
    matvar_t *v[] = {ltime("time", 0.0, 0), lvec("A", 0, 0), lvec("B", 1, 0)};
    lwrite(path, 5, 1, v, 3);
    ingest_recording r;
    ingest_recording_init(&r);
    size_t h0 = ingest_mat_check_hits();
    assert_int_equal(ingest_read(path, NULL, &r, err, sizeof err), SHIMMY_OK);
    ingest_recording_release(&r);
    assert_int_equal(ingest_read(path, NULL, &r, err, sizeof err), SHIMMY_OK);
    ingest_recording_release(&r);
    assert_true(ingest_mat_check_hits() == h0); /* fresh: checked each time */
    sleep(3);
    assert_int_equal(ingest_read(path, NULL, &r, err, sizeof err), SHIMMY_OK); /* kept */
    ingest_recording_release(&r);
    assert_int_equal(check_file(path, NULL), 0); /* answered from it, the same */
    assert_true(ingest_mat_check_hits() > h0);
    /* one byte of the last variable's compressed data, in place */
    long size = tmu_file_size(path);
    FILE *fp = fopen(path, "r+b");
    assert_non_null(fp);
    assert_int_equal(fseek(fp, size - 40, SEEK_SET), 0);
    int c = fgetc(fp);
    assert_int_equal(fseek(fp, size - 40, SEEK_SET), 0);
    fputc(c ^ 0x5a, fp);
    assert_int_equal(fclose(fp), 0);
    assert_true(tmu_file_size(path) == size);
    size_t h1 = ingest_mat_check_hits();
    shimmy_status st = ingest_read(path, NULL, &r, err, sizeof err);
    ingest_recording_release(&r);
    assert_int_equal(st, SHIMMY_ERR_FORMAT);
    assert_non_null(strstr(err, "compressed"));
    assert_true(ingest_mat_check_hits() == h1);
    test_support_rmtree(dir);
}

int test_ingest_load_range(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(median_interval_is_select_kth),
        cmocka_unit_test(flight_recordings),
        cmocka_unit_test(mat_layouts_by_rows),
        cmocka_unit_test(compressed_check_kept_while_unchanged),
        cmocka_unit_test(real_mat_files),
        cmocka_unit_test(real_csv_files),
    };
    return cmocka_run_group_tests_name("ingest_load_range", tests, NULL, NULL);
}
