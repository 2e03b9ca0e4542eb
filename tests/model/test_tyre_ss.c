/* State-space forms of the tyre models against their transfer functions. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/tyre_statespace.h"
#include "tests/support/test_support.h"

/* Rational models: the realisation reproduces the transfer functions to
 * rounding (1e-8) from lambda = 2a to 10^4 a (beyond the fitted band, so
 * the fit is the model, not a local approximation). */
static void rational_models_are_exact(void **state)
{
    (void)state;
    const double a = 0.4, sigma = 1.2, t_p = 0.2;
    for (int m = 0; m < model_tyre_ss_count(); m++) {
        const char *name = model_tyre_ss_name(m);
        if (!strcmp(name, "von_schlippe") || !strcmp(name, "segel"))
            continue;
        model_tyre_ss t;
        char err[256];
        assert_int_equal(model_tyre_ss_build(m, a, sigma, t_p, NULL, &t, err, sizeof err), SHIMMY_OK);
        double e = model_tyre_ss_error(&t, 2 * a, 1e4 * a, 300);
        printf("  %-18s %2zu states, max relative error %.2e\n", name, t.n, e);
        assert_true(e < 1e-8);
    }
    model_tyre_ss t;
    char err[256];
    assert_int_equal(model_tyre_ss_build(model_tyre_ss_find("straight_tangent"), a, sigma, t_p,
                                         NULL, &t, err, sizeof err),
                     SHIMMY_OK);
    assert_int_equal(t.n, 1); /* eq. 2.1: alpha' alone */
}

/* Von Schlippe and Segel (delay exp(-2aq)): the multi-point rational
 * approximation of order 4 (8 states), fitted from lambda = 4a to 4000a. Its
 * stated error (relative to max(|H|, scale), the four functions): below
 * 1e-4 for lambda >= 4a; shorter wavelengths are outside the fit (printed). */
static void delay_models_approximation_error(void **state)
{
    (void)state;
    const double a = 0.4, sigma = 1.2, t_p = 0.2;
    const char *names[2] = {"von_schlippe", "segel"};
    for (int k = 0; k < 2; k++) {
        model_tyre_ss t;
        char err[256];
        assert_int_equal(model_tyre_ss_build(model_tyre_ss_find(names[k]), a, sigma, t_p, NULL,
                                             &t, err, sizeof err),
                         SHIMMY_OK);
        double e8 = model_tyre_ss_error(&t, 8 * a, 1e4 * a, 300);
        double e4 = model_tyre_ss_error(&t, 4 * a, 1e4 * a, 300);
        printf("  %-14s %2zu states: error %.2e (lambda >= 8a), %.2e (>= 4a)\n", names[k], t.n,
               e8, e4);
        printf("  %-14s error %.2e for lambda >= 2a (outside the fitted band)\n", names[k],
               model_tyre_ss_error(&t, 2 * a, 1e4 * a, 300));
        assert_true(e8 < 1e-4);
        assert_true(e4 < 1e-4);
        /* a model with the same order fitted less far is worse at 4a: the
         * error is the approximation's, not rounding */
        model_tyre_ss_params p;
        model_tyre_ss_params_init(&p);
        p.order = 1;
        model_tyre_ss t1;
        assert_int_equal(model_tyre_ss_build(model_tyre_ss_find(names[k]), a, sigma, t_p, &p,
                                             &t1, err, sizeof err),
                         SHIMMY_OK);
        assert_true(model_tyre_ss_error(&t1, 4 * a, 1e4 * a, 300) > 2 * e4);
    }
}

int test_model_tyre_ss(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rational_models_are_exact),
        cmocka_unit_test(delay_models_approximation_error),
    };
    return cmocka_run_group_tests_name("model/tyre_ss", tests, NULL, NULL);
}
