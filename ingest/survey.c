/* survey.c - load and survey of a recording (ingest/survey.h): the sequence
 * `info`, `identify`, `motion` and `analyse` each start with. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/survey.h"

shimmy_status ingest_load(const char *rec_path, const char *gear_path, ingest_gear *gear,
                          ingest_recording *rec, char *err, size_t errlen)
{
    shimmy_status st = SHIMMY_OK;
    if (gear_path != NULL) {
        st = ingest_gear_read(gear_path, gear, err, errlen);
        if (st != SHIMMY_OK)
            return st;
    }
    st = ingest_read_recording(rec_path, gear_path != NULL ? gear : NULL, rec, err, errlen);
    if (st == SHIMMY_OK && gear_path != NULL)
        st = ingest_gear_apply(gear, rec, err, errlen);
    return st;
}

shimmy_status ingest_load_range(const char *rec_path, const char *gear_path, double from_s,
                                double to_s, ingest_gear *gear, ingest_recording *rec,
                                char *err, size_t errlen)
{
    shimmy_status st = ingest_load(rec_path, gear_path, gear, rec, err, errlen);
    if (st == SHIMMY_OK && (!isnan(from_s) || !isnan(to_s)))
        st = ingest_recording_crop(rec, from_s, to_s, err, errlen);
    return st;
}

void ingest_survey_init(ingest_survey_result *s)
{
    memset(s, 0, sizeof *s);
    ingest_time_params_init(&s->time_params);
    ingest_clip_params_init(&s->clip_params);
}

void ingest_survey_release(ingest_survey_result *s)
{
    free(s->time);
    free(s->stats);
    ingest_survey_init(s);
}

shimmy_status ingest_survey(ingest_recording *rec, const ingest_time_params *tp,
                            const ingest_clip_params *cp, ingest_survey_result *out, char *err,
                            size_t errlen)
{
    ingest_survey_release(out);
    if (tp != NULL)
        out->time_params = *tp;
    if (cp != NULL)
        out->clip_params = *cp;
    const char *file = rec->source_path ? rec->source_path : "recording";
    size_t nt = rec->n_timebases, nc = rec->n_channels;
    out->time = calloc(nt ? nt : 1, sizeof *out->time);
    out->stats = calloc(nc ? nc : 1, sizeof *out->stats);
    if (out->time == NULL || out->stats == NULL) {
        ingest_survey_release(out);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", file);
    }
    out->n_timebases = nt;
    out->n_channels = nc;
    shimmy_status st = SHIMMY_OK;
    for (size_t i = 0; i < nt && st == SHIMMY_OK; i++)
        st = ingest_check_timebase(&rec->timebases[i], &out->time_params, &out->time[i], err,
                                   errlen);
    for (size_t c = 0; c < nc && st == SHIMMY_OK; c++) {
        ingest_channel *ch = &rec->channels[c];
        st = ingest_channel_stats_compute(rec, ch, &out->clip_params,
                                          ch->timebase < nt ? &out->time[ch->timebase] : NULL,
                                          &out->stats[c], err, errlen);
    }
    if (st != SHIMMY_OK) {
        /* the checks see arrays, not files: the file is named here */
        shimmy_err_prefix(err, errlen, "%s", file);
        ingest_survey_release(out);
    }
    return st;
}
