/*
 * compare_report.c - the comparison report of `shimmy compare` (report.h,
 * "The comparison report"): the figures of a measured event against its
 * simulation (thesis section 6.2: figures 6.10 / 6.18 and 6.11 / 6.19 on one
 * set of axes), the table of differences, the Sprague & Geers metrics and
 * the summary, as figures/NN_name.png and .svg, report.pdf and report.html.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "common/numeric.h"
#include "report/analysis_internal.h"
#include "identify/compare.h"
#include "report/report.h"

#define NOMEM(err, errlen) shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "report: out of memory")
#define TRY(x)                                 \
    do {                                       \
        shimmy_status st_ = (x);               \
        if (st_ != SHIMMY_OK)                  \
            return st_;                        \
    } while (0)

#define PLOT_COLUMNS 1000

static const char *basename_of(const char *path)
{
    const char *s = strrchr(path, '/');
    return s != NULL ? s + 1 : path;
}

static double xi_near(double xi, double ref)
{
    if (!isfinite(xi) || !isfinite(ref))
        return xi;
    while (xi - ref > 180.0)
        xi -= 360.0;
    while (ref - xi > 180.0)
        xi += 360.0;
    return xi;
}

static int window_shown(const ident_char_window *w)
{
    return w->usable && w->present && w->fit_ok && isfinite(w->f_hz);
}

/* The time range of the figures: the paired events +- 1 s, within the
 * common base (measured clock). */
static void figure_range(const report_comparison *in, double *x0, double *x1)
{
    const ident_comparison *c = in->cmp;
    double a = INFINITY, b = -INFINITY;
    for (size_t k = 0; k < c->n_pairs; k++) {
        const ident_char_event *em = &in->measured->result.events[c->pairs[k].measured];
        const ident_char_event *es = &in->simulated->result.events[c->pairs[k].simulated];
        a = fmin(a, fmin(em->t_start_s, es->t_start_s + c->shift_s));
        b = fmax(b, fmax(em->t_end_s, es->t_end_s + c->shift_s));
    }
    a -= 1.0;
    b += 1.0;
    if (c->n > 1) {
        a = fmax(a, c->t_s[0]);
        b = fmin(b, c->t_s[c->n - 1]);
    }
    if (!(b > a) && c->n > 1) {
        a = c->t_s[0];
        b = c->t_s[c->n - 1];
    }
    *x0 = a;
    *x1 = b;
}

/* ------------------------------------------------------------ figures -- */

/* Overlaid y_c, psi and the yaw envelopes on the common base (figures
 * 6.10 and 6.18 on one set of axes). */
static shimmy_status fig_axle(const report_comparison *in, ra_figs *fs, char *err,
                              size_t errlen)
{
    ra_arena *a = &fs->mem;
    const ident_comparison *c = in->cmp;
    if (c->n < 2)
        return SHIMMY_OK;
    double x0, x1;
    figure_range(in, &x0, &x1);
    double *y[2], *psi[2], *env[2];
    for (int s = 0; s < 2; s++) {
        y[s] = ra_doubles(a, c->n);
        psi[s] = ra_doubles(a, c->n);
        env[s] = ra_doubles(a, c->n);
        if (!y[s] || !psi[s] || !env[s])
            return NOMEM(err, errlen);
        for (size_t i = 0; i < c->n; i++) {
            y[s][i] = 1e3 * c->y_c_m[s][i];
            psi[s][i] = SHIMMY_DEG_PER_RAD * c->psi_rad[s][i];
            env[s][i] = SHIMMY_DEG_PER_RAD * c->envelope_rad[s][i];
        }
    }
    static const char *const who[2] = {"measured", "simulated"};
    report_curve *cv = ra_alloc(a, 6 * sizeof *cv);
    report_panel *pn = ra_alloc(a, 3 * sizeof *pn);
    report_timeseries *ts = ra_alloc(a, sizeof *ts);
    report_vmarker *mk = ra_alloc(a, 2 * sizeof *mk);
    if (!cv || !pn || !ts || !mk)
        return NOMEM(err, errlen);
    double *series[3][2] = {{y[0], y[1]}, {psi[0], psi[1]}, {env[0], env[1]}};
    for (int q = 0; q < 3; q++)
        for (int s = 0; s < 2; s++) {
            ra_series r;
            if (ra_reduce(a, c->t_s, series[q][s], c->n, x0, x1, PLOT_COLUMNS, &r) != 0)
                return NOMEM(err, errlen);
            if (r.n == 0)
                return SHIMMY_OK;
            cv[2 * q + s] = ra_curve(who[s], r.x, r.y, r.n, REPORT_DRAW_LINE, s);
        }
    static const char *const ylab[3] = {"y_c (mm)", "ψ (deg)", "yaw envelope (deg)"};
    for (int q = 0; q < 3; q++)
        pn[q] = ra_panel(ylab[q], cv + 2 * q, 2);
    *ts = ra_series_fig("Axle motion: measured and simulated (simulation shifted)", pn, 3);
    size_t nm = 0;
    if (c->align.automatic && isfinite(c->align.onset_measured_s)) {
        mk[nm++] = (report_vmarker){c->align.onset_measured_s, "onset (measured)"};
        double os = c->align.onset_simulated_s + c->shift_s;
        if (fabs(os - c->align.onset_measured_s) > 0.05 * (x1 - x0))
            mk[nm++] = (report_vmarker){os, "onset (simulated)"};
    }
    ts->markers = mk;
    ts->nmarkers = nm;
    ts->xmin = x0;
    ts->xmax = x1;
    report_figure f = report_figure_timeseries(ts);
    const char *cap = ra_printf(
        a,
        "Axle motion of the measurement and of the simulation on one time base (thesis figures "
        "6.10 and 6.18): lateral displacement of the contact centre y_c, yaw angle ψ, and the "
        "smoothed yaw envelopes that aligned them. The simulation is resampled to the "
        "measured %.6g Hz (polyphase, up/down = %zu/%zu) and its clock shifted by %+.3f s%s.",
        c->rate_hz, c->up, c->down, c->shift_s,
        c->align.automatic ? " (automatic: envelope onsets refined by cross-correlation)"
                           : " (given)");
    if (a->oom || ra_add(fs, "axle_motion", RA_SEC_MEASURED, f, cap))
        return NOMEM(err, errlen);
    return SHIMMY_OK;
}

/* The characteristics per window of both sides against time (figures 6.11
 * and 6.19 on one set of axes). */
static shimmy_status fig_characteristics(const report_comparison *in, ra_figs *fs, char *err,
                                         size_t errlen)
{
    ra_arena *a = &fs->mem;
    const ident_comparison *c = in->cmp;
    const ident_analysis *side[2] = {in->measured, in->simulated};
    double shift[2] = {0.0, c->shift_s};
    double av = in->measured->params.tyre.a;
    double x0, x1;
    figure_range(in, &x0, &x1);
    long mp = ident_compare_main_pair(c);
    double xi_ref = mp >= 0 ? in->measured->result.events[c->pairs[mp].measured].xi_deg.median
                            : 180.0;
    enum { Q_F, Q_L, Q_ETA, Q_XI, NQ };
    static const char *const ylab[NQ] = {"f (Hz)", "λ / a", "η / a", "ξ (deg)"};
    report_curve *cv = ra_alloc(a, 2 * NQ * sizeof *cv);
    report_panel *pn = ra_alloc(a, NQ * sizeof *pn);
    report_timeseries *ts = ra_alloc(a, sizeof *ts);
    if (!cv || !pn || !ts)
        return NOMEM(err, errlen);
    size_t shown = 0;
    for (int s = 0; s < 2; s++) {
        const ident_char_result *r = &side[s]->result;
        size_t nw = r->n_windows ? r->n_windows : 1;
        double *t = ra_doubles(a, nw);
        double *v[NQ], *lo[NQ], *hi[NQ];
        if (t == NULL)
            return NOMEM(err, errlen);
        for (int q = 0; q < NQ; q++) {
            v[q] = ra_doubles(a, nw);
            lo[q] = ra_doubles(a, nw);
            hi[q] = ra_doubles(a, nw);
            if (!v[q] || !lo[q] || !hi[q])
                return NOMEM(err, errlen);
        }
        for (size_t i = 0; i < r->n_windows; i++) {
            const ident_char_window *w = &r->windows[i];
            double tm = w->t_mid_s + shift[s];
            t[i] = tm;
            if (!window_shown(w) || tm < x0 || tm > x1)
                continue;
            shown++;
            double val[NQ] = {w->f_hz, w->lambda_m / av, w->eta_m / av,
                              xi_near(w->xi_deg, xi_ref)};
            double se[NQ] = {w->f_se_hz, w->lambda_m / av * w->f_se_hz / w->f_hz,
                             w->eta_se_m / av, w->xi_se_deg};
            for (int q = 0; q < NQ; q++) {
                v[q][i] = val[q];
                if (isfinite(se[q])) {
                    lo[q][i] = val[q] - se[q];
                    hi[q][i] = val[q] + se[q];
                }
            }
        }
        for (int q = 0; q < NQ; q++) {
            report_curve *k = &cv[2 * q + s];
            *k = ra_curve(s ? "simulated windows ± 1 stderr" : "measured windows ± 1 stderr", t,
                          v[q], r->n_windows ? r->n_windows : 1, REPORT_DRAW_LINE_POINTS, s);
            k->y_lo = lo[q];
            k->y_hi = hi[q];
        }
    }
    if (shown == 0)
        return SHIMMY_OK;
    /* a side without a shown window would have a curve without data */
    size_t per_panel = 2;
    for (int s = 0; s < 2; s++) {
        size_t ok = 0;
        for (size_t i = 0; i < cv[s].n; i++)
            ok += isfinite(cv[s].x[i]) && isfinite(cv[s].y[i]);
        if (ok == 0) {
            for (int q = 0; q < NQ; q++)
                cv[2 * q] = cv[2 * q + 1 - s];
            per_panel = 1;
        }
    }
    for (int q = 0; q < NQ; q++)
        pn[q] = ra_panel(ylab[q], cv + 2 * q, per_panel);
    *ts = ra_series_fig("Characteristics per window: measured and simulated", pn, NQ);
    ts->xmin = x0;
    ts->xmax = x1;
    report_figure f = report_figure_timeseries(ts);
    const char *cap = ra_printf(
        a,
        "Characteristics of the measured and the simulated oscillation per analysis window "
        "against time (thesis figures 6.11 and 6.19 on one set of axes; the simulated windows "
        "at their centre time plus the shift of %+.3f s): frequency f, wavelength λ, "
        "amplitude ratio η (both in units of a = %.4g m) and phase ξ, each with ± 1 standard "
        "error. Usable windows with the oscillation present only.",
        c->shift_s, av);
    if (a->oom || ra_add(fs, "characteristics", RA_SEC_MEASURED, f, cap))
        return NOMEM(err, errlen);
    return SHIMMY_OK;
}

/* Differences per window pair against time. */
static shimmy_status fig_differences(const report_comparison *in, ra_figs *fs, char *err,
                                     size_t errlen)
{
    ra_arena *a = &fs->mem;
    const ident_comparison *c = in->cmp;
    size_t n = c->n_windows;
    if (n == 0)
        return SHIMMY_OK;
    enum { D_F, D_ETA, D_XI, ND };
    static const char *const ylab[ND] = {"Δf (%)", "Δη (%)", "Δξ (deg)"};
    double *t = ra_doubles(a, n), *v[ND], *lo[ND], *hi[ND];
    report_curve *cv = ra_alloc(a, ND * sizeof *cv);
    report_panel *pn = ra_alloc(a, ND * sizeof *pn);
    report_timeseries *ts = ra_alloc(a, sizeof *ts);
    if (!t || !cv || !pn || !ts)
        return NOMEM(err, errlen);
    for (int q = 0; q < ND; q++) {
        v[q] = ra_doubles(a, n);
        lo[q] = ra_doubles(a, n);
        hi[q] = ra_doubles(a, n);
        if (!v[q] || !lo[q] || !hi[q])
            return NOMEM(err, errlen);
    }
    size_t ok = 0;
    for (size_t w = 0; w < n; w++) {
        const ident_compare_window *cw = &c->windows[w];
        t[w] = cw->t_mid_s;
        const ident_diff *d[ND] = {&cw->d.f_pct, &cw->d.eta_pct, &cw->d.xi_deg};
        for (int q = 0; q < ND; q++) {
            v[q][w] = d[q]->value;
            if (isfinite(d[q]->se)) {
                lo[q][w] = d[q]->value - d[q]->se;
                hi[q][w] = d[q]->value + d[q]->se;
            }
        }
        ok += isfinite(v[D_F][w]);
    }
    if (ok == 0)
        return SHIMMY_OK;
    for (int q = 0; q < ND; q++) {
        cv[q] = ra_curve("simulated − measured ± 1 stderr", t, v[q], n, REPORT_DRAW_POINTS, 2);
        cv[q].y_lo = lo[q];
        cv[q].y_hi = hi[q];
        pn[q] = ra_panel(ylab[q], cv + q, 1);
    }
    *ts = ra_series_fig("Differences per window pair (simulated − measured)", pn, ND);
    ts->xmin = ts->xmax = NAN;
    report_figure f = report_figure_timeseries(ts);
    const char *cap = ra_printf(
        a,
        "Differences per window pair against time, simulated minus measured: frequency and "
        "amplitude ratio in per cent of the measured value, phase ξ in degrees (wrapped into "
        "(−180, 180]), each with the standard error from the two windows' standard errors. "
        "A measured window is paired with the simulated window whose centre (after the shift) "
        "is nearest, within half a hop; %zu pairs.",
        n);
    if (a->oom || ra_add(fs, "differences", RA_SEC_MEASURED, f, cap))
        return NOMEM(err, errlen);
    return SHIMMY_OK;
}

/* Both window sets of the main pair on one stability-circle plot, with
 * the W = 0 circles of the reference model at the two median wavelengths. */
static shimmy_status fig_stability(const report_comparison *in, ra_figs *fs, char *err,
                                   size_t errlen)
{
    ra_arena *a = &fs->mem;
    const ident_comparison *c = in->cmp;
    long mp = ident_compare_main_pair(c);
    if (mp < 0)
        return SHIMMY_OK;
    const ident_compare_pair *pr = &c->pairs[mp];
    const ident_char_params *cp = &in->measured->params;
    double av = cp->tyre.a;
    const ident_char_event *ev[2] = {&in->measured->result.events[pr->measured],
                                     &in->simulated->result.events[pr->simulated]};
    const ident_char_result *r[2] = {&in->measured->result, &in->simulated->result};
    model_tyre tyre;
    TRY(model_tyre_bind(&tyre, cp->reference, &cp->tyre, err, errlen));
    report_circle *circ = ra_alloc(a, 2 * sizeof *circ);
    report_polar *pl = ra_alloc(a, sizeof *pl);
    if (!circ || !pl)
        return NOMEM(err, errlen);
    size_t nc = 0;
    static const char *const who[2] = {"measured", "simulated"};
    for (int s = 0; s < 2; s++) {
        double lam = ev[s]->lambda_m.median;
        if (!isfinite(lam) || !(lam > 0.0))
            continue;
        model_tyre_circle tc;
        model_tyre_circle_at(&tyre, lam, &tc);
        if (tc.kind != MODEL_TYRE_CIRCLE || !(tc.r > 0.0) || !isfinite(tc.r))
            continue;
        circ[nc].xc = tc.xc / av;
        circ[nc].yc = tc.yc / av;
        circ[nc].r = tc.r / av;
        circ[nc].unstable_inside = tc.inside_is_unstable;
        circ[nc].style = 2 + s;
        circ[nc++].label = ra_printf(a, "W = 0, λ = %.1fa (%s)", lam / av, who[s]);
    }
    double *eta[2], *xi[2], *tm = NULL;
    size_t np[2] = {0, 0};
    for (int s = 0; s < 2; s++) {
        size_t cap = ev[s]->last - ev[s]->first + 1;
        eta[s] = ra_doubles(a, cap);
        xi[s] = ra_doubles(a, cap);
        if (s == 0)
            tm = ra_doubles(a, cap);
        if (!eta[s] || !xi[s] || !tm)
            return NOMEM(err, errlen);
        for (size_t i = ev[s]->first; i <= ev[s]->last && i < r[s]->n_windows; i++) {
            const ident_char_window *w = &r[s]->windows[i];
            if (!window_shown(w) || !isfinite(w->eta_m) || !isfinite(w->xi_deg))
                continue;
            eta[s][np[s]] = w->eta_m / av;
            xi[s][np[s]] = w->xi_deg;
            if (s == 0)
                tm[np[s]] = w->t_mid_s;
            np[s]++;
        }
    }
    if (nc + np[0] + np[1] == 0)
        return SHIMMY_OK;
    memset(pl, 0, sizeof *pl);
    pl->title = ra_printf(a, "Event pair %ld: %s model, σ = %.3ga, t_p = %.3ga", mp + 1,
                          model_tyre_model_name(cp->reference), tyre.sigma / av, tyre.t_p / av);
    pl->circles = circ;
    pl->ncircles = nc;
    pl->eta_over_a = eta[0];
    pl->xi_deg = xi[0];
    pl->t = np[0] > 1 ? tm : NULL;
    pl->npoints = np[0];
    pl->points_label = "measured windows";
    pl->eta2_over_a = eta[1];
    pl->xi2_deg = xi[1];
    pl->npoints2 = np[1];
    pl->points2_label = "simulated windows";
    pl->text = ra_printf(a,
                         "measured: η = %.2fa, ξ = %.0f°, %s\nsimulated: η = %.2fa, ξ = %.0f°, "
                         "%s\nΔη = %+.1f %%, Δξ = %+.1f°",
                         ev[0]->eta_over_a.median, ev[0]->xi_deg.median,
                         ident_verdict_name(ev[0]->verdict), ev[1]->eta_m.median / av,
                         ev[1]->xi_deg.median, ident_verdict_name(ev[1]->verdict),
                         pr->d.eta_pct.value, pr->d.xi_deg.value);
    report_figure f = report_figure_polar(pl);
    const char *cap = ra_printf(
        a,
        "Stability-circle plot (thesis figure 2.15) with the windows of measured event %zu "
        "(filled circles, coloured by time) and of simulated event %zu (open triangles): "
        "distance η/a, angle ξ; the W = 0 circles of the %s tyre model at the median "
        "wavelength of each side, the unstable side (W > 0) shaded; a = %.4g m.",
        pr->measured + 1, pr->simulated + 1, model_tyre_model_name(cp->reference), av);
    if (a->oom || ra_add(fs, "stability", RA_SEC_EVENTS, f, cap))
        return NOMEM(err, errlen);
    return SHIMMY_OK;
}

/* ----------------------------------------------------------- document -- */

#define MAX_KV 24
typedef struct kvs {
    report_kv kv[MAX_KV];
    size_t n;
} kvs;

static void kv(kvs *k, const char *key, const char *value)
{
    if (k->n < MAX_KV && value != NULL)
        k->kv[k->n++] = (report_kv){key, value};
}

static const char *num(ra_arena *a, double v, const char *fmt)
{
    return isfinite(v) ? ra_printf(a, fmt, v) : "-";
}

static const char *pm(ra_arena *a, ident_diff d, const char *fmt)
{
    return isfinite(d.value) ? ra_printf(a, fmt, d.value) : "-";
}

static shimmy_status pair_table(report_doc *doc, ra_arena *a, const report_comparison *in,
                                size_t k, char *err, size_t errlen)
{
    const ident_comparison *c = in->cmp;
    const ident_compare_pair *pr = &c->pairs[k];
    const ident_char_event *m = &in->measured->result.events[pr->measured];
    const ident_char_event *s = &in->simulated->result.events[pr->simulated];
    const ident_compare_diff *d = &pr->d;
    enum { NC = 5, NR = 9 };
    static const char *const head[NC] = {"quantity", "measured", "simulated",
                                         "simulated − measured", "std. error"};
    const char **cells = ra_alloc(a, NC * NR * sizeof *cells);
    if (cells == NULL)
        return NOMEM(err, errlen);
    const char *row[NR][NC] = {
        {"f (Hz)", num(a, m->f_hz.median, "%.3f"), num(a, s->f_hz.median, "%.3f"),
         pm(a, d->f_hz, "%+.3f Hz"), num(a, d->f_hz.se, "%.3f Hz")},
        {"f (%)", "", "", pm(a, d->f_pct, "%+.2f %%"), num(a, d->f_pct.se, "%.2f points")},
        {"λ (m)", num(a, m->lambda_m.median, "%.3f"), num(a, s->lambda_m.median, "%.3f"),
         pm(a, d->lambda_pct, "%+.2f %%"), num(a, d->lambda_pct.se, "%.2f points")},
        {"η (m)", num(a, m->eta_m.median, "%.4f"), num(a, s->eta_m.median, "%.4f"),
         pm(a, d->eta_pct, "%+.2f %%"), num(a, d->eta_pct.se, "%.2f points")},
        {"ξ (deg)", num(a, m->xi_deg.median, "%.1f"), num(a, s->xi_deg.median, "%.1f"),
         pm(a, d->xi_deg, "%+.2f deg"), num(a, d->xi_deg.se, "%.2f deg")},
        {"growth rate (1/s)", num(a, m->growth_per_s, "%+.3f"), num(a, s->growth_per_s, "%+.3f"),
         pm(a, d->growth_per_s, "%+.3f 1/s"), num(a, d->growth_per_s.se, "%.3f 1/s")},
        {"damping ratio", num(a, m->damping_ratio, "%+.4f"), num(a, s->damping_ratio, "%+.4f"),
         pm(a, d->damping_ratio, "%+.4f"), num(a, d->damping_ratio.se, "%.4f")},
        {"span (s, measured clock)", ra_printf(a, "%.2f-%.2f", m->t_start_s, m->t_end_s),
         ra_printf(a, "%.2f-%.2f", s->t_start_s + c->shift_s, s->t_end_s + c->shift_s),
         ra_printf(a, "overlap %.2f-%.2f", pr->t0_s, pr->t1_s), ""},
        {"verdict", ident_verdict_name(m->verdict), ident_verdict_name(s->verdict), "", ""},
    };
    for (int i = 0; i < NR; i++)
        for (int j = 0; j < NC; j++)
            cells[i * NC + j] = row[i][j];
    report_table t = {
        .caption = ra_printf(a,
                             "Event pair %zu: measured event %zu against simulated event %zu "
                             "(medians over each event; differences simulated minus measured, "
                             "relative ones in %% of the measured value)",
                             k + 1, pr->measured + 1, pr->simulated + 1),
        .ncols = NC,
        .nrows = NR,
        .header = head,
        .cells = cells,
    };
    if (a->oom)
        return NOMEM(err, errlen);
    return report_doc_table(doc, &t, err, errlen);
}

static shimmy_status metrics_table(report_doc *doc, ra_arena *a, const report_comparison *in,
                                   char *err, size_t errlen)
{
    const ident_comparison *c = in->cmp;
    enum { NC = 8 };
    static const char *const head[NC] = {"pair",         "signal",     "span (s)",
                                         "magnitude M", "phase P",    "combined C",
                                         "correlation r", "samples"};
    size_t nr = 2 * c->n_pairs;
    const char **cells = ra_alloc(a, (nr ? nr : 1) * NC * sizeof *cells);
    if (cells == NULL)
        return NOMEM(err, errlen);
    for (size_t k = 0; k < c->n_pairs; k++) {
        const ident_compare_pair *pr = &c->pairs[k];
        const ident_sg_metrics *m[2] = {&pr->y_c, &pr->psi};
        static const char *const sig[2] = {"y_c", "ψ"};
        for (int s = 0; s < 2; s++) {
            const char **r = cells + (2 * k + (size_t)s) * NC;
            r[0] = ra_printf(a, "%zu", k + 1);
            r[1] = sig[s];
            r[2] = ra_printf(a, "%.2f-%.2f", pr->t0_s, pr->t1_s);
            r[3] = num(a, m[s]->magnitude, "%+.4f");
            r[4] = num(a, m[s]->phase, "%.4f");
            r[5] = num(a, m[s]->combined, "%.4f");
            r[6] = num(a, m[s]->correlation, "%.4f");
            r[7] = ra_printf(a, "%zu", m[s]->n);
        }
    }
    report_table t = {
        .caption = "Time-history agreement per event pair (Sprague & Geers, measured as "
                   "reference; Pearson correlation)",
        .ncols = NC,
        .nrows = nr,
        .header = head,
        .cells = cells,
    };
    if (a->oom)
        return NOMEM(err, errlen);
    return report_doc_table(doc, &t, err, errlen);
}

typedef struct doc_job {
    const report_comparison *in;
    const ra_figs *fs;
    const size_t *order;
    size_t nfig;
} doc_job;

static shimmy_status add_figures(report_doc *doc, const doc_job *j, int section, char *err,
                                 size_t errlen)
{
    for (size_t q = 0; q < j->nfig; q++) {
        const ra_fig *f = &j->fs->f[j->order[q]];
        if (f->section != section)
            continue;
        shimmy_status st = report_doc_figure(doc, &f->fig, f->caption, err, errlen);
        if (st != SHIMMY_OK) {
            shimmy_err_prefix(err, errlen, "figure %s", f->stem);
            return st;
        }
    }
    return SHIMMY_OK;
}

static shimmy_status build(report_doc *doc, ra_arena *a, const doc_job *j, char *err,
                           size_t errlen)
{
    const report_comparison *in = j->in;
    const ident_comparison *c = in->cmp;
    const ident_motion *mm = &in->measured->motion, *ms = &in->simulated->motion;
    kvs k = {.n = 0};
    kv(&k, "Measured recording", in->measured_path);
    kv(&k, "Measured gear file", in->measured_gear);
    kv(&k, "Simulated recording", in->simulated_path);
    kv(&k, "Simulated gear file", in->simulated_gear);
    kv(&k, "Comparison date", in->date);
    kv(&k, "Software", "shimmy " SHIMMY_VERSION);
    kv(&k, "Measured span", ra_printf(a, "%.3f-%.3f s, %zu samples at %.6g Hz", mm->t_s[0],
                                      mm->t_s[mm->n - 1], mm->n, mm->rate_hz));
    kv(&k, "Simulated span",
       ra_printf(a, "%.3f-%.3f s on its clock, %zu samples at %.6g Hz", ms->t_s[0],
                 ms->t_s[ms->n - 1], ms->n, ms->rate_hz));
    kv(&k, "Shift", ra_printf(a, "%+.4f s added to the simulation's clock (%s)", c->shift_s,
                              c->align.automatic ? "automatic" : "given"));
    if (a->oom)
        return NOMEM(err, errlen);
    TRY(report_doc_title(doc,
                         ra_printf(a, "Measured against simulated: %s and %s",
                                   basename_of(in->measured_path),
                                   basename_of(in->simulated_path)),
                         k.kv, k.n, err, errlen));
    TRY(report_doc_heading(doc, 1, "Summary", err, errlen));
    char *sum = ra_alloc(a, 4096);
    if (sum == NULL)
        return NOMEM(err, errlen);
    ident_compare_summary(c, in->measured, in->simulated, sum, 4096);
    TRY(report_doc_paragraph(doc, sum, err, errlen));
    TRY(add_figures(doc, j, RA_SEC_EVENTS, err, errlen));

    TRY(report_doc_heading(doc, 1, "Differences", err, errlen));
    for (size_t p = 0; p < c->n_pairs; p++)
        TRY(pair_table(doc, a, in, p, err, errlen));
    TRY(report_doc_paragraph(
        doc,
        "Standard errors of the differences: sqrt(se_m² + se_s²) from the two events' "
        "standard errors; of a relative difference 100/|m| sqrt(se_s² + (s/m)² se_m²) "
        "percentage points (first order). ξ differences are wrapped into (−180, 180] deg.",
        err, errlen));
    TRY(metrics_table(doc, a, in, err, errlen));
    TRY(report_doc_paragraph(
        doc,
        "Sprague & Geers metrics over the overlap of each event pair (the intersection of the "
        "measured event and the shifted simulated event, on the measured clock), measured m "
        "as reference and simulated c, sums over the common samples where both are finite: "
        "magnitude M = sqrt(Σc² / Σm²) − 1, phase P = arccos(Σmc / sqrt(Σm² Σc²)) / π, "
        "combined C = sqrt(M² + P²); correlation r = Σ(m − m̄)(c − c̄) / sqrt(Σ(m − m̄)² "
        "Σ(c − c̄)²). M = 0.2 means 20 % more amplitude than measured, P = 1/6 a phase lag of "
        "30 deg; a frequency difference shows up in P.",
        err, errlen));
    TRY(report_doc_heading(doc, 1, "Time histories and characteristics", err, errlen));
    TRY(add_figures(doc, j, RA_SEC_MEASURED, err, errlen));

    TRY(report_doc_heading(doc, 1, "Method and settings", err, errlen));
    const ident_compare_params *p = &c->params;
    const ident_compare_alignment *al = &c->align;
    TRY(report_doc_paragraph(
        doc,
        ra_printf(
            a,
            "Both sides went through the same motion and characteristics stages, each with its "
            "own gear file. Common time base: the simulated y_c and ψ are resampled to the "
            "measured rate by polyphase resampling (up/down = %zu/%zu, relative rate error "
            "%.2g; Kaiser(5) FIR as scipy.signal.resample_poly; missing samples kept out by a "
            "resampled validity indicator), the remaining fraction of a sample of the shift by "
            "cubic interpolation. Alignment%s: the yaw angle of each side is band-passed "
            "around its main event's frequency ([f/%.3g, %.3g f], Butterworth order 2, zero "
            "phase), its envelope is the modulus of the analytic signal, smoothed at %.3g Hz; "
            "the onset is where the envelope last rises through %.0f %% of its maximum over "
            "the main event; the onsets give a first estimate (%s s), refined by the "
            "cross-correlation of the envelopes gated to each main event ± %.3g s over lags "
            "within ± %.3g s (envelopes, not oscillations, so a frequency difference does not "
            "bias it); peak correlation %s%s. Events are paired by their overlap after the "
            "shift; windows by the nearest centre time.",
            c->up, c->down, c->rate_rel_err, al->automatic ? "" : " (not used: the shift was given)",
            p->band_factor, p->band_factor, p->envelope_lp_hz, 100.0 * p->onset_fraction,
            num(a, al->first_estimate_s, "%+.4f"), p->gate_margin_s, p->search_s,
            num(a, al->correlation, "%.4f"),
            al->at_search_edge ? " (at the edge of the search range: widen it or give --shift)"
                               : ""),
        err, errlen));
    kvs f = {.n = 0};
    kv(&f, "report.pdf, report.html", "this report (A4 PDF; one self-contained HTML file)");
    kv(&f, "figures/", ra_printf(a, "the %zu figures as PNG (150 dpi) and SVG, numbered as "
                                    "here",
                                 j->nfig));
    for (size_t i = 0; i < in->nfiles; i++) {
        const char *name = in->files[i], *what = "";
        if (strcmp(name, "comparison.json") == 0)
            what = "shift, pairs with differences and metrics, summary (README, shimmy compare)";
        else if (strcmp(name, "differences.csv") == 0)
            what = "one row per window pair: both sides' characteristics and the differences";
        kv(&f, name, what);
    }
    TRY(report_doc_heading(doc, 1, "Files", err, errlen));
    TRY(report_doc_kvlist(doc, f.kv, f.n, err, errlen));
    return a->oom ? NOMEM(err, errlen) : SHIMMY_OK;
}

static shimmy_status write_doc(const char *path, const doc_job *j, ra_arena *a, char *err,
                               size_t errlen)
{
    report_doc *doc = NULL;
    shimmy_status st = report_doc_open(path, &doc, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    st = build(doc, a, j, err, errlen);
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

shimmy_status report_comparison_write(const report_comparison *in, const char *dir, char *err,
                                      size_t errlen)
{
    if (in == NULL || in->measured == NULL || in->simulated == NULL || in->cmp == NULL ||
        in->measured_path == NULL || in->simulated_path == NULL ||
        in->measured->motion.n < 2 || in->simulated->motion.n < 2)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "comparison report: the analyses, the comparison and the paths are "
                           "required");
    ra_figs *fs = calloc(1, sizeof *fs);
    if (fs == NULL)
        return NOMEM(err, errlen);
    size_t *order = NULL;
    size_t plen = strlen(dir) + 128;
    char *path = malloc(plen);
    shimmy_status st = path ? SHIMMY_OK : NOMEM(err, errlen);
    if (st == SHIMMY_OK)
        st = fig_stability(in, fs, err, errlen);
    if (st == SHIMMY_OK)
        st = fig_axle(in, fs, err, errlen);
    if (st == SHIMMY_OK)
        st = fig_characteristics(in, fs, err, errlen);
    if (st == SHIMMY_OK)
        st = fig_differences(in, fs, err, errlen);
    if (st == SHIMMY_OK && (order = malloc((fs->n + 1) * sizeof *order)) == NULL)
        st = NOMEM(err, errlen);
    size_t no = 0;
    if (st == SHIMMY_OK) {
        /* document order: the stability plot with the summary, then the rest */
        for (int sec = RA_SEC_EVENTS; sec <= RA_SEC_MEASURED; sec++)
            for (size_t i = 0; i < fs->n; i++)
                if (fs->f[i].section == sec)
                    order[no++] = i;
        snprintf(path, plen, "%s/figures", dir);
        if (mkdir(path, 0777) != 0 && errno != EEXIST)
            st = shimmy_errf(err, errlen, SHIMMY_ERR_IO, "%s: cannot create: %s", path,
                             strerror(errno));
    }
    size_t steps = 0, total = 2 * no + 2;
    for (size_t q = 0; q < no && st == SHIMMY_OK; q++) {
        const ra_fig *f = &fs->f[order[q]];
        static const char *const ext[2] = {"png", "svg"};
        for (int x = 0; x < 2 && st == SHIMMY_OK; x++) {
            snprintf(path, plen, "%s/figures/%02zu_%s.%s", dir, q + 1, f->stem, ext[x]);
            st = report_figure_render(&f->fig, path, err, errlen);
            if (st != SHIMMY_OK)
                shimmy_err_prefix(err, errlen, "%s", path);
            if (in->progress)
                in->progress("report", (double)++steps / (double)total);
        }
    }
    doc_job j = {in, fs, order, no};
    static const char *const docs[2] = {"report.pdf", "report.html"};
    for (int d = 0; d < 2 && st == SHIMMY_OK; d++) {
        snprintf(path, plen, "%s/%s", dir, docs[d]);
        st = write_doc(path, &j, &fs->mem, err, errlen);
        if (in->progress)
            in->progress("report", (double)++steps / (double)total);
    }
    ra_free(&fs->mem);
    free(fs);
    free(order);
    free(path);
    return st;
}
