/* Tests of what is added to the clean readings: white noise, bias and its
 * drift with the documented statistics, amplifier clipping from t_clip on
 * (samples stuck at the extreme) and dropouts (NaN runs). */
#include <math.h>
#include <stdio.h>

#include "tests/support/test_support.h"
#include "tests/testdata/td_test.h"

typedef struct pair {
    testdata_scenario scn;
    ingest_recording noisy, clean;
} pair;

static void make_pair(const char *name, pair *p)
{
    char err[SHIMMY_ERRLEN];
    ingest_gear gear;
    ingest_gear_init(&gear);
    assert_int_equal(testdata_scenario_make(name, 0, &p->scn, err, sizeof err), SHIMMY_OK);
    ingest_recording_init(&p->noisy);
    assert_int_equal(testdata_generate(&p->scn, &p->noisy, NULL, err, sizeof err),
                     SHIMMY_OK);
    testdata_scenario c = p->scn;
    c.noise = 0;
    c.faults = 0;
    ingest_recording_init(&p->clean);
    assert_int_equal(testdata_generate(&c, &p->clean, &gear, err, sizeof err), SHIMMY_OK);
    ingest_gear_release(&gear);
}

static void release_pair(pair *p)
{
    ingest_recording_release(&p->noisy);
    ingest_recording_release(&p->clean);
}

/* Residual noisy - clean on a channel without faults: least-squares line
 * bias + drift (t - t_start) and the standard deviation about it. */
static void noise_bias_and_drift_have_their_values(void **state)
{
    (void)state;
    pair p;
    make_pair("flight228", &p);
    for (size_t k = 0; k < p.scn.n_sensors; k++) {
        const testdata_sensor *s = &p.scn.sensors[k];
        const ingest_channel *a = &p.noisy.channels[k], *b = &p.clean.channels[k];
        if (a->nan_count > 0 || (p.scn.clip.present && p.scn.clip.sensor == k))
            continue;
        size_t n = ingest_channel_length(&p.noisy, a);
        double st = 0, sr = 0, stt = 0, str = 0;
        for (size_t i = 0; i < n; i++) {
            double t = ingest_channel_time(&p.noisy, a, i) - p.scn.t_start_s;
            double r = a->samples[i] - b->samples[i];
            st += t;
            sr += r;
            stt += t * t;
            str += t * r;
        }
        double dn = (double)n, slope = (dn * str - st * sr) / (dn * stt - st * st);
        double icpt = (sr - slope * st) / dn, ss = 0;
        for (size_t i = 0; i < n; i++) {
            double t = ingest_channel_time(&p.noisy, a, i) - p.scn.t_start_s;
            double e = a->samples[i] - b->samples[i] - icpt - slope * t;
            ss += e * e;
        }
        double sd = sqrt(ss / (dn - 2.0));
        /* Standard errors for n = 15361: mean sd/124, slope sd/540, sd 0.6 %. */
        assert_close(sd, s->noise_sd, 0.03, 0);
        assert_true(fabs(icpt - s->bias) <= 4.0 * s->noise_sd * 2.0 / sqrt(dn));
        assert_true(fabs(slope - s->drift_per_s) <= 4.0 * s->noise_sd / (sqrt(dn) * 4.3));
    }
    release_pair(&p);
}

static void lateral_channel_sticks_after_18_s(void **state)
{
    (void)state;
    pair p;
    make_pair("flight228", &p);
    const testdata_clip *c = &p.scn.clip;
    const ingest_channel *a = &p.noisy.channels[c->sensor];
    const ingest_channel *b = &p.clean.channels[c->sensor];
    size_t n = ingest_channel_length(&p.noisy, a), stuck = 0, longest = 0, run = 0;
    double peak = 0.0, before = 0.0, first = INFINITY;
    for (size_t i = 0; i < n; i++) {
        double t = ingest_channel_time(&p.noisy, a, i), x = a->samples[i];
        int at_level = fabs(x) == c->level;
        if (t < c->t_s) {
            /* Below the amplifier's range before t_s. */
            assert_true(fabs(x) < c->level);
            peak = fmax(peak, fabs(b->samples[i]));
            before = fmax(before, fabs(x));
        } else {
            if (at_level && t < first)
                first = t;
            assert_true(fabs(x) <= c->level);
            stuck += (size_t)at_level;
        }
        run = at_level ? run + 1 : 0;
        longest = run > longest ? run : longest;
    }
    /* The level: the clean peak before t_s (here at 1024 Hz, densely in the
     * generator) plus bias, drift and 6 noise deviations; the first stuck
     * sample within one period of t_s. */
    const testdata_sensor *s = &p.scn.sensors[c->sensor];
    double margin = fabs(s->bias) + fabs(s->drift_per_s) * (c->t_s - p.scn.t_start_s) +
                    6.0 * s->noise_sd;
    assert_close(c->level, peak + margin, 2e-3, 0);
    assert_true(before < c->level);
    assert_true(first - c->t_s < 1.0 / testdata_event_frequency(&p.scn, c->t_s));
    assert_true(stuck > 500);
    assert_true(longest >= 10); /* flat tops: runs stuck at the extreme */
    release_pair(&p);
}

static void dropouts_are_nan_runs(void **state)
{
    (void)state;
    pair p;
    make_pair("flight228", &p);
    for (size_t k = 0; k < p.scn.n_sensors; k++) {
        const ingest_channel *a = &p.noisy.channels[k];
        size_t n = ingest_channel_length(&p.noisy, a), nan = 0, expect = 0;
        for (size_t i = 0; i < n; i++) {
            double t = ingest_channel_time(&p.noisy, a, i);
            int in = 0;
            for (size_t d = 0; d < p.scn.n_dropouts; d++)
                in |= p.scn.dropouts[d].sensor == k && t >= p.scn.dropouts[d].t_start_s &&
                      t < p.scn.dropouts[d].t_end_s;
            assert_int_equal(isnan(a->samples[i]) != 0, in);
            nan += isnan(a->samples[i]) != 0;
            expect += (size_t)in;
        }
        assert_int_equal(a->nan_count, nan);
        assert_int_equal(nan, expect);
    }
    /* GS 11.20-11.25 s: 51 samples at 1024 Hz; STRUT_P 21.00-21.08 s: 82. */
    assert_int_equal(ingest_find_channel(&p.noisy, "GS")->nan_count, 51);
    assert_int_equal(ingest_find_channel(&p.noisy, "STRUT_P")->nan_count, 82);
    release_pair(&p);
}

int test_testdata_faults(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(noise_bias_and_drift_have_their_values),
        cmocka_unit_test(lateral_channel_sticks_after_18_s),
        cmocka_unit_test(dropouts_are_nan_runs),
    };
    return cmocka_run_group_tests_name("testdata/faults", tests, NULL, NULL);
}
