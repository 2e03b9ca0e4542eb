/* range.c - reading a recording by range (range_internal.h): the steps of
 * ingest_read after a range reader, the indices of a range on a uniform
 * base. */
#include "ingest/range_internal.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

void ingest_range_req_release(ingest_range_req *q)
{
    for (size_t i = 0; i < q->n_notes; i++)
        free(q->notes[i]);
    free(q->notes);
    free(q->spans);
    q->notes = NULL;
    q->n_notes = 0;
    q->spans = NULL;
    q->n_spans = 0;
}

/* ------------------------------------------------------ identities -- */

#define FILE_AGE_S 2

void ingest_range_file_identify(const char *path, ingest_range_file *id)
{
    memset(id, 0, sizeof *id);
    struct stat sb;
    time_t now = time(NULL);
    if (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode) ||
        !(sb.st_ctim.tv_sec + FILE_AGE_S <= now))
        return;
    *id = (ingest_range_file){.valid = 1, .dev = sb.st_dev, .ino = sb.st_ino,
                              .size = sb.st_size, .mtime = sb.st_mtim, .ctime = sb.st_ctim};
}

static int same_file(const ingest_range_file *a, const ingest_range_file *b)
{
    return a->valid && b->valid && a->dev == b->dev && a->ino == b->ino &&
           a->size == b->size && a->mtime.tv_sec == b->mtime.tv_sec &&
           a->mtime.tv_nsec == b->mtime.tv_nsec && a->ctime.tv_sec == b->ctime.tv_sec &&
           a->ctime.tv_nsec == b->ctime.tv_nsec;
}

/* ---------------------------------------------------- the base cache -- */

#define CACHED_BASES 8

typedef struct cache_entry {
    ingest_range_file file;
    char *var;
    size_t n;
    ingest_range_cached c;
} cache_entry;

static cache_entry cache[CACHED_BASES];
static size_t cache_next, cache_hits;
static pthread_mutex_t cache_lock = PTHREAD_MUTEX_INITIALIZER;

void ingest_range_cached_release(ingest_range_cached *c)
{
    free(c->tb.source);
    for (size_t i = 0; i < c->n_notes; i++)
        free(c->notes[i]);
    free(c->notes);
    memset(c, 0, sizeof *c);
}

/* A copy of c into out; -1 (out released) when out of memory. */
static int copy_cached(ingest_range_cached *out, const ingest_timebase *tb, int uniform,
                       const ingest_range_base *whole, char *const *notes, size_t n_notes)
{
    memset(out, 0, sizeof *out);
    out->tb = *tb;
    out->tb.t_s = NULL;
    out->tb.source = shimmy_strdup(tb->source ? tb->source : "time");
    out->uniform = uniform;
    out->whole = *whole;
    out->notes = calloc(n_notes ? n_notes : 1, sizeof *out->notes);
    int bad = out->tb.source == NULL || out->notes == NULL;
    for (size_t i = 0; !bad && i < n_notes; i++) {
        out->notes[i] = shimmy_strdup(notes[i]);
        bad = out->notes[i] == NULL;
        out->n_notes += !bad;
    }
    if (bad)
        ingest_range_cached_release(out);
    return bad ? -1 : 0;
}

int ingest_range_cache_find(const ingest_range_file *id, const char *var, size_t n,
                            ingest_range_cached *out)
{
    memset(out, 0, sizeof *out);
    if (!id->valid || var == NULL)
        return 0;
    int hit = 0;
    pthread_mutex_lock(&cache_lock);
    for (size_t i = 0; i < CACHED_BASES && !hit; i++) {
        cache_entry *e = &cache[i];
        if (e->var != NULL && e->n == n && strcmp(e->var, var) == 0 && same_file(&e->file, id))
            hit = copy_cached(out, &e->c.tb, e->c.uniform, &e->c.whole, e->c.notes,
                              e->c.n_notes) == 0;
    }
    cache_hits += (size_t)hit;
    pthread_mutex_unlock(&cache_lock);
    return hit;
}

void ingest_range_cache_put(const ingest_range_file *id, const char *var, size_t n,
                            const ingest_timebase *tb, int uniform,
                            const ingest_range_base *whole, char *const *notes,
                            size_t n_notes)
{
    if (!id->valid || var == NULL)
        return;
    cache_entry e = {.file = *id, .n = n, .var = shimmy_strdup(var)};
    if (e.var == NULL || copy_cached(&e.c, tb, uniform, whole, notes, n_notes) != 0) {
        free(e.var);
        return;
    }
    pthread_mutex_lock(&cache_lock);
    cache_entry *slot = &cache[cache_next];
    cache_next = (cache_next + 1) % CACHED_BASES;
    free(slot->var);
    ingest_range_cached_release(&slot->c);
    *slot = e;
    pthread_mutex_unlock(&cache_lock);
}

size_t ingest_range_cache_hits(void)
{
    pthread_mutex_lock(&cache_lock);
    size_t n = cache_hits;
    pthread_mutex_unlock(&cache_lock);
    return n;
}

/* --------------------------------------------------------- indices -- */

static double grid_time(double t0, double rate, size_t i)
{
    return t0 + (double)i / rate; /* ingest_recording_crop's tb_time */
}

/* t_i is non-decreasing in i (a division by a positive rate and an addition
 * are monotonic in IEEE arithmetic), so the first index crop keeps and the
 * last are found by bisection on crop's own comparisons. */
void ingest_range_indices(size_t n, double rate_hz, double t0_s, double lo, double hi,
                          size_t *i0, size_t *i1)
{
    size_t a = 0, b = n; /* first i with !(t_i < lo) */
    while (a < b) {
        size_t m = a + (b - a) / 2;
        if (grid_time(t0_s, rate_hz, m) < lo)
            a = m + 1;
        else
            b = m;
    }
    size_t first = a;
    a = first;
    b = n; /* first i >= first with t_i > hi */
    while (a < b) {
        size_t m = a + (b - a) / 2;
        if (grid_time(t0_s, rate_hz, m) > hi)
            b = m;
        else
            a = m + 1;
    }
    *i0 = first;
    *i1 = a;
}

static int is_mat_name(const char *path)
{
    size_t n = strlen(path);
    return n > 4 && strcasecmp(path + n - 4, ".mat") == 0;
}

static int mat_signature(const char *path)
{
    static const char mat5[] = "MATLAB 5.0 MAT-file", mat73[] = "MATLAB 7.3 MAT-file";
    char head[32];
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return 0;
    size_t n = fread(head, 1, sizeof head, fp);
    fclose(fp);
    return (n >= sizeof mat5 - 1 && memcmp(head, mat5, sizeof mat5 - 1) == 0) ||
           (n >= sizeof mat73 - 1 && memcmp(head, mat73, sizeof mat73 - 1) == 0);
}

shimmy_status ingest_read_range(const char *path, const ingest_read_options *opt,
                                ingest_range_req *req, ingest_recording *rec, char *err,
                                size_t errlen)
{
    req->fallback = 0;
    ingest_recording_release(rec);
    /* MAT-files (chosen as ingest_read chooses); standard input and text
     * are read whole */
    if (strcmp(path, "-") == 0 || !(mat_signature(path) || is_mat_name(path))) {
        req->fallback = 1;
        return SHIMMY_OK;
    }
    ingest_range_file_identify(path, &req->file);
    shimmy_status st = ingest_read_mat_range(path, opt, req, rec, err, errlen);
    if (st != SHIMMY_OK || req->fallback)
        return st;
    /* ingest_read's steps after the reader: the bases were regularised by
     * the reader (their notes follow the reader's here, as there) */
    for (size_t i = 0; i < req->n_notes; i++)
        ingest_recording_note(rec, "%s", req->notes[i]);
    char scratch[SHIMMY_ERRLEN];
    st = ingest_recording_regularise(rec, scratch, sizeof scratch); /* no explicit times left */
    if (st == SHIMMY_OK)
        st = ingest_check_time_unit(rec, scratch, sizeof scratch);
    if (st == SHIMMY_ERR_NOMEM || (st == SHIMMY_OK && rec->notes_lost)) {
        ingest_recording_release(rec);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", path);
    }
    if (st != SHIMMY_OK) {
        ingest_recording_release(rec);
        ingest_range_req_release(req);
        req->fallback = 1;
    }
    return SHIMMY_OK;
}
