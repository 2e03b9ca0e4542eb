/* Butterworth design: SciPy's SOS to 1e-12, the -3 dB corner, bad input. */
#include <math.h>
#include <string.h>

#include "dsp/dsp.h"
#include "tests/dsp/golden.h"
#include "tests/support/test_support.h"

/* Relative tolerance on each SOS coefficient against SciPy (the issue asks
 * ~1e-12); coefficients below 1e-3 of the largest of their polynomial are
 * compared with that 1e-3 as the scale. */
#define SOS_TOL 1e-12

static void butter_matches_scipy(void **state)
{
    (void)state;
    golden *g = golden_load("butter.bin");
    assert_non_null(g);
    const double *cnt = golden_get(g, "count", NULL, NULL);
    assert_non_null(cnt);
    double worst = 0;
    int ncase = 0;
    for (int i = 0; i < (int)cnt[0]; i++) {
        const double *meta = golden_getf(g, NULL, NULL, "meta%d", i);
        size_t rows, cols;
        const double *want = golden_getf(g, &rows, &cols, "sos%d", i);
        assert_non_null(meta);
        assert_non_null(want);
        assert_int_equal(cols, 6);
        double sos[6 * DSP_BUTTER_MAX_SECTIONS];
        size_t nsec = 0;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(dsp_butter((int)meta[0], (dsp_btype)(int)meta[1], meta[2], meta[3],
                                    meta[4], sos, &nsec, err, sizeof err),
                         SHIMMY_OK);
        assert_int_equal(nsec, rows);
        assert_int_equal(nsec, dsp_butter_nsec((int)meta[0], (dsp_btype)(int)meta[1]));
        for (size_t s = 0; s < nsec; s++) {
            const double *w = want + 6 * s;
            double eb = golden_worst(sos + 6 * s, w, 3, 1e-3 * golden_peak(w, 3));
            double ea = golden_worst(sos + 6 * s + 3, w + 3, 3, 1e-3 * golden_peak(w + 3, 3));
            double e = eb > ea ? eb : ea;
            if (!(e <= SOS_TOL))
                fprintf(stderr, "butter order %d type %d section %zu: error %.3g\n",
                        (int)meta[0], (int)meta[1], s, e);
            if (!(e <= worst))
                worst = e;
        }
        ncase++;
    }
    print_message("butter: %d designs, max relative coefficient error %.2e (tolerance %.0e)\n",
                  ncase, worst, SOS_TOL);
    assert_true(worst <= SOS_TOL);
    golden_free(g);
}

/* Pre-warping puts the corner exactly at -3 dB (|H| = 1/sqrt 2) whatever the
 * order; a band-pass has unit gain at the geometric centre of the warped
 * edges, and a band-stop zero gain there. */
static void corner_is_minus_3db(void **state)
{
    (void)state;
    double sos[6 * DSP_BUTTER_MAX_SECTIONS], re, im;
    size_t nsec;
    for (int n = 1; n <= DSP_BUTTER_MAX_ORDER; n++) {
        assert_int_equal(dsp_butter(n, DSP_HIGHPASS, 0.7, 0, 2048, sos, &nsec, NULL, 0),
                         SHIMMY_OK);
        dsp_sos_response(sos, nsec, 0.7, 2048, &re, &im);
        assert_close(hypot(re, im), M_SQRT1_2, 1e-9, 0);
        dsp_sos_response(sos, nsec, 1000, 2048, &re, &im);
        assert_close(hypot(re, im), 1, 1e-9, 0);
        assert_int_equal(dsp_butter(n, DSP_LOWPASS, 300, 0, 1000, sos, &nsec, NULL, 0),
                         SHIMMY_OK);
        dsp_sos_response(sos, nsec, 300, 1000, &re, &im);
        assert_close(hypot(re, im), M_SQRT1_2, 1e-9, 0);
        dsp_sos_response(sos, nsec, 0, 1000, &re, &im);
        assert_close(hypot(re, im), 1, 1e-12, 0);
        assert_int_equal(dsp_butter(n, DSP_BANDPASS, 10, 20, 200, sos, &nsec, NULL, 0),
                         SHIMMY_OK);
        dsp_sos_response(sos, nsec, 10, 200, &re, &im);
        assert_close(hypot(re, im), M_SQRT1_2, 1e-9, 0);
        dsp_sos_response(sos, nsec, 20, 200, &re, &im);
        assert_close(hypot(re, im), M_SQRT1_2, 1e-9, 0);
        double w1 = tan(M_PI * 10 / 200), w2 = tan(M_PI * 20 / 200);
        double fc = atan(sqrt(w1 * w2)) * 200 / M_PI;
        dsp_sos_response(sos, nsec, fc, 200, &re, &im);
        assert_close(hypot(re, im), 1, 1e-9, 0);
        assert_int_equal(dsp_butter(n, DSP_BANDSTOP, 10, 20, 200, sos, &nsec, NULL, 0),
                         SHIMMY_OK);
        dsp_sos_response(sos, nsec, fc, 200, &re, &im);
        assert_true(hypot(re, im) < 1e-9);
    }
}

static void expect_invalid(int order, dsp_btype type, double f1, double f2, double fs,
                           const char *needle)
{
    double sos[6 * DSP_BUTTER_MAX_SECTIONS];
    size_t nsec = 99;
    char err[SHIMMY_ERRLEN] = "";
    assert_int_equal(dsp_butter(order, type, f1, f2, fs, sos, &nsec, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    print_message("message: %s\n", err);
    assert_non_null(strstr(err, needle));
    assert_int_equal(nsec, 0);
}

static void invalid_designs_are_refused(void **state)
{
    (void)state;
    expect_invalid(0, DSP_LOWPASS, 10, 0, 100, "order 0 is out of range 1..10");
    expect_invalid(11, DSP_HIGHPASS, 10, 0, 100, "order 11 is out of range 1..10");
    expect_invalid(4, DSP_LOWPASS, 50, 0, 100, "corner 50 Hz must be in (0, 50) Hz");
    expect_invalid(4, DSP_HIGHPASS, 70, 0, 100, "below the Nyquist frequency");
    expect_invalid(4, DSP_HIGHPASS, 0, 0, 100, "corner 0 Hz");
    expect_invalid(4, DSP_HIGHPASS, NAN, 0, 100, "corner nan Hz");
    expect_invalid(4, DSP_LOWPASS, 10, 0, 0, "sample rate 0 Hz must be positive");
    expect_invalid(4, DSP_BANDPASS, 20, 10, 100, "upper band edge 10 Hz must be in (20, 50)");
    expect_invalid(4, DSP_BANDSTOP, 20, 50, 100, "upper band edge 50 Hz");
    expect_invalid(4, (dsp_btype)7, 20, 30, 100, "unknown filter type 7");
    assert_int_equal(dsp_butter_nsec(0, DSP_LOWPASS), 0);
    assert_int_equal(dsp_butter_nsec(5, DSP_LOWPASS), 3);
    assert_int_equal(dsp_butter_nsec(5, DSP_BANDPASS), 5);
}

static void sos_check_reports_the_section(void **state)
{
    (void)state;
    double sos[12] = {1, 0, 0, 1, 0, 0, 1, 0, 0, 2, 0, 0};
    char err[SHIMMY_ERRLEN];
    assert_int_equal(dsp_sos_check(sos, 2, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "section 1 has a0 = 2; a0 must be 1"));
    sos[9] = 1;
    sos[4] = INFINITY;
    assert_int_equal(dsp_sos_check(sos, 2, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "section 0 coefficient 4 is not finite"));
    assert_int_equal(dsp_sos_check(sos, 0, err, sizeof err), SHIMMY_ERR_INVALID);
}

int test_dsp_butter(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(butter_matches_scipy),
        cmocka_unit_test(corner_is_minus_3db),
        cmocka_unit_test(invalid_designs_are_refused),
        cmocka_unit_test(sos_check_reports_the_section),
    };
    return cmocka_run_group_tests_name("dsp/butter", tests, NULL, NULL);
}
