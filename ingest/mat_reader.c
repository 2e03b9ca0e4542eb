/*
 * mat_reader.c - a recording from a MAT-file (v4, v5/v6/v7, v7.3): which
 * variables are channels, and the time base of each.
 *
 * LAYOUT RULES. The variables of the file (and the fields of each 1x1
 * struct, read the same way: a "scope") are read as follows. Names are
 * matched without regard to case.
 *
 *  1. Time. In a scope, the time vector (s) is the variable named
 *     opt->time_name when given (then no other name counts); else the first
 *     numeric vector named time, t, times, timestamp(s), time_s, t_s, tvec,
 *     timevec or time_vector; a cell of such vectors (FieldTrip `time`, one
 *     per trial) counts too. With opt->rate_hz > 0 the top-level scope uses
 *     that rate and start instead (a variable named time is then a channel).
 *     A uniform rate (Hz) comes from a numeric scalar named fs, rate,
 *     fsample, srate, sample_rate, sampling_rate, samplerate, samplingrate,
 *     sampling_frequency, sr, rate_hz or fs_hz, with an optional start (s)
 *     named t0, start, start_time, starttime, tstart, t_start, time_start or
 *     start_s.
 *  2. Vectors. Every other numeric vector (1xN or Nx1, N >= 2) is a channel
 *     named after its variable (field). Its time base: the scope's time
 *     vector when the lengths agree (else it is skipped with a note); else
 *     the scope's rate; else a time vector of the same length in an
 *     enclosing scope, or the top-level scope's rate; else, at top level,
 *     sample indices with a note ("rate unknown"). In a struct with none of
 *     these its numeric fields are not channels (one note): this keeps
 *     settings structs (FieldTrip cfg, grad) out of the recording.
 *  3. Matrices. A numeric matrix with a list of names (cellstr or char
 *     matrix named names, labels, label, channels, channel_names,
 *     channelnames, chan_names, channel_labels, chanlabels, signal_names,
 *     colnames, columns, varnames or variable_names) holds one channel per
 *     column (samples x channels) or, when the rows match the number of
 *     names and the columns do not, per row (channels x samples). Without
 *     names, the dimension matching the time vector's length is the
 *     samples (else the longer one) and the channels are named X_1, X_2, ...
 *     (note). A cell of such matrices is a list of trials (FieldTrip
 *     `trial`): trial k >= 2 gives channels NAME_trial<k>, on time{k}.
 *  4. Units come from a char field unit/units of a channel struct, from a
 *     list named units, unit, chanunit or channel_units aligned with the
 *     names, or from a 1x1 struct named units with one char field per
 *     channel. The order of that struct's fields is also the channel order
 *     (v7.3 files list their variables alphabetically).
 *  5. Channel structs. A struct with a numeric vector field named data,
 *     values, value, samples, signal or y is one channel (a struct array:
 *     one per element), named by its char field name, label, channel,
 *     channel_name or signal_name, else by the variable (X_k for element k
 *     of an array); its time from its own time vector or rate/start fields
 *     (as in rule 1), else as rule 2. So channels may have different rates.
 *  6. Any other 1x1 struct is a scope of its own (rec.ACC_X is channel
 *     ACC_X), nested up to four deep.
 *  7. Integer, single and logical classes convert to double. Complex,
 *     sparse, N-d, cell (other than name lists), object, function-handle
 *     and opaque (string, table, datetime) variables and struct arrays that
 *     are not channel structs are skipped with a note naming them, or are
 *     an error when the gear file uses that name (opt->used_names). Scalars
 *     and text are settings, not channels: ignored silently, except a char
 *     `source`, which goes into format_detail.
 *  8. Duplicate channel names get a suffix _2, _3, ... with a note.
 *
 * Explicit time vectors must be finite; their rate is estimated from the
 * median sample interval.
 */
#include "ingest/mat_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Structs nested deeper than this are not read as scopes (rule 6). */
enum { MAX_SCOPE_DEPTH = 4 };

static const char *const TIME_KEYS[] = {"time", "t", "times", "timestamp", "timestamps",
                                        "time_s", "t_s", "tvec", "timevec",
                                        "time_vector", NULL};
static const char *const RATE_KEYS[] = {"fs", "rate", "fsample", "srate", "sample_rate",
                                        "sampling_rate", "samplerate", "samplingrate",
                                        "sampling_frequency", "sr", "rate_hz", "fs_hz",
                                        NULL};
static const char *const START_KEYS[] = {"t0", "start", "start_time", "starttime",
                                         "tstart", "t_start", "time_start", "start_s",
                                         NULL};
static const char *const NAME_KEYS[] = {"names", "labels", "label", "channels",
                                        "channel_names", "channelnames", "chan_names",
                                        "channel_labels", "chanlabels", "signal_names",
                                        "colnames", "columns", "varnames",
                                        "variable_names", NULL};
static const char *const UNIT_KEYS[] = {"units", "unit", "chanunit", "channel_units", NULL};
static const char *const DATA_KEYS[] = {"data", "values", "value", "samples", "signal",
                                        "y", NULL};
static const char *const CHNAME_KEYS[] = {"name", "label", "channel", "channel_name",
                                          "signal_name", NULL};

static int key_is(const char *name, const char *const *keys)
{
    for (size_t i = 0; keys[i] != NULL; i++)
        if (strcasecmp(name, keys[i]) == 0)
            return 1;
    return 0;
}

int ingest_mat_is_time_key(const char *name)
{
    return key_is(name, TIME_KEYS);
}

/* ------------------------------------------------------------ state -- */

typedef struct item {
    const char *name;
    matvar_t *var;
    int used;
} item;

typedef struct scope {
    const struct scope *parent;
    int depth;
    char prefix[256];        /* "" at top level, "rec." for the fields of rec */
    item *items;
    size_t n;
    matvar_t *time;          /* time vector, or NULL */
    char time_name[320];
    matvar_t *time_cell;     /* cell of time vectors (one per trial), or NULL */
    int has_rate;
    double rate, start;
    char rate_source[320];   /* "rate" (options) or the rate variable's path */
    char **names;            /* names list (owned) */
    size_t n_names;
    char **units;            /* units list aligned with names (owned) */
    size_t n_units;
    matvar_t *units_struct;
    size_t orphans;          /* numeric fields without a time base */
} scope;

typedef struct base_key {
    const matvar_t *time; /* explicit time vector, or NULL */
    double rate, start;   /* uniform when rate > 0; index when both NULL/0 */
    size_t n;
    size_t index;
} base_key;

typedef struct reader {
    ingest_recording *rec;
    const ingest_read_options *opt;
    const char *path;
    char *err;
    size_t errlen;
    int time_name_found;
    int index_noted;
    char *source_text;
    base_key *bases;
    size_t n_bases;
} reader;

/* The base a channel of n samples goes on: an explicit time vector, a
 * uniform rate, or indices. */
typedef struct base_req {
    matvar_t *time;
    const char *time_name;
    double rate, start;
    const char *rate_source;
    int found;
} base_req;

static shimmy_status nomem(reader *r)
{
    return shimmy_errf(r->err, r->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", r->path);
}

static int is_used_name(const reader *r, const char *name)
{
    for (size_t i = 0; r->opt != NULL && i < r->opt->n_used_names; i++)
        if (r->opt->used_names[i] != NULL && strcmp(r->opt->used_names[i], name) == 0)
            return 1;
    return 0;
}

/* A variable that is not read: a note, or an error when the gear file
 * names it as a channel. */
static shimmy_status skip(reader *r, const char *path, const char *chname,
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

/* k-th smallest of a[0..n-1] (partially reorders a); Hoare's selection. */
static double select_kth(double *a, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        double pivot = a[lo + (hi - lo) / 2];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (a[i] < pivot)
                i++;
            while (a[j] > pivot)
                j--;
            if (i <= j) {
                double tmp = a[i];
                a[i] = a[j];
                a[j] = tmp;
                i++;
                if (j == 0)
                    break;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            break;
    }
    return a[k];
}

/* 1 / median sample interval, 0 when not positive (or n < 2). */
static double rate_from_times(const double *t, size_t n)
{
    if (n < 2)
        return 0.0;
    double *d = malloc((n - 1) * sizeof *d);
    if (d == NULL)
        return n > 1 && t[n - 1] > t[0] ? (double)(n - 1) / (t[n - 1] - t[0]) : 0.0;
    for (size_t i = 0; i + 1 < n; i++)
        d[i] = t[i + 1] - t[i];
    double med = select_kth(d, n - 1, (n - 1) / 2);
    free(d);
    return med > 0.0 && isfinite(med) ? 1.0 / med : 0.0;
}

static shimmy_status get_base(reader *r, const base_req *q, size_t n, size_t *index)
{
    double rate = q->time ? 0.0 : q->rate, start = q->time ? 0.0 : q->start;
    for (size_t i = 0; i < r->n_bases; i++) {
        const base_key *b = &r->bases[i];
        if (b->time == q->time && b->rate == rate && b->start == start && b->n == n) {
            *index = b->index;
            return SHIMMY_OK;
        }
    }
    base_key *nb = realloc(r->bases, (r->n_bases + 1) * sizeof *nb);
    if (nb == NULL)
        return nomem(r);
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
                free(t);
                return shimmy_errf(r->err, r->errlen, SHIMMY_ERR_FORMAT,
                                   "%s: time vector '%s': sample %zu is %g, not a time",
                                   r->path, q->time_name, i + 1, t[i]);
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
    r->bases[r->n_bases++] = (base_key){.time = q->time, .rate = rate, .start = start,
                                        .n = n, .index = *index};
    return SHIMMY_OK;
}

/* Rule 2: the time base of n samples in scope s. */
static base_req resolve_base(const scope *s, size_t n)
{
    base_req q = {0};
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
    for (const scope *p = s->parent; p != NULL; p = p->parent) {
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

static shimmy_status add_channel(reader *r, const char *name, const char *unit,
                                 double *samples, const base_req *q, size_t n)
{
    size_t base;
    shimmy_status st = get_base(r, q, n, &base);
    if (st != SHIMMY_OK) {
        free(samples);
        return st;
    }
    if (q->time == NULL && !(q->rate > 0.0) && !r->index_noted) {
        r->index_noted = 1;
        ingest_recording_note(r->rec, "no time vector or rate for '%s' (and others "
                                  "without one): samples are indexed, rate unknown", name);
    }
    char unique[320];
    snprintf(unique, sizeof unique, "%s", name);
    for (unsigned k = 2; ingest_find_channel(r->rec, unique) != NULL; k++)
        snprintf(unique, sizeof unique, "%s_%u", name, k);
    if (strcmp(unique, name) != 0)
        ingest_recording_note(r->rec, "channel name '%s' occurs twice: renamed '%s'", name,
                              unique);
    st = ingest_recording_add_channel(r->rec, unique, unit, samples, base, r->err,
                                      r->errlen);
    if (st != SHIMMY_OK)
        shimmy_err_prefix(r->err, r->errlen, "%s", r->path);
    return st;
}

/* Unit of channel `name` (index k of the names list, or SIZE_MAX) in s. */
static const char *scope_unit(const scope *s, const char *name, size_t k, char **owned)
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

static shimmy_status vector_channel(reader *r, scope *s, item *it)
{
    size_t n = ingest_mat_numel(it->var);
    base_req q = resolve_base(s, n);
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
            return skip(r, path, it->name, why);
        }
        s->orphans++;
        return SHIMMY_OK;
    }
    double *x;
    shimmy_status st = ingest_mat_take_doubles(it->var, &x, &n, r->path, r->err, r->errlen);
    if (st != SHIMMY_OK)
        return st;
    char *owned;
    const char *unit = scope_unit(s, it->name, SIZE_MAX, &owned);
    st = add_channel(r, it->name, unit, x, &q, n);
    free(owned);
    return st;
}

/*
 * Rule 3: the channels of matrix m (path for messages, base for generated
 * names, suffix appended to every name). time_override: the trial's own
 * time vector, or NULL.
 */
static shimmy_status matrix_channels(reader *r, scope *s, matvar_t *m, const char *path,
                                     const char *base, const char *suffix,
                                     matvar_t *time_override, const char *time_name)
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
        return skip(r, path, NULL, why);
    } else
        by_rows = cols > rows;
    size_t nch = by_rows ? rows : cols, n = by_rows ? cols : rows;
    base_req q;
    if (time_override != NULL) {
        q = (base_req){.time = time_override, .time_name = time_name, .found = n == nt};
    } else {
        q = resolve_base(s, n);
    }
    if (!q.found) {
        if (s->time != NULL || s->time_cell != NULL || time_override != NULL) {
            char why[160];
            snprintf(why, sizeof why, "%zux%zu matrix, no time vector of %zu samples", rows,
                     cols, n);
            return skip(r, path, NULL, why);
        }
        s->orphans++;
        return SHIMMY_OK;
    }
    if (!named)
        ingest_recording_note(r->rec, "matrix '%s' (%zux%zu) has no channel names: "
                              "channels named %s_1 to %s_%zu", path, rows, cols, base,
                              base, nch);
    for (size_t k = 0; k < nch; k++) {
        double *x = malloc((n ? n : 1) * sizeof *x);
        if (x == NULL)
            return nomem(r);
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
static int is_trial_cell(const matvar_t *v)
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

static shimmy_status trial_channels(reader *r, scope *s, item *it)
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
        shimmy_status st = matrix_channels(r, s, m, sub, it->name, suffix, t, tname);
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

static int finite_scalar(const matvar_t *v, double *x)
{
    return v != NULL && ingest_mat_is_numeric(v) && ingest_mat_numel(v) == 1 &&
           ingest_mat_copy_doubles(v, 0, 1, 1, x) == 0 && isfinite(*x);
}

static int is_channel_struct(matvar_t *v)
{
    if (v->class_type != MAT_C_STRUCT || v->data == NULL || ingest_mat_numel(v) == 0)
        return 0;
    return ingest_mat_is_vector(field_by_keys(v, 0, DATA_KEYS, NULL));
}

/* Rule 5: element e of channel struct (array) it. */
static shimmy_status struct_channel(reader *r, scope *s, item *it, size_t e)
{
    matvar_t *v = it->var;
    size_t count = ingest_mat_numel(v);
    char path[512], name[320];
    const char *data_name = "data";
    matvar_t *data = field_by_keys(v, e, DATA_KEYS, &data_name);
    if (count > 1)
        snprintf(path, sizeof path, "%s%s(%zu)", s->prefix, it->name, e + 1);
    else
        snprintf(path, sizeof path, "%s%s", s->prefix, it->name);
    matvar_t *nm = field_by_keys(v, e, CHNAME_KEYS, NULL);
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
        return skip(r, path, name, why);
    }
    size_t n = ingest_mat_numel(data);
    base_req q = {0};
    char tname[600], rsource[600];
    const char *fname = NULL;
    matvar_t *t = field_by_keys(v, e, TIME_KEYS, &fname);
    double rate, start = 0.0;
    if (ingest_mat_is_vector(t) && ingest_mat_numel(t) == n) {
        snprintf(tname, sizeof tname, "%s.%s", path, fname);
        q = (base_req){.time = t, .time_name = tname, .found = 1};
    } else if (finite_scalar(field_by_keys(v, e, RATE_KEYS, &fname), &rate) && rate > 0.0) {
        snprintf(rsource, sizeof rsource, "%s.%s", path, fname);
        matvar_t *t0 = field_by_keys(v, e, START_KEYS, NULL);
        if (!finite_scalar(t0, &start))
            start = 0.0;
        q = (base_req){.rate = rate, .start = start, .rate_source = rsource, .found = 1};
    } else {
        q = resolve_base(s, n);
        if (!q.found) {
            char why[160];
            snprintf(why, sizeof why, "no time vector or rate for its %zu samples", n);
            return skip(r, path, name, why);
        }
    }
    matvar_t *u = field_by_keys(v, e, UNIT_KEYS, NULL);
    char *unit = u && ingest_mat_is_string(u) ? ingest_mat_string(u) : NULL;
    char *owned = NULL;
    const char *unit_text = unit ? unit : scope_unit(s, it->name, SIZE_MAX, &owned);
    double *x;
    shimmy_status st = ingest_mat_take_doubles(data, &x, &n, r->path, r->err, r->errlen);
    if (st == SHIMMY_OK)
        st = add_channel(r, name, unit_text, x, &q, n);
    free(unit);
    free(owned);
    return st;
}

/* ------------------------------------------------------------ scopes -- */

static shimmy_status read_scope(reader *r, scope *s);

/* Rule 1 and the names/units lists: marks the items they use. */
static void find_specials(reader *r, scope *s)
{
    int gear_rate = s->depth == 0 && r->opt != NULL && r->opt->rate_hz > 0.0;
    if (gear_rate) {
        s->has_rate = 1;
        s->rate = r->opt->rate_hz;
        s->start = r->opt->start_s;
        snprintf(s->rate_source, sizeof s->rate_source, "rate");
    }
    /* Time: by key order, so "time" wins over "t". */
    const char *const *keys = TIME_KEYS;
    const char *one[2] = {r->opt ? r->opt->time_name : NULL, NULL};
    if (one[0] != NULL)
        keys = one;
    for (size_t k = 0; !gear_rate && keys[k] != NULL && !s->time && !s->time_cell; k++)
        for (size_t i = 0; i < s->n; i++) {
            item *it = &s->items[i];
            int match = one[0] ? strcmp(it->name, keys[k]) == 0
                               : strcasecmp(it->name, keys[k]) == 0;
            if (!match)
                continue;
            if (ingest_mat_is_vector(it->var)) {
                s->time = it->var;
            } else if (is_trial_cell(it->var)) {
                s->time_cell = it->var;
                if (ingest_mat_numel(it->var) == 1) { /* one trial: a time vector */
                    s->time = Mat_VarGetCell(it->var, 0);
                    s->time_cell = ingest_mat_is_vector(s->time) ? NULL : it->var;
                    if (s->time_cell != NULL)
                        s->time = NULL;
                }
            } else {
                continue;
            }
            snprintf(s->time_name, sizeof s->time_name, "%s%s%s", s->prefix, it->name,
                     s->time && s->time != it->var ? "{1}" : "");
            it->used = 1;
            if (one[0] != NULL)
                r->time_name_found = 1;
            break;
        }
    for (size_t i = 0; i < s->n; i++) {
        item *it = &s->items[i];
        double x;
        if (it->used)
            continue;
        if (!s->has_rate && key_is(it->name, RATE_KEYS) && finite_scalar(it->var, &x) &&
            x > 0.0) {
            s->has_rate = 1;
            s->rate = x;
            snprintf(s->rate_source, sizeof s->rate_source, "%s%s", s->prefix, it->name);
            it->used = 1;
        } else if (key_is(it->name, START_KEYS) && finite_scalar(it->var, &x)) {
            if (!gear_rate)
                s->start = x;
            it->used = 1;
        } else if (s->names == NULL && key_is(it->name, NAME_KEYS) &&
                   ingest_mat_string_list(it->var, &s->names, &s->n_names)) {
            it->used = 1;
        } else if (key_is(it->name, UNIT_KEYS) && s->units == NULL &&
                   s->units_struct == NULL) {
            if (it->var->class_type == MAT_C_STRUCT && ingest_mat_numel(it->var) == 1 &&
                it->var->data != NULL) {
                s->units_struct = it->var;
                it->used = 1;
            } else if (ingest_mat_string_list(it->var, &s->units, &s->n_units)) {
                it->used = 1;
            }
        } else if (s->depth == 0 && strcmp(it->name, "source") == 0 &&
                   ingest_mat_is_string(it->var) && r->source_text == NULL) {
            r->source_text = ingest_mat_string(it->var);
            it->used = 1;
        }
    }
    if (!s->has_rate)
        s->start = 0.0;
}

/* Rule 4: items named in the units struct first, in its field order. */
static void order_by_units(scope *s)
{
    if (s->units_struct == NULL)
        return;
    unsigned nf = Mat_VarGetNumberOfFields(s->units_struct);
    char *const *fields = Mat_VarGetStructFieldnames(s->units_struct);
    size_t placed = 0;
    for (unsigned f = 0; f < nf; f++)
        for (size_t i = placed; i < s->n; i++)
            if (fields[f] != NULL && strcmp(s->items[i].name, fields[f]) == 0) {
                item tmp = s->items[i];
                memmove(&s->items[placed + 1], &s->items[placed],
                        (i - placed) * sizeof tmp);
                s->items[placed++] = tmp;
                break;
            }
}

static shimmy_status nested_scope(reader *r, scope *s, item *it)
{
    matvar_t *v = it->var;
    unsigned nf = Mat_VarGetNumberOfFields(v);
    char *const *fields = Mat_VarGetStructFieldnames(v);
    if (nf == 0 || v->data == NULL)
        return SHIMMY_OK;
    scope sub;
    memset(&sub, 0, sizeof sub);
    sub.parent = s;
    sub.depth = s->depth + 1;
    int k = snprintf(sub.prefix, sizeof sub.prefix, "%s%s.", s->prefix, it->name);
    if (k < 0 || (size_t)k >= sizeof sub.prefix)
        return skip(r, it->name, NULL, "struct nested too deep");
    sub.items = calloc(nf, sizeof *sub.items);
    if (sub.items == NULL)
        return nomem(r);
    for (unsigned f = 0; f < nf; f++) {
        matvar_t *fv = Mat_VarGetStructFieldByIndex(v, f, 0);
        if (fv == NULL || fields[f] == NULL)
            continue;
        sub.items[sub.n++] = (item){.name = fields[f], .var = fv};
    }
    shimmy_status st = read_scope(r, &sub);
    free(sub.items);
    return st;
}

static shimmy_status read_item(reader *r, scope *s, item *it)
{
    matvar_t *v = it->var;
    char path[512], why[160], dims[64];
    snprintf(path, sizeof path, "%s%s", s->prefix, it->name);
    ingest_mat_dims_str(v, dims, sizeof dims);
    size_t numel = ingest_mat_numel(v);
    switch (v->class_type) {
    case MAT_C_CHAR:
        return SHIMMY_OK; /* text: a setting */
    case MAT_C_STRUCT:
        if (is_channel_struct(v)) {
            for (size_t e = 0; e < numel; e++) {
                shimmy_status st = struct_channel(r, s, it, e);
                if (st != SHIMMY_OK)
                    return st;
            }
            return SHIMMY_OK;
        }
        if (numel == 1 && s->depth + 1 <= MAX_SCOPE_DEPTH)
            return nested_scope(r, s, it);
        if (numel == 0)
            return SHIMMY_OK;
        snprintf(why, sizeof why, "%s struct%s without a data field", dims,
                 numel > 1 ? " array" : "");
        return skip(r, path, it->name, why);
    case MAT_C_CELL:
        if (s->names != NULL && is_trial_cell(v))
            return trial_channels(r, s, it);
        snprintf(why, sizeof why, "%s cell", dims);
        return skip(r, path, it->name, why);
    default:
        break;
    }
    const char *reason = ingest_mat_skip_reason(v);
    if (reason != NULL) {
        if (strcmp(reason, "empty") == 0)
            return SHIMMY_OK;
        snprintf(why, sizeof why, "%s %s", dims, reason);
        return skip(r, path, it->name, why);
    }
    if (numel <= 1)
        return SHIMMY_OK; /* scalars are settings, empties carry nothing */
    if (v->rank > 2) {
        snprintf(why, sizeof why, "%s %s, more than 2 dimensions", dims,
                 ingest_mat_class_name(v));
        return skip(r, path, it->name, why);
    }
    if (ingest_mat_is_vector(v))
        return vector_channel(r, s, it);
    return matrix_channels(r, s, v, path, it->name, "", NULL, NULL);
}

static shimmy_status read_scope(reader *r, scope *s)
{
    find_specials(r, s);
    order_by_units(s);
    shimmy_status st = SHIMMY_OK;
    for (size_t i = 0; i < s->n && st == SHIMMY_OK; i++)
        if (!s->items[i].used)
            st = read_item(r, s, &s->items[i]);
    if (st == SHIMMY_OK && s->orphans > 0)
        ingest_recording_note(r->rec, "struct '%.*s': %zu numeric field(s) not read as "
                              "channels: no time vector or rate in or around it",
                              (int)strlen(s->prefix) - 1, s->prefix, s->orphans);
    ingest_mat_free_strings(s->names, s->n_names);
    ingest_mat_free_strings(s->units, s->n_units);
    s->names = s->units = NULL;
    return st;
}

/* ------------------------------------------------------------- entry -- */

/* "a (double 1x1), b (cell 2x3), ..." for messages. */
static void describe_vars(const ingest_mat_file *f, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < f->n && used + 1 < len; i++) {
        char dims[64];
        ingest_mat_dims_str(f->vars[i], dims, sizeof dims);
        int k = snprintf(buf + used, len - used, "%s%s (%s %s)", i ? ", " : "",
                         f->vars[i]->name, ingest_mat_class_name(f->vars[i]), dims);
        if (k < 0)
            break;
        used += (size_t)k;
    }
    if (f->n == 0)
        snprintf(buf, len, "none");
}

static shimmy_status set_detail(reader *r, const ingest_mat_info *info)
{
    char detail[768];
    const char *order = info->big_endian ? "big-endian" : "little-endian";
    switch (info->format) {
    case INGEST_FORMAT_MAT_V4:
        snprintf(detail, sizeof detail, "MAT v4, %s", order);
        break;
    case INGEST_FORMAT_MAT_V5:
        snprintf(detail, sizeof detail, "MAT v5, %s%s", order,
                 info->compressed ? ", compressed (v7)" : "");
        break;
    default:
        snprintf(detail, sizeof detail, "MAT v7.3 (HDF5)");
        break;
    }
    if (r->source_text != NULL) {
        size_t n = strlen(detail);
        snprintf(detail + n, sizeof detail - n, "; source: %s", r->source_text);
    }
    r->rec->format = info->format;
    r->rec->format_detail = shimmy_strdup(detail);
    r->rec->source_path = shimmy_strdup(r->path);
    if (r->rec->format_detail == NULL || r->rec->source_path == NULL)
        return nomem(r);
    return SHIMMY_OK;
}

shimmy_status ingest_read_mat(const char *path, const ingest_read_options *opt,
                              ingest_recording *rec, char *err, size_t errlen)
{
    ingest_recording_release(rec);
    ingest_mat_file f;
    shimmy_status st = ingest_mat_file_read(path, &f, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    reader r = {.rec = rec, .opt = opt, .path = path, .err = err, .errlen = errlen};
    scope top;
    memset(&top, 0, sizeof top);
    top.items = calloc(f.n ? f.n : 1, sizeof *top.items);
    if (top.items == NULL) {
        st = nomem(&r);
    } else {
        for (size_t i = 0; i < f.n; i++)
            top.items[top.n++] = (item){.name = f.vars[i]->name, .var = f.vars[i]};
        st = read_scope(&r, &top);
    }
    char vars[512];
    if (st == SHIMMY_OK && opt != NULL && opt->time_name != NULL && !r.time_name_found) {
        describe_vars(&f, vars, sizeof vars);
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOT_FOUND,
                         "%s: time variable '%s' not found (variables: %s)", path,
                         opt->time_name, vars);
    }
    if (st == SHIMMY_OK && rec->n_channels == 0) {
        describe_vars(&f, vars, sizeof vars);
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOT_FOUND,
                         "%s: no channels found: expected numeric vectors (with a time "
                         "vector or rate), a matrix with a names list, or structs with a "
                         "data field (variables: %s)", path, vars);
    }
    if (st == SHIMMY_OK)
        st = set_detail(&r, &f.info);
    free(top.items);
    free(r.bases);
    free(r.source_text);
    ingest_mat_file_release(&f);
    if (st != SHIMMY_OK)
        ingest_recording_release(rec);
    return st;
}
