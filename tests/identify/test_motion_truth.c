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

int test_identify_motion_truth(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shimmy_matches_truth),
        cmocka_unit_test(flight228_matches_truth),
        cmocka_unit_test(roll_matches_truth),
    };
    return cmocka_run_group_tests_name("identify/motion_truth", tests, NULL, NULL);
}
