/*
 * char_params.c - the settings of the characteristics and verdict stage,
 * their documented defaults (identify/characteristics.h) and validation; names of the
 * reason codes and verdicts.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "identify/char_internal.h"

#define ROW(key, unit, type, field, lo, hi, flags, scale, help)                       \
    {key, unit, SHIMMY_P_##type, offsetof(ident_char_params, field), lo, hi, flags, scale, \
     help}
#define OPEN_LO SHIMMY_P_LO_OPEN
#define NAN_OK SHIMMY_P_NAN_OK
#define OPTION SHIMMY_P_OPTION

/* The scalar settings, in the order of the JSON summary's settings. The
 * defaults are those of ident_char_params_init. */
const shimmy_param ident_char_params_table[] = {
    ROW("window_cycles", "", DOUBLE, window_cycles, 1, 100, OPTION, 0,
        "window length in periods of the dominant frequency"),
    ROW("hop_cycles", "", DOUBLE, hop_cycles, 0, 100, OPEN_LO | OPTION, 0,
        "hop between windows in periods of the dominant frequency"),
    ROW("window_s_given", "s", DOUBLE, window_s, 0, INFINITY, OPEN_LO | NAN_OK, 0,
        "window length in seconds instead of periods"),
    ROW("hop_s_given", "s", DOUBLE, hop_s, 0, INFINITY, OPEN_LO | NAN_OK, 0,
        "hop in seconds instead of periods"),
    ROW("dominant_frequency_given_hz", "Hz", DOUBLE, f_dom_hz, 0, INFINITY, OPEN_LO | NAN_OK,
        0, "dominant frequency given instead of the Welch peak"),
    ROW("welch_segment_s", "s", DOUBLE, welch_segment_s, 0, INFINITY, OPEN_LO, 0,
        "Welch segment length for the dominant frequency"),
    ROW("v_min_mps", "m/s", DOUBLE, v_min_mps, 0, INFINITY, OPEN_LO, 0,
        "lowest usable mean ground speed of a window"),
    ROW("min_amp_psi_deg", "deg", DOUBLE, min_amp_psi_rad, 0, INFINITY, 0, M_PI / 180.0,
        "oscillation present: yaw amplitude at least this"),
    ROW("min_r2", "", DOUBLE, min_r2, 0, 1, 0, 0,
        "oscillation present: joint fit quality R^2 at least this"),
    ROW("min_event_windows", "", SIZE, min_event_windows, 1, INFINITY, 0, 0,
        "shortest event in windows"),
    ROW("growth_min_windows", "", SIZE, growth_min_windows, 2, INFINITY, 0, 0,
        "shortest run of windows for the envelope growth fit"),
    ROW("growth_rms_tol", "", DOUBLE, growth_rms_tol, 0, INFINITY, OPEN_LO, 0,
        "ln-amplitude residual RMS of that run at most this"),
    ROW("growth_threshold_per_s", "1/s", DOUBLE, growth_threshold_per_s, -INFINITY, INFINITY,
        0, 0, "damped when the growth rate is at most this"),
    ROW("lock_tol", "", DOUBLE, lock_tol, 0, 0.5, OPEN_LO | SHIMMY_P_HI_OPEN, 0,
        "forced: relative match of f to a wheel harmonic"),
    ROW("lock_harmonics", "", INT, lock_harmonics, 1, 8, 0, 0,
        "forced: harmonics 1..n of the wheel rotation checked"),
    ROW("lock_fraction", "", DOUBLE, lock_fraction, 0, 1, OPEN_LO, 0,
        "forced: fraction of the windows with wheel speed that are locked"),
    ROW("wheel_min_hz", "Hz", DOUBLE, wheel_min_hz, 0, INFINITY, 0, 0,
        "a wheel turning slower is not used for the forced check"),
    ROW("gate_factor", "", DOUBLE, gate_factor, 0, 1000, 0, 0,
        "spectral gate: a window is fitted only when sqrt(2) x this x its yaw RMS "
        "reaches min_amp_psi (0: fit every window)"),
};
const size_t ident_char_params_table_n =
    sizeof ident_char_params_table / sizeof ident_char_params_table[0];

void ident_char_params_init(ident_char_params *p)
{
    memset(p, 0, sizeof *p);
    ident_dsfit_params_init(&p->fit);
    p->window_cycles = 4.0;
    p->hop_cycles = 1.0;
    p->window_s = NAN;
    p->hop_s = NAN;
    p->f_dom_hz = NAN;
    p->welch_segment_s = 2.0;
    p->v_min_mps = 2.0;
    /* Noise of the reconstructed yaw in the quiet scenario stays below
     * 0.01 deg; real events start at 0.15 deg or more. */
    p->min_amp_psi_rad = 0.05 * M_PI / 180.0;
    p->min_r2 = 0.8;
    p->min_event_windows = 3;
    p->growth_min_windows = 5;
    p->growth_rms_tol = 0.1;
    p->lock_tol = 0.02;
    p->lock_harmonics = 2;
    p->lock_fraction = 0.7;
    p->wheel_min_hz = 0.5;
    p->growth_threshold_per_s = -0.1;
    p->reference = MODEL_TYRE_STRAIGHT_TANGENT;
    model_tyre_params_init(&p->tyre, NAN, NAN, NAN);
    model_tyre_box_init(&p->box);
    p->sigma_follows_a = p->t_p_follows_a = 1; /* tyre load */
    p->gate_factor = 4.0; /* identify/NOTES.md, "Spectral gate" */
    p->threads = 0;
}

/* tyre load: the tyre parameters at half contact length a (m, > 0). */
void char_tyre_at(const ident_char_params *p, double a, model_tyre_params *out)
{
    *out = p->tyre;
    if (a == p->tyre.a)
        return; /* bit for bit the nominal parameters */
    out->a = a;
    if (p->sigma_follows_a)
        out->sigma = p->tyre.sigma / p->tyre.a * a;
    if (p->t_p_follows_a)
        out->t_p = p->tyre.t_p / p->tyre.a * a;
}

#define BAD(...) shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, __VA_ARGS__)

shimmy_status ident_char_params_check(const ident_char_params *p, double rate_hz,
                                      char *err, size_t errlen)
{
    if (!(isfinite(rate_hz) && rate_hz > 0))
        return BAD("sample rate %g Hz: must be > 0", rate_hz);
    const ident_dsfit_params *f = &p->fit;
    if (!(f->band_lo_hz > 0 && f->band_hi_hz > f->band_lo_hz &&
          f->band_hi_hz < 0.5 * rate_hz))
        return BAD("shimmy band %g-%g Hz: need 0 < low < high < half the sample rate "
                   "(%g Hz)",
                   f->band_lo_hz, f->band_hi_hz, 0.5 * rate_hz);
    /* every scalar against its row; then what depends on several fields */
    shimmy_status st = shimmy_param_check(ident_char_params_table, ident_char_params_table_n,
                                          p, "characteristics", err, errlen);
    if (st != SHIMMY_OK)
        return st;
    if (!(p->hop_cycles <= p->window_cycles))
        return BAD("hop of %g cycles: must be > 0 and at most the window (%g cycles)",
                   p->hop_cycles, p->window_cycles);
    if (!isnan(p->f_dom_hz) && !(p->f_dom_hz < 0.5 * rate_hz))
        return BAD("dominant frequency %g Hz: must be in (0, %g) Hz", p->f_dom_hz,
                   0.5 * rate_hz);
    if ((int)p->reference < 0 || p->reference >= MODEL_TYRE_N_MODELS)
        return BAD("reference tyre model %d: unknown", (int)p->reference);
    if (!(p->tyre.a > 0 && isfinite(p->tyre.a)))
        return BAD("half contact length a = %g m: must be > 0 (give it in the gear "
                   "file's [tyre] section)",
                   p->tyre.a);
    if (!(p->tyre.sigma > 0 && isfinite(p->tyre.sigma)))
        return BAD("relaxation length sigma = %g m: must be > 0", p->tyre.sigma);
    if (!(p->tyre.t_p >= 0 && isfinite(p->tyre.t_p)))
        return BAD("pneumatic trail t_p = %g m: must be >= 0", p->tyre.t_p);
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        model_tyre t;
        st = model_tyre_bind(&t, (model_tyre_model)m, &p->tyre, err, errlen);
        if (st)
            return st;
    }
    return SHIMMY_OK;
}

static const char *const reason_names[IDENT_CHAR_N_REASONS] = {
    "lateral_invalid", "yaw_invalid", "unreliable", "no_speed", "nonfinite", "low_speed",
    "no_contact_length"};

const char *ident_char_reason_name(unsigned bit_index)
{
    return bit_index < IDENT_CHAR_N_REASONS ? reason_names[bit_index] : NULL;
}

void ident_char_reason_text(unsigned reasons, char *buf, size_t len)
{
    if (len == 0)
        return;
    buf[0] = '\0';
    if (reasons == 0) {
        snprintf(buf, len, "ok");
        return;
    }
    size_t used = 0;
    for (unsigned i = 0; i < IDENT_CHAR_N_REASONS; i++) {
        if (!(reasons & (1u << i)))
            continue;
        int k = snprintf(buf + used, len - used, "%s%s", used ? "+" : "", reason_names[i]);
        if (k < 0 || (size_t)k >= len - used)
            return;
        used += (size_t)k;
    }
}

const char *ident_verdict_name(ident_verdict v)
{
    static const char *const names[] = {"none", "damped", "forced", "other", "shimmy"};
    return (int)v >= 0 && (int)v <= IDENT_VERDICT_SHIMMY ? names[v] : NULL;
}

const char *ident_verdict_rule_name(ident_verdict_rule r)
{
    static const char *const names[IDENT_RULE_N] = {
        "none",           "forced_check",      "growth",
        "energy",         "too_short",         "no_usable_window",
        "too_little_usable", "no_oscillation", "worst_event"};
    return (int)r >= 0 && r < IDENT_RULE_N ? names[r] : NULL;
}
