/* write.c - writes a scenario's three files: the recording (CSV or MAT),
 * its gear file and its truth file, each atomically; when one fails, those
 * this call already wrote are removed (no recording without its gear or
 * truth file is left). */
#include "testdata/testdata.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

shimmy_status testdata_write(const testdata_scenario *scn, const char *path,
                             ingest_format format, char *err, size_t errlen)
{
    if (format != INGEST_FORMAT_CSV && format != INGEST_FORMAT_MAT_V5 &&
        format != INGEST_FORMAT_MAT_V73)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "%s: recordings are written as CSV, MAT v5 or MAT v7.3", path);
    char *gear_path = testdata_companion_path(path, ".gear");
    char *truth_path = testdata_companion_path(path, ".truth.json");
    ingest_recording rec;
    ingest_gear gear;
    ingest_recording_init(&rec);
    ingest_gear_init(&gear);
    shimmy_status st = SHIMMY_OK;
    if (gear_path == NULL || truth_path == NULL)
        st = shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    if (st == SHIMMY_OK)
        st = testdata_generate(scn, &rec, &gear, err, errlen);
    if (st == SHIMMY_OK)
        st = format == INGEST_FORMAT_CSV ? ingest_write_csv(&rec, path, err, errlen)
                                         : ingest_write_mat(&rec, path, format, err, errlen);
    int written = st == SHIMMY_OK; /* files of this call in place */
    if (st == SHIMMY_OK)
        st = ingest_gear_write(&gear, gear_path, err, errlen);
    written += st == SHIMMY_OK;
    if (st == SHIMMY_OK) {
        const char *slash = strrchr(path, '/');
        st = testdata_truth_write(scn, slash ? slash + 1 : path, truth_path, err, errlen);
    }
    if (st != SHIMMY_OK) {
        if (written >= 2)
            remove(gear_path);
        if (written >= 1)
            remove(path);
    }
    ingest_recording_release(&rec);
    ingest_gear_release(&gear);
    free(gear_path);
    free(truth_path);
    return st;
}
