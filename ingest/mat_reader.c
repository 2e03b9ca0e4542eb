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
#include "ingest/mat_layout.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Structs nested deeper than this are not read as scopes (rule 6). */
enum { MAX_SCOPE_DEPTH = 4 };

/* ------------------------------------------------------------ scopes -- */

static shimmy_status read_scope(ingest_mat_reader *r, ingest_mat_scope *s);

/* Rule 1 and the names/units lists: marks the items they use. */
static void find_specials(ingest_mat_reader *r, ingest_mat_scope *s)
{
    int gear_rate = s->depth == 0 && r->opt != NULL && r->opt->rate_hz > 0.0;
    if (gear_rate) {
        s->has_rate = 1;
        s->rate = r->opt->rate_hz;
        s->start = r->opt->start_s;
        snprintf(s->rate_source, sizeof s->rate_source, "rate");
    }
    /* Time: by key order, so "time" wins over "t". */
    const char *const *keys = ingest_mat_time_keys;
    const char *one[2] = {r->opt ? r->opt->time_name : NULL, NULL};
    if (one[0] != NULL)
        keys = one;
    for (size_t k = 0; !gear_rate && keys[k] != NULL && !s->time && !s->time_cell; k++)
        for (size_t i = 0; i < s->n; i++) {
            ingest_mat_item *it = &s->items[i];
            int match = one[0] ? strcmp(it->name, keys[k]) == 0
                               : strcasecmp(it->name, keys[k]) == 0;
            if (!match)
                continue;
            if (ingest_mat_is_vector(it->var)) {
                s->time = it->var;
            } else if (ingest_mat_is_trial_cell(it->var)) {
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
        ingest_mat_item *it = &s->items[i];
        double x;
        if (it->used)
            continue;
        if (!s->has_rate && ingest_mat_key_is(it->name, ingest_mat_rate_keys) &&
            ingest_mat_finite_scalar(it->var, &x) && x > 0.0) {
            s->has_rate = 1;
            s->rate = x;
            snprintf(s->rate_source, sizeof s->rate_source, "%s%s", s->prefix, it->name);
            it->used = 1;
        } else if (ingest_mat_key_is(it->name, ingest_mat_start_keys) &&
                   ingest_mat_finite_scalar(it->var, &x)) {
            if (!gear_rate)
                s->start = x;
            it->used = 1;
        } else if (s->names == NULL && ingest_mat_key_is(it->name, ingest_mat_name_keys) &&
                   ingest_mat_string_list(it->var, &s->names, &s->n_names)) {
            it->used = 1;
        } else if (ingest_mat_key_is(it->name, ingest_mat_unit_keys) && s->units == NULL &&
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
static void order_by_units(ingest_mat_scope *s)
{
    if (s->units_struct == NULL)
        return;
    unsigned nf = Mat_VarGetNumberOfFields(s->units_struct);
    char *const *fields = Mat_VarGetStructFieldnames(s->units_struct);
    size_t placed = 0;
    for (unsigned f = 0; f < nf; f++)
        for (size_t i = placed; i < s->n; i++)
            if (fields[f] != NULL && strcmp(s->items[i].name, fields[f]) == 0) {
                ingest_mat_item tmp = s->items[i];
                memmove(&s->items[placed + 1], &s->items[placed],
                        (i - placed) * sizeof tmp);
                s->items[placed++] = tmp;
                break;
            }
}

static shimmy_status nested_scope(ingest_mat_reader *r, ingest_mat_scope *s,
                                  ingest_mat_item *it)
{
    matvar_t *v = it->var;
    unsigned nf = Mat_VarGetNumberOfFields(v);
    char *const *fields = Mat_VarGetStructFieldnames(v);
    if (nf == 0 || v->data == NULL)
        return SHIMMY_OK;
    ingest_mat_scope sub;
    memset(&sub, 0, sizeof sub);
    sub.parent = s;
    sub.depth = s->depth + 1;
    int k = snprintf(sub.prefix, sizeof sub.prefix, "%s%s.", s->prefix, it->name);
    if (k < 0 || (size_t)k >= sizeof sub.prefix)
        return ingest_mat_skip(r, it->name, NULL, "struct nested too deep");
    sub.items = calloc(nf, sizeof *sub.items);
    if (sub.items == NULL)
        return ingest_mat_nomem(r);
    for (unsigned f = 0; f < nf; f++) {
        matvar_t *fv = Mat_VarGetStructFieldByIndex(v, f, 0);
        if (fv == NULL || fields[f] == NULL)
            continue;
        sub.items[sub.n++] = (ingest_mat_item){.name = fields[f], .var = fv};
    }
    shimmy_status st = read_scope(r, &sub);
    free(sub.items);
    return st;
}

static shimmy_status read_item(ingest_mat_reader *r, ingest_mat_scope *s, ingest_mat_item *it)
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
        if (ingest_mat_is_channel_struct(v)) {
            for (size_t e = 0; e < numel; e++) {
                shimmy_status st = ingest_mat_struct_channel(r, s, it, e);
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
        return ingest_mat_skip(r, path, it->name, why);
    case MAT_C_CELL:
        if (s->names != NULL && ingest_mat_is_trial_cell(v))
            return ingest_mat_trial_channels(r, s, it);
        snprintf(why, sizeof why, "%s cell", dims);
        return ingest_mat_skip(r, path, it->name, why);
    default:
        break;
    }
    const char *reason = ingest_mat_skip_reason(v);
    if (reason != NULL) {
        if (strcmp(reason, "empty") == 0)
            return SHIMMY_OK;
        if (v->class_type == MAT_C_OPAQUE) /* no dimensions in the file */
            snprintf(why, sizeof why, "MATLAB %s", reason);
        else
            snprintf(why, sizeof why, "%s %s", dims, reason);
        return ingest_mat_skip(r, path, it->name, why);
    }
    if (numel <= 1)
        return SHIMMY_OK; /* scalars are settings, empties carry nothing */
    if (v->rank > 2) {
        snprintf(why, sizeof why, "%s %s, more than 2 dimensions", dims,
                 ingest_mat_class_name(v));
        return ingest_mat_skip(r, path, it->name, why);
    }
    if (ingest_mat_is_vector(v))
        return ingest_mat_vector_channel(r, s, it);
    return ingest_mat_matrix_channels(r, s, v, path, it->name, "", NULL, NULL);
}

static shimmy_status read_scope(ingest_mat_reader *r, ingest_mat_scope *s)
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

static shimmy_status set_detail(ingest_mat_reader *r, const ingest_mat_info *info)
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
        return ingest_mat_nomem(r);
    return SHIMMY_OK;
}

/* ingest_read_mat, or with req its range reading (range_internal.h). */
static shimmy_status read_mat(const char *path, const ingest_read_options *opt,
                              ingest_range_req *req, ingest_recording *rec, char *err,
                              size_t errlen)
{
    ingest_recording_release(rec);
    ingest_mat_oom = 0;
    ingest_mat_file f;
    shimmy_status st;
    if (req != NULL) {
        st = ingest_mat_file_open_lazy(path, &f, err, errlen);
    } else {
        st = ingest_mat_file_read(path, &f, err, errlen);
    }
    if (st != SHIMMY_OK)
        return st;
    ingest_mat_reader r = {.rec = rec, .opt = opt, .path = path, .err = err, .errlen = errlen,
                           .req = req, .file = &f};
    ingest_mat_scope top;
    memset(&top, 0, sizeof top);
    top.items = calloc(f.n ? f.n : 1, sizeof *top.items);
    if (top.items == NULL) {
        st = ingest_mat_nomem(&r);
    } else {
        for (size_t i = 0; i < f.n; i++)
            top.items[top.n++] = (ingest_mat_item){.name = f.vars[i]->name, .var = f.vars[i]};
        st = read_scope(&r, &top);
    }
    if (st == SHIMMY_OK && ingest_mat_oom)
        st = ingest_mat_nomem(&r);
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
    free(r.name_slots);
    free(r.source_text);
    ingest_mat_file_release(&f);
    if (st != SHIMMY_OK)
        ingest_recording_release(rec);
    return st;
}

shimmy_status ingest_read_mat(const char *path, const ingest_read_options *opt,
                              ingest_recording *rec, char *err, size_t errlen)
{
    return read_mat(path, opt, NULL, rec, err, errlen);
}

shimmy_status ingest_read_mat_range(const char *path, const ingest_read_options *opt,
                                    ingest_range_req *req, ingest_recording *rec, char *err,
                                    size_t errlen)
{
    char scratch[SHIMMY_ERRLEN];
    shimmy_status st = read_mat(path, opt, req, rec, scratch, sizeof scratch);
    if (st == SHIMMY_ERR_NOMEM) {
        /* the whole reading needs more: out of memory is the answer */
        ingest_range_req_release(req);
        return shimmy_errf(err, errlen, st, "%s", scratch);
    }
    if (st != SHIMMY_OK) {
        /* whatever else failed, the whole reading says it (or succeeds) */
        ingest_recording_release(rec);
        ingest_range_req_release(req);
        req->fallback = 1;
    }
    return SHIMMY_OK;
}
