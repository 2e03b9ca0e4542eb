/*
 * Tests of events, growth, forced check, energy judgement and verdict on
 * constructed inputs (bursts of known oscillations), and of the messages for
 * inputs that cannot support an analysis.
 */
#include <stdio.h>

#include "tests/identify/char_test.h"
#include "tests/support/test_support.h"

#define FS 1024.0
#define A_M 0.085

typedef struct burst {
    double t0, t1;    /* s: rectangular span */
    double amp, g;    /* yaw amplitude at t0 (rad), growth (1/s) */
    double f, eta, xi_deg;
} burst;

typedef struct sig {
    size_t n;
    double *y, *psi, *v, *w;
    unsigned char *reason;
    ident_char_input in;
} sig;

static void sig_free(sig *s)
{
    free(s->y);
    free(s->psi);
    free(s->v);
    free(s->w);
    free(s->reason);
}

/* duration (s) of bursts at speed v (m/s); wheel: rotation frequency (Hz,
 * NAN: no wheel data); a little white noise. */
static void sig_make(sig *s, double duration, const burst *b, size_t nb, double v,
                     double wheel_hz)
{
    memset(s, 0, sizeof *s);
    s->n = (size_t)(duration * FS);
    s->y = malloc(s->n * sizeof(double));
    s->psi = malloc(s->n * sizeof(double));
    s->v = malloc(s->n * sizeof(double));
    s->w = malloc(s->n * sizeof(double));
    s->reason = calloc(s->n, 1);
    ct_rng r = {11};
    for (size_t i = 0; i < s->n; i++) {
        double t = (double)i / FS, y = 0, p = 0;
        for (size_t k = 0; k < nb; k++) {
            if (t < b[k].t0 || t > b[k].t1)
                continue;
            double a = b[k].amp * exp(b[k].g * (t - b[k].t0));
            double th = 2 * M_PI * b[k].f * t;
            p += a * sin(th);
            y += b[k].eta * a * sin(th + b[k].xi_deg * CT_DEG);
        }
        s->psi[i] = p + 1e-6 * ct_gauss(&r);
        s->y[i] = y + 1e-6 * ct_gauss(&r);
        s->v[i] = v;
        s->w[i] = wheel_hz;
    }
    ident_char_input *in = &s->in;
    memset(in, 0, sizeof *in);
    in->n = s->n;
    in->rate_hz = FS;
    in->y_c = s->y;
    in->psi = s->psi;
    in->v = s->v;
    in->reason = s->reason;
    if (isfinite(wheel_hz)) {
        in->n_wheels = 1;
        in->wheel_hz[0] = s->w;
    }
}

static void params(ident_char_params *p)
{
    ident_char_params_init(p);
    model_tyre_params_init(&p->tyre, A_M, 3 * A_M, 0.5 * A_M);
    p->f_dom_hz = 12.0; /* fixed windows: 1/3 s, hop 1/12 s */
}

static int has_reason(const ident_char_event *e, const char *text)
{
    for (size_t k = 0; k < e->n_reasons; k++)
        if (strstr(e->reasons[k], text) != NULL)
            return 1;
    return 0;
}

static int result_has(const ident_char_result *r, const char *text)
{
    for (size_t k = 0; k < r->n_reasons; k++)
        if (strstr(r->reasons[k], text) != NULL)
            return 1;
    return 0;
}

/* Two bursts: a decaying one outside the circle (damped) and a growing one
 * inside (shimmy); the recording is shimmy by precedence. */
static void two_events_and_precedence(void **state)
{
    (void)state;
    const burst b[] = {{1.0, 2.5, 1.5 * CT_DEG, -3.0, 14.0, 0.25, 60.0},
                       {4.0, 6.0, 0.3 * CT_DEG, 1.0, 12.0, 0.45, 220.0}};
    sig s;
    sig_make(&s, 8.0, b, 2, 55.0, NAN);
    ident_char_params p;
    params(&p);
    ident_char_result r;
    ident_char_result_init(&r);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_events, 2);
    const ident_char_event *d = &r.events[0], *g = &r.events[1];
    assert_int_equal(d->verdict, IDENT_VERDICT_DAMPED);
    assert_int_equal(g->verdict, IDENT_VERDICT_SHIMMY);
    assert_int_equal(r.verdict, IDENT_VERDICT_SHIMMY);
    /* spans: within a window of the bursts */
    assert_true(fabs(d->t_start_s - 1.0) < r.window_s && fabs(d->t_end_s - 2.5) < r.window_s);
    assert_true(fabs(g->t_start_s - 4.0) < r.window_s && fabs(g->t_end_s - 6.0) < r.window_s);
    /* exponential bursts: the envelope fit gives g (most windows straddling
     * the burst's abrupt edges are left out by the linear-run rule) */
    assert_true(fabs(d->growth_per_s + 3.0) < 0.03);
    assert_true(fabs(g->growth_per_s - 1.0) < 0.03);
    assert_close(g->damping_ratio, -1.0 / (2 * M_PI * 12.0), 0.02, 0);
    assert_true(g->growth_se_per_s > 0 && g->growth_se_per_s < 0.1);
    assert_close(g->f_hz.median, 12.0, 1e-4, 0);
    assert_close(g->lambda_m.median, 55.0 / 12.0, 1e-4, 0);
    assert_close(g->lambda_over_a.median, 55.0 / 12.0 / A_M, 1e-4, 0);
    assert_close(g->eta_m.median, 0.45, 1e-3, 0);
    assert_close(g->eta_over_a.median, 0.45 / A_M, 1e-3, 0);
    assert_true(fabs(g->xi_deg.median - 220.0) < 0.1);
    assert_true(g->f_hz.min <= g->f_hz.median && g->f_hz.median <= g->f_hz.max);
    assert_true(g->f_hz.se > 0);
    /* energy at the medians: every model, with robustness */
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++)
        assert_int_equal(g->assess[m].model, m);
    assert_true(g->assess[MODEL_TYRE_STRAIGHT_TANGENT].inside);
    assert_true(g->assess[MODEL_TYRE_STRAIGHT_TANGENT].robustness > 0.5);
    /* the reasons carry the deciding numbers */
    assert_true(has_reason(g, "growth +1.0"));
    assert_true(has_reason(g, "> -0.1 1/s threshold: growing or sustained"));
    assert_true(has_reason(g, "inside the straight_tangent W = 0 circle at lambda = 53.9a"));
    assert_true(has_reason(g, "verdict shimmy: decided by the energy test"));
    assert_true(has_reason(d, "<= -0.1 1/s threshold: the oscillation decays"));
    assert_true(has_reason(d, "no wheel-speed data"));
    assert_true(result_has(&r, "the first of shimmy > other > forced > damped > none"));
    /* windows belong to their events */
    for (size_t k = g->first; k <= g->last; k++)
        assert_int_equal(r.windows[k].event, 1);
    ident_char_result_release(&r);
    ident_char_result_release(&r); /* twice is fine */
    sig_free(&s);
}

/* Growing but outside the circle: other; the reference model is settable. */
static void other_and_reference_model(void **state)
{
    (void)state;
    const burst b[] = {{1.0, 3.0, 0.3 * CT_DEG, 0.8, 12.0, 0.25, 60.0}};
    sig s;
    sig_make(&s, 4.0, b, 1, 55.0, NAN);
    ident_char_params p;
    params(&p);
    ident_char_result r;
    ident_char_result_init(&r);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_events, 1);
    assert_int_equal(r.verdict, IDENT_VERDICT_OTHER);
    assert_true(has_reason(&r.events[0], "the energy does not come from the tyres"));
    p.reference = MODEL_TYRE_VON_SCHLIPPE;
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_true(has_reason(&r.events[0], "outside the von_schlippe W = 0 circle"));
    ident_char_result_release(&r);
    sig_free(&s);
}

/* Locked to the wheel's second harmonic: forced, whatever the growth. */
static void forced_second_harmonic(void **state)
{
    (void)state;
    const burst b[] = {{1.0, 4.0, 0.3 * CT_DEG, 0.5, 12.0, 0.45, 220.0}};
    sig s;
    sig_make(&s, 5.0, b, 1, 55.0, 6.05); /* 2 x 6.05 = 12.1 Hz: 0.8 % off */
    ident_char_params p;
    params(&p);
    ident_char_result r;
    ident_char_result_init(&r);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_events, 1);
    const ident_char_event *e = &r.events[0];
    assert_int_equal(e->verdict, IDENT_VERDICT_FORCED);
    assert_int_equal(e->lock_harmonic, 2);
    assert_true(e->lock_fraction > 0.9); /* edge windows may miss */
    assert_true(has_reason(e, "(>= 70 %): locked to the wheel rotation"));
    assert_true(has_reason(e, "verdict forced"));
    /* 3 % off: not locked -> shimmy */
    for (size_t i = 0; i < s.n; i++)
        s.w[i] = 6.2;
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.events[0].verdict, IDENT_VERDICT_SHIMMY);
    assert_true(has_reason(&r.events[0], "not locked to the wheel rotation"));
    /* only one harmonic checked: not locked either */
    for (size_t i = 0; i < s.n; i++)
        s.w[i] = 6.05;
    p.lock_harmonics = 1;
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.events[0].verdict, IDENT_VERDICT_SHIMMY);
    ident_char_result_release(&r);
    sig_free(&s);
}

/* Unusable samples: the windows that hold them are marked with the reason
 * and never give eta or xi; a yaw-only stretch inside an oscillation is
 * spanned by its event, a yaw gap splits it. */
static void unusable_windows_are_marked(void **state)
{
    (void)state;
    const burst b[] = {{0.5, 5.5, 0.5 * CT_DEG, 0.2, 12.0, 0.45, 220.0}};
    sig s;
    sig_make(&s, 6.0, b, 1, 55.0, NAN);
    for (size_t i = (size_t)(3.0 * FS); i < s.n; i++)
        s.reason[i] |= IDENT_CHAR_LATERAL_INVALID;
    ident_char_params p;
    params(&p);
    ident_char_result r;
    ident_char_result_init(&r);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_events, 1);
    assert_true(r.events[0].t_end_s < 3.0);
    size_t marked = 0;
    for (size_t k = 0; k < r.n_windows; k++) {
        const ident_char_window *w = &r.windows[k];
        if (w->t_end_s >= 3.0) {
            assert_false(w->usable);
            assert_true(w->reasons & IDENT_CHAR_LATERAL_INVALID);
            assert_int_equal(w->event, -1);
            /* still fitted, for the table (inside the burst) */
            if (w->t_end_s < 5.4)
                assert_true(isfinite(w->f_hz));
            marked++;
        }
    }
    assert_true(marked > 0);
    assert_true(has_reason(&r.events[0], "samples marked lateral_invalid"));
    assert_true(result_has(&r, "contain unusable samples (lateral_invalid)"));
    char txt[64];
    ident_char_reason_text(IDENT_CHAR_LATERAL_INVALID | IDENT_CHAR_UNRELIABLE, txt,
                           sizeof txt);
    assert_string_equal(txt, "lateral_invalid+unreliable");
    ident_char_reason_text(0, txt, sizeof txt);
    assert_string_equal(txt, "ok");
    /* a NaN sample of y_c (issue 13, a deliberate change): the windows over
     * it are fitted on the yaw alone (f, yaw amplitude; no eta, xi) and the
     * one oscillation stays one event across them (it was split in two) */
    s.y[(size_t)(1.0 * FS)] = NAN;
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    size_t nonfinite = 0;
    for (size_t k = 0; k < r.n_windows; k++)
        if (r.windows[k].reasons & IDENT_CHAR_NONFINITE) {
            nonfinite++;
            assert_true(r.windows[k].yaw_only);
            assert_false(r.windows[k].usable);
            assert_true(isfinite(r.windows[k].f_hz) && isfinite(r.windows[k].amp_psi_rad));
            assert_true(fabs(r.windows[k].f_hz - 12.0) < 0.05);
            assert_true(isnan(r.windows[k].eta_m) && isnan(r.windows[k].xi_deg));
            assert_int_equal(r.windows[k].event, 0);
        }
    assert_true(nonfinite >= 3);
    assert_int_equal(r.n_events, 1);
    assert_true(r.events[0].yaw_only_windows >= 3);
    assert_true(fabs(r.events[0].eta_m.median - 0.45) < 0.01);
    /* a NaN sample of psi: nonfinite, not fitted, and the event splits */
    s.y[(size_t)(1.0 * FS)] = s.y[(size_t)(1.0 * FS) + 1];
    s.psi[(size_t)(1.0 * FS)] = NAN;
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    nonfinite = 0;
    for (size_t k = 0; k < r.n_windows; k++)
        if (r.windows[k].reasons & IDENT_CHAR_NONFINITE) {
            nonfinite++;
            assert_true(isnan(r.windows[k].f_hz));
            assert_false(r.windows[k].yaw_only);
        }
    assert_true(nonfinite >= 3);
    assert_int_equal(r.n_events, 2);
    ident_char_result_release(&r);
    sig_free(&s);
}

/* The event told whole (issue 13): an oscillation that grows to 3 s and
 * then decays, with a short yaw gap at its peak, gives two events, the
 * second marked as the decay of the first; peak yaw and y_c are the
 * motion's largest values over each span, with their times. */
static void decay_of_the_previous_event(void **state)
{
    (void)state;
    const double a0 = 0.2 * CT_DEG, g1 = 1.0, g2 = -1.5, tp = 3.0;
    const double ap = a0 * exp(g1 * (tp - 0.5));
    const burst b[] = {{0.5, tp, a0, g1, 12.0, 0.45, 220.0},
                       {tp + 1e-9, 5.5, ap, g2, 12.0, 0.45, 220.0}};
    sig s;
    sig_make(&s, 6.0, b, 2, 55.0, NAN);
    /* the burst helper restarts the second at its own t0: same phase (sin of
     * 2 pi f t), continuous amplitude at tp */
    for (size_t i = (size_t)(2.98 * FS); i < (size_t)(3.03 * FS); i++) {
        s.psi[i] = NAN;
        s.reason[i] |= IDENT_CHAR_YAW_INVALID;
    }
    ident_char_params p;
    params(&p);
    ident_char_result r;
    ident_char_result_init(&r);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_events, 2);
    assert_int_equal(r.events[0].decay_of, -1);
    assert_int_equal(r.events[1].decay_of, 0);
    assert_true(r.events[1].growth_per_s < p.growth_threshold_per_s);
    assert_true(has_reason(&r.events[1], "the decay of event 1, not a new occurrence"));
    for (size_t e = 0; e < 2; e++) {
        const ident_char_event *ev = &r.events[e];
        double want = 0.0, tw = NAN, wy = 0.0;
        for (size_t i = 0; i < s.n; i++) {
            double t = (double)i / FS;
            if (t < ev->t_start_s - 1e-9 || t > ev->t_end_s + 1.0 / FS || !isfinite(s.psi[i]))
                continue;
            if (fabs(s.psi[i]) > want) {
                want = fabs(s.psi[i]);
                tw = t;
            }
            wy = fmax(wy, fabs(s.y[i]));
        }
        assert_true(fabs(ev->peak_psi_rad - want) <= 1e-12);
        assert_true(fabs(ev->t_peak_psi_s - tw) < 1.5 / FS);
        assert_true(fabs(ev->peak_y_c_m - wy) <= 1e-12);
        /* near the ends next to the peak: within a period of tp */
        assert_true(fabs(ev->t_peak_psi_s - tp) < 0.12);
    }
    /* no gap: one event through the peak, no decay; the peak within the
     * envelope's fall over a quarter period (|sin| = 1 at most 1/48 s from
     * tp: e^(-1/48) = 0.979) */
    sig_free(&s);
    sig_make(&s, 6.0, b, 2, 55.0, NAN);
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_events, 1);
    assert_int_equal(r.events[0].decay_of, -1);
    assert_true(r.events[0].peak_psi_rad <= ap * (1 + 1e-3) &&
                r.events[0].peak_psi_rad >= 0.97 * ap);
    ident_char_result_release(&r);
    sig_free(&s);
}

/* xi near 0 deg: the median is taken on the circle. */
static void xi_median_wraps(void **state)
{
    (void)state;
    const burst b[] = {{0.5, 3.5, 0.5 * CT_DEG, 0.0, 12.0, 0.3, 359.9}};
    sig s;
    sig_make(&s, 4.0, b, 1, 55.0, NAN);
    ct_rng r0 = {5};
    for (size_t i = 0; i < s.n; i++)
        s.y[i] += 2e-4 * ct_gauss(&r0); /* spreads xi over both sides of 0 */
    ident_char_params p;
    params(&p);
    ident_char_result r;
    ident_char_result_init(&r);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_events, 1);
    const ident_char_stat *x = &r.events[0].xi_deg;
    assert_true(x->median >= 0 && x->median < 360);
    assert_true(fabs(remainder(x->median - 359.9, 360)) < 1.0);
    assert_true(x->max - x->min < 20);
    ident_char_result_release(&r);
    sig_free(&s);
}

static void no_event_and_no_usable_window(void **state)
{
    (void)state;
    sig s;
    sig_make(&s, 3.0, NULL, 0, 55.0, NAN);
    ident_char_params p;
    params(&p);
    ident_char_result r;
    ident_char_result_init(&r);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_events, 0);
    assert_int_equal(r.verdict, IDENT_VERDICT_NONE);
    assert_true(result_has(&r, "verdict none: no oscillation above the thresholds"));
    assert_true(result_has(&r, "yaw amplitude >= 0.05 deg"));
    /* no speed in the first half: those windows are unusable */
    for (size_t i = 0; i < s.n / 2; i++)
        s.v[i] = NAN;
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_true(r.n_usable > 0 && r.n_usable < r.n_windows);
    assert_true(result_has(&r, "(no_speed)"));
    /* every sample marked unreliable: no usable window */
    unsigned char *reason = malloc(s.n);
    assert_non_null(reason);
    memset(reason, IDENT_CHAR_UNRELIABLE, s.n);
    ident_char_input in = s.in;
    in.reason = reason;
    assert_int_equal(ident_char_analyse(&in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.n_usable, 0);
    assert_int_equal(r.verdict, IDENT_VERDICT_NONE);
    assert_true(result_has(&r, "(unreliable+no_speed)"));
    assert_true(result_has(&r, "verdict none: no usable window"));
    free(reason);
    /* standing still */
    for (size_t i = 0; i < s.n; i++)
        s.v[i] = 0.5;
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_true(result_has(&r, "(low_speed)"));
    ident_char_result_release(&r);
    sig_free(&s);
}

static void inputs_that_cannot_be_analysed(void **state)
{
    (void)state;
    sig s;
    sig_make(&s, 3.0, NULL, 0, 55.0, NAN);
    ident_char_params p;
    params(&p);
    ident_char_result r;
    ident_char_result_init(&r);
    char err[SHIMMY_ERRLEN];
    ident_char_input in = s.in;
    in.v = NULL;
    assert_int_equal(ident_char_analyse(&in, &p, &r, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "no ground speed"));
    /* a speed signal without one finite sample is no speed either */
    double *nan_v = malloc(s.n * sizeof *nan_v);
    assert_non_null(nan_v);
    for (size_t i = 0; i < s.n; i++)
        nan_v[i] = NAN;
    in.v = nan_v;
    assert_int_equal(ident_char_analyse(&in, &p, &r, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "no ground speed (no finite sample of the speed)"));
    free(nan_v);
    in = s.in;
    in.n = 200; /* 0.2 s < one window of 1/3 s */
    assert_int_equal(ident_char_analyse(&in, &p, &r, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "shorter than one analysis window"));
    assert_int_equal(r.n_windows, 0);
    in = s.in;
    ident_char_params q = p;
    q.tyre.a = NAN;
    assert_int_equal(ident_char_analyse(&in, &q, &r, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "half contact length"));
    q = p;
    q.fit.band_hi_hz = 600;
    assert_int_equal(ident_char_analyse(&in, &q, &r, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "shimmy band 5-600 Hz"));
    q = p;
    q.hop_cycles = 5;
    assert_int_equal(ident_char_analyse(&in, &q, &r, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "hop of 5 cycles"));
    q = p;
    q.lock_fraction = 0;
    assert_int_equal(ident_char_analyse(&in, &q, &r, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "lock fraction"));
    q = p;
    q.window_s = 0.004; /* 4 samples */
    assert_int_equal(ident_char_analyse(&in, &q, &r, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "need at least 8"));
    in.y_c = NULL;
    assert_int_equal(ident_char_analyse(&in, &p, &r, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "no lateral"));
    ident_char_result_release(&r);
    sig_free(&s);
}

/* Windows from the dominant frequency: 4 cycles, hop 1 cycle (defaults). */
static void windows_follow_the_dominant_frequency(void **state)
{
    (void)state;
    const burst b[] = {{0.5, 4.5, 0.5 * CT_DEG, 0.0, 16.0, 0.3, 100.0}};
    sig s;
    sig_make(&s, 5.0, b, 1, 55.0, NAN);
    ident_char_params p;
    params(&p);
    p.f_dom_hz = NAN;
    ident_char_result r;
    ident_char_result_init(&r);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_close(r.f_dom_hz, 16.0, 0.01, 0);
    assert_close(r.window_s, 4.0 / 16.0, 0.02, 0);
    assert_close(r.hop_s, 1.0 / 16.0, 0.02, 0);
    assert_int_equal(r.n_windows, (s.n - r.window_n) / r.hop_n + 1);
    p.window_s = 0.5;
    p.hop_s = 0.25;
    assert_int_equal(ident_char_analyse(&s.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.window_n, 512);
    assert_int_equal(r.hop_n, 256);
    assert_close(r.windows[1].t_start_s, 0.25, 1e-12, 0);
    ident_char_result_release(&r);
    sig_free(&s);
}

int test_identify_char_events(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(two_events_and_precedence),
        cmocka_unit_test(other_and_reference_model),
        cmocka_unit_test(forced_second_harmonic),
        cmocka_unit_test(unusable_windows_are_marked),
        cmocka_unit_test(decay_of_the_previous_event),
        cmocka_unit_test(xi_median_wraps),
        cmocka_unit_test(no_event_and_no_usable_window),
        cmocka_unit_test(inputs_that_cannot_be_analysed),
        cmocka_unit_test(windows_follow_the_dominant_frequency),
    };
    return cmocka_run_group_tests_name("identify_char_events", tests, NULL, NULL);
}
