/* The open loop of eq. 2.29-2.38 and the Nyquist criterion. */
#include <complex.h>
#include <math.h>
#include <stdio.h>

#include "model/gear.h"
#include "tests/support/test_support.h"

static void load(const char *path, const char *const *set, size_t nset, model_gear *g)
{
    char err[SHIMMY_ERRLEN];
    model_gear_init(g);
    assert_int_equal(model_gear_read(path, set, nset, g, err, sizeof err), SHIMMY_OK);
}

/* Every oscillatory closed-loop eigenvalue lambda solves 1 + H(lambda) = 0:
 * the loop cut at the tyre force is the same gear (trailing wheel 2.33-2.36
 * and twin-wheel gear, with gyroscopes). */
static void eigenvalues_close_the_loop(void **state)
{
    (void)state;
    const char *files[] = {"models/trailing_wheel_baseline.ini", "models/table_3_1.ini",
                           "models/trailing_wheel_optimised.ini", "models/zero_trail.ini"};
    for (size_t f = 0; f < 4; f++) {
        model_gear g;
        load(files[f], NULL, 0, &g);
        model_gear_mode m[MODEL_GEAR_MAX_N];
        size_t n;
        char err[SHIMMY_ERRLEN];
        assert_int_equal(model_gear_modes(&g, 150, m, &n, err, sizeof err), SHIMMY_OK);
        for (size_t k = 0; k < n; k++) {
            if (!(m[k].im > 0))
                continue;
            double complex s = m[k].re + I * m[k].im, h;
            assert_int_equal(model_gear_open_loop_s(&g, 150, &s, 1, &h, err, sizeof err), SHIMMY_OK);
            assert_true(cabs(h + 1.0) < 1e-8);
        }
        model_gear_release(&g);
    }
}

/* Nyquist (figures 2.28-2.29, 3.5): the gain margin is negative exactly where
 * the eigenvalues say unstable. */
static void gain_margin_sign_is_the_verdict(void **state)
{
    (void)state;
    static const struct {
        const char *file, *set;
        double v;
        int unstable;
    } cases[] = {
        {"models/trailing_wheel_baseline.ini", "tyre.cornering_stiffness=22", 150, 1},
        {"models/trailing_wheel_baseline.ini", "tyre.cornering_stiffness=10", 150, 0},
        {"models/trailing_wheel_baseline.ini", "tyre.cornering_stiffness=4", 150, 0},
        {"models/table_3_1.ini", "structure.cg_offset=0", 200, 1},
        {"models/table_3_1.ini", "structure.cg_offset=0", 100, 0},
        {"models/config_1.ini", "structure.cg_offset=0", 200, 0},
    };
    enum { NF = 4000 };
    static double f[NF];
    static double complex h[NF];
    for (size_t i = 0; i < NF; i++)
        f[i] = 40.0 * (double)(i + 1) / NF;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        model_gear g;
        const char *set[] = {cases[c].set};
        load(cases[c].file, set, 1, &g);
        char err[SHIMMY_ERRLEN];
        assert_int_equal(model_gear_open_loop(&g, cases[c].v, f, NF, h, err, sizeof err), SHIMMY_OK);
        model_margins mg;
        model_margins_compute(f, h, NF, &mg);
        double mx;
        assert_int_equal(model_gear_max_real(&g, cases[c].v, &mx, err, sizeof err), SHIMMY_OK);
        printf("  %-36s %-28s V* %3.0f: gain margin %+.3f dB at %.2f Hz, max Re %+.3f\n",
               cases[c].file, cases[c].set, cases[c].v, mg.gain_margin_db, mg.gain_freq_hz, mx);
        assert_int_equal(mx > 0, cases[c].unstable);
        assert_int_equal(mg.gain_margin_db < 0, cases[c].unstable);
        model_gear_release(&g);
    }
}

int test_model_open_loop(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(eigenvalues_close_the_loop),
        cmocka_unit_test(gain_margin_sign_is_the_verdict),
    };
    return cmocka_run_group_tests_name("model/open_loop", tests, NULL, NULL);
}
