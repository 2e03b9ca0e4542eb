/* crop.c - a recording restricted to a time range (`--from T --to T` of the
 * analysing commands, issue 13): every time base keeps its samples with
 * from <= t <= to, with their channels' samples and flags (ingest.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/ingest.h"

static double tb_time(const ingest_timebase *tb, size_t i)
{
    return tb->t_s != NULL ? tb->t_s[i] : tb->t0_s + (double)i / tb->rate_hz;
}

shimmy_status ingest_recording_crop(ingest_recording *rec, double from_s, double to_s,
                                    char *err, size_t errlen)
{
    double lo = isnan(from_s) ? -INFINITY : from_s, hi = isnan(to_s) ? INFINITY : to_s;
    if (!(lo < hi))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "--from %g s is not before --to %g s", from_s, to_s);
    if (isinf(lo) && isinf(hi))
        return SHIMMY_OK;
    for (size_t b = 0; b < rec->n_timebases; b++) {
        ingest_timebase *tb = &rec->timebases[b];
        if (tb->n == 0)
            continue;
        if (tb->t_s == NULL && !(tb->rate_hz > 0))
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s: time base %zu has no time (samples are indexed): "
                               "--from/--to need one",
                               rec->source_path ? rec->source_path : "recording", b + 1);
        size_t i0 = 0, i1 = tb->n;
        while (i0 < tb->n && tb_time(tb, i0) < lo)
            i0++;
        while (i1 > i0 && tb_time(tb, i1 - 1) > hi)
            i1--;
        if (i1 - i0 < 2) {
            char a[32] = "the start", z[32] = "the end";
            if (!isnan(from_s))
                snprintf(a, sizeof a, "%g s", from_s);
            if (!isnan(to_s))
                snprintf(z, sizeof z, "%g s", to_s);
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s: --from/--to (%s to %s) leave %zu sample(s) of time base "
                               "%zu (it spans %g-%g s)",
                               rec->source_path ? rec->source_path : "recording", a, z,
                               i1 - i0, b + 1, tb_time(tb, 0), tb_time(tb, tb->n - 1));
        }
        size_t n = i1 - i0;
        if (tb->t_s != NULL)
            memmove(tb->t_s, tb->t_s + i0, n * sizeof *tb->t_s);
        else
            tb->t0_s = tb_time(tb, i0);
        for (size_t c = 0; c < rec->n_channels; c++) {
            ingest_channel *ch = &rec->channels[c];
            if (ch->timebase != b)
                continue;
            memmove(ch->samples, ch->samples + i0, n * sizeof *ch->samples);
            if (ch->flags != NULL)
                memmove(ch->flags, ch->flags + i0, n * sizeof *ch->flags);
            ch->nan_count = 0;
            for (size_t i = 0; i < n; i++)
                ch->nan_count += isnan(ch->samples[i]);
        }
        tb->n = n;
    }
    /* the recording's own events outside the range go with it */
    size_t k = 0;
    for (size_t i = 0; i < rec->n_events; i++) {
        ingest_event *ev = &rec->events[i];
        if (ev->t_s >= lo && ev->t_s <= hi)
            rec->events[k++] = *ev;
        else {
            free(ev->label);
            free(ev->source);
        }
    }
    rec->n_events = k;
    return SHIMMY_OK;
}
