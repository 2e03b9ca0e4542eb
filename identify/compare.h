/*
 * compare.h - comparison of two analysed recordings (DESIGN.md section 4,
 * section 12): a measured event against a simulation of it, as thesis
 * section 6.2 compares flight 228 (figures 6.10, 6.11) with the MECANO
 * simulation (figures 6.18, 6.19).
 *
 * Input: two analyses (identify.h, ident_analysis: the axle motion and its
 * characteristics, events and verdict), each made with its own gear file.
 * The measured side is the reference everywhere: differences are
 * simulated minus measured, relative differences are relative to the
 * measured value, and times are on the measured clock.
 *
 * 1. Common time base. The simulation's y_c and psi are resampled to the
 *    measured sample rate by polyphase resampling (dsp_resample, identical
 *    to scipy.signal.resample_poly with a Kaiser(5) FIR). The ratio up/down
 *    is the first continued-fraction convergent of fs_m / fs_s with factors
 *    up to max_factor within rate_tol, else within 10, 100, ... times
 *    rate_tol up to 1e-4; the resampled rate fs_s up/down is then used as
 *    the simulation's rate (rate_rel_err: how far it is from fs_m). A
 *    missing sample (NaN) is replaced by 0 and a validity indicator is
 *    resampled with it: an output sample is valid where that indicator is
 *    within valid_tol of 1, so the FIR never mixes a gap into a value that
 *    is used. The remaining fraction of a sample of the shift is taken up
 *    by cubic (Catmull-Rom) interpolation between the resampled samples
 *    (error below 1e-5 of the amplitude at 13 Hz and 1024 Hz). The common
 *    base is the measured grid over the overlap of the two records after
 *    the shift.
 * 2. Alignment. shift_s is the time added to the simulation's clock to put
 *    it on the measured clock (t_measured = t_simulated + shift_s). Given
 *    (shift_s finite), it is used as is. Otherwise, from the yaw envelopes:
 *    psi of each side is band-passed around its main event's frequency
 *    (Butterworth order 2, [f / band_factor, f band_factor], zero phase),
 *    its envelope is the modulus of the analytic signal (dsp_hilbert),
 *    smoothed by a zero-phase low-pass at envelope_lp_hz. The onset of the
 *    oscillation of a side is the first time in its main event (+- the
 *    gate margin) where the envelope reaches onset_fraction of its maximum
 *    over the event; the onsets give the first estimate. It is refined by
 *    the cross-correlation of the two envelopes, each gated to its main
 *    event +- gate_margin_s, over lags within +- search_s of the first
 *    estimate (step one sample, parabolic interpolation of the peak).
 *    Envelopes, not the oscillations, are correlated, so a frequency
 *    difference does not bias the shift. The main event of a side is its
 *    first event whose verdict is the recording's verdict.
 * 3. Events are paired by overlap after the shift: the pair of a measured
 *    and a simulated event with the longest overlap of [t_start, t_end]
 *    (simulated times + shift_s) first, then the next among the rest, while
 *    the overlap is > 0.
 * 4. Per paired event, simulated minus measured, each with the standard
 *    error of the difference sqrt(se_m^2 + se_s^2) (relative differences:
 *    se of the ratio to first order, 100 (s/m) sqrt((se_s/s)^2 +
 *    (se_m/m)^2) percentage points): f (Hz and %), lambda (%), eta (%), xi
 *    (deg, wrapped into (-180, 180]), growth rate (1/s), damping ratio.
 * 5. Per window: each usable measured window of a paired event with the
 *    oscillation present is paired with the simulated window of the paired
 *    event whose t_mid + shift_s is nearest, when it is within half the
 *    longer of the two hops; the same differences per window pair, with
 *    the windows' standard errors.
 * 6. Time-history agreement over the overlap of each pair (the
 *    intersection of the two events' spans after the shift), for y_c and
 *    psi on the common base, measured m as reference, simulated c, sums
 *    over the samples where both are finite (Sprague & Geers 2004):
 *      magnitude  M = sqrt(sum c^2 / sum m^2) - 1
 *      phase      P = acos(sum m c / sqrt(sum m^2 sum c^2)) / pi
 *      combined   C = sqrt(M^2 + P^2)
 *    and the correlation coefficient (Pearson, means removed)
 *      r = sum (m - mean m)(c - mean c) / sqrt(sum (m - mean m)^2 sum (c - mean c)^2).
 *    M = 0.2 for an amplitude 1.2 times the reference; P = 1/6 for a phase
 *    difference of 30 deg; 0 for identical signals.
 */
#ifndef SHIMMY_IDENTIFY_COMPARE_H
#define SHIMMY_IDENTIFY_COMPARE_H

#include <stddef.h>

#include "common/common.h"
#include "identify/analysis.h"

/* ------------------------------------------------------ Sprague & Geers -- */

typedef struct ident_sg_metrics {
    double magnitude;   /* M, dimensionless (0: equal energy; > -1) */
    double phase;       /* P in [0, 1] */
    double combined;    /* C = sqrt(M^2 + P^2) >= 0 */
    double correlation; /* Pearson r in [-1, 1] (NAN: a constant signal) */
    size_t n;           /* sample pairs used (both finite) */
} ident_sg_metrics;

/*
 * The metrics of step 6 for m (reference) and c (compared), n samples each;
 * pairs where either is not finite are skipped. Errors (SHIMMY_ERR_INVALID):
 * fewer than 2 finite pairs, sum m^2 or sum c^2 zero.
 */
shimmy_status ident_sg_compute(const double *m, const double *c, size_t n,
                               ident_sg_metrics *out, char *err, size_t errlen);

/* -------------------------------------------------------- the comparison -- */

typedef struct ident_compare_params {
    double shift_s;          /* s: given shift, or NAN (default): automatic */
    double band_factor;      /* envelope band-pass [f/k, f k], > 1; 1.6 */
    double envelope_lp_hz;   /* envelope smoothing corner (Hz), > 0; 2 */
    double onset_fraction;   /* onset: envelope reaches this fraction of its
                                event maximum, 0 < x < 1; 0.25 */
    double gate_margin_s;    /* envelope gate: main event +- this (s), >= 0; 1 */
    double search_s;         /* refinement lags: first estimate +- this (s),
                                > 0; 1 */
    size_t max_factor;       /* resampling up/down at most this, 1..10000; 1000 */
    double rate_tol;         /* relative error of up/down, > 0; 1e-6 */
    double valid_tol;        /* validity indicator tolerance, 0 < x < 1; 1e-3 */
    double tyre_tol;         /* gear files compatible: the two analyses' tyre
                                a, sigma and t_p agree within this relative
                                difference, >= 0; 0.02 (the W = 0 circles and
                                the lengths in units of a are shared) */
} ident_compare_params;

void ident_compare_params_init(ident_compare_params *p);

/* A difference with its standard error (NAN: not available). */
typedef struct ident_diff {
    double value, se;
} ident_diff;

/* Simulated minus measured, for one event pair or one window pair. */
typedef struct ident_compare_diff {
    ident_diff f_hz, f_pct, lambda_pct, eta_pct, xi_deg, growth_per_s, damping_ratio;
} ident_compare_diff;

/* One window pair (step 5). Indices into the two results' windows. */
typedef struct ident_compare_window {
    size_t measured, simulated;
    double t_mid_s;             /* measured window's t_mid (measured clock) */
    double t_mid_sim_s;         /* simulated window's t_mid + shift_s */
    ident_compare_diff d;
} ident_compare_window;

/* One event pair. */
typedef struct ident_compare_pair {
    size_t measured, simulated; /* event indices */
    double t0_s, t1_s;          /* overlap (measured clock) */
    ident_compare_diff d;       /* step 4 */
    ident_sg_metrics y_c, psi;  /* step 6 over [t0_s, t1_s] */
    size_t first_window, n_windows; /* into ident_comparison.windows */
} ident_compare_pair;

/* How the shift was found. */
typedef struct ident_compare_alignment {
    int automatic;              /* 0: given */
    double onset_measured_s;    /* onset on the measured clock (NAN: given) */
    double onset_simulated_s;   /* onset on the simulated clock */
    double first_estimate_s;    /* onset_measured - onset_simulated */
    double correlation;         /* normalised envelope cross-correlation at
                                   the peak, 0..1 (NAN: given) */
    int at_search_edge;         /* 1: the peak is at +- search_s (widen it) */
    size_t main_measured, main_simulated; /* main events used */
} ident_compare_alignment;

/* Caller-owned result (ident_comparison_init / ident_comparison_release). */
typedef struct ident_comparison {
    double shift_s;
    ident_compare_alignment align;
    ident_compare_params params;    /* as used */
    /* common time base (step 1): the measured grid over the overlap */
    double rate_hz;                 /* the measured rate */
    size_t up, down;                /* resampling factors of the simulation */
    double rate_rel_err;            /* of up/down against fs_m / fs_s */
    size_t n;                       /* samples */
    double *t_s;                    /* n, measured clock */
    double *y_c_m[2];               /* n each: [0] measured, [1] simulated (m) */
    double *psi_rad[2];             /* n each (rad); NaN where not valid */
    double *envelope_rad[2];        /* n each: smoothed yaw envelopes (rad), 0
                                       outside the records */
    size_t n_pairs;
    ident_compare_pair *pairs;      /* owned */
    size_t n_windows;
    ident_compare_window *windows;  /* owned, grouped by pair */
} ident_comparison;

void ident_comparison_init(ident_comparison *c);
void ident_comparison_release(ident_comparison *c);

/* The main event of a result: the first event whose verdict is the
 * recording's verdict; -1 when there is none. */
long ident_compare_main_event(const ident_char_result *r);

/* Which side a refusal is about, for messages. */
typedef enum ident_compare_side {
    IDENT_COMPARE_MEASURED = 0,
    IDENT_COMPARE_SIMULATED = 1
} ident_compare_side;

/*
 * Steps 1-6. measured and simulated: analyses (ident_analysis_run or
 * _run_motion). p may be NULL (defaults). out must be initialised; it is
 * released first and left empty on failure. Errors:
 *  - SHIMMY_ERR_INVALID: bad parameters (the field named);
 *  - SHIMMY_ERR_NOT_FOUND: a side has no event: "the measurement (the
 *    simulation) has no oscillation above the thresholds: ..." with the
 *    thresholds and the largest yaw amplitude found; *side (may be NULL)
 *    names the side;
 *  - SHIMMY_ERR_INVALID: incompatible gear files (tyre a, sigma, t_p
 *    differ by more than tyre_tol), with both values;
 *  - SHIMMY_ERR_INVALID: no overlap after the shift (the two records, or
 *    no pair of events), with the spans and the shift;
 *  - those of the resampling and filters.
 */
shimmy_status ident_compare(const ident_analysis *measured, const ident_analysis *simulated,
                            const ident_compare_params *p, ident_comparison *out,
                            ident_compare_side *side, char *err, size_t errlen);

/* x wrapped into (-180, 180] (deg). */
double ident_compare_wrap_deg(double x);

/*
 * The summary paragraph: sentences with the numbers, on the main pair
 * (the pair of the two main events, else the first), e.g. "The
 * simulation's frequency is 4.0 % higher than the measured one (13.62 Hz
 * against 13.10 Hz, +0.520 +- 0.010 Hz)." Written into buf (always
 * NUL-terminated, truncated to len).
 */
void ident_compare_summary(const ident_comparison *c, const ident_analysis *measured,
                           const ident_analysis *simulated, char *buf, size_t len);

/* Index of the main pair (see above), -1 when there is no pair. */
long ident_compare_main_pair(const ident_comparison *c);

/*
 * comparison.json of DESIGN.md section 12 as a jansson object (new
 * reference, caller owns; NULL when out of memory): version, measured and
 * simulated ({recording, gear, verdict, rate_hz}), shift_s, alignment,
 * settings, pairs[] ({measured, simulated: the event fields of DESIGN.md
 * section 7 as the summary gives them, difference: f_hz, f_pct,
 * lambda_pct, eta_pct, xi_deg, growth_per_s, damping_ratio with _stderr
 * companions, metrics: {y_c, psi: {magnitude, phase, combined,
 * correlation, samples}}, t_overlap_s: [t0, t1], windows}), summary.
 */
struct json_t;
struct json_t *ident_compare_json(const ident_comparison *c, const ident_analysis *measured,
                                  const ident_analysis *simulated, const char *measured_path,
                                  const char *measured_gear, const char *simulated_path,
                                  const char *simulated_gear);

/*
 * differences.csv: one row per window pair: pair (1-based), t_mid_s,
 * t_mid_sim_s, measured and simulated f_hz, lambda_m, eta_m, xi_deg,
 * growth_per_s, damping_ratio, then the differences and their standard
 * errors (d_f_hz, d_f_hz_stderr, d_f_pct, ..., d_damping_ratio_stderr).
 * Empty cells for NaN. Written atomically to path ("-": stdout).
 */
shimmy_status ident_compare_write_csv(const ident_comparison *c,
                                      const ident_analysis *measured,
                                      const ident_analysis *simulated, const char *path,
                                      char *err, size_t errlen);

#endif /* SHIMMY_IDENTIFY_COMPARE_H */
