/*
 * resample.c - polyphase rational resampling as scipy.signal.resample_poly
 * (upsample by `up`, Kaiser-windowed sinc low-pass, downsample by `down`),
 * and rational approximation of an arbitrary rate ratio.
 */
#include <math.h>
#include <stdlib.h>

#include "dsp/dsp.h"

struct dsp_resample {
    size_t up, down, n_in, n_out, pre_remove, hlen;
    double *h; /* FIR with SciPy's n_pre_pad leading zeros, hlen taps */
};

static size_t gcd(size_t a, size_t b)
{
    while (b != 0) {
        size_t t = a % b;
        a = b;
        b = t;
    }
    return a;
}

/* Modified Bessel function I0 by its power series, sum ((x/2)^k / k!)^2:
 * all terms positive, so the relative error stays at rounding level for the
 * small arguments (beta = 5) the Kaiser window needs. */
static double bessel_i0(double x)
{
    double q = x * x / 4, term = 1, sum = 1;
    for (int k = 1; k < 500; k++) {
        term *= q / ((double)k * (double)k);
        sum += term;
        if (term < sum * 1e-17)
            break;
    }
    return sum;
}

static double sinc(double x) { return x == 0 ? 1 : sin(M_PI * x) / (M_PI * x); }

void dsp_resample_destroy(dsp_resample *h)
{
    if (h == NULL)
        return;
    free(h->h);
    free(h);
}

shimmy_status dsp_resample_create(size_t up, size_t down, size_t n_in, dsp_resample **out,
                                  char *err, size_t errlen)
{
    *out = NULL;
    if (up == 0 || down == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "resampling: factors up = %zu, down = %zu must be >= 1", up, down);
    if (n_in == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "resampling: no input samples");
    size_t g = gcd(up, down);
    up /= g;
    down /= g;
    if (up > DSP_RESAMPLE_MAX_FACTOR || down > DSP_RESAMPLE_MAX_FACTOR)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "resampling: reduced factors %zu/%zu exceed %d (approximate the "
                           "ratio with dsp_rational_approx)",
                           up, down, DSP_RESAMPLE_MAX_FACTOR);
    if (n_in > ((size_t)-1) / up)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "resampling: too many samples");
    dsp_resample *h = calloc(1, sizeof *h);
    if (h == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "resampling: out of memory");
    h->up = up;
    h->down = down;
    h->n_in = n_in;
    h->n_out = (n_in * up + down - 1) / down;
    if (up == 1 && down == 1) { /* SciPy returns a copy */
        *out = h;
        return SHIMMY_OK;
    }
    /* firwin(2 L + 1, 1 / max_rate, window=('kaiser', 5.0)) * up. */
    size_t max_rate = up > down ? up : down;
    size_t half_len = 10 * max_rate, ntaps = 2 * half_len + 1;
    size_t pre_pad = down - half_len % down;
    h->pre_remove = (half_len + pre_pad) / down;
    h->hlen = pre_pad + ntaps;
    h->h = calloc(h->hlen, sizeof *h->h);
    if (h->h == NULL) {
        dsp_resample_destroy(h);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "resampling: out of memory");
    }
    double fc = 1.0 / (double)max_rate, alpha = 0.5 * (double)(ntaps - 1);
    const double beta = 5.0;
    double i0b = bessel_i0(beta), s = 0;
    double *t = h->h + pre_pad;
    for (size_t i = 0; i < ntaps; i++) {
        double m = (double)i - alpha, r = m / alpha;
        double w = bessel_i0(beta * sqrt(1 - r * r)) / i0b;
        t[i] = fc * sinc(fc * m) * w;
        s += t[i];
    }
    for (size_t i = 0; i < ntaps; i++)
        t[i] = t[i] / s * (double)up;
    *out = h;
    return SHIMMY_OK;
}

size_t dsp_resample_nout(const dsp_resample *h) { return h->n_out; }

void dsp_resample_execute(dsp_resample *h, const double *x, double *y)
{
    if (h->h == NULL) {
        for (size_t i = 0; i < h->n_out; i++)
            y[i] = x[i];
        return;
    }
    /* Output m is sample (m + pre_remove) down of the full convolution of h
     * with x upsampled by zero insertion: only taps k = idx - j up hit
     * input samples j. */
    const size_t up = h->up;
    for (size_t m = 0; m < h->n_out; m++) {
        size_t idx = (m + h->pre_remove) * h->down;
        size_t k = idx % up;
        size_t j = idx / up; /* input index for tap k */
        if (j >= h->n_in) {  /* skip taps that fall past the input's end */
            size_t skip = j - (h->n_in - 1);
            k += skip * up;
            j = h->n_in - 1;
        }
        double acc = 0;
        for (; k < h->hlen; k += up) {
            acc += h->h[k] * x[j];
            if (j == 0)
                break;
            j--;
        }
        y[m] = acc;
    }
}

shimmy_status dsp_rational_approx(double ratio, size_t max_factor, double rel_tol,
                                  size_t *up, size_t *down, double *rel_err, char *err,
                                  size_t errlen)
{
    if (!(isfinite(ratio) && ratio > 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "rate ratio %g must be positive and finite", ratio);
    if (max_factor == 0 || !(rel_tol >= 0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "rational approximation: max factor must be >= 1, tolerance >= 0");
    /* Convergents p/q of the continued fraction of ratio. */
    double pm2 = 0, pm1 = 1, qm2 = 1, qm1 = 0, r = ratio;
    double best_p = 0, best_q = 0, best_e = INFINITY;
    for (int it = 0; it < 64; it++) {
        double a = floor(r);
        double p = a * pm1 + pm2, q = a * qm1 + qm2;
        if (p > (double)max_factor || q > (double)max_factor)
            break;
        if (p >= 1) {
            double e = fabs(p / q - ratio) / ratio;
            if (e < best_e) {
                best_e = e;
                best_p = p;
                best_q = q;
            }
            if (e <= rel_tol)
                break;
        }
        pm2 = pm1;
        pm1 = p;
        qm2 = qm1;
        qm1 = q;
        double frac = r - a;
        if (frac <= 0)
            break;
        r = 1 / frac;
    }
    if (best_p < 1 || best_e > rel_tol)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "rate ratio %.17g has no rational approximation with factors <= "
                           "%zu within relative error %g (best %g)",
                           ratio, max_factor, rel_tol, best_e);
    *up = (size_t)best_p;
    *down = (size_t)best_q;
    if (rel_err != NULL)
        *rel_err = best_e;
    return SHIMMY_OK;
}
