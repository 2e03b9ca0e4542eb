/* range.c - reading a recording by range (range_internal.h): the steps of
 * ingest_read after a range reader, the indices of a range on a uniform
 * base. */
#include "ingest/range_internal.h"

#include <math.h>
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
