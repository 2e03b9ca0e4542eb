/* clip.c - flags samples stuck at a channel's extreme (suspected clipping of
 * the sensor or its recorder) and missing samples. A run counts when at
 * least min_run consecutive samples lie within rel_tol * (max - min) of the
 * channel's max or min: a sampled sine touches its peak in one or two
 * samples, a saturated amplifier stays there. Once such a run shows that an
 * extreme is the saturation level, every sample at that extreme is clipped,
 * also in shorter runs (a peak that just reached the level). */
#include "ingest/ingest.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void ingest_clip_params_init(ingest_clip_params *p)
{
    p->min_run = 5;
    p->rel_tol = 1e-6;
}

shimmy_status ingest_check_clipping(const ingest_recording *rec, ingest_channel *ch,
                                    const ingest_clip_params *p,
                                    ingest_clip_result *res, char *err, size_t errlen)
{
    ingest_clip_params def;
    if (p == NULL) {
        ingest_clip_params_init(&def);
        p = &def;
    }
    if (p->min_run < 2 || !(p->rel_tol >= 0.0 && p->rel_tol < 0.5))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "clipping check: min_run %zu must be >= 2 and rel_tol %g in "
                           "[0, 0.5)",
                           p->min_run, p->rel_tol);
    ingest_clip_result r;
    memset(&r, 0, sizeof r);
    r.min = r.max = NAN;
    size_t n = ingest_channel_length(rec, ch);
    if (n > 0 && ch->flags == NULL) {
        ch->flags = calloc(n, 1);
        if (ch->flags == NULL)
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    } else {
        const unsigned char keep = (unsigned char)~(INGEST_FLAG_CLIPPED | INGEST_FLAG_MISSING);
        for (size_t i = 0; i < n; i++)
            ch->flags[i] &= keep;
    }
    const double *x = ch->samples;
    double lo = INFINITY, hi = -INFINITY;
    /* fabs(v) <= DBL_MAX: finite (false for NaN and the infinities) in one
     * comparison; the extremes in the same order as a plain scan */
    for (size_t i = 0; i < n; i++) {
        double v = x[i];
        if (fabs(v) <= DBL_MAX) {
            lo = v < lo ? v : lo;
            hi = v > hi ? v : hi;
        } else if (isnan(v))
            ch->flags[i] |= INGEST_FLAG_MISSING;
    }
    if (lo <= hi) {
        r.min = lo;
        r.max = hi;
        r.constant = lo == hi;
    }
    if (lo < hi) {
        double tol = p->rel_tol * (hi - lo);
        const double at_hi = hi - tol, at_lo = lo + tol;
        /* Pass 1: the runs of >= min_run samples establish that an extreme is
         * the channel's saturation level. */
        int established[3] = {0, 0, 0}; /* by kind: 1 at max, 2 at min */
        int kind = 0; /* of the current run: 0 none, 1 at max, 2 at min */
        size_t start = 0;
        for (size_t i = 0; i <= n; i++) {
            /* outside a run, four samples at a time while all four lie
             * strictly between the levels (k = 0 each; NaN and the
             * infinities fail the test and take the path below) */
            if (kind == 0)
                while (i + 4 <= n && ((x[i] < at_hi) & (x[i] > at_lo) & (x[i + 1] < at_hi) &
                                      (x[i + 1] > at_lo) & (x[i + 2] < at_hi) &
                                      (x[i + 2] > at_lo) & (x[i + 3] < at_hi) &
                                      (x[i + 3] > at_lo)))
                    i += 4;
            int k = 0;
            if (i < n && fabs(x[i]) <= DBL_MAX)
                k = x[i] >= at_hi ? 1 : x[i] <= at_lo ? 2 : 0;
            if (k == kind)
                continue;
            if (kind != 0 && i - start >= p->min_run) {
                r.n_runs++;
                established[kind] = 1;
            }
            kind = k;
            start = i;
        }
        /* Pass 2: at an established saturation level every sample is clipped,
         * also a run shorter than min_run (a peak that just reached the level:
         * its true value is unknown, >= the level). */
        for (size_t i = 0; i < n && (established[1] || established[2]); i++) {
            int k = 0;
            if (fabs(x[i]) <= DBL_MAX)
                k = x[i] >= at_hi ? 1 : x[i] <= at_lo ? 2 : 0;
            if (k != 0 && established[k]) {
                if (r.n_samples == 0)
                    r.first_index = i;
                r.n_samples++;
                ch->flags[i] |= INGEST_FLAG_CLIPPED;
            }
        }
    }
    if (res != NULL)
        *res = r;
    return SHIMMY_OK;
}
