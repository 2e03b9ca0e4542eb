/*
 * range_internal.h - private interface of the range reading of a recording
 * (ingest_load_range, ingest_probe_span in ingest/survey.h) between
 * survey.c, read.c and the readers (mat_reader.c, mat_channels.c).
 *
 * A range reading gives exactly what the whole reading followed by
 * ingest_recording_crop gives, reading less: every time base is built (and
 * explicit times regularised, ingest_timebase_regularise) over the whole
 * file as the whole reading builds it, then only the rows of the range are
 * read of every channel. Where a file cannot be read so (a time base that
 * gaps, jitter or its range would change, indexed samples, any error) the
 * reader says so in fallback and the caller reads the file whole and crops,
 * so results and errors stay those of the whole reading.
 */
#ifndef SHIMMY_INGEST_RANGE_INTERNAL_H
#define SHIMMY_INGEST_RANGE_INTERNAL_H

#include <stddef.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>

#include "ingest/ingest.h"

/* A file as the caches below know it: device, inode, size, modification
 * and status-change times. valid only for a regular file whose status
 * changed at least 2 s before it was looked at: the status-change time
 * cannot be set back (the kernel sets it to the present on every change,
 * a changed modification time included), so a file changed after that
 * never has the same identity again, though file times have only the
 * kernel tick's resolution. */
typedef struct ingest_range_file {
    int valid;
    dev_t dev;
    ino_t ino;
    off_t size;
    struct timespec mtime, ctime;
} ingest_range_file;

void ingest_range_file_identify(const char *path, ingest_range_file *id);

/* A time base as the whole reading gives it (after regularising). */
typedef struct ingest_range_base {
    size_t n;                  /* samples */
    double t_first_s, t_last_s;/* times of the first and last (s) */
    double rate_hz;            /* nominal rate, 0 when indexed */
} ingest_range_base;

typedef struct ingest_range_req {
    double lo, hi;     /* the range: lo <= t <= hi (s), -INFINITY / INFINITY
                          for an open end; lo < hi */
    int probe;         /* 1: only the time bases are wanted: every channel
                          keeps at most its first 2 rows (so the gear file's
                          channels can be checked), bases stay whole in spans */
    ingest_range_file file; /* the file (set by ingest_read_range) */
    /* --- set by the reader --- */
    int fallback;      /* 1: read the file whole and crop instead */
    char **notes;      /* the notes regularising the bases gave, in base
                          order, for after the reader's own (owned) */
    size_t n_notes;
    ingest_range_base *spans; /* per time base of the recording (owned) */
    size_t n_spans;
} ingest_range_req;

/* Frees what the reader set (notes, spans) and clears those fields. */
void ingest_range_req_release(ingest_range_req *q);

/*
 * ingest_read (read.c) by range: the reader reads the rows of the range
 * (req->probe: the time bases), then the steps of ingest_read after a
 * reader, with the regularising notes in their place. SHIMMY_OK with
 * req->fallback = 1 (rec empty, err untouched) when the file cannot be
 * read by range; the only error is SHIMMY_ERR_NOMEM (the whole reading
 * would need more; any error of the file itself falls back, so that the
 * whole reading reports it).
 */
shimmy_status ingest_read_range(const char *path, const ingest_read_options *opt,
                                ingest_range_req *req, ingest_recording *rec, char *err,
                                size_t errlen);

/* The MAT reader by range (mat_reader.c): as ingest_read_mat, every
 * channel's rows of the range only. Sets req->fallback as above. */
shimmy_status ingest_read_mat_range(const char *path, const ingest_read_options *opt,
                                    ingest_range_req *req, ingest_recording *rec, char *err,
                                    size_t errlen);

/*
 * Time bases kept between range readings of the same file in a process (a
 * segmented analysis reads one file once per segment): a time vector's
 * base as regularised over the whole file, whether it is uniform on the
 * file's rows (so ranges can be read by rows), its whole span and the notes
 * regularising gave, by file identity (valid ones only), variable path and
 * length. The last 8 are kept. ingest_range_cache_find fills out (owned:
 * ingest_range_cached_release) and returns 1 when found; put copies.
 */
typedef struct ingest_range_cached {
    ingest_timebase tb;      /* t_s NULL, source owned */
    int uniform;
    ingest_range_base whole;
    char **notes;            /* owned */
    size_t n_notes;
} ingest_range_cached;

int ingest_range_cache_find(const ingest_range_file *id, const char *var, size_t n,
                            ingest_range_cached *out);
void ingest_range_cache_put(const ingest_range_file *id, const char *var, size_t n,
                            const ingest_timebase *tb, int uniform,
                            const ingest_range_base *whole, char *const *notes,
                            size_t n_notes);
void ingest_range_cached_release(ingest_range_cached *c);
/* Number of bases found by ingest_range_cache_find so far (for the tests). */
size_t ingest_range_cache_hits(void);

/* First and one-past-last sample index of a uniform base (n samples at
 * rate_hz from t0_s) with lo <= t <= hi, by ingest_recording_crop's rule
 * (t_i = t0_s + (double)i / rate_hz compared as it compares). */
void ingest_range_indices(size_t n, double rate_hz, double t0_s, double lo, double hi,
                          size_t *i0, size_t *i1);

#endif /* SHIMMY_INGEST_RANGE_INTERNAL_H */
