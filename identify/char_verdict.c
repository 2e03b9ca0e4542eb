/*
 * char_verdict.c - forced-vibration check, energy judgement and verdict of
 * every event and of the recording (identify/characteristics.h,
 * steps 5-7), with the reasons as sentences carrying the numbers
 * that decided them.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "identify/char_internal.h"

#define ADD(e, ...) char_reason_add((e)->reasons, &(e)->n_reasons, __VA_ARGS__)

static void forced_check(const ident_char_result *r, const ident_char_params *p,
                         ident_char_event *e)
{
    int count[9] = {0};
    size_t with = 0, locked = 0;
    for (size_t k = e->first; k <= e->last; k++) {
        const ident_char_window *w = &r->windows[k];
        int any = 0;
        for (int q = 0; q < IDENT_CHAR_MAX_WHEELS; q++)
            any |= w->wheel_hz[q] >= p->wheel_min_hz;
        if (!any)
            continue;
        with++;
        if (w->locked_wheel >= 0) {
            locked++;
            if (w->locked_harmonic >= 1 && w->locked_harmonic <= 8)
                count[w->locked_harmonic]++;
        }
    }
    e->wheel_data = (int)with;
    e->lock_fraction = with ? (double)locked / (double)with : NAN;
    e->lock_harmonic = 0;
    for (int h = 1; h <= 8; h++)
        if (count[h] > 0 && (e->lock_harmonic == 0 || count[h] > count[e->lock_harmonic]))
            e->lock_harmonic = h;
}

static void judge_event(const ident_char_result *r, const ident_char_params *p,
                        int have_wheels, ident_char_event *e)
{
    const double a = e->a_m; /* tyre load: the event's a */
    const char *ref = model_tyre_model_name(p->reference);
    size_t nwin = e->last - e->first + 1;
    ADD(e,
        "oscillation from %.2f to %.2f s (%zu windows with yaw amplitude >= %.3g deg "
        "and R^2 >= %.2f): f = %.2f Hz (%.2f-%.2f), lambda = %.1fa = %.2f m, "
        "eta = %.2fa = %.3f m, xi = %.1f deg, yaw amplitude up to %.3g deg",
        e->t_start_s, e->t_end_s, nwin, p->min_amp_psi_rad * SHIMMY_DEG_PER_RAD, p->min_r2,
        e->f_hz.median, e->f_hz.min, e->f_hz.max, e->lambda_over_a.median,
        e->lambda_m.median, e->eta_over_a.median, e->eta_m.median, e->xi_deg.median,
        e->amp_psi_rad.max * SHIMMY_DEG_PER_RAD);
    /* windows right after the event that are not usable: say so */
    if (e->last + 1 < r->n_windows && !r->windows[e->last + 1].usable) {
        size_t k = e->last + 1, c = 0;
        unsigned why = 0;
        while (k + c < r->n_windows && !r->windows[k + c].usable) {
            why |= r->windows[k + c].reasons;
            c++;
        }
        char txt[128];
        ident_char_reason_text(why, txt, sizeof txt);
        ADD(e,
            "the event ends where the data stop being usable: the %zu windows from "
            "%.2f s on contain samples marked %s; they are marked in the table and not "
            "used",
            c, r->windows[k].t_start_s, txt);
    }
    /* 1. forced */
    forced_check(r, p, e);
    int forced = 0;
    if (!have_wheels || e->wheel_data == 0) {
        ADD(e, "%s: the forced-vibration check was not possible",
            have_wheels ? "no usable wheel-speed data during the event"
                        : "no wheel-speed data");
    } else {
        forced = e->lock_fraction >= p->lock_fraction;
        ADD(e,
            "frequency within %.3g %% of the wheel rotation frequency or a harmonic "
            "(1-%d) in %.0f %% of the %d windows with wheel speed (%s %.0f %%): %s",
            100 * p->lock_tol, p->lock_harmonics, 100 * e->lock_fraction, e->wheel_data,
            forced ? ">=" : "<", 100 * p->lock_fraction,
            forced ? "locked to the wheel rotation" : "not locked to the wheel rotation");
    }
    /* energy judgement at the event's medians (always computed) */
    const model_tyre_assessment *as = &e->assess[p->reference];
    double w_ref = as->w_over_a;
    int inside = as->inside;
    if (forced) {
        e->verdict = IDENT_VERDICT_FORCED;
        e->rule = IDENT_RULE_FORCED_CHECK;
        e->rule_reason = e->n_reasons;
        ADD(e,
            "verdict forced: decided by the forced-vibration check (harmonic %d of the "
            "wheel rotation: unbalance or brake excitation, not tyre-driven shimmy)",
            e->lock_harmonic);
        return;
    }
    /* 2. growth */
    int grows = e->growth_per_s > p->growth_threshold_per_s;
    ADD(e,
        "growth %+.2f 1/s (stderr %.2g; log-linear fit of the yaw envelope over %zu "
        "windows, %.2f-%.2f s; damping ratio %.3g) %s %.3g 1/s threshold: %s",
        e->growth_per_s, e->growth_se_per_s, e->growth_windows, e->growth_t0_s,
        e->growth_t1_s, e->damping_ratio, grows ? ">" : "<=", p->growth_threshold_per_s,
        grows ? "growing or sustained" : "the oscillation decays");
    if (!grows) {
        e->verdict = IDENT_VERDICT_DAMPED;
        e->rule = IDENT_RULE_GROWTH;
        e->rule_reason = e->n_reasons;
        ADD(e, "verdict damped: decided by the growth test (for information: %s the %s "
               "W = 0 circle at lambda = %.1fa, W = %+.3ga)",
            inside ? "inside" : "outside", ref, e->lambda_over_a.median, w_ref);
        return;
    }
    /* 3. energy */
    ADD(e,
        "%s the %s W = 0 circle at lambda = %.1fa (W = %+.3ga at eta = %.2fa, xi = %.1f "
        "deg); W > 0 in %.0f %% of the tyre-parameter box (sigma %.3g-%.3ga, t_p "
        "%.3g-%.3ga): %s",
        inside ? "inside" : "outside", ref, e->lambda_over_a.median, w_ref,
        e->eta_over_a.median, e->xi_deg.median, 100 * as->robustness, p->box.sigma_min,
        p->box.sigma_max, p->box.tp_min, p->box.tp_max,
        inside ? "the tyres feed energy into the motion"
               : "the energy does not come from the tyres");
    e->verdict = inside ? IDENT_VERDICT_SHIMMY : IDENT_VERDICT_OTHER;
    e->rule = IDENT_RULE_ENERGY;
    e->rule_reason = e->n_reasons;
    ADD(e, "verdict %s: decided by the energy test of the reference model %s (a = %.4g m)",
        ident_verdict_name(e->verdict), ref, a);
}

/* The recording's rule, stated by the next sentence added to r->reasons. */
static void decided(ident_char_result *r, ident_verdict_rule rule)
{
    r->rule = rule;
    r->rule_reason = r->n_reasons;
}

shimmy_status char_judge(ident_char_result *r, const ident_char_params *p, int have_wheels,
                         char *err, size_t errlen)
{
    r->verdict = IDENT_VERDICT_NONE;
    r->rule = IDENT_RULE_NONE;
    r->n_reasons = 0;
    for (size_t i = 0; i < r->n_events; i++) {
        ident_char_event *e = &r->events[i];
        model_tyre_params tp; /* tyre load: at the event's a */
        char_tyre_at(p, e->a_m, &tp);
        shimmy_status st = model_tyre_assess(&tp, e->eta_over_a.median,
                                             e->xi_deg.median, e->lambda_over_a.median,
                                             &p->box, e->assess, err, errlen);
        if (st) {
            shimmy_err_prefix(err, errlen, "event %zu", i + 1);
            return st;
        }
        judge_event(r, p, have_wheels, e);
        if (e->verdict > r->verdict)
            r->verdict = e->verdict;
    }
    char txt[128];
    if (r->n_usable < r->n_windows) {
        ident_char_reason_text(r->unusable_reasons, txt, sizeof txt);
        char_reason_add(r->reasons, &r->n_reasons,
                        "%zu of %zu windows contain unusable samples (%s): they are "
                        "marked in the table and not used for events or verdict",
                        r->n_windows - r->n_usable, r->n_windows, txt);
    }
    double span = r->n_windows > 0 ? r->windows[r->n_windows - 1].t_end_s -
                                         r->windows[0].t_start_s
                                   : 0.0;
    if (r->n_windows < p->min_event_windows) {
        /* Too few windows for any event, whatever the motion holds. */
        decided(r, IDENT_RULE_TOO_SHORT);
        char_reason_add(r->reasons, &r->n_reasons,
                        "verdict none: the record is too short for an event: %zu "
                        "window(s) of %.3g s in %.3g s of motion, an event needs %zu in a "
                        "row",
                        r->n_windows, r->window_s, span, p->min_event_windows);
        return SHIMMY_OK;
    }
    if (r->n_usable == 0) {
        decided(r, IDENT_RULE_NO_USABLE);
        char_reason_add(r->reasons, &r->n_reasons,
                        "verdict none: no usable window, so no oscillation can be "
                        "judged");
        return SHIMMY_OK;
    }
    if (r->n_usable < p->min_event_windows) {
        decided(r, IDENT_RULE_TOO_LITTLE_USABLE);
        char_reason_add(r->reasons, &r->n_reasons,
                        "verdict none: too little of the record is usable for an event: "
                        "%zu usable window(s) of %.3g s in %.3g s of motion, an event "
                        "needs %zu in a row",
                        r->n_usable, r->window_s, span, p->min_event_windows);
        return SHIMMY_OK;
    }
    if (r->n_events == 0) {
        char margin[224];
        if (isfinite(r->max_amp_psi_quiet_rad))
            snprintf(margin, sizeof margin,
                     "the largest yaw amplitude of a converged fit outside events is "
                     "%.3g deg",
                     r->max_amp_psi_quiet_rad * SHIMMY_DEG_PER_RAD);
        else
            snprintf(margin, sizeof margin,
                     "no fit outside events converged to a frequency in the band");
        if (isfinite(r->max_amp_psi_gated_rad)) {
            size_t used = strlen(margin);
            snprintf(margin + used, sizeof margin - used,
                     " (%zu windows gated: amplitude < %.3g deg)", r->n_gated,
                     r->max_amp_psi_gated_rad * SHIMMY_DEG_PER_RAD);
        }
        decided(r, IDENT_RULE_NO_OSCILLATION);
        char_reason_add(r->reasons, &r->n_reasons,
                        "verdict none: no oscillation above the thresholds: %zu of %zu "
                        "usable windows meet yaw amplitude >= %.3g deg and R^2 >= %.2f "
                        "(an event needs %zu in a row); %s",
                        r->n_present, r->n_usable, p->min_amp_psi_rad * SHIMMY_DEG_PER_RAD,
                        p->min_r2, p->min_event_windows, margin);
        return SHIMMY_OK;
    }
    for (size_t i = 0; i < r->n_events; i++) {
        const ident_char_event *e = &r->events[i];
        if (r->n_reasons + 1 >= IDENT_CHAR_MAX_REASONS)
            break; /* keep room for the verdict sentence */
        char_reason_add(r->reasons, &r->n_reasons,
                        "event %zu (%.2f-%.2f s, %.2f Hz): %s", i + 1, e->t_start_s,
                        e->t_end_s, e->f_hz.median, ident_verdict_name(e->verdict));
    }
    decided(r, IDENT_RULE_WORST_EVENT);
    char_reason_add(r->reasons, &r->n_reasons,
                    "verdict %s: the first of shimmy > other > forced > damped > none "
                    "among the %zu event(s)",
                    ident_verdict_name(r->verdict), r->n_events);
    return SHIMMY_OK;
}
