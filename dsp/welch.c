/* welch.c - Welch PSD: the mean of the segment periodograms (pgram.c). */
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"
#include "dsp/dsp_internal.h"

struct dsp_welch {
    dsp_pgram pg;
    double *tmp; /* nfreq */
};

void dsp_welch_destroy(dsp_welch *h)
{
    if (h == NULL)
        return;
    dsp_pgram_release(&h->pg);
    free(h->tmp);
    free(h);
}

shimmy_status dsp_welch_create(size_t n, size_t nperseg, size_t noverlap, double fs,
                               const double *window, dsp_welch **out, char *err,
                               size_t errlen)
{
    *out = NULL;
    if (noverlap == DSP_NOVERLAP_DEFAULT)
        noverlap = nperseg / 2;
    dsp_welch *h = calloc(1, sizeof *h);
    if (h == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "Welch PSD: out of memory");
    shimmy_status st = dsp_pgram_init(&h->pg, "Welch PSD", n, nperseg, noverlap, fs, window,
                                      err, errlen);
    if (st != SHIMMY_OK) {
        free(h);
        return st;
    }
    h->tmp = malloc(h->pg.nfreq * sizeof *h->tmp);
    if (h->tmp == NULL) {
        dsp_welch_destroy(h);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "Welch PSD: out of memory");
    }
    *out = h;
    return SHIMMY_OK;
}

size_t dsp_welch_nfreq(const dsp_welch *h) { return h->pg.nfreq; }

void dsp_welch_freqs(const dsp_welch *h, double *f)
{
    for (size_t j = 0; j < h->pg.nfreq; j++)
        f[j] = (double)j * h->pg.fs / (double)h->pg.nperseg;
}

void dsp_welch_execute(dsp_welch *h, const double *x, double *psd)
{
    const size_t nf = h->pg.nfreq;
    memset(psd, 0, nf * sizeof *psd);
    for (size_t k = 0; k < h->pg.nseg; k++) {
        dsp_pgram_segment(&h->pg, x, k, h->tmp);
        for (size_t j = 0; j < nf; j++)
            psd[j] += h->tmp[j];
    }
    for (size_t j = 0; j < nf; j++)
        psd[j] /= (double)h->pg.nseg;
}
