/*
 * identify/segmented.h - the identification of a long recording in
 * segments, so that the working memory is that of a segment, not of the
 * record: `shimmy identify --segment S` and the screen worker.
 *
 * Contents: ident_segment_params (+ its parameter table), ident_segment_pad_s,
 * ident_segment_info, ident_analysis_run_segmented,
 * ident_segment_settings_json, ident_investigate_segmented.
 *
 * Method (ident_analysis_run_segmented):
 *  1. Plan. ingest_probe_span gives the record's span [t_first, t_last]
 *     (cut to --from/--to). Cores of segment_s seconds tile it from its
 *     start: [t0 + k S, t0 + (k + 1) S), the last one running to the end
 *     (it may be short: a record barely longer than one segment has a
 *     second core of a few seconds). Segment k loads
 *     [core_start - pad, core_end + pad] (clipped to the span) with
 *     ingest_load_range.
 * 1a. Quiet boundaries (quiet_boundaries, with the first pass of step 3):
 *     the yaw RMS of every second of the record is kept (usable samples;
 *     a second without any is quiet), and a boundary whose second has a
 *     yaw RMS at or above the spectral gate's min_amp_psi / (sqrt 2 K)
 *     (a window there could hold an oscillation) is moved to the quietest
 *     second within S/4 of it (inside the span, cores at least S/4): cores
 *     of 0.5 to 1.5 S, so that an event shorter than S/2 is never cut, and
 *     the axis re-runs (step 6) see it whole.
 *  2. Pad (ident_segment_pad_s), so that the motion in the core equals the
 *     whole record's within noise and every window starting in the core
 *     lies in the loaded range:
 *         pad = overlap + unreliable_s + window_max
 *     overlap = ident_motion_overlap_n / fs: the time in which the
 *     slowest pole of the high-pass (order N at f_hp) decays to 1e-12,
 *     ln(1e12) / (2 pi f_hp sin(pi / (2 N))) = 4.6 s at 2.5 Hz, order 4:
 *     the integration's start transient (and that of the end padding) is
 *     below 1e-12 of its size at the core; unreliable_s (0.1 s): the ends
 *     every integrated stretch has marked unreliable; window_max: one
 *     analysis window at the lowest frequency it can have, window_s when
 *     set, else window_cycles / band_lo (4 / 5 Hz = 0.8 s), so that the last
 *     window starting in the core ends inside the loaded range. 5.5 s at
 *     the defaults. The integration's linear detrend is taken over the
 *     segment, not the record: a different constant and slope of the
 *     acceleration, which the high-pass removes within the same overlap.
 *  3. Dominant frequency (first pass). The window length is window_cycles
 *     periods of f_dom, the peak of the Welch spectrum of the whole
 *     record's yaw and lateral motion: every segment must use the same, so
 *     that the windows lie on one grid. The first pass computes each
 *     segment's motion (ident_motion_compute, no checks, no fits), adds
 *     the Welch periodograms of its core (frames on the record's frame
 *     grid, each signal's sum of squares kept apart) and normalises each
 *     signal by its RMS over the record at the end: the spectrum of
 *     ident_char_analyse up to the frames that straddle a core boundary
 *     and each segment's own mean (removed by the frames' detrend). Skipped
 *     when f_dom_hz is given.
 *  4. Second pass. Each segment is analysed by ident_analysis_run with
 *     chr.f_dom_hz = f_dom (plausibility checks, roll bound and axis
 *     re-runs as for a whole record), its load start put on the window grid
 *     of segment 0 (whole hops from the record's first motion sample), and
 *     the windows whose start lies in its core are kept, with each window's
 *     peak |psi| and |y_c| (for the events' peaks); then the segment is
 *     released. A segment whose analysis fails for its data (no valid
 *     stretch of motion: a gap, a dropout longer than the segment) gets
 *     its windows of the grid as unusable rows (reasons lateral_invalid +
 *     yaw_invalid + nonfinite, no fitted numbers, no speed) and a note; when every segment
 *     fails, the first segment's error is returned. Out of memory always
 *     fails.
 *  5. The recording's result from the merged windows: the counts, the
 *     spectral gate's bound, the events (char_find_events), their verdicts
 *     and the recording's (char_judge), the event peaks (the largest of
 *     the windows' peaks, the first in time on ties) and the decay rule of
 *     ident_char_analyse, as for a whole record. So the characteristics
 *     table has the rows and columns of the whole analysis, and an event
 *     split by a segment boundary is one event, judged once.
 *  6. Plausibility: one finding per check and channel: the highest level
 *     over the segments wins (error > warning > note; the first segment's
 *     sentence among equals), with "(segment k of n, from T s; in m of n
 *     segments)" appended to a warning or error, and to a note that not
 *     every segment has. The roll
 *     bound is recomputed for the recording's decisive event. Axis
 *     sensitivity: each re-run's verdict over the record is the first of
 *     shimmy > other > forced > damped > none among its segments (the rule
 *     of the recording's verdict), eta and xi from the segment that gave
 *     it, ok when it ran in every analysed segment; the sentences are those
 *     of a whole record. Approximated: a re-run judges each segment on its
 *     own, so an event that a boundary still cuts (one longer than S/2,
 *     or with quiet_boundaries 0 or a given f_dom, where step 1a does not
 *     run) and that runs more than pad past it on both sides is seen in
 *     two parts by the re-runs (the main analysis merges it).
 *  7. Also per segment and approximated: the clipping and plateau checks
 *     of the motion (their channel range and median are the segment's),
 *     the strut-load a's nominal value (the median of the segments'
 *     medians; each window and event uses its own a as for a whole record),
 *     the motion's counts in the settings (valid stretches and bridged
 *     gaps summed over the segments, the worst condition number). Notes
 *     are kept once each (sentences the same up to their numbers: the
 *     first segment's).
 * Memory: one segment's recording, motion and re-run at a time, plus the
 * record's window table (about 0.4 kB per hop, 15 MB for an hour at 10.6 Hz
 * against the segment's ~100 MB). ingest_load_range and
 * ingest_probe_span read only the range where the format allows it; where
 * they load the whole file and crop it, the peak is the whole recording's.
 */
#ifndef SHIMMY_IDENTIFY_SEGMENTED_H
#define SHIMMY_IDENTIFY_SEGMENTED_H

#include <stddef.h>

#include "common/common.h"
#include "common/params.h"
#include "identify/analysis.h"
#include "identify/investigation.h"

#define IDENT_SEGMENT_DEFAULT_S 300.0 /* s: see ident_segment_params */
/* automatic: a recording file smaller than this is analysed whole without
 * probing its span (its whole analysis stays below ~250 MB) */
#define IDENT_SEGMENT_AUTO_MIN_BYTES ((long long)64 * 1024 * 1024)

typedef struct ident_segment_params {
    double segment_s; /* core length (s): 0 = the whole record at once; NAN
                         (default) = automatic: whole when the record is
                         shorter than 2 x IDENT_SEGMENT_DEFAULT_S (or its
                         file below IDENT_SEGMENT_AUTO_MIN_BYTES), else
                         segments of IDENT_SEGMENT_DEFAULT_S; else at least
                         10 s (range in the table) */
    int quiet_boundaries; /* 1 (default): boundaries moved to quiet seconds
                             (step 1a); 0: at lo + k S (not a table row) */
} ident_segment_params;

void ident_segment_params_init(ident_segment_params *p);

/* Its row (key "segment_s", option --segment). */
extern const shimmy_param ident_segment_params_table[];
extern const size_t ident_segment_params_table_n;

/* The pad (s) at each side of a core for the analysis parameters p at the
 * motion rate fs (Hz): see step 2 above. */
double ident_segment_pad_s(const ident_analysis_params *p, double fs);

/* How a recording was processed (for the summary's settings). */
typedef struct ident_segment_info {
    int segmented;      /* 0: the whole record at once (the rest 0) */
    double segment_s;   /* core length (s) */
    double pad_s;       /* pad at each side (s) */
    size_t n_segments;  /* segments planned */
    size_t n_failed;    /* segments without an analysis (their windows
                           marked unusable) */
    size_t n_moved;     /* boundaries moved to a quiet second (step 1a) */
    size_t n_misaligned;/* segments whose motion did not start on the
                           window grid (windows kept, grid shifted) */
    double f_dom_hz;    /* the dominant frequency all segments used */
    int f_dom_pass;     /* 1: f_dom from the first pass, 0: given */
    double span_s[2];   /* the span analysed (s) */
} ident_segment_info;

void ident_segment_info_init(ident_segment_info *i);

/*
 * ident_analysis_run_file_range in segments (method above). input: a
 * recording (a motion file is analysed whole: its motion is already in
 * memory), gear_path its gear file, [from_s, to_s] the range (NAN: open).
 * gear, rec and out must be initialised; the caller releases them. When
 * the record is processed whole, rec holds it and out->motion its motion,
 * as ident_analysis_run_file_range leaves them; in segments rec stays
 * empty, gear is the gear file as read, and out->motion has no samples
 * (n = 0) but the settings and notes of the segments' motions. info may be
 * NULL. Errors: those of ident_analysis_run_file_range, each naming its
 * file; a bad segment_s (the table's message).
 */
shimmy_status ident_analysis_run_segmented(const char *input, const char *gear_path,
                                           double from_s, double to_s,
                                           const ident_analysis_params *p,
                                           const ident_segment_params *sp, ingest_gear *gear,
                                           ingest_recording *rec, ident_analysis *out,
                                           ident_segment_info *info, char *err,
                                           size_t errlen);

/* Adds settings.segments {segmented, segment_s, pad_s, n_segments,
 * n_failed, n_boundaries_moved, f_dom_from} to a summary. Returns 0, -1 when out of
 * memory or when the summary has no settings. */
struct json_t;
int ident_segment_settings_json(struct json_t *summary, const ident_segment_info *info);

/*
 * ident_investigate in segments, for a screening without the report: the
 * gear file, the analysis (ident_analysis_run_segmented, whole when the
 * record is short) and the landing. In segments, out->rec and out->survey
 * stay empty (nothing needs them without the report) and the landing is
 * merged from the segments' cores: touchdown the first found, contacts in
 * order (one running across a boundary is one), spin-up the first of each
 * wheel. Errors as ident_investigate.
 */
shimmy_status ident_investigate_segmented(const char *rec_path, const char *gear_path,
                                          const ident_analysis_params *p,
                                          const ident_segment_params *sp,
                                          ident_investigation *out, ident_segment_info *info,
                                          char *err, size_t errlen);

#endif /* SHIMMY_IDENTIFY_SEGMENTED_H */
