/* Tests of the describing functions (harmonic balance, thesis eq. 5.3-5.19)
 * against their closed forms and a direct numerical harmonic balance, and of
 * the model-file sections of the non-linear elements. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/nonlinear.h"
#include "tests/support/test_support.h"

static void freeplay_closed_form(void **state)
{
    (void)state;
    /* the value: 0.3910 at a_m = 2 a_fp; eq. 5.3 gives 0.5 there */
    assert_close(model_df_freeplay(2.0, 1.0), 0.3910, 1e-4, 0.0);
    double r = 0.5;
    assert_close(model_df_freeplay(2.0, 1.0),
                 1.0 - (2.0 / M_PI) * (asin(r) + r * sqrt(1.0 - r * r)), 1e-15, 0.0);
    assert_close(model_df_freeplay_eq53(2.0, 1.0), 0.5, 1e-15, 0.0);
    assert_close(model_df_freeplay_eq54(2.0, 1.0), 0.75, 1e-15, 0.0);
    /* inside the band nothing, far outside the full stiffness; the exact
     * value lies below eq. 5.3 everywhere (the thesis's remark) */
    assert_true(model_df_freeplay(0.9, 1.0) == 0.0);
    assert_close(model_df_freeplay(1e6, 1.0), 1.0, 2e-6, 0.0);
    for (double a = 1.01; a < 20.0; a *= 1.3)
        assert_true(model_df_freeplay(a, 1.0) < model_df_freeplay_eq53(a, 1.0));
}

static void preload_spring_eq514(void **state)
{
    (void)state;
    /* eq. 5.14 with c_1 = 10, c_2 = 1, F_p = 1 (the values) */
    const double a[] = {0.2, 0.5, 1.0, 5.0};
    const double want[] = {6.48098, 3.27646, 2.14400, 1.22917};
    for (int i = 0; i < 4; i++)
        assert_close(model_df_preload_spring(10.0, 1.0, 1.0, a[i]), want[i], 1e-5, 0.0);
    /* below the preload deflection x_p = 0.1 the centre stiffness */
    assert_close(model_df_preload_spring(10.0, 1.0, 1.0, 0.05), 10.0, 1e-15, 0.0);
    /* continuous at x_p */
    assert_close(model_df_preload_spring(10.0, 1.0, 1.0, 0.1 * (1 + 1e-12)), 10.0, 1e-5, 0.0);
}

static void damping_eq519_eq57(void **state)
{
    (void)state;
    double w = 2.0 * M_PI * 13.0;
    assert_close(model_df_quadratic_damping(2.0, 0.3, w), 41.6, 1e-12, 0.0);   /* eq. 5.19 */
    assert_close(model_df_friction(5.0, 0.3, w), 0.259798, 2e-6, 0.0);          /* eq. 5.7 */
    /* the second forms of the equations */
    assert_close(model_df_friction(5.0, 0.3, w), 2.0 * 5.0 / (M_PI * M_PI * 13.0 * 0.3), 1e-14,
                 0.0);
}

/* Element forces for the numerical harmonic balance. */
typedef struct spring_ctx {
    double c1, c2, fp, a_fp, fw, kq;
} spring_ctx;

static double f_deadzone(void *ctx, double x, double v)
{
    (void)v;
    double a = ((spring_ctx *)ctx)->a_fp;
    return x > a ? x - a : x < -a ? x + a : 0.0;
}
static double f_preload(void *ctx, double x, double v)
{
    (void)v;
    spring_ctx *c = ctx;
    return model_preload_spring_force(c->c1, c->c2, c->fp, x);
}
static double f_coulomb(void *ctx, double x, double v)
{
    (void)x;
    double fw = ((spring_ctx *)ctx)->fw;
    return v > 0 ? fw : v < 0 ? -fw : 0.0;
}
static double f_quadratic(void *ctx, double x, double v)
{
    (void)x;
    return ((spring_ctx *)ctx)->kq * v * fabs(v);
}

static void numeric_harmonic_balance(void **state)
{
    (void)state;
    spring_ctx c = {10.0, 1.0, 1.0, 1.0, 5.0, 2.0};
    double w = 2.0 * M_PI * 13.0, ceq, keq;
    for (double a = 1.05; a < 30.0; a *= 1.7) {
        model_df_numeric(f_deadzone, &c, a, w, 200000, &ceq, &keq);
        assert_close(ceq, model_df_freeplay(a, 1.0), 1e-6, 1e-8);
        assert_true(fabs(keq) < 1e-9); /* a spring does no work */
    }
    const double amps[] = {0.05, 0.2, 0.5, 1.0, 5.0};
    for (int i = 0; i < 5; i++) {
        model_df_numeric(f_preload, &c, amps[i], w, 200000, &ceq, &keq);
        assert_close(ceq, model_df_preload_spring(10.0, 1.0, 1.0, amps[i]), 1e-6, 0.0);
        model_df_numeric(f_coulomb, &c, amps[i], w, 200000, &ceq, &keq);
        assert_close(keq, model_df_friction(5.0, amps[i], w), 1e-6, 0.0);
        assert_true(fabs(ceq) < 1e-6 * keq * w);
        model_df_numeric(f_quadratic, &c, amps[i], w, 200000, &ceq, &keq);
        assert_close(keq, model_df_quadratic_damping(2.0, amps[i], w), 1e-6, 0.0);
    }
}

/* ------------------------------------------------- model-file sections -- */

static char *write_tmp(const char *dir, const char *name, const char *text)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *path = malloc(n);
    snprintf(path, n, "%s/%s", dir, name);
    FILE *fp = fopen(path, "w");
    fputs(text, fp);
    fclose(fp);
    return path;
}

static void sections_read(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    char *p = write_tmp(dir, "m.ini",
                        "[model]\ntype = trailing_wheel\n[structure]\nmass = 1\n"
                        "[freeplay]   # figure 5.13\nhalf_gap = 0.5  # deg\n"
                        "[friction]\nmoment = 20\n"
                        "[nonlinear_damper]\ncentre_stiffness = 10\noff_centre_stiffness = 1\n"
                        "preload = 1\nquadratic_damping = 2\n"
                        "[tyre_saturation]\nfriction_coefficient = 0.8\nvertical_load = 5000\n");
    model_nonlinear nl;
    char err[SHIMMY_ERRLEN];
    assert_int_equal(model_nonlinear_read(p, NULL, 0, &nl, err, sizeof err), SHIMMY_OK);
    assert_true(nl.freeplay.present && nl.friction.present && nl.damper.present &&
                nl.saturation.present);
    assert_close(nl.freeplay.half_gap_rad, 0.5 * M_PI / 180.0, 1e-15, 0.0);
    assert_close(nl.friction.moment_nm, 20.0, 0.0, 0.0);
    assert_close(nl.friction.regularisation_rps, MODEL_FRICTION_REG_DEFAULT, 0.0, 0.0);
    assert_close(nl.damper.quadratic_damping, 2.0, 0.0, 0.0);
    assert_close(nl.saturation.vertical_load_n, 5000.0, 0.0, 0.0);
    assert_int_equal(nl.freeplay.line, 5);
    free(p);
    /* non-dimensional: moments scale by F_ref R_ref, forces by F_ref */
    p = write_tmp(dir, "nd.ini",
                  "[model]\nreference_mass = 25\nreference_length = 0.3\n"
                  "reference_force = 3750\n[friction]\nmoment = 0.1\n"
                  "[tyre_saturation]\nfriction_coefficient = 0.8\nvertical_load = 1\n");
    assert_int_equal(model_nonlinear_read(p, NULL, 0, &nl, err, sizeof err), SHIMMY_OK);
    assert_close(nl.friction.moment_nm, 0.1 * 3750 * 0.3, 1e-15, 0.0);
    assert_close(nl.saturation.vertical_load_n, 3750, 1e-15, 0.0);
    /* --set replaces a key (file units) or adds one; errors name the option */
    const char *set[] = {"friction.moment=0.2", "structure.mass=3",
                         "freeplay.half_gap=0.1"};
    assert_int_equal(model_nonlinear_read(p, set, 3, &nl, err, sizeof err), SHIMMY_OK);
    assert_close(nl.friction.moment_nm, 0.2 * 3750 * 0.3, 1e-15, 0.0);
    assert_true(nl.freeplay.present);
    assert_close(nl.freeplay.half_gap_rad, 0.1 * M_PI / 180, 1e-15, 0.0);
    const char *bad[] = {"freeplay.half_gap=-1"};
    assert_int_equal(model_nonlinear_read(p, bad, 1, &nl, err, sizeof err), SHIMMY_ERR_INVALID);
    assert_string_equal(err, "--set freeplay.half_gap: [freeplay] half_gap: half_gap must be "
                             "> 0 (got -1 deg)");
    free(p);
    test_support_rmtree(dir);
}

static void expect_error(const char *dir, const char *text, shimmy_status want,
                         const char *needle)
{
    char *p = write_tmp(dir, "bad.ini", text);
    model_nonlinear nl;
    char err[SHIMMY_ERRLEN] = "";
    shimmy_status st = model_nonlinear_read(p, NULL, 0, &nl, err, sizeof err);
    if (st != want || strstr(err, needle) == NULL)
        fprintf(stderr, "got %d '%s', want %d '%s'\n", (int)st, err, (int)want, needle);
    assert_int_equal(st, want);
    assert_non_null(strstr(err, needle));
    assert_non_null(strstr(err, "bad.ini:"));
    free(p);
}

static void sections_bad_input(void **state)
{
    (void)state;
    char *dir = test_support_tmpdir();
    expect_error(dir, "[nonlinear_damper]\ncentre_stiffness = 10\noff_centre_stiffness = 1\n"
                      "quadratic_damping = 2\n",
                 SHIMMY_ERR_FORMAT, "bad.ini:1: [nonlinear_damper]: missing key 'preload'");
    expect_error(dir, "[freeplay]\nhalf_gap = -0.2\n", SHIMMY_ERR_INVALID,
                 "bad.ini:2: [freeplay] half_gap: half_gap must be > 0 (got -0.2 deg)");
    expect_error(dir, "[freeplay]\n", SHIMMY_ERR_FORMAT, "missing key 'half_gap'");
    expect_error(dir, "[friction]\nmoment = 1\ntorque = 2\n", SHIMMY_ERR_FORMAT,
                 "bad.ini:3: unknown key 'torque' in [friction] (expected moment, "
                 "regularisation_rate)");
    expect_error(dir, "[friction]\nmoment = 1\nmoment = 2\n", SHIMMY_ERR_FORMAT,
                 "bad.ini:3: [friction] moment: given twice");
    expect_error(dir, "[friction]\nmoment = 1x\n", SHIMMY_ERR_FORMAT,
                 "'1x' is not a number in N m");
    expect_error(dir, "[nonlinear_damper]\ncentre_stiffness = 1\noff_centre_stiffness = 2\n"
                      "preload = 1\nquadratic_damping = 2\n",
                 SHIMMY_ERR_INVALID, "must not exceed centre_stiffness");
    test_support_rmtree(dir);
}

int test_model_describing(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(freeplay_closed_form),
        cmocka_unit_test(preload_spring_eq514),
        cmocka_unit_test(damping_eq519_eq57),
        cmocka_unit_test(numeric_harmonic_balance),
        cmocka_unit_test(sections_read),
        cmocka_unit_test(sections_bad_input),
    };
    return cmocka_run_group_tests_name("model/describing", tests, NULL, NULL);
}
