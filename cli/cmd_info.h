/* cmd_info.h - what `shimmy info` gathers, shared by its text and JSON
 * output (private to cli/). */
#ifndef SHIMMY_CMD_INFO_H
#define SHIMMY_CMD_INFO_H

#include "identify/identify.h"
#include "ingest/ingest.h"

typedef struct info_channel {
    ingest_channel_stats st;         /* samples, rate, mean, RMS, clipping */
    const ingest_gear_channel *gear; /* its gear entry, or NULL */
} info_channel;

typedef struct info_data {
    const char *path;
    ingest_recording rec;
    int have_gear;
    ingest_gear gear;
    ingest_clip_params clip_params;
    ingest_time_params time_params;
    ident_layout_params layout_params;
    ingest_time_result *time;  /* one per time base */
    info_channel *channels;    /* one per channel */
    int have_layout[2];        /* by ident_layout_kind */
    ident_layout layout[2];
    ident_plaus plaus;         /* plausibility checks (with a gear file) */
} info_data;

/* Writes the JSON document of `shimmy info --json` to stdout. Returns 0 on
 * success, -1 (message printed) on failure. */
int cli_info_print_json(const info_data *d);

#endif
