/*
 * Accuracy and verdict of the characteristics stage on every synthetic
 * scenario, over 20 seeds each, at array level: the exact y_c, psi, V and
 * wheel speeds of the scenario (testdata.h, truth by construction) plus the
 * noise and faults of char_test.h. Targets (issue): in the interior of the
 * event |f - f(t_mid)| < 1 %, |lambda - V/f| < 2 %, |eta - eta| < 5 %,
 * |xi - xi| < 3 deg; the event's growth within 25 % (0.1 1/s when the truth
 * is 0) and of the right sign; the verdict equals the scenario's.
 * SHIMMY_CHAR_REPORT=1 prints the worst errors per scenario.
 */
#include <stdio.h>

#include "tests/identify/char_test.h"
#include "tests/support/test_support.h"

#define N_SEEDS 20

typedef struct worst {
    double f, lambda, eta, xi, growth, window_growth;
    size_t windows;
} worst;

static int report(void)
{
    const char *e = getenv("SHIMMY_CHAR_REPORT");
    return e != NULL && e[0] == '1';
}

/* The windows entirely inside the event's interior (and before a clip)
 * where the true yaw amplitude is at least twice the presence threshold. */
static int interior(const testdata_scenario *s, const ident_char_window *w, double amp_min)
{
    const testdata_window *win = &s->event.yaw.win;
    double t1 = win->t_out_s;
    if (s->clip.present && s->faults)
        t1 = fmin(t1, s->clip.t_s);
    testdata_kin a0, a1;
    testdata_wave_envelope(&s->event.yaw, w->t_start_s, &a0);
    testdata_wave_envelope(&s->event.yaw, w->t_end_s, &a1);
    return w->t_start_s >= win->t_in_s && w->t_end_s <= t1 && a0.v >= 2 * amp_min &&
           a1.v >= 2 * amp_min;
}

static void check_seed(const char *name, uint64_t seed, worst *wo)
{
    ct_input c;
    ct_noise nz;
    ct_noise_default(&nz);
    assert_int_equal(ct_make(&c, name, seed, &nz), 0);
    const testdata_scenario *s = &c.scn;
    ident_char_params p;
    ct_params(s, &p);
    ident_char_result r;
    ident_char_result_init(&r);
    char err[SHIMMY_ERRLEN];
    shimmy_status st = ident_char_analyse(&c.in, &p, &r, err, sizeof err);
    if (st)
        print_error("%s seed %llu: %s\n", name, (unsigned long long)seed, err);
    assert_int_equal(st, SHIMMY_OK);
    if (strcmp(ident_verdict_name(r.verdict), s->expected_verdict) != 0) {
        print_error("%s seed %llu: verdict %s, expected %s\n", name,
                    (unsigned long long)seed, ident_verdict_name(r.verdict),
                    s->expected_verdict);
        for (size_t i = 0; i < r.n_events; i++)
            for (size_t k = 0; k < r.events[i].n_reasons; k++)
                print_error("  event %zu: %s\n", i + 1, r.events[i].reasons[k]);
        for (size_t k = 0; k < r.n_reasons; k++)
            print_error("  %s\n", r.reasons[k]);
    }
    assert_string_equal(ident_verdict_name(r.verdict), s->expected_verdict);
    if (!s->event.present) {
        assert_int_equal(r.n_events, 0);
        /* margin: the noise stays well below the presence threshold */
        assert_true(isnan(r.max_amp_psi_quiet_rad) ||
                    r.max_amp_psi_quiet_rad < 0.3 * p.min_amp_psi_rad);
        if (isfinite(r.max_amp_psi_quiet_rad))
            wo->xi = fmax(wo->xi, r.max_amp_psi_quiet_rad / CT_DEG);
        ident_char_result_release(&r);
        ct_free(&c);
        return;
    }
    /* the main event: the one with the most interior windows */
    size_t best = 0, best_n = 0;
    for (size_t i = 0; i < r.n_events; i++) {
        size_t n = 0;
        for (size_t k = r.events[i].first; k <= r.events[i].last; k++)
            n += interior(s, &r.windows[k], p.min_amp_psi_rad);
        if (n > best_n) {
            best_n = n;
            best = i;
        }
    }
    assert_true(best_n >= 3);
    const ident_char_event *e = &r.events[best];
    for (size_t k = 0; k < r.n_windows; k++) {
        const ident_char_window *w = &r.windows[k];
        if (!interior(s, w, p.min_amp_psi_rad))
            continue;
        /* every interior window is part of the event */
        assert_true(w->usable && w->present);
        double ft = testdata_event_frequency(s, w->t_mid_s);
        double lt = testdata_event_wavelength(s, w->t_mid_s);
        double ef = fabs(w->f_hz / ft - 1), el = fabs(w->lambda_m / lt - 1),
               ee = fabs(w->eta_m / s->event.eta_m - 1);
        double ex = fabs(remainder(w->xi_deg - s->event.xi_deg, 360.0));
        wo->f = fmax(wo->f, ef);
        wo->lambda = fmax(wo->lambda, el);
        wo->eta = fmax(wo->eta, ee);
        wo->xi = fmax(wo->xi, ex);
        double g = s->event.yaw.growth_per_s;
        wo->window_growth = fmax(wo->window_growth, fabs(w->growth_per_s - g));
        wo->windows++;
        if (ef >= 0.01 || el >= 0.02 || ee >= 0.05 || ex >= 3)
            print_error("%s seed %llu t %.3f: f %.4f/%.4f lambda %.4f/%.4f eta %.4f/%.4f "
                        "xi %.2f/%.2f\n",
                        name, (unsigned long long)seed, w->t_mid_s, w->f_hz, ft,
                        w->lambda_m, lt, w->eta_m, s->event.eta_m, w->xi_deg,
                        s->event.xi_deg);
        assert_true(ef < 0.01);
        assert_true(el < 0.02);
        assert_true(ee < 0.05);
        assert_true(ex < 3);
    }
    double g = s->event.yaw.growth_per_s;
    double eg = fabs(e->growth_per_s - g);
    double tol = g != 0 ? 0.25 * fabs(g) : 0.1;
    wo->growth = fmax(wo->growth, g != 0 ? eg / fabs(g) : eg);
    if (eg >= tol)
        print_error("%s seed %llu: growth %.4f, true %.4f (fit %.2f-%.2f s)\n", name,
                    (unsigned long long)seed, e->growth_per_s, g, e->growth_t0_s,
                    e->growth_t1_s);
    assert_true(eg < tol);
    if (g != 0)
        assert_true(e->growth_per_s * g > 0);
    ident_char_result_release(&r);
    ct_free(&c);
}

static void run_scenario(const char *name)
{
    worst wo = {0};
    for (uint64_t seed = 1; seed <= N_SEEDS; seed++)
        check_seed(name, seed, &wo);
    if (report()) {
        if (strcmp(name, "quiet") == 0)
            printf("  %-10s %d seeds: verdict none; largest yaw amplitude %.4f deg\n", name,
                   N_SEEDS, wo.xi);
        else
            printf("  %-10s %d seeds, %zu interior windows: worst |df|/f %.3f %%, "
                   "|dlambda|/lambda %.3f %%, |deta|/eta %.3f %%, |dxi| %.3f deg, event "
                   "growth %.3g %%%s, window growth %.3f 1/s\n",
                   name, N_SEEDS, wo.windows, 100 * wo.f, 100 * wo.lambda, 100 * wo.eta,
                   wo.xi, strcmp(name, "forced") == 0 ? wo.growth : 100 * wo.growth,
                   strcmp(name, "forced") == 0 ? " (1/s, absolute)" : "", wo.window_growth);
    }
}

/* Thesis section 6.1 (figure 6.11) on the nominal flight228 (seed 0): the
 * event starts near 16 s, f 12.2-13.5 Hz, lambda 4.2-4.7 m, 50a-60a,
 * eta 5a-6a, xi 215-235 deg, inside every model's circle, shimmy; the
 * windows after the lateral channel clips at 18 s are marked, not used. */
static void flight228_figure_6_11(void **state)
{
    (void)state;
    ct_input c;
    ct_noise nz;
    ct_noise_default(&nz);
    assert_int_equal(ct_make(&c, "flight228", 0, &nz), 0);
    ident_char_params p;
    ct_params(&c.scn, &p);
    ident_char_result r;
    ident_char_result_init(&r);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_char_analyse(&c.in, &p, &r, err, sizeof err), SHIMMY_OK);
    assert_int_equal(r.verdict, IDENT_VERDICT_SHIMMY);
    assert_int_equal(r.n_events, 1);
    const ident_char_event *e = &r.events[0];
    if (report())
        printf("  flight228 seed 0: event %.2f-%.2f s, f %.2f (%.2f-%.2f) Hz, lambda %.2f "
               "(%.2f-%.2f) m = %.1fa, eta %.2fa, xi %.1f deg, growth %.3f 1/s (true "
               "%.3f)\n",
               e->t_start_s, e->t_end_s, e->f_hz.median, e->f_hz.min, e->f_hz.max,
               e->lambda_m.median, e->lambda_m.min, e->lambda_m.max,
               e->lambda_over_a.median, e->eta_over_a.median, e->xi_deg.median,
               e->growth_per_s, c.scn.event.yaw.growth_per_s);
    assert_true(e->t_start_s > 15.3 && e->t_start_s < 16.2);
    assert_true(e->t_end_s <= 18.0);
    assert_true(e->f_hz.min > 12.1 && e->f_hz.max < 13.6);
    assert_true(e->f_hz.median > 12.2 && e->f_hz.median < 13.5);
    assert_true(e->lambda_m.median > 4.2 && e->lambda_m.median < 4.7);
    assert_true(e->lambda_over_a.median > 50 && e->lambda_over_a.median < 60);
    assert_true(e->eta_over_a.median > 5 && e->eta_over_a.median < 6);
    assert_true(e->xi_deg.median > 215 && e->xi_deg.median < 235);
    for (int m = 0; m < MODEL_TYRE_N_MODELS; m++)
        assert_true(e->assess[m].inside);
    size_t marked = 0;
    for (size_t k = 0; k < r.n_windows; k++) {
        const ident_char_window *w = &r.windows[k];
        if (w->t_end_s >= c.scn.clip.t_s) {
            assert_false(w->usable);
            assert_true(w->reasons & IDENT_CHAR_LATERAL_INVALID);
            assert_int_equal(w->event, -1);
            marked++;
        }
    }
    assert_true(marked > 50);
    ident_char_result_release(&r);
    ct_free(&c);
}

static void scenario_flight228(void **state) { (void)state; run_scenario("flight228"); }
static void scenario_shimmy(void **state) { (void)state; run_scenario("shimmy"); }
static void scenario_roll(void **state) { (void)state; run_scenario("roll"); }
static void scenario_damped(void **state) { (void)state; run_scenario("damped"); }
static void scenario_forced(void **state) { (void)state; run_scenario("forced"); }
static void scenario_quiet(void **state) { (void)state; run_scenario("quiet"); }

int test_identify_char_scenarios(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(flight228_figure_6_11),
        cmocka_unit_test(scenario_flight228), cmocka_unit_test(scenario_shimmy),
        cmocka_unit_test(scenario_roll),      cmocka_unit_test(scenario_damped),
        cmocka_unit_test(scenario_forced),    cmocka_unit_test(scenario_quiet),
    };
    return cmocka_run_group_tests_name("identify_char_scenarios", tests, NULL, NULL);
}
