/* mat_reader.c - placeholder until the MAT reader lands. */
#include "ingest/ingest.h"

shimmy_status ingest_read_mat(const char *path, const ingest_read_options *opt,
                              ingest_recording *rec, char *err, size_t errlen)
{
    (void)opt;
    (void)rec;
    return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                       "%s: the MAT reader is not built yet", path);
}

shimmy_status ingest_write_mat(const ingest_recording *rec, const char *path,
                               ingest_format version, char *err, size_t errlen)
{
    (void)rec;
    (void)version;
    return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                       "%s: the MAT writer is not built yet", path);
}
