/* csv_reader.c - placeholder until the CSV reader lands. */
#include "ingest/ingest.h"

shimmy_status ingest_read_csv(const char *path, const ingest_read_options *opt,
                              ingest_recording *rec, char *err, size_t errlen)
{
    (void)opt;
    (void)rec;
    return shimmy_errf(err, errlen, SHIMMY_ERR_UNSUPPORTED,
                       "%s: the CSV reader is not built yet", path);
}
