/* survey.c - load and survey of a recording (ingest/survey.h): the sequence
 * `info`, `identify`, `motion` and `analyse` each start with. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ingest/survey.h"

/* Channel statistics run in parallel threads only from this many samples
 * in all (a thread costs about as much as 10^5 samples' statistics). */
#define SURVEY_PARALLEL_SAMPLES ((size_t)1 << 20)
#define SURVEY_MAX_THREADS 16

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
    if (st == SHIMMY_OK && rec->notes_lost) /* e.g. a note of the gear file's conversion */
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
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

shimmy_status ingest_probe_span(const char *rec_path, const char *gear_path, ingest_span *out,
                                char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    ingest_gear gear;
    ingest_recording rec;
    ingest_gear_init(&gear);
    ingest_recording_init(&rec);
    shimmy_status st = ingest_load(rec_path, gear_path, &gear, &rec, err, errlen);
    if (st == SHIMMY_OK && rec.n_timebases == 0)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: no samples", rec_path);
    if (st == SHIMMY_OK) {
        size_t best = 0;
        for (size_t b = 1; b < rec.n_timebases; b++)
            if (rec.timebases[b].n > rec.timebases[best].n)
                best = b;
        const ingest_timebase *tb = &rec.timebases[best];
        out->n_samples = tb->n;
        out->rate_hz = tb->rate_hz;
        out->t_first_s = tb->n > 0 ? (tb->t_s ? tb->t_s[0] : tb->t0_s) : NAN;
        out->t_last_s = tb->n == 0 ? NAN
                        : tb->t_s ? tb->t_s[tb->n - 1]
                        : tb->rate_hz > 0 ? tb->t0_s + (double)(tb->n - 1) / tb->rate_hz
                                          : (double)(tb->n - 1);
    }
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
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

/* One thread's share of the channel statistics: channels first, first +
 * step, ... in order, stopping at the first error (its channel in
 * failed_at, the message in err). */
typedef struct stats_job {
    ingest_recording *rec;
    ingest_survey_result *out;
    size_t first, step;
    size_t failed_at; /* n_channels when none failed */
    shimmy_status st;
    char err[SHIMMY_ERRLEN];
} stats_job;

static void *stats_worker(void *arg)
{
    stats_job *j = arg;
    size_t nt = j->rec->n_timebases, nc = j->rec->n_channels;
    j->failed_at = nc;
    j->st = SHIMMY_OK;
    for (size_t c = j->first; c < nc; c += j->step) {
        ingest_channel *ch = &j->rec->channels[c];
        j->st = ingest_channel_stats_compute(
            j->rec, ch, &j->out->clip_params,
            ch->timebase < nt ? &j->out->time[ch->timebase] : NULL, &j->out->stats[c], j->err,
            sizeof j->err);
        if (j->st != SHIMMY_OK) {
            j->failed_at = c;
            break;
        }
    }
    return NULL;
}

/* Every channel's statistics. Channels are independent (each has its own
 * samples and flags), so on a long recording they are shared out among the
 * cores, channel c to thread c mod T; each channel is computed exactly as
 * alone, so the results do not depend on the thread count. The error
 * reported is that of the first failing channel, as in a serial loop. */
static shimmy_status all_channel_stats(ingest_recording *rec, ingest_survey_result *out,
                                       char *err, size_t errlen)
{
    size_t nc = rec->n_channels, samples = 0;
    for (size_t c = 0; c < nc; c++)
        samples += ingest_channel_length(rec, &rec->channels[c]);
    long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    size_t threads = cpus > 1 ? (size_t)cpus : 1;
    if (threads > SURVEY_MAX_THREADS)
        threads = SURVEY_MAX_THREADS;
    if (threads > nc)
        threads = nc;
    if (samples < SURVEY_PARALLEL_SAMPLES || threads < 2)
        threads = 1;
    stats_job jobs[SURVEY_MAX_THREADS];
    pthread_t tid[SURVEY_MAX_THREADS];
    int started[SURVEY_MAX_THREADS] = {0};
    for (size_t k = 0; k < threads; k++)
        jobs[k] = (stats_job){.rec = rec, .out = out, .first = k, .step = threads};
    for (size_t k = 1; k < threads; k++)
        started[k] = pthread_create(&tid[k], NULL, stats_worker, &jobs[k]) == 0;
    stats_worker(&jobs[0]);
    for (size_t k = 1; k < threads; k++) {
        if (started[k])
            pthread_join(tid[k], NULL);
        else
            stats_worker(&jobs[k]); /* no thread: here, after the others */
    }
    size_t best = 0;
    for (size_t k = 1; k < threads; k++)
        if (jobs[k].failed_at < jobs[best].failed_at)
            best = k;
    if (threads == 0 || jobs[best].st == SHIMMY_OK)
        return SHIMMY_OK;
    return shimmy_errf(err, errlen, jobs[best].st, "%s", jobs[best].err);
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
    if (st == SHIMMY_OK)
        st = all_channel_stats(rec, out, err, errlen);
    if (st != SHIMMY_OK) {
        /* the checks see arrays, not files: the file is named here */
        shimmy_err_prefix(err, errlen, "%s", file);
        ingest_survey_release(out);
    }
    return st;
}
