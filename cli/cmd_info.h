/* cmd_info.h - what `shimmy info` gathers, shared by its text and JSON
 * output (private to cli/). */
#ifndef SHIMMY_CMD_INFO_H
#define SHIMMY_CMD_INFO_H

#include "identify/identify.h"
#include "ingest/ingest.h"
#include "ingest/survey.h"

typedef struct info_channel {
    const ingest_channel_stats *st;  /* samples, rate, mean, RMS, clipping (in survey) */
    const ingest_gear_channel *gear; /* its gear entry, or NULL */
} info_channel;

typedef struct info_data {
    const char *path;
    ingest_recording rec;
    int have_gear;
    ingest_gear gear;
    ident_layout_params layout_params;
    ingest_survey_result survey; /* time bases, channel statistics */
    info_channel *channels;    /* one per channel */
    int have_layout[2];        /* by ident_layout_kind */
    ident_layout layout[2];
    ident_plaus plaus;         /* plausibility checks (with a gear file) */
    size_t analysis_events;    /* with a gear file: events of the identification
                                  run as a check (default settings) */
    char analysis_verdict[32]; /* and its verdict */
    char analysis_error[SHIMMY_ERRLEN]; /* why it refused ("" when it ran) */
    ident_analysis_params analysis_params; /* of that run: identify's defaults, or
                                              --reference, --highpass, ... as given */
    int analysis_given;        /* 1: an analysis option was given */
} info_data;

/* Writes the JSON document of `shimmy info --json` to stdout. Returns 0 on
 * success, -1 (message printed) on failure. */
int cli_info_print_json(const info_data *d);

#endif
