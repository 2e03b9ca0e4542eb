/*
 * pgram.c - the per-segment periodogram shared by Welch and the spectrogram
 * (SciPy's _spectral_helper with detrend='constant', scaling='density',
 * return_onesided=True, nfft = nperseg, no boundary extension or padding).
 */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp_internal.h"

void dsp_pgram_release(dsp_pgram *pg)
{
    dsp_fftw_lock();
    if (pg->plan != NULL)
        fftw_destroy_plan(pg->plan);
    dsp_fftw_unlock();
    fftw_free(pg->in);
    fftw_free(pg->out);
    free(pg->win);
    memset(pg, 0, sizeof *pg);
}

shimmy_status dsp_pgram_init(dsp_pgram *pg, const char *who, size_t n, size_t nperseg,
                             size_t noverlap, double fs, const double *window, char *err,
                             size_t errlen)
{
    memset(pg, 0, sizeof *pg);
    if (!(isfinite(fs) && fs > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: sample rate %g Hz must be positive", who, fs);
    if (nperseg < 2 || nperseg > (size_t)INT_MAX)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: segment length %zu must be at least 2", who, nperseg);
    if (n < nperseg)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: %zu samples is shorter than one segment of %zu", who, n,
                           nperseg);
    if (noverlap >= nperseg)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: overlap %zu must be less than the segment length %zu", who,
                           noverlap, nperseg);
    double wss = 0;
    if (window != NULL) {
        for (size_t i = 0; i < nperseg; i++) {
            if (!isfinite(window[i]))
                return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                                   "%s: window weight %zu is not finite", who, i);
            wss += window[i] * window[i];
        }
        if (wss == 0)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: window is all zeros", who);
    }
    pg->n = n;
    pg->nperseg = nperseg;
    pg->step = nperseg - noverlap;
    pg->nseg = (n - noverlap) / pg->step;
    pg->nfreq = nperseg / 2 + 1;
    pg->fs = fs;
    pg->win = malloc(nperseg * sizeof *pg->win);
    pg->in = fftw_malloc(nperseg * sizeof *pg->in);
    pg->out = fftw_malloc(pg->nfreq * sizeof *pg->out);
    if (pg->win == NULL || pg->in == NULL || pg->out == NULL) {
        dsp_pgram_release(pg);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", who);
    }
    if (window != NULL) {
        memcpy(pg->win, window, nperseg * sizeof *window);
    } else {
        /* Periodic Hann (SciPy get_window('hann', nperseg)). */
        wss = 0;
        for (size_t i = 0; i < nperseg; i++) {
            pg->win[i] = 0.5 - 0.5 * cos(2 * M_PI * (double)i / (double)nperseg);
            wss += pg->win[i] * pg->win[i];
        }
    }
    pg->scale = 1.0 / (fs * wss);
    dsp_fftw_lock();
    pg->plan = fftw_plan_dft_r2c_1d((int)nperseg, pg->in, pg->out, FFTW_ESTIMATE);
    dsp_fftw_unlock();
    if (pg->plan == NULL) {
        dsp_pgram_release(pg);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: cannot plan an FFT of %zu", who,
                           nperseg);
    }
    return SHIMMY_OK;
}

void dsp_pgram_segment(dsp_pgram *pg, const double *x, size_t k, double *p)
{
    const double *seg = x + k * pg->step;
    const size_t m = pg->nperseg;
    double mean = 0;
    for (size_t i = 0; i < m; i++)
        mean += seg[i];
    mean /= (double)m;
    for (size_t i = 0; i < m; i++)
        pg->in[i] = (seg[i] - mean) * pg->win[i];
    fftw_execute(pg->plan);
    for (size_t j = 0; j < pg->nfreq; j++) {
        double re = pg->out[j][0], im = pg->out[j][1];
        double v = (re * re + im * im) * pg->scale;
        /* one-sided: double all but DC and (even length) Nyquist */
        int single = j == 0 || (m % 2 == 0 && j == m / 2);
        p[j] = single ? v : 2 * v;
    }
}
