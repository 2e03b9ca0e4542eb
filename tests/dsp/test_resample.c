/* Polyphase resampling against scipy.signal.resample_poly; rational
 * approximation; bad input. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"
#include "tests/dsp/golden.h"
#include "tests/support/test_support.h"

/* The tolerance: 1e-9 relative per sample (samples below 1e-3 of
 * the peak on that scale). */
#define RES_TOL 1e-9

static void resample_matches_scipy(void **state)
{
    (void)state;
    golden *g = golden_load("resample.bin");
    assert_non_null(g);
    size_t n;
    const double *x = golden_get(g, "x", NULL, &n);
    const double *cnt = golden_get(g, "count", NULL, NULL);
    assert_true(x && cnt);
    for (int c = 0; c < (int)cnt[0]; c++) {
        const double *ud = golden_getf(g, NULL, NULL, "ud%d", c);
        size_t nout;
        const double *want = golden_getf(g, NULL, &nout, "y%d", c);
        assert_true(ud && want);
        dsp_resample *h = NULL;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(dsp_resample_create((size_t)ud[0], (size_t)ud[1], n, &h, err, sizeof err),
                         SHIMMY_OK);
        assert_int_equal(dsp_resample_nout(h), nout);
        double *y = malloc(nout * sizeof *y);
        dsp_resample_execute(h, x, y);
        char what[64];
        snprintf(what, sizeof what, "resample_poly up %d down %d", (int)ud[0], (int)ud[1]);
        assert_true(golden_compare(what, y, want, nout, RES_TOL, 1e-3 * golden_peak(want, nout)));
        free(y);
        dsp_resample_destroy(h);
    }
    golden_free(g);
}

static void rational_approximation(void **state)
{
    (void)state;
    size_t up, down;
    double e;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(dsp_rational_approx(2048.0 / 1000.0, 1000, 0, &up, &down, &e, err,
                                         sizeof err),
                     SHIMMY_OK);
    assert_int_equal(up, 256);
    assert_int_equal(down, 125);
    assert_true(e == 0);
    assert_int_equal(dsp_rational_approx(44100.0 / 48000.0, 1000, 0, &up, &down, NULL, err,
                                         sizeof err),
                     SHIMMY_OK);
    assert_int_equal(up, 147);
    assert_int_equal(down, 160);
    /* pi with factors <= 1000 within 1e-6: 355/113 */
    assert_int_equal(dsp_rational_approx(M_PI, 1000, 1e-6, &up, &down, &e, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(up, 355);
    assert_int_equal(down, 113);
    assert_true(e < 1e-6);
    /* ... but not within 1e-9 */
    assert_int_equal(dsp_rational_approx(M_PI, 1000, 1e-9, &up, &down, &e, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    print_message("message: %s\n", err);
    assert_non_null(strstr(err, "no rational approximation with factors <= 1000"));
    assert_int_equal(dsp_rational_approx(0, 1000, 1e-9, &up, &down, &e, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_int_equal(dsp_rational_approx(NAN, 1000, 1e-9, &up, &down, &e, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    /* 3 within 0: 3/1 */
    assert_int_equal(dsp_rational_approx(3, 10, 0, &up, &down, &e, err, sizeof err), SHIMMY_OK);
    assert_int_equal(up, 3);
    assert_int_equal(down, 1);
}

/* A band-limited sinusoid resampled keeps its values (interior). */
static void resample_preserves_a_slow_sine(void **state)
{
    (void)state;
    const size_t n = 3000;
    const double fs = 1000, f0 = 13;
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++)
        x[i] = sin(2 * M_PI * f0 * (double)i / fs);
    dsp_resample *h = NULL;
    assert_int_equal(dsp_resample_create(256, 125, n, &h, NULL, 0), SHIMMY_OK);
    size_t nout = dsp_resample_nout(h);
    assert_int_equal(nout, 6144);
    double *y = malloc(nout * sizeof *y), worst = 0;
    dsp_resample_execute(h, x, y);
    for (size_t m = 500; m < nout - 500; m++) {
        double e = fabs(y[m] - sin(2 * M_PI * f0 * (double)m / 2048.0));
        if (e > worst)
            worst = e;
    }
    print_message("resample 1000 -> 2048 Hz: interior error %.2e\n", worst);
    assert_true(worst < 2e-3); /* Kaiser beta 5 design: passband ripple ~1e-3 */
    free(x);
    free(y);
    dsp_resample_destroy(h);
}

static void resample_bad_parameters(void **state)
{
    (void)state;
    dsp_resample *h = (dsp_resample *)&h;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(dsp_resample_create(0, 3, 10, &h, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_null(h);
    assert_non_null(strstr(err, "up = 0, down = 3 must be >= 1"));
    assert_int_equal(dsp_resample_create(2, 3, 0, &h, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "no input samples"));
    assert_int_equal(dsp_resample_create(10007, 3, 10, &h, err, sizeof err), SHIMMY_ERR_INVALID);
    print_message("message: %s\n", err);
    assert_non_null(strstr(err, "exceed"));
    /* reduced by the gcd first: 20000/10000 = 2/1 is fine */
    assert_int_equal(dsp_resample_create(20000, 10000, 10, &h, err, sizeof err), SHIMMY_OK);
    assert_int_equal(dsp_resample_nout(h), 20);
    dsp_resample_destroy(h);
    dsp_resample_destroy(NULL);
}

int test_dsp_resample(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(resample_matches_scipy),
        cmocka_unit_test(rational_approximation),
        cmocka_unit_test(resample_preserves_a_slow_sine),
        cmocka_unit_test(resample_bad_parameters),
    };
    return cmocka_run_group_tests_name("dsp/resample", tests, NULL, NULL);
}
