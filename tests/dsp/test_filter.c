/* Causal and zero-phase SOS filtering against SciPy, properties, bad input. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"
#include "tests/dsp/golden.h"
#include "tests/support/test_support.h"

/* The tolerance for filtering: 1e-9 relative per sample; samples
 * below 1e-3 of the signal's peak are compared on that 1e-3 scale. */
#define FILT_TOL 1e-9
#define FLOOR_FRAC 1e-3

static void sosfilt_matches_scipy(void **state)
{
    (void)state;
    golden *g = golden_load("sosfilt.bin");
    assert_non_null(g);
    size_t r, n;
    const double *x = golden_get(g, "x", &r, &n);
    assert_non_null(x);
    double *y = malloc(n * sizeof *y);
    const char *names[] = {"lp4", "hp3"};
    for (int f = 0; f < 2; f++) {
        size_t nsec;
        const double *sos = golden_getf(g, &nsec, NULL, "%s_sos", names[f]);
        const double *zi0 = golden_getf(g, NULL, NULL, "%s_zi0", names[f]);
        const double *yr = golden_getf(g, NULL, NULL, "%s_y_rest", names[f]);
        const double *yz = golden_getf(g, NULL, NULL, "%s_y_zi", names[f]);
        const double *zf = golden_getf(g, NULL, NULL, "%s_zf", names[f]);
        const double *ss = golden_getf(g, NULL, NULL, "%s_ss_zi", names[f]);
        assert_true(sos && zi0 && yr && yz && zf && ss);
        char what[64];
        assert_int_equal(dsp_sosfilt(sos, nsec, x, n, NULL, y, NULL, 0), SHIMMY_OK);
        snprintf(what, sizeof what, "sosfilt %s from rest", names[f]);
        assert_true(golden_compare(what, y, yr, n, FILT_TOL, FLOOR_FRAC * golden_peak(yr, n)));
        double zi[2 * DSP_BUTTER_MAX_SECTIONS];
        memcpy(zi, zi0, 2 * nsec * sizeof *zi);
        assert_int_equal(dsp_sosfilt(sos, nsec, x, n, zi, y, NULL, 0), SHIMMY_OK);
        snprintf(what, sizeof what, "sosfilt %s with zi", names[f]);
        assert_true(golden_compare(what, y, yz, n, FILT_TOL, FLOOR_FRAC * golden_peak(yz, n)));
        snprintf(what, sizeof what, "sosfilt %s final state", names[f]);
        assert_true(golden_compare(what, zi, zf, 2 * nsec, FILT_TOL, golden_peak(zf, 2 * nsec)));
        dsp_sosfilt_zi(sos, nsec, zi);
        snprintf(what, sizeof what, "sosfilt_zi %s", names[f]);
        assert_true(golden_compare(what, zi, ss, 2 * nsec, 1e-12, golden_peak(ss, 2 * nsec)));
        /* in place */
        memcpy(y, x, n * sizeof *y);
        assert_int_equal(dsp_sosfilt(sos, nsec, y, n, NULL, y, NULL, 0), SHIMMY_OK);
        assert_true(golden_compare("sosfilt in place", y, yr, n, FILT_TOL,
                                   FLOOR_FRAC * golden_peak(yr, n)));
    }
    free(y);
    golden_free(g);
}

/* Runs the multi-channel handle with the given threads and padlen on the
 * first nch channels of x and compares with want (nch x n). */
static void check_ff(const char *what, const double *sos, size_t nsec, const double *x,
                     size_t n, size_t nch, size_t threads, size_t padlen, const double *want,
                     int in_place)
{
    dsp_sosfiltfilt *h = NULL;
    char err[SHIMMY_ERRLEN];
    shimmy_status st = dsp_sosfiltfilt_create(sos, nsec, n, nch, threads, padlen, &h, err,
                                              sizeof err);
    if (st != SHIMMY_OK)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(st, SHIMMY_OK);
    double *y = malloc(n * nch * sizeof *y);
    if (in_place) {
        memcpy(y, x, n * nch * sizeof *y);
        dsp_sosfiltfilt_execute(h, y, y);
    } else {
        dsp_sosfiltfilt_execute(h, x, y);
    }
    char label[128];
    snprintf(label, sizeof label, "%s (%zu ch, %zu threads%s)", what, nch,
             dsp_sosfiltfilt_get_threads(h), in_place ? ", in place" : "");
    int ok = 1;
    for (size_t c = 0; c < nch; c++) {
        const double *w = want + c * n;
        double e = golden_worst(y + c * n, w, n, FLOOR_FRAC * golden_peak(w, n));
        if (!(e <= FILT_TOL)) {
            fprintf(stderr, "%s: channel %zu error %.3g\n", label, c, e);
            ok = 0;
        }
    }
    if (ok)
        golden_compare(label, y, want, n * nch, FILT_TOL, FLOOR_FRAC * golden_peak(want, n * nch));
    /* A second run gives the same result (state is reset each time). */
    double *y2 = malloc(n * nch * sizeof *y2);
    dsp_sosfiltfilt_execute(h, x, y2);
    if (!in_place)
        assert_memory_equal(y, y2, n * nch * sizeof *y);
    free(y2);
    free(y);
    dsp_sosfiltfilt_destroy(h);
    assert_true(ok);
}

static void sosfiltfilt_matches_scipy(void **state)
{
    (void)state;
    golden *g = golden_load("sosfiltfilt.bin");
    assert_non_null(g);
    size_t nch, n;
    const double *x = golden_get(g, "x", &nch, &n);
    assert_non_null(x);
    const char *names[] = {"hp4", "lp3", "bp2"};
    for (int f = 0; f < 3; f++) {
        size_t nsec;
        const double *sos = golden_getf(g, &nsec, NULL, "%s_sos", names[f]);
        const double *want = golden_getf(g, NULL, NULL, "%s_y", names[f]);
        assert_true(sos && want);
        char what[64];
        snprintf(what, sizeof what, "sosfiltfilt %s", names[f]);
        check_ff(what, sos, nsec, x, n, nch, 1, DSP_PADLEN_DEFAULT, want, 0);
        check_ff(what, sos, nsec, x, n, nch, 2, DSP_PADLEN_DEFAULT, want, 0);
        check_ff(what, sos, nsec, x, n, nch, 0, DSP_PADLEN_DEFAULT, want, 1);
        check_ff(what, sos, nsec, x, n, 1, 1, DSP_PADLEN_DEFAULT, want, 0);
        check_ff(what, sos, nsec, x, n, 4, 3, DSP_PADLEN_DEFAULT, want, 0);
        /* the one-shot form */
        double *y = malloc(n * sizeof *y);
        assert_int_equal(dsp_sosfiltfilt_once(sos, nsec, x + 2 * n, n, y, NULL, 0), SHIMMY_OK);
        assert_true(golden_compare("sosfiltfilt_once", y, want + 2 * n, n, FILT_TOL,
                                   FLOOR_FRAC * golden_peak(want + 2 * n, n)));
        free(y);
    }
    size_t nsec;
    const double *sos = golden_get(g, "hp4_sos", &nsec, NULL);
    check_ff("sosfiltfilt hp4 padlen 0", sos, nsec, x, n, 2, 2, 0,
             golden_get(g, "hp4_pad0_y", NULL, NULL), 0);
    check_ff("sosfiltfilt hp4 padlen 50", sos, nsec, x, n, 2, 1, 50,
             golden_get(g, "hp4_pad50_y", NULL, NULL), 0);
    /* SciPy's default padlen: 3 (2 nsec + 1), less one per first-order
     * section (lp3 has one: b2 = a2 = 0). */
    assert_int_equal(dsp_sosfiltfilt_padlen_default(sos, nsec), 15);
    const double *lp3 = golden_get(g, "lp3_sos", &nsec, NULL);
    assert_int_equal(dsp_sosfiltfilt_padlen_default(lp3, nsec), 12);
    golden_free(g);
}

/* Zero phase: the steady-state output for a sinusoid is the input scaled by
 * |H|^2 with no shift, checked by correlation against sin and cos over an
 * integer number of periods in the interior. */
static void zero_phase_has_no_phase_shift(void **state)
{
    (void)state;
    const double fs = 1000, f0 = 12.5, fc = 10;
    const size_t n = 8000;
    double sos[6 * DSP_BUTTER_MAX_SECTIONS];
    size_t nsec;
    assert_int_equal(dsp_butter(4, DSP_HIGHPASS, fc, 0, fs, sos, &nsec, NULL, 0), SHIMMY_OK);
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    for (size_t i = 0; i < n; i++)
        x[i] = sin(2 * M_PI * f0 * (double)i / fs + 0.3);
    assert_int_equal(dsp_sosfiltfilt_once(sos, nsec, x, n, y, NULL, 0), SHIMMY_OK);
    double sc = 0, cc = 0;
    size_t i0 = 2000, len = 4000; /* 50 periods */
    for (size_t i = i0; i < i0 + len; i++) {
        double ph = 2 * M_PI * f0 * (double)i / fs + 0.3;
        sc += y[i] * sin(ph);
        cc += y[i] * cos(ph);
    }
    double amp = 2 * hypot(sc, cc) / (double)len, phase = atan2(cc, sc);
    double re, im;
    dsp_sos_response(sos, nsec, f0, fs, &re, &im);
    double h2 = re * re + im * im;
    /* The causal filter alone shifts this frequency by tens of degrees. */
    assert_true(fabs(atan2(im, re)) > 0.5);
    print_message("zero-phase at %.1f Hz: phase %.2e rad, gain %.9f (|H|^2 %.9f)\n", f0, phase,
                  amp, h2);
    assert_true(fabs(phase) < 1e-6);
    assert_close(amp, h2, 1e-6, 0);
    free(x);
    free(y);
}

static void bad_filter_parameters_are_refused(void **state)
{
    (void)state;
    double sos[6 * DSP_BUTTER_MAX_SECTIONS];
    size_t nsec;
    assert_int_equal(dsp_butter(4, DSP_HIGHPASS, 1, 0, 100, sos, &nsec, NULL, 0), SHIMMY_OK);
    dsp_sosfiltfilt *h = (dsp_sosfiltfilt *)&h;
    char err[SHIMMY_ERRLEN];
    /* n <= padlen (15 for two sections) */
    assert_int_equal(dsp_sosfiltfilt_create(sos, nsec, 15, 1, 1, DSP_PADLEN_DEFAULT, &h, err,
                                            sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_null(h);
    print_message("message: %s\n", err);
    assert_non_null(strstr(err, "15 samples per channel, but the signal must be longer than "
                                "the padding length 15"));
    assert_int_equal(dsp_sosfiltfilt_create(sos, nsec, 100, 1, 1, 100, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_int_equal(dsp_sosfiltfilt_create(sos, nsec, 100, 0, 1, DSP_PADLEN_DEFAULT, &h, err,
                                            sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "at least one channel"));
    double integ[6] = {1, 0, 0, 1, -1, 0}; /* y[n] = x[n] + y[n-1]: pole at 1 */
    assert_int_equal(dsp_sosfiltfilt_create(integ, 1, 100, 1, 1, DSP_PADLEN_DEFAULT, &h, err,
                                            sizeof err),
                     SHIMMY_ERR_INVALID);
    print_message("message: %s\n", err);
    assert_non_null(strstr(err, "pole at z = 1"));
    sos[3] = 0.5;
    assert_int_equal(dsp_sosfilt(sos, nsec, sos, 1, NULL, sos + 1, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "a0 must be 1"));
    double x[20] = {0}, y[20];
    assert_int_equal(dsp_sosfiltfilt_once(integ, 1, x, 20, y, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    dsp_sosfiltfilt_destroy(NULL);
}

/* The channels shared among more workers than full blocks (2 channels on
 * 2 threads: a block each) give the same result bit for bit as one thread,
 * in and out of place: a lane's arithmetic does not depend on the others. */
static void sosfiltfilt_threads_change_no_bit(void **state)
{
    (void)state;
    golden *g = golden_load("sosfiltfilt.bin");
    assert_non_null(g);
    size_t nch, n, nsec;
    const double *x = golden_get(g, "x", &nch, &n);
    const double *sos = golden_get(g, "hp4_sos", &nsec, NULL);
    assert_true(x != NULL && sos != NULL && nch >= 3);
    double *ref = malloc(nch * n * sizeof *ref), *y = malloc(nch * n * sizeof *y);
    assert_true(ref != NULL && y != NULL);
    char err[SHIMMY_ERRLEN];
    for (size_t m = 1; m <= nch; m++) {
        dsp_sosfiltfilt *h = NULL;
        assert_int_equal(dsp_sosfiltfilt_create(sos, nsec, n, m, 1, DSP_PADLEN_DEFAULT, &h,
                                                err, sizeof err),
                         SHIMMY_OK);
        dsp_sosfiltfilt_execute(h, x, ref);
        dsp_sosfiltfilt_destroy(h);
        for (size_t t = 2; t <= 5; t++) {
            assert_int_equal(dsp_sosfiltfilt_create(sos, nsec, n, m, t, DSP_PADLEN_DEFAULT,
                                                    &h, err, sizeof err),
                             SHIMMY_OK);
            /* the channels are shared: ceil(m / t) per block (fewer than
             * the 4 lanes), a worker per block */
            size_t per = (m + t - 1) / t, nb = (m + per - 1) / per;
            assert_int_equal(dsp_sosfiltfilt_get_threads(h), nb < t ? nb : t);
            assert_true(m == 1 || dsp_sosfiltfilt_get_threads(h) > 1);
            dsp_sosfiltfilt_execute(h, x, y);
            assert_memory_equal(y, ref, m * n * sizeof *y);
            memcpy(y, x, m * n * sizeof *y);
            dsp_sosfiltfilt_execute(h, y, y);
            assert_memory_equal(y, ref, m * n * sizeof *y);
            dsp_sosfiltfilt_destroy(h);
        }
    }
    free(ref);
    free(y);
    golden_free(g);
}

int test_dsp_filter(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sosfilt_matches_scipy),
        cmocka_unit_test(sosfiltfilt_matches_scipy),
        cmocka_unit_test(sosfiltfilt_threads_change_no_bit),
        cmocka_unit_test(zero_phase_has_no_phase_shift),
        cmocka_unit_test(bad_filter_parameters_are_refused),
    };
    return cmocka_run_group_tests_name("dsp/filter", tests, NULL, NULL);
}
