/*
 * identify/characteristics.h - from the axle motion (y_c, psi, V per
 * sample) to the shimmy characteristics, the events and the verdict.
 *
 * Contents, in this order:
 *   1. the stage, step by step      windows, fit, events, forced check,
 *                                   energy, verdict
 *   2. reason codes                 IDENT_CHAR_*, ident_char_reason_text
 *   3. damped-sinusoid window fit   ident_dsfit_create / _execute / _destroy
 *   4. parameters, input, result    ident_char_params, ident_char_input,
 *                                   ident_char_result, ident_char_analyse
 *   5. outputs                      ident_char_write_csv, ident_char_summary_json
 * The energy judgement uses model/tyre.h.
 *
 * Ownership: ident_char_result is caller-owned (ident_char_result_init /
 * _release); ident_dsfit by create / destroy.
 */
#ifndef SHIMMY_IDENTIFY_CHARACTERISTICS_H
#define SHIMMY_IDENTIFY_CHARACTERISTICS_H

#include <stddef.h>
#include <stdio.h>

#include "common/common.h"
#include "common/params.h"
#include "model/tyre.h"

/*
 * From the axle motion (y_c, psi, V per sample) to the shimmy
 * characteristics of thesis section 6.1 (figure 6.11), the events and the
 * verdict of DESIGN.md section 7. Works on plain arrays, so that it is
 * independent of how the motion was obtained.
 *
 * 1. Windows. The record is cut into windows of `window_cycles` (default 4)
 *    periods of the dominant frequency f_dom, every `hop_cycles` (default 1)
 *    period. f_dom is the peak, in the shimmy band [band_lo_hz, band_hi_hz]
 *    (default 5-40 Hz), of the Welch spectrum of yaw plus lateral motion,
 *    each normalised by its RMS, over the usable samples; window_s / hop_s
 *    set the lengths in seconds instead.
 * 1a. Spectral gate. A window is fitted only when it can hold an
 *    oscillation of the presence amplitude: its yaw RMS about the mean,
 *    sigma_psi, satisfies sqrt(2) K sigma_psi >= min_amp_psi_rad (K =
 *    gate_factor, default 4; 0 fits every window). The motion is high-passed
 *    below the band (2.5 Hz), so sigma_psi^2 bounds the yaw energy in the
 *    band (Parseval); a fitted sinusoid of amplitude A at t_mid with any
 *    growth g has a mean square >= A^2 / 2 over the window (Jensen:
 *    mean e^{2 g tau} >= 1), and a least-squares fit cannot put more than
 *    the signal's energy into its model, so A <= sqrt(2) sigma_psi /
 *    sqrt(1 - rho^2), rho the coherence of the sinusoid with the trend
 *    terms; K = 4 allows rho up to 0.97 (measured over the scenarios and
 *    flight228 with the gate off: A / (sqrt(2) sigma_psi) <= 1.13, see
 *    identify/NOTES.md). A gated window cannot be present, so events,
 *    their numbers and the verdicts are those of fitting every window;
 *    only the gated windows' fit columns are empty and the quiet margin
 *    (max_amp_psi_quiet_rad) is taken over the fitted windows, with the
 *    gated ones' bound beside it (max_amp_psi_gated_rad).
 *    Fits run on `threads` threads, each window on its own, so the results
 *    are those of one thread bit for bit.
 * 2. Fit (ident_dsfit). In each window y_c and psi are fitted jointly as
 *      x_k(t) = A_k e^{g tau} sin(2 pi f tau + phi_k) + c_k + d_k tau + e_k tau^2,
 *      tau = t - t_mid,
 *    with ONE frequency f and ONE growth rate g, by Levenberg-Marquardt on
 *    (f, g) with the linear parameters (amplitude and phase as sine and
 *    cosine coefficients; offset, slope and curvature for what the motion
 *    stage's high-pass leaves of slow motion, `trend`) solved exactly at every step
 *    (variable projection), started at the spectral peak in the band
 *    (Hann window, zero-padded FFT, parabolic interpolation of the log
 *    power) with g = 0. The amplitude change is the exponential e^{g t}
 *    itself, never linear-trend terms on the sine and cosine parts (those
 *    absorb frequency errors). Each signal is divided by its RMS in the
 *    window first, so that metres and radians weigh alike.
 *    Standard errors come from the Jacobian at the solution and the
 *    residual variance (s^2 (J^T J)^-1, white residuals assumed; residuals
 *    correlated in time make them optimistic), propagated to eta and xi to
 *    first order.
 * 3. Per window: V = mean ground speed, lambda = V / f, eta = A_y / A_psi
 *    (m/rad), xi = phi_y - phi_psi in [0, 360) deg (DESIGN.md section 3),
 *    damping ratio -g / (2 pi f), fit quality R^2 = 1 - SS_res / SS_osc
 *    (SS_osc: the sum of squares left after removing the trend terms
 *    alone), per signal and joint, W / (a_m^2 C_f,alpha a) of every tyre
 *    model at the window's lambda, eta, xi (model_tyre_energy).
 *    A window containing any sample whose reason code is not 0, or whose
 *    mean speed is missing or below v_min_mps, is NOT usable: it is kept in
 *    the table with its reasons and excluded from the eta, xi and energy of
 *    events and verdict.
 *    Yaw only: a window whose only reasons are lateral_invalid (and
 *    unreliable, nonfinite from the lateral gap) while psi is valid
 *    throughout (flight228 after the lateral clip at 18 s) is fitted on psi
 *    alone (the same fit with psi as both signals): f, growth, yaw
 *    amplitude, lambda, r2_psi; eta, xi, amp_y and W stay empty. It stays
 *    not usable, is marked yaw_only, and lets an event run through it.
 * 4. Events: maximal runs of consecutive windows with the oscillation
 *    present (fit converged with f in the band, yaw amplitude >=
 *    min_amp_psi_rad, joint R^2 >= min_r2), each usable or yaw only, with
 *    at least min_event_windows usable ones (so one oscillation over a
 *    clipped lateral stretch is one event; eta, xi and the energy come from
 *    its usable windows only). Peak yaw and peak y_c of an event: the
 *    largest |psi| and |y_c| of the motion over its span, with their
 *    times. An event that starts within one window length of the previous
 *    one's end at a frequency within 10 % and decays (growth <=
 *    growth_threshold_per_s) is marked as the decay of that one (decay_of). Per event: medians and ranges of the window values; the growth
 *    rate of the envelope by a least-squares line through ln A_psi(t_mid)
 *    over the longest run of at least growth_min_windows of the event's
 *    windows whose residual RMS is <= growth_rms_tol (the exponential part
 *    of the envelope; onset and fade-out bend it), or over all the event's
 *    windows when no run qualifies; its standard error is the larger of the
 *    regression's and the one propagated from the windows' amplitude errors,
 *    times sqrt(window / hop) for the overlap. Standard error of a median:
 *    sqrt(pi / 2) median(se_i) / sqrt(n_eff), n_eff = event span / window
 *    length (overlapping windows are not independent); lambda's from f's
 *    alone (V taken as exact). xi's median and range are taken on the
 *    branch around the circular mean (the range may leave [0, 360)).
 * 5. Forced check: when wheel-rotation frequencies are given, a window is
 *    locked when |f - h F| <= lock_tol h F for a wheel's mean rotation
 *    frequency F over the window and h = 1..lock_harmonics; the event is
 *    forced when at least lock_fraction of its windows with wheel data are.
 * 6. Energy: model_tyre_assess at the event's median lambda/a, eta/a, xi.
 * 7. Verdict of an event, tests in this order: forced (step 5); damped when
 *    growth <= growth_threshold_per_s; shimmy when the point is inside the
 *    reference model's circle (W > 0), else other. Recording: the first of
 *    shimmy > other > forced > damped present among its events, else none.
 */

/* Per-sample reason codes (bits; 0 = usable). */
enum {
    IDENT_CHAR_LATERAL_INVALID = 1u << 0, /* y_c not valid (e.g. clipped channel) */
    IDENT_CHAR_YAW_INVALID = 1u << 1,     /* psi not valid */
    IDENT_CHAR_UNRELIABLE = 1u << 2,      /* filter transient (record ends, gaps) */
    IDENT_CHAR_NO_SPEED = 1u << 3,        /* ground speed missing */
    IDENT_CHAR_NONFINITE = 1u << 4,       /* y_c, psi not finite (set internally) */
    IDENT_CHAR_LOW_SPEED = 1u << 5,       /* window mean speed < v_min (window only) */
    IDENT_CHAR_NO_A = 1u << 6,            /* tyre load: a per sample given, but no
                                             finite a > 0 in the window (window only) */
    IDENT_CHAR_N_REASONS = 7
};
/* Name of reason bit i (0..IDENT_CHAR_N_REASONS-1): "lateral_invalid",
 * "yaw_invalid", "unreliable", "no_speed", "nonfinite", "low_speed",
 * "no_contact_length"; NULL out of range. */
const char *ident_char_reason_name(unsigned bit_index);
/* The reason bits as text, names joined by '+' ("ok" for 0); always
 * NUL-terminated (truncated to len). */
void ident_char_reason_text(unsigned reasons, char *buf, size_t len);


typedef struct ident_dsfit ident_dsfit;

/* Fit settings (defaults by ident_dsfit_params_init). */
typedef struct ident_dsfit_params {
    double band_lo_hz, band_hi_hz; /* start search band, 0 < lo < hi < rate/2;
                                      default 5, 40 */
    double pad_factor;   /* zero padding of the start FFT, >= 1; default 8 */
    int trend;           /* per-signal nuisance terms: 0 none, 1 offset,
                            2 offset + slope, 3 offset + slope + curvature
                            (default: what a high-pass filter leaves of slow
                            motion is smooth over a window) */
    int max_iter;        /* Levenberg-Marquardt iterations >= 1; default 50 */
    double tol;          /* stop when the step in f is below tol f and in g
                            below tol 2 pi f; > 0, default 1e-10 */
} ident_dsfit_params;
void ident_dsfit_params_init(ident_dsfit_params *p);

/* One window's result. Amplitudes and phases are at t_mid (tau = 0). */
typedef struct ident_dsfit_result {
    int ok;              /* 1: converged, finite, f inside the band */
    int iterations;
    double f0_hz;        /* the spectral start value */
    double f_hz, g_per_s;
    double amp[2];       /* A_k, unit of signal k, >= 0 */
    double phase_rad[2]; /* phi_k in (-pi, pi] */
    double r2[2], r2_joint; /* fraction of oscillatory variance explained */
    double f_se_hz, g_se_per_s;
    double amp_se[2], phase_se_rad[2];
    double ratio, ratio_se;          /* A_0 / A_1 */
    double dphase_rad, dphase_se_rad; /* phi_0 - phi_1 in [0, 2 pi) */
} ident_dsfit_result;

/*
 * Makes a fitter for windows of n samples (>= 8) at rate_hz (> 0); the band
 * must lie inside (0, rate_hz / 2). p may be NULL (defaults). Allocates
 * everything (the start spectrum's FFTW plan through dsp_welch, buffers).
 */
shimmy_status ident_dsfit_create(size_t n, double rate_hz, const ident_dsfit_params *p,
                                 ident_dsfit **out, char *err, size_t errlen);
/*
 * Fits the two signals x0, x1 of n samples each, sample i at
 * t = t_mid + (i - (n - 1) / 2) / rate. Never allocates; a degenerate input
 * (non-finite samples, zero RMS, no convergence, f outside the band) gives
 * r->ok = 0 with the numbers that could be found (NAN otherwise).
 */
void ident_dsfit_execute(ident_dsfit *h, const double *x0, const double *x1,
                         ident_dsfit_result *r);
void ident_dsfit_destroy(ident_dsfit *h);


#define IDENT_CHAR_MAX_WHEELS 4
#define IDENT_CHAR_MAX_REASONS 12
#define IDENT_CHAR_REASON_LEN 320

/* Verdict vocabulary of DESIGN.md section 7. */
typedef enum ident_verdict {
    IDENT_VERDICT_NONE = 0,
    IDENT_VERDICT_DAMPED,
    IDENT_VERDICT_FORCED,
    IDENT_VERDICT_OTHER,
    IDENT_VERDICT_SHIMMY
} ident_verdict;
/* "none", "damped", "forced", "other", "shimmy"; NULL out of range. */
const char *ident_verdict_name(ident_verdict v);

/*
 * The rule that decided a verdict (step 7), kept as data next to the
 * sentence that states it (reasons[rule_reason] of the event or the
 * result), so that a report, a comparison or a screening can tell why
 * without reading the sentence.
 */
typedef enum ident_verdict_rule {
    IDENT_RULE_NONE = 0,          /* not decided (no event judged yet) */
    /* an event's verdict */
    IDENT_RULE_FORCED_CHECK,      /* forced: locked to the wheel rotation */
    IDENT_RULE_GROWTH,            /* damped: growth <= growth_threshold_per_s */
    IDENT_RULE_ENERGY,            /* shimmy or other: W of the reference model */
    /* the recording's verdict */
    IDENT_RULE_TOO_SHORT,         /* none: fewer windows than an event needs */
    IDENT_RULE_NO_USABLE,         /* none: no usable window */
    IDENT_RULE_TOO_LITTLE_USABLE, /* none: fewer usable windows than an event needs */
    IDENT_RULE_NO_OSCILLATION,    /* none: no event above the thresholds */
    IDENT_RULE_WORST_EVENT,       /* the first of shimmy > other > forced > damped
                                     among the events */
    IDENT_RULE_N
} ident_verdict_rule;
/* "none", "forced_check", "growth", "energy", "too_short", "no_usable_window",
 * "too_little_usable", "no_oscillation", "worst_event"; NULL out of range. */
const char *ident_verdict_rule_name(ident_verdict_rule r);

/* Settings (ident_char_params_init sets the defaults given here). */
typedef struct ident_char_params {
    ident_dsfit_params fit;    /* band 5-40 Hz, also the f_dom search band */
    double window_cycles;      /* window length in periods of f_dom, >= 1; 4 */
    double hop_cycles;         /* hop in periods, > 0; 1 */
    double window_s, hop_s;    /* > 0: lengths in s instead (NAN: from cycles) */
    double f_dom_hz;           /* > 0: dominant frequency given (NAN: Welch) */
    double welch_segment_s;    /* f_dom Welch segment length (s), > 0; 2 */
    double v_min_mps;          /* lowest usable mean ground speed, > 0; 2 m/s */
    double min_amp_psi_rad;    /* oscillation present: yaw amplitude >= this;
                                  0.05 deg (quiet scenario: < 0.01 deg) */
    double min_r2;             /* and joint R^2 >= this, 0..1; 0.8 */
    size_t min_event_windows;  /* shortest event, >= 1; 3 */
    size_t growth_min_windows; /* shortest run for the envelope fit, >= 2; 5 */
    double growth_rms_tol;     /* ln-amplitude residual RMS of that run; 0.1 */
    double lock_tol;           /* forced: relative frequency match; 0.02 */
    int lock_harmonics;        /* forced: harmonics 1..n of the wheel
                                  rotation, 1..8; 2 */
    double lock_fraction;      /* forced: fraction of windows locked; 0.7 */
    double wheel_min_hz;       /* a wheel turning slower is not used; 0.5 */
    double growth_threshold_per_s; /* damped when growth <= this; -0.1 */
    model_tyre_model reference;    /* verdict model; straight tangent */
    model_tyre_params tyre;        /* a (> 0), sigma, t_p (m) and overrides;
                                      init: NAN (must be set). With a per
                                      sample (ident_char_input.a_m) tyre.a is
                                      the nominal a */
    model_tyre_box box;            /* robustness box; default box */
    /* tyre load: with a per sample, each window (event) uses its own a,
     * and sigma (t_p) keeps the ratio tyre.sigma / tyre.a (tyre.t_p /
     * tyre.a) when sigma_follows_a (t_p_follows_a) is 1, else stays in m.
     * Default 1 (the thesis gives both as multiples of a). */
    int sigma_follows_a, t_p_follows_a;
    /* cost: the spectral gate (step 2a) and the fit threads. gate_factor
     * K >= 0 (0: fit every window), default 4; threads: windows fitted on
     * this many threads, 0 = one per CPU (default); the results do not
     * depend on it (not a settings row). */
    double gate_factor;
    size_t threads;
} ident_char_params;
void ident_char_params_init(ident_char_params *p);

/*
 * The input: n uniform samples from t0_s at rate_hz. Arrays are borrowed
 * (not copied, not modified).
 *   y_c    contact-centre lateral displacement (m), n values
 *   psi    yaw angle (rad), n values
 *   v      ground speed (m/s), n values, NaN where unknown; NULL: none (error)
 *   reason per-sample reason bits (IDENT_CHAR_*), n values; NULL: all usable
 *   wheel_hz[w] rotation frequency Omega / 2 pi of wheel w (Hz), n values,
 *          NaN where unknown; n_wheels <= IDENT_CHAR_MAX_WHEELS (0: no check)
 *   a_m    tyre load: half contact length per sample (m), n values, NaN
 *          where unknown; NULL: p->tyre.a throughout. A window's a is the
 *          mean of its finite values (none: reason IDENT_CHAR_NO_A); an
 *          event's a the median of its windows'. lambda/a, eta/a, W and the
 *          circles use the window's (event's) a.
 */
typedef struct ident_char_input {
    size_t n;
    double t0_s, rate_hz;
    const double *y_c, *psi, *v;
    const unsigned char *reason;
    size_t n_wheels;
    const double *wheel_hz[IDENT_CHAR_MAX_WHEELS];
    const double *a_m; /* tyre load */
} ident_char_input;

/* One row of the characteristics table (DESIGN.md section 7). */
typedef struct ident_char_window {
    size_t i0, n;             /* first sample, sample count */
    double t_start_s, t_end_s, t_mid_s;
    double f_hz, v_mps, lambda_m, a_m, lambda_over_a;
    double amp_y_m, amp_psi_rad, eta_m, eta_over_a, xi_deg;
    double growth_per_s, damping_ratio;
    double w_over_a[MODEL_TYRE_N_MODELS]; /* W / (a_m^2 C_f,alpha a) */
    double f_se_hz, eta_se_m, xi_se_deg, growth_se_per_s, amp_psi_se_rad;
    double r2_y, r2_psi, r2;
    double f0_hz;             /* spectral start value */
    double wheel_hz[IDENT_CHAR_MAX_WHEELS]; /* mean over the window (NAN) */
    int locked_harmonic;      /* 0 none, else h of the first locked wheel */
    int locked_wheel;         /* that wheel, -1 none */
    int fit_ok;               /* converged, f in the band; else the fitted
                                 fields are NAN */
    int present;              /* oscillation present (thresholds met) */
    int usable;               /* reasons == 0 */
    unsigned reasons;         /* IDENT_CHAR_* bits found in the window */
    long event;               /* index into events, -1 none */
    int yaw_only;             /* fitted on psi alone (lateral invalid here):
                                 f, growth, yaw amplitude; no eta, xi, W */
    int gated;                /* not fitted: the spectral gate found too
                                 little yaw energy for an oscillation of
                                 min_amp_psi_rad (fit fields NAN, fit_ok 0,
                                 present 0) */
    double rms_psi_rad;       /* yaw RMS about its mean over the window (rad;
                                 NAN when psi is not finite throughout) */
} ident_char_window;

/* Median, range and standard error of a quantity over an event. */
typedef struct ident_char_stat {
    double median, min, max, se; /* se: standard error of the median */
} ident_char_stat;

typedef struct ident_char_event {
    size_t first, last;       /* window indices (inclusive) */
    double t_start_s, t_end_s;
    ident_char_stat f_hz, v_mps, lambda_m, lambda_over_a, eta_m, eta_over_a, xi_deg,
        amp_y_m, amp_psi_rad;
    double a_m;               /* median of the windows' a (m) */
    double a_min_m, a_max_m;  /* tyre load: range of the windows' a (m) */
    double growth_per_s, growth_se_per_s;  /* envelope log-linear fit */
    double growth_t0_s, growth_t1_s;       /* span used for it (t_mid) */
    size_t growth_windows;
    size_t yaw_only_windows;  /* windows of the event fitted on psi alone */
    double peak_psi_rad, t_peak_psi_s; /* largest |psi| over the span (rad, s) */
    double peak_y_c_m, t_peak_y_c_s;   /* largest |y_c| over the span (m, s),
                                          NAN where y_c is invalid throughout */
    long decay_of;            /* index of the event this one is the decay of,
                                 -1 when a new occurrence */
    double damping_ratio, damping_ratio_se; /* -g / (2 pi f_median) */
    int wheel_data;           /* windows with wheel data */
    double lock_fraction;     /* of those, the fraction locked (NAN: none) */
    int lock_harmonic;        /* most frequent locked harmonic (0 none) */
    model_tyre_assessment assess[MODEL_TYRE_N_MODELS];
    ident_verdict verdict;
    ident_verdict_rule rule;  /* what decided verdict */
    size_t rule_reason;       /* reasons[rule_reason] states it */
    size_t n_reasons;
    char reasons[IDENT_CHAR_MAX_REASONS][IDENT_CHAR_REASON_LEN];
} ident_char_event;

/* Caller-owned result (ident_char_result_init / _release). */
typedef struct ident_char_result {
    double f_dom_hz;            /* dominant frequency used for the windows */
    double window_s, hop_s;     /* as used */
    size_t window_n, hop_n;     /* in samples */
    size_t n_windows;
    ident_char_window *windows; /* owned */
    size_t n_events;
    ident_char_event *events;   /* owned */
    size_t n_usable, n_present; /* usable windows; usable and present */
    unsigned unusable_reasons;  /* union of the reasons of unusable windows */
    double max_amp_psi_quiet_rad; /* largest yaw amplitude of the usable
                                     windows outside events whose fit
                                     converged in the band (NAN: none): the
                                     margin to min_amp_psi_rad */
    size_t n_wheels;            /* wheel-speed signals given */
    /* spectral gate (step 2a) */
    double gate_rms_psi_rad;    /* windows with a yaw RMS below this were not
                                   fitted: min_amp_psi_rad / (sqrt(2) K); NAN
                                   when the gate is off */
    size_t n_gated;             /* windows not fitted by the gate */
    double max_amp_psi_gated_rad; /* bound on the yaw amplitude of the gated
                                     usable windows: sqrt(2) K times their
                                     largest yaw RMS (< min_amp_psi_rad; NAN:
                                     none gated) */
    ident_verdict verdict;
    ident_verdict_rule rule;    /* what decided verdict */
    size_t rule_reason;         /* reasons[rule_reason] states it */
    size_t n_reasons;
    char reasons[IDENT_CHAR_MAX_REASONS][IDENT_CHAR_REASON_LEN];
} ident_char_result;

void ident_char_result_init(ident_char_result *r);
void ident_char_result_release(ident_char_result *r);

/*
 * The whole analysis (steps 1-7). out must be initialised; it is released
 * first. Errors (SHIMMY_ERR_INVALID, naming the parameter or input): invalid
 * parameters; no ground speed (v == NULL, or no finite sample of v); fewer
 * samples than one window.
 * A record without a usable window or event is not an error: verdict none,
 * with the reason in out->reasons.
 */
shimmy_status ident_char_analyse(const ident_char_input *in, const ident_char_params *p,
                                 ident_char_result *out, char *err, size_t errlen);

/* The scalar fields of ident_char_params as rows (common/params.h): key
 * (as in the JSON settings), unit, range, help; the options of `identify`
 * are its SHIMMY_P_OPTION rows. */
extern const shimmy_param ident_char_params_table[];
extern const size_t ident_char_params_table_n;

/* Validates p (message names the field): every row of the table, then the
 * band against the rate, hop <= window, the tyre parameters. */
shimmy_status ident_char_params_check(const ident_char_params *p, double rate_hz,
                                      char *err, size_t errlen);

/*
 * The characteristics table as CSV (DESIGN.md section 7 columns in order,
 * W_<model> per model, then f_stderr_hz, eta_stderr_m, xi_stderr_deg,
 * growth_stderr_per_s, amp_psi_stderr_deg, r2_y, r2_psi, r2, f_start_hz
 * (spectral start of the fit), wheel_<i>_hz (i = 1..n_wheels: mean rotation
 * frequency), locked_harmonic (0: not locked), fit_ok, present, usable (0/1),
 * reason (ident_char_reason_text), event (1-based number, empty: none));
 * empty cells for NaN (a window whose fit did not converge to a frequency
 * in the band has no fitted numbers, only f_start_hz and the wheel and
 * reason columns). ident_char_write_csv writes it atomically to path ("-":
 * stdout).
 */
shimmy_status ident_char_write_csv_stream(const ident_char_result *r, FILE *fp);
shimmy_status ident_char_write_csv(const ident_char_result *r, const char *path,
                                   char *err, size_t errlen);

/*
 * The JSON summary of DESIGN.md section 7 (schema tests/schema/
 * summary.schema.json) as a jansson object (new reference, caller owns;
 * NULL when out of memory): version, verdict, reasons, settings
 * ("characteristics": every parameter of p), windows (counts), events[].
 * The caller adds "recording" and further settings (e.g. "motion").
 */
struct json_t;
struct json_t *ident_char_summary_json(const ident_char_result *r,
                                       const ident_char_params *p);

#endif /* SHIMMY_IDENTIFY_CHARACTERISTICS_H */
