/*
 * Tests of a from the strut load (model/tyre_load.h): the chain against hand
 * computation, its errors, and the tyre-load data of a gear file. The
 * characteristics and the analysis with a per sample:
 * tests/identify/test_char_tyre_load.c.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/tyre_load.h"
#include "tests/support/test_support.h"

/* The chain written out independently: F_strut -> F_z = F / wheels ->
 * delta = F_z / c_z -> eq. 4.85 with r_a1 = 0.4, r_a2 = 2.25. */
static double hand_a(double f_strut, unsigned wheels, double cz, double r0)
{
    double x = f_strut / wheels / cz / r0;
    return 0.4 * r0 * (x + 2.25 * sqrt(x));
}

static model_tyre_load flight228_load(void)
{
    model_tyre_load L = {.piston_area_m2 = M_PI * 0.075 * 0.075,
                         .wheels = 2,
                         .r0_m = 0.56,
                         .cz_npm = 1.93e6,
                         .r_a1 = MODEL_TYRE_RA1_DEFAULT,
                         .r_a2 = MODEL_TYRE_RA2_DEFAULT,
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
    model_tyre_load L = flight228_load();
    L.piston_area_m2 = 0.01;
    L.wheels = 1;
    L.r0_m = 0.4;
    L.cz_npm = 1e6;
    assert_close(model_tyre_load_a(&L, 1e4), 0.06092099788303085, 1e-14, 0);

    L = flight228_load();
    assert_close(model_tyre_load_a(&L, 30.4e5 * L.piston_area_m2), 0.08502098487624983,
                 1e-14, 0);
    double p[6] = {30.4e5, NAN, 0.0, -1e5, 30.4e5, 1e12};
    double a[6];
    size_t bad = 99;
    assert_int_equal(model_tyre_load_series(&L, p, NULL, 6, a, &bad, err, sizeof err),
                     SHIMMY_OK);
    assert_close(a[0], 0.08502098487624983, 1e-14, 0);
    assert_true(a[4] == a[0]);
    assert_true(isnan(a[1]));           /* missing pressure */
    assert_true(isnan(a[2]) && isnan(a[3])); /* no load: no contact patch */
    assert_true(isnan(a[5]));           /* delta >= 2 R0 */
    assert_int_equal(bad, 3);

    double s[5] = {0.018, 0.0, -0.0004, NAN, 0.45};
    assert_int_equal(model_tyre_load_series(&L, NULL, s, 5, a, &bad, err, sizeof err),
                     SHIMMY_OK);
    assert_close(a[0], 0.0849681971508772, 1e-14, 0);
    assert_close(a[1], 0.08289335826017329, 1e-14, 0);
    assert_true(a[2] == a[1]);          /* below full extension: taken as 0 */
    assert_true(isnan(a[3]) && isnan(a[4])); /* missing; A0 s = V0 */
    assert_int_equal(bad, 1);
    /* and the hand chain agrees with the formulas of the thesis used inside */
    double f51;
    assert_int_equal(model_strut_force(L.p0_pa, L.pb_pa, L.piston_area_m2, L.v0_m3, 0.018,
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
        model_tyre_load L = flight228_load();
        double *f[] = {&L.piston_area_m2, NULL, &L.r0_m, &L.cz_npm, &L.r_a1, &L.p0_pa,
                       &L.n_poly, &L.pb_pa};
        if (cases[i].field == 1)
            L.wheels = 0;
        else
            *f[cases[i].field] = cases[i].value;
        shimmy_status st = model_tyre_load_series(&L, NULL, &x, 1, &a, NULL, err, sizeof err);
        if (st != SHIMMY_ERR_INVALID || strstr(err, cases[i].message) == NULL)
            fail_msg("case %zu: status %d, '%s', expected '%s'", i, (int)st, err,
                     cases[i].message);
    }
    model_tyre_load L = flight228_load();
    assert_int_equal(model_tyre_load_series(&L, NULL, NULL, 1, &a, NULL, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "neither a strut pressure nor a strut deflection"));
    /* the pressure alone needs no eq. 5.1 constants */
    L.p0_pa = L.v0_m3 = L.n_poly = NAN;
    assert_int_equal(model_tyre_load_series(&L, &x, NULL, 1, &a, NULL, err, sizeof err),
                     SHIMMY_OK);
}

static void load_data_from_gear(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    ingest_gear g;
    ingest_gear_init(&g);
    model_tyre_load L;
    assert_int_equal(model_tyre_load_from_gear(&g, &L), 0);
    assert_non_null(ingest_gear_add_channel(&g, "P", INGEST_ROLE_STRUT_PRESSURE, err,
                                            sizeof err));
    assert_non_null(ingest_gear_add_channel(&g, "S", INGEST_ROLE_STRUT_DEFLECTION, err,
                                            sizeof err));
    g.piston_area_m2 = 0.01;
    g.unloaded_radius_m = 0.5;
    assert_int_equal(model_tyre_load_from_gear(&g, &L), 0); /* no c_z */
    g.vertical_stiffness_npm = 2e6;
    assert_int_equal(model_tyre_load_from_gear(&g, &L), MODEL_TYRE_LOAD_PRESSURE);
    assert_true(L.pb_pa == MODEL_AMBIENT_PRESSURE_DEFAULT && L.wheels == 1);
    assert_true(L.r_a1 == 0.4 && L.r_a2 == 2.25);
    g.precharge_pressure_pa = 3e6;
    g.initial_gas_volume_m3 = 0.008;
    g.polytropic_exponent = 1.1;
    g.ambient_pressure_pa = 9e4;
    g.wheels_per_strut = 2;
    assert_int_equal(model_tyre_load_from_gear(&g, &L),
                     MODEL_TYRE_LOAD_PRESSURE | MODEL_TYRE_LOAD_DEFLECTION);
    assert_true(L.pb_pa == 9e4 && L.wheels == 2 && L.p0_pa == 3e6);
    ingest_gear_release(&g);
}

int test_model_tyre_load(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(chain_against_hand_computation),
        cmocka_unit_test(chain_errors),
        cmocka_unit_test(load_data_from_gear),
    };
    return cmocka_run_group_tests_name("model/tyre_load", tests, NULL, NULL);
}
