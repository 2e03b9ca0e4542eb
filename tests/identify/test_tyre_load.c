/*
 * Tests of a from the strut load (identify.h, section "tyre load"): the
 * chain against hand computation, the characteristics stage with a per
 * sample (window mean, event median, sigma and t_p following a), and
 * flight228 end to end against a computed from the generator's exact strut
 * pressure (eq. 5.1 of the truth) within 1 %.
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

static ident_tyre_load flight228_load(void)
{
    ident_tyre_load L = {.piston_area_m2 = M_PI * 0.075 * 0.075,
                         .wheels = 2,
                         .r0_m = 0.56,
                         .cz_npm = 1.93e6,
                         .r_a1 = IDENT_TYRE_RA1_DEFAULT,
                         .r_a2 = IDENT_TYRE_RA2_DEFAULT,
                         .p0_pa = 30e5,
                         .v0_m3 = 0.45 * M_PI * 0.075 * 0.075,
                         .n_poly = 1.1,
                         .pb_pa = 101325.0};
    return L;
}

/* Round numbers first: p = 10 bar on A0 = 0.01 m^2 is 10 kN on one wheel;
 * c_z = 1 MN/m gives delta = 10 mm; R0 = 0.4 m: delta/R0 = 0.025,
 * sqrt = 0.158113883, a = 0.16 (0.025 + 2.25 x 0.158113883) = 0.0609210 m.
 * Then flight228's tyre: 30.4 bar gauge on a 150 mm piston (53.72 kN), twin
 * wheels (26.86 kN each), c_z = 1.93 MN/m (13.917 mm), R0 = 0.56 m:
 * a = 0.0850210 m; eq. 5.1 at 18 mm deflection: 53.66 kN, a = 0.0849682 m;
 * at full extension (P0 - P_b) A0: a = 0.0828934 m. */
static void chain_against_hand_computation(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    ident_tyre_load L = flight228_load();
    L.piston_area_m2 = 0.01;
    L.wheels = 1;
    L.r0_m = 0.4;
    L.cz_npm = 1e6;
    assert_close(ident_tyre_load_a(&L, 1e4), 0.06092099788303085, 1e-14, 0);

    L = flight228_load();
    assert_close(ident_tyre_load_a(&L, 30.4e5 * L.piston_area_m2), 0.08502098487624983,
                 1e-14, 0);
    double p[6] = {30.4e5, NAN, 0.0, -1e5, 30.4e5, 1e12};
    double a[6];
    size_t bad = 99;
    assert_int_equal(ident_tyre_load_series(&L, p, NULL, 6, a, &bad, err, sizeof err),
                     SHIMMY_OK);
    assert_close(a[0], 0.08502098487624983, 1e-14, 0);
    assert_true(a[4] == a[0]);
    assert_true(isnan(a[1]));           /* missing pressure */
    assert_true(isnan(a[2]) && isnan(a[3])); /* no load: no contact patch */
    assert_true(isnan(a[5]));           /* delta >= 2 R0 */
    assert_int_equal(bad, 3);

    double s[5] = {0.018, 0.0, -0.0004, NAN, 0.45};
    assert_int_equal(ident_tyre_load_series(&L, NULL, s, 5, a, &bad, err, sizeof err),
                     SHIMMY_OK);
    assert_close(a[0], 0.0849681971508772, 1e-14, 0);
    assert_close(a[1], 0.08289335826017329, 1e-14, 0);
    assert_true(a[2] == a[1]);          /* below full extension: taken as 0 */
    assert_true(isnan(a[3]) && isnan(a[4])); /* missing; A0 s = V0 */
    assert_int_equal(bad, 1);
    /* and the hand chain agrees with the formulas of the thesis used inside */
    double f51;
    assert_int_equal(ident_strut_force(L.p0_pa, L.pb_pa, L.piston_area_m2, L.v0_m3, 0.018,
                                       L.n_poly, &f51, err, sizeof err),
                     SHIMMY_OK);
    assert_close(a[0], hand_a(f51, 2, 1.93e6, 0.56), 1e-14, 0);
}

static void chain_errors(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    double x = 1e6, a;
    static const struct {
        int field;
        double value;
        const char *message;
    } cases[] = {
        {0, 0.0, "tyre load: piston area A0 = 0 m^2: must be > 0"},
        {1, 0.0, "tyre load: wheels per strut = 0: must be >= 1"},
        {2, -0.5, "tyre load: unloaded radius R0 = -0.5 m: must be > 0"},
        {3, NAN, "tyre load: vertical stiffness c_z = nan N/m: must be > 0"},
        {4, 0.0, "tyre load: eq. 4.85 r_a1 = 0, r_a2 = 2.25: must be > 0"},
        {5, NAN, "from the strut deflection: eq. 5.1 needs P0 > 0 and V0 > 0 (P0 = nan"},
        {6, 2.5, "tyre load: eq. 5.1 polytropic exponent n = 2.5: must be in [1, 2]"},
        {7, -1.0, "tyre load: eq. 5.1 ambient pressure P_b = -1 Pa: must be >= 0"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ident_tyre_load L = flight228_load();
        double *f[] = {&L.piston_area_m2, NULL, &L.r0_m, &L.cz_npm, &L.r_a1, &L.p0_pa,
                       &L.n_poly, &L.pb_pa};
        if (cases[i].field == 1)
            L.wheels = 0;
        else
            *f[cases[i].field] = cases[i].value;
        shimmy_status st = ident_tyre_load_series(&L, NULL, &x, 1, &a, NULL, err, sizeof err);
        if (st != SHIMMY_ERR_INVALID || strstr(err, cases[i].message) == NULL)
            fail_msg("case %zu: status %d, '%s', expected '%s'", i, (int)st, err,
                     cases[i].message);
    }
    ident_tyre_load L = flight228_load();
    assert_int_equal(ident_tyre_load_series(&L, NULL, NULL, 1, &a, NULL, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "neither a strut pressure nor a strut deflection"));
    /* the pressure alone needs no eq. 5.1 constants */
    L.p0_pa = L.v0_m3 = L.n_poly = NAN;
    assert_int_equal(ident_tyre_load_series(&L, &x, NULL, 1, &a, NULL, err, sizeof err),
                     SHIMMY_OK);
}

static void load_data_from_gear(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    ingest_gear g;
    ingest_gear_init(&g);
    ident_tyre_load L;
    assert_int_equal(ident_tyre_load_from_gear(&g, &L), 0);
    assert_non_null(ingest_gear_add_channel(&g, "P", INGEST_ROLE_STRUT_PRESSURE, err,
                                            sizeof err));
    assert_non_null(ingest_gear_add_channel(&g, "S", INGEST_ROLE_STRUT_DEFLECTION, err,
                                            sizeof err));
    g.piston_area_m2 = 0.01;
    g.unloaded_radius_m = 0.5;
    assert_int_equal(ident_tyre_load_from_gear(&g, &L), 0); /* no c_z */
    g.vertical_stiffness_npm = 2e6;
    assert_int_equal(ident_tyre_load_from_gear(&g, &L), IDENT_TYRE_LOAD_PRESSURE);
    assert_true(L.pb_pa == IDENT_AMBIENT_PRESSURE_DEFAULT && L.wheels == 1);
    assert_true(L.r_a1 == 0.4 && L.r_a2 == 2.25);
    g.precharge_pressure_pa = 3e6;
    g.initial_gas_volume_m3 = 0.008;
    g.polytropic_exponent = 1.1;
    g.ambient_pressure_pa = 9e4;
    g.wheels_per_strut = 2;
    assert_int_equal(ident_tyre_load_from_gear(&g, &L),
                     IDENT_TYRE_LOAD_PRESSURE | IDENT_TYRE_LOAD_DEFLECTION);
    assert_true(L.pb_pa == 9e4 && L.wheels == 2 && L.p0_pa == 3e6);
    ingest_gear_release(&g);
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
        ident_tyre_params_init(&p.tyre, 0.085, 3 * 0.085, 0.5 * 0.085);
        p.sigma_follows_a = p.t_p_follows_a = follows;
        c.in.a_m = a;
        ident_char_result r;
        ident_char_result_init(&r);
        assert_int_equal(ident_char_analyse(&c.in, &p, &r, err, sizeof err), SHIMMY_OK);
        size_t checked = 0, no_a = 0;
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
            assert_true(w->eta_over_a == w->eta_m / w->a_m);
            /* W of the straight tangent model at the window's a, sigma and
             * t_p as multiples of it (follows) or fixed in m */
            ident_tyre_params tp;
            ident_tyre_params_init(&tp, w->a_m, follows ? 3 * w->a_m : 0.255,
                                   follows ? 0.5 * w->a_m : 0.0425);
            ident_tyre t;
            assert_int_equal(ident_tyre_bind(&t, IDENT_TYRE_STRAIGHT_TANGENT, &tp, err,
                                             sizeof err),
                             SHIMMY_OK);
            double want = ident_tyre_energy(&t, w->lambda_m, w->eta_m, w->xi_deg * CT_DEG) /
                          w->a_m;
            assert_close(w->w_over_a[IDENT_TYRE_STRAIGHT_TANGENT], want, 1e-9, 1e-12);
            checked++;
        }
        assert_true(checked > 50 && no_a > 0);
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
            ident_tyre_params tp;
            ident_tyre_params_init(&tp, ev->a_m, follows ? 3 * ev->a_m : 0.255,
                                   follows ? 0.5 * ev->a_m : 0.0425);
            ident_tyre_assessment as[IDENT_TYRE_N_MODELS];
            assert_int_equal(ident_tyre_assess(&tp, ev->eta_over_a.median, ev->xi_deg.median,
                                               ev->lambda_over_a.median, &p.box, as, err,
                                               sizeof err),
                             SHIMMY_OK);
            assert_close(ev->assess[IDENT_TYRE_STRAIGHT_TANGENT].w_over_a,
                         as[IDENT_TYRE_STRAIGHT_TANGENT].w_over_a, 1e-9, 1e-12);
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

int test_identify_tyre_load(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(chain_against_hand_computation),
        cmocka_unit_test(chain_errors),
        cmocka_unit_test(load_data_from_gear),
        cmocka_unit_test(windows_and_events_use_their_own_a),
        cmocka_unit_test(flight228_a_from_strut_pressure),
    };
    return cmocka_run_group_tests_name("identify/tyre_load", tests, NULL, NULL);
}
