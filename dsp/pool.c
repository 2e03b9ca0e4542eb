/*
 * pool.c - worker threads for the multi-channel routines. Threads are
 * started by _create so that running work cannot fail: a run hands the
 * threads a function through a generation counter under a mutex and waits
 * for all of them to report back.
 */
#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>

#include "dsp/dsp_internal.h"

typedef struct pool_worker {
    struct dsp_pool *pool;
    size_t index;
} pool_worker;

struct dsp_pool {
    size_t n;                /* workers including the caller */
    size_t started;          /* threads actually started (n - 1 on success) */
    pthread_t *tid;
    pool_worker *args;
    pthread_mutex_t mu;
    pthread_cond_t go, done;
    unsigned long gen;
    size_t pending;
    int quit;
    dsp_pool_fn fn;
    void *ctx;
};

/* FFTW's planner is not thread-safe (FFTW manual, section 5.2), so every
 * plan creation and destruction in dsp/ goes through this one lock. */
static pthread_mutex_t fftw_mu = PTHREAD_MUTEX_INITIALIZER;
void dsp_fftw_lock(void) { pthread_mutex_lock(&fftw_mu); }
void dsp_fftw_unlock(void) { pthread_mutex_unlock(&fftw_mu); }

size_t dsp_ncpu(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n >= 1 ? (size_t)n : 1;
}

static void *pool_main(void *arg)
{
    pool_worker *w = arg;
    struct dsp_pool *p = w->pool;
    unsigned long seen = 0;
    pthread_mutex_lock(&p->mu);
    for (;;) {
        while (!p->quit && p->gen == seen)
            pthread_cond_wait(&p->go, &p->mu);
        if (p->quit)
            break;
        seen = p->gen;
        dsp_pool_fn fn = p->fn;
        void *ctx = p->ctx;
        pthread_mutex_unlock(&p->mu);
        fn(ctx, w->index, p->n);
        pthread_mutex_lock(&p->mu);
        if (--p->pending == 0)
            pthread_cond_signal(&p->done);
    }
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

static void pool_stop(struct dsp_pool *p)
{
    pthread_mutex_lock(&p->mu);
    p->quit = 1;
    pthread_cond_broadcast(&p->go);
    pthread_mutex_unlock(&p->mu);
    for (size_t i = 0; i < p->started; i++)
        pthread_join(p->tid[i], NULL);
}

shimmy_status dsp_pool_create(size_t nworkers, dsp_pool **out, char *err, size_t errlen)
{
    *out = NULL;
    if (nworkers == 0)
        nworkers = 1;
    struct dsp_pool *p = calloc(1, sizeof *p);
    if (p == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "thread pool: out of memory");
    p->n = nworkers;
    if (nworkers > 1) {
        p->tid = calloc(nworkers - 1, sizeof *p->tid);
        p->args = calloc(nworkers - 1, sizeof *p->args);
        if (p->tid == NULL || p->args == NULL) {
            free(p->tid);
            free(p->args);
            free(p);
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "thread pool: out of memory");
        }
    }
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->go, NULL);
    pthread_cond_init(&p->done, NULL);
    for (size_t i = 0; i + 1 < nworkers; i++) {
        p->args[i].pool = p;
        p->args[i].index = i + 1;
        if (pthread_create(&p->tid[i], NULL, pool_main, &p->args[i]) != 0) {
            dsp_pool_destroy(p);
            return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM,
                               "thread pool: cannot start worker thread %zu of %zu", i + 2,
                               nworkers);
        }
        p->started++;
    }
    *out = p;
    return SHIMMY_OK;
}

void dsp_pool_run(dsp_pool *p, dsp_pool_fn fn, void *ctx)
{
    if (p->n == 1) {
        fn(ctx, 0, 1);
        return;
    }
    pthread_mutex_lock(&p->mu);
    p->fn = fn;
    p->ctx = ctx;
    p->pending = p->n - 1;
    p->gen++;
    pthread_cond_broadcast(&p->go);
    pthread_mutex_unlock(&p->mu);
    fn(ctx, 0, p->n);
    pthread_mutex_lock(&p->mu);
    while (p->pending > 0)
        pthread_cond_wait(&p->done, &p->mu);
    pthread_mutex_unlock(&p->mu);
}

size_t dsp_pool_size(const dsp_pool *p) { return p->n; }

void dsp_pool_destroy(dsp_pool *p)
{
    if (p == NULL)
        return;
    pool_stop(p);
    pthread_cond_destroy(&p->go);
    pthread_cond_destroy(&p->done);
    pthread_mutex_destroy(&p->mu);
    free(p->tid);
    free(p->args);
    free(p);
}
