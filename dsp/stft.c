/* stft.c - spectrogram: the segment periodograms (pgram.c) one by one. */
#include <stdlib.h>

#include "dsp/dsp.h"
#include "dsp/dsp_internal.h"

struct dsp_stft {
    dsp_pgram pg;
    double *tmp; /* nfreq */
};

void dsp_stft_destroy(dsp_stft *h)
{
    if (h == NULL)
        return;
    dsp_pgram_release(&h->pg);
    free(h->tmp);
    free(h);
}

shimmy_status dsp_stft_create(size_t n, size_t nperseg, size_t noverlap, double fs,
                              const double *window, dsp_stft **out, char *err,
                              size_t errlen)
{
    *out = NULL;
    if (noverlap == DSP_NOVERLAP_DEFAULT)
        noverlap = nperseg / 8;
    dsp_stft *h = calloc(1, sizeof *h);
    if (h == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "spectrogram: out of memory");
    shimmy_status st = dsp_pgram_init(&h->pg, "spectrogram", n, nperseg, noverlap, fs, window,
                                      err, errlen);
    if (st != SHIMMY_OK) {
        free(h);
        return st;
    }
    h->tmp = malloc(h->pg.nfreq * sizeof *h->tmp);
    if (h->tmp == NULL) {
        dsp_stft_destroy(h);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "spectrogram: out of memory");
    }
    *out = h;
    return SHIMMY_OK;
}

size_t dsp_stft_nfreq(const dsp_stft *h) { return h->pg.nfreq; }
size_t dsp_stft_nseg(const dsp_stft *h) { return h->pg.nseg; }

void dsp_stft_freqs(const dsp_stft *h, double *f)
{
    for (size_t j = 0; j < h->pg.nfreq; j++)
        f[j] = (double)j * h->pg.fs / (double)h->pg.nperseg;
}

void dsp_stft_times(const dsp_stft *h, double *t)
{
    for (size_t k = 0; k < h->pg.nseg; k++)
        t[k] = ((double)h->pg.nperseg / 2.0 + (double)(k * h->pg.step)) / h->pg.fs;
}

void dsp_stft_execute(dsp_stft *h, const double *x, double *sxx)
{
    const size_t nf = h->pg.nfreq, ns = h->pg.nseg;
    for (size_t k = 0; k < ns; k++) {
        dsp_pgram_segment(&h->pg, x, k, h->tmp);
        for (size_t j = 0; j < nf; j++)
            sxx[j * ns + k] = h->tmp[j];
    }
}
