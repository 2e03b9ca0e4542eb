/*
 * compare_out.c - what a comparison says (compare.h): the summary
 * paragraph, comparison.json (DESIGN.md section 12) and differences.csv.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <jansson.h>

#include "identify/compare.h"

/* ------------------------------------------------------------ summary -- */

typedef struct text {
    char *buf;
    size_t len, used;
} text;

static void add(text *t, const char *fmt, ...) SHIMMY_PRINTF(2, 3);
static void add(text *t, const char *fmt, ...)
{
    if (t->used + 1 >= t->len)
        return;
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(t->buf + t->used, t->len - t->used, fmt, ap);
    va_end(ap);
    if (k > 0)
        t->used = t->used + (size_t)k < t->len ? t->used + (size_t)k : t->len - 1;
}

/* "4.0 % higher than" / "3.9 % lower than" / "the same as": by sign. */
static void pct_words(text *t, double v, const char *more, const char *less)
{
    if (!isfinite(v))
        add(t, "not comparable with");
    else if (fabs(v) < 0.05)
        add(t, "the same (%+.1f %%) as", v);
    else
        add(t, "%.1f %% %s than", fabs(v), v > 0 ? more : less);
}

void ident_compare_summary(const ident_comparison *c, const ident_analysis *measured,
                           const ident_analysis *simulated, char *buf, size_t len)
{
    text t = {buf, len, 0};
    if (len == 0)
        return;
    buf[0] = '\0';
    const ident_char_result *rm = &measured->result, *rs = &simulated->result;
    if (c->align.automatic)
        add(&t,
            "The simulation's clock was shifted by %+.3f s to align it with the measurement "
            "(yaw-envelope onsets %.2f s measured and %.2f s simulated, refined by "
            "cross-correlating the yaw envelopes: peak correlation %.3f).",
            c->shift_s, c->align.onset_measured_s, c->align.onset_simulated_s,
            c->align.correlation);
    else
        add(&t, "The simulation's clock was shifted by %+.3f s, as given.", c->shift_s);
    add(&t, " The measurement has %zu event%s (verdict %s), the simulation %zu (verdict %s); "
            "%zu pair%s overlap%s after the shift.",
        rm->n_events, rm->n_events == 1 ? "" : "s", ident_verdict_name(rm->verdict),
        rs->n_events, ident_verdict_name(rs->verdict), c->n_pairs, c->n_pairs == 1 ? "" : "s",
        c->n_pairs == 1 ? "s" : "");
    long k = ident_compare_main_pair(c);
    if (k < 0)
        return;
    const ident_compare_pair *pr = &c->pairs[k];
    const ident_char_event *em = &rm->events[pr->measured], *es = &rs->events[pr->simulated];
    const ident_compare_diff *d = &pr->d;
    add(&t, " Over the main pair (measured event %zu, %.2f-%.2f s, and simulated event %zu, "
            "%.2f-%.2f s after the shift), the simulation's frequency is ",
        pr->measured + 1, em->t_start_s, em->t_end_s, pr->simulated + 1,
        es->t_start_s + c->shift_s, es->t_end_s + c->shift_s);
    pct_words(&t, d->f_pct.value, "higher", "lower");
    add(&t, " the measured one (%.2f Hz against %.2f Hz, %+.3f +- %.3f Hz).",
        es->f_hz.median, em->f_hz.median, d->f_hz.value, d->f_hz.se);
    add(&t, " Its wavelength is ");
    pct_words(&t, d->lambda_pct.value, "longer", "shorter");
    add(&t, " the measured (%.2f m against %.2f m, +- %.2f points).", es->lambda_m.median,
        em->lambda_m.median, d->lambda_pct.se);
    add(&t, " The amplitude ratio eta is ");
    pct_words(&t, d->eta_pct.value, "larger", "smaller");
    add(&t, " the measured (%.3f m against %.3f m, +- %.2f points)", es->eta_m.median, em->eta_m.median,
        d->eta_pct.se);
    if (isfinite(d->eta_pct.value) && d->eta_pct.value < -0.05)
        add(&t, ": in the simulation the lateral motion is too small relative to the yaw");
    else if (isfinite(d->eta_pct.value) && d->eta_pct.value > 0.05)
        add(&t, ": in the simulation the lateral motion is too large relative to the yaw");
    add(&t, ".");
    add(&t, " The phase xi differs by %+.1f +- %.2f deg (%.0f deg against %.0f deg).",
        d->xi_deg.value, d->xi_deg.se, es->xi_deg.median, em->xi_deg.median);
    add(&t, " The growth rate differs by %+.2f +- %.2f 1/s (%+.2f 1/s against %+.2f 1/s), the "
            "damping ratio by %+.4f.",
        d->growth_per_s.value, d->growth_per_s.se, es->growth_per_s, em->growth_per_s,
        d->damping_ratio.value);
    add(&t, " Time histories over %.2f-%.2f s (Sprague & Geers, measured as reference): y_c "
            "magnitude %+.3f, phase %.3f, combined %.3f, correlation %.3f; psi magnitude "
            "%+.3f, phase %.3f, combined %.3f, correlation %.3f.",
        pr->t0_s, pr->t1_s, pr->y_c.magnitude, pr->y_c.phase, pr->y_c.combined,
        pr->y_c.correlation, pr->psi.magnitude, pr->psi.phase, pr->psi.combined,
        pr->psi.correlation);
    add(&t, " %zu window pair%s compared", pr->n_windows, pr->n_windows == 1 ? " is" : "s are");
    if (pr->n_windows >= 2) {
        const ident_compare_window *w0 = &c->windows[pr->first_window];
        const ident_compare_window *w1 = &c->windows[pr->first_window + pr->n_windows - 1];
        add(&t, "; per window the frequency difference goes from %+.1f %% (%.2f s) to %+.1f %% "
                "(%.2f s)",
            w0->d.f_pct.value, w0->t_mid_s, w1->d.f_pct.value, w1->t_mid_s);
    }
    add(&t, ".");
}

/* --------------------------------------------------------------- JSON -- */

static json_t *num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

/* Returns non-zero when a key could not be set (out of memory). */
static int set_diff(json_t *o, const char *key, ident_diff d)
{
    char k2[64];
    int bad = json_object_set_new(o, key, num(d.value));
    snprintf(k2, sizeof k2, "%s_stderr", key);
    bad |= json_object_set_new(o, k2, num(d.se));
    return bad;
}

static json_t *diff_json(const ident_compare_diff *d)
{
    json_t *o = json_object();
    if (o == NULL)
        return NULL;
    int bad = set_diff(o, "f_hz", d->f_hz);
    bad |= set_diff(o, "f_pct", d->f_pct);
    bad |= set_diff(o, "lambda_pct", d->lambda_pct);
    bad |= set_diff(o, "eta_pct", d->eta_pct);
    bad |= set_diff(o, "xi_deg", d->xi_deg);
    bad |= set_diff(o, "growth_per_s", d->growth_per_s);
    bad |= set_diff(o, "damping_ratio", d->damping_ratio);
    if (bad) {
        json_decref(o);
        return NULL;
    }
    return o;
}

static json_t *sg_json(const ident_sg_metrics *m)
{
    return json_pack("{s:o, s:o, s:o, s:o, s:I}", "magnitude", num(m->magnitude), "phase",
                     num(m->phase), "combined", num(m->combined), "correlation",
                     num(m->correlation), "samples", (json_int_t)m->n);
}

static json_t *side_json(const ident_analysis *a, const char *path, const char *gear)
{
    return json_pack("{s:s, s:s, s:s, s:s, s:o, s:I}", "recording", path ? path : "", "gear",
                     gear ? gear : "", "input_kind", a->from_motion_file ? "motion" : "recording",
                     "verdict", ident_verdict_name(a->result.verdict), "rate_hz",
                     num(a->motion.rate_hz), "events", (json_int_t)a->result.n_events);
}

json_t *ident_compare_json(const ident_comparison *c, const ident_analysis *measured,
                           const ident_analysis *simulated, const char *measured_path,
                           const char *measured_gear, const char *simulated_path,
                           const char *simulated_gear)
{
    json_t *root = json_object();
    json_t *sm = ident_char_summary_json(&measured->result, &measured->params);
    json_t *ss = ident_char_summary_json(&simulated->result, &simulated->params);
    json_t *pairs = json_array();
    char summary[4096];
    if (!root || !sm || !ss || !pairs) {
        json_decref(root);
        json_decref(sm);
        json_decref(ss);
        json_decref(pairs);
        return NULL;
    }
    int bad = 0;
    json_t *evm = json_object_get(sm, "events"), *evs = json_object_get(ss, "events");
    bad |= json_object_set_new(root, "version", json_string(SHIMMY_VERSION));
    bad |= json_object_set_new(root, "measured",
                               side_json(measured, measured_path, measured_gear));
    bad |= json_object_set_new(root, "simulated",
                               side_json(simulated, simulated_path, simulated_gear));
    bad |= json_object_set_new(root, "shift_s", num(c->shift_s));
    const ident_compare_alignment *al = &c->align;
    bad |= json_object_set_new(
        root, "alignment",
        json_pack("{s:s, s:o, s:o, s:o, s:o, s:b, s:I, s:I}", "method",
                  al->automatic ? "yaw-envelope onset, refined by envelope cross-correlation"
                                : "given",
                  "onset_measured_s", num(al->onset_measured_s), "onset_simulated_s",
                  num(al->onset_simulated_s), "first_estimate_s", num(al->first_estimate_s),
                  "envelope_correlation", num(al->correlation), "at_search_edge",
                  al->at_search_edge, "main_measured_event", (json_int_t)al->main_measured + 1,
                  "main_simulated_event", (json_int_t)al->main_simulated + 1));
    const ident_compare_params *p = &c->params;
    bad |= json_object_set_new(
        root, "settings",
        json_pack("{s:o, s:f, s:f, s:f, s:f, s:f, s:I, s:f, s:f, s:f, s:{s:f, s:I, s:I, "
                  "s:f, s:s}}",
                  "shift_given_s", num(p->shift_s), "band_factor", p->band_factor,
                  "envelope_lp_hz", p->envelope_lp_hz, "onset_fraction", p->onset_fraction,
                  "gate_margin_s", p->gate_margin_s, "search_s", p->search_s, "max_factor",
                  (json_int_t)p->max_factor, "rate_tol", p->rate_tol, "valid_tol",
                  p->valid_tol, "tyre_tol", p->tyre_tol, "common_base", "rate_hz", c->rate_hz,
                  "up", (json_int_t)c->up, "down", (json_int_t)c->down, "rate_rel_err",
                  c->rate_rel_err, "method",
                  "simulation resampled to the measured rate (polyphase, Kaiser(5) FIR as "
                  "scipy.signal.resample_poly), fractional shift by cubic interpolation"));
    for (size_t k = 0; k < c->n_pairs; k++) {
        const ident_compare_pair *pr = &c->pairs[k];
        json_t *o = json_object(), *wins = json_array();
        if (o == NULL || wins == NULL) {
            json_decref(o);
            json_decref(wins);
            bad = 1;
            break;
        }
        bad |= json_object_set(o, "measured", json_array_get(evm, pr->measured));
        bad |= json_object_set(o, "simulated", json_array_get(evs, pr->simulated));
        bad |= json_object_set_new(o, "measured_event",
                                   json_integer((json_int_t)pr->measured + 1));
        bad |= json_object_set_new(o, "simulated_event",
                                   json_integer((json_int_t)pr->simulated + 1));
        bad |= json_object_set_new(o, "t_overlap_s",
                                   json_pack("[o, o]", num(pr->t0_s), num(pr->t1_s)));
        bad |= json_object_set_new(o, "difference", diff_json(&pr->d));
        bad |= json_object_set_new(
            o, "metrics",
            json_pack("{s:o, s:o}", "y_c", sg_json(&pr->y_c), "psi", sg_json(&pr->psi)));
        for (size_t w = 0; w < pr->n_windows; w++) {
            const ident_compare_window *cw = &c->windows[pr->first_window + w];
            json_t *wo = json_pack("{s:o, s:o, s:I, s:I}", "t_mid_s", num(cw->t_mid_s),
                                   "t_mid_sim_s", num(cw->t_mid_sim_s), "measured_window",
                                   (json_int_t)cw->measured + 1, "simulated_window",
                                   (json_int_t)cw->simulated + 1);
            bad |= wo == NULL;
            if (wo != NULL) {
                bad |= json_object_set_new(wo, "difference", diff_json(&cw->d));
                bad |= json_array_append_new(wins, wo);
            }
        }
        bad |= json_object_set_new(o, "windows", wins);
        bad |= json_array_append_new(pairs, o);
    }
    bad |= json_object_set_new(root, "pairs", pairs);
    ident_compare_summary(c, measured, simulated, summary, sizeof summary);
    bad |= json_object_set_new(root, "summary", json_string(summary));
    json_decref(sm);
    json_decref(ss);
    if (bad) { /* never a comparison.json without some of its keys */
        json_decref(root);
        return NULL;
    }
    return root;
}

/* ---------------------------------------------------------------- CSV -- */

static void cell(FILE *fp, double v)
{
    char b[40];
    fputc(',', fp);
    if (isfinite(v))
        fputs(shimmy_format_double(b, sizeof b, v), fp);
}

static shimmy_status write_stream(const ident_comparison *c, const ident_analysis *m,
                                  const ident_analysis *s, FILE *fp)
{
    static const char *const q[] = {"f_hz", "lambda_m", "eta_m", "xi_deg", "growth_per_s",
                                    "damping_ratio"};
    static const char *const dq[] = {"f_hz", "f_pct", "lambda_pct", "eta_pct", "xi_deg",
                                     "growth_per_s", "damping_ratio"};
    fputs("pair,t_mid_s,t_mid_sim_s", fp);
    for (int side = 0; side < 2; side++)
        for (size_t i = 0; i < sizeof q / sizeof q[0]; i++)
            fprintf(fp, ",%s_%s", side ? "sim" : "meas", q[i]);
    for (size_t i = 0; i < sizeof dq / sizeof dq[0]; i++)
        fprintf(fp, ",d_%s,d_%s_stderr", dq[i], dq[i]);
    fputc('\n', fp);
    for (size_t k = 0; k < c->n_pairs; k++) {
        const ident_compare_pair *pr = &c->pairs[k];
        for (size_t w = 0; w < pr->n_windows; w++) {
            const ident_compare_window *cw = &c->windows[pr->first_window + w];
            fprintf(fp, "%zu", k + 1);
            cell(fp, cw->t_mid_s);
            cell(fp, cw->t_mid_sim_s);
            const ident_char_window *ws[2] = {&m->result.windows[cw->measured],
                                              &s->result.windows[cw->simulated]};
            for (int side = 0; side < 2; side++) {
                const ident_char_window *x = ws[side];
                cell(fp, x->f_hz);
                cell(fp, x->lambda_m);
                cell(fp, x->eta_m);
                cell(fp, x->xi_deg);
                cell(fp, x->growth_per_s);
                cell(fp, x->damping_ratio);
            }
            const ident_diff *dd[7] = {&cw->d.f_hz,   &cw->d.f_pct,        &cw->d.lambda_pct,
                                       &cw->d.eta_pct, &cw->d.xi_deg,      &cw->d.growth_per_s,
                                       &cw->d.damping_ratio};
            for (int i = 0; i < 7; i++) {
                cell(fp, dd[i]->value);
                cell(fp, dd[i]->se);
            }
            fputc('\n', fp);
        }
    }
    return ferror(fp) ? SHIMMY_ERR_IO : SHIMMY_OK;
}

shimmy_status ident_compare_write_csv(const ident_comparison *c,
                                      const ident_analysis *measured,
                                      const ident_analysis *simulated, const char *path,
                                      char *err, size_t errlen)
{
    if (strcmp(path, "-") == 0) {
        shimmy_status st = write_stream(c, measured, simulated, stdout);
        return st == SHIMMY_OK ? SHIMMY_OK
                               : shimmy_errf(err, errlen, SHIMMY_ERR_IO, "stdout: write failed");
    }
    shimmy_afile af;
    shimmy_status st = shimmy_afile_open(&af, path, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    if (write_stream(c, measured, simulated, af.fp) != SHIMMY_OK) {
        shimmy_afile_abort(&af);
        return shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: write failed", path);
    }
    return shimmy_afile_commit(&af, err, errlen);
}
