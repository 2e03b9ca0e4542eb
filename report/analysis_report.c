/* analysis_report.c - the investigation report of `shimmy analyse`
 * (report.h, "The investigation report"): figures to figures/NN_name.png
 * and .svg, and the same document as report.pdf and report.html. */
#include "common/numeric.h"
#include "report/analysis_internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define NOMEM(err, errlen) shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "report: out of memory")

void report_analysis_params_init(report_analysis_params *p)
{
    p->spec_segment_s = 0.5;
    p->spec_overlap = 0.875;
    p->spec_range_db = 90.0;
    p->plot_columns = 1000;
    p->event_margin_s = 1.0;
    p->max_event_figures = 6;
}

#define ROW(key, unit, type, field, lo, hi, flags, help)                                   \
    {key, unit, SHIMMY_P_##type, offsetof(report_analysis_params, field), lo, hi, flags, 0,     \
     help}
const shimmy_param report_analysis_params_table[] = {
    ROW("spec_segment_s", "s", DOUBLE, spec_segment_s, 0, INFINITY, SHIMMY_P_LO_OPEN,
        "spectrogram: Hann segment length (rounded up to a fast FFT size)"),
    ROW("spec_overlap", "", DOUBLE, spec_overlap, 0, 1, SHIMMY_P_HI_OPEN,
        "spectrogram: overlap fraction of the segments"),
    ROW("spec_range_db", "dB", DOUBLE, spec_range_db, 0, INFINITY, SHIMMY_P_LO_OPEN,
        "spectrogram: largest colour range, from the 5th percentile up"),
    ROW("plot_columns", "", SIZE, plot_columns, 100, INFINITY, 0,
        "long series drawn as min/max of this many time bins"),
    ROW("event_margin_s", "s", DOUBLE, event_margin_s, 0, INFINITY, 0,
        "shown before and after the events in the time figures"),
    ROW("max_event_figures", "", SIZE, max_event_figures, 1, INFINITY, 0,
        "stability plots for at most this many events"),
};
const size_t report_analysis_params_table_n =
    sizeof report_analysis_params_table / sizeof report_analysis_params_table[0];

static shimmy_status check_input(const report_analysis *in, const report_analysis_params *p,
                                 char *err, size_t errlen)
{
    if (in == NULL || in->rec == NULL || in->gear == NULL || in->an == NULL ||
        in->stats == NULL || in->time == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "report: recording, gear, statistics, time checks and analysis are "
                           "required");
    if (in->an->motion.n < 2 || in->an->motion.t_s == NULL)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "report: the analysis has no motion (%zu samples)",
                           in->an->motion.n);
    return shimmy_param_check(report_analysis_params_table, report_analysis_params_table_n, p,
                              "report", err, errlen);
}

/* ------------------------------------------------------------- text -- */

/* A growing string in the arena's style (own buffer). */
typedef struct sbuf {
    char *s;
    size_t len, cap;
    int oom;
} sbuf;

static void sb_add(sbuf *b, const char *fmt, ...) SHIMMY_PRINTF(2, 3);
static void sb_add(sbuf *b, const char *fmt, ...)
{
    if (b->oom)
        return;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0)
        return;
    if (b->len + (size_t)n + 1 > b->cap) {
        size_t cap = 2 * (b->len + (size_t)n + 1);
        char *s = realloc(b->s, cap);
        if (s == NULL) {
            b->oom = 1;
            return;
        }
        b->s = s;
        b->cap = cap;
    }
    va_start(ap, fmt);
    vsnprintf(b->s + b->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)n;
}

/* Emits the built text as a paragraph and frees the builder (also on out
 * of memory). */
static shimmy_status sb_paragraph(report_doc *doc, sbuf *b, char *err, size_t errlen)
{
    shimmy_status st = b->oom ? NOMEM(err, errlen)
                              : report_doc_paragraph(doc, b->s ? b->s : "", err, errlen);
    free(b->s);
    memset(b, 0, sizeof *b);
    return st;
}

/* A reason as a sentence: capital first letter, full stop. */
static void sb_sentence(sbuf *b, const char *text)
{
    size_t n = strlen(text);
    if (n == 0)
        return;
    sb_add(b, "%s%c%.*s%s", b->len ? " " : "", toupper((unsigned char)text[0]), (int)n - 1,
           text + 1, text[n - 1] == '.' ? "" : ".");
}

static const char *num(ra_arena *a, double v, const char *fmt)
{
    return isfinite(v) ? ra_printf(a, fmt, v) : "-";
}

static const char *basename_of(const char *path)
{
    const char *s = strrchr(path, '/');
    return s != NULL ? s + 1 : path;
}

/* ------------------------------------------------------------ blocks -- */

#define TRY(x)                                 \
    do {                                       \
        shimmy_status st_ = (x);               \
        if (st_ != SHIMMY_OK)                  \
            return st_;                        \
    } while (0)

/* A tyre model's name for prose: its title without the equation numbers
 * ("straight tangent", "Von Schlippe"), not the identifier. */
static const char *human_model(char *buf, size_t n, int id)
{
    const char *t = model_tyre_model_title((model_tyre_model)id);
    const char *cut = t ? strstr(t, " (") : NULL;
    snprintf(buf, n, "%.*s", cut ? (int)(cut - t) : (int)strlen(t ? t : "?"), t ? t : "?");
    return buf;
}

/* The verdict's reasons in one paragraph, from the numbers of the main
 * event (the per-event reasons of the analysis follow in the event
 * sections). */
static void verdict_text(sbuf *b, const report_analysis *in)
{
    const ident_char_result *r = &in->an->result;
    const ident_char_params *cp = &in->an->params;
    char hm[64];
    long me = report_analysis_main_event(r);
    if (me < 0) {
        for (size_t k = 0; k < r->n_reasons; k++)
            sb_sentence(b, r->reasons[k]);
        return;
    }
    const ident_char_event *ev = &r->events[me];
    const model_tyre_assessment *as = &ev->assess[cp->reference];
    int n_in = 0;
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++)
        n_in += ev->assess[m].inside;
    sb_add(b,
           "A lateral-yaw oscillation at %.2f Hz (%.2f-%.2f Hz) from %.2f to %.2f s, at "
           "%.1f m/s: wavelength λ = %.2f m = %.1fa, amplitude ratio η = %.3f m = %.2fa, y_c "
           "leading ψ by ξ = %.0f°.",
           ev->f_hz.median, ev->f_hz.min, ev->f_hz.max, ev->t_start_s, ev->t_end_s,
           ev->v_mps.median, ev->lambda_m.median, ev->lambda_over_a.median, ev->eta_m.median,
           ev->eta_over_a.median, ev->xi_deg.median);
    if (isfinite(ev->peak_psi_rad))
        sb_add(b, " Peak yaw %.1f° at %.2f s", SHIMMY_DEG_PER_RAD * ev->peak_psi_rad, ev->t_peak_psi_s);
    if (isfinite(ev->peak_psi_rad) && isfinite(ev->peak_y_c_m))
        sb_add(b, ", peak lateral displacement of the contact centre %.0f mm at %.2f s",
               1e3 * ev->peak_y_c_m, ev->t_peak_y_c_s);
    if (isfinite(ev->peak_psi_rad))
        sb_add(b, " (from the motion).");
    if (ev->yaw_only_windows > 0)
        sb_add(b, " Over %zu of its %zu windows only the yaw was valid (the lateral motion "
                  "was not): there f, growth and the yaw amplitude come from the yaw alone, "
                  "η and ξ from the other windows.",
               ev->yaw_only_windows, ev->last - ev->first + 1);
    if (ev->verdict == IDENT_VERDICT_FORCED) {
        sb_add(b,
               " Its frequency is locked to the wheel rotation (within %.3g %% of harmonic %d "
               "in %.0f %% of the windows with wheel speed): a forced vibration, e.g. wheel "
               "unbalance or brakes, not shimmy.",
               100.0 * cp->lock_tol, ev->lock_harmonic, 100.0 * ev->lock_fraction);
    } else {
        if (ev->wheel_data > 0 && isfinite(ev->lock_fraction))
            sb_add(b,
                   " Its frequency is not locked to the wheel rotation (within %.3g %% of "
                   "harmonics 1-%d in %.0f %% of the windows).",
                   100.0 * cp->lock_tol, cp->lock_harmonics, 100.0 * ev->lock_fraction);
        else
            sb_add(b, " No wheel speed: the forced-vibration check was not made.");
        if (ev->verdict == IDENT_VERDICT_DAMPED)
            sb_add(b, " It decays (growth %+.2f ± %.2g 1/s, damping ratio %+.3f): a damped "
                      "transient, not self-excited.",
                   ev->growth_per_s, ev->growth_se_per_s, ev->damping_ratio);
        else
            sb_add(b, " It grows or is sustained (growth %+.2f ± %.2g 1/s, damping ratio "
                      "%+.3f).",
                   ev->growth_per_s, ev->growth_se_per_s, ev->damping_ratio);
    }
    sb_add(b,
           " The measured point lies %s the W = 0 circle of the %s model (W = %+.2fa): %s. "
           "W > 0 in %.0f %% of the plausible tyre-parameter box, and for %d of the %d tyre "
           "models at the nominal parameters.",
           as->inside ? "inside" : "outside", human_model(hm, sizeof hm, (int)cp->reference),
           as->w_over_a,
           as->inside ? "the tyres feed energy into the gear motion"
                      : "the tyres take energy out of the motion",
           100.0 * as->robustness, n_in, MODEL_TYRE_N_MODELS);
    if (ev->verdict == IDENT_VERDICT_OTHER)
        sb_add(b, " The growing oscillation does not draw its energy from the tyres.");
    for (size_t e = 0; e < r->n_events; e++)
        if ((long)e != me) {
            sb_add(b, " Event %zu (%.2f-%.2f s, %.2f Hz): %s", e + 1, r->events[e].t_start_s,
                   r->events[e].t_end_s, r->events[e].f_hz.median,
                   ident_verdict_name(r->events[e].verdict));
            if (r->events[e].decay_of >= 0)
                sb_add(b, ", the decay of event %ld rather than a new occurrence",
                       r->events[e].decay_of + 1);
            sb_add(b, ".");
        }
}

/* The plausibility findings the verdict depends on (issue 13): warnings,
 * the axis-sensitivity sentences of changed verdicts, the roll bound. */
static void plausibility_text(sbuf *b, const report_analysis *in)
{
    const ident_plaus *pl = &in->an->plaus;
    for (size_t i = 0; i < pl->n; i++)
        if (pl->items[i].level != IDENT_PLAUS_NOTE)
            sb_add(b, " Warning: %s.", pl->items[i].text);
    for (size_t i = 0; i < pl->n; i++) {
        const ident_plaus_item *it = &pl->items[i];
        if (it->level == IDENT_PLAUS_NOTE &&
            ((strcmp(it->check, "axis") == 0 && it->channel[0] != '\0') ||
             strcmp(it->check, "frame") == 0 || strcmp(it->check, "roll") == 0))
            sb_add(b, " %c%s.", it->text[0] >= 'a' && it->text[0] <= 'z'
                                    ? it->text[0] - 'a' + 'A' : it->text[0],
                   it->text + 1);
    }
}

static shimmy_status verdict_box(report_doc *doc, const report_analysis *in, char *err,
                                 size_t errlen)
{
    sbuf b = {0};
    verdict_text(&b, in);
    plausibility_text(&b, in);
    if (b.oom) {
        free(b.s);
        return NOMEM(err, errlen);
    }
    shimmy_status st = report_doc_verdict(doc, ident_verdict_name(in->an->result.verdict),
                                          b.s ? b.s : "", err, errlen);
    free(b.s);
    return st;
}

/* One table of the events in time order: the oscillation events of the
 * analysis (span, frequency, verdict) and the recording's own events (marker
 * labels), each with its wall-clock time when the recording has absolute
 * times. Nothing when there are neither. */
static shimmy_status events_overview(report_doc *doc, ra_arena *a, const report_analysis *in,
                                     char *err, size_t errlen)
{
    const ident_analysis *an = in->an;
    const ident_char_result *r = &an->result;
    size_t n = r->n_events + an->n_marks;
    if (n == 0)
        return SHIMMY_OK;
    ingest_timebase tb;
    memset(&tb, 0, sizeof tb);
    tb.origin = an->motion.settings.time_origin;
    tb.origin_s = an->motion.settings.time_origin_s;
    int clock = tb.origin != INGEST_ORIGIN_RELATIVE;
    enum { NC = 4 };
    const char **cells = ra_alloc(a, n * NC * sizeof *cells);
    if (cells == NULL)
        return NOMEM(err, errlen);
    size_t e = 0, m = 0;
    for (size_t row = 0; row < n; row++) {
        const char **c = cells + row * NC;
        int take_event = e < r->n_events &&
                         (m >= an->n_marks || r->events[e].t_start_s <= an->marks[m].t_s);
        char buf[64];
        if (take_event) {
            const ident_char_event *ev = &r->events[e];
            ingest_timebase_clock(&tb, ev->t_start_s, buf, sizeof buf);
            c[0] = ra_printf(a, "%.2f-%.2f", ev->t_start_s, ev->t_end_s);
            c[1] = clock ? ra_printf(a, "%s", buf) : "-";
            c[2] = ra_printf(a, "event %zu (analysis)", e + 1);
            c[3] = ra_printf(a, "%.2f Hz, %s", ev->f_hz.median, ident_verdict_name(ev->verdict));
            e++;
        } else {
            const ident_mark *mk = &an->marks[m];
            c[0] = ra_printf(a, "%.2f", mk->t_s);
            c[1] = mk->clock[0] ? ra_printf(a, "%s", mk->clock) : "-";
            c[2] = ra_printf(a, "recording: column %s", mk->source);
            c[3] = ra_printf(a, "%s", mk->label);
            m++;
        }
    }
    static const char *const hdr[NC] = {"time (s)", "wall clock", "event", "what"};
    static const report_align al[NC] = {REPORT_ALIGN_LEFT, REPORT_ALIGN_LEFT, REPORT_ALIGN_LEFT,
                                        REPORT_ALIGN_LEFT};
    report_table t = {
        ra_printf(a,
                  "Events in time order: the oscillation events the analysis found and the "
                  "recording's own events (marker labels)%s.",
                  clock ? "; wall clock from the recording's absolute times (start of each "
                          "event)"
                        : ""),
        NC, n, hdr, cells, al, 0.0};
    if (t.caption == NULL || a->oom)
        return NOMEM(err, errlen);
    return report_doc_table(doc, &t, err, errlen);
}

static shimmy_status event_table(report_doc *doc, ra_arena *a, const report_analysis *in,
                                 size_t e, char *err, size_t errlen)
{
    const ident_char_event *ev = &in->an->result.events[e];
    double av = ev->a_m;
    const ident_char_stat *S[] = {&ev->f_hz,          &ev->v_mps,   &ev->lambda_m,
                                  &ev->lambda_over_a, &ev->eta_m,   &ev->eta_over_a,
                                  &ev->xi_deg,        &ev->amp_psi_rad, &ev->amp_y_m};
    static const char *const q[] = {"frequency f",        "ground speed V",
                                    "wavelength λ = V / f", "λ / a",
                                    "amplitude ratio η",  "η / a",
                                    "phase ξ (y_c leads ψ)", "yaw amplitude ψ",
                                    "lateral amplitude y_c"};
    static const char *const unit[] = {"Hz", "m/s", "m", "-", "m", "-", "deg", "deg", "mm"};
    static const char *const fmt[] = {"%.2f", "%.1f", "%.3f", "%.1f", "%.3f",
                                      "%.2f", "%.1f", "%.2f", "%.1f"};
    static const double scale[] = {1, 1, 1, 1, 1, 1, 1, SHIMMY_DEG_PER_RAD, 1e3};
    enum { NQ = 9, NR = NQ + 2, NC = 5 };
    const char **cells = ra_alloc(a, NR * NC * sizeof *cells);
    if (cells == NULL)
        return NOMEM(err, errlen);
    for (size_t i = 0; i < NQ; i++) {
        const char **row = cells + i * NC;
        row[0] = ra_printf(a, "%s (%s)", q[i], unit[i]);
        row[1] = num(a, S[i]->median * scale[i], fmt[i]);
        row[2] = num(a, S[i]->min * scale[i], fmt[i]);
        row[3] = num(a, S[i]->max * scale[i], fmt[i]);
        row[4] = num(a, S[i]->se * scale[i], "%.2g");
    }
    const char **row = cells + NQ * NC;
    row[0] = "growth rate (1/s)";
    row[1] = num(a, ev->growth_per_s, "%+.2f");
    row[2] = row[3] = "-";
    row[4] = num(a, ev->growth_se_per_s, "%.2g");
    row += NC;
    row[0] = "damping ratio (-)";
    row[1] = num(a, ev->damping_ratio, "%+.4f");
    row[2] = row[3] = "-";
    row[4] = num(a, ev->damping_ratio_se, "%.2g");
    static const char *const hdr[NC] = {"quantity (unit)", "median", "min", "max", "stderr"};
    report_table t = {
        ra_printf(a,
                  "Characteristics of event %zu: medians, ranges and standard errors of the "
                  "median over its %zu windows (a = %.4g m); growth rate from the log-linear "
                  "fit of the yaw envelope over %zu windows (%.2f-%.2f s).",
                  e + 1, ev->last - ev->first + 1, av, ev->growth_windows, ev->growth_t0_s,
                  ev->growth_t1_s),
        NC, NR, hdr, cells, NULL, 0.0};
    if (t.caption == NULL || a->oom)
        return NOMEM(err, errlen);
    TRY(report_doc_table(doc, &t, err, errlen));

    sbuf b = {0};
    for (size_t k = 0; k < ev->n_reasons; k++)
        sb_add(&b, "%s• %s", k ? "\n" : "", ev->reasons[k]);
    return sb_paragraph(doc, &b, err, errlen);
}

static shimmy_status event_energy(report_doc *doc, ra_arena *a, const report_analysis *in,
                                  size_t e, char *err, size_t errlen)
{
    const ident_char_event *ev = &in->an->result.events[e];
    const ident_char_params *cp = &in->an->params;
    enum { MC = 4 };
    const char **mc = ra_alloc(a, MODEL_TYRE_N_MODELS * MC * sizeof *mc);
    if (mc == NULL)
        return NOMEM(err, errlen);
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++) {
        const model_tyre_assessment *as = &ev->assess[m];
        const char **r = mc + (size_t)m * MC;
        r[0] = m == (int)cp->reference ? ra_printf(a, "%s (reference)", model_tyre_model_name(m))
                                       : model_tyre_model_name(m);
        r[1] = num(a, as->w_over_a, "%+.3f");
        r[2] = as->inside ? "yes (unstable side)" : "no";
        r[3] = num(a, 100.0 * as->robustness, "%.0f %%");
    }
    static const char *const mh[MC] = {"tyre model", "W / (a_m² C_fα a)", "W > 0",
                                       "W > 0 in box"};
    static const report_align al[MC] = {REPORT_ALIGN_LEFT, REPORT_ALIGN_RIGHT,
                                        REPORT_ALIGN_LEFT, REPORT_ALIGN_RIGHT};
    report_table mt = {
        ra_printf(a,
                  "Energy judgement of event %zu per tyre model at its median point (λ = %.1fa, "
                  "η = %.2fa, ξ = %.1f°): energy per cycle W (eq. 2.16, phasor form), and the "
                  "fraction of the tyre-parameter box (σ %.3g-%.3ga, t_p %.3g-%.3ga) with "
                  "W > 0.",
                  e + 1, ev->lambda_over_a.median, ev->eta_over_a.median, ev->xi_deg.median,
                  cp->box.sigma_min, cp->box.sigma_max, cp->box.tp_min, cp->box.tp_max),
        MC, MODEL_TYRE_N_MODELS, mh, mc, al, 0.0};
    if (mt.caption == NULL || a->oom)
        return NOMEM(err, errlen);
    return report_doc_table(doc, &mt, err, errlen);
}

static const char *trend_text(int trend)
{
    static const char *const t[] = {"none", "offset", "offset + slope",
                                    "offset + slope + curvature"};
    return trend >= 0 && trend <= 3 ? t[trend] : "?";
}

#define MAX_KV 32
typedef struct kvs {
    report_kv kv[MAX_KV];
    size_t n;
} kvs;

static void kv(kvs *k, const char *key, const char *value)
{
    if (k->n < MAX_KV && value != NULL)
        k->kv[k->n++] = (report_kv){key, value};
}

/* One entry per row of a parameter table (common/params.h): the row's help,
 * then its value, unit and key, "not given" for a NAN that means so. */
static void kv_rows(kvs *k, ra_arena *a, const shimmy_param *t, size_t n, const void *obj)
{
    for (size_t i = 0; i < n; i++) {
        double v = shimmy_param_get(&t[i], obj);
        kv(k, t[i].help,
           isnan(v) ? ra_printf(a, "not given (%s)", t[i].key)
                    : ra_printf(a, "%.4g%s%s (%s)", v, t[i].unit[0] ? " " : "", t[i].unit,
                                t[i].key));
    }
}

/* "Predicted against measured": the main event and the model's modes at its
 * speed (f, damping, eta, xi, lambda). */
static shimmy_status prediction_table(report_doc *doc, ra_arena *a, const report_analysis *in,
                                      size_t e, char *err, size_t errlen)
{
    const report_prediction *pr = in->prediction;
    const ident_char_event *ev = &in->an->result.events[e];
    const double av = in->an->params.tyre.a;
    enum { PC = 6 };
    size_t rows = 1;
    for (size_t k = 0; k < pr->n_modes; k++)
        rows += pr->modes[k].im > 0;
    const char **c = ra_alloc(a, rows * PC * sizeof *c);
    if (c == NULL)
        return NOMEM(err, errlen);
    c[0] = ra_printf(a, "measured, event %zu", e + 1);
    c[1] = num(a, ev->f_hz.median, "%.2f");
    c[2] = num(a, 100.0 * ev->damping_ratio, "%.2f %%");
    c[3] = num(a, ev->eta_over_a.median, "%.2f");
    c[4] = num(a, ev->xi_deg.median, "%.1f");
    c[5] = num(a, ev->lambda_over_a.median, "%.1f");
    size_t r = 1;
    for (size_t k = 0; k < pr->n_modes; k++) {
        const model_gear_mode *m = &pr->modes[k];
        if (!(m->im > 0))
            continue;
        const char **q = c + r * PC;
        q[0] = ra_printf(a, "model, mode %zu", r);
        q[1] = num(a, m->freq_hz, "%.2f");
        q[2] = num(a, 100.0 * m->damping, "%.2f %%");
        q[3] = num(a, m->eta_m / av, "%.2f");
        q[4] = num(a, m->xi_deg, "%.1f");
        q[5] = num(a, m->wavelength_m / av, "%.1f");
        r++;
    }
    static const char *const h[PC] = {"", "f (Hz)", "damping", "η / a", "ξ (°)", "λ / a"};
    report_table t = {
        ra_printf(a,
                  "Predicted against measured: the modes of the gear model %s (eigenvalues, "
                  "`shimmy stability`) at the event's median speed %.2f m/s, with each mode's "
                  "shape at road level, against event %zu (medians; damping from the growth "
                  "rate, -g / (2 π f)).",
                  basename_of(pr->model_path), pr->v_mps, e + 1),
        PC, r, h, c, NULL, 0.0};
    if (t.caption == NULL || a->oom)
        return NOMEM(err, errlen);
    return report_doc_table(doc, &t, err, errlen);
}

static shimmy_status settings(report_doc *doc, ra_arena *a, const report_analysis *in,
                              const report_analysis_params *p, char *err, size_t errlen)
{
    const ident_motion_settings *ms = &in->an->motion.settings;
    const ident_char_params *cp = &in->an->params;
    const ident_char_result *r = &in->an->result;
    const ingest_gear *g = in->gear;
    double av = cp->tyre.a;
    ident_landing_params lp;
    ident_landing_params_init(&lp);
    if (in->landing_params != NULL)
        lp = *in->landing_params;

    TRY(report_doc_heading(doc, 1, "Settings and assumptions", err, errlen));
    TRY(report_doc_heading(doc, 2, "Assumptions and notes", err, errlen));
    sbuf b = {0};
    const ident_motion *m = &in->an->motion;
    for (size_t i = 0; i < in->an->n_notes; i++)
        sb_add(&b, "%s• %s", b.len ? "\n" : "", in->an->notes[i]);
    for (size_t i = 0; i < m->n_notes; i++)
        sb_add(&b, "%s• %s", b.len ? "\n" : "", m->notes[i]);
    for (size_t i = 0; i < in->rec->n_notes; i++)
        sb_add(&b, "%s• recording: %s", b.len ? "\n" : "", in->rec->notes[i]);
    if (b.len == 0)
        sb_add(&b, "None.");
    shimmy_status st = sb_paragraph(doc, &b, err, errlen);
    if (st != SHIMMY_OK)
        return st;

    kvs k = {.n = 0};
    TRY(report_doc_heading(doc, 2, "Axle motion", err, errlen));
    kv(&k, "sensor layout", ra_printf(a, "%s channels: %s", ms->layout_kind, ms->sensors));
    kv(&k, "solved motion", ms->layout);
    kv(&k, "condition number", ra_printf(a, "%.4g (worst over %zu availability patterns: %.4g)",
                                         ms->condition, ms->n_patterns, ms->condition_worst));
    kv(&k, "y_c", ms->roll_observable
                      ? ra_printf(a, "y_axle + R φ, R = %.4g m", ms->loaded_radius_m)
                      : "y_axle (roll not observable)");
    if (ms->integrated) {
        kv(&k, "double integration",
           ra_printf(a, "trapezoid twice, zero-phase Butterworth high-pass of order %d at "
                        "%.4g Hz after each",
                     ms->highpass_order, ms->highpass_hz));
        kv(&k, "edge padding", ms->padding);
        kv(&k, "unreliable margin", ra_printf(a, "%.4g s at each end of every segment",
                                             ms->unreliable_s));
    } else
        kv(&k, "integration", "none: displacement and angle channels used as they are");
    kv(&k, "gaps", ra_printf(a, "bridged up to %.4g s (%zu runs, %zu samples); segments "
                                "shorter than %.4g s dropped",
                             ms->max_bridge_s, ms->n_bridged_runs, ms->n_bridged_samples,
                             ms->min_segment_s));
    kv(&k, "segments", ra_printf(a, "lateral %zu, yaw %zu, roll %zu", ms->n_segments[0],
                                 ms->n_segments[1], ms->n_segments[2]));
    kv(&k, "resampling", ms->resampling);
    if (ms->time_base[0] != '\0')
        kv(&k, "time base", ms->time_base);
    kv(&k, "ground speed", ms->speed);
    kv(&k, "strut deflection", ms->strut);
    kv(&k, "wheel speeds", ms->wheels);
    TRY(report_doc_kvlist(doc, k.kv, k.n, err, errlen));

    k.n = 0;
    TRY(report_doc_heading(doc, 2, "Characteristics and verdict", err, errlen));
    kv(&k, "shimmy band", ra_printf(a, "%g-%g Hz", cp->fit.band_lo_hz, cp->fit.band_hi_hz));
    kv(&k, "dominant frequency",
       ra_printf(a, "%.4g Hz (%s)", r->f_dom_hz,
                 isfinite(cp->f_dom_hz) ? "given" : "Welch peak of yaw plus lateral motion"));
    kv(&k, "windows",
       ra_printf(a, "%.4g s (%zu samples) every %.4g s (%zu samples): %g and %g periods of the "
                    "dominant frequency",
                 r->window_s, r->window_n, r->hop_s, r->hop_n, cp->window_cycles,
                 cp->hop_cycles));
    kv(&k, "fit",
       ra_printf(a, "joint damped sinusoid of y_c and ψ (one f, one growth rate), trend %s, "
                    "Levenberg-Marquardt (at most %d iterations, tolerance %g), start at the "
                    "zero-padded (x%g) FFT peak",
                 trend_text(cp->fit.trend), cp->fit.max_iter, cp->fit.tol, cp->fit.pad_factor));
    kv(&k, "windows counted",
       ra_printf(a, "%zu, of which %zu usable and %zu with an oscillation", r->n_windows,
                 r->n_usable, r->n_present));
    kv(&k, "reference tyre model", model_tyre_model_title(cp->reference));
    TRY(report_doc_kvlist(doc, k.kv, k.n, err, errlen));
    /* the settings themselves: the rows of the library's table */
    k.n = 0;
    TRY(report_doc_heading(doc, 2, "Characteristics settings", err, errlen));
    kv_rows(&k, a, ident_char_params_table, ident_char_params_table_n, cp);
    TRY(report_doc_kvlist(doc, k.kv, k.n, err, errlen));

    k.n = 0;
    TRY(report_doc_heading(doc, 2, "Tyre and gear", err, errlen));
    kv(&k, "half contact length a", ra_printf(a, "%.4g m", av));
    kv(&k, "relaxation length σ", ra_printf(a, "%.4g m = %.3ga", cp->tyre.sigma,
                                            cp->tyre.sigma / av));
    kv(&k, "pneumatic trail t_p", ra_printf(a, "%.4g m = %.3ga", cp->tyre.t_p,
                                            cp->tyre.t_p / av));
    kv(&k, "tyre-parameter box",
       ra_printf(a, "σ %.3g-%.3ga (%zu points), t_p %.3g-%.3ga (%zu points)", cp->box.sigma_min,
                 cp->box.sigma_max, cp->box.n_sigma, cp->box.tp_min, cp->box.tp_max,
                 cp->box.n_tp));
    kv(&k, "loaded radius R", num(a, g->loaded_radius_m, "%.4g m"));
    kv(&k, "rolling radius R_e", num(a, g->rolling_radius_m, "%.4g m"));
    TRY(report_doc_kvlist(doc, k.kv, k.n, err, errlen));

    k.n = 0;
    TRY(report_doc_heading(doc, 2, "Landing events and figures", err, errlen));
    kv_rows(&k, a, ident_landing_params_table, ident_landing_params_table_n, &lp);
    kv_rows(&k, a, report_analysis_params_table, report_analysis_params_table_n, p);
    TRY(report_doc_kvlist(doc, k.kv, k.n, err, errlen));
    return a->oom ? NOMEM(err, errlen) : SHIMMY_OK;
}

static shimmy_status channel_table(report_doc *doc, ra_arena *a, const report_analysis *in,
                                   char *err, size_t errlen)
{
    const ingest_recording *rec = in->rec;
    TRY(report_doc_heading(doc, 1, "Channels", err, errlen));
    sbuf b = {0};
    sb_add(&b, "Recording %s (%s%s%s).", in->recording_path, ingest_format_name(rec->format),
           rec->format_detail ? ", " : "", rec->format_detail ? rec->format_detail : "");
    for (size_t i = 0; i < rec->n_timebases; i++) {
        const ingest_timebase *tb = &rec->timebases[i];
        const ingest_time_result *tr = &in->time[i];
        sb_add(&b, "\nTime base %zu: %s, %zu samples from %.9g s at %.9g Hz, %s", i + 1,
               tb->source, tb->n, tb->t0_s, tb->rate_hz,
               tr->uniform ? "uniform" : "explicit times");
        if (!tr->uniform && isfinite(tr->median_dt_s))
            sb_add(&b, ", %zu gap%s, jitter %.3g %%", tr->n_gaps, tr->n_gaps == 1 ? "" : "s",
                   100.0 * tr->jitter);
        if (tr->n_gaps > 0)
            sb_add(&b, "; first gap at %.9g s, largest %.6g s", tr->first_gap_s,
                   tr->largest_gap_s);
        sb_add(&b, ".");
    }
    shimmy_status st = sb_paragraph(doc, &b, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    /* Two tables (the 13 columns of `shimmy info` do not fit A4 portrait):
     * what each channel is, and its values. */
    enum { NA = 9, NB = 5 };
    static const char *const ha[NA] = {"channel", "role", "unit", "samples", "rate (Hz)",
                                       "duration (s)", "NaN", "clipping", "time"};
    static const report_align aa[NA] = {REPORT_ALIGN_LEFT,  REPORT_ALIGN_LEFT,
                                        REPORT_ALIGN_LEFT,  REPORT_ALIGN_RIGHT,
                                        REPORT_ALIGN_RIGHT, REPORT_ALIGN_RIGHT,
                                        REPORT_ALIGN_RIGHT, REPORT_ALIGN_LEFT,
                                        REPORT_ALIGN_LEFT};
    static const char *const hb[NB] = {"channel (unit)", "min", "max", "mean", "RMS"};
    const char **ca = ra_alloc(a, (rec->n_channels + 1) * NA * sizeof *ca);
    const char **cb = ra_alloc(a, (rec->n_channels + 1) * NB * sizeof *cb);
    if (ca == NULL || cb == NULL)
        return NOMEM(err, errlen);
    for (size_t c = 0; c < rec->n_channels; c++) {
        const ingest_channel *ch = &rec->channels[c];
        const ingest_channel_stats *s = &in->stats[c];
        const ingest_gear_channel *g = ingest_gear_find(in->gear, ch->name);
        const ingest_time_result *tr = &in->time[ch->timebase];
        const char **row = ca + c * NA;
        const char *from = g && g->unit ? g->unit : ch->unit_file;
        row[0] = ch->name;
        row[1] = g ? ingest_role_name(g->role) : "-";
        row[2] = ch->converted && strcmp(from, ch->unit) != 0
                     ? ra_printf(a, "%s → %s", from[0] ? ra_unit_text(a, from) : "?",
                                 ra_unit_text(a, ch->unit))
                     : (ch->unit[0] ? ra_unit_text(a, ch->unit) : "-");
        row[3] = ra_printf(a, "%zu", s->n);
        row[4] = num(a, s->rate_hz > 0 ? s->rate_hz : NAN, "%.6g");
        row[5] = num(a, s->duration_s, "%.6g");
        row[6] = ra_printf(a, "%zu", s->nan_count);
        row[7] = s->clip.n_runs > 0
                     ? ra_printf(a, "CLIPPED: %zu samples in %zu runs from %.6g s",
                                 s->clip.n_samples, s->clip.n_runs, s->clip_first_s)
                 : s->clip.constant ? "constant"
                                    : "-";
        row[8] = tr->n_gaps > 0 ? ra_printf(a, "GAPS: %zu from %.6g s%s", tr->n_gaps,
                                            tr->first_gap_s, tr->jitter_flag ? ", JITTER" : "")
                 : tr->jitter_flag ? "JITTER"
                                   : "ok";
        row = cb + c * NB;
        row[0] = ra_printf(a, "%s (%s)", ch->name,
                           ch->unit[0] ? ra_unit_text(a, ch->unit) : "-");
        row[1] = num(a, s->clip.min, "%.5g");
        row[2] = num(a, s->clip.max, "%.5g");
        row[3] = num(a, s->mean, "%.5g");
        row[4] = num(a, s->rms, "%.5g");
    }
    report_table t = {"The channels as `shimmy info` gives them: role in the gear file, unit "
                      "(file or gear file → SI), samples, rate, duration, missing samples, "
                      "suspected clipping (runs of samples stuck at the channel's extreme) "
                      "and the time base's gaps and jitter.",
                      NA, rec->n_channels, ha, ca, aa, 8.0};
    if (a->oom)
        return NOMEM(err, errlen);
    TRY(report_doc_table(doc, &t, err, errlen));
    report_table tb = {"Values of the channels, in SI after conversion, over their finite "
                       "samples.",
                       NB, rec->n_channels, hb, cb, NULL, 8.0};
    return report_doc_table(doc, &tb, err, errlen);
}

/* ---------------------------------------------------------- document -- */

typedef struct doc_job {
    const report_analysis *in;
    const report_analysis_params *p;
    const ra_figs *fs;
    const size_t *order;  /* figure indices in document order */
    size_t nfig;
    const char *const *files;
    size_t nfiles;
} doc_job;

static shimmy_status add_figure(report_doc *doc, const doc_job *j, size_t k, size_t *done,
                                char *err, size_t errlen)
{
    const ra_fig *f = &j->fs->f[j->order[k]];
    shimmy_status st = report_doc_figure(doc, &f->fig, f->caption, err, errlen);
    if (st != SHIMMY_OK)
        shimmy_err_prefix(err, errlen, "figure %s", f->stem);
    if (j->in->progress)
        j->in->progress("report", (double)++*done / (double)(4 * j->nfig + 2));
    return st;
}

/* The sensor layout of the gear file (plan and side view). */
static shimmy_status fig_layout(const report_analysis *in, ra_figs *fs, char *err,
                                size_t errlen)
{
    if (in->gear == NULL)
        return SHIMMY_OK;
    report_layout_sensor *sensors = ra_alloc(&fs->mem, 64 * sizeof *sensors);
    report_layout *lay = ra_alloc(&fs->mem, sizeof *lay);
    if (sensors == NULL || lay == NULL)
        return NOMEM(err, errlen);
    report_layout_from_gear(in->gear, sensors, lay);
    if (lay->nsensors == 0)
        return SHIMMY_OK;
    const char *cap = ra_printf(
        &fs->mem,
        "Sensor layout of the gear file in the gear frame (origin at the wheel-axle centre, "
        "x forward, y left, z up: not the aircraft body axes), plan view from above and side "
        "view from the left: each sensor at its position with its axis as an arrow (out of "
        "the view plane: a dot in a circle towards the viewer, a cross away from it); wheels "
        "of the loaded radius %.3g m, the strut above the axle.",
        lay->wheel_radius_m);
    if (ra_add(fs, "layout", RA_SEC_GEAR, report_figure_layout(lay), cap))
        return NOMEM(err, errlen);
    return SHIMMY_OK;
}

static shimmy_status build(report_doc *doc, ra_arena *a, const doc_job *j, size_t *done,
                           char *err, size_t errlen)
{
    const report_analysis *in = j->in;
    const ident_analysis *an = in->an;
    const ident_char_result *r = &an->result;
    const ident_motion *m = &an->motion;
    const ident_landing *L = in->landing;
    kvs k = {.n = 0};
    for (int c = 0; in->gear != NULL && c < INGEST_CASE_N_KEYS; c++)
        if (in->gear->case_info[c] != NULL)
            kv(&k, ingest_case_key_label(c), in->gear->case_info[c]);
    kv(&k, "Recording", in->recording_path);
    if (in->recording_sha256 != NULL && in->recording_sha256[0] != '\0')
        kv(&k, "Recording SHA-256", in->recording_sha256);
    kv(&k, "Gear file", in->gear_path);
    if (in->gear_sha256 != NULL && in->gear_sha256[0] != '\0')
        kv(&k, "Gear file SHA-256", in->gear_sha256);
    kv(&k, "Analysis date", in->date);
    kv(&k, "Software", ra_printf(a, "shimmy %s (build %s)", SHIMMY_VERSION,
                                 shimmy_build_commit()));
    if (in->command_line != NULL && in->command_line[0] != '\0')
        kv(&k, "Command", in->command_line);
    kv(&k, "Analysed span", ra_printf(a, "%.3f-%.3f s, %zu samples at %.6g Hz", m->t_s[0],
                                      m->t_s[m->n - 1], m->n, m->rate_hz));
    if (L != NULL) {
        sbuf b = {0};
        if (isfinite(L->t_touchdown_s))
            sb_add(&b, "touchdown %.3f s (%s)", L->t_touchdown_s, L->touchdown_by);
        else
            sb_add(&b, "%s", L->on_ground_at_start ? "on the ground from the start"
                                                  : "no touchdown found");
        for (size_t c = 0; c < L->n_contacts; c++) {
            if (isfinite(L->t_liftoff_s[c]))
                sb_add(&b, ", lift-off %.3f s", L->t_liftoff_s[c]);
            if (c + 1 < L->n_contacts && isfinite(L->t_contact_s[c + 1]))
                sb_add(&b, ", contact %zu at %.3f s", c + 2, L->t_contact_s[c + 1]);
        }
        kv(&k, "Landing", b.s ? ra_printf(a, "%s", b.s) : NULL);
        a->oom |= b.oom;
        free(b.s);
    }
    if (a->oom)
        return NOMEM(err, errlen);
    TRY(report_doc_title(doc,
                         ra_printf(a, "Shimmy investigation: %s",
                                   basename_of(in->recording_path)),
                         k.kv, k.n, err, errlen));
    TRY(verdict_box(doc, in, err, errlen));

    TRY(report_doc_heading(doc, 1, "Events", err, errlen));
    if (r->n_events == 0) {
        const char *why = ra_printf(
            a,
            "No event: no run of at least %zu usable windows with an oscillation (yaw "
            "amplitude >= %.3g deg, R² >= %.2g). The largest yaw amplitude of the usable "
            "windows outside events was %s deg. %zu of %zu windows were usable.",
            an->params.min_event_windows, SHIMMY_DEG_PER_RAD * an->params.min_amp_psi_rad,
            an->params.min_r2, num(a, SHIMMY_DEG_PER_RAD * r->max_amp_psi_quiet_rad, "%.3g"),
            r->n_usable, r->n_windows);
        TRY(report_doc_paragraph(doc, why, err, errlen));
    }
    TRY(events_overview(doc, a, in, err, errlen));
    for (size_t e = 0; e < r->n_events; e++) {
        const ident_char_event *ev = &r->events[e];
        TRY(report_doc_heading(doc, 2,
                               ra_printf(a, "Event %zu: %.2f-%.2f s, %.2f Hz: %s", e + 1,
                                         ev->t_start_s, ev->t_end_s, ev->f_hz.median,
                                         ident_verdict_name(ev->verdict)),
                               err, errlen));
        /* table and reasons, the stability plot, the energy per model, the
         * robustness */
        TRY(event_table(doc, a, in, e, err, errlen));
        for (size_t q = 0; q < j->nfig; q++)
            if (j->fs->f[j->order[q]].event == (long)e &&
                strncmp(j->fs->f[j->order[q]].stem, "stability", 9) == 0)
                TRY(add_figure(doc, j, q, done, err, errlen));
        TRY(event_energy(doc, a, in, e, err, errlen));
        if (in->prediction != NULL && (long)e == report_analysis_main_event(r))
            TRY(prediction_table(doc, a, in, e, err, errlen));
        for (size_t q = 0; q < j->nfig; q++)
            if (j->fs->f[j->order[q]].event == (long)e &&
                strncmp(j->fs->f[j->order[q]].stem, "stability", 9) != 0)
                TRY(add_figure(doc, j, q, done, err, errlen));
    }

    TRY(report_doc_heading(doc, 1, "Measurements", err, errlen));
    char reasons[256];
    ident_char_reason_text(r->unusable_reasons, reasons, sizeof reasons);
    if (r->unusable_reasons == 0)
        snprintf(reasons, sizeof reasons, "none");
    TRY(report_doc_paragraph(
        doc,
        ra_printf(a,
                  "From the landing to the axle motion and the characteristics per window. "
                  "%zu of %zu analysis windows were usable (what made the others unusable: "
                  "%s).",
                  r->n_usable, r->n_windows, reasons),
        err, errlen));
    for (size_t q = 0; q < j->nfig; q++)
        if (j->fs->f[j->order[q]].section == RA_SEC_MEASURED)
            TRY(add_figure(doc, j, q, done, err, errlen));

    TRY(report_doc_heading(doc, 1, "Plausibility of the gear file", err, errlen));
    TRY(report_doc_paragraph(
        doc,
        "Every analysis checks that the gear file fits the recording: sensor positions "
        "(metres from the axle centre), each longitudinal accelerometer against the "
        "deceleration from the ground speed, the wheel speeds times the rolling radius "
        "against the ground speed, the residual of a redundant sensor layout, how far "
        "eta and xi could move when roll is not observable, and the verdict re-computed "
        "with each sensor's axis reversed in turn.",
        err, errlen));
    for (size_t q = 0; q < j->nfig; q++)
        if (j->fs->f[j->order[q]].section == RA_SEC_GEAR)
            TRY(add_figure(doc, j, q, done, err, errlen));
    for (size_t i = 0; i < an->plaus.n; i++) {
        const ident_plaus_item *it = &an->plaus.items[i];
        TRY(report_doc_paragraph(doc,
                                 ra_printf(a, "%s (%s): %s.",
                                           ident_plaus_level_name(it->level), it->check,
                                           it->text),
                                 err, errlen));
    }
    TRY(settings(doc, a, in, j->p, err, errlen));
    TRY(channel_table(doc, a, in, err, errlen));

    TRY(report_doc_heading(doc, 1, "Files", err, errlen));
    kvs fk = {.n = 0};
    kv(&fk, "report.pdf, report.html", "this report (A4 PDF; one self-contained HTML file)");
    kv(&fk, "figures/", ra_printf(a, "the %zu figures as PNG (150 dpi) and SVG, numbered as "
                                     "here",
                                  j->nfig));
    for (size_t i = 0; i < j->nfiles; i++) {
        const char *name = j->files[i], *what = "";
        if (strcmp(name, "characteristics.csv") == 0)
            what = "one row per analysis window (its columns are documented in docs/outputs.md)";
        else if (strcmp(name, "motion.mat") == 0)
            what = "axle motion, MAT v5 (time_s, y_axle_m, y_c_m, psi_deg, v_mps, ...)";
        else if (strcmp(name, "summary.json") == 0)
            what = "events, verdicts, reasons and every setting (JSON)";
        kv(&fk, name, what);
    }
    TRY(report_doc_kvlist(doc, fk.kv, fk.n, err, errlen));
    return a->oom ? NOMEM(err, errlen) : SHIMMY_OK;
}

static shimmy_status write_doc(const char *path, const doc_job *j, ra_arena *a, size_t *done,
                               char *err, size_t errlen)
{
    report_doc *doc = NULL;
    shimmy_status st = report_doc_open(path, &doc, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    st = build(doc, a, j, done, err, errlen);
    if (st != SHIMMY_OK && a->oom)
        st = NOMEM(err, errlen); /* a text the arena could not hold, missing */
    if (st != SHIMMY_OK) {
        report_doc_destroy(doc);
        shimmy_err_prefix(err, errlen, "%s", path);
        return st;
    }
    st = report_doc_finish(doc, err, errlen);
    if (st != SHIMMY_OK)
        shimmy_err_prefix(err, errlen, "%s", path);
    return st;
}

shimmy_status report_analysis_write(const report_analysis *in,
                                    const report_analysis_params *p, const char *dir,
                                    char *err, size_t errlen)
{
    report_analysis_params def;
    if (p == NULL) {
        report_analysis_params_init(&def);
        p = &def;
    }
    shimmy_status st = check_input(in, p, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    ra_figs *fs = calloc(1, sizeof *fs);
    if (fs == NULL)
        return NOMEM(err, errlen);
    const ident_motion *m = &in->an->motion;
    fs->t0 = m->t_s[0];
    fs->t1 = m->t_s[m->n - 1];
    size_t *order = NULL;
    char *path = NULL;
    size_t plen = strlen(dir) + 128;

    st = ra_fig_stability(in, p, fs, err, errlen);
    if (st == SHIMMY_OK)
        st = ra_fig_operating(in, p, fs, err, errlen);
    if (st == SHIMMY_OK)
        st = ra_fig_accelerations(in, p, fs, err, errlen);
    if (st == SHIMMY_OK)
        st = ra_fig_spectrogram(in, p, fs, err, errlen);
    if (st == SHIMMY_OK)
        st = ra_fig_axle(in, p, fs, err, errlen);
    if (st == SHIMMY_OK)
        st = ra_fig_characteristics(in, p, fs, err, errlen);
    if (st == SHIMMY_OK)
        st = fig_layout(in, fs, err, errlen);
    if (st != SHIMMY_OK)
        goto done;
    order = malloc((fs->n + 1) * sizeof *order);
    path = malloc(plen);
    if (order == NULL || path == NULL) {
        st = NOMEM(err, errlen);
        goto done;
    }
    /* Document order: each event's figures after its tables, then the
     * measurements; files are numbered in that order. */
    size_t no = 0;
    for (size_t e = 0; e < in->an->result.n_events; e++)
        for (size_t i = 0; i < fs->n; i++)
            if (fs->f[i].event == (long)e)
                order[no++] = i;
    for (size_t i = 0; i < fs->n; i++)
        if (fs->f[i].section == RA_SEC_MEASURED)
            order[no++] = i;
    for (size_t i = 0; i < fs->n; i++)
        if (fs->f[i].section == RA_SEC_GEAR)
            order[no++] = i;

    snprintf(path, plen, "%s/figures", dir);
    if (mkdir(path, 0777) != 0 && errno != EEXIST) {
        st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot create: %s", path,
                         strerror(errno));
        goto done;
    }
    size_t done_steps = 0;
    for (size_t q = 0; q < no && st == SHIMMY_OK; q++) {
        const ra_fig *f = &fs->f[order[q]];
        static const char *const ext[2] = {"png", "svg"};
        for (int x = 0; x < 2 && st == SHIMMY_OK; x++) {
            snprintf(path, plen, "%s/figures/%02zu_%s.%s", dir, q + 1, f->stem, ext[x]);
            st = report_figure_render(&f->fig, path, err, errlen);
            if (st != SHIMMY_OK)
                shimmy_err_prefix(err, errlen, "%s", path);
            if (in->progress)
                in->progress("report", (double)++done_steps / (double)(4 * no + 2));
        }
    }
    doc_job j = {in, p, fs, order, no, in->files, in->files ? in->nfiles : 0};
    static const char *const docs[2] = {"report.pdf", "report.html"};
    for (int d = 0; d < 2 && st == SHIMMY_OK; d++) {
        snprintf(path, plen, "%s/%s", dir, docs[d]);
        st = write_doc(path, &j, &fs->mem, &done_steps, err, errlen);
        if (in->progress)
            in->progress("report", (double)++done_steps / (double)(4 * no + 2));
    }
done:
    ra_free(&fs->mem);
    free(fs);
    free(order);
    free(path);
    return st;
}
