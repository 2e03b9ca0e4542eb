/*
 * arpad.c - Burg autoregressive fit, linear prediction, and edge padding by
 * prediction (dsp.h, "AR prediction padding").
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"

/* Problems (channel ends) fitted and predicted together by
 * dsp_arpad_execute_multi: two channels' two ends. */
#define AR_LANES 4

struct dsp_arpad {
    dsp_arpad_params p;
    double *a;      /* AR_LANES x (order + 1) */
    double *work;   /* AR_LANES x 2 fit_n */
    double *rev;    /* AR_LANES / 2 x fit_n: reversed heads for the left ends */
    double *spare;  /* ext_n: the predictions of unused lanes (discarded) */
    double *taper;  /* taper_n: falling half-cosine */
};

void dsp_burg(const double *x, size_t n, size_t order, double *a, double *work)
{
    double *f = work, *b = work + n;
    memcpy(f, x, n * sizeof *f);
    memcpy(b, x, n * sizeof *b);
    for (size_t j = 0; j <= order; j++)
        a[j] = j == 0 ? 1.0 : 0.0;
    for (size_t m = 0; m < order && m + 1 < n; m++) {
        /* Reflection coefficient from forward errors f[i] and backward errors
         * b[i-1] over i = m+1 .. n-1. */
        double num = 0.0, den = 0.0;
        for (size_t i = m + 1; i < n; i++) {
            num += f[i] * b[i - 1];
            den += f[i] * f[i] + b[i - 1] * b[i - 1];
        }
        if (!(den > 0.0))
            break;
        double k = -2.0 * num / den;
        /* Levinson update a_j += k a_{m+1-j}, j = 1 .. m+1 (a_{m+1} was 0). */
        for (size_t j = 1; j <= (m + 1) / 2; j++) {
            double lo = a[j], hi = a[m + 1 - j];
            a[j] = lo + k * hi;
            if (j != m + 1 - j)
                a[m + 1 - j] = hi + k * lo;
        }
        a[m + 1] = k;
        /* Errors of order m+1; descending so b[i-1] is still of order m. */
        for (size_t i = n - 1; i > m; i--) {
            double fi = f[i], bi = b[i - 1];
            f[i] = fi + k * bi;
            b[i] = bi + k * fi;
        }
    }
}

void dsp_ar_predict(const double *a, size_t order, const double *x, size_t n, size_t m,
                    double *y)
{
    /* y[j] = -sum_k a[k] s[j-k], with s the concatenation of x and y. */
    for (size_t j = 0; j < m; j++) {
        double acc = 0.0;
        for (size_t k = 1; k <= order; k++) {
            double s = j >= k ? y[j - k] : x[n - (k - j)];
            acc -= a[k] * s;
        }
        y[j] = acc;
    }
}

void dsp_arpad_destroy(dsp_arpad *h)
{
    if (h == NULL)
        return;
    free(h->a);
    free(h->work);
    free(h->rev);
    free(h->spare);
    free(h->taper);
    free(h);
}

shimmy_status dsp_arpad_create(const dsp_arpad_params *p, dsp_arpad **out, char *err,
                               size_t errlen)
{
    *out = NULL;
    if (p->order < 1 || p->fit_n <= p->order || p->ext_n < 1 || p->taper_n > p->ext_n ||
        p->order > 100000 || p->fit_n > ((size_t)1 << 40))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "AR padding: need order >= 1, fit length > order, extension "
                           ">= 1 and taper <= extension (got order %zu, fit %zu, "
                           "extension %zu, taper %zu samples)",
                           p->order, p->fit_n, p->ext_n, p->taper_n);
    dsp_arpad *h = calloc(1, sizeof *h);
    if (h == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "AR padding: out of memory");
    h->p = *p;
    h->a = malloc(AR_LANES * (p->order + 1) * sizeof *h->a);
    h->work = malloc(AR_LANES * 2 * p->fit_n * sizeof *h->work);
    h->rev = malloc(AR_LANES / 2 * p->fit_n * sizeof *h->rev);
    h->spare = malloc(p->ext_n * sizeof *h->spare);
    h->taper = malloc((p->taper_n > 0 ? p->taper_n : 1) * sizeof *h->taper);
    if (h->a == NULL || h->work == NULL || h->rev == NULL || h->spare == NULL ||
        h->taper == NULL) {
        dsp_arpad_destroy(h);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "AR padding: out of memory");
    }
    for (size_t i = 0; i < p->taper_n; i++)
        h->taper[i] = 0.5 * (1.0 + cos(M_PI * ((double)i + 0.5) / (double)p->taper_n));
    *out = h;
    return SHIMMY_OK;
}

/*
 * AR_LANES Burg fits of the same length n and order at once: lane q is
 * dsp_burg(x[q], n, order, a[q], work + 2 n q), the same operations in the
 * same order, but the lanes' sums are formed in one loop, so that their
 * dependency chains (each sum is serial: one add per sample, waiting on the
 * previous) overlap instead of following one another. Lanes past `live`
 * repeat lane 0's input and are neither updated nor used.
 */
static void burg_lanes(const double *const x[AR_LANES], size_t live, size_t n, size_t order,
                       double *const a[AR_LANES], double *work)
{
    double *f[AR_LANES], *b[AR_LANES];
    int run[AR_LANES];
    for (size_t q = 0; q < AR_LANES; q++) {
        size_t w = q < live ? q : 0;
        f[q] = work + 2 * n * w;
        b[q] = f[q] + n;
        run[q] = q < live;
        if (!run[q])
            continue;
        memcpy(f[q], x[q], n * sizeof *f[q]);
        memcpy(b[q], x[q], n * sizeof *b[q]);
        for (size_t j = 0; j <= order; j++)
            a[q][j] = j == 0 ? 1.0 : 0.0;
    }
    const double *f0 = f[0], *f1 = f[1], *f2 = f[2], *f3 = f[3];
    const double *b0 = b[0], *b1 = b[1], *b2 = b[2], *b3 = b[3];
    for (size_t m = 0; m < order && m + 1 < n; m++) {
        double num0 = 0.0, num1 = 0.0, num2 = 0.0, num3 = 0.0;
        double den0 = 0.0, den1 = 0.0, den2 = 0.0, den3 = 0.0;
        for (size_t i = m + 1; i < n; i++) {
            num0 += f0[i] * b0[i - 1];
            den0 += f0[i] * f0[i] + b0[i - 1] * b0[i - 1];
            num1 += f1[i] * b1[i - 1];
            den1 += f1[i] * f1[i] + b1[i - 1] * b1[i - 1];
            num2 += f2[i] * b2[i - 1];
            den2 += f2[i] * f2[i] + b2[i - 1] * b2[i - 1];
            num3 += f3[i] * b3[i - 1];
            den3 += f3[i] * f3[i] + b3[i - 1] * b3[i - 1];
        }
        const double num[AR_LANES] = {num0, num1, num2, num3};
        const double den[AR_LANES] = {den0, den1, den2, den3};
        int any = 0;
        for (size_t q = 0; q < AR_LANES; q++) {
            if (!run[q])
                continue;
            if (!(den[q] > 0.0)) { /* as dsp_burg: this lane's recursion ends */
                run[q] = 0;
                continue;
            }
            any = 1;
            double k = -2.0 * num[q] / den[q];
            double *aq = a[q];
            for (size_t j = 1; j <= (m + 1) / 2; j++) {
                double lo = aq[j], hi = aq[m + 1 - j];
                aq[j] = lo + k * hi;
                if (j != m + 1 - j)
                    aq[m + 1 - j] = hi + k * lo;
            }
            aq[m + 1] = k;
            double *fq = f[q], *bq = b[q];
            for (size_t i = n - 1; i > m; i--) {
                double fi = fq[i], bi = bq[i - 1];
                fq[i] = fi + k * bi;
                bq[i] = bi + k * fi;
            }
        }
        if (!any)
            break;
    }
}

/* AR_LANES predictions at once: lane q is dsp_ar_predict(a[q], order, x[q],
 * n, m, y[q]) (the same sum in the same order), the lanes' serial sums
 * interleaved as in burg_lanes. */
static void predict_lanes(const double *const a[AR_LANES], size_t order,
                          const double *const x[AR_LANES], size_t n, size_t m,
                          double *const y[AR_LANES])
{
    const double *a0 = a[0], *a1 = a[1], *a2 = a[2], *a3 = a[3];
    const double *x0 = x[0], *x1 = x[1], *x2 = x[2], *x3 = x[3];
    double *y0 = y[0], *y1 = y[1], *y2 = y[2], *y3 = y[3];
    for (size_t j = 0; j < m; j++) {
        double acc0 = 0.0, acc1 = 0.0, acc2 = 0.0, acc3 = 0.0;
        size_t k = 1;
        for (; k <= order && k <= j; k++) { /* from the predictions */
            acc0 -= a0[k] * y0[j - k];
            acc1 -= a1[k] * y1[j - k];
            acc2 -= a2[k] * y2[j - k];
            acc3 -= a3[k] * y3[j - k];
        }
        for (; k <= order; k++) { /* from the signal's end */
            size_t i = n - (k - j);
            acc0 -= a0[k] * x0[i];
            acc1 -= a1[k] * x1[i];
            acc2 -= a2[k] * x2[i];
            acc3 -= a3[k] * x3[i];
        }
        y0[j] = acc0;
        y1[j] = acc1;
        y2[j] = acc2;
        y3[j] = acc3;
    }
}

/* The finite check and the taper of one extension y (ext_n samples) as
 * extend_one; 1 if it was not finite (then zeros). */
static int finish_one(const dsp_arpad *h, double *y)
{
    const dsp_arpad_params *p = &h->p;
    int bad = 0;
    for (size_t j = 0; j < p->ext_n; j++)
        bad |= !isfinite(y[j]);
    if (bad) {
        memset(y, 0, p->ext_n * sizeof *y);
        return 1;
    }
    for (size_t i = 0; i < p->taper_n; i++)
        y[p->ext_n - p->taper_n + i] *= h->taper[i];
    return 0;
}

/* Predicts ext_n samples after seg (m samples) into y; 1 if not finite. */
static int extend_one(dsp_arpad *h, const double *seg, size_t m, double *y)
{
    const dsp_arpad_params *p = &h->p;
    dsp_burg(seg, m, p->order, h->a, h->work);
    dsp_ar_predict(h->a, p->order, seg, m, p->ext_n, y);
    return finish_one(h, y);
}

int dsp_arpad_execute(dsp_arpad *h, const double *x, size_t n, double *y)
{
    const dsp_arpad_params *p = &h->p;
    size_t L = p->ext_n;
    memcpy(y + L, x, n * sizeof *y);
    if (n <= p->order) {
        memset(y, 0, L * sizeof *y);
        memset(y + L + n, 0, L * sizeof *y);
        return 0;
    }
    size_t m = n < p->fit_n ? n : p->fit_n;
    int bad = extend_one(h, x + n - m, m, y + L + n);
    /* Left end: the first m samples reversed, predicted, reversed back. */
    for (size_t i = 0; i < m; i++)
        h->rev[i] = x[m - 1 - i];
    double *left = y; /* filled reversed, then flipped in place */
    bad += extend_one(h, h->rev, m, left);
    for (size_t i = 0, j = L - 1; i < j; i++, j--) {
        double t = left[i];
        left[i] = left[j];
        left[j] = t;
    }
    return bad;
}

int dsp_arpad_execute_multi(dsp_arpad *h, const double *const *x, size_t n, size_t nch,
                            double *const *y)
{
    const dsp_arpad_params *p = &h->p;
    size_t L = p->ext_n;
    int bad = 0;
    if (n <= p->order) {
        for (size_t c = 0; c < nch; c++)
            bad += dsp_arpad_execute(h, x[c], n, y[c]);
        return bad;
    }
    size_t m = n < p->fit_n ? n : p->fit_n;
    /* two channels at a time: lanes 2c (right end) and 2c + 1 (left end,
     * reversed), as dsp_arpad_execute does them one after another */
    for (size_t c0 = 0; c0 < nch; c0 += AR_LANES / 2) {
        size_t nc = nch - c0 < AR_LANES / 2 ? nch - c0 : AR_LANES / 2;
        const double *in[AR_LANES];
        double *out[AR_LANES], *a[AR_LANES];
        for (size_t q = 0; q < AR_LANES; q++)
            a[q] = h->a + q * (p->order + 1);
        for (size_t c = 0; c < nc; c++) {
            const double *xc = x[c0 + c];
            double *yc = y[c0 + c];
            memcpy(yc + L, xc, n * sizeof *yc);
            double *rev = h->rev + c * p->fit_n;
            for (size_t i = 0; i < m; i++)
                rev[i] = xc[m - 1 - i];
            in[2 * c] = xc + n - m;
            out[2 * c] = yc + L + n;
            in[2 * c + 1] = rev;
            out[2 * c + 1] = yc; /* filled reversed, then flipped in place */
        }
        size_t live = 2 * nc;
        for (size_t q = live; q < AR_LANES; q++) {
            in[q] = in[0];
            out[q] = h->spare;
        }
        burg_lanes(in, live, m, p->order, a, h->work);
        for (size_t q = live; q < AR_LANES; q++)
            a[q] = a[0];
        predict_lanes((const double *const *)a, p->order, in, m, L, out);
        for (size_t c = 0; c < nc; c++) {
            bad += finish_one(h, out[2 * c]);
            double *left = out[2 * c + 1];
            bad += finish_one(h, left);
            for (size_t i = 0, j = L - 1; i < j; i++, j--) {
                double t = left[i];
                left[i] = left[j];
                left[j] = t;
            }
        }
    }
    return bad;
}
