/*
 * identify/motion.h - from a recording in SI and its gear file to the
 * motion of the axle (y_axle, y_c, psi, phi on one time base), and the
 * motion file.
 *
 * Contents, in this order:
 *   1. the pipeline, step by step   ident_motion_compute
 *   2. parameters and result        ident_motion_params, ident_motion
 *   3. motion file                  ident_motion_write, ident_motion_read,
 *                                   ident_motion_file_detect
 *   4. input of the next stage      ident_motion_char_input
 * Measurements behind the defaults: identify/NOTES.md.
 *
 * Ownership: ident_motion is caller-owned (ident_motion_init / _release).
 */
#ifndef SHIMMY_IDENTIFY_MOTION_H
#define SHIMMY_IDENTIFY_MOTION_H

#include <stddef.h>

#include "common/common.h"
#include "common/params.h"
#include "identify/layout.h"
#include "ingest/ingest.h"

/*
 * From a recording (channels in SI: ingest_gear_apply) and its gear file to
 * the motion of the axle (issue 4; DESIGN.md sections 2-3; thesis 6.1 and
 * figure 6.10): lateral displacement of the axle centre y_axle, of the
 * contact centre y_c, yaw psi, roll phi, on one uniform time base, with the
 * ground speed, strut deflection and pressure interpolated onto it.
 *
 * Pipeline (ident_motion_compute):
 *  1. Layout. The displacement/angle channels when they observe lateral
 *     translation and yaw (no integration then: as from a simulation), else
 *     the accelerometers (ident_layout_from_gear; its error names what is
 *     missing). The layout's solved unknowns S are the model for the whole
 *     recording; unknowns outside S are assumed zero (thesis 6.1: roll is not
 *     observable with dome x, y and both wheel-centre x accelerometers, so
 *     phi is not measured and y_c = y_axle).
 *  2. Common rate: the highest rate among the layout's channels. Slower
 *     channels are resampled to it by polyphase filtering (dsp_resample,
 *     scipy's resample_poly) after zeroing their invalid samples; output
 *     samples within the filter's reach of an invalid input are invalid.
 *     Starts that differ by a fraction of a sample are aligned by cubic
 *     interpolation. The span is where every layout channel has data.
 *  3. Invalid samples of a sensor: NaN, INGEST_FLAG_CLIPPED/MISSING from
 *     ingest_check_clipping (run here with p->clip when a channel carries no
 *     flags), and plateaus: runs of >= p->clip.min_run equal samples (within
 *     p->clip.rel_tol of the range) whose value lies beyond
 *     p->plateau_fraction of the channel's largest deviation from its median.
 *     Why the plateaus: an amplifier that saturates after a larger transient
 *     (or whose range is below an earlier peak) sticks at a level that is
 *     not the channel's extreme, which ingest's check does not see.
 *  4. Per-sample least squares: at each sample the sensors with a valid
 *     reading form an availability pattern; for each pattern (few: cached)
 *     the pseudo-inverse of the design rows of those sensors on S is made by
 *     SVD (rank: singular values > s_max / p->layout.max_condition). A
 *     component (lateral, yaw, roll) is valid at a sample when it is
 *     estimable from the pattern (e_k lies in the row space: the diagonal of
 *     the projector V V^T is 1 within 1e-9); otherwise it is NaN there. So a
 *     lost sensor is dropped while the others still observe the component,
 *     and a component that depended on it becomes invalid (flight228 after
 *     the lateral clip at 18 s: lateral invalid, yaw still valid).
 *  5. Segments: each component is split at its invalid samples
 *     (dsp_gaps_process): interior gaps of at most p->max_bridge_s are
 *     bridged by cubic interpolation (counted; flagged BRIDGED), longer ones
 *     split; stretches shorter than p->min_segment_s are dropped (invalid).
 *     Nothing is ever filtered or integrated through a gap.
 *  6. Double integration of each segment of each component with the same
 *     chain (an xi-neutral choice: any phase difference between the lateral
 *     and yaw chains would bias xi): linear detrend (bias and bias drift),
 *     AR prediction padding of p->ar_extend_s at both ends (dsp_arpad:
 *     Burg, order p->ar_order_s x rate, fitted on p->ar_fit_s next to the
 *     end, the outer p->ar_taper_s of the extension tapered to 0), then
 *     dsp_dblint (zero-
 *     phase Butterworth high-pass order p->highpass_order at
 *     p->highpass_hz, trapezoid, high-pass, trapezoid, high-pass; no taper,
 *     no further detrend), and the padding cut off. A segment longer than
 *     p->piece_s plus twice the overlap is integrated in pieces of
 *     p->piece_s, each over ident_motion_overlap_n samples more on both
 *     sides (AR-padded there too), the segment's linear trend and its end
 *     padding as for the whole, so that the working memory is that of a
 *     piece: the result equals the whole segment's within 1e-10 of the
 *     largest value (tests/identify/test_motion_pieces.c). The first and last
 *     p->unreliable_s of every segment are marked unreliable. No gain
 *     correction (dsp_dblint_gain) is applied: it is exact only for a
 *     steady sinusoid, and in the band the chain is within 1.2 % of the
 *     ideal double integral (identify/NOTES.md).
 *  7. y_c = y_axle + R phi with R = gear loaded_radius when roll is solved
 *     (an error when R is missing), else y_c = y_axle.
 *  8. Ground speed: the first ground_speed channel; else the LARGEST of the
 *     wheel_speed channels at each sample times rolling_radius R_e (a wheel
 *     that has not spun up, or skids, under-reads: flight228's outboard
 *     wheel spins up to 35 % on the first contact), linearly interpolated
 *     onto the motion's time base (NaN runs bridged linearly, NaN outside the
 *     channel's span); NaN when the gear has neither. Strut deflection and
 *     pressure: the first strut_deflection and strut_pressure channels,
 *     likewise; NULL when absent.
 *
 * Why the defaults (high-pass corner, AR padding order, unreliable ends),
 * with the measurements behind them: identify/NOTES.md, "Axle motion".
 */

/* Bits of ident_motion.valid[i]. */
enum {
    IDENT_MOTION_LATERAL = 1u,  /* y_axle valid */
    IDENT_MOTION_YAW = 2u,      /* psi valid */
    IDENT_MOTION_ROLL = 4u,     /* phi valid (never set when roll is not
                                   observable: phi is NaN) */
    IDENT_MOTION_CONTACT = 8u,  /* y_c valid: lateral valid, and roll valid
                                   when the layout observes roll */
    IDENT_MOTION_RELIABLE = 16u,/* y_c and psi valid, and the sample is
                                   outside the unreliable ends of the
                                   segments they (and phi) come from: the
                                   samples later stages may analyse */
    IDENT_MOTION_BRIDGED = 32u  /* some component was interpolated across a
                                   short gap here */
};

#define IDENT_MOTION_HIGHPASS_DEFAULT 2.5   /* Hz, see above */
#define IDENT_MOTION_UNRELIABLE_DEFAULT 0.1 /* s, see above */

typedef struct ident_motion_params {
    double highpass_hz;     /* high-pass corner (Hz), 0 < f < rate / 2;
                               default IDENT_MOTION_HIGHPASS_DEFAULT */
    int highpass_order;     /* 1 .. DSP_BUTTER_MAX_ORDER (10); default 4 */
    double unreliable_s;    /* marked unreliable at each end of every
                               integrated segment (s), >= 0; default 0.1 */
    double max_bridge_s;    /* longest interior gap bridged by cubic
                               interpolation (s), >= 0; default 0.002: 2
                               samples at 1024 Hz, where the cubic's error
                               bound is 2e-3 of the amplitude at 40 Hz and
                               2e-5 at 13 Hz */
    double min_segment_s;   /* shortest valid stretch that is integrated
                               (s), > 0; default 1.0 (enough for the AR fit,
                               5 periods at 5 Hz); shorter ones are invalid */
    double ar_order_s;      /* AR padding order as a time span (s): order =
                               round(ar_order_s x rate), at least 2; > 0,
                               < ar_fit_s; default 0.25 (256 at 1024 Hz) */
    double ar_fit_s;        /* samples fitted at each end (s); default 1.0 */
    double ar_extend_s;     /* extension at each end (s), > 0; default 1.0 */
    double ar_taper_s;      /* tapered outer part of it (s); default 0.5 */
    double plateau_fraction;/* plateau check (step 3): 0 < f <= 1, or 0 to
                               disable; default 0.5 */
    ident_layout_params layout; /* defaults of ident_layout_params_init */
    ingest_clip_params clip;    /* defaults of ingest_clip_params_init */
    size_t threads;         /* filter threads, 0 = one per CPU */
    double piece_s;         /* working memory: a segment longer than piece_s
                               plus twice the overlap is integrated in pieces
                               of piece_s (s), each over an overlap of
                               ident_motion_overlap_n samples on both sides,
                               the segment's trend and end padding as whole;
                               >= 0, 0 = whole segments; default 120 */
    struct ident_motion_scratch *scratch; /* NULL (default): every call
                               allocates its working memory afresh; else the
                               caller's (ident_motion_scratch, below). Not a
                               settings row. */
} ident_motion_params;

/*
 * Working memory lent by the caller to a series of ident_motion_compute_reuse
 * calls made one after another on one thread (each axis re-run worker has
 * one): the result's per-sample block and the integration's buffers are
 * taken from it (grown when too small) instead of being allocated afresh,
 * so that a call writes memory already mapped rather than pages the kernel
 * must clear and map again (identify/motion.c: the largest cost of a
 * re-run after the filters and the fits). A motion computed with it does
 * not own its block (ident_motion.block_lent): it must be released before
 * the next call with the same scratch and before
 * ident_motion_scratch_release. Results are the same bit for bit.
 */
typedef struct ident_motion_scratch {
    void *p[2];      /* 0: the motion's block, 1: the integration's */
    size_t bytes[2]; /* their sizes */
} ident_motion_scratch;

void ident_motion_scratch_init(ident_motion_scratch *s);
void ident_motion_scratch_release(ident_motion_scratch *s);

/* The overlap of the pieces (samples at fs): the decay of the slowest pole
 * of the high-pass, 2 pi highpass_hz sin(pi / (2 highpass_order)) (1/s), to
 * 1e-12: ln(1e12) / that; 4.6 s at the defaults (2.5 Hz, order 4). */
size_t ident_motion_overlap_n(const ident_motion_params *p, double fs);

void ident_motion_params_init(ident_motion_params *p);

/* The scalar fields of ident_motion_params as rows (common/params.h); the
 * --highpass option is its highpass_hz row. Layout, clip and threads are
 * not rows. */
extern const shimmy_param ident_motion_params_table[];
extern const size_t ident_motion_params_table_n;

#define IDENT_MOTION_MAX_WHEELS 4

/* What was done, for the file header and the report. */
#define IDENT_MOTION_TEXT 512
typedef struct ident_motion_settings {
    char source[IDENT_MOTION_TEXT];     /* recording path (or "") */
    char layout_kind[16];               /* "acceleration" | "displacement" */
    char layout[IDENT_MOTION_TEXT];     /* ident_layout_describe */
    char sensors[IDENT_MOTION_TEXT];    /* channels of the layout, in order */
    double condition;                   /* of the full layout's design on S */
    double condition_worst;             /* worst over the availability patterns
                                           used (estimable part) */
    size_t n_patterns;                  /* availability patterns met */
    int roll_observable;                /* 1: phi measured, y_c = y_axle + R phi */
    double loaded_radius_m;             /* R used for y_c, NAN when not used */
    int integrated;                     /* 1: accelerations integrated twice */
    double highpass_hz;                 /* NAN when not integrated */
    int highpass_order;
    double unreliable_s;                /* 0 when not integrated */
    char padding[IDENT_MOTION_TEXT];    /* edge padding used */
    double max_bridge_s, min_segment_s;
    char resampling[IDENT_MOTION_TEXT]; /* "none (all channels at 1024 Hz)" or
                                           which channels were resampled */
    size_t n_segments[3];               /* valid segments: lateral, yaw, roll */
    size_t n_bridged_runs, n_bridged_samples;
    char speed[IDENT_MOTION_TEXT];      /* source of v_mps */
    char strut[IDENT_MOTION_TEXT];      /* source of strut_m, "none" */
    char wheels[IDENT_MOTION_TEXT];     /* channels of wheel_hz[], in order, "none" */
    char time_base[IDENT_MOTION_TEXT];  /* the layout's time base as read
                                           (ingest_timebase_describe) */
    int time_origin;                    /* INGEST_ORIGIN_* of the recording's times */
    double time_origin_s;               /* its origin_s: with time_origin, t_s
                                           gives wall-clock times
                                           (ingest_timebase_clock) */
} ident_motion_settings;

/* Caller-owned result (ident_motion_init / ident_motion_release). */
typedef struct ident_motion {
    size_t n;            /* samples */
    double rate_hz;      /* uniform rate of t_s (Hz) */
    double *t_s;         /* n times (s) */
    double *y_axle_m;    /* n: lateral displacement of the axle centre (m),
                            NaN where not IDENT_MOTION_LATERAL */
    double *y_c_m;       /* n: of the contact centre (m), NaN where not CONTACT */
    double *psi_rad;     /* n: yaw (rad), NaN where not YAW */
    double *phi_rad;     /* n: roll (rad), NaN where not ROLL (all NaN when
                            roll is not observable) */
    double *v_mps;       /* n: ground speed (m/s), NaN where unknown */
    double *strut_m;     /* n: strut deflection (m), or NULL when none */
    double *strut_pa;    /* tyre load: n: strut gauge pressure (Pa) of the first
                            strut_pressure channel, interpolated as strut_m, or
                            NULL when none; not written to motion files */
    size_t n_wheels;     /* wheel_speed channels (first IDENT_MOTION_MAX_WHEELS) */
    double *wheel_hz[IDENT_MOTION_MAX_WHEELS]; /* n each: wheel rotation
                            frequency (rev/s = rad/s / 2 pi), NaN where
                            unknown; for the forced-oscillation check */
    unsigned char *valid;/* n: IDENT_MOTION_* bits */
    double *psi_acc_rad_s2; /* n: the solved yaw acceleration (rad/s^2) before
                            the double integration (step 4, after the gaps
                            of step 5: NaN where not IDENT_MOTION_YAW), or
                            NULL when not integrated (displacement layout)
                            or read from a motion file (not written there).
                            For the report's spectrogram. */
    ident_motion_settings settings;
    char file[IDENT_MOTION_TEXT]; /* the motion file it was read from
                            (ident_motion_read), "" when computed: named in
                            the messages of later stages */
    size_t n_notes;
    char **notes;        /* sentences about what was assumed or repaired */
    int notes_lost;      /* 1: a note could not be kept (out of memory); the
                            computation or read then fails with
                            SHIMMY_ERR_NOMEM */
    /* ownership (ident_motion_release): */
    void *block;         /* computed: t_s .. psi_acc_rad_s2 and valid are
                            parts of this one allocation (owned; the arrays
                            are not freed on their own), NULL: each is its
                            own allocation (read from a file, or made by
                            hand) */
    int block_lent;      /* 1: block is an ident_motion_scratch's (not owned,
                            not freed: ident_motion_params.scratch) */
    int borrowed;        /* 1: t_s, v_mps, wheel_hz, strut_m and strut_pa are
                            the arrays of a lean reuse's first motion (not
                            owned, never written: ident_motion_reuse.lean) */
} ident_motion;

void ident_motion_init(ident_motion *m);
void ident_motion_release(ident_motion *m);

/*
 * The pipeline above. rec: converted by ingest_gear_apply(gear, rec) (every
 * channel the motion uses must be in SI; rec is not modified; clipping flags
 * are computed on copies). p may be NULL (defaults). out must be
 * initialised; it is released first and left empty on failure. Errors:
 * layout not observable (the message names what is missing), missing
 * loaded_radius with roll or rolling_radius with wheel speed only, a
 * layout channel without a uniform rate, no valid stretch of at least
 * min_segment_s where lateral and yaw are observable, bad parameters.
 */
shimmy_status ident_motion_compute(const ingest_recording *rec, const ingest_gear *gear,
                                   const ident_motion_params *p, ident_motion *out,
                                   char *err, size_t errlen);

/*
 * Re-runs of the pipeline on the same recording with the same parameters
 * where only the layout sensors' axes or positions differ (the axis
 * sensitivity, identify/plausible.h): what does not depend on them is
 * computed once. The first ident_motion_compute_reuse call with an empty
 * ident_motion_reuse computes as ident_motion_compute and keeps the
 * sensors' readings on the common grid (steps 2-3) and a reference to
 * *out for the operating data (step 8); later calls take them from there
 * when the recording and the set of layout sensors are the same, else
 * they compute everything (never a different result). Every call's result
 * is bit for bit that of ident_motion_compute (with r->lean: every array
 * but psi_acc_rad_s2, which is NULL, some of them borrowed).
 * Ownership: the reuse holds the readings (n x sensors x 9 bytes; not kept
 * above IDENT_MOTION_REUSE_MAX_BYTES, where every call rebuilds them: the
 * readings kept beside a long record's motions would raise its peak) and
 * borrows the first call's *out: that motion must stay unchanged until
 * ident_motion_reuse_release. r == NULL: ident_motion_compute.
 */
#define IDENT_MOTION_REUSE_MAX_BYTES ((size_t)64 * 1024 * 1024)
typedef struct ident_motion_reuse {
    int filled;                         /* 1: the fields below are set */
    const ingest_recording *rec;        /* the recording of the first call */
    size_t n_sensors;
    size_t *gear_channel;               /* n_sensors: the layout's sensors */
    void *input;                        /* the readings (motion.c), NULL
                                           when not kept */
    const ident_motion *src;            /* the first call's motion (borrowed) */
    size_t build_notes[2];              /* src->notes[a, b) of steps 2-3 */
    size_t operating_notes[2];          /* src->notes[a, b) of step 8 */
    int lean;                           /* 0 (init); 1, set by the caller after
                                           the first call: later calls' motions
                                           borrow src's time axis and operating
                                           data (ident_motion.borrowed) instead
                                           of copying them, and keep no
                                           psi_acc_rad_s2 (NULL: the report's,
                                           not the verdict's); every other
                                           array as ident_motion_compute's bit
                                           for bit. They must be released before
                                           src. The axis re-runs are (their
                                           verdict is all that is kept). */
} ident_motion_reuse;

void ident_motion_reuse_init(ident_motion_reuse *r);
void ident_motion_reuse_release(ident_motion_reuse *r);

shimmy_status ident_motion_compute_reuse(const ingest_recording *rec,
                                         const ingest_gear *gear,
                                         const ident_motion_params *p,
                                         ident_motion_reuse *r, ident_motion *out,
                                         char *err, size_t errlen);

/*
 * Motion file, chosen by the extension: ".mat" MAT v5, anything else (and
 * "-" = stdout) CSV. Columns (CSV) / variables (MAT): time_s, y_axle_m,
 * y_c_m, psi_deg, phi_deg (NaN when unobservable), v_mps,
 * strut_deflection_m (only when present), wheel_1_hz .. wheel_<k>_hz (one
 * per wheel_speed channel, named in the setting `wheels`), valid (the
 * IDENT_MOTION_* bits).
 * CSV: `# key: value` comment lines first (the settings, one `# note:` line
 * per note), then the header line, then one row per sample, numbers with
 * the fewest digits that read back exactly (shimmy_format_double), NaN as
 * "NaN". MAT: the columns as n x 1 double (valid as uint8), a struct
 * `settings` with one field per setting (numbers as double, text as char)
 * and a cell `notes`. Written atomically.
 */
shimmy_status ident_motion_write(const ident_motion *m, const char *path, char *err,
                                 size_t errlen);

/* 1 when path is a motion file written by ident_motion_write (CSV or MAT:
 * both carry "shimmy motion file" in their first 128 bytes), else 0. */
int ident_motion_file_detect(const char *path);

/* Reads a motion file written by ident_motion_write (CSV or MAT by content),
 * settings and notes included. out must be initialised; released first. */
shimmy_status ident_motion_read(const char *path, ident_motion *out, char *err,
                                size_t errlen);

/*
 * The characteristics stage's input from a motion (the arrays are
 * borrowed: valid while m is): y_c, psi, v, the wheel frequencies, and
 * per-sample reason codes into `reason` (caller's, m->n bytes):
 * IDENT_CHAR_LATERAL_INVALID where not IDENT_MOTION_CONTACT,
 * IDENT_CHAR_YAW_INVALID where not IDENT_MOTION_YAW, IDENT_CHAR_UNRELIABLE
 * where both are valid but not IDENT_MOTION_RELIABLE, IDENT_CHAR_NO_SPEED
 * where v is NaN. Declared after the characteristics section's types.
 */
struct ident_char_input;
void ident_motion_char_input(const ident_motion *m, unsigned char *reason,
                             struct ident_char_input *in);

#endif /* SHIMMY_IDENTIFY_MOTION_H */
