/*
 * char_events.c - events from the characteristics table (identify/characteristics.h,
 * step 4): runs of usable windows with the
 * oscillation present, their medians, ranges and standard errors, and the
 * growth rate of the envelope.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "identify/char_internal.h"

static int qualifies(const ident_char_window *w)
{
    return (w->usable || w->yaw_only) && w->present;
}

/*
 * Median, range and the standard error of the median of one quantity over
 * the event: sqrt(pi/2) median(se_i) / sqrt(n_eff), with n_eff the number of
 * non-overlapping windows the event spans (overlapping windows share data, so
 * they are not independent). value(w) and se(w) pick the quantity.
 */
typedef double (*pick_fn)(const ident_char_window *w);

static ident_char_stat stat_of(const ident_char_result *r, const ident_char_event *e,
                               pick_fn value, pick_fn se, double *buf)
{
    ident_char_stat s = {NAN, NAN, NAN, NAN};
    size_t n = 0, ns = 0;
    for (size_t k = e->first; k <= e->last; k++) {
        double v = value(&r->windows[k]);
        if (!isfinite(v))
            continue;
        buf[n++] = v;
        s.min = n == 1 ? v : fmin(s.min, v);
        s.max = n == 1 ? v : fmax(s.max, v);
    }
    s.median = char_median(buf, n);
    if (se != NULL) {
        for (size_t k = e->first; k <= e->last; k++) {
            double v = se(&r->windows[k]);
            if (isfinite(v))
                buf[ns++] = v;
        }
        double n_eff = fmax(1.0, (e->t_end_s - e->t_start_s) / r->window_s);
        s.se = sqrt(M_PI / 2) * char_median(buf, ns) / sqrt(n_eff);
    }
    return s;
}

static double p_f(const ident_char_window *w) { return w->f_hz; }
static double p_f_se(const ident_char_window *w) { return w->f_se_hz; }
static double p_v(const ident_char_window *w) { return w->v_mps; }
static double p_lambda(const ident_char_window *w) { return w->lambda_m; }
static double p_lambda_se(const ident_char_window *w)
{
    return w->lambda_m * w->f_se_hz / w->f_hz; /* V taken as exact */
}
static double p_lambda_a(const ident_char_window *w) { return w->lambda_over_a; }
static double p_lambda_a_se(const ident_char_window *w)
{
    return w->lambda_over_a * w->f_se_hz / w->f_hz;
}
static double p_eta(const ident_char_window *w) { return w->eta_m; }
static double p_eta_se(const ident_char_window *w) { return w->eta_se_m; }
static double p_eta_a(const ident_char_window *w) { return w->eta_over_a; }
static double p_eta_a_se(const ident_char_window *w) { return w->eta_se_m / w->a_m; }
static double p_amp_y(const ident_char_window *w) { return w->amp_y_m; }
static double p_a(const ident_char_window *w) { return w->a_m; } /* tyre load */
static double p_amp_psi(const ident_char_window *w) { return w->amp_psi_rad; }
static double p_amp_psi_se(const ident_char_window *w) { return w->amp_psi_se_rad; }

/* xi is an angle: the values are put on the branch around their circular
 * mean before the median and range; the median is brought into [0, 360)
 * and the range shifted with it (so it may leave [0, 360) when it straddles
 * 0 deg). */
static ident_char_stat stat_xi(const ident_char_result *r, const ident_char_event *e,
                               double *buf)
{
    double sc = 0, ss = 0;
    for (size_t k = e->first; k <= e->last; k++) {
        double x = r->windows[k].xi_deg / SHIMMY_DEG_PER_RAD;
        if (isfinite(x)) {
            sc += cos(x);
            ss += sin(x);
        }
    }
    double mean = atan2(ss, sc) * SHIMMY_DEG_PER_RAD;
    ident_char_stat s = {NAN, NAN, NAN, NAN};
    size_t n = 0;
    for (size_t k = e->first; k <= e->last; k++) {
        double x = r->windows[k].xi_deg;
        if (!isfinite(x))
            continue;
        double d = fmod(x - mean, 360.0);
        if (d > 180)
            d -= 360;
        if (d < -180)
            d += 360;
        buf[n++] = mean + d;
    }
    s.median = char_median(buf, n); /* buf is sorted now */
    if (n > 0) {
        s.min = buf[0];
        s.max = buf[n - 1];
        double shift = 360.0 * floor(s.median / 360.0);
        s.median -= shift;
        s.min -= shift;
        s.max -= shift;
    }
    size_t ns = 0;
    for (size_t k = e->first; k <= e->last; k++)
        if (isfinite(r->windows[k].xi_se_deg))
            buf[ns++] = r->windows[k].xi_se_deg;
    double n_eff = fmax(1.0, (e->t_end_s - e->t_start_s) / r->window_s);
    s.se = sqrt(M_PI / 2) * char_median(buf, ns) / sqrt(n_eff);
    return s;
}

/*
 * Growth of the envelope: a least-squares line through ln A_psi(t_mid) over
 * the longest run of >= growth_min_windows windows whose residual RMS is
 * <= growth_rms_tol (ties: the smaller RMS), else over the whole event.
 * Standard error: the larger of the regression's (from the residuals) and
 * the one propagated from the windows' amplitude errors, times
 * sqrt(window / hop) for the overlap of the windows.
 */
static void event_growth(const ident_char_result *r, const ident_char_params *p,
                         ident_char_event *e, double *buf)
{
    size_t n = e->last - e->first + 1;
    double *x = buf, *y = buf + n, *vy = buf + 2 * n;
    double t_ref = 0.5 * (e->t_start_s + e->t_end_s);
    size_t m = 0;
    for (size_t k = e->first; k <= e->last; k++) {
        const ident_char_window *w = &r->windows[k];
        x[m] = w->t_mid_s - t_ref;
        y[m] = log(w->amp_psi_rad);
        double rel = w->amp_psi_se_rad / w->amp_psi_rad;
        vy[m] = isfinite(rel) ? rel * rel : 0.0;
        m++;
    }
    size_t best_i = 0, best_j = n - 1;
    double best_rms = INFINITY;
    size_t best_len = 0;
    if (n >= p->growth_min_windows) {
        for (size_t i = 0; i + p->growth_min_windows <= n; i++) {
            double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
            for (size_t j = i; j < n; j++) {
                sx += x[j];
                sy += y[j];
                sxx += x[j] * x[j];
                sxy += x[j] * y[j];
                syy += y[j] * y[j];
                size_t len = j - i + 1;
                if (len < p->growth_min_windows || len < best_len)
                    continue;
                double nn = (double)len;
                double cxx = sxx - sx * sx / nn, cxy = sxy - sx * sy / nn,
                       cyy = syy - sy * sy / nn;
                double ss = cxx > 0 ? fmax(0.0, cyy - cxy * cxy / cxx) : INFINITY;
                double rms = sqrt(ss / nn);
                if (rms <= p->growth_rms_tol &&
                    (len > best_len || (len == best_len && rms < best_rms))) {
                    best_len = len;
                    best_rms = rms;
                    best_i = i;
                    best_j = j;
                }
            }
        }
    }
    if (best_len == 0) {
        best_i = 0;
        best_j = n - 1;
    }
    size_t len = best_j - best_i + 1;
    e->growth_windows = len;
    e->growth_t0_s = r->windows[e->first + best_i].t_mid_s;
    e->growth_t1_s = r->windows[e->first + best_j].t_mid_s;
    if (len < 3) {
        /* too short for a line with a residual: the windows' own rates */
        size_t c = 0;
        for (size_t k = e->first + best_i; k <= e->first + best_j; k++)
            y[c++] = r->windows[k].growth_per_s;
        e->growth_per_s = char_median(y, c);
        c = 0;
        for (size_t k = e->first + best_i; k <= e->first + best_j; k++)
            y[c++] = r->windows[k].growth_se_per_s;
        e->growth_se_per_s = char_median(y, c);
        return;
    }
    double sx = 0, sy = 0, nn = (double)len;
    for (size_t j = best_i; j <= best_j; j++) {
        sx += x[j];
        sy += y[j];
    }
    double xm = sx / nn, ym = sy / nn, cxx = 0, cxy = 0;
    for (size_t j = best_i; j <= best_j; j++) {
        cxx += (x[j] - xm) * (x[j] - xm);
        cxy += (x[j] - xm) * (y[j] - ym);
    }
    double slope = cxy / cxx, ss = 0, vprop = 0;
    for (size_t j = best_i; j <= best_j; j++) {
        double res = y[j] - ym - slope * (x[j] - xm);
        ss += res * res;
        double wgt = (x[j] - xm) / cxx;
        vprop += wgt * wgt * vy[j];
    }
    double vres = ss / (nn - 2) / cxx;
    double overlap = sqrt((double)r->window_n / (double)r->hop_n);
    e->growth_per_s = slope;
    e->growth_se_per_s = sqrt(fmax(vres, vprop)) * overlap;
}

shimmy_status char_find_events(ident_char_result *r, const ident_char_params *p,
                               char *err, size_t errlen)
{
    size_t nw = r->n_windows;
    size_t cap = nw / (p->min_event_windows > 0 ? p->min_event_windows : 1) + 1;
    r->events = calloc(cap, sizeof *r->events);
    double *buf = malloc((3 * nw + 1) * sizeof *buf);
    if (r->events == NULL || buf == NULL) {
        free(buf);
        return shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "out of memory");
    }
    r->n_events = 0;
    for (size_t k = 0; k < nw;) {
        if (!qualifies(&r->windows[k])) {
            k++;
            continue;
        }
        size_t j = k;
        while (j + 1 < nw && qualifies(&r->windows[j + 1]))
            j++;
        /* yaw-only windows at the ends are not part of the event (the event
         * is measured where both motions are; it only runs through them) */
        while (k < j && r->windows[k].yaw_only)
            k++;
        size_t jj = j;
        while (jj > k && r->windows[jj].yaw_only)
            jj--;
        size_t n_usable = 0;
        for (size_t q = k; q <= jj; q++)
            n_usable += r->windows[q].usable;
        if (n_usable >= p->min_event_windows && r->n_events < cap) {
            j = jj;
            ident_char_event *e = &r->events[r->n_events];
            memset(e, 0, sizeof *e);
            e->first = k;
            e->last = j;
            e->decay_of = -1;
            for (size_t q = k; q <= j; q++)
                e->yaw_only_windows += r->windows[q].yaw_only;
            e->t_start_s = r->windows[k].t_start_s;
            e->t_end_s = r->windows[j].t_end_s;
            /* tyre load: the median and range of the windows' a (all equal
             * to p->tyre.a when a is constant) */
            ident_char_stat as = stat_of(r, e, p_a, NULL, buf);
            e->a_m = as.median;
            e->a_min_m = as.min;
            e->a_max_m = as.max;
            e->f_hz = stat_of(r, e, p_f, p_f_se, buf);
            e->v_mps = stat_of(r, e, p_v, NULL, buf);
            e->lambda_m = stat_of(r, e, p_lambda, p_lambda_se, buf);
            e->lambda_over_a = stat_of(r, e, p_lambda_a, p_lambda_a_se, buf);
            e->eta_m = stat_of(r, e, p_eta, p_eta_se, buf);
            e->eta_over_a = stat_of(r, e, p_eta_a, p_eta_a_se, buf);
            e->xi_deg = stat_xi(r, e, buf);
            e->amp_y_m = stat_of(r, e, p_amp_y, NULL, buf);
            e->amp_psi_rad = stat_of(r, e, p_amp_psi, p_amp_psi_se, buf);
            event_growth(r, p, e, buf);
            double wf = 2 * M_PI * e->f_hz.median;
            e->damping_ratio = -e->growth_per_s / wf;
            e->damping_ratio_se = e->growth_se_per_s / wf;
            for (size_t q = k; q <= j; q++)
                r->windows[q].event = (long)r->n_events;
            r->n_events++;
        }
        k = j + 1;
    }
    double quiet = NAN;
    for (size_t k = 0; k < nw; k++) {
        const ident_char_window *w = &r->windows[k];
        if (w->usable && w->fit_ok && w->event < 0 && isfinite(w->amp_psi_rad))
            quiet = isnan(quiet) ? w->amp_psi_rad : fmax(quiet, w->amp_psi_rad);
    }
    r->max_amp_psi_quiet_rad = quiet;
    free(buf);
    return SHIMMY_OK;
}

void char_mark_decay(ident_char_result *r, const ident_char_params *p, size_t e)
{
    ident_char_event *ev = &r->events[e];
    const ident_char_event *pv = &r->events[e - 1];
    double gap = ev->t_start_s - pv->t_end_s;
    if (gap <= r->window_s && fabs(ev->f_hz.median / pv->f_hz.median - 1.0) <= 0.1 &&
        ev->growth_per_s <= p->growth_threshold_per_s) {
        ev->decay_of = (long)e - 1;
        if (ev->n_reasons < IDENT_CHAR_MAX_REASONS)
            snprintf(ev->reasons[ev->n_reasons++], IDENT_CHAR_REASON_LEN,
                     "the decay of event %zu, not a new occurrence: it starts %.2f s "
                     "after event %zu ends, at %.2f Hz against %.2f Hz",
                     e, gap, e, ev->f_hz.median, pv->f_hz.median);
    }
}

void char_tally_windows(ident_char_result *r, const ident_char_params *p)
{
    r->gate_rms_psi_rad =
        p->gate_factor > 0 ? p->min_amp_psi_rad / (M_SQRT2 * p->gate_factor) : NAN;
    for (size_t k = 0; k < r->n_windows; k++) {
        const ident_char_window *w = &r->windows[k];
        if (w->usable)
            r->n_usable++;
        else
            r->unusable_reasons |= w->reasons;
        if (w->usable && w->present)
            r->n_present++;
        if (!w->gated)
            continue;
        r->n_gated++;
        if (w->usable) {
            /* the largest amplitude a skipped window could have held */
            double b = M_SQRT2 * p->gate_factor * w->rms_psi_rad;
            r->max_amp_psi_gated_rad =
                isnan(r->max_amp_psi_gated_rad) ? b : fmax(r->max_amp_psi_gated_rad, b);
        }
    }
}
