/* Axle motion: layouts (refusals naming what is missing, displacement and
 * angle channels taken as they are), mixed rates, reversed axes, large bias
 * and drift, removal of the aircraft's own motion, ground speed, strut,
 * and bad input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/identify/motion_fixture.h"
#include "tests/support/test_support.h"

static shimmy_status run(mfx *f, const ident_motion_params *p, ident_motion *m, char *err,
                         size_t errlen)
{
    ident_motion_init(m);
    return ident_motion_compute(&f->rec, &f->gear, p, m, err, errlen);
}

static void set_role(mfx *f, const char *name, ingest_role role)
{
    for (size_t i = 0; i < f->gear.n_channels; i++)
        if (strcmp(f->gear.channels[i].name, name) == 0)
            f->gear.channels[i].role = role;
}

static void assert_matches_truth(mfx *f, const ident_motion *m, const char *label)
{
    const testdata_window *w = &f->scn.event.yaw.win;
    mfx_fit r;
    mfx_compare(f, m, w->t_in_s, w->t_out_s, &r);
    mfx_print(label, &r);
    assert_true((double)r.n > 0.9 * (w->t_out_s - w->t_in_s) * m->rate_hz);
    assert_true(r.corr_yc > 0.999 && r.corr_psi > 0.999);
    assert_true(fabs(r.amp_yc - 1) < 0.02 && fabs(r.amp_psi - 1) < 0.02);
    assert_true(fabs(r.xi_err_deg) < 1.0);
}

/* Without the wheel-centre accelerometers yaw cannot be found; without the
 * lateral one, lateral translation: refused, the message names it. */
static void unobservable_layouts_are_refused(void **state)
{
    (void)state;
    mfx f;
    assert_int_equal(mfx_make(&f, "shimmy", 0, 1), 0);
    ident_motion m;
    char err[SHIMMY_ERRLEN];
    set_role(&f, "ACC_WI_X", INGEST_ROLE_NONE);
    set_role(&f, "ACC_WO_X", INGEST_ROLE_NONE);
    assert_int_equal(run(&f, NULL, &m, err, sizeof err), SHIMMY_ERR_INVALID);
    printf("message: %s\n", err);
    assert_non_null(strstr(err, "yaw is not observable"));
    assert_non_null(strstr(err, "two longitudinal accelerometers at different lateral"));
    assert_int_equal(m.n, 0);
    set_role(&f, "ACC_WI_X", INGEST_ROLE_ACCELERATION);
    set_role(&f, "ACC_WO_X", INGEST_ROLE_ACCELERATION);
    set_role(&f, "ACC_JD_Y", INGEST_ROLE_NONE);
    assert_int_equal(run(&f, NULL, &m, err, sizeof err), SHIMMY_ERR_INVALID);
    printf("message: %s\n", err);
    assert_non_null(strstr(err, "lateral acceleration a_y is not observable"));
    /* No motion channels at all. */
    for (size_t i = 0; i < f.gear.n_channels; i++)
        if (f.gear.channels[i].role == INGEST_ROLE_ACCELERATION)
            f.gear.channels[i].role = INGEST_ROLE_NONE;
    assert_int_equal(run(&f, NULL, &m, err, sizeof err), SHIMMY_ERR_INVALID);
    printf("message: %s\n", err);
    assert_non_null(strstr(err, "no acceleration, displacement or angle channels"));
    mfx_release(&f);
}

/* A recording of displacement and yaw angle (as from a simulation) is taken
 * as it is: no integration, no high-pass, no unreliable ends; a NaN run
 * longer than the bridge limit splits, a short one is bridged. */
static void displacement_and_angle_skip_integration(void **state)
{
    (void)state;
    mfx f;
    assert_int_equal(mfx_make(&f, "roll", 0, 0), 0);
    const testdata_scenario *s = &f.scn;
    size_t n = (size_t)llround((s->t_end_s - s->t_start_s) * s->rate_hz) + 1, tb;
    ingest_recording rec;
    ingest_gear gear;
    ingest_recording_init(&rec);
    ingest_gear_init(&gear);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ingest_recording_add_timebase(&rec, n, s->rate_hz, s->t_start_s, NULL,
                                                   "time", &tb, err, sizeof err),
                     SHIMMY_OK);
    const char *names[] = {"Y_AXLE", "PSI", "PHI"};
    const char *units[] = {"m", "rad", "rad"};
    for (int k = 0; k < 3; k++) {
        double *x = malloc(n * sizeof *x);
        for (size_t i = 0; i < n; i++) {
            testdata_motion tm;
            testdata_motion_eval(s, s->t_start_s + (double)i / s->rate_hz, &tm);
            x[i] = k == 0 ? tm.y_axle.v : k == 1 ? tm.psi.v : tm.phi.v;
        }
        assert_int_equal(ingest_recording_add_channel(&rec, names[k], units[k], x, tb, err,
                                                      sizeof err),
                         SHIMMY_OK);
        ingest_gear_channel *gc = ingest_gear_add_channel(
            &gear, names[k], k == 0 ? INGEST_ROLE_DISPLACEMENT : INGEST_ROLE_ANGLE, err,
            sizeof err);
        assert_non_null(gc);
        gc->has_axis = 1;
        gc->axis[k == 0 ? 1 : k == 1 ? 2 : 0] = 1.0;
        gc->has_position = k == 0;
    }
    gear.loaded_radius_m = s->loaded_radius_m;
    assert_int_equal(ingest_gear_apply(&gear, &rec, err, sizeof err), SHIMMY_OK);
    ingest_channel *psi = ingest_find_channel(&rec, "PSI");
    psi->samples[3000] = NAN;             /* bridged (one sample) */
    for (size_t i = 6000; i < 6100; i++) /* splits yaw */
        psi->samples[i] = NAN;
    ident_motion m;
    ident_motion_init(&m);
    assert_int_equal(ident_motion_compute(&rec, &gear, NULL, &m, err, sizeof err), SHIMMY_OK);
    assert_int_equal(m.settings.integrated, 0);
    assert_true(isnan(m.settings.highpass_hz) && m.settings.unreliable_s == 0.0);
    assert_string_equal(m.settings.layout_kind, "displacement");
    assert_int_equal(m.settings.roll_observable, 1);
    assert_int_equal(m.n, n);
    for (size_t i = 0; i < n; i++) {
        testdata_motion tm;
        testdata_motion_eval(s, m.t_s[i], &tm);
        assert_true(fabs(m.y_axle_m[i] - tm.y_axle.v) <= 1e-15);
        assert_true(fabs(m.phi_rad[i] - tm.phi.v) <= 1e-15);
        assert_true(fabs(m.y_c_m[i] - tm.y_c.v) <= 1e-12);
        if (i >= 6000 && i < 6100) {
            assert_true(isnan(m.psi_rad[i]));
            assert_false(m.valid[i] & (IDENT_MOTION_YAW | IDENT_MOTION_RELIABLE));
        } else if (i == 3000) {
            assert_true(fabs(m.psi_rad[i] - tm.psi.v) <= 1e-6 * 0.01);
            assert_true(m.valid[i] & IDENT_MOTION_BRIDGED);
        } else {
            assert_true(m.psi_rad[i] == tm.psi.v);
            assert_true(m.valid[i] & IDENT_MOTION_RELIABLE);
        }
    }
    assert_int_equal(m.settings.n_segments[1], 2);
    ident_motion_release(&m);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    mfx_release(&f);
}

/* The wheel-centre accelerometers recorded at half the rate (and starting a
 * sample later): resampled to 1024 Hz by polyphase filtering; the motion is
 * as accurate as with every channel at 1024 Hz. */
static void mixed_rates(void **state)
{
    (void)state;
    mfx f;
    assert_int_equal(mfx_make(&f, "shimmy", 3, 1), 0);
    ingest_recording rec;
    ingest_recording_init(&rec);
    char err[SHIMMY_ERRLEN];
    const ingest_timebase *tb0 = &f.rec.timebases[0];
    size_t fast, slow, n = tb0->n, ns = (n - 1) / 2;
    assert_int_equal(ingest_recording_add_timebase(&rec, n, tb0->rate_hz, tb0->t0_s, NULL,
                                                   "time", &fast, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(ingest_recording_add_timebase(&rec, ns, tb0->rate_hz / 2,
                                                   tb0->t0_s + 1.0 / tb0->rate_hz, NULL,
                                                   "time2", &slow, err, sizeof err),
                     SHIMMY_OK);
    for (size_t c = 0; c < f.rec.n_channels; c++) {
        const ingest_channel *ch = &f.rec.channels[c];
        int half = strcmp(ch->name, "ACC_WI_X") == 0 || strcmp(ch->name, "ACC_WO_X") == 0;
        size_t m = half ? ns : n;
        double *x = malloc(m * sizeof *x);
        for (size_t i = 0; i < m; i++)
            x[i] = half ? ch->samples[2 * i + 1] : ch->samples[i];
        assert_int_equal(ingest_recording_add_channel(&rec, ch->name, ch->unit, x,
                                                      half ? slow : fast, err, sizeof err),
                         SHIMMY_OK);
        rec.channels[rec.n_channels - 1].converted = 1;
    }
    ident_motion m;
    ident_motion_init(&m);
    assert_int_equal(ident_motion_compute(&rec, &f.gear, NULL, &m, err, sizeof err), SHIMMY_OK);
    printf("resampling: %s\n", m.settings.resampling);
    assert_non_null(strstr(m.settings.resampling, "ACC_WI_X 512 Hz x 2/1"));
    assert_true(m.rate_hz == 1024.0);
    assert_close(m.t_s[0], tb0->t0_s + 1.0 / 1024, 1e-12, 1.0);
    assert_matches_truth(&f, &m, "shimmy seed 3, wheel accelerometers at 512 Hz");
    ident_motion_release(&m);
    ingest_recording_release(&rec);
    mfx_release(&f);
}

/* Every accelerometer mounted the other way round (axes negated), and bias
 * and drift 20 times larger: the same motion. */
static void reversed_axes_and_large_drift(void **state)
{
    (void)state;
    mfx f;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(mfx_make(&f, "flight228", 5, 1), 0);
    mfx_release(&f);
    for (size_t k = 0; k < f.scn.n_sensors; k++) {
        testdata_sensor *s = &f.scn.sensors[k];
        if (s->quantity != TESTDATA_Q_ACCELERATION)
            continue;
        for (int j = 0; j < 3; j++)
            s->axis[j] = -s->axis[j];
        s->bias *= 20;
        s->drift_per_s *= 20;
    }
    assert_int_equal(testdata_scenario_check(&f.scn, err, sizeof err), SHIMMY_OK);
    assert_int_equal(mfx_generate(&f), 0);
    ident_motion m;
    assert_int_equal(run(&f, NULL, &m, err, sizeof err), SHIMMY_OK);
    assert_matches_truth(&f, &m, "flight228 seed 5, axes reversed, 20x bias and drift");
    ident_motion_release(&m);
    mfx_release(&f);
}

/* No oscillation: what is left of the aircraft's lateral motion (20, 6 and
 * 2 mm at 0.35, 0.9 and 1.7 Hz) and deceleration is below 0.3 mm; with a
 * 1 Hz corner it is not, so the check can fail. */
static void aircraft_motion_is_removed(void **state)
{
    (void)state;
    mfx f;
    assert_int_equal(mfx_make(&f, "quiet", 0, 1), 0);
    char err[SHIMMY_ERRLEN];
    ident_motion_params p;
    ident_motion_params_init(&p);
    double rms[2];
    for (int k = 0; k < 2; k++) {
        p.highpass_hz = k == 0 ? IDENT_MOTION_HIGHPASS_DEFAULT : 1.0;
        ident_motion m;
        assert_int_equal(run(&f, &p, &m, err, sizeof err), SHIMMY_OK);
        assert_true(m.settings.highpass_hz == p.highpass_hz);
        double s2 = 0;
        size_t cnt = 0;
        for (size_t i = 0; i < m.n; i++)
            if (m.valid[i] & IDENT_MOTION_RELIABLE) {
                s2 += m.y_c_m[i] * m.y_c_m[i];
                cnt++;
            }
        rms[k] = sqrt(s2 / (double)cnt);
        ident_motion_release(&m);
    }
    printf("quiet: y_c RMS %.3g mm with the %.1f Hz corner, %.3g mm with 1 Hz\n",
           1e3 * rms[0], IDENT_MOTION_HIGHPASS_DEFAULT, 1e3 * rms[1]);
    assert_true(rms[0] < 0.3e-3);
    assert_true(rms[1] > 3 * rms[0]);
    mfx_release(&f);
}

/* Ground speed from the ground-speed channel (its dropout bridged), else
 * from the faster wheel x R_e; strut deflection interpolated. */
static void speed_and_strut(void **state)
{
    (void)state;
    mfx f;
    assert_int_equal(mfx_make(&f, "flight228", 0, 1), 0);
    char err[SHIMMY_ERRLEN];
    ident_motion m;
    assert_int_equal(run(&f, NULL, &m, err, sizeof err), SHIMMY_OK);
    assert_non_null(strstr(m.settings.speed, "ground_speed channel GS"));
    assert_non_null(m.strut_m);
    double wv = 0, ws = 0;
    for (size_t i = 0; i < m.n; i++) {
        double t = m.t_s[i];
        wv = fmax(wv, fabs(m.v_mps[i] - testdata_ground_speed(&f.scn, t)));
        ws = fmax(ws, fabs(m.strut_m[i] - testdata_strut_deflection(&f.scn, t)));
    }
    printf("flight228: ground speed within %.3g m/s, strut within %.3g mm\n", wv, 1e3 * ws);
    assert_true(wv < 0.3 && ws < 1.5e-3); /* noise 0.05 m/s and 0.2 mm (5 sd + bridging) */
    ident_motion_release(&m);
    /* Without the ground-speed channel: the inboard wheel (the outboard one
     * spins up to only 35 % at the first contact). */
    set_role(&f, "GS", INGEST_ROLE_NONE);
    assert_int_equal(run(&f, NULL, &m, err, sizeof err), SHIMMY_OK);
    printf("speed: %s\n", m.settings.speed);
    assert_non_null(strstr(m.settings.speed, "max(WS_IB, WS_OB) x rolling_radius 0.55 m"));
    wv = 0;
    for (size_t i = mfx_index(&m, 15.5); i < m.n; i++)
        wv = fmax(wv, fabs(m.v_mps[i] - testdata_ground_speed(&f.scn, m.t_s[i])));
    printf("flight228 from wheel speed: within %.3g m/s after 15.5 s\n", wv);
    assert_true(wv < 1.0);
    double at13 = m.v_mps[mfx_index(&m, 12.8)], v13 = testdata_ground_speed(&f.scn, 12.8);
    assert_true(fabs(at13 - v13) < 1.0); /* on the first contact: inboard spun up, outboard at 35 % */
    ident_motion_release(&m);
    f.gear.rolling_radius_m = NAN;
    assert_int_equal(run(&f, NULL, &m, err, sizeof err), SHIMMY_ERR_INVALID);
    printf("message: %s\n", err);
    assert_non_null(strstr(err, "rolling_radius is needed"));
    set_role(&f, "WS_IB", INGEST_ROLE_NONE);
    set_role(&f, "WS_OB", INGEST_ROLE_NONE);
    set_role(&f, "STRUT_DEFL", INGEST_ROLE_NONE);
    assert_int_equal(run(&f, NULL, &m, err, sizeof err), SHIMMY_OK);
    assert_true(isnan(m.v_mps[100]) && m.strut_m == NULL);
    assert_string_equal(m.settings.strut, "none");
    ident_motion_release(&m);
    mfx_release(&f);
}

static void bad_input(void **state)
{
    (void)state;
    mfx f;
    assert_int_equal(mfx_make(&f, "roll", 0, 1), 0);
    char err[SHIMMY_ERRLEN];
    ident_motion m;
    ident_motion_params p;
    ident_motion_params_init(&p);
    p.highpass_hz = 0;
    assert_int_equal(run(&f, &p, &m, err, sizeof err), SHIMMY_ERR_INVALID);
    printf("message: %s\n", err);
    assert_non_null(strstr(err, "highpass_hz = "));
    assert_non_null(strstr(err, "must be > 0"));
    p.highpass_hz = 600;
    assert_int_equal(run(&f, &p, &m, err, sizeof err), SHIMMY_ERR_INVALID);
    printf("message: %s\n", err);
    assert_non_null(strstr(err, "must be below half the rate (512 Hz)"));
    f.gear.loaded_radius_m = NAN;
    assert_int_equal(run(&f, NULL, &m, err, sizeof err), SHIMMY_ERR_INVALID);
    printf("message: %s\n", err);
    assert_non_null(strstr(err, "loaded_radius is needed: roll is observable"));
    f.gear.loaded_radius_m = 0.52;
    ingest_find_channel(&f.rec, "ACC_JD_Y")->converted = 0;
    assert_int_equal(run(&f, NULL, &m, err, sizeof err), SHIMMY_ERR_INVALID);
    printf("message: %s\n", err);
    assert_non_null(strstr(err, "'ACC_JD_Y' is not converted to SI"));
    ingest_find_channel(&f.rec, "ACC_JD_Y")->converted = 1;
    /* Every sample of the upper lateral sensor missing: lateral and roll
     * never observable (roll layout), so no motion. */
    mfx_nan(&f, "ACC_UP_Y", -1, 100);
    assert_int_equal(run(&f, NULL, &m, err, sizeof err), SHIMMY_ERR_INVALID);
    printf("message: %s\n", err);
    assert_non_null(strstr(err, "no valid stretch of at least 1 s"));
    mfx_release(&f);
}

int test_identify_motion_layout(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(unobservable_layouts_are_refused),
        cmocka_unit_test(displacement_and_angle_skip_integration),
        cmocka_unit_test(mixed_rates),
        cmocka_unit_test(reversed_axes_and_large_drift),
        cmocka_unit_test(aircraft_motion_is_removed),
        cmocka_unit_test(speed_and_strut),
        cmocka_unit_test(bad_input),
    };
    return cmocka_run_group_tests_name("identify/motion_layout", tests, NULL, NULL);
}
