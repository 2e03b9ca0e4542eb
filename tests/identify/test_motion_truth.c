/* Axle motion against the exact truth of the synthetic recordings. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/identify/motion_fixture.h"
#include "tests/support/test_support.h"

static void check_scenario(const char *name, uint64_t seed, int noise)
{
    mfx f;
    assert_int_equal(mfx_make(&f, name, seed, noise), 0);
    ident_motion m;
    ident_motion_init(&m);
    char err[SHIMMY_ERRLEN];
    shimmy_status st = ident_motion_compute(&f.rec, &f.gear, NULL, &m, err, sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    const testdata_window *w = &f.scn.event.yaw.win;
    mfx_fit r;
    mfx_compare(&f, &m, w->t_in_s, w->t_out_s, &r);
    char label[96];
    snprintf(label, sizeof label, "%s seed %llu%s, interior %.2f-%.2f s", name,
             (unsigned long long)seed, noise ? "" : " (no noise)", w->t_in_s, w->t_out_s);
    mfx_print(label, &r);
    /* Most of the interior is reliable. */
    assert_true((double)r.n > 0.9 * (w->t_out_s - w->t_in_s) * m.rate_hz);
    assert_true(r.corr_yc > 0.999 && r.corr_psi > 0.999);
    assert_true(fabs(r.amp_yc - 1.0) < 0.02 && fabs(r.amp_psi - 1.0) < 0.02);
    assert_true(fabs(r.xi_err_deg) < 1.0);
    if (m.settings.roll_observable)
        assert_true(r.corr_phi > 0.99 && fabs(r.amp_phi - 1.0) < 0.05);
    ident_motion_release(&m);
    mfx_release(&f);
}

static void shimmy_matches_truth(void **state)
{
    (void)state;
    check_scenario("shimmy", 0, 1);
    check_scenario("shimmy", 7, 1);
    check_scenario("shimmy", 0, 0);
}

static void flight228_matches_truth(void **state)
{
    (void)state;
    check_scenario("flight228", 0, 1);
    check_scenario("flight228", 3, 1);
}

static void roll_matches_truth(void **state)
{
    (void)state;
    check_scenario("roll", 0, 1);
    check_scenario("roll", 11, 1);
}

/* The motion feeds the characteristics stage (ident_motion_char_input):
 * flight228's event is found with eta and xi of the truth, and the wheel
 * frequencies are passed on; the reason codes follow the validity flags. */
static void feeds_the_characteristics(void **state)
{
    (void)state;
    mfx f;
    assert_int_equal(mfx_make(&f, "flight228", 0, 1), 0);
    ident_motion m;
    ident_motion_init(&m);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_motion_compute(&f.rec, &f.gear, NULL, &m, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(m.n_wheels, 2);
    assert_string_equal(m.settings.wheels, "WS_IB, WS_OB");
    size_t i20 = mfx_index(&m, 20.0);
    assert_close(m.wheel_hz[0][i20],
                 testdata_wheel_speed(&f.scn, 0, m.t_s[i20]) / (2 * M_PI), 0.01, 1.0);
    unsigned char *reason = malloc(m.n);
    ident_char_input in;
    ident_motion_char_input(&m, reason, &in);
    assert_int_equal(in.n, m.n);
    assert_true(in.y_c == m.y_c_m && in.psi == m.psi_rad && in.wheel_hz[1] == m.wheel_hz[1]);
    for (size_t i = 0; i < m.n; i++) {
        int rel = (m.valid[i] & IDENT_MOTION_RELIABLE) != 0;
        assert_int_equal(rel && isfinite(m.v_mps[i]), reason[i] == 0);
    }
    assert_int_equal(reason[mfx_index(&m, 18.5)], IDENT_CHAR_LATERAL_INVALID);
    assert_int_equal(reason[0], IDENT_CHAR_UNRELIABLE);
    ident_char_params cp;
    ident_char_params_init(&cp);
    model_tyre_params_init(&cp.tyre, f.scn.a_m, f.scn.sigma_m, f.scn.tp_m);
    ident_char_result r;
    ident_char_result_init(&r);
    assert_int_equal(ident_char_analyse(&in, &cp, &r, err, sizeof err), SHIMMY_OK);
    assert_true(r.n_events >= 1);
    const ident_char_event *e = &r.events[0];
    printf("flight228 through the characteristics: %zu event(s), first %.2f-%.2f s, eta "
           "%.4f m (truth %.4f), xi %.2f deg (truth %.2f), verdict %s\n",
           r.n_events, e->t_start_s, e->t_end_s, e->eta_m.median, f.scn.event.eta_m,
           e->xi_deg.median, f.scn.event.xi_deg, ident_verdict_name(r.verdict));
    assert_true(fabs(e->eta_m.median / f.scn.event.eta_m - 1) < 0.02);
    assert_true(fabs(e->xi_deg.median - f.scn.event.xi_deg) < 1.0);
    assert_int_equal(r.verdict, IDENT_VERDICT_SHIMMY);
    ident_char_result_release(&r);
    free(reason);
    ident_motion_release(&m);
    mfx_release(&f);
}

int test_identify_motion_truth(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shimmy_matches_truth),
        cmocka_unit_test(flight228_matches_truth),
        cmocka_unit_test(roll_matches_truth),
        cmocka_unit_test(feeds_the_characteristics),
    };
    return cmocka_run_group_tests_name("identify/motion_truth", tests, NULL, NULL);
}
