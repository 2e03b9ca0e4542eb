/*
 * identify/analysis.h - the whole identification in one call: recording ->
 * motion -> characteristics and verdict, with the tyre parameters from the
 * gear file (or the strut load), and its JSON summary.
 *
 * Contents: ident_analysis_params, ident_analysis (caller-owned:
 * ident_analysis_init / _release), ident_analysis_run (from a recording),
 * ident_analysis_run_motion (from a motion file), ident_analysis_summary_json.
 */
#ifndef SHIMMY_IDENTIFY_ANALYSIS_H
#define SHIMMY_IDENTIFY_ANALYSIS_H

#include <stddef.h>

#include "common/common.h"
#include "identify/characteristics.h"
#include "identify/motion.h"
#include "identify/plausible.h"
#include "ingest/ingest.h"

/*
 * The whole identification in one call, as `shimmy identify` and `shimmy
 * analyse` run it: recording (converted by ingest_gear_apply) -> axle motion
 * (ident_motion_compute) -> characteristics, events, energy judgement and
 * verdict (ident_char_analyse), with the tyre parameters taken from the gear
 * file: a = [tyre] half_contact_length (required: the W = 0 circles are in
 * units of a); sigma = relaxation_length and t_p = pneumatic_trail, which
 * default to 3a and 0.5a, the values thesis section 6.1 assumes (figure
 * 2.15), with a note saying so.
 * Tyre load: without half_contact_length, a comes per sample from the strut
 * load (section "tyre load") when the gear file has the tyre data and the
 * piston area, and the motion has the strut pressure (recordings only) or
 * the strut deflection with the eq. 5.1 constants; pressure first. The
 * nominal a (settings) is the median over the record; sigma and t_p given
 * as multiples of a (or defaulted) follow each window's a, in metres they
 * stay. With both, the gear file's a is used and the strut load's a noted.
 */

/* Motion JSON-ready settings: every motion setting plus "notes" (new
 * reference, caller owns; NULL when out of memory). */
struct json_t *ident_motion_settings_json(const ident_motion *m);

typedef struct ident_analysis_params {
    ident_motion_params motion;  /* defaults of ident_motion_params_init */
    ident_char_params chr;       /* defaults of ident_char_params_init; its
                                    tyre a, sigma, t_p are filled from the
                                    gear file where NAN */
    ident_plaus_params plaus;    /* plausibility checks (ident_plaus_params_init) */
    int checks;                  /* 1 (default): run the plausibility checks and
                                    the axis sensitivity; 0: none */
} ident_analysis_params;

void ident_analysis_params_init(ident_analysis_params *p);

#define IDENT_ANALYSIS_MAX_NOTES 8

/* An event of the recording itself (a marker column's label,
 * ingest_event), on the motion's time axis. */
typedef struct ident_mark {
    char label[64];   /* as written (cut at 63 bytes) */
    char source[64];  /* the column it came from */
    double t_s;       /* time (s), the axis of the motion and the windows */
    char clock[40];   /* its wall-clock time (ingest_timebase_clock), "" for
                         relative times */
} ident_mark;

/* Caller-owned result (ident_analysis_init / ident_analysis_release). */
typedef struct ident_analysis {
    ident_plaus plaus;           /* plausibility checks, roll bound, axis
                                    sensitivity (empty with checks = 0) */
    int from_motion_file;        /* 1: motion read from a file, not computed */
    ident_motion motion;         /* the axle motion analysed */
    ident_char_params params;    /* characteristics parameters as used */
    ident_char_result result;    /* windows, events, verdict */
    size_t n_notes;              /* what was assumed (tyre defaults) */
    char notes[IDENT_ANALYSIS_MAX_NOTES][IDENT_MOTION_TEXT];
    /* tyre load */
    char a_source[IDENT_MOTION_TEXT]; /* where a came from: "gear file",
                                         "parameters", or "strut load: ..." */
    double *a_m;                 /* motion.n values: a per sample (m) when from
                                    the strut load, else NULL (owned) */
    size_t n_marks;              /* the recording's own events (marker labels),
                                    in time order (summary: recording_events) */
    ident_mark *marks;           /* owned array */
} ident_analysis;

void ident_analysis_init(ident_analysis *a);
void ident_analysis_release(ident_analysis *a);

/*
 * Motion from the recording, then the characteristics. rec must have been
 * converted with ingest_gear_apply(gear, rec). p may be NULL (defaults).
 * out must be initialised; it is released first. Errors: those of
 * ident_motion_compute and ident_char_analyse, a gear file without
 * [tyre] half_contact_length (nor the strut load data), and a gear file with neither a ground_speed
 * nor a wheel_speed channel (no wavelength, no energy judgement).
 * Threads: with the checks, the axis-sensitivity re-runs run on
 * p->plaus.threads threads, the first beside this analysis' own
 * characteristics (ident_plaus_axis_start/_finish), which run on
 * p->chr.threads; the filters on p->motion.threads. No result depends on
 * any of them; all three 1: everything on the caller's thread.
 */
shimmy_status ident_analysis_run(const ingest_recording *rec, const ingest_gear *gear,
                                 const ident_analysis_params *p, ident_analysis *out,
                                 char *err, size_t errlen);

/*
 * ident_analysis_run with the motion computed by ident_motion_compute_reuse
 * (the same result): reuse may be NULL. With p->checks, p->plaus.axis_sensitivity
 * and p->plaus.axis_reuse, ident_analysis_run fills one for its axis-
 * sensitivity re-runs, which pass it here (checks off).
 */
shimmy_status ident_analysis_run_reuse(const ingest_recording *rec, const ingest_gear *gear,
                                       const ident_analysis_params *p,
                                       ident_motion_reuse *reuse, ident_analysis *out,
                                       char *err, size_t errlen);

/*
 * The characteristics of a motion already in out->motion (read from a motion
 * file with ident_motion_read into out->motion); sets from_motion_file.
 */
shimmy_status ident_analysis_run_motion(const ingest_gear *gear,
                                        const ident_analysis_params *p,
                                        ident_analysis *out, char *err, size_t errlen);

/*
 * The analysis of a file as `identify` and `compare` run it: a motion file
 * (ident_motion_file_detect) is read and characterised
 * (ident_analysis_run_motion), a recording is loaded (ingest_load: gear
 * file, recording, SI) and analysed (ident_analysis_run). gear, rec and out
 * must be initialised; the caller releases them (rec stays empty for a
 * motion file). Every message names its file first: the gear file for its
 * faults, the recording or motion file for those of the data.
 */
shimmy_status ident_analysis_run_file(const char *input, const char *gear_path,
                                      const ident_analysis_params *p, ingest_gear *gear,
                                      ingest_recording *rec, ident_analysis *out, char *err,
                                      size_t errlen);

/* As ident_analysis_run_file, on the recording's samples in [from_s, to_s]
 * only (s; NAN: open end; ingest_load_range). A range with a motion file is
 * an error (SHIMMY_ERR_INVALID, naming the file): write the motion of the
 * range with `shimmy motion --from T --to T`. */
shimmy_status ident_analysis_run_file_range(const char *input, const char *gear_path,
                                            double from_s, double to_s,
                                            const ident_analysis_params *p, ingest_gear *gear,
                                            ingest_recording *rec, ident_analysis *out,
                                            char *err, size_t errlen);

/*
 * The JSON summary of DESIGN.md section 7 (schema
 * tests/schema/summary.schema.json): ident_char_summary_json plus
 * "recording" (input path), "input_kind" ("recording" | "motion"), "gear"
 * (gear-file path), "notes", settings.motion, and
 * settings.characteristics.tyre.a_source (tyre load). New reference (caller
 * owns), NULL when out of memory.
 */
struct json_t *ident_analysis_summary_json(const ident_analysis *a, const char *input_path,
                                           const char *gear_path);

#endif /* SHIMMY_IDENTIFY_ANALYSIS_H */
