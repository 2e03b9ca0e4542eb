/*
 * mat_writer.c - a recording as a MAT-file, v5 (uncompressed, what MATLAB
 * calls -v6) or v7.3 (HDF5), laid out as an engineer would in MATLAB and
 * read back by ingest_read_mat to the same names, units, samples and times.
 *
 * LAYOUT
 *  a) One time base, channel names that are MATLAB identifiers (a letter,
 *     then letters, digits or _, at most 63; not time, t or another time
 *     name of the reader, nor units or source):
 *       time    n x 1 double, s (omitted when the samples are only indexed)
 *       NAME    n x 1 double per channel, in the channel's unit
 *       units   1 x 1 struct, one char field per channel (its unit, '' when
 *               none), in channel order (the order v7.3 readers restore)
 *       source  char: "shimmy VERSION" and the recording's source file
 *     so that plot(time, ACC_X) and units.ACC_X work as expected.
 *  b) One time base, at least two channels, and some name that cannot be a
 *     variable ("ACC-X", "a b"):
 *       time, data (n x k double, one column per channel), names (k x 1
 *       cellstr), units (k x 1 cellstr), source.
 *  c) Several time bases (channels at different rates), or a single channel
 *     whose name cannot be a variable: one struct per channel,
 *       VAR.data (n x 1), VAR.time (n x 1, s; omitted when indexed),
 *       VAR.unit (char), VAR.name (char, only when VAR is not the name:
 *       VAR is then ch_<k>, k = channel number);
 *     plus units (1 x 1 struct keyed by VAR, channel order) and source.
 * NaN samples are written as NaN. Every channel needs at least 2 samples
 * (a 1 x 1 value reads back as a setting, not a channel).
 * Written to a temporary file beside path, then renamed over it.
 */
#include "ingest/mat_internal.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct writer {
    mat_t *mat;
    const char *path;
    char *err;
    size_t errlen;
    size_t n_written; /* variables written (checked on commit) */
} writer;

shimmy_status ingest_mat_commit(const char *tmp_path, const char *path,
                                size_t expected_vars, char *err, size_t errlen)
{
    ingest_mat_info info;
    char why[SHIMMY_ERRLEN];
    shimmy_status st = ingest_mat_check(tmp_path, &info, why, sizeof why);
    if (st == SHIMMY_OK && expected_vars > 0 && info.format != INGEST_FORMAT_MAT_V73 &&
        info.n_vars != expected_vars) {
        snprintf(why, sizeof why, "%zu of %zu variables in the file", info.n_vars,
                 expected_vars);
        st = SHIMMY_ERR_IO;
    }
    ingest_mat_info_release(&info);
    if (st != SHIMMY_OK) {
        remove(tmp_path);
        /* why names the temporary file: keep only what follows its name */
        size_t n = strlen(tmp_path);
        const char *msg = strncmp(why, tmp_path, n) == 0 && why[n] == ':' ? why + n + 2 : why;
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO,
                           "%s: write failed (the disk may be full): the written file does "
                           "not read back: %s", path, msg);
    }
    return shimmy_commit_temp(tmp_path, path, err, errlen);
}

static int valid_identifier(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n > 63 || !isalpha((unsigned char)s[0]))
        return 0;
    for (size_t i = 1; i < n; i++)
        if (!isalnum((unsigned char)s[i]) && s[i] != '_')
            return 0;
    return 1;
}

static int reserved(const char *s)
{
    return ingest_mat_is_time_key(s) || strcmp(s, "units") == 0 ||
           strcmp(s, "source") == 0;
}

static shimmy_status write_failed(writer *w, const char *name)
{
    const char *msg = ingest_mat_log_message(1);
    return shimmy_errf(w->err, w->errlen, SHIMMY_ERR_IO,
                       "%s: write failed at variable '%s'%s%s", w->path, name,
                       msg ? ": " : "", msg ? msg : "");
}

/* Writes v (and frees it). */
static shimmy_status put(writer *w, matvar_t *v, const char *name)
{
    if (v == NULL)
        return shimmy_errf(w->err, w->errlen, SHIMMY_ERR_NOMEM,
                           "%s: out of memory for variable '%s'", w->path, name);
    int rc = Mat_VarWrite(w->mat, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    w->n_written++;
    return rc == 0 ? SHIMMY_OK : write_failed(w, name);
}

/* A 1 x L char array (UTF-16 code units, as MATLAB writes text). */
static matvar_t *char_var(const char *name, const char *text)
{
    size_t n = 0;
    unsigned short *u = ingest_mat_utf16_from_utf8(text, &n);
    if (u == NULL)
        return NULL;
    size_t dims[2] = {n ? 1 : 0, n};
    matvar_t *v = Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT16, 2, dims, n ? u : NULL, 0);
    free(u);
    return v;
}

/* An n x 1 double column that points at x (not copied, not freed). */
static matvar_t *column_var(const char *name, const double *x, size_t n)
{
    size_t dims[2] = {n, 1};
    return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, (void *)x,
                         MAT_F_DONT_COPY_DATA);
}

/* The time of base tb as an owned array (NULL with *none = 1 when indexed). */
static double *times_of(const ingest_recording *rec, size_t tb, int *none)
{
    const ingest_timebase *b = &rec->timebases[tb];
    *none = b->t_s == NULL && !(b->rate_hz > 0.0);
    if (*none)
        return NULL;
    double *t = malloc((b->n ? b->n : 1) * sizeof *t);
    if (t == NULL)
        return NULL;
    ingest_channel probe = {.timebase = tb};
    for (size_t i = 0; i < b->n; i++)
        t[i] = ingest_channel_time(rec, &probe, i); /* the reader's exact values */
    return t;
}

static shimmy_status put_time(writer *w, const ingest_recording *rec, size_t tb)
{
    int none;
    double *t = times_of(rec, tb, &none);
    if (none)
        return SHIMMY_OK;
    if (t == NULL)
        return shimmy_errf(w->err, w->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", w->path);
    shimmy_status st = put(w, column_var("time", t, rec->timebases[tb].n), "time");
    free(t);
    return st;
}

/* units: 1 x 1 struct with one char field per channel variable (vars is
 * NULL-terminated). */
static shimmy_status put_units_struct(writer *w, const ingest_recording *rec,
                                      char **vars)
{
    size_t dims[2] = {1, 1};
    matvar_t *s = Mat_VarCreateStruct2("units", 2, dims, (const char *const *)vars);
    if (s == NULL)
        return put(w, NULL, "units");
    for (size_t i = 0; i < rec->n_channels; i++) {
        matvar_t *u = char_var(vars[i], rec->channels[i].unit);
        if (u == NULL || Mat_VarSetStructFieldByIndex(s, i, 0, u) != NULL) {
            Mat_VarFree(u);
            Mat_VarFree(s);
            return put(w, NULL, "units");
        }
    }
    return put(w, s, "units");
}

static matvar_t *cellstr_var(const char *name, const ingest_recording *rec, int units)
{
    size_t dims[2] = {rec->n_channels, 1};
    matvar_t *c = Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, NULL, 0);
    for (size_t i = 0; c != NULL && i < rec->n_channels; i++) {
        const ingest_channel *ch = &rec->channels[i];
        matvar_t *e = char_var(NULL, units ? ch->unit : ch->name);
        if (e == NULL || Mat_VarSetCell(c, (int)i, e) != NULL) {
            Mat_VarFree(e);
            Mat_VarFree(c);
            return NULL;
        }
    }
    return c;
}

/* Layout b: one n x k matrix with names and units lists. */
static shimmy_status put_matrix(writer *w, const ingest_recording *rec)
{
    size_t n = rec->timebases[0].n, k = rec->n_channels;
    double *data = malloc(n * k * sizeof *data);
    if (data == NULL)
        return shimmy_errf(w->err, w->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", w->path);
    for (size_t j = 0; j < k; j++)
        memcpy(data + j * n, rec->channels[j].samples, n * sizeof *data);
    size_t dims[2] = {n, k};
    shimmy_status st = put(w, Mat_VarCreate("data", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data,
                                            MAT_F_DONT_COPY_DATA), "data");
    free(data);
    if (st == SHIMMY_OK)
        st = put(w, cellstr_var("names", rec, 0), "names");
    if (st == SHIMMY_OK)
        st = put(w, cellstr_var("units", rec, 1), "units");
    return st;
}

/* Layout c: the struct of channel i, variable var. */
static shimmy_status put_channel_struct(writer *w, const ingest_recording *rec, size_t i,
                                        const char *var)
{
    const ingest_channel *ch = &rec->channels[i];
    size_t n = ingest_channel_length(rec, ch);
    int none, named = strcmp(var, ch->name) != 0;
    double *t = times_of(rec, ch->timebase, &none);
    if (t == NULL && !none)
        return shimmy_errf(w->err, w->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", w->path);
    const char *fields[5] = {"data", "unit", NULL, NULL, NULL}; /* NULL-terminated */
    unsigned nf = 2;
    if (!none)
        fields[nf++] = "time";
    if (named)
        fields[nf++] = "name";
    size_t dims[2] = {1, 1};
    matvar_t *s = Mat_VarCreateStruct2(var, 2, dims, fields);
    matvar_t *parts[4] = {column_var("data", ch->samples, n), char_var("unit", ch->unit),
                          none ? NULL : column_var("time", t, n),
                          named ? char_var("name", ch->name) : NULL};
    int ok = s != NULL;
    for (unsigned f = 0, p = 0; f < 4; f++) {
        if (parts[f] == NULL && (f < 2 || (f == 2 && !none) || (f == 3 && named)))
            ok = 0;
        if (parts[f] == NULL)
            continue;
        if (ok && Mat_VarSetStructFieldByIndex(s, p, 0, parts[f]) == NULL)
            p++;
        else {
            ok = 0;
            Mat_VarFree(parts[f]);
        }
    }
    shimmy_status st;
    if (!ok) {
        Mat_VarFree(s);
        st = put(w, NULL, var);
    } else {
        st = put(w, s, var);
    }
    free(t);
    return st;
}

static shimmy_status write_layout(writer *w, const ingest_recording *rec)
{
    size_t k = rec->n_channels;
    int one_base = 1, identifiers = 1;
    for (size_t i = 0; i < k; i++) {
        const ingest_channel *ch = &rec->channels[i];
        one_base &= ch->timebase == rec->channels[0].timebase;
        identifiers &= valid_identifier(ch->name) && !reserved(ch->name) &&
                       ingest_find_channel(rec, ch->name) == ch;
    }
    /* Variable names: the channel's own, or ch_<k> (layout c). */
    char **vars = calloc(k + 1, sizeof *vars); /* NULL-terminated */
    if (vars == NULL)
        return shimmy_errf(w->err, w->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory", w->path);
    shimmy_status st = SHIMMY_OK;
    for (size_t i = 0; i < k && st == SHIMMY_OK; i++) {
        const char *name = rec->channels[i].name;
        int own = valid_identifier(name) && !reserved(name) &&
                  strncmp(name, "ch_", 3) != 0 && ingest_find_channel(rec, name) ==
                  &rec->channels[i];
        char buf[32];
        snprintf(buf, sizeof buf, "ch_%zu", i + 1);
        vars[i] = shimmy_strdup(own ? name : buf);
        if (vars[i] == NULL)
            st = shimmy_errf(w->err, w->errlen, SHIMMY_ERR_NOMEM, "%s: out of memory",
                             w->path);
    }
    if (st == SHIMMY_OK && one_base && identifiers) { /* a */
        st = put_time(w, rec, rec->channels[0].timebase);
        for (size_t i = 0; i < k && st == SHIMMY_OK; i++) {
            const ingest_channel *ch = &rec->channels[i];
            st = put(w, column_var(ch->name, ch->samples, ingest_channel_length(rec, ch)),
                     ch->name);
        }
        if (st == SHIMMY_OK)
            st = put_units_struct(w, rec, vars);
    } else if (st == SHIMMY_OK && one_base && k >= 2) { /* b */
        st = put_time(w, rec, rec->channels[0].timebase);
        if (st == SHIMMY_OK)
            st = put_matrix(w, rec);
    } else if (st == SHIMMY_OK) { /* c */
        for (size_t i = 0; i < k && st == SHIMMY_OK; i++)
            st = put_channel_struct(w, rec, i, vars[i]);
        if (st == SHIMMY_OK)
            st = put_units_struct(w, rec, vars);
    }
    ingest_mat_free_strings(vars, k);
    return st;
}

static shimmy_status put_source(writer *w, const ingest_recording *rec)
{
    char text[1024];
    if (rec->source_path != NULL)
        snprintf(text, sizeof text, "shimmy %s from %s (%s)", SHIMMY_VERSION,
                 rec->source_path, ingest_format_name(rec->format));
    else
        snprintf(text, sizeof text, "shimmy %s", SHIMMY_VERSION);
    return put(w, char_var("source", text), "source");
}

shimmy_status ingest_write_mat(const ingest_recording *rec, const char *path,
                               ingest_format version, char *err, size_t errlen)
{
    if (version != INGEST_FORMAT_MAT_V5 && version != INGEST_FORMAT_MAT_V73)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: MAT files are written as v5 or v7.3, not %s", path,
                           ingest_format_name(version));
    if (rec->n_channels == 0)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "%s: the recording has no "
                           "channels to write", path);
    for (size_t i = 0; i < rec->n_channels; i++) {
        size_t n = ingest_channel_length(rec, &rec->channels[i]);
        if (n < 2)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "%s: channel '%s' has %zu sample(s); a MAT recording needs "
                               "at least 2 per channel", path, rec->channels[i].name, n);
    }
    char *tmp = NULL;
    shimmy_status tst = shimmy_temp_path(path, &tmp, err, errlen);
    if (tst != SHIMMY_OK)
        return tst;
    ingest_mat_log_begin();
    /* The header text MATLAB shows. It is given for both versions, so that
     * matio does not put the creation date in (same data, same bytes); the
     * v7.3 one keeps the HDF5 schema line MATLAB writes there. */
    const char *header = version == INGEST_FORMAT_MAT_V5
                             ? "MATLAB 5.0 MAT-file, written by shimmy " SHIMMY_VERSION
                             : "MATLAB 7.3 MAT-file, written by shimmy " SHIMMY_VERSION
                               ", HDF5 schema 1.00 .";
    writer w = {.path = path, .err = err, .errlen = errlen};
    w.mat = Mat_CreateVer(tmp, header,
                          version == INGEST_FORMAT_MAT_V5 ? MAT_FT_MAT5 : MAT_FT_MAT73);
    shimmy_status st;
    if (w.mat == NULL) {
        const char *msg = ingest_mat_log_message(1);
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot create MAT-file%s%s", path,
                         msg ? ": " : "", msg ? msg : "");
    } else {
        st = write_layout(&w, rec);
        if (st == SHIMMY_OK)
            st = put_source(&w, rec);
        if (Mat_Close(w.mat) != 0 && st == SHIMMY_OK)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot finish writing", path);
        const char *msg = ingest_mat_log_message(0); /* HDF5 reports failed writes */
        if (st == SHIMMY_OK && msg != NULL)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: write failed: %s", path, msg);
    }
    if (st == SHIMMY_OK)
        st = ingest_mat_commit(tmp, path, w.n_written, err, errlen);
    else
        remove(tmp);
    free(tmp);
    return st;
}
