/*
 * char_json.c - the JSON summary of the characteristics stage (DESIGN.md
 * section 7; schema tests/schema/summary.schema.json). Non-finite numbers
 * are null; angles in degrees; units in the key names. Out of memory
 * anywhere gives NULL, never an object without some of its keys.
 */
#include <jansson.h>
#include <math.h>
#include <stdio.h>

#include "identify/char_internal.h"

static json_t *num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

/* Sets key, key_min, key_max, key_stderr from a statistic (scaled).
 * Returns non-zero when a key could not be set (out of memory). */
static int put_stat(json_t *o, const char *key, ident_char_stat s, double scale)
{
    char k[64];
    int bad = json_object_set_new(o, key, num(s.median * scale));
    snprintf(k, sizeof k, "%s_min", key);
    bad |= json_object_set_new(o, k, num(s.min * scale));
    snprintf(k, sizeof k, "%s_max", key);
    bad |= json_object_set_new(o, k, num(s.max * scale));
    snprintf(k, sizeof k, "%s_stderr", key);
    bad |= json_object_set_new(o, k, num(s.se * scale));
    return bad;
}

static json_t *reasons_json(const char (*reasons)[IDENT_CHAR_REASON_LEN], size_t n)
{
    json_t *a = json_array();
    int bad = 0;
    for (size_t i = 0; i < n; i++)
        bad |= json_array_append_new(a, json_string(reasons[i]));
    if (bad) {
        json_decref(a);
        return NULL;
    }
    return a;
}

static json_t *event_json(const ident_char_result *r, const ident_char_event *e,
                          size_t index)
{
    int bad = 0;
    json_t *o = json_object();
    bad |= json_object_set_new(o, "index", json_integer((json_int_t)index + 1));
    bad |= json_object_set_new(o, "t_start_s", num(e->t_start_s));
    bad |= json_object_set_new(o, "t_end_s", num(e->t_end_s));
    bad |=
        json_object_set_new(o, "windows", json_integer((json_int_t)(e->last - e->first + 1)));
    bad |= put_stat(o, "f_hz", e->f_hz, 1);
    bad |= put_stat(o, "v_mps", e->v_mps, 1);
    bad |= put_stat(o, "lambda_m", e->lambda_m, 1);
    bad |= put_stat(o, "lambda_over_a", e->lambda_over_a, 1);
    ident_char_stat a = {e->a_m, e->a_min_m, e->a_max_m, NAN}; /* tyre load */
    bad |= put_stat(o, "a_m", a, 1);
    bad |= put_stat(o, "eta_m", e->eta_m, 1);
    bad |= put_stat(o, "eta_over_a", e->eta_over_a, 1);
    bad |= put_stat(o, "xi_deg", e->xi_deg, 1);
    bad |= put_stat(o, "amp_psi_deg", e->amp_psi_rad, SHIMMY_DEG_PER_RAD);
    bad |= put_stat(o, "amp_y_m", e->amp_y_m, 1);
    bad |= json_object_set_new(o, "peak_psi_deg", num(e->peak_psi_rad * SHIMMY_DEG_PER_RAD));
    bad |= json_object_set_new(o, "t_peak_psi_s", num(e->t_peak_psi_s));
    bad |= json_object_set_new(o, "peak_y_c_m", num(e->peak_y_c_m));
    bad |= json_object_set_new(o, "t_peak_y_c_s", num(e->t_peak_y_c_s));
    bad |= json_object_set_new(o, "yaw_only_windows",
                               json_integer((json_int_t)e->yaw_only_windows));
    bad |= json_object_set_new(o, "decay_of",
                               e->decay_of >= 0 ? json_integer((json_int_t)e->decay_of + 1)
                                                : json_null());
    /* growth: the envelope fit; its _min/_max are the range of the windows'
     * own growth rates (and damping ratios) */
    double gmin = NAN, gmax = NAN, dmin = NAN, dmax = NAN;
    for (size_t k = e->first; k <= e->last; k++) {
        const ident_char_window *w = &r->windows[k];
        if (isfinite(w->growth_per_s)) {
            gmin = isnan(gmin) ? w->growth_per_s : fmin(gmin, w->growth_per_s);
            gmax = isnan(gmax) ? w->growth_per_s : fmax(gmax, w->growth_per_s);
        }
        if (isfinite(w->damping_ratio)) {
            dmin = isnan(dmin) ? w->damping_ratio : fmin(dmin, w->damping_ratio);
            dmax = isnan(dmax) ? w->damping_ratio : fmax(dmax, w->damping_ratio);
        }
    }
    bad |= put_stat(o, "growth_per_s",
                    (ident_char_stat){e->growth_per_s, gmin, gmax, e->growth_se_per_s}, 1);
    bad |= put_stat(o, "damping_ratio",
                    (ident_char_stat){e->damping_ratio, dmin, dmax, e->damping_ratio_se}, 1);
    bad |= json_object_set_new(o, "growth_fit",
                               json_pack("{s:o, s:o, s:I}", "t_start_s", num(e->growth_t0_s),
                                         "t_end_s", num(e->growth_t1_s), "windows",
                                         (json_int_t)e->growth_windows));
    bad |= json_object_set_new(o, "forced_check",
                               json_pack("{s:I, s:o, s:I}", "windows_with_wheel_speed",
                                         (json_int_t)e->wheel_data, "locked_fraction",
                                         num(e->lock_fraction), "harmonic",
                                         (json_int_t)e->lock_harmonic));
    json_t *w = json_object(), *in = json_object(), *rob = json_object();
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        const char *name = model_tyre_model_name((model_tyre_model)m);
        bad |= json_object_set_new(w, name, num(e->assess[m].w_over_a));
        bad |= json_object_set_new(in, name, json_boolean(e->assess[m].inside));
        bad |= json_object_set_new(rob, name, num(e->assess[m].robustness));
    }
    bad |= json_object_set_new(o, "w_over_a", w);
    bad |= json_object_set_new(o, "inside", in);
    bad |= json_object_set_new(o, "robustness", rob);
    bad |= json_object_set_new(o, "verdict", json_string(ident_verdict_name(e->verdict)));
    bad |=
        json_object_set_new(o, "verdict_rule", json_string(ident_verdict_rule_name(e->rule)));
    bad |= json_object_set_new(o, "reasons", reasons_json(e->reasons, e->n_reasons));
    if (bad) {
        json_decref(o);
        return NULL;
    }
    return o;
}

static json_t *settings_json(const ident_char_params *p)
{
    int bad = 0;
    const ident_dsfit_params *f = &p->fit;
    json_t *fit = json_pack("{s:f, s:f, s:f, s:i, s:s, s:i, s:f, s:s}", "band_lo_hz",
                            f->band_lo_hz, "band_hi_hz", f->band_hi_hz, "pad_factor",
                            f->pad_factor, "trend", f->trend, "trend_terms",
                            f->trend == 3   ? "offset + slope + curvature"
                            : f->trend == 2 ? "offset + slope"
                            : f->trend == 1 ? "offset"
                                            : "none",
                            "max_iterations", f->max_iter, "tolerance", f->tol,
                            "weighting", "each signal divided by its RMS in the window");
    json_t *o = json_object();
    bad |= json_object_set_new(o, "fit", fit);
    for (size_t i = 0; i < ident_char_params_table_n; i++) {
        const shimmy_param *row = &ident_char_params_table[i];
        double v = shimmy_param_get(row, p);
        bad |= json_object_set_new(
            o, row->key, row->type == SHIMMY_P_DOUBLE ? num(v) : json_integer((json_int_t)v));
    }
    bad |= json_object_set_new(o, "reference_model",
                               json_string(model_tyre_model_name(p->reference)));
    /* a, sigma, t_p: the rows of the tyre table (model/tyre.h), by key */
    json_t *tyre = json_object();
    static const char *const tyre_keys[] = {"a_m", "sigma_m", "t_p_m"};
    for (size_t i = 0; tyre != NULL && i < 3; i++) {
        const shimmy_param *row = shimmy_param_find(model_tyre_params_table,
                                                    model_tyre_params_table_n, tyre_keys[i]);
        bad |= json_object_set_new(tyre, tyre_keys[i],
                                   num(row ? shimmy_param_get(row, &p->tyre) : NAN));
    }
    bad |= json_object_set_new(tyre, "sigma_follows_a", json_boolean(p->sigma_follows_a));
    bad |= json_object_set_new(tyre, "t_p_follows_a", json_boolean(p->t_p_follows_a));
    bad |= json_object_set_new(o, "tyre", tyre);
    bad |= json_object_set_new(
        o, "box",
        json_pack("{s:f, s:f, s:I, s:f, s:f, s:I}", "sigma_min_over_a", p->box.sigma_min,
                  "sigma_max_over_a", p->box.sigma_max, "n_sigma", (json_int_t)p->box.n_sigma,
                  "t_p_min_over_a", p->box.tp_min, "t_p_max_over_a", p->box.tp_max, "n_t_p",
                  (json_int_t)p->box.n_tp));
    if (bad) {
        json_decref(o);
        return NULL;
    }
    return o;
}

json_t *ident_char_summary_json(const ident_char_result *r, const ident_char_params *p)
{
    int bad = 0;
    json_t *root = json_object();
    if (root == NULL)
        return NULL;
    bad |= json_object_set_new(root, "version", json_string(SHIMMY_VERSION));
    bad |= json_object_set_new(root, "verdict", json_string(ident_verdict_name(r->verdict)));
    bad |= json_object_set_new(root, "verdict_rule",
                               json_string(ident_verdict_rule_name(r->rule)));
    bad |= json_object_set_new(root, "reasons", reasons_json(r->reasons, r->n_reasons));
    json_t *settings = json_object();
    bad |= json_object_set_new(settings, "characteristics", settings_json(p));
    bad |= json_object_set_new(root, "settings", settings);
    char txt[128];
    ident_char_reason_text(r->unusable_reasons, txt, sizeof txt);
    bad |= json_object_set_new(
        root, "windows",
        json_pack("{s:o, s:o, s:o, s:I, s:I, s:I, s:I, s:I, s:s, s:o}",
                  "dominant_frequency_hz", num(r->f_dom_hz), "window_s", num(r->window_s),
                  "hop_s", num(r->hop_s), "window_samples", (json_int_t)r->window_n,
                  "hop_samples", (json_int_t)r->hop_n, "count", (json_int_t)r->n_windows,
                  "usable", (json_int_t)r->n_usable, "present", (json_int_t)r->n_present,
                  "unusable_reasons", txt, "max_amp_psi_outside_events_deg",
                  num(r->max_amp_psi_quiet_rad * SHIMMY_DEG_PER_RAD)));
    /* the spectral gate: its threshold, what it skipped and their bound */
    json_t *wj = json_object_get(root, "windows");
    bad |= wj == NULL;
    if (wj != NULL) {
        bad |= json_object_set_new(wj, "gated", json_integer((json_int_t)r->n_gated));
        bad |= json_object_set_new(wj, "gate_rms_psi_deg",
                                   num(r->gate_rms_psi_rad * SHIMMY_DEG_PER_RAD));
        bad |= json_object_set_new(wj, "max_amp_psi_gated_deg",
                                   num(r->max_amp_psi_gated_rad * SHIMMY_DEG_PER_RAD));
    }
    json_t *events = json_array();
    for (size_t i = 0; i < r->n_events; i++)
        bad |= json_array_append_new(events, event_json(r, &r->events[i], i));
    bad |= json_object_set_new(root, "events", events);
    if (bad) {
        json_decref(root);
        return NULL;
    }
    return root;
}
