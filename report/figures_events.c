/* figures_events.c - the investigation report's figures of the analysis:
 * axle motion during the event (thesis figure 6.10), characteristics per
 * window with standard errors (6.11), amplitudes with the growth fits, the
 * stability-circle plot of each event (2.15 with the measured windows) and
 * the robustness of the verdict per tyre model. */
#include "common/numeric.h"
#include "report/analysis_internal.h"

#include <math.h>
#include <string.h>

#define NOMEM(err, errlen) shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "report: out of memory")

/* The events as grey shades; labelled (in the legend) or not. */
static report_shade *event_shades(ra_arena *a, const ident_char_result *r, size_t extra,
                                  int labelled)
{
    report_shade *sh = ra_alloc(a, (r->n_events + extra + 1) * sizeof *sh);
    if (sh != NULL)
        for (size_t e = 0; e < r->n_events; e++)
            sh[e] = (report_shade){r->events[e].t_start_s, r->events[e].t_end_s, 0,
                                   labelled ? "event" : NULL};
    return sh;
}

static report_vmarker *event_markers(ra_arena *a, const ident_char_result *r)
{
    report_vmarker *mk = ra_alloc(a, (r->n_events + 1) * sizeof *mk);
    if (mk != NULL)
        for (size_t e = 0; e < r->n_events; e++)
            mk[e] = (report_vmarker){
                r->events[e].t_start_s,
                ra_printf(a, "event %zu: %s", e + 1, ident_verdict_name(r->events[e].verdict))};
    return mk;
}

#define MAX_UNUSABLE 60

shimmy_status ra_fig_axle(const report_analysis *in, const report_analysis_params *p,
                          ra_figs *fs, char *err, size_t errlen)
{
    ra_arena *a = &fs->mem;
    const ident_motion *m = &in->an->motion;
    const ident_char_result *r = &in->an->result;
    double x0, x1;
    ra_event_range(in, p, &x0, &x1);
    double *yc = ra_doubles(a, m->n), *psi = ra_doubles(a, m->n);
    report_curve *c = ra_alloc(a, 2 * sizeof *c);
    report_panel *pn = ra_alloc(a, 2 * sizeof *pn);
    report_timeseries *ts = ra_alloc(a, sizeof *ts);
    report_shade *sh = event_shades(a, r, MAX_UNUSABLE, 1);
    report_shade *sh2 = event_shades(a, r, MAX_UNUSABLE, 0);
    report_vmarker *mk = event_markers(a, r);
    if (!yc || !psi || !c || !pn || !ts || !sh || !sh2 || !mk)
        return NOMEM(err, errlen);
    for (size_t i = 0; i < m->n; i++) {
        yc[i] = 1e3 * m->y_c_m[i];
        psi[i] = SHIMMY_DEG_PER_RAD * m->psi_rad[i];
    }
    ra_series s1, s2;
    if (ra_reduce(a, m->t_s, yc, m->n, x0, x1, p->plot_columns, &s1) ||
        ra_reduce(a, m->t_s, psi, m->n, x0, x1, p->plot_columns, &s2))
        return NOMEM(err, errlen);
    /* the stretches the characteristics may not use */
    size_t ns = r->n_events, nu = 0;
    double merge = (x1 - x0) / (double)p->plot_columns, half = 0.5 / m->rate_hz;
    for (size_t i = 0; i < m->n;) {
        if ((m->valid[i] & IDENT_MOTION_RELIABLE) || m->t_s[i] < x0 || m->t_s[i] > x1) {
            i++;
            continue;
        }
        size_t j = i;
        while (j < m->n && !(m->valid[j] & IDENT_MOTION_RELIABLE) && m->t_s[j] <= x1)
            j++;
        double ta = m->t_s[i] - half, tb = m->t_s[j - 1] + half;
        if (nu > 0 && ta - sh[ns + nu - 1].x1 < merge)
            sh[ns + nu - 1].x1 = tb;
        else if (nu < MAX_UNUSABLE)
            sh[ns + nu++] = (report_shade){ta, tb, 1, "not usable"};
        else
            sh[ns + nu - 1].x1 = tb;
        i = j;
    }
    for (size_t i = ns; i < ns + nu; i++) {
        sh2[i] = sh[i];
        sh2[i].label = NULL;
    }
    int roll = m->settings.roll_observable;
    size_t k = 0;
    if (s1.n > 0 && s2.n > 0) {
        c[0] = ra_curve(roll ? "y_c" : "y_c = y_axle", s1.x, s1.y, s1.n, REPORT_DRAW_LINE, 0);
        c[1] = ra_curve("ψ", s2.x, s2.y, s2.n, REPORT_DRAW_LINE, 0); /* own panel: solid */
        pn[k] = ra_panel("y_c (mm)", &c[0], 1);
        pn[k].shades = sh;
        pn[k++].nshades = ns + nu;
        pn[k] = ra_panel("ψ (deg)", &c[1], 1);
        pn[k].shades = sh2;
        pn[k++].nshades = ns + nu;
    }
    int fin1 = 0, fin2 = 0;
    for (size_t i = 0; i < s1.n && !fin1; i++)
        fin1 = isfinite(s1.y[i]);
    for (size_t i = 0; i < s2.n && !fin2; i++)
        fin2 = isfinite(s2.y[i]);
    if (k < 2 || !fin1 || !fin2)
        return SHIMMY_OK;
    *ts = ra_series_fig("Axle motion", pn, 2);
    ts->xmin = x0;
    ts->xmax = x1;
    ts->markers = mk;
    ts->nmarkers = r->n_events;
    report_figure f = report_figure_timeseries(ts);
    f.height_mm = 95.0;
    const char *cap = ra_printf(
        a,
        "Axle motion (thesis figure 6.10): lateral displacement of the tyre contact centre "
        "y_c and yaw angle ψ%s. Grey: the events; hatched: samples the characteristics do "
        "not use (a component invalid, or within %.2g s of the end of an integrated "
        "segment).%s",
        r->n_events ? " around the events" : "", m->settings.unreliable_s,
        roll ? "" : " Roll is not observable with this sensor layout: y_c = y_axle.");
    if (ra_add(fs, "axle_motion", RA_SEC_MEASURED, f, cap))
        return NOMEM(err, errlen);
    return SHIMMY_OK;
}

/* Window classes of the characteristics figures. */
enum { WC_EVENT = 0, WC_OTHER = 1, WC_UNUSABLE = 2, WC_N = 3 };

static int window_class(const ident_char_window *w)
{
    if (!w->present || !w->fit_ok)
        return -1;
    if (!w->usable)
        return WC_UNUSABLE;
    return w->event >= 0 ? WC_EVENT : WC_OTHER;
}

static const char *const class_label[WC_N] = {"event windows ± 1 stderr",
                                              "other windows with oscillation",
                                              "unusable windows (not used)"};

/* xi on the branch nearest ref (deg). */
static double xi_near(double xi, double ref)
{
    while (xi - ref > 180.0)
        xi -= 360.0;
    while (ref - xi > 180.0)
        xi += 360.0;
    return xi;
}

shimmy_status ra_fig_characteristics(const report_analysis *in,
                                     const report_analysis_params *p, ra_figs *fs,
                                     char *err, size_t errlen)
{
    ra_arena *a = &fs->mem;
    const ident_char_result *r = &in->an->result;
    double av = in->an->params.tyre.a;
    size_t nw = r->n_windows, count[WC_N] = {0, 0, 0};
    double tmin = INFINITY, tmax = -INFINITY;
    for (size_t i = 0; i < nw; i++) {
        int k = window_class(&r->windows[i]);
        if (k < 0)
            continue;
        count[k]++;
        tmin = fmin(tmin, r->windows[i].t_start_s);
        tmax = fmax(tmax, r->windows[i].t_end_s);
    }
    if (count[0] + count[1] + count[2] == 0)
        return SHIMMY_OK;
    long me = report_analysis_main_event(r);
    double xi_ref = me >= 0 ? r->events[me].xi_deg.median : 180.0;
    if (!isfinite(xi_ref))
        xi_ref = 180.0;
    double x0, x1;
    ra_event_range(in, p, &x0, &x1);
    if (r->n_events == 0) {
        x0 = fmax(fs->t0, tmin - p->event_margin_s);
        x1 = fmin(fs->t1, tmax + p->event_margin_s);
    }

    /* quantities: f, lambda/a, xi, eta/a (figure 6.11); amplitudes */
    enum { Q_F, Q_L, Q_XI, Q_ETA, Q_APSI, Q_AY, NQ };
    static const char *const ylab[NQ] = {"f (Hz)", "λ / a", "ξ (deg)", "η / a",
                                         "yaw amplitude (deg)", "y_c amplitude (mm)"};
    double *t = ra_doubles(a, nw + 1);
    double *v[NQ][WC_N], *lo[NQ][WC_N], *hi[NQ][WC_N];
    if (t == NULL)
        return NOMEM(err, errlen);
    for (int q = 0; q < NQ; q++)
        for (int k = 0; k < WC_N; k++) {
            v[q][k] = ra_doubles(a, nw + 1);
            lo[q][k] = ra_doubles(a, nw + 1);
            hi[q][k] = ra_doubles(a, nw + 1);
            if (!v[q][k] || !lo[q][k] || !hi[q][k])
                return NOMEM(err, errlen);
        }
    for (size_t i = 0; i < nw; i++) {
        const ident_char_window *w = &r->windows[i];
        t[i] = w->t_mid_s;
        int k = window_class(w);
        if (k < 0)
            continue;
        double xi = xi_near(w->xi_deg, xi_ref);
        double val[NQ] = {w->f_hz, w->lambda_over_a, xi, w->eta_over_a,
                          SHIMMY_DEG_PER_RAD * w->amp_psi_rad, 1e3 * w->amp_y_m};
        double se[NQ] = {w->f_se_hz, w->lambda_over_a * w->f_se_hz / w->f_hz, w->xi_se_deg,
                         w->eta_se_m / av, SHIMMY_DEG_PER_RAD * w->amp_psi_se_rad, NAN};
        for (int q = 0; q < NQ; q++) {
            v[q][k][i] = val[q];
            if (isfinite(se[q])) {
                lo[q][k][i] = val[q] - se[q];
                hi[q][k][i] = val[q] + se[q];
            }
        }
    }
    report_shade *sh = event_shades(a, r, 0, 1), *sh0 = event_shades(a, r, 0, 0);
    report_panel *pn = ra_alloc(a, NQ * sizeof *pn);
    report_curve *cv = ra_alloc(a, NQ * (WC_N + IDENT_CHAR_MAX_REASONS + 4) * sizeof *cv);
    report_timeseries *ts = ra_alloc(a, 2 * sizeof *ts);
    if (!sh || !sh0 || !pn || !cv || !ts)
        return NOMEM(err, errlen);
    size_t ncv = 0;
    for (int q = 0; q < NQ; q++) {
        size_t first = ncv;
        for (int k = 0; k < WC_N; k++) {
            /* yaw-only windows (lateral invalid) have f and the yaw
             * amplitude but no xi, eta, y_c amplitude: a class may have no
             * number of a quantity */
            int any = 0;
            for (size_t i = 0; i < nw && !any; i++)
                any = isfinite(v[q][k][i]);
            if (count[k] == 0 || !any)
                continue;
            int label = q == Q_F || q == Q_APSI;
            cv[ncv] = ra_curve(label ? class_label[k] : NULL, t, v[q][k], nw,
                               REPORT_DRAW_POINTS, k);
            cv[ncv].y_lo = lo[q][k];
            cv[ncv].y_hi = hi[q][k];
            ncv++;
        }
        if (q == Q_APSI) {
            /* growth fits: A = A0 exp(g t) over the span the event's fit used.
             * Up to GROWTH_CURVES events get a curve (and legend entry) each;
             * with more, all fits share one curve, separated by NaN (a break
             * in the line), so a panel never exceeds its curve limit. */
            enum { NG = 60, GROWTH_CURVES = 3 };
            size_t nfit = 0;
            for (size_t e = 0; e < r->n_events; e++)
                nfit += isfinite(r->events[e].growth_per_s) &&
                        r->events[e].growth_t1_s > r->events[e].growth_t0_s;
            int shared = nfit > GROWTH_CURVES;
            double *sx = NULL, *sy = NULL;
            size_t sn = 0;
            if (shared) {
                sx = ra_doubles(a, nfit * (NG + 1));
                sy = ra_doubles(a, nfit * (NG + 1));
                if (!sx || !sy)
                    return NOMEM(err, errlen);
            }
            for (size_t e = 0; e < r->n_events; e++) {
                const ident_char_event *ev = &r->events[e];
                if (!isfinite(ev->growth_per_s) || !(ev->growth_t1_s > ev->growth_t0_s))
                    continue;
                double sum = 0.0;
                size_t cnt = 0;
                for (size_t i = ev->first; i <= ev->last && i < nw; i++) {
                    const ident_char_window *w = &r->windows[i];
                    if (w->usable && w->present && w->amp_psi_rad > 0.0 &&
                        w->t_mid_s >= ev->growth_t0_s - 1e-9 &&
                        w->t_mid_s <= ev->growth_t1_s + 1e-9) {
                        sum += log(SHIMMY_DEG_PER_RAD * w->amp_psi_rad) - ev->growth_per_s * w->t_mid_s;
                        cnt++;
                    }
                }
                if (cnt == 0)
                    continue;
                double *gx = shared ? sx + sn : ra_doubles(a, NG);
                double *gy = shared ? sy + sn : ra_doubles(a, NG);
                if (!gx || !gy)
                    return NOMEM(err, errlen);
                for (int i = 0; i < NG; i++) {
                    gx[i] = ev->growth_t0_s +
                            (ev->growth_t1_s - ev->growth_t0_s) * (double)i / (NG - 1);
                    gy[i] = exp(sum / (double)cnt + ev->growth_per_s * gx[i]);
                }
                if (shared) {
                    sn += NG;
                    sx[sn] = NAN; /* break the line between events */
                    sy[sn] = NAN;
                    sn++;
                    continue;
                }
                cv[ncv++] = ra_curve(ra_printf(a, "event %zu growth fit: %+.2f 1/s", e + 1,
                                               ev->growth_per_s),
                                     gx, gy, NG, REPORT_DRAW_LINE, 3 + (int)(e % 3));
            }
            if (shared && sn > 1)
                cv[ncv++] = ra_curve(ra_printf(a, "growth fits of %zu events (rates in the "
                                               "events table)", nfit),
                                     sx, sy, sn - 1, REPORT_DRAW_LINE, 3);
        }
        pn[q] = ra_panel(ylab[q], cv + first, ncv - first);
        pn[q].shades = q == Q_F || q == Q_APSI ? sh : sh0;
        pn[q].nshades = r->n_events;
    }
    ts[0] = ra_series_fig("Characteristics per window", pn, 4);
    ts[1] = ra_series_fig("Amplitudes and growth", pn + 4, 2);
    for (int k = 0; k < 2; k++) {
        ts[k].xmin = x0;
        ts[k].xmax = x1;
    }
    report_figure f = report_figure_timeseries(&ts[0]);
    f.height_mm = 190.0;
    const ident_char_params *cp = &in->an->params;
    const char *omitted = ra_printf(
        a,
        "Windows without an oscillation (yaw amplitude below %.3g deg or joint R² below "
        "%.2g, or no converged fit in %g-%g Hz) are omitted.",
        SHIMMY_DEG_PER_RAD * cp->min_amp_psi_rad, cp->min_r2, cp->fit.band_lo_hz, cp->fit.band_hi_hz);
    const char *cap = ra_printf(
        a,
        "Characteristics per analysis window (thesis figure 6.11): frequency f, wavelength "
        "λ = V / f and amplitude ratio η in units of a = %.4g m, phase ξ by which y_c leads "
        "ψ. Windows of %.3g s every %.3g s; error bars ± 1 standard error of the fit "
        "(white residuals assumed: optimistic when residuals are correlated). Grey: the "
        "events. Unusable windows contain invalid or unreliable samples or lack speed and "
        "are not used for the events or the verdict. %s",
        av, r->window_s, r->hop_s, omitted);
    if (ra_add(fs, "characteristics", RA_SEC_MEASURED, f, cap))
        return NOMEM(err, errlen);
    f = report_figure_timeseries(&ts[1]);
    f.height_mm = 105.0;
    cap = ra_printf(a,
                    "Amplitudes per window: yaw amplitude (± 1 standard error) with the "
                    "exponential growth fitted to each event's envelope (the verdict's growth "
                    "rate; damped when below %.2g 1/s), and the y_c amplitude. %s",
                    cp->growth_threshold_per_s, omitted);
    if (ra_add(fs, "amplitudes", RA_SEC_MEASURED, f, cap))
        return NOMEM(err, errlen);
    return SHIMMY_OK;
}

/* "straight_tangent" -> "straight tangent" */
static const char *model_words(ra_arena *a, model_tyre_model id)
{
    char *s = ra_printf(a, "%s", model_tyre_model_name(id));
    for (char *q = s; q != NULL && *q; q++)
        if (*q == '_')
            *q = ' ';
    return s;
}

static shimmy_status polar_for_event(const report_analysis *in, size_t e, ra_figs *fs,
                                     char *err, size_t errlen)
{
    ra_arena *a = &fs->mem;
    const ident_char_result *r = &in->an->result;
    const ident_char_params *cp = &in->an->params;
    const ident_char_event *ev = &r->events[e];
    double av = cp->tyre.a;
    model_tyre tyre;
    shimmy_status st = model_tyre_bind(&tyre, cp->reference, &cp->tyre, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    /* circles at the event's shortest and longest wavelength (and the median
     * when they are close) */
    double lam[3];
    const char *tag[3];
    size_t nl = 0;
    if (isfinite(ev->lambda_m.min) && isfinite(ev->lambda_m.max) &&
        ev->lambda_m.max > 1.01 * ev->lambda_m.min) {
        lam[nl] = ev->lambda_m.min;
        tag[nl++] = "shortest";
        lam[nl] = ev->lambda_m.max;
        tag[nl++] = "longest";
    } else if (isfinite(ev->lambda_m.median)) {
        lam[nl] = ev->lambda_m.median;
        tag[nl++] = "median";
    }
    report_circle *circ = ra_alloc(a, 3 * sizeof *circ);
    double *eta = ra_doubles(a, ev->last - ev->first + 1);
    double *xi = ra_doubles(a, ev->last - ev->first + 1);
    double *tm = ra_doubles(a, ev->last - ev->first + 1);
    report_polar *pl = ra_alloc(a, sizeof *pl);
    if (!circ || !eta || !xi || !tm || !pl)
        return NOMEM(err, errlen);
    size_t nc = 0;
    for (size_t k = 0; k < nl; k++) {
        model_tyre_circle c;
        model_tyre_circle_at(&tyre, lam[k], &c);
        if (c.kind != MODEL_TYRE_CIRCLE || !(c.r > 0.0) || !isfinite(c.r))
            continue;
        circ[nc].xc = c.xc / av;
        circ[nc].yc = c.yc / av;
        circ[nc].r = c.r / av;
        circ[nc].unstable_inside = c.inside_is_unstable;
        circ[nc].style = (int)nc;
        circ[nc++].label = ra_printf(a, "λ = %.1fa (%s)", lam[k] / av, tag[k]);
    }
    size_t np = 0;
    for (size_t i = ev->first; i <= ev->last && i < r->n_windows; i++) {
        const ident_char_window *w = &r->windows[i];
        if (!w->usable || !w->present || !isfinite(w->eta_over_a) || !isfinite(w->xi_deg))
            continue;
        eta[np] = w->eta_over_a;
        xi[np] = w->xi_deg;
        tm[np++] = w->t_mid_s;
    }
    if (nc + np == 0)
        return SHIMMY_OK;
    const model_tyre_assessment *as = &ev->assess[cp->reference];
    memset(pl, 0, sizeof *pl);
    pl->title = ra_printf(a, "Event %zu, %.2f-%.2f s: %s model, σ = %.3ga, t_p = %.3ga", e + 1,
                          ev->t_start_s, ev->t_end_s, model_words(a, cp->reference),
                          tyre.sigma / av, tyre.t_p / av);
    pl->circles = circ;
    pl->ncircles = nc;
    pl->eta_over_a = eta;
    pl->xi_deg = xi;
    pl->t = np > 1 ? tm : NULL;
    pl->npoints = np;
    pl->points_label = "windows of the event";
    const report_prediction *pr = in->prediction;
    if (pr != NULL && pr->n_modes > 0 && (long)e == report_analysis_main_event(r)) {
        /* the model's modes as the second point set, a break between modes
         * (they are not a path) */
        double *me = ra_doubles(a, 2 * pr->n_modes), *mx = ra_doubles(a, 2 * pr->n_modes);
        if (!me || !mx)
            return NOMEM(err, errlen);
        size_t nm = 0;
        for (size_t k = 0; k < pr->n_modes; k++)
            if (pr->modes[k].im > 0 && isfinite(pr->modes[k].eta_m)) {
                if (nm > 0) {
                    me[nm] = mx[nm] = NAN;
                    nm++;
                }
                me[nm] = pr->modes[k].eta_m / av;
                mx[nm++] = pr->modes[k].xi_deg;
            }
        pl->eta2_over_a = me;
        pl->xi2_deg = mx;
        pl->npoints2 = nm;
        pl->points2_label = ra_printf(a, "model modes at %.1f m/s", pr->v_mps);
    }
    pl->text = ra_printf(
        a,
        "Verdict: %s\nmedian: λ = %.1fa\nη = %.2fa, ξ = %.0f°\nW = %+.2fa (%s)\nW > 0 in %.0f %% "
        "of the box",
        ident_verdict_name(ev->verdict), ev->lambda_over_a.median, ev->eta_over_a.median,
        ev->xi_deg.median, as->w_over_a, as->inside ? "unstable" : "stable",
        100.0 * as->robustness);
    report_figure f = report_figure_polar(pl);
    const char *cap = ra_printf(
        a,
        "Stability circles of event %zu (thesis figure 2.15 with the measured windows): the "
        "polar plane of the amplitude ratio η / a (distance from the origin) and the phase ξ "
        "(angle), with the W = 0 circles of the reference tyre model (%s, a = %.4g m, σ = "
        "%.3ga, t_p = %.3ga) at the event's wavelengths; the shaded side has W > 0, where the "
        "tyre feeds energy into the gear motion. Points: the event's usable windows coloured "
        "by time. The judgement uses the event's median point.",
        e + 1, model_tyre_model_title(cp->reference), av, tyre.sigma / av, tyre.t_p / av);
    char stem[32];
    snprintf(stem, sizeof stem, "stability_event%zu", e + 1);
    if (ra_add_event(fs, stem, (long)e, f, cap))
        return NOMEM(err, errlen);
    return SHIMMY_OK;
}

shimmy_status ra_fig_stability(const report_analysis *in, const report_analysis_params *p,
                               ra_figs *fs, char *err, size_t errlen)
{
    ra_arena *a = &fs->mem;
    const ident_char_result *r = &in->an->result;
    const ident_char_params *cp = &in->an->params;
    long me = report_analysis_main_event(r);
    size_t done = 0;
    if (me >= 0) {
        shimmy_status st = polar_for_event(in, (size_t)me, fs, err, errlen);
        if (st != SHIMMY_OK)
            return st;
        done++;
    }
    for (size_t e = 0; e < r->n_events && done < p->max_event_figures; e++) {
        if ((long)e == me)
            continue;
        shimmy_status st = polar_for_event(in, e, fs, err, errlen);
        if (st != SHIMMY_OK)
            return st;
        done++;
    }
    if (me < 0)
        return SHIMMY_OK;
    const ident_char_event *ev = &r->events[me];
    const char **labels = ra_alloc(a, MODEL_TYRE_N_MODELS * sizeof *labels);
    double *val = ra_doubles(a, MODEL_TYRE_N_MODELS);
    report_bars *b = ra_alloc(a, sizeof *b);
    if (!labels || !val || !b)
        return NOMEM(err, errlen);
    for (int k = 0; k < MODEL_TYRE_N_MODELS; k++) {
        labels[k] = k == (int)cp->reference
                        ? ra_printf(a, "%s (reference)", model_tyre_model_name(k))
                        : model_tyre_model_name(k);
        val[k] = ev->assess[k].robustness;
    }
    memset(b, 0, sizeof *b);
    b->title = ra_printf(a, "Robustness of the energy judgement, event %ld", me + 1);
    b->xlabel = "fraction of the tyre-parameter box with W > 0";
    b->labels = labels;
    b->values = val;
    b->n = MODEL_TYRE_N_MODELS;
    b->vmin = b->vmax = NAN;
    b->decimals = 2;
    report_figure f = report_figure_bars(b);
    f.height_mm = 85.0;
    const char *cap = ra_printf(
        a,
        "Robustness of the energy judgement of event %ld: per tyre model, the fraction of the "
        "plausible tyre-parameter box (σ = %.3g-%.3ga in %zu steps, t_p = %.3g-%.3ga in %zu "
        "steps, thesis section 4.6) in which W > 0 at the event's median point (λ = %.1fa, "
        "η = %.2fa, ξ = %.0f°). 1: the tyres feed energy for every plausible tyre; 0: for "
        "none.",
        me + 1, cp->box.sigma_min, cp->box.sigma_max, cp->box.n_sigma, cp->box.tp_min,
        cp->box.tp_max, cp->box.n_tp, ev->lambda_over_a.median, ev->eta_over_a.median,
        ev->xi_deg.median);
    if (ra_add_event(fs, "robustness", me, f, cap))
        return NOMEM(err, errlen);
    return SHIMMY_OK;
}
