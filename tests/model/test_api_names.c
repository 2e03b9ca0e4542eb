/*
 * Public functions that nothing else in the program calls, tested against
 * what their headers promise: the state-space form's energy per cycle (zero
 * on its own W = 0 circle, of the sign the circle states inside, equal to
 * the transfer-function model's), and the gear's input names (one per
 * input of MODEL_GEAR_NU, each a force or moment with its unit suffix, NULL
 * beyond).
 */
#include <math.h>
#include <string.h>

#include "model/gear.h"
#include "model/tyre.h"
#include "model/tyre_statespace.h"
#include "tests/support/test_support.h"

static void ss_energy_vanishes_on_its_circle(void **state)
{
    (void)state;
    const double a = 0.4, sigma = 1.2, t_p = 0.2;
    const char *names[] = {"straight_tangent", "von_schlippe", "moreland"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        int m = model_tyre_ss_find(names[k]);
        assert_true(m >= 0);
        model_tyre_ss t;
        char err[256];
        assert_int_equal(model_tyre_ss_build(m, a, sigma, t_p, NULL, &t, err, sizeof err),
                         SHIMMY_OK);
        const double lambda = 10.0 * a;
        double xc, yc, r;
        int inside_unstable;
        assert_int_equal(model_tyre_ss_circle(&t, lambda, &xc, &yc, &r, &inside_unstable), 0);
        assert_true(r > 0.0);
        /* the energy is a quadratic form in (eta cos xi, eta sin xi): zero on
         * the circle, its scale set by the value at the centre */
        double w0 = model_tyre_ss_energy(&t, lambda, hypot(xc, yc), atan2(yc, xc));
        assert_true(isfinite(w0) && w0 != 0.0);
        assert_int_equal(w0 > 0.0, inside_unstable);
        for (int j = 0; j < 12; j++) {
            double th = 2.0 * M_PI * j / 12.0;
            double x = xc + r * cos(th), y = yc + r * sin(th);
            double w = model_tyre_ss_energy(&t, lambda, hypot(x, y), atan2(y, x));
            assert_true(fabs(w) <= 1e-9 * fabs(w0));
        }
        /* the same value as the transfer-function model it realises */
        model_tyre_params p;
        model_tyre_params_init(&p, a, sigma, t_p);
        model_tyre b;
        assert_int_equal(model_tyre_bind(&b, (model_tyre_model)t.model, &p, err, sizeof err),
                         SHIMMY_OK);
        double eta = 0.3, xi = 0.7;
        assert_close(model_tyre_ss_energy(&t, lambda, eta, xi),
                     model_tyre_energy(&b, lambda, eta, xi), 1e-12, 1e-15);
    }
}

static void gear_input_names(void **state)
{
    (void)state;
    for (size_t i = 0; i < MODEL_GEAR_NU; i++) {
        const char *n = model_gear_input_name(i);
        assert_non_null(n);
        size_t len = strlen(n);
        int force = len > 2 && strcmp(n + len - 2, "_n") == 0;
        int moment = len > 3 && strcmp(n + len - 3, "_nm") == 0;
        assert_true(force || moment);
        for (size_t j = 0; j < i; j++)
            assert_string_not_equal(n, model_gear_input_name(j));
    }
    assert_null(model_gear_input_name(MODEL_GEAR_NU));
    assert_string_equal(model_gear_input_name(0), "yaw_element_moment_nm");
}

int test_model_api_names(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ss_energy_vanishes_on_its_circle),
        cmocka_unit_test(gear_input_names),
    };
    return cmocka_run_group_tests_name("model_api_names", tests, NULL, NULL);
}
