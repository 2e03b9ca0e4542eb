/*
 * identify/investigation.h - the whole investigation of one landing as one
 * library call that writes nothing: recording + gear file -> everything the
 * outputs (report, summary, a comparison, a screening) need.
 *
 * Contents: ident_investigation (caller-owned: ident_investigation_init /
 * _release), ident_investigate, ident_investigation_summary_json.
 *
 * Steps of ident_investigate:
 *   1. ingest_load       gear file, recording read as it says, SI units
 *   2. ident_analysis_run  axle motion, characteristics, events, verdict
 *   3. ingest_survey     time bases and channel statistics (for the
 *                        report's channel table; sets the clipping flags
 *                        the report's raw-data figures shade)
 *   4. ident_landing_from_motion  touchdown, lift-off, wheel spin-up
 */
#ifndef SHIMMY_IDENTIFY_INVESTIGATION_H
#define SHIMMY_IDENTIFY_INVESTIGATION_H

#include <stddef.h>

#include "common/common.h"
#include "identify/analysis.h"
#include "identify/landing.h"
#include "ingest/ingest.h"
#include "ingest/survey.h"

struct json_t;

typedef struct ident_investigation {
    char *recording_path; /* as given (owned copy) */
    char *gear_path;      /* as given (owned copy) */
    char date[64];        /* of the analysis, "YYYY-MM-DD HH:MM UTC";
                             SOURCE_DATE_EPOCH (seconds) fixes it */
    ingest_gear gear;
    ingest_recording rec; /* in SI, with the clipping flags of step 3 */
    ident_analysis an;    /* motion, characteristics, verdict */
    ingest_survey_result survey;
    ident_landing_params landing_params; /* as used (defaults) */
    ident_landing landing;
    shimmy_provenance provenance; /* command line and input hashes: set by the
                                     caller after ident_investigate (which
                                     clears it); the summary and the report
                                     show it */
} ident_investigation;

void ident_investigation_init(ident_investigation *inv);
void ident_investigation_release(ident_investigation *inv);

/*
 * Runs steps 1-4 for the recording at rec_path with the gear file at
 * gear_path; p may be NULL (defaults of ident_analysis_params_init). out
 * must be initialised; it is released first. Nothing is written. Errors:
 * those of the steps, each naming its file first.
 */
shimmy_status ident_investigate(const char *rec_path, const char *gear_path,
                                const ident_analysis_params *p, ident_investigation *out,
                                char *err, size_t errlen);

/* As ident_investigate, on the recording's samples in [from_s, to_s] only
 * (s; NAN: open end; ingest_load_range). */
shimmy_status ident_investigate_range(const char *rec_path, const char *gear_path,
                                      double from_s, double to_s,
                                      const ident_analysis_params *p,
                                      ident_investigation *out, char *err, size_t errlen);

/* Adds "provenance" (command_line, version, build_commit, recording_sha256,
 * gear_sha256; null for a hash not taken) and "case" (the gear file's
 * [case] keys given, {} when none) to a summary object. Returns 0, or -1
 * when out of memory (a key may then be missing: drop root). */
int ident_provenance_json(struct json_t *root, const shimmy_provenance *pv,
                          const ingest_gear *gear);

/*
 * The summary of DESIGN.md section 7 (tests/schema/summary.schema.json):
 * ident_analysis_summary_json plus "landing" (events and their settings)
 * and "analysis_date". New reference (caller owns), NULL when out of memory.
 * The report adds the list of its files ("report").
 */
struct json_t *ident_investigation_summary_json(const ident_investigation *inv);

#endif /* SHIMMY_IDENTIFY_INVESTIGATION_H */
