/*
 * Tests of the joint damped-sinusoid window fit (ident_dsfit): exact
 * recovery of known f, g, amplitudes and phases; no frequency bias on a
 * growing, chirping oscillation with a drifting baseline; weighting by RMS;
 * phase convention; standard errors against a Monte Carlo over noise
 * realisations; degenerate inputs and bad parameters.
 */
#include <stdio.h>

#include "tests/identify/char_test.h"
#include "tests/support/test_support.h"

#define FS 1024.0

typedef struct wave2 {
    double f, g, a0, a1, p0, p1; /* Hz, 1/s, amplitudes, phases (rad) at t_mid */
    double chirp;                /* Hz/s */
    double drift0, drift1;       /* baseline: offset + slope + curvature scale */
} wave2;

static void make(const wave2 *w, size_t n, double *x0, double *x1, ct_rng *r, double sd0,
                 double sd1)
{
    for (size_t i = 0; i < n; i++) {
        double t = ((double)i - 0.5 * (double)(n - 1)) / FS;
        double th = 2 * M_PI * (w->f * t + 0.5 * w->chirp * t * t);
        double e = exp(w->g * t);
        double base = 1 + 3 * t + 20 * t * t;
        x0[i] = w->a0 * e * sin(th + w->p0) + w->drift0 * base +
                (r ? sd0 * ct_gauss(r) : 0);
        x1[i] = w->a1 * e * sin(th + w->p1) + w->drift1 * base +
                (r ? sd1 * ct_gauss(r) : 0);
    }
}

static double wrap_pi(double x)
{
    return remainder(x, 2 * M_PI);
}

static void exact_recovery(void **state)
{
    (void)state;
    const wave2 cases[] = {
        {12.85, 1.216, 0.004, 0.00873, 220 * CT_DEG, 0, 0, 0.001, 0.0002},
        {14.0, -3.0, 0.0065, 0.0262, 60 * CT_DEG, 1.0, 0, 0, 0},
        {17.3, 0.0, 0.0007, 0.0044, 30 * CT_DEG, -2.0, 0, -0.002, 0.0001},
        {6.0, 0.5, 1.0, 2.0, 359 * CT_DEG, 0.3, 0, 0, 0},
        {35.0, -1.0, 0.1, 0.1, 1 * CT_DEG, 2.5, 0, 0, 0},
    };
    char err[SHIMMY_ERRLEN];
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const wave2 *w = &cases[c];
        size_t n = (size_t)llround(4 * FS / w->f);
        double *x0 = malloc(n * sizeof *x0), *x1 = malloc(n * sizeof *x1);
        make(w, n, x0, x1, NULL, 0, 0);
        ident_dsfit *h = NULL;
        assert_int_equal(ident_dsfit_create(n, FS, NULL, &h, err, sizeof err), SHIMMY_OK);
        ident_dsfit_result r;
        ident_dsfit_execute(h, x0, x1, &r);
        assert_true(r.ok);
        assert_close(r.f_hz, w->f, 1e-8, 0);
        assert_true(fabs(r.g_per_s - w->g) < 1e-6);
        assert_close(r.amp[0], w->a0, 1e-7, 0);
        assert_close(r.amp[1], w->a1, 1e-7, 0);
        assert_true(fabs(wrap_pi(r.phase_rad[0] - w->p0)) < 1e-7);
        assert_true(fabs(wrap_pi(r.phase_rad[1] - w->p1)) < 1e-7);
        assert_close(r.ratio, w->a0 / w->a1, 1e-7, 0);
        /* xi: phase lead of signal 0 over signal 1, in [0, 2 pi) */
        assert_true(r.dphase_rad >= 0 && r.dphase_rad < 2 * M_PI);
        assert_true(fabs(wrap_pi(r.dphase_rad - (w->p0 - w->p1))) < 1e-7);
        assert_true(r.r2[0] > 1 - 1e-12 && r.r2[1] > 1 - 1e-12);
        /* the spectral start is within a bin of the truth */
        assert_true(fabs(r.f0_hz - w->f) < 0.25 * w->f / 4);
        ident_dsfit_destroy(h);
        free(x0);
        free(x1);
    }
}

/* A growing oscillation whose frequency drifts (flight 228: 1.86 Hz/s at
 * most) over a drifting baseline: the constant-f fit gives the frequency at
 * the window's middle to 0.25 % (what remains: the growing envelope weighs
 * the window's later, louder part more, 0.13 % here). */
static void no_bias_on_growing_chirp(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    for (int s = -1; s <= 1; s += 2) {
        wave2 w = {12.85, 1.216, 0.004, 0.00873, 220 * CT_DEG, 0, s * 1.86, 0.003, 0.001};
        size_t n = (size_t)llround(4 * FS / w.f);
        double *x0 = malloc(n * sizeof *x0), *x1 = malloc(n * sizeof *x1);
        make(&w, n, x0, x1, NULL, 0, 0);
        ident_dsfit *h = NULL;
        assert_int_equal(ident_dsfit_create(n, FS, NULL, &h, err, sizeof err), SHIMMY_OK);
        ident_dsfit_result r;
        ident_dsfit_execute(h, x0, x1, &r);
        assert_true(r.ok);
        assert_true(fabs(r.f_hz / w.f - 1) < 2.5e-3);
        assert_true(fabs(r.g_per_s - w.g) < 0.02);
        assert_true(fabs(r.ratio / (w.a0 / w.a1) - 1) < 5e-3);
        assert_true(fabs(wrap_pi(r.dphase_rad - 220 * CT_DEG)) < 0.1 * CT_DEG);
        ident_dsfit_destroy(h);
        free(x0);
        free(x1);
    }
}

/* Each signal is normalised by its RMS: scaling one signal changes only its
 * amplitude, never f, g or the phases. */
static void weighting_is_scale_free(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    wave2 w = {11.0, 0.8, 0.002, 0.005, 225 * CT_DEG, 0.4, -0.15, 0, 0};
    size_t n = 372;
    double *x0 = malloc(n * sizeof *x0), *x1 = malloc(n * sizeof *x1);
    ct_rng rng = {42};
    make(&w, n, x0, x1, &rng, 2e-5, 5e-5);
    ident_dsfit *h = NULL;
    assert_int_equal(ident_dsfit_create(n, FS, NULL, &h, err, sizeof err), SHIMMY_OK);
    ident_dsfit_result a, b;
    ident_dsfit_execute(h, x0, x1, &a);
    for (size_t i = 0; i < n; i++)
        x0[i] *= 1e6;
    ident_dsfit_execute(h, x0, x1, &b);
    assert_true(a.ok && b.ok);
    assert_close(b.f_hz, a.f_hz, 1e-9, 0);
    assert_close(b.g_per_s, a.g_per_s, 1e-7, 1e-9);
    assert_close(b.ratio, 1e6 * a.ratio, 1e-9, 0);
    assert_close(b.dphase_rad, a.dphase_rad, 1e-9, 0);
    ident_dsfit_destroy(h);
    free(x0);
    free(x1);
}

/* Standard errors: the spread over 300 noise realisations against the
 * median reported standard error (white noise: they agree within 30 %). */
static void standard_errors_match_monte_carlo(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    wave2 w = {13.0, 0.5, 0.003, 0.008, 200 * CT_DEG, 0.2, 0, 0, 0};
    size_t n = 315, runs = 300;
    double *x0 = malloc(n * sizeof *x0), *x1 = malloc(n * sizeof *x1);
    double *v = malloc(8 * runs * sizeof *v);
    ident_dsfit *h = NULL;
    assert_int_equal(ident_dsfit_create(n, FS, NULL, &h, err, sizeof err), SHIMMY_OK);
    ct_rng rng = {7};
    for (size_t k = 0; k < runs; k++) {
        make(&w, n, x0, x1, &rng, 3e-4, 8e-4);
        ident_dsfit_result r;
        ident_dsfit_execute(h, x0, x1, &r);
        assert_true(r.ok);
        v[0 * runs + k] = r.f_hz;
        v[1 * runs + k] = r.f_se_hz;
        v[2 * runs + k] = r.ratio;
        v[3 * runs + k] = r.ratio_se;
        v[4 * runs + k] = wrap_pi(r.dphase_rad - 200 * CT_DEG);
        v[5 * runs + k] = r.dphase_se_rad;
        v[6 * runs + k] = r.g_per_s;
        v[7 * runs + k] = r.g_se_per_s;
    }
    for (int q = 0; q < 4; q++) {
        const double *x = v + 2 * q * runs;
        double mean = 0, ss = 0;
        for (size_t k = 0; k < runs; k++)
            mean += x[k];
        mean /= (double)runs;
        for (size_t k = 0; k < runs; k++)
            ss += (x[k] - mean) * (x[k] - mean);
        double sd = sqrt(ss / (double)(runs - 1));
        double se = char_median_copy(v + (2 * q + 1) * runs, runs);
        if (!(se > 0.7 * sd && se < 1.3 * sd))
            print_error("quantity %d: Monte Carlo sd %g, reported se %g\n", q, sd, se);
        assert_true(se > 0.7 * sd && se < 1.3 * sd);
    }
    ident_dsfit_destroy(h);
    free(v);
    free(x0);
    free(x1);
}

static void degenerate_inputs(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    size_t n = 300;
    double *x0 = calloc(n, sizeof *x0), *x1 = calloc(n, sizeof *x1);
    ident_dsfit *h = NULL;
    assert_int_equal(ident_dsfit_create(n, FS, NULL, &h, err, sizeof err), SHIMMY_OK);
    ident_dsfit_result r;
    /* zero signals: no RMS to normalise by */
    ident_dsfit_execute(h, x0, x1, &r);
    assert_false(r.ok);
    assert_true(isnan(r.f_hz));
    /* a NaN sample */
    wave2 w = {12, 0, 1, 1, 0, 0, 0, 0, 0};
    make(&w, n, x0, x1, NULL, 0, 0);
    x1[17] = NAN;
    ident_dsfit_execute(h, x0, x1, &r);
    assert_false(r.ok);
    /* white noise: whatever is found explains little */
    ct_rng rng = {3};
    for (size_t i = 0; i < n; i++) {
        x0[i] = ct_gauss(&rng);
        x1[i] = ct_gauss(&rng);
    }
    ident_dsfit_execute(h, x0, x1, &r);
    assert_true(r.r2_joint < 0.2);
    /* an oscillation below the band is not ok (f outside the band) */
    wave2 low = {2.0, 0, 1, 1, 0, 0, 0, 0, 0};
    make(&low, n, x0, x1, NULL, 0, 0);
    ident_dsfit_execute(h, x0, x1, &r);
    assert_false(r.ok);
    ident_dsfit_destroy(h);
    ident_dsfit_destroy(NULL);
    free(x0);
    free(x1);
}

static void bad_parameters(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    ident_dsfit *h = (ident_dsfit *)&err; /* must be reset to NULL */
    ident_dsfit_params p;
    assert_int_equal(ident_dsfit_create(4, FS, NULL, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_null(h);
    assert_non_null(strstr(err, "at least 8"));
    ident_dsfit_params_init(&p);
    p.band_hi_hz = 600;
    assert_int_equal(ident_dsfit_create(100, FS, &p, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "band 5-600 Hz"));
    ident_dsfit_params_init(&p);
    p.trend = 4;
    assert_int_equal(ident_dsfit_create(100, FS, &p, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "trend 4"));
    ident_dsfit_params_init(&p);
    p.pad_factor = 0.5;
    assert_int_equal(ident_dsfit_create(100, FS, &p, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "pad factor"));
    assert_int_equal(ident_dsfit_create(100, -1, NULL, &h, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "sample rate"));
}

int test_identify_char_fit(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(exact_recovery),
        cmocka_unit_test(no_bias_on_growing_chirp),
        cmocka_unit_test(weighting_is_scale_free),
        cmocka_unit_test(standard_errors_match_monte_carlo),
        cmocka_unit_test(degenerate_inputs),
        cmocka_unit_test(bad_parameters),
    };
    return cmocka_run_group_tests_name("identify_char_fit", tests, NULL, NULL);
}
