/* Tests of the operating conditions: ground speed and its deceleration,
 * asymmetric wheel spin-up with a bounce (figure 6.6), strut deflection
 * (figure 6.5) and eq. 5.1. */
#include <math.h>

#include "tests/support/test_support.h"
#include "tests/testdata/td_test.h"

static testdata_scenario make(const char *name)
{
    testdata_scenario scn;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(testdata_scenario_make(name, 0, &scn, err, sizeof err), SHIMMY_OK);
    return scn;
}

static double decel(const testdata_scenario *s, double t)
{
    return -(testdata_ground_speed(s, t + 0.05) - testdata_ground_speed(s, t - 0.05)) / 0.1;
}

static void ground_speed_60_at_touchdown_then_reversers(void **state)
{
    (void)state;
    testdata_scenario s = make("flight228");
    assert_close(testdata_ground_speed(&s, s.landing.t_td1_s), 60.0, 1e-12, 0);
    /* Stronger deceleration once lift dumpers and reversers act at t = 22 s. */
    assert_close(decel(&s, 18.0), 0.7, 1e-3, 0);
    assert_close(decel(&s, 24.5), 2.6, 1e-2, 0);
    assert_true(testdata_ground_accel(&s, 24.5) < testdata_ground_accel(&s, 18.0));
}

static void asymmetric_spin_up_with_bounce(void **state)
{
    (void)state;
    testdata_scenario s = make("flight228");
    const testdata_landing *l = &s.landing;
    double re = s.rolling_radius_m;
    assert_true(l->bounce);
    assert_true(testdata_wheel_speed(&s, 0, l->t_td1_s - 0.01) == 0.0);
    assert_true(testdata_wheel_speed(&s, 1, l->t_td1_s - 0.01) == 0.0);
    /* First touch: inboard spins up completely, outboard to 35 %. */
    double vr = testdata_ground_speed(&s, l->t_lo1_s - 1e-9) / re;
    assert_close(testdata_wheel_speed(&s, 0, l->t_lo1_s - 1e-9), vr, 1e-9, 0);
    assert_close(testdata_wheel_speed(&s, 1, l->t_lo1_s - 1e-9), 0.35 * vr, 1e-9, 0);
    /* Airborne almost two seconds, wheels spinning down, strut extended. */
    assert_true(l->t_td2_s - l->t_lo1_s > 1.8 && l->t_td2_s - l->t_lo1_s < 2.0);
    assert_false(testdata_on_ground(&s, 0.5 * (l->t_lo1_s + l->t_td2_s)));
    assert_true(testdata_wheel_speed(&s, 1, l->t_td2_s - 0.01) <
                testdata_wheel_speed(&s, 1, l->t_lo1_s + 0.01));
    assert_true(testdata_strut_deflection(&s, l->t_lo1_s + 0.5) == 0.0);
    /* Second contact: both wheels spin up completely. */
    double t = l->t_td2_s + 0.5;
    for (int w = 0; w < 2; w++)
        assert_close(testdata_wheel_speed(&s, w, t), testdata_ground_speed(&s, t) / re,
                     1e-12, 0);
}

static void strut_extended_for_5_s_then_compresses(void **state)
{
    (void)state;
    testdata_scenario s = make("flight228");
    assert_true(testdata_strut_deflection(&s, 12.0) == 0.0);
    assert_true(testdata_strut_deflection(&s, 12.7) > 0.02); /* bumpy touchdown */
    assert_true(testdata_strut_deflection(&s, 15.0) > 0.05); /* second contact */
    /* Almost fully extended (under 10 % of a 0.45 m stroke) until ~t = 17.6. */
    for (double t = 15.7; t < 17.6; t += 0.01)
        assert_true(testdata_strut_deflection(&s, t) < 0.045);
    assert_true(testdata_strut_deflection(&s, 24.9) > 0.12); /* lift dumpers */
}

static void strut_pressure_is_eq_5_1(void **state)
{
    (void)state;
    testdata_scenario s = make("shimmy");
    /* Golden values: P0 (V0 / (V0 - A0 s))^n - P_b with P0 = 30 bar, A0 =
     * pi 0.075^2 m^2, V0 = 0.45 A0, n = 1.1, P_b = 101325 Pa (Python). */
    assert_close(testdata_strut_pressure(&s.strut, 0.0), 2898675.0, 1e-15, 0);
    assert_close(testdata_strut_pressure(&s.strut, 0.1), 3853981.7559904926, 1e-14, 0);
    assert_close(testdata_strut_pressure(&s.strut, 0.3), 9943783.566305142, 1e-14, 0);
}

static void forced_frequency_follows_the_wheel(void **state)
{
    (void)state;
    for (uint64_t seed = 0; seed < 5; seed++) {
        testdata_scenario s;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(testdata_scenario_make("forced", seed, &s, err, sizeof err),
                         SHIMMY_OK);
        const testdata_window *w = &s.event.yaw.win;
        for (double t = w->t_start_s; t <= w->t_end_s; t += 0.05)
            for (int k = 0; k < 2; k++)
                assert_close(testdata_event_frequency(&s, t),
                             testdata_wheel_speed(&s, k, t) / (2.0 * M_PI), 1e-12, 0);
    }
}

int test_testdata_operating(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ground_speed_60_at_touchdown_then_reversers),
        cmocka_unit_test(asymmetric_spin_up_with_bounce),
        cmocka_unit_test(strut_extended_for_5_s_then_compresses),
        cmocka_unit_test(strut_pressure_is_eq_5_1),
        cmocka_unit_test(forced_frequency_follows_the_wheel),
    };
    return cmocka_run_group_tests_name("testdata/operating", tests, NULL, NULL);
}
