/*
 * fdint.c - integration in the frequency domain: multiply the spectrum by
 * W(f) / (j 2 pi f)^k with a raised-cosine high-pass weight W below the
 * band [f1, f2], which removes the drift that 1/f^k would otherwise amplify.
 */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <fftw3.h>

#include "dsp/dsp.h"
#include "dsp/dsp_internal.h"

struct dsp_fdint {
    size_t n, nfft, nbin;
    double *hre, *him;     /* nbin response, already divided by nfft */
    double *buf;           /* fftw_malloc, nfft */
    fftw_complex *spec;    /* fftw_malloc, nbin */
    fftw_plan fwd, bwd;
};

void dsp_fdint_destroy(dsp_fdint *h)
{
    if (h == NULL)
        return;
    dsp_fftw_lock();
    if (h->fwd != NULL)
        fftw_destroy_plan(h->fwd);
    if (h->bwd != NULL)
        fftw_destroy_plan(h->bwd);
    dsp_fftw_unlock();
    fftw_free(h->buf);
    fftw_free(h->spec);
    free(h->hre);
    free(h->him);
    free(h);
}

shimmy_status dsp_fdint_create(size_t n, double fs, int k, double f1, double f2,
                               dsp_fdint **out, char *err, size_t errlen)
{
    *out = NULL;
    if (n < 2)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "frequency-domain integration: %zu samples; at least 2 needed", n);
    if (!(isfinite(fs) && fs > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "frequency-domain integration: sample rate %g Hz must be positive",
                           fs);
    if (k != 1 && k != 2)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "frequency-domain integration: order %d must be 1 or 2", k);
    if (!(isfinite(f1) && isfinite(f2) && f1 >= 0 && f1 < f2 && f2 <= fs / 2))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "frequency-domain integration: transition band [%g, %g] Hz must "
                           "satisfy 0 <= f1 < f2 <= fs/2 = %g Hz",
                           f1, f2, fs / 2);
    size_t nfft = dsp_fftsize_good(n + n / 2);
    if (nfft == 0 || nfft > (size_t)INT_MAX)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "frequency-domain integration: %zu samples is too many", n);
    dsp_fdint *h = calloc(1, sizeof *h);
    if (h == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM,
                           "frequency-domain integration: out of memory");
    h->n = n;
    h->nfft = nfft;
    h->nbin = nfft / 2 + 1;
    h->hre = malloc(h->nbin * sizeof *h->hre);
    h->him = malloc(h->nbin * sizeof *h->him);
    h->buf = fftw_malloc(nfft * sizeof *h->buf);
    h->spec = fftw_malloc(h->nbin * sizeof *h->spec);
    if (h->hre == NULL || h->him == NULL || h->buf == NULL || h->spec == NULL) {
        dsp_fdint_destroy(h);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM,
                           "frequency-domain integration: out of memory");
    }
    dsp_fftw_lock();
    h->fwd = fftw_plan_dft_r2c_1d((int)nfft, h->buf, h->spec, FFTW_ESTIMATE);
    h->bwd = fftw_plan_dft_c2r_1d((int)nfft, h->spec, h->buf, FFTW_ESTIMATE);
    dsp_fftw_unlock();
    if (h->fwd == NULL || h->bwd == NULL) {
        dsp_fdint_destroy(h);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM,
                           "frequency-domain integration: cannot plan an FFT of %zu", nfft);
    }
    for (size_t m = 0; m < h->nbin; m++) {
        double f = (double)m * fs / (double)nfft;
        double w = 2 * M_PI * f;
        double wt = f <= f1 ? 0 : f >= f2 ? 1 : 0.5 * (1 - cos(M_PI * (f - f1) / (f2 - f1)));
        double re = 0, im = 0;
        if (m > 0 && wt > 0) {
            if (k == 1) { /* 1 / (j w) = -j / w */
                im = -wt / w;
            } else { /* 1 / (j w)^2 = -1 / w^2 */
                re = -wt / (w * w);
            }
        }
        if (k == 1 && nfft % 2 == 0 && m == nfft / 2)
            im = 0; /* an imaginary response at Nyquist has no real signal */
        h->hre[m] = re / (double)nfft;
        h->him[m] = im / (double)nfft;
    }
    *out = h;
    return SHIMMY_OK;
}

void dsp_fdint_execute(dsp_fdint *h, const double *x, double *y)
{
    memcpy(h->buf, x, h->n * sizeof *x);
    memset(h->buf + h->n, 0, (h->nfft - h->n) * sizeof *h->buf);
    fftw_execute(h->fwd);
    for (size_t m = 0; m < h->nbin; m++) {
        double a = h->spec[m][0], b = h->spec[m][1];
        h->spec[m][0] = a * h->hre[m] - b * h->him[m];
        h->spec[m][1] = a * h->him[m] + b * h->hre[m];
    }
    fftw_execute(h->bwd);
    memcpy(y, h->buf, h->n * sizeof *y);
}

size_t dsp_fdint_get_nfft(const dsp_fdint *h) { return h->nfft; }
