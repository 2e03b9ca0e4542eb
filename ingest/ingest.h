/*
 * ingest.h - the recording model, the readers and writers of recordings
 * (CSV, MAT v4/v5/v7/v7.3), the gear file, unit conversion and validation.
 *
 * A recording is a set of channels. Each channel has a name, the unit as
 * written in the file, the unit its samples are in now (SI once converted),
 * its samples as double, and a time base (uniform rate and start, or explicit
 * times). Channels may have different time bases (rates). NaN marks a missing
 * sample. The source file and format are kept for the report.
 *
 * Ownership: an ingest_recording owns every pointer inside it; initialise it
 * with ingest_recording_init and free it with ingest_recording_release.
 * Functions taking `char *err, size_t errlen` fill err on failure (common.h).
 */
#ifndef SHIMMY_INGEST_H
#define SHIMMY_INGEST_H

#include <stddef.h>

#include "common/common.h"
#include "common/params.h"

/* ---------------------------------------------------------------- model -- */

/* A time base shared by one or more channels. */
typedef struct ingest_timebase {
    size_t n;        /* number of samples */
    double rate_hz;  /* nominal sample rate (Hz), > 0; for explicit times the
                        rate estimated from the median interval; 0 when unknown
                        (no time column and no rate given: samples are indexed) */
    double t0_s;     /* time of the first sample (s) */
    double *t_s;     /* explicit sample times (s), n entries, owned; NULL when
                        the base is uniform by construction: t_i = t0_s + i / rate_hz */
    char *source;    /* where the time came from: the time column's or variable's
                        name, "rate" (given rate), or "index" (none); owned */
    /* --- how explicit times were judged (ingest_timebase_regularise; all 0
       when the base was given uniform) --- */
    int fitted;           /* 1: rate_hz and t0_s are the least-squares fit of
                             the file's times against the sample index */
    double res_quantum_s; /* printed resolution of the time column: the unit
                             of its last printed decimal (s), 0 = exact binary
                             values (MAT); set by the reader */
    int res_digits;       /* significant digits printed (%.9g: 9), 0 = no
                             limit; the resolution of a time t is then
                             max(res_quantum_s, res_unit_s 10^(e - res_digits + 1))
                             with e the decimal exponent of t / res_unit_s */
    double res_unit_s;    /* seconds per unit of the column as printed (ms:
                             1e-3); 0 taken as 1 */
    double resolution_s;  /* the coarsest resolution over the samples (s) */
    double residual_s;    /* largest |t_i - fitted grid time| (s) */
    double residual_rms_s;/* RMS of those residuals (s) */
    size_t n_gaps;        /* gaps (missing rows, clock jumps) found in the times */
    size_t n_inserted;    /* missing rows inserted as NaN samples at the gaps */
    double first_gap_s;   /* time of the last sample before the first gap (NAN: none) */
    double largest_gap_s; /* longest interval at a gap (s) (0: none) */
    int jittered;         /* 1: residuals above the resolution and above
                             INGEST_JITTER_TOL of an interval: t_s kept, not
                             uniform (the analysis refuses it) */
    int unit_assumed;     /* 1: the time column had no unit and seconds were
                             assumed (ingest_check_time_unit judges that) */
    int origin;           /* INGEST_ORIGIN_*: what t = 0 is */
    double origin_s;      /* the absolute time of t = 0 on the origin's
                             scale: Unix time (s), seconds after midnight, or
                             seconds after 1 January 00:00; 0 for relative */
} ingest_timebase;

/* Time origins (ingest_timebase.origin). */
enum {
    INGEST_ORIGIN_RELATIVE = 0, /* seconds from an arbitrary start */
    INGEST_ORIGIN_UNIX,         /* t + origin_s is Unix time (UTC) */
    INGEST_ORIGIN_TIME_OF_DAY,  /* t + origin_s is seconds after midnight (no date) */
    INGEST_ORIGIN_DAY_OF_YEAR   /* IRIG: t + origin_s is seconds after 1 January
                                   00:00 of an unnamed year */
};

/* Residuals of explicit times beyond their printed resolution up to this
 * fraction of a sample interval are accepted as uniform (with a note). */
#define INGEST_JITTER_TOL 0.01

/* Per-sample flags (ingest_channel.flags). */
enum {
    INGEST_FLAG_MISSING = 1u, /* NaN in the file (empty cell, NaN/NA/NULL token) */
    INGEST_FLAG_CLIPPED = 2u  /* part of a run stuck at the channel's extreme */
};

typedef struct ingest_channel {
    char *name;          /* as in the file (owned, never NULL) */
    char *unit_file;     /* unit text found in the file, "" when none (owned) */
    char *unit;          /* unit of samples[] now: SI after conversion, else a
                            copy of unit_file (owned) */
    int converted;       /* 1 once samples[] are in SI (unit is an SI unit) */
    double *samples;     /* timebase's n values (owned); NaN = missing */
    size_t timebase;     /* index into ingest_recording.timebases */
    size_t nan_count;    /* number of NaN samples as read */
    unsigned char *flags;/* per-sample INGEST_FLAG_* bits, or NULL when none
                            have been computed (owned) */
} ingest_channel;

typedef enum ingest_format {
    INGEST_FORMAT_UNKNOWN = 0,
    INGEST_FORMAT_CSV,
    INGEST_FORMAT_MAT_V4,
    INGEST_FORMAT_MAT_V5,   /* v5/v6/v7 (v7 = v5 with compression) */
    INGEST_FORMAT_MAT_V73   /* HDF5 */
} ingest_format;

/* An event of the recording itself: a label of a marker column (`0`, later
 * `TD`) at the time of its row. */
typedef struct ingest_event {
    char *label;           /* the label as written (owned) */
    char *source;          /* the column it came from (owned) */
    size_t timebase;       /* the time base its time is on (for the origin) */
    double t_s;            /* its time on that base's axis (s) */
    size_t line;           /* line in the file (0: unknown) */
} ingest_event;

/* One file of a recording assembled from several (ingest_read_recording). */
typedef struct ingest_part {
    char *path;            /* the file as opened: gear file's folder + name (owned) */
    ingest_format format;
    char *channels;        /* NULL: a part of the whole recording ([recording]
                              files); else the channels taken from it (`file =`),
                              ", "-separated (owned) */
    size_t n;              /* samples per channel in the file */
    double rate_hz;        /* its sample rate (Hz; 0: no time) */
    double t_first_s;      /* its first and last sample on the recording's */
    double t_last_s;       /* time axis (s) */
    size_t rows_before;    /* missing rows (NaN) inserted between the previous
                              part and this one */
} ingest_part;

typedef struct ingest_recording {
    char *source_path;        /* file the recording was read from (owned) */
    ingest_format format;
    char *format_detail;      /* e.g. "CSV, ';' delimiter, decimal comma" (owned) */
    size_t n_channels;
    ingest_channel *channels; /* owned array */
    size_t n_timebases;
    ingest_timebase *timebases; /* owned array */
    size_t n_notes;
    char **notes;             /* things the reader skipped or repaired, one
                                 sentence each ("column 'Status' is text:
                                 skipped"); owned */
    int notes_lost;           /* 1 when a note could not be stored (out of
                                 memory): ingest_read, ingest_read_recording
                                 and ingest_load then fail with
                                 SHIMMY_ERR_NOMEM (a reading must not look
                                 cleaner than it was) */
    size_t n_events;          /* labels of marker columns, in time order */
    ingest_event *events;     /* owned array */
    size_t n_parts;           /* files it was assembled from (0: one file,
                                 source_path); parts[0] is source_path */
    ingest_part *parts;       /* owned array */
} ingest_recording;

void ingest_recording_init(ingest_recording *rec);
void ingest_recording_release(ingest_recording *rec);

/* Short name of a format ("csv", "mat-v4", "mat-v5", "mat-v7.3"). */
const char *ingest_format_name(ingest_format format);

/*
 * Adds a time base; takes ownership of t_s (may be NULL for uniform).
 * On success *index_out is its index. On failure t_s is freed.
 */
shimmy_status ingest_recording_add_timebase(ingest_recording *rec, size_t n,
                                            double rate_hz, double t0_s,
                                            double *t_s, const char *source,
                                            size_t *index_out, char *err,
                                            size_t errlen);

/*
 * Adds a channel on time base `timebase` (which must exist; the channel has
 * that base's n samples). Takes ownership of `samples` (malloc'ed, n values),
 * also on failure (then it is freed). unit_file may be NULL (= "").
 * nan_count is computed here.
 */
shimmy_status ingest_recording_add_channel(ingest_recording *rec, const char *name,
                                           const char *unit_file, double *samples,
                                           size_t timebase, char *err,
                                           size_t errlen);

/* Appends a note (printf-style). Out of memory sets rec->notes_lost (the
 * readers and ingest_load then fail with SHIMMY_ERR_NOMEM). */
void ingest_recording_note(ingest_recording *rec, const char *fmt, ...)
    SHIMMY_PRINTF(2, 3);

/* Adds an event (label: len bytes, at most 200 kept) at time t_s of base
 * timebase, kept in time order. Errors: out of memory. */
shimmy_status ingest_recording_add_event(ingest_recording *rec, const char *label, size_t len,
                                         const char *source, size_t timebase, double t_s,
                                         size_t line, char *err, size_t errlen);

/* The channel with exactly this name, or NULL. */
ingest_channel *ingest_find_channel(const ingest_recording *rec, const char *name);

/* Restricts rec to from_s <= t <= to_s (s; NAN: open end), in place: every
 * time base and its channels' samples and flags (ingest/crop.c). Errors
 * (SHIMMY_ERR_INVALID, naming the range): from >= to, a time base left with
 * fewer than 2 samples (its span given), an indexed time base. */
shimmy_status ingest_recording_crop(ingest_recording *rec, double from_s, double to_s,
                                    char *err, size_t errlen);

/* Time of sample i of channel ch (s). */
double ingest_channel_time(const ingest_recording *rec, const ingest_channel *ch,
                           size_t i);

/* Number of samples of a channel (its time base's n). */
size_t ingest_channel_length(const ingest_recording *rec, const ingest_channel *ch);

/*
 * Makes the explicit times of base b uniform where they are (timebase.c
 * documents the method): rate and start by least squares of t against the
 * sample index, segments at gaps placed on one grid with the missing rows
 * inserted as NaN in every channel on the base, residuals judged against the
 * printed resolution (res_quantum_s, res_digits). Sets the judging fields of
 * the base; a uniform result frees t_s. Jitter beyond the tolerance leaves
 * t_s and sets jittered (noted). Bases without t_s, with fewer than 3 samples
 * or with decreasing or non-finite times are left (ingest_check_timebase
 * reports those). Errors: out of memory, a gap that would need more than 4x
 * the rows read (+ 4 Mi).
 */
shimmy_status ingest_timebase_regularise(ingest_recording *rec, size_t b, char *err,
                                         size_t errlen);
/*
 * The median of the n - 1 intervals t[i+1] - t[i] of n times: the
 * ((n - 1) / 2)-th smallest (0-based), the value shimmy_select_kth gives on
 * a copy of them (a zero's sign aside), found by radix selection on their
 * bit patterns in 4 passes over t instead of a copy: a time base of N
 * samples needs no second N doubles. The intervals must not be NaN (finite
 * times). NAN when n < 2; *oom = 1 (and NAN) when the 512 KiB histogram
 * cannot be allocated.
 */
double ingest_median_interval(const double *t, size_t n, int *oom);

/* ingest_timebase_regularise on every base. */
shimmy_status ingest_recording_regularise(ingest_recording *rec, char *err, size_t errlen);

/*
 * A [recording] rate for a recording read without it: indexed bases become
 * uniform at rate_hz from start_s; a base with (fitted) times must agree
 * with the rate within half a sample over its length, else an error naming
 * both rates (never silent); when it agrees the times are kept (noted).
 */
shimmy_status ingest_apply_rate(ingest_recording *rec, double rate_hz, double start_s,
                                char *err, size_t errlen);

/*
 * Time columns read as seconds for lack of a unit (unit_assumed): a rate
 * below 10 Hz or above 1 MHz is an error naming the likely unit (the first
 * of ms, us, ns giving 10 Hz to 1 MHz).
 */
shimmy_status ingest_check_time_unit(ingest_recording *rec, char *err, size_t errlen);

/* Wall-clock text of time t (s) of base tb: "2026-03-14T10:22:31.123Z"
 * (Unix origin, UTC), "075:10:22:33.516" (day of year), "10:22:31.123"
 * (time of day); "" for relative times. */
void ingest_timebase_clock(const ingest_timebase *tb, double t, char *buf, size_t len);

/* One sentence on a time base for reports and summaries: source, rate,
 * start, and for fitted times the resolution, residual and gaps. */
void ingest_timebase_describe(const ingest_timebase *tb, char *buf, size_t len);

/* ------------------------------------------------------------- readers -- */

typedef struct ingest_read_options {
    const char *time_name;  /* name of the time channel/variable (from the gear
                               file); NULL: detect ("time", "t", "Time [s]", ...) */
    double rate_hz;         /* > 0: the gear file gives a uniform rate instead
                               of a time channel; 0: not given */
    double start_s;         /* start time with rate_hz (s) */
    const char *const *used_names; /* channels the gear file uses: a text column
                               among them is an error, not a skipped note */
    size_t n_used_names;
    int threads;            /* worker threads for large files; 0 = all cores */
    /* Reader settings for what detection cannot know ([recording] keys of
     * the gear file; README.md, "Recording files"): */
    const char *encoding;   /* iconv name of the text's encoding ("latin1",
                               "windows-1252", "utf-16"); NULL: detect */
    char delimiter;         /* ',' ';' '\t' '|' or ' '; 0: detect */
    char decimal;           /* '.' or ','; 0: detect (',' with any delimiter
                               but ',') */
    size_t skip_lines;      /* lines before the header, skipped and kept as
                               notes; 0: detect a metadata block */
    const char *time_format;/* the time column's unit or form: s, ms, us, ns,
                               unix_s, unix_ms, unix_us, unix_ns, iso8601,
                               time_of_day, day_of_year; NULL: detect */
} ingest_read_options;

/* Defaults: detect the time channel, no rate, all cores. */
void ingest_read_options_init(ingest_read_options *opt);

/* Reads a recording, choosing the reader from the file's content (MAT header
 * or HDF5 signature) and then its extension. opt may be NULL (defaults).
 * rec must be initialised; on failure it is left empty (released). */
shimmy_status ingest_read(const char *path, const ingest_read_options *opt,
                          ingest_recording *rec, char *err, size_t errlen);
shimmy_status ingest_read_csv(const char *path, const ingest_read_options *opt,
                              ingest_recording *rec, char *err, size_t errlen);
/* MAT v4, v5/v6/v7 (compressed or not, either byte order) and v7.3 (HDF5),
 * as written by MATLAB, Octave and SciPy. Which variables are channels and
 * their time bases: the layout rules at the top of mat_reader.c (vectors +
 * time vector or rate; matrix + names; one struct per channel; a struct of
 * channels, FieldTrip data). opt->time_name, opt->rate_hz/start_s and
 * opt->used_names apply as documented above. Integer, single and logical
 * data convert to double; complex, sparse, cell, object and N-d variables
 * are skipped with a note (an error when opt->used_names names them).
 * Corrupt or truncated files fail with SHIMMY_ERR_FORMAT naming the file
 * and, where known, the variable; a file without channels fails with
 * SHIMMY_ERR_NOT_FOUND listing its variables. */
shimmy_status ingest_read_mat(const char *path, const ingest_read_options *opt,
                              ingest_recording *rec, char *err, size_t errlen);

/* ---------------------------------------------------------- CSV reader -- */
/*
 * ingest_read_csv detects the delimiter (, ; tab), line ends, a UTF-8
 * byte-order mark, '#' comment lines before the header, units in the header
 * ("name [unit]", "name (unit)") or in a second row, and the time column by
 * name; the rules are documented at the top of ingest/csv_reader.c. Numbers
 * convert to exactly the double strtod gives. Empty cells and NaN/NA/NULL
 * tokens are NaN; text columns are skipped with a note (an error for names in
 * opt->used_names). Errors name the file and line ("f.csv:12: column 3
 * ('ACC_Y'): 'abc' is not a number"). opt->threads workers (0: all cores)
 * share large files; memory is the decoded doubles plus 1 MiB per worker.
 * The path must name a regular file.
 */

/* ------------------------------------------------------------- writers -- */

/* CSV: a time column `time [s]` then `name [unit]` columns, values printed
 * with %.17g (they read back to the same doubles), NaN as empty cells.
 * Requires all channels on one time base. Written atomically. */
shimmy_status ingest_write_csv(const ingest_recording *rec, const char *path,
                               char *err, size_t errlen);

/* MAT v5 (uncompressed; version INGEST_FORMAT_MAT_V5) or v7.3 (HDF5;
 * INGEST_FORMAT_MAT_V73), readable by MATLAB, Octave, SciPy and
 * ingest_read_mat (same names, units, samples and times). Layout
 * (documented in mat_writer.c): a `time` column (s) and one double column
 * per channel, a struct `units` and a char `source`; a `data` matrix with
 * `names`/`units` cellstr when names are not MATLAB identifiers; one struct
 * {data, time, unit} per channel when channels have different time bases.
 * Every channel needs at least 2 samples. Written atomically. */
shimmy_status ingest_write_mat(const ingest_recording *rec, const char *path,
                               ingest_format version, char *err, size_t errlen);

/*
 * Finishes a MAT-file that matio wrote to tmp_path (from shimmy_temp_path)
 * for path: matio 1.5 ignores failed writes (a full disk leaves a short file
 * and a success status), so the file is checked to read back structurally
 * complete (ingest_mat_check: every variable whole; for v7.3 the HDF5
 * superblock's end of file within the file) and, for v4/v5 when
 * expected_vars > 0, to hold that many variables; then shimmy_commit_temp.
 * On failure tmp_path is removed and err names path ("m.mat: write failed
 * (the disk may be full): ...").
 */
shimmy_status ingest_mat_commit(const char *tmp_path, const char *path,
                                size_t expected_vars, char *err, size_t errlen);

/* ---------------------------------------------------------- gear file -- */
/*
 * The gear file (INI, DESIGN.md section 6; format in README.md, "The gear file")
 * describes the gear, the tyre and the channels the analysis uses.
 * Reading it (ingest_gear_read) checks its syntax and values; applying it to
 * a recording (ingest_gear_apply) checks the channels exist and converts
 * them to SI. The accelerometer-layout check is ident_layout_from_gear
 * (identify/layout.h), since identify/ builds the kinematics on it.
 */

typedef enum ingest_role {
    INGEST_ROLE_NONE = 0,
    INGEST_ROLE_ACCELERATION,
    INGEST_ROLE_DISPLACEMENT,
    INGEST_ROLE_ANGLE,
    INGEST_ROLE_GROUND_SPEED,
    INGEST_ROLE_WHEEL_SPEED,
    INGEST_ROLE_STRUT_DEFLECTION,
    INGEST_ROLE_STRUT_PRESSURE
} ingest_role;

/* "acceleration", ...; "none" for INGEST_ROLE_NONE. */
const char *ingest_role_name(ingest_role role);

/* The role named `name` (as in the gear file), or INGEST_ROLE_NONE. */
ingest_role ingest_role_from_name(const char *name);

/* The SI unit of a role's samples after conversion: "m/s^2" (acceleration),
 * "m" (displacement, strut_deflection), "rad" (angle), "m/s" (ground_speed),
 * "rad/s" (wheel_speed), "Pa" (strut_pressure); NULL for INGEST_ROLE_NONE. */
const char *ingest_role_si_unit(ingest_role role);

typedef struct ingest_gear_channel {
    char *name;            /* section name = channel name in the recording (owned) */
    ingest_role role;
    int has_position;
    double position_m[3];  /* x y z (m), gear frame: origin at the wheel-axle
                              centre, x forward, y left, z up (DESIGN.md 3) */
    int has_axis;
    double axis[3];        /* sensing direction, unit vector, gear frame */
    char *unit;            /* unit override, NULL when the file's unit is used (owned) */
    double scale;          /* calibration gain, raw -> unit; > 0, default 1 */
    double offset;         /* in the channel's unit; default 0 */
    unsigned line;         /* line of the [channel ...] header in the gear file
                              (0 when built in memory) */
    char *file;            /* `file =`: the channel is read from this file (as
                              written, relative to the gear file's folder) and
                              merged onto the recording's time grid
                              (ingest_read_recording); NULL: from the
                              recording itself (owned) */
    unsigned file_line;    /* line of `file =`, 0 when none */
} ingest_gear_channel;

/* Keys of the optional [case] section, in this order: aircraft, flight,
 * test_point, gear_position, case_number, analyst, reviewer, revision (free
 * text each). */
enum {
    INGEST_CASE_AIRCRAFT = 0, INGEST_CASE_FLIGHT, INGEST_CASE_TEST_POINT,
    INGEST_CASE_GEAR_POSITION, INGEST_CASE_CASE_NUMBER, INGEST_CASE_ANALYST,
    INGEST_CASE_REVIEWER, INGEST_CASE_REVISION, INGEST_CASE_N_KEYS
};
/* "aircraft", ... for key k (0..INGEST_CASE_N_KEYS-1); NULL out of range. */
const char *ingest_case_key_name(int k);
/* Its label for people: "Aircraft", "Flight", "Test point", "Gear position",
 * "Case number", "Analyst", "Reviewer", "Revision". */
const char *ingest_case_key_label(int k);

typedef struct ingest_gear {
    char *path;                 /* gear file path (owned), NULL when built in memory */
    char *time_channel;         /* [recording] time, NULL when rate is given or
                                   the reader should detect it (owned) */
    unsigned time_line;         /* line of the `time =` key, 0 when none */
    double rate_hz;             /* [recording] rate (Hz), 0 when a time channel is used */
    double start_s;             /* [recording] start (s), default 0 */
    /* [recording] reader settings (ingest_read_options has their meaning):
       skip_lines (0: detect), delimiter and decimal (0: detect), encoding
       and time_format (owned, NULL: detect) */
    size_t skip_lines;
    char delimiter, decimal;
    char *encoding;
    char *time_format;
    /* [recording] files: the parts of the recording in time order, as
       written (relative to the gear file's folder); n_files 0: the recording
       is the one file named on the command line (owned) */
    char **files;
    size_t n_files;
    unsigned files_line;        /* line of `files =`, 0 when none */
    double loaded_radius_m;     /* [gear] loaded_radius R (m), NAN when absent */
    double rolling_radius_m;    /* [gear] rolling_radius R_e (m), NAN when absent */
    double half_contact_length_m; /* [tyre] a (m), NAN when absent */
    double relaxation_length_m;   /* [tyre] sigma (m), NAN when absent */
    double pneumatic_trail_m;     /* [tyre] t_p (m), NAN when absent */
    /* --- tyre load: a from the strut load (README.md, "The gear file") --- */
    double relaxation_length_per_a; /* sigma given as k a ("3a"): k; NAN when
                                       given in m or absent. With a in the file
                                       relaxation_length_m = k a as well; without
                                       it (a from the strut load) that is NAN */
    double pneumatic_trail_per_a;   /* t_p likewise */
    double piston_area_m2;        /* [gear] piston_area A0 (m^2) > 0: strut force
                                     = gauge strut pressure x A0; NAN when absent */
    unsigned wheels_per_strut;    /* [gear] wheels_per_strut >= 1 sharing the strut
                                     load equally; default 1 */
    double precharge_pressure_pa; /* [gear] eq. 5.1 P0 (Pa, absolute) > 0, NAN absent */
    double initial_gas_volume_m3; /* [gear] eq. 5.1 V0 (m^3) > 0, NAN absent */
    double polytropic_exponent;   /* [gear] eq. 5.1 n, 1..2, NAN absent */
    double ambient_pressure_pa;   /* [gear] eq. 5.1 P_b (Pa) >= 0, NAN absent
                                     (the analysis then takes 101325 Pa) */
    double unloaded_radius_m;     /* [tyre] R0 (m) > 0, NAN absent */
    double vertical_stiffness_npm;/* [tyre] c_z (N/m) > 0: deflection = F_z / c_z
                                     (linear), NAN absent */
    /* --- end tyre load --- */
    /* [case]: who and what the investigation is about (issue 13), shown in
     * the report's title block and the summary; NULL when not given (owned) */
    char *case_info[INGEST_CASE_N_KEYS]; /* by INGEST_CASE_* */
    size_t n_channels;
    ingest_gear_channel *channels; /* owned array, in file order */
    const char **used_names;    /* n_channels names (array owned, the strings
                                   are channels[i].name), for the read options */
} ingest_gear;

void ingest_gear_init(ingest_gear *gear);
void ingest_gear_release(ingest_gear *gear);

/*
 * Adds a channel entry (for building a gear in memory, e.g. the synthetic
 * recording generator): role as given, no position/axis/unit, scale 1,
 * offset 0. Fill the other fields through the returned pointer, which stays
 * valid until the next add or the release. NULL (err filled) when the name is
 * empty, already used or memory runs out.
 */
ingest_gear_channel *ingest_gear_add_channel(ingest_gear *gear, const char *name,
                                             ingest_role role, char *err,
                                             size_t errlen);

/* The gear file's numeric [recording], [gear] and [tyre] keys as rows
 * (common/params.h) over ingest_gear: key as in the file
 * ("relaxation_length"), unit, valid range, help. ingest_gear_read checks
 * every such key against its row. */
extern const shimmy_param ingest_gear_params_table[];
extern const size_t ingest_gear_params_table_n;

/* Parses a gear file (INI). Unknown sections or keys, bad numbers, positions
 * or axes, roles without the position or axis they need, duplicates: errors
 * naming the file and line ("gear.ini:12: [channel X] axis: ..."). gear must
 * be initialised; on failure it is left released. */
shimmy_status ingest_gear_read(const char *path, ingest_gear *gear, char *err,
                               size_t errlen);

/* Writes a gear file that ingest_gear_read reads back identically (numbers as
 * %.17g, lengths in metres, axes as vectors or x|y|z|-x|-y|-z). Refuses names
 * or units that would not read back (comment characters after a blank,
 * leading/trailing blanks, line breaks). Written atomically. */
shimmy_status ingest_gear_write(const ingest_gear *gear, const char *path,
                                char *err, size_t errlen);

/*
 * Reads the recording that the gear file describes (gear NULL: rec_path as
 * it is, ingest_read): one file, or the parts of `[recording] files`
 * concatenated in time, plus the channels with `file =` merged onto the
 * recording's fastest time base (ingest/assemble.c documents the rules).
 * With `files`, rec_path must be one of the parts (as named on the command
 * line). rec->parts lists the files read when there are several. rec must be
 * initialised; on failure it is left released. Errors name the file and what
 * differs (channel, unit, rate, order, overlap, time ranges).
 */
shimmy_status ingest_read_recording(const char *rec_path, const ingest_gear *gear,
                                    ingest_recording *rec, char *err, size_t errlen);

/* Part i (< n_files) of [recording] files as a path: resolved against the
 * gear file's folder, as ingest_read_recording reads it (owned by the
 * caller; NULL when out of memory or i is out of range). */
char *ingest_gear_part_path(const ingest_gear *gear, size_t i);

/* The index of the part of [recording] files that path names (the same
 * name after resolving, or the same file), -1 when it is none of them (or
 * the gear file has no files =), -2 when out of memory. */
long ingest_gear_part_find(const ingest_gear *gear, const char *path);

/* One line on a part: "p2.csv (csv, 7680 samples, 1024 Hz, 17.5 to 25 s)",
 * and for `file =` parts the channels taken from it. */
void ingest_part_describe(const ingest_part *part, char *buf, size_t len);

/* Read options (time channel or rate, names used) for reading the recording
 * that this gear file describes. opt is initialised here; the returned
 * options point into gear (valid while gear is). */
void ingest_gear_read_options(const ingest_gear *gear, ingest_read_options *opt);

/*
 * Applies the gear file to a recording read with its options:
 *  - the time channel and every gear channel exist in the recording, else an
 *    error naming the gear-file line, the missing name, the available names
 *    and the closest match (edit distance, case-insensitive);
 *  - every gear channel has a unit (gear `unit =` or the file's) that fits
 *    its role (ingest_units_to_si);
 *  - then, for every gear channel: x_unit = scale * raw + offset, converted
 *    to SI; ch->unit becomes the role's SI unit and ch->converted = 1.
 * Everything is checked before any sample changes, so on failure rec is as
 * it was. Channels without a gear entry are left as read. Loads the UDUNITS-2
 * database once per call.
 */
shimmy_status ingest_gear_apply(const ingest_gear *gear, ingest_recording *rec,
                                char *err, size_t errlen);

/* The gear entry for a channel name, or NULL. */
const ingest_gear_channel *ingest_gear_find(const ingest_gear *gear, const char *name);

/* -------------------------------------------------------------- units -- */
/*
 * Unit conversion to SI with UDUNITS-2, in the context of a role.
 * An ingest_units is a loaded unit system (the UDUNITS-2 XML database);
 * create it once and use it for many conversions (not thread-safe: UDUNITS-2
 * is not). Creating it sets UDUNITS-2's process-wide message handler to
 * silence (errors come back through err instead).
 *
 * Context rules, beyond what UDUNITS-2 parses itself (kt, rpm, bar, psi, mm,
 * km/h, MPa, m/s^2, rad/s, degree, ...):
 *  - acceleration: `g`, `G`, `gn`, `g0` are standard gravity 9.80665 m/s^2
 *    (UDUNITS reads `g` as gram), `mg` is 1e-3 of it;
 *  - everywhere: `deg` is the arc degree, `rev` a revolution, `kn`/`kts`
 *    the knot;
 *  - wheel_speed: `Hz` and `rps` are revolutions per second (2 pi rad/s),
 *    `rpm` is 2 pi/60 rad/s; a bare `1/s` is refused (radians or
 *    revolutions? say rad/s or rpm);
 *  - angle and wheel_speed units must contain an angle (rad, degree,
 *    revolution): a dimensionless `1` or `counts` is refused;
 *  - whole-unit spellings of acquisition software, in any case and with or
 *    without dots (units.c, spellings[]): RPM, r/min, rps; PSI, psig, psia,
 *    barg, bara, kPag; kt, KTS, knots, KIAS, KCAS, KTAS, KEAS, KGS; mph,
 *    kph, km/hr; deg/s, dps; and for acceleration G, g's, g0, gn, mg,
 *    milli-g (gauge suffixes: ingest_units_gauge).
 */
typedef struct ingest_units ingest_units;

/* Loads the UDUNITS-2 database (UDUNITS2_XML_PATH or the installed one).
 * *out owned by the caller (ingest_units_destroy). */
shimmy_status ingest_units_create(ingest_units **out, char *err, size_t errlen);
void ingest_units_destroy(ingest_units *units);

/* 1 when the unit names gauge pressure (psig, barg, kPag), -1 absolute
 * (psia, bara, kPaa), 0 otherwise. */
int ingest_units_gauge(const char *unit);

/*
 * The affine map from `unit` to the role's SI unit: si = factor * x + offset.
 * role != INGEST_ROLE_NONE. Errors: empty unit, a unit UDUNITS-2 cannot
 * parse, a unit that does not fit the role (message names both units).
 */
shimmy_status ingest_units_to_si(const ingest_units *units, ingest_role role,
                                 const char *unit, double *factor, double *offset,
                                 char *err, size_t errlen);

/* ----------------------------------------------- clipping, time checks -- */

/* Parameters of the clipping check (ingest_check_clipping). */
typedef struct ingest_clip_params {
    size_t min_run;   /* shortest run of samples at the channel's extreme that
                         counts as clipping, >= 2; default 5 */
    double rel_tol;   /* a sample is "at the extreme" when within
                         rel_tol * (max - min) of it; in [0, 0.5); default 1e-6 */
} ingest_clip_params;

void ingest_clip_params_init(ingest_clip_params *p);

typedef struct ingest_clip_result {
    double min, max;       /* over finite samples (NAN when none) */
    size_t n_runs;         /* runs at min or max of >= min_run samples */
    size_t n_samples;      /* samples flagged clipped: every sample at an
                              extreme that has such a run (shorter runs at
                              that extreme included) */
    size_t first_index;    /* first flagged sample (when n_runs > 0) */
    int constant;          /* 1 when every finite sample has the same value
                              (no clipping reported: a flat or dead channel) */
} ingest_clip_result;

/*
 * Flags clipped samples of ch (INGEST_FLAG_CLIPPED: at the channel's min or
 * max when that extreme has a run of at least p->min_run consecutive samples,
 * the sign of a saturated amplifier; every sample at such an extreme is
 * flagged, also in shorter runs) and missing
 * ones (INGEST_FLAG_MISSING: NaN) into ch->flags (allocated here when NULL,
 * n bytes; earlier CLIPPED/MISSING bits are recomputed). NaN breaks a run.
 * p may be NULL (defaults); res may be NULL.
 */
shimmy_status ingest_check_clipping(const ingest_recording *rec, ingest_channel *ch,
                                    const ingest_clip_params *p,
                                    ingest_clip_result *res, char *err,
                                    size_t errlen);

/* Parameters of the time-base check (ingest_check_timebase). */
typedef struct ingest_time_params {
    double gap_factor;  /* an interval > gap_factor * median interval is a gap;
                           > 1, default 1.5 */
    double jitter_tol;  /* jitter (below) above this is reported; >= 0,
                           default 0.01 (1 %) */
} ingest_time_params;

void ingest_time_params_init(ingest_time_params *p);

typedef struct ingest_time_result {
    int uniform;             /* 1: the base is uniform by construction (no t_s) */
    double median_dt_s;      /* median sample interval (s); 1/rate for uniform;
                                NAN when fewer than 2 samples or no time */
    size_t n_gaps;           /* intervals > gap_factor * median */
    double first_gap_s;      /* time where the first gap starts (NAN: none) */
    double largest_gap_s;    /* longest gap interval (s) (0: none) */
    double jitter;           /* RMS deviation of the non-gap intervals from the
                                median, relative to the median (0 for uniform) */
    int jitter_flag;         /* jitter > jitter_tol */
} ingest_time_result;

/*
 * Checks a time base: explicit times must be finite and strictly increasing
 * (else SHIMMY_ERR_FORMAT naming the sample index and times); reports gaps
 * and jitter in res. p may be NULL (defaults).
 */
shimmy_status ingest_check_timebase(const ingest_timebase *tb,
                                    const ingest_time_params *p,
                                    ingest_time_result *res, char *err,
                                    size_t errlen);

/* ----------------------------------------------- channel statistics -- */

/* What `shimmy info` and the report's channel table show per channel. */
typedef struct ingest_channel_stats {
    size_t n;             /* samples */
    double rate_hz;       /* of its time base; for explicit times without a
                             nominal rate 1 / median interval; 0: unknown */
    double duration_s;    /* last - first time + one median interval (s);
                             NAN when unknown (no time result, < 2 samples) */
    double mean, rms;     /* over the finite samples (unit of the channel
                             now); NAN when there are none */
    size_t nan_count;     /* NaN samples now */
    ingest_clip_result clip; /* ingest_check_clipping's result (min, max) */
    double clip_first_s;  /* time of the first clipped run (s), NAN: none */
} ingest_channel_stats;

/*
 * Fills s for channel ch of rec: runs ingest_check_clipping (so ch->flags
 * are set: INGEST_FLAG_CLIPPED and INGEST_FLAG_MISSING) with clip (NULL:
 * defaults), and the statistics above. tr is the ingest_check_timebase
 * result of ch's time base (for the rate of explicit times and the
 * duration), or NULL. Errors: those of ingest_check_clipping.
 */
shimmy_status ingest_channel_stats_compute(const ingest_recording *rec, ingest_channel *ch,
                                           const ingest_clip_params *clip,
                                           const ingest_time_result *tr,
                                           ingest_channel_stats *s, char *err,
                                           size_t errlen);

#endif /* SHIMMY_INGEST_H */
