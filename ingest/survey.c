/* survey.c - load and survey of a recording (ingest/survey.h): the sequence
 * `info`, `identify`, `motion` and `analyse` each start with. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ingest/range_internal.h"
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

/* The gear file's recording is one file, read as ingest_read reads it
 * (no [recording] files, no channel with `file =`). */
static int single_file(const ingest_gear *gear)
{
    if (gear == NULL)
        return 1;
    if (gear->n_files > 0)
        return 0;
    for (size_t i = 0; i < gear->n_channels; i++)
        if (gear->channels[i].file != NULL)
            return 0;
    return 1;
}

/*
 * The range reading of ingest_load (range_internal.h): the recording with
 * only its rows of the range (req->probe: its first rows) when the reader
 * can, applied as ingest_load applies it; *done = 0 (and rec, gear
 * released) when it cannot, for the caller's whole reading.
 */
static shimmy_status load_by_range(const char *rec_path, const char *gear_path,
                                   ingest_range_req *req, ingest_gear *gear,
                                   ingest_recording *rec, int *done, char *err,
                                   size_t errlen)
{
    *done = 0;
    shimmy_status st = SHIMMY_OK;
    if (gear_path != NULL) {
        st = ingest_gear_read(gear_path, gear, err, errlen);
        if (st != SHIMMY_OK)
            return st;
    }
    if (!single_file(gear_path != NULL ? gear : NULL))
        return SHIMMY_OK;
    ingest_read_options opt;
    ingest_read_options_init(&opt);
    if (gear_path != NULL)
        ingest_gear_read_options(gear, &opt);
    st = ingest_read_range(rec_path, &opt, req, rec, err, errlen);
    if (st != SHIMMY_OK || req->fallback)
        return st;
    if (gear_path != NULL) {
        /* what it finds wrong the whole reading finds too: it says so */
        char scratch[SHIMMY_ERRLEN];
        st = ingest_gear_apply(gear, rec, scratch, sizeof scratch);
        if (st == SHIMMY_ERR_NOMEM) {
            ingest_recording_release(rec);
            return shimmy_errf(err, errlen, st, "%s", scratch);
        }
        if (st != SHIMMY_OK) {
            ingest_recording_release(rec);
            return SHIMMY_OK;
        }
    }
    if (rec->notes_lost) {
        ingest_recording_release(rec);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    *done = 1;
    return SHIMMY_OK;
}

shimmy_status ingest_load_range(const char *rec_path, const char *gear_path, double from_s,
                                double to_s, ingest_gear *gear, ingest_recording *rec,
                                char *err, size_t errlen)
{
    double lo = isnan(from_s) ? -INFINITY : from_s, hi = isnan(to_s) ? INFINITY : to_s;
    if (lo < hi && !(isinf(lo) && isinf(hi))) {
        ingest_range_req req = {.lo = lo, .hi = hi};
        int done = 0;
        shimmy_status st =
            load_by_range(rec_path, gear_path, &req, gear, rec, &done, err, errlen);
        ingest_range_req_release(&req);
        if (st != SHIMMY_OK)
            return st;
        if (done) /* every base holds the range: the crop drops the events outside it */
            return ingest_recording_crop(rec, from_s, to_s, err, errlen);
        ingest_recording_release(rec);
        ingest_gear_release(gear);
    }
    shimmy_status st = ingest_load(rec_path, gear_path, gear, rec, err, errlen);
    if (st == SHIMMY_OK && (!isnan(from_s) || !isnan(to_s)))
        st = ingest_recording_crop(rec, from_s, to_s, err, errlen);
    return st;
}

static void span_of(const ingest_range_base *b, size_t n, ingest_span *out)
{
    size_t best = 0;
    for (size_t i = 1; i < n; i++)
        if (b[i].n > b[best].n)
            best = i;
    out->n_samples = b[best].n;
    out->rate_hz = b[best].rate_hz;
    out->t_first_s = b[best].t_first_s;
    out->t_last_s = b[best].t_last_s;
}

shimmy_status ingest_probe_span(const char *rec_path, const char *gear_path, ingest_span *out,
                                char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    ingest_gear gear;
    ingest_recording rec;
    ingest_gear_init(&gear);
    ingest_recording_init(&rec);
    ingest_range_req req = {.lo = -INFINITY, .hi = INFINITY, .probe = 1};
    int done = 0;
    shimmy_status st = load_by_range(rec_path, gear_path, &req, &gear, &rec, &done, err, errlen);
    if (st == SHIMMY_OK && done && req.n_spans == rec.n_timebases && req.n_spans > 0) {
        span_of(req.spans, req.n_spans, out);
        ingest_range_req_release(&req);
        ingest_recording_release(&rec);
        ingest_gear_release(&gear);
        return SHIMMY_OK;
    }
    ingest_range_req_release(&req);
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    if (st != SHIMMY_OK)
        return st;
    /* the whole reading */
    st = ingest_load(rec_path, gear_path, &gear, &rec, err, errlen);
    if (st == SHIMMY_OK && rec.n_timebases == 0)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_FORMAT, "%s: no samples", rec_path);
    if (st == SHIMMY_OK) {
        ingest_range_base *b = calloc(rec.n_timebases, sizeof *b);
        if (b == NULL)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
        for (size_t i = 0; b != NULL && i < rec.n_timebases; i++) {
            const ingest_timebase *tb = &rec.timebases[i];
            b[i].n = tb->n;
            b[i].rate_hz = tb->rate_hz;
            b[i].t_first_s = tb->n > 0 ? (tb->t_s ? tb->t_s[0] : tb->t0_s) : NAN;
            b[i].t_last_s = tb->n == 0 ? NAN
                            : tb->t_s ? tb->t_s[tb->n - 1]
                            : tb->rate_hz > 0 ? tb->t0_s + (double)(tb->n - 1) / tb->rate_hz
                                              : (double)(tb->n - 1);
        }
        if (b != NULL)
            span_of(b, rec.n_timebases, out);
        free(b);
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
    for (size_t c = 0; c < nc; c++) /* a channel on no base fails in its worker */
        if (rec->channels[c].timebase < rec->n_timebases)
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
