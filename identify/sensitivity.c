/* sensitivity.c - the axis sensitivity of the verdict: the analysis re-run
 * with each layout sensor's axis reversed in turn (identify.h, section
 * "plausibility"). What an investigator would otherwise do by hand: a
 * reversed axis is the commonest gear-file slip, and a verdict that flips
 * with one sensor's sign says which mounting to check.
 *
 * The re-runs are independent of each other (each has its own gear copy
 * and its own result; the reuse and the analysis' motion are only read), so
 * they run on ident_plaus_params.threads threads at once, and the first of
 * them already while the caller characterises the analysis itself
 * (ident_plaus_axis_start .. ident_plaus_axis_finish). Each re-run's result
 * is computed by the same code on the same inputs whichever thread takes
 * it, and the verdicts and sentences are written in the re-runs' order
 * afterwards: the same, bit for bit, as one after another
 * (tests/identify/test_axis_reuse.c). */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "identify/identify.h"

/* What the verdict would mean, for the sentence. */
static const char *verdict_phrase(ident_verdict v)
{
    switch (v) {
    case IDENT_VERDICT_SHIMMY:
        return "the event would be inside the circle";
    case IDENT_VERDICT_OTHER:
        return "the event would be outside the circle";
    case IDENT_VERDICT_DAMPED:
        return "the oscillation would decay";
    case IDENT_VERDICT_FORCED:
        return "the oscillation would be locked to the wheel rotation";
    case IDENT_VERDICT_NONE:
        break;
    }
    return "no oscillation would be found";
}

static void decisive(const ident_char_result *r, double *eta, double *xi)
{
    *eta = *xi = NAN;
    for (size_t i = 0; i < r->n_events; i++)
        if (r->events[i].verdict == r->verdict) {
            *eta = r->events[i].eta_m.median;
            *xi = r->events[i].xi_deg.median;
            return;
        }
}

#define MIRROR_Y SIZE_MAX /* axis_job.channel of the re-run with y negated */

/* One re-run: its gear (a shallow copy of the analysis' whose channel array
 * is its own, with one axis negated or every y position), and what the
 * verdict and the sentence need of its result. */
typedef struct axis_job {
    ingest_gear gear;
    size_t channel;          /* gear channel reversed, MIRROR_Y */
    int done;                /* 1: run (st, verdict, eta, xi set) */
    shimmy_status st;
    ident_verdict verdict;
    double eta_m, xi_deg;
    char err[SHIMMY_ERRLEN];
} axis_job;

struct ident_plaus_axis_work {
    const ingest_recording *rec;
    ident_analysis_params rp;     /* checks off, the analysis' tyre */
    ident_motion_reuse *reuse;    /* filled, only read; NULL: none */
    size_t n_jobs;
    axis_job *jobs;               /* n_jobs */
    ingest_gear_channel *channels;/* n_jobs x gear->n_channels (the copies) */
    ident_analysis *results;      /* n_threads: each thread's re-run result */
    size_t n_threads;             /* threads taking jobs, the caller's included */
    pthread_t *tid;               /* n_threads - 1 helpers */
    struct axis_arg *args;        /* n_threads: each helper's argument */
    size_t started;               /* helpers started */
    pthread_mutex_t mu;           /* next and stop */
    size_t next;                  /* next job to take */
    int stop;                     /* 1: take no more (out of memory, or
                                     the analysis itself failed) */
};

typedef struct axis_arg {
    ident_plaus_axis_work *w;
    size_t t; /* thread: 0 the caller, 1.. the helpers */
} axis_arg;

/* Takes jobs in order until none is left (or stop): thread t's loop. */
static void axis_take(ident_plaus_axis_work *w, size_t t)
{
    ident_analysis *re = &w->results[t];
    /* this thread's re-runs, one after another, write the same working
     * memory (ident_motion_scratch): each re-run's motion is released
     * before the next begins */
    ident_motion_scratch scratch;
    ident_motion_scratch_init(&scratch);
    ident_analysis_params rp = w->rp;
    rp.motion.scratch = &scratch;
    for (;;) {
        pthread_mutex_lock(&w->mu);
        size_t k = w->stop ? w->n_jobs : w->next;
        if (k < w->n_jobs)
            w->next++;
        pthread_mutex_unlock(&w->mu);
        if (k >= w->n_jobs)
            break;
        axis_job *j = &w->jobs[k];
        j->st = ident_analysis_run_reuse(w->rec, &j->gear, &rp, w->reuse, re, j->err,
                                         sizeof j->err);
        j->eta_m = j->xi_deg = NAN;
        if (j->st == SHIMMY_OK) {
            j->verdict = re->result.verdict;
            decisive(&re->result, &j->eta_m, &j->xi_deg);
        }
        /* its motion and windows are not needed any more: only n_threads
         * results are held at once */
        ident_analysis_release(re);
        j->done = 1;
        if (j->st == SHIMMY_ERR_NOMEM) {
            /* as one after another: the first failure ends the re-runs
             * (the later ones are not reported) */
            pthread_mutex_lock(&w->mu);
            w->stop = 1;
            pthread_mutex_unlock(&w->mu);
        }
    }
    ident_motion_scratch_release(&scratch);
}

static void *axis_thread(void *arg)
{
    axis_arg *a = arg;
    axis_take(a->w, a->t);
    return NULL;
}

static void work_free(ident_plaus_axis_work *w)
{
    if (w == NULL)
        return;
    for (size_t t = 0; w->results != NULL && t < w->n_threads; t++)
        ident_analysis_release(&w->results[t]);
    free(w->results);
    free(w->tid);
    free(w->args);
    free(w->jobs);
    free(w->channels);
    free(w);
}

/* Re-runs at once: p->threads (0: the online CPUs), at most one per re-run,
 * and no more than the memory bound allows beside the first (a re-run in
 * flight holds about IDENT_PLAUS_AXIS_SAMPLE_BYTES per sample of n). */
static size_t axis_threads(const ident_plaus_params *p, size_t n_jobs, size_t n)
{
    size_t nt = p->threads;
    if (nt == 0) {
        long c = sysconf(_SC_NPROCESSORS_ONLN);
        nt = c > 0 ? (size_t)c : 1;
    }
    size_t per = (n > 0 ? n : 1) * IDENT_PLAUS_AXIS_SAMPLE_BYTES;
    size_t most = 1 + IDENT_PLAUS_AXIS_PARALLEL_BYTES / per;
    if (nt > most)
        nt = most;
    return nt < n_jobs ? nt : (n_jobs > 0 ? n_jobs : 1);
}

shimmy_status ident_plaus_axis_start(const ingest_recording *rec, const ingest_gear *gear,
                                     const ident_analysis_params *p,
                                     const ident_analysis *a, ident_motion_reuse *reuse,
                                     ident_plaus_axis_work **out, char *err, size_t errlen)
{
    *out = NULL;
    ident_plaus_axis_work *w = calloc(1, sizeof *w);
    if (w == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    w->rec = rec;
    /* a re-run must not fill the reuse: its motion is released by the next */
    w->reuse = reuse != NULL && reuse->filled ? reuse : NULL;
    /* each re-run's motion is released as soon as its verdict is taken
     * (axis_take), long before the analysis' motion: it may borrow from it */
    if (w->reuse != NULL)
        w->reuse->lean = 1;
    w->rp = *p;
    w->rp.checks = 0;
    w->rp.chr.tyre = a->params.tyre; /* the same a, sigma, t_p as the analysis */
    /* the re-runs: each used sensor's axis reversed (at most
     * IDENT_PLAUS_MAX), then every y position negated when there is one */
    int integrated = a->motion.settings.integrated;
    size_t nc = gear->n_channels, n_axis = 0, any_y = 0;
    for (size_t i = 0; i < nc; i++) {
        const ingest_gear_channel *gc = &gear->channels[i];
        int used = integrated ? gc->role == INGEST_ROLE_ACCELERATION
                              : gc->role == INGEST_ROLE_DISPLACEMENT ||
                                    gc->role == INGEST_ROLE_ANGLE;
        if (used && gc->has_axis && n_axis < IDENT_PLAUS_MAX)
            n_axis++;
        any_y |= gc->has_position && gc->position_m[1] != 0.0;
    }
    w->n_jobs = n_axis + (any_y ? 1 : 0);
    w->n_threads = axis_threads(&p->plaus, w->n_jobs, a->motion.n);
    w->jobs = calloc(w->n_jobs ? w->n_jobs : 1, sizeof *w->jobs);
    w->channels = malloc((w->n_jobs && nc ? w->n_jobs * nc : 1) * sizeof *w->channels);
    w->results = malloc(w->n_threads * sizeof *w->results);
    w->tid = calloc(w->n_threads, sizeof *w->tid);
    w->args = calloc(w->n_threads, sizeof *w->args);
    if (w->jobs == NULL || w->channels == NULL || w->results == NULL || w->tid == NULL ||
        w->args == NULL) {
        free(w->results);
        w->results = NULL;
        work_free(w);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    for (size_t t = 0; t < w->n_threads; t++)
        ident_analysis_init(&w->results[t]);
    size_t k = 0;
    for (size_t i = 0; i < nc && k < n_axis; i++) {
        const ingest_gear_channel *gc = &gear->channels[i];
        int used = integrated ? gc->role == INGEST_ROLE_ACCELERATION
                              : gc->role == INGEST_ROLE_DISPLACEMENT ||
                                    gc->role == INGEST_ROLE_ANGLE;
        if (!used || !gc->has_axis)
            continue;
        axis_job *j = &w->jobs[k];
        j->gear = *gear;
        j->gear.channels = w->channels + k * nc;
        memcpy(j->gear.channels, gear->channels, nc * sizeof *gear->channels);
        for (int c = 0; c < 3; c++)
            j->gear.channels[i].axis[c] = -gc->axis[c];
        j->channel = i;
        k++;
    }
    if (any_y) {
        axis_job *j = &w->jobs[k];
        j->gear = *gear;
        j->gear.channels = w->channels + k * nc;
        memcpy(j->gear.channels, gear->channels, nc * sizeof *gear->channels);
        for (size_t i = 0; i < nc; i++) {
            ingest_gear_channel *gc = &j->gear.channels[i];
            if (gc->has_position && gc->position_m[1] != 0.0)
                gc->position_m[1] = -gc->position_m[1];
        }
        j->channel = MIRROR_Y;
    }
    /* Threads share the cores with each other: a re-run's own filter and
     * fit threads would only oversubscribe them (the results do not depend
     * on those counts). */
    if (w->n_threads > 1) {
        w->rp.motion.threads = 1;
        w->rp.chr.threads = 1;
    }
    pthread_mutex_init(&w->mu, NULL);
    /* the helpers start now; the caller takes jobs in ident_plaus_axis_finish
     * (a helper that cannot be started leaves its share to the others) */
    for (size_t t = 1; t < w->n_threads; t++) {
        w->args[t].w = w;
        w->args[t].t = t;
        if (pthread_create(&w->tid[t - 1], NULL, axis_thread, &w->args[t]) != 0)
            break;
        w->started = t;
    }
    *out = w;
    return SHIMMY_OK;
}

void ident_plaus_changed_item(ident_plaus *out, const ident_plaus_axis *ax,
                              const char *channel, ident_verdict was)
{
    if (out->n >= IDENT_PLAUS_MAX)
        return;
    ident_plaus_item *it = &out->items[out->n++];
    it->level = IDENT_PLAUS_NOTE;
    char nums[96] = "";
    if (isfinite(ax->eta_m))
        snprintf(nums, sizeof nums, ": eta %.3f m, xi %.0f deg", ax->eta_m, ax->xi_deg);
    if (channel != NULL) {
        snprintf(it->check, sizeof it->check, "axis");
        snprintf(it->channel, sizeof it->channel, "%s", channel);
        snprintf(it->text, sizeof it->text,
                 "with %s reversed %s (verdict %s instead of %s%s): check its mounting",
                 channel, verdict_phrase(ax->verdict), ident_verdict_name(ax->verdict),
                 ident_verdict_name(was), nums);
    } else {
        snprintf(it->check, sizeof it->check, "frame");
        it->channel[0] = '\0';
        snprintf(it->text, sizeof it->text,
                 "with every sensor's y position negated (the inboard and outboard sides "
                 "swapped, as a gear file in aircraft body axes, y to the right, has "
                 "them) %s (verdict %s instead of %s%s): check that the gear file uses "
                 "the gear frame, y to the left",
                 verdict_phrase(ax->verdict), ident_verdict_name(ax->verdict),
                 ident_verdict_name(was), nums);
    }
}

shimmy_status ident_plaus_axis_finish(ident_plaus_axis_work *w, ident_analysis *a,
                                      char *err, size_t errlen)
{
    if (w == NULL)
        return SHIMMY_OK;
    if (a == NULL) { /* the analysis failed: the re-runs are not wanted */
        pthread_mutex_lock(&w->mu);
        w->stop = 1;
        pthread_mutex_unlock(&w->mu);
    } else
        axis_take(w, 0); /* the caller's share */
    for (size_t t = 1; t <= w->started; t++)
        pthread_join(w->tid[t - 1], NULL);
    pthread_mutex_destroy(&w->mu);
    if (a == NULL) {
        work_free(w);
        return SHIMMY_OK;
    }
    ident_plaus *out = &a->plaus;
    ident_plaus_axis *mx = &out->mirror_y;
    out->n_axis = 0;
    memset(mx, 0, sizeof *mx);
    mx->eta_m = mx->xi_deg = NAN;
    /* the first failure for want of memory, in the re-runs' order (every
     * re-run before it was run: they are taken in order) */
    for (size_t k = 0; k < w->n_jobs; k++) {
        if (w->jobs[k].done && w->jobs[k].st != SHIMMY_ERR_NOMEM)
            continue;
        shimmy_status st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s",
                                       w->jobs[k].done ? w->jobs[k].err : "out of memory");
        work_free(w);
        return st;
    }
    ident_verdict was = a->result.verdict;
    size_t changed = 0;
    for (size_t k = 0; k < w->n_jobs; k++) {
        const axis_job *j = &w->jobs[k];
        int mirror = j->channel == MIRROR_Y;
        ident_plaus_axis *ax = mirror ? mx : &out->axis[out->n_axis++];
        memset(ax, 0, sizeof *ax);
        if (!mirror)
            snprintf(ax->channel, sizeof ax->channel, "%s", j->gear.channels[j->channel].name);
        ax->ok = j->st == SHIMMY_OK;
        ax->eta_m = j->eta_m;
        ax->xi_deg = j->xi_deg;
        if (ax->ok) {
            ax->verdict = j->verdict;
            ax->changed = ax->verdict != was;
        }
        if (ax->changed) {
            ident_plaus_changed_item(out, ax, mirror ? NULL : ax->channel, was);
            changed += !mirror;
        }
    }
    if (changed == 0 && out->n_axis > 0 && out->n < IDENT_PLAUS_MAX) {
        ident_plaus_item *it = &out->items[out->n++];
        it->level = IDENT_PLAUS_NOTE;
        snprintf(it->check, sizeof it->check, "axis");
        it->channel[0] = '\0';
        snprintf(it->text, sizeof it->text,
                 "the verdict (%s) does not depend on the sign of any single sensor's axis "
                 "(%zu re-runs, each with one axis reversed)",
                 ident_verdict_name(was), out->n_axis);
    }
    work_free(w);
    return SHIMMY_OK;
}

shimmy_status ident_plaus_axis_run(const ingest_recording *rec, const ingest_gear *gear,
                                   const ident_analysis_params *p, ident_analysis *a,
                                   ident_motion_reuse *reuse, char *err, size_t errlen)
{
    ident_plaus_axis_work *w = NULL;
    shimmy_status st = ident_plaus_axis_start(rec, gear, p, a, reuse, &w, err, errlen);
    if (st == SHIMMY_OK)
        st = ident_plaus_axis_finish(w, a, err, errlen);
    return st;
}
