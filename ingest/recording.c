/* recording.c - the recording model: channels, time bases, notes. */
#include "ingest/ingest.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void ingest_recording_init(ingest_recording *rec)
{
    memset(rec, 0, sizeof *rec);
}

void ingest_recording_release(ingest_recording *rec)
{
    if (rec == NULL)
        return;
    for (size_t i = 0; i < rec->n_channels; i++) {
        ingest_channel *ch = &rec->channels[i];
        free(ch->name);
        free(ch->unit_file);
        free(ch->unit);
        free(ch->samples);
        free(ch->flags);
    }
    free(rec->channels);
    for (size_t i = 0; i < rec->n_timebases; i++) {
        free(rec->timebases[i].t_s);
        free(rec->timebases[i].source);
    }
    free(rec->timebases);
    for (size_t i = 0; i < rec->n_notes; i++)
        free(rec->notes[i]);
    free(rec->notes);
    for (size_t i = 0; i < rec->n_events; i++) {
        free(rec->events[i].label);
        free(rec->events[i].source);
    }
    free(rec->events);
    for (size_t i = 0; i < rec->n_parts; i++) {
        free(rec->parts[i].path);
        free(rec->parts[i].channels);
    }
    free(rec->parts);
    free(rec->source_path);
    free(rec->format_detail);
    memset(rec, 0, sizeof *rec);
}

const char *ingest_format_name(ingest_format format)
{
    switch (format) {
    case INGEST_FORMAT_CSV: return "csv";
    case INGEST_FORMAT_MAT_V4: return "mat-v4";
    case INGEST_FORMAT_MAT_V5: return "mat-v5";
    case INGEST_FORMAT_MAT_V73: return "mat-v7.3";
    case INGEST_FORMAT_UNKNOWN: break;
    }
    return "unknown";
}

shimmy_status ingest_recording_add_timebase(ingest_recording *rec, size_t n,
                                            double rate_hz, double t0_s,
                                            double *t_s, const char *source,
                                            size_t *index_out, char *err,
                                            size_t errlen)
{
    if (!(rate_hz >= 0.0) || !isfinite(rate_hz) || !isfinite(t0_s)) {
        free(t_s);
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "time base: rate %g Hz or start %g s is not valid", rate_hz,
                           t0_s);
    }
    ingest_timebase *tb = realloc(rec->timebases, (rec->n_timebases + 1) * sizeof *tb);
    char *src = shimmy_strdup(source ? source : "index");
    if (tb == NULL || src == NULL) {
        if (tb != NULL)
            rec->timebases = tb;
        free(src);
        free(t_s);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    rec->timebases = tb;
    tb[rec->n_timebases] = (ingest_timebase){
        .n = n, .rate_hz = rate_hz, .t0_s = t0_s, .t_s = t_s, .source = src};
    if (index_out != NULL)
        *index_out = rec->n_timebases;
    rec->n_timebases++;
    return SHIMMY_OK;
}

shimmy_status ingest_recording_add_channel(ingest_recording *rec, const char *name,
                                           const char *unit_file, double *samples,
                                           size_t timebase, char *err,
                                           size_t errlen)
{
    if (timebase >= rec->n_timebases) {
        free(samples);
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "channel '%s': time base %zu does not exist", name, timebase);
    }
    size_t n = rec->timebases[timebase].n;
    ingest_channel *chs = realloc(rec->channels, (rec->n_channels + 1) * sizeof *chs);
    if (chs == NULL) {
        free(samples);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    rec->channels = chs;
    ingest_channel ch = {0};
    ch.name = shimmy_strdup(name);
    ch.unit_file = shimmy_strdup(unit_file ? unit_file : "");
    ch.unit = shimmy_strdup(unit_file ? unit_file : "");
    ch.samples = samples;
    ch.timebase = timebase;
    if (ch.name == NULL || ch.unit_file == NULL || ch.unit == NULL) {
        free(ch.name);
        free(ch.unit_file);
        free(ch.unit);
        free(samples);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    for (size_t i = 0; i < n; i++)
        ch.nan_count += isnan(samples[i]) ? 1u : 0u;
    chs[rec->n_channels++] = ch;
    return SHIMMY_OK;
}

void ingest_recording_note(ingest_recording *rec, const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    char **notes = realloc(rec->notes, (rec->n_notes + 1) * sizeof *notes);
    if (notes == NULL) {
        rec->notes_lost = 1;
        return;
    }
    rec->notes = notes;
    char *copy = shimmy_strdup(buf);
    if (copy != NULL)
        notes[rec->n_notes++] = copy;
    else
        rec->notes_lost = 1;
}

shimmy_status ingest_recording_add_event(ingest_recording *rec, const char *label, size_t len,
                                         const char *source, size_t timebase, double t_s,
                                         size_t line, char *err, size_t errlen)
{
    if (len > 200)
        len = 200;
    ingest_event *ev = realloc(rec->events, (rec->n_events + 1) * sizeof *ev);
    if (ev == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    rec->events = ev;
    char *l = malloc(len + 1), *s = shimmy_strdup(source ? source : "");
    if (l == NULL || s == NULL) {
        free(l);
        free(s);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    memcpy(l, label, len);
    l[len] = '\0';
    size_t at = rec->n_events;
    while (at > 0 && ev[at - 1].t_s > t_s)
        at--;
    memmove(ev + at + 1, ev + at, (rec->n_events - at) * sizeof *ev);
    ev[at] = (ingest_event){.label = l, .source = s, .timebase = timebase, .t_s = t_s,
                            .line = line};
    rec->n_events++;
    return SHIMMY_OK;
}

ingest_channel *ingest_find_channel(const ingest_recording *rec, const char *name)
{
    for (size_t i = 0; i < rec->n_channels; i++)
        if (strcmp(rec->channels[i].name, name) == 0)
            return &rec->channels[i];
    return NULL;
}

size_t ingest_channel_length(const ingest_recording *rec, const ingest_channel *ch)
{
    return rec->timebases[ch->timebase].n;
}

double ingest_channel_time(const ingest_recording *rec, const ingest_channel *ch,
                           size_t i)
{
    const ingest_timebase *tb = &rec->timebases[ch->timebase];
    if (tb->t_s != NULL)
        return tb->t_s[i];
    if (tb->rate_hz > 0.0)
        return tb->t0_s + (double)i / tb->rate_hz;
    return (double)i; /* indexed: no time information */
}

void ingest_read_options_init(ingest_read_options *opt)
{
    memset(opt, 0, sizeof *opt);
}
