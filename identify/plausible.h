/*
 * identify/plausible.h - does the gear file fit the recording? Plausibility
 * checks of every analysis and of `shimmy info --gear`, the roll bound and
 * the axis sensitivity of the verdict (issue 13).
 *
 * Contents: ident_plaus_params, ident_plaus (plain struct, no memory),
 * ident_plaus_gear, ident_plaus_recording, ident_plaus_roll_bound,
 * ident_plaus_axis_run, ident_plaus_changed_item, ident_plaus_json.
 */
#ifndef SHIMMY_IDENTIFY_PLAUSIBLE_H
#define SHIMMY_IDENTIFY_PLAUSIBLE_H

#include <stddef.h>

#include "common/common.h"
#include "identify/characteristics.h"
#include "ingest/ingest.h"

/* ========================================================= plausibility == */
/*
 * Checks that a gear file fits its recording (issue 13: the slips that flip
 * a verdict silently), run by every analysis and by `shimmy info --gear`.
 * Every finding is a sentence with the numbers; an ERROR stops the analysis
 * (the file cannot be right), a WARNING is reported, a NOTE says what could
 * not be checked or how sensitive the answer is.
 *  - position: a sensor farther than position_warn_m from the axle centre
 *    (warning: "looks like mm", with the metre values it would have), or
 *    than position_error_m (error: no landing gear is that large).
 *  - longitudinal: each accelerometer whose axis is mostly along x, its
 *    low-frequency reading (means over bins of bin_s) against the ground
 *    speed's rate of change n_x dV/dt over the bins where V > v_min_mps:
 *    gain k = sum(A P) / sum(P^2) (through the origin: a sensor bias counts
 *    against it). k < 0: the x axis is reversed (warning); |k - 1| >
 *    gain_tol: unit or scale (warning). Not checked when the RMS of P is
 *    below decel_min_mps2 (a steady roll gives nothing to compare).
 *  - wheel_speed: each wheel_speed channel x [gear] rolling_radius against
 *    the ground_speed channel, median of the bin ratios after spin-up (the
 *    first bin reaching 0.9 of the median ratio of the turning bins, plus
 *    one bin); warning beyond wheel_tol.
 *  - residual: in a redundant layout (more sensors than solved unknowns) the
 *    per-sample least-squares residual of each sensor (readings high-passed
 *    by removing a centred 0.25 s moving mean), relative to its reading;
 *    with two or more redundant sensors the one whose standardised residual
 *    r_i / sqrt(1 - h_ii) stands out (> 2 x the next) is named.
 *  - roll: when roll is not observable, the bound of how far eta and xi of
 *    the decisive event could move for a roll amplitude up to roll_ratio x
 *    the yaw amplitude at any phase (below).
 *  - axis: the analysis re-run with each layout sensor's axis reversed in
 *    turn; a changed verdict is named ("with ACC_JD_Y reversed the event
 *    would be outside the circle (verdict other): check its mounting"); and
 *    once with every sensor's y position negated (the sides swapped, as a
 *    gear file written in aircraft body axes would have them).
 *
 * Roll bound. An unmodelled roll phi adds the layout's roll column D_r to
 * the readings, so the solved unknowns become u + S D_r phi (S the solve
 * matrix): y_axle,est = y_axle + c_y phi, psi_est = psi + c_psi phi, and
 * y_c = y_axle + R phi is estimated as y_c - (R - c_y) phi. With phasors
 * Z = eta e^{j xi} = Y_c / Psi and w = Phi / Psi (roll per yaw):
 *     Z_true = Z_est (1 + c_psi w) + (R - c_y) w,
 * a disk of radius rho |Z_est c_psi + R - c_y| about Z_est for |w| <= rho:
 * eta within |Z_est| -+ that radius, xi within +- asin(radius / |Z_est|).
 * The roll per yaw that would reach the reference model's W = 0 circle is
 * the distance of the point to the circle over |Z_est c_psi + R - c_y|.
 * Default rho 0.5: the synthetic roll scenario uses 0.25-0.45.
 */
typedef enum ident_plaus_level {
    IDENT_PLAUS_NOTE = 0,
    IDENT_PLAUS_WARNING,
    IDENT_PLAUS_ERROR
} ident_plaus_level;

/* "note", "warning", "error". */
const char *ident_plaus_level_name(ident_plaus_level level);

typedef struct ident_plaus_params {
    double position_warn_m;  /* > 0; default 3 m */
    double position_error_m; /* > position_warn_m; default 20 m */
    double bin_s;            /* bin length of the low-frequency checks (s) > 0;
                                default 0.5 */
    double v_min_mps;        /* bins with V above this are compared; default 5 */
    double decel_min_mps2;   /* least RMS of n_x dV/dt to check; default 0.3 */
    double gain_tol;         /* longitudinal gain tolerance; default 0.5 */
    double wheel_tol;        /* wheel-speed ratio tolerance; default 0.1 */
    double residual_tol;     /* relative residual warned about; default 0.25 */
    double roll_ratio;       /* plausible roll per yaw amplitude; default 0.5 */
    int axis_sensitivity;    /* 1: re-run with each axis reversed (default) */
    int axis_reuse;          /* 1: the re-runs take the readings on the common
                                grid and the operating data from the analysis
                                (ident_motion_reuse: the same results, bit for
                                bit; default); 0: each re-run computes them */
    size_t threads;          /* re-runs computed at once, each on its own
                                thread (the caller's included), the first
                                already while the caller characterises the
                                analysis itself (ident_plaus_axis_start);
                                0 = one per online CPU (default), 1 = one
                                after another on the caller's thread. The
                                results do not depend on it, bit for bit.
                                With more than one, each re-run's own motion
                                and fit threads are 1 (they would only
                                oversubscribe the cores); memory: up to
                                `threads` re-run results (motion and windows
                                of the record) are held at once, beside the
                                analysis', and only as many as keep the
                                extra ones within
                                IDENT_PLAUS_AXIS_PARALLEL_BYTES (a long
                                record's re-runs run one after another, so
                                that its peak does not grow). `shimmy
                                screen` sets 1 (one worker per core). Not a
                                settings row. */
} ident_plaus_params;

/* The memory bound of the concurrent re-runs: a re-run in flight holds about
 * IDENT_PLAUS_AXIS_SAMPLE_BYTES per motion sample (its motion block, 4
 * doubles and the valid bits, the integration's padded input and output of
 * two components and their detrended copies, the characteristics'
 * scratch: 10 doubles, rounded up); the re-runs beside the first may hold
 * IDENT_PLAUS_AXIS_PARALLEL_BYTES together. 256 MiB / 80 B: a second
 * re-run at once up to 3.3 M samples (27 minutes at 2048 Hz), one after
 * another beyond. */
#define IDENT_PLAUS_AXIS_SAMPLE_BYTES ((size_t)80)
#define IDENT_PLAUS_AXIS_PARALLEL_BYTES ((size_t)256 * 1024 * 1024)

void ident_plaus_params_init(ident_plaus_params *p);

#define IDENT_PLAUS_MAX 24
#define IDENT_PLAUS_TEXT 512
#define IDENT_PLAUS_NAME 64

typedef struct ident_plaus_item {
    ident_plaus_level level;
    char check[16];                /* "position", "longitudinal", "wheel_speed",
                                      "residual", "roll", "axis" */
    char channel[IDENT_PLAUS_NAME];/* the channel concerned, "" none */
    char text[IDENT_PLAUS_TEXT];   /* the sentence, with the numbers */
} ident_plaus_item;

/* One re-run of the axis sensitivity. */
typedef struct ident_plaus_axis {
    char channel[IDENT_PLAUS_NAME];
    int ok;                  /* 0: the re-run failed (verdict not known) */
    ident_verdict verdict;   /* recording verdict with this axis reversed */
    double eta_m, xi_deg;    /* of its decisive event, NAN when none */
    int changed;             /* verdict differs from the analysis' */
} ident_plaus_axis;

typedef struct ident_plaus_roll {
    int computed;            /* 1: roll not observable and an event to bound */
    size_t event;            /* index of the event bounded */
    double ratio;            /* rho used */
    double c_y_m, c_psi;     /* layout coefficients (m/rad, rad/rad) */
    double k_m;              /* R - c_y (m): y_c error per radian of roll */
    double radius_m;         /* rho |Z c_psi + k| (m) */
    double eta_min_m, eta_max_m, xi_min_deg, xi_max_deg;
    double inside_fraction;  /* of the phases at |w| = rho, on the unstable
                                side of the reference circle (NAN: unknown) */
    double ratio_to_cross;   /* |w| that reaches the circle (NAN: unknown) */
} ident_plaus_roll;

/* Result (plain struct, no memory owned). */
typedef struct ident_plaus {
    size_t n;
    ident_plaus_item items[IDENT_PLAUS_MAX];
    size_t n_axis;
    ident_plaus_axis axis[IDENT_PLAUS_MAX];
    /* the re-run with every sensor's y position negated (the inboard and
     * outboard sides swapped, as a gear file in aircraft body axes, y to the
     * right, would have them); channel "" (ok 0: not run) */
    ident_plaus_axis mirror_y;
    ident_plaus_roll roll;
} ident_plaus;

/* Appends (as a note, when there is room) the sentence of a re-run whose
 * verdict differs from was: with one axis reversed (check "axis", channel)
 * or with the sides swapped (check "frame", channel NULL), with ax's eta and
 * xi when known. Used by the whole-record and the segmented analysis. */
void ident_plaus_changed_item(ident_plaus *out, const ident_plaus_axis *ax,
                              const char *channel, ident_verdict was);

void ident_plaus_init(ident_plaus *pl);
/* Highest level among the items, -1 when there are none. */
int ident_plaus_worst(const ident_plaus *pl);
/* Position checks of the gear file's sensors (appended to out). */
void ident_plaus_gear(const ingest_gear *gear, const ident_plaus_params *p, ident_plaus *out);
/* Longitudinal, wheel-speed and residual checks against a recording
 * converted by ingest_gear_apply (appended to out). Returns
 * SHIMMY_ERR_NOMEM when out of memory (the checks are then incomplete: the
 * caller says "out of memory"), SHIMMY_OK otherwise (a check that does not
 * apply says why in a note). */
shimmy_status ident_plaus_recording(const ingest_recording *rec, const ingest_gear *gear,
                                    const ident_plaus_params *p, ident_plaus *out);
/* The roll bound into out->roll (and a sentence), for an analysis done.
 * SHIMMY_ERR_NOMEM when out of memory, SHIMMY_OK otherwise. */
struct ident_analysis;
shimmy_status ident_plaus_roll_bound(const struct ident_analysis *a, const ingest_gear *gear,
                                     const ident_plaus_params *p, ident_plaus *out);
/* JSON of everything (new reference, caller owns; NULL when out of memory):
 * {"checks": [{level, check, channel, text}], "axis_sensitivity": [...],
 *  "roll_bound": {...} or null}. */
struct json_t *ident_plaus_json(const ident_plaus *pl);
/* The axis sensitivity of an analysis a done by ident_analysis_run with
 * (rec, gear, p): fills a->plaus.axis and appends a sentence per changed
 * verdict (or one saying none changed). reuse: filled by a's motion
 * (ident_motion_compute_reuse), taken by every re-run; NULL or not filled:
 * each re-run computes everything. Fails only when out of memory. */
struct ident_analysis_params;
struct ident_motion_reuse;
shimmy_status ident_plaus_axis_run(const ingest_recording *rec, const ingest_gear *gear,
                                   const struct ident_analysis_params *p,
                                   struct ident_analysis *a, struct ident_motion_reuse *reuse,
                                   char *err, size_t errlen);

/*
 * ident_plaus_axis_run in two halves, so that the re-runs overlap the
 * analysis' own characteristics (ident_analysis_run does so):
 *  - _start, once a's motion and tyre parameters (a->params.tyre, from
 *    tyre_from_gear) are known: sets reuse->lean (the re-runs' motions
 *    borrow a's operating data: ident_motion_reuse), makes the re-runs'
 *    gear copies and starts
 *    p->plaus.threads - 1 helper threads, which begin taking re-runs. From
 *    then until _finish, rec, gear, the reuse and a->motion must not change
 *    (the helpers read them); a->result and a->plaus may (they are read by
 *    _finish only). *out: the work (NULL on failure; owned until _finish).
 *    Fails only when out of memory (nothing started then).
 *  - _finish: the caller takes the re-runs left, the helpers are joined,
 *    and a->plaus.axis, mirror_y and the sentences are written in the
 *    re-runs' order, against a->result.verdict, as ident_plaus_axis_run
 *    writes them. a == NULL: the analysis failed; the re-runs not begun are
 *    not run, the helpers are joined and the work freed. Frees w (NULL: no
 *    work, SHIMMY_OK). SHIMMY_ERR_NOMEM when a re-run ran out of memory
 *    (the first in order; a->plaus.n_axis is then 0), else SHIMMY_OK.
 */
typedef struct ident_plaus_axis_work ident_plaus_axis_work;
shimmy_status ident_plaus_axis_start(const ingest_recording *rec, const ingest_gear *gear,
                                     const struct ident_analysis_params *p,
                                     const struct ident_analysis *a,
                                     struct ident_motion_reuse *reuse,
                                     ident_plaus_axis_work **out, char *err, size_t errlen);
shimmy_status ident_plaus_axis_finish(ident_plaus_axis_work *w, struct ident_analysis *a,
                                      char *err, size_t errlen);

#endif /* SHIMMY_IDENTIFY_PLAUSIBLE_H */
