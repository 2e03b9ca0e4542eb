/*
 * arpad.c - Burg autoregressive fit, linear prediction, and edge padding by
 * prediction (dsp.h, "AR prediction padding").
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"

struct dsp_arpad {
    dsp_arpad_params p;
    double *a;      /* order + 1 */
    double *work;   /* 2 fit_n */
    double *rev;    /* fit_n: reversed head for the left end */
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
    h->a = malloc((p->order + 1) * sizeof *h->a);
    h->work = malloc(2 * p->fit_n * sizeof *h->work);
    h->rev = malloc(p->fit_n * sizeof *h->rev);
    h->taper = malloc((p->taper_n > 0 ? p->taper_n : 1) * sizeof *h->taper);
    if (h->a == NULL || h->work == NULL || h->rev == NULL || h->taper == NULL) {
        dsp_arpad_destroy(h);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "AR padding: out of memory");
    }
    for (size_t i = 0; i < p->taper_n; i++)
        h->taper[i] = 0.5 * (1.0 + cos(M_PI * ((double)i + 0.5) / (double)p->taper_n));
    *out = h;
    return SHIMMY_OK;
}

/* Predicts ext_n samples after seg (m samples) into y; 1 if not finite. */
static int extend_one(dsp_arpad *h, const double *seg, size_t m, double *y)
{
    const dsp_arpad_params *p = &h->p;
    dsp_burg(seg, m, p->order, h->a, h->work);
    dsp_ar_predict(h->a, p->order, seg, m, p->ext_n, y);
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
