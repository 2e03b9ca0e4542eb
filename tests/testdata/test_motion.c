/* Tests of the prescribed kinematics: the analytic derivatives agree with
 * finite differences of the values, the envelope grows at exactly g on the
 * interior and vanishes outside the event, theta' = 2 pi f. */
#include <math.h>
#include <stdio.h>

#include "tests/support/test_support.h"
#include "tests/testdata/td_test.h"

/* Central differences of step H: truncation error ~ H^2 f'''/6, rounding
 * ~ eps |f| / H; with H = 1e-6 s both stay below the tolerance even on
 * the shortest window edges (quarter-period onsets). */
#define H 1e-6
#define FD_TOL 1e-6

static void check_kin(const char *what, double t, const testdata_kin *m,
                      const testdata_kin *lo, const testdata_kin *hi, double scale1,
                      double scale2)
{
    double d1 = (hi->v - lo->v) / (2.0 * H), d2 = (hi->d1 - lo->d1) / (2.0 * H);
    if (fabs(d1 - m->d1) > FD_TOL * scale1 || fabs(d2 - m->d2) > FD_TOL * scale2) {
        fprintf(stderr, "%s at t = %.6f: d1 %.12g vs fd %.12g, d2 %.12g vs fd %.12g\n",
                what, t, m->d1, d1, m->d2, d2);
        fail();
    }
}

/* 1 when t is within 2H of an edge of a window: there the fourth derivative
 * jumps (smootherstep S'''' is discontinuous), and a central difference straddling it is not a
 * test of the analytic derivative. */
static int near_edge(const testdata_scenario *scn, double t)
{
    for (size_t i = 0; i <= scn->n_waves; i++) {
        const testdata_wave *w = i < scn->n_waves ? &scn->fore_aft[i] : &scn->event.yaw;
        const double e[4] = {w->win.t_start_s, w->win.t_in_s, w->win.t_out_s,
                             w->win.t_end_s};
        for (int j = 0; j < 4; j++)
            if (fabs(t - e[j]) < 2.0 * H)
                return 1;
    }
    return 0;
}

/* Tolerances scale with the largest |first| and |second| derivative of each
 * component over the record (first pass). */
static void derivatives_match_finite_differences(void **state)
{
    (void)state;
    const char *const *names = testdata_scenario_names();
    for (size_t s = 0; names[s] != NULL; s++) {
        testdata_scenario scn;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(testdata_scenario_make(names[s], 3, &scn, err, sizeof err),
                         SHIMMY_OK);
        double peak1[6] = {0}, peak2[6] = {0};
        for (int pass = 0; pass < 2; pass++) {
            /* Step 7 ms (not a divisor of the windows) covers every edge. */
            for (double t = scn.t_start_s; t <= scn.t_end_s; t += 0.007) {
                if (near_edge(&scn, t))
                    continue;
                testdata_motion m, lo, hi;
                testdata_motion_eval(&scn, t, &m);
                testdata_motion_eval(&scn, t - H, &lo);
                testdata_motion_eval(&scn, t + H, &hi);
                const testdata_kin *k[6] = {&m.psi, &m.phi, &m.y_c, &m.y_axle, &m.x_axle,
                                            &m.y_aircraft};
                const testdata_kin *kl[6] = {&lo.psi, &lo.phi, &lo.y_c, &lo.y_axle,
                                             &lo.x_axle, &lo.y_aircraft};
                const testdata_kin *kh[6] = {&hi.psi, &hi.phi, &hi.y_c, &hi.y_axle,
                                             &hi.x_axle, &hi.y_aircraft};
                static const char *what[6] = {"psi", "phi", "y_c", "y_axle", "x_axle",
                                              "y_aircraft"};
                for (int c = 0; c < 6; c++) {
                    if (pass == 0) {
                        peak1[c] = fmax(peak1[c], fabs(k[c]->d1));
                        peak2[c] = fmax(peak2[c], fabs(k[c]->d2));
                    } else {
                        check_kin(what[c], t, k[c], kl[c], kh[c], fmax(peak1[c], 1e-9),
                                  fmax(peak2[c], 1e-9));
                    }
                }
                if (pass == 1) {
                    /* The aircraft's acceleration is the derivative of V. */
                    double dv = (testdata_ground_speed(&scn, t + H) -
                                 testdata_ground_speed(&scn, t - H)) / (2.0 * H);
                    assert_close(m.ax_aircraft, dv, 1e-7, 1.0);
                }
            }
        }
    }
}

static void envelope_grows_exactly_at_g_on_the_interior(void **state)
{
    (void)state;
    const char *const *names = testdata_scenario_names();
    for (size_t s = 0; names[s] != NULL; s++) {
        testdata_scenario scn;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(testdata_scenario_make(names[s], 0, &scn, err, sizeof err),
                         SHIMMY_OK);
        if (!scn.event.present)
            continue;
        const testdata_wave *w = &scn.event.yaw;
        for (double t = w->win.t_in_s; t <= w->win.t_out_s; t += 0.01) {
            testdata_kin a;
            testdata_wave_envelope(w, t, &a);
            /* A = A0 exp(g (t - t_ref)) exactly, so A'/A = g and A''/A = g^2. */
            assert_close(a.v, w->amp * exp(w->growth_per_s * (t - w->t_ref_s)), 1e-13, 0);
            assert_close(a.d1 / a.v, w->growth_per_s, 1e-12, 1e-12);
            assert_close(a.d2 / a.v, w->growth_per_s * w->growth_per_s, 1e-12, 1e-12);
        }
        /* Nothing before the start or after the end. */
        testdata_motion m;
        testdata_motion_eval(&scn, w->win.t_start_s - 1e-3, &m);
        assert_true(m.psi.v == 0.0 && m.psi.d2 == 0.0 && m.y_c.d2 == 0.0);
        testdata_motion_eval(&scn, w->win.t_end_s + 1e-3, &m);
        assert_true(m.psi.v == 0.0 && m.psi.d2 == 0.0 && m.y_axle.d2 == 0.0);
    }
}

static void theta_rate_is_two_pi_f(void **state)
{
    (void)state;
    testdata_scenario scn;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(testdata_scenario_make("flight228", 0, &scn, err, sizeof err),
                     SHIMMY_OK);
    const testdata_wave *w = &scn.event.yaw;
    for (double t = 15.0; t < 21.0; t += 0.013) {
        testdata_kin th, lo, hi;
        testdata_wave_theta(w, t, &th);
        testdata_wave_theta(w, t - H, &lo);
        testdata_wave_theta(w, t + H, &hi);
        double f = testdata_wave_frequency(w, t);
        assert_close(th.d1, 2.0 * M_PI * f, 1e-14, 1.0);
        assert_close((hi.v - lo.v) / (2.0 * H), 2.0 * M_PI * f, 1e-7, 1.0);
        assert_close((hi.d1 - lo.d1) / (2.0 * H), th.d2, 1e-6, 1.0);
    }
    /* The law of flight228: 13.5 Hz falling to 12.2 Hz over the interior. */
    assert_close(testdata_wave_frequency(w, w->win.t_in_s), 13.49, 1e-3, 0);
    assert_close(testdata_wave_frequency(w, w->win.t_out_s), 12.21, 1e-3, 0);
}

int test_testdata_motion(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(derivatives_match_finite_differences),
        cmocka_unit_test(envelope_grows_exactly_at_g_on_the_interior),
        cmocka_unit_test(theta_rate_is_two_pi_f),
    };
    return cmocka_run_group_tests_name("testdata/motion", tests, NULL, NULL);
}
