/*
 * ingest/survey.h - what every command that analyses a recording starts
 * with: load (gear file, recording read as the gear file says, converted to
 * SI) and survey (time-base check and per-channel statistics, the table of
 * `shimmy info` and of the report's channel list).
 *
 * Contents: ingest_load, ingest_survey_result (caller-owned:
 * ingest_survey_init / _release), ingest_survey.
 */
#ifndef SHIMMY_INGEST_SURVEY_H
#define SHIMMY_INGEST_SURVEY_H

#include <stddef.h>

#include "common/common.h"
#include "ingest/ingest.h"

/*
 * Reads the gear file (gear_path; NULL: none, the recording is read as it
 * is), then the recording with the gear file's read options (time channel
 * or rate) through ingest_read_recording (the parts of `[recording] files`,
 * channels with `file =`), then applies the gear file (its channels exist,
 * units to SI). Every command that analyses a recording loads it here.
 * gear and rec must be initialised; the caller releases them (also on
 * failure). Errors are those of ingest_gear_read, ingest_read and
 * ingest_gear_apply, each naming its file first.
 */
shimmy_status ingest_load(const char *rec_path, const char *gear_path, ingest_gear *gear,
                          ingest_recording *rec, char *err, size_t errlen);

/*
 * ingest_load, then ingest_recording_crop to [from_s, to_s] (s; NAN: open
 * end) when either end is given: the result is exactly that, bit for bit
 * (samples, time bases with their fitted rate, start, resolution and
 * residual fields, notes, events, units and conversions), and so are the
 * errors (a load error first, then from >= to, a range that leaves fewer
 * than 2 samples of a time base, indexed samples). What is read is less
 * where the format allows (range.c and README.md, "Reading a time range"):
 * a MAT-file (v4, v5, v7 compressed, v7.3 as matio reads it) is read by
 * rows: the time base is built over the whole file (a time vector read
 * whole and regularised as ingest_load regularises it), then only the rows
 * of the range of every channel variable are read, so memory is the time
 * vector plus the range, not the record; the regularised time base is kept
 * for later ranges of the same unchanged file in the process (range.c), so
 * those read their rows only. Read whole and then cropped (the
 * same result, the whole file's memory): CSV and text, standard input,
 * v7.3 files of the HDF5 reader (h5py, hdf5storage), `[recording] files`
 * and channels with `file =`, time bases that the regularising changes
 * (gaps filled, jitter kept), and files with errors.
 */
shimmy_status ingest_load_range(const char *rec_path, const char *gear_path, double from_s,
                                double to_s, ingest_gear *gear, ingest_recording *rec,
                                char *err, size_t errlen);

/* What a recording spans, known before its channels are read (the plan of
 * a segmented analysis): the time base with the most samples. */
typedef struct ingest_span {
    double t_first_s, t_last_s; /* times of its first and last sample (s) */
    double rate_hz;             /* its nominal rate (Hz), 0 when indexed */
    size_t n_samples;           /* its sample count */
} ingest_span;

/*
 * The span of the recording that ingest_load(rec_path, gear_path) would
 * load, in the times ingest_load gives them (the gear file's time channel
 * or rate applied, explicit times regularised): that of its time base with
 * the most samples (the first of equals), exactly as computed from the
 * loaded recording (t_last_s = t0 + (n - 1) / rate for a uniform base, the
 * last time for kept explicit times, n - 1 for indexed samples). For a
 * MAT-file read by rows (ingest_load_range) only the time vector and 2 rows
 * of every channel are read (the gear file is applied to those, so a
 * channel it names and the file lacks fails as in ingest_load); other files
 * are loaded and released. Errors are those of ingest_load, and "no
 * samples" for a recording without time bases.
 */
shimmy_status ingest_probe_span(const char *rec_path, const char *gear_path, ingest_span *out,
                                char *err, size_t errlen);

/* The survey of a recording: one time result per time base, one statistics
 * record per channel (arrays owned). */
typedef struct ingest_survey_result {
    size_t n_timebases, n_channels;
    ingest_time_result *time;       /* [n_timebases] */
    ingest_channel_stats *stats;    /* [n_channels] */
    ingest_time_params time_params; /* as used */
    ingest_clip_params clip_params; /* as used */
} ingest_survey_result;

void ingest_survey_init(ingest_survey_result *s);
void ingest_survey_release(ingest_survey_result *s);

/*
 * Checks every time base (ingest_check_timebase with tp) and computes every
 * channel's statistics (ingest_channel_stats_compute with cp, which also
 * sets the channels' clipping flags: rec is modified there and only there).
 * tp, cp may be NULL (defaults). out must be initialised; it is released
 * first. Errors name the recording's file first.
 */
shimmy_status ingest_survey(ingest_recording *rec, const ingest_time_params *tp,
                            const ingest_clip_params *cp, ingest_survey_result *out, char *err,
                            size_t errlen);

#endif /* SHIMMY_INGEST_SURVEY_H */
