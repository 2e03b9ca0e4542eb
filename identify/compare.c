/*
 * compare.c - comparison of a measured and a simulated analysis
 * (compare.h, steps 1-6): common time base, alignment by the yaw
 * envelopes, event and window pairing, differences with their standard
 * errors, Sprague & Geers metrics.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/numeric.h"
#include "dsp/dsp.h"
#include "identify/compare.h"

#define NOMEM(err, errlen) shimmy_errf(err, errlen, SHIMMY_ERR_NOMEM, "comparison: out of memory")

void ident_compare_params_init(ident_compare_params *p)
{
    p->shift_s = NAN;
    p->band_factor = 1.6;
    p->envelope_lp_hz = 2.0;
    p->onset_fraction = 0.25;
    p->gate_margin_s = 1.0;
    p->search_s = 1.0;
    p->max_factor = 1000;
    p->rate_tol = 1e-6;
    p->valid_tol = 1e-3;
    p->tyre_tol = 0.02;
}

static shimmy_status params_check(const ident_compare_params *p, char *err, size_t errlen)
{
#define BAD(cond, ...)                                                  \
    do {                                                                \
        if (cond)                                                       \
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, __VA_ARGS__); \
    } while (0)
    BAD(isinf(p->shift_s), "comparison: shift_s must be finite (or NAN: automatic)");
    BAD(!(p->band_factor > 1.0) || !isfinite(p->band_factor),
        "comparison: band_factor %g must be > 1", p->band_factor);
    BAD(!(p->envelope_lp_hz > 0.0) || !isfinite(p->envelope_lp_hz),
        "comparison: envelope_lp_hz %g must be > 0", p->envelope_lp_hz);
    BAD(!(p->onset_fraction > 0.0 && p->onset_fraction < 1.0),
        "comparison: onset_fraction %g must be in (0, 1)", p->onset_fraction);
    BAD(!(p->gate_margin_s >= 0.0) || !isfinite(p->gate_margin_s),
        "comparison: gate_margin_s %g must be >= 0", p->gate_margin_s);
    BAD(!(p->search_s > 0.0) || !isfinite(p->search_s),
        "comparison: search_s %g must be > 0", p->search_s);
    BAD(p->max_factor < 1 || p->max_factor > DSP_RESAMPLE_MAX_FACTOR,
        "comparison: max_factor %zu must be 1..%d", p->max_factor, DSP_RESAMPLE_MAX_FACTOR);
    BAD(!(p->rate_tol > 0.0) || !isfinite(p->rate_tol), "comparison: rate_tol %g must be > 0",
        p->rate_tol);
    BAD(!(p->valid_tol > 0.0 && p->valid_tol < 1.0),
        "comparison: valid_tol %g must be in (0, 1)", p->valid_tol);
    BAD(!(p->tyre_tol >= 0.0) || !isfinite(p->tyre_tol),
        "comparison: tyre_tol %g must be >= 0", p->tyre_tol);
#undef BAD
    return SHIMMY_OK;
}

/* ------------------------------------------------------ Sprague & Geers -- */

shimmy_status ident_sg_compute(const double *m, const double *c, size_t n,
                               ident_sg_metrics *out, char *err, size_t errlen)
{
    double smm = 0.0, scc = 0.0, smc = 0.0, sm = 0.0, sc = 0.0;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(m[i]) || !isfinite(c[i]))
            continue;
        smm += m[i] * m[i];
        scc += c[i] * c[i];
        smc += m[i] * c[i];
        sm += m[i];
        sc += c[i];
        k++;
    }
    out->magnitude = out->phase = out->combined = out->correlation = NAN;
    out->n = k;
    if (k < 2)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "Sprague-Geers metrics: %zu finite sample pairs (at least 2 needed)",
                           k);
    if (!(smm > 0.0) || !(scc > 0.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "Sprague-Geers metrics: the %s signal is zero",
                           smm > 0.0 ? "compared" : "reference");
    /* The square root belongs to the magnitude error: M = sqrt(Ecc/Emm) - 1
     * (Sprague & Geers 2004); without it an amplitude 1.2 would give 0.44. */
    out->magnitude = sqrt(scc / smm) - 1.0;
    double cosp = smc / sqrt(smm * scc);
    cosp = fmax(-1.0, fmin(1.0, cosp));
    out->phase = acos(cosp) / M_PI;
    out->combined = hypot(out->magnitude, out->phase);
    /* Pearson: centred sums, in a second pass for accuracy */
    double mm = sm / (double)k, mc = sc / (double)k, vmm = 0.0, vcc = 0.0, vmc = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(m[i]) || !isfinite(c[i]))
            continue;
        double a = m[i] - mm, b = c[i] - mc;
        vmm += a * a;
        vcc += b * b;
        vmc += a * b;
    }
    out->correlation = vmm > 0.0 && vcc > 0.0 ? fmax(-1.0, fmin(1.0, vmc / sqrt(vmm * vcc)))
                                              : NAN;
    return SHIMMY_OK;
}

/* -------------------------------------------------------------- helpers -- */

double ident_compare_wrap_deg(double x)
{
    if (!isfinite(x))
        return NAN;
    double y = fmod(x, 360.0); /* (-360, 360) */
    if (y > 180.0)
        y -= 360.0;
    else if (y <= -180.0)
        y += 360.0;
    return y;
}

long ident_compare_main_event(const ident_char_result *r)
{
    for (size_t e = 0; e < r->n_events; e++)
        if (r->events[e].verdict == r->verdict)
            return (long)e;
    return r->n_events > 0 ? 0 : -1;
}

void ident_comparison_init(ident_comparison *c)
{
    memset(c, 0, sizeof *c);
    ident_compare_params_init(&c->params);
    c->shift_s = NAN;
}

void ident_comparison_release(ident_comparison *c)
{
    free(c->t_s);
    for (int k = 0; k < 2; k++) {
        free(c->y_c_m[k]);
        free(c->psi_rad[k]);
        free(c->envelope_rad[k]);
    }
    free(c->pairs);
    free(c->windows);
    ident_comparison_init(c);
}

static ident_diff d_abs(double s, double se_s, double m, double se_m)
{
    ident_diff d = {s - m, hypot(se_s, se_m)};
    if (!isfinite(d.value))
        d.value = d.se = NAN;
    return d;
}

/* 100 (s - m) / m with the first-order standard error of the ratio,
 * 100 / |m| sqrt(se_s^2 + (s / m)^2 se_m^2) (percentage points). */
static ident_diff d_pct(double s, double se_s, double m, double se_m)
{
    ident_diff d = {NAN, NAN};
    if (!isfinite(s) || !isfinite(m) || m == 0.0)
        return d;
    d.value = 100.0 * (s - m) / m;
    d.se = 100.0 / fabs(m) * hypot(se_s, s / m * se_m);
    return d;
}

static ident_diff d_xi(double s, double se_s, double m, double se_m)
{
    ident_diff d = {ident_compare_wrap_deg(s - m), hypot(se_s, se_m)};
    if (!isfinite(d.value))
        d.value = d.se = NAN;
    return d;
}

static void event_diff(const ident_char_event *m, const ident_char_event *s,
                       ident_compare_diff *d)
{
    d->f_hz = d_abs(s->f_hz.median, s->f_hz.se, m->f_hz.median, m->f_hz.se);
    d->f_pct = d_pct(s->f_hz.median, s->f_hz.se, m->f_hz.median, m->f_hz.se);
    d->lambda_pct = d_pct(s->lambda_m.median, s->lambda_m.se, m->lambda_m.median,
                          m->lambda_m.se);
    d->eta_pct = d_pct(s->eta_m.median, s->eta_m.se, m->eta_m.median, m->eta_m.se);
    d->xi_deg = d_xi(s->xi_deg.median, s->xi_deg.se, m->xi_deg.median, m->xi_deg.se);
    d->growth_per_s = d_abs(s->growth_per_s, s->growth_se_per_s, m->growth_per_s,
                            m->growth_se_per_s);
    d->damping_ratio = d_abs(s->damping_ratio, s->damping_ratio_se, m->damping_ratio,
                             m->damping_ratio_se);
}

/* A window's lambda and damping-ratio standard errors follow from f's and
 * g's (V taken as exact, as for the events). */
static void window_se(const ident_char_window *w, double *lambda_se, double *zeta_se)
{
    *lambda_se = w->lambda_m * w->f_se_hz / w->f_hz;
    *zeta_se = w->growth_se_per_s / (2.0 * M_PI * w->f_hz);
}

static void window_diff(const ident_char_window *m, const ident_char_window *s,
                        ident_compare_diff *d)
{
    double lse_m, zse_m, lse_s, zse_s;
    window_se(m, &lse_m, &zse_m);
    window_se(s, &lse_s, &zse_s);
    d->f_hz = d_abs(s->f_hz, s->f_se_hz, m->f_hz, m->f_se_hz);
    d->f_pct = d_pct(s->f_hz, s->f_se_hz, m->f_hz, m->f_se_hz);
    d->lambda_pct = d_pct(s->lambda_m, lse_s, m->lambda_m, lse_m);
    d->eta_pct = d_pct(s->eta_m, s->eta_se_m, m->eta_m, m->eta_se_m);
    d->xi_deg = d_xi(s->xi_deg, s->xi_se_deg, m->xi_deg, m->xi_se_deg);
    d->growth_per_s = d_abs(s->growth_per_s, s->growth_se_per_s, m->growth_per_s,
                            m->growth_se_per_s);
    d->damping_ratio = d_abs(s->damping_ratio, zse_s, m->damping_ratio, zse_m);
}

/* ---------------------------------------------------- resampling, envelope -- */

/* x (n samples, NaN = missing) resampled by up/down into *out (owned,
 * *nout samples); missing where the resampled validity indicator is not
 * within tol of 1. */
static shimmy_status resample_masked(const double *x, size_t n, size_t up, size_t down,
                                     double tol, double **out, size_t *nout, char *err,
                                     size_t errlen)
{
    dsp_resample *h = NULL;
    shimmy_status st = dsp_resample_create(up, down, n, &h, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    size_t no = dsp_resample_nout(h);
    double *xin = malloc(n * sizeof *xin), *ind = malloc(n * sizeof *ind);
    double *y = malloc(no * sizeof *y), *yi = malloc(no * sizeof *yi);
    if (!xin || !ind || !y || !yi) {
        free(xin);
        free(ind);
        free(y);
        free(yi);
        dsp_resample_destroy(h);
        return NOMEM(err, errlen);
    }
    for (size_t i = 0; i < n; i++) {
        int ok = isfinite(x[i]);
        xin[i] = ok ? x[i] : 0.0;
        ind[i] = ok ? 1.0 : 0.0;
    }
    dsp_resample_execute(h, xin, y);
    dsp_resample_execute(h, ind, yi);
    for (size_t i = 0; i < no; i++)
        if (!(fabs(yi[i] - 1.0) <= tol))
            y[i] = NAN;
    free(xin);
    free(ind);
    free(yi);
    dsp_resample_destroy(h);
    *out = y;
    *nout = no;
    return SHIMMY_OK;
}

/* Smoothed yaw envelope of psi (n samples at fs, NaN = missing: taken as 0)
 * around frequency f: band-pass, |analytic signal|, low-pass (compare.h
 * step 2). env: caller's n values. */
static shimmy_status yaw_envelope(const double *psi, size_t n, double fs, double f,
                                  const ident_compare_params *p, double *env, char *err,
                                  size_t errlen)
{
    double sos[6 * DSP_BUTTER_MAX_SECTIONS];
    size_t nsec = 0;
    double lo = f / p->band_factor, hi = fmin(f * p->band_factor, 0.45 * fs);
    shimmy_status st;
    double *x = malloc(n * sizeof *x);
    if (x == NULL)
        return NOMEM(err, errlen);
    for (size_t i = 0; i < n; i++)
        x[i] = isfinite(psi[i]) ? psi[i] : 0.0;
    st = lo < hi ? dsp_butter(2, DSP_BANDPASS, lo, hi, fs, sos, &nsec, err, errlen)
                 : shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "comparison: envelope band %g-%g Hz does not fit the sample "
                               "rate %g Hz",
                               lo, hi, fs);
    if (st == SHIMMY_OK && n <= dsp_sosfiltfilt_padlen_default(sos, nsec))
        st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                         "comparison: %zu samples are too few for the envelope filter", n);
    if (st == SHIMMY_OK)
        st = dsp_sosfiltfilt_once(sos, nsec, x, n, x, err, errlen);
    dsp_hilbert *h = NULL;
    if (st == SHIMMY_OK)
        st = dsp_hilbert_create(n, 0, fs, &h, err, errlen);
    if (st == SHIMMY_OK) {
        dsp_hilbert_inst(h, x, env, NULL, NULL);
        dsp_hilbert_destroy(h);
        double lp = fmin(p->envelope_lp_hz, 0.45 * fs);
        st = dsp_butter(2, DSP_LOWPASS, lp, 0.0, fs, sos, &nsec, err, errlen);
    }
    if (st == SHIMMY_OK)
        st = dsp_sosfiltfilt_once(sos, nsec, env, n, env, err, errlen);
    if (st == SHIMMY_OK)
        for (size_t i = 0; i < n; i++)
            if (!(env[i] > 0.0))
                env[i] = 0.0;
    free(x);
    return st;
}

/* Index range [i0, i1) of the samples t0 + i / fs within [a, b]. */
static void index_range(double t0, double fs, size_t n, double a, double b, size_t *i0,
                        size_t *i1)
{
    double u0 = ceil((a - t0) * fs - 1e-9), u1 = floor((b - t0) * fs + 1e-9);
    if (u0 < 0.0)
        u0 = 0.0;
    if (u1 > (double)n - 1.0)
        u1 = (double)n - 1.0;
    if (u1 < u0) {
        *i0 = *i1 = 0;
        return;
    }
    *i0 = (size_t)u0;
    *i1 = (size_t)u1 + 1;
}

/* Onset (s) of the envelope env (n samples from t0 at fs) in event ev: from
 * the maximum over the event back to the last crossing of frac x max,
 * interpolated linearly; no earlier than the event start - margin. */
static double onset_time(const double *env, size_t n, double t0, double fs,
                         const ident_char_event *ev, double frac, double margin)
{
    size_t i0, i1, g0, g1;
    index_range(t0, fs, n, ev->t_start_s, ev->t_end_s, &i0, &i1);
    index_range(t0, fs, n, ev->t_start_s - margin, ev->t_end_s, &g0, &g1);
    if (i1 <= i0)
        return ev->t_start_s;
    size_t imax = i0;
    for (size_t i = i0; i < i1; i++)
        if (env[i] > env[imax])
            imax = i;
    double thr = frac * env[imax];
    size_t i = imax;
    while (i > g0 && env[i - 1] >= thr)
        i--;
    if (i == g0 || i == 0)
        return t0 + (double)i / fs;
    /* env[i - 1] < thr <= env[i] */
    double u = (thr - env[i - 1]) / (env[i] - env[i - 1]);
    return t0 + ((double)(i - 1) + u) / fs;
}

/* Catmull-Rom interpolation of y (n samples, NaN = missing) at fractional
 * index u; NaN when a neighbour used is missing or u is outside. */
static double cubic_at(const double *y, size_t n, double u)
{
    double r = floor(u + 0.5);
    if (fabs(u - r) < 1e-6) { /* on a sample */
        if (r < 0.0 || r > (double)n - 1.0)
            return NAN;
        return y[(size_t)r];
    }
    double fl = floor(u);
    if (fl < 0.0 || fl + 1.0 > (double)n - 1.0)
        return NAN;
    size_t j = (size_t)fl;
    double x = u - fl;
    double p1 = y[j], p2 = y[j + 1];
    double p0 = j > 0 ? y[j - 1] : 2.0 * p1 - p2;
    double p3 = j + 2 < n ? y[j + 2] : 2.0 * p2 - p1;
    return p1 + 0.5 * x * (p2 - p0 + x * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 +
                                          x * (3.0 * (p1 - p2) + p3 - p0)));
}

/* ----------------------------------------------------------- refusals -- */

static shimmy_status no_event(const ident_analysis *a, const char *who, char *err,
                              size_t errlen)
{
    const ident_char_params *p = &a->params;
    const ident_char_result *r = &a->result;
    char quiet[96] = "";
    if (isfinite(r->max_amp_psi_quiet_rad))
        snprintf(quiet, sizeof quiet, "; the largest yaw amplitude found is %.3g deg",
                 r->max_amp_psi_quiet_rad * SHIMMY_DEG_PER_RAD);
    return shimmy_errf(err, errlen, SHIMMY_ERR_NOT_FOUND,
                       "%s has no oscillation above the thresholds: yaw amplitude >= %.3g deg "
                       "and joint R^2 >= %.2f over at least %zu consecutive usable windows in "
                       "%g-%g Hz (%zu usable windows of %zu, %zu with the oscillation "
                       "present%s)",
                       who, p->min_amp_psi_rad * SHIMMY_DEG_PER_RAD, p->min_r2, p->min_event_windows,
                       p->fit.band_lo_hz, p->fit.band_hi_hz, r->n_usable, r->n_windows,
                       r->n_present, quiet);
}

static shimmy_status check_tyres(const ident_analysis *m, const ident_analysis *s, double tol,
                                 char *err, size_t errlen)
{
    struct {
        const char *name;
        double vm, vs;
    } q[3] = {{"half contact length a", m->params.tyre.a, s->params.tyre.a},
              {"relaxation length sigma", m->params.tyre.sigma, s->params.tyre.sigma},
              {"pneumatic trail t_p", m->params.tyre.t_p, s->params.tyre.t_p}};
    for (int k = 0; k < 3; k++) {
        double d = fabs(q[k].vs - q[k].vm), ref = fmax(fabs(q[k].vm), fabs(q[k].vs));
        if (isfinite(d) && d > tol * ref && d > 1e-12)
            return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                               "incompatible gear files: tyre %s %.4g m (measured) against "
                               "%.4g m (simulated) differs by more than %g %%: the W = 0 "
                               "circles and the lengths in units of a would not be shared",
                               q[k].name, q[k].vm, q[k].vs, 100.0 * tol);
    }
    return SHIMMY_OK;
}

/* --------------------------------------------------------------- main -- */

typedef struct side {
    const ident_motion *mo;
    double t0, fs;
    size_t n;
    const double *y, *psi; /* at the measured rate */
    double *env;           /* n */
} side;

/* Gated envelope cross-correlation (compare.h step 2). Returns the shift. */
static double refine_shift(const side *m, const side *s, const ident_char_event *em,
                           const ident_char_event *es, double first, const ident_compare_params *p,
                           ident_compare_alignment *al)
{
    double fs = m->fs;
    size_t m0, m1, s0, s1;
    index_range(m->t0, fs, m->n, em->t_start_s - p->gate_margin_s,
                em->t_end_s + p->gate_margin_s, &m0, &m1);
    index_range(s->t0, fs, s->n, es->t_start_s - p->gate_margin_s,
                es->t_end_s + p->gate_margin_s, &s0, &s1);
    double emm = 0.0, ess = 0.0;
    for (size_t i = m0; i < m1; i++)
        emm += m->env[i] * m->env[i];
    for (size_t j = s0; j < s1; j++)
        ess += s->env[j] * s->env[j];
    al->correlation = NAN;
    al->at_search_edge = 0;
    if (!(emm > 0.0) || !(ess > 0.0) || m1 <= m0 || s1 <= s0)
        return first;
    /* measured sample i pairs with simulated j = i - k when
     * t_m(i) = t_s(j) + shift: shift = (t0_m - t0_s) + k / fs */
    double base = m->t0 - s->t0;
    double kc = (first - base) * fs, kr = p->search_s * fs;
    long k0 = (long)ceil(kc - kr), k1 = (long)floor(kc + kr);
    double best = -1.0, rb[3] = {NAN, NAN, NAN};
    long kbest = k0;
    double prev = NAN, cur = NAN;
    for (long k = k0; k <= k1; k++) {
        /* j in [s0, s1) and i = j + k in [m0, m1) */
        long jlo = (long)s0, jhi = (long)s1;
        if (jlo + k < (long)m0)
            jlo = (long)m0 - k;
        if (jhi + k > (long)m1)
            jhi = (long)m1 - k;
        double acc = 0.0;
        for (long j = jlo; j < jhi; j++)
            acc += m->env[j + k] * s->env[j];
        double r = acc / sqrt(emm * ess);
        if (r > best) {
            best = r;
            kbest = k;
            rb[0] = prev;
            rb[1] = r;
            rb[2] = NAN;
        } else if (k == kbest + 1) {
            rb[2] = r;
        }
        prev = r;
        cur = r;
    }
    (void)cur;
    double delta = 0.0;
    if (isfinite(rb[0]) && isfinite(rb[2])) {
        double den = rb[0] - 2.0 * rb[1] + rb[2];
        if (den < 0.0)
            delta = 0.5 * (rb[0] - rb[2]) / den;
        if (fabs(delta) > 0.5)
            delta = 0.0;
    }
    al->correlation = best;
    al->at_search_edge = kbest == k0 || kbest == k1;
    return base + ((double)kbest + delta) / fs;
}

/* Pairs events greedily by overlap (step 3). */
static shimmy_status pair_events(const ident_char_result *rm, const ident_char_result *rs,
                                 double shift, ident_comparison *out, char *err,
                                 size_t errlen)
{
    size_t nm = rm->n_events, ns = rs->n_events, cap = nm < ns ? nm : ns;
    out->pairs = calloc(cap ? cap : 1, sizeof *out->pairs);
    unsigned char *um = calloc(nm + 1, 1), *us = calloc(ns + 1, 1);
    if (!out->pairs || !um || !us) {
        free(um);
        free(us);
        return NOMEM(err, errlen);
    }
    for (;;) {
        double best = 0.0;
        size_t bi = 0, bj = 0;
        for (size_t i = 0; i < nm; i++)
            for (size_t j = 0; j < ns; j++) {
                if (um[i] || us[j])
                    continue;
                double a = fmax(rm->events[i].t_start_s, rs->events[j].t_start_s + shift);
                double b = fmin(rm->events[i].t_end_s, rs->events[j].t_end_s + shift);
                if (b - a > best) {
                    best = b - a;
                    bi = i;
                    bj = j;
                }
            }
        if (!(best > 0.0))
            break;
        um[bi] = us[bj] = 1;
        ident_compare_pair *pr = &out->pairs[out->n_pairs++];
        memset(pr, 0, sizeof *pr);
        pr->measured = bi;
        pr->simulated = bj;
        pr->t0_s = fmax(rm->events[bi].t_start_s, rs->events[bj].t_start_s + shift);
        pr->t1_s = fmin(rm->events[bi].t_end_s, rs->events[bj].t_end_s + shift);
    }
    free(um);
    free(us);
    /* in measured time order */
    for (size_t a = 1; a < out->n_pairs; a++)
        for (size_t b = a; b > 0 && out->pairs[b].t0_s < out->pairs[b - 1].t0_s; b--) {
            ident_compare_pair t = out->pairs[b];
            out->pairs[b] = out->pairs[b - 1];
            out->pairs[b - 1] = t;
        }
    return SHIMMY_OK;
}

static int window_ok(const ident_char_window *w)
{
    return w->usable && w->present && w->fit_ok && isfinite(w->f_hz);
}

static shimmy_status pair_windows(const ident_char_result *rm, const ident_char_result *rs,
                                  double shift, ident_comparison *out, char *err,
                                  size_t errlen)
{
    size_t cap = 0;
    for (size_t k = 0; k < out->n_pairs; k++) {
        const ident_char_event *e = &rm->events[out->pairs[k].measured];
        cap += e->last - e->first + 1;
    }
    out->windows = calloc(cap ? cap : 1, sizeof *out->windows);
    if (out->windows == NULL)
        return NOMEM(err, errlen);
    double tol = 0.5 * fmax(rm->hop_s, rs->hop_s);
    for (size_t k = 0; k < out->n_pairs; k++) {
        ident_compare_pair *pr = &out->pairs[k];
        const ident_char_event *em = &rm->events[pr->measured], *es = &rs->events[pr->simulated];
        pr->first_window = out->n_windows;
        for (size_t i = em->first; i <= em->last && i < rm->n_windows; i++) {
            const ident_char_window *wm = &rm->windows[i];
            if (!window_ok(wm))
                continue;
            double bd = INFINITY;
            size_t bj = 0;
            for (size_t j = es->first; j <= es->last && j < rs->n_windows; j++) {
                const ident_char_window *ws = &rs->windows[j];
                if (!window_ok(ws))
                    continue;
                double d = fabs(ws->t_mid_s + shift - wm->t_mid_s);
                if (d < bd) {
                    bd = d;
                    bj = j;
                }
            }
            if (!(bd <= tol + 1e-9))
                continue;
            ident_compare_window *cw = &out->windows[out->n_windows++];
            cw->measured = i;
            cw->simulated = bj;
            cw->t_mid_s = wm->t_mid_s;
            cw->t_mid_sim_s = rs->windows[bj].t_mid_s + shift;
            window_diff(wm, &rs->windows[bj], &cw->d);
        }
        pr->n_windows = out->n_windows - pr->first_window;
    }
    return SHIMMY_OK;
}

/* The common base over the overlap (step 1), envelopes included. */
static shimmy_status common_base(const side *m, const side *s, double shift,
                                 ident_comparison *out, char *err, size_t errlen)
{
    double a = fmax(m->t0, s->t0 + shift);
    double b = fmin(m->t0 + (double)(m->n - 1) / m->fs, s->t0 + shift + (double)(s->n - 1) / s->fs);
    size_t i0, i1;
    index_range(m->t0, m->fs, m->n, a, b, &i0, &i1);
    if (!(b > a) || i1 <= i0 + 1)
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                           "no overlap after the shift: the measurement spans %.3f-%.3f s, the "
                           "simulation %.3f-%.3f s on its clock, %.3f-%.3f s after the shift "
                           "of %+.3f s",
                           m->t0, m->t0 + (double)(m->n - 1) / m->fs, s->t0,
                           s->t0 + (double)(s->n - 1) / s->fs, s->t0 + shift,
                           s->t0 + shift + (double)(s->n - 1) / s->fs, shift);
    size_t n = i1 - i0;
    out->n = n;
    out->t_s = malloc(n * sizeof *out->t_s);
    for (int k = 0; k < 2; k++) {
        out->y_c_m[k] = malloc(n * sizeof(double));
        out->psi_rad[k] = malloc(n * sizeof(double));
        out->envelope_rad[k] = malloc(n * sizeof(double));
        if (!out->y_c_m[k] || !out->psi_rad[k] || !out->envelope_rad[k])
            return NOMEM(err, errlen);
    }
    if (out->t_s == NULL)
        return NOMEM(err, errlen);
    for (size_t q = 0; q < n; q++) {
        size_t i = i0 + q;
        double t = m->mo->t_s[i];
        out->t_s[q] = t;
        out->y_c_m[0][q] = m->y[i];
        out->psi_rad[0][q] = m->psi[i];
        out->envelope_rad[0][q] = m->env[i];
        double u = (t - shift - s->t0) * s->fs;
        out->y_c_m[1][q] = cubic_at(s->y, s->n, u);
        out->psi_rad[1][q] = cubic_at(s->psi, s->n, u);
        double e = cubic_at(s->env, s->n, u);
        out->envelope_rad[1][q] = isfinite(e) ? fmax(e, 0.0) : 0.0;
    }
    return SHIMMY_OK;
}

static shimmy_status metrics(ident_comparison *out, char *err, size_t errlen)
{
    for (size_t k = 0; k < out->n_pairs; k++) {
        ident_compare_pair *pr = &out->pairs[k];
        size_t i0, i1;
        index_range(out->t_s[0], out->rate_hz, out->n, pr->t0_s, pr->t1_s, &i0, &i1);
        memset(&pr->y_c, 0, sizeof pr->y_c);
        memset(&pr->psi, 0, sizeof pr->psi);
        pr->y_c.magnitude = pr->y_c.phase = pr->y_c.combined = pr->y_c.correlation = NAN;
        pr->psi = pr->y_c;
        if (i1 <= i0)
            continue;
        char e2[SHIMMY_ERRLEN];
        /* a signal missing over the whole overlap leaves its metrics NaN */
        (void)ident_sg_compute(out->y_c_m[0] + i0, out->y_c_m[1] + i0, i1 - i0, &pr->y_c, e2,
                               sizeof e2);
        (void)ident_sg_compute(out->psi_rad[0] + i0, out->psi_rad[1] + i0, i1 - i0, &pr->psi,
                               e2, sizeof e2);
    }
    (void)err;
    (void)errlen;
    return SHIMMY_OK;
}

shimmy_status ident_compare(const ident_analysis *measured, const ident_analysis *simulated,
                            const ident_compare_params *p, ident_comparison *out,
                            ident_compare_side *side_out, char *err, size_t errlen)
{
    ident_comparison_release(out);
    ident_compare_params defaults;
    if (p == NULL) {
        ident_compare_params_init(&defaults);
        p = &defaults;
    }
    shimmy_status st = params_check(p, err, errlen);
    if (st != SHIMMY_OK)
        return st;
    out->params = *p;
    const ident_char_result *rm = &measured->result, *rs = &simulated->result;
    if (rm->n_events == 0) {
        if (side_out)
            *side_out = IDENT_COMPARE_MEASURED;
        return no_event(measured, "the measurement", err, errlen);
    }
    if (rs->n_events == 0) {
        if (side_out)
            *side_out = IDENT_COMPARE_SIMULATED;
        return no_event(simulated, "the simulation", err, errlen);
    }
    if ((st = check_tyres(measured, simulated, p->tyre_tol, err, errlen)) != SHIMMY_OK)
        return st;
    const ident_motion *mm = &measured->motion, *ms = &simulated->motion;
    if (mm->n < 2 || ms->n < 2 || !(mm->rate_hz > 0.0) || !(ms->rate_hz > 0.0))
        return shimmy_errf(err, errlen, SHIMMY_ERR_INVALID, "comparison: an empty motion");

    /* step 1: the simulation at the measured rate */
    size_t up = 1, down = 1;
    double rel = 0.0;
    st = dsp_rational_approx(mm->rate_hz / ms->rate_hz, p->max_factor, p->rate_tol, &up, &down,
                             &rel, err, errlen);
    /* else a coarser fraction (at most 1e-4 off); its rate is used exactly
     * below, so the common base stays consistent */
    for (double tol = 10.0 * p->rate_tol; st != SHIMMY_OK && tol <= 1.0001e-4; tol *= 10.0)
        st = dsp_rational_approx(mm->rate_hz / ms->rate_hz, p->max_factor, tol, &up, &down,
                                 &rel, err, errlen);
    if (st != SHIMMY_OK) {
        shimmy_err_prefix(err, errlen, "comparison: sample rates %g Hz (measured) and %g Hz "
                                       "(simulated)",
                          mm->rate_hz, ms->rate_hz);
        ident_comparison_release(out);
        return st;
    }
    out->up = up;
    out->down = down;
    out->rate_rel_err = rel;
    out->rate_hz = mm->rate_hz;
    double *sy = NULL, *spsi = NULL, *env_m = NULL, *env_s = NULL;
    size_t ns = 0, ns2 = 0;
    st = resample_masked(ms->y_c_m, ms->n, up, down, p->valid_tol, &sy, &ns, err, errlen);
    if (st == SHIMMY_OK)
        st = resample_masked(ms->psi_rad, ms->n, up, down, p->valid_tol, &spsi, &ns2, err,
                             errlen);
    side m = {mm, mm->t_s[0], mm->rate_hz, mm->n, mm->y_c_m, mm->psi_rad, NULL};
    /* the resampled simulation's own rate (fs_m within rate_rel_err) */
    side s = {ms, ms->t_s[0], ms->rate_hz * (double)up / (double)down, ns, sy, spsi, NULL};
    long me = ident_compare_main_event(rm), se = ident_compare_main_event(rs);
    const ident_char_event *evm = &rm->events[me], *evs = &rs->events[se];
    if (st == SHIMMY_OK) {
        env_m = malloc(mm->n * sizeof *env_m);
        env_s = malloc((ns ? ns : 1) * sizeof *env_s);
        if (env_m == NULL || env_s == NULL)
            st = NOMEM(err, errlen);
    }
    if (st == SHIMMY_OK)
        st = yaw_envelope(mm->psi_rad, mm->n, m.fs, evm->f_hz.median, p, env_m, err, errlen);
    if (st == SHIMMY_OK)
        st = yaw_envelope(spsi, ns, s.fs, evs->f_hz.median, p, env_s, err, errlen);
    m.env = env_m;
    s.env = env_s;

    /* step 2: alignment */
    ident_compare_alignment *al = &out->align;
    al->main_measured = (size_t)me;
    al->main_simulated = (size_t)se;
    al->onset_measured_s = al->onset_simulated_s = al->first_estimate_s = NAN;
    al->correlation = NAN;
    double shift = p->shift_s;
    if (st == SHIMMY_OK && isfinite(p->shift_s)) {
        al->automatic = 0;
    } else if (st == SHIMMY_OK) {
        al->automatic = 1;
        al->onset_measured_s =
            onset_time(env_m, m.n, m.t0, m.fs, evm, p->onset_fraction, p->gate_margin_s);
        al->onset_simulated_s =
            onset_time(env_s, s.n, s.t0, s.fs, evs, p->onset_fraction, p->gate_margin_s);
        al->first_estimate_s = al->onset_measured_s - al->onset_simulated_s;
        shift = refine_shift(&m, &s, evm, evs, al->first_estimate_s, p, al);
    }
    out->shift_s = shift;

    /* steps 3-6 */
    if (st == SHIMMY_OK)
        st = common_base(&m, &s, shift, out, err, errlen);
    if (st == SHIMMY_OK)
        st = pair_events(rm, rs, shift, out, err, errlen);
    if (st == SHIMMY_OK && out->n_pairs == 0) {
        char list[600] = "";
        size_t used = 0;
        for (size_t j = 0; j < rs->n_events && used + 40 < sizeof list; j++)
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%.2f-%.2f s",
                                     j ? ", " : "", rs->events[j].t_start_s + shift,
                                     rs->events[j].t_end_s + shift);
        char mlist[600] = "";
        used = 0;
        for (size_t i = 0; i < rm->n_events && used + 40 < sizeof mlist; i++)
            used += (size_t)snprintf(mlist + used, sizeof mlist - used, "%s%.2f-%.2f s",
                                     i ? ", " : "", rm->events[i].t_start_s,
                                     rm->events[i].t_end_s);
        st = shimmy_errf(err, errlen, SHIMMY_ERR_INVALID,
                         "no overlap after the shift: no simulated event (%s after the shift "
                         "of %+.3f s) overlaps a measured one (%s)",
                         list, shift, mlist);
    }
    if (st == SHIMMY_OK) {
        for (size_t k = 0; k < out->n_pairs; k++)
            event_diff(&rm->events[out->pairs[k].measured], &rs->events[out->pairs[k].simulated],
                       &out->pairs[k].d);
        st = pair_windows(rm, rs, shift, out, err, errlen);
    }
    if (st == SHIMMY_OK)
        st = metrics(out, err, errlen);
    free(sy);
    free(spsi);
    free(env_m);
    free(env_s);
    if (st != SHIMMY_OK)
        ident_comparison_release(out);
    return st;
}

long ident_compare_main_pair(const ident_comparison *c)
{
    for (size_t k = 0; k < c->n_pairs; k++)
        if (c->pairs[k].measured == c->align.main_measured)
            return (long)k;
    return c->n_pairs > 0 ? 0 : -1;
}
