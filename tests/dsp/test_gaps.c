/* NaN runs: bridging short gaps, splitting at long ones. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"
#include "tests/support/test_support.h"

static void bridges_short_and_splits_long(void **state)
{
    (void)state;
    enum { N = 40 };
    double x[N], y[N];
    for (int i = 0; i < N; i++)
        x[i] = 2.0 + 0.5 * i;
    /* edge run [0,2), short run [10,13), long run [20,30), single [35] */
    x[0] = x[1] = NAN;
    x[10] = x[11] = x[12] = NAN;
    for (int i = 20; i < 30; i++)
        x[i] = NAN;
    x[35] = INFINITY;
    dsp_gaps g;
    dsp_gaps_init(&g);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(dsp_gaps_process(x, NULL, N, 3, DSP_INTERP_LINEAR, 1, y, &g, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(g.n_runs, 4);
    assert_int_equal(g.n_bridged_runs, 2);
    assert_int_equal(g.n_bridged_samples, 4);
    assert_int_equal(g.n_invalid, 12);
    assert_int_equal(g.nseg, 2);
    assert_int_equal(g.seg[0].start, 2);
    assert_int_equal(g.seg[0].len, 18);
    assert_int_equal(g.seg[1].start, 30);
    assert_int_equal(g.seg[1].len, 10);
    for (int i = 10; i < 13; i++)
        assert_close(y[i], 2.0 + 0.5 * i, 1e-14, 0); /* linear is exact on a line */
    assert_close(y[35], 2.0 + 0.5 * 35, 1e-14, 0);
    assert_true(isnan(y[0]) && isnan(y[25]));
    /* x untouched */
    assert_true(isnan(x[10]));
    /* min_len drops the short tail segment and counts it */
    assert_int_equal(dsp_gaps_process(x, NULL, N, 3, DSP_INTERP_LINEAR, 11, y, &g, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(g.nseg, 1);
    assert_int_equal(g.n_short_dropped, 1);
    /* max_bridge 0: nothing bridged, five segments */
    assert_int_equal(dsp_gaps_process(x, NULL, N, 0, DSP_INTERP_LINEAR, 1, y, &g, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(g.n_bridged_runs, 0);
    assert_int_equal(g.nseg, 4);
    dsp_gaps_release(&g);
    dsp_gaps_release(&g); /* twice is harmless */
}

static void cubic_is_exact_on_a_cubic(void **state)
{
    (void)state;
    enum { N = 30 };
    double x[N], y[N], want[N];
    for (int i = 0; i < N; i++) {
        double t = 0.1 * i;
        want[i] = x[i] = 1 - 2 * t + 0.5 * t * t - 0.3 * t * t * t;
    }
    for (int i = 12; i < 17; i++)
        x[i] = NAN;
    x[1] = NAN; /* one-sample run with only one valid sample on its left */
    dsp_gaps g;
    dsp_gaps_init(&g);
    assert_int_equal(dsp_gaps_process(x, NULL, N, 5, DSP_INTERP_CUBIC, 1, y, &g, NULL, 0),
                     SHIMMY_OK);
    assert_int_equal(g.n_bridged_runs, 2);
    assert_int_equal(g.nseg, 1);
    for (int i = 12; i < 17; i++)
        assert_close(y[i], want[i], 1e-12, 1);
    /* x[0] alone is not enough for the cubic's left side at [1]: linear */
    assert_close(y[1], 0.5 * (want[0] + want[2]), 1e-14, 1);
    /* linear on a cubic is not exact: the method matters */
    assert_int_equal(dsp_gaps_process(x, NULL, N, 5, DSP_INTERP_LINEAR, 1, y, &g, NULL, 0),
                     SHIMMY_OK);
    assert_true(fabs(y[14] - want[14]) > 1e-3);
    dsp_gaps_release(&g);
}

static void flags_mark_clipping_and_in_place(void **state)
{
    (void)state;
    enum { N = 12 };
    double x[N];
    unsigned char fl[N] = {0};
    for (int i = 0; i < N; i++)
        x[i] = (double)i;
    fl[5] = fl[6] = 2; /* clipped */
    dsp_gaps g;
    dsp_gaps_init(&g);
    assert_int_equal(dsp_gaps_process(x, fl, N, 1, DSP_INTERP_LINEAR, 1, x, &g, NULL, 0),
                     SHIMMY_OK);
    assert_int_equal(g.n_runs, 1);
    assert_int_equal(g.n_bridged_runs, 0); /* 2 > max_bridge 1 */
    assert_int_equal(g.nseg, 2);
    assert_true(isnan(x[5]) && isnan(x[6]));
    assert_int_equal(dsp_gaps_process(x, NULL, N, 2, (dsp_interp)9, 1, x, &g, NULL, 0),
                     SHIMMY_ERR_INVALID);
    assert_int_equal(g.nseg, 0);
    /* all invalid: no segment */
    double z[3] = {NAN, NAN, NAN};
    assert_int_equal(dsp_gaps_process(z, NULL, 3, 5, DSP_INTERP_CUBIC, 1, z, &g, NULL, 0),
                     SHIMMY_OK);
    assert_int_equal(g.nseg, 0);
    assert_int_equal(g.n_bridged_runs, 0);
    assert_int_equal(g.n_invalid, 3);
    dsp_gaps_release(&g);
}

int test_dsp_gaps(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bridges_short_and_splits_long),
        cmocka_unit_test(cubic_is_exact_on_a_cubic),
        cmocka_unit_test(flags_mark_clipping_and_in_place),
    };
    return cmocka_run_group_tests_name("dsp/gaps", tests, NULL, NULL);
}
