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
    if (looks_like_mat(head, n) || has_extension(path, ".mat"))
        return ingest_read_mat(path, opt, rec, err, errlen);
    return ingest_read_csv(path, opt, rec, err, errlen);
}
