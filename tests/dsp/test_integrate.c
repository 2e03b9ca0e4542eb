/* Integration: cumulative trapezoid against SciPy, frequency-domain
 * integration against closed-form derivatives, the double-integration chain
 * on a known sinusoid, bad input. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"
#include "tests/dsp/golden.h"
#include "tests/support/test_support.h"

static void cumtrapz_matches_scipy(void **state)
{
    (void)state;
    golden *g = golden_load("integrate.bin");
    assert_non_null(g);
    size_t n;
    const double *x = golden_get(g, "x", NULL, &n);
    const double *dt = golden_get(g, "dt", NULL, NULL);
    const double *want = golden_get(g, "y", NULL, NULL);
    assert_true(x && dt && want);
    double *y = malloc(n * sizeof *y);
    dsp_cumtrapz(x, n, dt[0], y);
    /* Same operations in the same order as SciPy: tolerance 1e-12. */
    assert_true(golden_compare("cumulative_trapezoid", y, want, n, 1e-12,
                               1e-3 * golden_peak(want, n)));
    memcpy(y, x, n * sizeof *y);
    dsp_cumtrapz(y, n, dt[0], y); /* in place */
    assert_true(golden_compare("cumulative_trapezoid in place", y, want, n, 1e-12,
                               1e-3 * golden_peak(want, n)));
    free(y);
    golden_free(g);
}

static void detrend_and_taper(void **state)
{
    (void)state;
    double x[101];
    for (int i = 0; i < 101; i++)
        x[i] = 3.0 - 0.25 * i;
    dsp_detrend_apply(x, 101, DSP_DETREND_LINEAR);
    for (int i = 0; i < 101; i++)
        assert_true(fabs(x[i]) < 1e-12);
    for (int i = 0; i < 101; i++)
        x[i] = 3.0 + (i % 2);
    dsp_detrend_apply(x, 101, DSP_DETREND_MEAN);
    assert_close(x[0], -50.0 / 101, 1e-12, 0);
    for (int i = 0; i < 101; i++)
        x[i] = 1;
    dsp_taper_cosine(x, 101, 10);
    assert_close(x[0], 0.5 * (1 - cos(M_PI * 0.5 / 10)), 1e-14, 0);
    assert_close(x[100], x[0], 1e-15, 0);
    assert_close(x[9] + x[0], 1, 1e-14, 0); /* symmetric ramp */
    assert_close(x[10], 1, 0, 0);
    assert_close(x[90], 1, 0, 0);
}

/* A Gaussian-windowed sinusoid d(t) and its closed-form derivatives. */
typedef struct burst { double tc, s, w; } burst;
static void burst_eval(const burst *b, double t, double *d, double *d1, double *d2)
{
    double u = (t - b->tc) / (b->s * b->s);
    double g = exp(-(t - b->tc) * (t - b->tc) / (2 * b->s * b->s));
    double g1 = -u * g, g2 = (u * u - 1 / (b->s * b->s)) * g;
    double sn = sin(b->w * t), cs = cos(b->w * t);
    *d = g * sn;
    *d1 = g1 * sn + b->w * g * cs;
    *d2 = g2 * sn + 2 * b->w * g1 * cs - b->w * b->w * g * sn;
}

static void fdint_recovers_closed_form(void **state)
{
    (void)state;
    const double fs = 512;
    const size_t n = 5000; /* not a 7-smooth size: nfft is padded */
    burst b = {4.9, 0.5, 2 * M_PI * 12.0};
    double *acc = malloc(n * sizeof *acc), *vel = malloc(n * sizeof *vel),
           *dis = malloc(n * sizeof *dis), *y = malloc(n * sizeof *y);
    for (size_t i = 0; i < n; i++)
        burst_eval(&b, (double)i / fs, &dis[i], &vel[i], &acc[i]);
    for (int k = 1; k <= 2; k++) {
        dsp_fdint *h = NULL;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(dsp_fdint_create(n, fs, k, 1.0, 2.0, &h, err, sizeof err), SHIMMY_OK);
        size_t nfft = dsp_fdint_get_nfft(h);
        assert_true(nfft >= n + n / 2);
        assert_int_equal(nfft, dsp_fftsize_good(nfft));
        dsp_fdint_execute(h, acc, y);
        const double *want = k == 1 ? vel : dis;
        double pk = golden_peak(want, n), worst = 0;
        for (size_t i = 0; i < n; i++)
            if (fabs(y[i] - want[i]) > worst)
                worst = fabs(y[i] - want[i]);
        print_message("fdint k=%d (nfft %zu): max error %.2e of peak\n", k, nfft, worst / pk);
        /* Spectral leakage of the burst below 2 Hz is ~exp(-200): the
         * error is rounding only. */
        assert_true(worst <= 1e-9 * pk);
        dsp_fdint_destroy(h);
    }
    free(acc);
    free(vel);
    free(dis);
    free(y);
}

static void fdint_bad_parameters(void **state)
{
    (void)state;
    dsp_fdint *h = (dsp_fdint *)&h;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(dsp_fdint_create(100, 100, 3, 1, 2, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_null(h);
    assert_non_null(strstr(err, "order 3 must be 1 or 2"));
    assert_int_equal(dsp_fdint_create(100, 100, 1, 2, 1, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    print_message("message: %s\n", err);
    assert_non_null(strstr(err, "transition band [2, 1] Hz"));
    assert_int_equal(dsp_fdint_create(100, 100, 1, 1, 60, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_int_equal(dsp_fdint_create(1, 100, 1, 1, 2, &h, err, sizeof err), SHIMMY_ERR_INVALID);
    dsp_fdint_destroy(NULL);
}

/* Amplitude and phase (rad) of the f0 component of y over [i0, i0 + len),
 * an integer number of periods, relative to sin(w t). */
static void fit_sine(const double *y, double fs, double f0, size_t i0, size_t len,
                     double *amp, double *phase)
{
    double sc = 0, cc = 0;
    for (size_t i = i0; i < i0 + len; i++) {
        double ph = 2 * M_PI * f0 * (double)i / fs;
        sc += y[i] * sin(ph);
        cc += y[i] * cos(ph);
    }
    *amp = 2 * hypot(sc, cc) / (double)len;
    *phase = atan2(cc, sc);
}

/*
 * Lateral and yaw displacements with a known amplitude ratio and phase
 * (xi = 220 deg, as in the thesis's section 6.1), turned into accelerations
 * with a bias and a linear drift added; the chain must recover amplitude
 * and phase in the interior, identically for both channels.
 */
static void dblint_recovers_known_sinusoid(void **state)
{
    (void)state;
    const double fs = 1024, f0 = 12.5, fc = 1.0, T = 24;
    const size_t n = (size_t)(T * fs), nch = 5;
    const double w = 2 * M_PI * f0, xi = 220 * M_PI / 180;
    const double amp_y = 0.004, amp_psi = 0.01;
    double *acc = malloc(n * nch * sizeof *acc), *dis = malloc(n * nch * sizeof *dis),
           *vel = malloc(n * nch * sizeof *vel);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / fs;
        acc[i] = -w * w * amp_y * sin(w * t + xi) + 0.3 + 0.02 * t;       /* y_c  */
        acc[n + i] = -w * w * amp_psi * sin(w * t) - 0.1 - 0.005 * t;     /* psi  */
        acc[2 * n + i] = 2 * acc[i];      /* exact copies (x2) in other blocks */
        acc[3 * n + i] = acc[n + i];
        acc[4 * n + i] = acc[i];
    }
    dsp_dblint_params p;
    dsp_dblint_params_default(&p, fc);
    dsp_dblint *h = NULL;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(dsp_dblint_create(&p, fs, n, nch, 2, &h, err, sizeof err), SHIMMY_OK);
    dsp_dblint_execute(h, acc, vel, dis);
    double edge = dsp_dblint_unreliable_s(h);
    assert_close(edge, 1.0 + 3.0, 1e-12, 0); /* taper 1/fc + 3 periods of fc */
    size_t i0 = (size_t)(edge * fs), len = (size_t)((T - 2 * edge) * f0 + 1e-9);
    len = (size_t)((double)len * fs / f0 + 0.5); /* whole periods */
    double gain = dsp_dblint_gain(h, f0);
    double ay, py, ap, pp, av, pv;
    fit_sine(dis, fs, f0, i0, len, &ay, &py);
    fit_sine(dis + n, fs, f0, i0, len, &ap, &pp);
    fit_sine(vel + n, fs, f0, i0, len, &av, &pv);
    double dphi = fmod(py - pp + 4 * M_PI, 2 * M_PI);
    print_message("dblint: gain %.6f, y amp %.6e (true %.6e), psi amp %.6e, xi %.5f deg\n", gain,
                  ay, amp_y, ap, dphi * 180 / M_PI);
    /* Amplitude within 1e-4 once the documented chain gain is applied, and
     * within 0.2 % without; phase within 0.01 deg; the ratio eta exact. */
    assert_close(ay, amp_y * gain, 1e-4, 0);
    assert_close(ap, amp_psi * gain, 1e-4, 0);
    assert_close(ay, amp_y, 2e-3, 0);
    assert_close(ay / ap, amp_y / amp_psi, 1e-6, 0);
    assert_true(fabs(dphi - xi) < 0.01 * M_PI / 180);
    assert_true(fabs(pp) < 0.01 * M_PI / 180);
    /* velocity: amplitude w A, phase +90 deg */
    assert_close(av, w * amp_psi * sqrt(gain), 2e-3, 0);
    assert_true(fabs(pv - M_PI / 2) < 0.01 * M_PI / 180);
    /* pointwise in the interior */
    double worst = 0;
    for (size_t i = i0; i < n - i0; i++) {
        double t = (double)i / fs;
        double e = fabs(dis[n + i] - gain * amp_psi * sin(w * t));
        if (e > worst)
            worst = e;
    }
    print_message("dblint: interior max pointwise error %.2e of the amplitude\n", worst / amp_psi);
    assert_true(worst < 2e-3 * amp_psi);
    /* The same chain on every channel, wherever it sits: bit-identical. */
    for (size_t i = 0; i < n; i++) {
        assert_true(dis[2 * n + i] == 2 * dis[i]);
        assert_true(dis[3 * n + i] == dis[n + i]);
        assert_true(dis[4 * n + i] == dis[i]);
    }
    /* vel may be NULL */
    double *dis2 = malloc(n * nch * sizeof *dis2);
    dsp_dblint_execute(h, acc, NULL, dis2);
    assert_memory_equal(dis, dis2, n * nch * sizeof *dis);
    free(dis2);
    dsp_dblint_destroy(h);
    free(acc);
    free(dis);
    free(vel);
}

static void dblint_bad_parameters(void **state)
{
    (void)state;
    dsp_dblint_params p;
    dsp_dblint *h = (dsp_dblint *)&h;
    char err[SHIMMY_ERRLEN];
    dsp_dblint_params_default(&p, 600);
    assert_int_equal(dsp_dblint_create(&p, 1000, 10000, 1, 1, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_null(h);
    print_message("message: %s\n", err);
    assert_non_null(strstr(err, "double integration: high-pass: Butterworth high-pass: corner 600"));
    dsp_dblint_params_default(&p, 0.5);
    assert_int_equal(dsp_dblint_create(&p, 1000, 3000, 1, 1, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    print_message("message: %s\n", err);
    assert_non_null(strstr(err, "taper of 2 s at each end"));
    p.taper_s = 0;
    assert_int_equal(dsp_dblint_create(&p, 1000, 15, 1, 1, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    print_message("message: %s\n", err);
    assert_non_null(strstr(err, "longer than the padding length"));
    p.highpass_order = 0;
    assert_int_equal(dsp_dblint_create(&p, 1000, 3000, 1, 1, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "order 0"));
    dsp_dblint_params_default(&p, 0.5);
    p.settle_periods = -1;
    assert_int_equal(dsp_dblint_create(&p, 1000, 30000, 1, 1, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    dsp_dblint_destroy(NULL);
}

int test_dsp_integrate(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cumtrapz_matches_scipy),
        cmocka_unit_test(detrend_and_taper),
        cmocka_unit_test(fdint_recovers_closed_form),
        cmocka_unit_test(fdint_bad_parameters),
        cmocka_unit_test(dblint_recovers_known_sinusoid),
        cmocka_unit_test(dblint_bad_parameters),
    };
    return cmocka_run_group_tests_name("dsp/integrate", tests, NULL, NULL);
}
