/*
 * integrate.c - time-domain helpers of the integration chain: cumulative
 * trapezoid (scipy.integrate.cumulative_trapezoid, initial=0), mean/linear
 * detrend, cosine end taper.
 */
#include <math.h>

#include "dsp/dsp.h"

void dsp_cumtrapz(const double *x, size_t n, double dt, double *y)
{
    if (n == 0)
        return;
    /* SciPy: cumsum(dx * (x[1:] + x[:-1]) / 2.0), a sequential sum. */
    double prev = x[0], s = 0;
    y[0] = 0;
    for (size_t i = 1; i < n; i++) {
        double cur = x[i];
        s += dt * (cur + prev) / 2.0;
        y[i] = s;
        prev = cur;
    }
}

void dsp_detrend_apply(double *x, size_t n, dsp_detrend how)
{
    if (n == 0 || how == DSP_DETREND_NONE)
        return;
    double mean = 0;
    for (size_t i = 0; i < n; i++)
        mean += x[i];
    mean /= (double)n;
    if (how == DSP_DETREND_MEAN || n < 2) {
        for (size_t i = 0; i < n; i++)
            x[i] -= mean;
        return;
    }
    /* Least-squares line against the centred index t = i - (n-1)/2, so the
     * slope and the mean decouple. */
    double tc = 0.5 * (double)(n - 1), stt = 0, sty = 0;
    for (size_t i = 0; i < n; i++) {
        double t = (double)i - tc;
        stt += t * t;
        sty += t * (x[i] - mean);
    }
    double slope = sty / stt;
    for (size_t i = 0; i < n; i++)
        x[i] -= mean + slope * ((double)i - tc);
}

void dsp_taper_cosine(double *x, size_t n, size_t m)
{
    if (m > n / 2)
        m = n / 2;
    for (size_t i = 0; i < m; i++) {
        double w = 0.5 * (1 - cos(M_PI * ((double)i + 0.5) / (double)m));
        x[i] *= w;
        x[n - 1 - i] *= w;
    }
}
