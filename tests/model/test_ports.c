/* The ports of the gear state space (the simulation's interface). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/gear.h"
#include "tests/support/test_support.h"

/* Closing the open yaw element with the linear law u0 = -(c_psi y0 + k_psi y1)
 * gives back the closed A; the outputs are the documented combinations. */
static void check_closure(const char *path, const char *const *set, size_t nset, double v)
{
    model_gear g;
    char err[SHIMMY_ERRLEN];
    model_gear_init(&g);
    assert_int_equal(model_gear_read(path, set, nset, &g, err, sizeof err), SHIMMY_OK);
    model_gear_ss c, o;
    model_gear_ss_init(&c);
    model_gear_ss_init(&o);
    assert_int_equal(model_gear_ports(&g, v, 0, &c, err, sizeof err), SHIMMY_OK);
    assert_int_equal(model_gear_ports(&g, v, 1, &o, err, sizeof err), SHIMMY_OK);
    assert_int_equal(c.n, o.n);
    assert_int_equal(c.nu, MODEL_GEAR_NU);
    assert_int_equal(c.ny, MODEL_GEAR_NY);
    const size_t n = c.n;
    const double kpsi = g.type == MODEL_GEAR_TRAILING_WHEEL ? g.yaw_damping : 0.0;
    double worst = 0, scale = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            double closed = o.A[i * n + j] -
                            o.B[i * o.nu] * (g.c_psi * o.C[0 * n + j] + kpsi * o.C[1 * n + j]);
            worst = fmax(worst, fabs(closed - c.A[i * n + j]));
            scale = fmax(scale, fabs(c.A[i * n + j]));
        }
    assert_true(worst <= 1e-12 * scale);
    /* eig of the closed A are the modes */
    model_gear_mode m[MODEL_GEAR_MAX_N];
    size_t nm;
    assert_int_equal(model_gear_modes(&g, v, m, &nm, err, sizeof err), SHIMMY_OK);
    assert_true(nm >= 2);
    /* y[1] is the derivative of y[0], y[6] of y[4], y[5] of y[3]: C_rate = C A */
    const int pairs[3][2] = {{0, 1}, {4, 6}, {3, 5}};
    for (int p = 0; p < 3; p++)
        for (size_t j = 0; j < n; j++) {
            double ca = 0;
            for (size_t k = 0; k < n; k++)
                ca += c.C[pairs[p][0] * n + k] * c.A[k * n + j];
            assert_true(fabs(ca - c.C[pairs[p][1] * n + j]) <= 1e-12 * scale);
        }
    model_gear_ss_release(&c);
    model_gear_ss_release(&o);
    model_gear_release(&g);
}

static void open_yaw_element_closes_to_the_gear(void **state)
{
    (void)state;
    check_closure("models/trailing_wheel_baseline.ini", NULL, 0, 150);
    const char *rigid[] = {"structure.lateral_stiffness=inf"};
    check_closure("models/trailing_wheel_baseline.ini", rigid, 1, 120);
    check_closure("models/table_3_1.ini", NULL, 0, 150);
    const char *tuned[] = {"structure.tuned_mass=0.025", "structure.tuned_offset=-1.5",
                           "structure.tuned_stiffness=0.5", "structure.tuned_damping=0.002"};
    check_closure("models/table_3_1.ini", tuned, 4, 200);
}

/* The state order of gear.h: (du, u, tyre) with the thesis's dimensions. */
static void state_order(void **state)
{
    (void)state;
    model_gear g;
    char err[SHIMMY_ERRLEN];
    model_gear_init(&g);
    assert_int_equal(model_gear_read("models/trailing_wheel_baseline.ini", NULL, 0, &g, err, sizeof err),
                     SHIMMY_OK);
    model_gear_ss p;
    model_gear_ss_init(&p);
    assert_int_equal(model_gear_ports(&g, 150, 0, &p, err, sizeof err), SHIMMY_OK);
    assert_int_equal(p.n, 5); /* eq. 2.10 */
    /* eq. 2.10 row 5: dalpha'/dt = (-dy - (q + a) dpsi + V psi - V alpha') / sigma */
    assert_close(p.A[4 * 5 + 0], -1 / g.sigma, 1e-14, 0);
    assert_close(p.A[4 * 5 + 1], -(g.q + g.a) / g.sigma, 1e-14, 1e-14);
    assert_close(p.A[4 * 5 + 3], 150 / g.sigma, 1e-14, 0);
    assert_close(p.A[4 * 5 + 4], -150 / g.sigma, 1e-14, 0);
    /* row 2 column 1: -k_y e_t / I_z (the corrected sign) */
    assert_close(p.A[1 * 5 + 0], -g.lateral_damping * g.e / g.yaw_inertia, 1e-14, 0);
    /* row 1 column 5: C_fa / m; row 2 column 5: C_fa (q - t_p) / I_z */
    assert_close(p.A[0 * 5 + 4], g.cfa / g.mass, 1e-14, 0);
    assert_close(p.A[1 * 5 + 4], g.cfa * (g.q - g.t_p) / g.yaw_inertia, 1e-14, 0);
    model_gear_ss_release(&p);
    assert_int_equal(model_gear_ports(&g, 150, 1, &p, err, sizeof err), SHIMMY_OK);
    /* the open yaw element: no c_psi in row 2 column 4 (only c_y e_t^2) */
    assert_close(p.A[1 * 5 + 3], -g.c_y * g.e * g.e / g.yaw_inertia, 1e-14, 0);
    model_gear_ss_release(&p);
    assert_int_equal(model_gear_ports(&g, 0, 0, &p, err, sizeof err), SHIMMY_ERR_INVALID);
    for (size_t i = 0; i < MODEL_GEAR_NY; i++)
        assert_non_null(model_gear_output_name(i));
    model_gear_release(&g);
}

int test_model_ports(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(open_yaw_element_closes_to_the_gear),
        cmocka_unit_test(state_order),
    };
    return cmocka_run_group_tests_name("model/ports", tests, NULL, NULL);
}
