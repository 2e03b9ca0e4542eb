/*
 * hilbert.c - analytic signal (scipy.signal.hilbert) and the instantaneous
 * amplitude, unwrapped phase and frequency derived from it.
 */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"
#include "dsp/dsp_internal.h"

struct dsp_hilbert {
    size_t n, nfft, nbin;
    double fs;
    double *in;          /* fftw_malloc, nfft */
    fftw_complex *half;  /* fftw_malloc, nbin: r2c output */
    fftw_complex *full;  /* fftw_malloc, nfft: one-sided spectrum */
    fftw_complex *z;     /* fftw_malloc, nfft: analytic signal */
    fftw_plan fwd, bwd;
};

void dsp_hilbert_destroy(dsp_hilbert *h)
{
    if (h == NULL)
        return;
    dsp_fftw_lock();
    if (h->fwd != NULL)
        fftw_destroy_plan(h->fwd);
    if (h->bwd != NULL)
        fftw_destroy_plan(h->bwd);
    dsp_fftw_unlock();
    fftw_free(h->in);
    fftw_free(h->half);
    fftw_free(h->full);
    fftw_free(h->z);
    free(h);
}

shimmy_status dsp_hilbert_create(size_t n, size_t nfft, double fs, dsp_hilbert **out,
                                 char *err, size_t errlen)
{
    *out = NULL;
    if (n < 2)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "analytic signal: %zu samples; at least 2 needed", n);
    if (nfft == 0)
        nfft = n;
    if (nfft < n || nfft > (size_t)INT_MAX)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "analytic signal: FFT length %zu must be at least the %zu samples",
                           nfft, n);
    if (!(isfinite(fs) && fs > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "analytic signal: sample rate %g Hz must be positive", fs);
    dsp_hilbert *h = calloc(1, sizeof *h);
    if (h == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "analytic signal: out of memory");
    h->n = n;
    h->nfft = nfft;
    h->nbin = nfft / 2 + 1;
    h->fs = fs;
    h->in = fftw_malloc(nfft * sizeof *h->in);
    h->half = fftw_malloc(h->nbin * sizeof *h->half);
    h->full = fftw_malloc(nfft * sizeof *h->full);
    h->z = fftw_malloc(nfft * sizeof *h->z);
    if (h->in == NULL || h->half == NULL || h->full == NULL || h->z == NULL) {
        dsp_hilbert_destroy(h);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "analytic signal: out of memory");
    }
    dsp_fftw_lock();
    h->fwd = fftw_plan_dft_r2c_1d((int)nfft, h->in, h->half, FFTW_ESTIMATE);
    h->bwd = fftw_plan_dft_1d((int)nfft, h->full, h->z, FFTW_BACKWARD, FFTW_ESTIMATE);
    dsp_fftw_unlock();
    if (h->fwd == NULL || h->bwd == NULL) {
        dsp_hilbert_destroy(h);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM,
                           "analytic signal: cannot plan an FFT of %zu", nfft);
    }
    *out = h;
    return SHIMMY_OK;
}

void dsp_hilbert_execute(dsp_hilbert *h, const double *x, double *re, double *im)
{
    const size_t N = h->nfft;
    memcpy(h->in, x, h->n * sizeof *x);
    memset(h->in + h->n, 0, (N - h->n) * sizeof *h->in);
    fftw_execute(h->fwd);
    /* Weights 1 at DC (and Nyquist for even N), 2 for positive, 0 for
     * negative frequencies; the 1/N of the inverse folded in. */
    const double inv = 1.0 / (double)N;
    memset(h->full, 0, N * sizeof *h->full);
    size_t npos = N % 2 == 0 ? N / 2 : (N + 1) / 2; /* bins 1 .. npos-1 doubled */
    h->full[0][0] = h->half[0][0] * inv;
    h->full[0][1] = h->half[0][1] * inv;
    for (size_t j = 1; j < npos; j++) {
        h->full[j][0] = 2 * h->half[j][0] * inv;
        h->full[j][1] = 2 * h->half[j][1] * inv;
    }
    if (N % 2 == 0) {
        h->full[N / 2][0] = h->half[N / 2][0] * inv;
        h->full[N / 2][1] = h->half[N / 2][1] * inv;
    }
    fftw_execute(h->bwd);
    for (size_t i = 0; i < h->n; i++) {
        if (re != NULL)
            re[i] = h->z[i][0];
        if (im != NULL)
            im[i] = h->z[i][1];
    }
}

/* numpy's float modulo: the result has the sign of the divisor. */
static double pymod(double a, double b)
{
    double m = fmod(a, b);
    if (m != 0) {
        if ((b < 0) != (m < 0))
            m += b;
    } else {
        m = copysign(0.0, b);
    }
    return m;
}

void dsp_unwrap(double *p, size_t n)
{
    /* numpy.unwrap(p, discont=pi, period=2 pi). */
    double corr = 0, prev = n > 0 ? p[0] : 0;
    for (size_t i = 1; i < n; i++) {
        double cur = p[i];
        double dd = cur - prev;
        double ddmod = pymod(dd + M_PI, 2 * M_PI) - M_PI;
        if (ddmod == -M_PI && dd > 0)
            ddmod = M_PI;
        double c = ddmod - dd;
        if (fabs(dd) < M_PI)
            c = 0;
        corr += c;
        prev = cur;
        p[i] = cur + corr;
    }
}

void dsp_hilbert_inst(dsp_hilbert *h, const double *x, double *amp, double *phase,
                      double *freq_hz)
{
    dsp_hilbert_execute(h, x, NULL, NULL);
    const size_t n = h->n;
    if (amp != NULL)
        for (size_t i = 0; i < n; i++)
            amp[i] = hypot(h->z[i][0], h->z[i][1]);
    if (phase == NULL && freq_hz == NULL)
        return;
    /* The phase goes to the caller's array, or through h->in (no longer
     * needed) when only the frequency is wanted. */
    double *ph = phase != NULL ? phase : h->in;
    for (size_t i = 0; i < n; i++)
        ph[i] = atan2(h->z[i][1], h->z[i][0]);
    dsp_unwrap(ph, n);
    if (freq_hz != NULL) {
        const double k = h->fs / (2 * M_PI);
        freq_hz[0] = (ph[1] - ph[0]) * k;
        freq_hz[n - 1] = (ph[n - 1] - ph[n - 2]) * k;
        for (size_t i = 1; i + 1 < n; i++)
            freq_hz[i] = (ph[i + 1] - ph[i - 1]) * 0.5 * k;
    }
}
