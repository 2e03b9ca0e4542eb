/* load.c - the read-gear, read-recording, apply-gear sequence every analysis
 * command starts with. */
#include <math.h>

#include "cli/cli.h"

shimmy_status cli_load_recording(const char *rec_path, const char *gear_path,
                                 ingest_gear *gear, ingest_recording *rec, char *err,
                                 size_t errlen)
{
    shimmy_status st = ingest_gear_read(gear_path, gear, err, errlen);
    if (st == SHIMMY_OK) {
        ingest_read_options opt;
        ingest_gear_read_options(gear, &opt);
        st = ingest_read(rec_path, &opt, rec, err, errlen);
    }
    if (st == SHIMMY_OK)
        st = ingest_gear_apply(gear, rec, err, errlen);
    return st;
}

shimmy_status cli_load_recording_range(const char *rec_path, const char *gear_path,
                                       double from_s, double to_s, ingest_gear *gear,
                                       ingest_recording *rec, char *err, size_t errlen)
{
    shimmy_status st = cli_load_recording(rec_path, gear_path, gear, rec, err, errlen);
    if (st == SHIMMY_OK && (!isnan(from_s) || !isnan(to_s)))
        st = ingest_recording_crop(rec, from_s, to_s, err, errlen);
    return st;
}
