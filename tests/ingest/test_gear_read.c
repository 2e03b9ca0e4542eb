/* Tests of the gear-file reader and writer (DESIGN.md section 6). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ingest/ingest.h"
#include "tests/support/test_support.h"

/* The example of DESIGN.md section 6, with a after the lengths that use it. */
static const char example[] =
    "# flight 228 gear\n"
    "[recording]\n"
    "time = TIME                 # time channel (s)\n"
    "[gear]\n"
    "loaded_radius = 0.52        # m, R\n"
    "rolling_radius = 0.55       ; m, R_e\n"
    "[tyre]\n"
    "relaxation_length = 3a      # sigma\n"
    "pneumatic_trail = 0.5a\n"
    "half_contact_length = 0.085 # m, a\n"
    "[channel ACC_JD_Y]          # section name = the channel's name\n"
    "role = acceleration         # acceleration | displacement | angle |\n"
    "                            # wheel_speed | strut_deflection\n"
    "position = 0.20 0 0.35      # x y z in m\n"
    "axis = -y\n"
    "unit = g                    # overrides the file's unit\n"
    "scale = 1.0\n"
    "offset = 0\n"
    "\n"
    "[channel ACC_JD_X]\n"
    "  role = acceleration\n"
    "  position = 0.20, 0, 0.35\n"
    "  axis = 0.98 0 0.17\n"
    "[channel OMEGA_IN]\n"
    "role = wheel_speed\n"
    "unit = rpm\n"
    "scale = 2.5\n"
    "offset = -1.25\n";

typedef struct fixture {
    char *dir;
    char path[512];
    char err[SHIMMY_ERRLEN];
    ingest_gear gear;
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    if (f == NULL)
        return -1;
    f->dir = test_support_tmpdir();
    if (f->dir == NULL) {
        free(f);
        return -1;
    }
    snprintf(f->path, sizeof f->path, "%s/test.gear", f->dir);
    ingest_gear_init(&f->gear);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    ingest_gear_release(&f->gear);
    test_support_rmtree(f->dir);
    free(f);
    return 0;
}

static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    assert_int_equal(fclose(fp), 0);
}

static shimmy_status read_text(fixture *f, const char *text)
{
    write_text(f->path, text);
    f->err[0] = '\0';
    return ingest_gear_read(f->path, &f->gear, f->err, sizeof f->err);
}

static void reads_the_design_example(void **state)
{
    fixture *f = *state;
    assert_int_equal(read_text(f, example), SHIMMY_OK);
    const ingest_gear *g = &f->gear;
    assert_string_equal(g->time_channel, "TIME");
    assert_int_equal(g->time_line, 3);
    assert_true(g->rate_hz == 0.0);
    assert_true(g->loaded_radius_m == 0.52);
    assert_true(g->rolling_radius_m == 0.55);
    assert_true(g->half_contact_length_m == 0.085);
    assert_true(g->relaxation_length_m == 3.0 * 0.085);
    assert_true(g->pneumatic_trail_m == 0.5 * 0.085);
    assert_int_equal(g->n_channels, 3);

    const ingest_gear_channel *y = ingest_gear_find(g, "ACC_JD_Y");
    assert_non_null(y);
    assert_int_equal(y->line, 11);
    assert_int_equal(y->role, INGEST_ROLE_ACCELERATION);
    assert_true(y->has_position && y->has_axis);
    assert_true(y->position_m[0] == 0.20 && y->position_m[1] == 0.0 &&
                y->position_m[2] == 0.35);
    assert_true(y->axis[0] == 0.0 && y->axis[1] == -1.0 && y->axis[2] == 0.0);
    assert_string_equal(y->unit, "g");
    assert_true(y->scale == 1.0 && y->offset == 0.0);

    const ingest_gear_channel *x = ingest_gear_find(g, "ACC_JD_X");
    assert_non_null(x);
    double n = hypot(0.98, 0.17);
    assert_close(x->axis[0], 0.98 / n, 1e-15, 1e-15);
    assert_close(x->axis[2], 0.17 / n, 1e-15, 1e-15);
    assert_close(x->axis[0] * x->axis[0] + x->axis[2] * x->axis[2], 1.0, 4e-16, 1.0);
    assert_null(x->unit);

    const ingest_gear_channel *w = ingest_gear_find(g, "OMEGA_IN");
    assert_non_null(w);
    assert_int_equal(w->role, INGEST_ROLE_WHEEL_SPEED);
    assert_false(w->has_position || w->has_axis);
    assert_true(w->scale == 2.5 && w->offset == -1.25);
    assert_null(ingest_gear_find(g, "acc_jd_y"));

    ingest_read_options opt;
    ingest_gear_read_options(g, &opt);
    assert_string_equal(opt.time_name, "TIME");
    assert_true(opt.rate_hz == 0.0);
    assert_int_equal(opt.n_used_names, 3);
    assert_string_equal(opt.used_names[0], "ACC_JD_Y");
    assert_string_equal(opt.used_names[2], "OMEGA_IN");
}

static void rate_and_start(void **state)
{
    fixture *f = *state;
    assert_int_equal(read_text(f, "[recording]\nrate = 2048\nstart = -1.5\n"), SHIMMY_OK);
    assert_null(f->gear.time_channel);
    assert_true(f->gear.rate_hz == 2048.0 && f->gear.start_s == -1.5);
    assert_true(isnan(f->gear.half_contact_length_m));
    ingest_read_options opt;
    ingest_gear_read_options(&f->gear, &opt);
    assert_null(opt.time_name);
    assert_true(opt.rate_hz == 2048.0 && opt.start_s == -1.5);
    assert_int_equal(opt.n_used_names, 0);
}

static void empty_file_is_an_empty_gear(void **state)
{
    fixture *f = *state;
    assert_int_equal(read_text(f, "# nothing\n\n; here\n"), SHIMMY_OK);
    assert_int_equal(f->gear.n_channels, 0);
    assert_null(f->gear.time_channel);
}

/* Each bad input: the status, and the message with file and line. */
typedef struct bad_case {
    const char *text;
    unsigned line;
    const char *message;
} bad_case;

static const bad_case bad_cases[] = {
    {"[recording]\ntime = T\n[gears]\n", 3, "unknown section [gears] (expected"},
    {"[tyre]\nhalf_contact_lenght = 0.1\n", 2,
     "unknown key 'half_contact_lenght' in [tyre] (expected half_contact_length,"},
    {"[channel A]\nrole = angle\naxis = z\ngain = 2\n", 4,
     "unknown key 'gain' in [channel A] (expected role, unit, position, axis"},
    {"rate = 100\n", 1, "key 'rate' before any [section]"},
    {"[recording]\nrate = fast\n", 2, "rate: 'fast' is not a sample rate"},
    {"[recording]\nrate = -5\n", 2, "rate: '-5' is not a sample rate"},
    {"[recording]\nrate = 100\nstart = 0s\n", 3, "start: '0s' is not a number"},
    {"[recording]\nstart = 1\n", 2, "start is only used with rate"},
    {"[recording]\ntime = T\nrate = 10\n", 3, "either time or rate, not both (time at line 2)"},
    {"[recording]\nrate = 10\ntime = T\n", 3, "either time or rate, not both (rate at line 2)"},
    {"[gear]\nloaded_radius = 0.5m\n", 2,
     "[gear] loaded_radius: '0.5m' is not a length (metres, or a multiple of a"},
    {"[gear]\nloaded_radius = -0.5\n", 2, "[gear] loaded_radius = -0.5 must be > 0"},
    {"[tyre]\nrelaxation_length = 3a\n", 2,
     "relaxation_length = 3a is a multiple of a, but [tyre] half_contact_length is not"},
    {"[tyre]\nhalf_contact_length = 2a\n", 2, "a itself cannot be a multiple of a"},
    {"[tyre]\nhalf_contact_length = 0\n", 2, "half_contact_length: '0' is not a length > 0"},
    {"[tyre]\nhalf_contact_length = 0.1\npneumatic_trail = -0.5a\n", 3,
     "pneumatic_trail = -0.5a must be >= 0"},
    {"[tyre]\nrelaxation_length = xa\n", 2, "'xa' is not a length"},
    {"[channel A]\nrole = accel\n", 2, "role: unknown role 'accel' (expected acceleration,"},
    {"[channel A]\nunit = g\n", 1, "[channel A] has no role"},
    {"[channel A]\n", 1, "[channel A] has no role"},
    {"[channel A]\nrole = acceleration\naxis = y\n", 2,
     "role acceleration needs 'position = x y z'"},
    {"[channel A]\nrole = acceleration\nposition = 0 0 0\n", 2,
     "role acceleration needs 'axis = x|y|z|-x|-y|-z'"},
    {"[channel A]\nrole = displacement\naxis = y\n", 2, "role displacement needs 'position"},
    {"[channel A]\nrole = angle\n", 2, "role angle needs 'axis"},
    {"[channel A]\nrole = angle\nposition = 1 2\n", 3,
     "position: '1 2' is not three numbers 'x y z'"},
    {"[channel A]\nrole = angle\nposition = 1 2 3 4\n", 3, "'1 2 3 4' is not three numbers"},
    {"[channel A]\nrole = angle\nposition = 1 two 3\n", 3, "'1 two 3' is not three numbers"},
    {"[channel A]\nrole = angle\naxis = w\n", 3,
     "axis: 'w' is not an axis (expected x, y, z, -x, -y, -z or a direction vector"},
    {"[channel A]\nrole = angle\naxis = 0 0 0\n", 3, "axis: '0 0 0' is the zero vector"},
    {"[channel A]\nrole = angle\naxis = z\nscale = 0\n", 4, "scale: '0' is not a finite number > 0"},
    {"[channel A]\nrole = angle\naxis = z\nscale = -2\n", 4, "scale: '-2' is not a finite"},
    {"[channel A]\nrole = angle\naxis = z\nscale = nan\n", 4, "scale: 'nan' is not a finite"},
    {"[channel A]\nrole = angle\naxis = z\nscale = inf\n", 4, "scale: 'inf' is not a finite"},
    {"[channel A]\nrole = angle\naxis = z\noffset = 1e999\n", 4, "offset: '1e999' is not a finite"},
    {"[gear]\n[gear]\n", 2, "section [gear] appears twice (first at line 1)"},
    {"[channel A]\nrole = angle\naxis = z\n[channel A]\n", 4,
     "[channel A] appears twice (first at line 1)"},
    {"[channel A]\nrole = angle\nrole = angle\n", 3, "[channel A] role is given twice"},
    {"[tyre]\nhalf_contact_length = 1\nhalf_contact_length = 2\n", 3,
     "[tyre] half_contact_length is given twice (first at line 2)"},
    {"[gear\n", 1, "section header '[gear' must end with ']'"},
    {"[channel]\n", 1, "[channel] needs the channel's name"},
    {"[channel  ]\n", 1, "[channel] needs the channel's name"},
    {"[gear]\nloaded_radius\n", 2, "'loaded_radius': expected 'key = value', a [section]"},
    {"[gear]\n= 5\n", 2, "the key is missing before '='"},
    {"[gear]\nloaded_radius =   # none\n", 2, "[gear] loaded_radius has no value"},
    {"[recording]\ntime = T\n[channel T]\nrole = ground_speed\n", 3,
     "[channel T] is also the time channel ([recording] time, line 2)"},
    /* tyre load: a from the strut load */
    {"[gear]\npiston_area = 0\n", 2, "[gear] piston_area: '0' is not an area > 0 in m^2"},
    {"[gear]\npiston_area = 1cm2\n", 2, "piston_area: '1cm2' is not an area > 0"},
    {"[gear]\npiston_area = 0.01\nwheels_per_strut = 0\n", 3,
     "[gear] wheels_per_strut: '0' is not a whole number of wheels, 1 to 64"},
    {"[gear]\npiston_area = 0.01\nwheels_per_strut = 1.5\n", 3,
     "wheels_per_strut: '1.5' is not a whole number of wheels"},
    {"[gear]\npiston_area = 0.01\nwheels_per_strut = 65\n", 3,
     "wheels_per_strut: '65' is not a whole number"},
    {"[gear]\nwheels_per_strut = 2\n", 2,
     "[gear] wheels_per_strut is only used with piston_area"},
    {"[gear]\nprecharge_pressure = -3e6\n", 2,
     "[gear] precharge_pressure: '-3e6' is not a pressure > 0 in Pa (absolute)"},
    {"[gear]\ninitial_gas_volume = 0\n", 2,
     "[gear] initial_gas_volume: '0' is not a volume > 0 in m^3"},
    {"[gear]\npolytropic_exponent = 0.9\n", 2,
     "[gear] polytropic_exponent: '0.9' is not a number from 1 (isothermal) to 2"},
    {"[gear]\npolytropic_exponent = 2.5\n", 2, "polytropic_exponent: '2.5' is not"},
    {"[gear]\nambient_pressure = -1\n", 2,
     "[gear] ambient_pressure: '-1' is not a pressure >= 0 in Pa"},
    {"[gear]\npiston_area = 0.01\ninitial_gas_volume = 0.008\npolytropic_exponent = 1.1\n",
     3, "go together (eq. 5.1, strut force from deflection): precharge_pressure is missing"},
    {"[gear]\nprecharge_pressure = 3e6\npolytropic_exponent = 1.1\n", 2,
     "initial_gas_volume is missing"},
    {"[gear]\nprecharge_pressure = 3e6\ninitial_gas_volume = 0.008\n"
     "polytropic_exponent = 1.1\n", 2, "the eq. 5.1 constants need piston_area (m^2)"},
    {"[gear]\npiston_area = 0.01\nambient_pressure = 1e5\n", 3,
     "[gear] ambient_pressure is only used with the eq. 5.1 constants"},
    {"[tyre]\nunloaded_radius = 0.5a\n", 2,
     "[tyre] unloaded_radius: '0.5a' is not a length > 0 in m (R0; not a multiple of a)"},
    {"[tyre]\nunloaded_radius = 0\n", 2, "unloaded_radius: '0' is not a length > 0"},
    {"[tyre]\nvertical_stiffness = 0\n", 2,
     "[tyre] vertical_stiffness: '0' is not a stiffness > 0 in N/m"},
    {"[tyre]\nvertical_stiffness = 2e6\n", 2,
     "[tyre] unloaded_radius and vertical_stiffness go together (a from the strut load): "
     "unloaded_radius is missing"},
    {"[tyre]\nunloaded_radius = 0.56\n", 2, "vertical_stiffness is missing"},
    {"[tyre]\nunloaded_radius = 0.56\nvertical_stiffness = 2e6\nrelaxation_length = 3a\n",
     4, "half_contact_length is not given (nor unloaded_radius, vertical_stiffness and "
        "[gear] piston_area, for a from the strut load)"},
    {"[gear]\nloaded_radius = 6a\npiston_area = 0.01\n[tyre]\nunloaded_radius = 0.56\n"
     "vertical_stiffness = 2e6\n", 2,
     "loaded_radius = 6a is a multiple of a, but [tyre] half_contact_length is not given"},
    {"[gear]\npiston_area = 0.01\n[tyre]\nunloaded_radius = 0.56\n"
     "vertical_stiffness = 2e6\nrelaxation_length = -3a\n", 6,
     "relaxation_length = -3a must be > 0"},
    {"[gear]\npiston_area = 1\npiston_area = 1\n", 3,
     "[gear] piston_area is given twice (first at line 2)"},
};

static void bad_inputs_name_file_and_line(void **state)
{
    fixture *f = *state;
    for (size_t i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
        const bad_case *c = &bad_cases[i];
        shimmy_status st = read_text(f, c->text);
        char want[600];
        snprintf(want, sizeof want, "%s:%u: ", f->path, c->line);
        if (st == SHIMMY_OK || strncmp(f->err, want, strlen(want)) != 0 ||
            strstr(f->err, c->message) == NULL)
            fail_msg("case %zu: status %d, message '%s', expected '%s...%s'", i, (int)st,
                     f->err, want, c->message);
        assert_int_equal(f->gear.n_channels, 0); /* released on failure */
        assert_null(f->gear.path);
    }
}

static void long_line_and_nul_byte(void **state)
{
    fixture *f = *state;
    char text[600];
    memset(text, 'x', sizeof text);
    memcpy(text, "[gear]\nloaded_radius = ", 23);
    text[sizeof text - 2] = '\n';
    text[sizeof text - 1] = '\0';
    assert_int_equal(read_text(f, text), SHIMMY_ERR_FORMAT);
    assert_non_null(strstr(f->err, ":2: line too long (at most"));

    FILE *fp = fopen(f->path, "wb");
    assert_non_null(fp);
    fwrite("[gear]\n\0\n", 1, 9, fp);
    fclose(fp);
    assert_int_equal(ingest_gear_read(f->path, &f->gear, f->err, sizeof f->err),
                     SHIMMY_ERR_FORMAT);
    assert_non_null(strstr(f->err, ":2: NUL byte"));
}

static void missing_file_is_an_io_error(void **state)
{
    fixture *f = *state;
    assert_int_equal(ingest_gear_read("no/such/dir/x.gear", &f->gear, f->err, sizeof f->err),
                     SHIMMY_ERR_IO);
    assert_non_null(strstr(f->err, "no/such/dir/x.gear: cannot open"));
}

static void bom_crlf_and_names_with_brackets(void **state)
{
    fixture *f = *state;
    assert_int_equal(read_text(f, "\xEF\xBB\xBF[channel Time [s]]\r\nrole = angle\r\n"
                                  "axis = +z ; yaw\r\n[channel a#b]\nrole = ground_speed\n"),
                     SHIMMY_OK);
    assert_int_equal(f->gear.n_channels, 2);
    assert_string_equal(f->gear.channels[0].name, "Time [s]");
    assert_true(f->gear.channels[0].axis[2] == 1.0);
    assert_string_equal(f->gear.channels[1].name, "a#b");
}

static void assert_same_gear(const ingest_gear *a, const ingest_gear *b)
{
    if (a->time_channel == NULL)
        assert_null(b->time_channel);
    else
        assert_string_equal(a->time_channel, b->time_channel);
    assert_memory_equal(&a->rate_hz, &b->rate_hz, sizeof(double));
    assert_memory_equal(&a->start_s, &b->start_s, sizeof(double));
    const double *da[] = {&a->loaded_radius_m, &a->rolling_radius_m,
                          &a->half_contact_length_m, &a->relaxation_length_m,
                          &a->pneumatic_trail_m,
                          /* tyre load */
                          &a->relaxation_length_per_a, &a->pneumatic_trail_per_a,
                          &a->piston_area_m2, &a->precharge_pressure_pa,
                          &a->initial_gas_volume_m3, &a->polytropic_exponent,
                          &a->ambient_pressure_pa, &a->unloaded_radius_m,
                          &a->vertical_stiffness_npm};
    const double *db[] = {&b->loaded_radius_m, &b->rolling_radius_m,
                          &b->half_contact_length_m, &b->relaxation_length_m,
                          &b->pneumatic_trail_m,
                          &b->relaxation_length_per_a, &b->pneumatic_trail_per_a,
                          &b->piston_area_m2, &b->precharge_pressure_pa,
                          &b->initial_gas_volume_m3, &b->polytropic_exponent,
                          &b->ambient_pressure_pa, &b->unloaded_radius_m,
                          &b->vertical_stiffness_npm};
    assert_int_equal(a->wheels_per_strut, b->wheels_per_strut);
    for (size_t i = 0; i < sizeof da / sizeof da[0]; i++) {
        if (isnan(*da[i]))
            assert_true(isnan(*db[i]));
        else
            assert_memory_equal(da[i], db[i], sizeof(double));
    }
    assert_int_equal(a->n_channels, b->n_channels);
    for (size_t i = 0; i < a->n_channels; i++) {
        const ingest_gear_channel *x = &a->channels[i], *y = &b->channels[i];
        assert_string_equal(x->name, y->name);
        assert_int_equal(x->role, y->role);
        assert_int_equal(x->has_position, y->has_position);
        assert_int_equal(x->has_axis, y->has_axis);
        if (x->has_position)
            assert_memory_equal(x->position_m, y->position_m, sizeof x->position_m);
        if (x->has_axis)
            assert_memory_equal(x->axis, y->axis, sizeof x->axis);
        if (x->unit == NULL)
            assert_null(y->unit);
        else
            assert_string_equal(x->unit, y->unit);
        assert_memory_equal(&x->scale, &y->scale, sizeof(double));
        assert_memory_equal(&x->offset, &y->offset, sizeof(double));
    }
}

static void write_reads_back_identically(void **state)
{
    fixture *f = *state;
    assert_int_equal(read_text(f, example), SHIMMY_OK);
    char out[600];
    snprintf(out, sizeof out, "%s/out.gear", f->dir);
    assert_int_equal(ingest_gear_write(&f->gear, out, f->err, sizeof f->err), SHIMMY_OK);
    ingest_gear back;
    ingest_gear_init(&back);
    assert_int_equal(ingest_gear_read(out, &back, f->err, sizeof f->err), SHIMMY_OK);
    assert_same_gear(&f->gear, &back);
    ingest_gear_release(&back);
}

static void gear_built_in_memory_round_trips(void **state)
{
    fixture *f = *state;
    ingest_gear *g = &f->gear;
    g->rate_hz = 1.0 / 3.0;
    g->start_s = -0.1;
    g->half_contact_length_m = 0.1 / 3.0;
    g->pneumatic_trail_m = 0.0;
    ingest_gear_channel *c = ingest_gear_add_channel(g, "acc 1", INGEST_ROLE_ACCELERATION,
                                                     f->err, sizeof f->err);
    assert_non_null(c);
    c->has_position = c->has_axis = 1;
    c->position_m[0] = 0.1;
    c->position_m[1] = -2.0 / 3.0;
    c->position_m[2] = 1e-300;
    double n = sqrt(1.0 + 4.0 + 9.0);
    c->axis[0] = 1.0 / n;
    c->axis[1] = -2.0 / n;
    c->axis[2] = 3.0 / n;
    c->scale = 0.1;
    c->offset = -1e-7;
    c->unit = shimmy_strdup("m/s^2");
    assert_null(ingest_gear_add_channel(g, "acc 1", INGEST_ROLE_ANGLE, f->err, sizeof f->err));
    assert_non_null(strstr(f->err, "'acc 1' is given twice"));
    c = ingest_gear_add_channel(g, "P", INGEST_ROLE_STRUT_PRESSURE, f->err, sizeof f->err);
    assert_non_null(c);
    c->unit = shimmy_strdup("bar");

    assert_int_equal(ingest_gear_write(g, f->path, f->err, sizeof f->err), SHIMMY_OK);
    ingest_gear back;
    ingest_gear_init(&back);
    assert_int_equal(ingest_gear_read(f->path, &back, f->err, sizeof f->err), SHIMMY_OK);
    assert_same_gear(g, &back);
    ingest_gear_release(&back);
}

static void write_refuses_what_would_not_read_back(void **state)
{
    fixture *f = *state;
    ingest_gear *g = &f->gear;
    ingest_gear_channel *c =
        ingest_gear_add_channel(g, "A ;x", INGEST_ROLE_GROUND_SPEED, f->err, sizeof f->err);
    assert_non_null(c);
    assert_int_equal(ingest_gear_write(g, f->path, f->err, sizeof f->err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(f->err, "channel name 'A ;x' cannot be written"));
    ingest_gear_release(g);

    c = ingest_gear_add_channel(g, "A", INGEST_ROLE_ANGLE, f->err, sizeof f->err);
    c->has_axis = 1;
    c->axis[0] = 2.0;
    assert_int_equal(ingest_gear_write(g, f->path, f->err, sizeof f->err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(f->err, "axis (2, 0, 0) is not a unit vector"));
    c->axis[0] = 1.0;
    c->unit = shimmy_strdup(" deg");
    assert_int_equal(ingest_gear_write(g, f->path, f->err, sizeof f->err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(f->err, "unit ' deg' cannot be written"));
    free(c->unit);
    c->unit = NULL;
    c->scale = 0.0;
    assert_int_equal(ingest_gear_write(g, f->path, f->err, sizeof f->err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(f->err, "scale 0 must be finite and > 0"));
    c->scale = 1.0;
    c->role = INGEST_ROLE_NONE;
    assert_int_equal(ingest_gear_write(g, f->path, f->err, sizeof f->err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(f->err, "channel 'A' has no role"));
    assert_null(ingest_gear_add_channel(g, "", INGEST_ROLE_ANGLE, f->err, sizeof f->err));
    assert_non_null(strstr(f->err, "without a name"));
}

/* Tyre load: the strut and tyre keys, sigma and t_p as multiples of an a
 * that comes from the strut load, and the round trip. */
static void tyre_load_keys(void **state)
{
    fixture *f = *state;
    assert_int_equal(read_text(f, "[gear]\npiston_area = 0.0176714586764\n"
                                  "wheels_per_strut = 2\nprecharge_pressure = 3e6\n"
                                  "initial_gas_volume = 0.00795\npolytropic_exponent = 1.1\n"
                                  "ambient_pressure = 101325\n[tyre]\n"
                                  "relaxation_length = 3a\npneumatic_trail = 0.04\n"
                                  "unloaded_radius = 0.56\nvertical_stiffness = 1.9e6\n"),
                     SHIMMY_OK);
    const ingest_gear *g = &f->gear;
    assert_true(g->piston_area_m2 == 0.0176714586764);
    assert_int_equal(g->wheels_per_strut, 2);
    assert_true(g->precharge_pressure_pa == 3e6 && g->initial_gas_volume_m3 == 0.00795);
    assert_true(g->polytropic_exponent == 1.1 && g->ambient_pressure_pa == 101325.0);
    assert_true(g->unloaded_radius_m == 0.56 && g->vertical_stiffness_npm == 1.9e6);
    assert_true(isnan(g->half_contact_length_m));
    assert_true(isnan(g->relaxation_length_m) && g->relaxation_length_per_a == 3.0);
    assert_true(g->pneumatic_trail_m == 0.04 && isnan(g->pneumatic_trail_per_a));
    char out[600];
    snprintf(out, sizeof out, "%s/out.gear", f->dir);
    assert_int_equal(ingest_gear_write(g, out, f->err, sizeof f->err), SHIMMY_OK);
    ingest_gear back;
    ingest_gear_init(&back);
    assert_int_equal(ingest_gear_read(out, &back, f->err, sizeof f->err), SHIMMY_OK);
    assert_same_gear(g, &back);
    ingest_gear_release(&back);

    /* defaults, and multiples of a written as such when a is given */
    assert_int_equal(read_text(f, "[tyre]\nhalf_contact_length = 0.085\n"
                                  "pneumatic_trail = 0.5a\n"),
                     SHIMMY_OK);
    assert_int_equal(g->wheels_per_strut, 1);
    assert_true(isnan(g->piston_area_m2) && isnan(g->ambient_pressure_pa));
    assert_true(g->pneumatic_trail_m == 0.5 * 0.085 && g->pneumatic_trail_per_a == 0.5);
    assert_int_equal(ingest_gear_write(g, out, f->err, sizeof f->err), SHIMMY_OK);
    FILE *fp = fopen(out, "r");
    assert_non_null(fp);
    char text[1024];
    size_t n = fread(text, 1, sizeof text - 1, fp);
    fclose(fp);
    text[n] = '\0';
    assert_non_null(strstr(text, "\npneumatic_trail = 0.5a\n"));
    assert_null(strstr(text, "wheels_per_strut"));
    ingest_gear_init(&back);
    assert_int_equal(ingest_gear_read(out, &back, f->err, sizeof f->err), SHIMMY_OK);
    assert_same_gear(g, &back);
    ingest_gear_release(&back);

    f->gear.wheels_per_strut = 0;
    assert_int_equal(ingest_gear_write(g, out, f->err, sizeof f->err), SHIMMY_ERR_INVALID);
    assert_non_null(strstr(f->err, "wheels_per_strut 0 is not 1 to 64"));
}

/* [recording] files and a channel's file: parsed as written (a quoted name
 * with a blank), written back identically; a repeated part, an open quote
 * and an empty list are errors naming the line. */
static void files_and_channel_file(void **state)
{
    fixture *f = *state;
    assert_int_equal(read_text(f, "[recording]\ntime = t\nfiles = a.csv \"part two.mat\"  "
                                  "c.csv\n[channel GS]\nrole = ground_speed\nfile = "
                                  "slow/gs.csv\n"),
                     SHIMMY_OK);
    assert_int_equal(f->gear.n_files, 3);
    assert_string_equal(f->gear.files[0], "a.csv");
    assert_string_equal(f->gear.files[1], "part two.mat");
    assert_string_equal(f->gear.files[2], "c.csv");
    assert_int_equal(f->gear.files_line, 3);
    assert_string_equal(f->gear.channels[0].file, "slow/gs.csv");
    assert_int_equal(f->gear.channels[0].file_line, 6);
    char out[600];
    snprintf(out, sizeof out, "%s/out.gear", f->dir);
    assert_int_equal(ingest_gear_write(&f->gear, out, f->err, sizeof f->err), SHIMMY_OK);
    ingest_gear back;
    ingest_gear_init(&back);
    assert_int_equal(ingest_gear_read(out, &back, f->err, sizeof f->err), SHIMMY_OK);
    assert_same_gear(&f->gear, &back);
    assert_int_equal(back.n_files, 3);
    for (size_t i = 0; i < 3; i++)
        assert_string_equal(back.files[i], f->gear.files[i]);
    assert_string_equal(back.channels[0].file, "slow/gs.csv");
    ingest_gear_release(&back);
    static const struct {
        const char *text, *message;
    } bad[] = {
        {"[recording]\nfiles = a.csv b.csv a.csv\n", ":2: [recording] files: 'a.csv' is listed twice"},
        {"[recording]\nfiles = a.csv \"b.csv\n", ":2: [recording] files: a quote"},
        {"[recording]\nfiles = \"\"\n", ":2: [recording] files: an empty name"},
        {"[recording]\nfiles = a.csv\nfiles = b.csv\n", ":3: [recording] files is given twice"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_not_equal(read_text(f, bad[i].text), SHIMMY_OK);
        if (strstr(f->err, bad[i].message) == NULL)
            fail_msg("case %zu: '%s', expected '%s'", i, f->err, bad[i].message);
    }
}

static void role_names_round_trip(void **state)
{
    (void)state;
    for (int r = INGEST_ROLE_ACCELERATION; r <= INGEST_ROLE_STRUT_PRESSURE; r++) {
        assert_int_equal(ingest_role_from_name(ingest_role_name((ingest_role)r)), r);
        assert_non_null(ingest_role_si_unit((ingest_role)r));
    }
    assert_int_equal(ingest_role_from_name("none"), INGEST_ROLE_NONE);
    assert_null(ingest_role_si_unit(INGEST_ROLE_NONE));
    assert_string_equal(ingest_role_si_unit(INGEST_ROLE_WHEEL_SPEED), "rad/s");
}

int test_ingest_gear(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(reads_the_design_example, setup, teardown),
        cmocka_unit_test_setup_teardown(rate_and_start, setup, teardown),
        cmocka_unit_test_setup_teardown(empty_file_is_an_empty_gear, setup, teardown),
        cmocka_unit_test_setup_teardown(bad_inputs_name_file_and_line, setup, teardown),
        cmocka_unit_test_setup_teardown(long_line_and_nul_byte, setup, teardown),
        cmocka_unit_test_setup_teardown(missing_file_is_an_io_error, setup, teardown),
        cmocka_unit_test_setup_teardown(bom_crlf_and_names_with_brackets, setup, teardown),
        cmocka_unit_test_setup_teardown(write_reads_back_identically, setup, teardown),
        cmocka_unit_test_setup_teardown(gear_built_in_memory_round_trips, setup, teardown),
        cmocka_unit_test_setup_teardown(write_refuses_what_would_not_read_back, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(tyre_load_keys, setup, teardown),
        cmocka_unit_test_setup_teardown(files_and_channel_file, setup, teardown),
        cmocka_unit_test(role_names_round_trip),
    };
    return cmocka_run_group_tests_name("ingest/gear", tests, NULL, NULL);
}
