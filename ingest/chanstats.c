/* chanstats.c - the per-channel statistics of `shimmy info` and of the
 * report's channel table: samples, rate, duration, mean, RMS, NaN count and
 * the clipping check, computed in one place. */
#include "ingest/ingest.h"

#include <float.h>
#include <math.h>
#include <string.h>

shimmy_status ingest_channel_stats_compute(const ingest_recording *rec, ingest_channel *ch,
                                           const ingest_clip_params *clip,
                                           const ingest_time_result *tr,
                                           ingest_channel_stats *s, char *err,
                                           size_t errlen)
{
    memset(s, 0, sizeof *s);
    s->mean = s->rms = s->duration_s = s->clip_first_s = NAN;
    if (ch->timebase >= rec->n_timebases)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "channel '%s': time base %zu does not exist", ch->name,
                           ch->timebase + 1);
    shimmy_status st = ingest_check_clipping(rec, ch, clip, &s->clip, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    const ingest_timebase *tb = &rec->timebases[ch->timebase];
    s->n = tb->n;
    double median_dt = tr != NULL ? tr->median_dt_s : NAN;
    /* Explicit times without a nominal rate: the rate of the median interval. */
    s->rate_hz = tb->rate_hz > 0.0                          ? tb->rate_hz
                 : isfinite(median_dt) && median_dt > 0.0 ? 1.0 / median_dt
                                                            : 0.0;
    if (tb->n > 0 && isfinite(median_dt))
        s->duration_s = ingest_channel_time(rec, ch, tb->n - 1) -
                        ingest_channel_time(rec, ch, 0) + median_dt;
    /* Sums of deviations from a reference sample (shifted data: a constant
     * channel has its exact mean, and the RMS loses no digits to the mean). */
    double ref = NAN, sum = 0.0, sum2 = 0.0;
    size_t finite = 0, i = 0;
    const double *xs = ch->samples;
    /* up to the first finite sample, which is the reference; then the
     * sums in sample order (fabs(x) <= DBL_MAX: finite, in one test) */
    for (; i < tb->n && !(fabs(xs[i]) <= DBL_MAX); i++)
        s->nan_count += isnan(xs[i]) ? 1u : 0u;
    if (i < tb->n)
        ref = xs[i];
    for (; i < tb->n; i++) {
        double x = xs[i];
        if (fabs(x) <= DBL_MAX) {
            sum += x - ref;
            sum2 += (x - ref) * (x - ref);
            finite++;
        } else if (isnan(x))
            s->nan_count++;
    }
    if (finite > 0) {
        double m = sum / (double)finite; /* mean - ref */
        s->mean = ref + m;
        /* mean(x^2) = ref^2 + 2 ref mean(x - ref) + mean((x - ref)^2) */
        double ms = ref * ref + 2.0 * ref * m + sum2 / (double)finite;
        s->rms = sqrt(ms > 0.0 ? ms : 0.0);
    }
    if (s->clip.n_runs > 0)
        s->clip_first_s = ingest_channel_time(rec, ch, s->clip.first_index);
    return SHIMMY_OK;
}
