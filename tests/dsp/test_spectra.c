/* Welch PSD, spectrogram and analytic signal against SciPy and against a
 * slow direct DFT; FFT sizes; bad input. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"
#include "tests/dsp/golden.h"
#include "tests/support/test_support.h"

/* FFT-based spectra against SciPy (pocketfft) and the direct DFT: both
 * round differently, so 1e-10 relative per bin (bins below 1e-6 of the
 * peak on that scale). */
#define SPEC_TOL 1e-10

/* Direct DFT of x (n samples), the obviously correct O(n^2) reference:
 * X[k] = sum x[i] exp(-2 pi j i k / n). */
static void direct_dft(const double complex *x, size_t n, int sign, double complex *X)
{
    for (size_t k = 0; k < n; k++) {
        double complex s = 0;
        for (size_t i = 0; i < n; i++)
            s += x[i] * cexp(sign * 2 * M_PI * I * (double)((i * k) % n) / (double)n);
        X[k] = s;
    }
}

/* Welch by the definition: mean of one-sided density periodograms of the
 * detrended, Hann-windowed segments, each by direct DFT. */
static void welch_ref(const double *x, size_t n, size_t nperseg, size_t noverlap, double fs,
                      double *psd)
{
    size_t step = nperseg - noverlap, nseg = (n - noverlap) / step, nf = nperseg / 2 + 1;
    double complex *seg = malloc(nperseg * sizeof *seg), *X = malloc(nperseg * sizeof *X);
    double *w = malloc(nperseg * sizeof *w), wss = 0;
    for (size_t i = 0; i < nperseg; i++) {
        w[i] = sin(M_PI * (double)i / (double)nperseg);
        w[i] *= w[i]; /* = 0.5 - 0.5 cos(2 pi i / N) */
        wss += w[i] * w[i];
    }
    memset(psd, 0, nf * sizeof *psd);
    for (size_t k = 0; k < nseg; k++) {
        double mean = 0;
        for (size_t i = 0; i < nperseg; i++)
            mean += x[k * step + i] / (double)nperseg;
        for (size_t i = 0; i < nperseg; i++)
            seg[i] = (x[k * step + i] - mean) * w[i];
        direct_dft(seg, nperseg, -1, X);
        for (size_t j = 0; j < nf; j++) {
            double p = creal(X[j] * conj(X[j])) / (fs * wss);
            if (j > 0 && !(nperseg % 2 == 0 && j == nperseg / 2))
                p *= 2;
            psd[j] += p / (double)nseg;
        }
    }
    free(seg);
    free(X);
    free(w);
}

static void welch_matches_scipy_and_dft(void **state)
{
    (void)state;
    golden *g = golden_load("spectra.bin");
    assert_non_null(g);
    size_t n;
    const double *x = golden_get(g, "x", NULL, &n);
    const double *fs = golden_get(g, "fs", NULL, NULL);
    assert_true(x && fs);
    const size_t npers[2] = {256, 101}, novl[2] = {DSP_NOVERLAP_DEFAULT, 30};
    for (int c = 0; c < 2; c++) {
        size_t nf;
        const double *wf = golden_getf(g, NULL, &nf, "welch%zu_f", npers[c]);
        const double *wp = golden_getf(g, NULL, NULL, "welch%zu_p", npers[c]);
        assert_true(wf && wp);
        dsp_welch *h = NULL;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(dsp_welch_create(n, npers[c], novl[c], fs[0], NULL, &h, err, sizeof err),
                         SHIMMY_OK);
        assert_int_equal(dsp_welch_nfreq(h), nf);
        double *f = malloc(nf * sizeof *f), *p = malloc(nf * sizeof *p),
               *r = malloc(nf * sizeof *r);
        dsp_welch_freqs(h, f);
        dsp_welch_execute(h, x, p);
        char what[64];
        snprintf(what, sizeof what, "welch nperseg %zu freqs", npers[c]);
        assert_true(golden_compare(what, f, wf, nf, 1e-14, 1));
        snprintf(what, sizeof what, "welch nperseg %zu vs scipy", npers[c]);
        assert_true(golden_compare(what, p, wp, nf, SPEC_TOL, 1e-6 * golden_peak(wp, nf)));
        welch_ref(x, n, npers[c], novl[c] == DSP_NOVERLAP_DEFAULT ? npers[c] / 2 : novl[c], fs[0],
                  r);
        snprintf(what, sizeof what, "welch nperseg %zu vs direct DFT", npers[c]);
        assert_true(golden_compare(what, p, r, nf, SPEC_TOL, 1e-6 * golden_peak(r, nf)));
        free(f);
        free(p);
        free(r);
        dsp_welch_destroy(h);
    }
    golden_free(g);
}

static void spectrogram_matches_scipy(void **state)
{
    (void)state;
    golden *g = golden_load("spectra.bin");
    assert_non_null(g);
    const double *x = golden_get(g, "x", NULL, NULL);
    const double *fs = golden_get(g, "fs", NULL, NULL);
    size_t nf, ns;
    const double *sf = golden_get(g, "spec_hann_f", NULL, &nf);
    const double *st = golden_get(g, "spec_hann_t", NULL, &ns);
    const double *ss = golden_get(g, "spec_hann_s", NULL, NULL);
    size_t nw, ns2;
    const double *tw = golden_get(g, "spec_tukey_w", NULL, &nw);
    const double *tt = golden_get(g, "spec_tukey_t", NULL, &ns2);
    const double *ts = golden_get(g, "spec_tukey_s", NULL, NULL);
    assert_true(x && fs && sf && st && ss && tw && tt && ts);
    dsp_stft *h = NULL;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(dsp_stft_create(2048, 128, 64, fs[0], NULL, &h, err, sizeof err), SHIMMY_OK);
    assert_int_equal(dsp_stft_nfreq(h), nf);
    assert_int_equal(dsp_stft_nseg(h), ns);
    double *f = malloc(nf * sizeof *f), *t = malloc(ns * sizeof *t),
           *s = malloc(nf * ns * sizeof *s);
    dsp_stft_freqs(h, f);
    dsp_stft_times(h, t);
    dsp_stft_execute(h, x, s);
    assert_true(golden_compare("spectrogram freqs", f, sf, nf, 1e-14, 1));
    assert_true(golden_compare("spectrogram times", t, st, ns, 1e-14, 1));
    assert_true(golden_compare("spectrogram hann", s, ss, nf * ns, SPEC_TOL,
                               1e-6 * golden_peak(ss, nf * ns)));
    dsp_stft_destroy(h);
    /* SciPy's defaults: Tukey(0.25) window given explicitly, noverlap
     * nperseg / 8 from DSP_NOVERLAP_DEFAULT. */
    assert_int_equal(dsp_stft_create(2048, nw, DSP_NOVERLAP_DEFAULT, fs[0], tw, &h, err,
                                     sizeof err),
                     SHIMMY_OK);
    assert_int_equal(dsp_stft_nseg(h), ns2);
    double *s2 = malloc(nf * ns2 * sizeof *s2), *t2 = malloc(ns2 * sizeof *t2);
    dsp_stft_times(h, t2);
    dsp_stft_execute(h, x, s2);
    assert_true(golden_compare("spectrogram tukey times", t2, tt, ns2, 1e-14, 1));
    assert_true(golden_compare("spectrogram tukey", s2, ts, nf * ns2, SPEC_TOL,
                               1e-6 * golden_peak(ts, nf * ns2)));
    dsp_stft_destroy(h);
    free(f);
    free(t);
    free(s);
    free(s2);
    free(t2);
    golden_free(g);
}

/* Analytic signal by the definition with direct DFTs. */
static void hilbert_ref(const double *x, size_t n, size_t nfft, double *re, double *im)
{
    double complex *a = calloc(nfft, sizeof *a), *X = malloc(nfft * sizeof *X),
                   *z = malloc(nfft * sizeof *z);
    for (size_t i = 0; i < n; i++)
        a[i] = x[i];
    direct_dft(a, nfft, -1, X);
    for (size_t k = 0; k < nfft; k++) {
        double hk = k == 0 || (nfft % 2 == 0 && k == nfft / 2) ? 1 : 2 * k < nfft ? 2 : 0;
        X[k] *= hk / (double)nfft;
    }
    direct_dft(X, nfft, +1, z);
    for (size_t i = 0; i < n; i++) {
        re[i] = creal(z[i]);
        im[i] = cimag(z[i]);
    }
    free(a);
    free(X);
    free(z);
}

static void hilbert_matches_scipy_and_dft(void **state)
{
    (void)state;
    golden *g = golden_load("hilbert.bin");
    assert_non_null(g);
    const char *names[] = {"even", "odd", "pad"};
    for (int c = 0; c < 3; c++) {
        size_t n;
        const double *x = golden_getf(g, NULL, &n, "%s_x", names[c]);
        const double *nf = golden_getf(g, NULL, NULL, "%s_nfft", names[c]);
        const double *wre = golden_getf(g, NULL, NULL, "%s_re", names[c]);
        const double *wim = golden_getf(g, NULL, NULL, "%s_im", names[c]);
        const double *wamp = golden_getf(g, NULL, NULL, "%s_amp", names[c]);
        const double *wph = golden_getf(g, NULL, NULL, "%s_phase", names[c]);
        assert_true(x && nf && wre && wim && wamp && wph);
        dsp_hilbert *h = NULL;
        char err[SHIMMY_ERRLEN];
        const double fs = 1000;
        assert_int_equal(dsp_hilbert_create(n, (size_t)nf[0], fs, &h, err, sizeof err),
                         SHIMMY_OK);
        double *re = malloc(n * sizeof *re), *im = malloc(n * sizeof *im),
               *amp = malloc(n * sizeof *amp), *ph = malloc(n * sizeof *ph),
               *fr = malloc(n * sizeof *fr), *rre = malloc(n * sizeof *rre),
               *rim = malloc(n * sizeof *rim);
        dsp_hilbert_execute(h, x, re, im);
        dsp_hilbert_inst(h, x, amp, ph, fr);
        double pk = golden_peak(wre, n);
        char what[64];
        snprintf(what, sizeof what, "hilbert %s real", names[c]);
        assert_true(golden_compare(what, re, wre, n, SPEC_TOL, 1e-3 * pk));
        snprintf(what, sizeof what, "hilbert %s imag", names[c]);
        assert_true(golden_compare(what, im, wim, n, SPEC_TOL, 1e-3 * pk));
        snprintf(what, sizeof what, "hilbert %s amplitude", names[c]);
        assert_true(golden_compare(what, amp, wamp, n, SPEC_TOL, 1e-3 * pk));
        snprintf(what, sizeof what, "hilbert %s unwrapped phase", names[c]);
        assert_true(golden_compare(what, ph, wph, n, SPEC_TOL, 1));
        hilbert_ref(x, n, nf[0] > 0 ? (size_t)nf[0] : n, rre, rim);
        snprintf(what, sizeof what, "hilbert %s vs direct DFT", names[c]);
        assert_true(golden_compare(what, re, rre, n, SPEC_TOL, 1e-3 * pk));
        assert_true(golden_compare(what, im, rim, n, SPEC_TOL, 1e-3 * pk));
        free(re);
        free(im);
        free(amp);
        free(ph);
        free(fr);
        free(rre);
        free(rim);
        dsp_hilbert_destroy(h);
    }
    golden_free(g);
}

/* A noise-free chirp cos(2 pi (40 t + 30 t^2)) with a slow envelope: the
 * instantaneous frequency is 40 + 60 t Hz and the amplitude the envelope;
 * away from the ends (where the FFT's periodic wrap distorts) the estimates
 * follow them to 0.1 Hz and 2e-3. */
static void hilbert_instantaneous_chirp(void **state)
{
    (void)state;
    const size_t n = 2000;
    const double fs = 1000;
    double *x = malloc(n * sizeof *x), *amp = malloc(n * sizeof *amp),
           *fr = malloc(n * sizeof *fr);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / fs;
        x[i] = (1 + 0.5 * sin(2 * M_PI * 0.8 * t)) * cos(2 * M_PI * (40 * t + 30 * t * t));
    }
    dsp_hilbert *h = NULL;
    assert_int_equal(dsp_hilbert_create(n, dsp_fftsize_good(n), fs, &h, NULL, 0), SHIMMY_OK);
    dsp_hilbert_inst(h, x, amp, NULL, fr);
    double wf = 0, wa = 0;
    for (size_t i = n / 10; i < n - n / 10; i++) {
        double t = (double)i / fs;
        double ef = fabs(fr[i] - (40 + 60 * t));
        double ea = fabs(amp[i] - (1 + 0.5 * sin(2 * M_PI * 0.8 * t)));
        if (ef > wf)
            wf = ef;
        if (ea > wa)
            wa = ea;
    }
    print_message("hilbert chirp: frequency within %.2e Hz, amplitude within %.2e\n", wf, wa);
    assert_true(wf < 0.1);
    assert_true(wa < 2e-3);
    dsp_hilbert_destroy(h);
    free(x);
    free(amp);
    free(fr);
}

static void unwrap_like_numpy(void **state)
{
    (void)state;
    double p[6] = {3.0, -3.0, 3.1, -3.1, 0.0, 3.2};
    dsp_unwrap(p, 6);
    /* numpy.unwrap([3.0, -3.0, 3.1, -3.1, 0.0, 3.2]) */
    const double want[6] = {3.0, 2 * M_PI - 3.0, 3.1, 2 * M_PI - 3.1, 2 * M_PI, 3.2};
    for (int i = 0; i < 6; i++)
        assert_close(p[i], want[i], 1e-15, 1);
}

static int smooth7(size_t m)
{
    const size_t f[4] = {2, 3, 5, 7};
    for (int i = 0; i < 4; i++)
        while (m % f[i] == 0)
            m /= f[i];
    return m == 1;
}

static void fftsize_is_smallest_7_smooth(void **state)
{
    (void)state;
    for (size_t n = 1; n <= 20000; n++) {
        size_t m = dsp_fftsize_good(n);
        assert_true(m >= n && smooth7(m));
        for (size_t k = n; k < m; k++)
            assert_false(smooth7(k));
    }
    assert_int_equal(dsp_fftsize_good(0), 1);
    assert_int_equal(dsp_fftsize_good(2000001), 2000376); /* 2^3 3^6 7^3 */
}

static void bad_spectra_parameters(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    dsp_welch *w = (dsp_welch *)&w;
    assert_int_equal(dsp_welch_create(100, 256, DSP_NOVERLAP_DEFAULT, 100, NULL, &w, err,
                                      sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_null(w);
    print_message("message: %s\n", err);
    assert_non_null(strstr(err, "Welch PSD: 100 samples is shorter than one segment of 256"));
    assert_int_equal(dsp_welch_create(1000, 256, 256, 100, NULL, &w, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "overlap 256 must be less than the segment length 256"));
    assert_int_equal(dsp_welch_create(1000, 1, 0, 100, NULL, &w, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_int_equal(dsp_welch_create(1000, 64, 0, -1, NULL, &w, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    double zero[64] = {0};
    assert_int_equal(dsp_welch_create(1000, 64, 0, 100, zero, &w, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "window is all zeros"));
    dsp_stft *s = (dsp_stft *)&s;
    assert_int_equal(dsp_stft_create(10, 64, 0, 100, NULL, &s, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_null(s);
    assert_non_null(strstr(err, "spectrogram: 10 samples"));
    dsp_hilbert *h = (dsp_hilbert *)&h;
    assert_int_equal(dsp_hilbert_create(100, 50, 100, &h, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_null(h);
    assert_non_null(strstr(err, "FFT length 50 must be at least the 100 samples"));
    assert_int_equal(dsp_hilbert_create(1, 0, 100, &h, err, sizeof err), SHIMMY_ERR_INVALID);
    dsp_welch_destroy(NULL);
    dsp_stft_destroy(NULL);
    dsp_hilbert_destroy(NULL);
}

int test_dsp_spectra(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(welch_matches_scipy_and_dft),
        cmocka_unit_test(spectrogram_matches_scipy),
        cmocka_unit_test(hilbert_matches_scipy_and_dft),
        cmocka_unit_test(hilbert_instantaneous_chirp),
        cmocka_unit_test(unwrap_like_numpy),
        cmocka_unit_test(fftsize_is_smallest_7_smooth),
        cmocka_unit_test(bad_spectra_parameters),
    };
    return cmocka_run_group_tests_name("dsp/spectra", tests, NULL, NULL);
}
