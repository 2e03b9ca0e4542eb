/*
 * The investigation report (report.h, "The investigation report"): the
 * series reduction of long curves against a direct scan, the report of the
 * damped scenario written into $BUILD/report-analysis/ (figure files
 * numbered in document order, both documents there), and the messages for
 * bad input.
 */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "report/analysis_internal.h"
#include "testdata/testdata.h"
#include "tests/support/test_support.h"

static void reduce_keeps_the_envelope(void **state)
{
    (void)state;
    enum { N = 20000, COLS = 100 };
    static double x[N], y[N];
    for (int i = 0; i < N; i++) {
        x[i] = 0.001 * i;
        y[i] = sin(2 * M_PI * 13.0 * x[i]) * (1.0 + x[i]);
    }
    y[12345] = NAN;
    ra_arena a = {0};
    ra_series s;
    assert_int_equal(ra_reduce(&a, x, y, N, 0.0, 1e9, COLS, &s), 0);
    assert_true(s.n <= 3 * COLS && s.n >= 2 * COLS);
    /* global extremes kept, time order, one break for the NaN */
    double lo = INFINITY, hi = -INFINITY, slo = INFINITY, shi = -INFINITY;
    for (int i = 0; i < N; i++)
        if (isfinite(y[i])) {
            lo = fmin(lo, y[i]);
            hi = fmax(hi, y[i]);
        }
    size_t breaks = 0;
    for (size_t k = 0; k < s.n; k++) {
        if (!isfinite(s.y[k])) {
            breaks++;
            continue;
        }
        slo = fmin(slo, s.y[k]);
        shi = fmax(shi, s.y[k]);
        if (k > 0)
            assert_true(s.x[k] >= s.x[k - 1]);
    }
    assert_true(slo == lo && shi == hi);
    assert_int_equal(breaks, 1);
    /* the mean of each bin, within the window asked for */
    assert_int_equal(ra_reduce_mean(&a, x, y, N, 5.0, 15.0, COLS, &s), 0);
    assert_true(s.n <= COLS + 1 && s.x[0] >= 5.0 && s.x[s.n - 1] <= 15.0);
    double m = 0.0, edge = x[5000] + (x[15000] - x[5000]) / (double)COLS;
    size_t cnt = 0;
    for (int i = 5000; x[i] < edge; i++) { /* bin 0, as ra_reduce_mean cuts it */
        m += y[i];
        cnt++;
    }
    assert_int_equal(cnt, 100);
    assert_true(fabs(s.y[0] - m / (double)cnt) < 1e-12 * (1.0 + fabs(m)));
    /* short series are copied as they are */
    assert_int_equal(ra_reduce(&a, x, y, 50, 0.0, 1.0, COLS, &s), 0);
    assert_int_equal(s.n, 50);
    ra_free(&a);
}

typedef struct rep {
    testdata_scenario scn;
    ingest_recording rec;
    ingest_gear gear;
    ident_analysis an;
    ingest_time_result time[4];
    ingest_channel_stats stats[32];
    ident_landing landing;
} rep;

static void rep_make(rep *r, const char *name)
{
    char err[SHIMMY_ERRLEN];
    memset(r, 0, sizeof *r);
    ingest_recording_init(&r->rec);
    ingest_gear_init(&r->gear);
    ident_analysis_init(&r->an);
    assert_int_equal(testdata_scenario_make(name, 0, &r->scn, err, sizeof err), SHIMMY_OK);
    assert_int_equal(testdata_generate(&r->scn, &r->rec, &r->gear, err, sizeof err), SHIMMY_OK);
    assert_int_equal(ingest_gear_apply(&r->gear, &r->rec, err, sizeof err), SHIMMY_OK);
    assert_int_equal(ident_analysis_run(&r->rec, &r->gear, NULL, &r->an, err, sizeof err),
                     SHIMMY_OK);
    assert_true(r->rec.n_timebases <= 4 && r->rec.n_channels <= 32);
    for (size_t i = 0; i < r->rec.n_timebases; i++)
        assert_int_equal(ingest_check_timebase(&r->rec.timebases[i], NULL, &r->time[i], err,
                                               sizeof err),
                         SHIMMY_OK);
    for (size_t c = 0; c < r->rec.n_channels; c++)
        assert_int_equal(ingest_channel_stats_compute(&r->rec, &r->rec.channels[c], NULL,
                                                      &r->time[r->rec.channels[c].timebase],
                                                      &r->stats[c], err, sizeof err),
                         SHIMMY_OK);
    assert_int_equal(ident_landing_from_motion(&r->an.motion, r->gear.rolling_radius_m, NULL,
                                               &r->landing, err, sizeof err),
                     SHIMMY_OK);
}

static void rep_release(rep *r)
{
    ident_analysis_release(&r->an);
    ingest_recording_release(&r->rec);
    ingest_gear_release(&r->gear);
}

static report_analysis rep_input(const rep *r)
{
    report_analysis in;
    memset(&in, 0, sizeof in);
    in.recording_path = "damped.csv";
    in.gear_path = "damped.gear";
    in.date = "2000-01-01 00:00 UTC";
    in.rec = &r->rec;
    in.gear = &r->gear;
    in.stats = r->stats;
    in.time = r->time;
    in.an = &r->an;
    in.landing = &r->landing;
    return in;
}

static int cmp_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void report_of_the_damped_scenario(void **state)
{
    (void)state;
    static rep r;
    rep_make(&r, "damped");
    assert_string_equal(ident_verdict_name(r.an.result.verdict), "damped");
    assert_int_equal(report_analysis_main_event(&r.an.result), 0);
    const char *b = getenv("BUILD");
    char dir[512], path[700], err[SHIMMY_ERRLEN];
    snprintf(dir, sizeof dir, "%s/report-analysis", b != NULL && b[0] ? b : "build");
    mkdir(b != NULL && b[0] ? b : "build", 0777);
    mkdir(dir, 0777);
    report_analysis in = rep_input(&r);
    shimmy_status st = report_analysis_write(&in, NULL, dir, err, sizeof err);
    if (st != SHIMMY_OK)
        print_error("%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    struct stat sb;
    snprintf(path, sizeof path, "%s/report.pdf", dir);
    assert_int_equal(stat(path, &sb), 0);
    assert_true(sb.st_size > 10000);
    snprintf(path, sizeof path, "%s/report.html", dir);
    assert_int_equal(stat(path, &sb), 0);
    /* the event's figures first (the document's order), then the measurements */
    snprintf(path, sizeof path, "%s/figures", dir);
    DIR *d = opendir(path);
    assert_non_null(d);
    char *names[64];
    size_t n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL && n < 64)
        if (strstr(e->d_name, ".png") != NULL)
            names[n++] = shimmy_strdup(e->d_name);
    closedir(d);
    qsort(names, n, sizeof names[0], cmp_name);
    static const char *const want[] = {"01_stability_event1.png", "02_robustness.png",
                                       "03_operating.png",        "04_wheel_speeds.png",
                                       "05_accelerations.png",    "06_accelerations.png",
                                       "07_spectrogram.png",      "08_axle_motion.png",
                                       "09_characteristics.png",  "10_amplitudes.png",
                                       "11_layout.png"}; /* the gear file's sensors */
    assert_int_equal(n, sizeof want / sizeof want[0]);
    for (size_t i = 0; i < n; i++) {
        assert_string_equal(names[i], want[i]);
        free(names[i]);
    }
    rep_release(&r);
}

static void bad_input_is_named(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    report_analysis in;
    memset(&in, 0, sizeof in);
    assert_int_equal(report_analysis_write(&in, NULL, "build", err, sizeof err),
                     SHIMMY_ERR_INVALID);
    print_message("empty input: %s\n", err);
    assert_non_null(strstr(err, "are required"));
    static rep r;
    rep_make(&r, "quiet");
    in = rep_input(&r);
    report_analysis_params p;
    report_analysis_params_init(&p);
    p.plot_columns = 10;
    assert_int_equal(report_analysis_write(&in, &p, "build", err, sizeof err),
                     SHIMMY_ERR_INVALID);
    print_message("bad settings: %s\n", err);
    assert_non_null(strstr(err, "report: plot_columns = 10: must be >= 100"));
    report_analysis_params_init(&p);
    p.spec_overlap = 1.0;
    assert_int_equal(report_analysis_write(&in, &p, "build", err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "report: spec_overlap = 1: must be in [0, 1)"));
    assert_int_equal(report_analysis_write(&in, NULL, "build/no/such/dir", err, sizeof err),
                     SHIMMY_ERR_IO);
    print_message("unwritable: %s\n", err);
    assert_non_null(strstr(err, "build/no/such/dir/figures"));
    assert_int_equal(report_analysis_main_event(&r.an.result), -1);
    rep_release(&r);
}

int test_report_analysis(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reduce_keeps_the_envelope),
        cmocka_unit_test(report_of_the_damped_scenario),
        cmocka_unit_test(bad_input_is_named),
    };
    return cmocka_run_group_tests_name("report: investigation report", tests, NULL, NULL);
}
