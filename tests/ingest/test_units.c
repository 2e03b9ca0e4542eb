/* Tests of the unit conversion to SI (UDUNITS-2 in the context of a role).
 * Oracles: the definitions of the units (exact by definition: 1 kt = 1852/3600
 * m/s, 1 psi = 0.45359237 * 9.80665 / 0.0254^2 Pa, standard gravity
 * 9.80665 m/s^2, 1 rpm = 2 pi / 60 rad/s). */
#include <math.h>
#include <string.h>

#include "ingest/ingest.h"
#include "tests/support/test_support.h"

static int setup(void **state)
{
    char err[SHIMMY_ERRLEN];
    ingest_units *u = NULL;
    if (ingest_units_create(&u, err, sizeof err) != SHIMMY_OK)
        return -1;
    *state = u;
    return 0;
}

static int teardown(void **state)
{
    ingest_units_destroy(*state);
    ingest_units_destroy(NULL);
    return 0;
}

typedef struct conv_case {
    ingest_role role;
    const char *unit;
    double factor, offset;
} conv_case;

static void known_units_convert_exactly(void **state)
{
    const ingest_units *u = *state;
    const double pi = 3.14159265358979323846;
    const conv_case cases[] = {
        {INGEST_ROLE_ACCELERATION, "g", 9.80665, 0},
        {INGEST_ROLE_ACCELERATION, " G ", 9.80665, 0},
        {INGEST_ROLE_ACCELERATION, "gn", 9.80665, 0},
        {INGEST_ROLE_ACCELERATION, "mg", 9.80665e-3, 0},
        {INGEST_ROLE_ACCELERATION, "m/s^2", 1, 0},
        {INGEST_ROLE_ACCELERATION, "m s-2", 1, 0},
        {INGEST_ROLE_ACCELERATION, "ft/s^2", 0.3048, 0},
        {INGEST_ROLE_GROUND_SPEED, "kt", 1852.0 / 3600.0, 0},
        {INGEST_ROLE_GROUND_SPEED, "kn", 1852.0 / 3600.0, 0},
        {INGEST_ROLE_GROUND_SPEED, "km/h", 1.0 / 3.6, 0},
        {INGEST_ROLE_GROUND_SPEED, "m/s", 1, 0},
        {INGEST_ROLE_WHEEL_SPEED, "rpm", 2 * pi / 60, 0},
        {INGEST_ROLE_WHEEL_SPEED, "r/min", 2 * pi / 60, 0},
        {INGEST_ROLE_WHEEL_SPEED, "rev/min", 2 * pi / 60, 0},
        {INGEST_ROLE_WHEEL_SPEED, "Hz", 2 * pi, 0},
        {INGEST_ROLE_WHEEL_SPEED, "rps", 2 * pi, 0},
        {INGEST_ROLE_WHEEL_SPEED, "rad/s", 1, 0},
        {INGEST_ROLE_WHEEL_SPEED, "deg/s", pi / 180, 0},
        {INGEST_ROLE_ANGLE, "deg", pi / 180, 0},
        {INGEST_ROLE_ANGLE, "degree", pi / 180, 0},
        {INGEST_ROLE_ANGLE, "rad", 1, 0},
        {INGEST_ROLE_ANGLE, "mrad", 1e-3, 0},
        {INGEST_ROLE_STRUT_PRESSURE, "bar", 1e5, 0},
        {INGEST_ROLE_STRUT_PRESSURE, "psi", 0.45359237 * 9.80665 / (0.0254 * 0.0254), 0},
        {INGEST_ROLE_STRUT_PRESSURE, "MPa", 1e6, 0},
        {INGEST_ROLE_STRUT_PRESSURE, "Pa", 1, 0},
        {INGEST_ROLE_STRUT_DEFLECTION, "mm", 1e-3, 0},
        {INGEST_ROLE_STRUT_DEFLECTION, "in", 0.0254, 0},
        {INGEST_ROLE_DISPLACEMENT, "m", 1, 0},
        /* spellings of acquisition software (any case, dots, plurals) */
        {INGEST_ROLE_WHEEL_SPEED, "RPM", 2 * pi / 60, 0},
        {INGEST_ROLE_WHEEL_SPEED, "r.p.m.", 2 * pi / 60, 0},
        {INGEST_ROLE_STRUT_PRESSURE, "PSI", 0.45359237 * 9.80665 / (0.0254 * 0.0254), 0},
        {INGEST_ROLE_STRUT_PRESSURE, "psig", 0.45359237 * 9.80665 / (0.0254 * 0.0254), 0},
        {INGEST_ROLE_STRUT_PRESSURE, "barg", 1e5, 0},
        {INGEST_ROLE_STRUT_PRESSURE, "BAR", 1e5, 0},
        {INGEST_ROLE_GROUND_SPEED, "KTS", 1852.0 / 3600.0, 0},
        {INGEST_ROLE_GROUND_SPEED, "Knots", 1852.0 / 3600.0, 0},
        {INGEST_ROLE_GROUND_SPEED, "KIAS", 1852.0 / 3600.0, 0},
        {INGEST_ROLE_GROUND_SPEED, "K.I.A.S.", 1852.0 / 3600.0, 0},
        {INGEST_ROLE_GROUND_SPEED, "mph", 1609.344 / 3600.0, 0},
        {INGEST_ROLE_GROUND_SPEED, "MPH", 1609.344 / 3600.0, 0},
        {INGEST_ROLE_GROUND_SPEED, "kph", 1.0 / 3.6, 0},
        {INGEST_ROLE_GROUND_SPEED, "k.p.h.", 1.0 / 3.6, 0},
        {INGEST_ROLE_ACCELERATION, "g0", 9.80665, 0},
        {INGEST_ROLE_ACCELERATION, "g's", 9.80665, 0},
        {INGEST_ROLE_ACCELERATION, "milli-g", 9.80665e-3, 0},
        {INGEST_ROLE_ACCELERATION, "Milli-G", 9.80665e-3, 0},
        {INGEST_ROLE_ANGLE, "Degrees", pi / 180, 0},
        {INGEST_ROLE_WHEEL_SPEED, "dps", pi / 180, 0},
    };
    char err[SHIMMY_ERRLEN];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double f = NAN, o = NAN;
        shimmy_status st = ingest_units_to_si(u, cases[i].role, cases[i].unit, &f, &o, err,
                                              sizeof err);
        if (st != SHIMMY_OK)
            fail_msg("%s (%s): %s", cases[i].unit, ingest_role_name(cases[i].role), err);
        if (fabs(f - cases[i].factor) > 1e-14 * cases[i].factor || o != cases[i].offset)
            fail_msg("%s: factor %.17g offset %g, expected %.17g", cases[i].unit, f, o,
                     cases[i].factor);
    }
}

typedef struct bad_unit {
    ingest_role role;
    const char *unit;
    const char *message;
} bad_unit;

static void misfits_are_refused_with_both_units(void **state)
{
    const ingest_units *u = *state;
    const bad_unit cases[] = {
        {INGEST_ROLE_DISPLACEMENT, "g", "unit 'g' does not fit role displacement: it cannot "
                                        "be converted to m"},
        /* g is the gram (UDUNITS-2) outside the acceleration context */
        {INGEST_ROLE_STRUT_DEFLECTION, "mg", "unit 'mg' does not fit role strut_deflection"},
        {INGEST_ROLE_ACCELERATION, "kg", "unit 'kg' does not fit role acceleration: it "
                                         "cannot be converted to m/s^2"},
        {INGEST_ROLE_ACCELERATION, "m/s", "unit 'm/s' does not fit role acceleration"},
        {INGEST_ROLE_STRUT_PRESSURE, "mm", "unit 'mm' does not fit role strut_pressure: it "
                                           "cannot be converted to Pa"},
        {INGEST_ROLE_GROUND_SPEED, "rpm", "unit 'rpm' does not fit role ground_speed"},
        {INGEST_ROLE_WHEEL_SPEED, "1/s", "unit '1/s' does not fit role wheel_speed: it has "
                                         "no angle in it (say rad/s, rpm or Hz (rev/s))"},
        {INGEST_ROLE_WHEEL_SPEED, "km/h", "cannot be converted to rad/s"},
        {INGEST_ROLE_ANGLE, "1", "unit '1' does not fit role angle: it has no angle in it "
                                 "(say rad or deg)"},
        {INGEST_ROLE_ANGLE, "counts", "has no angle in it"},
        {INGEST_ROLE_ANGLE, "m", "cannot be converted to rad"},
        {INGEST_ROLE_STRUT_DEFLECTION, "blorg", "unit 'blorg' is not understood"},
        {INGEST_ROLE_ACCELERATION, "m/s^^2", "unit 'm/s^^2' is not understood"},
        {INGEST_ROLE_ACCELERATION, "  ", "no unit (a acceleration needs one convertible to "
                                         "m/s^2)"},
        {INGEST_ROLE_NONE, "m", "no role given for unit 'm'"},
    };
    char err[SHIMMY_ERRLEN];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double f, o;
        err[0] = '\0';
        shimmy_status st =
            ingest_units_to_si(u, cases[i].role, cases[i].unit, &f, &o, err, sizeof err);
        if (st == SHIMMY_OK || strstr(err, cases[i].message) == NULL)
            fail_msg("'%s' as %s: status %d, message '%s', expected '%s'", cases[i].unit,
                     ingest_role_name(cases[i].role), (int)st, err, cases[i].message);
    }
}

static void gauge_suffixes(void **state)
{
    (void)state;
    assert_int_equal(ingest_units_gauge("psig"), 1);
    assert_int_equal(ingest_units_gauge("BARG"), 1);
    assert_int_equal(ingest_units_gauge("kPag"), 1);
    assert_int_equal(ingest_units_gauge("psia"), -1);
    assert_int_equal(ingest_units_gauge("bar"), 0);
    assert_int_equal(ingest_units_gauge(NULL), 0);
}

int test_ingest_units(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(known_units_convert_exactly),
        cmocka_unit_test(misfits_are_refused_with_both_units),
        cmocka_unit_test(gauge_suffixes),
    };
    return cmocka_run_group_tests_name("ingest/units", tests, setup, teardown);
}
