/* Tests of the sensor readings: with noise and faults off each reading is
 * exactly the rigid-body projection of the prescribed motion, and the
 * accelerations, solved for the axle's motion with the layout of the gear
 * description and integrated twice by the trapezoid rule, give back the
 * prescribed y_axle, psi (and phi) on the interior of the event. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "tests/support/test_support.h"
#include "tests/testdata/td_test.h"

/* Reading of an accelerometer from the motion, the test's own projection:
 * n . (a + alpha x r) with a = (x'' + V', y'' + y_ac'', 0), alpha = (phi'', 0,
 * psi''). */
static double projected(const testdata_motion *m, const double *r, const double *n)
{
    double a[3] = {m->x_axle.d2 + m->ax_aircraft, m->y_axle.d2 + m->y_aircraft.d2, 0.0};
    double al[3] = {m->phi.d2, 0.0, m->psi.d2};
    double c[3] = {al[1] * r[2] - al[2] * r[1], al[2] * r[0] - al[0] * r[2],
                   al[0] * r[1] - al[1] * r[0]};
    return n[0] * (a[0] + c[0]) + n[1] * (a[1] + c[1]) + n[2] * (a[2] + c[2]);
}

static void readings_are_the_projection_to_rounding(void **state)
{
    (void)state;
    const char *const *names = testdata_scenario_names();
    for (size_t s = 0; names[s] != NULL; s++) {
        testdata_scenario scn;
        ingest_recording rec;
        ingest_gear gear;
        assert_int_equal(td_test_clean(names[s], 0, &scn, &rec, &gear), 0);
        assert_int_equal(rec.n_channels, scn.n_sensors);
        assert_int_equal(gear.n_channels, scn.n_sensors);
        for (size_t c = 0; c < rec.n_channels; c++) {
            const ingest_channel *ch = &rec.channels[c];
            const ingest_gear_channel *g = ingest_gear_find(&gear, ch->name);
            assert_non_null(g);
            assert_int_equal(ch->nan_count, 0);
            size_t n = ingest_channel_length(&rec, ch);
            double worst = 0.0;
            for (size_t i = 0; i < n; i++) {
                double t = ingest_channel_time(&rec, ch, i), want;
                if (g->role == INGEST_ROLE_ACCELERATION) {
                    testdata_motion m;
                    testdata_motion_eval(&scn, t, &m);
                    want = projected(&m, g->position_m, g->axis) / td_test_accel_si(g->unit);
                } else if (g->role == INGEST_ROLE_WHEEL_SPEED) {
                    int wheel = strcmp(ch->name, "WS_IB") == 0 ? 0 : 1;
                    want = testdata_wheel_speed(&scn, wheel, t) /
                           (strcmp(g->unit, "rpm") == 0 ? 2.0 * M_PI / 60.0 : 1.0);
                } else if (g->role == INGEST_ROLE_GROUND_SPEED) {
                    want = testdata_ground_speed(&scn, t) /
                           (strcmp(g->unit, "kt") == 0 ? 1852.0 / 3600.0 : 1.0);
                } else if (g->role == INGEST_ROLE_STRUT_DEFLECTION) {
                    assert_string_equal(g->unit, "mm");
                    want = testdata_strut_deflection(&scn, t) * 1e3;
                } else {
                    assert_int_equal(g->role, INGEST_ROLE_STRUT_PRESSURE);
                    assert_string_equal(g->unit, "bar");
                    want = testdata_strut_pressure(&scn.strut,
                                                   testdata_strut_deflection(&scn, t)) / 1e5;
                }
                double d = fabs(ch->samples[i] - want) / fmax(1.0, fabs(want));
                worst = fmax(worst, d);
            }
            if (worst > 1e-13)
                fprintf(stderr, "%s %s: relative difference %g\n", names[s], ch->name,
                        worst);
            assert_true(worst <= 1e-13);
        }
        ingest_recording_release(&rec);
        ingest_gear_release(&gear);
    }
}

/* Solves the least-squares problem H u = b (m rows, k unknowns, k <= 4) by
 * the normal equations with partial pivoting. */
static void lsq(const double *h, const double *b, size_t m, size_t k, double *u)
{
    double a[4][5] = {{0}};
    for (size_t i = 0; i < k; i++) {
        for (size_t j = 0; j < k; j++)
            for (size_t r = 0; r < m; r++)
                a[i][j] += h[r * 4 + i] * h[r * 4 + j];
        for (size_t r = 0; r < m; r++)
            a[i][k] += h[r * 4 + i] * b[r];
    }
    for (size_t c = 0; c < k; c++) {
        size_t p = c;
        for (size_t r = c + 1; r < k; r++)
            if (fabs(a[r][c]) > fabs(a[p][c]))
                p = r;
        for (size_t j = 0; j <= k; j++) {
            double tmp = a[c][j];
            a[c][j] = a[p][j];
            a[p][j] = tmp;
        }
        for (size_t r = c + 1; r < k; r++) {
            double f = a[r][c] / a[c][c];
            for (size_t j = c; j <= k; j++)
                a[r][j] -= f * a[c][j];
        }
    }
    for (size_t c = k; c-- > 0;) {
        double s = a[c][k];
        for (size_t j = c + 1; j < k; j++)
            s -= a[c][j] * u[j];
        u[c] = s / a[c][c];
    }
}

/*
 * From the recording and the gear description only: solve each sample for
 * u = (a_x, a_y, psi'', phi'') (phi'' when roll is observable: a lateral
 * sensor above another), remove the aircraft's known low-frequency lateral
 * acceleration, integrate twice from the event start (where the motion and
 * its rate are zero) with the trapezoid rule and compare with the prescribed
 * motion over the interior: max |error| <= 1 % of max |prescribed|.
 */
static void check_recovery(const char *name, uint64_t seed)
{
    testdata_scenario scn;
    ingest_recording rec;
    ingest_gear gear;
    assert_int_equal(td_test_clean(name, seed, &scn, &rec, &gear), 0);
    const testdata_window *w = &scn.event.yaw.win;
    size_t m = 0, idx[TESTDATA_MAX_SENSORS];
    double h[TESTDATA_MAX_SENSORS * 4], scale[TESTDATA_MAX_SENSORS];
    int roll = scn.event.roll_ratio != 0.0;
    for (size_t c = 0; c < gear.n_channels; c++) {
        const ingest_gear_channel *g = &gear.channels[c];
        if (g->role != INGEST_ROLE_ACCELERATION)
            continue;
        const double *r = g->position_m, *n = g->axis;
        /* n . (a + alpha x r) = n_x a_x + n_y a_y + psi'' (n_y r_x - n_x r_y)
         *                      + phi'' (n_z r_y - n_y r_z). */
        double *row = &h[m * 4];
        row[0] = n[0];
        row[1] = n[1];
        row[2] = n[1] * r[0] - n[0] * r[1];
        row[3] = n[2] * r[1] - n[1] * r[2];
        scale[m] = td_test_accel_si(g->unit);
        const ingest_channel *ch = ingest_find_channel(&rec, g->name);
        assert_non_null(ch);
        idx[m++] = (size_t)(ch - rec.channels);
    }
    size_t k = roll ? 4 : 3;
    const ingest_timebase *tb = &rec.timebases[0];
    double dt = 1.0 / tb->rate_hz;
    size_t i0 = (size_t)floor((w->t_start_s - tb->t0_s) * tb->rate_hz);
    size_t i1 = (size_t)ceil((w->t_out_s - tb->t0_s) * tb->rate_hz);
    assert_true(i1 < tb->n);
    double y = 0, vy = 0, ay_prev = 0, p = 0, vp = 0, ap_prev = 0, f = 0, vf = 0,
           af_prev = 0;
    double err_y = 0, err_p = 0, err_f = 0, max_y = 0, max_p = 0, max_f = 0;
    for (size_t i = i0; i <= i1; i++) {
        double t = tb->t0_s + (double)i * dt, b[TESTDATA_MAX_SENSORS], u[4] = {0};
        for (size_t r = 0; r < m; r++)
            b[r] = rec.channels[idx[r]].samples[i] * scale[r];
        lsq(h, b, m, k, u);
        /* The aircraft's own lateral motion: the truth's sinusoids. */
        double ay = u[1];
        for (size_t s = 0; s < scn.n_sines; s++) {
            double om = 2.0 * M_PI * scn.lateral[s].f_hz;
            ay += scn.lateral[s].amp * om * om * sin(om * t + scn.lateral[s].phase_rad);
        }
        if (i > i0) {
            double vy1 = vy + 0.5 * dt * (ay_prev + ay);
            y += 0.5 * dt * (vy + vy1);
            vy = vy1;
            double vp1 = vp + 0.5 * dt * (ap_prev + u[2]);
            p += 0.5 * dt * (vp + vp1);
            vp = vp1;
            double vf1 = vf + 0.5 * dt * (af_prev + u[3]);
            f += 0.5 * dt * (vf + vf1);
            vf = vf1;
        }
        ay_prev = ay;
        ap_prev = u[2];
        af_prev = u[3];
        if (t >= w->t_in_s && t <= w->t_out_s) {
            testdata_motion mo;
            testdata_motion_eval(&scn, t, &mo);
            err_y = fmax(err_y, fabs(y - mo.y_axle.v));
            err_p = fmax(err_p, fabs(p - mo.psi.v));
            err_f = fmax(err_f, fabs(f - mo.phi.v));
            max_y = fmax(max_y, fabs(mo.y_axle.v));
            max_p = fmax(max_p, fabs(mo.psi.v));
            max_f = fmax(max_f, fabs(mo.phi.v));
        }
    }
    fprintf(stderr, "    %s seed %llu: error y_axle %.2e (of %.3g m), psi %.2e (of %.3g rad)"
            ", phi %.2e (of %.3g rad)\n",
            name, (unsigned long long)seed, err_y / max_y, max_y, err_p / max_p, max_p,
            roll ? err_f / max_f : 0.0, max_f);
    assert_true(max_y > 0 && max_p > 0);
    assert_true(err_y <= 0.01 * max_y);
    assert_true(err_p <= 0.01 * max_p);
    if (roll)
        assert_true(err_f <= 0.01 * max_f);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
}

static void double_integration_recovers_the_motion(void **state)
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
        check_recovery(names[s], 0);
        check_recovery(names[s], 7);
    }
}

int test_testdata_sensors(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(readings_are_the_projection_to_rounding),
        cmocka_unit_test(double_integration_recovers_the_motion),
    };
    return cmocka_run_group_tests_name("testdata/sensors", tests, NULL, NULL);
}
