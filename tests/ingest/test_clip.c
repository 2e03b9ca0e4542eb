/* Tests of the clipping check and the time-base check. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/ingest.h"
#include "ingest/survey.h"
#include "tests/support/test_support.h"

/* A recording with one uniform base of n samples at 100 Hz and one channel
 * holding a copy of x. */
static ingest_channel *one_channel(ingest_recording *rec, const double *x, size_t n)
{
    char err[SHIMMY_ERRLEN];
    size_t tb;
    ingest_recording_init(rec);
    assert_int_equal(
        ingest_recording_add_timebase(rec, n, 100.0, 0.0, NULL, "rate", &tb, err, sizeof err),
        SHIMMY_OK);
    double *s = malloc(n * sizeof *s);
    assert_non_null(s);
    memcpy(s, x, n * sizeof *s);
    assert_int_equal(ingest_recording_add_channel(rec, "X", "V", s, tb, err, sizeof err),
                     SHIMMY_OK);
    return &rec->channels[0];
}

#define NS 400

static void sine(double *x, size_t n, double clip_hi, double clip_lo)
{
    for (size_t i = 0; i < n; i++) {
        double v = sin(2.0 * 3.14159265358979323846 * (double)i / 100.0 + 0.3);
        x[i] = v > clip_hi ? clip_hi : v < clip_lo ? clip_lo : v;
    }
}

static void clean_sine_is_not_clipped(void **state)
{
    (void)state;
    double x[NS];
    sine(x, NS, 2.0, -2.0);
    ingest_recording rec;
    ingest_channel *ch = one_channel(&rec, x, NS);
    ingest_clip_result r;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ingest_check_clipping(&rec, ch, NULL, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_runs, 0);
    assert_int_equal(r.n_samples, 0);
    assert_false(r.constant);
    assert_non_null(ch->flags);
    for (size_t i = 0; i < NS; i++)
        assert_int_equal(ch->flags[i], 0);
    ingest_recording_release(&rec);
}

static void saturated_sine_flags_its_runs(void **state)
{
    (void)state;
    double x[NS];
    /* sin > 0.95 for |phase - 90 deg| < 18.2 deg: about 10 samples a period;
     * sin < -0.99 for about 5 samples (8.1 deg each side at 3.6 deg/sample). */
    sine(x, NS, 0.95, -0.99);
    size_t hi = 0, lo = 0, first = NS;
    for (size_t i = 0; i < NS; i++) {
        hi += x[i] == 0.95;
        lo += x[i] == -0.99;
        if ((x[i] == 0.95 || x[i] == -0.99) && first == NS)
            first = i;
    }
    ingest_recording rec;
    ingest_channel *ch = one_channel(&rec, x, NS);
    ingest_clip_result r;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ingest_check_clipping(&rec, ch, NULL, &r, err, sizeof err), SHIMMY_OK);
    assert_true(r.min == -0.99 && r.max == 0.95);
    assert_int_equal(r.n_runs, 8); /* 4 periods, both extremes, each run >= 5 */
    assert_int_equal(r.n_samples, hi + lo);
    assert_int_equal(r.first_index, first);
    for (size_t i = 0; i < NS; i++)
        assert_int_equal(ch->flags[i] == INGEST_FLAG_CLIPPED, x[i] == 0.95 || x[i] == -0.99);

    /* With a longer minimum run, the shorter runs at the minimum drop out. */
    ingest_clip_params p;
    ingest_clip_params_init(&p);
    assert_int_equal(p.min_run, 5);
    p.min_run = (lo / 4) + 1;
    assert_int_equal(ingest_check_clipping(&rec, ch, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_runs, 4);
    assert_int_equal(r.n_samples, hi);
    ingest_recording_release(&rec);
}

static void nan_is_missing_and_breaks_runs(void **state)
{
    (void)state;
    /* the NaN splits the run at the minimum into two of 3 (< min_run 5): the
     * minimum is not established as a saturation level */
    double x[] = {0, -1, -1, -1, NAN, -1, -1, -1, 0, 0.5, 1, 1, 1, 1, 1, 0};
    size_t n = sizeof x / sizeof x[0];
    ingest_recording rec;
    ingest_channel *ch = one_channel(&rec, x, n);
    ingest_clip_result r;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ingest_check_clipping(&rec, ch, NULL, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_runs, 1);
    assert_int_equal(r.n_samples, 5);
    assert_int_equal(r.first_index, 10);
    assert_int_equal(ch->flags[4], INGEST_FLAG_MISSING);
    assert_int_equal(ch->flags[3], 0);
    assert_int_equal(ch->flags[12], INGEST_FLAG_CLIPPED);
    assert_int_equal(ch->nan_count, 1);

    /* Tolerance: values within rel_tol * range of the max count as at it. */
    ingest_recording_release(&rec);
    double y[] = {0, 1, 0.9999, 0.99995, 1, 0.99991, 0};
    ch = one_channel(&rec, y, 7);
    ingest_clip_params p = {5, 1e-4};
    assert_int_equal(ingest_check_clipping(&rec, ch, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_runs, 1);
    p.rel_tol = 1e-5;
    assert_int_equal(ingest_check_clipping(&rec, ch, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_runs, 0);
    ingest_recording_release(&rec);
}

/* A growing oscillation that reaches the amplifier's level: the first peak
 * touches it for fewer than min_run samples, the later ones stay there. Once
 * the long runs establish the level, the short touches are clipped too (their
 * true values are unknown); an extreme without a long run is not. */
static void short_touch_of_an_established_level(void **state)
{
    (void)state;
    double x[] = {0, 0.5, 1, 1, 0.5, -0.6, 0.2, 1, 1, 1, 1, 1, 1, 0, -0.7, 0.5, 1, 0.3};
    size_t n = sizeof x / sizeof x[0];
    ingest_recording rec;
    ingest_channel *ch = one_channel(&rec, x, n);
    ingest_clip_result r;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ingest_check_clipping(&rec, ch, NULL, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_runs, 1);
    assert_int_equal(r.n_samples, 2 + 6 + 1);
    assert_int_equal(r.first_index, 2);
    for (size_t i = 0; i < n; i++)
        assert_int_equal(ch->flags[i] == INGEST_FLAG_CLIPPED, x[i] == 1);
    ingest_recording_release(&rec);

    /* Without the long run the same short touches are a peak, not clipping. */
    x[9] = x[10] = 0.9;
    ch = one_channel(&rec, x, n);
    assert_int_equal(ingest_check_clipping(&rec, ch, NULL, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_runs, 0);
    assert_int_equal(r.n_samples, 0);
    for (size_t i = 0; i < n; i++)
        assert_int_equal(ch->flags[i], 0);
    ingest_recording_release(&rec);
}

static void constant_channel_and_bad_parameters(void **state)
{
    (void)state;
    double x[] = {2, 2, 2, 2, 2, 2, 2, 2};
    ingest_recording rec;
    ingest_channel *ch = one_channel(&rec, x, 8);
    ingest_clip_result r;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ingest_check_clipping(&rec, ch, NULL, &r, err, sizeof err), SHIMMY_OK);
    assert_true(r.constant);
    assert_int_equal(r.n_runs, 0);
    ingest_clip_params p = {1, 0.0};
    assert_int_equal(ingest_check_clipping(&rec, ch, &p, &r, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_string_equal(err, "clipping check: min_run 1 must be >= 2 and rel_tol 0 in [0, 0.5)");
    p = (ingest_clip_params){5, 0.5};
    assert_int_equal(ingest_check_clipping(&rec, ch, &p, &r, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    ingest_recording_release(&rec);

    double nan[] = {NAN, NAN};
    ch = one_channel(&rec, nan, 2);
    assert_int_equal(ingest_check_clipping(&rec, ch, NULL, &r, err, sizeof err), SHIMMY_OK);
    assert_true(isnan(r.min) && isnan(r.max));
    assert_int_equal(ch->flags[0] | ch->flags[1], INGEST_FLAG_MISSING);
    ingest_recording_release(&rec);
}

static ingest_timebase explicit_base(double *t, size_t n)
{
    ingest_timebase tb = {.n = n, .rate_hz = 0.0, .t0_s = t[0], .t_s = t, .source = "TIME"};
    return tb;
}

static void time_gaps_and_jitter(void **state)
{
    (void)state;
    double t[101];
    for (size_t i = 0; i <= 100; i++)
        t[i] = 0.01 * (double)i + (i >= 50 ? 0.04 : 0.0); /* one 50 ms interval */
    ingest_timebase tb = explicit_base(t, 101);
    ingest_time_result r;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ingest_check_timebase(&tb, NULL, &r, err, sizeof err), SHIMMY_OK);
    assert_false(r.uniform);
    assert_close(r.median_dt_s, 0.01, 1e-9, 0);
    assert_int_equal(r.n_gaps, 1);
    assert_close(r.first_gap_s, 0.49, 1e-12, 0);
    assert_close(r.largest_gap_s, 0.05, 1e-9, 0);
    assert_true(r.jitter < 1e-9);
    assert_false(r.jitter_flag);

    /* Alternating 9 ms / 11 ms: RMS deviation 1 ms on a 10 ms median = 10 %. */
    for (size_t i = 0; i <= 100; i++)
        t[i] = 0.01 * (double)i + (i % 2 ? -0.001 : 0.0);
    assert_int_equal(ingest_check_timebase(&tb, NULL, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_gaps, 0);
    assert_close(r.jitter, 0.1, 1e-6, 0);
    assert_true(r.jitter_flag);
    ingest_time_params p;
    ingest_time_params_init(&p);
    assert_true(p.gap_factor == 1.5 && p.jitter_tol == 0.01);
    p.jitter_tol = 0.2;
    assert_int_equal(ingest_check_timebase(&tb, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_false(r.jitter_flag);
    p.gap_factor = 1.0;
    assert_int_equal(ingest_check_timebase(&tb, &p, &r, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "gap_factor 1 must be > 1"));
}

static void non_monotonic_time_is_an_error(void **state)
{
    (void)state;
    double t[] = {0.0, 0.1, 0.2, 0.15, 0.3};
    ingest_timebase tb = explicit_base(t, 5);
    ingest_time_result r;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ingest_check_timebase(&tb, NULL, &r, err, sizeof err), SHIMMY_ERR_FORMAT);
    assert_string_equal(err, "time 'TIME' is not increasing at sample 3 (from 0): 0.15 s after 0.2 s");
    t[3] = 0.2;
    assert_int_equal(ingest_check_timebase(&tb, NULL, &r, err, sizeof err), SHIMMY_ERR_FORMAT);
    assert_string_equal(err, "time 'TIME' is not increasing at sample 3 (from 0): 0.2 s after 0.2 s");
    t[3] = NAN;
    assert_int_equal(ingest_check_timebase(&tb, NULL, &r, err, sizeof err), SHIMMY_ERR_FORMAT);
    assert_string_equal(err, "time 'TIME': sample 3 is nan (times must be finite)");
}

static void uniform_base_has_no_gaps(void **state)
{
    (void)state;
    ingest_timebase tb = {.n = 1000, .rate_hz = 2048.0, .t0_s = 0.0, .t_s = NULL, .source = "rate"};
    ingest_time_result r;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ingest_check_timebase(&tb, NULL, &r, err, sizeof err), SHIMMY_OK);
    assert_true(r.uniform);
    assert_true(r.median_dt_s == 1.0 / 2048.0);
    assert_int_equal(r.n_gaps, 0);
    assert_true(r.jitter == 0.0);
}

/* ingest_survey shares long recordings' channels out among threads: the
 * statistics and flags must be bit for bit those of each channel computed
 * alone, and an error must be that of the first failing channel. 3
 * channels of 400000 samples (above the threshold of 2^20 in all): a
 * saturated sine with NaN and infinities, signed zeros, a ramp. */
#define NL 400000
static void fill_long(ingest_recording *rec, int bad_bases)
{
    char err[SHIMMY_ERRLEN];
    size_t tb;
    ingest_recording_init(rec);
    assert_int_equal(
        ingest_recording_add_timebase(rec, NL, 1000.0, 0.0, NULL, "rate", &tb, err, sizeof err),
        SHIMMY_OK);
    static const char *const names[] = {"A", "B", "C"};
    for (int c = 0; c < 3; c++) {
        double *x = malloc(NL * sizeof *x);
        assert_non_null(x);
        for (size_t i = 0; i < NL; i++) {
            double v = c == 0   ? sin(0.01 * (double)i)
                       : c == 1 ? ((i % 3 == 0) ? -0.0 : (i % 3 == 1) ? 0.0 : 1e-300)
                                : 1e3 + 1e-3 * (double)i;
            if (c == 0)
                v = v > 0.9 ? 0.9 : v;
            if (c == 0 && i % 1000 == 7)
                v = NAN;
            if (c == 0 && i == 12345)
                v = INFINITY;
            x[i] = v;
        }
        assert_int_equal(ingest_recording_add_channel(rec, names[c], "V", x, tb, err, sizeof err),
                         SHIMMY_OK);
    }
    if (bad_bases) { /* B and C on a base that does not exist */
        rec->channels[1].timebase = 7;
        rec->channels[2].timebase = 7;
    }
}

static void survey_threads_match_channels_alone(void **state)
{
    (void)state;
    ingest_recording a, b;
    fill_long(&a, 0);
    fill_long(&b, 0);
    ingest_survey_result sa;
    ingest_survey_init(&sa);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ingest_survey(&a, NULL, NULL, &sa, err, sizeof err), SHIMMY_OK);
    ingest_time_result tr;
    assert_int_equal(ingest_check_timebase(&b.timebases[0], NULL, &tr, err, sizeof err),
                     SHIMMY_OK);
    for (size_t c = 0; c < 3; c++) {
        ingest_channel_stats one;
        assert_int_equal(ingest_channel_stats_compute(&b, &b.channels[c], NULL, &tr, &one, err,
                                                      sizeof err),
                         SHIMMY_OK);
        const ingest_channel_stats *p = &sa.stats[c];
        assert_memory_equal(&p->mean, &one.mean, sizeof one.mean);
        assert_memory_equal(&p->rms, &one.rms, sizeof one.rms);
        assert_memory_equal(&p->clip.min, &one.clip.min, sizeof one.clip.min);
        assert_memory_equal(&p->clip.max, &one.clip.max, sizeof one.clip.max);
        assert_int_equal(p->nan_count, one.nan_count);
        assert_int_equal(p->clip.n_runs, one.clip.n_runs);
        assert_int_equal(p->clip.n_samples, one.clip.n_samples);
        assert_memory_equal(a.channels[c].flags, b.channels[c].flags, NL);
    }
    /* known values: A has 400 NaN (one infinity is neither NaN nor counted),
     * its clipped top at 0.9; B's extremes are -0.0 (first seen) and 1e-300 */
    assert_int_equal(sa.stats[0].nan_count, NL / 1000);
    assert_true(sa.stats[0].clip.max == 0.9 && sa.stats[0].clip.n_runs > 0);
    assert_true(signbit(sa.stats[1].clip.min) && sa.stats[1].clip.max == 1e-300);
    assert_true(sa.stats[2].clip.min == 1e3 && sa.stats[2].clip.n_runs == 0);
    ingest_survey_release(&sa);
    ingest_recording_release(&a);
    ingest_recording_release(&b);
}

static void survey_threads_report_the_first_error(void **state)
{
    (void)state;
    ingest_recording a;
    fill_long(&a, 1);
    ingest_survey_result sa;
    ingest_survey_init(&sa);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ingest_survey(&a, NULL, NULL, &sa, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "channel 'B'"));
    ingest_survey_release(&sa);
    ingest_recording_release(&a);
}

int test_ingest_clip(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(clean_sine_is_not_clipped),
        cmocka_unit_test(saturated_sine_flags_its_runs),
        cmocka_unit_test(nan_is_missing_and_breaks_runs),
        cmocka_unit_test(short_touch_of_an_established_level),
        cmocka_unit_test(constant_channel_and_bad_parameters),
        cmocka_unit_test(time_gaps_and_jitter),
        cmocka_unit_test(non_monotonic_time_is_an_error),
        cmocka_unit_test(uniform_base_has_no_gaps),
        cmocka_unit_test(survey_threads_match_channels_alone),
        cmocka_unit_test(survey_threads_report_the_first_error),
    };
    return cmocka_run_group_tests_name("ingest/clip", tests, NULL, NULL);
}
