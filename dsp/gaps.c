/*
 * gaps.c - runs of invalid samples (NaN/Inf dropouts, flagged clipping):
 * bridge the short interior ones, split the signal at the others, so that
 * no filter ever runs through a gap.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsp/dsp.h"

void dsp_gaps_init(dsp_gaps *g) { memset(g, 0, sizeof *g); }

void dsp_gaps_release(dsp_gaps *g)
{
    if (g == NULL)
        return;
    free(g->seg);
    memset(g, 0, sizeof *g);
}

static int invalid(const double *x, const unsigned char *flags, size_t i)
{
    return !isfinite(x[i]) || (flags != NULL && flags[i] != 0);
}

/* Fills y[s .. e-1] between the valid samples y[s-1] and y[e]; cubic uses
 * y[s-2] and y[e+1] too when they were valid in the input (ok2l, ok2r). */
static void bridge(double *y, size_t s, size_t e, dsp_interp method, int ok2l, int ok2r)
{
    double x0 = (double)(s - 1), x1 = (double)e;
    double y0 = y[s - 1], y1 = y[e];
    if (method == DSP_INTERP_CUBIC && ok2l && ok2r) {
        /* Lagrange through (s-2, s-1, e, e+1). */
        double xs[4] = {(double)(s - 2), x0, x1, (double)(e + 1)};
        double ys[4] = {y[s - 2], y0, y1, y[e + 1]};
        for (size_t i = s; i < e; i++) {
            double t = (double)i, v = 0;
            for (int a = 0; a < 4; a++) {
                double l = ys[a];
                for (int b = 0; b < 4; b++)
                    if (b != a)
                        l *= (t - xs[b]) / (xs[a] - xs[b]);
                v += l;
            }
            y[i] = v;
        }
        return;
    }
    for (size_t i = s; i < e; i++)
        y[i] = y0 + (y1 - y0) * ((double)i - x0) / (x1 - x0);
}

shimmy_status dsp_gaps_process(const double *x, const unsigned char *flags, size_t n,
                               size_t max_bridge, dsp_interp method, size_t min_len,
                               double *y, dsp_gaps *g, char *err, size_t errlen)
{
    dsp_gaps_release(g);
    if (method != DSP_INTERP_LINEAR && method != DSP_INTERP_CUBIC)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "gap bridging: unknown interpolation method %d", (int)method);
    if (n == 0)
        return SHIMMY_OK;
    /* Mark invalid samples as NaN in y first (y may equal x), remembering
     * validity in the NaN pattern: bridged samples are written only after
     * their run's neighbours have been read. */
    unsigned char *bad = malloc(n);
    if (bad == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "gap bridging: out of memory");
    for (size_t i = 0; i < n; i++) {
        bad[i] = (unsigned char)invalid(x, flags, i);
        y[i] = bad[i] ? NAN : x[i];
    }
    for (size_t i = 0; i < n;) {
        if (!bad[i]) {
            i++;
            continue;
        }
        size_t s = i;
        while (i < n && bad[i])
            i++;
        size_t e = i; /* run [s, e) */
        g->n_runs++;
        if (s > 0 && e < n && e - s <= max_bridge) {
            int ok2l = s >= 2 && !bad[s - 2];
            int ok2r = e + 1 < n && !bad[e + 1];
            bridge(y, s, e, method, ok2l, ok2r);
            g->n_bridged_runs++;
            g->n_bridged_samples += e - s;
        }
    }
    free(bad);
    /* Segments: maximal runs of finite y. At most n / 2 + 1 of them. */
    size_t cap = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(y[i]) && (i == 0 || !isfinite(y[i - 1])))
            cap++;
    g->seg = cap > 0 ? malloc(cap * sizeof *g->seg) : NULL;
    if (cap > 0 && g->seg == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "gap bridging: out of memory");
    for (size_t i = 0; i < n;) {
        if (!isfinite(y[i])) {
            g->n_invalid++;
            i++;
            continue;
        }
        size_t s = i;
        while (i < n && isfinite(y[i]))
            i++;
        if (i - s >= min_len && i - s > 0) {
            g->seg[g->nseg].start = s;
            g->seg[g->nseg].len = i - s;
            g->nseg++;
        } else {
            g->n_short_dropped++;
        }
    }
    return SHIMMY_OK;
}
