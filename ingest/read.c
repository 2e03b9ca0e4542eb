/* read.c - chooses the reader for a recording file by content, then name. */
#include "ingest/ingest.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

/* MAT v5/v7 header: 116 bytes of text starting "MATLAB 5.0 MAT-file";
 * v7.3 files are HDF5 with a 512-byte user block carrying the same text and
 * the HDF5 signature at offset 512. v4 files have no signature (a 20-byte
 * header of five int32), so they are recognised by the extension. */
static int looks_like_mat(const unsigned char *head, size_t n)
{
    static const char mat5[] = "MATLAB 5.0 MAT-file";
    static const char mat73[] = "MATLAB 7.3 MAT-file";
    return (n >= sizeof mat5 - 1 && memcmp(head, mat5, sizeof mat5 - 1) == 0) ||
           (n >= sizeof mat73 - 1 && memcmp(head, mat73, sizeof mat73 - 1) == 0);
}

static int has_extension(const char *path, const char *ext)
{
    size_t n = strlen(path), e = strlen(ext);
    return n > e && strcasecmp(path + n - e, ext) == 0;
}

shimmy_status ingest_read(const char *path, const ingest_read_options *opt,
                          ingest_recording *rec, char *err, size_t errlen)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot open: %s", path,
                           strerror(errno));
    unsigned char head[128];
    size_t n = fread(head, 1, sizeof head, fp);
    fclose(fp);
    ingest_read_options o;
    if (opt != NULL)
        o = *opt;
    else
        ingest_read_options_init(&o);
    int mat = looks_like_mat(head, n) || has_extension(path, ".mat");
    /* A CSV file with a given rate is still read with its time column, if it
     * has one, so that the two are compared (ingest_apply_rate). */
    double rate = 0.0;
    if (!mat && o.rate_hz > 0.0 && o.time_name == NULL) {
        rate = o.rate_hz;
        o.rate_hz = 0.0;
    }
    shimmy_status st = mat ? ingest_read_mat(path, &o, rec, err, errlen)
                           : ingest_read_csv(path, &o, rec, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    st = ingest_recording_regularise(rec, err, errlen);
    if (st == SHIMMY_OK)
        st = ingest_check_time_unit(rec, path, err, errlen);
    if (st == SHIMMY_OK && rate > 0.0)
        st = ingest_apply_rate(rec, rate, o.start_s, err, errlen);
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(err, errlen, "%s", path);
        ingest_recording_release(rec);
    }
    return st;
}
