/* Tests of the accelerometer-layout observability check (identify/layout.h). */
#include <math.h>
#include <string.h>

#include "identify/identify.h"
#include "tests/support/test_support.h"

/* Thesis section 6.1: jacking dome (x and y accelerometers) above and ahead
 * of the axle, x accelerometers at the inboard and outboard wheel centres. */
#define XD 0.30
#define ZD 0.80
#define W 0.40

static const ident_sensor thesis[] = {
    {{XD, 0, ZD}, {1, 0, 0}, 0}, /* dome, longitudinal */
    {{XD, 0, ZD}, {0, 1, 0}, 0}, /* dome, lateral */
    {{0, W, 0}, {1, 0, 0}, 0},   /* inboard wheel centre */
    {{0, -W, 0}, {1, 0, 0}, 0},  /* outboard wheel centre */
};

/* The reading of sensor s for a rigid motion (a, alpha): n . (a + alpha x r),
 * written out directly (not through the design matrix). */
static double reading(const ident_sensor *s, const double m[6])
{
    const double *r = s->position_m, *n = s->axis;
    double acc[3] = {m[0] + m[4] * r[2] - m[5] * r[1], m[1] + m[5] * r[0] - m[3] * r[2],
                     m[2] + m[3] * r[1] - m[4] * r[0]};
    return n[0] * acc[0] + n[1] * acc[1] + n[2] * acc[2];
}

/* solve * design restricted to the solved columns is the identity. */
static void assert_left_inverse(const ident_layout *l)
{
    for (size_t a = 0; a < l->n_solved; a++)
        for (size_t b = 0; b < l->n_solved; b++) {
            double sum = 0.0;
            for (size_t i = 0; i < l->n_sensors; i++)
                sum += l->solve[a * l->n_sensors + i] *
                       l->design[i * IDENT_N_UNKNOWNS + (size_t)l->solved[b]];
            assert_close(sum, a == b ? 1.0 : 0.0, 1e-12, 1.0);
        }
}

/* A motion using only the solved unknowns is recovered from its readings. */
static void assert_recovers_motion(const ident_layout *l, const ident_sensor *s)
{
    double m[6] = {0};
    const double truth[6] = {0.7, -1.3, 0.4, 2.1, -0.6, 3.3};
    for (size_t j = 0; j < l->n_solved; j++)
        m[l->solved[j]] = truth[l->solved[j]];
    for (size_t a = 0; a < l->n_solved; a++) {
        double x = 0.0;
        for (size_t i = 0; i < l->n_sensors; i++)
            x += l->solve[a * l->n_sensors + i] * reading(&s[i], m);
        assert_close(x, m[l->solved[a]], 1e-12, 1.0);
    }
}

static void thesis_layout_solves_ax_ay_pitch_yaw(void **state)
{
    (void)state;
    ident_layout l;
    ident_layout_init(&l);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_layout_analyse(thesis, 4, IDENT_LAYOUT_ACCELERATION, NULL, &l, err,
                                          sizeof err),
                     SHIMMY_OK);
    assert_int_equal(l.n_solved, 4);
    assert_int_equal(l.solved[0], IDENT_X);
    assert_int_equal(l.solved[1], IDENT_Y);
    assert_int_equal(l.solved[2], IDENT_PITCH);
    assert_int_equal(l.solved[3], IDENT_YAW);
    assert_false(l.is_solved[IDENT_ROLL]);
    assert_false(l.is_solved[IDENT_Z]);
    assert_true(l.condition >= 1.0 && isfinite(l.condition));
    /* Design rows [n, r x n]: the dome's lateral reading is a_y - z roll + x yaw. */
    const double dome_y[6] = {0, 1, 0, -ZD, 0, XD};
    assert_memory_equal(l.design + 6, dome_y, sizeof dome_y);
    const double inboard[6] = {1, 0, 0, 0, 0, -W};
    assert_memory_equal(l.design + 12, inboard, sizeof inboard);
    assert_left_inverse(&l);
    assert_recovers_motion(&l, thesis);
    /* Closed form: yaw = (outboard - inboard) / (2 W). */
    const double *yaw = l.solve + 3 * 4;
    assert_close(yaw[0], 0.0, 1e-12, 1.0);
    assert_close(yaw[1], 0.0, 1e-12, 1.0);
    assert_close(yaw[2], -1.0 / (2 * W), 1e-12, 1.0);
    assert_close(yaw[3], 1.0 / (2 * W), 1e-12, 1.0);
    char text[256];
    ident_layout_describe(&l, text, sizeof text);
    assert_string_equal(text, "solved a_x, a_y, pitch, yaw; assumed zero: a_z, roll "
                              "(so y_c = y_axle)");
    ident_layout_release(&l);
    ident_layout_release(&l);
}

static void second_lateral_accelerometer_makes_roll_observable(void **state)
{
    (void)state;
    ident_sensor s[5];
    memcpy(s, thesis, sizeof thesis);
    s[4] = (ident_sensor){{XD, 0, 0.1}, {0, 1, 0}, 0};
    ident_layout l;
    ident_layout_init(&l);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(
        ident_layout_analyse(s, 5, IDENT_LAYOUT_ACCELERATION, NULL, &l, err, sizeof err),
        SHIMMY_OK);
    assert_int_equal(l.n_solved, 5);
    assert_true(l.is_solved[IDENT_ROLL]);
    assert_false(l.is_solved[IDENT_Z]);
    assert_left_inverse(&l);
    assert_recovers_motion(&l, s);
    char text[256];
    ident_layout_describe(&l, text, sizeof text);
    assert_string_equal(text, "solved a_x, a_y, roll, pitch, yaw; assumed zero: a_z");
    ident_layout_release(&l);
}

static void layout_without_yaw_is_refused(void **state)
{
    (void)state;
    ident_layout l;
    ident_layout_init(&l);
    char err[SHIMMY_ERRLEN];
    /* Only the dome: a_y and yaw mix in one lateral reading. */
    assert_int_equal(
        ident_layout_analyse(thesis, 2, IDENT_LAYOUT_ACCELERATION, NULL, &l, err, sizeof err),
        SHIMMY_ERR_INVALID);
    assert_string_equal(err, "yaw is not observable: needs two longitudinal accelerometers at "
                             "different lateral positions, or two lateral accelerometers at "
                             "different longitudinal positions (the readings cannot separate "
                             "lateral a_y from yaw)");
    assert_null(l.solve);
    assert_int_equal(l.n_solved, 0);
    /* Wheel centres only: no lateral reading at all. */
    assert_int_equal(ident_layout_analyse(thesis + 2, 2, IDENT_LAYOUT_ACCELERATION, NULL, &l,
                                          err, sizeof err),
                     SHIMMY_ERR_INVALID);
    assert_string_equal(err, "lateral acceleration a_y is not observable: needs an "
                             "accelerometer with a lateral (y) axis component");
    /* Lateral at the axle centre, longitudinal on the centre line: no yaw term. */
    const ident_sensor s[] = {{{0, 0, 0}, {0, 1, 0}, 0}, {{0.5, 0, 0}, {1, 0, 0}, 0}};
    assert_int_equal(
        ident_layout_analyse(s, 2, IDENT_LAYOUT_ACCELERATION, NULL, &l, err, sizeof err),
        SHIMMY_ERR_INVALID);
    assert_string_equal(err, "yaw is not observable: needs two longitudinal accelerometers at "
                             "different lateral positions, or two lateral accelerometers at "
                             "different longitudinal positions");
    assert_int_equal(
        ident_layout_analyse(NULL, 0, IDENT_LAYOUT_ACCELERATION, NULL, &l, err, sizeof err),
        SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "no accelerometers: lateral translation and yaw need"));
    /* Two lateral accelerometers at different x: yaw observable. */
    const ident_sensor t[] = {{{0.5, 0, 0}, {0, 1, 0}, 0}, {{-0.2, 0, 0}, {0, 1, 0}, 0}};
    assert_int_equal(
        ident_layout_analyse(t, 2, IDENT_LAYOUT_ACCELERATION, NULL, &l, err, sizeof err),
        SHIMMY_OK);
    assert_int_equal(l.n_solved, 2);
    ident_layout_release(&l);
}

static void reversed_axes_flip_rows_and_solve_columns(void **state)
{
    (void)state;
    ident_sensor s[4];
    memcpy(s, thesis, sizeof thesis);
    s[1].axis[1] = -1.0; /* dome lateral mounted as -y */
    s[3].axis[0] = -1.0; /* outboard wheel as -x */
    ident_layout a, b;
    ident_layout_init(&a);
    ident_layout_init(&b);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(ident_layout_analyse(thesis, 4, IDENT_LAYOUT_ACCELERATION, NULL, &a, err,
                                          sizeof err),
                     SHIMMY_OK);
    assert_int_equal(
        ident_layout_analyse(s, 4, IDENT_LAYOUT_ACCELERATION, NULL, &b, err, sizeof err),
        SHIMMY_OK);
    assert_int_equal(a.n_solved, b.n_solved);
    for (size_t i = 0; i < 4; i++) {
        double sign = (i == 1 || i == 3) ? -1.0 : 1.0;
        for (int k = 0; k < IDENT_N_UNKNOWNS; k++)
            assert_true(b.design[i * 6 + (size_t)k] == sign * a.design[i * 6 + (size_t)k]);
        for (size_t q = 0; q < a.n_solved; q++)
            assert_close(b.solve[q * 4 + i], sign * a.solve[q * 4 + i], 1e-12, 1.0);
    }
    assert_close(a.condition, b.condition, 1e-12, 0);
    assert_recovers_motion(&b, s);
    ident_layout_release(&a);
    ident_layout_release(&b);
}

static void displacement_and_angle_sensors(void **state)
{
    (void)state;
    /* A lateral displacement sensor and a yaw angle sensor. */
    const ident_sensor s[] = {{{0.2, 0, 0.5}, {0, 1, 0}, 0}, {{0, 0, 0}, {0, 0, 1}, 1}};
    ident_layout l;
    ident_layout_init(&l);
    char err[SHIMMY_ERRLEN];
    assert_int_equal(
        ident_layout_analyse(s, 2, IDENT_LAYOUT_DISPLACEMENT, NULL, &l, err, sizeof err),
        SHIMMY_OK);
    assert_int_equal(l.n_solved, 2);
    assert_int_equal(l.solved[0], IDENT_Y);
    assert_int_equal(l.solved[1], IDENT_YAW);
    /* y = d - 0.2 psi; psi = angle. */
    assert_close(l.solve[0], 1.0, 1e-12, 1.0);
    assert_close(l.solve[1], -0.2, 1e-12, 1.0);
    assert_close(l.solve[2], 0.0, 1e-12, 1.0);
    assert_close(l.solve[3], 1.0, 1e-12, 1.0);
    assert_string_equal(ident_unknown_name(IDENT_LAYOUT_DISPLACEMENT, IDENT_Y), "y");
    assert_int_equal(
        ident_layout_analyse(s, 1, IDENT_LAYOUT_DISPLACEMENT, NULL, &l, err, sizeof err),
        SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "yaw is not observable: needs a yaw angle sensor"));
    ident_layout_release(&l);
}

static void bad_parameters_and_sensors(void **state)
{
    (void)state;
    ident_layout l;
    ident_layout_init(&l);
    char err[SHIMMY_ERRLEN];
    ident_layout_params p;
    ident_layout_params_init(&p);
    assert_true(p.max_condition == 1e6);
    p.max_condition = 0.5;
    assert_int_equal(
        ident_layout_analyse(thesis, 4, IDENT_LAYOUT_ACCELERATION, &p, &l, err, sizeof err),
        SHIMMY_ERR_INVALID);
    assert_string_equal(err, "layout: max_condition 0.5 must be >= 1");
    ident_sensor s[4];
    memcpy(s, thesis, sizeof thesis);
    s[2].axis[0] = 2.0;
    assert_int_equal(
        ident_layout_analyse(s, 4, IDENT_LAYOUT_ACCELERATION, NULL, &l, err, sizeof err),
        SHIMMY_ERR_INVALID);
    assert_string_equal(err, "layout: sensor 2 needs a finite position and a unit axis");
    /* A tight condition limit refuses the (well-posed but not perfect) layout. */
    p.max_condition = 1.0;
    assert_int_equal(
        ident_layout_analyse(thesis, 4, IDENT_LAYOUT_ACCELERATION, &p, &l, err, sizeof err),
        SHIMMY_ERR_INVALID);
}

static void layout_from_a_gear(void **state)
{
    (void)state;
    ingest_gear g;
    ingest_gear_init(&g);
    char err[SHIMMY_ERRLEN];
    const char *names[] = {"DOME_X", "DOME_Y", "WHL_IN", "WHL_OUT"};
    assert_non_null(ingest_gear_add_channel(&g, "OMEGA", INGEST_ROLE_WHEEL_SPEED, err,
                                            sizeof err));
    for (size_t i = 0; i < 4; i++) {
        ingest_gear_channel *c =
            ingest_gear_add_channel(&g, names[i], INGEST_ROLE_ACCELERATION, err, sizeof err);
        assert_non_null(c);
        c->has_position = c->has_axis = 1;
        memcpy(c->position_m, thesis[i].position_m, sizeof c->position_m);
        memcpy(c->axis, thesis[i].axis, sizeof c->axis);
        c->line = (unsigned)(10 + i);
    }
    ident_layout l;
    ident_layout_init(&l);
    assert_int_equal(
        ident_layout_from_gear(&g, IDENT_LAYOUT_ACCELERATION, NULL, &l, err, sizeof err),
        SHIMMY_OK);
    assert_int_equal(l.n_sensors, 4);
    assert_int_equal(l.gear_channel[0], 1);
    assert_int_equal(l.gear_channel[3], 4);
    assert_int_equal(l.n_solved, 4);

    g.channels[3].role = INGEST_ROLE_STRUT_PRESSURE; /* drop the inboard wheel */
    g.channels[4].role = INGEST_ROLE_STRUT_PRESSURE; /* and the outboard */
    g.path = shimmy_strdup("f228.gear");
    assert_int_equal(
        ident_layout_from_gear(&g, IDENT_LAYOUT_ACCELERATION, NULL, &l, err, sizeof err),
        SHIMMY_ERR_INVALID);
    assert_string_equal(err, "f228.gear: accelerometer layout (DOME_X (line 10), DOME_Y (line "
                             "11)): yaw is not observable: needs two longitudinal "
                             "accelerometers at different lateral positions, or two lateral "
                             "accelerometers at different longitudinal positions (the readings "
                             "cannot separate lateral a_y from yaw)");
    assert_null(l.gear_channel);
    assert_int_equal(
        ident_layout_from_gear(&g, IDENT_LAYOUT_DISPLACEMENT, NULL, &l, err, sizeof err),
        SHIMMY_ERR_INVALID);
    assert_non_null(strstr(err, "f228.gear: displacement-sensor layout: no displacement "
                                "sensors"));
    ident_layout_release(&l);
    ingest_gear_release(&g);
}

int test_identify_layout(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(thesis_layout_solves_ax_ay_pitch_yaw),
        cmocka_unit_test(second_lateral_accelerometer_makes_roll_observable),
        cmocka_unit_test(layout_without_yaw_is_refused),
        cmocka_unit_test(reversed_axes_flip_rows_and_solve_columns),
        cmocka_unit_test(displacement_and_angle_sensors),
        cmocka_unit_test(bad_parameters_and_sensors),
        cmocka_unit_test(layout_from_a_gear),
    };
    return cmocka_run_group_tests_name("identify/layout", tests, NULL, NULL);
}
