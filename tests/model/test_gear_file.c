/* The gear model file: units (eq. 1.1), overrides, and bad files. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/gear.h"
#include "tests/support/test_support.h"

static const char *tw_text(const char *refs)
{
    static char buf[2048];
    snprintf(buf, sizeof buf,
             "[model]\ntype = trailing_wheel\n%s\n"
             "[structure]\nmass = 1\nyaw_inertia = 0.5\nmechanical_trail = 0.4\n"
             "lateral_stiffness = 15   # c_y\nyaw_stiffness = 15\n"
             "[tyre]\nhalf_contact_length = 0.4\nrelaxation_length = 1.2\n"
             "pneumatic_trail = 0.2\ncornering_stiffness = 10\n",
             refs);
    return buf;
}

/* Chapter 1: m_ref 25 kg, R_ref 0.3 m, F_ref 3750 N: C_f,alpha* = 10 is
 * 37 500 N/rad, V* = 100 is 30 m/s, I* = 0.5 is 1.125 kg m^2; the same gear in
 * SI and in thesis units has the same modes. */
static void units_of_chapter_1(void **state)
{
    (void)state;
    model_gear g, s;
    char err[SHIMMY_ERRLEN];
    model_gear_init(&g);
    model_gear_init(&s);
    assert_int_equal(model_gear_read_string(tw_text("reference_mass = 25\nreference_length = 0.3\n"
                                                    "reference_force = 3750\n"),
                                            "car.ini", NULL, 0, &g, err, sizeof err),
                     SHIMMY_OK);
    assert_close(g.cfa, 37500, 1e-15, 0);
    assert_close(100 * model_gear_speed_ref(&g), 30, 1e-15, 0);
    assert_close(g.yaw_inertia, 1.125, 1e-15, 0);
    assert_close(g.mass, 25, 1e-15, 0);
    assert_close(g.c_y, 15 * 3750 / 0.3, 1e-15, 0);
    assert_close(g.c_psi, 15 * 3750 * 0.3, 1e-15, 0);
    assert_close(g.a, 0.12, 1e-15, 0);
    /* the same gear written in SI */
    const char *si = "[model]\ntype = trailing_wheel\n"
                     "[structure]\nmass = 25\nyaw_inertia = 1.125\nmechanical_trail = 0.12\n"
                     "lateral_stiffness = 187500\nyaw_stiffness = 16875\n"
                     "[tyre]\nhalf_contact_length = 0.12\nrelaxation_length = 0.36\n"
                     "pneumatic_trail = 0.06\ncornering_stiffness = 37500\n";
    assert_int_equal(model_gear_read_string(si, "car-si.ini", NULL, 0, &s, err, sizeof err),
                     SHIMMY_OK);
    model_gear_mode a[MODEL_GEAR_MAX_N], b[MODEL_GEAR_MAX_N];
    size_t na, nb;
    assert_int_equal(model_gear_modes(&g, 30, a, &na, err, sizeof err), SHIMMY_OK);
    assert_int_equal(model_gear_modes(&s, 30, b, &nb, err, sizeof err), SHIMMY_OK);
    assert_int_equal(na, nb);
    for (size_t i = 0; i < na; i++) {
        assert_close(a[i].re, b[i].re, 1e-9, 1e-9);
        assert_close(a[i].im, b[i].im, 1e-9, 1e-9);
        if (a[i].im > 0)
            assert_close(a[i].eta_m, b[i].eta_m, 1e-9, 1e-12);
    }
    /* a thesis-unit gear (m_ref 1, R_ref 1, F_ref 500) and the car share
     * frequencies and damping at V* = 100 (only the time scale is common) */
    model_gear t;
    model_gear_init(&t);
    assert_int_equal(model_gear_read_string(tw_text("reference_mass = 1\nreference_length = 1\n"
                                                    "reference_force = 500\n"),
                                            "thesis.ini", NULL, 0, &t, err, sizeof err),
                     SHIMMY_OK);
    model_gear_mode c[MODEL_GEAR_MAX_N];
    size_t nc;
    assert_int_equal(model_gear_modes(&t, 100, c, &nc, err, sizeof err), SHIMMY_OK);
    assert_int_equal(nc, na);
    for (size_t i = 0; i < na; i++) {
        assert_close(c[i].re, a[i].re, 1e-9, 1e-9);
        assert_close(c[i].im, a[i].im, 1e-9, 1e-9);
    }
    model_gear_release(&g);
    model_gear_release(&s);
    model_gear_release(&t);
}

static void overrides_replace_lines(void **state)
{
    (void)state;
    model_gear g;
    char err[SHIMMY_ERRLEN];
    model_gear_init(&g);
    const char *set[] = {"structure.yaw_stiffness = 18", "structure.cg_offset=0.1"};
    assert_int_equal(model_gear_read_string(tw_text(""), "x.ini", set, 2, &g, err, sizeof err),
                     SHIMMY_OK);
    assert_close(g.c_psi, 18, 1e-15, 0);
    assert_close(g.q, 0.1, 1e-15, 0);
    double v;
    assert_int_equal(model_gear_param_get(&g, "structure.yaw_stiffness", &v), SHIMMY_OK);
    assert_close(v, 18, 1e-15, 0);
    assert_int_equal(model_gear_param_get(&g, "structure.nope", &v), SHIMMY_ERR_NOT_FOUND);
    const char *bad[] = {"structure.yaw_stifness=3"};
    assert_int_equal(model_gear_read_string(tw_text(""), "x.ini", bad, 1, &g, err, sizeof err),
                     SHIMMY_ERR_FORMAT);
    assert_non_null(strstr(err, "--set structure.yaw_stifness=3: unknown key"));
    const char *neg[] = {"structure.mass=-2"};
    assert_int_equal(model_gear_read_string(tw_text(""), "x.ini", neg, 1, &g, err, sizeof err),
                     SHIMMY_ERR_FORMAT);
    assert_non_null(strstr(err, "--set structure.mass: [structure] mass = -2: must be > 0"));
    model_gear_release(&g);
}

/* Each bad file gives its message with file:line. */
static void bad_files(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        const char *want;
    } cases[] = {
        {"[model]\ntype = trailing_wheel\n[structure]\nmass = 1\nyaw_inertia = 0.5\n"
         "mechanical_trail = 0.4\nyaw_stiffness = 15\nlateral_stifness = 3\n",
         "bad.ini:8: unknown key 'lateral_stifness' in [structure]"},
        {"[model]\ntype = trailing_wheel\n[structure]\nmass = -1\nyaw_inertia = 0.5\n"
         "mechanical_trail = 0.4\nyaw_stiffness = 15\n[tyre]\nhalf_contact_length = 0.4\n"
         "relaxation_length = 1.2\npneumatic_trail = 0.2\ncornering_stiffness = 10\n",
         "bad.ini:4: [structure] mass = -1: must be > 0"},
        {"[model]\ntype = trailing_wheel\n[structure]\nmass = 1\nyaw_inertia = 0.5\n"
         "mechanical_trail = 0.4\n[tyre]\nhalf_contact_length = 0.4\n"
         "relaxation_length = 1.2\npneumatic_trail = 0.2\ncornering_stiffness = 10\n",
         "bad.ini: [structure] yaw_stiffness is missing (required for a trailing_wheel model)"},
        {"[model]\ntype = trailing_wheel\nreference_mass = 1\nreference_length = 1\n"
         "reference_force = 400\n[structure]\nmass = 1\nyaw_inertia = 0.5\n"
         "mechanical_trail = 0.4\nyaw_stiffness = 15\n[tyre]\nhalf_contact_length = 0.4\n"
         "relaxation_length = 1.2\npneumatic_trail = 0.2\ncornering_stiffness = 10\n",
         "eq. 1.1 needs 500"},
        {"[model]\ntype = trailing_wheel\n[structure]\nmass = abc\n", "bad.ini:4: [structure] mass = 'abc' is not a number"},
        {"[model]\ntype = bogie\n", "bad.ini:2: [model] type = bogie: expected"},
        {"[modle]\n", "bad.ini:1: unknown section [modle]"},
        {"[model]\ntype = trailing_wheel\n[structure]\nmass = 1\nyaw_inertia = 0.5\n"
         "mechanical_trail = 0.4\nyaw_stiffness = 15\ngear_length = 3\n"
         "wheel_polar_inertia = 0.2\n[tyre]\nhalf_contact_length = 0.4\n"
         "relaxation_length = 1.2\npneumatic_trail = 0.2\ncornering_stiffness = 10\n",
         "bad.ini: [structure] rolling_radius is missing: the gyroscopic coupling"},
        {"[model]\ntype = trailing_wheel\ntype = trailing_wheel\n", "bad.ini:3: [model] type given twice"},
        {"[model]\ntype = trailing_wheel\n[structure]\nstrut_mass = 1\n",
         "bad.ini:4: [structure] strut_mass is not a key of a trailing_wheel model"},
        {"[model]\ntype = trailing_wheel\njust words\n", "bad.ini:3: 'just words': expected"},
        {"[tyre]\nmodel = round\n[model]\ntype = trailing_wheel\n[structure]\nmass = 1\n"
         "yaw_inertia = 0.5\nmechanical_trail = 0.4\nyaw_stiffness = 15\n",
         "bad.ini:2: [tyre] model = round: unknown"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        model_gear g;
        char err[SHIMMY_ERRLEN] = "";
        model_gear_init(&g);
        shimmy_status st = model_gear_read_string(cases[i].text, "bad.ini", NULL, 0, &g, err, sizeof err);
        if (st == SHIMMY_OK || strstr(err, cases[i].want) == NULL)
            printf("  case %zu: got '%s'\n", i, err);
        assert_int_not_equal(st, SHIMMY_OK);
        assert_non_null(strstr(err, cases[i].want));
        model_gear_release(&g);
    }
    model_gear g;
    char err[SHIMMY_ERRLEN];
    model_gear_init(&g);
    assert_int_equal(model_gear_read("no/such/model.ini", NULL, 0, &g, err, sizeof err), SHIMMY_ERR_IO);
    assert_non_null(strstr(err, "no/such/model.ini: cannot open"));
}

/* The non-linear elements' sections belong to the same file: skipped here. */
static void element_sections_are_skipped(void **state)
{
    (void)state;
    char text[4096];
    snprintf(text, sizeof text, "%s[freeplay]\nhalf_gap = 0.5\n[friction]\nmoment = 3\n",
             tw_text(""));
    model_gear g;
    char err[SHIMMY_ERRLEN];
    model_gear_init(&g);
    const char *set[] = {"freeplay.half_gap=0.25"};
    assert_int_equal(model_gear_read_string(text, "fp.ini", set, 1, &g, err, sizeof err), SHIMMY_OK);
    assert_close(g.c_psi, 15, 1e-15, 0);
    snprintf(text, sizeof text, "%s[freeply]\nhalf_gap = 0.5\n", tw_text(""));
    assert_int_equal(model_gear_read_string(text, "fp.ini", NULL, 0, &g, err, sizeof err),
                     SHIMMY_ERR_FORMAT);
    assert_non_null(strstr(err, "fp.ini:15: unknown section [freeply]"));
    model_gear_release(&g);
}

/* Every bundled model reads. */
static void bundled_models_read(void **state)
{
    (void)state;
    const char *files[] = {"models/table_3_1.ini", "models/config_1.ini", "models/config_2.ini",
                           "models/zero_trail.ini", "models/trailing_wheel_baseline.ini",
                           "models/trailing_wheel_optimised.ini"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        model_gear g;
        char err[SHIMMY_ERRLEN];
        model_gear_init(&g);
        shimmy_status st = model_gear_read(files[i], NULL, 0, &g, err, sizeof err);
        if (st)
            printf("  %s\n", err);
        assert_int_equal(st, SHIMMY_OK);
        model_gear_release(&g);
    }
    /* table 3.1's derived radii (eq. 3.10-3.13): delta = 1/7 */
    model_gear g;
    char err[SHIMMY_ERRLEN];
    model_gear_init(&g);
    assert_int_equal(model_gear_read("models/table_3_1.ini", NULL, 0, &g, err, sizeof err), SHIMMY_OK);
    assert_close(g.R, 1 - 1.0 / 7, 1e-12, 0);
    assert_close(g.R_e, 1 - 1.0 / 21, 1e-12, 0);
    model_gear_release(&g);
}

int test_model_gear_file(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(units_of_chapter_1),
        cmocka_unit_test(overrides_replace_lines),
        cmocka_unit_test(bad_files),
        cmocka_unit_test(element_sections_are_skipped),
        cmocka_unit_test(bundled_models_read),
    };
    return cmocka_run_group_tests_name("model/gear_file", tests, NULL, NULL);
}
