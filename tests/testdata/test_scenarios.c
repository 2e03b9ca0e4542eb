/* Tests of the scenario table: the section 6.1 numbers of flight228, the
 * energy-circle position of each event, seeds varying parameters within
 * their ranges, reproducibility, and the error for an unknown name. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tests/support/test_support.h"
#include "tests/testdata/td_test.h"

#define N_SEEDS 60

static void unknown_scenario_names_the_known_ones(void **state)
{
    (void)state;
    testdata_scenario scn;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(testdata_scenario_make("nope", 0, &scn, err, sizeof err),
                     SHIMMY_ERR_NOT_FOUND);
    assert_non_null(strstr(err, "unknown scenario 'nope'"));
    const char *const *names = testdata_scenario_names();
    for (size_t i = 0; names[i] != NULL; i++) {
        assert_non_null(strstr(err, names[i]));
        assert_non_null(testdata_scenario_summary(names[i]));
    }
    assert_null(testdata_scenario_summary("nope"));
}

static void flight228_reproduces_section_6_1(void **state)
{
    (void)state;
    testdata_scenario s;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(testdata_scenario_make("flight228", 0, &s, err, sizeof err),
                     SHIMMY_OK);
    const testdata_wave *w = &s.event.yaw;
    assert_string_equal(s.expected_verdict, "shimmy");
    assert_close(s.a_m, 0.085, 1e-15, 0);
    assert_close(s.sigma_m, 3.0 * s.a_m, 1e-15, 0);
    assert_close(s.tp_m, 0.5 * s.a_m, 1e-15, 0);
    assert_close(s.event.eta_m, 0.45, 1e-15, 0);
    assert_close(s.event.xi_deg, 220.0, 1e-15, 0);
    /* Starts at t = 16 s, grows seven-fold in 1.6 s. */
    assert_close(w->win.t_in_s, 16.0, 0, 0);
    testdata_kin a0, a1;
    testdata_wave_envelope(w, 16.0, &a0);
    testdata_wave_envelope(w, 17.6, &a1);
    assert_close(a1.v / a0.v, 7.0, 1e-12, 0);
    /* More than 5 degrees of yaw and 35 mm lateral at the end of it. */
    assert_true(a1.v > 5.0 * M_PI / 180.0 && s.event.eta_m * a1.v > 0.035);
    /* 12.2-13.5 Hz and 4.2-4.7 m over the interior, 50a-60a. */
    for (double t = w->win.t_in_s; t <= w->win.t_out_s; t += 0.01) {
        double f = testdata_event_frequency(&s, t), lam = testdata_event_wavelength(&s, t);
        assert_true(f >= 12.2 && f <= 13.5);
        assert_true(lam >= 4.2 && lam <= 4.7);
        assert_true(lam / s.a_m >= 50.0 && lam / s.a_m <= 60.0);
    }
    assert_true(s.clip.present);
    assert_string_equal(s.sensors[s.clip.sensor].name, "ACC_JD_Y");
    assert_close(s.clip.t_s, 18.0, 0, 0);
    assert_true(s.clip.level > 0.0);
    /* The record holds touchdown and the whole event; sample rate 1024 Hz. */
    assert_true(s.t_start_s < s.landing.t_td1_s && s.t_end_s > w->win.t_end_s);
    assert_close(s.rate_hz, 1024.0, 0, 0);
}

/* Every interior sample of the event inside (sign -1) or outside (+1) of the
 * straight-tangent W = 0 circle at its wavelength. */
static void check_circle(const char *name, int sign)
{
    for (uint64_t seed = 0; seed < N_SEEDS; seed++) {
        testdata_scenario s;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(testdata_scenario_make(name, seed, &s, err, sizeof err),
                         SHIMMY_OK);
        const testdata_window *w = &s.event.yaw.win;
        for (double t = w->t_in_s; t <= w->t_out_s; t += 0.02) {
            double q = td_test_circle(s.a_m, s.sigma_m, s.tp_m,
                                      testdata_event_wavelength(&s, t), s.event.eta_m,
                                      s.event.xi_deg);
            assert_true(sign * q > 0.0);
        }
    }
}

static void events_sit_on_the_documented_side_of_the_circle(void **state)
{
    (void)state;
    check_circle("flight228", -1);
    check_circle("shimmy", -1);
    check_circle("roll", -1);
    check_circle("damped", +1);
}

static void expected_verdicts(void **state)
{
    (void)state;
    static const char *const pairs[][2] = {{"flight228", "shimmy"}, {"shimmy", "shimmy"},
                                           {"damped", "damped"},    {"forced", "forced"},
                                           {"quiet", "none"},       {"roll", "shimmy"}};
    for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++) {
        testdata_scenario s;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(testdata_scenario_make(pairs[i][0], 0, &s, err, sizeof err),
                         SHIMMY_OK);
        assert_string_equal(s.expected_verdict, pairs[i][1]);
        /* Growing, decaying, steady or absent as the verdict says. */
        if (strcmp(pairs[i][1], "none") == 0)
            assert_false(s.event.present);
        else if (strcmp(pairs[i][1], "damped") == 0)
            assert_true(s.event.yaw.growth_per_s < 0.0);
        else if (strcmp(pairs[i][1], "forced") == 0)
            assert_true(s.event.wheel_locked && s.event.yaw.growth_per_s == 0.0);
        else
            assert_true(s.event.yaw.growth_per_s > 0.0);
    }
}

static void seeds_vary_parameters_within_ranges(void **state)
{
    (void)state;
    const char *const *names = testdata_scenario_names();
    for (size_t n = 0; names[n] != NULL; n++) {
        testdata_scenario s0, s;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(testdata_scenario_make(names[n], 0, &s0, err, sizeof err),
                         SHIMMY_OK);
        assert_true(s0.n_varied >= 1);
        size_t moved[TESTDATA_MAX_VARIED] = {0};
        for (uint64_t seed = 1; seed <= N_SEEDS; seed++) {
            assert_int_equal(testdata_scenario_make(names[n], seed, &s, err, sizeof err),
                             SHIMMY_OK);
            assert_int_equal(s.n_varied, s0.n_varied);
            for (size_t i = 0; i < s.n_varied; i++) {
                const testdata_varied *v = &s.varied[i];
                assert_string_equal(v->name, s0.varied[i].name);
                assert_true(v->lo < v->hi);
                assert_true(v->value >= v->lo && v->value <= v->hi);
                if (v->value != s0.varied[i].value)
                    moved[i]++;
            }
            /* The struct carries the drawn values. */
            if (s.event.present) {
                assert_true(s.event.eta_m == testdata_scenario_varied(&s, "eta_m"));
                assert_true(s.event.xi_deg == testdata_scenario_varied(&s, "xi_deg"));
            }
            assert_true(s.speed.v_td_mps == testdata_scenario_varied(&s, "v_td_mps"));
        }
        for (size_t i = 0; i < s0.n_varied; i++) {
            /* Seed 0 is the nominal set, inside the range too. */
            assert_true(s0.varied[i].value >= s0.varied[i].lo &&
                        s0.varied[i].value <= s0.varied[i].hi);
            assert_int_equal(moved[i], N_SEEDS);
        }
    }
}

/* Samples of all channels, concatenated (owned). */
static double *samples_of(const char *name, uint64_t seed, size_t *count)
{
    testdata_scenario s;
    char err[SHIMMY_ERRLEN];
    ingest_recording rec;
    ingest_gear gear;
    ingest_recording_init(&rec);
    ingest_gear_init(&gear);
    assert_int_equal(testdata_scenario_make(name, seed, &s, err, sizeof err), SHIMMY_OK);
    assert_int_equal(testdata_generate(&s, &rec, &gear, err, sizeof err), SHIMMY_OK);
    size_t n = rec.timebases[0].n, m = rec.n_channels;
    double *all = malloc(n * m * sizeof *all);
    assert_non_null(all);
    for (size_t c = 0; c < m; c++)
        memcpy(all + c * n, rec.channels[c].samples, n * sizeof *all);
    *count = n * m;
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    return all;
}

static void same_seed_same_samples_other_seed_others(void **state)
{
    (void)state;
    size_t na, nb, nc;
    double *a = samples_of("shimmy", 5, &na);
    double *b = samples_of("shimmy", 5, &nb);
    double *c = samples_of("shimmy", 6, &nc);
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, na * sizeof *a);
    assert_int_equal(na, nc);
    assert_memory_not_equal(a, c, na * sizeof *a);
    free(a);
    free(b);
    free(c);
}

static void bad_scenario_edits_are_refused(void **state)
{
    (void)state;
    testdata_scenario s;
    char err[SHIMMY_ERRLEN];
    ingest_recording rec;
    ingest_gear gear;
    assert_int_equal(testdata_scenario_make("shimmy", 0, &s, err, sizeof err), SHIMMY_OK);
    s.event.yaw.win.t_in_s = s.event.yaw.win.t_start_s; /* no onset */
    ingest_recording_init(&rec);
    ingest_gear_init(&gear);
    assert_int_equal(testdata_generate(&s, &rec, &gear, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "event window"));
    assert_int_equal(rec.n_channels, 0);
    assert_int_equal(testdata_scenario_make("shimmy", 0, &s, err, sizeof err), SHIMMY_OK);
    s.rate_hz = 0.0;
    assert_int_equal(testdata_generate(&s, &rec, &gear, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "sample rate"));
}

int test_testdata_scenarios(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(unknown_scenario_names_the_known_ones),
        cmocka_unit_test(flight228_reproduces_section_6_1),
        cmocka_unit_test(events_sit_on_the_documented_side_of_the_circle),
        cmocka_unit_test(expected_verdicts),
        cmocka_unit_test(seeds_vary_parameters_within_ranges),
        cmocka_unit_test(same_seed_same_samples_other_seed_others),
        cmocka_unit_test(bad_scenario_edits_are_refused),
    };
    return cmocka_run_group_tests_name("testdata/scenarios", tests, NULL, NULL);
}
