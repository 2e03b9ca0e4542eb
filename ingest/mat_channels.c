/*
 * mat_channels.c - the channels of one scope of a MAT-file and their time
 * bases (rules 1-5 and 7-8 of mat_reader.c): vectors, matrices with names,
 * trials, channel structs; time vectors, rates and indices.
 */
#include "common/numeric.h"
#include "ingest/mat_layout.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

const char *const ingest_mat_time_keys[] = {
    "time", "t", "times", "timestamp", "timestamps", "time_s", "t_s", "tvec", "timevec",
    "time_vector", NULL};
const char *const ingest_mat_rate_keys[] = {
    "fs", "rate", "fsample", "srate", "sample_rate", "sampling_rate", "samplerate",
    "samplingrate", "sampling_frequency", "sr", "rate_hz", "fs_hz", NULL};
const char *const ingest_mat_start_keys[] = {
    "t0", "start", "start_time", "starttime", "tstart", "t_start", "time_start", "start_s",
    NULL};
const char *const ingest_mat_name_keys[] = {
    "names", "labels", "label", "channels", "channel_names", "channelnames", "chan_names",
    "channel_labels", "chanlabels", "signal_names", "colnames", "columns", "varnames",
    "variable_names", NULL};
const char *const ingest_mat_unit_keys[] = {"units", "unit", "chanunit", "channel_units",
                                            NULL};
const char *const ingest_mat_data_keys[] = {"data", "values", "value", "samples", "signal",
                                            "y", NULL};
const char *const ingest_mat_chname_keys[] = {"name", "label", "channel", "channel_name",
                                              "signal_name", NULL};

int ingest_mat_key_is(const char *name, const char *const *keys)
{
    for (size_t i = 0; keys[i] != NULL; i++)
        if (strcasecmp(name, keys[i]) == 0)
            return 1;
    return 0;
}

int ingest_mat_is_time_key(const char *name)
{
    return ingest_mat_key_is(name, ingest_mat_time_keys);
}

shimmy_status ingest_mat_nomem(ingest_mat_reader *r)
{
    return shimmy_errf(r->err, r->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", r->path);
}

static int is_used_name(const ingest_mat_reader *r, const char *name)
{
    for (size_t i = 0; r->opt != NULL && i < r->opt->n_used_names; i++)
        if (r->opt->used_names[i] != NULL && strcmp(r->opt->used_names[i], name) == 0)
            return 1;
    return 0;
}

/* A variable that is not read: a note, or an error when the gear file
 * names it as a channel. */
shimmy_status ingest_mat_skip(ingest_mat_reader *r, const char *path, const char *chname,
                          const char *why)
{
    if (chname != NULL && is_used_name(r, chname))
        return shimmy_errf(r->err, r->errlen, SHIMMY_ERR_UNSUPPORTED,
                           "%s: variable '%s' (%s) cannot be read as channel '%s' that the "
                           "gear file uses", r->path, path, why, chname);
    ingest_recording_note(r->rec, "variable '%s' (%s): skipped", path, why);
    return SHIMMY_OK;
}

/* -------------------------------------------------------- time bases -- */

/* 1 / median sample interval, 0 when not positive (or n < 2). */
static double rate_from_times(const double *t, size_t n)
{
    if (n < 2)
        return 0.0;
    int oom;
    double med = ingest_median_interval(t, n, &oom);
    if (oom) {
        ingest_mat_oom = 1; /* the reader fails with SHIMMY_ERR_NOMEM */
        return 0.0;
    }
    return med > 0.0 && isfinite(med) ? 1.0 / med : 0.0;
}

/* The time base already made for request q with n samples, or NULL. */
static const ingest_mat_base_key *find_base(const ingest_mat_reader *r,
                                            const ingest_mat_base_req *q, size_t n)
{
    double rate = q->time ? 0.0 : q->rate, start = q->time ? 0.0 : q->start;
    for (size_t i = 0; i < r->n_bases; i++) {
        const ingest_mat_base_key *b = &r->bases[i];
        if (b->time == q->time && b->rate == rate && b->start == start && b->n == n)
            return b;
    }
    return NULL;
}

static shimmy_status get_base_range(ingest_mat_reader *r, const ingest_mat_base_req *q,
                                    size_t n, const ingest_mat_base_key **key);

static shimmy_status get_base(ingest_mat_reader *r, const ingest_mat_base_req *q, size_t n,
                              size_t *index)
{
    if (r->req != NULL) {
        const ingest_mat_base_key *key;
        shimmy_status st = get_base_range(r, q, n, &key);
        if (st == SHIMMY_OK)
            *index = key->index;
        return st;
    }
    double rate = q->time ? 0.0 : q->rate, start = q->time ? 0.0 : q->start;
    const ingest_mat_base_key *known = find_base(r, q, n);
    if (known != NULL) {
        *index = known->index;
        return SHIMMY_OK;
    }
    ingest_mat_base_key *nb = realloc(r->bases, (r->n_bases + 1) * sizeof *nb);
    if (nb == NULL)
        return ingest_mat_nomem(r);
    r->bases = nb;
    shimmy_status st;
    if (q->time != NULL) {
        double *t = NULL;
        size_t nt = 0;
        st = ingest_mat_take_doubles(q->time, &t, &nt, r->path, r->err, r->errlen);
        if (st != SHIMMY_OK)
            return st;
        for (size_t i = 0; i < nt; i++)
            if (!isfinite(t[i])) {
                double bad = t[i]; /* read before t is freed */
                free(t);
                return shimmy_errf(r->err, r->errlen, SHIMMY_ERR_FORMAT,
                                   "%s: time vector '%s': sample %zu is %g, not a time",
                                   r->path, q->time_name, i + 1, bad);
            }
        st = ingest_recording_add_timebase(r->rec, nt, rate_from_times(t, nt),
                                           nt ? t[0] : 0.0, t, q->time_name, index, r->err,
                                           r->errlen);
    } else if (rate > 0.0) {
        st = ingest_recording_add_timebase(r->rec, n, rate, start, NULL, q->rate_source,
                                           index, r->err, r->errlen);
    } else {
        st = ingest_recording_add_timebase(r->rec, n, 0.0, 0.0, NULL, "index", index,
                                           r->err, r->errlen);
    }
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(r->err, r->errlen, "%s", r->path);
        return st;
    }
    r->bases[r->n_bases++] = (ingest_mat_base_key){
        .time = q->time, .rate = rate, .start = start, .n = n, .index = *index};
    return SHIMMY_OK;
}

/* A range reading cannot go on: the caller reads the file whole. */
static shimmy_status fall_back(ingest_mat_reader *r, const char *why)
{
    r->req->fallback = 1;
    return shimmy_errf(r->err, r->errlen, SHIMMY_ERR_UNSUPPORTED, "%s: read whole: %s",
                       r->path, why);
}

/* Moves the notes of tmp to the range request (for after the reader's). */
static shimmy_status stash_notes(ingest_mat_reader *r, ingest_recording *tmp)
{
    ingest_range_req *q = r->req;
    if (tmp->n_notes == 0)
        return SHIMMY_OK;
    char **nn = realloc(q->notes, (q->n_notes + tmp->n_notes) * sizeof *nn);
    if (nn == NULL)
        return ingest_mat_nomem(r);
    q->notes = nn;
    for (size_t i = 0; i < tmp->n_notes; i++)
        q->notes[q->n_notes++] = tmp->notes[i];
    tmp->n_notes = 0;
    return SHIMMY_OK;
}

/*
 * The base of a range reading (range_internal.h): built as the whole
 * reading builds it, an explicit time vector regularised here (on a
 * recording of its own, whose notes wait in r->req), then restricted to the
 * rows of the range (or, probing, to the first 2 rows). A base the whole
 * reading would change after the reader (gaps filled, jitter kept) or whose
 * range would fail falls back.
 */
static shimmy_status get_base_range(ingest_mat_reader *r, const ingest_mat_base_req *q,
                                    size_t n, const ingest_mat_base_key **key)
{
    double rate = q->time ? 0.0 : q->rate, start = q->time ? 0.0 : q->start;
    if ((*key = find_base(r, q, n)) != NULL)
        return SHIMMY_OK;
    ingest_mat_base_key *nb = realloc(r->bases, (r->n_bases + 1) * sizeof *nb);
    if (nb == NULL)
        return ingest_mat_nomem(r);
    r->bases = nb;
    ingest_range_req *req = r->req;
    ingest_range_base *sp = realloc(req->spans, (req->n_spans + 1) * sizeof *sp);
    if (sp == NULL)
        return ingest_mat_nomem(r);
    req->spans = sp;
    /* the base as the whole reading leaves it: kept from an earlier range
     * reading of the file, or regularised here */
    ingest_recording tmp;
    ingest_recording_init(&tmp);
    shimmy_status st;
    int lazy_time = q->time != NULL && ingest_mat_is_lazy(q->time), cached = 0, uniform = 0;
    ingest_range_cached kept;
    ingest_range_base whole = {0};
    if (lazy_time && ingest_range_cache_find(&req->file, q->time_name, n, &kept)) {
        cached = 1;
        uniform = kept.uniform;
        whole = kept.whole;
        st = ingest_recording_add_timebase(&tmp, kept.tb.n, kept.tb.rate_hz, kept.tb.t0_s,
                                           NULL, kept.tb.source, NULL, r->err, r->errlen);
        if (st == SHIMMY_OK) {
            ingest_timebase *tb0 = &tmp.timebases[0];
            char *src = tb0->source;
            *tb0 = kept.tb;
            tb0->source = src;
            tb0->t_s = NULL;
        }
        for (size_t i = 0; st == SHIMMY_OK && i < kept.n_notes; i++)
            ingest_recording_note(&tmp, "%s", kept.notes[i]);
        ingest_range_cached_release(&kept);
    } else if (q->time != NULL) {
        double *t = NULL;
        size_t nt = 0;
        if (lazy_time) {
            nt = ingest_mat_numel(q->time);
            t = shimmy_alloc_large(nt * sizeof *t);
            st = t == NULL ? ingest_mat_nomem(r)
                           : ingest_mat_read_rows(r->file, q->time, 0, 1, nt, t, r->path,
                                                  r->err, r->errlen);
            if (st != SHIMMY_OK)
                free(t);
        } else {
            st = ingest_mat_take_doubles(q->time, &t, &nt, r->path, r->err, r->errlen);
        }
        if (st == SHIMMY_ERR_NOMEM)
            return st;
        if (st != SHIMMY_OK)
            return fall_back(r, "the time vector cannot be read");
        for (size_t i = 0; i < nt; i++)
            if (!isfinite(t[i])) {
                free(t);
                return fall_back(r, "a time is not finite"); /* the whole reading names the sample */
            }
        st = ingest_recording_add_timebase(&tmp, nt, rate_from_times(t, nt), nt ? t[0] : 0.0,
                                           t, q->time_name, NULL, r->err, r->errlen);
        if (st == SHIMMY_OK)
            st = ingest_timebase_regularise(&tmp, 0, r->err, r->errlen);
    } else {
        st = ingest_recording_add_timebase(&tmp, n, rate > 0.0 ? rate : 0.0,
                                           rate > 0.0 ? start : 0.0, NULL,
                                           rate > 0.0 ? q->rate_source : "index", NULL,
                                           r->err, r->errlen);
    }
    if (st == SHIMMY_ERR_NOMEM || (st == SHIMMY_OK && tmp.notes_lost)) {
        ingest_recording_release(&tmp);
        return ingest_mat_nomem(r); /* not the whole reading: it needs more */
    }
    if (st != SHIMMY_OK) {
        ingest_recording_release(&tmp);
        return fall_back(r, "regularising fails");
    }
    ingest_timebase *tb = &tmp.timebases[0];
    if (!cached) {
        whole = (ingest_range_base){.n = tb->n, .rate_hz = tb->rate_hz, .t_first_s = NAN,
                                    .t_last_s = NAN};
        if (tb->n > 0) {
            whole.t_first_s = tb->t_s ? tb->t_s[0] : tb->t0_s;
            whole.t_last_s = tb->t_s ? tb->t_s[tb->n - 1]
                             : tb->rate_hz > 0 ? tb->t0_s + (double)(tb->n - 1) / tb->rate_hz
                                               : (double)(tb->n - 1);
        }
        /* rows of the file are samples of the base: no rows inserted, no
         * explicit times kept, a time to crop by */
        uniform = tb->t_s == NULL && tb->n == n && tb->rate_hz > 0.0;
        if (lazy_time)
            ingest_range_cache_put(&req->file, q->time_name, n, tb, uniform, &whole,
                                   tmp.notes, tmp.n_notes);
    }
    size_t w0 = 0, w1 = n < 2 ? n : 2;
    if (!req->probe) {
        if (!uniform) {
            ingest_recording_release(&tmp);
            return fall_back(r, "explicit times kept, gaps filled or no time");
        }
        ingest_range_indices(n, tb->rate_hz, tb->t0_s, req->lo, req->hi, &w0, &w1);
        if (w1 - w0 < 2) { /* the crop's error, with the whole span */
            ingest_recording_release(&tmp);
            return fall_back(r, "the range leaves fewer than 2 samples");
        }
    }
    size_t index;
    char *src = tb->source;
    tb->source = NULL;
    st = ingest_recording_add_timebase(r->rec, w1 - w0, tb->rate_hz,
                                       tb->rate_hz > 0.0
                                           ? tb->t0_s + (double)w0 / tb->rate_hz
                                           : tb->t0_s,
                                       NULL, src, &index, r->err, r->errlen);
    free(src);
    if (st == SHIMMY_OK) {
        /* the judging fields of the regularised base (those of a rate are
         * the zeros add_timebase gives both) */
        ingest_timebase *out = &r->rec->timebases[index];
        ingest_timebase keep = *out;
        *out = *tb;
        out->n = keep.n;
        out->t0_s = keep.t0_s;
        out->t_s = NULL;
        out->source = keep.source;
        free(tb->t_s); /* probing: jittered times (the span has them) */
        tb->t_s = NULL;
        st = stash_notes(r, &tmp);
    }
    ingest_recording_release(&tmp);
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(r->err, r->errlen, "%s", r->path);
        return st;
    }
    req->spans[req->n_spans++] = whole;
    r->bases[r->n_bases] = (ingest_mat_base_key){
        .time = q->time, .rate = rate, .start = start, .n = n, .index = index,
        .w0 = w0, .wn = w1 - w0};
    *key = &r->bases[r->n_bases++];
    return SHIMMY_OK;
}

/* Rule 2: the time base of n samples in ingest_mat_scope s. */
static ingest_mat_base_req resolve_base(const ingest_mat_scope *s, size_t n)
{
    ingest_mat_base_req q = {0};
    if (s->time != NULL) {
        if (ingest_mat_numel(s->time) == n) {
            q.time = s->time;
            q.time_name = s->time_name;
            q.found = 1;
        }
        return q; /* a time vector of another length: no base */
    }
    if (s->time_cell != NULL)
        return q;
    if (s->has_rate) {
        q.rate = s->rate;
        q.start = s->start;
        q.rate_source = s->rate_source;
        q.found = 1;
        return q;
    }
    for (const ingest_mat_scope *p = s->parent; p != NULL; p = p->parent) {
        if (p->time != NULL && ingest_mat_numel(p->time) == n) {
            q.time = p->time;
            q.time_name = p->time_name;
            q.found = 1;
            return q;
        }
        if (p->parent == NULL && p->has_rate) {
            q.rate = p->rate;
            q.start = p->start;
            q.rate_source = p->rate_source;
            q.found = 1;
            return q;
        }
    }
    if (s->depth == 0) { /* indices */
        q.found = 1;
        q.rate_source = "index";
    }
    return q;
}

/* ---------------------------------------------------------- channels -- */

/* Channel-name index (O(1) per name: a file of millions of variables must
 * not take a linear search per channel). */
static size_t name_hash(const char *s)
{
    size_t h = (size_t)UINT64_C(14695981039346656037);
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * (size_t)UINT64_C(1099511628211);
    return h;
}

/* The slot holding `name`, or the free slot where it goes. */
static size_t *name_slot(const ingest_mat_reader *r, const char *name)
{
    size_t mask = r->name_cap - 1, i = name_hash(name) & mask;
    while (r->name_slots[i] != 0 &&
           strcmp(r->rec->channels[r->name_slots[i] - 1].name, name) != 0)
        i = (i + 1) & mask;
    return &r->name_slots[i];
}

static int name_taken(const ingest_mat_reader *r, const char *name)
{
    return r->name_cap != 0 && *name_slot(r, name) != 0;
}

/* Indexes channel rec->channels[index] (just added); -1 out of memory. */
static int name_insert(ingest_mat_reader *r, size_t index)
{
    if (2 * (index + 1) >= r->name_cap) {
        size_t ncap = r->name_cap ? 2 * r->name_cap : 64;
        size_t *ns = calloc(ncap, sizeof *ns), *old = r->name_slots;
        if (ns == NULL)
            return -1;
        r->name_slots = ns;
        r->name_cap = ncap;
        for (size_t k = 0; k < index; k++)
            *name_slot(r, r->rec->channels[k].name) = k + 1;
        free(old);
    }
    *name_slot(r, r->rec->channels[index].name) = index + 1;
    return 0;
}

/* Adds channel name (samples owned, also on failure) on base `base`. */
static shimmy_status add_on_base(ingest_mat_reader *r, const char *name, const char *unit,
                                 double *samples, const ingest_mat_base_req *q, size_t base)
{
    if (q->time == NULL && !(q->rate > 0.0) && !r->index_noted) {
        r->index_noted = 1;
        ingest_recording_note(r->rec, "no time vector or rate for '%s' (and others "
                                  "without one): samples are indexed, rate unknown", name);
    }
    char unique[320];
    snprintf(unique, sizeof unique, "%s", name);
    for (unsigned k = 2; name_taken(r, unique); k++)
        snprintf(unique, sizeof unique, "%s_%u", name, k);
    if (strcmp(unique, name) != 0)
        ingest_recording_note(r->rec, "channel name '%s' occurs twice: renamed '%s'", name,
                              unique);
    shimmy_status st = ingest_recording_add_channel(r->rec, unique, unit, samples, base,
                                                    r->err, r->errlen);
    if (st != SHIMMY_OK)
        shimmy_err_prefix(r->err, r->errlen, "%s", r->path);
    else if (name_insert(r, r->rec->n_channels - 1) != 0)
        return ingest_mat_nomem(r);
    return st;
}

static shimmy_status add_channel(ingest_mat_reader *r, const char *name, const char *unit,
                                 double *samples, const ingest_mat_base_req *q, size_t n)
{
    size_t base;
    shimmy_status st = get_base(r, q, n, &base);
    if (st != SHIMMY_OK) {
        free(samples);
        return st;
    }
    return add_on_base(r, name, unit, samples, q, base);
}

/*
 * Range reading: the channel of elements start + i * stride (i < n) of v on
 * the base of q, only its rows of the range (the base's window), read from
 * the file when v is lazy, else copied from v's data.
 */
static shimmy_status range_channel(ingest_mat_reader *r, const char *name, const char *unit,
                                   const ingest_mat_base_req *q, size_t n, matvar_t *v,
                                   size_t start, size_t stride)
{
    const ingest_mat_base_key *key;
    shimmy_status st = get_base_range(r, q, n, &key);
    if (st != SHIMMY_OK)
        return st;
    size_t base = key->index, w0 = key->w0, wn = key->wn;
    double *x = malloc((wn ? wn : 1) * sizeof *x);
    if (x == NULL)
        return ingest_mat_nomem(r);
    if (wn > 0 && ingest_mat_is_lazy(v))
        st = ingest_mat_read_rows(r->file, v, start + w0 * stride, stride, wn, x, r->path,
                                  r->err, r->errlen);
    else if (wn > 0 && ingest_mat_copy_doubles(v, start + w0 * stride, stride, wn, x) != 0)
        st = shimmy_errf(r->err, r->errlen, SHIMMY_ERR_FORMAT, "%s: '%s' has unreadable data",
                         r->path, name);
    if (st != SHIMMY_OK) {
        free(x);
        return st == SHIMMY_ERR_NOMEM ? st : fall_back(r, "a channel cannot be read by rows");
    }
    return add_on_base(r, name, unit, x, q, base);
}

/* Unit of channel `name` (index k of the names list, or SIZE_MAX) in s. */
static const char *scope_unit(const ingest_mat_scope *s, const char *name, size_t k,
                              char **owned)
{
    *owned = NULL;
    if (k != SIZE_MAX && s->units != NULL && s->n_units == s->n_names && k < s->n_units)
        return s->units[k];
    if (s->units_struct != NULL) {
        matvar_t *f = Mat_VarGetStructFieldByName(s->units_struct, name, 0);
        if (f != NULL && f->class_type == MAT_C_CHAR && (*owned = ingest_mat_string(f)))
            return *owned;
    }
    return "";
}

shimmy_status ingest_mat_vector_channel(ingest_mat_reader *r, ingest_mat_scope *s,
                                        ingest_mat_item *it)
{
    size_t n = ingest_mat_numel(it->var);
    ingest_mat_base_req q = resolve_base(s, n);
    char path[512];
    snprintf(path, sizeof path, "%s%s", s->prefix, it->name);
    if (!q.found) {
        if (s->time != NULL || s->time_cell != NULL) {
            char why[400];
            if (s->time != NULL)
                snprintf(why, sizeof why, "%zu samples, the time vector '%s' has %zu", n,
                         s->time_name, ingest_mat_numel(s->time));
            else
                snprintf(why, sizeof why, "%zu samples, not a trial of the time cell '%s'",
                         n, s->time_name);
            return ingest_mat_skip(r, path, it->name, why);
        }
        s->orphans++;
        return SHIMMY_OK;
    }
    char *owned;
    const char *unit;
    shimmy_status st;
    if (r->req != NULL) {
        unit = scope_unit(s, it->name, SIZE_MAX, &owned);
        st = range_channel(r, it->name, unit, &q, n, it->var, 0, 1);
        free(owned);
        return st;
    }
    double *x;
    st = ingest_mat_take_doubles(it->var, &x, &n, r->path, r->err, r->errlen);
    if (st != SHIMMY_OK)
        return st;
    unit = scope_unit(s, it->name, SIZE_MAX, &owned);
    st = add_channel(r, it->name, unit, x, &q, n);
    free(owned);
    return st;
}

/*
 * Rule 3: the channels of matrix m (path for messages, base for generated
 * names, suffix appended to every name). time_override: the trial's own
 * time vector, or NULL.
 */
shimmy_status ingest_mat_matrix_channels(ingest_mat_reader *r, ingest_mat_scope *s,
                                         matvar_t *m, const char *path, const char *base,
                                         const char *suffix, matvar_t *time_override,
                                         const char *time_name)
{
    size_t rows = m->dims[0], cols = m->dims[1];
    int by_rows;
    int named = s->names != NULL && (cols == s->n_names || rows == s->n_names);
    size_t nt = time_override ? ingest_mat_numel(time_override)
                : s->time      ? ingest_mat_numel(s->time)
                               : 0;
    if (named)
        by_rows = cols != s->n_names;
    else if (nt != 0 && (rows == nt || cols == nt))
        by_rows = rows != nt;
    else if (nt != 0) {
        char why[160];
        snprintf(why, sizeof why, "%zux%zu matrix, neither dimension matches %zu times", rows,
                 cols, nt);
        return ingest_mat_skip(r, path, NULL, why);
    } else
        by_rows = cols > rows;
    size_t nch = by_rows ? rows : cols, n = by_rows ? cols : rows;
    ingest_mat_base_req q;
    if (time_override != NULL) {
        q = (ingest_mat_base_req){
            .time = time_override, .time_name = time_name, .found = n == nt};
    } else {
        q = resolve_base(s, n);
    }
    if (!q.found) {
        if (s->time != NULL || s->time_cell != NULL || time_override != NULL) {
            char why[160];
            snprintf(why, sizeof why, "%zux%zu matrix, no time vector of %zu samples", rows,
                     cols, n);
            return ingest_mat_skip(r, path, NULL, why);
        }
        s->orphans++;
        return SHIMMY_OK;
    }
    if (!named)
        ingest_recording_note(r->rec, "matrix '%s' (%zux%zu) has no channel names: "
                              "channels named %s_1 to %s_%zu", path, rows, cols, base,
                              base, nch);
    for (size_t k = 0; k < nch && r->req != NULL; k++) {
        char name[320];
        if (named && s->names[k][0] != '\0')
            snprintf(name, sizeof name, "%s%s", s->names[k], suffix);
        else
            snprintf(name, sizeof name, "%s_%zu%s", base, k + 1, suffix);
        char *owned;
        const char *unit = scope_unit(s, name, named ? k : SIZE_MAX, &owned);
        shimmy_status st = range_channel(r, name, unit, &q, n, m, by_rows ? k : k * rows,
                                         by_rows ? rows : 1);
        free(owned);
        if (st != SHIMMY_OK)
            return st;
    }
    for (size_t k = 0; k < nch && r->req == NULL; k++) {
        double *x = malloc((n ? n : 1) * sizeof *x);
        if (x == NULL)
            return ingest_mat_nomem(r);
        if (ingest_mat_copy_doubles(m, by_rows ? k : k * rows, by_rows ? rows : 1, n, x) != 0) {
            free(x);
            return shimmy_errf(r->err, r->errlen, SHIMMY_ERR_FORMAT,
                               "%s: matrix '%s' has unreadable data", r->path, path);
        }
        char name[320];
        if (named && s->names[k][0] != '\0')
            snprintf(name, sizeof name, "%s%s", s->names[k], suffix);
        else
            snprintf(name, sizeof name, "%s_%zu%s", base, k + 1, suffix);
        char *owned;
        const char *unit = scope_unit(s, name, named ? k : SIZE_MAX, &owned);
        shimmy_status st = add_channel(r, name, unit, x, &q, n);
        free(owned);
        if (st != SHIMMY_OK)
            return st;
    }
    return SHIMMY_OK;
}

/* A cell whose elements are all numeric matrices or vectors: trials. */
int ingest_mat_is_trial_cell(const matvar_t *v)
{
    size_t n = ingest_mat_numel(v);
    if (v->class_type != MAT_C_CELL || n == 0 || v->data == NULL)
        return 0;
    for (size_t i = 0; i < n; i++) {
        matvar_t *c = Mat_VarGetCell((matvar_t *)v, (int)i);
        if (c == NULL || !ingest_mat_is_numeric(c) || c->rank != 2 || ingest_mat_numel(c) < 2)
            return 0;
    }
    return 1;
}

shimmy_status ingest_mat_trial_channels(ingest_mat_reader *r, ingest_mat_scope *s,
                                        ingest_mat_item *it)
{
    char path[512];
    snprintf(path, sizeof path, "%s%s", s->prefix, it->name);
    size_t k = ingest_mat_numel(it->var);
    size_t nt = s->time_cell ? ingest_mat_numel(s->time_cell) : 0;
    if (k > 1)
        ingest_recording_note(r->rec, "'%s' holds %zu trials: channels of trial k >= 2 are "
                              "named NAME_trial<k>", path, k);
    for (size_t i = 0; i < k; i++) {
        matvar_t *m = Mat_VarGetCell(it->var, (int)i);
        matvar_t *t = NULL;
        char tname[400] = "", sub[540], suffix[32] = "";
        if (nt == k) {
            t = Mat_VarGetCell(s->time_cell, (int)i);
            snprintf(tname, sizeof tname, "%s{%zu}", s->time_name, i + 1);
            if (!ingest_mat_is_vector(t))
                t = NULL;
        }
        if (i > 0)
            snprintf(suffix, sizeof suffix, "_trial%zu", i + 1);
        snprintf(sub, sizeof sub, "%s{%zu}", path, i + 1);
        shimmy_status st = ingest_mat_matrix_channels(r, s, m, sub, it->name, suffix, t, tname);
        if (st != SHIMMY_OK)
            return st;
    }
    return SHIMMY_OK;
}

/* The field of struct element e whose name is one of keys, or NULL. */
static matvar_t *field_by_keys(matvar_t *st, size_t e, const char *const *keys,
                               const char **name_out)
{
    unsigned nf = Mat_VarGetNumberOfFields(st);
    char *const *names = Mat_VarGetStructFieldnames(st);
    for (size_t k = 0; keys[k] != NULL; k++)
        for (unsigned f = 0; f < nf; f++)
            if (names[f] != NULL && strcasecmp(names[f], keys[k]) == 0) {
                if (name_out)
                    *name_out = names[f];
                return Mat_VarGetStructFieldByIndex(st, f, e);
            }
    return NULL;
}

int ingest_mat_finite_scalar(const matvar_t *v, double *x)
{
    return v != NULL && ingest_mat_is_numeric(v) && ingest_mat_numel(v) == 1 &&
           ingest_mat_copy_doubles(v, 0, 1, 1, x) == 0 && isfinite(*x);
}

int ingest_mat_is_channel_struct(matvar_t *v)
{
    if (v->class_type != MAT_C_STRUCT || v->data == NULL || ingest_mat_numel(v) == 0)
        return 0;
    return ingest_mat_is_vector(field_by_keys(v, 0, ingest_mat_data_keys, NULL));
}

/* Rule 5: element e of channel struct (array) it. */
shimmy_status ingest_mat_struct_channel(ingest_mat_reader *r, ingest_mat_scope *s,
                                        ingest_mat_item *it, size_t e)
{
    matvar_t *v = it->var;
    size_t count = ingest_mat_numel(v);
    char path[512], name[320];
    const char *data_name = "data";
    matvar_t *data = field_by_keys(v, e, ingest_mat_data_keys, &data_name);
    if (count > 1)
        snprintf(path, sizeof path, "%s%s(%zu)", s->prefix, it->name, e + 1);
    else
        snprintf(path, sizeof path, "%s%s", s->prefix, it->name);
    matvar_t *nm = field_by_keys(v, e, ingest_mat_chname_keys, NULL);
    char *label = nm && ingest_mat_is_string(nm) ? ingest_mat_string(nm) : NULL;
    if (label != NULL && label[0] != '\0')
        snprintf(name, sizeof name, "%s", label);
    else if (count > 1)
        snprintf(name, sizeof name, "%s_%zu", it->name, e + 1);
    else
        snprintf(name, sizeof name, "%s", it->name);
    free(label);
    if (!ingest_mat_is_vector(data)) {
        char why[96];
        snprintf(why, sizeof why, "field '%s' is not a numeric vector", data_name);
        return ingest_mat_skip(r, path, name, why);
    }
    size_t n = ingest_mat_numel(data);
    ingest_mat_base_req q = {0};
    char tname[600], rsource[600];
    const char *fname = NULL;
    matvar_t *t = field_by_keys(v, e, ingest_mat_time_keys, &fname);
    double rate, start = 0.0;
    if (ingest_mat_is_vector(t) && ingest_mat_numel(t) == n) {
        snprintf(tname, sizeof tname, "%s.%s", path, fname);
        q = (ingest_mat_base_req){.time = t, .time_name = tname, .found = 1};
    } else if (ingest_mat_finite_scalar(field_by_keys(v, e, ingest_mat_rate_keys, &fname),
                                        &rate) &&
               rate > 0.0) {
        snprintf(rsource, sizeof rsource, "%s.%s", path, fname);
        matvar_t *t0 = field_by_keys(v, e, ingest_mat_start_keys, NULL);
        if (!ingest_mat_finite_scalar(t0, &start))
            start = 0.0;
        q = (ingest_mat_base_req){
            .rate = rate, .start = start, .rate_source = rsource, .found = 1};
    } else {
        q = resolve_base(s, n);
        if (!q.found) {
            char why[160];
            snprintf(why, sizeof why, "no time vector or rate for its %zu samples", n);
            return ingest_mat_skip(r, path, name, why);
        }
    }
    matvar_t *u = field_by_keys(v, e, ingest_mat_unit_keys, NULL);
    char *unit = u && ingest_mat_is_string(u) ? ingest_mat_string(u) : NULL;
    char *owned = NULL;
    const char *unit_text = unit ? unit : scope_unit(s, it->name, SIZE_MAX, &owned);
    double *x;
    shimmy_status st;
    if (r->req != NULL)
        st = range_channel(r, name, unit_text, &q, n, data, 0, 1);
    else if ((st = ingest_mat_take_doubles(data, &x, &n, r->path, r->err, r->errlen)) ==
             SHIMMY_OK)
        st = add_channel(r, name, unit_text, x, &q, n);
    free(unit);
    free(owned);
    return st;
}
