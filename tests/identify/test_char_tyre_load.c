/*
 * Tests of the characteristics stage and the analysis with a per sample
 * from the strut load (model/tyre_load.h, identify/analysis.h): window mean,
 * event median, sigma and t_p following a, and flight228 end to end against
 * a computed from the generator's exact strut pressure (eq. 5.1 of the
 * truth) within 1 %.
 */
#include <stdio.h>

#include "tests/identify/char_test.h"
#include "tests/identify/motion_fixture.h"
#include "tests/support/test_support.h"

/* The chain written out independently: F_strut -> F_z = F / wheels ->
 * delta = F_z / c_z -> eq. 4.85 with r_a1 = 0.4, r_a2 = 2.25. */
static double hand_a(double f_strut, unsigned wheels, double cz, double r0)
{
    double x = f_strut / wheels / cz / r0;
    return 0.4 * r0 * (x + 2.25 * sqrt(x));
}

/* The characteristics stage with a per sample: on flight228's exact motion,
 * a(t) ramping by 10 % over the record plus a stretch without a. */
static void windows_and_events_use_their_own_a(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    ct_input c;
    assert_int_equal(ct_make(&c, "flight228", 0, NULL), 0);
    size_t n = c.in.n;
    double *a = malloc(n * sizeof *a);
    assert_non_null(a);
    for (size_t i = 0; i < n; i++) {
        double t = c.in.t0_s + (double)i / c.in.rate_hz;
        a[i] = t > 11.0 && t < 11.5 ? NAN : 0.08 + 0.008 * (t - 10.0) / 15.0;
    }
    for (int follows = 1; follows >= 0; follows--) {
        ident_char_params p;
        ident_char_params_init(&p);
        model_tyre_params_init(&p.tyre, 0.085, 3 * 0.085, 0.5 * 0.085);
        p.sigma_follows_a = p.t_p_follows_a = follows;
        p.gate_factor = 0; /* every window fitted: each checked at its own a */
        c.in.a_m = a;
        ident_char_result r;
        ident_char_result_init(&r);
        assert_int_equal(ident_char_analyse(&c.in, &p, &r, err, sizeof err), SHIMMY_OK);
        size_t checked = 0, no_a = 0, yaw_only = 0;
        for (size_t k = 0; k < r.n_windows; k++) {
            const ident_char_window *w = &r.windows[k];
            double s = 0;
            size_t m = 0;
            for (size_t i = w->i0; i < w->i0 + w->n; i++)
                if (isfinite(a[i])) {
                    s += a[i];
                    m++;
                }
            if (m == 0) {
                assert_true(isnan(w->a_m) && (w->reasons & IDENT_CHAR_NO_A) && !w->usable);
                no_a++;
                continue;
            }
            assert_false(w->reasons & IDENT_CHAR_NO_A);
            assert_close(w->a_m, s / (double)m, 1e-12, 0);
            if (!w->fit_ok)
                continue;
            assert_true(w->lambda_over_a == w->lambda_m / w->a_m);
            if (w->yaw_only) { /* lateral invalid: lambda from the yaw, no eta, no W */
                assert_true(isnan(w->eta_m) && isnan(w->w_over_a[MODEL_TYRE_STRAIGHT_TANGENT]));
                yaw_only++;
                continue;
            }
            assert_true(w->eta_over_a == w->eta_m / w->a_m);
            /* W of the straight tangent model at the window's a, sigma and
             * t_p as multiples of it (follows) or fixed in m */
            model_tyre_params tp;
            model_tyre_params_init(&tp, w->a_m, follows ? 3 * w->a_m : 0.255,
                                   follows ? 0.5 * w->a_m : 0.0425);
            model_tyre t;
            assert_int_equal(model_tyre_bind(&t, MODEL_TYRE_STRAIGHT_TANGENT, &tp, err,
                                             sizeof err),
                             SHIMMY_OK);
            double want = model_tyre_energy(&t, w->lambda_m, w->eta_m, w->xi_deg * CT_DEG) /
                          w->a_m;
            assert_close(w->w_over_a[MODEL_TYRE_STRAIGHT_TANGENT], want, 1e-9, 1e-12);
            checked++;
        }
        assert_true(checked + yaw_only > 50 && checked > 30 && no_a > 0);
        assert_true(r.n_events >= 1);
        assert_string_equal(ident_verdict_name(r.verdict), "shimmy");
        for (size_t e = 0; e < r.n_events; e++) {
            const ident_char_event *ev = &r.events[e];
            double wa[512];
            size_t m = 0;
            for (size_t k = ev->first; k <= ev->last && m < 512; k++)
                wa[m++] = r.windows[k].a_m;
            assert_true(ev->a_m == char_median_copy(wa, m));
            assert_true(ev->a_min_m < ev->a_m && ev->a_m < ev->a_max_m);
            /* the energy judgement at the event's a */
            model_tyre_params tp;
            model_tyre_params_init(&tp, ev->a_m, follows ? 3 * ev->a_m : 0.255,
                                   follows ? 0.5 * ev->a_m : 0.0425);
            model_tyre_assessment as[MODEL_TYRE_N_MODELS];
            assert_int_equal(model_tyre_assess(&tp, ev->eta_over_a.median, ev->xi_deg.median,
                                               ev->lambda_over_a.median, &p.box, as, err,
                                               sizeof err),
                             SHIMMY_OK);
            assert_close(ev->assess[MODEL_TYRE_STRAIGHT_TANGENT].w_over_a,
                         as[MODEL_TYRE_STRAIGHT_TANGENT].w_over_a, 1e-9, 1e-12);
        }
        ident_char_result_release(&r);
    }
    free(a);
    ct_free(&c);
}

/* flight228 (seed 0, noise and faults) through ident_analysis_run with the
 * gear file's tyre data and no half_contact_length: every usable window's a
 * within 1 % of the window mean of a computed here from the generator's exact
 * strut pressure (eq. 5.1 with the truth's constants), and about 85 mm on
 * average over 16.0-17.6 s (section 6.1). */
static void flight228_a_from_strut_pressure(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    mfx f;
    assert_int_equal(mfx_make(&f, "flight228", 0, 1), 0);
    f.gear.half_contact_length_m = NAN;
    ident_analysis an;
    ident_analysis_init(&an);
    shimmy_status st = ident_analysis_run(&f.rec, &f.gear, NULL, &an, err, sizeof err);
    if (st != SHIMMY_OK)
        fail_msg("%s", err);
    assert_non_null(an.a_m);
    assert_non_null(strstr(an.a_source, "strut load: strut_pressure channel STRUT_P"));
    const testdata_scenario *s = &f.scn;
    const ident_char_result *r = &an.result;
    double worst = 0, sum = 0;
    size_t checked = 0, in611 = 0;
    for (size_t k = 0; k < r->n_windows; k++) {
        const ident_char_window *w = &r->windows[k];
        if (!w->usable)
            continue;
        double acc = 0;
        for (size_t i = w->i0; i < w->i0 + w->n; i++) {
            double t = an.motion.t_s[i];
            double p = testdata_strut_pressure(&s->strut, testdata_strut_deflection(s, t));
            acc += hand_a(p * s->strut.a0_m2, s->wheels_per_strut, s->tyre_cz_npm,
                          s->tyre_r0_m);
        }
        double want = acc / (double)w->n;
        worst = fmax(worst, fabs(w->a_m / want - 1));
        checked++;
        if (w->t_mid_s >= 16.0 && w->t_mid_s <= 17.6) {
            sum += w->a_m;
            in611++;
        }
    }
    printf("    flight228, a from the strut pressure: %zu usable windows, worst %.3f %% off "
           "the truth; mean a over 16.0-17.6 s %.2f mm (%zu windows)\n",
           checked, 100 * worst, 1e3 * sum / (double)in611, in611);
    assert_true(checked > 100 && in611 > 15);
    assert_true(worst < 0.01);
    assert_close(sum / (double)in611, 0.085, 0.01, 0);
    assert_string_equal(ident_verdict_name(r->verdict), "shimmy");
    const ident_char_event *e = &r->events[0];
    assert_true(e->a_min_m < e->a_max_m);
    assert_true(e->lambda_over_a.median > 50 && e->lambda_over_a.median < 60);
    assert_true(e->eta_over_a.median > 5 && e->eta_over_a.median < 6);
    ident_analysis_release(&an);
    mfx_release(&f);
}

int test_identify_char_tyre_load(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(windows_and_events_use_their_own_a),
        cmocka_unit_test(flight228_a_from_strut_pressure),
    };
    return cmocka_run_group_tests_name("identify/char_tyre_load", tests, NULL, NULL);
}
