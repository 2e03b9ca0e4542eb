/* sensitivity.c - the axis sensitivity of the verdict: the analysis re-run
 * with each layout sensor's axis reversed in turn (identify.h, section
 * "plausibility"). What an investigator would otherwise do by hand: a
 * reversed axis is the commonest gear-file slip, and a verdict that flips
 * with one sensor's sign says which mounting to check. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "identify/identify.h"

/* What the verdict would mean, for the sentence. */
static const char *verdict_phrase(ident_verdict v)
{
    switch (v) {
    case IDENT_VERDICT_SHIMMY:
        return "the event would be inside the circle";
    case IDENT_VERDICT_OTHER:
        return "the event would be outside the circle";
    case IDENT_VERDICT_DAMPED:
        return "the oscillation would decay";
    case IDENT_VERDICT_FORCED:
        return "the oscillation would be locked to the wheel rotation";
    case IDENT_VERDICT_NONE:
        break;
    }
    return "no oscillation would be found";
}

static void decisive(const ident_char_result *r, double *eta, double *xi)
{
    *eta = *xi = NAN;
    for (size_t i = 0; i < r->n_events; i++)
        if (r->events[i].verdict == r->verdict) {
            *eta = r->events[i].eta_m.median;
            *xi = r->events[i].xi_deg.median;
            return;
        }
}

/* Re-runs the analysis on a shallow copy of the gear file whose channel
 * array has one axis negated. */
shimmy_status ident_plaus_axis_run(const ingest_recording *rec, const ingest_gear *gear,
                                   const ident_analysis_params *p, ident_analysis *a,
                                   ident_motion_reuse *reuse, char *err, size_t errlen)
{
    if (reuse != NULL && !reuse->filled)
        reuse = NULL; /* a re-run must not fill it: its motion is released by the next */
    ident_plaus *out = &a->plaus;
    out->n_axis = 0;
    int integrated = a->motion.settings.integrated;
    ingest_gear copy = *gear;
    copy.channels = malloc((gear->n_channels ? gear->n_channels : 1) * sizeof *copy.channels);
    ident_analysis *re = malloc(sizeof *re);
    ident_analysis_params *rp = malloc(sizeof *rp);
    if (copy.channels == NULL || re == NULL || rp == NULL) {
        free(copy.channels);
        free(re);
        free(rp);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    memcpy(copy.channels, gear->channels, gear->n_channels * sizeof *copy.channels);
    *rp = *p;
    rp->checks = 0;
    rp->chr.tyre = a->params.tyre; /* the same a, sigma, t_p as the analysis */
    ident_analysis_init(re);
    shimmy_status status = SHIMMY_OK;
    size_t changed = 0;
    for (size_t i = 0; i < gear->n_channels && out->n_axis < IDENT_PLAUS_MAX; i++) {
        ingest_gear_channel *gc = &copy.channels[i];
        int used = integrated ? gc->role == INGEST_ROLE_ACCELERATION
                              : gc->role == INGEST_ROLE_DISPLACEMENT ||
                                    gc->role == INGEST_ROLE_ANGLE;
        if (!used || !gc->has_axis)
            continue;
        for (int k = 0; k < 3; k++)
            gc->axis[k] = -gc->axis[k];
        ident_plaus_axis *ax = &out->axis[out->n_axis++];
        memset(ax, 0, sizeof *ax);
        snprintf(ax->channel, sizeof ax->channel, "%s", gc->name);
        char e2[SHIMMY_ERRLEN];
        shimmy_status st = ident_analysis_run_reuse(rec, &copy, rp, reuse, re, e2, sizeof e2);
        if (st == SHIMMY_ERR_NOMEM) {
            out->n_axis = 0;
            status = shimmy_errf(err, errlen, st, "%s", e2);
            goto done;
        }
        ax->ok = st == SHIMMY_OK;
        ax->eta_m = ax->xi_deg = NAN;
        if (ax->ok) {
            ax->verdict = re->result.verdict;
            decisive(&re->result, &ax->eta_m, &ax->xi_deg);
            ax->changed = ax->verdict != a->result.verdict;
        }
        gc->axis[0] = gear->channels[i].axis[0];
        gc->axis[1] = gear->channels[i].axis[1];
        gc->axis[2] = gear->channels[i].axis[2];
        if (ax->changed && out->n < IDENT_PLAUS_MAX) {
            ident_plaus_item *it = &out->items[out->n++];
            it->level = IDENT_PLAUS_NOTE;
            snprintf(it->check, sizeof it->check, "axis");
            snprintf(it->channel, sizeof it->channel, "%s", gc->name);
            char nums[96] = "";
            if (isfinite(ax->eta_m))
                snprintf(nums, sizeof nums, ": eta %.3f m, xi %.0f deg", ax->eta_m,
                         ax->xi_deg);
            snprintf(it->text, sizeof it->text,
                     "with %s reversed %s (verdict %s instead of %s%s): check its mounting",
                     gc->name, verdict_phrase(ax->verdict), ident_verdict_name(ax->verdict),
                     ident_verdict_name(a->result.verdict), nums);
            changed++;
        }
    }
    /* the sides swapped: every position's y negated */
    ident_plaus_axis *mx = &out->mirror_y;
    memset(mx, 0, sizeof *mx);
    mx->eta_m = mx->xi_deg = NAN;
    int any_y = 0;
    for (size_t i = 0; i < gear->n_channels; i++) {
        ingest_gear_channel *gc = &copy.channels[i];
        if (gc->has_position && gc->position_m[1] != 0.0) {
            gc->position_m[1] = -gc->position_m[1];
            any_y = 1;
        }
    }
    if (any_y) {
        char e2[SHIMMY_ERRLEN];
        shimmy_status st = ident_analysis_run_reuse(rec, &copy, rp, reuse, re, e2, sizeof e2);
        if (st == SHIMMY_ERR_NOMEM) {
            out->n_axis = 0;
            memset(mx, 0, sizeof *mx);
            status = shimmy_errf(err, errlen, st, "%s", e2);
            goto done;
        }
        mx->ok = st == SHIMMY_OK;
        if (mx->ok) {
            mx->verdict = re->result.verdict;
            decisive(&re->result, &mx->eta_m, &mx->xi_deg);
            mx->changed = mx->verdict != a->result.verdict;
        }
        if (mx->changed && out->n < IDENT_PLAUS_MAX) {
            ident_plaus_item *it = &out->items[out->n++];
            it->level = IDENT_PLAUS_NOTE;
            snprintf(it->check, sizeof it->check, "frame");
            it->channel[0] = '\0';
            char nums[96] = "";
            if (isfinite(mx->eta_m))
                snprintf(nums, sizeof nums, ": eta %.3f m, xi %.0f deg", mx->eta_m,
                         mx->xi_deg);
            snprintf(it->text, sizeof it->text,
                     "with every sensor's y position negated (the inboard and outboard sides "
                     "swapped, as a gear file in aircraft body axes, y to the right, has "
                     "them) %s (verdict %s instead of %s%s): check that the gear file uses "
                     "the gear frame, y to the left",
                     verdict_phrase(mx->verdict), ident_verdict_name(mx->verdict),
                     ident_verdict_name(a->result.verdict), nums);
        }
    }
    if (changed == 0 && out->n_axis > 0 && out->n < IDENT_PLAUS_MAX) {
        ident_plaus_item *it = &out->items[out->n++];
        it->level = IDENT_PLAUS_NOTE;
        snprintf(it->check, sizeof it->check, "axis");
        it->channel[0] = '\0';
        snprintf(it->text, sizeof it->text,
                 "the verdict (%s) does not depend on the sign of any single sensor's axis "
                 "(%zu re-runs, each with one axis reversed)",
                 ident_verdict_name(a->result.verdict), out->n_axis);
    }
done:
    ident_analysis_release(re);
    free(re);
    free(rp);
    free(copy.channels);
    return status;
}
