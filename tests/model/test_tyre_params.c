/*
 * Tests of the tyre-parameter formulas of thesis section 4.6 and the strut
 * force of section 5.1, against values computed by hand from the formulas
 * (each computation is written out next to its check).
 */
#include <math.h>
#include <string.h>

#include "model/tyre_params.h"
#include "tests/support/test_support.h"

/* A tyre of R0 = 0.5 m, width w_t = 0.3 m, p = 1.0 MPa, rated p_r = 1.2 MPa. */
#define R0 0.5
#define WT 0.3
#define P 1.0e6
#define PR 1.2e6

static void contact_length(void **state)
{
    (void)state;
    double a;
    /* eq. 4.83, delta = 0.05 m: x = delta/(2 R0) = 0.05;
     * a = 1.7 * 0.5 * sqrt(0.05 - 0.0025) = 0.85 * sqrt(0.0475)
     *   = 0.85 * 0.217944947 = 0.185253205 m */
    assert_int_equal(model_tyre_half_contact_sh(R0, 0.05, &a, NULL, 0), SHIMMY_OK);
    assert_close(a, 0.185253205, 1e-8, 0);
    /* eq. 4.85, r_a1 = 0.4, r_a2 = 2.25, delta/R0 = 0.1:
     * a = 0.4 * 0.5 * (0.1 + 2.25 * sqrt(0.1)) = 0.2 * (0.1 + 0.711512474)
     *   = 0.162302495 m */
    assert_int_equal(model_tyre_half_contact(R0, 0.05, MODEL_TYRE_RA1_DEFAULT,
                                             MODEL_TYRE_RA2_DEFAULT, &a, NULL, 0),
                     SHIMMY_OK);
    assert_close(a, 0.162302495, 1e-8, 0);
    assert_int_equal(model_tyre_half_contact(R0, 0.0, 0.4, 2.25, &a, NULL, 0), SHIMMY_OK);
    assert_true(a == 0.0);
    /* t_p = 0.8 a (Smiley and Horne): 0.8 * 0.1 = 0.08 */
    assert_close(model_tyre_pneumatic_trail(0.1, MODEL_TYRE_TRAIL_FACTOR_DEFAULT), 0.08, 1e-15, 0);
}

static void cornering_and_lateral_stiffness(void **state)
{
    (void)state;
    double c;
    /* eq. 4.86: 57 w_t^2 (p + 0.44 p_r) = 57 * 0.09 * 1.528e6 = 7.83864e6 N;
     * delta = 0.05 m, x = 0.05 <= 0.0875: f = 1.2*0.05 - 8.8*0.0025 = 0.038,
     *   C_fa = 297868.32 N/rad;
     * delta = 0.1 m, x = 0.1: f = 0.0674 - 0.34*0.1 = 0.0334, C_fa = 261810.576 */
    assert_int_equal(model_tyre_cornering_stiffness(WT, P, PR, R0, 0.05, &c, NULL, 0), SHIMMY_OK);
    assert_close(c, 297868.32, 1e-10, 0);
    assert_int_equal(model_tyre_cornering_stiffness(WT, P, PR, R0, 0.1, &c, NULL, 0), SHIMMY_OK);
    assert_close(c, 261810.576, 1e-10, 0);
    /* eq. 4.91, delta = 0.05 m: 2 * 0.3 * (1e6 + 0.24 * 1.2e6) * (1 - 0.7 * 0.05 / 0.3)
     *   = 0.6 * 1.288e6 * 0.883333... = 682640 N/m */
    assert_int_equal(model_tyre_lateral_stiffness(WT, P, PR, 0.05, &c, NULL, 0), SHIMMY_OK);
    assert_close(c, 682640.0, 1e-12, 0);
}

static void relaxation_length(void **state)
{
    (void)state;
    double s;
    /* eq. 4.88: w_t (2.8 - 0.8 p/p_r) = 0.3 * (2.8 - 0.666667) = 0.64 m;
     *   x = 0.05 (<= 0.053): f = 11 * 0.05 = 0.55, sigma = 0.352 m
     *   x = 0.06 (0.053..0.068): f = 64*0.06 - 500*0.0036 - 1.4045 = 0.6355,
     *     sigma = 0.40672 m
     *   x = 0.1 (>= 0.068): f = 0.9075 - 0.4 = 0.5075, sigma = 0.3248 m */
    assert_int_equal(model_tyre_relaxation_sh(WT, P, PR, R0, 0.05, &s, NULL, 0), SHIMMY_OK);
    assert_close(s, 0.352, 1e-12, 0);
    assert_int_equal(model_tyre_relaxation_sh(WT, P, PR, R0, 0.06, &s, NULL, 0), SHIMMY_OK);
    assert_close(s, 0.40672, 1e-12, 0);
    assert_int_equal(model_tyre_relaxation_sh(WT, P, PR, R0, 0.1, &s, NULL, 0), SHIMMY_OK);
    assert_close(s, 0.3248, 1e-12, 0);
    /* the three ranges join continuously (0.583 at 0.053, 0.6355 at 0.068) */
    double lo, hi;
    assert_int_equal(model_tyre_relaxation_sh(WT, P, PR, R0, 0.053 * 2 * R0 * (1 - 1e-9), &lo, NULL, 0), 0);
    assert_int_equal(model_tyre_relaxation_sh(WT, P, PR, R0, 0.053 * 2 * R0 * (1 + 1e-9), &hi, NULL, 0), 0);
    assert_close(lo, hi, 1e-6, 0);
    /* eq. 4.89: R0 = 0.5, delta/delta_max = 0.25: 3.106 * 0.5 * 25^0.624
     *   = 1.553 * exp(0.624 * ln 25) = 1.553 * 7.452716 = 11.574068 m (as
     *   printed in the thesis; figure 4.37 calls it too large) */
    assert_int_equal(model_tyre_relaxation_alsobrook(R0, 0.05, 0.2, &s, NULL, 0), SHIMMY_OK);
    assert_close(s, 11.574068, 1e-7, 0);
    /* eq. 4.90: C_fa / c_v - a = 3e5 / 1e6 - 0.1 = 0.2 m */
    assert_int_equal(model_tyre_relaxation_string(3e5, 1e6, 0.1, &s, NULL, 0), SHIMMY_OK);
    assert_close(s, 0.2, 1e-14, 0);
}

static void strut_force(void **state)
{
    (void)state;
    double f;
    /* eq. 5.1: P0 = 1.5 MPa, P_b = 101325 Pa, A0 = 0.02 m^2, V0 = 0.01 m^3,
     * dl = 0.25 m, n = 1.1: V0 - A0 dl = 0.005, ratio 2, 2^1.1 = 2.143547;
     * F = 30000 * 2.143547 - 2026.5 = 62279.908 N */
    assert_int_equal(model_strut_force(1.5e6, 101325, 0.02, 0.01, 0.25, 1.1, &f, NULL, 0),
                     SHIMMY_OK);
    assert_close(f, 62279.908, 1e-8, 0);
    /* fully extended: F = (P0 - P_b) A0 = 1398675 * 0.02 = 27973.5 N */
    assert_int_equal(model_strut_force(1.5e6, 101325, 0.02, 0.01, 0.0, 1.4, &f, NULL, 0), 0);
    assert_close(f, 27973.5, 1e-12, 0);
    /* pressure times piston area: (3e6 - 101325) * 0.02 = 57973.5 N */
    assert_int_equal(model_strut_force_pressure(3e6, 101325, 0.02, &f, NULL, 0), SHIMMY_OK);
    assert_close(f, 57973.5, 1e-12, 0);
}

static void bad_inputs_are_named(void **state)
{
    (void)state;
    char err[SHIMMY_ERRLEN];
    double x;
    assert_int_equal(model_tyre_half_contact_sh(R0, 1.2, &x, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "eq. 4.83: delta = 1.2 m is not below the tyre diameter"));
    assert_int_equal(model_tyre_half_contact(-1, 0.05, 0.4, 2.25, &x, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "R0 (unloaded radius, m) = -1: must be > 0"));
    /* beyond the formula's range the stiffness would be negative */
    assert_int_equal(model_tyre_cornering_stiffness(WT, P, PR, R0, 0.25, &x, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "eq. 4.86: C_f,alpha = "));
    assert_int_equal(model_tyre_relaxation_sh(WT, 0, PR, R0, 0.05, &x, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "p (inflation pressure, Pa) = 0"));
    assert_int_equal(model_tyre_relaxation_alsobrook(R0, 0.3, 0.2, &x, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "exceeds delta_max"));
    assert_int_equal(model_tyre_relaxation_string(3e5, 1e6, 0.5, &x, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "eq. 4.90: sigma = -0.2 is not positive"));
    assert_int_equal(model_tyre_lateral_stiffness(WT, P, PR, 0.5, &x, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_int_equal(model_strut_force(1.5e6, 101325, 0.02, 0.01, 0.5, 1.1, &x, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "compresses the air volume"));
    assert_int_equal(model_strut_force(1.5e6, 101325, 0.02, 0.01, 0.1, 3, &x, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "polytropic coefficient n = 3"));
    assert_int_equal(model_strut_force_pressure(NAN, 0, 0.02, &x, err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "p (strut pressure, Pa) = nan"));
}

int test_model_tyre_params(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(contact_length),
        cmocka_unit_test(cornering_and_lateral_stiffness),
        cmocka_unit_test(relaxation_length),
        cmocka_unit_test(strut_force),
        cmocka_unit_test(bad_inputs_are_named),
    };
    return cmocka_run_group_tests_name("model/tyre_params", tests, NULL, NULL);
}
