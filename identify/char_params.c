/*
 * char_params.c - the settings of the characteristics and verdict stage,
 * their documented defaults (identify/characteristics.h) and validation; names of the
 * reason codes and verdicts.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "identify/char_internal.h"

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
    if (!(p->window_cycles >= 1 && p->window_cycles <= 100))
        return BAD("window of %g cycles: must be in [1, 100]", p->window_cycles);
    if (!(p->hop_cycles > 0 && p->hop_cycles <= p->window_cycles))
        return BAD("hop of %g cycles: must be > 0 and at most the window (%g cycles)",
                   p->hop_cycles, p->window_cycles);
    if (!isnan(p->window_s) && !(p->window_s > 0 && isfinite(p->window_s)))
        return BAD("window %g s: must be > 0", p->window_s);
    if (!isnan(p->hop_s) && !(p->hop_s > 0 && isfinite(p->hop_s)))
        return BAD("hop %g s: must be > 0", p->hop_s);
    if (!isnan(p->f_dom_hz) && !(p->f_dom_hz > 0 && p->f_dom_hz < 0.5 * rate_hz))
        return BAD("dominant frequency %g Hz: must be in (0, %g) Hz", p->f_dom_hz,
                   0.5 * rate_hz);
    if (!(p->welch_segment_s > 0 && isfinite(p->welch_segment_s)))
        return BAD("Welch segment %g s: must be > 0", p->welch_segment_s);
    if (!(p->v_min_mps > 0 && isfinite(p->v_min_mps)))
        return BAD("minimum speed %g m/s: must be > 0", p->v_min_mps);
    if (!(p->min_amp_psi_rad >= 0 && isfinite(p->min_amp_psi_rad)))
        return BAD("minimum yaw amplitude %g rad: must be >= 0", p->min_amp_psi_rad);
    if (!(p->min_r2 >= 0 && p->min_r2 <= 1))
        return BAD("minimum fit quality R^2 %g: must be in [0, 1]", p->min_r2);
    if (p->min_event_windows < 1)
        return BAD("minimum event length %zu windows: must be >= 1", p->min_event_windows);
    if (p->growth_min_windows < 2)
        return BAD("growth fit run of %zu windows: must be >= 2", p->growth_min_windows);
    if (!(p->growth_rms_tol > 0 && isfinite(p->growth_rms_tol)))
        return BAD("growth fit tolerance %g: must be > 0", p->growth_rms_tol);
    if (!(p->lock_tol > 0 && p->lock_tol < 0.5))
        return BAD("lock tolerance %g: must be in (0, 0.5)", p->lock_tol);
    if (p->lock_harmonics < 1 || p->lock_harmonics > 8)
        return BAD("lock harmonics %d: must be in 1..8", p->lock_harmonics);
    if (!(p->lock_fraction > 0 && p->lock_fraction <= 1))
        return BAD("lock fraction %g: must be in (0, 1]", p->lock_fraction);
    if (!(p->wheel_min_hz >= 0 && isfinite(p->wheel_min_hz)))
        return BAD("minimum wheel frequency %g Hz: must be >= 0", p->wheel_min_hz);
    if (!isfinite(p->growth_threshold_per_s))
        return BAD("growth threshold %g 1/s: must be finite", p->growth_threshold_per_s);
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
        shimmy_status st = model_tyre_bind(&t, (model_tyre_model)m, &p->tyre, err, errlen);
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
