/*
 * dblint.c - double integration of accelerations in the time domain with the
 * strong-motion chain (detrend, taper, high-pass, integrate, high-pass,
 * integrate, high-pass), run by one zero-phase filter handle over every
 * channel at once so that all channels see exactly the same operations.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"

struct dsp_dblint {
    dsp_dblint_params p;
    double fs;
    size_t n, nch, taper_n;
    double sos[6 * DSP_BUTTER_MAX_SECTIONS];
    size_t nsec;
    dsp_sosfiltfilt *ff;
};

void dsp_dblint_params_default(dsp_dblint_params *p, double highpass_hz)
{
    p->detrend = DSP_DETREND_LINEAR;
    p->highpass_hz = highpass_hz;
    p->highpass_order = 4;
    p->taper_s = highpass_hz > 0 ? 1.0 / highpass_hz : 0;
    p->settle_periods = 3;
}

void dsp_dblint_destroy(dsp_dblint *h)
{
    if (h == NULL)
        return;
    dsp_sosfiltfilt_destroy(h->ff);
    free(h);
}

shimmy_status dsp_dblint_create(const dsp_dblint_params *p, double fs, size_t n_samples,
                                size_t n_channels, size_t threads, dsp_dblint **out,
                                char *err, size_t errlen)
{
    *out = NULL;
    if (p->detrend != DSP_DETREND_NONE && p->detrend != DSP_DETREND_MEAN &&
        p->detrend != DSP_DETREND_LINEAR)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "double integration: unknown detrend mode %d", (int)p->detrend);
    if (!(isfinite(p->taper_s) && p->taper_s >= 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "double integration: taper length %g s must be >= 0", p->taper_s);
    if (!(isfinite(p->settle_periods) && p->settle_periods >= 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "double integration: settle_periods %g must be >= 0",
                           p->settle_periods);
    dsp_dblint *h = calloc(1, sizeof *h);
    if (h == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "double integration: out of memory");
    h->p = *p;
    h->fs = fs;
    h->n = n_samples;
    h->nch = n_channels;
    shimmy_status st = dsp_butter(p->highpass_order, DSP_HIGHPASS, p->highpass_hz, 0, fs,
                                  h->sos, &h->nsec, err, errlen);
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(err, errlen, "double integration: high-pass");
        dsp_dblint_destroy(h);
        return st;
    }
    double tn = floor(p->taper_s * fs + 0.5);
    if (2 * tn > (double)n_samples) {
        dsp_dblint_destroy(h);
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "double integration: taper of %g s at each end (%.0f samples) "
                           "does not fit twice in %zu samples",
                           p->taper_s, tn, n_samples);
    }
    h->taper_n = (size_t)tn;
    st = dsp_sosfiltfilt_create(h->sos, h->nsec, n_samples, n_channels, threads,
                                DSP_PADLEN_DEFAULT, &h->ff, err, errlen);
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(err, errlen, "double integration");
        dsp_dblint_destroy(h);
        return st;
    }
    *out = h;
    return SHIMMY_OK;
}

void dsp_dblint_execute(dsp_dblint *h, const double *acc, double *vel, double *disp)
{
    const size_t n = h->n, nch = h->nch;
    const double dt = 1.0 / h->fs;
    memmove(disp, acc, n * nch * sizeof *disp);
    for (size_t c = 0; c < nch; c++) {
        dsp_detrend_apply(disp + c * n, n, h->p.detrend);
        dsp_taper_cosine(disp + c * n, n, h->taper_n);
    }
    dsp_sosfiltfilt_execute(h->ff, disp, disp);
    for (size_t c = 0; c < nch; c++)
        dsp_cumtrapz(disp + c * n, n, dt, disp + c * n);
    dsp_sosfiltfilt_execute(h->ff, disp, disp);
    if (vel != NULL)
        memcpy(vel, disp, n * nch * sizeof *vel);
    for (size_t c = 0; c < nch; c++)
        dsp_cumtrapz(disp + c * n, n, dt, disp + c * n);
    dsp_sosfiltfilt_execute(h->ff, disp, disp);
}

double dsp_dblint_unreliable_s(const dsp_dblint *h)
{
    return (double)h->taper_n / h->fs + h->p.settle_periods / h->p.highpass_hz;
}

double dsp_dblint_gain(const dsp_dblint *h, double f)
{
    double re, im;
    dsp_sos_response(h->sos, h->nsec, f, h->fs, &re, &im);
    double m2 = re * re + im * im; /* |H|^2: one zero-phase pass */
    double x = M_PI * f / h->fs;
    double trap = x == 0 ? 1 : x / tan(x);
    return m2 * m2 * m2 * trap * trap;
}
