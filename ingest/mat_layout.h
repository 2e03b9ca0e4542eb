/*
 * mat_layout.h - private interface between mat_reader.c (scopes, the entry
 * point) and mat_channels.c (channels and time bases) of the MAT recording
 * reader. The layout rules are documented at the top of mat_reader.c.
 */
#ifndef SHIMMY_INGEST_MAT_LAYOUT_H
#define SHIMMY_INGEST_MAT_LAYOUT_H

#include "ingest/mat_internal.h"
#include "ingest/range_internal.h"

/* Names (compared without regard to case) of rules 1, 3, 4 and 5;
 * NULL-terminated. */
extern const char *const ingest_mat_time_keys[];
extern const char *const ingest_mat_rate_keys[];
extern const char *const ingest_mat_start_keys[];
extern const char *const ingest_mat_name_keys[];
extern const char *const ingest_mat_unit_keys[];
extern const char *const ingest_mat_data_keys[];
extern const char *const ingest_mat_chname_keys[];

/* 1 when name is one of keys (case-insensitive). */
int ingest_mat_key_is(const char *name, const char *const *keys);

/* A variable or field of a scope (the file's top level, or a 1x1 struct). */
typedef struct ingest_mat_item {
    const char *name;
    matvar_t *var;
    int used;
} ingest_mat_item;

typedef struct ingest_mat_scope {
    const struct ingest_mat_scope *parent;
    int depth;
    char prefix[256];        /* "" at top level, "rec." for the fields of rec */
    ingest_mat_item *items;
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
} ingest_mat_scope;

typedef struct ingest_mat_base_key {
    const matvar_t *time; /* explicit time vector, or NULL */
    double rate, start;   /* uniform when rate > 0; index when both NULL/0 */
    size_t n;
    size_t index;
    size_t w0, wn;        /* range reading: the rows of the file kept */
} ingest_mat_base_key;

typedef struct ingest_mat_reader {
    ingest_recording *rec;
    const ingest_read_options *opt;
    const char *path;
    char *err;
    size_t errlen;
    int time_name_found;
    int index_noted;
    char *source_text;
    ingest_mat_base_key *bases;
    size_t n_bases;
    size_t *name_slots; /* open-addressing index of rec's channel names:
                           channel index + 1, 0 = free (owned) */
    size_t name_cap;    /* slots, a power of two > 2 x channels */
    ingest_range_req *req;  /* range reading (range_internal.h), or NULL: whole */
    ingest_mat_file *file;  /* the file, for its lazy variables (range reading) */
} ingest_mat_reader;

/* The base a channel of n samples goes on: an explicit time vector, a
 * uniform rate, or indices. */
typedef struct ingest_mat_base_req {
    matvar_t *time;
    const char *time_name;
    double rate, start;
    const char *rate_source;
    int found;
} ingest_mat_base_req;

shimmy_status ingest_mat_nomem(ingest_mat_reader *r);

/* A variable that is not read: a note on the recording, or an error when
 * the gear file uses chname (may be NULL) as a channel. */
shimmy_status ingest_mat_skip(ingest_mat_reader *r, const char *path, const char *chname,
                              const char *why);

/* 1 with *x when v is a finite numeric scalar. */
int ingest_mat_finite_scalar(const matvar_t *v, double *x);
/* A cell whose elements are all numeric matrices or vectors (trials). */
int ingest_mat_is_trial_cell(const matvar_t *v);
/* A struct (array) with a numeric vector field named like data (rule 5). */
int ingest_mat_is_channel_struct(matvar_t *v);

/* Rule 2: the numeric vector it of scope s as a channel. */
shimmy_status ingest_mat_vector_channel(ingest_mat_reader *r, ingest_mat_scope *s,
                                        ingest_mat_item *it);
/* Rule 3: the channels of matrix m (path for messages, base for generated
 * names, suffix appended to every name); time_override: a trial's own time
 * vector (named time_name), or NULL. */
shimmy_status ingest_mat_matrix_channels(ingest_mat_reader *r, ingest_mat_scope *s,
                                         matvar_t *m, const char *path, const char *base,
                                         const char *suffix, matvar_t *time_override,
                                         const char *time_name);
/* Rule 3: a cell of trials (FieldTrip `trial`) with the scope's names. */
shimmy_status ingest_mat_trial_channels(ingest_mat_reader *r, ingest_mat_scope *s,
                                        ingest_mat_item *it);
/* Rule 5: element e of the channel struct (array) it. */
shimmy_status ingest_mat_struct_channel(ingest_mat_reader *r, ingest_mat_scope *s,
                                        ingest_mat_item *it, size_t e);

#endif /* SHIMMY_INGEST_MAT_LAYOUT_H */
