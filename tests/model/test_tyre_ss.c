/* State-space forms of the tyre models against their transfer functions. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/gear.h"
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

/* Every tyre model in the gear: each oscillatory eigenvalue lambda of the
 * closed state space (trailing wheel with lateral flexibility, V* = 150) makes
 * the structure's dynamic stiffness with the EXACT tyre transfer functions
 * singular: D(lambda) = M l^2 + K l + C - Q_tyre(lambda / V), with
 * Q_tyre from eq. 4.8/4.4 (alpha = psi - y_c'/V, phi = -psi'/V).
 * |det D| / |D|^2 is below 1e-9 for the rational models and 1e-6 for the
 * delay models (their approximation error). */
static void gear_eigenvalues_solve_the_exact_characteristic_equation(void **state)
{
    (void)state;
    for (int m = 0; m < model_tyre_ss_count(); m++) {
        char set[96];
        snprintf(set, sizeof set, "tyre.model=%s", model_tyre_ss_name(m));
        const char *sets[] = {set};
        model_gear g;
        char err[SHIMMY_ERRLEN];
        model_gear_init(&g);
        assert_int_equal(model_gear_read("models/trailing_wheel_baseline.ini", sets, 1, &g, err,
                                         sizeof err),
                         SHIMMY_OK);
        const double V = 150;
        model_gear_mode md[MODEL_GEAR_MAX_N];
        size_t n;
        assert_int_equal(model_gear_modes(&g, V, md, &n, err, sizeof err), SHIMMY_OK);
        model_gear_structure s;
        assert_int_equal(model_gear_structure_build(&g, V, &s, err, sizeof err), SHIMMY_OK);
        model_tyre_ss ty;
        assert_int_equal(model_tyre_ss_build(g.tyre_model, g.a, g.sigma, g.t_p, NULL, &ty, err,
                                             sizeof err),
                         SHIMMY_OK);
        const int delay = !strcmp(model_tyre_ss_name(m), "von_schlippe") ||
                          !strcmp(model_tyre_ss_name(m), "segel");
        double worst = 0;
        size_t checked = 0;
        for (size_t k = 0; k < n; k++) {
            if (!(md[k].im > 0) || md[k].wavelength_m < 4 * g.a)
                continue;
            double complex l = md[k].re + I * md[k].im, h[4];
            model_tyre_ss_exact(&ty, l / V, h);
            double complex D[2][2];
            for (int i = 0; i < 2; i++)
                for (int j = 0; j < 2; j++) {
                    double complex ra = s.gp[j] - l * s.gy[j] / V, rp = -l * s.gp[j] / V;
                    double complex fy = h[0] * ra + h[2] * rp, mz = h[1] * ra + h[3] * rp;
                    D[i][j] = s.M[i * 2 + j] * l * l + s.K[i * 2 + j] * l + s.Cs[i * 2 + j] -
                              g.cfa * (s.gy[i] * fy + s.gp[i] * mz);
                }
            double nrm = 0;
            for (int i = 0; i < 2; i++)
                for (int j = 0; j < 2; j++)
                    nrm += creal(D[i][j] * conj(D[i][j]));
            double r = cabs(D[0][0] * D[1][1] - D[0][1] * D[1][0]) / nrm;
            worst = fmax(worst, r);
            checked++;
        }
        printf("  %-18s %zu modes, |det D| / |D|^2 <= %.1e\n", model_tyre_ss_name(m), checked,
               worst);
        assert_true(checked >= 1);
        assert_true(worst < (delay ? 1e-6 : 1e-9));
        model_gear_release(&g);
    }
}

int test_model_tyre_ss(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rational_models_are_exact),
        cmocka_unit_test(delay_models_approximation_error),
        cmocka_unit_test(gear_eigenvalues_solve_the_exact_characteristic_equation),
    };
    return cmocka_run_group_tests_name("model/tyre_ss", tests, NULL, NULL);
}
