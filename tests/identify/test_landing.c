/*
 * Landing events (ident_landing_events) on every synthetic scenario against
 * the generator's truth (testdata.h: landing times, exact wheel speeds), and
 * the yaw acceleration kept by the motion stage against the exact psi''.
 * Tolerances: a detected contact lags the true one by 0..40 ms and a
 * lift-off leads it by 0..40 ms (the thresholds, 2 mm and 5 % of V, are
 * reached 15-30 ms after the smooth start of the strut bump and the wheel
 * spin-up); a spin-up time is within 5 ms of the exact 90 % crossing (noise
 * and the linear interpolation of the motion's time base).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/identify/motion_fixture.h"
#include "tests/support/test_support.h"

#define N_SEEDS 3

/* The exact time wheel w reaches frac x V / R_e after t_from, by bisection
 * on the generator's functions (scan in 1 ms steps, then bisect). */
static double true_spinup(const testdata_scenario *s, int w, double frac, double t_from)
{
    double re = s->rolling_radius_m, step = 1e-3;
    double (*g)(const testdata_scenario *, int, double) = testdata_wheel_speed;
    for (double t = t_from; t < s->t_end_s; t += step) {
        double m1 = g(s, w, t + step) - frac * testdata_ground_speed(s, t + step) / re;
        if (m1 >= 0.0) {
            double a = t, b = t + step;
            for (int k = 0; k < 40; k++) {
                double c = 0.5 * (a + b);
                if (g(s, w, c) - frac * testdata_ground_speed(s, c) / re >= 0.0)
                    b = c;
                else
                    a = c;
            }
            return b;
        }
    }
    return NAN;
}

static void check_scenario(const char *name, uint64_t seed)
{
    mfx f;
    assert_int_equal(mfx_make(&f, name, seed, 1), 0);
    ident_motion m;
    ident_motion_init(&m);
    char err[SHIMMY_ERRLEN];
    shimmy_status st = ident_motion_compute(&f.rec, &f.gear, NULL, &m, err, sizeof err);
    if (st != SHIMMY_OK)
        print_error("%s: %s\n", name, err);
    assert_int_equal(st, SHIMMY_OK);
    ident_landing_params p;
    ident_landing_params_init(&p);
    ident_landing L;
    st = ident_landing_from_motion(&m, f.gear.rolling_radius_m, &p, &L, err, sizeof err);
    assert_int_equal(st, SHIMMY_OK);
    const testdata_scenario *s = &f.scn;
    const testdata_landing *tl = &s->landing;
    double td = tl->t_td1_s;
    if (getenv("SHIMMY_LANDING_REPORT"))
        print_message("%s seed %llu: touchdown %.4f (%s; truth %.4f), contacts %zu, "
                      "lift-off %.4f, spin-up %.4f %.4f\n",
                      name, (unsigned long long)seed, L.t_touchdown_s, L.touchdown_by, td,
                      L.n_contacts, L.t_liftoff_s[0], L.t_spinup_s[0], L.t_spinup_s[1]);
    assert_false(L.on_ground_at_start);
    assert_true(L.t_touchdown_s >= td && L.t_touchdown_s <= td + 0.04);
    assert_int_equal(L.n_contacts, tl->bounce ? 2 : 1);
    assert_true(L.t_contact_s[0] >= td && L.t_contact_s[0] <= td + 0.04);
    if (tl->bounce) {
        assert_true(L.t_liftoff_s[0] <= tl->t_lo1_s && L.t_liftoff_s[0] >= tl->t_lo1_s - 0.04);
        assert_true(L.t_contact_s[1] >= tl->t_td2_s && L.t_contact_s[1] <= tl->t_td2_s + 0.04);
        assert_true(isnan(L.t_liftoff_s[1]));
    } else
        assert_true(isnan(L.t_liftoff_s[0]));
    assert_int_equal(L.n_wheels, 2);
    for (int w = 0; w < 2; w++) {
        double truth = true_spinup(s, w, p.spinup_fraction, td);
        assert_true(isfinite(truth));
        if (fabs(L.t_spinup_s[w] - truth) > 0.005)
            print_error("%s wheel %d: spin-up %.4f s, truth %.4f s\n", name, w,
                        L.t_spinup_s[w], truth);
        assert_true(fabs(L.t_spinup_s[w] - truth) <= 0.005);
    }
    if (strcmp(name, "flight228") == 0) /* the outboard wheel: second contact */
        assert_true(L.t_spinup_s[1] > tl->t_td2_s);

    /* The kept yaw acceleration is the measured psi'' (noise 0.05 g on a
     * 0.76 m lever: compare where the event is strong). */
    assert_non_null(m.psi_acc_rad_s2);
    double num = 0.0, den_a = 0.0, den_b = 0.0;
    for (size_t i = 0; i < m.n; i++) {
        if (!(m.valid[i] & IDENT_MOTION_YAW) || !isfinite(m.psi_acc_rad_s2[i]))
            continue;
        testdata_motion tm;
        testdata_motion_eval(s, m.t_s[i], &tm);
        double a = m.psi_acc_rad_s2[i], b = tm.psi.d2;
        num += a * b;
        den_a += a * a;
        den_b += b * b;
    }
    if (s->event.present) {
        double corr = num / sqrt(den_a * den_b);
        if (!(corr > 0.9))
            print_error("%s: yaw acceleration correlation %.4f\n", name, corr);
        assert_true(corr > 0.9);
    }
    ident_motion_release(&m);
    mfx_release(&f);
}

static void landing_on_scenarios(void **state)
{
    (void)state;
    const char *names[] = {"flight228", "shimmy", "damped", "forced", "quiet", "roll"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
        for (uint64_t seed = 0; seed < N_SEEDS; seed++)
            check_scenario(names[k], seed);
}

static void landing_edge_cases(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    double t[200], strut[200], v[200], wh[200];
    for (int i = 0; i < 200; i++) {
        t[i] = 0.001 * i; /* 1 kHz: hold_s is 10 samples */
        strut[i] = 0.05;  /* on the ground from the start */
        v[i] = 50.0;
        wh[i] = 50.0 / (2 * M_PI * 0.5);
    }
    const double *w[1] = {wh};
    ident_landing L;
    assert_int_equal(ident_landing_events(t, 200, strut, v, w, 1, 0.5, NULL, &L, err,
                                          sizeof err),
                     SHIMMY_OK);
    assert_true(L.on_ground_at_start);
    assert_true(isnan(L.t_touchdown_s));
    assert_true(isnan(L.t_spinup_s[0]));
    assert_string_equal(L.touchdown_by, "");
    /* a single noisy sample above the threshold does not count */
    for (int i = 0; i < 200; i++)
        strut[i] = i == 50 ? 0.01 : i >= 120 ? 0.03 : 0.0;
    assert_int_equal(ident_landing_events(t, 200, strut, NULL, NULL, 0, NAN, NULL, &L, err,
                                          sizeof err),
                     SHIMMY_OK);
    assert_int_equal(L.n_contacts, 1);
    assert_true(L.t_touchdown_s > t[119] && L.t_touchdown_s <= t[120]);
    assert_string_equal(L.touchdown_by, "strut deflection");
    ident_landing_params p;
    ident_landing_params_init(&p);
    p.spinup_fraction = 1.5;
    assert_int_equal(ident_landing_events(t, 200, strut, NULL, NULL, 0, NAN, &p, &L, err,
                                          sizeof err),
                     SHIMMY_ERR_INVALID);
    print_message("bad parameter: %s\n", err);
    assert_non_null(strstr(err, "spinup_fraction"));
    assert_int_equal(ident_landing_events(t, 1, strut, NULL, NULL, 0, NAN, NULL, &L, err,
                                          sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "at least 2 samples"));
}

int test_identify_landing(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(landing_on_scenarios),
        cmocka_unit_test(landing_edge_cases),
    };
    return cmocka_run_group_tests_name("identify: landing events", tests, NULL, NULL);
}
